//! Oblique impact of a disc and of an ellipse on a wall, in the spirit of
//! Chung & Ooi (2011, Granul. Matter 13:643, "Benchmark tests for
//! verifying discrete element modelling codes at particle impact level",
//! test 6): rebound velocity and spin against rigid-body impact theory
//! with Coulomb friction, in its sliding and sticking regimes, and against
//! an independent integration of the same contact law; and the ellipse's
//! own effect, a normal impact that sets it spinning (docs/physics.md section 3:
//! for an ellipse the normal force makes a moment).

use std::f64::consts::PI;

use sabo_core::{DVec2, Integrator, Shape, Simulation, TensionRule, Velocity};

use crate::case::{Case, Claim, Section, Table, num};
use crate::physics::{above_floor, config, constant_law, mass};

/// Contact stiffness (N/m): stiff enough that the largest overlap is below
/// 1% of the lever arm `b` (it enters the moment).
pub(crate) const STIFFNESS: f64 = 1e8;
/// Wall and particle friction (Chung & Ooi's test 6 uses 0.3 for
/// steel/aluminium; any value serves).
pub(crate) const FRICTION: f64 = 0.3;
/// Speed of approach (m/s).
pub(crate) const SPEED: f64 = 1.0;
/// Steps per contact time `pi sqrt(m / k)`.
pub(crate) const STEPS_PER_CONTACT: f64 = 1000.0;
/// Incidence angles from the wall normal (degrees).
pub(crate) const ANGLES_DEG: [f64; 6] = [10.0, 25.0, 40.0, 55.0, 70.0, 85.0];
/// Tolerance on a rebound velocity or spin times lever, as a fraction of
/// the approach speed, against the contact-law reference: the engine's
/// step makes `O(omega dt) = pi / 1000` errors, doubled for the two ends of
/// the contact, times a factor 1.5.
pub(crate) const LAW_TOLERANCE: f64 = 0.01;

/// What came out of an impact: the centre's velocity and the spin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rebound {
    /// Velocity along the wall (m/s).
    pub vx: f64,
    /// Velocity away from the wall (m/s).
    pub vy: f64,
    /// Angular velocity, counter-clockwise (rad/s).
    pub spin: f64,
}

/// Mass and moment of inertia of `shape` (unit thickness, docs/physics.md, Conventions).
fn mass_inertia(shape: Shape) -> (f64, f64) {
    let m = mass(shape.a, shape.b);
    (m, m * (shape.a * shape.a + shape.b * shape.b) / 4.0)
}

/// The engine's impact: `shape` at `angle` approaches the floor with
/// velocity `v`, no spin, gravity off, undamped linear law (so the normal
/// restitution is 1), friction `FRICTION` (0 with `frictionless`).
pub fn engine(shape: Shape, angle: f64, v: DVec2, frictionless: bool) -> Option<Rebound> {
    let (m, _) = mass_inertia(shape);
    let tc = PI * (m / STIFFNESS).sqrt();
    let dt = tc / STEPS_PER_CONTACT;
    let cfg = config(
        dt,
        DVec2::ZERO,
        constant_law(STIFFNESS, 0.0, TensionRule::Spring),
        Integrator::SymplecticEuler,
    );
    let mu = if frictionless { 0.0 } else { FRICTION };
    let velocity = Velocity {
        linear: v,
        angular: 0.0,
    };
    let mut sim: Simulation = above_floor(cfg, mu, shape, angle, 0.5 * v.y.abs() * dt, velocity);
    let mut seen = false;
    for _ in 0..(10.0 * STEPS_PER_CONTACT) as usize {
        sim.step();
        let touching = sim.diagnostics().wall_contacts > 0;
        if seen && !touching {
            let s = sim.particle_states()[0];
            return Some(Rebound {
                vx: s.velocity.linear.x,
                vy: s.velocity.linear.y,
                spin: s.velocity.angular,
            });
        }
        seen |= touching;
    }
    None
}

