//! The GPU path without a GPU: `sphyrna gpu-check` (CPU against GPU on random pairs and whole
//! runs of six cases, and two GPU runs bit for bit) on the kernel emulator of cuda/emu, a
//! libcuda.so that runs the kernels of cuda/sph.cu compiled for the host
//! (scripts/emu-gpu.sh). The binary's host code, its launch checks against the PTX and the
//! kernels' logic run as on a card; what only a card shows (timing, races between blocks
//! beyond atomics, the PTX compiler) is left to scripts/gpu-check.sh on one.

#[cfg(sphyrna_cuda)]
#[test]
fn gpu_check_passes_on_the_kernel_emulator() {
    emulated_gpu_check(&[]);
}

/// The same with cells of one edge in 3-D (SPHYRNA_GPU_REACH_X=2: cells of h along x too),
/// where SPHERIC-2 runs the plain lock-step force kernels instead of the `_ax` variants of
/// the default grid (cells of 2h/4 along x). The 2-D single-phase cases then run cells of h
/// along x and 2h/3 across (the `_ax` kernels, coarser along x); the two-phase cases keep
/// cells of one edge either way.
#[cfg(sphyrna_cuda)]
#[test]
fn gpu_check_passes_with_cells_of_one_edge_in_3d() {
    emulated_gpu_check(&[("SPHYRNA_GPU_REACH_X", "2")]);
}

