//! Particle shifting (Lind et al. 2012, J. Comput. Phys. 231:1499-1523; Skillen et al. 2013,
//! Comput. Methods Appl. Mech. Eng. 265:163-173; numerics.md A8), as DualSPHysics 5.4's
//! `Shifting` 1-3 computes it (JSphShifting.cpp): each fluid particle moves by
//! dr_i = A h |v_i| dt grad C_i s_i after its update, with the concentration gradient
//! grad C_i = sum_j V_j grad_i W_ij and the free-surface factor s_i of the position
//! divergence div r_i = -sum_j V_j r_ij . grad_i W_ij (about d in the bulk):
//! s = 1 without `ShiftTFS`, else 0 below it and (div r - TFS) / (d - TFS) above.
//! Each component is limited to 0.1 dp in size. Boundary neighbours count by the mode:
//! 1 (`ignore bound`) a particle with any boundary neighbour is not shifted, 2 (`ignore
//! fixed`) one with a fixed boundary neighbour is not, 3 (`full`) all count.
//! CUDA twins (same names): cuda/shifting.cuh.

/// Which boundary neighbours stop a particle's shifting (`Shifting` 1, 2, 3).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ShiftMode {
    /// 1: any boundary neighbour.
    NoBound,
    /// 2: a fixed boundary neighbour (moving ones count in the sums).
    NoFixed,
    /// 3: none; boundary neighbours count in the sums.
    Full,
}

/// The shifting constants of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShiftConsts {
    pub mode: ShiftMode,
    /// A h (`ShiftCoef`, default -2, times h).
    pub coef_h: f64,
    /// `ShiftTFS` (0: no free-surface factor).
    pub tfs: f64,
    /// The dimension d (2 or 3), the bulk value of div r.
    pub dim: f64,
    /// 0.1 dp, the largest shift of a component.
    pub max_dist: f32,
    /// Boundary particles of ids below this are fixed (mode 2 tells them from moving ones).
    pub fixed_ids: u32,
}

/// A pair's share of the two sums: grad C += V_j g, div r -= V_j r_ij . g, with
/// g = grad_i W_ij; written to (gx, gy, gz, div r) in `sums`.
#[inline(always)]
pub fn shifting_pair(sums: &mut [f32; 4], vol_j: f32, r: [f32; 3], g: [f32; 3]) {
    sums[0] += vol_j * g[0];
    sums[1] += vol_j * g[1];
    sums[2] += vol_j * g[2];
    sums[3] -= vol_j * (r[0] * g[0] + r[1] * g[1] + r[2] * g[2]);
}

/// The shift of a particle of velocity `v` over a step `dt` from its sums (grad C, div r):
/// A h |v| dt grad C s, each component limited to [-0.1 dp, 0.1 dp].
#[inline(always)]
pub fn shifting_displacement(sums: &[f32; 4], v: [f32; 3], dt: f64, c: &ShiftConsts) -> [f32; 3] {
    let (vx, vy, vz) = (v[0] as f64, v[1] as f64, v[2] as f64);
    let mut umagn = dt * c.coef_h * (vx * vx + vy * vy + vz * vz).sqrt();
    if c.tfs != 0.0 {
        let divr = sums[3] as f64;
        umagn = if divr < c.tfs {
            0.0
        } else {
            umagn * (divr - c.tfs) / (c.dim - c.tfs)
        };
    }
    std::array::from_fn(|k| ((sums[k] as f64 * umagn) as f32).clamp(-c.max_dist, c.max_dist))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn consts(tfs: f64) -> ShiftConsts {
        ShiftConsts {
            mode: ShiftMode::Full,
            coef_h: -2.0 * 0.01,
            tfs,
            dim: 2.0,
            max_dist: 0.001,
            fixed_ids: 0,
        }
    }

    /// The shift runs down the concentration gradient (A < 0), in proportion to |v| dt.
    #[test]
    fn particles_move_down_the_concentration_gradient() {
        let s = [10.0, 0.0, -5.0, 2.0];
        let d = shifting_displacement(&s, [3.0, 0.0, 4.0], 1e-4, &consts(0.0));
        assert!((d[0] - (-2.0 * 0.01 * 5.0 * 1e-4 * 10.0) as f32).abs() < 1e-12);
        assert!((d[2] - (2.0 * 0.01 * 5.0 * 1e-4 * 5.0) as f32).abs() < 1e-12);
        assert_eq!(d[1], 0.0);
    }

    /// Near the free surface (div r below TFS) there is no shift; above it, the factor
    /// grows to 1 in the bulk; every component is limited to 0.1 dp.
    #[test]
    fn the_free_surface_factor_and_the_limit() {
        let c = consts(1.5);
        let v = [1.0, 0.0, 0.0];
        assert_eq!(
            shifting_displacement(&[1.0, 0.0, 0.0, 1.4], v, 1e-3, &c),
            [0.0; 3]
        );
        let half = shifting_displacement(&[1.0, 0.0, 0.0, 1.75], v, 1e-3, &c);
        let full = shifting_displacement(&[1.0, 0.0, 0.0, 2.0], v, 1e-3, &c);
        assert!((half[0] - 0.5 * full[0]).abs() < 1e-12);
        let big = shifting_displacement(&[1e6, -1e6, 0.0, 2.0], v, 1e-3, &c);
        assert_eq!((big[0], big[1]), (-0.001, 0.001));
    }

    #[test]
    fn a_pair_adds_its_volume_weighted_gradient_and_divergence() {
        let mut s = [0.0; 4];
        shifting_pair(&mut s, 2.0, [0.5, 0.0, 0.0], [-4.0, 0.0, 1.0]);
        assert_eq!(s, [-8.0, 0.0, 2.0, 4.0]);
    }
}
