//! `cargo xtask bench`: the benchmark harness (issue 8, README
//! "Performance").
//!
//! Builds the release binary of this crate, then runs every case of
//! [`cases`] in its own process (`xtask bench-case`, [`crate::bench_case`])
//! with 1 and 2 threads, `--reps` times, interleaved (all cases once, then
//! again) so a slow spell of the shared machine spreads over all cases;
//! with `--lammps` the LAMMPS peer (`xtask/lammps/`) runs the same
//! disc case from the same particles right after ours, with 1 and 2 MPI
//! ranks. Reports medians: particle-steps/s, ns per particle-step, contacts
//! per particle, ns per contact, peak memory per particle and the time per
//! system set; the ratio to LAMMPS is the median of the ratios of runs made
//! back to back. Writes `target/bench/bench.json` and `target/bench/bench.md`;
//! `--compare FILE` prints the ratio to an earlier `bench.json`. Each
//! repetition also runs the paper's Example 1 end to end
//! ([`bench_example1`], `--only example1`; `target/bench/example1.json`),
//! and the run measures the ellipse contact kernel on sabo-geom's hard mix
//! once ([`bench_kernel`], criterion, `--only kernel`).
//!
//! `--executor` instead runs the 20,000 and 200,000 falling and resting
//! disc cases with bevy's single-threaded executor (the core's own) and
//! with its multi-threaded one, back to back in each repetition (the
//! worker built with `--features multi-executor`, `SABO_EXECUTOR` picking
//! the executor), and reports both medians and their ratio.
//!
//! The scenes are `scenarios/bench/{discs,ellipses}-N.ron` (falling from a
//! loose lattice); a resting case is the settled 2,000-particle bed
//! `scenarios/bench/bed-SHAPE-2000.csv` tiled side by side (as the LAMMPS
//! peer's `tile_data.py` does), or the settled 179-particle bed. The beds
//! are made once by `cargo xtask bench --settle` and kept in the repository.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

use serde::{Deserialize, Serialize};

use crate::bench_case::{CaseResult, set_names};
use crate::{bench_example1, bench_kernel};

/// Simulated time over which a bed settles before it is saved (s): the
/// lattice lands by about 0.9 s; 3 s leaves it still.
const SETTLE_STEPS: u64 = 30_000;
/// Particles of the settled beds that resting cases tile.
const BED_SIZES: [usize; 2] = [179, 2000];
/// The bench scene folder, from the workspace root.
const SCENES: &str = "scenarios/bench";
/// Untimed steps before a resting case is timed: the bed's contacts are
/// made (and their lists allocated) on the first step.
const RESTING_WARM_STEPS: u64 = 5;
/// Repetitions by default: medians of three.
const DEFAULT_REPS: usize = 3;

/// Falling or resting.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum State {
    /// From the loose lattice, the first steps of the fall and deposition.
    Falling,
    /// The settled bed.
    Resting,
}

/// One benchmark case.
#[derive(Clone, Debug)]
pub struct Case {
    /// `discs`, `ellipses` or `discs-paper` (discs under the paper's eq. 19
    /// law, resting only: the cost of the full model on circles).
    pub shape: &'static str,
    /// Falling or resting.
    pub state: State,
    /// Particles.
    pub n: usize,
    /// Steps timed.
    pub steps: u64,
}

impl Case {
    /// The case's name, e.g. `discs-resting-20000`.
    pub fn name(&self) -> String {
        let state = match self.state {
            State::Falling => "falling",
            State::Resting => "resting",
        };
        format!("{}-{state}-{}", self.shape, self.n)
    }

    /// The shape of the bed it tiles: the paper-law discs reuse the discs'.
    fn bed_shape(&self) -> &'static str {
        if self.shape == "ellipses" { "ellipses" } else { "discs" }
    }

    /// The bed it tiles and how many times (resting cases).
    fn bed(&self) -> Option<(usize, usize)> {
        (self.state == State::Resting).then(|| {
            let bed = if self.n.is_multiple_of(2000) { 2000 } else { self.n };
            (bed, self.n / bed)
        })
    }

    /// The worker's arguments for this case (scene, bed, steps).
    fn worker_args(&self, root: &Path) -> Vec<String> {
        let mut args = vec!["bench-case".into()];
        match self.bed() {
            Some((bed, tile)) => {
                let scene = root.join(SCENES).join(format!("{}-{bed}.ron", self.shape));
                let file = root.join(SCENES).join(format!("bed-{}-{bed}.csv", self.bed_shape()));
                args.extend(["--scenario".into(), scene.display().to_string()]);
                args.extend(["--bed".into(), file.display().to_string()]);
                args.extend(["--tile".into(), tile.to_string()]);
                args.extend(["--warm".into(), RESTING_WARM_STEPS.to_string()]);
            }
            None => {
                let scene = root.join(SCENES).join(format!("{}-{}.ron", self.shape, self.n));
                args.extend(["--scenario".into(), scene.display().to_string()]);
            }
        }
        args
    }

    /// The worker's arguments to time this case's steps on `threads`
    /// threads.
    fn timed_args(&self, root: &Path, threads: usize) -> Vec<String> {
        let mut args = self.worker_args(root);
        args.extend([
            "--threads".into(),
            threads.to_string(),
            "--steps".into(),
            self.steps.to_string(),
        ]);
        args
    }
}

