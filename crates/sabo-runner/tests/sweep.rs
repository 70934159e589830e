//! `sabo sweep` end to end: a small sweep's folders and aggregate, resume
//! after unfinished variants, a bad value failing alone.

mod common;

use common::sweep::{SWEEP, json, read_csv, run_sweep, setup, without_clock};

/// A cell as the number it holds (empty: NaN).
fn cell(row: &[String], header: &[String], name: &str) -> f64 {
    let k = header
        .iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"));
    if row[k].is_empty() {
        f64::NAN
    } else {
        row[k].parse().unwrap()
    }
}

/// Equal as numbers, NaN equal to NaN (an empty cell and a `null`).
fn same(a: f64, b: f64) -> bool {
    a == b || (a.is_nan() && b.is_nan())
}

#[test]
fn small_sweep_writes_every_variant_and_an_aggregate_equal_to_the_summaries() {
    let dir = setup("small", SWEEP);
    let (code, text) = run_sweep(&dir, "2");
    assert_eq!(code, 0, "{text}");
    let out = dir.join("out");
    let (header, rows) = read_csv(&out.join("sweep.csv"));
    assert_eq!(rows.len(), 8, "{header:?}");
    assert!(out.join("k_depth_mean_side_vs_friction_by_orientation.svg").is_file());
    assert!(out.join("k_depth_mean_side_vs_friction_by_orientation.png").is_file());
    let mut with_k = 0;
    for row in &rows {
        let folder = out.join(&row[1]);
        let summary = json(&folder.join("summary.json"));
        // The axis values went into the variant's resolved scenario.
        let src = std::fs::read_to_string(folder.join("scenario.resolved.ron")).unwrap();
        let (s, _) = sabo_scenario::parse_str(&src, "resolved").unwrap();
        assert_eq!(s.material.friction, cell(row, &header, "friction"));
        assert_eq!(s.seed as f64, cell(row, &header, "seed"));
        // The aggregate holds the summary's numbers exactly.
        for k in ["wall_time_s", "simulated_time_s", "steps", "particles"] {
            assert_eq!(cell(row, &header, k), summary[k].as_f64().unwrap(), "{k}");
        }
        let k_col = header.iter().position(|h| h == "end_reason").unwrap();
        assert_eq!(row[k_col], summary["end_reason"].as_str().unwrap());
        let number = |v: &serde_json::Value| v.as_f64().unwrap_or(f64::NAN);
        let mut walls = 0;
        for w in summary["walls"].as_array().unwrap() {
            let Some(k) = w.get("earth_pressure_coefficient") else {
                continue;
            };
            let name = w["name"].as_str().unwrap();
            for (column, value) in [
                ("k_height_mean", &k["height"]["mean"]),
                ("k_height_median", &k["height"]["median"]),
                ("k_depth_mean", &k["depth"]["mean"]),
                ("k_depth_median", &k["depth"]["median"]),
                ("k_depth_sd", &k["depth"]["std_dev"]),
                ("k_aggregate", &k["aggregate"]),
                ("k_count", &k["depth"]["count"]),
            ] {
                let column = format!("{column}_{name}");
                assert!(same(cell(row, &header, &column), number(value)), "{column}");
            }
            walls += 1;
        }
        assert_eq!(walls, 2, "two side walls");
        let sides = &summary["earth_pressure_coefficient_sides"];
        assert_eq!(sides["walls"].as_u64(), Some(2));
        for (column, value) in [
            ("k_height_mean_side", &sides["height"]["mean"]),
            ("k_height_median_side", &sides["height"]["median"]),
            ("k_depth_mean_side", &sides["depth"]["mean"]),
            ("k_depth_median_side", &sides["depth"]["median"]),
            ("k_aggregate_side", &sides["aggregate"]),
        ] {
            assert!(same(cell(row, &header, column), number(value)), "{column}");
        }
        let side = number(&sides["depth"]["mean"]);
        with_k += usize::from(side.is_finite());
    }
    // The fill touches the side walls in most variants (otherwise the
    // comparison above compared empty cells only).
    assert!(with_k >= 4, "{with_k} of 8 variants with K");
}

