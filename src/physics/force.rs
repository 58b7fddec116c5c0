//! Fluid force on a boundary block: the `<force>` gauge (formats.md §5.3).

/// Pressure force that fluid particle j exerts on boundary particle b: the pressure part of
/// the momentum equation (numerics.md A4) times the boundary mass,
///
/// F_bj = -m_b m_j (P_b + P_j) / (rho_b rho_j) grad_b W_bj = s r_bj,
///
/// returning s (`fac` = F(r) = (1/r) dW/dr, so grad_b W_bj = fac r_bj). The form is
/// antisymmetric in b and j, so the sum over a block's particles and their fluid neighbours
/// is minus the pressure force the block exerts on the fluid in the pair loop (Monaghan 2005,
/// Rep. Prog. Phys. 68:1703, §3). It holds the pressure part only: the viscous part (nu of
/// water) is negligible for a wall loaded by waves, and the cubic spline's tensile correction
/// is a numerical stabiliser, not a load.
#[inline(always)]
pub fn boundary_pressure_force(
    mass_b: f32,
    mass_j: f32,
    p_b: f32,
    p_j: f32,
    rho_b: f32,
    rho_j: f32,
    fac: f32,
) -> f32 {
    -mass_b * mass_j * (p_b + p_j) / (rho_b * rho_j) * fac
}
