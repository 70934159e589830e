//! A single particle at rest on a horizontal wall under gravity
//! (docs/physics.md sections 3-5): the wall carries the weight, a flat ellipse
//! stays flat, and an ellipse stood on its tip, slightly tilted, falls over,
//! which is the ellipse-only effect that the normal force makes a moment
//! (section 3). A disc stood the same way does not turn at all.
//!
//! The particles start touching the wall (no overlap, no force) and at rest,
//! so they sink in by `m g / k_n` and settle.

use sabo_test_support::physics;

use std::f64::consts::{FRAC_PI_2, PI};

use physics::*;
use sabo_core::*;

const G: f64 = units::STANDARD_GRAVITY;
/// The paper's step (docs/physics.md section 7), that of [`on_floor`].
const DT: f64 = PAPER_DT;

/// The laws the settling tests run under: the paper's (eq. 19 stiffness,
/// `eta_n = 2 sqrt(m k_n)`, critical at a wall), and a constant stiffness
/// with a lighter damping ratio 0.3.
fn laws() -> [(&'static str, ContactLaw); 2] {
    [
        ("paper", ContactLaw::default()),
        ("constant k, zeta 0.3", constant_law(1e7, 0.3, TensionRule::Spring)),
    ]
}

/// Settles for 0.3 s and checks the wall load against the weight.
///
/// At rest the particle's acceleration is zero, so the contact force equals
/// the weight whatever the stiffness; what is left is the decay of the
/// bounce. The slowest case is `zeta = 0.3` with `k = 1e7` N/m on the 34 kg
/// ellipse: `omega = 540/s`, decay rate `zeta omega = 160/s`, so after 0.3
/// s the bounce is `exp(-49)` of the (sub-millimetre) start: far below the
/// 1e-6 asked. The eq. 19 stiffness grows with the contact width and is
/// stiffer still. The horizontal load is zero by symmetry (round-off).
fn settle_and_check(shape: Shape, name: &str, law: ContactLaw) -> Simulation {
    let mut sim = on_floor(shape, 0.0, law, 0.577);
    for _ in 0..3000 {
        sim.step();
    }
    // The weight from its definition, `rho pi a b t g` (t = 1 m), not from
    // the engine.
    let weight = mass(shape.a, shape.b) * G;
    let load = sim.wall_loads()[0].clone();
    let s = sim.particle_states()[0];
    // The load is what the particle applies to the wall: downward.
    let rel = (-load.force.y - weight) / weight;
    eprintln!(
        "{shape:?} {name}: weight {weight:.6} N, wall load {:?}, relative error {rel:.2e}, speed {:.1e}, angle {:e}",
        load.force,
        s.velocity.linear.length(),
        s.pose.angle
    );
    assert_eq!(load.contacts, 1);
    assert!(
        rel.abs() < 1e-6,
        "{shape:?} {name}: wall load {} vs weight {weight}",
        -load.force.y
    );
    assert!(
        load.force.x.abs() < 1e-9 * weight,
        "{shape:?} {name}: horizontal load {}",
        load.force.x
    );
    assert!(
        s.velocity.linear.length() < 1e-6,
        "{shape:?} {name}: still moving {:?}",
        s.velocity
    );
    sim
}

#[test]
fn disc_at_rest_on_wall_carries_its_weight() {
    for (name, law) in laws() {
        settle_and_check(Shape::circle(0.07), name, law);
    }
}

/// An ellipse of aspect 2.5 lying flat: the contact is at the end of the
/// minor axis, the lever arm is parallel to the normal, and no moment
/// arises, so the angle stays at zero (to round-off in the chord midpoint,
/// bounded here by 1e-12 rad).
#[test]
fn flat_ellipse_stays_flat_and_carries_its_weight() {
    for (name, law) in laws() {
        let mut sim = settle_and_check(Shape { a: 0.1, b: 0.04 }, name, law);
        let s = sim.particle_states()[0];
        assert!(
            s.pose.angle.abs() < 1e-12,
            "{name}: the flat ellipse turned to {}",
            s.pose.angle
        );
        assert!(
            s.velocity.angular.abs() < 1e-9,
            "{name}: it spins at {}",
            s.velocity.angular
        );
    }
}

/// Angle of the major axis from the horizontal, in `[0, pi/2]`.
fn tilt_from_flat(angle: f64) -> f64 {
    let a = angle.rem_euclid(PI);
    a.min(PI - a)
}

/// An ellipse (a = 0.1 m, b = 0.04 m) stood on its tip, 3 degrees from
/// vertical, with the paper's law and friction. The contact normal is
/// vertical but the contact point lies off the vertical through the centre,
/// so the normal force makes a moment and the ellipse falls towards its
/// lean. Linearised as an inverted pendulum rolling on its tip (radius of
/// curvature `b^2/a`, inertia `I + m a^2` about the contact), the tilt
/// grows as `theta_0 cosh(lambda t)` with `lambda = sqrt(g (a - b^2/a) /
/// ((a^2 + b^2)/4 + a^2)) = 8.0/s`, which reaches pi/2 at 0.51 s (the
/// nonlinear fall is faster): it must pass flat within 1 s (measured 0.50
/// s), turning clockwise (the top leans to +x), the centre moving to +x.
///
/// A disc "stood" at the same angle is the control: its lever arm is
/// parallel to the normal, so it never turns.
#[test]
fn ellipse_tilted_on_its_tip_falls_over() {
    let start = FRAC_PI_2 - 3f64.to_radians();
    let mut sim = on_floor(Shape { a: 0.1, b: 0.04 }, start, ContactLaw::default(), 0.577);
    let mut flat_at = None;
    for k in 0..10_000 {
        sim.step();
        let s = sim.particle_states()[0];
        if tilt_from_flat(s.pose.angle) < 0.05 {
            flat_at = Some(((k + 1) as f64 * DT, s));
            break;
        }
    }
    let (t, s) = flat_at.expect("the ellipse did not fall over within 1 s");
    eprintln!(
        "ellipse on its tip: flat after {t:.4} s, at {:?}, spin {}",
        s.pose.position, s.velocity.angular
    );
    assert!(
        s.velocity.angular < 0.0 && s.pose.position.x > 0.05,
        "fell the wrong way: {s:?}"
    );

    let mut disc = on_floor(Shape::circle(0.07), start, ContactLaw::default(), 0.577);
    for _ in 0..3000 {
        disc.step();
    }
    let d = disc.particle_states()[0];
    assert!(
        d.velocity.angular.abs() < 1e-12 && (d.pose.angle - start).abs() < 1e-12,
        "the disc turned: {d:?}"
    );
}

/// Falling from its tip, the ellipse drops its centre by `a - b` and rolls
/// through flat with most of that energy. A rolling contact does no work on
/// the dashpots (the contact point does not move), and the law has no
/// rolling resistance, so with the paper's friction (0.577, enough to roll
/// without slip) it rocks almost up to its other tip and back for many
/// seconds: "ends near flat" needs a way to lose the energy. With friction
/// 0.1 the contact slips during the swings and friction dissipates most of
/// the energy within 2.4 s. What is left is a small rocking about flat that
/// rolls without slipping and is therefore undamped; it is measured in the
/// window 2.4-3.2 s at up to 0.09 rad with a kinetic energy up to 1.3% of
/// the drop. The bounds (0.15 rad, 5%) hold it to "near flat" while the
/// start is 1.52 rad from flat and a rocking with the paper's friction
/// reaches 1.49 rad.
#[test]
fn fallen_ellipse_ends_near_flat() {
    let (a, b) = (0.1, 0.04);
    let start = FRAC_PI_2 - 3f64.to_radians();
    let mut sim = on_floor(Shape { a, b }, start, ContactLaw::default(), 0.1);
    let h0 = sim.particle_states()[0].pose.position.y;
    let drop = sim.total_weight() * (h0 - b);
    let (mut worst_tilt, mut worst_ke) = (0.0f64, 0.0f64);
    for k in 0..32_000 {
        sim.step();
        if k >= 24_000 {
            let s = sim.particle_states()[0];
            worst_tilt = worst_tilt.max(tilt_from_flat(s.pose.angle));
            worst_ke = worst_ke.max(sim.diagnostics().kinetic_energy);
        }
    }
    eprintln!(
        "fallen ellipse, 2.4-3.2 s: tilt up to {worst_tilt:.3} rad, KE up to {:.2e} of the drop",
        worst_ke / drop
    );
    assert!(worst_tilt < 0.15, "not near flat: {worst_tilt} rad");
    assert!(worst_ke < 0.05 * drop, "still moving: KE {worst_ke} J of {drop} J");
}
