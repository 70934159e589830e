//! `sabo repose SCENARIO [--out DIR] [--seeds N]`: the fill's own friction
//! angle, measured as the angle of repose of a heap of the scenario's
//! grains and material (`sabo_report::repose`).
//!
//! The heap is the verification's collapse scene
//! (`scenarios/verify/repose-collapse.ron`, built into the binary:
//! `TEMPLATE`) with the scenario's grains, material, contact law, time
//! step, gravity and thickness: 300 particles deposited in a box 20 mean
//! diameters wide, whose right wall a second stage removes, so that the
//! layer collapses onto an apron and comes to rest as a heap. Every length
//! of the scene is scaled by the ratio of the scenario's mean equal-area
//! diameter to the template's (4 cm), and its stages' time limits by the
//! square root of that ratio (the time of a fall scales so), so the heap
//! has the same size in diameters whatever the grains. Built from the
//! verification's own discs (`scenarios/verify/janssen-tall-box.ron`) it
//! is the verification's scene exactly.
//!
//! Each seed's run goes in `DIR/seed-<s>/` (an ordinary results folder,
//! with its scenario in `DIR/seed-<s>.ron`, and `repose_heap.svg`, `.png`: the heap
//! with its fitted slope); `DIR/repose.json` holds the
//! angles, their mean and spread, the reference coefficients they give
//! and the scenario line to paste (docs/outputs.md).

use std::path::{Path, PathBuf};

use sabo_report::reference::{Reference, SOURCE_SCENARIO, SOURCE_WALL_CONTACT};
use sabo_report::repose::{BAND, Slope, fit_slope, surface};
use sabo_scenario::LoadedScenario;
use sabo_scenario::schema::{Distribution, Grain, Orientation, Packing, Scenario};
use sabo_scenario::units::{Length, Time};
use serde::Serialize;

use crate::cli::{ReposeArgs, RunArgs};
use crate::exit;
use crate::failure::Failure;
use crate::run_command;

/// The collapse scene, the verification's.
pub(crate) const TEMPLATE: &str = include_str!("../../../scenarios/verify/repose-collapse.ron");
/// The name the template has in messages.
pub(crate) const TEMPLATE_NAME: &str = "<built-in scenarios/verify/repose-collapse.ron>";
/// The file of the results.
pub(crate) const REPOSE_JSON: &str = "repose.json";
/// Each seed's figure of its heap with the fitted slope, in its folder
/// (and its PNG, `repose_heap.png`).
pub(crate) const HEAP_SVG: &str = "repose_heap.svg";

/// The mean equal-area diameter `2 sqrt(a b)` of a grain (m): of a
/// distribution, twice its mean radius (a truncated normal's mean taken as
/// its `mean`).
pub fn mean_diameter(g: &Grain) -> f64 {
    let mean = |d: &Distribution<Length>| match *d {
        Distribution::Fixed(v) => v.si(),
        Distribution::Uniform { min, max } => 0.5 * (min.si() + max.si()),
        Distribution::Normal { mean, .. } => mean.si(),
    };
    match g {
        Grain::Circle { radius } | Grain::EqualArea { radius, .. } => 2.0 * radius.si(),
        Grain::Ellipse { a, b } => 2.0 * (a.si() * b.si()).sqrt(),
        Grain::Distribution { radius, .. } => 2.0 * mean(radius),
    }
}

/// The grain and orientation of a scenario's first packing; an error for
/// a packing listed particle by particle.
fn grain_of(s: &Scenario) -> Result<(Grain, Orientation), String> {
    match s.fill.first() {
        Some(Packing::Lattice(p)) => Ok((p.grain, p.angle.clone())),
        Some(Packing::Random(p)) => Ok((p.grain, p.angle.clone())),
        Some(Packing::NaturalPile(p)) => Ok((p.grain, Orientation::Random)),
        Some(Packing::Explicit(_)) => Err(
            "fill[0]: an Explicit packing has no grain to draw a heap from; allowed: a Lattice, Random or \
             NaturalPile packing first in `fill`"
                .into(),
        ),
        None => Err("fill is empty; allowed: at least one packing".into()),
    }
}

/// The heap scene for the scenario `user`: the template with the first
/// packing's grain and orientation, the particle material, contact law,
/// time settings, gravity, thickness and seed of `user`, scaled to its
/// grain size (module docs); with the scale of its lengths.
pub fn heap_scenario(user: &Scenario) -> Result<(Scenario, f64), String> {
    let (mut s, _) = sabo_scenario::parse_str(TEMPLATE, TEMPLATE_NAME).map_err(|e| e.to_string())?;
    let (grain, angle) = grain_of(user)?;
    let (template_grain, _) = grain_of(&s)?;
    let k = mean_diameter(&grain) / mean_diameter(&template_grain);
    let len = |l: Length| Length::from_si(l.si() * k);
    let time = |t: Time| Time::from_si(t.si() * k.sqrt());
    s.name = format!("{}-repose", user.name);
    s.description = format!(
        "angle of repose of the grains and material of `{}`: the verification's collapse scene scaled by {k}",
        user.name
    );
    s.seed = user.seed;
    s.thickness = user.thickness;
    s.gravity = user.gravity;
    s.material = user.material;
    s.contact = user.contact;
    s.time = user.time;
    if let Some(r) = s.frame.rectangle.as_mut() {
        r.width = len(r.width);
        r.height = len(r.height);
        r.origin = (len(r.origin.0), len(r.origin.1));
    }
    for w in &mut s.frame.walls {
        w.start = (len(w.start.0), len(w.start.1));
        w.end = (len(w.end.0), len(w.end.1));
    }
    if let Some(Packing::Random(p)) = s.fill.first_mut() {
        p.grain = grain;
        p.angle = angle;
        p.min_gap = len(p.min_gap);
    }
    for st in &mut s.stages {
        if let Some(e) = st.end.as_mut() {
            e.time_limit = time(e.time_limit);
        }
    }
    s.end.time_limit = time(s.end.time_limit);
    s.output.pressure_bin = s.output.pressure_bin.map(len);
    Ok((s, k))
}

