//! Modified dynamic boundary condition, mDBC (English et al. 2022, Comput. Part. Mech. 9:1;
//! numerics.md A11.2; DualSPHysics 5.4, `SlipMode=1`, "DBC vel=0"): each boundary particle b
//! with a normal takes the density of its ghost node g = r_b + 2 n_b (n_b: GenCase's vector
//! to the boundary, `BoundNor`), extrapolated from the fluid around g with the first-order
//! (linear-corrected) kernel interpolation of Liu & Liu (2006), and mirrored back to b along
//! the density gradient. Its velocity stays that of the wall.
//!
//! mDBC2 (`SlipMode` 2 no-slip, 3 free-slip; DualSPHysics 5.4, numerics.md A11.2) keeps the
//! ghost node's density only where its interpolation is well conditioned, clones the pressure
//! to the boundary particle hydrostatically, and gives the wall a velocity: the velocity of
//! the ghost node mirrored through the wall's own (no-slip) or copied (free slip). The ghost
//! node's velocity is the first-order interpolation of its density where that is well
//! conditioned (`MdbcGhostVelocity` 1, the default) or the Shepard velocity of DualSPHysics
//! 5.4 (0). Its tangential part is what the fluid's viscous terms see; a boundary particle
//! whose ghost node finds no fluid is switched off (no mass in the fluid's sums).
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

impl GhostSums {
    /// The right-hand side of the first-order system, [sum m W, sum m grad W].
    #[inline(always)]
    fn rhs(&self) -> [f64; 4] {
        [
            self.rho as f64,
            self.grad[0] as f64,
            self.grad[1] as f64,
            self.grad[2] as f64,
        ]
    }
}

/// The unknowns' indices in the moment matrix: 1, x, (y,) z.
#[inline(always)]
fn unknowns<const D3: bool>() -> &'static [usize] {
    if D3 { &[0, 1, 2, 3] } else { &[0, 1, 3] }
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
    let (b, idx) = (s.rhs(), unknowns::<D3>());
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

/// mDBC's slip modes (`SlipMode`, numerics.md A11.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum SlipMode {
    /// 1, "DBC vel=0": only the density is extrapolated; the wall keeps its velocity.
    #[default]
    Vel0,
    /// 2: no-slip, the wall's velocity 2 v_w - v_g.
    NoSlip,
    /// 3: free slip, the wall's velocity v_g.
    FreeSlip,
}

impl SlipMode {
    /// The number of the `SlipMode` key.
    pub fn key(self) -> u32 {
        match self {
            SlipMode::Vel0 => 1,
            SlipMode::NoSlip => 2,
            SlipMode::FreeSlip => 3,
        }
    }
    /// Whether the mode is mDBC2's (2 or 3): the wall gets a velocity and may switch off.
    pub fn mdbc2(self) -> bool {
        self != SlipMode::Vel0
    }
}

/// How mDBC2 interpolates the ghost node's velocity (`MdbcGhostVelocity`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GhostVelocity {
    /// 0: the Shepard velocity sum V W v / sum V W of DualSPHysics 5.4. Next to a wall the
    /// ghost node's support is cut by it, and the Shepard mean leans to the fluid further in:
    /// the no-slip wall drags as if it stood about 0.1 dp inside the fluid.
    Shepard,
    /// 1 (default): the first-order interpolation of the density (Liu & Liu 2006), exact for
    /// a linear velocity field, where it is well conditioned, each component kept within the
    /// range of the fluid neighbours' (the limiter of Barth & Jespersen 1989, AIAA Paper
    /// 89-0366: a ghost node lies inside the fluid, where the range holds the exact value of a
    /// linear field, but a fit to a splash can overshoot it); Shepard's elsewhere.
    #[default]
    FirstOrder,
}

impl GhostVelocity {
    /// `MdbcGhostVelocity`'s value.
    pub fn key(self) -> u32 {
        match self {
            GhostVelocity::Shepard => 0,
            GhostVelocity::FirstOrder => 1,
        }
    }
}

