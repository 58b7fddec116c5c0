//! sphyrna: a weakly-compressible SPH solver that follows DualSPHysics (case XML, numerics,
//! output files), with a rayon CPU backend.
//!
//! Architecture: `case` (input) → `backend` (where particles live; uses `physics`,
//! `neighbour`, `integrator`) → `output` (DualSPHysics files), driven by `run`; `post` holds
//! the post-processing tools, `dsph` the DualSPHysics tool personalities (their names, flags
//! and files) and `validation` the error metrics against reference data.

// Index loops over the three components read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

pub mod backend;
pub mod bench;
pub mod case;
pub mod dsph;
pub mod error;
pub mod gpucheck;
pub mod integrator;
pub mod motion;
pub mod neighbour;
pub mod output;
pub mod physics;
pub mod post;
pub mod probes;
pub mod run;
pub mod shared;
pub mod sysmem;
pub mod validation;
pub mod vec3;

pub use error::{Error, Result};
