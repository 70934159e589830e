//! Same inputs, same outputs: bitwise identical particle states with one
//! and with two threads, the parallel paths forced on.

mod common;

use sabo_core::*;

fn run(threads: usize, threshold: usize) -> Vec<ParticleState> {
    let config = SimulationConfig {
        threads: Some(threads),
        parallel_threshold: threshold,
        ..SimulationConfig::default()
    };
    let mut sim = common::lattice_of_discs(config, 10, 18, 179, 3);
    for _ in 0..4000 {
        sim.step();
    }
    sim.particle_states()
}

#[test]
fn one_and_two_threads_give_bitwise_identical_states() {
    let serial = run(1, usize::MAX);
    // Threshold 1: every loop takes the parallel path with two workers.
    let parallel = run(2, 1);
    assert_eq!(serial.len(), parallel.len());
    for (a, b) in serial.iter().zip(&parallel) {
        assert_eq!(
            a.pose.position.to_array().map(f64::to_bits),
            b.pose.position.to_array().map(f64::to_bits)
        );
        assert_eq!(a.pose.angle.to_bits(), b.pose.angle.to_bits());
        assert_eq!(
            a.velocity.linear.to_array().map(f64::to_bits),
            b.velocity.linear.to_array().map(f64::to_bits)
        );
        assert_eq!(a.velocity.angular.to_bits(), b.velocity.angular.to_bits());
    }
    // The run must have had contacts for this to mean anything.
    assert!(serial.iter().any(|p| p.force.moment != 0.0));
}
