//! Ensembles: one scenario run once per seed, its results gathered as
//! statistics over the seeds (`sabo run SCENARIO --seeds N`,
//! docs/ensembles.md).
//!
//! A regular packing settles into one realisation of many: with only the
//! seed changed, K moves by 15-30 %. A finding is therefore a statistic
//! over seeds, with its spread, never one run.
//!
//! **Members.** Member `k` (from 0) of an ensemble of `N` is the scenario
//! with its `seed` plus `k`, and every packing that sets a `seed` of its
//! own with that seed plus `k` (packings without one derive theirs from the
//! scenario's seed), so every random choice (initial velocities, random
//! packings and orientations) is drawn anew; member 0 is the scenario
//! itself. Its folder is `seed-<s>/` with `s` the scenario seed it ran
//! with, and its scenario file there has no `ensemble` section (it is one
//! run). The members run through the sweep machinery: the same worker pool,
//! the same resume (a member whose folder holds a finished summary of the
//! same scenario text is not run again).
//!
//! **Statistics** ([`SeedStats`]) over the finished members, per quantity:
//! count `n`, mean, sample standard deviation `sd` (`n - 1`), standard
//! error `se = sd / sqrt(n)`, median, the 5 % and 95 % quantiles (linear
//! between order statistics: the `(n - 1) q`-th value, Hyndman and Fan's
//! type 7, numpy's default), min and max. The quantities come from each
//! member's `summary.json` (`QUANTITIES` lists them with their source);
//! the pressure bands of the figures from each member's
//! `wall_contacts.csv`.

use std::path::{Path, PathBuf};

use sabo_report::csv;
use sabo_report::figures::ensemble::{Band, BandBin, SeedSeries, band_chart, seed_chart};
use sabo_report::results_dir::{ResultsDir, WALL_CONTACTS};
use sabo_scenario::LoadOptions;
use serde::Serialize;
use serde_json::Value;

use crate::plan::{Kind, Sweep, Variant, check_variant, scenario_text};
use crate::schema::{Combine, Replicates, SweepFile};
use crate::summary::{FINISHED, INVALID, NOT_RUN, read_summary, summary_warnings};

pub use crate::names::{
    BAND_FIGURE, ENSEMBLE_CSV, ENSEMBLE_JSON, ENSEMBLE_REPORT, ENSEMBLE_SEEDS_CSV, FRONT_BAND_FIGURE, K_BY_SEED_FIGURE,
    SIDES,
};

/// The folder of the member that ran with scenario seed `seed`.
pub(crate) fn member_folder(seed: u64) -> String {
    format!("seed-{seed}")
}

/// The scenario seeds of an ensemble of `n` members of a scenario with
/// seed `base`: `base, base + 1, ..` (wrapping).
pub(crate) fn member_seeds(base: u64, n: u32) -> Vec<u64> {
    (0..u64::from(n)).map(|k| base.wrapping_add(k)).collect()
}

/// Plans the ensemble of `n` members of the scenario `src` (the text of
/// `file`, named in messages), whose members' folders go under `out`,
/// each checked with `options` as any scenario file is. An error is the
/// base scenario's own (it does not parse); a member that cannot be
/// written or loaded carries its error as a sweep variant does.
pub fn plan(src: &str, file: &str, n: u32, out: &Path, options: &LoadOptions) -> Result<Sweep, String> {
    let (base, _) = sabo_scenario::parse_str(src, file).map_err(|e| e.to_string())?;
    let tree = serde_json::to_value(&base).map_err(|e| format!("{file}: cannot take the scenario apart: {e}"))?;
    let seeds = member_seeds(base.seed, n);
    let path = PathBuf::from(file);
    let variants = seeds
        .iter()
        .enumerate()
        .map(|(k, &seed)| {
            let mut v = Variant {
                index: k,
                folder: member_folder(seed),
                settings: Vec::new(),
                seed: Some(seed),
                scenario: None,
                error: None,
            };
            let text = member_scenario(&tree, &base.name, k as u64, seed, file);
            check_variant(&mut v, text, &path, out, options);
            v
        })
        .collect();
    let def = SweepFile {
        name: base.name.clone(),
        description: base.description.clone(),
        base: file.to_string(),
        axes: Vec::new(),
        combine: Combine::Product,
        replicates: Some(Replicates {
            path: "seed".into(),
            seeds,
        }),
        figures: Vec::new(),
    };
    Ok(Sweep {
        file: path,
        def,
        variants,
        kind: Kind::Ensemble,
    })
}

