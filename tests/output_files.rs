//! The output folder of a run (formats.md §2-3, §6): file set, item layout, restart, probes.

use sphyrna::case::Overrides;
use sphyrna::output::bi4::{Array, Value, decode_file};
use sphyrna::run::{RunOptions, run};
use std::path::{Path, PathBuf};

fn opts(out: &Path, tmax: f64, restart: bool) -> RunOptions {
    RunOptions {
        device: sphyrna::run::Device::Cpu,
        case: Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/DamBreak2D_Def.xml"),
        out: out.to_path_buf(),
        overrides: Overrides {
            dp: Some(0.05),
            tmax: Some(tmax),
            tout: Some(0.01),
            step: None,
            ..Default::default()
        },
        restart,
        progress: false,
        quiet: true,
        run_name: None,
    }
}

/// Runs the binary on the dam break at dp = 0.05 into `out` with extra options.
fn run_binary(out: &Path, extra: &[&str]) {
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/DamBreak2D_Def.xml");
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_sphyrna"))
        .args([
            "run",
            case.to_str().unwrap(),
            out.to_str().unwrap(),
            "-q",
            "--dp",
            "0.05",
        ])
        .args(extra)
        .status()
        .unwrap();
    assert!(st.success(), "sphyrna run {extra:?} failed");
}

fn out_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("sphyrna-out-{}-{name}", std::process::id()))
}

#[test]
fn run_writes_dualsphysics_files() {
    let out = out_dir("files");
    run(&opts(&out, 0.05, false)).unwrap();
    let data = out.join("data");
    for k in 0..=5 {
        assert!(
            data.join(format!("Part_{k:04}.bi4")).exists(),
            "Part_{k:04}"
        );
    }
    assert!(!data.join("Part_0006.bi4").exists());
    for f in ["Part_Head.ibi4", "PartInfo.ibi4", "PartOut_000.obi4"] {
        assert!(data.join(f).exists(), "{f}");
    }
    assert!(out.join("DamBreak2D.xml").exists() && out.join("DamBreak2D.bi4").exists());
    for e in std::fs::read_dir(&data).unwrap() {
        let n = e.unwrap().file_name().into_string().unwrap();
        assert!(!n.ends_with(".tmp"), "left a temporary file {n}");
    }

    // Part file: root values in DualSPHysics's order and types, one PART item, arrays.
    let items = decode_file(&data.join("Part_0003.bi4"), "JPartDataBi4").unwrap();
    let root = &items[0];
    let names: Vec<&str> = root.values.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(
        names,
        [
            "Piece",
            "Npiece",
            "RunCode",
            "Date",
            "AppName",
            "CaseName",
            "Data2d",
            "Data2dPosY",
            "MapPosMin",
            "MapPosMax",
            "PeriMode",
            "PeriXinc",
            "PeriYinc",
            "PeriZinc",
            "AxisDiv",
            "CaseNp",
            "CaseNfixed",
            "CaseNmoving",
            "CaseNfloat",
            "CaseNfluid",
            "CasePosMin",
            "CasePosMax",
            "NpDynamic",
            "ReuseIds",
            "Dp",
            "H",
            "B",
            "Rhop0",
            "Gamma",
            "MassBound",
            "MassFluid",
            "Symmetry",
            "Splitting"
        ]
    );
    assert_eq!(root.value("RunCode"), Some(&Value::Text("00000000".into())));
    assert_eq!(root.value("Date"), Some(&Value::Text("???".into())));
    assert_eq!(root.value("Data2d"), Some(&Value::Bool(true)));
    assert_eq!(root.items.len(), 1);
    let part = &root.items[0];
    assert_eq!(part.name, "PART_0003");
    assert_eq!(part.get_u32("Cpart").unwrap(), 3);
    let t = part.get_f64("TimeStep").unwrap();
    assert!((0.03..0.031).contains(&t), "{t}");
    let np = part.get_u32("Npok").unwrap() as usize;
    let arrays: Vec<&str> = part.arrays.iter().map(|(n, _, _)| n.as_str()).collect();
    assert_eq!(arrays, ["Idp", "Pos", "Vel", "Rhop"]);
    assert!(matches!(part.get_array("Pos"), Some(Array::Float3(v)) if v.len() == np));
    // Boundary particles first; every id once.
    if let Some(Array::Uint(ids)) = part.get_array("Idp") {
        let nb = root.get_u64("CaseNfixed").unwrap() as u32;
        let first_fluid = ids.iter().position(|&i| i >= nb).unwrap();
        assert!(ids[first_fluid..].iter().all(|&i| i >= nb));
        let mut s = ids.clone();
        s.sort();
        s.dedup();
        assert_eq!(s.len(), np);
    }

    // PartInfo: root + one hidden PART item per PART, no arrays.
    let info = decode_file(&data.join("PartInfo.ibi4"), "JPartDataBi4_Info").unwrap();
    assert_eq!(info.len(), 1 + 6);
    assert!(info[1..].iter().all(|i| i.hide && i.arrays.is_empty()));
    assert_ne!(
        info[0].value("RunCode"),
        Some(&Value::Text("00000000".into()))
    );

    // Part_Head with the mk blocks.
    let head = decode_file(&data.join("Part_Head.ibi4"), "JPartDataHead").unwrap();
    let mk = head[0].items.iter().find(|i| i.name == "MkBlocks").unwrap();
    assert_eq!(mk.get_u32("Count").unwrap(), 2);
    assert_eq!(
        mk.items[0].value("Type"),
        Some(&Value::Text("Fixed".into()))
    );
    assert_eq!(mk.items[1].get_u32("Mk").unwrap(), 1);

    let out_items = decode_file(&data.join("PartOut_000.obi4"), "JPartOutBi4").unwrap();
    assert_eq!(out_items[0].name, "JPartOutBi4");

    // Run.csv: header and one data line; Run.out names the formulation.
    let csv = std::fs::read_to_string(out.join("Run.csv")).unwrap();
    let lines: Vec<&str> = csv.lines().collect();
    assert_eq!(lines.len(), 2);
    assert!(lines[0].starts_with("#RunName;Rcode-VersionInfo;DateTime;Np;"));
    assert!(lines[1].starts_with("DamBreak2D;"));
    let log = std::fs::read_to_string(out.join("Run.out")).unwrap();
    assert!(log.contains("Wendland") && log.contains("Fourtakas") && log.contains("Verlet"));
    std::fs::remove_dir_all(&out).ok();
}

