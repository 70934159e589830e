//! `results.html` of an ensemble and of a sweep: one page with the
//! statistics (an ensemble: each quantity's spread over the seeds), the
//! per-member table with a link to each member's own page, the warnings
//! and the charts inline ([`sabo_report::html::Page`]). Every number of a
//! statistics or member table is a cell of `ensemble.json` (its
//! `data-key`); a sweep's are `sweep.csv`'s, shown rounded.

use sabo_report::html::{Cell, Page, RESULTS_HTML, escape, num_at, sig, str_at};
use serde_json::Value;

use crate::names::{
    BAND_FIGURE, ENSEMBLE_CSV, ENSEMBLE_JSON, ENSEMBLE_SEEDS_CSV, FRONT_BAND_FIGURE, K_BY_SEED_FIGURE, SIDES, SWEEP_CSV,
};
use crate::summary::FINISHED;
use crate::table::Table;

/// A link to a member's page, `folder/results.html`.
fn member_link(folder: &str, text: &str) -> Cell {
    Cell::Html(format!(
        "<a href=\"{}/{RESULTS_HTML}\">{}</a>",
        escape(folder),
        escape(text)
    ))
}

/// The quantities of the per-seed table, `(quantity, wall or "", label)`.
fn seed_columns(e: &Value) -> Vec<(usize, String)> {
    let qs = e["quantities"].as_array().cloned().unwrap_or_default();
    let mut cols = Vec::new();
    let mut want = |q: &str, wall_filter: &dyn Fn(&str) -> bool, label: &dyn Fn(&str) -> String| {
        for (k, v) in qs.iter().enumerate() {
            if str_at(v, "quantity") == q && wall_filter(str_at(v, "wall")) {
                cols.push((k, label(str_at(v, "wall"))));
            }
        }
    };
    let sides = |w: &str| w == SIDES;
    want("k_height_mean", &sides, &|_| "K height, mean".into());
    want("k_height_median", &sides, &|_| "K height, median".into());
    want("k_depth_mean", &sides, &|_| "K depth, mean".into());
    want("k_depth_median", &sides, &|_| "K depth, median".into());
    want("k_aggregate", &sides, &|_| "K aggregate".into());
    want("thrust_n_per_m", &|w| !w.is_empty() && w != SIDES, &|w| {
        format!("thrust {w} (kN/m)")
    });
    want("fill_height_m", &|w| w.is_empty(), &|_| "H (m)".into());
    cols
}

/// The page of an ensemble: `e` is its `ensemble.json`, `first` the first
/// finished member's `summary.json`, `figures` the `(stem, svg)` charts.
pub(crate) fn ensemble_page(e: &Value, first: Option<&Value>, figures: &[(String, String)]) -> String {
    let name = str_at(e, "ensemble");
    let members = e["members"].as_array().cloned().unwrap_or_default();
    let mut page = Page::new(&format!("{name}: ensemble of {} seeds", members.len()));
    let seeds: Vec<u64> = members.iter().filter_map(|m| m["seed"].as_u64()).collect();
    page.raw(&format!(
        "<p class=\"lead\">{} members of the scenario <code>{}</code> with seeds {} to {}; {} finished, {} of them at rest. \
         The statistics are over the finished members; each member's own page is linked in the table.</p>\n",
        members.len(),
        escape(str_at(e, "scenario_file")),
        seeds.first().copied().unwrap_or(0),
        seeds.last().copied().unwrap_or(0),
        e["finished"].as_u64().unwrap_or(0),
        e["at_rest"].as_u64().unwrap_or(0),
    ));
    if let Some(s) = first {
        page.raw(&format!(
            "<p>The first member: {}</p>\n",
            escape(&sabo_report::html::run::sentence(s))
        ));
    }
    page.raw(
        "<nav><a href=\"#members\">members</a><a href=\"#statistics\">statistics</a>\
         <a href=\"#warnings\">warnings</a><a href=\"#figures\">figures</a></nav>\n",
    );
    page.section("members", "Members");
    let cols = seed_columns(e);
    let mut header: Vec<String> = ["seed", "status", "end reason"].iter().map(|s| s.to_string()).collect();
    header.extend(cols.iter().map(|(_, l)| l.clone()));
    let rows: Vec<Vec<Cell>> = members
        .iter()
        .map(|m| {
            let seed = m["seed"].as_u64().unwrap_or(0);
            let status = str_at(m, "status");
            let mut r = vec![
                if status == "finished" {
                    member_link(str_at(m, "folder"), &format!("{seed} ({})", str_at(m, "folder")))
                } else {
                    Cell::text(format!("{seed} ({})", str_at(m, "folder")))
                },
                Cell::text(status),
                Cell::text(str_at(m, "end_reason")),
            ];
            for (q, label) in &cols {
                let values = e["quantities"][*q]["values"].as_array().cloned().unwrap_or_default();
                let scale = if label.starts_with("thrust") { 1e-3 } else { 1.0 };
                r.push(match values.iter().position(|v| v["seed"].as_u64() == Some(seed)) {
                    Some(k) => Cell::number(e, &format!("quantities.{q}.values.{k}.value"), scale, 4),
                    None => Cell::text(""),
                });
            }
            r
        })
        .collect();
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    page.table("members-table", &header_refs, &rows);
    page.section("statistics", "Statistics over the seeds");
    page.para(
        "Each quantity of the members' summaries over the finished members: n, mean, sample standard deviation, \
         median, the 5th and 95th percentiles, min and max (ensemble.json; SI units as its description says).",
    );
    let qs = e["quantities"].as_array().map_or(0, Vec::len);
    let stats: Vec<Vec<Cell>> = (0..qs)
        .map(|k| {
            let p = format!("quantities.{k}");
            let mut r = vec![
                Cell::text(str_at(e, &format!("{p}.quantity"))),
                Cell::text(str_at(e, &format!("{p}.wall"))),
            ];
            for f in ["n", "mean", "sd", "median", "p05", "p95", "min", "max"] {
                r.push(Cell::number(e, &format!("{p}.{f}"), 1.0, 4));
            }
            r.push(Cell::text(str_at(e, &format!("{p}.description"))));
            r
        })
        .collect();
    page.table(
        "statistics-table",
        &[
            "quantity", "wall", "n", "mean", "sd", "median", "p05", "p95", "min", "max", "what",
        ],
        &stats,
    );
    if let Some(s) = first {
        page.para("Reference theories (the first member's; the same material in every member):");
        sabo_report::html::run::reference_table(&mut page, s, |s, p| Cell::text(sig(num_at(s, p), 3)));
    }
    page.section("warnings", "Warnings");
    let warnings: Vec<String> = e["warnings"]
        .as_array()
        .map(|a| a.iter().filter_map(|w| w.as_str().map(String::from)).collect())
        .unwrap_or_default();
    if warnings.is_empty() {
        page.raw("<p class=\"ok\">None.</p>\n");
    } else {
        page.warnings(&warnings);
    }
    page.section("figures", "Figures");
    for (stem, svg) in figures {
        page.figure(stem, svg, &figure_caption(stem));
    }
    page.raw(&format!(
        "<p class=\"small\">Files: <a href=\"{j}\">{j}</a>, <a href=\"{c}\">{c}</a>, <a href=\"{s}\">{s}</a>.</p>\n",
        j = ENSEMBLE_JSON,
        c = ENSEMBLE_CSV,
        s = ENSEMBLE_SEEDS_CSV
    ));
    page.finish()
}

