//! Periodic boundaries on the GPU (numerics.md A13, cuda/periodic.cuh): before every sort the
//! copies are rebuilt as on the CPU (`backend::cpu::periodic`), the particles in their order,
//! each followed by its copies; the sort then orders both ranges by cell, over the whole grid
//! (no window: the copies of the boundary change with it), and no update writes the keys.
//!
//! Between sorts the fluid's cell lists are kept as without periodic boundaries (`kept`): the
//! band of copies is then the support 2h plus the skin, so that a particle that comes within
//! 2h of a face before the next sort has its copy already, and the map reaches as far beyond
//! the faces (a particle that crosses one is wrapped at the next sort). After each update
//! every copy takes its particle's state again, moved by its offset (`refresh_copies`).

use super::{BS, CudaBackend, cfg, cu};
use crate::backend::cuda::launch::Kernel;
use crate::error::{Error, Result};
use crate::shared::PeriodicConsts;
use cudarc::driver::{CudaSlice, CudaStream};
use std::sync::Arc;

/// The periodic kernels and arrays of a run.
pub(super) struct PeriodicState {
    pub(super) consts: PeriodicConsts,
    /// 1 for a copy, one byte a particle slot (sorted with the particles).
    pub(super) copy: CudaSlice<u8>,
    /// Counts and then first slots of the rebuild (n + 2 words), and the scan's block sums.
    count: CudaSlice<u32>,
    block_sum: CudaSlice<u32>,
    /// The new boundary count and total (2 words).
    totals: CudaSlice<u32>,
    /// The slot of each particle by id: of the boundary's for mDBC's copies, of every
    /// particle (after each sort) for the copies between sorts.
    index: CudaSlice<u32>,
    /// Each copy's offset from its particle (3 doubles a slot, after each sort), with kept
    /// cell lists; one word without.
    delta: CudaSlice<f64>,
    /// Copies in the arrays now.
    pub(super) ncopies: usize,
}

/// The periodic kernels (cuda/periodic.cuh), loaded for periodic cases only.
pub(super) struct PeriodicFuncs {
    count: Kernel,
    totals: Kernel,
    scatter: Kernel,
    gather_pos: Kernel,
    index: Kernel,
    offsets: Kernel,
    refresh: Kernel,
    copy_bound_density: Kernel,
    copy_bound_wall: Kernel,
    mask_ids: Kernel,
}

impl PeriodicFuncs {
    pub(super) fn load(load: impl Fn(&str) -> Result<Kernel>) -> Result<Self> {
        Ok(PeriodicFuncs {
            count: load("periodic_count")?,
            totals: load("periodic_totals")?,
            scatter: load("periodic_scatter")?,
            gather_pos: load("periodic_gather_pos")?,
            index: load("periodic_index")?,
            offsets: load("periodic_offsets")?,
            refresh: load("periodic_refresh")?,
            copy_bound_density: load("periodic_copy_bound_density")?,
            copy_bound_wall: load("periodic_copy_bound_wall")?,
            mask_ids: load("periodic_mask_ids")?,
        })
    }
}

impl PeriodicState {
    /// The state for `cap` slots and `nids` particle ids; `kept`: the cell lists may be kept
    /// between sorts (the copies' offsets are allocated).
    pub(super) fn new(
        st: &Arc<CudaStream>,
        consts: PeriodicConsts,
        cap: usize,
        nids: usize,
        kept: bool,
    ) -> Result<Self> {
        Ok(PeriodicState {
            consts,
            copy: st.alloc_zeros::<u8>(cap.max(1)).map_err(cu)?,
            count: st.alloc_zeros::<u32>(cap + 2).map_err(cu)?,
            block_sum: st
                .alloc_zeros::<u32>((cap + 1).div_ceil(1024))
                .map_err(cu)?,
            totals: st.alloc_zeros::<u32>(2).map_err(cu)?,
            index: st.alloc_zeros::<u32>(nids.max(1)).map_err(cu)?,
            delta: st
                .alloc_zeros::<f64>(if kept { 3 * cap } else { 1 })
                .map_err(cu)?,
            ncopies: 0,
        })
    }

    /// Device bytes a particle slot: the copy flag and the rebuild's count, and with kept
    /// cell lists (`kept`) the copy's offset.
    pub(super) fn bytes_per_slot(kept: bool) -> usize {
        1 + 4 + if kept { 24 } else { 0 }
    }

    pub(super) fn kept(&self) -> bool {
        self.delta.len() > 1
    }
}

