//! The two-phase interaction on the CPU (numerics.md Part C), run only for cases with two or
//! more fluid phases. With surface tension it adds two neighbour passes before the force
//! pass: (1) the smoothed colour C and the interface mark, (2) the colour gradient; the
//! curvature and the CSF force are accumulated in the force pass itself.

use super::neighbours::{NbBuf, neighbours, rel};
use super::{CHUNK, Particle, nan_max};
use crate::backend::Setup;
use crate::case::params::{DensityDiffusion, ViscoKind};
use crate::neighbour::cells::CellList;
use crate::physics::ddt::{density_diffusion, fourtakas_hydrostatic_density, fourtakas_series};
use crate::physics::kernel::{Kernel, cubic_spline_tensile_correction};
use crate::physics::multiphase::{
    MpConsts, colour_gradient_term, csf_acceleration, curvature_terms, gas_cohesion_term,
    interface_normal, interface_pair_pressure, multiphase_laminar_factor, pair_viscosity_sum,
    phase_pressure, smoothed_colour,
};
use crate::physics::viscosity::artificial_viscosity_pi;
use rayon::prelude::*;

/// Per-particle data of the two-phase model, in the backend's sorted order.
///
/// The interface zone: pass 1 marks the mixed particles (both colours in the support, so
/// 0 < C < 1) while smoothing. grad C can be non-zero only where the support holds a mixed
/// particle, so pass 2 marks the zone as grad C != 0, and the CSF force is applied in that
/// zone where |grad C| > eps/h. Applying it to the mixed particles only loses the force of
/// the outer rim of the gradient (about 1.5 % of the Laplace jump at R/dp = 20).
#[derive(Default)]
pub struct MpState {
    /// Phase index (sorted with the particles).
    pub phase: Vec<u8>,
    pub scratch: Vec<u8>,
    /// Smoothed colour C and the interface mark (1 when the support holds both phases).
    colour: Vec<[f32; 2]>,
    /// grad C (xyz) and the interface-zone mark (w).
    gradc: Vec<[f32; 4]>,
}

impl MpState {
    pub fn new(phase: Vec<u8>) -> Self {
        MpState {
            phase,
            ..Default::default()
        }
    }
    pub fn bytes(&self) -> usize {
        self.phase.len() + self.scratch.len() + self.colour.len() * 8 + self.gradc.len() * 16
    }
}

/// What every pass reads: the particles (sorted, boundary first), the run constants and
/// the two cell lists.
pub struct Scene<'a> {
    pub p: &'a [Particle],
    pub s: &'a Setup,
    pub bc: &'a CellList,
    pub fc: &'a CellList,
    pub npb: usize,
}

/// Pressure from each particle's phase EOS and 1/rho.
pub fn pressures(p: &mut [Particle], phase: &[u8], m: &MpConsts) {
    p.par_iter_mut()
        .zip(phase.par_iter())
        .with_min_len(1024)
        .for_each(|(q, &ph)| {
            q.press = phase_pressure(q.rho, &m.phases[ph as usize], m.p_background);
            q.inv_rho = 1.0 / q.rho;
        });
}

/// `out[i - npb] = f(i, buf)` for every fluid particle i, in parallel chunks with one
/// neighbour buffer per chunk.
fn for_each_fluid<T: Send>(out: &mut [T], npb: usize, f: impl Fn(usize, &mut NbBuf) -> T + Sync) {
    out.par_chunks_mut(CHUNK).enumerate().for_each(|(ci, ch)| {
        let mut buf = NbBuf::new();
        for (k, o) in ch.iter_mut().enumerate() {
            *o = f(npb + ci * CHUNK + k, &mut buf);
        }
    });
}

