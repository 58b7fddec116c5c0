//! Particle files: `Case.bi4`, `Part_XXXX.bi4`, `Part_Head.ibi4`, `PartInfo.ibi4`,
//! `PartOut_XXX.obi4` (formats.md §2).

use super::bi4::{Array, Item, Value, append_atomic, encode_file, encode_list, write_atomic};
use crate::backend::{Excluded, Snapshot};
use crate::case::{BlockKind, Case};
use crate::error::Result;
use std::path::{Path, PathBuf};

pub const APP_NAME: &str = concat!("sphyrna v", env!("CARGO_PKG_VERSION"));

/// Run-wide facts the headers of every file repeat.
#[derive(Debug, Clone)]
pub struct RunHeader {
    pub run_code: String,
    pub date: String,
    pub map_min: [f64; 3],
    pub map_max: [f64; 3],
    pub symplectic: bool,
}

/// Per-PART values (formats.md §2.2).
#[derive(Debug, Clone, Default)]
pub struct PartStats {
    pub cpart: u32,
    pub time: f64,
    pub npok: u32,
    pub nout: u32,
    pub step: u32,
    pub run_time: f64,
    pub domain_min: [f64; 3],
    pub domain_max: [f64; 3],
    pub dt_next: f64,
    pub dtmean: f64,
    pub dtmin: f64,
    pub dtmax: f64,
    pub timesim: f64,
    pub nct: u32,
    pub noutpos: u32,
    pub noutrho: u32,
    pub noutmov: u32,
    pub npb: u32,
    pub mem: i64,
}

/// DualSPHysics's `PeriMode` (1 x, 2 y, 4 z, summed) and period vectors of a run.
fn periodic_fields(case: &Case) -> (i32, [[f64; 3]; 3]) {
    match case.periodic().ok().flatten() {
        Some(per) => (
            (0..3).filter(|&k| per.axes[k]).map(|k| 1 << k).sum(),
            std::array::from_fn(|k| if per.axes[k] { per.inc[k] } else { [0.0; 3] }),
        ),
        None => (0, [[0.0; 3]; 3]),
    }
}

