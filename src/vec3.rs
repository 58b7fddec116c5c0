//! Three-vector arithmetic: of the generated geometry (shapes, faces), of the bodies' motions
//! and of the post-processing (surfaces, boxes, moments).

pub fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

pub fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

pub fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

/// The normal (q - p) x (r - p) of the triangle p, q, r: twice its area in length, turned
/// by the right-hand rule.
pub fn triangle_normal(p: [f64; 3], q: [f64; 3], r: [f64; 3]) -> [f64; 3] {
    cross(sub(q, p), sub(r, p))
}

pub fn norm(a: [f64; 3]) -> f64 {
    dot(a, a).sqrt()
}

/// Solves a x = r by Cramer's rule; None when a is singular.
pub fn solve3(a: [[f64; 3]; 3], r: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: [[f64; 3]; 3]| dot(m[0], cross(m[1], m[2]));
    let d = det(a);
    if d.abs() < 1e-9 {
        return None;
    }
    Some(std::array::from_fn(|k| {
        let mut m = a;
        for (row, rv) in m.iter_mut().zip(r) {
            row[k] = rv;
        }
        det(m) / d
    }))
}
