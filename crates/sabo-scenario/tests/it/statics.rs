//! Fixed and prescribed particles, gravity as a vector, the initial overlap
//! tolerance and local damping, through scenario files (issue 19): the
//! three-disc statics case (scenarios/statics/three-discs.ron) against its
//! closed form, and an ellipse on an incline (tilted gravity) against the
//! largest angle its shape can stand on.

use std::path::Path;

use sabo_core::{RunEnd, Simulation};
use sabo_scenario::{LoadedScenario, load_file, load_str};

fn three_discs_src() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/statics/three-discs.ron");
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every particle-particle contact's `(owner, partner, f_n, f_s)`.
fn pair_forces(sim: &mut Simulation) -> Vec<(u32, u32, f64, f64)> {
    sim.pair_contacts()
        .iter()
        .map(|c| (c.i, c.j, c.detail.normal_force, c.detail.shear_force))
        .collect()
}

/// The closed form of the three-disc case: `(F_n, F_t) / (m g)` at contact
/// angle 30 degrees from the vertical and `s = k_t / k_n` (the derivation
/// is in the scenario file's comments).
fn three_disc_closed_form(s: f64) -> (f64, f64) {
    let th = 30f64.to_radians();
    let f_n = 1.0 / (2.0 * (th.cos() + s * th.tan() * th.sin()));
    (f_n, s * th.tan() * f_n)
}

/// Runs the three-disc scenario `src` to rest and returns both contacts'
/// forces over the upper disc's weight, and the fixed discs' positions.
fn run_three_discs(src: &str) -> (Vec<(f64, f64)>, Vec<sabo_core::DVec2>) {
    let l: LoadedScenario = load_str(src, "three-discs.ron").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(l.motions.len(), 3);
    assert!(l.motions[0].is_some() && l.motions[1].is_some() && l.motions[2].is_none());
    let mut sim = l.simulation(Some(1)).unwrap();
    let end = sim.run();
    assert!(matches!(end, RunEnd::Rest { .. }), "{end:?}");
    let states = sim.particle_states();
    let mg = states[2].mass.mass * sabo_core::units::STANDARD_GRAVITY;
    let forces: Vec<(f64, f64)> = pair_forces(&mut sim)
        .into_iter()
        .filter(|c| c.1 == 2)
        .map(|c| (c.2 / mg, c.3.abs() / mg))
        .collect();
    (forces, states[..2].iter().map(|p| p.pose.position).collect())
}

#[test]
fn the_three_disc_scenario_carries_the_closed_form_forces() {
    let (forces, fixed) = run_three_discs(&three_discs_src());
    let (f_n, f_t) = three_disc_closed_form(0.25);
    assert!(
        (f_n - 0.53294).abs() < 1e-5 && (f_t - 0.07692).abs() < 1e-5,
        "{f_n} {f_t}"
    );
    assert_eq!(forces.len(), 2, "{forces:?}");
    eprintln!("three discs: (F_n, F_t) / m g = {forces:?}, closed form ({f_n}, {f_t})");
    // 1e-3 of m g: the overlap (m g / k_n, about 1e-5 of the radius) turns
    // the contact angle by less than 1e-5 rad, and at rest the unbalanced
    // force is below 1e-7 m g (the scenario's rest criterion), so the
    // closed form holds to far better than the tolerance asked for.
    for (n, t) in &forces {
        assert!((n - f_n).abs() < 1e-3, "F_n = {n} m g, expected {f_n}");
        assert!((t - f_t).abs() < 1e-3, "F_t = {t} m g, expected {f_t}");
    }
    // The fixed discs did not move, bit for bit.
    assert_eq!(fixed[0], sabo_core::DVec2::new(-0.07, 0.30));
    assert_eq!(fixed[1], sabo_core::DVec2::new(0.07, 0.30));
}

