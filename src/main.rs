use clap::{Parser, Subcommand};
use sphyrna::case::{Overrides, StepChoice};
use sphyrna::dsph::Tool;
use sphyrna::run::{Device, RunOptions, run};
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// sphyrna: weakly-compressible SPH that reads and writes DualSPHysics files.
#[derive(Parser)]
#[command(version, about)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run a case: CASE is Name_Def.xml, or GenCase output Name (Name.xml + Name.bi4).
    Run {
        case: PathBuf,
        outdir: PathBuf,
        /// Run on the CPU (rayon); also accepted as -cpu.
        #[arg(long)]
        cpu: bool,
        /// Run on the GPU; also accepted as -gpu.
        #[arg(long)]
        gpu: bool,
        /// Override TimeMax [s].
        #[arg(long)]
        tmax: Option<f64>,
        /// Override TimeOut [s].
        #[arg(long)]
        tout: Option<f64>,
        /// Override the definition's dp [m] (case definitions only).
        #[arg(long)]
        dp: Option<f64>,
        /// Override StepAlgorithm: Verlet, with an Euler step every STEPS steps (default: the
        /// case's VerletSteps); also accepted as -verlet[:STEPS].
        #[arg(long, value_name = "STEPS", num_args = 0..=1, conflicts_with = "symplectic")]
        verlet: Option<Option<u32>>,
        /// Override StepAlgorithm: Symplectic; also accepted as -symplectic.
        #[arg(long)]
        symplectic: bool,
        /// GPU number (with --gpu; default 0).
        #[arg(long)]
        device: Option<usize>,
        /// Number of CPU threads (default: all cores).
        #[arg(long, value_parser = clap::value_parser!(u16).range(1..))]
        threads: Option<u16>,
        /// Continue from the last Part file in OUTDIR/data.
        #[arg(long)]
        restart: bool,
        /// No progress bar and no log on standard output (Run.out is still written).
        #[arg(long, short)]
        quiet: bool,
    },
    /// Generate GenCase output OUT.xml + OUT.bi4 from a case definition.
    Gencase {
        def: PathBuf,
        out: PathBuf,
        #[arg(long)]
        dp: Option<f64>,
    },
    /// Convert OUTDIR/data/Part_XXXX.bi4 to legacy VTK files for ParaView (like PartVTK).
    Vtk {
        outdir: PathBuf,
        /// Output prefix (default OUTDIR/vtks/PartVtk).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Interpolate variables at points from the Part files (MeasureTool CSV layout).
    Measure {
        outdir: PathBuf,
        /// MeasureTool points file (POINTS / POINTSLIST / POINTSENDLIST).
        #[arg(long)]
        points: PathBuf,
        /// Comma-separated list of press, vel, rhop, kcorr.
        #[arg(long, default_value = "press,vel")]
        vars: String,
        /// Output prefix (default OUTDIR/Measure).
        #[arg(long)]
        out: Option<PathBuf>,
    },
    /// Dam-break surge front (max x of fluid with z < ZLIM) per PART, as CSV.
    Front {
        outdir: PathBuf,
        #[arg(long, default_value_t = 0.1)]
        zlim: f64,
    },
    /// Wall pressure of a tank at rest: the first layer of boundary particles (normal about
    /// dp/2 long, BoundNor of Name.bi4) against rho0 |g| (H - z), per PART; CSV. CASE is the
    /// GenCase output (OUTDIR/Name of a run of Name_Def.xml).
    Wallpressure {
        case: PathBuf,
        outdir: PathBuf,
        /// x range of the wall particles [m].
        #[arg(long, num_args = 2, allow_hyphen_values = true, default_values_t = [f64::MIN, f64::MAX])]
        x: Vec<f64>,
        /// z range of the wall particles [m].
        #[arg(long, num_args = 2, allow_hyphen_values = true, default_values_t = [f64::MIN, f64::MAX])]
        z: Vec<f64>,
        /// Still-water level H [m] (default: the highest fluid particle plus dp/2).
        #[arg(long)]
        level: Option<f64>,
        /// Least depth H - z of a particle compared [m].
        #[arg(long, default_value_t = 0.0)]
        depth: f64,
    },
    /// Plane Poiseuille start-up (Morris et al. 1997): the fluid's v_x per layer of dp across
    /// the gap against the series solution, per PART (CSV: time, RMS and largest error
    /// relative to F L^2 / (8 nu)); the body force is the case's gravity along x, nu its Visco.
    /// With --lid, plane Couette start-up under the upper wall moving at that speed (errors
    /// relative to F L^2 / (8 nu) + |lid|). With --profile, the layers of the PART nearest
    /// that time instead.
    Poiseuille {
        case: PathBuf,
        outdir: PathBuf,
        /// Height of the lower wall [m].
        #[arg(long, allow_hyphen_values = true)]
        z0: f64,
        /// Gap between the walls [m].
        #[arg(long)]
        gap: f64,
        /// Velocity of the upper wall along x [m/s] (Couette).
        #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
        lid: f64,
        #[arg(long)]
        profile: Option<f64>,
    },
    /// Droplet metrics of a two-phase run: Laplace jump against sigma/R, spurious currents,
    /// drop semi-axes; with --series, the semi-axes per PART (oscillating droplet).
    Droplet {
        case: PathBuf,
        outdir: PathBuf,
        /// Average the jump over Part files from this time (default: second half).
        #[arg(long)]
        from: Option<f64>,
        /// Print the drop semi-axes per PART instead (CSV).
        #[arg(long)]
        series: bool,
        /// Print the radial pressure profile of the last PART per phase instead (CSV).
        #[arg(long)]
        profile: bool,
        /// --dp the run used (case definitions only).
        #[arg(long)]
        dp: Option<f64>,
    },
    /// Two-phase run per PART: liquid front (max x with z < ZLIM), particles surrounded by
    /// the other phase, fluid particles; CSV.
    Twophase {
        case: PathBuf,
        outdir: PathBuf,
        #[arg(long, default_value_t = 0.1)]
        zlim: f64,
        /// --dp the run used (case definitions only).
        #[arg(long)]
        dp: Option<f64>,
    },
    /// Rayleigh-Taylor amplitude per PART and the early growth rate (fit of A0 cosh(n t)).
    Rtgrowth {
        case: PathBuf,
        outdir: PathBuf,
        /// Fit over 0 < t <= TFIT.
        #[arg(long, default_value_t = 1.0)]
        tfit: f64,
        #[arg(long)]
        dp: Option<f64>,
        /// Print the wall modes a_1..a_N of the interface per PART instead (CSV).
        #[arg(long, value_name = "N")]
        modes: Option<usize>,
    },
    /// Interface of a 2-D two-phase run (level 1/2 of the heavy phase's volume fraction) at
    /// given times: spike and bubble tips, length, and the area between it and the interface
    /// of other runs (other resolutions) at the same times; CSV.
    Rtshape {
        outdir: PathBuf,
        /// Times [s]; the nearest Part file of each run is used.
        #[arg(long, value_delimiter = ',', default_value = "1,3,5")]
        times: Vec<f64>,
        /// Runs to compare with (the same case at other dp).
        #[arg(long, value_name = "OUTDIR")]
        against: Vec<PathBuf>,
        /// Grid spacing [m] (default: h / 3 of OUTDIR's run).
        #[arg(long)]
        cell: Option<f64>,
        /// Write the interface of OUTDIR at each time as segments x1;z1;x2;z2 to
        /// PREFIX_tT.csv.
        #[arg(long, value_name = "PREFIX")]
        segments: Option<PathBuf>,
    },
    /// Wave height and period (zero up-crossing) at every SWL gauge of a run, against the
    /// target wave; with --reflection X1,X2 also the incident and reflected amplitudes from
    /// the gauges named xX1 and xX2 (Goda & Suzuki 1976).
    Waves {
        outdir: PathBuf,
        /// Analyse from this time [s].
        #[arg(long, default_value_t = 8.0)]
        from: f64,
        /// ... to this time [s] (default: end of the record).
        #[arg(long)]
        to: Option<f64>,
        /// Target wave height [m] and period [s], and the depth [m].
        #[arg(long, default_value_t = 0.15)]
        height: f64,
        #[arg(long, default_value_t = 1.2)]
        period: f64,
        #[arg(long, default_value_t = 0.6)]
        depth: f64,
        #[arg(long, value_delimiter = ',')]
        reflection: Option<Vec<f64>>,
    },
    /// Deck pressures of one or more runs: per transducer the largest and the median per-wave
    /// peak, the median suction and (two-phase) the pre-impact air pressure; Markdown table.
    Deck {
        outdirs: Vec<PathBuf>,
        /// Probe set name (GaugesPress_<NAME>.csv).
        #[arg(long, default_value = "Deck")]
        name: String,
        #[arg(long, default_value_t = 6.0)]
        from: f64,
        #[arg(long, default_value_t = 1.2)]
        period: f64,
    },
    /// CPU against GPU: pair terms on random pairs and whole runs; PASS/FAIL lines.
    GpuCheck {
        #[arg(long, default_value = "cases")]
        cases_dir: PathBuf,
    },
    /// Compare two runs' Part files particle by particle, matched by id (exit status 1 unless
    /// every value is bit for bit the same).
    Partdiff { a: PathBuf, b: PathBuf },
    /// Write DIR with links to this binary under the DualSPHysics tools' names (GenCase_linux64,
    /// DualSPHysics5.4CPU_linux64, PartVTK_linux64, ...), for a DualSPHysics script's dirbin.
    /// `sphyrna dsph TOOL ARGS...` runs one of those tools directly.
    Tools { dir: PathBuf },
    /// Run time against error: run DamBreak2D and StillTank2D over a series of dp.
    Bench {
        /// Comma-separated dp list.
        #[arg(long, default_value = "0.04,0.02,0.01")]
        dp: String,
        /// Cases (DamBreak2D, StillTank2D).
        #[arg(long, default_value = "DamBreak2D,StillTank2D")]
        cases: String,
        #[arg(long, default_value = "cases")]
        cases_dir: PathBuf,
        #[arg(long, default_value = "cases/data")]
        data_dir: PathBuf,
        #[arg(long, default_value = "bench-out")]
        work: PathBuf,
        /// Override TimeMax of every run.
        #[arg(long)]
        tmax: Option<f64>,
        /// CSV file to append the rows to.
        #[arg(long, default_value = "bench-out/accuracy.csv")]
        csv: PathBuf,
    },
}

