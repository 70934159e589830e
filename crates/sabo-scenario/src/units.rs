//! Quantities with units: every dimensional value in a scenario is a string
//! of a number and a unit, such as `"7 cm"`, `"2.69 gf/cm^3"`, `"750
//! kgf/cm^2"`, `"90 deg"` or `"1e-4 s"` (docs/physics.md, Conventions: SI inside,
//! the paper's units accepted at the boundary, 1 kgf = 9.80665 N).
//!
//! A bare number for a dimensional value is an error, never a guess. A unit
//! of the wrong dimension is an error naming the units the field allows. The
//! conversion happens when the file is read; a [`Quantity`] holds the SI
//! value only and is written back in the SI unit of its dimension, so a
//! resolved scenario reads as SI throughout.

use std::fmt;
use std::marker::PhantomData;

use sabo_core::units::STANDARD_GRAVITY;
use serde::de::{self, Visitor};
use serde::{Deserialize, Deserializer, Serialize, Serializer};

/// A physical dimension a scenario value can have.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Dimension {
    /// Length (SI unit m).
    Length,
    /// Mass density (kg/m^3).
    Density,
    /// Pressure or modulus (Pa).
    Pressure,
    /// Time (s).
    Time,
    /// Plane angle (rad).
    Angle,
    /// Speed (m/s).
    Velocity,
    /// Angular velocity (rad/s).
    AngularVelocity,
    /// Acceleration (m/s^2).
    Acceleration,
    /// Spring stiffness, force per length (N/m).
    Stiffness,
    /// Force (N).
    Force,
}

/// One kilogram-force in newtons (the definition: standard gravity).
const KGF: f64 = STANDARD_GRAVITY;

impl Dimension {
    /// Every dimension, for looking up which one a unit belongs to.
    pub(crate) const ALL: [Dimension; 10] = [
        Dimension::Length,
        Dimension::Density,
        Dimension::Pressure,
        Dimension::Time,
        Dimension::Angle,
        Dimension::Velocity,
        Dimension::AngularVelocity,
        Dimension::Acceleration,
        Dimension::Stiffness,
        Dimension::Force,
    ];

    /// The name of the dimension in words ("length", "density", ...).
    pub fn name(self) -> &'static str {
        match self {
            Dimension::Length => "length",
            Dimension::Density => "density",
            Dimension::Pressure => "pressure",
            Dimension::Time => "time",
            Dimension::Angle => "angle",
            Dimension::Velocity => "velocity",
            Dimension::AngularVelocity => "angular velocity",
            Dimension::Acceleration => "acceleration",
            Dimension::Stiffness => "stiffness",
            Dimension::Force => "force",
        }
    }

    /// The SI unit the value is stored and written in.
    pub(crate) fn si_unit(self) -> &'static str {
        self.units()[0].0
    }

    /// The units accepted for this dimension, with the factor that converts
    /// a value in that unit to SI. The first is the SI unit.
    pub fn units(self) -> &'static [(&'static str, f64)] {
        match self {
            Dimension::Length => &[("m", 1.0), ("cm", 1e-2), ("mm", 1e-3), ("um", 1e-6), ("km", 1e3)],
            Dimension::Density => &[
                ("kg/m^3", 1.0),
                ("g/cm^3", 1e3),
                // The paper's unit: grams-force per cubic centimetre, read
                // as the mass density of 1 g/cm^3 (a weight density of 1
                // gf/cm^3 is the mass density 1 g/cm^3 under standard
                // gravity), docs/physics.md, Conventions.
                ("gf/cm^3", 1e3),
                ("t/m^3", 1e3),
            ],
            Dimension::Pressure => &[
                ("Pa", 1.0),
                ("kPa", 1e3),
                ("MPa", 1e6),
                ("GPa", 1e9),
                ("N/m^2", 1.0),
                ("kN/m^2", 1e3),
                ("N/mm^2", 1e6),
                ("kgf/cm^2", KGF / 1e-4),
                ("tf/m^2", 1e3 * KGF),
            ],
            Dimension::Time => &[("s", 1.0), ("ms", 1e-3), ("us", 1e-6), ("min", 60.0)],
            Dimension::Angle => &[("rad", 1.0), ("deg", std::f64::consts::PI / 180.0)],
            Dimension::Velocity => &[("m/s", 1.0), ("cm/s", 1e-2), ("mm/s", 1e-3)],
            Dimension::AngularVelocity => &[("rad/s", 1.0), ("deg/s", std::f64::consts::PI / 180.0)],
            Dimension::Acceleration => &[("m/s^2", 1.0), ("cm/s^2", 1e-2)],
            Dimension::Stiffness => &[
                ("N/m", 1.0),
                ("kN/m", 1e3),
                ("MN/m", 1e6),
                ("N/mm", 1e3),
                ("kgf/cm", KGF / 1e-2),
                ("kgf/m", KGF),
            ],
            Dimension::Force => &[("N", 1.0), ("kN", 1e3), ("MN", 1e6), ("kgf", KGF), ("tf", 1e3 * KGF)],
        }
    }

    /// The accepted units as a comma-separated list, for messages.
    pub(crate) fn unit_list(self) -> String {
        self.units().iter().map(|(u, _)| *u).collect::<Vec<_>>().join(", ")
    }

    /// The conversion factor of `unit` to SI, if it is a unit of this
    /// dimension.
    pub fn factor(self, unit: &str) -> Option<f64> {
        self.units().iter().find(|(u, _)| *u == unit).map(|(_, f)| *f)
    }
}

