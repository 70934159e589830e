//! Boundary loads of the core, in the [`crate::BoundaryLoads`] set: a
//! uniform pressure on an open side ([`back_pressure`]), a uniform
//! pressure on the fill's top ([`surcharge`]), a stress-controlled wall
//! ([`servo_wall`]), and the ramp they use to switch on gradually
//! ([`ramp`]).
//!
//! **One load model.** The core's loads are built like a user's own
//! (docs/writing-a-system.md): each is a [`crate::SaboPlugin`]
//! ([`BackPressurePlugin`], [`SurchargePlugin`], [`ServoWallPlugin`]) that
//! adds its system to the step schedule (in its slot of
//! [`crate::CoreLoads`]) and its entities to checkpoints ([`saved`],
//! through serde). A world without the plugin has neither the system nor
//! the checkpoint section.
//!
//! A load acting is an entity spawned with [`crate::Simulation::spawn_load`]:
//! the load's component (its settings; a controller's state too), its
//! [`LoadKind`] (which plugin's it is, read by reports), a [`LoadLabel`]
//! and a [`LoadRecord`] (what it applied in the last step: every load
//! reports its applied force there, which reports, the equilibrium check
//! and the balance of the fill, wall forces = loads + weight, read). The
//! systems run every step and do nothing without a load entity.

pub mod back_pressure;
pub mod ramp;
pub mod saved;
pub mod servo_wall;
pub mod surcharge;

pub use back_pressure::{BackPressure, BackPressurePlugin, Side, apply_back_pressure};
pub use ramp::Ramp;
pub use servo_wall::{ServoWall, ServoWallPlugin, ServoWallState, control_servo_walls};
pub use surcharge::{Surcharge, SurchargePlugin, apply_surcharge};

use bevy_ecs::component::Component;
use glam::DVec2;
use serde::{Deserialize, Serialize};

/// The name of a load entity in reports (e.g. `loads[0]` or a stage's
/// `stages[1].loads[0]`, or a user's own label).
#[derive(Component, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct LoadLabel(pub String);

/// Which kind of load an entity is: the name its plugin registers it
/// under (`back_pressure`, `surcharge`, `servo_wall`, or a user's load's
/// name, e.g. `hydrostatic`); `summary.json` reports it as the load's
/// `kind`.
#[derive(Component, Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct LoadKind(pub String);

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
