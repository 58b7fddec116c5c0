//! Deck-impact metrics (validation.md §10.5): peak pressure per transducer as the maximum
//! and as the median of the per-wave maxima, and the pre-impact air-cushion pressure (the
//! pressure while the point is still in air, the paper's Fig. 4 point), from the probe CSVs
//! of a run (`GaugesPress_<name>.csv`, `GaugesKcorr_<name>.csv`, MeasureTool's layout).

use crate::error::{Error, Result};
use std::path::Path;

/// One probe file: point positions, times and one series per point.
#[derive(Debug, Clone, PartialEq)]
pub struct ProbeSeries {
    pub points: Vec<[f64; 3]>,
    pub time: Vec<f64>,
    pub values: Vec<Vec<f64>>,
}

/// Reads a MeasureTool-layout scalar CSV (three position lines, a column line, then
/// `Part;Time;v0;v1;...`).
pub fn read_probe_csv(path: &Path) -> Result<ProbeSeries> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut lines = text.lines();
    let mut pos: Vec<Vec<f64>> = Vec::new();
    for axis in 0..3 {
        let l = lines
            .next()
            .ok_or_else(|| Error::case(path, format!("missing position line {}", axis + 1)))?;
        pos.push(
            l.split(';')
                .skip(2)
                .filter_map(|v| v.trim().parse().ok())
                .collect(),
        );
    }
    let n = pos[0].len();
    if pos.iter().any(|p| p.len() != n) || n == 0 {
        return Err(Error::case(path, "position lines of different lengths"));
    }
    lines.next();
    let mut time = Vec::new();
    let mut values = vec![Vec::new(); n];
    for (ln, l) in lines.enumerate() {
        let f: Vec<f64> = l.split(';').filter_map(|v| v.trim().parse().ok()).collect();
        if f.len() != n + 2 {
            return Err(Error::case(
                path,
                format!(
                    "data line {}: {} numbers, expected {}",
                    ln + 1,
                    f.len(),
                    n + 2
                ),
            ));
        }
        time.push(f[1]);
        for k in 0..n {
            values[k].push(f[2 + k]);
        }
    }
    Ok(ProbeSeries {
        points: (0..n).map(|k| [pos[0][k], pos[1][k], pos[2][k]]).collect(),
        time,
        values,
    })
}

/// Peak statistics of one transducer over the whole waves of period `period` from `t0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Peaks {
    pub max: f64,
    /// Median of the per-wave maxima.
    pub median: f64,
    /// Median of the per-wave minima (suction).
    pub min_median: f64,
    pub waves: usize,
}

fn median(mut v: Vec<f64>) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Windows [t0 + k T, t0 + (k+1) T) that the series covers completely.
fn wave_windows(time: &[f64], period: f64, t0: f64) -> Vec<(usize, usize)> {
    let tend = time.last().copied().unwrap_or(0.0);
    let mut w = Vec::new();
    let mut a = t0;
    while a + period <= tend + 1e-9 {
        let i0 = time.partition_point(|&t| t < a);
        let i1 = time.partition_point(|&t| t < a + period);
        if i1 > i0 {
            w.push((i0, i1));
        }
        a += period;
    }
    w
}

pub fn peaks(s: &ProbeSeries, k: usize, period: f64, t0: f64) -> Peaks {
    let v = &s.values[k];
    let w = wave_windows(&s.time, period, t0);
    let maxes: Vec<f64> = w
        .iter()
        .map(|&(a, b)| v[a..b].iter().copied().fold(f64::NEG_INFINITY, f64::max))
        .collect();
    let mins: Vec<f64> = w
        .iter()
        .map(|&(a, b)| v[a..b].iter().copied().fold(f64::INFINITY, f64::min))
        .collect();
    Peaks {
        max: maxes.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        median: median(maxes),
        min_median: median(mins),
        waves: w.len(),
    }
}

/// The pre-impact pressure at transducer k: per wave, the largest pressure while the liquid
/// kernel sum there is below 0.5 (the point is in air, ahead of the water), taken in the
/// 0.1 T before the water arrives; the median over the waves (NaN without such instants).
pub fn pre_impact(press: &ProbeSeries, kcorr: &ProbeSeries, k: usize, period: f64, t0: f64) -> f64 {
    let (p, c) = (&press.values[k], &kcorr.values[k]);
    let n = p.len().min(c.len());
    let mut per_wave = Vec::new();
    for (a, b) in wave_windows(&press.time[..n], period, t0) {
        // First wet instant of the wave, then the dry stretch just before it.
        let Some(wet) = (a + 1..b).find(|&i| c[i] >= 0.5 && c[i - 1] < 0.5) else {
            continue;
        };
        let t_wet = press.time[wet];
        let v = (a..wet)
            .filter(|&i| press.time[i] >= t_wet - 0.1 * period && c[i] < 0.5)
            .map(|i| p[i])
            .fold(f64::NEG_INFINITY, f64::max);
        if v.is_finite() {
            per_wave.push(v);
        }
    }
    median(per_wave)
}
