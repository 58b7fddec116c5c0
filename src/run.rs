//! The solver driver of `sphyrna run`: loads the case, picks the backend, advances time,
//! writes PARTs, the log and the run summary, and resumes from the last PART on `--restart`.

use crate::backend::cpu::CpuBackend;
use crate::backend::{Backend, Excluded, Setup, Snapshot, StepState};
use crate::case::params::{DensityDiffusion, KernelKind, StepAlgorithm, ViscoKind};
use crate::case::{self, BlockKind, Case, Overrides};
use crate::error::{Error, Result};
use crate::integrator::OutMotive;
use crate::output::bi4::{decode_file, write_atomic};
use crate::output::csvfmt::{fmt_g, thousands};
use crate::output::log::RunLog;
use crate::output::part::{APP_NAME, PartStats, PartWriter, RunHeader, now_string, run_code};
use crate::output::queue::PartQueue;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Which backend runs the case.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Device {
    /// The GPU when the binary carries the kernels and a CUDA driver is present, else the CPU.
    #[default]
    Auto,
    Cpu,
    /// GPU number N.
    Gpu(usize),
}

#[derive(Debug, Clone)]
pub struct RunOptions {
    pub device: Device,
    pub case: PathBuf,
    pub out: PathBuf,
    pub overrides: Overrides,
    pub restart: bool,
    pub progress: bool,
    pub quiet: bool,
    /// The run's name in `Run.csv` (DualSPHysics's `-runname`); the case's name when None.
    pub run_name: Option<String>,
}

/// What a finished run reports (also written to `Run.csv`).
#[derive(Debug, Clone)]
pub struct RunSummary {
    pub np: usize,
    pub np_final: usize,
    pub steps: u64,
    pub wall: f64,
    pub physical_time: f64,
    pub particle_steps_per_s: f64,
    pub parts_out: usize,
    pub memory_bytes: usize,
    pub dt_modified: u64,
    /// Seconds of `wall` the loop spent on Part files (taking each snapshot and handing it to
    /// the writer thread, waiting when one still waited, and at the end for the last file;
    /// gauge flushes too), and the number of files.
    pub output: f64,
    pub parts_written: u32,
}

