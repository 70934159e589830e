//! The files of a report, read back: tables round-trip the record bit for
//! bit, the SVG figures parse as XML with one ellipse per particle, the
//! PNGs decode at the expected size, the VTK files parse with the expected
//! counts, and `summary.json` of the hand-built packing matches its
//! snapshot.

use crate::common;

use std::path::PathBuf;

use sabo_report::figures::{self, PNG_SCALE};
use sabo_report::results_dir::{self as names, ResultsDir};
use sabo_report::vtk::{self, VtkSeries};
use sabo_report::{DiagnosticsSummary, EndReason, ReportOptions, RunInfo, RunMeta, RunStatus, analyse, tables};

fn workdir(name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("report").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

fn meta() -> RunMeta {
    RunMeta {
        info: RunInfo {
            status: RunStatus::Finished,
            sabo_version: "test".into(),
            scenario: "hand-packing".into(),
            scenario_file: "hand-packing.ron".into(),
            particles: 6,
            end_reason: EndReason::Rest,
            simulated_time_s: 1.5,
            steps: 15000,
            wall_time_s: 0.25,
            steps_per_second: 60000.0,
            dt_s: 1e-4,
            critical_time_step_s: 1e-3,
        },
        loads: Vec::new(),
        stages: Vec::new(),
        moved_walls: Vec::new(),
        removed_walls: Vec::new(),
        diagnostics: DiagnosticsSummary {
            kinetic_energy_j: 0.0,
            rest_reference_energy_j: 24.0,
            unbalanced_force_over_weight: 0.0,
            particle_contacts: 7,
            wall_contacts: 8,
            slipping_contacts: 0,
            max_overlap_final_m: 1e-4,
            max_overlap_run_m: 2e-4,
            max_overlap_run_over_min_b: 2e-3,
            clamps_long_chord: 1,
            clamps_short_chord: 2,
            abnormal_contacts: 0,
            warnings: vec![],
        },
    }
}

#[test]
fn the_state_tables_round_trip_bit_for_bit() {
    let r = common::packing();
    let a = analyse(&r);
    let p = tables::particles_csv(&r.state);
    let c = tables::contacts_csv(&r.state);
    let w = tables::wall_contacts_csv(&r.state, &r.walls, &a);
    let back = tables::read_state((&p, "p"), (&c, "c"), (&w, "w"), &r.walls, r.state.time_s).unwrap();
    assert_eq!(back, r.state);
    // wall_contacts.csv carries height, depth and omega; the K table has a
    // row per side-wall contact.
    let header = w.lines().next().unwrap();
    assert!(header.ends_with("height_m,depth_m,particle_omega_deg"), "{header}");
    let k = tables::earth_pressure_coefficient_csv(&a);
    assert_eq!(k.lines().count(), 1 + 6);
    let header: Vec<&str> = k.lines().next().unwrap().split(',').collect();
    let row: Vec<&str> = k.lines().nth(1).unwrap().split(',').collect();
    let cell = |name: &str| {
        let i = header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("no {name}"));
        row[i].parse::<f64>().unwrap()
    };
    assert_eq!(row[0], "left");
    assert_eq!(row[1], "0");
    // The lowest left contact: h = 0.1 m, z = 0.5 m of H = 0.6 m, sigma_h =
    // 300 Pa, sigma_vmax = 600 Pa (tests/hand_checked.rs).
    for (name, value) in [
        ("sigma_v_height_pa", 100.0),
        ("k_height", 3.0),
        ("sigma_v_depth_pa", 500.0),
        ("k_depth", 0.6),
        ("sigma_v_measured_pa", 500.0),
        ("k_measured", 0.6),
    ] {
        assert!((cell(name) - value).abs() < 1e-12 * value, "{name}: {row:?}");
    }
    // A wall the scenario does not have is an error, not a silent skip.
    let bad = w.replace("\nleft,", "\nnowhere,");
    assert!(tables::read_state((&p, "p"), (&c, "c"), (&bad, "w"), &r.walls, 0.0).is_err());
}

fn svg_doc(text: &str) -> roxmltree::Document<'_> {
    roxmltree::Document::parse(text).unwrap_or_else(|e| panic!("the SVG does not parse: {e}"))
}

