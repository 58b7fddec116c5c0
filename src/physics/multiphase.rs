//! The two-phase air-water model of the seed paper (Sun et al. 2015; numerics.md Part C):
//! per-phase Tait EOS, the Colagrossi & Landrini (2003) pair form, laminar viscosity between
//! phases, and the continuum-surface-force (CSF) surface tension from a smoothed colour
//! function (Morris 2000). Every function has a CUDA twin of the same name in `cuda/sph.cu`.

use super::eos::tait_pressure;
use crate::case::Case;
use crate::case::params::ViscoKind;
use crate::case::phases::MAX_PHASES;

/// The constants of one phase (`PhaseConsts`) and of the model (`MpConsts`), shared with the
/// two-phase kernels (`cuda/sph_params.h`, through bindgen: `crate::shared`).
pub use crate::shared::{MpConsts, PhaseConsts};

impl MpConsts {
    pub fn new(case: &Case) -> Option<Self> {
        let t = case.multiphase()?;
        let c = &case.constants;
        let p = &case.params;
        let mp = &p.multiphase;
        let h = c.h;
        let dvol = c.dp.powi(c.dim() as i32);
        let gmag = c.gravity_magnitude();
        let rho0_max = t.phases.iter().map(|f| f.rho0).fold(0.0, f64::max);
        let norm = super::laminar_norm(case);
        let mut phases = [PhaseConsts::default(); MAX_PHASES];
        for (k, f) in t.phases.iter().enumerate() {
            let visco = f.visco.unwrap_or(p.visco);
            let mu = match p.visco_kind {
                ViscoKind::Laminar => visco * f.rho0 * norm,
                ViscoKind::Artificial => 0.0,
            };
            let b = f.b();
            let vb = match p.visco_kind {
                ViscoKind::Laminar => mu,
                ViscoKind::Artificial => visco,
            } * p.visco_bound_factor;
            phases[k] = PhaseConsts {
                rho0: f.rho0 as f32,
                b: b as f32,
                gamma: f.gamma as f32,
                inv_gamma: (1.0 / f.gamma) as f32,
                cs0: f.cs0 as f32,
                mass: (f.rho0 * dvol) as f32,
                visco: visco as f32,
                mu: mu as f32,
                colour: if k == 0 { 0.0 } else { 1.0 },
                cohesion_a: if f.gas {
                    (1.5 * mp.cohesion * gmag * h * rho0_max / f.rho0) as f32
                } else {
                    0.0
                },
                ddt_gz: (f.rho0 * gmag / b) as f32,
                ddt_kh_cs0: (p.ddt_value * 2.0 * h * f.cs0) as f32,
                visco_bound: vb as f32,
                _pad: [0.0; 3],
            };
        }
        let bound: Vec<u8> = case
            .blocks
            .iter()
            .zip(&t.block_phase)
            .filter(|(b, _)| b.kind.is_bound())
            .map(|(_, &ph)| ph)
            .collect();
        let bound_phase = bound.first().copied().unwrap_or(t.densest() as u8);
        let kc = super::KernelConsts::new(p.kernel, h, c.dp, c.dim());
        let w0 = match p.kernel {
            crate::case::params::KernelKind::Wendland => super::kernel::wendland_w(0.0, &kc),
            crate::case::params::KernelKind::CubicSpline => super::kernel::cubic_spline_w(0.0, &kc),
        };
        let rho_mean = t.phases.iter().map(|f| f.rho0).sum::<f64>() / t.phases.len() as f64;
        Some(MpConsts {
            csf_inv_rho_mean: if mp.density_scaled_csf {
                (1.0 / rho_mean) as f32
            } else {
                0.0
            },
            phases,
            weighted_pressure: mp.weighted_pressure as i32,
            p_background: mp.background_pressure as f32,
            eps_over_h: (mp.interface_eps / h) as f32,
            sigma: t.sigma() as f32,
            w0,
            harmonic: mp.harmonic_viscosity as i32,
            nphases: t.phases.len() as i32,
            bound_phase: bound_phase as i32,
            ddt: match p.ddt {
                crate::case::params::DensityDiffusion::None => 0,
                crate::case::params::DensityDiffusion::Molteni => 1,
                crate::case::params::DensityDiffusion::Fourtakas => 2,
                crate::case::params::DensityDiffusion::FourtakasFull => 3,
            },
        })
    }

