//! The DualSPHysics tool personalities: run under a tool's file name (`GenCase_linux64`,
//! `DualSPHysics5.4CPU_linux64`, `PartVTK_linux64`, ...), or as `sphyrna dsph TOOL ARGS...`,
//! sphyrna takes that tool's command line (`flags`: DualSPHysics's one-dash options) and
//! writes its files, so that a DualSPHysics case script runs with `dirbin` pointing at a
//! folder of links to sphyrna (`sphyrna tools DIR` writes it). A tool that sphyrna does not
//! implement, and any option or value of a tool that it does not, is an error naming the tool
//! and the whole word; the run does not start and nothing is written.

pub mod bifileinfo;
pub mod boundaryvtk;
pub mod computeforces;
pub mod flags;
pub mod flowtool;
pub mod gencase;
pub mod isosurface;
pub mod measuretool;
pub mod partvtk;
pub mod solver;
pub mod tracerparts;

use crate::error::{Error, Result};
use std::path::Path;

/// The DualSPHysics tools, by the file-name prefix that selects them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Tool {
    GenCase,
    DualSPHysics,
    PartVtk,
    PartVtkOut,
    MeasureTool,
    IsoSurface,
    ComputeForces,
    FloatingInfo,
    BoundaryVtk,
    TracerParts,
    FlowTool,
    BiFileInfo,
}

/// Each tool's name, as its executables begin; `PartVTKOut` before `PartVTK`, which it
/// starts with.
const PREFIXES: &[(&str, Tool)] = &[
    ("GenCase", Tool::GenCase),
    ("DualSPHysics", Tool::DualSPHysics),
    ("PartVTKOut", Tool::PartVtkOut),
    ("PartVTK", Tool::PartVtk),
    ("MeasureTool", Tool::MeasureTool),
    ("IsoSurface", Tool::IsoSurface),
    ("ComputeForces", Tool::ComputeForces),
    ("FloatingInfo", Tool::FloatingInfo),
    ("BoundaryVTK", Tool::BoundaryVtk),
    ("TracerParts", Tool::TracerParts),
    ("FlowTool", Tool::FlowTool),
    ("BIFileInfo", Tool::BiFileInfo),
];

/// The executable names the DualSPHysics 5.2 and 5.4 example scripts call from `dirbin`
/// (Linux and Windows), which `sphyrna tools DIR` links.
pub const EXECUTABLES: &[&str] = &[
    "GenCase_linux64",
    "GenCase_MkWord_linux64",
    "DualSPHysics5.4_linux64",
    "DualSPHysics5.4CPU_linux64",
    "DualSPHysics5.2_linux64",
    "DualSPHysics5.2CPU_linux64",
    "PartVTK_linux64",
    "PartVTKOut_linux64",
    "MeasureTool_linux64",
    "IsoSurface_linux64",
    "ComputeForces_linux64",
    "FloatingInfo_linux64",
    "BoundaryVTK_linux64",
    "TracerParts_linux64",
    "FlowTool_linux64",
    "BIFileInfo_linux64",
];

impl Tool {
    /// The tool a program file name selects (`DualSPHysics5.4CPU_linux64`, `PartVTK_win64.exe`),
    /// by its prefix, as any suffix of version, platform and extension may follow; `None` for
    /// any other name (`sphyrna`).
    pub fn from_program(path: &str) -> Option<Tool> {
        let name = Path::new(path).file_name()?.to_str()?;
        PREFIXES
            .iter()
            .find(|(p, _)| name.starts_with(p))
            .map(|&(_, t)| t)
    }
    /// The tool named `name` (case-insensitive: `partvtk`, `PartVTK_linux64`), for `sphyrna
    /// dsph TOOL`.
    pub fn from_name(name: &str) -> Option<Tool> {
        let lower = name.to_ascii_lowercase();
        PREFIXES
            .iter()
            .find(|(p, _)| lower.starts_with(&p.to_ascii_lowercase()))
            .map(|&(_, t)| t)
    }
    /// Every tool's name, for messages.
    pub fn names() -> Vec<&'static str> {
        PREFIXES.iter().map(|p| p.0).collect()
    }
    pub fn name(self) -> &'static str {
        PREFIXES
            .iter()
            .find(|(_, t)| *t == self)
            .map_or("", |p| p.0)
    }
}

/// The banner line a tool prints first, as DualSPHysics's tools do (their name and version),
/// naming sphyrna as what answers.
fn banner(tool: Tool) -> String {
    let line = format!(
        "{} ({} {} personality)",
        tool.name(),
        crate::output::part::APP_NAME,
        tool.name()
    );
    format!("\n{line}\n{}", "=".repeat(line.len()))
}

/// Runs `tool` on `args` (the words after the program name); returns the exit status and
/// prints DualSPHysics's closing line, `Finished execution (code=N).`.
pub fn run(tool: Tool, args: &[String]) -> i32 {
    println!("{}", banner(tool));
    let code = match dispatch(tool, args) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("\n*** Exception: {e}");
            i32::from(e.exit_status())
        }
    };
    println!("\nFinished execution (code={code}).");
    code
}

fn dispatch(tool: Tool, args: &[String]) -> Result<()> {
    match tool {
        Tool::GenCase => gencase::run(args),
        Tool::DualSPHysics => solver::run(args),
        Tool::PartVtk => partvtk::run_partvtk(args),
        Tool::PartVtkOut => partvtk::run_partvtkout(args),
        Tool::MeasureTool => measuretool::run(args),
        Tool::TracerParts => tracerparts::run(args),
        Tool::IsoSurface => isosurface::run(args),
        Tool::ComputeForces => computeforces::run(args),
        Tool::BiFileInfo => bifileinfo::run(args),
        Tool::FlowTool => flowtool::run(args),
        Tool::BoundaryVtk => boundaryvtk::run(args),
        other => Err(not_implemented(other)),
    }
}

