//! The cell grid on the device: the search reach, the window of cells fitted to the fluid,
//! and the counting sort by cell, boundary first, with the gathers that follow it and the
//! cell-relative positions (numerics.md B1, B3).

use super::{BS, CudaBackend, blocks_of_1024, cfg, cu};
use crate::backend::{Excluded, Setup};
use crate::error::Result;
use crate::integrator::OutMotive;
use crate::neighbour::CellGrid;
use crate::neighbour::window::{self, CellWindow, WindowMargins};
use cudarc::driver::CudaSlice;

/// The GPU's search reach in 2-D: cells of 2h/3 with a 7 x 7 search. At the 2-D dam break's
/// h = 1.41 dp a cell then holds about one particle, and the lanes of a warp, which walk their
/// rows in lock step, find their neighbours in step more often than with cells of h: the
/// pair body runs in 66 % of the candidate loop's iterations with 68 % of the lanes busy,
/// against 80 % and 49 % (a warp-level count of the lock step on a jittered lattice), and the
/// 2-D dam break at 4 M particles ran 8 % faster on the H200 (BENCHMARKS.md, "GPU
/// throughput"). 3-D keeps cells of h across the rows (`setup::CELL_REACH`): cells of 2h/3 on
/// every axis gained 1 % there and need about 130 device bytes a particle instead of 119.
const GPU_REACH_2D: usize = 3;

/// The GPU's search reach along x in 3-D single-phase runs: cells of 2h/4 along x and of h
/// across (a 9 x 5 x 5 search). The rows' ends come closer to the support without more rows,
/// so fewer candidates a neighbour: SPHERIC-2 at 4.19 M particles ran 12 % faster than with
/// cells of h on an H100, at 118.8 device bytes a particle; 2h/3 along x was 6 % slower, and
/// 2h/4 on every axis (a 9 x 9 x 9 search, 144.5 bytes a particle) 3 % slower (BENCHMARKS.md,
/// "GPU throughput").
const GPU_REACH_X_3D: usize = 4;

/// The GPU's cell grid of `s` (the CPU's grid, `s.grid`, keeps cells of h): in 2-D, cells of
/// 2h/`GPU_REACH_2D`; in 3-D single-phase runs, cells of h across the rows and of
/// 2h/`GPU_REACH_X_3D` along x, where the force kernels' `_3d` variants hold both edges;
/// two-phase runs in 3-D keep cells of h, as their kernels take one edge.
pub(super) fn gpu_grid(s: &Setup) -> CellGrid {
    let r = if s.data2d {
        GPU_REACH_2D
    } else {
        crate::backend::setup::CELL_REACH
    };
    let rx = if s.data2d || s.mp.is_some() {
        r
    } else {
        r.max(GPU_REACH_X_3D)
    };
    if r == s.grid.reach && rx == s.grid.reach_x {
        return s.grid.clone();
    }
    let support = 2.0 * s.h;
    CellGrid::new(s.limits.map_min, s.limits.map_max, support, r, s.data2d).with_x_reach(
        s.limits.map_max[0],
        support,
        rx,
    )
}

/// The cell window of the sort (src/neighbour/window.rs) and the fluid extent measured by the
/// last sort, in full-grid cells.
pub(super) struct WindowState {
    pub(super) w: CellWindow,
    pub(super) full: [usize; 3],
    pub(super) margins: WindowMargins,
    /// `BBOX_WORDS` words on the device: min x, y, z and max x, y, z of the fluid's cells
    /// (`int` to the kernels), then the first excluded particle of the last sort, both
    /// written by `reduce_boxes`, so that one copy to the host brings both.
    pub(super) bbox: CudaSlice<u32>,
    /// The fluid's extent a block of the fluid sort's `cell_keys` (`BOX_WORDS` each), which
    /// `reduce_boxes` reduces into `bbox`; or of the update kernel's blocks, when the update
    /// keyed the fluid (`fluid_keys_in_update`).
    pub(super) boxes: CudaSlice<u32>,
    pub(super) extent: Option<([i32; 3], [i32; 3])>,
    /// Window changes so far (each re-sorts the boundary).
    pub(super) changes: u64,
}

/// Words of `WindowState::bbox`: the fluid's extent (6) and the first excluded particle.
pub(super) const BBOX_WORDS: usize = 7;

