//! Rolling resistance (Ai et al. 2011's model C, docs/physics.md section 4)
//! against closed forms: a rolling disc stops within the distance the
//! limit moment allows, and a disc is held on an incline up to
//! `atan(mu_r)`; the rolling springs survive a checkpoint. Local damping
//! (docs/physics.md section 5) and prescribed motion at the core's level.

use sabo_core::checkpoint::world;
use sabo_core::*;
use sabo_test_support::physics::*;
use sabo_test_support::worlds as common;

const R: f64 = 0.07;
const G: f64 = units::STANDARD_GRAVITY;
const MU_R: f64 = 0.1;

fn rolling(mu_r: f64) -> Option<RollingResistance> {
    Some(RollingResistance {
        coefficient: mu_r,
        damping_ratio: 0.3,
    })
}

/// A disc of radius R touching the floor (friction 0.5) at the paper's
/// step, constant `k_n` = [`SLIDING_STIFFNESS`], gravity `gravity`, with
/// rolling resistance `rr`.
fn disc_on_floor(gravity: DVec2, rr: Option<RollingResistance>) -> Simulation {
    let law = ContactLaw {
        stiffness: Stiffness::Constant {
            normal: SLIDING_STIFFNESS,
        },
        ..ContactLaw::default()
    };
    let mut cfg = config(PAPER_DT, gravity, law, Integrator::SymplecticEuler);
    cfg.rolling = rr;
    above_floor(cfg, 0.5, Shape::circle(R), 0.0, 0.0, Velocity::default())
}

fn steps(sim: &mut Simulation, n: usize) {
    for _ in 0..n {
        sim.step();
    }
}

/// Settles the disc, then sets it rolling along +x at `v0` (`omega = -v0 /
/// R`, no slip); returns the start x.
fn launch_rolling(sim: &mut Simulation, v0: f64) -> f64 {
    steps(sim, 500);
    let x0 = sim.particle_states()[0].pose.position.x;
    set_velocity(
        sim,
        0,
        Velocity {
            linear: DVec2::new(v0, 0.0),
            angular: -v0 / R,
        },
    );
    x0
}

#[test]
fn a_rolling_disc_stops_within_the_analytic_distance() {
    // The limit moment mu_r R m g opposes the rolling: with I = m R^2 / 2,
    // the deceleration is (2/3) mu_r g and the disc stops after
    // s = 3 v0^2 / (4 mu_r g) = 0.1912 m at v0 = 0.5 m/s, in t = 0.76 s.
    let v0 = 0.5;
    let s_analytic = 3.0 * v0 * v0 / (4.0 * MU_R * G);
    // Without the rolling dashpot (eta_r = 0) the moment is the spring's
    // alone, at its limit all the way: the closed form's case.
    let elastic = Some(RollingResistance {
        coefficient: MU_R,
        damping_ratio: 0.0,
    });
    let mut sim = disc_on_floor(DVec2::new(0.0, -G), elastic);
    let x0 = launch_rolling(&mut sim, v0);
    steps(&mut sim, 15_000);
    // After twice the stopping time it only rocks on the rolling spring
    // (nothing damps that without eta_r), by its wind-up, below.
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for _ in 0..5_000 {
        sim.step();
        let x = sim.particle_states()[0].pose.position.x - x0;
        (lo, hi) = (lo.min(x), hi.max(x));
    }
    // The spring winds up by M_max / k_r = m g / (2.25 k_n mu_r R), 2.6e-3
    // rad or 1.8e-4 m of rolling (1e-3 of s), before the limit holds, and
    // rocks by as much after; the lever arm is R less the overlap m g / k_n
    // (6e-4 of R): 0.5% holds them all with room.
    assert!(hi - lo < 4e-4, "still rolling: {lo} .. {hi} m");
    let s = 0.5 * (lo + hi);
    eprintln!("rolling disc, eta_r = 0: s = {s} m (rocking {lo} .. {hi}), closed form {s_analytic} m");
    assert!(
        (s - s_analytic).abs() < 0.005 * s_analytic,
        "rolled {s} m, expected {s_analytic} m"
    );
    // With the default dashpot (eta_r = 0.3) it comes to rest. The dashpot
    // acts only below the limit, but there it is strong: at the launch,
    // while the spring winds up (0.4 ms), C_r omega is about 28 times the
    // limit moment and takes about 1.3% of the speed, so the disc stops
    // 2-3% short of the closed form.
    let mut sim = disc_on_floor(DVec2::new(0.0, -G), rolling(MU_R));
    let x0 = launch_rolling(&mut sim, v0);
    steps(&mut sim, 20_000);
    let p = sim.particle_states()[0];
    assert!(p.velocity.linear.length() < 1e-4, "{:?}", p.velocity);
    let s = p.pose.position.x - x0;
    eprintln!("rolling disc, eta_r = 0.3: s = {s} m");
    assert!(
        s < s_analytic && s > 0.96 * s_analytic,
        "rolled {s} m, expected a little less than {s_analytic} m"
    );
    // Without rolling resistance the same disc rolls on at v0.
    let mut free = disc_on_floor(DVec2::new(0.0, -G), None);
    let x0 = launch_rolling(&mut free, v0);
    steps(&mut free, 10_000);
    let p = free.particle_states()[0];
    assert!((p.velocity.linear.x - v0).abs() < 1e-3 * v0, "{:?}", p.velocity);
    assert!(p.pose.position.x - x0 > 0.99 * v0);
}

