//! `mpirun -np 2 sabo sweep` (feature `mpi`): the small sweep spread over
//! two ranks gives the same aggregate as the local sweep, both ranks run
//! variants, a rerun under MPI runs only the unfinished one, and a bad
//! value fails alone with the local exit code. Skipped,
//! with the reason printed, where no `mpirun` runs.
#![cfg(feature = "mpi")]

use crate::common;

use std::path::Path;
use std::process::Command;

use common::sweep::{SWEEP, json, read_csv, run_sweep, setup, without_clock};

/// The design chart of the small sweep (as its `figures` names it).
const CHART: &str = "k_depth_mean_side_vs_friction_by_orientation.svg";

/// The MPI launcher: `SABO_MPIRUN` (which must run: CI sets it, so that
/// the test cannot skip there), else Open MPI's own `mpirun.openmpi`
/// (Debian's name; a plain `mpirun` first on the PATH may be another
/// MPI's), else `mpirun`; `Err` (why) if none runs.
fn mpirun() -> Result<String, String> {
    let runs = |m: &str| {
        Command::new(m)
            .arg("--version")
            .output()
            .is_ok_and(|o| o.status.success())
    };
    if let Ok(m) = std::env::var("SABO_MPIRUN") {
        assert!(runs(&m), "SABO_MPIRUN={m} does not run");
        return Ok(m);
    }
    let candidates = ["mpirun.openmpi", "mpirun"];
    candidates
        .iter()
        .find(|m| runs(m))
        .map(|m| m.to_string())
        .ok_or_else(|| format!("none of {candidates:?} runs"))
}

/// [`mpirun`], or `None` with the reason the test is skipped printed.
fn launcher() -> Option<String> {
    mpirun()
        .inspect_err(|why| println!("skipped: no MPI launcher ({why}); install openmpi-bin or set SABO_MPIRUN"))
        .ok()
}

/// `mpirun -np 2 sabo sweep sweep.ron --out out` in `dir`, as root too
/// (Open MPI refuses root unless told) and on a machine with fewer than 2
/// cores (oversubscribed); returns the exit code and the output.
fn mpirun_sweep(mpirun: &str, dir: &Path) -> (i32, String) {
    mpirun_sweep_with(mpirun, dir, None)
}

