//! Wall pressure of a tank at rest against the hydrostatic rho0 |g| (H - z) (the mDBC bar of
//! the still wedge, English et al. 2022 §4.1): the pressure of the first layer of boundary
//! particles, those whose vector to the boundary (GenCase's normal, `BoundNor`) is about
//! dp/2 long, at their own height.

use crate::case::Case;
use crate::error::{Error, Result};
use crate::post::PartData;
use std::path::Path;

/// Which wall particles count, and the still-water level.
#[derive(Debug, Clone, Copy)]
pub struct WallSelection {
    /// The box of the particles (x and z ranges); y is free.
    pub x: (f64, f64),
    pub z: (f64, f64),
    /// The free surface; None: the highest fluid particle plus dp/2.
    pub level: Option<f64>,
    /// Particles less deep than this (m) are left out (the error is relative to the depth).
    pub min_depth: f64,
}

/// What `sphyrna wallpressure` reports for one Part file.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallPressure {
    pub time: f64,
    pub level: f64,
    /// Wall particles compared.
    pub n: usize,
    /// Mean, root mean square and largest |.| of (p - p_h) / p_h.
    pub mean: f64,
    pub rms: f64,
    pub max: f64,
}

/// The first-layer wall particles of `case` in `sel` at Part file `part`, their pressure
/// (the Tait EOS of the Part's density) against rho0 |g| (H - z).
pub fn wall_pressure(case: &Case, part: &Path, sel: &WallSelection) -> Result<WallPressure> {
    let normals = case.bound_normals.as_ref().ok_or_else(|| {
        Error::case(
            &case.source,
            "no boundary normals (BoundNor in Name.bi4): the first wall layer is not known",
        )
    })?;
    let d = PartData::read(part)?;
    let s = &d.snap;
    let dp = case.constants.dp;
    let g = case.constants.gravity_magnitude();
    let rho0 = case.constants.rhop0;
    let first_fluid = d.id_limits[2];
    let level = sel.level.unwrap_or_else(|| {
        s.idp
            .iter()
            .zip(&s.pos)
            .filter(|(id, _)| u64::from(**id) >= first_fluid)
            .map(|(_, p)| p[2])
            .fold(f64::NEG_INFINITY, f64::max)
            + 0.5 * dp
    });
    let press = d.press();
    let mut errs = Vec::new();
    for (k, (&id, p)) in s.idp.iter().zip(&s.pos).enumerate() {
        let Some(n) = normals.get(id as usize) else {
            continue;
        };
        let len = (n.iter().map(|c| (*c as f64).powi(2)).sum::<f64>()).sqrt();
        let first_layer = (len - 0.5 * dp).abs() < 0.25 * dp;
        let inside = (sel.x.0..=sel.x.1).contains(&p[0]) && (sel.z.0..=sel.z.1).contains(&p[2]);
        let depth = level - p[2];
        if !first_layer || !inside || depth < sel.min_depth {
            continue;
        }
        let ph = rho0 * g * depth;
        errs.push((press[k] as f64 - ph) / ph);
    }
    if errs.is_empty() {
        return Err(Error::Run(format!(
            "{}: no first-layer wall particle in x {:?}, z {:?} at {} m below the level {level} m or more",
            part.display(),
            sel.x,
            sel.z,
            sel.min_depth
        )));
    }
    let n = errs.len() as f64;
    Ok(WallPressure {
        time: d.time,
        level,
        n: errs.len(),
        mean: errs.iter().sum::<f64>() / n,
        rms: (errs.iter().map(|e| e * e).sum::<f64>() / n).sqrt(),
        max: errs.iter().fold(0.0, |m, e| m.max(e.abs())),
    })
}
