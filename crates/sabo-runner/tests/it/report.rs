//! The report end to end: a small deterministic run writes the tables,
//! figures, ParaView snapshots and `summary.json`; `sabo report DIR`
//! rebuilds the same files from the folder alone; the conservation checks
//! agree with a sum over the contact table made here; the summary matches
//! its snapshot; `sabo report --compare` draws several runs on one chart.

use crate::common;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use common::{os, sabo};

use sabo_runner::cli::RunArgs;

/// Twelve discs of Example 1's kind dropped into a 0.6 m frame, 3 s of
/// simulated time (3 x 10^4 steps, no rest criterion: it runs the whole
/// time), a snapshot every 0.75 s.
const SMALL: &str = r#"// Twelve discs in a 0.6 m frame, for the report tests.
(
    name: "small-box",
    seed: 1,
    material: (density: "2.69 gf/cm^3", youngs_modulus: "750 kgf/cm^2", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.577),
    frame: (rectangle: (width: "0.6 m", height: "2 m")),
    fill: [Lattice(grain: Circle(radius: "7 cm"), arrangement: Square, spacing: Pitch(x: "20 cm", y: "20 cm"), first_row: "20 cm", count: 12, velocity: Random(max: "0.1 m/s"))],
    end: (time_limit: "3 s", rest: None),
    output: (pressure_bin: "14 cm", vtk_interval: "0.75 s"),
)
"#;

/// A fresh folder for one test.
fn workdir(name: &str) -> PathBuf {
    common::workdir("report-e2e", name)
}

/// Runs SMALL in `dir` (the binary); returns the results folder.
fn run_small(dir: &Path) -> PathBuf {
    std::fs::write(dir.join("small.ron"), SMALL).unwrap();
    let out = sabo(&[os("run"), os("small.ron"), os("--threads"), os("1")], dir);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    dir.join("results/small-box")
}

/// Every file of the folder (not the snapshots), by name.
fn files(dir: &Path) -> BTreeMap<String, Vec<u8>> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.is_file())
        .map(|p| {
            (
                p.file_name().unwrap().to_string_lossy().into_owned(),
                std::fs::read(&p).unwrap(),
            )
        })
        .collect()
}

fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text.lines();
    let header = lines.next().unwrap().split(',').map(String::from).collect();
    let rows = lines.map(|l| l.split(',').map(String::from).collect()).collect();
    (header, rows)
}

