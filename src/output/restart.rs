//! What a run needs, beyond its Part file, to continue bit for bit from a PART:
//! `data/PartRestart_XXXX.bi4`, a JBinaryData file (code `JPartRestartBi4`) that DualSPHysics's
//! tools never read (they open `Part_XXXX.bi4` by name). A Part file holds positions in single
//! precision (unless `SavePosDouble`), and neither Verlet's state n-1, nor the SPS stresses,
//! nor the integrator's counters, nor the gauges' schedules; this file holds those, its
//! arrays in the Part file's order (the backend's), with the ids to check that order against.
//!
//! Only the newest is kept: PART k's is written before `Part_k.bi4` and PART k-1's removed
//! after it, so wherever a run stops, its last whole Part file has its own beside it.

use super::bi4::{Array, Item, Value, decode_file, encode_file, write_atomic};
use crate::backend::{Snapshot, StepState};
use crate::error::{Error, Result};
use crate::probes::GaugeMark;
use std::path::{Path, PathBuf};

const CODE: &str = "JPartRestartBi4";

/// The restart file of PART `cpart` in the data folder `dir`.
pub fn path_of(dir: &Path, cpart: u32) -> PathBuf {
    dir.join(format!("PartRestart_{cpart:04}.bi4"))
}

/// The state kept with one PART, besides its snapshot.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RestartExtra {
    pub state: StepState,
    /// Where each gauge stood (`probes::GaugeSystem::marks`).
    pub gauges: Vec<GaugeMark>,
}

/// What a restart file gives a run resumed from its PART.
#[derive(Debug, Clone, PartialEq)]
pub struct Restart {
    /// Positions in double precision, in the Part file's order.
    pub pos: Vec<[f64; 3]>,
    pub extra: RestartExtra,
}

/// Writes PART `cpart`'s restart file (at time `time`) for `snap` and `extra`.
pub fn write(
    dir: &Path,
    cpart: u32,
    time: f64,
    snap: &Snapshot,
    extra: &RestartExtra,
) -> Result<()> {
    let st = &extra.state;
    let mut root = Item::new(CODE);
    root.set("Cpart", Value::Uint(cpart))
        .set("TimeStep", Value::Double(time))
        .set("Np", Value::Uint(snap.idp.len() as u32))
        .set("DtNext", Value::Double(st.dt_next))
        .set("VerletCount", Value::Uint(st.verlet_count))
        .set("DtModified", Value::Ullong(st.dt_modified));
    root.array("Idp", Array::Uint(snap.idp.clone()))
        .array("Posd", Array::Double3(snap.pos.clone()));
    if !st.prev_vel.is_empty() {
        root.array("VelPre", Array::Float3(st.prev_vel.clone()))
            .array("RhopPre", Array::Float(st.prev_rho.clone()));
    }
    if !st.sps_tau.is_empty() {
        let t = st.sps_tau.iter().flatten().copied().collect();
        root.array("SpsTauRho2", Array::Float(t));
    }
    // The byte counts as doubles: exact to 2^53 bytes.
    let g = &extra.gauges;
    root.array(
        "GaugeNext",
        Array::Double(
            g.iter()
                .flat_map(|m| [m.next_compute, m.next_output])
                .collect(),
        ),
    )
    .array(
        "GaugeBytes",
        Array::Double(
            g.iter()
                .flat_map(|m| [m.bytes as f64, m.kcorr_bytes as f64])
                .collect(),
        ),
    );
    write_atomic(&path_of(dir, cpart), &encode_file(&root))
}

/// Removes PART `cpart - 1`'s restart file once PART `cpart`'s Part file is written (a run's
/// PARTs follow one another; `remove_others` clears what an earlier run left).
pub fn remove_previous(dir: &Path, cpart: u32) -> Result<()> {
    let Some(prev) = cpart.checked_sub(1) else {
        return Ok(());
    };
    let path = path_of(dir, prev);
    match std::fs::remove_file(&path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(Error::io(&path, e)),
        _ => Ok(()),
    }
}

/// Removes the restart files of `dir` other than PART `keep`'s (an earlier PART's, or one
/// written for a PART whose Part file never was).
pub fn remove_others(dir: &Path, keep: u32) -> Result<()> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Ok(());
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        let n = name
            .strip_prefix("PartRestart_")
            .and_then(|r| r.strip_suffix(".bi4"))
            .and_then(|d| d.parse::<u32>().ok());
        if n.is_some_and(|n| n != keep) {
            std::fs::remove_file(e.path()).map_err(|err| Error::io(&e.path(), err))?;
        }
    }
    Ok(())
}