    /// The CSF passes run only when some phase has a surface-tension coefficient.
    pub fn csf(&self) -> bool {
        self.sigma > 0.0
    }
    pub fn cs0_max(&self) -> f32 {
        self.phases[..self.nphases as usize]
            .iter()
            .map(|p| p.cs0)
            .fold(0.0, f32::max)
    }
    pub fn rho0_max(&self) -> f32 {
        self.phases[..self.nphases as usize]
            .iter()
            .map(|p| p.rho0)
            .fold(0.0, f32::max)
    }
}

/// The pressure of every particle of a snapshot: the Tait EOS of `single` (rho0, B, gamma),
/// or, in a two-phase run (`phases`: each id's phase and the model's constants), each
/// particle's phase EOS.
pub fn pressures(
    rho: &[f32],
    idp: &[u32],
    single: (f32, f32, f32),
    phases: Option<(&[u8], &MpConsts)>,
) -> Vec<f32> {
    match phases {
        Some((phase_of_id, m)) => rho
            .iter()
            .zip(idp)
            .map(|(&r, &id)| {
                phase_pressure(
                    r,
                    &m.phases[phase_of_id[id as usize] as usize],
                    m.p_background,
                )
            })
            .collect(),
        None => rho
            .iter()
            .map(|&r| crate::physics::eos::tait_pressure(r, single.0, single.1, single.2))
            .collect(),
    }
}

/// Per-phase equation of state (seed paper eq. 8; Colagrossi & Landrini 2003; Mokos et al.
/// 2015): p = B_k [(rho/rho0_k)^gamma_k - 1] + p_b - a_k rho^2, with gamma 7 (liquid) or
/// 1.4 (gas), p_b the optional background pressure and a_k the optional gas cohesion.
#[inline(always)]
pub fn phase_pressure(rho: f32, ph: &PhaseConsts, p_background: f32) -> f32 {
    tait_pressure(rho, ph.rho0, ph.b, ph.gamma) + p_background - ph.cohesion_a * rho * rho
}

/// Pressure sum of a pair of different phases with the inter-particle density-weighted
/// pressure of Hu & Adams 2006 (J. Comput. Phys. 213:844-861; Adami et al. 2010),
/// 2 p~_ij, p~_ij = (rho_i p_j + rho_j p_i) / (rho_i + rho_j), which replaces p_i + p_j in
/// the Colagrossi-Landrini term: a light particle next to a heavy one then sees about its
/// own pressure, so the jump across the interface lives on the heavy side. Equal to
/// p_i + p_j when rho_i = rho_j; symmetric in i and j, so momentum is conserved.
#[inline(always)]
pub fn interface_pair_pressure(p_i: f32, p_j: f32, rho_i: f32, rho_j: f32) -> f32 {
    2.0 * (rho_i * p_j + rho_j * p_i) / (rho_i + rho_j)
}

/// Gas-gas cohesion pair term of Mokos et al. 2015 (numerics.md C3), added to the pressure
/// factor of the Colagrossi-Landrini momentum term (which multiplies -m_j grad_i W_ij):
/// -C / (rho_i rho_j), C = 2 a rho0_gas^2.
#[inline(always)]
pub fn gas_cohesion_term(a: f32, rho0: f32, inv_rho_i: f32, inv_rho_j: f32) -> f32 {
    -2.0 * a * rho0 * rho0 * inv_rho_i * inv_rho_j
}

/// The mean that replaces mu_i + mu_j in the laminar pair term between phases: the sum itself
/// (arithmetic mean, Morris, Fox & Zhu 1997) or 4 mu_i mu_j / (mu_i + mu_j) (harmonic mean,
/// which follows the less viscous fluid at the interface).
#[inline(always)]
pub fn pair_viscosity_sum(mu_i: f32, mu_j: f32, harmonic: bool) -> f32 {
    if harmonic {
        let s = mu_i + mu_j;
        if s > 0.0 { 4.0 * mu_i * mu_j / s } else { 0.0 }
    } else {
        mu_i + mu_j
    }
}

