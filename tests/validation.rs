//! Physics validation at test-budget resolution (validation.md §1, §2.3), and mDBC's wall
//! pressure (numerics.md A11.2).

use sphyrna::case::{self, Overrides};
use sphyrna::run::{RunOptions, run};
use sphyrna::validation::hydrostatic::{WallSelection, wall_pressure};
use sphyrna::validation::{front_rms, front_series, read_front_reference};
use std::path::{Path, PathBuf};

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn out_dir(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("sphyrna-val-{}-{name}", std::process::id()))
}

fn run_case(file: &str, out: &Path, dp: f64, tmax: f64) {
    run_def(&root().join("cases").join(file), out, dp, tmax)
}

fn run_def(def: &Path, out: &Path, dp: f64, tmax: f64) {
    run(&RunOptions {
        device: sphyrna::run::Device::Cpu,
        case: def.to_path_buf(),
        out: out.to_path_buf(),
        overrides: Overrides {
            dp: Some(dp),
            tmax: Some(tmax),
            tout: None,
            step: None,
            ..Default::default()
        },
        restart: false,
        progress: false,
        quiet: true,
        run_name: None,
    })
    .unwrap();
}

/// Hydrostatic pressure within 2 % of rho0 g (H - z) after settling, probes 1.5 h above the
/// bottom wall (the DBC gap) and 2 h below the surface (validation.md §1).
#[test]
fn still_tank_is_hydrostatic() {
    let out = out_dir("still");
    run_case("StillTank2D_Def.xml", &out, 0.02, 3.0);
    let e = sphyrna::bench::still_tank_error(&out).unwrap();
    assert!(e < 0.02, "hydrostatic L2 error {e}");
    // Nothing leaks through the walls.
    let last = sphyrna::post::part_files(&out).unwrap().pop().unwrap();
    let pd = sphyrna::post::PartData::read(&last).unwrap();
    assert_eq!(pd.snap.idp.len(), 1346);
    std::fs::remove_dir_all(&out).ok();
}

