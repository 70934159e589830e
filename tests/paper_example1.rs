//! The paper's Example 1 end to end: `scenarios/example1-179-circles.ron`
//! loads, runs from no contacts to rest, and the wall forces pass the
//! paper's checks (section 3 (1)): the horizontal wall forces sum to zero
//! and the vertical ones to the weight.

use std::path::Path;

use sabo_core::RunEnd;

#[test]
fn example1_runs_to_rest_and_the_frame_carries_the_weight() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenarios/example1-179-circles.ron");
    let loaded = sabo_scenario::load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(loaded.particles.len(), 179);
    let mut sim = loaded.simulation(None).expect("the scenario builds");
    let end = sim.run();
    assert!(
        matches!(end, RunEnd::Rest { .. }),
        "Example 1 must reach rest, ended {end:?}"
    );
    let weight = sim.total_weight();
    // The weight from the scenario's own numbers agrees with the engine's.
    assert!((weight - loaded.total_weight()).abs() <= 1e-9 * weight);
    let loads = sim.wall_loads();
    let fx: f64 = loads.iter().map(|l| l.force.x).sum();
    let fy: f64 = loads.iter().map(|l| l.force.y).sum();
    // At rest the unbalanced force is below 1e-4 of the weight (the default
    // rest criterion), which bounds both sums; 1e-3 is the 0.1% the
    // conservation checks must meet.
    assert!(
        fx.abs() <= 1e-3 * weight,
        "sum of horizontal wall forces {fx} N, weight {weight} N"
    );
    assert!(
        (-fy - weight).abs() <= 1e-3 * weight,
        "sum of vertical wall forces {fy} N, weight {weight} N"
    );
    // Every wall of the frame is loaded: the fill presses on both sides.
    assert!(loads.iter().all(|l| l.contacts > 0), "{loads:?}");
}
