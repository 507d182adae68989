//! Attitude requests: a conjunction of constraints on the robot's final pose relative to
//! a target (distance range, bearing of the target relative to the heading, absolute
//! heading, speed), turned into a goal region and solved for the shortest path.

use crate::error::{Impossible, ImpossibleKind};
use crate::geom::{angle_of, dir, wrap_angle};
use nalgebra::Point2;
use parry2d_f64::math::Vector;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// What an attitude is relative to.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Target {
    /// A fixed point.
    Point(Point2<f64>),
    /// A named place of the world (its representative point).
    Place(String),
}

impl From<Point2<f64>> for Target {
    fn from(p: Point2<f64>) -> Self {
        Target::Point(p)
    }
}

impl From<&str> for Target {
    fn from(s: &str) -> Self {
        Target::Place(s.to_string())
    }
}

/// A closed distance interval `[min, max]` (metres); `max` may be infinite.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DistanceRange {
    /// Lower bound (>= 0).
    pub min: f64,
    /// Upper bound (>= `min`).
    pub max: f64,
}

/// An angle with a symmetric tolerance, in radians: `angle ± tolerance`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AngleGoal {
    /// Nominal angle (radians).
    pub angle: f64,
    /// Half-width of the accepted interval (radians, >= 0).
    pub tolerance: f64,
}

impl AngleGoal {
    /// From degrees.
    pub fn degrees(angle: f64, tolerance: f64) -> Self {
        Self { angle: angle.to_radians(), tolerance: tolerance.to_radians() }
    }
}

/// Final speed constraint.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SpeedGoal {
    /// Exactly this speed (m/s), within `[0, max_speed]`.
    Exactly(f64),
    /// The robot's maximum speed.
    Max,
}

/// A conjunction of constraints on the final pose.
///
/// * `distance`: `|position - target|` in `[min, max]` (an annulus; `[0, 0]` reaches the
///   target exactly). Default when a target is given: `[0, 0]`, or `[0, inf)` when only a
///   bearing is constrained.
/// * `bearing`: angle of the target seen from the robot, measured from the heading,
///   counter-clockwise (`+90°`: target on the robot's left, `-90°`: on its right).
/// * `heading`: absolute final heading.
/// * `speed`: final speed; unconstrained means the robot stops (speed 0).
///
/// ```
/// use geo_planner::attitude::{AttitudeGoal, AngleGoal, SpeedGoal};
/// use nalgebra::Point2;
/// // The seed's sweep: 10 to 20 m from the zone, zone on the left, at full speed.
/// let goal = AttitudeGoal::around(Point2::new(50.0, 50.0), 10.0, 20.0)
///     .with_bearing(AngleGoal::degrees(90.0, 1.0))
///     .with_speed(SpeedGoal::Max);
/// assert!(goal.bearing.is_some());
/// ```
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AttitudeGoal {
    /// Reference of `distance` and `bearing`.
    #[serde(default)]
    pub target: Option<Target>,
    /// Distance range to the target.
    #[serde(default)]
    pub distance: Option<DistanceRange>,
    /// Bearing of the target relative to the heading.
    #[serde(default)]
    pub bearing: Option<AngleGoal>,
    /// Absolute heading.
    #[serde(default)]
    pub heading: Option<AngleGoal>,
    /// Final speed.
    #[serde(default)]
    pub speed: Option<SpeedGoal>,
}

impl AttitudeGoal {
    /// No constraint on the position (the robot may stay where it is).
    pub fn anywhere() -> Self {
        Self::default()
    }

    /// Reach the target exactly (distance 0).
    pub fn reach(target: impl Into<Target>) -> Self {
        Self {
            target: Some(target.into()),
            distance: Some(DistanceRange { min: 0.0, max: 0.0 }),
            ..Self::default()
        }
    }

    /// End between `min` and `max` metres from the target.
    pub fn around(target: impl Into<Target>, min: f64, max: f64) -> Self {
        Self { target: Some(target.into()), distance: Some(DistanceRange { min, max }), ..Self::default() }
    }

    /// Adds a bearing constraint.
    pub fn with_bearing(mut self, b: AngleGoal) -> Self {
        self.bearing = Some(b);
        self
    }

    /// Adds an absolute heading constraint.
    pub fn with_heading(mut self, h: AngleGoal) -> Self {
        self.heading = Some(h);
        self
    }

