//! The end-to-end case of `cargo xtask bench`: the `sabo` binary with no
//! arguments, as a user first runs it (`cargo run --release`): the paper's
//! Example 1, 179 circles from no contact to rest, with its whole results
//! folder (tables, figures, ParaView snapshots, checkpoint). The goal for
//! it is [`GOAL_S`] of wall time, the binary already built (issue 18; issue
//! 8's was 0.5 s).
//!
//! Each repetition runs the binary once in `target/bench/example1/` and
//! reads the wall time of the whole process and the stepping's own wall
//! time (`wall_time_s` of its `summary.json`); the report gives medians.

use std::path::Path;
use std::process::Command;

/// The goal for the end-to-end wall time (s), issue 18.
pub const GOAL_S: f64 = 0.3;
use std::time::Instant;

use serde::{Deserialize, Serialize};

/// The case's name, for `--only`.
pub const NAME: &str = "example1-end-to-end";
/// The results folder the binary writes, relative to its working folder.
const RESULTS: &str = "results/example1-179-circles";

/// One run of the binary.
#[derive(Clone, Copy, Debug, Serialize, Deserialize)]
pub struct Run {
    /// Wall time of the process, start to exit (s).
    pub wall_s: f64,
    /// Wall time of the stepping alone (s), from its summary.
    pub stepping_s: f64,
    /// Steps to rest.
    pub steps: u64,
}

/// The medians over the repetitions.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Report {
    /// Median wall time of the process (s).
    pub wall_s: f64,
    /// Fastest wall time of the process (s).
    pub wall_min_s: f64,
    /// Median wall time of the stepping (s).
    pub stepping_s: f64,
    /// Steps to rest.
    pub steps: u64,
    /// Every repetition.
    pub runs: Vec<Run>,
}

/// Runs `sabo` (the binary `bin`) once with no arguments in `dir`.
pub fn run_once(bin: &Path, dir: &Path) -> Result<Run, String> {
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let started = Instant::now();
    let out = Command::new(bin)
        .current_dir(dir)
        .output()
        .map_err(|e| format!("bench: cannot run {}: {e}", bin.display()))?;
    let wall_s = started.elapsed().as_secs_f64();
    if !out.status.success() {
        return Err(format!(
            "bench: `sabo` (Example 1) failed ({}):\n{}",
            out.status,
            String::from_utf8_lossy(&out.stderr)
        ));
    }
    let file = dir.join(RESULTS).join("summary.json");
    let text = std::fs::read_to_string(&file).map_err(|e| format!("{}: {e}", file.display()))?;
    let summary: serde_json::Value = serde_json::from_str(&text).map_err(|e| format!("{}: {e}", file.display()))?;
    let stepping_s = summary["wall_time_s"]
        .as_f64()
        .ok_or_else(|| format!("{}: no wall_time_s", file.display()))?;
    let steps = summary["steps"].as_u64().unwrap_or(0);
    Ok(Run {
        wall_s,
        stepping_s,
        steps,
    })
}

/// The medians of `runs` (at least one).
pub fn summarize(runs: Vec<Run>, median: impl Fn(Vec<f64>) -> f64) -> Report {
    Report {
        wall_s: median(runs.iter().map(|r| r.wall_s).collect()),
        wall_min_s: runs.iter().map(|r| r.wall_s).fold(f64::INFINITY, f64::min),
        stepping_s: median(runs.iter().map(|r| r.stepping_s).collect()),
        steps: runs.first().map_or(0, |r| r.steps),
        runs,
    }
}

/// The report's line for it, in markdown.
pub fn markdown(r: &Report) -> String {
    format!(
        "\n{NAME} (`sabo` with no arguments, binary built): wall {:.3} s median ({:.3} s fastest) over {} runs, \
         of which stepping {:.3} s ({} steps); goal {GOAL_S} s\n",
        r.wall_s,
        r.wall_min_s,
        r.runs.len(),
        r.stepping_s,
        r.steps
    )
}
