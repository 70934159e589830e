//! Normal impact against the linear spring-dashpot's closed forms
//! (docs/physics.md section 4, paper eqs. 14-15), gravity off, constant
//! stiffness `k`, disc on a wall (`m* = m`) and disc on an equal disc at rest
//! (`m* = m/2`), both integrators:
//!
//! - the paper's rule ([`TensionRule::Spring`]: force zero once `e_n < 0`,
//!   the dashpot may pull): restitution `exp(-zeta pi / sqrt(1 - zeta^2))`
//!   for `zeta < 1`, no rebound for `zeta >= 1`, including the paper's
//!   default `eta_n = 2 sqrt(m k)` on the element's mass (critical at a
//!   wall, `zeta = sqrt 2` between equal discs);
//! - no tension on the total force ([`TensionRule::TotalForce`]): the
//!   closed forms of Schwager & Poeschel (2007), checked here against an
//!   independent RK4 integration of the contact ODE;
//! - undamped: contact time `pi sqrt(m*/k)` and peak overlap
//!   `v sqrt(m*/k)`.
//!
//! Discretisation. The springs are incremental (eq. 14); on a contact's
//! first step only the overlap reached since touching loads them
//! (`sabo_core::contact_force::first_step_fraction`), so no spurious pre-load is
//! left, and the dashpot reads the half-step-old velocity `du / dt`. That
//! shifts the measured quantities by `O(omega dt)` relative, `omega =
//! sqrt(k/m*)`. With `N = 1000` steps per contact time, `omega dt = pi / N =
//! 3.1e-3`, so a 1% tolerance leaves a factor of about 3 over the worst of
//! these terms (`2 omega dt` for the contact time and peak overlap, `zeta
//! omega dt` for the restitution) while a wrong law (e.g. the damping on
//! the wrong mass, which changes `zeta` by `sqrt 2`) misses by 6% (`zeta =
//! 0.05`) to 80%. Under the paper's rule the restitution is small at heavy
//! damping and its relative error grows as `1/e` (see
//! [`spring_rule_steps`]), so `N` is raised there.
//!
//! The impact world is the shared [`physics::impact`]. Contact time and
//! peak overlap are read from the run diagnostics, which
//! are the contact lists' length and largest `overlap` (checked
//! against the lists at the first contact).

use sabo_test_support::physics;

use std::f64::consts::{FRAC_1_SQRT_2, PI};

use physics::*;
use sabo_core::*;

/// The shared impact world's approach speed and stiffness.
const V0: f64 = IMPACT_SPEED;
const K: f64 = IMPACT_STIFFNESS;

/// The coefficient of restitution of the linear dashpot `m* x'' + 2 beta m*
/// x' + k x = 0` whose contact ends when the total force `k x + 2 beta m*
/// x'` vanishes, Schwager & Poeschel (2007, Granular Matter 9:465, eqs.
/// for the three damping regimes), with `omega_0 = sqrt(k/m*) = 1`, `beta =
/// zeta`, `omega = sqrt(omega_0^2 - beta^2)`, `Omega = sqrt(beta^2 -
/// omega_0^2)`:
///
/// ```text
/// beta < omega_0/sqrt 2:           exp(-beta/omega (pi - atan(2 beta omega / (omega^2 - beta^2))))
/// omega_0/sqrt 2 < beta < omega_0: exp(-beta/omega atan(2 beta omega / (beta^2 - omega^2)))
/// beta > omega_0:                  exp(-beta/Omega ln((beta + Omega) / (beta - Omega)))
/// ```
///
/// and the limit `exp(-2)` at `beta = omega_0`. Derivation: with `x = (v/omega)
/// e^(-beta t) sin(omega t)` the force vanishes where `tan(omega t) =
/// -2 beta omega / (omega^2 - beta^2)`, and there `|x'| = v e^(-beta t)`
/// exactly. Unlike the classic rule this never gives zero: an over-damped
/// particle still separates. [`reference_cors_agree_with_rk4`] checks these
/// against a direct integration.
fn cor_total_force(zeta: f64) -> f64 {
    let beta = zeta;
    if zeta < FRAC_1_SQRT_2 {
        let w = (1.0 - beta * beta).sqrt();
        (-beta / w * (PI - (2.0 * beta * w / (w * w - beta * beta)).atan())).exp()
    } else if zeta < 1.0 {
        let w = (1.0 - beta * beta).sqrt();
        (-beta / w * (2.0 * beta * w / (beta * beta - w * w)).atan()).exp()
    } else if zeta == 1.0 {
        (-2.0f64).exp()
    } else {
        let big = (beta * beta - 1.0).sqrt();
        (-beta / big * ((beta + big) / (beta - big)).ln()).exp()
    }
}

