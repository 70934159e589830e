//! `sabo sweep SWEEP.ron [--out DIR] [--jobs N]`: every variant of a
//! parameter sweep ([`sabo_sweep`]) run by the runner's own
//! [`run_command::run_with`], each in its own folder `DIR/vNNN/` with its scenario
//! file, `N` at once (a pool of `N` worker threads, each running one
//! variant at a time on one thread of its own), one progress bar for the
//! whole sweep; then the aggregate `DIR/sweep.csv`, the design charts and
//! `DIR/sweep_report.json`.
//!
//! Under `mpirun` with the `mpi` feature (module `sweep_mpi`) the same
//! plan, board and aggregate serve K ranks instead of N threads: rank 0
//! hands the board's variants out to the others as they free up.
//!
//! Resumable: a variant whose folder holds a finished `summary.json` for
//! the same scenario text is skipped; any other (never run, killed,
//! interrupted, failed, or changed since) runs again from the start. A
//! failing variant does not stop the others; the report lists every
//! failure and why, and the exit code is non-zero if any failed.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Instant;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sabo_scenario::LoadOptions;
use sabo_scenario::loads::LoadRegistry;
use sabo_sweep::plan::Variant;
use sabo_sweep::{Kind, Sweep, VARIANT_SCENARIO};
use serde::{Deserialize, Serialize};

use crate::cli::{RunArgs, SweepArgs};
use crate::exit;
use crate::failure::Failure;
use crate::output::ResultsDir;
use crate::run_command;

/// Redraws of the sweep's progress bar a second.
const DRAW_HZ: u8 = 10;

/// The sweep report's file name.
pub(crate) const SWEEP_REPORT: &str = "sweep_report.json";

/// How a variant went in this sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub(crate) enum Outcome {
    /// Run now, to its end.
    Finished,
    /// Finished in an earlier sweep of the same file: not run again.
    Skipped,
    /// Could not run or did not finish: why.
    Failed(String),
    /// Stopped by Ctrl-C or SIGTERM: runs again on the next sweep.
    Interrupted,
    /// Not started: the sweep was interrupted first.
    NotStarted,
}

/// One variant in the sweep report.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct VariantReport {
    /// The variant's folder.
    pub folder: String,
    /// Its axis values.
    pub settings: String,
    /// How it went.
    pub outcome: Outcome,
    /// The MPI rank that ran it (MPI sweeps only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub rank: Option<i32>,
    /// The warnings of its summary (the run's and the analysis's; none:
    /// left out).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// `sweep_report.json`: what happened to every variant.
#[derive(Clone, Debug, Serialize)]
pub(crate) struct SweepReport {
    /// The sweep's name.
    pub sweep: String,
    /// The sweep file.
    pub file: String,
    /// Variants run at once: worker threads, or MPI ranks.
    pub jobs: usize,
    /// The MPI ranks (MPI sweeps only; each ran one variant at a time).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mpi_ranks: Option<usize>,
    /// Variants in the sweep.
    pub variants: usize,
    /// Run now to their end.
    pub finished: usize,
    /// Finished earlier, skipped.
    pub skipped: usize,
    /// Failed (bad value, diverged, I/O, a panic).
    pub failed: usize,
    /// Stopped by Ctrl-C or SIGTERM, or not started because of it: the
    /// same command runs them.
    pub interrupted: usize,
    /// Wall time of this sweep (s).
    pub wall_time_s: f64,
    /// Every variant.
    pub outcomes: Vec<VariantReport>,
}

/// Whether the folder `dir` holds a finished run of the scenario `text`.
fn already_done(dir: &Path, text: &str) -> bool {
    let same = std::fs::read_to_string(dir.join(VARIANT_SCENARIO)).is_ok_and(|t| t == text);
    same && sabo_sweep::aggregate::read_summary(dir).is_some_and(|s| sabo_sweep::aggregate::is_finished(&s))
}

