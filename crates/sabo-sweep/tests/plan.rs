//! Planning a sweep: the variants' order, values and labels, and the
//! sweep file's own errors.

use std::path::PathBuf;

use sabo_scenario::LoadOptions;
use sabo_sweep::plan::{parse_str, plan_file};

/// A fresh folder with the runner tests' small base scenario.
fn folder(name: &str, sweep: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep-plan").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    let base = r#"(
        name: "b",
        material: (density: "2.69 gf/cm^3", youngs_modulus: "750 kgf/cm^2", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.577),
        frame: (rectangle: (width: "0.6 m", height: "2 m", right: false)),
        fill: [Lattice(grain: Circle(radius: "7 cm"), arrangement: Square, spacing: Pitch(x: "20 cm", y: "20 cm"), first_row: "20 cm", count: 4)],
        loads: [BackPressure(side: Right, pressure: "1 kPa", band_height: "14 cm")],
        end: (time_limit: "1 s"),
    )"#;
    std::fs::write(d.join("base.ron"), base).unwrap();
    std::fs::write(d.join("sweep.ron"), sweep).unwrap();
    d
}

#[test]
fn product_order_ranges_with_units_rows_and_seeds() {
    let d = folder(
        "product",
        r#"(name: "p", base: "base.ron",
            axes: [(name: "mu", path: "material.friction", values: [0.2, 0.4]),
                   (name: "p", path: "loads[0].pressure", range: (from: 5, to: 15, count: 3, unit: "kPa"))],
            replicates: (seeds: [7, 8]))"#,
    );
    let s = plan_file(&d.join("sweep.ron"), &d.join("out"), &LoadOptions::default()).unwrap();
    assert_eq!(s.variants.len(), 12);
    let described: Vec<String> = s.variants.iter().take(3).map(|v| v.describe()).collect();
    assert_eq!(
        described,
        [
            "mu = 0.2, p = 5 kPa, seed = 7",
            "mu = 0.2, p = 5 kPa, seed = 8",
            "mu = 0.2, p = 10 kPa, seed = 7"
        ]
    );
    assert_eq!(s.variants[11].describe(), "mu = 0.4, p = 15 kPa, seed = 8");
    assert_eq!(s.variants[11].folder, "v011");
    // The values are in the variant's scenario, which loads.
    let v = &s.variants[11];
    assert!(v.error.is_none(), "{:?}", v.error);
    let l = sabo_scenario::load_str(v.scenario.as_ref().unwrap(), "v").unwrap();
    assert_eq!(l.scenario.material.friction, 0.4);
    assert_eq!(l.scenario.seed, 8);
    assert_eq!(l.scenario.name, "p-v011");
    let sabo_scenario::schema::Load::BackPressure(bp) = &l.scenario.loads[0] else {
        panic!("not a back pressure")
    };
    assert_eq!(bp.pressure.si(), 15e3);

    // A range's values are the decimals it names, without rounding error.
    let d = folder(
        "range",
        r#"(name: "g", base: "base.ron", axes: [(name: "mu", path: "material.friction", range: (from: 0.3, to: 0.9, count: 4))])"#,
    );
    let s = plan_file(&d.join("sweep.ron"), &d.join("out"), &LoadOptions::default()).unwrap();
    let labels: Vec<&str> = s.variants.iter().map(|v| v.settings[0].label.as_str()).collect();
    assert_eq!(labels, ["0.3", "0.5", "0.7", "0.9"]);
    assert_eq!(s.variants[2].settings[0].number, Some(0.7));

    let d = folder(
        "rows",
        r#"(name: "r", base: "base.ron",
            axes: [(path: "material.friction"), (path: "fill[0].count")],
            combine: Rows([[0.3, 2], [0.5, 3]]))"#,
    );
    let s = plan_file(&d.join("sweep.ron"), &d.join("out"), &LoadOptions::default()).unwrap();
    let described: Vec<String> = s.variants.iter().map(|v| v.describe()).collect();
    assert_eq!(
        described,
        [
            "material.friction = 0.3, fill[0].count = 2",
            "material.friction = 0.5, fill[0].count = 3"
        ]
    );
}

