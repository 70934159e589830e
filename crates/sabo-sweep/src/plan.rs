//! A sweep file expanded into its variants: the combinations of the axes'
//! values (product or rows), each once per replicate seed, each with its
//! scenario text or the reason it is bad.
//!
//! A variant's scenario is the base scenario as parsed (serde defaults
//! applied, nothing resolved, so defaults that depend on a changed field
//! follow it), as a field tree ([`crate::field_path`]) with the axis
//! values set, read back into the schema and written as RON; then loaded
//! by the normal loader, which checks it as it checks any scenario file.

use std::path::{Path, PathBuf};

use sabo_scenario::{LoadOptions, Scenario};
use serde_json::Value;

use crate::field_path;
use crate::schema::{Combine, SweepFile};

/// One variant of a sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Variant {
    /// Its place in the sweep, from 0.
    pub index: usize,
    /// Its folder's name in the sweep's results folder (`v001`, ...).
    pub folder: String,
    /// The axis values, in the axes' order.
    pub settings: Vec<Setting>,
    /// The replicate seed, with replicates.
    pub seed: Option<u64>,
    /// The scenario file's text, unless the values could not be set.
    pub scenario: Option<String>,
    /// Why the variant cannot run (a bad value), if it cannot.
    pub error: Option<String>,
}

/// One axis's value in a variant.
#[derive(Clone, Debug, PartialEq)]
pub struct Setting {
    /// The axis's name.
    pub axis: String,
    /// The value's label (`labels`, or the value as written).
    pub label: String,
    /// The value as a number (a quantity's number in the unit written),
    /// if it is one.
    pub number: Option<f64>,
}

impl Variant {
    /// `aspect = 2, orientation = flat, seed = 3`.
    pub fn describe(&self) -> String {
        let mut parts: Vec<String> = self
            .settings
            .iter()
            .map(|s| format!("{} = {}", s.axis, s.label))
            .collect();
        if let Some(seed) = self.seed {
            parts.push(format!("seed = {seed}"));
        }
        parts.join(", ")
    }
}

/// What a planned set of runs is: a sweep over axes, or an ensemble of
/// one scenario over seeds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Kind {
    /// A sweep file's variants: `vNNN/` folders, `sweep.csv`.
    #[default]
    Sweep,
    /// One scenario over seeds (`sabo run --seeds N`): `seed-<s>/`
    /// folders, `ensemble.json`, `ensemble.csv` ([`crate::ensemble`]).
    Ensemble,
}

/// A planned sweep.
#[derive(Clone, Debug, PartialEq)]
pub struct Sweep {
    /// The sweep file (the scenario file of an ensemble), as named.
    pub file: PathBuf,
    /// Its content (an ensemble's: the seeds as replicates, no axes).
    pub def: SweepFile,
    /// The variants, in order.
    pub variants: Vec<Variant>,
    /// A sweep or an ensemble.
    pub kind: Kind,
}

impl Sweep {
    /// The axes' names, in order.
    pub(crate) fn axis_names(&self) -> Vec<String> {
        self.def.axes.iter().map(|a| a.label().to_string()).collect()
    }
}

/// A number in its shortest round-trip form.
fn number_text(v: f64) -> String {
    format!("{v}")
}

/// The label of a value as written: a string's text, a number's digits,
/// anything else its RON form.
fn value_label(v: &ron::Value) -> String {
    match v {
        ron::Value::String(s) => s.clone(),
        ron::Value::Number(n) => number_text(n.into_f64()),
        other => ron::to_string(other).unwrap_or_else(|_| "?".into()),
    }
}

/// The number a value stands for: a number, or the leading number of a
/// quantity (`"10 kPa"` gives 10).
fn value_number(v: &ron::Value) -> Option<f64> {
    match v {
        ron::Value::Number(n) => Some(n.into_f64()),
        ron::Value::String(s) => s.split_whitespace().next()?.parse().ok(),
        _ => None,
    }
}

/// Reads and parses a sweep file; errors name the file, line, column and
/// field. A file that is not UTF-8 text is named as such, with the place.
pub fn read(path: &Path) -> Result<SweepFile, String> {
    let file = path.display().to_string();
    let src = sabo_scenario::read_text(path, "sweep file").map_err(|e| e.to_string())?;
    parse_str(&src, &file)
}

/// Whether the RON text `src` is a sweep file rather than a scenario: its
/// top level names a `base` scenario (no scenario has that field).
pub fn is_sweep_text(src: &str) -> bool {
    sabo_scenario::SpanIndex::new(src).exact("base").is_some()
}

