//! Device state and the step sequence of the CUDA backend (numerics.md A18, Part B): the
//! interaction passes, the dt reduction and the updates. `kernels` picks and loads the PTX
//! variants a case uses, `cells` sorts the particles by cell, `kept` keeps the fluid's cell
//! lists across passes, `flume` moves bodies, damps and samples the gauges, `memory` counts
//! what a run allocates, and `checks` runs the CUDA twins of the pair terms for `gpu-check`.
//!
//! A step, in the order it runs:
//! 1. the interaction: the pressure terms (p, 1/rho) of every particle, then one thread a
//!    fluid particle over its neighbours in the boundary's and the fluid's cell lists (a
//!    fluid particle in a cell with no boundary candidate skips the first), then the
//!    boundary's continuity; each block writes the maxima of its dt terms, which one block
//!    reduces (two-phase runs: their own kernels and a reduction over the arrays);
//! 2. dt on the host from the three maxima, which come back in one synchronous copy;
//! 3. the update (Verlet, or the Symplectic predictor and corrector, each after its own
//!    interaction), which either keeps the fluid's cell lists (`kept`: no particle can have
//!    moved farther than the skin from its listed cell) or writes the sort keys of the sort
//!    that follows (`cells::fluid_keys_in_update`);
//! 4. the sort (`cells`): a counting sort by cell over a window of cells fitted to the fluid,
//!    ordered by id within each cell so that runs repeat bit for bit, the gathers of every
//!    array, the excluded particles moved to the end and copied to the host. The boundary is
//!    sorted again when bodies move or the window changes.
//!
//! The cell grid is fixed per dimension (`cells::gpu_grid`), one kernel variant per
//! formulation is loaded (`kernels`), and the only run-time switch is `SPHYRNA_PROFILE`
//! (`PhaseTimer`: the share of each phase in `Run.out`).

/// The update kernels' last three arguments (cuda/sph.cu key_moved_fluid): the fluid's sort
/// keys, the fluid sort's counts and the blocks' fluid extents when the update keys the
/// fluid (`$keyed`, from `prepare_keyed_update`), else null pointers (`$null`, a `&0u64`).
macro_rules! keys_args {
    ($self:ident, $l:ident, $keyed:expr, $null:expr) => {
        match $keyed {
            true => $l.arg(&mut $self.key),
            false => $l.arg($null),
        };
        match $keyed {
            true => $l.arg(&mut $self.begin_f),
            false => $l.arg($null),
        };
        match $keyed {
            true => $l.arg(&mut $self.window.boxes),
            false => $l.arg($null),
        };
    };
}

/// The update kernels' last two arguments (cuda/sph.cu keep_moved_fluid): the cell-relative
/// positions and the exclusion count when the update keeps the cell lists (`$keep`, from
/// `before_update`), else null pointers.
macro_rules! keep_args {
    ($self:ident, $l:ident, $keep:expr, $null:expr) => {
        match $keep {
            true => $l.arg(&mut $self.posc).arg(&mut $self.nout),
            false => $l.arg($null).arg($null),
        };
    };
}

mod cells;
mod checks;
mod flume;
mod kept;
mod kernels;
mod memory;
mod periodic;

pub use checks::{
    gpu_damping_factors, gpu_mdbc_check, gpu_mdbc2_check, gpu_mp_pair_terms, gpu_pair_terms,
    gpu_periodic_check, gpu_shifting_check, gpu_sps_check,
};

use super::params::{DampingZones, SphParams};
use super::profile::PhaseTimer;
use crate::backend::setup::DtRaise;
use crate::backend::{Backend, Excluded, MaxZLine, PointSums, Setup, Snapshot, StepState};
use crate::case::params::StepAlgorithm;
use crate::error::{Error, Result};
use cells::{WindowState, gpu_grid, initial_window};
use cudarc::driver::{CudaContext, CudaSlice, CudaStream, LaunchConfig};
use kept::Excludes;
use kernels::Funcs;
use memory::{device_bytes, pterms_split};
use std::sync::Arc;

/// The kernels' PTX (read for their parameter lists) and the fat binary the driver loads
/// (sm_90 machine code, and the PTX for later cards: build.rs).
pub(super) static PTX: &str = include_str!(env!("SPHYRNA_PTX_PATH"));
pub(super) static FATBIN: &[u8] = include_bytes!(env!("SPHYRNA_FATBIN_PATH"));
/// Threads per block: interaction kernels (numerics.md B7) and the rest.
const BS_FORCES: u32 = 128;
const BS: u32 = 256;
const REDUCE_BLOCKS: u32 = 512;
/// Float4 elements past the particles in the position and velocity buffers: the pair loops
/// load candidate j + 1 before they test j (cuda/sph.cu `for_row_neighbours`) without
/// clamping it to the row, so the last candidate of the last row reads element np.
const POS_PAD: usize = 1;

pub(super) fn cu(e: cudarc::driver::DriverError) -> Error {
    Error::Run(format!("CUDA: {e}"))
}

/// Partials of the dt reduction: one per block of the force kernels (fluid and boundary
/// blocks of `BS_FORCES`), at least `REDUCE_BLOCKS` (reduce_dt).
fn partial_blocks(np: usize) -> usize {
    (np.div_ceil(BS_FORCES as usize) + 1).max(REDUCE_BLOCKS as usize)
}

/// `nblocks` blocks of 1024 threads: the scan's kernels and `reduce_boxes` (one block).
fn blocks_of_1024(nblocks: u32) -> LaunchConfig {
    LaunchConfig {
        grid_dim: (nblocks, 1, 1),
        block_dim: (1024, 1, 1),
        shared_mem_bytes: 0,
    }
}

fn cfg(n: usize, bs: u32) -> LaunchConfig {
    LaunchConfig {
        grid_dim: ((n as u32).div_ceil(bs).max(1), 1, 1),
        block_dim: (bs, 1, 1),
        shared_mem_bytes: 0,
    }
}

/// Device bytes a particle slot of the SPS stresses: tau and the next tau, 6 floats each.
const SPS_BYTES: usize = 48;

/// Two-phase device arrays: phase (sorted with the particles), and with surface tension the
/// smoothed colour (C, mark) and grad C.
struct MpArrays {
    consts: crate::physics::multiphase::MpConsts,
    csf: bool,
    phase: CudaSlice<u8>,
    press: CudaSlice<f32>,
    colour: CudaSlice<f32>,
    gradc: CudaSlice<f32>,
}