/// The restart file of PART `cpart` in `dir`, if there is one that belongs to the Part file
/// read (the same time and the same ids in the same order); `Ok(None)` where there is none,
/// and a message (for the log) in the `Err` of the inner result where one is there but does not
/// fit.
pub fn read(
    dir: &Path,
    cpart: u32,
    time: f64,
    idp: &[u32],
) -> Result<Option<std::result::Result<Restart, String>>> {
    let path = path_of(dir, cpart);
    if !path.is_file() {
        return Ok(None);
    }
    let items = decode_file(&path, CODE)?;
    let r = &items[0];
    let bad = |m: String| Error::bi4(&path, m);
    let file_time = r.get_f64("TimeStep").map_err(bad)?;
    let ids = match r.get_array("Idp") {
        Some(Array::Uint(v)) => v,
        _ => return Err(bad("no uint array 'Idp'".into())),
    };
    if file_time != time || ids.as_slice() != idp {
        return Ok(Some(Err(format!(
            "{} does not belong to its Part file (another time or other particles): not used",
            path.display()
        ))));
    }
    let pos = match r.get_array("Posd") {
        Some(Array::Double3(v)) if v.len() == idp.len() => v.clone(),
        _ => return Err(bad("no double3 array 'Posd' of Np entries".into())),
    };
    if let Some(i) = pos.iter().position(|p| p.iter().any(|x| !x.is_finite())) {
        return Err(bad(format!(
            "particle id {} has a non-finite position",
            idp[i]
        )));
    }
    let (prev_vel, prev_rho) = match (r.get_array("VelPre"), r.get_array("RhopPre")) {
        (Some(Array::Float3(v)), Some(Array::Float(d)))
            if v.len() == idp.len() && d.len() == idp.len() =>
        {
            (v.clone(), d.clone())
        }
        (None, None) => (Vec::new(), Vec::new()),
        _ => {
            return Err(bad(
                "arrays 'VelPre' and 'RhopPre' are not of Np entries".into()
            ));
        }
    };
    let sps_tau = match r.get_array("SpsTauRho2") {
        Some(Array::Float(t)) if t.len() == 6 * idp.len() => t
            .chunks_exact(6)
            .map(|c| std::array::from_fn(|k| c[k]))
            .collect(),
        None => Vec::new(),
        _ => return Err(bad("array 'SpsTauRho2' is not of 6 Np floats".into())),
    };
    let dt_next = r.get_f64("DtNext").map_err(bad)?;
    if !(dt_next.is_finite() && dt_next >= 0.0) {
        return Err(bad(format!("DtNext = {dt_next} is not a time step")));
    }
    let gauges = match (r.get_array("GaugeNext"), r.get_array("GaugeBytes")) {
        (Some(Array::Double(t)), Some(Array::Double(b)))
            if t.len() % 2 == 0 && b.len() == t.len() =>
        {
            t.chunks(2)
                .zip(b.chunks(2))
                .map(|(t, b)| GaugeMark {
                    next_compute: t[0],
                    next_output: t[1],
                    bytes: b[0] as u64,
                    kcorr_bytes: b[1] as u64,
                })
                .collect()
        }
        _ => {
            return Err(bad(
                "no double arrays 'GaugeNext' and 'GaugeBytes' of pairs".into(),
            ));
        }
    };
    Ok(Some(Ok(Restart {
        pos,
        extra: RestartExtra {
            state: StepState {
                dt_next,
                verlet_count: r.get_u32("VerletCount").map_err(bad)?,
                prev_vel,
                prev_rho,
                dt_modified: r.get_u64("DtModified").map_err(bad)?,
                sps_tau,
            },
            gauges,
        },
    })))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_restart_file_reads_back_what_was_written() {
        let dir = std::env::temp_dir().join(format!("sphyrna-restart-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let snap = Snapshot {
            idp: vec![3, 1, 2],
            pos: vec![[0.1, 0.2, 1.0 / 3.0], [1e-17, 2.0, 3.0], [4.0, 5.0, 6.0]],
            vel: vec![[0.0; 3]; 3],
            rho: vec![1000.0; 3],
        };
        let extra = RestartExtra {
            state: StepState {
                dt_next: 1.25e-4,
                verlet_count: 17,
                prev_vel: vec![[1.0, 2.0, 3.0]; 3],
                prev_rho: vec![999.5, 1000.5, 1001.0],
                dt_modified: 4,
                sps_tau: vec![[1.0, -2.0, 3.5e-3, 4.0, 5.0, 6.0]; 3],
            },
            gauges: vec![
                GaugeMark {
                    next_compute: 0.1,
                    next_output: 0.2,
                    bytes: 1234,
                    kcorr_bytes: 0,
                },
                GaugeMark {
                    next_compute: 0.3,
                    next_output: 0.4,
                    bytes: 5678,
                    kcorr_bytes: 910,
                },
            ],
        };
        write(&dir, 7, 0.5, &snap, &extra).unwrap();
        let back = read(&dir, 7, 0.5, &snap.idp).unwrap().unwrap().unwrap();
        assert_eq!(back.pos, snap.pos);
        assert_eq!(back.extra, extra);
        // Another time or another order: not this Part's.
        assert!(
            read(&dir, 7, 0.5000001, &snap.idp)
                .unwrap()
                .unwrap()
                .is_err()
        );
        assert!(read(&dir, 7, 0.5, &[1, 3, 2]).unwrap().unwrap().is_err());
        assert!(read(&dir, 8, 0.5, &snap.idp).unwrap().is_none());
        write(&dir, 8, 0.6, &snap, &extra).unwrap();
        remove_others(&dir, 8).unwrap();
        assert!(!path_of(&dir, 7).exists() && path_of(&dir, 8).exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
