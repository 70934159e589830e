//! The paper's claims that our model does not reproduce, each with what we
//! found and why we think it differs (`crates/sabo-verify/disagreements.ron`).
//!
//! A listed case still fails and is shown as a failure with its numbers; the
//! list only tells a known disagreement with the paper from a new failure
//! (a regression), so `sabo-verify` can exit with [`EXIT_KNOWN`] instead of
//! 1 when every failure is a known one. The list is strict both ways: a
//! listed case that passes, or one that no longer exists, is an error (the
//! list must follow the model), and only the paper's comparison sections
//! (`PAPER_SECTIONS`) may be listed: a physics benchmark or Example 1's
//! conservation checks are never excused.

use serde::Deserialize;

use crate::case::Section;

/// The list, compiled in.
pub const LIST: &str = include_str!("../disagreements.ron");
/// The list's path in the repository, for messages.
pub(crate) const LIST_PATH: &str = "crates/sabo-verify/disagreements.ron";
/// Sections whose cases may be listed: the comparisons with the paper's
/// reported values (titles start with these).
pub(crate) const PAPER_SECTIONS: [&str; 2] = ["Example 2", "Example 3"];
/// Exit code when every failing case is a listed disagreement with the
/// paper and the list is current.
pub const EXIT_KNOWN: u8 = 3;

/// One listed disagreement.
#[derive(Clone, Debug, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Disagreement {
    /// The start of the section's title, one of `PAPER_SECTIONS`.
    pub section: String,
    /// The case's name in that section.
    pub case: String,
    /// What we found and why we think the model differs from the paper.
    pub why: String,
    /// A case only `--study` checks (Example 3 at a back pressure the full
    /// run does not use): no other mode misses it. Default false.
    #[serde(default)]
    pub study: bool,
}

/// Reads the list, checking that every entry names a paper section.
pub fn parse(text: &str) -> Result<Vec<Disagreement>, String> {
    let list: Vec<Disagreement> = ron::from_str(text).map_err(|e| format!("{LIST_PATH}: {e}"))?;
    for (k, d) in list.iter().enumerate() {
        if !PAPER_SECTIONS.contains(&d.section.as_str()) {
            return Err(format!(
                "{LIST_PATH}: entry {k} (`{}`): section `{}` may not be listed; allowed: {}",
                d.case,
                d.section,
                PAPER_SECTIONS.join(", ")
            ));
        }
    }
    Ok(list)
}

/// Marks the failing cases of `sections` that `list` names as known
/// disagreements (their explanation in [`crate::case::Case::known`]).
/// Returns the problems of the list against this run: a listed case that
/// passed, or a listed case missing from a section that ran.
pub fn apply(sections: &mut [Section], list: &[Disagreement], mode: crate::Mode) -> Vec<String> {
    let mut problems = vec![];
    for d in list {
        if d.study && mode != crate::Mode::Study {
            continue; // a case of the study only
        }
        let Some(sec) = sections.iter_mut().find(|s| s.title.starts_with(&d.section)) else {
            continue; // the section did not run (--quick, --only)
        };
        match sec.cases.iter_mut().find(|c| c.name == d.case) {
            Some(c) if c.pass => problems.push(format!(
                "{LIST_PATH}: `{}` / `{}` is listed as a disagreement but passes now: take it off the list",
                d.section, d.case
            )),
            Some(c) => c.known = Some(d.why.clone()),
            None => problems.push(format!(
                "{LIST_PATH}: `{}` / `{}` is listed but {} has no such case",
                d.section, d.case, sec.title
            )),
        }
    }
    problems
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{Case, Claim};

    const CLAIM: Claim<'static> = Claim {
        name: "K",
        checked: "c",
        source: "s",
        why: "w",
    };

    fn entry(section: &str, case: &str) -> Disagreement {
        Disagreement {
            section: section.into(),
            case: case.into(),
            why: "because".into(),
            study: false,
        }
    }

    /// The repository's list parses and names only paper sections.
    #[test]
    fn the_list_parses() {
        let list = parse(LIST).unwrap();
        assert!(list.iter().all(|d| !d.why.trim().is_empty()));
    }

    /// A physics benchmark cannot be excused.
    #[test]
    fn only_paper_sections_may_be_listed() {
        let err = parse(r#"[(section: "Example 1", case: "horizontal balance", why: "x")]"#).unwrap_err();
        assert!(err.contains("may not be listed") && err.contains("Example 2"), "{err}");
        assert!(parse(r#"[(section: "Example 2", case: "K", why: "x", typo: 1)]"#).is_err());
    }

    /// A listed failure is marked, a listed pass and a missing case are
    /// problems, an unlisted failure stays unmarked.
    #[test]
    fn apply_marks_and_reports() {
        let mut sec = Section::new("Example 2: shapes", "");
        sec.cases.push(Case::within(CLAIM, 1.0, 2.0, 0.5));
        sec.cases
            .push(Case::within(Claim { name: "ok", ..CLAIM }, 1.0, 2.0, 1.5));
        sec.cases
            .push(Case::within(Claim { name: "new", ..CLAIM }, 1.0, 2.0, 3.0));
        let mut sections = vec![sec];
        let study_only = Disagreement {
            study: true,
            ..entry("Example 2", "at 30 kPa")
        };
        let problems = apply(
            &mut sections,
            &[
                entry("Example 2", "K"),
                entry("Example 2", "ok"),
                entry("Example 2", "gone"),
                study_only.clone(),
            ],
            crate::Mode::Full,
        );
        assert_eq!(sections[0].cases[0].known.as_deref(), Some("because"));
        assert!(sections[0].cases[2].known.is_none());
        assert_eq!(problems.len(), 2, "{problems:?}");
        assert!(problems[0].contains("passes now") && problems[1].contains("no such case"));
        // A section that did not run is not a problem.
        assert!(apply(&mut sections, &[entry("Example 3", "K")], crate::Mode::Full).is_empty());
        // A case of the study is missed only by the study.
        let missed = apply(&mut sections, &[study_only], crate::Mode::Study);
        assert!(missed.len() == 1 && missed[0].contains("no such case"), "{missed:?}");
    }
}
