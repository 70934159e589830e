//! The heap of `sabo repose` at rest with its fitted slope
//! (`sabo_report::repose`): the particles, the free surface's column tops
//! and the fitted line, lengths at one scale on both axes so the drawn
//! slope is the measured angle.

use super::chart::{Chart, Key, TICK_SIZE, legend, nice_range};
use super::font::Anchor;
use super::svg::Svg;
use crate::record::ParticleRow;
use crate::repose::Slope;

/// Plot width (px); the height follows the heap's at the same scale.
const WIDTH: f64 = 760.0;

/// The figure: `particles` at rest, the surface points `surface` (column
/// centre, top) and the fitted `slope` (none: no line).
pub fn heap(title: &str, particles: &[ParticleRow], surface: &[(f64, f64)], slope: Option<&Slope>) -> String {
    let lo = particles
        .iter()
        .map(|p| p.position.x - p.a_m)
        .fold(f64::INFINITY, f64::min);
    let hi = particles
        .iter()
        .map(|p| p.position.x + p.a_m)
        .fold(f64::NEG_INFINITY, f64::max);
    let top = particles
        .iter()
        .map(|p| p.position.y + p.half_height())
        .fold(0.0, f64::max);
    let x = if hi > lo {
        nice_range(lo.min(0.0), hi)
    } else {
        (0.0, 1.0)
    };
    let y_hi = top.max(1e-3 * (x.1 - x.0));
    let height = (WIDTH * y_hi / (x.1 - x.0)).max(60.0);
    let chart = Chart {
        x,
        x_step: None,
        // The same metres per pixel as x.
        y: (0.0, height / WIDTH * (x.1 - x.0)),
        left: 70.0,
        top: 62.0,
        width: WIDTH,
        height,
    };
    let mut svg = Svg::new(WIDTH + 110.0, height + 150.0);
    let subtitle = match slope {
        Some(s) => format!(
            "angle of repose {:.2}° ± {:.2}° ({} surface columns, heap {:.3} m high)",
            s.angle_rad.to_degrees(),
            s.se_rad.to_degrees(),
            s.points,
            s.height_m
        ),
        None => "no slope fitted".to_string(),
    };
    chart.axes(&mut svg, "x (m)", "y (m)", title, &subtitle);
    svg.begin_clip("heap", chart.left, chart.top, chart.width, chart.height);
    let scale = chart.width / (chart.x.1 - chart.x.0);
    for p in particles {
        svg.ellipse(
            "particle",
            (chart.px(p.position.x), chart.py(p.position.y)),
            (p.a_m * scale, p.b_m * scale),
            -p.angle_rad.to_degrees(),
            "#d9d9d9",
            "#737373",
            0.6,
        );
    }
    for &(sx, sy) in surface {
        svg.circle(chart.px(sx), chart.py(sy), 2.5, "#2166ac", "none", 0.0);
    }
    let mut keys = vec![("column tops (free surface)".to_string(), Key::Dot("#2166ac"))];
    if let Some(s) = slope {
        let b = -s.angle_rad.tan();
        let at = |x: f64| s.centre_m.1 + b * (x - s.centre_m.0);
        let (x0, x1) = s.x_range_m;
        svg.line(
            chart.px(x0),
            chart.py(at(x0)),
            chart.px(x1),
            chart.py(at(x1)),
            "#b2182b",
            2.0,
            "",
        );
        keys.push(("fitted slope".to_string(), Key::Line("#b2182b", None)));
    }
    svg.end_group();
    legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    svg.text(
        "surface: the highest particle top per column of one mean diameter; fit between 20% and 80% of the heap's height",
        chart.left + 0.5 * chart.width,
        chart.top + chart.height + 52.0,
        TICK_SIZE,
        Anchor::Middle,
        "#444444",
    );
    svg.finish(title)
}