/// What mDBC2's ghost node adds up beyond [`GhostSums`]: the Shepard numerator of the
/// velocity, sum V_j W_gj v_j (double, as DualSPHysics sums it), with `FO` (the first-order
/// ghost velocity) the first-order right-hand sides `vel_grad[k][c]` = sum V_j (grad_g
/// W_gj)_k v_j,c (double) and the neighbours' smallest and largest velocity components, and
/// the submersion test -sum V_j r_gj . grad_g W_gj, positive as soon as one fluid particle
/// lies inside the support.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Mdbc2Sums {
    pub base: GhostSums,
    pub vel: [f64; 3],
    pub vel_grad: [[f64; 3]; 3],
    pub vel_min: [f32; 3],
    pub vel_max: [f32; 3],
    pub submerged: f32,
}

impl Default for Mdbc2Sums {
    fn default() -> Self {
        Mdbc2Sums {
            base: GhostSums::default(),
            vel: [0.0; 3],
            vel_grad: [[0.0; 3]; 3],
            vel_min: [f32::INFINITY; 3],
            vel_max: [f32::NEG_INFINITY; 3],
            submerged: 0.0,
        }
    }
}

/// Adds fluid neighbour j (velocity `vel_j`) of a ghost node to mDBC2's sums (English et al.
/// 2022, eqs. 9-11; the velocity's Shepard sum of DualSPHysics 5.4's mDBC2, and with `FO` the
/// velocity's first-order right-hand sides).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn mdbc2_ghost_pair<const FO: bool>(
    s: &mut Mdbc2Sums,
    r: [f32; 3],
    w: f32,
    fac: f32,
    mass: f32,
    rho_j: f32,
    vel_j: [f32; 3],
) {
    mdbc_ghost_pair(&mut s.base, r, w, fac, mass, rho_j);
    let vol = mass / rho_j;
    let vw = w * vol;
    s.submerged -= vol * (r[0] * (fac * r[0]) + r[1] * (fac * r[1]) + r[2] * (fac * r[2]));
    for k in 0..3 {
        s.vel[k] += (vw * vel_j[k]) as f64;
    }
    if FO {
        for k in 0..3 {
            let vg = (fac * r[k]) * vol;
            for c in 0..3 {
                s.vel_grad[k][c] += (vg * vel_j[c]) as f64;
            }
            s.vel_min[k] = s.vel_min[k].min(vel_j[k]);
            s.vel_max[k] = s.vel_max[k].max(vel_j[k]);
        }
    }
}

/// Kernel sum sum V_j W_gj below which mDBC2 takes the Shepard density, at least rho0.
pub const MDBC2_SUMWAB_MIN: f32 = 0.1;
/// Largest scaled condition number dp^2 ||A||_inf ||A^-1||_inf of a first-order ghost node.
pub const MDBC2_COND_MAX: f32 = 50.0;

/// The ghost node's density of mDBC2: the first-order value rho_g (first row of A^-1 times
/// [sum m W, sum m grad W]) where sum V W >= 0.1, |det A| >= 1e-3 and the scaled condition
/// number dp^2 ||A||_inf ||A^-1||_inf <= 50; the Shepard value sum m W / sum V W otherwise,
/// and max(rho0, Shepard) where the kernel sum is below 0.1 (numerics.md A11.2).
#[inline(always)]
pub fn mdbc2_ghost_density<const D3: bool>(s: &GhostSums, dp: f32, rho0: f32) -> f32 {
    ghost_density_of_fit(s, mdbc2_first_order_row::<D3>(s, dp), rho0)
}

/// [`mdbc2_ghost_density`] from the fit of [`mdbc2_first_order_row`].
#[inline(always)]
fn ghost_density_of_fit(s: &GhostSums, row: Option<[f64; 4]>, rho0: f32) -> f32 {
    let sumwab = s.a[0][0];
    let shepard = (s.rho as f64 / sumwab) as f32;
    if (sumwab as f32) < MDBC2_SUMWAB_MIN {
        return shepard.max(rho0);
    }
    match row {
        Some(row) => first_order_value(&row, &s.rhs()),
        None => shepard,
    }
}

/// The first row of A^-1 (on the rows and columns 1, x, (y,) z; row[c] multiplies the
/// right-hand side's entry c, 0 for y in 2-D): the weights that give a field's first-order
/// value at the ghost node from its sums. None where sum V W < 0.1, |det A| < `MDBC_DET_LIMIT`
/// or the scaled condition number dp^2 ||A||_inf ||A^-1||_inf exceeds `MDBC2_COND_MAX`.
#[inline(always)]
pub fn mdbc2_first_order_row<const D3: bool>(s: &GhostSums, dp: f32) -> Option<[f64; 4]> {
    if (s.a[0][0] as f32) < MDBC2_SUMWAB_MIN {
        return None;
    }
    if D3 {
        first_order_row::<4>(&s.a, unknowns::<true>(), dp)
    } else {
        first_order_row::<3>(&s.a, unknowns::<false>(), dp)
    }
}

