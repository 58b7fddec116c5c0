//! Metrics of two-phase runs (issue 4, air-water dam break): the front of the liquid and the
//! interpenetration of the phases.

use crate::case::Case;
use crate::error::Result;
use crate::post::{PartData, part_files};
use std::collections::HashMap;
use std::path::Path;

/// One row of `sphyrna twophase`: a Part file.
#[derive(Debug, Clone)]
pub struct PhaseRow {
    pub time: f64,
    /// Largest x of the densest phase with z < `zlim` (the surge front).
    pub front: f64,
    /// Fluid particles whose fluid neighbours within 2h (at least three) all belong to
    /// another phase: particles that crossed into the other phase.
    pub isolated: usize,
    /// Fluid particles in the Part file.
    pub nfluid: usize,
}

/// Front and interpenetration per Part file of a two-phase run.
pub fn phase_series(case: &Case, out: &Path, zlim: f64) -> Result<Vec<PhaseRow>> {
    let (t, phase_of_id) = super::two_phase(case)?;
    let liquid = t.densest() as u8;
    let h = case.constants.h;
    part_files(out)?
        .iter()
        .map(|f| {
            let pd = PartData::read(f)?;
            Ok(row(&pd, &phase_of_id, liquid, h, zlim))
        })
        .collect()
}

fn row(pd: &PartData, phase_of_id: &[u8], liquid: u8, h: f64, zlim: f64) -> PhaseRow {
    let first_fluid = pd.id_limits[2];
    let fluid: Vec<usize> = (0..pd.snap.idp.len())
        .filter(|&i| pd.snap.idp[i] as u64 >= first_fluid)
        .collect();
    let front = fluid
        .iter()
        .filter(|&&i| phase_of_id[pd.snap.idp[i] as usize] == liquid && pd.snap.pos[i][2] < zlim)
        .map(|&i| pd.snap.pos[i][0])
        .fold(f64::NEG_INFINITY, f64::max);
    let cell = 2.0 * h;
    let key = |p: &[f64; 3]| {
        (
            (p[0] / cell).floor() as i64,
            (p[1] / cell).floor() as i64,
            (p[2] / cell).floor() as i64,
        )
    };
    let mut grid: HashMap<(i64, i64, i64), Vec<usize>> = HashMap::new();
    for &i in &fluid {
        grid.entry(key(&pd.snap.pos[i])).or_default().push(i);
    }
    let mut isolated = 0;
    for &i in &fluid {
        let pi = pd.snap.pos[i];
        let ph = phase_of_id[pd.snap.idp[i] as usize];
        let (cx, cy, cz) = key(&pi);
        let (mut same, mut other) = (0usize, 0usize);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(v) = grid.get(&(cx + dx, cy + dy, cz + dz)) else {
                        continue;
                    };
                    for &j in v {
                        if j == i {
                            continue;
                        }
                        let pj = pd.snap.pos[j];
                        let r2 = (0..3).map(|k| (pi[k] - pj[k]).powi(2)).sum::<f64>();
                        if r2 <= cell * cell {
                            if phase_of_id[pd.snap.idp[j] as usize] == ph {
                                same += 1;
                            } else {
                                other += 1;
                            }
                        }
                    }
                }
            }
        }
        if same == 0 && other >= 3 {
            isolated += 1;
        }
    }
    PhaseRow {
        time: pd.time,
        front,
        isolated,
        nfluid: fluid.len(),
    }
}

/// Rayleigh-Taylor amplitude per Part file: A(t) = (top of the light phase - bottom of the
/// heavy phase) / 2 (bubble tip and spike tip), with the heavy phase the densest.
pub fn rt_amplitude(case: &Case, out: &Path) -> Result<Vec<(f64, f64)>> {
    let (t, phase_of_id) = super::two_phase(case)?;
    let heavy = t.densest() as u8;
    part_files(out)?
        .iter()
        .map(|f| {
            let pd = PartData::read(f)?;
            let (mut spike, mut bubble) = (f64::INFINITY, f64::NEG_INFINITY);
            for (p, &id) in pd.snap.pos.iter().zip(&pd.snap.idp) {
                if (id as u64) < pd.id_limits[2] {
                    continue;
                }
                if phase_of_id[id as usize] == heavy {
                    spike = spike.min(p[2]);
                } else {
                    bubble = bubble.max(p[2]);
                }
            }
            Ok((pd.time, 0.5 * (bubble - spike)))
        })
        .collect()
}