/// The scenario text of member `k` (scenario seed `seed`) of the ensemble
/// of the scenario `tree` named `name` from `file`.
fn member_scenario(tree: &Value, name: &str, k: u64, seed: u64, file: &str) -> Result<String, String> {
    let mut t = tree.clone();
    let Value::Object(top) = &mut t else {
        return Err("the scenario is not a structure".into());
    };
    top.insert("name".into(), Value::String(format!("{name}-{}", member_folder(seed))));
    top.insert("seed".into(), Value::from(seed));
    top.remove("ensemble");
    // Packings are enums (`{"Lattice": {..}}`): a seed of their own moves
    // with the member.
    if let Some(Value::Array(fill)) = top.get_mut("fill") {
        for packing in fill {
            if let Value::Object(variant) = packing {
                for body in variant.values_mut() {
                    if let Some(s) = body.get("seed").and_then(Value::as_u64) {
                        body["seed"] = Value::from(s.wrapping_add(k));
                    }
                }
            }
        }
    }
    let header = format!(
        "// Member {k} of the ensemble `{name}`: the scenario {file} with seed {seed} (packings with a seed of \
         their own: that seed + {k}).\n// Written by sabo {}.\n",
        env!("CARGO_PKG_VERSION")
    );
    scenario_text(&t, &header)
}

/// Mean, spread and quantiles of one quantity over the members (non-finite
/// values left out; every field NaN, `null` in JSON, without values).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SeedStats {
    /// How many members gave a finite value.
    pub n: usize,
    /// Their mean.
    pub mean: f64,
    /// Sample standard deviation (`n - 1`; NaN below two values).
    pub sd: f64,
    /// Standard error of the mean, `sd / sqrt(n)`.
    pub se: f64,
    /// The median.
    pub median: f64,
    /// The 5 % quantile.
    pub p05: f64,
    /// The 95 % quantile.
    pub p95: f64,
    /// The smallest.
    pub min: f64,
    /// The largest.
    pub max: f64,
}

/// The `q`-quantile of the sorted `v` (not empty), linear between order
/// statistics: position `(n - 1) q` (Hyndman and Fan 1996, type 7).
pub fn quantile(v: &[f64], q: f64) -> f64 {
    let pos = (v.len() - 1) as f64 * q;
    let lo = pos.floor() as usize;
    let hi = (lo + 1).min(v.len() - 1);
    v[lo] + (pos - lo as f64) * (v[hi] - v[lo])
}

impl SeedStats {
    /// The statistics of the finite values of `values`.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let n = v.len();
        if n == 0 {
            return Self {
                n: 0,
                mean: f64::NAN,
                sd: f64::NAN,
                se: f64::NAN,
                median: f64::NAN,
                p05: f64::NAN,
                p95: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let sd = if n >= 2 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            f64::NAN
        };
        Self {
            n,
            mean,
            sd,
            se: sd / (n as f64).sqrt(),
            median: quantile(&v, 0.5),
            p05: quantile(&v, 0.05),
            p95: quantile(&v, 0.95),
            min: v[0],
            max: v[n - 1],
        }
    }
}

