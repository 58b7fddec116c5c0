//! `<execution><special>`: wave paddles (formats.md §5.1), damping zones (§5.2) and gauges
//! (§5.3, plus sphyrna's `<pressure>` probe sets).

use super::xml::{Ctx, Node, child, elements};
use crate::error::Result;
use crate::motion::piston::{Piston, SaveMotion};
use crate::physics::damping::DampingZone;
use crate::probes::defs::{Gauge, GaugeKind, MassLimit, Schedule};
use std::path::Path;

#[derive(Debug, Clone, Default)]
pub struct Special {
    pub pistons: Vec<Piston>,
    pub damping: Vec<DampingZone>,
    pub gauges: Vec<Gauge>,
    /// `<initialize>`'s boundary normal planes (mDBC only).
    pub initialize: Vec<super::initialize::NormalOp>,
}

/// What the gauge defaults depend on.
pub struct GaugeContext {
    pub time_out: f64,
    pub dp: f64,
    pub h: f64,
    pub data2d: bool,
    pub gravity: f64,
}

fn value(ctx: &Ctx, parent: Node, tag: &str) -> Result<Option<f64>> {
    match child(parent, tag) {
        Some(n) => ctx.num_opt(n, "value"),
        None => Ok(None),
    }
}

fn value_req(ctx: &Ctx, parent: Node, tag: &str) -> Result<f64> {
    value(ctx, parent, tag)?.ok_or_else(|| ctx.err(parent, format!("missing <{tag} value=...>")))
}

fn point(ctx: &Ctx, parent: Node, tag: &str) -> Result<[f64; 3]> {
    let n = child(parent, tag).ok_or_else(|| ctx.err(parent, format!("missing <{tag} x y z>")))?;
    ctx.xyz(n)
}

/// Reads `<special>` of `<execution>`; `dir` resolves points files.
pub fn read(ctx: &Ctx, execution: Option<Node>, gc: &GaugeContext, dir: &Path) -> Result<Special> {
    let mut sp = Special::default();
    let Some(special) = execution.and_then(|e| child(e, "special")) else {
        return Ok(sp);
    };
    for n in elements(special) {
        match n.tag_name().name() {
            "wavepaddles" => read_paddles(ctx, n, gc, &mut sp)?,
            "damping" => read_damping(ctx, n, &mut sp)?,
            "gauges" => read_gauges(ctx, n, gc, dir, &mut sp)?,
            "initialize" => sp.initialize = super::initialize::read(ctx, n)?,
            other => {
                return Err(ctx.err(
                    n,
                    format!("<special><{other}> is not supported by sphyrna (wavepaddles, damping, gauges and initialize are)"),
                ));
            }
        }
    }
    Ok(sp)
}

fn read_paddles(ctx: &Ctx, wp: Node, gc: &GaugeContext, sp: &mut Special) -> Result<()> {
    for n in elements(wp) {
        if n.tag_name().name() != "piston" {
            return Err(ctx.err(
                n,
                "only regular <piston> paddles are supported (not flaps, spectra, solitary or focused waves)",
            ));
        }
        if child(n, "usefiledata").is_some()
            || elements(n).any(|c| c.tag_name().name().starts_with("awas"))
        {
            return Err(ctx.err(n, "<usefiledata> and AWAS absorption are not supported"));
        }
        let dir = match child(n, "pistondir") {
            Some(d) => ctx.xyz(d)?,
            None => [1.0, 0.0, 0.0],
        };
        let norm = (dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]).sqrt();
        if norm == 0.0 {
            return Err(ctx.err(n, "<pistondir> is the zero vector"));
        }
        let order = value(ctx, n, "waveorder")?.unwrap_or(1.0) as u32;
        if !(1..=2).contains(&order) {
            return Err(ctx.err(n, "<waveorder> must be 1 or 2"));
        }
        let save = match child(n, "savemotion") {
            Some(s) => Some(SaveMotion {
                periods: ctx.num_or(s, "periods", 24.0)?,
                periodsteps: ctx.num_or(s, "periodsteps", 20.0)? as u32,
                xpos: ctx.num_or(s, "xpos", 0.0)?,
                zpos: ctx.num_or(s, "zpos", 0.0)?,
            }),
            None => None,
        };
        let p = Piston {
            mkbound: value_req(ctx, n, "mkbound")? as u32,
            start: value(ctx, n, "start")?.unwrap_or(0.0),
            duration: value(ctx, n, "duration")?.unwrap_or(0.0),
            depth: value_req(ctx, n, "depth")?,
            dir: dir.map(|c| c / norm),
            order,
            height: value_req(ctx, n, "waveheight")?,
            period: value_req(ctx, n, "waveperiod")?,
            gain: value(ctx, n, "gainstroke")?.unwrap_or(1.0),
            phase: value(ctx, n, "phase")?.unwrap_or(0.0) * std::f64::consts::PI,
            ramp: value(ctx, n, "ramp")?.unwrap_or(0.0),
            gravity: gc.gravity,
            save,
        };
        if p.depth <= 0.0 || p.height <= 0.0 || p.period <= 0.0 {
            return Err(ctx.err(n, "depth, waveheight and waveperiod must be positive"));
        }
        sp.pistons.push(p);
    }
    Ok(())
}

