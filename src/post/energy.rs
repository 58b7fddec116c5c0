//! Particle energies and vorticity of a Part file, as PartVTK's `-vars:` computes them
//! (`energy`: kinetic, potential, internal and total; `vor`).

use super::PartData;
use super::measure::FluidBins;

/// Kinetic energy of a particle, E_k = m |v|^2 / 2 [J; J/m in 2-D].
pub fn kinetic_energy(mass: f64, v: [f32; 3]) -> f64 {
    0.5 * mass * v.iter().map(|c| (*c as f64).powi(2)).sum::<f64>()
}

/// Potential energy of a particle in gravity g, E_p = -m g . (x - x0), with x0 the zero
/// position (PartVTK's `-enpotzero`, default the origin).
pub fn potential_energy(mass: f64, g: [f64; 3], x: [f64; 3], x0: [f64; 3]) -> f64 {
    -mass * (0..3).map(|k| g[k] * (x[k] - x0[k])).sum::<f64>()
}

/// Internal (elastic) energy of a particle of the weakly-compressible fluid, the work of
/// compression from the rest density: E_i = m e(rho), e(rho) = int_rho0^rho p(s) / s^2 ds,
/// with the Tait EOS p = B ((s / rho0)^gamma - 1) + p_b (numerics.md A5; p_b the two-phase
/// background pressure, 0 in one phase):
/// e = B / ((gamma - 1) rho0^gamma) (rho^(gamma - 1) - rho0^(gamma - 1)) + (B - p_b) (1/rho - 1/rho0).
pub fn tait_internal_energy(mass: f64, rho: f64, rho0: f64, b: f64, gamma: f64, p_b: f64) -> f64 {
    let e = b / ((gamma - 1.0) * rho0.powf(gamma))
        * (rho.powf(gamma - 1.0) - rho0.powf(gamma - 1.0))
        + (b - p_b) * (1.0 / rho - 1.0 / rho0);
    mass * e
}

/// The energies of every particle of `pd`: kinetic, potential (zero at `x0`), internal
/// (each particle's own EOS: its phase's in a two-phase run, the run's otherwise) and their
/// sum, with `mass(i)` each particle's mass.
pub fn energies(
    pd: &PartData,
    g: [f64; 3],
    x0: [f64; 3],
    mass: impl Fn(usize) -> f64,
) -> Vec<[f64; 4]> {
    let s = &pd.snap;
    (0..s.idp.len())
        .map(|i| {
            let m = mass(i);
            let (rho0, b, gamma, pb) = match &pd.phases {
                Some(e) => {
                    let ph = &e.consts.phases[e.phase_of_id[s.idp[i] as usize] as usize];
                    (
                        ph.rho0 as f64,
                        ph.b as f64,
                        ph.gamma as f64,
                        e.consts.p_background as f64,
                    )
                }
                None => (pd.rho0, pd.b, pd.gamma, 0.0),
            };
            let k = kinetic_energy(m, s.vel[i]);
            let p = potential_energy(m, g, s.pos[i], x0);
            let n = tait_internal_energy(m, s.rho[i] as f64, rho0, b, gamma, pb);
            [k, p, n, k + p + n]
        })
        .collect()
}

