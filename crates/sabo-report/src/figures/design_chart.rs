//! A design chart of a parameter sweep: a result against one swept
//! parameter, one line per value of another, each point the mean over
//! the seed replicates with an error bar of one sample standard
//! deviation.

use super::chart::{Key, PALETTE, legend, nice_range};
use super::svg::Svg;
use super::{CHART_SIZE, plot_chart};

/// Half the width of an error bar's cap (px).
const CAP_HALF_WIDTH: f64 = 5.0;
/// Radius of a point's dot (px).
const POINT_RADIUS: f64 = 4.0;
/// Room around the data, a fraction of its span (points and error bars
/// clear of the frame).
const HEADROOM: f64 = 0.08;

/// One point: x, the mean, the sample standard deviation (NaN: no error
/// bar) and the replicates behind it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Point {
    /// The swept parameter's value.
    pub x: f64,
    /// The mean of the result over the replicates.
    pub mean: f64,
    /// Their sample standard deviation (NaN below two).
    pub std_dev: f64,
    /// How many replicates.
    pub count: usize,
}

/// One line of the chart.
#[derive(Clone, Debug, PartialEq)]
pub struct Line {
    /// Its legend label (`orientation = flat`).
    pub label: String,
    /// Its points, by increasing x.
    pub points: Vec<Point>,
}

/// The chart's SVG: `lines` of `y_label` against `x_label` (plain text:
/// `_` is drawn as a space, not as the font's subscript mark).
pub fn design_chart(title: &str, x_label: &str, y_label: &str, lines: &[Line]) -> String {
    let plain = |s: &str| s.replace('_', " ");
    let (title, x_label, y_label) = (&plain(title), &plain(x_label), &plain(y_label));
    let pts = || {
        lines
            .iter()
            .flat_map(|l| l.points.iter())
            .filter(|p| p.mean.is_finite())
    };
    let err = |p: &Point| if p.std_dev.is_finite() { p.std_dev } else { 0.0 };
    let (x0, x1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.x), b.max(p.x)));
    let (y0, y1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
        (a.min(p.mean - err(p)), b.max(p.mean + err(p)))
    });
    let (x0, x1) = if x0.is_finite() { (x0, x1) } else { (0.0, 1.0) };
    let (y0, y1) = if y0.is_finite() { (y0, y1) } else { (0.0, 1.0) };
    let pad = HEADROOM * (y1 - y0).max(y1.abs() * 1e-3).max(f64::MIN_POSITIVE);
    let x_pad = HEADROOM * (x1 - x0);
    let chart = plot_chart(nice_range(x0 - x_pad, x1 + x_pad), nice_range(y0 - pad, y1 + pad));
    let mut svg = Svg::new(CHART_SIZE.0, CHART_SIZE.1);
    chart.axes(
        &mut svg,
        x_label,
        y_label,
        title,
        "mean over the seed replicates; bars: one sample standard deviation",
    );
    let mut keys: Vec<(String, Key<'_>)> = Vec::new();
    svg.begin_clip("plot", chart.left, chart.top, chart.width, chart.height);
    for (k, line) in lines.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let drawn: Vec<&Point> = line.points.iter().filter(|p| p.mean.is_finite()).collect();
        let xy: Vec<(f64, f64)> = drawn.iter().map(|p| (chart.px(p.x), chart.py(p.mean))).collect();
        svg.polyline(&xy, color, 2.0, "");
        for p in drawn {
            let (x, y) = (chart.px(p.x), chart.py(p.mean));
            if p.std_dev.is_finite() && p.std_dev > 0.0 {
                let (lo, hi) = (chart.py(p.mean - p.std_dev), chart.py(p.mean + p.std_dev));
                svg.line(x, lo, x, hi, color, 1.4, "");
                svg.line(x - CAP_HALF_WIDTH, lo, x + CAP_HALF_WIDTH, lo, color, 1.4, "");
                svg.line(x - CAP_HALF_WIDTH, hi, x + CAP_HALF_WIDTH, hi, color, 1.4, "");
            }
            svg.circle(x, y, POINT_RADIUS, color, "none", 0.0);
        }
        keys.push((plain(&line.label), Key::Line(color, None)));
    }
    svg.end_group();
    legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    svg.finish(title)
}
