//! Verlet scheme of DualSPHysics (Verlet 1967; numerics.md A9.1).

/// Position update shared by leapfrog and Euler steps:
/// dr = dt v^n + dt^2/2 A^n, A = a + g.
#[inline(always)]
pub fn verlet_displacement(v: [f32; 3], a: [f32; 3], dt: f64) -> [f64; 3] {
    std::array::from_fn(|k| dt * v[k] as f64 + 0.5 * dt * dt * a[k] as f64)
}

/// Leapfrog velocity and density: v^{n+1} = v^{n-1} + 2 dt A^n, rho^{n+1} = rho^{n-1} + 2 dt D^n.
/// Euler step (every `VerletSteps`): v^{n+1} = v^n + dt A^n, rho^{n+1} = rho^n + dt D^n.
/// `prev` is (v, rho) at n-1 for leapfrog, at n for Euler.
#[inline(always)]
pub fn verlet_velocity_density(
    prev_v: [f32; 3],
    prev_rho: f32,
    a: [f32; 3],
    drho: f32,
    dt: f64,
    euler: bool,
) -> ([f32; 3], f32) {
    let f = if euler { dt } else { 2.0 * dt } as f32;
    (
        [
            prev_v[0] + f * a[0],
            prev_v[1] + f * a[1],
            prev_v[2] + f * a[2],
        ],
        prev_rho + f * drho,
    )
}