#[test]
fn restart_continues_from_the_last_part() {
    let a = out_dir("restart");
    let b = out_dir("straight");
    run(&opts(&a, 0.04, false)).unwrap();
    run(&opts(&a, 0.08, true)).unwrap();
    run(&opts(&b, 0.08, false)).unwrap();
    let info = decode_file(&a.join("data/PartInfo.ibi4"), "JPartDataBi4_Info").unwrap();
    assert_eq!(info.len(), 1 + 9, "PARTs 0..8 in PartInfo");
    let head = decode_file(&a.join("data/Part_Head.ibi4"), "JPartDataHead").unwrap();
    assert_eq!(head[0].get_u32("FirstPart").unwrap(), 4);
    // The restart file beside Part_0004 (output::restart) keeps what the Part file does not:
    // the run continues bit for bit.
    let log = std::fs::read_to_string(a.join("Run.out")).unwrap();
    assert!(log.contains("PartRestart_0004.bi4: bit for bit"), "{log}");
    for k in 4..=8 {
        let f = format!("data/Part_{k:04}.bi4");
        assert!(
            std::fs::read(a.join(&f)).unwrap() == std::fs::read(b.join(&f)).unwrap(),
            "{f} differs from the straight run's"
        );
    }
    // Only the newest restart file is kept.
    assert!(a.join("data/PartRestart_0008.bi4").exists());
    assert!(!a.join("data/PartRestart_0004.bi4").exists());
    // Without it, the run continues from the Part file alone and says so.
    std::fs::remove_file(a.join("data/PartRestart_0008.bi4")).unwrap();
    run(&opts(&a, 0.09, true)).unwrap();
    let log = std::fs::read_to_string(a.join("Run.out")).unwrap();
    assert!(
        log.contains("Part_0008.bi4 alone: not bit for bit"),
        "{log}"
    );
    // A last Part whose time is not a time (NaN), or past TimeMax, is refused by name.
    let part = a.join("data/Part_0009.bi4");
    for bad in [f64::NAN, 1e300] {
        let mut items = decode_file(&part, "JPartDataBi4").unwrap();
        let p = items[0]
            .items
            .iter_mut()
            .find(|i| i.name.starts_with("PART_"))
            .unwrap();
        for (name, v) in p.values.iter_mut() {
            if name == "TimeStep" {
                *v = Value::Double(bad);
            }
        }
        std::fs::write(&part, sphyrna::output::bi4::encode_file(&items[0])).unwrap();
        let e = run(&opts(&a, 0.1, true)).unwrap_err().to_string();
        let why = if bad.is_nan() {
            "TimeStep = NaN"
        } else {
            "past TimeMax"
        };
        assert!(e.contains("Part_0009.bi4") && e.contains(why), "{bad}: {e}");
    }
    std::fs::remove_dir_all(&a).ok();
    std::fs::remove_dir_all(&b).ok();
}

