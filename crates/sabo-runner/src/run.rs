//! `sabo run`, `sabo check` and `sabo report`: load, run with progress
//! (and ParaView snapshots between steps), write results, and say how it
//! went, with the exit code of [`crate::exit`].

use std::path::{Path, PathBuf};
use std::time::Instant;

use sabo_core::{RunEnd, Simulation};
use sabo_scenario::loads::LoadRegistry;
use sabo_scenario::{LoadOptions, LoadedScenario, ScenarioError};

use sabo_report::RunState;
use sabo_report::history::{HistoryClock, HistoryRow, WallSample};
use sabo_report::vtk::VtkSeries;

use crate::checkpoint_files::{self, CheckpointClock};
use crate::cli::{CheckArgs, ReportArgs, RunArgs};
use crate::exit;
use crate::output::{self, ResultsDir, Timing};
use crate::progress::Progress;
use crate::runner_state::{HISTORY_SECTION, RUNNER_SECTION, RunnerState};
use crate::signals::StopRequest;
use crate::snapshot_writer::SnapshotWriter;
use crate::stages;

/// The paper's Example 1, built into the binary.
pub const EXAMPLE1: &str = include_str!("../../../scenarios/example1-179-circles.ron");
/// The name the built-in Example 1 has in messages.
pub const EXAMPLE1_NAME: &str = "<built-in scenarios/example1-179-circles.ron>";

/// Fault injection for the tests of panic isolation (a sweep's variant
/// that panics fails alone, locally and under MPI): a run whose scenario
/// is named as this variable says panics at its start, after taking its
/// folder's lock. Unset in any ordinary use.
pub const TEST_PANIC_VAR: &str = "SABO_TEST_PANIC";

/// Why a command failed, with its exit code.
#[derive(Debug)]
pub enum Failure {
    /// The scenario is bad or unreadable.
    Scenario(ScenarioError),
    /// A file could not be written or the world not built.
    Io(String),
    /// A numerical guard stopped the run.
    Diverged(String),
    /// Ctrl-C or SIGTERM stopped the run (a checkpoint was written).
    Interrupted(String),
    /// The results folder is locked by another run, or its lock could not
    /// be taken.
    Locked(crate::lock::LockError),
}

impl From<crate::lock::LockError> for Failure {
    fn from(e: crate::lock::LockError) -> Self {
        Failure::Locked(e)
    }
}

impl Failure {
    /// The process exit code.
    pub fn code(&self) -> u8 {
        match self {
            Failure::Scenario(e) => e.exit_code(),
            Failure::Io(_) | Failure::Diverged(_) => exit::RUNTIME,
            Failure::Interrupted(_) => exit::INTERRUPTED,
            Failure::Locked(e) => e.code(),
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Scenario(e) => write!(f, "{e}"),
            Failure::Io(s) | Failure::Diverged(s) | Failure::Interrupted(s) => f.write_str(s),
            Failure::Locked(e) => write!(f, "{e}"),
        }
    }
}

/// Loads the scenario at `path`, or the built-in Example 1, with the
/// program's own loads `registry`.
pub fn load(path: Option<&Path>, registry: &LoadRegistry) -> Result<LoadedScenario, ScenarioError> {
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    match path {
        Some(p) => sabo_scenario::load_file_with(p, &options),
        None => sabo_scenario::load_str_with(EXAMPLE1, EXAMPLE1_NAME, &options),
    }
}

/// What a finished run says.
#[derive(Debug)]
pub struct Report {
    /// The results folder.
    pub dir: PathBuf,
    /// The summary written.
    pub summary: output::Summary,
}

/// `sabo run` of the plain `sabo` binary (no loads of its own): see
/// [`run_with`].
pub fn run(args: &RunArgs) -> Result<Report, Failure> {
    run_with(args, &LoadRegistry::new())
}

