//! The paper's examples (section 3), each claim a case.

pub mod example1;
pub mod example2;
pub mod example3;

use std::path::Path;

use crate::case::Section;
use crate::{Mode, Plan};

/// The examples of `plan`; runs go under `runs`. Quick: Example 1 (its
/// conservation checks guard the engine); full: also Examples 2 and 3 as
/// ensembles, the comparisons with the paper's reported values, Example 3
/// at one back pressure; study: Example 3 at every back pressure of the
/// study (docs/verification.md).
pub fn sections(plan: &Plan, runs: &Path) -> Vec<Section> {
    let mut out = vec![];
    plan.run(&mut out, "Example 1", false, || example1::run(runs));
    plan.run(&mut out, "Example 2", true, || example2::run(runs));
    let pressures: &[f64] = match plan.mode {
        Mode::Study => &example3::STUDY_PRESSURES_KPA,
        _ => &example3::FULL_PRESSURES_KPA,
    };
    plan.run(&mut out, "Example 3", true, || example3::run(runs, pressures));
    out
}
