//! Start-up of plane Poiseuille flow between walls at z = z0 and z0 + L, driven by a body
//! force F along x, and of plane Couette flow under a lid (the upper wall) set moving at v0
//! along x (Morris, Fox & Zhu 1997, J. Comput. Phys. 136:214; validation.md §3): the fluid's
//! velocity profile of a Part file against the series solution (their sum where a case has
//! both: the problem is linear and both start from rest).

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

/// The series solution v_x(y, t) of plane Couette flow from rest under a lid moving at v0 from
/// t = 0, y the distance from the fixed wall: v0 y / L + sum_{n >= 1} 2 v0 / (n pi) (-1)^n
/// sin(n pi y / L) exp(-nu n^2 pi^2 t / L^2), summed until the terms' bound is below 1e-12 v0
/// (or 100,000 terms: at t = 0 the series converges slowly to 0).
pub fn couette_series(y: f64, t: f64, gap: f64, v0: f64, nu: f64) -> f64 {
    use std::f64::consts::PI;
    let mut sum = v0 * y / gap;
    for n in 1..100_000 {
        let m = n as f64;
        let decay = (-nu * m * m * PI * PI * t / (gap * gap)).exp();
        let bound = 2.0 * v0.abs() / (m * PI) * decay;
        let sign = if n % 2 == 0 { 1.0 } else { -1.0 };
        sum += sign * 2.0 * v0 / (m * PI) * (m * PI * y / gap).sin() * decay;
        if bound < 1e-12 * v0.abs() {
            break;
        }
    }
    sum
}

/// The channel of a Poiseuille or Couette run.
#[derive(Debug, Clone, Copy)]
pub struct Channel {
    /// Lower wall (z) and gap.
    pub z0: f64,
    pub gap: f64,
    pub force: f64,
    pub nu: f64,
    /// The upper wall's velocity along x (Couette; 0 for Poiseuille).
    pub lid: f64,
}

impl Channel {
    /// The series v_x at height y above the lower wall and time t.
    pub fn series(&self, y: f64, t: f64) -> f64 {
        let mut v = 0.0;
        if self.force != 0.0 {
            v += poiseuille_series(y, t, self.gap, self.force, self.nu);
        }
        if self.lid != 0.0 {
            v += couette_series(y, t, self.gap, self.lid, self.nu);
        }
        v
    }
    /// The velocity the errors are relative to: F L^2 / (8 nu) + |v0|.
    pub fn scale(&self) -> f64 {
        self.force.abs() * self.gap * self.gap / (8.0 * self.nu) + self.lid.abs()
    }
}

/// The velocity profile of one Part file against the series.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pub time: f64,
    /// Per layer of fluid particles: height above the lower wall, mean v_x, series v_x.
    pub layers: Vec<(f64, f64, f64)>,
    /// RMS of (v - v_series) over the layers, relative to `Channel::scale` (the steady
    /// maximum F L^2 / (8 nu) of Poiseuille's, the lid's speed of Couette's).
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
            (y, v, ch.series(y, d.time))
        })
        .collect();
    if layers.is_empty() {
        return Err(Error::Run(format!(
            "{}: no fluid particle between the walls",
            part.display()
        )));
    }
    let vmax = ch.scale();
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
    use super::{couette_series, poiseuille_series};

    /// The Couette series against rows of morris1997_poiseuille_couette_analytic.csv (v0 2.5e-5
    /// m/s; t, y/L, v_x), its walls' velocities, and the linear steady profile.
    #[test]
    fn the_couette_series_gives_the_data_files_rows() {
        let (l, v0, nu) = (1e-3, 2.5e-5, 1e-6);
        for (t, y, v) in [
            (0.0225, 0.1, 5.468751e-10),
            (0.0225, 0.5, 4.605531e-07),
            (0.0225, 0.9, 1.593380e-05),
            (0.045, 0.5, 2.389503e-06),
            (0.1125, 0.1, 9.346183e-07),
            (0.225, 0.5, 1.077257e-05),
            (0.225, 0.9, 2.196555e-05),
        ] {
            let s = couette_series(y * l, t, l, v0, nu);
            assert!((s - v).abs() < 1e-6 * v, "t {t}, y/L {y}: {s} against {v}");
        }
        assert!(couette_series(0.0, 0.01, l, v0, nu).abs() < 1e-15);
        assert!((couette_series(l, 0.01, l, v0, nu) - v0).abs() < 1e-12 * v0 + 1e-15);
        assert!((couette_series(0.3 * l, 1e3, l, v0, nu) - 0.3 * v0).abs() < 1e-12 * v0);
    }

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