/// Words of a block's extent in `WindowState::boxes`.
pub(super) const BOX_WORDS: usize = 6;

/// `WindowState::boxes` of a run of `np` particles: one box a block of `cell_keys`.
pub(super) fn box_words(np: usize) -> usize {
    BOX_WORDS * np.div_ceil(BS as usize)
}

/// Cells of room the window keeps on each side beyond its margin: a window change re-sorts
/// the boundary, so the slack spaces the changes out as the fluid spreads.
const WINDOW_SLACK: i32 = 16;

/// The initial window, fitted to the fluid of `pos[npb..]` (the whole grid where there is no
/// fluid, or with periodic boundaries: their copies lie beyond the fluid), and its margins;
/// `skin`: that of the kept cell lists.
pub(super) fn initial_window(
    s: &Setup,
    pos: &[[f64; 3]],
    npb: usize,
    skin: f64,
) -> (CellWindow, WindowMargins) {
    let g = &s.grid;
    // In cells of the smaller edge on every axis: wide enough along each. Between two sorts
    // the fluid moves up to the skin of the kept cell lists (device/kept.rs) and then one
    // update's move.
    let m = WindowMargins::new(
        g.size.min(g.size_x),
        2.0 * s.h,
        s.limits.mov_limit2.sqrt() + skin,
        WINDOW_SLACK,
    );
    let mut lo = [i32::MAX; 3];
    let mut hi = [-1i32; 3];
    for p in &pos[npb.min(pos.len())..] {
        let c = g.coords(p);
        for a in 0..3 {
            lo[a] = lo[a].min(c[a] as i32);
            hi[a] = hi[a].max(c[a] as i32);
        }
    }
    let w = match window::extent([lo[0], lo[1], lo[2], hi[0], hi[1], hi[2]]) {
        Some((lo, hi)) if s.periodic.is_none() => window::fit(lo, hi, g.n, m),
        _ => CellWindow::full(g.n),
    };
    (w, m)
}

impl CudaBackend {
    /// Keys of the boundary (`bound`) or fluid sort: the window's cells, then the excluded
    /// (fluid); the boundary's particles outside the window take keys after those, one a
    /// full-grid cell (cuda/sph.cu outside_rank), up to the full grid's count. Its begin array
    /// has one entry more.
    pub(super) fn sort_keys(&self, bound: bool) -> usize {
        if bound {
            self.nc_full + 1
        } else {
            self.p.ncells as usize + 1
        }
    }

    /// Whether the update (Verlet, Symplectic predictor or corrector) can write the fluid's
    /// sort keys and counts, as `cell_keys` would from the positions it writes (cuda/sph.cu
    /// sort_key, the same function): the update has the positions and exclusion flags in
    /// registers, so the sort does not read them again (25 bytes a particle) and has one
    /// kernel less. Only where no boundary sort comes first, as that sort writes its own keys
    /// into `key` and its gathers use `key` as a scratch: no moving bodies, and the window
    /// stays as it is (`window::refit` of the last sort's extent, which the sort then finds
    /// the same).
    pub(super) fn fluid_keys_in_update(&self) -> bool {
        self.motion.is_empty() && self.per.is_none() && self.window_stays()
    }

    /// Whether the next sort keeps the window (`window::refit` of the last sort's extent).
    pub(super) fn window_stays(&self) -> bool {
        let w = &self.window;
        if self.per.is_some() {
            return true;
        }
        match w.extent {
            Some((lo, hi)) => window::refit(w.w, lo, hi, w.full, w.margins).is_none(),
            None => true,
        }
    }

    /// Whether the update about to be launched keys the fluid (`fluid_keys_in_update`); if
    /// so, zeroes the fluid sort's counts (its begin array, dead after the interaction). The
    /// launch then passes `keys_args!`.
    pub(super) fn prepare_keyed_update(&mut self) -> Result<bool> {
        if !self.fluid_keys_in_update() {
            return Ok(false);
        }
        let nkeys = self.sort_keys(false);
        self.stream
            .memset_zeros(&mut self.begin_f.slice_mut(0..nkeys + 1))
            .map_err(cu)?;
        Ok(true)
    }

