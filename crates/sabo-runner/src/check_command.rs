//! `sabo check FILE...`: validates scenarios and sweep files without
//! running anything.

use std::path::{Path, PathBuf};

use sabo_scenario::LoadOptions;
use sabo_scenario::loads::LoadRegistry;

use crate::cli::CheckArgs;
use crate::exit;
use crate::run_command::load;
use crate::run_console::{particles, plural};

/// `sabo check SWEEP`: the sweep file read and checked (axes, field
/// paths, combinations), every variant planned and loaded as a run would
/// load it (values), and the figures' columns checked, without running
/// anything; prints each problem, returns the exit code.
fn check_sweep(path: &Path, registry: &LoadRegistry) -> u8 {
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    let planned = sabo_sweep::plan::read(path).and_then(|def| {
        let out = PathBuf::from("results").join(&def.name);
        let sweep = sabo_sweep::plan::plan(path, def, &out, &options)?;
        sabo_sweep::plan::check_figures(&sweep)?;
        Ok(sweep)
    });
    let sweep = match planned {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            return exit::BAD_INPUT;
        }
    };
    let bad: Vec<&String> = sweep.variants.iter().filter_map(|v| v.error.as_ref()).collect();
    for e in &bad {
        eprintln!("{e}");
    }
    if !bad.is_empty() {
        eprintln!(
            "{}: {} of {} variants are bad (above); allowed: values every variant's scenario accepts",
            path.display(),
            bad.len(),
            sweep.variants.len()
        );
        return exit::BAD_INPUT;
    }
    println!(
        "{}: ok: sweep `{}`, {} of the base {}, {}",
        path.display(),
        sweep.def.name,
        plural(sweep.variants.len(), "variant"),
        sweep.def.base,
        plural(sweep.def.figures.len(), "figure")
    );
    exit::OK
}

/// `sabo check`: validates each file, a scenario or a sweep file (custom
/// loads against `registry`); the exit code is the worst.
pub fn check(args: &CheckArgs, registry: &LoadRegistry) -> u8 {
    let mut code = exit::OK;
    for path in &args.scenarios {
        if let Ok(src) = sabo_scenario::read_text(path, "file")
            && sabo_sweep::plan::is_sweep_text(&src)
        {
            code = code.max(check_sweep(path, registry));
            continue;
        }
        match load(Some(path), registry) {
            Ok(l) => {
                let s = &l.scenario;
                println!(
                    "{}: ok: `{}`, {}, {}, dt = {:e} s = {:.3} of the critical step {:.3e} s",
                    path.display(),
                    s.name,
                    particles(l.particles.len()),
                    plural(l.walls.len(), "wall"),
                    s.time.dt.si(),
                    s.time.dt.si() / l.critical_time_step,
                    l.critical_time_step
                );
                for w in &l.warnings {
                    println!("{}: warning: {w}", path.display());
                }
                if args.print_resolved {
                    print!("{}", sabo_scenario::to_ron_string(s));
                }
            }
            Err(e) => {
                eprintln!("{e}");
                code = code.max(e.exit_code());
            }
        }
    }
    code
}
