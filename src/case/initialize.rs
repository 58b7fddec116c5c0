//! `<execution><special><initialize>`: the solver's own boundary normals for mDBC, as
//! DualSPHysics 5.x sets them when it loads a case (JDsInitialize, `boundnormal_plane`), for
//! the cases that give no `<normals>` to GenCase (the mDBC Poiseuille example). Each
//! `<boundnormal_plane mkbound="K">` takes the boundary particles of mkbound K (a list such
//! as "0,2-4"), a plane of normal `<normal>` (into the fluid) through `<point>`, or with
//! `<point auto="true">` through the middle of the particles' box moved to the box's face
//! along the normal plus `<limitdist vdp>` (0.5) dp beyond it, and gives each particle the
//! vector to its orthogonal projection on the plane, where it is within `<maxdisth v>` (2) h
//! (zero beyond). `<boundnormal_cylinder>` (`<center1>`, `<center2>`, `<radius v>`, `<inside
//! v>`, `<maxdisth v>`) and `<boundnormal_sphere>` (`<center>`, `<radius v>`, `<inside v>`,
//! `<maxdisth v>`) give each particle of their mkbound on the chosen side of the body (inside
//! a solid body, outside a container) the vector to the body's nearest surface point, where
//! that surface is within maxdisth h (mDBC 05's and 07's cylinders, as DualSPHysics 5.2
//! sets them; 5.4 asks for `<normals>` instead). Only with mDBC, as DualSPHysics applies them.

use super::xml::{Ctx, Node, child, elements};
use super::{BlockKind, Case};
use crate::error::Result;

/// One `<boundnormal_plane>`.
#[derive(Debug, Clone, PartialEq)]
pub struct NormalPlane {
    /// mkbound ranges (inclusive).
    pub mkbound: Vec<(u32, u32)>,
    /// None: `<point auto="true">`.
    pub point: Option<[f64; 3]>,
    pub normal: [f64; 3],
    /// `<limitdist vdp>`: the plane's distance beyond the box's face, in dp.
    pub limitdist: f64,
    /// `<maxdisth v>`: farther particles get no normal, in h (0: no limit).
    pub maxdisth: f64,
}

/// A `<boundnormal_cylinder>` (`sphere`: a `<boundnormal_sphere>`, `a` its centre).
#[derive(Debug, Clone, PartialEq)]
pub struct NormalBody {
    /// mkbound ranges (inclusive).
    pub mkbound: Vec<(u32, u32)>,
    pub sphere: bool,
    /// The axis's ends (a cylinder), the centre twice (a sphere).
    pub a: [f64; 3],
    pub b: [f64; 3],
    pub radius: f64,
    /// The particles inside the body (a solid body) or outside it (a container).
    pub inside: bool,
    /// `<maxdisth v>`: in h (0: no limit).
    pub maxdisth: f64,
}

/// One operation of `<initialize>`.
#[derive(Debug, Clone, PartialEq)]
pub enum NormalOp {
    Plane(NormalPlane),
    Body(NormalBody),
}

impl NormalOp {
    fn mkbound(&self) -> &[(u32, u32)] {
        match self {
            NormalOp::Plane(p) => &p.mkbound,
            NormalOp::Body(b) => &b.mkbound,
        }
    }
}