/// The SPS stresses (numerics.md A6.3, cuda/sps.cuh).
struct SpsArrays {
    consts: crate::physics::sps::SpsConsts,
    tau: CudaSlice<f32>,
    tau_next: CudaSlice<f32>,
}

/// The shifts of a step (numerics.md A8, cuda/shifting.cuh).
struct ShiftArrays {
    consts: crate::physics::shifting::ShiftConsts,
    shift: CudaSlice<f32>,
    /// The fluid blocks' largest shift rates (3 floats a block, as `partial`).
    partial: CudaSlice<f32>,
}

pub struct CudaBackend {
    s: Setup,
    p: SphParams,
    name: String,
    stream: Arc<CudaStream>,
    f: Funcs,
    pos: CudaSlice<f64>,
    velrho: CudaSlice<f32>,
    /// Verlet n-1 state, or the Symplectic state n (velocity and density).
    prev: CudaSlice<f32>,
    idp: CudaSlice<u32>,
    out: CudaSlice<u8>,
    /// Cell-relative positions (float4). It swaps roles with `velrho` and `prev` in the
    /// gathers, so the three have `POS_PAD` elements past the particles.
    posc: CudaSlice<f32>,
    /// Accelerations and drho/dt (float4), in a buffer of 24 bytes a particle: it is also the
    /// scratch of the position gather and swaps roles with `pos`; its last third holds the
    /// pressure terms of a single-phase interaction (`pterms_split`).
    acear: CudaSlice<f64>,
    /// Viscous-dt terms (two-phase only; the single-phase force kernels reduce them per block).
    viscdt: CudaSlice<f32>,
    key: CudaSlice<u32>,
    perm: CudaSlice<u32>,
    /// Begin of each cell's boundary and fluid particles (the counting sort's counts and
    /// cursors on the way: cuda/sph.cu scan_blocks).
    begin_b: CudaSlice<u32>,
    begin_f: CudaSlice<u32>,
    /// Whether a window cell's fluid particles have boundary candidates (cuda/sph.cu
    /// mark_near_boundary), one byte a cell of the full grid; single-phase runs only (one
    /// byte otherwise: the two-phase kernels walk the boundary cells of every particle).
    near_b: CudaSlice<u8>,
    block_sum: CudaSlice<u32>,
    partial: CudaSlice<f32>,
    result: CudaSlice<f32>,
    s_u8: CudaSlice<u8>,
    time: f64,
    verlet_count: u32,
    dt_next: f64,
    excluded: Vec<Excluded>,
    dt_modif: u64,
    /// Steps whose dt was raised to DtMin by more than `DT_RAISE_FAR`.
    dt_raised_far: u64,
    np0: usize,
    mp: Option<MpArrays>,
    /// Interaction kernels this run launches (logged at start-up).
    kernels: String,
    /// Moving bodies and the displacement applied so far; the boundary is re-sorted after
    /// each move.
    motion: crate::motion::Motion,
    damping_zones: Option<DampingZones>,
    /// The cell window of the sort, fitted to the fluid (cells.rs).
    window: WindowState,
    /// Cells of the full grid (the per-cell arrays are sized for it).
    nc_full: usize,
    /// Fluid sorts so far, those of them keyed by the update, and the updates after which the
    /// cell lists were kept instead (the profile's line).
    fluid_sorts: u64,
    keyed_sorts: u64,
    kept_sorts: u64,
    /// Sorts of `settle` before PARTs: of kept lists, and after a window refit there.
    settle_sorts: u64,
    settle_refits: u64,
    /// The skin of the kept cell lists (`kept::skin_limit`, 0: a sort after every update), and
    /// how far the fluid may have moved from its listed cells since the last sort.
    skin_max: f64,
    skin: f64,
    /// Fluid particles excluded by an update that kept the cell lists (one word).
    nout: CudaSlice<u32>,
    /// mDBC: each boundary particle's vector to its ghost node by id (3 floats each; one
    /// float without mDBC).
    ghost: CudaSlice<f32>,
    /// mDBC2 (`SlipMode` 2, 3): each boundary particle's wall state (float4: tangential
    /// velocity, on), sorted with the particles (`POS_PAD` past them, as `velrho`, with which
    /// it shares the gathers' scratch); None otherwise.
    wall: Option<CudaSlice<f32>>,
    /// The bodies' last moves (their accelerations enter mDBC2's pressure clone).
    body_steps: crate::shared::BodySteps,
    /// Particle slots of the per-particle arrays: the particles, and with periodic boundaries
    /// room for their copies (`periodic::grow` enlarges it).
    cap: usize,
    /// Periodic boundaries: the copies' flags and the rebuild's arrays (None without).
    per: Option<periodic::PeriodicState>,
    /// SPS: tau/rho^2 of every particle (6 floats) and the next interaction's, which is
    /// also the stresses' gather scratch (None without SPS).
    sps: Option<SpsArrays>,
    /// Shifting: each fluid particle's shift of the step (float4; None without shifting).
    shift: Option<ShiftArrays>,
    /// The largest shift rate of the last interaction that summed the shifting terms.
    shift_rate: f64,
    /// Device time per phase of a step by CUDA events (`SPHYRNA_PROFILE=1`, or `=sync` to
    /// wait for the stream at each phase's end; each kernel of the sort is a phase of its own).
    prof: Option<PhaseTimer>,
}

