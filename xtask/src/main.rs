//! `cargo xtask`: the project's automation, in Rust (matklad's cargo-xtask
//! pattern), run through the alias in `.cargo/config.toml`.
//!
//! Tasks:
//! - `cargo xtask bench`: the benchmark harness ([`bench`](mod@bench)): the scenes of
//!   `scenarios/bench/`, beside the LAMMPS peer with `--lammps`, the
//!   contact kernel on a hard mix ([`bench_kernel`]), bevy's two executors
//!   side by side with `--executor`; `cargo xtask bench --help` lists the
//!   options. `cargo bench --workspace` runs
//!   the criterion micro-benchmarks.
//! - `cargo xtask ci`: runs `.ci/run`, the one definition of CI (format,
//!   clippy, tests, the verification, the MPI build).
//! - `cargo xtask verify [--quick]`: the paper's examples and the physics
//!   benchmarks, checked, with a report ([`verify`]).

use std::path::PathBuf;
use std::process::{Command, ExitCode};

mod bench;
mod bench_case;
mod bench_example1;
mod bench_kernel;
#[cfg(test)]
mod module_cycles;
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
        Some("ci") => ci(&workspace_root()),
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

const USAGE: &str = "usage: cargo xtask <task>\n\ntasks:\n  bench   the benchmark harness: scenes of scenarios/bench, beside LAMMPS (--help)\n  ci      what CI runs: .ci/run (format, clippy -D warnings, tests, verification, MPI)\n  verify  the paper's examples and physics benchmarks, checked (--quick: the CI subset); report in target/verify/";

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

/// Runs `.ci/run`, the one definition of what CI checks, from the
/// workspace root; its exit status is the task's.
fn ci(root: &std::path::Path) -> ExitCode {
    let script = root.join(".ci").join("run");
    match Command::new("bash").arg(&script).current_dir(root).status() {
        Ok(s) if s.success() => ExitCode::SUCCESS,
        Ok(s) => {
            eprintln!("xtask: {} failed ({s})", script.display());
            ExitCode::FAILURE
        }
        Err(e) => {
            eprintln!("xtask: could not run {}: {e}", script.display());
            ExitCode::FAILURE
        }
    }
}