/// `sabo run` with the program's own loads `registry`: the stages in
/// order (one without `stages`), each to its end condition, with its
/// results in its own folder (staged runs), then the run's results.
pub fn run_with(args: &RunArgs, registry: &LoadRegistry) -> Result<Report, Failure> {
    let loaded = load(args.scenario.as_deref(), registry).map_err(Failure::Scenario)?;
    let s = &loaded.scenario;
    let dir_path = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(&s.name));
    let prepare_err =
        |e: std::io::Error| Failure::Io(format!("cannot prepare the results folder {}: {e}", dir_path.display()));
    // Locked before anything in it is touched; released when this returns.
    let _lock = crate::lock::FolderLock::acquire(&dir_path)?;
    if std::env::var(TEST_PANIC_VAR).is_ok_and(|n| n == s.name) {
        panic!(
            "{TEST_PANIC_VAR}: the run of `{}` panics here, as the variable asks",
            s.name
        );
    }
    let dir = ResultsDir::prepare(&dir_path).map_err(prepare_err)?;
    checkpoint_files::clear(&dir_path).map_err(prepare_err)?;
    dir.write_atomic(output::RESOLVED, sabo_scenario::to_ron_string(s).as_bytes())
        .map_err(|e| io_failure(&dir_path, output::RESOLVED, e))?;
    tracing::info!(
        "{}: {}, {}, dt = {:e} s ({:.3} of the critical step), {} stage(s); results in {}",
        s.name,
        particles(loaded.particles.len()),
        plural(loaded.walls.len(), "wall"),
        s.time.dt.si(),
        s.time.dt.si() / loaded.critical_time_step,
        stages::plan(s).len(),
        dir_path.display()
    );
    let mut sim = build(&loaded, registry, args.threads)?;
    let mut vtk = s.output.vtk_interval.map(|i| VtkSeries::new(i.si()));
    if let Some(series) = vtk.as_mut() {
        series
            .write(
                &dir,
                &RunState::from_simulation(&mut sim),
                &output::walls(&loaded.walls),
            )
            .map_err(|e| io_failure(&dir_path, "a ParaView snapshot", e))?;
    }
    let session = Session {
        loaded: &loaded,
        registry,
        dir,
        dir_path,
        no_progress: args.no_progress,
        threads: args.threads,
    };
    drive(&session, sim, RunnerState::start(loaded.file.clone(), vtk))
}

/// The world of `loaded` with the plugins of the load kinds it uses, on
/// `threads` threads.
pub fn build(loaded: &LoadedScenario, registry: &LoadRegistry, threads: Option<u32>) -> Result<Simulation, Failure> {
    let mut sim = loaded
        .simulation(threads.map(|n| n as usize))
        .map_err(|e| Failure::Io(format!("cannot build the world: {e}")))?;
    sabo_scenario::loads::add_load_plugins(&loaded.scenario, registry, &mut sim);
    // A program's load left unordered against another (both adding to
    // `Force`) would make the results depend on the executor's order: a
    // program error, refused before the first step.
    sim.check_system_order().map_err(|e| {
        Failure::Io(format!(
            "cannot build the world: systems of this program's loads are not ordered (sabo_core::BoundaryLoads \
             says how): {e}"
        ))
    })?;
    Ok(sim)
}

/// A failure to write `what` in the results folder `dir`.
fn io_failure(dir: &Path, what: &str, e: std::io::Error) -> Failure {
    Failure::Io(format!("cannot write {what} in {}: {e}{}", dir.display(), io_hint(&e)))
}

/// What to do about an I/O error, where there is something to say.
fn io_hint(e: &std::io::Error) -> &'static str {
    use std::io::ErrorKind as K;
    match e.kind() {
        K::StorageFull | K::FileTooLarge | K::QuotaExceeded => {
            " (the disk or a file-size limit is full: free space, then `sabo resume` the folder to continue from \
             its last checkpoint)"
        }
        K::PermissionDenied | K::ReadOnlyFilesystem => " (the folder is not writable: choose another with --out)",
        _ => "",
    }
}