/// An mDBC run (cases/DamBreak2D_mDBC_Def.xml) resumed from a PART continues bit for bit:
/// the boundary's densities come from the fluid's state each step, the normals from the case.
#[test]
fn mdbc_restart_continues_bit_for_bit() {
    let a = out_dir("mdbc-restart");
    let b = out_dir("mdbc-straight");
    let mdbc = |out: &Path, tmax: f64, restart: bool| RunOptions {
        case: Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/DamBreak2D_mDBC_Def.xml"),
        ..opts(out, tmax, restart)
    };
    run(&mdbc(&a, 0.04, false)).unwrap();
    run(&mdbc(&a, 0.08, true)).unwrap();
    run(&mdbc(&b, 0.08, false)).unwrap();
    let log = std::fs::read_to_string(a.join("Run.out")).unwrap();
    assert!(
        log.contains("Boundary: mDBC") && log.contains("bit for bit"),
        "{log}"
    );
    assert_same_parts(&a, &b, 4..=8);
    std::fs::remove_dir_all(&a).ok();
    std::fs::remove_dir_all(&b).ok();
}

/// Part files `parts` of runs `a` and `b` are byte for byte the same.
fn assert_same_parts(a: &Path, b: &Path, parts: std::ops::RangeInclusive<u32>) {
    for k in parts {
        let f = format!("data/Part_{k:04}.bi4");
        assert!(
            std::fs::read(a.join(&f)).unwrap() == std::fs::read(b.join(&f)).unwrap(),
            "{f} differs from the straight run's"
        );
    }
}

/// A periodic run resumed from a PART continues bit for bit: the copies are rebuilt from
/// the Part file's particles, and each cell's particles and copies are ordered by id, as in
/// the run not stopped. With laminar+SPS viscosity (ViscoTreatment=2), whose stresses the
/// restart file keeps.
#[test]
fn a_periodic_sps_restart_continues_bit_for_bit() {
    let a = out_dir("periodic-restart");
    let b = out_dir("periodic-straight");
    let src = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/PeriodicChannel2D_Def.xml"),
    )
    .unwrap()
    .replace(
        r#"key="ViscoTreatment" value="1""#,
        r#"key="ViscoTreatment" value="2""#,
    )
    .replace(r#"key="Visco" value="0.01""#, r#"key="Visco" value="1e-6""#);
    let dir = out_dir("periodic-sps");
    std::fs::create_dir_all(&dir).unwrap();
    let def = dir.join("PeriodicChannelSps_Def.xml");
    std::fs::write(&def, src).unwrap();
    let channel = |out: &Path, tmax: f64, restart: bool| RunOptions {
        case: def.clone(),
        overrides: Overrides {
            tmax: Some(tmax),
            tout: Some(0.02),
            ..Default::default()
        },
        ..opts(out, tmax, restart)
    };
    run(&channel(&a, 0.1, false)).unwrap();
    run(&channel(&a, 0.2, true)).unwrap();
    run(&channel(&b, 0.2, false)).unwrap();
    let log = std::fs::read_to_string(a.join("Run.out")).unwrap();
    assert!(
        log.contains("Periodic boundaries") && log.contains("bit for bit"),
        "{log}"
    );
    assert!(log.contains("SPS turbulence"), "{log}");
    assert_same_parts(&a, &b, 5..=10);
    std::fs::remove_dir_all(&a).ok();
    std::fs::remove_dir_all(&b).ok();
    std::fs::remove_dir_all(&dir).ok();
}

