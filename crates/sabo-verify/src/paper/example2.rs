//! The paper's Example 2 (section 3 (2), Figs. 6-7): the side-wall earth
//! pressure of four particle patterns and a natural pile, each an ensemble
//! over seeds. Claims: K = 0.2-0.3 for the flat pattern A, 0.6 for the
//! circles C, 1.2-2.0 for the upright ellipses D (Fig. 7), so A < C < D
//! (the text gives no K of B); the flat patterns press less than the upright one
//! (Fig. 6b); the pressure at the bottom is lower than just above it.
//!
//! The paper's numbers are judged under its own reading of eq. 23 (h the
//! height above the bottom plate), the depth reading and the aggregate
//! shown beside. Where the text does not fix a pattern (C and D in square
//! or staggered rows), both readings run and are judged, side by side.
//! The pass rules are those of docs/verification.md, fixed before the
//! results: a value of the paper holds when its range overlaps the
//! ensemble's mean +- 2 standard errors; a qualitative claim when it is
//! true in at least 80 % of the seeds (member by member).

use std::path::Path;

use sabo_report::analysis::WallRole;
use sabo_report::figures;

use crate::case::{Case, Claim, Figure, Section, Table, num};
use crate::runs::{
    Ensemble, EnsembleInput, FinishedRun, SEEDS, ensemble_rest_case, overlaps, run_ensembles, share, share_case, spread,
};

/// The paper's K range of a pattern (None: the paper gives none).
pub(crate) type PaperRange = Option<(f64, f64)>;

/// The patterns: label, scenario file, the paper's K range. C and D in
/// square rows (`example2-pattern-{c,d}.ron`) and staggered
/// (`verify/example2-pattern-{c,d}-staggered.ron`): the paper's text fixes
/// neither, so both are its patterns here.
pub(crate) const PATTERNS: [(&str, &str, PaperRange); 7] = [
    ("A (flat, square rows)", "example2-pattern-a.ron", Some((0.2, 0.3))),
    ("B (flat, staggered)", "example2-pattern-b.ron", None),
    ("C (circles, square rows)", "example2-pattern-c.ron", Some((0.55, 0.65))),
    (
        "C' (circles, staggered)",
        "verify/example2-pattern-c-staggered.ron",
        Some((0.55, 0.65)),
    ),
    ("D (upright, square rows)", "example2-pattern-d.ron", Some((1.2, 2.0))),
    (
        "D' (upright, staggered)",
        "verify/example2-pattern-d-staggered.ron",
        Some((1.2, 2.0)),
    ),
    ("natural pile", "example2-natural-pile.ron", None),
];

/// The two readings of the patterns C and D for the claims that compare
/// patterns: (name, C's label, D's label).
const READINGS: [(&str, &str, &str); 2] = [
    ("square rows", "C (circles, square rows)", "D (upright, square rows)"),
    ("staggered rows", "C' (circles, staggered)", "D' (upright, staggered)"),
];

/// The side walls of a run.
fn side_walls(run: &FinishedRun) -> impl Iterator<Item = &sabo_report::analysis::WallResult> {
    run.analysis.walls.iter().filter(|w| w.role == WallRole::Side)
}

/// K of a member by eq. 23, height reading, mean over both side walls'
/// contacts (the value the paper's claims are judged on).
fn k_height(run: &FinishedRun) -> f64 {
    run.analysis.sides.as_ref().map_or(f64::NAN, |s| s.k_height.mean)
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
    (solid, upright, force_share(run, |chord| (chord - 90.0).abs() < 30.0))
}

/// The normal-force-weighted share of particle contacts whose chord angle
/// (degrees in `[0, 180)`, 0 horizontal) satisfies `pick`.
fn force_share(run: &FinishedRun, pick: impl Fn(f64) -> bool) -> f64 {
    let (mut picked, mut total) = (0.0, 0.0);
    for c in &run.record.state.contacts {
        let chord = c.omega_rad.rem_euclid(std::f64::consts::PI).to_degrees();
        let f = c.normal_force_n.max(0.0);
        total += f;
        if pick(chord) {
            picked += f;
        }
    }
    picked / total
}

