//! Small worlds of the core's tests, benchmarks and examples: a frame and
//! a lattice of discs.

use sabo_core::*;

/// A frame: bottom from (0,0) to (w,0), left side x = 0 and right side
/// x = w, both of height `h`, fill inside.
pub fn add_box(sim: &mut Simulation, w: f64, h: f64, material: MaterialId) -> [bevy_ecs::entity::Entity; 3] {
    let bottom = sim
        .add_wall(WallSpec::fixed(DVec2::new(0.0, 0.0), DVec2::new(w, 0.0), material))
        .unwrap();
    let left = sim
        .add_wall(WallSpec::fixed(DVec2::new(0.0, h), DVec2::new(0.0, 0.0), material))
        .unwrap();
    let right = sim
        .add_wall(WallSpec::fixed(DVec2::new(w, 0.0), DVec2::new(w, h), material))
        .unwrap();
    [bottom, left, right]
}

/// Deterministic xorshift64* in [0, 1).
pub struct Rng(pub u64);

impl Rng {
    /// The next number, uniform in [0, 1) (Vigna's xorshift64*).
    pub fn uniform(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    /// The next number, uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

/// The paper's Example 1 arrangement (and the LAMMPS peer's lattice):
/// `cols x rows` discs of radius 0.07 m on a 0.2 m square lattice from
/// y = 0.2 m, in a frame of width 0.2 cols, small random velocities.
pub fn lattice_of_discs(config: SimulationConfig, cols: usize, rows: usize, n: usize, seed: u64) -> Simulation {
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    let w = 0.2 * cols as f64;
    add_box(&mut sim, w, 5.0, MaterialId(0));
    let mut rng = Rng(seed);
    let mut k = 0;
    'outer: for r in 0..rows {
        for c in 0..cols {
            if k == n {
                break 'outer;
            }
            let mut spec = ParticleSpec::new(
                Shape::circle(0.07),
                DVec2::new((c as f64 + 0.5) * 0.2, 0.2 + r as f64 * 0.2),
                0.0,
                MaterialId(0),
            );
            spec.velocity.linear = DVec2::new(rng.range(-0.1, 0.1), rng.range(-0.1, 0.1));
            sim.add_particle(spec).unwrap();
            k += 1;
        }
    }
    sim
}

/// `cols x rows` discs of radius 0.07 m on a square lattice of pitch
/// 0.1401 m (gaps of 0.1 mm) on the floor of a box, numbered row by row,
/// with small random velocities: every disc touches its neighbours within
/// a few dozen steps. With 30 columns and more than 34 rows, contacts
/// cross the boundary between two segments of 1,024 owners of the contact
/// store (rows 33 and 34) for most of a run.
pub fn dense_lattice(config: SimulationConfig, cols: usize, rows: usize) -> Simulation {
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    let pitch = 0.1401;
    add_box(&mut sim, pitch * cols as f64, 10.0, MaterialId(0));
    let mut rng = Rng(7);
    for r in 0..rows {
        for c in 0..cols {
            let mut spec = ParticleSpec::new(
                Shape::circle(0.07),
                DVec2::new((c as f64 + 0.5) * pitch, 0.0701 + r as f64 * pitch),
                0.0,
                MaterialId(0),
            );
            spec.velocity.linear = DVec2::new(rng.range(-0.01, 0.01), rng.range(-0.01, 0.01));
            sim.add_particle(spec).unwrap();
        }
    }
    sim
}