/// DualSPHysics spells some options with one dash (`-cpu`, `-gpu`); accept those too.
fn dsph_args() -> Vec<String> {
    std::env::args()
        .map(|a| match a.as_str() {
            "-cpu" => "--cpu".into(),
            "-gpu" => "--gpu".into(),
            "-symplectic" => "--symplectic".into(),
            "-verlet" => "--verlet".into(),
            _ => match a.strip_prefix("-verlet:") {
                Some(n) => format!("--verlet={n}"),
                None => a,
            },
        })
        .collect()
}

/// Output piped into `head` and the like: end quietly when the reader goes away, as Unix
/// tools do, instead of panicking on the broken pipe (Rust ignores SIGPIPE by default).
fn die_quietly_on_broken_pipe() {
    #[cfg(unix)]
    // SAFETY: restoring the default disposition of SIGPIPE at start-up, before any thread.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn main() -> ExitCode {
    die_quietly_on_broken_pipe();
    // Run under a DualSPHysics tool's name (a link of `sphyrna tools DIR`), or as `sphyrna
    // dsph TOOL ARGS...`: that tool's command line, untouched by clap.
    let args: Vec<String> = std::env::args().collect();
    if let Some(tool) = args.first().and_then(|a| Tool::from_program(a)) {
        return ExitCode::from(sphyrna::dsph::run(tool, &args[1..]) as u8);
    }
    if args.get(1).is_some_and(|a| a == "dsph") {
        let Some(tool) = args.get(2).and_then(|t| Tool::from_name(t)) else {
            eprintln!(
                "sphyrna: error: dsph TOOL ARGS...: TOOL is one of {}",
                Tool::names().join(", ")
            );
            return ExitCode::FAILURE;
        };
        return ExitCode::from(sphyrna::dsph::run(tool, &args[3..]) as u8);
    }
    let cli = Cli::parse_from(dsph_args());
    match real_main(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("sphyrna: error: {e}");
            ExitCode::from(e.exit_status())
        }
    }
}

