//! Cost of one step of the schedule, per particle (criterion).
//!
//! Discs of the LAMMPS peer's case (r = 0.07 m on a 0.2 m square lattice,
//! 18 rows, frame width 0.2 m per column; `xtask/lammps/`) with
//! the paper's eq. 19 law: the 179-disc world of the paper's Example 1
//! while it settles, and 20,000 discs while they fall and pile up, on the
//! serial path and on the parallel path with two threads. Criterion reports
//! time per step; divide by N for the cost per particle-step (the
//! throughput line gives particle-steps per second).
//!
//! Run: `cargo bench -p sabo-core --bench step`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sabo_core::*;

use sabo_test_support::worlds as common;

/// The LAMMPS peer's lattice for `n` discs (frame width 0.2 m per column).
fn lattice(n: usize, threads: usize, threshold: usize) -> Simulation {
    let cols = ((10 * n) as f64 / 179.0).round() as usize;
    let config = SimulationConfig {
        threads: Some(threads),
        parallel_threshold: threshold,
        ..SimulationConfig::default()
    };
    common::lattice_of_discs(config, cols, n.div_ceil(cols), n, 0x9E37_79B9_7F4A_7C15)
}

fn bench_case(c: &mut Criterion, name: &str, n: usize, threads: usize, threshold: usize, warm_steps: usize) {
    let mut sim = lattice(n, threads, threshold);
    for _ in 0..warm_steps {
        sim.step();
    }
    let mut group = c.benchmark_group("step");
    group.throughput(Throughput::Elements(n as u64));
    group.sample_size(20);
    group.measurement_time(std::time::Duration::from_secs(3));
    group.bench_function(name, |b| b.iter(|| sim.step()));
    group.finish();
}

fn benches(c: &mut Criterion) {
    // 3000 steps: the lattice has fallen and most discs are in contact.
    bench_case(c, "discs_179_settling_serial", 179, 1, usize::MAX, 3000);
    bench_case(c, "discs_20000_falling_serial", 20_000, 1, usize::MAX, 2000);
    bench_case(c, "discs_20000_falling_2threads", 20_000, 2, 1, 2000);
}

criterion_group!(step, benches);
criterion_main!(step);
