//! TracerParts: the trajectories of chosen particles through the Part files of `-dirdata DIR`
//! (or `-dirin`), from `-first:` to `-last:`.
//!
//! The particles are chosen in the first Part file read: those that pass the filters
//! (`-onlytype:`, `-onlymk:`, `-onlyid:`, `-onlypos:`, as PartVTK's), and, with
//! `-nearpartsdef:` (points as MeasureTool's `-pointsdef:`: `pt=x:y:z`, `ptls[...]`,
//! `ptels[...]`), only the one nearest each point, within `-nearpartsdist:` (2h by default);
//! a particle nearest several points is traced once. `-savevtk PREFIX` writes, for each
//! PART, `PREFIX_XXXX.vtk`: one polyline a traced particle still in the run, through its
//! positions at the last `-tailsize:` PARTs and this one (all PARTs so far with 0, the
//! default), with the point arrays `Idp` and `Vel`. A particle excluded from the run drops out
//! of the files from the PART it is missing in.

use super::flags::{Arity, CommandLine, FlagSpec, parse, spec};
use super::measuretool::points_def;
use super::partvtk::{
    Input, Selection, apply_filter, apply_input, input_files, read_head, require_input, specs,
};
use super::{Tool, help_or_version, prepare_parent, without_ext};
use crate::backend::Snapshot;
use crate::error::{Error, Result};
use crate::output::vtk::{PolyCells, VtkArray, write_polydata};
use crate::post::PartData;
use std::collections::{HashMap, VecDeque};
use std::path::{Path, PathBuf};

const TOOL: &str = "TracerParts";

/// The tool's own options (after `partvtk::INPUT`).
const OWN: &[FlagSpec] = &[
    spec("onlymk", Arity::Value),
    spec("onlyid", Arity::Value),
    spec("onlytype", Arity::Value),
    spec("nearpartsdef", Arity::Value),
    spec("nearpartsdist", Arity::Value),
    spec("tailsize", Arity::Value),
    spec("savevtk", Arity::Next),
];

const USAGE: &str = "  TracerParts <options>

  Input:    -dirdata <dir> (or -dirin), -first:<int>, -last:<int>
  Choice:   -onlytype:, -onlymk:, -onlyid:, -onlypos:xmin:ymin:zmin:xmax:ymax:zmax (as PartVTK),
            -nearpartsdef:pt=x:y:z,ptls[x=x0:dx:nx,...],ptels[x=x0:dx:xf,...] (the particle
            nearest each point), -nearpartsdist:<float> (2h)
  Output:   -savevtk <prefix> (a polyline a particle), -tailsize:<int> (PARTs of tail; 0 all),
            -createdirs:<0/1>
  Not supported by sphyrna (an error): -opt, -csvsep:1";

/// A TracerParts command line.
#[derive(Debug, Clone, PartialEq)]
pub struct TracerArgs {
    pub input: Input,
    pub sel: Selection,
    pub near: Option<Vec<[f64; 3]>>,
    pub near_dist: Option<f64>,
    pub tail: usize,
    pub vtk: PathBuf,
}

/// The TracerParts command line of `cl`.
pub fn parse_args(cl: &CommandLine) -> Result<TracerArgs> {
    let mut input = Input {
        createdirs: true,
        ..Default::default()
    };
    let mut sel = Selection::default();
    let (mut near, mut near_dist, mut tail, mut vtk) = (None, None, 0usize, None);
    for f in &cl.flags {
        if apply_input(TOOL, f, &mut input)? {
            continue;
        }
        match f.name {
            "onlytype" | "onlymk" | "onlyid" | "onlypos" => {
                apply_filter(TOOL, f, &mut sel)?;
            }
            "nearpartsdef" => near = Some(points_def(TOOL, f)?),
            "nearpartsdist" => {
                let d: f64 = f.number(TOOL)?;
                if !(d.is_finite() && d > 0.0) {
                    return Err(f.error(TOOL, "the distance must be positive"));
                }
                near_dist = Some(d);
            }
            "tailsize" => tail = f.number(TOOL)?,
            "savevtk" => vtk = Some(without_ext(f.arg(), "vtk")),
            _ => return Err(f.unsupported(TOOL, "")),
        }
    }
    require_input(TOOL, cl, &input, USAGE)?;
    let vtk = vtk.ok_or_else(|| Error::Run(format!("{TOOL}: no output: -savevtk <prefix>")))?;
    Ok(TracerArgs {
        input,
        sel,
        near,
        near_dist,
        tail,
        vtk,
    })
}

