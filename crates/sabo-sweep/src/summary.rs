//! A variant's or member's `summary.json` as the sweep reads it: the run's
//! status, read back from its folder, and its warnings. Shared by the
//! aggregate ([`crate::aggregate`]), the ensemble ([`crate::ensemble`])
//! and their page ([`crate::page`]).

use std::path::Path;

use sabo_report::results_dir::SUMMARY;
use serde_json::Value;

/// The status of a variant with a bad value.
pub const INVALID: &str = "invalid";
/// The status of a variant without a summary.
pub const NOT_RUN: &str = "not_run";
/// The status of a finished run (as in `summary.json`).
pub const FINISHED: &str = "finished";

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