/// Parses the text of a sweep file named `file`.
pub fn parse_str(src: &str, file: &str) -> Result<SweepFile, String> {
    let options = ron::Options::default().with_default_extension(sabo_scenario::ron_extensions());
    let at = |p: ron::error::Position| format!("{file}:{}:{}", p.line, p.col);
    let mut de = ron::Deserializer::from_str_with_options(src, &options)
        .map_err(|e| format!("{}: {}", at(e.span.start), e.code))?;
    let def: SweepFile = serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let path = e.path().to_string();
        let inner = e.into_inner();
        let spanned = de.span_error(inner.clone());
        format!(
            "{}: {path}: {inner}; allowed: see docs/sweeps.md for the sweep file",
            at(spanned.span.start)
        )
    })?;
    de.end().map_err(|e| {
        let spanned = de.span_error(e);
        format!("{}: {}", at(spanned.span.start), spanned.code)
    })?;
    check(&def).map_err(|(path, e)| format!("{}: {e}", place(file, src, &path)))?;
    Ok(def)
}

/// `FILE:LINE:COL` of the field `path` in the sweep file's text `src`
/// (of its nearest enclosing field the file names), or `FILE`.
pub fn place(file: &str, src: &str, path: &str) -> String {
    match sabo_scenario::SpanIndex::new(src).locate(path) {
        Some(p) => format!("{file}:{}:{}", p.line, p.col),
        None => file.to_string(),
    }
}

/// The checks of a sweep file that need no scenario; an error is the
/// field's path (for its place) and the message.
fn check(def: &SweepFile) -> Result<(), (String, String)> {
    let name_ok = !def.name.is_empty()
        && def
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if !name_ok {
        return Err((
            "name".into(),
            format!(
                "name: `{}` is not a sweep name; allowed: letters, digits, `-`, `_`, `.`",
                def.name
            ),
        ));
    }
    let rows = match &def.combine {
        Combine::Product => None,
        Combine::Rows(rows) => Some(rows),
    };
    for (k, a) in def.axes.iter().enumerate() {
        let field = format!("axes[{k}]");
        let at = format!("axes[{k}] (`{}`)", a.label());
        let fail = |sub: &str, m: String| Err((format!("{field}{sub}"), format!("{at}: {m}")));
        if let Err(e) = field_path::parse(&a.path) {
            return fail(".path", e);
        }
        if def.axes[..k].iter().any(|b| b.label() == a.label()) {
            return fail("", "a second axis of this name; allowed: one axis per name".into());
        }
        let given = usize::from(!a.values.is_empty()) + usize::from(a.range.is_some());
        match (rows, given) {
            (None, 1) => {}
            (None, _) => {
                return fail(
                    "",
                    "give either `values: [..]` or `range: (from: .., to: .., count: ..)`".into(),
                );
            }
            (Some(_), 0) => {}
            (Some(_), _) => {
                return fail(
                    "",
                    "with `combine: Rows(..)` the rows hold the values; allowed: no `values` or `range` on the axis"
                        .into(),
                );
            }
        }
        if let Some(r) = &a.range
            && (r.count == 0 || !r.from.is_finite() || !r.to.is_finite())
        {
            return fail(".range", "range: allowed: finite `from` and `to`, `count` >= 1".into());
        }
        let n = axis_values(a).len();
        if !a.labels.is_empty() && rows.is_none() && a.labels.len() != n {
            return fail(
                ".labels",
                format!(
                    "{} label(s) for {n} value(s); allowed: one label per value, or none",
                    a.labels.len()
                ),
            );
        }
    }
    if let Some(rows) = rows {
        for (k, r) in rows.iter().enumerate() {
            if r.len() != def.axes.len() {
                return Err((
                    "combine".into(),
                    format!(
                        "combine: row {k} has {} value(s); allowed: one per axis ({})",
                        r.len(),
                        def.axes.len()
                    ),
                ));
            }
        }
    }
    if let Some(r) = &def.replicates {
        field_path::parse(&r.path).map_err(|e| ("replicates.path".to_string(), format!("replicates: {e}")))?;
        if r.seeds.is_empty() {
            return Err((
                "replicates.seeds".into(),
                "replicates: no seeds; allowed: a list of one or more seeds".into(),
            ));
        }
    }
    let names: Vec<&str> = def.axes.iter().map(|a| a.label()).collect();
    for (k, f) in def.figures.iter().enumerate() {
        for (field, axis) in std::iter::once(("x", &f.x)).chain(f.lines.iter().map(|l| ("lines", l))) {
            if !names.contains(&axis.as_str()) {
                return Err((
                    format!("figures[{k}].{field}"),
                    format!("figures[{k}]: no axis `{axis}`; allowed: one of {}", names.join(", ")),
                ));
            }
        }
    }
    Ok(())
}