    /// Counting sort by cell of [first, np) (boundary at start-up, fluid every step) with the
    /// order within a cell fixed by particle id, so runs are reproducible bit for bit. keyed:
    /// the fluid's keys and counts are already written (by the update kernel).
    fn sort_range(&mut self, first: usize, bound: bool, keyed: bool) -> Result<()> {
        let np = self.np();
        let last = if bound { self.p.npb as usize } else { np };
        let n = last - first;
        let nkeys = self.sort_keys(bound);
        let mut p = self.p;
        p.np = last as u32;
        let (first_u, n_u, nkeys_u) = (first as u32, n as u32, nkeys as u32);
        let st = self.stream.clone();
        // The begin array of this sort (boundary or fluid); a macro, as `self.mark` between the
        // launches needs all of self.
        macro_rules! begin {
            () => {
                if bound {
                    &mut self.begin_b
                } else {
                    &mut self.begin_f
                }
            };
        }
        // The counts of this sort's keys only: the array holds the full grid's cells, of
        // which a window sort uses its own (2.1 M of 12.2 M in the 2-D dam break at 4 M).
        if !keyed {
            st.memset_zeros(&mut begin!().slice_mut(0..nkeys + 1))
                .map_err(cu)?;
        }
        if n > 0 && !keyed {
            let bound_i = bound as i32;
            let null = 0u64;
            let mut l = self.f.cell_keys.args(&st);
            l.arg(&p)
                .arg(&first_u)
                .arg(&bound_i)
                .arg(&self.pos)
                .arg(&self.out)
                .arg(&mut self.key)
                .arg(begin!());
            match bound {
                false => l.arg(&mut self.window.boxes),
                true => l.arg(&null),
            };
            unsafe { l.launch(cfg(n, BS)) }?;
        }
        self.mark("sort: cell keys")?;
        let nblocks = nkeys.div_ceil(1024) as u32;
        let mut l = self.f.scan_blocks.args(&st);
        l.arg(&nkeys_u).arg(begin!()).arg(&mut self.block_sum);
        unsafe { l.launch(blocks_of_1024(nblocks)) }?;
        let mut l = self.f.scan_sums.args(&st);
        l.arg(&nblocks).arg(&mut self.block_sum);
        unsafe { l.launch(blocks_of_1024(1)) }?;
        let mut l = self.f.scan_add.args(&st);
        l.arg(&nkeys_u)
            .arg(&first_u)
            .arg(&self.block_sum)
            .arg(begin!());
        unsafe { l.launch(cfg(nkeys, BS)) }?;
        self.mark("sort: scan")?;
        if n == 0 {
            return Ok(());
        }
        let mut l = self.f.scatter.args(&st);
        l.arg(&first_u)
            .arg(&n_u)
            .arg(&self.key)
            .arg(begin!())
            .arg(&mut self.perm);
        unsafe { l.launch(cfg(n, BS)) }?;
        self.mark("sort: scatter")?;
        let mut l = self.f.sort_cells.args(&st);
        l.arg(&nkeys_u)
            .arg(&*begin!())
            .arg(&self.idp)
            .arg(&mut self.perm);
        unsafe { l.launch(cfg(nkeys, BS)) }?;
        self.mark("sort: order in cells")?;
        self.gather_all()?;
        self.mark("sort: gathers + cell positions")
    }

    /// Reorders every per-particle array by `perm` over [0, np) (the identity outside the
    /// range just sorted) and writes the cell-relative positions. The scratch buffers are
    /// arrays that are dead at this point of a step, which then swap roles with the array
    /// gathered: the cell positions (16 bytes a particle, rewritten here) for the velocities,
    /// then the old velocity buffer for the previous ones; the accelerations (24 bytes a
    /// particle, written by the next interaction) for the positions, with the cell positions
    /// into the old buffer of the previous velocities; the sort keys for the ids; only the
    /// flags have a scratch of their own. Each swap keeps buffer sizes with their roles.
    fn gather_all(&mut self) -> Result<()> {
        let nn = self.p.np;
        self.gather_velocities(nn)?;
        let mut l = self.f.gather_pos_cell.args(&self.stream);
        l.arg(&self.p)
            .arg(&self.perm)
            .arg(&self.pos)
            .arg(&mut self.acear)
            .arg(&mut self.posc);
        unsafe { l.launch(cfg(nn as usize, BS)) }?;
        std::mem::swap(&mut self.pos, &mut self.acear);
        self.gather_ids_and_flags(nn, true)
    }