/// One seed's heap.
#[derive(Clone, Debug, Serialize)]
pub struct SeedAngle {
    /// The seed.
    pub seed: u64,
    /// Its results folder, relative to the output folder.
    pub folder: String,
    /// How the run ended (`rest`, `time_limit`).
    pub end_reason: String,
    /// The angle of repose (degrees; NaN where the fit failed).
    pub angle_deg: f64,
    /// Its standard error from the line fit (degrees).
    pub se_deg: f64,
    /// Surface columns in the fit.
    pub points: usize,
    /// The heap's height (m).
    pub height_m: f64,
}

/// `repose.json`.
#[derive(Clone, Debug, Serialize)]
pub struct ReposeResult {
    /// The scenario measured.
    pub scenario: String,
    /// Its file.
    pub scenario_file: String,
    /// The heap's mean equal-area particle diameter (m), the surface's
    /// column width.
    pub mean_diameter_m: f64,
    /// The scene's lengths over the template's.
    pub scale: f64,
    /// The fitted part of the heap's height (fractions).
    pub band: (f64, f64),
    /// Each seed's angle.
    pub seeds: Vec<SeedAngle>,
    /// The mean angle over the seeds with a fit (degrees).
    pub angle_deg_mean: f64,
    /// Their sample standard deviation (degrees; NaN with one seed).
    pub angle_deg_sd: f64,
    /// The reference coefficients of the mean angle, the wall friction
    /// angle from the scenario's `reference` or its side walls' contacts.
    pub reference: Reference,
    /// The line to paste into the scenario.
    pub scenario_line: String,
}

/// Runs one seed's heap and fits its slope.
fn run_seed(heap: &Scenario, seed: u64, out: &Path, bin: f64) -> Result<(SeedAngle, Option<Slope>), Failure> {
    let mut s = heap.clone();
    s.seed = seed;
    let folder = format!("seed-{seed}");
    let file = out.join(format!("{folder}.ron"));
    std::fs::write(&file, sabo_scenario::to_ron_string(&s)).map_err(|e| Failure::io("cannot write", &file, e))?;
    let dir = out.join(&folder);
    let args = RunArgs {
        scenario: Some(file),
        out: Some(dir.clone()),
        threads: Some(1),
        no_progress: true,
        seeds: None,
        jobs: None,
    };
    let report = run_command::run(&args)?;
    let (_, _, record) = crate::output::read_run(&dir).map_err(Failure::ReadBack)?;
    let top = surface(&record.state.particles, bin);
    let slope = fit_slope(&top, BAND);
    let title = format!("Angle of repose: {} (seed {seed})", heap.name);
    let svg = sabo_report::figures::repose::heap(&title, &record.state.particles, &top, slope.as_ref());
    let figure = dir.join(HEAP_SVG);
    let png = sabo_report::figures::to_png(&svg, sabo_report::figures::PNG_SCALE).map_err(Failure::Figure)?;
    std::fs::write(&figure, svg).map_err(|e| Failure::io("cannot write", &figure, e))?;
    let figure = figure.with_extension("png");
    std::fs::write(&figure, png).map_err(|e| Failure::io("cannot write", &figure, e))?;
    let end_reason = serde_json::to_value(report.summary.run.end_reason)
        .ok()
        .and_then(|v| v.as_str().map(String::from))
        .unwrap_or_default();
    Ok((
        SeedAngle {
            seed,
            folder,
            end_reason,
            angle_deg: slope.map_or(f64::NAN, |s| s.angle_rad.to_degrees()),
            se_deg: slope.map_or(f64::NAN, |s| s.se_rad.to_degrees()),
            points: slope.map_or(0, |s| s.points),
            height_m: slope.map_or(f64::NAN, |s| s.height_m),
        },
        slope,
    ))
}

