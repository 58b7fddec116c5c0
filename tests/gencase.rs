//! sphyrna's GenCase: particle counts and positions of the shipped cases, constants, the
//! hydrostatic initial density, and GenCase output read back.

use sphyrna::case::{self, BlockKind, Overrides};
use std::path::PathBuf;

fn case_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(name)
}

#[test]
fn dam_break_matches_gencase() {
    // validation.md §2.3: GenCase gives 21 001 particles, 1 001 fixed (mk 10), 20 000 fluid (mk 1).
    let c = case::load(&case_path("DamBreak2D_Def.xml"), &Overrides::default()).unwrap();
    assert_eq!(c.np(), 21001);
    assert_eq!(c.count(BlockKind::Fixed), 1001);
    assert_eq!(c.count(BlockKind::Fluid), 20000);
    assert_eq!(c.blocks[0].mk, 10);
    assert_eq!(c.blocks[1].mk, 1);
    let k = &c.constants;
    assert!(k.data2d);
    assert!((k.h - 0.014_142_135_6).abs() < 1e-9);
    assert!((k.b - 1_115_537.14).abs() < 0.1, "B = {}", k.b);
    assert!((k.cs0() - 88.3672).abs() < 1e-3);
    assert!((k.mass_fluid - 0.1).abs() < 1e-12 && (k.mass_bound - 0.1).abs() < 1e-12);
    // Fluid from z = 0.01 to 2.0 m and x = 0.01 to 1.0 m; walls at x = 0, 4 and z = 0.
    let fluid = c.blocks[1].begin as usize..c.np();
    let zs: Vec<f64> = fluid.clone().map(|i| c.particles.pos[i][2]).collect();
    let zmin = zs.iter().copied().fold(f64::INFINITY, f64::min);
    let zmax = zs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    assert!((zmin - 0.01).abs() < 1e-12 && (zmax - 2.0).abs() < 1e-12);
    // Hydrostatic density as stored by GenCase: 1002.4815 at z = 0.01 (formats.md §4.6).
    let i = fluid
        .clone()
        .find(|&i| (c.particles.pos[i][2] - 0.01).abs() < 1e-9)
        .unwrap();
    assert!(
        (c.particles.rho[i] - 1002.4815).abs() < 1e-3,
        "{}",
        c.particles.rho[i]
    );
    let top = fluid
        .clone()
        .find(|&i| (c.particles.pos[i][2] - 2.0).abs() < 1e-9)
        .unwrap();
    assert_eq!(c.particles.rho[top], 1000.0);
    for b in 0..1001 {
        assert_eq!(c.particles.rho[b], 1000.0);
        let p = c.particles.pos[b];
        assert!(p[0].abs() < 1e-12 || (p[0] - 4.0).abs() < 1e-12 || p[2].abs() < 1e-12);
    }
    // DtIni = h/c0 = 1.6004e-4 s (formats.md §4.6).
    assert!((k.h / k.cs0() - 1.6004e-4).abs() < 1e-8);
}

#[test]
fn dp_override_scales_the_counts() {
    let c = case::load(
        &case_path("DamBreak2D_Def.xml"),
        &Overrides {
            dp: Some(0.02),
            ..Default::default()
        },
    )
    .unwrap();
    // Fluid 50 x 100 nodes, walls 201 + 151 + 151 - 2.
    assert_eq!(c.count(BlockKind::Fluid), 5000);
    assert_eq!(c.count(BlockKind::Fixed), 501);
    assert!((c.constants.mass_fluid - 0.4).abs() < 1e-12);
}

/// The shipped drops are the nodes inside their shapes (drawn in mode solid): the oscillating
/// droplet's ellipse of semi-axes 0.22 and 0.1818 m at dp 0.01 holds 1,261 particles, each
/// inside it, so that Lamb's period of the nominal shape is the reference (drawn full, the
/// nodes within 0.65 dp outside it make it 1,337 and the period 5 % longer).
#[test]
fn the_shipped_drops_are_the_nodes_inside_their_shapes() {
    let path = case_path("OscillatingDroplet2D_Def.xml");
    let ov = Overrides {
        dp: Some(0.01),
        ..Default::default()
    };
    let c = case::load(&path, &ov).unwrap();
    let drop = c
        .blocks
        .iter()
        .find(|b| b.kind == BlockKind::Fluid && b.mktype == 1)
        .unwrap();
    assert_eq!(drop.count, 1261);
    for i in drop.begin..drop.begin + drop.count {
        let p = c.particles.pos[i as usize];
        let q = ((p[0] - 0.5) / 0.22).powi(2) + ((p[2] - 0.5) / 0.1818181818).powi(2);
        assert!(q <= 1.0 + 1e-9, "{p:?} outside the ellipse");
    }
}

#[test]
fn still_tank_and_spheric2_counts() {
    let c = case::load(&case_path("StillTank2D_Def.xml"), &Overrides::default()).unwrap();
    // Water 1 x 0.5 m on 0.01 m: 99 x 50 interior nodes; walls 101 + 2 x 70.
    assert_eq!(c.count(BlockKind::Fluid), 99 * 50);
    assert_eq!(c.count(BlockKind::Fixed), 101 + 2 * 70);
    let c = case::load(
        &case_path("Spheric2_Def.xml"),
        &Overrides {
            dp: Some(0.04),
            ..Default::default()
        },
    )
    .unwrap();
    assert!(!c.constants.data2d);
    assert!((c.constants.h - 0.08).abs() < 1e-12, "h = 2 dp");
    // Each box side goes to its nearest node, index floor(x / dp + 0.5) in double precision
    // (GenCase's rule: a side half-way between two nodes goes up, unless rounding puts it
    // just under). Water on dp = 0.04: x from 1.992 (49.8 -> node 50) to 1.992 + 1.228
    // (80.49999999999999 -> 80), 31 nodes; y 0..=25, 26; z from 0 to 0.55 (13.75 -> 14), 15.
    assert_eq!(c.count(BlockKind::Fluid), 31 * 26 * 15);
    // Obstacle block mkbound 1 (mk 11): x 0.66..0.66 + 0.16 (16.5..20.5 -> 17..=21, 5), y
    // 0.30..0.30 + 0.40 (7.5..17.5 -> 8..=18, 11), z 0..0.16 (0..=4, 5).
    let ob = c.blocks.iter().find(|b| b.mktype == 1).unwrap();
    assert_eq!(ob.count, 5 * 11 * 5);
    assert_eq!(ob.mk, 11);
}

#[test]
fn gencase_output_round_trips_through_the_solver_loader() {
    let dir = std::env::temp_dir().join(format!("sphyrna-gencase-{}", std::process::id()));
    let (c, src) = case::def::load_def(
        &case_path("DamBreak2D_Def.xml"),
        Some(0.02),
        case::def::Purpose::Run,
    )
    .unwrap();
    case::def::write_gencase(&c, &src, &dir.join("DamBreak2D")).unwrap();
    let back = case::load(&dir.join("DamBreak2D"), &Overrides::default()).unwrap();
    assert_eq!(back.np(), c.np());
    assert_eq!(back.blocks, c.blocks);
    assert_eq!(back.particles, c.particles);
    assert_eq!(back.params, c.params);
    assert!((back.constants.b - c.constants.b).abs() < 1e-6);
    std::fs::remove_dir_all(&dir).ok();
}

/// Every shipped case is well-formed XML as it stands (not only after the TinyXML leniencies
/// that the loader applies), so that other tools (Python's ElementTree, xmllint) read it too.
#[test]
fn shipped_cases_are_well_formed_xml() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("cases");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "xml") {
            let text = std::fs::read_to_string(&p).unwrap();
            if let Err(err) = roxmltree::Document::parse(&text) {
                panic!("{}: {err}", p.display());
            }
            n += 1;
        }
    }
    assert!(n >= 10, "only {n} case files found");
}