impl CudaBackend {
    pub fn new(
        s: Setup,
        snap: Snapshot,
        npb: usize,
        time: f64,
        state: Option<StepState>,
        device: usize,
    ) -> Result<Self> {
        if !super::driver_present() {
            return Err(Error::Run(
                "no CUDA driver (libcuda) on this machine; run with --cpu".into(),
            ));
        }
        let ctx = CudaContext::new(device).map_err(cu)?;
        let name = ctx.name().map_err(cu)?;
        let stream = ctx.default_stream();
        let np = snap.idp.len();
        let mut s = s;
        s.grid = gpu_grid(&s);
        // Periodic copies that cover the kept cell lists' skin (a sort does not come every
        // update).
        let skin_max = kept::skin_limit(&s, !s.bodies.is_empty());
        let s = periodic::widen_for_skin(s, skin_max);
        // Room for the periodic copies: twice those of the start, and more as they come.
        let cap = match &s.periodic {
            Some(per) => {
                let mut img = [[0.0; 3]; crate::neighbour::periodic::MAX_IMAGES];
                let n0: usize = snap
                    .pos
                    .iter()
                    .map(|&q| {
                        let w = crate::neighbour::periodic::periodic_wrap(per, q);
                        crate::neighbour::periodic::periodic_images(per, w, &mut img)
                    })
                    .sum();
                np + 2 * n0 + 1024
            }
            None => np,
        };
        let mut p = SphParams::new(&s, npb, np)?;
        let nc = p.ncells as usize;
        let (win, margins) = initial_window(&s, &snap.pos, npb, skin_max);
        p.set_window(win);
        let need = device_bytes(cap, nc, s.mp.map(|m| m.csf()))
            + s.periodic.map_or(0, |_| {
                cap * periodic::PeriodicState::bytes_per_slot(skin_max > 0.0)
            })
            + s.sps.map_or(0, |_| cap * SPS_BYTES)
            + s.shifting.map_or(0, |_| cap * 16);
        let (free, total) = cudarc::driver::result::mem_get_info().map_err(cu)?;
        if need > free {
            return Err(Error::Run(format!(
                "the case needs {} MiB of device memory, {} MiB of {} MiB are free on {name}",
                need >> 20,
                free >> 20,
                total >> 20
            )));
        }
        let (f, kernels) = Funcs::load(&ctx, &s)?;
        let pos_h: Vec<f64> = snap.pos.iter().flatten().copied().collect();
        let vr_h: Vec<f32> = (0..np)
            .flat_map(|i| [snap.vel[i][0], snap.vel[i][1], snap.vel[i][2], snap.rho[i]])
            .chain(std::iter::repeat_n(0.0, 4 * (cap - np + POS_PAD)))
            .collect();
        let state = state.unwrap_or(StepState {
            dt_next: s.dt_ini,
            ..Default::default()
        });
        // Verlet's state n-1 of a resumed run, else the state n (as at the start of a run).
        let prev_h: Vec<f32> = if state.prev_vel.len() == np && state.prev_rho.len() == np {
            (0..np)
                .flat_map(|i| {
                    let v = state.prev_vel[i];
                    [v[0], v[1], v[2], state.prev_rho[i]]
                })
                .chain(std::iter::repeat_n(0.0, 4 * (cap - np + POS_PAD)))
                .collect()
        } else {
            vr_h.clone()
        };
        let st = &stream;
        let a32 = |n: usize| st.alloc_zeros::<u32>(n.max(1)).map_err(cu);
        let af = |n: usize| st.alloc_zeros::<f32>(n.max(1)).map_err(cu);
        let perm_h: Vec<u32> = (0..cap as u32).collect();
        // The host arrays of np particles in device arrays of `cap` slots.
        let padded = |v: &[f64]| -> Vec<f64> {
            v.iter()
                .copied()
                .chain(std::iter::repeat_n(0.0, 3 * (cap - np)))
                .collect()
        };
        let idp_h: Vec<u32> = snap
            .idp
            .iter()
            .copied()
            .chain(std::iter::repeat_n(0, cap - np))
            .collect();
        let nblocks = (nc + 1).div_ceil(1024);
        let mp = match &s.mp {
            Some(m) => {
                let ph: Vec<u8> = snap
                    .idp
                    .iter()
                    .map(|&id| s.phase_of_id[id as usize])
                    .chain(std::iter::repeat_n(0, cap - np))
                    .collect();
                let csf = m.csf();
                let n_csf = if csf { cap } else { 0 };
                Some(MpArrays {
                    consts: *m,
                    csf,
                    phase: st.clone_htod(&ph).map_err(cu)?,
                    press: af(cap)?,
                    colour: af(2 * n_csf)?,
                    gradc: af(4 * n_csf)?,
                })
            }
            None => None,
        };
        let window = WindowState {
            w: win,
            full: s.grid.n,
            margins,
            bbox: st.alloc_zeros::<u32>(cells::BBOX_WORDS).map_err(cu)?,
            boxes: a32(cells::box_words(cap))?,
            extent: None,
            changes: 0,
        };
        let mut b = CudaBackend {
            window,
            nc_full: nc,
            fluid_sorts: 0,
            keyed_sorts: 0,
            kept_sorts: 0,
            settle_sorts: 0,
            settle_refits: 0,
            skin_max,
            skin: 0.0,
            nout: a32(1)?,
            mp,
            kernels,
            motion: crate::motion::Motion::new(s.bodies.clone(), time),
            damping_zones: (!s.damping.is_empty()).then(|| DampingZones::new(&s.damping)),
            pos: st.clone_htod(&padded(&pos_h)).map_err(cu)?,
            velrho: st.clone_htod(&vr_h).map_err(cu)?,
            prev: st.clone_htod(&prev_h).map_err(cu)?,
            idp: st.clone_htod(&idp_h).map_err(cu)?,
            out: st.alloc_zeros::<u8>(cap.max(1)).map_err(cu)?,
            posc: af(4 * (cap + POS_PAD))?,
            acear: st.alloc_zeros::<f64>(3 * cap.max(1)).map_err(cu)?,
            viscdt: af(if s.mp.is_some() { cap } else { 1 })?,
            key: a32(cap)?,
            perm: st.clone_htod(&perm_h).map_err(cu)?,
            begin_b: a32(nc + 2)?,
            begin_f: a32(nc + 2)?,
            near_b: st
                .alloc_zeros::<u8>(if s.mp.is_some() { 1 } else { nc.max(1) })
                .map_err(cu)?,
            block_sum: a32(nblocks)?,
            partial: af(3 * partial_blocks(cap))?,
            result: af(4)?,
            s_u8: st.alloc_zeros::<u8>(cap.max(1)).map_err(cu)?,
            ghost: match &s.mdbc {
                Some(m) => {
                    let g: Vec<f32> = m.ghost_by_id.iter().flatten().copied().collect();
                    st.clone_htod(&g).map_err(cu)?
                }
                None => af(1)?,
            },
            wall: match &s.mdbc {
                Some(m) if m.slip.mdbc2() => Some(af(4 * (cap + POS_PAD))?),
                _ => None,
            },
            body_steps: crate::shared::BodySteps::default(),
            time,
            verlet_count: state.verlet_count,
            dt_next: state.dt_next,
            excluded: Vec::new(),
            dt_modif: state.dt_modified,
            dt_raised_far: 0,
            np0: np,
            cap,
            sps: match &s.sps {
                Some(c) => {
                    let mut t: Vec<f32> = state.sps_tau.iter().flatten().copied().collect();
                    if t.len() != 6 * np {
                        t = vec![0.0; 6 * np];
                    }
                    t.resize(6 * cap.max(1), 0.0);
                    Some(SpsArrays {
                        consts: *c,
                        tau: st.clone_htod(&t).map_err(cu)?,
                        tau_next: af(6 * cap)?,
                    })
                }
                None => None,
            },
            shift: match &s.shifting {
                Some(c) => Some(ShiftArrays {
                    consts: *c,
                    shift: af(4 * cap)?,
                    partial: af(3 * partial_blocks(cap))?,
                }),
                None => None,
            },
            shift_rate: 0.0,
            per: match &s.periodic {
                Some(per) => {
                    let nids = snap.idp.iter().max().map_or(0, |&m| m as usize + 1);
                    let kept = skin_max > 0.0;
                    Some(periodic::PeriodicState::new(
                        st,
                        per.consts(),
                        cap,
                        nids,
                        kept,
                    )?)
                }
                None => None,
            },
            prof: match std::env::var_os("SPHYRNA_PROFILE") {
                Some(v) => Some(PhaseTimer::new(&stream, v == "sync")?),
                None => None,
            },
            name,
            f,
            stream,
            p,
            s,
        };
        b.sort(true, false)?;
        Ok(b)
    }

