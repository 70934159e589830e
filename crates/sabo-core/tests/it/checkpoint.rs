//! Checkpoints: a world restored from a checkpoint steps bit for bit as
//! the world it was taken from (particles, contacts with their spring
//! history, diagnostics), through the bytes of the file format.

use sabo_test_support::worlds as common;

use bevy_ecs::prelude::*;
use sabo_core::checkpoint::{CORE_SECTION, world};
use sabo_core::*;

/// Ellipses on the Example 1 lattice, random orientations and velocities:
/// contacts between ellipses carry warm starts and spring history.
fn ellipses(config: SimulationConfig) -> Simulation {
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    common::add_box(&mut sim, 2.0, 5.0, MaterialId(0));
    let mut rng = common::Rng(7);
    for r in 0..12 {
        for c in 0..10 {
            let mut spec = ParticleSpec::new(
                Shape { a: 0.09, b: 0.05 },
                DVec2::new((c as f64 + 0.5) * 0.2, 0.2 + r as f64 * 0.2),
                rng.range(0.0, std::f64::consts::PI),
                MaterialId(0),
            );
            spec.velocity.linear = DVec2::new(rng.range(-0.3, 0.3), rng.range(-0.3, 0.3));
            spec.velocity.angular = rng.range(-1.0, 1.0);
            sim.add_particle(spec).unwrap();
        }
    }
    sim
}

/// Every bit of the state that decides the future, as the core encodes it.
fn state(sim: &mut Simulation) -> Vec<u8> {
    world::capture(sim.world_mut()).unwrap()
}

fn steps(sim: &mut Simulation, n: usize) {
    for _ in 0..n {
        sim.step();
    }
}

/// Run `n`, checkpoint through bytes, restore into a fresh world, run `m`:
/// the same state as `n + m` straight, and the run had contacts.
fn resume_matches_straight(make: impl Fn() -> Simulation, n: usize, m: usize) {
    let mut straight = make();
    steps(&mut straight, n + m);
    let mut first = make();
    steps(&mut first, n);
    let bytes = first.checkpoint().unwrap().to_bytes();
    drop(first);
    let mut resumed = make();
    resumed.restore(&Checkpoint::from_bytes(&bytes).unwrap()).unwrap();
    assert_eq!(resumed.time().step, n as u64);
    steps(&mut resumed, m);
    assert!(
        resumed.diagnostics().particle_contacts > 0,
        "no contacts: the test means nothing"
    );
    assert!(resumed.diagnostics().end.is_none(), "{:?}", resumed.diagnostics().guard);
    assert!(
        state(&mut resumed) == state(&mut straight),
        "resumed and straight runs differ"
    );
    // And the state is what a direct comparison of the particles says.
    let (a, b) = (resumed.particle_states(), straight.particle_states());
    for (p, q) in a.iter().zip(&b) {
        assert_eq!(p.pose.position.x.to_bits(), q.pose.position.x.to_bits());
        assert_eq!(p.velocity.angular.to_bits(), q.velocity.angular.to_bits());
    }
}

#[test]
fn resumed_discs_match_an_uninterrupted_run_bitwise() {
    resume_matches_straight(
        || common::lattice_of_discs(SimulationConfig::default(), 10, 18, 179, 3),
        1500,
        1500,
    );
}

#[test]
fn resumed_ellipses_match_with_either_integrator_and_parallel_paths() {
    for integrator in [Integrator::SymplecticEuler, Integrator::VelocityVerlet] {
        let config = SimulationConfig {
            integrator,
            ..SimulationConfig::default()
        };
        resume_matches_straight(|| ellipses(config.clone()), 1200, 800);
    }
    // The parallel loops (threshold 1) with two threads, restored into a
    // world with one: the thread count is not part of the state.
    let parallel = SimulationConfig {
        threads: Some(2),
        parallel_threshold: 1,
        ..SimulationConfig::default()
    };
    let mut straight = ellipses(parallel.clone());
    steps(&mut straight, 1500);
    let mut first = ellipses(parallel);
    steps(&mut first, 700);
    let c = first.checkpoint().unwrap();
    let mut resumed = ellipses(SimulationConfig {
        threads: Some(1),
        ..SimulationConfig::default()
    });
    resumed.restore(&c).unwrap();
    steps(&mut resumed, 800);
    assert!(state(&mut resumed) == state(&mut straight));
}

