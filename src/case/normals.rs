//! Boundary normals for mDBC, as GenCase computes them from `<normals>` (English et al. 2022,
//! Comput. Part. Mech. 9:1; DualSPHysics 5.4): for each fixed or moving boundary particle,
//! the vector from the particle to the boundary it belongs to, the surface of a geometry
//! file (usually the case's own shape file drawn dp/2 inside the fluid, `[CaseName]_hdp_Actual.vtk`).
//! The solver doubles it into the vector to the particle's ghost node.
//!
//! A face of the geometry counts for a particle when it faces away from the particle (the
//! particle lies behind its plane: the faces of a geometry for normals are turned towards the
//! fluid, with `setnormalinvert` where a body's outside is not), its plane is within
//! `distanceh` h of the particle and the face within as much of the particle's projection on
//! it. Of those faces (Marrone et al. 2011, CMAME 200:1526, for the choice
//! at corners):
//! * when the particle's projection falls inside some face within reach, the nearest such
//!   face gives the normal; several at the same distance (an inner corner) give the
//!   direction of the mean of their normal vectors, long enough to reach the farthest of
//!   their planes along it (but not beyond 1.5 times the reach);
//! * otherwise (an outer corner) the nearest edge point of the faces gives it, or, where three
//!   different faces' edges are equally near, the point where their three planes meet;
//! * a particle with no face in reach gets no normal (zero).
//!
//! The normals go into `Name.bi4` as the float3 array `BoundNor` (one per boundary
//! particle, formats.md §2.3), as GenCase 5.4 writes them.

use super::planar::PlanarPolygon;
use super::xml::{Ctx, Node, elements};
use super::{BlockKind, Case};
use crate::error::{Error, Result};
use crate::output::vtk::{VtkArray, write_points, write_polygons};
use crate::output::vtk_read::read_surface;
use crate::vec3::{dot, norm, solve3, sub};
use rayon::prelude::*;
use std::path::{Path, PathBuf};

/// `<normals>` of a case definition.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalsDef {
    /// The reach, in h (`distanceh`, 2 by default).
    pub distanceh: f64,
    /// The geometry file (`geometryfile file`), `[CaseName]` not yet replaced.
    pub geometry_file: String,
    /// `svshapes`: the geometry's faces with their normals, `Name_NormalsShapes.vtk`.
    pub save_shapes: bool,
    /// `svnormals`: the boundary particles with their normals, `Name_Normals.vtk`.
    pub save_normals: bool,
    /// The line of `<normals>`, for messages.
    pub line: u32,
}

impl NormalsDef {
    /// Reads `<normals>`; any element it does not know is refused by name.
    pub fn read(ctx: &Ctx, n: Node) -> Result<Self> {
        let mut d = NormalsDef {
            distanceh: 2.0,
            geometry_file: String::new(),
            save_shapes: false,
            save_normals: false,
            line: ctx.line(n),
        };
        for c in elements(n) {
            match c.tag_name().name() {
                "distanceh" => {
                    d.distanceh = ctx.num(c, "value")?;
                    if !(d.distanceh.is_finite() && d.distanceh > 0.0) {
                        return Err(ctx.err(c, "distanceh must be a positive number"));
                    }
                }
                "geometryfile" => {
                    d.geometry_file = c
                        .attribute("file")
                        .map(|s| s.trim().to_string())
                        .filter(|s| !s.is_empty())
                        .ok_or_else(|| ctx.err(c, "missing attribute file"))?;
                }
                "svshapes" => d.save_shapes = ctx.bool_attr(c, "value")?.unwrap_or(true),
                "svnormals" => d.save_normals = ctx.bool_attr(c, "value")?.unwrap_or(true),
                o => {
                    return Err(ctx.err(
                        c,
                        format!("<{o}> of <normals> is not supported by sphyrna's GenCase"),
                    ));
                }
            }
        }
        if d.geometry_file.is_empty() {
            return Err(ctx.err(
                n,
                "<normals> needs <geometryfile file=\"...\"> (the boundary's surface, VTK)",
            ));
        }
        Ok(d)
    }
}

