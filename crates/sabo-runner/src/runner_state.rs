//! The runner's own sections of a checkpoint: where the stage driver and
//! the output schedules stand ([`RunnerState`], JSON) and the wall history
//! so far. Written by the run loop ([`crate::driver`]), read back by `sabo
//! resume` ([`crate::resume`]).

use sabo_report::StageSummary;
use sabo_report::history::WallHistory;
use sabo_report::vtk::VtkSeries;
use serde::{Deserialize, Serialize};

use crate::stages::StageState;

/// The name of the runner's section in a checkpoint.
pub(crate) const RUNNER_SECTION: &str = "runner";
/// The name of the checkpoint section holding the wall history so far.
pub(crate) const HISTORY_SECTION: &str = "wall_history";

/// What the run loop carries besides the world: the runner's section of
/// every checkpoint (JSON; `f64` values round-trip exactly).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunnerState {
    /// The scenario file as the run was started with (for the summary).
    pub scenario_file: String,
    /// The stage in progress (index into the plan).
    pub stage: usize,
    /// Whether that stage has begun (its walls removed, loads on).
    pub stage_begun: bool,
    /// Its start, once begun.
    pub stage_state: Option<StageState>,
    /// The stages finished, for the summary.
    pub stage_summaries: Vec<StageSummary>,
    /// Largest overlap at any step so far (m).
    pub max_overlap_run_m: f64,
    /// The ParaView series so far.
    pub vtk: Option<VtkSeries>,
    /// The next simulated-time checkpoint's number.
    pub next_checkpoint: u64,
    /// Wall-clock seconds of stepping so far, all sessions.
    pub wall_time_s: f64,
    /// The next row of `wall_history.csv` is due at this many
    /// `output.history_interval`s.
    #[serde(default = "first_history_row")]
    pub history_next: u64,
    /// The rows of `wall_history.csv` so far: in the checkpoint's own
    /// `HISTORY_SECTION` (every `f64` as its bits), not in this JSON.
    #[serde(skip)]
    pub history: WallHistory,
}

/// The first row of the history is due after one interval.
fn first_history_row() -> u64 {
    1
}

impl RunnerState {
    /// The state of a run about to start.
    pub fn start(scenario_file: String, vtk: Option<VtkSeries>) -> Self {
        Self {
            scenario_file,
            stage: 0,
            stage_begun: false,
            stage_state: None,
            stage_summaries: Vec::new(),
            max_overlap_run_m: 0.0,
            vtk,
            next_checkpoint: 1,
            wall_time_s: 0.0,
            history_next: first_history_row(),
            history: WallHistory::default(),
        }
    }

    /// The section's bytes.
    pub fn to_bytes(&self) -> Vec<u8> {
        // A struct of numbers, strings and lists: serialization cannot fail.
        serde_json::to_vec(self).unwrap_or_default()
    }

    /// Reads the section back.
    pub fn from_bytes(bytes: &[u8]) -> Result<Self, String> {
        serde_json::from_slice(bytes).map_err(|e| format!("the `{RUNNER_SECTION}` section does not read: {e}"))
    }
}
