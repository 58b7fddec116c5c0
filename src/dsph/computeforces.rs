//! ComputeForces: the force of the fluid on chosen boundary particles (a wall, a structure, a
//! floating body) in every Part file of `-dirdata DIR` (or `-dirin`), from `-first:` to
//! `-last:` (`post::forces`). The particles are the boundary ones (fixed, moving, floating)
//! that pass `-onlymk:`, `-onlyid:`, `-onlypos:` and `-onlytype:`; the viscous part is
//! `-viscoart:alpha` or `-viscolam:nu` (none given: the pressure force alone).
//! `-savecsv FILE` writes `Part;Time [s];Force.x [N];Force.y [N];Force.z [N]`, a row per PART
//! (with `-momentaxis:x1:y1:z1:x2:y2:z2` a last column, the moment about that axis, from
//! the first point to the second); `-savevtk PREFIX` writes `PREFIX_XXXX.vtk`, the chosen
//! particles with their force (`Force`) and `Idp`.

use super::flags::{Arity, CommandLine, FlagSpec, parse, spec};
use super::partvtk::{
    Head, Input, Selection, apply_filter, apply_input, input_files, read_head, require_input, specs,
};
use super::{Tool, help_or_version, prepare_parent, with_ext, without_ext};
use crate::error::{Error, Result};
use crate::output::csvfmt::fmt_g;
use crate::output::vtk::{VtkArray, write_points};
use crate::post::forces::{ForceViscosity, boundary_particle_forces, moment_about_axis};
use crate::post::{PartData, PhaseEos};
use std::path::PathBuf;

const TOOL: &str = "ComputeForces";

/// The tool's own options (after `partvtk::INPUT`).
const OWN: &[FlagSpec] = &[
    spec("threads", Arity::Value),
    spec("onlymk", Arity::Value),
    spec("onlyid", Arity::Value),
    spec("onlytype", Arity::Value),
    spec("viscoart", Arity::Value),
    spec("viscolam", Arity::Value),
    spec("momentaxis", Arity::Value),
    spec("savecsv", Arity::Next),
    spec("savevtk", Arity::Next),
];

const USAGE: &str = "  ComputeForces <options>

  Input:    -dirdata <dir> (or -dirin), -first:<int>, -last:<int>
  Choice:   -onlymk:, -onlyid:, -onlypos:xmin:ymin:zmin:xmax:ymax:zmax, -onlytype: (boundary
            particles only: fixed, moving, floating)
  Force:    -viscoart:<alpha> or -viscolam:<nu> (neither: the pressure force alone),
            -momentaxis:x1:y1:z1:x2:y2:z2
  Output:   -savecsv <file>, -savevtk <prefix>, -createdirs:<0/1>
  Accepted without effect: -filexml, -threads:
  Not supported by sphyrna (an error): -opt, -csvsep:1";

/// A ComputeForces command line.
#[derive(Debug, Clone, PartialEq)]
pub struct ForcesArgs {
    pub input: Input,
    pub sel: Selection,
    pub visc: ForceViscosity,
    pub axis: Option<([f64; 3], [f64; 3])>,
    pub csv: Option<PathBuf>,
    pub vtk: Option<PathBuf>,
}

/// The ComputeForces command line of `cl`.
pub fn parse_args(cl: &CommandLine) -> Result<ForcesArgs> {
    let mut a = ForcesArgs {
        input: Input {
            createdirs: true,
            ..Default::default()
        },
        sel: Selection {
            types: vec!["fixed", "moving", "floating"],
            ..Default::default()
        },
        visc: ForceViscosity::None,
        axis: None,
        csv: None,
        vtk: None,
    };
    for f in &cl.flags {
        if apply_input(TOOL, f, &mut a.input)? {
            continue;
        }
        match f.name {
            "threads" => {}
            "onlymk" | "onlyid" | "onlypos" | "onlytype" => {
                apply_filter(TOOL, f, &mut a.sel)?;
            }
            "viscoart" | "viscolam" => {
                let v: f64 = f.number(TOOL)?;
                if !(v.is_finite() && v >= 0.0) {
                    return Err(f.error(TOOL, "the viscosity must be 0 or positive"));
                }
                a.visc = if f.name == "viscoart" {
                    ForceViscosity::Artificial(v)
                } else {
                    ForceViscosity::Laminar(v)
                };
            }
            "momentaxis" => {
                let v = f.numbers(TOOL, 6)?;
                let (p1, p2) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
                if p1 == p2 {
                    return Err(f.error(TOOL, "the axis's two points are the same"));
                }
                a.axis = Some((p1, p2));
            }
            "savecsv" => a.csv = Some(with_ext(f.arg(), "csv")),
            "savevtk" => a.vtk = Some(without_ext(f.arg(), "vtk")),
            _ => return Err(f.unsupported(TOOL, "")),
        }
    }
    require_input(TOOL, cl, &a.input, USAGE)?;
    if a.csv.is_none() && a.vtk.is_none() {
        return Err(Error::Run(format!(
            "{TOOL}: no output: -savecsv <file> or -savevtk <prefix>"
        )));
    }
    if a.sel.types.contains(&"fluid") {
        return Err(Error::Run(format!(
            "{TOOL}: -onlytype: forces are computed on boundary particles (fixed, moving, floating), not on fluid"
        )));
    }
    Ok(a)
}

