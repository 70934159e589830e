//! The integration tests of `sabo-core`, in one test binary (one link
//! instead of one per file: see docs/testing.md).

mod back_pressure;
mod box_equilibrium;
mod build_errors;
mod checkpoint;
mod conservation;
mod determinism;
mod guards;
mod impact;
mod plugin;
mod reorder;
mod rest_on_wall;
mod rolling;
mod sliding;
mod system_order;
mod tables;