/// Passes 1 and 2 of the CSF model for the fluid particles (boundary entries stay zero):
/// smoothed colour with the interface mark (eq. 11), then grad C (Morris 2000).
pub fn colour_passes<K: Kernel, const D3: bool>(st: &mut MpState, sc: &Scene) {
    let (p, s, fc, npb) = (sc.p, sc.s, sc.fc, sc.npb);
    let m = s.mp.as_ref().expect("two-phase constants");
    let c = &s.pair;
    let np = p.len();
    let phase = &st.phase;
    st.colour.resize(np, [0.0; 2]);
    for_each_fluid(&mut st.colour[npb..], npb, |i, buf| {
        let pi = &p[i];
        let ci_hat = m.phases[phase[i] as usize].colour;
        // Bulk particles (one colour in all candidates) have C = C-hat exactly.
        let mut other = false;
        neighbours::<D3>(&pi.pos, p, s, fc, buf, |nb| {
            other |= nb.j[..nb.n]
                .iter()
                .any(|&j| m.phases[phase[j as usize] as usize].colour != ci_hat);
        });
        if !other {
            return [ci_hat, 0.0];
        }
        let (mut scw, mut sw, mut mixed) = (0.0f32, 0.0f32, false);
        neighbours::<D3>(&pi.pos, p, s, fc, buf, |nb| {
            for &j in &nb.j[..nb.n] {
                let j = j as usize;
                let (_, _, _, r2) = rel::<D3>(&pi.pos, &p[j].pos);
                let w = K::w(r2.sqrt(), &c.kernel);
                let cj = m.phases[phase[j] as usize].colour;
                scw += cj * w;
                sw += w;
                mixed |= cj != ci_hat;
            }
        });
        [
            smoothed_colour(ci_hat, m.w0, scw, sw),
            if mixed { 1.0 } else { 0.0 },
        ]
    });
    let colour = &st.colour;
    st.gradc.resize(np, [0.0; 4]);
    for_each_fluid(&mut st.gradc[npb..], npb, |i, buf| {
        let pi = &p[i];
        let c_i = colour[i][0];
        let mut g = [0.0f32; 3];
        neighbours::<D3>(&pi.pos, p, s, fc, buf, |nb| {
            for &j in &nb.j[..nb.n] {
                let j = j as usize;
                if colour[j][0] == c_i {
                    continue; // an exact zero
                }
                let (dx, dy, dz, r2) = rel::<D3>(&pi.pos, &p[j].pos);
                let fac = K::fac(r2.sqrt(), &c.kernel);
                let vol_j = m.phases[phase[j] as usize].mass * p[j].inv_rho;
                let t = colour_gradient_term(vol_j, c_i, colour[j][0], fac);
                g[0] += t * dx;
                g[1] += t * dy;
                g[2] += t * dz;
            }
        });
        let zone = g != [0.0; 3];
        [g[0], g[1], g[2], if zone { 1.0 } else { 0.0 }]
    });
}