/// Where a quantity is read in a member's `summary.json`.
#[derive(Clone, Copy, Debug)]
enum Source {
    /// A number at this path from the top (fields joined by `.`).
    Top(&'static str),
    /// A number at this path in each wall's entry (`walls[]`, named by
    /// its `name`).
    Wall(&'static str),
    /// A number at this path in `earth_pressure_coefficient_sides` (the
    /// side walls pooled; its "wall" is [`SIDES`]).
    Sides(&'static str),
    /// A number at this path in each `front_pressure[]` entry (named by
    /// its `wall`).
    Front(&'static str),
}

/// The quantities of an ensemble: name, where each member's value is
/// read, what it is (docs/ensembles.md has the same list).
const QUANTITIES: &[(&str, Source, &str)] = &[
    ("fill_height_m", Source::Top("fill.height_m"), "fill height H (m)"),
    (
        "solid_fraction",
        Source::Top("solid_fraction.whole_fill"),
        "solid fraction of the fill: particle area / (B H)",
    ),
    (
        "solid_fraction_window",
        Source::Top("solid_fraction.window"),
        "solid fraction in the window away from the walls and the top",
    ),
    (
        "sigma_vmax_pa",
        Source::Top("fill.sigma_vmax_pa"),
        "measured vertical pressure on the bottom (Pa)",
    ),
    (
        "horizontal_balance",
        Source::Top("conservation.horizontal_wall_force_sum_over_weight"),
        "sum of horizontal wall forces / W",
    ),
    (
        "vertical_balance",
        Source::Top("conservation.vertical_wall_load_minus_weight_over_weight"),
        "(vertical wall load - W) / W",
    ),
    (
        "simulated_time_s",
        Source::Top("simulated_time_s"),
        "simulated time at the end (s)",
    ),
    (
        "k_height_mean",
        Source::Sides("height.mean"),
        "eq. 23, height reading: mean over the side walls' contacts",
    ),
    (
        "k_height_median",
        Source::Sides("height.median"),
        "eq. 23, height reading: median over the side walls' contacts",
    ),
    (
        "k_depth_mean",
        Source::Sides("depth.mean"),
        "eq. 23, depth reading: mean over the side walls' contacts",
    ),
    (
        "k_depth_median",
        Source::Sides("depth.median"),
        "eq. 23, depth reading: median over the side walls' contacts",
    ),
    (
        "k_aggregate",
        Source::Sides("aggregate"),
        "sum P_h / (walls sigma_vmax H t / 2) over the side walls",
    ),
    (
        "k_measured_mean",
        Source::Sides("measured_sigma_v.mean"),
        "K against the measured vertical stress: mean over the side walls' contacts",
    ),
    (
        "k_height_mean",
        Source::Wall("earth_pressure_coefficient.height.mean"),
        "eq. 23, height reading: mean over the wall's contacts",
    ),
    (
        "k_height_median",
        Source::Wall("earth_pressure_coefficient.height.median"),
        "eq. 23, height reading: median over the wall's contacts",
    ),
    (
        "k_depth_mean",
        Source::Wall("earth_pressure_coefficient.depth.mean"),
        "eq. 23, depth reading: mean over the wall's contacts",
    ),
    (
        "k_depth_median",
        Source::Wall("earth_pressure_coefficient.depth.median"),
        "eq. 23, depth reading: median over the wall's contacts",
    ),
    (
        "k_aggregate",
        Source::Wall("earth_pressure_coefficient.aggregate"),
        "sum P_h / (sigma_vmax H t / 2) of the wall",
    ),
    (
        "normal_force_n",
        Source::Wall("normal_force_n"),
        "the wall's total normal force (N)",
    ),
    (
        "tangential_force_n",
        Source::Wall("tangential_force_n"),
        "the wall's total tangential force (N)",
    ),
    ("force_x_n", Source::Wall("force_x_n"), "the wall's total force, x (N)"),
    ("force_y_n", Source::Wall("force_y_n"), "the wall's total force, y (N)"),
    ("contacts", Source::Wall("contacts"), "particles touching the wall"),
    (
        "thrust_n_per_m",
        Source::Wall("design.thrust_n_per_m"),
        "the wall's thrust sum P_h per m of thickness (N/m)",
    ),
    (
        "height_of_application_m",
        Source::Wall("design.height_of_application_m"),
        "the thrust's height above the wall's foot (m)",
    ),
    (
        "moment_about_foot_n_m_per_m",
        Source::Wall("design.moment_about_foot_n_m_per_m"),
        "the overturning moment of the normal forces about the wall's foot per m (N m/m)",
    ),
    (
        "shear_n_per_m",
        Source::Wall("design.shear_n_per_m"),
        "the shear along the wall, towards its foot, per m (N/m)",
    ),
    (
        "balance_x",
        Source::Top("balance.x_over_weight"),
        "(sum of horizontal wall forces - loads' x force) / W",
    ),
    (
        "balance_y",
        Source::Top("balance.y_over_weight"),
        "(vertical wall load - W - loads' downward force) / W",
    ),
    (
        "front_mean_over_p",
        Source::Front("mean_over_back_pressure"),
        "the front wall's mean pressure over H per back pressure",
    ),
    (
        "front_lower_over_p",
        Source::Front("lower_third_pa"),
        "the front wall's lower-third mean pressure per back pressure",
    ),
    (
        "front_middle_over_p",
        Source::Front("middle_third_pa"),
        "the front wall's middle-third mean pressure per back pressure",
    ),
    (
        "front_upper_over_p",
        Source::Front("upper_third_pa"),
        "the front wall's upper-third mean pressure per back pressure",
    ),
    (
        "front_lower_over_upper",
        Source::Front("lower_over_upper"),
        "the front wall's lower-third over upper-third mean pressure",
    ),
    (
        "front_thrust_over_p",
        Source::Front("thrust_per_back_pressure_m"),
        "the front wall's thrust per back pressure, P / (p t) (m)",
    ),
    (
        "front_height_of_application_m",
        Source::Front("height_of_application_m"),
        "the front wall's thrust's height above its foot (m)",
    ),
    (
        "front_moment_over_p",
        Source::Front("moment_per_back_pressure_m2"),
        "the front wall's moment about its foot per back pressure, M / (p t) (m^2)",
    ),
    (
        "front_thrust_over_applied",
        Source::Front("thrust_over_applied"),
        "the front wall's thrust over the load's applied force",
    ),
];

/// The number at the dotted `path` in `v`.
fn at(v: &Value, path: &str) -> Option<f64> {
    path.split('.').try_fold(v, |v, k| v.get(k))?.as_f64()
}

/// One member of the ensemble as found in its folder.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Member {
    /// The scenario seed it ran with.
    pub seed: u64,
    /// Its folder, relative to the ensemble's.
    pub folder: String,
    /// `finished`, `failed`, `interrupted` (its summary's status),
    /// `invalid` or `not_run`.
    pub status: String,
    /// Why it ended (`rest`, `time_limit`, ..), when it has a summary.
    pub end_reason: String,
}

/// One quantity over the members.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct QuantityStats {
    /// The quantity's name (`QUANTITIES`).
    pub quantity: String,
    /// The wall it belongs to, [`SIDES`] for the side walls pooled, empty
    /// for the fill and the run.
    pub wall: String,
    /// What it is.
    pub description: String,
    /// Its statistics over the finished members.
    #[serde(flatten)]
    pub stats: SeedStats,
    /// Each finished member's value (`null`: undefined), in member order.
    pub values: Vec<MemberValue>,
}

/// A member's value of a quantity.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MemberValue {
    /// The member's scenario seed.
    pub seed: u64,
    /// Its value.
    pub value: f64,
}

/// `ensemble.json`: the ensemble's statistics.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnsembleSummary {
    /// The scenario's name.
    pub ensemble: String,
    /// The scenario file.
    pub scenario_file: String,
    /// Every member, in order.
    pub members: Vec<Member>,
    /// Members that finished (the statistics are over these).
    pub finished: usize,
    /// Finished members that ended at rest (the others on their time
    /// limit).
    pub at_rest: usize,
    /// What a reader should know before trusting the numbers.
    pub warnings: Vec<String>,
    /// The statistics, per quantity and wall.
    pub quantities: Vec<QuantityStats>,
    /// How the statistics are defined.
    pub definitions: EnsembleDefinitions,
}

