//! The interface of a 2-D two-phase run as a curve: the level 1/2 of one phase's volume
//! fraction, interpolated on a regular grid, traced by marching squares. Its extreme points
//! give the Rayleigh-Taylor spike and bubble tips, its length the interface's stretching, and
//! the area between the curves of two runs (the symmetric difference of the phase regions)
//! measures how far apart two resolutions are when no digitised reference exists
//! (validation.md §8).

use crate::error::{Error, Result};
use crate::post::measure::FluidBins;
use crate::post::{PartData, PhaseEos, part_files};
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// A regular grid of nodes (x0 + i cell, z0 + k cell), i < nx, k < nz, in the x-z plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Grid {
    pub x0: f64,
    pub z0: f64,
    pub cell: f64,
    pub nx: usize,
    pub nz: usize,
}

impl Grid {
    /// The grid of spacing `cell` over the bounding box of the fluid particles of `pd`.
    pub fn over_fluid(pd: &PartData, cell: f64) -> Grid {
        let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
        for (p, &id) in pd.snap.pos.iter().zip(&pd.snap.idp) {
            if (id as u64) >= pd.id_limits[2] {
                for (d, c) in [0, 2].into_iter().enumerate() {
                    lo[d] = lo[d].min(p[c]);
                    hi[d] = hi[d].max(p[c]);
                }
            }
        }
        let n = |d: usize| ((hi[d] - lo[d]) / cell).floor() as usize + 1;
        Grid {
            x0: lo[0],
            z0: lo[1],
            cell,
            nx: n(0),
            nz: n(1),
        }
    }
    fn node(&self, i: usize, k: usize) -> (f64, f64) {
        (
            self.x0 + i as f64 * self.cell,
            self.z0 + k as f64 * self.cell,
        )
    }
}

/// Volume fraction of one phase on the nodes of a grid (NaN outside the fluid), row-major in
/// x (index i + nx k).
#[derive(Debug, Clone)]
pub struct PhaseField {
    pub grid: Grid,
    pub c: Vec<f64>,
}

impl PhaseField {
    /// The field c(x, z) of a given function at the nodes of `grid` (an exact interface to
    /// compare a run with, as `area_between` does).
    pub fn from_fn(grid: Grid, c: impl Fn(f64, f64) -> f64) -> PhaseField {
        let mut v = Vec::with_capacity(grid.nx * grid.nz);
        for k in 0..grid.nz {
            for i in 0..grid.nx {
                let (x, z) = grid.node(i, k);
                v.push(c(x, z));
            }
        }
        PhaseField { grid, c: v }
    }
}

/// Kernel sum below which a node is taken to lie outside the fluid: a node on the edge of the
/// fluid sees about half the kernel's support filled.
const FLUID_SUPPORT_MIN: f64 = 0.25;

/// Shepard interpolation of the indicator of `phase` at the grid nodes,
/// C(x) = sum_j V_j chi_j W(x - x_j, h) / sum_j V_j W(x - x_j, h) over the fluid particles j
/// (V_j = m_j / rho_j, Wendland C2 with the run's h; Monaghan 1992, ARAA 30:543, eq. 2.4 with
/// the Shepard normalisation), the kernel sum of [`FluidBins`] that `sphyrna measure` uses.
/// Its level 1/2 is the interface, within a kernel width of the particles' phase boundary and
/// free of the lattice's staircase. The phases (and the per-phase masses) are those of
/// `pd.phases`; without them every fluid particle is of phase 0.
pub fn phase_fraction(pd: &PartData, phase: u8, grid: Grid) -> PhaseField {
    let bins = FluidBins::new(pd);
    let phase_of = |j: usize| {
        pd.phases
            .as_ref()
            .map_or(0, |e| e.phase_of_id[pd.snap.idp[j] as usize])
    };
    // The nodes lie in the particles' plane (y of a 2-D run).
    let y = pd.snap.pos.first().map_or(0.0, |p| p[1]);
    let mut c = vec![f64::NAN; grid.nx * grid.nz];
    for k in 0..grid.nz {
        for i in 0..grid.nx {
            let (x, z) = grid.node(i, k);
            let (mut num, mut den) = (0.0, 0.0);
            bins.for_each(&[x, y, z], |j, vw| {
                den += vw;
                if phase_of(j) == phase {
                    num += vw;
                }
            });
            if den >= FLUID_SUPPORT_MIN {
                c[i + grid.nx * k] = num / den;
            }
        }
    }
    PhaseField { grid, c }
}

/// A straight piece of the interface, (x1, z1) to (x2, z2).
pub type Segment = [f64; 4];

