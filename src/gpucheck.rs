//! `sphyrna gpu-check`: CPU against GPU, pair term by pair term and over whole runs; prints
//! PASS/FAIL lines (scripts/gpu-check.sh). Needs a binary built with CUDA and a GPU.

use crate::backend::{Setup, Snapshot};
use crate::case::{self, Overrides};
use crate::error::Result;
use crate::run::{Device, make_backend};
use std::path::Path;

/// Deterministic pseudo-random numbers in [0, 1) (xorshift64*).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f32 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        ((self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 40) as f32) / (1u64 << 24) as f32
    }
}

/// CPU values of the 11 outputs of `pair_terms_check` (cuda/sph.cu) for one input row.
pub fn cpu_pair_terms(k: &crate::physics::KernelConsts, a: &[f32]) -> [f32; 11] {
    use crate::physics::ddt::{density_diffusion, fourtakas_hydrostatic_density, fourtakas_series};
    use crate::physics::eos::tait_pressure;
    use crate::physics::force::boundary_pressure_force;
    use crate::physics::kernel::*;
    use crate::physics::viscosity::{artificial_viscosity_pi, laminar_viscosity_factor};
    let r = a[0];
    [
        wendland_w(r, k),
        wendland_fac(r, k),
        cubic_spline_w(r, k),
        cubic_spline_fac(r, k),
        cubic_spline_tensile_correction(a[1], k.w_dp, a[2], a[3], a[4], a[5]),
        tait_pressure(a[3], 1000.0, a[6], 7.0) + tait_pressure(a[5] * 0.001, 1.0, a[6], 1.4),
        artificial_viscosity_pi(a[2] * 1e-4, a[7], k.h, 40.0, 0.02, a[3], a[5]),
        laminar_viscosity_factor(0.1, 1e-6, a[1], a[7], a[3], a[5]),
        fourtakas_hydrostatic_density(a[4] * 1e-7, &fourtakas_series(1000.0, 0.05, 1.0 / 7.0)),
        density_diffusion(0.2, 1e-4, a[3], a[5], a[6] * 1e-6, a[1], a[7]),
        boundary_pressure_force(0.1, 0.09, a[2], a[4], a[3], a[5], wendland_fac(r, k)),
    ]
}

/// Two-phase constants for the pair-term check: water (c0 50 m/s) and air (c0 400 m/s, with
/// cohesion), a background pressure of 10 Pa.
pub fn mp_check_consts() -> crate::physics::multiphase::MpConsts {
    use crate::physics::multiphase::{MpConsts, PhaseConsts};
    let phase = |rho0: f32, c0: f32, gamma: f32, colour: f32, a: f32| PhaseConsts {
        rho0,
        b: c0 * c0 * rho0 / gamma,
        gamma,
        inv_gamma: 1.0 / gamma,
        cs0: c0,
        mass: rho0 * 1e-4,
        visco: 1e-6,
        mu: 1e-6 * rho0,
        colour,
        cohesion_a: a,
        ..Default::default()
    };
    let mut m = MpConsts::default();
    m.phases[0] = phase(1000.0, 50.0, 7.0, 0.0, 0.0);
    m.phases[1] = phase(1.2, 400.0, 1.4, 1.0, 0.5);
    m.p_background = 10.0;
    m.eps_over_h = 0.5;
    m.sigma = 0.0728;
    m.w0 = 1234.5;
    m.nphases = 2;
    m
}

/// CPU values of the 13 outputs of `mp_pair_terms_check` (cuda/multiphase.cuh).
pub fn cpu_mp_pair_terms(m: &crate::physics::multiphase::MpConsts, a: &[f32]) -> [f32; 13] {
    use crate::physics::multiphase::*;
    let (n, ok) = interface_normal([a[1] - 0.5, a[2] - 0.5, a[3] - 0.5], a[4] * 10.0);
    let (num, den) = curvature_terms(
        a[5],
        [a[4], a[7], a[6]],
        [a[1], a[2], a[3]],
        a[6],
        [a[7], a[4], a[0]],
        a[3],
    );
    let f = csf_acceleration(
        0.0728,
        a[1] * 100.0,
        [a[2], a[3], a[4]],
        1.0 / (a[0] * 1000.0),
    );
    [
        phase_pressure(a[0] * m.phases[0].rho0, &m.phases[0], m.p_background),
        phase_pressure(a[0] * m.phases[1].rho0, &m.phases[1], m.p_background),
        gas_cohesion_term(a[1], 1.2, 1.0 / (a[0] * 1.2), 1.0 / (a[2] * 1.2)),
        pair_viscosity_sum(a[3], a[4], false),
        pair_viscosity_sum(a[3], a[4], true),
        multiphase_laminar_factor(
            a[5],
            a[3] + a[4],
            a[6],
            a[7],
            1.0 / (a[0] * 1000.0),
            1.0 / (a[2] * 1.2),
        ),
        smoothed_colour(if a[1] > 0.5 { 1.0 } else { 0.0 }, m.w0, a[3] * a[5], a[5]),
        colour_gradient_term(a[5], a[1], a[2] - 0.5, a[6]),
        if ok {
            (n[0] + 2.0) + 10.0 * (n[1] + 2.0) + 100.0 * (n[2] + 2.0)
        } else {
            -9.0
        },
        num,
        den,
        f[0] + 2.0 * f[1] + 3.0 * f[2],
        interface_pair_pressure(1e4 * a[1], 10.0 * a[2], 1000.0 * a[0], 1.2 * a[3] + 0.1),
    ]
}

/// Random rows for the two-phase check: a density ratio rho/rho0 in [0.98, 1.02], then
/// seven numbers in [0, 1).
pub fn random_mp_inputs(n: usize) -> Vec<f32> {
    let mut g = Rng(0xD1B5_4A32_D192_ED03);
    let mut v = Vec::with_capacity(8 * n);
    for _ in 0..n {
        v.push(0.98 + 0.04 * g.next());
        for _ in 0..7 {
            v.push(g.next());
        }
    }
    v
}

/// Random input rows for the pair-term check: r in (0, 2h), pressures, densities, factors.
pub fn random_pair_inputs(k: &crate::physics::KernelConsts, n: usize) -> Vec<f32> {
    let mut g = Rng(0x9E37_79B9_7F4A_7C15);
    let mut v = Vec::with_capacity(8 * n);
    for _ in 0..n {
        v.push(2.0 * k.h * (0.001 + 0.998 * g.next()));
        v.push(k.alpha * g.next());
        v.push(2e4 * (g.next() - 0.3));
        v.push(980.0 + 60.0 * g.next());
        v.push(2e4 * (g.next() - 0.3));
        v.push(980.0 + 60.0 * g.next());
        v.push(1e5 + 1e6 * g.next());
        v.push(1.0 / (k.h * k.h * (0.01 + g.next())));
    }
    v
}

