//! `cargo xtask verify [--quick] [--only NAME]...`: builds `sabo-verify` in
//! release mode and runs it with these arguments, which re-runs the paper's examples and the physics benchmarks
//! and writes `target/verify/REPORT.md` and `target/verify/report.html`.
//! The exit code is the verification's: 0 all pass, 3 only known
//! disagreements with the paper fail, 1 other failures, 2 bad usage.

use std::path::PathBuf;
use std::process::{Command, ExitCode};

/// Where the report goes, under the workspace's target folder
/// (`CARGO_TARGET_DIR` if set).
fn report_dir(root: &std::path::Path) -> PathBuf {
    crate::target_dir(root).join("verify")
}

/// Runs the verification with the task's arguments (`--quick`, `--only
/// NAME`), handed to `sabo-verify`, which checks them (exit code 2 and its
/// usage on a bad one).
pub fn run(args: &[String]) -> ExitCode {
    let manifest = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let root = manifest.parent().map_or(manifest.clone(), PathBuf::from);
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let out = report_dir(&root);
    // The release build first, with cargo's own progress (a fresh one
    // takes minutes, which a quiet `cargo run` spent printing nothing);
    // then the verification, which prints a line as each section starts
    // and ends.
    eprintln!("xtask: building sabo-verify (release; a first build takes several minutes)");
    match Command::new(&cargo)
        .current_dir(&root)
        .args(["build", "--release", "-p", "sabo-verify"])
        .status()
    {
        Ok(s) if s.success() => {}
        Ok(s) => {
            eprintln!("xtask: the build of sabo-verify failed ({s})");
            return ExitCode::FAILURE;
        }
        Err(e) => {
            eprintln!("xtask: could not run cargo: {e}");
            return ExitCode::FAILURE;
        }
    }
    let mut cmd = Command::new(cargo);
    cmd.current_dir(&root)
        .args(["run", "--release", "--quiet", "-p", "sabo-verify", "--", "--out"])
        .arg(&out)
        .args(args);
    eprintln!(
        "xtask: running the verification: cargo run --release -p sabo-verify -- {} (a line per section as it starts \
         and ends)",
        args.join(" ")
    );
    match cmd.status() {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(s) => {
            // sabo-verify's own code: 3 = only known disagreements with the
            // paper, 2 = bad usage, 1 = failures (a signal counts as 1).
            let code = s.code().and_then(|c| u8::try_from(c).ok()).unwrap_or(1);
            if code != 2 {
                eprintln!(
                    "xtask: verification {} ({s}); see {}",
                    if code == 3 {
                        "failed only on known disagreements with the paper"
                    } else {
                        "failed"
                    },
                    out.join("REPORT.md").display()
                );
            }
            ExitCode::from(code)
        }
        Err(e) => {
            eprintln!("xtask: could not run cargo: {e}");
            ExitCode::FAILURE
        }
    }
}