/// A face of the geometry: its plane and its corners.
pub struct Face {
    plane: PlanarPolygon,
    corners: Vec<[f64; 3]>,
    lo: [f64; 3],
    hi: [f64; 3],
}

impl Face {
    /// The face through `corners` (in order, turned by the right-hand rule); None when it
    /// has no area.
    pub fn new(corners: Vec<[f64; 3]>) -> Option<Face> {
        let plane = PlanarPolygon::new(&corners)?;
        let lo = std::array::from_fn(|k| corners.iter().map(|c| c[k]).fold(f64::MAX, f64::min));
        let hi = std::array::from_fn(|k| corners.iter().map(|c| c[k]).fold(f64::MIN, f64::max));
        Some(Face {
            plane,
            corners,
            lo,
            hi,
        })
    }
    pub fn normal(&self) -> [f64; 3] {
        self.plane.normal
    }
    /// The point of the face's edges nearest to `q`.
    fn nearest_edge_point(&self, q: [f64; 3]) -> [f64; 3] {
        let mut best = self.corners[0];
        let mut best_d = f64::MAX;
        for k in 0..self.corners.len() {
            let (a, b) = (self.corners[k], self.corners[(k + 1) % self.corners.len()]);
            let e = sub(b, a);
            let l2 = dot(e, e);
            let t = if l2 > 0.0 {
                (dot(sub(q, a), e) / l2).clamp(0.0, 1.0)
            } else {
                0.0
            };
            let p = std::array::from_fn(|i| a[i] + t * e[i]);
            let d = norm(sub(p, q));
            if d < best_d {
                best_d = d;
                best = p;
            }
        }
        best
    }
    /// Whether the face's bounding box is farther than `reach` from `p`.
    fn out_of_reach(&self, p: [f64; 3], reach: f64) -> bool {
        (0..3).any(|k| p[k] < self.lo[k] - reach || p[k] > self.hi[k] + reach)
    }
}

/// A face that counts for a particle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Candidate {
    /// The face's unit normal.
    pub normal: [f64; 3],
    /// The particle's distance behind the face's plane (> 0).
    pub depth: f64,
    /// Whether the particle's projection on the plane falls inside the face.
    pub inside: bool,
    /// The face's point nearest to the particle: the projection, or an edge point.
    pub limit: [f64; 3],
}

/// The faces of `faces` that count for the particle at `p` (behind their plane, the plane
/// and the face from the projection each within `reach`); `tol` is the tolerance of the
/// inside test.
pub fn candidates(p: [f64; 3], faces: &[Face], reach: f64, tol: f64) -> Vec<Candidate> {
    let mut out = Vec::new();
    for f in faces {
        if f.out_of_reach(p, 2.0 * reach) {
            continue;
        }
        let n = f.plane.normal;
        let depth = -f.plane.distance(p);
        if depth <= tol {
            continue;
        }
        let proj: [f64; 3] = std::array::from_fn(|k| p[k] + depth * n[k]);
        let inside = f.plane.contains_projection(p, tol);
        let limit = if inside {
            proj
        } else {
            f.nearest_edge_point(proj)
        };
        // GenCase's reach: the plane within it, and the face within it of the projection
        // (392,173 candidates in mdbc/04_Dambreak, as GenCase 5.0's count).
        if depth <= reach && norm(sub(limit, proj)) <= reach {
            out.push(Candidate {
                normal: n,
                depth,
                inside,
                limit,
            });
        }
    }
    out
}

fn same(a: [f64; 3], b: [f64; 3], tol: f64) -> bool {
    (0..3).all(|k| (a[k] - b[k]).abs() <= tol)
}