/// Rows of one ghost node's neighbourhood in the mDBC twin check (`MDBC_CHECK_GROUP` of
/// cuda/mdbc.cuh).
pub const MDBC_CHECK_GROUP: usize = 24;

/// Random neighbourhoods of ghost nodes for the mDBC check (layout of `mdbc_check` in
/// cuda/mdbc.cuh): in group g, `MDBC_CHECK_GROUP` neighbours within reach 2h (a third of the
/// groups reaching only 1.4h on one side, so that their moment matrix is poorly conditioned,
/// and one group in ten of a single neighbour: the Shepard fallback), densities 990 to 1010,
/// r_b - r_g of up to 2 dp, the mass (dp^dim rho0) and rho0 1000, in `dim` dimensions.
pub fn random_mdbc_inputs(
    k: &crate::physics::KernelConsts,
    dp: f32,
    dim: usize,
    groups: usize,
) -> Vec<f32> {
    let mut g = Rng(0xA076_1D64_78BD_642F);
    let mut v = vec![0f32; 8 * MDBC_CHECK_GROUP * groups];
    for grp in 0..groups {
        let lone = grp % 10 == 9;
        let half = grp % 3 == 1;
        for q in 0..MDBC_CHECK_GROUP {
            let row = &mut v[8 * (MDBC_CHECK_GROUP * grp + q)..][..8];
            let reach = if lone && q > 0 { 3.0 } else { 2.0 } * k.h;
            row[0] = reach * (2.0 * g.next() - 1.0);
            row[1] = if dim == 3 {
                reach * (2.0 * g.next() - 1.0)
            } else {
                0.0
            };
            row[2] = reach * (2.0 * g.next() - 1.0);
            if lone && q > 0 {
                row[0] = row[0].signum() * (2.0 * k.h + row[0].abs());
            }
            if half {
                row[2] = row[2].min(0.7 * k.h);
            }
            row[3] = 990.0 + 20.0 * g.next();
            row[4] = 2.0 * dp * (2.0 * g.next() - 1.0);
            row[5] = 2.0 * dp * (2.0 * g.next() - 1.0);
            row[6] = -2.0 * dp * g.next();
        }
        let base = 8 * MDBC_CHECK_GROUP * grp;
        v[base + 7] = 1000.0 * dp.powi(dim as i32);
        v[base + 8 + 7] = 1000.0;
        v[base + 16 + 7] = dim as f32;
    }
    v
}

/// The CPU value of `mdbc_check` for one group of rows (src/physics/mdbc.rs): the boundary
/// density, NaN when left as it is.
pub fn cpu_mdbc_check(k: &crate::physics::KernelConsts, a: &[f32]) -> f32 {
    use crate::physics::kernel::{wendland_fac, wendland_w};
    use crate::physics::mdbc::{GhostSums, mdbc_boundary_density, mdbc_ghost_pair};
    let d3 = a[16 + 7] > 2.5;
    let mut s = GhostSums::default();
    for row in a.chunks(8).take(MDBC_CHECK_GROUP) {
        let r = [row[0], if d3 { row[1] } else { 0.0 }, row[2]];
        let d = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        if d >= 2.0 * k.h {
            continue;
        }
        mdbc_ghost_pair(
            &mut s,
            r,
            wendland_w(d, k),
            wendland_fac(d, k),
            a[7],
            row[3],
        );
    }
    let dpos = [a[4], if d3 { a[5] } else { 0.0 }, a[6]];
    let rho = if d3 {
        mdbc_boundary_density::<true>(&s, dpos, 0.0, a[8 + 7])
    } else {
        mdbc_boundary_density::<false>(&s, dpos, 0.0, a[8 + 7])
    };
    rho.unwrap_or(f32::NAN)
}

/// Random neighbourhoods of ghost nodes for the mDBC2 check (layout of `mdbc2_check` in
/// cuda/mdbc.cuh): those of [`random_mdbc_inputs`] with fluid velocities of up to 1 m/s, a
/// third of the groups with no neighbour inside the support (switched off); rows 6 to 8 hold
/// the vector to the ghost node (1.5 dp along a random direction), the wall's velocity and
/// g - a_w, and the group's first rows the mode (2 or 3), dp and c0 besides; row 6's last
/// float 1 (first-order ghost velocity) in groups 2 and 3 of every 4, 0 (Shepard) in the others.
/// In 3-D the neighbours of the first-order groups lie near the nodes of a cube of 3 x 3 x 3
/// nodes 0.8 h apart about the ghost node (less rows 6 to 8), each weighing as 8 particles:
/// random ones seldom give a well-conditioned fit there.
pub fn random_mdbc2_inputs(
    k: &crate::physics::KernelConsts,
    dp: f32,
    dim: usize,
    groups: usize,
) -> Vec<f32> {
    let mut v = random_mdbc_inputs(k, dp, dim, groups);
    let mut g = Rng(0x9E37_79B9_7F4A_7C15);
    for grp in 0..groups {
        let base = 8 * MDBC_CHECK_GROUP * grp;
        let dry = grp % 3 == 2;
        let first_order = (grp / 2) % 2 == 1;
        for q in 0..MDBC_CHECK_GROUP {
            let row = &mut v[base + 8 * q..][..8];
            if first_order && dim == 3 {
                let node = [q % 3, (q / 3) % 3, q / 9].map(|i| i as f32 - 1.0);
                for (c, n) in [0, 1, 2].into_iter().zip(node) {
                    row[c] = 0.8 * k.h * (n + 0.2 * (g.next() - 0.5));
                }
            }
            if dry {
                row[0] = row[0].signum() * (2.0 * k.h + row[0].abs());
            }
            for c in 4..7 {
                row[c] = 2.0 * g.next() - 1.0;
            }
            if dim == 2 {
                row[5] = 0.0;
            }
        }
        let angle = std::f32::consts::TAU * g.next();
        let elev = if dim == 3 { g.next() - 0.5 } else { 0.0 };
        let nor = [
            1.5 * dp * angle.cos(),
            1.5 * dp * elev,
            1.5 * dp * angle.sin(),
        ];
        for c in 0..3 {
            v[base + 48 + c] = nor[c];
            v[base + 56 + c] = 0.2 * (2.0 * g.next() - 1.0);
            v[base + 64 + c] = [0.3, 0.0, -9.81][c] + (2.0 * g.next() - 1.0);
        }
        v[base + 48 + 7] = if first_order { 1.0 } else { 0.0 };
        if first_order && dim == 3 {
            // Each of the 21 neighbours weighs as 8 particles would: the moment matrix of a
            // full 3-D support, whose determinant passes MDBC_DET_LIMIT.
            v[base + 7] *= 8.0;
        }
        if dim == 2 {
            v[base + 57] = 0.0;
        }
        v[base + 24 + 7] = if grp % 2 == 0 { 2.0 } else { 3.0 };
        v[base + 32 + 7] = dp;
        v[base + 40 + 7] = 20.0;
    }
    v
}

