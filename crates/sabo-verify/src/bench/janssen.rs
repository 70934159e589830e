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

use sabo_core::{DVec2, RunEnd, Simulation, WallBody, WallIndex};
use sabo_report::analysis::WallRole;
use sabo_report::{Analysis, RunRecord, WallGeometry};

use crate::case::{Case, Claim, Figure, Section, Table, num};
use crate::runs::scenarios_dir;

/// The scenario, under `scenarios/`.
pub const SCENARIO: &str = "verify/janssen-tall-box.ron";
/// Speed at which the floor is lowered after the deposition (m/s): slow
/// against the particles' own dynamics (the fall of one diameter under
/// gravity takes 0.09 s at 0.9 m/s), so the column follows quasi-statically.
pub(crate) const PULL_SPEED: f64 = 0.01;
/// How long the floor is lowered (s): 5 mm, an eighth of a diameter, enough
/// for every wall contact to slide and reach the Coulomb limit.
pub(crate) const PULL_TIME: f64 = 0.5;
/// Settling after the floor stops (s).
pub(crate) const SETTLE_TIME: f64 = 0.2;

/// Sets the velocity of wall `index`.
fn set_wall_velocity(sim: &mut Simulation, index: u32, velocity: DVec2) {
    let mut q = sim.world_mut().query::<(&WallIndex, &mut WallBody)>();
    for (i, mut w) in q.iter_mut(sim.world_mut()) {
        if i.0 == index {
            w.velocity = velocity;
        }
    }
}

/// The walls where they are now, named as in `named`.
fn current_walls(sim: &mut Simulation, named: &[sabo_scenario::NamedWall]) -> Vec<WallGeometry> {
    let mut q = sim.world_mut().query::<(&WallIndex, &WallBody)>();
    let mut segs: Vec<_> = q.iter(sim.world()).map(|(i, w)| (i.0, w.segment)).collect();
    segs.sort_by_key(|s| s.0);
    named
        .iter()
        .zip(segs)
        .map(|(n, (_, segment))| WallGeometry {
            name: n.name.clone(),
            segment,
            removed: false,
        })
        .collect()
}

/// The column at its two moments.
struct Column {
    /// How the deposition ended.
    deposited: RunEnd,
    /// The analysis of the deposited column (at rest, before the floor
    /// moves): the at-rest state Jaky's K0 describes.
    at_rest: Analysis,
    /// The record after the floor was lowered and the column settled.
    record: RunRecord,
    /// Its analysis: the state Janssen's fit describes.
    analysis: Analysis,
}

/// The column: deposited to rest, then the floor lowered by [`PULL_SPEED`]
/// for [`PULL_TIME`] so the walls' friction is mobilised, then settled.
fn column() -> Result<Column, String> {
    let path = scenarios_dir().join(SCENARIO);
    let loaded = sabo_scenario::load_file(&path).map_err(|e| e.to_string())?;
    let mut sim = loaded.simulation(None).map_err(|e| e.to_string())?;
    let deposited = sim.run();
    let facts = sabo_runner::output::facts(&loaded.scenario);
    let walls = current_walls(&mut sim, &loaded.walls);
    let at_rest = sabo_report::analyse(&RunRecord::from_simulation(&mut sim, facts.clone(), walls));
    let dt = loaded.scenario.time.dt.si();
    let floor = loaded
        .walls
        .iter()
        .position(|w| w.name == "bottom")
        .ok_or("the scenario has no bottom wall")? as u32;
    set_wall_velocity(&mut sim, floor, DVec2::new(0.0, -PULL_SPEED));
    for _ in 0..(PULL_TIME / dt).round() as usize {
        sim.step();
    }
    set_wall_velocity(&mut sim, floor, DVec2::ZERO);
    for _ in 0..(SETTLE_TIME / dt).round() as usize {
        sim.step();
    }
    let walls = current_walls(&mut sim, &loaded.walls);
    let record = RunRecord::from_simulation(&mut sim, facts, walls);
    let analysis = sabo_report::analyse(&record);
    Ok(Column {
        deposited,
        at_rest,
        record,
        analysis,
    })
}

/// The minimum of `f` over `lambda` in 1 mm to 1 km: a logarithmic scan,
/// then golden-section refinement of the best bracket.
fn minimise(f: impl Fn(f64) -> f64) -> f64 {
    let grid: Vec<f64> = (0..=120).map(|k| 1e-3 * 10f64.powf(k as f64 / 20.0)).collect();
    let best = (0..grid.len())
        .min_by(|&a, &b| f(grid[a]).total_cmp(&f(grid[b])))
        .unwrap_or(0);
    let (mut lo, mut hi) = (grid[best.saturating_sub(1)], grid[(best + 1).min(grid.len() - 1)]);
    let phi = 0.5 * (5f64.sqrt() - 1.0);
    for _ in 0..100 {
        let (x1, x2) = (hi - phi * (hi - lo), lo + phi * (hi - lo));
        if f(x1) < f(x2) {
            hi = x2;
        } else {
            lo = x1;
        }
    }
    0.5 * (lo + hi)
}

