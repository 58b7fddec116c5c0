//! Kernel launches checked against the PTX: each launch's argument sizes must equal the
//! parameter list of its kernel's `.entry` in the PTX, or the launch is refused with an error
//! naming the kernel. CUDA itself does not check them: a host that passes one pointer too many
//! or too few makes the kernel read its parameters from the wrong offsets (a fault once found
//! this way: d262a69).

use crate::error::{Error, Result};
use cudarc::driver::{
    CudaFunction, CudaSlice, CudaStream, CudaView, CudaViewMut, DeviceRepr, LaunchArgs,
    LaunchConfig, PushKernelArg,
};
use std::collections::HashMap;

/// Bytes of each `.param` of every `.entry` of a PTX module, by kernel name.
///
/// A parameter is `.param .TYPE name` (`.u32`, `.f64`, ...: the type's width; `.ptr` and
/// alignment qualifiers of pointers ignored) or `.param .align A .b8 name[N]` (a struct passed
/// by value: N bytes).
pub(super) fn ptx_signatures(ptx: &str) -> HashMap<String, Vec<usize>> {
    let mut sigs = HashMap::new();
    let mut rest = ptx;
    while let Some(at) = rest.find(".entry ") {
        let after = &rest[at + ".entry ".len()..];
        let Some(open) = after.find('(') else { break };
        let name = after[..open].trim().to_string();
        let Some(close) = after[open..].find(')') else {
            break;
        };
        let list = &after[open + 1..open + close];
        let params = list
            .split(',')
            .map(str::trim)
            .filter(|p| !p.is_empty())
            .map(param_bytes)
            .collect();
        sigs.insert(name, params);
        rest = &after[open + close..];
    }
    sigs
}

/// Bytes of one PTX parameter declaration (0 when it cannot be read, which no host argument
/// matches).
fn param_bytes(decl: &str) -> usize {
    if let (Some(l), Some(r)) = (decl.rfind('['), decl.rfind(']')) {
        return decl[l + 1..r].trim().parse().unwrap_or(0);
    }
    let ty = decl
        .split_whitespace()
        .skip(1)
        .find(|w| w.starts_with('.') && !matches!(*w, ".ptr" | ".global" | ".const" | ".align"));
    match ty.map(|t| &t[2..]) {
        Some("8") => 1,
        Some("16") => 2,
        Some("32") => 4,
        Some("64") => 8,
        _ => 0,
    }
}

/// A kernel of the module with its name and the parameter sizes its PTX declares.
pub(super) struct Kernel {
    f: CudaFunction,
    name: String,
    params: Vec<usize>,
}

impl Kernel {
    /// Loads `name` from `m`; an error when the module lacks it or `sigs` has no entry for it.
    pub(super) fn load(
        m: &std::sync::Arc<cudarc::driver::CudaModule>,
        sigs: &HashMap<String, Vec<usize>>,
        name: &str,
    ) -> Result<Self> {
        let f = m
            .load_function(name)
            .map_err(|e| Error::Run(format!("CUDA kernel {name}: {e}")))?;
        let params = sigs.get(name).cloned().ok_or_else(|| {
            Error::Run(format!(
                "CUDA kernel {name}: no .entry of that name in the PTX"
            ))
        })?;
        Ok(Self {
            f,
            name: name.to_string(),
            params,
        })
    }

    /// A launch of this kernel on `st`.
    pub(super) fn args<'a>(&'a self, st: &'a CudaStream) -> Launch<'a> {
        Launch {
            inner: st.launch_builder(&self.f),
            k: self,
            sizes: Vec::with_capacity(self.params.len()),
        }
    }
}

/// Bytes a host argument occupies in a kernel's parameter space: a device buffer is one
/// 8-byte pointer, a value its own size.
pub(super) trait ParamBytes {
    fn param_bytes(&self) -> usize;
}

/// Host values passed to kernels by value (scalars and the `#[repr(C)]` parameter structs).
pub(super) trait ByValue: DeviceRepr {}
macro_rules! by_value {
    ($($t:ty),*) => { $(impl ByValue for $t {})* };
}
by_value!(u32, i32, u64, f32, f64);
by_value!(
    super::params::SphParams,
    super::params::BodySteps,
    super::params::DampingZones,
    crate::physics::KernelConsts,
    crate::physics::multiphase::MpConsts,
    crate::shared::PeriodicConsts
);

