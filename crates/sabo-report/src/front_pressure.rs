//! The front wall's earth pressure per back pressure against height (the
//! paper's Fig. 8 (c)), for each load that pushes on the fill with a
//! pressure (a back pressure, or a user's pressure load).
//!
//! Definitions (docs/outputs.md says the same):
//!
//! - **Front walls** of a load: the side walls the fill pushes in the
//!   load's direction (their x force from the fill has the sign of the
//!   load's x force): for a back pressure on the left side, the right wall.
//! - **Profile**: the wall's pressure bins (`wall_pressure.csv`) divided by
//!   the load's pressure `p`.
//! - **Thirds**: the fill height `H` cut into three; the mean pressure of a
//!   third is the sum of `P_h` of the wall's contacts with a height in it
//!   over `H/3 t`. `lower_over_upper` is the lower third's mean over the
//!   upper third's: 1 for a uniform profile, large for a triangle that
//!   grows downwards (the paper's "triangular distribution").

use serde::Serialize;

use crate::analysis::{Analysis, WallRole};
use crate::meta::LoadSummary;

/// One front wall under one load.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct FrontPressure {
    /// The load's label.
    pub load: String,
    /// The front wall's name.
    pub wall: String,
    /// The load's pressure `p` (Pa).
    pub back_pressure_pa: f64,
    /// The wall's mean pressure over the fill height, `sum P_h / (H t)`,
    /// over `p`.
    pub mean_over_back_pressure: f64,
    /// Mean pressure of the lower third of `H` (Pa).
    pub lower_third_pa: f64,
    /// Mean pressure of the middle third (Pa).
    pub middle_third_pa: f64,
    /// Mean pressure of the upper third (Pa).
    pub upper_third_pa: f64,
    /// `lower_third_pa / upper_third_pa` (NaN without load in the upper third).
    pub lower_over_upper: f64,
    /// The wall's thrust `P = sum P_h` (N per slab thickness;
    /// [`crate::design`]).
    pub thrust_n: f64,
    /// `P / (p t)` (m): the thrust per back pressure, per metre of
    /// thickness (the height of a uniform pressure `p` giving `P`).
    pub thrust_per_back_pressure_m: f64,
    /// The thrust's height of application above the wall's foot (m).
    pub height_of_application_m: f64,
    /// The overturning moment about the foot (N m per slab thickness).
    pub moment_about_foot_n_m: f64,
    /// `M / (p t)` (m^2): the moment per back pressure, per metre.
    pub moment_per_back_pressure_m2: f64,
    /// `P / |L_x|`: the thrust over the load's applied horizontal force.
    pub thrust_over_applied: f64,
}

/// The front walls of every pressure load in `loads`.
pub fn front_pressure(analysis: &Analysis, loads: &[LoadSummary]) -> Vec<FrontPressure> {
    let h = analysis.fill.height_m;
    let t = analysis.fill.thickness_m;
    let mut out = Vec::new();
    for load in loads.iter().filter(|l| l.pressure_pa > 0.0 && l.force_x_n != 0.0) {
        for w in &analysis.walls {
            if w.role != WallRole::Side || w.force.x * load.force_x_n <= 0.0 {
                continue;
            }
            let Some(d) = analysis.design.get(w.index) else {
                continue;
            };
            let mut thirds = [0.0; 3];
            for c in analysis.wall_contacts.iter().filter(|c| c.wall == w.index) {
                let k = ((c.height_m / h * 3.0).floor().max(0.0) as usize).min(2);
                thirds[k] += c.normal_force_n;
            }
            let [lower, middle, upper] = thirds.map(|f| f / (h / 3.0 * t));
            out.push(FrontPressure {
                load: load.label.clone(),
                wall: w.name.clone(),
                back_pressure_pa: load.pressure_pa,
                mean_over_back_pressure: w.normal_force_n / (h * t) / load.pressure_pa,
                lower_third_pa: lower,
                middle_third_pa: middle,
                upper_third_pa: upper,
                lower_over_upper: if upper > 0.0 { lower / upper } else { f64::NAN },
                thrust_n: d.thrust_n,
                thrust_per_back_pressure_m: d.thrust_n / (load.pressure_pa * t),
                height_of_application_m: d.height_of_application_m,
                moment_about_foot_n_m: d.moment_about_foot_n_m,
                moment_per_back_pressure_m2: d.moment_about_foot_n_m / (load.pressure_pa * t),
                thrust_over_applied: d.thrust_n / load.force_x_n.abs(),
            });
        }
    }
    out
}

/// `front_pressure.csv`: each front wall's pressure bins over the load's
/// pressure, against height.
pub fn front_pressure_csv(analysis: &Analysis, fronts: &[FrontPressure]) -> String {
    use crate::csv;
    let mut w = csv::Writer::new(&[
        "load",
        "wall",
        "from_m",
        "to_m",
        "centre_m",
        "pressure_pa",
        "back_pressure_pa",
        "pressure_per_back_pressure",
    ]);
    for f in fronts {
        let Some(wall) = analysis.walls.iter().find(|x| x.name == f.wall) else {
            continue;
        };
        for b in &wall.profile {
            w.row(&[
                csv::text(&f.load),
                csv::text(&f.wall),
                csv::num(b.from_m),
                csv::num(b.to_m),
                csv::num(b.centre_m()),
                csv::num(b.pressure_pa),
                csv::num(f.back_pressure_pa),
                csv::num(b.pressure_pa / f.back_pressure_pa),
            ]);
        }
    }
    w.finish()
}

/// The comparison's file stem (`.svg`, `.png`, `.csv`).
pub const FRONT_COMPARISON: &str = "front_pressure_comparison";

/// The thirds of one front wall as `(from, to, pressure per p)` in
/// fractions of `H`, bottom up.
pub fn thirds(f: &FrontPressure) -> [(f64, f64, f64); 3] {
    let p = f.back_pressure_pa;
    [
        (0.0, 1.0 / 3.0, f.lower_third_pa / p),
        (1.0 / 3.0, 2.0 / 3.0, f.middle_third_pa / p),
        (2.0 / 3.0, 1.0, f.upper_third_pa / p),
    ]
}

/// `front_pressure_comparison.csv`: each run's front walls in thirds of
/// the fill height, per back pressure.
pub fn comparison_csv(runs: &[(String, Vec<FrontPressure>)]) -> String {
    use crate::csv;
    let mut w = csv::Writer::new(&[
        "run",
        "load",
        "wall",
        "from_over_h",
        "to_over_h",
        "pressure_per_back_pressure",
        "lower_over_upper",
    ]);
    for (label, fronts) in runs {
        for f in fronts {
            for (from, to, ratio) in thirds(f) {
                w.row(&[
                    csv::text(label),
                    csv::text(&f.load),
                    csv::text(&f.wall),
                    csv::num(from),
                    csv::num(to),
                    csv::num(ratio),
                    csv::num(f.lower_over_upper),
                ]);
            }
        }
    }
    w.finish()
}
