//! `<execution><special><initialize>`: the solver's own boundary normals for mDBC, as
//! DualSPHysics 5.x sets them when it loads a case (JDsInitialize, `boundnormal_plane`), for
//! the cases that give no `<normals>` to GenCase (the mDBC Poiseuille example). Each
//! `<boundnormal_plane mkbound="K">` takes the boundary particles of mkbound K (a list such
//! as "0,2-4"), a plane of normal `<normal>` (into the fluid) through `<point>`, or with
//! `<point auto="true">` through the middle of the particles' box moved to the box's face
//! along the normal plus `<limitdist vdp>` (0.5) dp beyond it, and gives each particle the
//! vector to its orthogonal projection on the plane, where it is within `<maxdisth v>` (2) h
//! (zero beyond). Only with mDBC, as DualSPHysics applies them.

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

/// Reads `<initialize>`: its `<boundnormal_plane>` elements; any other operation is an error
/// naming it.
pub fn read(ctx: &Ctx, init: Node) -> Result<Vec<NormalPlane>> {
    let mut v = Vec::new();
    for n in elements(init) {
        let tag = n.tag_name().name();
        if tag != "boundnormal_plane" {
            return Err(ctx.err(
                n,
                format!("<initialize><{tag}> is not supported by sphyrna (boundnormal_plane is)"),
            ));
        }
        for c in elements(n) {
            let name = c.tag_name().name();
            if !["point", "normal", "limitdist", "maxdisth"].contains(&name) {
                return Err(ctx.err(c, format!("<boundnormal_plane><{name}> is not supported")));
            }
        }
        let raw = n.attribute("mkbound").unwrap_or("");
        let mkbound = parse_ranges(raw).ok_or_else(|| {
            ctx.err(
                n,
                format!("mkbound=\"{raw}\": expected a list such as 0,2-4"),
            )
        })?;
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
        let opt = |tag: &str, attr: &str, default: f64| -> Result<f64> {
            match child(n, tag) {
                Some(c) => Ok(ctx.num_opt(c, attr)?.unwrap_or(default)),
                None => Ok(default),
            }
        };
        v.push(NormalPlane {
            mkbound,
            point,
            normal: normal.map(|c| c / len),
            limitdist: opt("limitdist", "vdp", 0.5)?,
            maxdisth: opt("maxdisth", "v", 2.0)?,
        });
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
                .filter(|m| op.mkbound.iter().any(|&(a, b)| (a..=b).contains(m)))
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
                plane_normals(&self.particles.pos, &ids, op, dp, h, &mut normals);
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

#[cfg(test)]
mod tests {
    use super::*;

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