    fn np(&self) -> usize {
        self.p.np as usize
    }

    /// |g|, for the move bounds of the kept cell lists.
    fn gravity_norm(&self) -> f64 {
        self.s
            .gravity
            .iter()
            .map(|&g| (g as f64).powi(2))
            .sum::<f64>()
            .sqrt()
    }

    /// With profiling on, books the device work queued since the previous mark to `phase`.
    fn mark(&mut self, phase: &'static str) -> Result<()> {
        match self.prof.as_mut() {
            Some(p) => p.mark(&self.stream, phase),
            None => Ok(()),
        }
    }

    /// The mDBC pass (cuda/mdbc.cuh) before an interaction: nothing without mDBC, or before
    /// the Symplectic corrector (`corrector`) unless `MdbcCorrector` asks for it.
    fn mdbc_pass(&mut self, corrector: bool) -> Result<()> {
        let (Some(m), Some(f)) = (&self.s.mdbc, &self.f.mdbc) else {
            return Ok(());
        };
        let npb = self.p.npb as usize;
        if (corrector && !m.corrector) || npb == 0 {
            return Ok(());
        }
        if self.wall.is_some() {
            return self.mdbc2_pass();
        }
        let threshold = m.threshold;
        let mut l = f.args(&self.stream);
        l.arg(&self.p)
            .arg(&self.pos)
            .arg(&self.idp)
            .arg(&self.ghost)
            .arg(&self.posc)
            .arg(&self.begin_f)
            .arg(&mut self.velrho)
            .arg(&threshold);
        unsafe { l.launch(cfg(npb, BS_FORCES)) }?;
        self.copy_bound_densities()?;
        self.mark("mdbc")
    }

    /// mDBC2's pass (`SlipMode` 2, 3; cuda/mdbc.cuh `mdbc2_wall_state_*`): each boundary
    /// particle's density and wall state, its body's last acceleration in the pressure clone.
    fn mdbc2_pass(&mut self) -> Result<()> {
        let (Some(m), Some(f), Some(w)) = (&self.s.mdbc, &self.f.mdbc, self.wall.as_mut()) else {
            return Ok(());
        };
        let npb = self.p.npb as usize;
        let mode = m.slip.key() as i32;
        let mut l = f.args(&self.stream);
        l.arg(&self.p)
            .arg(&self.pos)
            .arg(&self.idp)
            .arg(&self.ghost)
            .arg(&self.posc)
            .arg(&self.begin_f)
            .arg(&mut self.velrho)
            .arg(w)
            .arg(&self.body_steps)
            .arg(&mode)
            .arg(&m.dp);
        unsafe { l.launch(cfg(npb, BS_FORCES)) }?;
        self.copy_bound_densities()?;
        self.mark("mdbc")
    }

    /// Interaction (boundary and fluid kernels) and the fused dt reduction; returns
    /// (max |a|, max |v|, max viscous-dt term).
    /// `shift`: the fluid kernel also sums each fluid particle's shifting terms (the
    /// interaction whose state the step's shift follows: every Verlet step, the Symplectic
    /// corrector).
    fn interaction(&mut self, shift: bool) -> Result<(f64, f64, f64)> {
        let npb = self.p.npb as usize;
        let nf = self.np() - npb;
        if self.mp.is_some() {
            self.interaction_mp(npb, nf)?;
            self.mark("interaction")?;
            self.reduce()
        } else {
            // The force kernels reduce the dt terms per block themselves.
            let blocks = self.interaction_single(npb, nf, shift)?;
            self.mark("interaction")?;
            let shift_blocks = match (shift, &self.shift) {
                (true, Some(_)) => nf.div_ceil(BS_FORCES as usize) as u32,
                _ => 0,
            };
            let (a, v, c) = self.reduce_partials(blocks, shift_blocks)?;
            self.sps_pass(nf)?;
            if self.per.is_none() && self.sps.is_none() {
                return Ok((a, v, c));
            }
            // Their |a| and |v| count the periodic copies, or miss the SPS term: those of
            // the particles alone, with it.
            let (a, v, _) = self.reduce()?;
            Ok((a, v, c))
        }
    }