fn read_damping(ctx: &Ctx, d: Node, sp: &mut Special) -> Result<()> {
    for n in elements(d) {
        if n.tag_name().name() != "dampingzone" {
            return Err(ctx.err(
                n,
                "only <dampingzone> is supported (not dampingbox or dampingcylinder)",
            ));
        }
        if child(n, "domain").is_some() {
            return Err(ctx.err(n, "<domain> limits of a damping zone are not supported"));
        }
        let lmin = point(ctx, n, "limitmin")?;
        let lmax = point(ctx, n, "limitmax")?;
        // DualSPHysics requires overlimit although its documentation gives a default of 0.
        let over = value(ctx, n, "overlimit")?.ok_or_else(|| {
            ctx.err(
                n,
                "missing <overlimit value=...> (DualSPHysics requires it)",
            )
        })?;
        let factor = match child(n, "factorxyz") {
            Some(f) => [
                ctx.num_or(f, "x", 1.0)?,
                ctx.num_or(f, "y", 1.0)?,
                ctx.num_or(f, "z", 1.0)?,
            ],
            None => [1.0; 3],
        };
        if lmin == lmax {
            return Err(ctx.err(n, "limitmin and limitmax are the same point"));
        }
        sp.damping.push(DampingZone::new(
            lmin,
            lmax,
            over,
            value(ctx, n, "redumax")?.unwrap_or(10.0),
            factor,
        ));
    }
    if sp.damping.len() > crate::physics::damping::MAX_ZONES {
        return Err(ctx.err(
            d,
            format!(
                "at most {} damping zones are supported",
                crate::physics::damping::MAX_ZONES
            ),
        ));
    }
    Ok(())
}

fn schedule(ctx: &Ctx, n: Node, base: Schedule) -> Result<Schedule> {
    let mut s = base;
    if let Some(v) = value(ctx, n, "computedt")? {
        s.compute_dt = v;
    }
    if let Some(c) = child(n, "computetime") {
        s.compute_window = (
            ctx.num_or(c, "start", s.compute_window.0)?,
            ctx.num_or(c, "end", s.compute_window.1)?,
        );
    }
    if let Some(o) = child(n, "output") {
        s.output = ctx.bool_attr(o, "value")?.unwrap_or(false);
    }
    if let Some(v) = value(ctx, n, "outputdt")? {
        s.output_dt = v;
    }
    if let Some(c) = child(n, "outputtime") {
        s.output_window = (
            ctx.num_or(c, "start", s.output_window.0)?,
            ctx.num_or(c, "end", s.output_window.1)?,
        );
    }
    Ok(s)
}

/// `value`, or `coefdp` x dp, or `coefh` x h, of an element.
fn length_of(ctx: &Ctx, n: Node, gc: &GaugeContext) -> Result<Option<f64>> {
    if let Some(v) = ctx.num_opt(n, "value")? {
        return Ok(Some(v));
    }
    if let Some(c) = ctx.num_opt(n, "coefdp")? {
        return Ok(Some(c * gc.dp));
    }
    Ok(ctx.num_opt(n, "coefh")?.map(|c| c * gc.h))
}

