//! The common vocabulary of the two planners: concepts, their properties, and the rules
//! that constrain them (the seed's "vocabulaire commun").
//!
//! Values are SI: metres, radians, seconds, metres per second. The domain language
//! converts units (`90 deg`, `10.0 s`) at compile time. The concepts' and properties'
//! names, and the units, are the language's (`htn_lang::vocabulary`, `htn_lang::units`).

use std::fmt;

pub use htn_lang::vocabulary::{Concept, Property};

use htn_lang::units::Dim;

use crate::symbol::Sym;

/// A property of one object: `r.heading` once `r` is bound.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
pub struct PropertyRef {
    /// The object.
    pub object: Sym,
    /// Its property.
    pub property: Property,
}

impl PropertyRef {
    /// `object.property`.
    pub const fn new(object: Sym, property: Property) -> Self {
        Self { object, property }
    }
}

/// A closed interval `[min, max]` of a quantity, SI units.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Interval {
    /// Lower bound (may be `-inf`).
    pub min: f64,
    /// Upper bound (may be `+inf`).
    pub max: f64,
}

impl Interval {
    /// `[min, max]`.
    pub const fn new(min: f64, max: f64) -> Self {
        Self { min, max }
    }

    /// `[value - tolerance, value + tolerance]`.
    pub const fn around(value: f64, tolerance: f64) -> Self {
        Self::new(value - tolerance, value + tolerance)
    }

    /// `[min, +inf]`.
    pub const fn at_least(min: f64) -> Self {
        Self::new(min, f64::INFINITY)
    }

    /// `[-inf, max]`.
    pub const fn at_most(max: f64) -> Self {
        Self::new(f64::NEG_INFINITY, max)
    }

    /// Whether `value` lies in the interval.
    pub fn contains(&self, value: f64) -> bool {
        self.min <= value && value <= self.max
    }

    /// Whether no value lies in the interval (or a bound is NaN).
    pub fn is_empty(&self) -> bool {
        !matches!(self.min.partial_cmp(&self.max), Some(std::cmp::Ordering::Less | std::cmp::Ordering::Equal))
    }

    /// The intersection of two intervals (possibly empty).
    pub fn intersect(&self, other: &Interval) -> Interval {
        Interval::new(self.min.max(other.min), self.max.min(other.max))
    }
}

/// A quantity the path planner can measure.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantity {
    /// A property of an object: `r.speed`, `r.heading`.
    Property(PropertyRef),
    /// `distance(a.pos, b.pos)`, metres.
    Distance(PropertyRef, PropertyRef),
    /// `angle(a.pos, b.pos, a.heading)`: the bearing of `b` seen from `a`, relative to the
    /// heading, radians in `(-pi, pi]`, counter-clockwise positive (`+90 deg`: on the left).
    Angle {
        /// The observer's position.
        from: PropertyRef,
        /// The target's position.
        to: PropertyRef,
        /// The observer's heading.
        heading: PropertyRef,
    },
    /// The duration of the action (a global property), seconds.
    Duration,
}

/// The rule a constraint applies to its quantity.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Rule {
    /// The quantity lies in the interval (`in 10.0..=20.0`, `>= 10.0`, `== 90 deg`).
    In(Interval),
    /// The quantity equals another one within a tolerance (`r.speed == r.max_speed`).
    Equals(Quantity, f64),
    /// The quantity stays constant while the action runs (behaviour only).
    Constant,
}

/// One geometric precondition: a rule applied to a quantity.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Constraint {
    /// What is measured.
    pub quantity: Quantity,
    /// What must hold of it.
    pub rule: Rule,
}

impl Constraint {
    /// `quantity in interval`.
    pub const fn within(quantity: Quantity, interval: Interval) -> Self {
        Self { quantity, rule: Rule::In(interval) }
    }

    /// `lhs == rhs` within `tolerance`.
    pub const fn equals(lhs: Quantity, rhs: Quantity, tolerance: f64) -> Self {
        Self { quantity: lhs, rule: Rule::Equals(rhs, tolerance) }
    }

