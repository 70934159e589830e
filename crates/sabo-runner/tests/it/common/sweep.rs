//! The small sweep of the sweep tests (local and MPI) and its helpers.

use std::path::{Path, PathBuf};

use serde_json::Value;

use super::{os, sabo, workdir};

/// Six equal-area ellipses dropped in a 0.6 m box for 1 s: they land and
/// touch the side walls, so K exists, in 10 000 steps of a tiny world.
pub const BASE: &str = r#"(
    name: "sweep-box",
    seed: 1,
    material: (density: "2.69 gf/cm^3", youngs_modulus: "750 kgf/cm^2", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.577),
    frame: (rectangle: (width: "0.6 m", height: "2 m")),
    fill: [Lattice(grain: EqualArea(radius: "7 cm", aspect_ratio: 1.0), arrangement: Square, spacing: Pitch(x: "20 cm", y: "20 cm"), first_row: "20 cm", count: 6, velocity: Random(max: "0.1 m/s"))],
    end: (time_limit: "1 s", rest: None),
    output: (pressure_bin: "14 cm"),
)
"#;

/// Friction x orientation, two seeds: eight variants.
pub const SWEEP: &str = r#"(
    name: "small",
    base: "base.ron",
    axes: [
        (name: "friction", path: "material.friction", values: [0.3, 0.6]),
        (name: "orientation", path: "fill[0].angle.Fixed", values: ["0 deg", "90 deg"], labels: ["flat", "upright"]),
        (name: "aspect", path: "fill[0].grain.aspect_ratio", values: [1.5]),
    ],
    replicates: (seeds: [1, 2]),
    figures: [(y: "k_depth_mean_side", x: "friction", lines: "orientation")],
)
"#;

/// Writes the base and `sweep` in a fresh folder; returns it.
pub fn setup(name: &str, sweep: &str) -> PathBuf {
    let dir = workdir("sweep-e2e", name);
    std::fs::write(dir.join("base.ron"), BASE).unwrap();
    std::fs::write(dir.join("sweep.ron"), sweep).unwrap();
    dir
}

/// `sabo sweep sweep.ron --out out --jobs N` in `dir`; returns the exit
/// code and stdout with stderr.
pub fn run_sweep(dir: &Path, jobs: &str) -> (i32, String) {
    let out = sabo(
        &[
            os("sweep"),
            os("sweep.ron"),
            os("--out"),
            os("out"),
            os("--jobs"),
            os(jobs),
            os("--no-progress"),
        ],
        dir,
    );
    let stdout = String::from_utf8_lossy(&out.stdout).into_owned();
    let stderr = String::from_utf8_lossy(&out.stderr);
    (out.status.code().unwrap_or(-1), format!("{stdout}\n{stderr}"))
}

/// `sweep.csv` as a header and rows of cells (no quoted cells here).
pub fn read_csv(path: &Path) -> (Vec<String>, Vec<Vec<String>>) {
    let text = std::fs::read_to_string(path).unwrap();
    let mut lines = text
        .lines()
        .map(|l| l.split(',').map(str::to_string).collect::<Vec<_>>());
    let header = lines.next().unwrap();
    (header, lines.collect())
}

/// A JSON file.
pub fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// Columns that differ between two runs of the same variant (clock time).
pub const CLOCK_COLUMNS: [&str; 1] = ["wall_time_s"];

/// The table without its clock columns.
pub fn without_clock(header: &[String], rows: &[Vec<String>]) -> Vec<Vec<String>> {
    let keep: Vec<usize> = (0..header.len())
        .filter(|&k| !CLOCK_COLUMNS.contains(&header[k].as_str()))
        .collect();
    rows.iter()
        .map(|r| keep.iter().map(|&k| r[k].clone()).collect())
        .collect()
}
