//! The user case definition `Name_Def.xml` (formats.md §4.5–4.8): constants with GenCase's
//! formulas, mk numbering, geometry, parameters and domain.

use super::domain::DomainDef;
use super::floating::FloatingBody;
use super::gencase::{Lattice, generate};
use super::normals::{NormalsDef, NormalsReport};
use super::shapes::{ShapeFile, ShapeOut};
use super::xml::{Ctx, Node, XmlDoc, child, collect_vars, elements};
use super::{BlockKind, Case, Constants, Params, Particles};
use crate::error::{Error, Result};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// What GenCase writes besides the solver case: the definition's text (for `Name.xml`), the
/// `shapeout`s (the shape files) and the files the motions name (copied next to `Name.xml`:
/// the name the case gives, the file read).
pub struct DefSource {
    pub text: String,
    pub shapes: Vec<ShapeOut>,
    pub motion_files: Vec<(String, PathBuf)>,
    /// `<normals>`: the boundary normals GenCase computes (for mDBC).
    pub normals: Option<NormalsDef>,
    /// The `<exportvar>` variables, for `Name.xml`'s `<uservars>` (name, value).
    pub uservars: Vec<(String, f64)>,
    /// The floating bodies, with what GenCase computes of them.
    pub floatings: Vec<FloatingBody>,
    /// The free particles of each block that has some (its mk, how many: the block's last
    /// particles).
    pub free: Vec<(u32, u32)>,
}

/// What `write_gencase` wrote besides `Name.xml` and `Name.bi4`.
pub struct GenCaseFiles {
    pub shape_files: Vec<ShapeFile>,
    pub normals: Option<NormalsReport>,
}

/// What a definition is loaded for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// A run: every section the solver reads is read and checked; what sphyrna cannot run is
    /// refused.
    Run,
    /// GenCase: the geometry, the constants and which boundaries move; the execution
    /// parameters, `<special>` and the movements themselves pass unread into `Name.xml`, where
    /// the solver (sphyrna's, which checks them then, or DualSPHysics's) reads them.
    GenCase,
}

/// `value` attribute, or `None` when the element is absent or has `auto="true"`.
fn value_or_auto(ctx: &Ctx, parent: Node, tag: &str) -> Result<Option<f64>> {
    let Some(n) = child(parent, tag) else {
        return Ok(None);
    };
    if ctx.bool_attr(n, "auto")? == Some(true) {
        return Ok(None);
    }
    ctx.num_opt(n, "value")
}

fn required(ctx: &Ctx, parent: Node, tag: &str) -> Result<f64> {
    let n = child(parent, tag)
        .ok_or_else(|| ctx.err(parent, format!("missing required element <{tag}>")))?;
    ctx.num(n, "value")
}

/// The `<definition>`'s dp (or `dp_override`), `pointmin`, `pointmax` and the lattice's
/// reference (`pointref`, or `pointmin` where there is none, as GenCase's), set as GenCase's
/// predefined variables `Dp`, `PosMin_x` ... `PosMax_z`, `Data2D` and `Data2DPosy` (and the
/// reference that `roundposx()` rounds to).
pub(super) fn definition(
    ctx: &mut Ctx,
    defn: Node,
    dp_override: Option<f64>,
) -> Result<Definition> {
    let dp = match dp_override {
        Some(d) => d,
        None => ctx.num(defn, "dp")?,
    };
    if dp <= 0.0 {
        return Err(ctx.err(defn, "dp must be positive"));
    }
    let pmin =
        ctx.xyz(child(defn, "pointmin").ok_or_else(|| ctx.err(defn, "missing <pointmin>"))?)?;
    let pmax =
        ctx.xyz(child(defn, "pointmax").ok_or_else(|| ctx.err(defn, "missing <pointmax>"))?)?;
    ctx.vars.set("Dp", dp);
    for (k, c) in ["x", "y", "z"].iter().enumerate() {
        ctx.vars.set(&format!("PosMin_{c}"), pmin[k]);
        ctx.vars.set(&format!("PosMax_{c}"), pmax[k]);
    }
    ctx.vars
        .set("Data2D", if pmin[1] == pmax[1] { 1.0 } else { 0.0 });
    ctx.vars.set("Data2DPosy", pmin[1]);
    let pref = match child(defn, "pointref") {
        Some(n) => ctx.xyz(n)?,
        None => pmin,
    };
    for (k, c) in ["x", "y", "z"].iter().enumerate() {
        ctx.vars.set(&super::expr::lattice_ref_var(c), pref[k]);
    }
    Ok(Definition {
        dp,
        pmin,
        pmax,
        pref,
    })
}

