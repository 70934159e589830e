//! The physics benchmarks beside the paper, each against its analytic or
//! published reference.

pub mod hex_packing;
pub mod janssen;
pub mod oblique;
pub mod restitution;
pub mod sliding;
pub mod toppling;

use crate::case::Section;
use crate::{Mode, timed};

/// The benchmarks of `mode`. The Janssen box (700 particles, about 20 s)
/// compares with Jaky's empirical K0, a claim rather than an exact
/// reference, so it runs in the full mode only.
pub fn sections(mode: Mode) -> Vec<Section> {
    let mut out = vec![
        timed("Normal impact: restitution", restitution::run),
        timed("Oblique impact on a wall", oblique::run),
        timed("Sliding: stopping distance and rolling", sliding::run),
        timed("Ellipse toppling", toppling::run),
        timed("Static hexagonal packing", hex_packing::run),
    ];
    if mode == Mode::Full {
        out.push(timed("Janssen and Jaky", janssen::run));
    }
    out
}
