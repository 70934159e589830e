//! The physics benchmarks beside the paper, each against its analytic or
//! published reference.

pub mod hex_packing;
pub mod janssen;
pub mod oblique;
pub mod restitution;
pub mod sliding;
pub mod toppling;

use std::path::Path;

use crate::case::Section;
use crate::{Mode, timed};

/// The benchmarks of `mode`; scenario runs go under `runs`. The Janssen
/// box (700 particles, about 15 s) runs in the full mode only.
pub fn sections(mode: Mode, runs: &Path) -> Vec<Section> {
    let mut out = vec![
        timed("Normal impact: restitution", restitution::run),
        timed("Oblique impact on a wall", oblique::run),
        timed("Sliding: stopping distance and rolling", sliding::run),
        timed("Ellipse toppling", toppling::run),
        timed("Static hexagonal packing", hex_packing::run),
    ];
    if mode == Mode::Full {
        out.push(timed("Janssen and Jaky", || janssen::run(runs)));
    }
    out
}
