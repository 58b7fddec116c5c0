//! Device state and the step sequence of the CUDA backend (numerics.md A18, Part B).

use super::launch::{Kernel, ptx_signatures};
use super::params::{BodySteps, DampingZones, SphParams};
use super::profile::PhaseTimer;
use crate::backend::{Backend, Excluded, MaxZLine, PointSums, Setup, Snapshot};
use crate::case::params::{DensityDiffusion, KernelKind, StepAlgorithm, ViscoKind};
use crate::error::{Error, Result};
use crate::integrator::OutMotive;
use crate::neighbour::window::{self, CellWindow, WindowMargins};
use crate::physics::KernelConsts;
use cudarc::driver::{CudaContext, CudaSlice, CudaStream, CudaViewMut, LaunchConfig};
use cudarc::nvrtc::Ptx;
use std::sync::Arc;

pub(super) const PTX: &str = include_str!(env!("SPHYRNA_PTX_PATH"));
/// Threads per block: interaction kernels (numerics.md B7) and the rest.
const BS_FORCES: u32 = 128;
const BS: u32 = 256;
const REDUCE_BLOCKS: u32 = 512;

pub(super) fn cu(e: cudarc::driver::DriverError) -> Error {
    Error::Run(format!("CUDA: {e}"))
}

/// Device bytes per particle: pos and acear (24 each; acear is the position gather's scratch
/// and, during a single-phase interaction, also holds the pressure terms: `pterms_split`),
/// velrho, prev and posc (16 each; the scratch of the velocity gathers), idp, key (also the
/// ids' scratch) and perm (4 each), the exclusion flag and its scratch (1 each), and the dt
/// reduction's partials (12 bytes a block of `BS_FORCES`). Two-phase arrays come on top.
const PER_PARTICLE: f64 = (24 * 2 + 16 * 3 + 4 * 3 + 2) as f64 + 12.0 / BS_FORCES as f64;

/// Device bytes of a run of `np` particles and `nc` cells: the per-particle arrays, the
/// two-phase ones (`mp`: `Some(csf)`; phase 1 byte, pressure and viscous-dt term 4 each, with
/// surface tension the colour 8 and its gradient 16), and the per-cell arrays (begin of the
/// boundary and of the fluid cells, which also serve as the counting sort's counts and
/// cursors, and the scan's block sums).
fn device_bytes(np: usize, nc: usize, mp: Option<bool>) -> usize {
    let mp_bytes = mp.map_or(0, |csf| 9 + if csf { 8 + 16 } else { 0 });
    (np as f64 * (PER_PARTICLE + mp_bytes as f64)).ceil() as usize
        + 4 * (2 * (nc + 2) + (nc + 1).div_ceil(1024))
}

/// The acceleration buffer (24 bytes a particle, f64 x 3) as its two parts during a
/// single-phase interaction: the float4 accelerations and drho/dt (the first two thirds) and
/// the pressure terms (p_j, 1/rho_j) of `pressure_terms` (the last third, dead outside the
/// interaction).
fn pterms_split(acear: &mut CudaSlice<f64>) -> (CudaViewMut<'_, f64>, CudaViewMut<'_, f64>) {
    let n = acear.len() / 3;
    acear.split_at_mut(2 * n)
}

/// `SPHYRNA_GPU_REACH=N` (benchmarks): cells of 2h/N with a (2N + 1)^d search on the GPU
/// instead of the default of `setup::CELL_REACH`.
fn gpu_reach_override() -> Result<Option<usize>> {
    match std::env::var("SPHYRNA_GPU_REACH") {
        Err(_) => Ok(None),
        Ok(v) => match v.trim().parse::<usize>() {
            Ok(r) if (1..=4).contains(&r) => Ok(Some(r)),
            _ => Err(Error::Run(format!(
                "SPHYRNA_GPU_REACH={v}: expected 1, 2, 3 or 4 (cells of 2h/N)"
            ))),
        },
    }
}

/// Partials of the dt reduction: one per block of the force kernels (fluid and boundary
/// blocks of `BS_FORCES`), at least `REDUCE_BLOCKS` (reduce_dt).
fn partial_blocks(np: usize) -> usize {
    (np.div_ceil(BS_FORCES as usize) + 1).max(REDUCE_BLOCKS as usize)
}

fn cfg(n: usize, bs: u32) -> LaunchConfig {
    LaunchConfig {
        grid_dim: ((n as u32).div_ceil(bs).max(1), 1, 1),
        block_dim: (bs, 1, 1),
        shared_mem_bytes: 0,
    }
}

struct Funcs {
    fluid: Kernel,
    bound: Kernel,
    cell_keys: Kernel,
    reset_bbox: Kernel,
    scan_blocks: Kernel,
    scan_sums: Kernel,
    scan_add: Kernel,
    scatter: Kernel,
    sort_cells: Kernel,
    gather_f4: Kernel,
    gather_pos_cell: Kernel,
    gather_id_out: Kernel,
    fill_identity: Kernel,
    gather_u8: Kernel,
    pressure_terms: Kernel,
    reduce_dt: Kernel,
    reduce_partials: Kernel,
    update_verlet: Kernel,
    update_sym_pre: Kernel,
    update_sym_cor: Kernel,
    mp: Option<MpFuncs>,
    /// Wave-flume kernels (cuda/flume.cuh), loaded when the case uses them.
    move_bodies: Option<Kernel>,
    damping: Option<Kernel>,
    sample: Kernel,
    max_z: Kernel,
    /// Force gauges (launched only when a case has them).
    forces: Kernel,
}

/// The cell window of the sort (src/neighbour/window.rs) and the fluid extent measured by the
/// last sort, in full-grid cells.
struct WindowState {
    w: CellWindow,
    full: [usize; 3],
    margins: WindowMargins,
    /// Six ints on the device: min x, y, z and max x, y, z of the fluid's cells.
    bbox: CudaSlice<i32>,
    extent: Option<([i32; 3], [i32; 3])>,
    /// Window changes so far (each re-sorts the boundary).
    changes: u64,
}

