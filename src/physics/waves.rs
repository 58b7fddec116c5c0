//! Regular waves from a piston wave maker (numerics.md A15; validation.md §9): the linear
//! dispersion relation, the Biesel transfer function, Madsen's second-order paddle term and
//! the Stokes second-order surface elevation. Pure functions of the wave parameters; the
//! wave-paddle boundary itself (issue 5) is not wired into runs yet.

use std::f64::consts::PI;

/// Wave number k of the linear dispersion relation omega^2 = g k tanh(k d) (Newton's method
/// from the deep-water guess k0 = omega^2 / g; converges to machine precision in a few
/// iterations for any depth).
pub fn dispersion_wavenumber(period: f64, depth: f64, g: f64) -> f64 {
    let w2 = (2.0 * PI / period).powi(2);
    // Start above the root (tanh < 1, so k > omega^2/g): Newton then decreases monotonically.
    let mut k = (w2 / g).max((w2 / (g * depth)).sqrt());
    for _ in 0..50 {
        let t = (k * depth).tanh();
        let f = g * k * t - w2;
        let df = g * t + g * k * depth * (1.0 - t * t);
        let step = f / df;
        k -= step;
        if step.abs() < 1e-15 * k {
            break;
        }
    }
    k
}

/// Biesel transfer function of a piston (numerics.md A15): wave height per stroke,
/// H / S0 = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd).
pub fn biesel_height_per_stroke(kd: f64) -> f64 {
    2.0 * ((2.0 * kd).cosh() - 1.0) / ((2.0 * kd).sinh() + 2.0 * kd)
}

/// Piston stroke S0 for a wave of height H and period T in depth d (first order).
pub fn piston_stroke(height: f64, period: f64, depth: f64, g: f64) -> f64 {
    let k = dispersion_wavenumber(period, depth, g);
    height / biesel_height_per_stroke(k * depth)
}

/// Amplitude of Madsen's (1971) second-order paddle term,
/// e2 = H^2 / (32 d) (3 cosh kd / sinh^3 kd - 2 / m1), multiplying sin(2 omega t + 2 delta);
/// negative means antiphase.
pub fn madsen_second_order_amplitude(height: f64, period: f64, depth: f64, g: f64) -> f64 {
    let kd = dispersion_wavenumber(period, depth, g) * depth;
    let m1 = biesel_height_per_stroke(kd);
    height * height / (32.0 * depth) * (3.0 * kd.cosh() / kd.sinh().powi(3) - 2.0 / m1)
}

/// Stokes second-order surface elevation at phase theta = k x - omega t (validation.md §9):
/// eta = a cos theta + (k a^2 / 4) cosh kd (2 + cosh 2kd) / sinh^3 kd cos 2 theta, a = H/2.
pub fn stokes2_elevation(height: f64, k: f64, depth: f64, theta: f64) -> f64 {
    let a = 0.5 * height;
    let kd = k * depth;
    let c2 = k * a * a / 4.0 * kd.cosh() * (2.0 + (2.0 * kd).cosh()) / kd.sinh().powi(3);
    a * theta.cos() + c2 * (2.0 * theta).cos()
}

/// Madsen's validity condition H L^2 / d^3 < 8 pi^2 / 3 (DualSPHysics warns otherwise).
pub fn madsen_valid(height: f64, wavelength: f64, depth: f64) -> bool {
    height * wavelength * wavelength / depth.powi(3) < 8.0 * PI * PI / 3.0
}

#[cfg(test)]
mod tests {
    use super::*;
    const G: f64 = 9.81;

    /// The check values of numerics.md A15 (three cases).
    #[test]
    fn piston_theory_check_values() {
        for (h, t, d, l, m1, stroke, e2) in [
            (0.15, 2.0, 0.66, 4.52367, 0.90453, 0.165832, 0.0016419),
            (0.1, 1.5, 0.5, 2.8265, 1.0821, 0.0924, 1.14e-4),
            (0.15, 1.2, 0.6, 2.1229, 1.5687, 0.0956, -1.04e-3),
        ] {
            let k = dispersion_wavenumber(t, d, G);
            let w = 2.0 * PI / t;
            assert!((w * w - G * k * (k * d).tanh()).abs() < 1e-12);
            assert!((2.0 * PI / k - l).abs() < 1e-4 * l, "L {}", 2.0 * PI / k);
            assert!((biesel_height_per_stroke(k * d) - m1).abs() < 1e-4);
            let s = piston_stroke(h, t, d, G);
            assert!((s - stroke).abs() < 6e-4 * stroke.max(0.1), "stroke {s}");
            let a2 = madsen_second_order_amplitude(h, t, d, G);
            assert!((a2 - e2).abs() < 0.02 * e2.abs(), "e2 {a2}");
            assert!(madsen_valid(h, l, d));
        }
    }

    /// Seed-paper waves: Stokes crest +0.0854 m and trough -0.0646 m (validation.md §9).
    #[test]
    fn stokes_crest_and_trough() {
        let k = dispersion_wavenumber(1.2, 0.6, G);
        assert!((k - 2.9597).abs() < 1e-4);
        let crest = stokes2_elevation(0.15, k, 0.6, 0.0);
        let trough = stokes2_elevation(0.15, k, 0.6, PI);
        assert!((crest - 0.0854).abs() < 1e-4, "{crest}");
        assert!((trough + 0.0646).abs() < 1e-4, "{trough}");
        // Crest minus trough is the height H.
        assert!((crest - trough - 0.15).abs() < 1e-12);
    }
}