/// The definitions behind `ensemble.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EnsembleDefinitions {
    /// The members.
    pub members: &'static str,
    /// The statistics.
    pub statistics: &'static str,
    /// The quantities' source.
    pub quantities: &'static str,
}

/// The definitions of this version.
pub const DEFINITIONS: EnsembleDefinitions = EnsembleDefinitions {
    members: "member k (from 0) runs the scenario with seed + k (packings with a seed of their own: that seed + k); \
              folder seed-<scenario seed>",
    statistics: "over the finished members: n, mean, sd (sample, n - 1), se = sd / sqrt(n), median, p05 and p95 \
                 (linear between order statistics, type 7), min, max; undefined values left out",
    quantities: "each member's summary.json: K of the side walls pooled (wall `sides`) and per side wall in the height \
                 and depth readings of eq. 23 and the aggregate, wall totals, fill height, sigma_vmax, the balance \
                 checks, the front wall's pressure per back pressure",
};

impl EnsembleSummary {
    /// The statistics of `quantity` of `wall`, if the ensemble has them.
    pub fn get(&self, quantity: &str, wall: &str) -> Option<&QuantityStats> {
        self.quantities
            .iter()
            .find(|q| q.quantity == quantity && q.wall == wall)
    }
}

/// The members of `sweep` (an ensemble) and their summaries, read from
/// their folders under `out`.
fn members(sweep: &Sweep, out: &Path) -> Vec<(Member, Option<Value>)> {
    sweep
        .variants
        .iter()
        .map(|v| {
            let summary = if v.error.is_some() {
                None
            } else {
                read_summary(&out.join(&v.folder))
            };
            let status = match (&v.error, &summary) {
                (Some(_), _) => INVALID.to_string(),
                (None, None) => NOT_RUN.to_string(),
                (None, Some(s)) => s.get("status").and_then(Value::as_str).unwrap_or(NOT_RUN).to_string(),
            };
            let end_reason = summary
                .as_ref()
                .and_then(|s| s.get("end_reason"))
                .and_then(Value::as_str)
                .unwrap_or("")
                .to_string();
            let member = Member {
                seed: v.seed.unwrap_or_default(),
                folder: v.folder.clone(),
                status,
                end_reason,
            };
            let finished = member.status == FINISHED;
            (member, summary.filter(|_| finished))
        })
        .collect()
}

