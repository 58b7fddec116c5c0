//! The CPU backend: rayon over particles. Gather loops per target particle, except the
//! single-phase fluid-fluid pairs, computed once each in slabs that write disjoint ranges
//! ([`symmetric`]); no atomics, and results do not depend on the thread count.

use super::setup::DtRaise;
use super::{Backend, Excluded, MaxZLine, PointSums, Setup, Snapshot, StepState};
use crate::case::params::{DensityDiffusion, KernelKind, StepAlgorithm, ViscoKind};
use crate::error::{Error, Result};
use crate::integrator::OutMotive;
use crate::integrator::symplectic::{symplectic_corrector, symplectic_predictor};
use crate::integrator::verlet::{verlet_displacement, verlet_velocity_density};
use crate::neighbour::cells::CellList;
use crate::physics::ddt::{self, Diffusion};
use crate::physics::eos::tait_pressure;
use crate::physics::kernel::{self, Kernel};
use crate::physics::viscosity::{self, Viscosity};
use rayon::prelude::*;

/// Calls the pass `module::function::<K, D3>(args)` monomorphised on the case's kernel and
/// dimension (`s`: the run's `Setup`).
macro_rules! by_kernel_dim {
    ($s:expr, $m:ident :: $f:ident ( $($arg:expr),* )) => {
        match ($s.kernel, $s.data2d) {
            (KernelKind::Wendland, true) => $m::$f::<kernel::Wendland, false>($($arg),*),
            (KernelKind::Wendland, false) => $m::$f::<kernel::Wendland, true>($($arg),*),
            (KernelKind::CubicSpline, true) => $m::$f::<kernel::CubicSpline, false>($($arg),*),
            (KernelKind::CubicSpline, false) => $m::$f::<kernel::CubicSpline, true>($($arg),*),
        }
    };
}

mod boundary;
mod mdbc;
mod multiphase;
mod neighbours;
mod periodic;
mod probes;
mod shifting;
mod sps;
mod symmetric;

use boundary::bound_continuity;
use neighbours::NbBuf;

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
    scratch_u8: Vec<u8>,
    scratch_t: Vec<crate::physics::sps::Sym3>,
    time: f64,
    verlet_count: u32,
    dt_next: f64,
    excluded: Vec<Excluded>,
    dt_modif: u64,
    /// Steps whose dt was raised to DtMin by more than `DT_RAISE_FAR`.
    dt_raised_far: u64,
    /// Two-phase model data; `None` for single-phase cases (no array, no pass).
    mp: Option<multiphase::MpState>,
    /// Moving bodies and the displacement applied so far.
    motion: crate::motion::Motion,
    /// The boundary's new densities of the mDBC pass (empty without mDBC).
    mdbc_rho: Vec<f32>,
    /// mDBC2's wall state of each boundary particle, (tangential velocity, on): what the
    /// fluid's viscous terms see of it and whether it counts (empty but for `SlipMode` 2, 3).
    mdbc_wall: Vec<[f32; 4]>,
    /// The bodies' last moves (their accelerations enter mDBC2's pressure clone).
    body_steps: Vec<crate::motion::BodyStep>,
    /// 1 for a periodic copy (`periodic`), one a particle; empty without periodic boundaries.
    ghost: Vec<u8>,
    /// SPS: each particle's tau/rho^2, and the next interaction's (empty without SPS).
    tau: Vec<crate::physics::sps::Sym3>,
    tau_next: Vec<crate::physics::sps::Sym3>,
    /// Shifting: each fluid particle's shift of the step (empty without shifting).
    shift: Vec<[f32; 3]>,
}

struct Forces {
    amax: f32,
    visc: f32,
}

