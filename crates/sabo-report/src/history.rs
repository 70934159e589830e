//! The run's time history: `wall_history.csv` (every wall's load, the
//! kinetic energy, the unbalanced force and the rest criterion's
//! thresholds at an interval of simulated time), the `convergence` block
//! of the summary (how far from rest the run ended) and the data of the
//! convergence figure ([`crate::figures::convergence`]).
//!
//! The runner samples a row every `output.history_interval` of simulated
//! time and always at the end of each stage; the row at the end is then
//! given the report's own wall totals ([`WallHistory::set_last_walls`]),
//! so the file's last row equals `summary.json`'s `walls[]` exactly. In
//! between, a row's wall forces are the core's `WallLoad` sums, its normal
//! and tangential forces their components along the wall's outward normal
//! and direction (the same quantities, summed in another order, so they
//! may differ from the report's in the last digits).
//!
//! The history lives in the runner's memory during the run and in each
//! checkpoint ([`WallHistory::to_bytes`], every `f64` as its bits), so a
//! resumed run's history is the uninterrupted run's, row for row.

use serde::Serialize;

use crate::ReportError;
use crate::analysis::WallResult;
use crate::csv::{Table, Writer, num};

/// The file name of the history table (named in [`crate::results_dir`]).
pub use crate::results_dir::WALL_HISTORY;

/// One wall's load in one row.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WallSample {
    /// x force of the fill on the wall (N).
    pub fx_n: f64,
    /// y force (N).
    pub fy_n: f64,
    /// Component along the wall's outward normal, `P_h` summed (N).
    pub normal_n: f64,
    /// Component along the wall's direction start to end (N).
    pub tangential_n: f64,
    /// Particles touching it.
    pub contacts: u32,
}

/// One row of the history: the state after step `step`.
#[derive(Clone, Debug, PartialEq)]
pub struct HistoryRow {
    /// The stage, from 1 (1 for a run without stages).
    pub stage: u32,
    /// Steps taken.
    pub step: u64,
    /// Simulated time (s).
    pub time_s: f64,
    /// Each wall's load, in the walls' order.
    pub walls: Vec<WallSample>,
    /// Translational and rotational kinetic energy (J).
    pub kinetic_energy_j: f64,
    /// The rest criterion's energy threshold `energy_ratio sum m g d` (J);
    /// NaN where the stage has no rest criterion.
    pub rest_energy_threshold_j: f64,
    /// Unbalanced force `sum |F_i|` (N).
    pub unbalanced_force_n: f64,
    /// Weight `sum m g` (N).
    pub weight_n: f64,
    /// The rest criterion's force threshold `force_ratio W` (N); NaN
    /// without a rest criterion.
    pub rest_force_threshold_n: f64,
}

impl HistoryRow {
    /// Kinetic energy over its rest threshold (NaN without a criterion).
    pub(crate) fn energy_over_threshold(&self) -> f64 {
        self.kinetic_energy_j / self.rest_energy_threshold_j
    }

    /// Unbalanced force over its rest threshold (NaN without a criterion).
    pub(crate) fn force_over_threshold(&self) -> f64 {
        self.unbalanced_force_n / self.rest_force_threshold_n
    }
}

/// The history of a run: the walls' names and the rows in time order.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct WallHistory {
    /// The walls, in their order (column names `<wall>_fx_n`, ...).
    pub walls: Vec<String>,
    /// The rows, oldest first.
    pub rows: Vec<HistoryRow>,
}

/// Columns of a row besides the walls': the leading and the trailing.
const LEAD: [&str; 3] = ["stage", "step", "time_s"];
const TRAIL: [&str; 7] = [
    "kinetic_energy_j",
    "rest_energy_threshold_j",
    "kinetic_energy_over_threshold",
    "unbalanced_force_n",
    "unbalanced_force_over_weight",
    "rest_force_threshold_n",
    "unbalanced_force_over_threshold",
];
/// Each wall's columns, after `<wall>_`.
const WALL_COLUMNS: [&str; 5] = ["fx_n", "fy_n", "normal_n", "tangential_n", "contacts"];

impl WallHistory {
    /// An empty history of the walls `walls`.
    pub fn new(walls: Vec<String>) -> Self {
        Self {
            walls,
            rows: Vec::new(),
        }
    }

    /// The rows of stage `stage` alone (a stage folder's history).
    pub fn stage(&self, stage: u32) -> Self {
        Self {
            walls: self.walls.clone(),
            rows: self.rows.iter().filter(|r| r.stage == stage).cloned().collect(),
        }
    }

