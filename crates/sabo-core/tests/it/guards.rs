//! The numerical guards stop a run that goes wrong, in the step it does,
//! and say what, where and why. (That a load's work is not taken for
//! energy from nowhere is shown by the plugin test: its constant push from
//! rest without gravity runs its full second under the default guards.)

use sabo_test_support::worlds as common;

use bevy_ecs::prelude::*;
use sabo_core::guards::OverlapContact;
use sabo_core::*;

fn trip(sim: &mut Simulation) -> GuardTrip {
    let end = sim.run();
    assert!(matches!(end, RunEnd::Diverged { .. }), "{end:?}");
    let t = sim.diagnostics().guard.clone().expect("a guard trip");
    assert_eq!(t.step, sim.time().step);
    assert!(t.message.contains(&format!("step {}", t.step)), "{}", t.message);
    assert!(t.message.contains("Likely cause"), "{}", t.message);
    t
}

/// The step (0-based count before it) and particle a test system poisons.
const POISON_AT: u64 = 250;
const POISONED: u32 = 37;

fn poison(time: Res<SimTime>, mut q: Query<(&ParticleIndex, &mut Force)>) {
    if time.step == POISON_AT {
        for (i, mut f) in &mut q {
            if i.0 == POISONED {
                f.force.y = f64::NAN;
            }
        }
    }
}

#[test]
fn nan_from_a_system_is_caught_in_the_step_it_appears() {
    let mut sim = common::lattice_of_discs(SimulationConfig::default(), 10, 18, 179, 3);
    sim.add_systems(poison.in_set(BoundaryLoads).after(CoreLoads));
    let t = trip(&mut sim);
    assert_eq!(t.kind, GuardKind::NonFinite);
    // The system runs in step POISON_AT + 1 (steps counted from 1).
    assert_eq!(t.step, POISON_AT + 1);
    assert_eq!(t.particles, vec![POISONED]);
    assert!(t.message.contains(&format!("particle {POISONED}")), "{}", t.message);
}

#[test]
fn a_time_step_far_too_large_stops_with_the_cause() {
    let mut probe = common::lattice_of_discs(SimulationConfig::default(), 10, 18, 179, 3);
    let crit = probe.critical_time_step();
    let config = SimulationConfig {
        dt: 3.0 * crit,
        ..SimulationConfig::default()
    };
    let mut sim = common::lattice_of_discs(config, 10, 18, 179, 3);
    let t = trip(&mut sim);
    assert!(t.message.contains("too large for the stiffness"), "{}", t.message);
    assert!(!t.particles.is_empty());
    // Long before the run's 60 s: within a second of simulated time.
    assert!(t.time < 1.0, "{t:?}");
    eprintln!("dt = 3 x critical: {}", t.message);
}

/// k_n = 1e3 N/m under a 7 cm disc's weight (about 406 N per m of
/// thickness): a static overlap of 0.4 m, far past half the radius, with a
/// critical step of 0.4 s, so nothing else goes wrong first.
fn soft_law() -> ContactLaw {
    ContactLaw {
        stiffness: Stiffness::Constant { normal: 1e3 },
        ..ContactLaw::default()
    }
}

#[test]
fn a_soft_contact_sinking_deep_trips_the_overlap_guard() {
    let config = SimulationConfig {
        law: soft_law(),
        ..SimulationConfig::default()
    };
    let mut sim = common::lattice_of_discs(config, 10, 1, 10, 3);
    let t = trip(&mut sim);
    assert_eq!(t.kind, GuardKind::Overlap);
    assert!(t.value > 0.5 && t.limit == 0.5, "{t:?}");
    assert!(t.message.contains("wall 0"), "{}", t.message);
    eprintln!("soft contact: {}", t.message);
}

#[test]
fn a_particle_thrown_out_of_an_open_frame_trips_the_frame_guard() {
    let mut sim = Simulation::new(SimulationConfig::default(), vec![Material::paper_fill()]);
    let m = MaterialId(0);
    sim.add_wall(WallSpec::fixed(DVec2::new(0.0, 0.0), DVec2::new(2.0, 0.0), m))
        .unwrap();
    sim.add_wall(WallSpec::fixed(DVec2::new(0.0, 5.0), DVec2::new(0.0, 0.0), m))
        .unwrap();
    for k in 0..3 {
        let mut spec = ParticleSpec::new(Shape::circle(0.07), DVec2::new(0.5 + 0.2 * k as f64, 1.0), 0.0, m);
        if k == 2 {
            spec.velocity.linear = DVec2::new(50.0, 0.0);
        }
        sim.add_particle(spec).unwrap();
    }
    let t = trip(&mut sim);
    assert_eq!(t.kind, GuardKind::LeftFrame);
    assert_eq!(t.particles, vec![2]);
    // The box is x in [0, 2], y in [0, 5]: margin 0.5 x 5 m, so the
    // particle leaves at x > 4.5 m, about (4.5 - 0.9) / 50 s after the start.
    assert!((t.time - 3.6 / 50.0).abs() < 2e-3, "{t:?}");
    eprintln!("thrown out: {}", t.message);
}

/// Energy from nowhere, as an unstable scheme makes it: every speed grows
/// by 1% a step after the integration, outside any load (so no work of a
/// load accounts for it).
const INFLATION: f64 = 1.01;

fn inflate(mut q: Query<&mut Velocity>) {
    for mut v in &mut q {
        v.linear *= INFLATION;
    }
}