/// The first row of the inverse of `a` on the rows and columns `idx`, scattered to the
/// entries `idx`; None where |det| < `MDBC_DET_LIMIT` or the scaled condition number exceeds
/// `MDBC2_COND_MAX`.
#[inline(always)]
fn first_order_row<const N: usize>(a: &[[f64; 4]; 4], idx: &[usize], dp: f32) -> Option<[f64; 4]> {
    let (m, det) = invertible::<N>(a, idx)?;
    // The inverse: inv[i][j] = cofactor (j, i) / det.
    let inv: [[f64; N]; N] =
        std::array::from_fn(|i| std::array::from_fn(|j| cofactor::<N>(&m, j, i) / det));
    let cond = (dp * dp) * inf_norm::<N>(&m) * inf_norm::<N>(&inv);
    if cond.is_nan() || cond > MDBC2_COND_MAX {
        return None;
    }
    let mut row = [0.0f64; 4];
    for (j, &c) in idx.iter().enumerate() {
        row[c] = inv[0][j];
    }
    Some(row)
}

/// A field's first-order value at the ghost node: row . b, b = [sum V W f, sum V grad W f]
/// (the y entry 0 in 2-D).
#[inline(always)]
fn first_order_value(row: &[f64; 4], b: &[f64; 4]) -> f32 {
    let mut v = 0.0f64;
    for c in 0..4 {
        v += row[c] * b[c];
    }
    v as f32
}

/// The ghost node's velocity v_g: with `FO` and a well-conditioned fit (`row`), the
/// first-order interpolation row . [sum V W v, sum V grad W v] of each component, exact for a
/// linear field, kept within the neighbours' range of that component (Barth & Jespersen
/// 1989); otherwise the Shepard velocity sum V W v / sum V W (DualSPHysics 5.4). The y
/// component is 0 in 2-D.
#[inline(always)]
pub fn mdbc2_ghost_velocity<const D3: bool, const FO: bool>(
    s: &Mdbc2Sums,
    row: Option<[f64; 4]>,
) -> [f32; 3] {
    let a11 = s.base.a[0][0];
    std::array::from_fn(|c| {
        if c == 1 && !D3 {
            return 0.0;
        }
        match row {
            Some(row) if FO => {
                let g = &s.vel_grad;
                let v = first_order_value(&row, &[s.vel[c], g[0][c], g[1][c], g[2][c]]);
                v.max(s.vel_min[c]).min(s.vel_max[c])
            }
            _ => (s.vel[c] / a11) as f32,
        }
    })
}

/// Infinity norm of a matrix, max_i sum_j |m_ij|, in single precision.
#[inline(always)]
fn inf_norm<const N: usize>(m: &[[f64; N]; N]) -> f32 {
    m.iter()
        .map(|row| row.iter().map(|v| v.abs()).sum::<f64>() as f32)
        .fold(0.0, f32::max)
}

/// mDBC2's pressure clone (numerics.md A11.2): the boundary particle's density
/// rho_b = rho0 + p_b / c0^2 with p_b = c0^2 (rho_g - rho0) + rho0 (g - a_w) . n (n . (r_b -
/// r_g)), n the unit normal (`nor`, the vector to the ghost node; its x and z only in 2-D),
/// `g_minus_a` gravity less the wall's acceleration, `dpos` = r_b - r_g.
#[inline(always)]
pub fn mdbc2_pressure_clone<const D3: bool>(
    rho_g: f32,
    nor: [f32; 3],
    g_minus_a: [f32; 3],
    dpos: [f32; 3],
    cs0: f32,
    rho0: f32,
) -> f32 {
    let y = if D3 { 1.0 } else { 0.0 };
    let norm = (nor[0] * nor[0] + y * nor[1] * nor[1] + nor[2] * nor[2]).sqrt();
    let n = [nor[0] / norm, y * nor[1] / norm, nor[2] / norm];
    let p_g = cs0 * cs0 * (rho_g - rho0);
    let normpos = dpos[0] * n[0] + y * dpos[1] * n[1] + dpos[2] * n[2];
    let normforce = rho0 * (g_minus_a[0] * n[0] + y * g_minus_a[1] * n[1] + g_minus_a[2] * n[2]);
    let p_b = p_g + normforce * normpos;
    rho0 + p_b / (cs0 * cs0)
}