    /// Gives the last row the report's wall totals `walls` (the final
    /// state's, from the contact table), so it equals the summary's.
    pub fn set_last_walls(&mut self, walls: &[WallResult]) {
        if let Some(last) = self.rows.last_mut() {
            last.walls = walls
                .iter()
                .map(|w| WallSample {
                    fx_n: w.force.x,
                    fy_n: w.force.y,
                    normal_n: w.normal_force_n,
                    tangential_n: w.tangential_force_n,
                    contacts: w.contacts as u32,
                })
                .collect();
        }
    }

    /// The header row's column names.
    fn header(&self) -> Vec<String> {
        let mut h: Vec<String> = LEAD.iter().map(|s| s.to_string()).collect();
        for w in &self.walls {
            h.extend(WALL_COLUMNS.iter().map(|c| format!("{w}_{c}")));
        }
        h.extend(TRAIL.iter().map(|s| s.to_string()));
        h
    }

    /// The table's text (docs/outputs.md).
    pub fn to_csv(&self) -> String {
        let header = self.header();
        let refs: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut w = Writer::new(&refs);
        for r in &self.rows {
            let mut cells = vec![r.stage.to_string(), r.step.to_string(), num(r.time_s)];
            for k in 0..self.walls.len() {
                let s = r.walls.get(k).copied().unwrap_or_default();
                cells.extend([
                    num(s.fx_n),
                    num(s.fy_n),
                    num(s.normal_n),
                    num(s.tangential_n),
                    s.contacts.to_string(),
                ]);
            }
            cells.extend([
                num(r.kinetic_energy_j),
                num(r.rest_energy_threshold_j),
                num(r.energy_over_threshold()),
                num(r.unbalanced_force_n),
                num(r.unbalanced_force_n / r.weight_n),
                num(r.rest_force_threshold_n),
                num(r.force_over_threshold()),
            ]);
            w.row(&cells);
        }
        w.finish()
    }

    /// Reads the table back (`file` names it in errors); the walls are
    /// those of `walls`, which must each have their columns.
    pub fn parse(src: &str, file: &str, walls: &[String]) -> Result<Self, ReportError> {
        let t = Table::parse(src, file)?;
        let mut rows = Vec::with_capacity(t.len());
        for i in 0..t.len() {
            let whole = |name: &str| -> Result<u64, ReportError> {
                let s = t.str(i, name)?;
                s.parse().map_err(|_| {
                    ReportError::Format(format!("{file}:{}: `{name}` = `{s}` is not a whole number", i + 2))
                })
            };
            let mut ws = Vec::with_capacity(walls.len());
            for w in walls {
                ws.push(WallSample {
                    fx_n: t.f64(i, &format!("{w}_fx_n"))?,
                    fy_n: t.f64(i, &format!("{w}_fy_n"))?,
                    normal_n: t.f64(i, &format!("{w}_normal_n"))?,
                    tangential_n: t.f64(i, &format!("{w}_tangential_n"))?,
                    contacts: t.u32(i, &format!("{w}_contacts"))?,
                });
            }
            rows.push(HistoryRow {
                stage: whole("stage")? as u32,
                step: whole("step")?,
                time_s: t.f64(i, "time_s")?,
                walls: ws,
                kinetic_energy_j: t.f64(i, "kinetic_energy_j")?,
                rest_energy_threshold_j: t.f64(i, "rest_energy_threshold_j")?,
                unbalanced_force_n: t.f64(i, "unbalanced_force_n")?,
                // The weight from the force and its ratio: exact enough
                // for the ratios recomputed from it (only they use it).
                weight_n: t.f64(i, "unbalanced_force_n")? / t.f64(i, "unbalanced_force_over_weight")?,
                rest_force_threshold_n: t.f64(i, "rest_force_threshold_n")?,
            });
        }
        Ok(Self {
            walls: walls.to_vec(),
            rows,
        })
    }

    /// The history as bytes for a checkpoint: the row and wall counts,
    /// then each row's numbers as their bits (little-endian), exact.
    pub fn to_bytes(&self) -> Vec<u8> {
        let n = self.walls.len();
        let mut out = Vec::with_capacity(16 + self.rows.len() * (8 * (10 + 5 * n)));
        out.extend((self.rows.len() as u64).to_le_bytes());
        out.extend((n as u64).to_le_bytes());
        for r in &self.rows {
            out.extend(u64::from(r.stage).to_le_bytes());
            out.extend(r.step.to_le_bytes());
            let mut f = |v: f64| out.extend(v.to_bits().to_le_bytes());
            f(r.time_s);
            for k in 0..n {
                let s = r.walls.get(k).copied().unwrap_or_default();
                f(s.fx_n);
                f(s.fy_n);
                f(s.normal_n);
                f(s.tangential_n);
                f(f64::from(s.contacts));
            }
            f(r.kinetic_energy_j);
            f(r.rest_energy_threshold_j);
            f(r.unbalanced_force_n);
            f(r.weight_n);
            f(r.rest_force_threshold_n);
        }
        out
    }

