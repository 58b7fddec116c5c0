//! Regular-wave piston paddle (`<wavepaddles><piston>`, formats.md §5.1; numerics.md A15):
//! first order by the Biesel transfer function, second order by Madsen (1971), with a
//! ramp-up over `ramp` periods, and the `<savemotion>` CSV of the paddle law with the
//! theoretical elevation and velocity at a point.

use super::Kinematics;
use crate::error::Result;
use crate::output::bi4::write_atomic;
use crate::physics::waves::{
    biesel_height_per_stroke, dispersion_wavenumber, madsen_second_order_amplitude, madsen_valid,
};
use std::f64::consts::PI;
use std::path::Path;

/// `<savemotion periods= periodsteps= xpos= zpos=>`: xpos from the paddle's rest position
/// along the stroke direction, zpos from the still-water level (negative below).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SaveMotion {
    pub periods: f64,
    pub periodsteps: u32,
    pub xpos: f64,
    pub zpos: f64,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Piston {
    pub mkbound: u32,
    pub start: f64,
    /// 0: until the end of the run.
    pub duration: f64,
    pub depth: f64,
    /// Unit stroke direction.
    pub dir: [f64; 3],
    pub order: u32,
    pub height: f64,
    pub period: f64,
    pub gain: f64,
    /// Initial phase delta [rad] (`phase` is given in units of pi).
    pub phase: f64,
    /// Ramp-up length in periods (0: none).
    pub ramp: f64,
    pub gravity: f64,
    pub save: Option<SaveMotion>,
}

/// Ramp factor of DualSPHysics's paddle at t/T_ramp = 0, 0.1, 0.25, 0.4, 0.75, 0.9, 1
/// (numerics.md A15; the law itself is not public). Between the samples sphyrna uses the
/// monotone cubic (Fritsch & Carlson 1980, SIAM J. Numer. Anal. 17:238-246) through them, with
/// zero slope at both ends, so the ramp and the paddle velocity are smooth.
const RAMP_X: [f64; 7] = [0.0, 0.1, 0.25, 0.4, 0.75, 0.9, 1.0];
const RAMP_Y: [f64; 7] = [0.0, 0.052, 0.262, 0.525, 0.949, 0.996, 1.0];

/// Ramp factor and its derivative with respect to x = t / T_ramp.
pub fn paddle_ramp(x: f64) -> (f64, f64) {
    if x <= 0.0 {
        return (0.0, 0.0);
    }
    if x >= 1.0 {
        return (1.0, 0.0);
    }
    const N: usize = RAMP_X.len();
    let sec: [f64; N - 1] =
        std::array::from_fn(|i| (RAMP_Y[i + 1] - RAMP_Y[i]) / (RAMP_X[i + 1] - RAMP_X[i]));
    let mut m = [0.0; N];
    for i in 1..N - 1 {
        // Weighted harmonic mean of the secants (Fritsch-Butland form): monotone.
        let (h0, h1) = (RAMP_X[i] - RAMP_X[i - 1], RAMP_X[i + 1] - RAMP_X[i]);
        let (d0, d1) = (sec[i - 1], sec[i]);
        m[i] = if d0 * d1 <= 0.0 {
            0.0
        } else {
            let w1 = 2.0 * h1 + h0;
            let w2 = h1 + 2.0 * h0;
            (w1 + w2) / (w1 / d0 + w2 / d1)
        };
    }
    let i = RAMP_X.partition_point(|&v| v <= x) - 1;
    let h = RAMP_X[i + 1] - RAMP_X[i];
    let s = (x - RAMP_X[i]) / h;
    let (h00, h10, h01, h11) = (
        2.0 * s.powi(3) - 3.0 * s * s + 1.0,
        s.powi(3) - 2.0 * s * s + s,
        -2.0 * s.powi(3) + 3.0 * s * s,
        s.powi(3) - s * s,
    );
    let y = h00 * RAMP_Y[i] + h10 * h * m[i] + h01 * RAMP_Y[i + 1] + h11 * h * m[i + 1];
    let (d00, d10, d01, d11) = (
        6.0 * s * s - 6.0 * s,
        3.0 * s * s - 4.0 * s + 1.0,
        -6.0 * s * s + 6.0 * s,
        3.0 * s * s - 2.0 * s,
    );
    let dy = (d00 * RAMP_Y[i] + d01 * RAMP_Y[i + 1]) / h + d10 * m[i] + d11 * m[i + 1];
    (y, dy)
}

