//! The runner's side of the results folder: what only the runner knows
//! (the loaded scenario, the run's end, timing and diagnostics), handed to
//! `sabo-report`, which writes the files (docs/outputs.md).
//!
//! Files, all written atomically (a temporary name in the same folder,
//! then renamed): `scenario.resolved.ron` before the run (so a crashed run
//! can be redone), ParaView snapshots during it (`output.vtk_interval`),
//! and at the end the tables, the figures and `summary.json`, written last,
//! so a folder with a `summary.json` is a complete run. A diverged run
//! writes `failure.json` instead and no result files. When a run starts,
//! the files of an earlier run in the same folder (these names only) are
//! removed first, so old and new never mix.
//!
//! `sabo report DIR` ([`report_dir`]) rebuilds the tables, figures and
//! summary from the folder alone: the state from the CSV tables, the
//! scenario facts from `scenario.resolved.ron`, the run's own facts (end
//! reason, steps, wall time, diagnostics) from the earlier `summary.json`.

use std::io;
use std::path::{Path, PathBuf};

use sabo_core::{RunEnd, Simulation};
use sabo_report::results_dir::{CONTACTS_PVD, PARTICLES_PVD};
use sabo_report::vtk::VtkSeries;
use sabo_report::{ReportOptions, RunFacts, RunRecord, WallGeometry};
use sabo_scenario::{LoadedScenario, NamedWall, Scenario};
use serde::Serialize;

pub use sabo_report::results_dir::{FAILURE, RESOLVED, SUMMARY};
pub use sabo_report::{
    DiagnosticsSummary, EndReason, GuardSummary, LoadSummary, PartialSummary, ResultsDir, RunInfo, RunMeta, RunStatus,
    ServoSummary, StageSummary, Summary,
};

/// The scenario facts the report needs.
pub fn facts(s: &Scenario) -> RunFacts {
    RunFacts {
        scenario: s.name.clone(),
        thickness_m: s.thickness.si(),
        gravity_m_per_s2: s.gravity.si(),
        friction: s.material.friction,
        wall_friction: side_wall_friction(s),
        reference_friction_angle_rad: s.reference.and_then(|r| r.friction_angle).map(|a| a.si()),
        reference_wall_friction_angle_rad: s.reference.and_then(|r| r.wall_friction_angle).map(|a| a.si()),
        pressure_bin_m: s.output.pressure_bin.map(|b| b.si()),
    }
}

/// The coefficient of friction of the particles' contacts with the side
/// walls: the smaller of the particle material's and the walls' material's
/// (eq. 18), the walls being the rectangle's, or without one the frame's
/// first wall.
fn side_wall_friction(s: &Scenario) -> f64 {
    let name = match (&s.frame.rectangle, s.frame.walls.first()) {
        (Some(r), _) => Some(&r.material),
        (None, Some(w)) => Some(&w.material),
        (None, None) => None,
    };
    let wall = name
        .and_then(|n| s.wall_materials.get(n))
        .map_or(s.material.friction, |m| m.friction);
    wall.min(s.material.friction)
}

/// The walls, named, for the report.
pub fn walls(named: &[NamedWall]) -> Vec<WallGeometry> {
    named
        .iter()
        .map(|w| WallGeometry {
            name: w.name.clone(),
            segment: w.segment,
            removed: false,
        })
        .collect()
}

/// What to write, from the scenario's `output` section; `parallel`: draw
/// the figures side by side ([`ReportOptions::parallel`]).
pub fn options(s: &Scenario, parallel: bool) -> ReportOptions {
    let o = &s.output;
    ReportOptions {
        particles: o.particles,
        wall_contacts: o.wall_contacts,
        contacts: o.contacts,
        figures: o.figures,
        parallel,
    }
}

/// Timing of a run, measured by the runner, and the facts a resumed run
/// carries over from its start.
#[derive(Clone, Debug, PartialEq)]
pub struct Timing {
    /// Wall-clock seconds of stepping (all sessions of a resumed run).
    pub wall_time_s: f64,
    /// Largest overlap at any step (m).
    pub max_overlap_run_m: f64,
    /// The scenario file as the run was started with.
    pub scenario_file: String,
}

