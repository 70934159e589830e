//! Robustness and first use (issue 19, items 5 and 6): the console's words
//! for one particle and for `rest: None`; a folder in use refused (exit 2),
//! its lock released on exit and on Ctrl-C, a stale one taken over; a
//! panicking variant failing alone; an interrupted sweep saying so; `sabo
//! check SWEEP`; a bad figure column refused before any variant runs; a
//! file that is not UTF-8 being bad input.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use sabo_runner::lock::{FolderLock, LOCK_FILE};
use sabo_runner::{LoadContext, LoadPlugin, LoadRegistry};

use crate::common::sweep::{BASE, json};
use crate::common::{os, sabo, workdir};

/// One disc falling onto the floor of a box for 0.3 s, no rest criterion.
const ONE: &str = r#"(
    name: "one-disc",
    material: (density: "2.69 gf/cm^3", youngs_modulus: "750 kgf/cm^2", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.577),
    frame: (rectangle: (width: "0.6 m", height: "1 m")),
    fill: [Explicit(particles: [(position: ("0.3 m", "0.2 m"), a: "7 cm", b: "7 cm")])],
    end: (time_limit: "0.3 s", rest: None),
)
"#;

/// A run long enough to be caught running (2 minutes of simulated time of
/// a tiny world; stopped by the tests long before).
fn long() -> String {
    ONE.replace("one-disc", "long-disc").replace("0.3 s", "120 s")
}

