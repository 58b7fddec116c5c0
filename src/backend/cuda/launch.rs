//! Kernel launches checked against the PTX: each launch's argument sizes must equal the
//! parameter list of its kernel's `.entry` in the PTX, or the launch is refused with an error
//! naming the kernel. CUDA itself does not check them: a host that passes one pointer too many
//! or too few makes the kernel read its parameters from the wrong offsets (BENCHMARKS.md,
//! eleventh session: d262a69).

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
    crate::physics::multiphase::MpConsts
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
        assert_eq!(s["reduce_partials"], vec![4, 8, 8]);
    }
}
