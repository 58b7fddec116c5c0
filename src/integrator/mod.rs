//! Time integration (numerics.md A9): the per-particle update formulas of the Verlet and
//! Symplectic schemes, as pure functions that the backends call for every particle.

pub mod symplectic;
pub mod verlet;

/// Why a particle was excluded (PartOut `Motive`, formats.md §2.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u8)]
pub enum OutMotive {
    /// Left the domain, or a NaN coordinate.
    Position = 1,
    /// Density outside [RhopOutMin, RhopOutMax].
    Density = 2,
    /// Moved more than MovLimit in one step.
    Movement = 3,
}

/// Exclusion checks applied after a fluid update (numerics.md A12).
#[derive(Debug, Clone, Copy)]
pub struct OutLimits {
    pub map_min: [f64; 3],
    pub map_max: [f64; 3],
    pub rho_min: f32,
    pub rho_max: f32,
    pub mov_limit2: f64,
    pub data2d: bool,
}

impl OutLimits {
    /// The motive for excluding a particle that moved by `d` to `pos` with density `rho`.
    #[inline(always)]
    pub fn check(&self, pos: &[f64; 3], d: &[f64; 3], rho: f32) -> Option<OutMotive> {
        let mut inside = true;
        for k in 0..3 {
            if self.data2d && k == 1 {
                continue;
            }
            // NaN fails both comparisons and counts as outside.
            inside &= pos[k] >= self.map_min[k] && pos[k] <= self.map_max[k];
        }
        if !inside {
            return Some(OutMotive::Position);
        }
        if !(rho >= self.rho_min && rho <= self.rho_max) {
            return Some(OutMotive::Density);
        }
        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] > self.mov_limit2 {
            return Some(OutMotive::Movement);
        }
        None
    }
}
