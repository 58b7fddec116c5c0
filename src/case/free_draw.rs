//! GenCase's free drawing (`setfrdrawmode auto="true"`): particles placed on the shape itself
//! at a spacing of about dp, not on the lattice's nodes (the mDBC examples 06 and 08 draw the
//! sloping floors of their tanks so, 07 its tank and piston).
//!
//! GenCase draws a free shape on the lattice as well, so that a later `fillbox` stops at it;
//! those nodes are then replaced by the free particles ("Updating grid-points with
//! free-particles"). What the free particles of a shape are, as GenCase 5.0's counts and
//! particle limits give them (`scripts/gencase-parity.sh`):
//! - along a segment of length L, round(L / dp) equal intervals (one at least) and the
//!   points between them, both ends included, each corner of a polyline once (06_WaveTank:
//!   553 a layer, 1,659 for three; 08_FloatingWaves: 3,113 for four, its deepest layer one
//!   more, the miter of its corner lengthening its slope to 527.52 dp);
//! - over a sheet swept by a segment, the product of the two divisions;
//! - in a box, the nodes of its own lattice from its first corner, round(size / dp)
//!   intervals a side (07's piston: 6 x 39 x 49 = 11,466);
//! - a free particle out of the lattice's domain is dropped ("Checking free-particles
//!   according grid-points"), and so is one nearer than dp/2 to one drawn before it
//!   ("Removing overlaped free-particles": the corners two sheets share).

use std::collections::HashMap;

/// The points dividing the segment a-b into `divisions(|b - a|, dp)` equal intervals, `a`
/// included, `b` only with `last`.
fn segment_points(a: [f64; 3], b: [f64; 3], dp: f64, last: bool, out: &mut Vec<[f64; 3]>) {
    let n = divisions(crate::vec3::norm(crate::vec3::sub(b, a)), dp);
    let end = if last { n } else { n - 1 };
    for i in 0..=end {
        let t = i as f64 / n as f64;
        out.push(std::array::from_fn(|k| a[k] + t * (b[k] - a[k])));
    }
}

/// How many equal intervals of about `dp` a length takes: round(len / dp), one at least.
pub fn divisions(len: f64, dp: f64) -> usize {
    ((len / dp).round() as usize).max(1)
}

/// The free particles along a polyline: each segment in `divisions` equal intervals, every
/// corner once.
pub fn polyline_points(line: &[[f64; 3]], dp: f64) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    let segments = line.len().saturating_sub(1);
    for (s, w) in line.windows(2).enumerate() {
        segment_points(w[0], w[1], dp, s + 1 == segments, &mut out);
    }
    out
}

/// The free particles of the sheet that the polyline `line` sweeps along `e`: each segment's
/// quadrilateral as the grid of its divisions along the segment and along `e` (the corner
/// lines two segments share appear twice; `without_overlaps` keeps one).
pub fn sheet_points(line: &[[f64; 3]], e: [f64; 3], dp: f64) -> Vec<[f64; 3]> {
    let across = polyline_points(&[[0.0; 3], e], dp);
    let mut out = Vec::new();
    for w in line.windows(2) {
        let mut along = Vec::new();
        segment_points(w[0], w[1], dp, true, &mut along);
        for d in &across {
            out.extend(
                along
                    .iter()
                    .map(|p| -> [f64; 3] { std::array::from_fn(|k| p[k] + d[k]) }),
            );
        }
    }
    out
}

/// Which nodes of a box's own lattice are drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BoxPart {
    /// Every node (a solid box).
    All,
    /// The nodes strictly inside (a solid box drawn in mode solid).
    Interior,
    /// The nodes on the faces named (`[axis][min, max]`).
    Faces([[bool; 2]; 3]),
}

/// The free particles of the box `lo`-`hi`: the nodes of its own lattice, from `lo` in
/// round(size / dp) equal intervals a side, that `part` keeps. `plane_y` (a 2-D case) keeps
/// the one layer at that y, if the box spans it (none otherwise), and leaves the y faces out.
pub fn box_points(
    lo: [f64; 3],
    hi: [f64; 3],
    part: BoxPart,
    dp: f64,
    plane_y: Option<f64>,
) -> Vec<[f64; 3]> {
    let n: [usize; 3] = std::array::from_fn(|k| divisions(hi[k] - lo[k], dp));
    let at = |k: usize, i: usize| lo[k] + (hi[k] - lo[k]) * i as f64 / n[k] as f64;
    let ys: Vec<(usize, f64)> = match plane_y {
        Some(y) if y >= lo[1] - 1e-9 * dp && y <= hi[1] + 1e-9 * dp => vec![(usize::MAX, y)],
        Some(_) => return Vec::new(),
        None => (0..=n[1]).map(|j| (j, at(1, j))).collect(),
    };
    let mut out = Vec::new();
    for i2 in 0..=n[2] {
        for &(i1, y) in &ys {
            for i0 in 0..=n[0] {
                let idx = [i0, i1, i2];
                let keep = match part {
                    BoxPart::All => true,
                    BoxPart::Interior => (0..3)
                        .all(|k| (k == 1 && i1 == usize::MAX) || (idx[k] > 0 && idx[k] < n[k])),
                    BoxPart::Faces(f) => (0..3).any(|k| {
                        !(k == 1 && i1 == usize::MAX)
                            && ((f[k][0] && idx[k] == 0) || (f[k][1] && idx[k] == n[k]))
                    }),
                };
                if keep {
                    out.push([at(0, i0), y, at(2, i2)]);
                }
            }
        }
    }
    out
}

