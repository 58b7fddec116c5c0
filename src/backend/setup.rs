//! Run constants derived from a case, shared by all backends.

use crate::case::Case;
use crate::case::params::{DensityDiffusion, KernelKind, StepAlgorithm, ViscoKind};
use crate::integrator::OutLimits;
use crate::neighbour::CellGrid;
use crate::physics::multiphase::{MpConsts, capillary_dt, pair_viscosity_sum, viscous_dt};
use crate::physics::{MOV_LIMIT_COEF, PairConsts};

/// Cells of h with a 5 x 5 (x 5) search (DualSPHysics's `CellMode half`): 42 % fewer
/// candidate pairs than cells of 2h in 3-D (numerics.md B2). Measured as fast as cells of 2h
/// on the 2-core CPU (BENCHMARKS.md, "Run time against error on the CPU"). The GPU's grid is
/// finer (src/backend/cuda/device/cells.rs `gpu_grid`).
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
    /// `DtAllParticles`: the speeds of the moving boundaries count in dt's v_max too.
    pub dt_all_particles: bool,
    pub data2d: bool,
    /// Density floor of the boundary particles (their reference density).
    pub rho0: f32,
    /// The two-phase model's constants; `None` runs the single-phase solver unchanged.
    pub mp: Option<MpConsts>,
    /// Two-phase limits of numerics.md C4: CFL times the capillary limit and the viscous
    /// limit 0.125 h^2 / nu_max (laminar); infinite when they do not apply.
    pub dt_capillary: f64,
    /// Phase of each particle by id (empty for a single-phase case).
    pub phase_of_id: Vec<u8>,
    /// Moving bodies (empty: the boundary never moves and is sorted once).
    pub bodies: Vec<crate::motion::MovingBody>,
    /// Damping zones (empty: no damping pass).
    pub damping: Vec<crate::physics::damping::DampingZone>,
    /// mDBC (`Boundary=2`); None runs DBC, with no mDBC array or pass.
    pub mdbc: Option<MdbcSetup>,
    /// Periodic boundaries; None: no copies, no wrap, no pass.
    pub periodic: Option<crate::neighbour::periodic::Periodic>,
    /// The SPS turbulence model (`ViscoTreatment = 2`); None: no stress array, no pass.
    pub sps: Option<crate::physics::sps::SpsConsts>,
    /// Particle shifting (`Shifting` 1-3); None: no shift array, no pass.
    pub shifting: Option<crate::physics::shifting::ShiftConsts>,
}

/// What the mDBC pass needs (numerics.md A11.2).
#[derive(Debug, Clone)]
pub struct MdbcSetup {
    /// `MdbcThreshold`.
    pub threshold: f32,
    /// `MdbcCorrector`: the pass runs before the Symplectic corrector too.
    pub corrector: bool,
    /// `SlipMode`: 1 extrapolates the density only; mDBC2's 2 and 3 also give the wall its
    /// velocity and may switch a boundary particle off (`physics::mdbc`).
    pub slip: crate::physics::mdbc::SlipMode,
    /// `MdbcGhostVelocity`: mDBC2's ghost-node velocity, first order or Shepard's.
    pub ghost_velocity: crate::physics::mdbc::GhostVelocity,
    /// The particle spacing dp (mDBC2's scaled condition number).
    pub dp: f32,
    /// Each boundary particle's vector to its ghost node by id, twice GenCase's vector to the
    /// boundary (as DualSPHysics doubles it when it loads a case); zero: no ghost node, the
    /// particle keeps DBC's density.
    pub ghost_by_id: Vec<[f32; 3]>,
}

impl Setup {
    pub fn new(case: &Case) -> Self {
        let c = &case.constants;
        let p = &case.params;
        let h = c.h;
        let mp = MpConsts::new(case);
        // dt and DtIni follow the largest phase speed of sound (numerics.md C3).
        let cs0 = mp.map_or(c.cs0(), |m| m.cs0_max() as f64);
        let (lo, hi) = case.pos_bounds();
        let (mut map_min, mut map_max) = case.domain.resolve(lo, hi, h, c.data2d);
        // Periodic axes: the faces, widened by the band of copies (DualSPHysics widens its
        // map by the kernel support there); <simulationdomain> does not move them.
        let mut periodic = case.periodic().ok().flatten();
        if let Some(per) = &mut periodic {
            for k in (0..3).filter(|&k| per.axes[k]) {
                map_min[k] = per.lo[k] - per.band;
                map_max[k] = per.hi[k] + per.band;
            }
            *per = per.within(map_min, map_max);
        }
        let cell = 2.0 * h;
        let grid = CellGrid::new(map_min, map_max, cell, CELL_REACH, c.data2d);
        let dt_ini_default = h / cs0;
        let dt_min = if p.dt_min > 0.0 {
            p.dt_min
        } else {
            p.coef_dt_min * h / cs0
        };
        let dt_capillary = mp.map_or(f64::INFINITY, |m| {
            // The largest effective kinematic viscosity of a pair: the laminar term
            // gives particle i of phase a the viscosity (mu_a + mu_b)/2 / rho_a.
            let n = m.nphases as usize;
            let mut nu_max = 0.0f64;
            for a in &m.phases[..n] {
                for b in &m.phases[..n] {
                    let s = pair_viscosity_sum(a.mu, b.mu, m.harmonic != 0) as f64;
                    nu_max = nu_max.max(0.5 * s / a.rho0 as f64);
                }
            }
            (c.cfl * capillary_dt(m.rho0_max() as f64, h, m.sigma as f64))
                .min(viscous_dt(h, nu_max))
        });
        // DtIni defaults to h / c0; the two-phase limits bound the first step too.
        let dt_ini = if p.dt_ini > 0.0 {
            p.dt_ini
        } else {
            dt_ini_default.min(dt_capillary)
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
            dt_all_particles: p.dt_all_particles,
            data2d: c.data2d,
            rho0: mp.map_or(c.rhop0 as f32, |m| m.phases[m.bound_phase as usize].rho0),
            dt_capillary,
            phase_of_id: match (&mp, case.multiphase()) {
                (Some(_), Some(t)) => t.particle_phase(&case.blocks, case.np()),
                _ => Vec::new(),
            },
            mp,
            bodies: case.motion.clone(),
            damping: case.special.damping.clone(),
            mdbc: match (p.mdbc_line, &case.bound_normals) {
                (Some(_), Some(n)) => Some(MdbcSetup {
                    threshold: p.mdbc_threshold as f32,
                    corrector: p.mdbc_corrector,
                    slip: p.mdbc_slip,
                    ghost_velocity: p.mdbc_ghost_velocity,
                    dp: c.dp as f32,
                    ghost_by_id: n.iter().map(|v| v.map(|c| 2.0 * c)).collect(),
                }),
                _ => None,
            },
            periodic,
            sps: p
                .sps
                .then(|| crate::physics::sps::SpsConsts::new(c.dp, c.data2d)),
            shifting: p
                .shifting
                .map(|mode| crate::physics::shifting::ShiftConsts {
                    mode,
                    coef_h: p.shift_coef * h,
                    tfs: p.shift_tfs,
                    dim: if c.data2d { 2.0 } else { 3.0 },
                    max_dist: (0.1 * c.dp) as f32,
                    fixed_ids: case.count(crate::case::BlockKind::Fixed) as u32,
                }),
        }
    }
}

