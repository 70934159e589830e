//! The passes that read bevy's particle table by rows: the snapshot sees
//! every change a program makes between steps, and the integration gives
//! the same motion whatever the table's layout.

use bevy_ecs::prelude::*;
use sabo_core::snapshot::{BodySnapshot, take_snapshot};
use sabo_core::*;
use sabo_test_support::worlds::{dense_lattice, lattice_of_discs};

/// The snapshot as the step's contacts pass reads it, copied after the
/// snapshot system of each step.
#[derive(Resource, Default)]
struct Seen(BodySnapshot);

fn record(snapshot: Res<BodySnapshot>, mut seen: ResMut<Seen>) {
    seen.0 = snapshot.clone();
}

/// A world of `n` discs that records its snapshots.
fn recorded_world(n: usize) -> Simulation {
    let mut sim = lattice_of_discs(SimulationConfig::default(), 10, 10, n, 3);
    sim.world_mut()
        .resource_mut::<Materials>()
        .0
        .push(Material::paper_fill());
    sim.world_mut().init_resource::<Seen>();
    sim.add_systems(record.in_set(SimSet::BroadPhase).after(take_snapshot));
    sim
}

/// The entity and index of the particle of id `id`.
fn particle(sim: &mut Simulation, id: u32) -> (Entity, usize) {
    let mut q = sim.world_mut().query::<(Entity, &ParticleId, &ParticleIndex)>();
    let (e, _, i) = q.iter(sim.world()).find(|(_, p, _)| p.0 == id).unwrap();
    (e, i.0 as usize)
}

#[test]
fn a_change_a_program_makes_between_steps_reaches_the_next_snapshot() {
    let mut sim = recorded_world(40);
    for _ in 0..3 {
        sim.step();
    }
    let (e, k) = particle(&mut sim, 17);
    let seen = |sim: &Simulation| {
        let s = &sim.world().resource::<Seen>().0;
        (s.ellipse[k], s.body[k].displacement, s.body[k].mass, s.body[k].material)
    };
    let before = seen(&sim);
    // Each kept component, changed alone through bevy's change detection
    // (a `Mut`), must be in the snapshot the next step's contacts read.
    // Nothing else moves these values in one step this large: a missed
    // change leaves the snapshot's value within a step's motion (at most
    // 1e-4 m here) of the old one.
    sim.world_mut().get_mut::<Pose>(e).unwrap().position.x += 0.01;
    sim.step();
    let after = seen(&sim);
    assert!(
        (after.0.center.x - before.0.center.x - 0.01).abs() < 1e-4,
        "pose: {:?} -> {:?}",
        before.0.center,
        after.0.center
    );
    sim.world_mut().get_mut::<Shape>(e).unwrap().a = 0.06;
    sim.world_mut().get_mut::<Shape>(e).unwrap().b = 0.06;
    sim.step();
    assert_eq!(seen(&sim).0.a, 0.06, "shape");
    sim.world_mut().get_mut::<MassProperties>(e).unwrap().mass = 1234.5;
    sim.step();
    assert_eq!(seen(&sim).2, 1234.5, "mass");
    *sim.world_mut().get_mut::<MaterialId>(e).unwrap() = MaterialId(1);
    sim.step();
    assert_eq!(seen(&sim).3, MaterialId(1), "material");
    let d = DVec2::new(0.003, -0.002);
    sim.world_mut().get_mut::<Displacement>(e).unwrap().linear = d;
    sim.step();
    assert_eq!(seen(&sim).1.linear, d, "displacement");
    // A step without a change copies nothing: the snapshot's mass stays
    // what the last copy wrote even when the component is changed behind
    // change detection's back.
    sim.world_mut()
        .get_mut::<MassProperties>(e)
        .unwrap()
        .bypass_change_detection()
        .mass = 1.0;
    sim.step();
    assert_eq!(seen(&sim).2, 1234.5, "a change without change detection was copied");
}

/// A marker a program gives some particles: they move to a table of
/// their own, and the particles' table is no longer in index order.
#[derive(Component)]
struct Marked;

#[test]
fn the_integration_moves_particles_the_same_whatever_the_table_layout() {
    let steps = 400;
    let run = |mark: bool, threads: usize| {
        let config = SimulationConfig {
            threads: Some(threads),
            parallel_threshold: 1,
            reorder: Reordering::OFF,
            ..SimulationConfig::default()
        };
        // 1,500 discs in contact: two chunks of the integration's split,
        // and forces that depend on every position the snapshot holds.
        let mut sim = dense_lattice(config, 30, 50);
        if mark {
            let mut q = sim.world_mut().query::<(Entity, &ParticleId)>();
            let marked: Vec<Entity> = q
                .iter(sim.world())
                .filter(|(_, id)| id.0 % 3 == 1)
                .map(|(e, _)| e)
                .collect();
            for e in marked {
                sim.world_mut().entity_mut(e).insert(Marked);
            }
        }
        for _ in 0..steps {
            sim.step();
        }
        let contacts = sim.pair_contacts().len();
        (sim.particle_states(), sim.diagnostics().kinetic_energy, contacts)
    };
    let (plain, ke_plain, contacts) = run(false, 2);
    assert!(ke_plain > 0.0 && contacts > 1000, "{contacts} contacts");
    for threads in [1, 2] {
        let (marked, ke_marked, _) = run(true, threads);
        // The motion does not depend on the table's layout: each particle
        // is moved by its own force, found by index.
        assert!(marked == plain, "{threads} threads: the marked world moved differently");
        // The energy sums are taken in table order, so they may differ by
        // round-off: 1,500 positive terms, relative error at most about
        // 1,500 ulps (3e-13).
        assert!(
            (ke_marked - ke_plain).abs() <= 1e-12 * ke_plain,
            "kinetic energy {ke_marked} against {ke_plain}"
        );
    }
}