/// Every `(quantity, wall, value)` of one member's summary, in
/// [`QUANTITIES`] order, walls in the summary's order.
fn member_values(s: &Value) -> Vec<(&'static str, String, f64)> {
    let walls = s.get("walls").and_then(Value::as_array).cloned().unwrap_or_default();
    let fronts = s
        .get("front_pressure")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    let mut out = Vec::new();
    for &(name, source, _) in QUANTITIES {
        match source {
            Source::Top(path) => {
                if let Some(v) = at(s, path) {
                    out.push((name, String::new(), v));
                }
            }
            Source::Sides(path) => {
                if let Some(sides) = s.get("earth_pressure_coefficient_sides") {
                    out.push((name, SIDES.to_string(), at(sides, path).unwrap_or(f64::NAN)));
                }
            }
            Source::Wall(path) => {
                for w in &walls {
                    let Some(wall) = w.get("name").and_then(Value::as_str) else {
                        continue;
                    };
                    // K exists on side walls only: a missing section is no
                    // value, not an undefined one.
                    let first = path.split('.').next().unwrap_or(path);
                    if w.get(first).is_some() {
                        out.push((name, wall.to_string(), at(w, path).unwrap_or(f64::NAN)));
                    }
                }
            }
            Source::Front(path) => {
                for f in &fronts {
                    let Some(wall) = f.get("wall").and_then(Value::as_str) else {
                        continue;
                    };
                    let p = at(f, "back_pressure_pa").unwrap_or(f64::NAN);
                    let v = at(f, path).unwrap_or(f64::NAN);
                    // Thirds are pressures (Pa): per back pressure here.
                    let v = if path.ends_with("_pa") { v / p } else { v };
                    out.push((name, wall.to_string(), v));
                }
            }
        }
    }
    out
}

/// The statistics of the ensemble `sweep` from its members' folders
/// under `out`.
pub fn summarise(sweep: &Sweep, out: &Path) -> EnsembleSummary {
    summarise_found(sweep, members(sweep, out))
}

