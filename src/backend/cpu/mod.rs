//! The CPU backend: rayon over particles. Gather loops per target particle, except the
//! single-phase fluid-fluid pairs, computed once each in slabs that write disjoint ranges
//! ([`symmetric`]); no atomics, and results do not depend on the thread count.

use super::{Backend, Excluded, MaxZLine, PointSums, Setup, Snapshot};
use crate::case::params::{DensityDiffusion, KernelKind, StepAlgorithm, ViscoKind};
use crate::error::{Error, Result};
use crate::integrator::OutMotive;
use crate::integrator::symplectic::{symplectic_corrector, symplectic_predictor};
use crate::integrator::verlet::{verlet_displacement, verlet_velocity_density};
use crate::neighbour::cells::{CellList, for_each_forward_row, for_each_row};
use crate::physics::ddt::{self, Diffusion};
use crate::physics::eos::tait_pressure;
use crate::physics::kernel::{self, Kernel, cubic_spline_tensile_correction};
use crate::physics::viscosity::{self, Viscosity};
use crate::physics::{ALMOST_ZERO, PairConsts};
use rayon::prelude::*;

mod multiphase;
mod probes;
mod symmetric;

/// What the pair loop reads of a neighbour: 48 bytes.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub struct Particle {
    pub pos: [f64; 3],
    pub vel: [f32; 3],
    pub rho: f32,
    pub press: f32,
    /// 1/rho, computed with the pressure before each interaction.
    pub inv_rho: f32,
}

/// Velocity and density of a previous state (Verlet n-1).
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub struct VelRho {
    pub vel: [f32; 3],
    pub rho: f32,
}

/// Velocity and density at the start of a Symplectic step. The position r^n is not kept:
/// the corrector moves from r^{n+1/2} = r^n + dt/2 v^n by dt/2 v^{n+1}.
pub type PreState = VelRho;

/// Chunk of target particles per rayon task.
const CHUNK: usize = 64;

pub struct CpuBackend {
    s: Setup,
    npb: usize,
    p: Vec<Particle>,
    idp: Vec<u32>,
    /// Verlet: state n-1.
    m1: Vec<VelRho>,
    /// Symplectic: state n.
    pre: Vec<PreState>,
    ace: Vec<[f32; 3]>,
    ar: Vec<f32>,
    /// Fluid particles with a boundary neighbour (density diffusion modes 1 and 2 only).
    near_bound: Vec<u8>,
    out: Vec<u8>,
    bcells: CellList,
    fcells: CellList,
    keys: Vec<u32>,
    perm: Vec<u32>,
    scratch_p: Vec<Particle>,
    scratch_v: Vec<VelRho>,
    scratch_s: Vec<PreState>,
    scratch_i: Vec<u32>,
    time: f64,
    verlet_count: u32,
    dt_next: f64,
    excluded: Vec<Excluded>,
    dt_modif: u64,
    /// Two-phase model data; `None` for single-phase cases (no array, no pass).
    mp: Option<multiphase::MpState>,
    /// Moving bodies and the displacement applied so far.
    motion: crate::motion::Motion,
}

struct Forces {
    amax: f32,
    visc: f32,
}

impl CpuBackend {
    /// Builds the backend from particles in id order (boundary first), at time `time`.
    pub fn new(
        s: Setup,
        snap: Snapshot,
        npb: usize,
        time: f64,
        dt_next: Option<f64>,
    ) -> Result<Self> {
        let np = snap.idp.len();
        let p: Vec<Particle> = (0..np)
            .map(|i| Particle {
                pos: snap.pos[i],
                vel: snap.vel[i],
                rho: snap.rho[i],
                ..Default::default()
            })
            .collect();
        let verlet = matches!(s.step, StepAlgorithm::Verlet { .. });
        let dt0 = dt_next.unwrap_or(s.dt_ini);
        let mut b = CpuBackend {
            npb,
            m1: if verlet {
                p.iter()
                    .map(|q| VelRho {
                        vel: q.vel,
                        rho: q.rho,
                    })
                    .collect()
            } else {
                Vec::new()
            },
            pre: Vec::new(),
            ace: vec![[0.0; 3]; np],
            ar: vec![0.0; np],
            near_bound: Vec::new(),
            out: vec![0; np],
            idp: snap.idp,
            p,
            bcells: CellList::default(),
            fcells: CellList::default(),
            keys: Vec::new(),
            perm: Vec::new(),
            scratch_p: Vec::new(),
            scratch_v: Vec::new(),
            scratch_s: Vec::new(),
            scratch_i: Vec::new(),
            time,
            verlet_count: 0,
            dt_next: dt0,
            excluded: Vec::new(),
            dt_modif: 0,
            mp: None,
            motion: crate::motion::Motion::new(s.bodies.clone(), time),
            s,
        };
        if b.s.mp.is_some() {
            let phase = b
                .idp
                .iter()
                .map(|&id| b.s.phase_of_id[id as usize])
                .collect();
            b.mp = Some(multiphase::MpState::new(phase));
        }
        // Particles outside the domain at the start are excluded (Motive 1).
        for i in npb..np {
            let q = &b.p[i];
            if b.s
                .limits
                .check(
                    &q.pos,
                    &[0.0; 3],
                    b.s.limits.rho_min.max(q.rho).min(b.s.limits.rho_max),
                )
                .is_some()
            {
                b.out[i] = OutMotive::Position as u8;
            }
        }
        for i in 0..npb {
            let q = &b.p[i];
            let lim = &b.s.limits;
            let inside = (0..3).all(|k| {
                (lim.data2d && k == 1) || (q.pos[k] >= lim.map_min[k] && q.pos[k] <= lim.map_max[k])
            });
            if !inside {
                return Err(Error::Run(format!(
                    "boundary particle {} at {:?} lies outside the domain",
                    b.idp[i], q.pos
                )));
            }
        }
        b.sort_bound();
        b.sort_fluid();
        Ok(b)
    }