/// The CPU values of `mdbc2_check` for one group of rows (src/physics/mdbc.rs): the boundary
/// density, the wall state, the submersion sum, the ghost density (rho0 when dry) and 1 where
/// the first-order ghost velocity was taken.
pub fn cpu_mdbc2_check(k: &crate::physics::KernelConsts, a: &[f32]) -> [f32; 8] {
    if a[48 + 7] > 0.5 {
        cpu_mdbc2_check_of::<true>(k, a)
    } else {
        cpu_mdbc2_check_of::<false>(k, a)
    }
}

fn cpu_mdbc2_check_of<const FO: bool>(k: &crate::physics::KernelConsts, a: &[f32]) -> [f32; 8] {
    use crate::physics::kernel::{wendland_fac, wendland_w};
    use crate::physics::mdbc::{
        Mdbc2Sums, SlipMode, mdbc2_first_order_row, mdbc2_ghost_density, mdbc2_ghost_pair,
        mdbc2_wall_state,
    };
    let d3 = a[16 + 7] > 2.5;
    let mut s = Mdbc2Sums::default();
    for (q, row) in a.chunks(8).take(MDBC_CHECK_GROUP).enumerate() {
        if (6..=8).contains(&q) {
            continue;
        }
        let r = [row[0], if d3 { row[1] } else { 0.0 }, row[2]];
        let d = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
        if d >= 2.0 * k.h {
            continue;
        }
        let w = wendland_w(d, k);
        let f = wendland_fac(d, k);
        mdbc2_ghost_pair::<FO>(&mut s, r, w, f, a[7], row[3], [row[4], row[5], row[6]]);
    }
    let nor = [a[48], if d3 { a[49] } else { 0.0 }, a[50]];
    let v_w = [a[56], a[57], a[58]];
    let g_a = [a[64], a[65], a[66]];
    let mode = if a[24 + 7] > 2.5 {
        SlipMode::FreeSlip
    } else {
        SlipMode::NoSlip
    };
    let (dp, cs0, rho0) = (a[32 + 7], a[40 + 7], a[8 + 7]);
    let (rho, w) = if d3 {
        mdbc2_wall_state::<true, FO>(&s, mode, nor, v_w, [0.0; 3], g_a, dp, cs0, rho0)
    } else {
        mdbc2_wall_state::<false, FO>(&s, mode, nor, v_w, [0.0; 3], g_a, dp, cs0, rho0)
    };
    let ghost = match (s.submerged > 0.0, d3) {
        (false, _) => rho0,
        (true, true) => mdbc2_ghost_density::<true>(&s.base, dp, rho0),
        (true, false) => mdbc2_ghost_density::<false>(&s.base, dp, rho0),
    };
    let fit = if d3 {
        mdbc2_first_order_row::<true>(&s.base, dp)
    } else {
        mdbc2_first_order_row::<false>(&s.base, dp)
    };
    let first_order = FO && s.submerged > 0.0 && fit.is_some();
    let fo = if first_order { 1.0 } else { 0.0 };
    [rho, w[0], w[1], w[2], w[3], s.submerged, ghost, fo]
}

fn line(ok: bool, what: &str, detail: String) -> bool {
    println!("{} {what}: {detail}", if ok { "PASS" } else { "FAIL" });
    ok
}

/// Relative difference with an absolute floor relative to the row's scale.
#[cfg(sphyrna_cuda)]
fn rel(a: f32, b: f32, scale: f32) -> f32 {
    (a - b).abs() / a.abs().max(b.abs()).max(scale)
}

#[cfg(sphyrna_cuda)]
fn pair_check() -> Result<bool> {
    use crate::case::params::KernelKind;
    const N: usize = 11;
    let mut ok = true;
    for (dim, h) in [(2usize, 0.0141f64), (3, 0.04)] {
        let k = crate::physics::KernelConsts::new(KernelKind::Wendland, h, h / 1.41, dim);
        let n = 100_000;
        let input = random_pair_inputs(&k, n);
        let gpu = crate::backend::cuda::gpu_pair_terms(k, &input, 0)?;
        let mut worst = [0f32; N];
        let mut scale = [0f32; N];
        for i in 0..n {
            let c = cpu_pair_terms(&k, &input[8 * i..8 * i + 8]);
            for t in 0..N {
                scale[t] = scale[t].max(c[t].abs());
            }
        }
        // tait_pressure (B (x^gamma - 1)) and density_diffusion (rho_i - rho_j) subtract
        // nearly equal numbers: one ulp of x^gamma (powf differs by an ulp between libm and
        // CUDA) or of an input is a large relative change of a result near zero. The EOS is
        // therefore compared relative to its pressure scale (about B), the diffusion with a
        // floor of 1e-4 of its scale, the other terms with 1e-6.
        let floor = |t: usize| match t {
            5 => 1.0,
            9 => 1e-4,
            _ => 1e-6,
        };
        for i in 0..n {
            let c = cpu_pair_terms(&k, &input[8 * i..8 * i + 8]);
            for t in 0..N {
                worst[t] = worst[t].max(rel(c[t], gpu[N * i + t], floor(t) * scale[t]));
            }
        }
        let names = [
            "wendland_w",
            "wendland_fac",
            "cubic_spline_w",
            "cubic_spline_fac",
            "cubic_spline_tensile_correction",
            "tait_pressure",
            "artificial_viscosity_pi",
            "laminar_viscosity_factor",
            "fourtakas_hydrostatic_density",
            "density_diffusion",
            "boundary_pressure_force",
        ];
        for t in 0..N {
            ok &= line(
                worst[t] < 1e-5,
                &format!("pair term {} ({dim}-D, {n} random pairs)", names[t]),
                format!("max relative difference {:.2e}", worst[t]),
            );
        }
    }
    Ok(ok)
}

