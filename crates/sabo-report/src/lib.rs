//! Analysis of a finished sabo run: the earth pressure on the frame's walls
//! (docs/physics.md section 6, paper eq. 23), written as CSV tables, a
//! `summary.json`, figures (SVG and PNG) and ParaView snapshots.
//!
//! The analysis works on plain data, a [`RunRecord`] (particles, contacts,
//! wall contacts, wall geometry, a few scenario facts), built either from a
//! live simulation at the end of a run ([`RunRecord::from_simulation`]) or
//! from the files of a results folder ([`read_record`]), so `sabo report
//! DIR` redoes from the folder alone what the run did. [`write_report`]
//! writes everything, `summary.json` last.
//!
//! The definitions (fill height `H`, depth, `sigma_vmax`, `d`, `P_h`, K by
//! eq. 23 in its height and depth readings, the aggregate K, K against the
//! measured stress, omega)
//! are in [`analysis`]; the measured stress profile (Love-Weber) in
//! [`stress`]; the files in docs/outputs.md.
//!
//! Modules: [`record`] (the data), [`analysis`], [`stress`], [`tables`]
//! and [`csv`] (the CSV files), [`summary`] (`summary.json`),
//! [`figures`] (SVG written by hand, text drawn as glyph outlines of a
//! bundled font, rasterised by resvg), [`vtk`] (`.vtp`/`.pvd`),
//! [`results_dir`] (file names, atomic writes), [`html`] (`results.html`,
//! the run's page: the numbers, the figures inline and the settling's
//! playback).

pub mod analysis;
pub mod csv;
pub mod design;
pub mod figures;
pub mod front_pressure;
pub mod grading;
pub mod history;
pub mod html;
pub mod meta;
pub mod record;
pub mod reference;
pub mod repose;
pub mod results_dir;
pub mod stress;
pub mod summary;
pub mod tables;
pub mod vtk;

pub use analysis::{Analysis, analyse};
pub use record::{RunFacts, RunRecord, RunState, WallGeometry};
pub use results_dir::ResultsDir;
pub use summary::{
    DiagnosticsSummary, EarthPressureCoefficient, EndReason, GuardSummary, LoadSummary, MovedWall, PartialSummary,
    RunInfo, RunMeta, RunStatus, ServoSummary, SidesEarthPressureCoefficient, StageSummary, Summary,
};

use results_dir as names;

/// The report in one import, `use sabo_report::prelude::*;`: a run's
/// record, its analysis, the results folder and its writers, the summary.
pub mod prelude {
    pub use crate::{
        Analysis, ReportError, ResultsDir, RunFacts, RunMeta, RunRecord, RunState, Summary, WallGeometry, analyse,
        read_meta, read_record, write_comparison, write_front_comparison, write_report, write_report_with_history,
    };
}

/// Why a report could not be made.
#[derive(Debug)]
pub enum ReportError {
    /// A file could not be read or written.
    Io(String, std::io::Error),
    /// A file is not what it should be.
    Format(String),
}

impl std::fmt::Display for ReportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::Io(what, e) => write!(f, "{what}: {e}"),
            Self::Format(s) => f.write_str(s),
        }
    }
}

impl std::error::Error for ReportError {}

/// What to write besides the analysis tables and the summary (the
/// scenario's `output` section).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ReportOptions {
    /// `particles.csv`.
    pub particles: bool,
    /// `wall_contacts.csv`.
    pub wall_contacts: bool,
    /// `contacts.csv`.
    pub contacts: bool,
    /// The figures.
    pub figures: bool,
    /// Render the figures side by side, one thread each, while the tables
    /// are written (false: one after another on the calling thread). The
    /// files are the same either way.
    pub parallel: bool,
}

impl Default for ReportOptions {
    fn default() -> Self {
        Self {
            particles: true,
            wall_contacts: true,
            contacts: true,
            figures: true,
            parallel: true,
        }
    }
}

/// A figure to draw: its file stem and the function that writes its SVG.
type FigureJob<'a> = (&'static str, Box<dyn Fn() -> String + Send + Sync + 'a>);

