//! Settles the paper's Example 1 arrangement (179 discs, r = 7 cm, on the
//! LAMMPS peer's 0.2 m lattice in a 2 m frame) to rest and prints the
//! wall-clock cost: `cargo run --release -p sabo-core --example settle [N]`
//! (N discs; the frame widens with N as in the benchmark), or `... settle N
//! STEPS` to stop after STEPS steps (for profiling).

use sabo_core::*;
use std::time::Instant;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|s| s.parse().ok()).unwrap_or(179);
    let cols = ((10 * n) as f64 / 179.0).round().max(1.0) as usize;
    let mut sim = Simulation::new(SimulationConfig::default(), vec![Material::paper_fill()]);
    let w = 0.2 * cols as f64;
    for (a, b) in [((0.0, 0.0), (w, 0.0)), ((0.0, 5.0), (0.0, 0.0)), ((w, 0.0), (w, 5.0))] {
        sim.add_wall(WallSpec::fixed(
            DVec2::new(a.0, a.1),
            DVec2::new(b.0, b.1),
            MaterialId(0),
        ))
        .expect("wall");
    }
    for k in 0..n {
        let (r, c) = (k / cols, k % cols);
        let p = DVec2::new((c as f64 + 0.5) * 0.2, 0.2 + r as f64 * 0.2);
        sim.add_particle(ParticleSpec::new(Shape::circle(0.07), p, 0.0, MaterialId(0)))
            .expect("disc");
    }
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