fn counts(case: &Case) -> [(&'static str, u64); 5] {
    [
        ("CaseNp", case.np() as u64),
        ("CaseNfixed", case.count(BlockKind::Fixed) as u64),
        ("CaseNmoving", case.count(BlockKind::Moving) as u64),
        ("CaseNfloat", case.count(BlockKind::Floating) as u64),
        ("CaseNfluid", case.count(BlockKind::Fluid) as u64),
    ]
}

/// Root `JPartDataBi4` values. `gencase` selects GenCase's 31-value form.
fn part_root(case: &Case, h: &RunHeader, gencase: bool, blank: bool) -> Item {
    let c = &case.constants;
    let mut r = Item::new("JPartDataBi4");
    let (lo, hi) = case.pos_bounds();
    let (pmode, pinc) = match gencase {
        true => (96, [[0.0; 3]; 3]),
        false => periodic_fields(case),
    };
    let (mmin, mmax) = if gencase {
        ([0.0; 3], [0.0; 3])
    } else {
        (h.map_min, h.map_max)
    };
    let f = |x: f64| if gencase { x } else { x as f32 as f64 };
    r.set("Piece", Value::Uint(0))
        .set("Npiece", Value::Uint(1))
        .set(
            "RunCode",
            Value::Text(if blank {
                "00000000".into()
            } else {
                h.run_code.clone()
            }),
        )
        .set(
            "Date",
            Value::Text(if blank { "???".into() } else { h.date.clone() }),
        )
        .set("AppName", Value::Text(APP_NAME.into()))
        .set("CaseName", Value::Text(case.name.clone()))
        .set("Data2d", Value::Bool(c.data2d))
        .set("Data2dPosY", Value::Double(c.data2d_posy))
        .set("MapPosMin", Value::Double3(mmin))
        .set("MapPosMax", Value::Double3(mmax))
        .set("PeriMode", Value::Int(if gencase { 96 } else { pmode }))
        .set("PeriXinc", Value::Double3(pinc[0]))
        .set("PeriYinc", Value::Double3(pinc[1]))
        .set("PeriZinc", Value::Double3(pinc[2]))
        .set("AxisDiv", Value::Int(if gencase { 99 } else { 0 }));
    for (n, v) in counts(case) {
        r.set(n, Value::Ullong(v));
    }
    r.set("CasePosMin", Value::Double3(lo))
        .set("CasePosMax", Value::Double3(hi))
        .set("NpDynamic", Value::Bool(false))
        .set("ReuseIds", Value::Bool(false))
        .set("Dp", Value::Double(f(c.dp)))
        .set("H", Value::Double(f(c.h)))
        .set("B", Value::Double(f(c.b)))
        .set("Rhop0", Value::Double(f(c.rhop0)))
        .set("Gamma", Value::Double(f(c.gamma)))
        .set("MassBound", Value::Double(f(c.mass_bound)))
        .set("MassFluid", Value::Double(f(c.mass_fluid)));
    if !gencase {
        r.set("Symmetry", Value::Bool(false))
            .set("Splitting", Value::Bool(false));
    }
    r
}

fn part_values(it: &mut Item, s: &PartStats, symplectic: bool, blank: bool) {
    it.set("Cpart", Value::Uint(s.cpart))
        .set("TimeStep", Value::Double(s.time))
        .set("Npok", Value::Uint(s.npok))
        .set("Nout", Value::Uint(s.nout))
        .set("Step", Value::Uint(s.step))
        .set(
            "RunTime",
            Value::Double(if blank { 0.0 } else { s.run_time }),
        )
        .set("DomainMin", Value::Double3(s.domain_min))
        .set("DomainMax", Value::Double3(s.domain_max))
        .set("NpTotal", Value::Ullong(s.npok as u64));
    if symplectic {
        it.set("SymplecticDtPre", Value::Double(s.dt_next));
    }
    it.set("dtmean", Value::Double(s.dtmean))
        .set("dtmin", Value::Double(s.dtmin))
        .set("dtmax", Value::Double(s.dtmax))
        .set(
            "timesim",
            Value::Double(if blank { 0.0 } else { s.timesim }),
        )
        .set("nct", Value::Uint(s.nct))
        .set("npsim", Value::Uint(s.npok))
        .set("npsave", Value::Uint(s.npok))
        .set("noutpos", Value::Uint(s.noutpos))
        .set("noutrho", Value::Uint(s.noutrho))
        .set("noutmov", Value::Uint(s.noutmov))
        .set("npbin", Value::Uint(s.npb))
        .set("npf", Value::Uint(s.npok - s.npb))
        .set("cpualloc", Value::Llong(s.mem));
}

/// GenCase's `Case.bi4` (formats.md §2.3): id order, `Posd`, real date, GenCase values.
pub fn case_bi4(case: &Case, bound_normals: Option<&[[f32; 3]]>) -> Vec<u8> {
    let h = RunHeader {
        run_code: String::new(),
        date: now_string(),
        map_min: [0.0; 3],
        map_max: [0.0; 3],
        symplectic: false,
    };
    let mut root = part_root(case, &h, true, false);
    let p = &case.particles;
    let mut part = Item::new("PART_0000");
    part.set("Cpart", Value::Uint(0))
        .set("TimeStep", Value::Double(0.0))
        .set("Npok", Value::Uint(p.len() as u32))
        .set("Step", Value::Uint(0))
        .set("RunTime", Value::Double(0.0))
        .set("DomainMin", Value::Double3([0.0; 3]))
        .set("DomainMax", Value::Double3([0.0; 3]));
    part.array("Idp", Array::Uint(p.idp.clone()))
        .array("Posd", Array::Double3(p.pos.clone()))
        .array("Vel", Array::Float3(p.vel.clone()))
        .array("Rhop", Array::Float(p.rho.clone()));
    if let Some(n) = bound_normals {
        // GenCase 5.4's mDBC normals: one per boundary particle, to the boundary.
        part.array("BoundNor", Array::Float3(n.to_vec()));
    }
    root.items.push(part);
    encode_file(&root)
}

/// What a run writes each PART (DualSPHysics's `-sv:`): `binx`, the Part files
/// (`data/Part_XXXX.bi4`, with `Part_Head.ibi4` and `PartOut_000.obi4`); `info`,
/// `data/PartInfo.ibi4`; `vtk`, `data/PartVtk_XXXX.vtk`; `csv`, `data/PartCsv_XXXX.csv`
/// (PartVTK's layouts, with Idp, Vel, Rhop, Press and Type). The default is binx and info.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SaveFormats {
    pub binx: bool,
    pub info: bool,
    pub vtk: bool,
    pub csv: bool,
}

