//! Sub-particle-scale (SPS) turbulence, Smagorinsky form (Dalrymple & Rogers 2006, Coastal
//! Eng. 53:141-147; numerics.md A6.3), added to the laminar viscosity with
//! `ViscoTreatment = 2` as DualSPHysics 5.4 computes it:
//!
//! - each fluid particle carries tau_i / rho_i^2, the SPS stress over its density squared
//!   (zero at the start), which enters the momentum equation of a pair as
//!   dv_i/dt += m_j (tau_i/rho_i^2 + tau_j/rho_j^2) . grad_i W_ij (tau_j of fluid j only);
//! - the same pass sums the strain rate of particle i, 2S_i = -sum_j V_j (v_ij (x) grad_i W)
//!   symmetrised, over fluid and boundary neighbours;
//! - from it, once every particle has read the old stresses, the new
//!   tau/rho^2 = (2 nu' S - (2/3) k' I - (2/3) C_I Delta^2 |S|^2 I) / rho with
//!   nu' = SpsSmag |S| (SpsSmag = (2/3)(C_s Delta)^2: DualSPHysics folds the 2/3 of k into it)
//!   and k' = nu' div v, so the stress lags the velocity field by one interaction.
//!
//! Symmetric tensors are packed (xx, xy, xz, yy, yz, zz). The strain keeps DualSPHysics's
//! convention: the diagonal holds S_aa = dv_a/dx_a, the off-diagonal 2 S_ab = dv_a/dx_b +
//! dv_b/dx_a. CUDA twins (same names): cuda/sps.cuh.

/// A symmetric 3 x 3 tensor: xx, xy, xz, yy, yz, zz.
pub type Sym3 = [f32; 6];

/// Smagorinsky constant C_s and Blinn constant C_I (Dalrymple & Rogers 2006).
pub const SPS_SMAGORINSKY: f64 = 0.12;
pub const SPS_BLINN: f64 = 0.0066;

/// The model's two constants of a case (DualSPHysics's `SpsSmag`, `SpsBlin`; JSph.cpp
/// ConfigConstants): with the filter width Delta = dp sqrt(d)/d, SpsSmag = (2/3)(C_s Delta)^2
/// and SpsBlin = (2/3) C_I Delta^2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpsConsts {
    pub smag: f32,
    pub blin: f32,
}

impl SpsConsts {
    pub fn new(dp: f64, data2d: bool) -> Self {
        let d: f64 = if data2d { 2.0 } else { 3.0 };
        let delta = dp * d.sqrt() / d;
        SpsConsts {
            smag: ((2.0 / 3.0) * (SPS_SMAGORINSKY * delta).powi(2)) as f32,
            blin: ((2.0 / 3.0) * SPS_BLINN * delta * delta) as f32,
        }
    }
}

/// The SPS stress acceleration of pair (i, j): m_j (T . g) with T = tau_i/rho_i^2 +
/// tau_j/rho_j^2 (`tau_sum`) and g = grad_i W_ij.
#[inline(always)]
pub fn sps_stress_acceleration(mass_j: f32, tau_sum: &Sym3, g: [f32; 3]) -> [f32; 3] {
    let t = tau_sum;
    [
        mass_j * (t[0] * g[0] + t[1] * g[1] + t[2] * g[2]),
        mass_j * (t[1] * g[0] + t[3] * g[1] + t[4] * g[2]),
        mass_j * (t[2] * g[0] + t[4] * g[1] + t[5] * g[2]),
    ]
}