    /// Adds a speed constraint.
    pub fn with_speed(mut self, s: SpeedGoal) -> Self {
        self.speed = Some(s);
        self
    }
}

/// An arc of headings `centre ± half` (`half >= PI`: any heading).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Arc {
    pub(crate) centre: f64,
    pub(crate) half: f64,
}

impl Arc {
    pub(crate) fn full(&self) -> bool {
        self.half >= PI
    }

    /// Intersection of two arcs (the part around `self`'s centre), `None` if empty.
    pub(crate) fn intersect(&self, o: &Arc) -> Option<Arc> {
        if o.full() {
            return Some(*self);
        }
        if self.full() {
            return Some(*o);
        }
        let d = wrap_angle(o.centre - self.centre);
        let lo = (-self.half).max(d - o.half);
        let hi = self.half.min(d + o.half);
        if lo > hi + 1e-12 {
            return None;
        }
        let hi = hi.max(lo);
        Some(Arc { centre: wrap_angle(self.centre + 0.5 * (lo + hi)), half: 0.5 * (hi - lo) })
    }

    /// The heading of the arc closest to `pref`.
    pub(crate) fn closest(&self, pref: f64) -> f64 {
        if self.full() {
            return wrap_angle(pref);
        }
        let d = wrap_angle(pref - self.centre).clamp(-self.half, self.half);
        wrap_angle(self.centre + d)
    }

    /// A few headings to try: `pref` first, then the centre, the ends, and evenly spaced.
    pub(crate) fn samples(&self, pref: f64, n: usize) -> Vec<f64> {
        let mut out = vec![self.closest(pref)];
        if self.full() {
            for k in 0..n {
                out.push(wrap_angle(pref + std::f64::consts::TAU * (k as f64 + 1.0) / (n as f64 + 1.0)));
            }
            return out;
        }
        out.push(self.centre);
        out.push(wrap_angle(self.centre - self.half));
        out.push(wrap_angle(self.centre + self.half));
        for k in 1..n {
            out.push(wrap_angle(self.centre - self.half + 2.0 * self.half * k as f64 / n as f64));
        }
        out
    }
}

/// A goal with the target resolved and every constraint checked for consistency.
#[derive(Debug, Clone)]
pub(crate) struct Resolved {
    pub(crate) centre: Option<Vector>,
    pub(crate) dmin: f64,
    pub(crate) dmax: f64,
    /// Allowed directions of `position - centre`.
    pub(crate) sector: Option<Arc>,
    pub(crate) bearing: Option<Arc>,
    pub(crate) heading: Option<Arc>,
    pub(crate) speed: f64,
}

fn bad(detail: impl Into<String>) -> Impossible {
    Impossible::new(ImpossibleKind::Unsupported, detail)
}

fn empty(detail: impl Into<String>) -> Impossible {
    Impossible::new(ImpossibleKind::EmptyRegion, detail)
}

fn angle_arc(name: &str, g: &AngleGoal) -> Result<Arc, Impossible> {
    if !g.angle.is_finite() || g.tolerance.is_nan() {
        return Err(bad(format!("{name}: non-finite angle")));
    }
    if g.tolerance < 0.0 {
        return Err(empty(format!("{name}: negative tolerance {}", g.tolerance)));
    }
    Ok(Arc { centre: wrap_angle(g.angle), half: g.tolerance.min(PI) })
}

