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
    let (lo, hi) = crate::record::x_extent(particles);
    let top = particles
        .iter()
        .map(|p| p.position.y + p.half_height())
        .fold(0.0, f64::max);
    // From the left wall at 0: a particle pressed into it by a fraction
    // of its size does not open a whole step of axis.
    let a_max = particles.iter().map(|p| p.a_m).fold(0.0, f64::max);
    let lo = if lo > -a_max { 0.0 } else { lo };
    let x = if hi > lo { nice_range(lo, hi) } else { (0.0, 1.0) };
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
        chart.top + chart.height + 72.0,
        TICK_SIZE,
        Anchor::Middle,
        "#444444",
    );
    svg.finish(title)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The heap figure draws every particle, every column top and the
    /// fitted line, at one scale on both axes: the line's drawn slope is
    /// the angle fitted.
    #[test]
    fn the_heap_figure_draws_the_particles_and_the_fitted_slope() {
        let row = |x: f64, y: f64| ParticleRow {
            index: 0,
            position: sabo_core::DVec2::new(x, y),
            angle_rad: 0.0,
            a_m: 0.02,
            b_m: 0.02,
            velocity: sabo_core::DVec2::ZERO,
            angular_velocity: 0.0,
            force: sabo_core::DVec2::ZERO,
            moment: 0.0,
            mass_kg: 1.0,
        };
        // A staircase falling 0.02 m per column of 0.04 m (each disc in
        // the middle of its column): slope atan(1/2).
        let particles: Vec<ParticleRow> = (0..20)
            .map(|k| row(0.04 * k as f64 + 0.02, 0.4 - 0.02 * k as f64))
            .collect();
        let top = crate::repose::surface(&particles, 0.04);
        let slope = crate::repose::fit_slope(&top, crate::repose::BAND).unwrap();
        assert!((slope.angle_rad - 0.5f64.atan()).abs() < 1e-9, "{slope:?}");
        let svg = heap("heap", &particles, &top, Some(&slope));
        assert_eq!(svg.matches("<ellipse class=\"particle\"").count(), particles.len());
        let line = svg
            .lines()
            .find(|l| l.starts_with("<line") && l.contains("#b2182b"))
            .expect("the fitted line");
        let attr = |name: &str| -> f64 {
            let at = line.find(&format!(" {name}=\"")).unwrap() + name.len() + 3;
            line[at..].split('"').next().unwrap().parse().unwrap()
        };
        // Pixels are written to 0.01 px over a line of some 200 px: the
        // drawn angle within 1e-3 rad.
        let drawn = ((attr("y2") - attr("y1")) / (attr("x2") - attr("x1"))).atan();
        assert!((drawn - slope.angle_rad).abs() < 1e-3, "{drawn} vs {}", slope.angle_rad);
    }
}