/// What `<definition>` gives: the spacing, the case limits and the lattice's reference.
pub(super) struct Definition {
    dp: f64,
    pmin: [f64; 3],
    pmax: [f64; 3],
    pref: [f64; 3],
}

pub fn load_def(
    path: &Path,
    dp_override: Option<f64>,
    purpose: Purpose,
) -> Result<(Case, DefSource)> {
    let doc = XmlDoc::load(path)?;
    let xml = doc.parse()?;
    let root = xml.root_element();
    let mut ctx = Ctx {
        path,
        doc: &xml,
        vars: Default::default(),
    };
    let casedef = child(root, "casedef").ok_or_else(|| ctx.err(root, "missing <casedef>"))?;
    let cdef =
        child(casedef, "constantsdef").ok_or_else(|| ctx.err(casedef, "missing <constantsdef>"))?;
    let geometry =
        child(casedef, "geometry").ok_or_else(|| ctx.err(casedef, "missing <geometry>"))?;
    let defn =
        child(geometry, "definition").ok_or_else(|| ctx.err(geometry, "missing <definition>"))?;
    // GenCase's predefined variables (Dp, PosMin_x, ...) exist before the case's own
    // (`newvarcte`, `newvar`, `setvar`), which may use them; a definition whose dp or limits
    // use the case's variables has them collected first.
    // `predefined` are the variables the geometry's commands start from.
    let (uservars, predefined);
    let Definition {
        dp,
        pmin,
        pmax,
        pref,
    } = match definition(&mut ctx, defn, dp_override) {
        Ok(d) => {
            predefined = ctx.vars.clone();
            uservars = collect_vars(&mut ctx, casedef)?;
            d
        }
        Err(_) => {
            uservars = collect_vars(&mut ctx, casedef)?;
            let d = definition(&mut ctx, defn, dp_override)?;
            predefined = ctx.vars.clone();
            d
        }
    };
    let data2d = pmin[1] == pmax[1];
    let posy = pmin[1];

    // Moving bodies: <motion> programs (ref = mkbound) and wave paddles.
    let dir = path.parent().unwrap_or(Path::new("."));
    let execution = child(root, "execution");
    let (objects, passed) = match (purpose, child(casedef, "motion")) {
        (_, None) => (Vec::new(), Vec::new()),
        (Purpose::Run, Some(m)) => (
            crate::motion::program::read_motion(&ctx, m, dir)?,
            Vec::new(),
        ),
        (Purpose::GenCase, Some(m)) => (Vec::new(), super::special::pass_motion(&ctx, m)?),
    };
    let mut moving: Vec<u32> = objects
        .iter()
        .map(|o| o.reference)
        .chain(passed.iter().map(|p| p.reference))
        .collect();
    moving.extend(super::special::paddle_mkbounds(&ctx, execution)?);
    // Boundary normals: read (and checked) whatever the purpose; only GenCase computes them
    // (a run with DBC, sphyrna's boundary, does not use them).
    let normals = child(casedef, "normals")
        .map(|n| NormalsDef::read(&ctx, n))
        .transpose()?;
    let floating_defs = match child(casedef, "floatings") {
        Some(f) if elements(f).next().is_some() => match purpose {
            Purpose::Run => return Err(ctx.err(f, "floating bodies are not supported")),
            Purpose::GenCase => super::floating::read(&ctx, f)?,
        },
        _ => Vec::new(),
    };
    let floating: Vec<u32> = floating_defs
        .iter()
        .flat_map(|d| d.mkbounds.iter().copied())
        .collect();
    if let Some(m) = floating.iter().find(|m| moving.contains(m)) {
        return Err(Error::case(
            path,
            format!("mkbound {m} is both moving (<motion>) and floating (<floatings>)"),
        ));
    }

    // mk numbering (formats.md §4.4).
    let (mut fluidcount, mut _boundcount) = (9u32, 240u32);
    if let Some(m) = child(casedef, "mkconfig") {
        fluidcount = ctx.num_or(m, "fluidcount", 9.0)? as u32;
        _boundcount = ctx.num_or(m, "boundcount", 240.0)? as u32;
    }
    let mkfluidfirst = 1;
    let mkboundfirst = fluidcount + 1;

    let rhop0 = required(&ctx, cdef, "rhop0")?;
    let mut lat = Lattice::new(dp, pref, pmin, pmax, data2d).map_err(|e| ctx.err(defn, e))?;
    let g = generate(
        &ctx,
        predefined,
        geometry,
        &mut lat,
        posy,
        mkboundfirst,
        mkfluidfirst,
        rhop0 as f32,
        &moving,
        &floating,
    )?;
    let mut particles = g.particles;
    let mut blocks = g.blocks;
    let shapes = g.shapes;
    let free = g.free;
    // Floating bodies from their nodes (before a lattice of two particles a node splits them:
    // GenCase's inertia of 11_Floating is its nodes').
    let cell = dp.powi(if data2d { 2 } else { 3 });
    let floatings = super::floating::bodies(&floating_defs, &blocks, &particles, cell, rhop0);
    let pairs = lattice_kinds(&ctx, cdef)?;
    if pairs != [false; 2] && !free.is_empty() {
        return Err(ctx.err(
            cdef,
            "<lattice> of two particles a node with free particles (setfrdrawmode) is not supported",
        ));
    }
    split_nodes(&mut particles, &mut blocks, pairs, dp, data2d);
    // GenCase builds a case of boundaries alone (14_DEM's bowling: floating bodies only);
    // the solver needs fluid.
    let no_fluid = !blocks.iter().any(|b| b.kind == BlockKind::Fluid);
    if no_fluid && purpose == Purpose::Run {
        return Err(ctx.err(geometry, "the geometry produces no fluid particles"));
    }

    // Constants (formats.md §4.6).
    let gn = child(cdef, "gravity").ok_or_else(|| ctx.err(cdef, "missing <gravity>"))?;
    let gravity = ctx.xyz(gn)?;
    let gmag = (gravity[0].powi(2) + gravity[1].powi(2) + gravity[2].powi(2)).sqrt();
    let gamma = required(&ctx, cdef, "gamma")?;
    let cfl = required(&ctx, cdef, "cflnumber")?;
    let coefsound = required(&ctx, cdef, "coefsound")?;
    let fluid_z: Vec<f64> = fluid_range(&blocks).map(|i| particles.pos[i][2]).collect();
    let zmin = fluid_z.iter().copied().fold(f64::INFINITY, f64::min);
    let zmax = fluid_z.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let hswl = match child(cdef, "hswl") {
        Some(n) if ctx.bool_attr(n, "auto")? != Some(true) => ctx.num(n, "value")?,
        Some(n) if no_fluid => {
            return Err(ctx.err(
                n,
                "hswl auto: the geometry produces no fluid particles to take the depth from",
            ));
        }
        Some(_) => zmax - zmin,
        None => return Err(ctx.err(cdef, "missing required element <hswl>")),
    };
    let speedsystem = value_or_auto(&ctx, cdef, "speedsystem")?.unwrap_or((gmag * hswl).sqrt());
    let speedsound = value_or_auto(&ctx, cdef, "speedsound")?
        .unwrap_or((coefsound * speedsystem).max(10.0 * (gmag * hswl).sqrt()));
    let d = if data2d { 2.0 } else { 3.0 };
    let coefh = child(cdef, "coefh")
        .map(|n| ctx.num(n, "value"))
        .transpose()?;
    let hdp = child(cdef, "hdp")
        .map(|n| ctx.num(n, "value"))
        .transpose()?;
    let h_formula = match (coefh, hdp) {
        (Some(_), Some(_)) => {
            return Err(ctx.err(cdef, "<coefh> and <hdp> are both defined; give one"));
        }
        (Some(c), None) => c * (d * dp * dp).sqrt(),
        (None, Some(k)) => k * dp,
        (None, None) => 0.866025 * (d * dp * dp).sqrt(),
    };
    let h = value_or_auto(&ctx, cdef, "h")?.unwrap_or(h_formula);
    let b = value_or_auto(&ctx, cdef, "b")?.unwrap_or(speedsound * speedsound * rhop0 / gamma);
    // A node that holds two particles gives each half its mass.
    let mass = rhop0 * dp.powi(if data2d { 2 } else { 3 });
    let per = |two: bool| if two { mass / 2.0 } else { mass };
    let mass_bound = value_or_auto(&ctx, cdef, "massbound")?.unwrap_or(per(pairs[0]));
    let mass_fluid = value_or_auto(&ctx, cdef, "massfluid")?.unwrap_or(per(pairs[1]));
    let constants = Constants {
        data2d,
        data2d_posy: posy,
        gravity,
        cfl,
        gamma,
        rhop0,
        dp,
        h,
        b,
        mass_bound,
        mass_fluid,
    };
    let rg = match child(cdef, "rhopgradient") {
        Some(n) => ctx.num(n, "value")? as i32,
        None => 2,
    };
    let none: Vec<Option<String>> = vec![None; blocks.len()];
    // GenCase passes materials (DEM) on in the definition's text; they set no density.
    let materials = super::phases::properties(root).is_some_and(super::phases::materials_only);
    let phases = if purpose == Purpose::GenCase && materials {
        None
    } else {
        super::phases::read(&ctx, root, &blocks, &none)?
    };
    hydrostatic_density(
        &mut particles,
        &blocks,
        &constants,
        phases.as_ref(),
        rg,
        zmax,
        gmag,
    );
    if let Some(init) = child(casedef, "initials") {
        initial_velocities(&ctx, init, &blocks, &mut particles)?;
    }

    let params_node = execution.and_then(|e| child(e, "parameters"));
    let domain = DomainDef::read(&ctx, params_node)?;
    let (params, ignored, special) = match purpose {
        Purpose::Run => {
            let (params, ignored) = Params::read(&ctx, params_node)?;
            let special = super::special::read(
                &ctx,
                execution,
                &super::special::GaugeContext {
                    time_out: params.time_out,
                    dp,
                    h,
                    data2d,
                    gravity: gmag,
                },
                dir,
            )?;
            (params, ignored, special)
        }
        Purpose::GenCase => (Params::default(), Vec::new(), Default::default()),
    };
    // Programs are keyed by mkbound here; the bodies by moving-block index.
    let moving_blocks: Vec<u32> = blocks
        .iter()
        .filter(|b| b.kind == BlockKind::Moving)
        .map(|b| b.mktype)
        .collect();
    let no_block = |r: u32| {
        Error::case(
            path,
            format!("<objreal ref=\"{r}\">: no boundary particles have mkbound {r}"),
        )
    };
    let (motion, motion_xml, motion_files) = match purpose {
        Purpose::Run => {
            let (keyed, motion_xml, unplaced) =
                super::special::place_motion(&moving_blocks, objects);
            if let Some(&r) = unplaced.first() {
                return Err(no_block(r));
            }
            let motion = super::special::bodies(path, &blocks, keyed, &special.pistons)?;
            let files = motion
                .iter()
                .filter_map(|b| match &b.law {
                    crate::motion::Law::Program(p) => Some(p.files()),
                    _ => None,
                })
                .flatten()
                .map(|f| (f.name.clone(), f.path.clone()))
                .collect();
            (motion, motion_xml, files)
        }
        Purpose::GenCase => {
            let mut xml = vec![String::new(); moving_blocks.len()];
            let mut files = Vec::new();
            for p in passed {
                let k = moving_blocks
                    .iter()
                    .position(|&m| m == p.reference)
                    .ok_or_else(|| no_block(p.reference))?;
                xml[k] = p.xml;
                files.extend(p.files.into_iter().map(|n| (n.clone(), dir.join(n))));
            }
            (Vec::new(), xml, files)
        }
    };
    super::special::check_force_targets(path, &blocks, &special)?;
    let name = path
        .file_name()
        .and_then(|f| f.to_str())
        .unwrap_or("Case")
        .trim_end_matches(".xml")
        .trim_end_matches("_Def")
        .to_string();
    let text = doc.source.clone();
    Ok((
        Case {
            name,
            source: path.to_path_buf(),
            constants,
            params,
            blocks,
            mkboundfirst,
            mkfluidfirst,
            particles,
            domain,
            ignored,
            phases,
            motion,
            motion_xml,
            special,
            bound_normals: None,
        },
        DefSource {
            text,
            shapes,
            motion_files,
            normals,
            uservars,
            floatings,
            free,
        },
    ))
}