/// The statistics of `sweep` from its members as [`members`] found them
/// (each with its summary when it finished).
fn summarise_found(sweep: &Sweep, found: Vec<(Member, Option<Value>)>) -> EnsembleSummary {
    let mut quantities: Vec<QuantityStats> = Vec::new();
    for (m, s) in &found {
        let Some(s) = s else { continue };
        for (name, wall, value) in member_values(s) {
            let q = match quantities.iter_mut().find(|q| q.quantity == name && q.wall == wall) {
                Some(q) => q,
                None => {
                    let description = QUANTITIES
                        .iter()
                        .find(|(n, _, _)| *n == name)
                        .map_or("", |(_, _, d)| *d);
                    quantities.push(QuantityStats {
                        quantity: name.to_string(),
                        wall,
                        description: description.to_string(),
                        stats: SeedStats::of([]),
                        values: Vec::new(),
                    });
                    quantities.last_mut().expect("just pushed")
                }
            };
            q.values.push(MemberValue { seed: m.seed, value });
        }
    }
    for q in &mut quantities {
        q.stats = SeedStats::of(q.values.iter().map(|v| v.value));
    }
    let finished = found.iter().filter(|(_, s)| s.is_some()).count();
    let at_rest = found
        .iter()
        .filter(|(m, s)| s.is_some() && m.end_reason == "rest")
        .count();
    let mut warnings = Vec::new();
    let n = found.len();
    if finished < n {
        warnings.push(format!(
            "{} of {n} members did not finish: the statistics are over the {finished} that did",
            n - finished
        ));
    }
    if at_rest < finished {
        let which: Vec<&str> = found
            .iter()
            .filter(|(m, s)| s.is_some() && m.end_reason != "rest")
            .map(|(m, _)| m.folder.as_str())
            .collect();
        warnings.push(format!(
            "{} finished member(s) ended on the time limit, not at rest ({}): their fill may still have been \
             moving; they are in the statistics",
            finished - at_rest,
            which.join(", ")
        ));
    }
    if finished == 1 {
        warnings.push("one finished member: no spread can be given".into());
    }
    // Each member's own warnings (a stage that never settled, K from too
    // few contacts, ...), named by its folder.
    for (m, s) in &found {
        if let Some(s) = s {
            for w in summary_warnings(s) {
                warnings.push(format!("{}: {w}", m.folder));
            }
        }
    }
    EnsembleSummary {
        ensemble: sweep.def.name.clone(),
        scenario_file: sweep.file.display().to_string(),
        members: found.into_iter().map(|(m, _)| m).collect(),
        finished,
        at_rest,
        warnings,
        quantities,
        definitions: DEFINITIONS,
    }
}

/// `ensemble.csv`: one row per quantity and wall.
pub(crate) fn stats_csv(e: &EnsembleSummary) -> String {
    let mut w = csv::Writer::new(&[
        "quantity", "wall", "n", "mean", "sd", "se", "median", "p05", "p95", "min", "max",
    ]);
    for q in &e.quantities {
        let s = &q.stats;
        w.row(&[
            csv::text(&q.quantity),
            csv::text(&q.wall),
            s.n.to_string(),
            csv::num(s.mean),
            csv::num(s.sd),
            csv::num(s.se),
            csv::num(s.median),
            csv::num(s.p05),
            csv::num(s.p95),
            csv::num(s.min),
            csv::num(s.max),
        ]);
    }
    w.finish()
}

/// The column of a quantity of a wall in `ensemble_seeds.csv`:
/// `k_height_mean_sides`, `normal_force_n_left`, `fill_height_m`.
pub(crate) fn seed_column(quantity: &str, wall: &str) -> String {
    if wall.is_empty() {
        quantity.to_string()
    } else {
        format!("{quantity}_{wall}")
    }
}

/// `ensemble_seeds.csv`: one row per member (finished or not), one column
/// per quantity.
pub(crate) fn seeds_csv(e: &EnsembleSummary) -> String {
    let mut header: Vec<String> = ["seed", "folder", "status", "end_reason"].map(String::from).to_vec();
    header.extend(e.quantities.iter().map(|q| seed_column(&q.quantity, &q.wall)));
    let names: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut w = csv::Writer::new(&names);
    for m in &e.members {
        let mut row = vec![
            m.seed.to_string(),
            csv::text(&m.folder),
            csv::text(&m.status),
            csv::text(&m.end_reason),
        ];
        row.extend(e.quantities.iter().map(|q| {
            q.values
                .iter()
                .find(|v| v.seed == m.seed)
                .map_or_else(String::new, |v| csv::num(v.value))
        }));
        w.row(&row);
    }
    w.finish()
}

/// The pressure of one wall of one member against height: `(height,
/// force)` of each of its contacts, from `wall_contacts.csv`.
fn wall_forces(dir: &Path, wall: &str) -> Result<Vec<(f64, f64)>, String> {
    let name = dir.join(WALL_CONTACTS);
    let src = std::fs::read_to_string(&name).map_err(|e| format!("cannot read {}: {e}", name.display()))?;
    let t = csv::Table::parse(&src, &name.display().to_string()).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for r in 0..t.len() {
        if t.str(r, "wall").map_err(|e| e.to_string())? == wall {
            let h = t.f64(r, "height_m").map_err(|e| e.to_string())?;
            let f = t.f64(r, "normal_force_n").map_err(|e| e.to_string())?;
            out.push((h, f));
        }
    }
    Ok(out)
}

