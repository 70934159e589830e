//! Same inputs, same outputs: bitwise identical states (particles, their
//! contacts with spring history, diagnostics) with one, two and four
//! threads, the parallel paths forced on.

use sabo_test_support::worlds as common;

use sabo_core::*;

/// The run's whole state, as a checkpoint encodes it bit for bit, and the
/// particle states.
fn run(threads: usize, threshold: usize) -> (Vec<u8>, Vec<ParticleState>) {
    let (state, states, _) = run_with(threads, threshold, SimulationConfig::default());
    (state, states)
}

/// [`run`] from `base`'s settings; also the number of contacts, summed
/// over the steps, whose partner lies in a later segment of the contact
/// store than their owner (those whose force on the partner is summed as
/// a spill).
fn run_with(threads: usize, threshold: usize, base: SimulationConfig) -> (Vec<u8>, Vec<ParticleState>, usize) {
    let config = SimulationConfig {
        threads: Some(threads),
        parallel_threshold: threshold,
        ..base
    };
    // 1200 particles: more than one segment of 1024, so the work does
    // split over the threads and the force sums take the spill path.
    let mut sim = common::dense_lattice(config, 30, 40);
    let chunk = sabo_core::parallel::CHUNK as u32;
    let mut spills = 0;
    for _ in 0..2500 {
        sim.step();
        spills += sim
            .world()
            .resource::<ContactStore>()
            .iter_particle_contacts()
            .filter(|(i, c, _)| c.partner / chunk > i / chunk)
            .count();
    }
    let state = checkpoint::world::capture(sim.world_mut()).unwrap();
    (state, sim.particle_states(), spills)
}

#[test]
fn one_two_and_four_threads_give_bitwise_identical_states() {
    let (serial, states, spills) = run_with(1, usize::MAX, SimulationConfig::default());
    // Contacts across the boundary of two segments of the contact store:
    // the sums' spill path is exercised.
    assert!(spills > 0, "no contact crosses a segment boundary");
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
    let (serial, _, _) = run_with(1, usize::MAX, base.clone());
    let (parallel, _, _) = run_with(2, 1, base.clone());
    assert!(parallel == serial, "2 threads differ from one");
    // And the options do change the run (so the comparison is of them).
    let (plain, _) = run(1, usize::MAX);
    assert!(plain != serial);
}
