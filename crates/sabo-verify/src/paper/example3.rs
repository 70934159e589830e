//! The paper's Example 3 (section 3 (3), Fig. 8): patterns A-E in a rigid
//! frame; after the fill settles, the back wall is replaced by the back
//! storage sand pressure on the back-side particles (the scenarios'
//! second stage), its loaded range fixed at the fill height when it
//! switches on. Each pattern is an ensemble over seeds, at each back
//! pressure `p` of the plan.
//!
//! Claims (paper section 3 (3) and Fig. 8 text): the front-wall pressure
//! per back pressure is triangular (larger at the bottom) for A, B, D; for
//! C the contact force is larger at the upper part of the front wall; E's
//! is uniform with height; the front walls of A, B, D carry less than
//! those of C and E. The paper gives no value of `p`, and the profile's
//! shape depends on it, so each claim is judged at every `p` of the plan
//! (stated as `p / (gamma H)` too). D and E are inclined ellipses whose
//! sense the text does not fix: ours rise towards the front (D, +45 deg)
//! and towards the back (E, -45 deg); the claims are also judged with the
//! two swapped. Pass rule (docs/verification.md): a claim holds when it is
//! true in at least 80 % of the seeds, member by member.

use std::path::Path;

use sabo_report::analysis::{Analysis, WallRole};
use sabo_report::figures::ensemble::{Band, BandBin, band_chart};

use crate::case::{Claim, Figure, Section, Table, num};
use crate::runs::{
    Ensemble, EnsembleInput, FinishedRun, SEEDS, ensemble_rest_case, read_finished, run_ensembles, share, share_case,
};

/// The patterns: letter, scenario file, what it is.
pub(crate) const PATTERNS: [(&str, &str, &str); 5] = [
    ("A", "example3-pattern-a.ron", "flat, square rows"),
    ("B", "example3-pattern-b.ron", "flat, staggered"),
    ("C", "example3-pattern-c.ron", "upright, square rows"),
    ("D", "example3-pattern-d.ron", "+45 deg, square rows"),
    ("E", "example3-pattern-e.ron", "-45 deg, square rows"),
];

/// The back pressure of the scenario files (kPa), replaced for the other
/// pressures of a plan.
pub(crate) const FILE_PRESSURE_KPA: f64 = 10.0;

/// The back pressures of the verification's full run (kPa): one, the
/// declared subset that fits CI (docs/verification.md).
pub(crate) const FULL_PRESSURES_KPA: [f64; 1] = [10.0];

/// The back pressures of the study (`cargo xtask verify --study`, kPa).
pub(crate) const STUDY_PRESSURES_KPA: [f64; 3] = [3.0, 10.0, 30.0];

/// `lower third / upper third` of a profile that grows linearly from zero
/// at the top (a triangle): the thirds' means are 5/6 and 1/6 of the
/// bottom value.
pub(crate) const TRIANGLE_RATIO: f64 = 5.0;

/// The dividing ratio between "uniform" (1) and "triangular"
/// (`TRIANGLE_RATIO`): their geometric mean, `sqrt 5 = 2.24`. A profile
/// is triangular above it and near uniform between its inverse and it.
pub fn divide() -> f64 {
    TRIANGLE_RATIO.sqrt()
}

/// The readings of D and E: name, the pattern file whose runs are D, the
/// one whose runs are E.
const READINGS: [(&str, &str, &str); 2] = [
    ("D = +45 deg, E = -45 deg", "D", "E"),
    ("D = -45 deg, E = +45 deg", "E", "D"),
];

/// A back pressure in kPa as written in names: `10`, `3`, `0.5`.
fn kpa(p: f64) -> String {
    format!("{p}")
}

/// The scenario text of a pattern file at the back pressure `p_kpa`.
fn at_pressure(source: &str, p_kpa: f64) -> Result<String, String> {
    let from = format!("pressure: \"{FILE_PRESSURE_KPA} kPa\"");
    if source.matches(&from).count() != 1 {
        return Err(format!("the scenario does not hold `{from}` once"));
    }
    Ok(source.replace(&from, &format!("pressure: \"{p_kpa} kPa\"")))
}

