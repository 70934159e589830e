//! The contact-kernel rows of `cargo xtask bench` (issue 18): the
//! ellipse-ellipse kernel on the hard mix of sabo-geom's criterion groups
//! `ellipse_hard_cold` and `ellipse_hard_warm`
//! (`crates/sabo-geom/benches/contact.rs`: X-crossings, near-aligned equal
//! ellipses, grazing pairs, aspect ratios up to 10; every pair checked to
//! overlap), as `cargo bench -p sabo-geom --bench contact -- ellipse_hard`
//! measures it.
//!
//! Criterion's screen output is not read: each benchmark's median is taken
//! from the `estimates.json` criterion writes under `CRITERION_HOME`
//! (`target/bench/criterion/`, emptied before the run, so no earlier run
//! is read): `median.point_estimate`, in ns per iteration, one iteration
//! being one query. That is the median over criterion's 30 samples of the
//! mean time per query over the cycled pairs, the benchmark loop's own 1-2
//! ns included (the `harness` benchmark of the same file measures it).

use std::path::Path;
use std::process::{Command, Stdio};

use serde::{Deserialize, Serialize};

/// The case's name, for `--only`.
pub const NAME: &str = "kernel-hard-mix";
/// Issue 18's goal for the cold hard mix (ns per pair).
pub const GOAL_COLD_NS: f64 = 150.0;
/// The benchmarks' parameters: the whole mix, then each kind alone, with
/// the name the report gives each.
const SETS: [(&str, &str); 5] = [
    ("mix", "hard mix"),
    ("crossing", "X-crossings"),
    ("aligned", "near-aligned equal ellipses"),
    ("grazing", "grazing pairs (depth 1e-9..1e-4 b)"),
    ("aspect", "aspect ratios 1..10"),
];

/// The kernel's cost on one set of pairs.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct KernelRow {
    /// The benchmark parameter: `mix`, `crossing`, `aligned`, `grazing` or
    /// `aspect`.
    pub set: String,
    /// Criterion's median, no warm start (ns per pair).
    pub cold_ns_per_pair: f64,
    /// Criterion's median, warm-started from one step earlier (ns per pair).
    pub warm_ns_per_pair: f64,
}

/// Runs the criterion groups from the workspace `root`, with their output
/// under `out_dir/criterion`; one row per set, the mix first.
pub fn run(root: &Path, out_dir: &Path) -> Result<Vec<KernelRow>, String> {
    let home = out_dir.join("criterion");
    if home.exists() {
        std::fs::remove_dir_all(&home).map_err(|e| format!("bench: {}: {e}", home.display()))?;
    }
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let args = [
        "bench",
        "--quiet",
        "-p",
        "sabo-geom",
        "--bench",
        "contact",
        "--",
        "ellipse_hard",
    ];
    eprintln!("bench: cargo {}", args.join(" "));
    // Criterion's report goes to stderr, so stdout keeps only the tables.
    let status = Command::new(cargo)
        .current_dir(root)
        .env("CRITERION_HOME", &home)
        .args(args)
        .stdout(Stdio::from(std::io::stderr()))
        .status()
        .map_err(|e| format!("bench: cannot run cargo bench: {e}"))?;
    if !status.success() {
        return Err(format!("bench: cargo bench -p sabo-geom failed ({status})"));
    }
    SETS.iter()
        .map(|(set, _)| {
            Ok(KernelRow {
                set: set.to_string(),
                cold_ns_per_pair: median_ns(&home, "ellipse_hard_cold", set)?,
                warm_ns_per_pair: median_ns(&home, "ellipse_hard_warm", set)?,
            })
        })
        .collect()
}

/// `median.point_estimate` of criterion's `GROUP/ID/new/estimates.json`.
fn median_ns(home: &Path, group: &str, id: &str) -> Result<f64, String> {
    let file = home.join(group).join(id).join("new").join("estimates.json");
    let text = std::fs::read_to_string(&file).map_err(|e| format!("bench: {}: {e}", file.display()))?;
    parse_median(&text).ok_or_else(|| format!("bench: {}: no median.point_estimate", file.display()))
}

/// The median of a criterion `estimates.json` (ns).
fn parse_median(text: &str) -> Option<f64> {
    let v: serde_json::Value = serde_json::from_str(text).ok()?;
    v.get("median")?.get("point_estimate")?.as_f64()
}

/// The report: the row "kernel, hard mix (cold)" and a table of every set.
pub fn markdown(rows: &[KernelRow]) -> String {
    let mut s = String::new();
    if let Some(mix) = rows.iter().find(|r| r.set == "mix") {
        s.push_str(&format!(
            "\nkernel, hard mix (cold): {:.1} ns/pair (goal <= {GOAL_COLD_NS:.0}); warm {:.1} ns/pair\n",
            mix.cold_ns_per_pair, mix.warm_ns_per_pair
        ));
    }
    s.push_str(
        "\n| kernel: ellipse_ellipse, default method (criterion median) | cold ns/pair | warm ns/pair |\n|---|---|---|\n",
    );
    for r in rows {
        let name = SETS
            .iter()
            .find(|(set, _)| *set == r.set)
            .map_or(r.set.as_str(), |s| s.1);
        s.push_str(&format!(
            "| {name} | {:.1} | {:.1} |\n",
            r.cold_ns_per_pair, r.warm_ns_per_pair
        ));
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Criterion's `estimates.json` as 0.8 writes it (abridged).
    const ESTIMATES: &str = r#"{"mean":{"confidence_interval":{"confidence_level":0.95,"lower_bound":265.0,"upper_bound":267.0},"point_estimate":266.0,"standard_error":0.5},
"median":{"confidence_interval":{"confidence_level":0.95,"lower_bound":268.1,"upper_bound":270.6},"point_estimate":268.45,"standard_error":0.96},
"median_abs_dev":{"confidence_interval":{"confidence_level":0.95,"lower_bound":0.1,"upper_bound":2.0},"point_estimate":1.0,"standard_error":0.3},
"slope":null,"std_dev":{"confidence_interval":{"confidence_level":0.95,"lower_bound":1.0,"upper_bound":3.0},"point_estimate":2.0,"standard_error":0.4}}"#;

    #[test]
    fn reads_criterion_median() {
        assert_eq!(parse_median(ESTIMATES), Some(268.45));
        assert_eq!(parse_median("{}"), None);
    }

    #[test]
    fn markdown_has_the_mix_row() {
        let rows = vec![KernelRow {
            set: "mix".into(),
            cold_ns_per_pair: 265.04,
            warm_ns_per_pair: 200.0,
        }];
        let md = markdown(&rows);
        assert!(md.contains("kernel, hard mix (cold): 265.0 ns/pair"), "{md}");
        assert!(md.contains("| hard mix | 265.0 | 200.0 |"), "{md}");
    }
}
