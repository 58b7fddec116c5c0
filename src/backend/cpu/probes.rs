//! Gauge sampling on the CPU: kernel sums at points and the highest liquid particle near a
//! line, read from the cell-sorted fluid (no copy of the particle arrays).

use super::CpuBackend;
use super::neighbours::{NbBuf, neighbours, rel};
use crate::backend::{MaxZLine, PointSums, is_liquid};
use crate::case::params::KernelKind;
use crate::physics::eos::tait_pressure;
use crate::physics::force::boundary_pressure_force;
use crate::physics::kernel::{KernelConsts, cubic_spline_fac, wendland_fac, wendland_w};
use crate::physics::multiphase::phase_pressure;
use rayon::prelude::*;

/// `rel` with the dimension chosen at run time (the gauges are not monomorphised).
fn rel_dyn(a: &[f64; 3], b: &[f64; 3], d3: bool) -> (f32, f32, f32, f32) {
    if d3 {
        rel::<true>(a, b)
    } else {
        rel::<false>(a, b)
    }
}

impl CpuBackend {
    /// Visits the fluid particles within 2h of a point (batches of candidates in `buf`).
    fn fluid_neighbours(&self, pt: &[f64; 3], buf: &mut NbBuf, visit: &mut impl FnMut(&mut NbBuf)) {
        if self.s.data2d {
            neighbours::<false>(pt, &self.p, &self.s, &self.fcells, buf, visit);
        } else {
            neighbours::<true>(pt, &self.p, &self.s, &self.fcells, buf, visit);
        }
    }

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
                        let (_, _, _, r2) = rel_dyn(pt, &q.pos, d3);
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
                self.fluid_neighbours(pt, buf, &mut visit);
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

    /// (pressure, mass) of boundary particle i from its density.
    fn bound_state(&self, i: usize) -> (f32, f32) {
        let rho = self.p[i].rho;
        match &self.s.mp {
            Some(m) => {
                let ph = &m.phases[m.bound_phase as usize];
                (phase_pressure(rho, ph, m.p_background), ph.mass)
            }
            None => {
                let c = &self.s.pair;
                (tait_pressure(rho, c.rho0, c.b, c.gamma), c.mass_bound)
            }
        }
    }

    /// Fluid pressure force on the boundary particles with ids in each range: one parallel
    /// pass over the boundary, each particle gathering its fluid neighbours.
    pub(super) fn boundary_forces_cpu(&self, ranges: &[(u32, u32)]) -> Vec<[f64; 3]> {
        let c = &self.s.pair;
        let d3 = !self.s.data2d;
        let kernel = self.s.kernel;
        let fac = move |r: f32| match kernel {
            KernelKind::Wendland => wendland_fac(r, &c.kernel),
            KernelKind::CubicSpline => cubic_spline_fac(r, &c.kernel),
        };
        let n = ranges.len();
        (0..self.npb)
            .into_par_iter()
            .filter(|&b| {
                !self.is_copy(b)
                    && ranges
                        .iter()
                        .any(|&(lo, hi)| (lo..hi).contains(&self.idp[b]))
            })
            .fold(
                || (vec![[0f64; 3]; n], NbBuf::new()),
                |(mut acc, mut buf), b| {
                    let pb = self.p[b].pos;
                    let (press_b, mass_b) = self.bound_state(b);
                    let rho_b = self.p[b].rho;
                    let mut f = [0f64; 3];
                    let mut visit = |nb: &mut NbBuf| {
                        for &j in &nb.j[..nb.n] {
                            let j = j as usize;
                            let q = &self.p[j];
                            let (dx, dy, dz, r2) = rel_dyn(&pb, &q.pos, d3);
                            if r2 > c.fourh2 || r2 < crate::physics::ALMOST_ZERO {
                                continue;
                            }
                            let (press_j, mass_j, _) = self.fluid_state(j);
                            let s = boundary_pressure_force(
                                mass_b,
                                mass_j,
                                press_b,
                                press_j,
                                rho_b,
                                q.rho,
                                fac(r2.sqrt()),
                            ) as f64;
                            f[0] += s * dx as f64;
                            f[1] += s * dy as f64;
                            f[2] += s * dz as f64;
                        }
                    };
                    self.fluid_neighbours(&pb, &mut buf, &mut visit);
                    for (k, &(lo, hi)) in ranges.iter().enumerate() {
                        if (lo..hi).contains(&self.idp[b]) {
                            for a in 0..3 {
                                acc[k][a] += f[a];
                            }
                        }
                    }
                    (acc, buf)
                },
            )
            .map(|(acc, _)| acc)
            .reduce(
                || vec![[0f64; 3]; n],
                |mut a, b| {
                    for (x, y) in a.iter_mut().zip(&b) {
                        for k in 0..3 {
                            x[k] += y[k];
                        }
                    }
                    a
                },
            )
    }
}
