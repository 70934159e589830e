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
