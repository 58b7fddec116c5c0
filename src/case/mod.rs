//! Case input: the `_Def.xml` definition (with sphyrna's own GenCase), GenCase's
//! `Case.xml` + `Case.bi4`, and the solver-side description of a case.

pub mod def;
pub mod domain;
pub mod expr;
pub mod floating;
pub mod free_draw;
pub mod gencase;
pub mod gencase_out;
pub mod initialize;
pub mod normals;
pub mod params;
pub mod phases;
pub mod planar;
pub mod shapes;
pub mod special;
pub mod stl;
pub mod xml;

pub use params::Params;

use crate::error::{Error, Result};
use std::path::{Path, PathBuf};

/// Particle type of a block, in id order (formats.md §2.1).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum BlockKind {
    Fixed,
    Moving,
    Floating,
    Fluid,
}

impl BlockKind {
    pub fn name(self) -> &'static str {
        match self {
            BlockKind::Fixed => "Fixed",
            BlockKind::Moving => "Moving",
            BlockKind::Floating => "Floating",
            BlockKind::Fluid => "Fluid",
        }
    }
    pub fn is_bound(self) -> bool {
        self != BlockKind::Fluid
    }
}

/// One mk block: a contiguous id range of one particle type (formats.md §4.3).
#[derive(Debug, Clone, PartialEq)]
pub struct MkBlock {
    pub kind: BlockKind,
    /// mkbound or mkfluid number as written in `_Def.xml`.
    pub mktype: u32,
    /// Global mk = mktype + mkboundfirst / mkfluidfirst.
    pub mk: u32,
    pub begin: u32,
    pub count: u32,
}

/// The constants block (`<constants>` of GenCase output; formats.md §4.3, numerics.md A5).
#[derive(Debug, Clone, PartialEq)]
pub struct Constants {
    pub data2d: bool,
    pub data2d_posy: f64,
    pub gravity: [f64; 3],
    pub cfl: f64,
    pub gamma: f64,
    pub rhop0: f64,
    pub dp: f64,
    pub h: f64,
    pub b: f64,
    pub mass_bound: f64,
    pub mass_fluid: f64,
}

impl Constants {
    /// Checks that the constants can run: each finite, and dp, h, B, gamma, rho0, the CFL
    /// number and the masses positive (B is zero where the fluid has no depth, as
    /// DualSPHysics says).
    pub fn validate(&self, path: &Path) -> Result<()> {
        if self.gravity.iter().any(|g| !g.is_finite()) {
            return Err(Error::case(
                path,
                format!("gravity {:?} is not finite", self.gravity),
            ));
        }
        for (name, v) in [
            ("dp", self.dp),
            ("rhop0", self.rhop0),
            ("gamma", self.gamma),
            ("h", self.h),
            (
                "b (the equation of state's constant; zero when the fluid has no depth)",
                self.b,
            ),
            ("cflnumber", self.cfl),
            ("massbound", self.mass_bound),
            ("massfluid", self.mass_fluid),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return Err(Error::case(
                    path,
                    format!("constant {name} = {v}: must be a positive number"),
                ));
            }
        }
        Ok(())
    }
    /// |g| [m/s^2].
    pub fn gravity_magnitude(&self) -> f64 {
        self.gravity.iter().map(|g| g * g).sum::<f64>().sqrt()
    }
    /// Reference speed of sound recomputed by the solver, c0 = sqrt(gamma B / rho0)
    /// (numerics.md A5).
    pub fn cs0(&self) -> f64 {
        (self.gamma * self.b / self.rhop0).sqrt()
    }
    pub fn dim(&self) -> usize {
        if self.data2d { 2 } else { 3 }
    }
}

/// Particles of a case in id order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    pub idp: Vec<u32>,
    pub pos: Vec<[f64; 3]>,
    pub vel: Vec<[f32; 3]>,
    pub rho: Vec<f32>,
}