/// `<lattice bound="1|2" fluid="1|2">` of `<constantsdef>`: whether the boundary and the
/// fluid nodes each hold two particles (lattice 2) instead of one (1, the default).
fn lattice_kinds(ctx: &Ctx, cdef: Node) -> Result<[bool; 2]> {
    let Some(l) = child(cdef, "lattice") else {
        return Ok([false; 2]);
    };
    let kind = |attr: &str| -> Result<bool> {
        match ctx.num_or(l, attr, 1.0)? {
            1.0 => Ok(false),
            2.0 => Ok(true),
            v => Err(ctx.err(
                l,
                format!("lattice {attr}=\"{v}\": 1 (cubic) or 2 (two particles a node)"),
            )),
        }
    };
    Ok([kind("bound")?, kind("fluid")?])
}

/// GenCase's lattice 2: each node of the kinds `pairs` selects (boundary, fluid) becomes two
/// particles, dp/4 down and dp/4 up along every axis of the case (x and z in 2-D), one after
/// the other (11_Floating: the particle limits -0.025 to 16.025 m on dp 0.1, twice the
/// boundary particles).
fn split_nodes(
    p: &mut Particles,
    blocks: &mut [super::MkBlock],
    pairs: [bool; 2],
    dp: f64,
    data2d: bool,
) {
    if pairs == [false; 2] {
        return;
    }
    let d = [dp / 4.0, if data2d { 0.0 } else { dp / 4.0 }, dp / 4.0];
    let mut out = Particles::default();
    let mut begin = 0u32;
    for b in blocks.iter_mut() {
        let two = pairs[usize::from(b.kind == BlockKind::Fluid)];
        for i in b.begin as usize..(b.begin + b.count) as usize {
            let offsets: &[f64] = if two { &[-1.0, 1.0] } else { &[0.0] };
            for s in offsets {
                out.idp.push(out.idp.len() as u32);
                out.pos
                    .push(std::array::from_fn(|k| p.pos[i][k] + s * d[k]));
                out.vel.push(p.vel[i]);
                out.rho.push(p.rho[i]);
            }
        }
        b.begin = begin;
        if two {
            b.count *= 2;
        }
        begin += b.count;
    }
    *p = out;
}

