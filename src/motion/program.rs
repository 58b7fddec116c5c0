//! Chains of prescribed movements (`<motion>`, formats.md §4.9; DualSPHysics `JMotionMov`):
//! `wait`, `mvrect`, `mvrectace`, `mvrectsinu`, `mvrectfile`/`mvfile` and `mvnull`, linked by
//! `next`, started by `<begin mov start finish>`. Rotations and orbits are rejected.

use super::Kinematics;
use super::file::MotionFile;
use crate::case::xml::{Ctx, Node, child, elements};
use crate::error::Result;
use std::f64::consts::PI;
use std::path::Path;
use std::sync::Arc;

#[derive(Debug, Clone, PartialEq)]
pub enum Movement {
    Wait,
    /// Constant velocity.
    Rect {
        vel: [f64; 3],
    },
    /// Constant acceleration from `velini`, or from the previous movement's final velocity.
    RectAce {
        ace: [f64; 3],
        velini: Option<[f64; 3]>,
    },
    /// d_i = A_i (sin(phi_i + 2 pi f_i tau) - sin phi_i); without `phase` the previous
    /// sinusoid's final phase continues.
    RectSinu {
        freq: [f64; 3],
        ampl: [f64; 3],
        phase: Option<[f64; 3]>,
    },
    /// Displacement from a file, relative to the file's first sample.
    RectFile(Arc<MotionFile>),
    /// No prescribed motion (a wave paddle drives the body).
    Null,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Step {
    pub id: u32,
    pub duration: f64,
    pub next: Option<u32>,
    pub mov: Movement,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Program {
    pub first: u32,
    pub start: f64,
    pub finish: Option<f64>,
    pub steps: Vec<Step>,
}

/// State carried from one movement to the next.
#[derive(Clone, Copy, Default)]
struct Carry {
    disp: [f64; 3],
    vel: [f64; 3],
    phase: [f64; 3],
}

/// Most movements walked to reach one instant (a guard against zero-length loops).
const MAX_SEGMENTS: usize = 10_000_000;

impl Program {
    fn step(&self, id: u32) -> Option<&Step> {
        self.steps.iter().find(|s| s.id == id)
    }

    /// Displacement and velocity at time `t` (at rest before `start` and after `finish`).
    pub fn at(&self, t: f64) -> Kinematics {
        let t_end = self.finish.map_or(t, |f| t.min(f));
        let mut c = Carry::default();
        let mut t0 = self.start;
        let mut id = Some(self.first);
        let mut n = 0;
        while let Some(s) = id.and_then(|i| self.step(i)) {
            if t_end < t0 {
                break;
            }
            let t1 = t0 + s.duration;
            let tau = (t_end.min(t1) - t0).max(0.0);
            let (k, carry) = eval(&s.mov, &c, tau);
            if t_end < t1 {
                // Inside this movement; after `finish` the body rests where it is.
                let moving = self.finish.is_none_or(|f| t < f);
                return Kinematics {
                    disp: k.disp,
                    vel: if moving { k.vel } else { [0.0; 3] },
                };
            }
            c = carry;
            t0 = t1;
            id = s.next;
            n += 1;
            if n > MAX_SEGMENTS || (s.duration <= 0.0 && s.next.is_some()) {
                break;
            }
        }
        Kinematics {
            disp: c.disp,
            vel: [0.0; 3],
        }
    }

    /// The motion files this program reads.
    pub fn files(&self) -> Vec<&MotionFile> {
        self.steps
            .iter()
            .filter_map(|s| match &s.mov {
                Movement::RectFile(f) => Some(f.as_ref()),
                _ => None,
            })
            .collect()
    }

    pub fn describe(&self) -> String {
        let kinds: Vec<String> = self
            .steps
            .iter()
            .map(|s| {
                let k = match &s.mov {
                    Movement::Wait => "wait",
                    Movement::Rect { .. } => "mvrect",
                    Movement::RectAce { .. } => "mvrectace",
                    Movement::RectSinu { .. } => "mvrectsinu",
                    Movement::RectFile(_) => "mvfile",
                    Movement::Null => "mvnull",
                };
                format!("{}:{k} {} s", s.id, s.duration)
            })
            .collect();
        format!("motion from t={} s: {}", self.start, kinds.join(" -> "))
    }
}

/// One movement `tau` seconds after its start from state `c`: the kinematics at `tau` and
/// the state handed to the next movement.
fn eval(m: &Movement, c: &Carry, tau: f64) -> (Kinematics, Carry) {
    let mut k = Kinematics {
        disp: c.disp,
        vel: [0.0; 3],
    };
    let mut next = *c;
    match m {
        Movement::Wait | Movement::Null => {}
        Movement::Rect { vel } => {
            k.vel = *vel;
            for a in 0..3 {
                k.disp[a] += vel[a] * tau;
            }
        }
        Movement::RectAce { ace, velini } => {
            let v0 = velini.unwrap_or(c.vel);
            for a in 0..3 {
                k.disp[a] += v0[a] * tau + 0.5 * ace[a] * tau * tau;
                k.vel[a] = v0[a] + ace[a] * tau;
            }
        }
        Movement::RectSinu { freq, ampl, phase } => {
            let ph = phase.unwrap_or(c.phase);
            for a in 0..3 {
                let w = 2.0 * PI * freq[a];
                k.disp[a] += ampl[a] * ((ph[a] + w * tau).sin() - ph[a].sin());
                k.vel[a] = ampl[a] * w * (ph[a] + w * tau).cos();
                next.phase[a] = ph[a] + w * tau;
            }
        }
        Movement::RectFile(f) => {
            let (p0, _) = f.sample(f.times[0]);
            let (p, v) = f.sample(f.times[0] + tau);
            k.vel = v;
            for a in 0..3 {
                k.disp[a] += p[a] - p0[a];
            }
        }
    }
    next.disp = k.disp;
    next.vel = k.vel;
    (k, next)
}

/// One `<objreal>` of a `<motion>` section: its `ref` (the mkbound in a `_Def.xml`, the object
/// number in GenCase's `Case.xml`), its program and its inner XML (written back by GenCase).
pub struct MotionObject {
    pub reference: u32,
    pub program: Program,
    pub xml: String,
}

/// Reads the `<objreal>` elements of a `<motion>` section. File names are relative to `dir`.
pub fn read_motion(ctx: &Ctx, motion: Node, dir: &Path) -> Result<Vec<MotionObject>> {
    let mut out = Vec::new();
    for o in elements(motion) {
        match o.tag_name().name() {
            "objreal" => {}
            "obj" => {
                return Err(ctx.err(
                    o,
                    "nested motion objects (<obj>) are not supported; use <objreal ref=\"MKBOUND\">",
                ));
            }
            _ => continue,
        }
        let r = ctx.num(o, "ref")? as u32;
        let begin = child(o, "begin").ok_or_else(|| ctx.err(o, "missing <begin mov= start=>"))?;
        let first = ctx.num(begin, "mov")? as u32;
        let start = ctx.num_or(begin, "start", 0.0)?;
        let finish = ctx.num_opt(begin, "finish")?;
        let mut steps = Vec::new();
        for m in elements(o) {
            let tag = m.tag_name().name();
            if tag == "begin" {
                continue;
            }
            let radians = match m.attribute("anglesunits").map(str::trim) {
                None | Some("degrees") => false,
                Some("radians") => true,
                Some(u) => return Err(ctx.err(m, format!("unknown anglesunits '{u}'"))),
            };
            let vec3 = |name: &str| -> Result<Option<[f64; 3]>> {
                child(m, name).map(|n| ctx.xyz(n)).transpose()
            };
            let need = |name: &str| -> Result<[f64; 3]> {
                vec3(name)?.ok_or_else(|| ctx.err(m, format!("<{tag}> needs <{name}>")))
            };
            let mov = match tag {
                "wait" => Movement::Wait,
                "mvnull" => Movement::Null,
                "mvrect" => Movement::Rect { vel: need("vel")? },
                "mvrectace" => Movement::RectAce {
                    ace: need("ace")?,
                    velini: vec3("velini")?,
                },
                "mvrectsinu" => Movement::RectSinu {
                    freq: need("freq")?,
                    ampl: need("ampl")?,
                    phase: vec3("phase")?.map(|p| if radians { p } else { p.map(f64::to_radians) }),
                },
                "mvrectfile" | "mvfile" => {
                    let f = child(m, "file")
                        .ok_or_else(|| ctx.err(m, format!("<{tag}> needs <file name=...>")))?;
                    let name = ctx
                        .attr_str(f, "name")
                        .ok_or_else(|| ctx.err(f, "<file> needs name="))?;
                    let col = |a: &str| -> Result<Option<usize>> {
                        Ok(ctx.num_opt(f, a)?.filter(|&v| v >= 0.0).map(|v| v as usize))
                    };
                    let ft = col("fieldtime")?.unwrap_or(0);
                    let path = dir.join(name.trim());
                    let mf = MotionFile::read(
                        name.trim(),
                        &path,
                        ft,
                        [col("fieldx")?, col("fieldy")?, col("fieldz")?],
                    )
                    .map_err(|e| ctx.err(f, format!("motion file: {e}")))?;
                    Movement::RectFile(Arc::new(mf))
                }
                t if t.starts_with("mv") => {
                    return Err(ctx.err(
                        m,
                        format!("movement <{t}> is not supported (sphyrna moves bodies by wait, mvrect, mvrectace, mvrectsinu, mvfile/mvrectfile and mvnull)"),
                    ));
                }
                _ => continue,
            };
            // A null movement without duration lasts for ever (a paddle drives the body).
            let duration = match (&mov, ctx.num_opt(m, "duration")?) {
                (_, Some(d)) => d,
                (Movement::Null, None) => f64::INFINITY,
                (_, None) => return Err(ctx.err(m, "missing attribute 'duration'")),
            };
            if duration < 0.0 {
                return Err(ctx.err(
                    m,
                    "instantaneous (negative duration) movements are not supported",
                ));
            }
            steps.push(Step {
                id: ctx.num(m, "id")? as u32,
                duration,
                next: ctx.num_opt(m, "next")?.map(|v| v as u32),
                mov,
            });
        }
        let p = Program {
            first,
            start,
            finish,
            steps,
        };
        if p.step(first).is_none() {
            return Err(ctx.err(begin, format!("<begin mov=\"{first}\"> names no movement")));
        }
        for s in &p.steps {
            if let Some(n) = s.next
                && p.step(n).is_none()
            {
                return Err(ctx.err(
                    o,
                    format!("movement {} has next=\"{n}\", which does not exist", s.id),
                ));
            }
        }
        out.push(MotionObject {
            reference: r,
            program: p,
            xml: crate::case::special::inner_xml(ctx.doc.input_text(), o),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn prog(steps: Vec<Step>) -> Program {
        Program {
            first: 1,
            start: 0.5,
            finish: None,
            steps,
        }
    }

    #[test]
    fn chained_rect_wait_ace() {
        let p = prog(vec![
            Step {
                id: 1,
                duration: 1.0,
                next: Some(2),
                mov: Movement::Rect {
                    vel: [2.0, 0.0, 0.0],
                },
            },
            Step {
                id: 2,
                duration: 0.5,
                next: Some(3),
                mov: Movement::Wait,
            },
            Step {
                id: 3,
                duration: 1.0,
                next: None,
                mov: Movement::RectAce {
                    ace: [0.0, 0.0, 4.0],
                    velini: None,
                },
            },
        ]);
        assert_eq!(p.at(0.2).disp, [0.0; 3]);
        let k = p.at(1.0);
        assert!((k.disp[0] - 1.0).abs() < 1e-15 && k.vel[0] == 2.0);
        let k = p.at(1.75);
        assert!((k.disp[0] - 2.0).abs() < 1e-15 && k.vel == [0.0; 3]);
        // The wait leaves velocity 0: the accelerated movement starts from rest.
        let k = p.at(2.5);
        assert!((k.disp[2] - 0.5 * 4.0 * 0.5 * 0.5).abs() < 1e-12);
        assert!((k.vel[2] - 2.0).abs() < 1e-12);
        // After the chain ends the body rests at the last position.
        let k = p.at(10.0);
        assert!((k.disp[2] - 2.0).abs() < 1e-12 && k.vel == [0.0; 3]);
    }

    #[test]
    fn sinusoid_continues_phase_and_is_continuous() {
        let w = 0.5;
        let p = prog(vec![
            Step {
                id: 1,
                duration: 1.0,
                next: Some(2),
                mov: Movement::RectSinu {
                    freq: [w, 0.0, 0.0],
                    ampl: [0.25, 0.0, 0.0],
                    phase: Some([0.3, 0.0, 0.0]),
                },
            },
            Step {
                id: 2,
                duration: 2.0,
                next: Some(1),
                mov: Movement::RectSinu {
                    freq: [0.75, 0.0, 0.0],
                    ampl: [0.25, 0.0, 0.0],
                    phase: None,
                },
            },
        ]);
        for t in [1.5, 3.5, 4.5, 6.5] {
            let a = p.at(t - 1e-9).disp[0];
            let b = p.at(t + 1e-9).disp[0];
            assert!((a - b).abs() < 1e-8, "jump at {t}: {a} {b}");
        }
        // Velocity is the derivative of the displacement.
        for t in [0.9, 2.2, 5.1] {
            let d = (p.at(t + 1e-6).disp[0] - p.at(t - 1e-6).disp[0]) / 2e-6;
            assert!((d - p.at(t).vel[0]).abs() < 1e-6);
        }
    }
}
