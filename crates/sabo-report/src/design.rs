//! What a frame designer reads from a run: each wall's resultant thrust,
//! its height of application, the overturning moment about the wall's
//! foot and the friction (shear) resultant along the wall
//! (`wall_design.csv`, `summary.json`'s `walls[].design`); the balance of
//! the fill with every applied load (`summary.json`'s `balance`); and the
//! warnings the analysis finds (`summary.json`'s `warnings`).
//!
//! Definitions (docs/outputs.md says the same for users):
//!
//! - **Foot** of a wall: a side wall's lower end (the end with the smaller
//!   `y`); a floor's or roof's left end (the smaller `x`). Positions `s`
//!   along the wall are measured from the foot, along the wall.
//! - **Thrust** `P = sum P_h` over the wall's contacts (N per slab
//!   thickness `t`; `P / t` per metre of wall thickness): the resultant of
//!   the normal forces, statics' resultant of parallel forces.
//! - **Height of application** (side walls) `h_P = sum P_h (y_c - y_foot) /
//!   sum P_h`: the height above the foot of the resultant's line of action
//!   (the force-weighted mean height of the contacts). For a pressure that
//!   grows linearly with depth from zero at the top of a wall of height
//!   `H` (hydrostatic, Rankine's active or at-rest triangle), `h_P = H / 3`
//!   (e.g. Craig's Soil Mechanics, ch. 11). Floors and roofs: none; their
//!   resultant's place is `position_m` (below).
//! - **Position** `s_P = sum P_h s_c / sum P_h`: the same along the wall
//!   from the foot, every role (for a vertical side wall `s_P = h_P`).
//! - **Overturning moment** about the foot `M = sum P_h s_c`: the normal
//!   forces times their lever arms (`s_c`, the distance along the wall from
//!   the foot, which is the normal force's perpendicular distance from the
//!   foot); `M = P s_P`. The shear acts along the wall, through the foot's
//!   line, and adds nothing. `M / t` per metre.
//! - **Shear** `S = sum T_c` of the forces along the wall, positive towards
//!   the foot: on a side wall, the down-drag of a fill that settles against
//!   it (wall friction); on a floor, towards its left end.
//! - **Balance** (docs/physics.md section 6): at rest the particles'
//!   forces sum to zero, so the forces the fill applies to the walls
//!   (`F_w`), the loads' applied forces (`L`, each load's
//!   `LoadRecord.force_n`: a back pressure, a user's load) and the weight
//!   satisfy `sum F_w = L - W e_y`. Reported as `x_over_weight = (sum F_wx
//!   - L_x) / W` and `y_over_weight = (-sum F_wy - W + L_y) / W`, both zero
//!   at rest (without loads they are the paper's two checks), and, with
//!   loads, `over_applied = |residual| / |L|`.
//! - **Surcharge**: a load that pushes the fill down is taken as a uniform
//!   surcharge `q = -L_y / (B t)` on the fill top
//!   ([`surcharge_force_n`], [`crate::analysis::analyse_loaded`]).
//! - **Warnings**: a side wall's K from fewer than `FEW_CONTACTS`
//!   contacts; a stage that ended on its time limit before the next began.
//!
//! Each wall's quantities ([`WallDesign`]) are computed with the analysis,
//! which keeps them in [`Analysis::design`] ([`crate::analysis::design`]);
//! this module writes them as a table and reads the balance and the
//! warnings from the analysis.

use glam::DVec2;
use serde::Serialize;

use crate::analysis::{Analysis, WallRole};
use crate::csv;
use crate::meta::{EndReason, LoadSummary, StageSummary};

/// File name of the per-wall design table (named in [`crate::results_dir`]).
pub use crate::results_dir::WALL_DESIGN;

/// Fewer contacts than this on a side wall: its K is flagged as resting
/// on too few points.
pub(crate) const FEW_CONTACTS: usize = 5;

// Computed by the analysis (it fills [`Analysis::design`]), named here as
// before.
pub use crate::analysis::{WallDesign, design, foot, wall_design};

/// `wall_design.csv`: one row per wall (a removed wall with its status and
/// empty numbers).
pub fn wall_design_csv(analysis: &Analysis) -> String {
    let mut w = csv::Writer::new(&[
        "wall",
        "role",
        "status",
        "contacts",
        "foot_x_m",
        "foot_y_m",
        "thrust_n",
        "thrust_n_per_m",
        "height_of_application_m",
        "position_m",
        "moment_about_foot_n_m",
        "moment_about_foot_n_m_per_m",
        "shear_n",
        "shear_n_per_m",
    ]);
    for (wall, d) in analysis.walls.iter().zip(&analysis.design) {
        let removed = wall.removed;
        let n = |v: f64| if removed { String::new() } else { csv::num(v) };
        w.row(&[
            csv::text(&wall.name),
            csv::text(role_name(wall.role)),
            csv::text(status(removed)),
            wall.contacts.to_string(),
            csv::num(d.foot_m[0]),
            csv::num(d.foot_m[1]),
            n(d.thrust_n),
            n(d.thrust_n_per_m),
            n(d.height_of_application_m),
            n(d.position_m),
            n(d.moment_about_foot_n_m),
            n(d.moment_about_foot_n_m_per_m),
            n(d.shear_n),
            n(d.shear_n_per_m),
        ]);
    }
    w.finish()
}