/// Parses and checks a TracerParts command line (`super::check`).
pub fn check(args: &[String]) -> Result<()> {
    parse_args(&parse(TOOL, &specs(OWN), args)?).map(|_| ())
}

/// The ids of the particles nearest each of `points` among the candidates `keep` of `s`,
/// within `dist` (squared distance `<= dist^2`), each id once, in the order of the points.
pub fn nearest_ids(s: &Snapshot, keep: &[usize], points: &[[f64; 3]], dist: f64) -> Vec<u32> {
    let mut ids = Vec::new();
    for p in points {
        let best = keep
            .iter()
            .map(|&i| {
                let q = s.pos[i];
                let d2: f64 = (0..3).map(|k| (q[k] - p[k]).powi(2)).sum();
                (d2, i)
            })
            .filter(|&(d2, _)| d2 <= dist * dist)
            .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        if let Some((_, i)) = best
            && !ids.contains(&s.idp[i])
        {
            ids.push(s.idp[i]);
        }
    }
    ids
}

/// A traced particle at one PART: its position and velocity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrailPoint {
    pub pos: [f64; 3],
    pub vel: [f32; 3],
}

/// A traced particle's id and its trail, oldest point first.
pub type Trail = (u32, Vec<TrailPoint>);

/// The positions and velocities of the traced particles over the PARTs read so far.
pub struct Trails {
    ids: Vec<u32>,
    /// Per traced particle: (PART index, point), oldest first.
    hist: Vec<VecDeque<(usize, TrailPoint)>>,
    tail: usize,
}

impl Trails {
    pub fn new(ids: Vec<u32>, tail: usize) -> Self {
        let hist = ids.iter().map(|_| VecDeque::new()).collect();
        Trails { ids, hist, tail }
    }

    /// Adds PART number `k` (0 for the first read) of `s`; returns, for each traced particle
    /// present in it, its id and its trail (the last `tail` PARTs and this one).
    pub fn push(&mut self, k: usize, s: &Snapshot) -> Vec<Trail> {
        let at: HashMap<u32, usize> = s.idp.iter().enumerate().map(|(i, &id)| (id, i)).collect();
        let mut out = Vec::new();
        for (id, h) in self.ids.iter().zip(&mut self.hist) {
            let Some(&i) = at.get(id) else {
                continue;
            };
            h.push_back((
                k,
                TrailPoint {
                    pos: s.pos[i],
                    vel: s.vel[i],
                },
            ));
            if self.tail > 0 {
                while h.front().is_some_and(|e| e.0 + self.tail < k) {
                    h.pop_front();
                }
            }
            out.push((*id, h.iter().map(|e| e.1).collect()));
        }
        out
    }
}

/// TracerParts on `args`.
pub fn run(args: &[String]) -> Result<()> {
    let cl = parse(TOOL, &specs(OWN), args)?;
    if help_or_version(Tool::TracerParts, &cl, USAGE) {
        return Ok(());
    }
    let a = parse_args(&cl)?;
    let (dir, files) = input_files(TOOL, &a.input)?;
    let head = read_head(&dir)?;
    prepare_parent(TOOL, &a.vtk, a.input.createdirs)?;
    let mut trails: Option<Trails> = None;
    for (k, f) in files.iter().enumerate() {
        let pd = PartData::read(f)?;
        let trails = match &mut trails {
            Some(t) => t,
            None => trails.insert(Trails::new(choose(&a, &pd, &head)?, a.tail)),
        };
        let lines = trails.push(k, &pd.snap);
        write_trails(&a.vtk, pd.cpart, &lines)?;
        println!("  {} (t = {} s)", f.display(), pd.time);
    }
    Ok(())
}

/// The ids that the filters and `-nearpartsdef:` choose in the first PART read.
fn choose(a: &TracerArgs, pd: &PartData, head: &super::partvtk::Head) -> Result<Vec<u32>> {
    let s = &pd.snap;
    let keep = a.sel.kept_in(pd, head);
    let ids = match &a.near {
        Some(points) => nearest_ids(s, &keep, points, a.near_dist.unwrap_or(2.0 * pd.h)),
        None => keep.iter().map(|&i| s.idp[i]).collect(),
    };
    if ids.is_empty() {
        return Err(Error::Run(format!(
            "{TOOL}: no particle of PART {} is chosen by the filters and points",
            pd.cpart
        )));
    }
    println!("  Traced particles: {}", ids.len());
    Ok(ids)
}