impl<T: ByValue> ParamBytes for &T {
    fn param_bytes(&self) -> usize {
        std::mem::size_of::<T>()
    }
}
impl<T> ParamBytes for &CudaSlice<T> {
    fn param_bytes(&self) -> usize {
        8
    }
}
impl<T> ParamBytes for &mut CudaSlice<T> {
    fn param_bytes(&self) -> usize {
        8
    }
}
impl<T> ParamBytes for &CudaView<'_, T> {
    fn param_bytes(&self) -> usize {
        8
    }
}
impl<T> ParamBytes for &mut CudaViewMut<'_, T> {
    fn param_bytes(&self) -> usize {
        8
    }
}

/// A kernel launch whose arguments are counted as they are pushed.
pub(super) struct Launch<'a> {
    inner: LaunchArgs<'a>,
    k: &'a Kernel,
    sizes: Vec<usize>,
}

impl<'a> Launch<'a> {
    pub(super) fn arg<T: ParamBytes>(&mut self, v: T) -> &mut Self
    where
        LaunchArgs<'a>: PushKernelArg<T>,
    {
        self.sizes.push(v.param_bytes());
        self.inner.arg(v);
        self
    }

    /// Launches with `cfg` if the arguments match the kernel's parameters.
    ///
    /// # Safety
    /// As `cudarc`'s `LaunchArgs::launch`: the buffers must be large enough for the kernel's
    /// accesses at this configuration.
    pub(super) unsafe fn launch(&mut self, cfg: LaunchConfig) -> Result<()> {
        check_arguments(&self.k.name, &self.k.params, &self.sizes)?;
        // SAFETY: the argument list matches the kernel's parameters (checked above); the
        // caller vouches for the buffer sizes.
        unsafe { self.inner.launch(cfg) }
            .map(|_| ())
            .map_err(|e| Error::Run(format!("CUDA kernel {}: {e}", self.k.name)))
    }
}