fn read_gauges(ctx: &Ctx, g: Node, gc: &GaugeContext, dir: &Path, sp: &mut Special) -> Result<()> {
    let mut base = Schedule {
        compute_dt: gc.time_out,
        compute_window: (0.0, f64::INFINITY),
        output: false,
        output_dt: gc.time_out,
        output_window: (0.0, f64::INFINITY),
    };
    if let Some(d) = child(g, "default") {
        base = schedule(ctx, d, base)?;
    }
    for n in elements(g) {
        let tag = n.tag_name().name();
        if tag == "default" {
            continue;
        }
        let name = n
            .attribute("name")
            .map(|s| s.trim().to_string())
            .ok_or_else(|| ctx.err(n, "a gauge needs name=\"...\""))?;
        if name.is_empty() || name.contains(['/', '\\']) {
            return Err(ctx.err(
                n,
                format!("gauge name '{name}' is not a valid file name part"),
            ));
        }
        let kind = match tag {
            "velocity" => GaugeKind::Velocity {
                point: point(ctx, n, "point")?,
            },
            "swl" => {
                let pointdp = match child(n, "pointdp") {
                    Some(p) => length_of(ctx, p, gc)?.unwrap_or(0.1 * gc.dp),
                    None => 0.1 * gc.dp,
                };
                if pointdp <= 0.0 {
                    return Err(ctx.err(n, "<pointdp> must be positive"));
                }
                let coef = if gc.data2d { 0.4 } else { 0.5 };
                let masslimit = match child(n, "masslimit") {
                    Some(m) => match (ctx.num_opt(m, "value")?, ctx.num_opt(m, "coef")?) {
                        (Some(v), _) => MassLimit::Value(v),
                        (None, Some(c)) => MassLimit::Coef(c),
                        (None, None) => MassLimit::Coef(coef),
                    },
                    None => MassLimit::Coef(coef),
                };
                GaugeKind::Swl {
                    point0: point(ctx, n, "point0")?,
                    point2: point(ctx, n, "point2")?,
                    pointdp,
                    masslimit,
                }
            }
            "maxz" => GaugeKind::MaxZ {
                point0: point(ctx, n, "point0")?,
                height: value_req(ctx, n, "height")?,
                distlimit: match child(n, "distlimit") {
                    Some(d) => length_of(ctx, d, gc)?.unwrap_or(2.0 * gc.h),
                    None => 2.0 * gc.h,
                },
            },
            "pressure" => {
                let mut points = Vec::new();
                if let Some(f) = n.attribute("file") {
                    points = crate::post::points::read_points(&dir.join(f.trim()))
                        .map_err(|e| ctx.err(n, format!("points file: {e}")))?;
                }
                for p in elements(n).filter(|c| c.tag_name().name() == "point") {
                    points.push(ctx.xyz(p)?);
                }
                if points.is_empty() {
                    return Err(ctx.err(n, "a <pressure> probe set needs <point x y z> elements or file=\"points.txt\""));
                }
                GaugeKind::Pressure { points }
            }
            "force" => {
                let t = child(n, "target").ok_or_else(|| {
                    ctx.err(n, "a <force> gauge needs <target mkbound=\"...\" />")
                })?;
                let mk = match ctx.num_opt(t, "mkbound")? {
                    Some(v) => v,
                    None => ctx
                        .num_opt(t, "value")?
                        .ok_or_else(|| ctx.err(t, "<target> needs mkbound=\"...\""))?,
                };
                if mk < 0.0 || mk.fract() != 0.0 {
                    return Err(ctx.err(t, format!("mkbound {mk} is not a non-negative integer")));
                }
                GaugeKind::Force { mkbound: mk as u32 }
            }
            "mesh" => {
                return Err(ctx.err(n, "<mesh> gauges are not supported yet"));
            }
            other => return Err(ctx.err(n, format!("unknown gauge type <{other}>"))),
        };
        sp.gauges.push(Gauge {
            name,
            kind,
            sched: schedule(ctx, n, base)?,
        });
    }
    Ok(())
}

/// The boundary block a force gauge targets, by its mkbound.
pub fn force_target(blocks: &[super::MkBlock], mkbound: u32) -> Option<&super::MkBlock> {
    blocks
        .iter()
        .find(|b| b.kind != super::BlockKind::Fluid && b.mktype == mkbound)
}

/// Every force gauge must name a boundary block of the case.
pub fn check_force_targets(path: &Path, blocks: &[super::MkBlock], sp: &Special) -> Result<()> {
    for g in &sp.gauges {
        if let GaugeKind::Force { mkbound } = g.kind
            && force_target(blocks, mkbound).is_none()
        {
            return Err(crate::error::Error::case(
                path,
                format!(
                    "force gauge '{}': mkbound {mkbound} is not a boundary block of the case",
                    g.name
                ),
            ));
        }
    }
    Ok(())
}

