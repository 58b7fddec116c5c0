//! GenCase's shape files (`<setshapemode>`, `<shapeout>`; formats.md §4.8): the surfaces of
//! the drawn shapes as VTK polygons, each with the global mk of what drew it, for ParaView and
//! for BoundaryVTK, which moves them with the bodies.
//!
//! A shape is a closed polyhedron (a box, a prism, a tessellated sphere, cylinder or
//! ellipsoid) of which the faces the draw selected are kept: a box's `boxfill` faces (all six
//! for `solid`), a prism's faces not in its `mask`. As GenCase, a 2-D case keeps the shapes'
//! 3-D extents (a box drawn from y = -1 to 1 stays a box). Two versions are written:
//! `actual` (also spelt `real`), the shape as defined, and `dp`, the shape inflated by dp/2 —
//! every face moved out by dp/2, so that it wraps the particle volumes of its nodes. The
//! inflated corner solves n_i . d = dp/2 for the outward normals n_i of the faces that meet
//! there (least squares where more than three meet, the least-norm solution where fewer do).
//!
//! Counts as GenCase 5.0 reports them (`FileShapes> _Dp.vtk shapes:10 points:16`): a shape
//! a face (a prism's base and top as fans of triangles), the points of a shape those its kept
//! faces use, each once; `scripts/gencase-parity.sh` compares them with GenCase's.

use super::xml::{Ctx, Node};
use crate::error::Result;
use crate::vec3::{cross, dot, norm, solve3, sub};
use std::path::{Path, PathBuf};

/// Tessellation of round shapes: segments around a circle.
const ROUND_SEGMENTS: usize = 24;

/// Which shapes `shapeout` writes: versions (`actual`/`real`, `dp`) and matter (`bound`,
/// `fluid`, `void`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ShapeMode {
    pub actual: bool,
    pub dp: bool,
    pub bound: bool,
    pub fluid: bool,
    pub void: bool,
}

impl Default for ShapeMode {
    /// The shapes as defined, of the boundaries.
    fn default() -> Self {
        ShapeMode {
            actual: true,
            dp: false,
            bound: true,
            fluid: false,
            void: false,
        }
    }
}

impl ShapeMode {
    /// `<setshapemode>actual | dp | bound</setshapemode>`.
    pub fn parse(ctx: &Ctx, n: Node) -> Result<Self> {
        let mut m = ShapeMode {
            actual: false,
            dp: false,
            bound: false,
            fluid: false,
            void: false,
        };
        for w in n.text().unwrap_or("").split('|').map(str::trim) {
            match w.to_ascii_lowercase().as_str() {
                "actual" | "real" => m.actual = true,
                "dp" => m.dp = true,
                "bound" => m.bound = true,
                "fluid" => m.fluid = true,
                "void" => m.void = true,
                "" => {}
                o => return Err(ctx.err(n, format!("unknown shape mode '{o}'"))),
            }
        }
        Ok(m)
    }
}

/// What drew a shape: nothing (`setmkvoid`), a boundary or a fluid of that mk (mkbound or
/// mkfluid).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Matter {
    Void,
    Bound(u32),
    Fluid(u32),
}

/// A closed polyhedron and the faces of it that are drawn.
#[derive(Debug, Clone, PartialEq)]
pub struct Shape {
    pub matter: Matter,
    pub points: Vec<[f64; 3]>,
    /// Every face (point indices, counter-clockwise seen from outside).
    pub faces: Vec<Vec<usize>>,
    /// Whether each face is drawn.
    pub drawn: Vec<bool>,
    /// Faces turned inwards (`setnormalinvert`): counter-clockwise seen from inside.
    pub inverted: bool,
}

/// Newell's normal of the face `face` (indices into `pts`).
fn newell(pts: &[[f64; 3]], face: &[usize]) -> [f64; 3] {
    super::planar::newell(&face.iter().map(|&i| pts[i]).collect::<Vec<_>>())
}

