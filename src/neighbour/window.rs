//! The cell window of the GPU neighbour search: the box of cells of the full grid that holds
//! the fluid, as DualSPHysics fits its cell domain to the particles each step. Cells outside
//! it hold no fluid and no boundary particle within reach of the fluid, so the per-cell work
//! of a sort (count, scan, order within cells) runs over the window only: in the 2-D dam break
//! the fluid column fills a sixth of the tank's cells.
//!
//! The window is aligned to the full grid, so a particle's cell, its cell-relative position
//! and the order of the particles are the same as without it; only the indexing of the cells
//! changes. The fluid's extent is measured at each sort and used at the next one, so the
//! window keeps a margin of the support plus the largest move between two sorts, and some
//! slack so that it does not change (which re-sorts the boundary) at every step.

/// A box of cells: first cell `off` and `n` cells per axis, in full-grid cells.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CellWindow {
    pub off: [i32; 3],
    pub n: [i32; 3],
}

impl CellWindow {
    /// The whole grid of `full` cells per axis.
    pub fn full(full: [usize; 3]) -> Self {
        CellWindow {
            off: [0; 3],
            n: full.map(|v| v as i32),
        }
    }
    pub fn ncells(&self) -> usize {
        self.n.iter().map(|&v| v as usize).product()
    }
    /// Whether the box of cells `lo..=hi` lies inside.
    pub fn contains(&self, lo: [i32; 3], hi: [i32; 3]) -> bool {
        (0..3).all(|a| lo[a] >= self.off[a] && hi[a] < self.off[a] + self.n[a])
    }
    /// Whether the fluid extent `lo..=hi` grown by `margin` cells (cut to the grid of `full`
    /// cells) lies inside.
    pub fn holds(&self, lo: [i32; 3], hi: [i32; 3], full: [usize; 3], margin: i32) -> bool {
        let top = full.map(|v| v as i32 - 1);
        let lo = std::array::from_fn(|a| (lo[a] - margin).max(0));
        let hi = std::array::from_fn(|a| (hi[a] + margin).min(top[a]));
        self.contains(lo, hi)
    }
}

/// How far the window reaches beyond the fluid, in cells.
#[derive(Debug, Clone, Copy)]
pub struct WindowMargins {
    /// The support plus the largest move between two sorts, rounded up, plus one.
    pub margin: i32,
    /// Room to grow before the window must change.
    pub slack: i32,
}

impl WindowMargins {
    /// Cells of edge `cell`, support `support` (2h), moves of at most `max_move` between two
    /// sorts (a particle moving farther is excluded), slack `slack` cells.
    pub fn new(cell: f64, support: f64, max_move: f64, slack: i32) -> Self {
        WindowMargins {
            margin: ((support + max_move) / cell).ceil() as i32 + 1,
            slack,
        }
    }
}

/// The fluid's extent in full-grid cells (`lo`, `hi` inclusive) as measured by the sort
/// kernel, or `None` when the fluid is empty (`lo > hi`).
pub fn extent(bbox: [i32; 6]) -> Option<([i32; 3], [i32; 3])> {
    let lo = [bbox[0], bbox[1], bbox[2]];
    let hi = [bbox[3], bbox[4], bbox[5]];
    (0..3).all(|a| lo[a] <= hi[a]).then_some((lo, hi))
}

/// The window for a fluid extent: the extent grown by margin and slack, cut to the grid.
pub fn fit(lo: [i32; 3], hi: [i32; 3], full: [usize; 3], m: WindowMargins) -> CellWindow {
    let grow = m.margin + m.slack;
    let top = full.map(|v| v as i32 - 1);
    let off = std::array::from_fn(|a| (lo[a] - grow).clamp(0, top[a]));
    let n = std::array::from_fn(|a| (hi[a] + grow).clamp(0, top[a]) - off[a] + 1);
    CellWindow { off, n }
}

/// The window to use for the next sort: `current` while it holds the extent with its margin
/// and is at most twice the size of a fitted one; else a fitted one. `None`: keep `current`.
pub fn refit(
    current: CellWindow,
    lo: [i32; 3],
    hi: [i32; 3],
    full: [usize; 3],
    m: WindowMargins,
) -> Option<CellWindow> {
    let fitted = fit(lo, hi, full, m);
    if current.holds(lo, hi, full, m.margin) && current.ncells() <= 2 * fitted.ncells() {
        None
    } else {
        (fitted != current).then_some(fitted)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const FULL: [usize; 3] = [400, 1, 300];
    const M: WindowMargins = WindowMargins {
        margin: 4,
        slack: 8,
    };

    #[test]
    fn fitted_window_holds_the_extent_with_margin_and_slack_cut_to_the_grid() {
        let w = fit([10, 0, 0], [100, 0, 200], FULL, M);
        assert_eq!(w.off, [0, 0, 0]);
        assert_eq!(w.n, [113, 1, 213]);
        let w = fit([200, 0, 50], [220, 0, 60], FULL, M);
        assert_eq!(w.off, [188, 0, 38]);
        assert_eq!(w.n, [45, 1, 35]);
        assert!(w.contains([200, 0, 50], [220, 0, 60]));
        let w = fit([390, 0, 290], [399, 0, 299], FULL, M);
        assert_eq!(w.off[0] + w.n[0], 400);
        assert_eq!(w.off[2] + w.n[2], 300);
    }

    #[test]
    fn window_changes_only_when_the_fluid_nears_its_edge_or_it_is_too_big() {
        let w = fit([100, 0, 100], [120, 0, 140], FULL, M);
        // Moves within the slack keep it.
        assert_eq!(refit(w, [95, 0, 96], [125, 0, 144], FULL, M), None);
        // Closer to an edge than the margin: a new window that holds the fluid.
        let lo = [90, 0, 100];
        let hi = [120, 0, 140];
        let n = refit(w, lo, hi, FULL, M).expect("refit");
        assert!(n.holds(lo, hi, FULL, M.margin) && !w.holds(lo, hi, FULL, M.margin));
        // A fluid much smaller than the window: shrink.
        let s = refit(w, [110, 0, 110], [111, 0, 111], FULL, M).expect("shrink");
        assert!(s.ncells() < w.ncells());
    }

    #[test]
    fn empty_fluid_has_no_extent() {
        assert_eq!(extent([i32::MAX, i32::MAX, i32::MAX, -1, -1, -1]), None);
        assert_eq!(extent([1, 0, 2, 3, 0, 4]), Some(([1, 0, 2], [3, 0, 4])));
    }

    #[test]
    fn margin_covers_support_and_move() {
        // cells of h, support 2h, moves up to 0.9 * 2h: ceil(3.8) + 1 = 5 cells.
        let m = WindowMargins::new(1.0, 2.0, 1.8, 16);
        assert_eq!(m.margin, 5);
    }
}
