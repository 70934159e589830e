//! `cargo xtask`: the project's automation, in Rust (matklad's cargo-xtask
//! pattern), run through the alias in `.cargo/config.toml`.
//!
//! Tasks:
//! - `cargo xtask bench`: the benchmark harness ([`bench`]): the scenes of
//!   `scenarios/bench/`, beside the LAMMPS peer with `--lammps`; `cargo
//!   xtask bench --help` lists the options. `cargo bench --workspace` runs
//!   the criterion micro-benchmarks.
//! - `cargo xtask ci`: the checks CI runs (format, clippy, tests).
//! - `cargo xtask verify [--quick]`: the paper's examples and the physics
//!   benchmarks, checked, with a report ([`verify`]).

use std::path::PathBuf;
use std::process::{Command, ExitCode};

mod bench;
mod bench_case;
mod bench_example1;
mod verify;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("bench") if args.iter().any(|a| a == "--help" || a == "-h") => {
            println!("{}", bench::USAGE);
            ExitCode::SUCCESS
        }
        Some("bench") => report(bench::main(&args[1..], &workspace_root())),
        Some("bench-case") => report(bench_case::main(&args[1..])),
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

const USAGE: &str = "usage: cargo xtask <task>\n\ntasks:\n  bench   the benchmark harness: scenes of scenarios/bench, beside LAMMPS (--help)\n  ci      format check, clippy with warnings as errors, tests\n  verify  the paper's examples and physics benchmarks, checked (--quick: the CI subset); report in target/verify/";

/// The workspace root: the parent of this crate's folder.
fn workspace_root() -> PathBuf {
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    here.parent().map_or(here.clone(), PathBuf::from)
}

/// The workspace's target folder: `CARGO_TARGET_DIR` if set, else
/// `target/` under `root`.
fn target_dir(root: &std::path::Path) -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"))
}

/// Exit status of a task, printing its error.
fn report(r: Result<(), String>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            ExitCode::FAILURE
        }
    }
}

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