#[cfg(sphyrna_cuda)]
fn mp_pair_check() -> Result<bool> {
    let m = mp_check_consts();
    let n = 100_000;
    let input = random_mp_inputs(n);
    let gpu = crate::backend::cuda::gpu_mp_pair_terms(m, &input, 0)?;
    let mut scale = [0f32; 13];
    let cpu: Vec<[f32; 13]> = (0..n)
        .map(|i| cpu_mp_pair_terms(&m, &input[8 * i..8 * i + 8]))
        .collect();
    for c in &cpu {
        for t in 0..13 {
            scale[t] = scale[t].max(c[t].abs());
        }
    }
    // The EOS subtracts nearly equal numbers (see pair_check) and the curvature numerator
    // is a dot product of differences of normals: both are compared to their scale.
    let floor = |t: usize| match t {
        0 | 1 | 9 => 1.0,
        _ => 1e-6,
    };
    // interface_normal is discontinuous at |grad C| = eps/h: rows within 1e-4 of the threshold
    // may fall on either side (one rounding of |grad C|^2) and are left out of its check.
    let near_threshold = |a: &[f32]| {
        let g2: f32 = [a[1] - 0.5, a[2] - 0.5, a[3] - 0.5]
            .iter()
            .map(|x| x * x)
            .sum();
        let e2 = (a[4] * 10.0) * (a[4] * 10.0);
        (g2 - e2).abs() < 1e-4 * e2
    };
    let mut skipped = 0;
    let mut worst = [0f32; 13];
    let mut worst_row = [0usize; 13];
    for (i, c) in cpu.iter().enumerate() {
        let skip8 = near_threshold(&input[8 * i..8 * i + 8]);
        skipped += skip8 as usize;
        for t in 0..13 {
            if t == 8 && skip8 {
                continue;
            }
            let r = rel(c[t], gpu[13 * i + t], floor(t) * scale[t]);
            if r > worst[t] {
                worst[t] = r;
                worst_row[t] = i;
            }
        }
    }
    let names = [
        "phase_pressure (liquid)",
        "phase_pressure (gas, cohesion, background)",
        "gas_cohesion_term",
        "pair_viscosity_sum (arithmetic)",
        "pair_viscosity_sum (harmonic)",
        "multiphase_laminar_factor",
        "smoothed_colour",
        "colour_gradient_term",
        "interface_normal",
        "curvature_terms (numerator)",
        "curvature_terms (denominator)",
        "csf_acceleration",
        "interface_pair_pressure",
    ];
    let mut ok = true;
    for t in 0..13 {
        let rows = if t == 8 { n - skipped } else { n };
        let i = worst_row[t];
        let detail = if worst[t] < 1e-5 {
            String::new()
        } else {
            format!(
                " (row {:?}: CPU {} GPU {})",
                &input[8 * i..8 * i + 8],
                cpu[i][t],
                gpu[13 * i + t]
            )
        };
        ok &= line(
            worst[t] < 1e-5,
            &format!("two-phase pair term {} ({rows} random rows)", names[t]),
            format!("max relative difference {:.2e}{detail}", worst[t]),
        );
    }
    Ok(ok)
}

/// The mDBC twins on random ghost-node neighbourhoods, in 2-D and 3-D: the boundary density
/// of the first-order extrapolation, or of its Shepard fallback.
#[cfg(sphyrna_cuda)]
fn mdbc_check() -> Result<bool> {
    use crate::case::params::KernelKind;
    let mut ok = true;
    for (dim, dp) in [(2usize, 0.01f32), (3, 0.02)] {
        let h = 1.2 * dp * (dim as f32).sqrt();
        let k = crate::physics::KernelConsts::new(KernelKind::Wendland, h as f64, dp as f64, dim);
        let groups = 20_000;
        let input = random_mdbc_inputs(&k, dp, dim, groups);
        let gpu = crate::backend::cuda::gpu_mdbc_check(k, &input, 0)?;
        let mut worst = 0f32;
        let mut shepard = 0usize;
        for g in 0..groups {
            let rows = &input[8 * MDBC_CHECK_GROUP * g..][..8 * MDBC_CHECK_GROUP];
            let c = cpu_mdbc_check(&k, rows);
            let d = gpu[MDBC_CHECK_GROUP * g];
            shepard += (g % 10 == 9) as usize;
            worst = worst.max(if c.is_nan() && d.is_nan() {
                0.0
            } else {
                (c - d).abs() / c.abs().max(1.0)
            });
        }
        ok &= line(
            worst < 1e-5,
            &format!(
                "mdbc_ghost_pair + mdbc_boundary_density ({dim}-D, {groups} random ghost nodes of {MDBC_CHECK_GROUP} neighbours, {shepard} of one)"
            ),
            format!("max relative difference {worst:.2e}"),
        );
    }
    Ok(ok)
}

#[cfg(not(sphyrna_cuda))]
fn mdbc_check() -> Result<bool> {
    pair_check()
}

/// The mDBC2 twins on random ghost nodes, wet and dry, no-slip and free slip: the boundary
/// density (relative), the wall state and the ghost density; the submersion sum relative to
/// the largest of its terms' scale.
#[cfg(sphyrna_cuda)]
fn mdbc2_check() -> Result<bool> {
    use crate::case::params::KernelKind;
    let mut ok = true;
    for (dim, dp) in [(2usize, 0.01f32), (3, 0.02)] {
        let h = 1.2 * dp * (dim as f32).sqrt();
        let k = crate::physics::KernelConsts::new(KernelKind::Wendland, h as f64, dp as f64, dim);
        let groups = 20_000;
        let input = random_mdbc2_inputs(&k, dp, dim, groups);
        let gpu = crate::backend::cuda::gpu_mdbc2_check(k, &input, 0)?;
        let (mut rho, mut vel, mut sub, mut off, mut fo) = (0f32, 0f32, 0f32, 0usize, 0usize);
        let mut flags = true;
        for g in 0..groups {
            let rows = &input[8 * MDBC_CHECK_GROUP * g..][..8 * MDBC_CHECK_GROUP];
            let c = cpu_mdbc2_check(&k, rows);
            let d = &gpu[8 * g..8 * g + 8];
            rho = rho.max(rel(c[0], d[0], 1.0)).max(rel(c[6], d[6], 1.0));
            for q in 1..4 {
                vel = vel.max((c[q] - d[q]).abs());
            }
            sub = sub.max((c[5] - d[5]).abs() / c[5].abs().max(1.0));
            flags &= c[4] == d[4] && c[7] == d[7];
            off += (c[4] == 0.0) as usize;
            fo += (c[7] == 1.0) as usize;
        }
        ok &= line(
            rho < 1e-5 && vel < 1e-5 && sub < 1e-5 && flags,
            &format!(
                "mdbc2_ghost_pair + mdbc2_wall_state ({dim}-D, {groups} random ghost nodes, no-slip and free slip, {off} switched off, {fo} with the first-order velocity, the others Shepard's)"
            ),
            format!(
                "max relative difference of densities {rho:.2e}, of wall velocities {vel:.2e} m/s, of the submersion sum {sub:.2e}; on/off flags {}",
                if flags { "equal" } else { "differ" }
            ),
        );
    }
    Ok(ok)
}

