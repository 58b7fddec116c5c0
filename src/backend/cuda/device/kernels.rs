//! Which kernels a run loads: one PTX variant per (kernel, viscosity, density diffusion,
//! dimension), so a case runs only the code it uses (numerics.md B6).

use super::{FATBIN, PTX, cu};
use crate::backend::Setup;
use crate::backend::cuda::launch::{Kernel, ptx_signatures};
use crate::case::params::{DensityDiffusion, KernelKind, ViscoKind};
use crate::error::Result;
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
    /// The mDBC pass (cuda/mdbc.cuh), loaded for `Boundary=2` cases.
    pub(super) mdbc: Option<Kernel>,
    /// The periodic copies' kernels (cuda/periodic.cuh), loaded for periodic cases.
    pub(super) periodic: Option<super::periodic::PeriodicFuncs>,
    /// The SPS pass and the stresses' gather (cuda/sps.cuh), loaded for laminar+SPS cases.
    pub(super) sps: Option<(Kernel, Kernel)>,
    /// Shifting (cuda/shifting.cuh), loaded for cases with shifting: the fluid kernel that
    /// also sums the shifting terms (the updates turn them into the shifts).
    pub(super) fluid_shift: Option<Kernel>,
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

/// Kernel variant names: one PTX function per (kernel, viscosity, DDT, dimension), so a case
/// runs only the code it uses (numerics.md B6). The `_3d` variants take the 3-D grid finer
/// along x (cells.rs gpu_grid), the `_2d` ones the 2-D grid of one edge.
pub fn variant_names(s: &Setup) -> (String, String) {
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
    // mDBC2's walls (SlipMode 2, 3): the variant that reads their states.
    let slip = if s.mdbc.as_ref().is_some_and(|m| m.slip.mdbc2()) {
        "_slip"
    } else {
        ""
    };
    (
        format!("fluid_forces_{k}_{v}_ddt{d}_{dim}{slip}"),
        format!("bound_continuity_{k}_{dim}"),
    )
}

/// The mDBC pass of a slip mode: the density alone (1), or mDBC2's wall states (2, 3) with
/// the ghost node's first-order or (`_shepard`) Shepard velocity.
pub fn mdbc_pass_name(m: &crate::backend::setup::MdbcSetup) -> &'static str {
    use crate::physics::mdbc::GhostVelocity;
    match (m.slip.mdbc2(), m.ghost_velocity) {
        (false, _) => "mdbc_ghost_density",
        (true, GhostVelocity::FirstOrder) => "mdbc2_wall_state",
        (true, GhostVelocity::Shepard) => "mdbc2_wall_state_shepard",
    }
}

/// The variant of a per-particle pass (`mdbc_ghost_density`, `mdbc2_wall_state`, `sps_forces`) for
/// the case's kernel and dimension: `{pass}_{kernel}_{2d|3d}`.
pub fn pass_variant_name(pass: &str, s: &Setup) -> String {
    format!(
        "{pass}_{}_{}",
        kernel_name(s.kernel),
        if s.data2d { "2d" } else { "3d" }
    )
}

/// The module from the embedded fat binary: the driver runs its sm_90 code on an H100 or
/// H200 as it is and compiles its PTX only for other cards.
pub(super) fn load_module(ctx: &Arc<CudaContext>) -> Result<Arc<cudarc::driver::CudaModule>> {
    ctx.load_module(Ptx::from_binary(FATBIN.to_vec()))
        .map_err(cu)
}

impl Funcs {
    /// Loads the kernels the case `s` uses from the embedded PTX, each checked against its
    /// `.entry` parameters; returns them with the list of interaction kernels for the log.
    pub(super) fn load(ctx: &Arc<CudaContext>, s: &Setup) -> Result<(Funcs, String)> {
        let m = load_module(ctx)?;
        let (fluid, bound) = variant_names(s);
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
            mdbc: match &s.mdbc {
                Some(m) => Some(lf(&pass_variant_name(mdbc_pass_name(m), s))?),
                None => None,
            },
            periodic: match &s.periodic {
                Some(_) => Some(super::periodic::PeriodicFuncs::load(lf)?),
                None => None,
            },
            sps: match &s.sps {
                Some(_) => Some((lf(&pass_variant_name("sps_forces", s))?, lf("gather_sym3")?)),
                None => None,
            },
            fluid_shift: match &s.shifting {
                Some(_) => Some(lf(&format!("{fluid}_shift"))?),
                None => None,
            },
        };
        if s.shifting.is_some() {
            kernels = format!("{kernels}, {fluid}_shift");
        }
        if s.sps.is_some() {
            kernels = format!("{kernels}, {}", pass_variant_name("sps_forces", s));
        }
        if let Some(m) = &s.mdbc {
            kernels = format!("{}, {kernels}", pass_variant_name(mdbc_pass_name(m), s));
        }
        if !s.bodies.is_empty() {
            kernels += ", move_bodies";
        }
        if !s.damping.is_empty() {
            kernels += ", damping";
        }
        if s.periodic.is_some() {
            kernels += ", periodic copies";
        }
        Ok((f, kernels))
    }
}