/// The part of `v` along the wall: v - (v . n) n, n the unit vector of `nor`.
#[inline(always)]
pub fn wall_tangential_velocity(nor: [f32; 3], v: [f32; 3]) -> [f32; 3] {
    let norm = (nor[0] * nor[0] + nor[1] * nor[1] + nor[2] * nor[2]).sqrt();
    let n = nor.map(|c| c / norm);
    let vn = v[0] * n[0] + v[1] * n[1] + v[2] * n[2];
    [v[0] - vn * n[0], v[1] - vn * n[1], v[2] - vn * n[2]]
}

/// What mDBC2 gives a boundary particle with a ghost node: its density, and the wall state
/// the fluid's pairs read, (v_t, on): the tangential part of the wall's velocity and 1, or 0
/// for a particle switched off (its ghost node finds no fluid: rho0 and its own velocity).
///
/// `nor` is the vector to the ghost node, `v_w` and `a_w` the wall's velocity and
/// acceleration, `gravity` g, `dp` the particle spacing. The wall's velocity is
/// 2 v_w - v_g (no-slip) or v_g (free slip), v_g of [`mdbc2_ghost_velocity`] (`FO`: first
/// order; numerics.md A11.2).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub fn mdbc2_wall_state<const D3: bool, const FO: bool>(
    s: &Mdbc2Sums,
    mode: SlipMode,
    nor: [f32; 3],
    v_w: [f32; 3],
    a_w: [f32; 3],
    gravity: [f32; 3],
    dp: f32,
    cs0: f32,
    rho0: f32,
) -> (f32, [f32; 4]) {
    if s.submerged.is_nan() || s.submerged <= 0.0 {
        let t = wall_tangential_velocity(nor, v_w);
        return (rho0, [t[0], t[1], t[2], 0.0]);
    }
    let row = mdbc2_first_order_row::<D3>(&s.base, dp);
    let rho_g = ghost_density_of_fit(&s.base, row, rho0);
    let g_minus_a = std::array::from_fn(|k| gravity[k] - a_w[k]);
    let dpos = nor.map(|c| -c);
    let rho = mdbc2_pressure_clone::<D3>(rho_g, nor, g_minus_a, dpos, cs0, rho0);
    let v_g = mdbc2_ghost_velocity::<D3, FO>(s, row);
    let v_b = match mode {
        SlipMode::FreeSlip => v_g,
        _ => std::array::from_fn(|k| v_w[k] + v_w[k] - v_g[k]),
    };
    let t = wall_tangential_velocity(nor, v_b);
    (rho, [t[0], t[1], t[2], 1.0])
}

