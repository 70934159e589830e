//! `sabo-verify [--quick] [--out DIR]`: runs the verification cases and
//! writes `DIR/REPORT.md` and `DIR/report.html` (default `target/verify`);
//! exits 1 if any case fails, 2 on bad usage. `cargo xtask verify` builds
//! and runs it in release mode.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use sabo_verify::report::{self, RunInfo};
use sabo_verify::{Mode, sections};

const USAGE: &str = "usage: sabo-verify [--quick] [--out DIR]\n\n  --quick    the CI-sized subset (physics \
                     benchmarks and Example 1)\n  --out DIR  where the report goes (default target/verify)";

fn main() -> ExitCode {
    let mut mode = Mode::Full;
    let mut out = PathBuf::from("target/verify");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => mode = Mode::Quick,
            "--out" => match args.next() {
                Some(d) => out = PathBuf::from(d),
                None => {
                    eprintln!("sabo-verify: --out needs a folder\n\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
            "-h" | "--help" => {
                println!("{USAGE}");
                return ExitCode::SUCCESS;
            }
            other => {
                eprintln!("sabo-verify: unknown argument `{other}`\n\n{USAGE}");
                return ExitCode::from(2);
            }
        }
    }
    let started = Instant::now();
    let all = sections(mode, &out);
    let (label, command) = match mode {
        Mode::Quick => ("quick", "cargo xtask verify --quick"),
        Mode::Full => ("full", "cargo xtask verify"),
    };
    let info = RunInfo {
        mode: label.into(),
        command: command.into(),
        wall_time_s: started.elapsed().as_secs_f64(),
    };
    if let Err(e) = report::write(&out, &all, &info) {
        eprintln!("sabo-verify: cannot write the report in {}: {e}", out.display());
        return ExitCode::FAILURE;
    }
    let (passed, total) = report::totals(&all);
    println!(
        "verify ({label}): {passed} of {total} cases pass in {:.1} s; report: {} and {}",
        info.wall_time_s,
        out.join("REPORT.md").display(),
        out.join("report.html").display()
    );
    for sec in &all {
        for c in sec.cases.iter().filter(|c| !c.pass) {
            println!(
                "  FAIL {} / {}: expected {}, measured {}",
                sec.title, c.name, c.expected, c.measured
            );
        }
    }
    if passed == total {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
