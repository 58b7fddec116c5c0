//! Particle generation from `<geometry>`, as GenCase does it (formats.md §4.8).
//!
//! Particles sit on the nodes of a lattice of spacing dp through `pointref` (by default
//! `pointmin`, as GenCase's), from `pointmin` up to and without `pointmax` (GenCase 5.0 keeps
//! no node on `pointmax`). A box's sides go to their nearest nodes, rounded as GenCase rounds
//! (floor(x / dp + 0.5) in double precision: a side half-way between two nodes goes up, unless
//! rounding leaves it just under; GenCase's counts, checked by `scripts/gencase-parity.sh`); a
//! `fillbox`, and a solid box drawn in mode solid, fill only the nodes strictly inside the box
//! (a node on its side is out).
//! Commands run in order; a later draw overwrites an earlier one at the same node (that is how
//! boundaries replace fluid at walls).
//!
//! Supported commands: `setmkfluid`, `setmkbound`, `setmkvoid`, `setdrawmode`, `drawbox`
//! (`boxfill` solid / faces / all, `|` and `^`, `layers vdp`), `fillbox` (`modefill void`,
//! `setboxlimitmode`), `drawpoint`, `drawpoints`, `drawline`, `drawlines`, `drawpolygon`
//! (2-D), `drawprism` (2-D, and 3-D with the top its base moved), `drawextrude` (open, with
//! `layers`), `drawbeach` (2-D), `drawfilestl` and `drawfilevtk` (with `autofill`),
//! `drawsphere`, `drawcylinder`, `drawellipsoid` (solid fill), `fillvoidpoint`,
//! `setfrdrawmode` (free particles of `drawextrude` and `drawbox`: `super::free_draw`), `move`,
//! `matrixreset`, `matrixsave` / `matrixload`, `setmknextbound` / `setmknextfluid`, `list` /
//! `runlist` (`times`), `redraw` / `redrawbox` (with `mkbound` / `mkfluid`), `setactive
//! drawpoints drawshapes`, `resetdraw`, `setshapemode` and
//! `shapeout` (the shape files of `super::shapes`), `setnormalinvert` (the side the shapes
//! face, for the boundary normals of `super::normals`), `abort`; the variables (`newvarcte`,
//! `newvar`, `setvar`) as the commands run (a list's `setvar` each time it runs), their
//! exports (`exportvar`) by `xml::collect_vars`. Any other command is rejected with its name
//! and line.

use super::expr::Vars;
use super::free_draw::{BoxPart, FreeParticles};
use super::shapes::{Matter, Shape, ShapeMode, ShapeOut, ShapeRecorder};
use super::xml::{Ctx, Lists, Node, child, elements, named_lists, runlist_target, set_vars};
use super::{BlockKind, MkBlock, Particles};
use crate::error::Result;
use std::collections::{HashMap, VecDeque};

/// Lattice node contents: 0 void, `FLUID | mk` or `BOUND | mk` (mk = mkfluid / mkbound).
const FLUID: u32 = 1 << 16;
const BOUND: u32 = 2 << 16;
const KIND_MASK: u32 = 3 << 16;
const MK_MASK: u32 = 0xFFFF;

/// Index tolerance when mapping coordinates onto the lattice.
const LATTICE_EPS: f64 = 1e-4;

pub struct Lattice {
    pub dp: f64,
    pub pref: [f64; 3],
    pub lo: [i64; 3],
    pub n: [usize; 3],
    pub data2d: bool,
    /// Whether draws mark nodes (`setactive drawpoints`); false while a case draws shapes
    /// for its normals alone.
    pub drawing: bool,
    /// `setfrdrawmode auto="true"`: the draws that follow are free shapes (`free_draw`),
    /// whose nodes the free particles replace.
    pub free_mode: bool,
    nodes: Vec<u32>,
    /// Which nodes a free shape drew last (empty until one does).
    free: Vec<bool>,
}