/// Rigid-body impact theory for a particle whose contact point lies at
/// lever `h` straight below its centre (a disc, an ellipse lying flat):
/// normal impulse `J_n = (1 + e) m v_n` with `e = 1`; the contact point's
/// slip `u = v_t + omega h` is brought to zero by `J_t = u m_t`, `1/m_t =
/// 1/m + h^2/I`, if Coulomb allows (`J_t <= mu J_n`: sticking), else `J_t =
/// mu J_n` (sliding). Returns the rebound and whether it slid.
pub(crate) fn rigid_body(m: f64, inertia: f64, h: f64, v: DVec2, mu: f64) -> (Rebound, bool) {
    let jn = 2.0 * m * -v.y;
    let mt = 1.0 / (1.0 / m + h * h / inertia);
    let stick = v.x * mt;
    let sliding = stick.abs() > mu * jn;
    let jt = if sliding { mu * jn * v.x.signum() } else { stick };
    (
        Rebound {
            vx: v.x - jt / m,
            vy: -v.y,
            spin: -h * jt / inertia,
        },
        sliding,
    )
}

/// Steps of the reference integration per contact time.
const REFERENCE_STEPS: f64 = 2e5;

/// The contact law of docs/physics.md section 4 (undamped, incremental springs,
/// `k_s = s k_n`, slip at `|e_s| > mu e_n`, eq. 18) on one contact below the
/// centre of a body of mass `m`, inertia `I` and half-height `b`, the
/// contact point on the wall line (lever `b - overlap`), integrated with
/// [`REFERENCE_STEPS`] steps per contact time: no geometry, no ECS, the
/// equations alone.
pub(crate) fn law_reference(m: f64, inertia: f64, b: f64, v: DVec2, mu: f64, shear_ratio: f64) -> Rebound {
    let tc = PI * (m / STIFFNESS).sqrt();
    let h = tc / REFERENCE_STEPS;
    let (mut vx, mut vy, mut spin) = (v.x, v.y, 0.0);
    let (mut overlap, mut e_n, mut e_s) = (0.0f64, 0.0f64, 0.0f64);
    for _ in 0..(10.0 * REFERENCE_STEPS) as usize {
        let lever = b - overlap;
        e_n += STIFFNESS * -vy * h;
        if e_n < 0.0 {
            break;
        }
        e_s += shear_ratio * STIFFNESS * (vx + spin * lever) * h;
        if e_s.abs() > mu * e_n {
            e_s = mu * e_n * e_s.signum();
        }
        vx -= e_s / m * h;
        vy += e_n / m * h;
        spin -= lever * e_s / inertia * h;
        overlap -= vy * h;
    }
    Rebound { vx, vy, spin }
}

/// Support point of `shape` at `angle` in direction -y, relative to the
/// centre: the contact point on a floor.
pub(crate) fn lowest_point(shape: Shape, angle: f64) -> DVec2 {
    let (s, c) = angle.sin_cos();
    // Direction -y in the particle's frame, then the support map
    // (a^2 u_x, b^2 u_y) / |(a u_x, b u_y)|.
    let u = DVec2::new(-s, -c);
    let local = DVec2::new(shape.a * shape.a * u.x, shape.b * shape.b * u.y)
        / DVec2::new(shape.a * u.x, shape.b * u.y).length();
    DVec2::new(c * local.x - s * local.y, s * local.x + c * local.y)
}

/// Frictionless rigid-body impact of a tilted ellipse dropped at speed
/// `speed` (e = 1): the normal impulse at the contact point `r` makes a
/// moment, `J = 2 u_n / (1/m + r_x^2 / I)`, `v_y' = -v_y + J/m`, `omega' =
/// r_x J / I`.
pub(crate) fn tilted_rigid_body(shape: Shape, angle: f64, speed: f64) -> Rebound {
    let (m, inertia) = mass_inertia(shape);
    let r = lowest_point(shape, angle);
    let j = 2.0 * speed / (1.0 / m + r.x * r.x / inertia);
    Rebound {
        vx: 0.0,
        vy: -speed + j / m,
        spin: r.x * j / inertia,
    }
}

