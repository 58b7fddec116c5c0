//! Phases of a multiphase case, declared as DualSPHysics's LiquidGas cases do it (Mokos et al.
//! 2015; numerics.md C3): `<properties>` holds one `<property name="…">` per phase with
//! `rhop0`, `gamma`, `cs0`, `visco`, `phasetype` (0 liquid, 1 gas) and `surfcoef` (sigma),
//! and `<link mkfluid="…" property="…"/>` / `<link mkbound="…" property="…"/>` elements (in
//! `<links>` or directly in `<properties>`) bind mk numbers to phases. mk lists take
//! DualSPHysics's range syntax: `0`, `0,2`, `1-3`.
//!
//! GenCase output carries the same `<properties>` (copied with the definition) and may
//! instead name the property on each particle block (`<fluid … property="air"/>`).
//!
//! The two-phase model is switched on when fluid blocks are linked to two or more phases.
//! Boundary blocks without a link take the densest phase (LiquidGas links boundaries to
//! the heavier fluid).

use super::xml::{Ctx, Node, child, elements};
use super::{BlockKind, MkBlock};
use crate::error::Result;

/// Largest number of phases (the constant table on the GPU has this many slots).
pub const MAX_PHASES: usize = crate::shared::MAX_PHASES as usize;

#[derive(Debug, Clone, PartialEq)]
pub struct Phase {
    pub name: String,
    /// Reference density rho0_k [kg/m^3].
    pub rho0: f64,
    /// Polytropic index of the Tait EOS (7 liquid, 1.4 gas).
    pub gamma: f64,
    /// Reference speed of sound c0_k [m/s]; B_k = c0_k^2 rho0_k / gamma_k.
    pub cs0: f64,
    /// `visco`: alpha (artificial viscosity) or the kinematic viscosity nu_k [m^2/s]
    /// (laminar), as `Visco` is for a single-phase case. `None`: the case's `Visco`.
    pub visco: Option<f64>,
    /// `phasetype` 1.
    pub gas: bool,
    /// Surface-tension coefficient sigma [N/m] (`surfcoef`).
    pub surfcoef: f64,
}

impl Phase {
    pub fn b(&self) -> f64 {
        self.cs0 * self.cs0 * self.rho0 / self.gamma
    }
}

/// The phases of a case and the phase of each mk block.
#[derive(Debug, Clone, PartialEq)]
pub struct PhaseTable {
    pub phases: Vec<Phase>,
    /// Phase index of each block of `Case::blocks`.
    pub block_phase: Vec<u8>,
}

impl PhaseTable {
    /// The two-phase model runs when fluid blocks belong to two or more phases.
    pub fn is_multiphase(&self, blocks: &[MkBlock]) -> bool {
        let mut seen = [false; MAX_PHASES];
        for (b, &ph) in blocks.iter().zip(&self.block_phase) {
            if b.kind == BlockKind::Fluid {
                seen[ph as usize] = true;
            }
        }
        seen.iter().filter(|&&s| s).count() >= 2
    }

    /// Phase of each particle, in id order.
    pub fn particle_phase(&self, blocks: &[MkBlock], np: usize) -> Vec<u8> {
        let mut v = vec![0u8; np];
        for (b, &ph) in blocks.iter().zip(&self.block_phase) {
            v[b.begin as usize..(b.begin + b.count) as usize].fill(ph);
        }
        v
    }

    /// Largest sigma of any phase: the coefficient of the air-water interface.
    pub fn sigma(&self) -> f64 {
        self.phases.iter().map(|p| p.surfcoef).fold(0.0, f64::max)
    }

    /// Index of the densest phase.
    pub fn densest(&self) -> usize {
        (0..self.phases.len())
            .max_by(|&a, &b| self.phases[a].rho0.total_cmp(&self.phases[b].rho0))
            .unwrap_or(0)
    }
}

/// Parses an mk list such as `0`, `0,2` or `1-3`.
fn mk_list(ctx: &Ctx, n: Node, s: &str) -> Result<Vec<u32>> {
    super::xml::parse_mk_list(s).ok_or_else(|| ctx.err(n, format!("bad mk list '{s}'")))
}