/// Laminar viscosity between phases (Morris, Fox & Zhu 1997; the seed paper's eq. 7 with the
/// velocity difference restored, numerics.md C1-C2), the scalar that multiplies v_ij:
/// dv_i/dt += m_j (mu_i + mu_j) (r_ij . grad_i W_ij) / (rho_i rho_j (r^2 + eta^2)) v_ij.
/// For one fluid (mu = nu rho0, rho near rho0) it equals Lo & Shao's 4 nu m_j/(rho_i+rho_j).
#[inline(always)]
pub fn multiphase_laminar_factor(
    mass_j: f32,
    mu_sum: f32,
    rdotgradw: f32,
    inv_r2eta2: f32,
    inv_rho_i: f32,
    inv_rho_j: f32,
) -> f32 {
    mass_j * mu_sum * rdotgradw * inv_r2eta2 * inv_rho_i * inv_rho_j
}

/// Smoothed colour function (seed paper eq. 11; Zainali et al. 2013), a Shepard average of
/// the initial colour C-hat over the support, self term C-hat_i W(0) included:
/// C_i = (C-hat_i W(0) + sum_j C-hat_j W_ij) / (W(0) + sum_j W_ij).
#[inline(always)]
pub fn smoothed_colour(colour_i: f32, w0: f32, sum_cw: f32, sum_w: f32) -> f32 {
    (colour_i * w0 + sum_cw) / (w0 + sum_w)
}

/// Colour-gradient pair term (Morris 2000, difference form, exactly zero in a uniform
/// field): grad C_i = sum_j V_j (C_j - C_i) grad_i W_ij. Returns the scalar that multiplies
/// r_ij (grad_i W_ij = fac r_ij).
#[inline(always)]
pub fn colour_gradient_term(vol_j: f32, c_i: f32, c_j: f32, fac: f32) -> f32 {
    vol_j * (c_j - c_i) * fac
}

/// Interface normal and reliability (seed paper eq. 12; Morris 2000):
/// n = grad C / |grad C| where |grad C| > eps/h, else n = 0 and the particle is not reliable.
#[inline(always)]
pub fn interface_normal(gradc: [f32; 3], eps_over_h: f32) -> ([f32; 3], bool) {
    let g2 = gradc[0] * gradc[0] + gradc[1] * gradc[1] + gradc[2] * gradc[2];
    if g2 > eps_over_h * eps_over_h {
        let inv = 1.0 / g2.sqrt();
        ([gradc[0] * inv, gradc[1] * inv, gradc[2] * inv], true)
    } else {
        ([0.0; 3], false)
    }
}

/// Curvature pair terms (eq. 13, Morris 2000 eqs. 22-24), for a pair of reliable particles:
/// numerator V_j (n_j - n_i) . grad_i W_ij and denominator V_j W_ij of
/// kappa_i = -sum num / sum den (the renormalisation over reliable neighbours).
#[inline(always)]
pub fn curvature_terms(
    vol_j: f32,
    n_i: [f32; 3],
    n_j: [f32; 3],
    fac: f32,
    rij: [f32; 3],
    w: f32,
) -> (f32, f32) {
    let dn = (n_j[0] - n_i[0]) * rij[0] + (n_j[1] - n_i[1]) * rij[1] + (n_j[2] - n_i[2]) * rij[2];
    (vol_j * dn * fac, vol_j * w)
}

/// CSF acceleration (seed paper eqs. 9, 12, 14; Brackbill et al. 1992; Morris 2000):
/// f_sv = sigma kappa n delta with n delta = grad C, so dv_i/dt += sigma kappa_i grad C_i / rho_i.
#[inline(always)]
pub fn csf_acceleration(sigma: f32, kappa: f32, gradc: [f32; 3], inv_rho: f32) -> [f32; 3] {
    let s = sigma * kappa * inv_rho;
    [s * gradc[0], s * gradc[1], s * gradc[2]]
}

/// Capillary time-step limit (Brackbill et al. 1992; Morris 2000; numerics.md C4):
/// dt_sigma = 0.25 sqrt(rho_max h^3 / (2 pi sigma)); infinite without surface tension.
pub fn capillary_dt(rho_max: f64, h: f64, sigma: f64) -> f64 {
    if sigma > 0.0 {
        0.25 * (rho_max * h * h * h / (2.0 * std::f64::consts::PI * sigma)).sqrt()
    } else {
        f64::INFINITY
    }
}

/// Explicit viscous stability limit (Morris, Fox & Zhu 1997; numerics.md C4):
/// dt_nu = 0.125 h^2 / nu; infinite for nu = 0.
pub fn viscous_dt(h: f64, nu: f64) -> f64 {
    if nu > 0.0 {
        0.125 * h * h / nu
    } else {
        f64::INFINITY
    }
}
