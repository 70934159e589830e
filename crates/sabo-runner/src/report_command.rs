//! `sabo report DIR...`: rebuilds each results folder's report from its
//! files, or (`--compare`) draws several runs on one chart.

use std::path::PathBuf;

use crate::cli::ReportArgs;
use crate::driver::Report;
use crate::exit;
use crate::output;
use crate::run_console::print_report;

/// `sabo report`: rebuilds each folder's report, or compares them; the
/// exit code is the worst.
pub fn report(args: &ReportArgs) -> u8 {
    if args.compare {
        let out = args
            .out
            .clone()
            .unwrap_or_else(|| PathBuf::from("results").join("compare"));
        return match output::compare_dirs(&args.dirs, &out) {
            Ok(files) => {
                for f in files {
                    println!("wrote {}", f.display());
                }
                exit::OK
            }
            Err(e) => {
                eprintln!("{e}");
                exit::RUNTIME
            }
        };
    }
    let mut code = exit::OK;
    for dir in &args.dirs {
        match output::report_dir(dir) {
            Ok(summary) => print_report(&Report {
                dir: dir.clone(),
                summary,
            }),
            Err(e) => {
                eprintln!("{e}");
                code = exit::RUNTIME;
            }
        }
    }
    code
}
