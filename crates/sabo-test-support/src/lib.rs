//! What the tests share, in one place instead of `#[path]` includes
//! across crates: the small worlds of sabo-core's analytic physics tests,
//! which the physics benchmarks of `cargo xtask verify` run too
//! ([`physics`]), and the frames and disc lattices of the core's tests,
//! benchmarks and examples ([`worlds`]).
//!
//! A dev-dependency of sabo-core (its integration tests, benches and
//! examples) and a dependency of sabo-verify; nothing that ships depends
//! on it.

pub mod physics;
pub mod worlds;