/// Prepares a variant's folder: writes its scenario file (when it has
/// one); returns whether it is already done.
fn prepare(out: &Path, v: &Variant) -> Result<bool, String> {
    let path = out.join(&v.folder);
    std::fs::create_dir_all(&path).map_err(|e| format!("cannot create {}: {e}", path.display()))?;
    let Some(text) = &v.scenario else {
        return Ok(false);
    };
    if already_done(&path, text) {
        // Killed after its summary, before its exit: its lock is stale.
        crate::lock::clear_stale(&path);
        return Ok(true);
    }
    ResultsDir::open(&path)
        .write_atomic(VARIANT_SCENARIO, text.as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.join(VARIANT_SCENARIO).display()))?;
    Ok(false)
}

/// Runs the variant in `dir` (its scenario file written there) with the
/// runner's run function, on one thread.
pub(crate) fn run_variant(dir: &Path, registry: &LoadRegistry) -> Outcome {
    let args = RunArgs {
        scenario: Some(dir.join(VARIANT_SCENARIO)),
        out: Some(dir.to_path_buf()),
        threads: Some(1),
        no_progress: true,
        seeds: None,
        jobs: None,
    };
    // A panic inside the run (a bug, or a program's own load) fails this
    // variant alone: the other variants run on, and under MPI the rank
    // reports it to rank 0 like any failure instead of ending the job. The
    // run's folder lock is released as the panic unwinds.
    let run = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| run_command::run_with(&args, registry)));
    match run {
        Ok(Ok(_)) => Outcome::Finished,
        Ok(Err(Failure::Interrupted(_))) => Outcome::Interrupted,
        Ok(Err(e)) => Outcome::Failed(e.to_string()),
        Err(panic) => {
            crate::logging::set_active_bar(None);
            Outcome::Failed(format!("the run panicked: {}", panic_message(panic.as_ref())))
        }
    }
}

/// The message of a panic's payload.
pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "(no message)".into())
}

/// The results folder of the sweep: `--out`, or `results/NAME/`.
fn out_dir(args: &SweepArgs, name: &str) -> PathBuf {
    args.out.clone().unwrap_or_else(|| PathBuf::from("results").join(name))
}

/// A sweep planned and its folders prepared, before any variant runs.
pub(crate) struct Planned {
    /// The sweep's variants.
    pub sweep: Sweep,
    /// Its results folder.
    pub out: PathBuf,
    /// The outcomes known before running (failed to prepare, a bad
    /// value, finished earlier), by variant.
    pub outcomes: Vec<Option<Outcome>>,
    /// The variants to run, in order.
    pub todo: Vec<usize>,
    /// When the sweep started.
    pub started: Instant,
    /// The lock of the results folder, held until the sweep is finished.
    pub lock: crate::lock::FolderLock,
}

/// Reads and plans the sweep file, creates its results folder and every
/// variant's folder with its scenario file; sorts out the variants that
/// need no run.
pub(crate) fn plan(args: &SweepArgs, registry: &LoadRegistry) -> Result<Planned, (u8, String)> {
    let started = Instant::now();
    let bad = |e: String| (exit::BAD_INPUT, e);
    let def = sabo_sweep::plan::read(&args.sweep).map_err(bad)?;
    let out = out_dir(args, &def.name);
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    let sweep = sabo_sweep::plan::plan(&args.sweep, def, &out, &options).map_err(bad)?;
    // A figure of a result no variant can have is refused before any runs.
    sabo_sweep::plan::check_figures(&sweep).map_err(bad)?;
    prepare_all(sweep, out, started)
}