/// The level `level` of a field by marching squares (Lorensen & Cline 1987, in 2-D): in each
/// grid cell with four defined corners, the crossings of the level on the cell's edges are
/// found by linear interpolation and joined; the two saddle configurations are resolved by the
/// mean of the four corners.
pub fn contour(f: &PhaseField, level: f64) -> Vec<Segment> {
    let g = f.grid;
    let mut segs = Vec::new();
    if g.nx < 2 || g.nz < 2 {
        return segs;
    }
    for k in 0..g.nz - 1 {
        for i in 0..g.nx - 1 {
            // Corners counter-clockwise from (i, k): 0 (i,k), 1 (i+1,k), 2 (i+1,k+1), 3 (i,k+1).
            let idx = [(i, k), (i + 1, k), (i + 1, k + 1), (i, k + 1)];
            let v = idx.map(|(a, b)| f.c[a + g.nx * b]);
            if v.iter().any(|x| x.is_nan()) {
                continue;
            }
            let pos = idx.map(|(a, b)| g.node(a, b));
            let inside = v.map(|x| x >= level);
            // Crossing on edge e (corner e to corner e+1), when the corners differ.
            let cross = |e: usize| -> Option<(f64, f64)> {
                let (a, b) = (e, (e + 1) % 4);
                if inside[a] == inside[b] {
                    return None;
                }
                let s = (level - v[a]) / (v[b] - v[a]);
                Some((
                    pos[a].0 + s * (pos[b].0 - pos[a].0),
                    pos[a].1 + s * (pos[b].1 - pos[a].1),
                ))
            };
            let edges: Vec<(usize, (f64, f64))> =
                (0..4).filter_map(|e| cross(e).map(|p| (e, p))).collect();
            match edges.len() {
                2 => segs.push([edges[0].1.0, edges[0].1.1, edges[1].1.0, edges[1].1.1]),
                4 => {
                    // Saddle: corners 0 and 2 on one side, 1 and 3 on the other. If the
                    // centre is on corner 0's side, 0 and 2 connect through the cell and the
                    // curves cut off corners 1 and 3; otherwise they cut off 0 and 2.
                    let centre_in = v.iter().sum::<f64>() / 4.0 >= level;
                    let p = |e: usize| edges[e].1;
                    let pairs = if centre_in == inside[0] {
                        // cut off corner 1 (edges 0, 1) and corner 3 (edges 2, 3)
                        [(0, 1), (2, 3)]
                    } else {
                        // cut off corner 0 (edges 3, 0) and corner 2 (edges 1, 2)
                        [(3, 0), (1, 2)]
                    };
                    for (a, b) in pairs {
                        segs.push([p(a).0, p(a).1, p(b).0, p(b).1]);
                    }
                }
                _ => {}
            }
        }
    }
    segs
}

/// Total length of a set of segments.
pub fn length(segs: &[Segment]) -> f64 {
    segs.iter()
        .map(|s| ((s[2] - s[0]).powi(2) + (s[3] - s[1]).powi(2)).sqrt())
        .sum()
}

/// Lowest and highest z on the curve: for heavy fluid above light, the spike tip and the
/// bubble tip.
pub fn z_extent(segs: &[Segment]) -> (f64, f64) {
    segs.iter()
        .flat_map(|s| [s[1], s[3]])
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
            (lo.min(z), hi.max(z))
        })
}

/// Area where the two fields lie on different sides of `level` (the symmetric difference of
/// the two phase regions), counted over the nodes where both are defined, each node standing
/// for a cell of area cell^2. Divided by the interface length it is the mean distance between
/// the two interfaces. The fields must share one grid.
pub fn area_between(a: &PhaseField, b: &PhaseField, level: f64) -> Result<f64> {
    if a.grid != b.grid {
        return Err(Error::Run(
            "the two phase fields are on different grids".into(),
        ));
    }
    let n =
        a.c.iter()
            .zip(&b.c)
            .filter(|(x, y)| !x.is_nan() && !y.is_nan() && ((**x >= level) != (**y >= level)))
            .count();
    Ok(n as f64 * a.grid.cell * a.grid.cell)
}

/// The Part files of a two-phase run and its phase table, for interface fields at given
/// times.
pub struct RunInterface {
    pub out: PathBuf,
    eos: Arc<PhaseEos>,
    files: Vec<PathBuf>,
}

impl RunInterface {
    /// Opens OUTDIR of a two-phase run: its Part files and the GenCase copy that `sphyrna run`
    /// writes there (phases and masses).
    pub fn open(out: &Path) -> Result<RunInterface> {
        let eos = PhaseEos::from_outdir(out)?.ok_or_else(|| {
            Error::Run(format!(
                "{}: no two-phase case copy (Name.xml + Name.bi4 with <properties>) in the output directory",
                out.display()
            ))
        })?;
        Ok(RunInterface {
            out: out.to_path_buf(),
            eos,
            files: part_files(out)?,
        })
    }