/// Vorticity of every particle of `pd`, omega_i = sum_j V_j (v_i - v_j) x grad_i W_ij over
/// the fluid neighbours j within 2h (V_j = m_j / rho_j, grad_i W_ij = F(r_ij) r_ij with the
/// Wendland kernel and the run's h; Monaghan 1992's SPH curl, which for a linear velocity field
/// is its curl, nabla x v). In 2-D only its y component,
/// about the axis normal to the x-z plane, is not zero.
pub fn vorticity(pd: &PartData) -> Vec<[f32; 3]> {
    let bins = FluidBins::new(pd);
    let s = &pd.snap;
    (0..s.idp.len())
        .map(|i| {
            let mut w = [0.0f64; 3];
            let vi = s.vel[i];
            bins.for_each_gradient(&s.pos[i], |j, r, vfac| {
                if j == i {
                    return;
                }
                let dv = [0, 1, 2].map(|k| (vi[k] - s.vel[j][k]) as f64);
                w[0] += vfac * (dv[1] * r[2] - dv[2] * r[1]);
                w[1] += vfac * (dv[2] * r[0] - dv[0] * r[2]);
                w[2] += vfac * (dv[0] * r[1] - dv[1] * r[0]);
            });
            w.map(|c| c as f32)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn energies_of_one_particle() {
        assert_eq!(kinetic_energy(2.0, [3.0, 0.0, 4.0]), 25.0);
        assert!(
            (potential_energy(1.0, [0.0, 0.0, -9.81], [0.0, 0.0, 2.0], [0.0; 3]) - 19.62).abs()
                < 1e-12
        );
        assert_eq!(
            tait_internal_energy(1.0, 1000.0, 1000.0, 1e5, 7.0, 0.0),
            0.0
        );
        // Compressed above rho0 the fluid stores energy; de/drho = p / rho^2.
        let (rho0, b, g) = (1000.0, 1.2e5, 7.0);
        let e = |r: f64| tait_internal_energy(1.0, r, rho0, b, g, 0.0);
        let r = 1010.0;
        let p = b * ((r / rho0).powf(g) - 1.0);
        let d = (e(r + 1e-3) - e(r - 1e-3)) / 2e-3;
        assert!(
            e(r) > 0.0 && (d - p / (r * r)).abs() < 1e-6 * (p / (r * r)),
            "{d} {}",
            p / (r * r)
        );
    }
}

#[cfg(test)]
mod vorticity_tests {
    use super::*;
    use crate::backend::Snapshot;

    /// A square of 2-D water particles (dp 0.01) turning rigidly at `omega` about y:
    /// v = omega (z, 0, -x).
    pub(crate) fn turning_square(omega: f32) -> PartData {
        let dp = 0.01;
        let (mut pos, mut vel) = (Vec::new(), Vec::new());
        for k in 0..40 {
            for i in 0..40 {
                let (x, z) = (i as f64 * dp, k as f64 * dp);
                pos.push([x, 0.0, z]);
                vel.push([omega * z as f32, 0.0, -omega * x as f32]);
            }
        }
        let n = pos.len();
        PartData {
            cpart: 0,
            time: 0.0,
            snap: Snapshot {
                idp: (0..n as u32).collect(),
                pos,
                vel,
                rho: vec![1000.0; n],
            },
            h: 1.2 * dp * 2f64.sqrt(),
            b: 1e5,
            rho0: 1000.0,
            gamma: 7.0,
            mass_fluid: 1000.0 * dp * dp,
            mass_bound: 1000.0 * dp * dp,
            data2d: true,
            id_limits: [0; 3],
            phases: None,
        }
    }

    #[test]
    fn a_rigid_rotation_has_twice_its_rate_as_vorticity() {
        let pd = turning_square(3.0);
        let w = vorticity(&pd);
        // Inside, away from the square's edges: omega_y = dvx/dz - dvz/dx = 2 omega.
        let centre = 20 * 40 + 20;
        assert!((w[centre][1] - 6.0).abs() < 0.01 * 6.0, "{:?}", w[centre]);
        assert!(w[centre][0].abs() < 1e-3 && w[centre][2].abs() < 1e-3);
        // Interpolated at a point between particles, as MeasureTool's vor.
        let bins = crate::post::measure::FluidBins::new(&pd);
        let s = crate::post::measure::interpolate_kc(
            &pd,
            &[[0.2049, 0.0, 0.1951]],
            &bins,
            0.5,
            Some(0.0),
            Some(&w),
        );
        assert!((s[0].vor[1] - 6.0).abs() < 0.01 * 6.0, "{:?}", s[0].vor);
    }
}
