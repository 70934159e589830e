//! The `sabo-verify` binary's command line: bad usage is exit code 2 with
//! the usage text, before anything runs.

use std::process::{Command, Output};

/// The binary's output for `args`.
fn run(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sabo-verify"))
        .args(args)
        .output()
        .expect("the binary runs")
}

#[test]
fn unknown_argument_is_bad_usage() {
    let out = run(&["--bogus"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("unknown argument `--bogus`") && err.contains("usage: sabo-verify"),
        "{err}"
    );
}

#[test]
fn out_without_a_folder_is_bad_usage() {
    let out = run(&["--out"]);
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn only_without_a_match_is_bad_usage() {
    let out = run(&["--only", "no such section"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no section matches --only no such section"), "{err}");
}

/// `--only` runs the named section alone and the report covers only it.
#[test]
fn only_runs_the_named_section() {
    let dir = std::env::temp_dir().join(format!("sabo-verify-only-{}", std::process::id()));
    let out = run(&["--quick", "--only", "HEXAGONAL", "--out", dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stdout));
    let report = std::fs::read_to_string(dir.join("REPORT.md")).unwrap();
    assert!(report.contains("## Static hexagonal packing"), "{report}");
    assert!(
        !report.contains("## Example 1") && !report.contains("## Normal impact"),
        "{report}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
