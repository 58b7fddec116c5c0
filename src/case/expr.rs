//! `#` expressions of the case XML (formats.md §4.2): arithmetic over user variables,
//! `+ - * / ^`, parentheses, and the usual functions (`sqrt`, `sin`, `cos`, `tan`, `abs`,
//! `exp`, `log`, `pow`, `min`, `max`, `floor`, `ceil`, `round`), with `PI` predefined.

use std::collections::HashMap;

/// The variables, by name (case-insensitive; the spelling of their first definition kept).
#[derive(Debug, Clone, Default)]
pub struct Vars(HashMap<String, (String, f64)>);

impl Vars {
    pub fn set(&mut self, name: &str, v: f64) {
        let e = self
            .0
            .entry(name.to_ascii_lowercase())
            .or_insert_with(|| (name.to_string(), v));
        e.1 = v;
    }
    pub fn get(&self, name: &str) -> Option<f64> {
        let k = name.to_ascii_lowercase();
        if k == "pi" {
            return Some(std::f64::consts::PI);
        }
        self.0.get(&k).map(|e| e.1)
    }
    /// The variables whose name matches `pattern` (`*` any run of characters, letters of
    /// either case), as (name as defined, value); sphyrna's own (`__...`) are not matched.
    pub fn matching(&self, pattern: &str) -> Vec<(String, f64)> {
        let p = pattern.trim().to_ascii_lowercase();
        self.0
            .iter()
            .filter(|(k, _)| !k.starts_with("__") && glob(p.as_bytes(), k.as_bytes()))
            .map(|(_, (n, v))| (n.clone(), *v))
            .collect()
    }
}

/// Whether `s` matches `p`, whose `*` stands for any run of characters.
fn glob(p: &[u8], s: &[u8]) -> bool {
    match p.split_first() {
        None => s.is_empty(),
        Some((b'*', rest)) => (0..=s.len()).any(|i| glob(rest, &s[i..])),
        Some((c, rest)) => s.first() == Some(c) && glob(rest, &s[1..]),
    }
}

/// Evaluates an expression; the error names the fault.
pub fn eval(src: &str, vars: &Vars) -> Result<f64, String> {
    let mut p = Parser {
        s: src.as_bytes(),
        i: 0,
        vars,
        depth: 0,
    };
    let v = p.expr()?;
    p.ws();
    if p.i != p.s.len() {
        return Err(format!("unexpected '{}' in expression", &src[p.i..]));
    }
    Ok(v)
}

/// Evaluates a condition: an expression, or two compared by `<`, `<=`, `>`, `>=`, `==` or
/// `!=` (GenCase's `<abort if="...">`); an expression alone is true when not zero.
pub fn eval_condition(src: &str, vars: &Vars) -> Result<bool, String> {
    const OPS: [&str; 6] = ["<=", ">=", "==", "!=", "<", ">"];
    let found = OPS
        .iter()
        .filter_map(|op| src.find(op).map(|at| (at, *op)))
        .min_by_key(|(at, op)| (*at, std::cmp::Reverse(op.len())));
    let Some((at, op)) = found else {
        return Ok(eval(src, vars)? != 0.0);
    };
    let (a, b) = (eval(&src[..at], vars)?, eval(&src[at + op.len()..], vars)?);
    Ok(match op {
        "<=" => a <= b,
        ">=" => a >= b,
        "==" => a == b,
        "!=" => a != b,
        "<" => a < b,
        _ => a > b,
    })
}

struct Parser<'a> {
    s: &'a [u8],
    i: usize,
    vars: &'a Vars,
    /// How deep the parse has nested (parentheses, signs, powers), bounded by `MAX_DEPTH`.
    depth: usize,
}

/// The deepest an expression may nest: no case needs more, and the parser's recursion stays
/// far from the stack's end.
const MAX_DEPTH: usize = 200;

