//! [`Segment`]: the pieces of a trajectory (straight lines and circular arcs), in the
//! JSON shape of mission files, with headings sampled along them.

use nalgebra::Point2;
use serde::{Deserialize, Serialize};

fn is_false(b: &bool) -> bool {
    !*b
}

/// A piece of a trajectory. Serialised as `{"line": {"from": [x, y], "to": [x, y]}}` or
/// `{"arc": {"center": [x, y], "radius": r, "start_deg": a, "sweep_deg": s}}`, with
/// `"reverse": true` added when the piece is driven backwards.
///
/// An arc starts at polar angle `start_deg` around `center` and sweeps `sweep_deg`
/// (counter-clockwise if positive).
///
/// ```
/// use geo_planner::vehicle::Segment;
/// use nalgebra::Point2;
/// let quarter = Segment::Arc { center: Point2::new(0.0, 0.0), radius: 2.0, start_deg: -90.0,
///                              sweep_deg: 90.0, reverse: false };
/// let j = serde_json::to_string(&quarter).unwrap();
/// assert_eq!(j, r#"{"arc":{"center":[0.0,0.0],"radius":2.0,"start_deg":-90.0,"sweep_deg":90.0}}"#);
/// let s = quarter.samples(0.1);
/// assert_eq!(s.first().unwrap()[2], 0.0); // heading east at the bottom of the circle
/// assert!((s.last().unwrap()[2] - 90.0).abs() < 1e-9);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Segment {
    /// A straight line.
    Line {
        /// Start point.
        from: Point2<f64>,
        /// End point.
        to: Point2<f64>,
        /// Driven backwards (the heading points from `to` to `from`).
        #[serde(default, skip_serializing_if = "is_false")]
        reverse: bool,
    },
    /// A circular arc.
    Arc {
        /// Centre of the circle.
        center: Point2<f64>,
        /// Radius (m).
        radius: f64,
        /// Polar angle of the start point around `center` (degrees).
        start_deg: f64,
        /// Signed swept angle (degrees, positive counter-clockwise).
        sweep_deg: f64,
        /// Driven backwards.
        #[serde(default, skip_serializing_if = "is_false")]
        reverse: bool,
    },
}

impl Segment {
    /// Length (m).
    pub fn length(&self) -> f64 {
        match *self {
            Segment::Line { from, to, .. } => (to - from).norm(),
            Segment::Arc { radius, sweep_deg, .. } => radius * sweep_deg.to_radians().abs(),
        }
    }

    /// Is the piece driven backwards?
    pub fn is_reverse(&self) -> bool {
        match *self {
            Segment::Line { reverse, .. } | Segment::Arc { reverse, .. } => reverse,
        }
    }

    /// Position and heading (radians) at arc length `s` from the start (clamped).
    pub fn at(&self, s: f64) -> (Point2<f64>, f64) {
        let s = s.clamp(0.0, self.length());
        match *self {
            Segment::Line { from, to, reverse } => {
                let d = to - from;
                let l = d.norm();
                let p = if l > 0.0 { from + d * (s / l) } else { from };
                let h = d.y.atan2(d.x) + if reverse { std::f64::consts::PI } else { 0.0 };
                (p, crate::geom::wrap_angle(h))
            }
            Segment::Arc { center, radius, start_deg, sweep_deg, reverse } => {
                let sign = sweep_deg.signum();
                let a = start_deg.to_radians() + sign * s / radius;
                let p = center + nalgebra::Vector2::new(a.cos(), a.sin()) * radius;
                let side = if reverse { -sign } else { sign };
                (p, crate::geom::wrap_angle(a + side * std::f64::consts::FRAC_PI_2))
            }
        }
    }

    /// End point.
    pub fn end(&self) -> (Point2<f64>, f64) {
        self.at(self.length())
    }

    /// `[x, y, heading_deg]` from the start to the end, at most `step` m apart (both ends
    /// included).
    pub fn samples(&self, step: f64) -> Vec<[f64; 3]> {
        samples(std::slice::from_ref(self), step)
    }
}

/// Hard cap on the samples of one call, so that a tiny `step` on a long path cannot
/// exhaust memory: past it the spacing grows.
const MAX_SAMPLES: usize = 1_000_000;

/// `[x, y, heading_deg]` along consecutive segments, at most `step` m apart (0.1 m if
/// `step` is not a positive number), both ends of every segment included once.
pub fn samples(segments: &[Segment], step: f64) -> Vec<[f64; 3]> {
    let step = if step.is_finite() && step > 0.0 { step } else { 0.1 };
    let total: f64 = segments.iter().map(Segment::length).sum();
    let step = step.max(total / MAX_SAMPLES as f64);
    let mut out: Vec<[f64; 3]> = Vec::new();
    for seg in segments {
        let l = seg.length();
        let n = ((l / step).ceil() as usize).max(1);
        let first = if out.is_empty() { 0 } else { 1 };
        for k in first..=n {
            let (p, h) = seg.at(l * k as f64 / n as f64);
            out.push([p.x, p.y, h.to_degrees() + 0.0]);
        }
    }
    out
}

/// Total length of consecutive segments (m).
pub fn length(segments: &[Segment]) -> f64 {
    segments.iter().map(Segment::length).sum::<f64>() + 0.0
}
