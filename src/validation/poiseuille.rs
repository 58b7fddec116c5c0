//! Start-up of plane Poiseuille flow between walls at z = z0 and z0 + L, driven by a body
//! force F along x (Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214; validation.md §3): the
//! fluid's velocity profile of a Part file against the series solution.

use crate::error::{Error, Result};
use crate::post::PartData;
use std::path::Path;

/// The series solution v_x(y, t) of the start-up from rest, y the distance from a wall (flow
/// in +x): F/(2 nu) y (L - y) - sum_n 4 F L^2 / (nu pi^3 (2n+1)^3) sin(pi y (2n+1)/L)
/// exp(-(2n+1)^2 pi^2 nu t / L^2), summed until a term is below 1e-12 of the steady maximum.
pub fn poiseuille_series(y: f64, t: f64, gap: f64, force: f64, nu: f64) -> f64 {
    use std::f64::consts::PI;
    let steady = force / (2.0 * nu) * y * (gap - y);
    let scale = 4.0 * force * gap * gap / (nu * PI.powi(3));
    let mut sum = 0.0;
    for n in 0..10_000 {
        let m = (2 * n + 1) as f64;
        let term = scale / m.powi(3)
            * (PI * y * m / gap).sin()
            * (-(m * m) * PI * PI * nu * t / (gap * gap)).exp();
        sum += term;
        if (scale / m.powi(3)).abs() < 1e-12 * force * gap * gap / (8.0 * nu) {
            break;
        }
    }
    steady - sum
}

/// The channel of a Poiseuille run.
#[derive(Debug, Clone, Copy)]
pub struct Channel {
    /// Lower wall (z) and gap.
    pub z0: f64,
    pub gap: f64,
    pub force: f64,
    pub nu: f64,
}

/// The velocity profile of one Part file against the series.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub time: f64,
    /// Per layer of fluid particles: height above the lower wall, mean v_x, series v_x.
    pub layers: Vec<(f64, f64, f64)>,
    /// RMS of (v - v_series) over the layers, relative to the series' steady maximum
    /// F L^2 / (8 nu).
    pub rms: f64,
    /// The largest |v - v_series| over the layers, relative to the same.
    pub max: f64,
}

/// The fluid's profile at Part file `part`: the particles binned in layers of `dp` across
/// the gap (the fluid's lattice), the mean v_x of each against the series at its mean height.
pub fn profile(part: &Path, ch: &Channel, dp: f64) -> Result<Profile> {
    let d = PartData::read(part)?;
    let first_fluid = d.id_limits[2];
    let nl = (ch.gap / dp).round().max(1.0) as usize;
    let mut sum = vec![(0.0f64, 0.0f64, 0usize); nl];
    for ((&id, p), v) in d.snap.idp.iter().zip(&d.snap.pos).zip(&d.snap.vel) {
        if u64::from(id) < first_fluid {
            continue;
        }
        let y = p[2] - ch.z0;
        let k = ((y / dp).floor().max(0.0) as usize).min(nl - 1);
        sum[k].0 += y;
        sum[k].1 += v[0] as f64;
        sum[k].2 += 1;
    }
    let layers: Vec<(f64, f64, f64)> = sum
        .iter()
        .filter(|s| s.2 > 0)
        .map(|&(y, v, n)| {
            let (y, v) = (y / n as f64, v / n as f64);
            (y, v, poiseuille_series(y, d.time, ch.gap, ch.force, ch.nu))
        })
        .collect();
    if layers.is_empty() {
        return Err(Error::Run(format!(
            "{}: no fluid particle between the walls",
            part.display()
        )));
    }
    let vmax = ch.force * ch.gap * ch.gap / (8.0 * ch.nu);
    let n = layers.len() as f64;
    let rms = (layers.iter().map(|l| (l.1 - l.2).powi(2)).sum::<f64>() / n).sqrt() / vmax;
    let max = layers.iter().fold(0.0f64, |m, l| m.max((l.1 - l.2).abs())) / vmax;
    Ok(Profile {
        time: d.time,
        layers,
        rms,
        max,
    })
}

#[cfg(test)]
mod tests {
    use super::poiseuille_series;

    /// The series against validation.md's centreline values and the data file's rows.
    #[test]
    fn the_series_gives_morris_centreline_values() {
        let (l, f, nu) = (1e-3, 2e-4, 1e-6);
        for (t, v) in [
            (0.0225, 4.465e-6),
            (0.045, 8.469e-6),
            (0.1125, 1.650e-5),
            (0.225, 2.220e-5),
            (1e3, 2.5e-5),
        ] {
            let s = poiseuille_series(0.5 * l, t, l, f, nu);
            assert!((s - v).abs() < 1e-3 * v + 1e-9, "t {t}: {s} against {v}");
        }
        // A row of morris1997_poiseuille_couette_analytic.csv: t 0.0225, y/L 0.1.
        let s = poiseuille_series(0.1 * l, 0.0225, l, f, nu);
        assert!((s - 2.509133e-6).abs() < 1e-11, "{s}");
    }
}