impl Lattice {
    /// The lattice of `dp` from `pmin` to `pmax`; an error, with both figures, when its nodes
    /// (4 bytes each) would not fit in the memory the machine has free.
    pub fn new(
        dp: f64,
        pref: [f64; 3],
        pmin: [f64; 3],
        pmax: [f64; 3],
        data2d: bool,
    ) -> std::result::Result<Self, String> {
        let mut lo = [0i64; 3];
        let mut n = [1usize; 3];
        let mut total: u128 = 1;
        for k in 0..3 {
            if data2d && k == 1 {
                lo[k] = 0;
                n[k] = 1;
                continue;
            }
            lo[k] = ((pmin[k] - pref[k]) / dp - LATTICE_EPS).ceil() as i64;
            let hi = ((pmax[k] - pref[k]) / dp - LATTICE_EPS).ceil() as i64 - 1;
            let count = (i128::from(hi) - i128::from(lo[k]) + 1).max(0) as u128;
            total = total.saturating_mul(count);
            n[k] = usize::try_from(count).unwrap_or(usize::MAX);
        }
        let bytes = total.saturating_mul(4);
        let free = crate::sysmem::memory_available_bytes();
        if bytes > u128::from(free) {
            return Err(format!(
                "the lattice of dp {dp} from pointmin to pointmax has {total} nodes, {bytes} bytes, more than the {free} bytes of memory free"
            ));
        }
        Ok(Lattice {
            dp,
            pref,
            lo,
            n,
            data2d,
            drawing: true,
            free_mode: false,
            nodes: vec![0; total as usize],
            free: Vec::new(),
        })
    }
    fn idx(&self, i: [i64; 3]) -> Option<usize> {
        let mut r = 0usize;
        let mut stride = 1usize;
        for k in 0..3 {
            let j = i[k] - self.lo[k];
            if j < 0 || j as usize >= self.n[k] {
                return None;
            }
            r += j as usize * stride;
            stride *= self.n[k];
        }
        Some(r)
    }
    pub fn pos(&self, i: [i64; 3], posy: f64) -> [f64; 3] {
        [
            self.pref[0] + i[0] as f64 * self.dp,
            if self.data2d {
                posy
            } else {
                self.pref[1] + i[1] as f64 * self.dp
            },
            self.pref[2] + i[2] as f64 * self.dp,
        ]
    }
    /// Lattice index range of a box side at `a` and one at `b` (a <= b) along axis k: the
    /// nearest node of each, floor(x / dp + 0.5) in double precision as GenCase rounds (a
    /// side half-way between two nodes goes up, unless rounding leaves it just under:
    /// 06_Wavemaker's paddle side at y = 2 on nodes -0.05 + 0.02 i is 102.49999999999999);
    /// inclusive, may be empty.
    fn range(&self, k: usize, a: f64, b: f64) -> (i64, i64) {
        if self.data2d && k == 1 {
            return (0, 0);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        let at = |x: f64| (x - self.pref[k]) / self.dp;
        ((at(a) + 0.5).floor() as i64, (at(b) + 0.5).floor() as i64)
    }
    /// Lattice index range of the nodes strictly between the nearest nodes (`range`) of the
    /// sides at `a` and `b` along axis k (inclusive, may be empty): GenCase's fill box, which
    /// fills the layer under a top half-way between nodes (05_SloshingTank: 0.093 m on dp
    /// 0.002), not one whose top falls on a node (10_WavesPistonAWAS) nor one whose top is
    /// nearest a node above it (12_FloatingWaves: 0.401 m on dp 0.005 stops at 0.395 m).
    fn strictly_inside(&self, k: usize, a: f64, b: f64) -> (i64, i64) {
        let (lo, hi) = self.range(k, a, b);
        if self.data2d && k == 1 {
            return (lo, hi);
        }
        (lo + 1, hi - 1)
    }
    /// The index ranges of the nodes in the bounding box of `pts` grown by `pad` (rounded
    /// outwards; y is the one layer of a 2-D lattice).
    fn node_span(&self, pts: &[[f64; 3]], pad: f64) -> [(i64, i64); 3] {
        std::array::from_fn(|k| {
            if self.data2d && k == 1 {
                return (0, 0);
            }
            let lo = pts.iter().map(|p| p[k]).fold(f64::INFINITY, f64::min) - pad;
            let hi = pts.iter().map(|p| p[k]).fold(f64::NEG_INFINITY, f64::max) + pad;
            let at = |x: f64| (x - self.pref[k]) / self.dp;
            self.clip(k, (at(lo).floor() as i64, at(hi).ceil() as i64))
        })
    }
    /// The index range `r` along axis k cut to the lattice's nodes (so that a shape reaching
    /// far past the domain costs no loop over nodes that are not there).
    fn clip(&self, k: usize, r: (i64, i64)) -> (i64, i64) {
        let last = self.lo[k].saturating_add(self.n[k] as i64 - 1);
        (r.0.max(self.lo[k]), r.1.min(last))
    }
    fn nearest(&self, p: [f64; 3]) -> [i64; 3] {
        std::array::from_fn(|k| {
            if self.data2d && k == 1 {
                0
            } else {
                ((p[k] - self.pref[k]) / self.dp).round() as i64
            }
        })
    }
    fn set(&mut self, i: [i64; 3], v: u32) {
        if let Some(j) = self.idx(i).filter(|_| self.drawing) {
            self.nodes[j] = v;
            if self.free_mode && self.free.is_empty() {
                self.free = vec![false; self.nodes.len()];
            }
            if let Some(f) = self.free.get_mut(j) {
                *f = self.free_mode;
            }
        }
    }
    /// Whether the node at `p`'s nearest lattice position is in the domain (a free particle
    /// out of it is dropped, as GenCase drops it).
    fn covers(&self, p: [f64; 3]) -> bool {
        self.idx(self.nearest(p)).is_some()
    }
    /// Whether node `j` was drawn last by a free shape (its free particles replace it).
    fn is_free(&self, j: usize) -> bool {
        self.free.get(j).copied().unwrap_or(false)
    }
    fn get(&self, i: [i64; 3]) -> Option<u32> {
        self.idx(i).map(|j| self.nodes[j])
    }
    fn index_of(&self, j: usize) -> [i64; 3] {
        let x = j % self.n[0];
        let y = (j / self.n[0]) % self.n[1];
        let z = j / (self.n[0] * self.n[1]);
        [
            self.lo[0] + x as i64,
            self.lo[1] + y as i64,
            self.lo[2] + z as i64,
        ]
    }
}

#[derive(Clone, Copy, PartialEq)]
enum DrawMode {
    Full,
    Solid,
    Face,
    Wire,
}

struct State {
    mk: u32,
    /// The y of a 2-D case's particles (data2dposy).
    posy: f64,
    mode: DrawMode,
    shift: [f64; 3],
    depth: usize,
    /// `<shiftmk>` offsets of whole blocks, by lattice mark (kind | mk).
    block_shift: HashMap<u32, [f64; 3]>,
    /// The shapes drawn, for `shapeout`, while `setactive drawshapes` is on.
    shapes: ShapeRecorder,
    drawing_shapes: bool,
    /// `setboxlimitmode mode="full"`: a fill box keeps the nodes of its sides too (the
    /// default, "inner", only those strictly inside).
    fill_box_sides: bool,
    /// The transformations `matrixsave` kept.
    saved: Vec<[f64; 3]>,
    /// `setnormalinvert`: the shapes drawn face the other way (their faces' corners in the
    /// opposite order), which is the side boundary normals are taken from.
    invert_normals: bool,
    /// The free shapes' particles (`setfrdrawmode`).
    free: FreeParticles,
}

impl State {
    /// What the current mk draws.
    fn matter(&self) -> Matter {
        match self.mk & KIND_MASK {
            BOUND => Matter::Bound(self.mk & MK_MASK),
            FLUID => Matter::Fluid(self.mk & MK_MASK),
            _ => Matter::Void,
        }
    }
    fn add_shape(&mut self, mut s: Shape) {
        if self.invert_normals {
            s.invert();
        }
        if self.drawing_shapes {
            self.shapes.add(s);
        }
    }
}

pub struct Generated {
    pub particles: Particles,
    pub blocks: Vec<MkBlock>,
    /// The `shapeout`s, for GenCase's shape files.
    pub shapes: Vec<ShapeOut>,
    /// The free particles of each block that has some (its mk, how many): the last of its
    /// particles.
    pub free: Vec<(u32, u32)>,
}

/// Runs the geometry commands and returns the particles in id order (fixed, then moving, then
/// fluid; each by mk, nodes in x-fastest order) with their blocks. `vars` are the variables
/// before the definition's own (GenCase's predefined ones), which the variable commands set
/// as they run. `moving` lists the mkbound values of the moving bodies.
#[allow(clippy::too_many_arguments)]
pub fn generate(
    ctx: &Ctx,
    vars: Vars,
    geometry: Node,
    lat: &mut Lattice,
    posy: f64,
    mkboundfirst: u32,
    mkfluidfirst: u32,
    rho0: f32,
    moving: &[u32],
    floating: &[u32],
) -> Result<Generated> {
    let commands =
        child(geometry, "commands").ok_or_else(|| ctx.err(geometry, "missing <commands>"))?;
    let lists = named_lists(commands);
    let main =
        child(commands, "mainlist").ok_or_else(|| ctx.err(commands, "missing <mainlist>"))?;
    let mut ctx = Ctx {
        path: ctx.path,
        doc: ctx.doc,
        vars,
    };
    let mut st = State {
        mk: 0,
        posy,
        mode: DrawMode::Full,
        shift: [0.0; 3],
        depth: 0,
        block_shift: HashMap::new(),
        shapes: ShapeRecorder::default(),
        drawing_shapes: true,
        fill_box_sides: false,
        saved: Vec::new(),
        invert_normals: false,
        free: FreeParticles::default(),
    };
    run_list(&mut ctx, main, lat, &mut st, &lists)?;

    // Group nodes into blocks; a free shape's nodes give way to its free particles.
    let mut groups: HashMap<u32, Vec<[f64; 3]>> = HashMap::new();
    for (j, &v) in lat.nodes.iter().enumerate() {
        if v != 0 && !lat.is_free(j) {
            groups
                .entry(v)
                .or_default()
                .push(lat.pos(lat.index_of(j), posy));
        }
    }
    let mut free_count: HashMap<u32, u32> = HashMap::new();
    for (mark, q) in std::mem::take(&mut st.free).without_overlaps(lat.dp) {
        groups.entry(mark).or_default().push(q);
        *free_count.entry(mark).or_default() += 1;
    }
    let mut keys: Vec<u32> = groups.keys().copied().collect();
    let kind_of = |k: u32| {
        if k & KIND_MASK != BOUND {
            BlockKind::Fluid
        } else if moving.contains(&(k & MK_MASK)) {
            BlockKind::Moving
        } else if floating.contains(&(k & MK_MASK)) {
            BlockKind::Floating
        } else {
            BlockKind::Fixed
        }
    };
    // Fixed, moving, floating, fluid (formats.md §2.1), then by mk.
    keys.sort_by_key(|&k| (kind_of(k), k & MK_MASK));
    let mut p = Particles::default();
    let mut blocks = Vec::new();
    let mut free = Vec::new();
    for k in keys {
        let nodes = &groups[&k];
        let bound = k & KIND_MASK == BOUND;
        let mktype = k & MK_MASK;
        let mk = mktype + if bound { mkboundfirst } else { mkfluidfirst };
        blocks.push(MkBlock {
            kind: kind_of(k),
            mktype,
            mk,
            begin: p.len() as u32,
            count: nodes.len() as u32,
        });
        if let Some(&c) = free_count.get(&k) {
            free.push((mk, c));
        }
        let off = st.block_shift.get(&k).copied().unwrap_or([0.0; 3]);
        for &q in nodes {
            p.idp.push(p.idp.len() as u32);
            p.pos.push([q[0] + off[0], q[1] + off[1], q[2] + off[2]]);
            p.vel.push([0.0; 3]);
            p.rho.push(rho0);
        }
    }
    Ok(Generated {
        particles: p,
        blocks,
        shapes: st.shapes.outs,
        free,
    })
}

fn run_list(
    ctx: &mut Ctx,
    list: Node,
    lat: &mut Lattice,
    st: &mut State,
    lists: &Lists,
) -> Result<()> {
    for n in elements(list) {
        let tag = n.tag_name().name();
        if lat.free_mode && FREE_REFUSED.contains(&tag) {
            return Err(ctx.err(
                n,
                format!("{tag} in free drawing mode (setfrdrawmode auto=\"true\") is not supported by sphyrna's GenCase (drawbox and drawextrude are)"),
            ));
        }
        match tag {
            "setmkfluid" => st.mk = FLUID | mk_value(ctx, n)?,
            "setmkbound" => st.mk = BOUND | mk_value(ctx, n)?,
            "setmkvoid" => st.mk = 0,
            "setdrawmode" => {
                st.mode = match n.attribute("mode").unwrap_or("full").trim() {
                    "full" => DrawMode::Full,
                    "solid" => DrawMode::Solid,
                    "face" => DrawMode::Face,
                    "wire" => DrawMode::Wire,
                    m => return Err(ctx.err(n, format!("unknown draw mode '{m}'"))),
                }
            }
            "setshapemode" => st.shapes.mode = ShapeMode::parse(ctx, n)?,
            // The draws that follow place free particles on their shapes (`free_draw`).
            "setfrdrawmode" => lat.free_mode = ctx.bool_attr(n, "auto")?.unwrap_or(true),
            // The shapes drawn since the last one (and before, with reset="false").
            "shapeout" => {
                let reset = ctx.bool_attr(n, "reset")?.unwrap_or(true);
                st.shapes
                    .shapeout(n.attribute("file").unwrap_or("").trim(), reset);
            }
            "normals" | "list" => {}
            // Variables, as the commands run; their exports are `xml::collect_vars`'s.
            "newvarcte" | "newvar" | "setvar" => set_vars(ctx, n)?,
            "exportvar" => {}
            // The definition's own checks: stop, with its text, when the condition holds.
            "abort" => {
                let cond = n.attribute("if").unwrap_or("1").trim();
                let cond = cond.strip_prefix('#').unwrap_or(cond);
                let holds = super::expr::eval_condition(cond, &ctx.vars)
                    .map_err(|e| ctx.err(n, format!("attribute if=\"{cond}\": {e}")))?;
                if holds {
                    let text = n.attribute("text").unwrap_or("the definition aborts");
                    return Err(ctx.err(n, format!("<abort if=\"{cond}\">: {text}")));
                }
            }
            // `drawpoints="0"`: the draws that follow mark no node (GenCase then draws shapes
            // for the boundary normals alone, which sphyrna does not compute: mDBC is refused).
            "setactive" => {
                if let Some(v) = ctx.bool_attr(n, "drawpoints")? {
                    lat.drawing = v;
                }
                if let Some(v) = ctx.bool_attr(n, "drawshapes")? {
                    st.drawing_shapes = v;
                }
            }
            // The drawing configuration back to its defaults.
            "resetdraw" => {
                lat.drawing = true;
                st.drawing_shapes = true;
                st.invert_normals = false;
                st.mode = DrawMode::Full;
            }
            "setboxlimitmode" => {
                st.fill_box_sides = match n.attribute("mode").unwrap_or("inner").trim() {
                    "full" => true,
                    "inner" => false,
                    m => {
                        return Err(ctx.err(
                            n,
                            format!("setboxlimitmode: unknown mode '{m}' (inner or full)"),
                        ));
                    }
                }
            }
            // The side the shapes drawn next face (the shape files, the boundary normals).
            "setnormalinvert" => st.invert_normals = ctx.bool_attr(n, "invert")?.unwrap_or(true),
            "move" => {
                let d = ctx.xyz(n)?;
                for k in 0..3 {
                    st.shift[k] += d[k];
                }
            }
            "matrixreset" => st.shift = [0.0; 3],
            // The transformation (a translation: `move`) kept and restored.
            "matrixsave" => st.saved.push(st.shift),
            "matrixload" => {
                st.shift = st
                    .saved
                    .pop()
                    .ok_or_else(|| ctx.err(n, "matrixload without a matrixsave before it"))?;
            }
            // The next mk of the kind drawn (`next="true"`).
            "setmknextbound" | "setmknextfluid" => {
                let kind = if tag == "setmknextbound" {
                    BOUND
                } else {
                    FLUID
                };
                if ctx.bool_attr(n, "next")?.unwrap_or(true) {
                    if st.mk & KIND_MASK != kind {
                        return Err(ctx.err(
                            n,
                            format!("{tag}: the mk drawn is not of that kind (set one first)"),
                        ));
                    }
                    st.mk += 1;
                }
            }
            // sphyrna extension: offsets every particle of a block after the lattice is
            // filled (a wall that must sit between lattice nodes, e.g. a deck whose underside
            // is half a spacing off the still-water level). DualSPHysics's GenCase ignores it.
            "shiftmk" => {
                let mk = ctx.num(n, "mk")? as u32;
                let kind = match n.attribute("kind").map(str::trim) {
                    Some("bound") | None => BOUND,
                    Some("fluid") => FLUID,
                    Some(o) => return Err(ctx.err(n, format!("kind '{o}' is not bound or fluid"))),
                };
                st.block_shift.insert(kind | mk, ctx.xyz(n)?);
            }
            "runlist" => {
                let (l, times) = runlist_target(ctx, n, lists, st.depth)?;
                st.depth += 1;
                for _ in 0..times {
                    run_list(ctx, l, lat, st, lists)?;
                }
                st.depth -= 1;
            }
            "drawbox" => draw_box(ctx, n, lat, st)?,
            "fillbox" => fill_box(ctx, n, lat, st)?,
            "drawpoint" => {
                let p = shifted(ctx.xyz(n)?, st);
                let i = lat.nearest(p);
                lat.set(i, st.mk);
            }
            "drawpoints" => {
                for p in points(ctx, n)? {
                    let i = lat.nearest(shifted(p, st));
                    lat.set(i, st.mk);
                }
            }
            "drawline" | "drawlines" => {
                let pts = points(ctx, n)?;
                for w in pts.windows(2) {
                    draw_segment(lat, shifted(w[0], st), shifted(w[1], st), st.mk);
                }
            }
            "drawpolygon" => draw_polygon(ctx, n, lat, st)?,
            "drawprism" => draw_prism(ctx, n, lat, st)?,
            "drawsphere" | "drawcylinder" | "drawellipsoid" => draw_round(ctx, n, lat, st)?,
            "drawfilestl" | "drawfilevtk" => draw_file_stl(ctx, n, lat, st)?,
            "drawextrude" => draw_extrude(ctx, n, lat, st)?,
            "drawbeach" => draw_beach(ctx, n, lat, st)?,
            "fillvoidpoint" => fill_void_point(ctx, n, lat, st)?,
            "redraw" | "redrawbox" => redraw(ctx, n, lat, st)?,
            other => {
                return Err(ctx.err(
                    n,
                    format!("geometry command '{other}' is not supported by sphyrna's GenCase (see README, 'Case definition')"),
                ));
            }
        }
    }
    Ok(())
}

/// The commands that draw or fill particles but have no free shape in sphyrna's GenCase:
/// refused by name in free drawing mode.
const FREE_REFUSED: &[&str] = &[
    "fillbox",
    "drawpoint",
    "drawpoints",
    "drawline",
    "drawlines",
    "drawpolygon",
    "drawprism",
    "drawsphere",
    "drawellipsoid",
    "drawfilestl",
    "drawfilevtk",
    "drawbeach",
    "fillvoidpoint",
];

/// Adds the free particles `pts` of the current mk (none for void, none while
/// `setactive drawpoints` is off), those in the lattice's domain.
fn add_free(lat: &Lattice, st: &mut State, pts: Vec<[f64; 3]>) {
    if lat.drawing && st.mk & KIND_MASK != 0 {
        st.free.add(st.mk, pts, |p| lat.covers(p));
    }
}

fn shifted(p: [f64; 3], st: &State) -> [f64; 3] {
    [p[0] + st.shift[0], p[1] + st.shift[1], p[2] + st.shift[2]]
}

fn points(ctx: &Ctx, n: Node) -> Result<Vec<[f64; 3]>> {
    elements(n)
        .filter(|c| c.tag_name().name() == "point")
        .map(|c| ctx.xyz(c))
        .collect()
}

/// The `mk` attribute of `n`: a whole number from 0 to 65535.
fn mk_value(ctx: &Ctx, n: Node) -> Result<u32> {
    let v = ctx.num(n, "mk")?;
    if v.fract() == 0.0 && (0.0..=MK_MASK as f64).contains(&v) {
        Ok(v as u32)
    } else {
        Err(ctx.err(n, format!("mk=\"{v}\": a whole number from 0 to {MK_MASK}")))
    }
}

/// The `<point>`s of `n`, shifted by the current `move`.
fn shifted_points(ctx: &Ctx, n: Node, st: &State) -> Result<Vec<[f64; 3]>> {
    Ok(points(ctx, n)?
        .into_iter()
        .map(|p| shifted(p, st))
        .collect())
}

/// The points (at least `min`, shifted) of a 2-D command drawing a section in the x-z plane.
fn section_points(
    ctx: &Ctx,
    n: Node,
    lat: &Lattice,
    st: &State,
    min: usize,
) -> Result<Vec<[f64; 3]>> {
    let tag = n.tag_name().name();
    if !lat.data2d {
        return Err(ctx.err(n, format!("{tag} is supported in 2-D cases only")));
    }
    let pts = shifted_points(ctx, n, st)?;
    if pts.len() < min {
        return Err(ctx.err(n, format!("{tag} needs at least {min} points")));
    }
    Ok(pts)
}

/// `point` + `size` (or `endpoint`) of a box, shifted by the current `move`.
fn box_corners(ctx: &Ctx, n: Node, st: &State) -> Result<([f64; 3], [f64; 3])> {
    let p = child(n, "point").ok_or_else(|| ctx.err(n, "missing <point>"))?;
    let a = shifted(ctx.xyz(p)?, st);
    let b = if let Some(s) = child(n, "size") {
        let s = ctx.xyz(s)?;
        [a[0] + s[0], a[1] + s[1], a[2] + s[2]]
    } else if let Some(e) = child(n, "endpoint") {
        shifted(ctx.xyz(e)?, st)
    } else {
        return Err(ctx.err(n, "missing <size> or <endpoint>"));
    };
    Ok((a, b))
}

/// `drawbox`: `boxfill` is `solid`, `all`, or faces `top|bottom|left|right|front|back`
/// (left/right = x min/max, front/back = y min/max, bottom/top = z min/max). A face is the
/// outermost node layer of the box; `layers vdp="0,1,…"` repeats the faces v nodes further
/// out. In 2-D, front and back are ignored.
fn draw_box(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &mut State) -> Result<()> {
    let (a, b) = box_corners(ctx, n, st)?;
    let fill = child(n, "boxfill")
        .and_then(|f| f.text())
        .unwrap_or("solid")
        .to_ascii_lowercase();
    let r: [(i64, i64); 3] = std::array::from_fn(|k| lat.range(k, a[k], b[k]));
    let mut faces = [[false; 2]; 3];
    let mut solid = false;
    // `a | b` adds faces, `^ c` takes one away (`all^top`: every face but the top).
    for (k, part) in fill.split('^').enumerate() {
        let on = k == 0;
        for w in part.split('|').map(|s| s.trim()) {
            match w {
                "solid" => solid = on,
                "all" => faces = [[on; 2]; 3],
                "left" => faces[0][0] = on,
                "right" => faces[0][1] = on,
                "front" => faces[1][0] = on,
                "back" => faces[1][1] = on,
                "bottom" => faces[2][0] = on,
                "top" => faces[2][1] = on,
                "" => {}
                o => return Err(ctx.err(n, format!("unknown boxfill '{o}'"))),
            }
        }
    }
    let shape_faces = if solid { [[true; 2]; 3] } else { faces };
    let layers = layer_offsets(ctx, n)?;
    // A layer moves the drawn faces v dp outwards; a side not drawn stays where it is
    // (mdbc/04_Dambreak: the tank's walls end at its top, z = 1, in every layer, and the
    // geometry for its normals gives the side not drawn its dp/2 by hand).
    let dp = lat.dp;
    let moved = |v: f64| -> ([f64; 3], [f64; 3]) {
        let (mut lo, mut hi): ([f64; 3], [f64; 3]) = (
            std::array::from_fn(|k| a[k].min(b[k])),
            std::array::from_fn(|k| a[k].max(b[k])),
        );
        for k in 0..3 {
            if shape_faces[k][0] {
                lo[k] -= v * dp;
            }
            if shape_faces[k][1] {
                hi[k] += v * dp;
            }
        }
        (lo, hi)
    };
    for &v in &layers {
        let (lo, hi) = moved(v);
        st.add_shape(Shape::cuboid(st.matter(), lo, hi, shape_faces));
    }
    if lat.data2d {
        faces[1] = [false; 2];
    }
    if lat.free_mode {
        if layers != [0.0] {
            return Err(ctx.err(
                n,
                "drawbox with <layers> in free drawing mode (setfrdrawmode) is not supported",
            ));
        }
        let part = match (solid, st.mode) {
            (true, DrawMode::Solid) => BoxPart::Interior,
            (true, _) => BoxPart::All,
            (false, _) => BoxPart::Faces(faces),
        };
        let lo = std::array::from_fn(|k| a[k].min(b[k]));
        let hi = std::array::from_fn(|k| a[k].max(b[k]));
        let pts = super::free_draw::box_points(lo, hi, part, lat.dp, lat.data2d.then_some(st.posy));
        add_free(lat, st, pts);
    }
    if solid {
        // Drawn in mode solid (the volume without its surface), a solid box holds the nodes
        // strictly inside it (07_WavemakerFile's piston: GenCase's 545 particles, 5 x 109).
        let rs: [(i64, i64); 3] = if st.mode == DrawMode::Solid {
            std::array::from_fn(|k| lat.clip(k, lat.strictly_inside(k, a[k], b[k])))
        } else {
            std::array::from_fn(|k| lat.clip(k, r[k]))
        };
        for z in rs[2].0..=rs[2].1 {
            for y in rs[1].0..=rs[1].1 {
                for x in rs[0].0..=rs[0].1 {
                    lat.set([x, y, z], st.mk);
                }
            }
        }
    }
    for &v in &layers {
        // A whole number of nodes moves the node range itself (no rounding of the moved
        // side); a fraction moves the side and rounds it to its node.
        let rr: [(i64, i64); 3] = if v.fract() == 0.0 {
            let v = v as i64;
            std::array::from_fn(|k| {
                let lo = if faces[k][0] { r[k].0 - v } else { r[k].0 };
                let hi = if faces[k][1] { r[k].1 + v } else { r[k].1 };
                (lo, hi)
            })
        } else {
            let (lo, hi) = moved(v);
            std::array::from_fn(|k| lat.range(k, lo[k], hi[k]))
        };
        for (k, f) in faces.iter().enumerate() {
            for (side, &on) in f.iter().enumerate() {
                if !on {
                    continue;
                }
                let plane = if side == 0 { rr[k].0 } else { rr[k].1 };
                if lat.clip(k, (plane, plane)) != (plane, plane) {
                    continue;
                }
                let (u, w) = ((k + 1) % 3, (k + 2) % 3);
                let (ru, rw) = (lat.clip(u, rr[u]), lat.clip(w, rr[w]));
                for i in ru.0..=ru.1 {
                    for j in rw.0..=rw.1 {
                        let mut c = [0i64; 3];
                        c[k] = plane;
                        c[u] = i;
                        c[w] = j;
                        lat.set(c, st.mk);
                    }
                }
            }
        }
    }
    Ok(())
}

/// `fillbox`: flood fill of the empty nodes connected to the seed `x y z`, inside the box
/// (`modefill void`). Drawn nodes stop the fill.
fn fill_box(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &State) -> Result<()> {
    let seed = shifted(ctx.xyz(n)?, st);
    if !lat.drawing {
        return Ok(());
    }
    let modes = child(n, "modefill")
        .and_then(|m| m.text())
        .unwrap_or("void")
        .to_ascii_lowercase();
    for m in modes.split('|').map(|s| s.trim()) {
        if m != "void" && !m.is_empty() {
            return Err(ctx.err(n, format!("modefill '{m}' is not supported (only 'void')")));
        }
    }
    let (a, b) = box_corners(ctx, n, st)?;
    let r: [(i64, i64); 3] = std::array::from_fn(|k| {
        if st.fill_box_sides {
            lat.range(k, a[k], b[k])
        } else {
            lat.strictly_inside(k, a[k], b[k])
        }
    });
    let data2d = lat.data2d;
    let inside =
        move |c: [i64; 3]| (0..3).all(|k| (data2d && k == 1) || (c[k] >= r[k].0 && c[k] <= r[k].1));
    let walls = match n.attribute("mkbound") {
        None => None,
        Some(list) => Some(super::xml::parse_mk_list(list).ok_or_else(|| {
            ctx.err(
                n,
                format!("mkbound=\"{list}\" is not a list of values and ranges"),
            )
        })?),
    };
    let passable = move |v: u32| match &walls {
        None => v == 0,
        Some(mks) => v == 0 || (v & KIND_MASK == BOUND && !mks.contains(&(v & MK_MASK))),
    };
    flood_void(lat, lat.nearest(seed), st.mk, inside, passable);
    Ok(())
}

/// `redraw` and `redrawbox`: the drawn nodes (those of `mkbound` or `mkfluid` alone, where
/// either is given; `redrawbox`'s within its box, from its sides' nearest nodes) take the
/// current mk, or are emptied under `setmkvoid` (mDBC 07 draws its shapes for the normals,
/// then empties the lattice before drawing its particles).
fn redraw(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &State) -> Result<()> {
    if !lat.drawing {
        return Ok(());
    }
    if !st.free.is_empty() {
        return Err(ctx.err(
            n,
            "redraw after free particles were drawn (setfrdrawmode) is not supported",
        ));
    }
    let mut selected: Vec<u32> = Vec::new();
    for (attr, kind) in [("mkbound", BOUND), ("mkfluid", FLUID)] {
        if let Some(list) = n.attribute(attr) {
            let mks = super::xml::parse_mk_list(list).ok_or_else(|| {
                ctx.err(
                    n,
                    format!("{attr}=\"{list}\" is not a list of values and ranges"),
                )
            })?;
            selected.extend(mks.into_iter().map(|m| kind | m));
        }
    }
    // The box's nodes (`redrawbox`), else every node.
    let nodes: Box<dyn Iterator<Item = usize>> = if n.tag_name().name() == "redrawbox" {
        let (a, b) = box_corners(ctx, n, st)?;
        let r: [(i64, i64); 3] = std::array::from_fn(|k| lat.clip(k, lat.range(k, a[k], b[k])));
        let mut in_box = Vec::new();
        for z in r[2].0..=r[2].1 {
            for y in r[1].0..=r[1].1 {
                in_box.extend((r[0].0..=r[0].1).filter_map(|x| lat.idx([x, y, z])));
            }
        }
        Box::new(in_box.into_iter())
    } else {
        Box::new(0..lat.nodes.len())
    };
    for j in nodes {
        let v = lat.nodes[j];
        if v != 0 && (selected.is_empty() || selected.contains(&v)) {
            lat.nodes[j] = st.mk;
        }
    }
    Ok(())
}

/// `fillvoidpoint x y z`: the empty nodes connected to the seed's nearest node, over the
/// whole lattice, take the current mk (drawn nodes stop the fill).
fn fill_void_point(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &State) -> Result<()> {
    let seed = shifted(ctx.xyz(n)?, st);
    if lat.drawing {
        flood_void(lat, lat.nearest(seed), st.mk, |_| true, |v| v == 0);
    }
    Ok(())
}

/// Flood fill with `mk` of the empty nodes connected (through faces) to the node `s`, among
/// those `inside` accepts; the fill crosses the nodes `passable` accepts (the empty ones, and
/// under `fillbox mkbound` the boundaries it does not name) and takes only the empty ones;
/// nothing when `s` is not passable or not inside.
fn flood_void(
    lat: &mut Lattice,
    s: [i64; 3],
    mk: u32,
    inside: impl Fn([i64; 3]) -> bool,
    passable: impl Fn(u32) -> bool,
) {
    if !inside(s) || !lat.get(s).is_some_and(&passable) {
        return;
    }
    // One bit a node: the nodes crossed, so that a boundary node crossed is not crossed again.
    let mut seen = vec![0u64; lat.nodes.len().div_ceil(64)];
    let is_seen = |seen: &[u64], j: usize| seen[j / 64] >> (j % 64) & 1 == 1;
    let mut q = VecDeque::from([s]);
    let take = |lat: &mut Lattice, seen: &mut [u64], c: [i64; 3]| {
        let j = lat.idx(c).expect("a passable node is on the lattice");
        seen[j / 64] |= 1 << (j % 64);
        if lat.nodes[j] == 0 {
            lat.set(c, mk);
        }
    };
    take(lat, &mut seen, s);
    let dirs: &[[i64; 3]] = if lat.data2d {
        &[[1, 0, 0], [-1, 0, 0], [0, 0, 1], [0, 0, -1]]
    } else {
        &[
            [1, 0, 0],
            [-1, 0, 0],
            [0, 1, 0],
            [0, -1, 0],
            [0, 0, 1],
            [0, 0, -1],
        ]
    };
    while let Some(c) = q.pop_front() {
        for d in dirs {
            let nb = [c[0] + d[0], c[1] + d[1], c[2] + d[2]];
            let open = lat
                .idx(nb)
                .is_some_and(|j| !is_seen(&seen, j) && passable(lat.nodes[j]));
            if open && inside(nb) {
                take(lat, &mut seen, nb);
                q.push_back(nb);
            }
        }
    }
}

/// Rasterised segment: the nearest node of every point sampled every dp/4.
fn draw_segment(lat: &mut Lattice, a: [f64; 3], b: [f64; 3], mk: u32) {
    // Only the part of the segment over the lattice (a spacing around it) is sampled.
    let (mut t0, mut t1) = (0.0f64, 1.0f64);
    for k in (0..3).filter(|&k| !(lat.data2d && k == 1)) {
        let lo = lat.pref[k] + (lat.lo[k] - 1) as f64 * lat.dp;
        let hi = lat.pref[k] + (lat.lo[k] + lat.n[k] as i64) as f64 * lat.dp;
        let d = b[k] - a[k];
        if d == 0.0 {
            if a[k] < lo || a[k] > hi {
                return;
            }
        } else {
            let (ta, tb) = ((lo - a[k]) / d, (hi - a[k]) / d);
            t0 = t0.max(ta.min(tb));
            t1 = t1.min(ta.max(tb));
        }
    }
    if t0 > t1 {
        return;
    }
    let (a, b): ([f64; 3], [f64; 3]) = (
        std::array::from_fn(|k| a[k] + t0 * (b[k] - a[k])),
        std::array::from_fn(|k| a[k] + t1 * (b[k] - a[k])),
    );
    let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2) + (b[2] - a[2]).powi(2)).sqrt();
    let steps = ((len / (lat.dp * 0.25)).ceil() as usize).max(1);
    for s in 0..=steps {
        let t = s as f64 / steps as f64;
        let p = std::array::from_fn(|k| a[k] + t * (b[k] - a[k]));
        let i = lat.nearest(p);
        lat.set(i, mk);
    }
}

