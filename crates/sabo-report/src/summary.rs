//! `summary.json`: the run in numbers.
//!
//! Two parts: what only the run knows ([`RunInfo`], [`DiagnosticsSummary`]:
//! end reason, steps, wall time, clamps, warnings), given by the runner
//! and read back from an existing summary by `sabo report DIR`; and what
//! the analysis computes from the record (fill, walls, K, conservation).
//! Undefined numbers (NaN) are written as `null`.

use serde::{Deserialize, Serialize};

use crate::analysis::{Analysis, Conservation, Fill, Stats, WallRole};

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

/// One wall in the summary.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WallSummary {
    /// The wall's name.
    pub name: String,
    /// Floor, side or roof.
    pub role: WallRole,
    /// Sum of the contact forces the particles apply to it, x (N).
    pub force_x_n: f64,
    /// The same, y (N); negative pushes the wall down.
    pub force_y_n: f64,
    /// Sum of the contact forces into the wall, along its outward normal (N).
    pub normal_force_n: f64,
    /// Sum of the contact forces along the wall, start to end (N).
    pub tangential_force_n: f64,
    /// Particles touching it.
    pub contacts: usize,
    /// `d`: the mean spacing of its contacts along it (m).
    pub contact_spacing_m: f64,
    /// `in_place`, or `removed` (a stage took it away: no load, no K, no
    /// design quantities).
    pub status: &'static str,
    /// Thrust, its height of application, the moment about the foot, the
    /// shear ([`crate::design`]); none on a removed wall.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub design: Option<crate::design::WallDesign>,
    /// K over its particles, both readings of eq. 23, against the measured
    /// vertical stress, and the aggregate: side walls only.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub earth_pressure_coefficient: Option<EarthPressureCoefficient>,
}

/// The coefficient of earth pressure K of a side wall (or of all side
/// walls pooled), in each reading.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct EarthPressureCoefficient {
    /// Eq. 23 with `h` the height above the bottom plate (the paper's
    /// words), over the particles.
    pub height: Stats,
    /// Eq. 23 with the depth `z = H - h` in place of `h` (a ratio of
    /// stresses), over the particles.
    pub depth: Stats,
    /// Against the measured (Love-Weber) vertical stress, over the
    /// particles.
    pub measured_sigma_v: Stats,
    /// `sum P_h / (sigma_vmax H t / 2)`: the resultant over the resultant.
    pub aggregate: f64,
}

/// K pooled over the contacts of all side walls: `summary.json`'s
/// `earth_pressure_coefficient_sides`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SidesEarthPressureCoefficient {
    /// The readings over every side-wall contact; the aggregate is `sum
    /// P_h` of all side walls over `walls sigma_vmax H t / 2`.
    #[serde(flatten)]
    pub k: EarthPressureCoefficient,
    /// How many side walls.
    pub walls: usize,
}

/// The run in numbers: `summary.json`.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The run's own facts.
    #[serde(flatten)]
    pub run: RunInfo,
    /// Total weight `sum m |g|` (N, per thickness).
    pub weight_n: f64,
    /// The fill: `H`, `sigma_vmax`, `K0`, the bin size.
    pub fill: Fill,
    /// Each wall's load and K.
    pub walls: Vec<WallSummary>,
    /// K pooled over the side walls (none: left out).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub earth_pressure_coefficient_sides: Option<SidesEarthPressureCoefficient>,
    /// The conservation checks.
    pub conservation: Conservation,
    /// The reference coefficients (Jaky K0, Rankine Ka and Kp, Coulomb Ka)
    /// and the friction angles they come from ([`crate::reference`]).
    pub reference: crate::reference::Reference,
    /// The fill's solid fraction and porosity ([`crate::grading`]).
    pub solid_fraction: crate::grading::SolidFraction,
    /// The fill's grading and aspect ratios ([`crate::grading`]).
    pub grading: crate::grading::Grading,
    /// The balance with every applied load and the weight
    /// ([`crate::design::Balance`]).
    pub balance: crate::design::Balance,
    /// The warnings of the analysis: K from too few contacts, a stage that
    /// never settled (none: left out); the run's own are in `diagnostics`.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// The boundary loads (none: left out).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub loads: Vec<LoadSummary>,
    /// With loads that push on particles: the fill's horizontal balance,
    /// the applied force against the walls' shares.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub horizontal_equilibrium: Option<HorizontalEquilibrium>,
    /// The front wall's pressure under each back pressure (Fig. 8 (c)).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub front_pressure: Vec<crate::front_pressure::FrontPressure>,
    /// The stages (none: left out).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub stages: Vec<StageSummary>,
    /// Walls a servo moved, at the end (none: left out).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub moved_walls: Vec<MovedWall>,
    /// Walls a stage took away, by name (none: left out).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub removed_walls: Vec<String>,
    /// Diagnostics.
    pub diagnostics: DiagnosticsSummary,
    /// How far from rest the run ended, from `wall_history.csv` (none
    /// without a history: left out).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub convergence: Option<crate::history::Convergence>,
    /// The definitions behind the numbers (docs/outputs.md).
    pub definitions: Definitions,
    /// The files of this run in the folder.
    pub files: Vec<String>,
}