/// Cells of room the window keeps on each side beyond its margin.
const WINDOW_SLACK: i32 = 16;

/// Whether the sort uses a cell window unless `SPHYRNA_GPU_WINDOW` says otherwise. On since
/// `gpu-check` and `gpu-bitwise-ab.sh` (window against whole grid: SAME on all six cases)
/// passed on the kernel emulator (cuda/emu; BENCHMARKS.md, thirteenth session), which found
/// the one fault of the window path (a clipped row before the array, cuda/sph.cu
/// for_neighbours). Not yet run on a card.
const WINDOW_DEFAULT: bool = true;

/// The initial window: fitted to the fluid of `pos[npb..]` (`SPHYRNA_GPU_WINDOW=1`), or None:
/// the whole grid (`SPHYRNA_GPU_WINDOW=0`); unset: `WINDOW_DEFAULT`.
fn initial_window(
    s: &Setup,
    pos: &[[f64; 3]],
    npb: usize,
) -> Result<Option<(CellWindow, WindowMargins)>> {
    let on = match std::env::var("SPHYRNA_GPU_WINDOW") {
        Ok(v) if v == "0" => false,
        Ok(v) if v == "1" => true,
        Ok(v) => {
            return Err(Error::Run(format!(
                "SPHYRNA_GPU_WINDOW={v}: expected 0 (whole grid) or 1 (window fitted to the fluid)"
            )));
        }
        Err(_) => WINDOW_DEFAULT,
    };
    if !on {
        return Ok(None);
    }
    let g = &s.grid;
    let m = WindowMargins::new(g.size, 2.0 * s.h, s.limits.mov_limit2.sqrt(), WINDOW_SLACK);
    let mut lo = [i32::MAX; 3];
    let mut hi = [-1i32; 3];
    for p in &pos[npb.min(pos.len())..] {
        let c = g.coords(p);
        for a in 0..3 {
            lo[a] = lo[a].min(c[a] as i32);
            hi[a] = hi[a].max(c[a] as i32);
        }
    }
    let w = match window::extent([lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]]) {
        Some((lo, hi)) => window::fit(lo, hi, g.n, m),
        None => CellWindow::full(g.n),
    };
    Ok(Some((w, m)))
}

/// The two-phase kernels (cuda/multiphase.cuh), loaded only for two-phase cases.
struct MpFuncs {
    press: Kernel,
    colour: Kernel,
    gradient: Kernel,
    bound: Kernel,
    fluid: Kernel,
}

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

/// The kernel part of the PTX variant names (`..._wendland_...`, `..._cubic_...`).
fn kernel_name(k: KernelKind) -> &'static str {
    match k {
        KernelKind::Wendland => "wendland",
        KernelKind::CubicSpline => "cubic",
    }
}

/// Names of the two-phase kernel variants (kernel, viscosity, dimension, CSF).
pub fn mp_variant_names(s: &Setup, csf: bool) -> [String; 4] {
    let k = kernel_name(s.kernel);
    let v = match s.visco {
        ViscoKind::Artificial => "artificial",
        ViscoKind::Laminar => "laminar",
    };
    let dim = if s.data2d { "2d" } else { "3d" };
    [
        format!("colour_smooth_{k}_{dim}"),
        format!("colour_gradient_{k}_{dim}"),
        format!("bound_continuity_mp_{k}_{dim}"),
        format!(
            "fluid_forces_mp_{k}_{v}_{dim}{}",
            if csf { "_csf" } else { "" }
        ),
    ]
}

/// The fluid kernels' pair loop (cuda/sph.cu): `for_neighbours`, where a warp runs the pair
/// body whenever one lane has a neighbour, or `for_neighbours_buffered`, where the candidate
/// walk only keeps the neighbours' indices in shared memory and the warp runs the body over
/// them afterwards, its lanes together (BENCHMARKS.md, fourteenth and sixteenth sessions; in
/// 3-D it is meant for cells of 2h/3, `SPHYRNA_GPU_REACH=3`). Same sums in the same order.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PairLoop {
    LockStep,
    Buffered,
}

/// The pair loop unless `SPHYRNA_GPU_PAIRS` (`lockstep` or `buffered`) says otherwise. Lock
/// step by default: the buffered loop passes gpu-check on the kernel emulator and gives the
/// same results bit for bit, but its speed-up is a model's (scripts/warp-model.py), not yet
/// measured on a card.
fn pair_loop() -> Result<PairLoop> {
    match std::env::var("SPHYRNA_GPU_PAIRS").as_deref() {
        Err(_) | Ok("lockstep") => Ok(PairLoop::LockStep),
        Ok("buffered") => Ok(PairLoop::Buffered),
        Ok(v) => Err(Error::Run(format!(
            "SPHYRNA_GPU_PAIRS={v}: expected lockstep or buffered"
        ))),
    }
}

/// Kernel variant names: one PTX function per (kernel, viscosity, DDT, dimension, pair loop),
/// so a case runs only the code it uses (numerics.md B6).
pub fn variant_names(s: &Setup, pairs: PairLoop) -> (String, String) {
    let k = kernel_name(s.kernel);
    let v = match s.visco {
        ViscoKind::Artificial => "artificial",
        ViscoKind::Laminar => "laminar",
    };
    let d = match s.ddt {
        DensityDiffusion::None => 0,
        DensityDiffusion::Molteni => 1,
        DensityDiffusion::Fourtakas => 2,
        DensityDiffusion::FourtakasFull => 3,
    };
    let dim = if s.data2d { "2d" } else { "3d" };
    (
        format!(
            "fluid_forces_{k}_{v}_ddt{d}_{dim}{}",
            if pairs == PairLoop::Buffered {
                "_buf"
            } else {
                ""
            }
        ),
        format!("bound_continuity_{k}_{dim}"),
    )
}

