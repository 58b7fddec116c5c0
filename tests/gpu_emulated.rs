//! The GPU path without a GPU: `sphyrna gpu-check` (CPU against GPU on random pairs and whole
//! runs of six cases, and two GPU runs bit for bit) on the kernel emulator of cuda/emu, a
//! libcuda.so that runs the kernels of cuda/sph.cu compiled for the host
//! (scripts/emu-gpu.sh). The binary's host code, its launch checks against the PTX and the
//! kernels' logic run as on a card; what only a card shows (timing, races between blocks
//! beyond atomics, the PTX compiler) is left to scripts/gpu-check.sh on one.

#[cfg(sphyrna_cuda)]
#[test]
fn gpu_check_passes_on_the_kernel_emulator() {
    use std::path::PathBuf;
    use std::process::Command;
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let emu = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("emu");
    let out = Command::new(root.join("scripts/emu-gpu.sh"))
        .arg(env!("CARGO_BIN_EXE_sphyrna"))
        .arg("gpu-check")
        .arg("--cases-dir")
        .arg(root.join("cases"))
        .env("EMU_DIR", &emu)
        .output()
        .expect("scripts/emu-gpu.sh runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let fails: Vec<&str> = stdout.lines().filter(|l| l.starts_with("FAIL")).collect();
    assert!(
        out.status.success() && fails.is_empty(),
        "gpu-check on the emulator failed ({}):\n{}\n{stderr}",
        out.status,
        fails.join("\n")
    );
    // Every check of gpu-check ran: pair terms, and per case CPU vs GPU and the GPU repeat.
    let passes = stdout.lines().filter(|l| l.starts_with("PASS")).count();
    assert!(passes >= 50, "only {passes} PASS lines:\n{stdout}");
    for case in [
        "DamBreak2D",
        "Spheric2",
        "Droplet2D",
        "DamBreakAir2D",
        "WaveFlume2D",
        "DeckImpact2D_Air",
    ] {
        let line = stdout
            .lines()
            .find(|l| l.starts_with(&format!("PASS {case} CPU vs GPU after")))
            .unwrap_or_else(|| panic!("{case} missing from:\n{stdout}"));
        assert!(stdout.contains(&format!("PASS {case} GPU run twice")));
        // gpu-check's bar is the issue's, max |dx| < dp/100 after the run. The emulator
        // rounds as the CPU does but for contraction and libm, and on an H100 the deviations
        // are at most 2e-3 of that bar (benchmarks/gpu-check-h100-flume.txt): here they must
        // stay under 1e-2 of it, which catches faults the bar lets through (a density
        // diffusion with boundary neighbours in Spheric2 gives 0.28 of it).
        let number_after = |key: &str| -> f64 {
            let rest =
                &line[line.find(key).unwrap_or_else(|| panic!("{key} in {line}")) + key.len()..];
            rest.split_whitespace()
                .next()
                .unwrap()
                .trim_end_matches([')', ','])
                .parse()
                .unwrap()
        };
        let (dx, bar) = (number_after("max |dx| = "), number_after("(dp/100 = "));
        assert!(
            dx < 1e-2 * bar,
            "{case}: max |dx| = {dx:e} m, over 1e-2 of dp/100 = {bar:e}"
        );
    }
}

#[cfg(not(sphyrna_cuda))]
#[test]
fn gpu_check_passes_on_the_kernel_emulator() {
    eprintln!("built without CUDA (no nvcc): the emulated gpu-check needs the PTX; skipped");
}
