//! `sabo run SCENARIO --seeds N` (or a scenario's `ensemble: (seeds: N)`):
//! the scenario run once per seed ([`sabo_sweep::ensemble`]), `--jobs`
//! members at once on the sweep's worker pool, each in
//! `DIR/seed-<s>/`, then `ensemble.json`, `ensemble.csv`,
//! `ensemble_seeds.csv`, the bands and K by seed, and the statistics on
//! the console. Resumable as a sweep is: the same command again runs only
//! the members without a finished summary of the same scenario.

use std::path::PathBuf;
use std::time::Instant;

use sabo_scenario::LoadOptions;
use sabo_scenario::loads::LoadRegistry;
use sabo_sweep::Sweep;

use crate::cli::RunArgs;
use crate::exit;
use crate::output::ResultsDir;
use crate::run_command::{EXAMPLE1, EXAMPLE1_NAME};
use crate::sweep::{Board, prepare_all, run_local, run_pool};

pub use sabo_sweep::ensemble::ENSEMBLE_REPORT;

/// The scenario's text and its name in messages: the file's, or the
/// built-in Example 1's.
fn source(args: &RunArgs) -> Result<(String, String), String> {
    match &args.scenario {
        Some(p) => std::fs::read_to_string(p)
            .map(|s| (s, p.display().to_string()))
            .map_err(|e| format!("{}: cannot read the scenario: {e}", p.display())),
        None => Ok((EXAMPLE1.to_string(), EXAMPLE1_NAME.to_string())),
    }
}

/// How many members `sabo run` runs: `--seeds`, else the scenario's
/// `ensemble.seeds`; `None` for one plain run (also when the scenario
/// cannot be read or parsed: the plain run reports why).
pub fn members(args: &RunArgs) -> Option<u32> {
    if let Some(n) = args.seeds {
        return (n > 1).then_some(n);
    }
    let (src, file) = source(args).ok()?;
    let (s, _) = sabo_scenario::parse_str(&src, &file).ok()?;
    s.ensemble.map(|e| e.seeds).filter(|&n| n > 1)
}

/// Runs the ensemble of `n` members of `args`' scenario with the
/// program's own loads `registry`; returns the exit code (0 every member
/// finished, 2 bad input, 1 a member failed at run time, 130
/// interrupted).
pub fn run(args: &RunArgs, n: u32, registry: &LoadRegistry) -> u8 {
    match run_members(args, n, registry) {
        Ok(code) => code,
        Err((code, e)) => {
            eprintln!("{e}");
            code
        }
    }
}

fn run_members(args: &RunArgs, n: u32, registry: &LoadRegistry) -> Result<u8, (u8, String)> {
    let started = Instant::now();
    if let Some(launch) = crate::mpi_launch::launched_ranks() {
        return Err((
            exit::BAD_INPUT,
            format!(
                "sabo run --seeds: started as one of {} ranks ({}={}); an ensemble runs on this machine's cores \
                 (--jobs). Over MPI ranks, run a sweep file with `replicates` (docs/sweeps.md) instead",
                launch.ranks, launch.variable, launch.ranks
            ),
        ));
    }
    let (src, file) = source(args).map_err(|e| (exit::BAD_INPUT, e))?;
    let name = sabo_scenario::parse_str(&src, &file)
        .map_err(|e| (e.exit_code(), e.to_string()))?
        .0
        .name;
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("results").join(&name));
    // A plain run's files in the folder would be read as this ensemble's.
    ResultsDir::prepare(&out).map_err(|e| {
        (
            exit::RUNTIME,
            format!("cannot prepare the results folder {}: {e}", out.display()),
        )
    })?;
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    let sweep = sabo_sweep::ensemble::plan(&src, &file, n, &out, &options).map_err(|e| (exit::BAD_INPUT, e))?;
    let planned = prepare_all(sweep, out, started)?;
    run_local(planned, args.jobs, args.no_progress, registry)
}

/// One ensemble of [`run_many`]: the scenario's text, its name in
/// messages, the members and the ensemble's results folder.
#[derive(Clone, Debug)]
pub struct EnsembleSpec {
    /// The scenario file's text.
    pub source: String,
    /// Its name in messages (a path).
    pub file: String,
    /// How many members.
    pub seeds: u32,
    /// The ensemble's results folder (`seed-<s>/` under it).
    pub out: PathBuf,
}

/// A finished [`run_many`] ensemble: its plan (for
/// [`sabo_sweep::ensemble::summarise`]) and folder, and the members that
/// failed, with why.
#[derive(Debug)]
pub struct EnsembleDone {
    /// The ensemble as planned.
    pub sweep: Sweep,
    /// Its results folder.
    pub out: PathBuf,
    /// `(member folder, why)` of every member that did not finish.
    pub failures: Vec<(String, String)>,
}

/// Runs several ensembles as one pool of `jobs` workers (every member of
/// every ensemble handed out in order as a worker frees up, so no core
/// idles between ensembles), without progress bar or console output,
/// then writes each ensemble's files in its folder. For the
/// verification's many small ensembles. An error: an ensemble could not
/// be planned or a folder not prepared.
pub fn run_many(specs: &[EnsembleSpec], jobs: usize, registry: &LoadRegistry) -> Result<Vec<EnsembleDone>, String> {
    let started = Instant::now();
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    let mut subs = Vec::new();
    for spec in specs {
        ResultsDir::prepare(&spec.out)
            .map_err(|e| format!("cannot prepare the results folder {}: {e}", spec.out.display()))?;
        let sweep = sabo_sweep::ensemble::plan(&spec.source, &spec.file, spec.seeds, &spec.out, &options)?;
        subs.push(sweep);
    }
    // One plan of every member: each folder as the path of its own
    // ensemble's (a joined absolute or relative path replaces nothing).
    let mut all = subs.first().cloned().ok_or("no ensemble to run")?;
    all.variants = subs
        .iter()
        .zip(specs)
        .flat_map(|(s, spec)| {
            s.variants.iter().map(move |v| {
                let mut v = v.clone();
                v.folder = spec.out.join(&v.folder).display().to_string();
                v
            })
        })
        .enumerate()
        .map(|(k, mut v)| {
            v.index = k;
            v
        })
        .collect();
    let planned = prepare_all(all, PathBuf::new(), started).map_err(|(_, e)| e)?;
    let workers = jobs.min(planned.todo.len()).max(1);
    let board = Board::new(&planned, true, false);
    run_pool(&board, workers, registry, None, |_| {});
    let ran = board.into_ran();
    let mut why: Vec<Option<String>> = planned
        .outcomes
        .iter()
        .map(|o| match o {
            Some(crate::sweep::Outcome::Failed(e)) => Some(e.clone()),
            _ => None,
        })
        .collect();
    for r in ran {
        match r.outcome {
            crate::sweep::Outcome::Failed(e) => why[r.variant] = Some(e),
            crate::sweep::Outcome::Interrupted => why[r.variant] = Some("interrupted".into()),
            _ => {}
        }
    }
    let mut done = Vec::new();
    let mut k = 0;
    for (sweep, spec) in subs.into_iter().zip(specs) {
        let failures = sweep
            .variants
            .iter()
            .filter_map(|v| {
                let w = why[k].take();
                k += 1;
                w.map(|w| (v.folder.clone(), w))
            })
            .collect();
        sabo_sweep::ensemble::write(&sweep, &spec.out)?;
        done.push(EnsembleDone {
            sweep,
            out: spec.out.clone(),
            failures,
        });
    }
    Ok(done)
}
