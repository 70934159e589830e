//! The plain data of a run that the report analyses: particles, contacts,
//! wall contacts, the walls' geometry and a few scenario facts.
//!
//! A [`RunRecord`] is built either from a live [`Simulation`]
//! ([`RunRecord::from_simulation`], at the end of a run) or from the files
//! of a results folder ([`crate::read_record`], for `sabo report
//! DIR`). Both give the same numbers bit for bit: the tables write every
//! `f64` in Rust's shortest round-trip form.

use glam::DVec2;
use sabo_core::Simulation;
use sabo_core::sabo_geom::Wall;

/// Scenario facts the analysis needs besides the bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct RunFacts {
    /// The scenario's name (titles, summary).
    pub scenario: String,
    /// Slab thickness `t` (m): forces are per this thickness.
    pub thickness_m: f64,
    /// Magnitude of gravity (m/s^2), acting along -y.
    pub gravity_m_per_s2: f64,
    /// The particle material's coefficient of friction `mu`; the friction
    /// angle is `phi = atan(mu)` (Jaky's `K0 = 1 - sin phi`).
    pub friction: f64,
    /// The coefficient of friction `mu_w` of the particles' contacts with
    /// the side walls (the smaller of the particle's and the walls'
    /// material's, eq. 18): the fallback wall friction angle `atan(mu_w)`
    /// of the reference coefficients ([`crate::reference`]).
    pub wall_friction: f64,
    /// The fill's friction angle given by the scenario's
    /// `reference.friction_angle` (rad; `None`: not given).
    pub reference_friction_angle_rad: Option<f64>,
    /// The wall friction angle given by the scenario's
    /// `reference.wall_friction_angle` (rad; `None`: not given).
    pub reference_wall_friction_angle_rad: Option<f64>,
    /// Bin height of the pressure profile and slice height of the stress
    /// profile (m); `None`: the mean equal-area particle diameter.
    pub pressure_bin_m: Option<f64>,
}

/// A wall of the frame, by name, in world order (the wall index of
/// [`WallContactRow::wall`]).
#[derive(Clone, Debug, PartialEq)]
pub struct WallGeometry {
    /// The wall's name (`bottom`, `left`, `right`, `top`, or its own).
    pub name: String,
    /// Its segment, with the unit normal pointing into the fill.
    pub segment: Wall,
    /// Taken away by a stage (`remove_walls`): it carries no load and the
    /// figures draw it dashed, where it was.
    pub removed: bool,
}

/// The horizontal extent `(lo, hi)` of `particles` (m), each taken as far
/// as its semi-major axis `a` from its centre (a bound for any angle);
/// `(inf, -inf)` without particles.
pub(crate) fn x_extent(particles: &[ParticleRow]) -> (f64, f64) {
    particles
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
            (lo.min(p.position.x - p.a_m), hi.max(p.position.x + p.a_m))
        })
}

/// One particle's state: a row of `particles.csv`.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ParticleRow {
    /// The particle's stable number `0..N`, its place in the scenario's
    /// list (sabo-core's `ParticleId`), whatever order the run kept the
    /// particles in.
    pub index: u32,
    /// Centre (m).
    pub position: DVec2,
    /// Orientation of the major axis against +x (rad, counter-clockwise).
    pub angle_rad: f64,
    /// Semi-major axis `a` (m).
    pub a_m: f64,
    /// Semi-minor axis `b` (m).
    pub b_m: f64,
    /// Velocity of the centre (m/s).
    pub velocity: DVec2,
    /// Angular velocity (rad/s).
    pub angular_velocity: f64,
    /// Resultant force of the last step (N).
    pub force: DVec2,
    /// Resultant moment of the last step (N m).
    pub moment: f64,
    /// Mass (kg, per thickness `t`).
    pub mass_kg: f64,
}

impl ParticleRow {
    /// Half the height of the particle's bounding box:
    /// `sqrt(a^2 sin^2 phi + b^2 cos^2 phi)`.
    pub(crate) fn half_height(&self) -> f64 {
        let (s, c) = self.angle_rad.sin_cos();
        (self.a_m * self.a_m * s * s + self.b_m * self.b_m * c * c).sqrt()
    }

    /// Equal-area diameter `2 sqrt(a b)` (m).
    pub fn diameter(&self) -> f64 {
        2.0 * (self.a_m * self.b_m).sqrt()
    }
}