/// Checks the planned sweep's figures against the columns its variants'
/// results can have ([`crate::table::possible_columns`], from the
/// variants' walls), so that a bad `figures[k].y` is refused before any
/// variant runs, not after all of them. An error names the file, line and
/// column.
pub fn check_figures(sweep: &Sweep) -> Result<(), String> {
    if sweep.def.figures.is_empty() {
        return Ok(());
    }
    let mut walls: Vec<String> = Vec::new();
    for v in &sweep.variants {
        let Some(text) = &v.scenario else { continue };
        if let Ok((s, _)) = sabo_scenario::parse_str(text, &v.folder) {
            for w in sabo_scenario::build::walls(&s) {
                if !walls.contains(&w.name) {
                    walls.push(w.name);
                }
            }
        }
    }
    let columns = crate::table::possible_columns(&sweep.def, &walls);
    let file = sweep.file.display().to_string();
    let src = std::fs::read_to_string(&sweep.file).unwrap_or_default();
    for (k, f) in sweep.def.figures.iter().enumerate() {
        if !columns.contains(&f.y) {
            let near = columns
                .iter()
                .map(String::as_str)
                .filter(|c| c.starts_with(f.y.split('_').next().unwrap_or("")))
                .collect::<Vec<_>>();
            let shown = if near.is_empty() || near.len() == columns.len() {
                columns.join(", ")
            } else {
                near.join(", ")
            };
            return Err(format!(
                "{}: figures[{k}].y: no result `{}` in {}; allowed: a column of it, e.g. {shown} (docs/sweeps.md)",
                place(&file, &src, &format!("figures[{k}].y")),
                f.y,
                crate::SWEEP_CSV
            ));
        }
    }
    Ok(())
}

/// Significant digits a range's values keep: enough for any step a
/// design chart needs, few enough to drop the rounding error of
/// `from + (to - from) i / (count - 1)` (0.3 + 0.6 * 2/3 is 0.7, not
/// 0.7000000000000001).
const RANGE_DIGITS: usize = 12;

/// `v` rounded to [`RANGE_DIGITS`] significant digits.
fn round_decimal(v: f64) -> f64 {
    format!("{v:.prec$e}", prec = RANGE_DIGITS - 1).parse().unwrap_or(v)
}

/// An axis's values: its list, or its range's numbers.
fn axis_values(a: &crate::schema::Axis) -> Vec<ron::Value> {
    match &a.range {
        None => a.values.clone(),
        Some(r) => (0..r.count)
            .map(|i| {
                let v = if r.count == 1 {
                    r.from
                } else {
                    round_decimal(r.from + (r.to - r.from) * f64::from(i) / f64::from(r.count - 1))
                };
                match &r.unit {
                    Some(u) => ron::Value::String(format!("{} {u}", number_text(v))),
                    None => ron::Value::Number(ron::Number::F64(v.into())),
                }
            })
            .collect(),
    }
}

/// The combinations: for each, the value of each axis and its label.
fn combinations(def: &SweepFile) -> Vec<Vec<(ron::Value, String)>> {
    match &def.combine {
        Combine::Rows(rows) => rows
            .iter()
            .map(|r| r.iter().map(|v| (v.clone(), value_label(v))).collect::<Vec<_>>())
            .collect(),
        Combine::Product => {
            let mut out: Vec<Vec<(ron::Value, String)>> = vec![Vec::new()];
            for a in &def.axes {
                let values = axis_values(a);
                let labelled: Vec<_> = values
                    .iter()
                    .enumerate()
                    .map(|(i, v)| (v.clone(), a.labels.get(i).cloned().unwrap_or_else(|| value_label(v))))
                    .collect();
                out = out
                    .into_iter()
                    .flat_map(|prefix| {
                        labelled.iter().map(move |lv| {
                            let mut c = prefix.clone();
                            c.push(lv.clone());
                            c
                        })
                    })
                    .collect();
            }
            out
        }
    }
}

/// Plans the sweep in the file `path`, whose variants' folders go under
/// `out` (named in the variants' messages), checked with `options`.
pub fn plan_file(path: &Path, out: &Path, options: &LoadOptions) -> Result<Sweep, String> {
    plan(path, read(path)?, out, options)
}

