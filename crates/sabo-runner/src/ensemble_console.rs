//! The console of an ensemble: its statistics over the seeds, printed at
//! the end of `sabo run --seeds` and of a sweep of kind ensemble (shared by
//! [`crate::ensemble`] and [`crate::sweep`]).

use sabo_sweep::Sweep;
use sabo_sweep::ensemble::{EnsembleSummary, SIDES, summarise};

/// Prints the ensemble's statistics: K of the side walls pooled and per
/// wall in both readings of eq. 23 and the aggregate (mean +- standard
/// error over the seeds), each wall's thrust, its height and the moment
/// about its foot, the balance with the loads, the front wall's pressure
/// and thrust per back pressure, and the warnings.
pub(crate) fn print_statistics(sweep: &Sweep, out: &std::path::Path) {
    let e = summarise(sweep, out);
    println!(
        "ensemble {}: {} members, {} finished ({} at rest); statistics over the seeds, mean +- standard error",
        e.ensemble,
        e.members.len(),
        e.finished,
        e.at_rest
    );
    let readings = [
        (
            "k_height_mean",
            "K, height reading (eq. 23 as the paper writes it), mean",
        ),
        ("k_height_median", "K, height reading, median"),
        ("k_depth_mean", "K, depth reading (z = H - h), mean"),
        ("k_depth_median", "K, depth reading, median"),
        ("k_aggregate", "K, aggregate sum P_h / (sigma_vmax H t / 2)"),
    ];
    let mut walls: Vec<String> = Vec::new();
    for q in &e.quantities {
        if q.quantity == "normal_force_n" && !walls.contains(&q.wall) {
            walls.push(q.wall.clone());
        }
    }
    let with_k: Vec<String> = std::iter::once(SIDES.to_string())
        .chain(walls.iter().cloned())
        .filter(|w| e.get("k_aggregate", w).is_some())
        .collect();
    // A front wall of a pressure load: its ratios are the load's pressure
    // over the fill's vertical stress, not the fill's K.
    let pushed = |w: &str| e.get("front_thrust_over_p", w).is_some();
    for w in &with_k {
        let title = if w == SIDES {
            "side walls pooled".to_string()
        } else if pushed(w) {
            format!("wall {w} (pushed by a load: pressure ratios, not K)")
        } else {
            format!("wall {w}")
        };
        println!("  {title}:");
        for (q, label) in readings {
            if let Some(s) = spread(&e, q, w, 3) {
                println!("    {label}: {s}");
            }
        }
    }
    for w in &walls {
        // A wall a stage removed has no design quantities: left out.
        let Some(thrust) = spread(&e, "thrust_n_per_m", w, 0) else {
            continue;
        };
        // Floors have no height of application (all values undefined).
        let height = e
            .get("height_of_application_m", w)
            .filter(|q| q.stats.n > 0)
            .and_then(|_| spread(&e, "height_of_application_m", w, 4));
        let moment = spread(&e, "moment_about_foot_n_m_per_m", w, 0).unwrap_or_default();
        match height {
            Some(h) => {
                println!("  wall {w}: thrust (N/m) {thrust} at h (m) {h}, moment about the foot (N m/m) {moment}")
            }
            None => println!("  wall {w}: thrust (N/m) {thrust}, moment about the foot (N m/m) {moment}"),
        }
    }
    if let (Some(x), Some(y)) = (spread(&e, "balance_x", "", 6), spread(&e, "balance_y", "", 6)) {
        println!("  balance with the loads (/ W): x {x}, y {y}");
    }
    for q in e.quantities.iter().filter(|q| q.quantity == "front_lower_over_upper") {
        let w = &q.wall;
        for (quantity, label) in [
            ("front_mean_over_p", "mean pressure / p"),
            ("front_lower_over_upper", "lower third / upper third"),
            ("front_thrust_over_p", "thrust / (p t) (m)"),
            ("front_height_of_application_m", "thrust's height (m)"),
            ("front_moment_over_p", "moment / (p t) (m^2)"),
            ("front_thrust_over_applied", "thrust / applied force"),
        ] {
            if let Some(s) = spread(&e, quantity, w, 3) {
                println!("  front wall {w}: {label} {s}");
            }
        }
    }
    for warning in &e.warnings {
        println!("  warning: {warning}");
    }
    println!(
        "  statistics: {}",
        out.join(sabo_sweep::ensemble::ENSEMBLE_CSV).display()
    );
}

/// `mean +- se (sd s, median m, 5-95 % lo-hi, n)` of a quantity.
fn spread(e: &EnsembleSummary, quantity: &str, wall: &str, digits: usize) -> Option<String> {
    let q = e.get(quantity, wall)?;
    let s = &q.stats;
    let f = |v: f64| {
        if v.is_finite() {
            format!("{v:.digits$}")
        } else {
            "-".into()
        }
    };
    Some(format!(
        "{} +- {} (sd {}, median {}, 5-95 % {} to {}, n = {})",
        f(s.mean),
        f(s.se),
        f(s.sd),
        f(s.median),
        f(s.p05),
        f(s.p95),
        s.n
    ))
}