/// The boundary normal of the particle at `p` from its candidate faces `c` (module doc):
/// the vector from the particle to the boundary, zero when no face is in reach.
pub fn boundary_normal(p: [f64; 3], c: &[Candidate], reach: f64, tol: f64) -> [f64; 3] {
    let inside_min = c
        .iter()
        .filter(|k| k.inside)
        .map(|k| k.depth)
        .fold(f64::MAX, f64::min);
    if inside_min <= reach {
        // Distinct faces (by normal) of the projections inside, the nearest of them.
        let mut sel: Vec<&Candidate> = Vec::new();
        for k in c.iter().filter(|k| k.inside) {
            if !sel.iter().any(|s| same(s.normal, k.normal, tol)) {
                sel.push(k);
            }
        }
        let near: Vec<&Candidate> = sel
            .into_iter()
            .filter(|k| (k.depth - inside_min).abs() <= tol)
            .collect();
        if near.len() > 1 {
            let m = near.len() as f64;
            let v: [f64; 3] = std::array::from_fn(|i| {
                near.iter().map(|k| k.normal[i] * k.depth).sum::<f64>() / m
            });
            let lv = norm(v);
            if lv > 0.0 {
                let u = v.map(|x| x / lv);
                // Along u, the distance to each plane n . x = depth is depth / (u . n).
                let len = near
                    .iter()
                    .map(|k| k.depth / dot(u, k.normal))
                    .filter(|d| *d >= 0.0)
                    .fold(f64::MAX, f64::min);
                let len = if len == f64::MAX { 0.0 } else { len };
                if len <= 1.5 * reach {
                    return u.map(|x| x * len);
                }
            }
        }
        return sub(near[0].limit, p);
    }
    if c.is_empty() {
        return [0.0; 3];
    }
    // No projection inside a face in reach: the nearest edge points, one per distinct face
    // (by normal, the nearest of each).
    let mut sel: Vec<&Candidate> = Vec::new();
    for k in c {
        match sel.iter().position(|s| same(s.normal, k.normal, tol)) {
            Some(i) => {
                if norm(sub(k.limit, p)) < norm(sub(sel[i].limit, p)) {
                    sel[i] = k;
                }
            }
            None => sel.push(k),
        }
    }
    let dist = |k: &Candidate| norm(sub(k.limit, p));
    let dmin = sel.iter().map(|k| dist(k)).fold(f64::MAX, f64::min);
    let near: Vec<&Candidate> = sel
        .iter()
        .copied()
        .filter(|k| (dist(k) - dmin).abs() <= tol)
        .collect();
    let differ = near.iter().any(|k| !same(k.limit, near[0].limit, tol));
    if near.len() == 3 && differ {
        // The corner where the three planes meet: n_i . x = n_i . (p + depth_i n_i).
        let a = [near[0].normal, near[1].normal, near[2].normal];
        let r = std::array::from_fn(|i| dot(a[i], p) + near[i].depth);
        if let Some(x) = solve3(a, r) {
            return sub(x, p);
        }
    }
    let best = sel
        .iter()
        .min_by(|a, b| dist(a).total_cmp(&dist(b)))
        .expect("candidates not empty");
    sub(best.limit, p)
}

/// The normals of the particles at `pos` against `faces` (a reach of `reach`, tolerances of
/// 1e-4 dp), with the number of candidate faces found over all of them.
pub fn compute(pos: &[[f64; 3]], faces: &[Face], reach: f64, dp: f64) -> (Vec<[f64; 3]>, usize) {
    let tol = 1e-4 * dp;
    let per: Vec<([f64; 3], usize)> = pos
        .par_iter()
        .map(|&p| {
            let c = candidates(p, faces, reach, tol);
            (boundary_normal(p, &c, reach, tol), c.len())
        })
        .collect();
    let count = per.iter().map(|x| x.1).sum();
    (per.into_iter().map(|x| x.0).collect(), count)
}

/// The faces of a surface (points and polygons, e.g. read from a VTK file); faces without
/// area are left out.
pub fn faces_of(points: &[[f64; 3]], polys: &[Vec<u32>]) -> Vec<Face> {
    polys
        .iter()
        .filter_map(|f| Face::new(f.iter().map(|&i| points[i as usize]).collect()))
        .collect()
}

