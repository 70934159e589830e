//! A particle launched along a floor against rigid-body mechanics with
//! Coulomb friction (eqs. 16-18): a flat ellipse slides to a stop after
//! `v0^2 / (2 mu g)`; a disc slides, then rolls at `2 v0 / 3` from `t* =
//! v0 / (3 mu g)`. The worlds are the core tests' (`physics::launched`).

use sabo_core::{Shape, units};

use crate::case::{Case, Claim, Section};
use crate::physics::{PAPER_DT, launched};

const G: f64 = units::STANDARD_GRAVITY;
/// Friction of floor and particle.
pub(crate) const FRICTION: f64 = 0.5;

/// The section.
pub fn run() -> Section {
    let mut sec = Section::new(
        "Sliding: stopping distance and rolling",
        "A particle settled on a floor (constant k_n = 1e7 N/m, the paper's damping and shear ratio, friction 0.5, \
         dt = 1e-4 s) is launched along it without spin. A flat ellipse (a = 9 cm, b = 3 cm) at 3 m/s cannot roll: \
         its normal force makes a restoring moment, so it slides and stops after v0^2 / (2 mu g) at v0 / (mu g). A \
         disc (r = 5 cm) at 2 m/s slides while spinning up and rolls without slip from t* = v0 / (3 mu g) at \
         2 v0 / 3 (I = m r^2 / 2).",
    );
    let v0 = 3.0;
    let (mut sim, x0) = launched(Shape { a: 0.09, b: 0.03 }, v0, FRICTION);
    let (d_exp, t_exp) = (v0 * v0 / (2.0 * FRICTION * G), v0 / (FRICTION * G));
    let mut stop = None;
    for k in 0..((1.5 * t_exp / PAPER_DT) as usize) {
        sim.step();
        let s = sim.particle_states()[0];
        if s.velocity.linear.x <= 0.0 {
            stop = Some(((k + 1) as f64 * PAPER_DT, s.pose.position.x - x0));
            break;
        }
    }
    let (t, d) = stop.unwrap_or((f64::NAN, f64::NAN));
    let why = "the ellipse rocks by about 0.14 rad while it slides, which modulates e_n; the 2% bound leaves room \
               for it (measured in the core test: 1.4e-4 and 1.3e-3 off)";
    sec.cases.push(Case::relative(
        Claim {
            name: "flat ellipse: stopping distance",
            checked: "distance slid (m)",
            source: "v0^2 / (2 mu g)",
            why,
        },
        d_exp,
        d,
        0.02,
    ));
    sec.cases.push(Case::relative(
        Claim {
            name: "flat ellipse: stopping time",
            checked: "time to stop (s)",
            source: "v0 / (mu g)",
            why,
        },
        t_exp,
        t,
        0.02,
    ));

    let (r, v0) = (0.05, 2.0);
    let (mut sim, _) = launched(Shape::circle(r), v0, FRICTION);
    let t_star = v0 / (3.0 * FRICTION * G);
    let mut last_slip = f64::NAN;
    for k in 0..((0.3 / PAPER_DT) as usize) {
        sim.step();
        if sim.diagnostics().slipping_contacts > 0 {
            last_slip = (k + 1) as f64 * PAPER_DT;
        }
    }
    let s = sim.particle_states()[0];
    let why = "the end of slip is resolved to a step (7e-4 of t*); after it the shear spring relaxes, which cannot \
               change m v h + I omega about the contact line: 3e-4 below 2 v0 / 3";
    sec.cases.push(Case::relative(
        Claim {
            name: "disc: end of slip",
            checked: "time the contact stops slipping (s)",
            source: "t* = v0 / (3 mu g)",
            why,
        },
        t_star,
        last_slip,
        0.01,
    ));
    sec.cases.push(Case::relative(
        Claim {
            name: "disc: rolling speed",
            checked: "speed once rolling (m/s)",
            source: "2 v0 / 3 (angular momentum about the contact line)",
            why,
        },
        2.0 * v0 / 3.0,
        s.velocity.linear.x,
        0.01,
    ));
    sec.cases.push(Case::relative(
        Claim {
            name: "disc: rolls without slip",
            checked: "-omega r over v",
            source: "rolling: v = -omega r",
            why,
        },
        1.0,
        -s.velocity.angular * r / s.velocity.linear.x,
        0.01,
    ));
    sec
}