/// `drawpolygon` (2-D, points in the x-z plane): the outline (modes full, face, wire) and the
/// nodes inside by the even-odd rule (modes full, solid).
fn draw_polygon(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &mut State) -> Result<()> {
    let pts = section_points(ctx, n, lat, st, 3)?;
    st.add_shape(Shape::polygon(st.matter(), &pts));
    if matches!(st.mode, DrawMode::Full | DrawMode::Solid) {
        fill_polygon_xz(lat, &pts, st.mk);
    }
    if st.mode != DrawMode::Solid {
        for i in 0..pts.len() {
            draw_segment(lat, pts[i], pts[(i + 1) % pts.len()], st.mk);
        }
    }
    Ok(())
}

/// The nodes of a 2-D lattice inside the polygon `pts` (x-z plane), by the even-odd rule.
fn fill_polygon_xz(lat: &mut Lattice, pts: &[[f64; 3]], mk: u32) {
    let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
    for p in pts {
        for k in 0..3 {
            lo[k] = lo[k].min(p[k]);
            hi[k] = hi[k].max(p[k]);
        }
    }
    let rx = lat.clip(0, lat.range(0, lo[0], hi[0]));
    let rz = lat.clip(2, lat.range(2, lo[2], hi[2]));
    let ring: Vec<[f64; 2]> = pts.iter().map(|p| [p[0], p[2]]).collect();
    for z in rz.0..=rz.1 {
        for x in rx.0..=rx.1 {
            let p = lat.pos([x, 0, z], 0.0);
            if super::planar::even_odd(&ring, [p[0], p[2]]) {
                lat.set([x, 0, z], mk);
            }
        }
    }
}