/// x = A^-1 b on the rows and columns `idx` of `a` (N of them) by the adjugate, None when
/// |det| < `MDBC_DET_LIMIT`; x[k] is the unknown of idx[k].
#[inline(always)]
fn solve<const N: usize>(a: &[[f64; 4]; 4], b: &[f64; 4], idx: &[usize]) -> Option<[f64; 4]> {
    let (m, det) = invertible::<N>(a, idx)?;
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

/// The rows and columns `idx` of `a` (N of them) and their determinant, None when |det| <
/// `MDBC_DET_LIMIT` (or it is NaN or infinite).
#[inline(always)]
fn invertible<const N: usize>(a: &[[f64; 4]; 4], idx: &[usize]) -> Option<([[f64; N]; N], f64)> {
    let m: [[f64; N]; N] = std::array::from_fn(|i| std::array::from_fn(|j| a[idx[i]][idx[j]]));
    let det = det_n::<N>(&m);
    (det.abs() >= MDBC_DET_LIMIT && det.abs() < 1e308).then_some((m, det))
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

    /// Calls `pair(r_gj, W, F, z_j)` for the 2-D fluid lattice above a wall at z = 0 (nodes at
    /// x = i dp, z = (k + 1/2) dp) within 2h of `ghost`.
    fn over_fluid_above_a_wall(
        ghost: [f32; 3],
        dp: f32,
        h: f32,
        k: &crate::physics::KernelConsts,
        mut pair: impl FnMut([f32; 3], f32, f32, f32),
    ) {
        for i in -6..=6 {
            for kz in 0..8 {
                let pj = [i as f32 * dp, 0.0, (kz as f32 + 0.5) * dp];
                let r = [ghost[0] - pj[0], 0.0, ghost[2] - pj[2]];
                let d = (r[0] * r[0] + r[2] * r[2]).sqrt();
                if d < 2.0 * h {
                    pair(r, wendland_w(d, k), wendland_fac(d, k), pj[2]);
                }
            }
        }
    }

    /// A fluid at rest with a linear hydrostatic density: the ghost node's first-order density
    /// is that of the field at the ghost node, and the pressure clone moves it to the boundary
    /// particle along g; a wall with no fluid in reach switches off with rho0 and its own
    /// tangential velocity.
    #[test]
    fn mdbc2_hydrostatic_wall_and_a_dry_one() {
        let dp = 0.01f32;
        let h = 1.2 * dp * 2f32.sqrt();
        let k = crate::physics::KernelConsts::new(KernelKind::Wendland, h as f64, dp as f64, 2);
        let (rho0, cs0, g) = (1000.0f32, 20.0f32, 9.81f32);
        let mass = rho0 * dp * dp;
        // Fluid above z = 0; the ghost node at z = 0.75 dp, the wall particle at -0.75 dp.
        let ghost = [0.0013f32, 0.0, 0.75 * dp];
        let nor = [0.0, 0.0, 1.5 * dp];
        let rho_at = |z: f32| rho0 + rho0 * g * (0.2 - z) / (cs0 * cs0);
        let mut s = Mdbc2Sums::default();
        over_fluid_above_a_wall(ghost, dp, h, &k, |r, w, f, z| {
            mdbc2_ghost_pair::<true>(&mut s, r, w, f, mass, rho_at(z), [0.1, 0.0, 0.0]);
        });
        assert!(s.submerged > 0.0);
        let rho_g = mdbc2_ghost_density::<false>(&s.base, dp, rho0);
        // The field at the ghost node (the first-order interpolation, not Shepard's).
        assert!((rho_g - rho_at(ghost[2])).abs() < 2e-3, "{rho_g}");
        let state = |sums: &Mdbc2Sums, mode, v_w, a_w| {
            mdbc2_wall_state::<false, true>(
                sums,
                mode,
                nor,
                v_w,
                a_w,
                [0.0, 0.0, -g],
                dp,
                cs0,
                rho0,
            )
        };
        let (rho_b, w) = state(&s, SlipMode::NoSlip, [0.0; 3], [0.0; 3]);
        // p_b = p_g + rho0 g (1.5 dp): the hydrostatic field continued to the wall particle,
        // in the linear EOS of the clone.
        let want = rho_g + rho0 * g * 1.5 * dp / (cs0 * cs0);
        assert!((rho_b - want).abs() < 1e-3, "{rho_b} against {want}");
        // No-slip: the wall moves at -v_g along it (the fluid's 0.1 m/s mirrored), on.
        assert!((w[0] + 0.1).abs() < 1e-4 && w[1] == 0.0 && w[2].abs() < 1e-6 && w[3] == 1.0);
        let (_, free) = state(&s, SlipMode::FreeSlip, [0.0; 3], [0.0; 3]);
        assert!((free[0] - 0.1).abs() < 1e-4);
        // A wall accelerating upwards at g feels twice the weight.
        let (rho_up, _) = state(&s, SlipMode::NoSlip, [0.0; 3], [0.0, 0.0, g]);
        assert!((rho_up - (rho_g + 2.0 * rho0 * g * 1.5 * dp / (cs0 * cs0))).abs() < 1e-3);
        // Dry: off, rho0, the tangential part of the wall's own velocity.
        let (r, w) = state(
            &Mdbc2Sums::default(),
            SlipMode::NoSlip,
            [0.3, 0.0, 0.2],
            [0.0; 3],
        );
        assert_eq!((r, w), (rho0, [0.3, 0.0, 0.0, 0.0]));
    }

    /// A sheared fluid over a no-slip wall, v_x = a z (the wall at z = 0, fluid layers from
    /// dp/2 up): the ghost node of the first wall layer, at z = dp/2, takes a dp/2 from the
    /// first-order interpolation, and the wall particle -a dp/2, the linear profile continued
    /// through the wall. Shepard's mean, cut by the wall, leans to the faster fluid above.
    #[test]
    fn the_first_order_ghost_velocity_continues_a_shear_through_the_wall() {
        let dp = 0.01f32;
        let h = 1.25 * dp;
        let k = crate::physics::KernelConsts::new(KernelKind::Wendland, h as f64, dp as f64, 2);
        let (rho0, cs0, a) = (1000.0f32, 20.0f32, 3.0f32);
        let mass = rho0 * dp * dp;
        let ghost = [0.0f32, 0.0, 0.5 * dp];
        let nor = [0.0, 0.0, dp];
        let sums = |fo: bool| {
            let mut s = Mdbc2Sums::default();
            over_fluid_above_a_wall(ghost, dp, h, &k, |r, w, f, z| {
                let v = [a * z, 0.0, 0.0];
                if fo {
                    mdbc2_ghost_pair::<true>(&mut s, r, w, f, mass, rho0, v);
                } else {
                    mdbc2_ghost_pair::<false>(&mut s, r, w, f, mass, rho0, v);
                }
            });
            s
        };
        let (fo, sh) = (sums(true), sums(false));
        let g = [0.0, 0.0, -9.81];
        let (v0, a0) = ([0.0; 3], [0.0; 3]);
        let no_slip = SlipMode::NoSlip;
        let (_, w) = mdbc2_wall_state::<false, true>(&fo, no_slip, nor, v0, a0, g, dp, cs0, rho0);
        let want = -a * 0.5 * dp;
        assert!((w[0] - want).abs() < 1e-6 * a, "{} against {want}", w[0]);
        let (_, ws) = mdbc2_wall_state::<false, false>(&sh, no_slip, nor, v0, a0, g, dp, cs0, rho0);
        // Shepard: the wall drags harder, as if it stood inside the fluid.
        assert!(ws[0] < want - 0.1 * a * dp, "{} against {want}", ws[0]);
        // A ghost node on the wall itself, outside the fluid: the fit's 0 is below every
        // neighbour's velocity, and the limiter keeps the slowest one, a dp/2.
        let mut s = Mdbc2Sums::default();
        over_fluid_above_a_wall([0.0; 3], dp, h, &k, |r, w, f, z| {
            mdbc2_ghost_pair::<true>(&mut s, r, w, f, mass, rho0, [a * z, 0.0, 0.0]);
        });
        let row = mdbc2_first_order_row::<false>(&s.base, dp);
        assert!(row.is_some());
        let v = mdbc2_ghost_velocity::<false, true>(&s, row);
        assert_eq!(v[0], a * (0.5 * dp));
        // Without FO the first-order sums stay empty and the Shepard velocity is taken.
        assert_eq!(sh.vel_grad, [[0.0; 3]; 3]);
        let v =
            mdbc2_ghost_velocity::<false, false>(&fo, mdbc2_first_order_row::<false>(&fo.base, dp));
        assert_eq!(v[0], -ws[0]);
    }

    /// Too few neighbours for a well-conditioned system: Shepard's value, and at least rho0
    /// where the kernel sum is below 0.1.
    #[test]
    fn mdbc2_ghost_density_falls_back_to_shepard() {
        let mut s = GhostSums::default();
        mdbc_ghost_pair(&mut s, [0.001, 0.0, 0.0], 2.0, -5.0, 0.1, 990.0);
        // sum V W = 2 0.1 / 990 < 0.1: max(rho0, 990).
        assert_eq!(mdbc2_ghost_density::<false>(&s, 0.01, 1000.0), 1000.0);
        let mut s = GhostSums::default();
        mdbc_ghost_pair(&mut s, [0.001, 0.0, 0.0], 2000.0, -5.0, 0.1, 1010.0);
        // sum V W > 0.1 but a singular system: Shepard's 1010.
        let r = mdbc2_ghost_density::<false>(&s, 0.01, 1000.0);
        assert!((r - 1010.0).abs() < 1e-3, "{r}");
    }

    #[test]
    fn the_tangential_velocity_drops_the_normal_part() {
        let t = wall_tangential_velocity([0.0, 0.0, 2.0], [1.0, 2.0, 3.0]);
        assert_eq!(t, [1.0, 2.0, 0.0]);
        let t = wall_tangential_velocity([1.0, 0.0, 1.0], [1.0, 0.0, 1.0]);
        assert!(t.iter().all(|c| c.abs() < 1e-6));
    }
}
