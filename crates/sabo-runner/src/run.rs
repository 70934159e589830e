//! `sabo run`, `sabo check` and `sabo report`: load, run with progress
//! (and ParaView snapshots between steps), write results, and say how it
//! went, with the exit code of [`crate::exit`].

use std::path::{Path, PathBuf};
use std::time::Instant;

use sabo_core::RunEnd;
use sabo_scenario::loads::LoadRegistry;
use sabo_scenario::{LoadOptions, LoadedScenario, ScenarioError};

use sabo_report::RunState;
use sabo_report::vtk::VtkSeries;

use crate::cli::{CheckArgs, ReportArgs, RunArgs};
use crate::exit;
use crate::output::{self, ResultsDir, Timing};
use crate::progress::Progress;
use crate::stages;

/// The paper's Example 1, built into the binary.
pub const EXAMPLE1: &str = include_str!("../../../scenarios/example1-179-circles.ron");
/// The name the built-in Example 1 has in messages.
pub const EXAMPLE1_NAME: &str = "<built-in scenarios/example1-179-circles.ron>";

/// Why a command failed, with its exit code.
#[derive(Debug)]
pub enum Failure {
    /// The scenario is bad or unreadable.
    Scenario(ScenarioError),
    /// A file could not be written or the world not built.
    Io(String),
    /// The run diverged.
    Diverged(String),
}

impl Failure {
    /// The process exit code.
    pub fn code(&self) -> u8 {
        match self {
            Failure::Scenario(e) => e.exit_code(),
            Failure::Io(_) | Failure::Diverged(_) => exit::RUNTIME,
        }
    }
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Failure::Scenario(e) => write!(f, "{e}"),
            Failure::Io(s) | Failure::Diverged(s) => f.write_str(s),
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
    let dir = ResultsDir::prepare(&dir_path)
        .map_err(|e| Failure::Io(format!("cannot prepare the results folder {}: {e}", dir_path.display())))?;
    let io_err =
        |what: &str, e: std::io::Error| Failure::Io(format!("cannot write {what} in {}: {e}", dir_path.display()));
    dir.write_atomic(output::RESOLVED, sabo_scenario::to_ron_string(s).as_bytes())
        .map_err(|e| io_err(output::RESOLVED, e))?;
    let plan = stages::plan(s);
    tracing::info!(
        "{}: {} particles, {} walls, dt = {:e} s ({:.3} of the critical step), {} stage(s); results in {}",
        s.name,
        loaded.particles.len(),
        loaded.walls.len(),
        s.time.dt.si(),
        s.time.dt.si() / loaded.critical_time_step,
        plan.len(),
        dir_path.display()
    );
    let mut sim = loaded
        .simulation(args.threads.map(|n| n as usize))
        .map_err(|e| Failure::Io(format!("cannot build the world: {e}")))?;
    sabo_scenario::loads::add_custom_systems(s, registry, &mut sim);
    let walls = output::walls(&loaded.walls);
    let mut vtk = s.output.vtk_interval.map(|i| VtkSeries::new(i.si()));
    let vtk_err = |e: std::io::Error| io_err("a ParaView snapshot", e);
    if let Some(series) = vtk.as_mut() {
        series
            .write(&dir, &RunState::from_simulation(&mut sim), &walls)
            .map_err(vtk_err)?;
    }
    // Time spent writing snapshots, left out of the stepping's wall time.
    let mut snapshot_time = 0.0;
    let mut max_overlap = 0.0f64;
    let mut stage_summaries = Vec::new();
    let started = Instant::now();
    let mut end = RunEnd::TimeLimit { time: 0.0 };
    for k in 0..plan.len() {
        let state = stages::begin(&mut sim, &loaded, registry, &plan, k)
            .map_err(|e| Failure::Io(format!("{}: stage {}: {e}", s.name, k + 1)))?;
        let stage = &plan[k];
        if let Some(name) = stage.name {
            tracing::info!("stage {} `{name}` starts at t = {} s", k + 1, state.start_time_s);
        }
        let mut progress = Progress::new(
            s.time.dt.si(),
            state.start_time_s + stage.end.time_limit.si(),
            stage.end.rest.map(|r| (r.energy_ratio, r.force_ratio)),
            !args.no_progress,
        );
        end = loop {
            sim.step();
            let d = sim.diagnostics();
            max_overlap = max_overlap.max(d.max_overlap);
            if let Some(end) = d.end {
                break end;
            }
            // Snapshots go between steps, never inside one.
            if let Some(series) = vtk.as_mut()
                && series.due(sim.time().time)
            {
                let t0 = Instant::now();
                series
                    .write(&dir, &RunState::from_simulation(&mut sim), &walls)
                    .map_err(vtk_err)?;
                snapshot_time += t0.elapsed().as_secs_f64();
            }
            progress.tick(&sim);
        };
        progress.finish();
        let t = sim.time();
        tracing::info!(
            "stage {} ended: {end:?} after {} steps",
            k + 1,
            t.step - state.start_step
        );
        if let RunEnd::Diverged { time } = end {
            return Err(diverged(&dir, &dir_path, &loaded, &sim, time, max_overlap));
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
                .map_err(|e| io_err(output::RESOLVED, e))?;
            let timing = Timing {
                wall_time_s: started.elapsed().as_secs_f64() - snapshot_time,
                max_overlap_run_m: max_overlap,
            };
            let (end_reason, end_time) = output::EndReason::of(end);
            stage_summaries.push(output::StageSummary {
                name: name.to_string(),
                folder,
                start_time_s: state.start_time_s,
                end_time_s: end_time,
                end_reason,
                steps: t.step - state.start_step,
            });
            output::write_results(&stage_dir, &loaded, &mut sim, end, timing, None, Vec::new())
                .map_err(|e| io_err("the stage results", e))?;
        }
    }
    let wall_time = started.elapsed().as_secs_f64() - snapshot_time;
    let t = sim.time();
    tracing::info!("run ended: {end:?} after {} steps in {wall_time:.2} s", t.step);
    let timing = Timing {
        wall_time_s: wall_time,
        max_overlap_run_m: max_overlap,
    };
    let summary = output::write_results(&dir, &loaded, &mut sim, end, timing, vtk.as_mut(), stage_summaries)
        .map_err(|e| io_err("the results", e))?;
    Ok(Report { dir: dir_path, summary })
}

