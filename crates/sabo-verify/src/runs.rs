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
pub(crate) fn scenarios_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios")
}

/// Runs the scenario `file` (relative to [`scenarios_dir`]) into
/// `out/<stem>` with the runner, then reads the folder back and analyses
/// it.
pub(crate) fn run_scenario(file: &str, out: &Path) -> Result<FinishedRun, String> {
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
    // A scenario run takes up to minutes and prints nothing of its own
    // here (no progress bar, no log subscriber): a line before and after.
    eprintln!("verify:   running {file} ...");
    let t0 = std::time::Instant::now();
    let report = sabo_runner::run_command::run(&args).map_err(|e| format!("{file}: {e}"))?;
    eprintln!(
        "verify:   {file}: {:?} at t = {:.3} s, {:.1} s",
        report.summary.run.end_reason,
        report.summary.run.simulated_time_s,
        t0.elapsed().as_secs_f64()
    );
    let (_, meta, record) = sabo_runner::output::read_run(&dir)?;
    Ok(FinishedRun {
        name: stem,
        dir,
        summary: report.summary,
        analysis: sabo_report::analysis::analyse_loaded(&record, sabo_report::design::surcharge_force_n(&meta.loads)),
        record,
    })
}

/// The case "`run` ended at rest, not at its time limit", named `name`,
/// for one of the paper's runs (the paper runs each example to rest).
pub(crate) fn rest_case(name: &str, checked: &str, run: &FinishedRun) -> Case {
    rest_case_from(name, checked, "paper section 3: run to rest", run)
}