/// The cases: discs and 2:1 ellipses, falling and resting, N = 179, 2,000,
/// 20,000, 200,000 (and 1,000,000 with `large`). Step counts keep each
/// run to seconds on the shared 2-core machine: the falling cases at 179
/// and 2,000 time the first 0.5 s from the lattice (the lower rows land
/// and pile up while the upper ones still fall), the larger ones only the
/// free fall of the first 0.05 s or less; resting cases start after
/// [`RESTING_WARM_STEPS`] untimed steps; ellipses, dearer per step, run
/// half the steps. The paper-law discs run the resting cases from 2,000
/// to 200,000 only.
pub fn cases(large: bool) -> Vec<Case> {
    let mut out = Vec::new();
    for shape in ["discs", "discs-paper", "ellipses"] {
        let div = if shape == "ellipses" { 2 } else { 1 };
        let mut sizes: Vec<(State, usize, u64)> = vec![
            (State::Falling, 179, 5000),
            (State::Falling, 2000, 5000),
            (State::Falling, 20_000, 500),
            (State::Falling, 200_000, 50),
            (State::Resting, 179, 5000),
            (State::Resting, 2000, 1000),
            (State::Resting, 20_000, 200),
            (State::Resting, 200_000, 50),
        ];
        if large {
            sizes.push((State::Falling, 1_000_000, 10));
            sizes.push((State::Resting, 1_000_000, 10));
        }
        if shape == "discs-paper" {
            sizes.retain(|&(state, n, _)| state == State::Resting && (2000..=200_000).contains(&n));
        }
        for (state, n, steps) in sizes {
            out.push(Case {
                shape,
                state,
                n,
                steps: (steps / div).max(1),
            });
        }
    }
    out
}

/// One LAMMPS measurement.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct LammpsResult {
    /// MPI ranks.
    pub ranks: usize,
    /// LAMMPS's "Loop time" (s).
    pub loop_s: f64,
    /// Particles.
    pub particles: usize,
    /// Steps.
    pub steps: u64,
    /// Disc-disc contacts per disc at the end, counted once per pair.
    pub pair_contacts_per_particle: f64,
    /// LAMMPS's own estimate of its memory per rank (MiB, the maximum).
    pub memory_mib: f64,
}

/// What `bench.json` holds: the cases, the kernel rows, the executor
/// comparison (each empty where not run).
#[derive(Clone, Debug, Default, Serialize, Deserialize)]
pub struct Report {
    /// One row per case and thread count.
    pub cases: Vec<Row>,
    /// The contact kernel on the hard mix ([`bench_kernel`]).
    #[serde(default)]
    pub kernel: Vec<bench_kernel::KernelRow>,
    /// The executor comparison (`--executor`).
    #[serde(default)]
    pub executor: Vec<ExecutorRow>,
}

/// One case at one thread count under both bevy executors.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct ExecutorRow {
    /// Case name.
    pub case: String,
    /// Particles.
    pub particles: usize,
    /// Threads (the world's rayon pool, bevy's task pool and rayon's
    /// global pool alike).
    pub threads: usize,
    /// Steps timed.
    pub steps: u64,
    /// Median ns per particle-step with the single-threaded executor.
    pub single_ns_per_particle_step: f64,
    /// Median ns per particle-step with the multi-threaded executor.
    pub multi_ns_per_particle_step: f64,
    /// Median over repetitions of multi / single particle-steps/s, each
    /// pair run back to back (above 1: the multi-threaded one is faster).
    pub multi_over_single: f64,
    /// Repetitions.
    pub reps: usize,
}

/// One repetition of a case: ours and, where run, LAMMPS's right after.
type RunPair = (CaseResult, Option<LammpsResult>);