/// What a run (started or resumed) works with.
pub struct Session<'a> {
    /// The scenario.
    pub loaded: &'a LoadedScenario,
    /// The program's own loads.
    pub registry: &'a LoadRegistry,
    /// The results folder.
    pub dir: ResultsDir,
    /// Its path, for messages.
    pub dir_path: PathBuf,
    /// Hide the progress bar.
    pub no_progress: bool,
    /// Worker threads asked for (`--threads`); with one, the ParaView
    /// snapshots and the figures are written on the stepping thread.
    pub threads: Option<u32>,
}

/// Writes a checkpoint of `sim` and `state` now, keeping the scenario's
/// number of them; returns its name.
fn save_checkpoint(session: &Session, sim: &mut Simulation, state: &mut RunnerState) -> Result<String, Failure> {
    let step = sim.time().step;
    let mut c = sim
        .checkpoint()
        .map_err(|e| Failure::Io(format!("cannot take a checkpoint at step {step}: {e}")))?;
    c.insert(RUNNER_SECTION, state.to_bytes());
    c.insert(HISTORY_SECTION, state.history.to_bytes());
    let keep = session.loaded.scenario.checkpoint.keep as usize;
    checkpoint_files::write(&session.dir, step, &c, keep).map_err(|e| {
        let last = checkpoint_files::list(&session.dir_path)
            .ok()
            .and_then(|l| l.into_iter().next())
            .map(|(_, p)| format!("; the last good checkpoint, {}, is intact", p.display()))
            .unwrap_or_default();
        Failure::Io(format!(
            "cannot write the checkpoint {} in {}: {e}{}{last}",
            checkpoint_files::name(step),
            session.dir_path.display(),
            io_hint(&e)
        ))
    })
}

