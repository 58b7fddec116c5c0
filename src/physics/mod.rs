//! Physics terms of the WCSPH formulation of DualSPHysics v5.4 (numerics.md Part A). Each
//! term is one pure function, documented with its formula and reference.

pub mod damping;
pub mod ddt;
pub mod eos;
pub mod force;
pub mod kernel;
pub mod mdbc;
pub mod multiphase;
pub mod shifting;
pub mod sps;
pub mod timestep;
pub mod viscosity;
pub mod waves;

use crate::case::Case;
pub use kernel::KernelConsts;

/// Singularity guard eta^2 = (0.1 h)^2 (numerics.md A2).
pub const ETA2_COEF: f64 = 0.01;
/// Pairs closer than this squared distance are skipped (DualSPHysics's ALMOSTZERO).
pub const ALMOST_ZERO: f32 = 1e-18;
/// A particle may move at most this fraction of a cell in one step (`MovLimit`, A12).
pub const MOV_LIMIT_COEF: f64 = 0.9;

/// The factor of the laminar viscosity: the lattice normalisation kappa of
/// [`viscosity::laminar_lattice_norm`] for laminar viscosity with `ViscoLatticeNorm` on, 1
/// otherwise (artificial viscosity's alpha is a coefficient, not an operator's scale).
pub fn laminar_norm(case: &Case) -> f64 {
    let (c, p) = (&case.constants, &case.params);
    if p.visco_kind != crate::case::params::ViscoKind::Laminar || !p.visco_lattice_norm {
        return 1.0;
    }
    let k = KernelConsts::new(p.kernel, c.h, c.dp, c.dim());
    let eta2 = ETA2_COEF * c.h * c.h;
    match p.kernel {
        crate::case::params::KernelKind::Wendland => {
            viscosity::laminar_lattice_norm::<kernel::Wendland>(&k, c.dp, c.dim(), eta2)
        }
        crate::case::params::KernelKind::CubicSpline => {
            viscosity::laminar_lattice_norm::<kernel::CubicSpline>(&k, c.dp, c.dim(), eta2)
        }
    }
}

/// Constants of the pair interaction, in single precision (numerics.md B5).
#[derive(Debug, Clone, Copy)]
pub struct PairConsts {
    pub kernel: KernelConsts,
    pub h: f32,
    pub fourh2: f32,
    pub eta2: f32,
    pub cs0: f32,
    pub rho0: f32,
    pub b: f32,
    pub gamma: f32,
    pub inv_gamma: f32,
    pub mass_fluid: f32,
    pub mass_bound: f32,
    /// Visco (alpha or nu0) for fluid-fluid pairs.
    pub visco: f32,
    /// Visco * ViscoBoundFactor for fluid-boundary pairs.
    pub visco_bound: f32,
    /// 2 delta h c0 (DDTkh * c0).
    pub ddt_kh_cs0: f32,
    /// rho0 |g_z| / B (DDTgz).
    pub ddt_gz: f32,
}

impl PairConsts {
    pub fn new(case: &Case) -> Self {
        let c = &case.constants;
        let p = &case.params;
        let h = c.h;
        let cs0 = c.cs0();
        let visco = p.visco * laminar_norm(case);
        PairConsts {
            kernel: KernelConsts::new(p.kernel, h, c.dp, c.dim()),
            h: h as f32,
            fourh2: (4.0 * h * h) as f32,
            eta2: (ETA2_COEF * h * h) as f32,
            cs0: cs0 as f32,
            rho0: c.rhop0 as f32,
            b: c.b as f32,
            gamma: c.gamma as f32,
            inv_gamma: (1.0 / c.gamma) as f32,
            mass_fluid: c.mass_fluid as f32,
            mass_bound: c.mass_bound as f32,
            visco: visco as f32,
            visco_bound: (visco * p.visco_bound_factor) as f32,
            ddt_kh_cs0: (p.ddt_value * 2.0 * h * cs0) as f32,
            ddt_gz: (c.rhop0 * c.gravity[2].abs() / c.b) as f32,
        }
    }
}