    /// `constant(quantity)`.
    pub const fn constant(quantity: Quantity) -> Self {
        Self { quantity, rule: Rule::Constant }
    }

    /// `duration(seconds)`.
    pub const fn duration(seconds: f64) -> Self {
        Self::within(Quantity::Duration, Interval::new(seconds, seconds))
    }

    /// `position(robot) == position(place)`: the robot reaches the place.
    pub const fn reach(robot: Sym, place: Sym) -> Self {
        Self::within(
            Quantity::Distance(
                PropertyRef::new(robot, Property::Position),
                PropertyRef::new(place, Property::Position),
            ),
            Interval::new(0.0, 0.0),
        )
    }
}

impl Constraint {
    /// The constraint in the domain language's own syntax, with each object named by
    /// `name`: `distance(r1.pos, A.pos) in 10..=20 m`, `r1.speed <= 0.5 m/s`,
    /// `angle(r1.pos, A.pos, r1.heading) == 90 deg +- 5 deg`, `duration(10 s)`.
    pub fn display_with<F: Fn(Sym) -> String>(&self, name: F) -> impl fmt::Display + use<F> {
        DisplayConstraint { constraint: *self, name }
    }

    /// The constraint with the problem's object names (see [`Constraint::display_with`]).
    pub fn display<'a>(&self, objects: &'a crate::symbol::Objects) -> impl fmt::Display + use<'a> {
        self.display_with(move |s| objects.name(s).to_owned())
    }
}

/// The unit a quantity is written in, and the factor from SI to it.
fn unit_of(q: &Quantity) -> (&'static str, f64) {
    match q {
        Quantity::Property(p) => p.property.dim().shown(),
        Quantity::Distance(..) => Dim::Length.shown(),
        Quantity::Angle { .. } => Dim::Angle.shown(),
        Quantity::Duration => Dim::Time.shown(),
    }
}

/// A number as a person writes it, for messages: at most six decimals, no trailing
/// zeros, no `-0` (`number(90.00000000000001) == "90"`, `number(-0.0) == "0"`).
pub fn number(v: f64) -> String {
    if !v.is_finite() {
        return v.to_string();
    }
    let s = format!("{v:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".to_owned() } else { s.to_owned() }
}

struct DisplayConstraint<F> {
    constraint: Constraint,
    name: F,
}

impl<F: Fn(Sym) -> String> DisplayConstraint<F> {
    fn property(&self, f: &mut fmt::Formatter<'_>, p: &PropertyRef) -> fmt::Result {
        write!(f, "{}.{}", (self.name)(p.object), p.property.name())
    }

    fn quantity(&self, f: &mut fmt::Formatter<'_>, q: &Quantity) -> fmt::Result {
        match q {
            Quantity::Property(p) => self.property(f, p),
            Quantity::Distance(a, b) => {
                f.write_str("distance(")?;
                self.property(f, a)?;
                f.write_str(", ")?;
                self.property(f, b)?;
                f.write_str(")")
            }
            Quantity::Angle { from, to, heading } => {
                f.write_str("angle(")?;
                self.property(f, from)?;
                f.write_str(", ")?;
                self.property(f, to)?;
                f.write_str(", ")?;
                self.property(f, heading)?;
                f.write_str(")")
            }
            Quantity::Duration => f.write_str("duration"),
        }
    }
}

impl<F: Fn(Sym) -> String> fmt::Display for DisplayConstraint<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let c = &self.constraint;
        let (unit, k) = unit_of(&c.quantity);
        let v = |x: f64| format!("{}{unit}", number(x * k));
        match c.rule {
            Rule::In(i) if c.quantity == Quantity::Duration && i.min == i.max => {
                write!(f, "duration({})", v(i.min))
            }
            Rule::In(i) => {
                self.quantity(f, &c.quantity)?;
                match (i.min.is_finite(), i.max.is_finite()) {
                    _ if i.min == i.max => write!(f, " == {}", v(i.min)),
                    (true, true) => write!(f, " in {}..={}{unit}", number(i.min * k), number(i.max * k)),
                    (true, false) => write!(f, " >= {}", v(i.min)),
                    (false, true) => write!(f, " <= {}", v(i.max)),
                    (false, false) => f.write_str(" in .."),
                }
            }
            Rule::Equals(other, tolerance) => {
                self.quantity(f, &c.quantity)?;
                f.write_str(" == ")?;
                self.quantity(f, &other)?;
                if tolerance != 0.0 { write!(f, " +- {}", v(tolerance)) } else { Ok(()) }
            }
            Rule::Constant => {
                f.write_str("constant(")?;
                self.quantity(f, &c.quantity)?;
                f.write_str(")")
            }
        }
    }
}