impl Setup {
    /// The time step of numerics.md A10 from the reduced maxima: `DtFixed` when set, else
    /// [`variable_dt`](crate::physics::timestep::variable_dt) raised to `DtMin` when below it
    /// (the [`DtRaise`] says so, and whether by more than `DT_RAISE_FAR`). `Err` carries a
    /// description when dt is not finite.
    pub fn choose_dt(&self, amax: f64, vmax: f64, visc: f64) -> Result<(f64, DtRaise), String> {
        if !(amax.is_finite() && vmax.is_finite()) {
            return Err(format!(
                "the accelerations or velocities are not finite (max |a| = {amax}, max |v| = {vmax})"
            ));
        }
        if self.dt_fixed > 0.0 {
            return Ok((self.dt_fixed, DtRaise::No));
        }
        let dt =
            crate::physics::timestep::variable_dt(self.h, self.cfl, self.cs0, amax, vmax, visc)
                .min(self.dt_capillary);
        if !dt.is_finite() {
            return Err(format!(
                "the time step is not finite (max |a| = {amax}, max |v| = {vmax})"
            ));
        }
        Ok(if dt * DT_RAISE_FAR < self.dt_min {
            (self.dt_min, DtRaise::Far)
        } else if dt < self.dt_min {
            (self.dt_min, DtRaise::Slightly)
        } else {
            (dt, DtRaise::No)
        })
    }
}

/// DtMin above the step's own dt by more than this factor: the step runs at a Courant number
/// more than a tenth above `CFLnumber` (a run whose own dt sits just under DtMin, as the
/// oscillating droplet's at R/dp 20 does, is not held back).
pub const DT_RAISE_FAR: f64 = 1.1;

/// Whether [`Setup::choose_dt`] raised dt to DtMin, and how far.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DtRaise {
    No,
    /// Raised by at most `DT_RAISE_FAR`.
    Slightly,
    /// Raised by more.
    Far,
}

impl DtRaise {
    /// Whether dt was raised (DualSPHysics's `DtModif`).
    pub fn raised(self) -> bool {
        self != DtRaise::No
    }
}

#[cfg(test)]
mod tests {
    use super::{DT_RAISE_FAR, DtRaise, Setup};
    use crate::case::{self, Overrides};
    use std::path::Path;

    /// dt below DtMin is raised to it; by more than `DT_RAISE_FAR` the raise is `Far` (what
    /// stops a run that does not advance), by less `Slightly`; `DtFixed` is never raised.
    #[test]
    fn dt_under_dt_min_is_raised_and_far_only_beyond_a_tenth() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/DamBreak2D_Def.xml");
        let c = case::load(&path, &Overrides::default()).expect("DamBreak2D loads");
        let mut s = Setup::new(&c);
        let (own, raise) = s.choose_dt(10.0, 1.0, 0.0).unwrap();
        assert_eq!(raise, DtRaise::No);
        s.dt_min = own * 1.05;
        assert_eq!(
            s.choose_dt(10.0, 1.0, 0.0).unwrap(),
            (s.dt_min, DtRaise::Slightly)
        );
        s.dt_min = own * DT_RAISE_FAR * 1.01;
        assert_eq!(
            s.choose_dt(10.0, 1.0, 0.0).unwrap(),
            (s.dt_min, DtRaise::Far)
        );
        assert!(DtRaise::Slightly.raised() && DtRaise::Far.raised() && !DtRaise::No.raised());
        s.dt_fixed = own / 10.0;
        assert_eq!(
            s.choose_dt(10.0, 1.0, 0.0).unwrap(),
            (own / 10.0, DtRaise::No)
        );
        assert!(s.choose_dt(f64::NAN, 1.0, 0.0).is_err());
    }
}
