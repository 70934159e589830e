//! Janssen's saturation of the wall pressure in a tall narrow box, and
//! Jaky's K0, from a deposited column of discs
//! (`scenarios/verify/janssen-tall-box.ron`).
//!
//! Janssen (1895): a slice of a column of width `B` between walls that carry
//! friction `mu_w sigma_h` with `sigma_h = K sigma_v` is in equilibrium
//! when `sigma_h(z) = sigma_inf (1 - exp(-z / lambda))`, `sigma_inf = gamma
//! B / (2 mu_w)`, `lambda = B / (2 mu_w K)`, so `K = sigma_inf / (gamma
//! lambda)` whatever the friction actually mobilised at the walls. The
//! fitted K is compared with the ratio `sigma_h / sigma_v` measured inside
//! the column (Love-Weber slices), and the fitted saturation with
//! `gamma B / (2 mu_w)` for the friction the walls actually carry.

use std::path::Path;

use sabo_report::analysis::WallRole;

use crate::case::{Case, Claim, Section, Table, num};
use crate::runs::run_scenario;

/// The scenario, under `scenarios/`.
pub const SCENARIO: &str = "verify/janssen-tall-box.ron";

/// Janssen's profile `sigma_inf (1 - exp(-z / lambda))` fitted to `(z, p)`
/// by least squares: `sigma_inf` in closed form for each `lambda`, `lambda`
/// by a scan and golden-section refinement. Returns `(sigma_inf, lambda,
/// standard errors of both)` from the residuals and the Jacobian.
pub fn fit(points: &[(f64, f64)]) -> Option<(f64, f64, f64, f64)> {
    if points.len() < 3 {
        return None;
    }
    let sigma_for = |lambda: f64| {
        let (mut pg, mut gg) = (0.0, 0.0);
        for &(z, p) in points {
            let g = 1.0 - (-z / lambda).exp();
            pg += p * g;
            gg += g * g;
        }
        pg / gg
    };
    let sse = |lambda: f64| {
        let s = sigma_for(lambda);
        points
            .iter()
            .map(|&(z, p)| (p - s * (1.0 - (-z / lambda).exp())).powi(2))
            .sum::<f64>()
    };
    // Scan lambda over 1 mm to 1 km, then refine the best bracket.
    let grid: Vec<f64> = (0..=120).map(|k| 1e-3 * 10f64.powf(k as f64 / 20.0)).collect();
    let best = (0..grid.len()).min_by(|&a, &b| sse(grid[a]).total_cmp(&sse(grid[b])))?;
    let (mut lo, mut hi) = (grid[best.saturating_sub(1)], grid[(best + 1).min(grid.len() - 1)]);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (x1, x2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
        if sse(x1) < sse(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    let lambda = 0.5 * (lo + hi);
    let sigma = sigma_for(lambda);
    // Covariance s^2 (J^T J)^-1 with J = [g, sigma dg/dlambda].
    let (mut a, mut b, mut c) = (0.0, 0.0, 0.0);
    for &(z, _) in points {
        let e = (-z / lambda).exp();
        let (j0, j1) = (1.0 - e, -sigma * z / (lambda * lambda) * e);
        a += j0 * j0;
        b += j0 * j1;
        c += j1 * j1;
    }
    let s2 = sse(lambda) / (points.len() - 2) as f64;
    let det = a * c - b * b;
    Some((sigma, lambda, (s2 * c / det).sqrt(), (s2 * a / det).sqrt()))
}

/// Mean and standard error of the mean.
fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// The section; the run goes to `out`.
pub fn run(out: &Path) -> Section {
    let mut sec = Section::new(
        "Janssen's tall narrow box and Jaky's K0",
        "scenarios/verify/janssen-tall-box.ron: 700 discs (r = 1.6-2.4 cm) deposited by gravity in a box 0.4 m \
         wide, the paper's material (friction 0.577 between particles and at the walls), run to rest. Janssen's \
         wall pressure sigma_h(z) = sigma_inf (1 - exp(-z/lambda)) is fitted to the side walls' pressure (mean of \
         the two walls, 10 cm bins); then K_Janssen = sigma_inf / (gamma lambda), which holds whatever friction \
         the walls mobilise, is compared with sigma_h / sigma_v measured inside the column (Love-Weber slices, \
         the top and bottom slice left out), and sigma_inf with gamma B / (2 mu_mob), mu_mob the ratio of \
         tangential to normal force the side walls actually carry. Jaky's K0 = 1 - sin(phi), phi = atan(mu), is \
         shown against the measured ratio.",
    );
    let claim = |name: &'static str, checked: &'static str, source: &'static str, why: &'static str| Claim {
        name,
        checked,
        source,
        why,
    };
    let run = match run_scenario(SCENARIO, out) {
        Ok(r) => r,
        Err(e) => {
            sec.cases
                .push(Case::error(claim("run", "the column runs to rest", "-", "-"), &e));
            return sec;
        }
    };
    let a = &run.analysis;
    let sides: Vec<_> = a.walls.iter().filter(|w| w.role == WallRole::Side).collect();
    let h = a.fill.height_m;
    let bins = sides.iter().map(|w| w.profile.len()).min().unwrap_or(0);
    let points: Vec<(f64, f64)> = (0..bins)
        .map(|k| {
            let z = h - sides[0].profile[k].centre_m();
            let p = sides.iter().map(|w| w.profile[k].pressure_pa).sum::<f64>() / sides.len() as f64;
            (z, p)
        })
        .filter(|&(z, _)| z > 0.0)
        .collect();
    let (normal, tangential): (f64, f64) = sides.iter().fold((0.0, 0.0), |s, w| {
        (s.0 + w.normal_force_n, s.1 + w.tangential_force_n.abs())
    });
    let mu_mob = tangential / normal;
    let gamma = a.fill.unit_weight_n_per_m3;
    let width = a.fill.bottom_width_m;
    let ks: Vec<f64> = a
        .stress
        .iter()
        .skip(1)
        .take(a.stress.len().saturating_sub(2))
        .map(|s| s.k_bulk())
        .filter(|k| k.is_finite())
        .collect();
    let (k_meas, k_se) = mean_se(&ks);
    sec.cases.push(Case::holds(
        claim("run", "the column comes to rest", "rest criterion", "-"),
        "rest".into(),
        format!(
            "{:?} at {} s",
            run.summary.run.end_reason,
            num(run.summary.run.simulated_time_s)
        ),
        run.at_rest(),
    ));
    match fit(&points) {
        Some((sigma_inf, lambda, se_s, se_l)) => {
            let k_j = sigma_inf / (gamma * lambda);
            let se_k =
                ((se_s / (gamma * lambda)).powi(2) + (sigma_inf * se_l / (gamma * lambda * lambda)).powi(2)).sqrt();
            sec.cases.push(Case::absolute(
                claim(
                    "Janssen K against measured sigma_h / sigma_v",
                    "K fitted from the wall-pressure saturation",
                    "the mean of the measured slice ratios sigma_xx / sigma_yy",
                    "2 standard errors: of the fit (residuals) and of the slice mean, combined",
                ),
                k_meas,
                k_j,
                2.0 * (se_k * se_k + k_se * k_se).sqrt(),
            ));
            let expected_sat = gamma * width / (2.0 * mu_mob);
            sec.cases.push(Case::absolute(
                claim(
                    "Janssen saturation",
                    "fitted sigma_inf (Pa)",
                    "gamma B / (2 mu_mob), vertical equilibrium of a saturated slice",
                    "2 standard errors of the fitted sigma_inf",
                ),
                expected_sat,
                sigma_inf,
                2.0 * se_s,
            ));
            sec.tables.push(Table {
                caption: "Janssen fit".into(),
                header: ["quantity", "value"].map(String::from).to_vec(),
                rows: vec![
                    vec!["sigma_inf (Pa)".into(), format!("{} +- {}", num(sigma_inf), num(se_s))],
                    vec!["lambda (m)".into(), format!("{} +- {}", num(lambda), num(se_l))],
                    vec![
                        "K_Janssen = sigma_inf / (gamma lambda)".into(),
                        format!("{} +- {}", num(k_j), num(se_k)),
                    ],
                    vec![
                        "measured sigma_h / sigma_v (slice mean)".into(),
                        format!("{} +- {}", num(k_meas), num(k_se)),
                    ],
                    vec!["mobilised wall friction mu_mob".into(), num(mu_mob)],
                    vec!["gamma (N/m^3)".into(), num(gamma)],
                    vec![
                        "fill height H (m), width B (m)".into(),
                        format!("{}, {}", num(h), num(width)),
                    ],
                    vec![
                        "fraction of the weight on the walls".into(),
                        num(tangential / a.fill.weight_n),
                    ],
                ],
            });
            sec.findings.push(format!(
                "The walls mobilise a friction ratio of {} against the material's 0.577: deposited without \
                 any later settlement relative to the walls, most wall contacts stick well inside the Coulomb \
                 limit. Janssen's K = sigma_inf / (gamma lambda) does not need full mobilisation.",
                num(mu_mob)
            ));
        }
        None => sec.cases.push(Case::error(
            claim("Janssen fit", "a profile to fit", "-", "-"),
            "fewer than three pressure bins",
        )),
    }
    let k0 = a.fill.k0_jaky;
    sec.cases.push(Case::relative(
        claim(
            "Jaky's K0",
            "measured sigma_h / sigma_v inside the column",
            "Jaky: K0 = 1 - sin(atan mu)",
            "Jaky's formula is empirical (normally consolidated sands), not an exact solution: 20% is the band \
             laboratory data scatter in about it",
        ),
        k0,
        k_meas,
        0.2,
    ));
    sec.findings.push(
        "Jaky's phi is the friction angle of the assembly, which for discs with interparticle friction 0.577 is \
         not atan(0.577): discs roll, and a deposited packing carries locked-in horizontal stress from its \
         deposition. The comparison is shown as the brief asks; a miss is a finding about that difference, not \
         tuned away."
            .to_string(),
    );
    let mut profile = Table {
        caption: "Side-wall pressure (mean of both walls) and stress slices".into(),
        header: ["depth z (m)", "wall pressure (Pa)"].map(String::from).to_vec(),
        rows: vec![],
    };
    for (z, p) in &points {
        profile.rows.push(vec![num(*z), num(*p)]);
    }
    sec.tables.push(profile);
    sec.figures.extend(run.figure(
        "wall_pressure",
        "Janssen box: side-wall pressure against height, with Jaky's K0 lines",
    ));
    sec.figures
        .extend(run.figure("force_chains", "Janssen box: force chains at rest"));
    sec
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fit recovers the parameters of an exact Janssen profile.
    #[test]
    fn fit_recovers_an_exact_profile() {
        let points: Vec<(f64, f64)> = (1..30)
            .map(|k| {
                let z = 0.1 * k as f64;
                (z, 3e4 * (1.0 - (-z / 0.45).exp()))
            })
            .collect();
        let (s, l, _, _) = fit(&points).unwrap();
        assert!((s - 3e4).abs() < 1e-3 * 3e4, "{s}");
        assert!((l - 0.45).abs() < 1e-3 * 0.45, "{l}");
    }
}
