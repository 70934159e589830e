//! The paper's Example 3 (section 3 (3), Fig. 8): patterns A-E in a rigid
//! frame with the back storage sand pressure applied to the back-side
//! particles. Claims: the front-wall pressure per back pressure is
//! triangular (larger at the bottom) for A, B, D and near uniform for E.
//!
//! The claims need the back pressure in the scenarios; while
//! `scenarios/example3-*.ron` carry no load, the section says so and
//! checks nothing (it is reported as pending, not as passed).

use crate::case::Section;
use crate::runs::scenarios_dir;

/// The pattern files, under `scenarios/`.
pub const PATTERNS: [&str; 5] = [
    "example3-pattern-a.ron",
    "example3-pattern-b.ron",
    "example3-pattern-c.ron",
    "example3-pattern-d.ron",
    "example3-pattern-e.ron",
];

/// The section.
pub fn run() -> Section {
    let mut sec = Section::new(
        "Example 3: back pressure (pending)",
        "scenarios/example3-*.ron: patterns A-E of arrangement and particle angle in a rigid rectangular frame, \
         the back storage sand pressure applied to the back-side particles; the claims are Fig. 8c's: front-wall \
         pressure per back pressure triangular (lower third clearly above the upper third) for A, B, D, near \
         uniform for E.",
    );
    let unloaded: Vec<&str> = PATTERNS
        .iter()
        .copied()
        .filter(|f| {
            let path = scenarios_dir().join(f);
            sabo_scenario::load_file(&path)
                .is_ok_and(|l| l.scenario.loads.is_empty() && l.scenario.stages.iter().all(|st| st.loads.is_empty()))
        })
        .collect();
    sec.findings.push(format!(
        "Pending: {} of the {} Example 3 scenarios carry no back pressure yet ({}); the boundary loads exist on \
         main, the scenarios that use them do not. No Example 3 claim is checked in this report.",
        unloaded.len(),
        PATTERNS.len(),
        unloaded.join(", ")
    ));
    sec
}