/// `sphyrna rtgrowth`: the tip amplitude and its growth, and the growth of the wall modes
/// against linear theory (or, with `--modes N`, the mode table).
fn rtgrowth_command(
    c: &sphyrna::case::Case,
    outdir: &Path,
    tfit: f64,
    modes: Option<usize>,
) -> sphyrna::Result<()> {
    use sphyrna::validation::twophase::{
        RT_LINEAR_KA, rt_amplitude, rt_growth_rate, rt_linear_growth, rt_linear_window, rt_modes,
        rt_parameters,
    };
    let nmodes = modes.unwrap_or(3).max(1);
    let ((x0, len), rows) = rt_modes(c, outdir, nmodes)?;
    if modes.is_some() {
        let head: Vec<String> = (1..=nmodes).map(|n| format!("a{n} [m]")).collect();
        println!("time [s];{}", head.join(";"));
        for (t, a) in &rows {
            let v: Vec<String> = a.iter().map(|x| format!("{x:e}")).collect();
            println!("{t};{}", v.join(";"));
        }
        return Ok(());
    }
    let s = rt_amplitude(c, outdir)?;
    println!("time [s];amplitude [m]");
    for (t, a) in &s {
        println!("{t};{a}");
    }
    if let Some(n) = rt_growth_rate(&s, tfit) {
        println!("# growth rate n (A0 cosh(n t), t <= {tfit}): {n:.4} 1/s");
    }
    let (atwood, g, nu) = rt_parameters(c)?;
    println!(
        "# wall modes cos(n pi (x - x0) / L), x0 = {x0:.4} m, L = {len:.4} m; Atwood {atwood:.4}, g {g}, nu {nu:e}"
    );
    for n in 0..nmodes {
        let series: Vec<(f64, f64)> = rows.iter().map(|(t, a)| (*t, a[n].abs())).collect();
        let k = (n + 1) as f64 * std::f64::consts::PI / len;
        let theory = rt_linear_growth(atwood, g, nu, k);
        let ka_end = series
            .iter()
            .take_while(|(t, _)| *t <= tfit)
            .last()
            .map_or(0.0, |(_, a)| k * a);
        match rt_growth_rate(&series, tfit) {
            Some(fit) => println!(
                "# mode {}: a(0) {:.4e} m, k a(0) {:.3}, growth {fit:.4} 1/s (t <= {tfit}, k a up to {ka_end:.3}), linear theory {theory:.4} 1/s, {:+.1} %",
                n + 1,
                series[0].1,
                k * series[0].1,
                100.0 * (fit / theory - 1.0)
            ),
            None => println!("# mode {}: no Part file with 0 < t <= {tfit}", n + 1),
        }
        // The same fit over the linear range only: the Part files before k |a| first exceeds
        // RT_LINEAR_KA (a mode grows as cosh only while k a << 1; beyond, it saturates).
        if let Some(tl) = rt_linear_window(&series, k)
            && let Some(fit) = rt_growth_rate(&series, tl)
        {
            println!(
                "#   linear range (k a <= {RT_LINEAR_KA}: t <= {tl:.3}): growth {fit:.4} 1/s, {:+.1} %",
                100.0 * (fit / theory - 1.0)
            );
        }
    }
    Ok(())
}

