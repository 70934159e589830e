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
//! `k_aggregate_side` (`sum P_h / (walls sigma_vmax H t / 2)`); the
//! reference coefficients of the summary's `reference` block,
//! `ref_k0_jaky`, `ref_ka_rankine`, `ref_ka_coulomb`
//! (`sabo_report::reference`), and `solid_fraction` (the whole fill's,
//! `sabo_report::grading`); per side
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
use sabo_report::figures::design_chart::{DesignChart, Line, Point, Reference, design_chart};
use sabo_report::results_dir::ResultsDir;
use serde_json::Value;

use crate::plan::{Sweep, Variant};

// Named where they are defined and, as before, here.
pub use crate::names::SWEEP_CSV;
pub use crate::summary::{FINISHED, INVALID, NOT_RUN, is_finished, read_summary, summary_warnings};
pub use crate::table::{Table, possible_columns};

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
    let reference = get("reference");
    for k in ["k0_jaky", "ka_rankine", "ka_coulomb"] {
        cells.push((format!("ref_{k}"), num(reference.and_then(|r| r.get(k)))));
    }
    cells.push((
        "solid_fraction".into(),
        num(get("solid_fraction").and_then(|r| r.get("whole_fill"))),
    ));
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

/// Writes `sweep.csv`, the sweep's design charts (`.svg`, `.png`) and
/// the page `results.html` in `out`, atomically (an ensemble's files instead for an ensemble:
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
    let mut svgs = Vec::new();
    for k in 0..sweep.def.figures.len() {
        let (stem, svg) = chart(sweep, &t, k).map_err(|e| format!("{}: figures[{k}]: {e}", sweep.file.display()))?;
        let png = sabo_report::figures::to_png(&svg, sabo_report::figures::PNG_SCALE)
            .map_err(|e| format!("cannot render {stem}.png: {e}"))?;
        put(&format!("{stem}.svg"), svg.as_bytes())?;
        put(&format!("{stem}.png"), &png)?;
        files.push(format!("{stem}.svg"));
        files.push(format!("{stem}.png"));
        svgs.push((stem, svg));
    }
    let page = crate::page::sweep_page(&sweep.def.name, &sweep.file.display().to_string(), &t, &svgs);
    put(sabo_report::html::RESULTS_HTML, page.as_bytes())?;
    files.push(sabo_report::html::RESULTS_HTML.to_string());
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
    let end_reason = t.column("end_reason");
    let contacts = contact_columns(t, &f.y);
    // A variant is unsettled when it ended on the time limit or its K
    // rests on fewer than MIN_WALL_CONTACTS wall contacts.
    let unsettled = |r: &[String]| {
        let limit = end_reason.is_some_and(|c| r[c] == "time_limit");
        let few = contacts.as_ref().is_some_and(|cols| {
            let n: f64 = cols.iter().map(|&c| r[c].parse::<f64>().unwrap_or(0.0)).sum();
            n < MIN_WALL_CONTACTS as f64
        });
        limit || few
    };
    // Lines in order of first appearance, points by x.
    let mut groups: Vec<(String, Vec<Entry>)> = Vec::new();
    let mut references: Vec<Reference> = Vec::new();
    let reference_columns: Vec<(usize, &str)> = if is_k(&f.y) {
        REFERENCE_COLUMNS
            .iter()
            .filter_map(|(c, label)| t.column(c).map(|k| (k, *label)))
            .collect()
    } else {
        Vec::new()
    };
    let mut reference_values: Vec<Vec<(f64, f64)>> = vec![Vec::new(); reference_columns.len()];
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
        let finished = r[status] == FINISHED;
        let value = if finished {
            r[y].parse::<f64>().unwrap_or(f64::NAN)
        } else {
            f64::NAN
        };
        if finished {
            for (k, &(c, _)) in reference_columns.iter().enumerate() {
                reference_values[k].push((x, r[c].parse::<f64>().unwrap_or(f64::NAN)));
            }
        }
        let entry = (x, value, finished && unsettled(r));
        match groups.iter_mut().find(|(l, _)| *l == label) {
            Some((_, g)) => g.push(entry),
            None => groups.push((label, vec![entry])),
        }
    }
    for ((_, label), values) in reference_columns.iter().zip(reference_values) {
        references.push(Reference {
            label: label.to_string(),
            points: means_by_x(&values),
        });
    }
    let lines: Vec<Line> = groups
        .into_iter()
        .map(|(label, values)| {
            let counted: Vec<(f64, f64)> = values
                .iter()
                .filter(|(_, _, u)| f.include_unsettled || !u)
                .map(|&(x, v, _)| (x, v))
                .collect();
            let mut xs: Vec<f64> = values.iter().map(|(x, _, _)| *x).collect();
            xs.sort_by(f64::total_cmp);
            xs.dedup();
            let points = xs
                .into_iter()
                .map(|x| {
                    let s = Stats::of(counted.iter().filter(|(vx, _)| *vx == x).map(|(_, v)| *v));
                    Point {
                        x,
                        mean: s.mean,
                        std_dev: s.std_dev,
                        count: s.count,
                    }
                })
                .collect();
            let unsettled = values.iter().filter(|(_, _, u)| *u).map(|&(x, v, _)| (x, v)).collect();
            Line {
                label,
                points,
                unsettled,
            }
        })
        .collect();
    let stem = match &f.lines {
        Some(l) => format!("{}_vs_{}_by_{l}", f.y, f.x),
        None => format!("{}_vs_{}", f.y, f.x),
    };
    let y_label = describe(&f.y).unwrap_or_else(|| f.y.clone());
    let short = if is_k(&f.y) { "K".to_string() } else { y_label.clone() };
    let title = format!("{}: {short} against {}", sweep.def.name, f.x);
    let x_label = axis_label(&f.x, &sweep.def.axes[x_axis].path);
    let rule = format!("time limit or < {MIN_WALL_CONTACTS} wall contacts");
    let spec = DesignChart {
        title: &title,
        x_label: &x_label,
        y_label: &y_label,
        lines: &lines,
        references: &references,
        y_from_zero: is_k(&f.y) || f.y.starts_with("k_count_"),
        unsettled_in_means: f.include_unsettled,
        unsettled_rule: if contacts.is_some() { &rule } else { "time limit" },
    };
    Ok((stem, design_chart(&spec)))
}

