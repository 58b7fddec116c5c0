//! Two runs' Part files compared particle by particle, matched by id (the order of the
//! particles in a Part file is the solver's internal order, which a change of the cell
//! indexing may change without changing a single value).

use crate::backend::Snapshot;
use crate::error::{Error, Result};
use crate::post::{PartData, part_files};
use std::collections::HashMap;
use std::path::Path;

/// Differences between two snapshots of the same particles.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct SnapshotDiff {
    /// Particles whose position, velocity or density differ in any bit.
    pub differ: usize,
    /// Ids in one snapshot only.
    pub unmatched: usize,
    /// Largest difference of one component of position and velocity, and of density.
    pub max_dpos: f64,
    pub max_dvel: f64,
    pub max_drho: f64,
}

impl SnapshotDiff {
    pub fn identical(&self) -> bool {
        self.differ == 0 && self.unmatched == 0
    }
}

/// Compares `a` and `b` particle by particle, matched by id.
pub fn compare(a: &Snapshot, b: &Snapshot) -> SnapshotDiff {
    let at: HashMap<u32, usize> = a.idp.iter().enumerate().map(|(k, &id)| (id, k)).collect();
    let mut d = SnapshotDiff::default();
    let mut matched = 0;
    for (kb, id) in b.idp.iter().enumerate() {
        let Some(&ka) = at.get(id) else {
            d.unmatched += 1;
            continue;
        };
        matched += 1;
        let (pa, pb) = (a.pos[ka], b.pos[kb]);
        let (va, vb) = (a.vel[ka], b.vel[kb]);
        let bits = |x: f64| x.to_bits();
        let same = (0..3).all(|c| bits(pa[c]) == bits(pb[c]))
            && (0..3).all(|c| va[c].to_bits() == vb[c].to_bits())
            && a.rho[ka].to_bits() == b.rho[kb].to_bits();
        if !same {
            d.differ += 1;
        }
        for c in 0..3 {
            d.max_dpos = d.max_dpos.max((pa[c] - pb[c]).abs());
            d.max_dvel = d.max_dvel.max((va[c] - vb[c]).abs() as f64);
        }
        d.max_drho = d.max_drho.max((a.rho[ka] - b.rho[kb]).abs() as f64);
    }
    d.unmatched += a.idp.len() - matched;
    d
}

/// `sphyrna partdiff A B`: every Part file of run A against the one of the same number in
/// run B. One line per file; Ok(true) when all are identical by id.
pub fn partdiff_command(a: &Path, b: &Path) -> Result<bool> {
    let fa = part_files(a)?;
    if fa.is_empty() {
        return Err(Error::Run(format!(
            "{}: no Part files in data/",
            a.display()
        )));
    }
    let mut all = true;
    for f in fa {
        let name = f.file_name().unwrap_or_default();
        let g = b.join("data").join(name);
        if !g.exists() {
            return Err(Error::Run(format!(
                "{}: no {} to compare with {}",
                b.display(),
                name.to_string_lossy(),
                f.display()
            )));
        }
        let (pa, pb) = (PartData::read(&f)?, PartData::read(&g)?);
        let d = compare(&pa.snap, &pb.snap);
        all &= d.identical();
        println!(
            "{} {} t = {:.6} / {:.6} s: {} of {} particles differ, {} unmatched; max |dx| {:.3e} m, |dv| {:.3e} m/s, |drho| {:.3e} kg/m3",
            if d.identical() { "SAME  " } else { "DIFFER" },
            name.to_string_lossy(),
            pa.time,
            pb.time,
            d.differ,
            pa.snap.idp.len(),
            d.unmatched,
            d.max_dpos,
            d.max_dvel,
            d.max_drho
        );
    }
    Ok(all)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn snap(ids: &[u32], x: &[f64]) -> Snapshot {
        Snapshot {
            idp: ids.to_vec(),
            pos: x.iter().map(|&v| [v, 0.0, 0.0]).collect(),
            vel: vec![[0.0; 3]; ids.len()],
            rho: vec![1000.0; ids.len()],
        }
    }

    #[test]
    fn order_does_not_matter_values_do() {
        let a = snap(&[0, 1, 2], &[0.0, 1.0, 2.0]);
        let b = snap(&[2, 0, 1], &[2.0, 0.0, 1.0]);
        assert!(compare(&a, &b).identical());
        let c = snap(&[2, 0, 1], &[2.0, 0.0, 1.0 + 1e-12]);
        let d = compare(&a, &c);
        assert_eq!(d.differ, 1);
        assert!((d.max_dpos - 1e-12).abs() < 1e-15);
        let e = snap(&[0, 1], &[0.0, 1.0]);
        assert_eq!(compare(&a, &e).unmatched, 1);
    }
}