/// The free particles drawn, each with its lattice mark, in the order drawn.
#[derive(Default)]
pub struct FreeParticles {
    pub points: Vec<(u32, [f64; 3])>,
}

impl FreeParticles {
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// Adds the particles `pts` of mark `mark` that `inside` keeps (the lattice's domain).
    pub fn add(&mut self, mark: u32, pts: Vec<[f64; 3]>, inside: impl Fn([f64; 3]) -> bool) {
        self.points
            .extend(pts.into_iter().filter(|&p| inside(p)).map(|p| (mark, p)));
    }
    /// The particles with those nearer than `dp / 2` to one drawn before removed.
    pub fn without_overlaps(self, dp: f64) -> Vec<(u32, [f64; 3])> {
        let tol = 0.5 * dp;
        let cell =
            |p: [f64; 3]| -> [i64; 3] { std::array::from_fn(|k| (p[k] / tol).floor() as i64) };
        let mut grid: HashMap<[i64; 3], Vec<[f64; 3]>> = HashMap::new();
        let mut kept = Vec::with_capacity(self.points.len());
        for (mark, p) in self.points {
            let c = cell(p);
            if !near_any(&grid, c, p, tol) {
                grid.entry(c).or_default().push(p);
                kept.push((mark, p));
            }
        }
        kept
    }
}

/// Whether a point of `grid` (cells of side `tol`) in the 27 cells around `c` is nearer
/// than `tol` to `p`.
fn near_any(grid: &HashMap<[i64; 3], Vec<[f64; 3]>>, c: [i64; 3], p: [f64; 3], tol: f64) -> bool {
    let near = |o: &[f64; 3]| crate::vec3::norm(crate::vec3::sub(*o, p)) < tol * (1.0 - 1e-9);
    (-1..=1).any(|dz| {
        (-1..=1).any(|dy| {
            (-1..=1).any(|dx| {
                grid.get(&[c[0] + dx, c[1] + dy, c[2] + dz])
                    .is_some_and(|list| list.iter().any(near))
            })
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_polyline_takes_rounded_divisions_and_each_corner_once() {
        // 06_WaveTank's floor: 6.5 m and 10.05 m on dp 0.03, 217 + 335 intervals.
        let line = [[-0.5, 0.0, 0.0], [6.0, 0.0, 0.0], [16.0, 0.0, 1.0]];
        let p = polyline_points(&line, 0.03);
        assert_eq!(p.len(), 217 + 335 + 1);
        assert_eq!(p[0], line[0]);
        assert_eq!(p[217], line[1]);
        assert_eq!(*p.last().unwrap(), line[2]);
        let gap = crate::vec3::norm(crate::vec3::sub(p[1], p[0]));
        assert!((gap - 6.5 / 217.0).abs() < 1e-12);
    }

    #[test]
    fn a_short_segment_keeps_both_ends() {
        let p = polyline_points(&[[0.0; 3], [0.001, 0.0, 0.0]], 0.01);
        assert_eq!(p.len(), 2);
    }

    #[test]
    fn a_sheet_is_the_grid_of_its_two_divisions() {
        // An L of 0.1 m + 0.05 m swept 0.04 m on dp 0.01: (11 + 6 - 1) x 5 after the shared
        // corner line is removed.
        let line = [[0.0, 0.0, 0.1], [0.0, 0.0, 0.0], [0.05, 0.0, 0.0]];
        let s = sheet_points(&line, [0.0, 0.04, 0.0], 0.01);
        assert_eq!(s.len(), (11 + 6) * 5);
        let mut f = FreeParticles::default();
        f.add(1, s, |_| true);
        assert_eq!(f.without_overlaps(0.01).len(), (11 + 6 - 1) * 5);
    }

    #[test]
    fn a_free_box_is_its_own_lattice() {
        // 07_WavesCylinder's piston: 0.1 x 0.76 x 0.96 m on dp 0.02.
        let lo = [-0.1, -0.38, 0.02];
        let hi = [0.0, 0.38, 0.98];
        assert_eq!(
            box_points(lo, hi, BoxPart::All, 0.02, None).len(),
            6 * 39 * 49
        );
        assert_eq!(
            box_points(lo, hi, BoxPart::Interior, 0.02, None).len(),
            4 * 37 * 47
        );
        let top = BoxPart::Faces([[false; 2], [false; 2], [false, true]]);
        assert_eq!(box_points(lo, hi, top, 0.02, None).len(), 6 * 39);
        // 2-D: the layer at y = 0 only, its y faces left out.
        assert_eq!(
            box_points(lo, hi, BoxPart::All, 0.02, Some(0.0)).len(),
            6 * 49
        );
        assert_eq!(
            box_points(lo, hi, BoxPart::Interior, 0.02, Some(0.0)).len(),
            4 * 47
        );
        assert!(box_points(lo, hi, BoxPart::All, 0.02, Some(1.0)).is_empty());
        let left = BoxPart::Faces([[true, false], [true, true], [false; 2]]);
        assert_eq!(box_points(lo, hi, left, 0.02, Some(0.0)).len(), 49);
    }

    #[test]
    fn overlaps_keep_the_first_drawn_and_the_domain_cuts() {
        let mut f = FreeParticles::default();
        f.add(
            1,
            vec![
                [0.0; 3],
                [0.004, 0.0, 0.0],
                [0.006, 0.0, 0.0],
                [2.0, 0.0, 0.0],
            ],
            |p| p[0] < 1.0,
        );
        f.add(2, vec![[0.0, 0.0, 0.0049]], |_| true);
        let kept = f.without_overlaps(0.01);
        assert_eq!(kept, vec![(1, [0.0; 3]), (1, [0.006, 0.0, 0.0])]);
    }
}
