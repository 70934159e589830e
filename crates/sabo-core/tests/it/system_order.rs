//! The order rule of the step schedule (`BoundaryLoads`): no two systems
//! that touch the same data are left unordered, checked by bevy's
//! ambiguity detection as an error.

use sabo_core::bevy_ecs::prelude::*;
use sabo_core::{
    BackPressurePlugin, BoundaryLoads, CoreLoads, Force, Material, ServoWallPlugin, Simulation, SimulationConfig,
    SurchargePlugin,
};

fn push(mut forces: Query<&mut Force>) {
    for mut f in &mut forces {
        f.force.x += 1.0;
    }
}

fn pull(mut forces: Query<&mut Force>) {
    for mut f in &mut forces {
        f.force.x -= 1.0;
    }
}

/// A world with the core's three loads' plugins, added in `order`.
fn with_core_loads(order: [usize; 3]) -> Simulation {
    let mut sim = Simulation::new(SimulationConfig::default(), vec![Material::paper_fill()]);
    for k in order {
        match k {
            0 => sim.add_plugin(BackPressurePlugin),
            1 => sim.add_plugin(SurchargePlugin),
            _ => sim.add_plugin(ServoWallPlugin),
        };
    }
    sim
}

/// The core's schedule alone, and with its loads' plugins added in any
/// order, has no unordered conflicting pair (each load has its slot).
#[test]
fn the_core_schedule_orders_every_conflicting_pair() {
    let mut sim = Simulation::new(SimulationConfig::default(), vec![Material::paper_fill()]);
    sim.check_system_order().unwrap_or_else(|e| panic!("{e}"));
    for order in [[0, 1, 2], [2, 1, 0], [1, 2, 0]] {
        with_core_loads(order)
            .check_system_order()
            .unwrap_or_else(|e| panic!("{order:?}: {e}"));
    }
}

/// A plugin is added once: a second `add_plugin` of the same plugin does
/// not schedule its system again (two back pressure systems would push
/// twice, and bevy would find them unordered).
#[test]
fn a_plugin_added_twice_acts_once() {
    let mut sim = with_core_loads([0, 1, 2]);
    sim.add_plugin(BackPressurePlugin);
    assert!(sim.has_plugin(std::any::type_name::<BackPressurePlugin>()));
    sim.check_system_order().unwrap_or_else(|e| panic!("{e}"));
}

/// A plugin's load that adds to `Force` next to the core's loads without
/// an order is found (the check can fail), and passes once it is ordered
/// after `CoreLoads`; two of a plugin's own loads must be ordered too.
#[test]
fn an_unordered_load_is_refused_and_an_ordered_one_passes() {
    let mut sim = with_core_loads([0, 1, 2]);
    sim.add_systems(push.in_set(BoundaryLoads));
    let e = sim
        .check_system_order()
        .expect_err("push is unordered against the back pressure");
    assert!(e.to_lowercase().contains("ambigu") || e.contains("conflict"), "{e}");

    let mut sim = with_core_loads([0, 1, 2]);
    sim.add_systems((push, pull).in_set(BoundaryLoads).after(CoreLoads));
    assert!(
        sim.check_system_order().is_err(),
        "push and pull are unordered between them"
    );

    let mut sim = with_core_loads([0, 1, 2]);
    sim.add_systems((push, pull).chain().in_set(BoundaryLoads).after(CoreLoads));
    sim.check_system_order().unwrap_or_else(|e| panic!("{e}"));
}