fn fluid_range(blocks: &[super::MkBlock]) -> impl Iterator<Item = usize> + '_ {
    blocks
        .iter()
        .filter(|b| b.kind == BlockKind::Fluid)
        .flat_map(|b| b.begin as usize..(b.begin + b.count) as usize)
}

/// `<initials>`: `<velocity mkfluid="k" x y z>` gives the fluid particles of mkfluid k that
/// velocity (written into `Name.bi4`, as GenCase does). The other initial conditions of
/// GenCase (`velwave`, `moverandom`, ...) are refused by name.
fn initial_velocities(
    ctx: &Ctx,
    init: Node,
    blocks: &[super::MkBlock],
    p: &mut Particles,
) -> Result<()> {
    for n in elements(init) {
        match n.tag_name().name() {
            "velocity" => {
                let mk = ctx.num(n, "mkfluid")?;
                let v = ctx.xyz(n)?;
                let mut found = false;
                for b in blocks
                    .iter()
                    .filter(|b| b.kind == BlockKind::Fluid && b.mktype as f64 == mk)
                {
                    found = true;
                    for i in b.begin as usize..(b.begin + b.count) as usize {
                        p.vel[i] = v.map(|c| c as f32);
                    }
                }
                if !found {
                    return Err(ctx.err(n, format!("no fluid particles have mkfluid {mk}")));
                }
            }
            other => {
                return Err(ctx.err(
                    n,
                    format!("initial condition <{other}> is not supported by sphyrna's GenCase (<velocity> is)"),
                ));
            }
        }
    }
    Ok(())
}