impl Piston {
    pub fn omega(&self) -> f64 {
        2.0 * PI / self.period
    }
    pub fn wavenumber(&self) -> f64 {
        dispersion_wavenumber(self.period, self.depth, self.gravity)
    }
    /// Stroke S0 = gain H / m1 (Biesel).
    pub fn stroke(&self) -> f64 {
        self.gain * self.height / biesel_height_per_stroke(self.wavenumber() * self.depth)
    }
    /// Amplitude of the second-order term (0 for first order); `gainstroke` scales the
    /// generated wave height, so this term, quadratic in H, takes gain^2.
    pub fn second_order_amplitude(&self) -> f64 {
        if self.order >= 2 {
            self.gain
                * self.gain
                * madsen_second_order_amplitude(self.height, self.period, self.depth, self.gravity)
        } else {
            0.0
        }
    }

    /// Stroke-direction displacement and velocity tau seconds after the start, without ramp.
    fn law(&self, tau: f64) -> (f64, f64) {
        let w = self.omega();
        let a1 = 0.5 * self.stroke();
        let a2 = self.second_order_amplitude();
        let th = w * tau + self.phase;
        (
            a1 * th.sin() + a2 * (2.0 * th).sin(),
            a1 * w * th.cos() + 2.0 * w * a2 * (2.0 * th).cos(),
        )
    }

    /// Displacement along the stroke, velocity: e(t) = r(t) (e1 + e2).
    pub fn displacement(&self, t: f64) -> (f64, f64) {
        let mut tau = t - self.start;
        if tau <= 0.0 {
            return (0.0, 0.0);
        }
        let stopped = self.duration > 0.0 && tau > self.duration;
        if stopped {
            tau = self.duration;
        }
        let (e, de) = self.law(tau);
        let (r, dr) = if self.ramp > 0.0 {
            let tr = self.ramp * self.period;
            let (r, d) = paddle_ramp(tau / tr);
            (r, d / tr)
        } else {
            (1.0, 0.0)
        };
        let v = if stopped { 0.0 } else { r * de + dr * e };
        (r * e, v)
    }

    pub fn at(&self, t: f64) -> Kinematics {
        let (e, v) = self.displacement(t);
        Kinematics {
            disp: self.dir.map(|d| d * e),
            vel: self.dir.map(|d| d * v),
        }
    }

    pub fn describe(&self) -> String {
        let k = self.wavenumber();
        format!(
            "piston, regular waves order {}: H={} m T={} s depth={} m L={:.5} m kd={:.4} stroke={:.6} m amplitude={:.7} m second-order amplitude={:.7} m ramp={} periods{}",
            self.order,
            self.height,
            self.period,
            self.depth,
            2.0 * PI / k,
            k * self.depth,
            self.stroke(),
            0.5 * self.stroke(),
            self.second_order_amplitude(),
            self.ramp,
            if madsen_valid(self.height, 2.0 * PI / k, self.depth) {
                ""
            } else {
                " (WARNING: H L^2/d^3 >= 8 pi^2/3, Madsen's second order is not valid)"
            }
        )
    }

    /// Linear and second-order (Stokes) elevation and velocity at distance x from the paddle
    /// and height z from the still-water level, time tau after the start (no ramp):
    /// (eta1, eta2, u1, w1, u2, w2), the o2 values being first plus second order.
    pub fn theory_at(&self, x: f64, z: f64, tau: f64) -> [f64; 6] {
        let k = self.wavenumber();
        let w = self.omega();
        let d = self.depth;
        let a = 0.5 * self.gain * self.height;
        let kd = k * d;
        let th = k * x - w * tau - self.phase;
        let e1 = a * th.cos();
        let c2 = k * a * a / 4.0 * kd.cosh() * (2.0 + (2.0 * kd).cosh()) / kd.sinh().powi(3);
        let e2 = e1 + c2 * (2.0 * th).cos();
        let zz = (z + d).clamp(0.0, d);
        let u1 = a * w * (k * zz).cosh() / kd.sinh() * th.cos();
        let w1 = a * w * (k * zz).sinh() / kd.sinh() * th.sin();
        let b2 = 0.75 * a * a * w * k / kd.sinh().powi(4);
        let u2 = u1 + b2 * (2.0 * k * zz).cosh() * (2.0 * th).cos();
        let w2 = w1 + b2 * (2.0 * k * zz).sinh() * (2.0 * th).sin();
        [e1, e2, u1, w1, u2, w2]
    }

