//! The fluid's cell lists kept across passes, within a skin.
//!
//! DualSPHysics sorts the fluid by cell after every update (both halves of a Symplectic step).
//! Between two passes a particle moves a small part of a cell: in SPHERIC-2 at 4 M particles
//! (dt about 5e-5 s, |v| up to about 4 m/s) about 0.02 dp a half step, in the 2-D dam break
//! at 4 M particles about 0.01 dp a step. So the cell lists of the last sort stay usable for
//! several passes, as a Verlet list with a skin does: a particle listed in cell c lies within
//! D of it, and the pair loops find every neighbour within 2h by searching within 2h + D
//! (cuda/sph.cu for_candidate_rows, for_row_ranges; `SphParams::skin` = D). The same pairs,
//! each within 2h by the same r^2 test; only the order in which a particle meets its
//! neighbours can change where a particle changed cell, so the sums change in their last bits.
//!
//! D is a bound from the maxima of the dt reduction (max |v|, max |a|), summed over the passes
//! since the last sort; when the next update could take it past the skin (or the window would
//! change), the update keys the fluid and the sort runs as before. The update that keeps the
//! lists writes each fluid particle's position relative to its listed cell (cuda/sph.cu
//! keep_moved_fluid) instead of its sort key, and counts the particles it excludes: if there
//! are any, the sort runs after it, and drops them.

use super::{CudaBackend, cu};
use crate::backend::Setup;
use crate::error::Result;

/// The skin, as a fraction of the smaller cell edge (under 1/2, as the pair loops search one
/// cell more at most), in 2-D and in 3-D. In 3-D the pair loops clip each row to the radius
/// 2h + D, and a warp walks the longest of its lanes' rows, so a larger skin soon costs more
/// candidates than the sorts it saves (BENCHMARKS.md, "GPU throughput"); the 2-D rows are not
/// clipped.
pub(super) const SKIN_2D: f64 = 0.2;
pub(super) const SKIN_3D: f64 = 0.05;

/// The skin of a run in metres: `SKIN_2D` or `SKIN_3D` of the smaller cell edge; 0 (a sort
/// after every update) for the two-phase model and with moving bodies (`moving`: their
/// boundary is sorted after every update, and the fluid with it). With periodic boundaries
/// the copies follow their particles between sorts (`periodic`).
pub(super) fn skin_limit(s: &Setup, moving: bool) -> f64 {
    let frac = if s.data2d { SKIN_2D } else { SKIN_3D };
    let keep = s.mp.is_none() && !moving;
    if keep {
        frac * s.grid.size.min(s.grid.size_x)
    } else {
        0.0
    }
}

/// Largest move of a Verlet update (numerics.md A9): dt |v| + dt^2/2 |a + g|.
pub(super) fn verlet_move(dt: f64, vmax: f64, amax: f64, g: f64) -> f64 {
    dt * vmax + 0.5 * dt * dt * (amax + g)
}

/// Largest move of the Symplectic predictor: dt/2 |v^n|.
pub(super) fn symplectic_predictor_move(dt: f64, vmax_n: f64) -> f64 {
    0.5 * dt * vmax_n
}

/// Largest move of the Symplectic corrector, from r^{n+1/2} by dt/2 v^{n+1}, with
/// v^{n+1} = v^n + dt (a^{n+1/2} + g): dt/2 (|v^n| + dt |a + g|).
pub(super) fn symplectic_corrector_move(dt: f64, vmax_n: f64, amax: f64, g: f64) -> f64 {
    0.5 * dt * (vmax_n + dt * (amax + g))
}

/// What follows an update: the cell lists kept (no sort; `counted`: the update counts its
/// exclusions, which then call for the sort after all), or the sort, keyed by the update or
/// not (`prepare_keyed_update`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum AfterUpdate {
    Keep { counted: bool },
    Sort { keyed: bool },
}

/// Whether an update can exclude particles (RhopOut, the domain, too-far moves): the Verlet
/// update and the Symplectic corrector can; the Symplectic predictor excludes none, on the CPU
/// as on the GPU (cuda/sph.cu `symplectic_pre_particle`), and the corrector checks its moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Excludes {
    Yes,
    No,
}

