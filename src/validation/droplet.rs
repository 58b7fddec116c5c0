//! Metrics of the two-phase validation cases (validation.md §6-8): the Laplace pressure jump
//! and spurious currents of a droplet, its radius and shape.

use crate::case::Case;
use crate::error::{Error, Result};
use crate::physics::multiphase::{MpConsts, phase_pressure};
use crate::post::{PartData, part_files};
use std::path::Path;

/// What `sphyrna droplet` reports.
#[derive(Debug, Clone)]
pub struct DropletMetrics {
    /// Part files averaged and the first time used.
    pub nparts: usize,
    pub time_from: f64,
    /// Radius of the circle (sphere) with the drop's volume, N dp^d.
    pub radius: f64,
    /// Measured p_in - p_out, averaged over the Part files.
    pub jump: f64,
    /// Laplace's sigma / R (2-D) or 2 sigma / R (3-D).
    pub jump_exact: f64,
    /// Largest fluid speed in the last Part file (spurious currents).
    pub vmax: f64,
    /// Capillary number of the spurious currents mu_drop vmax / sigma.
    pub capillary_number: f64,
    /// Semi-axes of the drop in x and z (from the second moments) in the last Part file.
    pub axes: (f64, f64),
    /// Largest distance of a drop particle from the centroid in the last Part file (a
    /// square of side a has a / sqrt 2; the circle it relaxes to, R - dp/2 or so).
    pub rmax: f64,
}

impl DropletMetrics {
    pub fn rel_error(&self) -> f64 {
        (self.jump - self.jump_exact) / self.jump_exact
    }
}

/// Radius of the circle (2-D) or sphere (3-D) with the volume of `n` particles.
fn equivalent_radius(n: f64, dp: f64, d3: bool) -> f64 {
    if d3 {
        (3.0 * n * dp.powi(3) / (4.0 * std::f64::consts::PI)).cbrt()
    } else {
        (n * dp * dp / std::f64::consts::PI).sqrt()
    }
}

/// The drop: the fluid phase with the fewest particles.
fn drop_phase(phase_of_id: &[u8], nphases: usize, first_fluid: usize) -> u8 {
    let mut count = vec![0usize; nphases];
    for &p in &phase_of_id[first_fluid..] {
        count[p as usize] += 1;
    }
    (0..nphases)
        .filter(|&k| count[k] > 0)
        .min_by_key(|&k| count[k])
        .unwrap_or(0) as u8
}

/// Centroid, second-moment semi-axes (x, z) and particles of the drop in one Part file.
fn drop_geometry(pd: &PartData, phase_of_id: &[u8], drop: u8) -> ([f64; 3], (f64, f64)) {
    let is_drop = |id: u32| phase_of_id[id as usize] == drop && id as u64 >= pd.id_limits[2];
    let mut c = [0.0; 3];
    let mut n = 0.0f64;
    for (p, &id) in pd.snap.pos.iter().zip(&pd.snap.idp) {
        if is_drop(id) {
            for k in 0..3 {
                c[k] += p[k];
            }
            n += 1.0;
        }
    }
    c.iter_mut().for_each(|x| *x /= n.max(1.0));
    let (mut sxx, mut szz) = (0.0, 0.0);
    for (p, &id) in pd.snap.pos.iter().zip(&pd.snap.idp) {
        if is_drop(id) {
            sxx += (p[0] - c[0]).powi(2);
            szz += (p[2] - c[2]).powi(2);
        }
    }
    // A uniform ellipse with semi-axes a, b has <x^2> = a^2/4.
    (c, (2.0 * (sxx / n).sqrt(), 2.0 * (szz / n).sqrt()))
}

/// What every droplet metric needs: the phases, which one is the drop, its radius.
struct DropSetup {
    m: MpConsts,
    phase_of_id: Vec<u8>,
    drop: u8,
    radius: f64,
    h: f64,
    d3: bool,
}

