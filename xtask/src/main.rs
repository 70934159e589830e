//! `cargo xtask`: the project's automation, in Rust (matklad's cargo-xtask
//! pattern), run through the alias in `.cargo/config.toml`.
//!
//! Tasks:
//! - `cargo xtask bench`: run the workspace benchmarks in release mode.
//! - `cargo xtask ci`: the checks CI runs (format, clippy, tests).
//! - `cargo xtask verify [--quick]`: the paper's examples and the physics
//!   benchmarks, checked, with a report ([`verify`]).

mod verify;

use std::process::{Command, ExitCode};

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("bench") => run_all(&[&["bench", "--workspace"]]),
        Some("verify") => verify::run(&args[1..]),
        Some("ci") => run_all(&[
            &["fmt", "--all", "--check"],
            &["clippy", "--workspace", "--all-targets", "--", "-D", "warnings"],
            &["test", "--workspace"],
        ]),
        Some(other) => {
            eprintln!("xtask: unknown task `{other}`\n\n{USAGE}");
            ExitCode::from(2)
        }
        None => {
            eprintln!("{USAGE}");
            ExitCode::from(2)
        }
    }
}

const USAGE: &str = "usage: cargo xtask <task>\n\ntasks:\n  bench   run the workspace benchmarks (criterion, release)\n  ci      format check, clippy with warnings as errors, tests\n  verify  the paper's examples and physics benchmarks, checked (--quick: the CI subset); report in target/verify/";

/// Runs each cargo invocation in turn, stopping at the first failure.
fn run_all(commands: &[&[&str]]) -> ExitCode {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    for args in commands {
        eprintln!("xtask: cargo {}", args.join(" "));
        match Command::new(&cargo).args(*args).status() {
            Ok(s) if s.success() => {}
            Ok(s) => {
                eprintln!("xtask: `cargo {}` failed ({s})", args.join(" "));
                return ExitCode::FAILURE;
            }
            Err(e) => {
                eprintln!("xtask: could not run cargo: {e}");
                return ExitCode::FAILURE;
            }
        }
    }
    ExitCode::SUCCESS
}