impl Default for SaveFormats {
    fn default() -> Self {
        SaveFormats {
            binx: true,
            info: true,
            vtk: false,
            csv: false,
        }
    }
}

/// What the VTK and CSV outputs need to give each particle its pressure and type: the Tait
/// constants, the fixed/moving/floating id limits, and a two-phase run's phase of each id.
#[derive(Debug, Clone)]
struct ParticleEos {
    tait: (f32, f32, f32),
    id_limits: [u64; 3],
    phases: Option<std::sync::Arc<(Vec<u8>, crate::physics::multiphase::MpConsts)>>,
}

impl ParticleEos {
    fn new(case: &Case) -> Self {
        let c = &case.constants;
        let n = |k: BlockKind| case.count(k) as u64;
        let fixed = n(BlockKind::Fixed);
        let moving = fixed + n(BlockKind::Moving);
        let phases = case.multiphase().and_then(|t| {
            crate::physics::multiphase::MpConsts::new(case)
                .map(|m| std::sync::Arc::new((t.particle_phase(&case.blocks, case.np()), m)))
        });
        ParticleEos {
            tait: (c.rhop0 as f32, c.b as f32, c.gamma as f32),
            id_limits: [fixed, moving, case.nbound() as u64],
            phases,
        }
    }
    fn press(&self, snap: &Snapshot) -> Vec<f32> {
        crate::physics::multiphase::pressures(
            &snap.rho,
            &snap.idp,
            self.tait,
            self.phases.as_ref().map(|p| (p.0.as_slice(), &p.1)),
        )
    }
    fn kind(&self, idp: u32) -> u8 {
        particle_type(&self.id_limits, idp)
    }
}

/// PartVTK's Type of particle `idp`: 0 fixed, 1 moving, 2 floating, 3 fluid, from the id
/// limits of the fixed, moving and floating blocks (ids are in that order, then the fluid).
pub fn particle_type(id_limits: &[u64; 3], idp: u32) -> u8 {
    id_limits
        .iter()
        .position(|&l| (idp as u64) < l)
        .unwrap_or(3) as u8
}

/// Writer of the `data/` folder of a run.
#[derive(Debug, Clone)]
pub struct PartWriter {
    pub dir: PathBuf,
    header: RunHeader,
    save_pos_double: bool,
    formats: SaveFormats,
    eos: ParticleEos,
    /// The reference points of the moving bodies (`PartMotionRef.ibi4`), with `binx`.
    motion_ref: Option<super::motionref::MotionRef>,
    /// What a restart found torn and cut back, for the log.
    pub repaired: Vec<String>,
}

impl PartWriter {
    /// Creates `data/` with (for `binx`) `Part_Head.ibi4`, and, unless restarting, a new
    /// `PartOut_000.obi4` (`binx`) and `PartInfo.ibi4` (`info`).
    pub fn create(
        case: &Case,
        out: &Path,
        header: RunHeader,
        first_part: u32,
        restart: bool,
        formats: SaveFormats,
    ) -> Result<Self> {
        let dir = out.join("data");
        std::fs::create_dir_all(&dir).map_err(|e| crate::error::Error::io(&dir, e))?;
        let mut w = PartWriter {
            dir,
            header,
            save_pos_double: case.params.save_pos_double,
            formats,
            eos: ParticleEos::new(case),
            motion_ref: super::motionref::MotionRef::of_case(case).filter(|_| formats.binx),
            repaired: Vec::new(),
        };
        // A restart continues the list files: each cut back to its last whole record first
        // (a run killed while appending leaves a torn one), never appended to when broken.
        if restart {
            for (name, code) in [
                ("PartInfo.ibi4", "JPartDataBi4_Info"),
                ("PartOut_000.obi4", "JPartOutBi4"),
                (super::motionref::FILE, "JPartMotRefBi4"),
            ] {
                let path = w.dir.join(name);
                if path.exists() {
                    let (torn, later) = super::bi4::repair_list(&path, code, first_part)?;
                    if torn > 0 {
                        w.repaired.push(format!(
                            "{}: its last record was torn: cut back to its last whole one ({torn} bytes dropped)",
                            path.display()
                        ));
                    }
                    if later > 0 {
                        w.repaired.push(format!(
                            "{}: {later} record(s) of PARTs after {first_part} (their Part files were never written) dropped",
                            path.display()
                        ));
                    }
                }
            }
        }
        if let Some(m) = &w.motion_ref {
            let path = w.dir.join(super::motionref::FILE);
            if !restart || !path.exists() {
                write_atomic(
                    &path,
                    &encode_list("JPartMotRefBi4", &[m.root(case.params.time_out)]),
                )?;
            }
        }
        if formats.binx {
            write_atomic(
                &w.dir.join("Part_Head.ibi4"),
                &encode_file(&w.head(case, first_part)),
            )?;
            let pout = w.dir.join("PartOut_000.obi4");
            if !restart || !pout.exists() {
                write_atomic(&pout, &encode_list("JPartOutBi4", &[w.partout_root(case)]))?;
            }
        }
        let info = w.dir.join("PartInfo.ibi4");
        if formats.info && (!restart || !info.exists()) {
            let root = part_root(case, &w.header, false, false);
            write_atomic(&info, &encode_list("JPartDataBi4_Info", &[root]))?;
        }
        Ok(w)
    }