/// The lattice a packing is in, from its force-carrying contacts' chords
/// P1P2 (perpendicular to the line of centres): the force share along
/// the square lattice's directions (chords within 15 degrees of
/// horizontal or vertical: centres stacked or side by side), along the
/// hexagonal packing's diagonals (chords within 15 degrees of 30 or 150
/// degrees: centres at 60 or 120 degrees, a particle in the hollow of two
/// below), and the mean tilt from horizontal (degrees, force-weighted) of
/// the chords that carry the weight straight down the columns (within 15
/// degrees of horizontal: a zigzag column tilts them).
pub fn lattice(run: &FinishedRun) -> (f64, f64, f64) {
    let square = force_share(run, |c| !(15.0..=165.0).contains(&c) || (c - 90.0).abs() < 15.0);
    let hexagonal = force_share(run, |c| (c - 30.0).abs() < 15.0 || (c - 150.0).abs() < 15.0);
    let (mut tilt, mut w) = (0.0, 0.0);
    for c in &run.record.state.contacts {
        let chord = c.omega_rad.rem_euclid(std::f64::consts::PI).to_degrees();
        let t = chord.min(180.0 - chord);
        if t < 15.0 {
            let f = c.normal_force_n.max(0.0);
            tilt += f * t;
            w += f;
        }
    }
    (square, hexagonal, tilt / w)
}

/// The mean over the members of `f` (its finite values).
fn mean_of(e: &Ensemble, f: impl Fn(&FinishedRun) -> f64) -> f64 {
    sabo_sweep::ensemble::SeedStats::of(e.members.iter().map(f)).mean
}

/// The mean over the members of each of three values of `f`, computed
/// once per member.
fn means3(e: &Ensemble, f: impl Fn(&FinishedRun) -> (f64, f64, f64)) -> (f64, f64, f64) {
    let v: Vec<(f64, f64, f64)> = e.members.iter().map(f).collect();
    let m = |k: fn(&(f64, f64, f64)) -> f64| sabo_sweep::ensemble::SeedStats::of(v.iter().map(k)).mean;
    (m(|t| t.0), m(|t| t.1), m(|t| t.2))
}

/// Whether the member's side-wall pressure of its lowest 3 bins is below
/// that of the 3 above (the comparison chart's merged bins).
fn bottom_lower(run: &FinishedRun) -> Option<bool> {
    let steps = figures::side_wall_means(&[(run.name.clone(), run.analysis.clone())]);
    let (_, s) = steps.first()?;
    (s.len() >= 2).then(|| s[0].3 < s[1].3)
}

/// A row of the K table.
fn k_row(e: &Ensemble, paper: PaperRange) -> Vec<String> {
    let k = e.stat("k_height_mean", "sides");
    let (solid, upright, horizontal) = means3(e, fabric);
    vec![
        e.label.clone(),
        format!("{} / {}", e.at_rest(), e.stats.members.len()),
        spread(&k),
        num(e.stat("k_height_median", "sides").mean),
        spread(&e.stat("k_depth_mean", "sides")),
        num(e.stat("k_depth_median", "sides").mean),
        spread(&e.stat("k_aggregate", "sides")),
        num(mean_of(e, side_force) / 1e3),
        num(solid),
        num(upright),
        num(horizontal),
        paper.map_or("-".into(), |(lo, hi)| format!("{lo}-{hi}")),
        paper.map_or("-".into(), |r| if overlaps(&k, r) { "yes" } else { "no" }.into()),
    ]
}