#[test]
fn energy_from_nowhere_trips_the_energy_guard() {
    let config = SimulationConfig {
        gravity: DVec2::ZERO,
        ..SimulationConfig::default()
    };
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    let mut spec = ParticleSpec::new(Shape::circle(0.07), DVec2::ZERO, 0.0, MaterialId(0));
    spec.velocity.linear = DVec2::new(1.0, 0.0);
    sim.add_particle(spec).unwrap();
    sim.add_systems(inflate.in_set(SimSet::Integrate).after(sabo_core::integrate::integrate));
    let t = trip(&mut sim);
    assert_eq!(t.kind, GuardKind::EnergyGrowth);
    // No gravity, walls or loads: KE_n = KE_0 1.01^(2n) and the bound is
    // 10 KE_1, passed first when 2 (n - 1) ln 1.01 > ln 10: n = 117.
    let n = 1 + (10f64.ln() / (2.0 * INFLATION.ln())).floor() as u64 + 1;
    assert_eq!(t.step, n, "{t:?}");
    assert_eq!(t.particles, vec![0]);
}

#[test]
fn a_guard_turned_off_does_not_trip() {
    let control = RunControl {
        rest: None,
        time_limit: 0.3,
    };
    let config = SimulationConfig {
        law: soft_law(),
        control,
        guards: GuardLimits {
            max_overlap_ratio: None,
            ..GuardLimits::default()
        },
        ..SimulationConfig::default()
    };
    let mut sim = common::lattice_of_discs(config, 10, 1, 10, 3);
    assert!(
        matches!(sim.run(), RunEnd::TimeLimit { .. }),
        "{:?}",
        sim.diagnostics().guard
    );
    assert!(sim.diagnostics().max_overlap_ratio > 0.5);
}

/// The overlap guard's measure, the deepest overlap relative to the
/// smaller of the two bodies' smallest semi-axes (the particle's own at a
/// wall), is what the contact lists say: in a box of discs of two sizes
/// and 2:1 ellipses settling under gravity, the diagnostics' ratio and
/// contact are the largest `overlap / size` over every pair and wall
/// contact, each size computed here from the shapes. A size taken from
/// the wrong body, or the larger instead of the smaller, moves the
/// maximum in this mix of sizes. Two arrangements: the mix on the floor
/// too (the deepest is a wall contact, of a small body), and large discs
/// on the floor under the mix (the deepest is a pair's, of unequal
/// bodies).
#[test]
fn the_deepest_overlap_is_measured_against_the_smaller_body_of_each_pair() {
    deepest_overlap_in_a_mix(false);
    deepest_overlap_in_a_mix(true);
}

fn deepest_overlap_in_a_mix(large_on_the_floor: bool) {
    let control = RunControl {
        rest: None,
        time_limit: 1.0,
    };
    let config = SimulationConfig {
        law: ContactLaw {
            stiffness: Stiffness::Constant { normal: 1e7 },
            ..ContactLaw::default()
        },
        control,
        ..SimulationConfig::default()
    };
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    common::add_box(&mut sim, 1.0, 5.0, MaterialId(0));
    let mut rng = common::Rng(11);
    for k in 0..60 {
        let (c, r) = (k % 6, k / 6);
        let floor = large_on_the_floor && r < 2;
        let shape = match (floor, k % 3) {
            (true, _) | (_, 1) => Shape::circle(0.07),
            (_, 0) => Shape::circle(0.03),
            _ => Shape { a: 0.08, b: 0.04 },
        };
        let mut spec = ParticleSpec::new(
            shape,
            DVec2::new(0.09 + c as f64 * 0.165, 0.1 + r as f64 * 0.17),
            rng.range(0.0, 3.0),
            MaterialId(0),
        );
        spec.velocity.linear = DVec2::new(rng.range(-0.1, 0.1), 0.0);
        sim.add_particle(spec).unwrap();
    }
    assert!(
        matches!(sim.run(), RunEnd::TimeLimit { .. }),
        "{:?}",
        sim.diagnostics().guard
    );
    let smallest: Vec<f64> = sim.particle_states().iter().map(|p| p.shape.a.min(p.shape.b)).collect();
    let mut ratios: Vec<(f64, OverlapContact)> = Vec::new();
    for p in sim.pair_contacts() {
        let size = smallest[p.i as usize].min(smallest[p.j as usize]);
        let at = OverlapContact {
            owner: p.i,
            partner: p.j,
            wall: false,
        };
        ratios.push((p.state.overlap / size, at));
    }
    let pairs = ratios.len();
    for (i, c, _) in sim.wall_contacts() {
        let at = OverlapContact {
            owner: i,
            partner: c.partner,
            wall: true,
        };
        ratios.push((c.overlap / smallest[i as usize], at));
    }
    // Not vacuous: pairs of unequal bodies and wall contacts both occur.
    assert!(
        pairs > 30 && ratios.len() > pairs + 5,
        "{pairs} pairs of {}",
        ratios.len()
    );
    let (want, at) = ratios.iter().copied().fold(
        (f64::MIN, None),
        |(best, at), (r, c)| {
            if r > best { (r, Some(c)) } else { (best, at) }
        },
    );
    let d = sim.diagnostics();
    // The tally compares ratios by cross-multiplication and divides once:
    // the same quotient to round-off (a few ulps).
    assert!(
        (d.max_overlap_ratio - want).abs() <= 1e-12 * want,
        "{} against {want}",
        d.max_overlap_ratio
    );
    let got = d.max_overlap_contact.expect("a deepest contact");
    assert_eq!(got.wall, !large_on_the_floor, "{got:?}");
    let same_pair = |c: OverlapContact| {
        c.wall == got.wall
            && ((c.owner, c.partner) == (got.owner, got.partner)
                || (!c.wall && (c.partner, c.owner) == (got.owner, got.partner)))
    };
    assert!(same_pair(at.expect("a contact")), "{got:?} against {at:?}");
}
