//! Reading the vocabulary's constraints as the geometric planner's terms: one reading
//! serves the domain check at initialisation (over an operator's variables) and the
//! requests of the search (over bound objects), so that what the check accepts is
//! exactly what the requests can plan.

use std::f64::consts::PI;

use geo_planner::AngleGoal;
use htn_core::{Concept, Constraint, Interval, Property, PropertyRef, Quantity, Rule, Sym};

/// What one constraint asks of the geometric planner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum Term {
    /// `distance(agent.pos, target.pos)` in the range (metres).
    Distance { target: Sym, range: Interval },
    /// `angle(agent.pos, target.pos, agent.heading)` in the range (radians).
    Bearing { target: Sym, range: Interval },
    /// `agent.heading` in the range (radians).
    Heading(Interval),
    /// `agent.speed` in the range (m/s).
    Speed(Interval),
    /// `agent.speed == agent.max_speed +- tolerance`.
    FullSpeed { tolerance: f64 },
    /// `agent.max_speed` in the range: a fact of the robot, checked, not planned.
    MaxSpeed(Interval),
    /// `duration` in the range (seconds; behaviour only).
    Duration(Interval),
    /// `constant(agent.heading)` or `constant(agent.speed)`: what a straight leg keeps
    /// (behaviour only).
    Constant,
}

/// Where a constraint stands, for the terms each section accepts.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Place {
    Attitude,
    Behaviour,
}

/// The facts about objects a reading needs: which object is the moving robot, and the
/// concept of each object.
pub(crate) trait Objects {
    fn is_agent(&self, sym: Sym) -> bool;
    fn concept(&self, sym: Sym) -> Option<Concept>;
}

const PLACES: &str = "a place or a zone";

/// Reads `c` as a term of `place`, or says why the geometric planner cannot plan it and
/// what to write instead.
pub(crate) fn read(c: &Constraint, place: Place, objects: &impl Objects) -> Result<Term, String> {
    let own = |p: &PropertyRef, property: Property| objects.is_agent(p.object) && p.property == property;
    let target = |p: &PropertyRef| -> Result<Sym, String> {
        match objects.concept(p.object) {
            Some(Concept::Place | Concept::Zone) if p.property == Property::Position => Ok(p.object),
            Some(Concept::Robot) => Err(format!(
                "the geometric planner measures from the moving robot to {PLACES}, not to another robot (robots move); \
                 relate both robots to a place instead"
            )),
            _ => Err(format!("the target must be the position of {PLACES}")),
        }
    };
    match (place, c.quantity, c.rule) {
        (Place::Attitude, Quantity::Distance(a, b), Rule::In(range)) => {
            let (agent, other) = if own(&a, Property::Position) {
                (a, b)
            } else if own(&b, Property::Position) {
                (b, a)
            } else {
                return Err("a distance must be measured from the moving robot's position (`distance(r.pos, o.pos)` with `r` the operator's robot)".to_owned());
            };
            debug_assert!(agent.property == Property::Position);
            Ok(Term::Distance { target: target(&other)?, range })
        }
        (Place::Attitude, Quantity::Angle { from, to, heading }, Rule::In(range)) => {
            if !own(&from, Property::Position) || !own(&heading, Property::Heading) {
                return Err("a bearing is `angle(r.pos, o.pos, r.heading)` with `r` the operator's robot".to_owned());
            }
            Ok(Term::Bearing { target: target(&to)?, range })
        }
        (_, Quantity::Property(p), Rule::In(range)) if own(&p, Property::Heading) => Ok(Term::Heading(range)),
        (_, Quantity::Property(p), Rule::In(range)) if own(&p, Property::Speed) => Ok(Term::Speed(range)),
        (_, Quantity::Property(p), Rule::Equals(Quantity::Property(q), tolerance))
            if own(&p, Property::Speed) && own(&q, Property::MaxSpeed) =>
        {
            Ok(Term::FullSpeed { tolerance })
        }
        (_, Quantity::Property(p), Rule::In(range)) if own(&p, Property::MaxSpeed) => Ok(Term::MaxSpeed(range)),
        (Place::Behaviour, Quantity::Duration, Rule::In(range)) => Ok(Term::Duration(range)),
        (Place::Behaviour, Quantity::Property(p), Rule::Constant)
            if own(&p, Property::Heading) || own(&p, Property::Speed) =>
        {
            Ok(Term::Constant)
        }
        (_, Quantity::Property(p), _) if !objects.is_agent(p.object) => Err(
            "the geometric planner constrains the moving robot only; another object's property is not planned"
                .to_owned(),
        ),
        (Place::Behaviour, Quantity::Property(_), Rule::Constant) => Err(
            "a behaviour leg keeps the robot's heading and speed constant; nothing else can be held constant"
                .to_owned(),
        ),
        (Place::Behaviour, Quantity::Distance(..) | Quantity::Angle { .. }, _) => Err(
            "while an action runs the geometric planner drives a straight leg; distances and bearings are attitude constraints (move it to `attitude:`)"
                .to_owned(),
        ),
        (_, _, Rule::Equals(..)) => Err(
            "equality between two quantities is planned only as `r.speed == r.max_speed`; compare with a number instead"
                .to_owned(),
        ),
        _ => Err("the geometric planner has no reading of this constraint".to_owned()),
    }
}