/// Every load acting now, in label order: each entity with a label and a
/// [`sabo_core::LoadRecord`] (a surcharge's exposed height is its exposed
/// width), its kind read from its [`sabo_core::LoadKind`] (`custom` for an
/// entity without one), a servo wall's state from its component.
pub fn load_summaries(loaded: &LoadedScenario, sim: &mut Simulation) -> Vec<LoadSummary> {
    use sabo_core::{BackPressure, LoadKind, LoadLabel, LoadRecord, ServoWall};
    let t = loaded.scenario.thickness.si();
    let world = sim.world_mut();
    let mut q = world.query::<(
        &LoadLabel,
        Option<&LoadKind>,
        &LoadRecord,
        Option<&BackPressure>,
        Option<&ServoWall>,
    )>();
    let mut out: Vec<LoadSummary> = q
        .iter(world)
        .map(|(label, kind, r, back, servo)| {
            let mut summary = LoadSummary {
                label: label.0.clone(),
                kind: kind.map_or_else(|| "custom".to_string(), |k| k.0.clone()),
                pressure_pa: r.pressure_pa,
                force_x_n: r.force_n.x,
                force_y_n: r.force_n.y,
                exposed_height_m: r.exposed_height_m,
                bands: r.bands,
                particles: r.particles,
                loaded_height_m: back.map(|b| b.loaded_height_m()).filter(|h| h.is_finite()),
                pressure_over_gamma_h: None,
                servo: None,
            };
            if let Some(servo) = servo {
                // The height the target pressure acts on: the target over
                // the pressure and the thickness.
                let (target, pressure) = (servo.target_n.to, r.pressure_pa);
                summary.exposed_height_m = if pressure > 0.0 { target / (pressure * t) } else { 0.0 };
                summary.servo = Some(ServoSummary {
                    wall: loaded
                        .walls
                        .get(servo.wall as usize)
                        .map_or_else(String::new, |w| w.name.clone()),
                    target_n: servo.state.target_n,
                    measured_n: servo.state.measured_n,
                    relative_error: (servo.state.measured_n - servo.state.target_n) / servo.state.target_n,
                });
            }
            summary
        })
        .collect();
    out.sort_by(|a, b| a.label.cmp(&b.label));
    out
}

/// The walls as they are now in `sim` (moved by a servo, removed by a
/// stage), named, for the report.
pub(crate) fn walls_now(named: &[NamedWall], sim: &mut Simulation) -> Vec<WallGeometry> {
    named
        .iter()
        .zip(sim.wall_bodies())
        .map(|(w, b)| WallGeometry {
            name: w.name.clone(),
            segment: b.segment,
            removed: !b.active,
        })
        .collect()
}

/// The run's own facts for the summary (status finished).
pub fn meta(loaded: &LoadedScenario, sim: &Simulation, end_reason: EndReason, timing: Timing) -> RunMeta {
    let t = sim.time();
    let d = sim.diagnostics().clone();
    let min_b = loaded.particles.iter().map(|p| p.shape.b).fold(f64::INFINITY, f64::min);
    let mut warnings = loaded.warnings.clone();
    warnings.extend(d.warnings.iter().cloned());
    // Without a rest criterion (`rest: None`) the time limit is the end
    // the scenario asks for: nothing to warn about.
    let rest = sim.world().resource::<sabo_core::RunControl>().rest;
    if end_reason == EndReason::TimeLimit && rest.is_some() {
        warnings.push(format!(
            "the time limit {} s was reached before the rest criterion held: the fill may still be moving",
            t.time
        ));
    }
    RunMeta {
        info: RunInfo {
            status: RunStatus::Finished,
            sabo_version: env!("CARGO_PKG_VERSION").to_string(),
            scenario: loaded.scenario.name.clone(),
            scenario_file: timing.scenario_file.clone(),
            particles: loaded.particles.len(),
            end_reason,
            simulated_time_s: t.time,
            steps: t.step,
            wall_time_s: timing.wall_time_s,
            steps_per_second: t.step as f64 / timing.wall_time_s.max(1e-9),
            dt_s: loaded.scenario.time.dt.si(),
            critical_time_step_s: loaded.critical_time_step,
        },
        loads: Vec::new(),
        stages: Vec::new(),
        moved_walls: Vec::new(),
        removed_walls: Vec::new(),
        diagnostics: DiagnosticsSummary {
            kinetic_energy_j: d.kinetic_energy,
            rest_reference_energy_j: d.rest_reference_energy,
            unbalanced_force_over_weight: d.unbalanced_force / d.weight,
            particle_contacts: d.particle_contacts,
            wall_contacts: d.wall_contacts,
            slipping_contacts: d.slipping_contacts,
            max_overlap_final_m: d.max_overlap,
            max_overlap_run_m: timing.max_overlap_run_m,
            max_overlap_run_over_min_b: timing.max_overlap_run_m / min_b,
            clamps_long_chord: d.clamps.long_chord,
            clamps_short_chord: d.clamps.short_chord,
            abnormal_contacts: d.abnormal_contacts,
            warnings,
        },
    }
}