/// Initial fluid density (`rhopgradient`, formats.md §4.6): 1 = rho0; 2 = hydrostatic per
/// fluid column, z_surf the highest particle of the column; 3 = hydrostatic from the highest
/// fluid particle. rho(z) = rho0 (1 + rho0 |g| (z_surf - z) / B)^(1/gamma). In a multiphase
/// case each phase uses its own rho0, B and gamma; with 2 the phases of a column are layered
/// ([`layered_columns`]), with 3 each phase starts from its own highest particle.
fn hydrostatic_density(
    p: &mut Particles,
    blocks: &[super::MkBlock],
    c: &Constants,
    phases: Option<&super::phases::PhaseTable>,
    mode: i32,
    zmax: f64,
    gmag: f64,
) {
    let table = phases.filter(|t| t.is_multiphase(blocks));
    let phase = table.map(|t| t.particle_phase(blocks, p.len()));
    let ph = |i: usize| phase.as_ref().map_or(0, |v| v[i]);
    // Boundary particles start at their own phase's rho0.
    if let Some(t) = table {
        for b in blocks.iter().filter(|b| b.kind.is_bound()) {
            for i in b.begin as usize..(b.begin + b.count) as usize {
                p.rho[i] = t.phases[ph(i) as usize].rho0 as f32;
            }
        }
    }
    if mode == 1 {
        if let Some(t) = table {
            for i in fluid_range(blocks) {
                p.rho[i] = t.phases[ph(i) as usize].rho0 as f32;
            }
        }
        return;
    }
    if let (2, Some(t)) = (mode, table) {
        layered_columns(p, blocks, c.dp, gmag, &t.phases, ph);
        return;
    }
    let key = |i: usize, q: &[f64; 3]| {
        (
            (q[0] / c.dp).round() as i64,
            (q[1] / c.dp).round() as i64,
            ph(i),
        )
    };
    let mut top: HashMap<(i64, i64, u8), f64> = HashMap::new();
    let mut top_phase = [f64::NEG_INFINITY; super::phases::MAX_PHASES];
    for i in fluid_range(blocks) {
        let e = top.entry(key(i, &p.pos[i])).or_insert(f64::NEG_INFINITY);
        *e = e.max(p.pos[i][2]);
        let t = &mut top_phase[ph(i) as usize];
        *t = t.max(p.pos[i][2]);
    }
    for i in fluid_range(blocks) {
        let zs = match (mode, table) {
            (2, _) => top[&key(i, &p.pos[i])],
            (_, Some(_)) => top_phase[ph(i) as usize],
            _ => zmax,
        };
        let (rho0, b, gamma) = match table {
            Some(t) => {
                let f = &t.phases[ph(i) as usize];
                (f.rho0, f.b(), f.gamma)
            }
            None => (c.rhop0, c.b, c.gamma),
        };
        let depth = zs - p.pos[i][2];
        p.rho[i] = (rho0 * (1.0 + rho0 * gmag * depth / b).powf(1.0 / gamma)) as f32;
    }
}

