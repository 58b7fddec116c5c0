//! Rust mirror of `cuda/sph_params.h` (the parameter block passed by value to every kernel).
//! `tests/cuda_params.rs` checks the field order against the header and the size, so the two
//! cannot drift apart silently.

use crate::physics::KernelConsts;

#[derive(Debug, Clone, Copy)]
#[repr(C)]
pub struct SphParams {
    pub map_min: [f64; 3],
    pub map_max: [f64; 3],
    pub cell_size: f64,
    pub cell_size_x: f64,
    pub mov_limit2: f64,
    pub kernel: KernelConsts,
    pub h: f32,
    pub fourh2: f32,
    pub eta2: f32,
    pub cs0: f32,
    pub rho0: f32,
    pub b: f32,
    pub gamma: f32,
    pub inv_gamma: f32,
    pub mass_fluid: f32,
    pub mass_bound: f32,
    pub visco: f32,
    pub visco_bound: f32,
    pub ddt_kh_cs0: f32,
    pub ddt_gz: f32,
    pub gravity: [f32; 3],
    pub rho_out_min: f32,
    pub rho_out_max: f32,
    pub ncx: i32,
    pub ncy: i32,
    pub ncz: i32,
    pub ncells: u32,
    pub bits_x: u32,
    pub bits_y: u32,
    pub npb: u32,
    pub np: u32,
    pub data2d: i32,
    pub reach: i32,
    pub reach_x: i32,
    /// The cell window (`ncx` x `ncy` x `ncz` cells): its first cell in the full grid.
    pub cell_off: [i32; 3],
    /// Cells per axis of the full grid.
    pub gn: [i32; 3],
    /// `cell_size_x` rounded to float: the pair loops' edge along x.
    pub edge_x: f32,
    /// 0 after a fluid sort; while the fluid's cell lists are kept from an earlier pass, a
    /// bound on how far a fluid particle lies outside its listed cell (device/kept.rs).
    pub skin: f32,
}

/// Field names in declaration order (checked against the C header by a test).
pub const FIELDS: &[&str] = &[
    "map_min",
    "map_max",
    "cell_size",
    "cell_size_x",
    "mov_limit2",
    "kernel",
    "h",
    "fourh2",
    "eta2",
    "cs0",
    "rho0",
    "b",
    "gamma",
    "inv_gamma",
    "mass_fluid",
    "mass_bound",
    "visco",
    "visco_bound",
    "ddt_kh_cs0",
    "ddt_gz",
    "gravity",
    "rho_out_min",
    "rho_out_max",
    "ncx",
    "ncy",
    "ncz",
    "ncells",
    "bits_x",
    "bits_y",
    "npb",
    "np",
    "data2d",
    "reach",
    "reach_x",
    "cell_off",
    "gn",
    "edge_x",
    "skin",
];

/// Field names of `MpParams` (the Rust `MpConsts`) and `PhaseConsts` in declaration order.
pub const MP_FIELDS: &[&str] = &[
    "phases",
    "p_background",
    "eps_over_h",
    "sigma",
    "w0",
    "harmonic",
    "nphases",
    "csf_inv_rho_mean",
    "weighted_pressure",
    "bound_phase",
    "ddt",
];
pub const PHASE_FIELDS: &[&str] = &[
    "rho0",
    "b",
    "gamma",
    "inv_gamma",
    "cs0",
    "mass",
    "visco",
    "mu",
    "colour",
    "cohesion_a",
    "ddt_gz",
    "ddt_kh_cs0",
    "visco_bound",
    "_pad",
];

#[cfg(sphyrna_cuda)]
unsafe impl cudarc::driver::DeviceRepr for SphParams {}
#[cfg(sphyrna_cuda)]
unsafe impl cudarc::driver::DeviceRepr for KernelConsts {}
#[cfg(sphyrna_cuda)]
unsafe impl cudarc::driver::DeviceRepr for crate::physics::multiphase::MpConsts {}

/// Bits needed for cell coordinates 0..n-1.
pub fn bits_for(n: usize) -> u32 {
    (usize::BITS - (n.max(2) - 1).leading_zeros()).max(1)
}

