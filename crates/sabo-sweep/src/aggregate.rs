//! The aggregate of a sweep: `sweep.csv`, one row per variant with its
//! axis values and its run's key results copied from the run's
//! `summary.json`, and the design charts drawn from it.
//!
//! Columns (docs/sweeps.md): `variant`, `folder`, one per axis (the
//! value's label), `seed` (with replicates), `status` (`finished`,
//! `failed`, `interrupted` from the summary; `invalid` for a bad value;
//! `not_run` without a summary), `end_reason`, `wall_time_s`,
//! `simulated_time_s`, `steps`, `particles`; K pooled over the contacts of
//! all side walls (the summary's `earth_pressure_coefficient_sides`):
//! `k_height_mean_side`, `k_height_median_side` (eq. 23, height reading),
//! `k_depth_mean_side`, `k_depth_median_side` (depth reading),
//! `k_aggregate_side` (`sum P_h / (walls sigma_vmax H t / 2)`); per side
//! wall `W`: `k_height_mean_W`, `k_height_median_W`, `k_depth_mean_W`,
//! `k_depth_median_W`, `k_depth_sd_W` (the sample standard deviation over
//! the wall's particles), `k_aggregate_W`, `k_count_W` (the particles with
//! a depth-reading K); per front wall `W` under a back pressure:
//! `front_W_back_pressure_pa` and the wall's mean pressure per back
//! pressure over the whole fill height and in its thirds,
//! `front_W_mean_over_p`, `front_W_lower_over_p`, `front_W_middle_over_p`,
//! `front_W_upper_over_p` (Fig. 8 (c)). Numbers are the summary's, in the
//! CSV rules of `sabo_report::csv`; the table is a function of the files
//! alone, so a resumed sweep's equals an uninterrupted one's.

use std::path::Path;

use sabo_report::analysis::Stats;
use sabo_report::csv;
use sabo_report::figures::design_chart::{Line, Point, design_chart};
use sabo_report::results_dir::{ResultsDir, SUMMARY};
use serde_json::Value;

use crate::plan::{Sweep, Variant};

/// The aggregate table's file name.
pub const SWEEP_CSV: &str = "sweep.csv";

/// The status of a variant with a bad value.
pub const INVALID: &str = "invalid";
/// The status of a variant without a summary.
pub const NOT_RUN: &str = "not_run";
/// The status of a finished run (as in `summary.json`).
pub const FINISHED: &str = "finished";

/// The aggregate: column names and rows of cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Table {
    /// The column names.
    pub columns: Vec<String>,
    /// The rows, one per variant, a cell per column.
    pub rows: Vec<Vec<String>>,
}

impl Table {
    /// The column's index.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The CSV text.
    pub fn to_csv(&self) -> String {
        let header: Vec<&str> = self.columns.iter().map(String::as_str).collect();
        let mut w = csv::Writer::new(&header);
        for r in &self.rows {
            w.row(r);
        }
        w.finish()
    }
}

/// A variant's finished summary in `dir`, if it has one that parses.
pub fn read_summary(dir: &Path) -> Option<Value> {
    let text = std::fs::read_to_string(dir.join(SUMMARY)).ok()?;
    serde_json::from_str(&text).ok()
}

/// The warnings of a run's `summary`: the run's own
/// (`diagnostics.warnings`: a time limit, clamps, the load) and the
/// analysis's (`warnings`: K from too few contacts, a stage that never
/// settled), in that order.
pub fn summary_warnings(summary: &Value) -> Vec<String> {
    let list = |v: Option<&Value>| -> Vec<String> {
        v.and_then(Value::as_array)
            .map(|a| a.iter().filter_map(Value::as_str).map(String::from).collect())
            .unwrap_or_default()
    };
    let mut out = list(summary.get("diagnostics").and_then(|d| d.get("warnings")));
    out.extend(list(summary.get("warnings")));
    out
}

/// Whether `summary` is that of a finished run.
pub fn is_finished(summary: &Value) -> bool {
    summary.get("status").and_then(Value::as_str) == Some(FINISHED)
}