/// Wall modes of the Rayleigh-Taylor interface in a 2-D box with walls at x0 and x0 + L, per
/// Part file: a_n(t) = (2/L) int eta(x) cos(n pi (x - x0) / L) dx for n = 1..=`nmax`, where eta
/// is the interface height. With heavy fluid above the interface up to a flat top,
/// eta(x) = z_top - H(x) with H the heavy column height, so from the particle areas m_j / rho_j
/// a_n = -(2/L) sum over heavy j of (m_j / rho_j) cos(n pi (x_j - x0) / L).
/// Between walls (free slip) these cosines, not sin(2 pi x), are the linear modes: each grows
/// as cosh(sigma_n t) from rest with k_n = n pi / L ([`rt_linear_growth`]). The projection
/// needs no interface tracking and measures amplitudes far below dp.
/// Returns (x0, L) and the rows (t, [a_1..a_nmax]).
#[allow(clippy::type_complexity)]
pub fn rt_modes(
    case: &Case,
    out: &Path,
    nmax: usize,
) -> Result<((f64, f64), Vec<(f64, Vec<f64>)>)> {
    let (t, phase_of_id) = super::two_phase(case)?;
    if !case.constants.data2d {
        return Err(crate::error::Error::case(
            &case.source,
            "Rayleigh-Taylor modes are computed for 2-D cases only",
        ));
    }
    let heavy = t.densest() as u8;
    let m = crate::physics::multiphase::MpConsts::new(case)
        .ok_or_else(|| crate::error::Error::case(&case.source, "not a two-phase case"))?;
    let mass = m.phases[heavy as usize].mass as f64;
    // One Part file in memory at a time; the first gives the heavy fluid's extent and the
    // first row.
    let files = part_files(out)?;
    let (first_file, rest) = files
        .split_first()
        .ok_or_else(|| crate::error::Error::Run(format!("{}: no Part file", out.display())))?;
    let first = PartData::read(first_file)?;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for (p, &id) in first.snap.pos.iter().zip(&first.snap.idp) {
        if id as u64 >= first.id_limits[2] {
            lo = lo.min(p[0]);
            hi = hi.max(p[0]);
        }
    }
    let dp = case.constants.dp;
    let (x0, len) = (lo - 0.5 * dp, hi - lo + dp);
    let row = |pd: &PartData| {
        let mut a = vec![0.0; nmax];
        for ((p, &id), &rho) in pd.snap.pos.iter().zip(&pd.snap.idp).zip(&pd.snap.rho) {
            if (id as u64) < pd.id_limits[2] || phase_of_id[id as usize] != heavy {
                continue;
            }
            let area = mass / rho as f64;
            let theta = std::f64::consts::PI * (p[0] - x0) / len;
            for (n, an) in a.iter_mut().enumerate() {
                *an -= 2.0 / len * area * (theta * (n + 1) as f64).cos();
            }
        }
        (pd.time, a)
    };
    let mut rows = vec![row(&first)];
    for f in rest {
        rows.push(row(&PartData::read(f)?));
    }
    Ok(((x0, len), rows))
}

/// Linear growth rate of a Rayleigh-Taylor mode of wavenumber k with equal kinematic
/// viscosities nu: sigma = sqrt(A g k + nu^2 k^4) - nu k^2, A the Atwood number
/// (Chandrasekhar 1961, ch. X, in the approximation of Duff, Harlow & Hirt 1962; validation.md
/// §8 uses it with k = 2 pi).
pub fn rt_linear_growth(atwood: f64, g: f64, nu: f64, k: f64) -> f64 {
    (atwood * g * k + nu * nu * k.powi(4)).sqrt() - nu * k * k
}

