//! Surface files for GenCase's `drawfilestl` and `drawfilevtk`: STL, binary (80-byte header,
//! triangle count, 50 bytes a triangle) or ASCII (`solid` ... `facet` ... `vertex x y z` ...),
//! and legacy VTK (its polygons as fans of triangles), and the transformation
//! of `<drawscale>`, `<drawrotate>` and `<drawmove>` (in that order: scaled about the origin,
//! turned about x, then y, then z, in degrees, then moved).

use crate::error::{Error, Result};
use std::path::Path;

pub type Triangle = [[f64; 3]; 3];

/// The triangles of a legacy-VTK surface (`output::vtk_read`, which checks that every corner
/// is a point of the file), each polygon a fan from its first corner.
pub fn read_vtk_triangles(path: &Path) -> Result<Vec<Triangle>> {
    let s = crate::output::vtk_read::read_surface(path)?;
    let corner = |i: u32| s.points[i as usize];
    let mut tris = Vec::new();
    for poly in &s.polys {
        for k in 1..poly.len().saturating_sub(1) {
            tris.push([corner(poly[0]), corner(poly[k]), corner(poly[k + 1])]);
        }
    }
    if tris.is_empty() {
        return Err(Error::case(path, "the VTK file holds no polygons"));
    }
    Ok(tris)
}

/// The triangles of an STL file.
pub fn read_stl(path: &Path) -> Result<Vec<Triangle>> {
    let b = std::fs::read(path).map_err(|e| Error::io(path, e))?;
    let bad = |m: String| Error::case(path, m);
    if b.len() >= 84 {
        let n = u32::from_le_bytes([b[80], b[81], b[82], b[83]]) as usize;
        if n.checked_mul(50).and_then(|s| s.checked_add(84)) == Some(b.len()) {
            let f = |o: usize| f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]) as f64;
            return Ok((0..n)
                .map(|t| {
                    let o = 84 + 50 * t + 12;
                    std::array::from_fn(|v| std::array::from_fn(|c| f(o + 12 * v + 4 * c)))
                })
                .collect());
        }
    }
    let text = std::str::from_utf8(&b).map_err(|_| {
        bad(
            "neither a binary STL (its size does not match its triangle count) nor an ASCII one"
                .into(),
        )
    })?;
    if !text.trim_start().starts_with("solid") {
        return Err(bad(
            "neither a binary STL nor an ASCII one (no 'solid')".into()
        ));
    }
    let mut tris = Vec::new();
    let mut cur: Vec<[f64; 3]> = Vec::new();
    for (k, line) in text.lines().enumerate() {
        let mut w = line.split_whitespace();
        match w.next() {
            Some("vertex") => {
                let v: Vec<f64> = w
                    .map(|x| x.parse::<f64>())
                    .collect::<std::result::Result<_, _>>()
                    .map_err(|_| {
                        bad(format!(
                            "line {}: a vertex that is not three numbers",
                            k + 1
                        ))
                    })?;
                if v.len() != 3 {
                    return Err(bad(format!(
                        "line {}: a vertex that is not three numbers",
                        k + 1
                    )));
                }
                cur.push([v[0], v[1], v[2]]);
            }
            Some("endfacet") => {
                if cur.len() != 3 {
                    return Err(bad(format!(
                        "line {}: a facet of {} vertices",
                        k + 1,
                        cur.len()
                    )));
                }
                tris.push([cur[0], cur[1], cur[2]]);
                cur.clear();
            }
            _ => {}
        }
    }
    if tris.is_empty() {
        return Err(bad("no facets".into()));
    }
    Ok(tris)
}

/// Scale, then turns about x, y and z (degrees), then a move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    pub scale: [f64; 3],
    pub angles: [f64; 3],
    pub shift: [f64; 3],
}

impl Placement {
    pub fn apply(&self, p: [f64; 3]) -> [f64; 3] {
        let mut q: [f64; 3] = std::array::from_fn(|k| p[k] * self.scale[k]);
        for (axis, deg) in self.angles.iter().enumerate() {
            if *deg == 0.0 {
                continue;
            }
            let (s, c) = deg.to_radians().sin_cos();
            let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
            let (a, b) = (q[i], q[j]);
            q[i] = c * a - s * b;
            q[j] = s * a + c * b;
        }
        std::array::from_fn(|k| q[k] + self.shift[k])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn binary_and_ascii_read_the_same() {
        let dir = std::env::temp_dir().join(format!("sphyrna-stl-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let tri = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.5, 2.0]];
        let mut b = vec![0u8; 80];
        b.extend_from_slice(&1u32.to_le_bytes());
        b.extend_from_slice(&[0u8; 12]);
        for v in tri {
            for c in v {
                b.extend_from_slice(&(c as f32).to_le_bytes());
            }
        }
        b.extend_from_slice(&[0u8; 2]);
        std::fs::write(dir.join("b.stl"), &b).unwrap();
        std::fs::write(
            dir.join("a.stl"),
            "solid t\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 0 0.5 2\n  endloop\n endfacet\nendsolid t\n",
        )
        .unwrap();
        assert_eq!(read_stl(&dir.join("b.stl")).unwrap(), vec![tri]);
        assert_eq!(read_stl(&dir.join("a.stl")).unwrap(), vec![tri]);
        std::fs::write(
            dir.join("c.stl"),
            "solid t\n facet\n vertex 0 0\n endfacet\n",
        )
        .unwrap();
        let e = read_stl(&dir.join("c.stl")).unwrap_err().to_string();
        assert!(e.contains("c.stl") && e.contains("line 3"), "{e}");
        std::fs::remove_dir_all(&dir).ok();
    }

    #[test]
    fn placement_scales_turns_then_moves() {
        let p = Placement {
            scale: [2.0; 3],
            angles: [0.0, 0.0, 90.0],
            shift: [1.0, 0.0, 0.0],
        };
        let q = p.apply([1.0, 0.0, 0.0]);
        assert!(
            (q[0] - 1.0).abs() < 1e-12 && (q[1] - 2.0).abs() < 1e-12 && q[2] == 0.0,
            "{q:?}"
        );
    }
}