/// How far from a face a node is drawn, in dp: nodes within this distance of a `drawprism`
/// face and whose projection falls on it. GenCase's beach of 09_WavesPiston (a 1:10 slope
/// on dp 0.02) gives its 1,126 boundary particles for a distance from 0.6 to 0.69 dp
/// (`scripts/gencase-parity.sh`); the dike of 10_WavesPistonAWAS (slopes of 2.8:1, filled)
/// is within 9 of GenCase's 17,156 particles at any distance.
const FACE_DISTANCE_DP: f64 = 0.65;

/// How far out of a closed body (a 3-D prism, an STL surface) a face of unit normal `n`
/// takes nodes: those whose lattice cell its plane crosses, nearer than dp/2 (|nx| + |ny| +
/// |nz|) (a node exactly half a spacing off an axis-aligned face is out: 06_Wavemaker's fluid
/// prism from y = 0 on nodes at -0.01 + 0.02 i starts at 0.01; 07_WavemakerFile's structure
/// has GenCase's 1,099 particles so).
fn outer_reach(n: [f64; 3], dp: f64) -> f64 {
    0.5 * dp * (n[0].abs() + n[1].abs() + n[2].abs()) * (1.0 - 1e-6)
}

/// The nodes of a 2-D lattice within `FACE_DISTANCE_DP` of the segment a-b (x-z plane) and
/// between the normals through its ends.
fn draw_face_segment(lat: &mut Lattice, a: [f64; 3], b: [f64; 3], mk: u32) {
    draw_face_segment_where(lat, a, b, mk, |_, _| true);
}