fn figure_caption(stem: &str) -> String {
    match stem {
        s if s == BAND_FIGURE => {
            "Side-wall pressure over the seeds: the mean per bin (line) and one sample standard deviation (band)."
                .into()
        }
        s if s == FRONT_BAND_FIGURE => {
            "Front-wall pressure per back pressure over the seeds: mean and one standard deviation.".into()
        }
        s if s == K_BY_SEED_FIGURE => "K of the side walls, each seed; dashed: the mean over the seeds.".into(),
        s => format!("{s} (design chart)"),
    }
}

/// The page of a sweep: its `sweep.csv` table (each variant linked to its
/// page) and its design charts.
pub(crate) fn sweep_page(name: &str, file: &str, t: &Table, figures: &[(String, String)]) -> String {
    let mut page = Page::new(&format!("{name}: sweep of {} variants", t.rows.len()));
    let status = t.column("status");
    let finished = status.map_or(0, |c| t.rows.iter().filter(|r| r[c] == FINISHED).count());
    page.raw(&format!(
        "<p class=\"lead\">{} variants of the sweep <code>{}</code>, {finished} finished. Each row is a variant's \
         key results from its summary.json (sweep.csv, shown rounded, without its wall_time_s); its own page is linked.</p>\n",
        t.rows.len(),
        escape(file)
    ));
    page.section("variants", "Variants");
    let folder = t.column("folder");
    // Not the clock's column: the page is the same however fast it ran.
    let shown: Vec<usize> = (0..t.columns.len())
        .filter(|&k| t.columns[k] != "wall_time_s")
        .collect();
    let header: Vec<&str> = shown.iter().map(|&k| t.columns[k].as_str()).collect();
    let rows: Vec<Vec<Cell>> = t
        .rows
        .iter()
        .map(|r| {
            shown
                .iter()
                .map(|&k| (k, &r[k]))
                .map(|(k, v)| {
                    let done = status.is_some_and(|c| r[c] == FINISHED);
                    if Some(k) == folder && done {
                        member_link(v, v)
                    } else {
                        match v.parse::<f64>() {
                            Ok(x) if !v.is_empty() && v.contains(['.', 'e']) => Cell::text(sig(x, 4)),
                            _ => Cell::text(v.clone()),
                        }
                    }
                })
                .collect()
        })
        .collect();
    page.table("variants-table", &header, &rows);
    page.section("figures", "Design charts");
    if figures.is_empty() {
        page.para("The sweep file asks for no charts.");
    }
    for (stem, svg) in figures {
        page.figure(stem, svg, &figure_caption(stem));
    }
    page.raw(&format!(
        "<p class=\"small\">File: <a href=\"{c}\">{c}</a>.</p>\n",
        c = SWEEP_CSV
    ));
    page.finish()
}