    /// For each of `times`, the Part file whose time is nearest (the earlier one on a tie,
    /// the first file for a time before it, the last for a time after it), read in one pass
    /// over the files up to the latest time asked for.
    pub fn parts_near(&self, times: &[f64]) -> Result<Vec<PartData>> {
        let mut order: Vec<usize> = (0..times.len()).collect();
        order.sort_by(|&a, &b| times[a].total_cmp(&times[b]));
        let mut found: Vec<Option<PartData>> = vec![None; times.len()];
        let mut next = 0;
        let mut prev: Option<PartData> = None;
        for f in &self.files {
            if next == order.len() {
                break;
            }
            let pd = PartData::read(f)?;
            if !pd.data2d {
                return Err(Error::Run(format!(
                    "{}: the interface is traced for 2-D runs only",
                    self.out.display()
                )));
            }
            // The times this file reaches take it or the file before, whichever is nearer.
            while next < order.len() && pd.time >= times[order[next]] {
                let t = times[order[next]];
                let pick = match &prev {
                    Some(p) if (t - p.time).abs() <= (pd.time - t).abs() => p,
                    _ => &pd,
                };
                found[order[next]] = Some(pick.clone());
                next += 1;
            }
            prev = Some(pd);
        }
        let last =
            prev.ok_or_else(|| Error::Run(format!("{}: no Part file", self.out.display())))?;
        Ok(found
            .into_iter()
            .map(|pd| {
                let mut pd = pd.unwrap_or_else(|| last.clone());
                pd.phases = Some(self.eos.clone());
                pd
            })
            .collect())
    }

    /// The Part file whose time is nearest `time` (see [`RunInterface::parts_near`]).
    pub fn part_near(&self, time: f64) -> Result<PartData> {
        Ok(self.parts_near(&[time])?.remove(0))
    }

    /// The heavy (densest) phase's volume fraction of a Part file of this run on `grid`.
    pub fn heavy_fraction(&self, pd: &PartData, grid: Grid) -> PhaseField {
        phase_fraction(pd, self.eos.densest, grid)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The field of a disc of radius r about (cx, cz): 1 inside, 0 outside, linear over
    /// one cell across the rim (a smoothed indicator, as the Shepard field is).
    fn disc(g: Grid, cx: f64, cz: f64, r: f64) -> PhaseField {
        PhaseField::from_fn(g, |x, z| {
            let d = ((x - cx).powi(2) + (z - cz).powi(2)).sqrt() - r;
            (0.5 - d / g.cell).clamp(0.0, 1.0)
        })
    }

    fn grid(cell: f64) -> Grid {
        let n = (1.0 / cell).round() as usize + 1;
        Grid {
            x0: 0.0,
            z0: 0.0,
            cell,
            nx: n,
            nz: n,
        }
    }

    #[test]
    fn contour_of_a_disc_has_its_perimeter_and_extent() {
        let f = disc(grid(0.01), 0.5, 0.5, 0.3);
        let s = contour(&f, 0.5);
        let len = length(&s);
        let exact = 2.0 * std::f64::consts::PI * 0.3;
        assert!((len / exact - 1.0).abs() < 2e-3, "length {len} vs {exact}");
        let (lo, hi) = z_extent(&s);
        assert!(
            (lo - 0.2).abs() < 1e-3 && (hi - 0.8).abs() < 1e-3,
            "{lo} {hi}"
        );
    }

    #[test]
    fn area_between_two_discs_is_the_annulus() {
        let g = grid(0.0025);
        let a = disc(g, 0.5, 0.5, 0.30);
        let b = disc(g, 0.5, 0.5, 0.32);
        let area = area_between(&a, &b, 0.5).unwrap();
        let exact = std::f64::consts::PI * (0.32f64.powi(2) - 0.30f64.powi(2));
        assert!((area / exact - 1.0).abs() < 0.02, "area {area} vs {exact}");
        // Mean distance = area / length: the 0.02 gap.
        let d = area / length(&contour(&a, 0.5));
        assert!((d - 0.02).abs() < 1e-3, "{d}");
        assert_eq!(area_between(&a, &a, 0.5).unwrap(), 0.0);
    }

    #[test]
    fn undefined_nodes_carry_no_contour_and_no_area() {
        let g = grid(0.01);
        let mut a = disc(g, 0.5, 0.5, 0.3);
        let b = disc(g, 0.5, 0.5, 0.35);
        for v in a.c.iter_mut() {
            *v = f64::NAN;
        }
        assert!(contour(&a, 0.5).is_empty());
        assert_eq!(area_between(&a, &b, 0.5).unwrap(), 0.0);
        let other = Grid { cell: 0.02, ..g };
        assert!(area_between(&b, &disc(other, 0.5, 0.5, 0.3), 0.5).is_err());
    }

    #[test]
    fn saddle_cells_give_two_segments() {
        // One cell, corners 0 and 2 inside: two crossings per pair of edges.
        let g = Grid {
            x0: 0.0,
            z0: 0.0,
            cell: 1.0,
            nx: 2,
            nz: 2,
        };
        let f = PhaseField {
            grid: g,
            c: vec![1.0, 0.0, 0.0, 1.0],
        };
        // c[i + nx k]: (0,0)=1, (1,0)=0, (0,1)=0, (1,1)=1; centre mean 0.5 -> inside.
        let s = contour(&f, 0.5);
        assert_eq!(s.len(), 2);
        // Inside corners connect: the segments cut off corners (1,0) and (0,1), each of
        // length sqrt(0.5).
        assert!((length(&s) - 2.0 * 0.5f64.sqrt()).abs() < 1e-12);
    }
}