impl Particles {
    pub fn len(&self) -> usize {
        self.idp.len()
    }
    pub fn is_empty(&self) -> bool {
        self.idp.is_empty()
    }
    /// The same particles in id order.
    pub fn into_id_order(self) -> Self {
        let mut order: Vec<usize> = (0..self.idp.len()).collect();
        order.sort_by_key(|&i| self.idp[i]);
        Particles {
            idp: order.iter().map(|&i| self.idp[i]).collect(),
            pos: order.iter().map(|&i| self.pos[i]).collect(),
            vel: order.iter().map(|&i| self.vel[i]).collect(),
            rho: order.iter().map(|&i| self.rho[i]).collect(),
        }
    }
}

/// Everything the solver needs to run a case.
#[derive(Debug, Clone)]
pub struct Case {
    pub name: String,
    pub source: PathBuf,
    pub constants: Constants,
    pub params: Params,
    pub blocks: Vec<MkBlock>,
    pub mkboundfirst: u32,
    pub mkfluidfirst: u32,
    pub particles: Particles,
    pub domain: domain::DomainDef,
    /// Parameter keys present in the XML that sphyrna ignores (logged at start-up).
    pub ignored: Vec<String>,
    /// Phases declared in `<properties>` (numerics.md C3); `None` for a plain case.
    pub phases: Option<phases::PhaseTable>,
    /// Moving bodies (formats.md §4.9, §5.1), one per moving block, in block order.
    pub motion: Vec<crate::motion::MovingBody>,
    /// The inner XML of each moving block's `<objreal>` (written back into GenCase's
    /// `<motion>` section).
    pub motion_xml: Vec<String>,
    /// Damping zones and gauges of `<special>`.
    pub special: special::Special,
    /// The boundary normals of mDBC by id (ids 0 to nbound - 1): GenCase's vector from each
    /// boundary particle to the boundary (`BoundNor` of `Name.bi4`), zero where it has none;
    /// None where the case has no normals.
    pub bound_normals: Option<Vec<[f32; 3]>>,
}

impl Case {
    pub fn np(&self) -> usize {
        self.particles.len()
    }
    pub fn count(&self, kind: BlockKind) -> usize {
        self.blocks
            .iter()
            .filter(|b| b.kind == kind)
            .map(|b| b.count as usize)
            .sum()
    }
    pub fn nbound(&self) -> usize {
        self.np() - self.count(BlockKind::Fluid)
    }
    /// The phase table when the two-phase model runs (two or more fluid phases).
    pub fn multiphase(&self) -> Option<&phases::PhaseTable> {
        self.phases
            .as_ref()
            .filter(|t| t.is_multiphase(&self.blocks))
    }
    /// Checks that the particles can be simulated where they are: every position finite, and
    /// the cell grid over the domain they span (cells of h, the smallest the solver uses, 16
    /// bytes each) within the memory the machine has free, refused with both figures (a
    /// particle far off stretches it: a case file's wrong position).
    pub fn check_domain_size(&self) -> Result<()> {
        if let Some(i) =
            (0..self.np()).find(|&i| self.particles.pos[i].iter().any(|x| !x.is_finite()))
        {
            return Err(Error::case(
                &self.source,
                format!(
                    "particle id {} has a non-finite position",
                    self.particles.idp[i]
                ),
            ));
        }
        let h = self.constants.h;
        let (lo, hi) = self.pos_bounds();
        let (min, max) = self.domain.resolve(lo, hi, h, self.constants.data2d);
        let cells: f64 = (0..3)
            .filter(|&k| !(self.constants.data2d && k == 1))
            .map(|k| ((max[k] - min[k]) / h).floor() + 1.0)
            .product();
        let bytes = cells * 16.0;
        let free = crate::sysmem::memory_available_bytes() as f64;
        if bytes.is_nan() || bytes > free {
            return Err(Error::case(
                &self.source,
                format!(
                    "the particles span {lo:?} to {hi:?} m: a grid of {cells:.3e} cells of h = {h} m, {bytes:.3e} bytes, more than the {free:.3e} bytes of memory free"
                ),
            ));
        }
        Ok(())
    }
    pub fn pos_bounds(&self) -> ([f64; 3], [f64; 3]) {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &self.particles.pos {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        (lo, hi)
    }
}

/// Options of `sphyrna run` that override the XML.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Overrides {
    pub dp: Option<f64>,
    pub tmax: Option<f64>,
    pub tout: Option<f64>,
    /// Time integrator (`--verlet [STEPS]` / `--symplectic`, DualSPHysics's `-verlet[:steps]` /
    /// `-symplectic`), for sweeps over one case file.
    pub step: Option<StepChoice>,
    /// The formulation options of DualSPHysics's command line (`-cubic`, `-viscoart:`, ...).
    pub params: ParamOverrides,
    /// Stop after this many steps (DualSPHysics's `-nsteps:`), writing a last PART.
    pub nsteps: Option<u64>,
    /// Start from PART n of another run (DualSPHysics's `-partbegin:n dir`): its Part file in
    /// `dir` or `dir/data`, the new run's files beginning at PART n.
    pub part_begin: Option<(std::path::PathBuf, u32)>,
    /// What each PART writes (DualSPHysics's `-sv:`); binx and info when None.
    pub save: Option<crate::output::part::SaveFormats>,
}

