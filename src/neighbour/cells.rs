//! Cell grid, counting sort by cell and begin arrays.
//!
//! Cells have the size of the kernel support 2h, so the neighbours of a particle lie in the
//! 3 x 3 (x 3) cells around its own. Particles are kept sorted by the linear cell index
//! `cx + cy nx + cz nx ny`, boundary particles first: the cells of one row in x are then
//! adjacent in memory and each row of the search is one contiguous range (numerics.md B2).

use rayon::prelude::*;

#[derive(Debug, Clone)]
pub struct CellGrid {
    pub min: [f64; 3],
    /// Cell edge across the rows (y and z).
    pub size: f64,
    pub n: [usize; 3],
    /// Cells searched on each side: the support 2h spans `reach` cells.
    pub reach: usize,
    /// Cell edge and reach along x, the rows' axis: `size` and `reach` unless the grid is
    /// finer along x (`with_x_reach`: the GPU's 3-D grid; the CPU's grid keeps one edge).
    pub size_x: f64,
    pub reach_x: usize,
}

impl CellGrid {
    /// A grid of cells of `support / reach` (reach 1: cells of 2h and a 3 x 3 (x 3) search,
    /// DualSPHysics's `CellMode full`; reach 2: cells of h and 5 x 5 (x 5), `half`).
    pub fn new(min: [f64; 3], max: [f64; 3], support: f64, reach: usize, data2d: bool) -> Self {
        let size = support / reach as f64;
        let n = std::array::from_fn(|k| {
            if data2d && k == 1 {
                1
            } else {
                (((max[k] - min[k]) / size).floor() as usize + 1).max(1)
            }
        });
        CellGrid {
            min,
            size,
            n,
            reach,
            size_x: size,
            reach_x: reach,
        }
    }
    /// The same grid with cells of `support / reach_x` along x (the rows of the search), up
    /// to `max_x`: the row ends come closer to the support without more rows.
    pub fn with_x_reach(mut self, max_x: f64, support: f64, reach_x: usize) -> Self {
        self.size_x = support / reach_x as f64;
        self.reach_x = reach_x;
        self.n[0] = (((max_x - self.min[0]) / self.size_x).floor() as usize + 1).max(1);
        self
    }
    /// Cell edge along axis `k`.
    #[inline(always)]
    pub fn edge(&self, k: usize) -> f64 {
        if k == 0 { self.size_x } else { self.size }
    }
    pub fn ncells(&self) -> usize {
        self.n[0] * self.n[1] * self.n[2]
    }
    #[inline(always)]
    pub fn coords(&self, p: &[f64; 3]) -> [usize; 3] {
        std::array::from_fn(|k| {
            let c = ((p[k] - self.min[k]) / self.edge(k)) as isize;
            c.clamp(0, self.n[k] as isize - 1) as usize
        })
    }
    #[inline(always)]
    pub fn key(&self, c: [usize; 3]) -> usize {
        c[0] + self.n[0] * (c[1] + self.n[1] * c[2])
    }
}

/// Sorted order and begin arrays of one particle range (boundary or fluid).
#[derive(Debug, Clone, Default)]
pub struct CellList {
    /// `begin[c]..begin[c+1]` is the range of cell c, as absolute particle indices.
    pub begin: Vec<u32>,
}

impl CellList {
    /// Counting sort of `pos[range]` by cell: returns the permutation (absolute indices, new
    /// order) and fills the begin array. Stable, so ties keep their previous order and a run
    /// is deterministic.
    pub fn sort(
        &mut self,
        grid: &CellGrid,
        pos: impl Fn(usize) -> [f64; 3] + Sync,
        range: std::ops::Range<usize>,
        keys: &mut Vec<u32>,
        perm: &mut Vec<u32>,
    ) {
        let nc = grid.ncells();
        let n = range.len();
        keys.resize(n, 0);
        keys.par_iter_mut()
            .enumerate()
            .for_each(|(i, k)| *k = grid.key(grid.coords(&pos(range.start + i))) as u32);
        self.begin.clear();
        self.begin.resize(nc + 1, 0);
        for &k in keys.iter() {
            self.begin[k as usize + 1] += 1;
        }
        let base = range.start as u32;
        self.begin[0] = base;
        for c in 0..nc {
            self.begin[c + 1] += self.begin[c];
        }
        let mut next: Vec<u32> = self.begin[..nc].to_vec();
        perm.resize(n, 0);
        for (i, &k) in keys.iter().enumerate() {
            let slot = &mut next[k as usize];
            perm[(*slot - base) as usize] = base + i as u32;
            *slot += 1;
        }
    }

