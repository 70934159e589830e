//! `cargo xtask verify`: the paper's examples and the physics benchmarks
//! re-run, each claim checked against its expected value, and one report
//! (`target/verify/REPORT.md`, `target/verify/report.html`).
//!
//! - [`case`]: a [`case::Case`] is one checked claim: what is
//!   checked, the expected value and its source, the measured value, the
//!   tolerance and why, pass or fail; a [`case::Section`] groups
//!   the cases of one benchmark or example with its tables, figures and
//!   findings.
//! - [`bench`](mod@bench): the physics benchmarks, each against an analytic or
//!   published reference.
//! - [`paper`]: the paper's Examples 1-3.
//! - [`disagreements`]: the paper's claims our model does not reproduce,
//!   each explained; they fail, but are told apart from new failures.
//! - [`report`]: writes the two reports.
//!
//! The small worlds of the benchmarks are the core tests' own
//! (`sabo_test_support::physics`, crates/sabo-test-support), so a
//! benchmark and its test build the same scene.

pub mod base64;
pub mod bench;
pub mod case;
pub mod disagreements;
pub mod paper;
pub mod report;
pub mod runs;

use sabo_test_support::physics;

use std::path::Path;
use std::time::Instant;

use case::{Case, Claim, Section};

/// Which cases run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    /// The CI-sized subset: the physics benchmarks and Example 1.
    Quick,
    /// Everything, Example 3 at one back pressure (what CI runs).
    Full,
    /// Everything, Example 3 at every back pressure of the study
    /// (`--study`; about half an hour on two cores).
    Study,
}

/// Which sections run: the mode's, narrowed by `only`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Plan {
    /// The mode.
    pub mode: Mode,
    /// If not empty, only the sections whose title contains one of these
    /// (case-insensitive) run (`--only`), e.g. `janssen` or `example 2`.
    pub only: Vec<String>,
}

impl Plan {
    /// Runs the section `title` with [`timed`] into `out`, if the plan
    /// includes it and `full_only` does not exclude it from a quick plan.
    pub fn run(&self, out: &mut Vec<Section>, title: &str, full_only: bool, f: impl FnOnce() -> Section) {
        let wanted = self.only.is_empty()
            || self
                .only
                .iter()
                .any(|o| title.to_lowercase().contains(&o.to_lowercase()));
        if wanted && !(full_only && self.mode == Mode::Quick) {
            out.push(timed(title, f));
        }
    }
}

/// When the verification began (the first section's start), for the
/// progress lines.
static BEGAN: std::sync::OnceLock<Instant> = std::sync::OnceLock::new();

/// Runs `f`, timing it, with its progress lines on stderr (see
/// [`timed_with`]).
pub fn timed(title: &str, f: impl FnOnce() -> Section) -> Section {
    timed_with(title, f, &mut |line| eprintln!("{line}"))
}

/// Runs `f`, timing it; a panic inside becomes a failed case of a section
/// titled `title`, so one broken benchmark cannot hide the others. `log`
/// gets a progress line when the section starts (`verify: [mm:ss] TITLE
/// ...`, the minutes since the verification began: a section of Example 2
/// runs for minutes, and nothing else is printed meanwhile) and one when
/// it ends, with its cases passed and its time.
pub fn timed_with(title: &str, f: impl FnOnce() -> Section, log: &mut dyn FnMut(String)) -> Section {
    let began = *BEGAN.get_or_init(Instant::now);
    let clock = |now: Instant| {
        let s = now.duration_since(began).as_secs();
        format!("{:02}:{:02}", s / 60, s % 60)
    };
    log(format!("verify: [{}] {title} ...", clock(Instant::now())));
    let start = Instant::now();
    let mut sec = match std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)) {
        Ok(s) => s,
        Err(panic) => {
            let msg = panic
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| panic.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown panic".into());
            let mut s = Section::new(title, "");
            s.cases.push(Case::error(
                Claim {
                    name: "runs",
                    checked: "the section runs to the end",
                    source: "-",
                    why: "-",
                },
                &format!("panicked: {msg}"),
            ));
            s
        }
    };
    sec.wall_time_s = start.elapsed().as_secs_f64();
    log(format!(
        "verify: [{}] {} done: {}/{} pass, {:.1} s",
        clock(Instant::now()),
        sec.title,
        sec.passed().0,
        sec.passed().1,
        sec.wall_time_s
    ));
    sec
}

/// Every section of `plan`, scenario runs written under `out/runs`.
pub fn sections(plan: &Plan, out: &Path) -> Vec<Section> {
    let runs = out.join("runs");
    let mut all = bench::sections(plan, &runs);
    all.extend(paper::sections(plan, &runs));
    all
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_section_says_when_it_starts_and_when_it_ends() {
        let lines = std::cell::RefCell::new(Vec::<String>::new());
        let sec = timed_with(
            "Slow section",
            || {
                // The start line is out before the section's work begins.
                let before = lines.borrow().clone();
                assert_eq!(before.len(), 1, "{before:?}");
                assert!(
                    before[0].starts_with("verify: [") && before[0].ends_with("] Slow section ..."),
                    "{before:?}"
                );
                Section::new("Slow section", "")
            },
            &mut |l| lines.borrow_mut().push(l),
        );
        assert_eq!(sec.title, "Slow section");
        let lines = lines.into_inner();
        assert_eq!(lines.len(), 2, "{lines:?}");
        assert!(lines[1].contains("Slow section done: 0/0 pass"), "{lines:?}");
    }
}