impl DropSetup {
    fn new(case: &Case) -> Result<Self> {
        let (t, phase_of_id) = super::two_phase(case)?;
        let m = MpConsts::new(case).expect("constants of a two-phase case");
        let first_fluid = case.nbound();
        let drop = drop_phase(&phase_of_id, t.phases.len(), first_fluid);
        let c = &case.constants;
        let d3 = !c.data2d;
        let ndrop = phase_of_id[first_fluid..]
            .iter()
            .filter(|&&p| p == drop)
            .count() as f64;
        Ok(DropSetup {
            m,
            drop,
            radius: equivalent_radius(ndrop, c.dp, d3),
            h: c.h,
            d3,
            phase_of_id,
        })
    }
    fn geometry(&self, pd: &PartData) -> ([f64; 3], (f64, f64)) {
        drop_geometry(pd, &self.phase_of_id, self.drop)
    }
    /// Distance of `p` from `centre` (in the x-z plane of a 2-D case).
    fn distance(&self, p: &[f64; 3], centre: &[f64; 3]) -> f64 {
        ((p[0] - centre[0]).powi(2)
            + if self.d3 {
                (p[1] - centre[1]).powi(2)
            } else {
                0.0
            }
            + (p[2] - centre[2]).powi(2))
        .sqrt()
    }
}

/// p_in - p_out of one Part file (see [`droplet_metrics`]); `None` without particles in
/// either region.
fn part_jump(pd: &PartData, ds: &DropSetup) -> Option<f64> {
    let (m, phase_of_id, drop, radius, h) = (&ds.m, &ds.phase_of_id, ds.drop, ds.radius, ds.h);
    let (centre, _) = ds.geometry(pd);
    let (mut pin, mut nin, mut pout, mut nout) = (0.0, 0.0, 0.0, 0.0);
    for ((p, &id), &rho) in pd.snap.pos.iter().zip(&pd.snap.idp).zip(&pd.snap.rho) {
        if (id as u64) < pd.id_limits[2] {
            continue;
        }
        let r = ds.distance(p, &centre);
        let ph = phase_of_id[id as usize];
        let press = phase_pressure(rho, &m.phases[ph as usize], m.p_background) as f64;
        if ph == drop && r < 0.5 * radius {
            pin += press;
            nin += 1.0;
        } else if ph != drop && r > radius + 3.0 * h {
            pout += press;
            nout += 1.0;
        }
    }
    (nin > 0.0 && nout > 0.0).then(|| pin / nin - pout / nout)
}

/// Laplace jump of a droplet run: the mean pressure of drop particles within R/2 of the
/// drop's centroid minus the mean pressure of the other phase beyond R + 3h, each from the
/// particle's own phase EOS, averaged over the Part files with t >= `from` (default: the
/// second half of the run).
pub fn droplet_metrics(case: &Case, out: &Path, from: Option<f64>) -> Result<DropletMetrics> {
    let ds = DropSetup::new(case)?;
    let files = part_files(out)?;
    let last = PartData::read(files.last().expect("non-empty"))?;
    let from = from.unwrap_or(0.5 * last.time);
    let (m, radius, d3, drop) = (&ds.m, ds.radius, ds.d3, ds.drop);
    let sigma = m.sigma as f64;
    let jump_exact = if d3 {
        2.0 * sigma / radius
    } else {
        sigma / radius
    };
    let (mut sum, mut nparts) = (0.0, 0usize);
    for f in &files {
        let pd = PartData::read(f)?;
        if pd.time + 1e-12 < from {
            continue;
        }
        if let Some(j) = part_jump(&pd, &ds) {
            sum += j;
            nparts += 1;
        }
    }
    if nparts == 0 {
        return Err(Error::Run(format!(
            "{}: no Part file at t >= {from} with particles inside and outside the drop",
            out.display()
        )));
    }
    let vmax = last
        .snap
        .vel
        .iter()
        .zip(&last.snap.idp)
        .filter(|(_, id)| **id as u64 >= last.id_limits[2])
        .map(|(v, _)| ((v[0] * v[0] + v[1] * v[1] + v[2] * v[2]) as f64).sqrt())
        .fold(0.0, f64::max);
    let mu = m.phases[drop as usize].mu as f64;
    let (centre, axes) = ds.geometry(&last);
    let rmax = last
        .snap
        .pos
        .iter()
        .zip(&last.snap.idp)
        .filter(|(_, id)| **id as u64 >= last.id_limits[2] && ds.phase_of_id[**id as usize] == drop)
        .map(|(p, _)| ds.distance(p, &centre))
        .fold(0.0, f64::max);
    Ok(DropletMetrics {
        nparts,
        time_from: from,
        radius,
        jump: sum / nparts as f64,
        jump_exact,
        vmax,
        capillary_number: mu * vmax / sigma,
        axes,
        rmax,
    })
}