    /// The velocity and density, and the previous ones, of slots [0, n) by `perm`, through
    /// the cell positions' buffer (rewritten after them).
    pub(super) fn gather_velocities(&mut self, n: u32) -> Result<()> {
        let st = self.stream.clone();
        let c = cfg(n as usize, BS);
        for prev in [false, true] {
            let arr = if prev {
                &mut self.prev
            } else {
                &mut self.velrho
            };
            let mut l = self.f.gather_f4.args(&st);
            l.arg(&0u32)
                .arg(&n)
                .arg(&self.perm)
                .arg(&*arr)
                .arg(&mut self.posc);
            unsafe { l.launch(c) }?;
            std::mem::swap(arr, &mut self.posc);
        }
        // mDBC2's wall states: the Symplectic corrector reads the predictor's.
        if let Some(w) = self.wall.as_mut() {
            let mut l = self.f.gather_f4.args(&st);
            l.arg(&0u32)
                .arg(&n)
                .arg(&self.perm)
                .arg(&*w)
                .arg(&mut self.posc);
            unsafe { l.launch(c) }?;
            std::mem::swap(w, &mut self.posc);
        }
        Ok(())
    }

    /// The ids and exclusion flags of slots [0, n) by `perm` (through `key` and `s_u8`), the
    /// phases, with `copies` the periodic copies' flags, and the SPS stresses.
    pub(super) fn gather_ids_and_flags(&mut self, n: u32, copies: bool) -> Result<()> {
        let st = self.stream.clone();
        let c = cfg(n as usize, BS);
        let mut l = self.f.gather_id_out.args(&st);
        l.arg(&0u32)
            .arg(&n)
            .arg(&self.perm)
            .arg(&self.idp)
            .arg(&mut self.key)
            .arg(&self.out)
            .arg(&mut self.s_u8);
        unsafe { l.launch(c) }?;
        std::mem::swap(&mut self.idp, &mut self.key);
        std::mem::swap(&mut self.out, &mut self.s_u8);
        let flags = [
            self.mp.as_mut().map(|m| &mut m.phase),
            self.per.as_mut().filter(|_| copies).map(|p| &mut p.copy),
        ];
        for arr in flags.into_iter().flatten() {
            let mut l = self.f.gather_u8.args(&st);
            l.arg(&0u32)
                .arg(&n)
                .arg(&self.perm)
                .arg(&*arr)
                .arg(&mut self.s_u8);
            unsafe { l.launch(c) }?;
            std::mem::swap(arr, &mut self.s_u8);
        }
        // The SPS stresses, through the next interaction's (dead until it).
        if let (Some(a), Some((_, g))) = (self.sps.as_mut(), self.f.sps.as_ref()) {
            let mut l = g.args(&st);
            l.arg(&0u32)
                .arg(&n)
                .arg(&self.perm)
                .arg(&a.tau)
                .arg(&mut a.tau_next);
            unsafe { l.launch(c) }?;
            std::mem::swap(&mut a.tau, &mut a.tau_next);
        }
        Ok(())
    }

    /// The window cells whose fluid particles have boundary candidates (`near_b`), after a
    /// boundary sort; single-phase runs only (the two-phase kernels do not read it). Where
    /// cell lists may be kept (kept.rs),
    /// a fluid particle may lie outside its listed cell, and its cell's rows reach one cell
    /// farther.
    fn mark_near_boundary(&mut self) -> Result<()> {
        if self.mp.is_some() {
            return Ok(());
        }
        let p = self.params_for_any_skin();
        let mut l = self.f.mark_near_boundary.args(&self.stream);
        l.arg(&p).arg(&self.begin_b).arg(&mut self.near_b);
        unsafe { l.launch(cfg(self.p.ncells as usize, BS)) }?;
        Ok(())
    }

    /// `perm` = identity over [0, np): a sort permutes only its own range.
    fn reset_perm(&mut self) -> Result<()> {
        let np = self.p.np;
        let mut l = self.f.fill_identity.args(&self.stream);
        l.arg(&np).arg(&mut self.perm);
        unsafe { l.launch(cfg(np as usize, BS)) }?;
        Ok(())
    }