/// The role's name in tables.
fn role_name(r: WallRole) -> &'static str {
    match r {
        WallRole::Floor => "floor",
        WallRole::Side => "side",
        WallRole::Roof => "roof",
    }
}

/// A wall's status in the summary and tables: `removed` (a stage took it
/// away) or `in_place`.
pub fn status(removed: bool) -> &'static str {
    if removed { "removed" } else { "in_place" }
}

/// The fill's balance with every applied load (`summary.json`'s
/// `balance`; definitions in the module's documentation).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Balance {
    /// Sum of the forces the fill applies to the walls, x (N).
    pub sum_wall_fx_n: f64,
    /// The same, y (N).
    pub sum_wall_fy_n: f64,
    /// Sum of the loads' applied forces on the particles, x (N).
    pub applied_x_n: f64,
    /// The same, y (N; a surcharge pushing down is negative).
    pub applied_y_n: f64,
    /// The weight `W` (N).
    pub weight_n: f64,
    /// `(sum F_wx - L_x) / W`: zero at rest.
    pub x_over_weight: f64,
    /// `(-sum F_wy - W + L_y) / W`: zero at rest.
    pub y_over_weight: f64,
    /// With loads: `|residual| / |L|` (the residual vector `(sum F_wx -
    /// L_x, sum F_wy + W - L_y)`); NaN (`null`) without.
    pub over_applied: f64,
}

/// The balance of `analysis`'s walls with the `loads` and the weight.
pub fn balance(analysis: &Analysis, loads: &[LoadSummary]) -> Balance {
    let applied = loads
        .iter()
        .fold(DVec2::ZERO, |s, l| s + DVec2::new(l.force_x_n, l.force_y_n));
    let c = &analysis.conservation;
    let weight = analysis.fill.weight_n;
    let residual = DVec2::new(c.sum_wall_fx_n - applied.x, c.sum_wall_fy_n + weight - applied.y);
    let norm = applied.length();
    Balance {
        sum_wall_fx_n: c.sum_wall_fx_n,
        sum_wall_fy_n: c.sum_wall_fy_n,
        applied_x_n: applied.x,
        applied_y_n: applied.y,
        weight_n: weight,
        x_over_weight: residual.x / weight,
        y_over_weight: (-c.sum_wall_fy_n - weight + applied.y) / weight,
        over_applied: if norm > 0.0 { residual.length() / norm } else { f64::NAN },
    }
}

/// The loads' downward force (N): `-L_y` of each load that pushes down,
/// summed; the analysis takes it as a surcharge `q = F / (B t)` on the
/// fill's top ([`crate::analysis::analyse_loaded`], docs/physics.md section
/// 6). Zero without such a load.
pub fn surcharge_force_n(loads: &[LoadSummary]) -> f64 {
    loads.iter().map(|l| (-l.force_y_n).max(0.0)).sum()
}

/// The warnings the analysis finds: a side wall's K from fewer than
/// `FEW_CONTACTS` contacts, a stage that ended on its time limit before
/// the next one began (it never settled).
pub fn warnings(analysis: &Analysis, stages: &[StageSummary]) -> Vec<String> {
    let mut out = Vec::new();
    for w in &analysis.walls {
        if w.role == WallRole::Side && !w.removed && w.contacts == 0 {
            out.push(format!("wall `{}`: no contact, no K", w.name));
        } else if w.role == WallRole::Side && !w.removed && w.contacts < FEW_CONTACTS {
            out.push(format!(
                "wall `{}`: K from {} contact(s), fewer than {FEW_CONTACTS}: too few points for a mean, read the \
                 aggregate and the thrust",
                w.name, w.contacts
            ));
        }
    }
    let n = stages.len();
    for (k, s) in stages.iter().enumerate() {
        if s.end_reason == EndReason::TimeLimit && k + 1 < n {
            out.push(format!(
                "stage {} `{}` ended on its time limit at t = {} s before stage {} began: it never settled, the \
                 next stage started from a moving fill",
                k + 1,
                s.name,
                s.end_time_s,
                k + 2
            ));
        }
    }
    out
}