fn read_phase(ctx: &Ctx, n: Node) -> Result<Phase> {
    let name = n
        .attribute("name")
        .ok_or_else(|| ctx.err(n, "<property> without 'name'"))?
        .to_string();
    let val = |tag: &str| -> Result<Option<f64>> {
        match child(n, tag) {
            Some(c) => Ok(Some(ctx.num(c, "value")?)),
            None => Ok(None),
        }
    };
    let need = |tag: &str| -> Result<f64> {
        val(tag)?.ok_or_else(|| ctx.err(n, format!("property '{name}' has no <{tag}>")))
    };
    let rho0 = need("rhop0")?;
    let gamma = need("gamma")?;
    let cs0 = need("cs0")?;
    let phasetype = val("phasetype")?.unwrap_or(0.0);
    if phasetype != 0.0 && phasetype != 1.0 {
        return Err(ctx.err(n, format!("property '{name}': phasetype must be 0 or 1")));
    }
    if rho0 <= 0.0 || gamma <= 0.0 || cs0 <= 0.0 {
        return Err(ctx.err(
            n,
            format!("property '{name}': rhop0, gamma and cs0 must be positive"),
        ));
    }
    Ok(Phase {
        name,
        rho0,
        gamma,
        cs0,
        visco: val("visco")?,
        gas: phasetype == 1.0,
        surfcoef: val("surfcoef")?.unwrap_or(0.0),
    })
}

/// Finds `<properties>` under `casedef` or `execution` of `root`, and binds each block to a
/// phase. `block_props` holds, per block, a property name given on the block itself (GenCase
/// output). `None` when the case declares no properties.
/// The `<properties>` of a case (in `<casedef>` or `<execution>`).
pub fn properties<'a, 'i>(root: Node<'a, 'i>) -> Option<Node<'a, 'i>> {
    ["casedef", "execution"]
        .iter()
        .filter_map(|s| child(root, s))
        .find_map(|s| child(s, "properties"))
}

/// Whether `<properties>` holds materials only (DualSPHysics's DEM properties: Young's
/// modulus, restitution, ..., from a `<propertyfile>`), no phase: none defines `<rhop0>`.
pub fn materials_only(props: Node) -> bool {
    !elements(props)
        .filter(|n| n.tag_name().name() == "property")
        .any(|n| child(n, "rhop0").is_some())
}

pub fn read(
    ctx: &Ctx,
    root: Node,
    blocks: &[MkBlock],
    block_props: &[Option<String>],
) -> Result<Option<PhaseTable>> {
    let Some(props) = properties(root) else {
        if let Some(p) = block_props.iter().flatten().next() {
            return Err(crate::error::Error::case(
                ctx.path,
                format!("a particle block names property '{p}' but there is no <properties>"),
            ));
        }
        return Ok(None);
    };
    if materials_only(props) {
        return Err(ctx.err(
            props,
            "<properties> of materials (no <rhop0>: DEM collision properties) are not supported by sphyrna's solver",
        ));
    }
    let mut phases = Vec::new();
    for n in elements(props).filter(|n| n.tag_name().name() == "property") {
        let ph = read_phase(ctx, n)?;
        if phases.iter().any(|p: &Phase| p.name == ph.name) {
            return Err(ctx.err(n, format!("property '{}' is defined twice", ph.name)));
        }
        phases.push(ph);
    }
    if phases.is_empty() {
        return Err(ctx.err(props, "<properties> defines no <property>"));
    }
    if phases.len() > MAX_PHASES {
        return Err(ctx.err(
            props,
            format!("at most {MAX_PHASES} properties are supported"),
        ));
    }
    let index = |n: Node, name: &str| -> Result<u8> {
        phases
            .iter()
            .position(|p| p.name == name)
            .map(|i| i as u8)
            .ok_or_else(|| ctx.err(n, format!("unknown property '{name}'")))
    };
    let mut block_phase: Vec<Option<u8>> = vec![None; blocks.len()];
    let links = child(props, "links").unwrap_or(props);
    for l in elements(links).filter(|n| n.tag_name().name() == "link") {
        let name = l
            .attribute("property")
            .ok_or_else(|| ctx.err(l, "<link> without 'property'"))?;
        let ph = index(l, name.trim())?;
        for (attr, fluid) in [("mkfluid", true), ("mkbound", false)] {
            if let Some(s) = l.attribute(attr) {
                for mk in mk_list(ctx, l, s)? {
                    for (k, b) in blocks.iter().enumerate() {
                        if (b.kind == BlockKind::Fluid) == fluid && b.mktype == mk {
                            block_phase[k] = Some(ph);
                        }
                    }
                }
            }
        }
    }
    for (k, name) in block_props.iter().enumerate() {
        if let Some(name) = name {
            block_phase[k] = Some(index(props, name)?);
        }
    }
    let densest = (0..phases.len())
        .max_by(|&a, &b| phases[a].rho0.total_cmp(&phases[b].rho0))
        .unwrap_or(0) as u8;
    let mut out = Vec::with_capacity(blocks.len());
    for (b, ph) in blocks.iter().zip(block_phase) {
        match (ph, b.kind) {
            (Some(p), _) => out.push(p),
            (None, BlockKind::Fluid) => {
                return Err(ctx.err(
                    props,
                    format!("fluid mkfluid={} is linked to no property", b.mktype),
                ));
            }
            (None, _) => out.push(densest),
        }
    }
    Ok(Some(PhaseTable {
        phases,
        block_phase: out,
    }))
}
