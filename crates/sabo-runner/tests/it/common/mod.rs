//! Helpers of the runner's end-to-end tests: run the `sabo` binary, make
//! a fresh folder.

pub mod sweep;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Runs the `sabo` binary with `args` in `cwd` (no `RUST_LOG`).
pub fn sabo(args: &[&std::ffi::OsStr], cwd: &Path) -> Output {
    sabo_env(args, cwd, &[])
}

/// Runs the `sabo` binary with `args` in `cwd` with the variables `env`
/// set (no `RUST_LOG`).
pub fn sabo_env(args: &[&std::ffi::OsStr], cwd: &Path, env: &[(&str, &str)]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sabo"))
        .args(args)
        .current_dir(cwd)
        .env_remove("RUST_LOG")
        .envs(env.iter().copied())
        .output()
        .unwrap()
}

/// A fresh, empty folder `group/name` under the test target folder.
pub fn workdir(group: &str, name: &str) -> PathBuf {
    let d = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(group).join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `s` as an argument.
pub fn os(s: &str) -> &std::ffi::OsStr {
    std::ffi::OsStr::new(s)
}

/// Asserts that `wall_history.csv` in the results folder `dir` has rows in
/// time order and that its last row is the end of the run as
/// `summary.json` states it: its step and time, and each wall's force
/// components, normal and tangential force and contacts exactly (the same
/// numbers, both written in their shortest round-trip form). Returns the
/// history.
pub fn assert_history_ends_at_the_summary(dir: &Path) -> sabo_report::history::WallHistory {
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    let walls = s["walls"].as_array().unwrap();
    let names: Vec<String> = walls.iter().map(|w| w["name"].as_str().unwrap().to_string()).collect();
    let text = std::fs::read_to_string(dir.join("wall_history.csv")).unwrap();
    let h = sabo_report::history::WallHistory::parse(&text, "wall_history.csv", &names).unwrap();
    assert!(
        h.rows
            .windows(2)
            .all(|w| w[0].time_s < w[1].time_s && w[0].step < w[1].step)
    );
    let last = h.rows.last().expect("a row at the end of the run");
    assert_eq!(last.step, s["steps"].as_u64().unwrap());
    assert_eq!(last.time_s, s["simulated_time_s"].as_f64().unwrap());
    for (w, got) in walls.iter().zip(&last.walls) {
        let num = |k: &str| w[k].as_f64().unwrap();
        assert_eq!(
            (
                got.fx_n,
                got.fy_n,
                got.normal_n,
                got.tangential_n,
                u64::from(got.contacts)
            ),
            (
                num("force_x_n"),
                num("force_y_n"),
                num("normal_force_n"),
                num("tangential_force_n"),
                w["contacts"].as_u64().unwrap()
            ),
            "wall {}",
            w["name"]
        );
    }
    let c = &s["convergence"];
    assert_eq!(c["rows"].as_u64().unwrap() as usize, h.rows.len());
    assert_eq!(c["window_end_s"].as_f64().unwrap(), last.time_s);
    h
}