#[test]
fn local_damping_alone_reaches_the_same_three_disc_forces() {
    // The contacts' dashpots off, Cundall's local damping (alpha = 0.7)
    // the only dissipation: at rest it vanishes, and the springs hold
    // what the straight sinking loaded them with.
    let src = three_discs_src()
        .replace("time: (dt: \"1e-4 s\")", "time: (dt: \"1e-4 s\", local_damping: 0.7)")
        .replace(
            "output: (figures: false),",
            "contact: (damping_ratio: 0.0),\n    output: (figures: false),",
        );
    assert!(src.contains("local_damping: 0.7") && src.contains("damping_ratio: 0.0"));
    let l = load_str(&src, "t.ron").unwrap();
    assert_eq!(l.scenario.time.local_damping, Some(0.7));
    let (forces, _) = run_three_discs(&src);
    let (f_n, f_t) = three_disc_closed_form(0.25);
    eprintln!("three discs, local damping alone: (F_n, F_t) / m g = {forces:?}");
    assert_eq!(forces.len(), 2, "{forces:?}");
    // The same tolerance and reasons as the undamped case.
    for (n, t) in &forces {
        assert!((n - f_n).abs() < 1e-3, "F_n = {n} m g, expected {f_n}");
        assert!((t - f_t).abs() < 1e-3, "F_t = {t} m g, expected {f_t}");
    }
    // Without any damping the disc does not come to rest in the 5 s.
    let undamped = three_discs_src().replace(
        "output: (figures: false),",
        "contact: (damping_ratio: 0.0),\n    output: (figures: false),",
    );
    let mut sim = load_str(&undamped, "t.ron").unwrap().simulation(Some(1)).unwrap();
    assert!(matches!(sim.run(), RunEnd::TimeLimit { .. }));
}

#[test]
fn without_the_tolerance_the_touching_discs_are_refused() {
    let src = three_discs_src().replace("overlap_tolerance: \"1e-9 m\",", "");
    let e = load_str(&src, "three-discs.ron").unwrap_err().to_string();
    assert!(
        e.contains("three-discs.ron:") && e.contains("fill[0].particles[2]"),
        "{e}"
    );
    assert!(e.contains("overlap_tolerance"), "{e}");
}

/// The largest angle `psi_max` between an ellipse's radius vector and its
/// normal at the same boundary point, `tan psi_max = (a^2 - b^2) / (2 a b)`:
/// on an incline steeper than this no orientation has its centre above the
/// contact point along gravity, so a rolling-only ellipse tips over.
fn psi_max(a: f64, b: f64) -> f64 {
    ((a * a - b * b) / (2.0 * a * b)).atan()
}

/// The boundary point of parametric angle `t` of an ellipse (axes a, b,
/// unrotated), its outward normal, and the angle between them.
fn radius_and_normal(a: f64, b: f64, t: f64) -> (sabo_core::DVec2, sabo_core::DVec2, f64) {
    let r = sabo_core::DVec2::new(a * t.cos(), b * t.sin());
    let n = sabo_core::DVec2::new(b * t.cos(), a * t.sin()).normalize();
    (r, n, r.normalize().dot(n).clamp(-1.0, 1.0).acos())
}

