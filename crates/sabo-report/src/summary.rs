//! `summary.json`: the run in numbers.
//!
//! Two parts: what only the run knows ([`RunInfo`], [`DiagnosticsSummary`]:
//! end reason, steps, wall time, clamps, warnings), given by the runner
//! and read back from an existing summary by `sabo report DIR`; and what
//! the analysis computes from the record (fill, walls, K, conservation).
//! Undefined numbers (NaN) are written as `null`.

use serde::Serialize;

use crate::analysis::{Analysis, Conservation, Fill, Stats, WallRole};

// The run's own facts, defined in `meta.rs`, named here as before.
pub use crate::meta::{
    DiagnosticsSummary, EndReason, GuardSummary, LoadSummary, MovedWall, PartialSummary, RunInfo, RunMeta, RunStatus,
    ServoSummary, StageSummary,
};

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
    pub design: Option<crate::analysis::WallDesign>,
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