/// Hydrostatic start of a multiphase case (`rhopgradient` 2): in each fluid column the
/// pressure grows downwards from 0 at the column's highest particle, and every phase carries
/// the weight of the phases above it. Within a run of one phase from z_top (pressure p_top)
/// p(z) = p_top + rho0_k |g| (z_top - z); across a change of phase between neighbours i, j the
/// step is |g| (rho0_i + rho0_j) / 2 (z_i - z_j). The density follows from the phase's Tait EOS,
/// rho = rho0_k (1 + p / B_k)^(1/gamma_k). A column of one phase gets exactly the
/// single-phase profile; a heavy fluid over a light one (Rayleigh-Taylor) starts with a
/// continuous pressure instead of a jump of rho_heavy |g| depth at the interface.
fn layered_columns(
    p: &mut Particles,
    blocks: &[super::MkBlock],
    dp: f64,
    gmag: f64,
    phases: &[super::phases::Phase],
    phase_of: impl Fn(usize) -> u8,
) {
    let mut columns: HashMap<(i64, i64), Vec<usize>> = HashMap::new();
    for i in fluid_range(blocks) {
        let q = &p.pos[i];
        columns
            .entry(((q[0] / dp).round() as i64, (q[1] / dp).round() as i64))
            .or_default()
            .push(i);
    }
    for col in columns.values_mut() {
        col.sort_by(|&a, &b| p.pos[b][2].total_cmp(&p.pos[a][2]));
        let (mut p_top, mut z_top) = (0.0, p.pos[col[0]][2]);
        let mut prev = col[0];
        for &i in col.iter() {
            let (f, fp) = (
                &phases[phase_of(i) as usize],
                &phases[phase_of(prev) as usize],
            );
            if phase_of(i) != phase_of(prev) {
                let (zi, zp) = (p.pos[i][2], p.pos[prev][2]);
                p_top +=
                    fp.rho0 * gmag * (z_top - zp) + 0.5 * gmag * (f.rho0 + fp.rho0) * (zp - zi);
                z_top = zi;
            }
            let press = p_top + f.rho0 * gmag * (z_top - p.pos[i][2]);
            p.rho[i] = (f.rho0 * (1.0 + press / f.b()).powf(1.0 / f.gamma)) as f32;
            prev = i;
        }
    }
}

