//! The angle of repose of the Janssen box's discs
//! (`scenarios/verify/repose-collapse.ron`): the friction angle of the
//! assembly, which Jaky's `K0 = 1 - sin(phi)` needs (the friction of one
//! contact, `atan(mu)`, is not the friction of the assembly: discs roll).
//!
//! A layer of the discs collapses when its right wall is removed and comes
//! to rest as a heap; its free surface (the highest point of the particles
//! in each column of width `SURFACE_BIN`) is fitted by a straight line
//! from the heap's top down to the toe, between [`BAND`] of its height. The
//! slope's angle is the angle of repose (Nedderman, *Statics and Kinematics
//! of Granular Materials*, 1992, ch. 1: the usual measure of the friction
//! angle of a loose cohesionless material).

use std::path::Path;

pub use sabo_report::repose::{BAND, Slope, fit_slope, surface};

use crate::runs::{FinishedRun, run_scenario};

/// The scenario, under `scenarios/`.
pub const SCENARIO: &str = "verify/repose-collapse.ron";
/// Width of the columns in which the free surface is read (m): a mean disc
/// diameter, so every column holds a surface particle.
pub(crate) const SURFACE_BIN: f64 = 0.04;

/// Runs the collapse into `out` and fits the heap's slope.
pub fn measure(out: &Path) -> Result<(FinishedRun, Slope), String> {
    let run = run_scenario(SCENARIO, out)?;
    let slope = fit_slope(&surface(&run.record.state.particles, SURFACE_BIN), BAND)
        .ok_or("the heap's free surface has fewer than three columns on its slope")?;
    Ok((run, slope))
}