    /// The two-phase kernels (numerics.md Part C): with surface tension the colour and
    /// colour-gradient passes, then boundary continuity and the two-phase forces.
    fn interaction_mp(&mut self, npb: usize, nf: usize) -> Result<()> {
        let st = self.stream.clone();
        let (Some(m), Some(f)) = (self.mp.as_mut(), self.f.mp.as_ref()) else {
            return Ok(());
        };
        let c = m.consts;
        let mut l = f.press.args(&st);
        l.arg(&self.p)
            .arg(&c)
            .arg(&self.velrho)
            .arg(&m.phase)
            .arg(&mut m.press);
        unsafe { l.launch(cfg(npb + nf, BS)) }?;
        if m.csf && nf > 0 {
            let mut l = f.colour.args(&st);
            l.arg(&self.p)
                .arg(&c)
                .arg(&self.posc)
                .arg(&m.phase)
                .arg(&self.begin_f)
                .arg(&mut m.colour);
            unsafe { l.launch(cfg(nf, BS_FORCES)) }?;
            let mut l = f.gradient.args(&st);
            l.arg(&self.p)
                .arg(&c)
                .arg(&self.posc)
                .arg(&self.velrho)
                .arg(&m.phase)
                .arg(&self.begin_f)
                .arg(&m.colour)
                .arg(&mut m.gradc);
            unsafe { l.launch(cfg(nf, BS_FORCES)) }?;
        }
        if npb > 0 {
            let mut l = f.bound.args(&st);
            l.arg(&self.p)
                .arg(&c)
                .arg(&self.posc)
                .arg(&self.velrho)
                .arg(&m.phase)
                .arg(&self.begin_f)
                .arg(&mut self.acear)
                .arg(&mut self.viscdt);
            unsafe { l.launch(cfg(npb, BS_FORCES)) }?;
        }
        if nf > 0 {
            let mut l = f.fluid.args(&st);
            l.arg(&self.p)
                .arg(&c)
                .arg(&self.posc)
                .arg(&self.velrho)
                .arg(&m.phase)
                .arg(&self.begin_b)
                .arg(&self.begin_f)
                .arg(&m.press)
                .arg(&m.gradc)
                .arg(&mut self.acear)
                .arg(&mut self.viscdt);
            unsafe { l.launch(cfg(nf, BS_FORCES)) }?;
        }
        Ok(())
    }

    /// The single-phase force kernels, each block of which writes the maxima of its particles'
    /// dt terms to `partial` (fluid blocks first, then the boundary's); returns the number of
    /// blocks.
    fn interaction_single(&mut self, npb: usize, nf: usize, shift: bool) -> Result<u32> {
        let st = self.stream.clone();
        let blocks_f = nf.div_ceil(BS_FORCES as usize);
        let blocks_b = npb.div_ceil(BS_FORCES as usize);
        let (mode, fixed_ids) = self.shift_mode();
        if nf > 0 {
            // (p_j, 1/rho_j) of every particle, 8 bytes each, in the last third of the
            // acceleration buffer: its 24 bytes a particle are the position gather's scratch,
            // and the accelerations (float4) fill only the first 16 (`pterms_split`).
            let (mut ace, mut pterms) = pterms_split(&mut self.acear);
            let mut l = self.f.pressure_terms.args(&st);
            l.arg(&self.p).arg(&self.velrho).arg(&mut pterms);
            unsafe { l.launch(cfg(npb + nf, BS)) }?;
            // The variant that sums the shifting terms too, when this interaction's state is
            // the one the step's shift follows (cuda/shifting.cuh).
            if let Some(sh) = self
                .shift
                .as_mut()
                .filter(|sh| shift && sh.shift.len() < 4 * self.cap)
            {
                sh.shift = st.alloc_zeros::<f32>(4 * self.cap).map_err(cu)?;
            }
            let shifting = match (shift, &self.f.fluid_shift, self.shift.as_mut()) {
                (true, Some(k), Some(sh)) => Some((k, sh)),
                _ => None,
            };
            let fluid_kernel = shifting.as_ref().map_or(&self.f.fluid, |(k, _)| *k);
            let mut l = fluid_kernel.args(&st);
            l.arg(&self.p)
                .arg(&self.posc)
                .arg(&self.velrho)
                .arg(&self.begin_b)
                .arg(&self.begin_f)
                .arg(&self.near_b)
                .arg(&mut pterms)
                .arg(&mut ace)
                .arg(&mut self.partial);
            if let Some(w) = &self.wall {
                l.arg(w);
            }
            if let Some((_, sh)) = shifting {
                l.arg(&mut sh.shift)
                    .arg(&self.idp)
                    .arg(&mode)
                    .arg(&fixed_ids)
                    .arg(&sh.consts.coef_h)
                    .arg(&sh.consts.tfs)
                    .arg(&sh.consts.dim)
                    .arg(&mut sh.partial);
            }
            unsafe { l.launch(cfg(nf, BS_FORCES)) }?;
        }
        if npb > 0 {
            let mut part_b = self.partial.slice_mut(3 * blocks_f..);
            let mut l = self.f.bound.args(&st);
            l.arg(&self.p)
                .arg(&self.posc)
                .arg(&self.velrho)
                .arg(&self.begin_f)
                .arg(&mut self.acear)
                .arg(&mut part_b);
            unsafe { l.launch(cfg(npb, BS_FORCES)) }?;
        }
        Ok((blocks_f + blocks_b) as u32)
    }

    /// The shifting mode (1 no boundary, 2 no fixed boundary, 3 full; 0 without shifting)
    /// and the first id after the fixed boundary, as the kernels take them.
    fn shift_mode(&self) -> (i32, u32) {
        self.shift.as_ref().map_or((0, 0), |sh| {
            let mode = match sh.consts.mode {
                crate::physics::shifting::ShiftMode::NoBound => 1,
                crate::physics::shifting::ShiftMode::NoFixed => 2,
                crate::physics::shifting::ShiftMode::Full => 3,
            };
            (mode, sh.consts.fixed_ids)
        })
    }

    /// The shifting constants the updates take (cuda/sph.cu add_shift): A h, the free-surface
    /// threshold, the dimension and the clamp; zeros without shifting.
    fn shift_consts(&self) -> (f64, f64, f64, f32) {
        self.shift.as_ref().map_or((0.0, 0.0, 0.0, 0.0), |sh| {
            let c = &sh.consts;
            (c.coef_h, c.tfs, c.dim, c.max_dist)
        })
    }

    /// The largest shift a step `dt` may give a particle, for the kept cell lists' skin: the
    /// force kernels' bound on the shift rate times dt (`shift_rate`, from the dt reduction's
    /// copy), at most the clamp's sqrt(3) 0.1 dp; 0 without shifting.
    fn shift_bound(&self, shift_rate: f64, dt: f64) -> f64 {
        self.shift.as_ref().map_or(0.0, |sh| {
            (shift_rate * dt).min(sh.consts.max_dist as f64 * 3f64.sqrt()) * (1.0 + 1e-6)
        })
    }

