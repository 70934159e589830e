//! Same inputs, same outputs: bitwise identical states (particles, their
//! contacts with spring history, diagnostics) with one, two and four
//! threads, the parallel paths forced on.

use sabo_test_support::worlds as common;

use sabo_core::*;

/// The run's whole state, as a checkpoint encodes it bit for bit, and the
/// particle states.
fn run(threads: usize, threshold: usize) -> (Vec<u8>, Vec<ParticleState>) {
    run_with(threads, threshold, SimulationConfig::default())
}

/// [`run`] from `base`'s settings.
fn run_with(threads: usize, threshold: usize, base: SimulationConfig) -> (Vec<u8>, Vec<ParticleState>) {
    let config = SimulationConfig {
        threads: Some(threads),
        parallel_threshold: threshold,
        ..base
    };
    // 1200 particles: more than the 256 a parallel loop's piece takes at
    // least, and more than one broad-phase chunk of 1024, so the work does
    // split over the threads.
    let mut sim = common::lattice_of_discs(config, 30, 40, 1200, 3);
    for _ in 0..2500 {
        sim.step();
    }
    let state = checkpoint::world::capture(sim.world_mut()).unwrap();
    (state, sim.particle_states())
}

#[test]
fn one_two_and_four_threads_give_bitwise_identical_states() {
    let (serial, states) = run(1, usize::MAX);
    // Threshold 1: every loop takes the parallel path.
    for threads in [2, 4] {
        let (parallel, _) = run(threads, 1);
        assert!(parallel == serial, "{threads} threads differ from one");
    }
    // The run must have had contacts for this to mean anything.
    assert!(states.iter().any(|p| p.force.moment != 0.0));
}

#[test]
fn rolling_resistance_and_local_damping_keep_the_states_bitwise_identical() {
    // The options of issue 19 on: the rolling springs (carried in the
    // checkpoint's bytes compared here) and the damped integration.
    let base = SimulationConfig {
        rolling: Some(RollingResistance {
            coefficient: 0.1,
            damping_ratio: 0.3,
        }),
        local_damping: 0.7,
        ..SimulationConfig::default()
    };
    let (serial, _) = run_with(1, usize::MAX, base.clone());
    let (parallel, _) = run_with(2, 1, base.clone());
    assert!(parallel == serial, "2 threads differ from one");
    // And the options do change the run (so the comparison is of them).
    let (plain, _) = run(1, usize::MAX);
    assert!(plain != serial);
}