    fn sort_bound(&mut self) {
        let p = &self.p;
        self.bcells.sort(
            &self.s.grid,
            |i| p[i].pos,
            0..self.npb,
            &mut self.keys,
            &mut self.perm,
        );
        let perm = std::mem::take(&mut self.perm);
        gather(&mut self.p, &perm, 0, &mut self.scratch_p);
        gather(&mut self.idp, &perm, 0, &mut self.scratch_i);
        if !self.m1.is_empty() {
            gather(&mut self.m1, &perm, 0, &mut self.scratch_v);
        }
        if let Some(m) = &mut self.mp {
            gather(&mut m.phase, &perm, 0, &mut m.scratch);
        }
        // Bodies move between the Symplectic predictor and corrector: state n follows.
        if !self.pre.is_empty() {
            gather(&mut self.pre, &perm, 0, &mut self.scratch_s);
        }
        self.perm = perm;
    }

    /// Moves the bodies to their positions at time `t` (numerics.md A14): particles of a body
    /// shift by the change of its displacement and take its velocity; the boundary is then
    /// re-sorted. Nothing happens for a case without moving bodies.
    fn move_bodies(&mut self, t: f64) {
        if self.motion.is_empty() {
            return;
        }
        let steps = self.motion.steps_to(t);
        let npb = self.npb;
        self.p[..npb]
            .par_iter_mut()
            .zip(self.idp[..npb].par_iter())
            .for_each(|(q, &id)| {
                if let Some(st) = crate::motion::step_of(&steps, id) {
                    for k in 0..3 {
                        q.pos[k] += st.delta[k];
                    }
                    q.vel = st.vel;
                }
            });
        self.sort_bound();
    }

    /// Damping zones (numerics.md A16) on the fluid velocities after the update of a step.
    fn damp(&mut self, dt: f64) {
        if self.s.damping.is_empty() {
            return;
        }
        let zones = &self.s.damping;
        self.p[self.npb..].par_iter_mut().for_each(|q| {
            for z in zones {
                let f = crate::physics::damping::damping_factor(z.distance(&q.pos), z, dt);
                for k in 0..3 {
                    q.vel[k] = (q.vel[k] as f64 * f[k]) as f32;
                }
            }
        });
    }

    /// Re-sorts the fluid by cell, moving excluded particles out of the arrays first.
    fn sort_fluid(&mut self) {
        let npb = self.npb;
        if self.out[npb..].iter().any(|&o| o != 0) {
            self.remove_excluded();
        }
        let p = &self.p;
        let np = p.len();
        self.fcells.sort(
            &self.s.grid,
            |i| p[i].pos,
            npb..np,
            &mut self.keys,
            &mut self.perm,
        );
        let perm = std::mem::take(&mut self.perm);
        gather(&mut self.p, &perm, npb, &mut self.scratch_p);
        gather(&mut self.idp, &perm, npb, &mut self.scratch_i);
        if !self.m1.is_empty() {
            gather(&mut self.m1, &perm, npb, &mut self.scratch_v);
        }
        if let Some(m) = &mut self.mp {
            gather(&mut m.phase, &perm, npb, &mut m.scratch);
        }
        if !self.pre.is_empty() {
            gather(&mut self.pre, &perm, npb, &mut self.scratch_s);
        }
        self.perm = perm;
    }

    fn remove_excluded(&mut self) {
        let mut w = self.npb;
        for r in self.npb..self.p.len() {
            if self.out[r] != 0 {
                let q = self.p[r];
                self.excluded.push(Excluded {
                    idp: self.idp[r],
                    pos: q.pos,
                    vel: q.vel,
                    rho: q.rho,
                    motive: match self.out[r] {
                        1 => OutMotive::Position,
                        2 => OutMotive::Density,
                        _ => OutMotive::Movement,
                    },
                });
                continue;
            }
            self.p[w] = self.p[r];
            self.idp[w] = self.idp[r];
            if let Some(m) = &mut self.mp {
                m.phase[w] = m.phase[r];
            }
            if !self.m1.is_empty() {
                self.m1[w] = self.m1[r];
            }
            if !self.pre.is_empty() {
                self.pre[w] = self.pre[r];
            }
            w += 1;
        }
        let n = w;
        self.p.truncate(n);
        self.idp.truncate(n);
        if let Some(m) = &mut self.mp {
            m.phase.truncate(n);
        }
        self.ace.truncate(n);
        self.ar.truncate(n);
        self.near_bound.truncate(n);
        self.out.truncate(n);
        self.out.iter_mut().for_each(|o| *o = 0);
        if !self.m1.is_empty() {
            self.m1.truncate(n);
        }
        if !self.pre.is_empty() {
            self.pre.truncate(n);
        }
    }

