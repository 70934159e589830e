//! The verification report: `REPORT.md` (figures as files under
//! `figures/`) and `report.html` (one self-contained page, figures embedded
//! as base64 `data:` URIs), both from the same sections.

use std::fmt::Write as _;
use std::io;
use std::path::Path;

use crate::case::{Case, Section, Table};

/// What the run was: its mode and how long it took.
#[derive(Clone, Debug)]
pub struct RunInfo {
    /// `quick` or `full`.
    pub mode: String,
    /// The command that produced the report.
    pub command: String,
    /// Wall time of the whole verification (s).
    pub wall_time_s: f64,
}

/// Cases that passed and all cases, over every section.
pub fn totals(sections: &[Section]) -> (usize, usize) {
    sections
        .iter()
        .map(Section::passed)
        .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1))
}

/// Failing cases that are listed disagreements with the paper.
pub fn known_total(sections: &[Section]) -> usize {
    sections.iter().map(Section::known_failures).sum()
}

/// A case's verdict: `PASS`, `FAIL`, or `KNOWN` for a failure that is a
/// listed disagreement with the paper (still a failure).
fn verdict(c: &Case) -> &'static str {
    match (c.pass, &c.known) {
        (true, _) => "PASS",
        (false, None) => "FAIL",
        (false, Some(_)) => "KNOWN",
    }
}

/// The verdict's text in a report.
fn verdict_text(class: &str) -> &'static str {
    match class {
        "PASS" => "PASS",
        "KNOWN" => "FAIL (known disagreement with the paper)",
        _ => "FAIL",
    }
}

/// The summary line of the report.
fn headline(sections: &[Section], info: &RunInfo) -> String {
    let (passed, total) = totals(sections);
    let known = known_total(sections);
    format!(
        "{passed} of {total} cases pass, {} fail ({known} of them known disagreements with the paper, \
         explained in their sections; {} new); {:.1} s wall time.",
        total - passed,
        total - passed - known,
        info.wall_time_s
    )
}

/// A markdown table cell: no line breaks, `|` escaped.
fn md_cell(s: &str) -> String {
    s.replace('|', "\\|").replace('\n', " ")
}

/// HTML text with `&`, `<`, `>`, `"` escaped (the results pages' own).
fn html(s: &str) -> String {
    sabo_report::html::escape(s)
}

/// The columns of a case row.
const CASE_HEADER: [&str; 7] = [
    "case",
    "checked",
    "expected (source)",
    "measured",
    "tolerance (why)",
    "verdict",
    "",
];

fn case_cells(c: &Case) -> [String; 6] {
    [
        c.name.clone(),
        c.checked.clone(),
        format!("{} ({})", c.expected, c.source),
        c.measured.clone(),
        format!("{} ({})", c.tolerance, c.why),
        verdict_text(verdict(c)).to_string(),
    ]
}

/// `REPORT.md`.
pub fn markdown(sections: &[Section], info: &RunInfo) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "# sabo verification report ({})\n", info.mode);
    let _ = writeln!(s, "`{}`: {}\n", info.command, headline(sections, info));
    s.push_str("| section | passed | wall time (s) |\n|---|---|---|\n");
    for sec in sections {
        let (p, n) = sec.passed();
        let _ = writeln!(s, "| {} | {p} / {n} | {:.1} |", md_cell(&sec.title), sec.wall_time_s);
    }
    for sec in sections {
        let _ = writeln!(s, "\n## {}\n\n{}\n", sec.title, sec.setup.trim());
        let _ = writeln!(s, "| {} |\n|{}", CASE_HEADER[..6].join(" | "), "---|".repeat(6));
        for c in &sec.cases {
            let cells: Vec<String> = case_cells(c).iter().map(|x| md_cell(x)).collect();
            let _ = writeln!(s, "| {} |", cells.join(" | "));
        }
        for t in &sec.tables {
            md_table(&mut s, t);
        }
        if !sec.findings.is_empty() {
            s.push_str("\nFindings:\n\n");
            for f in &sec.findings {
                let _ = writeln!(s, "- {}", f.replace('\n', " "));
            }
        }
        let known = known_of(sec);
        if !known.is_empty() {
            s.push_str(
                "\nKnown disagreements with the paper (failures, listed in crates/sabo-verify/disagreements.ron):\n\n",
            );
            for (name, why) in known {
                let _ = writeln!(s, "- **{name}**: {}", why.replace('\n', " "));
            }
        }
        for f in &sec.figures {
            let _ = writeln!(s, "\n![{}](figures/{}.svg)\n\n*{}*", f.caption, f.file, f.caption);
        }
    }
    s
}

