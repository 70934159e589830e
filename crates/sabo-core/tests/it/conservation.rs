//! Conservation in a free collision (docs/physics.md sections 3-5): two bodies
//! meet in free space, gravity off, no damping (`damping_ratio = 0`), no
//! friction. Linear momentum and angular momentum about the origin (`sum m
//! x cross v + I omega`) are conserved to round-off, and kinetic energy
//! after the collision equals that before within 0.1%, for two discs and for
//! two ellipses hitting off-centre (which makes them spin), with both
//! integrators.
//!
//! Why round-off. Every contact force is applied to the two bodies as `+F`
//! and `-F` at one contact point (`r_i` and `r_j` both end there), so the
//! forces sum to zero and their moments about any point cancel, exactly up
//! to rounding. Both schemes advance the velocities by `F/m dt` and the
//! positions by the new (half-step) velocity, so `sum m v` changes by `sum F
//! dt = 0`, and `m x_(n+1) cross v_(n+1/2) = m x_n cross v_(n+1/2)`: the
//! angular momentum changes by the total moment about the origin, also
//! zero. What remains is rounding, about `1e-16` of the momentum scale per
//! step: over the 10^3 steps here at most ~1e-13, so the bound is 1e-12 of
//! the scale (`sum m |v|`, `sum m |x| |v| + I |omega|`). A missing or
//! wrong-signed moment (e.g. `cross(r_i, F)` given to j) is an O(1) error.
//!
//! Velocity Verlet stores the step-time velocity `v_n` next to the already
//! advanced position `x_(n+1)`; while a contact force acts the pair does
//! not belong to one instant, and `m x_(n+1) cross v_n` differs from a
//! conserved quantity by `m dt^2/2 a cross v`. So for Verlet the angular
//! momentum is compared in free flight before and after the collision (where
//! `v_n = v_(n+1/2)` and the two schemes coincide); for symplectic Euler at
//! every step.
//!
//! Why 0.1% for energy. The undamped incremental spring is conservative
//! along the collision normal; its discretisation error is `O((omega
//! dt)^2)` (leapfrog) plus the part of a step at each end of the contact
//! (the first step loads the spring by the overlap only, see `impact.rs`);
//! for the ellipses the normal also turns during the contact, and the spring
//! accumulated along the turning normal is not exactly a potential. With
//! `N = 1000` steps per contact time, `(omega dt)^2 = 1e-5`; what is
//! measured (below 1e-4 for the discs, see the test output) is an order
//! below the 1e-3 bound, while a spurious dissipation or a wrong lever arm
//! shows up at the percent level.

use sabo_test_support::physics;

use std::f64::consts::PI;

use physics::*;
use sabo_core::sabo_geom::{ContactMethod, ellipse_ellipse};
use sabo_core::*;

const K: f64 = 1e6;