    /// Pressure from the EOS and 1/rho for every particle, and max |v| over the fluid: one
    /// pass before the interaction.
    fn pre_interaction(&mut self) -> f64 {
        let c = self.s.pair;
        let npb = self.npb;
        if let (Some(m), Some(mc)) = (&self.mp, &self.s.mp) {
            multiphase::pressures(&mut self.p, &m.phase, mc);
            let v2 = self.p[npb..]
                .par_iter()
                .map(|q| q.vel[0] * q.vel[0] + q.vel[1] * q.vel[1] + q.vel[2] * q.vel[2])
                .reduce(|| 0.0, f32::max);
            return (v2 as f64).sqrt();
        }
        let v2 = self
            .p
            .par_iter_mut()
            .with_min_len(1024)
            .enumerate()
            .map(|(i, q)| {
                q.press = tait_pressure(q.rho, c.rho0, c.b, c.gamma);
                q.inv_rho = 1.0 / q.rho;
                if i >= npb {
                    q.vel[0] * q.vel[0] + q.vel[1] * q.vel[1] + q.vel[2] * q.vel[2]
                } else {
                    0.0
                }
            })
            .reduce(|| 0.0, f32::max);
        (v2 as f64).sqrt()
    }

    fn interaction(&mut self) -> Forces {
        if self.mp.is_some() {
            return match (self.s.kernel, self.s.data2d) {
                (KernelKind::Wendland, true) => self.interaction_mp::<kernel::Wendland, false>(),
                (KernelKind::Wendland, false) => self.interaction_mp::<kernel::Wendland, true>(),
                (KernelKind::CubicSpline, true) => {
                    self.interaction_mp::<kernel::CubicSpline, false>()
                }
                (KernelKind::CubicSpline, false) => {
                    self.interaction_mp::<kernel::CubicSpline, true>()
                }
            };
        }
        match (self.s.kernel, self.s.visco, self.s.data2d) {
            (KernelKind::Wendland, ViscoKind::Artificial, true) => {
                self.interaction_k::<kernel::Wendland, viscosity::Artificial, false>()
            }
            (KernelKind::Wendland, ViscoKind::Artificial, false) => {
                self.interaction_k::<kernel::Wendland, viscosity::Artificial, true>()
            }
            (KernelKind::Wendland, ViscoKind::Laminar, true) => {
                self.interaction_k::<kernel::Wendland, viscosity::Laminar, false>()
            }
            (KernelKind::Wendland, ViscoKind::Laminar, false) => {
                self.interaction_k::<kernel::Wendland, viscosity::Laminar, true>()
            }
            (KernelKind::CubicSpline, ViscoKind::Artificial, true) => {
                self.interaction_k::<kernel::CubicSpline, viscosity::Artificial, false>()
            }
            (KernelKind::CubicSpline, ViscoKind::Artificial, false) => {
                self.interaction_k::<kernel::CubicSpline, viscosity::Artificial, true>()
            }
            (KernelKind::CubicSpline, ViscoKind::Laminar, true) => {
                self.interaction_k::<kernel::CubicSpline, viscosity::Laminar, false>()
            }
            (KernelKind::CubicSpline, ViscoKind::Laminar, false) => {
                self.interaction_k::<kernel::CubicSpline, viscosity::Laminar, true>()
            }
        }
    }

    /// The two-phase interaction (numerics.md Part C): colour passes when a phase has
    /// surface tension, then the force pass.
    fn interaction_mp<K: Kernel, const D3: bool>(&mut self) -> Forces {
        let mut st = self.mp.take().expect("two-phase state");
        let csf = self.s.mp.as_ref().is_some_and(|m| m.csf());
        let sc = multiphase::Scene {
            p: &self.p,
            s: &self.s,
            bc: &self.bcells,
            fc: &self.fcells,
            npb: self.npb,
        };
        if csf {
            multiphase::colour_passes::<K, D3>(&mut st, &sc);
        }
        let (amax, visc) = if csf {
            multiphase::forces::<K, D3, true>(&st, &sc, &mut self.ace, &mut self.ar)
        } else {
            multiphase::forces::<K, D3, false>(&st, &sc, &mut self.ace, &mut self.ar)
        };
        self.mp = Some(st);
        Forces {
            amax: amax.sqrt(),
            visc,
        }
    }

    fn interaction_k<K: Kernel, V: Viscosity, const D3: bool>(&mut self) -> Forces {
        match self.s.ddt {
            DensityDiffusion::None => self.interaction_kvd::<K, V, ddt::NoDiffusion, D3>(),
            DensityDiffusion::Molteni => self.interaction_kvd::<K, V, ddt::Molteni, D3>(),
            DensityDiffusion::Fourtakas => self.interaction_kvd::<K, V, ddt::Fourtakas, D3>(),
            DensityDiffusion::FourtakasFull => {
                self.interaction_kvd::<K, V, ddt::FourtakasFull, D3>()
            }
        }
    }

