//! Equation of state (numerics.md A5).

/// Tait equation of state (Monaghan 1994; Batchelor 1967):
/// P = B [(rho/rho0)^gamma - 1], B = c0^2 rho0 / gamma. gamma = 7 is computed by
/// multiplications (numerics.md B9.3), other exponents by `powf`. rho/rho0 is formed as
/// rho (1/rho0), a product with a loop constant: one IEEE division a pair less on the GPU.
#[inline(always)]
pub fn tait_pressure(rho: f32, rho0: f32, b: f32, gamma: f32) -> f32 {
    let x = rho * (1.0 / rho0);
    let xg = if gamma == 7.0 {
        let x2 = x * x;
        x2 * x2 * x2 * x
    } else {
        x.powf(gamma)
    };
    b * (xg - 1.0)
}

/// Inverse of the Tait EOS: rho = rho0 (1 + P/B)^(1/gamma); used for the hydrostatic
/// initial density (formats.md §4.6) and by tests.
pub fn tait_density(p: f64, rho0: f64, b: f64, gamma: f64) -> f64 {
    rho0 * (1.0 + p / b).powf(1.0 / gamma)
}
