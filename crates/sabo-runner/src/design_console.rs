//! The console lines of a finished run that a frame designer reads
//! (crates/sabo-report/src/design.rs defines the numbers): the balance
//! with every applied load, each wall's thrust, its height, the moment
//! about its foot and the shear, and, under a back pressure, the front
//! wall's pressure and thrust per back pressure and the horizontal
//! equilibrium.

use crate::output::Summary;

/// Whether the wall `name` is a front wall of a pressure load (the load
/// pushes the fill against it): its K-like ratios are not the fill's K.
pub fn pushed(s: &Summary, name: &str) -> bool {
    s.front_pressure.iter().any(|f| f.wall == name)
}

/// The balance line: walls + loads + weight, in x and y, over the weight
/// (and over the applied load, with loads).
pub(crate) fn print_balance(s: &Summary) {
    let b = &s.balance;
    if b.over_applied.is_finite() {
        println!(
            "  balance (wall forces = loads + weight): x {:+.3e} W, y {:+.3e} W; |residual| / |load| = {:.3e} \
             (loads ({:+.6e}, {:+.6e}) N)",
            b.x_over_weight, b.y_over_weight, b.over_applied, b.applied_x_n, b.applied_y_n
        );
    } else {
        println!(
            "  balance (wall forces = weight): sum Fx / W = {:+.3e}, (-sum Fy - W) / W = {:+.3e}",
            b.x_over_weight, b.y_over_weight
        );
    }
}

/// One line on a stage's results: its balance with the loads and its
/// analysis's warnings, for the log.
pub(crate) fn stage_line(s: &Summary) -> String {
    let b = &s.balance;
    let mut line = format!(
        "balance with the loads x {:+.3e} W, y {:+.3e} W",
        b.x_over_weight, b.y_over_weight
    );
    for w in &s.warnings {
        line.push_str("; warning: ");
        line.push_str(w);
    }
    line
}

/// Each wall's design quantities, per metre of thickness.
pub(crate) fn print_design(s: &Summary) {
    let h = s.fill.height_m;
    for w in &s.walls {
        let Some(d) = &w.design else { continue };
        if d.thrust_n == 0.0 {
            continue;
        }
        let at = if d.height_of_application_m.is_finite() {
            format!(
                "at h = {:.4} m ({:.3} H) above its foot",
                d.height_of_application_m,
                d.height_of_application_m / h
            )
        } else {
            format!("at {:.4} m from its foot", d.position_m)
        };
        println!(
            "  wall {:<8} thrust P = {:.4e} N/m {at}, moment about the foot M = {:.4e} N m/m, shear {:+.4e} N/m",
            w.name, d.thrust_n_per_m, d.moment_about_foot_n_m_per_m, d.shear_n_per_m
        );
    }
}

/// Under a pressure load: each front wall's pressure and thrust per back
/// pressure, and the horizontal equilibrium.
pub(crate) fn print_loaded(s: &Summary) {
    for f in &s.front_pressure {
        println!(
            "  front wall {} under {} (p = {:.4e} Pa): mean pressure / p = {:.3}, thirds lower/middle/upper / p = \
             {:.3}/{:.3}/{:.3}",
            f.wall,
            f.load,
            f.back_pressure_pa,
            f.mean_over_back_pressure,
            f.lower_third_pa / f.back_pressure_pa,
            f.middle_third_pa / f.back_pressure_pa,
            f.upper_third_pa / f.back_pressure_pa
        );
        println!(
            "    per back pressure: P / (p t) = {:.4} m at h = {:.4} m, M / (p t) = {:.4} m^2; P / applied force = {:.3}",
            f.thrust_per_back_pressure_m,
            f.height_of_application_m,
            f.moment_per_back_pressure_m2,
            f.thrust_over_applied
        );
    }
    if let Some(eq) = &s.horizontal_equilibrium {
        let shares: Vec<String> = eq
            .walls
            .iter()
            .filter(|w| w.force_x_n != 0.0)
            .map(|w| format!("{} {:.3}", w.wall, w.share))
            .collect();
        println!(
            "  horizontal equilibrium: applied {:+.6e} N; shares of the walls {}; (applied - walls) / applied = {:+.3e}",
            eq.applied_x_n,
            shares.join(", "),
            eq.residual_over_applied
        );
    }
    if s.fill.surcharge_pa > 0.0 {
        println!(
            "  surcharge q = {:.4e} Pa on the fill top (loads pushing down): K's depth reading uses q + (sigma_vmax - \
             q) z / H, the aggregate (q + sigma_vmax) H t / 2",
            s.fill.surcharge_pa
        );
    }
}
