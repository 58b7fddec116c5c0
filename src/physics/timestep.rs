//! Variable time step (numerics.md A10).

/// DualSPHysics's variable time step (Monaghan & Kos 1999, with DualSPHysics's floor on the
/// sound speed; numerics.md A10):
/// dt = CFL min(dt_f, dt_cv), dt_f = sqrt(h / max|a|),
/// dt_cv = h / (max(c0, 10 v_max) + h max_ij(v_ij . r_ij / (r^2 + eta^2))).
/// `amax` is the interaction acceleration without gravity. Returns CFL min(dt_f, dt_cv).
pub fn variable_dt(h: f64, cfl: f64, cs0: f64, amax: f64, vmax: f64, visc_max: f64) -> f64 {
    let dt_f = if amax > 0.0 {
        (h / amax).sqrt()
    } else {
        f64::INFINITY
    };
    let dt_cv = h / (cs0.max(10.0 * vmax) + h * visc_max.max(0.0));
    cfl * dt_f.min(dt_cv)
}
