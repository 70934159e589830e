//! The paper's Example 3 (section 3 (3), Fig. 8): patterns A-E in a rigid
//! frame; after the fill settles, the back wall is replaced by the back
//! storage sand pressure on the back-side particles (the scenarios' second
//! stage). Claims: the front-wall pressure per back pressure is triangular
//! (larger at the bottom) for A, B, D and uniform for E; the front walls of
//! A, B, D carry less than those of C and E.

use std::path::Path;

use sabo_report::figures;
use sabo_report::front_pressure::FrontPressure;

use crate::case::{Case, Claim, Figure, Section, Table, num};
use crate::runs::{FinishedRun, rest_case, run_patterns};

/// The patterns: letter, scenario file.
pub const PATTERNS: [(&str, &str); 5] = [
    ("A", "example3-pattern-a.ron"),
    ("B", "example3-pattern-b.ron"),
    ("C", "example3-pattern-c.ron"),
    ("D", "example3-pattern-d.ron"),
    ("E", "example3-pattern-e.ron"),
];

/// `lower third / upper third` of a profile that grows linearly from zero
/// at the top (a triangle): the thirds' means are 5/6 and 1/6 of the
/// bottom value.
pub const TRIANGLE_RATIO: f64 = 5.0;

/// The dividing ratio between "uniform" (1) and "triangular"
/// ([`TRIANGLE_RATIO`]): their geometric mean, `sqrt 5 = 2.24`. A profile
/// is triangular above it and near uniform between its inverse and it.
pub fn divide() -> f64 {
    TRIANGLE_RATIO.sqrt()
}

/// The front wall of a run: its first front-pressure record.
fn front(run: &FinishedRun) -> Option<&FrontPressure> {
    run.summary.front_pressure.first()
}

/// The section; runs go to `runs`.
pub fn run(runs: &Path) -> Section {
    let mut sec = Section::new(
        "Example 3: back pressure on the fill",
        "scenarios/example3-*.ron: 179 2:1 ellipses in the frame of Example 1 in five patterns of arrangement \
         and angle (ours; the paper's Fig. 8a is not in its text), in two stages: the fill settles with all \
         walls, then the back (left) wall is replaced by a back pressure of 10 kPa on the back-side particles, \
         ramped over 1 s, to rest again. Fig. 8c's claims are checked on the front (right) wall's pressure per \
         back pressure in thirds of the fill height: the lower third over the upper third is 5 for a triangle \
         from zero at the top and 1 for a uniform profile; their geometric mean sqrt 5 = 2.24 divides the two.",
    );
    let done = run_patterns(&mut sec, PATTERNS, runs);
    let mut table = Table {
        caption: "Front wall per back pressure (thirds of the fill height)".into(),
        header: [
            "pattern",
            "end",
            "mean / p",
            "lower third / p",
            "middle third / p",
            "upper third / p",
            "lower / upper",
        ]
        .map(String::from)
        .to_vec(),
        rows: vec![],
    };
    let split = divide();
    let mut means = std::collections::HashMap::new();
    for (label, r) in &done {
        sec.cases.push(rest_case(
            &format!("{label}: rest"),
            "the back-pressure stage ends at rest",
            r,
        ));
        let Some(f) = front(r) else {
            sec.cases.push(Case::error(
                Claim {
                    name: label,
                    checked: "a front-wall pressure",
                    source: "-",
                    why: "-",
                },
                "the summary has no front pressure (no pressure load?)",
            ));
            continue;
        };
        let p = f.back_pressure_pa;
        means.insert(*label, f.mean_over_back_pressure);
        table.rows.push(vec![
            label.to_string(),
            format!("{:?}", r.summary.run.end_reason),
            num(f.mean_over_back_pressure),
            num(f.lower_third_pa / p),
            num(f.middle_third_pa / p),
            num(f.upper_third_pa / p),
            num(f.lower_over_upper),
        ]);
        let why = "sqrt 5 = 2.24, the geometric mean of a triangle's 5 and a uniform profile's 1";
        match *label {
            "A" | "B" | "D" => sec.cases.push(Case::within(
                Claim {
                    name: &format!("{label}: triangular"),
                    checked: "front wall: lower third over upper third",
                    source: "paper Fig. 8c text: triangular for A, B, D",
                    why,
                },
                split,
                f64::INFINITY,
                f.lower_over_upper,
            )),
            "E" => sec.cases.push(Case::within(
                Claim {
                    name: "E: uniform",
                    checked: "front wall: lower third over upper third",
                    source: "paper Fig. 8 text: uniform at each height for E",
                    why,
                },
                1.0 / split,
                split,
                f.lower_over_upper,
            )),
            _ => {}
        }
    }
    sec.tables.push(table);
    let bulges: Vec<String> = done
        .iter()
        .filter_map(|(l, r)| {
            let f = front(r)?;
            (f.middle_third_pa > f.lower_third_pa && f.middle_third_pa > f.upper_third_pa).then(|| {
                format!(
                    "{l} ({} / {} / {} of p, bottom up)",
                    num(f.lower_third_pa / f.back_pressure_pa),
                    num(f.middle_third_pa / f.back_pressure_pa),
                    num(f.upper_third_pa / f.back_pressure_pa)
                )
            })
        })
        .collect();
    if !bulges.is_empty() {
        sec.findings.push(format!(
            "Where the triangle is missed, the front wall is loaded most in its middle third: {}. Our reading: \
             the lowest layers are held by the floor's friction (the back pressure at the bottom goes into the \
             floor, not across the fill), and near the top the fill is free to rise, so the load crosses the \
             fill in the middle; the paper's downward turn of the principal pressure, which would load the \
             bottom of the front wall, does not happen in these patterns. The patterns are ours (Fig. 8a is not \
             in the paper's text); the numbers are as the model gives them.",
            bulges.join("; ")
        ));
    }
    let m = |k: &str| means.get(k).copied().unwrap_or(f64::NAN);
    let low = m("A").max(m("B")).max(m("D"));
    let high = m("C").min(m("E"));
    sec.cases.push(Case::holds(
        Claim {
            name: "A, B, D press less than C, E",
            checked: "front wall mean pressure per back pressure",
            source: "paper section 3 (3): A, B, D smaller than C and E",
            why: "-",
        },
        "max(A, B, D) < min(C, E)".into(),
        format!(
            "A {}, B {}, C {}, D {}, E {}",
            num(m("A")),
            num(m("B")),
            num(m("C")),
            num(m("D")),
            num(m("E"))
        ),
        low < high,
    ));
    let fronts: Vec<(String, Vec<FrontPressure>)> = done
        .iter()
        .map(|(l, r)| (format!("pattern {l}"), r.summary.front_pressure.clone()))
        .collect();
    sec.figures.push(Figure {
        file: "example3-front-pressure-comparison".into(),
        caption: "Example 3: front wall pressure per back pressure against height, every pattern (paper Fig. 8c)"
            .into(),
        svg: figures::front_comparison(&fronts),
    });
    for (label, r) in &done {
        sec.figures.extend(r.figure(
            "force_chains",
            &format!("Example 3, pattern {label}: force chains under the back pressure (paper Fig. 8b)"),
        ));
        sec.figures.extend(r.figure(
            "front_pressure",
            &format!("Example 3, pattern {label}: front wall pressure per back pressure (paper Fig. 8c)"),
        ));
    }
    sec
}
