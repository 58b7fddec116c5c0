//! Gauge sampling on the CPU: kernel sums at points and the highest liquid particle near a
//! line, read from the cell-sorted fluid (no copy of the particle arrays).

use super::{CpuBackend, NbBuf, neighbours};
use crate::backend::{MaxZLine, PointSums, is_liquid};
use crate::case::params::KernelKind;
use crate::physics::eos::tait_pressure;
use crate::physics::kernel::{KernelConsts, wendland_w};
use crate::physics::multiphase::phase_pressure;
use rayon::prelude::*;

impl CpuBackend {
    /// (pressure, mass, liquid) of fluid particle i from its density and phase.
    fn fluid_state(&self, i: usize) -> (f32, f32, bool) {
        let q = &self.p[i];
        match (&self.mp, &self.s.mp) {
            (Some(st), Some(m)) => {
                let ph = &m.phases[st.phase[i] as usize];
                (
                    phase_pressure(q.rho, ph, m.p_background),
                    ph.mass,
                    is_liquid(ph.rho0, m.rho0_max()),
                )
            }
            _ => {
                let c = &self.s.pair;
                (
                    tait_pressure(q.rho, c.rho0, c.b, c.gamma),
                    c.mass_fluid,
                    true,
                )
            }
        }
    }

    pub(super) fn sample_points_cpu(&self, points: &[[f64; 3]]) -> Vec<PointSums> {
        let k = KernelConsts::new(
            KernelKind::Wendland,
            self.s.h,
            self.s.h,
            if self.s.data2d { 2 } else { 3 },
        );
        let fourh2 = self.s.pair.fourh2;
        points
            .par_iter()
            .map_init(NbBuf::new, |buf, pt| {
                let mut s = PointSums::default();
                let d3 = !self.s.data2d;
                let mut visit = |nb: &mut NbBuf| {
                    for &j in &nb.j[..nb.n] {
                        let j = j as usize;
                        let q = &self.p[j];
                        let dx = (pt[0] - q.pos[0]) as f32;
                        let dy = if d3 { (pt[1] - q.pos[1]) as f32 } else { 0.0 };
                        let dz = (pt[2] - q.pos[2]) as f32;
                        let r2 = dx * dx + dy * dy + dz * dz;
                        if r2 > fourh2 {
                            continue;
                        }
                        let w = wendland_w(r2.sqrt(), &k) as f64;
                        let (press, mass, liquid) = self.fluid_state(j);
                        let vw = mass as f64 / q.rho as f64 * w;
                        s.kcorr += vw;
                        s.press += vw * press as f64;
                        s.rho += vw * q.rho as f64;
                        for a in 0..3 {
                            s.vel[a] += vw * q.vel[a] as f64;
                        }
                        if liquid {
                            s.liquid_vol += vw;
                            s.liquid_mass += mass as f64 * w;
                        }
                    }
                };
                if d3 {
                    neighbours::<true>(pt, &self.p, &self.s, &self.fcells, buf, &mut visit);
                } else {
                    neighbours::<false>(pt, &self.p, &self.s, &self.fcells, buf, &mut visit);
                }
                s
            })
            .collect()
    }

    pub(super) fn max_z_cpu(&self, lines: &[MaxZLine]) -> Vec<f64> {
        let npb = self.npb;
        lines
            .iter()
            .map(|l| {
                (npb..self.p.len())
                    .into_par_iter()
                    .filter_map(|i| {
                        let q = &self.p[i];
                        let dx = q.pos[0] - l.x;
                        let dy = if self.s.data2d { 0.0 } else { q.pos[1] - l.y };
                        let near = dx * dx + dy * dy <= l.dist * l.dist
                            && q.pos[2] >= l.z0
                            && q.pos[2] <= l.z1;
                        (near && self.fluid_state(i).2).then_some(q.pos[2])
                    })
                    .reduce(|| f64::NEG_INFINITY, f64::max)
            })
            .collect()
    }
}
