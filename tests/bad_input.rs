//! Bad input ends with a non-zero exit and a message naming the file and the fault, never a
//! panic.

use std::path::{Path, PathBuf};
use std::process::Command;

fn sphyrna(args: &[&str]) -> (i32, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_sphyrna"))
        .args(args)
        .output()
        .expect("run sphyrna");
    let stderr = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "sphyrna panicked: {stderr}");
    (out.status.code().unwrap_or(-1), stderr)
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphyrna-bad-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn dam_break() -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/DamBreak2D_Def.xml"))
        .unwrap()
}

fn run_def(dir: &Path, name: &str, text: &str) -> (i32, String) {
    let def = dir.join(name);
    std::fs::write(&def, text).unwrap();
    sphyrna(&[
        "run",
        def.to_str().unwrap(),
        dir.join("out").to_str().unwrap(),
        "-q",
    ])
}

#[test]
fn malformed_xml() {
    let d = tmp("xml");
    let (code, err) = run_def(
        &d,
        "Broken_Def.xml",
        "<case><casedef><constantsdef></casedef>",
    );
    assert_ne!(code, 0);
    assert!(
        err.contains("Broken_Def.xml") && err.contains("malformed XML"),
        "{err}"
    );
}

#[test]
fn unknown_command_and_option() {
    let (code, err) = sphyrna(&["frobnicate"]);
    assert_ne!(code, 0);
    assert!(err.contains("frobnicate"), "{err}");
    let (code, err) = sphyrna(&["run", "a", "b", "--no-such-option"]);
    assert_ne!(code, 0);
    assert!(err.contains("--no-such-option"), "{err}");
}

