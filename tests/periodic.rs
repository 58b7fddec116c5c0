//! Periodic boundaries (numerics.md A13) on the CPU: a layer of water that crosses the faces
//! again and again, the start-up of Poiseuille flow against Morris et al.'s series, and the
//! periodic keys a case cannot have (the restart bit for bit: tests/output_files.rs).

use sphyrna::case::{self, Overrides};
use sphyrna::post::{PartData, part_files};
use sphyrna::run::{RunOptions, run};
use sphyrna::validation::poiseuille::{Channel, profile};
use std::path::{Path, PathBuf};

fn case_path(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(name)
}

fn out_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("sphyrna-periodic-{}-{name}", std::process::id()))
}

fn opts(case: &str, out: &Path, tmax: f64, tout: f64, restart: bool) -> RunOptions {
    RunOptions {
        device: sphyrna::run::Device::Cpu,
        case: case_path(case),
        out: out.to_path_buf(),
        overrides: Overrides {
            tmax: Some(tmax),
            tout: Some(tout),
            ..Default::default()
        },
        restart,
        progress: false,
        quiet: true,
        run_name: None,
    }
}

/// The channel after 0.3 s (about 0.75 of a period travelled): no particle lost, every fluid
/// particle inside the period [-0.005, 0.395) m, and the flow the same on both halves of the
/// period (a face that did not pass the neighbours across would brake or pile up the water
/// next to it).
#[test]
fn a_layer_crossing_the_faces_keeps_its_particles_and_stays_uniform() {
    let out = out_dir("channel");
    run(&opts("PeriodicChannel2D_Def.xml", &out, 0.3, 0.1, false)).unwrap();
    let files = part_files(&out).unwrap();
    let d = PartData::read(files.last().unwrap()).unwrap();
    assert!((d.time - 0.3).abs() < 1e-3, "{}", d.time);
    let first_fluid = d.id_limits[2];
    let fluid: Vec<usize> = (0..d.snap.idp.len())
        .filter(|&i| u64::from(d.snap.idp[i]) >= first_fluid)
        .collect();
    assert_eq!(fluid.len(), 400);
    let (mut sum, mut n) = ([0.0f64; 2], [0usize; 2]);
    for &i in &fluid {
        let x = d.snap.pos[i][0];
        assert!((-0.005..0.395).contains(&x), "x = {x}");
        let half = (x >= 0.195) as usize;
        sum[half] += d.snap.vel[i][0] as f64;
        n[half] += 1;
    }
    let v = [sum[0] / n[0] as f64, sum[1] / n[1] as f64];
    assert!((0.8..1.0).contains(&v[0]), "mean vx {v:?}");
    assert!((v[0] - v[1]).abs() < 0.01 * v[0], "halves {v:?}");
    let log = std::fs::read_to_string(out.join("Run.out")).unwrap();
    assert!(log.contains("Periodic boundaries"), "{log}");
    std::fs::remove_dir_all(&out).ok();
}

/// Start-up of plane Poiseuille flow, 20 particles across the gap (validation.md §3), laminar
/// and laminar+SPS: within
/// 2 % of the series' steady maximum at t = 0.0225 s, and at steady state within 14 %: DBC's
/// no-slip lies 0.66 dp beyond the fluid's edge instead of dp/2 (BENCHMARKS.md, "Periodic
/// boundaries"). The profile is symmetric about mid-gap to 1e-3 of the maximum.
#[test]
fn poiseuille_start_up_follows_the_series() {
    let out = out_dir("poiseuille");
    run(&opts("Poiseuille2D_Def.xml", &out, 1.0125, 0.0225, false)).unwrap();
    let ch = Channel {
        lid: 0.0,
        z0: 0.0,
        gap: 1e-3,
        force: 2e-4,
        nu: 1e-6,
    };
    let files = part_files(&out).unwrap();
    let early = profile(&files[1], &ch, 5e-5).unwrap();
    let steady = profile(files.last().unwrap(), &ch, 5e-5).unwrap();
    assert!(early.rms < 0.02, "t {}: rms {}", early.time, early.rms);
    assert!(steady.rms < 0.14, "t {}: rms {}", steady.time, steady.rms);
    let l = &steady.layers;
    assert_eq!(l.len(), 20);
    let vmax = 2.5e-5;
    for k in 0..10 {
        let (a, b) = (l[k].1, l[19 - k].1);
        assert!(
            (a - b).abs() < 1e-3 * vmax,
            "layers {k}: {a} {}: {b}",
            19 - k
        );
    }
    // Laminar+SPS: at Re = 0.025 the eddy viscosity (C_s Delta)^2 |S| is 1e-6 of nu, and the
    // profile at t = 0.1125 s is the laminar one to 1e-4 of the maximum.
    let src = std::fs::read_to_string(case_path("Poiseuille2D_Def.xml"))
        .unwrap()
        .replace(
            r#"key="ViscoTreatment" value="3""#,
            r#"key="ViscoTreatment" value="2""#,
        );
    let sps_out = out_dir("poiseuille-sps");
    std::fs::create_dir_all(&sps_out).unwrap();
    let def = sps_out.join("PoiseuilleSps_Def.xml");
    std::fs::write(&def, src).unwrap();
    let mut o = opts(
        "Poiseuille2D_Def.xml",
        &sps_out.join("run"),
        0.1125,
        0.0225,
        false,
    );
    o.case = def;
    run(&o).unwrap();
    let laminar = profile(&files[5], &ch, 5e-5).unwrap();
    let last = part_files(&sps_out.join("run")).unwrap();
    let sps = profile(last.last().unwrap(), &ch, 5e-5).unwrap();
    assert!(
        (laminar.time - sps.time).abs() < 1e-9,
        "{} {}",
        laminar.time,
        sps.time
    );
    for (a, b) in laminar.layers.iter().zip(&sps.layers) {
        assert!((a.1 - b.1).abs() < 1e-4 * vmax, "laminar {a:?} SPS {b:?}");
    }
    let log = std::fs::read_to_string(sps_out.join("run/Run.out")).unwrap();
    assert!(log.contains("SPS turbulence"), "{log}");
    std::fs::remove_dir_all(&out).ok();
    std::fs::remove_dir_all(&sps_out).ok();
}

