//! Parameter sweeps of sabo scenarios: many runs of one base scenario
//! with some of its fields changed, and the table and design chart of
//! their results.
//!
//! A sweep file ([`schema::SweepFile`], RON; reference in
//! docs/sweeps.md) names a base scenario and axes: a scenario field by
//! its path (`material.friction`, `fill[0].grain.aspect_ratio`,
//! `loads[0].pressure`, `seed`) with a list or a range of values,
//! combined as a product or as explicit rows, each combination repeated
//! for a list of seeds. [`plan::plan`] expands it into variants: each
//! variant's scenario is the base with the axis values written into its
//! parsed field tree ([`field_path`]), so every field works without a
//! table of fields, and is then checked by the normal scenario loader.
//! A bad value is that variant's own error (file, variant, path, what is
//! allowed); the other variants are not affected.
//!
//! Running the variants is the runner's job (`sabo sweep`); this crate
//! then reads each finished run's `summary.json` into one row of
//! `sweep.csv` and draws the design charts ([`aggregate`]).
//!
//! An ensemble ([`ensemble`], `sabo run SCENARIO --seeds N`) is the same
//! machinery over one scenario and N seeds: its members are planned as a
//! sweep's variants are, run by the same worker pool and resumed the same
//! way, and gathered as statistics over the seeds (`ensemble.json`,
//! `ensemble.csv`, pressure bands).

pub mod aggregate;
pub mod ensemble;
pub mod field_path;
pub mod names;
pub mod page;
pub mod plan;
pub mod schema;
pub mod summary;
pub mod table;

pub use names::SWEEP_CSV;
pub use plan::{Kind, Sweep, Variant, plan_file};
pub use schema::SweepFile;
pub use table::Table;

/// Sweeps and ensembles in one import, `use sabo_sweep::prelude::*;`: the
/// sweep file, its plan and the table of results.
pub mod prelude {
    pub use crate::{Kind, Sweep, SweepFile, Table, Variant, plan_file};
}

/// The name of a variant's scenario file in its folder (the input that
/// `sabo run` reads; the run writes its resolved form beside it).
pub const VARIANT_SCENARIO: &str = "scenario.ron";
