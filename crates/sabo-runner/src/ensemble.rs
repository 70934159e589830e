//! `sabo run SCENARIO --seeds N` (or a scenario's `ensemble: (seeds: N)`):
//! the scenario run once per seed ([`sabo_sweep::ensemble`]), `--jobs`
//! members at once on the sweep's worker pool, each in
//! `DIR/seed-<s>/`, then `ensemble.json`, `ensemble.csv`,
//! `ensemble_seeds.csv`, the bands and K by seed, and the statistics on
//! the console. Resumable as a sweep is: the same command again runs only
//! the members without a finished summary of the same scenario.

use std::path::PathBuf;
use std::time::Instant;

use sabo_scenario::LoadOptions;
use sabo_scenario::loads::LoadRegistry;
use sabo_sweep::Sweep;
use sabo_sweep::ensemble::{EnsembleSummary, SIDES, summarise};

use crate::cli::RunArgs;
use crate::exit;
use crate::output::ResultsDir;
use crate::run::{EXAMPLE1, EXAMPLE1_NAME};
use crate::sweep::{Board, prepare_all, run_local, run_pool};

/// What happened to each member in this run of the ensemble (as a
/// sweep's `sweep_report.json`).
pub const ENSEMBLE_REPORT: &str = "ensemble_report.json";

/// The scenario's text and its name in messages: the file's, or the
/// built-in Example 1's.
fn source(args: &RunArgs) -> Result<(String, String), String> {
    match &args.scenario {
        Some(p) => std::fs::read_to_string(p)
            .map(|s| (s, p.display().to_string()))
            .map_err(|e| format!("{}: cannot read the scenario: {e}", p.display())),
        None => Ok((EXAMPLE1.to_string(), EXAMPLE1_NAME.to_string())),
    }
}

/// How many members `sabo run` runs: `--seeds`, else the scenario's
/// `ensemble.seeds`; `None` for one plain run (also when the scenario
/// cannot be read or parsed: the plain run reports why).
pub fn members(args: &RunArgs) -> Option<u32> {
    if let Some(n) = args.seeds {
        return (n > 1).then_some(n);
    }
    let (src, file) = source(args).ok()?;
    let (s, _) = sabo_scenario::parse_str(&src, &file).ok()?;
    s.ensemble.map(|e| e.seeds).filter(|&n| n > 1)
}

/// Runs the ensemble of `n` members of `args`' scenario with the
/// program's own loads `registry`; returns the exit code (0 every member
/// finished, 2 bad input, 1 a member failed at run time, 130
/// interrupted).
pub fn run(args: &RunArgs, n: u32, registry: &LoadRegistry) -> u8 {
    match run_members(args, n, registry) {
        Ok(code) => code,
        Err((code, e)) => {
            eprintln!("{e}");
            code
        }
    }
}

fn run_members(args: &RunArgs, n: u32, registry: &LoadRegistry) -> Result<u8, (u8, String)> {
    let started = Instant::now();
    if let Some(launch) = crate::mpi_launch::launched_ranks() {
        return Err((
            exit::BAD_INPUT,
            format!(
                "sabo run --seeds: started as one of {} ranks ({}={}); an ensemble runs on this machine's cores \
                 (--jobs). Over MPI ranks, run a sweep file with `replicates` (docs/sweeps.md) instead",
                launch.ranks, launch.variable, launch.ranks
            ),
        ));
    }
    let (src, file) = source(args).map_err(|e| (exit::BAD_INPUT, e))?;
    let name = sabo_scenario::parse_str(&src, &file)
        .map_err(|e| (e.exit_code(), e.to_string()))?
        .0
        .name;
    let out = args.out.clone().unwrap_or_else(|| PathBuf::from("results").join(&name));
    // A plain run's files in the folder would be read as this ensemble's.
    ResultsDir::prepare(&out).map_err(|e| {
        (
            exit::RUNTIME,
            format!("cannot prepare the results folder {}: {e}", out.display()),
        )
    })?;
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    let sweep = sabo_sweep::ensemble::plan(&src, &file, n, &out, &options).map_err(|e| (exit::BAD_INPUT, e))?;
    let planned = prepare_all(sweep, out, started)?;
    run_local(planned, args.jobs, args.no_progress, registry)
}

