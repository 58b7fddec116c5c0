//! Periodic boundaries (numerics.md A13; DualSPHysics's `XPeriodicIncY` ... keys): along a
//! periodic axis k the domain [lo_k, hi_k) repeats with the period vector `inc[k]`, which is
//! -L_k along k and may carry offsets along the other axes (an inclined or sheared
//! periodicity). A particle that leaves through the upper face re-enters at the lower one
//! moved by `inc[k]`.
//!
//! The neighbour search sees across a face through ghost copies: every particle within the
//! support 2h of a periodic face has a copy on the other side, moved by the period vector,
//! and a copy of a copy where a second periodic axis's face is near as well (corners). The
//! copies are rebuilt from the particles after each update; they take part in every
//! neighbour sum but are never integrated, counted or written (DualSPHysics's
//! `CODE_PERIODIC` particles). CUDA twins of the two functions below: cuda/periodic.cuh.

/// The periodic axes of a case and their period vectors, resolved against its particles.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periodic {
    /// Which axes are periodic (never y in 2-D).
    pub axes: [bool; 3],
    /// Lower and upper faces of each periodic axis: the particles' extent widened by dp/2 on
    /// each side (DualSPHysics's `CalculeLimits` border on a periodic axis).
    pub lo: [f64; 3],
    pub hi: [f64; 3],
    /// Period vector of each axis (DualSPHysics's `PeriXinc` ...): what a particle beyond the
    /// upper face of axis k adds to its position; its own component is lo_k - hi_k.
    pub inc: [[f64; 3]; 3],
    /// Width of the band along each face whose particles have copies: the support 2h.
    pub band: f64,
    /// The box copies are kept in (the run's domain; unbounded until `within` sets it): a
    /// copy that an offset moves out of it has no neighbour (02_Periodicity's step wall,
    /// 0.3 m high, would have copies 0.3 m below the bed).
    pub keep_min: [f64; 3],
    pub keep_max: [f64; 3],
}

/// Ghost copies of one particle at most: one a subset of three axes, the empty one aside.
pub const MAX_IMAGES: usize = 7;

impl Periodic {
    /// The axes `axes` with offsets `offsets[k]` (the components of `inc[k]` off axis k), faces
    /// at the particles' extent `pmin..pmax` widened by dp/2.
    pub fn new(
        axes: [bool; 3],
        offsets: [[f64; 3]; 3],
        pmin: [f64; 3],
        pmax: [f64; 3],
        dp: f64,
        band: f64,
    ) -> Self {
        let lo: [f64; 3] = std::array::from_fn(|k| pmin[k] - 0.5 * dp);
        let hi: [f64; 3] = std::array::from_fn(|k| pmax[k] + 0.5 * dp);
        let inc = std::array::from_fn(|k| {
            std::array::from_fn(|a| if a == k { lo[k] - hi[k] } else { offsets[k][a] })
        });
        Periodic {
            axes,
            lo,
            hi,
            inc,
            band,
            keep_min: [f64::NEG_INFINITY; 3],
            keep_max: [f64::INFINITY; 3],
        }
    }

    /// The same with copies kept only inside the box `min..=max` (the run's domain).
    pub fn within(mut self, min: [f64; 3], max: [f64; 3]) -> Self {
        self.keep_min = min;
        self.keep_max = max;
        self
    }

    /// The kernels' parameter block (cuda/sph_params.h `PeriodicConsts`).
    pub fn consts(&self) -> crate::shared::PeriodicConsts {
        crate::shared::PeriodicConsts {
            lo: self.lo,
            hi: self.hi,
            inc: self.inc,
            band: self.band,
            keep_min: self.keep_min,
            keep_max: self.keep_max,
            axes: self.axes.map(|a| a as i32),
            _pad: 0,
        }
    }

    /// The period along axis k.
    pub fn length(&self, k: usize) -> f64 {
        self.hi[k] - self.lo[k]
    }
}

/// The position of a particle brought back into [lo, hi) along each periodic axis: beyond
/// the upper face it adds the axis's period vector, below the lower face it subtracts it
/// (DualSPHysics's `PeriXinc` is added "at the outer limit"). Axes in order x, y, z, so an
/// offset along a later axis is wrapped too.
#[inline]
pub fn periodic_wrap(per: &Periodic, mut pos: [f64; 3]) -> [f64; 3] {
    for k in 0..3 {
        if !per.axes[k] {
            continue;
        }
        let sign = if pos[k] >= per.hi[k] {
            1.0
        } else if pos[k] < per.lo[k] {
            -1.0
        } else {
            0.0
        };
        if sign != 0.0 {
            for a in 0..3 {
                pos[a] += sign * per.inc[k][a];
            }
        }
    }
    pos
}

/// The ghost copies of a particle at `pos` (inside [lo, hi)): for each periodic axis in
/// order x, y, z, every position found so far (the particle and its earlier copies) within
/// `band` of the axis's lower face gets a copy moved by -inc (to beyond the upper face), and
/// within `band` of the upper face one moved by +inc. Writes those inside the box
/// `keep_min..=keep_max` to `out` in that order and returns how many (at most
/// [`MAX_IMAGES`]); the others still make their own copies along later axes (a copy moved out
/// by one axis's offset may come back in by another's period).
#[inline]
pub fn periodic_images(per: &Periodic, pos: [f64; 3], out: &mut [[f64; 3]; MAX_IMAGES]) -> usize {
    let mut all = [[0.0; 3]; MAX_IMAGES];
    let n = all_periodic_images(per, pos, &mut all);
    let mut kept = 0usize;
    for q in &all[..n] {
        if (0..3).all(|a| q[a] >= per.keep_min[a] && q[a] <= per.keep_max[a]) {
            out[kept] = *q;
            kept += 1;
        }
    }
    kept
}

