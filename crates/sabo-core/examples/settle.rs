//! Settles the paper's Example 1 arrangement (179 discs, r = 7 cm, on the
//! LAMMPS peer's 0.2 m lattice in a 2 m frame, velocities up to 0.1 m/s) to rest and prints the
//! wall-clock cost: `cargo run --release -p sabo-core --example settle [N]`
//! (N discs; the frame widens with N as in the benchmark), or `... settle N
//! STEPS` to stop after STEPS steps (for profiling).

use sabo_core::*;

use sabo_test_support::worlds as common;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(179);
    let cols = ((10 * n) as f64 / 179.0).round().max(1.0) as usize;
    let mut sim = common::lattice_of_discs(SimulationConfig::default(), cols, n.div_ceil(cols), n, 1);
    let max_steps: Option<u64> = std::env::args().nth(2).and_then(|s| s.parse().ok());
    let start = Instant::now();
    let end = match max_steps {
        Some(m) => {
            while sim.time().step < m && sim.diagnostics().end.is_none() {
                sim.step();
            }
            sim.diagnostics().end
        }
        None => Some(sim.run()),
    };
    let wall = start.elapsed().as_secs_f64();
    let steps = sim.time().step;
    println!(
        "{n} discs: {end:?} after {steps} steps in {wall:.3} s wall: {:.1} ns per particle-step",
        wall * 1e9 / (steps as f64 * n as f64)
    );
}
