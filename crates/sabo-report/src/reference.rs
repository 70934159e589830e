//! The classical earth-pressure coefficients a measured K is read against:
//! Jaky's at-rest `K0`, Rankine's active and passive `Ka`, `Kp`, and
//! Coulomb's active `Ka` with wall friction, from the fill's friction
//! angle `phi` and the wall friction angle `delta`.
//!
//! Where the angles come from ([`Reference::of`]): the scenario's
//! `reference` field when the user knows them (e.g. from `sabo repose`,
//! which measures the fill's angle of repose, or from laboratory tests);
//! otherwise `phi = atan(mu)` of the particle material's contact friction
//! and `delta = atan(mu_w)` of the side walls' contact friction (the
//! smaller of the particle's and the wall material's coefficient, eq. 18).
//! The fallback is the contacts' friction, not the fill's: discs and
//! ellipses without rolling resistance form an assembly weaker than its
//! contacts (the verification measures the discs' angle of repose at
//! about 14 deg against `atan(0.577) = 30 deg`), so each angle says its
//! source.

use serde::Serialize;

use crate::record::RunFacts;

/// The source of an angle given by the scenario's `reference` field.
pub const SOURCE_SCENARIO: &str = "scenario reference";
/// The source of the fallback friction angle `atan(mu)` of the particle
/// material.
pub const SOURCE_CONTACT: &str = "contact friction, not the fill's";
/// The source of the fallback wall friction angle `atan(mu_w)` of the side
/// walls' contacts.
pub const SOURCE_WALL_CONTACT: &str = "contact friction at the side walls";

/// Jaky's coefficient of earth pressure at rest, `K0 = 1 - sin phi`
/// (Jaky 1944; Das, *Principles of Geotechnical Engineering*, eq. for the
/// at-rest coefficient of normally consolidated sand). `phi` in radians.
pub fn jaky_k0(phi: f64) -> f64 {
    1.0 - phi.sin()
}

/// Rankine's active coefficient for a vertical smooth wall and horizontal
/// backfill, `Ka = tan^2(45 deg - phi/2)` (Rankine 1857; Das, *Principles
/// of Geotechnical Engineering*, Rankine active pressure). `phi` in
/// radians.
pub fn rankine_ka(phi: f64) -> f64 {
    (std::f64::consts::FRAC_PI_4 - phi / 2.0).tan().powi(2)
}

/// Rankine's passive coefficient, `Kp = tan^2(45 deg + phi/2)` (Rankine
/// 1857; Das, *Principles of Geotechnical Engineering*, Rankine passive
/// pressure). `phi` in radians.
pub fn rankine_kp(phi: f64) -> f64 {
    (std::f64::consts::FRAC_PI_4 + phi / 2.0).tan().powi(2)
}

/// Coulomb's active coefficient for a vertical wall (`alpha = 90 deg`),
/// horizontal backfill (`beta = 0`) and wall friction `delta` (Coulomb
/// 1776; Das, *Principles of Geotechnical Engineering*, Coulomb's active
/// pressure with `alpha = 90 deg`, `beta = 0`):
///
/// `Ka = cos^2 phi / (cos delta (1 + sqrt(sin(phi + delta) sin phi / cos delta))^2)`.
///
/// With `delta = 0` it is Rankine's `Ka`. Angles in radians.
pub fn coulomb_ka(phi: f64, delta: f64) -> f64 {
    let root = ((phi + delta).sin() * phi.sin() / delta.cos()).max(0.0).sqrt();
    phi.cos().powi(2) / (delta.cos() * (1.0 + root).powi(2))
}

/// The reference coefficients of a run: `summary.json`'s `reference`
/// block (docs/outputs.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Reference {
    /// The fill's friction angle `phi` (degrees).
    pub friction_angle_deg: f64,
    /// Where `phi` comes from: [`SOURCE_SCENARIO`] or [`SOURCE_CONTACT`].
    pub friction_angle_source: &'static str,
    /// The wall friction angle `delta` (degrees).
    pub wall_friction_angle_deg: f64,
    /// Where `delta` comes from: [`SOURCE_SCENARIO`] or
    /// [`SOURCE_WALL_CONTACT`].
    pub wall_friction_source: &'static str,
    /// Jaky's `K0 = 1 - sin phi` ([`jaky_k0`]).
    pub k0_jaky: f64,
    /// Rankine's `Ka = tan^2(45 - phi/2)` ([`rankine_ka`]).
    pub ka_rankine: f64,
    /// Rankine's `Kp = tan^2(45 + phi/2)` ([`rankine_kp`]).
    pub kp_rankine: f64,
    /// Coulomb's `Ka` for a vertical wall, horizontal backfill and wall
    /// friction `delta` ([`coulomb_ka`]).
    pub ka_coulomb: f64,
}

impl Reference {
    /// The coefficients of `phi` and `delta` (radians) with their sources.
    pub fn new(phi: f64, phi_source: &'static str, delta: f64, delta_source: &'static str) -> Self {
        Self {
            friction_angle_deg: phi.to_degrees(),
            friction_angle_source: phi_source,
            wall_friction_angle_deg: delta.to_degrees(),
            wall_friction_source: delta_source,
            k0_jaky: jaky_k0(phi),
            ka_rankine: rankine_ka(phi),
            kp_rankine: rankine_kp(phi),
            ka_coulomb: coulomb_ka(phi, delta),
        }
    }

    /// The coefficients of a run: each angle from the scenario's
    /// `reference` field where it gives one, else from the contacts'
    /// friction (`atan mu` of the particle material, `atan mu_w` of the
    /// side walls' contacts).
    pub fn of(facts: &RunFacts) -> Self {
        let (phi, phi_source) = match facts.reference_friction_angle_rad {
            Some(phi) => (phi, SOURCE_SCENARIO),
            None => (facts.friction.atan(), SOURCE_CONTACT),
        };
        let (delta, delta_source) = match facts.reference_wall_friction_angle_rad {
            Some(delta) => (delta, SOURCE_SCENARIO),
            None => (facts.wall_friction.atan(), SOURCE_WALL_CONTACT),
        };
        Self::new(phi, phi_source, delta, delta_source)
    }

    /// The lines a wall-pressure figure draws, `(label, K)`: `K0` and the
    /// Coulomb and Rankine `Ka` (`Kp` is left to [`Reference::kp_rankine`]:
    /// at about 3 it is off the scale of a fill at rest).
    pub fn lines(&self) -> [(String, f64); 3] {
        [
            (format!("Jaky K0 = {:.3}", self.k0_jaky), self.k0_jaky),
            (format!("Rankine Ka = {:.3}", self.ka_rankine), self.ka_rankine),
            (format!("Coulomb Ka = {:.3}", self.ka_coulomb), self.ka_coulomb),
        ]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coulomb's `Ka` grows as `phi` falls and falls as `delta` grows, the
    /// signs of its partial derivatives (Das: wall friction lowers the
    /// active thrust).
    #[test]
    fn coulomb_is_monotone() {
        let d = 20f64.to_radians();
        assert!(coulomb_ka(25f64.to_radians(), d) > coulomb_ka(35f64.to_radians(), d));
        let p = 30f64.to_radians();
        assert!(coulomb_ka(p, 10f64.to_radians()) > coulomb_ka(p, 20f64.to_radians()));
    }
}
