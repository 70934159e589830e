//! The names of a sweep's and an ensemble's own files in their results
//! folder (`sweep.csv`, `ensemble.json`, the figures' stems), and the
//! "wall" of `ensemble.json`'s quantities pooled over the side walls:
//! named here for the module that writes each file ([`crate::aggregate`],
//! [`crate::ensemble`]) and for the page that links them
//! ([`crate::page`]).

/// The aggregate table's file name.
pub const SWEEP_CSV: &str = "sweep.csv";

/// The statistics of every quantity, with each member's value.
pub const ENSEMBLE_JSON: &str = "ensemble.json";
/// The statistics as a table: one row per quantity and wall.
pub const ENSEMBLE_CSV: &str = "ensemble.csv";

/// What happened to each member in this run of the ensemble (as a
/// sweep's `sweep_report.json`).
pub const ENSEMBLE_REPORT: &str = "ensemble_report.json";
/// Each member's values: one row per seed, one column per quantity.
pub const ENSEMBLE_SEEDS_CSV: &str = "ensemble_seeds.csv";
/// The side walls' pressure against height as bands over the seeds.
pub const BAND_FIGURE: &str = "ensemble_wall_pressure";
/// The front wall's pressure per back pressure as a band (staged runs
/// with a back pressure).
pub const FRONT_BAND_FIGURE: &str = "ensemble_front_pressure";
/// K of every member, both readings and the aggregate.
pub const K_BY_SEED_FIGURE: &str = "ensemble_k_by_seed";

/// The "wall" name of the quantities pooled over the side walls.
pub const SIDES: &str = "sides";
