//! Legacy-VTK particle files for ParaView, as PartVTK writes them: points with Idp, Vel,
//! Rhop, Press and Type (0 fixed, 1 moving, 2 floating, 3 fluid, from the id ranges).

use crate::backend::Snapshot;
use crate::error::{Error, Result};
use std::io::Write;
use std::path::Path;

pub struct VtkFields<'a> {
    pub snap: &'a Snapshot,
    pub press: &'a [f32],
    pub kind: &'a [u8],
}

pub fn write_vtk(path: &Path, f: &VtkFields) -> Result<()> {
    let s = f.snap;
    let n = s.idp.len();
    let mut b: Vec<u8> = Vec::with_capacity(n * 64 + 512);
    let io = |e| Error::io(path, e);
    writeln!(
        b,
        "# vtk DataFile Version 3.0\nsphyrna particles\nBINARY\nDATASET POLYDATA"
    )
    .map_err(io)?;
    writeln!(b, "POINTS {n} float").map_err(io)?;
    for p in &s.pos {
        for c in p {
            b.extend_from_slice(&(*c as f32).to_be_bytes());
        }
    }
    writeln!(b, "\nVERTICES {n} {}", 2 * n).map_err(io)?;
    for i in 0..n as u32 {
        b.extend_from_slice(&1u32.to_be_bytes());
        b.extend_from_slice(&i.to_be_bytes());
    }
    writeln!(
        b,
        "\nPOINT_DATA {n}\nSCALARS Idp unsigned_int\nLOOKUP_TABLE default"
    )
    .map_err(io)?;
    for i in &s.idp {
        b.extend_from_slice(&i.to_be_bytes());
    }
    writeln!(b, "\nVECTORS Vel float").map_err(io)?;
    for v in &s.vel {
        for c in v {
            b.extend_from_slice(&c.to_be_bytes());
        }
    }
    for (name, vals) in [("Rhop", &s.rho[..]), ("Press", f.press)] {
        writeln!(b, "\nSCALARS {name} float\nLOOKUP_TABLE default").map_err(io)?;
        for x in vals {
            b.extend_from_slice(&x.to_be_bytes());
        }
    }
    writeln!(b, "\nSCALARS Type unsigned_char\nLOOKUP_TABLE default").map_err(io)?;
    b.extend_from_slice(f.kind);
    b.push(b'\n');
    crate::output::bi4::write_atomic(path, &b)
}