#[cfg(not(sphyrna_cuda))]
fn mdbc2_check() -> Result<bool> {
    pair_check()
}

/// A box periodic along all three axes, with offsets on each (an inclined and sheared
/// periodicity), its band a fifth of the shortest period: corners have up to 7 copies, and
/// the copies kept within 1.5 bands beyond the faces (those the offsets move farther dropped).
pub fn periodic_check_box() -> crate::neighbour::periodic::Periodic {
    let p = crate::neighbour::periodic::Periodic::new(
        [true, true, true],
        [[0.0, 0.05, -0.1], [0.02, 0.0, 0.03], [0.07, -0.04, 0.0]],
        [0.0, -0.2, 0.1],
        [0.99, 0.29, 0.69],
        0.01,
        0.1,
    );
    let (min, max) = (p.lo.map(|v| v - 0.15), p.hi.map(|v| v + 0.15));
    p.within(min, max)
}

/// Random positions in and around `per`'s box (a tenth of a period beyond each face), 4
/// doubles a row (the layout of `periodic_check` in cuda/periodic.cuh).
pub fn random_periodic_inputs(per: &crate::neighbour::periodic::Periodic, n: usize) -> Vec<f64> {
    let mut r = Rng(0x005e_ed0f_9e41);
    let mut v = Vec::with_capacity(4 * n);
    for _ in 0..n {
        for k in 0..3 {
            let l = per.length(k);
            v.push(per.lo[k] - 0.1 * l + 1.2 * l * r.next() as f64);
        }
        v.push(0.0);
    }
    v
}

/// The CPU value of `periodic_check` for one row: the wrapped position, the number of copies
/// and up to 20 components of their offsets from it (src/neighbour/periodic.rs).
pub fn cpu_periodic_check(per: &crate::neighbour::periodic::Periodic, row: &[f64]) -> [f64; 24] {
    use crate::neighbour::periodic::{MAX_IMAGES, periodic_images, periodic_wrap};
    let q = periodic_wrap(per, [row[0], row[1], row[2]]);
    let mut img = [[0.0; 3]; MAX_IMAGES];
    let m = periodic_images(per, q, &mut img);
    let mut o = [0.0; 24];
    o[..3].copy_from_slice(&q);
    o[3] = m as f64;
    for j in 0..20 {
        if j / 3 < m {
            o[4 + j] = img[j / 3][j % 3] - q[j % 3];
        }
    }
    o
}

/// The periodic twins (wrap and copies) on random positions: the same bits.
#[cfg(sphyrna_cuda)]
fn periodic_check() -> Result<bool> {
    let per = periodic_check_box();
    let n = 20_000;
    let input = random_periodic_inputs(&per, n);
    let gpu = crate::backend::cuda::gpu_periodic_check(per.consts(), &input, 0)?;
    let mut differ = 0usize;
    let mut copies = [0usize; 8];
    for t in 0..n {
        let c = cpu_periodic_check(&per, &input[4 * t..4 * t + 4]);
        differ += (c[..] != gpu[24 * t..24 * t + 24]) as usize;
        copies[c[3] as usize] += 1;
    }
    Ok(line(
        differ == 0,
        &format!(
            "periodic_wrap + periodic_images ({n} random positions in a box periodic along x, y, z with offsets; with 0..7 copies: {copies:?})"
        ),
        format!("{differ} rows differ"),
    ))
}

#[cfg(not(sphyrna_cuda))]
fn periodic_check() -> Result<bool> {
    pair_check()
}

/// Random rows of 24 floats for the SPS twins (the layout of `sps_check` in cuda/sps.cuh):
/// masses, volumes and densities of water particles, the model's constants at dp 0.01,
/// kernel gradients, velocity differences, stress sums and strain rates of the scales of a
/// dam break.
pub fn random_sps_inputs(n: usize) -> Vec<f32> {
    let mut r = Rng(0x0005_b5a1_7e57);
    let c = crate::physics::sps::SpsConsts::new(0.01, false);
    let mut v = Vec::with_capacity(24 * n);
    for _ in 0..n {
        let mut u = |lo: f32, hi: f32| lo + (hi - lo) * r.next();
        let rho = u(950.0, 1050.0);
        v.extend([0.1, 0.1 / rho, rho, c.smag, c.blin]);
        (0..3).for_each(|_| v.push(u(-2e4, 2e4)));
        (0..3).for_each(|_| v.push(u(-2.0, 2.0)));
        (0..6).for_each(|_| v.push(u(-1e-5, 1e-5)));
        (0..6).for_each(|_| v.push(u(-50.0, 50.0)));
        v.push(0.0);
    }
    v
}

/// The CPU value of `sps_check` for one row (src/physics/sps.rs).
pub fn cpu_sps_check(a: &[f32]) -> [f32; 15] {
    use crate::physics::sps::{
        SpsConsts, sps_strain_pair, sps_stress_acceleration, sps_tau_over_rho2,
    };
    let g = [a[5], a[6], a[7]];
    let t: [f32; 6] = std::array::from_fn(|k| a[11 + k]);
    let s: [f32; 6] = std::array::from_fn(|k| a[17 + k]);
    let acc = sps_stress_acceleration(a[0], &t, g);
    let ds = sps_strain_pair(a[1], [a[8], a[9], a[10]], g);
    let tau = sps_tau_over_rho2(
        &s,
        a[2],
        &SpsConsts {
            smag: a[3],
            blin: a[4],
        },
    );
    let mut o = [0.0; 15];
    o[..3].copy_from_slice(&acc);
    o[3..9].copy_from_slice(&ds);
    o[9..].copy_from_slice(&tau);
    o
}