/// `sphyrna rtshape`: the interface of a two-phase run at given times, against other runs.
fn rtshape_command(
    outdir: &Path,
    times: &[f64],
    against: &[PathBuf],
    cell: Option<f64>,
    segments: Option<&Path>,
) -> sphyrna::Result<()> {
    use sphyrna::validation::interface::{
        Grid, RunInterface, area_between, contour, length, z_extent,
    };
    let run = RunInterface::open(outdir)?;
    // One pass over each run's Part files: the start (for the grid) and every time asked.
    let mut wanted = vec![0.0];
    wanted.extend_from_slice(times);
    let mut parts = run.parts_near(&wanted)?;
    let first = parts.remove(0);
    let refs = against
        .iter()
        .map(|o| RunInterface::open(o).and_then(|r| Ok((r.parts_near(times)?, r))))
        .collect::<sphyrna::Result<Vec<_>>>()?;
    let grid = Grid::over_fluid(&first, cell.unwrap_or(first.h / 3.0));
    println!(
        "# interface: level 1/2 of the heavy phase's volume fraction (Shepard, Wendland, h of each run) on a {} x {} grid of {:.3e} m",
        grid.nx, grid.nz, grid.cell
    );
    let mut head = vec![
        "time [s]".to_string(),
        "spike tip z [m]".into(),
        "bubble tip z [m]".into(),
        "length [m]".into(),
    ];
    for o in against {
        let o = o.display();
        head.push(format!("area between, {o} [m^2]"));
        head.push(format!("mean distance, {o} [m]"));
    }
    println!("{}", head.join(";"));
    for (i, pd) in parts.iter().enumerate() {
        let f = run.heavy_fraction(pd, grid);
        let segs = contour(&f, 0.5);
        let (spike, bubble) = z_extent(&segs);
        let len = length(&segs);
        let mut row = vec![
            format!("{:.4}", pd.time),
            format!("{spike:.5}"),
            format!("{bubble:.5}"),
            format!("{len:.5}"),
        ];
        for (rparts, r) in &refs {
            let area = area_between(&f, &r.heavy_fraction(&rparts[i], grid), 0.5)?;
            row.push(format!("{area:.4e}"));
            row.push(format!("{:.4e}", area / len));
        }
        println!("{}", row.join(";"));
        if let Some(prefix) = segments {
            let path = PathBuf::from(format!("{}_t{:.3}.csv", prefix.display(), pd.time));
            let mut text = String::from("x1 [m];z1 [m];x2 [m];z2 [m]\n");
            for s in &segs {
                text.push_str(&format!("{};{};{};{}\n", s[0], s[1], s[2], s[3]));
            }
            sphyrna::output::bi4::write_atomic(&path, text.as_bytes())?;
        }
    }
    Ok(())
}