/// Surge front of the 2-D dam break within 15 % RMS of Koshizuka & Oka up to t = 0.7 s at
/// dp = 0.02 m (validation.md §2.3), with DBC, with mDBC (cases/DamBreak2D_mDBC_Def.xml) and
/// with shifting.
#[test]
fn dam_break_front_follows_koshizuka_oka() {
    let reference = read_front_reference(
        &root().join("cases/data/koshizuka_oka_1996_dualsphysics_dimensional.csv"),
    )
    .unwrap();
    let mut fronts = Vec::new();
    for case in ["DamBreak2D_Def.xml", "DamBreak2D_mDBC_Def.xml"] {
        let out = out_dir(case);
        run_case(case, &out, 0.02, 0.72);
        let sim = front_series(&out, 0.1).unwrap();
        let rms = front_rms(&sim, &reference, 0.7);
        eprintln!("{case}: front RMS {rms}");
        assert!(rms < 0.15, "{case}: front RMS {rms}");
        // The front starts at the column (x = 1 m) and has not run past the wall.
        assert!((sim[0].1 - 1.0).abs() < 1e-6);
        assert!(sim.iter().all(|&(_, x)| x <= 4.0 + 1e-6));
        fronts.push(rms);
        std::fs::remove_dir_all(&out).ok();
    }
    // mDBC is no worse than DBC on the front (within 10 % of DBC's error).
    assert!(
        fronts[1] < 1.1 * fronts[0],
        "mDBC {} against DBC {}",
        fronts[1],
        fronts[0]
    );
    // Shifting (Shifting=3, ShiftTFS=1.5 as DualSPHysics recommends in 2-D) keeps the front.
    let dir = out_dir("shifting-def");
    std::fs::create_dir_all(&dir).unwrap();
    let def = dir.join("DamBreak2DShifting_Def.xml");
    let src = std::fs::read_to_string(root().join("cases/DamBreak2D_Def.xml"))
        .unwrap()
        .replace(
            r#"<parameter key="Shifting" value="0""#,
            r#"<parameter key="ShiftTFS" value="1.5" /><parameter key="Shifting" value="3""#,
        );
    assert!(src.contains(r#"key="Shifting" value="3""#));
    std::fs::write(&def, src).unwrap();
    let out = out_dir("shifting");
    run_def(&def, &out, 0.02, 0.72);
    let rms = front_rms(&front_series(&out, 0.1).unwrap(), &reference, 0.7);
    let log = std::fs::read_to_string(out.join("Run.out")).unwrap();
    assert!(log.contains("Shifting: Lind"), "{log}");
    assert!(
        rms < 1.1 * fronts[0],
        "shifting {rms} against DBC {}",
        fronts[0]
    );
    std::fs::remove_dir_all(&out).ok();
    std::fs::remove_dir_all(&dir).ok();
}

/// cases/StillTank2D_Def.xml with three wall layers, its geometry for normals half a spacing
/// inside the first (the tank's walls turned towards the water) and `Boundary` = `boundary`.
fn still_tank_def(dir: &Path, boundary: u32) -> PathBuf {
    let src = std::fs::read_to_string(root().join("cases/StillTank2D_Def.xml")).unwrap();
    let walls = r#"<boxfill>bottom | left | right | front | back</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="1" y="0" z="0.7" />"#;
    assert!(src.contains(walls));
    let text = src
        .replace(
            walls,
            r#"<boxfill>bottom | left | right</boxfill>
                        <point x="0" y="0" z="0" />
                        <size x="1" y="0" z="0.7" />
                        <layers vdp="0,1,2" />"#,
        )
        .replace(
            "<mainlist>",
            r##"<list name="ForNormals">
                    <setactive drawpoints="0" drawshapes="1" />
                    <setshapemode>actual | bound</setshapemode>
                    <setmkbound mk="0" />
                    <setnormalinvert invert="true" />
                    <drawbox><boxfill>bottom | left | right</boxfill>
                        <point x="#Dp/2" y="-1" z="#Dp/2" /><size x="#1-Dp" y="2" z="0.7" /></drawbox>
                    <shapeout file="hdp" />
                    <resetdraw />
                </list>
                <mainlist>
                    <runlist name="ForNormals" />"##,
        )
        .replace(
            "</geometry>",
            r#"</geometry>
        <normals><distanceh value="2.0" /><geometryfile file="[CaseName]_hdp_Actual.vtk" /></normals>"#,
        )
        .replacen(
            "<parameters>",
            &format!(r#"<parameters><parameter key="Boundary" value="{boundary}" />"#),
            1,
        );
    std::fs::create_dir_all(dir).unwrap();
    let name = if boundary == 2 { "TankM" } else { "TankD" };
    let p = dir.join(format!("{name}_Def.xml"));
    std::fs::write(&p, text).unwrap();
    p
}

/// After 1 s of still water the first wall layer's pressure under mDBC is rho0 g (H - z) to
/// 2 % RMS on the bed and side walls (at least 0.1 m deep), and DBC's, on the same particles,
/// is several times further off; both runs keep every particle.
#[test]
fn mdbc_wall_pressure_is_hydrostatic() {
    let dir = out_dir("mdbc-tank");
    let mut rms = Vec::new();
    for boundary in [2, 1] {
        let def = still_tank_def(&dir, boundary);
        let out = dir.join(format!("out{boundary}"));
        run_def(&def, &out, 0.02, 1.0);
        let stem = def
            .file_stem()
            .unwrap()
            .to_str()
            .unwrap()
            .trim_end_matches("_Def");
        // Read back as the solver wrote it (OUTDIR/Name), normals included.
        let mut ov = Overrides::default();
        ov.params.dbc = true;
        let c = case::load(&out.join(stem), &ov).unwrap();
        let log = std::fs::read_to_string(out.join("Run.out")).unwrap();
        assert_eq!(log.contains("Boundary: mDBC"), boundary == 2, "{log}");
        if boundary == 2 {
            // The definition loaded directly computes the same normals as the run's GenCase.
            let ov = Overrides {
                dp: Some(0.02),
                ..Default::default()
            };
            let direct = case::load(&def, &ov).unwrap();
            assert_eq!(direct.bound_normals, c.bound_normals);
        }
        let last = sphyrna::post::part_files(&out).unwrap().pop().unwrap();
        let sel = WallSelection {
            x: (-1.0, 2.0),
            z: (-1.0, 1.0),
            level: None,
            min_depth: 0.1,
        };
        let w = wall_pressure(&c, &last, &sel).unwrap();
        eprintln!("Boundary={boundary}: {w:?}");
        assert!(w.n > 40, "{w:?}");
        let pd = sphyrna::post::PartData::read(&last).unwrap();
        assert_eq!(pd.snap.idp.len(), c.np());
        rms.push(w.rms);
    }
    assert!(rms[0] < 0.02, "mDBC RMS error {}", rms[0]);
    assert!(
        rms[1] > 3.0 * rms[0],
        "DBC {} against mDBC {}",
        rms[1],
        rms[0]
    );
    std::fs::remove_dir_all(&dir).ok();
}
