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

/// The lattice normalisation kappa of the laminar viscous operator (`ViscoLatticeNorm`, on by
/// default). Lo & Shao's term is the Brookshaw (1985) / Morris et al. (1997) Laplacian
/// nabla^2 f_i ~ 2 sum_j V_j (r_ij . grad_i W_ij) / (r^2 + eta^2) (f_i - f_j), exact in the
/// continuum but not on the particles: at the spacings SPH runs with (h = 1 to 1.5 dp) its
/// lattice sum misses the Laplacian by 2 to 5 %, an error that does not shrink with dp at a
/// fixed h / dp (Quinlan, Basa & Lastiwka 2006, Int. J. Numer. Methods Eng. 66:2064-2085,
/// doi:10.1002/nme.1617), and a steady viscous flow then runs that much too fast. The factor
///
/// kappa = d / (-sum_j V r_j^2 F(r_j) r_j^2 / (r_j^2 + eta^2)),
///
/// the sum over the nodes j != 0 of the cubic (square in 2-D) lattice of spacing `dp` within
/// 2h, V = dp^d, F the kernel's gradient factor, makes the operator exact for quadratic fields
/// on that lattice; nu0 (and each phase's viscosity) is multiplied by it. With Wendland C2 in
/// 2-D, kappa = 1.0464 at h = 1.25 dp and 1.0202 at h = sqrt(2) dp.
pub fn laminar_lattice_norm<K: super::kernel::Kernel>(
    k: &super::KernelConsts,
    dp: f64,
    dim: usize,
    eta2: f64,
) -> f64 {
    let h = k.h as f64;
    let n = (2.0 * h / dp).ceil() as i64;
    let vol = dp.powi(dim as i32);
    let ys = if dim == 3 { -n..=n } else { 0..=0 };
    let mut sum = 0.0f64;
    for i in -n..=n {
        for j in ys.clone() {
            for l in -n..=n {
                let r2 = ((i * i + j * j + l * l) as f64) * dp * dp;
                let r = r2.sqrt();
                if r2 == 0.0 || r >= 2.0 * h {
                    continue;
                }
                let fac = K::fac(r as f32, k) as f64;
                sum -= vol * r2 * fac * r2 / (r2 + eta2);
            }
        }
    }
    dim as f64 / sum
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::params::KernelKind;
    use crate::physics::KernelConsts;
    use crate::physics::kernel::{CubicSpline, Kernel, Wendland};

    /// nu nabla^2 v_x of v_x = x^2 + 3 z^2 (+ y^2 in 3-D) at the origin of a lattice by Lo &
    /// Shao's term with nu0 = kappa nu; exact: nu (2 + 6 (+ 2)).
    fn laminar_laplacian<K: Kernel>(hdp: f64, dim: usize, kappa: f64) -> f64 {
        let (dp, rho, nu) = (0.01f64, 1000.0f32, 1e-3f64);
        let h = hdp * dp;
        let k = KernelConsts::new(KernelKind::Wendland, h, dp, dim);
        let k = if K::TENSILE {
            KernelConsts::new(KernelKind::CubicSpline, h, dp, dim)
        } else {
            k
        };
        let eta2 = 0.01 * h * h;
        let mass = rho as f64 * dp.powi(dim as i32);
        let n = (2.0 * hdp).ceil() as i64;
        let mut acc = 0.0f64;
        for i in -n..=n {
            for j in if dim == 3 { -n..=n } else { 0..=0 } {
                for l in -n..=n {
                    let r = [i as f64 * dp, j as f64 * dp, l as f64 * dp];
                    let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
                    if r2 == 0.0 || r2.sqrt() >= 2.0 * h {
                        continue;
                    }
                    // r_ij = r_i - r_j with i at the origin; v_ij = v_i - v_j = -v_j.
                    let v_j = r[0] * r[0] + r[1] * r[1] + 3.0 * r[2] * r[2];
                    let rdotgradw = (K::fac(r2.sqrt() as f32, &k) as f64 * r2) as f32;
                    let s = laminar_viscosity_factor(
                        mass as f32,
                        (kappa * nu) as f32,
                        rdotgradw,
                        (1.0 / (r2 + eta2)) as f32,
                        rho,
                        rho,
                    );
                    acc += s as f64 * -v_j;
                }
            }
        }
        acc / (nu * if dim == 3 { 10.0 } else { 8.0 })
    }

    fn kappa<K: Kernel>(kind: KernelKind, hdp: f64, dim: usize) -> f64 {
        let dp = 0.01;
        let h = hdp * dp;
        laminar_lattice_norm::<K>(&KernelConsts::new(kind, h, dp, dim), dp, dim, 0.01 * h * h)
    }

    #[test]
    fn the_normalised_operator_is_exact_for_a_quadratic_field_on_the_lattice() {
        for (hdp, dim) in [
            (1.25, 2),
            (2f64.sqrt(), 2),
            (1.5, 2),
            (1.2 * 3f64.sqrt(), 3),
        ] {
            let kw = kappa::<Wendland>(KernelKind::Wendland, hdp, dim);
            let raw = laminar_laplacian::<Wendland>(hdp, dim, 1.0);
            let norm = laminar_laplacian::<Wendland>(hdp, dim, kw);
            assert!(
                (norm - 1.0).abs() < 1e-5,
                "Wendland h/dp {hdp} {dim}-D: {norm}"
            );
            assert!((raw - 1.0 / kw).abs() < 1e-5);
            let kc = kappa::<CubicSpline>(KernelKind::CubicSpline, hdp, dim);
            let norm = laminar_laplacian::<CubicSpline>(hdp, dim, kc);
            assert!(
                (norm - 1.0).abs() < 1e-5,
                "cubic h/dp {hdp} {dim}-D: {norm}"
            );
        }
    }

    #[test]
    fn the_lattice_norm_of_wendland_in_two_dimensions() {
        // Lo & Shao's operator on the lattice falls 4.4 % short at h = 1.25 dp (mdbc/02's
        // hdp), 2.0 % at h = sqrt(2) dp (coefh 1).
        let k = kappa::<Wendland>(KernelKind::Wendland, 1.25, 2);
        assert!((k - 1.0464).abs() < 1e-4, "{k}");
        let k = kappa::<Wendland>(KernelKind::Wendland, 2f64.sqrt(), 2);
        assert!((k - 1.0202).abs() < 1e-4, "{k}");
        // Far from the lattice scale only eta^2 = 0.01 h^2's deficit is left: the factor no
        // longer depends on h / dp.
        let (a, b) = (
            kappa::<Wendland>(KernelKind::Wendland, 4.0, 2),
            kappa::<Wendland>(KernelKind::Wendland, 6.0, 2),
        );
        assert!((a - b).abs() < 1e-3 && a > 1.0, "{a} {b}");
    }
}
