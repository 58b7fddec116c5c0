//! Which kernels a run loads: one PTX variant per (kernel, viscosity, density diffusion,
//! dimension, pair loop), so a case runs only the code it uses (numerics.md B6).

use super::{FATBIN, PTX, cu};
use crate::backend::Setup;
use crate::backend::cuda::launch::{Kernel, ptx_signatures};
use crate::case::params::{DensityDiffusion, KernelKind, ViscoKind};
use crate::error::{Error, Result};
use cudarc::driver::CudaContext;
use cudarc::nvrtc::Ptx;
use std::sync::Arc;

/// The kernels of a run: those every case launches, the variants its formulation selects, and
/// the optional ones of the features it uses (None when it does not).
pub(super) struct Funcs {
    pub(super) fluid: Kernel,
    pub(super) bound: Kernel,
    pub(super) cell_keys: Kernel,
    pub(super) reduce_boxes: Kernel,
    pub(super) scan_blocks: Kernel,
    pub(super) scan_sums: Kernel,
    pub(super) scan_add: Kernel,
    pub(super) scatter: Kernel,
    pub(super) sort_cells: Kernel,
    pub(super) mark_near_boundary: Kernel,
    pub(super) gather_f4: Kernel,
    pub(super) gather_pos_cell: Kernel,
    pub(super) gather_id_out: Kernel,
    pub(super) fill_identity: Kernel,
    pub(super) launch_order: Kernel,
    pub(super) gather_u8: Kernel,
    pub(super) pressure_terms: Kernel,
    pub(super) reduce_dt: Kernel,
    pub(super) reduce_partials: Kernel,
    pub(super) update_verlet: Kernel,
    pub(super) update_sym_pre: Kernel,
    pub(super) update_sym_cor: Kernel,
    pub(super) mp: Option<MpFuncs>,
    /// Wave-flume kernels (cuda/flume.cuh), loaded when the case uses them.
    pub(super) move_bodies: Option<Kernel>,
    pub(super) damping: Option<Kernel>,
    pub(super) sample: Kernel,
    pub(super) max_z: Kernel,
    /// Force gauges (launched only when a case has them).
    pub(super) forces: Kernel,
}

/// The two-phase kernels (cuda/multiphase.cuh), loaded only for two-phase cases.
pub(super) struct MpFuncs {
    pub(super) press: Kernel,
    pub(super) colour: Kernel,
    pub(super) gradient: Kernel,
    pub(super) bound: Kernel,
    pub(super) fluid: Kernel,
}

/// The kernel part of the PTX variant names (`..._wendland_...`, `..._cubic_...`).
pub(super) fn kernel_name(k: KernelKind) -> &'static str {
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
/// step by default: the buffered loop passes gpu-check and gives the same results bit for bit
/// in 2-D, but it was no faster on the cards (H100, 2-D: +2.6 %, inside the noise; H200, 3-D
/// at cells of 2h/3: -10 %; BENCHMARKS.md, nineteenth and twentieth sessions).
pub(super) fn pair_loop() -> Result<PairLoop> {
    match std::env::var("SPHYRNA_GPU_PAIRS").as_deref() {
        Err(_) | Ok("lockstep") => Ok(PairLoop::LockStep),
        Ok("buffered") => Ok(PairLoop::Buffered),
        Ok(v) => Err(Error::Run(format!(
            "SPHYRNA_GPU_PAIRS={v}: expected lockstep or buffered"
        ))),
    }
}

/// `SPHYRNA_GPU_CARVEOUT=N` (benchmarks): the force kernels ask for N % of each SM's unified
/// L1 and shared memory as shared memory instead of leaving the split to the driver. Changes
/// no result. The driver's own split was the fastest on an H100 in SPHERIC-2: 100 % (the
/// least L1) ran 12 % slower, 0 % 27 % slower (BENCHMARKS.md, twenty-fourth session).
fn force_carveout() -> Result<Option<i32>> {
    let n = super::cells::env_number(
        "SPHYRNA_GPU_CARVEOUT",
        -1,
        |n| (0..=100).contains(n),
        "a percentage, 0 to 100",
    )?;
    Ok((n >= 0).then_some(n))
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
    // Cells finer along x (SPHYRNA_GPU_REACH_X) run the `_ax` lock step; the buffered loops
    // take either cells.
    let ax = if s.grid.reach_x != s.grid.reach {
        "_ax"
    } else {
        ""
    };
    let fluid = match pairs {
        PairLoop::Buffered => "_buf",
        PairLoop::LockStep => ax,
    };
    (
        format!("fluid_forces_{k}_{v}_ddt{d}_{dim}{fluid}"),
        format!("bound_continuity_{k}_{dim}{ax}"),
    )
}