/// `draw_face_segment` for the nodes `keep(position, distance)` accepts.
fn draw_face_segment_where(
    lat: &mut Lattice,
    a: [f64; 3],
    b: [f64; 3],
    mk: u32,
    keep: impl Fn([f64; 3], f64) -> bool,
) {
    let tol = FACE_DISTANCE_DP * lat.dp;
    let [(x0, x1), _, (z0, z1)] = lat.node_span(&[a, b], tol);
    let (dx, dz) = (b[0] - a[0], b[2] - a[2]);
    let l2 = dx * dx + dz * dz;
    for z in z0..=z1 {
        for x in x0..=x1 {
            let p = lat.pos([x, 0, z], 0.0);
            let u = if l2 > 0.0 {
                ((p[0] - a[0]) * dx + (p[2] - a[2]) * dz) / l2
            } else {
                0.0
            };
            if !(-1e-9..=1.0 + 1e-9).contains(&u) {
                continue;
            }
            let d2 = (p[0] - a[0] - u * dx).powi(2) + (p[2] - a[2] - u * dz).powi(2);
            if d2 <= tol * tol * (1.0 + 1e-9) && keep(p, d2.sqrt()) {
                lat.set([x, 0, z], mk);
            }
        }
    }
}

/// `drawprism`: 2N points, the base polygon then the top one, its corners joined by the
/// lateral edges; `mask` lists the faces not drawn, numbered as GenCase numbers them: 1 the
/// base, 2 the top, 3 + k the side from corner k to k + 1. In a 2-D case the prism is cut by
/// the plane y = data2dposy, which its lateral edges must cross: its faces are the segments
/// of the cut's polygon (modes full, face, wire) and, for a prism with no side masked, the
/// nodes inside that polygon (modes full, solid).
fn draw_prism(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &mut State) -> Result<()> {
    let pts = shifted_points(ctx, n, st)?;
    if pts.len() < 6 || !pts.len().is_multiple_of(2) {
        return Err(ctx.err(
            n,
            "a prism needs 2N points (N >= 3): the base, then the top",
        ));
    }
    let mask = face_mask(ctx, n)?;
    let nn = pts.len() / 2;
    st.add_shape(Shape::prism(st.matter(), &pts[..nn], &pts[nn..], |f| {
        mask.contains(&(f as i64))
    }));
    if !lat.data2d {
        return draw_prism_3d(ctx, n, lat, st, &pts, &mask);
    }
    let y0 = st.posy;
    let mut cut = Vec::with_capacity(nn);
    for k in 0..nn {
        let (a, b) = (pts[k], pts[nn + k]);
        if a[1] == b[1] || (a[1] - y0) * (b[1] - y0) > 0.0 {
            return Err(ctx.err(
                n,
                format!(
                    "the prism's lateral edge {} does not cross the 2-D plane y = {y0}",
                    k + 1
                ),
            ));
        }
        let t = (y0 - a[1]) / (b[1] - a[1]);
        cut.push(std::array::from_fn(|c| a[c] + t * (b[c] - a[c])));
    }
    let side_masked = |k: usize| mask.contains(&(3 + k as i64));
    if matches!(st.mode, DrawMode::Full | DrawMode::Solid) && !(0..nn).any(side_masked) {
        fill_polygon_xz(lat, &cut, st.mk);
    }
    if st.mode != DrawMode::Solid {
        for k in (0..nn).filter(|&k| !side_masked(k)) {
            draw_face_segment(lat, cut[k], cut[(k + 1) % nn], st.mk);
        }
    }
    Ok(())
}

/// `drawextrude closed="false"`: the polyline of its `<point>`s swept along `<extrude x y z>`,
/// a sheet of one quad per segment facing (b - a) x extrude; `<layers vdp="...">` repeats the
/// sheet moved v dp along the quads' normals (negative: behind them), the corners mitred (the
/// offset segments meet). Each quad takes the nodes of a 3-D prism's face (modes full and
/// face); in a 2-D case the sheet is cut by the plane y = data2dposy, which the sweep must
/// cross, and each cut segment takes the nodes of a 2-D prism's side. A shape per layer.
fn draw_extrude(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &mut State) -> Result<()> {
    use crate::vec3::{cross, dot, norm, sub};
    if ctx.bool_attr(n, "closed")? == Some(true) {
        return Err(ctx.err(
            n,
            "drawextrude closed=\"true\" (a closed extrusion) is not supported; closed=\"false\" is",
        ));
    }
    let line = shifted_points(ctx, n, st)?;
    if line.len() < 2 {
        return Err(ctx.err(n, "drawextrude needs at least 2 points"));
    }
    let e = ctx.xyz(child(n, "extrude").ok_or_else(|| ctx.err(n, "missing <extrude>"))?)?;
    let layers = layer_offsets(ctx, n)?;
    // Each segment's unit normal, in the plane across the sweep.
    let normals: Vec<[f64; 3]> = line
        .windows(2)
        .map(|w| {
            let c = cross(sub(w[1], w[0]), e);
            let l = norm(c);
            if l > 0.0 { c.map(|x| x / l) } else { [0.0; 3] }
        })
        .collect();
    if normals.contains(&[0.0; 3]) {
        return Err(ctx.err(
            n,
            "drawextrude: a segment has no length or runs along the extrusion",
        ));
    }
    if st.mode == DrawMode::Wire {
        return Err(ctx.err(n, "draw mode wire is not supported for drawextrude"));
    }
    let y0 = st.posy;
    if lat.data2d
        && (e[1] == 0.0
            || line
                .iter()
                .any(|p| (y0 - p[1]) / e[1] < -1e-9 || (y0 - p[1]) / e[1] > 1.0 + 1e-9))
    {
        return Err(ctx.err(
            n,
            format!("drawextrude: the sweep does not cross the 2-D plane y = {y0}"),
        ));
    }
    for &v in &layers {
        let d = v * lat.dp;
        // A corner between normals a and b moves by d (a + b) / (1 + a . b): d along each.
        let moved: Vec<[f64; 3]> = (0..line.len())
            .map(|k| {
                let m = match (k.checked_sub(1).map(|i| normals[i]), normals.get(k)) {
                    (Some(a), Some(&b)) if 1.0 + dot(a, b) > 1e-9 => {
                        let s = 1.0 / (1.0 + dot(a, b));
                        std::array::from_fn(|i| s * (a[i] + b[i]))
                    }
                    (_, Some(&b)) => b,
                    (Some(a), None) => a,
                    (None, None) => [0.0; 3],
                };
                std::array::from_fn(|i| line[k][i] + d * m[i])
            })
            .collect();
        st.add_shape(Shape::sheet(st.matter(), &moved, e));
        if st.mode == DrawMode::Solid {
            continue;
        }
        let cut = |p: [f64; 3]| -> [f64; 3] {
            let t = (y0 - p[1]) / e[1];
            std::array::from_fn(|i| p[i] + t * e[i])
        };
        if lat.free_mode {
            let pts = if lat.data2d {
                let section: Vec<[f64; 3]> = moved.iter().map(|&p| cut(p)).collect();
                super::free_draw::polyline_points(&section, lat.dp)
            } else {
                super::free_draw::sheet_points(&moved, e, lat.dp)
            };
            add_free(lat, st, pts);
        }
        for w in moved.windows(2) {
            if lat.data2d {
                draw_face_segment(lat, cut(w[0]), cut(w[1]), st.mk);
            } else {
                let quad: Vec<[f64; 3]> = vec![
                    w[0],
                    w[1],
                    std::array::from_fn(|i| w[1][i] + e[i]),
                    std::array::from_fn(|i| w[0][i] + e[i]),
                ];
                if let Some(poly) = super::planar::PlanarPolygon::new(&quad) {
                    draw_face_polygon(lat, &poly, &quad, st.mk, |_, _| true);
                }
            }
        }
    }
    Ok(())
}

