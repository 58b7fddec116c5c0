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