/// Creates the results folder `out` of the planned `sweep` (a sweep's or
/// an ensemble's) and every variant's folder with its scenario file;
/// sorts out the variants that need no run.
pub(crate) fn prepare_all(sweep: Sweep, out: PathBuf, started: Instant) -> Result<Planned, (u8, String)> {
    std::fs::create_dir_all(&out).map_err(|e| {
        (
            exit::RUNTIME,
            format!("cannot create the sweep folder {}: {e}", out.display()),
        )
    })?;
    let lock = crate::lock::FolderLock::acquire(&out).map_err(|e| (e.code(), e.to_string()))?;
    let mut outcomes: Vec<Option<Outcome>> = vec![None; sweep.variants.len()];
    let mut todo = Vec::new();
    for (k, v) in sweep.variants.iter().enumerate() {
        match (prepare(&out, v), &v.error) {
            (Err(e), _) => outcomes[k] = Some(Outcome::Failed(e)),
            (Ok(_), Some(e)) => outcomes[k] = Some(Outcome::Failed(e.clone())),
            (Ok(true), None) => outcomes[k] = Some(Outcome::Skipped),
            (Ok(false), None) => todo.push(k),
        }
    }
    Ok(Planned {
        sweep,
        out,
        outcomes,
        todo,
        started,
        lock,
    })
}

impl Planned {
    /// The folder of variant `k`.
    pub(crate) fn variant_dir(&self, k: usize) -> PathBuf {
        self.out.join(&self.sweep.variants[k].folder)
    }

    /// Logs what is about to run on `workers`.
    pub(crate) fn log_start(&self, workers: &str) {
        tracing::info!(
            "sweep {}: {} variants, {} to run on {workers}, {} done earlier; results in {}",
            self.sweep.def.name,
            self.sweep.variants.len(),
            self.todo.len(),
            self.outcomes.iter().filter(|o| **o == Some(Outcome::Skipped)).count(),
            self.out.display()
        );
    }
}

/// The sweep on this machine's cores: `--jobs N` worker threads.
pub fn sweep_local(args: &SweepArgs, registry: &LoadRegistry) -> Result<u8, (u8, String)> {
    run_local(plan(args, registry)?, args.jobs, args.no_progress, registry)
}

/// Runs `planned`'s variants (a sweep's or an ensemble's) on `jobs`
/// worker threads (default: all cores), then writes the aggregate.
pub(crate) fn run_local(
    planned: Planned,
    jobs: Option<u32>,
    no_progress: bool,
    registry: &LoadRegistry,
) -> Result<u8, (u8, String)> {
    let jobs = jobs
        .map(|j| j as usize)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()))
        .min(planned.todo.len())
        .max(1);
    planned.log_start(&format!("{jobs} worker(s)"));
    let board = Board::new(&planned, no_progress, false);
    run_pool(&board, jobs, registry, None, |_| {});
    let ran = board.into_ran();
    finish(planned, ran, jobs, None)
}

/// One variant run in this sweep.
pub(crate) struct Ran {
    /// The variant's index.
    pub variant: usize,
    /// How it went.
    pub outcome: Outcome,
    /// The MPI rank that ran it (MPI sweeps).
    pub rank: Option<i32>,
}

/// The variants left to run, handed out one at a time to whoever frees up
/// (a worker thread, or an MPI rank through rank 0), and what came of
/// them, with the sweep's one progress bar.
pub(crate) struct Board<'a> {
    planned: &'a Planned,
    next: AtomicUsize,
    stop: AtomicBool,
    failed: AtomicUsize,
    ran: Mutex<Vec<Ran>>,
    bar: ProgressBar,
    /// Log a line per variant (where no bar can be drawn: under mpirun).
    log_each: bool,
}

impl<'a> Board<'a> {
    /// The board of `planned`'s variants to run, its progress bar drawn
    /// unless `no_progress`; `log_each`: a log line per variant run.
    pub(crate) fn new(planned: &'a Planned, no_progress: bool, log_each: bool) -> Self {
        let target = if no_progress {
            ProgressDrawTarget::hidden()
        } else {
            ProgressDrawTarget::stderr_with_hz(DRAW_HZ)
        };
        let bar = ProgressBar::with_draw_target(Some(planned.todo.len() as u64), target);
        let style = ProgressStyle::with_template("{spinner} [{elapsed_precise}] [{bar:24}] {pos}/{len} variants {msg}")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
        bar.set_style(style);
        if !bar.is_hidden() {
            crate::logging::set_active_bar(Some(bar.clone()));
        }
        Self {
            planned,
            next: AtomicUsize::new(0),
            stop: AtomicBool::new(false),
            failed: AtomicUsize::new(0),
            ran: Mutex::new(Vec::with_capacity(planned.todo.len())),
            bar,
            log_each,
        }
    }

