//! ECS components: particles, walls and their contacts (PHYSICS.md
//! sections 1-5).
//!
//! A particle is an entity with [`ParticleIndex`], [`Shape`], [`Pose`],
//! [`Velocity`], [`Displacement`], [`MassProperties`],
//! [`crate::MaterialId`], [`Force`], [`ParticleContacts`] and
//! [`WallContacts`]. A wall is an entity with [`WallIndex`], [`WallBody`] and
//! [`WallLoad`].
//!
//! Contacts are components too: each particle-particle contact lives in the
//! [`ParticleContacts`] list of the pair's particle with the smaller index,
//! sorted by partner index, and each particle-wall contact in the particle's
//! [`WallContacts`]. A contact and its spring history exist while the pair
//! overlaps and end when it separates. Keeping the list on the owner (not a
//! contact entity per pair) means no archetype moves when contacts start and
//! end, and lets the narrow phase and the force law run over particles in
//! parallel.

use bevy_ecs::component::Component;
use glam::DVec2;
use sabo_geom::{Contact, Ellipse, WarmStart};

use crate::law::{ContactForce, SpringState};

/// Dense index of a particle, `0..N` in spawn order: the key of the
/// per-step snapshot and of contact lists.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ParticleIndex(pub u32);

/// A particle's shape: an ellipse of semi-axes `a >= b`, or a circle
/// (`a == b`).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// Semi-major axis `a` (m).
    pub a: f64,
    /// Semi-minor axis `b` (m).
    pub b: f64,
}

impl Shape {
    /// A circle of radius `r`.
    pub fn circle(r: f64) -> Self {
        Self { a: r, b: r }
    }

    /// True for a circle.
    pub fn is_circle(&self) -> bool {
        self.a == self.b
    }

    /// Radius of the bounding circle.
    pub fn bounding_radius(&self) -> f64 {
        self.a.max(self.b)
    }
}

/// Position of the centre and orientation of the major axis.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Centre (m).
    pub position: DVec2,
    /// Orientation `phi` of the major axis against global X (rad),
    /// accumulated (not wrapped).
    pub angle: f64,
    /// `(cos phi, sin phi)`, kept in step with `angle`.
    pub axis: DVec2,
}

impl Pose {
    /// A pose at `position` with orientation `angle` (rad).
    pub fn new(position: DVec2, angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self {
            position,
            angle,
            axis: DVec2::new(c, s),
        }
    }

    /// The ellipse of `shape` at this pose.
    pub fn ellipse(&self, shape: &Shape) -> Ellipse {
        Ellipse {
            center: self.position,
            a: shape.a,
            b: shape.b,
            axis: self.axis,
        }
    }
}

/// Linear (m/s) and angular (rad/s, counter-clockwise) velocity.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Velocity {
    /// Velocity of the centre (m/s).
    pub linear: DVec2,
    /// Angular velocity (rad/s).
    pub angular: f64,
}

/// The change of position and angle over the last step, `dx_i`, `dphi_i` of
/// eqs. 12-13.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Displacement {
    /// Displacement of the centre (m).
    pub linear: DVec2,
    /// Rotation (rad).
    pub angular: f64,
}

/// Mass `m = rho pi a b t` and moment of inertia `I = m (a^2 + b^2) / 4`
/// (PHYSICS.md preamble).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct MassProperties {
    /// Mass (kg).
    pub mass: f64,
    /// Moment of inertia about the centre (kg m^2).
    pub inertia: f64,
}

/// Force (N) and moment (N m) on a particle, summed anew each step: contact
/// forces, gravity and boundary loads, in that fixed order.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Resultant force (N).
    pub force: DVec2,
    /// Resultant moment about the centre (N m), counter-clockwise positive.
    pub moment: f64,
}

/// One particle-particle or particle-wall contact with its history.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactState {
    /// The partner: a particle index, or a wall index for wall contacts.
    pub partner: u32,
    /// The current geometry (sabo-geom), in the owner-as-i convention:
    /// normal from the owner towards the partner.
    pub geometry: Contact,
    /// Accumulated spring forces (eqs. 14, 16).
    pub springs: SpringState,
    /// Forces of the last step.
    pub force: ContactForce,
    /// Force on the owner (N): `-f_n n - f_s t` (PHYSICS.md section 4).
    pub force_on_owner: DVec2,
    /// Moment of that force about the owner's centre, `cross(r_i, F_i)`.
    pub moment_on_owner: f64,
    /// Moment of the partner's force `-F_i` about the partner's centre,
    /// `cross(r_j, -F_i)` (zero for a wall).
    pub moment_on_partner: f64,
    /// Steps this contact has lasted.
    pub age: u32,
}

impl ContactState {
    /// A new contact (no history) with the given geometry.
    pub fn new(partner: u32, geometry: Contact) -> Self {
        Self {
            partner,
            geometry,
            springs: SpringState::default(),
            force: ContactForce::default(),
            force_on_owner: DVec2::ZERO,
            moment_on_owner: 0.0,
            moment_on_partner: 0.0,
            age: 0,
        }
    }

    /// The warm-start state for the next geometry query.
    pub fn warm(&self) -> WarmStart {
        self.geometry.warm
    }
}

/// The particle-particle contacts this particle owns (partners with a
/// larger index), sorted by partner index.
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct ParticleContacts(pub Vec<ContactState>);

/// The particle's contacts with walls, sorted by wall index.
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct WallContacts(pub Vec<ContactState>);

/// Dense index of a wall, `0..W` in spawn order.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct WallIndex(pub u32);

/// A rigid straight wall: the segment, its material and its motion.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct WallBody {
    /// The segment with its inward normal.
    pub segment: sabo_geom::Wall,
    /// Index of the wall's material in [`crate::Materials`].
    pub material: crate::MaterialId,
    /// Effective length standing for the wall's radius of curvature in eq.
    /// 19 (m); `None`: the particle's own radius of curvature at the
    /// contact, i.e. the wall acts like a mirror image of the particle.
    pub effective_length: Option<f64>,
    /// Prescribed velocity (m/s); zero for a fixed wall.
    pub velocity: DVec2,
    /// Displacement over the last step (m).
    pub displacement: DVec2,
    /// False once the wall is removed (e.g. at a stage start): it touches
    /// no particle and carries no load, but keeps its index.
    pub active: bool,
}

/// The load the fill puts on a wall in the last step (the earth pressure,
/// PHYSICS.md section 6).
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct WallLoad {
    /// Sum of the contact forces the particles apply to the wall (N).
    pub force: DVec2,
    /// Number of particles touching the wall.
    pub contacts: u32,
}