/// The active formulation with its references, logged at start-up (numerics.md B9.7).
pub fn formulation_lines(case: &Case, s: &Setup) -> Vec<String> {
    let p = &case.params;
    let c = &case.constants;
    let mut v = vec![
        format!(
            "Kernel: {}",
            match p.kernel {
                KernelKind::Wendland => "Wendland C2 (Wendland 1995, Adv. Comput. Math. 4:389-396, doi:10.1007/BF02123482)",
                KernelKind::CubicSpline => "Cubic spline (Monaghan & Lattanzio 1985, A&A 149:135-143) with tensile correction (Monaghan 2000, J. Comput. Phys. 159:290-311)",
            }
        ),
        format!(
            "Viscosity: {}, Visco={} ViscoBoundFactor={}",
            match p.visco_kind {
                ViscoKind::Artificial => "Artificial (Monaghan 1992, Annu. Rev. Astron. Astrophys. 30:543-574, doi:10.1146/annurev.aa.30.090192.002551)",
                ViscoKind::Laminar if p.sps => "Laminar (Lo & Shao 2002, Appl. Ocean Res. 24:275-286, doi:10.1016/S0141-1187(03)00002-6) + SPS turbulence (Dalrymple & Rogers 2006, Coastal Eng. 53:141-147, doi:10.1016/j.coastaleng.2005.10.004; Smagorinsky 0.12, Blinn 0.0066)",
                ViscoKind::Laminar => "Laminar (Lo & Shao 2002, Appl. Ocean Res. 24:275-286, doi:10.1016/S0141-1187(03)00002-6)",
            },
            fmt_g(p.visco),
            fmt_g(p.visco_bound_factor)
        ) + &match (p.visco_kind, p.visco_lattice_norm) {
            (ViscoKind::Laminar, true) => format!(
                "; ViscoLatticeNorm=1: the viscous operator normalised on the lattice, nu x {:.6} (exact for quadratic fields at h/dp={}; Quinlan, Basa & Lastiwka 2006, Int. J. Numer. Methods Eng. 66:2064-2085)",
                crate::physics::laminar_norm(case),
                fmt_g(c.h / c.dp)
            ),
            (ViscoKind::Laminar, false) => "; ViscoLatticeNorm=0: Lo & Shao's sum as it is".to_string(),
            _ => String::new(),
        },
        format!(
            "DensityDiffusion: {}",
            match p.ddt {
                DensityDiffusion::None => "None".to_string(),
                DensityDiffusion::Molteni => format!("Molteni (Molteni & Colagrossi 2009, Comput. Phys. Commun. 180:861-872, doi:10.1016/j.cpc.2008.12.004), delta={}", fmt_g(p.ddt_value)),
                DensityDiffusion::Fourtakas => format!("Fourtakas (Fourtakas et al. 2019, Comput. Fluids 190:346-361, doi:10.1016/j.compfluid.2019.06.009), delta={}", fmt_g(p.ddt_value)),
                DensityDiffusion::FourtakasFull => format!("Fourtakas full (Fourtakas et al. 2019, Comput. Fluids 190:346-361, doi:10.1016/j.compfluid.2019.06.009), delta={}", fmt_g(p.ddt_value)),
            }
        ),
        format!(
            "StepAlgorithm: {}",
            match p.step {
                StepAlgorithm::Verlet { steps } => format!("Verlet (Verlet 1967, Phys. Rev. 159:98-103), VerletSteps={steps}"),
                StepAlgorithm::Symplectic => "Symplectic position Verlet (Leimkuhler & Matthews 2016), density update of Parshikov et al. 2000".to_string(),
            }
        ),
        "EOS: Tait (Monaghan 1994, J. Comput. Phys. 110:399-406; Batchelor 1967)".to_string(),
        match &s.mdbc {
            None => "Boundary: DBC (Crespo, Gomez-Gesteira & Dalrymple 2007, CMC 5:173-184)".to_string(),
            Some(m) if m.slip.mdbc2() => {
                let npb = case.nbound();
                let without = m.ghost_by_id.iter().filter(|n| **n == [0.0; 3]).count();
                format!(
                    "Boundary: mDBC2 (English et al. 2022, Comput. Part. Mech. 9:1-15, doi:10.1007/s40571-021-00403-3; DualSPHysics 5.4), SlipMode={} ({}): density of the ghost node by the first-order interpolation of Liu & Liu 2006 (Arch. Comput. Methods Eng. 17:25-76) where sum V W >= 0.1 and dp^2 ||A|| ||A^-1|| <= 50, else Shepard; pressure cloned hydrostatically to the boundary particle; wall velocity {} from the ghost node's {}, its tangential part in the viscous terms; a boundary particle whose ghost node finds no fluid is switched off; MdbcThreshold is not used by mDBC2, MdbcCorrector={}; {} of {npb} boundary particles without normal keep DBC",
                    m.slip.key(),
                    if m.slip == crate::physics::mdbc::SlipMode::NoSlip { "no-slip" } else { "free slip" },
                    if m.slip == crate::physics::mdbc::SlipMode::NoSlip { "2 v_wall - v_ghost" } else { "v_ghost" },
                    match m.ghost_velocity {
                        crate::physics::mdbc::GhostVelocity::FirstOrder => "first-order velocity where its fit is well conditioned, each component within the fluid neighbours' range (Barth & Jespersen 1989), else Shepard's (MdbcGhostVelocity=1)",
                        crate::physics::mdbc::GhostVelocity::Shepard => "Shepard velocity (MdbcGhostVelocity=0, as DualSPHysics 5.4)",
                    },
                    m.corrector as u8,
                    without
                )
            }
            Some(m) => {
                let npb = case.nbound();
                let without = m.ghost_by_id.iter().filter(|n| **n == [0.0; 3]).count();
                format!(
                    "Boundary: mDBC (English et al. 2022, Comput. Part. Mech. 9:1-15, doi:10.1007/s40571-021-00403-3), SlipMode=1 (DBC vel=0): density of the ghost node by the first-order interpolation of Liu & Liu 2006 (Arch. Comput. Methods Eng. 17:25-76), MdbcThreshold={} MdbcCorrector={}; {} of {npb} boundary particles without normal keep DBC",
                    fmt_g(m.threshold as f64),
                    m.corrector as u8,
                    without
                )
            }
        },
        match &s.shifting {
            None => "Shifting: none".to_string(),
            Some(c) => format!(
                "Shifting: Lind et al. 2012 (J. Comput. Phys. 231:1499-1523) with the free-surface factor of Skillen et al. 2013 (Comput. Methods Appl. Mech. Eng. 265:163-173), Shifting={} ({}), ShiftCoef={} ShiftTFS={}, each component within 0.1 dp",
                match c.mode {
                    crate::physics::shifting::ShiftMode::NoBound => "1",
                    crate::physics::shifting::ShiftMode::NoFixed => "2",
                    crate::physics::shifting::ShiftMode::Full => "3",
                },
                match c.mode {
                    crate::physics::shifting::ShiftMode::NoBound => "none next to a boundary",
                    crate::physics::shifting::ShiftMode::NoFixed => "none next to a fixed boundary",
                    crate::physics::shifting::ShiftMode::Full => "full",
                },
                fmt_g(c.coef_h / s.h),
                fmt_g(c.tfs)
            ),
        },
        match &s.periodic {
            None => "Periodic boundaries: none".to_string(),
            Some(per) => {
                let axes: Vec<String> = (0..3)
                    .filter(|&k| per.axes[k])
                    .map(|k| {
                        let v = per.inc[k];
                        format!(
                            "{} over [{}, {}) m, period vector ({}, {}, {})",
                            ["x", "y", "z"][k],
                            fmt_g(per.lo[k]), fmt_g(per.hi[k]),
                            fmt_g(v[0]), fmt_g(v[1]), fmt_g(v[2])
                        )
                    })
                    .collect();
                format!(
                    "Periodic boundaries (DualSPHysics, Dominguez et al. 2022): {}; copies of the particles within 2h={} m of a face",
                    axes.join("; "),
                    fmt_g(per.band)
                )
            }
        },
        "Time step: variable, CFL with force and viscous-acoustic limits (Monaghan & Kos 1999; DualSPHysics, Dominguez et al. 2022, Comput. Part. Mech. 9:867-895, doi:10.1007/s40571-021-00404-2)".to_string(),
        format!(
            "Dp={} H={} (h/dp={:.4}) CteB={} Gamma={} RhopZero={} Cs0={:.6} CFLnumber={}",
            fmt_g(c.dp), fmt_g(c.h), c.h / c.dp, fmt_g(c.b), fmt_g(c.gamma), fmt_g(c.rhop0), s.cs0, fmt_g(c.cfl)
        ),
        format!(
            "MassFluid={} MassBound={} Gravity=({}, {}, {})",
            fmt_g(c.mass_fluid), fmt_g(c.mass_bound), fmt_g(c.gravity[0]), fmt_g(c.gravity[1]), fmt_g(c.gravity[2])
        ),
        format!(
            "DtIni={} DtMin={} DtFixed={} DtAllParticles={} TimeMax={} TimeOut={} RhopOut=[{}, {}]",
            fmt_g(s.dt_ini), fmt_g(s.dt_min), fmt_g(p.dt_fixed), p.dt_all_particles as u8, fmt_g(p.time_max), fmt_g(p.time_out),
            fmt_g(p.rhop_out_min), fmt_g(p.rhop_out_max)
        ),
        format!(
            "MapPos=({:.6}, {:.6}, {:.6})-({:.6}, {:.6}, {:.6}) Cells={}x{}x{} of {}",
            s.limits.map_min[0], s.limits.map_min[1], s.limits.map_min[2],
            s.limits.map_max[0], s.limits.map_max[1], s.limits.map_max[2],
            s.grid.n[0], s.grid.n[1], s.grid.n[2], fmt_g(s.grid.size)
        ),
    ];
    if let (Some(t), Some(m)) = (case.multiphase(), &s.mp) {
        v.push("Two-phase model: Sun et al. 2015 (Procedia Eng. 116:428-435): per-phase Tait EOS, Colagrossi & Landrini 2003 pair form (J. Comput. Phys. 191:448-475), laminar/artificial viscosity between phases, density diffusion within a phase".to_string());
        for (k, f) in t.phases.iter().enumerate() {
            let pc = &m.phases[k];
            v.push(format!(
                "  Phase {k} '{}': {} rhop0={} gamma={} cs0={} B={} visco={} mass={} colour={}{}",
                f.name,
                if f.gas { "gas" } else { "liquid" },
                fmt_g(f.rho0),
                fmt_g(f.gamma),
                fmt_g(f.cs0),
                fmt_g(f.b()),
                fmt_g(pc.visco as f64),
                fmt_g(pc.mass as f64),
                pc.colour,
                if pc.cohesion_a > 0.0 {
                    format!(" cohesion a={}", fmt_g(pc.cohesion_a as f64))
                } else {
                    String::new()
                }
            ));
        }
        let mp = &p.multiphase;
        v.push(format!(
            "  MPBackgroundPressure={} MPCoefficient={} (gas cohesion, Mokos et al. 2015, Comput. Phys. Commun. 196:304-316) MPViscoMean={}",
            fmt_g(mp.background_pressure),
            fmt_g(mp.cohesion),
            if mp.harmonic_viscosity { "harmonic" } else { "arithmetic (Morris, Fox & Zhu 1997)" }
        ));
        if m.csf() {
            v.push(format!(
                "  Surface tension: CSF (Brackbill et al. 1992; Morris 2000, Int. J. Numer. Meth. Fluids 33:333-353), smoothed colour (Zainali et al. 2013), {}, sigma={} MPInterfaceEps={}; capillary dt limit {}",
                if mp.density_scaled_csf { "density-scaled force (MPSurfaceForce=1)" } else { "force / rho_i (MPSurfaceForce=0)" },
                fmt_g(m.sigma as f64),
                fmt_g(mp.interface_eps),
                fmt_g(s.dt_capillary)
            ));
        } else {
            v.push("  Surface tension: none (sigma = 0: no colour passes)".to_string());
        }
    }
    for k in &case.ignored {
        v.push(format!("Parameter ignored: {k}"));
    }
    v
}

