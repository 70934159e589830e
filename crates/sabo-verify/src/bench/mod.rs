//! The physics benchmarks beside the paper, each against its analytic or
//! published reference.

pub(crate) mod hex_packing;
pub mod janssen;
pub mod oblique;
pub mod repose;
pub mod restitution;
pub mod sliding;
pub mod toppling;

use std::path::Path;

use crate::Plan;
use crate::case::Section;

/// The benchmarks of `plan`, scenario runs written under `runs`. The
/// Janssen box (700 particles, about 20 s, and the angle-of-repose heap)
/// compares with Jaky's empirical K0, a claim rather than an exact
/// reference, so it runs in the full mode only.
pub fn sections(plan: &Plan, runs: &Path) -> Vec<Section> {
    let mut out = vec![];
    plan.run(&mut out, "Normal impact: restitution", false, restitution::run);
    plan.run(&mut out, "Oblique impact on a wall", false, oblique::run);
    plan.run(&mut out, "Sliding: stopping distance and rolling", false, sliding::run);
    plan.run(&mut out, "Ellipse toppling", false, toppling::run);
    plan.run(&mut out, "Static hexagonal packing", false, hex_packing::run);
    plan.run(&mut out, "Janssen and Jaky", true, || janssen::run(runs));
    out
}