/// A triangle of fluid drawn with `drawpolygon`: in mode solid the lattice nodes inside it
/// (even-odd rule; nodes on its edges may go either way) and none outside; in the default
/// mode full also the nodes nearest its outline, some of them outside (GenCase's outline),
/// which is why the Rayleigh-Taylor cases draw their interface polygon in mode solid.
#[test]
fn polygon_draw_modes() {
    let dir = std::env::temp_dir().join(format!("sphyrna-polygon-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // Vertices (0, 0), (1, 0), (0, 0.7).
    let eps = 1e-9;
    let closed = |x: f64, z: f64| x > -eps && z > -eps && z < 0.7 * (1.0 - x) + eps;
    let open = |x: f64, z: f64| x > eps && z > eps && z < 0.7 * (1.0 - x) - eps;
    let interior = (1..20)
        .flat_map(|i| (1..14).map(move |k| (0.05 * i as f64, 0.05 * k as f64)))
        .filter(|&(x, z)| open(x, z))
        .count();
    for mode in ["solid", "full"] {
        let xml = format!(
            r#"<?xml version="1.0" encoding="UTF-8" ?>
<case><casedef>
  <constantsdef><gravity x="0" y="0" z="-9.81" /><rhop0 value="1000" /><hswl value="0" auto="true" />
    <gamma value="7" /><speedsystem value="0" auto="true" /><coefsound value="20" />
    <speedsound value="0" auto="true" /><coefh value="1.0" /><cflnumber value="0.2" /></constantsdef>
  <geometry>
    <definition dp="0.05"><pointmin x="-0.2" y="0" z="-0.2" /><pointmax x="1.2" y="0" z="1" /></definition>
    <commands><mainlist>
      <setmkfluid mk="0" /><setdrawmode mode="{mode}" />
      <drawpolygon><point x="0" y="0" z="0" /><point x="1" y="0" z="0" /><point x="0" y="0" z="0.7" /></drawpolygon>
      <setmkbound mk="0" /><setdrawmode mode="full" />
      <drawbox><boxfill>bottom</boxfill><point x="-0.1" y="0" z="-0.1" /><size x="1.2" y="0" z="0.5" /></drawbox>
    </mainlist></commands>
  </geometry></casedef>
  <execution><parameters><parameter key="Visco" value="0.01" /><parameter key="TimeMax" value="0.1" /><parameter key="TimeOut" value="0.1" /></parameters></execution>
</case>"#
        );
        let p = dir.join(format!("Poly{mode}_Def.xml"));
        std::fs::write(&p, xml).unwrap();
        let c = case::load(&p, &Overrides::default()).unwrap();
        let fluid: Vec<[f64; 3]> = (c.nbound()..c.np()).map(|i| c.particles.pos[i]).collect();
        let outside = fluid.iter().filter(|p| !closed(p[0], p[2])).count();
        let inner = fluid.iter().filter(|p| open(p[0], p[2])).count();
        assert_eq!(inner, interior, "{mode}: interior nodes missing");
        if mode == "solid" {
            assert_eq!(outside, 0, "solid mode drew nodes outside the polygon");
        } else {
            assert!(outside > 0, "full mode drew no outline");
        }
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Writes `dir/NAME_Def.xml`: the shipped definition `template` with its `<geometry>`
/// replaced by `geometry`; returns its path.
fn write_def(template: &str, geometry: &str, dir: &std::path::Path, name: &str) -> PathBuf {
    let text = std::fs::read_to_string(case_path(template)).unwrap();
    let (a, rest) = text.split_once("<geometry>").unwrap();
    let (_, b) = rest.split_once("</geometry>").unwrap();
    std::fs::create_dir_all(dir).unwrap();
    let path = dir.join(format!("{name}_Def.xml"));
    std::fs::write(&path, format!("{a}{geometry}{b}")).unwrap();
    path
}

/// The message of GenCase's refusal of the definition at `path` (it must refuse it).
fn gencase_error(path: &std::path::Path, dp: Option<f64>) -> String {
    case::def::load_def(path, dp, case::def::Purpose::GenCase)
        .err()
        .expect("GenCase refuses the definition")
        .to_string()
}

/// The 2-D dam break's definition with its `<geometry>` replaced by `geometry`, loaded.
fn load_geometry(name: &str, geometry: &str) -> sphyrna::case::Case {
    let dir = std::env::temp_dir().join(format!("sphyrna-geometry-{}-{name}", std::process::id()));
    let path = write_def("DamBreak2D_Def.xml", geometry, &dir, name);
    let c = case::load(&path, &Overrides::default()).unwrap();
    let _ = std::fs::remove_dir_all(&dir);
    c
}

/// GenCase's lattice and drawing rules on a definition of the test's own (dp 0.1, no
/// `pointref`, so the lattice runs through `pointmin` (-0.05): nodes at -0.05 + 0.1 i):
/// a box drawn while `setactive drawpoints="0"` marks nothing, `resetdraw` draws again; box
/// sides go to the nearest node, a half-way one up (0 -> 0.5 -> node 1 at 0.05, 1.0 -> 10.5
/// -> node 11 at 1.05);
/// `boxfill all^top` draws every face but the top; `newvarcte` may use `Dp` (in the
/// definition and in the GenCase output the solver reads) and GenCase's
/// `roundposx()`; a fill box fills the nodes strictly inside it.
#[test]
fn lattice_through_pointmin_nearest_nodes_and_inactive_draws() {
    let geometry = r##"<geometry>
        <definition dp="0.1">
            <pointmin x="-0.05" y="0" z="-0.05" />
            <pointmax x="2" y="0" z="2" />
        </definition>
        <commands>
            <mainlist>
                <newvarcte w="Dp*10" xr="roundposx(1.02)" />
                <setactive drawpoints="0" drawshapes="1" />
                <setmkbound mk="5" />
                <drawbox><boxfill>solid</boxfill><point x="0" y="0" z="0" /><size x="2" y="0" z="2" /></drawbox>
                <resetdraw />
                <setmkbound mk="0" />
                <drawbox><boxfill>all^top</boxfill><point x="0" y="0" z="0" /><size x="#w" y="0" z="#w" /></drawbox>
                <setmkfluid mk="0" />
                <fillbox x="0.5" y="0" z="0.5">
                    <modefill>void</modefill>
                    <point x="0" y="0" z="0" />
                    <size x="#xr" y="0" z="0.72" />
                </fillbox>
            </mainlist>
        </commands>
    </geometry>"##;
    let c = load_geometry("Lattice", geometry);
    // Walls: nodes 1..=11 in x and z; bottom 11, left and right 10 each; nothing of mk 5.
    assert_eq!(c.blocks.len(), 2, "{:?}", c.blocks);
    assert_eq!(c.count(BlockKind::Fixed), 31);
    // Fluid: x nodes 2..=10 (inside the walls; the fill box to xr = 1.05 reaches them), z
    // 2..=7 (strictly under 0.72).
    assert_eq!(c.count(BlockKind::Fluid), 9 * 6);
    let xs = |r: std::ops::Range<usize>| -> (f64, f64) {
        let v: Vec<f64> = r.map(|i| c.particles.pos[i][0]).collect();
        (
            v.iter().copied().fold(f64::MAX, f64::min),
            v.iter().copied().fold(f64::MIN, f64::max),
        )
    };
    let (b0, b1) = xs(0..31);
    assert!(
        (b0 - 0.05).abs() < 1e-12 && (b1 - 1.05).abs() < 1e-12,
        "{b0} {b1}"
    );
    let (f0, f1) = xs(31..c.np());
    assert!(
        (f0 - 0.15).abs() < 1e-12 && (f1 - 0.95).abs() < 1e-12,
        "{f0} {f1}"
    );
    // The solver reads its GenCase output back: Name.xml's `newvarcte` sees Dp too.
    let (_, _, base) = gencase_of("LatticeOut", geometry);
    let back = case::load(&base, &Overrides::default()).unwrap();
    assert_eq!(back.np(), c.np());
}

/// `drawprism` in 2-D (dp 0.1, lattice through 0): a right triangle (0,0), (2,0), (2,1)
/// extruded along y. With `mask="5"` (side 3, from corner 3 back to corner 1: the
/// hypotenuse) and mode full, the open prism draws its bottom (21 nodes) and its right side
/// (10 more) and fills nothing. In mode face with no mask the hypotenuse adds the nodes
/// within 0.65 dp of it (normal distance |z - x/2| 2/sqrt 5): one at even x, two at odd x,
/// 31, of which (0, 0), (0.1, 0) and (2, 1) are already drawn: 59.
#[test]
fn prisms_draw_their_unmasked_faces() {
    let prism = |mode: &str, mask: &str| {
        format!(
            r##"<geometry>
        <definition dp="0.1">
            <pointref x="0" y="0" z="0" />
            <pointmin x="-1" y="0" z="-1" />
            <pointmax x="3" y="0" z="2" />
        </definition>
        <commands>
            <mainlist>
                <setdrawmode mode="{mode}" />
                <setmkbound mk="0" />
                <drawprism mask="{mask}">
                    <point x="0" y="-1" z="0" /><point x="2" y="-1" z="0" /><point x="2" y="-1" z="1" />
                    <point x="0" y="1" z="0" /><point x="2" y="1" z="0" /><point x="2" y="1" z="1" />
                </drawprism>
                <setmkfluid mk="0" />
                <drawbox><boxfill>solid</boxfill><point x="2.5" y="0" z="0.5" /><size x="0.2" y="0" z="0.2" /></drawbox>
            </mainlist>
        </commands>
    </geometry>"##
        )
    };
    let c = load_geometry("PrismOpen", &prism("full", "5"));
    assert_eq!(c.count(BlockKind::Fixed), 31);
    let c = load_geometry("PrismFaces", &prism("face", "0"));
    assert_eq!(c.count(BlockKind::Fixed), 59);
    // Closed and full: the faces and the nodes inside, x/2 > z > 0 for 0 < x < 2.
    let c = load_geometry("PrismFull", &prism("full", ""));
    let inside = (1..20)
        .map(|i| (1..10).filter(|&k| (k as f64) < i as f64 / 2.0).count())
        .sum::<usize>();
    assert!(c.count(BlockKind::Fixed) >= 59 && c.count(BlockKind::Fixed) <= 59 + inside);
    assert!(
        c.count(BlockKind::Fixed) > 59 + inside / 2,
        "{} {inside}",
        c.count(BlockKind::Fixed)
    );
}

/// `setshapemode` and `shapeout` on a definition of the test's own (2-D, dp 0.1, the
/// 2-D dam break's mkboundfirst 10): the boundary boxes' faces that `boxfill` draws, as
/// drawn (`_Actual`) and moved out by dp/2 (`_Dp`), with their global mk; the fluid's box
/// and the void's are not in a `bound` file; `<vtkout>` of `Name.xml` lists the files.
#[test]
fn shape_files_hold_the_drawn_faces() {
    let geometry = r#"<geometry>
        <definition dp="0.1"><pointref x="0" y="0" z="0" />
            <pointmin x="-1" y="0" z="-1" /><pointmax x="5" y="0" z="3" /></definition>
        <commands><mainlist>
            <setshapemode>actual | dp | bound</setshapemode>
            <setmkfluid mk="0" />
            <drawbox><boxfill>solid</boxfill><point x="0.2" y="-1" z="0.2" /><size x="1" y="2" z="1" /></drawbox>
            <setmkbound mk="0" />
            <drawbox><boxfill>bottom | left</boxfill><point x="0" y="-1" z="0" /><size x="4" y="2" z="2" /></drawbox>
            <shapeout file="tank" />
            <setmkvoid />
            <drawbox><boxfill>solid</boxfill><point x="3" y="-1" z="0" /><size x="0.5" y="2" z="0.5" /></drawbox>
            <setmkbound mk="3" />
            <drawbox><boxfill>solid</boxfill><point x="3" y="-1" z="0" /><size x="0.5" y="2" z="0.5" /></drawbox>
            <shapeout file="" />
        </mainlist></commands>
    </geometry>"#;
    let dir = std::env::temp_dir().join(format!("sphyrna-shapes-{}", std::process::id()));
    let def = write_def("DamBreak2D_Def.xml", geometry, &dir, "Shapes");
    let (c, src) = case::def::load_def(&def, None, case::def::Purpose::GenCase).unwrap();
    let base = dir.join("out/Shapes");
    let files = case::def::write_gencase(&c, &src, &base)
        .unwrap()
        .shape_files;
    let names: Vec<&str> = files.iter().map(|f| f.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "Shapes_tank_Dp.vtk",
            "Shapes_tank_Actual.vtk",
            "Shapes__Dp.vtk",
            "Shapes__Actual.vtk"
        ]
    );
    // The tank: its bottom and left faces, 2 shapes of 6 points.
    assert_eq!(
        (files[1].shapes, files[1].points, files[1].mk.clone()),
        (2, 6, vec![10])
    );
    let read = |n: &str| sphyrna::output::vtk_read::read_surface(&dir.join("out").join(n)).unwrap();
    let actual = read("Shapes_tank_Actual.vtk");
    let dp = read("Shapes_tank_Dp.vtk");
    let bounds = |s: &sphyrna::output::vtk_read::Surface| {
        let f = |k: usize, pick: fn(f64, f64) -> f64, init: f64| {
            s.points.iter().map(|p| p[k]).fold(init, pick)
        };
        (
            [
                f(0, f64::min, 9.0),
                f(1, f64::min, 9.0),
                f(2, f64::min, 9.0),
            ],
            [
                f(0, f64::max, -9.0),
                f(1, f64::max, -9.0),
                f(2, f64::max, -9.0),
            ],
        )
    };
    let close = |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-6);
    let (lo, hi) = bounds(&actual);
    assert!(
        close(lo, [0.0, -1.0, 0.0]) && close(hi, [4.0, 1.0, 2.0]),
        "{lo:?} {hi:?}"
    );
    let (lo, hi) = bounds(&dp);
    assert!(
        close(lo, [-0.05, -1.05, -0.05]) && close(hi, [4.05, 1.05, 2.05]),
        "{lo:?} {hi:?}"
    );
    assert_eq!(actual.cell_array("Mk"), Some(&[10.0, 10.0][..]));
    // The second file: the obstacle alone (mkbound 3, mk 13), six faces; the void box that
    // came before it is not a boundary.
    assert_eq!(
        (files[3].shapes, files[3].points, files[3].mk.clone()),
        (6, 8, vec![13])
    );
    let xml = std::fs::read_to_string(base.with_extension("xml")).unwrap();
    assert!(xml.contains(r#"<vtkfile name="Shapes_tank_Actual.vtk" mk="10" mkbound="0" />"#));
    assert!(xml.contains(r#"<vtkfile name="Shapes__Dp.vtk" mk="13" mkbound="3" />"#));
    std::fs::remove_dir_all(&dir).ok();
}

/// GenCase builds what the solver will refuse: a rotating body (`mvrot`) and advanced shifting
/// (`Shifting=4`) pass
/// unread into `Name.xml` (with the movement's XML), as DualSPHysics's GenCase passes them,
/// and the solver refuses them by name when it loads that case; a run of the definition
/// itself refuses them at once.
#[test]
fn gencase_passes_on_what_the_solver_refuses() {
    let template = std::fs::read_to_string(case_path("DamBreak2D_Def.xml")).unwrap();
    let (a, rest) = template.split_once("</geometry>").unwrap();
    let (a, _) = a.split_once("<commands>").unwrap();
    let geometry = r#"<commands><mainlist>
            <setmkfluid mk="0" />
            <drawbox><boxfill>solid</boxfill><point x="0.1" y="-1" z="0.1" /><size x="1" y="2" z="1" /></drawbox>
            <setmkbound mk="0" />
            <drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="-1" z="0" /><size x="4" y="2" z="2" /></drawbox>
            <setmkbound mk="5" />
            <drawbox><boxfill>solid</boxfill><point x="2" y="-1" z="0.5" /><size x="0.2" y="2" z="0.2" /></drawbox>
        </mainlist></commands>
    </geometry>
    <motion><objreal ref="5"><begin mov="1" start="0" />
        <mvrot id="1" duration="2" anglesunits="degrees"><vel ang="45" /><axisp1 x="2.1" y="0" z="0.6" /><axisp2 x="2.1" y="1" z="0.6" /></mvrot>
    </objreal></motion>"#;
    let rest = rest.replacen(
        "<parameters>",
        r#"<parameters><parameter key="Shifting" value="4" />"#,
        1,
    );
    let dir = std::env::temp_dir().join(format!("sphyrna-passon-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let def = dir.join("PassOn_Def.xml");
    std::fs::write(&def, format!("{a}{geometry}{rest}")).unwrap();
    let (c, src) = case::def::load_def(&def, Some(0.05), case::def::Purpose::GenCase).unwrap();
    assert_eq!(c.count(BlockKind::Moving), 25);
    let base = dir.join("out/PassOn");
    case::def::write_gencase(&c, &src, &base).unwrap();
    let xml = std::fs::read_to_string(base.with_extension("xml")).unwrap();
    assert!(
        xml.contains(r#"<objreal ref="0"><!-- mkbound 5 -->"#),
        "{xml}"
    );
    assert!(xml.contains(r#"<vel ang="45" />"#));
    let e = case::load(&base, &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("PassOn.xml") && e.contains("Shifting"), "{e}");
    let e = case::def::load_def(&def, Some(0.05), case::def::Purpose::Run)
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("PassOn_Def.xml") && e.contains("mvrot"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `drawprism` in 3-D (dp 0.1, lattice through 0): a right prism on the triangle (0,0),
/// (2,0), (2,1) of the x-z plane, 1 m along y, drawn solid holds the nodes with z <= x / 2:
/// sum over the 21 columns of floor(i / 2) + 1 = 121 per y layer, 11 layers; a unit square
/// prism with its base and top masked, drawn as faces, holds its four sides' nodes: 40 a
/// layer, 11 layers. A prism whose top is not its base moved is refused by name.
#[test]
fn prisms_in_3d() {
    let prism = |mode: &str, mask: &str, pts: &str| {
        format!(
            r#"<geometry>
        <definition dp="0.1"><pointref x="0" y="0" z="0" />
            <pointmin x="-1" y="-1" z="-1" /><pointmax x="3" y="2" z="2" /></definition>
        <commands><mainlist>
            <setmkfluid mk="0" />
            <drawbox><boxfill>solid</boxfill><point x="-0.5" y="-0.5" z="1.6" /><size x="0.1" y="0.1" z="0.1" /></drawbox>
            <setdrawmode mode="{mode}" />
            <setmkbound mk="0" />
            <drawprism mask="{mask}">{pts}</drawprism>
        </mainlist></commands>
    </geometry>"#
        )
    };
    let corners = |base: &[[f64; 2]]| -> String {
        let mut s = String::new();
        for y in [0.0, 1.0] {
            for p in base {
                s += &format!(r#"<point x="{}" y="{y}" z="{}" />"#, p[0], p[1]);
            }
        }
        s
    };
    let load = |geometry: String| {
        let dir = std::env::temp_dir().join(format!("sphyrna-prism3d-{}", std::process::id()));
        let path = write_def("Spheric2_Def.xml", &geometry, &dir, "Prism3D");
        let c = case::def::load_def(&path, None, case::def::Purpose::GenCase);
        let _ = std::fs::remove_dir_all(&dir);
        c.map(|(c, _)| c)
    };
    let c = load(prism(
        "solid",
        "0",
        &corners(&[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0]]),
    ))
    .unwrap();
    assert_eq!(c.count(BlockKind::Fixed), 121 * 11);
    let square = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]];
    let c = load(prism("face", "1 | 2", &corners(&square))).unwrap();
    assert_eq!(c.count(BlockKind::Fixed), 40 * 11);
    let skew = corners(&square).replacen(
        r#"<point x="1" y="1" z="1" />"#,
        r#"<point x="1.5" y="1" z="1" />"#,
        1,
    );
    let e = load(prism("full", "0", &skew)).err().unwrap().to_string();
    assert!(
        e.contains("<drawprism>") && e.contains("not its base moved"),
        "{e}"
    );
}

/// `<initials><velocity mkfluid x y z>` gives those fluid particles their velocity in
/// `Name.bi4`, and leaves the others at rest; an initial condition sphyrna does not set is
/// refused by name.
#[test]
fn initial_velocities() {
    let template = std::fs::read_to_string(case_path("DamBreak2D_Def.xml")).unwrap();
    let with = |init: &str| {
        template.replacen(
            "</casedef>",
            &format!("<initials>{init}</initials></casedef>"),
            1,
        )
    };
    let dir = std::env::temp_dir().join(format!("sphyrna-initials-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("Init_Def.xml");
    std::fs::write(
        &path,
        with(r#"<velocity mkfluid="0" x="1.5" y="0" z="-0.5" />"#),
    )
    .unwrap();
    let (c, src) = case::def::load_def(&path, Some(0.05), case::def::Purpose::GenCase).unwrap();
    case::def::write_gencase(&c, &src, &dir.join("out/Init")).unwrap();
    let back = case::load(&dir.join("out/Init"), &Overrides::default()).unwrap();
    let nb = back.nbound();
    assert!(back.particles.vel[..nb].iter().all(|v| *v == [0.0; 3]));
    assert!(
        back.particles.vel[nb..]
            .iter()
            .all(|v| *v == [1.5, 0.0, -0.5])
    );
    std::fs::write(
        &path,
        with(r#"<moverandom mkfluid="0" randomseed="0" dpxyz="0.001" />"#),
    )
    .unwrap();
    let e = gencase_error(&path, Some(0.05));
    assert!(e.contains("<moverandom>"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// `drawfilestl` with an ASCII STL of the test's own, a unit cube of 12 triangles (and
/// `drawfilevtk` with the same cube as 6 quads of a VTK surface), scaled by
/// 0.5 and moved by 1 in x (dp 0.1, lattice through 0: the cube [1, 1.5] x [0, 0.5]^2 holds
/// 6^3 nodes): drawn `full` with `autofill` it holds them all, as faces its surface's
/// 6^3 - 4^3; in a 2-D case (y = 0.25) its cut, a square of 6 x 6 nodes, or its outline of 20.
#[test]
fn stl_surfaces_and_their_fill() {
    let v = |i: u32| cube_corner(i, 0.0);
    let quads = CUBE_FACES;
    let stl = ascii_stl(&quads.map(|q| q.map(v)));
    let dir = std::env::temp_dir().join(format!("sphyrna-stl-case-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("cube.stl"), stl).unwrap();
    // The same cube as a VTK surface of 6 quads (`drawfilevtk`).
    let mut vtk =
        String::from("# vtk DataFile Version 3.0\ncube\nASCII\nDATASET POLYDATA\nPOINTS 8 float\n");
    for i in 0..8 {
        let p = v(i);
        vtk += &format!("{} {} {}\n", p[0], p[1], p[2]);
    }
    vtk += "POLYGONS 6 30\n";
    for q in quads {
        vtk += &format!("4 {} {} {} {}\n", q[0], q[1], q[2], q[3]);
    }
    std::fs::write(dir.join("cube.vtk"), vtk).unwrap();
    let tag = std::cell::Cell::new("drawfilestl");
    let count = |template: &str, y: (f64, f64), mode: &str, autofill: bool| -> usize {
        let (cmd, file) = match tag.get() {
            "drawfilestl" => ("drawfilestl", "cube.stl"),
            _ => ("drawfilevtk", "cube.vtk"),
        };
        let geometry = format!(
            r#"<geometry>
        <definition dp="0.1"><pointref x="0" y="0" z="0" />
            <pointmin x="-1" y="{}" z="-1" /><pointmax x="3" y="{}" z="2" /></definition>
        <commands><mainlist>
            <setmkfluid mk="0" />
            <drawbox><boxfill>solid</boxfill><point x="-0.5" y="{}" z="1.6" /><size x="0.1" y="0" z="0.1" /></drawbox>
            <setdrawmode mode="{mode}" />
            <setmkbound mk="0" />
            <{cmd} file="{file}" autofill="{autofill}">
                <drawscale x="0.5" y="0.5" z="0.5" /><drawmove x="1" y="0" z="0" />
            </{cmd}>
        </mainlist></commands>
    </geometry>"#,
            y.0, y.1, y.0
        );
        let path = write_def(template, &geometry, &dir, "Stl");
        let (c, _) = case::def::load_def(&path, None, case::def::Purpose::GenCase).unwrap();
        c.count(BlockKind::Fixed)
    };
    assert_eq!(count("Spheric2_Def.xml", (-1.0, 2.0), "full", true), 216);
    assert_eq!(
        count("Spheric2_Def.xml", (-1.0, 2.0), "face", true),
        216 - 64
    );
    assert_eq!(
        count("Spheric2_Def.xml", (-1.0, 2.0), "full", false),
        216 - 64
    );
    assert_eq!(count("DamBreak2D_Def.xml", (0.25, 0.25), "full", true), 36);
    assert_eq!(count("DamBreak2D_Def.xml", (0.25, 0.25), "face", false), 20);
    tag.set("drawfilevtk");
    assert_eq!(count("Spheric2_Def.xml", (-1.0, 2.0), "full", true), 216);
    assert_eq!(count("DamBreak2D_Def.xml", (0.25, 0.25), "face", false), 20);
    std::fs::remove_dir_all(&dir).ok();
}

/// The faces of a cube as rings of its corners' numbers (`cube_corner`), outward; the
/// second is the top (z = 1).
const CUBE_FACES: [[u32; 4]; 6] = [
    [0, 2, 3, 1],
    [4, 5, 7, 6],
    [0, 1, 5, 4],
    [2, 6, 7, 3],
    [0, 4, 6, 2],
    [1, 3, 7, 5],
];

/// Corner `i` of the unit cube from (`o`, `o`, `o`): its bits 0, 1 and 2 are x, y and z.
fn cube_corner(i: u32, o: f64) -> [f64; 3] {
    [0, 1, 2].map(|b| o + (i >> b & 1) as f64)
}

/// An ASCII STL file of the quadrilaterals `quads`, each as two triangles.
fn ascii_stl(quads: &[[[f64; 3]; 4]]) -> String {
    let mut stl = String::from("solid cube\n");
    for q in quads {
        for t in [[q[0], q[1], q[2]], [q[0], q[2], q[3]]] {
            stl += " facet normal 0 0 0\n  outer loop\n";
            for p in t {
                stl += &format!("   vertex {} {} {}\n", p[0], p[1], p[2]);
            }
            stl += "  endloop\n endfacet\n";
        }
    }
    stl + "endsolid cube\n"
}

/// A closed STL surface is watertight for a fill whatever its orientation (each triangle takes
/// the nodes whose cell it overlaps), and `fillbox mkbound` is bounded by the boundaries it
/// names only: it crosses the others without taking their nodes.
#[test]
fn closed_surfaces_hold_their_fill_and_fill_boxes_pick_their_walls() {
    // The unit cube about the origin; its top is two rectangles either side of a slit 0.3 dp
    // wide at x = 0, as a mesh with a crack between its triangles.
    let sides = CUBE_FACES.iter().filter(|q| q != &&CUBE_FACES[1]);
    let mut quads: Vec<[[f64; 3]; 4]> = sides.map(|q| q.map(|i| cube_corner(i, -0.5))).collect();
    for (x0, x1) in [(-0.5, -0.015), (0.015, 0.5)] {
        quads.push([
            [x0, -0.5, 0.5],
            [x1, -0.5, 0.5],
            [x1, 0.5, 0.5],
            [x0, 0.5, 0.5],
        ]);
    }
    let stl = ascii_stl(&quads);
    let dir = std::env::temp_dir().join(format!("sphyrna-fill-walls-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("cube.stl"), stl).unwrap();
    // The unit cube about the origin, turned and then centred on (1.5, 0.5, 0.5), on dp 0.1,
    // an inner box's faces of mk 1, and a fill from a node between them.
    let fluid = |rotate: &str, inner: &str, fill: &str| -> (usize, usize) {
        let geometry = format!(
            r#"<geometry>
        <definition dp="0.1"><pointref x="0" y="0" z="0" />
            <pointmin x="-1" y="-1" z="-1" /><pointmax x="4" y="2" z="2" /></definition>
        <commands><mainlist>
            <setmkbound mk="0" />
            <drawfilestl file="cube.stl">
                <drawrotate {rotate} /><drawmove x="1.5" y="0.5" z="0.5" />
            </drawfilestl>
            {inner}
            <setmkfluid mk="0" />
            <fillbox x="1.1" y="0.5" z="0.5" {fill}><modefill>void</modefill>
                <point x="-1" y="-1" z="-1" /><size x="5" y="3" z="3" /></fillbox>
        </mainlist></commands>
    </geometry>"#
        );
        let path = write_def("Spheric2_Def.xml", &geometry, &dir, "Walls");
        let (c, _) = case::def::load_def(&path, None, case::def::Purpose::GenCase).unwrap();
        (c.count(BlockKind::Fluid), c.count(BlockKind::Fixed))
    };
    let box_faces = r#"<setmkbound mk="1" /><drawbox><boxfill>all</boxfill>
        <point x="1.3" y="0.3" z="0.3" /><size x="0.4" y="0.4" z="0.4" /></drawbox>"#;
    // Axis-aligned: the cube's faces hold 11^3 - 9^3 = 602 nodes and 9^3 = 729 inside; the
    // inner box's faces from 1.3 to 1.7 hold 5^3 - 3^3 = 98 and 27 inside.
    let aligned = r#"angx="0" angy="0" angz="0""#;
    assert_eq!(fluid(aligned, "", ""), (729, 602));
    assert_eq!(fluid(aligned, box_faces, ""), (729 - 125, 700));
    assert_eq!(fluid(aligned, box_faces, r#"mkbound="0""#), (729 - 98, 700));
    // Turned on three axes the cube still holds its fill, slit and all: its 1,000 cells of
    // volume less its walls, not the 50 x 30 x 30 nodes of the fill box.
    let (inside, walls) = fluid(r#"angx="30" angy="40" angz="10""#, "", "");
    assert!(
        inside > 500 && inside < 1000 && walls > 500,
        "{inside} {walls}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// A 2-D `<geometry>` of dp 0.1 on the lattice through 0, from (-0.5, -0.5) to (`xmax`, 3),
/// whose `<commands>` are `commands`.
fn lattice_01(xmax: u32, commands: &str) -> String {
    format!(
        r#"<geometry>
        <definition dp="0.1">
            <pointref x="0" y="0" z="0" />
            <pointmin x="-0.5" y="0" z="-0.5" />
            <pointmax x="{xmax}" y="0" z="3" />
        </definition>
        <commands>{commands}</commands>
    </geometry>"#
    )
}

/// Writes `dir/NAME_Def.xml` (the 2-D dam break's definition with `geometry` in place of its
/// `<geometry>`, which may add sections after it), runs GenCase on it into `dir/out/NAME`
/// and returns the case and that output base.
fn gencase_of(name: &str, geometry: &str) -> (case::Case, case::def::GenCaseFiles, PathBuf) {
    let dir = std::env::temp_dir().join(format!("sphyrna-gc-{}-{name}", std::process::id()));
    let path = write_def("DamBreak2D_Def.xml", geometry, &dir, name);
    let (c, src) = case::def::load_def(&path, None, case::def::Purpose::GenCase).unwrap();
    let base = dir.join("out").join(name);
    let files = case::def::write_gencase(&c, &src, &base).unwrap();
    (c, files, base)
}

/// The float3 array `name` of a GenCase `Name.bi4`.
fn bi4_float3(path: &std::path::Path, name: &str) -> Option<Vec<[f32; 3]>> {
    use sphyrna::output::bi4::{Array, decode_file};
    let items = decode_file(path, "JPartDataBi4").unwrap();
    let part = items[0]
        .items
        .iter()
        .find(|i| i.name.starts_with("PART_"))
        .unwrap();
    match part.get_array(name) {
        Some(Array::Float3(v)) => Some(v.clone()),
        _ => None,
    }
}

/// A 2-D tank of the test's own (dp 0.1, lattice through 0) and its geometry for mDBC
/// normals, drawn half a spacing inside it and turned inwards (`setnormalinvert`): a box
/// whose drawn faces (bottom, left, right) move out by a layer each (`layers vdp="0,1"`: the
/// top, not drawn, stays at z = 2): 61 + 65 wall particles; the fill box keeps the 19 x 9
/// nodes strictly inside it. Each wall particle's normal reaches the geometry: a floor
/// particle's (0, 0, 0.05) or (0, 0, 0.15) from the second layer, a corner's (0.05, 0, 0.05)
/// (the faces' common edge, its projections outside both); `BoundNor` in `Name.bi4` holds
/// one per boundary particle, and the log GenCase's counts.
#[test]
fn boundary_normals_from_the_geometry_for_normals() {
    let geometry = lattice_01(
        3,
        r##"
            <list name="ForNormals">
                <setactive drawpoints="0" drawshapes="1" />
                <setshapemode>actual | bound</setshapemode>
                <setmkbound mk="0" />
                <setnormalinvert invert="true" />
                <drawbox><boxfill>bottom | left | right</boxfill><point x="0.05" y="-1" z="0.05" /><size x="1.9" y="2" z="2" /></drawbox>
                <shapeout file="hdp" />
                <resetdraw />
            </list>
            <mainlist>
                <runlist name="ForNormals" />
                <setmkbound mk="0" />
                <drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="-1" z="0" /><size x="2" y="2" z="2" /><layers vdp="0,1" /></drawbox>
                <setmkfluid mk="0" />
                <fillbox x="0.5" y="0" z="0.5"><modefill>void</modefill><point x="0" y="-1" z="0" /><size x="2" y="2" z="1" /></fillbox>
            </mainlist>
"##,
    ) + r##"
    <normals>
        <distanceh value="2.0" />
        <geometryfile file="[CaseName]_hdp_Actual.vtk" />
        <svnormals value="1" />
    </normals>"##;
    let (c, files, base) = gencase_of("Normals", &geometry);
    assert_eq!(c.count(BlockKind::Fixed), 61 + 65);
    assert_eq!(c.count(BlockKind::Fluid), 19 * 9);
    let report = files.normals.expect("normals computed");
    assert_eq!(
        (report.evaluated, report.faces, report.without),
        (126, 3, 0)
    );
    let nor = bi4_float3(&base.with_extension("bi4"), "BoundNor").expect("BoundNor");
    assert_eq!(nor.len(), 126);
    let at = |x: f64, z: f64| -> [f32; 3] {
        let i = (0..126)
            .find(|&i| {
                let p = c.particles.pos[i];
                (p[0] - x).abs() < 1e-9 && (p[2] - z).abs() < 1e-9
            })
            .unwrap_or_else(|| panic!("no wall particle at ({x}, {z})"));
        nor[i]
    };
    let close = |a: [f32; 3], b: [f32; 3]| (0..3).all(|k| (a[k] - b[k]).abs() < 1e-6);
    for (x, z, want) in [
        (1.0, 0.0, [0.0, 0.0, 0.05]),
        (1.0, -0.1, [0.0, 0.0, 0.15]),
        (0.0, 1.0, [0.05, 0.0, 0.0]),
        (-0.1, 2.0, [0.15, 0.0, 0.0]),
        (2.1, 1.0, [-0.15, 0.0, 0.0]),
        (0.0, 0.0, [0.05, 0.0, 0.05]),
        (-0.1, -0.1, [0.15, 0.0, 0.15]),
    ] {
        assert!(close(at(x, z), want), "({x}, {z}): {:?}", at(x, z));
    }
    // The solver reads the case back with its normals, by id.
    let back = case::load(&base, &Overrides::default()).unwrap();
    assert_eq!(back.np(), c.np());
    let by_id = back.bound_normals.as_ref().expect("BoundNor read");
    for i in 0..126 {
        assert_eq!(by_id[back.particles.idp[i] as usize], nor[i]);
    }
    // Asked for mDBC (Boundary 2), it runs it with them; -dbc runs DBC.
    let xml = base.with_extension("xml");
    let text = std::fs::read_to_string(&xml).unwrap();
    std::fs::write(
        &xml,
        text.replacen(
            "<parameters>",
            r#"<parameters><parameter key="Boundary" value="2" />"#,
            1,
        ),
    )
    .unwrap();
    let mdbc = case::load(&base, &Overrides::default()).unwrap();
    assert!(mdbc.params.mdbc_line.is_some());
    let setup = sphyrna::backend::Setup::new(&mdbc);
    let ghost = &setup.mdbc.as_ref().expect("mDBC set up").ghost_by_id;
    assert_eq!(
        ghost[back.particles.idp[0] as usize],
        nor[0].map(|v| 2.0 * v)
    );
    let mut dbc = Overrides::default();
    dbc.params.dbc = true;
    let d = case::load(&base, &dbc).unwrap();
    assert!(sphyrna::backend::Setup::new(&d).mdbc.is_none());
    // Without normals in Name.bi4, mDBC is refused, naming <normals> and -dbc.
    let bi4 = sphyrna::output::part::case_bi4(&d, None);
    std::fs::write(base.with_extension("bi4"), bi4).unwrap();
    let e = case::load(&base, &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("Boundary=2") && e.contains("<normals>") && e.contains("-dbc"),
        "{e}"
    );
    assert!(PathBuf::from(format!("{}_Normals.vtk", base.display())).is_file());
    // A geometry file that is not there is named.
    let dir = std::env::temp_dir().join(format!("sphyrna-gc-{}-NoGeo", std::process::id()));
    let path = write_def(
        "DamBreak2D_Def.xml",
        &geometry.replace("[CaseName]_hdp_Actual.vtk", "Missing.vtk"),
        &dir,
        "NoGeo",
    );
    let (c, src) = case::def::load_def(&path, None, case::def::Purpose::GenCase).unwrap();
    let e = case::def::write_gencase(&c, &src, &dir.join("out/NoGeo"))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("<normals>") && e.contains("Missing.vtk"), "{e}");
    let e = case::def::load_def(
        &write_def(
            "DamBreak2D_Def.xml",
            &geometry.replace("<svnormals value=\"1\" />", "<method value=\"1\" />"),
            &dir,
            "BadNormals",
        ),
        None,
        case::def::Purpose::GenCase,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.contains("<method>"), "{e}");
    std::fs::remove_dir_all(base.parent().unwrap().parent().unwrap()).ok();
    std::fs::remove_dir_all(&dir).ok();
}

/// `drawextrude` in 2-D (dp 0.1, lattice through 0): the polyline (0, 1), (0, 0), (1, 0)
/// swept along y faces +x on its wall and +z on its floor; `layers vdp="0,-1"` draws it and
/// its copy a spacing behind (mitred corner at (-0.1, -0.1)): 21 + 23 nodes, a shape of 2
/// quads a layer. `exportvar` writes its variables into `Name.xml`'s `<uservars>`, which
/// the solver reads; an `<abort>` whose condition holds stops GenCase with its text; with
/// `setboxlimitmode mode="full"` a fill box keeps its sides' nodes (x 0.1..=1, z 0.1..=0.5).
#[test]
fn extrusions_exported_variables_aborts_and_full_fill_boxes() {
    let geometry = |abort: &str| {
        lattice_01(
            3,
            &format!(
                r##"
            <mainlist>
                <newvarcte wall="1" Width2="2*wall" />
                <exportvar vars="wall,width*" />
                <abort if="wall&gt;{abort}" text="the wall is too high" />
                <setshapemode>actual | bound</setshapemode>
                <setmkbound mk="0" />
                <drawextrude closed="false">
                    <point x="0" y="0" z="#wall" /><point x="0" y="0" z="0" /><point x="1" y="0" z="0" />
                    <extrude x="0" y="1" z="0" />
                    <layers vdp="0,-1" />
                </drawextrude>
                <setmkfluid mk="0" />
                <setboxlimitmode mode="full" />
                <fillbox x="0.5" y="0" z="0.3"><modefill>void</modefill><point x="0" y="-1" z="0" /><size x="1" y="2" z="0.5" /></fillbox>
                <shapeout file="" />
            </mainlist>
"##
            ),
        )
    };
    let (c, files, base) = gencase_of("Extrude", &geometry("2"));
    assert_eq!(c.count(BlockKind::Fixed), 21 + 23);
    assert_eq!(c.count(BlockKind::Fluid), 10 * 5);
    let corner = (0..c.nbound()).any(|i| {
        let p = c.particles.pos[i];
        (p[0] + 0.1).abs() < 1e-9 && (p[2] + 0.1).abs() < 1e-9
    });
    assert!(corner, "the second layer's mitred corner");
    let f = &files.shape_files[0];
    assert_eq!((f.shapes, f.points), (4, 12));
    let xml = std::fs::read_to_string(base.with_extension("xml")).unwrap();
    assert!(
        xml.contains("<uservars>\n            <varnum name=\"Width2\" value=\"2\" />\n            <varnum name=\"wall\" value=\"1\" />\n        </uservars>"),
        "{xml}"
    );
    case::load(&base, &Overrides::default()).unwrap();
    let dir = base.parent().unwrap().parent().unwrap().to_path_buf();
    let path = write_def("DamBreak2D_Def.xml", &geometry("0.5"), &dir, "Abort");
    let e = gencase_error(&path, None);
    assert!(
        e.contains("<abort") && e.contains("the wall is too high"),
        "{e}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

/// `<floatings>`: a 4 x 3 node box (dp 0.1, x 1..=1.3, z 1..=1.2) of relative weight 0.5 is
/// a floating block with GenCase's mass 0.5 rho0 12 dp^2 = 60 kg, centre (1.15, 0, 1.1) and
/// inertia about it (m = 5 a particle): I_xx = 5 sum dz^2 = 0.4, I_zz = 5 sum dx^2 = 0.75,
/// I_yy their sum. The solver refuses floating blocks by name. `<lattice bound="2">` puts
/// two particles on each boundary node, dp/4 below and above along x and z, of half the
/// mass.
#[test]
fn floating_bodies_and_two_particles_a_node() {
    let geometry = lattice_01(
        3,
        r##"
            <mainlist>
                <setmkbound mk="0" />
                <drawbox><boxfill>bottom | left | right</boxfill><point x="0" y="-1" z="0" /><size x="2" y="2" z="2" /></drawbox>
                <setmkbound mk="7" />
                <drawbox><boxfill>solid</boxfill><point x="1" y="-1" z="1" /><size x="0.3" y="2" z="0.2" /></drawbox>
                <setmkfluid mk="0" />
                <fillbox x="0.5" y="0" z="0.5"><modefill>void</modefill><point x="0" y="-1" z="0" /><size x="2" y="2" z="0.8" /></fillbox>
            </mainlist>
"##,
    ) + r##"
    <floatings><floating mkbound="7" relativeweight="0.5" /></floatings>"##;
    let (c, _, base) = gencase_of("Floating", &geometry);
    assert_eq!(c.count(BlockKind::Floating), 12);
    let xml = std::fs::read_to_string(base.with_extension("xml")).unwrap();
    for want in [
        r#"<floating mkbound="7" mk="17" begin="61" count="12">"#,
        r#"<massbody value="60" units_comment="kg" />"#,
        r#"<masspart value="10" units_comment="kg" />"#,
        r#"<center x="1.15" y="0" z="1.1" units_comment="metres (m)" />"#,
        // The products of inertia are zero to round-off, as GenCase's.
        r#"<values v11="0.4" v12="0" "#,
        r#"<values v21="0" v22="1.15" v23="0" />"#,
        r#"v32="0" v33="0.75" />"#,
    ] {
        assert!(xml.contains(want), "{want}\n{xml}");
    }
    let e = case::load(&base, &Overrides::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("floating"), "{e}");
    // Two particles a boundary node.
    let template = std::fs::read_to_string(case_path("DamBreak2D_Def.xml")).unwrap();
    let dir = base.parent().unwrap().parent().unwrap().to_path_buf();
    let two = template.replacen(
        "<constantsdef>",
        r#"<constantsdef><lattice bound="2" fluid="1" />"#,
        1,
    );
    let path = dir.join("Two_Def.xml");
    std::fs::write(&path, two).unwrap();
    let one = case::load(&case_path("DamBreak2D_Def.xml"), &Overrides::default()).unwrap();
    let (c, _) = case::def::load_def(&path, None, case::def::Purpose::GenCase).unwrap();
    assert_eq!(c.count(BlockKind::Fixed), 2 * one.count(BlockKind::Fixed));
    assert_eq!(c.count(BlockKind::Fluid), one.count(BlockKind::Fluid));
    let d = one.constants.dp / 4.0;
    let (p0, q0, q1) = (one.particles.pos[0], c.particles.pos[0], c.particles.pos[1]);
    assert!((q0[0] - (p0[0] - d)).abs() < 1e-12 && (q0[2] - (p0[2] - d)).abs() < 1e-12);
    assert!((q1[0] - (p0[0] + d)).abs() < 1e-12 && (q1[2] - (p0[2] + d)).abs() < 1e-12);
    assert_eq!(q0[1], p0[1]);
    assert!((c.constants.mass_bound - one.constants.mass_bound / 2.0).abs() < 1e-12);
    assert_eq!(c.constants.mass_fluid, one.constants.mass_fluid);
    std::fs::remove_dir_all(&dir).ok();
}

/// `drawbeach` (2-D): a square section of side 1 (dp 0.1) draws its 4 sides, 40 nodes, and
/// nothing inside, which `fillvoidpoint` fills (81 nodes). `matrixsave`/`matrixload` keep
/// and restore the translation, `runlist times` repeats a list and `setmknextbound` takes the
/// next mkbound: two rows of three 2 x 2 blocks, mkbound 2 to 7, the second row 0.5 m up.
#[test]
fn beaches_void_fills_repeated_lists_and_saved_matrices() {
    let geometry = |extra: &str| {
        lattice_01(
            5,
            &format!(
                r##"
            <list name="Block">
                <drawbox><boxfill>solid</boxfill><point x="0" y="-1" z="0" /><size x="0.1" y="2" z="0.1" /></drawbox>
                <move x="0.3" y="0" z="0" />
                <setmknextbound next="true" />{extra}
            </list>
            <list name="Row">
                <matrixsave />
                <runlist name="Block" times="3" />
                <matrixload />
                <move x="0" y="0" z="0.5" />
            </list>
            <mainlist>
                <setmkbound mk="0" />
                <drawbeach mask="1|2">
                    <point x="1" y="1" z="1" /><point x="2" y="1" z="1" /><point x="2" y="1" z="2" /><point x="1" y="1" z="2" />
                </drawbeach>
                <setmkbound mk="1" />
                <fillvoidpoint x="1.5" y="0" z="1.5" />
                <setmkfluid mk="0" />
                <drawbox><boxfill>solid</boxfill><point x="0" y="-1" z="0" /><size x="0.5" y="2" z="0.5" /></drawbox>
                <setmkbound mk="2" />
                <move x="3" y="0" z="0" />
                <runlist name="Row" times="2" />
            </mainlist>
"##
            ),
        )
    };
    let (c, _, base) = gencase_of("Beach", &geometry(""));
    let count = |mk: u32| c.blocks.iter().find(|b| b.mk == mk).map(|b| b.count);
    assert_eq!(count(10), Some(40));
    assert_eq!(count(11), Some(81));
    for mk in 12..=17 {
        assert_eq!(count(mk), Some(4), "mk {mk}");
    }
    assert_eq!(count(18), None);
    assert_eq!(c.count(BlockKind::Fluid), 36);
    let b = c.blocks.iter().find(|b| b.mk == 16).unwrap();
    let p = c.particles.pos[b.begin as usize];
    assert!(
        (p[0] - 3.3).abs() < 1e-9 && (p[2] - 0.5).abs() < 1e-9,
        "{p:?}"
    );
    let dir = base.parent().unwrap().parent().unwrap().to_path_buf();
    // Layers of a round shape are refused, not drawn as one.
    let path = write_def(
        "DamBreak2D_Def.xml",
        &lattice_01(
            3,
            r#"<mainlist><setmkbound mk="0" /><drawcylinder radius="0.3">
                <point x="1" y="-1" z="1" /><point x="1" y="1" z="1" /><layers vdp="0,1" />
            </drawcylinder></mainlist>"#,
        ),
        &dir,
        "RoundLayers",
    );
    let e = gencase_error(&path, None);
    assert!(e.contains("<layers> is not supported"), "{e}");
    std::fs::remove_dir_all(&dir).ok();
}

/// Variables set in a list take their values each time it runs, as GenCase runs the commands
/// in order: a list drawing a bar of `w` nodes from `x0`, then moving `x0` past it and adding
/// one to `w`, run three times from w = 1, draws bars of 1, 2 and 3 nodes (mkbound 0, 1, 2 at
/// x = 0, 0.3 and 0.7 m); `exportvar` exports w as it stands then (4). `redraw mkbound="1"`
/// gives bar 1 the current mk (5), and `redrawbox` under `setmkvoid` empties the nodes within
/// its box (bar 2's last node, x = 0.9 m).
#[test]
fn variables_set_in_lists_and_redraws() {
    let geometry = lattice_01(
        3,
        r##"
            <list name="Bar">
                <drawbox><boxfill>solid</boxfill><point x="#x0" y="-1" z="0" /><size x="#(w-1)*0.1" y="2" z="0" /></drawbox>
                <setvar x0="x0+w*0.1+0.2" w="w+1" />
                <setmknextbound next="true" />
            </list>
            <mainlist>
                <newvar w="1" x0="0" />
                <setmkbound mk="0" />
                <runlist name="Bar" times="3" />
                <exportvar vars="w" />
                <setmkfluid mk="0" />
                <drawbox><boxfill>solid</boxfill><point x="2" y="-1" z="1" /><size x="0" y="2" z="0" /></drawbox>
                <setmkbound mk="5" />
                <redraw mkbound="1" />
                <setmkvoid />
                <redrawbox><point x="0.85" y="-1" z="-0.1" /><size x="0.1" y="2" z="0.2" /></redrawbox>
            </mainlist>
"##,
    );
    let (c, _, base) = gencase_of("ListVars", &geometry);
    let count = |mk: u32| c.blocks.iter().find(|b| b.mk == mk).map(|b| b.count);
    assert_eq!(count(10), Some(1));
    assert_eq!(count(11), None);
    assert_eq!(count(12), Some(2));
    assert_eq!(count(15), Some(2));
    let xs = |mk: u32| -> Vec<f64> {
        let b = c.blocks.iter().find(|b| b.mk == mk).unwrap();
        (b.begin..b.begin + b.count)
            .map(|i| c.particles.pos[i as usize][0])
            .collect()
    };
    assert!((xs(15)[0] - 0.3).abs() < 1e-9 && (xs(15)[1] - 0.4).abs() < 1e-9);
    assert!((xs(12)[0] - 0.7).abs() < 1e-9 && (xs(12)[1] - 0.8).abs() < 1e-9);
    let xml = std::fs::read_to_string(base.with_extension("xml")).unwrap();
    assert!(xml.contains(r#"<varnum name="w" value="4""#), "{xml}");
    std::fs::remove_dir_all(base.parent().unwrap().parent().unwrap()).ok();
}

/// A definition saved in Latin-1 (a comment's "é" as the byte 0xE9, as some of DualSPHysics's
/// examples are) is read, and its text reaches `Name.xml` whole.
#[test]
fn a_latin1_definition_is_read_and_passed_on() {
    let dir = std::env::temp_dir().join(format!("sphyrna-latin1-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let text = std::fs::read_to_string(case_path("DamBreak2D_Def.xml")).unwrap();
    let mut bytes = text
        .replacen("<casedef>", "<casedef><!-- r\u{1}sum\u{1} -->", 1)
        .into_bytes();
    bytes
        .iter_mut()
        .filter(|b| **b == 1)
        .for_each(|b| *b = 0xE9);
    let def = dir.join("Latin_Def.xml");
    std::fs::write(&def, bytes).unwrap();
    let (c, src) = case::def::load_def(&def, Some(0.05), case::def::Purpose::GenCase).unwrap();
    case::def::write_gencase(&c, &src, &dir.join("out/Latin")).unwrap();
    let xml = std::fs::read_to_string(dir.join("out/Latin.xml")).unwrap();
    assert!(xml.contains("<!-- résumé -->"), "{}", &xml[..400]);
    assert!(xml.contains("<particles np="));
    std::fs::remove_dir_all(&dir).ok();
}

/// Free drawing (`setfrdrawmode auto="true"`, dp 0.1, lattice through 0): the 2-D extrusion
/// (0, 1), (0, 0), (1.04, 0) and its layer a spacing behind (mitred at (-0.1, -0.1)) become
/// particles on the polylines themselves, each segment in round(length / dp) equal intervals:
/// 10 + 10 + 1 and 11 + 11 + 1; a free solid box from (0.52, 0.51) of 0.3 x 0.2 is its own
/// lattice of 4 x 3 particles from that corner. Their lattice nodes stop the fill (72 nodes
/// strictly inside the fill box, less the box's 12) and give way to them. A free cylinder
/// along y of radius 0.195 with a cover on the plane is GenCase's disc: ceil(1.95) = 2 rings
/// at 0.0975 and 0.195 m of ceil(2 pi 0.975) = 7 and ceil(2 pi 1.95) = 13 particles, from +x.
/// A cylinder along x, and a sphere, in free mode are refused by name.
#[test]
fn free_drawing_places_particles_on_the_shapes() {
    let geometry = |round: &str| {
        lattice_01(
            3,
            &format!(
                r##"
            <mainlist>
                <setfrdrawmode auto="true" />
                <setmkbound mk="0" />
                <drawextrude closed="false"><extrude x="0" y="1" z="0" /><layers vdp="0,-1" />
                    <point x="0" y="0" z="1" /><point x="0" y="0" z="0" /><point x="1.04" y="0" z="0" />
                </drawextrude>
                <setmkbound mk="1" />
                <drawbox><boxfill>solid</boxfill><point x="0.52" y="-1" z="0.51" /><size x="0.3" y="2" z="0.2" /></drawbox>
                {round}
                <setfrdrawmode auto="false" />
                <setmkfluid mk="0" />
                <fillbox x="0.3" y="0" z="0.3"><modefill>void</modefill><point x="0" y="-1" z="0" /><size x="1" y="2" z="0.9" /></fillbox>
            </mainlist>
"##
            ),
        )
    };
    let (c, _, base) = gencase_of("Free", &geometry(""));
    let mk = |m: u32| {
        c.blocks
            .iter()
            .find(|b| b.mktype == m && b.kind == BlockKind::Fixed)
            .unwrap()
    };
    assert_eq!(mk(0).count, 21 + 23);
    assert_eq!(mk(1).count, 12);
    assert_eq!(c.count(BlockKind::Fluid), 72 - 12);
    let at = |p: [f64; 3]| {
        (0..c.nbound()).any(|i| {
            let q = c.particles.pos[i];
            (q[0] - p[0]).abs() < 1e-9 && (q[2] - p[2]).abs() < 1e-9
        })
    };
    assert!(
        at([1.04 * 3.0 / 10.0, 0.0, 0.0]),
        "the floor in 10 intervals"
    );
    assert!(at([-0.1, 0.0, -0.1]), "the second layer's mitred corner");
    assert!(
        at([-0.1 + 1.14 * 5.0 / 11.0, 0.0, -0.1]),
        "its floor in 11 intervals"
    );
    assert!(
        at([0.82, 0.0, 0.71]) && at([0.62, 0.0, 0.51]),
        "the box's own lattice"
    );
    assert!(
        !at([0.5, 0.0, 0.5]) && !at([0.1, 0.0, 0.0]),
        "lattice nodes given way"
    );
    std::fs::remove_dir_all(base.parent().unwrap().parent().unwrap()).ok();
    let disc = r#"<setmkbound mk="2" /><drawcylinder radius="0.195"><point x="2" y="0" z="1" /><point x="2" y="1" z="1" /></drawcylinder>"#;
    let (c, _, base) = gencase_of("FreeDisc", &geometry(disc));
    let b = c
        .blocks
        .iter()
        .find(|b| b.mktype == 2 && b.kind == BlockKind::Fixed)
        .unwrap();
    assert_eq!(b.count, 7 + 13);
    let on = |p: [f64; 3]| {
        (b.begin..b.begin + b.count).any(|i| {
            let q = c.particles.pos[i as usize];
            (q[0] - p[0]).abs() < 1e-9 && (q[2] - p[2]).abs() < 1e-9
        })
    };
    assert!(on([2.0975, 0.0, 1.0]) && on([2.195, 0.0, 1.0]) && !on([2.0, 0.0, 1.0]));
    let dir = base.parent().unwrap().parent().unwrap().to_path_buf();
    for (name, round, want) in [
        (
            "FreeAlongX",
            r#"<drawcylinder radius="0.1"><point x="2" y="0" z="1" /><point x="2.5" y="0" z="1" /></drawcylinder>"#,
            "only a cylinder along y",
        ),
        (
            "FreeSphere",
            r#"<drawsphere radius="0.1"><point x="2" y="0" z="1" /></drawsphere>"#,
            "setfrdrawmode",
        ),
    ] {
        let path = write_def("DamBreak2D_Def.xml", &geometry(round), &dir, name);
        let e = gencase_error(&path, None);
        assert!(e.contains(want), "{e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}