fn text(o: &std::process::Output) -> String {
    format!(
        "{}\n{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    )
}

#[test]
fn one_particle_without_a_rest_criterion_reads_right() {
    let dir = workdir("robust", "one-particle");
    std::fs::write(dir.join("one.ron"), ONE).unwrap();
    let out = sabo(
        &[os("run"), os("one.ron"), os("--out"), os("out"), os("--no-progress")],
        &dir,
    );
    let t = text(&out);
    assert_eq!(out.status.code(), Some(0), "{t}");
    assert!(t.contains("  1 particle, weight"), "{t}");
    assert!(!t.contains("1 particles"), "{t}");
    // No earth-pressure analysis of one particle, and it says why.
    assert!(
        t.contains("no earth-pressure analysis: one particle is not a fill"),
        "{t}"
    );
    assert!(!t.contains("fill height H =") && !t.contains("K mean/median"), "{t}");
    // `rest: None`: the time limit is the end asked for, not a warning.
    assert!(t.contains("at its time limit (no rest criterion"), "{t}");
    assert!(!t.contains("TIME LIMIT") && !t.contains("may still be moving"), "{t}");
    let s = json(&dir.join("out/summary.json"));
    assert!(!s.to_string().contains("may still be moving"), "{s}");
    // The lock is gone with the run.
    assert!(!dir.join("out").join(LOCK_FILE).exists());
}

/// Waits (up to a minute) until `file` exists, the child still running.
fn wait_for(child: &mut Child, file: &Path) {
    let t0 = Instant::now();
    while !file.exists() {
        assert!(child.try_wait().unwrap().is_none(), "the run ended early");
        assert!(t0.elapsed() < Duration::from_secs(60), "no {}", file.display());
        std::thread::sleep(Duration::from_millis(10));
    }
    // Past the world's build, into the stepping, where the Ctrl-C handler
    // is in place.
    std::thread::sleep(Duration::from_millis(500));
}

fn spawn(args: &[&str], cwd: &Path, stdout: Stdio) -> Child {
    Command::new(env!("CARGO_BIN_EXE_sabo"))
        .args(args)
        .current_dir(cwd)
        .env_remove("RUST_LOG")
        .stdout(stdout)
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

fn interrupt(child: &Child) {
    let signal = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(signal.success());
}

#[test]
fn a_second_run_into_a_folder_in_use_is_refused_and_ctrl_c_releases_the_lock() {
    let dir = workdir("robust", "in-use");
    std::fs::write(dir.join("long.ron"), long()).unwrap();
    std::fs::write(dir.join("one.ron"), ONE).unwrap();
    let out = dir.join("out");
    let mut first = spawn(
        &["run", "long.ron", "--out", "out", "--no-progress"],
        &dir,
        Stdio::null(),
    );
    wait_for(&mut first, &out.join("scenario.resolved.ron"));
    let lock = std::fs::read_to_string(out.join(LOCK_FILE)).unwrap();
    assert!(lock.contains(&format!("pid {}", first.id())), "{lock}");
    // The second run, another scenario into the same folder: refused
    // before it touches a file, exit code 2, naming the holder.
    let second = sabo(
        &[os("run"), os("one.ron"), os("--out"), os("out"), os("--no-progress")],
        &dir,
    );
    let t = text(&second);
    assert_eq!(second.status.code(), Some(2), "{t}");
    assert!(
        t.contains("in use by another sabo run") && t.contains(&format!("process {}", first.id())),
        "{t}"
    );
    assert!(t.contains(".sabo.lock"), "{t}");
    let resolved = std::fs::read_to_string(out.join("scenario.resolved.ron")).unwrap();
    assert!(
        resolved.contains("long-disc"),
        "the second run wrote into the first one's folder"
    );
    // `sabo resume` of the folder while it runs: refused alike.
    let resume = sabo(&[os("resume"), os("out"), os("--no-progress")], &dir);
    assert_eq!(resume.status.code(), Some(2), "{}", text(&resume));
    // Ctrl-C: the run stops cleanly and its lock goes with it.
    interrupt(&first);
    assert_eq!(first.wait().unwrap().code(), Some(130));
    assert!(!out.join(LOCK_FILE).exists(), "the lock outlived Ctrl-C");
    let again = sabo(
        &[os("run"), os("one.ron"), os("--out"), os("out"), os("--no-progress")],
        &dir,
    );
    assert_eq!(again.status.code(), Some(0), "{}", text(&again));
}

#[test]
fn a_stale_lock_is_taken_over_and_a_live_one_held_in_process_refuses() {
    let dir = workdir("robust", "stale");
    std::fs::write(dir.join("one.ron"), ONE).unwrap();
    let out = dir.join("out");
    std::fs::create_dir_all(&out).unwrap();
    // A killed run's lock: a process id no process has (above any
    // pid_max), this host.
    let host = std::fs::read_to_string("/proc/sys/kernel/hostname").unwrap_or_default();
    std::fs::write(
        out.join(LOCK_FILE),
        format!("pid 999999999\nhost {}\nstarted 0\n", host.trim()),
    )
    .unwrap();
    let run = sabo(
        &[os("run"), os("one.ron"), os("--out"), os("out"), os("--no-progress")],
        &dir,
    );
    assert_eq!(run.status.code(), Some(0), "{}", text(&run));
    assert!(!out.join(LOCK_FILE).exists());
    // A lock held by a live process (this one): refused, from the library
    // too, with the exit code of bad input.
    let held = FolderLock::acquire(&out).unwrap();
    let args = sabo_runner::cli::RunArgs {
        scenario: Some(dir.join("one.ron")),
        out: Some(out.clone()),
        no_progress: true,
        ..Default::default()
    };
    let refused = sabo_runner::run_command::run(&args).unwrap_err();
    assert_eq!(refused.code(), 2, "{refused}");
    drop(held);
    assert!(sabo_runner::run_command::run(&args).is_ok());
}

/// A program's own load that panics when it is switched on in a fill of
/// friction above 0.5: one variant of the sweep below.
struct Boom;

impl sabo_core::SaboPlugin for Boom {
    fn build(&self, _: &mut sabo_core::Simulation) {}
}

impl LoadPlugin for Boom {
    type Params = ();

    fn kind(&self) -> &'static str {
        "boom"
    }

    fn switch_on(&self, _: &(), ctx: &LoadContext, _: &mut sabo_core::Simulation) -> Result<(), String> {
        assert!(
            ctx.scenario.material.friction <= 0.5,
            "boom: friction {}",
            ctx.scenario.material.friction
        );
        Ok(())
    }
}

const FRICTION_SWEEP: &str = r#"(
    name: "boom",
    base: "base.ron",
    axes: [(name: "friction", path: "material.friction", values: [0.3, 0.6, 0.4])],
)
"#;