/// Parses and checks a ComputeForces command line (`super::check`).
pub fn check(args: &[String]) -> Result<()> {
    parse_args(&parse(TOOL, &specs(OWN), args)?).map(|_| ())
}

/// The boundary particles of one PART that the selection keeps (its types are boundary
/// ones: `parse_args` refuses fluid).
fn chosen(a: &ForcesArgs, pd: &PartData, head: &Head) -> Result<Vec<usize>> {
    let keep = a.sel.kept_in(pd, head);
    if keep.is_empty() {
        return Err(Error::Run(format!(
            "{TOOL}: no boundary particle of PART {} passes the -only options",
            pd.cpart
        )));
    }
    Ok(keep)
}

/// ComputeForces on `args`.
pub fn run(args: &[String]) -> Result<()> {
    let cl = parse(TOOL, &specs(OWN), args)?;
    if help_or_version(Tool::ComputeForces, &cl, USAGE) {
        return Ok(());
    }
    let a = parse_args(&cl)?;
    let (dir, files) = input_files(TOOL, &a.input)?;
    let head = read_head(&dir)?;
    let eos = dir.parent().map_or(Ok(None), PhaseEos::from_outdir)?;
    for p in [&a.csv, &a.vtk].into_iter().flatten() {
        prepare_parent(TOOL, p, a.input.createdirs)?;
    }
    let mut csv = String::from("Part;Time [s];Force.x [N];Force.y [N];Force.z [N]");
    if a.axis.is_some() {
        csv += ";Moment [N*m]";
    }
    csv += "\n";
    for f in &files {
        let mut pd = PartData::read(f)?;
        pd.phases = eos.clone();
        let keep = chosen(&a, &pd, &head)?;
        let forces = boundary_particle_forces(&pd, &keep, a.visc);
        let total: [f64; 3] = std::array::from_fn(|k| forces.iter().map(|v| v[k]).sum::<f64>());
        csv += &format!(
            "{};{};{};{};{}",
            pd.cpart,
            fmt_g(pd.time),
            fmt_g(total[0]),
            fmt_g(total[1]),
            fmt_g(total[2])
        );
        let pos: Vec<[f64; 3]> = keep.iter().map(|&i| pd.snap.pos[i]).collect();
        if let Some((p1, p2)) = a.axis {
            csv += &format!(";{}", fmt_g(moment_about_axis(&pos, &forces, p1, p2)));
        }
        csv += "\n";
        if let Some(prefix) = &a.vtk {
            let idp: Vec<u32> = keep.iter().map(|&i| pd.snap.idp[i]).collect();
            let fv: Vec<[f32; 3]> = forces.iter().map(|v| v.map(|c| c as f32)).collect();
            let path = PathBuf::from(format!("{}_{:04}.vtk", prefix.display(), pd.cpart));
            write_points(
                &path,
                "sphyrna fluid forces (ComputeForces)",
                &pos,
                &[VtkArray::u32("Idp", &idp), VtkArray::vec3("Force", &fv)],
            )?;
        }
        println!(
            "  {} (t = {} s): {} particles, force {} {} {} N",
            f.display(),
            pd.time,
            keep.len(),
            fmt_g(total[0]),
            fmt_g(total[1]),
            fmt_g(total[2])
        );
    }
    if let Some(p) = &a.csv {
        crate::output::bi4::write_atomic(p, csv.as_bytes())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Result<ForcesArgs> {
        let w: Vec<String> = s.split_whitespace().map(String::from).collect();
        parse_args(&parse(TOOL, &specs(OWN), &w)?)
    }

    #[test]
    fn the_example_scripts_command_lines() {
        let a = args("-dirdata d -onlymk:20 -viscoart:0.1 -savecsv o/_ForceBuilding").unwrap();
        assert_eq!(a.sel.mk, Some(vec![(20, 20)]));
        assert_eq!(a.visc, ForceViscosity::Artificial(0.1));
        assert_eq!(a.csv, Some(PathBuf::from("o/_ForceBuilding.csv")));
        let a =
            args("-dirin d -onlyid:1616-1669 -viscoart:0.02 -savecsv o/W -savevtk o/_W").unwrap();
        assert_eq!(a.sel.id, Some(vec![(1616, 1669)]));
        assert_eq!(a.vtk, Some(PathBuf::from("o/_W")));
        let a = args("-dirin d -savecsv o/_TankM0 -onlymk:10 -momentaxis:0:0.1:0.0:0:-0.1:0.0")
            .unwrap();
        assert_eq!(a.axis, Some(([0.0, 0.1, 0.0], [0.0, -0.1, 0.0])));
        let a = args("-dirin d -onlymk:10 -viscolam:0.001 -savecsv o/C").unwrap();
        assert_eq!(a.visc, ForceViscosity::Laminar(0.001));
        let e = |s: &str| args(s).unwrap_err().to_string();
        assert!(e("-dirin d -onlymk:10").contains("no output"));
        assert!(e("-dirin d -savecsv o -onlytype:fluid").contains("not on fluid"));
        assert!(e("-dirin d -savecsv o -viscoart:-1").contains("'-viscoart:-1'"));
    }
}
