//! `cargo xtask verify [--quick]`: builds `sabo-verify` in release mode and
//! runs it, which re-runs the paper's examples and the physics benchmarks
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

/// Runs the verification with the task's arguments (`--quick` only).
pub fn run(args: &[String]) -> ExitCode {
    let quick = match args {
        [] => false,
        [q] if q == "--quick" => true,
        _ => {
            eprintln!("usage: cargo xtask verify [--quick]");
            return ExitCode::from(2);
        }
    };
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let root = manifest.parent().map_or(manifest.clone(), PathBuf::from);
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = report_dir(&root);
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&root)
        .args(["run", "--release", "--quiet", "-p", "sabo-verify", "--", "--out"])
        .arg(&out);
    if quick {
        cmd.arg("--quick");
    }
    eprintln!(
        "xtask: cargo run --release -p sabo-verify --{}",
        if quick { " --quick" } else { "" }
    );
    match cmd.status() {
        Ok(s) if s.success() => ExitCode::SUCCESS,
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