/// An interval of an angle as an arc of the circle; `None` when every angle is in it.
/// A one-sided bound reads in (-180°, 180°]: `r.heading >= 90 deg` is [90°, 180°].
pub(crate) fn arc(range: Interval) -> Option<AngleGoal> {
    let (lo, hi) = match (range.min.is_finite(), range.max.is_finite()) {
        (true, true) => (range.min, range.max),
        (true, false) => (wrap(range.min), PI),
        (false, true) => (-PI, wrap(range.max)),
        (false, false) => return None,
    };
    if hi - lo >= 2.0 * PI {
        return None;
    }
    Some(AngleGoal { angle: (lo + hi) / 2.0, tolerance: (hi - lo) / 2.0 })
}

/// The common part of two arcs (the piece around the first arc's centre when two
/// arcs wider than half a turn meet twice); `None` when they do not meet.
pub(crate) fn intersect_arcs(a: AngleGoal, b: AngleGoal) -> Option<AngleGoal> {
    let shift = wrap(b.angle - a.angle);
    let b_centre = a.angle + shift;
    let lo = (a.angle - a.tolerance).max(b_centre - b.tolerance);
    let hi = (a.angle + a.tolerance).min(b_centre + b.tolerance);
    (lo <= hi).then(|| AngleGoal { angle: (lo + hi) / 2.0, tolerance: (hi - lo) / 2.0 })
}

/// `angle` in (-π, π].
pub(crate) fn wrap(angle: f64) -> f64 {
    let a = angle.rem_euclid(2.0 * PI);
    if a > PI { a - 2.0 * PI } else { a }
}

/// Whether `angle` lies on `arc`.
pub(crate) fn on_arc(angle: f64, arc: &AngleGoal) -> bool {
    wrap(angle - arc.angle).abs() <= arc.tolerance + 1e-9
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arcs() {
        let deg = f64::to_radians;
        let a = arc(Interval::around(deg(90.0), deg(5.0))).expect("an arc");
        assert!((a.angle - deg(90.0)).abs() < 1e-12 && (a.tolerance - deg(5.0)).abs() < 1e-12);
        assert_eq!(arc(Interval::new(deg(-200.0), deg(200.0))), None);
        assert_eq!(arc(Interval::new(f64::NEG_INFINITY, f64::INFINITY)), None);
        let half = arc(Interval::at_least(deg(90.0))).expect("[90, 180]");
        assert!(on_arc(deg(135.0), &half) && on_arc(deg(180.0), &half) && !on_arc(deg(45.0), &half));
        let across = arc(Interval::new(deg(170.0), deg(190.0))).expect("across the cut");
        assert!(on_arc(deg(-175.0), &across) && !on_arc(deg(160.0), &across));
        let both = intersect_arcs(across, arc(Interval::new(deg(-180.0), deg(-160.0))).unwrap()).unwrap();
        assert!(on_arc(deg(-170.0), &both) && !on_arc(deg(175.0), &both));
        assert_eq!(intersect_arcs(half, arc(Interval::new(deg(-90.0), deg(0.0))).unwrap()), None);
    }
}