    /// Writes `WavePaddle_mkb%04u.csv` (formats.md §5.1) when `<savemotion>` is given.
    pub fn write_savemotion(&self, dir: &Path) -> Result<()> {
        let Some(sm) = self.save else {
            return Ok(());
        };
        let k = self.wavenumber();
        let l = 2.0 * PI / k;
        let dl = self.depth / l;
        let regime = if dl < 0.05 {
            "Shallow water"
        } else if dl < 0.5 {
            "Transitional water"
        } else {
            "Deep water"
        };
        let n = (sm.periods * sm.periodsteps as f64).round() as usize;
        let dt = self.period / sm.periodsteps.max(1) as f64;
        let mut s = String::new();
        s += "Type of paddle: Piston - Regular\n";
        s += &format!(
            "Movement direction: ({}, {}, {})\n",
            self.dir[0], self.dir[1], self.dir[2]
        );
        s += &format!("Start time: {} [s]\n", self.start);
        s += &format!("Gravity: {} [m/s^2]\n", self.gravity);
        s += &format!("Depth: {} [m]\n", self.depth);
        s += &format!("InitialPhase: {} [rad]\n", self.phase);
        s += &format!("InitialRamp: {} [periods]\n", self.ramp);
        s += &format!(
            "WaveOrder: {}\n",
            if self.order >= 2 { "2nd" } else { "1st" }
        );
        s += &format!("WaveHeight: {} [m]\n", self.height);
        s += &format!("WavePeriod: {} [s]\n", self.period);
        s += &format!("WaveLength: {l:.5} [m]\n");
        s += &format!("Relative depth (d/L): {dl:.6} ({regime})\n");
        s += &format!("GainStroke: {}\n", self.gain);
        s += &format!("Stroke: {:.6} [m]\n", self.stroke());
        s += &format!("Amplitude: {:.7} [m]\n", 0.5 * self.stroke());
        s += &format!(
            "SaveMotion: [time:{} [s]  dt:{} [s]  xpos:{} [m]  zpos:{} [m]]\n\n",
            n as f64 * dt,
            dt,
            sm.xpos,
            sm.zpos
        );
        s += "Time [s];Position [m];Elevation_o1 [m];Elevation_o2 [m];Velx_o1 [m/s];Velz_o1 [m/s];Velx_o2 [m/s];Velz_o2 [m/s]\n";
        for i in 0..=n {
            let t = self.start + i as f64 * dt;
            let (e, _) = self.displacement(t);
            let th = self.theory_at(sm.xpos, sm.zpos, t - self.start);
            s += &format!(
                "{t:.6};{e:.6};{:.6};{:.6};{:.6};{:.6};{:.6};{:.6}\n",
                th[0], th[1], th[2], th[3], th[4], th[5]
            );
        }
        write_atomic(
            &dir.join(format!("WavePaddle_mkb{:04}.csv", self.mkbound)),
            s.as_bytes(),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn seed_piston(order: u32, ramp: f64) -> Piston {
        Piston {
            mkbound: 10,
            start: 0.0,
            duration: 0.0,
            depth: 0.6,
            dir: [1.0, 0.0, 0.0],
            order,
            height: 0.15,
            period: 1.2,
            gain: 1.0,
            phase: 0.0,
            ramp,
            gravity: 9.81,
            save: None,
        }
    }

    #[test]
    fn ramp_passes_the_published_samples_and_is_monotone() {
        for (x, y) in RAMP_X.iter().zip(RAMP_Y) {
            assert!((paddle_ramp(*x).0 - y).abs() < 1e-12);
        }
        let mut last = 0.0;
        for i in 0..=1000 {
            let (r, d) = paddle_ramp(i as f64 / 1000.0);
            assert!(r >= last - 1e-15 && d >= -1e-12, "not monotone at {i}");
            last = r;
        }
    }

    /// validation.md §9: stroke 0.0956 m for the seed-paper wave; the paddle swings +-S0/2.
    #[test]
    fn first_order_stroke_of_the_seed_paper_wave() {
        let p = seed_piston(1, 0.0);
        assert!((p.stroke() - 0.0956).abs() < 1e-4);
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for i in 0..2400 {
            let (e, _) = p.displacement(10.0 + i as f64 * 1e-3);
            lo = lo.min(e);
            hi = hi.max(e);
        }
        assert!((hi - lo - p.stroke()).abs() < 1e-6, "{}", hi - lo);
    }

    #[test]
    fn velocity_is_the_derivative_with_ramp_and_second_order() {
        let p = seed_piston(2, 2.0);
        for t in [0.3, 1.1, 2.0, 2.39, 5.0] {
            let d = (p.displacement(t + 1e-6).0 - p.displacement(t - 1e-6).0) / 2e-6;
            assert!((d - p.displacement(t).1).abs() < 1e-6, "t {t}");
        }
        assert_eq!(p.displacement(0.0), (0.0, 0.0));
    }
}
