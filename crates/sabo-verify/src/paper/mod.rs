//! The paper's examples (section 3), each claim a case.

pub mod example1;
pub mod example2;
pub mod example3;

use std::path::Path;

use crate::case::Section;
use crate::{Mode, timed};

/// The examples of `mode`; runs go under `runs`. Quick: Example 1 (its
/// conservation checks guard the engine); full: also Examples 2 and 3,
/// the comparisons with the paper's reported values.
pub fn sections(mode: Mode, runs: &Path) -> Vec<Section> {
    let mut out = vec![timed("Example 1", || example1::run(runs))];
    if mode == Mode::Full {
        out.push(timed("Example 2", || example2::run(runs)));
        out.push(timed("Example 3", || example3::run(runs)));
    }
    out
}
