//! `<simulationdomain>` (formats.md §4.11): each coordinate is `default`, a number,
//! `default ± v` or `default ± v%`.

use super::xml::{Ctx, Node, child};
use crate::error::Result;

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Coord {
    Default,
    Fixed(f64),
    Margin(f64),
    Percent(f64),
}

#[derive(Debug, Clone, PartialEq)]
pub struct DomainDef {
    pub posmin: [Coord; 3],
    pub posmax: [Coord; 3],
}

impl Default for DomainDef {
    fn default() -> Self {
        DomainDef {
            posmin: [Coord::Default; 3],
            posmax: [Coord::Default; 3],
        }
    }
}

fn parse_coord(ctx: &Ctx, n: Node, attr: &str, is_min: bool) -> Result<Coord> {
    let Some(raw) = n.attribute(attr) else {
        return Ok(Coord::Default);
    };
    let s: String = raw.chars().filter(|c| !c.is_whitespace()).collect();
    let low = s.to_ascii_lowercase();
    if low == "default" {
        return Ok(Coord::Default);
    }
    if let Some(rest) = low.strip_prefix("default") {
        let (sign, body) = if let Some(b) = rest.strip_prefix('+') {
            (1.0, b)
        } else if let Some(b) = rest.strip_prefix('-') {
            (-1.0, b)
        } else {
            return Err(ctx.err(
                n,
                format!("{attr}=\"{raw}\": expected 'default+v' or 'default-v'"),
            ));
        };
        if (sign > 0.0) == is_min {
            return Err(ctx.err(
                n,
                format!("{attr}=\"{raw}\": posmin takes 'default - v', posmax 'default + v'"),
            ));
        }
        return Ok(if let Some(p) = body.strip_suffix('%') {
            Coord::Percent(ctx.eval_str(n, attr, p)?)
        } else {
            Coord::Margin(ctx.eval_str(n, attr, body)?)
        });
    }
    Ok(Coord::Fixed(ctx.eval_str(n, attr, &s)?))
}

impl DomainDef {
    pub fn read(ctx: &Ctx, params: Option<Node>) -> Result<DomainDef> {
        let mut d = DomainDef::default();
        let Some(sd) = params.and_then(|p| child(p, "simulationdomain")) else {
            return Ok(d);
        };
        for (tag, is_min) in [("posmin", true), ("posmax", false)] {
            if let Some(n) = child(sd, tag) {
                for (k, a) in ["x", "y", "z"].iter().enumerate() {
                    let c = parse_coord(ctx, n, a, is_min)?;
                    if is_min {
                        d.posmin[k] = c
                    } else {
                        d.posmax[k] = c
                    }
                }
            }
        }
        Ok(d)
    }

    /// The domain used by the run: resolved against the particle box, plus the 0.05 h border.
    pub fn resolve(
        &self,
        lo: [f64; 3],
        hi: [f64; 3],
        h: f64,
        data2d: bool,
    ) -> ([f64; 3], [f64; 3]) {
        let mut a = lo;
        let mut b = hi;
        for k in 0..3 {
            if data2d && k == 1 {
                continue;
            }
            let size = hi[k] - lo[k];
            a[k] = match self.posmin[k] {
                Coord::Default => lo[k],
                Coord::Fixed(v) => v.min(lo[k]),
                Coord::Margin(v) => lo[k] - v,
                Coord::Percent(v) => lo[k] - size * v / 100.0,
            };
            b[k] = match self.posmax[k] {
                Coord::Default => hi[k],
                Coord::Fixed(v) => v.max(hi[k]),
                Coord::Margin(v) => hi[k] + v,
                Coord::Percent(v) => hi[k] + size * v / 100.0,
            };
        }
        let border = 0.05 * h;
        for k in 0..3 {
            a[k] -= border;
            b[k] += border;
        }
        (a, b)
    }
}
