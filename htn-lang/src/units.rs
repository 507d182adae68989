//! Dimensions and units of the geometric vocabulary. Values are SI (metres, radians,
//! seconds, metres per second); the domain language converts `90 deg` or `10 ms` to SI
//! at compile time with [`unit`].

use std::fmt;

/// The dimension of a quantity or a value.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dim {
    /// Metres.
    Length,
    /// Radians.
    Angle,
    /// Seconds.
    Time,
    /// Metres per second.
    Speed,
    /// A point of the plane (`x.pos`): not a number.
    Position,
}

impl Dim {
    /// "a length", "an angle", ...
    pub fn article(self) -> &'static str {
        match self {
            Dim::Length => "a length",
            Dim::Angle => "an angle",
            Dim::Time => "a duration",
            Dim::Speed => "a speed",
            Dim::Position => "a position",
        }
    }

    /// The units of this dimension, for messages.
    pub fn units(self) -> &'static str {
        match self {
            Dim::Length => "`m` (the default), `km`, `cm`, `mm`",
            Dim::Angle => "`deg` or `rad` (required)",
            Dim::Time => "`s` (the default), `ms`, `min`, `h`",
            Dim::Speed => "`m/s` (the default), `km/h`",
            Dim::Position => "none",
        }
    }

    /// The unit a value of this dimension is shown in, as a suffix (` deg`), and the
    /// factor from SI to it: what messages and displays of constraints write.
    pub fn shown(self) -> (&'static str, f64) {
        match self {
            Dim::Length => (" m", 1.0),
            Dim::Angle => (" deg", 180.0 / std::f64::consts::PI),
            Dim::Time => (" s", 1.0),
            Dim::Speed => (" m/s", 1.0),
            Dim::Position => ("", 1.0),
        }
    }

    /// Whether a bare number is read in this dimension's SI unit (angles need a unit).
    pub fn bare_allowed(self) -> bool {
        !matches!(self, Dim::Angle)
    }
}

impl fmt::Display for Dim {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.article())
    }
}

/// The dimension and SI factor of a unit.
pub fn unit(name: &str) -> Option<(Dim, f64)> {
    Some(match name {
        "m" => (Dim::Length, 1.0),
        "km" => (Dim::Length, 1000.0),
        "cm" => (Dim::Length, 0.01),
        "mm" => (Dim::Length, 0.001),
        "deg" => (Dim::Angle, std::f64::consts::PI / 180.0),
        "rad" => (Dim::Angle, 1.0),
        "s" => (Dim::Time, 1.0),
        "ms" => (Dim::Time, 0.001),
        "min" => (Dim::Time, 60.0),
        "h" => (Dim::Time, 3600.0),
        "m/s" => (Dim::Speed, 1.0),
        "km/h" => (Dim::Speed, 1000.0 / 3600.0),
        _ => return None,
    })
}

/// Every unit, for messages.
pub const UNITS: &str = "m, km, cm, mm, deg, rad, s, ms, min, h, m/s, km/h";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn units_convert_to_si() {
        let (d, f) = unit("deg").unwrap();
        assert_eq!(d, Dim::Angle);
        assert!((90.0 * f - std::f64::consts::FRAC_PI_2).abs() < 1e-12);
        assert_eq!(unit("km/h").unwrap().0, Dim::Speed);
        assert_eq!(unit("furlong"), None);
        assert!(!Dim::Angle.bare_allowed() && Dim::Length.bare_allowed());
    }
}