/// Steps the world through the stages from where `state` stands, with
/// snapshots and checkpoints between steps (the snapshots written on a
/// thread of their own while the run steps on, [`SnapshotWriter`]; all
/// written before a checkpoint and before the results), to the run's results; stops
/// cleanly on Ctrl-C (a checkpoint and a summary marked interrupted) and
/// on a tripped guard (a checkpoint, `failure.json` and a summary marked
/// failed).
pub fn drive(session: &Session, mut sim: Simulation, mut state: RunnerState) -> Result<Report, Failure> {
    let loaded = session.loaded;
    let s = &loaded.scenario;
    let (dir, dir_path) = (&session.dir, &session.dir_path);
    let plan = stages::plan(s);
    let stop = StopRequest::install();
    let walls = output::walls(&loaded.walls);
    let mut clock = CheckpointClock::new(&s.checkpoint, state.next_checkpoint);
    // One thread asked for: everything on this one.
    let parallel = session.threads != Some(1);
    let mut snapshots = SnapshotWriter::new(dir.clone(), parallel);
    let snapshot_failure = |e| io_failure(dir_path, "a ParaView snapshot", e);
    // Time spent writing snapshots and checkpoints, left out of the
    // stepping's wall time.
    let (mut snapshot_time, mut checkpoint_time, mut checkpoints) = (0.0, 0.0, 0u32);
    let started = Instant::now();
    let wall_time_before = state.wall_time_s;
    let wall_time = |snapshot_time: f64| wall_time_before + started.elapsed().as_secs_f64() - snapshot_time;
    if sim.time().step == 0 {
        // A checkpoint before the first step: a run killed at any moment
        // after it resumes to the same results.
        let t0 = Instant::now();
        save_checkpoint(session, &mut sim, &mut state)?;
        checkpoint_time += t0.elapsed().as_secs_f64();
        checkpoints += 1;
    }
    if state.history.walls.is_empty() {
        state.history.walls = loaded.walls.iter().map(|w| w.name.clone()).collect();
    }
    let history_interval = s.output.history_interval.si();
    let mut end = RunEnd::TimeLimit { time: 0.0 };
    while state.stage < plan.len() {
        let k = state.stage;
        let stage = &plan[k];
        if !state.stage_begun {
            let st = stages::begin(&mut sim, loaded, session.registry, &plan, k)
                .map_err(|e| Failure::Io(format!("{}: stage {}: {e}", s.name, k + 1)))?;
            if let Some(name) = stage.name {
                tracing::info!("stage {} `{name}` starts at t = {} s", k + 1, st.start_time_s);
            }
            state.stage_state = Some(st);
            state.stage_begun = true;
        }
        let Some(st) = state.stage_state else {
            return Err(Failure::Io(format!("stage {} has begun without a start", k + 1)));
        };
        let mut progress = Progress::new(
            s.time.dt.si(),
            st.start_time_s + stage.end.time_limit.si(),
            stage.end.rest.map(|r| (r.energy_ratio, r.force_ratio)),
            !session.no_progress,
        );
        end = loop {
            if stop.requested() {
                progress.finish();
                snapshots.flush().map_err(snapshot_failure)?;
                state.wall_time_s = wall_time(snapshot_time + checkpoint_time);
                return Err(interrupted(session, &mut sim, &mut state));
            }
            sim.step();
            let d = sim.diagnostics();
            state.max_overlap_run_m = state.max_overlap_run_m.max(d.max_overlap);
            let ended = d.end;
            // A row of the history when due, and always at the stage's end.
            let t = sim.time();
            let mut history_clock = HistoryClock {
                interval: history_interval,
                next: state.history_next,
            };
            if history_clock.due(t.time) || ended.is_some() {
                state.history.rows.push(history_row(&mut sim, k as u32 + 1));
            }
            state.history_next = history_clock.next;
            if let Some(end) = ended {
                break end;
            }
            // Snapshots and checkpoints go between steps, never inside one.
            if let Some(series) = state.vtk.as_mut()
                && series.due(t.time)
            {
                let t0 = Instant::now();
                if let Some(snapshot) = series.snapshot(RunState::from_simulation(&mut sim), &walls) {
                    snapshots.submit(snapshot).map_err(snapshot_failure)?;
                }
                snapshot_time += t0.elapsed().as_secs_f64();
            }
            if clock.due(t.step, t.time) {
                let t0 = Instant::now();
                snapshots.flush().map_err(snapshot_failure)?;
                state.next_checkpoint = clock.next;
                state.wall_time_s = wall_time(snapshot_time + checkpoint_time);
                save_checkpoint(session, &mut sim, &mut state)?;
                checkpoint_time += t0.elapsed().as_secs_f64();
                checkpoints += 1;
            }
            progress.tick(&sim);
        };
        progress.finish();
        let t = sim.time();
        tracing::info!("stage {} ended: {end:?} after {} steps", k + 1, t.step - st.start_step);
        snapshots.flush().map_err(snapshot_failure)?;
        if let RunEnd::Diverged { time } = end {
            state.wall_time_s = wall_time(snapshot_time + checkpoint_time);
            return Err(failed(session, &mut sim, &mut state, time));
        }
        if let Some(name) = stage.name {
            let folder = stages::folder(k, name);
            let stage_path = dir_path.join(&folder);
            let stage_dir = ResultsDir::prepare(&stage_path)
                .map_err(|e| Failure::Io(format!("cannot prepare {}: {e}", stage_path.display())))?;
            // The resolved scenario beside the stage's results, so `sabo
            // report` rebuilds the stage's folder too.
            stage_dir
                .write_atomic(output::RESOLVED, sabo_scenario::to_ron_string(s).as_bytes())
                .map_err(|e| io_failure(&stage_path, output::RESOLVED, e))?;
            let timing = Timing {
                wall_time_s: wall_time(snapshot_time + checkpoint_time),
                max_overlap_run_m: state.max_overlap_run_m,
                scenario_file: state.scenario_file.clone(),
            };
            let (end_reason, end_time) = output::EndReason::of(end);
            state.stage_summaries.push(output::StageSummary {
                name: name.to_string(),
                folder,
                start_time_s: st.start_time_s,
                end_time_s: end_time,
                end_reason,
                steps: t.step - st.start_step,
            });
            let mut history = state.history.stage(k as u32 + 1);
            let stage_summary = output::write_results(
                &stage_dir,
                loaded,
                &mut sim,
                end,
                timing,
                None,
                Vec::new(),
                parallel,
                &mut history,
            )
            .map_err(|e| io_failure(dir_path, "the stage results", e))?;
            // The stage's last row as its folder has it: the report's totals.
            if let (Some(row), Some(last)) = (state.history.rows.last_mut(), history.rows.pop()) {
                *row = last;
            }
            tracing::info!(
                "stage {} `{name}`: {}",
                k + 1,
                crate::design_console::stage_line(&stage_summary)
            );
        }
        state.stage += 1;
        state.stage_begun = false;
    }
    let wall_time = wall_time(snapshot_time + checkpoint_time);
    let t = sim.time();
    tracing::info!("run ended: {end:?} after {} steps in {wall_time:.2} s", t.step);
    let elapsed = started.elapsed().as_secs_f64();
    tracing::info!(
        "{checkpoints} checkpoint(s) written in {checkpoint_time:.3} s: {:.2}% of this session's {elapsed:.2} s",
        100.0 * checkpoint_time / elapsed.max(1e-9)
    );
    let timing = Timing {
        wall_time_s: wall_time,
        max_overlap_run_m: state.max_overlap_run_m,
        scenario_file: state.scenario_file.clone(),
    };
    let summary = output::write_results(
        dir,
        loaded,
        &mut sim,
        end,
        timing,
        state.vtk.as_mut(),
        std::mem::take(&mut state.stage_summaries),
        parallel,
        &mut state.history,
    )
    .map_err(|e| io_failure(dir_path, "the results", e))?;
    Ok(Report {
        dir: dir_path.clone(),
        summary,
    })
}

