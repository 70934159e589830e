//! The command line: `sabo run [SCENARIO] [--out DIR] [--seeds N]`, `sabo resume DIR`, `sabo check
//! SCENARIO...`, `sabo report DIR...`, `sabo report --compare DIR...`, `sabo sweep
//! SWEEP [--out DIR] [--jobs N]`, `sabo repose SCENARIO [--out DIR] [--seeds N]`;
//! `sabo` alone runs the paper's Example 1.

use std::path::PathBuf;

use clap::{ArgAction, Args, Parser, Subcommand};

/// Earth pressure of granular fill in a frame by a 2D DEM with ellipse
/// particles.
#[derive(Debug, Parser)]
#[command(name = "sabo", version, about, long_about = None)]
pub struct Cli {
    /// What to do; without a command, `run` of the paper's Example 1.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// More log output: -v debug, -vv trace (RUST_LOG overrides).
    #[arg(short, long, action = ArgAction::Count, global = true)]
    pub verbose: u8,
    /// Errors only.
    #[arg(short, long, global = true)]
    pub quiet: bool,
}

/// The commands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Run a scenario to its end condition and write its results.
    Run(RunArgs),
    /// Continue an interrupted or killed run from the newest valid
    /// checkpoint in its results folder, to the same results as a run
    /// that was never stopped.
    Resume(ResumeArgs),
    /// Validate scenarios and sweep files without running them (exit code
    /// 2 if any is bad).
    Check(CheckArgs),
    /// Rebuild the tables, figures and summary of finished runs from their
    /// results folders, or compare several runs' wall pressure (--compare).
    Report(ReportArgs),
    /// Run every variant of a parameter sweep (docs/sweeps.md), several at
    /// once, resumable; then the aggregate sweep.csv and design charts.
    Sweep(SweepArgs),
    /// Measure the fill's friction angle: the angle of repose of a heap of
    /// the scenario's grains and material (the verification's collapse
    /// scene), over seeds; prints the `reference` line to paste.
    Repose(ReposeArgs),
}

/// Arguments of `sabo repose`.
#[derive(Debug, Args)]
pub struct ReposeArgs {
    /// The scenario whose grains (its first packing's) and material the
    /// heap is made of.
    #[arg(value_name = "SCENARIO")]
    pub scenario: PathBuf,
    /// The results folder (`DIR/seed-<s>/` each, `DIR/repose.json`). Default:
    /// results/NAME-repose/.
    #[arg(short, long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Heaps, one per seed from the scenario's seed on.
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=1000))]
    pub seeds: u32,
    /// Heaps run at once (each on one thread). Default: all cores.
    #[arg(short, long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub jobs: Option<u32>,
}

/// Arguments of `sabo sweep`.
#[derive(Debug, Args)]
pub struct SweepArgs {
    /// The sweep file (RON).
    #[arg(value_name = "SWEEP")]
    pub sweep: PathBuf,
    /// The sweep's results folder. Default: results/NAME/, NAME being the sweep's name.
    #[arg(short, long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Variants run at once (each on one thread). Default: all cores.
    #[arg(short, long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub jobs: Option<u32>,
    /// Do not draw the progress bar.
    #[arg(long)]
    pub no_progress: bool,
}

/// Arguments of `sabo run`.
#[derive(Debug, Args, Default)]
pub struct RunArgs {
    /// The scenario file (RON). Without it: the paper's Example 1 from the
    /// copy built into the binary.
    pub scenario: Option<PathBuf>,
    /// The results folder. Default: results/NAME/, NAME being the scenario's name.
    #[arg(short, long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Worker threads. Default: all cores.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub threads: Option<u32>,
    /// Do not draw the progress bar.
    #[arg(long)]
    pub no_progress: bool,
    /// Run an ensemble of N seeds (`DIR/seed-<s>/` each, then `ensemble.json`
    /// and ensemble.csv: statistics over the seeds). Default: the
    /// scenario's `ensemble.seeds`, else one run; 1: one plain run.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=10_000))]
    pub seeds: Option<u32>,
    /// Ensemble members run at once (each on one thread). Default: all cores.
    #[arg(short, long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub jobs: Option<u32>,
}

/// Arguments of `sabo resume`.
#[derive(Debug, Args)]
pub struct ResumeArgs {
    /// The results folder of the run (with its scenario.resolved.ron and
    /// checkpoints/).
    #[arg(value_name = "DIR")]
    pub dir: PathBuf,
    /// Worker threads. Default: all cores (the results do not depend on it).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..))]
    pub threads: Option<u32>,
    /// Do not draw the progress bar.
    #[arg(long)]
    pub no_progress: bool,
}

/// Arguments of `sabo check`.
#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The scenario files, or sweep files (told by their `base` field:
    /// every variant is planned and checked, and the figures' columns).
    #[arg(required = true)]
    pub scenarios: Vec<PathBuf>,
    /// Print each resolved scenario (every default, SI units) to stdout.
    #[arg(long)]
    pub print_resolved: bool,
}

/// Arguments of `sabo report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// Results folders of finished runs (each with its summary.json).
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Draw the side-wall pressure profiles of all DIRs on one chart
    /// instead (pressure_comparison.svg/.png/.csv).
    #[arg(long)]
    pub compare: bool,
    /// Where --compare writes. Default: results/compare/.
    #[arg(short, long, value_name = "DIR", requires = "compare")]
    pub out: Option<PathBuf>,
}