/// The front wall's index in a run's analysis: the side wall the fill
/// pushes towards +x (the right wall: the back pressure acts on the left).
fn front_wall(a: &Analysis) -> Option<usize> {
    a.walls
        .iter()
        .filter(|w| w.role == WallRole::Side && !w.name.is_empty())
        .max_by(|x, y| x.force.x.total_cmp(&y.force.x))
        .map(|w| w.index)
}

/// The member's front-wall `lower third / upper third` and its mean
/// pressure per back pressure.
fn thirds(run: &FinishedRun) -> Option<(f64, f64)> {
    let f = run.summary.front_pressure.first()?;
    Some((f.lower_over_upper, f.mean_over_back_pressure))
}

/// One pattern at one pressure: the ensemble and each member's at-rest
/// analysis (end of the first stage).
struct Case3 {
    letter: &'static str,
    p_kpa: f64,
    ensemble: Ensemble,
    at_rest: Vec<Option<Analysis>>,
}

impl Case3 {
    /// Each member's front-wall force per unit height and thickness in
    /// bins of `bin` up to `top`, over `p`, minus the at-rest profile over
    /// `p` when `increment`.
    fn profiles(&self, bin: f64, top: f64, increment: bool) -> Vec<Vec<f64>> {
        let p = self.p_kpa * 1e3;
        let n = ((top / bin).ceil() as usize).max(1);
        let bins = |a: &Analysis| {
            let mut v = vec![0.0; n];
            if let Some(w) = front_wall(a) {
                let t = a.fill.thickness_m;
                for c in a.wall_contacts.iter().filter(|c| c.wall == w) {
                    let k = ((c.height_m / bin).floor().max(0.0) as usize).min(n - 1);
                    v[k] += c.normal_force_n / (bin * t) / p;
                }
            }
            v
        };
        self.ensemble
            .members
            .iter()
            .zip(&self.at_rest)
            .map(|(m, rest)| {
                let mut v = bins(&m.analysis);
                if increment {
                    match rest {
                        Some(r) => {
                            for (x, y) in v.iter_mut().zip(bins(r)) {
                                *x -= y;
                            }
                        }
                        None => v.iter_mut().for_each(|x| *x = f64::NAN),
                    }
                }
                v
            })
            .collect()
    }

    /// The member's `lower / upper` third of the increment over the
    /// at-rest front-wall profile.
    fn increment_ratio(&self, k: usize) -> f64 {
        let (Some(m), Some(Some(rest))) = (self.ensemble.members.get(k), self.at_rest.get(k)) else {
            return f64::NAN;
        };
        let h = m.analysis.fill.height_m;
        let third = |a: &Analysis, j: usize| {
            front_wall(a).map_or(0.0, |w| {
                a.wall_contacts
                    .iter()
                    .filter(|c| c.wall == w && ((c.height_m / h * 3.0).floor().clamp(0.0, 2.0) as usize) == j)
                    .map(|c| c.normal_force_n)
                    .sum::<f64>()
            })
        };
        let lower = third(&m.analysis, 0) - third(rest, 0);
        let upper = third(&m.analysis, 2) - third(rest, 2);
        lower / upper
    }
}

/// Mean and sample standard deviation of the finite values (the
/// ensembles' own statistics).
fn mean(v: impl Iterator<Item = f64>) -> (f64, f64) {
    let s = sabo_sweep::ensemble::SeedStats::of(v);
    (s.mean, s.sd)
}

