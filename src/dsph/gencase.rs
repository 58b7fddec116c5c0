//! GenCase: `GenCase config_in config_out [options]` (or `GenCase config_inout`) reads
//! `config_in.xml` (a case definition; `.xml` is added) and writes `config_out.xml`,
//! `config_out.bi4` and `config_out.out` (the log), and the VTK files `-save` selects:
//! `_All`, `_Bound`, `_Fluid` (particles with Idp, Type and Mk) and `_MkCells` (the cell of
//! spacing dp around every particle, with its Mk).

use super::flags::{Arity, CommandLine, FlagSpec, parse, selection, spec};
use super::{Tool, help_or_version, prepare_parent};
use crate::case::{BlockKind, Case};
use crate::error::{Error, Result};
use crate::output::vtk::{VtkArray, write_cells, write_points};
use std::path::{Path, PathBuf};

const TOOL: &str = "GenCase";

const SPECS: &[FlagSpec] = &[
    spec("h", Arity::Bare),
    spec("ver", Arity::Bare),
    spec("dp", Arity::Value),
    spec("threads", Arity::Value),
    spec("save", Arity::Value),
    spec("save3vtk", Arity::Value),
    spec("debug", Arity::Value),
    spec("createdirs", Arity::Value),
];

const USAGE: &str = "  GenCase config_in config_out [options]
  GenCase config_inout [options]

  Options:
    -h               Shows information about the different parameters
    -ver             Shows version information
    -dp:<float>      Defines the distance between particles
    -threads:<int>   Number of threads (accepted; generation runs on one)
    -save:<values>   Indicates the format of output files
       +/-all:        To choose or reject all options
       +/-vtkcells:   VTK with the cell of every particle and its mk
       +/-vtkfreept:  VTK with the free particles (setfrdrawmode), if any
       +/-vtkall:     VTK with all particles of the initial configuration
       +/-vtkbound:   VTK with boundary particles of the initial configuration
       +/-vtkfluid:   VTK with fluid particles of the initial configuration
       (Preselected formats: bi,vtkcells,vtkfreept)
    -save3vtk:0       (1 is not supported)
    -debug:-1         (other levels are not supported)
    -createdirs:<0/1> Creates full path for output files (default=1)";

/// The VTK outputs of `-save`, and those GenCase selects by default.
const SAVE: &[&str] = &["vtkcells", "vtkfreept", "vtkall", "vtkbound", "vtkfluid"];
const SAVE_DEFAULT: &[&str] = &["vtkcells", "vtkfreept"];

/// What a GenCase command line asks for.
#[derive(Debug, Clone, PartialEq)]
pub struct GenCaseArgs {
    pub input: PathBuf,
    pub output: PathBuf,
    pub dp: Option<f64>,
    pub save: Vec<&'static str>,
    pub createdirs: bool,
}

/// The GenCase command line in `args`.
pub fn parse_args(cl: &CommandLine) -> Result<GenCaseArgs> {
    let (input, output) = match cl.positional.as_slice() {
        [io] => (io.clone(), io.clone()),
        [i, o] if o.contains('*') => {
            return Err(Error::Run(format!(
                "{TOOL}: the output pattern '{o}' (config_in <str>*<str>) is not supported; give the output name"
            )));
        }
        [i, o] => (i.clone(), o.clone()),
        [] => return Err(Error::Run(format!("{TOOL}: no input case given\n{USAGE}"))),
        more => {
            return Err(Error::Run(format!(
                "{TOOL}: unexpected argument '{}'\n{USAGE}",
                more[2]
            )));
        }
    };
    let mut a = GenCaseArgs {
        input: with_xml(&input),
        output: PathBuf::from(input_free_of_xml(&output)),
        dp: None,
        save: SAVE_DEFAULT.to_vec(),
        createdirs: true,
    };
    for f in &cl.flags {
        match f.name {
            "dp" => {
                let dp: f64 = f.number(TOOL)?;
                if !(dp.is_finite() && dp > 0.0) {
                    return Err(f.error(TOOL, "dp must be a positive number"));
                }
                a.dp = Some(dp);
            }
            "threads" => {
                f.number::<u32>(TOOL)?;
            }
            "save" => a.save = selection(TOOL, f, SAVE, &a.save)?,
            "save3vtk" => f.only(TOOL, "0", "")?,
            "debug" if f.value().trim() != "-1" => {
                return Err(f.error(TOOL, "only -debug:-1 (off) is supported"));
            }
            "createdirs" => a.createdirs = f.switch(TOOL)?,
            _ => {}
        }
    }
    Ok(a)
}