/// RK4 integration of `x'' = -f`, `f = x + 2 zeta x'` (unit mass and
/// stiffness) from `x = 0`, `x' = 1`, until the contact ends: the overlap
/// returns to zero (`total_force == false`, the paper's rule: a negative
/// spring force `x < 0` ends it) or the total force `f` vanishes
/// (`total_force == true`). Returns the separation speed, interpolated
/// linearly at the crossing, or 0 if the contact lasts beyond `t = 60`.
fn cor_rk4(zeta: f64, total_force: bool) -> f64 {
    let h = 1e-4;
    let acc = |x: f64, v: f64| -(x + 2.0 * zeta * v);
    let end = |x: f64, v: f64| if total_force { x + 2.0 * zeta * v } else { x };
    let (mut x, mut v) = (0.0f64, 1.0f64);
    let mut t = 0.0;
    while t < 60.0 {
        let (k1x, k1v) = (v, acc(x, v));
        let (k2x, k2v) = (v + 0.5 * h * k1v, acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v));
        let (k3x, k3v) = (v + 0.5 * h * k2v, acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v));
        let (k4x, k4v) = (v + h * k3v, acc(x + h * k3x, v + h * k3v));
        let nx = x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
        let nv = v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        let (g0, g1) = (end(x, v), end(nx, nv));
        // The total force starts at 2 zeta > 0 and the overlap grows first,
        // so the first sign change after the start is the end of contact.
        if t > 0.0 && g0 > 0.0 && g1 <= 0.0 {
            let s = g0 / (g0 - g1);
            return -(v + s * (nv - v));
        }
        (x, v) = (nx, nv);
        t += h;
    }
    0.0
}

const ZETAS: [f64; 5] = [0.05, 0.1, 0.3, 0.5, 0.7];

/// The closed forms used below are the solutions of the contact ODE: RK4
/// at `h = 1e-4` (error `O(h^4)` in the trajectory, `O(h^2)` from the
/// linear interpolation of the crossing) agrees to 1e-6.
#[test]
fn reference_cors_agree_with_rk4() {
    for zeta in [0.05, 0.1, 0.3, 0.5, 0.7, 0.75, 0.9, 1.0, 1.5, 2.0] {
        let (classic, rk) = (cor_spring(zeta), cor_rk4(zeta, false));
        assert!(
            (classic - rk).abs() < 1e-6,
            "classic zeta {zeta}: closed form {classic}, RK4 {rk}"
        );
        let (sp, rk) = (cor_total_force(zeta), cor_rk4(zeta, true));
        assert!(
            (sp - rk).abs() < 1e-6,
            "total-force zeta {zeta}: closed form {sp}, RK4 {rk}"
        );
    }
}

/// Restitution within 1% of `expected(zeta)` for every zeta of `zetas` and
/// both integrators, with `steps(zeta)` steps per contact time.
fn check_restitution(
    target: Target,
    rule: TensionRule,
    zetas: &[f64],
    steps: impl Fn(f64) -> f64,
    expected: impl Fn(f64) -> f64,
) {
    for integrator in INTEGRATORS {
        for &zeta in zetas {
            let r = impact(target, constant_law(K, zeta, rule), integrator, steps(zeta), 3.0);
            let expected = expected(zeta);
            let err = (r.cor - expected).abs() / expected;
            eprintln!(
                "{target:?} {integrator:?} {rule:?} zeta {zeta}: e = {:.6} vs {expected:.6} ({err:.2e})",
                r.cor
            );
            assert!(
                r.ended,
                "{target:?} {integrator:?} zeta {zeta}: contact did not end: {r:?}"
            );
            assert!(
                err < 0.01,
                "{target:?} {integrator:?} zeta {zeta}: e = {} vs {expected}",
                r.cor
            );
        }
    }
}

fn check_spring_rule(target: Target) {
    check_restitution(target, TensionRule::Spring, &ZETAS, spring_rule_steps, cor_spring);
}