/// `mean +- se (sd s, median m, 5-95 % lo-hi, n)` of a quantity.
fn spread(e: &EnsembleSummary, quantity: &str, wall: &str, digits: usize) -> Option<String> {
    let q = e.get(quantity, wall)?;
    let s = &q.stats;
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.digits$}")
        } else {
            "-".into()
        }
    };
    Some(format!(
        "{} +- {} (sd {}, median {}, 5-95 % {} to {}, n = {})",
        f(s.mean),
        f(s.se),
        f(s.sd),
        f(s.median),
        f(s.p05),
        f(s.p95),
        s.n
    ))
}

/// Prints the ensemble's statistics: K of the side walls pooled and per
/// wall in both readings of eq. 23 and the aggregate (mean +- standard
/// error over the seeds), each wall's thrust, its height and the moment
/// about its foot, the balance with the loads, the front wall's pressure
/// and thrust per back pressure, and the warnings.
pub fn print_statistics(sweep: &Sweep, out: &std::path::Path) {
    let e = summarise(sweep, out);
    println!(
        "ensemble {}: {} members, {} finished ({} at rest); statistics over the seeds, mean +- standard error",
        e.ensemble,
        e.members.len(),
        e.finished,
        e.at_rest
    );
    let readings = [
        (
            "k_height_mean",
            "K, height reading (eq. 23 as the paper writes it), mean",
        ),
        ("k_height_median", "K, height reading, median"),
        ("k_depth_mean", "K, depth reading (z = H - h), mean"),
        ("k_depth_median", "K, depth reading, median"),
        ("k_aggregate", "K, aggregate sum P_h / (sigma_vmax H t / 2)"),
    ];
    let mut walls: Vec<String> = Vec::new();
    for q in &e.quantities {
        if q.quantity == "normal_force_n" && !walls.contains(&q.wall) {
            walls.push(q.wall.clone());
        }
    }
    let with_k: Vec<String> = std::iter::once(SIDES.to_string())
        .chain(walls.iter().cloned())
        .filter(|w| e.get("k_aggregate", w).is_some())
        .collect();
    // A front wall of a pressure load: its ratios are the load's pressure
    // over the fill's vertical stress, not the fill's K.
    let pushed = |w: &str| e.get("front_thrust_over_p", w).is_some();
    for w in &with_k {
        let title = if w == SIDES {
            "side walls pooled".to_string()
        } else if pushed(w) {
            format!("wall {w} (pushed by a load: pressure ratios, not K)")
        } else {
            format!("wall {w}")
        };
        println!("  {title}:");
        for (q, label) in readings {
            if let Some(s) = spread(&e, q, w, 3) {
                println!("    {label}: {s}");
            }
        }
    }
    for w in &walls {
        // A wall a stage removed has no design quantities: left out.
        let Some(thrust) = spread(&e, "thrust_n_per_m", w, 0) else {
            continue;
        };
        // Floors have no height of application (all values undefined).
        let height = e
            .get("height_of_application_m", w)
            .filter(|q| q.stats.n > 0)
            .and_then(|_| spread(&e, "height_of_application_m", w, 4));
        let moment = spread(&e, "moment_about_foot_n_m_per_m", w, 0).unwrap_or_default();
        match height {
            Some(h) => {
                println!("  wall {w}: thrust (N/m) {thrust} at h (m) {h}, moment about the foot (N m/m) {moment}")
            }
            None => println!("  wall {w}: thrust (N/m) {thrust}, moment about the foot (N m/m) {moment}"),
        }
    }
    if let (Some(x), Some(y)) = (spread(&e, "balance_x", "", 6), spread(&e, "balance_y", "", 6)) {
        println!("  balance with the loads (/ W): x {x}, y {y}");
    }
    for q in e.quantities.iter().filter(|q| q.quantity == "front_lower_over_upper") {
        let w = &q.wall;
        for (quantity, label) in [
            ("front_mean_over_p", "mean pressure / p"),
            ("front_lower_over_upper", "lower third / upper third"),
            ("front_thrust_over_p", "thrust / (p t) (m)"),
            ("front_height_of_application_m", "thrust's height (m)"),
            ("front_moment_over_p", "moment / (p t) (m^2)"),
            ("front_thrust_over_applied", "thrust / applied force"),
        ] {
            if let Some(s) = spread(&e, quantity, w, 3) {
                println!("  front wall {w}: {label} {s}");
            }
        }
    }
    for warning in &e.warnings {
        println!("  warning: {warning}");
    }
    println!(
        "  statistics: {}",
        out.join(sabo_sweep::ensemble::ENSEMBLE_CSV).display()
    );
}

