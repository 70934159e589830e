//! The paper's Example 2 (section 3 (2), Figs. 6-7): the side-wall earth
//! pressure of four particle patterns and a natural pile. Claims: K = 0.2-0.3
//! for the flat pattern A, 0.6 for the circles C, 1.2-2.0 for the upright
//! ellipses D (Fig. 7), so flat < circles < upright; the flat patterns
//! press less than the upright one (Fig. 6b); the pressure at the bottom is
//! lower than just above it.

use std::path::Path;

use sabo_report::analysis::WallRole;
use sabo_report::figures;

use crate::case::{Case, Claim, Figure, Section, Table, num};
use crate::runs::{FinishedRun, rest_case, run_patterns};

/// The paper's K range of a pattern (None: the paper gives none).
pub type PaperRange = Option<(f64, f64)>;

/// The patterns: label, scenario file, the paper's K range.
pub const PATTERNS: [(&str, &str, PaperRange); 5] = [
    ("A (flat, square rows)", "example2-pattern-a.ron", Some((0.2, 0.3))),
    ("B (flat, staggered)", "example2-pattern-b.ron", None),
    ("C (circles)", "example2-pattern-c.ron", Some((0.55, 0.65))),
    ("D (upright)", "example2-pattern-d.ron", Some((1.2, 2.0))),
    ("natural pile", "example2-natural-pile.ron", None),
];

/// The arrangement study beside the patterns: C and D with staggered rows
/// instead of square ones, everything else the same (label, scenario file).
/// No paper value applies to them; they show how much of a pattern's K is
/// its arrangement.
pub const VARIANTS: [(&str, &str); 2] = [
    ("C' (circles, staggered)", "verify/example2-pattern-c-staggered.ron"),
    ("D' (upright, staggered)", "verify/example2-pattern-d-staggered.ron"),
];

/// The side walls of a run.
fn side_walls(run: &FinishedRun) -> impl Iterator<Item = &sabo_report::analysis::WallResult> {
    run.analysis.walls.iter().filter(|w| w.role == WallRole::Side)
}

/// K statistics over both side walls' contacts: (mean, sample standard
/// deviation, count), eq. 23 (`measured = false`) or against the measured
/// vertical stress.
pub fn side_k(run: &FinishedRun, measured: bool) -> (f64, f64, usize) {
    let sides: Vec<usize> = side_walls(run).map(|w| w.index).collect();
    let ks: Vec<f64> = run
        .analysis
        .wall_contacts
        .iter()
        .filter(|c| sides.contains(&c.wall))
        .map(|c| if measured { c.k_measured } else { c.k_depth })
        .filter(|k| k.is_finite())
        .collect();
    let n = ks.len();
    let mean = ks.iter().sum::<f64>() / n as f64;
    let sd = (ks.iter().map(|k| (k - mean).powi(2)).sum::<f64>() / (n as f64 - 1.0)).sqrt();
    (mean, sd, n)
}

/// Total normal force on the side walls, mean of the two (N).
fn side_force(run: &FinishedRun) -> f64 {
    let sides: Vec<f64> = side_walls(run).map(|w| w.normal_force_n).collect();
    sides.iter().sum::<f64>() / sides.len() as f64
}

/// What the packing looks like at rest: solid fraction of the fill, the
/// share of particles whose major axis is within 30 degrees of vertical,
/// and the normal-force-weighted share of particle contacts whose force is
/// within 30 degrees of horizontal (their chord within 30 degrees of
/// vertical).
pub fn fabric(run: &FinishedRun) -> (f64, f64, f64) {
    let p = &run.record.state.particles;
    let area: f64 = p.iter().map(|q| std::f64::consts::PI * q.a_m * q.b_m).sum();
    let fill = &run.analysis.fill;
    let solid = area / (fill.bottom_width_m * fill.height_m);
    let elongated: Vec<_> = p.iter().filter(|q| q.a_m > q.b_m * (1.0 + 1e-9)).collect();
    let upright = if elongated.is_empty() {
        f64::NAN
    } else {
        elongated
            .iter()
            .filter(|q| {
                let t = q.angle_rad.rem_euclid(std::f64::consts::PI).to_degrees();
                (t - 90.0).abs() < 30.0
            })
            .count() as f64
            / elongated.len() as f64
    };
    let (mut horizontal, mut total) = (0.0, 0.0);
    for c in &run.record.state.contacts {
        let chord = c.omega_rad.rem_euclid(std::f64::consts::PI).to_degrees();
        total += c.normal_force_n.max(0.0);
        if (chord - 90.0).abs() < 30.0 {
            horizontal += c.normal_force_n.max(0.0);
        }
    }
    (solid, upright, horizontal / total)
}