/// The section; runs go under `runs/example3/`; at the back pressures
/// `pressures` (kPa).
pub fn run(runs: &Path, pressures: &[f64]) -> Section {
    let split = divide();
    let mut sec = Section::new(
        "Example 3: back pressure on the fill",
        &format!(
            "scenarios/example3-*.ron: 179 2:1 ellipses in the frame of Example 1 in five patterns of arrangement \
             and angle (ours; the paper's Fig. 8a is not in its text): A flat in square rows, B flat staggered, C \
             upright, D inclined +45 deg (rising towards the front), E -45 deg, in two stages: the fill settles \
             with all walls, then the back (left) wall is replaced by a uniform back pressure p on the back-side \
             particles up to the fill height at that moment (the storage sand's height, fixed), ramped over 1 s, \
             to rest again. Every pattern is an ensemble of {SEEDS} seeds at each p of this run: {} kPa. Fig. \
             8c's claims are checked on the front (right) wall's pressure per back pressure in thirds of the fill \
             height: the lower third over the upper third is 5 for a triangle from zero at the top and 1 for a \
             uniform profile; their geometric mean sqrt 5 = 2.24 divides the two. Pass rule (docs/verification.md, \
             fixed before the results): a claim holds at a p when it is true in at least 80 % of the seeds, member \
             by member. The paper does not fix D's and E's sense of inclination; the claims are judged with ours \
             and with the two swapped.",
            pressures.iter().map(|p| kpa(*p)).collect::<Vec<_>>().join(", ")
        ),
    );
    let mut inputs = Vec::new();
    let mut keys = Vec::new();
    for &p in pressures {
        for (letter, file, what) in PATTERNS {
            let label = format!("{letter} ({what}), p = {} kPa", kpa(p));
            let input = EnsembleInput::file(&label, file).and_then(|mut i| {
                i.source = at_pressure(&i.source, p)?;
                i.folder = format!("{}-p{}kPa", i.folder, kpa(p));
                Ok(i)
            });
            match input {
                Ok(i) => {
                    inputs.push(i);
                    keys.push((letter, p));
                }
                Err(e) => sec.cases.push(crate::case::Case::error(
                    Claim {
                        name: &label,
                        checked: "the scenario reads",
                        source: "-",
                        why: "-",
                    },
                    &e,
                )),
            }
        }
    }
    let done = run_ensembles(&mut sec, &inputs, SEEDS, &runs.join("example3"));
    let cases: Vec<Case3> = done
        .into_iter()
        .filter_map(|e| {
            let (letter, p) = keys[inputs.iter().position(|i| i.label == e.label)?];
            let at_rest = e
                .members
                .iter()
                .map(|m| {
                    let stage = m.summary.stages.first()?;
                    read_finished(&m.name, &m.dir.join(&stage.folder))
                        .ok()
                        .map(|r| r.analysis)
                })
                .collect();
            Some(Case3 {
                letter,
                p_kpa: p,
                ensemble: e,
                at_rest,
            })
        })
        .collect();
    for &p in pressures {
        pressure_cases(&mut sec, &cases, p, split);
    }
    study_table(&mut sec, &cases, pressures);
    sec
}