impl AfterUpdate {
    pub(super) fn keep(self) -> bool {
        matches!(self, AfterUpdate::Keep { .. })
    }
    pub(super) fn keyed(self) -> bool {
        self == AfterUpdate::Sort { keyed: true }
    }
}

/// The bound on how far a fluid particle lies outside its listed cell, as the kernels get it:
/// 1 % above D, for the rounding of the maxima and of the positions.
fn skin_param(d: f64) -> f32 {
    (1.01 * d) as f32
}

impl CudaBackend {
    /// Before an update that moves the fluid by at most `moved`: keep the cell lists if the
    /// fluid then stays within the skin and the window stays as it is (zeroing the exclusion
    /// count if the update can exclude), else prepare the sort.
    pub(super) fn before_update(&mut self, moved: f64, excludes: Excludes) -> Result<AfterUpdate> {
        if self.skin_max > 0.0 && self.skin + moved <= self.skin_max && self.window_stays() {
            let counted = excludes == Excludes::Yes;
            if counted {
                self.stream.memset_zeros(&mut self.nout).map_err(cu)?;
            }
            return Ok(AfterUpdate::Keep { counted });
        }
        Ok(AfterUpdate::Sort {
            keyed: self.prepare_keyed_update()?,
        })
    }

    /// After the update: with the lists kept, the fluid is `moved` farther from its listed
    /// cells, unless the update excluded a particle, which the sort then drops; else the sort.
    /// An update that cannot exclude is not waited for (no copy of the count).
    pub(super) fn after_update(&mut self, a: AfterUpdate, moved: f64) -> Result<()> {
        if let AfterUpdate::Keep { counted } = a {
            let mut n = [0u32; 1];
            if counted {
                self.stream.memcpy_dtoh(&self.nout, &mut n).map_err(cu)?;
                self.mark("cell lists kept")?;
            }
            if n[0] == 0 {
                self.skin += moved;
                self.p.skin = skin_param(self.skin);
                self.kept_sorts += 1;
                return self.refresh_copies();
            }
        }
        self.skin = 0.0;
        self.p.skin = 0.0;
        self.sort(false, a.keyed())
    }

    /// The parameter block for the kernels that flag cells by their neighbour cells
    /// (`mark_near_boundary`): one cell more each way whenever lists may be kept.
    pub(super) fn params_for_any_skin(&self) -> super::SphParams {
        let mut p = self.p;
        p.skin = skin_param(self.skin_max);
        p
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bounds hold for a particle that moves as the update kernels move it, at the
    /// largest speed and acceleration, in the worst direction.
    #[test]
    fn the_move_bounds_cover_the_updates() {
        let (dt, v, a, g) = (5e-5, 4.0, 3000.0, 9.81);
        // Verlet: r + dt v + dt^2/2 (a + g), all along one axis.
        let verlet = dt * v + 0.5 * dt * dt * (a + g);
        assert!(verlet <= verlet_move(dt, v, a, g) * (1.0 + 1e-12));
        // Symplectic: the predictor's half step, then the corrector's from r^{n+1/2}.
        let v1 = v + dt * (a + g);
        assert!(0.5 * dt * v <= symplectic_predictor_move(dt, v) * (1.0 + 1e-12));
        assert!(0.5 * dt * v1 <= symplectic_corrector_move(dt, v, a, g) * (1.0 + 1e-12));
        // A whole Symplectic step moves r^n by dt (v^n + v^{n+1}) / 2, the two bounds' sum.
        let step = 0.5 * dt * (v + v1);
        let sum = symplectic_predictor_move(dt, v) + symplectic_corrector_move(dt, v, a, g);
        assert!((step - sum).abs() <= 1e-15);
    }

    #[test]
    fn the_kernels_see_the_skin_rounded_up() {
        for d in [1e-7, 3.3e-5, 1.2e-3] {
            assert!(skin_param(d) as f64 > d);
        }
        assert_eq!(skin_param(0.0), 0.0);
    }
}