#[test]
fn missing_files() {
    let d = tmp("missing");
    let (code, err) = sphyrna(&[
        "run",
        "/nonexistent/Nothing_Def.xml",
        d.to_str().unwrap(),
        "-q",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("/nonexistent/Nothing_Def.xml"), "{err}");
    let (code, err) = sphyrna(&["run", "/nonexistent/Case", d.to_str().unwrap(), "-q"]);
    assert_ne!(code, 0);
    assert!(err.contains("/nonexistent/Case.xml"), "{err}");
    let pts = d.join("nopoints.txt");
    let (code, err) = sphyrna(&[
        "measure",
        d.to_str().unwrap(),
        "--points",
        pts.to_str().unwrap(),
    ]);
    assert_ne!(code, 0);
    assert!(
        err.contains("nopoints.txt") || err.contains("data"),
        "{err}"
    );
}

#[test]
fn unsupported_geometry_command_is_named_with_its_line() {
    let d = tmp("geom");
    let text = dam_break().replace(
        "<shapeout file=\"\" />",
        "<drawcylinder radius=\"0.1\"><point x=\"1\" y=\"0\" z=\"1\" /></drawcylinder>",
    );
    let line = text
        .lines()
        .position(|l| l.contains("drawcylinder"))
        .unwrap()
        + 1;
    let (code, err) = run_def(&d, "Cyl_Def.xml", &text);
    assert_ne!(code, 0);
    assert!(
        err.contains("Cyl_Def.xml")
            && err.contains("drawcylinder")
            && err.contains(&format!("line {line}")),
        "{err}"
    );
}

#[test]
fn missing_required_parameter_and_bad_value() {
    let d = tmp("param");
    let text = dam_break().replace(
        "<parameter key=\"Visco\" value=\"0.02\"",
        "<parameter key=\"_Visco\" value=\"0.02\"",
    );
    let (code, err) = run_def(&d, "NoVisco_Def.xml", &text);
    assert_ne!(code, 0);
    assert!(
        err.contains("NoVisco_Def.xml") && err.contains("Visco"),
        "{err}"
    );
    let text = dam_break().replace(
        "key=\"Kernel\" value=\"2\"",
        "key=\"Kernel\" value=\"#2*Foo\"",
    );
    let (code, err) = run_def(&d, "Expr_Def.xml", &text);
    assert_ne!(code, 0);
    assert!(err.contains("Expr_Def.xml") && err.contains("Foo"), "{err}");
}

/// GenCase output with one array retyped or the file cut short.
fn broken_gencase(d: &Path, edit: impl Fn(&mut Vec<u8>)) -> (i32, String) {
    let def = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/DamBreak2D_Def.xml");
    let base = d.join("Gc");
    let (code, err) = sphyrna(&[
        "gencase",
        def.to_str().unwrap(),
        base.to_str().unwrap(),
        "--dp",
        "0.05",
    ]);
    assert_eq!(code, 0, "{err}");
    let bi4 = base.with_extension("bi4");
    let mut bytes = std::fs::read(&bi4).unwrap();
    edit(&mut bytes);
    std::fs::write(&bi4, &bytes).unwrap();
    sphyrna(&[
        "run",
        base.to_str().unwrap(),
        d.join("out").to_str().unwrap(),
        "-q",
    ])
}

#[test]
fn wrong_bi4_type_code() {
    let d = tmp("type");
    let (code, err) = broken_gencase(&d, |b| {
        // The type code of array 'Idp' (uint, 8) follows its name and hide flag.
        let pat = b"\x03\x00\x00\x00Idp";
        let at = b.windows(pat.len()).position(|w| w == pat).unwrap() + pat.len() + 4;
        assert_eq!(b[at], 8);
        b[at] = 7; // int
    });
    assert_ne!(code, 0);
    assert!(err.contains("Gc.bi4") && err.contains("Idp"), "{err}");
}

#[test]
fn truncated_bi4() {
    let d = tmp("trunc");
    let (code, err) = broken_gencase(&d, |b| b.truncate(b.len() - 100));
    assert_ne!(code, 0);
    assert!(err.contains("Gc.bi4") && err.contains("truncated"), "{err}");
}

/// Without a CUDA driver, asking for the GPU is an error message, not a panic (cudarc with
/// dynamic loading panics when libcuda is missing, so the driver is probed first).
#[test]
fn gpu_without_a_driver() {
    if sphyrna::backend::cuda::driver_present() {
        return; // a machine with a GPU runs these for real (scripts/gpu-check.sh)
    }
    let d = tmp("gpu");
    let def = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/DamBreak2D_Def.xml");
    let (code, err) = sphyrna(&[
        "run",
        def.to_str().unwrap(),
        d.join("out").to_str().unwrap(),
        "-q",
        "--gpu",
        "--dp",
        "0.05",
    ]);
    assert_ne!(code, 0);
    assert!(err.contains("CUDA"), "{err}");
    let (code, err) = sphyrna(&["gpu-check", "--cases-dir", "cases"]);
    assert_ne!(code, 0);
    assert!(err.contains("CUDA"), "{err}");
}

/// An unstable step names the first particle with a non-finite quantity.
#[test]
fn unstable_step_names_particle_and_quantity() {
    use sphyrna::backend::{Snapshot, diagnose_unstable};
    let snap = Snapshot {
        idp: vec![7, 8, 9],
        pos: vec![[0.0; 3], [1.0, 0.0, 2.0], [f64::NAN, 0.0, 0.0]],
        vel: vec![[0.0; 3]; 3],
        rho: vec![1000.0, 1000.0, 1000.0],
    };
    let ace = [[0.0; 4], [0.0, 0.0, 0.0, f32::INFINITY], [0.0; 4]];
    let e = diagnose_unstable("dt not finite", 0.25, &snap, &ace).to_string();
    assert!(e.contains("particle id 8 has a non-finite density"), "{e}");
    assert!(e.contains("t=0.250000"), "{e}");
    let ace = [[0.0; 4], [0.0; 4], [0.0; 4]];
    let e = diagnose_unstable("dt not finite", 0.25, &snap, &ace).to_string();
    assert!(e.contains("particle id 9 has a non-finite position"), "{e}");
}