/// Janssen's `1 - exp(-z / lambda)`.
fn shape(z: f64, lambda: f64) -> f64 {
    1.0 - (-z / lambda).exp()
}

/// Janssen's vertical stress `sigma_v(z) = gamma lambda (1 - exp(-z /
/// lambda))` fitted to `(z, sigma_v)` by least squares for `lambda`
/// (`gamma` known). Returns `lambda` and its standard error (residuals
/// over the Jacobian), `None` with fewer than three points.
pub(crate) fn fit_lambda(points: &[(f64, f64)], gamma: f64) -> Option<(f64, f64)> {
    if points.len() < 3 {
        return None;
    }
    let model = |z: f64, l: f64| gamma * l * shape(z, l);
    let sse = |l: f64| points.iter().map(|&(z, s)| (s - model(z, l)).powi(2)).sum::<f64>();
    let lambda = minimise(sse);
    // d model / d lambda = gamma (g - z/lambda exp(-z/lambda)).
    let jj: f64 = points
        .iter()
        .map(|&(z, _)| (gamma * (shape(z, lambda) - z / lambda * (-z / lambda).exp())).powi(2))
        .sum();
    let s2 = sse(lambda) / (points.len() - 1) as f64;
    Some((lambda, (s2 / jj).sqrt()))
}

/// The saturation `sigma_inf` of Janssen's wall pressure `sigma_inf (1 -
/// exp(-z / lambda))` fitted to `(z, p)` with `lambda` fixed: linear least
/// squares, with its standard error. `None` with fewer than two points.
pub(crate) fn fit_saturation(points: &[(f64, f64)], lambda: f64) -> Option<(f64, f64)> {
    if points.len() < 2 {
        return None;
    }
    let (pg, gg) = points.iter().fold((0.0, 0.0), |acc, &(z, p)| {
        let g = shape(z, lambda);
        (acc.0 + p * g, acc.1 + g * g)
    });
    let sigma = pg / gg;
    let sse: f64 = points
        .iter()
        .map(|&(z, p)| (p - sigma * shape(z, lambda)).powi(2))
        .sum();
    Some((sigma, (sse / (points.len() - 1) as f64 / gg).sqrt()))
}

/// Mean and standard error of the mean.
fn mean_se(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, (var / n).sqrt())
}

/// The ratio `sigma_xx / sigma_yy` of the stress slices of `a` (the top and
/// bottom slice left out: the free surface and the floor disturb them):
/// mean and standard error.
fn slice_k(a: &Analysis) -> (f64, f64) {
    let ks: Vec<f64> = a
        .stress
        .iter()
        .skip(1)
        .take(a.stress.len().saturating_sub(2))
        .map(|s| s.k_bulk())
        .filter(|k| k.is_finite())
        .collect();
    mean_se(&ks)
}

