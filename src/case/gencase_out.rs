//! GenCase output: `Name.xml` (with the generated `<particles>` and `<constants>` of
//! formats.md §4.3) and `Name.bi4` (§2.3).

use super::domain::DomainDef;
use super::floating::FloatingBody;
use super::shapes::{ShapeFile, ranges};
use super::xml::{Ctx, XmlDoc, child, elements};
use super::{BlockKind, Case, Constants, MkBlock, Params, Particles};
use crate::error::{Error, Result};
use crate::output::bi4::{Array, decode_file};
use std::path::Path;

/// The `<particles>`, `<constants>`, `<uservars>`, `<motion>` and `<vtkout>` sections GenCase
/// adds.
pub fn generated_sections(
    c: &Case,
    shape_files: &[ShapeFile],
    uservars: &[(String, f64)],
    floatings: &[FloatingBody],
) -> String {
    let k = &c.constants;
    let nb = c.nbound();
    let nbf = c.count(BlockKind::Fixed);
    let mut s = format!(
        "        <particles np=\"{}\" nb=\"{}\" nbf=\"{}\" mkboundfirst=\"{}\" mkfluidfirst=\"{}\">\n",
        c.np(),
        nb,
        nbf,
        c.mkboundfirst,
        c.mkfluidfirst
    );
    let mut nmoving = 0;
    for b in &c.blocks {
        let refmotion = if b.kind == BlockKind::Moving {
            nmoving += 1;
            format!(" refmotion=\"{}\"", nmoving - 1)
        } else {
            String::new()
        };
        let (tag, mkattr) = match b.kind {
            BlockKind::Fixed => ("fixed", "mkbound"),
            BlockKind::Moving => ("moving", "mkbound"),
            BlockKind::Floating => ("floating", "mkbound"),
            BlockKind::Fluid => ("fluid", "mkfluid"),
        };
        let head = format!(
            "            <{tag} {mkattr}=\"{}\" mk=\"{}\" begin=\"{}\" count=\"{}\"{refmotion}",
            b.mktype, b.mk, b.begin, b.count
        );
        match floatings.iter().find(|f| c.blocks.get(f.block) == Some(b)) {
            Some(f) => {
                let prop = f
                    .property
                    .as_ref()
                    .map(|p| format!(" property=\"{p}\""))
                    .unwrap_or_default();
                s += &format!("{head}{prop}>\n");
                s += &super::floating::block_xml(f, "                ");
                s += &format!("            </{tag}>\n");
            }
            None => s += &format!("{head} />\n"),
        }
    }
    s += "        </particles>\n        <constants>\n";
    s += &format!(
        "            <data2d value=\"{}\" />\n            <data2dposy value=\"{}\" />\n",
        k.data2d, k.data2d_posy
    );
    s += &format!(
        "            <gravity x=\"{}\" y=\"{}\" z=\"{}\" />\n",
        k.gravity[0], k.gravity[1], k.gravity[2]
    );
    for (tag, v) in [
        ("cflnumber", k.cfl),
        ("gamma", k.gamma),
        ("rhop0", k.rhop0),
        ("dp", k.dp),
        ("h", k.h),
        ("b", k.b),
        ("massbound", k.mass_bound),
        ("massfluid", k.mass_fluid),
    ] {
        s += &format!("            <{tag} value=\"{v:.12}\" />\n");
    }
    s += "        </constants>\n";
    if !uservars.is_empty() {
        s += "        <uservars>\n";
        for (name, v) in uservars {
            s += &format!("            <varnum name=\"{name}\" value=\"{v}\" />\n");
        }
        s += "        </uservars>\n";
    }
    let moving: Vec<&MkBlock> = c
        .blocks
        .iter()
        .filter(|b| b.kind == BlockKind::Moving)
        .collect();
    if moving.is_empty() {
        s += "        <motion />\n";
    } else {
        // GenCase's form: objects numbered 0, 1, ... in moving-block order (formats.md §4.9).
        s += "        <motion>\n";
        for (k, body) in moving.iter().enumerate() {
            let inner = c.motion_xml.get(k).map(|x| x.trim()).unwrap_or("");
            let inner = if inner.is_empty() {
                "<begin mov=\"1\" start=\"0\" /><mvnull id=\"1\" />"
            } else {
                inner
            };
            s += &format!(
                "            <objreal ref=\"{k}\"><!-- mkbound {} -->\n                {inner}\n            </objreal>\n",
                body.mktype
            );
        }
        s += "        </motion>\n";
    }
    let head = format!(
        "        <vtkout mkboundfirst=\"{}\" mkfluidfirst=\"{}\"",
        c.mkboundfirst, c.mkfluidfirst
    );
    if shape_files.is_empty() {
        s += &format!("{head} />\n");
    } else {
        s += &format!("{head}>\n");
        for f in shape_files {
            s += &format!(
                "            <vtkfile name=\"{}\" mk=\"{}\" mkbound=\"{}\" />\n",
                f.name,
                ranges(&f.mk),
                ranges(&f.mkbound)
            );
        }
        s += "        </vtkout>\n";
    }
    s
}

