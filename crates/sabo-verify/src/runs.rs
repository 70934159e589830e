//! Scenario runs for the verification: a scenario file run through the
//! runner library into a results folder, read back and analysed, with its
//! figures.

use std::path::{Path, PathBuf};

use sabo_report::{Analysis, EndReason, RunRecord, Summary};
use sabo_runner::cli::RunArgs;

use crate::case::{Case, Claim, Figure, Section, num};

/// A finished run.
#[derive(Debug)]
pub struct FinishedRun {
    /// The scenario's name.
    pub name: String,
    /// Its results folder.
    pub dir: PathBuf,
    /// What `summary.json` says.
    pub summary: Summary,
    /// Its final state, read back from the folder.
    pub record: RunRecord,
    /// The analysis of its final state.
    pub analysis: Analysis,
}

impl FinishedRun {
    /// Whether the run ended at rest (not at its time limit).
    pub fn at_rest(&self) -> bool {
        self.summary.run.end_reason == EndReason::Rest
    }

    /// The run's figure `stem` (`force_chains`, `wall_pressure`,
    /// `k_vs_omega`) as a report figure, or `None` if it was not written.
    pub fn figure(&self, stem: &str, caption: &str) -> Option<Figure> {
        let svg = std::fs::read_to_string(self.dir.join(format!("{stem}.svg"))).ok()?;
        Some(Figure {
            file: format!("{}-{stem}", self.name),
            caption: caption.to_string(),
            svg,
        })
    }
}

/// The repository's `scenarios/` folder (the workspace root's).
pub fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// Runs the scenario `file` (relative to [`scenarios_dir`]) into
/// `out/<stem>` with the runner, then reads the folder back and analyses
/// it.
pub fn run_scenario(file: &str, out: &Path) -> Result<FinishedRun, String> {
    let path = scenarios_dir().join(file);
    let stem = Path::new(file)
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| file.to_string());
    let dir = out.join(&stem);
    let args = RunArgs {
        scenario: Some(path),
        out: Some(dir.clone()),
        threads: None,
        no_progress: true,
        seeds: None,
        jobs: None,
    };
    let report = sabo_runner::run::run(&args).map_err(|e| format!("{file}: {e}"))?;
    let (_, _, record) = sabo_runner::output::read_run(&dir)?;
    Ok(FinishedRun {
        name: stem,
        dir,
        summary: report.summary,
        analysis: sabo_report::analyse(&record),
        record,
    })
}

/// Runs every `(label, file)` into `out`; a run that fails is a failed
/// case of `sec`, the others are returned with their labels.
pub fn run_patterns<'a>(
    sec: &mut Section,
    patterns: impl IntoIterator<Item = (&'a str, &'a str)>,
    out: &Path,
) -> Vec<(&'a str, FinishedRun)> {
    let mut done = vec![];
    for (label, file) in patterns {
        match run_scenario(file, out) {
            Ok(r) => done.push((label, r)),
            Err(e) => sec.cases.push(Case::error(
                Claim {
                    name: label,
                    checked: "the scenario runs",
                    source: "-",
                    why: "-",
                },
                &e,
            )),
        }
    }
    done
}

/// The case "`run` ended at rest, not at its time limit", named `name`,
/// for one of the paper's runs (the paper runs each example to rest).
pub fn rest_case(name: &str, checked: &str, run: &FinishedRun) -> Case {
    rest_case_from(name, checked, "paper section 3: run to rest", run)
}

/// The case "`run` ended at rest", its expectation from `source`.
pub fn rest_case_from(name: &str, checked: &str, source: &str, run: &FinishedRun) -> Case {
    Case::holds(
        Claim {
            name,
            checked,
            source,
            why: "-",
        },
        "rest".into(),
        format!(
            "{:?} at {} s",
            run.summary.run.end_reason,
            num(run.summary.run.simulated_time_s)
        ),
        run.at_rest(),
    )
}
