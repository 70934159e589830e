//! The `output` section: defaults, units, ranges of `pressure_bin` and
//! `vtk_interval`, and the `figures` switch; the `checkpoint` and `guards`
//! sections: defaults, round trip, ranges.

use sabo_scenario::{load_str, to_ron_string};

fn scenario(output: &str) -> String {
    format!(
        r#"(
    name: "out",
    material: (density: "2690 kg/m^3", youngs_modulus: "73.5 MPa", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.5),
    frame: (rectangle: (width: "0.5 m", height: "0.5 m")),
    fill: [Lattice(grain: Circle(radius: "5 cm"), spacing: Gap(x: "3 cm", y: "1 cm"), count: 3)],
    {output}
)"#
    )
}

#[test]
fn defaults_are_every_file_an_auto_bin_figures_and_no_snapshots() {
    let l = load_str(&scenario(""), "out.ron").unwrap_or_else(|e| panic!("{e}"));
    let o = l.scenario.output;
    assert!(o.particles && o.wall_contacts && o.contacts && o.figures);
    assert_eq!(o.pressure_bin, None);
    assert_eq!(o.vtk_interval, None);
    // wall_history.csv every 0.01 s unless said otherwise.
    assert_eq!(o.history_interval.si(), 0.01);
}

#[test]
fn bin_and_interval_take_units_and_survive_the_resolved_form() {
    let src = scenario(
        r#"output: (pressure_bin: "14 cm", figures: false, vtk_interval: "50 ms", history_interval: "2 ms"),"#,
    );
    let l = load_str(&src, "out.ron").unwrap_or_else(|e| panic!("{e}"));
    let o = l.scenario.output;
    assert!((o.pressure_bin.unwrap().si() - 0.14).abs() < 1e-15);
    assert!((o.vtk_interval.unwrap().si() - 0.05).abs() < 1e-15);
    assert!(!o.figures);
    assert!((o.history_interval.si() - 0.002).abs() < 1e-18);
    let again = load_str(&to_ron_string(&l.scenario), "resolved").unwrap();
    assert_eq!(again.scenario.output, o);
}