/// Gravity of magnitude g tilted by `beta` towards +x: a floor inclined by
/// `beta`, downhill along +x.
fn incline(beta_deg: f64) -> DVec2 {
    let b = beta_deg.to_radians();
    DVec2::new(G * b.sin(), -G * b.cos())
}

#[test]
fn rolling_resistance_holds_a_disc_on_an_incline_up_to_atan_mu_r() {
    // Held while the friction's moment m g sin(beta) R stays below the
    // limit mu_r R m g cos(beta): tan(beta) <= mu_r, beta <= 5.71 deg.
    let limit = MU_R.atan().to_degrees();
    assert!((limit - 5.711).abs() < 1e-3);
    // 5 deg: held (it creeps by the spring's wind-up, m g sin(beta) R /
    // k_r of rotation, about 2e-4 m, then stays).
    let mut sim = disc_on_floor(incline(5.0), rolling(MU_R));
    steps(&mut sim, 500);
    let x0 = sim.particle_states()[0].pose.position.x;
    steps(&mut sim, 10_000);
    let p = sim.particle_states()[0];
    eprintln!("disc at 5 deg: moved {} m", p.pose.position.x - x0);
    assert!(
        (p.pose.position.x - x0).abs() < 1e-3,
        "moved {}",
        p.pose.position.x - x0
    );
    assert!(p.velocity.linear.length() < 1e-4, "{:?}", p.velocity);
    // 6.5 deg: it rolls down with a = (2/3) g (sin(beta) - mu_r cos(beta))
    // (rolling, the limit moment against it): 0.0902 m/s^2.
    let b = 6.5f64.to_radians();
    let a = 2.0 / 3.0 * G * (b.sin() - MU_R * b.cos());
    let mut sim = disc_on_floor(incline(6.5), rolling(MU_R));
    steps(&mut sim, 500);
    let (x0, v0) = {
        let p = sim.particle_states()[0];
        (p.pose.position.x, p.velocity.linear.x)
    };
    steps(&mut sim, 10_000);
    let p = sim.particle_states()[0];
    let expected = v0 * 1.0 + 0.5 * a * 1.0;
    eprintln!(
        "disc at 6.5 deg: moved {} m in 1 s, closed form {expected} m",
        p.pose.position.x - x0
    );
    // 2%: the spring's wind-up at the start (1e-4 m) and the overlap's
    // change of the lever arm; the law is otherwise the closed form's.
    assert!(
        (p.pose.position.x - x0 - expected).abs() < 0.02 * expected,
        "moved {} m in 1 s, expected {expected} m",
        p.pose.position.x - x0
    );
    // Without rolling resistance 5 deg is no obstacle: a = (2/3) g sin(beta).
    let mut free = disc_on_floor(incline(5.0), None);
    steps(&mut free, 10_500);
    assert!(free.particle_states()[0].velocity.linear.x > 0.5);
}

#[test]
fn the_rolling_springs_survive_a_checkpoint() {
    let make = || {
        let cfg = SimulationConfig {
            rolling: rolling(0.2),
            ..SimulationConfig::default()
        };
        common::lattice_of_discs(cfg, 10, 18, 179, 3)
    };
    let mut straight = make();
    steps(&mut straight, 4000);
    let mut first = make();
    steps(&mut first, 2500);
    let springs: f64 = contacts(&mut first).iter().map(|c| c.springs.rolling.abs()).sum();
    assert!(springs > 0.0, "no rolling spring loaded: the test means nothing");
    let bytes = first.checkpoint().unwrap().to_bytes();
    let mut resumed = make();
    resumed.restore(&Checkpoint::from_bytes(&bytes).unwrap()).unwrap();
    steps(&mut resumed, 1500);
    assert!(world::capture(resumed.world_mut()).unwrap() == world::capture(straight.world_mut()).unwrap());
    // A world without rolling resistance refuses it, and the other way.
    let mut plain = common::lattice_of_discs(SimulationConfig::default(), 10, 18, 179, 3);
    let e = plain.restore(&Checkpoint::from_bytes(&bytes).unwrap()).unwrap_err();
    assert!(e.to_string().contains("rolling resistance"), "{e}");
    let mut p = common::lattice_of_discs(SimulationConfig::default(), 10, 18, 179, 3);
    steps(&mut p, 10);
    let plain_bytes = p.checkpoint().unwrap().to_bytes();
    let e = make()
        .restore(&Checkpoint::from_bytes(&plain_bytes).unwrap())
        .unwrap_err();
    assert!(e.to_string().contains("rolling resistance"), "{e}");
}

