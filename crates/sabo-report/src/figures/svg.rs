//! A minimal SVG writer: the few elements the figures use, numbers to two
//! decimals (pixels), text as glyph outlines ([`super::font`]).

use std::fmt::Write;

use super::font::{self, Anchor};

/// An SVG document being written, `width x height` px, white background.
#[derive(Debug)]
pub struct Svg {
    width: f64,
    height: f64,
    body: String,
}

/// Whether two points print alike with the two decimals the file uses.
fn same_point(a: (f64, f64), b: (f64, f64)) -> bool {
    let r = |v: f64| (v * 100.0).round();
    r(a.0) == r(b.0) && r(a.1) == r(b.1)
}

/// Escapes text for an attribute or element.
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

impl Svg {
    /// A blank document with a white background.
    pub fn new(width: f64, height: f64) -> Self {
        let mut s = Self {
            width,
            height,
            body: String::new(),
        };
        s.rect(0.0, 0.0, width, height, "#ffffff", "none", 0.0);
        s
    }

    /// The document's size (px).
    pub fn size(&self) -> (f64, f64) {
        (self.width, self.height)
    }

    /// Appends raw markup.
    pub fn raw(&mut self, s: &str) {
        self.body.push_str(s);
        self.body.push('\n');
    }

    /// A rectangle.
    #[expect(
        clippy::too_many_arguments,
        reason = "an SVG element's attributes, one argument each"
    )]
    pub fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str, stroke: &str, stroke_width: f64) {
        let _ = writeln!(
            self.body,
            r#"<rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}" fill="{fill}" stroke="{stroke}" stroke-width="{stroke_width:.2}"/>"#
        );
    }

    /// A line segment; `extra` holds further attributes (e.g. a dash).
    /// A segment of zero length at the file's resolution (0.01 px) is
    /// left out: it draws nothing, and rasterizers warn on it.
    #[expect(
        clippy::too_many_arguments,
        reason = "an SVG element's attributes, one argument each"
    )]
    pub fn line(&mut self, x1: f64, y1: f64, x2: f64, y2: f64, stroke: &str, width: f64, extra: &str) {
        if same_point((x1, y1), (x2, y2)) {
            return;
        }
        let _ = writeln!(
            self.body,
            r#"<line x1="{x1:.2}" y1="{y1:.2}" x2="{x2:.2}" y2="{y2:.2}" stroke="{stroke}" stroke-width="{width:.3}" {extra}/>"#
        );
    }

    /// A polyline through `points`; left out when all its points are one
    /// at the file's resolution (it would draw nothing).
    pub fn polyline(&mut self, points: &[(f64, f64)], stroke: &str, width: f64, extra: &str) {
        if points.iter().all(|&q| same_point(q, points[0])) {
            return;
        }
        let mut p = String::new();
        for (x, y) in points {
            let _ = write!(p, "{x:.2},{y:.2} ");
        }
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{stroke}" stroke-width="{width:.2}" stroke-linejoin="round" {extra}/>"#,
            p.trim_end()
        );
    }

    /// A filled polygon.
    pub(crate) fn polygon(&mut self, points: &[(f64, f64)], fill: &str) {
        let mut p = String::new();
        for (x, y) in points {
            let _ = write!(p, "{x:.2},{y:.2} ");
        }
        let _ = writeln!(self.body, r#"<polygon points="{}" fill="{fill}"/>"#, p.trim_end());
    }

    /// A circle.
    pub fn circle(&mut self, cx: f64, cy: f64, r: f64, fill: &str, stroke: &str, stroke_width: f64) {
        let _ = writeln!(
            self.body,
            r#"<circle cx="{cx:.2}" cy="{cy:.2}" r="{r:.2}" fill="{fill}" stroke="{stroke}" stroke-width="{stroke_width:.2}"/>"#
        );
    }

    /// An ellipse of semi-axes `rx`, `ry`, its `rx` axis turned by `deg`
    /// degrees (clockwise on screen, SVG's sense), with a class.
    #[expect(
        clippy::too_many_arguments,
        reason = "an SVG element's attributes, one argument each"
    )]
    pub fn ellipse(
        &mut self,
        class: &str,
        (cx, cy): (f64, f64),
        (rx, ry): (f64, f64),
        deg: f64,
        fill: &str,
        stroke: &str,
        stroke_width: f64,
    ) {
        let _ = writeln!(
            self.body,
            r#"<ellipse class="{class}" cx="{cx:.2}" cy="{cy:.2}" rx="{rx:.3}" ry="{ry:.3}" transform="rotate({deg:.3} {cx:.2} {cy:.2})" fill="{fill}" stroke="{stroke}" stroke-width="{stroke_width:.2}"/>"#
        );
    }

    /// Text (markup of [`font`]) at `(x, y)` (baseline), as outlines, with
    /// the text itself in `aria-label`.
    pub fn text(&mut self, s: &str, x: f64, y: f64, size: f64, anchor: Anchor, fill: &str) {
        let d = font::path_data(s, x, y, size, anchor);
        let _ = writeln!(
            self.body,
            r#"<path class="text" aria-label="{}" d="{d}" fill="{fill}"/>"#,
            escape(s)
        );
    }

    /// Text turned by -90 degrees (reading upwards) about `(x, y)`.
    pub(crate) fn text_vertical(&mut self, s: &str, x: f64, y: f64, size: f64, fill: &str) {
        let d = font::path_data(s, x, y, size, Anchor::Middle);
        let _ = writeln!(
            self.body,
            r#"<path class="text" aria-label="{}" d="{d}" fill="{fill}" transform="rotate(-90 {x:.2} {y:.2})"/>"#,
            escape(s)
        );
    }

    /// Starts a group clipped to the rectangle (closed by [`Svg::end_group`]).
    pub(crate) fn begin_clip(&mut self, id: &str, x: f64, y: f64, w: f64, h: f64) {
        let _ = writeln!(
            self.body,
            r#"<clipPath id="{id}"><rect x="{x:.2}" y="{y:.2}" width="{w:.2}" height="{h:.2}"/></clipPath><g clip-path="url(#{id})">"#
        );
    }

    /// Starts a group with an id.
    pub(crate) fn begin_group(&mut self, id: &str) {
        let _ = writeln!(self.body, r#"<g id="{id}">"#);
    }

    /// Ends a group.
    pub(crate) fn end_group(&mut self) {
        self.body.push_str("</g>\n");
    }

    /// The document's text.
    pub fn finish(self, title: &str) -> String {
        format!(
            "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" viewBox=\"0 0 {w:.0} {h:.0}\">\n<title>{}</title>\n{}</svg>\n",
            escape(title),
            self.body,
            w = self.width,
            h = self.height,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::Svg;

    /// A segment or polyline of zero length draws nothing and makes the
    /// PNG rasterizer warn ("path stroking failed"): it is left out, and
    /// only it.
    #[test]
    fn zero_length_strokes_are_left_out() {
        let mut svg = Svg::new(10.0, 10.0);
        let background = svg.body.lines().count();
        svg.line(1.0, 1.0, 1.001, 1.0, "#000", 1.0, "");
        svg.polyline(&[(2.0, 2.0), (2.0, 2.0)], "#000", 1.0, "");
        svg.polyline(&[], "#000", 1.0, "");
        assert_eq!(svg.body.lines().count(), background, "{}", svg.body);
        svg.line(1.0, 1.0, 1.1, 1.0, "#000", 1.0, "");
        svg.polyline(&[(2.0, 2.0), (2.0, 2.5)], "#000", 1.0, "");
        assert_eq!(svg.body.lines().count(), background + 2, "{}", svg.body);
    }
}
