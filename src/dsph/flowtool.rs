//! FlowTool: the fluid particles in, entering and leaving the zones of `-fileboxes FILE`
//! (`post::flow`) in every Part file of `-dirdata DIR` (or `-dirin`), from `-first:` to
//! `-last:`. `-savecsv FILE` writes a row per PART: `Part;Time [s]` and, per zone NAME,
//! `NAME_Nok;NAME_Nout;NAME_Input;NAME_Output;NAME_InVel [m/s];NAME_InVolume [m^3];
//! NAME_InFlow [m^3/s];NAME_OutVolume [m^3];NAME_OutFlow [m^3/s]` (m^2 and m^2/s in 2-D);
//! `-savevtk FILE` writes the boxes' faces, with the zone index of each corner (`Zone`).

use super::flags::{Arity, CommandLine, FlagSpec, parse, spec};
use super::partvtk::{Input, apply_input, input_files, require_input, specs};
use super::{Tool, help_or_version, prepare_parent, with_ext};
use crate::error::{Error, Result};
use crate::output::csvfmt::fmt_g;
use crate::output::vtk::{PolyCells, VtkArray, write_polydata};
use crate::post::PartData;
use crate::post::flow::{HEX_FACES, Zone, read_boxes, zone_flows, zone_of_ids};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

const TOOL: &str = "FlowTool";

/// The tool's own options (after `partvtk::INPUT`).
const OWN: &[FlagSpec] = &[
    spec("threads", Arity::Value),
    spec("fileboxes", Arity::Next),
    spec("savecsv", Arity::Next),
    spec("savevtk", Arity::Next),
];

const USAGE: &str = "  FlowTool <options>

  Input:    -dirdata <dir> (or -dirin), -first:<int>, -last:<int>, -fileboxes <file>
  Output:   -savecsv <file.csv> (a row per PART), -savevtk <file.vtk> (the boxes),
            -createdirs:<0/1>
  Accepted without effect: -filexml, -threads:
  Not supported by sphyrna (an error): -opt, -onlypos:, -csvsep:1";

/// A FlowTool command line.
#[derive(Debug, Clone, PartialEq)]
pub struct FlowArgs {
    pub input: Input,
    pub boxes: PathBuf,
    pub csv: Option<PathBuf>,
    pub vtk: Option<PathBuf>,
}

pub fn parse_args(cl: &CommandLine) -> Result<FlowArgs> {
    let mut input = Input {
        createdirs: true,
        ..Default::default()
    };
    let (mut boxes, mut csv, mut vtk) = (None, None, None);
    for f in &cl.flags {
        if apply_input(TOOL, f, &mut input)? {
            continue;
        }
        match f.name {
            "threads" => {}
            "fileboxes" => boxes = Some(PathBuf::from(f.arg())),
            "savecsv" => csv = Some(with_ext(f.arg(), "csv")),
            "savevtk" => vtk = Some(with_ext(f.arg(), "vtk")),
            _ => return Err(f.unsupported(TOOL, "")),
        }
    }
    require_input(TOOL, cl, &input, USAGE)?;
    let boxes = boxes.ok_or_else(|| Error::Run(format!("{TOOL}: no boxes: -fileboxes <file>")))?;
    if csv.is_none() && vtk.is_none() {
        return Err(Error::Run(format!(
            "{TOOL}: no output: -savecsv <file> or -savevtk <file>"
        )));
    }
    Ok(FlowArgs {
        input,
        boxes,
        csv,
        vtk,
    })
}

/// Parses and checks a FlowTool command line (`super::check`), reading no boxes file.
pub fn check(args: &[String]) -> Result<()> {
    parse_args(&parse(TOOL, &specs(OWN), args)?).map(|_| ())
}

fn write_boxes(path: &Path, zones: &[Zone]) -> Result<()> {
    let (mut pos, mut zone, mut faces) = (Vec::new(), Vec::new(), Vec::new());
    for (k, z) in zones.iter().enumerate() {
        for b in &z.boxes {
            let base = pos.len() as u32;
            pos.extend(b.corners);
            zone.extend([k as u32; 8]);
            faces.extend(
                HEX_FACES
                    .iter()
                    .map(|f| f.iter().map(|&c| base + c as u32).collect()),
            );
        }
    }
    write_polydata(
        path,
        "sphyrna zones (FlowTool)",
        &pos,
        PolyCells::Polygons(&faces),
        &[VtkArray::u32("Zone", &zone)],
    )
}