/// The two-phase force pass for every particle: boundary continuity, and for the fluid the
/// continuity, Colagrossi-Landrini pressure term per phase, viscosity between phases, density
/// diffusion within a phase, and (CSF) curvature and surface force. Writes (a, drho/dt) and
/// returns (max |a|^2, max viscous-dt term).
pub fn forces<K: Kernel, const D3: bool, const CSF: bool>(
    st: &MpState,
    sc: &Scene,
    ace: &mut [[f32; 3]],
    ar: &mut [f32],
) -> (f32, f32) {
    let npb = sc.npb;
    ace.par_chunks_mut(CHUNK)
        .zip(ar.par_chunks_mut(CHUNK))
        .enumerate()
        .map(|(ci, (ach, arch))| {
            let mut buf = NbBuf::new();
            let (mut amax, mut vmax) = (0.0f32, 0.0f32);
            for k in 0..ach.len() {
                let i = ci * CHUNK + k;
                let (a, d, v) = if i < npb {
                    let (d, v) = bound_continuity::<K, D3>(st, sc, i, &mut buf);
                    ([0.0; 3], d, v)
                } else {
                    fluid_forces::<K, D3, CSF>(st, sc, i, &mut buf)
                };
                ach[k] = a;
                arch[k] = d;
                if i >= npb {
                    amax = nan_max(amax, a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
                }
                vmax = vmax.max(v);
            }
            (amax, vmax)
        })
        .reduce(|| (0.0, 0.0), |a, b| (nan_max(a.0, b.0), a.1.max(b.1)))
}

/// DBC boundary continuity with the volumes of each fluid neighbour's phase.
fn bound_continuity<K: Kernel, const D3: bool>(
    st: &MpState,
    sc: &Scene,
    i: usize,
    buf: &mut NbBuf,
) -> (f32, f32) {
    let (p, s, fc) = (sc.p, sc.s, sc.fc);
    let m = s.mp.as_ref().expect("two-phase constants");
    let c = &s.pair;
    let pi = &p[i];
    let (mut sum, mut visc) = (0.0f32, 0.0f32);
    neighbours::<D3>(&pi.pos, p, s, fc, buf, |nb| {
        for &j in &nb.j[..nb.n] {
            let j = j as usize;
            let pj = &p[j];
            let (dx, dy, dz, r2) = rel::<D3>(&pi.pos, &pj.pos);
            let fac = K::fac(r2.sqrt(), &c.kernel);
            let vdotr = (pi.vel[0] - pj.vel[0]) * dx
                + if D3 {
                    (pi.vel[1] - pj.vel[1]) * dy
                } else {
                    0.0
                }
                + (pi.vel[2] - pj.vel[2]) * dz;
            sum += m.phases[st.phase[j] as usize].mass * pj.inv_rho * fac * vdotr;
            visc = visc.max(vdotr / (r2 + c.eta2));
        }
    });
    (pi.rho * sum, visc)
}

fn fluid_forces<K: Kernel, const D3: bool, const CSF: bool>(
    st: &MpState,
    sc: &Scene,
    i: usize,
    buf: &mut NbBuf,
) -> ([f32; 3], f32, f32) {
    let (p, s, bc, fc) = (sc.p, sc.s, sc.bc, sc.fc);
    let m = s.mp.as_ref().expect("two-phase constants");
    let c = &s.pair;
    let pi = p[i];
    let a_ph = st.phase[i] as usize;
    let pa = &m.phases[a_ph];
    let hydro = fourtakas_series(pa.rho0, pa.ddt_gz, pa.inv_gamma);
    let laminar = s.visco == ViscoKind::Laminar;
    let (ddt_on, ddt_hydro, ddt_off_near_bound) = match s.ddt {
        DensityDiffusion::None => (false, false, false),
        DensityDiffusion::Molteni => (true, false, true),
        DensityDiffusion::Fourtakas => (true, true, true),
        DensityDiffusion::FourtakasFull => (true, true, false),
    };
    let (n_i, rel_i, mark_i, gradc_i) = if CSF {
        let g = st.gradc[i];
        let (n, ok) = interface_normal([g[0], g[1], g[2]], m.eps_over_h);
        (n, ok, g[3] > 0.0, [g[0], g[1], g[2]])
    } else {
        ([0.0; 3], false, false, [0.0; 3])
    };
    let mut acc = [0.0f32; 3];
    let (mut cont, mut diff, mut visc) = (0.0f32, 0.0f32, 0.0f32);
    let (mut knum, mut kden) = (0.0f32, 0.0f32);
    let mut near_bound = false;
    let mut pair = |j: usize, bound: bool, near_bound: bool| {
        let pj = &p[j];
        let b_ph = if bound {
            m.bound_phase as usize
        } else {
            st.phase[j] as usize
        };
        let pb = &m.phases[b_ph];
        let (dx, dy, dz, r2) = rel::<D3>(&pi.pos, &pj.pos);
        let r = r2.sqrt();
        let fac = K::fac(r, &c.kernel);
        let dv = [
            pi.vel[0] - pj.vel[0],
            pi.vel[1] - pj.vel[1],
            pi.vel[2] - pj.vel[2],
        ];
        let vdotr = dv[0] * dx + if D3 { dv[1] * dy } else { 0.0 } + dv[2] * dz;
        let inv_r2eta2 = 1.0 / (r2 + c.eta2);
        let mass_j = pb.mass;
        let vol_j = mass_j * pj.inv_rho;
        cont += vol_j * fac * vdotr;
        let psum = if !bound && a_ph != b_ph && m.weighted_pressure != 0 {
            interface_pair_pressure(pi.press, pj.press, pi.rho, pj.rho)
        } else {
            pi.press + pj.press
        };
        let mut pfac = psum * pi.inv_rho * pj.inv_rho;
        if K::TENSILE {
            let w = K::w(r, &c.kernel);
            pfac += cubic_spline_tensile_correction(
                w,
                c.kernel.w_dp,
                pi.press,
                pi.rho,
                pj.press,
                pj.rho,
            );
        }
        if !bound && a_ph == b_ph && pa.cohesion_a > 0.0 {
            pfac += gas_cohesion_term(pa.cohesion_a, pa.rho0, pi.inv_rho, pj.inv_rho);
        }
        if laminar {
            let mu_sum = if bound {
                2.0 * pa.visco_bound
            } else {
                pair_viscosity_sum(pa.mu, pb.mu, m.harmonic != 0)
            };
            let f = multiphase_laminar_factor(
                mass_j,
                mu_sum,
                fac * r2,
                inv_r2eta2,
                pi.inv_rho,
                pj.inv_rho,
            );
            for k in 0..3 {
                acc[k] += f * dv[k];
            }
        } else {
            let (alpha, cbar) = if bound {
                (pa.visco_bound, pa.cs0)
            } else {
                (0.5 * (pa.visco + pb.visco), 0.5 * (pa.cs0 + pb.cs0))
            };
            pfac += artificial_viscosity_pi(vdotr, inv_r2eta2, c.h, cbar, alpha, pi.rho, pj.rho);
        }
        let sp = mass_j * pfac * fac;
        acc[0] -= sp * dx;
        acc[1] -= sp * dy;
        acc[2] -= sp * dz;
        visc = visc.max(vdotr * inv_r2eta2);
        if !bound && ddt_on && a_ph == b_ph && !(ddt_off_near_bound && near_bound) {
            let rho_h = if ddt_hydro {
                fourtakas_hydrostatic_density(dz, &hydro)
            } else {
                0.0
            };
            diff += density_diffusion(
                pa.ddt_kh_cs0,
                vol_j,
                pi.rho,
                pj.rho,
                rho_h,
                fac * r2,
                inv_r2eta2,
            );
        }
        if CSF && !bound && rel_i {
            let g = st.gradc[j];
            let (n_j, rel_j) = interface_normal([g[0], g[1], g[2]], m.eps_over_h);
            if rel_j {
                let w = K::w(r, &c.kernel);
                let (nu, de) = curvature_terms(vol_j, n_i, n_j, fac, [dx, dy, dz], w);
                knum += nu;
                kden += de;
            }
        }
    };
    neighbours::<D3>(&pi.pos, p, s, bc, buf, |nb| {
        near_bound |= nb.n > 0;
        for &j in &nb.j[..nb.n] {
            pair(j as usize, true, true);
        }
    });
    neighbours::<D3>(&pi.pos, p, s, fc, buf, |nb| {
        for &j in &nb.j[..nb.n] {
            pair(j as usize, false, near_bound);
        }
    });
    let mut drho = pi.rho * cont;
    if ddt_on && !(ddt_off_near_bound && near_bound) {
        drho += diff;
    }
    if CSF && rel_i && mark_i {
        // Self term of the renormalisation: V_i W(0).
        kden += pa.mass * pi.inv_rho * m.w0;
        let kappa = -knum / kden;
        let inv_rho = if m.csf_inv_rho_mean > 0.0 {
            m.csf_inv_rho_mean
        } else {
            pi.inv_rho
        };
        let f = csf_acceleration(m.sigma, kappa, gradc_i, inv_rho);
        for k in 0..3 {
            acc[k] += f[k];
        }
    }
    if !D3 {
        acc[1] = 0.0;
    }
    (acc, drho, visc)
}
