//! `cargo xtask verify [--quick] [--only NAME]...`: builds `sabo-verify` in
//! release mode and runs it with these arguments, which re-runs the paper's examples and the physics benchmarks
//! and writes `target/verify/REPORT.md` and `target/verify/report.html`.
//! The exit code is the verification's: non-zero if any case fails.

use std::path::PathBuf;
use std::process::{Command, ExitCode};

/// Where the report goes, under the workspace's target folder
/// (`CARGO_TARGET_DIR` if set).
fn report_dir(root: &std::path::Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
        .join("verify")
}

/// Runs the verification with the task's arguments (`--quick`, `--only
/// NAME`), handed to `sabo-verify`, which checks them (exit code 2 and its
/// usage on a bad one).
pub fn run(args: &[String]) -> ExitCode {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let root = manifest.parent().map_or(manifest.clone(), PathBuf::from);
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = report_dir(&root);
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&root)
        .args(["run", "--release", "--quiet", "-p", "sabo-verify", "--", "--out"])
        .arg(&out)
        .args(args);
    eprintln!("xtask: cargo run --release -p sabo-verify -- {}", args.join(" "));
    match cmd.status() {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(s) if s.code() == Some(2) => ExitCode::from(2),
        Ok(s) => {
            eprintln!(
                "xtask: verification failed ({s}); see {}",
                out.join("REPORT.md").display()
            );
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("xtask: could not run cargo: {e}");
            ExitCode::FAILURE
        }
    }
}