    /// The single-phase interaction, monomorphised on kernel, viscosity, density diffusion
    /// and dimension (numerics.md A4, B6): boundary continuity in one gather pass, then the
    /// fluid: its boundary terms and the fluid-fluid pairs once each ([`symmetric`]).
    fn interaction_kvd<K: Kernel, V: Viscosity, D: Diffusion, const D3: bool>(&mut self) -> Forces {
        let npb = self.npb;
        let p = &self.p;
        let s = &self.s;
        let (bc, fc) = (&self.bcells, &self.fcells);
        if D::OFF_NEAR_BOUND {
            self.near_bound.resize(p.len(), 0);
        }
        // Boundary continuity (the boundary's slice), then the whole fluid interaction.
        let (ab, rb) = (&mut self.ace[..npb], &mut self.ar[..npb]);
        let visc_b = ab
            .par_chunks_mut(CHUNK)
            .zip(rb.par_chunks_mut(CHUNK))
            .enumerate()
            .map_init(NbBuf::new, |buf, (ci, (ach, arch))| {
                let mut vmax = 0.0f32;
                for k in 0..ach.len() {
                    let (d, v) = bound_continuity::<K, D3>(ci * CHUNK + k, p, s, fc, buf);
                    ach[k] = [0.0; 3];
                    arch[k] = d;
                    vmax = vmax.max(v);
                }
                vmax
            })
            .reduce(|| 0.0, f32::max);
        let visc_f = symmetric::fluid_interaction::<K, V, D, D3>(
            p,
            s,
            [bc, fc],
            &mut self.ace,
            &mut self.ar,
            &mut self.near_bound,
        );
        let amax = self.ace[npb..]
            .par_iter()
            .with_min_len(1024)
            .map(|a| a[0] * a[0] + a[1] * a[1] + a[2] * a[2])
            .reduce(|| 0.0, nan_max);
        Forces {
            amax: amax.sqrt(),
            visc: visc_b.max(visc_f),
        }
    }

    fn compute_dt(&mut self, f: &Forces, vmax: f64) -> Result<f64> {
        match self.s.choose_dt(f.amax as f64, vmax, f.visc as f64) {
            Ok((dt, modified)) => {
                self.dt_modif += modified as u64;
                Ok(dt)
            }
            Err(m) => Err(self.diagnose(&m)),
        }
    }

    /// Names the first particle with a non-finite acceleration, density or position.
    fn diagnose(&self, what: &str) -> Error {
        let ace: Vec<[f32; 4]> = self
            .ace
            .iter()
            .zip(&self.ar)
            .map(|(a, &d)| [a[0], a[1], a[2], d])
            .collect();
        super::diagnose_unstable(what, self.time, &self.snapshot(), &ace)
    }

    fn step_verlet(&mut self, nsteps: u32) -> Result<f64> {
        let vmax = self.pre_interaction();
        let f = self.interaction();
        let dt = self.compute_dt(&f, vmax)?;
        self.verlet_count += 1;
        let euler = self.verlet_count >= nsteps;
        if euler {
            self.verlet_count = 0;
        }
        let npb = self.npb;
        let g = self.s.gravity;
        let rho0 = self.s.rho0;
        let lim = self.s.limits;
        let (pb, pf) = self.p.split_at_mut(npb);
        let (mb, mf) = self.m1.split_at_mut(npb);
        let (arb, arf) = self.ar.split_at(npb);
        pb.par_iter_mut()
            .zip(mb.par_iter_mut())
            .zip(arb.par_iter())
            .for_each(|((q, m), &d)| {
                let prev = if euler { q.rho } else { m.rho };
                let (_, r) = verlet_velocity_density([0.0; 3], prev, [0.0; 3], d, dt, euler);
                m.rho = q.rho;
                q.rho = r.max(rho0);
            });
        pf.par_iter_mut()
            .zip(mf.par_iter_mut())
            .zip(self.ace[npb..].par_iter().zip(arf.par_iter()))
            .zip(self.out[npb..].par_iter_mut())
            .for_each(|(((q, m), (a, &d)), o)| {
                let acc = [a[0] + g[0], a[1] + g[1], a[2] + g[2]];
                let disp = verlet_displacement(q.vel, acc, dt);
                let (pv, pr) = if euler {
                    (q.vel, q.rho)
                } else {
                    (m.vel, m.rho)
                };
                let (v1, r1) = verlet_velocity_density(pv, pr, acc, d, dt, euler);
                m.vel = q.vel;
                m.rho = q.rho;
                q.vel = v1;
                q.rho = r1;
                for k in 0..3 {
                    q.pos[k] += disp[k];
                }
                if let Some(mo) = lim.check(&q.pos, &disp, r1) {
                    *o = mo as u8;
                }
            });
        self.damp(dt);
        self.move_bodies(self.time + dt);
        self.time += dt;
        self.sort_fluid();
        Ok(dt)
    }

