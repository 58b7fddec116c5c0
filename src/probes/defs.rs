//! Gauge and probe definitions of `<special><gauges>` (formats.md §5.3) and their schedules.

/// When a gauge is computed and written (`computedt`, `computetime`, `output`, `outputdt`,
/// `outputtime`; formats.md §5.3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Schedule {
    /// 0: every step.
    pub compute_dt: f64,
    pub compute_window: (f64, f64),
    pub output: bool,
    /// 0: every computed value.
    pub output_dt: f64,
    pub output_window: (f64, f64),
}

impl Schedule {
    pub fn in_compute(&self, t: f64) -> bool {
        t >= self.compute_window.0 - 1e-12 && t <= self.compute_window.1 + 1e-12
    }
    pub fn in_output(&self, t: f64) -> bool {
        t >= self.output_window.0 - 1e-12 && t <= self.output_window.1 + 1e-12
    }
}

/// The SWL gauge's mass limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassLimit {
    /// A fraction of the full kernel sum: the surface is where sum_j V_j W_ij over the liquid
    /// drops below it (0.4 in 2-D, 0.5 in 3-D by default, as MeasureTool's elevation).
    Coef(f64),
    /// A value of the interpolated mass sum_j m_j W_ij [kg/m^2 in 2-D, kg/m^3 in 3-D].
    Value(f64),
}

#[derive(Debug, Clone, PartialEq)]
pub enum GaugeKind {
    /// Kernel-interpolated fluid velocity at a point.
    Velocity { point: [f64; 3] },
    /// Free surface on the segment point0 -> point2, sampled every `pointdp`.
    Swl {
        point0: [f64; 3],
        point2: [f64; 3],
        pointdp: f64,
        masslimit: MassLimit,
    },
    /// Highest liquid particle within `distlimit` of the vertical line from point0 up by
    /// `height`.
    MaxZ {
        point0: [f64; 3],
        height: f64,
        distlimit: f64,
    },
    /// Pressure at a list of points (sphyrna's run-time MeasureTool probe; one CSV per set).
    Pressure { points: Vec<[f64; 3]> },
    /// Fluid pressure force on the boundary block `mkbound` (fixed or moving).
    Force { mkbound: u32 },
}

impl GaugeKind {
    /// The `<Type>` of `Gauges<Type>_<name>.csv`.
    pub fn file_type(&self) -> &'static str {
        match self {
            GaugeKind::Velocity { .. } => "Vel",
            GaugeKind::Swl { .. } => "SWL",
            GaugeKind::MaxZ { .. } => "MaxZ",
            GaugeKind::Pressure { .. } => "Press",
            GaugeKind::Force { .. } => "Force",
        }
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Gauge {
    pub name: String,
    pub kind: GaugeKind,
    pub sched: Schedule,
}

impl Gauge {
    /// The sampling points this gauge needs from the backend.
    pub fn points(&self) -> Vec<[f64; 3]> {
        match &self.kind {
            GaugeKind::Velocity { point } => vec![*point],
            GaugeKind::Swl {
                point0,
                point2,
                pointdp,
                ..
            } => {
                let d: [f64; 3] = std::array::from_fn(|k| point2[k] - point0[k]);
                let len = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                let n = (len / pointdp).floor() as usize + 1;
                (0..n)
                    .map(|i| {
                        let s = (i as f64 * pointdp / len).min(1.0);
                        std::array::from_fn(|k| point0[k] + s * d[k])
                    })
                    .collect()
            }
            GaugeKind::MaxZ { .. } | GaugeKind::Force { .. } => Vec::new(),
            GaugeKind::Pressure { points } => points.clone(),
        }
    }
}
