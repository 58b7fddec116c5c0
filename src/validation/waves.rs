//! Regular-wave metrics from gauge time series (validation.md §9): zero-up-crossing wave
//! height and period, the Stokes second-order target, and the incident/reflected split of
//! Goda & Suzuki (1976, Proc. 15th Coastal Eng. Conf., 828-845) from two gauges.

use crate::error::{Error, Result};
use std::f64::consts::PI;
use std::path::Path;

/// (time, swlz) of a `GaugesSWL_<name>.csv` (formats.md §5.3; one header line).
pub fn read_swl(path: &Path) -> Result<(Vec<f64>, Vec<f64>)> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut t = Vec::new();
    let mut z = Vec::new();
    for (ln, l) in text.lines().enumerate().skip(1) {
        let f: Vec<&str> = l.split(';').collect();
        let (Some(a), Some(b)) = (f.first(), f.get(3)) else {
            return Err(Error::case(
                path,
                format!("line {}: fewer than 4 columns", ln + 1),
            ));
        };
        let (Ok(a), Ok(b)) = (a.trim().parse::<f64>(), b.trim().parse::<f64>()) else {
            return Err(Error::case(path, format!("line {}: not numbers", ln + 1)));
        };
        t.push(a);
        z.push(b);
    }
    Ok((t, z))
}

/// Zero-up-crossing statistics of a surface elevation record over [t0, t1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WaveStats {
    /// Mean crest-to-trough height of the complete waves.
    pub height: f64,
    /// Mean interval between up-crossings.
    pub period: f64,
    pub waves: usize,
    /// Mean level of the record (the crossing level).
    pub mean: f64,
    /// Mean crest and trough elevation above the mean level.
    pub crest: f64,
    pub trough: f64,
}

/// Zero-up-crossing analysis (about the record mean) of `z(t)` over [t0, t1]; crossing times
/// are interpolated linearly. `None` with fewer than two complete waves.
pub fn wave_stats(t: &[f64], z: &[f64], t0: f64, t1: f64) -> Option<WaveStats> {
    let idx: Vec<usize> = (0..t.len()).filter(|&i| t[i] >= t0 && t[i] <= t1).collect();
    if idx.len() < 4 {
        return None;
    }
    let mean = idx.iter().map(|&i| z[i]).sum::<f64>() / idx.len() as f64;
    let mut ups: Vec<(usize, f64)> = Vec::new();
    for w in idx.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (za, zb) = (z[a] - mean, z[b] - mean);
        if za < 0.0 && zb >= 0.0 {
            ups.push((b, t[a] + (t[b] - t[a]) * (-za) / (zb - za)));
        }
    }
    if ups.len() < 3 {
        return None;
    }
    let mut hs = Vec::new();
    let mut crests = Vec::new();
    let mut troughs = Vec::new();
    for w in ups.windows(2) {
        let seg = &z[w[0].0..w[1].0];
        let hi = seg.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let lo = seg.iter().copied().fold(f64::INFINITY, f64::min);
        hs.push(hi - lo);
        crests.push(hi - mean);
        troughs.push(lo - mean);
    }
    let n = hs.len();
    let avg = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    Some(WaveStats {
        height: avg(&hs),
        period: (ups[n].1 - ups[0].1) / n as f64,
        waves: n,
        mean,
        crest: avg(&crests),
        trough: avg(&troughs),
    })
}

/// Complex amplitude (coefficient of e^{-i omega t}) of the component of angular frequency
/// `omega` in z(t) over [t0, t1] (a whole number of periods; trapezoidal rule).
fn harmonic(t: &[f64], z: &[f64], omega: f64, t0: f64, t1: f64) -> (f64, f64) {
    let (mut re, mut im, mut mean, mut w) = (0.0, 0.0, 0.0, 0.0);
    for i in 1..t.len() {
        if t[i - 1] < t0 || t[i] > t1 {
            continue;
        }
        let dt = t[i] - t[i - 1];
        mean += 0.5 * (z[i] + z[i - 1]) * dt;
        w += dt;
    }
    if w == 0.0 {
        return (0.0, 0.0);
    }
    mean /= w;
    for i in 1..t.len() {
        if t[i - 1] < t0 || t[i] > t1 {
            continue;
        }
        let dt = t[i] - t[i - 1];
        for k in [i - 1, i] {
            let zz = (z[k] - mean) * 0.5 * dt;
            re += zz * (omega * t[k]).cos();
            im += zz * (omega * t[k]).sin();
        }
    }
    (2.0 * re / w, 2.0 * im / w)
}