/// Writes `failure.json` for a run that diverged at `time` and says so.
fn diverged(
    dir: &ResultsDir,
    dir_path: &Path,
    loaded: &LoadedScenario,
    sim: &sabo_core::Simulation,
    time: f64,
    max_overlap: f64,
) -> Failure {
    let s = &loaded.scenario;
    let t = sim.time();
    let failure = output::Failure {
        scenario: s.name.clone(),
        reason: output::EndReason::Diverged,
        simulated_time_s: time,
        steps: t.step,
        dt_s: s.time.dt.si(),
        critical_time_step_s: loaded.critical_time_step,
        max_overlap_run_m: max_overlap,
        warnings: sim.diagnostics().warnings.clone(),
        advice: "the state stopped being finite; try a smaller dt (time.dt), check the material \
                 constants, or drop time.force_time_step"
            .into(),
    };
    if let Err(e) = output::write_failure(dir, &failure) {
        return Failure::Io(format!(
            "cannot write {} in {}: {e}",
            output::FAILURE,
            dir_path.display()
        ));
    }
    Failure::Diverged(format!(
        "{}: the run diverged at t = {time} s (step {}): positions or velocities stopped being finite \
         (largest overlap seen {max_overlap:e} m, dt = {:e} s = {:.3} of the critical step). No results were \
         written; see {}. Try a smaller `time.dt`.",
        s.name,
        t.step,
        s.time.dt.si(),
        s.time.dt.si() / loaded.critical_time_step,
        dir_path.join(output::FAILURE).display()
    ))
}

/// Prints the short account of a finished run to stdout.
pub fn print_report(r: &Report) {
    let s = &r.summary;
    let how = match s.run.end_reason {
        output::EndReason::Rest => "at rest",
        output::EndReason::TimeLimit => "TIME LIMIT reached before rest",
        output::EndReason::Diverged => "diverged",
    };
    println!(
        "{}: {how} at t = {:.4} s after {} steps ({:.2} s wall, {:.0} steps/s)",
        s.run.scenario, s.run.simulated_time_s, s.run.steps, s.run.wall_time_s, s.run.steps_per_second
    );
    println!("  {} particles, weight {:.6e} N", s.run.particles, s.weight_n);
    for w in &s.walls {
        println!(
            "  wall {:<8} force ({:+.6e}, {:+.6e}) N from {} contacts",
            w.name, w.force_x_n, w.force_y_n, w.contacts
        );
    }
    println!(
        "  conservation: sum Fx / W = {:+.3e}, (-sum Fy - W) / W = {:+.3e}",
        s.conservation.horizontal_wall_force_sum_over_weight,
        s.conservation.vertical_wall_load_minus_weight_over_weight
    );
    print_earth_pressure(s);
    for w in &s.diagnostics.warnings {
        println!("  warning: {w}");
    }
    println!("  results: {}", r.dir.display());
}

/// Prints the fill and each side wall's K (mean, spread, count).
fn print_earth_pressure(s: &output::Summary) {
    println!(
        "  fill height H = {:.4} m, sigma_vmax = {:.4e} Pa (bottom load / width; {:.4e} Pa without wall friction)",
        s.fill.height_m, s.fill.sigma_vmax_pa, s.fill.geostatic_sigma_v_bottom_pa
    );
    for w in &s.walls {
        if let (Some(k), Some(km)) = (
            &w.earth_pressure_coefficient,
            &w.earth_pressure_coefficient_measured_sigma_v,
        ) {
            if k.count == 0 {
                println!("  wall {:<8} no contacts: no K", w.name);
            } else {
                println!(
                    "  wall {:<8} K (eq. 23) = {:.3} (sd {:.3}) over {} particles; K against measured sigma_v = {:.3} (sd {:.3})",
                    w.name, k.mean, k.std_dev, k.count, km.mean, km.std_dev
                );
            }
        }
    }
    println!("  K0 (Jaky, 1 - sin phi) = {:.3}", s.fill.k0_jaky);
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

/// `sabo check`: validates each file (custom loads against `registry`);
/// the exit code is the worst.
pub fn check(args: &CheckArgs, registry: &LoadRegistry) -> u8 {
    let mut code = exit::OK;
    for path in &args.scenarios {
        match load(Some(path), registry) {
            Ok(l) => {
                let s = &l.scenario;
                println!(
                    "{}: ok: `{}`, {} particles, {} walls, dt = {:e} s = {:.3} of the critical step {:.3e} s",
                    path.display(),
                    s.name,
                    l.particles.len(),
                    l.walls.len(),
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
