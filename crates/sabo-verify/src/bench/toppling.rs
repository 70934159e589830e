//! An ellipse released on a floor with its long axis tilted from the
//! vertical falls to its flat side: the only stable equilibrium, since its
//! centre's height `h(psi) = sqrt(a^2 sin^2 psi + b^2 cos^2 psi)` (psi the
//! major axis' angle from horizontal) is least at `psi = 0` and rises
//! monotonically to the upright `psi = 90 deg`, where the equilibrium is
//! unstable (statics: the floor's normal force passes beside the centre,
//! on the side of the lean, and its moment turns the ellipse further).
//! Energy: rolling without slip on the paper's friction, the fall turns
//! `m g (h(psi_0) - b)` into kinetic energy when it passes flat.

use std::f64::consts::{FRAC_PI_2, PI};

use sabo_core::{ContactLaw, Shape};

use crate::case::{Case, Claim, Section, Table, num};
use crate::physics::{PAPER_DT, on_floor, support_height};

/// The ellipse (m).
pub const SHAPE: Shape = Shape { a: 0.1, b: 0.04 };
/// Tilts of the long axis from the vertical at release (degrees).
pub(crate) const TILTS_DEG: [f64; 3] = [3.0, 30.0, 60.0];
/// "Flat": the major axis within this angle of the horizontal (rad).
pub(crate) const FLAT_RAD: f64 = 0.01;

/// Angle of the major axis from the horizontal, in `[0, pi/2]`.
pub fn tilt_from_flat(angle: f64) -> f64 {
    let a = angle.rem_euclid(PI);
    a.min(PI - a)
}

/// The section.
pub fn run() -> Section {
    let mut sec = Section::new(
        "Ellipse toppling",
        "An ellipse (a = 10 cm, b = 4 cm) is released at rest touching a floor with its long axis tilted 3, 30 and \
         60 degrees from the vertical, under the paper's law (eq. 19, zeta = 1) and friction 0.577, dt = 1e-4 s. \
         Statics: the floor's normal force passes beside the centre on the side of the lean, so it must fall \
         towards the lean (clockwise for a lean to +x) to the flat side, the only stable equilibrium. Energy: \
         rolling without slip does no work, so passing flat its kinetic energy is the drop m g (h(psi_0) - b) of \
         its centre (less the little the dashpots take). A disc released the same way is the control: its normal \
         force passes through its centre and it never turns.",
    );
    let mut table = Table {
        caption: "Toppling: first passage through flat".into(),
        header: [
            "tilt from vertical (deg)",
            "time to flat (s)",
            "KE at flat / drop",
            "spin at flat (rad/s)",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![],
    };
    for deg in TILTS_DEG {
        let start = FRAC_PI_2 - deg.to_radians();
        let mut sim = on_floor(SHAPE, start, ContactLaw::default(), 0.577);
        let weight = sim.total_weight();
        let drop = weight * (support_height(SHAPE, start) - SHAPE.b);
        let mut flat = None;
        for k in 0..20_000 {
            sim.step();
            let s = sim.particle_states()[0];
            if tilt_from_flat(s.pose.angle) < FLAT_RAD {
                flat = Some(((k + 1) as f64 * PAPER_DT, s, sim.diagnostics().kinetic_energy));
                break;
            }
        }
        let name = format!("tilt {deg} deg");
        let Some((t, s, ke)) = flat else {
            sec.cases.push(Case::error(
                Claim {
                    name: &name,
                    checked: "falls to flat within 2 s",
                    source: "statics",
                    why: "-",
                },
                "it did not reach flat",
            ));
            continue;
        };
        sec.cases.push(Case::holds(
            Claim {
                name: &format!("{name}: direction"),
                checked: "falls towards its lean (clockwise, centre to +x)",
                source: "statics: moment of the normal force",
                why: "-",
            },
            "spin < 0, x > 0".into(),
            format!("spin {}, x {}", num(s.velocity.angular), num(s.pose.position.x)),
            s.velocity.angular < 0.0 && s.pose.position.x > 0.0,
        ));
        sec.cases.push(Case::relative(
            Claim {
                name: &format!("{name}: energy"),
                checked: "kinetic energy at flat over the drop m g (h0 - b)",
                source: "energy: rolling without slip does no work",
                why: "the dashpots take energy only from the normal vibration, and the sink m g / k_n shifts the \
                      drop by about 1e-4 m of 0.06 m; 3% bounds both while a sliding or wrong-inertia fall \
                      misses by tens of percent",
            },
            1.0,
            ke / drop,
            0.03,
        ));
        table
            .rows
            .push(vec![format!("{deg}"), num(t), num(ke / drop), num(s.velocity.angular)]);
    }
    sec.tables.push(table);

    let start = FRAC_PI_2 - 30f64.to_radians();
    let mut disc = on_floor(Shape::circle(0.07), start, ContactLaw::default(), 0.577);
    for _ in 0..3000 {
        disc.step();
    }
    let d = disc.particle_states()[0];
    sec.cases.push(Case::absolute(
        Claim {
            name: "disc control",
            checked: "angle turned in 0.3 s (rad)",
            source: "the normal force passes through a disc's centre",
            why: "round-off",
        },
        0.0,
        d.pose.angle - start,
        1e-12,
    ));

    // Coming to rest flat needs dissipation: with the paper's friction the
    // ellipse rolls through flat and rocks back almost to its other tip, so
    // friction 0.1 lets it slip and lose the energy (core test
    // `fallen_ellipse_ends_near_flat`).
    let mut sim = on_floor(SHAPE, FRAC_PI_2 - 3f64.to_radians(), ContactLaw::default(), 0.1);
    let mut worst = 0.0f64;
    for k in 0..32_000 {
        sim.step();
        if k >= 24_000 {
            worst = worst.max(tilt_from_flat(sim.particle_states()[0].pose.angle));
        }
    }
    sec.cases.push(Case::within(
        Claim {
            name: "ends on its flat side (friction 0.1)",
            checked: "largest tilt from flat in 2.4-3.2 s (rad)",
            source: "stable equilibrium: flat",
            why: "what is left is a small rocking that rolls without slip and is undamped (measured 0.09 rad); \
                  the start is 1.52 rad from flat",
        },
        0.0,
        0.15,
        worst,
    ));
    sec
}