/// The fill's horizontal balance under loads: at rest, the force the loads
/// apply to the particles equals the sum of the forces the particles apply
/// to the walls (the front wall's push and the bottom's friction).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct HorizontalEquilibrium {
    /// Sum of the loads' x forces on the particles (N).
    pub applied_x_n: f64,
    /// Each wall's x force from the fill and its share of the applied force.
    pub walls: Vec<EquilibriumShare>,
    /// `(applied - sum of the walls' x forces) / applied`: zero at rest.
    pub residual_over_applied: f64,
}

/// One wall's part in [`HorizontalEquilibrium`].
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct EquilibriumShare {
    /// The wall's name.
    pub wall: String,
    /// The x force the fill applies to it (N): a side wall's push, a
    /// floor's friction.
    pub force_x_n: f64,
    /// `force_x_n / applied_x_n`.
    pub share: f64,
}

/// The horizontal balance of `analysis`'s walls against the loads' x
/// forces; `None` without a load that pushes on particles.
pub fn horizontal_equilibrium(analysis: &Analysis, loads: &[LoadSummary]) -> Option<HorizontalEquilibrium> {
    let applied: f64 = loads.iter().map(|l| l.force_x_n).sum();
    if applied == 0.0 {
        return None;
    }
    let walls: Vec<EquilibriumShare> = analysis
        .walls
        .iter()
        .map(|w| EquilibriumShare {
            wall: w.name.clone(),
            force_x_n: w.force.x,
            share: w.force.x / applied,
        })
        .collect();
    let held: f64 = walls.iter().map(|w| w.force_x_n).sum();
    Some(HorizontalEquilibrium {
        applied_x_n: applied,
        walls,
        residual_over_applied: (applied - held) / applied,
    })
}

/// The definitions behind the numbers, in words, so the summary stands on
/// its own.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Definitions {
    /// The fill height `H`.
    pub fill_height: &'static str,
    /// `sigma_vmax`.
    pub sigma_vmax: &'static str,
    /// K in each reading, as in a side wall's `earth_pressure_coefficient`.
    pub earth_pressure_coefficient: KDefinitions,
    /// The side walls pooled.
    pub earth_pressure_coefficient_sides: &'static str,
    /// omega.
    pub omega: &'static str,
    /// A wall's `design` block.
    pub design: DesignDefinitions,
    /// The `balance` block.
    pub balance: &'static str,
    /// The `reference` block.
    pub reference: &'static str,
    /// The `solid_fraction` block.
    pub solid_fraction: &'static str,
    /// The `grading` block.
    pub grading: &'static str,
    /// The `convergence` block.
    pub convergence: &'static str,
}

/// The definitions of a wall's design quantities (crate::design).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DesignDefinitions {
    /// The foot.
    pub foot: &'static str,
    /// The thrust.
    pub thrust: &'static str,
    /// The height of application.
    pub height_of_application: &'static str,
    /// The moment about the foot.
    pub moment_about_foot: &'static str,
    /// The shear.
    pub shear: &'static str,
}

/// The definitions of K's readings.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct KDefinitions {
    /// Eq. 23, height reading.
    pub height: &'static str,
    /// Eq. 23, depth reading.
    pub depth: &'static str,
    /// Against the measured vertical stress.
    pub measured_sigma_v: &'static str,
    /// The aggregate.
    pub aggregate: &'static str,
}