    fn step_symplectic(&mut self) -> Result<f64> {
        let dt = self.dt_next;
        let npb = self.npb;
        let g = self.s.gravity;
        let rho0 = self.s.rho0;
        // Predictor.
        let vmax = self.pre_interaction();
        let f = self.interaction();
        let dt_pre = self.compute_dt(&f, vmax)?;
        self.pre.resize(self.p.len(), PreState::default());
        self.pre
            .par_iter_mut()
            .zip(self.p.par_iter())
            .for_each(|(s, q)| {
                *s = PreState {
                    vel: q.vel,
                    rho: q.rho,
                }
            });
        {
            let (pb, pf) = self.p.split_at_mut(npb);
            pb.par_iter_mut()
                .zip(self.ar[..npb].par_iter())
                .for_each(|(q, &d)| {
                    q.rho = (q.rho + 0.5 * dt as f32 * d).max(rho0);
                });
            pf.par_iter_mut()
                .zip(self.ace[npb..].par_iter().zip(self.ar[npb..].par_iter()))
                .for_each(|(q, (a, &d))| {
                    let acc = [a[0] + g[0], a[1] + g[1], a[2] + g[2]];
                    let (disp, v, r) = symplectic_predictor(q.vel, q.rho, acc, d, dt);
                    for k in 0..3 {
                        q.pos[k] += disp[k];
                    }
                    q.vel = v;
                    q.rho = r;
                });
        }
        self.move_bodies(self.time + 0.5 * dt);
        self.sort_fluid();
        // Corrector.
        let vmax = self.pre_interaction();
        let f = self.interaction();
        let dt_cor = self.compute_dt(&f, vmax)?;
        let lim = self.s.limits;
        {
            let (pb, pf) = self.p.split_at_mut(npb);
            pb.par_iter_mut()
                .zip(self.pre[..npb].par_iter().zip(self.ar[..npb].par_iter()))
                .for_each(|(q, (s, &d))| {
                    let eps = -d / q.rho * dt as f32;
                    q.rho = (s.rho * (2.0 - eps) / (2.0 + eps)).max(rho0);
                });
            pf.par_iter_mut()
                .zip(self.pre[npb..].par_iter())
                .zip(self.ace[npb..].par_iter().zip(self.ar[npb..].par_iter()))
                .zip(self.out[npb..].par_iter_mut())
                .for_each(|(((q, s), (a, &d)), o)| {
                    let acc = [a[0] + g[0], a[1] + g[1], a[2] + g[2]];
                    let (disp, v, r) = symplectic_corrector(s.vel, s.rho, q.rho, acc, d, dt);
                    // r^{n+1} = r^{n+1/2} + dt/2 v^{n+1}; disp is the whole step from r^n.
                    q.pos = std::array::from_fn(|k| q.pos[k] + 0.5 * dt * v[k] as f64);
                    q.vel = v;
                    q.rho = r;
                    if let Some(mo) = lim.check(&q.pos, &disp, r) {
                        *o = mo as u8;
                    }
                });
        }
        self.damp(dt);
        self.move_bodies(self.time + dt);
        self.time += dt;
        self.dt_next = if self.s.dt_fixed > 0.0 {
            self.s.dt_fixed
        } else {
            dt_pre.min(dt_cor)
        };
        self.sort_fluid();
        Ok(dt)
    }
}

/// The larger of two numbers, NaN if either is NaN (`f32::max` drops NaN): a particle whose
/// acceleration is not finite makes the time step not finite, and the run stops with a
/// diagnosis instead of losing the particle silently.
#[inline(always)]
pub(crate) fn nan_max(a: f32, b: f32) -> f32 {
    if a > b || a.is_nan() { a } else { b }
}

/// Reorders `v[base..]` by `perm` (absolute indices) through `scratch`.
fn gather<T: Copy + Default + Send + Sync>(
    v: &mut [T],
    perm: &[u32],
    base: usize,
    scratch: &mut Vec<T>,
) {
    scratch.resize(perm.len(), T::default());
    let src = &*v;
    scratch
        .par_iter_mut()
        .zip(perm.par_iter())
        .for_each(|(d, &j)| *d = src[j as usize]);
    v[base..base + perm.len()].copy_from_slice(scratch);
}

/// Neighbours of one target particle. Indices are gathered without branches (numerics.md
/// B2); the pair data of the true neighbours is then copied into structure-of-arrays lanes
/// so that the force loop runs over true neighbours only and vectorises.
struct NbBuf {
    j: [u32; NB_CAP],
    n: usize,
    d: Lanes,
}

const NB_CAP: usize = 512;
/// Lanes of the vectorised pair loop (accumulated per lane, summed in a fixed order).
const LANES: usize = 8;

/// One value per gathered neighbour, padded for the last group of lanes.
type Lane = [f32; NB_CAP + LANES];
const ZERO_LANE: Lane = [0.0; NB_CAP + LANES];

/// Pair data in structure-of-arrays form, padded to a multiple of `LANES` with pairs at
/// r = 2h, where every kernel and therefore every term is exactly zero.
struct Lanes {
    dx: Lane,
    dy: Lane,
    dz: Lane,
    r2: Lane,
    dvx: Lane,
    dvy: Lane,
    dvz: Lane,
    rho: Lane,
    press: Lane,
    inv_rho: Lane,
}

impl NbBuf {
    fn new() -> Box<Self> {
        const Z: Lane = ZERO_LANE;
        Box::new(NbBuf {
            j: [0; NB_CAP],
            n: 0,
            d: Lanes {
                dx: Z,
                dy: Z,
                dz: Z,
                r2: Z,
                dvx: Z,
                dvy: Z,
                dvz: Z,
                rho: Z,
                press: Z,
                inv_rho: Z,
            },
        })
    }