/// Draws a figure: its stem, SVG and PNG.
fn render(job: &FigureJob) -> Result<(&'static str, String, Vec<u8>), ReportError> {
    let (stem, draw) = job;
    let svg = draw();
    let png = figures::to_png(&svg, figures::PNG_SCALE)
        .map_err(|e| ReportError::Format(format!("cannot render {stem}.png: {e}")))?;
    Ok((stem, svg, png))
}

/// Writes `files` (name, bytes) into `dir` ([`ResultsDir::write_all_atomic`]).
fn write_files(dir: &ResultsDir, files: &[(String, Vec<u8>)]) -> Result<(), ReportError> {
    dir.write_all_atomic(files)
        .map_err(|e| ReportError::Io(format!("cannot write in {}", dir.path().display()), e))
}

/// The CSV tables of a run (name, bytes), in the order they are listed.
fn table_files(
    record: &RunRecord,
    analysis: &Analysis,
    fronts: &[front_pressure::FrontPressure],
    options: &ReportOptions,
) -> Vec<(String, Vec<u8>)> {
    let state = &record.state;
    let mut files = Vec::new();
    let mut table = |name: &str, text: String| files.push((name.to_string(), text.into_bytes()));
    if options.particles {
        table(names::PARTICLES, tables::particles_csv(state));
    }
    if options.wall_contacts {
        table(
            names::WALL_CONTACTS,
            tables::wall_contacts_csv(state, &record.walls, analysis),
        );
    }
    if options.contacts {
        table(names::CONTACTS, tables::contacts_csv(state));
    }
    table(names::WALL_PRESSURE, tables::wall_pressure_csv(analysis));
    table(
        names::EARTH_PRESSURE_COEFFICIENT,
        tables::earth_pressure_coefficient_csv(analysis),
    );
    table(names::STRESS_PROFILE, tables::stress_profile_csv(analysis));
    table(names::WALL_DESIGN, design::wall_design_csv(analysis));
    if !fronts.is_empty() {
        table(
            names::FRONT_PRESSURE_TABLE,
            front_pressure::front_pressure_csv(analysis, fronts),
        );
    }
    files
}

/// Writes the tables, the figures and, last, `summary.json` of a run into
/// `dir`; `extra_files` (e.g. the resolved scenario, the ParaView index)
/// are listed in the summary first. Returns the summary.
///
/// With [`ReportOptions::parallel`] each figure is drawn on a thread of its
/// own while this one writes the tables; the figures are written, in their
/// fixed order, when all are drawn.
///
/// The folder's `wall_history.csv`, if it has one, is read back and
/// written again with the figure and the summary's `convergence` drawn
/// from it (`sabo report DIR`); a run hands its history to
/// [`write_report_with_history`] instead.
pub fn write_report(
    dir: &ResultsDir,
    record: &RunRecord,
    meta: &RunMeta,
    options: &ReportOptions,
    extra_files: &[String],
) -> Result<Summary, ReportError> {
    let mut history = if dir.path().join(names::WALL_HISTORY).is_file() {
        let names: Vec<String> = record.walls.iter().map(|w| w.name.clone()).collect();
        let text = read(dir, names::WALL_HISTORY)?;
        let file = dir.path().join(names::WALL_HISTORY).display().to_string();
        Some(history::WallHistory::parse(&text, &file, &names)?)
    } else {
        None
    };
    write_report_with_history(dir, record, meta, options, extra_files, history.as_mut())
}