impl Parser<'_> {
    fn ws(&mut self) {
        while self.i < self.s.len() && self.s[self.i].is_ascii_whitespace() {
            self.i += 1;
        }
    }
    fn peek(&mut self) -> Option<u8> {
        self.ws();
        self.s.get(self.i).copied()
    }
    fn expr(&mut self) -> Result<f64, String> {
        let mut v = self.term()?;
        while let Some(c) = self.peek() {
            match c {
                b'+' => {
                    self.i += 1;
                    v += self.term()?
                }
                b'-' => {
                    self.i += 1;
                    v -= self.term()?
                }
                _ => break,
            }
        }
        Ok(v)
    }
    fn term(&mut self) -> Result<f64, String> {
        let mut v = self.power()?;
        while let Some(c) = self.peek() {
            match c {
                b'*' => {
                    self.i += 1;
                    v *= self.power()?
                }
                b'/' => {
                    self.i += 1;
                    v /= self.power()?
                }
                _ => break,
            }
        }
        Ok(v)
    }
    fn power(&mut self) -> Result<f64, String> {
        let b = self.unary()?;
        if self.peek() == Some(b'^') {
            self.i += 1;
            self.deeper()?;
            let e = self.power();
            self.depth -= 1;
            return Ok(b.powf(e?));
        }
        Ok(b)
    }
    /// Enters one level of nesting, or fails past `MAX_DEPTH`.
    fn deeper(&mut self) -> Result<(), String> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(format!("expression nested more than {MAX_DEPTH} deep"));
        }
        Ok(())
    }
    fn unary(&mut self) -> Result<f64, String> {
        self.deeper()?;
        let v = self.unary_inner();
        self.depth -= 1;
        v
    }
    fn unary_inner(&mut self) -> Result<f64, String> {
        match self.peek() {
            Some(b'-') => {
                self.i += 1;
                Ok(-self.unary()?)
            }
            Some(b'+') => {
                self.i += 1;
                self.unary()
            }
            _ => self.atom(),
        }
    }
    fn atom(&mut self) -> Result<f64, String> {
        match self.peek() {
            None => Err("expression ends too early".into()),
            Some(b'(') => {
                self.i += 1;
                self.deeper()?;
                let v = self.expr()?;
                self.depth -= 1;
                if self.peek() != Some(b')') {
                    return Err("missing ')'".into());
                }
                self.i += 1;
                Ok(v)
            }
            Some(c) if c.is_ascii_digit() || c == b'.' => {
                let st = self.i;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_digit() || self.s[self.i] == b'.')
                {
                    self.i += 1;
                }
                if self.i < self.s.len() && (self.s[self.i] | 0x20) == b'e' {
                    let save = self.i;
                    self.i += 1;
                    if self.i < self.s.len() && (self.s[self.i] == b'+' || self.s[self.i] == b'-') {
                        self.i += 1;
                    }
                    let ds = self.i;
                    while self.i < self.s.len() && self.s[self.i].is_ascii_digit() {
                        self.i += 1;
                    }
                    if ds == self.i {
                        self.i = save;
                    }
                }
                let t = std::str::from_utf8(&self.s[st..self.i]).unwrap();
                t.parse::<f64>().map_err(|_| format!("bad number '{t}'"))
            }
            Some(c) if c.is_ascii_alphabetic() || c == b'_' => {
                let st = self.i;
                while self.i < self.s.len()
                    && (self.s[self.i].is_ascii_alphanumeric() || self.s[self.i] == b'_')
                {
                    self.i += 1;
                }
                let name = std::str::from_utf8(&self.s[st..self.i])
                    .unwrap()
                    .to_string();
                if self.peek() == Some(b'(') {
                    self.i += 1;
                    let mut args = vec![self.expr()?];
                    while self.peek() == Some(b',') {
                        self.i += 1;
                        args.push(self.expr()?);
                    }
                    if self.peek() != Some(b')') {
                        return Err(format!("missing ')' after arguments of {name}"));
                    }
                    self.i += 1;
                    return call(&name, &args, self.vars);
                }
                self.vars
                    .get(&name)
                    .ok_or_else(|| format!("unknown variable '{name}'"))
            }
            Some(c) => Err(format!("unexpected character '{}'", c as char)),
        }
    }
}

/// The variable holding the lattice's reference coordinate along `axis` (x, y, z), which
/// `roundposx()` and its twins round to; a name no case attribute can define (attributes
/// starting with `_` are comments).
pub fn lattice_ref_var(axis: &str) -> String {
    format!("__lattice_ref_{axis}")
}

fn call(name: &str, a: &[f64], vars: &Vars) -> Result<f64, String> {
    let one = |f: fn(f64) -> f64| {
        if a.len() == 1 {
            Ok(f(a[0]))
        } else {
            Err(format!("{name}() takes one argument"))
        }
    };
    match name.to_ascii_lowercase().as_str() {
        "sqrt" => one(f64::sqrt),
        "sin" => one(f64::sin),
        "cos" => one(f64::cos),
        "tan" => one(f64::tan),
        "abs" => one(f64::abs),
        "exp" => one(f64::exp),
        "log" => one(f64::ln),
        "floor" => one(f64::floor),
        "ceil" => one(f64::ceil),
        "round" => one(f64::round),
        "pow" if a.len() == 2 => Ok(a[0].powf(a[1])),
        // GenCase's roundposx(v): the coordinate of the lattice node nearest v along x
        // (half-way up).
        n @ ("roundposx" | "roundposy" | "roundposz") => {
            let axis = &n[8..];
            let (Some(dp), Some(r)) = (vars.get("Dp"), vars.get(&lattice_ref_var(axis))) else {
                return Err(format!("{name}() needs the case's dp and lattice"));
            };
            let v = one(|x| x)?;
            Ok(r + ((v - r) / dp + 0.5 + 1e-4).floor() * dp)
        }
        "min" if !a.is_empty() => Ok(a.iter().copied().fold(f64::INFINITY, f64::min)),
        "max" if !a.is_empty() => Ok(a.iter().copied().fold(f64::NEG_INFINITY, f64::max)),
        _ => Err(format!("unknown function '{name}'")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    #[test]
    fn expressions() {
        let mut v = Vars::default();
        v.set("Dp", 0.01);
        assert!((eval("Dp*4", &v).unwrap() - 0.04).abs() < 1e-15);
        assert_eq!(eval("2^2+(3-1)*2-8", &v).unwrap(), 0.0);
        assert_eq!(eval("-3+1", &v).unwrap(), -2.0);
        assert_eq!(eval("max(1,2,3)+sqrt(4)", &v).unwrap(), 5.0);
        assert!((eval("1.5e-3*2", &v).unwrap() - 3e-3).abs() < 1e-18);
        assert!(eval("foo+1", &v).is_err());
        assert!(eval("(1+2", &v).is_err());
        // Nodes at -0.005 + 0.01 i: 0.398 goes to 0.395, 0.4 (half-way) up to 0.405.
        v.set(&lattice_ref_var("x"), -0.005);
        assert!((eval("roundposx(0.398)", &v).unwrap() - 0.395).abs() < 1e-12);
        assert!((eval("roundposx(0.4)", &v).unwrap() - 0.405).abs() < 1e-12);
        assert!(eval("roundposz(0.4)", &v).is_err());
    }
}