struct Resume {
    cpart: u32,
    time: f64,
    step: u64,
    /// The integrator's state: the restart file's, else only the Part file's dt (none: the
    /// backend's DtIni).
    state: Option<StepState>,
    /// Where the gauges stood, from the restart file.
    gauges: Option<Vec<crate::probes::GaugeMark>>,
    /// How far the run continues as it would have (for the log).
    how: String,
    snap: Snapshot,
}

/// The state of the last Part file of `out` (`--restart`); `None` where `out/data` holds no
/// Part file yet (a run stopped before its first: the restart starts from the beginning).
fn read_resume(out: &Path, case: &Case) -> Result<Option<Resume>> {
    let Ok(mut files) = crate::post::part_files(out) else {
        return Ok(None);
    };
    match files.pop() {
        Some(path) => read_resume_file(&path, case).map(Some),
        None => Ok(None),
    }
}

/// `Part_XXXX.bi4` of PART `n` in `dir`, or in `dir/data` (DualSPHysics's `-partbegin:n dir`
/// names either the data folder or the run's folder).
fn part_file_of(dir: &Path, n: u32) -> Result<PathBuf> {
    let name = format!("Part_{n:04}.bi4");
    [dir.join(&name), dir.join("data").join(&name)]
        .into_iter()
        .find(|p| p.is_file())
        .ok_or_else(|| {
            Error::Run(format!(
                "-partbegin:{n}: no {name} in {} nor in its data folder",
                dir.display()
            ))
        })
}