/// Execution parameters set on the command line, as DualSPHysics's solver options set them
/// over the case file: `-wendland`/`-cubic`, `-viscoart:v`/`-viscolam:v` (treatment and
/// value), `-viscoboundfactor:`, `-ddt:`, `-ddtvalue:`, `-cfl:`, `-rhopout:min:max`,
/// `-saveposdouble:`.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParamOverrides {
    pub kernel: Option<params::KernelKind>,
    pub visco: Option<(params::ViscoKind, f64)>,
    pub visco_bound_factor: Option<f64>,
    pub ddt: Option<params::DensityDiffusion>,
    pub ddt_value: Option<f64>,
    pub cfl: Option<f64>,
    pub rhop_out: Option<(f64, f64)>,
    pub save_pos_double: Option<bool>,
    /// `-dbc`: the boundaries by DBC whatever the case's `Boundary`.
    pub dbc: bool,
    /// `-mdbc` (SlipMode 1), `-mdbc_noslip` (2), `-mdbc_freeslip` (3): the boundaries by mDBC
    /// in that slip mode whatever the case's `Boundary` and `SlipMode`.
    pub mdbc: Option<crate::physics::mdbc::SlipMode>,
}

impl ParamOverrides {
    fn apply(&self, c: &mut Case) {
        let p = &mut c.params;
        if let Some(slip) = self.mdbc {
            if p.mdbc_line.is_none() {
                // Line 0: asked for on the command line.
                p.mdbc_line = Some(0);
            }
            p.mdbc_slip = slip;
            p.no_penetration_line = None;
        }
        if let Some(k) = self.kernel {
            p.kernel = k;
        }
        if let Some((kind, v)) = self.visco {
            p.visco_kind = kind;
            p.visco = v;
        }
        if let Some(v) = self.visco_bound_factor {
            p.visco_bound_factor = v;
        }
        if let Some(d) = self.ddt {
            p.ddt = d;
        }
        if let Some(v) = self.ddt_value {
            p.ddt_value = v;
        }
        if let Some((lo, hi)) = self.rhop_out {
            p.rhop_out_min = lo;
            p.rhop_out_max = hi;
        }
        if let Some(b) = self.save_pos_double {
            p.save_pos_double = b;
        }
        if let Some(v) = self.cfl {
            c.constants.cfl = v;
        }
    }
}

/// The `StepAlgorithm` chosen on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StepChoice {
    /// Verlet with an Euler step every STEPS steps; `None` keeps the case's `VerletSteps`
    /// (40, DualSPHysics's default, when the case is Symplectic).
    Verlet(Option<u32>),
    Symplectic,
}