    /// The SPS pass over the `nf` fluid particles (cuda/sps.cuh), after the fluid forces: its
    /// stress term added to their accelerations, their new stresses; nothing without SPS.
    fn sps_pass(&mut self, nf: usize) -> Result<()> {
        let (Some(a), Some((f, _))) = (self.sps.as_mut(), self.f.sps.as_ref()) else {
            return Ok(());
        };
        if nf > 0 {
            let (smag, blin) = (a.consts.smag, a.consts.blin);
            let mut l = f.args(&self.stream);
            l.arg(&self.p)
                .arg(&smag)
                .arg(&blin)
                .arg(&self.posc)
                .arg(&self.velrho)
                .arg(&self.begin_b)
                .arg(&self.begin_f)
                .arg(&a.tau)
                .arg(&mut a.tau_next)
                .arg(&mut self.acear);
            let null = 0u64;
            match &self.wall {
                Some(w) => l.arg(w),
                None => l.arg(&null),
            };
            unsafe { l.launch(cfg(nf, BS_FORCES)) }?;
            std::mem::swap(&mut a.tau, &mut a.tau_next);
        }
        self.mark("sps")
    }

    /// The dt reduction over the arrays (two-phase kernels; the periodic copies left out of
    /// |a| and |v|); returns (max |a|, max |v|, max viscous-dt term, 0 for single-phase
    /// kernels, whose own partials hold it).
    fn reduce(&mut self) -> Result<(f64, f64, f64)> {
        let st = self.stream.clone();
        let blocks = (self.np() as u32).div_ceil(BS).clamp(1, REDUCE_BLOCKS);
        let null = 0u64;
        let mut l = self.f.reduce_dt.args(&st);
        l.arg(&self.p).arg(&self.acear).arg(&self.velrho);
        match self.mp.is_some() {
            true => l.arg(&self.viscdt),
            false => l.arg(&null),
        };
        match &self.per {
            Some(per) => l.arg(&per.copy),
            None => l.arg(&null),
        };
        l.arg(&mut self.partial);
        unsafe {
            l.launch(LaunchConfig {
                grid_dim: (blocks, 1, 1),
                block_dim: (BS, 1, 1),
                shared_mem_bytes: 0,
            })
        }?;
        self.reduce_partials(blocks, 0)
    }

    /// The second stage of the dt reduction over `blocks` partials, and its copy to the host;
    /// returns (max |a|, max |v|, max viscous-dt term). With `shift_blocks` > 0 the largest
    /// shift rate of the fluid kernel's blocks comes in the same copy, into `shift_rate`.
    fn reduce_partials(&mut self, blocks: u32, shift_blocks: u32) -> Result<(f64, f64, f64)> {
        let st = self.stream.clone();
        let mut l = self.f.reduce_partials.args(&st);
        l.arg(&blocks).arg(&self.partial).arg(&mut self.result);
        let null = 0u64;
        match self.shift.as_ref().filter(|_| shift_blocks > 0) {
            Some(sh) => l.arg(&sh.partial),
            None => l.arg(&null),
        };
        l.arg(&shift_blocks);
        unsafe {
            l.launch(LaunchConfig {
                grid_dim: (1, 1, 1),
                block_dim: (BS, 1, 1),
                shared_mem_bytes: 0,
            })
        }?;
        let mut r = [0f32; 4];
        st.memcpy_dtoh(&self.result, &mut r).map_err(cu)?;
        if shift_blocks > 0 {
            self.shift_rate = r[3] as f64;
        }
        self.mark("reduction + dt copy")?;
        Ok(((r[0] as f64).sqrt(), (r[1] as f64).sqrt(), r[2] as f64))
    }

    fn compute_dt(&mut self, amax: f64, vmax: f64, visc: f64) -> Result<f64> {
        let speed2 = self.motion.speed2();
        let vmax = crate::physics::timestep::dt_speed(vmax, speed2, self.s.dt_all_particles);
        let (dt, raise) = match self.s.choose_dt(amax, vmax, visc) {
            Ok(r) => r,
            Err(m) => return Err(self.diagnose(&format!("{m} on the GPU"))),
        };
        self.dt_modif += raise.raised() as u64;
        self.dt_raised_far += (raise == DtRaise::Far) as u64;
        Ok(dt)
    }

    /// Copies the particles and accelerations back and names the first non-finite particle.
    fn diagnose(&self, what: &str) -> Error {
        let np = self.np();
        // The float4 accelerations fill the first 16 bytes a particle of the f64 buffer.
        let ace: Vec<[f32; 4]> = self
            .stream
            .clone_dtoh(&self.acear.slice(0..2 * np))
            .map(|v| {
                v.chunks_exact(2)
                    .map(|c| {
                        let (a, b) = (c[0].to_bits(), c[1].to_bits());
                        let f = |u: u64| f32::from_bits(u as u32);
                        [f(a), f(a >> 32), f(b), f(b >> 32)]
                    })
                    .collect()
            })
            .unwrap_or_default();
        let ace = match self.copy_flags() {
            Some(c) => ace
                .into_iter()
                .zip(c)
                .filter(|(_, c)| *c == 0)
                .map(|(a, _)| a)
                .collect(),
            None => ace,
        };
        crate::backend::diagnose_unstable(what, self.time, &Backend::snapshot(self), &ace)
    }

    /// The periodic copies' flags of the slots in use (None without periodic boundaries, or
    /// where the copy fails).
    fn copy_flags(&self) -> Option<Vec<u8>> {
        let per = self.per.as_ref()?;
        self.stream.clone_dtoh(&per.copy.slice(0..self.np())).ok()
    }

    fn step_verlet(&mut self, nsteps: u32) -> Result<f64> {
        self.mdbc_pass(false)?;
        let (a, v, c) = self.interaction(true)?;
        let dt = self.compute_dt(a, v, c)?;
        self.verlet_count += 1;
        let euler = self.verlet_count >= nsteps;
        if euler {
            self.verlet_count = 0;
        }
        let euler_i = euler as i32;
        let np_now = self.np();
        let moved = kept::verlet_move(dt, v, a, self.gravity_norm())
            + self.shift_bound(self.shift_rate, dt);
        let after = self.before_update(moved, Excludes::Yes)?;
        let null = 0u64;
        let shift_c = self.shift_consts();
        let mut l = self.f.update_verlet.args(&self.stream);
        l.arg(&self.p)
            .arg(&dt)
            .arg(&euler_i)
            .arg(&self.acear)
            .arg(&mut self.pos)
            .arg(&mut self.velrho)
            .arg(&mut self.prev)
            .arg(&mut self.out);
        match &self.shift {
            Some(sh) => l.arg(&sh.shift),
            None => l.arg(&null),
        };
        l.arg(&shift_c.0)
            .arg(&shift_c.1)
            .arg(&shift_c.2)
            .arg(&shift_c.3);
        keys_args!(self, l, after.keyed(), &null);
        keep_args!(self, l, after.keep(), &null);
        unsafe { l.launch(cfg(np_now, BS)) }?;
        self.damp(dt)?;
        self.move_bodies(self.time + dt)?;
        self.mark("update")?;
        self.time += dt;
        self.after_update(after, moved)?;
        Ok(dt)
    }