/// The state a run resumes from, in the Part file `path` and the restart file beside it
/// (`output::restart`).
fn read_resume_file(path: &Path, case: &Case) -> Result<Resume> {
    let mut p = case::gencase_out::read_part_arrays(path, usize::MAX)?;
    let items = decode_file(path, "JPartDataBi4")?;
    let part = items[0]
        .items
        .iter()
        .find(|i| i.name.starts_with("PART_"))
        .ok_or_else(|| Error::bi4(path, "no PART_ item"))?;
    let e = |m: String| Error::bi4(path, m);
    let cpart = part.get_u32("Cpart").map_err(e)?;
    let time = part.get_f64("TimeStep").map_err(e)?;
    let step = part.get_u32("Step").map_err(e)? as u64;
    let dt_next = part.get_f64("SymplecticDtPre").ok();
    if p.len() > case.np() {
        return Err(Error::bi4(path, "holds more particles than the case"));
    }
    if !(time.is_finite() && time >= 0.0) {
        return Err(Error::bi4(
            path,
            format!("its time, TimeStep = {time}, is not a time a run resumes from"),
        ));
    }
    // A run that reached TimeMax ends its last step past it, by less than a TimeOut: resumed,
    // it has nothing left to run and only writes its summary.
    if time > case.params.time_max + case.params.time_out {
        return Err(Error::bi4(
            path,
            format!(
                "its time, {time} s, is past TimeMax ({} s): it is no PART of this case's run",
                case.params.time_max
            ),
        ));
    }
    if let Some(dt) = dt_next
        && !(dt.is_finite() && dt >= 0.0)
    {
        return Err(Error::bi4(
            path,
            format!("SymplecticDtPre = {dt} is not a time step"),
        ));
    }
    if let Some(i) = (0..p.len()).find(|&i| {
        p.pos[i].iter().any(|x| !x.is_finite())
            || p.vel[i].iter().any(|x| !x.is_finite())
            || !p.rho[i].is_finite()
    }) {
        return Err(Error::bi4(
            path,
            format!(
                "particle id {} has a non-finite position, velocity or density",
                p.idp[i]
            ),
        ));
    }
    let mut seen = vec![false; case.np()];
    for &id in &p.idp {
        match seen.get_mut(id as usize) {
            Some(s) if !*s => *s = true,
            _ => {
                return Err(Error::bi4(
                    path,
                    "its particle ids repeat or exceed the case's",
                ));
            }
        }
    }
    // The backends take the boundary first; a Part file of another program may hold another
    // order (then into id order, and the run no longer continues bit for bit).
    let npb = case.nbound();
    let bound_first = p.idp.iter().take(npb).all(|&id| (id as usize) < npb);
    let mut state = dt_next.map(|dt_next| StepState {
        dt_next,
        ..Default::default()
    });
    let dir = path.parent().unwrap_or(Path::new("."));
    let restart_path = crate::output::restart::path_of(dir, cpart);
    let alone = |why: String| format!("from {} alone: not bit for bit ({why})", path.display());
    let mut gauges = None;
    let how = if !bound_first {
        p = p.into_id_order();
        alone("its particles into id order".into())
    } else {
        match crate::output::restart::read(dir, cpart, time, &p.idp)? {
            Some(Ok(r)) => {
                p.pos = r.pos;
                state = Some(r.extra.state);
                gauges = Some(r.extra.gauges);
                format!("with {}: bit for bit", restart_path.display())
            }
            Some(Err(m)) => alone(m),
            None => alone(format!("no {}", restart_path.display())),
        }
    };
    Ok(Resume {
        cpart,
        time,
        step,
        state,
        gauges,
        how,
        snap: Snapshot {
            idp: p.idp,
            pos: p.pos,
            vel: p.vel,
            rho: p.rho,
        },
    })
}

/// Runs a case to TimeMax. A run that fails says why in its Run.out too.
pub fn run(opts: &RunOptions) -> Result<RunSummary> {
    let t_start = Instant::now();
    let case = load_and_gencase(opts)?;
    let mut log = RunLog::create(&opts.out.join("Run.out"), opts.restart)?;
    log.quiet = opts.quiet;
    let r = run_logged(opts, &case, &mut log, t_start);
    match &r {
        // A stop has its line already.
        Err(Error::Stopped { .. }) | Ok(_) => {}
        Err(e) => log.file_line(format!("Run failed: {e}")),
    }
    r
}

