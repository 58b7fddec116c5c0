//! Modified dynamic boundary condition, mDBC (English et al. 2022, Comput. Part. Mech. 9:1;
//! numerics.md A11.2; DualSPHysics 5.4, `SlipMode=1`, "DBC vel=0"): each boundary particle b
//! with a normal takes the density of its ghost node g = r_b + 2 n_b (n_b: GenCase's vector
//! to the boundary, `BoundNor`), extrapolated from the fluid around g with the first-order
//! (linear-corrected) kernel interpolation of Liu & Liu (2006), and mirrored back to b along
//! the density gradient. Its velocity stays that of the wall.
//!
//! The CUDA twins (cuda/mdbc.cuh) carry the same names; `gpu-check` compares them on random
//! neighbourhoods.

/// |det A| below which the first-order system is left for the Shepard (zeroth-order)
/// interpolation (DualSPHysics's `determlimit`, 1e-3).
pub const MDBC_DET_LIMIT: f64 = 1e-3;

/// What the fluid neighbours j of a ghost node g add up to (r_gj = r_g - r_j, V_j = m_j /
/// rho_j, F_gj the kernel's gradient factor, grad_g W_gj = F_gj r_gj):
/// * `rho` = sum m_j W_gj and `grad` = sum m_j grad_g W_gj;
/// * `a`, the moment matrix of the first-order interpolation,
///   A = sum V_j [[W, r^T W], [grad W, r (x) grad W]] (rows 1, x, y, z; in 2-D the y row and
///   column stay zero and the 3 x 3 system of 1, x, z is solved);
/// * `a[0][0]` = sum V_j W_gj, the Shepard sum.
///
/// The matrix is summed in double precision, as DualSPHysics does.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GhostSums {
    pub rho: f32,
    pub grad: [f32; 3],
    pub a: [[f64; 4]; 4],
}

/// Adds fluid neighbour j of a ghost node to its sums: `r` = r_g - r_j (y = 0 in 2-D), `w` =
/// W_gj, `fac` = F_gj, `mass` = m_j, `rho_j` its density (English et al. 2022, eqs. 9-11).
#[inline(always)]
pub fn mdbc_ghost_pair(s: &mut GhostSums, r: [f32; 3], w: f32, fac: f32, mass: f32, rho_j: f32) {
    let g = [fac * r[0], fac * r[1], fac * r[2]];
    s.rho += mass * w;
    for k in 0..3 {
        s.grad[k] += mass * g[k];
    }
    let vol = mass / rho_j;
    let vw = w * vol;
    let vg = [g[0] * vol, g[1] * vol, g[2] * vol];
    let row = |s: &mut [f64; 4], v: f32| {
        s[0] += v as f64;
        for k in 0..3 {
            s[k + 1] += (r[k] * v) as f64;
        }
    };
    row(&mut s.a[0], vw);
    for k in 0..3 {
        row(&mut s.a[k + 1], vg[k]);
    }
}

/// The boundary particle's density from its ghost node's sums (English et al. 2022, eq. 12):
/// solve A [rho_g, -grad rho_g] = [sum m W, sum m grad W], then rho_b = rho_g + (r_b - r_g) .
/// grad rho_g, `dpos` = r_b - r_g. Where |det A| < `MDBC_DET_LIMIT` the Shepard value
/// sum m W / sum V W; where no fluid is near (sum V W = 0) `rho0`. None, the density left as
/// it is, when sum V W falls below `threshold` (`MdbcThreshold`, 0 by default).
#[inline(always)]
pub fn mdbc_boundary_density<const D3: bool>(
    s: &GhostSums,
    dpos: [f32; 3],
    threshold: f32,
    rho0: f32,
) -> Option<f32> {
    let sumwab = s.a[0][0];
    if (sumwab as f32) < threshold {
        return None;
    }
    let b = [
        s.rho as f64,
        s.grad[0] as f64,
        s.grad[1] as f64,
        s.grad[2] as f64,
    ];
    // The unknowns' indices: 1, x, (y,) z.
    let idx: &[usize] = if D3 { &[0, 1, 2, 3] } else { &[0, 1, 3] };
    let solved = if D3 {
        solve::<4>(&s.a, &b, idx)
    } else {
        solve::<3>(&s.a, &b, idx)
    };
    let rho = match solved {
        Some(x) => {
            let rho_g = x[0] as f32;
            let mut d = 0.0f32;
            for (k, &c) in idx.iter().enumerate().skip(1) {
                d += -(x[k] as f32) * dpos[c - 1];
            }
            rho_g + d
        }
        None if sumwab > 0.0 => (s.rho as f64 / sumwab) as f32,
        None => rho0,
    };
    Some(rho)
}

