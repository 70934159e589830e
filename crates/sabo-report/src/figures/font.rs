//! Text as glyph outlines of the bundled Noto Sans Regular (the
//! `ttf-noto-sans` crate, Apache-2.0), so the SVG files render the same
//! everywhere, with no fonts installed and no font loading in the
//! rasteriser.
//!
//! A tiny markup sets sub- and superscripts: `_x` or `_{..}` lowers, `^x`
//! or `^{..}` raises, at 70 % size. No kerning, no shaping: labels are
//! short Latin and Greek text.

use std::fmt::Write;
use std::sync::OnceLock;

use ttf_parser::{Face, OutlineBuilder};

fn face() -> &'static Face<'static> {
    static FACE: OnceLock<Face<'static>> = OnceLock::new();
    FACE.get_or_init(|| Face::parse(ttf_noto_sans::REGULAR, 0).expect("the bundled Noto Sans parses"))
}

/// Where a text's reference point is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Anchor {
    /// Left end.
    Start,
    /// Centre.
    Middle,
    /// Right end.
    End,
}

/// A run of text at one script level: -1 sub, 0 normal, +1 super.
fn runs(s: &str) -> Vec<(String, i8)> {
    let mut out: Vec<(String, i8)> = vec![(String::new(), 0)];
    let mut chars = s.chars().peekable();
    while let Some(ch) = chars.next() {
        let level = match ch {
            '_' => -1,
            '^' => 1,
            _ => {
                out.last_mut().expect("never empty").0.push(ch);
                continue;
            }
        };
        let mut run = String::new();
        if chars.peek() == Some(&'{') {
            chars.next();
            for c in chars.by_ref() {
                if c == '}' {
                    break;
                }
                run.push(c);
            }
        } else if let Some(c) = chars.next() {
            run.push(c);
        }
        out.push((run, level));
        out.push((String::new(), 0));
    }
    out.retain(|(r, _)| !r.is_empty());
    out
}

fn level_size(size: f64, level: i8) -> f64 {
    if level == 0 { size } else { 0.7 * size }
}

fn glyph(c: char) -> ttf_parser::GlyphId {
    let f = face();
    f.glyph_index(c)
        .or_else(|| f.glyph_index('?'))
        .unwrap_or(ttf_parser::GlyphId(0))
}

/// Width of `s` (markup applied) at font size `size` (px).
pub fn width(s: &str, size: f64) -> f64 {
    let f = face();
    let upem = f64::from(f.units_per_em());
    runs(s)
        .iter()
        .map(|(r, level)| {
            let k = level_size(size, *level) / upem;
            r.chars()
                .map(|c| f64::from(f.glyph_hor_advance(glyph(c)).unwrap_or(0)) * k)
                .sum::<f64>()
        })
        .sum()
}

struct Sink<'a> {
    d: &'a mut String,
    x: f64,
    y: f64,
    k: f64,
}

impl Sink<'_> {
    fn p(&self, x: f32, y: f32) -> (f64, f64) {
        (self.x + f64::from(x) * self.k, self.y - f64::from(y) * self.k)
    }
}

impl OutlineBuilder for Sink<'_> {
    fn move_to(&mut self, x: f32, y: f32) {
        let (x, y) = self.p(x, y);
        let _ = write!(self.d, "M{x:.2} {y:.2}");
    }
    fn line_to(&mut self, x: f32, y: f32) {
        let (x, y) = self.p(x, y);
        let _ = write!(self.d, "L{x:.2} {y:.2}");
    }
    fn quad_to(&mut self, x1: f32, y1: f32, x: f32, y: f32) {
        let (x1, y1) = self.p(x1, y1);
        let (x, y) = self.p(x, y);
        let _ = write!(self.d, "Q{x1:.2} {y1:.2} {x:.2} {y:.2}");
    }
    fn curve_to(&mut self, x1: f32, y1: f32, x2: f32, y2: f32, x: f32, y: f32) {
        let (x1, y1) = self.p(x1, y1);
        let (x2, y2) = self.p(x2, y2);
        let (x, y) = self.p(x, y);
        let _ = write!(self.d, "C{x1:.2} {y1:.2} {x2:.2} {y2:.2} {x:.2} {y:.2}");
    }
    fn close(&mut self) {
        self.d.push('Z');
    }
}

/// The SVG path data of `s` (markup applied) at font size `size` (px),
/// baseline at `y`, anchored at `x`.
pub(crate) fn path_data(s: &str, x: f64, y: f64, size: f64, anchor: Anchor) -> String {
    let f = face();
    let upem = f64::from(f.units_per_em());
    let mut pen = match anchor {
        Anchor::Start => x,
        Anchor::Middle => x - 0.5 * width(s, size),
        Anchor::End => x - width(s, size),
    };
    let mut d = String::new();
    for (r, level) in runs(s) {
        let sz = level_size(size, level);
        let k = sz / upem;
        let base = match level {
            -1 => y + 0.22 * size,
            1 => y - 0.38 * size,
            _ => y,
        };
        for c in r.chars() {
            let g = glyph(c);
            let mut sink = Sink {
                d: &mut d,
                x: pen,
                y: base,
                k,
            };
            let _ = f.outline_glyph(g, &mut sink);
            pen += f64::from(f.glyph_hor_advance(g).unwrap_or(0)) * k;
        }
    }
    d
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn markup_splits_sub_and_superscripts() {
        assert_eq!(
            runs("K_0 = σ_{h}/σ^2"),
            vec![
                ("K".into(), 0),
                ("0".into(), -1),
                (" = σ".into(), 0),
                ("h".into(), -1),
                ("/σ".into(), 0),
                ("2".into(), 1)
            ]
        );
    }

    #[test]
    fn the_font_has_the_greek_of_the_labels_and_widths_add_up() {
        for c in "σωφγΔΣμ×".chars() {
            assert!(face().glyph_index(c).is_some(), "{c}");
        }
        let w = width("ab", 10.0);
        assert!((w - width("a", 10.0) - width("b", 10.0)).abs() < 1e-9);
        assert!(!path_data("ω", 0.0, 10.0, 12.0, Anchor::Start).is_empty());
    }
}
