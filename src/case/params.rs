//! `execution/parameters` with DualSPHysics's defaults (formats.md §4.10, numerics.md A19).

use super::xml::{Ctx, Node, elements};
use crate::error::{Error, Result};
use crate::physics::shifting::ShiftMode;
use std::path::Path;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum KernelKind {
    /// `Kernel = 1`: cubic spline (Monaghan & Lattanzio 1985).
    CubicSpline,
    /// `Kernel = 2` (default): Wendland C2 (Wendland 1995).
    Wendland,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ViscoKind {
    /// `ViscoTreatment = 1` (default): artificial viscosity (Monaghan 1992).
    Artificial,
    /// `ViscoTreatment = 3`: laminar viscosity (Lo & Shao 2002).
    Laminar,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DensityDiffusion {
    None,
    /// `DensityDT = 1`: Molteni & Colagrossi 2009.
    Molteni,
    /// `DensityDT = 2`: Fourtakas et al. 2019, off next to boundaries.
    Fourtakas,
    /// `DensityDT = 3`: Fourtakas et al. 2019 on all fluid, fluid neighbours only.
    FourtakasFull,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepAlgorithm {
    /// `StepAlgorithm = 1` (default), Euler step every `VerletSteps`.
    Verlet { steps: u32 },
    /// `StepAlgorithm = 2`: symplectic position Verlet.
    Symplectic,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Params {
    pub step: StepAlgorithm,
    pub kernel: KernelKind,
    pub visco_kind: ViscoKind,
    pub visco: f64,
    pub visco_bound_factor: f64,
    /// `ViscoLatticeNorm` (1, the default): the laminar viscous operator normalised on the
    /// case's lattice (physics::viscosity::laminar_lattice_norm); 0: Lo & Shao's term as
    /// DualSPHysics sums it.
    pub visco_lattice_norm: bool,
    pub ddt: DensityDiffusion,
    pub ddt_value: f64,
    pub coef_dt_min: f64,
    pub dt_ini: f64,
    pub dt_min: f64,
    pub dt_fixed: f64,
    pub dt_all_particles: bool,
    /// `WrnPartsOut`: a warning line for each PART whose exclusions accelerate.
    pub wrn_parts_out: bool,
    pub time_max: f64,
    pub time_out: f64,
    pub rhop_out_min: f64,
    pub rhop_out_max: f64,
    pub min_fluid_stop: f64,
    /// `PartsOutMax`: the fraction of the fluid that may leave before the run stops (1).
    pub parts_out_max: f64,
    pub save_pos_double: bool,
    pub multiphase: MultiphaseParams,
    /// `Boundary=2` (mDBC, numerics.md A11.2): the line that asks for it; None runs DBC
    /// (`Boundary=1`, or DualSPHysics's `-dbc` on the command line).
    pub mdbc_line: Option<u32>,
    /// `MdbcThreshold` (0): a ghost node whose kernel sum sum V_j W falls below it leaves its
    /// boundary particle's density as it is.
    pub mdbc_threshold: f64,
    /// `MdbcCorrector` (0): the mDBC pass also runs before the Symplectic corrector.
    pub mdbc_corrector: bool,
    /// `SlipMode` (1): mDBC's density only, or mDBC2's no-slip (2) and free-slip (3) walls.
    pub mdbc_slip: crate::physics::mdbc::SlipMode,
    /// `MdbcGhostVelocity` (mDBC2): 1 (default) the ghost node's first-order velocity, 0
    /// DualSPHysics 5.4's Shepard velocity.
    pub mdbc_ghost_velocity: crate::physics::mdbc::GhostVelocity,
    /// The line of `NoPenetration=1` (mDBC2's no-penetration correction, refused with
    /// `SlipMode` 2 and 3 when the case is checked); None when off.
    pub no_penetration_line: Option<u32>,
    /// Periodic axes and their offsets as the keys give them (numerics.md A13).
    pub periodic: PeriodicKeys,
    /// `ViscoTreatment = 2`: the SPS turbulence model on top of the laminar viscosity
    /// (`visco_kind` Laminar; numerics.md A6.3).
    pub sps: bool,
    /// `Shifting` 1-3 (numerics.md A8); None: 0, no shifting.
    pub shifting: Option<ShiftMode>,
    /// `ShiftCoef` (-2) and `ShiftTFS` (0: no free-surface detection).
    pub shift_coef: f64,
    pub shift_tfs: f64,
}

/// The periodic boundaries a case asks for: `XPeriodicIncY`, `XPeriodicIncZ`,
/// `YPeriodicIncX`, ... (the presence of a key makes its axis periodic, its value is the
/// offset along the other axis a period), then `XYPeriodic`, `XZPeriodic`, `YZPeriodic` (two
/// axes without offsets, each overriding what came before), as DualSPHysics reads them.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PeriodicKeys {
    pub axes: [bool; 3],
    /// offsets[k][a]: the offset along axis a of a period of axis k (0 for a == k).
    pub offsets: [[f64; 3]; 3],
    /// The line of the first periodic key, for messages.
    pub line: Option<u32>,
}

const PERIODIC_AXIS_KEYS: [(&str, usize, usize); 6] = [
    ("XPeriodicIncY", 0, 1),
    ("XPeriodicIncZ", 0, 2),
    ("YPeriodicIncX", 1, 0),
    ("YPeriodicIncZ", 1, 2),
    ("ZPeriodicIncX", 2, 0),
    ("ZPeriodicIncY", 2, 1),
];
const PERIODIC_PLANE_KEYS: [(&str, [bool; 3]); 3] = [
    ("XYPeriodic", [true, true, false]),
    ("XZPeriodic", [true, false, true]),
    ("YZPeriodic", [false, true, true]),
];

impl PeriodicKeys {
    pub fn any(&self) -> bool {
        self.axes.iter().any(|&a| a)
    }

    /// Whether `key` is a periodic key.
    fn is_key(key: &str) -> bool {
        PERIODIC_AXIS_KEYS.iter().any(|(n, ..)| *n == key)
            || PERIODIC_PLANE_KEYS.iter().any(|(n, _)| *n == key)
    }

    /// The periodicity of the keys `keys` (name, value), in DualSPHysics's order of
    /// precedence: the axis keys, then XY, XZ and YZ, each plane key replacing all before it.
    fn resolve(keys: &[(String, f64)], line: Option<u32>) -> PeriodicKeys {
        let mut p = PeriodicKeys {
            line,
            ..Default::default()
        };
        for (name, value) in keys {
            if let Some(&(_, k, a)) = PERIODIC_AXIS_KEYS.iter().find(|(n, ..)| n == name) {
                p.offsets[k][a] = *value;
                p.axes[k] = true;
            }
        }
        for (plane, axes) in PERIODIC_PLANE_KEYS {
            if keys.iter().any(|(n, _)| n == plane) {
                p.axes = axes;
                p.offsets = [[0.0; 3]; 3];
            }
        }
        p
    }
}

/// Execution parameters of the two-phase model (numerics.md C1-C3); read only when the case
/// has two or more fluid phases.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MultiphaseParams {
    /// `MPInterfaceEps` (0.01): the colour gradient defines a normal only where
    /// |grad C| > eps / h (Morris 2000).
    pub interface_eps: f64,
    /// `MPBackgroundPressure` (0 Pa): added to every phase's EOS (Colagrossi & Landrini 2003).
    pub background_pressure: f64,
    /// `MPCoefficient` (0 = off): gas cohesion coefficient of Mokos et al. 2015,
    /// a = 1.5 MPCoefficient |g| h rho0_max / rho0_gas.
    pub cohesion: f64,
    /// `MPViscoMean` (0): mean of the two dynamic viscosities in the laminar pair term,
    /// 0 arithmetic (Morris et al. 1997 sum form), 1 harmonic.
    pub harmonic_viscosity: bool,
    /// `MPSurfaceForce` (0): 0 the paper's acceleration sigma kappa grad C / rho_i;
    /// 1 density-scaled, sigma kappa grad C / rho_mean (rho_mean the mean of the phases'
    /// rho0), which puts the force on the heavy side and keeps large density ratios stable.
    pub density_scaled_csf: bool,
    /// `MPInterfacePressure` (0): 0 the Colagrossi-Landrini p_i + p_j for every pair;
    /// 1 the density-weighted inter-particle pressure (Hu & Adams 2006) between fluid
    /// particles of different phases.
    pub weighted_pressure: bool,
}

impl Default for MultiphaseParams {
    fn default() -> Self {
        MultiphaseParams {
            interface_eps: 0.01,
            background_pressure: 0.0,
            cohesion: 0.0,
            harmonic_viscosity: false,
            density_scaled_csf: false,
            weighted_pressure: false,
        }
    }
}

impl Default for Params {
    fn default() -> Self {
        Params {
            step: StepAlgorithm::Verlet { steps: 40 },
            kernel: KernelKind::Wendland,
            visco_kind: ViscoKind::Artificial,
            visco: f64::NAN,
            visco_bound_factor: 1.0,
            visco_lattice_norm: true,
            ddt: DensityDiffusion::None,
            ddt_value: 0.1,
            coef_dt_min: 0.05,
            dt_ini: 0.0,
            dt_min: 0.0,
            dt_fixed: 0.0,
            dt_all_particles: false,
            wrn_parts_out: true,
            time_max: f64::NAN,
            time_out: f64::NAN,
            rhop_out_min: 700.0,
            rhop_out_max: 1300.0,
            min_fluid_stop: 0.0,
            parts_out_max: 1.0,
            save_pos_double: false,
            multiphase: MultiphaseParams::default(),
            mdbc_line: None,
            mdbc_threshold: 0.0,
            mdbc_corrector: false,
            mdbc_slip: crate::physics::mdbc::SlipMode::Vel0,
            mdbc_ghost_velocity: crate::physics::mdbc::GhostVelocity::FirstOrder,
            no_penetration_line: None,
            periodic: PeriodicKeys::default(),
            sps: false,
            shifting: None,
            shift_coef: -2.0,
            shift_tfs: 0.0,
        }
    }
}

/// Keys that DualSPHysics accepts and sphyrna reads as no-ops (deprecated or output-only),
/// or that keep their default meaning here.
const IGNORED_KEYS: &[&str] = &[
    "TimeOutExtra",
    "FtPause",
    "FtIgnoreRadius",
    "RigidAlgorithm",
    "ShiftAdvCoef",
    "ShiftAdvALE",
    "ShiftAdvNCPress",
    "DivCleanKp",
    "SaveExtraParts",
    "FtSaveAce",
    // The GPU's single-precision ghost positions of DualSPHysics (1, the default) or double
    // ones (0): sphyrna takes r_g - r_j in double precision on both backends.
    "MdbcFastSingle",
];

impl Params {
    /// Reads `<parameters>`; returns the parameters and the keys ignored with a reason.
    pub fn read(ctx: &Ctx, node: Option<Node>) -> Result<(Params, Vec<String>)> {
        let mut p = Params::default();
        let mut ignored = Vec::new();
        let Some(node) = node else {
            return Ok((p, ignored));
        };
        let mut verlet_steps = 40u32;
        let mut algo = 1i64;
        let mut periodic_keys: Vec<(String, f64)> = Vec::new();
        let mut periodic_line: Option<u32> = None;
        for n in elements(node).filter(|n| n.tag_name().name() == "parameter") {
            let Some(key) = n.attribute("key") else {
                return Err(ctx.err(n, "parameter without 'key'"));
            };
            // Every value a finite number; whole numbers where the key counts or chooses.
            let v = || -> Result<f64> {
                let x = ctx.num(n, "value")?;
                if x.is_finite() {
                    Ok(x)
                } else {
                    Err(ctx.err(n, format!("{key}={x} is not a finite number")))
                }
            };
            let iv = || -> Result<i64> {
                let x = v()?;
                if x.fract() == 0.0 && x.abs() < 1e15 {
                    Ok(x as i64)
                } else {
                    Err(ctx.err(n, format!("{key}={x} is not a whole number")))
                }
            };
            // A value of at least `lo` (above it when `strict`).
            let at_least = |lo: f64, strict: bool| -> Result<f64> {
                let x = v()?;
                if x > lo || (!strict && x == lo) {
                    Ok(x)
                } else {
                    let rel = if strict { "above" } else { "at least" };
                    Err(ctx.err(n, format!("{key}={x}: must be {rel} {lo}")))
                }
            };
            // A switch that takes only 0 or 1.
            let switch01 = || -> Result<bool> {
                match iv()? {
                    0 => Ok(false),
                    1 => Ok(true),
                    k => Err(ctx.err(n, format!("{key}={k} is not 0 or 1"))),
                }
            };
            match key {
                "StepAlgorithm" => algo = iv()?,
                "VerletSteps" => {
                    // 0: every step the Euler step, as DualSPHysics counts them (mDBC 05 sets it
                    // beside StepAlgorithm 2, where it does nothing).
                    verlet_steps = match iv()? {
                        k @ 0..=1_000_000 => k as u32,
                        k => {
                            return Err(
                                ctx.err(n, format!("VerletSteps={k}: must be 0 to 1000000"))
                            );
                        }
                    }
                }
                "Kernel" => {
                    p.kernel = match iv()? {
                        1 => KernelKind::CubicSpline,
                        2 => KernelKind::Wendland,
                        k => return Err(ctx.err(n, format!("Kernel={k} is not 1 or 2"))),
                    }
                }
                "ViscoTreatment" => {
                    p.visco_kind = match iv()? {
                        1 => ViscoKind::Artificial,
                        3 => ViscoKind::Laminar,
                        2 => {
                            p.sps = true;
                            ViscoKind::Laminar
                        }
                        k => return Err(ctx.err(n, format!("ViscoTreatment={k} is not 1, 2 or 3"))),
                    }
                }
                "Visco" => p.visco = at_least(0.0, false)?,
                "ViscoBoundFactor" => p.visco_bound_factor = at_least(0.0, false)?,
                "ViscoLatticeNorm" => p.visco_lattice_norm = switch01()?,
                "DensityDT" | "DeltaSPH" => {
                    p.ddt = match iv()? {
                        0 => DensityDiffusion::None,
                        1 => DensityDiffusion::Molteni,
                        2 => DensityDiffusion::Fourtakas,
                        3 => DensityDiffusion::FourtakasFull,
                        k => return Err(ctx.err(n, format!("DensityDT={k} is not 0-3"))),
                    }
                }
                "DensityDTvalue" => p.ddt_value = at_least(0.0, false)?,
                "CoefDtMin" => p.coef_dt_min = at_least(0.0, true)?,
                "DtIni" => p.dt_ini = at_least(0.0, false)?,
                "DtMin" => p.dt_min = at_least(0.0, false)?,
                "DtFixed" => p.dt_fixed = at_least(0.0, false)?,
                "DtAllParticles" => p.dt_all_particles = switch01()?,
                "WrnPartsOut" => p.wrn_parts_out = switch01()?,
                "DtFixedFile" => {
                    let file = n.attribute("value").unwrap_or("").trim();
                    if !(file.is_empty() || file.eq_ignore_ascii_case("none")) {
                        return Err(ctx.err(
                            n,
                            format!("DtFixedFile={file}: dt values from a file are not supported (NONE: the variable dt)"),
                        ));
                    }
                }
                "TimeMax" => p.time_max = v()?,
                "TimeOut" => p.time_out = v()?,
                "RhopOutMin" => p.rhop_out_min = v()?,
                "RhopOutMax" => p.rhop_out_max = v()?,
                "MinFluidStop" => {
                    p.min_fluid_stop = v()?;
                    if !(0.0..=1.0).contains(&p.min_fluid_stop) {
                        return Err(ctx.err(n, "MinFluidStop is a fraction from 0 to 1"));
                    }
                }
                "PartsOutMax" => {
                    p.parts_out_max = v()?;
                    if !(0.0..=1.0).contains(&p.parts_out_max) {
                        return Err(ctx.err(n, "PartsOutMax is a fraction from 0 to 1"));
                    }
                }
                "SavePosDouble" | "PosDouble" => p.save_pos_double = iv()? != 0,
                "MPInterfaceEps" => p.multiphase.interface_eps = v()?,
                "MPBackgroundPressure" => p.multiphase.background_pressure = v()?,
                "MPCoefficient" => p.multiphase.cohesion = v()?,
                "MPViscoMean" => p.multiphase.harmonic_viscosity = switch01()?,
                "MPInterfacePressure" => p.multiphase.weighted_pressure = switch01()?,
                "MPSurfaceForce" => p.multiphase.density_scaled_csf = switch01()?,
                "Boundary" => match iv()? {
                    1 => p.mdbc_line = None,
                    2 => p.mdbc_line = Some(ctx.line(n)),
                    b => return Err(ctx.err(n, format!("Boundary={b}: 1 (DBC) or 2 (mDBC)"))),
                },
                "SlipMode" => {
                    use crate::physics::mdbc::SlipMode;
                    p.mdbc_slip = match iv()? {
                        1 => SlipMode::Vel0,
                        2 => SlipMode::NoSlip,
                        3 => SlipMode::FreeSlip,
                        m => {
                            return Err(ctx.err(
                                n,
                                format!(
                                    "SlipMode={m}: 1 (DBC vel=0), 2 (no-slip) or 3 (free slip)"
                                ),
                            ));
                        }
                    }
                }
                "MdbcGhostVelocity" => {
                    use crate::physics::mdbc::GhostVelocity;
                    p.mdbc_ghost_velocity = if switch01()? {
                        GhostVelocity::FirstOrder
                    } else {
                        GhostVelocity::Shepard
                    };
                }
                "NoPenetration" => {
                    p.no_penetration_line = switch01()?.then(|| ctx.line(n));
                }
                "MdbcThreshold" => p.mdbc_threshold = v()?,
                "MdbcCorrector" => p.mdbc_corrector = switch01()?,
                "Shifting" => {
                    p.shifting = match iv()? {
                        0 => None,
                        1 => Some(ShiftMode::NoBound),
                        2 => Some(ShiftMode::NoFixed),
                        3 => Some(ShiftMode::Full),
                        4 => {
                            return Err(ctx.err(
                                n,
                                "Shifting=4 (advanced shifting, JSphShiftingAdv) is not supported: use 1, 2 or 3",
                            ));
                        }
                        k => return Err(ctx.err(n, format!("Shifting={k} is not 0 to 4"))),
                    }
                }
                "ShiftCoef" => p.shift_coef = v()?,
                "ShiftTFS" => p.shift_tfs = at_least(0.0, false)?,
                k if PeriodicKeys::is_key(k) => {
                    periodic_line.get_or_insert(ctx.line(n));
                    periodic_keys.push((k.to_string(), v()?));
                }
                k if k.contains("Periodic") => {
                    return Err(ctx.err(n, format!("{k} is not a periodic key of DualSPHysics (XPeriodicIncY, XPeriodicIncZ, YPeriodicIncX, YPeriodicIncZ, ZPeriodicIncX, ZPeriodicIncY, XYPeriodic, XZPeriodic, YZPeriodic)")));
                }
                k if IGNORED_KEYS.contains(&k) => ignored.push(k.to_string()),
                k => ignored.push(format!("{k} (unknown key)")),
            }
        }
        p.periodic = PeriodicKeys::resolve(&periodic_keys, periodic_line);
        p.step = match algo {
            1 => StepAlgorithm::Verlet {
                steps: verlet_steps,
            },
            2 => StepAlgorithm::Symplectic,
            k => {
                return Err(Error::case(
                    ctx.path,
                    format!("StepAlgorithm={k} is not 1 (Verlet) or 2 (Symplectic)"),
                ));
            }
        };
        Ok((p, ignored))
    }

    /// Checks the values that have no default.
    pub fn validate(&self, path: &Path) -> Result<()> {
        let need = |v: f64, k: &str| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(Error::case(path, format!("parameter '{k}' is required")))
            }
        };
        need(self.visco, "Visco")?;
        need(self.time_max, "TimeMax")?;
        need(self.time_out, "TimeOut")?;
        if self.time_out <= 0.0 {
            return Err(Error::case(path, "TimeOut must be positive"));
        }
        if self.time_max <= 0.0 {
            return Err(Error::case(
                path,
                format!("TimeMax={}: must be positive", self.time_max),
            ));
        }
        if self.rhop_out_min >= self.rhop_out_max {
            return Err(Error::case(
                path,
                format!(
                    "RhopOutMin={} is not below RhopOutMax={}",
                    self.rhop_out_min, self.rhop_out_max
                ),
            ));
        }
        Ok(())
    }
}
