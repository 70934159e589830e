//! What only the run knows, as `summary.json` carries it ([`RunMeta`]):
//! how and why it ended ([`RunInfo`], [`EndReason`], [`RunStatus`]), its
//! diagnostics ([`DiagnosticsSummary`]: clamps, guards, warnings), its
//! loads ([`LoadSummary`]) and stages ([`StageSummary`]). Given by the
//! runner, or read back from an existing summary by `sabo report DIR`;
//! the analysis's parts of the summary are [`crate::summary`]'s.

use serde::{Deserialize, Serialize};

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// The rest criterion held.
    Rest,
    /// The time limit came first.
    TimeLimit,
    /// A numerical guard stopped it (the state stopped being finite, too
    /// deep an overlap, a particle left the frame, energy grew without
    /// bound).
    Diverged,
    /// It was interrupted (Ctrl-C, SIGTERM) before its end; `sabo resume`
    /// continues it.
    Interrupted,
}

/// Whether `summary.json` is that of a finished run (the first field).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RunStatus {
    /// The run reached its end condition and wrote all its results.
    #[default]
    Finished,
    /// Interrupted: a partial summary, the state in a checkpoint; `sabo
    /// resume DIR` continues the run.
    Interrupted,
    /// Stopped by a numerical guard: a partial summary with the
    /// diagnostic, the state in a checkpoint for inspection, no results.
    Failed,
}

impl EndReason {
    /// The reason and time of a core [`sabo_core::RunEnd`].
    pub fn of(end: sabo_core::RunEnd) -> (Self, f64) {
        match end {
            sabo_core::RunEnd::Rest { time } => (Self::Rest, time),
            sabo_core::RunEnd::TimeLimit { time } => (Self::TimeLimit, time),
            sabo_core::RunEnd::Diverged { time } => (Self::Diverged, time),
        }
    }
}

/// What the run itself says: the first fields of `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunInfo {
    /// Finished, interrupted or failed (summaries of before this field:
    /// finished).
    #[serde(default)]
    pub status: RunStatus,
    /// The sabo version that ran it.
    pub sabo_version: String,
    /// The scenario's name.
    pub scenario: String,
    /// The scenario file as given.
    pub scenario_file: String,
    /// Number of particles.
    pub particles: usize,
    /// Why the run ended.
    pub end_reason: EndReason,
    /// Simulated time at the end (s).
    pub simulated_time_s: f64,
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock time of the stepping (s).
    pub wall_time_s: f64,
    /// Steps per wall-clock second.
    pub steps_per_second: f64,
    /// The time step (s).
    pub dt_s: f64,
    /// The critical step `2 sqrt(m_min / k_max)` (s).
    pub critical_time_step_s: f64,
}

/// Run diagnostics at the end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DiagnosticsSummary {
    /// Kinetic energy (J).
    pub kinetic_energy_j: f64,
    /// The rest criterion's reference energy `sum m |g| d` (J).
    pub rest_reference_energy_j: f64,
    /// Unbalanced force `sum |F_i|` over the weight (the rest criterion's
    /// mechanical ratio).
    pub unbalanced_force_over_weight: f64,
    /// Particle-particle contacts at the end.
    pub particle_contacts: usize,
    /// Particle-wall contacts at the end.
    pub wall_contacts: usize,
    /// Contacts slipping at the end.
    pub slipping_contacts: usize,
    /// Largest overlap at the end (m).
    pub max_overlap_final_m: f64,
    /// Largest overlap at any step (m).
    pub max_overlap_run_m: f64,
    /// Largest overlap at any step over the smallest semi-minor axis.
    pub max_overlap_run_over_min_b: f64,
    /// Eq. 19 clamps for chords too long (deep overlap), whole run.
    pub clamps_long_chord: u64,
    /// Eq. 19 clamps for chords too short (first touch), whole run.
    pub clamps_short_chord: u64,
    /// Contacts other than a lens (containment, crossing), whole run.
    pub abnormal_contacts: u64,
    /// Warnings of the load and the run.
    pub warnings: Vec<String>,
}

/// What the runner gives the report: the run's own facts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RunMeta {
    /// The run.
    #[serde(flatten)]
    pub info: RunInfo,
    /// Its diagnostics.
    pub diagnostics: DiagnosticsSummary,
    /// The boundary loads acting at the end (none: left out).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub loads: Vec<LoadSummary>,
    /// The stages of a staged run, in order (none: left out).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub stages: Vec<StageSummary>,
    /// Walls that a servo moved, where they are at the end (none: left
    /// out), so `sabo report DIR` analyses them where they were.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub moved_walls: Vec<MovedWall>,
    /// Walls that a stage took away, by name (none: left out), so `sabo
    /// report DIR` draws them as removed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub removed_walls: Vec<String>,
}