/// The claims, table and figures at one back pressure `p` (kPa).
fn pressure_cases(sec: &mut Section, cases: &[Case3], p: f64, split: f64) {
    let get = |l: &str| cases.iter().find(|c| c.letter == l && c.p_kpa == p);
    let n = cases
        .iter()
        .filter(|c| c.p_kpa == p)
        .map(|c| c.ensemble.members.len())
        .min()
        .unwrap_or(0);
    // A claim about one pattern counts its own members; one that compares
    // patterns, the k-th finished member of each, as many as the smallest
    // ensemble has.
    let members = |c: Option<&Case3>| c.map_or(0, |c| c.ensemble.members.len());
    let ratio = |c: Option<&Case3>, k: usize| c?.ensemble.members.get(k).and_then(thirds).map(|t| t.0);
    let front = |c: Option<&Case3>, k: usize| c?.ensemble.members.get(k).and_then(thirds).map(|t| t.1);
    let p_text = format!("{} kPa", kpa(p));
    let why = "sqrt 5 = 2.24, the geometric mean of a triangle's 5 and a uniform profile's 1";
    let mut table = Table {
        caption: format!(
            "Front wall per back pressure at p = {p_text} (thirds of the fill height), mean +- sd over the seeds"
        ),
        header: [
            "pattern",
            "at rest",
            "p / (gamma H)",
            "mean / p",
            "lower third / p",
            "middle third / p",
            "upper third / p",
            "lower / upper",
            "increment over at rest: lower / upper",
            "applied / (p H t)",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![],
    };
    for c in cases.iter().filter(|c| c.p_kpa == p) {
        let e = &c.ensemble;
        sec.cases.push(ensemble_rest_case(e));
        // Walls + back pressure + weight = 0 at rest, every member: never
        // excused. At rest the rest criterion bounds the particles'
        // unbalanced force by 1e-4 of the weight; a member still moving
        // (its time limit came first: the rest case above says so) is
        // bounded by its own unbalanced force sum |F_i|, which the balance's
        // residual, -sum F_i, can never exceed without a lost force.
        let residual = |m: &crate::runs::FinishedRun| {
            let b = &m.summary.balance;
            b.x_over_weight.abs().max(b.y_over_weight.abs())
        };
        let worst = |v: &mut dyn Iterator<Item = f64>| {
            v.fold(0.0, |a: f64, b| if b.is_nan() { f64::INFINITY } else { a.max(b) })
        };
        let at_rest = || {
            e.members
                .iter()
                .filter(|m| m.summary.run.end_reason == sabo_report::EndReason::Rest)
        };
        sec.cases.push(crate::case::Case::absolute(
            Claim {
                name: &format!("{}: balance with the back pressure", e.label),
                checked: "largest over the seeds at rest of |sum of wall forces - back pressure's force + weight| / \
                          weight, x and y",
                source: "statics: zero at rest",
                why: "rest bounds the unbalanced force by 1e-4 of the weight; 1e-3 leaves room for the seeds",
            },
            0.0,
            worst(&mut at_rest().map(residual)),
            1e-3,
        ));
        let ratio = worst(
            &mut e
                .members
                .iter()
                .map(|m| residual(m) / m.summary.diagnostics.unbalanced_force_over_weight),
        );
        sec.cases.push(crate::case::Case::holds(
            Claim {
                name: &format!("{}: balance within the unbalanced force", e.label),
                checked: "every seed, at rest or not: the balance's residual over the particles' unbalanced force \
                          sum |F_i| (both over the weight)",
                source: "statics: the residual is -sum F_i",
                why: "no force lost from the account; 1 + 1e-9 for round-off",
            },
            "<= 1".to_string(),
            format!("{ratio:.4}"),
            ratio <= 1.0 + 1e-9,
        ));
        let f = |q: &str| crate::runs::spread(&e.stat(q, &front_name(e)));
        let pg = mean(
            e.members
                .iter()
                .map(|m| p * 1e3 / (m.analysis.fill.unit_weight_n_per_m3 * m.analysis.fill.height_m)),
        );
        let inc = mean((0..e.members.len()).map(|k| c.increment_ratio(k)));
        let applied = mean(e.members.iter().zip(&c.at_rest).map(|(m, rest)| {
            let h = rest.as_ref().map_or(f64::NAN, |r| r.fill.height_m);
            let fx: f64 = m.summary.loads.iter().map(|l| l.force_x_n).sum();
            fx.abs() / (p * 1e3 * h * m.analysis.fill.thickness_m)
        }));
        table.rows.push(vec![
            e.label.clone(),
            format!("{} / {}", e.at_rest(), e.stats.members.len()),
            num(pg.0),
            f("front_mean_over_p"),
            f("front_lower_over_p"),
            f("front_middle_over_p"),
            f("front_upper_over_p"),
            f("front_lower_over_upper"),
            format!("{} +- {}", num(inc.0), num(inc.1)),
            format!("{} +- {}", num(applied.0), num(applied.1)),
        ]);
    }
    sec.tables.push(table);
    let triangular = |sec: &mut Section, name: &str, c: Option<&Case3>, source: &str| {
        sec.cases.push(share_case(
            Claim {
                name,
                checked: "front wall: lower third over upper third, each seed",
                source,
                why,
            },
            format!(">= {}", num(split)),
            c.map_or("-".into(), |c| {
                format!(
                    "mean {}",
                    num(c.ensemble.stat("front_lower_over_upper", &front_name(&c.ensemble)).mean)
                )
            }),
            share(members(c), |k| ratio(c, k).map(|r| r >= split)),
        ));
    };
    for l in ["A", "B"] {
        triangular(
            sec,
            &format!("{l}: triangular ({p_text})"),
            get(l),
            "paper Fig. 8c text: triangular for A, B, D",
        );
    }
    let c = get("C");
    sec.cases.push(share_case(
        Claim {
            name: &format!("C: larger at the upper part ({p_text})"),
            checked: "front wall: upper third above lower third, each seed",
            source: "paper section 3 (3): for C the contact force is larger at the upper part of the front wall",
            why: "-",
        },
        "lower / upper < 1".into(),
        c.map_or("-".into(), |c| {
            format!(
                "mean {}",
                num(c.ensemble.stat("front_lower_over_upper", &front_name(&c.ensemble)).mean)
            )
        }),
        share(members(c), |k| ratio(c, k).map(|r| r < 1.0)),
    ));
    for (reading, d_file, e_file) in READINGS {
        let (d, e) = (get(d_file), get(e_file));
        triangular(
            sec,
            &format!("D: triangular ({p_text}, {reading})"),
            d,
            "paper Fig. 8c text: triangular for A, B, D",
        );
        sec.cases.push(share_case(
            Claim {
                name: &format!("E: uniform ({p_text}, {reading})"),
                checked: "front wall: lower third over upper third, each seed",
                source: "paper Fig. 8 text: uniform at each height for E",
                why,
            },
            format!("in [{}, {}]", num(1.0 / split), num(split)),
            e.map_or("-".into(), |c| {
                format!(
                    "mean {}",
                    num(c.ensemble.stat("front_lower_over_upper", &front_name(&c.ensemble)).mean)
                )
            }),
            share(members(e), |k| ratio(e, k).map(|r| (1.0 / split..=split).contains(&r))),
        ));
        let (a, b, cc) = (get("A"), get("B"), get("C"));
        let m = |c: Option<&Case3>| {
            c.map_or(f64::NAN, |c| {
                c.ensemble.stat("front_mean_over_p", &front_name(&c.ensemble)).mean
            })
        };
        sec.cases.push(share_case(
            Claim {
                name: &format!("A, B, D press less than C, E ({p_text}, {reading})"),
                checked: "front wall mean pressure per back pressure, each seed: max(A, B, D) < min(C, E)",
                source: "paper section 3 (3): A, B, D smaller than C and E",
                why: "-",
            },
            "max(A, B, D) < min(C, E)".into(),
            format!(
                "means A {}, B {}, C {}, D {}, E {}",
                num(m(a)),
                num(m(b)),
                num(m(cc)),
                num(m(d)),
                num(m(e))
            ),
            share(n, |k| {
                let low = front(a, k)?.max(front(b, k)?).max(front(d, k)?);
                let high = front(cc, k)?.min(front(e, k)?);
                Some(low < high)
            }),
        ));
    }
    figures_at(sec, cases, p);
}

/// The name of the front wall in an ensemble's statistics (the wall of
/// its front-pressure quantities).
fn front_name(e: &Ensemble) -> String {
    e.stats
        .quantities
        .iter()
        .find(|q| q.quantity == "front_mean_over_p")
        .map_or_else(|| "right".into(), |q| q.wall.clone())
}

/// Fig. 8 (c) over seeds at `p`: every pattern's front-wall pressure per
/// back pressure as a band, and its increment over the at-rest profile.
fn figures_at(sec: &mut Section, cases: &[Case3], p: f64) {
    let at_p: Vec<&Case3> = cases.iter().filter(|c| c.p_kpa == p).collect();
    let Some(bin) = at_p
        .iter()
        .flat_map(|c| c.ensemble.members.first())
        .map(|m| m.analysis.fill.pressure_bin_m)
        .next()
    else {
        return;
    };
    let top = at_p
        .iter()
        .flat_map(|c| c.ensemble.members.iter())
        .map(|m| m.analysis.fill.height_m)
        .fold(0.0, f64::max);
    for (increment, stem, what) in [
        (false, "front-pressure", "front-wall pressure per back pressure"),
        (
            true,
            "front-increment",
            "front-wall pressure increment over the at-rest profile, per back pressure",
        ),
    ] {
        let bands: Vec<Band> = at_p
            .iter()
            .map(|c| {
                let profiles = c.profiles(bin, top, increment);
                let n = ((top / bin).ceil() as usize).max(1);
                Band {
                    label: format!("pattern {}", c.letter),
                    bins: (0..n)
                        .map(|k| {
                            let (m, sd) = mean(profiles.iter().map(|v| v[k]));
                            BandBin {
                                from_m: k as f64 * bin,
                                to_m: (k + 1) as f64 * bin,
                                mean: m,
                                sd,
                            }
                        })
                        .collect(),
                }
            })
            .collect();
        sec.figures.push(Figure {
            file: format!("example3-{stem}-p{}kPa", kpa(p)),
            caption: format!(
                "Example 3 at p = {} kPa: {what} against height, every pattern, mean +- sd over {SEEDS} seeds (paper \
                 Fig. 8c)",
                kpa(p)
            ),
            svg: band_chart(
                &format!("Example 3, p = {} kPa: {what}", kpa(p)),
                &format!("{SEEDS} seeds per pattern, bins of {} m", num(bin)),
                "pressure / p",
                1.0,
                &bands,
            ),
        });
    }
    for c in &at_p {
        if let Some(first) = c.ensemble.members.first() {
            sec.figures.extend(first.figure(
                "force_chains",
                &format!(
                    "Example 3, pattern {} at p = {} kPa, first seed: force chains under the back pressure (paper \
                     Fig. 8b)",
                    c.letter,
                    kpa(p)
                ),
            ));
        }
    }
}

/// The study's summary: each pattern's front-wall lower / upper third at
/// every p, mean +- sd over the seeds, beside p / (gamma H).
fn study_table(sec: &mut Section, cases: &[Case3], pressures: &[f64]) {
    let mut header = vec!["pattern".to_string()];
    for p in pressures {
        header.push(format!("lower / upper at {} kPa", kpa(*p)));
    }
    let mut table = Table {
        caption: "Front wall: lower third over upper third at each back pressure (mean +- sd over the seeds; 5 is a \
                  triangle from zero at the top, 1 uniform)"
            .into(),
        header,
        rows: vec![],
    };
    for (letter, _, what) in PATTERNS {
        let mut row = vec![format!("{letter} ({what})")];
        for &p in pressures {
            row.push(
                cases
                    .iter()
                    .find(|c| c.letter == letter && c.p_kpa == p)
                    .map_or("-".into(), |c| {
                        crate::runs::spread(&c.ensemble.stat("front_lower_over_upper", &front_name(&c.ensemble)))
                    }),
            );
        }
        table.rows.push(row);
    }
    sec.tables.push(table);
    // At which p each claim holds: the claims' cases, their pressure taken
    // out of the name.
    let mut claims: Vec<(String, Vec<String>)> = Vec::new();
    for c in &sec.cases {
        for (k, &p) in pressures.iter().enumerate() {
            let tag = format!("({} kPa", kpa(p));
            let Some(at) = c.name.find(&tag) else { continue };
            let rest = c.name[at + tag.len()..].trim_start_matches(", ").trim_end_matches(')');
            let claim = if rest.is_empty() {
                c.name[..at].trim_end().to_string()
            } else {
                format!("{} ({rest})", c.name[..at].trim_end())
            };
            let row = match claims.iter_mut().find(|(n, _)| *n == claim) {
                Some(r) => r,
                None => {
                    claims.push((claim, vec!["-".to_string(); pressures.len()]));
                    claims.last_mut().expect("just pushed")
                }
            };
            row.1[k] = if c.pass { "holds" } else { "does not hold" }.to_string();
        }
    }
    let mut header = vec!["claim".to_string()];
    header.extend(pressures.iter().map(|p| format!("p = {} kPa", kpa(*p))));
    sec.tables.push(Table {
        caption: "At which back pressure each claim of the paper holds (the cases above)".into(),
        header,
        rows: claims
            .into_iter()
            .map(|(n, v)| std::iter::once(n).chain(v).collect())
            .collect(),
    });
}