/// The SPS twins on random rows: relative differences within float rounding.
#[cfg(sphyrna_cuda)]
fn sps_check() -> Result<bool> {
    let n = 100_000;
    let input = random_sps_inputs(n);
    let gpu = crate::backend::cuda::gpu_sps_check(&input, 0)?;
    let names = [
        "sps_stress_acceleration",
        "sps_strain_pair",
        "sps_tau_over_rho2",
    ];
    let mut worst = [0f32; 3];
    for t in 0..n {
        let c = cpu_sps_check(&input[24 * t..24 * t + 24]);
        let g = &gpu[15 * t..15 * t + 15];
        let row = &input[24 * t..24 * t + 24];
        // The acceleration is a sum of products that may cancel: its difference is taken
        // relative to the size of its terms, m_j (sum |T|) max |g|; the others relative to
        // the row's largest output.
        let g_max = row[5..8].iter().fold(0f32, |m, v| m.max(v.abs()));
        let terms = row[0] * row[11..17].iter().map(|v| v.abs()).sum::<f32>() * g_max;
        for (k, range) in [(0, 0..3), (1, 3..9), (2, 9..15)] {
            let largest = c[range.clone()]
                .iter()
                .fold(1e-30f32, |m, v| m.max(v.abs()));
            let scale = if k == 0 { terms.max(1e-30) } else { largest };
            for q in range {
                worst[k] = worst[k].max((c[q] - g[q]).abs() / scale);
            }
        }
    }
    let mut ok = true;
    for k in 0..3 {
        ok &= line(
            worst[k] < 1e-6,
            &format!("SPS twin {} ({n} random rows)", names[k]),
            format!(
                "max difference {:.2e} of the {}",
                worst[k],
                if k == 0 {
                    "terms' size"
                } else {
                    "row's largest"
                }
            ),
        );
    }
    Ok(ok)
}

#[cfg(not(sphyrna_cuda))]
fn sps_check() -> Result<bool> {
    pair_check()
}

/// Shifting constants of the twin check: A h for h = 0.0141, TFS 1.5 in 2-D, 0.1 dp = 0.001.
pub fn shifting_check_consts() -> crate::physics::shifting::ShiftConsts {
    crate::physics::shifting::ShiftConsts {
        mode: crate::physics::shifting::ShiftMode::Full,
        coef_h: -2.0 * 0.0141,
        tfs: 1.5,
        dim: 2.0,
        max_dist: 0.001,
        fixed_ids: 0,
    }
}

/// Random rows of 16 doubles for the shifting twins (the layout of `shifting_check` in
/// cuda/shifting.cuh): a neighbour's volume, r_ij and kernel gradient, sums (grad C, div r
/// about the bulk's 2 and the surface's), a velocity and a step.
pub fn random_shifting_inputs(n: usize) -> Vec<f64> {
    let mut r = Rng(0x0051_f71e_d5ed);
    let mut v = Vec::with_capacity(16 * n);
    for _ in 0..n {
        let mut u = |lo: f64, hi: f64| lo + (hi - lo) * r.next() as f64;
        v.push(u(1e-5, 1e-4));
        (0..3).for_each(|_| v.push(u(-0.02, 0.02)));
        (0..3).for_each(|_| v.push(u(-2e4, 2e4)));
        (0..3).for_each(|_| v.push(u(-50.0, 50.0)));
        v.push(u(0.5, 2.5));
        (0..3).for_each(|_| v.push(u(-3.0, 3.0)));
        v.push(u(1e-5, 1e-4));
        v.push(0.0);
    }
    v
}

/// The CPU value of `shifting_check` for one row (src/physics/shifting.rs).
pub fn cpu_shifting_check(c: &crate::physics::shifting::ShiftConsts, a: &[f64]) -> [f64; 8] {
    use crate::physics::shifting::{shifting_displacement, shifting_pair};
    let f = |k: usize| a[k] as f32;
    let mut s = [f(7), f(8), f(9), f(10)];
    let d = shifting_displacement(&s, [f(11), f(12), f(13)], a[14], c);
    shifting_pair(&mut s, f(0), [f(1), f(2), f(3)], [f(4), f(5), f(6)]);
    [
        s[0] as f64,
        s[1] as f64,
        s[2] as f64,
        s[3] as f64,
        d[0] as f64,
        d[1] as f64,
        d[2] as f64,
        0.0,
    ]
}

/// The shifting twins on random rows: the sums within float rounding, the shifts the same.
#[cfg(sphyrna_cuda)]
fn shifting_check() -> Result<bool> {
    let c = shifting_check_consts();
    let n = 100_000;
    let input = random_shifting_inputs(n);
    let gpu = crate::backend::cuda::gpu_shifting_check(&c, &input, 0)?;
    let (mut ds, mut dd) = (0f64, 0f64);
    for t in 0..n {
        let a = cpu_shifting_check(&c, &input[16 * t..16 * t + 16]);
        let g = &gpu[8 * t..8 * t + 8];
        let scale = a[..4].iter().fold(1e-30f64, |m, v| m.max(v.abs()));
        for k in 0..4 {
            ds = ds.max((a[k] - g[k]).abs() / scale);
            dd = dd.max((a[4 + k] - g[4 + k]).abs() / c.max_dist as f64);
        }
    }
    Ok(line(
        ds < 1e-6 && dd < 1e-6,
        &format!("shifting_pair + shifting_displacement ({n} random rows)"),
        format!(
            "max difference of the sums {ds:.2e} of the largest, of the shifts {dd:.2e} of 0.1 dp"
        ),
    ))
}

#[cfg(not(sphyrna_cuda))]
fn shifting_check() -> Result<bool> {
    pair_check()
}

/// The damping-zone twin on random distances and steps (zone 4 m + 1 m, redumax 10,
/// factor (1, 0.5, 0)).
#[cfg(sphyrna_cuda)]
fn damping_check() -> Result<bool> {
    use crate::physics::damping::{DampingZone, damping_factor};
    let z = DampingZone::new(
        [10.0, 0.0, 0.0],
        [14.0, 0.0, 0.0],
        1.0,
        10.0,
        [1.0, 0.5, 0.0],
    );
    let mut r = Rng(0x9E37_79B9_7F4A_7C15);
    let n = 100_000;
    let mut input = vec![0f32; 8 * n];
    for i in 0..n {
        input[8 * i] = -1.0 + 7.0 * r.next();
        input[8 * i + 1] = 1e-3 * r.next();
    }
    let gpu = crate::backend::cuda::gpu_damping_factors(
        crate::backend::cuda::params::DampingZones::new(&[z]),
        &input,
        0,
    )?;
    let mut worst = 0f32;
    for i in 0..n {
        let c = damping_factor(input[8 * i] as f64, &z, input[8 * i + 1] as f64);
        for k in 0..3 {
            worst = worst.max((c[k] as f32 - gpu[3 * i + k]).abs());
        }
    }
    Ok(line(
        worst < 1e-6,
        &format!("damping_factor ({n} random rows)"),
        format!("max difference {worst:.2e}"),
    ))
}