/// A JSON number as a cell (`null`: empty).
fn num(v: Option<&Value>) -> String {
    v.and_then(Value::as_f64).map_or_else(String::new, csv::num)
}

/// The cells of one variant's row, by column name, in column order.
fn row(sweep: &Sweep, v: &Variant, summary: Option<&Value>) -> Vec<(String, String)> {
    let mut cells = vec![
        ("variant".to_string(), v.index.to_string()),
        ("folder".to_string(), csv::text(&v.folder)),
    ];
    for s in &v.settings {
        cells.push((s.axis.clone(), csv::text(&s.label)));
    }
    if sweep.def.replicates.is_some() {
        cells.push(("seed".into(), v.seed.map(|s| s.to_string()).unwrap_or_default()));
    }
    let status = match (summary, &v.error) {
        (_, Some(_)) => INVALID.to_string(),
        (None, None) => NOT_RUN.to_string(),
        (Some(s), None) => s.get("status").and_then(Value::as_str).unwrap_or(NOT_RUN).to_string(),
    };
    cells.push(("status".into(), status));
    let s = summary.filter(|_| v.error.is_none());
    let get = |k: &str| s.and_then(|s| s.get(k));
    cells.push((
        "end_reason".into(),
        get("end_reason").and_then(Value::as_str).unwrap_or("").to_string(),
    ));
    for k in ["wall_time_s", "simulated_time_s", "steps", "particles"] {
        cells.push((k.into(), num(get(k))));
    }
    let walls = get("walls").and_then(Value::as_array).cloned().unwrap_or_default();
    let sides = get("earth_pressure_coefficient_sides");
    let reading = |k: Option<&Value>, r: &str, f: &str| num(k.and_then(|k| k.get(r)).and_then(|s| s.get(f)));
    cells.push(("k_height_mean_side".into(), reading(sides, "height", "mean")));
    cells.push(("k_height_median_side".into(), reading(sides, "height", "median")));
    cells.push(("k_depth_mean_side".into(), reading(sides, "depth", "mean")));
    cells.push(("k_depth_median_side".into(), reading(sides, "depth", "median")));
    cells.push(("k_aggregate_side".into(), num(sides.and_then(|k| k.get("aggregate")))));
    for w in &walls {
        let (Some(name), Some(k)) = (
            w.get("name").and_then(Value::as_str),
            w.get("earth_pressure_coefficient"),
        ) else {
            continue;
        };
        let k = Some(k);
        cells.push((format!("k_height_mean_{name}"), reading(k, "height", "mean")));
        cells.push((format!("k_height_median_{name}"), reading(k, "height", "median")));
        cells.push((format!("k_depth_mean_{name}"), reading(k, "depth", "mean")));
        cells.push((format!("k_depth_median_{name}"), reading(k, "depth", "median")));
        cells.push((format!("k_depth_sd_{name}"), reading(k, "depth", "std_dev")));
        cells.push((format!("k_aggregate_{name}"), num(k.and_then(|k| k.get("aggregate")))));
        cells.push((format!("k_count_{name}"), reading(k, "depth", "count")));
    }
    // Each wall's design quantities (per m of thickness), walls in place.
    for w in &walls {
        let (Some(name), Some(d)) = (w.get("name").and_then(Value::as_str), w.get("design")) else {
            continue;
        };
        for (column, key) in [
            ("thrust_n_per_m", "thrust_n_per_m"),
            ("height_of_application_m", "height_of_application_m"),
            ("moment_n_m_per_m", "moment_about_foot_n_m_per_m"),
            ("shear_n_per_m", "shear_n_per_m"),
        ] {
            cells.push((format!("{column}_{name}"), num(d.get(key))));
        }
    }
    let balance = get("balance");
    cells.push(("balance_x".into(), num(balance.and_then(|b| b.get("x_over_weight")))));
    cells.push(("balance_y".into(), num(balance.and_then(|b| b.get("y_over_weight")))));
    let fronts = get("front_pressure")
        .and_then(Value::as_array)
        .cloned()
        .unwrap_or_default();
    for f in &fronts {
        let Some(wall) = f.get("wall").and_then(Value::as_str) else {
            continue;
        };
        let field = |k: &str| f.get(k).and_then(Value::as_f64).unwrap_or(f64::NAN);
        let p = field("back_pressure_pa");
        cells.push((format!("front_{wall}_back_pressure_pa"), csv::num(p)));
        cells.push((
            format!("front_{wall}_mean_over_p"),
            csv::num(field("mean_over_back_pressure")),
        ));
        // As `sabo_report::front_pressure::thirds`: each third's mean
        // pressure over p.
        for third in ["lower", "middle", "upper"] {
            cells.push((
                format!("front_{wall}_{third}_over_p"),
                csv::num(field(&format!("{third}_third_pa")) / p),
            ));
        }
        for (column, key) in [
            ("thrust_over_p_m", "thrust_per_back_pressure_m"),
            ("height_of_application_m", "height_of_application_m"),
            ("moment_over_p_m2", "moment_per_back_pressure_m2"),
            ("thrust_over_applied", "thrust_over_applied"),
        ] {
            cells.push((format!("front_{wall}_{column}"), csv::num(field(key))));
        }
    }
    cells
}