/// The least-squares (or least-norm) displacement d with n_i . d = h for unit normals n_i.
fn offset_for(normals: &[[f64; 3]], h: f64) -> [f64; 3] {
    // Distinct directions only: faces of one plane count once.
    let mut ns: Vec<[f64; 3]> = Vec::new();
    for n in normals {
        if !ns.iter().any(|m| dot(*m, *n) > 1.0 - 1e-9) {
            ns.push(*n);
        }
    }
    match ns.len() {
        0 => [0.0; 3],
        1 => ns[0].map(|c| c * h),
        2 => {
            // d = a n0 + b n1 with the Gram system [1 c; c 1] (a, b) = (h, h).
            let c = dot(ns[0], ns[1]);
            let s = h / (1.0 + c);
            std::array::from_fn(|k| s * (ns[0][k] + ns[1][k]))
        }
        _ => {
            // Normal equations (N^T N) d = N^T h.
            let mut a = [[0.0; 3]; 3];
            let mut r = [0.0; 3];
            for n in &ns {
                for i in 0..3 {
                    r[i] += n[i] * h;
                    for j in 0..3 {
                        a[i][j] += n[i] * n[j];
                    }
                }
            }
            solve3(a, r).unwrap_or_else(|| offset_for(&ns[..2], h))
        }
    }
}

impl Shape {
    /// A box from corner `a` to `b` with its faces `faces[axis][min, max]` drawn.
    pub fn cuboid(matter: Matter, a: [f64; 3], b: [f64; 3], faces: [[bool; 2]; 3]) -> Self {
        let (lo, hi): ([f64; 3], [f64; 3]) = (
            std::array::from_fn(|k| a[k].min(b[k])),
            std::array::from_fn(|k| a[k].max(b[k])),
        );
        // Corner c has x = hi when bit 0 is set, y bit 1, z bit 2.
        let points = (0..8)
            .map(|c| std::array::from_fn(|k| if c >> k & 1 == 1 { hi[k] } else { lo[k] }))
            .collect();
        let all = [
            ([0, 4, 6, 2], (0, 0)), // x min
            ([1, 3, 7, 5], (0, 1)), // x max
            ([0, 1, 5, 4], (1, 0)), // y min
            ([2, 6, 7, 3], (1, 1)), // y max
            ([0, 2, 3, 1], (2, 0)), // z min
            ([4, 5, 7, 6], (2, 1)), // z max
        ];
        Shape {
            matter,
            points,
            faces: all.iter().map(|(f, _)| f.to_vec()).collect(),
            drawn: all.iter().map(|(_, (k, s))| faces[*k][*s]).collect(),
            inverted: false,
        }
    }

    /// A prism of base `base` and top `top` (N corners each, corner k of the top over corner
    /// k of the base); `masked(face)` tells the faces not drawn, numbered as GenCase: 1 the
    /// base, 2 the top, 3 + k the side from corner k to k + 1.
    pub fn prism(
        matter: Matter,
        base: &[[f64; 3]],
        top: &[[f64; 3]],
        masked: impl Fn(usize) -> bool,
    ) -> Self {
        let n = base.len();
        let mut points = base.to_vec();
        points.extend_from_slice(top);
        // Counter-clockwise from outside: the base's normal points away from the top.
        let top_ring: Vec<usize> = (n..2 * n).collect();
        let flip = dot(
            newell(&points, &top_ring),
            sub(centroid(top), centroid(base)),
        ) < 0.0;
        // GenCase's face numbers; the base and the top as fans of triangles, as GenCase
        // counts them (a quadrilateral base is two shapes).
        let mut numbered: Vec<(usize, Vec<usize>)> = Vec::new();
        for k in 1..n - 1 {
            numbered.push((1, vec![0, k + 1, k]));
            numbered.push((2, vec![n, n + k, n + k + 1]));
        }
        for k in 0..n {
            let j = (k + 1) % n;
            numbered.push((3 + k, vec![k, j, n + j, n + k]));
        }
        if flip {
            numbered.iter_mut().for_each(|(_, f)| f.reverse());
        }
        let drawn = numbered.iter().map(|(f, _)| !masked(*f)).collect();
        let faces = numbered.into_iter().map(|(_, f)| f).collect();
        Shape {
            matter,
            points,
            faces,
            drawn,
            inverted: false,
        }
    }