    /// Copies the pair data of the gathered neighbours of `pi` into the lanes; returns the
    /// padded count.
    #[inline(always)]
    fn fill<const D3: bool, const GEOM: bool>(
        &mut self,
        pi: &Particle,
        p: &[Particle],
        fourh2: f32,
    ) -> usize {
        let n = self.n;
        let d = &mut self.d;
        for k in 0..n {
            let pj = &p[self.j[k] as usize];
            if !GEOM {
                let (dx, dy, dz, r2) = rel::<D3>(&pi.pos, &pj.pos);
                d.dx[k] = dx;
                d.dy[k] = dy;
                d.dz[k] = dz;
                d.r2[k] = r2;
            }
            d.dvx[k] = pi.vel[0] - pj.vel[0];
            d.dvy[k] = pi.vel[1] - pj.vel[1];
            d.dvz[k] = pi.vel[2] - pj.vel[2];
            d.rho[k] = pj.rho;
            d.press[k] = pj.press;
            d.inv_rho[k] = pj.inv_rho;
        }
        let padded = n.div_ceil(LANES) * LANES;
        for k in n..padded {
            d.dx[k] = 0.0;
            d.dy[k] = 0.0;
            d.dz[k] = 0.0;
            d.r2[k] = fourh2;
            d.dvx[k] = 0.0;
            d.dvy[k] = 0.0;
            d.dvz[k] = 0.0;
            d.rho[k] = pi.rho;
            d.press[k] = 0.0;
            d.inv_rho[k] = pi.inv_rho;
        }
        padded
    }
}

/// r_ij in single precision (differences taken in double) and r^2; y is 0 in 2-D.
#[inline(always)]
fn rel<const D3: bool>(a: &[f64; 3], b: &[f64; 3]) -> (f32, f32, f32, f32) {
    let dx = (a[0] - b[0]) as f32;
    let dy = if D3 { (a[1] - b[1]) as f32 } else { 0.0 };
    let dz = (a[2] - b[2]) as f32;
    (dx, dy, dz, dx * dx + dy * dy + dz * dz)
}

/// Appends to `buf.j[n..]` the indices in `range` within 2h of `pi` (the self pair excluded),
/// without branches: every candidate is written and the count advances only on a hit. With
/// `GEOM`, r_ij and r^2 (single precision, as [`rel`]) go to the lanes as well, so that
/// [`NbBuf::fill`] need not read the positions again.
#[inline(always)]
fn gather_range<const D3: bool, const GEOM: bool>(
    pi: &[f64; 3],
    p: &[Particle],
    range: std::ops::Range<usize>,
    fourh2: f64,
    buf: &mut NbBuf,
    mut n: usize,
) -> usize {
    let start = range.start;
    for (k, pj) in p[range].iter().enumerate() {
        let dx = pi[0] - pj.pos[0];
        let dy = if D3 { pi[1] - pj.pos[1] } else { 0.0 };
        let dz = pi[2] - pj.pos[2];
        let r2 = dx * dx + dy * dy + dz * dz;
        buf.j[n] = (start + k) as u32;
        if GEOM {
            let (x, y, z) = (dx as f32, dy as f32, dz as f32);
            buf.d.dx[n] = x;
            buf.d.dy[n] = y;
            buf.d.dz[n] = z;
            buf.d.r2[n] = x * x + y * y + z * z;
        }
        n += ((r2 <= fourh2) & (r2 >= ALMOST_ZERO as f64)) as usize;
    }
    n
}

/// Collects the neighbours within 2h of `pi` in the rows around its cell and hands them to
/// `f` in batches of at most `NB_CAP`.
#[inline(always)]
fn neighbours<const D3: bool>(
    pi: &[f64; 3],
    p: &[Particle],
    s: &Setup,
    list: &CellList,
    buf: &mut NbBuf,
    f: impl FnMut(&mut NbBuf),
) {
    batched_neighbours::<D3, false, false>(pi, 0, p, s, list, buf, f)
}

/// The neighbours of `pi` in batches of at most `NB_CAP`: all of them (`FWD` false), or only
/// those `j > i` in the forward half of the stencil (`FWD` true, `pi` being particle `i` of
/// `list`'s range; see [`for_each_forward_row`]); with `GEOM`, r_ij and r^2 already in the
/// lanes (then fill them with `fill::<D3, true>`).
#[inline(always)]
fn batched_neighbours<const D3: bool, const FWD: bool, const GEOM: bool>(
    pi: &[f64; 3],
    i: usize,
    p: &[Particle],
    s: &Setup,
    list: &CellList,
    buf: &mut NbBuf,
    mut f: impl FnMut(&mut NbBuf),
) {
    let fourh2 = s.pair.fourh2 as f64;
    let mut n = 0usize;
    let mut visit = |b: usize, e: usize| {
        let mut start = b;
        while start < e {
            if e - start > NB_CAP - n && n > 0 {
                buf.n = n;
                f(buf);
                n = 0;
            }
            let end = e.min(start + NB_CAP - n);
            n = gather_range::<D3, GEOM>(pi, p, start..end, fourh2, buf, n);
            start = end;
        }
    };
    let c = s.grid.coords(pi);
    if FWD {
        for_each_forward_row(&s.grid, list, c, i, &mut visit);
    } else {
        for_each_row(&s.grid, list, c, &mut visit);
    }
    if n > 0 {
        buf.n = n;
        f(buf);
    }
}