#[test]
fn local_damping_opposes_the_velocity_of_each_degree_of_freedom() {
    let f = Force {
        force: DVec2::new(10.0, -4.0),
        moment: 2.0,
    };
    let v = Velocity {
        linear: DVec2::new(1.0, 0.0),
        angular: -3.0,
    };
    let d = integrate::local_damping(0.7, &f, &v);
    // F_x along v_x: reduced by 0.7 |F_x|; v_y = 0: untouched; the moment
    // against the spin: increased by 0.7 |M| (Cundall 1987).
    assert_eq!(d.force, DVec2::new(10.0 - 7.0, -4.0));
    assert!((d.moment - (2.0 + 1.4)).abs() < 1e-15);
}

#[test]
fn local_damping_brings_a_bouncing_disc_to_rest_and_off_changes_nothing() {
    // A disc dropped on an undamped contact (zeta = 0): without local
    // damping it bounces for ever; with alpha = 0.7 it comes to rest.
    let law = constant_law(1e7, 0.0, TensionRule::Spring);
    let drop = |alpha: f64| {
        let mut cfg = config(PAPER_DT, DVec2::new(0.0, -G), law, Integrator::SymplecticEuler);
        cfg.local_damping = alpha;
        let mut sim = above_floor(cfg, 0.5, Shape::circle(R), 0.0, 0.01, Velocity::default());
        steps(&mut sim, 10_000);
        sim.particle_states()[0]
    };
    let damped = drop(0.7);
    assert!(damped.velocity.linear.length() < 1e-6, "{:?}", damped.velocity);
    let undamped = drop(0.0);
    assert!(kinetic_energy(&[undamped]) > 1e-3, "{:?}", undamped.velocity);
    // Off (0) is the plain integrator bit for bit: a world built without
    // the field set steps the same.
    let mut plain = above_floor(
        config(PAPER_DT, DVec2::new(0.0, -G), law, Integrator::SymplecticEuler),
        0.5,
        Shape::circle(R),
        0.0,
        0.01,
        Velocity::default(),
    );
    steps(&mut plain, 10_000);
    assert_eq!(plain.particle_states()[0], undamped);
}

#[test]
fn a_prescribed_particle_ignores_its_forces_and_leaves_the_rest_sums() {
    let cfg = config(
        PAPER_DT,
        DVec2::new(0.0, -G),
        ContactLaw::default(),
        Integrator::SymplecticEuler,
    );
    let mut sim = above_floor(cfg, 0.5, Shape::circle(R), 0.0, 0.05, Velocity::default());
    let v = Velocity {
        linear: DVec2::new(0.1, 0.0),
        angular: 1.0,
    };
    sim.prescribe_motion(0, v).unwrap();
    assert!(sim.prescribe_motion(1, v).is_err());
    steps(&mut sim, 1000);
    let p = sim.particle_states()[0];
    assert_eq!(p.velocity, v);
    // 1000 steps of 0.1 m/s * 1e-4 s, to the rounding of the additions.
    assert!((p.pose.position.x - 0.01).abs() < 1e-12);
    assert!((p.pose.position.y - (R + 0.05)).abs() < 1e-12, "gravity moved it");
    // Its weight and reaction are no unbalanced force of the free fill.
    assert_eq!(sim.diagnostics().weight, 0.0);
    assert_eq!(sim.diagnostics().unbalanced_force, 0.0);
}

#[test]
fn a_world_with_fixed_particles_and_local_damping_resumes_bitwise() {
    let make = || {
        let cfg = SimulationConfig {
            local_damping: 0.7,
            ..SimulationConfig::default()
        };
        let mut sim = common::lattice_of_discs(cfg, 10, 18, 179, 3);
        // The first row fixed where it was placed: a rough base.
        for k in 0..10 {
            sim.prescribe_motion(k, Velocity::default()).unwrap();
        }
        sim
    };
    let mut straight = make();
    steps(&mut straight, 4000);
    let mut first = make();
    steps(&mut first, 2500);
    let bytes = first.checkpoint().unwrap().to_bytes();
    let mut resumed = make();
    resumed.restore(&Checkpoint::from_bytes(&bytes).unwrap()).unwrap();
    steps(&mut resumed, 1500);
    assert!(straight.diagnostics().particle_contacts > 0);
    assert!(world::capture(resumed.world_mut()).unwrap() == world::capture(straight.world_mut()).unwrap());
    // A world whose particles are all free refuses it.
    let mut free = common::lattice_of_discs(
        SimulationConfig {
            local_damping: 0.7,
            ..SimulationConfig::default()
        },
        10,
        18,
        179,
        3,
    );
    let e = free.restore(&Checkpoint::from_bytes(&bytes).unwrap()).unwrap_err();
    assert!(e.to_string().contains("prescribed motions"), "{e}");
}
