//! An independent check of the paths of vehicles with a minimum turning radius, for the
//! vehicle tests (test code, not the planner's): the segments are sampled densely, the
//! heading change between consecutive samples must stay within the chord bound of radius
//! R, the pieces must join up (G1), and every sample's clearance to the *raw* obstacles,
//! measured with parry, must be at least the robot radius.

use geo_planner::vehicle::{Segment, samples, segments_length};
use geo_planner::{Motion, Pose, World};
use nalgebra::Point2;
use parry2d_f64::math::Vector;
use parry2d_f64::query::PointQuery;
use parry2d_f64::shape::{Polyline, TriMesh};

/// The raw obstacles as parry shapes: clearance of a point = 0 inside, else the distance
/// to the outline.
pub struct Checker {
    meshes: Vec<TriMesh>,
    outlines: Vec<Polyline>,
    lo: Point2<f64>,
    hi: Point2<f64>,
}

/// What a path is checked against: the robot and its vehicle.
#[derive(Clone, Copy, Debug)]
pub struct Vehicle {
    /// Robot radius (m): the clearance every sample needs.
    pub radius: f64,
    /// Minimum turning radius (m).
    pub turn: f64,
    /// May it drive backwards?
    pub reverse: bool,
}

impl Checker {
    /// The checker of `w`'s obstacles and bounds.
    pub fn new(w: &World) -> Self {
        let ring =
            |o: &geo_planner::Obstacle| o.vertices.iter().map(|p| Vector::new(p.x, p.y)).collect::<Vec<_>>();
        Self {
            meshes: w.obstacles().iter().map(|o| TriMesh::from_polygon(ring(o)).unwrap()).collect(),
            outlines: w
                .obstacles()
                .iter()
                .map(|o| {
                    let mut v = ring(o);
                    v.push(v[0]);
                    Polyline::new(v, None)
                })
                .collect(),
            lo: w.bounds().min,
            hi: w.bounds().max,
        }
    }

    /// Distance from `(x, y)` to the nearest obstacle or wall (0 inside an obstacle).
    pub fn clearance(&self, x: f64, y: f64) -> f64 {
        let q = Vector::new(x, y);
        let walls = (x - self.lo.x).min(self.hi.x - x).min(y - self.lo.y).min(self.hi.y - y);
        self.meshes.iter().zip(&self.outlines).fold(walls, |c, (m, l)| {
            if m.contains_local_point(q) { c.min(0.0) } else { c.min(l.distance_to_local_point(q, false)) }
        })
    }

    /// Panics with the reason if the motion breaks a rule for a robot of `radius` and
    /// turning radius `r`, starting at `start`.
    pub fn check(&self, m: &Motion, start: &Pose, radius: f64, r: f64, reverse: bool) {
        self.check_segments(&m.segments, start, &m.end.pose, m.length, Vehicle { radius, turn: r, reverse });
    }

    /// Panics with the reason if `segments` (of total length `length`) do not drive
    /// `v` from `start` to `end` within its curvature, G1 and with its clearance.
    pub fn check_segments(&self, segments: &[Segment], start: &Pose, end: &Pose, length: f64, v: Vehicle) {
        let Vehicle { radius, turn: r, reverse } = v;
        if segments.is_empty() {
            // The start already met the goal: nothing is driven.
            assert!((end.position - start.position).norm() < 1e-6, "no segment, yet the robot moved");
            assert!(
                ang(end.heading.to_degrees() - start.heading.to_degrees()) < 1e-6,
                "no segment, yet it turned"
            );
            assert!(length.abs() < 1e-9, "no segment, yet a length of {length}");
            return;
        }
        let s = samples(segments, 0.02);
        let first = s[0];
        assert!((p(first[0], first[1]) - start.position).norm() < 1e-6, "starts at the start {first:?}");
        assert!(ang(first[2] - start.heading.to_degrees()) < 1e-6, "with the start heading");
        let last = s[s.len() - 1];
        assert!((p(last[0], last[1]) - end.position).norm() < 1e-6, "ends at the end pose");
        assert!(ang(last[2] - end.heading.to_degrees()) < 1e-6, "with the end heading");
        for w in s.windows(2) {
            let d = (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
            assert!(d <= 0.02 + 1e-9, "samples 0.02 m apart at most: {d}");
            let dh = ang(w[1][2] - w[0][2]).to_radians();
            // A chord d of a circle of radius R turns the heading by 2 asin(d / 2R).
            let bound = 2.0 * (d / (2.0 * r)).min(1.0).asin();
            assert!(
                dh <= bound * (1.0 + 1e-9) + 1e-9,
                "curvature {} > 1/R = {} at {:?}",
                dh / d,
                1.0 / r,
                w[0]
            );
        }
        for q in &s {
            let c = self.clearance(q[0], q[1]);
            assert!(c >= radius - 1e-6, "clearance {c} < radius {radius} at {q:?}");
        }
        for seg in segments {
            if let Segment::Arc { radius: rr, .. } = seg {
                assert!(*rr >= r - 1e-9);
            }
            assert!(reverse || !seg.is_reverse(), "a Dubins vehicle never reverses");
        }
        for pair in segments.windows(2) {
            let (a, ha) = pair[0].end();
            let (b, hb) = pair[1].at(0.0);
            assert!((a - b).norm() < 1e-6 && ang((ha - hb).to_degrees()) < 1e-6, "G1 joint {pair:?}");
        }
        assert!((segments_length(segments) - length).abs() < 1e-6 * (1.0 + length));
    }
}

fn p(x: f64, y: f64) -> Point2<f64> {
    Point2::new(x, y)
}

/// The absolute difference of two headings given as `d_deg = a - b` (degrees, 0..=180).
pub fn ang(d_deg: f64) -> f64 {
    let a = d_deg.rem_euclid(360.0);
    a.min(360.0 - a)
}