/// The band of `wall` over the finished members of `found`: bins of
/// `bin` (m) of height from 0 to the highest fill; each member's bin
/// pressure is the sum of its contacts' normal forces in the bin over
/// `bin t` (force per unit height and thickness), divided by `scale`
/// (the back pressure for the front band, else 1); the band is the mean
/// and sample standard deviation over the members, bin by bin.
fn band(
    out: &Path,
    found: &[(Member, f64)],
    wall: &str,
    bin: f64,
    thickness: f64,
    scale: &dyn Fn(&Member) -> f64,
) -> Result<Vec<BandBin>, String> {
    let top = found.iter().map(|(_, h)| *h).fold(0.0, f64::max);
    let bins = ((top / bin).ceil() as usize).max(1);
    let mut per_member: Vec<Vec<f64>> = Vec::new();
    for (m, _) in found {
        let mut p = vec![0.0; bins];
        for (h, f) in wall_forces(&out.join(&m.folder), wall)? {
            let k = ((h / bin).floor().max(0.0) as usize).min(bins - 1);
            p[k] += f / (bin * thickness) / scale(m);
        }
        per_member.push(p);
    }
    Ok((0..bins)
        .map(|k| {
            let s = SeedStats::of(per_member.iter().map(|p| p[k]));
            BandBin {
                from_m: k as f64 * bin,
                to_m: (k + 1) as f64 * bin,
                mean: s.mean,
                sd: s.sd,
            }
        })
        .collect())
}

/// The ensemble's figures: the side walls' pressure bands, the front
/// wall's band per back pressure (with a back pressure), K by seed.
/// `summaries` are the finished members' `summary.json`s, in member order.
/// Returns `(stem, svg)` pairs.
pub fn figures(
    e: &EnsembleSummary,
    summaries: &[(Member, Value)],
    out: &Path,
) -> Result<Vec<(String, String)>, String> {
    let Some((_, first)) = summaries.first() else {
        return Ok(Vec::new());
    };
    let bin = at(first, "fill.pressure_bin_m").unwrap_or(f64::NAN);
    let thickness = at(first, "fill.thickness_m").unwrap_or(1.0);
    let found: Vec<(Member, f64)> = summaries
        .iter()
        .map(|(m, s)| (m.clone(), at(s, "fill.height_m").unwrap_or(0.0)))
        .collect();
    let side_walls: Vec<String> = first
        .get("walls")
        .and_then(Value::as_array)
        .map(|ws| {
            ws.iter()
                .filter(|w| w.get("role").and_then(Value::as_str) == Some("side"))
                .filter_map(|w| w.get("name")?.as_str().map(String::from))
                .collect()
        })
        .unwrap_or_default();
    let removed: Vec<String> = first
        .get("removed_walls")
        .and_then(Value::as_array)
        .map(|ws| ws.iter().filter_map(|w| w.as_str().map(String::from)).collect())
        .unwrap_or_default();
    let mut figures = Vec::new();
    let n = found.len();
    let subtitle = format!(
        "{n} seeds: mean (line) +- one sample sd (band) per bin of {} cm",
        csv::num((bin * 1e4).round() / 1e2)
    );
    if bin > 0.0 {
        let one = |_: &Member| 1.0;
        let mut bands = Vec::new();
        for w in side_walls.iter().filter(|w| !removed.contains(w)) {
            bands.push(Band {
                label: w.clone(),
                bins: band(out, &found, w, bin, thickness, &one)?,
            });
        }
        figures.push((
            BAND_FIGURE.to_string(),
            band_chart(
                &format!("{}: side-wall pressure over seeds", e.ensemble),
                &subtitle,
                "pressure (kPa)",
                1e-3,
                &bands,
            ),
        ));
        let fronts: Vec<(String, f64)> = first
            .get("front_pressure")
            .and_then(Value::as_array)
            .map(|fs| {
                fs.iter()
                    .filter_map(|f| Some((f.get("wall")?.as_str()?.to_string(), at(f, "back_pressure_pa")?)))
                    .collect()
            })
            .unwrap_or_default();
        if !fronts.is_empty() {
            let p_of = |m: &Member| {
                summaries
                    .iter()
                    .find(|(s, _)| s.seed == m.seed)
                    .and_then(|(_, s)| {
                        s.get("front_pressure")?
                            .as_array()?
                            .first()
                            .and_then(|f| at(f, "back_pressure_pa"))
                    })
                    .unwrap_or(f64::NAN)
            };
            let mut bands = Vec::new();
            for (w, _) in &fronts {
                bands.push(Band {
                    label: format!("{w} (front)"),
                    bins: band(out, &found, w, bin, thickness, &p_of)?,
                });
            }
            figures.push((
                FRONT_BAND_FIGURE.to_string(),
                band_chart(
                    &format!(
                        "{}: front-wall pressure per back pressure, p = {} kPa",
                        e.ensemble,
                        csv::num(fronts[0].1 / 1e3)
                    ),
                    &subtitle,
                    "pressure / p",
                    1.0,
                    &bands,
                ),
            ));
        }
    }
    let series: Vec<SeedSeries> = [
        ("k_height_mean", "eq. 23, height reading (mean)"),
        ("k_height_median", "eq. 23, height reading (median)"),
        ("k_depth_mean", "eq. 23, depth reading (mean)"),
        ("k_aggregate", "aggregate (resultant)"),
    ]
    .iter()
    .filter_map(|(q, label)| {
        let q = e.get(q, SIDES)?;
        Some(SeedSeries {
            label: label.to_string(),
            values: q.values.iter().map(|v| (v.seed, v.value)).collect(),
            mean: q.stats.mean,
        })
    })
    .collect();
    if !series.is_empty() {
        figures.push((
            K_BY_SEED_FIGURE.to_string(),
            seed_chart(
                &format!("{}: K of the side walls, each seed", e.ensemble),
                &format!("{n} seeds; dashed: the mean over seeds"),
                &series,
            ),
        ));
    }
    Ok(figures)
}