/// Loads CASE as `sphyrna run` takes it: `Name_Def.xml` (generated here), or the GenCase
/// output `Name` (`Name.xml` + `Name.bi4`).
pub fn load(case: &Path, ov: &Overrides) -> Result<Case> {
    let s = case.to_string_lossy();
    let mut c = if s.ends_with("_Def.xml") || s.ends_with("_Def") {
        let p = if s.ends_with(".xml") {
            case.to_path_buf()
        } else {
            PathBuf::from(format!("{s}.xml"))
        };
        let (mut c, src) = def::load_def(&p, ov.dp, def::Purpose::Run)?;
        if src.normals.is_some()
            && (c.params.mdbc_line.is_some() || ov.params.mdbc.is_some())
            && !ov.params.dbc
        {
            c.bound_normals = normals_of_def(&c, &src)?;
        }
        c
    } else {
        let base = PathBuf::from(s.strip_suffix(".xml").unwrap_or(&s).to_string());
        if ov.dp.is_some() {
            return Err(Error::case(
                case,
                "--dp needs a case definition (Name_Def.xml): GenCase output has fixed particles",
            ));
        }
        gencase_out::load_gencase(&base)?
    };
    apply_overrides(&mut c, ov)?;
    c.apply_initialize();
    c.check_boundary_condition()?;
    Ok(c)
}

/// The normals GenCase computes for a definition's `<normals>`: only its shape files (the
/// normals read the one they name) are written, into a folder of its own under the system's
/// temporary folder, which is removed afterwards; not its `Name.xml` and `Name.bi4`.
fn normals_of_def(c: &Case, src: &def::DefSource) -> Result<Option<Vec<[f32; 3]>>> {
    let Some(nd) = &src.normals else {
        return Ok(None);
    };
    let dir =
        std::env::temp_dir().join(format!("sphyrna-normals-{}-{}", std::process::id(), c.name));
    let base = dir.join(&c.name);
    let report = std::fs::create_dir_all(&dir)
        .map_err(|e| Error::io(&dir, e))
        .and_then(|_| {
            let k = &c.constants;
            shapes::write_shape_files(&src.shapes, &base, k.dp, c.mkboundfirst, c.mkfluidfirst)
        })
        .and_then(|_| normals::gencase_normals(c, nd, &base));
    let _ = std::fs::remove_dir_all(&dir);
    Ok(Some(report?.normals))
}

impl Case {
    /// The periodic boundaries of the case resolved against its particles (numerics.md A13),
    /// `None` without periodic keys. Refused: y in 2-D (as DualSPHysics), and a period under
    /// twice the band of copies (2 x 2h), where a copy would meet the other face's band.
    pub fn periodic(&self) -> Result<Option<crate::neighbour::periodic::Periodic>> {
        let keys = &self.params.periodic;
        if !keys.any() {
            return Ok(None);
        }
        let at = |m: String| match keys.line {
            Some(l) => Error::case(&self.source, format!("line {l}: <parameter>: {m}")),
            None => Error::case(&self.source, m),
        };
        let k = &self.constants;
        if k.data2d && keys.axes[1] {
            return Err(at(
                "periodic boundaries in y are not possible in a 2-D case".into(),
            ));
        }
        let (lo, hi) = self.pos_bounds();
        let band = 2.0 * k.h;
        let per =
            crate::neighbour::periodic::Periodic::new(keys.axes, keys.offsets, lo, hi, k.dp, band);
        for a in (0..3).filter(|&a| keys.axes[a]) {
            if per.length(a) <= 2.0 * band {
                return Err(at(format!(
                    "the periodic length along {} is {} m, which must exceed twice the kernel support 2h ({} m)",
                    ["x", "y", "z"][a],
                    per.length(a),
                    2.0 * band
                )));
            }
        }
        Ok(Some(per))
    }