/// FlowTool on `args`.
pub fn run(args: &[String]) -> Result<()> {
    let cl = parse(TOOL, &specs(OWN), args)?;
    if help_or_version(Tool::FlowTool, &cl, USAGE) {
        return Ok(());
    }
    let a = parse_args(&cl)?;
    let zones = read_boxes(&a.boxes)?;
    let (_, files) = input_files(TOOL, &a.input)?;
    for p in [&a.csv, &a.vtk].into_iter().flatten() {
        prepare_parent(TOOL, p, a.input.createdirs)?;
    }
    if let Some(p) = &a.vtk {
        write_boxes(p, &zones)?;
    }
    let mut csv = String::new();
    let mut before: Option<(HashMap<u32, Option<usize>>, f64)> = None;
    for f in &files {
        let pd = PartData::read(f)?;
        let (u, uf) = if pd.data2d {
            ("m^2", "m^2/s")
        } else {
            ("m^3", "m^3/s")
        };
        if csv.is_empty() {
            csv = "Part;Time [s]".into();
            for z in &zones {
                let n = &z.name;
                csv += &format!(
                    ";{n}_Nok;{n}_Nout;{n}_Input;{n}_Output;{n}_InVel [m/s];{n}_InVolume [{u}];{n}_InFlow [{uf}];{n}_OutVolume [{u}];{n}_OutFlow [{uf}]"
                );
            }
            csv += "\n";
        }
        let s = &pd.snap;
        let fluid: Vec<usize> = (0..s.idp.len())
            .filter(|&i| s.idp[i] as u64 >= pd.id_limits[2])
            .collect();
        let ids: Vec<u32> = fluid.iter().map(|&i| s.idp[i]).collect();
        let pos: Vec<[f64; 3]> = fluid.iter().map(|&i| s.pos[i]).collect();
        let now = zone_of_ids(&zones, &ids, &pos);
        let speed: HashMap<u32, f64> = fluid
            .iter()
            .map(|&i| {
                let v = s.vel[i];
                (
                    s.idp[i],
                    v.iter().map(|c| (*c as f64).powi(2)).sum::<f64>().sqrt(),
                )
            })
            .collect();
        let vol = pd.mass_fluid / pd.rho0;
        let dt = before.as_ref().map_or(0.0, |b| pd.time - b.1);
        let flows = zone_flows(
            zones.len(),
            before.as_ref().map(|b| &b.0),
            &now,
            &speed,
            vol,
            dt,
        );
        csv += &format!("{};{}", pd.cpart, fmt_g(pd.time));
        for z in &flows {
            csv += &format!(
                ";{};{};{};{};{};{};{};{};{}",
                z.nok,
                z.nout,
                z.input,
                z.output,
                fmt_g(z.in_vel),
                fmt_g(z.in_volume),
                fmt_g(z.in_flow),
                fmt_g(z.out_volume),
                fmt_g(z.out_flow)
            );
        }
        csv += "\n";
        println!("  {} (t = {} s)", f.display(), pd.time);
        before = Some((now, pd.time));
    }
    if let Some(p) = &a.csv {
        crate::output::bi4::write_atomic(p, csv.as_bytes())?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_example_scripts_command_lines() {
        let w = |s: &str| s.split_whitespace().map(String::from).collect::<Vec<_>>();
        let a = parse_args(
            &parse(
                TOOL,
                &specs(OWN),
                &w("-dirdata d -fileboxes B.txt -savecsv o/_ResultFlow.csv -savevtk o/Boxes.vtk"),
            )
            .unwrap(),
        )
        .unwrap();
        assert_eq!(
            (a.boxes, a.csv, a.vtk),
            (
                PathBuf::from("B.txt"),
                Some(PathBuf::from("o/_ResultFlow.csv")),
                Some(PathBuf::from("o/Boxes.vtk"))
            )
        );
        assert!(
            check(&w("-dirdata d -savecsv x"))
                .unwrap_err()
                .to_string()
                .contains("no boxes")
        );
    }
}
