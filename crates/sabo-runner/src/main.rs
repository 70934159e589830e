//! The `sabo` binary; see the `sabo_runner` library for what it does.

use std::process::ExitCode;

fn main() -> ExitCode {
    ExitCode::from(sabo_runner::main_with_args(std::env::args_os()))
}