fn load_module(ctx: &Arc<CudaContext>) -> Result<Arc<cudarc::driver::CudaModule>> {
    ctx.load_module(Ptx::from_src(PTX)).map_err(cu)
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
    block_sum: CudaSlice<u32>,
    partial: CudaSlice<f32>,
    result: CudaSlice<f32>,
    s_u8: CudaSlice<u8>,
    time: f64,
    verlet_count: u32,
    dt_next: f64,
    excluded: Vec<Excluded>,
    dt_modif: u64,
    np0: usize,
    mp: Option<MpArrays>,
    /// Interaction kernels this run launches (logged at start-up).
    kernels: String,
    /// Moving bodies and the displacement applied so far; the boundary is re-sorted after
    /// each move.
    motion: crate::motion::Motion,
    damping_zones: Option<DampingZones>,
    /// The cell window (None: the whole grid, `SPHYRNA_GPU_WINDOW=0`).
    window: Option<WindowState>,
    /// Cells of the full grid (the per-cell arrays are sized for it).
    nc_full: usize,
    /// Device time per phase of a step by CUDA events (`SPHYRNA_PROFILE=1`; each kernel of
    /// the sort is a phase of its own).
    prof: Option<PhaseTimer>,
}

impl CudaBackend {
    pub fn new(
        s: Setup,
        snap: Snapshot,
        npb: usize,
        time: f64,
        dt_next: Option<f64>,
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
        if let Some(r) = gpu_reach_override()? {
            s.grid = crate::neighbour::CellGrid::new(
                s.limits.map_min,
                s.limits.map_max,
                2.0 * s.h,
                r,
                s.data2d,
            );
        }
        let mut p = SphParams::new(&s, npb, np)?;
        let nc = p.ncells as usize;
        let win = initial_window(&s, &snap.pos, npb)?;
        if let Some((w, _)) = win {
            p.set_window(w);
        }
        let need = device_bytes(np, nc, s.mp.map(|m| m.csf()));
        let (free, total) = cudarc::driver::result::mem_get_info().map_err(cu)?;
        if need > free {
            return Err(Error::Run(format!(
                "the case needs {} MiB of device memory, {} MiB of {} MiB are free on {name}",
                need >> 20,
                free >> 20,
                total >> 20
            )));
        }
        let m = load_module(&ctx)?;
        let (fluid, bound) = variant_names(&s, pair_loop()?);
        let mut kernels = format!("{bound}, {fluid}");
        let sigs = ptx_signatures(PTX);
        let lf = |n: &str| Kernel::load(&m, &sigs, n);
        let f = Funcs {
            fluid: lf(&fluid)?,
            bound: lf(&bound)?,
            cell_keys: lf("cell_keys")?,
            reset_bbox: lf("reset_bbox")?,
            scan_blocks: lf("scan_blocks")?,
            scan_sums: lf("scan_sums")?,
            scan_add: lf("scan_add")?,
            scatter: lf("scatter")?,
            sort_cells: lf("sort_cells_by_id")?,
            gather_f4: lf("gather_f4")?,
            gather_pos_cell: lf("gather_pos_cell")?,
            gather_id_out: lf("gather_id_out")?,
            fill_identity: lf("fill_identity")?,
            gather_u8: lf("gather_u8")?,
            pressure_terms: lf("pressure_terms")?,
            reduce_dt: lf("reduce_dt")?,
            reduce_partials: lf("reduce_partials")?,
            update_verlet: lf("update_verlet")?,
            update_sym_pre: lf("update_symplectic_pre")?,
            update_sym_cor: lf("update_symplectic_cor")?,
            mp: match &s.mp {
                Some(m) => {
                    let [c, g, b, fl] = mp_variant_names(&s, m.csf());
                    kernels = if m.csf() {
                        format!("phase_pressures, {c}, {g}, {b}, {fl}")
                    } else {
                        format!("phase_pressures, {b}, {fl}")
                    };
                    Some(MpFuncs {
                        press: lf("phase_pressures")?,
                        colour: lf(&c)?,
                        gradient: lf(&g)?,
                        bound: lf(&b)?,
                        fluid: lf(&fl)?,
                    })
                }
                None => None,
            },
            move_bodies: if s.bodies.is_empty() {
                None
            } else {
                Some(lf("move_bodies")?)
            },
            damping: if s.damping.is_empty() {
                None
            } else {
                Some(lf("damping")?)
            },
            sample: lf(&format!(
                "sample_points{}_{}",
                if s.mp.is_some() { "_mp" } else { "" },
                if s.data2d { "2d" } else { "3d" }
            ))?,
            max_z: lf(if s.mp.is_some() {
                "max_z_lines_mp"
            } else {
                "max_z_lines"
            })?,
            forces: lf(&format!(
                "boundary_forces{}_{}_{}",
                if s.mp.is_some() { "_mp" } else { "" },
                kernel_name(s.kernel),
                if s.data2d { "2d" } else { "3d" }
            ))?,
        };
        if !s.bodies.is_empty() {
            kernels += ", move_bodies";
        }
        if !s.damping.is_empty() {
            kernels += ", damping";
        }
        let pos_h: Vec<f64> = snap.pos.iter().flatten().copied().collect();
        let vr_h: Vec<f32> = (0..np)
            .flat_map(|i| [snap.vel[i][0], snap.vel[i][1], snap.vel[i][2], snap.rho[i]])
            .collect();
        let st = &stream;
        let a32 = |n: usize| st.alloc_zeros::<u32>(n.max(1)).map_err(cu);
        let af = |n: usize| st.alloc_zeros::<f32>(n.max(1)).map_err(cu);
        let perm_h: Vec<u32> = (0..np as u32).collect();
        let nblocks = (nc + 1).div_ceil(1024);
        let mp = match &s.mp {
            Some(m) => {
                let ph: Vec<u8> = snap
                    .idp
                    .iter()
                    .map(|&id| s.phase_of_id[id as usize])
                    .collect();
                let csf = m.csf();
                let n_csf = if csf { np } else { 0 };
                Some(MpArrays {
                    consts: *m,
                    csf,
                    phase: st.clone_htod(&ph).map_err(cu)?,
                    press: af(np)?,
                    colour: af(2 * n_csf)?,
                    gradc: af(4 * n_csf)?,
                })
            }
            None => None,
        };
        let window = match win {
            Some((w, margins)) => Some(WindowState {
                w,
                full: s.grid.n,
                margins,
                bbox: st.alloc_zeros::<i32>(6).map_err(cu)?,
                extent: None,
                changes: 0,
            }),
            None => None,
        };
        let mut b = CudaBackend {
            window,
            nc_full: nc,
            mp,
            kernels,
            motion: crate::motion::Motion::new(s.bodies.clone(), time),
            damping_zones: (!s.damping.is_empty()).then(|| DampingZones::new(&s.damping)),
            pos: st.clone_htod(&pos_h).map_err(cu)?,
            velrho: st.clone_htod(&vr_h).map_err(cu)?,
            prev: st.clone_htod(&vr_h).map_err(cu)?,
            idp: st.clone_htod(&snap.idp).map_err(cu)?,
            out: st.alloc_zeros::<u8>(np.max(1)).map_err(cu)?,
            posc: af(4 * np)?,
            acear: st.alloc_zeros::<f64>(3 * np.max(1)).map_err(cu)?,
            viscdt: af(if s.mp.is_some() { np } else { 1 })?,
            key: a32(np)?,
            perm: st.clone_htod(&perm_h).map_err(cu)?,
            begin_b: a32(nc + 2)?,
            begin_f: a32(nc + 2)?,
            block_sum: a32(nblocks)?,
            partial: af(3 * partial_blocks(np))?,
            result: af(4)?,
            s_u8: st.alloc_zeros::<u8>(np.max(1)).map_err(cu)?,
            time,
            verlet_count: 0,
            dt_next: dt_next.unwrap_or(s.dt_ini),
            excluded: Vec::new(),
            dt_modif: 0,
            np0: np,
            prof: match std::env::var_os("SPHYRNA_PROFILE") {
                Some(_) => Some(PhaseTimer::new(&stream)?),
                None => None,
            },
            name,
            f,
            stream,
            p,
            s,
        };
        b.sort(true)?;
        Ok(b)
    }

