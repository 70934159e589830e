//! The `output` section: defaults, units, ranges of `pressure_bin` and
//! `vtk_interval`, and the `figures` switch.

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
}

#[test]
fn bin_and_interval_take_units_and_survive_the_resolved_form() {
    let src = scenario(r#"output: (pressure_bin: "14 cm", figures: false, vtk_interval: "50 ms"),"#);
    let l = load_str(&src, "out.ron").unwrap_or_else(|e| panic!("{e}"));
    let o = l.scenario.output;
    assert!((o.pressure_bin.unwrap().si() - 0.14).abs() < 1e-15);
    assert!((o.vtk_interval.unwrap().si() - 0.05).abs() < 1e-15);
    assert!(!o.figures);
    let again = load_str(&to_ron_string(&l.scenario), "resolved").unwrap();
    assert_eq!(again.scenario.output, o);
}

#[test]
fn a_bin_or_interval_that_is_not_positive_is_refused_with_its_field() {
    for (field, output) in [
        ("output.pressure_bin", r#"output: (pressure_bin: "0 m"),"#),
        ("output.pressure_bin", r#"output: (pressure_bin: "-1 cm"),"#),
        ("output.vtk_interval", r#"output: (vtk_interval: "0 s"),"#),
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