/// Loads `base.xml` + `base.bi4` written by GenCase (DualSPHysics's or ours).
pub fn load_gencase(base: &Path) -> Result<Case> {
    let xml_path = base.with_extension("xml");
    let bi4_path = base.with_extension("bi4");
    let doc = XmlDoc::load(&xml_path)?;
    let xml = doc.parse()?;
    let root = xml.root_element();
    let mut ctx = Ctx {
        path: &xml_path,
        doc: &xml,
        vars: Default::default(),
    };
    // The definition's variables may use GenCase's predefined ones (`newvarcte Dpm="Dp/2"`,
    // `roundposx()`): those of its <definition> come first, with the spacing GenCase wrote
    // among the constants (that of a GenCase -dp).
    let dp = match child(root, "execution")
        .and_then(|e| child(e, "constants"))
        .and_then(|c| child(c, "dp"))
    {
        Some(n) => Some(ctx.num(n, "value")?),
        None => None,
    };
    let definition = child(root, "casedef")
        .and_then(|c| child(c, "geometry"))
        .and_then(|g| child(g, "definition"));
    match (definition, dp) {
        (Some(d), _) => {
            super::def::definition(&mut ctx, d, dp)?;
        }
        (None, Some(dp)) => ctx.vars.set("Dp", dp),
        (None, None) => {}
    }
    if let Some(cd) = child(root, "casedef") {
        super::xml::collect_vars(&mut ctx, cd)?;
    }
    let exe = child(root, "execution").ok_or_else(|| ctx.err(root, "missing <execution>"))?;
    // GenCase's `<uservars>` (the definition's `exportvar`s), for the execution section's
    // expressions.
    if let Some(uv) = child(exe, "uservars") {
        for v in elements(uv) {
            if v.tag_name().name() != "varnum" {
                return Err(ctx.err(
                    v,
                    format!(
                        "<{}> in <uservars>: only numeric user variables (<varnum>) are supported",
                        v.tag_name().name()
                    ),
                ));
            }
            let name = v
                .attribute("name")
                .ok_or_else(|| ctx.err(v, "missing attribute name"))?;
            let value = ctx.num(v, "value")?;
            ctx.vars.set(name, value);
        }
    }
    let cn = child(exe, "constants").ok_or_else(|| {
        ctx.err(
            exe,
            "missing <constants>: is this GenCase output (Name.xml), not a _Def.xml?",
        )
    })?;
    let val = |tag: &str| -> Result<f64> {
        let n = child(cn, tag).ok_or_else(|| ctx.err(cn, format!("missing <{tag}>")))?;
        ctx.num(n, "value")
    };
    let d2 = child(cn, "data2d").ok_or_else(|| ctx.err(cn, "missing <data2d>"))?;
    let data2d = ctx.bool_attr(d2, "value")?.unwrap_or(false);
    let gn = child(cn, "gravity").ok_or_else(|| ctx.err(cn, "missing <gravity>"))?;
    let constants = Constants {
        data2d,
        data2d_posy: if data2d { val("data2dposy")? } else { 0.0 },
        gravity: ctx.xyz(gn)?,
        cfl: val("cflnumber")?,
        gamma: val("gamma")?,
        rhop0: val("rhop0")?,
        dp: val("dp")?,
        h: val("h")?,
        b: val("b")?,
        mass_bound: val("massbound")?,
        mass_fluid: val("massfluid")?,
    };
    let pn = child(exe, "particles").ok_or_else(|| ctx.err(exe, "missing <particles>"))?;
    let mkboundfirst = ctx.num_or(pn, "mkboundfirst", 10.0)? as u32;
    let mkfluidfirst = ctx.num_or(pn, "mkfluidfirst", 1.0)? as u32;
    let mut blocks = Vec::new();
    let mut block_props = Vec::new();
    let mut refmotion = Vec::new();
    for n in elements(pn) {
        let kind = match n.tag_name().name() {
            "fixed" => BlockKind::Fixed,
            "moving" => BlockKind::Moving,
            "floating" => BlockKind::Floating,
            "fluid" => BlockKind::Fluid,
            _ => continue,
        };
        if kind == BlockKind::Floating {
            return Err(ctx.err(n, "floating blocks are not supported"));
        }
        if kind == BlockKind::Moving {
            refmotion.push(ctx.num(n, "refmotion")? as u32);
        }
        let mkattr = if kind == BlockKind::Fluid {
            "mkfluid"
        } else {
            "mkbound"
        };
        let b = MkBlock {
            kind,
            mktype: ctx.num(n, mkattr)? as u32,
            mk: ctx.num(n, "mk")? as u32,
            begin: ctx.num(n, "begin")? as u32,
            count: ctx.num(n, "count")? as u32,
        };
        if let Some(last) = blocks.last() {
            let l: &MkBlock = last;
            if b.begin != l.begin + l.count || b.kind < l.kind {
                return Err(ctx.err(
                    n,
                    "blocks must be contiguous and ordered fixed, moving, floating, fluid",
                ));
            }
        }
        blocks.push(b);
        block_props.push(n.attribute("property").map(|s| s.trim().to_string()));
    }
    let phases = super::phases::read(&ctx, root, &blocks, &block_props)?;
    let np = ctx.num(pn, "np")? as usize;
    let total: u32 = blocks.iter().map(|b| b.count).sum();
    if total as usize != np {
        return Err(ctx.err(pn, format!("np={np} but the blocks hold {total} particles")));
    }
    let params_node = child(exe, "parameters");
    let (params, ignored) = Params::read(&ctx, params_node)?;
    let domain = DomainDef::read(&ctx, params_node)?;
    let (particles, normals) = read_part_arrays_and_normals(&bi4_path, np)?;
    let particles = particles.into_id_order();
    // The execution section may use the definition's spacing in expressions.
    ctx.vars.set("Dp", constants.dp);
    let dir = xml_path.parent().unwrap_or(Path::new("."));
    let gmag = constants.gravity_magnitude();
    let special = super::special::read(
        &ctx,
        Some(exe),
        &super::special::GaugeContext {
            time_out: params.time_out,
            dp: constants.dp,
            h: constants.h,
            data2d: constants.data2d,
            gravity: gmag,
        },
        dir,
    )?;
    let objects = match child(exe, "motion") {
        Some(m) => crate::motion::program::read_motion(&ctx, m, dir)?,
        None => Vec::new(),
    };
    // Objects no moving block refers to move nothing (GenCase keeps them).
    let (keyed, motion_xml, _) = super::special::place_motion(&refmotion, objects);
    let motion = super::special::bodies(&xml_path, &blocks, keyed, &special.pistons)?;
    super::special::check_force_targets(&xml_path, &blocks, &special)?;
    let name = base
        .file_name()
        .and_then(|f| f.to_str())
        .unwrap_or("Case")
        .to_string();
    Ok(Case {
        name,
        source: xml_path.clone(),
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
        bound_normals: normals,
    })
}