#[test]
fn a_bin_or_interval_that_is_not_positive_is_refused_with_its_field() {
    for (field, output) in [
        ("output.pressure_bin", r#"output: (pressure_bin: "0 m"),"#),
        ("output.pressure_bin", r#"output: (pressure_bin: "-1 cm"),"#),
        ("output.vtk_interval", r#"output: (vtk_interval: "0 s"),"#),
        ("output.history_interval", r#"output: (history_interval: "0 s"),"#),
        ("output.history_interval", r#"output: (history_interval: "-1 ms"),"#),
    ] {
        let e = load_str(&scenario(output), "out.ron").expect_err(output);
        let msg = e.to_string();
        assert!(msg.contains(field) && msg.contains("not positive"), "{msg}");
        assert_eq!(e.exit_code(), 2);
    }
    // A length where a time belongs names the unit problem.
    let e = load_str(&scenario(r#"output: (vtk_interval: "1 m"),"#), "out.ron").unwrap_err();
    assert!(e.to_string().contains("vtk_interval"), "{e}");
}

#[test]
fn checkpoint_and_guard_defaults_reach_the_core_and_survive_the_resolved_form() {
    let l = load_str(&scenario(""), "out.ron").unwrap_or_else(|e| panic!("{e}"));
    let k = l.scenario.checkpoint;
    assert_eq!(k.interval, None);
    assert_eq!(k.wall_interval.map(|t| t.si()), Some(60.0));
    assert_eq!(k.keep, 3);
    let sim = l.simulation(Some(1)).unwrap();
    let limits = sim.world().resource::<sabo_core::guards::Guards>().limits;
    assert_eq!(limits, sabo_core::GuardLimits::default());
    let src = scenario(
        r#"checkpoint: (interval: "50 ms", wall_interval: None, keep: 5),
    guards: (max_overlap_ratio: 0.25, frame_margin: None, energy_growth: 100),"#,
    );
    let l = load_str(&src, "out.ron").unwrap_or_else(|e| panic!("{e}"));
    let again = load_str(&to_ron_string(&l.scenario), "resolved").unwrap();
    assert_eq!(again.scenario.checkpoint, l.scenario.checkpoint);
    assert_eq!(again.scenario.guards, l.scenario.guards);
    let sim = again.simulation(Some(1)).unwrap();
    let limits = sim.world().resource::<sabo_core::guards::Guards>().limits;
    assert_eq!(limits.max_overlap_ratio, Some(0.25));
    assert_eq!(limits.frame_margin, None);
    assert_eq!(limits.energy_growth, Some(100.0));
}

#[test]
fn bad_checkpoint_and_guard_values_are_refused_with_their_field() {
    for (field, text, section) in [
        (
            "checkpoint.interval",
            "not positive",
            r#"checkpoint: (interval: "0 s"),"#,
        ),
        (
            "checkpoint.wall_interval",
            "not positive",
            r#"checkpoint: (wall_interval: "-1 s"),"#,
        ),
        ("checkpoint.keep", ">= 1", "checkpoint: (keep: 0),"),
        ("guards.max_overlap_ratio", "> 0", "guards: (max_overlap_ratio: 0),"),
        ("guards.frame_margin", ">= 0", "guards: (frame_margin: -1),"),
        ("guards.energy_growth", "None to turn", "guards: (energy_growth: inf),"),
    ] {
        let e = load_str(&scenario(section), "out.ron").expect_err(section);
        let msg = e.to_string();
        assert!(msg.contains(field) && msg.contains(text), "{section}: {msg}");
        assert_eq!(e.exit_code(), 2);
    }
}

/// The `reference` field: angles with their units, optional each, absent
/// by default, and the same after the resolved form (written in radians).
#[test]
fn reference_angles_take_units_and_survive_the_resolved_form() {
    assert_eq!(load_str(&scenario(""), "out.ron").unwrap().scenario.reference, None);
    let src = scenario(r#"reference: (friction_angle: "32 deg", wall_friction_angle: "0.3 rad"),"#);
    let l = load_str(&src, "out.ron").unwrap_or_else(|e| panic!("{e}"));
    let r = l.scenario.reference.expect("given");
    // 32 deg through the unit table's pi / 180: one rounding.
    assert!((r.friction_angle.unwrap().si() - 32f64.to_radians()).abs() < 1e-15);
    assert_eq!(r.wall_friction_angle.unwrap().si(), 0.3);
    let again = load_str(&to_ron_string(&l.scenario), "resolved").unwrap();
    assert_eq!(again.scenario.reference, l.scenario.reference);
    let only_phi = load_str(&scenario(r#"reference: (friction_angle: "20 deg"),"#), "out.ron").unwrap();
    assert_eq!(only_phi.scenario.reference.unwrap().wall_friction_angle, None);
}

/// A negative angle, one of 90 deg or more, a bare number and an unknown
/// field are refused, naming the file, line and column (the field is on
/// line 6 of [`scenario`]'s text) and the field, with exit code 2.
#[test]
fn bad_reference_angles_are_refused_at_their_place() {
    for (field, text, problem) in [
        (
            "reference.friction_angle",
            r#"reference: (friction_angle: "-5 deg"),"#,
            "allowed: an angle",
        ),
        (
            "reference.friction_angle",
            r#"reference: (friction_angle: "90 deg"),"#,
            "allowed: an angle",
        ),
        (
            "reference.wall_friction_angle",
            r#"reference: (wall_friction_angle: "2 rad"),"#,
            "allowed: an angle",
        ),
        (
            "reference.friction_angle",
            r#"reference: (friction_angle: 30),"#,
            "unit",
        ),
        ("reference.phi", r#"reference: (phi: "30 deg"),"#, "friction_angle"),
    ] {
        let e = load_str(&scenario(text), "out.ron").expect_err(text);
        let msg = e.to_string();
        assert!(
            msg.contains("out.ron:6:") && msg.contains(field) && msg.contains(problem),
            "{text}: {msg}"
        );
        assert_eq!(e.exit_code(), 2);
    }
}