/// mDBC2's no-slip walls (SlipMode 2) put the no-slip at the gap's edge: the steady profile
/// of Poiseuille2D_mDBC within 1.5 % RMS of the series (DBC's 13 %), symmetric about
/// mid-gap; free slip (SlipMode 3) lets the same channel slide, its slowest layer near the
/// wall at least half the fastest by t = 0.1125 s (the no-slip one a fifth).
#[test]
fn mdbc2_no_slip_walls_give_the_poiseuille_profile() {
    let ch = Channel {
        lid: 0.0,
        z0: 0.0,
        gap: 1e-3,
        force: 2e-4,
        nu: 1e-6,
    };
    let out = out_dir("poiseuille-noslip");
    run(&opts(
        "Poiseuille2D_mDBC_Def.xml",
        &out,
        1.0125,
        0.1125,
        false,
    ))
    .unwrap();
    let files = part_files(&out).unwrap();
    let steady = profile(files.last().unwrap(), &ch, 5e-5).unwrap();
    assert!(steady.rms < 0.015, "t {}: rms {}", steady.time, steady.rms);
    let l = &steady.layers;
    assert_eq!(l.len(), 20);
    for k in 0..10 {
        assert!((l[k].1 - l[19 - k].1).abs() < 1e-3 * 2.5e-5, "{k}");
    }
    let noslip = profile(&files[1], &ch, 5e-5).unwrap();
    let ratio = |p: &sphyrna::validation::poiseuille::Profile| {
        let v: Vec<f64> = p.layers.iter().map(|l| l.1).collect();
        v[0] / v.iter().copied().fold(0.0, f64::max)
    };
    assert!(ratio(&noslip) < 0.2, "no-slip: {}", ratio(&noslip));
    let log = std::fs::read_to_string(out.join("Run.out")).unwrap();
    assert!(log.contains("mDBC2") && log.contains("SlipMode=2"), "{log}");
    let src = std::fs::read_to_string(case_path("Poiseuille2D_mDBC_Def.xml"))
        .unwrap()
        .replace(r#"key="SlipMode" value="2""#, r#"key="SlipMode" value="3""#);
    let free_out = out_dir("poiseuille-freeslip");
    std::fs::create_dir_all(&free_out).unwrap();
    let def = free_out.join("PoiseuilleFree_Def.xml");
    std::fs::write(&def, src).unwrap();
    let mut o = opts(
        "Poiseuille2D_mDBC_Def.xml",
        &free_out.join("run"),
        0.1125,
        0.1125,
        false,
    );
    o.case = def;
    run(&o).unwrap();
    let free = profile(
        part_files(&free_out.join("run")).unwrap().last().unwrap(),
        &ch,
        5e-5,
    )
    .unwrap();
    assert!(
        (free.time - noslip.time).abs() < 1e-3,
        "{} {}",
        free.time,
        noslip.time
    );
    assert!(ratio(&free) > 0.5, "free slip: {}", ratio(&free));
    std::fs::remove_dir_all(&out).ok();
    std::fs::remove_dir_all(&free_out).ok();
}

/// A moving no-slip wall (mDBC2 on a moving body): Couette2D_mDBC's lid, set moving at v0 =
/// 2.5e-5 m/s at t = 0, drives the channel's start-up within 1 % RMS of v0 of the series at
/// every Part from 0.1125 s, within 0.1 % at 0.5625 s (0.005 % with the ghost node's
/// first-order velocity, 0.45 % with DualSPHysics's Shepard velocity; DBC's moving lid 1.6 %);
/// the layers next to the lid move at about v0, those next to the fixed wall at about 0.
#[test]
fn a_moving_no_slip_wall_gives_the_couette_profile() {
    let v0 = 2.5e-5;
    let ch = Channel {
        lid: v0,
        z0: 0.0,
        gap: 1e-3,
        force: 0.0,
        nu: 1e-6,
    };
    let out = out_dir("couette-noslip");
    run(&opts("Couette2D_mDBC_Def.xml", &out, 0.5625, 0.1125, false)).unwrap();
    let files = part_files(&out).unwrap();
    assert_eq!(files.len(), 6);
    for f in &files[1..] {
        let p = profile(f, &ch, 5e-5).unwrap();
        assert!(p.rms < 0.01, "t {}: rms {}", p.time, p.rms);
    }
    let last = profile(files.last().unwrap(), &ch, 5e-5).unwrap();
    assert!(last.rms < 1e-3, "t {}: rms {}", last.time, last.rms);
    let l = &last.layers;
    assert_eq!(l.len(), 20);
    assert!(
        l[0].1.abs() < 0.05 * v0 && (l[19].1 - v0).abs() < 0.05 * v0,
        "{l:?}"
    );
    let log = std::fs::read_to_string(out.join("Run.out")).unwrap();
    assert!(log.contains("mDBC2"), "{log}");
    std::fs::remove_dir_all(&out).ok();
}

/// The channel with its periodic key's line replaced by `line`, loaded: its error.
fn channel_error(name: &str, line: &str) -> String {
    channel_error_with(name, line, |s| s.to_string())
}

/// As `channel_error`, the definition first edited by `edit`.
fn channel_error_with(name: &str, line: &str, edit: impl Fn(&str) -> String) -> String {
    let src = edit(&std::fs::read_to_string(case_path("PeriodicChannel2D_Def.xml")).unwrap());
    let key = r#"<parameter key="XPeriodicIncZ" value="0""#;
    let at = src.find(key).unwrap();
    let end = at + src[at..].find("/>").unwrap() + 2;
    let text = format!("{}{line}{}", &src[..at], &src[end..]);
    let dir = out_dir(name);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("Channel_Def.xml");
    std::fs::write(&path, text).unwrap();
    let e = case::load(&path, &Overrides::default())
        .unwrap_err()
        .to_string();
    std::fs::remove_dir_all(&dir).ok();
    e
}

#[test]
fn periodic_keys_a_case_cannot_have_are_refused_by_name() {
    let e = channel_error("y2d", r#"<parameter key="YPeriodicIncZ" value="0" />"#);
    assert!(
        e.contains("line") && e.contains("in y") && e.contains("2-D"),
        "{e}"
    );
    // Boxes of two columns: a period of 0.02 m, less than twice the support 2h = 0.028 m.
    let e = channel_error_with(
        "short",
        r#"<parameter key="XPeriodicIncZ" value="0" />"#,
        |s| s.replace(r##"x="#0.4-Dp/2""##, r##"x="#0.02-Dp/2""##),
    );
    assert!(
        e.contains("along x") && e.contains("twice the kernel support"),
        "{e}"
    );
    let e = channel_error("unknown", r#"<parameter key="XPeriodicIncW" value="0" />"#);
    assert!(
        e.contains("XPeriodicIncW") && e.contains("not a periodic key"),
        "{e}"
    );
}

/// The plane keys override the axis keys before them, and their offsets, as DualSPHysics
/// reads them; the period is the particles' extent plus dp.
#[test]
fn the_period_spans_the_particles_and_a_spacing() {
    let c = case::load(
        &case_path("PeriodicChannel2D_Def.xml"),
        &Overrides::default(),
    )
    .unwrap();
    let per = c.periodic().unwrap().expect("periodic");
    assert_eq!(per.axes, [true, false, false]);
    assert!((per.length(0) - 0.4).abs() < 1e-9, "{}", per.length(0));
    assert!((per.lo[0] + 0.005).abs() < 1e-9 && (per.hi[0] - 0.395).abs() < 1e-9);
    assert_eq!(per.inc[0][2], 0.0);
    assert!((per.band - 2.0 * c.constants.h).abs() < 1e-12);
}