/// `name` with `.xml` added unless it has it.
fn with_xml(name: &str) -> PathBuf {
    if name.to_ascii_lowercase().ends_with(".xml") {
        PathBuf::from(name)
    } else {
        PathBuf::from(format!("{name}.xml"))
    }
}

fn input_free_of_xml(name: &str) -> &str {
    if name.to_ascii_lowercase().ends_with(".xml") {
        &name[..name.len() - 4]
    } else {
        name
    }
}

/// Parses and checks a GenCase command line (`super::check`).
pub fn check(args: &[String]) -> Result<()> {
    parse_args(&parse(TOOL, SPECS, args)?).map(|_| ())
}

/// GenCase on `args`.
pub fn run(args: &[String]) -> Result<()> {
    let cl = parse(TOOL, SPECS, args)?;
    if help_or_version(Tool::GenCase, &cl, USAGE) {
        return Ok(());
    }
    let a = parse_args(&cl)?;
    prepare_parent(TOOL, &a.output, a.createdirs)?;
    let (case, src) =
        crate::case::def::load_def(&a.input, a.dp, crate::case::def::Purpose::GenCase)?;
    let files = crate::case::def::write_gencase(&case, &src, &a.output)?;
    let mut log = summary(&case);
    // After the case's name and dp, before the particle summary (as GenCase's order).
    log.splice(2..2, free_log(&src.free));
    for f in &files.shape_files {
        log.push(format!(
            "FileShapes> {}  shapes:{}  points:{}",
            f.name, f.shapes, f.points
        ));
    }
    for name in &a.save {
        if let Some(path) = save_vtk(&case, &src.free, &a.output, name)? {
            log.push(path.display().to_string());
        }
    }
    log.push(a.output.with_extension("bi4").display().to_string());
    log.push(a.output.with_extension("xml").display().to_string());
    if let Some(n) = &files.normals {
        log.extend(normals_log(n));
    }
    let text = log.join("\n") + "\n";
    print!("{text}");
    crate::output::bi4::write_atomic(&a.output.with_extension("out"), text.as_bytes())
}

/// The normals' lines of the log, in GenCase's words (its counts: the particles evaluated,
/// the geometry's faces, the candidate faces found).
fn normals_log(n: &crate::case::normals::NormalsReport) -> Vec<String> {
    let g = crate::output::csvfmt::fmt_g;
    let mut l = vec![
        "Computing normals data...".to_string(),
        format!("  Geometry: {}", n.files[0].display()),
        format!(
            "  Evaluating {} particles with {} shapes (distance {}x H = {}).",
            n.evaluated,
            n.faces,
            g(n.distanceh),
            g(n.reach)
        ),
        format!(
            "  Time for computing {} normals: {:.3}s.",
            n.candidates, n.seconds
        ),
    ];
    if n.without > 0 {
        l.push(format!(
            "  *** {} of {} particles have no boundary within reach (normal zero).",
            n.without, n.evaluated
        ));
    }
    l.extend(n.files[1..].iter().map(|f| f.display().to_string()));
    l
}

/// GenCase's list of the free particles (setfrdrawmode) by mk; nothing without them.
fn free_log(free: &[(u32, u32)]) -> Vec<String> {
    if free.is_empty() {
        return Vec::new();
    }
    let mut l = vec!["List of Free-Particles:".to_string()];
    l.extend(free.iter().map(|(mk, c)| format!("  (mk={mk:>5}): {c:>9}")));
    let total: u32 = free.iter().map(|f| f.1).sum();
    l.push(format!("  Total.....: {total:>9}"));
    l
}

/// The particle summary of the log, as GenCase prints it.
fn summary(case: &Case) -> Vec<String> {
    let n = |k: BlockKind| case.count(k);
    let nb = case.nbound();
    let mut l = vec![
        format!("Case: {} ({})", case.name, case.source.display()),
        format!("Distance between points (Dp): {}", case.constants.dp),
        "Particle summary:".to_string(),
    ];
    for b in &case.blocks {
        l.push(format!(
            "  block (mk: {}): {:?} {} particles, id:({}-{})",
            b.mk,
            b.kind,
            b.count,
            b.begin,
            b.begin + b.count.max(1) - 1
        ));
    }
    l.push(format!(
        "Total particles: {} (bound={} (fx={} mv={} ft={}) fluid={})",
        case.np(),
        nb,
        n(BlockKind::Fixed),
        n(BlockKind::Moving),
        n(BlockKind::Floating),
        case.np() - nb
    ));
    l.push(format!(
        "Total MK blocks: {} (bound={} fluid={})",
        case.blocks.len(),
        case.blocks
            .iter()
            .filter(|b| b.kind != BlockKind::Fluid)
            .count(),
        case.blocks
            .iter()
            .filter(|b| b.kind == BlockKind::Fluid)
            .count()
    ));
    // GenCase's "Particle limits" (`%g` of each axis's extent).
    let (lo, hi) = case.pos_bounds();
    l.push("Particle limits:".to_string());
    for (k, axis) in ["X", "Y", "Z"].iter().enumerate() {
        l.push(format!(
            "  {axis} range: {} to {} [m]",
            crate::output::csvfmt::fmt_g(lo[k]),
            crate::output::csvfmt::fmt_g(hi[k])
        ));
    }
    l.push("Files:".to_string());
    l
}