/// Plans the sweep `def` read from `path` (see [`plan_file`]).
pub fn plan(path: &Path, def: SweepFile, out: &Path, options: &LoadOptions) -> Result<Sweep, String> {
    let base_path = path.parent().unwrap_or(Path::new(".")).join(&def.base);
    let base_name = base_path.display().to_string();
    let src = sabo_scenario::read_text(&base_path, "base scenario").map_err(|e| {
        let here = place(
            &path.display().to_string(),
            &std::fs::read_to_string(path).unwrap_or_default(),
            "base",
        );
        match e.kind {
            sabo_scenario::ErrorKind::Io => format!(
                "{here}: base: {} ({base_name}); allowed: a scenario file, relative to the sweep file's folder",
                e.diagnostics.first().map_or("", |d| d.message.as_str())
            ),
            sabo_scenario::ErrorKind::Invalid => e.to_string(),
        }
    })?;
    let (base, _) = sabo_scenario::parse_str(&src, &base_name).map_err(|e| e.to_string())?;
    let tree = serde_json::to_value(&base).map_err(|e| format!("{base_name}: cannot take the scenario apart: {e}"))?;
    let combos = combinations(&def);
    let seeds: Vec<Option<u64>> = match &def.replicates {
        Some(r) => r.seeds.iter().copied().map(Some).collect(),
        None => vec![None],
    };
    let total = combos.len() * seeds.len();
    let width = total.to_string().len().max(3);
    let mut variants = Vec::with_capacity(total);
    for combo in &combos {
        for &seed in &seeds {
            let index = variants.len();
            let folder = format!("v{index:0width$}");
            let settings = def
                .axes
                .iter()
                .zip(combo)
                .map(|(a, (v, label))| Setting {
                    axis: a.label().to_string(),
                    label: label.clone(),
                    number: value_number(v),
                })
                .collect();
            let mut variant = Variant {
                index,
                folder,
                settings,
                seed,
                scenario: None,
                error: None,
            };
            let text = variant_scenario(&def, &tree, combo, seed, &variant);
            check_variant(&mut variant, text, path, out, options);
            variants.push(variant);
        }
    }
    Ok(Sweep {
        file: path.to_path_buf(),
        def,
        variants,
        kind: Kind::Sweep,
    })
}

/// Gives `variant` its scenario `text`, checked by the normal loader as
/// the file `out/<folder>/scenario.ron` with `options`, or the error that
/// made it (named after `path`, the sweep or ensemble's file).
pub(crate) fn check_variant(
    variant: &mut Variant,
    text: Result<String, String>,
    path: &Path,
    out: &Path,
    options: &LoadOptions,
) {
    let file = out.join(&variant.folder).join(crate::VARIANT_SCENARIO);
    match text {
        Ok(text) => {
            let loaded = sabo_scenario::load_str_with(&text, &file.display().to_string(), options);
            if let Err(e) = loaded {
                variant.error = Some(format!("variant {} ({}): {e}", variant.folder, variant.describe()));
            }
            variant.scenario = Some(text);
        }
        Err(e) => {
            variant.error = Some(format!(
                "{}: variant {} ({}): {e}",
                path.display(),
                variant.folder,
                variant.describe()
            ))
        }
    }
}

/// The scenario text of one variant: `tree` with the values set.
fn variant_scenario(
    def: &SweepFile,
    tree: &Value,
    combo: &[(ron::Value, String)],
    seed: Option<u64>,
    variant: &Variant,
) -> Result<String, String> {
    let mut t = tree.clone();
    field_path::set(
        &mut t,
        "name",
        Value::String(format!("{}-{}", def.name, variant.folder)),
    )?;
    for (a, (v, _)) in def.axes.iter().zip(combo) {
        let json = serde_json::to_value(v).map_err(|e| format!("`{}`: the value {v:?} cannot be set: {e}", a.path))?;
        field_path::set(&mut t, &a.path, json)?;
    }
    if let (Some(r), Some(seed)) = (&def.replicates, seed) {
        field_path::set(&mut t, &r.path, Value::from(seed))?;
    }
    let header = format!(
        "// Variant {} of the sweep `{}`: {}.\n// The base scenario {} with these values, written by sabo {}.\n",
        variant.folder,
        def.name,
        variant.describe(),
        def.base,
        env!("CARGO_PKG_VERSION")
    );
    scenario_text(&t, &header)
}

/// The scenario file text of the field tree `t` under `header`; an error
/// names the field whose value does not fit the schema.
pub(crate) fn scenario_text(t: &Value, header: &str) -> Result<String, String> {
    let scenario: Scenario = serde_path_to_error::deserialize(t).map_err(|e| {
        let path = e.path().to_string();
        let last = path.rsplit(['.', ']']).next().unwrap_or("").to_string();
        let message = e.into_inner().to_string();
        let help = if message.contains("allowed") {
            String::new()
        } else {
            let h = sabo_scenario::help::field_help(&last).unwrap_or("see docs/scenario.md for the field's type");
            format!("; allowed: {h}")
        };
        format!("{path}: {message}{help}")
    })?;
    Ok(sabo_scenario::to_ron_text(&scenario, header))
}