    /// The sweep.
    pub(crate) fn planned(&self) -> &Planned {
        self.planned
    }

    /// The next variant to run, `None` when all are handed out or the
    /// sweep was interrupted.
    pub(crate) fn take(&self) -> Option<usize> {
        if self.stop.load(Ordering::Relaxed) {
            return None;
        }
        self.planned
            .todo
            .get(self.next.fetch_add(1, Ordering::Relaxed))
            .copied()
    }

    /// Records how variant `k` went (run by MPI rank `rank`); an
    /// interrupted run stops the handing out of new ones.
    pub(crate) fn record(&self, k: usize, outcome: Outcome, rank: Option<i32>) {
        let Some(v) = self.planned.sweep.variants.get(k) else {
            tracing::error!("a result for variant {k}, which the sweep does not have: ignored");
            return;
        };
        match &outcome {
            Outcome::Interrupted => self.stop.store(true, Ordering::Relaxed),
            Outcome::Failed(_) => {
                self.failed.fetch_add(1, Ordering::Relaxed);
            }
            _ => {}
        }
        let failed = self.failed.load(Ordering::Relaxed);
        self.bar.set_message(format!("({failed} failed), last {}", v.folder));
        self.bar.inc(1);
        if self.log_each {
            let by = rank.map_or_else(String::new, |r| format!(" on rank {r}"));
            let how = match &outcome {
                Outcome::Failed(why) => format!("FAILED: {why}"),
                o => format!("{o:?}").to_lowercase(),
            };
            tracing::info!(
                "{} ({}) {how}{by} [{}/{} run, {failed} failed]",
                v.folder,
                v.describe(),
                self.bar.position(),
                self.planned.todo.len()
            );
        }
        if let Ok(mut r) = self.ran.lock() {
            r.push(Ran {
                variant: k,
                outcome,
                rank,
            });
        }
    }

    /// The variants run, the progress bar taken down.
    pub(crate) fn into_ran(self) -> Vec<Ran> {
        self.bar.finish_and_clear();
        crate::logging::set_active_bar(None);
        self.ran.into_inner().unwrap_or_default()
    }
}

/// Runs the board's variants on `jobs` worker threads (each taking the
/// next variant as it frees up; `rank`: this process's MPI rank), while
/// `serve` runs on the calling thread (rank 0 of an MPI sweep hands
/// variants out to the other ranks there). Returns when all are done.
pub(crate) fn run_pool(
    board: &Board,
    jobs: usize,
    registry: &LoadRegistry,
    rank: Option<i32>,
    serve: impl FnOnce(&Board),
) {
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                while let Some(k) = board.take() {
                    let dir = board.planned().variant_dir(k);
                    board.record(k, run_variant(&dir, registry), rank);
                }
            });
        }
        serve(board);
    });
}

/// The sweep's one-line account: `NAME: N variants: ... finished now, ...
/// failed[, K interrupted], in T s on ON`; an interrupted sweep says so
/// first.
pub(crate) fn summary_line(report: &SweepReport, what: &str, on: &str) -> String {
    let stopped = if report.interrupted > 0 {
        format!(", {} interrupted", report.interrupted)
    } else {
        String::new()
    };
    let head = if report.interrupted > 0 {
        format!("{} (INTERRUPTED)", report.sweep)
    } else {
        report.sweep.clone()
    };
    format!(
        "{head}: {} {what}: {} finished now, {} finished earlier, {} failed{stopped}, in {:.1} s on {on}",
        report.variants, report.finished, report.skipped, report.failed, report.wall_time_s
    )
}

