//! An x-y chart: data ranges mapped to a plot rectangle, ticks at 1-2-5
//! steps, grid, axis labels, title, legend.

use super::font::Anchor;
use super::svg::Svg;

/// Colours of series, in order (colour-blind safe, Okabe-Ito).
pub(crate) const PALETTE: [&str; 7] = [
    "#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00", "#56B4E9", "#000000",
];

/// Font size of tick labels (px).
pub(crate) const TICK_SIZE: f64 = 12.0;
/// Font size of axis labels and legends (px).
pub(crate) const LABEL_SIZE: f64 = 14.0;
/// Font size of titles (px).
pub(crate) const TITLE_SIZE: f64 = 17.0;

/// A tick step of 1, 2 or 5 times a power of ten giving about `n` ticks
/// over `span`.
pub(crate) fn nice_step(span: f64, n: usize) -> f64 {
    if !(span > 0.0 && span.is_finite()) {
        return 1.0;
    }
    let raw = span / n.max(1) as f64;
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    let k = if m <= 1.0 {
        1.0
    } else if m <= 2.0 {
        2.0
    } else if m <= 5.0 {
        5.0
    } else {
        10.0
    };
    k * p
}

/// A tick label with as many decimals as the step needs.
pub(crate) fn tick_label(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.starts_with('-') && s.trim_start_matches(['-', '0', '.']).is_empty() {
        s[1..].to_string()
    } else {
        s
    }
}

/// A chart: data range `[x0, x1] x [y0, y1]` drawn in the pixel
/// rectangle at `(left, top)` of `width x height`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Chart {
    /// Data x range.
    pub x: (f64, f64),
    /// The x tick step; `None`: a 1-2-5 step for about six ticks.
    pub x_step: Option<f64>,
    /// Data y range.
    pub y: (f64, f64),
    /// Left edge of the plot (px).
    pub left: f64,
    /// Top edge of the plot (px).
    pub top: f64,
    /// Width of the plot (px).
    pub width: f64,
    /// Height of the plot (px).
    pub height: f64,
}

/// The range `[lo, hi]` widened to whole steps (a zero span gets `[lo,
/// lo + 1]`).
pub(crate) fn nice_range(lo: f64, hi: f64) -> (f64, f64) {
    let (lo, hi) = if hi > lo { (lo, hi) } else { (lo, lo + 1.0) };
    let step = nice_step(hi - lo, 5);
    ((lo / step).floor() * step, (hi / step).ceil() * step)
}

impl Chart {
    /// Pixel x of data x.
    pub fn px(&self, x: f64) -> f64 {
        self.left + (x - self.x.0) / (self.x.1 - self.x.0) * self.width
    }

    /// Pixel y of data y.
    pub fn py(&self, y: f64) -> f64 {
        self.top + self.height - (y - self.y.0) / (self.y.1 - self.y.0) * self.height
    }

    /// Draws the frame, grid, ticks, axis labels and the title.
    pub fn axes(&self, svg: &mut Svg, x_label: &str, y_label: &str, title: &str, subtitle: &str) {
        let (l, t, w, h) = (self.left, self.top, self.width, self.height);
        let xs = self.x_step.unwrap_or_else(|| nice_step(self.x.1 - self.x.0, 6));
        let ys = nice_step(self.y.1 - self.y.0, 6);
        let mut v = (self.x.0 / xs).ceil() * xs;
        while v <= self.x.1 + 1e-9 * xs {
            let x = self.px(v);
            svg.line(x, t, x, t + h, "#e3e3e3", 1.0, "");
            svg.line(x, t + h, x, t + h + 5.0, "#333333", 1.0, "");
            svg.text(
                &tick_label(v, xs),
                x,
                t + h + 19.0,
                TICK_SIZE,
                Anchor::Middle,
                "#333333",
            );
            v += xs;
        }
        let mut v = (self.y.0 / ys).ceil() * ys;
        while v <= self.y.1 + 1e-9 * ys {
            let y = self.py(v);
            svg.line(l, y, l + w, y, "#e3e3e3", 1.0, "");
            svg.line(l - 5.0, y, l, y, "#333333", 1.0, "");
            svg.text(&tick_label(v, ys), l - 8.0, y + 4.0, TICK_SIZE, Anchor::End, "#333333");
            v += ys;
        }
        svg.rect(l, t, w, h, "none", "#333333", 1.2);
        svg.text(
            x_label,
            l + 0.5 * w,
            t + h + 42.0,
            LABEL_SIZE,
            Anchor::Middle,
            "#000000",
        );
        svg.text_vertical(y_label, l - 48.0, t + 0.5 * h, LABEL_SIZE, "#000000");
        svg.text(title, l + 0.5 * w, 26.0, TITLE_SIZE, Anchor::Middle, "#000000");
        if !subtitle.is_empty() {
            svg.text(subtitle, l + 0.5 * w, 46.0, TICK_SIZE, Anchor::Middle, "#444444");
        }
    }
}

/// How a legend entry is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Key<'a> {
    /// A line, with an optional dash array.
    Line(&'a str, Option<&'a str>),
    /// A filled dot.
    Dot(&'a str),
    /// A hollow ring.
    Ring(&'a str),
    /// A filled triangle pointing up (a value above the axis).
    Triangle(&'a str),
}

/// A legend box at the top right (`right`, `top` px) of the plot.
pub fn legend(svg: &mut Svg, right: f64, top: f64, entries: &[(String, Key<'_>)]) {
    if entries.is_empty() {
        return;
    }
    let w = entries
        .iter()
        .map(|(s, _)| super::font::width(s, LABEL_SIZE - 1.0))
        .fold(0.0, f64::max)
        + 48.0;
    let h = 20.0 * entries.len() as f64 + 10.0;
    let x = right - w - 8.0;
    let y = top + 8.0;
    svg.rect(x, y, w, h, "#ffffff", "#999999", 0.8);
    for (k, (label, key)) in entries.iter().enumerate() {
        let cy = y + 15.0 + 20.0 * k as f64;
        match *key {
            Key::Line(c, dash) => {
                let extra = dash.map(|d| format!(r#"stroke-dasharray="{d}""#)).unwrap_or_default();
                svg.line(x + 8.0, cy, x + 34.0, cy, c, 2.0, &extra);
            }
            Key::Dot(c) => svg.circle(x + 21.0, cy, 4.0, c, "none", 0.0),
            Key::Ring(c) => svg.circle(x + 21.0, cy, 4.0, "none", c, 1.5),
            Key::Triangle(c) => svg.polygon(&[(x + 21.0, cy - 5.0), (x + 16.0, cy + 4.0), (x + 26.0, cy + 4.0)], c),
        }
        svg.text(label, x + 40.0, cy + 4.5, LABEL_SIZE - 1.0, Anchor::Start, "#000000");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn steps_are_one_two_five_and_labels_drop_noise() {
        assert_eq!(nice_step(10.0, 5), 2.0);
        assert_eq!(nice_step(180.0, 6), 50.0);
        assert_eq!(nice_step(0.9, 6), 0.2);
        assert_eq!(tick_label(0.30000000000000004, 0.1), "0.3");
        assert_eq!(tick_label(-0.0, 1.0), "0");
        assert_eq!(nice_range(0.0, 2.63), (0.0, 3.0));
    }
}