/// Measures the angle of repose of `loaded`'s grains over `seeds` seeds
/// (from the scenario's own) into `out`, `jobs` heaps at once.
pub fn measure(loaded: &LoadedScenario, seeds: u32, jobs: usize, out: &Path) -> Result<ReposeResult, Failure> {
    let user = &loaded.scenario;
    let bad = |e: String| {
        Failure::Scenario(sabo_scenario::ScenarioError::invalid(
            &loaded.file,
            vec![sabo_scenario::Diagnostic::new("fill[0]", e)],
        ))
    };
    let (heap, scale) = heap_scenario(user).map_err(bad)?;
    let (grain, _) = grain_of(user).map_err(bad)?;
    let d = mean_diameter(&grain);
    std::fs::create_dir_all(out).map_err(|e| Failure::io("cannot create", out, e))?;
    // One measurement in the folder at a time (each heap's run locks its
    // own); released when this returns.
    let _lock = crate::lock::FolderLock::acquire(out)?;
    let seeds: Vec<u64> = (0..u64::from(seeds)).map(|k| user.seed.wrapping_add(k)).collect();
    let next = std::sync::atomic::AtomicUsize::new(0);
    let results: Vec<std::sync::Mutex<Option<Result<SeedAngle, Failure>>>> =
        seeds.iter().map(|_| std::sync::Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        for _ in 0..jobs.clamp(1, seeds.len().max(1)) {
            scope.spawn(|| {
                loop {
                    let k = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    let Some(&seed) = seeds.get(k) else { break };
                    let r = run_seed(&heap, seed, out, d).map(|r| r.0);
                    if let Ok(mut slot) = results[k].lock() {
                        *slot = Some(r);
                    }
                }
            });
        }
    });
    let mut angles = vec![];
    for r in results {
        let r = r
            .into_inner()
            .ok()
            .flatten()
            .ok_or_else(|| Failure::Internal("a heap's run was lost".into()))?;
        angles.push(r?);
    }
    let fitted: Vec<f64> = angles.iter().map(|a| a.angle_deg).filter(|a| a.is_finite()).collect();
    let n = fitted.len() as f64;
    let mean = fitted.iter().sum::<f64>() / n;
    let sd = if fitted.len() > 1 {
        (fitted.iter().map(|a| (a - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt()
    } else {
        f64::NAN
    };
    let facts = crate::output::facts(user);
    let (delta, delta_source) = match facts.reference_wall_friction_angle_rad {
        Some(d) => (d, SOURCE_SCENARIO),
        None => (facts.wall_friction.atan(), SOURCE_WALL_CONTACT),
    };
    let reference = Reference::new(mean.to_radians(), "sabo repose", delta, delta_source);
    Ok(ReposeResult {
        scenario: user.name.clone(),
        scenario_file: loaded.file.clone(),
        mean_diameter_m: d,
        scale,
        band: BAND,
        seeds: angles,
        angle_deg_mean: mean,
        angle_deg_sd: sd,
        reference,
        scenario_line: format!("reference: (friction_angle: \"{mean:.1} deg\"),"),
    })
}

/// `sabo repose`: measures, prints and writes `repose.json`; the exit code.
pub fn repose(args: &ReposeArgs) -> u8 {
    let loaded = match run_command::load(Some(&args.scenario), &Default::default()) {
        Ok(l) => l,
        Err(e) => {
            eprintln!("{e}");
            return e.exit_code();
        }
    };
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(format!("{}-repose", loaded.scenario.name)));
    let jobs = args
        .jobs
        .map(|j| j as usize)
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get()));
    let r = match measure(&loaded, args.seeds, jobs, &out) {
        Ok(r) => r,
        Err(e) => {
            eprintln!("{e}");
            return e.code();
        }
    };
    for s in &r.seeds {
        println!(
            "  seed {}: angle of repose {:.2} +- {:.2} deg ({} surface columns, heap {:.3} m high, {})",
            s.seed, s.angle_deg, s.se_deg, s.points, s.height_m, s.end_reason
        );
        if s.end_reason != "rest" {
            println!("  warning: seed {} ended at its time limit, not at rest", s.seed);
        }
    }
    let spread = if r.angle_deg_sd.is_finite() {
        format!(" +- {:.2} (sd over {} seeds)", r.angle_deg_sd, r.seeds.len())
    } else {
        String::new()
    };
    let k = &r.reference;
    println!(
        "{}: angle of repose {:.2}{spread} deg; K0 (Jaky) {:.3}, Ka Rankine {:.3}, Ka Coulomb {:.3} (delta = {:.1} \
         deg, {}), Kp Rankine {:.3}",
        r.scenario,
        r.angle_deg_mean,
        k.k0_jaky,
        k.ka_rankine,
        k.ka_coulomb,
        k.wall_friction_angle_deg,
        k.wall_friction_source,
        k.kp_rankine
    );
    println!("  paste into the scenario: {}", r.scenario_line);
    let json = match serde_json::to_string_pretty(&r) {
        Ok(j) => j,
        Err(e) => {
            eprintln!("cannot write {REPOSE_JSON}: {e}");
            return exit::RUNTIME;
        }
    };
    let path = out.join(REPOSE_JSON);
    if let Err(e) = std::fs::write(&path, json + "\n") {
        eprintln!("cannot write {}: {e}", path.display());
        return exit::RUNTIME;
    }
    println!("  results: {}", path.display());
    if r.angle_deg_mean.is_finite() {
        exit::OK
    } else {
        exit::RUNTIME
    }
}