fn run_logged(
    opts: &RunOptions,
    case: &Case,
    log: &mut RunLog,
    t_start: Instant,
) -> Result<RunSummary> {
    let setup = Setup::new(case);
    log.line(format!(
        "{APP_NAME} - weakly-compressible SPH, DualSPHysics-compatible"
    ))?;
    log.line(format!("Case: {} ({})", case.name, case.source.display()))?;
    log.line(format!(
        "Particles: {} ({} fixed, {} moving, {} fluid), {}",
        thousands(case.np() as u64),
        thousands(case.count(BlockKind::Fixed) as u64),
        thousands(case.count(BlockKind::Moving) as u64),
        thousands(case.count(BlockKind::Fluid) as u64),
        if case.constants.data2d { "2-D" } else { "3-D" }
    ))?;
    for l in formulation_lines(case, &setup) {
        log.line(l)?;
    }
    for b in &case.motion {
        log.line(format!(
            "Moving body mkbound {} ({} particles): {}",
            b.mkbound,
            b.count,
            b.law.describe()
        ))?;
        if let crate::motion::Law::Piston(p) = &b.law {
            p.write_savemotion(&opts.out)?;
        }
    }
    for z in &case.special.damping {
        log.line(format!(
            "Damping zone (Altomare et al. 2017): from ({}, {}, {}) over {} m + {} m, redumax={} factorxyz=({}, {}, {})",
            fmt_g(z.limitmin[0]), fmt_g(z.limitmin[1]), fmt_g(z.limitmin[2]),
            fmt_g(z.length), fmt_g(z.overlimit), fmt_g(z.redumax),
            fmt_g(z.factor[0]), fmt_g(z.factor[1]), fmt_g(z.factor[2])
        ))?;
    }

    let npb = case.nbound();
    let resume = match (&opts.overrides.part_begin, opts.restart) {
        (_, true) => {
            let r = read_resume(&opts.out, case)?;
            if r.is_none() {
                log.line(format!(
                    "Restart: no Part file in {} yet: the run starts from the beginning",
                    opts.out.join("data").display()
                ))?;
            }
            r
        }
        (Some((dir, n)), false) => {
            let path = part_file_of(dir, *n)?;
            log.line(format!("Start from {}", path.display()))?;
            Some(read_resume_file(&path, case)?)
        }
        (None, false) => None,
    };
    // Continuing the files of an earlier run (a restart that found a Part file).
    let restart = opts.restart && resume.is_some();
    let (mut gauge_marks, mut resumed_how) = (None, None);
    let (snap0, t0, cpart0, step0, state0) = match resume {
        Some(r) => {
            (gauge_marks, resumed_how) = (r.gauges, Some(r.how));
            (r.snap, r.time, r.cpart, r.step, r.state)
        }
        None => (
            Snapshot {
                idp: case.particles.idp.clone(),
                pos: case.particles.pos.clone(),
                vel: case.particles.vel.clone(),
                rho: case.particles.rho.clone(),
            },
            0.0,
            0,
            0,
            None,
        ),
    };
    let mut be = make_backend(opts.device, &setup, snap0, npb, t0, state0)?;
    log.line(format!("Backend: {}", be.describe()))?;
    if restart {
        log.line(format!(
            "Restart from PART {cpart0} at t={t0:.6} s, step {step0}, {}",
            resumed_how.as_deref().unwrap_or_default()
        ))?;
    } else if let Some(h) = &resumed_how {
        log.line(format!("Start {h}"))?;
    }
    // Restart files an earlier run left, but the one of the PART resumed from; each PART then
    // removes the one before it (output::restart).
    crate::output::restart::remove_others(&opts.out.join("data"), cpart0)?;
    let header = RunHeader {
        run_code: run_code(),
        date: now_string(),
        map_min: setup.limits.map_min,
        map_max: setup.limits.map_max,
        symplectic: matches!(case.params.step, StepAlgorithm::Symplectic),
    };
    let writer = PartWriter::create(
        case,
        &opts.out,
        header,
        cpart0,
        restart,
        opts.overrides.save.unwrap_or_default(),
    )?;
    for m in &writer.repaired {
        log.line(m)?;
    }
    let mut gauges = crate::probes::GaugeSystem::new(
        &case.special.gauges,
        &case.blocks,
        &opts.out,
        t0,
        restart,
        gauge_marks.as_deref(),
    )?;
    if let Some(g) = &mut gauges {
        for n in g.names() {
            log.line(format!("Gauge: {n}"))?;
        }
        if restart && !g.exact {
            log.line("Gauges: continued from the rows up to the PART's time (no restart file for these gauges): each computes again at the first step")?;
        }
        if !restart {
            g.update(&mut *be, t0, cpart0)?;
        }
    }
    let mut stats = PartAcc::default();
    let mut excluded: Vec<Excluded> = be.drain_excluded();
    let mut nout_total = excluded.len();
    // Excluded particles by motive (position, density, movement) for the summary.
    let mut nout_by = [0usize; 3];
    let tally = |by: &mut [usize; 3], out: &[Excluded]| {
        for e in out {
            by[e.motive as usize - 1] += 1;
        }
    };
    tally(&mut nout_by, &excluded);
    let mut cpart = cpart0;
    let mut steps = step0;
    let tout = case.params.time_out;
    let mut tmax = case.params.time_max;
    // Part files are written on a thread of their own while the run steps on.
    let mut parts = PartQueue::start(&writer, case);
    if !restart {
        write_part(
            &mut parts,
            case,
            &*be,
            gauges.as_mut(),
            cpart,
            steps,
            &mut stats,
            &mut excluded,
            t_start,
        )?;
    }
    log.line(
        "PART   PartTime   TotalSteps   Steps    Particles    Cells        Time/Sec   Finish time",
    )?;
    log.line("=====  =========  ===========  =======  ===========  ===========  =========  ===================")?;
    let bar = opts.progress.then(|| progress_bar(tmax, t0));
    let t_loop = Instant::now();
    let mut particle_steps: f64 = 0.0;
    let mut steps_in_part = 0u64;
    let mut next_out = (cpart + 1) as f64 * tout;
    let mut t_part = Instant::now();
    let (mut output, mut parts_written) = (0.0f64, 0u32);
    let max_steps = opts.overrides.nsteps.map(|n| step0 + n);
    // Why the run stopped before TimeMax, with its exit status.
    let mut stop: Option<(u8, String)> = None;
    // Steps in a row whose dt was raised to DtMin by more than DT_RAISE_FAR, and the fluid
    // excluded in the last PART.
    let (mut at_dt_min, mut dt_raised_far) = (0u64, be.dt_raised_far());
    let mut out_last_part = 0usize;
    while be.time() < tmax - 1e-12 * tmax.max(1.0) && max_steps.is_none_or(|m| steps < m) {
        let np = be.np();
        let dt = match be.step() {
            Ok(dt) => dt,
            Err(Error::Run(m)) => {
                let msg = format!(
                    "step {}: {m}; the last good Part file is Part_{cpart:04}.bi4",
                    steps + 1
                );
                log.line(format!("Run stopped: {msg}"))?;
                return Err(Error::Stopped {
                    status: crate::error::status::NOT_FINITE,
                    msg,
                });
            }
            Err(other) => return Err(other),
        };
        steps += 1;
        steps_in_part += 1;
        if let Some(g) = &mut gauges {
            let t = be.time();
            g.update(&mut *be, t, cpart)?;
        }
        particle_steps += np as f64;
        stats.add(dt);
        if let Some(b) = &bar
            && steps % 20 == 0
        {
            b.set_position((be.time() * 1e6) as u64);
            b.set_message(format!(
                "step {steps}  t={:.4} s  dt={:.3e}  np={}",
                be.time(),
                dt,
                be.np()
            ));
        }
        let m = be.dt_raised_far();
        at_dt_min = if m > dt_raised_far { at_dt_min + 1 } else { 0 };
        dt_raised_far = m;
        let stuck = at_dt_min >= DT_MIN_STEPS_STOP;
        let t = be.time();
        let last = t >= tmax - 1e-12 * tmax.max(1.0) || max_steps == Some(steps) || stuck;
        if t >= next_out - 1e-9 * tout || last {
            cpart += 1;
            be.settle()?;
            let mut out = be.drain_excluded();
            nout_total += out.len();
            tally(&mut nout_by, &out);
            let nf0 = case.count(BlockKind::Fluid);
            if let Some(w) = exclusion_warning(cpart, out.len(), out_last_part, nf0)
                && case.params.wrn_parts_out
            {
                log.line(w)?;
            }
            out_last_part = out.len();
            excluded.append(&mut out);
            let t_out = Instant::now();
            write_part(
                &mut parts,
                case,
                &*be,
                gauges.as_mut(),
                cpart,
                steps,
                &mut stats,
                &mut excluded,
                t_start,
            )?;
            output += t_out.elapsed().as_secs_f64();
            parts_written += 1;
            let el = t_part.elapsed().as_secs_f64();
            t_part = Instant::now();
            let rate = el / tout;
            let eta = (tmax - t) * t_loop.elapsed().as_secs_f64() / (t - t0).max(1e-12);
            let line = format!(
                "{cpart:05}  {t:9.6}  {:>11}  {:>7}  {:>11}  {:>11}  {:9.2}  ETA {:.0} s",
                steps,
                steps_in_part,
                thousands(be.np() as u64),
                thousands(be.ncells() as u64),
                rate,
                eta
            );
            match &bar {
                Some(b) => {
                    log.quiet = true;
                    log.line(&line)?;
                    log.quiet = opts.quiet;
                    b.println(&line);
                }
                None => log.line(&line)?,
            }
            steps_in_part = 0;
            next_out = (cpart + 1) as f64 * tout;
            if let Some(nt) = read_terminate(&opts.out) {
                log.line(format!("TERMINATE file found: TimeMax changed to {nt} s"))?;
                tmax = nt;
            }
            if let Some(s) = fluid_stop(&case.params, case.count(BlockKind::Fluid), be.np() - npb) {
                stop = Some(s);
                break;
            }
            if stuck {
                stop = Some((
                    crate::error::status::DT_STUCK,
                    format!(
                        "dt was raised to DtMin ({} s), by more than a tenth, in each of the last {at_dt_min} steps: the run does not advance",
                        fmt_g(setup.dt_min)
                    ),
                ));
                break;
            }
        }
    }
    if let Some(b) = bar {
        b.finish_and_clear();
    }
    if max_steps == Some(steps) && be.time() < tmax - 1e-12 * tmax.max(1.0) {
        log.line(format!(
            "Run stopped after {} steps (the step limit) at t={:.6} s",
            steps - step0,
            be.time()
        ))?;
    }
    if let Some(g) = &mut gauges {
        g.flush()?;
        log.line(format!("Gauge rows written: {}", g.rows))?;
    }
    // The files still being written, the last among them.
    let t_out = Instant::now();
    parts.finish()?;
    output += t_out.elapsed().as_secs_f64();
    let wall = t_loop.elapsed().as_secs_f64();
    let summary = RunSummary {
        np: case.np(),
        np_final: be.np(),
        steps: steps - step0,
        wall,
        physical_time: be.time() - t0,
        particle_steps_per_s: particle_steps / wall.max(1e-9),
        parts_out: nout_total,
        memory_bytes: be.memory_bytes(),
        dt_modified: be.dt_modified(),
        output,
        parts_written,
    };
    log.line(format!(
        "Total runtime: {:.3} s ({:.3} s in the time loop)",
        t_start.elapsed().as_secs_f64(),
        wall
    ))?;
    log.line(format!(
        "Steps: {}  Particle-steps per second: {:.4e}  Time per physical second: {:.3} s",
        summary.steps,
        summary.particle_steps_per_s,
        wall / summary.physical_time.max(1e-12)
    ))?;
    log.line(format!(
        "Part output in the time loop: {} files in {:.3} s; the steps alone: {:.4e} particle-steps per second",
        summary.parts_written,
        summary.output,
        particle_steps / (wall - summary.output).max(1e-9)
    ))?;
    log.line(format!(
        "Particles excluded: {} (position {}, density {}, movement {})  DtMin applied: {} times  Memory: {} bytes ({:.1} B/particle)",
        summary.parts_out,
        nout_by[0],
        nout_by[1],
        nout_by[2],
        summary.dt_modified,
        thousands(summary.memory_bytes as u64),
        summary.memory_bytes as f64 / case.np() as f64
    ))?;
    if let Some(p) = be.profile() {
        log.line(p)?;
    }
    write_run_csv(
        &opts.out,
        opts.run_name.as_deref().unwrap_or(&case.name),
        case,
        &summary,
        cpart,
        &*be,
        t_start.elapsed().as_secs_f64(),
    )?;
    if let Some((status, msg)) = stop {
        log.line(format!("Run stopped at t={:.6} s: {msg}", be.time()))?;
        return Err(Error::Stopped { status, msg });
    }
    Ok(summary)
}