/// Continuity of a DBC boundary particle from its fluid neighbours (numerics.md A4, A11.1):
/// drho_i/dt = rho_i sum_j m_j/rho_j v_ij . grad_i W_ij. Returns (drho/dt, max viscous-dt term).
#[inline(always)]
fn bound_continuity<K: Kernel, const D3: bool>(
    i: usize,
    p: &[Particle],
    s: &Setup,
    fc: &CellList,
    buf: &mut NbBuf,
) -> (f32, f32) {
    let c: &PairConsts = &s.pair;
    let pi = &p[i];
    let mut sum = 0.0f32;
    let mut visc = 0.0f32;
    neighbours::<D3>(&pi.pos, p, s, fc, buf, |nb| {
        let n = nb.fill::<D3, false>(pi, p, c.fourh2);
        let d = &nb.d;
        let mut bs = [0.0f32; LANES];
        let mut bv = [0.0f32; LANES];
        for c0 in (0..n).step_by(LANES) {
            let lane = |a: &Lane| -> [f32; LANES] { a[c0..c0 + LANES].try_into().unwrap() };
            let (ldx, ldy, ldz, lr2) = (lane(&d.dx), lane(&d.dy), lane(&d.dz), lane(&d.r2));
            let (lvx, lvy, lvz, linv) =
                (lane(&d.dvx), lane(&d.dvy), lane(&d.dvz), lane(&d.inv_rho));
            for l in 0..LANES {
                let fac = K::fac(lr2[l].sqrt(), &c.kernel);
                let vdotr =
                    lvx[l] * ldx[l] + if D3 { lvy[l] * ldy[l] } else { 0.0 } + lvz[l] * ldz[l];
                bs[l] += c.mass_fluid * linv[l] * fac * vdotr;
                let vt = vdotr / (lr2[l] + c.eta2);
                bv[l] = if vt > bv[l] { vt } else { bv[l] };
            }
        }
        sum += lane_sum(&bs);
        visc = visc.max(lane_max(&bv));
    });
    (pi.rho * sum, visc)
}

/// The terms of fluid particle i with its boundary neighbours: continuity, pressure
/// gradient, viscosity (numerics.md A4, A6; no density diffusion with the boundary).
/// Returns (a without gravity, drho/dt, max viscous-dt term, whether i has a boundary
/// neighbour).
#[inline(always)]
fn fluid_boundary_terms<K: Kernel, V: Viscosity, const D3: bool>(
    i: usize,
    p: &[Particle],
    s: &Setup,
    bc: &CellList,
    buf: &mut NbBuf,
) -> ([f32; 3], f32, f32, bool) {
    let c: &PairConsts = &s.pair;
    let pi = p[i];
    let mut sums = PairSums::default();
    let mut near_bound = false;
    neighbours::<D3>(&pi.pos, p, s, bc, buf, |nb| {
        near_bound |= nb.n > 0;
        let n = nb.fill::<D3, false>(&pi, p, c.fourh2);
        sums.add(boundary_pairs::<K, V, D3>(&pi, &nb.d, n, c));
    });
    (sums.acc, pi.rho * sums.cont, sums.visc, near_bound)
}

/// Partial sums of the fluid interaction over a batch of neighbours.
#[derive(Default, Clone, Copy)]
struct PairSums {
    acc: [f32; 3],
    cont: f32,
    diff: f32,
    visc: f32,
}

impl PairSums {
    #[inline(always)]
    fn add(&mut self, o: PairSums) {
        for k in 0..3 {
            self.acc[k] += o.acc[k];
        }
        self.cont += o.cont;
        self.diff += o.diff;
        self.visc = self.visc.max(o.visc);
    }
}

/// Sum of the lanes in a fixed order (deterministic).
#[inline(always)]
fn lane_sum(v: &[f32; LANES]) -> f32 {
    ((v[0] + v[4]) + (v[2] + v[6])) + ((v[1] + v[5]) + (v[3] + v[7]))
}

#[inline(always)]
fn lane_max(v: &[f32; LANES]) -> f32 {
    v.iter().copied().fold(0.0, f32::max)
}