/// One ensemble of [`run_many`]: the scenario's text, its name in
/// messages, the members and the ensemble's results folder.
#[derive(Clone, Debug)]
pub struct EnsembleSpec {
    /// The scenario file's text.
    pub source: String,
    /// Its name in messages (a path).
    pub file: String,
    /// How many members.
    pub seeds: u32,
    /// The ensemble's results folder (`seed-<s>/` under it).
    pub out: PathBuf,
}

/// A finished [`run_many`] ensemble: its plan (for
/// [`sabo_sweep::ensemble::summarise`]) and folder, and the members that
/// failed, with why.
#[derive(Debug)]
pub struct EnsembleDone {
    /// The ensemble as planned.
    pub sweep: Sweep,
    /// Its results folder.
    pub out: PathBuf,
    /// `(member folder, why)` of every member that did not finish.
    pub failures: Vec<(String, String)>,
}

/// Runs several ensembles as one pool of `jobs` workers (every member of
/// every ensemble handed out in order as a worker frees up, so no core
/// idles between ensembles), without progress bar or console output,
/// then writes each ensemble's files in its folder. For the
/// verification's many small ensembles. An error: an ensemble could not
/// be planned or a folder not prepared.
pub fn run_many(specs: &[EnsembleSpec], jobs: usize, registry: &LoadRegistry) -> Result<Vec<EnsembleDone>, String> {
    let started = Instant::now();
    let options = LoadOptions {
        custom_loads: registry.clone(),
        ..LoadOptions::default()
    };
    let mut subs = Vec::new();
    for spec in specs {
        ResultsDir::prepare(&spec.out)
            .map_err(|e| format!("cannot prepare the results folder {}: {e}", spec.out.display()))?;
        let sweep = sabo_sweep::ensemble::plan(&spec.source, &spec.file, spec.seeds, &spec.out, &options)?;
        subs.push(sweep);
    }
    // One plan of every member: each folder as the path of its own
    // ensemble's (a joined absolute or relative path replaces nothing).
    let mut all = subs.first().cloned().ok_or("no ensemble to run")?;
    all.variants = subs
        .iter()
        .zip(specs)
        .flat_map(|(s, spec)| {
            s.variants.iter().map(move |v| {
                let mut v = v.clone();
                v.folder = spec.out.join(&v.folder).display().to_string();
                v
            })
        })
        .enumerate()
        .map(|(k, mut v)| {
            v.index = k;
            v
        })
        .collect();
    let planned = prepare_all(all, PathBuf::new(), started).map_err(|(_, e)| e)?;
    let workers = jobs.min(planned.todo.len()).max(1);
    let board = Board::new(&planned, true, false);
    run_pool(&board, workers, registry, None, |_| {});
    let ran = board.into_ran();
    let mut why: Vec<Option<String>> = planned
        .outcomes
        .iter()
        .map(|o| match o {
            Some(crate::sweep::Outcome::Failed(e)) => Some(e.clone()),
            _ => None,
        })
        .collect();
    for r in ran {
        match r.outcome {
            crate::sweep::Outcome::Failed(e) => why[r.variant] = Some(e),
            crate::sweep::Outcome::Interrupted => why[r.variant] = Some("interrupted".into()),
            _ => {}
        }
    }
    let mut done = Vec::new();
    let mut k = 0;
    for (sweep, spec) in subs.into_iter().zip(specs) {
        let failures = sweep
            .variants
            .iter()
            .filter_map(|v| {
                let w = why[k].take();
                k += 1;
                w.map(|w| (v.folder.clone(), w))
            })
            .collect();
        sabo_sweep::ensemble::write(&sweep, &spec.out)?;
        done.push(EnsembleDone {
            sweep,
            out: spec.out.clone(),
            failures,
        });
    }
    Ok(done)
}