/// [`write_report`] with the run's time history `history`: its last row
/// is given the report's wall totals ([`history::WallHistory::set_last_walls`])
/// and it is written as `wall_history.csv`, drawn as `convergence.svg`
/// and `.png`, and summed up in the summary's `convergence`.
pub fn write_report_with_history(
    dir: &ResultsDir,
    record: &RunRecord,
    meta: &RunMeta,
    options: &ReportOptions,
    extra_files: &[String],
    history: Option<&mut history::WallHistory>,
) -> Result<Summary, ReportError> {
    let analysis = analysis::analyse_loaded(record, design::surcharge_force_n(&meta.loads));
    let history = history.map(|h| {
        h.set_last_walls(&analysis.walls);
        &*h
    });
    let fronts = front_pressure::front_pressure(&analysis, &meta.loads);
    let mut jobs: Vec<FigureJob> = Vec::new();
    if options.figures {
        let (r, a, f) = (record, &analysis, &fronts);
        jobs.push((names::FORCE_CHAINS, Box::new(move || figures::force_chains(r, a))));
        jobs.push((
            names::WALL_PRESSURE_FIGURE,
            Box::new(move || figures::wall_pressure(r, a)),
        ));
        jobs.push((names::K_VS_OMEGA, Box::new(move || figures::k_vs_omega(r, a))));
        if !fronts.is_empty() {
            jobs.push((
                names::FRONT_PRESSURE_FIGURE,
                Box::new(move || figures::front_pressure(r, a, f)),
            ));
        }
        if let Some(h) = history.filter(|h| h.rows.len() >= 2) {
            jobs.push((
                names::CONVERGENCE_FIGURE,
                Box::new(move || figures::convergence::convergence(&r.facts.scenario, h)),
            ));
        }
    }
    let (table_files, written, drawn) = std::thread::scope(|s| {
        let threads: Vec<_> = if options.parallel {
            jobs.iter().map(|job| Some(s.spawn(move || render(job)))).collect()
        } else {
            jobs.iter().map(|_| None).collect()
        };
        let mut table_files = table_files(record, &analysis, &fronts, options);
        if let Some(h) = history {
            table_files.push((names::WALL_HISTORY.to_string(), h.to_csv().into_bytes()));
        }
        let written = write_files(dir, &table_files);
        let drawn: Vec<_> = threads
            .into_iter()
            .zip(&jobs)
            .map(|(thread, job)| match thread {
                Some(t) => t.join().unwrap_or_else(|panic| std::panic::resume_unwind(panic)),
                None => render(job),
            })
            .collect();
        (table_files, written, drawn)
    });
    written?;
    let mut figure_files = Vec::new();
    for figure in drawn {
        let (stem, svg, png) = figure?;
        figure_files.push((format!("{stem}.svg"), svg.into_bytes()));
        figure_files.push((format!("{stem}.png"), png));
    }
    write_files(dir, &figure_files)?;
    let mut files: Vec<String> = extra_files.to_vec();
    files.extend(
        table_files
            .into_iter()
            .chain(figure_files.iter().cloned())
            .map(|(name, _)| name),
    );
    files.push(html::RESULTS_HTML.to_string());
    files.push(names::SUMMARY.to_string());
    let mut s = summary::summary(meta, &analysis, files);
    s.convergence = history.and_then(history::WallHistory::convergence);
    // The page shows the summary's numbers as summary.json writes them.
    let value = serde_json::to_value(&s).map_err(|e| ReportError::Format(e.to_string()))?;
    let svgs: Vec<(&str, String)> = figure_files
        .iter()
        .filter_map(|(name, bytes)| {
            let stem = name.strip_suffix(".svg")?;
            Some((stem, String::from_utf8_lossy(bytes).into_owned()))
        })
        .collect();
    let playback = html::playback::playback(dir.path(), &record.state, &record.walls);
    let page = html::run::run_page(&value, &svgs, &playback);
    write_files(dir, &[(html::RESULTS_HTML.to_string(), page.into_bytes())])?;
    let json = serde_json::to_string_pretty(&s).map_err(|e| ReportError::Format(e.to_string()))?;
    write_files(dir, &[(names::SUMMARY.to_string(), format!("{json}\n").into_bytes())])?;
    Ok(s)
}

fn read(dir: &ResultsDir, name: &str) -> Result<String, ReportError> {
    dir.read(name)
        .map_err(|e| ReportError::Io(format!("cannot read {}", dir.path().join(name).display()), e))
}

