//! MeasureTool points files (formats.md §6.2): `POINTS`, `POINTSLIST` (begin / step / count)
//! and `POINTSENDLIST` (begin / step / end) sections; `#` starts a comment.

use crate::error::{Error, Result};
use std::path::Path;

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
                let n: [usize; 3] = std::array::from_fn(|k| {
                    if section == "POINTSLIST" {
                        c[k].max(1.0) as usize
                    } else if s[k] != 0.0 {
                        ((c[k] - b[k]) / s[k] + 1e-9).floor() as usize + 1
                    } else {
                        1
                    }
                });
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
                rows.clear();
            }
            _ => unreachable!(),
        }
        Ok(())
    };
    let mut last_line = 0;
    for (ln, line) in text.lines().enumerate() {
        last_line = ln + 1;
        let l = line.trim();
        if l.is_empty() || l.starts_with('#') {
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