/// What GenCase's normals computed, for its log and `Name.bi4`.
#[derive(Debug, Clone)]
pub struct NormalsReport {
    /// One per boundary particle (fixed and moving computed, floating zero), in id order.
    pub normals: Vec<[f32; 3]>,
    /// The particles evaluated (fixed and moving).
    pub evaluated: usize,
    /// The geometry's faces.
    pub faces: usize,
    /// The candidate faces found over all particles (GenCase's "normals" count).
    pub candidates: usize,
    pub distanceh: f64,
    pub reach: f64,
    /// The particles evaluated that got no normal.
    pub without: usize,
    /// The time the computation took.
    pub seconds: f64,
    /// The files written (the geometry file read first).
    pub files: Vec<PathBuf>,
}

/// GenCase's normals of `case` as `nd` asks, the geometry file found beside the output
/// `base` (where GenCase writes the shape files) or else beside the definition; writes the
/// debug files `nd` asks for.
pub fn gencase_normals(case: &Case, nd: &NormalsDef, base: &Path) -> Result<NormalsReport> {
    let name = nd.geometry_file.replace("[CaseName]", &case_name(base));
    let beside_out = base.parent().unwrap_or(Path::new(".")).join(&name);
    let beside_def = case.source.parent().unwrap_or(Path::new(".")).join(&name);
    let file = if beside_out.is_file() {
        beside_out
    } else if beside_def.is_file() {
        beside_def
    } else {
        return Err(Error::case(
            &case.source,
            format!(
                "line {}: <normals>: the geometry file '{name}' is neither at {} nor at {}",
                nd.line,
                beside_out.display(),
                beside_def.display()
            ),
        ));
    };
    let surface = read_surface(&file)?;
    let faces = faces_of(&surface.points, &surface.polys);
    let reach = nd.distanceh * case.constants.h;
    let npb = case.count(BlockKind::Fixed) + case.count(BlockKind::Moving);
    let pos = &case.particles.pos[..npb];
    let clock = std::time::Instant::now();
    let (normals, candidates) = compute(pos, &faces, reach, case.constants.dp);
    let seconds = clock.elapsed().as_secs_f64();
    let without = normals.iter().filter(|n| **n == [0.0; 3]).count();
    let mut out: Vec<[f32; 3]> = normals.iter().map(|n| n.map(|c| c as f32)).collect();
    out.resize(case.nbound(), [0.0; 3]);
    let mut files = vec![file];
    let title = format!("{} (GenCase output of sphyrna)", case.name);
    if nd.save_normals {
        let path = PathBuf::from(format!("{}_Normals.vtk", base.display()));
        let idp = &case.particles.idp[..npb];
        let nor = &out[..npb];
        let size: Vec<f32> = normals.iter().map(|n| norm(*n) as f32).collect();
        write_points(
            &path,
            &title,
            pos,
            &[
                VtkArray::u32("Idp", idp),
                VtkArray::vec3("Normal", nor),
                VtkArray::f32("NormalSize", &size),
            ],
        )?;
        files.push(path);
    }
    if nd.save_shapes {
        let path = PathBuf::from(format!("{}_NormalsShapes.vtk", base.display()));
        let n: Vec<[f32; 3]> = faces.iter().map(|f| f.normal().map(|c| c as f32)).collect();
        write_polygons(
            &path,
            &title,
            &surface.points,
            &surface.polys,
            &[VtkArray::vec3("Normal", &n)],
        )?;
        files.push(path);
    }
    Ok(NormalsReport {
        normals: out,
        evaluated: npb,
        faces: faces.len(),
        candidates,
        distanceh: nd.distanceh,
        reach,
        without,
        seconds,
        files,
    })
}

/// The case name of the output `base` (its file name).
fn case_name(base: &Path) -> String {
    base.file_name()
        .and_then(|f| f.to_str())
        .unwrap_or("Case")
        .to_string()
}

