//! The integration tests of `sabo-geom`, in one test binary (one link
//! instead of one per file: see docs/testing.md).

mod common;

mod cases;
mod closed_forms;
mod properties;
mod ray_reference;
mod reference;
mod symmetry;
mod warm_start;