/// The history's row of the state of `sim` now, in stage `stage` (from
/// 1): each wall's load (`WallLoad`) with its components along the wall's
/// outward normal and its direction, as the report defines them
/// (docs/outputs.md), and the rest criterion's measures.
fn history_row(sim: &mut Simulation, stage: u32) -> HistoryRow {
    let t = sim.time();
    let walls = sim
        .wall_loads()
        .iter()
        .zip(sim.wall_bodies())
        .map(|(l, b)| {
            let outward = -b.segment.normal;
            let along = (b.segment.end - b.segment.start).normalize_or_zero();
            WallSample {
                fx_n: l.force.x,
                fy_n: l.force.y,
                normal_n: l.force.dot(outward),
                tangential_n: l.force.dot(along),
                contacts: l.contacts,
            }
        })
        .collect();
    let rest = sim.world().resource::<sabo_core::RunControl>().rest;
    let d = sim.diagnostics();
    HistoryRow {
        stage,
        step: t.step,
        time_s: t.time,
        walls,
        kinetic_energy_j: d.kinetic_energy,
        rest_energy_threshold_j: rest.map_or(f64::NAN, |r| r.energy_ratio * d.rest_reference_energy),
        unbalanced_force_n: d.unbalanced_force,
        weight_n: d.weight,
        rest_force_threshold_n: rest.map_or(f64::NAN, |r| r.force_ratio * d.weight),
    }
}

/// How a run stopped before its end.
struct Stop {
    status: output::RunStatus,
    reason: output::EndReason,
    /// What stopped it, in words.
    message: String,
    /// The checkpoint written at the stop.
    checkpoint: String,
}

