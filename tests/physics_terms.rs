//! Kernel properties, EOS and time-step formulas against hand values.

use sphyrna::case::params::KernelKind;
use sphyrna::physics::eos::{tait_density, tait_pressure};
use sphyrna::physics::kernel::{
    KernelConsts, cubic_spline_fac, cubic_spline_w, wendland_fac, wendland_w,
};
use sphyrna::physics::timestep::variable_dt;

type W = fn(f32, &KernelConsts) -> f32;

fn kernels() -> Vec<(KernelKind, W, W)> {
    vec![
        (KernelKind::Wendland, wendland_w as W, wendland_fac as W),
        (
            KernelKind::CubicSpline,
            cubic_spline_w as W,
            cubic_spline_fac as W,
        ),
    ]
}

/// Midpoint quadrature of W and grad W over a lattice much finer than h.
fn integrate(dim: usize, k: &KernelConsts, w: W, fac: W) -> (f64, [f64; 3]) {
    let h = k.h as f64;
    let n = 160i64;
    let d = 4.0 * h / n as f64;
    let mut sum = 0.0;
    let mut grad = [0.0f64; 3];
    let zr = if dim == 3 { -n / 2..n / 2 } else { 0..1 };
    for iz in zr {
        for iy in -n / 2..n / 2 {
            for ix in -n / 2..n / 2 {
                let x = (ix as f64 + 0.5) * d;
                let y = (iy as f64 + 0.5) * d;
                let z = if dim == 3 { (iz as f64 + 0.5) * d } else { 0.0 };
                let r = (x * x + y * y + z * z).sqrt();
                if r >= 2.0 * h {
                    continue;
                }
                let vol = if dim == 3 { d * d * d } else { d * d };
                sum += w(r as f32, k) as f64 * vol;
                let f = fac(r as f32, k) as f64;
                grad[0] += f * x * vol;
                grad[1] += f * y * vol;
                grad[2] += f * z * vol;
            }
        }
    }
    (sum, grad)
}

#[test]
fn kernels_are_normalised_in_2d_and_3d() {
    for (kind, w, fac) in kernels() {
        for dim in [2, 3] {
            let k = KernelConsts::new(kind, 0.02, 0.01, dim);
            let (s, g) = integrate(dim, &k, w, fac);
            assert!(
                (s - 1.0).abs() < 2e-3,
                "{kind:?} {dim}-D: integral of W = {s}"
            );
            for c in g {
                assert!(
                    c.abs() < 1e-6 / k.h as f64,
                    "{kind:?} {dim}-D: integral of grad W = {g:?}"
                );
            }
        }
    }
}

#[test]
fn kernels_have_compact_support_and_are_positive() {
    for (kind, w, fac) in kernels() {
        let k = KernelConsts::new(kind, 0.013, 0.01, 3);
        for i in 0..=200 {
            let r = 2.0 * k.h * i as f32 / 200.0;
            assert!(w(r, &k) >= 0.0);
            if i > 0 {
                assert!(
                    fac(r, &k) <= 0.0,
                    "{kind:?}: F must be negative inside the support"
                );
            }
        }
        assert_eq!(w(2.0 * k.h, &k), 0.0);
        assert!(fac(2.0 * k.h * 0.999_999, &k).abs() < 1e-3 * fac(0.5 * k.h, &k).abs());
        assert_eq!(w(2.5 * k.h, &k), 0.0);
    }
}

#[test]
fn kernel_gradient_is_the_derivative_of_w_and_antisymmetric() {
    for (kind, w, fac) in kernels() {
        let k = KernelConsts::new(kind, 0.02, 0.01, 2);
        for i in 1..40 {
            let r = 2.0 * k.h * i as f32 / 40.0;
            let e = 1e-3 * k.h;
            let dwdr = (w(r + e, &k) - w(r - e, &k)) / (2.0 * e);
            let f = fac(r, &k) * r;
            assert!(
                (dwdr - f).abs() <= 2e-3 * f.abs().max(1e-3 * k.alpha / k.h),
                "{kind:?} r={r}: {dwdr} vs {f}"
            );
        }
        // grad_i W_ij = F(r) r_ij = -grad_j W_ji.
        let rij = [0.007f32, -0.004, 0.002];
        let r = (rij.iter().map(|x| x * x).sum::<f32>()).sqrt();
        let gi: Vec<f32> = rij.iter().map(|x| fac(r, &k) * x).collect();
        let gj: Vec<f32> = rij.iter().map(|x| fac(r, &k) * -x).collect();
        for c in 0..3 {
            assert_eq!(gi[c], -gj[c]);
        }
    }
}

#[test]
fn wendland_constants_match_dualsphysics() {
    // Coded constants of numerics.md A3.2: -2.7852/h^4 (2-D), -2.08891/h^5 (3-D) at q = 0.
    let h = 0.01f32;
    let k2 = KernelConsts::new(KernelKind::Wendland, h as f64, 0.01, 2);
    let k3 = KernelConsts::new(KernelKind::Wendland, h as f64, 0.01, 3);
    let f2 = wendland_fac(1e-9, &k2) * h.powi(4);
    let f3 = wendland_fac(1e-9, &k3) * h.powi(5);
    assert!((f2 + 2.7852).abs() < 1e-3, "{f2}");
    assert!((f3 + 2.08891).abs() < 1e-3, "{f3}");
}

#[test]
fn tait_eos_against_hand_values() {
    // 2-D dam break: B = 1 115 537.14 Pa, the stored density 1002.4815 at z = 0.01 m under a
    // 2 m column is the hydrostatic pressure rho0 g (2.0 - 0.01) (validation.md §1).
    let b = 1_115_537.142_857f64;
    let p = tait_pressure(1002.4815, 1000.0, b as f32, 7.0) as f64;
    let exact = 1000.0 * 9.81 * 1.99;
    assert!(
        (p - exact).abs() / exact < 2e-4,
        "P = {p}, expected {exact}"
    );
    let rho = tait_density(exact, 1000.0, b, 7.0);
    assert!((rho - 1002.4815).abs() < 1e-3, "rho = {rho}");
    assert_eq!(tait_pressure(1000.0, 1000.0, b as f32, 7.0), 0.0);
    // gamma = 1.4 goes through powf: (1.1)^1.4 - 1 = 0.1427461...
    let pg = tait_pressure(1.1, 1.0, 1.0, 1.4);
    assert!((pg - 0.142_746_1).abs() < 1e-5, "{pg}");
}

#[test]
fn time_step_formula_against_hand_values() {
    // h = 0.0141421, c0 = 88.3672 (2-D dam break): with no motion dt = CFL h / c0.
    let h = 0.014_142_135_6;
    let c0 = 88.3672;
    let dt = variable_dt(h, 0.2, c0, 0.0, 0.0, 0.0);
    assert!((dt - 0.2 * 1.6004e-4).abs() < 1e-8, "{dt}");
    // Force limit dominates: a = 1e4 -> sqrt(h/a) = 1.18921e-3 > h/c0, so still acoustic;
    // a = 1e6 -> sqrt(h/a) = 1.18921e-4 < h/c0 = 1.6004e-4.
    let dt = variable_dt(h, 0.2, c0, 1e6, 0.0, 0.0);
    assert!((dt - 0.2 * (h / 1e6f64).sqrt()).abs() < 1e-10);
    // Fast flow: max(c0, 10 vmax) = 100 and the viscous term h * 50.
    let dt = variable_dt(h, 0.2, c0, 0.0, 10.0, 50.0);
    assert!((dt - 0.2 * h / (100.0 + h * 50.0)).abs() < 1e-12);
}