/// Reads `<initialize>`: its `<boundnormal_plane>`, `<boundnormal_cylinder>` and
/// `<boundnormal_sphere>` elements; any other operation is an error naming it.
pub fn read(ctx: &Ctx, init: Node) -> Result<Vec<NormalOp>> {
    let mut v = Vec::new();
    for n in elements(init) {
        let tag = n.tag_name().name();
        let allowed: &[&str] = match tag {
            "boundnormal_plane" => &["point", "normal", "limitdist", "maxdisth"],
            "boundnormal_cylinder" => &["center1", "center2", "radius", "inside", "maxdisth"],
            "boundnormal_sphere" => &["center", "radius", "inside", "maxdisth"],
            _ => {
                return Err(ctx.err(
                    n,
                    format!("<initialize><{tag}> is not supported by sphyrna (boundnormal_plane, boundnormal_cylinder and boundnormal_sphere are)"),
                ));
            }
        };
        for c in elements(n) {
            let name = c.tag_name().name();
            if !allowed.contains(&name) {
                return Err(ctx.err(c, format!("<{tag}><{name}> is not supported")));
            }
        }
        let raw = n.attribute("mkbound").unwrap_or("");
        let mkbound = parse_ranges(raw).ok_or_else(|| {
            ctx.err(
                n,
                format!("mkbound=\"{raw}\": expected a list such as 0,2-4"),
            )
        })?;
        let opt = |tag: &str, attr: &str, default: f64| -> Result<f64> {
            match child(n, tag) {
                Some(c) => Ok(ctx.num_opt(c, attr)?.unwrap_or(default)),
                None => Ok(default),
            }
        };
        if tag != "boundnormal_plane" {
            let sphere = tag == "boundnormal_sphere";
            let point = |name: &str| -> Result<[f64; 3]> {
                ctx.xyz(
                    child(n, name).ok_or_else(|| ctx.err(n, format!("missing <{name} x y z>")))?,
                )
            };
            let (a, b) = if sphere {
                let c = point("center")?;
                (c, c)
            } else {
                (point("center1")?, point("center2")?)
            };
            if !sphere && a == b {
                return Err(ctx.err(
                    n,
                    "center1 and center2 are the same point: the cylinder has no axis",
                ));
            }
            let rn = child(n, "radius").ok_or_else(|| ctx.err(n, "missing <radius v>"))?;
            let radius = ctx.num(rn, "v")?;
            if radius <= 0.0 {
                return Err(ctx.err(rn, "the radius must be positive"));
            }
            let inn = child(n, "inside").ok_or_else(|| ctx.err(n, "missing <inside v>"))?;
            let inside = ctx
                .bool_attr(inn, "v")?
                .ok_or_else(|| ctx.err(inn, "missing attribute 'v'"))?;
            v.push(NormalOp::Body(NormalBody {
                mkbound,
                sphere,
                a,
                b,
                radius,
                inside,
                maxdisth: opt("maxdisth", "v", 2.0)?,
            }));
            continue;
        }
        let point = match child(n, "point") {
            Some(p)
                if p.attribute("auto")
                    .is_some_and(|a| a.eq_ignore_ascii_case("true")) =>
            {
                None
            }
            Some(p) => Some(ctx.xyz(p)?),
            None => return Err(ctx.err(n, "missing <point x y z> or <point auto=\"true\">")),
        };
        let nn = child(n, "normal").ok_or_else(|| ctx.err(n, "missing <normal x y z>"))?;
        let normal = ctx.xyz(nn)?;
        let len = normal.iter().map(|c| c * c).sum::<f64>().sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return Err(ctx.err(nn, "the normal has no direction"));
        }
        v.push(NormalOp::Plane(NormalPlane {
            mkbound,
            point,
            normal: normal.map(|c| c / len),
            limitdist: opt("limitdist", "vdp", 0.5)?,
            maxdisth: opt("maxdisth", "v", 2.0)?,
        }));
    }
    Ok(v)
}

/// "0,2-4" as inclusive ranges; None if it does not read.
fn parse_ranges(s: &str) -> Option<Vec<(u32, u32)>> {
    s.split(',')
        .map(|p| {
            let p = p.trim();
            match p.split_once('-') {
                Some((a, b)) => Some((a.trim().parse().ok()?, b.trim().parse().ok()?)),
                None => p.parse().ok().map(|a| (a, a)),
            }
        })
        .collect()
}

impl Case {
    /// With mDBC, the normals of `<initialize>` over those the case has (zero where it has
    /// none); nothing without mDBC or without operations.
    pub fn apply_initialize(&mut self) {
        let ops = &self.special.initialize;
        if ops.is_empty() || self.params.mdbc_line.is_none() {
            return;
        }
        let nb = self.nbound();
        let mut normals = self
            .bound_normals
            .clone()
            .unwrap_or_else(|| vec![[0.0; 3]; nb]);
        let (dp, h) = (self.constants.dp, self.constants.h);
        for op in ops {
            let mut mks: Vec<u32> = self
                .blocks
                .iter()
                .filter(|b| b.kind.is_bound() && b.kind != BlockKind::Floating)
                .map(|b| b.mktype)
                .filter(|m| op.mkbound().iter().any(|&(a, b)| (a..=b).contains(m)))
                .collect();
            mks.sort_unstable();
            mks.dedup();
            for mk in mks {
                let ids: Vec<usize> = self
                    .blocks
                    .iter()
                    .filter(|b| {
                        b.kind.is_bound() && b.kind != BlockKind::Floating && b.mktype == mk
                    })
                    .flat_map(|b| b.begin as usize..(b.begin + b.count) as usize)
                    .collect();
                match op {
                    NormalOp::Plane(pl) => {
                        plane_normals(&self.particles.pos, &ids, pl, dp, h, &mut normals)
                    }
                    NormalOp::Body(body) => {
                        for &i in &ids {
                            normals[i] = body_normal(self.particles.pos[i], body, h)
                                .map_or([0.0; 3], |v| v.map(|c| c as f32));
                        }
                    }
                }
            }
        }
        self.bound_normals = Some(normals);
    }
}