    /// The sheet swept by the polyline `line` along `e` (`drawextrude`): a quad per segment,
    /// corners a, b, b + e, a + e (facing (b - a) x e).
    pub fn sheet(matter: Matter, line: &[[f64; 3]], e: [f64; 3]) -> Self {
        let n = line.len();
        let points = line
            .iter()
            .copied()
            .chain(line.iter().map(|p| std::array::from_fn(|k| p[k] + e[k])))
            .collect();
        let faces: Vec<Vec<usize>> = (0..n.saturating_sub(1))
            .map(|i| vec![i, i + 1, n + i + 1, n + i])
            .collect();
        Shape {
            matter,
            points,
            drawn: vec![true; faces.len()],
            faces,
            inverted: false,
        }
    }

    /// A cylinder of radius `r` between the axis ends `a` and `b`, every face drawn.
    pub fn cylinder(matter: Matter, a: [f64; 3], b: [f64; 3], r: f64) -> Self {
        let axis = sub(b, a);
        let (u, v) = perpendiculars(axis);
        let ring = |c: [f64; 3]| -> Vec<[f64; 3]> {
            (0..ROUND_SEGMENTS)
                .map(|s| {
                    let t = std::f64::consts::TAU * s as f64 / ROUND_SEGMENTS as f64;
                    std::array::from_fn(|k| c[k] + r * (t.cos() * u[k] + t.sin() * v[k]))
                })
                .collect()
        };
        Shape::prism(matter, &ring(a), &ring(b), |_| false)
    }

    /// An ellipsoid of centre `c` and semi-axes `radii` (a sphere when they are equal),
    /// tessellated in latitude and longitude, every face drawn.
    pub fn ellipsoid(matter: Matter, c: [f64; 3], radii: [f64; 3]) -> Self {
        // GenCase's: 24 around and 24 from pole to pole (554 points and 576 faces).
        let (nlon, nlat) = (ROUND_SEGMENTS, ROUND_SEGMENTS);
        let at = |lat: usize, lon: usize| -> [f64; 3] {
            let th = std::f64::consts::PI * lat as f64 / nlat as f64;
            let ph = std::f64::consts::TAU * lon as f64 / nlon as f64;
            [
                c[0] + radii[0] * th.sin() * ph.cos(),
                c[1] + radii[1] * th.sin() * ph.sin(),
                c[2] - radii[2] * th.cos(),
            ]
        };
        let mut points = vec![at(0, 0)];
        for lat in 1..nlat {
            for lon in 0..nlon {
                points.push(at(lat, lon));
            }
        }
        points.push(at(nlat, 0));
        let ring = |lat: usize, lon: usize| 1 + (lat - 1) * nlon + lon % nlon;
        let last = points.len() - 1;
        let mut faces = Vec::new();
        for lon in 0..nlon {
            faces.push(vec![0, ring(1, lon + 1), ring(1, lon)]);
            faces.push(vec![last, ring(nlat - 1, lon), ring(nlat - 1, lon + 1)]);
            for lat in 1..nlat - 1 {
                faces.push(vec![
                    ring(lat, lon),
                    ring(lat, lon + 1),
                    ring(lat + 1, lon + 1),
                    ring(lat + 1, lon),
                ]);
            }
        }
        let drawn = vec![true; faces.len()];
        let mut s = Shape {
            matter,
            points,
            faces,
            drawn,
            inverted: false,
        };
        // The winding above is outward for a right-handed frame; make sure of it.
        if dot(newell(&s.points, &s.faces[0]), sub(s.points[0], c)) < 0.0 {
            s.faces.iter_mut().for_each(|f| f.reverse());
        }
        s
    }

