//! The `sabo` binary end to end: a small scenario runs to its end and
//! leaves a complete results folder; failures (divergence, I/O, usage) give
//! their exit codes and leave nothing that looks like a result.

use crate::common;

use std::path::{Path, PathBuf};

use common::{os, sabo};

/// Three discs dropped into a small box: a few hundred steps in the debug
/// profile.
const TINY: &str = r#"// Three discs in a 0.5 m box, for the end-to-end test.
(
    name: "tiny",
    material: (density: "2.69 gf/cm^3", youngs_modulus: "750 kgf/cm^2", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.577),
    frame: (rectangle: (width: "0.5 m", height: "0.5 m")),
    fill: [Lattice(grain: Circle(radius: "5 cm"), spacing: Gap(x: "3 cm", y: "1 cm"), count: 3)],
    end: (time_limit: "0.05 s"),
)
"#;

/// One disc whose kinetic energy overflows at the first step: the core
/// declares the run diverged.
const DIVERGES: &str = r#"(
    name: "diverges",
    material: (density: "2690 kg/m^3", youngs_modulus: "73.5 MPa", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.5),
    frame: (rectangle: (width: "0.5 m", height: "0.5 m")),
    fill: [Explicit(particles: [(position: ("0.25 m", "0.2 m"), a: "5 cm", b: "5 cm", velocity: ("1e200 m/s", "0 m/s"))])],
)
"#;

/// A fresh folder for one test.
fn workdir(name: &str) -> PathBuf {
    common::workdir("e2e", name)
}

#[test]
fn sabo_run_writes_a_complete_results_folder() {
    let dir = workdir("run");
    std::fs::write(dir.join("tiny.ron"), TINY).unwrap();
    let out = sabo(&[os("run"), os("tiny.ron")], &dir);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}\n{stdout}",
        String::from_utf8_lossy(&out.stderr)
    );
    // The default folder is results/<name>/ under the working directory.
    let res = dir.join("results/tiny");
    for f in [
        "scenario.resolved.ron",
        "summary.json",
        "particles.csv",
        "wall_contacts.csv",
        "contacts.csv",
    ] {
        assert!(res.join(f).is_file(), "{f} missing");
    }
    // No temporary files are left behind.
    for e in std::fs::read_dir(&res).unwrap() {
        let n = e.unwrap().file_name();
        assert!(!n.to_string_lossy().starts_with('.'), "{n:?}");
    }
    assert!(stdout.contains("results/tiny"), "{stdout}");

    // The resolved scenario loads to the same resolved scenario.
    let original = sabo_scenario::load_str(TINY, "tiny.ron").unwrap();
    let resolved = sabo_scenario::load_file(&res.join("scenario.resolved.ron")).unwrap();
    assert_eq!(resolved.scenario, original.scenario);
    assert_eq!(resolved.particles, original.particles);

    // The summary says what ran and how it ended.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(res.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["scenario"], "tiny");
    assert_eq!(s["particles"], 3);
    // 0.05 s is too short to come to rest: the limit ends the run, and the
    // summary says so.
    assert_eq!(s["end_reason"], "time_limit");
    assert_eq!(s["steps"], 500);
    assert!((s["simulated_time_s"].as_f64().unwrap() - 0.05).abs() < 1e-9);
    let weight = s["weight_n"].as_f64().unwrap();
    let expected = 3.0 * 2690.0 * std::f64::consts::PI * 0.05f64.powi(2) * 9.80665;
    assert!((weight - expected).abs() < 1e-9 * expected, "{weight} vs {expected}");
    let walls: Vec<&str> = s["walls"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w["name"].as_str().unwrap())
        .collect();
    assert_eq!(walls, ["bottom", "left", "right"]);
    for key in [
        "horizontal_wall_force_sum_over_weight",
        "vertical_wall_load_minus_weight_over_weight",
    ] {
        assert!(s["conservation"][key].is_number(), "{key}");
    }
    assert!(
        s["diagnostics"]["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .any(|w| w.as_str().unwrap().contains("time limit"))
    );
    assert!(s["wall_time_s"].as_f64().unwrap() > 0.0);

    // particles.csv: a header with units, one row per particle.
    let csv = std::fs::read_to_string(res.join("particles.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "index,x_m,y_m,angle_rad,a_m,b_m,vx_m_per_s,vy_m_per_s,omega_rad_per_s,fx_n,fy_n,moment_n_m,mass_kg"
    );
    let rows: Vec<&str> = lines.collect();
    assert_eq!(rows.len(), 3);
    for (k, r) in rows.iter().enumerate() {
        let cols: Vec<f64> = r.split(',').map(|c| c.parse().unwrap()).collect();
        assert_eq!(cols.len(), 13);
        assert_eq!(cols[0], k as f64);
        assert!(cols[1] > 0.0 && cols[1] < 0.5 && cols[2] > 0.0 && cols[2] < 0.5, "{r}");
    }

    // Running the resolved file again into --out reproduces the particles
    // bit for bit (a seeded, deterministic run).
    let again = dir.join("again");
    let out = sabo(
        &[
            os("run"),
            res.join("scenario.resolved.ron").as_os_str(),
            os("--out"),
            again.as_os_str(),
        ],
        &dir,
    );
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read_to_string(again.join("particles.csv")).unwrap(), csv);

    // wall_history.csv: a row every 0.01 s (the default interval) and the
    // one at the end, 0.05 s, whose wall totals are the summary's.
    let h = common::assert_history_ends_at_the_summary(&res);
    let steps: Vec<u64> = h.rows.iter().map(|r| r.step).collect();
    assert_eq!(steps, [100, 200, 300, 400, 500]);
    assert!(h.rows.iter().all(|r| r.stage == 1 && r.kinetic_energy_j > 0.0));
    assert!(res.join("convergence.svg").is_file() && res.join("convergence.png").is_file());
    // `sabo report` rebuilds the figure and the summary from the CSV: the
    // same bytes.
    let before = std::fs::read(res.join("convergence.svg")).unwrap();
    let history = std::fs::read(res.join("wall_history.csv")).unwrap();
    let out = sabo(&[os("report"), res.as_os_str()], &dir);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(std::fs::read(res.join("convergence.svg")).unwrap(), before);
    assert_eq!(std::fs::read(res.join("wall_history.csv")).unwrap(), history);
    common::assert_history_ends_at_the_summary(&res);
}

