//! `sabo-hydrostatic`: the `sabo` program with the hydrostatic back
//! pressure registered as `"hydrostatic"`. Same commands as `sabo`:
//! `cargo run -p sabo-example-hydrostatic -- run my-scenario.ron`.

use std::process::ExitCode;

use sabo_example_hydrostatic::Hydrostatic;

fn main() -> ExitCode {
    sabo_runner::Runner::new().with_load(Hydrostatic).main()
}