/// Writes the summary of a run that stops before its end: its facts so
/// far, what stopped it and the checkpoint it left.
fn write_stop_summary(session: &Session, sim: &Simulation, state: &RunnerState, stop: Stop) -> Result<(), Failure> {
    let timing = Timing {
        wall_time_s: state.wall_time_s,
        max_overlap_run_m: state.max_overlap_run_m,
        scenario_file: state.scenario_file.clone(),
    };
    let mut meta = output::meta(session.loaded, sim, stop.reason, timing);
    meta.info.status = stop.status;
    meta.stages = state.stage_summaries.clone();
    let summary = output::PartialSummary {
        meta,
        message: stop.message,
        checkpoint: Some(stop.checkpoint),
        guard: sim.diagnostics().guard.as_ref().map(output::GuardSummary::of),
    };
    output::write_partial_summary(&session.dir, &summary).map_err(|e| io_failure(&session.dir_path, output::SUMMARY, e))
}

/// Ctrl-C or SIGTERM: a checkpoint, a summary marked interrupted, and the
/// failure that says how to continue.
fn interrupted(session: &Session, sim: &mut Simulation, state: &mut RunnerState) -> Failure {
    let t = sim.time();
    let checkpoint = match save_checkpoint(session, sim, state) {
        Ok(name) => name,
        Err(e) => return e,
    };
    let message = format!(
        "{}: interrupted at t = {} s (step {}); the state is in {}; continue with `sabo resume {}`",
        session.loaded.scenario.name,
        t.time,
        t.step,
        session.dir_path.join(&checkpoint).display(),
        session.dir_path.display()
    );
    let stop = Stop {
        status: output::RunStatus::Interrupted,
        reason: output::EndReason::Interrupted,
        message: message.clone(),
        checkpoint,
    };
    match write_stop_summary(session, sim, state, stop) {
        Ok(()) => Failure::Interrupted(message),
        Err(e) => e,
    }
}

/// A tripped guard at `time`: a checkpoint for inspection, `failure.json`,
/// a summary marked failed, and the diagnostic.
fn failed(session: &Session, sim: &mut Simulation, state: &mut RunnerState, time: f64) -> Failure {
    let (loaded, dir_path) = (session.loaded, &session.dir_path);
    let s = &loaded.scenario;
    let t = sim.time();
    let checkpoint = match save_checkpoint(session, sim, state) {
        Ok(name) => name,
        Err(e) => return e,
    };
    let guard = sim.diagnostics().guard.clone();
    let what = guard
        .as_ref()
        .map_or_else(|| "the state stopped being finite".to_string(), |g| g.message.clone());
    let failure = output::Failure {
        scenario: s.name.clone(),
        reason: output::EndReason::Diverged,
        simulated_time_s: time,
        steps: t.step,
        dt_s: s.time.dt.si(),
        critical_time_step_s: loaded.critical_time_step,
        max_overlap_run_m: state.max_overlap_run_m,
        warnings: sim.diagnostics().warnings.clone(),
        guard: guard.as_ref().map(output::GuardSummary::of),
        checkpoint: Some(checkpoint.clone()),
        advice: "see the guard's likely cause; try a smaller dt (time.dt), check the material constants and loads, \
                 or drop time.force_time_step"
            .into(),
    };
    if let Err(e) = output::write_failure(&session.dir, &failure) {
        return io_failure(dir_path, output::FAILURE, e);
    }
    let message = format!(
        "{}: the run diverged: a numerical guard stopped it at {what}. No results were written; see {} (the \
         state at the stop is in {}).",
        s.name,
        dir_path.join(output::FAILURE).display(),
        dir_path.join(&checkpoint).display()
    );
    let stop = Stop {
        status: output::RunStatus::Failed,
        reason: output::EndReason::Diverged,
        message: message.clone(),
        checkpoint,
    };
    match write_stop_summary(session, sim, state, stop) {
        Ok(()) => Failure::Diverged(message),
        Err(e) => e,
    }
}

/// `n` and `word`, `word` in the plural unless `n` is 1: `1 particle`,
/// `2 particles`.
pub fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

/// `n particles`, or `1 particle`.
fn particles(n: usize) -> String {
    plural(n, "particle")
}

