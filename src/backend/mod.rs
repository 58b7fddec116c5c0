//! Backends: the boundary between the solver driver and where the particles live. The CPU
//! backend (rayon) is the reference; a CUDA backend implements the same trait.

pub mod cpu;
pub mod cuda;
pub mod setup;

use crate::error::{Error, Result};
use crate::integrator::OutMotive;
pub use setup::Setup;

/// Particle arrays in the backend's internal (cell-sorted) order, for output.
#[derive(Debug, Clone, Default)]
pub struct Snapshot {
    pub idp: Vec<u32>,
    pub pos: Vec<[f64; 3]>,
    pub vel: Vec<[f32; 3]>,
    pub rho: Vec<f32>,
}

/// What the integrator carries from one step to the next besides the particles' positions,
/// velocities and densities. Kept beside each Part file (`output::restart`), so that a run
/// resumed from that Part continues bit for bit.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct StepState {
    /// The dt the next step starts from (Symplectic's dt of the predictor, numerics.md A9.2).
    pub dt_next: f64,
    /// Verlet steps since the last Euler step (numerics.md A9.1).
    pub verlet_count: u32,
    /// Verlet's velocity and density at step n-1, in the order of the snapshot taken with
    /// it; empty under Symplectic (and where they are not known: they are then taken equal to
    /// the state at n, as at the start of a run).
    pub prev_vel: Vec<[f32; 3]>,
    pub prev_rho: Vec<f32>,
    /// Times dt fell below DtMin so far.
    pub dt_modified: u64,
    /// SPS: each particle's tau/rho^2 (xx, xy, xz, yy, yz, zz), in the snapshot's order;
    /// empty without SPS (and where not known: then zero, as at the start of a run).
    pub sps_tau: Vec<[f32; 6]>,
}

/// A particle excluded during the run (formats.md §2.7).
#[derive(Debug, Clone)]
pub struct Excluded {
    pub idp: u32,
    pub pos: [f64; 3],
    pub vel: [f32; 3],
    pub rho: f32,
    pub motive: OutMotive,
}

/// The error of an unstable step: names the first particle (in `idp` order of the arrays)
/// with a non-finite acceleration, density rate, density or position, as far as the arrays
/// tell. `ace` holds (ax, ay, az, drho/dt) per particle.
pub fn diagnose_unstable(what: &str, time: f64, snap: &Snapshot, ace: &[[f32; 4]]) -> Error {
    let bad = |x: f32| !x.is_finite();
    for i in 0..snap.idp.len() {
        let a = ace.get(i).copied().unwrap_or_default();
        let quantity = if a[..3].iter().any(|&x| bad(x)) {
            Some("acceleration")
        } else if bad(a[3]) || bad(snap.rho[i]) {
            Some("density")
        } else if snap.pos[i].iter().any(|x| !x.is_finite()) {
            Some("position")
        } else {
            None
        };
        if let Some(qn) = quantity {
            return crate::error::Error::Run(format!(
                "{what} at t={time:.6} s: particle id {} has a non-finite {qn} (pos {:?}, rho {})",
                snap.idp[i], snap.pos[i], snap.rho[i]
            ));
        }
    }
    crate::error::Error::Run(format!("{what} at t={time:.6} s"))
}

/// Kernel sums at one sampling point over the fluid particles j (Wendland kernel, as
/// MeasureTool): kcorr = sum V_j W, press/rho/vel = sum V_j W (p_j, rho_j, v_j), and over the
/// liquid phases only liquid_vol = sum V_j W and liquid_mass = sum m_j W (V_j = m_j / rho_j).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PointSums {
    pub kcorr: f64,
    pub press: f64,
    pub rho: f64,
    pub vel: [f64; 3],
    pub liquid_vol: f64,
    pub liquid_mass: f64,
}

/// A vertical segment for the MaxZ gauge: liquid particles with horizontal distance to
/// (x, y) below `dist` (only x counts in 2-D) and z0 <= z <= z1.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MaxZLine {
    pub x: f64,
    pub y: f64,
    pub z0: f64,
    pub z1: f64,
    pub dist: f64,
}

/// Liquid phases for the surface gauges: rest density at least half the densest phase's
/// (a single-phase fluid is liquid). CUDA twin in cuda/flume.cuh.
pub fn is_liquid(rho0: f32, rho0_max: f32) -> bool {
    rho0 >= 0.5 * rho0_max
}

pub trait Backend {
    /// One line naming the device.
    fn describe(&self) -> String;
    /// Advances one time step and returns the dt used.
    fn step(&mut self) -> Result<f64>;
    fn time(&self) -> f64;
    fn np(&self) -> usize;
    fn snapshot(&self) -> Snapshot;
    /// Particles excluded since the last call.
    fn drain_excluded(&mut self) -> Vec<Excluded>;
    /// The dt the next Symplectic step will use (saved in Part files for restarts).
    fn next_dt(&self) -> f64;
    /// The integrator's state, its per-particle arrays in the order of [`Backend::snapshot`].
    fn step_state(&self) -> StepState;
    /// Brings the neighbour lists to what a run starting from the current particles would
    /// build (the GPU's cell lists, kept over a few steps, sorted afresh), so that a run resumed
    /// from the snapshot taken now continues as this one does. Called before each PART.
    fn settle(&mut self) -> Result<()> {
        Ok(())
    }
    /// Bytes of the per-particle and per-cell arrays in use (their lengths, not what the
    /// allocator holds: a run resumed from a Part file reports what the run it continues
    /// reports, and writes the same Part files).
    fn memory_bytes(&self) -> usize;
    fn ncells(&self) -> usize;
    /// Number of times dt fell below DtMin and was raised to it.
    fn dt_modified(&self) -> u64;
    /// Number of those steps whose own dt lay more than `setup::DT_RAISE_FAR` below DtMin.
    fn dt_raised_far(&self) -> u64;
    /// Kernel sums at `points` from the current particles (gauges, probes).
    fn sample_points(&mut self, points: &[[f64; 3]]) -> Result<Vec<PointSums>>;
    /// Highest liquid particle on each line (-inf where none).
    fn max_z(&mut self, lines: &[MaxZLine]) -> Result<Vec<f64>>;
    /// Fluid pressure force [N] on the boundary particles with ids in each [begin, end)
    /// (the `<force>` gauge; `physics::force::boundary_pressure_force`).
    fn boundary_forces(&mut self, ranges: &[(u32, u32)]) -> Result<Vec<[f64; 3]>>;
    /// Time per phase of a step, when profiling was asked for (`SPHYRNA_PROFILE=1`).
    fn profile(&self) -> Option<String> {
        None
    }
}