/// The offsets of `<layers vdp="0,-0.5,...">`, in dp (one layer at 0 without it).
fn layer_offsets(ctx: &Ctx, n: Node) -> Result<Vec<f64>> {
    match child(n, "layers").and_then(|l| l.attribute("vdp")) {
        Some(s) => s.split(',').map(|v| ctx.eval_str(n, "vdp", v)).collect(),
        None => Ok(vec![0.0]),
    }
}

/// The faces `mask="1|2|..."` leaves undrawn (GenCase's numbers: 1 the base, 2 the top, 3 + k
/// the side from corner k to k + 1).
fn face_mask(ctx: &Ctx, n: Node) -> Result<Vec<i64>> {
    let mut mask = Vec::new();
    for w in n.attribute("mask").unwrap_or("").split('|') {
        let w = w.trim();
        if !w.is_empty() {
            mask.push(ctx.eval_str(n, "mask", w)?.round() as i64);
        }
    }
    Ok(mask)
}

/// `drawbeach` (2-D): its points, a polygon of the x-z plane at any y, are the section of a
/// surface across the case's plane, a prism's sides without its ends: the sides `mask` does
/// not name (3 + k from corner k to k + 1; 1 and 2, the ends, change nothing in 2-D) take
/// the nodes of a 2-D prism's sides (modes full and face); nothing inside is drawn (a beach
/// is a surface: `fillvoidpoint` fills it, as 02_Periodicity does). Its shape is that prism,
/// from the points' y to as far the other side of the plane (GenCase's 16 shapes of 32
/// points for 02's two beaches).
fn draw_beach(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &mut State) -> Result<()> {
    let pts = section_points(ctx, n, lat, st, 2)?;
    let mask = face_mask(ctx, n)?;
    let y0 = st.posy;
    let far = |p: [f64; 3]| {
        let y = if p[1] == y0 {
            y0 + lat.dp
        } else {
            2.0 * y0 - p[1]
        };
        [p[0], y, p[2]]
    };
    let top: Vec<[f64; 3]> = pts.iter().map(|&p| far(p)).collect();
    st.add_shape(Shape::prism(st.matter(), &pts, &top, |f| {
        mask.contains(&(f as i64))
    }));
    if !matches!(st.mode, DrawMode::Full | DrawMode::Face) {
        return Err(ctx.err(n, "drawbeach is drawn in modes full and face only"));
    }
    let cut: Vec<[f64; 3]> = pts.iter().map(|p| [p[0], y0, p[2]]).collect();
    let nn = cut.len();
    for k in (0..nn).filter(|&k| !mask.contains(&(3 + k as i64))) {
        draw_face_segment(lat, cut[k], cut[(k + 1) % nn], st.mk);
    }
    Ok(())
}

/// `drawprism` in a 3-D case: base corners `pts[..N]`, top `pts[N..]`, the top the base moved
/// by one vector (a right or an oblique prism). Its faces not in `mask` (modes full, face)
/// take the nodes within `FACE_DISTANCE_DP` of their plane whose projection falls on them, as
/// the faces of a 2-D prism; a prism with no face masked is filled (modes full, solid): the
/// nodes whose line along the prism's axis meets the base inside it, between base and top.
fn draw_prism_3d(
    ctx: &Ctx,
    n: Node,
    lat: &mut Lattice,
    st: &State,
    pts: &[[f64; 3]],
    mask: &[i64],
) -> Result<()> {
    use super::planar::PlanarPolygon;
    use crate::vec3::sub;
    if st.mode == DrawMode::Wire {
        return Err(ctx.err(n, "draw mode wire is not supported for a 3-D prism"));
    }
    let nn = pts.len() / 2;
    let (base, top) = pts.split_at(nn);
    let axis = sub(top[0], base[0]);
    let size = pts
        .iter()
        .flat_map(|p| p.iter())
        .fold(0.0f64, |m, c| m.max(c.abs()))
        .max(lat.dp);
    for k in 1..nn {
        let d = sub(sub(top[k], base[k]), axis);
        if d.iter().any(|c| c.abs() > 1e-9 * size) {
            return Err(ctx.err(
                n,
                format!(
                    "the prism's top is not its base moved by one vector (corner {} differs): not supported in 3-D",
                    k + 1
                ),
            ));
        }
    }
    let base_poly = PlanarPolygon::new(base)
        .ok_or_else(|| ctx.err(n, "the prism's base corners lie on one line"))?;
    let height = base_poly.distance(top[0]);
    if height.abs() <= 1e-9 * size {
        return Err(ctx.err(n, "the prism's top lies in its base's plane"));
    }
    let mut faces: Vec<(i64, Vec<[f64; 3]>)> = vec![(1, base.to_vec()), (2, top.to_vec())];
    for k in 0..nn {
        let j = (k + 1) % nn;
        faces.push((3 + k as i64, vec![base[k], base[j], top[j], top[k]]));
    }
    let edge_tol = 1e-9 * lat.dp;
    let mk = st.mk;
    // Whether a point is in the prism: its line along the axis meets the base inside it,
    // between base and top.
    let in_prism = |p: [f64; 3]| {
        let t = base_poly.distance(p) / height;
        let q = std::array::from_fn(|k| p[k] - t * axis[k]);
        (-1e-9..=1.0 + 1e-9).contains(&t) && base_poly.contains_projection(q, edge_tol)
    };
    if matches!(st.mode, DrawMode::Full | DrawMode::Solid) && mask.iter().all(|&m| m == 0) {
        let r = lat.node_span(pts, 0.0);
        for z in r[2].0..=r[2].1 {
            for y in r[1].0..=r[1].1 {
                for x in r[0].0..=r[0].1 {
                    let p = lat.pos([x, y, z], 0.0);
                    if in_prism(p) {
                        lat.set([x, y, z], mk);
                    }
                }
            }
        }
    }
    if st.mode != DrawMode::Solid {
        for (_, f) in faces.iter().filter(|(num, _)| !mask.contains(num)) {
            if let Some(poly) = PlanarPolygon::new(f) {
                let reach = outer_reach(poly.normal, lat.dp);
                draw_face_polygon(lat, &poly, f, mk, |p, d| d < reach || in_prism(p));
            }
        }
    }
    Ok(())
}

/// The nodes within `FACE_DISTANCE_DP` of the plane of the face `poly` (corners `corners`)
/// whose projection falls on it, those that `keep(position, distance)` accepts.
fn draw_face_polygon(
    lat: &mut Lattice,
    poly: &super::planar::PlanarPolygon,
    corners: &[[f64; 3]],
    mk: u32,
    keep: impl Fn([f64; 3], f64) -> bool,
) {
    let tol = FACE_DISTANCE_DP * lat.dp;
    let r = lat.node_span(corners, tol);
    for z in r[2].0..=r[2].1 {
        for y in r[1].0..=r[1].1 {
            for x in r[0].0..=r[0].1 {
                let p = lat.pos([x, y, z], 0.0);
                let d = poly.distance(p).abs();
                if d <= tol * (1.0 + 1e-9)
                    && poly.contains_projection(p, 1e-9 * lat.dp)
                    && keep(p, d)
                {
                    lat.set([x, y, z], mk);
                }
            }
        }
    }
}

