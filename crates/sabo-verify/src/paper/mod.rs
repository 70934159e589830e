//! The paper's examples (section 3), each claim a case.

pub mod example1;

use std::path::Path;

use crate::case::Section;
use crate::{Mode, timed};

/// The examples of `mode`; runs go under `runs`.
pub fn sections(_mode: Mode, runs: &Path) -> Vec<Section> {
    vec![timed("Example 1", || example1::run(runs))]
}
