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
    /// Its legend label (`orientation = flat`; empty: the chart's only
    /// line, labelled by what its points are).
    pub label: String,
    /// Its points, by increasing x.
    pub points: Vec<Point>,
    /// Variants marked as not settled (x, value): drawn as hollow rings
    /// at their own values; in the means only where the chart says so
    /// ([`DesignChart::unsettled_in_means`]).
    pub unsettled: Vec<(f64, f64)>,
}

/// A reference line (a theory's K against the same x), dashed.
#[derive(Clone, Debug, PartialEq)]
pub struct Reference {
    /// Its legend label.
    pub label: String,
    /// Its points (x, value), by increasing x.
    pub points: Vec<(f64, f64)>,
}

/// What a design chart shows.
#[derive(Clone, Debug, PartialEq)]
pub struct DesignChart<'a> {
    /// The title (plain text: `_` is drawn as a space).
    pub title: &'a str,
    /// The x axis's label.
    pub x_label: &'a str,
    /// The y axis's label.
    pub y_label: &'a str,
    /// The lines.
    pub lines: &'a [Line],
    /// The reference lines.
    pub references: &'a [Reference],
    /// Start the y axis at 0 (a K, a count): the scale is then read
    /// against the origin, and a band of error bars cannot push it below.
    pub y_from_zero: bool,
    /// Whether the unsettled variants count in the means (the legend
    /// says which).
    pub unsettled_in_means: bool,
    /// What marks a variant unsettled, for the legend.
    pub unsettled_rule: &'a str,
}

/// Dash patterns and greys of the reference lines, in order.
const REFERENCE_STYLES: [(&str, &str); 3] = [("#000000", "7 4"), ("#555555", "2 3"), ("#888888", "10 3 2 3")];

/// The chart's SVG.
pub fn design_chart(c: &DesignChart<'_>) -> String {
    let plain = |s: &str| s.replace('_', " ");
    let (title, x_label, y_label) = (&plain(c.title), &plain(c.x_label), &plain(c.y_label));
    let lines = c.lines;
    let pts = || {
        lines
            .iter()
            .flat_map(|l| l.points.iter())
            .filter(|p| p.mean.is_finite())
    };
    let err = |p: &Point| if p.std_dev.is_finite() { p.std_dev } else { 0.0 };
    let extra = || {
        lines
            .iter()
            .flat_map(|l| l.unsettled.iter().copied())
            .chain(c.references.iter().flat_map(|r| r.points.iter().copied()))
            .filter(|(x, y)| x.is_finite() && y.is_finite())
    };
    let (mut x0, mut x1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p.x), b.max(p.x)));
    let (mut y0, mut y1) = pts().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
        (a.min(p.mean - err(p)), b.max(p.mean + err(p)))
    });
    for (x, y) in extra() {
        (x0, x1, y0, y1) = (x0.min(x), x1.max(x), y0.min(y), y1.max(y));
    }
    let (x0, x1) = if x0.is_finite() { (x0, x1) } else { (0.0, 1.0) };
    let (y0, y1) = if y0.is_finite() { (y0, y1) } else { (0.0, 1.0) };
    let pad = HEADROOM * (y1 - y0).max(y1.abs() * 1e-3).max(f64::MIN_POSITIVE);
    let x_pad = HEADROOM * (x1 - x0);
    let y_lo = if c.y_from_zero { 0.0 } else { y0 - pad };
    let chart = plot_chart(nice_range(x0 - x_pad, x1 + x_pad), nice_range(y_lo, y1 + pad));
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
    for (k, r) in c.references.iter().enumerate() {
        let (color, dash) = REFERENCE_STYLES[k % REFERENCE_STYLES.len()];
        let xy: Vec<(f64, f64)> = r
            .points
            .iter()
            .filter(|(x, y)| x.is_finite() && y.is_finite())
            .map(|&(x, y)| (chart.px(x), chart.py(y)))
            .collect();
        svg.polyline(&xy, color, 1.5, &format!(r#"stroke-dasharray="{dash}""#));
        keys.push((plain(&r.label), Key::Line(color, Some(dash))));
    }
    let mut any_unsettled = false;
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
        for &(x, y) in line.unsettled.iter().filter(|(x, y)| x.is_finite() && y.is_finite()) {
            svg.circle(chart.px(x), chart.py(y), POINT_RADIUS + 1.0, "none", color, 1.5);
            any_unsettled = true;
        }
        let label = if line.label.is_empty() {
            "mean over the seeds".to_string()
        } else {
            plain(&line.label)
        };
        keys.push((label, Key::Line(color, None)));
    }
    if any_unsettled {
        let how = if c.unsettled_in_means {
            "in the means"
        } else {
            "left out of the means"
        };
        keys.push((format!("unsettled ({}), {how}", c.unsettled_rule), Key::Ring("#333333")));
    }
    svg.end_group();
    legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    svg.finish(title)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A chart of one unlabelled line (means 0.1, spread 0.3: its error
    /// bars reach -0.2), a reference line and one unsettled variant.
    fn chart(y_from_zero: bool) -> String {
        let points = [0.3, 0.5]
            .iter()
            .map(|&x| Point {
                x,
                mean: 0.1,
                std_dev: 0.3,
                count: 3,
            })
            .collect();
        let lines = [Line {
            label: String::new(),
            points,
            unsettled: vec![(0.5, 0.9)],
        }];
        let references = [Reference {
            label: "K0 (Jaky)".into(),
            points: vec![(0.3, 0.6), (0.5, 0.5)],
        }];
        design_chart(&DesignChart {
            title: "t",
            x_label: "x",
            y_label: "K",
            lines: &lines,
            references: &references,
            y_from_zero,
            unsettled_in_means: false,
            unsettled_rule: "time limit",
        })
    }

    #[test]
    fn the_legend_names_every_line_and_a_k_axis_starts_at_zero() {
        let svg = chart(true);
        for label in [
            "mean over the seeds",
            "K0 (Jaky)",
            "unsettled (time limit), left out of the means",
        ] {
            assert!(svg.contains(&format!(r#"aria-label="{label}""#)), "{label}");
        }
        // The error bars reach below 0, the axis does not.
        assert!(svg.contains(r#"aria-label="0.0""#) || svg.contains(r#"aria-label="0""#));
        assert!(!svg.contains(r#"aria-label="-"#), "a tick below 0");
        // Without y_from_zero the axis follows the bars below 0.
        let free = chart(false);
        assert!(free.contains(r#"aria-label="-"#));
    }
}
