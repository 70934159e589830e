//! Helpers of the runner's end-to-end tests: run the `sabo` binary, make
//! a fresh folder.

#![allow(dead_code)]

pub mod sweep;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `sabo` binary with `args` in `cwd` (no `RUST_LOG`).
pub fn sabo(args: &[&std::ffi::OsStr], cwd: &Path) -> Output {
    sabo_env(args, cwd, &[])
}

/// Runs the `sabo` binary with `args` in `cwd` with the variables `env`
/// set (no `RUST_LOG`).
pub fn sabo_env(args: &[&std::ffi::OsStr], cwd: &Path, env: &[(&str, &str)]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sabo"))
        .args(args)
        .current_dir(cwd)
        .env_remove("RUST_LOG")
        .envs(env.iter().copied())
        .output()
        .unwrap()
}

/// A fresh, empty folder `group/name` under the test target folder.
pub fn workdir(group: &str, name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(group).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `s` as an argument.
pub fn os(s: &str) -> &std::ffi::OsStr {
    std::ffi::OsStr::new(s)
}