/// The aggregate of `sweep` from the variants' folders under `out`.
pub fn table(sweep: &Sweep, out: &Path) -> Table {
    let rows: Vec<Vec<(String, String)>> = sweep
        .variants
        .iter()
        .map(|v| row(sweep, v, read_summary(&out.join(&v.folder)).as_ref()))
        .collect();
    // The columns: the union over the rows, in order of first appearance.
    let mut columns: Vec<String> = Vec::new();
    for r in &rows {
        for (c, _) in r {
            if !columns.contains(c) {
                columns.push(c.clone());
            }
        }
    }
    let rows = rows
        .into_iter()
        .map(|r| {
            columns
                .iter()
                .map(|c| {
                    r.iter()
                        .find(|(k, _)| k == c)
                        .map(|(_, v)| v.clone())
                        .unwrap_or_default()
                })
                .collect()
        })
        .collect();
    Table { columns, rows }
}

/// Writes `sweep.csv` and the sweep's design charts (`.svg`, `.png`) in
/// `out`, atomically (an ensemble's files instead for an ensemble:
/// [`crate::ensemble::write`]); returns the file names.
pub fn write(sweep: &Sweep, out: &Path) -> Result<Vec<String>, String> {
    if sweep.kind == crate::plan::Kind::Ensemble {
        return crate::ensemble::write(sweep, out);
    }
    let dir = ResultsDir::open(out);
    let t = table(sweep, out);
    let put = |name: &str, bytes: &[u8]| {
        dir.write_atomic(name, bytes)
            .map_err(|e| format!("cannot write {}: {e}", out.join(name).display()))
    };
    put(SWEEP_CSV, t.to_csv().as_bytes())?;
    let mut files = vec![SWEEP_CSV.to_string()];
    for k in 0..sweep.def.figures.len() {
        let (stem, svg) = chart(sweep, &t, k).map_err(|e| format!("{}: figures[{k}]: {e}", sweep.file.display()))?;
        let png = sabo_report::figures::to_png(&svg, sabo_report::figures::PNG_SCALE)
            .map_err(|e| format!("cannot render {stem}.png: {e}"))?;
        put(&format!("{stem}.svg"), svg.as_bytes())?;
        put(&format!("{stem}.png"), &png)?;
        files.push(format!("{stem}.svg"));
        files.push(format!("{stem}.png"));
    }
    Ok(files)
}