/// x = A^-1 b on the rows and columns `idx` of `a` (N of them) by the adjugate, None when
/// |det| < `MDBC_DET_LIMIT`; x[k] is the unknown of idx[k].
#[inline(always)]
fn solve<const N: usize>(a: &[[f64; 4]; 4], b: &[f64; 4], idx: &[usize]) -> Option<[f64; 4]> {
    let m: [[f64; N]; N] = std::array::from_fn(|i| std::array::from_fn(|j| a[idx[i]][idx[j]]));
    let det = det_n::<N>(&m);
    // Neither NaN, nor infinite, nor below the limit.
    if !(det.abs() >= MDBC_DET_LIMIT && det.abs() < 1e308) {
        return None;
    }
    let mut x = [0.0f64; 4];
    for (i, xi) in x.iter_mut().enumerate().take(N) {
        // Row i of the inverse is column i of the adjugate: cofactor (j, i) / det.
        let mut acc = 0.0;
        for (j, &bj) in idx.iter().map(|&c| &b[c]).enumerate() {
            acc += cofactor::<N>(&m, j, i) * bj;
        }
        *xi = acc / det;
    }
    Some(x)
}

/// Determinant of a 3 x 3 or 4 x 4 matrix (Laplace expansion along the first row).
#[inline(always)]
fn det_n<const N: usize>(m: &[[f64; N]; N]) -> f64 {
    (0..N).map(|j| m[0][j] * cofactor::<N>(m, 0, j)).sum()
}

/// Cofactor (i, j) of a 3 x 3 or 4 x 4 matrix: (-1)^(i+j) times the minor without row i and
/// column j.
#[inline(always)]
fn cofactor<const N: usize>(m: &[[f64; N]; N], i: usize, j: usize) -> f64 {
    let others = |skip: usize| {
        let mut o = [0usize; 3];
        let mut n = 0;
        for r in 0..N {
            if r != skip {
                o[n] = r;
                n += 1;
            }
        }
        o
    };
    let (rows, cols) = (others(i), others(j));
    let e = |r: usize, c: usize| m[rows[r]][cols[c]];
    let minor = if N == 3 {
        e(0, 0) * e(1, 1) - e(0, 1) * e(1, 0)
    } else {
        e(0, 0) * (e(1, 1) * e(2, 2) - e(1, 2) * e(2, 1))
            - e(0, 1) * (e(1, 0) * e(2, 2) - e(1, 2) * e(2, 0))
            + e(0, 2) * (e(1, 0) * e(2, 1) - e(1, 1) * e(2, 0))
    };
    if (i + j).is_multiple_of(2) {
        minor
    } else {
        -minor
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::params::KernelKind;
    use crate::physics::kernel::{wendland_fac, wendland_w};

    /// A linear density field rho(r) = 1000 + 50 z on a full lattice around the ghost node is
    /// interpolated exactly to first order: rho_b = rho(r_b), whatever the dimension.
    #[test]
    fn a_linear_density_field_is_extrapolated_exactly() {
        for d3 in [false, true] {
            let dp = 0.01f32;
            let h = 1.2 * dp * if d3 { 3f32.sqrt() } else { 2f32.sqrt() };
            let k = crate::physics::KernelConsts::new(
                KernelKind::Wendland,
                h as f64,
                dp as f64,
                if d3 { 3 } else { 2 },
            );
            let mass = 1000.0 * dp.powi(if d3 { 3 } else { 2 });
            let g = [0.0013f32, 0.0, 0.0021];
            let mut s = GhostSums::default();
            let n = 5i32;
            for i in -n..=n {
                for jy in if d3 { -n..=n } else { 0..=0 } {
                    for kz in -n..=n {
                        let pj = [i as f32 * dp, jy as f32 * dp, kz as f32 * dp];
                        let r = [g[0] - pj[0], g[1] - pj[1], g[2] - pj[2]];
                        let d = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
                        if d >= 2.0 * h {
                            continue;
                        }
                        let rho_j = 1000.0 + 50.0 * pj[2];
                        mdbc_ghost_pair(
                            &mut s,
                            r,
                            wendland_w(d, &k),
                            wendland_fac(d, &k),
                            mass,
                            rho_j,
                        );
                    }
                }
            }
            // The boundary particle 2.5 dp below the ghost node.
            let dpos = [0.0, 0.0, -2.5 * dp];
            let want = 1000.0 + 50.0 * (g[2] + dpos[2]);
            let got = if d3 {
                mdbc_boundary_density::<true>(&s, dpos, 0.0, 1000.0)
            } else {
                mdbc_boundary_density::<false>(&s, dpos, 0.0, 1000.0)
            }
            .unwrap();
            // sum m_j W = sum V_j rho_j W: the first-order interpolation of rho, exact for a
            // linear field to the float sums' rounding.
            assert!((got - want).abs() < 1e-2, "{d3}: {got} against {want}");
        }
    }

    #[test]
    fn fallbacks_shepard_and_rho0_and_the_threshold() {
        let mut s = GhostSums::default();
        assert_eq!(
            mdbc_boundary_density::<false>(&s, [0.0; 3], 0.0, 1000.0),
            Some(1000.0)
        );
        // One neighbour: a singular moment matrix, the Shepard value m W / (V W) = rho_j.
        mdbc_ghost_pair(&mut s, [0.001, 0.0, 0.0], 2.0, -5.0, 0.1, 1010.0);
        let r = mdbc_boundary_density::<false>(&s, [0.0, 0.0, -0.01], 0.0, 1000.0).unwrap();
        assert!((r - 1010.0).abs() < 1e-3, "{r}");
        assert_eq!(
            mdbc_boundary_density::<false>(&s, [0.0; 3], 1.0, 1000.0),
            None
        );
    }
}
