//! The sweep file: a base scenario, axes of values for its fields, how
//! they combine, seed replicates and the figures to draw (RON, read with
//! the scenario's extensions; reference in docs/sweeps.md).

use serde::Deserialize;

/// A sweep file.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// The sweep's name: the default results folder `results/NAME/` and
    /// the prefix of every variant's scenario name.
    pub name: String,
    /// What the sweep is for.
    #[serde(default)]
    pub description: String,
    /// The base scenario, relative to the sweep file's folder.
    pub base: String,
    /// The axes: fields of the scenario and their values.
    #[serde(default)]
    pub axes: Vec<Axis>,
    /// How the axes combine; default `Product`.
    #[serde(default)]
    pub combine: Combine,
    /// Every combination repeated once per seed (innermost).
    #[serde(default)]
    pub replicates: Option<Replicates>,
    /// Design charts drawn from `sweep.csv`.
    #[serde(default)]
    pub figures: Vec<FigureDef>,
}

/// One axis: a scenario field and the values it takes.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axis {
    /// The column name in `sweep.csv` and figures; default: the path.
    #[serde(default)]
    pub name: Option<String>,
    /// The field, e.g. `material.friction`, `fill[0].grain.aspect_ratio`
    /// ([`crate::field_path`]).
    pub path: String,
    /// The values, as written in a scenario (numbers, `"10 kPa"`,
    /// `{"Fixed": "90 deg"}` for an enum variant with its value).
    #[serde(default)]
    pub values: Vec<ron::Value>,
    /// Evenly spaced numbers instead of `values`.
    #[serde(default)]
    pub range: Option<Range>,
    /// A label per value for `sweep.csv` and figures (e.g. `["flat",
    /// "upright"]`); default: the value as written.
    #[serde(default)]
    pub labels: Vec<String>,
}

impl Axis {
    /// The axis's name: `name`, or its path.
    pub fn label(&self) -> &str {
        self.name.as_deref().unwrap_or(&self.path)
    }
}

/// `count` evenly spaced numbers from `from` to `to` (both included),
/// with a unit for a quantity field.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Range {
    /// First value.
    pub from: f64,
    /// Last value.
    pub to: f64,
    /// How many values (>= 2; 1 gives `from` alone).
    pub count: u32,
    /// A unit appended to each value (`"kPa"` gives `"10 kPa"`); none:
    /// plain numbers.
    #[serde(default)]
    pub unit: Option<String>,
}

/// How the axes combine into variants.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
pub enum Combine {
    /// Every combination of the axes' values, the first axis slowest.
    #[default]
    Product,
    /// Explicit rows, one value per axis in the axes' order (the axes
    /// then have no `values` or `range` of their own).
    Rows(Vec<Vec<ron::Value>>),
}

/// Seed replicates: every combination once per seed.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Replicates {
    /// The field the seed goes into; default `seed` (the scenario's seed,
    /// from which every packing's seed derives).
    #[serde(default = "default_seed_path")]
    pub path: String,
    /// The seeds.
    pub seeds: Vec<u64>,
}

fn default_seed_path() -> String {
    "seed".into()
}

/// A design chart: a result of `sweep.csv` against one axis, one line per
/// value of another, error bars from the replicates.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FigureDef {
    /// The result column of `sweep.csv`, e.g. `k_aggregate_side`.
    pub y: String,
    /// The axis on the horizontal (its values must be numbers or
    /// quantities).
    pub x: String,
    /// The axis whose values are the lines; none: one line.
    #[serde(default)]
    pub lines: Option<String>,
    /// Count the unsettled variants (ended on the time limit, or a K from
    /// fewer than 5 wall contacts) in the means; default false: they are
    /// drawn hollow and left out.
    #[serde(default)]
    pub include_unsettled: bool,
}
