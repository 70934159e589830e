//! The convergence figure (`convergence.svg`, `.png`): whether the run had
//! settled, from `wall_history.csv` ([`crate::history`]). Top panel: each
//! wall's normal force against time; bottom panel: the kinetic energy
//! against time on a log scale with the rest criterion's energy threshold
//! (dashed). Stage starts are grey vertical lines.

use super::chart::{Chart, Key, PALETTE, TICK_SIZE, legend, nice_range};
use super::font::Anchor;
use super::svg::Svg;
use crate::history::WallHistory;

/// The figure's size (px).
const SIZE: (f64, f64) = (680.0, 900.0);
/// The two plot rectangles: left, top, width, height (px).
const TOP: (f64, f64, f64, f64) = (78.0, 62.0, 560.0, 330.0);
const BOTTOM: (f64, f64, f64, f64) = (78.0, 500.0, 560.0, 330.0);

fn chart(x: (f64, f64), y: (f64, f64), r: (f64, f64, f64, f64)) -> Chart {
    Chart {
        x,
        x_step: None,
        y,
        left: r.0,
        top: r.1,
        width: r.2,
        height: r.3,
    }
}

/// The convergence figure of `history` (at least two rows) of the run
/// `scenario`.
pub fn convergence(scenario: &str, history: &WallHistory) -> String {
    let rows = &history.rows;
    let t_end = rows.last().map_or(1.0, |r| r.time_s);
    let x = (0.0, if t_end > 0.0 { t_end } else { 1.0 });
    let mut svg = Svg::new(SIZE.0, SIZE.1);

    // Top: normal forces (kN), the walls that were ever loaded.
    let loaded: Vec<usize> = (0..history.walls.len())
        .filter(|&k| rows.iter().any(|r| r.walls.get(k).is_some_and(|s| s.normal_n != 0.0)))
        .collect();
    let (mut lo, mut hi) = (0.0f64, 0.0f64);
    for r in rows {
        for &k in &loaded {
            let v = r.walls[k].normal_n / 1e3;
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    let top = chart(x, nice_range(lo, hi), TOP);
    top.axes(
        &mut svg,
        "time (s)",
        "wall normal force (kN)",
        &format!("Convergence: {scenario}"),
        "from the wall history: each wall's normal force Σ P_h (top), the kinetic energy (below)",
    );
    stage_lines(&mut svg, &top, history);
    let mut keys = Vec::new();
    svg.begin_clip("top", top.left, top.top, top.width, top.height);
    for (n, &k) in loaded.iter().enumerate() {
        let color = PALETTE[n % PALETTE.len()];
        let pts: Vec<(f64, f64)> = rows
            .iter()
            .map(|r| (top.px(r.time_s), top.py(r.walls[k].normal_n / 1e3)))
            .collect();
        svg.polyline(&pts, color, 1.8, "");
        keys.push((format!("{} wall", history.walls[k]), Key::Line(color, None)));
    }
    svg.end_group();
    legend(&mut svg, top.left + top.width, top.top, &keys);

    // Bottom: log10 of the kinetic energy and of its threshold.
    let log = |v: f64| if v > 0.0 { v.log10() } else { f64::NAN };
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for r in rows {
        for v in [log(r.kinetic_energy_j), log(r.rest_energy_threshold_j)] {
            if v.is_finite() {
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
    }
    if !lo.is_finite() {
        (lo, hi) = (-1.0, 0.0);
    }
    let y = (lo.floor(), hi.ceil().max(lo.floor() + 1.0));
    let bottom = chart(x, y, BOTTOM);
    bottom.axes(&mut svg, "time (s)", "log_{10} of the kinetic energy (J)", "", "");
    stage_lines(&mut svg, &bottom, history);
    svg.begin_clip("bottom", bottom.left, bottom.top, bottom.width, bottom.height);
    let curve = |f: &dyn Fn(&crate::history::HistoryRow) -> f64| -> Vec<Vec<(f64, f64)>> {
        // Broken where the value is undefined (zero energy, no criterion).
        let mut parts: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
        for r in rows {
            let v = log(f(r));
            if v.is_finite() {
                if let Some(p) = parts.last_mut() {
                    p.push((bottom.px(r.time_s), bottom.py(v)));
                }
            } else if parts.last().is_some_and(|p| !p.is_empty()) {
                parts.push(Vec::new());
            }
        }
        parts
    };
    let mut keys = vec![("kinetic energy".to_string(), Key::Line(PALETTE[0], None))];
    for p in curve(&|r| r.kinetic_energy_j) {
        svg.polyline(&p, PALETTE[0], 1.8, "");
    }
    let threshold = curve(&|r| r.rest_energy_threshold_j);
    if threshold.iter().any(|p| !p.is_empty()) {
        for p in threshold {
            svg.polyline(&p, "#000000", 1.5, r#"stroke-dasharray="7 4""#);
        }
        keys.push((
            "rest threshold: energy ratio × Σ m g d".to_string(),
            Key::Line("#000000", Some("7 4")),
        ));
    }
    svg.end_group();
    legend(&mut svg, bottom.left + bottom.width, bottom.top, &keys);
    let staged = history.rows.windows(2).any(|w| w[0].stage != w[1].stage);
    let note = if staged {
        "log scale: tick k is 10^{k} J; grey lines: stage starts"
    } else {
        "log scale: tick k is 10^{k} J"
    };
    svg.text(note, 0.5 * SIZE.0, SIZE.1 - 14.0, TICK_SIZE, Anchor::Middle, "#444444");
    svg.finish(&format!("Convergence: {scenario}"))
}

/// A grey vertical line where each stage after the first starts.
fn stage_lines(svg: &mut Svg, c: &Chart, history: &WallHistory) {
    for w in history.rows.windows(2) {
        if w[1].stage != w[0].stage {
            let x = c.px(w[0].time_s);
            svg.line(x, c.top, x, c.top + c.height, "#9a9a9a", 1.2, "");
        }
    }
}