/// The section; runs go under `runs/example2/`.
pub fn run(runs: &Path) -> Section {
    let mut sec = Section::new(
        "Example 2: particle shape and arrangement",
        &format!(
            "scenarios/example2-*.ron and scenarios/verify/example2-pattern-{{c,d}}-staggered.ron: 179 particles in \
             the frame of Example 1, the paper's material, run to rest: A flat 2:1 ellipses in square rows, B flat \
             ellipses staggered, C the 7 cm circles and D upright ellipses, each in square rows and staggered (the \
             paper's Fig. 6a is not in its text, so both lattices are its pattern here), and a natural pile of \
             randomly oriented ellipses (each file says why it is as it is). Every pattern is an ensemble of {SEEDS} \
             seeds (docs/ensembles.md). The paper's K values are judged under its own reading of eq. 23, h the \
             height above the bottom plate, mean over both side walls' contacts; the depth reading (z = H - h) and \
             the aggregate sum P_h / (sigma_vmax H t / 2) are shown beside. The paper's values are read from its \
             Fig. 7 text (A 0.2-0.3, C 0.6 taken as 0.55-0.65, the rounding of one digit, D 1.2-2.0). Pass rules \
             (docs/verification.md, fixed before the results): a value holds when the paper's range overlaps mean \
             +- 2 standard errors over the seeds; a qualitative claim when it is true in at least 80 % of the \
             seeds, member by member."
        ),
    );
    let mut inputs = Vec::new();
    for (label, file, _) in PATTERNS {
        match EnsembleInput::file(label, file) {
            Ok(i) => inputs.push(i),
            Err(e) => sec.cases.push(Case::error(
                Claim {
                    name: label,
                    checked: "the scenario reads",
                    source: "-",
                    why: "-",
                },
                &e,
            )),
        }
    }
    let done = run_ensembles(&mut sec, &inputs, SEEDS, &runs.join("example2"));
    let find = |label: &str| done.iter().find(|e| e.label == label);
    let mut table = Table {
        caption: format!(
            "K per pattern over {SEEDS} seeds: each seed's K over both side walls' contacts, then mean +- sample sd \
             (standard error, seeds) over the seeds; medians are the seeds' mean of the per-seed median"
        ),
        header: [
            "pattern",
            "at rest",
            "K height reading (paper's), mean",
            "median",
            "K depth reading, mean",
            "median",
            "K aggregate",
            "side-wall force (kN)",
            "solid fraction",
            "ellipses upright",
            "force share of near-horizontal contact forces",
            "paper K",
            "overlaps mean +- 2 se?",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![],
    };
    for e in &done {
        let paper = PATTERNS.iter().find(|p| p.0 == e.label).and_then(|p| p.2);
        table.rows.push(k_row(e, paper));
        sec.cases.push(ensemble_rest_case(e));
        if let Some(range) = paper {
            let k = e.stat("k_height_mean", "sides");
            sec.cases.push(Case::from_claim(
                Claim {
                    name: &format!("{}: K", e.label),
                    checked: "eq. 23, height reading: mean over the side walls' contacts, over the seeds",
                    source: "paper Fig. 7 text",
                    why: "-",
                },
                format!("{}-{} overlaps mean +- 2 se", range.0, range.1),
                format!(
                    "{} (depth reading {}, aggregate {})",
                    spread(&k),
                    num(e.stat("k_depth_mean", "sides").mean),
                    num(e.stat("k_aggregate", "sides").mean)
                ),
                "2 standard errors".into(),
                overlaps(&k, range),
            ));
        }
        let n = e.members.len();
        sec.cases.push(share_case(
            Claim {
                name: &format!("{}: bottom pressure", e.label),
                checked: "side-wall pressure of the lowest 3 bins below that of the 3 above",
                source: "paper section 3 (2): lower at the bottom (bottom friction)",
                why: "-",
            },
            "lowest < next".into(),
            "each seed's own profile".into(),
            share(n, |k| bottom_lower(&e.members[k])),
        ));
    }
    sec.tables.push(table);
    let at = |e: Option<&Ensemble>, k: usize, f: fn(&FinishedRun) -> f64| {
        e.and_then(|e| e.members.get(k)).map(f).filter(|v| v.is_finite())
    };
    let (a, b) = (find(PATTERNS[0].0), find(PATTERNS[1].0));
    let n = done.iter().map(|e| e.members.len()).min().unwrap_or(0);
    for (reading, c_label, d_label) in READINGS {
        let (c, d) = (find(c_label), find(d_label));
        let mean = |e: Option<&Ensemble>| e.map_or(f64::NAN, |e| e.stat("k_height_mean", "sides").mean);
        // The paper's Fig. 7 text gives K for A, C and D only; B's is
        // shown beside, not judged.
        sec.cases.push(share_case(
            Claim {
                name: &format!("ordering of K ({reading})"),
                checked: "A (flat) < C (circles) < D (upright), each seed's K (height reading)",
                source: "paper Fig. 7 text: K = 0.2-0.3 (A), 0.6 (C), 1.2-2.0 (D)",
                why: "-",
            },
            "A < C < D".into(),
            format!(
                "means A {}, C {}, D {} (B, not in the claim: {})",
                num(mean(a)),
                num(mean(c)),
                num(mean(d)),
                num(mean(b))
            ),
            share(n, |k| {
                let (ka, kc, kd) = (at(a, k, k_height)?, at(c, k, k_height)?, at(d, k, k_height)?);
                Some(ka < kc && kc < kd)
            }),
        ));
        let force = |e: Option<&Ensemble>| e.map_or(f64::NAN, |e| mean_of(e, side_force) / 1e3);
        sec.cases.push(share_case(
            Claim {
                name: &format!("flat presses less than upright ({reading})"),
                checked: "side-wall force of A and B below that of D, each seed",
                source: "paper Fig. 6b text",
                why: "-",
            },
            "A, B < D".into(),
            format!(
                "means A {} kN, B {} kN, D {} kN",
                num(force(a)),
                num(force(b)),
                num(force(d))
            ),
            share(n, |k| {
                let (fa, fb, fd) = (at(a, k, side_force)?, at(b, k, side_force)?, at(d, k, side_force)?);
                Some(fa < fd && fb < fd)
            }),
        ));
    }
    findings(&mut sec, &done);
    let all: Vec<(String, sabo_report::Analysis)> = done
        .iter()
        .filter_map(|e| Some((e.label.clone(), e.members.first()?.analysis.clone())))
        .collect();
    sec.figures.push(Figure {
        file: "example2-pressure-comparison".into(),
        caption: "Example 2: side-wall pressure against height, every pattern's first seed (paper Fig. 6b)".into(),
        svg: figures::compare(&all),
    });
    for e in &done {
        sec.figures.extend(e.figure(
            "ensemble_wall_pressure",
            &format!(
                "Example 2, {}: side-wall pressure over {SEEDS} seeds (paper Fig. 6b)",
                e.label
            ),
        ));
        sec.figures.extend(e.figure(
            "ensemble_k_by_seed",
            &format!("Example 2, {}: K of every seed, both readings", e.label),
        ));
        if let Some(first) = e.members.first() {
            sec.figures.extend(first.figure(
                "k_vs_omega",
                &format!(
                    "Example 2, {}, first seed: K against the contact angle omega (paper Fig. 7)",
                    e.label
                ),
            ));
            sec.figures.extend(first.figure(
                "force_chains",
                &format!("Example 2, {}, first seed: force chains", e.label),
            ));
        }
    }
    sec
}

/// The findings: what the fabric of the packings says about their K.
fn findings(sec: &mut Section, done: &[Ensemble]) {
    let find = |label: &str| done.iter().find(|e| e.label == label);
    let k = |label: &str, q: &str| find(label).map_or(f64::NAN, |e| e.stat(q, "sides").mean);
    let mut rows = Vec::new();
    for e in done {
        let (square, hex, tilt) = means3(e, lattice);
        let (_, upright, horizontal) = means3(e, fabric);
        rows.push(format!(
            "{}: {} of the normal force along the square lattice's directions, {} along the hexagonal diagonals, \
             column chords tilted {} deg on average, {} through near-horizontal forces{}",
            e.label,
            num(square),
            num(hex),
            num(tilt),
            num(horizontal),
            if upright.is_finite() {
                format!(", {} of the ellipses upright", num(upright))
            } else {
                String::new()
            }
        ));
    }
    sec.findings.push(format!(
        "Fabric at rest, means over the seeds (force-weighted shares of the particle contacts by the direction of \
         their chord P1P2, perpendicular to the line of centres; 'column chords' are those within 15 degrees of horizontal, \
         which carry the weight straight down): \
         {}.",
        rows.join("; ")
    ));
    sec.findings.push(format!(
        "The two readings of eq. 23 differ by a factor that depends on the contacts' heights: the height reading \
         divides by sigma_vmax h / H, which is small near the bottom, so the lowest contacts dominate its mean \
         (medians beside). Height reading, means over the seeds: A {}, C {} / C' {}, D {} / D' {}; depth reading: A \
         {}, C {} / C' {}, D {} / D' {}; aggregate: A {}, C {} / C' {}, D {} / D' {}.",
        num(k(PATTERNS[0].0, "k_height_mean")),
        num(k(PATTERNS[2].0, "k_height_mean")),
        num(k(PATTERNS[3].0, "k_height_mean")),
        num(k(PATTERNS[4].0, "k_height_mean")),
        num(k(PATTERNS[5].0, "k_height_mean")),
        num(k(PATTERNS[0].0, "k_depth_mean")),
        num(k(PATTERNS[2].0, "k_depth_mean")),
        num(k(PATTERNS[3].0, "k_depth_mean")),
        num(k(PATTERNS[4].0, "k_depth_mean")),
        num(k(PATTERNS[5].0, "k_depth_mean")),
        num(k(PATTERNS[0].0, "k_aggregate")),
        num(k(PATTERNS[2].0, "k_aggregate")),
        num(k(PATTERNS[3].0, "k_aggregate")),
        num(k(PATTERNS[4].0, "k_aggregate")),
        num(k(PATTERNS[5].0, "k_aggregate")),
    ));
}