/// The normals of the particles `ids` (by id, into `normals`) from one plane operation.
fn plane_normals(
    pos: &[[f64; 3]],
    ids: &[usize],
    op: &NormalPlane,
    dp: f64,
    h: f64,
    normals: &mut [[f32; 3]],
) {
    if ids.is_empty() {
        return;
    }
    let n = op.normal;
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let point = op.point.unwrap_or_else(|| {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for &i in ids {
            for k in 0..3 {
                lo[k] = lo[k].min(pos[i][k]);
                hi[k] = hi[k].max(pos[i][k]);
            }
        }
        let mid: [f64; 3] = std::array::from_fn(|k| 0.5 * (lo[k] + hi[k]));
        // The farthest particle along the normal (for a normal along an axis, the box's
        // face), then limitdist dp beyond it.
        let far = ids
            .iter()
            .map(|&i| dot(std::array::from_fn(|k| pos[i][k] - mid[k]), n))
            .fold(f64::NEG_INFINITY, f64::max);
        std::array::from_fn(|k| mid[k] + n[k] * (far + op.limitdist * dp))
    });
    let maxdist = if op.maxdisth > 0.0 {
        h * op.maxdisth
    } else {
        f64::INFINITY
    };
    for &i in ids {
        let p = pos[i];
        let d = dot(std::array::from_fn(|k| point[k] - p[k]), n);
        let v: [f64; 3] = std::array::from_fn(|k| d * n[k]);
        normals[i] = if d.abs() < maxdist {
            v.map(|c| c as f32)
        } else {
            [0.0; 3]
        };
    }
}

