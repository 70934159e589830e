//! `sabo sweep` end to end: a small sweep's folders and aggregate, resume
//! after unfinished variants, a bad value failing alone.

use crate::common;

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
            // The reference coefficients and the solid fraction.
            ("ref_k0_jaky", &summary["reference"]["k0_jaky"]),
            ("ref_ka_rankine", &summary["reference"]["ka_rankine"]),
            ("ref_ka_coulomb", &summary["reference"]["ka_coulomb"]),
            ("solid_fraction", &summary["solid_fraction"]["whole_fill"]),
        ] {
            assert!(same(cell(row, &header, column), number(value)), "{column}");
        }
        assert!(number(&summary["reference"]["ka_coulomb"]).is_finite());
        let side = number(&sides["depth"]["mean"]);
        with_k += usize::from(side.is_finite());
    }
    // The fill touches the side walls in most variants (otherwise the
    // comparison above compared empty cells only).
    assert!(with_k >= 4, "{with_k} of 8 variants with K");
    // The sweep's page links every variant's own page and holds the chart.
    let page = std::fs::read_to_string(out.join("results.html")).unwrap();
    for row in &rows {
        let link = format!("href=\"{}/results.html\"", row[1]);
        assert!(page.contains(&link), "{link}");
        assert!(out.join(&row[1]).join("results.html").is_file());
    }
    assert!(page.contains("id=\"fig-k_depth_mean_side_vs_friction_by_orientation\""));
    assert!(!page.contains("http"), "the page names no address");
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

/// Ensembles (`sabo run --seeds N`): the sweep machinery over one
/// scenario and its seeds.
mod ensembles {
    use std::path::{Path, PathBuf};

    use super::common::sweep::{BASE, json};
    use super::common::{os, sabo, workdir};