/// Prints the short account of a finished run to stdout.
pub fn print_report(r: &Report) {
    let s = &r.summary;
    // Without a rest criterion (`rest: None`) the time limit is the end
    // asked for, not a failure to settle (the history then has no
    // thresholds to measure against).
    let no_rest = s
        .convergence
        .as_ref()
        .is_some_and(|c| c.kinetic_energy_over_rest_threshold.is_nan());
    let how = match s.run.end_reason {
        output::EndReason::Rest => "at rest",
        output::EndReason::TimeLimit if no_rest => "at its time limit (no rest criterion: `rest: None`)",
        output::EndReason::TimeLimit => "TIME LIMIT reached before rest",
        output::EndReason::Diverged => "diverged",
        output::EndReason::Interrupted => "interrupted",
    };
    println!(
        "{}: {how} at t = {:.4} s after {} steps ({:.2} s wall, {:.0} steps/s)",
        s.run.scenario, s.run.simulated_time_s, s.run.steps, s.run.wall_time_s, s.run.steps_per_second
    );
    println!("  {}, weight {:.6e} N", particles(s.run.particles), s.weight_n);
    for w in &s.walls {
        if w.status == "removed" {
            println!("  wall {:<8} removed (a stage took it away): no load, no K", w.name);
        } else {
            println!(
                "  wall {:<8} force ({:+.6e}, {:+.6e}) N from {} contacts",
                w.name, w.force_x_n, w.force_y_n, w.contacts
            );
        }
    }
    crate::design_console::print_balance(s);
    crate::design_console::print_design(s);
    if s.run.particles > 1 {
        print_earth_pressure(s);
    } else {
        println!("  no earth-pressure analysis: one particle is not a fill (K, H and sigma_vmax need several)");
    }
    crate::design_console::print_loaded(s);
    for w in s.diagnostics.warnings.iter().chain(&s.warnings) {
        println!("  warning: {w}");
    }
    println!("  results: {}", r.dir.display());
}

/// Prints the fill and each side wall's K: eq. 23's height reading (the
/// paper's) and depth reading, mean and median, the aggregate, and K
/// against the measured vertical stress.
fn print_earth_pressure(s: &output::Summary) {
    println!(
        "  fill height H = {:.4} m, sigma_vmax = {:.4e} Pa (bottom load / width; {:.4e} Pa without wall friction)",
        s.fill.height_m, s.fill.sigma_vmax_pa, s.fill.geostatic_sigma_v_bottom_pa
    );
    for w in &s.walls {
        if let Some(k) = &w.earth_pressure_coefficient {
            if k.depth.count == 0 && k.height.count == 0 {
                println!("  wall {:<8} no contacts: no K", w.name);
            } else if crate::design_console::pushed(s, &w.name) {
                // Not the fill's K: the load's pressure reaches this wall.
                print_k(
                    &format!("wall {:<8} (pushed by a load, pressure ratio not K)", w.name),
                    k,
                    k.depth.count,
                );
            } else {
                print_k(&format!("wall {:<8}", w.name), k, k.depth.count);
            }
        }
    }
    if let Some(sides) = &s.earth_pressure_coefficient_sides
        && sides.walls > 1
    {
        print_k(&format!("{:<13}", "side walls"), &sides.k, sides.k.depth.count);
    }
    let r = &s.reference;
    println!(
        "  reference: K0 (Jaky) {:.3}, Ka Rankine {:.3}, Ka Coulomb {:.3}, Kp Rankine {:.3}; phi = {:.1} deg ({}), \
         delta = {:.1} deg ({})",
        r.k0_jaky,
        r.ka_rankine,
        r.ka_coulomb,
        r.kp_rankine,
        r.friction_angle_deg,
        r.friction_angle_source,
        r.wall_friction_angle_deg,
        r.wall_friction_source
    );
}