    /// A flat polygon (a 2-D `drawpolygon`, in the x-z plane), its one face drawn; its
    /// outward normals for inflating are those of its edges, in its plane.
    pub fn polygon(matter: Matter, pts: &[[f64; 3]]) -> Self {
        Shape {
            matter,
            points: pts.to_vec(),
            faces: vec![(0..pts.len()).collect()],
            drawn: vec![true],
            inverted: false,
        }
    }

    /// A triangle mesh (an STL surface), every triangle drawn.
    pub fn mesh(matter: Matter, tris: &[[[f64; 3]; 3]]) -> Self {
        Shape {
            matter,
            points: tris.iter().flatten().copied().collect(),
            faces: (0..tris.len())
                .map(|t| vec![3 * t, 3 * t + 1, 3 * t + 2])
                .collect(),
            drawn: vec![true; tris.len()],
            inverted: false,
        }
    }

    /// Unit outward normals of the faces (zero for a degenerate face).
    fn face_normals(&self) -> Vec<[f64; 3]> {
        self.faces
            .iter()
            .map(|f| {
                let n = newell(&self.points, f);
                let l = norm(n);
                if l > 0.0 { n.map(|c| c / l) } else { [0.0; 3] }
            })
            .collect()
    }

    /// The shape facing the other way: every face's corners in the opposite order.
    pub fn invert(&mut self) {
        self.faces.iter_mut().for_each(|f| f.reverse());
        self.inverted = !self.inverted;
    }

    /// The shape with every face moved out by `h` (GenCase's `dp` version, h = dp/2): out of
    /// the body, whichever way its faces are turned.
    pub fn inflated(&self, h: f64) -> Shape {
        let h = if self.inverted { -h } else { h };
        let mut around: Vec<Vec<[f64; 3]>> = vec![Vec::new(); self.points.len()];
        if self.faces.len() == 1 {
            // A flat polygon grows in its plane: the outward normals of its edges.
            let f = &self.faces[0];
            let pn = newell(&self.points, f);
            for (k, &i) in f.iter().enumerate() {
                let j = f[(k + 1) % f.len()];
                let e = cross(sub(self.points[j], self.points[i]), pn);
                let l = norm(e);
                if l > 0.0 {
                    around[i].push(e.map(|c| c / l));
                    around[j].push(e.map(|c| c / l));
                }
            }
        } else {
            for (f, n) in self.faces.iter().zip(self.face_normals()) {
                if n != [0.0; 3] {
                    f.iter().for_each(|&i| around[i].push(n));
                }
            }
        }
        // Corners that coincide (a prism side of zero width) move as one.
        let first: Vec<usize> = (0..self.points.len())
            .map(|i| {
                (0..=i)
                    .find(|&j| self.points[j] == self.points[i])
                    .unwrap_or(i)
            })
            .collect();
        for i in 0..self.points.len() {
            if first[i] != i {
                let ns = std::mem::take(&mut around[i]);
                around[first[i]].extend(ns);
            }
        }
        let points = (0..self.points.len())
            .map(|i| {
                let d = offset_for(&around[first[i]], h);
                std::array::from_fn(|k| self.points[i][k] + d[k])
            })
            .collect();
        Shape {
            points,
            ..self.clone()
        }
    }