/// Why a quantity string was rejected.
#[derive(Clone, Debug, PartialEq)]
pub struct UnitError(pub String);

impl fmt::Display for UnitError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for UnitError {}

/// Splits `"7.5e-2 cm"` into the number's text and the unit's text.
fn split_number(s: &str) -> (&str, &str) {
    let b = s.as_bytes();
    let mut i = 0;
    if i < b.len() && (b[i] == b'+' || b[i] == b'-') {
        i += 1;
    }
    while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
        i += 1;
    }
    // An exponent only if digits follow it ("1e-4 s", not "1 e").
    if i < b.len() && (b[i] == b'e' || b[i] == b'E') {
        let mut j = i + 1;
        if j < b.len() && (b[j] == b'+' || b[j] == b'-') {
            j += 1;
        }
        if j < b.len() && b[j].is_ascii_digit() {
            while j < b.len() && b[j].is_ascii_digit() {
                j += 1;
            }
            i = j;
        }
    }
    (&s[..i], s[i..].trim())
}

/// Parses `text` as a quantity of dimension `dim` and returns its SI value.
///
/// Accepted: a decimal number (sign, digits, point, exponent), optional
/// spaces, then one of the dimension's units ([`Dimension::units`]),
/// e.g. `"750 kgf/cm^2"`. The value must be finite.
pub(crate) fn parse_quantity(text: &str, dim: Dimension) -> Result<f64, UnitError> {
    let allowed = || {
        format!(
            "allowed: a number and one of the {} units {}",
            dim.name(),
            dim.unit_list()
        )
    };
    let s = text.trim();
    let (num, unit) = split_number(s);
    let value: f64 = match num.parse() {
        Ok(v) => v,
        Err(_) => {
            return Err(UnitError(format!(
                "`{text}` does not start with a number; {}, e.g. \"1.5 {}\"",
                allowed(),
                dim.si_unit()
            )));
        }
    };
    if unit.is_empty() {
        return Err(UnitError(format!(
            "`{text}` has no unit (a bare number is not read as SI); {}, e.g. \"{num} {}\"",
            allowed(),
            dim.si_unit()
        )));
    }
    let Some(factor) = dim.factor(unit) else {
        let other = Dimension::ALL.iter().find(|d| d.factor(unit).is_some());
        let what = match other {
            Some(d) => format!("`{unit}` is a unit of {}, not of {}", d.name(), dim.name()),
            None => format!("`{unit}` is not a known unit"),
        };
        return Err(UnitError(format!("`{text}`: {what}; {}", allowed())));
    };
    let si = value * factor;
    if !si.is_finite() {
        return Err(UnitError(format!("`{text}` is not a finite number; {}", allowed())));
    }
    Ok(si)
}

