//! Density diffusion terms (numerics.md A7).

/// Hydrostatic density difference of Fourtakas et al. 2019 (numerics.md A7):
/// rho^H_ij = rho0 [(1 + x)^(1/gamma) - 1], x = rho0 |g| z_ij / B (`ddt_gz` z_ij).
/// Evaluated by its third-order Taylor series in x, written as a cubic in z_ij,
/// rho^H = z_ij (k1 + z_ij (k2 + z_ij k3)) with the case constants of [`fourtakas_series`]
/// (three multiply-adds a pair on the GPU), branch-free so that the pair loop vectorises.
/// Since |z_ij| < 2h, |x| <= `ddt_gz` 2h, a case constant that [`HYDROSTATIC_SERIES_MAX_X`]
/// bounds (checked at start-up); there the truncation error (the x^4 term) is below 1e-7 of
/// the term itself, i.e. under float round-off.
#[inline(always)]
pub fn fourtakas_hydrostatic_density(dz: f32, k: &HydroSeries) -> f32 {
    dz * (k.k1 + dz * (k.k2 + dz * k.k3))
}

/// The coefficients of [`fourtakas_hydrostatic_density`]: with a = 1/gamma, the series
/// rho0 [a x + a (a - 1)/2 x^2 + a (a - 1)(a - 2)/6 x^3] in x = `gz` z_ij, k_n = rho0 c_n gz^n.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HydroSeries {
    pub k1: f32,
    pub k2: f32,
    pub k3: f32,
}

/// The series of [`fourtakas_hydrostatic_density`] for reference density `rho0`,
/// `gz` = rho0 |g| / B and `inv_gamma` = 1/gamma.
#[inline(always)]
pub fn fourtakas_series(rho0: f32, gz: f32, inv_gamma: f32) -> HydroSeries {
    let a = inv_gamma;
    let c2 = 0.5 * a * (a - 1.0);
    let c3 = c2 * (a - 2.0) / 3.0;
    HydroSeries {
        k1: rho0 * a * gz,
        k2: rho0 * c2 * (gz * gz),
        k3: rho0 * c3 * (gz * gz * gz),
    }
}

/// Largest |x| = rho0 |g| 2h / B for which [`fourtakas_hydrostatic_density`] is exact to
/// float precision (x^4 c4 / (x a) < 1e-7).
pub const HYDROSTATIC_SERIES_MAX_X: f64 = 5e-3;

/// Density diffusion of one pair (Molteni & Colagrossi 2009; Fourtakas et al. 2019;
/// numerics.md A7):
/// D_i += 2 delta h c0 V_j [(rho_i - rho_j) + rho^H_ij] (r_ij . grad_i W) / (r^2 + eta^2),
/// with rho^H = 0 for Molteni. `ddt_kh_cs0` = 2 delta h c0 (as `DDTkh` c0),
/// `r2fac` = r_ij . grad_i W = F r^2, `inv_r2eta2` = 1/(r^2 + eta^2).
#[inline(always)]
pub fn density_diffusion(
    ddt_kh_cs0: f32,
    vol_j: f32,
    rho_i: f32,
    rho_j: f32,
    rho_h: f32,
    r2fac: f32,
    inv_r2eta2: f32,
) -> f32 {
    ddt_kh_cs0 * vol_j * ((rho_i - rho_j) + rho_h) * r2fac * inv_r2eta2
}

/// Static dispatch over the density-diffusion mode.
pub trait Diffusion: Copy + Send + Sync + 'static {
    /// Whether the term is computed at all.
    const ON: bool;
    /// Whether a boundary neighbour switches the term off (modes 1 and 2).
    const OFF_NEAR_BOUND: bool;
    /// Whether the hydrostatic part is removed (Fourtakas).
    const HYDROSTATIC: bool;
}

#[derive(Clone, Copy)]
pub struct NoDiffusion;
#[derive(Clone, Copy)]
pub struct Molteni;
#[derive(Clone, Copy)]
pub struct Fourtakas;
#[derive(Clone, Copy)]
pub struct FourtakasFull;

impl Diffusion for NoDiffusion {
    const ON: bool = false;
    const OFF_NEAR_BOUND: bool = false;
    const HYDROSTATIC: bool = false;
}
impl Diffusion for Molteni {
    const ON: bool = true;
    const OFF_NEAR_BOUND: bool = true;
    const HYDROSTATIC: bool = false;
}
impl Diffusion for Fourtakas {
    const ON: bool = true;
    const OFF_NEAR_BOUND: bool = true;
    const HYDROSTATIC: bool = true;
}
impl Diffusion for FourtakasFull {
    const ON: bool = true;
    const OFF_NEAR_BOUND: bool = false;
    const HYDROSTATIC: bool = true;
}