#[cfg(not(sphyrna_cuda))]
fn damping_check() -> Result<bool> {
    pair_check()
}

#[cfg(not(sphyrna_cuda))]
fn mp_pair_check() -> Result<bool> {
    pair_check()
}

#[cfg(not(sphyrna_cuda))]
fn pair_check() -> Result<bool> {
    Err(crate::Error::Run(
        "gpu-check: this binary was built without CUDA".into(),
    ))
}

fn snapshot_of(case: &case::Case) -> Snapshot {
    Snapshot {
        idp: case.particles.idp.clone(),
        pos: case.particles.pos.clone(),
        vel: case.particles.vel.clone(),
        rho: case.particles.rho.clone(),
    }
}

/// Largest differences (position, velocity, density) between two snapshots, matched by id;
/// None when they hold different particles.
fn deviation(a: &Snapshot, b: &Snapshot) -> Option<(f64, f64, f64)> {
    let d = crate::post::partdiff::compare(a, b);
    (d.unmatched == 0 && a.idp.len() == b.idp.len()).then_some((d.max_dpos, d.max_dvel, d.max_drho))
}

fn run_steps(
    device: Device,
    setup: &Setup,
    case: &case::Case,
    steps: usize,
) -> Result<(Snapshot, f64)> {
    let mut be = make_backend(device, setup, snapshot_of(case), case.nbound(), 0.0, None)?;
    for _ in 0..steps {
        be.step()?;
    }
    Ok((be.snapshot(), be.time()))
}

/// `steps` steps with the neighbour lists settled after the first half (as before a PART),
/// and, with `resume`, the second half on a backend built afresh from the snapshot and the
/// integrator state taken there (a run resumed from that PART).
fn run_settled(
    device: Device,
    setup: &Setup,
    case: &case::Case,
    steps: usize,
    resume: bool,
) -> Result<Snapshot> {
    let mut be = make_backend(device, setup, snapshot_of(case), case.nbound(), 0.0, None)?;
    for _ in 0..steps / 2 {
        be.step()?;
    }
    be.settle()?;
    if resume {
        let (snap, state, t) = (be.snapshot(), be.step_state(), be.time());
        be = make_backend(device, setup, snap, case.nbound(), t, Some(state))?;
    }
    for _ in steps / 2..steps {
        be.step()?;
    }
    Ok(be.snapshot())
}

/// Gauge sums at the points of every gauge of the case, and the MaxZ of vertical lines at
/// the same x, after `steps` steps.
fn run_gauges(
    device: Device,
    setup: &Setup,
    case: &case::Case,
    steps: usize,
) -> Result<GaugeValues> {
    let mut be = make_backend(device, setup, snapshot_of(case), case.nbound(), 0.0, None)?;
    for _ in 0..steps {
        be.step()?;
    }
    let pts: Vec<[f64; 3]> = case
        .special
        .gauges
        .iter()
        .flat_map(|g| g.points())
        .collect();
    let lines: Vec<crate::backend::MaxZLine> = pts
        .iter()
        .map(|p| crate::backend::MaxZLine {
            x: p[0],
            y: p[1],
            z0: 0.0,
            z1: 2.0,
            dist: case.constants.h,
        })
        .collect();
    // The force on every boundary block.
    let ranges: Vec<(u32, u32)> = case
        .blocks
        .iter()
        .filter(|b| b.kind != case::BlockKind::Fluid)
        .map(|b| (b.begin, b.begin + b.count))
        .collect();
    Ok((
        be.sample_points(&pts)?,
        be.max_z(&lines)?,
        be.boundary_forces(&ranges)?,
    ))
}

/// Point sums, MaxZ heights and boundary-block forces of one run.
type GaugeValues = (Vec<crate::backend::PointSums>, Vec<f64>, Vec<[f64; 3]>);