    fn head(&self, case: &Case, first_part: u32) -> Item {
        let c = &case.constants;
        let p = &case.params;
        let (lo, hi) = case.pos_bounds();
        let (pmode, pinc) = periodic_fields(case);
        let mut r = Item::new("JPartDataHead");
        r.set("FmtVersion", Value::Uint(180324))
            .set("AppName", Value::Text(APP_NAME.into()))
            .set("Date", Value::Text(self.header.date.clone()))
            .set("RunCode", Value::Text(self.header.run_code.clone()))
            .set("CaseName", Value::Text(case.name.clone()))
            .set("Data2d", Value::Bool(c.data2d))
            .set("Data2dPosY", Value::Double(c.data2d_posy))
            .set("Npiece", Value::Uint(1))
            .set("FirstPart", Value::Uint(first_part))
            .set("CasePosMin", Value::Double3(lo))
            .set("CasePosMax", Value::Double3(hi))
            .set("NpDynamic", Value::Bool(false))
            .set("ReuseIds", Value::Bool(false))
            .set("MapPosMin", Value::Double3(self.header.map_min))
            .set("MapPosMax", Value::Double3(self.header.map_max))
            .set("PeriMode", Value::Int(pmode))
            .set("PeriXinc", Value::Double3(pinc[0]))
            .set("PeriYinc", Value::Double3(pinc[1]))
            .set("PeriZinc", Value::Double3(pinc[2]))
            .set(
                "ViscoType",
                Value::Uint(match (p.visco_kind, p.sps) {
                    (crate::case::params::ViscoKind::Artificial, _) => 1,
                    (crate::case::params::ViscoKind::Laminar, true) => 2,
                    (crate::case::params::ViscoKind::Laminar, false) => 3,
                }),
            )
            .set("ViscoValue", Value::Float(p.visco as f32))
            .set(
                "ViscoBoundFactor",
                Value::Float(p.visco_bound_factor as f32),
            )
            .set("Symmetry", Value::Bool(false))
            .set("Splitting", Value::Bool(false));
        for (n, v) in [
            ("Dp", c.dp),
            ("H", c.h),
            ("B", c.b),
            ("Gamma", c.gamma),
            ("RhopZero", c.rhop0),
            ("MassBound", c.mass_bound),
            ("MassFluid", c.mass_fluid),
        ] {
            r.set(n, Value::Double(v as f32 as f64));
        }
        r.set("Gravity", Value::Float3(c.gravity.map(|g| g as f32)));
        for (n, v) in counts(case) {
            r.set(n, Value::Ullong(v));
        }
        let mut mb = Item::new("MkBlocks");
        mb.set("Count", Value::Uint(case.blocks.len() as u32));
        for (k, b) in case.blocks.iter().enumerate() {
            let mut it = Item::new(&format!("MkBlock_{k:03}"));
            it.set("Type", Value::Text(b.kind.name().into()))
                .set("Mk", Value::Uint(b.mk))
                .set("MkType", Value::Uint(b.mktype))
                .set("Count", Value::Uint(b.count));
            mb.items.push(it);
        }
        r.items.push(mb);
        r
    }

