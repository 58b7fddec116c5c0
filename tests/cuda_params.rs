//! The Rust mirror of the kernels' parameter block matches `cuda/sph_params.h`.

use sphyrna::backend::cuda::params::{FIELDS, MP_FIELDS, PHASE_FIELDS, SphParams, bits_for};
use sphyrna::physics::multiphase::{MpConsts, PhaseConsts};

/// Field names of `typedef struct NAME { ... } NAME;` in the header, in order.
fn header_fields(name: &str) -> Vec<String> {
    let h =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/cuda/sph_params.h")).unwrap();
    let body = &h[h.find(&format!("typedef struct {name}")).unwrap()..];
    let body = &body[body.find('{').unwrap() + 1..body.find(&format!("}} {name};")).unwrap()];
    let mut names = Vec::new();
    for line in body.lines() {
        let code = line.split("/*").next().unwrap().trim();
        if code.is_empty() {
            continue;
        }
        let decl = code.trim_end_matches(';');
        let mut words = decl.split_whitespace();
        words.next(); // type
        if decl.starts_with("unsigned") {
            words.next();
        }
        let rest: String = words.collect::<Vec<_>>().join(" ");
        for n in rest.split(',') {
            names.push(n.trim().split('[').next().unwrap().to_string());
        }
    }
    names
}

#[test]
fn params_match_the_c_header() {
    assert_eq!(
        header_fields("SphParams"),
        FIELDS,
        "cuda/sph_params.h and src/backend/cuda/params.rs differ"
    );
    // 9 doubles, 3 + 14 + 3 + 2 floats, 3 + 5 + 3 + 6 ints and the floats edge_x and skin:
    // 236 bytes, padded to 240, a multiple of the doubles' alignment, in C as in Rust.
    assert_eq!(std::mem::size_of::<SphParams>(), 240);
    assert_eq!(std::mem::align_of::<SphParams>(), 8);
}

#[test]
fn two_phase_params_match_the_c_header() {
    assert_eq!(header_fields("MpParams"), MP_FIELDS);
    assert_eq!(header_fields("PhaseConsts"), PHASE_FIELDS);
    // 16 floats per phase; 4 phases and 10 scalars of 4 bytes.
    assert_eq!(std::mem::size_of::<PhaseConsts>(), 64);
    assert_eq!(std::mem::size_of::<MpConsts>(), 4 * 64 + 40);
}

#[test]
fn cell_code_bits() {
    assert_eq!(bits_for(1), 1);
    assert_eq!(bits_for(2), 1);
    assert_eq!(bits_for(3), 2);
    assert_eq!(bits_for(1024), 10);
    assert_eq!(bits_for(1025), 11);
}

#[test]
fn flume_params_match_the_c_header() {
    use sphyrna::backend::cuda::params::{BODY_FIELDS, BodySteps, DAMPING_FIELDS, DampingZones};
    assert_eq!(header_fields("BodySteps"), BODY_FIELDS);
    assert_eq!(header_fields("DampingZones"), DAMPING_FIELDS);
    // 8 bodies: 24 doubles of displacement, 24 floats of velocity, 16 ids, 2 ints.
    assert_eq!(
        std::mem::size_of::<BodySteps>(),
        8 * 24 + 8 * 12 + 8 * 8 + 8
    );
    // 4 zones: 12 doubles each (limitmin, normal, factor, length, overlimit, redumax), 2 ints.
    assert_eq!(std::mem::size_of::<DampingZones>(), 4 * 12 * 8 + 8);
}
