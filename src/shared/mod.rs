//! The parameter blocks shared with the CUDA kernels, as bindgen writes them from
//! `cuda/sph_params.h` (`sph_params.rs`, committed; `tests/cuda_params.rs` checks it against a
//! fresh bindgen run, and bindgen's own layout checks hold at compile time). The CPU backend
//! uses the same structs (`KernelConsts`, `PhaseConsts`, `MpConsts`), so both read one
//! definition; their constructors live with the physics they describe.

#[rustfmt::skip]
#[allow(clippy::all, non_camel_case_types, non_upper_case_globals, missing_docs)]
mod sph_params;

pub use sph_params::*;

#[cfg(sphyrna_cuda)]
mod device_repr {
    // SAFETY: plain `#[repr(C)]` structs of numbers, passed by value to the kernels.
    unsafe impl cudarc::driver::DeviceRepr for super::KernelConsts {}
    unsafe impl cudarc::driver::DeviceRepr for super::SphParams {}
    unsafe impl cudarc::driver::DeviceRepr for super::MpConsts {}
    unsafe impl cudarc::driver::DeviceRepr for super::BodySteps {}
    unsafe impl cudarc::driver::DeviceRepr for super::DampingZones {}
    unsafe impl cudarc::driver::DeviceRepr for super::PeriodicConsts {}
}