#[test]
fn a_bad_sweep_file_is_an_error_naming_the_place() {
    let cases = [
        (
            r#"(name: "x", base: "b.ron", axes: [(path: "a", values: [1], colour: 2)])"#,
            "1:",
        ),
        (r#"(name: "x y", base: "b.ron")"#, "not a sweep name"),
        (r#"(name: "x", base: "b.ron", axes: [(path: "a")])"#, "either `values"),
        (
            r#"(name: "x", base: "b.ron", axes: [(path: "a[", values: [1])])"#,
            "without `]`",
        ),
        (
            r#"(name: "x", base: "b.ron", axes: [(path: "a")], combine: Rows([[1, 2]]))"#,
            "row 0 has 2",
        ),
        (
            r#"(name: "x", base: "b.ron", axes: [(path: "a", values: [1], labels: ["u", "v"])])"#,
            "2 label(s) for 1",
        ),
        (
            r#"(name: "x", base: "b.ron", axes: [(path: "a", values: [1])], figures: [(y: "k", x: "b")])"#,
            "no axis `b`",
        ),
        (r#"(name: "x", base: "b.ron", replicates: (seeds: []))"#, "no seeds"),
    ];
    for (src, want) in cases {
        let e = parse_str(src, "s.ron").unwrap_err();
        assert!(e.starts_with("s.ron") && e.contains(want), "{src}: {e}");
    }
    // A path that goes nowhere is the variant's error, naming what is there.
    let d = folder(
        "nowhere",
        r#"(name: "n", base: "base.ron", axes: [(path: "materal.friction", values: [0.3])])"#,
    );
    let s = plan_file(&d.join("sweep.ron"), &d.join("out"), &LoadOptions::default()).unwrap();
    let e = s.variants[0].error.as_deref().unwrap();
    assert!(
        e.contains("variant v000") && e.contains("no field `materal`") && e.contains("material"),
        "{e}"
    );
}

#[test]
fn the_sweeps_of_the_scenarios_folder_plan_without_a_bad_variant() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep-plan/folder");
    for (file, variants) in [("design-chart.ron", 30), ("friction.ron", 12)] {
        let s = plan_file(&dir.join(file), &out, &LoadOptions::default()).unwrap();
        assert_eq!(s.variants.len(), variants, "{file}");
        for v in &s.variants {
            assert!(v.error.is_none(), "{file}: {:?}", v.error);
        }
    }
}

/// The Example 3 scenario of `pattern` (`A`..`E`) in `scenarios/`,
/// parsed (defaults open, as a sweep's base is).
fn example3(pattern: &str) -> sabo_scenario::Scenario {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenarios")
        .join(format!("example3-pattern-{}.ron", pattern.to_lowercase()));
    let src = std::fs::read_to_string(&path).unwrap();
    sabo_scenario::parse_str(&src, &path.display().to_string()).unwrap().0
}

/// Each variant of the Example 3 study sweeps is its pattern's scenario
/// file with only the back pressure, the seed, the names (and for the
/// closed top, the lid that stage 2 adds) changed: the patterns are the
/// scenario files', written once.
#[test]
fn the_example3_study_sweeps_are_the_pattern_files() {
    use sabo_scenario::schema::Load;
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/sweeps");
    let out = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("sweep-plan/example3");
    for (file, variants, lid) in [
        ("example3-back-pressure.ron", 75, false),
        ("example3-closed-top.ron", 50, true),
    ] {
        let s = plan_file(&dir.join(file), &out, &LoadOptions::default()).unwrap();
        assert_eq!(s.variants.len(), variants, "{file}");
        let mut patterns = std::collections::BTreeSet::new();
        for v in &s.variants {
            assert!(v.error.is_none(), "{file}: {:?}", v.error);
            let (mut got, _) = sabo_scenario::parse_str(v.scenario.as_deref().unwrap(), file).unwrap();
            let pattern = got.description.strip_prefix("Pattern ").unwrap().to_string();
            let mut want = example3(&pattern);
            patterns.insert(pattern);
            assert_eq!(got.seed, v.seed.unwrap());
            let Load::BackPressure(b) = &got.stages[1].loads[0] else {
                panic!("{file}: stage 2's load is not a back pressure")
            };
            let pressure = b.pressure;
            let Load::BackPressure(w) = &mut want.stages[1].loads[0] else {
                panic!("a pattern file's stage 2 load is not a back pressure")
            };
            w.pressure = pressure;
            if lid {
                assert_eq!(got.frame.walls.len(), 1, "{file}: one lid");
                assert_eq!(got.frame.walls[0].name, "lid");
                assert_eq!(got.stages[1].add_walls, ["lid"]);
                got.frame.walls.clear();
                got.stages[1].add_walls.clear();
            }
            want.name = got.name.clone();
            want.description = got.description.clone();
            want.seed = got.seed;
            assert_eq!(got, want, "{file}: {}", v.folder);
        }
        assert_eq!(patterns.len(), 5, "{file}: {patterns:?}");
    }
}