fn write_trails(prefix: &Path, cpart: u32, lines: &[Trail]) -> Result<()> {
    let (mut pos, mut vel, mut idp, mut cells) = (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    for (id, trail) in lines {
        let first = pos.len() as u32;
        for p in trail {
            pos.push(p.pos);
            vel.push(p.vel);
            idp.push(*id);
        }
        cells.push((first..pos.len() as u32).collect::<Vec<u32>>());
    }
    let path = PathBuf::from(format!("{}_{cpart:04}.vtk", prefix.display()));
    write_polydata(
        &path,
        "sphyrna particle trajectories (TracerParts)",
        &pos,
        PolyCells::Lines(&cells),
        &[VtkArray::u32("Idp", &idp), VtkArray::vec3("Vel", &vel)],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Result<TracerArgs> {
        let w: Vec<String> = s.split_whitespace().map(String::from).collect();
        parse_args(&parse(TOOL, &specs(OWN), &w)?)
    }

    #[test]
    fn the_example_scripts_command_lines() {
        let a = args("-dirdata d -savevtk o/BorderParts -onlytype:-all,+fluid -nearpartsdist:0.02 -nearpartsdef:pt=0.1:0:0.1,pt=0.15:0:0.15,ptels[x=1:0:1,z=0:0.05:2] -tailsize:200").unwrap();
        assert_eq!(a.sel.types, ["fluid"]);
        assert_eq!((a.near_dist, a.tail), (Some(0.02), 200));
        assert_eq!(a.near.as_ref().unwrap().len(), 2 + 41);
        let a = args("-dirin d -savevtk o/C -onlytype:-all,+fluid -onlypos:2:-1:0.05:7:1:1 -nearpartsdist:0.04 -nearpartsdef:ptls[x=3:1:4,z=0.1:0.1:11] -tailsize:40").unwrap();
        assert_eq!(a.sel.pos, Some([2.0, -1.0, 0.05, 7.0, 1.0, 1.0]));
        assert_eq!(a.near.unwrap().len(), 44);
        let e = |s: &str| args(s).unwrap_err().to_string();
        assert!(e("-savevtk o").contains("no input"));
        assert!(e("-dirin d").contains("no output"));
        assert!(e("-dirin d -savevtk o -nearpartsdist:0").contains("'-nearpartsdist:0'"));
        assert!(e("-dirin d -savevtk o -savecsv x").contains("'-savecsv' is not known"));
    }

    fn snap(pos: &[[f64; 3]], ids: &[u32]) -> Snapshot {
        Snapshot {
            idp: ids.to_vec(),
            pos: pos.to_vec(),
            vel: pos.iter().map(|p| p.map(|c| c as f32)).collect(),
            rho: vec![1000.0; pos.len()],
        }
    }

    #[test]
    fn the_nearest_particle_of_each_point_once() {
        let s = snap(
            &[
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [2.0, 0.0, 0.0],
                [2.1, 0.0, 0.0],
            ],
            &[7, 8, 9, 10],
        );
        let keep = [0, 1, 2, 3];
        let pts = [
            [0.1, 0.0, 0.0],
            [0.2, 0.0, 0.0],
            [2.06, 0.0, 0.0],
            [5.0, 0.0, 0.0],
        ];
        // 0.1 and 0.2 both pick id 7; 2.06 picks 10 (0.04 from it); 5.0 has none within 0.5.
        assert_eq!(nearest_ids(&s, &keep, &pts, 0.5), [7, 10]);
        // Only candidates count.
        assert_eq!(nearest_ids(&s, &[1, 2], &pts, 0.5), [9]);
    }

    #[test]
    fn trails_keep_the_last_tailsize_parts_and_drop_excluded_particles() {
        let mut t = Trails::new(vec![5, 6], 2);
        for k in 0..4 {
            let x = k as f64;
            let s = if k < 3 {
                snap(&[[x, 0.0, 0.0], [x, 1.0, 0.0]], &[6, 5])
            } else {
                snap(&[[x, 1.0, 0.0]], &[5])
            };
            let l = t.push(k, &s);
            if k == 2 {
                assert_eq!(l.len(), 2);
                assert_eq!(l[0].0, 5);
                let xs: Vec<f64> = l[0].1.iter().map(|e| e.pos[0]).collect();
                assert_eq!(xs, [0.0, 1.0, 2.0]);
            }
            if k == 3 {
                assert_eq!(l.len(), 1);
                let xs: Vec<f64> = l[0].1.iter().map(|e| e.pos[0]).collect();
                assert_eq!(xs, [1.0, 2.0, 3.0]);
            }
        }
    }
}