/// Steps in a row with dt raised to DtMin after which a run stops (status `DT_STUCK`): the
/// forces ask for steps DtMin cannot follow, and the run no longer advances in any useful way
/// (a short impact raises dt for a few tens of steps).
const DT_MIN_STEPS_STOP: u64 = 1000;

/// The warning line of a PART whose exclusions accelerate: `n` fluid particles of `nf0`
/// excluded in PART `cpart`, more than twice the `before` of the PART before and at least one
/// in a thousand of the fluid.
fn exclusion_warning(cpart: u32, n: usize, before: usize, nf0: usize) -> Option<String> {
    let accelerating = n > 2 * before && n * 1000 >= nf0.max(1);
    accelerating.then(|| {
        format!(
            "Warning: PART {cpart}: {n} fluid particles excluded ({:.2} % of the fluid), {before} in the PART before",
            100.0 * n as f64 / nf0.max(1) as f64
        )
    })
}

/// Whether the fluid left (`nf` of `nf0` particles) stops the run, and why: below
/// `MinFluidStop` (of the initial fluid), more out than `PartsOutMax` allows (DualSPHysics's
/// fraction, 1 by default), or none left.
fn fluid_stop(p: &crate::case::Params, nf0: usize, nf: usize) -> Option<(u8, String)> {
    use crate::error::status;
    let (nf0f, nff) = (nf0 as f64, nf as f64);
    if p.min_fluid_stop > 0.0 && nff < p.min_fluid_stop * nf0f {
        return Some((
            status::MIN_FLUID_STOP,
            format!(
                "{nf} fluid particles of {nf0} are fewer than MinFluidStop ({}) allows",
                p.min_fluid_stop
            ),
        ));
    }
    if nf0 > 0 && (nf == 0 || nf0f - nff > p.parts_out_max * nf0f) {
        return Some((
            status::FLUID_OUT,
            format!(
                "{} fluid particles of {nf0} were excluded (PartsOutMax {})",
                nf0 - nf,
                p.parts_out_max
            ),
        ));
    }
    None
}