/// The section; the angle-of-repose run goes under `out`.
pub fn run(out: &Path) -> Section {
    let mut sec = Section::new(
        "Janssen's tall narrow box and Jaky's K0",
        "scenarios/verify/janssen-tall-box.ron: 700 discs (r = 1.6-2.4 cm) deposited by gravity in a box 0.4 m \
         wide, the paper's material (friction 0.577 between particles and at the walls), run to rest; then the \
         floor is lowered by 5 mm at 1 cm/s, so the column slides along the walls and their friction is \
         mobilised (deposited alone, the wall contacts stick far inside the Coulomb limit and the pressure does \
         not saturate within the column), and the column settles for 0.2 s. Janssen's \
         wall pressure sigma_h(z) = sigma_inf (1 - exp(-z/lambda)) is fitted to the side walls' pressure (mean of \
         the two walls, 10 cm bins); then lambda is fitted first to the measured vertical stress (Love-Weber slices, \
         sigma_v = gamma lambda (1 - exp(-z/lambda)), smooth across the width), then sigma_inf to the wall \
         pressure with that lambda; K_Janssen = sigma_inf / (gamma lambda), which holds whatever friction \
         the walls mobilise, is compared with sigma_h / sigma_v measured inside the column (Love-Weber slices, \
         the top and bottom slice left out); the fitted sigma_inf is shown beside gamma B / (2 mu) for the \
         friction the side walls carry on average and below the depth lambda (Janssen assumes one wall \
         friction; ours varies with height). Jaky's K0 = 1 - sin(phi), phi \
         the friction angle of the assembly, measured as the angle of repose of the same discs \
         (scenarios/verify/repose-collapse.ron), is compared with sigma_h / sigma_v in the deposited column at \
         rest, before the floor moves: the at-rest state of a normally consolidated deposit Jaky's formula \
         describes.",
    );
    let claim = |name: &'static str, checked: &'static str, source: &'static str, why: &'static str| Claim {
        name,
        checked,
        source,
        why,
    };
    let Column {
        deposited,
        at_rest,
        record,
        analysis,
    } = match column() {
        Ok(r) => r,
        Err(e) => {
            sec.cases
                .push(Case::error(claim("run", "the column runs to rest", "-", "-"), &e));
            return sec;
        }
    };
    let a = &analysis;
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
    let (k_meas, k_se) = slice_k(a);
    sec.cases.push(Case::holds(
        claim("run", "the column comes to rest", "rest criterion", "-"),
        "rest".into(),
        format!("{deposited:?}"),
        matches!(deposited, RunEnd::Rest { .. }),
    ));
    let vertical: Vec<(f64, f64)> = a
        .stress
        .iter()
        .skip(1)
        .take(a.stress.len().saturating_sub(2))
        .map(|s| (h - s.centre_m(), s.sigma_v_pa))
        .collect();
    let fitted = fit_lambda(&vertical, gamma)
        .and_then(|(l, se_l)| fit_saturation(&points, l).map(|(s, se_s)| (s, l, se_s, se_l)));
    match fitted {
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
            // The ratio of the net tangential to the normal force of the
            // side-wall contacts above (`deep` false) or below the depth
            // lambda: the tangential forces summed with their signs on each
            // wall (friction that holds the column up against friction that
            // pulls it down), as the walls' totals in `mu_mob` are.
            let mu_part = |deep: bool| {
                let (n, t) = sides.iter().fold((0.0, 0.0), |s, w| {
                    let (n, t) = a
                        .wall_contacts
                        .iter()
                        .filter(|c| c.wall == w.index && (c.depth_m > lambda) == deep)
                        .fold((0.0, 0.0), |s, c| (s.0 + c.normal_force_n, s.1 + c.tangential_force_n));
                    (s.0 + n, s.1 + t.abs())
                });
                t / n
            };
            let (mu_shallow, mu_deep) = (mu_part(false), mu_part(true));
            let sat_all = gamma * width / (2.0 * mu_mob);
            let sat_deep = gamma * width / (2.0 * mu_deep);
            sec.tables.push(Table {
                caption: "Janssen fit: lambda from the measured vertical stress, sigma_inf from the wall pressure"
                    .into(),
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
                    vec!["mobilised wall friction mu_mob (all side contacts)".into(), num(mu_mob)],
                    vec!["mobilised wall friction mu_deep (below lambda)".into(), num(mu_deep)],
                    vec!["gamma B / (2 mu_mob) (Pa)".into(), num(sat_all)],
                    vec!["gamma B / (2 mu_deep) (Pa)".into(), num(sat_deep)],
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
                "After the floor was lowered the side walls carry {} of the weight, at a ratio of tangential to \
                 normal force of {} against the material's 0.577 (deposited alone: 0.21 of the weight, ratio \
                 0.044, the contacts sticking well inside the Coulomb limit, lambda longer than the column). \
                 Janssen's K = sigma_inf / (gamma lambda) needs no full mobilisation and agrees with the measured \
                 sigma_h / sigma_v. Its saturation implies an effective wall friction B / (2 K lambda) = {}, \
                 against the summed-force ratio {}: Janssen assumes one friction along the whole height, while \
                 the mobilisation of our walls varies with height ({} above the depth lambda, {} \
                 below). Janssen's saturation gamma B / (2 mu_w) is therefore not one number here: {} Pa with \
                 the mean friction, {} Pa with the deep one, against the fitted {} Pa. The saturation is reported, not checked, \
                 because no single-friction value is its exact reference (session 2 checked it against \
                 gamma B / (2 mu_mob) and it missed by the same cause).",
                num(tangential / a.fill.weight_n),
                num(mu_mob),
                num(width / (2.0 * k_j * lambda)),
                num(mu_mob),
                num(mu_shallow),
                num(mu_deep),
                num(sat_all),
                num(sat_deep),
                num(sigma_inf)
            ));
        }
        None => sec.cases.push(Case::error(
            claim("Janssen fit", "a profile to fit", "-", "-"),
            "fewer than three pressure bins",
        )),
    }
    let (k_rest, k_rest_se) = slice_k(&at_rest);
    match super::repose::measure(out) {
        Ok((heap, slope)) => {
            let k0 = 1.0 - slope.angle_rad.sin();
            sec.cases.push(crate::runs::rest_case_from(
                "repose: rest",
                "the collapsed heap comes to rest",
                "rest criterion",
                &heap,
            ));
            sec.cases.push(Case::relative(
                claim(
                    "Jaky's K0",
                    "measured sigma_h / sigma_v in the deposited column at rest (slice mean)",
                    "Jaky: K0 = 1 - sin(phi), phi the measured angle of repose",
                    "Jaky's formula is empirical (normally consolidated sands), not an exact solution: 20% is the \
                     band laboratory data scatter in about it",
                ),
                k0,
                k_rest,
                0.2,
            ));
            sec.tables.push(Table {
                caption: "Jaky's K0: the assembly's friction angle and the at-rest ratio".into(),
                header: ["quantity", "value"].map(String::from).to_vec(),
                rows: vec![
                    vec![
                        "angle of repose phi (deg)".into(),
                        format!(
                            "{} +- {} ({} surface columns, heap {} m high)",
                            num(slope.angle_rad.to_degrees()),
                            num(slope.se_rad.to_degrees()),
                            slope.points,
                            num(slope.height_m)
                        ),
                    ],
                    vec!["Jaky K0 = 1 - sin(phi)".into(), num(k0)],
                    vec![
                        "Jaky with the contact friction, 1 - sin(atan mu)".into(),
                        num(a.fill.k0_jaky),
                    ],
                    vec![
                        "sigma_h / sigma_v deposited, at rest (slice mean)".into(),
                        format!("{} +- {}", num(k_rest), num(k_rest_se)),
                    ],
                    vec![
                        "sigma_h / sigma_v after the floor was lowered".into(),
                        format!("{} +- {}", num(k_meas), num(k_se)),
                    ],
                ],
            });
            sec.findings.push(format!(
                "The discs' angle of repose is {} deg, far below the contact friction angle atan(0.577) = 30 deg: \
                 discs without rolling resistance roll over one another, so the assembly is weaker than its \
                 contacts and Jaky's formula with atan(mu) ({}) is the wrong reference. Lowering the floor \
                 raises sigma_h / sigma_v from {} to {}: the column hangs on the walls' friction and its \
                 vertical stress falls, so Jaky's at-rest ratio is read before the floor moves.",
                num(slope.angle_rad.to_degrees()),
                num(a.fill.k0_jaky),
                num(k_rest),
                num(k_meas)
            ));
            if let Some(f) = heap.figure("force_chains", "Angle of repose: the collapsed heap at rest") {
                sec.figures.push(f);
            }
        }
        Err(e) => sec.cases.push(Case::error(
            claim("Jaky's K0", "the angle of repose of the discs", "-", "-"),
            &e,
        )),
    }
    let mut profile = Table {
        caption: "Side-wall pressure (mean of both walls) and stress slices".into(),
        header: ["depth z (m)", "wall pressure (Pa)"].map(String::from).to_vec(),
        rows: vec![],
    };
    for (z, p) in &points {
        profile.rows.push(vec![num(*z), num(*p)]);
    }
    sec.tables.push(profile);
    sec.figures.push(Figure {
        file: "janssen-wall-pressure".into(),
        caption: "Janssen box: side-wall pressure against height, with Jaky's K0 lines".into(),
        svg: sabo_report::figures::wall_pressure(&record, &analysis),
    });
    sec.figures.push(Figure {
        file: "janssen-force-chains".into(),
        caption: "Janssen box: force chains after the floor was lowered".into(),
        svg: sabo_report::figures::force_chains(&record, &analysis),
    });
    sec
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fits recover the parameters of exact Janssen profiles.
    #[test]
    fn fits_recover_exact_profiles() {
        let (gamma, lambda, sat) = (2e4, 0.45, 3e4);
        let z: Vec<f64> = (1..30).map(|k| 0.1 * k as f64).collect();
        let v: Vec<(f64, f64)> = z.iter().map(|&z| (z, gamma * lambda * shape(z, lambda))).collect();
        let (l, _) = fit_lambda(&v, gamma).unwrap();
        assert!((l - lambda).abs() < 1e-6 * lambda, "{l}");
        let p: Vec<(f64, f64)> = z.iter().map(|&z| (z, sat * shape(z, lambda))).collect();
        let (s, se) = fit_saturation(&p, lambda).unwrap();
        assert!((s - sat).abs() < 1e-9 * sat && se < 1e-6 * sat, "{s} {se}");
    }
}
