//! Floating bodies as GenCase writes them (`<floatings>` of the definition, formats.md §4.3):
//! each boundary block a `<floating mkbound="...">` names becomes a floating block, and
//! `Name.xml` gets, per body, its mass, its centre and its inertia tensor computed from its
//! particles, which the solver (DualSPHysics's; sphyrna refuses floating bodies when it loads
//! the case) integrates as a rigid body.
//!
//! * mass: `massbody`, or `rhopbody` (density) or `relativeweight` (times rho0) times the
//!   particles' volume, count dp^3 (dp^2 per unit thickness in 2-D);
//! * centre: the mean of the particle positions (all of one mass);
//! * inertia: I = sum_p m_p (|r_p|^2 1 - r_p r_p^T), r_p from the centre, m_p = mass / count.
//!
//! Printed with `%g`, as GenCase 5.0 prints them (11_Floating: a 2 m cube of 10,000 kg has
//! I = 7333.33 kg m^2 on its 21 nodes an edge).

use super::xml::{Ctx, Node, elements, parse_mk_list};
use super::{BlockKind, MkBlock, Particles};
use crate::error::Result;
use crate::output::csvfmt::fmt_g;

/// How a body's mass is given.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassRule {
    Body(f64),
    Density(f64),
    RelativeWeight(f64),
}

/// A `<floating>` of the definition.
#[derive(Debug, Clone, PartialEq)]
pub struct FloatingDef {
    /// The mkbound values it names (`mkbound="50"`, `"10-79"`, `"1,3-5"`).
    pub mkbounds: Vec<u32>,
    pub mass: MassRule,
    /// `property="..."`, spaces taken out as GenCase writes it.
    pub property: Option<String>,
    /// Its other children (degrees of freedom, initial velocities, ...), passed verbatim into
    /// `Name.xml` for the solver.
    pub passed: String,
}

/// Reads `<floatings>`.
pub fn read(ctx: &Ctx, n: Node) -> Result<Vec<FloatingDef>> {
    let mut out = Vec::new();
    for f in elements(n) {
        if f.tag_name().name() != "floating" {
            return Err(ctx.err(
                f,
                format!("<{}> in <floatings> is not supported", f.tag_name().name()),
            ));
        }
        let list = f
            .attribute("mkbound")
            .ok_or_else(|| ctx.err(f, "missing attribute mkbound"))?;
        let mkbounds = parse_mk_list(list)
            .filter(|v| !v.is_empty())
            .ok_or_else(|| {
                ctx.err(
                    f,
                    format!("mkbound=\"{list}\" is not a list of values and ranges"),
                )
            })?;
        let mut mass = match (f.attribute("relativeweight"), f.attribute("rhopbody")) {
            (Some(_), Some(_)) => {
                return Err(ctx.err(f, "relativeweight and rhopbody are both given"));
            }
            (Some(_), None) => Some(MassRule::RelativeWeight(ctx.num(f, "relativeweight")?)),
            (None, Some(_)) => Some(MassRule::Density(ctx.num(f, "rhopbody")?)),
            (None, None) => None,
        };
        let mut passed = String::new();
        for c in elements(f) {
            match c.tag_name().name() {
                "massbody" | "rhopbody" if mass.is_some() => {
                    return Err(ctx.err(c, "the body's mass is given twice"));
                }
                "massbody" => mass = Some(MassRule::Body(ctx.num(c, "value")?)),
                "rhopbody" => mass = Some(MassRule::Density(ctx.num(c, "value")?)),
                "center" | "inertia" => {
                    return Err(ctx.err(
                        c,
                        format!(
                            "<{}> given by hand is not supported by sphyrna's GenCase (it computes it from the particles)",
                            c.tag_name().name()
                        ),
                    ));
                }
                _ => {
                    let r = c.range();
                    passed += ctx.doc.input_text()[r].trim();
                    passed += "\n";
                }
            }
        }
        let mass = mass.ok_or_else(|| {
            ctx.err(
                f,
                "the body's mass is not given (massbody, rhopbody or relativeweight)",
            )
        })?;
        let m = match mass {
            MassRule::Body(v) | MassRule::Density(v) | MassRule::RelativeWeight(v) => v,
        };
        if !(m.is_finite() && m > 0.0) {
            return Err(ctx.err(f, "the body's mass must be a positive number"));
        }
        out.push(FloatingDef {
            mkbounds,
            mass,
            property: f.attribute("property").map(|p| p.replace(' ', "")),
            passed,
        });
    }
    Ok(out)
}

/// A floating body of a generated case.
#[derive(Debug, Clone, PartialEq)]
pub struct FloatingBody {
    /// Its block's index.
    pub block: usize,
    pub mass: f64,
    /// A node's mass, rho0 dp^3 (dp^2 in 2-D), as GenCase prints it.
    pub masspart: f64,
    pub center: [f64; 3],
    /// Row-major inertia tensor about the centre.
    pub inertia: [[f64; 3]; 3],
    pub property: Option<String>,
    pub passed: String,
}