/// A wall's segment at the end of a run, when it moved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MovedWall {
    /// The wall's name.
    pub name: String,
    /// Its start point `(x, y)` (m).
    pub start_m: [f64; 2],
    /// Its end point `(x, y)` (m).
    pub end_m: [f64; 2],
}

/// The `summary.json` of a run that did not finish: its own facts so far,
/// what stopped it and the checkpoint it left.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PartialSummary {
    /// The run so far (status interrupted or failed).
    #[serde(flatten)]
    pub meta: RunMeta,
    /// What stopped it, in words.
    pub message: String,
    /// The checkpoint written when it stopped, relative to the folder.
    pub checkpoint: Option<String>,
    /// The guard that stopped it, if one did.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub guard: Option<GuardSummary>,
}

/// A numerical guard's diagnostic (sabo-core's `GuardTrip`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GuardSummary {
    /// `non_finite`, `overlap`, `left_frame` or `energy_growth`.
    pub kind: String,
    /// The step in which it tripped.
    pub step: u64,
    /// Simulated time (s).
    pub time_s: f64,
    /// The particles concerned (the first few).
    pub particles: Vec<u32>,
    /// How many particles are concerned.
    pub particle_count: usize,
    /// The measured value (overlap ratio, distance outside (m), kinetic
    /// energy (J); null for a non-finite state).
    pub value: f64,
    /// The limit passed.
    pub limit: f64,
    /// The diagnostic with the likely cause.
    pub message: String,
}

impl GuardSummary {
    /// The summary of a core guard trip.
    pub fn of(t: &sabo_core::GuardTrip) -> Self {
        Self {
            kind: t.kind.name().to_string(),
            step: t.step,
            time_s: t.time,
            particles: t.particles.clone(),
            particle_count: t.particle_count,
            value: t.value,
            limit: t.limit,
            message: t.message.clone(),
        }
    }
}

/// A boundary load at the end of a run (or stage).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LoadSummary {
    /// Its label: `loads[k]`, `stages[i].loads[k]`, or a user load's own.
    pub label: String,
    /// `back_pressure`, `surcharge`, `servo_wall` or the registered name of
    /// a user's load.
    pub kind: String,
    /// The pressure applied (Pa): `p`, or a varying load's mean; for a
    /// servo wall the target pressure.
    pub pressure_pa: f64,
    /// Total force applied to the particles, x (N); zero for a servo wall
    /// (it acts through its contacts).
    pub force_x_n: f64,
    /// The same, y (N).
    pub force_y_n: f64,
    /// The exposed height (m): the loaded bands' heights summed; for a
    /// surcharge the loaded columns' widths summed; for a servo wall its
    /// loaded height.
    pub exposed_height_m: f64,
    /// Loaded bands (back pressure).
    pub bands: u32,
    /// Distinct particles loaded (back pressure).
    pub particles: u32,
    /// A back pressure's loaded height `H_s` (m): the storage sand's
    /// height, the fixed range `[bottom, bottom + H_s]` its bands cover
    /// (the exposed height is `H_s` while every band has a particle).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub loaded_height_m: Option<f64>,
    /// `p / (gamma H)`: the pressure over the bulk unit weight `gamma = W /
    /// (B H t)` times the fill height `H` of the analysed state, that is
    /// `p B t / W` (the pressure over the bottom pressure of the fill's
    /// weight); set by the summary from the analysis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pressure_over_gamma_h: Option<f64>,
    /// A servo wall's wall, target and measured normal force (N).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub servo: Option<ServoSummary>,
}

/// A servo wall at the end.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ServoSummary {
    /// The wall's name.
    pub wall: String,
    /// Target normal force (N).
    pub target_n: f64,
    /// Measured normal force (N).
    pub measured_n: f64,
    /// `(measured - target) / target`.
    pub relative_error: f64,
}

/// One stage of a staged run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct StageSummary {
    /// The stage's name.
    pub name: String,
    /// Its results folder, relative to the run's.
    pub folder: String,
    /// Simulated time at its start (s).
    pub start_time_s: f64,
    /// Simulated time at its end (s).
    pub end_time_s: f64,
    /// Why it ended.
    pub end_reason: EndReason,
    /// Steps it took.
    pub steps: u64,
}
