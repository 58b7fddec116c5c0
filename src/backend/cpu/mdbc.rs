//! The mDBC pass of the CPU backend (numerics.md A11.2): each boundary particle with a ghost
//! node takes the density extrapolated from the fluid around it, before the interaction.

use super::Particle;
use super::neighbours::{NbBuf, neighbours, rel};
use crate::backend::Setup;
use crate::backend::setup::MdbcSetup;
use crate::neighbour::cells::CellList;
use crate::physics::kernel::Kernel;
use crate::physics::mdbc::{GhostSums, mdbc_boundary_density, mdbc_ghost_pair};
use rayon::prelude::*;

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
            let pi = p[i].pos;
            let g = [
                pi[0] + n[0] as f64,
                pi[1] + n[1] as f64,
                pi[2] + n[2] as f64,
            ];
            let mut sums = GhostSums::default();
            neighbours::<D3>(&g, p, s, fc, buf, |nb| {
                for &j in &nb.j[..nb.n] {
                    let pj = &p[j as usize];
                    let (dx, dy, dz, r2) = rel::<D3>(&g, &pj.pos);
                    let r = r2.sqrt();
                    let w = K::w(r, &c.kernel);
                    let fac = K::fac(r, &c.kernel);
                    mdbc_ghost_pair(&mut sums, [dx, dy, dz], w, fac, c.mass_fluid, pj.rho);
                }
            });
            let dpos = [-n[0], -n[1], -n[2]];
            if let Some(r) = mdbc_boundary_density::<D3>(&sums, dpos, m.threshold, c.rho0) {
                *out = r;
            }
        });
}