    fn partout_root(&self, case: &Case) -> Item {
        let mut r = Item::new("JPartOutBi4");
        r.set("Piece", Value::Uint(0))
            .set("Npiece", Value::Uint(1))
            .set("RunCode", Value::Text("00000000".into()))
            .set("Date", Value::Text("???".into()))
            .set("AppName", Value::Text(APP_NAME.into()))
            .set("Data2d", Value::Bool(case.constants.data2d))
            .set("FmtVersion", Value::Uint(180320))
            .set("Block", Value::Uint(0))
            .set("MapPosMin", Value::Double3(self.header.map_min))
            .set("MapPosMax", Value::Double3(self.header.map_max))
            .set("RhopMin", Value::Float(case.params.rhop_out_min as f32))
            .set("RhopMax", Value::Float(case.params.rhop_out_max as f32));
        for (n, v) in counts(case) {
            r.set(n, Value::Ullong(v));
        }
        r
    }

    pub fn part_path(&self, cpart: u32) -> PathBuf {
        self.dir.join(format!("Part_{cpart:04}.bi4"))
    }

    /// The root item of this run's Part files (the case's values, the same in every file).
    pub fn part_file_root(&self, case: &Case) -> Item {
        part_root(case, &self.header, false, true)
    }

    /// Writes the PART in the formats asked for: `Part_XXXX.bi4` under `root`
    /// (`part_file_root`, so that a thread without the case can write: `output::queue`) and,
    /// when particles left since the previous PART, their record in `PartOut_000.obi4`; its
    /// record in `PartInfo.ibi4`; `PartVtk_XXXX.vtk`; `PartCsv_XXXX.csv`.
    pub fn write_part(
        &self,
        root: Item,
        s: &PartStats,
        snap: Snapshot,
        out: &[Excluded],
        restart: &super::restart::RestartExtra,
    ) -> Result<()> {
        // The state to continue from this PART, before anything of it appears (restart.rs);
        // without Part files there is nothing to continue from.
        if self.formats.binx {
            super::restart::write(&self.dir, s.cpart, s.time, &snap, restart)?;
        }
        if self.formats.vtk || self.formats.csv {
            let press = self.eos.press(&snap);
            let kind: Vec<u8> = snap.idp.iter().map(|&i| self.eos.kind(i)).collect();
            if self.formats.vtk {
                let path = self.dir.join(format!("PartVtk_{:04}.vtk", s.cpart));
                super::vtk::write_particles(&path, &snap, &press, &kind)?;
            }
            if self.formats.csv {
                let path = self.dir.join(format!("PartCsv_{:04}.csv", s.cpart));
                write_atomic(
                    &path,
                    particles_csv(s.time, &snap, &press, &kind).as_bytes(),
                )?;
            }
        }
        if self.formats.info {
            let mut info = Item::new(&format!("PART_{:04}", s.cpart)).hidden();
            part_values(&mut info, s, self.header.symplectic, false);
            let mut buf = Vec::new();
            info.encode(&mut buf);
            append_atomic(&self.dir.join("PartInfo.ibi4"), &buf)?;
        }
        if let Some(m) = &self.motion_ref {
            let mut buf = Vec::new();
            m.part_item(s.cpart, s.time, s.step, &snap).encode(&mut buf);
            append_atomic(&self.dir.join(super::motionref::FILE), &buf)?;
        }
        if self.formats.binx {
            self.write_binx(root, s, snap, out)?;
            super::restart::remove_previous(&self.dir, s.cpart)?;
        }
        Ok(())
    }