/// Runs the whole check; returns whether everything passed.
pub fn gpu_check(cases: &Path) -> Result<bool> {
    if !crate::backend::cuda::driver_present() {
        return Err(crate::Error::Run(
            "gpu-check: no CUDA driver (libcuda) on this machine".into(),
        ));
    }
    let mut ok = pair_check()?;
    ok &= mp_pair_check()?;
    ok &= damping_check()?;
    ok &= mdbc_check()?;
    ok &= mdbc2_check()?;
    ok &= periodic_check()?;
    ok &= sps_check()?;
    ok &= shifting_check()?;
    // The last field: the case as it is (""), with laminar+SPS viscosity ("SPS":
    // ViscoTreatment=2, Visco 1e-6), with shifting ("shifting": Shifting=3, ShiftTFS at
    // the recommended 1.5 in 2-D and 2.75 in 3-D), or with mDBC2's walls ("noslip",
    // "freeslip": SlipMode 2 and 3; "shepard": the case's mDBC2 with the ghost node's Shepard
    // velocity, MdbcGhostVelocity=0).
    for (file, dp, steps, variant) in [
        ("DamBreak2D_Def.xml", 0.01, 100, ""),
        ("DamBreak2D_mDBC_Def.xml", 0.01, 100, ""),
        ("Spheric2_Def.xml", 0.04, 100, ""),
        ("Droplet2D_Def.xml", 0.0005, 100, ""),
        ("DamBreakAir2D_Def.xml", 0.02, 100, ""),
        ("WaveFlume2D_Def.xml", 0.04, 300, ""),
        ("DeckImpact2D_Air_Def.xml", 0.04, 100, ""),
        ("PeriodicChannel2D_Def.xml", 0.01, 600, ""),
        ("Poiseuille2D_Def.xml", 5e-5, 300, ""),
        ("Poiseuille2D_mDBC_Def.xml", 5e-5, 300, ""),
        ("Couette2D_mDBC_Def.xml", 5e-5, 300, ""),
        ("Poiseuille2D_mDBC_Def.xml", 5e-5, 300, "shepard"),
        ("DamBreak2D_mDBC_Def.xml", 0.01, 100, "noslip"),
        ("DamBreak2D_mDBC_Def.xml", 0.01, 100, "freeslip"),
        ("DamBreak2D_Def.xml", 0.01, 100, "SPS"),
        ("Spheric2_Def.xml", 0.04, 100, "SPS"),
        ("PeriodicChannel2D_Def.xml", 0.01, 600, "SPS"),
        ("DamBreak2D_Def.xml", 0.01, 100, "shifting"),
        ("Spheric2_Def.xml", 0.04, 100, "shifting"),
    ] {
        let mut c = case::load(
            &cases.join(file),
            &Overrides {
                dp: Some(dp),
                ..Default::default()
            },
        )?;
        match variant {
            "SPS" => {
                c.params.sps = true;
                c.params.visco_kind = crate::case::params::ViscoKind::Laminar;
                c.params.visco = 1e-6;
            }
            "shifting" => {
                c.params.shifting = Some(crate::physics::shifting::ShiftMode::Full);
                c.params.shift_tfs = if c.constants.data2d { 1.5 } else { 2.75 };
            }
            "noslip" => c.params.mdbc_slip = crate::physics::mdbc::SlipMode::NoSlip,
            "freeslip" => c.params.mdbc_slip = crate::physics::mdbc::SlipMode::FreeSlip,
            "shepard" => {
                c.params.mdbc_ghost_velocity = crate::physics::mdbc::GhostVelocity::Shepard
            }
            _ => {}
        }
        let setup = Setup::new(&c);
        let (cpu, tc) = run_steps(Device::Cpu, &setup, &c, steps)?;
        let (gpu, tg) = run_steps(Device::Gpu(0), &setup, &c, steps)?;
        let (gpu2, _) = run_steps(Device::Gpu(0), &setup, &c, steps)?;
        let name = format!(
            "{}{}{variant}",
            file.trim_end_matches("_Def.xml"),
            if variant.is_empty() { "" } else { "+" }
        );
        match deviation(&cpu, &gpu) {
            Some((dx, dv, dr)) => {
                ok &= line(
                    dx < dp / 100.0 && (tc - tg).abs() < 1e-3 * tc,
                    &format!(
                        "{name} CPU vs GPU after {steps} steps ({} particles)",
                        c.np()
                    ),
                    format!(
                        "max |dx| = {dx:.3e} m (dp/100 = {:.1e}), max |dv| = {dv:.3e} m/s, max |drho| = {dr:.3e}, t = {tc:.6} / {tg:.6} s",
                        dp / 100.0
                    ),
                );
            }
            None => {
                ok &= line(
                    false,
                    &format!("{name} CPU vs GPU"),
                    "different particle sets".into(),
                )
            }
        }
        let same = gpu.idp == gpu2.idp
            && gpu.pos == gpu2.pos
            && gpu.vel == gpu2.vel
            && gpu.rho == gpu2.rho;
        if !c.special.gauges.is_empty() {
            let (sc, zc, fc) = run_gauges(Device::Cpu, &setup, &c, steps)?;
            let (sg, zg, fg) = run_gauges(Device::Gpu(0), &setup, &c, steps)?;
            let fscale = fc.iter().flatten().fold(1e-30f64, |m, v| m.max(v.abs()));
            let df = fc
                .iter()
                .flatten()
                .zip(fg.iter().flatten())
                .map(|(a, b)| (a - b).abs() / fscale)
                .fold(0f64, f64::max);
            let scale = sc.iter().map(|s| s.press.abs()).fold(1e-30, f64::max);
            let mut dp_ = 0f64;
            let mut dk = 0f64;
            for (a, b) in sc.iter().zip(&sg) {
                dp_ = dp_.max((a.press - b.press).abs() / scale);
                dk = dk
                    .max((a.kcorr - b.kcorr).abs())
                    .max((a.liquid_vol - b.liquid_vol).abs());
            }
            let dz = zc
                .iter()
                .zip(&zg)
                .map(|(a, b)| if a == b { 0.0 } else { (a - b).abs() })
                .fold(0f64, f64::max);
            ok &= line(
                dp_ < 1e-4 && dk < 1e-4 && dz < dp / 100.0 && df < 1e-4,
                &format!(
                    "{name} gauges CPU vs GPU ({} points, {} lines, {} block forces)",
                    sc.len(),
                    zc.len(),
                    fc.len()
                ),
                format!(
                    "max pressure-sum difference {dp_:.2e} of scale, kernel sums {dk:.2e}, MaxZ {dz:.2e} m, block forces {df:.2e} of the largest ({fscale:.3e} N)"
                ),
            );
        }
        ok &= line(
            same,
            &format!("{name} GPU run twice"),
            if same {
                "bitwise identical".into()
            } else {
                "runs differ".into()
            },
        );
        let straight = run_settled(Device::Gpu(0), &setup, &c, steps, false)?;
        let resumed = run_settled(Device::Gpu(0), &setup, &c, steps, true)?;
        let d = crate::post::partdiff::compare(&straight, &resumed);
        let exact = d.unmatched == 0 && d.differ == 0 && straight.idp.len() == resumed.idp.len();
        ok &= line(
            exact,
            &format!("{name} GPU resumed after {} steps", steps / 2),
            if exact {
                "bitwise identical to the run not stopped".into()
            } else {
                format!(
                    "{} particles differ, {} unmatched; max |dx| = {:.3e} m",
                    d.differ, d.unmatched, d.max_dpos
                )
            },
        );
    }
    Ok(ok)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mDBC2 pair check exercises the first-order ghost velocity in 2-D and 3-D.
    #[test]
    fn the_mdbc2_check_takes_first_order_fits_in_both_dimensions() {
        use crate::case::params::KernelKind;
        for (dim, dp) in [(2usize, 0.01f32), (3, 0.02)] {
            let h = 1.2 * dp * (dim as f32).sqrt();
            let k =
                crate::physics::KernelConsts::new(KernelKind::Wendland, h as f64, dp as f64, dim);
            let groups = 2000;
            let input = random_mdbc2_inputs(&k, dp, dim, groups);
            let fo = (0..groups)
                .filter(|g| {
                    let rows = &input[8 * MDBC_CHECK_GROUP * g..][..8 * MDBC_CHECK_GROUP];
                    cpu_mdbc2_check(&k, rows)[7] == 1.0
                })
                .count();
            assert!(
                fo > groups / 5,
                "{dim}-D: {fo} of {groups} groups first order"
            );
        }
    }
}