/// Two bodies, `shape_a` at `centre` moving with `(1, 0.2)` m/s and spin 0,
/// and `shape_b` at rest ahead of it, offset sideways by `offset` (m) so the
/// hit is off-centre, a gap of `1e-4` m between them.
/// Returns the states after the collision.
fn collision(
    shape_a: Shape,
    angle_a: f64,
    shape_b: Shape,
    angle_b: f64,
    offset: f64,
    integrator: Integrator,
) -> Vec<ParticleState> {
    let m_a = mass(shape_a.a, shape_a.b);
    let m_b = mass(shape_b.a, shape_b.b);
    let m_red = m_a * m_b / (m_a + m_b);
    let omega = (K / m_red).sqrt();
    let dt = PI / omega / 1000.0;
    let law = ContactLaw {
        damping_ratio: 0.0,
        ..constant_law(K, 0.0, TensionRule::Spring)
    };
    let mut sim = Simulation::new(config(dt, DVec2::ZERO, law, integrator), vec![material(0.0)]);
    // Away from the origin, so that `m x cross v` is large and a force line
    // through the wrong point would show.
    let centre = DVec2::new(1.3, -0.7);
    let va = DVec2::new(1.0, 0.2);
    let dir = va.normalize();
    let side = dir.perp();
    let ea = Pose::new(centre, angle_a).ellipse(&shape_a);
    // Where along the line of approach b just stops touching a: bisection
    // between touching (s = 0, centres `offset` apart) and apart (bounding
    // circles clear).
    let pos_b = |s: f64| centre + dir * s + side * offset;
    let touching = |s: f64| {
        let eb = Pose::new(pos_b(s), angle_b).ellipse(&shape_b);
        ellipse_ellipse(&ea, &eb, ContactMethod::default(), None).is_some()
    };
    let (mut lo, mut s) = (0.0, shape_a.a + shape_b.a);
    assert!(touching(lo) && !touching(s));
    for _ in 0..60 {
        let mid = 0.5 * (lo + s);
        if touching(mid) {
            lo = mid;
        } else {
            s = mid;
        }
    }
    let mut a = ParticleSpec::new(shape_a, centre, angle_a, MaterialId(0));
    a.velocity.linear = va;
    sim.add_particle(a).unwrap();
    sim.add_particle(ParticleSpec::new(shape_b, pos_b(s + 1e-4), angle_b, MaterialId(0)))
        .unwrap();

    let before = sim.particle_states();
    let (p0, p_scale) = linear_momentum(&before);
    let (l0, l_scale) = angular_momentum(&before);
    let e0 = kinetic_energy(&before);
    let (mut seen, mut ended) = (false, false);
    let (mut worst_p, mut worst_l) = (0.0f64, 0.0f64);
    for _ in 0..20_000 {
        sim.step();
        let states = sim.particle_states();
        let (p, _) = linear_momentum(&states);
        worst_p = worst_p.max((p - p0).length() / p_scale);
        if integrator == Integrator::SymplecticEuler {
            let (l, _) = angular_momentum(&states);
            worst_l = worst_l.max((l - l0).abs() / l_scale);
        }
        let d = sim.diagnostics();
        if d.particle_contacts > 0 {
            seen = true;
        } else if seen {
            ended = true;
            break;
        }
    }
    assert!(seen && ended, "the collision did not happen or did not end");
    let after = sim.particle_states();
    let (l1, _) = angular_momentum(&after);
    worst_l = worst_l.max((l1 - l0).abs() / l_scale);
    let e1 = kinetic_energy(&after);
    let de = (e1 - e0).abs() / e0;
    let spin: Vec<f64> = after.iter().map(|s| s.velocity.angular).collect();
    eprintln!(
        "{shape_a:?} {shape_b:?} {integrator:?}: |dp|/p {worst_p:.1e}, |dL|/L {worst_l:.1e}, dE/E {de:.1e}, spins \
         {spin:.3?} rad/s, v_a {:?} v_b {:?}",
        after[0].velocity.linear, after[1].velocity.linear
    );
    assert!(worst_p < 1e-12, "linear momentum drifted by {worst_p:e} of its scale");
    assert!(worst_l < 1e-12, "angular momentum drifted by {worst_l:e} of its scale");
    assert!(de < 1e-3, "kinetic energy {e0} before, {e1} after");
    // The collision must have exchanged momentum for any of this to mean
    // something.
    assert!(
        after[1].velocity.linear.length() > 0.1,
        "b was not hit: {:?}",
        after[1].velocity
    );
    after
}

#[test]
fn two_discs_off_centre() {
    for integrator in INTEGRATORS {
        let after = collision(Shape::circle(0.05), 0.0, Shape::circle(0.05), 0.0, 0.04, integrator);
        // Without friction a disc's contact force points at its centre.
        for s in &after {
            assert!(s.velocity.angular.abs() < 1e-9, "a disc spins: {}", s.velocity.angular);
        }
    }
}

#[test]
fn two_ellipses_off_centre_start_spinning() {
    let a = Shape { a: 0.08, b: 0.04 };
    let b = Shape { a: 0.06, b: 0.02 };
    for integrator in INTEGRATORS {
        let after = collision(a, 0.3, b, 1.2, 0.03, integrator);
        // The normal force of an ellipse contact misses the centres: both
        // spin (measured 2.6 and 26 rad/s).
        for s in &after {
            assert!(
                s.velocity.angular.abs() > 1.0,
                "an ellipse does not spin: {}",
                s.velocity.angular
            );
        }
    }
}