/// Per Part file: time, the drop's semi-axes in x and z (oscillating droplet) and the jump
/// p_in - p_out (NaN when undefined).
pub fn drop_series(case: &Case, out: &Path) -> Result<Vec<[f64; 4]>> {
    let ds = DropSetup::new(case)?;
    part_files(out)?
        .iter()
        .map(|f| {
            let pd = PartData::read(f)?;
            let (_, (ax, az)) = ds.geometry(&pd);
            let j = part_jump(&pd, &ds).unwrap_or(f64::NAN);
            Ok([pd.time, ax, az, j])
        })
        .collect()
}

/// Radial profile of the last Part file: rows (r, phase, mean pressure, particles) in bins
/// of dp around the drop's centroid.
pub fn radial_profile(case: &Case, out: &Path) -> Result<Vec<(f64, u8, f64, usize)>> {
    let ds = DropSetup::new(case)?;
    let last = PartData::read(part_files(out)?.last().expect("non-empty"))?;
    let (centre, _) = ds.geometry(&last);
    let dp = case.constants.dp;
    let mut bins: std::collections::BTreeMap<(i64, u8), (f64, usize)> = Default::default();
    for ((p, &id), &rho) in last.snap.pos.iter().zip(&last.snap.idp).zip(&last.snap.rho) {
        if (id as u64) < last.id_limits[2] {
            continue;
        }
        let r = ds.distance(p, &centre);
        let ph = ds.phase_of_id[id as usize];
        let press = phase_pressure(rho, &ds.m.phases[ph as usize], ds.m.p_background) as f64;
        let e = bins.entry(((r / dp) as i64, ph)).or_insert((0.0, 0));
        e.0 += press;
        e.1 += 1;
    }
    Ok(bins
        .into_iter()
        .map(|((k, ph), (s, n))| ((k as f64 + 0.5) * dp, ph, s / n as f64, n))
        .collect())
}

/// Damped mode-2 oscillation fitted to a [`drop_series`]:
/// s(t) = ax - az = c + A exp(-gamma t) cos(omega t + phi).
#[derive(Debug, Clone, Copy)]
pub struct OscillationFit {
    /// Equilibrium offset c [m] (the relaxed drop's second moments differ a little on the
    /// particle lattice).
    pub offset: f64,
    /// Initial amplitude A [m].
    pub amplitude: f64,
    /// Decay rate gamma [1/s].
    pub decay: f64,
    /// Angular frequency omega [rad/s] of the damped oscillation.
    pub omega: f64,
    /// RMS residual of the fit [m].
    pub rms: f64,
}

impl OscillationFit {
    /// Period of the damped oscillation, 2 pi / omega: the period of the semi-axis
    /// oscillation that validation.md §7 compares with Lamb's.
    pub fn period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.omega
    }
}

