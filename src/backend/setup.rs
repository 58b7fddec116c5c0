//! Run constants derived from a case, shared by all backends.

use crate::case::Case;
use crate::case::params::{DensityDiffusion, KernelKind, StepAlgorithm, ViscoKind};
use crate::integrator::OutLimits;
use crate::neighbour::CellGrid;
use crate::physics::{MOV_LIMIT_COEF, PairConsts};

/// Cells of h with a 5 x 5 (x 5) search (DualSPHysics's `CellMode half`): 42 % fewer
/// candidate pairs than cells of 2h in 3-D (numerics.md B2). Measured as fast on the 2-core
/// CPU and faster on the GPU (BENCHMARKS.md).
pub const CELL_REACH: usize = 2;

#[derive(Debug, Clone)]
pub struct Setup {
    pub pair: PairConsts,
    pub kernel: KernelKind,
    pub visco: ViscoKind,
    pub ddt: DensityDiffusion,
    pub step: StepAlgorithm,
    pub grid: CellGrid,
    pub limits: OutLimits,
    pub gravity: [f32; 3],
    pub h: f64,
    pub cs0: f64,
    pub cfl: f64,
    pub dt_ini: f64,
    pub dt_min: f64,
    pub dt_fixed: f64,
    pub data2d: bool,
    pub rho0: f32,
}

impl Setup {
    pub fn new(case: &Case) -> Self {
        let c = &case.constants;
        let p = &case.params;
        let h = c.h;
        let cs0 = c.cs0();
        let (lo, hi) = case.pos_bounds();
        let (map_min, map_max) = case.domain.resolve(lo, hi, h, c.data2d);
        let cell = 2.0 * h;
        let grid = CellGrid::new(map_min, map_max, cell, CELL_REACH, c.data2d);
        let dt_ini = if p.dt_ini > 0.0 { p.dt_ini } else { h / cs0 };
        let dt_min = if p.dt_min > 0.0 {
            p.dt_min
        } else {
            p.coef_dt_min * h / cs0
        };
        Setup {
            pair: PairConsts::new(case),
            kernel: p.kernel,
            visco: p.visco_kind,
            ddt: p.ddt,
            step: p.step,
            grid,
            limits: OutLimits {
                map_min,
                map_max,
                rho_min: p.rhop_out_min as f32,
                rho_max: p.rhop_out_max as f32,
                mov_limit2: (MOV_LIMIT_COEF * cell).powi(2),
                data2d: c.data2d,
            },
            gravity: c.gravity.map(|g| g as f32),
            h,
            cs0,
            cfl: c.cfl,
            dt_ini,
            dt_min,
            dt_fixed: p.dt_fixed,
            data2d: c.data2d,
            rho0: c.rhop0 as f32,
        }
    }
}

impl Setup {
    /// The time step of numerics.md A10 from the reduced maxima: `DtFixed` when set, else
    /// [`variable_dt`](crate::physics::timestep::variable_dt) raised to `DtMin` when below it
    /// (the `bool` says so). `Err` carries a description when dt is not finite.
    pub fn choose_dt(&self, amax: f64, vmax: f64, visc: f64) -> Result<(f64, bool), String> {
        if self.dt_fixed > 0.0 {
            return Ok((self.dt_fixed, false));
        }
        let dt =
            crate::physics::timestep::variable_dt(self.h, self.cfl, self.cs0, amax, vmax, visc);
        if !dt.is_finite() {
            return Err(format!(
                "the time step is not finite (max |a| = {amax}, max |v| = {vmax})"
            ));
        }
        Ok(if dt < self.dt_min {
            (self.dt_min, true)
        } else {
            (dt, false)
        })
    }
}