/// A run killed while appending to `PartInfo.ibi4` leaves its last record torn: `--restart`
/// cuts it back to its last whole record, says so in `Run.out`, and continues a file every
/// record of which reads (PARTs 0 to 3 and 5 to 8: the torn PART 4's record is gone).
#[test]
fn restart_cuts_a_torn_list_file_back() {
    let a = out_dir("torn");
    run(&opts(&a, 0.04, false)).unwrap();
    let info = a.join("data/PartInfo.ibi4");
    let bytes = std::fs::read(&info).unwrap();
    std::fs::write(&info, &bytes[..bytes.len() - 7]).unwrap();
    run(&opts(&a, 0.08, true)).unwrap();
    let log = std::fs::read_to_string(a.join("Run.out")).unwrap();
    assert!(
        log.contains("PartInfo.ibi4: its last record was torn"),
        "{log}"
    );
    let items = decode_file(&info, "JPartDataBi4_Info").unwrap();
    assert_eq!(items.len(), 1 + 8);
    std::fs::remove_dir_all(&a).ok();
}

/// Part files are written on a thread of their own (src/output/queue.rs): a file that cannot
/// be written ends the run with an error naming it, and the files before it are whole.
#[test]
fn a_part_file_that_cannot_be_written_ends_the_run_with_its_name() {
    let a = out_dir("unwritable");
    // A directory where the writer puts Part_0002's temporary file.
    std::fs::create_dir_all(a.join("data/Part_0002.bi4.tmp")).unwrap();
    let e = run(&opts(&a, 0.05, false)).unwrap_err().to_string();
    assert!(e.contains("Part_0002.bi4.tmp"), "{e}");
    for k in 0..2 {
        let p = sphyrna::post::PartData::read(&a.join(format!("data/Part_{k:04}.bi4")));
        assert!(p.is_ok(), "Part_{k:04}: {:?}", p.err());
    }
    assert!(!a.join("data/Part_0002.bi4").exists());
    std::fs::remove_dir_all(&a).ok();
}

#[test]
fn measure_csv_layout() {
    let out = out_dir("measure");
    run(&opts(&out, 0.02, false)).unwrap();
    let pts = out.join("pts.txt");
    // A comment may follow a section's keyword (mdbc/04's elevation.txt: "POINTSLIST #H1").
    std::fs::write(
        &pts,
        "POINTSLIST #H1\n0.5 0 0.2\n0 0 0.2\n1 1 2 # two points\n",
    )
    .unwrap();
    let prefix = out.join("Probe");
    use sphyrna::post::measure::{Var, measure_command};
    measure_command(&out, &pts, &[Var::Press, Var::Vel], &prefix).unwrap();
    let p = std::fs::read_to_string(out.join("Probe_Press.csv")).unwrap();
    let lines: Vec<&str> = p.lines().collect();
    assert_eq!(lines[0], " ;PosX [m]:;0.5;0.5");
    assert_eq!(lines[1], " ;PosY [m]:;0;0");
    assert_eq!(lines[2], " ;PosZ [m]:;0.2;0.4");
    assert_eq!(lines[3], "Part;Time [s];Press_0 [Pa];Press_1 [Pa]");
    assert_eq!(lines.len(), 4 + 3);
    assert!(lines[4].starts_with("0;0;"));
    // Hydrostatic start: p(0.2) = rho0 g (2 - 0.2) within the kernel's smoothing.
    let p0: f64 = lines[4].split(';').nth(2).unwrap().parse().unwrap();
    assert!((p0 - 1000.0 * 9.81 * 1.8).abs() < 0.02 * 17658.0, "{p0}");
    assert!(!p.contains('\r'));
    let v = std::fs::read_to_string(out.join("Probe_Vel.csv")).unwrap();
    let vl: Vec<&str> = v.lines().collect();
    assert_eq!(vl[0], " ;Pos X/Y/Z [m]:;0.5;0;0.2;0.5;0;0.4");
    assert_eq!(
        vl[1],
        "Part;Time [s];Vel_0.x [m/s];Vel_0.y [m/s];Vel_0.z [m/s];Vel_1.x [m/s];Vel_1.y [m/s];Vel_1.z [m/s]"
    );
    std::fs::remove_dir_all(&out).ok();
}