fn col(header: &[String], name: &str) -> usize {
    header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

#[test]
fn a_run_writes_every_output_and_sabo_report_rebuilds_them_from_the_folder() {
    let dir = workdir("rebuild");
    let res = run_small(&dir);
    let before = files(&res);
    for f in [
        "scenario.resolved.ron",
        "particles.csv",
        "contacts.csv",
        "wall_contacts.csv",
        "wall_pressure.csv",
        "earth_pressure_coefficient.csv",
        "stress_profile.csv",
        "force_chains.svg",
        "force_chains.png",
        "wall_pressure.svg",
        "wall_pressure.png",
        "k_vs_omega.svg",
        "k_vs_omega.png",
        "particles.pvd",
        "contacts.pvd",
        "results.html",
        "summary.json",
    ] {
        assert!(before.contains_key(f), "{f} missing: {:?}", before.keys());
    }
    // Snapshots at 0, 0.75, 1.5, 2.25 and the end (3 s).
    let pvd = String::from_utf8(before["particles.pvd"].clone()).unwrap();
    let times: Vec<f64> = pvd
        .lines()
        .filter_map(|l| l.split("timestep=\"").nth(1))
        .map(|s| s.split('"').next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(times.len(), 5, "{pvd}");
    for (t, want) in times.iter().zip([0.0, 0.75, 1.5, 2.25, 3.0]) {
        assert!((t - want).abs() < 1.5e-4, "{times:?}");
    }
    for k in 0..5 {
        assert!(res.join(format!("vtk/particles_{k:06}.vtp")).is_file());
        assert!(res.join(format!("vtk/contacts_{k:06}.vtp")).is_file());
    }
    let summary: serde_json::Value = serde_json::from_slice(&before["summary.json"]).unwrap();
    let listed: Vec<&str> = summary["files"]
        .as_array()
        .unwrap()
        .iter()
        .map(|f| f.as_str().unwrap())
        .collect();
    assert_eq!(listed.first(), Some(&"scenario.resolved.ron"));
    assert_eq!(listed.last(), Some(&"summary.json"));
    assert!(
        listed.contains(&"particles.pvd") && listed.contains(&"force_chains.png"),
        "{listed:?}"
    );

    // `sabo report DIR` from the folder alone gives the same bytes.
    let out = sabo(&[os("report"), res.as_os_str()], &dir);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("fill height H"));
    let after = files(&res);
    assert_eq!(after.keys().collect::<Vec<_>>(), before.keys().collect::<Vec<_>>());
    for (name, bytes) in &before {
        assert!(after[name] == *bytes, "{name} differs after sabo report");
    }

    // A folder without a summary is not a complete run.
    let empty = dir.join("empty");
    std::fs::create_dir_all(&empty).unwrap();
    std::fs::write(empty.join("scenario.resolved.ron"), &before["scenario.resolved.ron"]).unwrap();
    let out = sabo(&[os("report"), empty.as_os_str()], &dir);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("summary.json"));

    // --compare: the run against itself, one chart and its numbers.
    let cmp = dir.join("cmp");
    let out = sabo(
        &[
            os("report"),
            os("--compare"),
            res.as_os_str(),
            res.as_os_str(),
            os("--out"),
            cmp.as_os_str(),
        ],
        &dir,
    );
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    for f in [
        "pressure_comparison.svg",
        "pressure_comparison.png",
        "pressure_comparison.csv",
    ] {
        assert!(cmp.join(f).is_file(), "{f}");
    }
    let svg = std::fs::read_to_string(cmp.join("pressure_comparison.svg")).unwrap();
    assert_eq!(svg.matches(r#"class="run""#).count(), 2);
}

#[test]
fn the_conservation_checks_agree_with_a_sum_over_the_contact_table() {
    let dir = workdir("conservation");
    let res = run_small(&dir);
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(res.join("summary.json")).unwrap()).unwrap();
    // The weight from particles.csv: sum of mass times g.
    let (h, rows) = table(&res.join("particles.csv"));
    let m = col(&h, "mass_kg");
    let weight: f64 = rows.iter().map(|r| r[m].parse::<f64>().unwrap() * 9.80665).sum();
    assert!((weight - s["weight_n"].as_f64().unwrap()).abs() <= 1e-12 * weight);
    // The wall forces from wall_contacts.csv, summed here.
    let (h, rows) = table(&res.join("wall_contacts.csv"));
    let (w, fx, fy) = (col(&h, "wall"), col(&h, "wall_fx_n"), col(&h, "wall_fy_n"));
    let mut per_wall: BTreeMap<String, (f64, f64, usize)> = BTreeMap::new();
    for r in &rows {
        let e = per_wall.entry(r[w].clone()).or_default();
        e.0 += r[fx].parse::<f64>().unwrap();
        e.1 += r[fy].parse::<f64>().unwrap();
        e.2 += 1;
    }
    let sum_x: f64 = per_wall.values().map(|v| v.0).sum();
    let sum_y: f64 = per_wall.values().map(|v| v.1).sum();
    let c = &s["conservation"];
    let tol = 1e-12 * weight;
    assert!((c["sum_wall_fx_n"].as_f64().unwrap() - sum_x).abs() <= tol);
    assert!((c["sum_wall_fy_n"].as_f64().unwrap() - sum_y).abs() <= tol);
    let hx = c["horizontal_wall_force_sum_over_weight"].as_f64().unwrap();
    let vy = c["vertical_wall_load_minus_weight_over_weight"].as_f64().unwrap();
    assert!((hx - sum_x / weight).abs() <= 1e-12);
    assert!((vy - (-sum_y - weight) / weight).abs() <= 1e-12);
    for wall in s["walls"].as_array().unwrap() {
        let name = wall["name"].as_str().unwrap();
        let (x, y, n) = per_wall.get(name).copied().unwrap_or_default();
        assert!((wall["force_x_n"].as_f64().unwrap() - x).abs() <= tol, "{name}");
        assert!((wall["force_y_n"].as_f64().unwrap() - y).abs() <= tol, "{name}");
        assert_eq!(wall["contacts"].as_u64().unwrap() as usize, n, "{name}");
    }
    // sigma_vmax is the bottom's load over its width (0.6 m) and thickness.
    let bottom = &s["walls"][0];
    assert_eq!(bottom["name"], "bottom");
    let sigma = -bottom["force_y_n"].as_f64().unwrap() / 0.6;
    assert!((s["fill"]["sigma_vmax_pa"].as_f64().unwrap() - sigma).abs() <= 1e-12 * sigma);
}

#[test]
fn summary_json_of_a_small_deterministic_run_matches_its_snapshot() {
    let dir = workdir("snapshot");
    let path = dir.join("small.ron");
    std::fs::write(&path, SMALL).unwrap();
    let out_dir = dir.join("out");
    let report = sabo_runner::run_command::run(&RunArgs {
        scenario: Some(path.clone()),
        out: Some(out_dir.clone()),
        threads: Some(1),
        no_progress: true,
        ..RunArgs::default()
    })
    .unwrap_or_else(|e| panic!("{e}"));
    // The engine's own wall loads agree with the totals from the table.
    let loaded = sabo_scenario::load_file(&path).unwrap();
    let mut sim = loaded.simulation(Some(1)).unwrap();
    sim.run();
    for (w, l) in report.summary.walls.iter().zip(sim.wall_loads()) {
        let tol = 1e-9 * report.summary.weight_n;
        assert!((w.force_x_n - l.force.x).abs() <= tol && (w.force_y_n - l.force.y).abs() <= tol);
        assert_eq!(w.contacts, l.contacts as usize);
    }
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out_dir.join("summary.json")).unwrap()).unwrap();
    // Wall-clock time is not deterministic; the file name is this machine's.
    let obj = json.as_object_mut().unwrap();
    for key in ["wall_time_s", "steps_per_second"] {
        assert!(obj.remove(key).is_some(), "{key}");
    }
    obj.insert("scenario_file".into(), "small.ron".into());
    insta::assert_json_snapshot!("small_box_summary", json);
}