    /// The drawn faces and the points they use, renumbered (each point once).
    pub fn drawn_mesh(&self) -> (Vec<[f64; 3]>, Vec<Vec<u32>>) {
        let mut map: Vec<Option<u32>> = vec![None; self.points.len()];
        let mut pts = Vec::new();
        let mut polys = Vec::new();
        for (f, _) in self.faces.iter().zip(&self.drawn).filter(|(_, d)| **d) {
            let poly = f
                .iter()
                .map(|&i| {
                    *map[i].get_or_insert_with(|| {
                        pts.push(self.points[i]);
                        (pts.len() - 1) as u32
                    })
                })
                .collect();
            polys.push(poly);
        }
        // Corners that coincide (a prism side of zero width) are one point.
        dedupe(pts, polys)
    }
}

fn dedupe(pts: Vec<[f64; 3]>, polys: Vec<Vec<u32>>) -> (Vec<[f64; 3]>, Vec<Vec<u32>>) {
    let mut out: Vec<[f64; 3]> = Vec::new();
    let remap: Vec<u32> = pts
        .iter()
        .map(|p| match out.iter().position(|q| q == p) {
            Some(k) => k as u32,
            None => {
                out.push(*p);
                (out.len() - 1) as u32
            }
        })
        .collect();
    let polys = polys
        .into_iter()
        .map(|f| f.into_iter().map(|i| remap[i as usize]).collect())
        .collect();
    (out, polys)
}

fn centroid(pts: &[[f64; 3]]) -> [f64; 3] {
    let n = pts.len() as f64;
    std::array::from_fn(|k| pts.iter().map(|p| p[k]).sum::<f64>() / n)
}

/// Two unit vectors perpendicular to `axis` and to each other.
fn perpendiculars(axis: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let l = norm(axis).max(f64::MIN_POSITIVE);
    let w = axis.map(|c| c / l);
    let helper = if w[0].abs() < 0.9 {
        [1.0, 0.0, 0.0]
    } else {
        [0.0, 1.0, 0.0]
    };
    let u = cross(w, helper);
    let lu = norm(u);
    let u = u.map(|c| c / lu);
    (u, cross(w, u))
}

/// Shapes collected since the last `shapeout`, and the files written.
#[derive(Debug, Clone, Default)]
pub struct ShapeRecorder {
    pub mode: ShapeMode,
    pending: Vec<Shape>,
    /// `shapeout`s in order: the file name part (`file=""` gives `Name__Actual.vtk`), the
    /// mode then and the shapes it selected.
    pub outs: Vec<ShapeOut>,
}

/// One `shapeout`.
#[derive(Debug, Clone)]
pub struct ShapeOut {
    pub file: String,
    pub mode: ShapeMode,
    pub shapes: Vec<Shape>,
}

impl ShapeRecorder {
    pub fn add(&mut self, s: Shape) {
        let keep = match s.matter {
            Matter::Void => self.mode.void,
            Matter::Bound(_) => self.mode.bound,
            Matter::Fluid(_) => self.mode.fluid,
        };
        if keep && s.drawn.iter().any(|&d| d) {
            self.pending.push(s);
        }
    }
    /// `<shapeout file="…" reset="…">`: the shapes drawn since the last `shapeout` (those
    /// drawn before too with `reset="false"` there).
    pub fn shapeout(&mut self, file: &str, reset: bool) {
        let shapes = if reset {
            std::mem::take(&mut self.pending)
        } else {
            self.pending.clone()
        };
        self.outs.push(ShapeOut {
            file: file.to_string(),
            mode: self.mode,
            shapes,
        });
    }
}

/// A shape file written: its name, the shapes and points in it, and the global mk and
/// mkbound of the boundaries in it (`<vtkout><vtkfile>` of `Name.xml`).
#[derive(Debug, Clone, PartialEq)]
pub struct ShapeFile {
    pub name: String,
    pub shapes: usize,
    pub points: usize,
    pub mk: Vec<u32>,
    pub mkbound: Vec<u32>,
}