/// The setup of a periodic run whose cell lists are kept within `skin` (`kept::skin_limit`;
/// 0: a sort after every update, nothing changes): the band of copies and the map widened by
/// the skin along each periodic axis, and the grid over that map (`cells::gpu_grid`).
pub(super) fn widen_for_skin(mut s: crate::backend::Setup, skin: f64) -> crate::backend::Setup {
    let Some(per) = s.periodic.as_mut().filter(|_| skin > 0.0) else {
        return s;
    };
    per.band += skin;
    let (mut lo, mut hi) = (s.limits.map_min, s.limits.map_max);
    for k in (0..3).filter(|&k| per.axes[k]) {
        lo[k] = per.lo[k] - per.band;
        hi[k] = per.hi[k] + per.band;
    }
    *per = per.within(lo, hi);
    s.limits.map_min = lo;
    s.limits.map_max = hi;
    s.grid = crate::neighbour::cells::CellGrid::new(
        lo,
        hi,
        2.0 * s.h,
        crate::backend::setup::CELL_REACH,
        s.data2d,
    );
    s.grid = super::cells::gpu_grid(&s);
    s
}

impl CudaBackend {
    /// Rebuilds the periodic copies (nothing without periodic boundaries): drops the last
    /// ones, wraps the particles, and writes each particle's copies right after it; the
    /// arrays grow first when the copies need more room than they have.
    pub(super) fn rebuild_periodic(&mut self) -> Result<()> {
        let (Some(per), Some(pf)) = (self.per.as_mut(), self.f.periodic.as_ref()) else {
            return Ok(());
        };
        let st = self.stream.clone();
        let n = self.p.np;
        let npb = self.p.npb;
        let nn = n as usize;
        let mut l = pf.count.args(&st);
        l.arg(&per.consts)
            .arg(&n)
            .arg(&mut self.pos)
            .arg(&per.copy)
            .arg(&self.out)
            .arg(&mut per.count);
        unsafe { l.launch(cfg(nn + 1, BS)) }?;
        let nkeys = n + 1;
        let nblocks = nkeys.div_ceil(1024);
        let mut l = self.f.scan_blocks.args(&st);
        l.arg(&nkeys).arg(&mut per.count).arg(&mut per.block_sum);
        unsafe { l.launch(super::blocks_of_1024(nblocks)) }?;
        let mut l = self.f.scan_sums.args(&st);
        l.arg(&nblocks).arg(&mut per.block_sum);
        unsafe { l.launch(super::blocks_of_1024(1)) }?;
        let zero = 0u32;
        let mut l = self.f.scan_add.args(&st);
        l.arg(&nkeys)
            .arg(&zero)
            .arg(&per.block_sum)
            .arg(&mut per.count);
        unsafe { l.launch(cfg(nkeys as usize, BS)) }?;
        let mut l = pf.totals.args(&st);
        l.arg(&n).arg(&npb).arg(&per.count).arg(&mut per.totals);
        unsafe { l.launch(cfg(1, BS)) }?;
        let mut t = [0u32; 2];
        st.memcpy_dtoh(&per.totals, &mut t).map_err(cu)?;
        let (npb_new, total) = (t[0] as usize, t[1] as usize);
        let reals = nn - per.ncopies;
        per.ncopies = total - reals;
        if total > self.cap {
            self.grow(total + total / 4 + 1024)?;
        }
        let per = self.per.as_mut().expect("periodic state");
        let pf = self.f.periodic.as_ref().expect("periodic kernels");
        let total_u = total as u32;
        let mut l = pf.scatter.args(&st);
        l.arg(&n)
            .arg(&per.count)
            .arg(&mut self.perm)
            .arg(&mut self.s_u8);
        unsafe { l.launch(cfg(nn, BS)) }?;
        let c = cfg(total, BS);
        let mut l = pf.gather_pos.args(&st);
        l.arg(&per.consts)
            .arg(&total_u)
            .arg(&self.perm)
            .arg(&self.s_u8)
            .arg(&self.pos)
            .arg(&mut self.acear)
            .arg(&mut per.copy);
        unsafe { l.launch(c) }?;
        std::mem::swap(&mut self.pos, &mut self.acear);
        // The copies' flags are in the new order already.
        self.gather_velocities(total_u)?;
        self.gather_ids_and_flags(total_u, false)?;
        self.p.npb = npb_new as u32;
        self.p.np = total_u;
        self.mark("periodic copies")
    }