/// The mass, centre and inertia of the particles `pos` of total mass `mass`.
pub fn rigid_properties(pos: &[[f64; 3]], mass: f64) -> ([f64; 3], [[f64; 3]; 3]) {
    let n = pos.len().max(1) as f64;
    let c: [f64; 3] = std::array::from_fn(|k| pos.iter().map(|p| p[k]).sum::<f64>() / n);
    let mp = mass / n;
    let mut i = [[0.0; 3]; 3];
    for p in pos {
        let r: [f64; 3] = std::array::from_fn(|k| p[k] - c[k]);
        let r2 = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        for a in 0..3 {
            for b in 0..3 {
                let delta = if a == b { r2 } else { 0.0 };
                i[a][b] += mp * (delta - r[a] * r[b]);
            }
        }
    }
    (c, i)
}

/// The bodies of the floating blocks of `blocks` (one particle a lattice node), each from the
/// `FloatingDef` naming its mkbound; `cell` is a node's volume (dp^3, dp^2 in 2-D) and
/// `rhop0` the reference density.
pub fn bodies(
    defs: &[FloatingDef],
    blocks: &[MkBlock],
    p: &Particles,
    cell: f64,
    rhop0: f64,
) -> Vec<FloatingBody> {
    let mut out = Vec::new();
    for (k, b) in blocks.iter().enumerate() {
        if b.kind != BlockKind::Floating {
            continue;
        }
        let Some(d) = defs.iter().find(|d| d.mkbounds.contains(&b.mktype)) else {
            continue;
        };
        let count = b.count as f64;
        let mass = match d.mass {
            MassRule::Body(m) => m,
            MassRule::Density(rho) => rho * count * cell,
            MassRule::RelativeWeight(w) => w * rhop0 * count * cell,
        };
        let range = b.begin as usize..(b.begin + b.count) as usize;
        let (center, inertia) = rigid_properties(&p.pos[range], mass);
        out.push(FloatingBody {
            block: k,
            mass,
            masspart: rhop0 * cell,
            center,
            inertia,
            property: d.property.clone(),
            passed: d.passed.clone(),
        });
    }
    out
}

/// The children GenCase writes in a `<floating>` block of `Name.xml` (indented by `ind`).
pub fn block_xml(f: &FloatingBody, ind: &str) -> String {
    let mut s = format!(
        "{ind}<massbody value=\"{}\" units_comment=\"kg\" />\n",
        fmt_g(f.mass)
    );
    s += &format!(
        "{ind}<masspart value=\"{}\" units_comment=\"kg\" />\n",
        fmt_g(f.masspart)
    );
    let c = f.center.map(fmt_g);
    s += &format!(
        "{ind}<center x=\"{}\" y=\"{}\" z=\"{}\" units_comment=\"metres (m)\" />\n",
        c[0], c[1], c[2]
    );
    s += &format!("{ind}<inertia units_comment=\"kg*m^2\">\n");
    for (r, row) in f.inertia.iter().enumerate() {
        s += &format!(
            "{ind}    <values v{0}1=\"{1}\" v{0}2=\"{2}\" v{0}3=\"{3}\" />\n",
            r + 1,
            fmt_g(row[0]),
            fmt_g(row[1]),
            fmt_g(row[2])
        );
    }
    s += &format!("{ind}</inertia>\n");
    for l in f.passed.lines() {
        s += &format!("{ind}{l}\n");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_cube_of_nodes() {
        // 21 nodes an edge on dp 0.1 (GenCase's 2 m cube of 11_Floating): I = m (2/3) 0.55.
        let mut pos = Vec::new();
        for i in 0..21 {
            for j in 0..21 {
                for k in 0..21 {
                    pos.push([
                        10.0 + 0.1 * i as f64,
                        2.0 + 0.1 * j as f64,
                        3.0 + 0.1 * k as f64,
                    ]);
                }
            }
        }
        let (c, i) = rigid_properties(&pos, 10000.0);
        for (k, want) in [11.0, 3.0, 4.0].iter().enumerate() {
            assert!((c[k] - want).abs() < 1e-9);
        }
        assert_eq!(fmt_g(i[0][0]), "7333.33");
        assert_eq!(fmt_g(i[2][2]), "7333.33");
        assert!(i[0][1].abs() < 1e-6);
    }

    #[test]
    fn a_rod_along_x() {
        // Two particles at x = +-1: I_yy = I_zz = m, I_xx = 0.
        let (c, i) = rigid_properties(&[[-1.0, 0.0, 0.0], [1.0, 0.0, 0.0]], 2.0);
        assert_eq!(c, [0.0; 3]);
        assert_eq!(i[0][0], 0.0);
        assert_eq!(i[1][1], 2.0);
        assert_eq!(i[2][2], 2.0);
        // Tilted in x-y: the product of inertia is minus sum m x y.
        let (_, i) = rigid_properties(&[[-1.0, -1.0, 0.0], [1.0, 1.0, 0.0]], 2.0);
        assert_eq!(i[0][1], -2.0);
    }
}