#[test]
fn a_panic_in_one_variant_fails_that_variant_alone_with_its_message() {
    let dir = workdir("robust", "panic");
    let base = BASE.replace(
        "output: (pressure_bin: \"14 cm\"),",
        "output: (pressure_bin: \"14 cm\"),\n    loads: [Custom(name: \"boom\", params: ())],",
    );
    assert!(base.contains("boom"));
    std::fs::write(dir.join("base.ron"), base).unwrap();
    std::fs::write(dir.join("sweep.ron"), FRICTION_SWEEP).unwrap();
    let mut registry = LoadRegistry::new();
    registry.register(Boom);
    let args = sabo_runner::cli::SweepArgs {
        sweep: dir.join("sweep.ron"),
        out: Some(dir.join("out")),
        jobs: Some(2),
        no_progress: true,
    };
    let code = sabo_runner::sweep::sweep_local(&args, &registry).unwrap();
    assert_eq!(code, 1, "a failed variant makes the sweep fail at the end");
    let report = json(&dir.join("out/sweep_report.json"));
    let outcomes = report["outcomes"].as_array().unwrap();
    assert_eq!(outcomes[0]["outcome"], "finished", "{report}");
    assert_eq!(outcomes[2]["outcome"], "finished", "{report}");
    let failed = outcomes[1]["outcome"]["failed"].as_str().unwrap();
    assert!(
        failed.contains("panicked") && failed.contains("boom: friction 0.6"),
        "{failed}"
    );
    assert_eq!(report["failed"], 1);
    // The panicking run's folder lock was released as the panic unwound.
    assert!(!dir.join("out/v001").join(LOCK_FILE).exists());
    assert!(!dir.join("out").join(LOCK_FILE).exists());
}

/// Three variants of two minutes each, one at a time.
const LONG_SWEEP: &str = r#"(
    name: "long",
    base: "base.ron",
    axes: [(name: "friction", path: "material.friction", values: [0.3, 0.4, 0.5])],
)
"#;

#[test]
fn an_interrupted_sweep_says_so() {
    let dir = workdir("robust", "interrupted-sweep");
    std::fs::write(dir.join("base.ron"), BASE.replace("\"1 s\"", "\"120 s\"")).unwrap();
    std::fs::write(dir.join("sweep.ron"), LONG_SWEEP).unwrap();
    let mut child = spawn(
        &["sweep", "sweep.ron", "--out", "out", "--jobs", "1", "--no-progress"],
        &dir,
        Stdio::piped(),
    );
    wait_for(&mut child, &dir.join("out/v000/scenario.resolved.ron"));
    interrupt(&child);
    let out = child.wait_with_output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(130), "{stdout}");
    assert!(stdout.contains("long (INTERRUPTED): 3 variants"), "{stdout}");
    assert!(
        stdout.contains("3 interrupted") && stdout.contains("the same command runs them"),
        "{stdout}"
    );
    let report = json(&dir.join("out/sweep_report.json"));
    assert_eq!(report["interrupted"], 3, "{report}");
    assert!(!dir.join("out").join(LOCK_FILE).exists());
}

const CHECKED_SWEEP: &str = r#"(
    name: "checked",
    base: "base.ron",
    axes: [
        (name: "friction", path: "material.friction", values: [0.3, 0.6]),
    ],
    figures: [(y: "k_depth_mean_side", x: "friction")],
)
"#;

/// `sabo check FILE` in `dir`: exit code and output.
fn check(dir: &Path, file: &str) -> (Option<i32>, String) {
    let o = sabo(&[os("check"), os(file)], dir);
    (o.status.code(), text(&o))
}