/// The case "`run` ended at rest", its expectation from `source`.
pub(crate) fn rest_case_from(name: &str, checked: &str, source: &str, run: &FinishedRun) -> Case {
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

/// The members each ensemble of the verification runs (docs/verification.md:
/// the pass rules assume at least this many).
pub(crate) const SEEDS: u32 = 5;

/// Scenario runs at once (each on one thread): all cores.
fn jobs() -> usize {
    std::thread::available_parallelism().map_or(1, |p| p.get())
}

/// A finished run read back from its folder `dir` (its summary rebuilt
/// from its files, as `sabo report` does, without writing).
pub(crate) fn read_finished(name: &str, dir: &Path) -> Result<FinishedRun, String> {
    let (_, meta, record) = sabo_runner::output::read_run(dir)?;
    let analysis = sabo_report::analysis::analyse_loaded(&record, sabo_report::design::surcharge_force_n(&meta.loads));
    let summary = sabo_report::summary::summary(&meta, &analysis, Vec::new());
    Ok(FinishedRun {
        name: name.to_string(),
        dir: dir.to_path_buf(),
        summary,
        record,
        analysis,
    })
}

/// An ensemble of the verification: a scenario over `SEEDS` seeds.
#[derive(Debug)]
pub struct Ensemble {
    /// The pattern's label.
    pub label: String,
    /// Its results folder.
    pub dir: PathBuf,
    /// The statistics over the seeds (`ensemble.json`).
    pub stats: sabo_sweep::ensemble::EnsembleSummary,
    /// Its finished members, in member order.
    pub members: Vec<FinishedRun>,
}

impl Ensemble {
    /// The statistics of `quantity` of `wall` (NaN statistics if absent).
    pub fn stat(&self, quantity: &str, wall: &str) -> sabo_sweep::ensemble::SeedStats {
        self.stats
            .get(quantity, wall)
            .map_or_else(|| sabo_sweep::ensemble::SeedStats::of([]), |q| q.stats)
    }

    /// Members that ended at rest, of those that finished.
    pub fn at_rest(&self) -> usize {
        self.members.iter().filter(|m| m.at_rest()).count()
    }

    /// The ensemble's figure `stem` (`ensemble_wall_pressure`, ..) as a
    /// report figure, if it was written.
    pub fn figure(&self, stem: &str, caption: &str) -> Option<Figure> {
        let svg = std::fs::read_to_string(self.dir.join(format!("{stem}.svg"))).ok()?;
        Some(Figure {
            file: format!("{}-{stem}", self.dir.file_name()?.to_string_lossy()),
            caption: caption.to_string(),
            svg,
        })
    }
}

/// One ensemble to run: its label, the folder name under the section's
/// runs, the scenario text and its name in messages.
#[derive(Clone, Debug)]
pub(crate) struct EnsembleInput {
    /// The pattern's label.
    pub label: String,
    /// Its folder under the section's runs.
    pub folder: String,
    /// The scenario text.
    pub source: String,
    /// Its file name in messages.
    pub file: String,
}

impl EnsembleInput {
    /// The scenario file `file` (relative to [`scenarios_dir`]) as it is.
    pub fn file(label: &str, file: &str) -> Result<Self, String> {
        let path = scenarios_dir().join(file);
        let source = std::fs::read_to_string(&path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        let folder = Path::new(file)
            .file_stem()
            .map(|s| s.to_string_lossy().into_owned())
            .unwrap_or_else(|| file.to_string());
        Ok(Self {
            label: label.to_string(),
            folder,
            source,
            file: format!("scenarios/{file}"),
        })
    }
}

/// Runs every input as an ensemble of `seeds` members under `out`, all
/// members in one pool on all cores; an ensemble that cannot run, or a
/// member that failed, is a failed case of `sec`; returns the finished
/// ensembles with their members read back.
pub(crate) fn run_ensembles(sec: &mut Section, inputs: &[EnsembleInput], seeds: u32, out: &Path) -> Vec<Ensemble> {
    let fail = |sec: &mut Section, name: &str, e: &str| {
        sec.cases.push(Case::error(
            Claim {
                name,
                checked: "the ensemble runs",
                source: "-",
                why: "-",
            },
            e,
        ))
    };
    // Fresh runs: a member left from an earlier verification of other
    // code would be taken as finished.
    for i in inputs {
        let _ = std::fs::remove_dir_all(out.join(&i.folder));
    }
    let specs: Vec<sabo_runner::ensemble::EnsembleSpec> = inputs
        .iter()
        .map(|i| sabo_runner::ensemble::EnsembleSpec {
            source: i.source.clone(),
            file: i.file.clone(),
            seeds,
            out: out.join(&i.folder),
        })
        .collect();
    let done = match sabo_runner::ensemble::run_many(&specs, jobs(), &sabo_runner::LoadRegistry::new()) {
        Ok(d) => d,
        Err(e) => {
            fail(sec, "ensembles", &e);
            return Vec::new();
        }
    };
    let mut out_list = Vec::new();
    for (input, d) in inputs.iter().zip(done) {
        for (folder, why) in &d.failures {
            fail(sec, &format!("{}: {folder}", input.label), why);
        }
        let stats = sabo_sweep::ensemble::summarise(&d.sweep, &d.out);
        let mut members = Vec::new();
        for m in stats.members.iter().filter(|m| m.status == "finished") {
            match read_finished(&format!("{}-{}", input.folder, m.folder), &d.out.join(&m.folder)) {
                Ok(r) => members.push(r),
                Err(e) => fail(sec, &format!("{}: {}", input.label, m.folder), &e),
            }
        }
        out_list.push(Ensemble {
            label: input.label.clone(),
            dir: d.out,
            stats,
            members,
        });
    }
    out_list
}

/// The case "every member of `e` ended at rest".
pub(crate) fn ensemble_rest_case(e: &Ensemble) -> Case {
    Case::holds(
        Claim {
            name: &format!("{}: rest", e.label),
            checked: "every member ends at rest, not at its time limit",
            source: "paper section 3: run to rest",
            why: "-",
        },
        format!("{} of {} at rest", e.stats.members.len(), e.stats.members.len()),
        format!("{} of {} at rest", e.at_rest(), e.stats.members.len()),
        e.at_rest() == e.stats.members.len(),
    )
}

/// The share of seeds (member index by member index) for which `holds`
/// is true: the pass rule of a qualitative claim (docs/verification.md).
pub fn share(n: usize, holds: impl Fn(usize) -> Option<bool>) -> (usize, usize) {
    let known: Vec<bool> = (0..n).filter_map(&holds).collect();
    (known.iter().filter(|b| **b).count(), known.len())
}

/// Fraction of seeds a qualitative claim must hold in (docs/verification.md).
pub(crate) const CLAIM_SHARE: f64 = 0.8;

/// The case of a qualitative claim that holds in `yes` of `n` seeds:
/// passes at [`CLAIM_SHARE`] or more.
pub(crate) fn share_case(claim: Claim<'_>, expected: String, detail: String, (yes, n): (usize, usize)) -> Case {
    Case::from_claim(
        claim,
        expected,
        format!("true in {yes} of {n} seeds; {detail}"),
        format!("at least {:.0}% of seeds", CLAIM_SHARE * 100.0),
        n > 0 && yes as f64 >= CLAIM_SHARE * n as f64,
    )
}

/// `[mean - 2 se, mean + 2 se]` of `s` overlaps `[lo, hi]`: the pass rule
/// of a value the paper gives (docs/verification.md).
pub fn overlaps(s: &sabo_sweep::ensemble::SeedStats, (lo, hi): (f64, f64)) -> bool {
    s.mean - 2.0 * s.se <= hi && s.mean + 2.0 * s.se >= lo
}

/// `mean +- sd (se e, n)` of `s`.
pub fn spread(s: &sabo_sweep::ensemble::SeedStats) -> String {
    format!("{} +- {} (se {}, n {})", num(s.mean), num(s.sd), num(s.se), s.n)
}