/// The VTK file of one `-save` output, or None (`vtkfreept` without free particles).
fn save_vtk(case: &Case, free: &[(u32, u32)], out: &Path, what: &str) -> Result<Option<PathBuf>> {
    let suffix = match what {
        "vtkall" => "_All",
        "vtkbound" => "_Bound",
        "vtkfluid" => "_Fluid",
        "vtkcells" => "_MkCells",
        "vtkfreept" if !free.is_empty() => "_FreePt",
        _ => return Ok(None),
    };
    let path = PathBuf::from(format!("{}{suffix}.vtk", out.display()));
    let p = &case.particles;
    let keep: Vec<usize> = match what {
        "vtkbound" => (0..case.nbound()).collect(),
        "vtkfluid" => (case.nbound()..case.np()).collect(),
        // A block's free particles are its last ones.
        "vtkfreept" => case
            .blocks
            .iter()
            .filter_map(|b| free.iter().find(|f| f.0 == b.mk).map(|f| (b, f.1)))
            .flat_map(|(b, c)| (b.begin + b.count - c) as usize..(b.begin + b.count) as usize)
            .collect(),
        _ => (0..case.np()).collect(),
    };
    // Each particle's block: its mk, and its type coded as PartVTK's Type (the order of
    // BlockKind: 0 fixed, 1 moving, 2 floating, 3 fluid).
    let (mk, kind): (Vec<u32>, Vec<u8>) = keep
        .iter()
        .map(|&i| {
            case.blocks
                .iter()
                .find(|b| (b.begin as usize..(b.begin + b.count) as usize).contains(&i))
                .map_or((0, 3), |b| (b.mk, b.kind as u8))
        })
        .unzip();
    let pos: Vec<[f64; 3]> = keep.iter().map(|&i| p.pos[i]).collect();
    let idp: Vec<u32> = keep.iter().map(|&i| p.idp[i]).collect();
    let title = format!("{} (GenCase output of sphyrna)", case.name);
    if what == "vtkcells" {
        let arrays = [VtkArray::u32("Mk", &mk)];
        write_cells(
            &path,
            &title,
            &pos,
            case.constants.dp,
            case.constants.data2d,
            &arrays,
        )?;
    } else {
        let arrays = [
            VtkArray::u32("Idp", &idp),
            VtkArray::u8("Type", &kind),
            VtkArray::u32("Mk", &mk),
        ];
        write_points(&path, &title, &pos, &arrays)?;
    }
    Ok(Some(path))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Result<GenCaseArgs> {
        let w: Vec<String> = s.split_whitespace().map(String::from).collect();
        parse_args(&parse(TOOL, SPECS, &w)?)
    }

    #[test]
    fn the_example_scripts_command_lines() {
        let a = args("CaseDambreakVal2D_Def CaseDambreakVal2D_out/CaseDambreakVal2D -save:all")
            .unwrap();
        assert_eq!(a.input, PathBuf::from("CaseDambreakVal2D_Def.xml"));
        assert_eq!(
            a.output,
            PathBuf::from("CaseDambreakVal2D_out/CaseDambreakVal2D")
        );
        assert_eq!(a.save, SAVE);
        let a = args("In_Def.xml Out -dp:0.02 -save:-all,+vtkfluid").unwrap();
        assert_eq!(a.dp, Some(0.02));
        assert_eq!(a.save, ["vtkfluid"]);
        assert_eq!(args("Case").unwrap().save, SAVE_DEFAULT);
    }

    #[test]
    fn faults_are_named() {
        let e = |s: &str| args(s).unwrap_err().to_string();
        assert!(e("").contains("no input case"));
        assert!(e("a b c").contains("unexpected argument 'c'"));
        assert!(e("a b -dp:-1").contains("positive"));
        assert!(e("a b -save:vtkgas").contains("'vtkgas'"));
        assert!(e("a b -evars:Dp=1").contains("'-evars:Dp=1' is not known"));
        assert!(e("a b*c").contains("pattern"));
    }
}