/// Particle arrays of a `JPartDataBi4` file (Case.bi4 or Part_XXXX.bi4), returned in id order.
pub fn read_case_bi4(path: &Path, np_expected: usize) -> Result<Particles> {
    Ok(read_part_arrays(path, np_expected)?.into_id_order())
}

/// Particle arrays of a `JPartDataBi4` file in the file's own order (a Part file's is the
/// order its run held them in).
pub fn read_part_arrays(path: &Path, np_expected: usize) -> Result<Particles> {
    Ok(read_part_arrays_and_normals(path, np_expected)?.0)
}

/// [`read_part_arrays`] and GenCase's boundary normals (`BoundNor`, formats.md §2.3), by id:
/// the file's first entries are the boundary particles, as many as the array holds.
pub fn read_part_arrays_and_normals(
    path: &Path,
    np_expected: usize,
) -> Result<(Particles, Option<Vec<[f32; 3]>>)> {
    let items = decode_file(path, "JPartDataBi4")?;
    let root = &items[0];
    let part = root
        .items
        .iter()
        .find(|i| i.name.starts_with("PART_"))
        .ok_or_else(|| Error::bi4(path, "no PART_ item"))?;
    let npok = part.get_u32("Npok").map_err(|m| Error::bi4(path, m))? as usize;
    let bad = |m: &str| Error::bi4(path, m.to_string());
    let idp = match part.get_array("Idp") {
        Some(Array::Uint(v)) => v.clone(),
        Some(_) => {
            return Err(bad(
                "array 'Idp' is not of type uint (only Idp of 32 bits is valid)",
            ));
        }
        None => return Err(bad("missing array 'Idp'")),
    };
    let pos: Vec<[f64; 3]> = match (part.get_array("Pos"), part.get_array("Posd")) {
        (Some(Array::Float3(v)), _) => v.iter().map(|p| p.map(|c| c as f64)).collect(),
        (Some(_), _) => return Err(bad("array 'Pos' is not of type float3")),
        (None, Some(Array::Double3(v))) => v.clone(),
        (None, Some(_)) => return Err(bad("array 'Posd' is not of type double3")),
        (None, None) => return Err(bad("missing array 'Pos' or 'Posd'")),
    };
    let vel = match part.get_array("Vel") {
        Some(Array::Float3(v)) => v.clone(),
        Some(_) => return Err(bad("array 'Vel' is not of type float3")),
        None => return Err(bad("missing array 'Vel'")),
    };
    let rho = match part.get_array("Rhop") {
        Some(Array::Float(v)) => v.clone(),
        Some(_) => return Err(bad("array 'Rhop' is not of type float")),
        None => return Err(bad("missing array 'Rhop'")),
    };
    if [idp.len(), pos.len(), vel.len(), rho.len()]
        .iter()
        .any(|&n| n != npok)
    {
        return Err(bad("array lengths differ from Npok"));
    }
    if np_expected != usize::MAX && npok != np_expected {
        return Err(Error::bi4(
            path,
            format!("holds {npok} particles, the case XML says {np_expected}"),
        ));
    }
    let normals = match part.get_array("BoundNor") {
        None => None,
        Some(Array::Float3(v)) if v.len() > npok => {
            return Err(bad("array 'BoundNor' is longer than Npok"));
        }
        Some(Array::Float3(v)) => {
            let mut by_id = vec![[0.0f32; 3]; v.len()];
            for (k, n) in v.iter().enumerate() {
                match by_id.get_mut(idp[k] as usize) {
                    Some(slot) => *slot = *n,
                    None => {
                        return Err(bad(
                            "array 'BoundNor' covers a particle whose id is not a boundary's",
                        ));
                    }
                }
            }
            Some(by_id)
        }
        Some(_) => return Err(bad("array 'BoundNor' is not of type float3")),
    };
    Ok((Particles { idp, pos, vel, rho }, normals))
}
