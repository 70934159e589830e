//! The paper's Example 1 (section 3, Fig. 5): 179 circles of r = 7 cm in a
//! frame 2.0 m wide settle from a start without contacts to rest; the wall
//! forces must balance the weight.

use std::path::Path;

use crate::case::{Case, Claim, Section};
use crate::runs::{rest_case, run_scenario};

/// The scenario, under `scenarios/`.
pub const SCENARIO: &str = "example1-179-circles.ron";
/// The relative error allowed on each conservation check (the issue's
/// 0.5%): at rest the unbalanced force is below 1e-4 of the weight (the
/// rest criterion), which bounds both sums far inside it.
pub(crate) const CONSERVATION_TOLERANCE: f64 = 0.005;

/// The section; the run goes to `runs`.
pub fn run(runs: &Path) -> Section {
    let mut sec = Section::new(
        "Example 1: 179 circles at rest",
        "scenarios/example1-179-circles.ron: the paper's Example 1, 179 circles of r = 7 cm, the paper's material \
         and step, in a frame 2.0 m wide, from a start without contacts to rest. The paper's checks: the \
         horizontal wall forces sum to zero (left against right) and the vertical ones to the weight. Fig. 5b is \
         the force-chain picture.",
    );
    let run = match run_scenario(SCENARIO, runs) {
        Ok(r) => r,
        Err(e) => {
            sec.cases.push(Case::error(
                Claim {
                    name: "run",
                    checked: "Example 1 runs",
                    source: "-",
                    why: "-",
                },
                &e,
            ));
            return sec;
        }
    };
    let c = run.analysis.conservation;
    sec.cases.push(rest_case(
        "reaches rest",
        "the run ends at rest, not at its time limit",
        &run,
    ));
    let why = "the issue's 0.5%; rest bounds the unbalanced force by 1e-4 of the weight";
    sec.cases.push(Case::absolute(
        Claim {
            name: "horizontal balance",
            checked: "sum of horizontal wall forces / weight",
            source: "paper section 3: zero",
            why,
        },
        0.0,
        c.horizontal_wall_force_sum_over_weight,
        CONSERVATION_TOLERANCE,
    ));
    sec.cases.push(Case::absolute(
        Claim {
            name: "vertical balance",
            checked: "(vertical wall load - weight) / weight",
            source: "paper section 3: the weight",
            why,
        },
        0.0,
        c.vertical_wall_load_minus_weight_over_weight,
        CONSERVATION_TOLERANCE,
    ));
    sec.figures
        .extend(run.figure("force_chains", "Example 1: force chains at rest (paper Fig. 5b)"));
    sec
}
