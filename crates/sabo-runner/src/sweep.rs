//! `sabo sweep SWEEP.ron [--out DIR] [--jobs N]`: every variant of a
//! parameter sweep ([`sabo_sweep`]) run by the runner's own
//! [`run::run_with`], each in its own folder `DIR/vNNN/` with its scenario
//! file, `N` at once (a pool of `N` worker threads, each running one
//! variant at a time on one thread of its own), one progress bar for the
//! whole sweep; then the aggregate `DIR/sweep.csv`, the design charts and
//! `DIR/sweep_report.json`.
//!
//! Resumable: a variant whose folder holds a finished `summary.json` for
//! the same scenario text is skipped; any other (never run, killed,
//! interrupted, failed, or changed since) runs again from the start. A
//! failing variant does not stop the others; the report lists every
//! failure and why, and the exit code is non-zero if any failed.

use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sabo_scenario::LoadOptions;
use sabo_scenario::loads::LoadRegistry;
use sabo_sweep::plan::Variant;
use sabo_sweep::{Sweep, VARIANT_SCENARIO};
use serde::Serialize;

use crate::cli::{RunArgs, SweepArgs};
use crate::exit;
use crate::output::ResultsDir;
use crate::run::{self, Failure};

/// Redraws of the sweep's progress bar a second.
const DRAW_HZ: u8 = 10;

/// The sweep report's file name.
pub const SWEEP_REPORT: &str = "sweep_report.json";

/// How a variant went in this sweep.
#[derive(Clone, Debug, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Outcome {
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
pub struct VariantReport {
    /// The variant's folder.
    pub folder: String,
    /// Its axis values.
    pub settings: String,
    /// How it went.
    pub outcome: Outcome,
}

/// `sweep_report.json`: what happened to every variant.
#[derive(Clone, Debug, Serialize)]
pub struct SweepReport {
    /// The sweep's name.
    pub sweep: String,
    /// The sweep file.
    pub file: String,
    /// Worker threads used.
    pub jobs: usize,
    /// Variants in the sweep.
    pub variants: usize,
    /// Run now to their end.
    pub finished: usize,
    /// Finished earlier, skipped.
    pub skipped: usize,
    /// Failed (bad value, diverged, I/O).
    pub failed: usize,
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
        return Ok(true);
    }
    ResultsDir::open(&path)
        .write_atomic(VARIANT_SCENARIO, text.as_bytes())
        .map_err(|e| format!("cannot write {}: {e}", path.join(VARIANT_SCENARIO).display()))?;
    Ok(false)
}

/// Runs one variant with the runner's run function, on one thread.
fn run_variant(out: &Path, v: &Variant, registry: &LoadRegistry) -> Result<(), Failure> {
    let dir = out.join(&v.folder);
    let args = RunArgs {
        scenario: Some(dir.join(VARIANT_SCENARIO)),
        out: Some(dir),
        threads: Some(1),
        no_progress: true,
    };
    run::run_with(&args, registry).map(|_| ())
}

/// The results folder of the sweep: `--out`, or `results/NAME/`.
fn out_dir(args: &SweepArgs, name: &str) -> PathBuf {
    args.out.clone().unwrap_or_else(|| PathBuf::from("results").join(name))
}

/// `sabo sweep`: plans, runs and aggregates; returns the exit code (0 all
/// finished, 2 a bad sweep file or a variant with a bad value, 1 a
/// variant failed at run time, 130 interrupted).
pub fn sweep(args: &SweepArgs, registry: &LoadRegistry) -> u8 {
    match sweep_inner(args, registry) {
        Ok(code) => code,
        Err((code, e)) => {
            eprintln!("{e}");
            code
        }
    }
}