/// Reads the run's own facts back from an existing `summary.json`.
pub fn read_meta(dir: &ResultsDir) -> Result<RunMeta, ReportError> {
    let text = read(dir, names::SUMMARY)?;
    serde_json::from_str(&text).map_err(|e| {
        ReportError::Format(format!(
            "{}: not a sabo summary: {e}",
            dir.path().join(names::SUMMARY).display()
        ))
    })
}

/// Reads a run's record from the tables of a results folder: the final
/// state from `particles.csv`, `contacts.csv` and `wall_contacts.csv`, with
/// the scenario facts and walls given (from `scenario.resolved.ron`).
pub fn read_record(
    dir: &ResultsDir,
    facts: RunFacts,
    walls: Vec<WallGeometry>,
    time_s: f64,
) -> Result<RunRecord, ReportError> {
    let p = read(dir, names::PARTICLES)?;
    let c = read(dir, names::CONTACTS)?;
    let w = read(dir, names::WALL_CONTACTS)?;
    let state = tables::read_state(
        (&p, names::PARTICLES),
        (&c, names::CONTACTS),
        (&w, names::WALL_CONTACTS),
        &walls,
        time_s,
    )?;
    Ok(RunRecord { facts, walls, state })
}

/// Writes several runs' front wall pressure per back pressure
/// (`front_pressure_comparison.svg`, `.png`, `.csv`, Fig. 8 (c)) when any
/// run has a pressure load; returns the file names (none without).
pub fn write_front_comparison(
    dir: &ResultsDir,
    runs: &[(String, Vec<front_pressure::FrontPressure>)],
) -> Result<Vec<String>, ReportError> {
    if runs.iter().all(|(_, f)| f.is_empty()) {
        return Ok(Vec::new());
    }
    let stem = front_pressure::FRONT_COMPARISON;
    let svg = figures::front_comparison(runs);
    let png = figures::to_png(&svg, figures::PNG_SCALE)
        .map_err(|e| ReportError::Format(format!("cannot render {stem}.png: {e}")))?;
    let files = [
        (format!("{stem}.svg"), svg.into_bytes()),
        (format!("{stem}.png"), png),
        (format!("{stem}.csv"), front_pressure::comparison_csv(runs).into_bytes()),
    ];
    write_files(dir, &files)?;
    Ok(files.into_iter().map(|(n, _)| n).collect())
}

/// The comparison chart's file stem (`.svg`, `.png`) and table.
pub const COMPARISON: &str = "pressure_comparison";

/// Writes the side-wall profiles of several runs (`(label, analysis)`) on
/// one chart, `pressure_comparison.svg` and `.png`, and the numbers behind
/// it, `pressure_comparison.csv` (the mean over each run's side walls, in
/// bins of [`figures::COMPARE_MERGE`] profile bins); returns the file
/// names.
pub fn write_comparison(dir: &ResultsDir, runs: &[(String, Analysis)]) -> Result<Vec<String>, ReportError> {
    let svg = figures::compare(runs);
    let png = figures::to_png(&svg, figures::PNG_SCALE)
        .map_err(|e| ReportError::Format(format!("cannot render {COMPARISON}.png: {e}")))?;
    let mut w = csv::Writer::new(&["run", "from_m", "to_m", "centre_m", "side_walls", "mean_pressure_pa"]);
    for (label, bins) in figures::side_wall_means(runs) {
        for (from, to, count, p) in bins {
            w.row(&[
                csv::text(&label),
                csv::num(from),
                csv::num(to),
                csv::num(0.5 * (from + to)),
                count.to_string(),
                csv::num(p),
            ]);
        }
    }
    let files = [
        (format!("{COMPARISON}.svg"), svg.into_bytes()),
        (format!("{COMPARISON}.png"), png),
        (format!("{COMPARISON}.csv"), w.finish().into_bytes()),
    ];
    write_files(dir, &files)?;
    Ok(files.into_iter().map(|(n, _)| n).collect())
}
