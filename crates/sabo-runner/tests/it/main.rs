//! The integration tests of `sabo-runner`, in one test binary (one link
//! instead of one per file: see docs/testing.md).

mod common;

mod bad_input;
mod end_to_end;
mod html;
mod reliability;
mod report;
mod robust;
mod stages;
mod sweep;
mod sweep_mpi;
