//! Error metrics against the reference data of validation.md: the dam-break surge front
//! (Koshizuka & Oka 1996, DualSPHysics's 1 m x 2 m variant) and the hydrostatic pressure.

use crate::error::{Error, Result};
use crate::post::PartData;
use crate::post::measure::interpolate;

pub mod deck;
pub mod droplet;
pub mod hydrostatic;
pub mod interface;
pub mod poiseuille;
pub mod twophase;
pub mod waves;

/// The phase table of a two-phase case and the phase of each particle by id; an error
/// naming the case when it has one fluid phase.
pub fn two_phase(case: &crate::case::Case) -> Result<(&crate::case::phases::PhaseTable, Vec<u8>)> {
    let t = case
        .multiphase()
        .ok_or_else(|| Error::case(&case.source, "not a two-phase case (one fluid phase)"))?;
    Ok((t, t.particle_phase(&case.blocks, case.np())))
}
use std::path::Path;

/// Front of the dam break: the largest x of fluid particles with z below `zlim`
/// (validation.md §2.3 uses z < 0.1 m).
pub fn surge_front(pd: &PartData, zlim: f64) -> f64 {
    let first_fluid = pd.id_limits[2];
    pd.snap
        .pos
        .iter()
        .zip(&pd.snap.idp)
        .filter(|(p, i)| **i as u64 >= first_fluid && p[2] < zlim)
        .map(|(p, _)| p[0])
        .fold(f64::NEG_INFINITY, f64::max)
}

/// Reads `time_s,xmax_tip_m` rows of a reference CSV (comment lines start with `#`).
pub fn read_front_reference(path: &Path) -> Result<Vec<(f64, f64)>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut v = Vec::new();
    for (ln, l) in text.lines().enumerate() {
        let l = l.trim();
        if l.is_empty() || l.starts_with('#') || l.starts_with("time") {
            continue;
        }
        let mut it = l.split(',').map(|s| s.trim().parse::<f64>());
        match (it.next(), it.next()) {
            (Some(Ok(t)), Some(Ok(x))) => v.push((t, x)),
            _ => {
                return Err(Error::case(
                    path,
                    format!("line {}: expected 'time,x'", ln + 1),
                ));
            }
        }
    }
    Ok(v)
}

/// Relative RMS error of a simulated front series `(t, x)` (sorted by t) against reference
/// points with t <= `tmax`: sqrt(mean(((x_sim - x_ref)/x_ref)^2)), x_sim linearly
/// interpolated in time.
pub fn front_rms(sim: &[(f64, f64)], reference: &[(f64, f64)], tmax: f64) -> f64 {
    let mut s = 0.0;
    let mut n = 0;
    for &(t, xr) in reference.iter().filter(|(t, _)| *t <= tmax) {
        let Some(k) = sim.windows(2).position(|w| w[0].0 <= t && t <= w[1].0) else {
            continue;
        };
        let (a, b) = (sim[k], sim[k + 1]);
        let xs = a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0).max(1e-15);
        s += ((xs - xr) / xr).powi(2);
        n += 1;
    }
    if n == 0 {
        f64::NAN
    } else {
        (s / n as f64).sqrt()
    }
}

/// Front series of a run from its Part files.
pub fn front_series(out: &Path, zlim: f64) -> Result<Vec<(f64, f64)>> {
    crate::post::part_files(out)?
        .iter()
        .map(|f| PartData::read(f).map(|pd| (pd.time, surge_front(&pd, zlim))))
        .collect()
}

/// Hydrostatic check: relative L2 error of pressures `p` at `probes` against
/// rho0 g (H - z), and the largest relative deviation.
pub fn profile_l2_error(
    probes: &[[f64; 3]],
    p: &[f64],
    surface: f64,
    rho0: f64,
    g: f64,
) -> (f64, f64) {
    let mut num = 0.0;
    let mut den = 0.0;
    let mut worst: f64 = 0.0;
    for (q, x) in probes.iter().zip(p) {
        let exact = rho0 * g * (surface - q[2]);
        num += (x - exact).powi(2);
        den += exact * exact;
        worst = worst.max(((x - exact) / exact).abs());
    }
    ((num / den).sqrt(), worst)
}

/// Hydrostatic check of one PART (see [`profile_l2_error`]).
pub fn hydrostatic_error(pd: &PartData, probes: &[[f64; 3]], surface: f64, g: f64) -> (f64, f64) {
    let p: Vec<f64> = interpolate(pd, probes).iter().map(|s| s.press).collect();
    profile_l2_error(probes, &p, surface, pd.rho0, g)
}