/// Loads CASE as the run did it (`--dp` for case definitions), for post-processing.
fn load_with_dp(case: &std::path::Path, dp: Option<f64>) -> sphyrna::Result<sphyrna::case::Case> {
    sphyrna::case::load(
        case,
        &Overrides {
            dp,
            ..Default::default()
        },
    )
}

fn real_main(cli: Cli) -> sphyrna::Result<()> {
    match cli.cmd {
        Cmd::Run {
            case,
            outdir,
            cpu,
            gpu,
            device,
            tmax,
            tout,
            dp,
            verlet,
            symplectic,
            threads,
            restart,
            quiet,
        } => {
            if cpu && (gpu || device.is_some()) {
                return Err(sphyrna::Error::Run(
                    "--cpu and --gpu/--device exclude each other".into(),
                ));
            }
            let device = if cpu {
                Device::Cpu
            } else if gpu || device.is_some() {
                Device::Gpu(device.unwrap_or(0))
            } else {
                Device::Auto
            };
            if let Some(n) = threads {
                rayon::ThreadPoolBuilder::new()
                    .num_threads(usize::from(n))
                    .build_global()
                    .map_err(|e| sphyrna::Error::Run(format!("--threads {n}: {e}")))?;
            }
            let opts = RunOptions {
                device,
                case,
                out: outdir,
                overrides: Overrides {
                    dp,
                    tmax,
                    tout,
                    step: if symplectic {
                        Some(StepChoice::Symplectic)
                    } else {
                        verlet.map(StepChoice::Verlet)
                    },
                    ..Default::default()
                },
                restart,
                progress: !quiet && std::io::stderr().is_terminal(),
                quiet,
                run_name: None,
            };
            run(&opts)?;
        }
        Cmd::Gencase { def, out, dp } => {
            let (case, src) =
                sphyrna::case::def::load_def(&def, dp, sphyrna::case::def::Purpose::GenCase)?;
            sphyrna::case::def::write_gencase(&case, &src, &out)?;
            println!(
                "{}: {} particles ({} boundary, {} fluid) -> {}.xml, {}.bi4",
                case.name,
                case.np(),
                case.nbound(),
                case.np() - case.nbound(),
                out.display(),
                out.display()
            );
        }
        Cmd::Vtk { outdir, out } => {
            let n = sphyrna::post::vtk_command(&outdir, out.as_deref())?;
            println!("{n} VTK files written");
        }
        Cmd::Measure {
            outdir,
            points,
            vars,
            out,
        } => {
            let vs = vars
                .split(',')
                .map(|v| {
                    sphyrna::post::measure::Var::parse(v).ok_or_else(|| {
                        sphyrna::Error::Run(format!(
                            "--vars: unknown variable '{v}' (press, vel, rhop, kcorr)"
                        ))
                    })
                })
                .collect::<sphyrna::Result<Vec<_>>>()?;
            let prefix = out.unwrap_or_else(|| outdir.join("Measure"));
            for p in sphyrna::post::measure::measure_command(&outdir, &points, &vs, &prefix)? {
                println!("{}", p.display());
            }
        }
        Cmd::Partdiff { a, b } => {
            if !sphyrna::post::partdiff::partdiff_command(&a, &b)? {
                return Err(sphyrna::Error::Run(format!(
                    "partdiff: {} and {} differ",
                    a.display(),
                    b.display()
                )));
            }
        }
        Cmd::Tools { dir } => {
            for name in sphyrna::dsph::write_tools_dir(&dir)? {
                println!("{}", dir.join(name).display());
            }
        }
        Cmd::GpuCheck { cases_dir } => {
            if !sphyrna::gpucheck::gpu_check(&cases_dir)? {
                return Err(sphyrna::Error::Run("gpu-check: some checks failed".into()));
            }
        }
        Cmd::Wallpressure {
            case,
            outdir,
            x,
            z,
            level,
            depth,
        } => {
            // The normals are read whatever the case's Boundary.
            let mut ov = Overrides::default();
            ov.params.dbc = true;
            let c = sphyrna::case::load(&case, &ov)?;
            let sel = sphyrna::validation::hydrostatic::WallSelection {
                x: (x[0], x[1]),
                z: (z[0], z[1]),
                level,
                min_depth: depth,
            };
            println!("time [s];level [m];particles;mean;rms;max");
            for f in sphyrna::post::part_files(&outdir)? {
                let w = sphyrna::validation::hydrostatic::wall_pressure(&c, &f, &sel)?;
                println!(
                    "{:.6};{:.5};{};{:.5e};{:.5e};{:.5e}",
                    w.time, w.level, w.n, w.mean, w.rms, w.max
                );
            }
        }
        Cmd::Poiseuille {
            case,
            outdir,
            z0,
            gap,
            lid,
            profile,
        } => {
            let c = sphyrna::case::load(&case, &Overrides::default())?;
            let ch = sphyrna::validation::poiseuille::Channel {
                z0,
                gap,
                force: c.constants.gravity[0],
                nu: c.params.visco,
                lid,
            };
            let dp = c.constants.dp;
            let files = sphyrna::post::part_files(&outdir)?;
            match profile {
                Some(t) => {
                    let mut best: Option<sphyrna::validation::poiseuille::Profile> = None;
                    for f in &files {
                        let p = sphyrna::validation::poiseuille::profile(f, &ch, dp)?;
                        if best
                            .as_ref()
                            .is_none_or(|b| (b.time - t).abs() > (p.time - t).abs())
                        {
                            best = Some(p);
                        }
                    }
                    let b = best.ok_or_else(|| {
                        sphyrna::Error::Run(format!("{}: no Part file", outdir.display()))
                    })?;
                    println!("# time {:.6} s", b.time);
                    println!("z - z0 [m];vx [m/s];vx series [m/s]");
                    for (y, v, s) in &b.layers {
                        println!("{y:.6e};{v:.6e};{s:.6e}");
                    }
                }
                None => {
                    println!("time [s];rms;max");
                    for f in &files {
                        let p = sphyrna::validation::poiseuille::profile(f, &ch, dp)?;
                        println!("{:.6};{:.5e};{:.5e}", p.time, p.rms, p.max);
                    }
                }
            }
        }
        Cmd::Droplet {
            case,
            outdir,
            from,
            series,
            profile,
            dp,
        } => {
            let c = load_with_dp(&case, dp)?;
            if profile {
                println!("r [m];phase;press [Pa];particles");
                for (r, ph, p, n) in sphyrna::validation::droplet::radial_profile(&c, &outdir)? {
                    println!("{r};{ph};{p};{n}");
                }
            } else if series {
                println!("time [s];ax [m];az [m];jump [Pa]");
                let s = sphyrna::validation::droplet::drop_series(&c, &outdir)?;
                for [t, ax, az, j] in &s {
                    println!("{t};{ax};{az};{j}");
                }
                if let Some(f) = sphyrna::validation::droplet::damped_oscillation_fit(&s) {
                    println!(
                        "# period of ax - az: {:.5} s (fit c + A exp(-gamma t) cos(omega t + phi): c = {:.3e} m, A = {:.3e} m, gamma = {:.3} 1/s, rms {:.2e} m)",
                        f.period(),
                        f.offset,
                        f.amplitude,
                        f.decay,
                        f.rms
                    );
                }
                if let Some(p) = sphyrna::validation::droplet::oscillation_period(&s) {
                    println!("# period from zero crossings: {p:.5} s");
                }
            } else {
                let m = sphyrna::validation::droplet::droplet_metrics(&c, &outdir, from)?;
                println!(
                    "R={:.6e} m  jump={:.6e} Pa  sigma/R={:.6e} Pa  error={:+.2}%  vmax={:.3e} m/s  Ca={:.3e}  axes=({:.5e},{:.5e}) m  rmax={:.5e} m  parts={} from t={:.4} s",
                    m.radius,
                    m.jump,
                    m.jump_exact,
                    100.0 * m.rel_error(),
                    m.vmax,
                    m.capillary_number,
                    m.axes.0,
                    m.axes.1,
                    m.rmax,
                    m.nparts,
                    m.time_from
                );
            }
        }
        Cmd::Twophase {
            case,
            outdir,
            zlim,
            dp,
        } => {
            let c = load_with_dp(&case, dp)?;
            println!("time [s];front [m];isolated;fluid");
            for r in sphyrna::validation::twophase::phase_series(&c, &outdir, zlim)? {
                println!("{};{};{};{}", r.time, r.front, r.isolated, r.nfluid);
            }
        }
        Cmd::Rtgrowth {
            case,
            outdir,
            tfit,
            dp,
            modes,
        } => rtgrowth_command(&load_with_dp(&case, dp)?, &outdir, tfit, modes)?,
        Cmd::Rtshape {
            outdir,
            times,
            against,
            cell,
            segments,
        } => rtshape_command(&outdir, &times, &against, cell, segments.as_deref())?,
        Cmd::Waves {
            outdir,
            from,
            to,
            height,
            period,
            depth,
            reflection,
        } => waves_command(&outdir, from, to, height, period, depth, reflection)?,
        Cmd::Deck {
            outdirs,
            name,
            from,
            period,
        } => deck_command(&outdirs, &name, from, period)?,
        Cmd::Front { outdir, zlim } => {
            println!("time [s];front [m]");
            for (t, x) in sphyrna::validation::front_series(&outdir, zlim)? {
                println!("{t};{x}");
            }
        }
        Cmd::Bench {
            dp,
            cases,
            cases_dir,
            data_dir,
            work,
            tmax,
            csv,
        } => {
            use std::io::Write;
            if let Some(d) = csv.parent() {
                std::fs::create_dir_all(d).map_err(|e| sphyrna::Error::io(d, e))?;
            }
            let new = !csv.exists();
            let mut f = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(&csv)
                .map_err(|e| sphyrna::Error::io(&csv, e))?;
            if new {
                writeln!(f, "{}", sphyrna::bench::CSV_HEADER)
                    .map_err(|e| sphyrna::Error::io(&csv, e))?;
            }
            println!("{}", sphyrna::bench::CSV_HEADER);
            for c in cases.split(',') {
                for d in dp.split(',') {
                    let d: f64 = d
                        .trim()
                        .parse()
                        .map_err(|_| sphyrna::Error::Run(format!("--dp: '{d}' is not a number")))?;
                    let row = sphyrna::bench::bench_case(
                        c.trim(),
                        d,
                        tmax,
                        &cases_dir,
                        &data_dir,
                        &work,
                    )?;
                    println!("{}", row.csv());
                    writeln!(f, "{}", row.csv()).map_err(|e| sphyrna::Error::io(&csv, e))?;
                }
            }
        }
    }
    Ok(())
}