impl CpuBackend {
    /// Builds the backend from particles, boundary first, at time `time`; `state` is the
    /// integrator's state of a run resumed (its arrays in `snap`'s order). Particles keep
    /// their order within a cell (the sort is stable): a Part file's own order continues a run
    /// bit for bit.
    pub fn new(
        s: Setup,
        snap: Snapshot,
        npb: usize,
        time: f64,
        state: Option<StepState>,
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
        let st = state.unwrap_or(StepState {
            dt_next: s.dt_ini,
            ..Default::default()
        });
        let kept_prev = st.prev_vel.len() == np && st.prev_rho.len() == np;
        let mut b = CpuBackend {
            npb,
            m1: match (verlet, kept_prev) {
                (false, _) => Vec::new(),
                (true, true) => (0..np)
                    .map(|i| VelRho {
                        vel: st.prev_vel[i],
                        rho: st.prev_rho[i],
                    })
                    .collect(),
                (true, false) => p
                    .iter()
                    .map(|q| VelRho {
                        vel: q.vel,
                        rho: q.rho,
                    })
                    .collect(),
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
            scratch_u8: Vec::new(),
            scratch_t: Vec::new(),
            time,
            verlet_count: st.verlet_count,
            dt_next: st.dt_next,
            excluded: Vec::new(),
            dt_modif: st.dt_modified,
            dt_raised_far: 0,
            mp: None,
            motion: crate::motion::Motion::new(s.bodies.clone(), time),
            mdbc_rho: Vec::new(),
            mdbc_wall: Vec::new(),
            body_steps: Vec::new(),
            ghost: Vec::new(),
            tau: match (&s.sps, st.sps_tau.len() == np) {
                (None, _) => Vec::new(),
                (Some(_), true) => st.sps_tau.clone(),
                (Some(_), false) => vec![[0.0; 6]; np],
            },
            tau_next: Vec::new(),
            shift: Vec::new(),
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
        if b.s.periodic.is_some() {
            b.ghost = vec![0; np];
            b.rebuild_periodic();
        }
        b.sort_bound();
        b.sort_fluid();
        Ok(b)
    }

    /// The sort after an update: the fluid, and with periodic boundaries the copies rebuilt
    /// and both ranges sorted.
    fn resort(&mut self) {
        if self.s.periodic.is_some() {
            self.rebuild_periodic();
            self.sort_bound();
        }
        self.sort_fluid();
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
        let mut perm = std::mem::take(&mut self.perm);
        self.order_copies(&mut perm, 0, true);
        gather(&mut self.p, &perm, 0, &mut self.scratch_p);
        gather(&mut self.idp, &perm, 0, &mut self.scratch_i);
        if !self.ghost.is_empty() {
            gather(&mut self.ghost, &perm, 0, &mut self.scratch_u8);
        }
        if !self.tau.is_empty() {
            gather(&mut self.tau, &perm, 0, &mut self.scratch_t);
        }
        if !self.m1.is_empty() {
            gather(&mut self.m1, &perm, 0, &mut self.scratch_v);
        }
        if let Some(m) = &mut self.mp {
            gather(&mut m.phase, &perm, 0, &mut m.scratch);
        }
        // The Symplectic corrector reads the predictor's mDBC2 wall state.
        if self.mdbc_wall.len() == self.npb {
            gather(&mut self.mdbc_wall, &perm, 0, &mut Vec::new());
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
        self.body_steps = steps;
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
        let mut perm = std::mem::take(&mut self.perm);
        self.order_copies(&mut perm, npb, false);
        gather(&mut self.p, &perm, npb, &mut self.scratch_p);
        gather(&mut self.idp, &perm, npb, &mut self.scratch_i);
        if !self.ghost.is_empty() {
            gather(&mut self.ghost, &perm, npb, &mut self.scratch_u8);
        }
        if !self.tau.is_empty() {
            gather(&mut self.tau, &perm, npb, &mut self.scratch_t);
        }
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
            if self.out[r] != 0 && self.is_copy(r) {
                continue;
            }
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
            if !self.ghost.is_empty() {
                self.ghost[w] = self.ghost[r];
            }
            if !self.tau.is_empty() {
                self.tau[w] = self.tau[r];
            }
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
        if !self.ghost.is_empty() {
            self.ghost.truncate(n);
        }
        if !self.tau.is_empty() {
            self.tau.truncate(n);
        }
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

    /// The mDBC pass (numerics.md A11.2) before an interaction: the boundary particles with
    /// a ghost node take its extrapolated density. Nothing without mDBC, or before the
    /// Symplectic corrector (`corrector`) unless `MdbcCorrector` asks for it.
    fn mdbc_pass(&mut self, corrector: bool) {
        let Some(m) = &self.s.mdbc else {
            return;
        };
        if corrector && !m.corrector {
            return;
        }
        let npb = self.npb;
        self.mdbc_rho.resize(npb, f32::NAN);
        let (p, idp, s, fc) = (&self.p, &self.idp, &self.s, &self.fcells);
        let out = &mut self.mdbc_rho;
        if m.slip.mdbc2() {
            self.mdbc_wall.resize(npb, [0.0; 4]);
            let (steps, wall) = (&self.body_steps, &mut self.mdbc_wall);
            by_kernel_dim!(s, mdbc::wall_states(p, idp, s, m, steps, fc, out, wall));
            let mut wall = std::mem::take(&mut self.mdbc_wall);
            self.copy_bound_values(&mut wall);
            self.mdbc_wall = wall;
        } else {
            by_kernel_dim!(s, mdbc::ghost_densities(p, idp, s, m, fc, out));
        }
        let mut rho = std::mem::take(&mut self.mdbc_rho);
        self.copy_bound_values(&mut rho);
        self.mdbc_rho = rho;
        self.p[..npb]
            .par_iter_mut()
            .zip(self.mdbc_rho.par_iter())
            .for_each(|(q, &r)| {
                if !r.is_nan() {
                    q.rho = r;
                }
            });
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
        let amax = if self.ghost.is_empty() {
            amax
        } else {
            self.fluid_amax2()
        };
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
            &self.mdbc_wall,
            &mut self.ace,
            &mut self.ar,
            &mut self.near_bound,
        );
        if let Some(c) = self.s.sps {
            self.tau_next.resize(p.len(), [0.0; 6]);
            sps::sps_pass::<K, D3>(
                p,
                s,
                &c,
                [bc, fc],
                &self.mdbc_wall,
                npb,
                &self.tau,
                &mut self.tau_next,
                &mut self.ace,
            );
            std::mem::swap(&mut self.tau, &mut self.tau_next);
        }
        Forces {
            amax: self.fluid_amax2().sqrt(),
            visc: visc_b.max(visc_f),
        }
    }

    /// The shifting pass (numerics.md A8) for a step `dt`: every fluid particle's shift into
    /// `shift`; nothing without shifting.
    fn shifting_pass(&mut self, dt: f64) {
        let Some(c) = self.s.shifting else {
            return;
        };
        let (p, idp, s, npb) = (&self.p, &self.idp, &self.s, self.npb);
        let cells = [&self.bcells, &self.fcells];
        self.shift.resize(p.len(), [0.0; 3]);
        let out = &mut self.shift;
        let wall = &self.mdbc_wall;
        by_kernel_dim!(
            s,
            shifting::shifts(p, idp, s, &c, cells, wall, npb, dt, out)
        );
    }

    /// Adds the shifts of the step to the fluid's positions (after its update).
    fn apply_shifts(&mut self) {
        if self.shift.is_empty() {
            return;
        }
        let npb = self.npb;
        self.p[npb..]
            .par_iter_mut()
            .zip(self.shift[npb..].par_iter())
            .for_each(|(q, d)| {
                for k in 0..3 {
                    q.pos[k] += d[k] as f64;
                }
            });
    }

    /// max |a|^2 over the fluid (NaN if any is NaN), periodic copies aside: a copy at the
    /// outer edge of its band misses neighbours beyond it.
    fn fluid_amax2(&self) -> f32 {
        let npb = self.npb;
        let a2 = |a: &[f32; 3]| a[0] * a[0] + a[1] * a[1] + a[2] * a[2];
        let ace = self.ace[npb..].par_iter().with_min_len(1024);
        if self.ghost.is_empty() {
            ace.map(a2).reduce(|| 0.0, nan_max)
        } else {
            ace.zip(self.ghost[npb..].par_iter())
                .map(|(a, &g)| if g == 0 { a2(a) } else { 0.0 })
                .reduce(|| 0.0, nan_max)
        }
    }

    fn compute_dt(&mut self, f: &Forces, vmax: f64) -> Result<f64> {
        let speed2 = self.motion.speed2();
        let vmax = crate::physics::timestep::dt_speed(vmax, speed2, self.s.dt_all_particles);
        match self.s.choose_dt(f.amax as f64, vmax, f.visc as f64) {
            Ok((dt, raise)) => {
                self.dt_modif += raise.raised() as u64;
                self.dt_raised_far += (raise == DtRaise::Far) as u64;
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
            .enumerate()
            .filter(|&(i, _)| !self.is_copy(i))
            .map(|(_, (a, &d))| [a[0], a[1], a[2], d])
            .collect();
        super::diagnose_unstable(what, self.time, &self.snapshot(), &ace)
    }

    fn step_verlet(&mut self, nsteps: u32) -> Result<f64> {
        self.mdbc_pass(false);
        let vmax = self.pre_interaction();
        let f = self.interaction();
        let dt = self.compute_dt(&f, vmax)?;
        self.shifting_pass(dt);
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
        self.apply_shifts();
        self.damp(dt);
        self.move_bodies(self.time + dt);
        self.time += dt;
        self.resort();
        Ok(dt)
    }

    fn step_symplectic(&mut self) -> Result<f64> {
        let dt = self.dt_next;
        let npb = self.npb;
        let g = self.s.gravity;
        let rho0 = self.s.rho0;
        // Predictor.
        self.mdbc_pass(false);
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
        self.resort();
        // Corrector.
        self.mdbc_pass(true);
        let vmax = self.pre_interaction();
        let f = self.interaction();
        let dt_cor = self.compute_dt(&f, vmax)?;
        // Shifting in the corrector only (numerics.md A8), over the step's dt.
        self.shifting_pass(dt);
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
        self.apply_shifts();
        self.damp(dt);
        self.move_bodies(self.time + dt);
        self.time += dt;
        self.dt_next = if self.s.dt_fixed > 0.0 {
            self.s.dt_fixed
        } else {
            dt_pre.min(dt_cor)
        };
        self.resort();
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
        self.p.len() - self.ghost.iter().filter(|&&g| g != 0).count()
    }
    fn snapshot(&self) -> Snapshot {
        let real = self.real_mask();
        let keep = |i: &usize| real.as_ref().is_none_or(|m| m[*i]);
        let n = self.p.len();
        Snapshot {
            idp: (0..n).filter(keep).map(|i| self.idp[i]).collect(),
            pos: (0..n).filter(keep).map(|i| self.p[i].pos).collect(),
            vel: (0..n).filter(keep).map(|i| self.p[i].vel).collect(),
            rho: (0..n).filter(keep).map(|i| self.p[i].rho).collect(),
        }
    }
    fn drain_excluded(&mut self) -> Vec<Excluded> {
        std::mem::take(&mut self.excluded)
    }
    fn next_dt(&self) -> f64 {
        self.dt_next
    }
    fn step_state(&self) -> StepState {
        StepState {
            dt_next: self.dt_next,
            verlet_count: self.verlet_count,
            prev_vel: (0..self.m1.len())
                .filter(|&i| !self.is_copy(i))
                .map(|i| self.m1[i].vel)
                .collect(),
            prev_rho: (0..self.m1.len())
                .filter(|&i| !self.is_copy(i))
                .map(|i| self.m1[i].rho)
                .collect(),
            dt_modified: self.dt_modif,
            sps_tau: (0..self.tau.len())
                .filter(|&i| !self.is_copy(i))
                .map(|i| self.tau[i])
                .collect(),
        }
    }
    fn memory_bytes(&self) -> usize {
        use std::mem::size_of;
        self.p.len() * size_of::<Particle>()
            + self.idp.len() * 4
            + self.m1.len() * size_of::<VelRho>()
            + self.pre.len() * size_of::<PreState>()
            + self.ace.len() * 12
            + self.ar.len() * 4
            + self.near_bound.len()
            + self.out.len()
            + (self.bcells.begin.len() + self.fcells.begin.len()) * 4
            + (self.keys.len() + self.perm.len()) * 4
            + self.scratch_p.len() * size_of::<Particle>()
            + self.scratch_v.len() * size_of::<VelRho>()
            + self.scratch_s.len() * size_of::<PreState>()
            + self.scratch_i.len() * 4
            + self.mp.as_ref().map_or(0, |m| m.bytes())
            + self.mdbc_rho.len() * 4
            + self.mdbc_wall.len() * 16
            + self.ghost.len()
            + self.scratch_u8.len()
            + (self.tau.len() + self.tau_next.len() + self.scratch_t.len()) * 24
            + self.shift.len() * 12
    }
    fn ncells(&self) -> usize {
        self.s.grid.ncells()
    }
    fn dt_modified(&self) -> u64 {
        self.dt_modif
    }
    fn dt_raised_far(&self) -> u64 {
        self.dt_raised_far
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