/// The definitions of this version.
pub const DEFINITIONS: Definitions = Definitions {
    fill_height: "highest particle top above the base (the lowest end of the floor walls)",
    sigma_vmax: "downward force on the floor walls / (their length x thickness)",
    earth_pressure_coefficient: KDefinitions {
        height: "eq. 23 as the paper writes it: K = (P_h / (d t)) / (sigma_vmax h / H), h the height of the contact \
                 above the bottom plate, P_h its force into the wall, d the mean spacing of the wall's contacts; \
                 grows without bound towards the bottom (see the median); the reading to compare with the paper",
        depth: "eq. 23 with the depth z = H - h in place of h: K = (P_h / (d t)) / (sigma_vmax z / H), a ratio of \
                horizontal to vertical stress",
        measured_sigma_v: "K = (P_h / (d t)) / sigma_v(h), sigma_v from the Love-Weber stress of horizontal slices \
                           (stress_profile.csv)",
        aggregate: "sum P_h of the wall / (sigma_vmax H t / 2): its resultant over that of the triangular pressure \
                    sigma_vmax z / H",
    },
    earth_pressure_coefficient_sides: "the readings over the contacts of all side walls together; aggregate = sum \
                                       P_h of the side walls / (walls x sigma_vmax H t / 2)",
    omega: "normal-force-weighted axial mean of the angles of the particle's contact chords P1P2, degrees in [0, \
            180), 0 = horizontal chord",
    design: DesignDefinitions {
        foot: "a side wall's lower end; a floor's or roof's left end; positions s along the wall from it",
        thrust: "P = sum P_h over the wall's contacts (N for the slab thickness t; _per_m: P / t)",
        height_of_application: "side walls: sum P_h (y_c - y_foot) / sum P_h, the height above the foot of the \
                                resultant's line of action (H / 3 for a pressure linear in depth from zero at the \
                                top)",
        moment_about_foot: "M = sum P_h s_c = P s_P, the overturning moment of the normal forces about the foot",
        shear: "S = sum of the contact forces along the wall, positive towards the foot (wall friction)",
    },
    balance: "at rest sum F_walls = L - W e_y (L the loads' applied forces, W the weight): x_over_weight = (sum F_x - \
              L_x) / W, y_over_weight = (-sum F_y - W + L_y) / W, over_applied = |residual| / |L|",
    reference: "Jaky K0 = 1 - sin phi, Rankine Ka = (1 - sin phi) / (1 + sin phi), Kp = 1 / Ka, Coulomb's active Ka \
                with wall friction delta, vertical wall, level fill; phi and delta from the scenario's `reference` \
                or, where absent, atan of the contact friction (each angle says its source)",
    solid_fraction: "whole_fill: sum pi a b / (B H); window: the particles whose centres lie in a rectangle away \
                     from the walls and the top over its area; porosity = 1 - solid fraction",
    grading: "equal-area diameter d = 2 sqrt(a b); d10..d90 percent finer by area; Cu = d60 / d10; aspect ratios a / b",
    convergence: "the kinetic energy and the unbalanced force at the end over the rest thresholds (at most 1: at \
                  rest), and each wall's normal force drift over the last tenth of the sampled time, from \
                  wall_history.csv",
};

/// The loads with `pressure_over_gamma_h` set from the fill: `p / (gamma
/// H)`, `gamma H = W / (B t)`; none where that is not a positive number.
fn loads_with_gamma_h(loads: &[LoadSummary], fill: &Fill) -> Vec<LoadSummary> {
    let gamma_h = fill.weight_n / (fill.bottom_width_m * fill.thickness_m);
    loads
        .iter()
        .map(|l| LoadSummary {
            pressure_over_gamma_h: (gamma_h.is_finite() && gamma_h > 0.0).then(|| l.pressure_pa / gamma_h),
            ..l.clone()
        })
        .collect()
}

/// Builds the summary of a run from its own facts and its analysis.
pub fn summary(meta: &RunMeta, analysis: &Analysis, files: Vec<String>) -> Summary {
    let walls = analysis
        .walls
        .iter()
        .map(|w| {
            let side = w.role == WallRole::Side;
            WallSummary {
                name: w.name.clone(),
                role: w.role,
                force_x_n: w.force.x,
                force_y_n: w.force.y,
                normal_force_n: w.normal_force_n,
                tangential_force_n: w.tangential_force_n,
                contacts: w.contacts,
                contact_spacing_m: w.contact_spacing_m,
                status: crate::design::status(w.removed),
                design: analysis.design.get(w.index).copied().filter(|_| !w.removed),
                earth_pressure_coefficient: (side && !w.removed).then_some(EarthPressureCoefficient {
                    height: w.k_height,
                    depth: w.k_depth,
                    measured_sigma_v: w.k_measured,
                    aggregate: w.k_aggregate,
                }),
            }
        })
        .collect();
    let sides = analysis.sides.map(|s| SidesEarthPressureCoefficient {
        k: EarthPressureCoefficient {
            height: s.k_height,
            depth: s.k_depth,
            measured_sigma_v: s.k_measured,
            aggregate: s.k_aggregate,
        },
        walls: s.walls,
    });
    Summary {
        run: meta.info.clone(),
        weight_n: analysis.fill.weight_n,
        fill: analysis.fill,
        walls,
        earth_pressure_coefficient_sides: sides,
        conservation: analysis.conservation,
        reference: analysis.reference,
        solid_fraction: analysis.solid_fraction,
        grading: analysis.grading.clone(),
        balance: crate::design::balance(analysis, &meta.loads),
        warnings: crate::design::warnings(analysis, &meta.stages),
        loads: loads_with_gamma_h(&meta.loads, &analysis.fill),
        horizontal_equilibrium: horizontal_equilibrium(analysis, &meta.loads),
        front_pressure: crate::front_pressure::front_pressure(analysis, &meta.loads),
        stages: meta.stages.clone(),
        moved_walls: meta.moved_walls.clone(),
        removed_walls: meta.removed_walls.clone(),
        diagnostics: meta.diagnostics.clone(),
        convergence: None,
        definitions: DEFINITIONS,
        files,
    }
}
