//! The one driver of a run, started ([`crate::run_command`]) or resumed
//! ([`crate::resume`]): [`drive`] steps the world of a [`Session`]
//! through its stages, with ParaView snapshots and checkpoints between
//! steps, to the run's results ([`Report`]); a run that stops before its
//! end (Ctrl-C or SIGTERM, a tripped numerical guard) leaves a checkpoint
//! and a summary saying why.

use std::path::PathBuf;
use std::time::Instant;

use sabo_core::{RunEnd, Simulation};
use sabo_scenario::LoadedScenario;
use sabo_scenario::loads::LoadRegistry;

use sabo_report::RunState;
use sabo_report::history::{HistoryClock, HistoryRow, WallSample};

use crate::checkpoint_files::{self, CheckpointClock};
use crate::failure::Failure;
use crate::output::{self, ResultsDir, Timing};
use crate::progress::Progress;
use crate::runner_state::{HISTORY_SECTION, RUNNER_SECTION, RunnerState};
use crate::signals::StopRequest;
use crate::snapshot_writer::SnapshotWriter;
use crate::stages;

/// What a finished run says.
#[derive(Debug)]
pub struct Report {
    /// The results folder.
    pub dir: PathBuf,
    /// The summary written.
    pub summary: output::Summary,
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
        .map_err(|error| Failure::CheckpointNotTaken { step, error })?;
    c.insert(RUNNER_SECTION, state.to_bytes());
    c.insert(HISTORY_SECTION, state.history.to_bytes());
    let keep = session.loaded.scenario.checkpoint.keep as usize;
    checkpoint_files::write(&session.dir, step, &c, keep).map_err(|error| Failure::CheckpointNotWritten {
        name: checkpoint_files::name(step),
        dir: session.dir_path.clone(),
        error,
        last_good: checkpoint_files::list(&session.dir_path)
            .ok()
            .and_then(|l| l.into_iter().next())
            .map(|(_, p)| p),
    })
}

/// Steps the world through the stages from where `state` stands, with
/// snapshots and checkpoints between steps (the snapshots written on a
/// thread of their own while the run steps on, `SnapshotWriter`; all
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
    let snapshot_failure = |e| Failure::write(dir_path, "a ParaView snapshot", e);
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
            let st = stages::begin(&mut sim, loaded, session.registry, &plan, k).map_err(|why| Failure::Stage {
                scenario: s.name.clone(),
                stage: k + 1,
                why,
            })?;
            if let Some(name) = stage.name {
                tracing::info!("stage {} `{name}` starts at t = {} s", k + 1, st.start_time_s);
            }
            state.stage_state = Some(st);
            state.stage_begun = true;
        }
        let Some(st) = state.stage_state else {
            return Err(Failure::Internal(format!("stage {} has begun without a start", k + 1)));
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
            let stage_dir =
                ResultsDir::prepare(&stage_path).map_err(|e| Failure::io("cannot prepare", &stage_path, e))?;
            // The resolved scenario beside the stage's results, so `sabo
            // report` rebuilds the stage's folder too.
            stage_dir
                .write_atomic(output::RESOLVED, sabo_scenario::to_ron_string(s).as_bytes())
                .map_err(|e| Failure::write(&stage_path, output::RESOLVED, e))?;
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
            .map_err(|e| Failure::write(dir_path, "the stage results", e))?;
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
    .map_err(|e| Failure::write(dir_path, "the results", e))?;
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
    output::write_partial_summary(&session.dir, &summary)
        .map_err(|e| Failure::write(&session.dir_path, output::SUMMARY, e))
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
        return Failure::write(dir_path, output::FAILURE, e);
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