/// Writes the aggregate and the sweep report of `planned` after the runs
/// `ran` (`jobs` at once; `mpi_ranks` under MPI), prints the summary;
/// returns the exit code.
pub(crate) fn finish(
    planned: Planned,
    ran: Vec<Ran>,
    jobs: usize,
    mpi_ranks: Option<usize>,
) -> Result<u8, (u8, String)> {
    let Planned {
        sweep,
        out,
        mut outcomes,
        started,
        lock: _lock,
        ..
    } = planned;
    let n = sweep.variants.len();
    let mut ranks: Vec<Option<i32>> = vec![None; n];
    for r in ran {
        outcomes[r.variant] = Some(r.outcome);
        ranks[r.variant] = r.rank;
    }
    let interrupted = outcomes.iter().any(|o| matches!(o, None | Some(Outcome::Interrupted)));
    let outcomes: Vec<Outcome> = outcomes.into_iter().map(|o| o.unwrap_or(Outcome::NotStarted)).collect();
    let files = sabo_sweep::aggregate::write(&sweep, &out).map_err(|e| (exit::RUNTIME, e))?;
    let report = SweepReport {
        sweep: sweep.def.name.clone(),
        file: sweep.file.display().to_string(),
        jobs,
        mpi_ranks,
        variants: n,
        finished: outcomes.iter().filter(|o| **o == Outcome::Finished).count(),
        skipped: outcomes.iter().filter(|o| **o == Outcome::Skipped).count(),
        failed: outcomes.iter().filter(|o| matches!(o, Outcome::Failed(_))).count(),
        interrupted: outcomes
            .iter()
            .filter(|o| matches!(o, Outcome::Interrupted | Outcome::NotStarted))
            .count(),
        wall_time_s: started.elapsed().as_secs_f64(),
        outcomes: sweep
            .variants
            .iter()
            .zip(&outcomes)
            .zip(&ranks)
            .map(|((v, o), rank)| VariantReport {
                folder: v.folder.clone(),
                settings: v.describe(),
                outcome: o.clone(),
                rank: *rank,
                warnings: sabo_sweep::aggregate::read_summary(&out.join(&v.folder))
                    .map(|s| sabo_sweep::aggregate::summary_warnings(&s))
                    .unwrap_or_default(),
            })
            .collect(),
    };
    let json = serde_json::to_string_pretty(&report).unwrap_or_default();
    let report_file = match sweep.kind {
        Kind::Sweep => SWEEP_REPORT,
        Kind::Ensemble => sabo_sweep::ensemble::ENSEMBLE_REPORT,
    };
    ResultsDir::open(&out)
        .write_atomic(report_file, json.as_bytes())
        .map_err(|e| {
            (
                exit::RUNTIME,
                format!("cannot write {}: {e}", out.join(report_file).display()),
            )
        })?;
    let on = match mpi_ranks {
        Some(k) => format!("{k} MPI rank(s)"),
        None => format!("{jobs} worker(s)"),
    };
    let what = match sweep.kind {
        Kind::Sweep => "variants",
        Kind::Ensemble => "members",
    };
    println!("{}", summary_line(&report, what, &on));
    if interrupted {
        println!(
            "  INTERRUPTED: {} {what} stopped or not started; the same command runs them (finished ones are \
             skipped)",
            report.interrupted
        );
    }
    for (v, o) in sweep.variants.iter().zip(&outcomes) {
        if let Outcome::Failed(why) = o {
            println!("  FAILED {} ({}): {why}", v.folder, v.describe());
        }
    }
    for f in &files {
        println!("  wrote {}", out.join(f).display());
    }
    println!("  report: {}", out.join(report_file).display());
    if sweep.kind == Kind::Ensemble {
        crate::ensemble_console::print_statistics(&sweep, &out);
    }
    Ok(if interrupted {
        exit::INTERRUPTED
    } else if sweep.variants.iter().any(|v| v.error.is_some()) {
        exit::BAD_INPUT
    } else if report.failed > 0 {
        exit::RUNTIME
    } else {
        exit::OK
    })
}