/// Atwood number, |g| and the kinematic viscosity (laminar; 0 otherwise) of a two-phase
/// Rayleigh-Taylor case, as [`rt_linear_growth`] takes them (the heavy phase's nu).
pub fn rt_parameters(case: &Case) -> Result<(f64, f64, f64)> {
    let (t, _) = super::two_phase(case)?;
    let heavy = &t.phases[t.densest()];
    let light = t
        .phases
        .iter()
        .min_by(|a, b| a.rho0.total_cmp(&b.rho0))
        .unwrap_or(heavy);
    let atwood = (heavy.rho0 - light.rho0) / (heavy.rho0 + light.rho0);
    let g = case.constants.gravity_magnitude();
    let nu = match case.params.visco_kind {
        crate::case::params::ViscoKind::Laminar => heavy.visco.unwrap_or(case.params.visco),
        crate::case::params::ViscoKind::Artificial => 0.0,
    };
    Ok((atwood, g, nu))
}

/// Largest k a for which a Rayleigh-Taylor mode is taken to be linear: the third-order
/// correction to a single mode's amplitude is of relative size (k a)^2 (Jacobs & Catton 1988,
/// JFM 187:329), about 1 % at k a = 0.1.
pub const RT_LINEAR_KA: f64 = 0.1;

/// End of the linear range of a mode series: the time of the last Part file before k |a|
/// first exceeds [`RT_LINEAR_KA`]; `None` when no Part file after t = 0 is inside it.
pub fn rt_linear_window(series: &[(f64, f64)], k: f64) -> Option<f64> {
    series
        .iter()
        .take_while(|(_, a)| k * a.abs() <= RT_LINEAR_KA)
        .map(|(t, _)| *t)
        .filter(|t| *t > 0.0)
        .last()
}

/// Growth rate n of A(t) = A0 cosh(n t) (linear theory from rest), least squares of
/// acosh(A/A0) = n t over the points with 0 < t <= `tmax`.
pub fn rt_growth_rate(series: &[(f64, f64)], tmax: f64) -> Option<f64> {
    let a0 = series.first()?.1;
    let (mut stt, mut sty) = (0.0, 0.0);
    for &(t, a) in series.iter().filter(|(t, _)| *t > 0.0 && *t <= tmax) {
        let y = (a / a0).max(1.0).acosh();
        stt += t * t;
        sty += t * y;
    }
    (stt > 0.0).then(|| sty / stt)
}

#[cfg(test)]
mod tests {
    use super::{RT_LINEAR_KA, rt_growth_rate, rt_linear_window};

    /// a0 cosh(n t) sampled every 0.1 s to 3 s.
    fn cosh_series(a0: f64, n: f64) -> Vec<(f64, f64)> {
        (0..=30)
            .map(|i| {
                let t = 0.1 * i as f64;
                (t, a0 * (n * t).cosh())
            })
            .collect()
    }

    #[test]
    fn growth_fit_recovers_a_pure_cosh() {
        let s = cosh_series(0.02, 0.93);
        for tmax in [1.0, 3.0] {
            assert!((rt_growth_rate(&s, tmax).unwrap() - 0.93).abs() < 1e-9);
        }
    }

    #[test]
    fn linear_window_ends_before_k_a_passes_the_limit() {
        let k = std::f64::consts::PI;
        let s = cosh_series(0.02, 0.93);
        let tl = rt_linear_window(&s, k).unwrap();
        let (t_next, a_next) = s.iter().find(|(t, _)| *t > tl + 1e-12).copied().unwrap();
        assert!(k * s.iter().find(|(t, _)| *t == tl).unwrap().1 <= RT_LINEAR_KA);
        assert!(k * a_next > RT_LINEAR_KA && t_next > tl);
        // Signs do not matter (a mode's amplitude may be negative); a start already beyond
        // the limit has no linear window.
        let neg: Vec<(f64, f64)> = s.iter().map(|(t, a)| (*t, -a)).collect();
        assert_eq!(rt_linear_window(&neg, k), Some(tl));
        assert_eq!(rt_linear_window(&cosh_series(0.15, 0.93), k), None);
    }
}
