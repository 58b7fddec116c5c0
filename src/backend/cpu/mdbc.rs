//! The mDBC pass of the CPU backend (numerics.md A11.2): each boundary particle with a ghost
//! node takes the density extrapolated from the fluid around it, before the interaction.

use super::Particle;
use super::neighbours::{NbBuf, neighbours, rel};
use crate::backend::Setup;
use crate::backend::setup::MdbcSetup;
use crate::motion::{BodyStep, step_of};
use crate::neighbour::cells::CellList;
use crate::physics::kernel::Kernel;
use crate::physics::mdbc::{
    GhostSums, GhostVelocity, Mdbc2Sums, mdbc_boundary_density, mdbc_ghost_pair, mdbc2_ghost_pair,
    mdbc2_wall_state,
};
use rayon::prelude::*;

/// The fluid neighbours j of the ghost node at r_i + `n` (`n`: boundary particle i's vector to
/// it): f(r_g - r_j, W, F, j) for each, from the fluid cell list `fc`.
#[inline(always)]
fn for_ghost_neighbours<K: Kernel, const D3: bool>(
    p: &[Particle],
    i: usize,
    n: [f32; 3],
    s: &Setup,
    fc: &CellList,
    buf: &mut NbBuf,
    mut f: impl FnMut([f32; 3], f32, f32, &Particle),
) {
    let c = &s.pair;
    let pi = p[i].pos;
    let g = [
        pi[0] + n[0] as f64,
        pi[1] + n[1] as f64,
        pi[2] + n[2] as f64,
    ];
    neighbours::<D3>(&g, p, s, fc, buf, |nb| {
        for &j in &nb.j[..nb.n] {
            let pj = &p[j as usize];
            let (dx, dy, dz, r2) = rel::<D3>(&g, &pj.pos);
            let r = r2.sqrt();
            f([dx, dy, dz], K::w(r, &c.kernel), K::fac(r, &c.kernel), pj);
        }
    });
}

/// The new density of every boundary particle into `rho` (NaN: it keeps its own): the ghost
/// node of boundary particle i lies at r_i + `ghost_by_id[idp[i]]`; its fluid neighbours come
/// from the fluid cell list `fc`.
pub(super) fn ghost_densities<K: Kernel, const D3: bool>(
    p: &[Particle],
    idp: &[u32],
    s: &Setup,
    m: &MdbcSetup,
    fc: &CellList,
    rho: &mut [f32],
) {
    let c = &s.pair;
    rho.par_iter_mut()
        .enumerate()
        .with_min_len(64)
        .for_each_init(NbBuf::new, |buf, (i, out)| {
            *out = f32::NAN;
            let n = m.ghost_by_id[idp[i] as usize];
            if n == [0.0; 3] {
                return;
            }
            let mut sums = GhostSums::default();
            for_ghost_neighbours::<K, D3>(p, i, n, s, fc, buf, |r, w, fac, pj| {
                mdbc_ghost_pair(&mut sums, r, w, fac, c.mass_fluid, pj.rho);
            });
            let dpos = [-n[0], -n[1], -n[2]];
            if let Some(r) = mdbc_boundary_density::<D3>(&sums, dpos, m.threshold, c.rho0) {
                *out = r;
            }
        });
}

/// mDBC2 (`SlipMode` 2, 3): the new density of every boundary particle into `rho` (NaN: it
/// keeps its own) and its wall state (tangential velocity, on) into `wall`. A particle without
/// a ghost node keeps DBC: its own velocity, switched on. The wall's velocity is the
/// particle's own (that of its body, or zero), its acceleration that of its body's last move
/// in `steps`.
#[allow(clippy::too_many_arguments)]
pub(super) fn wall_states<K: Kernel, const D3: bool>(
    p: &[Particle],
    idp: &[u32],
    s: &Setup,
    m: &MdbcSetup,
    steps: &[BodyStep],
    fc: &CellList,
    rho: &mut [f32],
    wall: &mut [[f32; 4]],
) {
    rho.par_iter_mut()
        .zip(wall.par_iter_mut())
        .enumerate()
        .with_min_len(64)
        .for_each_init(NbBuf::new, |buf, (i, (out, w_out))| {
            *out = f32::NAN;
            let v_w = p[i].vel;
            *w_out = [v_w[0], v_w[1], v_w[2], 1.0];
            let n = m.ghost_by_id[idp[i] as usize];
            if n == [0.0; 3] {
                return;
            }
            let a_w = step_of(steps, idp[i]).map_or([0.0; 3], |st| st.acc);
            let (r, w) = match m.ghost_velocity {
                GhostVelocity::FirstOrder => {
                    wall_state::<K, D3, true>(p, i, n, s, m, fc, buf, v_w, a_w)
                }
                GhostVelocity::Shepard => {
                    wall_state::<K, D3, false>(p, i, n, s, m, fc, buf, v_w, a_w)
                }
            };
            *out = r;
            *w_out = w;
        });
}

/// Boundary particle i's density and wall state from the fluid around its ghost node (the
/// vector `n` away), its wall moving at `v_w` and accelerating at `a_w`; `FO`: the ghost
/// node's first-order velocity, else Shepard's.
#[allow(clippy::too_many_arguments)]
fn wall_state<K: Kernel, const D3: bool, const FO: bool>(
    p: &[Particle],
    i: usize,
    n: [f32; 3],
    s: &Setup,
    m: &MdbcSetup,
    fc: &CellList,
    buf: &mut NbBuf,
    v_w: [f32; 3],
    a_w: [f32; 3],
) -> (f32, [f32; 4]) {
    let c = &s.pair;
    let mut sums = Mdbc2Sums::default();
    for_ghost_neighbours::<K, D3>(p, i, n, s, fc, buf, |r, w, fac, pj| {
        mdbc2_ghost_pair::<FO>(&mut sums, r, w, fac, c.mass_fluid, pj.rho, pj.vel);
    });
    mdbc2_wall_state::<D3, FO>(&sums, m.slip, n, v_w, a_w, s.gravity, m.dp, c.cs0, c.rho0)
}