#[test]
fn a_diverged_run_exits_1_and_leaves_a_failed_summary_and_no_results() {
    let dir = workdir("diverge");
    std::fs::write(dir.join("div.ron"), DIVERGES).unwrap();
    let res = dir.join("out");
    std::fs::create_dir_all(&res).unwrap();
    // The files of an earlier run go; other files stay.
    std::fs::write(res.join("summary.json"), "{\"stale\": true}").unwrap();
    std::fs::write(res.join("particles.csv"), "stale").unwrap();
    std::fs::write(res.join("notes.txt"), "mine").unwrap();
    let out = sabo(&[os("run"), os("div.ron"), os("--out"), res.as_os_str()], &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("diverged"), "{stderr}");
    // The summary says the run failed, and why.
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(res.join("summary.json")).unwrap()).unwrap();
    assert_eq!(s["status"], "failed");
    assert_eq!(s["guard"]["kind"], "non_finite");
    assert!(!res.join("particles.csv").exists());
    assert!(res.join("failure.json").is_file());
    assert!(res.join("scenario.resolved.ron").is_file());
    assert_eq!(std::fs::read_to_string(res.join("notes.txt")).unwrap(), "mine");
}

#[test]
fn io_failures_exit_1_with_a_message() {
    let dir = workdir("io");
    // A missing scenario file.
    let out = sabo(&[os("run"), os("no-such-file.ron")], &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("no-such-file.ron") && stderr.contains("cannot read"),
        "{stderr}"
    );
    let out = sabo(&[os("check"), os("no-such-file.ron")], &dir);
    assert_eq!(out.status.code(), Some(1));
    // A results folder that cannot be made: its parent is a file.
    std::fs::write(dir.join("tiny.ron"), TINY).unwrap();
    std::fs::write(dir.join("blocker"), "a file").unwrap();
    let out = sabo(&[os("run"), os("tiny.ron"), os("--out"), os("blocker/sub")], &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("cannot prepare the results folder blocker/sub"),
        "{stderr}"
    );
}

