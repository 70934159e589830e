//! Unit conversions between the paper's units and SI (docs/physics.md, Conventions:
//! 1 kgf = 9.80665 N).

/// Standard gravity (m/s^2), the definition of the kilogram-force.
pub const STANDARD_GRAVITY: f64 = 9.80665;

/// One kgf/cm^2 in Pa: 9.80665 N / 1e-4 m^2.
pub(crate) const KGF_PER_CM2_IN_PA: f64 = STANDARD_GRAVITY / 1e-4;