/// An ellipse (a = 10 cm, b = 5 cm) on a horizontal floor under gravity
/// tilted by `beta`, placed at its equilibrium orientation for `beta_eq`:
/// turned so that the radius vector to its lowest point makes `beta_eq`
/// with the floor's normal, and gravity along that radius vector when
/// `beta == beta_eq`. Returns the ellipse's rotation after `t` seconds.
fn ellipse_on_incline(beta: f64, beta_eq: f64, t: f64) -> f64 {
    let (a, b) = (0.1, 0.05);
    // The parametric angle of the bottom-right quadrant where the radius
    // and normal make beta_eq (psi grows from 0 at t = -pi/2 to psi_max),
    // by bisection.
    let (mut lo, mut hi) = (-std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2 + 1e-9);
    while radius_and_normal(a, b, hi).2 < beta_eq {
        hi += 1e-3;
    }
    for _ in 0..100 {
        let mid = 0.5 * (lo + hi);
        if radius_and_normal(a, b, mid).2 < beta_eq {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let (r, n, _) = radius_and_normal(a, b, lo);
    // Turn the ellipse so that n points straight down (-y).
    let phi = (-std::f64::consts::FRAC_PI_2) - n.y.atan2(n.x);
    let (s, c) = phi.sin_cos();
    let r_world = sabo_core::DVec2::new(c * r.x - s * r.y, s * r.x + c * r.y);
    let centre = sabo_core::DVec2::new(0.0, -r_world.y);
    // Gravity at beta from -y, tilted towards the side the contact point is
    // on (+x): along the radius vector when beta == beta_eq.
    let g = sabo_core::units::STANDARD_GRAVITY;
    let side = r_world.x.signum();
    let src = format!(
        r#"(
    name: "incline",
    gravity: ("{gx} m/s^2", "{gy} m/s^2"),
    material: (density: "2.69 gf/cm^3", youngs_modulus: "750 kgf/cm^2", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 1.0),
    frame: (walls: [(name: "floor", start: ("-10 m", "0 m"), end: ("10 m", "0 m"))]),
    fill: [Explicit(particles: [(position: ("{x} m", "{y} m"), a: "{a} m", b: "{b} m", angle: "{phi} rad")], overlap_tolerance: "1e-9 m")],
    end: (time_limit: "{t} s", rest: None),
    output: (figures: false),
)"#,
        gx = side * g * beta.sin(),
        gy = -g * beta.cos(),
        x = centre.x,
        y = centre.y,
    );
    let l = load_str(&src, "incline.ron").unwrap_or_else(|e| panic!("{e}"));
    let mut sim = l.simulation(Some(1)).unwrap();
    sim.run();
    let p = sim.particle_states()[0];
    p.pose.angle - phi
}

#[test]
fn an_ellipse_on_an_incline_stays_at_36_deg_and_tips_at_38_deg() {
    // 2:1: psi_max = atan(3/4) = 36.87 deg. Friction 1 > tan 38 deg: the
    // ellipse cannot slide, only roll.
    let max = psi_max(0.1, 0.05).to_degrees();
    assert!((max - 36.87).abs() < 0.01, "{max}");
    let beta = 36f64.to_radians();
    // Placed at its equilibrium for 36 deg it stays: it settles into the
    // contact (an overlap of about m g / k_n) and turns by a few 1e-4 rad
    // at most; 0.01 rad is 30 times that and far below the 0.05 rad by
    // which the equilibrium orientation moves between 36 and 36.87 deg.
    let turn = ellipse_on_incline(beta, beta, 1.0);
    eprintln!("2:1 ellipse at 36 deg: turned by {turn} rad");
    assert!(turn.abs() < 0.01, "turned by {turn} rad at 36 deg");
    // At 38 deg, from the same orientation, there is no equilibrium: it
    // tips over (more than a quarter turn within 1.5 s).
    let turn = ellipse_on_incline(38f64.to_radians(), beta, 1.5);
    eprintln!("2:1 ellipse at 38 deg: turned by {turn} rad");
    assert!(
        turn.abs() > std::f64::consts::FRAC_PI_2,
        "turned by {turn} rad at 38 deg"
    );
}

#[test]
fn gravity_is_a_magnitude_or_a_vector() {
    let base = |g: &str| {
        format!(
            r#"(
    name: "t",{g}
    material: (density: "2690 kg/m^3", youngs_modulus: "73.5 MPa", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.5),
    frame: (rectangle: (width: "2 m", height: "4 m")),
    fill: [Explicit(particles: [(position: ("1 m", "1 m"), a: "5 cm", b: "5 cm")])],
)"#
        )
    };
    let down = load_str(&base("\n    gravity: \"9.8 m/s^2\","), "t.ron").unwrap();
    assert_eq!(
        sabo_scenario::build::simulation_config(&down.scenario, None).gravity,
        sabo_core::DVec2::new(0.0, -9.8)
    );
    // Written back as it was read: a magnitude stays a string.
    let text = sabo_scenario::to_ron_string(&down.scenario);
    assert!(text.contains("gravity: \"9.8 m/s^2\""), "{text}");
    let tilted = load_str(&base("\n    gravity: (\"1 m/s^2\", \"-9.75 m/s^2\"),"), "t.ron").unwrap();
    assert_eq!(
        sabo_scenario::build::simulation_config(&tilted.scenario, None).gravity,
        sabo_core::DVec2::new(1.0, -9.75)
    );
    let text = sabo_scenario::to_ron_string(&tilted.scenario);
    let again = load_str(&text, "resolved.ron").unwrap();
    assert_eq!(again.scenario, tilted.scenario);
    // A bare number and a vector of three are errors at the field.
    let e = load_str(&base("\n    gravity: 9.8,"), "t.ron").unwrap_err().to_string();
    assert!(e.contains("t.ron:3:") && e.contains("gravity"), "{e}");
    let e = load_str(
        &base("\n    gravity: (\"1 m/s^2\", \"1 m/s^2\", \"1 m/s^2\"),"),
        "t.ron",
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("t.ron:3:") && e.contains("gravity") && e.contains("two"),
        "{e}"
    );
    let e = load_str(&base("\n    gravity: (\"1 m\", \"1 m/s^2\"),"), "t.ron")
        .unwrap_err()
        .to_string();
    assert!(e.contains("gravity") && e.contains("m/s^2"), "{e}");
}

