//! `sabo-verify [--quick] [--only NAME]... [--out DIR]`: runs the verification cases and
//! writes `DIR/REPORT.md` and `DIR/report.html` (default `target/verify`).
//! Exit code: 0 if every case passes; 3 if every failing case is a listed
//! disagreement with the paper ([`sabo_verify::disagreements`]); 1 if any
//! other case fails or the list is out of date; 2 on bad usage. `cargo xtask verify` builds
//! and runs it in release mode.

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use sabo_verify::disagreements::{self, EXIT_KNOWN};
use sabo_verify::report::{self, RunInfo};
use sabo_verify::{Mode, Plan, sections};

const USAGE: &str = "usage: sabo-verify [--quick | --study] [--only NAME]... [--out DIR]\n\n  --quick      the CI-sized subset \
                     (physics benchmarks and Example 1)\n  --study      everything, Example 3 at every back pressure of \
                     the study (3, 10, 30 kPa) instead of 10 kPa alone\n  --only NAME  only the sections whose title contains NAME \
                     (case-insensitive, repeatable; e.g. janssen, \"example 2\"); the report then covers only \
                     those\n  --out DIR    where the report goes (default target/verify)";

fn main() -> ExitCode {
    let mut mode = Mode::Full;
    let mut only = vec![];
    let mut out = PathBuf::from("target/verify");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--quick" => mode = Mode::Quick,
            "--study" => mode = Mode::Study,
            "--only" => match args.next() {
                Some(name) => only.push(name),
                None => {
                    eprintln!("sabo-verify: --only needs a section name\n\n{USAGE}");
                    return ExitCode::from(2);
                }
            },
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
    let list = match disagreements::parse(disagreements::LIST) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("sabo-verify: {e}");
            return ExitCode::from(2);
        }
    };
    let started = Instant::now();
    let plan = Plan { mode, only };
    let mut all = sections(&plan, &out);
    if all.is_empty() {
        eprintln!(
            "sabo-verify: no section matches --only {}\n\n{USAGE}",
            plan.only.join(", ")
        );
        return ExitCode::from(2);
    }
    let (label, command) = match mode {
        Mode::Quick => ("quick", "cargo xtask verify --quick"),
        Mode::Full => ("full", "cargo xtask verify"),
        Mode::Study => ("study", "cargo xtask verify --study"),
    };
    let problems = disagreements::apply(&mut all, &list, mode);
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
    let known = report::known_total(&all);
    println!(
        "verify ({label}): {passed} of {total} cases pass ({known} failures are known disagreements with the paper) \
         in {:.1} s; report: {} and {}",
        info.wall_time_s,
        out.join("REPORT.md").display(),
        out.join("report.html").display()
    );
    for sec in &all {
        for c in sec.cases.iter().filter(|c| !c.pass) {
            let kind = if c.known.is_some() { "KNOWN" } else { "FAIL" };
            println!(
                "  {kind} {} / {}: expected {}, measured {}",
                sec.title, c.name, c.expected, c.measured
            );
        }
    }
    for p in &problems {
        println!("  LIST {p}");
    }
    if !problems.is_empty() || passed + known < total {
        ExitCode::FAILURE
    } else if known > 0 {
        println!(
            "verify: every failure is a known disagreement with the paper (exit code {EXIT_KNOWN}); no new failure"
        );
        ExitCode::from(EXIT_KNOWN)
    } else {
        ExitCode::SUCCESS
    }
}
