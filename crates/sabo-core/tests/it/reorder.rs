//! Reordering the particles for memory locality (sabo-core's `reorder`)
//! keeps every particle its id and its motion: a run that reorders gives,
//! particle by particle and contact by contact named by id, what a run
//! that never reorders gives, to round-off; it is bitwise the same for
//! any number of threads, and a run resumed across a reordering is
//! bitwise the straight one.

use sabo_test_support::worlds as common;

use sabo_core::*;

/// Reorder every 100 steps whatever the size and the order (the default
/// waits for 4,096 particles and an order far from local).
const OFTEN: Reordering = Reordering {
    every_steps: 100,
    min_particles: 0,
    min_disorder: 0.0,
};

/// 20 x 20 particles, every third an 8:5 ellipse, each disc with its own size
/// (so that a particle given another's id shows), dropped with small
/// random velocities (up to 1 m/s, so that they collide at once) into a box and spawned in a scrambled order (so that
/// the first reordering moves nearly every index). Particle 7 (by id) is
/// held fixed, so a prescribed motion must follow its particle.
fn scrambled_fill(config: SimulationConfig) -> Simulation {
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    let (cols, rows, pitch) = (20usize, 20usize, 0.15);
    common::add_box(&mut sim, pitch * cols as f64, 10.0, MaterialId(0));
    let mut rng = common::Rng(11);
    let mut specs = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
            let k = specs.len() as f64;
            let shape = if specs.len() % 3 == 0 {
                Shape { a: 0.08, b: 0.05 }
            } else {
                Shape::circle(0.06 + 1e-5 * k)
            };
            let mut spec = ParticleSpec::new(
                shape,
                DVec2::new((c as f64 + 0.5) * pitch, 0.1 + r as f64 * pitch),
                rng.range(0.0, 3.0),
                MaterialId(0),
            );
            spec.velocity.linear = DVec2::new(rng.range(-1.0, 1.0), rng.range(-1.0, 1.0));
            specs.push(spec);
        }
    }
    // A scrambled spawn order: 127 is prime and does not divide 400.
    let n = specs.len();
    for k in 0..n {
        sim.add_particle(specs[(k * 127) % n]).unwrap();
    }
    sim.prescribe_motion(7, Velocity::default()).unwrap();
    sim
}

fn steps(sim: &mut Simulation, n: usize) {
    for _ in 0..n {
        sim.step();
        assert!(sim.diagnostics().end.is_none(), "{:?}", sim.diagnostics().end);
    }
}

/// The largest difference between two runs' particles and contacts, named
/// by id: positions (m), angles (rad), velocities (m/s) and contact normal
/// and shear forces (N); panics if a particle's shape or mass, or the set
/// of touching pairs, differs.
fn largest_difference(a: &mut Simulation, b: &mut Simulation) -> [f64; 4] {
    let (pa, pb) = (a.particle_states(), b.particle_states());
    assert_eq!(pa.len(), pb.len());
    let mut d = [0.0f64; 4];
    for (x, y) in pa.iter().zip(&pb) {
        assert_eq!(x.id, y.id);
        assert!(
            x.shape == y.shape && x.mass == y.mass,
            "particle {} is another particle",
            x.id
        );
        d[0] = d[0].max((x.pose.position - y.pose.position).length());
        d[1] = d[1].max((x.pose.angle - y.pose.angle).abs());
        d[2] = d[2].max((x.velocity.linear - y.velocity.linear).length());
    }
    let (ca, cb) = (a.pair_contacts(), b.pair_contacts());
    let pairs = |c: &[PairContact]| c.iter().map(|c| (c.i, c.j)).collect::<Vec<_>>();
    assert_eq!(pairs(&ca), pairs(&cb), "the touching pairs differ");
    for (x, y) in ca.iter().zip(&cb) {
        assert!(
            (x.detail.normal - y.detail.normal).length() < 1e-6,
            "normal of {}-{}",
            x.i,
            x.j
        );
        d[3] = d[3]
            .max((x.detail.normal_force - y.detail.normal_force).abs())
            .max((x.detail.shear_force - y.detail.shear_force).abs());
    }
    let (wa, wb) = (a.wall_contacts(), b.wall_contacts());
    let keys = |w: &[(u32, ContactState, ContactDetail)]| w.iter().map(|(i, c, _)| (*i, c.partner)).collect::<Vec<_>>();
    assert_eq!(keys(&wa), keys(&wb), "the wall contacts differ");
    for ((_, _, x), (_, _, y)) in wa.iter().zip(&wb) {
        d[3] = d[3]
            .max((x.normal_force - y.normal_force).abs())
            .max((x.shear_force - y.shear_force).abs());
    }
    d
}

