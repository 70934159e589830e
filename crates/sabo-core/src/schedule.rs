//! The step schedule: public, ordered system sets (ARCHITECTURE.md "The step").
//!
//! `BroadPhase -> NarrowPhase -> Forces -> Integrate -> Gather`, with
//! [`BoundaryLoads`] inside `Forces` after the contact forces and gravity:
//! the set where user systems that add loads go.
//!
//! The design's detection and contact-force stages are one fused system,
//! [`crate::contacts::contacts`] in `NarrowPhase`: it finds each pair's
//! geometry and computes its force from it at once, so the geometry is
//! never stored and the contacts are walked once (issues 8 and 18), each
//! force added to its segment's sums on the way. After `NarrowPhase`
//! every contact holds this step's force; `Forces` gathers the sums per
//! particle and adds gravity. Systems in one set may run
//! in any order unless ordered; the heavy ones split their own loops over
//! threads (see [`crate::parallel`]).

use bevy_ecs::prelude::*;
use bevy_ecs::schedule::{ScheduleLabel, SingleThreadedExecutor};

use crate::{broad_phase, contacts, force_sums, gather, integrate, reorder, snapshot};

/// The five stages of a step, run in this order.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SimSet {
    /// The particles reordered for memory locality when due, and bevy's
    /// particle table with them ([`crate::reorder`]); snapshot of all bodies; candidate pairs from
    /// the cell grid.
    BroadPhase,
    /// The fused contacts pass ([`crate::contacts`]): exact contact
    /// geometry, contacts created, updated, ended, and the contact law's
    /// force at each, computed as the pair's geometry is found.
    NarrowPhase,
    /// Contact forces summed per particle, gravity, then [`BoundaryLoads`].
    Forces,
    /// Motion of particles and moving walls.
    Integrate,
    /// Wall loads, energies, rest detection, the clock.
    Gather,
}

/// Boundary loads (a back pressure, a surcharge, a push on a band of
/// particles): systems here run after the contact forces and gravity have
/// been written to [`crate::Force`] and add to it. Add a system with
/// `sim.add_systems(my_load.in_set(BoundaryLoads).after(CoreLoads))`.
///
/// **The order rule.** Floating-point addition is not associative, so two
/// systems that add to `Force` give bits that depend on which runs first:
/// every system in this set that writes a component another one reads or
/// writes must be ordered against it (`.after(CoreLoads)` against the
/// core's loads, `.chain()` or `.before`/`.after` among a plugin's own).
/// bevy's ambiguity detection checks it:
/// [`crate::Simulation::check_system_order`] fails on any unordered pair,
/// and the tests run it on the core's schedule and on the example plugin's.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct BoundaryLoads;

/// The core's own loads, inside [`BoundaryLoads`], in a fixed order: the
/// slots of [`CoreLoad`]. A plugin's load goes `.after(CoreLoads)`.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct CoreLoads;

/// The slot of each of the core's loads inside [`CoreLoads`], chained in
/// this order; each load's plugin ([`crate::loads`]) puts its system in
/// its slot, so the sums into `Force` do not depend on which plugins a
/// world has or in which order they were added.
#[derive(SystemSet, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum CoreLoad {
    /// [`crate::loads::apply_back_pressure`].
    BackPressure,
    /// [`crate::loads::apply_surcharge`].
    Surcharge,
    /// [`crate::loads::control_servo_walls`].
    ServoWall,
}

/// The label of the step schedule.
#[derive(ScheduleLabel, Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct Step;

/// Builds the step schedule with the core's systems.
///
/// The executor is bevy's single-threaded one: the sets are a chain, so
/// there is little to run side by side, and the multi-threaded executor
/// costs 10-55 us per run (ARCHITECTURE.md, "Parallelism and its cost"), more than a whole step of the
/// paper's 179-particle world. Parallelism is inside the heavy systems.
pub(crate) fn step_schedule() -> Schedule {
    let mut schedule = Schedule::new(Step);
    schedule.set_executor(SingleThreadedExecutor::new());
    schedule.configure_sets(
        (
            SimSet::BroadPhase,
            SimSet::NarrowPhase,
            SimSet::Forces,
            SimSet::Integrate,
            SimSet::Gather,
        )
            .chain(),
    );
    schedule.configure_sets(BoundaryLoads.in_set(SimSet::Forces));
    schedule.add_systems(
        (
            reorder::reorder_particles,
            reorder::sort_table_after_reorder,
            snapshot::take_snapshot,
            broad_phase::broad_phase,
        )
            .chain()
            .in_set(SimSet::BroadPhase),
    );
    schedule.add_systems(contacts::contacts.in_set(SimSet::NarrowPhase));
    schedule.add_systems(
        force_sums::accumulate_contact_forces
            .in_set(SimSet::Forces)
            .before(BoundaryLoads),
    );
    // The slots of the core's own loads, in a fixed order, so the sums into
    // `Force` do not depend on the executor; each load's plugin fills its
    // slot ([`crate::loads`]).
    schedule.configure_sets(CoreLoads.in_set(BoundaryLoads));
    schedule.configure_sets(
        (CoreLoad::BackPressure, CoreLoad::Surcharge, CoreLoad::ServoWall)
            .chain()
            .in_set(CoreLoads),
    );
    schedule.add_systems(integrate::integrate.in_set(SimSet::Integrate));
    // Chained: the wall loads add the walls' work to the energy guard before
    // the guards check the step.
    schedule.add_systems(
        (gather::gather_wall_loads, gather::gather_energy_and_clock)
            .chain()
            .in_set(SimSet::Gather),
    );
    schedule
}