fn svg_size(doc: &roxmltree::Document<'_>) -> (u32, u32) {
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "svg");
    let w: f64 = root.attribute("width").unwrap().parse().unwrap();
    let h: f64 = root.attribute("height").unwrap().parse().unwrap();
    (w as u32, h as u32)
}

/// The PNG holds exactly the pixels resvg draws over white: the RGB
/// encoding drops only an alpha channel that is 255 everywhere, and the
/// fast compression is lossless.
#[test]
fn the_png_holds_the_rendered_pixels_exactly() {
    use resvg::{tiny_skia, usvg};
    let r = common::packing();
    let svg = figures::force_chains(&r, &analyse(&r));
    let tree = usvg::Tree::from_str(&svg, &usvg::Options::default()).unwrap();
    let size = tree.size().to_int_size().scale_by(PNG_SCALE).unwrap();
    let mut expected = tiny_skia::Pixmap::new(size.width(), size.height()).unwrap();
    expected.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(PNG_SCALE, PNG_SCALE),
        &mut expected.as_mut(),
    );
    let png = figures::to_png(&svg, PNG_SCALE).unwrap();
    let decoded = tiny_skia::Pixmap::decode_png(&png).expect("the PNG decodes");
    assert_eq!((decoded.width(), decoded.height()), (size.width(), size.height()));
    let differing = decoded
        .pixels()
        .iter()
        .zip(expected.pixels())
        .filter(|(a, b)| a != b)
        .count();
    assert_eq!(differing, 0, "pixels differ from resvg's render");
    // The same SVG gives the same bytes.
    assert_eq!(png, figures::to_png(&svg, PNG_SCALE).unwrap());
}

#[test]
fn figures_parse_as_xml_and_the_pngs_decode_at_their_size() {
    let r = common::packing();
    let a = analyse(&r);
    let chains = figures::force_chains(&r, &a);
    let doc = svg_doc(&chains);
    let ellipses = doc
        .descendants()
        .filter(|n| n.has_tag_name("ellipse") && n.attribute("class") == Some("particle"))
        .count();
    assert_eq!(ellipses, r.state.particles.len(), "one shape per particle");
    let lines = doc
        .descendants()
        .filter(|n| n.has_tag_name("line") && n.attribute("class") == Some("contact"))
        .count();
    assert_eq!(lines, r.state.contacts.len(), "one segment per loaded contact");
    // The title names the scenario.
    assert!(
        doc.descendants()
            .any(|n| n.has_tag_name("title") && n.text().unwrap_or("").contains("hand-packing"))
    );
    for svg in [
        chains.clone(),
        figures::wall_pressure(&r, &a),
        figures::k_vs_omega(&r, &a),
        figures::compare(&[("one".into(), a.clone()), ("two".into(), a.clone())]),
    ] {
        let doc = svg_doc(&svg);
        let (w, h) = svg_size(&doc);
        let png = figures::to_png(&svg, PNG_SCALE).unwrap();
        let pixmap = resvg::tiny_skia::Pixmap::decode_png(&png).expect("the PNG decodes");
        assert_eq!(
            (pixmap.width(), pixmap.height()),
            ((w as f32 * PNG_SCALE) as u32, (h as f32 * PNG_SCALE) as u32)
        );
        // Not blank: text and lines are drawn in dark ink.
        let dark = pixmap
            .pixels()
            .iter()
            .filter(|p| p.red() < 100 && p.alpha() == 255)
            .count();
        assert!(dark > 1000, "{dark} dark pixels");
    }
    // The pressure chart has a step line per side wall and text only as
    // outlines (no font needed to show it).
    let pressure = figures::wall_pressure(&r, &a);
    let doc = svg_doc(&pressure);
    assert!(doc.descendants().all(|n| !n.has_tag_name("text")));
    assert!(doc.descendants().filter(|n| n.has_tag_name("polyline")).count() >= 3);
}

fn data_values(doc: &roxmltree::Document<'_>, name: &str) -> (usize, usize) {
    let node = doc
        .descendants()
        .find(|n| n.has_tag_name("DataArray") && n.attribute("Name") == Some(name))
        .unwrap_or_else(|| panic!("no DataArray {name}"));
    let comps: usize = node.attribute("NumberOfComponents").map_or(1, |c| c.parse().unwrap());
    let values = node.text().unwrap_or("").split_whitespace().count();
    for v in node.text().unwrap_or("").split_whitespace() {
        let _: f64 = v.parse().unwrap_or_else(|_| panic!("{name}: `{v}` is not a number"));
    }
    (values, comps)
}

