//! Every file in `scenarios/` loads and validates, round-trips through its
//! resolved form, and matches what its comments promise.

use std::path::{Path, PathBuf};

use sabo_scenario::{load_file, load_str, to_ron_string};

fn scenario_files() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    files
}

#[test]
fn every_scenario_file_loads_and_validates() {
    let files = scenario_files();
    // Example 1, Example 2 A-D and the natural pile, Example 3 A-E.
    assert!(files.len() >= 11, "{files:?}");
    for f in &files {
        let l = load_file(f).unwrap_or_else(|e| panic!("{e}"));
        let stem = f.file_stem().unwrap().to_str().unwrap();
        assert_eq!(
            l.scenario.name, stem,
            "the name is the file's stem, so results/<name>/ is predictable"
        );
        assert!(!l.particles.is_empty());
        assert!(l.warnings.is_empty(), "{}: {:?}", f.display(), l.warnings);
        if stem.starts_with("example") {
            // Every paper example has the 179 particles of Example 1.
            assert_eq!(l.particles.len(), 179, "{stem}");
            assert!(l.scenario.loads.is_empty());
        }
    }
}

#[test]
fn every_scenario_file_round_trips_through_its_resolved_form() {
    let mut files = scenario_files();
    files.push(Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/it/data/every-variant.ron"));
    for f in &files {
        let first = load_file(f).unwrap_or_else(|e| panic!("{e}"));
        let text = to_ron_string(&first.scenario);
        let second = load_str(&text, "resolved").unwrap_or_else(|e| panic!("{e}\n{text}"));
        assert_eq!(second.scenario, first.scenario, "{}", f.display());
        assert_eq!(second.particles, first.particles, "{}", f.display());
        // Saving the reloaded one gives the same text: a fixed point.
        assert_eq!(to_ron_string(&second.scenario), text);
        // The resolved form is SI: no paper units are left in it.
        for unit in ["gf/cm^3", "kgf/cm^2", " cm\"", " deg\"", " mm\""] {
            assert!(!text.contains(unit), "{}: resolved text contains {unit}", f.display());
        }
    }
}

#[test]
fn example_one_is_the_lammps_peer_lattice() {
    let f = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/example1-179-circles.ron");
    let l = load_file(&f).unwrap();
    let s = &l.scenario;
    assert!((s.material.density.si() - 2690.0).abs() < 1e-9);
    assert!((s.material.youngs_modulus.si() - 750.0 * 98066.5).abs() < 1e-6);
    assert_eq!(s.time.dt.si(), 1e-4);
    // gen_data.py: column i at (i + 0.5) 0.2 m, row j at 0.2 + 0.2 j m,
    // filled row by row, 10 per row.
    for (k, p) in l.particles.iter().enumerate() {
        let (i, j) = (k % 10, k / 10);
        assert!((p.position.x - (i as f64 + 0.5) * 0.2).abs() < 1e-12, "{k}");
        assert!((p.position.y - (0.2 + 0.2 * j as f64)).abs() < 1e-12, "{k}");
        assert_eq!((p.shape.a, p.shape.b), (0.07, 0.07));
        assert!(p.velocity.linear.abs().max_element() <= 0.1);
    }
    assert_eq!(
        l.walls.iter().map(|w| w.name.as_str()).collect::<Vec<_>>(),
        ["bottom", "left", "right"]
    );
}

#[test]
fn the_complete_example_of_the_reference_loads() {
    let doc = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/scenario.md")).unwrap();
    let start = doc.find("```ron\n").expect("a ```ron block in docs/scenario.md") + "```ron\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let l = load_str(&doc[start..end], "docs/scenario.md").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(l.particles.len(), 179);
    // It writes every field: resolving it changes nothing but the units.
    let again = load_str(&to_ron_string(&l.scenario), "resolved").unwrap();
    assert_eq!(again.scenario, l.scenario);
}

/// Leaving a section out gives the same values as writing it with no
/// fields: every documented default, not a type's zero (a derived
/// `Default` once made an omitted `contact` section undamped).
#[test]
fn an_omitted_section_takes_the_documented_defaults() {
    let base = r#"(
    name: "defaults",
    material: (density: "2690 kg/m^3", youngs_modulus: "73.5 MPa", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.5),
    frame: (rectangle: (width: "0.6 m", height: "1 m")),
    fill: [Lattice(grain: Circle(radius: "5 cm"), spacing: Gap(x: "3 cm", y: "1 cm"), count: 3)],
    SECTION
)"#;
    let omitted = sabo_scenario::load_str(&base.replace("SECTION", ""), "omitted.ron").expect("loads");
    let empty = sabo_scenario::load_str(
        &base.replace("SECTION", "contact: (), time: (), end: (), output: (),"),
        "empty.ron",
    )
    .expect("loads");
    assert_eq!(omitted.scenario.contact, empty.scenario.contact);
    assert_eq!(omitted.scenario.contact.damping_ratio, 1.0);
    assert_eq!(
        omitted.scenario,
        sabo_scenario::Scenario {
            name: omitted.scenario.name.clone(),
            ..empty.scenario.clone()
        }
    );
}