#[test]
fn a_resumed_sweep_runs_only_the_unfinished_variants_and_aggregates_alike() {
    let whole = setup("resume-whole", SWEEP);
    assert_eq!(run_sweep(&whole, "2").0, 0);
    let dir = setup("resume-parts", SWEEP);
    assert_eq!(run_sweep(&dir, "1").0, 0);
    let out = dir.join("out");
    // Unfinished variants: one killed before its summary, one interrupted.
    std::fs::remove_file(out.join("v001/summary.json")).unwrap();
    let path = out.join("v006/summary.json");
    let mut s = json(&path);
    s["status"] = "interrupted".into();
    std::fs::write(&path, serde_json::to_string(&s).unwrap()).unwrap();
    let before: Vec<(String, Vec<u8>)> = (0..8)
        .filter(|k| ![1, 6].contains(k))
        .map(|k| {
            let f = format!("v{k:03}/summary.json");
            let bytes = std::fs::read(out.join(&f)).unwrap();
            (f, bytes)
        })
        .collect();
    let (code, text) = run_sweep(&dir, "2");
    assert_eq!(code, 0, "{text}");
    let report = json(&out.join("sweep_report.json"));
    assert_eq!(report["finished"], 2, "{report}");
    assert_eq!(report["skipped"], 6, "{report}");
    for k in [1, 6] {
        assert_eq!(report["outcomes"][k]["outcome"], "finished", "{report}");
    }
    // The finished ones were not run again: their summaries are the same
    // bytes (their wall time included).
    for (f, bytes) in before {
        assert_eq!(std::fs::read(out.join(&f)).unwrap(), bytes, "{f} was rewritten");
    }
    let (h1, r1) = read_csv(&whole.join("out/sweep.csv"));
    let (h2, r2) = read_csv(&out.join("sweep.csv"));
    assert_eq!(h1, h2);
    // Bitwise the same results, with 2 workers at once and with 1 then
    // 2: only the clock differs.
    assert_eq!(without_clock(&h1, &r1), without_clock(&h2, &r2));
}

#[test]
fn a_variant_with_a_bad_value_fails_alone_with_its_error_in_the_report() {
    let sweep = r#"(
        name: "bad",
        base: "base.ron",
        axes: [(name: "aspect", path: "fill[0].grain.aspect_ratio", values: [1.5, 20.0, "abc"])],
    )"#;
    let dir = setup("bad-value", sweep);
    let (code, text) = run_sweep(&dir, "2");
    assert_eq!(code, 2, "{text}");
    let out = dir.join("out");
    let report = json(&out.join("sweep_report.json"));
    assert_eq!(report["failed"], 2, "{report}");
    assert_eq!(report["outcomes"][0]["outcome"], "finished", "{report}");
    assert!(out.join("v000/summary.json").is_file());
    for k in [1, 2] {
        let why = report["outcomes"][k]["outcome"]["failed"].as_str().unwrap();
        assert!(
            why.contains(&format!("variant v00{k}")) && why.contains("aspect_ratio") && why.contains("allowed"),
            "{why}"
        );
        assert!(text.contains(&format!("FAILED v00{k}")), "{text}");
        assert!(!out.join(format!("v00{k}/summary.json")).exists());
    }
    // The loader's own range check names the variant's scenario file.
    let why = report["outcomes"][1]["outcome"]["failed"].as_str().unwrap();
    assert!(why.contains("v001/scenario.ron") && why.contains("[1, 10]"), "{why}");
    let (header, rows) = read_csv(&out.join("sweep.csv"));
    let status = header.iter().position(|h| h == "status").unwrap();
    let statuses: Vec<&str> = rows.iter().map(|r| r[status].as_str()).collect();
    assert_eq!(statuses, ["finished", "invalid", "invalid"]);
}

/// Without the `mpi` feature, a sweep started as one of several MPI ranks
/// refuses to run (each rank would run every variant into one folder).
#[cfg(not(feature = "mpi"))]
#[test]
fn a_sweep_under_mpirun_without_the_mpi_feature_refuses_with_a_clear_error() {
    use common::{os, sabo_env};
    let one = r#"(name: "one", base: "base.ron", axes: [(name: "aspect", path: "fill[0].grain.aspect_ratio", values: [1.5])])"#;
    let dir = setup("mpi-refusal", one);
    let args = [
        os("sweep"),
        os("sweep.ron"),
        os("--out"),
        os("out"),
        os("--no-progress"),
    ];
    let out = sabo_env(&args, &dir, &[("OMPI_COMM_WORLD_SIZE", "2")]);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{stderr}");
    assert!(
        stderr.contains("one of 2 ranks")
            && stderr.contains("OMPI_COMM_WORLD_SIZE=2")
            && stderr.contains("--features mpi"),
        "{stderr}"
    );
    assert!(!dir.join("out").exists(), "nothing ran");
    // One rank is no launch of several: the sweep runs.
    let out = sabo_env(&args, &dir, &[("OMPI_COMM_WORLD_SIZE", "1")]);
    assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
}