/// Writes the files of every `shapeout` next to `base` (`base_<file>_Dp.vtk`, then
/// `_Actual.vtk`, as the mode asks), polygons with the cell array `Mk` (global mk: mkbound
/// + mkboundfirst, mkfluid + mkfluidfirst, 0 for void).
pub fn write_shape_files(
    outs: &[ShapeOut],
    base: &Path,
    dp: f64,
    mkboundfirst: u32,
    mkfluidfirst: u32,
) -> Result<Vec<ShapeFile>> {
    let stem = base
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let mut files = Vec::new();
    for o in outs {
        for (on, suffix, h) in [(o.mode.dp, "Dp", 0.5 * dp), (o.mode.actual, "Actual", 0.0)] {
            if !on {
                continue;
            }
            let name = format!("{stem}_{}_{suffix}.vtk", o.file);
            let path: PathBuf = base.with_file_name(&name);
            let (mut pts, mut polys, mut mks) = (Vec::new(), Vec::new(), Vec::new());
            let (mut mk, mut mkbound) = (Vec::new(), Vec::new());
            for s in &o.shapes {
                let s = if h > 0.0 { s.inflated(h) } else { s.clone() };
                let (p, f) = s.drawn_mesh();
                let gmk = match s.matter {
                    Matter::Void => 0,
                    Matter::Bound(m) => {
                        mkbound.push(m);
                        mk.push(m + mkboundfirst);
                        m + mkboundfirst
                    }
                    Matter::Fluid(m) => m + mkfluidfirst,
                };
                let off = pts.len() as u32;
                mks.extend(std::iter::repeat_n(gmk, f.len()));
                polys.extend(
                    f.into_iter()
                        .map(|c| c.into_iter().map(|i| i + off).collect()),
                );
                pts.extend(p);
            }
            crate::output::vtk::write_polygons(
                &path,
                "sphyrna GenCase shapes",
                &pts,
                &polys,
                &[crate::output::vtk::VtkArray::u32("Mk", &mks)],
            )?;
            mk.sort_unstable();
            mk.dedup();
            mkbound.sort_unstable();
            mkbound.dedup();
            files.push(ShapeFile {
                name,
                shapes: polys.len(),
                points: pts.len(),
                mk,
                mkbound,
            });
        }
    }
    Ok(files)
}

