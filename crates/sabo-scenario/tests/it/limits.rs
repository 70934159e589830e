//! Impossible input refused fast and named right (issue 19, item 6): the
//! fuzz cases that took 16 s and more, a lattice whose pitch is below the
//! grain's size refused from the numbers before anything is generated,
//! random and pile fills beyond their region refused likewise, a problem
//! list that stops early, a reversed wall named as reversed, a file that is
//! not UTF-8, and a property test bounding the time of a check of mutated
//! shipped scenarios.
//!
//! Time bounds are for the dev profile the tests run in (opt-level 1), on a
//! shared 2-core machine: a check of any shipped scenario takes a few
//! milliseconds there, the fuzz cases refused from the numbers well under
//! one; the release build is several times faster still.

use std::time::{Duration, Instant};

use proptest::prelude::*;
use sabo_scenario::{ErrorKind, LoadOptions, ScenarioError, load_str, load_str_with};

const EXAMPLE1: &str = include_str!("../../../../scenarios/example1-179-circles.ron");

/// The most one `sabo check` of bad input may take (see the module).
const BOUND: Duration = Duration::from_secs(1);

/// What a check of *good* input may take on top of [`BOUND`], per particle
/// it generates: a valid fill is generated and checked in linear time
/// (about 5 us a particle in the dev profile on the shared machine, 5.5 s
/// for a million ellipses), so 20 us leaves room for the machine's load
/// while a quadratic check (1e12 pairs for a million) would still fail.
const PER_PARTICLE: Duration = Duration::from_micros(20);

/// Loads `src` as `sabo check` does (the default options: a million
/// particles at most), returning the error and how long it took.
fn timed_check(src: &str) -> (Result<(), ScenarioError>, Duration) {
    let t0 = Instant::now();
    let r = load_str_with(src, "case.ron", &LoadOptions::default()).map(|_| ());
    (r, t0.elapsed())
}

fn example1_with(edits: &[(&str, &str)]) -> String {
    let mut s = EXAMPLE1.to_string();
    for (from, to) in edits {
        assert!(s.contains(from), "{from}");
        s = s.replacen(from, to, 1);
    }
    s
}

#[test]
fn a_pitch_of_1e_30_m_on_a_million_particles_is_refused_at_once() {
    let src = example1_with(&[
        (
            r#"Pitch(x: "20 cm", y: "20 cm")"#,
            r#"Pitch(x: "1e-30 m", y: "1e-30 m")"#,
        ),
        ("count: 179", "count: 1000000"),
    ]);
    let (r, took) = timed_check(&src);
    let e = r.unwrap_err();
    assert!(took < BOUND, "took {took:?}");
    assert_eq!(e.diagnostics.len(), 1, "{e}");
    let msg = e.to_string();
    assert!(
        msg.contains("field `fill[0].spacing`") && msg.contains("less than the smallest grain is wide (0.14 m)"),
        "{msg}"
    );
    assert!(
        msg.contains("allowed: a pitch of at least the grain's bounding box, 0.14 x 0.14 m"),
        "{msg}"
    );
}