/// The pair's share of particle i's strain rate: -V_j (v_ij (x) g) symmetrised in
/// DualSPHysics's packing (diagonal dv_a/dx_a, off-diagonal the sum of both derivatives),
/// with V_j = m_j / rho_j, v_ij = v_i - v_j and g = grad_i W_ij.
#[inline(always)]
pub fn sps_strain_pair(vol_j: f32, dv: [f32; 3], g: [f32; 3]) -> Sym3 {
    let (ax, ay, az) = (-vol_j * dv[0], -vol_j * dv[1], -vol_j * dv[2]);
    [
        ax * g[0],
        ax * g[1] + ay * g[0],
        ax * g[2] + az * g[0],
        ay * g[1],
        ay * g[2] + az * g[1],
        az * g[2],
    ]
}

/// tau/rho^2 of a particle of density `rho` from its strain rate `s` (DualSPHysics's
/// `ComputeSpsTau`): |S|^2 = 2 S:S, nu' = SpsSmag |S|, k' = nu' div v,
/// tau/rho^2 = (2 nu' s_aa - k' - SpsBlin |S|^2) / rho on the diagonal and nu' s_ab / rho off it.
#[inline(always)]
pub fn sps_tau_over_rho2(s: &Sym3, rho: f32, c: &SpsConsts) -> Sym3 {
    let diag = s[0] * s[0] + s[3] * s[3] + s[5] * s[5];
    let s2 = s[1] * s[1] + s[2] * s[2] + s[4] * s[4] + diag + diag;
    let nu = c.smag * s2.sqrt();
    let k = nu * (s[0] + s[3] + s[5]);
    let iso = -(k + c.blin * s2);
    let two_nu = nu + nu;
    let inv_rho = 1.0 / rho;
    [
        inv_rho * (two_nu * s[0] + iso),
        inv_rho * (nu * s[1]),
        inv_rho * (nu * s[2]),
        inv_rho * (two_nu * s[3] + iso),
        inv_rho * (nu * s[4]),
        inv_rho * (two_nu * s[5] + iso),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn constants_follow_the_filter_width_of_the_dimension() {
        let c2 = SpsConsts::new(0.01, true);
        let c3 = SpsConsts::new(0.01, false);
        // Delta^2 = dp^2 / 2 in 2-D, dp^2 / 3 in 3-D.
        assert!((c2.smag as f64 - (2.0 / 3.0) * 0.0144 * 0.5e-4).abs() < 1e-12);
        assert!((c3.blin as f64 - (2.0 / 3.0) * 0.0066 * 1e-4 / 3.0).abs() < 1e-12);
    }

    /// A pure shear u = G z: 2S has xz = G only, |S| = G, div v = 0, so tau/rho^2 is
    /// SpsSmag G^2 / rho off the diagonal and -SpsBlin G^2 / rho on it.
    #[test]
    fn a_shear_flow_has_the_smagorinsky_stress() {
        let c = SpsConsts {
            smag: 2.0,
            blin: 0.5,
        };
        let g = 3.0f32;
        let t = sps_tau_over_rho2(&[0.0, 0.0, g, 0.0, 0.0, 0.0], 1000.0, &c);
        let nu = 2.0 * g;
        assert!((t[2] - nu * g / 1000.0).abs() < 1e-6 * t[2].abs(), "{t:?}");
        for k in [0, 3, 5] {
            assert!((t[k] + 0.5 * g * g / 1000.0).abs() < 1e-8, "{t:?}");
        }
        assert_eq!((t[1], t[4]), (0.0, 0.0));
    }

    /// The strain of a pair is what the velocity field's gradient gives: for v_j = v_i - dv
    /// the pair reports -V (dv_a g_b + dv_b g_a) off the diagonal.
    #[test]
    fn the_strain_pair_symmetrises_the_gradient() {
        let s = sps_strain_pair(2.0, [1.0, 0.0, 0.5], [0.0, 0.0, 4.0]);
        assert_eq!(s, [0.0, 0.0, -2.0 * 4.0, 0.0, 0.0, -2.0 * 0.5 * 4.0]);
        let a = sps_stress_acceleration(3.0, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0], [1.0, 0.0, 0.0]);
        assert_eq!(a, [3.0, 6.0, 9.0]);
    }
}