/// `sphyrna gpu-check` on the emulator with extra environment `env`: no FAIL, every check
/// ran, and each case's whole run within 1e-2 of the bar.
#[cfg(sphyrna_cuda)]
fn emulated_gpu_check(env: &[(&str, &str)]) {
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
        .envs(env.iter().copied())
        .output()
        .expect("scripts/emu-gpu.sh runs");
    let stdout = String::from_utf8_lossy(&out.stdout);
    let stderr = String::from_utf8_lossy(&out.stderr);
    let fails: Vec<&str> = stdout.lines().filter(|l| l.starts_with("FAIL")).collect();
    assert!(
        out.status.success() && fails.is_empty(),
        "gpu-check on the emulator with {env:?} failed ({}):\n{}\n{stderr}",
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

/// The fluid kernel's launch orders (cuda/sph.cu `launch_order`, SPHYRNA_GPU_LAUNCH_ORDER=1
/// and 2: which thread runs which fluid particle) must change no result: every particle meets
/// the same neighbours in the same order. SPHERIC-2 (3-D, where the order applies); the
/// profile's line names the kernel's phase only when it runs.
#[cfg(sphyrna_cuda)]
#[test]
fn the_launch_order_changes_no_result() {
    let tmp = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let mut parts = Vec::new();
    for on in ["1", "2", "0"] {
        let out_dir = tmp.join(format!("launch-order-{on}"));
        let env = [("SPHYRNA_GPU_LAUNCH_ORDER", on), ("SPHYRNA_PROFILE", "1")];
        let out = emulated_run("Spheric2", "0.04", "0.02", &out_dir, &tmp.join("emu"), &env);
        let line = profile_line(out, &out_dir);
        assert_eq!(line.contains("sort: launch order"), on != "0", "{line}");
        parts.push(std::fs::read(out_dir.join("data/Part_0001.bi4")).unwrap());
    }
    assert!(
        parts[0] == parts[2] && parts[1] == parts[2],
        "a launch order changed Part_0001.bi4"
    );
}
#[cfg(not(sphyrna_cuda))]
#[test]
fn gpu_check_passes_on_the_kernel_emulator() {
    eprintln!("built without CUDA (no nvcc): the emulated gpu-check needs the PTX; skipped");
}

/// `sphyrna run` of a shipped case on the GPU path of the kernel emulator in `emu` (its own
/// build folder, as EMU_CXXFLAGS differ), with extra environment `env`.
#[cfg(sphyrna_cuda)]
fn emulated_run(
    case: &str,
    dp: &str,
    tmax: &str,
    out_dir: &std::path::Path,
    emu: &std::path::Path,
    env: &[(&str, &str)],
) -> std::process::Output {
    let root = std::path::PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let _ = std::fs::remove_dir_all(out_dir);
    std::process::Command::new(root.join("scripts/emu-gpu.sh"))
        .arg(env!("CARGO_BIN_EXE_sphyrna"))
        .args(["run", &format!("{}/cases/{case}_Def.xml", root.display())])
        .arg(out_dir)
        .args(["--gpu", "--dp", dp, "--tmax", tmax, "--tout", tmax, "-q"])
        .env("EMU_DIR", emu)
        .envs(env.iter().copied())
        .output()
        .expect("scripts/emu-gpu.sh runs")
}

/// The profile's line ("GPU phases ...", Run.out in `out_dir`) of an `emulated_run` with
/// `SPHYRNA_PROFILE=1`, which must have succeeded.
#[cfg(sphyrna_cuda)]
fn profile_line(out: std::process::Output, out_dir: &std::path::Path) -> String {
    assert!(
        out.status.success(),
        "{}: {}",
        out_dir.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    let log = std::fs::read_to_string(out_dir.join("Run.out")).unwrap();
    log.lines()
        .find(|l| l.contains("GPU phases"))
        .unwrap_or_else(|| panic!("no GPU phases line in:\n{log}"))
        .to_string()
}

/// The buffered pair loop (cuda/sph.cu `for_neighbours_buffered`, SPHYRNA_GPU_PAIRS) must give
/// the lock step's results bit for bit: each lane meets the same neighbours in the same order,
/// whenever its warp flushes. The emulator is built with 12 slots a lane instead of 40, so that
/// all three of its paths run (a row into free slots, a warp's flush before a row that might
/// not fit one lane's slots, a row longer than the slots walked as in the lock step), on the
/// dam break (Verlet, artificial viscosity, DDT 2), the wave flume (Symplectic, laminar
/// viscosity, DDT 3, piston) and SPHERIC-2 in 3-D with cells of 2h/3 (Symplectic, DDT 3),
/// as the 3-D loop is meant to run.
#[cfg(sphyrna_cuda)]
#[test]
fn buffered_pair_loop_gives_the_lock_steps_results_bit_for_bit() {
    let tmp = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let emu = tmp.join("emu-slots12");
    for (case, dp, tmax, reach) in [
        ("DamBreak2D", "0.02", "0.1", "2"),
        ("WaveFlume2D", "0.04", "0.2", "2"),
        ("Spheric2", "0.04", "0.01", "3"),
    ] {
        let mut parts = Vec::new();
        for pairs in ["lockstep", "buffered"] {
            let out_dir = tmp.join(format!("pairs-{case}-{pairs}"));
            let env = [
                ("EMU_CXXFLAGS", "-DPAIR_SLOTS=12"),
                ("SPHYRNA_GPU_PAIRS", pairs),
                ("SPHYRNA_GPU_REACH", reach),
            ];
            let out = emulated_run(case, dp, tmax, &out_dir, &emu, &env);
            assert!(
                out.status.success(),
                "{case} with {pairs}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            let log = std::fs::read_to_string(out_dir.join("Run.out")).unwrap();
            assert_eq!(
                log.contains("d_buf"),
                pairs == "buffered",
                "{case} with {pairs} ran the other kernel:\n{log}"
            );
            parts.push(std::fs::read(out_dir.join("data/Part_0001.bi4")).unwrap());
        }
        assert!(
            parts[0] == parts[1],
            "{case}: the buffered pair loop changed Part_0001.bi4"
        );
    }
}

/// The sort's buckets stay small when the cell window leaves boundary particles outside it
/// (SPHERIC-2: the fluid fills one corner of the tank). Such particles once shared one
/// bucket, which the order-in-cells kernel sorts with one thread: at 4 M particles a run did
/// not finish its first step in 80 s (nineteenth session, H200). Each full-grid cell
/// outside the window is a bucket of its own now (cuda/sph.cu `outside_rank`).
#[cfg(sphyrna_cuda)]
#[test]
fn boundary_outside_the_cell_window_is_sorted_in_small_buckets() {
    let tmp = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    let out_dir = tmp.join("buckets-Spheric2");
    let env = [("SPHYRNA_GPU_WINDOW", "1"), ("SPHYRNA_PROFILE", "1")];
    let out = emulated_run(
        "Spheric2",
        "0.04",
        "0.002",
        &out_dir,
        &tmp.join("emu"),
        &env,
    );
    let line = profile_line(out, &out_dir);
    let line = line.as_str();
    let numbers_after = |key: &str| -> Vec<usize> {
        let rest = &line[line.find(key).unwrap_or_else(|| panic!("{key} in {line}")) + key.len()..];
        rest.split(|c: char| !c.is_ascii_digit())
            .filter(|s| !s.is_empty())
            .take(2)
            .map(|s| s.parse().unwrap())
            .collect()
    };
    // The window leaves cells out (else there is nothing to test).
    let w = numbers_after("cell window ");
    assert!(w[0] < w[1], "the window covers the whole grid: {line}");
    // Cells of h = 2 dp hold 8 fluid particles, boundary cells about as many; with the
    // boundary outside the window in one bucket, this run had 2,992 in it.
    let b = numbers_after("at most ");
    assert!(
        b[0] <= 32 && b[1] <= 32,
        "a sort bucket holds {} fluid or {} boundary particles: {line}",
        b[0],
        b[1]
    );
}

/// Fluid particles of cells without boundary candidates skip their boundary walk (cuda/sph.cu
/// `mark_near_boundary`); the skip must change no result: the same Part file bit for bit as
/// with every cell flagged (`SPHYRNA_GPU_NEAR_BOUNDARY=0`), on the dam break (2-D, the
/// fluid against three walls) and SPHERIC-2 (3-D, with the obstacle and the cell window,
/// whose re-fits re-mark the cells).
#[cfg(sphyrna_cuda)]
#[test]
fn skipping_the_boundary_walk_away_from_walls_changes_no_result() {
    let tmp = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    for (case, dp, tmax) in [("DamBreak2D", "0.02", "0.1"), ("Spheric2", "0.04", "0.02")] {
        let mut parts = Vec::new();
        for near in ["1", "0"] {
            let out_dir = tmp.join(format!("near-{case}-{near}"));
            let env = [
                ("SPHYRNA_GPU_NEAR_BOUNDARY", near),
                ("SPHYRNA_GPU_WINDOW", "1"),
            ];
            let out = emulated_run(case, dp, tmax, &out_dir, &tmp.join("emu"), &env);
            assert!(
                out.status.success(),
                "{case} with SPHYRNA_GPU_NEAR_BOUNDARY={near}: {}",
                String::from_utf8_lossy(&out.stderr)
            );
            parts.push(std::fs::read(out_dir.join("data/Part_0001.bi4")).unwrap());
        }
        assert!(
            parts[0] == parts[1],
            "{case}: skipping the boundary walk changed Part_0001.bi4"
        );
    }
}

/// The update writes the fluid's sort keys and counts where no boundary sort comes first
/// (cells.rs `fluid_keys_in_update`); the sort must then find what `cell_keys` finds: the same
/// Part file bit for bit as with `SPHYRNA_GPU_KEYS_IN_UPDATE=0`. On the dam break (Verlet,
/// with the cell window at one cell of slack, so that the fluid's spreading moves it within
/// the run: those steps' sorts come after a boundary sort and are keyed by `cell_keys`, so
/// both paths run in one run) and SPHERIC-2 (3-D, Symplectic: the predictor and the
/// corrector both key). The profile's line says how many sorts the update keyed.
#[cfg(sphyrna_cuda)]
#[test]
fn keying_the_fluid_in_the_update_changes_no_result() {
    let tmp = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    for (case, dp, tmax, moves) in [
        ("DamBreak2D", "0.02", "0.1", true),
        ("Spheric2", "0.04", "0.02", false),
    ] {
        let mut parts = Vec::new();
        for keys in ["1", "0"] {
            let out_dir = tmp.join(format!("keys-{case}-{keys}"));
            let env = [
                ("SPHYRNA_GPU_KEYS_IN_UPDATE", keys),
                ("SPHYRNA_GPU_WINDOW", "1"),
                ("SPHYRNA_GPU_WINDOW_SLACK", "1"),
                ("SPHYRNA_PROFILE", "1"),
            ];
            let out = emulated_run(case, dp, tmax, &out_dir, &tmp.join("emu"), &env);
            let line = profile_line(out, &out_dir);
            // "...; cell window A of B cells at the end, C changes; ...; K of S fluid sorts
            // keyed by the update"
            let last: Vec<u64> = line[line.rfind("; ").unwrap() + 2..]
                .split(' ')
                .filter_map(|w| w.parse().ok())
                .collect();
            let (keyed, sorts) = (last[0], last[1]);
            let changes: u64 = line[..line.find(" changes").expect("window changes in the line")]
                .rsplit(' ')
                .next()
                .and_then(|w| w.parse().ok())
                .expect("a number of window changes");
            if keys == "1" {
                assert!(
                    !moves || changes > 0,
                    "{case}: the window never moved: {line}"
                );
                // Every sort but the first and those after a window change.
                assert_eq!(
                    keyed + changes + 1,
                    sorts,
                    "{case}: {keyed} of {sorts} sorts keyed, {changes} window changes: {line}"
                );
            } else {
                assert_eq!(
                    keyed, 0,
                    "{case} keyed with SPHYRNA_GPU_KEYS_IN_UPDATE=0: {line}"
                );
            }
            parts.push(std::fs::read(out_dir.join("data/Part_0001.bi4")).unwrap());
        }
        assert!(
            parts[0] == parts[1],
            "{case}: keying the fluid in the update changed Part_0001.bi4"
        );
    }
}

/// The fluid's cell lists kept across passes within a skin (device/kept.rs, the default)
/// find the same pairs as a sort after every update (`SPHYRNA_GPU_SKIN=0`): only the order
/// in which a particle meets its neighbours changes where a particle changed cell, so the
/// runs agree to rounding, far inside the gpu-check's dp/100, with the same particles. On the
/// dam break (Verlet, 2-D) and SPHERIC-2 (Symplectic, 3-D, cells of 2h/4 along x); the
/// profile's line must show lists kept (and none with the skin at 0).
#[cfg(sphyrna_cuda)]
#[test]
fn kept_cell_lists_give_the_sorted_runs_results_to_rounding() {
    let tmp = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"));
    for (case, dp, tmax) in [("DamBreak2D", "0.02", "0.1"), ("Spheric2", "0.04", "0.02")] {
        let mut parts = Vec::new();
        for skin in ["0.2", "0"] {
            let out_dir = tmp.join(format!("kept-{case}-{skin}"));
            let env = [("SPHYRNA_GPU_SKIN", skin), ("SPHYRNA_PROFILE", "1")];
            let out = emulated_run(case, dp, tmax, &out_dir, &tmp.join("emu"), &env);
            let line = profile_line(out, &out_dir);
            let at = line
                .find("the cell lists kept after ")
                .expect("the kept lists in the line")
                + "the cell lists kept after ".len();
            let kept: u64 = line[at..].split(' ').next().unwrap().parse().unwrap();
            assert_eq!(
                kept > 0,
                skin != "0",
                "{case} with SPHYRNA_GPU_SKIN={skin}: {line}"
            );
            parts.push(sphyrna::post::PartData::read(&out_dir.join("data/Part_0001.bi4")).unwrap());
        }
        let d = sphyrna::post::partdiff::compare(&parts[0].snap, &parts[1].snap);
        let dp: f64 = dp.parse().unwrap();
        assert_eq!(d.unmatched, 0, "{case}: {d:?}");
        assert!(
            d.max_dpos < 1e-4 * dp && d.max_dvel < 1e-3 && d.max_drho < 0.5,
            "{case}: kept lists against a sort after every update: {d:?}"
        );
    }
}