/// The files besides the report's own that the summary lists: the
/// resolved scenario and, when there are snapshots, the ParaView indexes.
fn extra_files(dir: &ResultsDir) -> Vec<String> {
    let mut files = vec![RESOLVED.to_string()];
    for f in [PARTICLES_PVD, CONTACTS_PVD] {
        if dir.path().join(f).is_file() {
            files.push(f.to_string());
        }
    }
    files
}

fn report_err(e: sabo_report::ReportError) -> io::Error {
    io::Error::other(e.to_string())
}

/// Writes the result files of a finished (not diverged) run: the last
/// ParaView snapshot if a series runs, the tables, the figures, then the
/// summary last; returns the summary. `parallel`: draw the figures side
/// by side ([`ReportOptions::parallel`]).
#[expect(
    clippy::too_many_arguments,
    reason = "the results of a run are these nine parts, each owned by a different caller (the driver, the stages, the resume)"
)]
pub(crate) fn write_results(
    dir: &ResultsDir,
    loaded: &LoadedScenario,
    sim: &mut Simulation,
    end: RunEnd,
    timing: Timing,
    vtk: Option<&mut VtkSeries>,
    stages: Vec<StageSummary>,
    parallel: bool,
    history: &mut sabo_report::history::WallHistory,
) -> io::Result<Summary> {
    let s = &loaded.scenario;
    let walls = walls_now(&loaded.walls, sim);
    let record = RunRecord::from_simulation(sim, facts(s), walls);
    if let Some(series) = vtk {
        series.write(dir, &record.state, &record.walls)?;
    }
    let mut meta = meta(loaded, sim, EndReason::of(end).0, timing);
    meta.loads = load_summaries(loaded, sim);
    meta.stages = stages;
    meta.moved_walls = loaded
        .walls
        .iter()
        .zip(&record.walls)
        .filter(|(w, now)| w.segment != now.segment)
        .map(|(_, now)| sabo_report::MovedWall {
            name: now.name.clone(),
            start_m: now.segment.start.to_array(),
            end_m: now.segment.end.to_array(),
        })
        .collect();
    meta.removed_walls = record
        .walls
        .iter()
        .filter(|w| w.removed)
        .map(|w| w.name.clone())
        .collect();
    // The history's last row is the end's: the report gives it its totals.
    let summary = sabo_report::write_report_with_history(
        dir,
        &record,
        &meta,
        &options(s, parallel),
        &extra_files(dir),
        Some(history),
    )
    .map_err(report_err)?;
    Ok(summary)
}