/// [`mpirun_sweep`] with `env` (a variable and its value) set and passed
/// on to the ranks (`-x`).
fn mpirun_sweep_with(mpirun: &str, dir: &Path, env: Option<(&str, &str)>) -> (i32, String) {
    let mut cmd = Command::new(mpirun);
    cmd.args(["-np", "2"]);
    if let Some((name, value)) = env {
        cmd.args(["-x", name]).env(name, value);
    }
    let out = cmd
        .args([
            env!("CARGO_BIN_EXE_sabo"),
            "sweep",
            "sweep.ron",
            "--out",
            "out",
            "--no-progress",
        ])
        .current_dir(dir)
        .env_remove("RUST_LOG")
        .env("OMPI_ALLOW_RUN_AS_ROOT", "1")
        .env("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1")
        .env("OMPI_MCA_rmaps_base_oversubscribe", "1")
        .output()
        .unwrap();
    let text = format!(
        "{}\n{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    (out.status.code().unwrap_or(-1), text)
}

#[test]
fn a_sweep_over_two_mpi_ranks_aggregates_as_the_local_sweep_and_resumes_alike() {
    let Some(mpirun) = launcher() else {
        return;
    };
    let local = setup("mpi-local", SWEEP);
    let (code, text) = run_sweep(&local, "2");
    assert_eq!(code, 0, "{text}");
    let dir = setup("mpi-two-ranks", SWEEP);
    let (code, text) = mpirun_sweep(&mpirun, &dir);
    assert_eq!(code, 0, "{text}");
    let out = dir.join("out");
    let report = json(&out.join("sweep_report.json"));
    assert_eq!(report["mpi_ranks"], 2, "{report}");
    assert_eq!(report["finished"], 8, "{report}");
    // Dynamic load balancing: rank 0 runs variants on a thread of its own
    // while it hands the others to rank 1, so both ranks ran some.
    let ranks: Vec<i64> = (0..8)
        .map(|k| report["outcomes"][k]["rank"].as_i64().unwrap())
        .collect();
    assert!(ranks.contains(&0) && ranks.contains(&1), "ranks {ranks:?}");
    // The aggregate equals the local sweep's: the same numbers (only the
    // clock differs) and the same chart, byte for byte.
    let (h1, r1) = read_csv(&local.join("out/sweep.csv"));
    let (h2, r2) = read_csv(&out.join("sweep.csv"));
    assert_eq!(h1, h2);
    assert_eq!(without_clock(&h1, &r1), without_clock(&h2, &r2));
    assert_eq!(
        std::fs::read(local.join("out").join(CHART)).unwrap(),
        std::fs::read(out.join(CHART)).unwrap()
    );
    // Resume under MPI: a variant killed before its summary runs again,
    // the others are skipped, and the aggregate is the same.
    std::fs::remove_file(out.join("v005/summary.json")).unwrap();
    let (code, text) = mpirun_sweep(&mpirun, &dir);
    assert_eq!(code, 0, "{text}");
    let report = json(&out.join("sweep_report.json"));
    assert_eq!(report["finished"], 1, "{report}");
    assert_eq!(report["skipped"], 7, "{report}");
    assert_eq!(report["outcomes"][5]["outcome"], "finished", "{report}");
    let (h3, r3) = read_csv(&out.join("sweep.csv"));
    assert_eq!(without_clock(&h1, &r1), without_clock(&h3, &r3));
}

#[test]
fn a_bad_value_fails_alone_under_mpi_with_the_local_exit_code() {
    let Some(mpirun) = launcher() else {
        return;
    };
    let sweep = r#"(
        name: "bad",
        base: "base.ron",
        axes: [(name: "aspect", path: "fill[0].grain.aspect_ratio", values: [1.5, 20.0])],
    )"#;
    let dir = setup("mpi-bad-value", sweep);
    let (code, text) = mpirun_sweep(&mpirun, &dir);
    // mpirun passes rank 0's exit code on: 2, a variant with a bad value.
    assert_eq!(code, 2, "{text}");
    let report = json(&dir.join("out/sweep_report.json"));
    assert_eq!(report["finished"], 1, "{report}");
    assert_eq!(report["failed"], 1, "{report}");
    let why = report["outcomes"][1]["outcome"]["failed"].as_str().unwrap();
    assert!(why.contains("aspect_ratio") && why.contains("[1, 10]"), "{why}");
    assert!(text.contains("FAILED v001"), "{text}");
}

/// A variant that panics (`SABO_TEST_PANIC`, the runner's fault
/// injection) fails alone under MPI, with its message: the rank that ran
/// it reports it to rank 0 instead of ending the job.
#[test]
fn a_panic_in_a_variant_fails_it_alone_under_mpi() {
    let Some(mpirun) = launcher() else {
        return;
    };
    let dir = setup("mpi-panic", SWEEP);
    let (code, text) = mpirun_sweep_with(
        &mpirun,
        &dir,
        Some((sabo_runner::run_command::TEST_PANIC_VAR, "small-v003")),
    );
    assert_eq!(code, 1, "{text}");
    let report = json(&dir.join("out/sweep_report.json"));
    let outcomes = report["outcomes"].as_array().unwrap();
    for (k, o) in outcomes.iter().enumerate() {
        if k == 3 {
            let why = o["outcome"]["failed"].as_str().unwrap_or_default();
            assert!(
                why.contains("the run panicked") && why.contains("small-v003"),
                "{report}"
            );
        } else {
            assert_eq!(o["outcome"], "finished", "{report}");
        }
    }
    assert_eq!(report["failed"], 1, "{report}");
}