/// A row of the report: the medians of one case at one thread count.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Row {
    /// Case name.
    pub case: String,
    /// Particles.
    pub particles: usize,
    /// Threads (LAMMPS: ranks).
    pub threads: usize,
    /// Steps timed.
    pub steps: u64,
    /// Median particle-steps per second.
    pub particle_steps_per_s: f64,
    /// Median ns per particle-step.
    pub ns_per_particle_step: f64,
    /// Contacts per particle (particle-particle, once per pair, plus wall).
    pub contacts_per_particle: f64,
    /// ns per contact-step (infinite without contacts; `-` in the table).
    pub ns_per_contact: f64,
    /// Peak RSS above the process's baseline, per particle (bytes).
    pub peak_bytes_per_particle: f64,
    /// Share of each system set in the step time (median run).
    pub set_share: BTreeMap<String, f64>,
    /// LAMMPS particle-steps/s (median), where run.
    pub lammps_particle_steps_per_s: Option<f64>,
    /// LAMMPS contacts per particle.
    pub lammps_contacts_per_particle: Option<f64>,
    /// LAMMPS memory estimate per particle (bytes).
    pub lammps_bytes_per_particle: Option<f64>,
    /// Median over repetitions of sabo/LAMMPS particle-steps/s, each
    /// pair run back to back.
    pub ratio_to_lammps: Option<f64>,
    /// Repetitions.
    pub reps: usize,
}

struct Options {
    reps: usize,
    large: bool,
    lammps: Option<PathBuf>,
    compare: Option<PathBuf>,
    only: Vec<String>,
    threads: Vec<usize>,
    settle: bool,
    executor: bool,
}

fn parse(args: &[String], root: &Path) -> Result<Options, String> {
    let mut o = Options {
        reps: DEFAULT_REPS,
        large: false,
        lammps: None,
        compare: None,
        only: Vec::new(),
        threads: vec![1, 2],
        settle: false,
        executor: false,
    };
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let mut value = || it.next().cloned().ok_or(format!("bench: {flag} needs a value"));
        match flag.as_str() {
            "--reps" => o.reps = value()?.parse().map_err(|e| format!("bench: --reps: {e}"))?,
            "--large" => o.large = true,
            "--settle" => o.settle = true,
            "--executor" => o.executor = true,
            "--lammps" => o.lammps = Some(root.join("xtask/lammps")),
            "--lammps-dir" => o.lammps = Some(value()?.into()),
            "--compare" => o.compare = Some(value()?.into()),
            "--only" => o.only.push(value()?),
            "--threads" => {
                o.threads = value()?
                    .split(',')
                    .map(|t| t.parse::<usize>().map_err(|e| format!("bench: --threads: {e}")))
                    .collect::<Result<_, _>>()?
            }
            other => return Err(format!("bench: unknown option `{other}`\n\n{USAGE}")),
        }
    }
    if o.reps == 0 {
        return Err("bench: --reps must be at least 1".into());
    }
    Ok(o)
}

/// Usage of `cargo xtask bench`.
pub const USAGE: &str = "usage: cargo xtask bench [--reps N] [--large] [--lammps | --lammps-dir DIR] \
[--only SUBSTRING].. [--threads 1,2] [--compare FILE] [--settle] [--executor]
  --reps N        repetitions per case, medians reported (default 3)
  --large         add the 1,000,000-particle cases
  --lammps        run the LAMMPS peer beside each disc case (`lmp` and `mpirun` on PATH;
                  inputs from xtask/lammps, or --lammps-dir DIR)
  --only S        only cases whose name contains S (repeatable), e.g. --only discs-resting;
                  --only example1: Example 1 end to end (`sabo` with no arguments);
                  --only kernel: the ellipse contact kernel on the hard mix (criterion,
                  `cargo bench -p sabo-geom --bench contact -- ellipse_hard`; in every run without --only)
  --threads LIST  thread counts (default 1,2)
  --compare FILE  print the ratio of each case to an earlier target/bench/bench.json
  --settle        settle the beds of the resting cases again and rewrite scenarios/bench/bed-*.csv
  --executor      instead: the 20,000 and 200,000 falling and resting disc cases (or those of --only)
                  with bevy's single- and multi-threaded executors back to back, medians and ratio";

