//! Staged runs: a fill settles with all walls, then the back wall is taken
//! away and a back pressure (or a servo wall) takes its place; each stage
//! ends at rest and writes its own results, and at the new rest the fill
//! is in horizontal equilibrium.

use crate::common;

use std::path::PathBuf;

use sabo_runner::cli::RunArgs;
use sabo_runner::output::{EndReason, Summary};

/// Twenty discs in a 0.6 m frame: settle, then `STAGE2` (shared with the
/// worked example's test).
const STAGED: &str = include_str!("data/staged-box.ron");

/// Runs STAGED with `stage2` in a fresh folder `name`; returns the folder
/// and the summary.
fn run(name: &str, stage2: &str) -> (PathBuf, Summary) {
    let dir = common::workdir("stages", name);
    let path = dir.join("staged.ron");
    std::fs::write(&path, STAGED.replace("STAGE2", stage2)).unwrap();
    let out = dir.join("out");
    let report = sabo_runner::run_command::run(&RunArgs {
        scenario: Some(path),
        out: Some(out.clone()),
        threads: Some(1),
        no_progress: true,
        ..RunArgs::default()
    })
    .unwrap_or_else(|e| panic!("{e}"));
    (out, report.summary)
}

#[test]
fn back_pressure_stage_reaches_horizontal_equilibrium() {
    let p = 5000.0;
    let (out, s) = run(
        "back-pressure",
        r#"(name: "back-pressure", remove_walls: ["left"], loads: [
            BackPressure(side: Left, pressure: "5 kPa", band_height: "2 cm", ramp: (time: "0.5 s", from: WallAtRest("left"))),
        ])"#,
    );
    // Both stages ended at rest, one after the other, each with its folder.
    assert_eq!(s.stages.len(), 2);
    for st in &s.stages {
        assert_eq!(st.end_reason, EndReason::Rest, "stage {}", st.name);
        assert!(out.join(&st.folder).join("summary.json").is_file());
    }
    assert_eq!(s.stages[0].end_time_s, s.stages[1].start_time_s);
    // Rest is not declared before the ramp is done.
    assert!(s.stages[1].end_time_s - s.stages[1].start_time_s >= 0.5);
    let load = &s.loads[0];
    assert_eq!(load.kind, "back_pressure");
    // Applied = p times the exposed height times the thickness (1 m), to
    // round-off of the band sum.
    assert!((load.force_x_n - p * load.exposed_height_m).abs() <= 1e-9 * load.force_x_n);
    // The loaded height H_s is the fill's height when the stage started
    // (the default), fixed: that of stage 1's end.
    let stage1: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join(&s.stages[0].folder).join("summary.json")).unwrap())
            .unwrap();
    let h_s = load.loaded_height_m.expect("a back pressure reports its loaded height");
    let h1 = stage1["fill"]["height_m"].as_f64().unwrap();
    assert!((h_s - h1).abs() <= 1e-12 * h1, "H_s {h_s}, stage 1's H {h1}");
    // The exposed height is H_s (no gap at the open side of a settled
    // fill, and the fill still reaches H_s somewhere).
    assert!(
        (load.exposed_height_m - h_s).abs() <= 1e-9 * h_s,
        "{} vs {h_s}",
        load.exposed_height_m
    );
    // p / (gamma H) = p B t / W.
    let gamma_h = s.fill.unit_weight_n_per_m3 * s.fill.height_m;
    let ratio = load.pressure_over_gamma_h.unwrap();
    assert!((ratio - p / gamma_h).abs() <= 1e-9 * ratio, "{ratio}");
    // Horizontal equilibrium of the fill at rest: the rest criterion bounds
    // the unbalanced force by 1e-4 of the weight, far inside the 1% asked.
    let eq = s.horizontal_equilibrium.as_ref().expect("an equilibrium with a load");
    let share = |w: &str| eq.walls.iter().find(|x| x.wall == w).unwrap().share;
    assert!(eq.residual_over_applied.abs() <= 0.01, "{eq:?}");
    assert!((share("right") + share("bottom") - 1.0).abs() <= 0.01, "{eq:?}");
    assert_eq!(share("left"), 0.0, "the removed wall carries nothing");
    assert!(share("right") > 0.5, "the front wall holds most of it: {eq:?}");
    // Fig. 8 (c): the front wall's profile per back pressure is reported.
    assert_eq!(s.front_pressure.len(), 1);
    assert_eq!(s.front_pressure[0].wall, "right");
    assert!(out.join("front_pressure.csv").is_file());
    // `sabo report --compare` draws the front walls of several runs in
    // thirds of H per p: here the same run twice, its summary's thirds.
    let cmp = out.join("compare");
    sabo_runner::output::compare_dirs(&[out.clone(), out.clone()], &cmp).unwrap();
    let table = std::fs::read_to_string(cmp.join("front_pressure_comparison.csv")).unwrap();
    let rows: Vec<&str> = table.lines().skip(1).collect();
    assert_eq!(rows.len(), 6, "{table}");
    let lower: f64 = rows[0].rsplit(',').nth(1).unwrap().parse().unwrap();
    assert_eq!(lower, s.front_pressure[0].lower_third_pa / p, "{table}");
    // The first stage has no load, hence no equilibrium entry.
    let first: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stage-1-fill/summary.json")).unwrap()).unwrap();
    assert!(first.get("loads").is_none() && first.get("horizontal_equilibrium").is_none());
    // The removed wall is named in the summary, read back as removed by
    // `sabo report DIR` and drawn dashed where it was, in the final state
    // only.
    assert_eq!(s.removed_walls, ["left"]);
    assert!(first.get("removed_walls").is_none());
    let chains = |dir: &std::path::Path| {
        let (_, _, record) = sabo_runner::output::read_run(dir).unwrap();
        let left = record.walls.iter().find(|w| w.name == "left").unwrap().removed;
        let svg = sabo_report::figures::force_chains(&record, &sabo_report::analyse(&record));
        (left, svg.contains("stroke-dasharray=\"8 6\""))
    };
    assert_eq!(chains(&out), (true, true));
    assert_eq!(chains(&out.join("stage-1-fill")), (false, false));

    // `--compare` leaves the removed wall out: the run's side-wall mean
    // is the front wall's own profile, whose merged bins (equal widths,
    // so each merged bin's mean times its length is its load per t) hold
    // the front wall's whole normal force; averaged in as zero, the
    // removed wall halved it (t = 1 m; to round-off of the sums).
    let rows: Vec<Vec<f64>> = std::fs::read_to_string(cmp.join("pressure_comparison.csv"))
        .unwrap()
        .lines()
        .skip(1)
        .map(|l| l.split(',').skip(1).map(|c| c.parse().unwrap()).collect())
        .collect();
    assert!(rows.iter().all(|r| r[3] == 1.0), "one side wall in every bin: {rows:?}");
    // The comparison above is of the run twice: half its rows are one run.
    assert_eq!(rows.len() % 2, 0);
    let thrust: f64 = rows[..rows.len() / 2].iter().map(|r| r[4] * (r[1] - r[0])).sum();
    let right = s.walls.iter().find(|w| w.name == "right").unwrap();
    assert!(
        (thrust - right.normal_force_n).abs() <= 1e-9 * right.normal_force_n,
        "{thrust} vs {}",
        right.normal_force_n
    );

    // wall_history.csv: the run's, with both stages, ends at the run's
    // summary; each stage folder's holds its stage's rows and ends at its
    // summary, and the run's history has the same row there.
    let h = common::assert_history_ends_at_the_summary(&out);
    assert_eq!(h.rows.first().unwrap().stage, 1);
    assert_eq!(h.rows.last().unwrap().stage, 2);
    let h1 = common::assert_history_ends_at_the_summary(&out.join("stage-1-fill"));
    assert!(h1.rows.iter().all(|r| r.stage == 1));
    assert_eq!(h.stage(1).to_csv(), h1.to_csv());

    // The balance includes every applied load: at rest the particles'
    // forces sum to at most the rest criterion's unbalanced force (1e-4 of
    // the weight), so walls + back pressure + weight close to 1e-3 of the
    // weight and of the applied force, at the end of every stage; the
    // walls-only check leaves the back pressure out and reads it as a
    // failure (its x sum is the applied force, some 0.3 W).
    for dir in [out.clone(), out.join("stage-1-fill")] {
        let v: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
        let b = &v["balance"];
        for key in ["x_over_weight", "y_over_weight"] {
            let r = b[key].as_f64().unwrap();
            assert!(r.abs() <= 1e-3, "{}: {key} = {r}", dir.display());
        }
        assert!(dir.join("wall_design.csv").is_file());
    }
    assert!(s.balance.over_applied <= 1e-3, "{:?}", s.balance);
    assert_eq!(s.balance.applied_x_n, load.force_x_n);
    assert!(
        s.conservation.horizontal_wall_force_sum_over_weight.abs() > 0.1,
        "without the load the balance reads open: {:?}",
        s.conservation
    );
    // The removed wall is listed as removed, with no K and no design
    // numbers; in stage 1 it was in place.
    let left = s.walls.iter().find(|w| w.name == "left").unwrap();
    assert_eq!(left.status, "removed");
    assert!(left.earth_pressure_coefficient.is_none() && left.design.is_none());
    let left1 = first["walls"]
        .as_array()
        .unwrap()
        .iter()
        .find(|w| w["name"] == "left")
        .unwrap();
    assert_eq!(left1["status"], "in_place");
    // The front wall's thrust per back pressure: a vertical wall's thrust
    // is its x force, so its ratio to the applied force is its share of
    // the horizontal equilibrium (to round-off); its height of application
    // lies within the fill.
    let f = &s.front_pressure[0];
    assert!((f.thrust_over_applied - share("right")).abs() <= 1e-12, "{f:?}");
    assert!((f.thrust_per_back_pressure_m - f.thrust_n / p).abs() <= 1e-12 * f.thrust_n / p);
    assert!(
        f.height_of_application_m > 0.0 && f.height_of_application_m < s.fill.height_m,
        "{f:?}"
    );
    assert!((f.moment_about_foot_n_m - f.thrust_n * f.height_of_application_m).abs() <= 1e-9 * f.moment_about_foot_n_m);
}