/// Least-squares fit of s(t) = c + exp(-gamma t) (a cos(omega t) + b sin(omega t)) to the
/// whole series. For fixed (gamma, omega) the model is linear in (c, a, b), solved from its
/// 3 x 3 normal equations (variable projection); (gamma, omega) minimise the residual by a
/// grid search, zoomed ten times around the best point, from omega in [0.4, 2.5] times the
/// zero-crossing estimate (or 2 pi / (half the record)) and gamma in [0, omega].
///
/// Why a fit and not the zero crossings alone: the relaxed drop keeps a small offset c
/// (about 5 % of the initial amplitude on the lattice), and as the amplitude decays the
/// level s = 0 moves away from the mid-line, so crossings drift in phase and lengthen the
/// apparent period by several per cent (measured: the crossings stall at +5.3-5.5 % from R/dp
/// 40 to 80, the fit converges, BENCHMARKS.md). `None` when the series is too short or flat.
pub fn damped_oscillation_fit(series: &[[f64; 4]]) -> Option<OscillationFit> {
    let pts: Vec<(f64, f64)> = series.iter().map(|r| (r[0], r[1] - r[2])).collect();
    if pts.len() < 8 {
        return None;
    }
    let span = pts.last()?.0 - pts[0].0;
    if span <= 0.0 {
        return None;
    }
    let sse = |gamma: f64, omega: f64| -> Option<(f64, [f64; 3])> {
        let mut m = [[0.0f64; 3]; 3];
        let mut v = [0.0f64; 3];
        for &(t, y) in &pts {
            let e = (-gamma * t).exp();
            let f = [1.0, e * (omega * t).cos(), e * (omega * t).sin()];
            for i in 0..3 {
                v[i] += f[i] * y;
                for j in 0..3 {
                    m[i][j] += f[i] * f[j];
                }
            }
        }
        let x = solve3(m, v)?;
        let mut s = 0.0;
        for &(t, y) in &pts {
            let e = (-gamma * t).exp();
            let r = y - x[0] - e * (x[1] * (omega * t).cos() + x[2] * (omega * t).sin());
            s += r * r;
        }
        Some((s, x))
    };
    let w0 = oscillation_period(series).map_or(4.0 * std::f64::consts::PI / span, |t| {
        2.0 * std::f64::consts::PI / t
    });
    let (mut wlo, mut whi, mut glo, mut ghi) = (0.4 * w0, 2.5 * w0, 0.0, w0);
    let mut best: Option<(f64, f64, f64, [f64; 3])> = None;
    const N: usize = 24;
    for _ in 0..10 {
        for i in 0..=N {
            let w = wlo + (whi - wlo) * i as f64 / N as f64;
            for k in 0..=N {
                let g = glo + (ghi - glo) * k as f64 / N as f64;
                if let Some((s, x)) = sse(g, w)
                    && best.is_none_or(|b| s < b.0)
                {
                    best = Some((s, g, w, x));
                }
            }
        }
        let (_, g, w, _) = best?;
        let (dw, dg) = (2.0 * (whi - wlo) / N as f64, 2.0 * (ghi - glo) / N as f64);
        (wlo, whi) = ((w - dw).max(1e-9), w + dw);
        (glo, ghi) = ((g - dg).max(0.0), g + dg);
    }
    let (s, g, w, x) = best?;
    let amplitude = x[1].hypot(x[2]);
    if amplitude == 0.0 || !w.is_finite() {
        return None;
    }
    Some(OscillationFit {
        offset: x[0],
        amplitude,
        decay: g,
        omega: w,
        rms: (s / pts.len() as f64).sqrt(),
    })
}

/// Solves the 3 x 3 system m x = v (Gaussian elimination with partial pivoting); `None`
/// when it is singular.
fn solve3(mut m: [[f64; 3]; 3], mut v: [f64; 3]) -> Option<[f64; 3]> {
    for c in 0..3 {
        let p = (c..3).max_by(|&a, &b| m[a][c].abs().total_cmp(&m[b][c].abs()))?;
        if m[p][c].abs() < 1e-300 {
            return None;
        }
        m.swap(c, p);
        v.swap(c, p);
        for r in c + 1..3 {
            let f = m[r][c] / m[c][c];
            for k in c..3 {
                m[r][k] -= f * m[c][k];
            }
            v[r] -= f * v[c];
        }
    }
    let mut x = [0.0; 3];
    for r in (0..3).rev() {
        let mut s = v[r];
        for k in r + 1..3 {
            s -= m[r][k] * x[k];
        }
        x[r] = s / m[r][r];
    }
    Some(x)
}