fn piece_counts(doc: &roxmltree::Document<'_>) -> (usize, usize, usize) {
    let piece = doc.descendants().find(|n| n.has_tag_name("Piece")).unwrap();
    let n = |a: &str| piece.attribute(a).unwrap().parse().unwrap();
    (n("NumberOfPoints"), n("NumberOfVerts"), n("NumberOfLines"))
}

#[test]
fn vtk_snapshots_and_the_time_index_parse_with_the_expected_counts() {
    let d = workdir("vtk");
    let dir = ResultsDir::prepare(&d).unwrap();
    let r = common::packing();
    let mut series = VtkSeries::new(0.5);
    let mut state = r.state.clone();
    for t in [0.0, 0.2, 0.5, 0.7, 1.0, 1.0] {
        state.time_s = t;
        if series.due(t) {
            series.write(&dir, &state, &r.walls).unwrap();
        }
    }
    // Due at 0, 0.5 and 1.0; the repeated 1.0 is not written twice.
    state.time_s = 1.0;
    series.write(&dir, &state, &r.walls).unwrap();
    assert_eq!(series.len(), 3);
    let pvd_text = std::fs::read_to_string(d.join(names::PARTICLES_PVD)).unwrap();
    let pvd = roxmltree::Document::parse(&pvd_text).unwrap();
    let sets: Vec<_> = pvd.descendants().filter(|n| n.has_tag_name("DataSet")).collect();
    assert_eq!(sets.len(), 3);
    let times: Vec<f64> = sets
        .iter()
        .map(|s| s.attribute("timestep").unwrap().parse().unwrap())
        .collect();
    assert_eq!(times, [0.0, 0.5, 1.0]);
    let n = r.state.particles.len();
    let lines = r.state.contacts.len() + r.state.wall_contacts.len();
    for s in &sets {
        let file = d.join(s.attribute("file").unwrap());
        let text = std::fs::read_to_string(&file).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert_eq!(doc.root_element().attribute("type"), Some("PolyData"));
        assert_eq!(piece_counts(&doc), (n, n, 0));
        assert_eq!(data_values(&doc, "Points"), (3 * n, 3));
        for (name, comps) in [
            ("a", 1),
            ("b", 1),
            ("angle", 1),
            ("velocity", 3),
            ("force", 3),
            ("major_axis", 3),
        ] {
            assert_eq!(data_values(&doc, name), (comps * n, comps), "{name}");
        }
        let contacts = file.to_string_lossy().replace("particles_", "contacts_");
        let text = std::fs::read_to_string(contacts).unwrap();
        let doc = roxmltree::Document::parse(&text).unwrap();
        assert_eq!(piece_counts(&doc), (2 * lines, 0, lines));
        assert_eq!(data_values(&doc, "normal_force"), (lines, 1));
        assert_eq!(data_values(&doc, "force"), (3 * lines, 3));
        assert_eq!(data_values(&doc, "connectivity"), (2 * lines, 1));
    }
    let frame_text = std::fs::read_to_string(d.join("vtk/frame.vtp")).unwrap();
    let frame = roxmltree::Document::parse(&frame_text).unwrap();
    assert_eq!(piece_counts(&frame), (6, 0, 3));
    // A new run in the folder clears the snapshots.
    ResultsDir::prepare(&d).unwrap();
    assert!(!d.join(names::PARTICLES_PVD).exists());
    assert!(!d.join("vtk/particles_000000.vtp").exists());
    assert!(vtk::pvd(&[]).contains("<Collection>"));
}

#[test]
fn the_report_of_the_hand_packing_matches_its_snapshot() {
    let d = workdir("report");
    let dir = ResultsDir::prepare(&d).unwrap();
    let r = common::packing();
    let s = sabo_report::write_report(&dir, &r, &meta(), &ReportOptions::default(), &[]).unwrap();
    for f in &s.files {
        assert!(d.join(f).is_file(), "{f}");
    }
    assert_eq!(s.files.last().map(String::as_str), Some(names::SUMMARY));
    let text = std::fs::read_to_string(d.join(names::SUMMARY)).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    // The run's own facts read back as they were written.
    assert_eq!(sabo_report::read_meta(&dir).unwrap(), meta());
    insta::assert_json_snapshot!("hand_packing_summary", json);
}