/// Gather-only loops and fixed-order sums: Part files do not depend on the thread count
/// (NoRtimes blanks the run-dependent values, formats.md §2.2).
#[test]
fn results_do_not_depend_on_the_thread_count() {
    let mut parts = Vec::new();
    for threads in ["1", "2"] {
        let out = out_dir(&format!("threads{threads}"));
        run_binary(
            &out,
            &[
                "--cpu",
                "--tmax",
                "0.03",
                "--tout",
                "0.01",
                "--threads",
                threads,
            ],
        );
        parts.push(std::fs::read(out.join("data/Part_0003.bi4")).unwrap());
        std::fs::remove_dir_all(&out).ok();
    }
    assert!(
        parts[0] == parts[1],
        "Part_0003.bi4 differs between 1 and 2 threads"
    );
}

#[test]
fn vtk_conversion() {
    let out = out_dir("vtk");
    run(&opts(&out, 0.01, false)).unwrap();
    let n = sphyrna::post::vtk_command(&out, None).unwrap();
    assert_eq!(n, 2);
    let v = std::fs::read(out.join("vtks/PartVtk_0001.vtk")).unwrap();
    assert!(v.starts_with(b"# vtk DataFile Version 3.0"));
    let text = String::from_utf8_lossy(&v);
    for field in ["POINTS", "Idp", "Vel", "Rhop", "Press", "Type"] {
        assert!(text.contains(field), "{field}");
    }
    std::fs::remove_dir_all(&out).ok();
}

/// With no device option the binary picks the GPU only where a CUDA driver is present.
#[test]
fn backend_is_picked_by_itself() {
    let out = out_dir("auto");
    run_binary(&out, &["--tmax", "0.01"]);
    let log = std::fs::read_to_string(out.join("Run.out")).unwrap();
    let gpu = sphyrna::backend::cuda::BUILT_WITH_CUDA && sphyrna::backend::cuda::driver_present();
    assert!(
        log.contains(if gpu { "Backend: GPU" } else { "Backend: CPU" }),
        "{log}"
    );
    std::fs::remove_dir_all(&out).ok();
}

/// `--symplectic` / `--verlet [STEPS]` (and DualSPHysics's `-symplectic`, `-verlet:STEPS`)
/// override the case's StepAlgorithm; the log names the integrator that ran.
#[test]
fn step_algorithm_is_overridden_from_the_command_line() {
    let step_line = |extra: &[&str]| {
        let out = out_dir(&format!("step{}", extra.join("").replace([':', '-'], "")));
        let mut args = vec!["--cpu", "--tmax", "0.002", "--tout", "0.002"];
        args.extend_from_slice(extra);
        run_binary(&out, &args);
        let log = std::fs::read_to_string(out.join("Run.out")).unwrap();
        std::fs::remove_dir_all(&out).ok();
        log.lines()
            .find(|l| l.starts_with("StepAlgorithm:"))
            .unwrap_or_else(|| panic!("no StepAlgorithm line in {log}"))
            .to_string()
    };
    assert!(step_line(&[]).contains("Verlet"), "the case is Verlet");
    for s in [&["--symplectic"][..], &["-symplectic"]] {
        assert!(step_line(s).contains("Symplectic"), "{s:?}");
    }
    assert!(step_line(&["-verlet:20"]).contains("VerletSteps=20"));
    assert!(step_line(&["--verlet", "7"]).contains("VerletSteps=7"));
    assert!(step_line(&["--verlet"]).contains("VerletSteps=40"));
    let case = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/DamBreak2D_Def.xml");
    let out = out_dir("stepclash");
    let st = std::process::Command::new(env!("CARGO_BIN_EXE_sphyrna"))
        .args(["run", case.to_str().unwrap(), out.to_str().unwrap()])
        .args(["-q", "--symplectic", "--verlet"])
        .output()
        .unwrap();
    assert!(!st.status.success());
    assert!(String::from_utf8_lossy(&st.stderr).contains("cannot be used with"));
}