/// `drawfilestl file="..." [autofill="true"]`, and `drawfilevtk` the same of a legacy-VTK
/// surface's polygons (polydata or an unstructured grid, each polygon a fan of triangles):
/// the triangles of an STL file (binary or ASCII, relative to the definition's folder) placed
/// by `<drawscale>`, `<drawrotate>` and
/// `<drawmove>` (`super::stl::Placement`) and then by the current `move`. Their surface
/// (modes full and face): in 3-D each triangle takes the nodes whose lattice cell it overlaps
/// (`draw_triangle_cells`: watertight, so that a fill stays inside a closed surface even
/// where its mesh has cracks narrower than dp, as 13_Pump's; GenCase's own count is between
/// this rule's and the nodes within dp/2 (|nx| + |ny| + |nz|) of a triangle's plane that
/// project onto it, which leaks there); in 2-D the triangles are cut by the plane y =
/// data2dposy and each cut segment takes the nodes within that distance, as a 2-D prism's
/// faces. `autofill` (modes full and solid) fills the nodes inside the closed surface, by the
/// even-odd rule along lines of constant x (and y). GenCase's advanced filling (`advanced`,
/// `<depth>`) is refused by name.
fn draw_file_stl(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &mut State) -> Result<()> {
    use super::stl::{Placement, read_stl, read_vtk_triangles};
    if st.mode == DrawMode::Wire {
        return Err(ctx.err(n, "draw mode wire is not supported for an STL surface"));
    }
    if ctx.bool_attr(n, "advanced")? == Some(true) || child(n, "depth").is_some() {
        return Err(ctx.err(
            n,
            "GenCase's advanced filling (advanced=\"true\", <depth>) is not supported by sphyrna",
        ));
    }
    let tag = n.tag_name().name();
    let name = ctx
        .attr_str(n, "file")
        .ok_or_else(|| ctx.err(n, format!("<{tag}> needs file=")))?;
    let dir = ctx.path.parent().unwrap_or(std::path::Path::new("."));
    let path = dir.join(name.trim());
    let raw = if tag == "drawfilevtk" {
        read_vtk_triangles(&path).map_err(|e| ctx.err(n, e))?
    } else {
        read_stl(&path).map_err(|e| ctx.err(n, e))?
    };
    let vec3 = |tag: &str, names: [&str; 3], def: f64| -> Result<[f64; 3]> {
        match child(n, tag) {
            Some(c) => Ok([
                ctx.num_or(c, names[0], def)?,
                ctx.num_or(c, names[1], def)?,
                ctx.num_or(c, names[2], def)?,
            ]),
            None => Ok([def; 3]),
        }
    };
    let place = Placement {
        scale: vec3("drawscale", ["x", "y", "z"], 1.0)?,
        angles: vec3("drawrotate", ["angx", "angy", "angz"], 0.0)?,
        shift: vec3("drawmove", ["x", "y", "z"], 0.0)?,
    };
    let tris: Vec<[[f64; 3]; 3]> = raw
        .iter()
        .map(|t| t.map(|p| shifted(place.apply(p), st)))
        .collect();
    st.add_shape(Shape::mesh(st.matter(), &tris));
    let autofill = ctx.bool_attr(n, "autofill")?.unwrap_or(false);
    let mk = st.mk;
    let dp = lat.dp;
    // A column's lines are nudged off the lattice so that they miss the mesh's edges.
    let nudge = [
        1e-7 * std::f64::consts::PI * dp,
        1e-7 * std::f64::consts::E * dp,
    ];
    if lat.data2d {
        let y0 = st.posy;
        let cuts: Vec<[[f64; 3]; 2]> = tris.iter().filter_map(|t| cut_at_y(t, y0)).collect();
        // Where the line x = px crosses the cut segments.
        let crossings = |px: f64| {
            cuts.iter()
                .filter(move |s| (s[0][0] > px) != (s[1][0] > px))
                .map(move |s| s[0][2] + (px - s[0][0]) / (s[1][0] - s[0][0]) * (s[1][2] - s[0][2]))
        };
        if autofill && matches!(st.mode, DrawMode::Full | DrawMode::Solid) {
            let pts: Vec<[f64; 3]> = cuts.iter().flatten().copied().collect();
            let [rx, _, rz] = lat.node_span(&pts, 0.0);
            for x in rx.0..=rx.1 {
                let px = lat.pos([x, 0, 0], y0)[0] + nudge[0];
                let mut zs: Vec<f64> = crossings(px).collect();
                fill_between(lat, &mut zs, |z| [x, 0, z], rz, mk);
            }
        }
        if st.mode != DrawMode::Solid {
            // Out of the closed body, the nodes within `outer_reach`.
            let inside =
                |p: [f64; 3]| crossings(p[0] + nudge[0]).filter(|&z| z > p[2]).count() % 2 == 1;
            for s in &cuts {
                let (dx, dz) = (s[1][0] - s[0][0], s[1][2] - s[0][2]);
                let l = (dx * dx + dz * dz).sqrt().max(f64::MIN_POSITIVE);
                let reach = outer_reach([dz / l, 0.0, dx / l], lat.dp);
                draw_face_segment_where(lat, s[0], s[1], mk, |p, d| d < reach || inside(p));
            }
        }
        return Ok(());
    }
    if autofill && matches!(st.mode, DrawMode::Full | DrawMode::Solid) {
        let pts: Vec<[f64; 3]> = tris.iter().flatten().copied().collect();
        let [rx, ry, rz] = lat.node_span(&pts, 0.0);
        for y in ry.0..=ry.1 {
            for x in rx.0..=rx.1 {
                let p = lat.pos([x, y, 0], 0.0);
                let (px, py) = (p[0] + nudge[0], p[1] + nudge[1]);
                let mut zs: Vec<f64> = tris
                    .iter()
                    .filter_map(|t| z_on_triangle(t, px, py))
                    .collect();
                fill_between(lat, &mut zs, |z| [x, y, z], rz, mk);
            }
        }
    }
    if st.mode != DrawMode::Solid {
        for t in &tris {
            draw_triangle_cells(lat, t, mk);
        }
    }
    Ok(())
}

/// The nodes whose lattice cell (the cube of side dp about the node) the triangle `t`
/// overlaps: a conservative voxelisation, watertight for a closed surface (a fill through
/// face-neighbours cannot cross it).
fn draw_triangle_cells(lat: &mut Lattice, t: &[[f64; 3]; 3], mk: u32) {
    let h = 0.5 * lat.dp * (1.0 - 1e-6);
    let r = lat.node_span(t, h);
    for z in r[2].0..=r[2].1 {
        for y in r[1].0..=r[1].1 {
            for x in r[0].0..=r[0].1 {
                let c = lat.pos([x, y, z], 0.0);
                if triangle_overlaps_cube(t, c, h) {
                    lat.set([x, y, z], mk);
                }
            }
        }
    }
}

