//! The console's account of a finished run (`sabo run`, `sabo resume`,
//! `sabo report`): [`print_report`], and the counted words the commands'
//! lines share (`plural`).

use crate::driver::Report;
use crate::output;

/// `n` and `word`, `word` in the plural unless `n` is 1: `1 particle`,
/// `2 particles`.
pub(crate) fn plural(n: usize, word: &str) -> String {
    if n == 1 {
        format!("1 {word}")
    } else {
        format!("{n} {word}s")
    }
}

/// `n particles`, or `1 particle`.
pub fn particles(n: usize) -> String {
    plural(n, "particle")
}

/// Prints the short account of a finished run to stdout.
pub fn print_report(r: &Report) {
    let s = &r.summary;
    // Without a rest criterion (`rest: None`) the time limit is the end
    // asked for, not a failure to settle (the history then has no
    // thresholds to measure against).
    let no_rest = s
        .convergence
        .as_ref()
        .is_some_and(|c| c.kinetic_energy_over_rest_threshold.is_nan());
    let how = match s.run.end_reason {
        output::EndReason::Rest => "at rest",
        output::EndReason::TimeLimit if no_rest => "at its time limit (no rest criterion: `rest: None`)",
        output::EndReason::TimeLimit => "TIME LIMIT reached before rest",
        output::EndReason::Diverged => "diverged",
        output::EndReason::Interrupted => "interrupted",
    };
    println!(
        "{}: {how} at t = {:.4} s after {} steps ({:.2} s wall, {:.0} steps/s)",
        s.run.scenario, s.run.simulated_time_s, s.run.steps, s.run.wall_time_s, s.run.steps_per_second
    );
    println!("  {}, weight {:.6e} N", particles(s.run.particles), s.weight_n);
    for w in &s.walls {
        if w.status == "removed" {
            println!("  wall {:<8} removed (a stage took it away): no load, no K", w.name);
        } else {
            println!(
                "  wall {:<8} force ({:+.6e}, {:+.6e}) N from {} contacts",
                w.name, w.force_x_n, w.force_y_n, w.contacts
            );
        }
    }
    crate::design_console::print_balance(s);
    crate::design_console::print_design(s);
    if s.run.particles > 1 {
        print_earth_pressure(s);
    } else {
        println!("  no earth-pressure analysis: one particle is not a fill (K, H and sigma_vmax need several)");
    }
    crate::design_console::print_loaded(s);
    for w in s.diagnostics.warnings.iter().chain(&s.warnings) {
        println!("  warning: {w}");
    }
    println!("  results: {}", r.dir.display());
}

/// Prints the fill and each side wall's K: eq. 23's height reading (the
/// paper's) and depth reading, mean and median, the aggregate, and K
/// against the measured vertical stress.
fn print_earth_pressure(s: &output::Summary) {
    println!(
        "  fill height H = {:.4} m, sigma_vmax = {:.4e} Pa (bottom load / width; {:.4e} Pa without wall friction)",
        s.fill.height_m, s.fill.sigma_vmax_pa, s.fill.geostatic_sigma_v_bottom_pa
    );
    for w in &s.walls {
        if let Some(k) = &w.earth_pressure_coefficient {
            if k.depth.count == 0 && k.height.count == 0 {
                println!("  wall {:<8} no contacts: no K", w.name);
            } else if crate::design_console::pushed(s, &w.name) {
                // Not the fill's K: the load's pressure reaches this wall.
                print_k(
                    &format!("wall {:<8} (pushed by a load, pressure ratio not K)", w.name),
                    k,
                    k.depth.count,
                );
            } else {
                print_k(&format!("wall {:<8}", w.name), k, k.depth.count);
            }
        }
    }
    if let Some(sides) = &s.earth_pressure_coefficient_sides
        && sides.walls > 1
    {
        print_k(&format!("{:<13}", "side walls"), &sides.k, sides.k.depth.count);
    }
    let r = &s.reference;
    println!(
        "  reference: K0 (Jaky) {:.3}, Ka Rankine {:.3}, Ka Coulomb {:.3}, Kp Rankine {:.3}; phi = {:.1} deg ({}), \
         delta = {:.1} deg ({})",
        r.k0_jaky,
        r.ka_rankine,
        r.ka_coulomb,
        r.kp_rankine,
        r.friction_angle_deg,
        r.friction_angle_source,
        r.wall_friction_angle_deg,
        r.wall_friction_source
    );
}

/// One line of K: `label K mean/median: height reading m/m, depth reading
/// m/m; aggregate a; against measured sigma_v m (n particles)`.
fn print_k(label: &str, k: &sabo_report::summary::EarthPressureCoefficient, n: usize) {
    println!(
        "  {label} K mean/median: height reading {:.3}/{:.3}, depth reading {:.3}/{:.3}; aggregate {:.3}; \
         against measured sigma_v {:.3} ({})",
        k.height.mean,
        k.height.median,
        k.depth.mean,
        k.depth.median,
        k.aggregate,
        k.measured_sigma_v.mean,
        particles(n)
    );
}
