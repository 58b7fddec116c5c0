//! `sphyrna measure`: values at points interpolated from the Part files with the Shepard-
//! corrected kernel sum over fluid particles, written as MeasureTool's CSV (formats.md §6).
//!
//! A_p = sum_j V_j A_j W(r_pj) / sum_j V_j W(r_pj), V_j = m_j / rho_j, Wendland kernel; where
//! the kernel sum `Kcorr` is below `kclimit` (0.5, MeasureTool's default) the value is 0.

use super::{PartData, part_files};
use crate::case::params::KernelKind;
use crate::error::{Error, Result};
use crate::output::bi4::write_atomic;
use crate::output::csvfmt::fmt_g;
use crate::physics::kernel::{KernelConsts, wendland_fac, wendland_w};
use std::collections::HashMap;
use std::path::Path;

/// MeasureTool's default `-kclimit`.
pub const KC_LIMIT: f64 = 0.5;

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Var {
    Press,
    Vel,
    Rhop,
    Kcorr,
}

impl Var {
    pub fn parse(s: &str) -> Option<Var> {
        match s.trim().to_ascii_lowercase().as_str() {
            "press" => Some(Var::Press),
            "vel" => Some(Var::Vel),
            "rhop" | "rho" => Some(Var::Rhop),
            "kcorr" => Some(Var::Kcorr),
            _ => None,
        }
    }
    fn name(self) -> &'static str {
        match self {
            Var::Press => "Press",
            Var::Vel => "Vel",
            Var::Rhop => "Rhop",
            Var::Kcorr => "Kcorr",
        }
    }
    fn unit(self) -> &'static str {
        match self {
            Var::Press => " [Pa]",
            Var::Vel => " [m/s]",
            Var::Rhop => " [kg/m^3]",
            Var::Kcorr => "",
        }
    }
}

/// Interpolated values at one point: pressure, velocity, density, kernel sum.
#[derive(Debug, Clone, Copy, Default)]
pub struct Sample {
    pub press: f64,
    pub vel: [f64; 3],
    pub rhop: f64,
    pub kcorr: f64,
    /// Vorticity, when the particles' is given (`interpolate_kc`'s `vor`).
    pub vor: [f64; 3],
}

/// The fluid particles of one PART (or all of them: `with_bound`) binned in cells of 2h, for
/// kernel sums at arbitrary points (`measure`, and the phase fractions of `rtshape`).
pub struct FluidBins<'a> {
    pd: &'a PartData,
    kernel: KernelConsts,
    cell: f64,
    bins: HashMap<(i64, i64, i64), Vec<usize>>,
}

impl<'a> FluidBins<'a> {
    pub fn new(pd: &'a PartData) -> Self {
        Self::binning(pd, false)
    }

    /// Every particle, boundary ones with the boundary mass (MeasureTool's `-onlytype:all`).
    pub fn with_bound(pd: &'a PartData) -> Self {
        Self::binning(pd, true)
    }

    fn binning(pd: &'a PartData, bound: bool) -> Self {
        let dim = if pd.data2d { 2 } else { 3 };
        let kernel = KernelConsts::new(KernelKind::Wendland, pd.h, pd.h, dim);
        let cell = 2.0 * pd.h;
        let mut b = FluidBins {
            pd,
            kernel,
            cell,
            bins: HashMap::new(),
        };
        for (i, p) in pd.snap.pos.iter().enumerate() {
            if bound || pd.snap.idp[i] as u64 >= pd.id_limits[2] {
                let k = b.key(p);
                b.bins.entry(k).or_default().push(i);
            }
        }
        b
    }

    fn key(&self, p: &[f64; 3]) -> (i64, i64, i64) {
        (
            (p[0] / self.cell).floor() as i64,
            (p[1] / self.cell).floor() as i64,
            (p[2] / self.cell).floor() as i64,
        )
    }