/// Runs the fill with and without reordering and compares them by id.
fn compare(base: SimulationConfig, what: &str) {
    let mut plain = scrambled_fill(SimulationConfig {
        reorder: Reordering::OFF,
        ..base.clone()
    });
    let mut reordered = scrambled_fill(SimulationConfig { reorder: OFTEN, ..base });
    steps(&mut plain, 600);
    steps(&mut reordered, 600);
    // The reordering did move the particles' indices, and contacts are
    // owned by the other particle of their pair than in the plain run
    // (the one with the smaller index, not the smaller id).
    let states = reordered.particle_states();
    let moved = states.iter().filter(|p| p.index != p.id).count();
    assert!(moved > 300, "{what}: only {moved} of 400 particles changed index");
    let contacts = reordered.pair_contacts();
    let reowned = contacts
        .iter()
        .filter(|c| states[c.i as usize].index > states[c.j as usize].index)
        .count();
    assert!(
        reowned >= 10,
        "{what}: {reowned} of {} contacts re-owned",
        contacts.len()
    );
    // bevy's table follows the new order: the components are iterated in
    // index order.
    let mut q = reordered.world_mut().query::<&ParticleIndex>();
    let table: Vec<u32> = q.iter(reordered.world()).map(|i| i.0).collect();
    assert!(
        table.windows(2).all(|w| w[0] < w[1]),
        "{what}: the table is not in index order"
    );
    // The held particle is held by id, whatever its index.
    assert_eq!(states[7].velocity, Velocity::default(), "{what}: particle 7 moves");
    let [dx, dphi, dv, df] = largest_difference(&mut plain, &mut reordered);
    // Only the order of the force sums changed: round-off of 1e-16 m at
    // the first contacts, which the colliding fill doubles about every
    // 150 steps (measured: 1e-13 m and 3e-8 N after 650 steps, with
    // rolling resistance a spike of 3e-6 N where a rolling spring reached
    // its limit in one run and not the other; 4e-8 m and 0.2 N after
    // 3,000). A contact re-owned wrongly (a spring or a moment with the
    // wrong sign, a lost history) changes its force by its whole size,
    // tens of newtons here, and moves the bodies by 1e-6 m and more
    // within a few steps: the bounds lie orders of magnitude between the
    // two.
    assert!(
        dx < 1e-11 && dphi < 1e-9 && dv < 1e-8 && df < 1e-4,
        "{what}: {dx:e} m, {dphi:e} rad, {dv:e} m/s, {df:e} N"
    );
}

#[test]
fn a_reordered_run_gives_every_particle_and_contact_what_an_unreordered_one_does() {
    compare(SimulationConfig::default(), "the paper's law");
    compare(
        SimulationConfig {
            rolling: Some(RollingResistance {
                coefficient: 0.1,
                damping_ratio: 0.3,
            }),
            ..SimulationConfig::default()
        },
        "with rolling resistance",
    );
}

/// The state of a run, bit for bit (the checkpoint's bytes).
fn state(sim: &mut Simulation) -> Vec<u8> {
    sim.checkpoint().unwrap().to_bytes()
}

#[test]
fn reordering_runs_are_bitwise_the_same_for_any_thread_count() {
    let run = |threads, threshold| {
        let mut sim = scrambled_fill(SimulationConfig {
            threads: Some(threads),
            parallel_threshold: threshold,
            reorder: OFTEN,
            ..SimulationConfig::default()
        });
        steps(&mut sim, 450);
        state(&mut sim)
    };
    let serial = run(1, usize::MAX);
    for threads in [2, 4] {
        assert!(run(threads, 1) == serial, "{threads} threads differ from one");
    }
}

#[test]
fn a_run_resumed_across_a_reordering_is_the_straight_run() {
    let config = SimulationConfig {
        reorder: OFTEN,
        ..SimulationConfig::default()
    };
    let mut straight = scrambled_fill(config.clone());
    steps(&mut straight, 290);
    let at_290 = state(&mut straight);
    steps(&mut straight, 160);
    // Stopped after the reordering of step 200 and before that of 300; the
    // resumed world is built in spawn order and gets the indices back.
    let mut first = scrambled_fill(config.clone());
    steps(&mut first, 250);
    let c = Checkpoint::from_bytes(&first.checkpoint().unwrap().to_bytes()).unwrap();
    let mut resumed = scrambled_fill(config);
    resumed.restore(&c).unwrap();
    assert!(resumed.particle_states().iter().any(|p| p.index != p.id));
    // Before the next reordering as well as after it: the energies are
    // summed in the order of bevy's table, which the restore puts back
    // in index order (a reordering would do it too).
    steps(&mut resumed, 40);
    assert!(state(&mut resumed) == at_290, "at step 290");
    steps(&mut resumed, 160);
    assert!(state(&mut resumed) == state(&mut straight));
}

