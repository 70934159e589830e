//! The sabo DEM engine: a 2D distinct element method with ellipse particles
//! on a bevy_ecs core (docs/physics.md sections 3-6, ARCHITECTURE.md "The step").
//!
//! Particles and walls are ECS entities with components ([`components`]),
//! their contacts one arena resource ([`ContactStore`]); the
//! step is a schedule of ordered system sets ([`SimSet`]): broad phase,
//! narrow phase, forces (with [`BoundaryLoads`] for user loads), integrate,
//! gather. [`Simulation`] is the public API: add materials, particles and
//! walls, add your own systems, step or run to rest, read the results.
//!
//! Results do not depend on the number of threads: loops split over
//! threads compute each item on its own, and every floating-point sum is
//! taken afterwards in a fixed order.

pub mod broad_phase;
pub mod checkpoint;
pub mod components;
pub mod contact_force;
pub mod contact_lists;
pub mod contact_store;
pub mod contacts;
pub mod force_sums;
pub mod gather;
pub mod guards;
pub mod integrate;
pub mod law;
pub mod loads;
pub mod material;
pub mod parallel;
pub mod reorder;
pub mod resources;
pub mod schedule;
pub mod segment_sums;
pub mod simulation;
pub mod snapshot;
pub mod timing;
pub mod units;

pub use checkpoint::{Checkpoint, CheckpointError};
pub use components::*;
pub use contact_store::ContactStore;
pub use guards::{DT_WARN_FRACTION, GuardKind, GuardLimits, GuardTrip};
pub use law::{ContactLaw, DampingMass, RollingResistance, Stiffness, StiffnessClamp, TensionRule};
pub use loads::{
    BackPressure, BackPressurePlugin, LoadKind, LoadLabel, LoadRecord, Ramp, ServoWall, ServoWallPlugin,
    ServoWallState, Side, Surcharge, SurchargePlugin,
};
pub use material::{Material, MaterialId};
pub use parallel::{DEFAULT_PARALLEL_THRESHOLD, ParallelThreshold};
pub use reorder::Reordering;
pub use resources::*;
pub use schedule::{BoundaryLoads, CoreLoad, CoreLoads, SimSet, Step};
pub use simulation::{
    BuildError, LoadPart, PairContact, ParticleSpec, ParticleState, SaboPlugin, SavePart, Simulation, SimulationConfig,
    WallSpec,
};

pub use bevy_ecs;
pub use glam::DVec2;
pub use sabo_geom;

/// What a program that builds a world or writes a plugin needs, in one
/// import: `use sabo_core::prelude::*;`. The world ([`Simulation`] and its
/// settings), the step's public sets, the plugin door, the components and
/// resources a system reads and writes, and the load model's types (the
/// core's loads and their plugins). Everything else is reached by its
/// module path.
pub mod prelude {
    pub use crate::loads::{
        BackPressure, BackPressurePlugin, LoadKind, LoadLabel, LoadRecord, Ramp, ServoWall, ServoWallPlugin,
        ServoWallState, Side, Surcharge, SurchargePlugin,
    };
    pub use crate::snapshot::{BodySnapshot, SnapshotBody};
    pub use crate::{
        BoundaryLoads, BuildError, Checkpoint, CheckpointError, ContactLaw, CoreLoad, CoreLoads, DVec2, Force, Gravity,
        LoadsUnsettled, MassProperties, Material, MaterialId, ParticleId, ParticleIndex, ParticleSpec, ParticleState,
        Pose, RunControl, RunEnd, SaboPlugin, Shape, SimSet, SimTime, Simulation, SimulationConfig, Thickness,
        TimeStep, Velocity, WallBody, WallIndex, WallLoad, WallSpec,
    };
}