/// Every copy of `pos` by the band rule of [`periodic_images`], inside the domain or not.
#[inline]
fn all_periodic_images(per: &Periodic, pos: [f64; 3], out: &mut [[f64; 3]; MAX_IMAGES]) -> usize {
    let mut n = 0usize;
    for k in 0..3 {
        if !per.axes[k] {
            continue;
        }
        let found = n;
        for m in 0..=found {
            let q = if m == 0 { pos } else { out[m - 1] };
            let sign = if q[k] < per.lo[k] + per.band {
                -1.0
            } else if q[k] >= per.hi[k] - per.band {
                1.0
            } else {
                continue;
            };
            if n < MAX_IMAGES {
                out[n] = std::array::from_fn(|a| q[a] + sign * per.inc[k][a]);
                n += 1;
            }
        }
    }
    n
}

#[cfg(test)]
mod tests {
    use super::*;

    fn channel() -> Periodic {
        // x periodic over [0, 1) with a rise of 0.3 in z a period (02_Periodicity's offset).
        Periodic::new(
            [true, false, false],
            [[0.0, 0.0, 0.3], [0.0; 3], [0.0; 3]],
            [0.05, 0.0, 0.0],
            [0.95, 0.0, 1.0],
            0.1,
            0.2,
        )
    }

    #[test]
    fn faces_lie_half_a_spacing_outside_the_particles_and_the_period_is_their_distance() {
        let p = channel();
        assert!((p.lo[0] - 0.0).abs() < 1e-12 && (p.hi[0] - 1.0).abs() < 1e-12);
        assert!((p.inc[0][0] + 1.0).abs() < 1e-12);
        assert_eq!(p.inc[0][2], 0.3);
        assert!((p.length(0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn a_particle_beyond_a_face_re_enters_at_the_other_with_the_offset() {
        let p = channel();
        let w = periodic_wrap(&p, [1.02, 0.0, 0.5]);
        assert!((w[0] - 0.02).abs() < 1e-12 && (w[2] - 0.8).abs() < 1e-12);
        let w = periodic_wrap(&p, [-0.01, 0.0, 0.5]);
        assert!((w[0] - 0.99).abs() < 1e-12 && (w[2] - 0.2).abs() < 1e-12);
        assert_eq!(periodic_wrap(&p, [0.5, 0.0, 0.5]), [0.5, 0.0, 0.5]);
    }

    #[test]
    fn copies_are_made_within_the_band_of_each_face_and_inverse_of_the_wrap() {
        let p = channel();
        let mut out = [[0.0; 3]; MAX_IMAGES];
        assert_eq!(periodic_images(&p, [0.5, 0.0, 0.5], &mut out), 0);
        // Near the lower face: a copy beyond the upper one, which the wrap brings back.
        assert_eq!(periodic_images(&p, [0.1, 0.0, 0.5], &mut out), 1);
        assert!((out[0][0] - 1.1).abs() < 1e-12 && (out[0][2] - 0.2).abs() < 1e-12);
        let back = periodic_wrap(&p, out[0]);
        assert!((back[0] - 0.1).abs() < 1e-12 && (back[2] - 0.5).abs() < 1e-12);
        // Near the upper face: a copy below the lower one.
        assert_eq!(periodic_images(&p, [0.9, 0.0, 0.5], &mut out), 1);
        assert!((out[0][0] + 0.1).abs() < 1e-12 && (out[0][2] - 0.8).abs() < 1e-12);
    }

    #[test]
    fn copies_an_offset_moves_out_of_the_domain_are_dropped() {
        let p = channel().within([-0.2, 0.0, 0.0], [1.2, 0.0, 1.0]);
        let mut out = [[0.0; 3]; MAX_IMAGES];
        // z + 0.3 beyond the top at the upper face; z - 0.3 below the bed at the lower one.
        assert_eq!(periodic_images(&p, [0.9, 0.0, 0.8], &mut out), 0);
        assert_eq!(periodic_images(&p, [0.1, 0.0, 0.2], &mut out), 0);
        assert_eq!(periodic_images(&p, [0.1, 0.0, 0.5], &mut out), 1);
    }

    #[test]
    fn a_corner_of_two_periodic_axes_has_three_copies() {
        let p = Periodic::new(
            [true, false, true],
            [[0.0; 3]; 3],
            [0.0; 3],
            [0.9, 0.0, 0.9],
            0.1,
            0.2,
        );
        let mut out = [[0.0; 3]; MAX_IMAGES];
        let n = periodic_images(&p, [0.0, 0.0, 0.85], &mut out);
        assert_eq!(n, 3);
        let r = |v: [f64; 3]| v.map(|x| (x * 1e9).round() / 1e9);
        assert_eq!(r(out[0]), [1.0, 0.0, 0.85]);
        assert_eq!(r(out[1]), [0.0, 0.0, -0.15]);
        assert_eq!(r(out[2]), [1.0, 0.0, -0.15]);
    }
}