#[test]
fn paper_rule_restitution_disc_on_wall() {
    check_spring_rule(Target::Wall);
}

#[test]
fn paper_rule_restitution_disc_on_disc() {
    check_spring_rule(Target::Disc);
}

/// At and above critical damping the overlap of the continuous model never
/// returns to zero: no rebound. In the discrete model the over-damped creep
/// towards zero overlap is exponentially slow and the first step adds no
/// spurious pre-load, so within the simulated time the separation speed
/// stays below `1e-6 v` (measured at most 3e-9 v); the old pre-load of the
/// whole first step's approach gave 3e-3 to 6.5e-3 v, which this bound
/// rejects.
#[test]
fn paper_rule_no_rebound_at_or_above_critical() {
    let paper = ContactLaw {
        stiffness: Stiffness::Constant { normal: K },
        ..ContactLaw::default()
    };
    assert_eq!((paper.damping_ratio, paper.damping_mass), (1.0, DampingMass::Element));
    let mut cases = vec![];
    for target in [Target::Wall, Target::Disc] {
        for zeta in [1.0, 1.5] {
            cases.push((
                target,
                constant_law(K, zeta, TensionRule::Spring),
                format!("reduced zeta {zeta}"),
            ));
        }
        // The paper's eta_n = 2 sqrt(m k_n): zeta 1 at a wall, sqrt 2
        // between equal discs.
        cases.push((target, paper, "paper default (element mass)".to_string()));
    }
    for integrator in INTEGRATORS {
        for (target, law, name) in &cases {
            let r = impact(*target, *law, integrator, 200.0, 15.0);
            eprintln!(
                "{target:?} {integrator:?} {name}: e = {:.3e}, bound {:.3e}, ended {}",
                r.cor, r.omega_dt, r.ended
            );
            assert!(r.cor < 1e-6, "{target:?} {integrator:?} {name}: rebound {r:?}");
        }
    }
}

fn check_total_force_rule(target: Target) {
    let zetas: Vec<f64> = ZETAS.into_iter().chain([1.0, 1.5]).collect();
    check_restitution(target, TensionRule::TotalForce, &zetas, |_| 1000.0, cor_total_force);
}

#[test]
fn total_force_rule_restitution_disc_on_wall() {
    check_total_force_rule(Target::Wall);
}

#[test]
fn total_force_rule_restitution_disc_on_disc() {
    check_total_force_rule(Target::Disc);
}

/// Undamped: contact time `pi / omega` and peak overlap `v / omega`. The
/// contact time is counted in whole steps (`+-dt` at each end, `2/N`) and
/// is shortened by the pre-load by `2 delta omega / (pi v) <= 2 / N`; the
/// peak overlap is lowered by about `delta <= v dt` (relative `omega dt`)
/// and sampled at the steps (`(omega dt)^2 / 8`). With `N = 1000` all of
/// these are below 0.4%; the restitution is 1 to the same order.
#[test]
fn undamped_contact_time_and_peak_overlap() {
    for target in [Target::Wall, Target::Disc] {
        for integrator in INTEGRATORS {
            for rule in [TensionRule::Spring, TensionRule::TotalForce] {
                let r = impact(target, constant_law(K, 0.0, rule), integrator, 1000.0, 3.0);
                let omega = target.omega();
                let (tc, xmax) = (PI / omega, V0 / omega);
                let (et, ex) = ((r.contact_time - tc).abs() / tc, (r.peak_overlap - xmax).abs() / xmax);
                eprintln!(
                    "{target:?} {integrator:?} {rule:?}: tc {:.6e} vs {tc:.6e} ({et:.1e}), x {:.6e} vs {xmax:.6e} \
                     ({ex:.1e}), e {:.6}",
                    r.contact_time, r.peak_overlap, r.cor
                );
                assert!(r.ended);
                assert!(
                    et < 0.01,
                    "{target:?} {integrator:?}: contact time {} vs {tc}",
                    r.contact_time
                );
                assert!(
                    ex < 0.01,
                    "{target:?} {integrator:?}: peak overlap {} vs {xmax}",
                    r.peak_overlap
                );
                assert!(
                    (r.cor - 1.0).abs() < 0.01,
                    "{target:?} {integrator:?}: restitution {}",
                    r.cor
                );
            }
        }
    }
}