    /// Sort (boundary too at start-up and whenever bodies move), drop excluded particles,
    /// cell-relative positions.
    pub(super) fn sort(&mut self, init: bool, keyed: bool) -> Result<()> {
        // Periodic boundaries: the copies rebuilt, and the boundary sorted with its own.
        self.rebuild_periodic()?;
        let mut bound = init || !self.motion.is_empty() || self.per.is_some();
        // A new window re-indexes the cells: the boundary is sorted again (never with
        // periodic boundaries: their window is the whole grid).
        let w = &mut self.window;
        if self.per.is_none()
            && let Some((lo, hi)) = w.extent
            && let Some(n) = window::refit(w.w, lo, hi, w.full, w.margins)
        {
            w.w = n;
            w.changes += 1;
            self.p.set_window(n);
            bound = true;
        }
        if bound {
            self.reset_perm()?;
            self.sort_range(0, true, false)?;
            self.reset_perm()?;
            self.mark_near_boundary()?;
            self.mark("sort: identity")?;
        }
        let npb = self.p.npb as usize;
        // A boundary sort overwrites the update's keys (fluid_keys_in_update rules it out;
        // were it to come, cell_keys would count and key the fluid again).
        let keyed = keyed && !bound;
        self.sort_range(npb, false, keyed)?;
        self.fluid_sorts += 1;
        self.keyed_sorts += keyed as u64;
        // Excluded particles sit in the last bucket, after begin_f[ncells]. That count joins
        // the fluid's extent on the device (reduce_boxes, over the boxes of the fluid sort's
        // blocks), and one copy (one wait for the card a sort instead of two) brings both.
        let nc = self.p.ncells as usize;
        // One box a block of the kernel that keyed the fluid: the update's over [0, np), or
        // cell_keys' over the fluid [npb, np).
        let keyed_range = if keyed { self.np() } else { self.np() - npb };
        let nboxes = keyed_range.div_ceil(BS as usize) as u32;
        let w = &mut self.window;
        let first_out = self.begin_f.slice(nc..nc + 1);
        let mut l = self.f.reduce_boxes.args(&self.stream);
        l.arg(&nboxes)
            .arg(&w.boxes)
            .arg(&first_out)
            .arg(&mut w.bbox);
        unsafe { l.launch(blocks_of_1024(1)) }?;
        self.mark("sort: fluid extent")?;
        let w = &mut self.window;
        let mut bb = [0u32; BBOX_WORDS];
        self.stream.memcpy_dtoh(&w.bbox, &mut bb).map_err(cu)?;
        w.extent = window::extent(std::array::from_fn(|a| bb[a] as i32));
        let keep = bb[BBOX_WORDS - 1] as usize;
        if keep < self.np() {
            self.take_excluded(keep)?;
            self.p.np = keep as u32;
        }
        self.mark("sort: exclusion")?;
        self.link_copies()
    }

    /// Copies the excluded tail [keep, np) to the host for PartOut.
    fn take_excluded(&mut self, keep: usize) -> Result<()> {
        let np = self.np();
        let st = &self.stream;
        let pos = st
            .clone_dtoh(&self.pos.slice(3 * keep..3 * np))
            .map_err(cu)?;
        let vr = st
            .clone_dtoh(&self.velrho.slice(4 * keep..4 * np))
            .map_err(cu)?;
        let idp = st.clone_dtoh(&self.idp.slice(keep..np)).map_err(cu)?;
        let out = st.clone_dtoh(&self.out.slice(keep..np)).map_err(cu)?;
        for k in 0..np - keep {
            self.excluded.push(Excluded {
                idp: idp[k],
                pos: [pos[3 * k], pos[3 * k + 1], pos[3 * k + 2]],
                vel: [vr[4 * k], vr[4 * k + 1], vr[4 * k + 2]],
                rho: vr[4 * k + 3],
                motive: match out[k] {
                    1 => OutMotive::Position,
                    2 => OutMotive::Density,
                    _ => OutMotive::Movement,
                },
            });
        }
        // Clear the flags of the slots that are reused.
        st.memset_zeros(&mut self.out.slice_mut(keep..np))
            .map_err(cu)?;
        Ok(())
    }
}