/// Formats an SI value so that parsing it back gives the same `f64`
/// (Rust's shortest round-trip formatting), in plain notation for ordinary
/// magnitudes and in exponent notation for very small or large ones.
pub(crate) fn format_number(v: f64) -> String {
    let a = v.abs();
    if a != 0.0 && !(1e-4..1e9).contains(&a) {
        format!("{v:e}")
    } else {
        format!("{v}")
    }
}

/// Formats a computed number for a message: four significant digits,
/// trailing zeros dropped (`0.07`, `1.702e-4`). Not for writing values
/// back (see `format_number`).
pub fn short(v: f64) -> String {
    let a = v.abs();
    if v == 0.0 || !v.is_finite() {
        return format!("{v}");
    }
    if (1e-3..1e5).contains(&a) {
        let decimals = (3 - a.log10().floor() as i32).max(0) as usize;
        let s = format!("{v:.decimals$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{v:.3e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.')),
            _ => s,
        }
    }
}

/// A marker type naming a [`Dimension`] for [`Quantity`].
pub trait Dim: Clone + Copy + fmt::Debug + PartialEq + Default {
    /// The dimension.
    const DIMENSION: Dimension;
}

macro_rules! dims {
    ($($(#[$doc:meta])* $marker:ident => $variant:ident, $alias:ident;)*) => {
        /// Marker types of the dimensions.
        pub mod dim {
            $(
                $(#[$doc])*
                #[derive(Clone, Copy, Debug, PartialEq, Default)]
                pub struct $marker;
                impl super::Dim for $marker {
                    const DIMENSION: super::Dimension = super::Dimension::$variant;
                }
            )*
        }
        $(
            $(#[$doc])*
            pub type $alias = Quantity<dim::$marker>;
        )*
    };
}

dims! {
    /// A length (m).
    Length => Length, Length;
    /// A mass density (kg/m^3).
    Density => Density, Density;
    /// A pressure or elastic modulus (Pa).
    Pressure => Pressure, Pressure;
    /// A duration or time (s).
    Time => Time, Time;
    /// A plane angle (rad).
    Angle => Angle, Angle;
    /// A speed or velocity component (m/s).
    Velocity => Velocity, Velocity;
    /// An angular velocity (rad/s).
    AngularVelocity => AngularVelocity, AngularVelocity;
    /// An acceleration (m/s^2).
    Acceleration => Acceleration, Acceleration;
    /// A spring stiffness (N/m).
    Stiffness => Stiffness, Stiffness;
    /// A force (N).
    Force => Force, Force;
}

/// A value of dimension `D`, held in SI. Read from a string with a unit,
/// written as a string in the SI unit.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Quantity<D: Dim> {
    si: f64,
    _dim: PhantomData<D>,
}

impl<D: Dim> Quantity<D> {
    /// A quantity from its SI value.
    pub fn from_si(si: f64) -> Self {
        Self { si, _dim: PhantomData }
    }

    /// The SI value.
    pub fn si(self) -> f64 {
        self.si
    }

    /// Parses a quantity string (see `parse_quantity`).
    pub fn parse(text: &str) -> Result<Self, UnitError> {
        parse_quantity(text, D::DIMENSION).map(Self::from_si)
    }
}

impl<D: Dim> fmt::Display for Quantity<D> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} {}", format_number(self.si), D::DIMENSION.si_unit())
    }
}

impl<D: Dim> Serialize for Quantity<D> {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.to_string())
    }
}

struct QuantityVisitor<D>(PhantomData<D>);

impl<D: Dim> QuantityVisitor<D> {
    fn bare<E: de::Error>(v: impl fmt::Display) -> E {
        let d = D::DIMENSION;
        E::custom(format!(
            "the number {v} has no unit (a bare number is not read as SI); allowed: a string of a number and \
             one of the {} units {}, e.g. \"{v} {}\"",
            d.name(),
            d.unit_list(),
            d.si_unit()
        ))
    }
}