/// Runs `cargo xtask bench ARGS` from the workspace `root`.
pub fn main(args: &[String], root: &Path) -> Result<(), String> {
    let opts = parse(args, root)?;
    if opts.executor {
        return executors(&opts, root);
    }
    let worker = build_release(root, "xtask", "xtask")?;
    for shape in ["discs", "ellipses"] {
        for n in BED_SIZES {
            let bed = root.join(SCENES).join(format!("bed-{shape}-{n}.csv"));
            if opts.settle || !bed.exists() {
                eprintln!("bench: settling {} ({SETTLE_STEPS} steps)", bed.display());
                let scene = root.join(SCENES).join(format!("{shape}-{n}.ron"));
                run_worker(
                    &worker,
                    &[
                        "bench-case".into(),
                        "--scenario".into(),
                        scene.display().to_string(),
                        "--steps".into(),
                        SETTLE_STEPS.to_string(),
                        "--threads".into(),
                        "2".into(),
                        "--settle".into(),
                        bed.display().to_string(),
                    ],
                )?;
            }
        }
    }
    let cases: Vec<Case> = cases(opts.large)
        .into_iter()
        .filter(|c| opts.only.is_empty() || opts.only.iter().any(|s| c.name().contains(s.as_str())))
        .collect();
    let selected = |name: &str| opts.only.is_empty() || opts.only.iter().any(|s| name.contains(s.as_str()));
    let example1 = match selected(bench_example1::NAME) {
        true => Some(build_release(root, "sabo-runner", "sabo")?),
        false => None,
    };
    let kernel = selected(bench_kernel::NAME);
    if cases.is_empty() && example1.is_none() && !kernel {
        return Err("bench: no case matches --only".into());
    }
    let out_dir = crate::target_dir(root).join("bench");
    let mut example1_runs = Vec::new();
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    // Once: criterion takes its own samples.
    let kernel_rows = match kernel {
        true => bench_kernel::run(root, &out_dir)?,
        false => Vec::new(),
    };
    // runs[(case, threads)]: ours and LAMMPS's, one pair per repetition.
    let mut runs: BTreeMap<(usize, usize), Vec<RunPair>> = BTreeMap::new();
    for rep in 0..opts.reps {
        if let Some(bin) = &example1 {
            let run = bench_example1::run_once(bin, &out_dir.join("example1"))?;
            eprintln!(
                "bench: rep {}/{} {}: {:.3} s",
                rep + 1,
                opts.reps,
                bench_example1::NAME,
                run.wall_s
            );
            example1_runs.push(run);
        }
        for (k, case) in cases.iter().enumerate() {
            let data = match (&opts.lammps, case.shape) {
                (Some(_), "discs") => Some(lammps_data(&worker, root, case, &out_dir)?),
                _ => None,
            };
            for &t in &opts.threads {
                let args = case.timed_args(root, t);
                let ours: CaseResult = serde_json::from_str(&run_worker(&worker, &args)?)
                    .map_err(|e| format!("bench: worker output: {e}"))?;
                let peer = match (&opts.lammps, &data) {
                    (Some(dir), Some((file, width))) => Some(run_lammps(dir, file, *width, case.steps, t)?),
                    _ => None,
                };
                eprintln!(
                    "bench: rep {}/{} {} threads {t}: {:.1} ns/particle-step{}",
                    rep + 1,
                    opts.reps,
                    case.name(),
                    ours.wall_s * 1e9 / (ours.particles as f64 * ours.steps as f64),
                    peer.as_ref().map_or(String::new(), |p| format!(
                        ", LAMMPS {:.1}",
                        p.loop_s * 1e9 / (p.particles as f64 * p.steps as f64)
                    ))
                );
                runs.entry((k, t)).or_default().push((ours, peer));
            }
        }
    }
    let rows: Vec<Row> = runs.iter().map(|(&(k, _), v)| summarize(&cases[k], v)).collect();
    let report = Report {
        cases: rows.clone(),
        kernel: kernel_rows,
        executor: Vec::new(),
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    // No table when only the end-to-end case or the kernel ran.
    let mut md = if rows.is_empty() {
        String::new()
    } else {
        markdown(&rows)
    };
    if !report.kernel.is_empty() {
        md.push_str(&bench_kernel::markdown(&report.kernel));
    }
    if example1.is_some() {
        let e2e = bench_example1::summarize(example1_runs, median);
        md.push_str(&bench_example1::markdown(&e2e));
        let json = serde_json::to_string_pretty(&e2e).map_err(|e| e.to_string())?;
        std::fs::write(out_dir.join("example1.json"), json).map_err(|e| e.to_string())?;
    }
    std::fs::write(out_dir.join("bench.json"), json).map_err(|e| e.to_string())?;
    std::fs::write(out_dir.join("bench.md"), &md).map_err(|e| e.to_string())?;
    println!("{md}");
    eprintln!("bench: wrote {}/bench.json and bench.md", out_dir.display());
    if let Some(file) = &opts.compare {
        println!("{}", compare(file, &rows)?);
    }
    Ok(())
}

/// `cargo build --release -p PACKAGE`; the path of its binary `binary`.
pub fn build_release(root: &Path, package: &str, binary: &str) -> Result<PathBuf, String> {
    build_release_with(root, package, binary, &[])
}

/// [`build_release`] with more arguments for cargo (e.g. `--features`).
fn build_release_with(root: &Path, package: &str, binary: &str, extra: &[&str]) -> Result<PathBuf, String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    eprintln!("bench: cargo build --release -p {package} {}", extra.join(" "));
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "--quiet", "-p", package])
        .args(extra)
        .status()
        .map_err(|e| format!("bench: cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("bench: the release build of {package} failed ({status})"));
    }
    Ok(crate::target_dir(root).join("release").join(binary))
}