#[test]
fn the_disorder_of_a_random_order_is_high_and_of_the_reordered_one_low() {
    // 100 x 60 discs apart on a lattice (no contacts), spawned in a random
    // order: more than a segment of 1,024, so band-order neighbours of a
    // random order lie about n / 3 indices apart, nearly all beyond 1,024.
    let (cols, rows) = (100, 60);
    let mut order: Vec<usize> = (0..cols * rows).collect();
    let mut rng = sabo_test_support::worlds::Rng(5);
    for k in (1..order.len()).rev() {
        let j = (rng.uniform() * (k + 1) as f64) as usize;
        order.swap(k, j.min(k));
    }
    let config = SimulationConfig {
        reorder: Reordering {
            every_steps: 1,
            min_particles: 1,
            min_disorder: 0.1,
        },
        ..SimulationConfig::default()
    };
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    sabo_test_support::worlds::add_box(&mut sim, 0.2 * cols as f64, 20.0, MaterialId(0));
    for k in order {
        let (c, r) = (k % cols, k / cols);
        let at = DVec2::new((c as f64 + 0.5) * 0.2, 0.2 + r as f64 * 0.2);
        sim.add_particle(ParticleSpec::new(Shape::circle(0.07), at, 0.0, MaterialId(0)))
            .unwrap();
    }
    let random = sim.particle_disorder();
    // Of 5,999 neighbour pairs, those within 1,024 of each other by
    // chance are about 2 x 1,024 / 6,000 = 34 %: the disorder is near
    // 0.66, far above the threshold of 0.1.
    assert!(random > 0.5, "disorder of a random order {random}");
    sim.step();
    // In the band order itself only neighbours across a band's edge lie
    // far apart (a box 20 m wide: 5 bands of 32 diameters, 4.5 m, so 4
    // of 5,999 pairs).
    let reordered = sim.particle_disorder();
    assert!(reordered < 0.01, "disorder after the reordering {reordered}");
    assert!(sim.particle_states().iter().any(|p| p.index != p.id));
}

/// A program's own component on some particles: they live in a table of
/// their own.
#[derive(bevy_ecs::component::Component)]
struct Tag(u32);

#[test]
fn the_table_sort_sorts_every_table_keeps_components_and_leaves_no_room_behind() {
    let mut sim = scrambled_fill(SimulationConfig {
        reorder: OFTEN,
        ..SimulationConfig::default()
    });
    let mut q = sim.world_mut().query::<(bevy_ecs::entity::Entity, &ParticleId)>();
    let tagged: Vec<_> = q
        .iter(sim.world())
        .filter(|(_, id)| id.0 % 3 == 1)
        .map(|(e, id)| (e, id.0))
        .collect();
    for (e, id) in tagged {
        sim.world_mut().entity_mut(e).insert(Tag(id));
    }
    // Reorderings at steps 0 and 100, each followed by the table sort.
    steps(&mut sim, 150);
    let states = sim.particle_states();
    assert!(states.iter().filter(|p| p.index != p.id).count() > 300);
    let world = sim.world_mut();
    let mut q = world.query::<(bevy_ecs::entity::Entity, &ParticleIndex, &ParticleId, Option<&Tag>)>();
    let mut tables: Vec<(bevy_ecs::storage::TableId, Vec<u32>)> = Vec::new();
    for (e, index, id, tag) in q.iter(world) {
        // The program's component stayed with its particle.
        assert_eq!(tag.map(|t| t.0), (id.0 % 3 == 1).then_some(id.0), "particle {}", id.0);
        let table = world.entity(e).location().table_id;
        match tables.iter_mut().find(|(t, _)| *t == table) {
            Some((_, rows)) => rows.push(index.0),
            None => tables.push((table, vec![index.0])),
        }
    }
    assert_eq!(tables.len(), 2, "tagged and untagged particles in tables of their own");
    for (_, rows) in &tables {
        assert!(
            rows.windows(2).all(|w| w[0] < w[1]),
            "a table out of index order: {rows:?}"
        );
    }
    // The sort moves particles one at a time through the marker's tables:
    // each ever held one row, so an empty table has room for a handful
    // (bevy grows a table to at least 4 rows, then doubles), never for a
    // table's 133 or 267 particles, which it would keep for good.
    for t in world.storages().tables.iter() {
        if t.entity_count() == 0 {
            assert!(
                t.entity_capacity() <= 8,
                "an empty table keeps room for {} rows",
                t.entity_capacity()
            );
        }
    }
}