#[test]
fn fixed_below_fixes_a_fills_lowest_row_and_prescribed_particles_move() {
    let src = r#"(
    name: "t",
    material: (density: "2690 kg/m^3", youngs_modulus: "73.5 MPa", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.5),
    frame: (rectangle: (width: "2 m", height: "4 m")),
    fill: [
        Lattice(grain: Circle(radius: "5 cm"), spacing: Pitch(x: "20 cm", y: "20 cm"), count: 30, fixed_below: "20 cm"),
        Explicit(particles: [(position: ("1 m", "3 m"), a: "5 cm", b: "5 cm", motion: Prescribed(velocity: ("0 m/s", "-1 m/s"), angular_velocity: "2 rad/s"))]),
    ],
    end: (time_limit: "0.1 s", rest: None),
)"#;
    let l = load_str(src, "t.ron").unwrap_or_else(|e| panic!("{e}"));
    // 10 columns; the first row (centres at 10 cm) is fixed, the rest free.
    let fixed = l.motions.iter().filter(|m| m.is_some()).count();
    assert_eq!(fixed, 10 + 1);
    for (p, m) in l.particles.iter().zip(&l.motions).take(30) {
        assert_eq!(m.is_some(), p.position.y < 0.2, "{p:?}");
    }
    let mut sim = l.simulation(Some(1)).unwrap();
    let start = sim.particle_states();
    sim.run();
    let end = sim.particle_states();
    // The fixed row stays put while the rows above fall onto it.
    for k in 0..10 {
        assert_eq!(end[k].pose.position, start[k].pose.position);
    }
    assert!(end[10].pose.position.y < start[10].pose.position.y - 0.01);
    // The prescribed particle moved at its velocity: 1000 steps of 1e-4 s
    // at -1 m/s and 2 rad/s, to rounding of the 1000 additions.
    let p = end[30];
    assert!((p.pose.position.y - (3.0 - 0.1)).abs() < 1e-12, "{:?}", p.pose);
    assert!((p.pose.angle - 0.2).abs() < 1e-12, "{:?}", p.pose);
    assert_eq!(p.velocity.linear, sabo_core::DVec2::new(0.0, -1.0));
    // A resolved scenario keeps the settings.
    let text = sabo_scenario::to_ron_string(&l.scenario);
    assert!(text.contains("fixed_below") && text.contains("Prescribed"), "{text}");
}

#[test]
fn bad_values_of_the_new_options_name_the_field_and_the_range() {
    let base = |extra: &str| {
        format!(
            r#"(
    name: "t",
    material: (density: "2690 kg/m^3", youngs_modulus: "73.5 MPa", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.5),
    frame: (rectangle: (width: "2 m", height: "4 m")),
    fill: [Explicit(particles: [(position: ("1 m", "1 m"), a: "5 cm", b: "5 cm")])],
    {extra}
)"#
        )
    };
    for (extra, field, allowed) in [
        ("time: (local_damping: 1.0),", "time.local_damping", "[0, 1)"),
        ("time: (local_damping: -0.1),", "time.local_damping", "[0, 1)"),
        (
            "contact: (rolling: (coefficient: 0.0)),",
            "contact.rolling.coefficient",
            "(0, 1]",
        ),
        (
            "contact: (rolling: (coefficient: 0.1, damping_ratio: -1.0)),",
            "contact.rolling.damping_ratio",
            "[0, 10]",
        ),
    ] {
        let e = load_str(&base(extra), "t.ron").unwrap_err().to_string();
        assert!(e.contains("t.ron:6:"), "{extra}: {e}");
        assert!(e.contains(field) && e.contains(allowed), "{extra}: {e}");
    }
    let e = load_str(&base("contact: (rolling: (coefficent: 0.1)),"), "t.ron")
        .unwrap_err()
        .to_string();
    assert!(e.contains("t.ron:6:") && e.contains("coefficent"), "{e}");
}

#[test]
fn the_three_disc_file_loads_as_a_file() {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/statics/three-discs.ron");
    let l = load_file(&path).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(l.particles.len(), 3);
    assert_eq!(l.scenario.name, "three-discs");
}
