//! Viscous terms (numerics.md A6). Pair functions take `inv_r2eta2` = 1/(r^2 + eta^2), which
//! the pair loop computes once and shares between viscosity, density diffusion and the
//! viscous time-step term.

/// Monaghan 1992 artificial viscosity Pi_ij (numerics.md A6.1):
/// Pi = -alpha c0 mu / rho_bar for v_ij . r_ij < 0, else 0, with
/// mu = h v_ij . r_ij / (r^2 + eta^2), rho_bar = (rho_i + rho_j)/2, c0 the reference sound
/// speed. Enters as dv_i/dt -= m_j Pi_ij grad_i W_ij.
#[inline(always)]
pub fn artificial_viscosity_pi(
    vdotr: f32,
    inv_r2eta2: f32,
    h: f32,
    c0: f32,
    alpha: f32,
    rho_i: f32,
    rho_j: f32,
) -> f32 {
    // (-2 alpha c0 h) is a case constant and v.r/(r^2 + eta^2) the viscous-dt term.
    let pi = (-2.0 * alpha * c0 * h) * (vdotr * inv_r2eta2) / (rho_i + rho_j);
    if vdotr < 0.0 { pi } else { 0.0 }
}

/// Lo & Shao 2002 laminar viscosity (numerics.md A6.2), the scalar that multiplies v_ij:
/// dv_i/dt += m_j 4 nu0 (r_ij . grad_i W_ij) / ((rho_i + rho_j)(r^2 + eta^2)) v_ij.
#[inline(always)]
pub fn laminar_viscosity_factor(
    mass_j: f32,
    nu0: f32,
    rdotgradw: f32,
    inv_r2eta2: f32,
    rho_i: f32,
    rho_j: f32,
) -> f32 {
    mass_j * 4.0 * nu0 * rdotgradw * inv_r2eta2 / (rho_i + rho_j)
}

/// Static dispatch over the viscosity treatment.
pub trait Viscosity: Copy + Send + Sync + 'static {
    /// Adds the viscous term of pair (i, j): artificial viscosity adds Pi_ij to the pressure
    /// factor `pfac` (both multiply -m_j grad W), laminar viscosity adds its vector to `acc`.
    #[allow(clippy::too_many_arguments)]
    fn add(
        acc: &mut [f32; 3],
        pfac: &mut f32,
        coef: f32,
        mass_j: f32,
        dv: [f32; 3],
        vdotr: f32,
        r2fac: f32,
        inv_r2eta2: f32,
        rho_i: f32,
        rho_j: f32,
        c: &super::PairConsts,
    );
}

#[derive(Clone, Copy)]
pub struct Artificial;
#[derive(Clone, Copy)]
pub struct Laminar;

impl Viscosity for Artificial {
    #[inline(always)]
    fn add(
        _acc: &mut [f32; 3],
        pfac: &mut f32,
        alpha: f32,
        _mass_j: f32,
        _dv: [f32; 3],
        vdotr: f32,
        _r2fac: f32,
        inv_r2eta2: f32,
        rho_i: f32,
        rho_j: f32,
        c: &super::PairConsts,
    ) {
        *pfac += artificial_viscosity_pi(vdotr, inv_r2eta2, c.h, c.cs0, alpha, rho_i, rho_j);
    }
}

impl Viscosity for Laminar {
    #[inline(always)]
    fn add(
        acc: &mut [f32; 3],
        _pfac: &mut f32,
        nu0: f32,
        mass_j: f32,
        dv: [f32; 3],
        _vdotr: f32,
        r2fac: f32,
        inv_r2eta2: f32,
        rho_i: f32,
        rho_j: f32,
        _c: &super::PairConsts,
    ) {
        let s = laminar_viscosity_factor(mass_j, nu0, r2fac, inv_r2eta2, rho_i, rho_j);
        acc[0] += s * dv[0];
        acc[1] += s * dv[1];
        acc[2] += s * dv[2];
    }
}