#[test]
fn check_validates_sweep_files_before_anything_runs() {
    let dir = workdir("robust", "check-sweep");
    std::fs::write(dir.join("base.ron"), BASE).unwrap();
    let put = |name: &str, s: &str| std::fs::write(dir.join(name), s).unwrap();
    put("good.ron", CHECKED_SWEEP);
    let (code, t) = check(&dir, "good.ron");
    assert_eq!(code, Some(0), "{t}");
    assert!(
        t.contains("good.ron: ok: sweep `checked`, 2 variants of the base base.ron, 1 figure"),
        "{t}"
    );
    // A figure of a column no variant has: the file, line and column of
    // the field, and the columns there are.
    put(
        "figure.ron",
        &CHECKED_SWEEP.replace("y: \"k_depth_mean_side\"", "y: \"k_depth_mean_sides\""),
    );
    let (code, t) = check(&dir, "figure.ron");
    assert_eq!(code, Some(2), "{t}");
    assert!(
        t.contains("figure.ron:7:16: figures[0].y: no result `k_depth_mean_sides`") && t.contains("k_depth_mean_side"),
        "{t}"
    );
    // An axis of a field path that cannot be one.
    put(
        "path.ron",
        &CHECKED_SWEEP.replace("material.friction", "material..friction"),
    );
    let (code, t) = check(&dir, "path.ron");
    assert_eq!(code, Some(2), "{t}");
    assert!(
        t.contains("path.ron:5:") && t.contains("axes[0]") && t.contains("empty field name"),
        "{t}"
    );
    // A value the scenario refuses: that variant, its field and what is
    // allowed.
    put("value.ron", &CHECKED_SWEEP.replace("[0.3, 0.6]", "[0.3, -2.0]"));
    let (code, t) = check(&dir, "value.ron");
    assert_eq!(code, Some(2), "{t}");
    assert!(
        t.contains("variant v001") && t.contains("material.friction") && t.contains("allowed"),
        "{t}"
    );
    assert!(t.contains("1 of 2 variants are bad"), "{t}");
    // A figure's axis that is no axis.
    put("axis.ron", &CHECKED_SWEEP.replace("x: \"friction\"", "x: \"fricton\""));
    let (code, t) = check(&dir, "axis.ron");
    assert_eq!(code, Some(2), "{t}");
    assert!(t.contains("axis.ron:7:") && t.contains("no axis `fricton`"), "{t}");
    // A base that is not there: the place of `base`.
    put("nobase.ron", &CHECKED_SWEEP.replace("base.ron", "no-such-base.ron"));
    let (code, t) = check(&dir, "nobase.ron");
    assert_eq!(code, Some(2), "{t}");
    assert!(t.contains("nobase.ron:3:5: base: cannot read the base scenario"), "{t}");
    // Nothing ran: no results folder.
    assert!(!dir.join("results").exists());
}

#[test]
fn a_bad_figure_column_is_refused_before_any_variant_runs() {
    let dir = workdir("robust", "figure-first");
    std::fs::write(dir.join("base.ron"), BASE).unwrap();
    std::fs::write(
        dir.join("sweep.ron"),
        CHECKED_SWEEP.replace("y: \"k_depth_mean_side\"", "y: \"no_such_result\""),
    )
    .unwrap();
    let t0 = Instant::now();
    let o = sabo(
        &[
            os("sweep"),
            os("sweep.ron"),
            os("--out"),
            os("out"),
            os("--no-progress"),
        ],
        &dir,
    );
    assert_eq!(o.status.code(), Some(2), "{}", text(&o));
    assert!(
        text(&o).contains("figures[0].y: no result `no_such_result`"),
        "{}",
        text(&o)
    );
    assert!(!dir.join("out/v000/summary.json").exists(), "a variant ran");
    assert!(t0.elapsed() < Duration::from_secs(30));
}

#[test]
fn a_file_that_is_not_utf8_is_bad_input_with_its_place() {
    let dir = workdir("robust", "utf8");
    let mut bytes = b"(\n    name: \"caf".to_vec();
    bytes.extend_from_slice(&[0xE9, b'"', b',', b'\n', b')']);
    std::fs::write(dir.join("latin1.ron"), &bytes).unwrap();
    let (code, t) = check(&dir, "latin1.ron");
    assert_eq!(code, Some(2), "{t}");
    assert!(
        t.contains("latin1.ron:2:15: the scenario file is not UTF-8 text (byte 0xE9 here)"),
        "{t}"
    );
    let run = sabo(&[os("run"), os("latin1.ron"), os("--no-progress")], &dir);
    assert_eq!(run.status.code(), Some(2), "{}", text(&run));
    let sweep = sabo(&[os("sweep"), os("latin1.ron"), os("--no-progress")], &dir);
    assert_eq!(sweep.status.code(), Some(2), "{}", text(&sweep));
    assert!(
        text(&sweep).contains("the sweep file is not UTF-8 text"),
        "{}",
        text(&sweep)
    );
    // A missing file is still not the file's fault: exit 1.
    let (code, _) = check(&dir, "missing.ron");
    assert_eq!(code, Some(1));
}