    /// What a `Boundary=2` (mDBC) case needs beyond DBC: boundary normals for its boundary
    /// particles, and a single fluid phase. Checked once the normals are in place (read from
    /// `Name.bi4`, or computed from the definition's `<normals>`).
    pub fn check_boundary_condition(&self) -> Result<()> {
        let Some(line) = self.params.mdbc_line else {
            return Ok(());
        };
        let at = |m: String| match line {
            0 => Error::case(&self.source, format!("-mdbc: {m}")),
            _ => Error::case(&self.source, format!("line {line}: <parameter>: {m}")),
        };
        if let Some(l) = self.params.no_penetration_line
            && self.params.mdbc_slip.mdbc2()
        {
            return Err(Error::case(
                &self.source,
                format!(
                    "line {l}: <parameter>: NoPenetration=1 (mDBC2's no-penetration correction) is not supported"
                ),
            ));
        }
        match &self.bound_normals {
            None => Err(at(
                "Boundary=2 (mDBC) needs the boundary normals: <normals> in the case definition, BoundNor in Name.bi4 (DualSPHysics's -dbc runs the case with DBC)".into(),
            )),
            Some(n) if n.len() != self.nbound() => Err(at(format!(
                "Boundary=2 (mDBC): Name.bi4 holds {} boundary normals for {} boundary particles",
                n.len(),
                self.nbound()
            ))),
            Some(_) if self.multiphase().is_some() => Err(at(
                "Boundary=2 (mDBC) with the two-phase model is not supported".into(),
            )),
            Some(_) => Ok(()),
        }
    }
}

/// Applies the run options that override the XML (all but `dp`, which the definition needs
/// before it places particles) and checks the result, as `load` does.
pub fn apply_overrides(c: &mut Case, ov: &Overrides) -> Result<()> {
    if let Some(t) = ov.tmax {
        c.params.time_max = t;
    }
    if let Some(t) = ov.tout {
        c.params.time_out = t;
    }
    ov.params.apply(c);
    if ov.params.dbc {
        c.params.mdbc_line = None;
    }
    match ov.step {
        Some(StepChoice::Symplectic) => c.params.step = params::StepAlgorithm::Symplectic,
        Some(StepChoice::Verlet(n)) => {
            let keep = match c.params.step {
                params::StepAlgorithm::Verlet { steps } => steps,
                params::StepAlgorithm::Symplectic => 40,
            };
            let steps = n.unwrap_or(keep);
            if steps == 0 {
                return Err(Error::case(
                    &c.source,
                    "--verlet 0: the Euler step interval must be at least 1",
                ));
            }
            c.params.step = params::StepAlgorithm::Verlet { steps };
        }
        None => {}
    }
    c.params.validate(&c.source)?;
    c.constants.validate(&c.source)?;
    c.check_domain_size()?;
    c.periodic()?;
    if c.params.shifting.is_some() && c.multiphase().is_some() {
        return Err(Error::case(
            &c.source,
            "Shifting with the two-phase model (the multiphase shifting of Mokos et al. 2017) is not supported",
        ));
    }
    if c.params.sps && c.multiphase().is_some() {
        return Err(Error::case(
            &c.source,
            "ViscoTreatment=2 (laminar+SPS) with the two-phase model is not supported (use 3, laminar)",
        ));
    }
    let (lo, hi) = (c.params.rhop_out_min, c.params.rhop_out_max);
    if c.multiphase().is_none() && !(lo..=hi).contains(&c.constants.rhop0) {
        return Err(Error::case(
            &c.source,
            format!(
                "rhop0 {} is outside RhopOutMin={lo} / RhopOutMax={hi}: every fluid particle would be excluded",
                c.constants.rhop0
            ),
        ));
    }
    if let Some(t) = c.multiphase() {
        let (lo, hi) = (c.params.rhop_out_min, c.params.rhop_out_max);
        for f in &t.phases {
            if !(lo..=hi).contains(&f.rho0) {
                return Err(Error::case(
                    &c.source,
                    format!(
                        "RhopOutMin={lo} / RhopOutMax={hi} would exclude every particle of phase '{}' (rhop0 {}): set them to cover all phases",
                        f.name, f.rho0
                    ),
                ));
            }
        }
    }
    Ok(())
}
