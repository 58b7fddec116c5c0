//! Symplectic position-Verlet scheme (Leimkuhler & Matthews 2016; density update of
//! Parshikov et al. 2000; numerics.md A9.2).

/// Predictor: r^{n+1/2} = r^n + dt/2 v^n, v^{n+1/2} = v^n + dt/2 A^n,
/// rho^{n+1/2} = rho^n + dt/2 D^n.
#[inline(always)]
pub fn symplectic_predictor(
    v: [f32; 3],
    rho: f32,
    a: [f32; 3],
    drho: f32,
    dt: f64,
) -> ([f64; 3], [f32; 3], f32) {
    let hdt = 0.5 * dt;
    let hf = hdt as f32;
    (
        std::array::from_fn(|k| hdt * v[k] as f64),
        [v[0] + hf * a[0], v[1] + hf * a[1], v[2] + hf * a[2]],
        rho + hf * drho,
    )
}

/// Corrector: v^{n+1} = v^n + dt A^{n+1/2}, r^{n+1} = r^n + dt/2 (v^n + v^{n+1}),
/// rho^{n+1} = rho^n (2 - eps)/(2 + eps), eps = -D^{n+1/2}/rho^{n+1/2} dt (the (1,1) Padé
/// form of rho^n exp(dt D/rho)). Returns (displacement from r^n, v^{n+1}, rho^{n+1}); the
/// backends move particles from r^{n+1/2} by dt/2 v^{n+1}, which is the same position.
#[inline(always)]
pub fn symplectic_corrector(
    v_n: [f32; 3],
    rho_n: f32,
    rho_half: f32,
    a: [f32; 3],
    drho: f32,
    dt: f64,
) -> ([f64; 3], [f32; 3], f32) {
    let f = dt as f32;
    let v1 = [v_n[0] + f * a[0], v_n[1] + f * a[1], v_n[2] + f * a[2]];
    let d = std::array::from_fn(|k| 0.5 * dt * (v_n[k] as f64 + v1[k] as f64));
    let eps = -drho / rho_half * f;
    (d, v1, rho_n * (2.0 - eps) / (2.0 + eps))
}