fn not_implemented(tool: Tool) -> Error {
    let why = match tool {
        Tool::FloatingInfo => {
            ": sphyrna does not simulate floating bodies (<floatings>), so its runs hold no floating data"
        }
        _ => "",
    };
    Error::Run(format!(
        "{}: sphyrna does not implement this DualSPHysics tool yet{why}",
        tool.name()
    ))
}

/// Parses and checks `tool`'s command line `args` as a run would, without running it: an
/// option the tool does not know, or one sphyrna refuses, is the error the run would give.
pub fn check(tool: Tool, args: &[String]) -> Result<()> {
    match tool {
        Tool::GenCase => gencase::check(args),
        Tool::DualSPHysics => solver::check(args),
        Tool::PartVtk => partvtk::check_partvtk(args),
        Tool::PartVtkOut => partvtk::check_partvtkout(args),
        Tool::MeasureTool => measuretool::check(args),
        Tool::TracerParts => tracerparts::check(args),
        Tool::IsoSurface => isosurface::check(args),
        Tool::ComputeForces => computeforces::check(args),
        Tool::BiFileInfo => bifileinfo::check(args),
        Tool::FlowTool => flowtool::check(args),
        Tool::BoundaryVtk => boundaryvtk::check(args),
        other => Err(not_implemented(other)),
    }
}

/// `sphyrna tools DIR`: a folder of links to this binary under every name of `EXECUTABLES`,
/// for a DualSPHysics script's `dirbin`. An existing entry of that name is replaced only when
/// it is a link; returns the names written.
pub fn write_tools_dir(dir: &Path) -> Result<Vec<&'static str>> {
    let exe =
        std::env::current_exe().map_err(|e| Error::Run(format!("the sphyrna binary: {e}")))?;
    std::fs::create_dir_all(dir).map_err(|e| Error::io(dir, e))?;
    for name in EXECUTABLES {
        let link = dir.join(name);
        if let Ok(m) = std::fs::symlink_metadata(&link) {
            if !m.file_type().is_symlink() {
                return Err(Error::Run(format!(
                    "{} exists and is not a link: not replaced",
                    link.display()
                )));
            }
            std::fs::remove_file(&link).map_err(|e| Error::io(&link, e))?;
        }
        make_link(&exe, &link)?;
    }
    Ok(EXECUTABLES.to_vec())
}

#[cfg(unix)]
fn make_link(target: &Path, link: &Path) -> Result<()> {
    std::os::unix::fs::symlink(target, link).map_err(|e| Error::io(link, e))
}

#[cfg(not(unix))]
fn make_link(target: &Path, link: &Path) -> Result<()> {
    std::fs::copy(target, link)
        .map(|_| ())
        .map_err(|e| Error::io(link, e))
}

/// Makes the folder of the output `path` as DualSPHysics's `-createdirs` says: created when
/// missing with `createdirs` (the default), an error naming it otherwise.
pub(crate) fn prepare_parent(tool: &str, path: &Path, createdirs: bool) -> Result<()> {
    let Some(d) = path.parent().filter(|d| !d.as_os_str().is_empty()) else {
        return Ok(());
    };
    if d.is_dir() {
        return Ok(());
    }
    if !createdirs {
        return Err(Error::Run(format!(
            "{tool}: the output folder {} does not exist (-createdirs:0)",
            d.display()
        )));
    }
    std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))
}

/// `name` as a file of extension `ext`: as given when it ends in `.ext` (in any case), else
/// with `.ext` added (`-savecsv out/Force` writes `out/Force.csv`).
pub(crate) fn with_ext(name: &str, ext: &str) -> std::path::PathBuf {
    if name.to_ascii_lowercase().ends_with(&format!(".{ext}")) {
        std::path::PathBuf::from(name)
    } else {
        std::path::PathBuf::from(format!("{name}.{ext}"))
    }
}

/// `name` without a final `.ext`: the prefix of a tool's files (`-savevtk out/Part.vtk`
/// writes `out/Part_XXXX.vtk`).
pub(crate) fn without_ext(name: &str, ext: &str) -> std::path::PathBuf {
    let dotted = format!(".{ext}");
    std::path::PathBuf::from(name.strip_suffix(dotted.as_str()).unwrap_or(name))
}

/// The standard options every tool takes: `-h` (its usage) and `-ver`.
pub(crate) fn help_or_version(tool: Tool, cl: &flags::CommandLine, usage: &str) -> bool {
    if cl.has("h") {
        println!("{usage}");
        return true;
    }
    if cl.has("ver") {
        println!("{} {}", tool.name(), crate::output::part::APP_NAME);
        return true;
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn program_names_select_tools() {
        for (name, tool) in [
            ("/opt/dsph/bin/GenCase_linux64", Tool::GenCase),
            ("DualSPHysics5.4CPU_linux64", Tool::DualSPHysics),
            ("DualSPHysics5.4_linux64", Tool::DualSPHysics),
            ("PartVTKOut_linux64", Tool::PartVtkOut),
            ("PartVTK_win64.exe", Tool::PartVtk),
            ("MeasureTool_linux64", Tool::MeasureTool),
            ("BIFileInfo_linux64", Tool::BiFileInfo),
        ] {
            assert_eq!(Tool::from_program(name), Some(tool), "{name}");
        }
        assert_eq!(Tool::from_program("/usr/bin/sphyrna"), None);
        assert_eq!(Tool::from_name("partvtkout"), Some(Tool::PartVtkOut));
        for e in EXECUTABLES {
            assert!(Tool::from_program(e).is_some(), "{e}");
        }
    }
}