    /// Calls `f(j, r, r^2)` for every fluid particle j within 2h of `pt`, r = pt - x_j.
    pub fn for_each_near(&self, pt: &[f64; 3], mut f: impl FnMut(usize, [f64; 3], f64)) {
        let pd = self.pd;
        let c = self.key(pt);
        for dz in -1..=1 {
            for dy in -1..=1 {
                for dx in -1..=1 {
                    let Some(list) = self.bins.get(&(c.0 + dx, c.1 + dy, c.2 + dz)) else {
                        continue;
                    };
                    for &j in list {
                        let q = pd.snap.pos[j];
                        let r = [pt[0] - q[0], pt[1] - q[1], pt[2] - q[2]];
                        let r2 = r.iter().map(|c| c * c).sum::<f64>();
                        if r2 <= 4.0 * pd.h * pd.h {
                            f(j, r, r2);
                        }
                    }
                }
            }
        }
    }

    /// The kernel's F(r) = (1/r) dW/dr (Wendland, the run's h).
    pub fn fac(&self, r: f64) -> f64 {
        wendland_fac(r as f32, &self.kernel) as f64
    }

    /// Calls `f(j, V_j W(r_pj))` for every fluid particle j within 2h of `pt`
    /// (V_j = m_j / rho_j, Wendland kernel with the run's h).
    pub fn for_each(&self, pt: &[f64; 3], mut f: impl FnMut(usize, f64)) {
        let pd = self.pd;
        self.for_each_near(pt, |j, _, r2| {
            let w = wendland_w(r2.sqrt() as f32, &self.kernel) as f64;
            f(j, pd.particle_mass(j) / pd.snap.rho[j] as f64 * w);
        });
    }

    /// Calls `f(j, r, V_j F(r))` for every fluid particle j within 2h of `pt`, with
    /// r = pt - x_j and F = (1/r) dW/dr (Wendland kernel with the run's h), so that
    /// V_j grad W = V_j F r; j at `pt` itself (r = 0) is left out.
    pub fn for_each_gradient(&self, pt: &[f64; 3], mut f: impl FnMut(usize, [f64; 3], f64)) {
        let pd = self.pd;
        self.for_each_near(pt, |j, r, r2| {
            if r2 >= 1e-18 {
                let fac = wendland_fac(r2.sqrt() as f32, &self.kernel) as f64;
                f(j, r, pd.particle_mass(j) / pd.snap.rho[j] as f64 * fac);
            }
        });
    }
}

/// Interpolates at `points` from the fluid particles of one PART, corrected where the
/// kernel sum reaches `KC_LIMIT` and 0 elsewhere (MeasureTool's defaults).
pub fn interpolate(pd: &PartData, points: &[[f64; 3]]) -> Vec<Sample> {
    interpolate_kc(pd, points, &FluidBins::new(pd), KC_LIMIT, Some(0.0), None)
}

/// Interpolates at `points` from the particles of `bins` of one PART (Shepard: sum V_j A_j W /
/// sum V_j W) where the kernel sum reaches `limit` (MeasureTool's `-kclimit:`); elsewhere the
/// `dummy` value (`-kcdummy:`) or, with None (`-kcusedummy:0`), the sum uncorrected; the
/// vorticity too where the particles' `vor` is given.
pub fn interpolate_kc(
    pd: &PartData,
    points: &[[f64; 3]],
    bins: &FluidBins,
    limit: f64,
    dummy: Option<f64>,
    vor: Option<&[[f32; 3]]>,
) -> Vec<Sample> {
    let press = pd.press();
    points
        .iter()
        .map(|pt| {
            let mut s = Sample::default();
            let mut sum = [0.0f64; 9];
            bins.for_each(pt, |j, vw| {
                sum[0] += vw;
                sum[1] += vw * press[j] as f64;
                sum[2] += vw * pd.snap.rho[j] as f64;
                for a in 0..3 {
                    sum[3 + a] += vw * pd.snap.vel[j][a] as f64;
                }
                if let Some(w) = vor {
                    for a in 0..3 {
                        sum[6 + a] += vw * w[j][a] as f64;
                    }
                }
            });
            s.kcorr = sum[0];
            let k = match (sum[0] >= limit, dummy) {
                (true, _) => sum[0],
                (false, None) => 1.0,
                (false, Some(d)) => {
                    s.press = d;
                    s.rhop = d;
                    s.vel = [d; 3];
                    s.vor = [d; 3];
                    return s;
                }
            };
            s.press = sum[1] / k;
            s.rhop = sum[2] / k;
            s.vel = [sum[3] / k, sum[4] / k, sum[5] / k];
            s.vor = [sum[6] / k, sum[7] / k, sum[8] / k];
            s
        })
        .collect()
}