/// The terms of fluid particle `pi` with the boundary neighbours in `d[..n]` (no density
/// diffusion with the boundary), accumulated per lane; continuity without its factor rho_i.
/// The same pair arithmetic as [`symmetric`]'s loop, written out in each: a shared inlined
/// helper (tried twice: lane groups, then scalar inputs and a struct result) gave bitwise the
/// same results but stopped the loop from vectorising (1.45-1.6x slower on the dam break).
#[inline(always)]
fn boundary_pairs<K: Kernel, V: Viscosity, const D3: bool>(
    pi: &Particle,
    d: &Lanes,
    n: usize,
    c: &PairConsts,
) -> PairSums {
    let (mass_j, vcoef) = (c.mass_bound, c.visco_bound);
    let mut ax = [0.0f32; LANES];
    let mut ay = [0.0f32; LANES];
    let mut az = [0.0f32; LANES];
    let mut cont = [0.0f32; LANES];
    let mut visc = [0.0f32; LANES];
    for c0 in (0..n).step_by(LANES) {
        // Fixed-size views: no bounds checks inside the lane loop, so it vectorises.
        let lane = |a: &Lane| -> [f32; LANES] { a[c0..c0 + LANES].try_into().unwrap() };
        let (ldx, ldy, ldz, lr2) = (lane(&d.dx), lane(&d.dy), lane(&d.dz), lane(&d.r2));
        let (lvx, lvy, lvz) = (lane(&d.dvx), lane(&d.dvy), lane(&d.dvz));
        let (lrho, lpress, linv) = (lane(&d.rho), lane(&d.press), lane(&d.inv_rho));
        for l in 0..LANES {
            let (dx, dy, dz, r2) = (ldx[l], ldy[l], ldz[l], lr2[l]);
            let r = r2.sqrt();
            let fac = K::fac(r, &c.kernel);
            let dv = [lvx[l], lvy[l], lvz[l]];
            let vdotr = dv[0] * dx + if D3 { dv[1] * dy } else { 0.0 } + dv[2] * dz;
            let inv_r2eta2 = 1.0 / (r2 + c.eta2);
            let vol_j = mass_j * linv[l];
            // Continuity (A4): rho_i sum_j V_j v_ij . grad W, rho_i applied by the caller.
            cont[l] += vol_j * fac * vdotr;
            // Pressure (A4): -m_j ((P_i + P_j)/(rho_i rho_j) + tensile + Pi_ij) grad W.
            let mut pfac = (pi.press + lpress[l]) * pi.inv_rho * linv[l];
            if K::TENSILE {
                let w = K::w(r, &c.kernel);
                pfac += cubic_spline_tensile_correction(
                    w,
                    c.kernel.w_dp,
                    pi.press,
                    pi.rho,
                    lpress[l],
                    lrho[l],
                );
            }
            let mut a = [0.0f32; 3];
            V::add(
                &mut a,
                &mut pfac,
                vcoef,
                mass_j,
                dv,
                vdotr,
                fac * r2,
                inv_r2eta2,
                pi.rho,
                lrho[l],
                c,
            );
            let sp = mass_j * pfac * fac;
            ax[l] += a[0] - sp * dx;
            if D3 {
                ay[l] += a[1] - sp * dy;
            }
            az[l] += a[2] - sp * dz;
            let vt = vdotr * inv_r2eta2;
            visc[l] = if vt > visc[l] { vt } else { visc[l] };
        }
    }
    PairSums {
        acc: [lane_sum(&ax), lane_sum(&ay), lane_sum(&az)],
        cont: lane_sum(&cont),
        diff: 0.0,
        visc: lane_max(&visc),
    }
}

impl Backend for CpuBackend {
    fn describe(&self) -> String {
        format!("CPU, {} rayon threads", rayon::current_num_threads())
    }
    fn step(&mut self) -> Result<f64> {
        match self.s.step {
            StepAlgorithm::Verlet { steps } => self.step_verlet(steps),
            StepAlgorithm::Symplectic => self.step_symplectic(),
        }
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn np(&self) -> usize {
        self.p.len()
    }
    fn snapshot(&self) -> Snapshot {
        Snapshot {
            idp: self.idp.clone(),
            pos: self.p.iter().map(|q| q.pos).collect(),
            vel: self.p.iter().map(|q| q.vel).collect(),
            rho: self.p.iter().map(|q| q.rho).collect(),
        }
    }
    fn drain_excluded(&mut self) -> Vec<Excluded> {
        std::mem::take(&mut self.excluded)
    }
    fn next_dt(&self) -> f64 {
        self.dt_next
    }
    fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        self.p.capacity() * size_of::<Particle>()
            + self.idp.capacity() * 4
            + self.m1.capacity() * size_of::<VelRho>()
            + self.pre.capacity() * size_of::<PreState>()
            + self.ace.capacity() * 12
            + self.ar.capacity() * 4
            + self.near_bound.capacity()
            + self.out.capacity()
            + (self.bcells.begin.capacity() + self.fcells.begin.capacity()) * 4
            + (self.keys.capacity() + self.perm.capacity()) * 4
            + self.scratch_p.capacity() * size_of::<Particle>()
            + self.scratch_v.capacity() * size_of::<VelRho>()
            + self.scratch_s.capacity() * size_of::<PreState>()
            + self.scratch_i.capacity() * 4
            + self.mp.as_ref().map_or(0, |m| m.bytes())
    }
    fn ncells(&self) -> usize {
        self.s.grid.ncells()
    }
    fn dt_modified(&self) -> u64 {
        self.dt_modif
    }
    fn sample_points(&mut self, points: &[[f64; 3]]) -> Result<Vec<PointSums>> {
        Ok(self.sample_points_cpu(points))
    }
    fn max_z(&mut self, lines: &[MaxZLine]) -> Result<Vec<f64>> {
        Ok(self.max_z_cpu(lines))
    }
    fn boundary_forces(&mut self, ranges: &[(u32, u32)]) -> Result<Vec<[f64; 3]>> {
        Ok(self.boundary_forces_cpu(ranges))
    }
}