/// One particle-particle contact: a row of `contacts.csv` (`i < j`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactRow {
    /// The particle with the smaller number ([`ParticleRow::index`]).
    pub i: u32,
    /// The other particle.
    pub j: u32,
    /// Contact point, the midpoint of the chord `P1 P2` (m).
    pub point: DVec2,
    /// Contact width `B = |P1 P2|` (m).
    pub width_m: f64,
    /// Angle of the chord `P1 P2` against +x (rad, in `(-pi, pi]`), the
    /// paper's contact angle (Fig. 2).
    pub omega_rad: f64,
    /// Unit normal from i towards j.
    pub normal: DVec2,
    /// Normal force `f_n` (N), positive in compression.
    pub normal_force_n: f64,
    /// Shear force `f_s` (N) along the chord.
    pub shear_force_n: f64,
    /// Force on i (N): `-f_n n - f_s t`; j gets the opposite.
    pub force_on_i: DVec2,
    /// Overlap depth (m), a diagnostic.
    pub overlap_m: f64,
}

/// One particle-wall contact: a row of `wall_contacts.csv`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContactRow {
    /// Index of the wall in [`RunRecord::walls`].
    pub wall: usize,
    /// The particle.
    pub particle: u32,
    /// Contact point (m), on the wall line.
    pub point: DVec2,
    /// Contact width (m).
    pub width_m: f64,
    /// Unit normal from the particle into the wall.
    pub normal: DVec2,
    /// Normal force `f_n` (N), positive in compression.
    pub normal_force_n: f64,
    /// Shear force `f_s` (N).
    pub shear_force_n: f64,
    /// Force the particle applies to the wall (N): `f_n n + f_s t`.
    pub force_on_wall: DVec2,
    /// Overlap depth (m), a diagnostic.
    pub overlap_m: f64,
}

/// The bodies and contacts at one moment: what a snapshot shows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct RunState {
    /// Simulated time (s).
    pub time_s: f64,
    /// Every particle, by number ([`ParticleRow::index`]).
    pub particles: Vec<ParticleRow>,
    /// Every particle-particle contact, by `(i, j)`.
    pub contacts: Vec<ContactRow>,
    /// Every particle-wall contact, by `(particle, wall)`.
    pub wall_contacts: Vec<WallContactRow>,
}

impl RunState {
    /// The state of a live simulation (the last step's forces).
    pub fn from_simulation(sim: &mut Simulation) -> Self {
        let time_s = sim.time().time;
        let particles = sim
            .particle_states()
            .into_iter()
            .map(|p| ParticleRow {
                index: p.id,
                position: p.pose.position,
                angle_rad: p.pose.angle,
                a_m: p.shape.a,
                b_m: p.shape.b,
                velocity: p.velocity.linear,
                angular_velocity: p.velocity.angular,
                force: p.force.force,
                moment: p.force.moment,
                mass_kg: p.mass.mass,
            })
            .collect();
        // Named by the particles' stable ids, whatever their order in the
        // step's arrays.
        let contacts: Vec<ContactRow> = sim
            .pair_contacts()
            .into_iter()
            .map(|p| ContactRow {
                i: p.i,
                j: p.j,
                point: p.detail.point,
                width_m: p.detail.width,
                omega_rad: p.detail.omega(),
                normal: p.detail.normal,
                normal_force_n: p.detail.normal_force,
                shear_force_n: p.detail.shear_force,
                force_on_i: p.state.force_on_owner,
                overlap_m: p.state.overlap,
            })
            .collect();
        let wall_contacts: Vec<WallContactRow> = sim
            .wall_contacts()
            .into_iter()
            .map(|(i, c, g)| WallContactRow {
                wall: c.partner as usize,
                particle: i,
                point: g.point,
                width_m: g.width,
                normal: g.normal,
                normal_force_n: g.normal_force,
                shear_force_n: g.shear_force,
                force_on_wall: -c.force_on_owner,
                overlap_m: c.overlap,
            })
            .collect();
        Self {
            time_s,
            particles,
            contacts,
            wall_contacts,
        }
    }
}

/// Everything the report needs of a finished run.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRecord {
    /// Scenario facts.
    pub facts: RunFacts,
    /// The walls, in world order.
    pub walls: Vec<WallGeometry>,
    /// The final state.
    pub state: RunState,
}

impl RunRecord {
    /// The record of a live simulation at its current (final) state.
    pub fn from_simulation(sim: &mut Simulation, facts: RunFacts, walls: Vec<WallGeometry>) -> Self {
        Self {
            facts,
            walls,
            state: RunState::from_simulation(sim),
        }
    }

    /// Total weight `sum m |g|` (N, per thickness).
    pub fn weight_n(&self) -> f64 {
        let g = self.facts.gravity_m_per_s2;
        self.state.particles.iter().map(|p| p.mass_kg * g).sum()
    }
}