/// `sphyrna waves`: H and T at every SWL gauge; optionally the reflection coefficient.
fn waves_command(
    outdir: &Path,
    from: f64,
    to: Option<f64>,
    height: f64,
    period: f64,
    depth: f64,
    reflection: Option<Vec<f64>>,
) -> sphyrna::Result<()> {
    use sphyrna::validation::waves::{incident_reflected, read_swl, wave_stats};
    let mut files: Vec<PathBuf> = std::fs::read_dir(outdir)
        .map_err(|e| sphyrna::Error::io(outdir, e))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.starts_with("GaugesSWL_") && n.ends_with(".csv"))
        })
        .collect();
    files.sort();
    println!("gauge;x [m];H [m];H error [%];T [s];T error [%];crest [m];trough [m];waves");
    for f in &files {
        let (t, z) = read_swl(f)?;
        let x = std::fs::read_to_string(f)
            .ok()
            .and_then(|s| {
                s.lines()
                    .nth(1)
                    .and_then(|l| l.split(';').nth(1).and_then(|v| v.parse::<f64>().ok()))
            })
            .unwrap_or(f64::NAN);
        let name = f
            .file_stem()
            .and_then(|n| n.to_str())
            .unwrap_or("")
            .trim_start_matches("GaugesSWL_")
            .to_string();
        match wave_stats(&t, &z, from, to.unwrap_or(f64::INFINITY)) {
            Some(s) => println!(
                "{name};{x};{:.4};{:+.1};{:.4};{:+.2};{:.4};{:.4};{}",
                s.height,
                100.0 * (s.height / height - 1.0),
                s.period,
                100.0 * (s.period / period - 1.0),
                s.crest,
                s.trough,
                s.waves
            ),
            None => println!("{name};{x};;;;;;;0"),
        }
    }
    if let Some(r) = reflection {
        if r.len() != 2 {
            return Err(sphyrna::Error::Run(
                "--reflection takes two gauge positions X1,X2".into(),
            ));
        }
        let read = |x: f64| read_swl(&outdir.join(format!("GaugesSWL_x{x}.csv")));
        let (g1, g2) = (read(r[0])?, read(r[1])?);
        let k = sphyrna::physics::waves::dispersion_wavenumber(period, depth, 9.81);
        let t1 = to.unwrap_or_else(|| g1.0.last().copied().unwrap_or(from));
        let (ai, ar) = incident_reflected(
            (&g1.0, &g1.1),
            (&g2.0, &g2.1),
            r[0],
            r[1],
            k,
            period,
            from,
            t1,
        );
        println!(
            "# incident amplitude {ai:.4} m, reflected {ar:.4} m, reflection coefficient {:.3}",
            ar / ai
        );
    }
    Ok(())
}