/// Runs the worker; its stdout.
fn run_worker(worker: &Path, args: &[String]) -> Result<String, String> {
    run_worker_env(worker, args, &[])
}

/// [`run_worker`] with environment variables set for it.
fn run_worker_env(worker: &Path, args: &[String], env: &[(&str, String)]) -> Result<String, String> {
    let out = Command::new(worker)
        .args(args)
        .envs(env.iter().map(|(k, v)| (k, v)))
        .output()
        .map_err(|e| format!("bench: cannot run {}: {e}", worker.display()))?;
    if !out.status.success() {
        return Err(format!(
            "bench: `xtask {}` failed ({}):\n{}",
            args.join(" "),
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).into_owned())
}

/// Writes the case's particles (the same as ours) as a LAMMPS data file;
/// its path and the box width.
fn lammps_data(worker: &Path, root: &Path, case: &Case, dir: &Path) -> Result<(PathBuf, f64), String> {
    let file = dir.join(format!("{}.data", case.name()));
    let mut args = case.worker_args(root);
    args.extend(["--lammps-data".into(), file.display().to_string()]);
    let width: f64 = run_worker(worker, &args)?
        .trim()
        .parse()
        .map_err(|e| format!("bench: width from the worker: {e}"))?;
    Ok((file, width))
}

/// Runs LAMMPS's `in.dem2d` on `data` with `ranks` MPI ranks.
fn run_lammps(dir: &Path, data: &Path, width: f64, steps: u64, ranks: usize) -> Result<LammpsResult, String> {
    let input = dir.join("in.dem2d");
    let mut vars = vec![
        "-in".to_string(),
        input.display().to_string(),
        "-log".into(),
        "none".into(),
    ];
    for (k, v) in [
        ("data", data.display().to_string()),
        ("W", format!("{width}")),
        ("nsteps", steps.to_string()),
        ("every", steps.to_string()),
        ("px", if ranks > 1 { ranks.to_string() } else { "*".into() }),
        ("py", if ranks > 1 { "1".into() } else { "*".into() }),
    ] {
        vars.extend(["-var".into(), k.into(), v]);
    }
    let mut cmd = if ranks > 1 {
        let mut c = Command::new("mpirun");
        c.args(["-np", &ranks.to_string(), "lmp"]);
        c
    } else {
        Command::new("lmp")
    };
    let out = cmd
        .args(&vars)
        .output()
        .map_err(|e| format!("bench: cannot run LAMMPS (lmp, mpirun on PATH?): {e}"))?;
    let text = String::from_utf8_lossy(&out.stdout);
    if !out.status.success() {
        return Err(format!("bench: LAMMPS failed ({}):\n{text}", out.status));
    }
    parse_lammps(&text, ranks).ok_or_else(|| format!("bench: no `Loop time` in LAMMPS's output:\n{text}"))
}

/// Reads LAMMPS's screen output: loop time, the last thermo line's
/// `v_coord` (disc-disc contacts per disc, counted twice per pair) and the
/// memory estimate.
fn parse_lammps(text: &str, ranks: usize) -> Option<LammpsResult> {
    let mut memory_mib = 0.0;
    let mut coord = 0.0;
    let mut result = None;
    let mut in_thermo = false;
    for line in text.lines() {
        let t: Vec<&str> = line.split_whitespace().collect();
        if line.starts_with("Per MPI rank memory allocation") {
            memory_mib = t.iter().rev().nth(1).and_then(|v| v.parse().ok()).unwrap_or(0.0);
        } else if t.first() == Some(&"Step") {
            in_thermo = true;
        } else if line.starts_with("Loop time of") {
            in_thermo = false;
            // Loop time of S on P procs for STEPS steps with N atoms
            let loop_s = t.get(3)?.parse().ok()?;
            let steps = t.get(8)?.parse().ok()?;
            let particles = t.get(11)?.parse().ok()?;
            result = Some((loop_s, steps, particles));
        } else if in_thermo && t.len() >= 8 {
            coord = t[7].parse().unwrap_or(coord);
        }
    }
    let (loop_s, steps, particles) = result?;
    Some(LammpsResult {
        ranks,
        loop_s,
        particles,
        steps,
        pair_contacts_per_particle: coord / 2.0,
        memory_mib,
    })
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    let m = v.len() / 2;
    if v.len() % 2 == 1 {
        v[m]
    } else {
        0.5 * (v[m - 1] + v[m])
    }
}

/// The medians of one case at one thread count.
fn summarize(case: &Case, runs: &[RunPair]) -> Row {
    let ps = |r: &CaseResult| r.particles as f64 * r.steps as f64 / r.wall_s;
    let rate = median(runs.iter().map(|(r, _)| ps(r)).collect());
    // The run nearest the median gives the split and the contacts.
    let mid = runs
        .iter()
        .min_by(|a, b| (ps(&a.0) - rate).abs().total_cmp(&(ps(&b.0) - rate).abs()))
        .map(|(r, _)| r)
        .expect("at least one repetition");
    let contacts = mid.pair_contacts_per_particle + mid.wall_contacts_per_particle;
    let total: f64 = mid.set_s.iter().sum::<f64>().max(f64::MIN_POSITIVE);
    let set_share = set_names()
        .into_iter()
        .zip(&mid.set_s)
        .map(|(n, s)| (n, s / total))
        .collect();
    let peers: Vec<&LammpsResult> = runs.iter().filter_map(|(_, l)| l.as_ref()).collect();
    let lps = |l: &LammpsResult| l.particles as f64 * l.steps as f64 / l.loop_s;
    let lammps = (!peers.is_empty()).then(|| median(peers.iter().map(|l| lps(l)).collect()));
    let ratio = (!peers.is_empty()).then(|| {
        median(
            runs.iter()
                .filter_map(|(r, l)| l.as_ref().map(|l| ps(r) / lps(l)))
                .collect(),
        )
    });
    let peak = median(
        runs.iter()
            .map(|(r, _)| r.peak_rss_bytes.saturating_sub(r.base_rss_bytes) as f64 / r.particles as f64)
            .collect(),
    );
    Row {
        case: case.name(),
        particles: mid.particles,
        threads: mid.threads,
        steps: mid.steps,
        particle_steps_per_s: rate,
        ns_per_particle_step: 1e9 / rate,
        contacts_per_particle: contacts,
        ns_per_contact: 1e9 / rate / contacts.max(f64::MIN_POSITIVE),
        peak_bytes_per_particle: peak,
        set_share,
        lammps_particle_steps_per_s: lammps,
        lammps_contacts_per_particle: (!peers.is_empty())
            .then(|| median(peers.iter().map(|l| l.pair_contacts_per_particle).collect())),
        lammps_bytes_per_particle: (!peers.is_empty()).then(|| {
            median(
                peers
                    .iter()
                    .map(|l| l.memory_mib * 1048576.0 * l.ranks as f64 / l.particles as f64)
                    .collect(),
            )
        }),
        ratio_to_lammps: ratio,
        reps: runs.len(),
    }
}

fn opt(v: Option<f64>, f: impl Fn(f64) -> String) -> String {
    v.map_or_else(|| "-".into(), f)
}

/// The report as a markdown table.
pub fn markdown(rows: &[Row]) -> String {
    let mut s = String::from(
        "| case | N | threads | steps | sabo particle-steps/s | ns/particle-step | contacts/particle | ns/contact | \
         peak B/particle | LAMMPS particle-steps/s | sabo / LAMMPS | LAMMPS B/particle | \
         broad / narrow / forces / integrate / gather (%) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        let split: Vec<String> = set_names()
            .iter()
            .map(|n| format!("{:.0}", 100.0 * r.set_share.get(n).copied().unwrap_or(0.0)))
            .collect();
        s.push_str(&format!(
            "| {} | {} | {} | {} | {:.3e} | {:.1} | {:.2} | {} | {:.0} | {} | {} | {} | {} |\n",
            r.case,
            r.particles,
            r.threads,
            r.steps,
            r.particle_steps_per_s,
            r.ns_per_particle_step,
            r.contacts_per_particle,
            if r.contacts_per_particle > 0.0 {
                format!("{:.1}", r.ns_per_contact)
            } else {
                "-".into()
            },
            r.peak_bytes_per_particle,
            opt(r.lammps_particle_steps_per_s, |v| format!("{v:.3e}")),
            opt(r.ratio_to_lammps, |v| format!("{v:.2}")),
            opt(r.lammps_bytes_per_particle, |v| format!("{v:.0}")),
            split.join(" / ")
        ));
    }
    s
}

/// A `bench.json`: a [`Report`], or the bare array of rows that runs
/// before the kernel rows wrote.
#[derive(Deserialize)]
#[serde(untagged)]
enum BenchJson {
    Report(Report),
    Rows(Vec<Row>),
}

/// The case rows of a `bench.json` in either form.
fn read_rows(text: &str) -> Result<Vec<Row>, serde_json::Error> {
    Ok(match serde_json::from_str(text)? {
        BenchJson::Report(r) => r.cases,
        BenchJson::Rows(rows) => rows,
    })
}

/// Ratio of each row's particle-steps/s to the same case in `file`.
fn compare(file: &Path, rows: &[Row]) -> Result<String, String> {
    let text = std::fs::read_to_string(file).map_err(|e| format!("bench: --compare {}: {e}", file.display()))?;
    let old = read_rows(&text).map_err(|e| format!("bench: --compare {}: not a bench.json: {e}", file.display()))?;
    let mut s = String::from(
        "| case | threads | now ns/particle-step | then | speed-up (then / now) |\n|---|---|---|---|---|\n",
    );
    for r in rows {
        if let Some(o) = old.iter().find(|o| o.case == r.case && o.threads == r.threads) {
            s.push_str(&format!(
                "| {} | {} | {:.1} | {:.1} | {:.2} |\n",
                r.case,
                r.threads,
                r.ns_per_particle_step,
                o.ns_per_particle_step,
                o.ns_per_particle_step / r.ns_per_particle_step
            ));
        }
    }
    Ok(s)
}

/// The cases of `--executor`: the 20,000 and 200,000 falling and resting
/// discs.
fn executor_cases() -> Vec<Case> {
    cases(false)
        .into_iter()
        .filter(|c| c.shape == "discs" && (c.n == 20_000 || c.n == 200_000))
        .collect()
}

/// `cargo xtask bench --executor`: each case of [`executor_cases`] (those
/// of `--only`, if given) at each thread count with bevy's single-threaded
/// and multi-threaded executors back to back, the order alternating
/// between repetitions; both medians and the ratio, in `bench.json`
/// (`executor`) and `bench.md`.
fn executors(opts: &Options, root: &Path) -> Result<(), String> {
    let worker = build_release_with(root, "xtask", "xtask", &["--features", "multi-executor"])?;
    let cases: Vec<Case> = executor_cases()
        .into_iter()
        .filter(|c| opts.only.is_empty() || opts.only.iter().any(|s| c.name().contains(s.as_str())))
        .collect();
    if cases.is_empty() {
        return Err("bench: --executor: no case matches --only (discs-{falling,resting}-{20000,200000})".into());
    }
    let out_dir = crate::target_dir(root).join("bench");
    std::fs::create_dir_all(&out_dir).map_err(|e| format!("{}: {e}", out_dir.display()))?;
    // runs[(case, threads)]: (single, multi) per repetition.
    let mut runs: BTreeMap<(usize, usize), Vec<(CaseResult, CaseResult)>> = BTreeMap::new();
    for rep in 0..opts.reps {
        for (k, case) in cases.iter().enumerate() {
            for &t in &opts.threads {
                let args = case.timed_args(root, t);
                let order = if rep % 2 == 0 {
                    ["single", "multi"]
                } else {
                    ["multi", "single"]
                };
                let mut got = BTreeMap::new();
                for executor in order {
                    let env = [
                        ("SABO_EXECUTOR", executor.to_string()),
                        ("RAYON_NUM_THREADS", t.to_string()),
                    ];
                    let r: CaseResult = serde_json::from_str(&run_worker_env(&worker, &args, &env)?)
                        .map_err(|e| format!("bench: worker output: {e}"))?;
                    if r.executor != executor {
                        return Err(format!("bench: the worker ran `{}`, not `{executor}`", r.executor));
                    }
                    eprintln!(
                        "bench: rep {}/{} {} threads {t} {executor}: {:.1} ns/particle-step",
                        rep + 1,
                        opts.reps,
                        case.name(),
                        ns_per_particle_step(&r)
                    );
                    got.insert(executor, r);
                }
                let (single, multi) = (got.remove("single"), got.remove("multi"));
                if let (Some(single), Some(multi)) = (single, multi) {
                    runs.entry((k, t)).or_default().push((single, multi));
                }
            }
        }
    }
    let rows: Vec<ExecutorRow> = runs
        .iter()
        .map(|(&(k, _), v)| summarize_executors(&cases[k], v))
        .collect();
    let report = Report {
        executor: rows,
        ..Report::default()
    };
    let json = serde_json::to_string_pretty(&report).map_err(|e| e.to_string())?;
    let md = executor_markdown(&report.executor);
    std::fs::write(out_dir.join("bench.json"), json).map_err(|e| e.to_string())?;
    std::fs::write(out_dir.join("bench.md"), &md).map_err(|e| e.to_string())?;
    println!("{md}");
    eprintln!("bench: wrote {}/bench.json and bench.md", out_dir.display());
    Ok(())
}

/// ns per particle-step of one run.
fn ns_per_particle_step(r: &CaseResult) -> f64 {
    r.wall_s * 1e9 / (r.particles as f64 * r.steps as f64).max(1.0)
}

/// The medians of one case at one thread count under both executors.
fn summarize_executors(case: &Case, runs: &[(CaseResult, CaseResult)]) -> ExecutorRow {
    let first = &runs[0].0;
    ExecutorRow {
        case: case.name(),
        particles: first.particles,
        threads: first.threads,
        steps: first.steps,
        single_ns_per_particle_step: median(runs.iter().map(|(s, _)| ns_per_particle_step(s)).collect()),
        multi_ns_per_particle_step: median(runs.iter().map(|(_, m)| ns_per_particle_step(m)).collect()),
        multi_over_single: median(runs.iter().map(|(s, m)| s.wall_s / m.wall_s).collect()),
        reps: runs.len(),
    }
}

/// The executor comparison as a markdown table.
pub fn executor_markdown(rows: &[ExecutorRow]) -> String {
    let mut s = String::from(
        "| case | N | threads | steps | single-threaded executor ns/particle-step | \
         multi-threaded executor ns/particle-step | multi / single particle-steps/s | reps |\n\
         |---|---|---|---|---|---|---|---|\n",
    );
    for r in rows {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {:.1} | {:.1} | {:.2} | {} |\n",
            r.case,
            r.particles,
            r.threads,
            r.steps,
            r.single_ns_per_particle_step,
            r.multi_ns_per_particle_step,
            r.multi_over_single,
            r.reps
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// LAMMPS's screen output as `in.dem2d` prints it (abridged from a run
    /// of the 179-disc case): loop time, steps, atoms, `v_coord` of the
    /// last thermo line and the memory line.
    const OUTPUT: &str = "Per MPI rank memory allocation (min/avg/max) = 11.33 | 11.33 | 11.33 Mbytes
   Step          Time           CPU           Atoms         c_ke          c_erot        c_ncsum        v_coord        c_wcsum        v_ymax
         0   0              0              179            20.5           0              0              0              0              3.67
     20000   2              0.43           179            1.2            0.3            612            3.4189944      26             1.9
Loop time of 0.437981 on 1 procs for 20000 steps with 179 atoms
";

    #[test]
    fn reads_lammps_output() {
        let r = parse_lammps(OUTPUT, 1).expect("a loop time");
        assert_eq!((r.particles, r.steps), (179, 20000));
        assert_eq!(r.loop_s, 0.437981);
        assert_eq!(r.memory_mib, 11.33);
        // v_coord counts each pair twice.
        assert_eq!(r.pair_contacts_per_particle, 3.4189944 / 2.0);
        assert!(parse_lammps("ERROR: no data", 1).is_none());
    }

    /// `--compare` reads both forms of `bench.json`: the report object and
    /// the bare array of rows of earlier runs.
    #[test]
    fn reads_both_bench_json_forms() {
        let row = Row {
            case: "discs-resting-179".into(),
            particles: 179,
            threads: 1,
            steps: 10,
            particle_steps_per_s: 1e7,
            ns_per_particle_step: 100.0,
            contacts_per_particle: 2.0,
            ns_per_contact: 50.0,
            peak_bytes_per_particle: 900.0,
            set_share: BTreeMap::new(),
            lammps_particle_steps_per_s: None,
            lammps_contacts_per_particle: None,
            lammps_bytes_per_particle: None,
            ratio_to_lammps: None,
            reps: 1,
        };
        let old = serde_json::to_string(&vec![row.clone()]).unwrap();
        let new = serde_json::to_string(&Report {
            cases: vec![row],
            ..Report::default()
        })
        .unwrap();
        for text in [old, new] {
            let rows = read_rows(&text).unwrap();
            assert_eq!(rows.len(), 1);
            assert_eq!(rows[0].case, "discs-resting-179");
        }
    }

    #[test]
    fn executor_cases_are_the_large_disc_ones() {
        let names: Vec<String> = executor_cases().iter().map(Case::name).collect();
        assert_eq!(
            names,
            [
                "discs-falling-20000",
                "discs-falling-200000",
                "discs-resting-20000",
                "discs-resting-200000"
            ]
        );
    }

    #[test]
    fn median_of_odd_and_even_counts() {
        assert_eq!(median(vec![3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(vec![4.0, 1.0, 2.0, 3.0]), 2.5);
    }

    #[test]
    fn resting_cases_tile_the_2000_bed() {
        let c = Case {
            shape: "discs",
            state: State::Resting,
            n: 200_000,
            steps: 1,
        };
        assert_eq!(c.bed(), Some((2000, 100)));
        let small = Case { n: 179, ..c.clone() };
        assert_eq!(small.bed(), Some((179, 1)));
        let falling = Case {
            state: State::Falling,
            ..c
        };
        assert_eq!(falling.bed(), None);
        // The paper-law discs tile the discs' bed, in the paper-law scene.
        let paper = cases(false)
            .into_iter()
            .filter(|c| c.shape == "discs-paper")
            .collect::<Vec<_>>();
        assert_eq!(paper.iter().map(|c| c.n).collect::<Vec<_>>(), [2000, 20_000, 200_000]);
        let args = paper[1].worker_args(Path::new("/r")).join(" ");
        assert!(
            args.contains("discs-paper-2000.ron") && args.contains("bed-discs-2000.csv --tile 10"),
            "{args}"
        );
    }
}
