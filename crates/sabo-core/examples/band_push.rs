//! A custom boundary load, written outside the core: a constant horizontal
//! push on every particle whose centre lies in a horizontal band.
//!
//! This is the plugin point of `sabo-core`: a plain bevy_ecs system that
//! adds to each particle's [`Force`] and is placed in the core's
//! [`BoundaryLoads`] set, which runs after the contact forces and gravity
//! are written and before the integration. Run it with
//! `cargo run -p sabo-core --example band_push`.

use sabo_core::bevy_ecs::prelude::*;
use sabo_core::*;

/// The load's settings, kept as a resource so a scenario could change them.
#[derive(Resource, Clone, Copy, Debug)]
pub struct BandPush {
    /// Lower edge of the band (m).
    pub y_min: f64,
    /// Upper edge of the band (m).
    pub y_max: f64,
    /// Force added to each particle in the band (N).
    pub force: DVec2,
}

/// The system: adds the push to each particle in the band.
pub fn push_band(push: Res<BandPush>, mut particles: Query<(&Pose, &mut Force)>) {
    for (pose, mut f) in &mut particles {
        if (push.y_min..=push.y_max).contains(&pose.position.y) {
            f.force += push.force;
        }
    }
}

/// A plugin: inserts the settings and schedules the system in
/// [`BoundaryLoads`].
impl SaboPlugin for BandPush {
    fn build(&self, sim: &mut Simulation) {
        sim.world_mut().insert_resource(*self);
        sim.add_systems(push_band.in_set(BoundaryLoads).after(CoreLoads));
    }
}

/// Two discs in free space, one inside the band: after one second the one
/// in the band has moved by `F t^2 / (2 m)`, the other not at all.
pub fn demo() -> (f64, f64, f64) {
    let config = SimulationConfig {
        gravity: DVec2::ZERO,
        control: RunControl {
            rest: None,
            time_limit: 1.0,
        },
        ..SimulationConfig::default()
    };
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    let disc = |y| ParticleSpec::new(Shape::circle(0.07), DVec2::new(0.0, y), 0.0, MaterialId(0));
    sim.add_particle(disc(0.5)).expect("valid disc");
    sim.add_particle(disc(2.0)).expect("valid disc");
    sim.add_plugin(BandPush {
        y_min: 0.0,
        y_max: 1.0,
        force: DVec2::new(100.0, 0.0),
    });
    sim.run();
    let states = sim.particle_states();
    let expected = 100.0 * 1.0 / (2.0 * states[0].mass.mass);
    (states[0].pose.position.x, states[1].pose.position.x, expected)
}

#[allow(
    dead_code,
    reason = "the example's entry point; tests/it/plugin.rs includes this file as a module, where `main` is unused"
)]
fn main() {
    let (moved, still, expected) = demo();
    println!("disc in the band moved {moved:.6} m (F t^2 / 2m = {expected:.6} m); disc outside moved {still:.6} m");
}
