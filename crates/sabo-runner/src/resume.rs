//! `sabo resume DIR`: continue a run from the newest valid checkpoint in
//! its results folder, to the same results, bit for bit, as a run that was
//! never stopped (the runner's own section of a checkpoint is
//! [`crate::runner_state::RunnerState`]).
//!
//! The world is rebuilt from the folder's `scenario.resolved.ron` (the
//! same particles, walls and settings), then the checkpoint overwrites its
//! state. Checkpoints that are truncated or corrupt are skipped with a
//! message naming them and why; without any valid one the run starts again
//! from t = 0.

use std::path::{Path, PathBuf};

use sabo_report::ResultsDir;
use sabo_report::history::WallHistory;
use sabo_report::results_dir::{VTK_DIR, remove_temporaries};
use sabo_scenario::LoadOptions;
use sabo_scenario::loads::LoadRegistry;

use crate::checkpoint_files::{self, CHECKPOINT_DIR};
use crate::cli::{ResumeArgs, RunArgs};
use crate::driver::{self, Report, Session};
use crate::failure::Failure;
use crate::output::{RESOLVED, RunStatus};
use crate::run_command;
use crate::runner_state::{HISTORY_SECTION, RUNNER_SECTION, RunnerState};

/// `sabo resume DIR` with the program's own loads `registry`.
pub fn resume_with(args: &ResumeArgs, registry: &LoadRegistry) -> Result<Report, Failure> {
    let path = &args.dir;
    let resolved = path.join(RESOLVED);
    if !resolved.is_file() {
        return Err(Failure::NotAResultsFolder(path.clone()));
    }
    // Locked before anything in it is touched; released when this returns.
    let _lock = crate::lock::FolderLock::acquire(path)?;
    let dir = ResultsDir::open(path);
    if let Ok(meta) = sabo_report::read_meta(&dir)
        && meta.info.status == RunStatus::Finished
    {
        return Err(Failure::AlreadyFinished(path.clone()));
    }
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    let loaded = sabo_scenario::load_file_with(&resolved, &options).map_err(Failure::Scenario)?;
    let io = |e: std::io::Error| Failure::io("cannot tidy the results folder", path, e);
    for d in [path.clone(), path.join(VTK_DIR), path.join(CHECKPOINT_DIR)] {
        remove_temporaries(&d).map_err(io)?;
    }
    let found = checkpoint_files::newest_valid(path, |file, why| {
        tracing::warn!("skipping checkpoint {}: {why}", file.display());
    })
    .map_err(|e| Failure::io("cannot list the checkpoints in", path, e))?;
    let Some((file, checkpoint)) = found else {
        tracing::warn!(
            "no valid checkpoint in {}: running {} again from t = 0",
            path.join(CHECKPOINT_DIR).display(),
            resolved.display()
        );
        let again = RunArgs {
            scenario: Some(resolved),
            out: Some(path.clone()),
            threads: args.threads,
            no_progress: args.no_progress,
            seeds: None,
            jobs: None,
        };
        return run_command::run_with(&again, registry);
    };
    let mut state = checkpoint
        .get(RUNNER_SECTION)
        .ok_or_else(|| format!("no `{RUNNER_SECTION}` section"))
        .and_then(RunnerState::from_bytes)
        .map_err(|why| bad_checkpoint(&file, why))?;
    // The history up to the checkpoint (a checkpoint without the section,
    // of an older sabo, resumes with the history from here on).
    let names: Vec<String> = loaded.walls.iter().map(|w| w.name.clone()).collect();
    state.history = match checkpoint.get(HISTORY_SECTION) {
        Some(bytes) => WallHistory::from_bytes(bytes, names).map_err(|why| bad_checkpoint(&file, why))?,
        None => WallHistory::new(names),
    };
    let mut sim = run_command::build(&loaded, registry, args.threads)?;
    // A load kind without a checkpoint section loses the loads switched on
    // before the checkpoint (the rebuilt world has only the scenario's).
    for (label, load) in sabo_scenario::loads::labelled(&loaded.scenario) {
        if !sim.has_checkpoint_part(load.kind()) {
            tracing::warn!(
                "{label} is a load of kind `{}`, which saves no checkpoint section of that name \
                 (Simulation::add_load_checkpoint): it resumes exactly only if it keeps its state elsewhere",
                load.kind()
            );
        }
    }
    sim.restore(&checkpoint)
        .map_err(|e| bad_checkpoint(&file, e.to_string()))?;
    let t = sim.time();
    tracing::info!(
        "resuming {} from {} (t = {} s, step {})",
        loaded.scenario.name,
        file.display(),
        t.time,
        t.step
    );
    let session = Session {
        loaded: &loaded,
        registry,
        dir,
        dir_path: PathBuf::from(path),
        no_progress: args.no_progress,
        threads: args.threads,
    };
    driver::drive(&session, sim, state)
}

/// The checkpoint `file` read does not restore, as `why` says.
fn bad_checkpoint(file: &Path, why: String) -> Failure {
    Failure::BadCheckpoint {
        file: file.to_path_buf(),
        why,
    }
}