    /// The small box of the sweep tests, each member run for `time`.
    fn setup(name: &str, time: &str) -> PathBuf {
        let dir = workdir("ensemble-e2e", name);
        let base = BASE.replace(r#"time_limit: "1 s""#, &format!(r#"time_limit: "{time}""#));
        assert!(
            base.contains(&format!(r#"time_limit: "{time}""#)),
            "the time limit was set"
        );
        std::fs::write(dir.join("base.ron"), base).unwrap();
        dir
    }

    fn args<'a>(seeds: &'a str, jobs: &'a str) -> [&'a std::ffi::OsStr; 9] {
        [
            os("run"),
            os("base.ron"),
            os("--seeds"),
            os(seeds),
            os("--jobs"),
            os(jobs),
            os("--out"),
            os("out"),
            os("--no-progress"),
        ]
    }

    /// `sabo run base.ron --seeds N --jobs J --out out` in `dir`.
    fn run(dir: &Path, seeds: &str, jobs: &str) -> (i32, String) {
        let out = sabo(&args(seeds, jobs), dir);
        let text = format!(
            "{}\n{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        );
        (out.status.code().unwrap_or(-1), text)
    }

    /// A CSV file as a header and rows (no quoted cells in these files).
    fn table(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        let mut lines = text
            .lines()
            .map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>());
        (lines.next().unwrap(), lines.collect())
    }

    fn col(header: &[String], name: &str) -> usize {
        header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name}"))
    }

    fn number(cell: &str) -> f64 {
        if cell.is_empty() {
            f64::NAN
        } else {
            cell.parse().unwrap()
        }
    }

    /// The statistics of the test's own: sorted values, mean, sample sd,
    /// the q-quantile as the value at (n - 1) q linearly interpolated.
    fn stats(values: &[f64]) -> [f64; 6] {
        let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
        v.sort_by(f64::total_cmp);
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let sd = (v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / (n - 1.0)).sqrt();
        let q = |q: f64| {
            let pos = (n - 1.0) * q;
            let (lo, frac) = (pos.floor(), pos - pos.floor());
            let a = v[lo as usize];
            let b = v[(lo as usize + 1).min(v.len() - 1)];
            a + frac * (b - a)
        };
        [mean, sd, sd / n.sqrt(), q(0.5), q(0.05), q(0.95)]
    }

    /// Equal to a relative 1e-12: the ensemble sums the summary's numbers
    /// (the analysis' sums in the record's order), the test the CSV
    /// cells of the same contacts, in the same order, so they agree to
    /// the last bits but for the order of a few additions.
    fn close(a: f64, b: f64, what: &str) {
        let ok = (a.is_nan() && b.is_nan()) || (a - b).abs() <= 1e-12 * a.abs().max(b.abs()).max(1e-300);
        assert!(ok, "{what}: ensemble {a} vs recomputed {b}");
    }

    /// Median of the finite values.
    fn median(values: impl Iterator<Item = f64>) -> f64 {
        let v: Vec<f64> = values.filter(|x| x.is_finite()).collect();
        stats(&v)[3]
    }

    #[test]
    fn an_ensemble_gives_statistics_equal_to_a_recomputation_from_its_members_files() {
        let dir = setup("stats", "1 s");
        let (code, text) = run(&dir, "4", "2");
        assert_eq!(code, 0, "{text}");
        assert!(text.contains("height reading") && text.contains("+-"), "{text}");
        let out = dir.join("out");
        let ens = json(&out.join("ensemble.json"));
        assert_eq!(ens["finished"], 4, "{ens}");
        // The members ran with seeds 1..4 (the base's seed is 1) and
        // differ.
        let mut states = Vec::new();
        for seed in 1..=4u64 {
            let m = out.join(format!("seed-{seed}"));
            let src = std::fs::read_to_string(m.join("scenario.resolved.ron")).unwrap();
            let (s, _) = sabo_scenario::parse_str(&src, "resolved").unwrap();
            assert_eq!(s.seed, seed);
            assert!(s.ensemble.is_none(), "a member is one run");
            states.push(std::fs::read(m.join("particles.csv")).unwrap());
        }
        for i in 0..4 {
            for j in i + 1..4 {
                assert_ne!(
                    states[i],
                    states[j],
                    "seeds {} and {} gave the same state",
                    i + 1,
                    j + 1
                );
            }
        }
        // Each member's own warnings (its summary's diagnostics.warnings and
        // warnings) are in the ensemble's, prefixed with its folder, and in
        // ensemble_report.json's outcome of the member.
        let warnings: Vec<&str> = ens["warnings"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| w.as_str().unwrap())
            .collect();
        let report = json(&out.join("ensemble_report.json"));
        let mut seen = 0;
        for seed in 1..=4u64 {
            let m = json(&out.join(format!("seed-{seed}/summary.json")));
            let own: Vec<String> = ["diagnostics.warnings", "warnings"]
                .iter()
                .flat_map(|path| {
                    let v = path.split('.').fold(&m, |v, k| &v[k]);
                    v.as_array().cloned().unwrap_or_default()
                })
                .map(|w| w.as_str().unwrap().to_string())
                .collect();
            for w in &own {
                assert!(
                    warnings.contains(&format!("seed-{seed}: {w}").as_str()),
                    "{w} not in {warnings:?}"
                );
                seen += 1;
            }
            let outcome = &report["outcomes"][(seed - 1) as usize];
            assert_eq!(
                outcome["warnings"].as_array().map_or(0, Vec::len),
                own.len(),
                "{outcome}"
            );
        }
        assert!(seen > 0, "the test needs a member with a warning: {warnings:?}");
        // Each member's values, recomputed from its CSV files.
        let mut per_quantity: Vec<(String, String, Vec<f64>)> = Vec::new();
        let mut push = |q: &str, w: &str, v: f64| match per_quantity.iter_mut().find(|(a, b, _)| a == q && b == w) {
            Some((_, _, vs)) => vs.push(v),
            None => per_quantity.push((q.into(), w.into(), vec![v])),
        };
        for seed in 1..=4u64 {
            let m = out.join(format!("seed-{seed}"));
            let (h, rows) = table(&m.join("wall_contacts.csv"));
            for wall in ["bottom", "left", "right"] {
                let total: f64 = rows
                    .iter()
                    .filter(|r| r[col(&h, "wall")] == wall)
                    .map(|r| number(&r[col(&h, "normal_force_n")]))
                    .sum();
                push("normal_force_n", wall, total);
            }
            let (h, rows) = table(&m.join("earth_pressure_coefficient.csv"));
            for (reading, column) in [("k_height", "k_height"), ("k_depth", "k_depth")] {
                let k = |r: &Vec<String>| number(&r[col(&h, column)]);
                let all: Vec<f64> = rows.iter().map(k).filter(|x| x.is_finite()).collect();
                push(
                    &format!("{reading}_mean"),
                    "sides",
                    all.iter().sum::<f64>() / all.len() as f64,
                );
                push(&format!("{reading}_median"), "sides", median(all.iter().copied()));
                for wall in ["left", "right"] {
                    let mine: Vec<f64> = rows.iter().filter(|r| r[col(&h, "wall")] == wall).map(k).collect();
                    let finite: Vec<f64> = mine.iter().copied().filter(|x| x.is_finite()).collect();
                    push(
                        &format!("{reading}_mean"),
                        wall,
                        finite.iter().sum::<f64>() / finite.len() as f64,
                    );
                }
            }
        }
        let (h, rows) = table(&out.join("ensemble.csv"));
        let mut checked = 0;
        for (q, w, values) in &per_quantity {
            let row = rows
                .iter()
                .find(|r| r[0] == *q && r[1] == *w)
                .unwrap_or_else(|| panic!("no row {q} {w} in ensemble.csv"));
            let expect = stats(values);
            for (k, name) in ["mean", "sd", "se", "median", "p05", "p95"].iter().enumerate() {
                close(number(&row[col(&h, name)]), expect[k], &format!("{q} {w} {name}"));
            }
            checked += 1;
        }
        assert!(checked >= 9, "{checked} quantities checked");
        // The per-seed table holds each member's value.
        let (sh, srows) = table(&out.join("ensemble_seeds.csv"));
        for (q, w, values) in &per_quantity {
            let c = col(&sh, &format!("{q}_{w}"));
            for (r, v) in srows.iter().zip(values) {
                close(number(&r[c]), *v, &format!("{q} {w} per seed"));
            }
        }
        for f in [
            "ensemble_wall_pressure.svg",
            "ensemble_k_by_seed.svg",
            "ensemble_k_by_seed.png",
        ] {
            assert!(out.join(f).is_file(), "{f}");
        }
    }

    /// Every file of an ensemble folder but the clock's (summaries and
    /// reports hold wall times; checkpoints their clock), by relative
    /// path.
    fn files(root: &Path) -> Vec<(String, Vec<u8>)> {
        let mut out = Vec::new();
        let mut stack = vec![root.to_path_buf()];
        while let Some(d) = stack.pop() {
            for e in std::fs::read_dir(&d).unwrap() {
                let p = e.unwrap().path();
                let name = p.file_name().unwrap().to_string_lossy().into_owned();
                if p.is_dir() {
                    if name != "checkpoints" {
                        stack.push(p);
                    }
                } else if !["summary.json", "ensemble_report.json"].contains(&name.as_str()) {
                    let rel = p.strip_prefix(root).unwrap().display().to_string();
                    out.push((rel, std::fs::read(&p).unwrap()));
                }
            }
        }
        out.sort();
        out
    }

    #[test]
    fn one_and_two_jobs_give_the_same_files_and_a_killed_ensemble_resumes_only_its_missing_members() {
        let one = setup("jobs-1", "3 s");
        assert_eq!(run(&one, "3", "1").0, 0);
        let two = setup("jobs-2", "3 s");
        assert_eq!(run(&two, "3", "2").0, 0);
        let (a, b) = (files(&one.join("out")), files(&two.join("out")));
        assert!(a.len() > 20, "{} files", a.len());
        assert_eq!(a.len(), b.len());
        for ((na, ba), (nb, bb)) in a.iter().zip(&b) {
            assert_eq!(na, nb);
            assert!(ba == bb, "{na} differs between 1 and 2 jobs");
        }
        // Killed (SIGKILL) once the first member finished, one at a time.
        let dir = setup("killed", "3 s");
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_sabo"))
            .args(args("3", "1"))
            .current_dir(&dir)
            .env_remove("RUST_LOG")
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let first = dir.join("out/seed-1/summary.json");
        let start = std::time::Instant::now();
        while !first.is_file() && start.elapsed().as_secs() < 120 {
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        child.kill().unwrap();
        child.wait().unwrap();
        let done: Vec<u64> = (1..=3)
            .filter(|s| dir.join(format!("out/seed-{s}/summary.json")).is_file())
            .collect();
        assert!(
            done.contains(&1) && done.len() < 3,
            "finished before the kill: {done:?}"
        );
        assert!(
            !dir.join("out/ensemble.json").exists(),
            "no aggregate of a killed ensemble"
        );
        let kept = std::fs::read(&first).unwrap();
        let (code, text) = run(&dir, "3", "1");
        assert_eq!(code, 0, "{text}");
        let report = json(&dir.join("out/ensemble_report.json"));
        assert_eq!(report["skipped"], done.len(), "{report}");
        assert_eq!(report["finished"], 3 - done.len(), "{report}");
        assert_eq!(std::fs::read(&first).unwrap(), kept, "a finished member ran again");
        let c = files(&dir.join("out"));
        assert_eq!(a.len(), c.len());
        for ((na, ba), (nc, bc)) in a.iter().zip(&c) {
            assert_eq!(na, nc);
            assert!(ba == bc, "{na} differs between a resumed and an uninterrupted ensemble");
        }
    }

    #[test]
    fn seeds_come_from_the_scenario_unless_the_command_line_says_otherwise() {
        let dir = setup("scenario-field", "0.2 s");
        let src = std::fs::read_to_string(dir.join("base.ron")).unwrap();
        let with = src.replacen("seed: 1,", "seed: 1,\n    ensemble: (seeds: 2),", 1);
        std::fs::write(dir.join("base.ron"), with).unwrap();
        let out = sabo(
            &[os("run"), os("base.ron"), os("--out"), os("out"), os("--no-progress")],
            &dir,
        );
        assert_eq!(out.status.code(), Some(0), "{}", String::from_utf8_lossy(&out.stderr));
        assert!(dir.join("out/seed-2/summary.json").is_file() && dir.join("out/ensemble.json").is_file());
        // --seeds 1: one plain run into the folder.
        let out = sabo(
            &[
                os("run"),
                os("base.ron"),
                os("--seeds"),
                os("1"),
                os("--out"),
                os("plain"),
                os("--no-progress"),
            ],
            &dir,
        );
        assert_eq!(out.status.code(), Some(0));
        assert!(dir.join("plain/summary.json").is_file() && !dir.join("plain/seed-1").exists());
        // A bad count is bad input, named with its place.
        let bad = src.replacen("seed: 1,", "seed: 1,\n    ensemble: (seeds: 0),", 1);
        std::fs::write(dir.join("bad.ron"), bad).unwrap();
        let out = sabo(
            &[os("run"), os("bad.ron"), os("--out"), os("bad"), os("--no-progress")],
            &dir,
        );
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert!(
            err.contains("bad.ron:") && err.contains("ensemble.seeds") && err.contains("allowed"),
            "{err}"
        );
    }

    #[test]
    fn several_ensembles_in_one_pool_give_the_files_of_each_run_alone() {
        let dir = setup("many", "0.3 s");
        let alone = setup("many-alone", "0.3 s");
        assert_eq!(run(&alone, "2", "1").0, 0);
        let src = std::fs::read_to_string(dir.join("base.ron")).unwrap();
        let other = src.replacen("friction: 0.577", "friction: 0.3", 1);
        let specs = [
            sabo_runner::ensemble::EnsembleSpec {
                source: src,
                file: "base.ron".into(),
                seeds: 2,
                out: dir.join("one"),
            },
            sabo_runner::ensemble::EnsembleSpec {
                source: other,
                file: "other.ron".into(),
                seeds: 2,
                out: dir.join("two"),
            },
        ];
        let done = sabo_runner::ensemble::run_many(&specs, 2, &sabo_runner::LoadRegistry::new()).unwrap();
        assert_eq!(done.len(), 2);
        assert!(done.iter().all(|d| d.failures.is_empty()));
        // The first is the same ensemble as `sabo run --seeds 2` alone: the
        // same member files (the scenario file's header names its source,
        // which differs in case only by the folder the test runs in).
        for f in [
            "seed-1/particles.csv",
            "seed-2/wall_contacts.csv",
            "ensemble.csv",
            "ensemble_seeds.csv",
        ] {
            assert_eq!(
                std::fs::read(dir.join("one").join(f)).unwrap(),
                std::fs::read(alone.join("out").join(f)).unwrap(),
                "{f}"
            );
        }
        // The second ran with its own friction.
        let e = json(&dir.join("two/ensemble.json"));
        assert_eq!(e["finished"], 2, "{e}");
        let resolved = std::fs::read_to_string(dir.join("two/seed-1/scenario.resolved.ron")).unwrap();
        assert!(resolved.contains("friction: 0.3"), "{resolved}");
    }
}
