//! `results.html`: one self-contained page per results folder (a run, a
//! stage, an ensemble, a sweep), written with the other outputs.
//!
//! The page holds everything it shows: the figures as inline SVG, the
//! playback's snapshots as JSON in the page and its script inline, the
//! style inline with a print stylesheet, no fonts (the system's sans-serif)
//! and no reference to anything outside the page but relative links to the
//! folder's own files. It is written in XHTML syntax (void elements closed,
//! attributes quoted, script in CDATA), so an XML parser reads it as well
//! as a browser does; the tests parse it so.
//!
//! [`Page`] is the builder every page uses; [`run`] the page of a run
//! ([`run::run_page`]); [`playback`] the settling's playback from the
//! ParaView snapshots. The ensemble's and the sweep's pages are built with
//! [`Page`] by `sabo-sweep`.
//!
//! Every number of a summary table is written as
//! `<td data-key="PATH" data-value="V" data-scale="S">shown</td>`: `PATH` the
//! dotted path of the number in the folder's JSON (`summary.json`,
//! `ensemble.json`), `V` the number exactly as that file writes it (`null`
//! where it writes null), `shown` `V` times `S` rounded for reading. A test
//! compares every such cell with the file.

pub mod playback;
pub mod run;

use std::fmt::Write as _;

use serde_json::Value;

/// The page's file name, in every results folder (named with the
/// folder's other files in [`crate::results_dir`]).
pub use crate::results_dir::RESULTS_HTML;

/// Escapes text for an HTML element or attribute (`&`, `<`, `>`, `"`): the
/// figures' own escaping ([`crate::figures::svg::escape`]), one piece of
/// code for SVG and HTML.
pub fn escape(s: &str) -> String {
    crate::figures::svg::escape(s)
}

