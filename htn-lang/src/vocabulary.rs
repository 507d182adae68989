//! The names of the common vocabulary of the two planners: the concepts a geometric
//! object may be and the properties they have, as the domain language spells them.
//! What constrains them (quantities, intervals, rules) is `htn_core::vocabulary`.

use crate::units::Dim;

/// What a geometric object is, for the path planner.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Concept {
    /// A mobile agent: has a position, a heading, a speed and a maximum speed.
    Robot,
    /// A point of interest (an objective, a waypoint): has a position.
    Place,
    /// An area (a zone to sweep): has a position (its representative point).
    Zone,
}

impl Concept {
    /// Every concept, in the order the domain language lists them.
    pub const ALL: [Concept; 3] = [Concept::Robot, Concept::Place, Concept::Zone];

    /// Whether objects of this concept have `property`.
    pub const fn has(self, property: Property) -> bool {
        match self {
            Concept::Robot => true,
            Concept::Place | Concept::Zone => matches!(property, Property::Position),
        }
    }

    /// The concept's name in the domain language.
    pub const fn name(self) -> &'static str {
        match self {
            Concept::Robot => "robot",
            Concept::Place => "place",
            Concept::Zone => "zone",
        }
    }

    /// The concept called `name` in the domain language.
    pub fn named(name: &str) -> Option<Concept> {
        Concept::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// A property of a concept (`r.pos`, `r.heading`, ...).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
pub enum Property {
    /// `pos`: a point in the plane.
    Position,
    /// `heading`: an angle, radians, counter-clockwise from +x.
    Heading,
    /// `speed`: metres per second.
    Speed,
    /// `max_speed`: metres per second.
    MaxSpeed,
}

impl Property {
    /// Every property, in the order the domain language lists them.
    pub const ALL: [Property; 4] =
        [Property::Position, Property::Heading, Property::Speed, Property::MaxSpeed];

    /// The property's name in the domain language (`pos`, `heading`, ...).
    pub const fn name(self) -> &'static str {
        match self {
            Property::Position => "pos",
            Property::Heading => "heading",
            Property::Speed => "speed",
            Property::MaxSpeed => "max_speed",
        }
    }

    /// The property called `name` in the domain language.
    pub fn named(name: &str) -> Option<Property> {
        Property::ALL.into_iter().find(|p| p.name() == name)
    }

    /// What the property measures.
    pub const fn dim(self) -> Dim {
        match self {
            Property::Position => Dim::Position,
            Property::Heading => Dim::Angle,
            Property::Speed | Property::MaxSpeed => Dim::Speed,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn concepts_have_properties() {
        assert!(Concept::Robot.has(Property::MaxSpeed));
        assert!(Concept::Zone.has(Property::Position));
        assert!(!Concept::Place.has(Property::Heading));
        assert_eq!(Property::named("max_speed"), Some(Property::MaxSpeed));
        assert_eq!(Property::named("poss"), None);
        assert_eq!(Concept::named("zone"), Some(Concept::Zone));
        assert_eq!(Property::Heading.dim(), Dim::Angle);
    }
}