/// The unit normal of the triangle p, q, r (right-hand rule), for tests.
#[cfg(test)]
fn unit_normal(p: [f64; 3], q: [f64; 3], r: [f64; 3]) -> [f64; 3] {
    let n = crate::vec3::cross(sub(q, p), sub(r, p));
    let l = norm(n);
    n.map(|x| x / l)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The quad of corners a, b, b + e, a + e (its normal (b - a) x e).
    fn quad(a: [f64; 3], b: [f64; 3], e: [f64; 3]) -> Face {
        let add = |p: [f64; 3]| std::array::from_fn(|k| p[k] + e[k]);
        Face::new(vec![a, b, add(b), add(a)]).unwrap()
    }

    /// A 2-D tank corner: the wall x = 0.01 (normal +x) and the floor z = 0.01 (normal +z),
    /// both extruded along y, as the wedge's geometry for normals.
    fn corner() -> Vec<Face> {
        let e = [0.0, 0.2, 0.0];
        vec![
            quad([0.01, -0.1, 0.71], [0.01, -0.1, 0.01], e),
            quad([0.01, -0.1, 0.01], [0.84, -0.1, 0.01], e),
        ]
    }

    #[test]
    fn faces_turn_by_the_right_hand_rule() {
        let f = corner();
        assert!(same(f[0].normal(), [1.0, 0.0, 0.0], 1e-12));
        assert!(same(f[1].normal(), [0.0, 0.0, 1.0], 1e-12));
        let n = unit_normal([0.0; 3], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]);
        assert!(same(n, [0.0, 0.0, 1.0], 1e-12));
    }

    #[test]
    fn a_wall_particle_points_to_its_wall() {
        let (dp, reach) = (0.02, 0.08);
        let (n, count) = compute(
            &[[-0.02, 0.0, 0.4], [0.5, 0.0, -0.04]],
            &corner(),
            reach,
            dp,
        );
        assert!(same(n[0], [0.03, 0.0, 0.0], 1e-12), "{:?}", n[0]);
        assert!(same(n[1], [0.0, 0.0, 0.05], 1e-12), "{:?}", n[1]);
        assert_eq!(count, 2);
        // In front of the wall (the fluid side), or out of reach: no normal.
        let (n, count) = compute(&[[0.1, 0.0, 0.4], [-0.2, 0.0, 0.4]], &corner(), reach, dp);
        assert_eq!(n, vec![[0.0; 3]; 2]);
        assert_eq!(count, 0);
    }

    #[test]
    fn a_corner_particle_points_to_the_corner() {
        // Behind both faces, its projections outside both: the corner edge (0.01, 0.01).
        let (n, count) = compute(&[[-0.02, 0.0, -0.04]], &corner(), 0.08, 0.02);
        assert!(same(n[0], [0.03, 0.0, 0.05], 1e-12), "{:?}", n[0]);
        assert_eq!(count, 2);
        // On the diagonal, the projection inside both faces at one depth (an inner corner of
        // the particles, x = z): the mean direction, long enough to reach both planes.
        let faces = vec![
            quad([0.01, -0.1, 0.71], [0.01, -0.1, -0.2], [0.0, 0.2, 0.0]),
            quad([-0.2, -0.1, 0.01], [0.84, -0.1, 0.01], [0.0, 0.2, 0.0]),
        ];
        let (n, _) = compute(&[[-0.02, 0.0, -0.02]], &faces, 0.08, 0.02);
        assert!(same(n[0], [0.03, 0.0, 0.03], 1e-12), "{:?}", n[0]);
    }

    #[test]
    fn three_faces_meet_at_an_outer_corner() {
        // The inside corner of a box turned inwards (a tank), seen from behind all three
        // walls: the normal reaches the corner point where the planes meet.
        let faces = vec![
            Face::new(vec![
                [0.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [0.0, 1.0, 1.0],
                [0.0, 0.0, 1.0],
            ])
            .unwrap(),
            Face::new(vec![
                [0.0, 0.0, 0.0],
                [0.0, 0.0, 1.0],
                [1.0, 0.0, 1.0],
                [1.0, 0.0, 0.0],
            ])
            .unwrap(),
            Face::new(vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.0, 1.0, 0.0],
            ])
            .unwrap(),
        ];
        for f in &faces {
            assert!(dot(f.normal(), [1.0, 1.0, 1.0]) > 0.0);
        }
        let p = [-0.01, -0.01, -0.01];
        let (n, count) = compute(&[p], &faces, 0.05, 0.01);
        assert_eq!(count, 3);
        assert!(same(n[0], [0.01, 0.01, 0.01], 1e-12), "{:?}", n[0]);
    }
}