    fn step_symplectic(&mut self) -> Result<f64> {
        let dt = self.dt_next;
        self.mdbc_pass(false)?;
        let (a, v, c) = self.interaction(false)?;
        let dt_pre = self.compute_dt(a, v, c)?;
        let vmax_n = v;
        let np_now = self.np();
        let moved = kept::symplectic_predictor_move(dt, vmax_n);
        let after = self.before_update(moved, Excludes::No)?;
        let null = 0u64;
        let mut l = self.f.update_sym_pre.args(&self.stream);
        l.arg(&self.p)
            .arg(&dt)
            .arg(&self.acear)
            .arg(&mut self.pos)
            .arg(&mut self.velrho)
            .arg(&mut self.prev);
        keys_args!(self, l, after.keyed(), &null);
        keep_args!(self, l, after.keep(), &null);
        unsafe { l.launch(cfg(np_now, BS)) }?;
        self.move_bodies(self.time + 0.5 * dt)?;
        self.mark("update")?;
        self.after_update(after, moved)?;
        self.mdbc_pass(true)?;
        let (a, v, c) = self.interaction(true)?;
        let dt_cor = self.compute_dt(a, v, c)?;
        let np_now = self.np();
        // Shifting in the corrector only (numerics.md A8), over the step's dt.
        let moved = kept::symplectic_corrector_move(dt, vmax_n, a, self.gravity_norm())
            + self.shift_bound(self.shift_rate, dt);
        let after = self.before_update(moved, Excludes::Yes)?;
        let null = 0u64;
        let shift_c = self.shift_consts();
        let mut l = self.f.update_sym_cor.args(&self.stream);
        l.arg(&self.p)
            .arg(&dt)
            .arg(&self.acear)
            .arg(&mut self.pos)
            .arg(&mut self.velrho)
            .arg(&self.prev)
            .arg(&mut self.out);
        match &self.shift {
            Some(sh) => l.arg(&sh.shift),
            None => l.arg(&null),
        };
        l.arg(&shift_c.0)
            .arg(&shift_c.1)
            .arg(&shift_c.2)
            .arg(&shift_c.3);
        keys_args!(self, l, after.keyed(), &null);
        keep_args!(self, l, after.keep(), &null);
        unsafe { l.launch(cfg(np_now, BS)) }?;
        self.damp(dt)?;
        self.move_bodies(self.time + dt)?;
        self.mark("update")?;
        self.time += dt;
        self.dt_next = if self.s.dt_fixed > 0.0 {
            self.s.dt_fixed
        } else {
            dt_pre.min(dt_cor)
        };
        self.after_update(after, moved)?;
        Ok(dt)
    }
}