/// The section.
pub fn run() -> Section {
    let mut sec = Section::new(
        "Oblique impact on a wall (Chung & Ooi 2011, test 6)",
        "A disc (r = 5 cm) and an ellipse lying flat (a = 10 cm, b = 5 cm) hit a fixed wall at 1 m/s at \
         incidence angles 10-85 degrees from the normal, without spin, gravity off, undamped linear law (k_n = 1e8 \
         N/m, k_s = 0.25 k_n: normal restitution 1), friction 0.3, 1000 steps per contact.\n\n\
         References: (1) rigid-body impact theory with Coulomb friction (the contact point's slip stopped if \
         Coulomb allows: sticking; else tangential impulse mu J_n: sliding), which ignores the tangential \
         spring; (2) the same contact law on one contact, integrated with 2e5 steps per contact from its equations \
         alone (sabo-verify's law_reference). In the sliding regime both must agree with the engine; in the \
         sticking regime the tangential spring stores and returns energy, so the rebound differs from (1), as \
         Chung & Ooi show for every code with a tangential spring, and only (2) is the expected value.\n\n\
         The ellipse's own effect: a frictionless ellipse tilted 45 degrees, dropped vertically, must leave \
         spinning, with the spin and bounce of the rigid-body normal impulse at its off-centre contact point.",
    );
    let mut table = Table {
        caption: "Rebound (v_t', omega' h in m/s; angle of the rebound from the normal, degrees)".into(),
        header: [
            "shape",
            "incidence",
            "regime",
            "rigid body v_t'",
            "law ref. v_t'",
            "sabo v_t'",
            "rigid body omega' h",
            "law ref. omega' h",
            "sabo omega' h",
            "sabo rebound angle",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![],
    };
    for (label, shape) in [
        ("disc", Shape::circle(0.05)),
        ("flat ellipse", Shape { a: 0.1, b: 0.05 }),
    ] {
        let (m, inertia) = mass_inertia(shape);
        for deg in ANGLES_DEG {
            let th = deg.to_radians();
            let v = DVec2::new(SPEED * th.sin(), -SPEED * th.cos());
            let (rigid, sliding) = rigid_body(m, inertia, shape.b, v, FRICTION);
            let law = law_reference(m, inertia, shape.b, v, FRICTION, 0.25);
            let got = engine(shape, 0.0, v, false);
            let name = format!("{label}, {deg} deg");
            let Some(got) = got else {
                sec.cases.push(Case::error(
                    Claim {
                        name: &name,
                        checked: "rebound",
                        source: "-",
                        why: "-",
                    },
                    "the contact did not end",
                ));
                continue;
            };
            let h = shape.b;
            let why = "O(omega dt) at 1000 steps per contact, as a fraction of the 1 m/s approach";
            let source = "the contact law's equations, integrated alone";
            sec.cases.push(Case::absolute(
                Claim {
                    name: &format!("{name}: v_t'"),
                    checked: "tangential rebound velocity (m/s)",
                    source,
                    why,
                },
                law.vx,
                got.vx,
                LAW_TOLERANCE * SPEED,
            ));
            sec.cases.push(Case::absolute(
                Claim {
                    name: &format!("{name}: omega' h"),
                    checked: "spin times lever b (m/s)",
                    source,
                    why,
                },
                law.spin * h,
                got.spin * h,
                LAW_TOLERANCE * SPEED,
            ));
            if sliding {
                // The lever is b - overlap during the contact; the largest
                // overlap is v_n sqrt(m/k), so the rigid-body value (lever
                // b) is off by up to that fraction of the spin, plus the
                // step's O(omega dt).
                let overlap = -v.y * (m / STIFFNESS).sqrt();
                let tol = LAW_TOLERANCE * SPEED + overlap / h * (rigid.spin * h).abs();
                sec.cases.push(Case::absolute(
                    Claim {
                        name: &format!("{name}: sliding omega' h"),
                        checked: "spin times lever b in gross sliding (m/s)",
                        source: "rigid-body theory: omega' = -mu J_n h / I",
                        why: "largest overlap / lever of the spin, plus O(omega dt)",
                    },
                    rigid.spin * h,
                    got.spin * h,
                    tol,
                ));
                sec.cases.push(Case::absolute(
                    Claim {
                        name: &format!("{name}: sliding v_t'"),
                        checked: "tangential rebound velocity in gross sliding (m/s)",
                        source: "rigid-body theory: v_t' = v_t - mu (1 + e) v_n",
                        why: "O(omega dt) of the approach speed",
                    },
                    rigid.vx,
                    got.vx,
                    LAW_TOLERANCE * SPEED,
                ));
            }
            table.rows.push(vec![
                label.to_string(),
                format!("{deg}"),
                if sliding { "sliding" } else { "sticking" }.to_string(),
                num(rigid.vx),
                num(law.vx),
                num(got.vx),
                num(rigid.spin * h),
                num(law.spin * h),
                num(got.spin * h),
                num(got.vx.atan2(got.vy).to_degrees()),
            ]);
        }
    }
    sec.tables.push(table);

    // The tilted ellipse.
    let shape = Shape { a: 0.1, b: 0.05 };
    let angle = 45f64.to_radians();
    let (m, inertia) = mass_inertia(shape);
    let theory = tilted_rigid_body(shape, angle, SPEED);
    let claim_name = "tilted ellipse, frictionless";
    match engine(shape, angle, DVec2::new(0.0, -SPEED), true) {
        Some(got) => {
            // The ellipse turns by about omega' tc during the contact,
            // which moves its contact point and changes the lever r_x; the
            // tolerance is that change, relative, of the spin, plus
            // O(omega dt).
            let r0 = lowest_point(shape, angle).x;
            let tc = PI * (m / STIFFNESS).sqrt();
            let r1 = lowest_point(shape, angle + theory.spin * tc).x;
            let drift = ((r1 - r0) / r0).abs();
            let lever = r0.abs();
            sec.cases.push(Case::absolute(
                Claim {
                    name: &format!("{claim_name}: omega' r_x"),
                    checked: "spin from a normal impact, times the lever (m/s)",
                    source: "rigid-body impulse at the off-centre contact point",
                    why: "the lever's change while the ellipse turns during the contact, plus O(omega dt)",
                },
                theory.spin * lever,
                got.spin * lever,
                LAW_TOLERANCE * SPEED + drift * (theory.spin * lever).abs(),
            ));
            sec.cases.push(Case::absolute(
                Claim {
                    name: &format!("{claim_name}: v_y'"),
                    checked: "bounce velocity (m/s)",
                    source: "rigid-body impulse at the off-centre contact point",
                    why: "as the spin",
                },
                theory.vy,
                got.vy,
                LAW_TOLERANCE * SPEED + drift * SPEED,
            ));
            let ke = 0.5 * m * (got.vx * got.vx + got.vy * got.vy) + 0.5 * inertia * got.spin * got.spin;
            sec.cases.push(Case::relative(
                Claim {
                    name: &format!("{claim_name}: energy"),
                    checked: "kinetic energy after over before (undamped, frictionless: conserved)",
                    source: "energy conservation",
                    why: "O(omega dt) of the symplectic scheme",
                },
                1.0,
                ke / (0.5 * m * SPEED * SPEED),
                LAW_TOLERANCE,
            ));
        }
        None => sec.cases.push(Case::error(
            Claim {
                name: claim_name,
                checked: "rebound",
                source: "-",
                why: "-",
            },
            "the contact did not end",
        )),
    }
    sec
}
