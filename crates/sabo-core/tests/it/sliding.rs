//! Coulomb friction at a wall contact against rigid-body mechanics
//! (docs/physics.md sections 3-5, eqs. 16-18): a disc launched along a floor
//! with speed `v0` and no spin slides, then rolls without slip from `t* =
//! v0 / (3 mu g)` at `2 v0 / 3`; a flat ellipse of aspect 3 launched the
//! same way cannot roll (its normal force makes a restoring moment) and
//! slides to a stop after `v0^2 / (2 mu g)`.
//!
//! The worlds are the shared [`physics::launched`]. The particle first
//! settles on the floor at rest (0.05 s), so the normal
//! spring carries the weight before the launch and the friction limit `mu
//! e_n` is `mu m g` from the start; the launch overwrites the stored
//! velocity, which the symplectic Euler scheme starts its next step from
//! (velocity Verlet rebuilds its velocity from the last displacement, so a
//! launch would have to rewrite that too: these tests use symplectic Euler
//! only). Law: the paper's (shear ratio 0.25, `eta_n = 2 sqrt(m k_n)`) with
//! a constant `k_n = 1e7` N/m, step 1e-4 s (about 70 steps per normal
//! period).

use sabo_test_support::physics;

use physics::*;
use sabo_core::*;

const G: f64 = units::STANDARD_GRAVITY;
const DT: f64 = PAPER_DT;
const MU: f64 = 0.5;

/// While the contact slips, the spring is held at `mu e_n = mu m g` (eq.
/// 18) and the disc decelerates at `mu g` while spinning up at `2 mu g /
/// r`: these are exact, and the slip ends when `v - omega r` reaches zero,
/// at `t*`. The measured end (the last step the contact reports slipping) is
/// resolved to a couple of steps (`dt / t* = 7e-4` each).
///
/// After the stick the shear spring still holds `mu m g` and relaxes; this
/// transient cannot change the final speed, because no force has a moment
/// about the contact line on the floor (friction acts on that line, the
/// normal force and the weight pass through the centre): `m v h + I omega`
/// is conserved, with `h = r - delta` the lever to the chord (`delta = m g
/// / k_n = 2e-5` m), so rolling (`v = omega h`) ends at `2 v0 / 3 (1 -
/// delta / (1.5 r))`, 3e-4 below `2 v0 / 3`. The transient itself (shear
/// mode over-damped, slow rate about 190/s) has died out long before the
/// speed is read, 0.16 s after `t*`. So 1% is a generous bound on both,
/// while a wrong moment of inertia or moment sign misses by tens of percent.
#[test]
fn disc_slides_then_rolls_at_two_thirds_speed() {
    let (r, v0) = (0.05, 2.0);
    let (mut sim, _) = launched(Shape::circle(r), v0, MU);
    let t_star = v0 / (3.0 * MU * G);
    let mut last_slip = None;
    let steps = (0.3 / DT) as usize;
    for k in 0..steps {
        sim.step();
        if sim.diagnostics().slipping_contacts > 0 {
            last_slip = Some((k + 1) as f64 * DT);
        }
    }
    let t = last_slip.expect("the disc never slipped");
    let s = sim.particle_states()[0];
    let (v, spin) = (s.velocity.linear.x, s.velocity.angular);
    eprintln!(
        "disc: slip ends at {t:.5} s vs t* {t_star:.5} s ({:.1e}); v {v:.6} vs {:.6} ({:.1e}); omega r {:.6}",
        (t - t_star) / t_star,
        2.0 * v0 / 3.0,
        (v - 2.0 * v0 / 3.0) / (2.0 * v0 / 3.0),
        -spin * r
    );
    assert!(
        ((t - t_star) / t_star).abs() < 0.01,
        "slip ends at {t} s, expected {t_star} s"
    );
    assert!(
        ((v - 2.0 * v0 / 3.0) / (2.0 * v0 / 3.0)).abs() < 0.01,
        "rolling speed {v}, expected {}",
        2.0 * v0 / 3.0
    );
    // Rolling forward: clockwise, without slip.
    assert!(
        ((-spin * r - v) / v).abs() < 0.01,
        "not rolling: v {v}, omega r {}",
        -spin * r
    );
}

/// A flat ellipse (a = 0.09 m, b = 0.03 m): the friction at the bottom tips
/// it forward, the contact point moves ahead of the centre and the normal
/// force's moment holds it; it rocks by about 0.14 rad and slides. While it
/// slides the only horizontal force is the friction `mu e_n`, and the
/// impulse of `e_n` over the slide is `m g t` up to `m` times the small
/// vertical velocity of the rocking and the dashpot's share, so the stop is
/// at `v0^2 / (2 mu g)` after `v0 / (mu g)` (measured 1.4e-4 and 1.3e-3 off);
/// the 2% bound leaves room for the rocking, which is neither small nor
/// periodic in the slide. The stop is read at the first step the centre's
/// velocity is no longer positive, before the rocking that follows moves it.
#[test]
fn flat_ellipse_slides_to_a_stop() {
    let v0 = 3.0;
    let (mut sim, x0) = launched(Shape { a: 0.09, b: 0.03 }, v0, MU);
    let (d_exp, t_exp) = (v0 * v0 / (2.0 * MU * G), v0 / (MU * G));
    let mut stop = None;
    let mut worst_tilt = 0.0f64;
    for k in 0..((1.5 * t_exp / DT) as usize) {
        sim.step();
        let s = sim.particle_states()[0];
        worst_tilt = worst_tilt.max(s.pose.angle.abs());
        if s.velocity.linear.x <= 0.0 {
            stop = Some(((k + 1) as f64 * DT, s.pose.position.x - x0));
            break;
        }
    }
    let (t, d) = stop.expect("the ellipse did not stop");
    eprintln!(
        "ellipse: stops after {d:.5} m vs {d_exp:.5} m ({:.1e}), at {t:.5} s vs {t_exp:.5} s ({:.1e}); tilt up to \
         {worst_tilt:.3} rad",
        (d - d_exp) / d_exp,
        (t - t_exp) / t_exp
    );
    assert!(
        ((d - d_exp) / d_exp).abs() < 0.02,
        "stopping distance {d} m, expected {d_exp} m"
    );
    assert!(
        ((t - t_exp) / t_exp).abs() < 0.02,
        "stopping time {t} s, expected {t_exp} s"
    );
    // It slid; it did not roll over.
    assert!(worst_tilt < 0.3, "tilted by {worst_tilt} rad");
}
