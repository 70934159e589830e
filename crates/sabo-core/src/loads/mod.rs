//! Boundary loads of the core, in the [`crate::BoundaryLoads`] set: a
//! uniform pressure on an open side ([`back_pressure`]), a uniform
//! pressure on the fill's top ([`surcharge`]), a stress-controlled wall
//! ([`servo_wall`]), and the ramp they use to switch on gradually
//! ([`ramp`]).
//!
//! A load is an entity with the load's component (its settings, which
//! never change while it acts), a [`LoadLabel`] and a [`LoadRecord`] (what
//! it applied in the last step, which reports read); every one derives
//! `serde` so a checkpoint can store it. The systems run every step and do
//! nothing without a load entity. A user's own load (docs/writing-a-system.md)
//! spawns the same label and record and writes the force it applied into
//! [`LoadRecord::force_n`] each step, so reports, the equilibrium check and
//! the balance of the fill (wall forces = loads + weight) include it.

pub mod back_pressure;
pub mod ramp;
pub mod servo_wall;
pub mod surcharge;

pub use back_pressure::{BackPressure, Side, apply_back_pressure};
pub use ramp::Ramp;
pub use servo_wall::{ServoWall, ServoWallState, control_servo_walls};
pub use surcharge::{Surcharge, apply_surcharge};

use bevy_ecs::component::Component;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The name of a load entity in reports (e.g. `loads[0]` or a stage's
/// `stages[1].loads[0]`, or a user's own label).
#[derive(Component, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct LoadLabel(pub String);

/// What a load applied to the particles in the last step.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct LoadRecord {
    /// The pressure applied (Pa): a uniform load's `p`, or a varying
    /// load's mean over its exposed height; zero for loads without one.
    pub pressure_pa: f64,
    /// Total force applied to the particles (N).
    pub force_n: DVec2,
    /// The exposed height the pressure acts on (m).
    pub exposed_height_m: f64,
    /// Bands that carry a load.
    pub bands: u32,
    /// Distinct particles loaded.
    pub particles: u32,
}