#[test]
fn servo_wall_holds_its_target_at_rest() {
    let (out, s) = run(
        "servo",
        r#"(name: "servo", loads: [
            ServoWall(wall: "right", pressure: "8 kPa", max_speed: "2 mm/s", ramp: (time: "0.5 s", from: WallAtRest("right"))),
        ])"#,
    );
    assert_eq!(s.stages[1].end_reason, EndReason::Rest);
    let servo = s.loads[0].servo.as_ref().expect("a servo wall");
    // Target: 8 kPa times the fill height on the wall times t = 1 m.
    assert!((servo.target_n - 8000.0 * s.loads[0].exposed_height_m).abs() <= 1e-9 * servo.target_n);
    assert!(servo.relative_error.abs() <= 0.02, "{servo:?}");
    // The fill's own account agrees: the wall's normal force from the
    // contact table is the servo's measured force.
    let right = s.walls.iter().find(|w| w.name == "right").unwrap();
    assert!(
        (right.normal_force_n - servo.target_n).abs() <= 0.02 * servo.target_n,
        "{right:?}"
    );
    // The wall moved; `sabo report` rebuilds the run's and the stage's
    // folders byte for byte, the wall where it ended.
    assert_eq!(s.moved_walls.len(), 1);
    for folder in [out.clone(), out.join(&s.stages[1].folder)] {
        let before = std::fs::read(folder.join("summary.json")).unwrap();
        let pressure = std::fs::read(folder.join("wall_pressure.csv")).unwrap();
        sabo_runner::output::report_dir(&folder).unwrap();
        assert_eq!(
            std::fs::read(folder.join("summary.json")).unwrap(),
            before,
            "{}",
            folder.display()
        );
        assert_eq!(std::fs::read(folder.join("wall_pressure.csv")).unwrap(), pressure);
    }
}