/// The module from the embedded fat binary: the driver runs its sm_90 code on an H100 or
/// H200 as it is and compiles its PTX only for other cards. `SPHYRNA_GPU_MODULE=FILE`
/// (benchmarks) loads a fat binary or cubin, or a PTX file (`.ptx`), instead: kernel variants
/// built from `cuda/sph.cu` with other `-D` flags (scripts/gpu-variant.sh), timed against the
/// embedded kernels with one binary. The launches are checked against the embedded PTX's
/// signatures, so the variant's must be the same: a PTX file's own, or for a binary those of
/// `FILE.entries` (its PTX's `.entry` declarations, which scripts/gpu-variant.sh writes).
pub(super) fn load_module(ctx: &Arc<CudaContext>) -> Result<Arc<cudarc::driver::CudaModule>> {
    let image = match std::env::var_os("SPHYRNA_GPU_MODULE") {
        None => Ptx::from_binary(FATBIN.to_vec()),
        Some(f) => variant_module(&std::path::PathBuf::from(f))?,
    };
    ctx.load_module(image).map_err(cu)
}

/// The kernel variant at `path`, once its kernels' parameters are found to match this
/// binary's.
fn variant_module(path: &std::path::Path) -> Result<Ptx> {
    let what = |e: String| Error::Run(format!("SPHYRNA_GPU_MODULE={}: {e}", path.display()));
    let read = |p: &std::path::Path| {
        std::fs::read(p).map_err(|e| what(format!("cannot read {}: {e}", p.display())))
    };
    let bytes = read(path)?;
    let is_ptx = path.extension().is_some_and(|e| e == "ptx");
    let entries = if is_ptx {
        bytes.clone()
    } else {
        let mut e = path.as_os_str().to_owned();
        e.push(".entries");
        read(std::path::Path::new(&e))?
    };
    let entries =
        String::from_utf8(entries).map_err(|_| what("its PTX entries are not text".into()))?;
    let (want, got) = (ptx_signatures(PTX), ptx_signatures(&entries));
    if want != got {
        let mut names: Vec<&String> = want
            .keys()
            .chain(got.keys())
            .filter(|n| want.get(*n) != got.get(*n))
            .collect();
        names.sort();
        return Err(what(format!(
            "its kernels' parameters differ from this binary's ({}); build it from this checkout's cuda/sph.cu",
            names.first().map_or("", |n| n.as_str())
        )));
    }
    Ok(if is_ptx {
        Ptx::from_src(entries)
    } else {
        Ptx::from_binary(bytes)
    })
}

impl Funcs {
    /// Loads the kernels the case `s` uses from the embedded PTX, each checked against its
    /// `.entry` parameters; returns them with the list of interaction kernels for the log.
    pub(super) fn load(ctx: &Arc<CudaContext>, s: &Setup) -> Result<(Funcs, String)> {
        let m = load_module(ctx)?;
        let (fluid, bound) = variant_names(s, pair_loop()?);
        let mut kernels = format!("{bound}, {fluid}");
        let sigs = ptx_signatures(PTX);
        let lf = |n: &str| Kernel::load(&m, &sigs, n);
        let f = Funcs {
            fluid: lf(&fluid)?,
            bound: lf(&bound)?,
            cell_keys: lf("cell_keys")?,
            reduce_boxes: lf("reduce_boxes")?,
            scan_blocks: lf("scan_blocks")?,
            scan_sums: lf("scan_sums")?,
            scan_add: lf("scan_add")?,
            scatter: lf("scatter")?,
            sort_cells: lf("sort_cells_by_id")?,
            mark_near_boundary: lf("mark_near_boundary")?,
            gather_f4: lf("gather_f4")?,
            gather_pos_cell: lf("gather_pos_cell")?,
            gather_id_out: lf("gather_id_out")?,
            fill_identity: lf("fill_identity")?,
            launch_order: lf("launch_order")?,
            gather_u8: lf("gather_u8")?,
            pressure_terms: lf("pressure_terms")?,
            reduce_dt: lf("reduce_dt")?,
            reduce_partials: lf("reduce_partials")?,
            update_verlet: lf("update_verlet")?,
            update_sym_pre: lf("update_symplectic_pre")?,
            update_sym_cor: lf("update_symplectic_cor")?,
            mp: match &s.mp {
                Some(m) => {
                    let [c, g, b, fl] = mp_variant_names(s, m.csf());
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
        if let Some(pct) = force_carveout()? {
            f.fluid.prefer_shared_carveout(pct)?;
            f.bound.prefer_shared_carveout(pct)?;
            kernels += &format!(" (shared-memory carveout {pct} %)");
        }
        Ok((f, kernels))
    }
}