/// One variant on a chart: x, its value, and whether it is unsettled.
type Entry = (f64, f64, bool);

/// A variant whose K rests on fewer wall contacts than this is marked
/// unsettled on a design chart of that K: a K of one or two contacts is
/// one particle's, not the wall's (the friction sweep's high-friction
/// variants stood on one contact).
pub(crate) const MIN_WALL_CONTACTS: usize = 5;

/// The reference columns a K chart draws where `sweep.csv` has them, with
/// their legend labels.
pub(crate) const REFERENCE_COLUMNS: [(&str, &str); 3] = [
    ("ref_k0_jaky", "K0 (Jaky)"),
    ("ref_ka_rankine", "Ka (Rankine)"),
    ("ref_ka_coulomb", "Ka (Coulomb)"),
];

/// True for a K column (`k_height_`, `k_depth_`, `k_aggregate_`).
fn is_k(column: &str) -> bool {
    ["k_height_", "k_depth_", "k_aggregate_"]
        .iter()
        .any(|p| column.starts_with(p))
}

/// The `k_count_` columns behind the K column `y`: its wall's, or every
/// side wall's for a `_side` column (their contacts summed); none for
/// other columns.
fn contact_columns(t: &Table, y: &str) -> Option<Vec<usize>> {
    if !is_k(y) {
        return None;
    }
    if y.ends_with("_side") {
        let cols: Vec<usize> = (0..t.columns.len())
            .filter(|&k| t.columns[k].starts_with("k_count_"))
            .collect();
        return (!cols.is_empty()).then_some(cols);
    }
    let wall = y.rsplit_once('_').map(|(_, w)| w)?;
    t.column(&format!("k_count_{wall}")).map(|c| vec![c])
}