/// STAGED with a lid (`frame.walls`) at `lid` m that stage 2 adds, after
/// the back wall is replaced by a back pressure of 30 kPa.
fn with_lid(name: &str, lid: &str) -> (PathBuf, Result<sabo_runner::driver::Report, String>) {
    let dir = common::workdir("stages", name);
    let path = dir.join("staged.ron");
    let src = STAGED
        .replace(
            r#"frame: (rectangle: (width: "0.6 m", height: "2 m")),"#,
            &format!(
                r#"frame: (rectangle: (width: "0.6 m", height: "2 m"), walls: [(name: "lid", start: ("0.6 m", "{lid} m"), end: ("0 m", "{lid} m"))]),"#
            ),
        )
        .replace(
            "STAGE2",
            r#"(name: "closed", remove_walls: ["left"], add_walls: ["lid"], loads: [
                BackPressure(side: Left, pressure: "30 kPa", band_height: "2 cm", ramp: (time: "0.5 s", from: WallAtRest("left"))),
            ])"#,
        );
    assert!(src.contains("\"lid\""), "the stages scene changed");
    std::fs::write(&path, src).unwrap();
    let out = dir.join("out");
    let report = sabo_runner::run_command::run(&RunArgs {
        scenario: Some(path),
        out: Some(out.clone()),
        threads: Some(1),
        no_progress: true,
        ..RunArgs::default()
    })
    .map_err(|e| e.to_string());
    (out, report)
}

