//! Cost of one step of the schedule, per particle (criterion).
//!
//! Discs of the LAMMPS peer's case (r = 0.07 m on a 0.2 m square lattice,
//! 18 rows, frame width 0.2 m per column; `../shared/peers/lammps/`) with
//! the paper's eq. 19 law: the 179-disc world of the paper's Example 1
//! while it settles, and 20,000 discs while they fall and pile up, on the
//! serial path and on the parallel path with two threads. Criterion reports
//! time per step; divide by N for the cost per particle-step (the
//! throughput line gives particle-steps per second).
//!
//! Run: `cargo bench -p sabo-core --bench step`.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sabo_core::*;

fn lattice(n: usize, threads: usize, threshold: usize) -> Simulation {
    let cols = ((10 * n) as f64 / 179.0).round() as usize;
    let config = SimulationConfig {
        threads: Some(threads),
        parallel_threshold: threshold,
        ..SimulationConfig::default()
    };
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    let w = 0.2 * cols as f64;
    for (a, b) in [((0.0, 0.0), (w, 0.0)), ((0.0, 5.0), (0.0, 0.0)), ((w, 0.0), (w, 5.0))] {
        sim.add_wall(WallSpec::fixed(
            DVec2::new(a.0, a.1),
            DVec2::new(b.0, b.1),
            MaterialId(0),
        ))
        .unwrap();
    }
    let mut seed = 0x9E37_79B9_7F4A_7C15u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f64 / (1u64 << 53) as f64 * 0.2 - 0.1
    };
    for k in 0..n {
        let (r, c) = (k / cols, k % cols);
        let mut spec = ParticleSpec::new(
            Shape::circle(0.07),
            DVec2::new((c as f64 + 0.5) * 0.2, 0.2 + r as f64 * 0.2),
            0.0,
            MaterialId(0),
        );
        spec.velocity.linear = DVec2::new(rnd(), rnd());
        sim.add_particle(spec).unwrap();
    }
    sim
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