#[test]
fn usage_errors_exit_2_and_help_exits_0() {
    let dir = workdir("usage");
    for args in [
        &["frobnicate"][..],
        &["run", "--threads", "0"],
        &["check"],
        &["run", "--no-such-flag"],
    ] {
        let a: Vec<&std::ffi::OsStr> = args.iter().map(|s| os(s)).collect();
        let out = sabo(&a, &dir);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    for args in [&["--help"][..], &["run", "--help"], &["--version"]] {
        let a: Vec<&std::ffi::OsStr> = args.iter().map(|s| os(s)).collect();
        let out = sabo(&a, &dir);
        assert_eq!(out.status.code(), Some(0), "{args:?}");
        assert!(!out.stdout.is_empty());
    }
}

#[test]
fn sabo_check_accepts_every_scenario_in_the_folder() {
    let scenarios = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut files: Vec<PathBuf> = std::fs::read_dir(&scenarios)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "ron"))
        .collect();
    files.sort();
    let mut args = vec![os("check")];
    args.extend(files.iter().map(|f| f.as_os_str()));
    let out = sabo(&args, &scenarios);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(
        stdout.lines().filter(|l| l.contains(": ok: ")).count(),
        files.len(),
        "{stdout}"
    );
}

#[test]
fn the_built_in_example_is_the_scenarios_file() {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/example1-179-circles.ron");
    assert_eq!(
        sabo_runner::run_command::EXAMPLE1,
        std::fs::read_to_string(file).unwrap()
    );
    let l = sabo_runner::run_command::load(None, &Default::default()).unwrap();
    assert_eq!(l.scenario.name, "example1-179-circles");
    assert_eq!(l.particles.len(), 179);
}

/// `sabo repose` builds its heap from the scenario's grains and material
/// in the verification's collapse scene: from the verification's own discs
/// (the Janssen box's: the same material, grains, time step and contact
/// law) with the collapse scene's seed, it is that scene field for field,
/// so it runs the same steps to the same bits and measures the same angle
/// as `cargo xtask verify` (13.6 deg, docs/verification.md), without this
/// test running the minute-long heap. Ellipses of another size scale every
/// length by the ratio of the mean diameters.
#[test]
fn sabo_repose_builds_the_verification_heap_from_its_discs() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let verify = |f: &str| {
        sabo_scenario::parse_str(&std::fs::read_to_string(root.join(f)).unwrap(), f)
            .unwrap()
            .0
    };
    let mut janssen = verify("verify/janssen-tall-box.ron");
    let scene = verify("verify/repose-collapse.ron");
    janssen.seed = scene.seed;
    let (heap, scale) = sabo_runner::repose::heap_scenario(&janssen).unwrap();
    assert_eq!(scale, 1.0);
    assert_eq!(
        sabo_scenario::schema::Scenario {
            name: scene.name.clone(),
            description: scene.description.clone(),
            ..heap
        },
        scene
    );
    // Example 2's ellipses: equal-area radius 7 cm, 3.5 times the discs'
    // mean 2 cm, so the box is 3.5 x 0.8 m wide.
    let ex2 = verify("example2-pattern-a.ron");
    let (heap, scale) = sabo_runner::repose::heap_scenario(&ex2).unwrap();
    assert!((scale - 3.5).abs() < 1e-12, "{scale}");
    let width = heap.frame.rectangle.unwrap().width.si();
    assert!((width - 2.8).abs() < 1e-12, "{width}");
    assert_eq!(heap.material, ex2.material);
    assert_eq!(heap.contact, ex2.contact);
}

/// `sabo repose` refuses a scenario whose first packing lists its
/// particles one by one (no grain to draw a heap from): exit 2, naming the
/// file and the packing.
#[test]
fn sabo_repose_refuses_an_explicit_packing() {
    let dir = workdir("repose-explicit");
    std::fs::write(dir.join("div.ron"), DIVERGES).unwrap();
    let out = sabo(&[os("repose"), os("div.ron")], &dir);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("div.ron") && stderr.contains("fill[0]") && stderr.contains("Explicit"),
        "{stderr}"
    );
}