/// The page's style: a readable column on a laptop screen, tables that
/// scroll sideways on a narrow one, and a print stylesheet (no controls,
/// figures kept whole on a page).
const STYLE: &str = "\
body{font-family:system-ui,-apple-system,'Segoe UI',Roboto,Helvetica,Arial,sans-serif;max-width:1180px;margin:1.5em auto;padding:0 1em;color:#222;line-height:1.4}
h1{font-size:1.5em;margin:.2em 0}h2{font-size:1.2em;margin:1.4em 0 .4em;border-bottom:1px solid #ccc}
p.lead{font-size:1.05em}
.scroll{overflow-x:auto}
table{border-collapse:collapse;margin:.5em 0 1em;font-size:.9em}
td,th{border:1px solid #bbb;padding:2px 6px;text-align:right;vertical-align:top}
th{background:#eee;text-align:center}td{white-space:nowrap}td.t{text-align:left}td.d{white-space:normal;min-width:11em}
tr.pooled td{background:#f4f4f4;font-weight:bold}
.warn{background:#fff4d6;border:1px solid #e0c060;padding:.4em 1em}
.ok{color:#176b17}.bad{color:#a01010;font-weight:bold}
figure{margin:1em 0;break-inside:avoid;page-break-inside:avoid}
figure svg{max-width:100%;height:auto;border:1px solid #ddd}
figcaption{font-size:.9em;color:#444}
#final svg{max-width:100%;height:auto;border:1px solid #ddd;background:#fff}
#player canvas{max-width:100%;border:1px solid #ddd;background:#fff}
#controls{display:flex;gap:.6em;align-items:center;flex-wrap:wrap;margin:.3em 0}
#controls input[type=range]{flex:1;min-width:200px}
nav a{margin-right:.8em}
.small{font-size:.85em;color:#555}
@media print{body{max-width:none;margin:0;font-size:10pt}.scroll{overflow:visible}nav,#controls,#player{display:none!important}#final{display:block!important}
a{color:inherit;text-decoration:none}h2{break-after:avoid}table{font-size:8pt}}
";

/// A page being written: a title, then sections of text, tables and
/// figures, closed by [`Page::finish`].
#[derive(Debug)]
pub struct Page {
    head: String,
    body: String,
}

impl Page {
    /// A page titled `title` (also its first heading).
    pub fn new(title: &str) -> Self {
        let head = format!(
            "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"/>\
             <meta name=\"viewport\" content=\"width=device-width, initial-scale=1\"/>\
             <title>{t}</title><style>{STYLE}</style>{ERRORS}</head>\n<body>\n<h1>{t}</h1>\n",
            t = escape(title)
        );
        Self {
            head,
            body: String::new(),
        }
    }

    /// Raw HTML (the caller escapes it).
    pub fn raw(&mut self, html: &str) -> &mut Self {
        self.body.push_str(html);
        self
    }

    /// A section heading with an anchor `id`.
    pub fn section(&mut self, id: &str, title: &str) -> &mut Self {
        let _ = writeln!(self.body, "<h2 id=\"{}\">{}</h2>", escape(id), escape(title));
        self
    }

    /// A paragraph of plain text.
    pub fn para(&mut self, text: &str) -> &mut Self {
        let _ = writeln!(self.body, "<p>{}</p>", escape(text));
        self
    }

    /// A list of warnings, in a box; nothing when there are none.
    pub fn warnings(&mut self, warnings: &[String]) -> &mut Self {
        if warnings.is_empty() {
            return self;
        }
        self.body.push_str("<div class=\"warn\"><ul>\n");
        for w in warnings {
            let _ = writeln!(self.body, "<li>{}</li>", escape(w));
        }
        self.body.push_str("</ul></div>\n");
        self
    }

    /// A table: a header row of `header` and the rows of cells; rows whose
    /// first cell's text starts with `*` are marked as pooled (the star
    /// removed).
    pub fn table(&mut self, id: &str, header: &[&str], rows: &[Vec<Cell>]) -> &mut Self {
        let _ = write!(self.body, "<div class=\"scroll\"><table id=\"{}\"><tr>", escape(id));
        for h in header {
            let _ = write!(self.body, "<th>{}</th>", escape(h));
        }
        self.body.push_str("</tr>\n");
        for r in rows {
            let pooled = matches!(r.first(), Some(Cell::Text(t)) if t.starts_with('*'));
            self.body
                .push_str(if pooled { "<tr class=\"pooled\">" } else { "<tr>" });
            for (k, c) in r.iter().enumerate() {
                match c {
                    Cell::Text(t) if k == 0 && pooled => {
                        let _ = write!(self.body, "<td class=\"t\">{}</td>", escape(&t[1..]));
                    }
                    c => self.body.push_str(&c.html()),
                }
            }
            self.body.push_str("</tr>\n");
        }
        self.body.push_str("</table></div>\n");
        self
    }

    /// A figure: the SVG document `svg` inline (`inline_svg`, its ids
    /// prefixed by `id`) with a caption.
    pub fn figure(&mut self, id: &str, svg: &str, caption: &str) -> &mut Self {
        let _ = writeln!(
            self.body,
            "<figure id=\"fig-{}\">{}<figcaption>{}</figcaption></figure>",
            escape(id),
            inline_svg(svg, id),
            escape(caption)
        );
        self
    }

    /// The page's text.
    pub fn finish(self) -> String {
        format!(
            "{}{}<p class=\"small\">Written by sabo {}. One file: everything it shows is in the page.</p>\n</body></html>\n",
            self.head,
            self.body,
            env!("CARGO_PKG_VERSION")
        )
    }
}

/// The first script of every page: counts the page's script errors in
/// `data-errors` on the root element (the browser test reads it).
const ERRORS: &str = "<script>//<![CDATA[\n\
document.documentElement.setAttribute('data-errors','0');\
window.addEventListener('error',function(){var r=document.documentElement;\
r.setAttribute('data-errors',String(Number(r.getAttribute('data-errors'))+1));});\n//]]></script>";

/// An SVG document made fit to sit in a page: the XML declaration and the
/// namespace attributes dropped (HTML gives inline SVG its namespace; the
/// page names no address), each `id` and `url(#..)` prefixed with
/// `prefix-` so that several figures' clip paths do not collide.
pub(crate) fn inline_svg(svg: &str, prefix: &str) -> String {
    let body = match svg.find("<svg") {
        Some(k) => &svg[k..],
        None => svg,
    };
    body.replace(" xmlns=\"http://www.w3.org/2000/svg\"", "")
        .replace(" xmlns:xlink=\"http://www.w3.org/1999/xlink\"", "")
        .replace(" id=\"", &format!(" id=\"{prefix}-"))
        .replace("url(#", &format!("url(#{prefix}-"))
        .trim_end()
        .to_string()
}

/// A table cell.
#[derive(Clone, Debug, PartialEq)]
pub enum Cell {
    /// Text, escaped when written.
    Text(String),
    /// Trusted HTML (a link), written as it is.
    Html(String),
    /// A number of the folder's JSON: its path, its value as written there
    /// (`Value::Null` for undefined), the factor to the unit shown, and
    /// the significant digits shown.
    Number {
        /// The dotted path in the JSON (`walls.1.design.thrust_n`).
        key: String,
        /// The value as the JSON holds it.
        value: Value,
        /// Shown: `value * scale`.
        scale: f64,
        /// Significant digits shown.
        digits: usize,
    },
}

impl Cell {
    /// A text cell.
    pub fn text(s: impl Into<String>) -> Self {
        Self::Text(s.into())
    }

    /// The number at the dotted `path` of `json` (missing: `null`), shown
    /// times `scale` to `digits` significant digits.
    pub fn number(json: &Value, path: &str, scale: f64, digits: usize) -> Self {
        Self::Number {
            key: path.to_string(),
            value: at(json, path).cloned().unwrap_or(Value::Null),
            scale,
            digits,
        }
    }

    /// The cell as HTML.
    fn html(&self) -> String {
        match self {
            // Prose wraps; names and short words stay on one line.
            Self::Text(t) if t.len() > 32 => format!("<td class=\"t d\">{}</td>", escape(t)),
            Self::Text(t) => format!("<td class=\"t\">{}</td>", escape(t)),
            Self::Html(h) => format!("<td class=\"t\">{h}</td>"),
            Self::Number {
                key,
                value,
                scale,
                digits,
            } => {
                let shown = match (value.as_i64(), value.as_f64()) {
                    (Some(n), _) if *scale == 1.0 => n.to_string(),
                    (_, Some(v)) => sig(v * scale, *digits),
                    _ => "–".to_string(),
                };
                format!(
                    "<td data-key=\"{}\" data-value=\"{}\" data-scale=\"{scale:?}\">{shown}</td>",
                    escape(key),
                    escape(&value.to_string()),
                )
            }
        }
    }
}

/// The value at the dotted `path` of `json`: object keys and array
/// indices (`walls.0.name`).
pub fn at<'a>(json: &'a Value, path: &str) -> Option<&'a Value> {
    path.split('.').try_fold(json, |v, k| match v {
        Value::Array(a) => a.get(k.parse::<usize>().ok()?),
        _ => v.get(k),
    })
}

/// The number at `path` (none: NaN).
pub fn num_at(json: &Value, path: &str) -> f64 {
    at(json, path).and_then(Value::as_f64).unwrap_or(f64::NAN)
}

/// The text at `path` (none: empty).
pub fn str_at<'a>(json: &'a Value, path: &str) -> &'a str {
    at(json, path).and_then(Value::as_str).unwrap_or("")
}

/// `v` to `digits` significant digits, plainly for 1e-4 <= |v| < 1e6,
/// else with an exponent; `–` for a non-finite value.
pub fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "–".to_string();
    }
    if v == 0.0 {
        return "0".to_string();
    }
    let digits = digits.max(1);
    let e = v.abs().log10().floor() as i32;
    if !(-4..6).contains(&e) {
        return format!("{:.*e}", digits - 1, v);
    }
    let decimals = (digits as i32 - 1 - e).max(0) as usize;
    let s = format!("{v:.decimals$}");
    if s.starts_with("-0") && s.trim_start_matches(['-', '0', '.']).is_empty() {
        s[1..].to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_are_shown_to_their_significant_digits() {
        assert_eq!(sig(1234.567, 3), "1235");
        assert_eq!(sig(0.012345, 3), "0.0123");
        assert_eq!(sig(-2.5e-7, 2), "-2.5e-7");
        assert_eq!(sig(3.0e7, 2), "3.0e7");
        assert_eq!(sig(f64::NAN, 3), "–");
        assert_eq!(sig(-0.00001, 1), "-1e-5");
    }

    #[test]
    fn a_number_cell_holds_the_json_value_exactly_and_shows_it_rounded() {
        let json: Value = serde_json::from_str(r#"{"walls":[{"t":1234.5678901234567},{"t":null}]}"#).unwrap();
        let c = Cell::number(&json, "walls.0.t", 1e-3, 3).html();
        assert_eq!(
            c,
            "<td data-key=\"walls.0.t\" data-value=\"1234.5678901234567\" data-scale=\"0.001\">1.23</td>"
        );
        let c = Cell::number(&json, "walls.1.t", 1.0, 3).html();
        assert!(c.contains("data-value=\"null\"") && c.ends_with(">–</td>"), "{c}");
    }

    #[test]
    fn an_inline_figure_names_no_address_and_keeps_its_ids_apart() {
        let svg = "<?xml version=\"1.0\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"2\"><clipPath id=\"c\"/><g clip-path=\"url(#c)\"/></svg>\n";
        let s = inline_svg(svg, "f1");
        assert_eq!(
            s,
            "<svg width=\"2\"><clipPath id=\"f1-c\"/><g clip-path=\"url(#f1-c)\"/></svg>"
        );
    }
}
