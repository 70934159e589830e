//! Static equilibrium of fills at rest in a frame: the wall forces carry
//! the weight (docs/physics.md section 6 checks).

use sabo_test_support::worlds as common;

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

#[test]
fn column_of_discs_between_walls_rests_on_the_bottom() {
    // Eight discs of r = 5 cm stacked in a channel 0.102 m wide, each
    // dropped from 1 cm above the one below, slightly off the axis.
    let r = 0.05;
    let mut sim = Simulation::new(SimulationConfig::default(), vec![Material::paper_fill()]);
    common::add_box(&mut sim, 2.0 * r + 0.002, 2.0, MaterialId(0));
    for k in 0..8 {
        let x = r + 0.001 + if k % 2 == 0 { 4e-4 } else { -4e-4 };
        let spec = ParticleSpec::new(
            Shape::circle(r),
            DVec2::new(x, r + 0.01 + k as f64 * (2.0 * r + 0.01)),
            0.0,
            MaterialId(0),
        );
        sim.add_particle(spec).unwrap();
    }
    let end = sim.run();
    assert!(matches!(end, RunEnd::Rest { .. }), "{end:?}");
    let weight = sim.total_weight();
    let loads = sim.wall_loads();
    let fy: f64 = loads.iter().map(|l| l.force.y).sum();
    let fx: f64 = loads.iter().map(|l| l.force.x).sum();
    // Rest means an unbalanced force below 1e-4 of the weight, which bounds
    // both sums; 1e-3 is the 0.1% the conservation checks must meet.
    assert!(
        ((-fy) - weight).abs() <= 1e-3 * weight,
        "vertical {fy} vs weight {weight}"
    );
    assert!(fx.abs() <= 1e-3 * weight, "horizontal {fx}");
    // The column stands on the bottom wall: it carries nearly all of it.
    assert!(-loads[0].force.y > 0.9 * weight, "{loads:?}");
}