#[test]
fn a_checkpoint_from_other_settings_is_refused() {
    let mut a = common::lattice_of_discs(SimulationConfig::default(), 10, 18, 179, 3);
    steps(&mut a, 10);
    let c = a.checkpoint().unwrap();
    let law = ContactLaw {
        shear_ratio: 0.3,
        ..ContactLaw::default()
    };
    let mut b = common::lattice_of_discs(
        SimulationConfig {
            law,
            ..SimulationConfig::default()
        },
        10,
        18,
        179,
        3,
    );
    let e = b.restore(&c).unwrap_err();
    assert!(matches!(e, CheckpointError::Mismatch(_)), "{e}");
    assert!(e.to_string().contains("contact law"), "{e}");
    // Fewer particles: refused, naming the counts.
    let mut small = common::lattice_of_discs(SimulationConfig::default(), 10, 18, 100, 3);
    let e = small.restore(&c).unwrap_err();
    assert!(e.to_string().contains("179 particles"), "{e}");
    // A section with a flipped byte inside is caught by the checksum when
    // read from bytes; decoded directly, a cut core section is malformed.
    let core = c.get(CORE_SECTION).unwrap();
    let e = world::restore(a.world_mut(), &core[..core.len() / 2]).unwrap_err();
    assert!(matches!(e, CheckpointError::Malformed(_)), "{e}");
}

/// A plugin's state: a push that grows with a counter the plugin keeps.
#[derive(Resource, Default)]
struct Counter(u64);

fn ramp(mut r: ResMut<Counter>, mut q: Query<(&ParticleIndex, &mut Force)>) {
    r.0 += 1;
    for (i, mut f) in &mut q {
        if i.0 == 0 {
            f.force.x += 1e-3 * r.0 as f64;
        }
    }
}

fn with_ramp() -> Simulation {
    let mut sim = common::lattice_of_discs(SimulationConfig::default(), 10, 18, 179, 3);
    sim.world_mut().insert_resource(Counter::default());
    sim.add_systems(ramp.in_set(BoundaryLoads).after(CoreLoads));
    sim.add_checkpoint_part(
        "ramp",
        |w| w.resource::<Counter>().0.to_le_bytes().to_vec(),
        |w, b| {
            let b: [u8; 8] = b.try_into().map_err(|_| "8 bytes expected".to_string())?;
            w.resource_mut::<Counter>().0 = u64::from_le_bytes(b);
            Ok(())
        },
    );
    sim
}

#[test]
fn a_plugin_part_is_saved_and_restored() {
    resume_matches_straight(with_ramp, 1500, 500);
    // Without the part restored the counter restarts: the runs differ, so
    // the comparison above can fail.
    let mut straight = with_ramp();
    steps(&mut straight, 2000);
    let mut first = with_ramp();
    steps(&mut first, 1500);
    let mut c = Checkpoint::new();
    c.insert(
        CORE_SECTION,
        first.checkpoint().unwrap().get(CORE_SECTION).unwrap().to_vec(),
    );
    let mut resumed = with_ramp();
    let e = resumed.restore(&c).unwrap_err();
    assert!(e.to_string().contains("ramp"), "{e}");
    c.insert("ramp", 0u64.to_le_bytes().to_vec());
    resumed.restore(&c).unwrap();
    steps(&mut resumed, 500);
    assert!(state(&mut resumed) != state(&mut straight));
}

/// The Example 1 box with a back pressure ramping up on the left and the
/// right wall (index 2) servo-controlled towards a ramping target; the
/// loads can be left out, as a resumed run's freshly built world has none
/// (they are switched on at a stage start).
fn with_loads(loads: bool) -> Simulation {
    let mut sim = common::lattice_of_discs(SimulationConfig::default(), 10, 18, 179, 3);
    // The plugins are part of the world (as the runner adds them for every
    // load kind its scenario uses); the load entities are not.
    sim.add_plugin(BackPressurePlugin).add_plugin(ServoWallPlugin);
    if loads {
        sim.spawn_load(
            BackPressure::KIND,
            "back",
            BackPressure {
                side: Side::Left,
                pressure_pa: Ramp {
                    start_s: 0.05,
                    duration_s: 0.1,
                    from: 0.0,
                    to: 2000.0,
                },
                band_height_m: 0.15,
                bottom_m: 0.0,
                top_m: 1.0,
            },
        );
        sim.spawn_load(
            ServoWall::KIND,
            "servo",
            ServoWall {
                wall: 2,
                target_n: Ramp {
                    start_s: 0.0,
                    duration_s: 0.2,
                    from: 0.0,
                    to: 5000.0,
                },
                max_speed_m_per_s: 0.05,
                full_speed_error: 0.5,
                tolerance: 0.01,
                state: ServoWallState::default(),
            },
        );
    }
    sim
}

#[test]
fn boundary_loads_and_a_servo_wall_resume_bitwise() {
    let mut straight = with_loads(true);
    steps(&mut straight, 2500);
    let mut first = with_loads(true);
    steps(&mut first, 1700);
    let c = Checkpoint::from_bytes(&first.checkpoint().unwrap().to_bytes()).unwrap();
    let mut resumed = with_loads(false);
    resumed.restore(&c).unwrap();
    steps(&mut resumed, 800);
    assert!(state(&mut resumed) == state(&mut straight));
    assert_eq!(resumed.load_records(), straight.load_records());
    // The loads acted: the servo wall moved and the back pressure pushed.
    let wall = resumed.wall_bodies()[2];
    assert!(wall.segment.start.x < 2.0, "{wall:?}");
    assert!(resumed.load_records().iter().any(|(_, r)| r.force_n.x > 0.0));
}