/// MeasureTool's header of a scalar variable (formats.md §6.3): three position lines (the
/// first field a single space), then `Part;Time [s];VAR_0UNIT;...`, each line ending in LF.
pub fn scalar_header(points: &[[f64; 3]], var: &str, unit: &str) -> String {
    let mut s = String::new();
    for (a, label) in ["PosX", "PosY", "PosZ"].iter().enumerate() {
        s += &format!(" ;{label} [m]:");
        for p in points {
            s += &format!(";{}", fmt_g(p[a]));
        }
        s += "\n";
    }
    s += "Part;Time [s]";
    for i in 0..points.len() {
        s += &format!(";{var}_{i}{unit}");
    }
    s + "\n"
}

/// MeasureTool's header of a vector variable (formats.md §6.3): one position line, then
/// `Part;Time [s];VAR_0.xUNIT;VAR_0.yUNIT;VAR_0.zUNIT;...`.
pub fn vector_header(points: &[[f64; 3]], var: &str, unit: &str) -> String {
    let mut s = String::from(" ;Pos X/Y/Z [m]:");
    for p in points {
        s += &format!(";{};{};{}", fmt_g(p[0]), fmt_g(p[1]), fmt_g(p[2]));
    }
    s += "\nPart;Time [s]";
    for i in 0..points.len() {
        for c in ["x", "y", "z"] {
            s += &format!(";{var}_{i}.{c}{unit}");
        }
    }
    s + "\n"
}

/// Runs the measurement over every PART of `out` and writes `<prefix>_<Var>.csv`.
pub fn measure_command(
    out: &Path,
    points_file: &Path,
    vars: &[Var],
    prefix: &Path,
) -> Result<Vec<std::path::PathBuf>> {
    let pts = super::points::read_points(points_file)?;
    let files = part_files(out)?;
    let eos = super::PhaseEos::from_outdir(out)?;
    let mut rows: Vec<(u32, f64, Vec<Sample>)> = Vec::with_capacity(files.len());
    for f in &files {
        let mut pd = PartData::read(f)?;
        pd.phases = eos.clone();
        rows.push((pd.cpart, pd.time, interpolate(&pd, &pts)));
    }
    if let Some(d) = prefix.parent()
        && !d.as_os_str().is_empty()
    {
        std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))?;
    }
    let mut written = Vec::new();
    for &v in vars {
        let mut s = String::new();
        if v == Var::Vel {
            s += &vector_header(&pts, "Vel", " [m/s]");
        } else {
            s += &scalar_header(&pts, v.name(), v.unit());
        }
        for (cpart, time, samples) in &rows {
            s += &format!("{cpart};{}", fmt_g(*time));
            for x in samples {
                match v {
                    Var::Vel => {
                        for c in x.vel {
                            s += &format!(";{}", fmt_g(c));
                        }
                    }
                    Var::Press => s += &format!(";{}", fmt_g(x.press)),
                    Var::Rhop => s += &format!(";{}", fmt_g(x.rhop)),
                    Var::Kcorr => s += &format!(";{}", fmt_g(x.kcorr)),
                }
            }
            s += "\n";
        }
        let path = std::path::PathBuf::from(format!("{}_{}.csv", prefix.display(), v.name()));
        write_atomic(&path, s.as_bytes())?;
        written.push(path);
    }
    Ok(written)
}