    /// Reads [`WallHistory::to_bytes`] back, for the walls `walls`.
    pub fn from_bytes(bytes: &[u8], walls: Vec<String>) -> Result<Self, String> {
        let mut words = bytes
            .chunks_exact(8)
            .map(|c| u64::from_le_bytes(c.try_into().unwrap_or_default()));
        let bad = || "the wall history section is truncated or of other walls".to_string();
        let rows = words.next().ok_or_else(bad)? as usize;
        let n = words.next().ok_or_else(bad)? as usize;
        if n != walls.len() || bytes.len() != 16 + rows * 8 * (8 + 5 * n) {
            return Err(bad());
        }
        let mut f = || f64::from_bits(words.next().unwrap_or(0));
        let mut out = Vec::with_capacity(rows);
        for _ in 0..rows {
            let stage = f().to_bits() as u32;
            let step = f().to_bits();
            let time_s = f();
            let ws = (0..n)
                .map(|_| WallSample {
                    fx_n: f(),
                    fy_n: f(),
                    normal_n: f(),
                    tangential_n: f(),
                    contacts: f() as u32,
                })
                .collect();
            out.push(HistoryRow {
                stage,
                step,
                time_s,
                walls: ws,
                kinetic_energy_j: f(),
                rest_energy_threshold_j: f(),
                unbalanced_force_n: f(),
                weight_n: f(),
                rest_force_threshold_n: f(),
            });
        }
        Ok(Self { walls, rows: out })
    }

    /// How far from rest the history ends ([`Convergence`]); `None`
    /// without rows.
    pub fn convergence(&self) -> Option<Convergence> {
        let last = self.rows.last()?;
        let rows: Vec<&HistoryRow> = self.rows.iter().filter(|r| r.stage == last.stage).collect();
        let first = rows.first().map_or(last.time_s, |r| r.time_s);
        // The window: the last tenth of the stage's sampled time; its
        // start is the last row at or before `t_end - span / 10`.
        let from = last.time_s - WINDOW * (last.time_s - first);
        let start = rows.iter().rev().find(|r| r.time_s <= from).copied().unwrap_or(rows[0]);
        let walls = self
            .walls
            .iter()
            .enumerate()
            .map(|(k, name)| {
                // `+ 0.0` turns a -0.0 (a wall without contacts) into 0.0,
                // as the history's CSV writes it: `sabo report DIR`, which
                // reads the history back, gives the same summary bytes.
                let end = last.walls.get(k).map_or(0.0, |s| s.normal_n) + 0.0;
                let before = start.walls.get(k).map_or(0.0, |s| s.normal_n) + 0.0;
                WallDrift {
                    wall: name.clone(),
                    normal_force_n: end,
                    normal_force_window_start_n: before,
                    relative_change: relative_change(before, end),
                }
            })
            .collect();
        Some(Convergence {
            rows: self.rows.len(),
            kinetic_energy_over_rest_threshold: last.energy_over_threshold(),
            unbalanced_force_over_rest_threshold: last.force_over_threshold(),
            unbalanced_force_over_weight: last.unbalanced_force_n / last.weight_n,
            window_start_s: start.time_s,
            window_end_s: last.time_s,
            walls,
        })
    }
}

/// The part of the stage's sampled time the drift of the wall forces is
/// measured over: its last tenth.
const WINDOW: f64 = 0.1;

/// `(end - before) / |end|`: 0 when both are zero, NaN (undefined) when
/// only the end is.
fn relative_change(before: f64, end: f64) -> f64 {
    if end == before {
        0.0
    } else if end == 0.0 {
        f64::NAN
    } else {
        (end - before) / end.abs()
    }
}

/// How far from rest the run (its last stage) ended: `summary.json`'s
/// `convergence`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Convergence {
    /// Rows in `wall_history.csv`.
    pub rows: usize,
    /// Final kinetic energy over the rest criterion's energy threshold (1:
    /// on it; null without a rest criterion).
    pub kinetic_energy_over_rest_threshold: f64,
    /// Final unbalanced force over the criterion's force threshold.
    pub unbalanced_force_over_rest_threshold: f64,
    /// Final unbalanced force over the weight.
    pub unbalanced_force_over_weight: f64,
    /// Start of the drift window (s): the last row at or before the last
    /// tenth of the stage's sampled time.
    pub window_start_s: f64,
    /// Its end, the end of the run (s).
    pub window_end_s: f64,
    /// Each wall's normal force at both ends of the window.
    pub walls: Vec<WallDrift>,
}

/// A wall's normal force over the drift window.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WallDrift {
    /// The wall.
    pub wall: String,
    /// At the end (N): the summary's `normal_force_n`.
    pub normal_force_n: f64,
    /// At the window's start (N).
    pub normal_force_window_start_n: f64,
    /// `(end - start) / |end|` (null when only the end is zero).
    pub relative_change: f64,
}

