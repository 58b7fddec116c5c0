//! Motion input files (formats.md §7): plain text, one sample per line, separator detected
//! among whitespace, `;` and `,`; columns named by 0-based indices; linear interpolation.

use crate::error::{Error, Result};
use std::path::Path;

/// A displacement history: times and, per axis, the column values (None: axis not driven).
#[derive(Debug, Clone, PartialEq)]
pub struct MotionFile {
    /// The name as the case XML gives it (relative to the case's folder) and the file read.
    pub name: String,
    pub path: std::path::PathBuf,
    pub times: Vec<f64>,
    pub axes: [Option<Vec<f64>>; 3],
}

impl MotionFile {
    /// Reads `path`, taking time from column `ft` and x, y, z from `fxyz` (None: not driven).
    pub fn read(name: &str, path: &Path, ft: usize, fxyz: [Option<usize>; 3]) -> Result<Self> {
        let text = std::fs::read(path).map_err(|e| Error::io(path, e))?;
        // Latin-1 tolerant: motion files from Windows tools may hold non-UTF-8 comments.
        let text: String = text.iter().map(|&b| b as char).collect();
        let mut times = Vec::new();
        let mut cols: [Vec<f64>; 3] = Default::default();
        for (ln, line) in text.lines().enumerate() {
            let l = line.trim();
            if l.is_empty() || l.starts_with('#') {
                continue;
            }
            let fields: Vec<&str> = l
                .split(|c: char| c == ';' || c == ',' || c.is_whitespace())
                .filter(|s| !s.is_empty())
                .collect();
            let get = |k: usize| -> Option<f64> { fields.get(k).and_then(|s| s.parse().ok()) };
            let Some(t) = get(ft) else {
                // A header line before any sample is skipped; later ones are errors.
                if times.is_empty() {
                    continue;
                }
                return Err(Error::case(
                    path,
                    format!("line {}: no number in time column {ft}", ln + 1),
                ));
            };
            if let Some(&last) = times.last()
                && t < last
            {
                return Err(Error::case(
                    path,
                    format!(
                        "line {}: time {t} is before the previous sample {last}",
                        ln + 1
                    ),
                ));
            }
            times.push(t);
            for a in 0..3 {
                if let Some(c) = fxyz[a] {
                    let v = get(c).ok_or_else(|| {
                        Error::case(path, format!("line {}: no number in column {c}", ln + 1))
                    })?;
                    cols[a].push(v);
                }
            }
        }
        if times.len() < 2 {
            return Err(Error::case(
                path,
                "a motion file needs at least two samples",
            ));
        }
        let [cx, cy, cz] = cols;
        let pick = |a: usize, v: Vec<f64>| fxyz[a].map(|_| v);
        Ok(MotionFile {
            name: name.to_string(),
            path: path.to_path_buf(),
            times,
            axes: [pick(0, cx), pick(1, cy), pick(2, cz)],
        })
    }

    /// Position (file values) and slope at time `t`; held constant outside the samples.
    pub fn sample(&self, t: f64) -> ([f64; 3], [f64; 3]) {
        let ts = &self.times;
        let n = ts.len();
        // Last sample with time <= t (repeated times: the later one).
        let k = ts.partition_point(|&x| x <= t);
        let (i, f, inside) = if k == 0 {
            (0, 0.0, false)
        } else if k >= n {
            (n - 2, 1.0, false)
        } else {
            let i = k - 1;
            let dt = ts[i + 1] - ts[i];
            (i, if dt > 0.0 { (t - ts[i]) / dt } else { 1.0 }, true)
        };
        let mut pos = [0.0; 3];
        let mut vel = [0.0; 3];
        for a in 0..3 {
            if let Some(v) = &self.axes[a] {
                pos[a] = v[i] + f * (v[i + 1] - v[i]);
                let dt = ts[i + 1] - ts[i];
                if inside && dt > 0.0 {
                    vel[a] = (v[i + 1] - v[i]) / dt;
                }
            }
        }
        (pos, vel)
    }
}
