//! MeasureTool points files (formats.md §6.2): `POINTS`, `POINTSLIST` (begin / step / count)
//! and `POINTSENDLIST` (begin / step / end) sections; `#` starts a comment. And points that
//! move (`-pointspos`): BoundaryVTK's `-saveposmotion` CSV, a row a PART.

use crate::error::{Error, Result};
use std::path::Path;

/// The points begin + (i, j, k) step for i < n[0], j < n[1], k < n[2], x fastest.
pub fn grid_points(b: [f64; 3], s: [f64; 3], n: [usize; 3]) -> Vec<[f64; 3]> {
    let mut pts = Vec::with_capacity(n.iter().product());
    for z in 0..n[2] {
        for y in 0..n[1] {
            for x in 0..n[0] {
                pts.push([
                    b[0] + x as f64 * s[0],
                    b[1] + y as f64 * s[1],
                    b[2] + z as f64 * s[2],
                ]);
            }
        }
    }
    pts
}

/// The number of points per axis from `b` to `e` by `s` (`POINTSENDLIST`, `ptels`): one on
/// an axis of step 0.
pub fn counts_to_end(b: [f64; 3], s: [f64; 3], e: [f64; 3]) -> [usize; 3] {
    std::array::from_fn(|k| {
        if s[k] != 0.0 {
            ((e[k] - b[k]) / s[k] + 1e-9).floor().max(0.0) as usize + 1
        } else {
            1
        }
    })
}

/// The points of a MeasureTool points file.
pub fn read_points(path: &Path) -> Result<Vec<[f64; 3]>> {
    let raw = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let text: String = raw.iter().map(|&c| c as char).collect();
    let mut pts = Vec::new();
    let mut section = String::new();
    let mut rows: Vec<[f64; 3]> = Vec::new();
    let flush = |section: &str,
                 rows: &mut Vec<[f64; 3]>,
                 pts: &mut Vec<[f64; 3]>,
                 line: usize|
     -> Result<()> {
        match section {
            "" => {}
            "POINTS" => pts.append(rows),
            "POINTSLIST" | "POINTSENDLIST" => {
                if rows.len() != 3 {
                    return Err(Error::case(
                        path,
                        format!(
                            "{section} before line {line} needs exactly 3 rows (begin, step, count/end), found {}",
                            rows.len()
                        ),
                    ));
                }
                let (b, s, c) = (rows[0], rows[1], rows[2]);
                let n = if section == "POINTSLIST" {
                    c.map(|k| k.max(1.0) as usize)
                } else {
                    counts_to_end(b, s, c)
                };
                pts.extend(grid_points(b, s, n));
                rows.clear();
            }
            _ => unreachable!(),
        }
        Ok(())
    };
    let mut last_line = 0;
    for (ln, line) in text.lines().enumerate() {
        last_line = ln + 1;
        // '#' starts a comment, also after a section's keyword ("POINTSLIST #H1").
        let l = line.split('#').next().unwrap_or("").trim();
        if l.is_empty() {
            continue;
        }
        let up = l.to_ascii_uppercase();
        if up == "POINTS" || up == "POINTSLIST" || up == "POINTSENDLIST" {
            flush(&section, &mut rows, &mut pts, ln + 1)?;
            section = up;
            continue;
        }
        if section.is_empty() {
            return Err(Error::case(
                path,
                format!("line {}: values before a POINTS/POINTSLIST section", ln + 1),
            ));
        }
        let v: Vec<f64> = l
            .split(|c: char| c.is_whitespace() || c == ';' || c == ',')
            .filter(|s| !s.is_empty())
            .map(|s| s.parse::<f64>())
            .collect::<std::result::Result<_, _>>()
            .map_err(|_| {
                Error::case(path, format!("line {}: '{l}' is not three numbers", ln + 1))
            })?;
        if v.len() != 3 {
            return Err(Error::case(
                path,
                format!("line {}: expected 3 numbers, found {}", ln + 1, v.len()),
            ));
        }
        rows.push([v[0], v[1], v[2]]);
    }
    flush(&section, &mut rows, &mut pts, last_line)?;
    if pts.is_empty() {
        return Err(Error::case(path, "no points defined"));
    }
    Ok(pts)
}

/// Points that move, by PART (`-pointspos FILE`): a `;`-separated CSV of a header line and
/// rows `Part;Time;x;y;z[;x;y;z...]`, as BoundaryVTK's `-saveposmotion` writes it. Every row
/// must hold the same number of points.
pub fn read_points_pos(path: &Path) -> Result<std::collections::BTreeMap<u32, Vec<[f64; 3]>>> {
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let mut out = std::collections::BTreeMap::new();
    let mut width = None;
    for (k, line) in text.lines().enumerate().skip(1) {
        let line = line.trim().trim_end_matches(';');
        if line.is_empty() {
            continue;
        }
        let bad = |m: &str| Error::case(path, format!("line {}: {m}", k + 1));
        let f: Vec<&str> = line.split(';').map(str::trim).collect();
        if f.len() < 5 || !(f.len() - 2).is_multiple_of(3) {
            return Err(bad("expected Part;Time;x;y;z (and further x;y;z)"));
        }
        if *width.get_or_insert(f.len()) != f.len() {
            return Err(bad("a row with another number of points than the first"));
        }
        let part: u32 = f[0]
            .parse()
            .map_err(|_| bad(&format!("'{}' is not a PART number", f[0])))?;
        let v: Vec<f64> = f[2..]
            .iter()
            .map(|w| {
                w.parse::<f64>()
                    .map_err(|_| bad(&format!("'{w}' is not a number")))
            })
            .collect::<Result<_>>()?;
        out.insert(
            part,
            v.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
        );
    }
    if out.is_empty() {
        return Err(Error::case(path, "no rows of points"));
    }
    Ok(out)
}