/// Writes GenCase's output `base.xml` + `base.bi4` for a definition (formats.md §2.3, §4.3).
pub fn write_gencase(case: &Case, src: &DefSource, base: &Path) -> Result<GenCaseFiles> {
    if let Some(dir) = base.parent()
        && !dir.as_os_str().is_empty()
    {
        std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    }
    let xml_path = base.with_extension("xml");
    let shape_files = super::shapes::write_shape_files(
        &src.shapes,
        base,
        case.constants.dp,
        case.mkboundfirst,
        case.mkfluidfirst,
    )?;
    let generated =
        super::gencase_out::generated_sections(case, &shape_files, &src.uservars, &src.floatings);
    let text = &src.text;
    let out = if let Some(pos) = text.rfind("</execution>") {
        format!("{}{}{}", &text[..pos], generated, &text[pos..])
    } else if let Some(pos) = text.rfind("</case>") {
        format!(
            "{}<execution>\n{}</execution>\n{}",
            &text[..pos],
            generated,
            &text[pos..]
        )
    } else {
        return Err(Error::case(&case.source, "no </case> element"));
    };
    crate::output::bi4::write_atomic(&xml_path, out.as_bytes())?;
    // Motion files go next to Name.xml, where the case refers to them.
    let dir = xml_path.parent().unwrap_or(Path::new("."));
    for (name, path) in &src.motion_files {
        let dst = dir.join(name);
        if dst.canonicalize().ok() != path.canonicalize().ok() {
            if let Some(d) = dst.parent() {
                std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))?;
            }
            std::fs::copy(path, &dst).map_err(|e| Error::io(path, e))?;
        }
    }
    // The normals read the shape file they name, written above.
    let normals = src
        .normals
        .as_ref()
        .map(|nd| super::normals::gencase_normals(case, nd, base))
        .transpose()?;
    let bi4 = crate::output::part::case_bi4(case, normals.as_ref().map(|n| n.normals.as_slice()));
    crate::output::bi4::write_atomic(&base.with_extension("bi4"), &bi4)?;
    Ok(GenCaseFiles {
        shape_files,
        normals,
    })
}