/// The moving bodies of a case: one per moving block, driven by its paddle if one names the
/// block's mkbound, else by its `<motion>` program. `programs` pairs each program with the
/// index of its block among the moving blocks.
pub fn bodies(
    path: &Path,
    blocks: &[super::MkBlock],
    programs: Vec<(usize, crate::motion::program::Program)>,
    pistons: &[Piston],
) -> Result<Vec<crate::motion::MovingBody>> {
    use crate::error::Error;
    use crate::motion::{Law, MAX_BODIES, MovingBody};
    let moving: Vec<&super::MkBlock> = blocks
        .iter()
        .filter(|b| b.kind == super::BlockKind::Moving)
        .collect();
    if moving.len() > MAX_BODIES {
        return Err(Error::case(
            path,
            format!(
                "{} moving bodies; sphyrna supports at most {MAX_BODIES}",
                moving.len()
            ),
        ));
    }
    for p in pistons {
        if !moving.iter().any(|b| b.mktype == p.mkbound) {
            return Err(Error::case(
                path,
                format!(
                    "<piston> mkbound {} is not a moving block (give it an <mvnull> motion)",
                    p.mkbound
                ),
            ));
        }
    }
    let mut out = Vec::new();
    let mut progs: Vec<Option<crate::motion::program::Program>> = vec![None; moving.len()];
    for (k, p) in programs {
        if k < progs.len() {
            progs[k] = Some(p);
        }
    }
    for (k, b) in moving.iter().enumerate() {
        let law = match (
            pistons.iter().find(|p| p.mkbound == b.mktype),
            progs[k].take(),
        ) {
            (Some(p), _) => Law::Piston(p.clone()),
            (None, Some(pr)) => Law::Program(pr),
            (None, None) => {
                return Err(Error::case(
                    path,
                    format!("moving block mkbound {} has no motion", b.mktype),
                ));
            }
        };
        out.push(MovingBody {
            mkbound: b.mktype,
            begin: b.begin,
            count: b.count,
            law,
        });
    }
    Ok(out)
}

/// Places the motion objects on the moving blocks: `block_refs[i]` is the reference that names
/// moving block i (its mkbound in a `_Def.xml`, its `refmotion` in GenCase's `Case.xml`).
/// Returns the (block index, program) pairs, each block's inner XML, and the references that
/// name no moving block.
pub fn place_motion(
    block_refs: &[u32],
    objects: Vec<crate::motion::program::MotionObject>,
) -> (
    Vec<(usize, crate::motion::program::Program)>,
    Vec<String>,
    Vec<u32>,
) {
    let mut keyed = Vec::new();
    let mut xml = vec![String::new(); block_refs.len()];
    let mut unplaced = Vec::new();
    for o in objects {
        match block_refs.iter().position(|&r| r == o.reference) {
            Some(i) => {
                xml[i] = o.xml;
                keyed.push((i, o.program));
            }
            None => unplaced.push(o.reference),
        }
    }
    (keyed, xml, unplaced)
}

/// An `<objreal>` of a definition's `<motion>` as GenCase passes it on, unread: its `ref`
/// (the mkbound), its inner XML and the files its movements name (`<file name=...>`, to be
/// copied next to `Name.xml`).
pub struct PassedMotion {
    pub reference: u32,
    pub xml: String,
    pub files: Vec<String>,
}

/// The `<objreal>` elements of `<motion>` (nested in `<obj>` groups or not) for GenCase.
pub fn pass_motion(ctx: &Ctx, motion: Node) -> Result<Vec<PassedMotion>> {
    let text = ctx.doc.input_text();
    motion
        .descendants()
        .filter(|n| n.is_element() && n.tag_name().name() == "objreal")
        .map(|o| {
            Ok(PassedMotion {
                reference: ctx.num(o, "ref")? as u32,
                xml: inner_xml(text, o),
                files: o
                    .descendants()
                    .filter(|f| f.is_element() && f.tag_name().name() == "file")
                    .filter_map(|f| f.attribute("name").map(|n| n.trim().to_string()))
                    .collect(),
            })
        })
        .collect()
}

/// The mkbound values the wave paddles of `<special>` drive (needed before the particles are
/// generated, to order the moving blocks).
pub fn paddle_mkbounds(ctx: &Ctx, execution: Option<Node>) -> Result<Vec<u32>> {
    let mut v = Vec::new();
    if let Some(wp) = execution
        .and_then(|e| child(e, "special"))
        .and_then(|s| child(s, "wavepaddles"))
    {
        for p in elements(wp) {
            if let Some(m) = value(ctx, p, "mkbound")? {
                v.push(m as u32);
            }
        }
    }
    Ok(v)
}

/// The inner XML of an element (between its start and end tags).
pub fn inner_xml(text: &str, n: Node) -> String {
    let r = n.range();
    let s = &text[r.start..r.end];
    match (s.find('>'), s.rfind("</")) {
        (Some(a), Some(b)) if a < b && !s[..=a].ends_with("/>") => s[a + 1..b].to_string(),
        _ => String::new(),
    }
}