fn sweep_inner(args: &SweepArgs, registry: &LoadRegistry) -> Result<u8, (u8, String)> {
    let started = std::time::Instant::now();
    let bad = |e: String| (exit::BAD_INPUT, e);
    let def = sabo_sweep::plan::read(&args.sweep).map_err(bad)?;
    let out = out_dir(args, &def.name);
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    let sweep = sabo_sweep::plan::plan(&args.sweep, def, &out, &options).map_err(bad)?;
    std::fs::create_dir_all(&out).map_err(|e| {
        (
            exit::RUNTIME,
            format!("cannot create the sweep folder {}: {e}", out.display()),
        )
    })?;
    let n = sweep.variants.len();
    let mut outcomes: Vec<Option<Outcome>> = vec![None; n];
    let mut todo = Vec::new();
    for (k, v) in sweep.variants.iter().enumerate() {
        match (prepare(&out, v), &v.error) {
            (Err(e), _) => outcomes[k] = Some(Outcome::Failed(e)),
            (Ok(_), Some(e)) => outcomes[k] = Some(Outcome::Failed(e.clone())),
            (Ok(true), None) => outcomes[k] = Some(Outcome::Skipped),
            (Ok(false), None) => todo.push(k),
        }
    }
    let jobs = args
        .jobs
        .map(|j| j as usize)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |p| p.get()))
        .min(todo.len())
        .max(1);
    tracing::info!(
        "sweep {}: {n} variants, {} to run on {jobs} worker(s), {} done earlier; results in {}",
        sweep.def.name,
        todo.len(),
        outcomes.iter().filter(|o| **o == Some(Outcome::Skipped)).count(),
        out.display()
    );
    let ran = run_pool(&sweep, &out, &todo, jobs, registry, args.no_progress);
    for (k, o) in ran {
        outcomes[k] = Some(o);
    }
    let interrupted = outcomes.iter().any(|o| matches!(o, None | Some(Outcome::Interrupted)));
    let outcomes: Vec<Outcome> = outcomes.into_iter().map(|o| o.unwrap_or(Outcome::NotStarted)).collect();
    let files = sabo_sweep::aggregate::write(&sweep, &out).map_err(|e| (exit::RUNTIME, e))?;
    let report = SweepReport {
        sweep: sweep.def.name.clone(),
        file: sweep.file.display().to_string(),
        jobs,
        variants: n,
        finished: outcomes.iter().filter(|o| **o == Outcome::Finished).count(),
        skipped: outcomes.iter().filter(|o| **o == Outcome::Skipped).count(),
        failed: outcomes.iter().filter(|o| matches!(o, Outcome::Failed(_))).count(),
        wall_time_s: started.elapsed().as_secs_f64(),
        outcomes: sweep
            .variants
            .iter()
            .zip(&outcomes)
            .map(|(v, o)| VariantReport {
                folder: v.folder.clone(),
                settings: v.describe(),
                outcome: o.clone(),
            })
            .collect(),
    };
    let json = serde_json::to_string_pretty(&report).unwrap_or_default();
    ResultsDir::open(&out)
        .write_atomic(SWEEP_REPORT, json.as_bytes())
        .map_err(|e| {
            (
                exit::RUNTIME,
                format!("cannot write {}: {e}", out.join(SWEEP_REPORT).display()),
            )
        })?;
    println!(
        "{}: {n} variants: {} finished now, {} finished earlier, {} failed, in {:.1} s on {jobs} worker(s)",
        report.sweep, report.finished, report.skipped, report.failed, report.wall_time_s
    );
    for (v, o) in sweep.variants.iter().zip(&outcomes) {
        if let Outcome::Failed(why) = o {
            println!("  FAILED {} ({}): {why}", v.folder, v.describe());
        }
    }
    for f in &files {
        println!("  wrote {}", out.join(f).display());
    }
    println!("  report: {}", out.join(SWEEP_REPORT).display());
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

/// Runs the variants `todo` of `sweep` on `jobs` worker threads, each
/// taking the next variant as it frees up; stops taking new ones after an
/// interrupted run. Returns each run variant's outcome.
fn run_pool(
    sweep: &Sweep,
    out: &Path,
    todo: &[usize],
    jobs: usize,
    registry: &LoadRegistry,
    no_progress: bool,
) -> Vec<(usize, Outcome)> {
    let target = if no_progress {
        ProgressDrawTarget::hidden()
    } else {
        ProgressDrawTarget::stderr_with_hz(DRAW_HZ)
    };
    let bar = ProgressBar::with_draw_target(Some(todo.len() as u64), target);
    let style = ProgressStyle::with_template("{spinner} [{elapsed_precise}] [{bar:24}] {pos}/{len} variants {msg}")
        .unwrap_or_else(|_| ProgressStyle::default_bar())
        .progress_chars("=> ");
    bar.set_style(style);
    if !bar.is_hidden() {
        crate::logging::set_active_bar(Some(bar.clone()));
    }
    let next = AtomicUsize::new(0);
    let stop = AtomicBool::new(false);
    let failed = AtomicUsize::new(0);
    let results = Mutex::new(Vec::with_capacity(todo.len()));
    std::thread::scope(|scope| {
        for _ in 0..jobs {
            scope.spawn(|| {
                while !stop.load(Ordering::Relaxed) {
                    let Some(&k) = todo.get(next.fetch_add(1, Ordering::Relaxed)) else {
                        break;
                    };
                    let v = &sweep.variants[k];
                    let outcome = match run_variant(out, v, registry) {
                        Ok(()) => Outcome::Finished,
                        Err(Failure::Interrupted(_)) => {
                            stop.store(true, Ordering::Relaxed);
                            Outcome::Interrupted
                        }
                        Err(e) => {
                            failed.fetch_add(1, Ordering::Relaxed);
                            Outcome::Failed(e.to_string())
                        }
                    };
                    bar.set_message(format!(
                        "({} failed), last {}",
                        failed.load(Ordering::Relaxed),
                        v.folder
                    ));
                    bar.inc(1);
                    if let Ok(mut r) = results.lock() {
                        r.push((k, outcome));
                    }
                }
            });
        }
    });
    bar.finish_and_clear();
    crate::logging::set_active_bar(None);
    results.into_inner().unwrap_or_default()
}