impl Backend for CudaBackend {
    fn describe(&self) -> String {
        let (free, total) = cudarc::driver::result::mem_get_info().unwrap_or((0, 0));
        let g = &self.s.grid;
        let (side, side_x) = (2 * g.reach + 1, 2 * g.reach_x + 1);
        let search = if self.s.data2d {
            format!("{side_x} x {side}")
        } else {
            format!("{side_x} x {side} x {side}")
        };
        let along_x = if g.reach_x != g.reach {
            format!(", 2h/{} along x", g.reach_x)
        } else {
            String::new()
        };
        let grid = format!("cells of 2h/{}{along_x} ({search} search)", g.reach);
        let cells = format!(
            "{grid}, a window fitted to the fluid, {} of {} cells now",
            self.window.w.ncells(),
            self.nc_full
        );
        let code = format!("sm_90 code + compute_90 PTX, {}", env!("SPHYRNA_GPU_MATH"));
        format!(
            "GPU {} ({} MiB, {} MiB free), {code}; Kernels: {}; {cells}",
            self.name,
            total >> 20,
            free >> 20,
            self.kernels
        )
    }
    fn step(&mut self) -> Result<f64> {
        // The card's time since the last step's end (the host writing Part files or gauges,
        // and before the first step the set-up and Part_0000) is a phase of its own, so that
        // the profile does not book it to the step's first phase.
        self.mark("between steps (host)")?;
        match self.s.step {
            StepAlgorithm::Verlet { steps } => self.step_verlet(steps),
            StepAlgorithm::Symplectic => self.step_symplectic(),
        }
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn np(&self) -> usize {
        self.p.np as usize - self.per.as_ref().map_or(0, |p| p.ncopies)
    }
    fn snapshot(&self) -> Snapshot {
        let np = self.p.np as usize;
        let st = &self.stream;
        // The positions straight into the snapshot's array (no copy of 100 MB at 4 M
        // particles); velrho through one array of float4.
        let mut pos = vec![[0f64; 3]; np];
        let mut vr = vec![[0f32; 4]; np];
        let copied = st
            .memcpy_dtoh(&self.pos.slice(0..3 * np), pos.as_flattened_mut())
            .and_then(|_| st.memcpy_dtoh(&self.velrho.slice(0..4 * np), vr.as_flattened_mut()));
        let idp = st.clone_dtoh(&self.idp.slice(0..np));
        let keep = |i: &usize, c: &Option<Vec<u8>>| c.as_ref().is_none_or(|c| c[*i] == 0);
        let c = self.copy_flags();
        match (copied, idp) {
            (Ok(()), Ok(idp)) => Snapshot {
                idp: (0..np).filter(|i| keep(i, &c)).map(|i| idp[i]).collect(),
                pos: (0..np).filter(|i| keep(i, &c)).map(|i| pos[i]).collect(),
                vel: (0..np)
                    .filter(|i| keep(i, &c))
                    .map(|i| [vr[i][0], vr[i][1], vr[i][2]])
                    .collect(),
                rho: (0..np).filter(|i| keep(i, &c)).map(|i| vr[i][3]).collect(),
            },
            _ => Snapshot::default(),
        }
    }
    fn drain_excluded(&mut self) -> Vec<Excluded> {
        std::mem::take(&mut self.excluded)
    }
    fn next_dt(&self) -> f64 {
        self.dt_next
    }
    fn step_state(&self) -> StepState {
        let np = self.p.np as usize;
        let verlet = matches!(self.s.step, StepAlgorithm::Verlet { .. });
        let mut prev = vec![[0f32; 4]; if verlet { np } else { 0 }];
        let copied = !verlet
            || self
                .stream
                .memcpy_dtoh(&self.prev.slice(0..4 * np), prev.as_flattened_mut())
                .is_ok();
        if let Some(c) = self.copy_flags().filter(|_| verlet) {
            prev = prev
                .into_iter()
                .zip(c)
                .filter(|(_, c)| *c == 0)
                .map(|(v, _)| v)
                .collect();
        }
        let sps_tau = match &self.sps {
            Some(a) => {
                let t = self
                    .stream
                    .clone_dtoh(&a.tau.slice(0..6 * np))
                    .unwrap_or_default();
                let c = self.copy_flags();
                t.chunks_exact(6)
                    .enumerate()
                    .filter(|(i, _)| c.as_ref().is_none_or(|c| c[*i] == 0))
                    .map(|(_, v)| std::array::from_fn(|k| v[k]))
                    .collect()
            }
            None => Vec::new(),
        };
        StepState {
            sps_tau,
            dt_next: self.dt_next,
            verlet_count: self.verlet_count,
            // A failed copy leaves them out: a resumed run then starts Verlet afresh.
            prev_vel: if copied {
                prev.iter().map(|c| [c[0], c[1], c[2]]).collect()
            } else {
                Vec::new()
            },
            prev_rho: if copied {
                prev.iter().map(|c| c[3]).collect()
            } else {
                Vec::new()
            },
            dt_modified: self.dt_modif,
        }
    }
    /// As a run resumed from the particles now would start: cell lists kept over the last
    /// steps (kept.rs) sorted afresh, and the window the one fitted to the fluid's extent
    /// (`initial_window`), so that the decisions to keep lists or refit the window that follow
    /// are the same in both runs.
    fn settle(&mut self) -> Result<()> {
        if self.skin > 0.0 {
            self.skin = 0.0;
            self.p.skin = 0.0;
            self.sort(false, false)?;
            self.settle_sorts += 1;
        }
        let w = &mut self.window;
        if self.per.is_none()
            && let Some((lo, hi)) = w.extent
        {
            let fitted = crate::neighbour::window::fit(lo, hi, w.full, w.margins);
            if fitted != w.w {
                w.w = fitted;
                w.changes += 1;
                self.p.set_window(fitted);
                // A new window re-indexes the cells: the boundary is sorted again.
                self.sort(true, false)?;
                self.settle_refits += 1;
            }
        }
        Ok(())
    }
    fn memory_bytes(&self) -> usize {
        let slots = if self.per.is_some() {
            self.cap
        } else {
            self.np0
        };
        device_bytes(slots, self.nc_full, self.mp.as_ref().map(|m| m.csf))
            + self.per.as_ref().map_or(0, |p| {
                self.cap * periodic::PeriodicState::bytes_per_slot(p.kept())
            })
            + self.sps.as_ref().map_or(0, |_| slots * SPS_BYTES)
            + self.shift.as_ref().map_or(0, |_| slots * 16)
            + self.wall.as_ref().map_or(0, |_| slots * 16)
    }
    fn ncells(&self) -> usize {
        self.nc_full
    }
    fn dt_modified(&self) -> u64 {
        self.dt_modif
    }
    fn dt_raised_far(&self) -> u64 {
        self.dt_raised_far
    }
    fn sample_points(&mut self, points: &[[f64; 3]]) -> Result<Vec<PointSums>> {
        self.point_sums(points)
    }
    fn max_z(&mut self, lines: &[MaxZLine]) -> Result<Vec<f64>> {
        self.max_z_of_lines(lines)
    }
    fn boundary_forces(&mut self, ranges: &[(u32, u32)]) -> Result<Vec<[f64; 3]>> {
        self.forces_on_blocks(ranges)
    }
    fn profile(&self) -> Option<String> {
        let p = match self.prof.as_ref()?.totals() {
            Ok(p) => p,
            Err(e) => return Some(format!("GPU phases: {e}")),
        };
        let tot: f64 = p.iter().map(|e| e.1).sum::<f64>().max(1e-12);
        let parts: Vec<String> = p
            .iter()
            .map(|(n, x)| format!("{n} {:.1} %", 100.0 * x / tot))
            .collect();
        let win = format!(
            "; cell window {} of {} cells at the end, {} changes",
            self.window.w.ncells(),
            self.nc_full,
            self.window.changes
        );
        // The most particles in one bucket of the last fluid and boundary sorts (a crowded
        // bucket makes the order-in-cells kernel, one thread a bucket, slow: tests/gpu_emulated.rs).
        let most = |b: &CudaSlice<u32>, nkeys: usize| {
            self.stream
                .clone_dtoh(&b.slice(0..nkeys + 1))
                .ok()
                .and_then(|b| b.windows(2).map(|w| w[1].wrapping_sub(w[0])).max())
                .unwrap_or(0)
        };
        let crowd = format!(
            "; at most {} fluid and {} boundary particles in a sort bucket",
            most(&self.begin_f, self.sort_keys(false)),
            most(&self.begin_b, self.sort_keys(true))
        );
        // The kept lists' segment before the keyed sorts', which tests read as the last. An
        // update is followed by a sort or keeps the lists; the first sort, and those before
        // PARTs (`settle`), follow none.
        let keyed = format!(
            "; the cell lists kept after {} of {} updates (skin {:.3e} m); {} of {} fluid sorts keyed by the update, {} of kept lists before PARTs",
            self.kept_sorts,
            self.kept_sorts + self.fluid_sorts - 1 - self.settle_sorts - self.settle_refits,
            self.skin_max,
            self.keyed_sorts,
            self.fluid_sorts,
            self.settle_sorts
        );
        Some(format!(
            "GPU phases (CUDA events): {} of {:.3} s{win}{crowd}{keyed}",
            parts.join(", "),
            tot
        ))
    }
}