    /// After a sort: each particle's slot by id (of every particle with kept cell lists, of
    /// the boundary's for mDBC's copies, `copy_bound_densities`; none else) and, with kept
    /// lists, each copy's offset from its particle, which `refresh_copies` reads until the
    /// next sort.
    pub(super) fn link_copies(&mut self) -> Result<()> {
        let (Some(per), Some(pf)) = (self.per.as_mut(), self.f.periodic.as_ref()) else {
            return Ok(());
        };
        let n = match (per.kept(), self.s.mdbc.is_some()) {
            (true, _) => self.p.np,
            (false, true) => self.p.npb,
            (false, false) => return Ok(()),
        };
        let st = self.stream.clone();
        let c = cfg(n as usize, BS);
        let mut l = pf.index.args(&st);
        l.arg(&n).arg(&self.idp).arg(&per.copy).arg(&mut per.index);
        unsafe { l.launch(c) }?;
        if !per.kept() {
            return Ok(());
        }
        let mut l = pf.offsets.args(&st);
        l.arg(&n)
            .arg(&self.idp)
            .arg(&per.copy)
            .arg(&per.index)
            .arg(&self.pos)
            .arg(&mut per.delta);
        unsafe { l.launch(c) }?;
        Ok(())
    }

    /// After an update that kept the cell lists: every copy takes its particle's state again
    /// (cuda/periodic.cuh periodic_refresh), as the rebuild of the next sort would give it.
    pub(super) fn refresh_copies(&mut self) -> Result<()> {
        let (Some(per), Some(pf)) = (self.per.as_mut(), self.f.periodic.as_ref()) else {
            return Ok(());
        };
        let null = 0u64;
        let mut l = pf.refresh.args(&self.stream);
        l.arg(&self.p)
            .arg(&self.idp)
            .arg(&per.copy)
            .arg(&per.index)
            .arg(&per.delta)
            .arg(&mut self.pos)
            .arg(&mut self.velrho)
            .arg(&mut self.prev);
        match self.sps.as_mut() {
            Some(a) => l.arg(&mut a.tau),
            None => l.arg(&null),
        };
        l.arg(&mut self.posc);
        unsafe { l.launch(cfg(self.p.np as usize, BS)) }?;
        self.mark("periodic copies")
    }

    /// After the mDBC pass: the boundary copies take their particle's density (their slots
    /// by id from the last sort's `link_copies`).
    pub(super) fn copy_bound_densities(&mut self) -> Result<()> {
        let (Some(per), Some(pf)) = (self.per.as_mut(), self.f.periodic.as_ref()) else {
            return Ok(());
        };
        let st = self.stream.clone();
        let npb = self.p.npb;
        let c = cfg(npb as usize, BS);
        let mut l = pf.copy_bound_density.args(&st);
        l.arg(&npb)
            .arg(&self.idp)
            .arg(&per.copy)
            .arg(&per.index)
            .arg(&mut self.velrho);
        unsafe { l.launch(c) }?;
        if let Some(w) = self.wall.as_mut() {
            let mut l = pf.copy_bound_wall.args(&st);
            l.arg(&npb)
                .arg(&self.idp)
                .arg(&per.copy)
                .arg(&per.index)
                .arg(w);
            unsafe { l.launch(c) }?;
        }
        Ok(())
    }

    /// The ids with the copies' replaced by one in no range, into `key` (free between
    /// steps: a periodic case's updates write no keys); for the force gauges.
    pub(super) fn ids_without_copies(&mut self) -> Result<()> {
        let (Some(per), Some(pf)) = (self.per.as_ref(), self.f.periodic.as_ref()) else {
            return Ok(());
        };
        let n = self.p.np;
        let mut l = pf.mask_ids.args(&self.stream);
        l.arg(&n).arg(&self.idp).arg(&per.copy).arg(&mut self.key);
        unsafe { l.launch(cfg(n as usize, BS)) }?;
        Ok(())
    }