impl Resolved {
    /// Checks and resolves `goal`; `target_point` resolves a named target.
    pub(crate) fn new(
        goal: &AttitudeGoal,
        target_point: Option<Point2<f64>>,
        max_speed: f64,
    ) -> Result<Resolved, Impossible> {
        let centre = target_point.map(|p| Vector::new(p.x, p.y));
        if let Some(c) = centre
            && !(c.x.is_finite() && c.y.is_finite())
        {
            return Err(bad("target: non-finite coordinates"));
        }
        if centre.is_none() && (goal.distance.is_some() || goal.bearing.is_some()) {
            return Err(bad("distance or bearing constraint without a target"));
        }
        let bearing = goal.bearing.as_ref().map(|b| angle_arc("bearing", b)).transpose()?;
        let heading = goal.heading.as_ref().map(|h| angle_arc("heading", h)).transpose()?;
        let (dmin, dmax) = match goal.distance {
            Some(d) => {
                if d.min.is_nan() || d.max.is_nan() || d.min.is_infinite() {
                    return Err(bad("distance: NaN or infinite minimum"));
                }
                if d.min < 0.0 || d.max < d.min {
                    return Err(empty(format!("distance range [{}, {}] is empty", d.min, d.max)));
                }
                (d.min, d.max)
            }
            None if centre.is_some() && bearing.is_none() => (0.0, 0.0),
            None => (0.0, f64::INFINITY),
        };
        if bearing.is_some() && dmax == 0.0 {
            return Err(empty("a bearing is undefined at distance 0 from the target"));
        }
        let speed = match goal.speed {
            None => 0.0,
            Some(SpeedGoal::Max) => max_speed,
            Some(SpeedGoal::Exactly(v)) => {
                if !v.is_finite() {
                    return Err(bad("speed: non-finite"));
                }
                if v < 0.0 || v > max_speed {
                    return Err(empty(format!("speed {v} outside [0, max_speed {max_speed}]")));
                }
                v
            }
        };
        // heading h and bearing b: angle(target - x) = h + b, so
        // angle(x - target) = h + b + pi, within the summed tolerances.
        let sector = match (&bearing, &heading) {
            (Some(b), Some(h)) if b.half + h.half < PI => {
                Some(Arc { centre: wrap_angle(h.centre + b.centre + PI), half: b.half + h.half })
            }
            _ => None,
        };
        Ok(Resolved { centre, dmin, dmax, sector, bearing, heading, speed })
    }

    /// Is the position constrained at all?
    pub(crate) fn constrains_position(&self) -> bool {
        self.centre.is_some() && (self.dmin > 0.0 || self.dmax.is_finite() || self.sector.is_some())
    }

    /// Headings allowed at position `x` (`None`: no heading satisfies).
    pub(crate) fn headings_at(&self, x: Vector) -> Option<Arc> {
        let any = Arc { centre: 0.0, half: PI };
        let mut arc = any;
        if let (Some(b), Some(c)) = (&self.bearing, self.centre) {
            let to_target = c - x;
            if to_target.length() == 0.0 {
                return None;
            }
            arc = Arc { centre: wrap_angle(angle_of(to_target) - b.centre), half: b.half };
        }
        if let Some(h) = &self.heading {
            arc = arc.intersect(h)?;
        }
        Some(arc)
    }

    /// Is `x` in the positional region (tolerance `eps`)?
    pub(crate) fn contains(&self, x: Vector, eps: f64) -> bool {
        let Some(c) = self.centre else { return true };
        let d = x.distance(c);
        if d < self.dmin - eps || d > self.dmax + eps {
            return false;
        }
        match &self.sector {
            Some(s) if d > eps => wrap_angle(angle_of(x - c) - s.centre).abs() <= s.half + 1e-9,
            _ => true,
        }
    }

    /// The point of the region closest to `a`.
    pub(crate) fn project(&self, a: Vector) -> Vector {
        let Some(c) = self.centre else { return a };
        let v = a - c;
        let d = v.length();
        let clamp_r = |r: f64| r.clamp(self.dmin, self.dmax);
        match &self.sector {
            None => {
                if d == 0.0 {
                    c + Vector::new(1.0, 0.0) * self.dmin
                } else {
                    c + v / d * clamp_r(d)
                }
            }
            Some(s) => {
                let th = if d == 0.0 { s.centre } else { angle_of(v) };
                if wrap_angle(th - s.centre).abs() <= s.half {
                    return c + dir(th) * clamp_r(d);
                }
                // Closest point on either boundary ray segment.
                let best = [s.centre - s.half, s.centre + s.half]
                    .into_iter()
                    .map(|ang| {
                        let u = dir(ang);
                        let t = clamp_r(v.dot(u).max(0.0));
                        c + u * t
                    })
                    .min_by(|p, q| p.distance(a).total_cmp(&q.distance(a)));
                best.unwrap_or(c)
            }
        }
    }

