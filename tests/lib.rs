//! End-to-end tests of the whole tool live beside this file (`tests/*.rs`):
//! a scenario file from `scenarios/` is loaded, built into the engine, run
//! and checked against what the paper claims. This library only gives the
//! tests a home; it has no code.
