//! The `sabo sweep` command: a sweep run here, or over the ranks of an MPI
//! launcher (`crate::sweep_mpi`, feature `mpi`), its error printed and
//! its exit code returned. The variant pool both use is [`crate::sweep`].

use sabo_scenario::loads::LoadRegistry;

use crate::cli::SweepArgs;
#[cfg(not(feature = "mpi"))]
use crate::exit;
#[cfg(not(feature = "mpi"))]
use crate::sweep::sweep_local;

/// `sabo sweep`: plans, runs and aggregates; returns the exit code (0 all
/// finished, 2 a bad sweep file or a variant with a bad value, 1 a
/// variant failed at run time, 130 interrupted). Under an MPI launcher
/// the variants spread over its ranks (feature `mpi`), or, without the
/// feature, the sweep refuses to run K times over.
pub fn sweep(args: &SweepArgs, registry: &LoadRegistry) -> u8 {
    #[cfg(feature = "mpi")]
    let result = crate::sweep_mpi::sweep(args, registry);
    #[cfg(not(feature = "mpi"))]
    let result = match crate::mpi_launch::launched_ranks() {
        Some(launch) => Err((exit::BAD_INPUT, launch.refusal())),
        None => sweep_local(args, registry),
    };
    report_error(result)
}

/// The exit code of a sweep's result, its error printed.
pub(crate) fn report_error(result: Result<u8, (u8, String)>) -> u8 {
    match result {
        Ok(code) => code,
        Err((code, e)) => {
            eprintln!("{e}");
            code
        }
    }
}