impl SphParams {
    pub fn new(s: &crate::backend::Setup, npb: usize, np: usize) -> crate::Result<Self> {
        let c = &s.pair;
        let g = &s.grid;
        let (bx, by, bz) = (bits_for(g.n[0]), bits_for(g.n[1]), bits_for(g.n[2]));
        if bx + by + bz > 32 {
            return Err(crate::Error::Run(format!(
                "cell grid {}x{}x{} needs {} bits for the packed cell code (32 available)",
                g.n[0],
                g.n[1],
                g.n[2],
                bx + by + bz
            )));
        }
        Ok(SphParams {
            map_min: s.limits.map_min,
            map_max: s.limits.map_max,
            cell_size: g.size,
            cell_size_x: g.size_x,
            mov_limit2: s.limits.mov_limit2,
            kernel: c.kernel,
            h: c.h,
            fourh2: c.fourh2,
            eta2: c.eta2,
            cs0: c.cs0,
            // The boundary density floor (equal to rhop0 in single-phase cases).
            rho0: s.rho0,
            b: c.b,
            gamma: c.gamma,
            inv_gamma: c.inv_gamma,
            mass_fluid: c.mass_fluid,
            mass_bound: c.mass_bound,
            visco: c.visco,
            visco_bound: c.visco_bound,
            ddt_kh_cs0: c.ddt_kh_cs0,
            ddt_gz: c.ddt_gz,
            gravity: s.gravity,
            rho_out_min: s.limits.rho_min,
            rho_out_max: s.limits.rho_max,
            ncx: g.n[0] as i32,
            ncy: g.n[1] as i32,
            ncz: g.n[2] as i32,
            ncells: g.ncells() as u32,
            bits_x: bx,
            bits_y: by,
            npb: npb as u32,
            np: np as u32,
            data2d: s.data2d as i32,
            reach: g.reach as i32,
            reach_x: g.reach_x as i32,
            cell_off: [0; 3],
            gn: g.n.map(|v| v as i32),
            edge_x: g.size_x as f32,
            skin: 0.0,
        })
    }

    /// Restricts the cell indexing to `w` (the packed cell code keeps the full grid's bits).
    pub fn set_window(&mut self, w: crate::neighbour::window::CellWindow) {
        self.cell_off = w.off;
        [self.ncx, self.ncy, self.ncz] = w.n;
        self.ncells = w.ncells() as u32;
    }
}

/// Mirror of `BodySteps` (cuda/sph_params.h): the moves of one step, by value.
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub struct BodySteps {
    pub delta: [[f64; 3]; crate::motion::MAX_BODIES],
    pub vel: [[f32; 3]; crate::motion::MAX_BODIES],
    pub begin: [u32; crate::motion::MAX_BODIES],
    pub end: [u32; crate::motion::MAX_BODIES],
    pub n: i32,
    pub _pad: i32,
}

pub const BODY_FIELDS: &[&str] = &["delta", "vel", "begin", "end", "n", "_pad"];

impl BodySteps {
    pub fn new(steps: &[crate::motion::BodyStep]) -> Self {
        let mut b = BodySteps {
            n: steps.len().min(crate::motion::MAX_BODIES) as i32,
            ..Default::default()
        };
        for (k, s) in steps.iter().take(crate::motion::MAX_BODIES).enumerate() {
            b.delta[k] = s.delta;
            b.vel[k] = s.vel;
            b.begin[k] = s.begin;
            b.end[k] = s.end;
        }
        b
    }
}

/// Mirror of `DampingZones` (cuda/sph_params.h).
#[derive(Debug, Clone, Copy, Default)]
#[repr(C)]
pub struct DampingZones {
    pub limitmin: [[f64; 3]; crate::physics::damping::MAX_ZONES],
    pub normal: [[f64; 3]; crate::physics::damping::MAX_ZONES],
    pub length: [f64; crate::physics::damping::MAX_ZONES],
    pub overlimit: [f64; crate::physics::damping::MAX_ZONES],
    pub redumax: [f64; crate::physics::damping::MAX_ZONES],
    pub factor: [[f64; 3]; crate::physics::damping::MAX_ZONES],
    pub n: i32,
    pub _pad: i32,
}

pub const DAMPING_FIELDS: &[&str] = &[
    "limitmin",
    "normal",
    "length",
    "overlimit",
    "redumax",
    "factor",
    "n",
    "_pad",
];

impl DampingZones {
    pub fn new(zones: &[crate::physics::damping::DampingZone]) -> Self {
        let mut d = DampingZones {
            n: zones.len().min(crate::physics::damping::MAX_ZONES) as i32,
            ..Default::default()
        };
        for (k, z) in zones
            .iter()
            .take(crate::physics::damping::MAX_ZONES)
            .enumerate()
        {
            d.limitmin[k] = z.limitmin;
            d.normal[k] = z.normal;
            d.length[k] = z.length;
            d.overlimit[k] = z.overlimit;
            d.redumax[k] = z.redumax;
            d.factor[k] = z.factor;
        }
        d
    }
}

#[cfg(sphyrna_cuda)]
unsafe impl cudarc::driver::DeviceRepr for BodySteps {}
#[cfg(sphyrna_cuda)]
unsafe impl cudarc::driver::DeviceRepr for DampingZones {}