/// `sphyrna deck`: peak pressures per transducer, runs side by side.
fn deck_command(outdirs: &[PathBuf], name: &str, from: f64, period: f64) -> sphyrna::Result<()> {
    use sphyrna::validation::deck::{peaks, pre_impact, read_probe_csv};
    let mut cols = Vec::new();
    for d in outdirs {
        let p = read_probe_csv(&d.join(format!("GaugesPress_{name}.csv")))?;
        let k = read_probe_csv(&d.join(format!("GaugesKcorr_{name}.csv"))).ok();
        cols.push((
            d.file_name()
                .and_then(|n| n.to_str())
                .unwrap_or("run")
                .to_string(),
            p,
            k,
        ));
    }
    let Some(first) = cols.first() else {
        return Err(sphyrna::Error::Run(
            "deck: give at least one run folder".into(),
        ));
    };
    let mut head = "| transducer | x [m] |".to_string();
    let mut rule = "| --- | --- |".to_string();
    for (n, _, _) in &cols {
        head += &format!(
            " {n} max [Pa] | {n} median peak [Pa] | {n} median suction [Pa] | {n} pre-impact [Pa] |"
        );
        rule += " --- | --- | --- | --- |";
    }
    println!("{head}\n{rule}");
    for k in 0..first.1.points.len() {
        let mut row = format!("| {} | {:.2} |", k + 1, first.1.points[k][0]);
        for (_, p, kc) in &cols {
            let pk = peaks(p, k, period, from);
            let pre = kc
                .as_ref()
                .map_or(f64::NAN, |c| pre_impact(p, c, k, period, from));
            row += &format!(
                " {:.0} | {:.0} | {:.0} | {:.0} |",
                pk.max, pk.median, pk.min_median, pre
            );
        }
        println!("{row}");
    }
    println!(
        "(waves of T = {period} s from t = {from} s: {})",
        peaks(&first.1, 0, period, from).waves
    );
    Ok(())
}