/// A finished run read back from its folder: the resolved scenario, the
/// run's own facts (from `summary.json`) and the record (from the tables).
pub fn read_run(path: &Path) -> Result<(Scenario, RunMeta, RunRecord), String> {
    let dir = ResultsDir::open(path);
    let resolved = path.join(RESOLVED);
    let src = std::fs::read_to_string(&resolved).map_err(|e| format!("cannot read {}: {e}", resolved.display()))?;
    let (scenario, _) = sabo_scenario::parse_str(&src, &resolved.display().to_string()).map_err(|e| e.to_string())?;
    let meta = sabo_report::read_meta(&dir)
        .map_err(|e| format!("{e} (a folder without a summary is not a complete run: run the scenario again)"))?;
    if meta.info.status != RunStatus::Finished {
        return Err(format!(
            "{}: the run did not finish (status {:?} in {SUMMARY}); continue it with `sabo resume {}`",
            path.display(),
            meta.info.status,
            path.display()
        ));
    }
    let mut walls = walls(&sabo_scenario::build::walls(&scenario));
    for m in &meta.moved_walls {
        let moved = sabo_core::sabo_geom::Wall::new(m.start_m.into(), m.end_m.into());
        if let (Some(w), Some(segment)) = (walls.iter_mut().find(|w| w.name == m.name), moved) {
            w.segment = segment;
        }
    }
    for w in walls.iter_mut() {
        w.removed = meta.removed_walls.contains(&w.name);
    }
    let record = sabo_report::read_record(&dir, facts(&scenario), walls, meta.info.simulated_time_s)
        .map_err(|e| e.to_string())?;
    Ok((scenario, meta, record))
}

/// `sabo report DIR`: rebuilds the tables, figures and summary of the run
/// in `path` from its files alone.
pub fn report_dir(path: &Path) -> Result<Summary, String> {
    let (scenario, meta, record) = read_run(path)?;
    let dir = ResultsDir::open(path);
    sabo_report::write_report(&dir, &record, &meta, &options(&scenario, true), &extra_files(&dir))
        .map_err(|e| e.to_string())
}

/// `sabo report --compare DIR...`: the side-wall profiles of several runs
/// on one chart in `out`, and, for runs with a back pressure, their front
/// wall pressure per back pressure (Fig. 8 (c)); returns the files written.
pub fn compare_dirs(dirs: &[PathBuf], out: &Path) -> Result<Vec<PathBuf>, String> {
    let mut runs = Vec::new();
    let mut fronts = Vec::new();
    for path in dirs {
        let (scenario, meta, record) = read_run(path)?;
        let analysis =
            sabo_report::analysis::analyse_loaded(&record, sabo_report::design::surcharge_force_n(&meta.loads));
        fronts.push((
            scenario.name.clone(),
            sabo_report::front_pressure::front_pressure(&analysis, &meta.loads),
        ));
        runs.push((scenario.name, analysis));
    }
    std::fs::create_dir_all(out).map_err(|e| format!("cannot create {}: {e}", out.display()))?;
    let dir = ResultsDir::open(out);
    let mut names = sabo_report::write_comparison(&dir, &runs).map_err(|e| e.to_string())?;
    names.extend(sabo_report::write_front_comparison(&dir, &fronts).map_err(|e| e.to_string())?);
    Ok(names.iter().map(|n| out.join(n)).collect())
}

/// What `failure.json` says about a diverged run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Failure {
    /// The scenario's name.
    pub scenario: String,
    /// Always `diverged`.
    pub reason: EndReason,
    /// Simulated time of detection (s).
    pub simulated_time_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// The time step (s).
    pub dt_s: f64,
    /// The critical step (s).
    pub critical_time_step_s: f64,
    /// Largest overlap seen (m).
    pub max_overlap_run_m: f64,
    /// Clamps and warnings so far.
    pub warnings: Vec<String>,
    /// The guard that stopped the run: step, particles, likely cause.
    pub guard: Option<GuardSummary>,
    /// The checkpoint of the state when it stopped, for inspection.
    pub checkpoint: Option<String>,
    /// What to try.
    pub advice: String,
}

/// Writes the `summary.json` of a run that did not finish (interrupted or
/// stopped by a guard), last, as a finished run's: its facts so far with
/// `status` set, what stopped it and the checkpoint it left.
pub(crate) fn write_partial_summary(dir: &ResultsDir, summary: &PartialSummary) -> io::Result<()> {
    let json = serde_json::to_string_pretty(summary).map_err(io::Error::other)?;
    dir.write_atomic(SUMMARY, format!("{json}\n").as_bytes())
}

/// Writes `failure.json` for a diverged run.
pub(crate) fn write_failure(dir: &ResultsDir, f: &Failure) -> io::Result<()> {
    let json = serde_json::to_string_pretty(f).map_err(io::Error::other)?;
    dir.write_atomic(FAILURE, format!("{json}\n").as_bytes())
}