/// One line of K: `label K mean/median: height reading m/m, depth reading
/// m/m; aggregate a; against measured sigma_v m (n particles)`.
fn print_k(label: &str, k: &sabo_report::summary::EarthPressureCoefficient, n: usize) {
    println!(
        "  {label} K mean/median: height reading {:.3}/{:.3}, depth reading {:.3}/{:.3}; aggregate {:.3}; \
         against measured sigma_v {:.3} ({})",
        k.height.mean,
        k.height.median,
        k.depth.mean,
        k.depth.median,
        k.aggregate,
        k.measured_sigma_v.mean,
        particles(n)
    );
}

/// `sabo report`: rebuilds each folder's report, or compares them; the
/// exit code is the worst.
pub fn report(args: &ReportArgs) -> u8 {
    if args.compare {
        let out = args
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("results").join("compare"));
        return match output::compare_dirs(&args.dirs, &out) {
            Ok(files) => {
                for f in files {
                    println!("wrote {}", f.display());
                }
                exit::OK
            }
            Err(e) => {
                eprintln!("{e}");
                exit::RUNTIME
            }
        };
    }
    let mut code = exit::OK;
    for dir in &args.dirs {
        match output::report_dir(dir) {
            Ok(summary) => print_report(&Report {
                dir: dir.clone(),
                summary,
            }),
            Err(e) => {
                eprintln!("{e}");
                code = exit::RUNTIME;
            }
        }
    }
    code
}

/// `sabo check SWEEP`: the sweep file read and checked (axes, field
/// paths, combinations), every variant planned and loaded as a run would
/// load it (values), and the figures' columns checked, without running
/// anything; prints each problem, returns the exit code.
fn check_sweep(path: &Path, registry: &LoadRegistry) -> u8 {
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    let planned = sabo_sweep::plan::read(path).and_then(|def| {
        let out = PathBuf::from("results").join(&def.name);
        let sweep = sabo_sweep::plan::plan(path, def, &out, &options)?;
        sabo_sweep::plan::check_figures(&sweep)?;
        Ok(sweep)
    });
    let sweep = match planned {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return exit::BAD_INPUT;
        }
    };
    let bad: Vec<&String> = sweep.variants.iter().filter_map(|v| v.error.as_ref()).collect();
    for e in &bad {
        eprintln!("{e}");
    }
    if !bad.is_empty() {
        eprintln!(
            "{}: {} of {} variants are bad (above); allowed: values every variant's scenario accepts",
            path.display(),
            bad.len(),
            sweep.variants.len()
        );
        return exit::BAD_INPUT;
    }
    println!(
        "{}: ok: sweep `{}`, {} of the base {}, {}",
        path.display(),
        sweep.def.name,
        plural(sweep.variants.len(), "variant"),
        sweep.def.base,
        plural(sweep.def.figures.len(), "figure")
    );
    exit::OK
}

/// `sabo check`: validates each file, a scenario or a sweep file (custom
/// loads against `registry`); the exit code is the worst.
pub fn check(args: &CheckArgs, registry: &LoadRegistry) -> u8 {
    let mut code = exit::OK;
    for path in &args.scenarios {
        if let Ok(src) = sabo_scenario::read_text(path, "file")
            && sabo_sweep::plan::is_sweep_text(&src)
        {
            code = code.max(check_sweep(path, registry));
            continue;
        }
        match load(Some(path), registry) {
            Ok(l) => {
                let s = &l.scenario;
                println!(
                    "{}: ok: `{}`, {}, {}, dt = {:e} s = {:.3} of the critical step {:.3e} s",
                    path.display(),
                    s.name,
                    particles(l.particles.len()),
                    plural(l.walls.len(), "wall"),
                    s.time.dt.si(),
                    s.time.dt.si() / l.critical_time_step,
                    l.critical_time_step
                );
                for w in &l.warnings {
                    println!("{}: warning: {w}", path.display());
                }
                if args.print_resolved {
                    print!("{}", sabo_scenario::to_ron_string(s));
                }
            }
            Err(e) => {
                eprintln!("{e}");
                code = code.max(e.exit_code());
            }
        }
    }
    code
}
