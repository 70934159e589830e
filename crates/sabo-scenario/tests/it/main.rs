//! The integration tests of `sabo-scenario`, in one test binary (one link
//! instead of one per file: see docs/testing.md).

mod fuzz;
mod limits;
mod load_kinds;
mod output_settings;
mod packings;
mod scenarios_folder;
mod statics;