/// Samples due every `interval` of simulated time: the `k`-th at `k
/// interval`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HistoryClock {
    /// The interval (s).
    pub interval: f64,
    /// The next sample is due at `next * interval`.
    pub next: u64,
}

impl HistoryClock {
    /// True when a row is due at simulated time `t`; marks it taken.
    pub fn due(&mut self, t: f64) -> bool {
        // A relative tolerance: `k dt` may land a rounding below `next i`.
        if t >= (self.next as f64 - 1e-9) * self.interval {
            self.next = (t / self.interval + 1e-9).floor() as u64 + 1;
            true
        } else {
            false
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(stage: u32, step: u64, t: f64, normal: f64) -> HistoryRow {
        HistoryRow {
            stage,
            step,
            time_s: t,
            walls: vec![WallSample {
                fx_n: 0.1 + 0.2,
                fy_n: -1.0 / 3.0,
                normal_n: normal,
                tangential_n: -0.0,
                contacts: 7,
            }],
            kinetic_energy_j: 1e-7,
            rest_energy_threshold_j: 3e-7,
            unbalanced_force_n: 0.25,
            weight_n: 1000.0,
            rest_force_threshold_n: f64::NAN,
        }
    }

    #[test]
    fn bytes_round_trip_bit_for_bit_and_csv_reads_back() {
        let mut h = WallHistory::new(vec!["left".into()]);
        for k in 0..20 {
            h.rows
                .push(row(1 + k / 10, k as u64 * 100, k as f64 * 0.01, 10.0 + k as f64));
        }
        let back = WallHistory::from_bytes(&h.to_bytes(), h.walls.clone()).unwrap();
        assert_eq!(back.to_bytes(), h.to_bytes());
        assert!(back.rows[3].walls[0].tangential_n.is_sign_negative());
        assert!(WallHistory::from_bytes(&h.to_bytes()[..40], h.walls.clone()).is_err());
        let csv = h.to_csv();
        let read = WallHistory::parse(&csv, "h.csv", &h.walls).unwrap();
        assert_eq!(read.to_csv(), csv);
        assert_eq!(read.rows[5].walls[0].fx_n, 0.1 + 0.2);
    }

    #[test]
    fn convergence_measures_the_last_tenth_of_the_last_stage() {
        let mut h = WallHistory::new(vec!["left".into()]);
        // Stage 1 rows would give another window; stage 2 runs from 1 s
        // to 2 s, its last tenth from 1.9 s: the force there is 19, at
        // the end 20, a relative change of 1/20.
        h.rows.push(row(1, 0, 0.0, 5.0));
        for k in 10..=20 {
            h.rows.push(row(2, k, k as f64 / 10.0, k as f64));
        }
        let c = h.convergence().unwrap();
        assert_eq!(c.window_end_s, 2.0);
        assert_eq!(c.window_start_s, 1.9);
        assert_eq!(c.walls[0].relative_change, (20.0 - 19.0) / 20.0);
        assert_eq!(c.kinetic_energy_over_rest_threshold, 1e-7 / 3e-7);
        assert!(c.unbalanced_force_over_rest_threshold.is_nan());
        assert_eq!(relative_change(0.0, 0.0), 0.0);
        assert!(relative_change(1.0, 0.0).is_nan());
    }

    /// A wall without contacts has a normal force of -0.0 in the run; the
    /// history's CSV writes it as `0` and `sabo report DIR` reads back
    /// +0.0: the convergence block is the same either way (the summary's
    /// bytes do not depend on which one made it).
    #[test]
    fn convergence_reads_the_same_from_the_run_and_from_its_csv() {
        let mut h = WallHistory::new(vec!["left".into()]);
        for k in 0..=10 {
            h.rows.push(row(1, k, k as f64 / 10.0, -0.0));
        }
        let run = h.convergence().unwrap();
        let read = WallHistory::parse(&h.to_csv(), "h.csv", &h.walls).unwrap();
        let report = read.convergence().unwrap();
        for c in [&run, &report] {
            assert!(c.walls[0].normal_force_n.is_sign_positive());
            assert!(c.walls[0].normal_force_window_start_n.is_sign_positive());
        }
        assert_eq!(format!("{:?}", run.walls), format!("{:?}", report.walls));
    }

    #[test]
    fn the_clock_is_due_once_per_interval() {
        let mut c = HistoryClock {
            interval: 0.01,
            next: 1,
        };
        let due: Vec<u64> = (1..=50u64).filter(|&k| c.due(k as f64 * 1e-3)).collect();
        assert_eq!(due, vec![10, 20, 30, 40, 50]);
    }
}