    /// Points spread over the region: `n_angles` directions on a few radii.
    pub(crate) fn samples(&self, n_angles: usize, scale: f64) -> Vec<Vector> {
        let Some(c) = self.centre else { return vec![] };
        let dmax = if self.dmax.is_finite() { self.dmax } else { self.dmin + scale };
        let radii: Vec<f64> = if dmax <= self.dmin {
            vec![self.dmin]
        } else {
            (0..5).map(|k| self.dmin + (dmax - self.dmin) * k as f64 / 4.0).collect()
        };
        let (a0, span) = match &self.sector {
            Some(s) => (s.centre - s.half, 2.0 * s.half),
            None => (0.0, std::f64::consts::TAU),
        };
        let n = n_angles.max(1);
        let mut out = Vec::with_capacity(radii.len() * (n + 1));
        for r in radii {
            if r == 0.0 {
                out.push(c);
                continue;
            }
            for k in 0..=n {
                if self.sector.is_none() && k == n {
                    break;
                }
                let t = k as f64 / n as f64;
                out.push(c + dir(a0 + span * t) * r);
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    #[test]
    fn arcs() {
        let a = Arc { centre: 0.0, half: 0.5 };
        let b = Arc { centre: 0.8, half: 0.5 };
        let i = a.intersect(&b).unwrap();
        assert!((i.centre - 0.4).abs() < 1e-12 && (i.half - 0.1).abs() < 1e-12);
        let c = Arc { centre: 2.0, half: 0.1 };
        assert!(a.intersect(&c).is_none());
        assert!((a.closest(1.0) - 0.5).abs() < 1e-12);
        // A full circle meets any arc in that arc, either way round.
        let full = Arc { centre: 1.0, half: PI };
        assert!(full.full() && !Arc { centre: 0.0, half: 3.0 }.full());
        let i = full.intersect(&b).unwrap();
        assert_eq!((i.centre, i.half), (0.8, 0.5));
        let i = b.intersect(&full).unwrap();
        assert_eq!((i.centre, i.half), (0.8, 0.5));
    }

    /// The headings tried in an arc: the one nearest the preferred heading, then the
    /// centre, both ends and `n - 1` evenly between the ends; in a full circle, the
    /// preferred one and `n` more evenly round from it.
    #[test]
    fn arc_samples_by_hand() {
        let close = |got: Vec<f64>, want: &[f64]| {
            assert_eq!(got.len(), want.len(), "{got:?}");
            assert!(got.iter().zip(want).all(|(g, w)| (g - w).abs() < 1e-12), "{got:?} against {want:?}");
        };
        let a = Arc { centre: 1.0, half: 0.5 };
        close(a.samples(0.0, 4), &[0.5, 1.0, 0.5, 1.5, 0.75, 1.0, 1.25]);
        let full = Arc { centre: 0.0, half: PI };
        close(full.samples(0.2, 3), &[0.2, 0.2 + PI / 2.0, 0.2 + PI - TAU, 0.2 - PI / 2.0]);
    }

    #[test]
    fn region_projection() {
        let g = AttitudeGoal::around(Point2::new(0.0, 0.0), 2.0, 3.0);
        let r = Resolved::new(&g, Some(Point2::new(0.0, 0.0)), 1.0).unwrap();
        let p = r.project(Vector::new(10.0, 0.0));
        assert!((p - Vector::new(3.0, 0.0)).length() < 1e-12);
        let p = r.project(Vector::new(0.5, 0.0));
        assert!((p - Vector::new(2.0, 0.0)).length() < 1e-12);
        // Target on the left (bearing +90) with heading 0: robot south of the target.
        let g = g.with_bearing(AngleGoal::degrees(90.0, 0.0)).with_heading(AngleGoal::degrees(0.0, 0.0));
        let r = Resolved::new(&g, Some(Point2::new(0.0, 0.0)), 1.0).unwrap();
        let p = r.project(Vector::new(10.0, 0.0));
        assert!((p - Vector::new(0.0, -2.0)).length() < 1e-9, "{p:?}");
        assert!(r.contains(p, 1e-9));
        let h = r.headings_at(p).unwrap();
        assert!(h.centre.abs() < 1e-9);
    }

    #[test]
    fn contradictions() {
        let c = Some(Point2::new(0.0, 0.0));
        let e = Resolved::new(&AttitudeGoal::around(Point2::new(0., 0.), 3.0, 2.0), c, 1.0);
        assert_eq!(e.unwrap_err().kind, ImpossibleKind::EmptyRegion);
        let e = Resolved::new(
            &AttitudeGoal::reach(Point2::new(0., 0.)).with_bearing(AngleGoal::degrees(90., 5.)),
            c,
            1.0,
        );
        assert_eq!(e.unwrap_err().kind, ImpossibleKind::EmptyRegion);
        let e = Resolved::new(&AttitudeGoal::anywhere().with_speed(SpeedGoal::Exactly(2.0)), None, 1.0);
        assert_eq!(e.unwrap_err().kind, ImpossibleKind::EmptyRegion);
    }
}