/// Whether the triangle `t` and the cube of centre `c` and half side `h` overlap, by the
/// separating axis theorem (Akenine-Moller 2001): the cube's three axes, the triangle's
/// normal and the nine cross products of their edges.
fn triangle_overlaps_cube(t: &[[f64; 3]; 3], c: [f64; 3], h: f64) -> bool {
    let v: [[f64; 3]; 3] = t.map(|p| [p[0] - c[0], p[1] - c[1], p[2] - c[2]]);
    let sub = |a: [f64; 3], b: [f64; 3]| [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    let cross = |a: [f64; 3], b: [f64; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let separates = |axis: [f64; 3]| {
        let p = v.map(|q| dot(q, axis));
        let lo = p[0].min(p[1]).min(p[2]);
        let hi = p[0].max(p[1]).max(p[2]);
        let reach = h * (axis[0].abs() + axis[1].abs() + axis[2].abs());
        lo > reach || hi < -reach
    };
    let e = [sub(v[1], v[0]), sub(v[2], v[1]), sub(v[0], v[2])];
    let unit = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    if unit.iter().any(|&a| separates(a)) || separates(cross(e[0], e[1])) {
        return false;
    }
    !unit
        .iter()
        .any(|&a| e.iter().any(|&ed| separates(cross(a, ed))))
}

/// The segment where the plane y = y0 cuts a triangle (None when it misses it or only
/// touches it at a corner).
fn cut_at_y(t: &[[f64; 3]; 3], y0: f64) -> Option<[[f64; 3]; 2]> {
    let mut pts = Vec::with_capacity(2);
    for k in 0..3 {
        let (a, b) = (t[k], t[(k + 1) % 3]);
        if (a[1] - y0) * (b[1] - y0) < 0.0 {
            let s = (y0 - a[1]) / (b[1] - a[1]);
            pts.push(std::array::from_fn(|c| a[c] + s * (b[c] - a[c])));
        } else if a[1] == y0 && b[1] == y0 {
            return Some([a, b]);
        } else if a[1] == y0 {
            pts.push(a);
        }
    }
    pts.dedup();
    (pts.len() == 2).then(|| [pts[0], pts[1]])
}

/// The z where the vertical line through (x, y) crosses a triangle, if it does.
fn z_on_triangle(t: &[[f64; 3]; 3], x: f64, y: f64) -> Option<f64> {
    let [a, b, c] = *t;
    let d = (b[1] - c[1]) * (a[0] - c[0]) + (c[0] - b[0]) * (a[1] - c[1]);
    if d.abs() < 1e-300 {
        return None;
    }
    let l1 = ((b[1] - c[1]) * (x - c[0]) + (c[0] - b[0]) * (y - c[1])) / d;
    let l2 = ((c[1] - a[1]) * (x - c[0]) + (a[0] - c[0]) * (y - c[1])) / d;
    let l3 = 1.0 - l1 - l2;
    (l1 >= 0.0 && l2 >= 0.0 && l3 >= 0.0).then(|| l1 * a[2] + l2 * b[2] + l3 * c[2])
}

/// Sets the nodes of a line (index `at(z)` for z in `rz`) lying between the crossings `zs`
/// taken in pairs (inside a closed surface by the even-odd rule).
fn fill_between(
    lat: &mut Lattice,
    zs: &mut [f64],
    at: impl Fn(i64) -> [i64; 3],
    rz: (i64, i64),
    mk: u32,
) {
    zs.sort_by(f64::total_cmp);
    for pair in zs.chunks_exact(2) {
        for z in rz.0..=rz.1 {
            let pz = lat.pref[2] + z as f64 * lat.dp;
            if pz >= pair[0] && pz <= pair[1] {
                lat.set(at(z), mk);
            }
        }
    }
}

/// `drawsphere radius` + `point` (centre), `drawcylinder radius` + two `point`s (axis ends),
/// `drawellipsoid` + `point` (centre) + `radius x y z`. Mode `solid` draws the lattice nodes
/// inside the shape (distance to centre or axis at most the radius); its surface, in modes
/// `full` and `face`, the nodes within `FACE_DISTANCE_DP` of it on either side (the shape
/// grown, and for `face` less the shape shrunk, by that distance: GenCase's 739 particles of
/// 04_ExternalForces' sphere of radius 5 dp, against 515 inside it). In a 2-D case the shape
/// is cut by the plane y = data2dposy, so a sphere or a cylinder along y draws a disc, an
/// ellipsoid an ellipse.
fn draw_round(ctx: &Ctx, n: Node, lat: &mut Lattice, st: &mut State) -> Result<()> {
    if st.mode == DrawMode::Wire {
        return Err(ctx.err(
            n,
            "draw mode wire is not supported for this shape (full, solid and face are)",
        ));
    }
    let tag = n.tag_name().name();
    if child(n, "layers").is_some() {
        return Err(ctx.err(
            n,
            format!("{tag}: <layers> is not supported for round shapes"),
        ));
    }
    if face_mask(ctx, n)?.iter().any(|&f| f != 0) {
        return Err(ctx.err(
            n,
            format!("{tag}: a mask of faces is not supported (mask=\"0\", none, is)"),
        ));
    }
    let pts = shifted_points(ctx, n, st)?;
    let need = if tag == "drawcylinder" { 2 } else { 1 };
    if pts.len() != need {
        return Err(ctx.err(n, format!("<{tag}> needs {need} <point>")));
    }
    let c = pts[0];
    let radii: [f64; 3] = if tag == "drawellipsoid" {
        let r = child(n, "radius").ok_or_else(|| ctx.err(n, "missing <radius x y z>"))?;
        ctx.xyz(r)?
    } else {
        let r = ctx.num(n, "radius")?;
        [r; 3]
    };
    if radii
        .iter()
        .enumerate()
        .any(|(k, &r)| r < 0.0 || (r == 0.0 && !(lat.data2d && k == 1)))
    {
        return Err(ctx.err(n, "radius must be positive"));
    }
    if lat.free_mode {
        // `FREE_REFUSED` leaves only the cylinder here.
        let disc = free_disc_section(lat, c, pts[1], radii[0], st.mode, st.posy)
            .map_err(|m| ctx.err(n, m))?;
        add_free(lat, st, disc);
    }
    st.add_shape(match tag {
        "drawcylinder" => Shape::cylinder(st.matter(), c, pts[1], radii[0]),
        _ => Shape::ellipsoid(st.matter(), c, radii),
    });
    let posy = c[1];
    let tol = FACE_DISTANCE_DP * lat.dp;
    // Inside the shape grown by `g` (shrunk where negative).
    let inside = |p: [f64; 3], g: f64| -> bool {
        let eps = 1.0 + 1e-9;
        match tag {
            "drawcylinder" => {
                let b = pts[1];
                let ax: [f64; 3] = std::array::from_fn(|k| b[k] - c[k]);
                let l2: f64 = ax.iter().map(|a| a * a).sum();
                let l = l2.sqrt();
                let d: [f64; 3] = std::array::from_fn(|k| p[k] - c[k]);
                let t = if l2 > 0.0 {
                    d.iter().zip(&ax).map(|(a, b)| a * b).sum::<f64>() / l2
                } else {
                    0.0
                };
                let e: [f64; 3] = std::array::from_fn(|k| d[k] - t * ax[k]);
                let r = radii[0] + g;
                let gt = if l > 0.0 { g / l } else { 0.0 };
                r > 0.0
                    && (-gt - 1e-9..=1.0 + gt + 1e-9).contains(&t)
                    && e.iter().map(|a| a * a).sum::<f64>() <= r * r * eps
            }
            _ => {
                let mut q = 0.0;
                for k in 0..3 {
                    if radii[k] > 0.0 {
                        let r = radii[k] + g;
                        if r <= 0.0 {
                            return false;
                        }
                        q += ((p[k] - c[k]) / r).powi(2);
                    }
                }
                q <= eps
            }
        }
    };
    let drawn = |p: [f64; 3]| match st.mode {
        DrawMode::Solid => inside(p, 0.0),
        DrawMode::Face => inside(p, tol) && !inside(p, -tol),
        _ => inside(p, tol),
    };
    let grow = if st.mode == DrawMode::Solid { 0.0 } else { tol };
    let (lo, hi): ([f64; 3], [f64; 3]) = if tag == "drawcylinder" {
        let b = pts[1];
        (
            std::array::from_fn(|k| c[k].min(b[k]) - radii[0] - grow),
            std::array::from_fn(|k| c[k].max(b[k]) + radii[0] + grow),
        )
    } else {
        (
            std::array::from_fn(|k| c[k] - radii[k] - grow),
            std::array::from_fn(|k| c[k] + radii[k] + grow),
        )
    };
    let [rx, ry, rz] = lat.node_span(&[lo, hi], 0.0);
    let mk = st.mk;
    for z in rz.0..=rz.1 {
        for y in ry.0..=ry.1 {
            for x in rx.0..=rx.1 {
                let mut p = lat.pos([x, y, z], posy);
                if lat.data2d {
                    p[1] = posy;
                }
                if drawn(p) {
                    lat.set([x, y, z], mk);
                }
            }
        }
    }
    Ok(())
}

/// The free particles of a cylinder from `a` to `b` of radius `r` in a 2-D case: its section
/// by the plane, where its axis is normal to the plane and one of its covers lies on it (the
/// cylinder of mDBC 05), is the disc drawn as GenCase 5.0 draws it (1,298 particles for
/// r = 19.5 dp): ceil(r / dp) rings at radii k r / ceil(r / dp), k = 1 to ceil(r / dp), each of
/// ceil(2 pi r_k / dp) particles from the +x direction, no centre. Other sections, 3-D
/// cylinders and draw modes other than full are errors (their rules are not known).
fn free_disc_section(
    lat: &Lattice,
    a: [f64; 3],
    b: [f64; 3],
    r: f64,
    mode: DrawMode,
    posy: f64,
) -> std::result::Result<Vec<[f64; 3]>, String> {
    if !lat.data2d {
        return Err(
            "drawcylinder in free drawing mode (setfrdrawmode) is supported in 2-D cases only"
                .into(),
        );
    }
    if mode != DrawMode::Full {
        return Err("drawcylinder in free drawing mode is supported in draw mode full only".into());
    }
    let tol = 1e-9 * lat.dp.max(r);
    let normal =
        (a[0] - b[0]).abs() < tol && (a[2] - b[2]).abs() < tol && (a[1] - b[1]).abs() > tol;
    let on_plane = (a[1] - posy).abs() < tol || (b[1] - posy).abs() < tol;
    if !(normal && on_plane) {
        return Err("drawcylinder in free drawing mode: only a cylinder along y with a cover on the case's plane (its section a disc) is supported".into());
    }
    let dp = lat.dp;
    let rings = ((r / dp) * (1.0 - 1e-12)).ceil().max(1.0) as usize;
    let mut out = Vec::new();
    for k in 1..=rings {
        let rk = r * k as f64 / rings as f64;
        let m = ((std::f64::consts::TAU * rk / dp) * (1.0 - 1e-12))
            .ceil()
            .max(1.0) as usize;
        for i in 0..m {
            let t = std::f64::consts::TAU * i as f64 / m as f64;
            out.push([a[0] + rk * t.cos(), posy, a[2] + rk * t.sin()]);
        }
    }
    Ok(out)
}

#[cfg(test)]
mod lattice_tests {
    use super::*;

    #[test]
    fn box_sides_go_to_their_nearest_node_and_ties_go_up() {
        // Through pointmin (-0.05) with dp 0.0085, as GenCase's 3-D dam break: the side at 0
        // goes to node 6 (x = 0.001) and the one at 0.4 to node 53 (x = 0.4005).
        let lat = Lattice::new(0.0085, [-0.05; 3], [-0.05; 3], [2.0; 3], false).unwrap();
        assert_eq!(lat.range(0, 0.0, 0.4), (6, 53));
        // Sides half-way between nodes go up, as GenCase rounds: x = -0.05 (between -3 and
        // -2 at dp 0.02) to -2, x = 0.05 to 3; 16_SolitaryWaves' box from z 0.5 to 0.58 on
        // dp 0.008 (62.5 and 72.5) holds 11 rows (GenCase's 33 particles of 3 columns).
        let lat = Lattice::new(0.02, [0.0; 3], [-1.0; 3], [1.0; 3], false).unwrap();
        assert_eq!(lat.range(0, -0.05, 0.05), (-2, 3));
        // A fill box keeps the nodes strictly inside: a side on a node leaves that node out,
        // a side half-way keeps the node under it (05_SloshingTank: top 0.093 on dp 0.002).
        assert_eq!(lat.strictly_inside(2, 0.0, 0.1), (1, 4));
        let lat = Lattice::new(0.008, [0.0; 3], [-1.0; 3], [1.0; 3], false).unwrap();
        assert_eq!(lat.range(2, 0.5, 0.58), (63, 73));
        let lat = Lattice::new(0.002, [0.0; 3], [-1.0; 3], [1.0; 3], false).unwrap();
        assert_eq!(lat.strictly_inside(2, 0.0, 0.093), (1, 46));
    }
}