    fn np(&self) -> usize {
        self.p.np as usize
    }

    /// With profiling on, books the device work queued since the previous mark to `phase`.
    fn mark(&mut self, phase: &'static str) -> Result<()> {
        match self.prof.as_mut() {
            Some(p) => p.mark(&self.stream, phase),
            None => Ok(()),
        }
    }

    /// Counting sort by cell of [first, np) (boundary at start-up, fluid every step) with the
    /// order within a cell fixed by particle id, so runs are reproducible bit for bit.
    fn sort_range(&mut self, first: usize, bound: bool) -> Result<()> {
        let np = self.np();
        let last = if bound { self.p.npb as usize } else { np };
        let n = last - first;
        let nc = self.p.ncells as usize;
        let nkeys = nc + 1;
        let mut p = self.p;
        p.np = last as u32;
        let (first_u, n_u, nkeys_u) = (first as u32, n as u32, nkeys as u32);
        let st = self.stream.clone();
        let begin = if bound {
            &mut self.begin_b
        } else {
            &mut self.begin_f
        };
        st.memset_zeros(begin).map_err(cu)?;
        if n > 0 {
            let bound_i = bound as i32;
            let null = 0u64;
            let mut l = self.f.cell_keys.args(&st);
            l.arg(&p)
                .arg(&first_u)
                .arg(&bound_i)
                .arg(&self.pos)
                .arg(&self.out)
                .arg(&mut self.key)
                .arg(&mut *begin);
            match self.window.as_mut() {
                Some(w) if !bound => l.arg(&mut w.bbox),
                _ => l.arg(&null),
            };
            unsafe { l.launch(cfg(n, BS)) }?;
        }
        self.mark("sort: cell keys")?;
        let begin = if bound {
            &mut self.begin_b
        } else {
            &mut self.begin_f
        };
        let nblocks = nkeys.div_ceil(1024) as u32;
        let mut l = self.f.scan_blocks.args(&st);
        l.arg(&nkeys_u).arg(&mut *begin).arg(&mut self.block_sum);
        unsafe {
            l.launch(LaunchConfig {
                grid_dim: (nblocks, 1, 1),
                block_dim: (1024, 1, 1),
                shared_mem_bytes: 0,
            })
        }?;
        let mut l = self.f.scan_sums.args(&st);
        l.arg(&nblocks).arg(&mut self.block_sum);
        unsafe {
            l.launch(LaunchConfig {
                grid_dim: (1, 1, 1),
                block_dim: (1024, 1, 1),
                shared_mem_bytes: 0,
            })
        }?;
        let mut l = self.f.scan_add.args(&st);
        l.arg(&nkeys_u)
            .arg(&first_u)
            .arg(&self.block_sum)
            .arg(&mut *begin);
        unsafe { l.launch(cfg(nkeys, BS)) }?;
        self.mark("sort: scan")?;
        if n == 0 {
            return Ok(());
        }
        let begin = if bound {
            &mut self.begin_b
        } else {
            &mut self.begin_f
        };
        let mut l = self.f.scatter.args(&st);
        l.arg(&first_u)
            .arg(&n_u)
            .arg(&self.key)
            .arg(&mut *begin)
            .arg(&mut self.perm);
        unsafe { l.launch(cfg(n, BS)) }?;
        self.mark("sort: scatter")?;
        let begin = if bound { &self.begin_b } else { &self.begin_f };
        let mut l = self.f.sort_cells.args(&st);
        l.arg(&nkeys_u)
            .arg(begin)
            .arg(&self.idp)
            .arg(&mut self.perm);
        unsafe { l.launch(cfg(nkeys, BS)) }?;
        self.mark("sort: order in cells")?;
        self.gather_all()?;
        self.mark("sort: gathers + cell positions")
    }