/// The known disagreements of a section: case name and explanation.
fn known_of(sec: &Section) -> Vec<(&str, &str)> {
    sec.cases
        .iter()
        .filter(|c| !c.pass)
        .filter_map(|c| c.known.as_deref().map(|w| (c.name.as_str(), w)))
        .collect()
}

fn md_table(s: &mut String, t: &Table) {
    let _ = writeln!(s, "\n{}\n", t.caption);
    let head: Vec<String> = t.header.iter().map(|h| md_cell(h)).collect();
    let _ = writeln!(s, "| {} |\n|{}", head.join(" | "), "---|".repeat(head.len()));
    for r in &t.rows {
        let cells: Vec<String> = r.iter().map(|x| md_cell(x)).collect();
        let _ = writeln!(s, "| {} |", cells.join(" | "));
    }
}

const STYLE: &str = "body{font-family:sans-serif;max-width:1200px;margin:2em auto;padding:0 1em;color:#222}\
table{border-collapse:collapse;margin:1em 0;font-size:90%}td,th{border:1px solid #bbb;padding:3px 6px;\
vertical-align:top;text-align:left}th{background:#eee}.PASS{background:#d8f5d8;font-weight:bold}\
.FAIL{background:#f8d0d0;font-weight:bold}.KNOWN{background:#fbe3c0;font-weight:bold}figure{margin:1em 0}img{max-width:100%;border:1px solid #ddd}\
p.setup{white-space:pre-wrap}";

/// `report.html`: one page, the figures embedded.
pub(crate) fn html_page(sections: &[Section], info: &RunInfo) -> String {
    let mut s = String::new();
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>sabo verification ({})</title>\
         <style>{STYLE}</style></head><body>\n<h1>sabo verification report ({})</h1>\n<p><code>{}</code>: \
         <b>{}</b></p>\n<table><tr><th>section</th><th>passed</th><th>wall time (s)</th></tr>\n",
        html(&info.mode),
        html(&info.mode),
        html(&info.command),
        html(&headline(sections, info))
    );
    for (k, sec) in sections.iter().enumerate() {
        let (p, n) = sec.passed();
        let class = match (p == n, sec.known_failures() == n - p) {
            (true, _) => "PASS",
            (false, true) => "KNOWN",
            (false, false) => "FAIL",
        };
        let _ = writeln!(
            s,
            "<tr><td><a href=\"#s{k}\">{}</a></td><td class=\"{class}\">{p} / {n}</td><td>{:.1}</td></tr>",
            html(&sec.title),
            sec.wall_time_s
        );
    }
    s.push_str("</table>\n");
    for (k, sec) in sections.iter().enumerate() {
        let _ = writeln!(s, "<h2 id=\"s{k}\">{}</h2>", html(&sec.title));
        for para in sec.setup.trim().split("\n\n") {
            let _ = writeln!(s, "<p class=\"setup\">{}</p>", html(para));
        }
        s.push_str("<table><tr>");
        for h in &CASE_HEADER[..6] {
            let _ = write!(s, "<th>{}</th>", html(h));
        }
        s.push_str("</tr>\n");
        for c in &sec.cases {
            s.push_str("<tr>");
            let cells = case_cells(c);
            for cell in &cells[..5] {
                let _ = write!(s, "<td>{}</td>", html(cell));
            }
            let _ = writeln!(s, "<td class=\"{}\">{}</td></tr>", verdict(c), html(&cells[5]));
        }
        s.push_str("</table>\n");
        for t in &sec.tables {
            let _ = write!(s, "<p>{}</p><table><tr>", html(&t.caption));
            for h in &t.header {
                let _ = write!(s, "<th>{}</th>", html(h));
            }
            s.push_str("</tr>\n");
            for r in &t.rows {
                s.push_str("<tr>");
                for c in r {
                    let _ = write!(s, "<td>{}</td>", html(c));
                }
                s.push_str("</tr>\n");
            }
            s.push_str("</table>\n");
        }
        if !sec.findings.is_empty() {
            s.push_str("<p>Findings:</p><ul>\n");
            for f in &sec.findings {
                let _ = writeln!(s, "<li>{}</li>", html(f));
            }
            s.push_str("</ul>\n");
        }
        let known = known_of(sec);
        if !known.is_empty() {
            s.push_str(
                "<p>Known disagreements with the paper (failures, listed in \
                 <code>crates/sabo-verify/disagreements.ron</code>):</p><ul>\n",
            );
            for (name, why) in known {
                let _ = writeln!(s, "<li><b>{}</b>: {}</li>", html(name), html(why));
            }
            s.push_str("</ul>\n");
        }
        for f in &sec.figures {
            let _ = writeln!(
                s,
                "<figure><img alt=\"{}\" src=\"data:image/svg+xml;base64,{}\"><figcaption>{}</figcaption></figure>",
                html(&f.caption),
                crate::base64::encode(f.svg.as_bytes()),
                html(&f.caption)
            );
        }
    }
    s.push_str("</body></html>\n");
    s
}

