//! Seeded mutation of inputs (a shipped definition, a GenCase output's `Name.xml` and
//! `Name.bi4`): every mutant either runs or is refused with a message, a non-zero status and
//! no panic, abort or hang (each under a time limit). `FUZZ_SHOW=1` prints each mutant's
//! status and first line of message.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// xorshift64*: the test's own seeded generator.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n as u64) as usize
    }
}

/// Runs sphyrna with `args`, killed past `limit`: (exit status, stderr), the status None
/// when a signal ended it.
fn sphyrna_limited(args: &[&str], limit: Duration) -> (Option<i32>, String) {
    let mut child = Command::new(env!("CARGO_BIN_EXE_sphyrna"))
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start sphyrna");
    let t = Instant::now();
    loop {
        if let Some(st) = child.try_wait().expect("wait") {
            let mut err = String::new();
            use std::io::Read;
            child.stderr.take().unwrap().read_to_string(&mut err).ok();
            return (st.code(), err);
        }
        if t.elapsed() > limit {
            child.kill().ok();
            panic!("sphyrna {args:?} ran past {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn check(what: &str, code: Option<i32>, err: &str) {
    if std::env::var("FUZZ_SHOW").is_ok() {
        eprintln!("{what}: {code:?} {}", err.lines().next().unwrap_or(""));
    }
    assert!(!err.contains("panicked"), "{what}: panicked: {err}");
    let code = code.unwrap_or_else(|| panic!("{what}: ended by a signal (abort?): {err}"));
    if code != 0 {
        assert!(
            err.trim().len() > 10,
            "{what}: status {code} and no message"
        );
    }
}

/// A value for an attribute: the kinds of number a user or a broken file gives.
fn wild_value(r: &mut Rng) -> &'static str {
    const V: [&str; 16] = [
        "0", "-1", "1e30", "-1e30", "1e-30", "nan", "inf", "", "abc", "#1/0", "#log(0)", "2.5",
        "-0.5", "1e308", "#(((1)", "3",
    ];
    V[r.below(V.len())]
}

/// `text` with one attribute value replaced, one element deleted or one line repeated.
fn mutate(text: &str, r: &mut Rng) -> String {
    match r.below(3) {
        0 => {
            // An attribute value: the i-th `="..."`.
            let quotes: Vec<usize> = text.match_indices("=\"").map(|(i, _)| i + 2).collect();
            let Some(&start) = quotes.get(r.below(quotes.len().max(1))) else {
                return text.to_string();
            };
            let end = start + text[start..].find('"').unwrap_or(0);
            format!("{}{}{}", &text[..start], wild_value(r), &text[end..])
        }
        1 => {
            // A line deleted.
            let lines: Vec<&str> = text.lines().collect();
            let k = r.below(lines.len());
            lines
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, l)| *l)
                .collect::<Vec<_>>()
                .join("\n")
        }
        _ => {
            // A line repeated.
            let lines: Vec<&str> = text.lines().collect();
            let k = r.below(lines.len());
            let mut out: Vec<&str> = lines.clone();
            out.insert(k, lines[k]);
            out.join("\n")
        }
    }
}

fn tmp(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("sphyrna-fuzz-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn case(name: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("cases")
        .join(name)
}

/// 300 mutants of the 2-D dam break's definition, each through GenCase, and every fifth run
/// for 5 ms of physical time at dp 0.05.
#[test]
fn mutated_definitions_run_or_are_refused() {
    let d = tmp("def");
    let base = std::fs::read_to_string(case("DamBreak2D_Def.xml")).unwrap();
    let mut r = Rng(0x5EED_0001);
    for k in 0..300 {
        let text = mutate(&mutate(&base, &mut r), &mut r);
        let def = d.join(format!("M{k}_Def.xml"));
        std::fs::write(&def, &text).unwrap();
        let out = d.join(format!("out{k}/M{k}"));
        let (code, err) = sphyrna_limited(
            &[
                "gencase",
                def.to_str().unwrap(),
                out.to_str().unwrap(),
                "--dp",
                "0.05",
            ],
            Duration::from_secs(20),
        );
        check(&format!("gencase of mutant {k}"), code, &err);
        if k % 5 == 0 {
            let (code, err) = sphyrna_limited(
                &[
                    "run",
                    def.to_str().unwrap(),
                    d.join(format!("run{k}")).to_str().unwrap(),
                    "--dp",
                    "0.05",
                    "--tmax",
                    "0.005",
                    "-q",
                ],
                Duration::from_secs(60),
            );
            check(&format!("run of mutant {k}"), code, &err);
        }
    }
    std::fs::remove_dir_all(&d).ok();
}

/// 200 mutants of a GenCase output: its `Name.xml` as above, or 1 to 8 bytes of its
/// `Name.bi4` changed, each run for 5 ms of physical time.
#[test]
fn mutated_gencase_outputs_run_or_are_refused() {
    let d = tmp("out");
    let base = d.join("gc/DamBreak2D");
    let (code, err) = sphyrna_limited(
        &[
            "gencase",
            case("DamBreak2D_Def.xml").to_str().unwrap(),
            base.to_str().unwrap(),
            "--dp",
            "0.05",
        ],
        Duration::from_secs(30),
    );
    assert_eq!(code, Some(0), "{err}");
    let xml = std::fs::read_to_string(base.with_extension("xml")).unwrap();
    let bi4 = std::fs::read(base.with_extension("bi4")).unwrap();
    let mut r = Rng(0x5EED_0002);
    for k in 0..200 {
        let dir = d.join(format!("m{k}"));
        std::fs::create_dir_all(&dir).unwrap();
        let m = dir.join("DamBreak2D");
        if k % 2 == 0 {
            std::fs::write(m.with_extension("xml"), mutate(&xml, &mut r)).unwrap();
            std::fs::write(m.with_extension("bi4"), &bi4).unwrap();
        } else {
            let mut b = bi4.clone();
            for _ in 0..1 + r.below(8) {
                let i = r.below(b.len());
                b[i] = r.next() as u8;
            }
            std::fs::write(m.with_extension("xml"), &xml).unwrap();
            std::fs::write(m.with_extension("bi4"), b).unwrap();
        }
        let (code, err) = sphyrna_limited(
            &[
                "run",
                m.to_str().unwrap(),
                dir.join("out").to_str().unwrap(),
                "--tmax",
                "0.005",
                "-q",
            ],
            Duration::from_secs(60),
        );
        check(&format!("run of output mutant {k}"), code, &err);
    }
    std::fs::remove_dir_all(&d).ok();
}