/// Writes `ensemble.json`, `ensemble.csv`, `ensemble_seeds.csv`, the
/// figures (`.svg`, `.png`) and the page `results.html` of the ensemble `sweep` in `out`, atomically;
/// returns the file names.
pub fn write(sweep: &Sweep, out: &Path) -> Result<Vec<String>, String> {
    // Every summary read once, for the statistics and the figures.
    let found = members(sweep, out);
    let summaries: Vec<(Member, Value)> = found
        .iter()
        .filter_map(|(m, s)| Some((m.clone(), s.clone()?)))
        .collect();
    let e = summarise_found(sweep, found);
    let figures = figures(&e, &summaries, out)?;
    let mut files: Vec<(String, Vec<u8>)> = Vec::new();
    for (stem, svg) in &figures {
        let png = sabo_report::figures::to_png(svg, sabo_report::figures::PNG_SCALE)
            .map_err(|err| format!("cannot render {stem}.png: {err}"))?;
        files.push((format!("{stem}.svg"), svg.clone().into_bytes()));
        files.push((format!("{stem}.png"), png));
    }
    files.push((ENSEMBLE_CSV.into(), stats_csv(&e).into_bytes()));
    files.push((ENSEMBLE_SEEDS_CSV.into(), seeds_csv(&e).into_bytes()));
    let value = serde_json::to_value(&e).map_err(|err| format!("cannot write {ENSEMBLE_JSON}: {err}"))?;
    let page = crate::page::ensemble_page(&value, summaries.first().map(|(_, s)| s), &figures);
    files.push((sabo_report::html::RESULTS_HTML.into(), page.into_bytes()));
    let json = serde_json::to_string_pretty(&e).map_err(|err| format!("cannot write {ENSEMBLE_JSON}: {err}"))?;
    // The statistics last: a folder with them is a complete aggregate.
    files.push((ENSEMBLE_JSON.into(), json.into_bytes()));
    ResultsDir::open(out)
        .write_all_atomic(&files)
        .map_err(|err| format!("cannot write the ensemble's files in {}: {err}", out.display()))?;
    Ok(files.into_iter().map(|(n, _)| n).collect())
}