    fn write_binx(
        &self,
        mut root: Item,
        s: &PartStats,
        snap: Snapshot,
        out: &[Excluded],
    ) -> Result<()> {
        // The particles that left, before the Part file: a run killed between the two resumes
        // from the PART before, whose restart cuts this record off (bi4::repair_list).
        if !out.is_empty() {
            let mut it = Item::new(&format!("PART_{:04}", s.cpart)).hidden();
            it.set("Cpart", Value::Uint(s.cpart))
                .set("TimeStep", Value::Double(s.time))
                .set("Nout", Value::Uint(out.len() as u32));
            it.array("Idp", Array::Uint(out.iter().map(|e| e.idp).collect()));
            if self.save_pos_double {
                it.array("Posd", Array::Double3(out.iter().map(|e| e.pos).collect()));
            } else {
                it.array(
                    "Pos",
                    Array::Float3(out.iter().map(|e| e.pos.map(|c| c as f32)).collect()),
                );
            }
            it.array("Vel", Array::Float3(out.iter().map(|e| e.vel).collect()))
                .array("Rhop", Array::Float(out.iter().map(|e| e.rho).collect()))
                .array(
                    "Motive",
                    Array::Uchar(out.iter().map(|e| e.motive as u8).collect()),
                );
            let mut buf = Vec::new();
            it.encode(&mut buf);
            append_atomic(&self.dir.join("PartOut_000.obi4"), &buf)?;
        }
        let mut part = Item::new(&format!("PART_{:04}", s.cpart));
        part_values(&mut part, s, self.header.symplectic, true);
        // The snapshot's arrays move into the item: no copies of 100s of MB at 4 M particles.
        part.array("Idp", Array::Uint(snap.idp));
        if self.save_pos_double {
            part.array("Posd", Array::Double3(snap.pos));
        } else {
            part.array(
                "Pos",
                Array::Float3(snap.pos.iter().map(|p| p.map(|c| c as f32)).collect()),
            );
        }
        part.array("Vel", Array::Float3(snap.vel))
            .array("Rhop", Array::Float(snap.rho));
        root.items.push(part);
        write_atomic(&self.part_path(s.cpart), &encode_file(&root))?;
        Ok(())
    }
}

/// The particles of one PART in PartVTK's CSV layout: a line of time and counts, a blank
/// line, the column names, then a row a particle (floats as `%15.7E`, `;` after each field).
fn particles_csv(time: f64, snap: &Snapshot, press: &[f32], kind: &[u8]) -> String {
    use super::csvfmt::{fmt_e7, fmt_g};
    let count = |k: u8| kind.iter().filter(|&&x| x == k).count();
    let np = snap.idp.len();
    let mut t = String::from("TimeStep [s];Np;Nbound;Nfixed;Nmoving;Nfloat;Nfluid\n");
    t += &format!(
        "{};{np};{};{};{};{};{}\n\n",
        fmt_g(time),
        np - count(3),
        count(0),
        count(1),
        count(2),
        count(3)
    );
    t += "Pos.x [m];Pos.y [m];Pos.z [m];Idp;Vel.x [m/s];Vel.y [m/s];Vel.z [m/s];Rhop [kg/m^3];Press [Pa];Type;\n";
    for i in 0..np {
        let p = snap.pos[i];
        let v = snap.vel[i];
        t += &format!(
            "{};{};{};{};{};{};{};{};{};{};\n",
            fmt_e7(p[0]),
            fmt_e7(p[1]),
            fmt_e7(p[2]),
            snap.idp[i],
            fmt_e7(v[0] as f64),
            fmt_e7(v[1] as f64),
            fmt_e7(v[2] as f64),
            fmt_e7(snap.rho[i] as f64),
            fmt_e7(press[i] as f64),
            kind[i]
        );
    }
    t
}

/// `dd-mm-yyyy hh:mm:ss` in UTC (no time-zone database needed).
pub fn now_string() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0) as i64;
    let days = secs.div_euclid(86400);
    let rem = secs.rem_euclid(86400);
    // Civil-from-days (Howard Hinnant's algorithm).
    let z = days + 719468;
    let era = z.div_euclid(146097);
    let doe = z - era * 146097;
    let yoe = (doe - doe / 1460 + doe / 36524 - doe / 146096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + if m <= 2 { 1 } else { 0 };
    format!(
        "{d:02}-{m:02}-{y:04} {:02}:{:02}:{:02}",
        rem / 3600,
        (rem / 60) % 60,
        rem % 60
    )
}

/// A random-looking 8-character run code.
pub fn run_code() -> String {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let mut x = (t as u64) ^ ((std::process::id() as u64) << 32) ^ 0x9E37_79B9_7F4A_7C15;
    (0..8)
        .map(|_| {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let c = (x % 36) as u8;
            (if c < 10 { b'0' + c } else { b'A' + c - 10 }) as char
        })
        .collect()
}