/// Period of the mode-2 oscillation from a [`drop_series`] by zero crossings: s(t) = ax - az
/// crosses zero twice per period; the period is the mean time between crossings two apart
/// (same direction), over the crossings while |s| between them still exceeds 5 % of its
/// initial value (linear interpolation between Part files). With a constant amplitude an
/// offset of the equilibrium shape would not bias it; with the decaying amplitude of a real
/// drop it does (see [`damped_oscillation_fit`], the metric of the benchmarks). `None` with
/// fewer than three crossings.
pub fn oscillation_period(series: &[[f64; 4]]) -> Option<f64> {
    let s: Vec<(f64, f64)> = series.iter().map(|r| (r[0], r[1] - r[2])).collect();
    let s0 = s.first()?.1.abs();
    let mut crossings = Vec::new();
    let mut peak = s0;
    for w in s.windows(2) {
        let ((t0, a), (t1, b)) = (w[0], w[1]);
        if a.signum() != b.signum() && a != 0.0 {
            if peak < 0.05 * s0 {
                break;
            }
            crossings.push(t0 + (t1 - t0) * a / (a - b));
            peak = 0.0;
        }
        peak = peak.max(b.abs());
    }
    if crossings.len() < 3 {
        return None;
    }
    let periods: Vec<f64> = crossings.windows(3).map(|w| w[2] - w[0]).collect();
    Some(periods.iter().sum::<f64>() / periods.len() as f64)
}

/// Lamb's period of mode n of a 2-D drop (validation.md §7):
/// omega^2 = (n^3 - n) sigma / ((rho_in + rho_out) R^3).
pub fn lamb_period_2d(n: f64, sigma: f64, rho_in: f64, rho_out: f64, radius: f64) -> f64 {
    let w2 = (n * n * n - n) * sigma / ((rho_in + rho_out) * radius.powi(3));
    2.0 * std::f64::consts::PI / w2.sqrt()
}

#[cfg(test)]
mod fit_tests {
    use super::*;

    fn series(c: f64, a: f64, g: f64, w: f64, phi: f64, noise: f64) -> Vec<[f64; 4]> {
        (0..200)
            .map(|k| {
                let t = 0.005 * k as f64;
                // deterministic "noise": a fast, small oscillation
                let s = c + a * (-g * t).exp() * (w * t + phi).cos() + noise * (377.0 * t).sin();
                [t, 0.2 + 0.5 * s, 0.2 - 0.5 * s, 0.0]
            })
            .collect()
    }

    #[test]
    fn fit_recovers_a_damped_oscillation_with_offset() {
        let f = damped_oscillation_fit(&series(0.0016, 0.035, 3.1, 18.7, 0.1, 0.0)).unwrap();
        assert!((f.omega / 18.7 - 1.0).abs() < 1e-6, "{f:?}");
        assert!((f.decay - 3.1).abs() < 1e-5, "{f:?}");
        assert!((f.offset - 0.0016).abs() < 1e-8, "{f:?}");
        assert!((f.amplitude - 0.035).abs() < 1e-7, "{f:?}");
        let f = damped_oscillation_fit(&series(0.0016, 0.035, 3.1, 18.7, 0.1, 0.001)).unwrap();
        assert!((f.omega / 18.7 - 1.0).abs() < 5e-3, "{f:?}");
    }

    #[test]
    fn zero_crossings_are_biased_by_offset_and_decay() {
        // The case the fit exists for: offset 5 % of the amplitude, decay 3 1/s.
        let s = series(0.0016, 0.035, 3.1, 18.7, 0.0, 0.0);
        let t_true = 2.0 * std::f64::consts::PI / 18.7;
        let t_cross = oscillation_period(&s).unwrap();
        let t_fit = damped_oscillation_fit(&s).unwrap().period();
        assert!((t_fit / t_true - 1.0).abs() < 1e-6);
        assert!((t_cross / t_true - 1.0).abs() > 10.0 * (t_fit / t_true - 1.0).abs());
    }
}