/// Builds the backend the options ask for (numerics.md Part B for the GPU).
pub fn make_backend(
    device: Device,
    setup: &Setup,
    snap: Snapshot,
    npb: usize,
    t0: f64,
    state: Option<StepState>,
) -> Result<Box<dyn Backend>> {
    use crate::backend::cuda;
    let gpu = match device {
        Device::Cpu => None,
        Device::Gpu(n) => {
            if !cuda::BUILT_WITH_CUDA {
                return Err(Error::Run(
                    "--gpu: this binary was built without CUDA (nvcc was not found at build time; see scripts/install-cuda.sh)".into(),
                ));
            }
            Some(n)
        }
        Device::Auto => (cuda::BUILT_WITH_CUDA && cuda::driver_present()).then_some(0),
    };
    match gpu {
        #[cfg(sphyrna_cuda)]
        Some(n) => {
            match cuda::CudaBackend::new(setup.clone(), snap.clone(), npb, t0, state.clone(), n) {
                Ok(b) => Ok(Box::new(b)),
                // Picked by itself: a GPU that cannot take the case leaves the run to the CPU.
                Err(e) if device == Device::Auto => {
                    eprintln!("sphyrna: GPU not used ({e}); running on the CPU");
                    Ok(Box::new(CpuBackend::new(
                        setup.clone(),
                        snap,
                        npb,
                        t0,
                        state,
                    )?))
                }
                Err(e) => Err(e),
            }
        }
        #[cfg(not(sphyrna_cuda))]
        Some(_) => unreachable!("GPU chosen in a build without CUDA"),
        None => Ok(Box::new(CpuBackend::new(
            setup.clone(),
            snap,
            npb,
            t0,
            state,
        )?)),
    }
}