    /// Reallocates every per-particle array for `cap` slots, keeping the particles (and the
    /// rebuild's counts) of the slots in use.
    fn grow(&mut self, cap: usize) -> Result<()> {
        let kept = self.per.as_ref().is_some_and(|p| p.kept());
        let need = super::memory::device_bytes(cap, self.nc_full, self.mp.as_ref().map(|m| m.csf))
            + cap * PeriodicState::bytes_per_slot(kept);
        let (free, _) = cudarc::driver::result::mem_get_info().map_err(cu)?;
        let have =
            super::memory::device_bytes(self.cap, self.nc_full, self.mp.as_ref().map(|m| m.csf));
        if need > free + have {
            return Err(Error::Run(format!(
                "periodic copies: {cap} particle slots need {} MiB of device memory, {} MiB are free",
                need >> 20,
                (free + have) >> 20
            )));
        }
        let st = self.stream.clone();
        let n = self.p.np as usize;
        fn regrow<T: cudarc::driver::DeviceRepr + cudarc::driver::ValidAsZeroBits>(
            st: &Arc<CudaStream>,
            v: &mut CudaSlice<T>,
            len: usize,
            keep: usize,
        ) -> Result<()> {
            let mut w = st.alloc_zeros::<T>(len.max(1)).map_err(cu)?;
            if keep > 0 {
                st.memcpy_dtod(&v.slice(0..keep), &mut w.slice_mut(0..keep))
                    .map_err(cu)?;
            }
            *v = w;
            Ok(())
        }
        let pad = super::POS_PAD;
        regrow(&st, &mut self.pos, 3 * cap, 3 * n)?;
        regrow(&st, &mut self.velrho, 4 * (cap + pad), 4 * n)?;
        regrow(&st, &mut self.prev, 4 * (cap + pad), 4 * n)?;
        regrow(&st, &mut self.idp, cap, n)?;
        regrow(&st, &mut self.out, cap, n)?;
        regrow(&st, &mut self.posc, 4 * (cap + pad), 0)?;
        if let Some(w) = self.wall.as_mut() {
            regrow(&st, w, 4 * (cap + pad), 4 * n)?;
        }
        if let Some(sh) = self.shift.as_mut() {
            regrow(&st, &mut sh.partial, 3 * super::partial_blocks(cap), 0)?;
        }
        regrow(&st, &mut self.acear, 3 * cap, 0)?;
        regrow(&st, &mut self.key, cap, 0)?;
        regrow(&st, &mut self.perm, cap, 0)?;
        regrow(&st, &mut self.s_u8, cap, 0)?;
        regrow(&st, &mut self.partial, 3 * super::partial_blocks(cap), 0)?;
        regrow(&st, &mut self.window.boxes, super::cells::box_words(cap), 0)?;
        if self.mp.is_some() {
            regrow(&st, &mut self.viscdt, cap, 0)?;
        }
        if let Some(m) = self.mp.as_mut() {
            let csf = if m.csf { cap } else { 0 };
            regrow(&st, &mut m.phase, cap, n)?;
            regrow(&st, &mut m.press, cap, 0)?;
            regrow(&st, &mut m.colour, 2 * csf, 0)?;
            regrow(&st, &mut m.gradc, 4 * csf, 0)?;
        }
        if let Some(a) = self.sps.as_mut() {
            regrow(&st, &mut a.tau, 6 * cap, 6 * n)?;
            regrow(&st, &mut a.tau_next, 6 * cap, 0)?;
        }
        let per = self.per.as_mut().expect("periodic state");
        regrow(&st, &mut per.copy, cap, n)?;
        regrow(&st, &mut per.count, cap + 2, n + 2)?;
        regrow(&st, &mut per.block_sum, (cap + 1).div_ceil(1024), 0)?;
        if kept {
            regrow(&st, &mut per.delta, 3 * cap, 3 * n)?;
        }
        self.cap = cap;
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use crate::backend::Setup;
    use crate::case::{self, Overrides};
    use std::path::Path;

    /// PeriodicChannel2D (periodic along x): the kept lists' skin widens the band of copies,
    /// the map along x and the grid by the skin, and nothing else; no skin changes nothing.
    #[test]
    fn the_skin_widens_the_band_and_the_map_along_the_periodic_axes() {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("cases/PeriodicChannel2D_Def.xml");
        let c = case::load(&path, &Overrides::default()).expect("PeriodicChannel2D loads");
        let mut s = Setup::new(&c);
        s.grid = super::super::cells::gpu_grid(&s);
        let skin = super::super::kept::skin_limit(&s, false);
        assert!(skin > 0.0, "periodic runs keep their cell lists");
        let per0 = s.periodic.expect("periodic");
        let (min0, max0) = (s.limits.map_min, s.limits.map_max);
        let w = super::widen_for_skin(s.clone(), skin);
        let per = w.periodic.expect("periodic");
        assert_eq!(per.band, per0.band + skin);
        assert_eq!(w.limits.map_min[0], per.lo[0] - per.band);
        assert_eq!(w.limits.map_max[0], per.hi[0] + per.band);
        assert_eq!(
            (w.limits.map_min[2], w.limits.map_max[2]),
            (min0[2], max0[2])
        );
        assert_eq!(
            (per.keep_min, per.keep_max),
            (w.limits.map_min, w.limits.map_max)
        );
        let g = &w.grid;
        assert_eq!(g.min[0], w.limits.map_min[0]);
        assert!(g.min[0] + g.n[0] as f64 * g.size_x >= w.limits.map_max[0]);
        assert_eq!((g.size, g.size_x), (s.grid.size, s.grid.size_x));
        let same = super::widen_for_skin(s.clone(), 0.0);
        assert_eq!(same.periodic.unwrap().band, per0.band);
        assert_eq!(same.limits.map_min, min0);
    }
}