impl fmt::Display for PropertyRef {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "#{}.{}", self.object.0, self.property.name())
    }
}

/// Hashes constraints by the bits of their numbers, so that identical questions to the
/// path planner can be recognised (`f64` is not `Hash`).
pub(crate) fn hash_constraints(constraints: &[Constraint], state: &mut impl std::hash::Hasher) {
    use std::hash::Hash;
    fn quantity(q: &Quantity, state: &mut impl std::hash::Hasher) {
        match q {
            Quantity::Property(p) => (0u8, p).hash(state),
            Quantity::Distance(a, b) => (1u8, a, b).hash(state),
            Quantity::Angle { from, to, heading } => (2u8, from, to, heading).hash(state),
            Quantity::Duration => 3u8.hash(state),
        }
    }
    constraints.len().hash(state);
    for c in constraints {
        quantity(&c.quantity, state);
        match &c.rule {
            Rule::In(i) => (0u8, i.min.to_bits(), i.max.to_bits()).hash(state),
            Rule::Equals(q, tolerance) => {
                (1u8, tolerance.to_bits()).hash(state);
                quantity(q, state);
            }
            Rule::Constant => 2u8.hash(state),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn intervals() {
        let a = Interval::new(10.0, 20.0);
        assert!(a.contains(10.0) && a.contains(20.0) && !a.contains(20.1));
        assert!(Interval::new(20.0, 10.0).is_empty());
        assert!(Interval::new(f64::NAN, 1.0).is_empty());
        assert!(a.intersect(&Interval::at_least(15.0)).contains(17.0));
        assert!(a.intersect(&Interval::at_most(5.0)).is_empty());
    }

    #[test]
    fn constraints_read_as_written() {
        let r = PropertyRef::new(Sym(0), Property::Position);
        let o = PropertyRef::new(Sym(1), Property::Position);
        let h = PropertyRef::new(Sym(0), Property::Heading);
        let speed = Quantity::Property(PropertyRef::new(Sym(0), Property::Speed));
        let names = |s: Sym| ["r1", "A"][s.index()].to_owned();
        let show = |c: Constraint| c.display_with(names).to_string();
        assert_eq!(
            show(Constraint::within(Quantity::Distance(r, o), Interval::new(10.0, 20.0))),
            "distance(r1.pos, A.pos) in 10..=20 m"
        );
        assert_eq!(show(Constraint::within(speed, Interval::at_most(0.5))), "r1.speed <= 0.5 m/s");
        assert_eq!(show(Constraint::within(speed, Interval::at_least(-0.0))), "r1.speed >= 0 m/s");
        let bearing = Quantity::Angle { from: r, to: o, heading: h };
        assert_eq!(
            show(Constraint::within(bearing, Interval::around(90f64.to_radians(), 5f64.to_radians()))),
            "angle(r1.pos, A.pos, r1.heading) in 85..=95 deg"
        );
        assert_eq!(show(Constraint::duration(10.0)), "duration(10 s)");
        assert_eq!(show(Constraint::constant(Quantity::Property(h))), "constant(r1.heading)");
        let max = Quantity::Property(PropertyRef::new(Sym(0), Property::MaxSpeed));
        assert_eq!(show(Constraint::equals(speed, max, 0.0)), "r1.speed == r1.max_speed");
        assert_eq!(show(Constraint::reach(Sym(0), Sym(1))), "distance(r1.pos, A.pos) == 0 m");
    }
}