/// The mean of the finite values at each x, by increasing x.
fn means_by_x(values: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let mut xs: Vec<f64> = values.iter().map(|(x, _)| *x).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs.into_iter()
        .map(|x| {
            (
                x,
                Stats::of(values.iter().filter(|(vx, _)| *vx == x).map(|(_, v)| *v)).mean,
            )
        })
        .filter(|(_, m)| m.is_finite())
        .collect()
}

/// The x axis's label: the axis's name in words where it is a known
/// field, with the field's path.
pub(crate) fn axis_label(name: &str, path: &str) -> String {
    let words = match path {
        "material.friction" => Some("contact friction coefficient μ"),
        "fill[0].grain.aspect_ratio" => Some("aspect ratio a/b"),
        "thickness" => Some("thickness t (m)"),
        _ => None,
    };
    match words {
        Some(w) => format!("{w} ({path})"),
        None if name == path => name.to_string(),
        None => format!("{name} ({path})"),
    }
}

/// A chart's axis label for a K column of `sweep.csv`, naming the reading
/// (`None` for other columns: the column's name is the label).
pub fn describe(column: &str) -> Option<String> {
    if let Some(words) = describe_other(column) {
        return Some(words);
    }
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

/// A chart's label for the columns of `sweep.csv` other than K: words
/// with units (`None`: a K column or an unknown one).
fn describe_other(column: &str) -> Option<String> {
    let fixed = match column {
        "wall_time_s" => Some("wall-clock time of the run (s)"),
        "simulated_time_s" => Some("simulated time at the end (s)"),
        "steps" => Some("steps"),
        "particles" => Some("particles"),
        _ => None,
    };
    if let Some(f) = fixed {
        return Some(f.to_string());
    }
    if let Some(wall) = column.strip_prefix("k_count_") {
        return Some(format!("wall contacts with a K, wall {wall}"));
    }
    let rest = column.strip_prefix("front_")?;
    let (wall, what) = rest.split_once('_')?;
    Some(match what {
        "back_pressure_pa" => format!("back pressure p on the fill (Pa), front wall {wall}"),
        "mean_over_p" => format!("mean pressure / p, front wall {wall}"),
        "lower_over_p" | "middle_over_p" | "upper_over_p" => format!(
            "pressure / p in the {} third of H, front wall {wall}",
            what.trim_end_matches("_over_p")
        ),
        _ => return None,
    })
}

#[cfg(test)]
mod tests {
    use super::{Table, axis_label, contact_columns, describe};

    #[test]
    fn other_columns_and_axes_read_as_words_and_k_finds_its_contacts() {
        assert_eq!(
            describe("front_right_mean_over_p").as_deref(),
            Some("mean pressure / p, front wall right")
        );
        assert_eq!(
            describe("front_right_lower_over_p").as_deref(),
            Some("pressure / p in the lower third of H, front wall right")
        );
        assert_eq!(
            describe("wall_time_s").as_deref(),
            Some("wall-clock time of the run (s)")
        );
        assert_eq!(
            axis_label("friction", "material.friction"),
            "contact friction coefficient μ (material.friction)"
        );
        let t = Table {
            columns: ["status", "k_count_left", "k_aggregate_side", "k_count_right"]
                .map(String::from)
                .to_vec(),
            rows: Vec::new(),
        };
        assert_eq!(contact_columns(&t, "k_aggregate_side"), Some(vec![1, 3]));
        assert_eq!(contact_columns(&t, "k_depth_mean_right"), Some(vec![3]));
        assert_eq!(contact_columns(&t, "wall_time_s"), None);
    }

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
        // The other columns read as words too (the design charts' labels).
        assert_eq!(
            describe("k_count_left").as_deref(),
            Some("wall contacts with a K, wall left")
        );
        assert_eq!(
            describe("front_front_mean_over_p").as_deref(),
            Some("mean pressure / p, front wall front")
        );
        assert_eq!(describe("no_such_column"), None);
    }
}