    /// Orders each cell's particles in `perm` (a permutation from [`CellList::sort`] of the
    /// range that starts at `base`) by `key` of their old index: with the ids of the
    /// particles, an order that depends on the particles alone and not on their order before
    /// (as the GPU's sort; numerics.md B2), for cases whose sort sees particles come and go
    /// (periodic copies).
    pub fn order_cells_by<K: Ord>(&self, perm: &mut [u32], base: usize, key: impl Fn(u32) -> K) {
        for c in 0..self.begin.len() - 1 {
            let (b, e) = (
                self.begin[c] as usize - base,
                self.begin[c + 1] as usize - base,
            );
            if e - b > 1 {
                perm[b..e].sort_unstable_by_key(|&i| key(i));
            }
        }
    }

    /// Particle index range of the cells `x0..=x1` of row (y, z).
    #[inline(always)]
    pub fn row(&self, grid: &CellGrid, x0: usize, x1: usize, y: usize, z: usize) -> (usize, usize) {
        let r = grid.n[0] * (y + grid.n[1] * z);
        (self.begin[r + x0] as usize, self.begin[r + x1 + 1] as usize)
    }
}

/// The first and last cell coordinates of the search around cell `c`, clamped to the grid.
#[inline(always)]
fn stencil(grid: &CellGrid, c: [usize; 3]) -> ([usize; 3], [usize; 3]) {
    let r = |k: usize| if k == 0 { grid.reach_x } else { grid.reach };
    (
        std::array::from_fn(|k| c[k].saturating_sub(r(k))),
        std::array::from_fn(|k| (c[k] + r(k)).min(grid.n[k] - 1)),
    )
}

/// Calls `f(begin, end)` for each contiguous row range around cell `c` ((2 reach + 1)^2 ranges
/// in 3-D, 2 reach + 1 in 2-D), clamped to the grid.
#[inline(always)]
pub fn for_each_row(
    grid: &CellGrid,
    list: &CellList,
    c: [usize; 3],
    mut f: impl FnMut(usize, usize),
) {
    let ([x0, y0, z0], [x1, y1, z1]) = stencil(grid, c);
    for z in z0..=z1 {
        for y in y0..=y1 {
            let (b, e) = list.row(grid, x0, x1, y, z);
            if b < e {
                f(b, e);
            }
        }
    }
}

/// Calls `f(begin, end)` for the rows around cell `c` that hold the neighbours `j > i` of
/// particle `i` (the forward half of the stencil, for pair loops that compute each pair once):
/// rows after the own row in key order in full, and the own row from `i + 1`. Since particles
/// are sorted by cell key, every pair within the stencil is visited from exactly one side.
#[inline(always)]
pub fn for_each_forward_row(
    grid: &CellGrid,
    list: &CellList,
    c: [usize; 3],
    i: usize,
    mut f: impl FnMut(usize, usize),
) {
    let ([x0, y0, _], [x1, y1, z1]) = stencil(grid, c);
    for z in c[2]..=z1 {
        let ys = if z == c[2] { c[1] } else { y0 };
        for y in ys..=y1 {
            let (mut b, e) = list.row(grid, x0, x1, y, z);
            if z == c[2] && y == c[1] {
                b = b.max(i + 1);
            }
            if b < e {
                f(b, e);
            }
        }
    }
}

/// Particle index at which layer `z` (all cells with that z coordinate) starts; `z` may be
/// `grid.n[2]` (the end).
#[inline]
pub fn layer_start(grid: &CellGrid, list: &CellList, z: usize) -> usize {
    let cell = (grid.n[0] * grid.n[1] * z).min(grid.ncells());
    list.begin[cell] as usize
}

#[cfg(test)]
mod tests {
    use super::CellGrid;

    /// Cells finer along x only: x gets `reach_x` cells of 2h/reach_x, y and z keep theirs, and
    /// a position's cell follows each axis's edge.
    #[test]
    fn a_grid_finer_along_x_keeps_its_cells_across() {
        let g = CellGrid::new([0.0; 3], [1.0, 0.5, 0.25], 0.1, 2, false);
        let f = g.clone().with_x_reach(1.0, 0.1, 4);
        assert_eq!((g.n, f.n), ([21, 11, 6], [41, 11, 6]));
        assert_eq!((f.edge(0), f.edge(1), f.edge(2)), (0.025, 0.05, 0.05));
        assert_eq!((f.reach_x, f.reach), (4, 2));
        assert_eq!(f.coords(&[0.26, 0.26, 0.01]), [10, 5, 0]);
        assert_eq!(g.coords(&[0.26, 0.26, 0.01]), [5, 5, 0]);
    }
}