    /// Reorders every per-particle array by `perm` over [0, np) (the identity outside the
    /// range just sorted) and writes the cell-relative positions. The scratch buffers are
    /// arrays that are dead at this point of a step, which then swap roles with the array
    /// gathered: the cell positions (16 bytes a particle, rewritten here) for the velocities,
    /// then the old velocity buffer for the previous ones; the accelerations (24 bytes a
    /// particle, written by the next interaction) for the positions, with the cell positions
    /// into the old buffer of the previous velocities; the sort keys for the ids; only the
    /// flags have a scratch of their own. Each swap keeps buffer sizes with their roles.
    fn gather_all(&mut self) -> Result<()> {
        let st = self.stream.clone();
        let nn = self.p.np;
        let c = cfg(nn as usize, BS);
        macro_rules! gather {
            ($func:expr, $arr:expr, $scratch:expr) => {{
                let mut l = $func.args(&st);
                l.arg(&0u32)
                    .arg(&nn)
                    .arg(&self.perm)
                    .arg(&$arr)
                    .arg(&mut $scratch);
                unsafe { l.launch(c) }?;
                std::mem::swap(&mut $arr, &mut $scratch);
            }};
        }
        gather!(self.f.gather_f4, self.velrho, self.posc);
        gather!(self.f.gather_f4, self.prev, self.posc);
        let mut l = self.f.gather_pos_cell.args(&st);
        l.arg(&self.p)
            .arg(&self.perm)
            .arg(&self.pos)
            .arg(&mut self.acear)
            .arg(&mut self.posc);
        unsafe { l.launch(c) }?;
        std::mem::swap(&mut self.pos, &mut self.acear);
        let mut l = self.f.gather_id_out.args(&st);
        l.arg(&0u32)
            .arg(&nn)
            .arg(&self.perm)
            .arg(&self.idp)
            .arg(&mut self.key)
            .arg(&self.out)
            .arg(&mut self.s_u8);
        unsafe { l.launch(c) }?;
        std::mem::swap(&mut self.idp, &mut self.key);
        std::mem::swap(&mut self.out, &mut self.s_u8);
        if let Some(m) = self.mp.as_mut() {
            gather!(self.f.gather_u8, m.phase, self.s_u8);
        }
        Ok(())
    }

    /// `perm` = identity over [0, np): a sort permutes only its own range.
    fn reset_perm(&mut self) -> Result<()> {
        let np = self.p.np;
        let mut l = self.f.fill_identity.args(&self.stream);
        l.arg(&np).arg(&mut self.perm);
        unsafe { l.launch(cfg(np as usize, BS)) }?;
        Ok(())
    }

    /// Sort (boundary too at start-up and whenever bodies move), drop excluded particles,
    /// cell-relative positions.
    fn sort(&mut self, init: bool) -> Result<()> {
        let mut bound = init || !self.motion.is_empty();
        // A new window re-indexes the cells: the boundary is sorted again.
        if let Some(w) = self.window.as_mut()
            && let Some((lo, hi)) = w.extent
            && let Some(n) = window::refit(w.w, lo, hi, w.full, w.margins)
        {
            w.w = n;
            w.changes += 1;
            self.p.set_window(n);
            bound = true;
        }
        if bound {
            self.reset_perm()?;
            self.sort_range(0, true)?;
            self.reset_perm()?;
        }
        if let Some(w) = self.window.as_mut() {
            let mut l = self.f.reset_bbox.args(&self.stream);
            l.arg(&mut w.bbox);
            unsafe { l.launch(cfg(32, 32)) }?;
        }
        if bound || self.window.is_some() {
            self.mark("sort: identity + bbox")?;
        }
        let npb = self.p.npb as usize;
        self.sort_range(npb, false)?;
        // Excluded particles sit in the last bucket, after begin_f[ncells].
        let nc = self.p.ncells as usize;
        let mut first_out = [0u32; 1];
        self.stream
            .memcpy_dtoh(&self.begin_f.slice(nc..nc + 1), &mut first_out)
            .map_err(cu)?;
        let keep = first_out[0] as usize;
        if let Some(w) = self.window.as_mut() {
            let mut bb = [0i32; 6];
            self.stream.memcpy_dtoh(&w.bbox, &mut bb).map_err(cu)?;
            w.extent = window::extent(bb);
        }
        if keep < self.np() {
            self.take_excluded(keep)?;
            self.p.np = keep as u32;
        }
        self.mark("sort: exclusion")?;
        Ok(())
    }

    /// Moves the bodies to time `t` (numerics.md A14); the next sort re-sorts the boundary.
    fn move_bodies(&mut self, t: f64) -> Result<()> {
        let Some(f) = &self.f.move_bodies else {
            return Ok(());
        };
        let b = BodySteps::new(&self.motion.steps_to(t));
        let npb = self.p.npb as usize;
        let mut l = f.args(&self.stream);
        l.arg(&self.p)
            .arg(&b)
            .arg(&self.idp)
            .arg(&mut self.pos)
            .arg(&mut self.velrho);
        unsafe { l.launch(cfg(npb, BS)) }?;
        Ok(())
    }