/// Incident and reflected amplitudes at the wave frequency from two gauges at x1 < x2
/// (Goda & Suzuki 1976): with eta(x, t) = Re[(a_I e^{ikx} + a_R e^{-ikx}) e^{-i omega t}],
/// the two complex amplitudes B1, B2 give a_I and a_R. Returns (|a_I|, |a_R|); the gauge
/// spacing must not be a multiple of L/2.
#[allow(clippy::too_many_arguments)]
pub fn incident_reflected(
    g1: (&[f64], &[f64]),
    g2: (&[f64], &[f64]),
    x1: f64,
    x2: f64,
    k: f64,
    period: f64,
    t0: f64,
    t1: f64,
) -> (f64, f64) {
    let omega = 2.0 * PI / period;
    let nper = ((t1 - t0) / period).floor().max(1.0);
    let t1 = t0 + nper * period;
    let b1 = harmonic(g1.0, g1.1, omega, t0, t1);
    let b2 = harmonic(g2.0, g2.1, omega, t0, t1);
    // Complex arithmetic on (re, im).
    let mul = |a: (f64, f64), b: (f64, f64)| (a.0 * b.0 - a.1 * b.1, a.0 * b.1 + a.1 * b.0);
    let sub = |a: (f64, f64), b: (f64, f64)| (a.0 - b.0, a.1 - b.1);
    let div = |a: (f64, f64), b: (f64, f64)| {
        let d = b.0 * b.0 + b.1 * b.1;
        ((a.0 * b.0 + a.1 * b.1) / d, (a.1 * b.0 - a.0 * b.1) / d)
    };
    let e = |x: f64| (x.cos(), x.sin());
    // B1 = aI e1 + aR /e1, B2 = aI e2 + aR /e2, with e_n = e^{i k x_n}.
    let (e1, e2) = (e(k * x1), e(k * x2));
    let (f1, f2) = (e(-k * x1), e(-k * x2));
    let det = sub(mul(e1, f2), mul(e2, f1));
    let ai = div(sub(mul(b1, f2), mul(b2, f1)), det);
    let ar = div(sub(mul(e1, b2), mul(e2, b1)), det);
    (
        (ai.0 * ai.0 + ai.1 * ai.1).sqrt(),
        (ar.0 * ar.0 + ar.1 * ar.1).sqrt(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn up_crossing_stats_of_a_stokes_record() {
        let (h, per) = (0.15, 1.2);
        let k = crate::physics::waves::dispersion_wavenumber(per, 0.6, 9.81);
        let t: Vec<f64> = (0..2000).map(|i| i as f64 * 0.01).collect();
        let z: Vec<f64> = t
            .iter()
            .map(|&t| {
                0.6 + crate::physics::waves::stokes2_elevation(h, k, 0.6, -2.0 * PI * t / per)
            })
            .collect();
        let s = wave_stats(&t, &z, 2.0, 19.0).unwrap();
        assert!((s.height - h).abs() < 2e-3 * h, "{s:?}");
        assert!((s.period - per).abs() < 1e-3, "{s:?}");
    }

    #[test]
    fn goda_suzuki_splits_a_partial_standing_wave() {
        let (per, k, ai, ar) = (1.2, 2.96, 0.075, 0.02);
        let w = 2.0 * PI / per;
        let t: Vec<f64> = (0..3000).map(|i| i as f64 * 0.005).collect();
        let eta = |x: f64| -> Vec<f64> {
            t.iter()
                .map(|&t| ai * (k * x - w * t).cos() + ar * (-k * x - w * t + 0.7).cos())
                .collect()
        };
        let (z1, z2) = (eta(12.0), eta(12.5));
        let (a, r) = incident_reflected((&t, &z1), (&t, &z2), 12.0, 12.5, k, per, 1.0, 13.0);
        assert!((a - ai).abs() < 1e-3 && (r - ar).abs() < 1e-3, "{a} {r}");
    }
}