/// The `k`-th design chart: its file stem and SVG.
pub fn chart(sweep: &Sweep, t: &Table, k: usize) -> Result<(String, String), String> {
    let f = &sweep.def.figures[k];
    let y = t.column(&f.y).ok_or_else(|| {
        format!(
            "no result `{}` in {SWEEP_CSV}; allowed: one of {}",
            f.y,
            t.columns.join(", ")
        )
    })?;
    let status = t.column("status").ok_or("no status column")?;
    let axis = |name: &str| sweep.axis_names().iter().position(|a| a == name);
    let x_axis = axis(&f.x).ok_or_else(|| format!("no axis `{}`", f.x))?;
    let line_axis = f
        .lines
        .as_deref()
        .map(|l| axis(l).ok_or_else(|| format!("no axis `{l}`")))
        .transpose()?;
    // Lines in order of first appearance, points by x.
    let mut groups: Vec<(String, Vec<(f64, f64)>)> = Vec::new();
    for (v, r) in sweep.variants.iter().zip(&t.rows) {
        let Some(x) = v.settings[x_axis].number else {
            return Err(format!(
                "the axis `{}` has the value `{}`, not a number; allowed: an axis of numbers or quantities on x",
                f.x, v.settings[x_axis].label
            ));
        };
        let label = line_axis.map_or_else(String::new, |a| {
            format!("{} = {}", sweep.def.axes[a].label(), v.settings[a].label)
        });
        let value = if r[status] == FINISHED {
            r[y].parse::<f64>().unwrap_or(f64::NAN)
        } else {
            f64::NAN
        };
        match groups.iter_mut().find(|(l, _)| *l == label) {
            Some((_, g)) => g.push((x, value)),
            None => groups.push((label, vec![(x, value)])),
        }
    }
    let lines: Vec<Line> = groups
        .into_iter()
        .map(|(label, values)| {
            let mut xs: Vec<f64> = values.iter().map(|(x, _)| *x).collect();
            xs.sort_by(f64::total_cmp);
            xs.dedup();
            let points = xs
                .into_iter()
                .map(|x| {
                    let s = Stats::of(values.iter().filter(|(vx, _)| *vx == x).map(|(_, v)| *v));
                    Point {
                        x,
                        mean: s.mean,
                        std_dev: s.std_dev,
                        count: s.count,
                    }
                })
                .collect();
            Line { label, points }
        })
        .collect();
    let stem = match &f.lines {
        Some(l) => format!("{}_vs_{}_by_{l}", f.y, f.x),
        None => format!("{}_vs_{}", f.y, f.x),
    };
    let title = format!("{}: {} against {}", sweep.def.name, f.y, f.x);
    let x_label = format!("{} ({})", f.x, sweep.def.axes[x_axis].path);
    let y_label = describe(&f.y).unwrap_or_else(|| f.y.clone());
    Ok((stem, design_chart(&title, &x_label, &y_label, &lines)))
}

/// A chart's axis label for a K column of `sweep.csv`, naming the reading
/// (`None` for other columns: the column's name is the label).
pub fn describe(column: &str) -> Option<String> {
    let (reading, rest) = [
        ("k_height_", "K height reading (h above the bottom)"),
        ("k_depth_", "K depth reading (z = H - h)"),
        ("k_aggregate_", "K aggregate (sum Ph / (σv,max H t / 2))"),
    ]
    .iter()
    .find_map(|(prefix, name)| column.strip_prefix(prefix).map(|rest| (*name, rest)))?;
    let (stat, wall) = match rest.split_once('_') {
        Some((stat @ ("mean" | "median" | "sd"), wall)) => (Some(stat), wall),
        _ => (None, rest),
    };
    let over = if wall == "side" {
        "all side walls".to_string()
    } else {
        format!("wall {wall}")
    };
    Some(match stat {
        Some("mean") => format!("{reading}, mean, {over}"),
        Some("median") => format!("{reading}, median, {over}"),
        Some(_) => format!("{reading}, sd, {over}"),
        None => format!("{reading}, {over}"),
    })
}

#[cfg(test)]
mod tests {
    use super::describe;

    #[test]
    fn k_columns_are_labelled_with_their_reading() {
        assert_eq!(
            describe("k_depth_mean_side").as_deref(),
            Some("K depth reading (z = H - h), mean, all side walls")
        );
        assert_eq!(
            describe("k_height_median_left").as_deref(),
            Some("K height reading (h above the bottom), median, wall left")
        );
        assert_eq!(
            describe("k_depth_sd_right").as_deref(),
            Some("K depth reading (z = H - h), sd, wall right")
        );
        assert!(describe("k_aggregate_side").unwrap().starts_with("K aggregate"));
        assert_eq!(describe("k_count_left"), None);
        assert_eq!(describe("front_front_mean_over_p"), None);
    }
}
