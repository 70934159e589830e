//! The headless `sabo` binary and its library.
//!
//! The commands, one module each, dispatched by
//! [`Runner::main_with_args`]: `sabo run` ([`run_command`]: load, build,
//! run; with `--seeds` an ensemble, [`ensemble`]), `sabo check`
//! ([`check_command`]), `sabo report` ([`report_command`]), `sabo resume`
//! ([`resume`]), `sabo sweep` ([`sweep_command`]: local, [`sweep`], or
//! over MPI ranks with the `mpi` feature, `sweep_mpi`, [`mpi_launch`]) and
//! `sabo repose` ([`repose`]). A run, started or resumed, is stepped by
//! the one driver ([`driver`]: its stages ([`stages`]), ParaView snapshots
//! written beside the stepping ([`snapshot_writer`]), checkpoints
//! ([`checkpoint_files`], with the runner's own state [`runner_state`]),
//! Ctrl-C ([`signals`]), progress ([`progress`])) into its results folder
//! ([`output`]), which it holds locked ([`lock`]). What the console
//! prints: a run's report ([`run_console`]), its design and balance lines
//! ([`design_console`]), an ensemble's ([`ensemble_console`]); the command
//! line is [`cli`], logging [`logging`].
//!
//! Why a command failed is a [`failure::Failure`]; exit codes ([`exit`],
//! [`failure::Failure::code`]): 0 success, 2 bad input (scenario errors,
//! bad command-line usage, a results folder in use), 1 failure at run time
//! (divergence, I/O, a bad checkpoint, a world that cannot be built), 130
//! interrupted.

pub mod check_command;
pub mod checkpoint_files;
pub mod cli;
pub mod design_console;
pub mod driver;
pub mod ensemble;
pub mod ensemble_console;
pub mod failure;
pub mod lock;
pub mod logging;
pub mod mpi_launch;
pub mod output;
pub mod progress;
pub mod report_command;
pub mod repose;
pub mod resume;
pub mod run_command;
pub mod run_console;
pub mod runner_state;
pub mod signals;
pub mod snapshot_writer;
pub mod stages;
pub mod sweep;
pub mod sweep_command;
#[cfg(feature = "mpi")]
pub mod sweep_mpi;

use std::ffi::OsString;

use clap::Parser;

/// The process exit codes.
pub mod exit {
    /// Success.
    pub const OK: u8 = 0;
    /// Failure at run time: divergence, I/O, a bad checkpoint, a world
    /// that cannot be built.
    pub const RUNTIME: u8 = 1;
    /// Bad input: an invalid scenario, bad command-line usage, a results
    /// folder in use by another run.
    pub const BAD_INPUT: u8 = 2;
    /// Interrupted by Ctrl-C or SIGTERM (128 + SIGINT, the shell's
    /// convention): a checkpoint was written, `sabo resume` continues.
    pub const INTERRUPTED: u8 = 130;
}

pub use sabo_scenario::loads::{CheckContext, LoadContext, LoadPlugin, LoadRegistry};

/// Everything a program of your own needs to add a load or a system and
/// keep every `sabo` command, in one import: `use sabo_runner::prelude::*;`
/// gives the [`Runner`], the exit codes and the run's [`failure::Failure`],
/// and the preludes of sabo-core (the world, the sets, the components, the
/// plugin door) and sabo-scenario (the load model's scenario side, the
/// checks, the quantities with units).
pub mod prelude {
    pub use crate::failure::Failure;
    pub use crate::{Runner, exit};
    pub use sabo_core::prelude::*;
    pub use sabo_scenario::prelude::*;
}

/// The `sabo` program with the loads of a program's own: build a binary
/// of your own that registers them and hands over to the runner,
///
/// ```no_run
/// # use sabo_runner::Runner;
/// # fn my_load() -> impl sabo_runner::LoadPlugin { sabo_core::BackPressurePlugin }
/// fn main() -> std::process::ExitCode {
///     Runner::new().with_load(my_load()).main()
/// }
/// ```
///
/// and a scenario names the load as `Custom(name: "hydrostatic", params:
/// (..))` (docs/writing-a-system.md).
#[derive(Clone, Debug, Default)]
pub struct Runner {
    loads: LoadRegistry,
}

impl Runner {
    /// The runner with the core's loads only (the `sabo` binary).
    pub fn new() -> Self {
        Self::default()
    }

    /// Registers the load kind `load` under its [`LoadPlugin::kind`].
    pub fn with_load(mut self, load: impl LoadPlugin) -> Self {
        self.loads.register(load);
        self
    }

    /// The load kinds known: the core's and those registered.
    pub fn loads(&self) -> &LoadRegistry {
        &self.loads
    }

    /// Runs the process's command line and returns its exit code.
    pub fn main(&self) -> std::process::ExitCode {
        std::process::ExitCode::from(self.main_with_args(std::env::args_os()))
    }

    /// Runs the command line `args` (program name first) and returns the
    /// exit code.
    pub fn main_with_args(&self, args: impl IntoIterator<Item = OsString>) -> u8 {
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
            Some(cli::Command::Check(args)) => check_command::check(&args, &self.loads),
            Some(cli::Command::Run(args)) => match ensemble::members(&args) {
                Some(n) => ensemble::run(&args, n, &self.loads),
                None => self.finish(run_command::run_with(&args, &self.loads)),
            },
            Some(cli::Command::Resume(args)) => self.finish(resume::resume_with(&args, &self.loads)),
            Some(cli::Command::Report(args)) => report_command::report(&args),
            Some(cli::Command::Sweep(args)) => sweep_command::sweep(&args, &self.loads),
            Some(cli::Command::Repose(args)) => repose::repose(&args),
            None => self.finish(run_command::run_with(&cli::RunArgs::default(), &self.loads)),
        }
    }

    fn finish(&self, result: Result<driver::Report, failure::Failure>) -> u8 {
        match result {
            Ok(report) => {
                run_console::print_report(&report);
                exit::OK
            }
            Err(e) => {
                eprintln!("{e}");
                e.code()
            }
        }
    }
}

/// Runs the command line `args` (program name first) of the plain `sabo`
/// binary and returns the exit code.
pub fn main_with_args(args: impl IntoIterator<Item = OsString>) -> u8 {
    Runner::new().main_with_args(args)
}