#[test]
fn a_stage_adds_a_lid_above_the_settled_fill() {
    // The discs start in rows up to 0.9 m and settle to 0.727 m: a lid at
    // 0.74 m, absent in stage 1, lets them fall through its height.
    let (out, report) = with_lid("lid", "0.74");
    let s = report.unwrap_or_else(|e| panic!("{e}")).summary;
    let first: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stage-1-fill/summary.json")).unwrap()).unwrap();
    let first_h = first["fill"]["height_m"].as_f64().unwrap();
    assert!(first_h < 0.74 && first_h > 0.6, "settled at {first_h}");
    // Absent in stage 1: listed as removed, no contacts.
    assert_eq!(first["removed_walls"], serde_json::json!(["lid"]));
    let lid1 = first["walls"]
        .as_array()
        .unwrap()
        .iter()
        .find(|w| w["name"] == "lid")
        .unwrap();
    assert_eq!(lid1["contacts"], 0);
    // In place in stage 2: the fill, pushed by 30 kPa against the front,
    // heaps up against the lid and no higher, and the lid carries a load.
    assert_eq!(s.removed_walls, ["left"]);
    let lid = s.walls.iter().find(|w| w.name == "lid").unwrap();
    assert!(lid.contacts > 0 && lid.force_y_n > 0.0, "{lid:?}");
    assert!(s.fill.height_m <= 0.74 + 1e-3, "fill height {}", s.fill.height_m);
    assert_eq!(s.stages[1].end_reason, EndReason::Rest);
}

#[test]
fn a_lid_that_would_cut_the_fill_is_refused() {
    let (_, report) = with_lid("lid-low", "0.70");
    let e = report.expect_err("a lid below the fill's top is refused");
    assert!(
        e.contains("wall `lid` cannot be added: particle") && e.contains("clear of the fill"),
        "{e}"
    );
}

/// The built-in surcharge: a second stage puts `q` on the settled fill's
/// top. It applies `q` times its exposed width times `t` (t = 1 m) straight
/// down, over the frame's width `B` (the fill spans it), the balance
/// closes with it (floor + walls = weight + q B t), and the report reads it
/// as the surcharge `q` on the fill top.
#[test]
fn a_surcharge_stage_closes_the_balance_with_q_b_t() {
    let q = 5000.0;
    let b = 0.6;
    let (out, s) = run(
        "surcharge",
        r#"(name: "surcharge", loads: [
            Surcharge(pressure: "5 kPa", band_width: "2 cm", ramp: (time: "0.5 s")),
        ])"#,
    );
    assert_eq!(s.stages.len(), 2);
    for st in &s.stages {
        assert_eq!(st.end_reason, EndReason::Rest, "stage {}", st.name);
    }
    // Rest is not declared before the ramp is done.
    assert!(s.stages[1].end_time_s - s.stages[1].start_time_s >= 0.5);
    let load = &s.loads[0];
    assert_eq!(load.kind, "surcharge");
    assert_eq!(load.pressure_pa, q);
    assert_eq!(load.force_x_n, 0.0);
    // Applied = -q times the exposed width (round-off of the column sum).
    assert!(
        (load.force_y_n + q * load.exposed_height_m).abs() <= 1e-9 * q * b,
        "{load:?}"
    );
    // The exposed width is the frame's width: some particle touches each
    // side wall at rest, so the fill's horizontal extent reaches both ends
    // of the range, where the columns are clipped (to round-off of the
    // column edges).
    assert!((load.exposed_height_m - b).abs() <= 1e-9, "{load:?}");
    // Balance with the load: at rest the particles' forces sum to at most
    // the rest criterion's unbalanced force (1e-4 of the weight), so floor
    // + walls = weight + q B t to 1e-3 of the weight and of the load; the
    // walls-only check reads the surcharge as an error of q B t / W.
    assert!(s.balance.x_over_weight.abs() <= 1e-3, "{:?}", s.balance);
    assert!(s.balance.y_over_weight.abs() <= 1e-3, "{:?}", s.balance);
    assert!(s.balance.over_applied <= 1e-3, "{:?}", s.balance);
    let w = s.fill.weight_n;
    let walls_only = s.conservation.vertical_wall_load_minus_weight_over_weight;
    assert!(
        (walls_only - q * b / w).abs() <= 1e-3,
        "walls only {walls_only} against q B t / W = {}",
        q * b / w
    );
    // K's depth reading takes the surcharge: the summary's fill carries q.
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let sq = v["fill"]["surcharge_pa"].as_f64().expect("the fill's surcharge");
    assert!((sq - q).abs() <= 1e-9 * q, "{sq}");
    // The first stage has no load.
    let first: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("stage-1-fill/summary.json")).unwrap()).unwrap();
    assert!(first.get("loads").is_none());
}