/// Writes `REPORT.md`, `report.html` and `figures/*.svg` into `dir`.
pub fn write(dir: &Path, sections: &[Section], info: &RunInfo) -> io::Result<()> {
    let figures = dir.join("figures");
    std::fs::create_dir_all(&figures)?;
    for sec in sections {
        for f in &sec.figures {
            std::fs::write(figures.join(format!("{}.svg", f.file)), &f.svg)?;
        }
    }
    std::fs::write(dir.join("REPORT.md"), markdown(sections, info))?;
    std::fs::write(dir.join("report.html"), html_page(sections, info))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::case::{Claim, Figure};

    fn sections() -> Vec<Section> {
        let claim = Claim {
            name: "a|b",
            checked: "x < y",
            source: "eq. 1",
            why: "because",
        };
        let mut s = Section::new("one", "setup");
        s.cases.push(Case::relative(claim, 1.0, 1.0, 0.01));
        s.cases.push(Case::relative(claim, 1.0, 2.0, 0.01));
        s.figures.push(Figure {
            file: "fig".into(),
            caption: "a figure".into(),
            svg: "<svg xmlns=\"http://www.w3.org/2000/svg\"/>".into(),
        });
        vec![s]
    }

    fn info() -> RunInfo {
        RunInfo {
            mode: "quick".into(),
            command: "cargo xtask verify --quick".into(),
            wall_time_s: 1.0,
        }
    }

    #[test]
    fn both_reports_count_failures_and_embed_or_link_figures() {
        let s = sections();
        assert_eq!(totals(&s), (1, 2));
        let md = markdown(&s, &info());
        assert!(md.contains("1 of 2 cases pass, 1 fail (0 of them known"), "{md}");
        assert!(md.contains("| a\\|b |"), "{md}");
        assert!(md.contains("![a figure](figures/fig.svg)"));
        let page = html_page(&s, &info());
        assert!(page.contains("<td class=\"FAIL\">FAIL</td>"));
        assert!(page.contains("x &lt; y"));
        let embedded = crate::base64::encode(s[0].figures[0].svg.as_bytes());
        assert!(page.contains(&format!("data:image/svg+xml;base64,{embedded}")));
        // Self-contained: nothing is loaded from elsewhere.
        assert!(!page.contains("src=\"http") && !page.contains("href=\"http"));
    }

    /// A known disagreement is still a failure, shown as such with its
    /// explanation, and counted apart from new failures.
    #[test]
    fn known_disagreements_are_failures_with_their_reason() {
        let mut s = sections();
        s[0].cases[1].known = Some("the packing differs".into());
        assert_eq!((totals(&s), known_total(&s)), ((1, 2), 1));
        let md = markdown(&s, &info());
        assert!(md.contains("1 fail (1 of them known disagreements"), "{md}");
        assert!(md.contains("FAIL (known disagreement with the paper)"), "{md}");
        assert!(md.contains("- **a|b**: the packing differs"), "{md}");
        let page = html_page(&s, &info());
        assert!(page.contains("<td class=\"KNOWN\">FAIL (known disagreement with the paper)</td>"));
    }
}
