//! The integration tests of `sabo-report`, in one test binary (one link
//! instead of one per file: see docs/testing.md).

mod common;

mod hand_checked;
mod outputs;
