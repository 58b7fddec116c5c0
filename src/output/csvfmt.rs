//! Number formats of DualSPHysics's text outputs (formats.md §8): C's `%g`, `%f`, and
//! thousands separators in integer counts.

/// PartVTK's CSV numbers, as C's `%15.7E`: seven decimals, an exponent of at least two digits,
/// right-aligned in 15 characters.
pub fn fmt_e7(x: f64) -> String {
    let s = format!("{x:.7E}");
    let (m, e) = s.split_once('E').unwrap_or((&s, "0"));
    let (sign, digits) = match e.strip_prefix('-') {
        Some(d) => ('-', d),
        None => ('+', e),
    };
    format!("{:>15}", format!("{m}E{sign}{digits:0>2}"))
}

/// C `printf("%g")`: 6 significant digits, trailing zeros removed, exponent form when the
/// decimal exponent is below -4 or at least 6.
pub fn fmt_g(x: f64) -> String {
    if x == 0.0 {
        return if x.is_sign_negative() {
            "-0".into()
        } else {
            "0".into()
        };
    }
    if !x.is_finite() {
        return if x.is_nan() {
            "nan".into()
        } else if x > 0.0 {
            "inf".into()
        } else {
            "-inf".into()
        };
    }
    let e = format!("{:.5e}", x);
    let (mant, exp) = e.split_once('e').unwrap();
    let exp: i32 = exp.parse().unwrap();
    if (-4..6).contains(&exp) {
        let decimals = (5 - exp).max(0) as usize;
        trim_zeros(&format!("{:.*}", decimals, x))
    } else {
        let m = trim_zeros(mant);
        format!("{}e{}{:02}", m, if exp < 0 { '-' } else { '+' }, exp.abs())
    }
}

fn trim_zeros(s: &str) -> String {
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s.to_string()
    }
}

/// C `printf("%f")`.
pub fn fmt_f(x: f64) -> String {
    format!("{x:.6}")
}

/// Integer with `,` thousands separators (`21,001`).
pub fn thousands(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::new();
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i).is_multiple_of(3) {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn g_format_matches_c() {
        assert_eq!(fmt_g(17657.8), "17657.8");
        assert_eq!(fmt_g(0.0100156), "0.0100156");
        assert_eq!(fmt_g(2.00691), "2.00691");
        assert_eq!(fmt_g(1234567.0), "1.23457e+06");
        assert_eq!(fmt_g(0.00001234), "1.234e-05");
        assert_eq!(fmt_g(100.0), "100");
        assert_eq!(fmt_g(-0.5), "-0.5");
        assert_eq!(fmt_g(0.0001), "0.0001");
        assert_eq!(thousands(21001), "21,001");
        assert_eq!(thousands(3616794), "3,616,794");
        assert_eq!(thousands(999), "999");
    }
}