impl<'de, D: Dim> Visitor<'de> for QuantityVisitor<D> {
    type Value = Quantity<D>;

    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = D::DIMENSION;
        write!(
            f,
            "a {} as a string with a unit ({}), e.g. \"1 {}\"",
            d.name(),
            d.unit_list(),
            d.si_unit()
        )
    }

    fn visit_str<E: de::Error>(self, v: &str) -> Result<Self::Value, E> {
        Quantity::parse(v).map_err(|e| E::custom(e.0))
    }

    fn visit_f64<E: de::Error>(self, v: f64) -> Result<Self::Value, E> {
        Err(Self::bare(v))
    }

    fn visit_i64<E: de::Error>(self, v: i64) -> Result<Self::Value, E> {
        Err(Self::bare(v))
    }

    fn visit_u64<E: de::Error>(self, v: u64) -> Result<Self::Value, E> {
        Err(Self::bare(v))
    }

    fn visit_i128<E: de::Error>(self, v: i128) -> Result<Self::Value, E> {
        Err(Self::bare(v))
    }

    fn visit_u128<E: de::Error>(self, v: u128) -> Result<Self::Value, E> {
        Err(Self::bare(v))
    }
}

impl<'de, D: Dim> Deserialize<'de> for Quantity<D> {
    fn deserialize<De: Deserializer<'de>>(d: De) -> Result<Self, De::Error> {
        d.deserialize_any(QuantityVisitor(PhantomData))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn paper_units_convert_to_si() {
        assert_eq!(parse_quantity("2.69 gf/cm^3", Dimension::Density).unwrap(), 2690.0);
        let e = parse_quantity("750 kgf/cm^2", Dimension::Pressure).unwrap();
        assert!((e - 750.0 * 98066.5).abs() < 1e-6);
        assert!((parse_quantity("7 cm", Dimension::Length).unwrap() - 0.07).abs() < 1e-17);
        assert!((parse_quantity("90deg", Dimension::Angle).unwrap() - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert_eq!(parse_quantity("1e-4 s", Dimension::Time).unwrap(), 1e-4);
        assert_eq!(parse_quantity(" -3.5E+2 m ", Dimension::Length).unwrap(), -350.0);
    }

    #[test]
    fn bad_quantities_name_the_allowed_units() {
        let e = parse_quantity("7", Dimension::Length).unwrap_err().0;
        assert!(e.contains("no unit") && e.contains("m, cm, mm"), "{e}");
        let e = parse_quantity("7 cm", Dimension::Density).unwrap_err().0;
        assert!(
            e.contains("unit of length, not of density") && e.contains("gf/cm^3"),
            "{e}"
        );
        let e = parse_quantity("7 furlong", Dimension::Length).unwrap_err().0;
        assert!(e.contains("not a known unit"), "{e}");
        let e = parse_quantity("cm", Dimension::Length).unwrap_err().0;
        assert!(e.contains("does not start with a number"), "{e}");
        assert!(parse_quantity("1e400 m", Dimension::Length).is_err());
        assert!(parse_quantity("inf m", Dimension::Length).is_err());
        assert!(parse_quantity("NaN m", Dimension::Length).is_err());
        assert!(parse_quantity("", Dimension::Length).is_err());
    }

    #[test]
    fn short_numbers_for_messages() {
        assert_eq!(short(0.06999999999999999), "0.07");
        assert_eq!(short(1.7013686669129592e-4), "1.701e-4");
        assert_eq!(short(2.0), "2");
        assert_eq!(short(-12345.6), "-12346");
        assert_eq!(short(8.506843334564795e-4), "8.507e-4");
        assert_eq!(short(0.0), "0");
    }

    #[test]
    fn formatting_round_trips() {
        for v in [
            0.0,
            0.07,
            1e-4,
            7.35498750e7,
            1.0 / 3.0,
            -2.5e-12,
            6.02e23,
            f64::MIN_POSITIVE,
        ] {
            let s = format!("{} m", format_number(v));
            assert_eq!(parse_quantity(&s, Dimension::Length).unwrap(), v, "{s}");
        }
    }
}