/// The vector from `p` to the nearest point of the body's surface, for a particle on the
/// body's chosen side (inside a solid body, outside a container) whose distance to a face it
/// lies behind is within `maxdisth` h; None otherwise. Inside a cylinder the nearest of the
/// lateral surface and the nearer cover is taken (their rim where the two distances agree
/// within 0.01 h); outside it, the lateral surface where the particle is beyond it, moved
/// along the axis onto a cover beyond which it also lies (the rim), else that cover.
fn body_normal(p: [f64; 3], body: &NormalBody, h: f64) -> Option<[f64; 3]> {
    use crate::vec3::{dot, norm, sub};
    let maxdist = if body.maxdisth > 0.0 {
        h * body.maxdisth
    } else {
        f64::INFINITY
    };
    let r = body.radius;
    let radial_point = |q: [f64; 3]| -> [f64; 3] {
        // The point of radius r from q towards p (p itself on the axis: no direction).
        let d = sub(p, q);
        let l = norm(d);
        std::array::from_fn(|k| q[k] + if l > 0.0 { d[k] / l * r } else { 0.0 })
    };
    let to = |t: [f64; 3]| Some(sub(t, p));
    if body.sphere {
        let s = r - norm(sub(p, body.a));
        let chosen = if body.inside { s > 0.0 } else { s < 0.0 };
        return if chosen && s.abs() <= maxdist {
            to(radial_point(body.a))
        } else {
            None
        };
    }
    let axis = sub(body.b, body.a);
    let len = norm(axis);
    let e: [f64; 3] = axis.map(|c| c / len);
    let t = dot(sub(p, body.a), e);
    let q: [f64; 3] = std::array::from_fn(|k| body.a[k] + t * e[k]);
    let s_body = r - norm(sub(p, q));
    let (s_bot, s_top) = (t, len - t);
    // The covers' outward directions.
    let down = e.map(|c| -c);
    let shift = |x: [f64; 3], dir: [f64; 3], by: f64| -> [f64; 3] {
        std::array::from_fn(|k| x[k] + dir[k] * by)
    };
    if body.inside {
        let inside = s_body > 0.0 && s_bot > 0.0 && s_top > 0.0;
        if !(inside && (s_body <= maxdist || s_bot <= maxdist || s_top <= maxdist)) {
            return None;
        }
        let (s_cap, out) = if s_bot <= s_top {
            (s_bot, down)
        } else {
            (s_top, e)
        };
        if (s_body - s_cap).abs() <= 0.01 * h {
            to(shift(radial_point(q), out, s_cap))
        } else if s_body < s_cap {
            to(radial_point(q))
        } else {
            to(shift(p, out, s_cap))
        }
    } else {
        let beyond = |s: f64| s < 0.0 && -s <= maxdist;
        if !(beyond(s_body) || beyond(s_bot) || beyond(s_top)) {
            return None;
        }
        if s_body < 0.0 {
            if s_bot < 0.0 {
                to(shift(radial_point(q), down, s_bot))
            } else if s_top < 0.0 {
                to(shift(radial_point(q), e, s_top))
            } else {
                to(radial_point(q))
            }
        } else if s_bot < 0.0 {
            to(shift(p, down, s_bot))
        } else if s_top < 0.0 {
            to(shift(p, e, s_top))
        } else {
            None
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cylinder(inside: bool) -> NormalBody {
        NormalBody {
            mkbound: vec![(0, 0)],
            sphere: false,
            a: [0.0, 0.0, 0.0],
            b: [0.0, 0.0, 1.0],
            radius: 0.1,
            inside,
            maxdisth: 2.0,
        }
    }

    fn close(v: Option<[f64; 3]>, want: [f64; 3]) -> bool {
        v.is_some_and(|v| (0..3).all(|k| (v[k] - want[k]).abs() < 1e-12))
    }

    /// A solid cylinder (axis z from 0 to 1, radius 0.1, h 0.01, 2 h): a particle 0.015 inside
    /// its side points to the side, one 0.005 above its bottom to the bottom, one as far from
    /// both to the rim; outside it or deeper than 2 h none.
    #[test]
    fn a_solid_cylinder_points_its_particles_to_the_nearest_surface() {
        let c = cylinder(true);
        let h = 0.01;
        assert!(close(
            body_normal([0.085, 0.0, 0.5], &c, h),
            [0.015, 0.0, 0.0]
        ));
        assert!(close(
            body_normal([0.0, 0.05, 0.005], &c, h),
            [0.0, 0.0, -0.005]
        ));
        assert!(close(
            body_normal([0.0, 0.09, 0.99], &c, h),
            [0.0, 0.01, 0.01]
        ));
        assert_eq!(body_normal([0.12, 0.0, 0.5], &c, h), None);
        assert_eq!(body_normal([0.05, 0.0, 0.5], &c, h), None);
    }

    /// A container cylinder: the particles outside it point back to its side, its covers or
    /// its rim; those inside get none. A sphere's particles point to its surface.
    #[test]
    fn a_container_cylinder_and_a_sphere() {
        let c = cylinder(false);
        let h = 0.01;
        assert!(close(
            body_normal([0.12, 0.0, 0.5], &c, h),
            [-0.02, 0.0, 0.0]
        ));
        assert!(close(
            body_normal([0.0, 0.05, -0.01], &c, h),
            [0.0, 0.0, 0.01]
        ));
        assert!(close(
            body_normal([0.11, 0.0, 1.01], &c, h),
            [-0.01, 0.0, -0.01]
        ));
        assert_eq!(body_normal([0.05, 0.0, 0.5], &c, h), None);
        let s = NormalBody {
            sphere: true,
            a: [1.0, 0.0, 0.0],
            b: [1.0, 0.0, 0.0],
            ..cylinder(true)
        };
        assert!(close(
            body_normal([1.0, 0.0, 0.085], &s, h),
            [0.0, 0.0, 0.015]
        ));
        assert_eq!(body_normal([1.0, 0.0, 0.11], &s, h), None);
    }

    #[test]
    fn mkbound_lists_read_as_ranges() {
        assert_eq!(parse_ranges("0"), Some(vec![(0, 0)]));
        assert_eq!(parse_ranges("0, 2-4"), Some(vec![(0, 0), (2, 4)]));
        assert_eq!(parse_ranges("a"), None);
    }

    /// A wall of two layers under the fluid, normal up: the plane lies half a spacing above
    /// the top layer; the particles' vectors reach it, the lower layer's 1.5 dp long.
    #[test]
    fn an_automatic_plane_lies_half_a_spacing_beyond_the_wall() {
        let dp = 0.1;
        let pos: Vec<[f64; 3]> = (0..4)
            .map(|i| [(i % 2) as f64 * dp, 0.0, -((i / 2) as f64) * dp])
            .collect();
        let op = NormalPlane {
            mkbound: vec![(0, 0)],
            point: None,
            normal: [0.0, 0.0, 1.0],
            limitdist: 0.5,
            maxdisth: 2.0,
        };
        let mut n = vec![[0.0f32; 3]; 4];
        plane_normals(&pos, &[0, 1, 2, 3], &op, dp, 0.12, &mut n);
        assert!(
            (n[0][2] - 0.05).abs() < 1e-7 && (n[3][2] - 0.15).abs() < 1e-7,
            "{n:?}"
        );
        assert_eq!((n[0][0], n[0][1]), (0.0, 0.0));
        // Beyond maxdisth h (0.24 m) no normal.
        let mut far = vec![[0.0f32; 3]; 1];
        plane_normals(
            &[[0.0, 0.0, -1.0]],
            &[0],
            &NormalPlane {
                point: Some([0.0; 3]),
                ..op
            },
            dp,
            0.12,
            &mut far,
        );
        assert_eq!(far[0], [0.0; 3]);
    }
}