fn load_and_gencase(opts: &RunOptions) -> Result<Case> {
    let s = opts.case.to_string_lossy();
    if s.ends_with("_Def.xml") || s.ends_with("_Def") {
        let p = if s.ends_with(".xml") {
            opts.case.clone()
        } else {
            PathBuf::from(format!("{s}.xml"))
        };
        let (mut case, src) = case::def::load_def(&p, opts.overrides.dp, case::def::Purpose::Run)?;
        case::apply_overrides(&mut case, &opts.overrides)?;
        // As GenCase would: write Name.xml + Name.bi4 next to the results.
        std::fs::create_dir_all(&opts.out).map_err(|e| Error::io(&opts.out, e))?;
        let files = case::def::write_gencase(&case, &src, &opts.out.join(&case.name))?;
        if case.params.mdbc_line.is_some() {
            case.bound_normals = files.normals.map(|n| n.normals);
        }
        case.apply_initialize();
        case.check_boundary_condition()?;
        Ok(case)
    } else {
        let case = case::load(&opts.case, &opts.overrides)?;
        std::fs::create_dir_all(&opts.out).map_err(|e| Error::io(&opts.out, e))?;
        Ok(case)
    }
}

fn read_terminate(out: &Path) -> Option<f64> {
    let s = std::fs::read_to_string(out.join("TERMINATE")).ok()?;
    s.trim().parse().ok()
}

#[derive(Default)]
struct PartAcc {
    n: u64,
    sum: f64,
    min: f64,
    max: f64,
}

impl PartAcc {
    fn add(&mut self, dt: f64) {
        if self.n == 0 {
            self.min = dt;
            self.max = dt;
        }
        self.n += 1;
        self.sum += dt;
        self.min = self.min.min(dt);
        self.max = self.max.max(dt);
    }
}

/// Hands the PART `cpart` over to the writer thread: the backend's snapshot, the PART's values
/// and the particles excluded since the previous PART.
#[allow(clippy::too_many_arguments)]
fn write_part(
    parts: &mut PartQueue,
    case: &Case,
    be: &dyn Backend,
    gauges: Option<&mut crate::probes::GaugeSystem>,
    cpart: u32,
    steps: u64,
    acc: &mut PartAcc,
    excluded: &mut Vec<Excluded>,
    t_start: Instant,
) -> Result<()> {
    let snap = be.snapshot();
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in &snap.pos {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let count = |m: OutMotive| excluded.iter().filter(|e| e.motive == m).count() as u32;
    let s = PartStats {
        cpart,
        time: be.time(),
        npok: snap.idp.len() as u32,
        nout: excluded.len() as u32,
        step: steps as u32,
        run_time: t_start.elapsed().as_secs_f64(),
        domain_min: lo,
        domain_max: hi,
        dt_next: be.next_dt(),
        dtmean: if acc.n > 0 {
            acc.sum / acc.n as f64
        } else {
            0.0
        },
        dtmin: acc.min,
        dtmax: acc.max,
        timesim: t_start.elapsed().as_secs_f64(),
        nct: be.ncells() as u32,
        noutpos: count(OutMotive::Position),
        noutrho: count(OutMotive::Density),
        noutmov: count(OutMotive::Movement),
        npb: case.nbound() as u32,
        mem: be.memory_bytes() as i64,
    };
    *acc = PartAcc::default();
    // The gauges' rows up to this PART reach their files before its Part file does: a run
    // resumed from it keeps them all.
    let marks = match gauges {
        Some(g) => {
            g.flush()?;
            g.marks()
        }
        None => Vec::new(),
    };
    let restart = crate::output::restart::RestartExtra {
        state: be.step_state(),
        gauges: marks,
    };
    parts.send(s, snap, std::mem::take(excluded), restart)
}

fn progress_bar(tmax: f64, t0: f64) -> indicatif::ProgressBar {
    let b = indicatif::ProgressBar::new((tmax * 1e6) as u64);
    b.set_position((t0 * 1e6) as u64);
    b.set_style(
        indicatif::ProgressStyle::with_template("{bar:30} {percent:>3}%  {msg}  ETA {eta}")
            .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
    );
    b
}

/// `Run.csv`: one header line and one data line (formats.md §3.3).
fn write_run_csv(
    out: &Path,
    run_name: &str,
    case: &Case,
    s: &RunSummary,
    nparts: u32,
    be: &dyn Backend,
    total: f64,
) -> Result<()> {
    let header = "#RunName;Rcode-VersionInfo;DateTime;Np;TSimul;TSeg;TTotal;MemCpu;MemGpu;MemGpuCells;Steps;GPIPS;PhysicalTime;PartFiles;PartsOut;MaxParticles;MaxCells;Hardware;RunMode;Configuration;Nbound;Nfixed;Dp;H;PartsOutRho;PartsOutVel;ParticleStepsPerSec;";
    let c = &case.constants;
    let line = format!(
        "{};{};{};{};{};{};{};{};0;0;{};0;{};{};{};{};{};{};{};{};{};{};{};{};0;0;{};",
        run_name,
        APP_NAME,
        now_string(),
        thousands(case.np() as u64),
        fmt_g(s.wall),
        fmt_g(s.wall / s.physical_time.max(1e-12)),
        fmt_g(total),
        thousands(s.memory_bytes as u64),
        thousands(s.steps),
        fmt_g(s.physical_time),
        nparts + 1,
        thousands(s.parts_out as u64),
        thousands(case.np() as u64),
        thousands(be.ncells() as u64),
        be.describe(),
        "Single-Cpu",
        format!("{:?}", case.params.step)
            .split_whitespace()
            .next()
            .unwrap_or(""),
        thousands(case.nbound() as u64),
        thousands(case.count(BlockKind::Fixed) as u64),
        fmt_g(c.dp),
        fmt_g(c.h),
        fmt_g(s.particle_steps_per_s)
    );
    write_atomic(
        &out.join("Run.csv"),
        format!("{header}\n{line}\n").as_bytes(),
    )
}