#[test]
fn a_pitch_of_1e_7_m_in_a_frame_1e11_m_high_is_refused_at_once() {
    let src = example1_with(&[
        (r#"Pitch(x: "20 cm", y: "20 cm")"#, r#"Pitch(x: "1e-7 m", y: "1e-7 m")"#),
        (r#"height: "4 m""#, r#"height: "1e11 m""#),
        ("count: 179", "count: 1000000"),
    ]);
    let (r, took) = timed_check(&src);
    let msg = r.unwrap_err().to_string();
    assert!(took < BOUND, "took {took:?}");
    assert!(msg.contains("fill[0].spacing") && msg.contains("1e-7 m apart"), "{msg}");
}

#[test]
fn a_pitch_that_fits_the_grain_is_not_refused() {
    // Hexagonal discs: the rows closer than a disc is wide, the staggered
    // neighbours exactly touching-free (the pitch rule must not refuse it).
    let src = example1_with(&[
        ("arrangement: Square", "arrangement: Staggered"),
        (r#"Pitch(x: "20 cm", y: "20 cm")"#, r#"Pitch(x: "15 cm", y: "13 cm")"#),
    ]);
    let (r, _) = timed_check(&src);
    r.unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn random_and_pile_fills_beyond_their_region_are_refused_from_the_numbers() {
    let random = example1_with(&[
        (
            r#"arrangement: Square,
            spacing: Pitch(x: "20 cm", y: "20 cm"),
            first_row: "20 cm",
            count: 179,"#,
            "count: 1000000,",
        ),
        ("Lattice(", "Random("),
    ]);
    let (r, took) = timed_check(&random);
    let msg = r.unwrap_err().to_string();
    assert!(took < BOUND, "took {took:?}");
    assert!(
        msg.contains("fill[0].count") && msg.contains("more than the region's"),
        "{msg}"
    );
    let pile = random.replacen("Random(", "NaturalPile(", 1);
    let (r, took) = timed_check(&pile);
    let msg = r.unwrap_err().to_string();
    assert!(took < BOUND, "took {took:?}");
    assert!(
        msg.contains("fill[0].count") && msg.contains("need more cells than the region has"),
        "{msg}"
    );
}

#[test]
fn a_fill_that_overlaps_everywhere_stops_the_list_early() {
    // Ellipses 20 cm long 5 cm apart in their rows: the pitch is above
    // their width (so no refusal from the numbers), and each overlaps its
    // neighbours: 400 000 overlaps in 100 000 particles.
    let src = r#"(
    name: "crowded",
    material: (density: "2690 kg/m^3", youngs_modulus: "73.5 MPa", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.5),
    frame: (rectangle: (width: "100 m", height: "100 m")),
    fill: [Lattice(grain: Ellipse(a: "10 cm", b: "1 cm"), angle: Fixed("0 deg"), spacing: Pitch(x: "5 cm", y: "5 cm"), count: 100000)],
)"#;
    let (r, took) = timed_check(src);
    let e = r.unwrap_err();
    assert!(took < BOUND, "took {took:?}");
    assert_eq!(e.diagnostics.len(), sabo_scenario::validate::MAX_LISTED + 1, "{e}");
    let last = &e.diagnostics.last().unwrap().message;
    assert!(
        last.contains("and at least 10000 more problems like the above (the check stopped there)"),
        "{last}"
    );
}

/// A frame of walls only: the floor given from `start` to `end`.
fn walled(floor: &str) -> String {
    format!(
        r#"(
    name: "walled",
    material: (density: "2690 kg/m^3", youngs_modulus: "73.5 MPa", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.5),
    frame: (walls: [
        (name: "left", start: ("0 m", "2 m"), end: ("0 m", "0 m"), material: "fill"),
        {floor},
        (name: "right", start: ("1 m", "0 m"), end: ("1 m", "2 m"), material: "fill"),
    ]),
    fill: [Lattice(grain: Circle(radius: "5 cm"), spacing: Gap(x: "2 cm", y: "2 cm"), region: (x_min: "0.01 m", x_max: "0.99 m", y_min: "0.01 m", y_max: "1 m"), count: 20)],
)"#
    )
}

#[test]
fn a_wall_whose_start_and_end_are_swapped_is_named_as_reversed() {
    let good = walled(r#"(name: "floor", start: ("0 m", "0 m"), end: ("1 m", "0 m"), material: "fill")"#);
    load_str(&good, "walled.ron").unwrap_or_else(|e| panic!("{e}"));
    let reversed = walled(r#"(name: "floor", start: ("1 m", "0 m"), end: ("0 m", "0 m"), material: "fill")"#);
    let e = load_str(&reversed, "walled.ron").unwrap_err();
    // One problem, at the wall, not twenty "touches or crosses".
    assert_eq!(e.diagnostics.len(), 1, "{e}");
    let msg = e.to_string();
    assert!(msg.starts_with("walled.ron:6:9: field `frame.walls[1]`:"), "{msg}");
    assert!(msg.contains("20 of the 20 particles lie behind wall `floor`"), "{msg}");
    assert!(
        msg.contains("the wall is reversed: swap its `start` and `end`"),
        "{msg}"
    );
    assert!(!msg.contains("touches or crosses"), "{msg}");
}

#[test]
fn a_file_that_is_not_utf8_is_invalid_input_with_its_line_and_column() {
    let dir = std::env::temp_dir().join(format!("sabo-scenario-utf8-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("latin1.ron");
    std::fs::write(&path, b"(\n  name: \"\xE9t\xE9\",\n)").unwrap();
    let e = sabo_scenario::load_file(&path).unwrap_err();
    assert_eq!(e.kind, ErrorKind::Invalid);
    assert_eq!(e.exit_code(), 2);
    let msg = e.to_string();
    assert!(
        msg.contains("latin1.ron:2:10: the scenario file is not UTF-8 text (byte 0xE9 here)"),
        "{msg}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

/// Every shipped scenario (`scenarios/*.ron` and its folders, sweeps
/// aside), by name.
fn shipped() -> Vec<(String, String)> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let mut out = Vec::new();
    for dir in [root.clone(), root.join("verify"), root.join("bench")] {
        let mut files: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "ron"))
            .collect();
        files.sort();
        for f in files {
            let name = f.file_name().unwrap().to_string_lossy().into_owned();
            // The million-particle benchmark scenes are valid and large:
            // checking them is honest work, not the refusal bounded here.
            if name.contains("1000000") || name.contains("200000") {
                continue;
            }
            out.push((name, std::fs::read_to_string(&f).unwrap()));
        }
    }
    out
}

/// Changes the `k`-th number in `src` (digits, then the rest of the
/// number) to `to`.
fn set_number(src: &str, k: usize, to: &str) -> String {
    let bytes = src.as_bytes();
    let mut starts = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i].is_ascii_digit() && (i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'.')) {
            let mut j = i;
            while j < bytes.len() && (bytes[j].is_ascii_digit() || b".eE-+".contains(&bytes[j])) {
                j += 1;
            }
            starts.push((i, j));
            i = j;
        } else {
            i += 1;
        }
    }
    if starts.is_empty() {
        return src.to_string();
    }
    let (a, b) = starts[k % starts.len()];
    format!("{}{to}{}", &src[..a], &src[b..])
}

const NUMBERS: &[&str] = &[
    "0", "1e-30", "1e-7", "1e-3", "0.5", "2", "179", "1000", "1e6", "999999", "1000000", "1e11", "1e30",
];

proptest! {
    // A fixed seed: the same 300 cases every run (a timed property must not
    // pick new cases each time), and no shrinking of a time-out into
    // hundreds more slow cases.
    #![proptest_config(ProptestConfig {
        cases: 300,
        rng_seed: proptest::test_runner::RngSeed::Fixed(20_261_218),
        max_shrink_iters: 0,
        ..ProptestConfig::default()
    })]

    /// Up to four numbers of a shipped scenario changed to extreme values
    /// (pitches, counts, frame sizes, radii): with the default
    /// million-particle limit of `sabo check`, a refused scenario is
    /// refused within the bound, naming the file; an accepted one (a valid
    /// fill of up to a million particles) within the bound plus a linear
    /// time per particle.
    #[test]
    fn mutated_shipped_scenarios_are_checked_within_a_second(
        which in any::<usize>(),
        edits in prop::collection::vec((any::<usize>(), 0..NUMBERS.len()), 1..5),
    ) {
        let all = shipped();
        let (name, base) = &all[which % all.len()];
        let mut src = base.clone();
        for &(k, v) in &edits {
            src = set_number(&src, k, NUMBERS[v]);
        }
        let t0 = Instant::now();
        let r = load_str_with(&src, "case.ron", &LoadOptions::default());
        let took = t0.elapsed();
        match r {
            Err(e) => {
                prop_assert!(took < BOUND, "{name} with {edits:?}: refused in {took:?}");
                prop_assert!(e.to_string().starts_with("case.ron"), "{e}");
            }
            Ok(l) => {
                let n = l.particles.len() as u32;
                prop_assert!(took < BOUND + PER_PARTICLE * n, "{name} with {edits:?}: {n} particles in {took:?}");
            }
        }
    }
}
