//! The figures of an ensemble over seeds: a wall's pressure against
//! height as a band (the mean over the seeds, one sample standard
//! deviation either side, bin by bin), and a result of every seed beside
//! the ensemble's mean.

use std::fmt::Write;

use super::chart::{Key, PALETTE, legend, nice_range};
use super::svg::Svg;
use super::{CHART_SIZE, plot_chart};

/// Opacity of a band's fill.
const BAND_OPACITY: f64 = 0.22;
/// Radius of a seed's dot (px).
const DOT_RADIUS: f64 = 4.0;
/// The y axis of [`seed_chart`] reaches this many times the largest value,
/// so the legend (top right) hides no dot.
const LEGEND_ROOM: f64 = 1.5;
/// Horizontal offset between the series of one seed (px), so that equal
/// values stay visible.
const SERIES_OFFSET: f64 = 7.0;

/// One bin of a band: its height range and the mean and sample standard
/// deviation over the seeds (of a pressure, in the unit the caller
/// chooses).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandBin {
    /// Lower end of the bin (m above the bottom).
    pub from_m: f64,
    /// Upper end (m).
    pub to_m: f64,
    /// The mean over the seeds.
    pub mean: f64,
    /// The sample standard deviation over the seeds (NaN: one seed).
    pub sd: f64,
}

/// A wall's band.
#[derive(Clone, Debug, PartialEq)]
pub struct Band {
    /// Its legend label (the wall's name).
    pub label: String,
    /// Its bins, from the bottom up.
    pub bins: Vec<BandBin>,
}

/// A translucent polygon through `points`, filled with `color`.
fn translucent(svg: &mut Svg, points: &[(f64, f64)], color: &str) {
    let mut p = String::new();
    for (x, y) in points {
        let _ = write!(p, "{x:.2},{y:.2} ");
    }
    svg.raw(&format!(
        r#"<polygon points="{}" fill="{color}" fill-opacity="{BAND_OPACITY}" stroke="none"/>"#,
        p.trim_end()
    ));
}

/// Pressure against height as bands: for each band, a step line at the
/// mean of each bin and a translucent area from mean - sd to mean + sd;
/// values are multiplied by `scale` for the x axis (`1e-3`: Pa to kPa).
pub fn band_chart(title: &str, subtitle: &str, x_label: &str, scale: f64, bands: &[Band]) -> String {
    let finite = |v: f64| if v.is_finite() { v } else { 0.0 };
    let x_max = bands
        .iter()
        .flat_map(|b| b.bins.iter())
        .map(|b| scale * (finite(b.mean) + finite(b.sd)))
        .fold(0.0, f64::max);
    let y_max = bands
        .iter()
        .flat_map(|b| b.bins.last())
        .map(|b| b.to_m)
        .fold(0.0, f64::max);
    let x_max = if x_max > 0.0 { x_max } else { 1.0 };
    let y_max = if y_max > 0.0 { y_max } else { 1.0 };
    let chart = plot_chart(nice_range(0.0, x_max), nice_range(0.0, y_max));
    let mut svg = Svg::new(CHART_SIZE.0, CHART_SIZE.1);
    chart.axes(&mut svg, x_label, "height above the bottom (m)", title, subtitle);
    let mut keys: Vec<(String, Key<'_>)> = Vec::new();
    svg.begin_clip("plot", chart.left, chart.top, chart.width, chart.height);
    for (k, band) in bands.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let (mut hi, mut lo, mut mean) = (Vec::new(), Vec::new(), Vec::new());
        for b in band.bins.iter().filter(|b| b.mean.is_finite()) {
            let sd = finite(b.sd);
            for y in [b.from_m, b.to_m] {
                hi.push((chart.px(scale * (b.mean + sd)), chart.py(y)));
                lo.push((chart.px(scale * (b.mean - sd).max(0.0)), chart.py(y)));
                mean.push((chart.px(scale * b.mean), chart.py(y)));
            }
        }
        let area: Vec<(f64, f64)> = hi.iter().copied().chain(lo.iter().rev().copied()).collect();
        translucent(&mut svg, &area, color);
        svg.polyline(&mean, color, 2.2, "");
        keys.push((format!("{}: mean +- sd", band.label), Key::Line(color, None)));
    }
    svg.end_group();
    legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    svg.finish(title)
}

/// One result over the seeds: each seed's value and the mean.
#[derive(Clone, Debug, PartialEq)]
pub struct SeedSeries {
    /// Its legend label.
    pub label: String,
    /// `(seed, value)` of every member (NaN: undefined, not drawn).
    pub values: Vec<(u64, f64)>,
    /// The mean over the seeds (drawn dashed).
    pub mean: f64,
}

/// Each series' value per seed as dots (seeds in order along x), its
/// mean as a dashed line; the y axis from 0.
pub fn seed_chart(title: &str, subtitle: &str, series: &[SeedSeries]) -> String {
    let mut seeds: Vec<u64> = series.iter().flat_map(|s| s.values.iter().map(|v| v.0)).collect();
    seeds.sort_unstable();
    seeds.dedup();
    let y_max = series
        .iter()
        .flat_map(|s| s.values.iter().map(|v| v.1))
        .filter(|v| v.is_finite())
        .fold(0.0, f64::max);
    // Room above the data for the legend box in the top right corner.
    let y_max = if y_max > 0.0 { LEGEND_ROOM * y_max } else { 1.0 };
    let n = seeds.len().max(1) as f64;
    let mut chart = plot_chart((-0.5, n - 0.5), nice_range(0.0, y_max));
    chart.x_step = Some(1.0);
    let mut svg = Svg::new(CHART_SIZE.0, CHART_SIZE.1);
    let first = seeds.first().copied().unwrap_or(0);
    chart.axes(
        &mut svg,
        &format!("member (scenario seed {first} + tick)"),
        "K",
        title,
        subtitle,
    );
    let mut keys: Vec<(String, Key<'_>)> = Vec::new();
    svg.begin_clip("plot", chart.left, chart.top, chart.width, chart.height);
    let shift = |k: usize| (k as f64 - 0.5 * (series.len() as f64 - 1.0)) * SERIES_OFFSET;
    for (k, s) in series.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        if s.mean.is_finite() {
            let y = chart.py(s.mean);
            svg.line(
                chart.left,
                y,
                chart.left + chart.width,
                y,
                color,
                1.3,
                r#"stroke-dasharray="6 4""#,
            );
        }
        for &(seed, v) in s.values.iter().filter(|v| v.1.is_finite()) {
            let i = seeds.iter().position(|&x| x == seed).unwrap_or(0) as f64;
            svg.circle(chart.px(i) + shift(k), chart.py(v), DOT_RADIUS, color, "none", 0.0);
        }
        keys.push((s.label.clone(), Key::Dot(color)));
    }
    svg.end_group();
    legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    svg.finish(title)
}
