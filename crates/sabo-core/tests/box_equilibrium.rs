//! Static equilibrium of fills at rest in a frame: the wall forces carry
//! the weight (PHYSICS.md section 6 checks).

mod common;

use sabo_core::*;

#[test]
fn example_one_lattice_reaches_rest_and_walls_carry_the_weight() {
    let mut sim = common::lattice_of_discs(SimulationConfig::default(), 10, 18, 179, 7);
    let end = sim.run();
    let t = sim.time();
    let weight = sim.total_weight();
    let loads = sim.wall_loads();
    let fy: f64 = loads.iter().map(|l| l.force.y).sum();
    let fx: f64 = loads.iter().map(|l| l.force.x).sum();
    eprintln!(
        "end {end:?} after {} steps; weight {weight}; fy {fy} fx {fx}; {:?}",
        t.step,
        sim.diagnostics()
    );
    assert!(matches!(end, RunEnd::Rest { .. }), "{end:?}");
    assert!(
        ((-fy) - weight).abs() / weight < 1e-3,
        "vertical {fy} vs weight {weight}"
    );
    assert!(fx.abs() / weight < 1e-3, "horizontal {fx}");
}