/// A list of numbers as GenCase writes it: runs of consecutive ones as `a-b` (`10-11,20`).
pub fn ranges(v: &[u32]) -> String {
    let mut out: Vec<String> = Vec::new();
    let mut i = 0;
    while i < v.len() {
        let mut j = i;
        while j + 1 < v.len() && v[j + 1] == v[j] + 1 {
            j += 1;
        }
        out.push(if j > i {
            format!("{}-{}", v[i], v[j])
        } else {
            v[i].to_string()
        });
        i = j + 1;
    }
    out.join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn counts(s: &Shape) -> (usize, usize) {
        let (p, f) = s.drawn_mesh();
        (f.len(), p.len())
    }

    #[test]
    fn counts_are_those_gencase_reports() {
        let m = Matter::Bound(0);
        let all = [[true; 2]; 3];
        // 03_MovingSquare: a box of four faces and a solid one give 10 shapes, 16 points.
        let tank = Shape::cuboid(
            m,
            [0.0, -1.0, 0.0],
            [10.0, 1.0, 5.0],
            [[true; 2], [false; 2], [true; 2]],
        );
        let square = Shape::cuboid(m, [1.0, -1.0, 2.0], [2.0, 1.0, 3.0], all);
        let (a, b) = (counts(&tank), counts(&square));
        assert_eq!((a.0 + b.0, a.1 + b.1), (10, 16));
        // A single face: 1 shape, 4 points.
        let bottom = Shape::cuboid(
            m,
            [0.0; 3],
            [1.0; 3],
            [[false; 2], [false; 2], [true, false]],
        );
        assert_eq!(counts(&bottom), (1, 4));
        // 09 PistonBeach's beach: a prism of 4 corners (two equal), faces 1, 2, 6 and 7 masked:
        // 3 shapes, 6 points.
        let base = [
            [19.0, -1.0, 1.0],
            [9.0, -1.0, 0.0],
            [-0.5, -1.0, 0.0],
            [-0.5, -1.0, 0.0],
        ];
        let top = base.map(|p| [p[0], 1.0, p[2]]);
        let beach = Shape::prism(m, &base, &top, |f| [1, 2, 6, 7].contains(&f));
        assert_eq!(counts(&beach), (3, 6));
        // 10_WavesPistonAWAS's dike, a prism of 4 corners and no mask: its base and top are
        // two triangles each, 8 shapes of 8 points.
        let base = [
            [8.75, -1.0, 0.0],
            [9.0, -1.0, 0.7],
            [10.0, -1.0, 0.7],
            [10.25, -1.0, 0.0],
        ];
        let top = base.map(|p| [p[0], 1.0, p[2]]);
        assert_eq!(counts(&Shape::prism(m, &base, &top, |_| false)), (8, 8));
    }

    #[test]
    fn faces_point_outwards_and_inflating_moves_them_by_h() {
        let m = Matter::Bound(0);
        let check = |s: &Shape, c: [f64; 3]| {
            for (f, n) in s.faces.iter().zip(s.face_normals()) {
                if n != [0.0; 3] {
                    assert!(
                        dot(
                            n,
                            sub(
                                centroid(&f.iter().map(|&i| s.points[i]).collect::<Vec<_>>()),
                                c
                            )
                        ) > 0.0
                    );
                }
            }
        };
        let b = Shape::cuboid(m, [0.0; 3], [1.0, 2.0, 3.0], [[true; 2]; 3]);
        check(&b, [0.5, 1.0, 1.5]);
        let i = b.inflated(0.1);
        let (lo, hi) = (i.points[0], i.points[7]);
        for k in 0..3 {
            assert!((lo[k] + 0.1).abs() < 1e-12);
        }
        assert!(
            (hi[0] - 1.1).abs() < 1e-12
                && (hi[1] - 2.1).abs() < 1e-12
                && (hi[2] - 3.1).abs() < 1e-12
        );
        // A prism whose base is given clockwise: still outward; its sloped side moves by h
        // along its normal.
        let base = [[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [2.0, 0.0, 0.0]];
        let top = base.map(|p| [p[0], 1.0, p[2]]);
        let p = Shape::prism(m, &base, &top, |_| false);
        check(&p, [2.0 / 3.0, 0.5, 1.0 / 3.0]);
        let q = p.inflated(0.1);
        let n = p.face_normals();
        for (f, nf) in p.faces.iter().zip(&n) {
            for &v in f {
                let d = dot(sub(q.points[v], p.points[v]), *nf);
                assert!((d - 0.1).abs() < 1e-12, "{d}");
            }
        }
        let s = Shape::ellipsoid(m, [1.0, 2.0, 3.0], [0.5; 3]);
        check(&s, [1.0, 2.0, 3.0]);
        let c = Shape::cylinder(m, [0.0; 3], [0.0, 0.0, 1.0], 0.3);
        check(&c, [0.0, 0.0, 0.5]);
        // A flat polygon grows in its plane.
        let sq = Shape::polygon(
            m,
            &[[0.0; 3], [1.0, 0.0, 0.0], [1.0, 0.0, 1.0], [0.0, 0.0, 1.0]],
        );
        let g = sq.inflated(0.1);
        assert!((g.points[0][0] + 0.1).abs() < 1e-12 && (g.points[0][2] + 0.1).abs() < 1e-12);
        assert_eq!(g.points[0][1], 0.0);
    }

    #[test]
    fn lists_are_written_as_ranges() {
        assert_eq!(ranges(&[10, 11, 20]), "10-11,20");
        assert_eq!(ranges(&[10]), "10");
        assert_eq!(ranges(&[]), "");
    }
}