/// A row of the K table: the run's K both ways, its contacts, side-wall
/// force and fabric, the paper's range and whether K falls inside it.
fn k_row(label: &str, r: &FinishedRun, paper: PaperRange) -> Vec<String> {
    let (k, sd, n) = side_k(r, false);
    let (km, sdm, _) = side_k(r, true);
    let (solid, upright, horizontal) = fabric(r);
    vec![
        label.to_string(),
        format!("{:?}", r.summary.run.end_reason),
        format!("{} +- {}", num(k), num(sd)),
        format!("{} +- {}", num(km), num(sdm)),
        n.to_string(),
        num(side_force(r) / 1e3),
        num(solid),
        num(upright),
        num(horizontal),
        paper.map_or("-".into(), |(lo, hi)| format!("{lo}-{hi}")),
        paper.map_or("-".into(), |(lo, hi)| {
            if (lo..=hi).contains(&k) { "inside" } else { "outside" }.into()
        }),
    ]
}

/// Where `k` lies against the range `(lo, hi)`, in words.
fn versus(k: f64, (lo, hi): (f64, f64)) -> &'static str {
    if k < lo {
        "below"
    } else if k > hi {
        "above"
    } else {
        "inside"
    }
}

/// The section; runs go to `runs`.
pub fn run(runs: &Path) -> Section {
    let mut sec = Section::new(
        "Example 2: particle shape and arrangement",
        "scenarios/example2-*.ron: 179 particles in the frame of Example 1, the paper's material, run to rest: \
         pattern A flat 2:1 ellipses in square rows, B flat ellipses staggered, C the 7 cm circles, D upright \
         ellipses, and a natural pile of randomly oriented ellipses (the patterns are ours: the paper's Fig. 6a \
         is not in its text; each file says why it is as it is). K is eq. 23 with the depth reading for each \
         side-wall contact; the paper's values are read from its Fig. 7 text (A 0.2-0.3, C 0.6 taken as \
         0.55-0.65, the rounding of one digit, D 1.2-2.0).",
    );
    let done = run_patterns(&mut sec, PATTERNS.iter().map(|p| (p.0, p.1)), runs);
    let mut table = Table {
        caption: "K per pattern (side walls, mean +- sample sd over their contacts), beside the paper's".into(),
        header: [
            "pattern",
            "end",
            "K eq. 23",
            "K vs measured sigma_v",
            "contacts",
            "side-wall force (kN)",
            "solid fraction",
            "ellipses upright",
            "force share of near-horizontal contact forces",
            "paper K",
            "inside?",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![],
    };
    let mut k_of = std::collections::HashMap::new();
    let mut fabric_of = std::collections::HashMap::new();
    for (label, r) in &done {
        let k = side_k(r, false).0;
        let key = label.chars().next().unwrap_or('?');
        k_of.insert(key, (k, side_force(r)));
        fabric_of.insert(key, fabric(r));
        let paper = PATTERNS.iter().find(|p| p.0 == *label).and_then(|p| p.2);
        table.rows.push(k_row(label, r, paper));
        sec.cases
            .push(rest_case(&format!("{label}: rest"), "the run ends at rest", r));
        if let Some((lo, hi)) = paper {
            sec.cases.push(Case::within(
                Claim {
                    name: &format!("{label}: K"),
                    checked: "mean K of the side-wall contacts (eq. 23)",
                    source: "paper Fig. 7 text",
                    why: "the paper's own range (one-digit values: +-0.05)",
                },
                lo,
                hi,
                k,
            ));
        }
        // Bottom pressure below the pressure just above it, in the merged
        // bins of the comparison chart (three profile bins each).
        let steps = figures::side_wall_means(&[(label.to_string(), r.analysis.clone())]);
        if let Some((_, s)) = steps.first()
            && s.len() >= 2
        {
            sec.cases.push(Case::holds(
                Claim {
                    name: &format!("{label}: bottom pressure"),
                    checked: "side-wall pressure of the lowest 3 bins below that of the 3 above",
                    source: "paper section 3 (2): lower at the bottom (bottom friction)",
                    why: "-",
                },
                "lowest < next".into(),
                format!("{} Pa vs {} Pa", num(s[0].3), num(s[1].3)),
                s[0].3 < s[1].3,
            ));
        }
    }
    let study = run_patterns(&mut sec, VARIANTS, runs);
    let mut study_k = vec![];
    for (label, r) in &study {
        table.rows.push(k_row(label, r, None));
        sec.cases
            .push(rest_case(&format!("{label}: rest"), "the run ends at rest", r));
        study_k.push(side_k(r, false).0);
    }
    sec.tables.push(table);
    let get = |c: char| k_of.get(&c).copied().unwrap_or((f64::NAN, f64::NAN));
    let (a, b, c, d) = (get('A'), get('B'), get('C'), get('D'));
    sec.cases.push(Case::holds(
        Claim {
            name: "ordering of K",
            checked: "flat (A, B) < circles (C) < upright (D), mean K",
            source: "paper Fig. 7 text",
            why: "-",
        },
        "A, B < C < D".into(),
        format!("A {}, B {}, C {}, D {}", num(a.0), num(b.0), num(c.0), num(d.0)),
        a.0 < c.0 && b.0 < c.0 && c.0 < d.0,
    ));
    sec.cases.push(Case::holds(
        Claim {
            name: "flat presses less than upright",
            checked: "side-wall force of A and B below that of D",
            source: "paper Fig. 6b text",
            why: "-",
        },
        "A, B < D".into(),
        format!(
            "A {} kN, B {} kN, D {} kN",
            num(a.1 / 1e3),
            num(b.1 / 1e3),
            num(d.1 / 1e3)
        ),
        a.1 < d.1 && b.1 < d.1,
    ));
    let fab = |c: char| fabric_of.get(&c).copied().unwrap_or((f64::NAN, f64::NAN, f64::NAN));
    let (fc, fd) = (fab('C'), fab('D'));
    sec.findings.push(format!(
        "Why D (upright) presses less than C (circles), against the paper: our D is a square lattice of upright \
         ellipses, 19 to a row, and at rest {} of them are still within 30 degrees of upright. They stand tip on \
         tip in columns, so the weight goes straight down the columns, as in the flat pattern A, and only the \
         flank contacts between neighbours push sideways: the share of the contact normal force carried by \
         near-horizontal forces (chords within 30 degrees of vertical) is {} in D against {} in C, and D is the \
         loosest packing (solid fraction {} against {} for C). The circles of C start in a square lattice, which \
         is unstable: it collapses towards the denser hexagonal packing, whose 60-degree contacts wedge the \
         discs sideways into the walls (K = {} here). A square lattice of upright ellipses makes struts, not wedges; \
         the arrangement study below shows what interlocking them changes. The K values are reported as the \
         model gives them, not tuned.",
        num(fd.1),
        num(fd.2),
        num(fc.2),
        num(fd.0),
        num(fc.0),
        num(c.0)
    ));
    sec.findings.push(format!(
        "Flat patterns: A (square rows, flat on flat) gives K = {}, just below the paper's 0.2-0.3; B (staggered \
         flat ellipses, each row wedged into the hollows of the one below) gives {}, so the arrangement, not only \
         the shape, decides K, which is the paper's point.",
        num(a.0),
        num(b.0)
    ));
    if let [kc, kd] = study_k[..] {
        sec.findings.push(format!(
            "Arrangement study (C' and D', scenarios/verify/example2-pattern-{{c,d}}-staggered.ron, not the \
             paper's patterns): with the rows staggered instead of square, the circles give K = {} (square: {}) \
             and the upright ellipses K = {} (square: {}). Upright 2:1 ellipses in columns give a K {} the \
             paper's 1.2-2.0, interlocked ones a K {} it{}.",
            num(kc),
            num(c.0),
            num(kd),
            num(d.0),
            versus(d.0, (1.2, 2.0)),
            versus(kd, (1.2, 2.0)),
            if d.0 < 1.2 && kd < 1.2 {
                ": the disagreement for D is not an artefact of our choice of lattice"
            } else {
                ""
            }
        ));
    }
    let all: Vec<(String, sabo_report::Analysis)> =
        done.iter().map(|(l, r)| (l.to_string(), r.analysis.clone())).collect();
    sec.figures.push(Figure {
        file: "example2-pressure-comparison".into(),
        caption: "Example 2: side-wall pressure against height, every pattern (paper Fig. 6b)".into(),
        svg: figures::compare(&all),
    });
    for (label, r) in &done {
        sec.figures.extend(r.figure(
            "k_vs_omega",
            &format!("Example 2, pattern {label}: K against the contact angle omega (paper Fig. 7)"),
        ));
        sec.figures
            .extend(r.figure("force_chains", &format!("Example 2, pattern {label}: force chains")));
    }
    sec
}
