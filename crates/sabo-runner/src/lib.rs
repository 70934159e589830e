//! The headless `sabo` binary: command line ([`cli`]), logging
//! ([`logging`]), progress ([`progress`]), the run ([`run`]) and the
//! results folder ([`output`]).
//!
//! Exit codes ([`exit`]): 0 success, 2 bad input (scenario errors, bad
//! command-line usage), 1 failure at run time (divergence, I/O).

pub mod cli;
pub mod logging;
pub mod output;
pub mod progress;
pub mod run;

use std::ffi::OsString;

use clap::Parser;

/// The process exit codes.
pub mod exit {
    /// Success.
    pub const OK: u8 = 0;
    /// Failure at run time: divergence, I/O.
    pub const RUNTIME: u8 = 1;
    /// Bad input: an invalid scenario, bad command-line usage.
    pub const BAD_INPUT: u8 = 2;
}

/// Runs the command line `args` (program name first) and returns the exit
/// code.
pub fn main_with_args(args: impl IntoIterator<Item = OsString>) -> u8 {
    let cli = match cli::Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            // Help and version are not errors.
            return if e.use_stderr() { exit::BAD_INPUT } else { exit::OK };
        }
    };
    logging::init(cli.verbose, cli.quiet);
    match cli.command {
        Some(cli::Command::Check(args)) => run::check(&args),
        Some(cli::Command::Run(args)) => run_command(&args),
        Some(cli::Command::Report(args)) => run::report(&args),
        None => run_command(&cli::RunArgs::default()),
    }
}

fn run_command(args: &cli::RunArgs) -> u8 {
    match run::run(args) {
        Ok(report) => {
            run::print_report(&report);
            exit::OK
        }
        Err(e) => {
            eprintln!("{e}");
            e.code()
        }
    }
}
