//! `sabo run`: loads the scenario (or the built-in Example 1), prepares
//! its results folder, builds the world with the program's own loads and
//! hands it to the driver ([`crate::driver::drive`]).

use std::path::{Path, PathBuf};

use sabo_core::Simulation;
use sabo_scenario::loads::LoadRegistry;
use sabo_scenario::{LoadOptions, LoadedScenario, ScenarioError};

use sabo_report::RunState;
use sabo_report::vtk::VtkSeries;

use crate::checkpoint_files;
use crate::cli::RunArgs;
use crate::driver::{Report, Session, drive};
use crate::failure::Failure;
use crate::output::{self, ResultsDir};
use crate::run_console::{particles, plural};
use crate::runner_state::RunnerState;
use crate::stages;

/// The paper's Example 1, built into the binary.
pub const EXAMPLE1: &str = include_str!("../../../scenarios/example1-179-circles.ron");
/// The name the built-in Example 1 has in messages.
pub(crate) const EXAMPLE1_NAME: &str = "<built-in scenarios/example1-179-circles.ron>";

/// Fault injection for the tests of panic isolation (a sweep's variant
/// that panics fails alone, locally and under MPI): a run whose scenario
/// is named as this variable says panics at its start, after taking its
/// folder's lock. Unset in any ordinary use.
pub const TEST_PANIC_VAR: &str = "SABO_TEST_PANIC";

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
    let prepare_err = |e: std::io::Error| Failure::io("cannot prepare the results folder", &dir_path, e);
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
        .map_err(|e| Failure::write(&dir_path, output::RESOLVED, e))?;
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
            .map_err(|e| Failure::write(&dir_path, "a ParaView snapshot", e))?;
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
    let mut sim = loaded.simulation(threads.map(|n| n as usize)).map_err(Failure::Build)?;
    sabo_scenario::loads::add_load_plugins(&loaded.scenario, registry, &mut sim);
    // A program's load left unordered against another (both adding to
    // `Force`) would make the results depend on the executor's order: a
    // program error, refused before the first step.
    sim.check_system_order().map_err(Failure::SystemOrder)?;
    Ok(sim)
}