    /// Damping zones on the fluid velocities after the update (numerics.md A16).
    fn damp(&mut self, dt: f64) -> Result<()> {
        let (Some(f), Some(z)) = (&self.f.damping, &self.damping_zones) else {
            return Ok(());
        };
        let nf = self.np() - self.p.npb as usize;
        let mut l = f.args(&self.stream);
        l.arg(&self.p)
            .arg(z)
            .arg(&dt)
            .arg(&self.pos)
            .arg(&mut self.velrho);
        unsafe { l.launch(cfg(nf, BS)) }?;
        Ok(())
    }

    /// Copies the excluded tail [keep, np) to the host for PartOut.
    fn take_excluded(&mut self, keep: usize) -> Result<()> {
        let np = self.np();
        let st = &self.stream;
        let pos = st
            .clone_dtoh(&self.pos.slice(3 * keep..3 * np))
            .map_err(cu)?;
        let vr = st
            .clone_dtoh(&self.velrho.slice(4 * keep..4 * np))
            .map_err(cu)?;
        let idp = st.clone_dtoh(&self.idp.slice(keep..np)).map_err(cu)?;
        let out = st.clone_dtoh(&self.out.slice(keep..np)).map_err(cu)?;
        for k in 0..np - keep {
            self.excluded.push(Excluded {
                idp: idp[k],
                pos: [pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]],
                vel: [vr[4 * k], vr[4 * k + 1], vr[4 * k + 2]],
                rho: vr[4 * k + 3],
                motive: match out[k] {
                    1 => OutMotive::Position,
                    2 => OutMotive::Density,
                    _ => OutMotive::Movement,
                },
            });
        }
        // Clear the flags of the slots that are reused.
        st.memset_zeros(&mut self.out.slice_mut(keep..np))
            .map_err(cu)?;
        Ok(())
    }

    /// Interaction (boundary and fluid kernels) and the fused dt reduction; returns
    /// (max |a|, max |v|, max viscous-dt term).
    fn interaction(&mut self) -> Result<(f64, f64, f64)> {
        let npb = self.p.npb as usize;
        let nf = self.np() - npb;
        if self.mp.is_some() {
            self.interaction_mp(npb, nf)?;
            self.mark("interaction")?;
            self.reduce()
        } else {
            // The force kernels reduce the dt terms per block themselves.
            let blocks = self.interaction_single(npb, nf)?;
            self.mark("interaction")?;
            self.reduce_partials(blocks)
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
    fn interaction_single(&mut self, npb: usize, nf: usize) -> Result<u32> {
        let st = self.stream.clone();
        let blocks_f = nf.div_ceil(BS_FORCES as usize);
        let blocks_b = npb.div_ceil(BS_FORCES as usize);
        if nf > 0 {
            // (p_j, 1/rho_j) of every particle, 8 bytes each, in the last third of the
            // acceleration buffer: its 24 bytes a particle are the position gather's scratch,
            // and the accelerations (float4) fill only the first 16 (`pterms_split`).
            let (mut ace, mut pterms) = pterms_split(&mut self.acear);
            let mut l = self.f.pressure_terms.args(&st);
            l.arg(&self.p).arg(&self.velrho).arg(&mut pterms);
            unsafe { l.launch(cfg(npb + nf, BS)) }?;
            let mut l = self.f.fluid.args(&st);
            l.arg(&self.p)
                .arg(&self.posc)
                .arg(&self.velrho)
                .arg(&self.begin_b)
                .arg(&self.begin_f)
                .arg(&mut pterms)
                .arg(&mut ace)
                .arg(&mut self.partial);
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

    /// The dt reduction over the arrays (two-phase kernels); returns (max |a|, max |v|, max
    /// viscous-dt term).
    fn reduce(&mut self) -> Result<(f64, f64, f64)> {
        let st = self.stream.clone();
        let blocks = (self.np() as u32).div_ceil(BS).clamp(1, REDUCE_BLOCKS);
        let mut l = self.f.reduce_dt.args(&st);
        l.arg(&self.p)
            .arg(&self.acear)
            .arg(&self.velrho)
            .arg(&self.viscdt)
            .arg(&mut self.partial);
        unsafe {
            l.launch(LaunchConfig {
                grid_dim: (blocks, 1, 1),
                block_dim: (BS, 1, 1),
                shared_mem_bytes: 0,
            })
        }?;
        self.reduce_partials(blocks)
    }

    /// The second stage of the dt reduction over `blocks` partials, and its copy to the host;
    /// returns (max |a|, max |v|, max viscous-dt term).
    fn reduce_partials(&mut self, blocks: u32) -> Result<(f64, f64, f64)> {
        let st = self.stream.clone();
        let mut l = self.f.reduce_partials.args(&st);
        l.arg(&blocks).arg(&self.partial).arg(&mut self.result);
        unsafe {
            l.launch(LaunchConfig {
                grid_dim: (1, 1, 1),
                block_dim: (BS, 1, 1),
                shared_mem_bytes: 0,
            })
        }?;
        let mut r = [0f32; 4];
        st.memcpy_dtoh(&self.result, &mut r).map_err(cu)?;
        self.mark("reduction + dt copy")?;
        Ok(((r[0] as f64).sqrt(), (r[1] as f64).sqrt(), r[2] as f64))
    }

    fn compute_dt(&mut self, amax: f64, vmax: f64, visc: f64) -> Result<f64> {
        let (dt, modified) = match self.s.choose_dt(amax, vmax, visc) {
            Ok(r) => r,
            Err(m) => return Err(self.diagnose(&format!("{m} on the GPU"))),
        };
        self.dt_modif += modified as u64;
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
        crate::backend::diagnose_unstable(what, self.time, &Backend::snapshot(self), &ace)
    }

    fn step_verlet(&mut self, nsteps: u32) -> Result<f64> {
        let (a, v, c) = self.interaction()?;
        let dt = self.compute_dt(a, v, c)?;
        self.verlet_count += 1;
        let euler = self.verlet_count >= nsteps;
        if euler {
            self.verlet_count = 0;
        }
        let euler_i = euler as i32;
        let np_now = self.np();
        let mut l = self.f.update_verlet.args(&self.stream);
        l.arg(&self.p)
            .arg(&dt)
            .arg(&euler_i)
            .arg(&self.acear)
            .arg(&mut self.pos)
            .arg(&mut self.velrho)
            .arg(&mut self.prev)
            .arg(&mut self.out);
        unsafe { l.launch(cfg(np_now, BS)) }?;
        self.damp(dt)?;
        self.move_bodies(self.time + dt)?;
        self.mark("update")?;
        self.time += dt;
        self.sort(false)?;
        Ok(dt)
    }

    fn step_symplectic(&mut self) -> Result<f64> {
        let dt = self.dt_next;
        let (a, v, c) = self.interaction()?;
        let dt_pre = self.compute_dt(a, v, c)?;
        let np_now = self.np();
        let mut l = self.f.update_sym_pre.args(&self.stream);
        l.arg(&self.p)
            .arg(&dt)
            .arg(&self.acear)
            .arg(&mut self.pos)
            .arg(&mut self.velrho)
            .arg(&mut self.prev);
        unsafe { l.launch(cfg(np_now, BS)) }?;
        self.move_bodies(self.time + 0.5 * dt)?;
        self.mark("update")?;
        self.sort(false)?;
        let (a, v, c) = self.interaction()?;
        let dt_cor = self.compute_dt(a, v, c)?;
        let np_now = self.np();
        let mut l = self.f.update_sym_cor.args(&self.stream);
        l.arg(&self.p)
            .arg(&dt)
            .arg(&self.acear)
            .arg(&mut self.pos)
            .arg(&mut self.velrho)
            .arg(&self.prev)
            .arg(&mut self.out);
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
        self.sort(false)?;
        Ok(dt)
    }
}

impl Backend for CudaBackend {
    fn describe(&self) -> String {
        let (free, total) = cudarc::driver::result::mem_get_info().unwrap_or((0, 0));
        let cells = match &self.window {
            Some(w) => format!(
                "cell window fitted to the fluid, {} of {} cells now",
                w.w.ncells(),
                self.nc_full
            ),
            None => format!("all {} cells", self.nc_full),
        };
        format!(
            "GPU {} ({} MiB, {} MiB free), PTX compute_90; Kernels: {}; {cells}",
            self.name,
            total >> 20,
            free >> 20,
            self.kernels
        )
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
        self.p.np as usize
    }
    fn snapshot(&self) -> Snapshot {
        let np = self.p.np as usize;
        let st = &self.stream;
        let pos = st
            .clone_dtoh(&self.pos.slice(0..3 * np))
            .unwrap_or_default();
        let vr = st
            .clone_dtoh(&self.velrho.slice(0..4 * np))
            .unwrap_or_default();
        let idp = st.clone_dtoh(&self.idp.slice(0..np)).unwrap_or_default();
        Snapshot {
            idp,
            pos: pos.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
            vel: vr.chunks_exact(4).map(|c| [c[0], c[1], c[2]]).collect(),
            rho: vr.chunks_exact(4).map(|c| c[3]).collect(),
        }
    }
    fn drain_excluded(&mut self) -> Vec<Excluded> {
        std::mem::take(&mut self.excluded)
    }
    fn next_dt(&self) -> f64 {
        self.dt_next
    }
    fn memory_bytes(&self) -> usize {
        device_bytes(self.np0, self.nc_full, self.mp.as_ref().map(|m| m.csf))
    }
    fn ncells(&self) -> usize {
        self.nc_full
    }
    fn dt_modified(&self) -> u64 {
        self.dt_modif
    }
    fn sample_points(&mut self, points: &[[f64; 3]]) -> Result<Vec<PointSums>> {
        let n = points.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        let st = self.stream.clone();
        let flat: Vec<f64> = points.iter().flatten().copied().collect();
        let pts = st.clone_htod(&flat).map_err(cu)?;
        let mut out = st.alloc_zeros::<f32>(8 * n).map_err(cu)?;
        let dim = if self.s.data2d { 2 } else { 3 };
        let kw = crate::physics::KernelConsts::new(KernelKind::Wendland, self.s.h, self.s.h, dim);
        let n_u = n as u32;
        let mut l = self.f.sample.args(&st);
        l.arg(&self.p);
        if let Some(m) = &self.mp {
            l.arg(&m.consts);
        }
        l.arg(&kw)
            .arg(&n_u)
            .arg(&pts)
            .arg(&self.pos)
            .arg(&self.velrho);
        if let Some(m) = &self.mp {
            l.arg(&m.phase);
        }
        l.arg(&self.begin_f).arg(&mut out);
        unsafe { l.launch(cfg(n, BS_FORCES)) }?;
        let h = st.clone_dtoh(&out).map_err(cu)?;
        Ok(h.chunks_exact(8)
            .map(|c| PointSums {
                kcorr: c[0] as f64,
                press: c[1] as f64,
                rho: c[2] as f64,
                vel: [c[3] as f64, c[4] as f64, c[5] as f64],
                liquid_vol: c[6] as f64,
                liquid_mass: c[7] as f64,
            })
            .collect())
    }
    fn max_z(&mut self, lines: &[MaxZLine]) -> Result<Vec<f64>> {
        let n = lines.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        let st = self.stream.clone();
        let flat: Vec<f64> = lines
            .iter()
            .flat_map(|l| [l.x, l.y, l.z0, l.z1, l.dist])
            .collect();
        let dl = st.clone_htod(&flat).map_err(cu)?;
        let mut out = st.alloc_zeros::<u64>(n).map_err(cu)?;
        let n_u = n as u32;
        let nf = self.np() - self.p.npb as usize;
        let mut l = self.f.max_z.args(&st);
        l.arg(&self.p);
        if let Some(m) = &self.mp {
            l.arg(&m.consts);
        }
        l.arg(&n_u).arg(&dl).arg(&self.pos);
        if let Some(m) = &self.mp {
            l.arg(&m.phase);
        }
        l.arg(&mut out);
        unsafe { l.launch(cfg(nf, BS)) }?;
        let h = st.clone_dtoh(&out).map_err(cu)?;
        Ok(h.into_iter()
            .map(|b| {
                if b == 0 {
                    f64::NEG_INFINITY
                } else if b >> 63 == 1 {
                    f64::from_bits(b & !(1u64 << 63))
                } else {
                    f64::from_bits(!b)
                }
            })
            .collect())
    }
    fn boundary_forces(&mut self, ranges: &[(u32, u32)]) -> Result<Vec<[f64; 3]>> {
        let n = ranges.len();
        if n == 0 {
            return Ok(Vec::new());
        }
        let st = self.stream.clone();
        let flat: Vec<u32> = ranges.iter().flat_map(|&(a, b)| [a, b]).collect();
        let dr = st.clone_htod(&flat).map_err(cu)?;
        let mut out = st.alloc_zeros::<f64>(3 * n).map_err(cu)?;
        let n_u = n as u32;
        let npb = self.p.npb as usize;
        let mut l = self.f.forces.args(&st);
        l.arg(&self.p);
        if let Some(m) = &self.mp {
            l.arg(&m.consts);
        }
        l.arg(&n_u)
            .arg(&dr)
            .arg(&self.idp)
            .arg(&self.pos)
            .arg(&self.velrho);
        if let Some(m) = &self.mp {
            l.arg(&m.phase);
        }
        l.arg(&self.begin_f).arg(&mut out);
        unsafe { l.launch(cfg(npb, BS)) }?;
        let h = st.clone_dtoh(&out).map_err(cu)?;
        Ok(h.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect())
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
        let win = self.window.as_ref().map_or(String::new(), |w| {
            format!(
                "; cell window {} of {} cells at the end, {} changes",
                w.w.ncells(),
                self.nc_full,
                w.changes
            )
        });
        Some(format!(
            "GPU phases (CUDA events): {} of {:.3} s{win}",
            parts.join(", "),
            tot
        ))
    }
}

/// Runs a pair-term check kernel `name(consts, n, in, out)` on rows of 8 inputs and returns
/// `nout` outputs per row.
fn run_check_kernel<T: super::launch::ByValue>(
    name: &str,
    consts: T,
    input: &[f32],
    nout: usize,
    device: usize,
) -> Result<Vec<f32>> {
    if !super::driver_present() {
        return Err(Error::Run(
            "no CUDA driver (libcuda) on this machine".into(),
        ));
    }
    let ctx = CudaContext::new(device).map_err(cu)?;
    let st = ctx.default_stream();
    let m = load_module(&ctx)?;
    let f = Kernel::load(&m, &ptx_signatures(PTX), name)?;
    let n = input.len() / 8;
    let din = st.clone_htod(input).map_err(cu)?;
    let mut dout = st.alloc_zeros::<f32>(nout * n).map_err(cu)?;
    let n_u = n as u32;
    let mut l = f.args(&st);
    l.arg(&consts).arg(&n_u).arg(&din).arg(&mut dout);
    unsafe { l.launch(cfg(n, BS)) }?;
    st.clone_dtoh(&dout).map_err(cu)
}

/// Evaluates every CUDA pair-term twin on `n` random input rows (8 floats each, layout of
/// `pair_terms_check` in cuda/sph.cu); returns 11 outputs per row.
pub fn gpu_pair_terms(k: KernelConsts, input: &[f32], device: usize) -> Result<Vec<f32>> {
    run_check_kernel("pair_terms_check", k, input, 11, device)
}

/// Evaluates the two-phase CUDA twins on random rows (8 floats each, layout of
/// `mp_pair_terms_check` in cuda/multiphase.cuh); returns 13 outputs per row.
pub fn gpu_mp_pair_terms(
    m: crate::physics::multiphase::MpConsts,
    input: &[f32],
    device: usize,
) -> Result<Vec<f32>> {
    run_check_kernel("mp_pair_terms_check", m, input, 13, device)
}

/// Evaluates the CUDA `damping_factor` twin for zone 0 of `z` on rows of 8 floats
/// (x, dt, unused...); returns the 3 component factors per row.
pub fn gpu_damping_factors(z: DampingZones, input: &[f32], device: usize) -> Result<Vec<f32>> {
    run_check_kernel("damping_check", z, input, 3, device)
}

#[cfg(test)]
mod tests {
    use super::device_bytes;
    use crate::backend::Setup;
    use crate::case::{self, Overrides};
    use std::path::Path;

    /// The CUDA issue's memory bar: at most 120 device bytes a particle for the 3-D SPHERIC-2
    /// case at about 4 M particles (dp 0.006), every array counted as `device_bytes` counts it
    /// (the figure the GPU run logs and BENCHMARKS.md quotes).
    #[test]
    fn spheric2_at_4m_particles_fits_120_device_bytes_a_particle() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/Spheric2_Def.xml");
        let over = Overrides {
            dp: Some(0.006),
            ..Default::default()
        };
        let c = case::load(&path, &over).expect("Spheric2 loads");
        let np = c.np();
        assert!((4_000_000..4_400_000).contains(&np), "{np} particles");
        let s = Setup::new(&c);
        let per = device_bytes(np, s.grid.ncells(), None) as f64 / np as f64;
        assert!(per <= 120.0, "{per:.1} device bytes a particle (bar 120)");
        assert!(per > 100.0, "{per:.1}: the count misses arrays");
    }
}
