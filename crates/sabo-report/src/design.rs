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
//! - **Warnings**: a side wall's K from fewer than [`FEW_CONTACTS`]
//!   contacts; a stage that ended on its time limit before the next began.

use glam::DVec2;
use serde::Serialize;

use crate::analysis::{Analysis, WallRole};
use crate::csv;
use crate::record::{RunRecord, WallGeometry};
use crate::summary::{LoadSummary, StageSummary};

/// File name of the per-wall design table.
pub const WALL_DESIGN: &str = "wall_design.csv";

/// Fewer contacts than this on a side wall: its K is flagged as resting
/// on too few points.
pub const FEW_CONTACTS: usize = 5;

/// A wall's design quantities (`summary.json`'s `walls[].design`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct WallDesign {
    /// The foot `(x, y)` (m): a side wall's lower end, a floor's or roof's
    /// left end.
    pub foot_m: [f64; 2],
    /// Thrust `P = sum P_h` (N, per slab thickness `t`).
    pub thrust_n: f64,
    /// `P / t` (N per m of thickness).
    pub thrust_n_per_m: f64,
    /// Side walls: the resultant's height above the foot (m); NaN on floors
    /// and roofs and without thrust.
    pub height_of_application_m: f64,
    /// The resultant's position along the wall from the foot (m; NaN
    /// without thrust).
    pub position_m: f64,
    /// Overturning moment of the normal forces about the foot, `sum P_h
    /// s_c` (N m, per `t`).
    pub moment_about_foot_n_m: f64,
    /// `M / t` (N m per m of thickness).
    pub moment_about_foot_n_m_per_m: f64,
    /// Shear resultant along the wall, positive towards the foot (N, per
    /// `t`).
    pub shear_n: f64,
    /// `S / t` (N per m of thickness).
    pub shear_n_per_m: f64,
}

/// The foot of `w` with the role `role`, and the unit vector from it
/// along the wall.
pub fn foot(w: &WallGeometry, role: WallRole) -> (DVec2, DVec2) {
    let (s, e) = (w.segment.start, w.segment.end);
    let start_is_foot = match role {
        WallRole::Side => s.y <= e.y,
        WallRole::Floor | WallRole::Roof => s.x <= e.x,
    };
    let (a, b) = if start_is_foot { (s, e) } else { (e, s) };
    (a, (b - a).normalize_or_zero())
}

/// The design quantities of wall `k` of `analysis` (`record`'s geometry).
pub fn wall_design(record: &RunRecord, analysis: &Analysis, k: usize) -> WallDesign {
    let t = analysis.fill.thickness_m;
    let w = &analysis.walls[k];
    let geometry = &record.walls[k];
    let (foot, up) = foot(geometry, w.role);
    // The tangential force is along start -> end: towards the foot is
    // minus that when the foot is the start.
    let towards_foot = -(geometry.segment.end - geometry.segment.start)
        .normalize_or_zero()
        .dot(up);
    let (mut thrust, mut moment, mut lever_y, mut shear) = (0.0, 0.0, 0.0, 0.0);
    for c in analysis.wall_contacts.iter().filter(|c| c.wall == k) {
        let r = c.point - foot;
        thrust += c.normal_force_n;
        moment += c.normal_force_n * r.dot(up);
        lever_y += c.normal_force_n * r.y;
        shear += c.tangential_force_n * towards_foot;
    }
    let defined = thrust != 0.0;
    WallDesign {
        foot_m: foot.to_array(),
        thrust_n: thrust,
        thrust_n_per_m: thrust / t,
        height_of_application_m: if defined && w.role == WallRole::Side {
            lever_y / thrust
        } else {
            f64::NAN
        },
        position_m: if defined { moment / thrust } else { f64::NAN },
        moment_about_foot_n_m: moment,
        moment_about_foot_n_m_per_m: moment / t,
        shear_n: shear,
        shear_n_per_m: shear / t,
    }
}

/// Every wall's design quantities, in world order.
pub fn design(record: &RunRecord, analysis: &Analysis) -> Vec<WallDesign> {
    (0..analysis.walls.len())
        .map(|k| wall_design(record, analysis, k))
        .collect()
}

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
/// [`FEW_CONTACTS`] contacts, a stage that ended on its time limit before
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
        if s.end_reason == crate::summary::EndReason::TimeLimit && k + 1 < n {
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

/// Marks each side wall's resultant on the wall-pressure figure: a
/// diamond at the thrust's height of application, on the pressure axis at
/// the wall's mean pressure `P / (H t)`, an arrow towards the wall (the
/// height axis), and the label `P = .. kN/m at h = .. m`.
pub fn mark_resultants(svg: &mut crate::figures::svg::Svg, chart: &crate::figures::chart::Chart, analysis: &Analysis) {
    use crate::figures::chart::PALETTE;
    use crate::figures::font::Anchor;
    let h = analysis.fill.height_m;
    let t = analysis.fill.thickness_m;
    // Coloured as the pressure figure colours its walls: the k-th side
    // wall still in place.
    let sides = analysis.walls.iter().filter(|w| w.role == WallRole::Side && !w.removed);
    // Labels: (text, x, baseline y, colour), placed after the markers so
    // that two resultants at nearly the same height do not overwrite
    // each other's label.
    let mut labels: Vec<(String, f64, f64, &str)> = Vec::new();
    for (k, w) in sides.enumerate() {
        let Some(d) = analysis.design.get(w.index) else {
            continue;
        };
        // Heights on the figure are above the base; the foot of a side
        // wall on the floor is at the base.
        let y = d.height_of_application_m + d.foot_m[1] - analysis.fill.base_elevation_m;
        if !y.is_finite() || h.is_nan() || h <= 0.0 {
            continue;
        }
        let color = PALETTE[k % PALETTE.len()];
        let mean_kpa = d.thrust_n / (h * t) / 1e3;
        let (x, py) = (chart.px(mean_kpa), chart.py(y));
        let r = 6.0;
        svg.polygon(&[(x, py - r), (x + r, py), (x, py + r), (x - r, py)], color);
        svg.line(chart.px(0.0), py, x - r, py, color, 1.2, "");
        svg.polygon(
            &[
                (chart.px(0.0), py),
                (chart.px(0.0) + 8.0, py - 4.0),
                (chart.px(0.0) + 8.0, py + 4.0),
            ],
            color,
        );
        labels.push((
            format!(
                "P = {:.3} kN/m at h = {:.3} m",
                d.thrust_n_per_m / 1e3,
                d.height_of_application_m
            ),
            x + r + 4.0,
            py - 6.0,
            color,
        ));
    }
    const SIZE: f64 = 11.0;
    let gap = SIZE * 1.35;
    labels.sort_by(|a, b| a.2.total_cmp(&b.2));
    for i in 1..labels.len() {
        let floor = labels[i - 1].2 + gap;
        if labels[i].2 < floor {
            labels[i].2 = floor;
        }
    }
    for (text, x, y, color) in &labels {
        let w = crate::figures::font::width(text, SIZE);
        // A translucent backing: the label stays readable over the
        // profiles without hiding them.
        svg.raw(&format!(
            r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#ffffff" fill-opacity="0.7"/>"##,
            x - 2.0,
            y - SIZE,
            w + 4.0,
            SIZE * 1.3
        ));
        svg.text(text, *x, *y, SIZE, Anchor::Start, color);
    }
}