/// An error unless the host's argument sizes `host` equal the PTX's parameter sizes `ptx`.
pub(super) fn check_arguments(name: &str, ptx: &[usize], host: &[usize]) -> Result<()> {
    if ptx == host {
        return Ok(());
    }
    Err(Error::Run(format!(
        "CUDA kernel {name}: the host passes {} arguments of {host:?} bytes, the PTX declares {} \
         parameters of {ptx:?} bytes (a launch that does not match its kernel; not launched)",
        host.len(),
        ptx.len()
    )))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_scalar_pointer_and_struct_parameters() {
        let ptx = "\
.visible .entry k1(
	.param .align 4 .b8 k1_param_0[12],
	.param .u32 k1_param_1,
	.param .u64 .ptr .global .align 8 k1_param_2,
	.param .f64 k1_param_3
)
{ ret; }
.visible .entry k2()
{ ret; }
";
        let s = ptx_signatures(ptx);
        assert_eq!(s["k1"], vec![12, 4, 8, 8]);
        assert_eq!(s["k2"], Vec::<usize>::new());
        assert_eq!(s.len(), 2);
    }

    #[test]
    fn a_launch_with_one_argument_too_many_is_refused_by_name() {
        let e = check_arguments("fluid_x", &[256, 8, 8], &[256, 8, 8, 8]).unwrap_err();
        let m = e.to_string();
        assert!(m.contains("fluid_x") && m.contains("4 arguments"), "{m}");
        assert!(check_arguments("k", &[4, 8], &[4, 8]).is_ok());
        assert!(check_arguments("k", &[8, 8], &[4, 8]).is_err());
    }

    /// Every entry of the embedded PTX has readable parameters, and the struct parameters
    /// have the sizes of their Rust twins (the layouts bindgen shares).
    #[test]
    fn embedded_ptx_parameters_are_all_readable() {
        let s = ptx_signatures(super::super::device::PTX);
        assert!(s.len() > 50, "{} entries", s.len());
        for (name, p) in &s {
            assert!(p.iter().all(|&b| b > 0), "{name}: {p:?}");
        }
        let sp = std::mem::size_of::<super::super::params::SphParams>();
        assert_eq!(s["cell_keys"].first(), Some(&sp));
        assert_eq!(s["gather_pos_cell"], vec![sp, 8, 8, 8, 8]);
        assert_eq!(s["reduce_partials"], vec![4, 8, 8, 8, 4]);
    }

    /// The text from `open` (an opening brace) to its closing brace.
    fn block(src: &str, open: usize) -> &str {
        let mut depth = 0;
        for (k, c) in src[open..].char_indices() {
            match c {
                '{' => depth += 1,
                '}' => {
                    depth -= 1;
                    if depth == 0 {
                        return &src[open..open + k + 1];
                    }
                }
                _ => {}
            }
        }
        panic!("unbalanced braces after byte {open}")
    }

    /// Arguments a launch body pushes: (always, only with two phases). A `match` whose arms
    /// each push one argument counts once; `if let Some(m) = &self.mp { ... }` blocks count
    /// for the two-phase kernels only.
    /// The arguments a launch passes: (always, only to the two-phase `_mp` variants, only to
    /// the mDBC2 `_slip` variants, only to the shifting `_shift` variants).
    fn count_args(body: &str) -> (usize, usize, usize, usize) {
        let mut rest = body.to_string();
        let mut mp = 0;
        let mut slip = 0;
        let mut shift = 0;
        let mut always = 0;
        for (cond, n) in [
            ("if let Some(m) = &self.mp {", &mut mp),
            ("if let Some(w) = &self.wall {", &mut slip),
            ("if let Some((_, sh)) = shifting {", &mut shift),
        ] {
            while let Some(at) = rest.find(cond) {
                let open = at + rest[at..].find('{').unwrap();
                let b = block(&rest, open).to_string();
                *n += b.matches(".arg(").count();
                rest.replace_range(at..open + b.len(), "");
            }
        }
        while let Some(at) = rest.find("match ") {
            let open = at + rest[at..].find('{').unwrap();
            let b = block(&rest, open).to_string();
            let (arms, args) = (b.matches("=>").count(), b.matches(".arg(").count());
            assert!(
                arms > 0 && args == arms,
                "a match that pushes {args} arguments in {arms} arms"
            );
            always += 1;
            rest.replace_range(at..open + b.len(), "");
        }
        // keys_args! (device/mod.rs) pushes three arguments, keep_args! two.
        let keys =
            3 * rest.matches("keys_args!(").count() + 2 * rest.matches("keep_args!(").count();
        (
            always + keys + rest.matches(".arg(").count(),
            mp,
            slip,
            shift,
        )
    }

    /// Every launch in device/ passes as many arguments as the PTX entries it may launch
    /// declare parameters, counted from the source, so that CI (which has no GPU) catches a
    /// host and kernel that disagree, as d262a69's did. The sizes are checked at run time
    /// (`Launch::launch`).
    #[test]
    fn every_launch_in_device_passes_its_kernels_parameter_count() {
        let src = concat!(
            include_str!("device/mod.rs"),
            include_str!("device/cells.rs"),
            include_str!("device/checks.rs"),
            include_str!("device/flume.rs"),
            include_str!("device/kernels.rs"),
            include_str!("device/memory.rs"),
            include_str!("device/periodic.rs"),
        );
        let sigs = ptx_signatures(super::super::device::PTX);
        // Funcs fields loaded under a literal name.
        let mut field = HashMap::new();
        for line in src.lines() {
            let t = line.trim();
            if let Some((f, rest)) = t.split_once(": lf(\"")
                && let Some((name, _)) = rest.split_once('"')
            {
                field.insert(format!("self.f.{f}"), name.to_string());
            }
        }
        // Launches of a variant family: (expression, prefix, two-phase variants: Some(yes)).
        let families: &[(&str, &str, Option<bool>)] = &[
            ("fluid_kernel", "fluid_forces_", Some(false)),
            ("self.f.bound", "bound_continuity_", Some(false)),
            ("f.press", "phase_pressures", Some(false)),
            ("f.colour", "colour_smooth_", None),
            ("f.gradient", "colour_gradient_", None),
            ("f.bound", "bound_continuity_mp_", Some(true)),
            ("f.fluid", "fluid_forces_mp_", Some(true)),
            ("self.f.sample", "sample_points_", None),
            ("self.f.max_z", "max_z_lines", None),
            ("self.f.forces", "boundary_forces_", None),
        ];
        // Kernels held under another name (the periodic kernels, the stresses' gather).
        let named: &[(&str, &str)] = &[
            ("pf.count", "periodic_count"),
            ("pf.totals", "periodic_totals"),
            ("pf.scatter", "periodic_scatter"),
            ("pf.gather_pos", "periodic_gather_pos"),
            ("pf.index", "periodic_index"),
            ("pf.offsets", "periodic_offsets"),
            ("pf.refresh", "periodic_refresh"),
            ("pf.copy_bound_density", "periodic_copy_bound_density"),
            ("pf.copy_bound_wall", "periodic_copy_bound_wall"),
            ("pf.mask_ids", "periodic_mask_ids"),
            ("g", "gather_sym3"),
        ];
        // A bare `f`, by the function it is launched in.
        let by_fn: &[(&str, &[&str])] = &[
            ("move_bodies", &["move_bodies"]),
            ("damp", &["damping"]),
            (
                "run_check_kernel",
                &[
                    "pair_terms_check",
                    "mp_pair_terms_check",
                    "damping_check",
                    "mdbc_check",
                    "mdbc2_check",
                ],
            ),
            (
                "mdbc_pass",
                &[
                    "mdbc_ghost_density_wendland_2d",
                    "mdbc_ghost_density_wendland_3d",
                    "mdbc_ghost_density_cubic_2d",
                    "mdbc_ghost_density_cubic_3d",
                ],
            ),
            (
                "mdbc2_pass",
                &[
                    "mdbc2_wall_state_wendland_2d",
                    "mdbc2_wall_state_wendland_3d",
                    "mdbc2_wall_state_cubic_2d",
                    "mdbc2_wall_state_cubic_3d",
                    "mdbc2_wall_state_shepard_wendland_2d",
                    "mdbc2_wall_state_shepard_wendland_3d",
                    "mdbc2_wall_state_shepard_cubic_2d",
                    "mdbc2_wall_state_shepard_cubic_3d",
                ],
            ),
            (
                "sps_pass",
                &[
                    "sps_forces_wendland_2d",
                    "sps_forces_wendland_3d",
                    "sps_forces_cubic_2d",
                    "sps_forces_cubic_3d",
                ],
            ),
            ("gpu_periodic_check", &["periodic_check"]),
            ("gpu_sps_check", &["sps_check"]),
            ("gpu_shifting_check", &["shifting_check"]),
        ];
        let entries = |prefix: &str, mp: Option<bool>| -> Vec<String> {
            let mut v: Vec<String> = sigs
                .keys()
                .filter(|k| k.starts_with(prefix) && mp.is_none_or(|m| k.contains("_mp") == m))
                .cloned()
                .collect();
            v.sort();
            v
        };
        let mut checked = 0;
        let mut sites = 0;
        for (at, _) in src.match_indices(".args(&") {
            sites += 1;
            let start = src[..at].rfind(|c: char| c.is_whitespace()).unwrap() + 1;
            let expr = &src[start..at];
            let from = at + src[at..].find(';').unwrap();
            let to = from + src[from..].find("l.launch(").expect("a launch after .args");
            let (always, mp, slip, shift) = count_args(&src[from..to]);
            let kernels: Vec<String> = if expr == "$func" {
                // The gather! macro: every kernel it is invoked with.
                src.match_indices("gather!(self.f.")
                    .map(|(g, _)| {
                        let f = src[g + "gather!(".len()..].split(',').next().unwrap();
                        field[f].clone()
                    })
                    .collect()
            } else if let Some(name) = field.get(expr) {
                vec![name.clone()]
            } else if let Some(&(_, name)) = named.iter().find(|n| n.0 == expr) {
                vec![name.to_string()]
            } else if let Some(&(_, prefix, mp)) = families.iter().find(|f| f.0 == expr) {
                entries(prefix, mp)
            } else if expr == "f" {
                let fname = src[..at].rsplit("fn ").next().unwrap();
                let fname = fname.split(['(', '<']).next().unwrap();
                let (_, names) = by_fn
                    .iter()
                    .find(|(n, _)| *n == fname)
                    .unwrap_or_else(|| panic!("a launch of `f` in fn {fname}: which kernel?"));
                names.iter().map(|n| n.to_string()).collect()
            } else {
                panic!("a launch of `{expr}`: which kernel? (add it to this test)")
            };
            assert!(
                !kernels.is_empty(),
                "no PTX entry for the launch of `{expr}`"
            );
            for k in &kernels {
                let want = always
                    + if k.contains("_mp") { mp } else { 0 }
                    + if k.contains("_slip") { slip } else { 0 }
                    + if k.ends_with("_shift") { shift } else { 0 };
                let have = sigs.get(k).map(Vec::len);
                assert_eq!(
                    have,
                    Some(want),
                    "kernel {k}: PTX parameters against the {want} arguments device/ passes at `{expr}`"
                );
                checked += 1;
            }
        }
        assert_eq!(
            sites, 53,
            "launch sites found in device/ (update when adding one)"
        );
        assert!(checked > 100, "{checked} kernel launches checked");
    }
}
