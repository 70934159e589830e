//! The page of a run or a stage: the scenario in a sentence, the playback,
//! the balance checks, the design quantities per wall with the reference
//! theories, the warnings, the figures and the folder's files.

use std::fmt::Write as _;

use serde_json::Value;

use super::playback::{Playback, SCRIPT};
use super::{Cell, Page, escape, num_at, sig, str_at};

/// What each figure shows, by file stem, in the page's order.
const FIGURES: [(&str, &str); 5] = [
    (
        crate::results_dir::FORCE_CHAINS,
        "Force chains at the end: particles to scale, each contact a segment of width proportional to its force, the walls' contact forces as arrows.",
    ),
    (
        crate::results_dir::WALL_PRESSURE_FIGURE,
        "Side-wall pressure against height: each wall's bins (steps), the contacts' eq. 23 sigma_h (rings), the reference lines and each wall's thrust at its height of application.",
    ),
    (
        crate::results_dir::K_VS_OMEGA,
        "K of each side-wall particle against its chord inclination omega: height reading (left), depth reading and K against the measured sigma_v (right).",
    ),
    (
        crate::results_dir::FRONT_PRESSURE_FIGURE,
        "Front-wall pressure per back pressure against height (Fig. 8 (c)).",
    ),
    (
        crate::results_dir::CONVERGENCE_FIGURE,
        "Convergence: each loaded wall's normal force against time (top), the kinetic energy against the rest threshold (bottom).",
    ),
];

/// The scenario in a sentence, from its summary. The page shows nothing
/// of the clock (wall time, steps per second: they are in summary.json),
/// so the same scenario gives the same page whatever the machine and the
/// thread count.
pub fn sentence(s: &Value) -> String {
    let walls: Vec<&str> = s["walls"]
        .as_array()
        .map(|ws| ws.iter().filter_map(|w| w["name"].as_str()).collect())
        .unwrap_or_default();
    let removed: Vec<&str> = s["removed_walls"]
        .as_array()
        .map(|ws| ws.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    let (ar_min, ar_max) = (
        num_at(s, "grading.aspect_ratio_min"),
        num_at(s, "grading.aspect_ratio_max"),
    );
    let aspect = if (ar_max - ar_min).abs() < 1e-9 {
        format!("aspect ratio {}", sig(ar_min, 3))
    } else {
        format!("aspect ratio {} to {}", sig(ar_min, 3), sig(ar_max, 3))
    };
    let phi = num_at(s, "fill.friction_angle_deg");
    let mut out = format!(
        "{}: {} particles (d50 = {} cm, {aspect}) in a frame {} m wide (walls {}{}); fill height H = {} m, \
         unit weight {} kN/m³, contact friction μ = {} (φ = {}°), slab thickness {} m; ",
        str_at(s, "scenario"),
        s["particles"].as_u64().unwrap_or(0),
        sig(num_at(s, "grading.d50_m") * 100.0, 3),
        sig(num_at(s, "fill.bottom_width_m"), 3),
        walls.join(", "),
        if removed.is_empty() {
            String::new()
        } else {
            format!("; removed by a stage: {}", removed.join(", "))
        },
        sig(num_at(s, "fill.height_m"), 3),
        sig(num_at(s, "fill.unit_weight_n_per_m3") / 1e3, 3),
        sig(phi.to_radians().tan(), 3),
        sig(phi, 3),
        sig(num_at(s, "fill.thickness_m"), 3),
    );
    match s["loads"].as_array().filter(|l| !l.is_empty()) {
        None => out.push_str("no boundary loads. "),
        Some(loads) => {
            let list: Vec<String> = loads
                .iter()
                .map(|l| {
                    format!(
                        "{} ({}, {} kPa)",
                        str_at(l, "label"),
                        str_at(l, "kind"),
                        sig(num_at(l, "pressure_pa") / 1e3, 3)
                    )
                })
                .collect();
            let _ = write!(out, "loads: {}. ", list.join(", "));
        }
    }
    let reason = match str_at(s, "end_reason") {
        "rest" => "at rest",
        "time_limit" => "on its time limit (not at rest)",
        other => other,
    };
    let _ = write!(
        out,
        "The run ended {reason} at t = {} s simulated ({} steps of {} s).",
        sig(num_at(s, "simulated_time_s"), 4),
        s["steps"].as_u64().unwrap_or(0),
        sig(num_at(s, "dt_s"), 3),
    );
    out
}

/// The balance checks: each check's relative error.
fn balance_rows(s: &Value) -> Vec<Vec<Cell>> {
    let mut rows = Vec::new();
    let mut row = |name: &str, path: &str, what: &str| {
        if super::at(s, path).is_some_and(|v| !v.is_null()) {
            rows.push(vec![Cell::text(name), Cell::number(s, path, 1.0, 3), Cell::text(what)]);
        }
    };
    row(
        "horizontal, walls",
        "conservation.horizontal_wall_force_sum_over_weight",
        "sum F_x / W over all wall contacts (the paper's check; zero at rest)",
    );
    row(
        "vertical, walls",
        "conservation.vertical_wall_load_minus_weight_over_weight",
        "(-sum F_y - W) / W (the paper's check; zero at rest)",
    );
    row(
        "horizontal, with loads",
        "balance.x_over_weight",
        "(sum F_wx - L_x) / W, every applied load counted",
    );
    row(
        "vertical, with loads",
        "balance.y_over_weight",
        "(-sum F_wy - W + L_y) / W",
    );
    row("loads", "balance.over_applied", "|residual| / |L|");
    row(
        "unbalanced force",
        "diagnostics.unbalanced_force_over_weight",
        "sum |F_i| / W at the end",
    );
    row(
        "kinetic energy",
        "convergence.kinetic_energy_over_rest_threshold",
        "over the rest criterion's threshold (at most 1 at rest)",
    );
    row(
        "unbalanced force, rest",
        "convergence.unbalanced_force_over_rest_threshold",
        "over the rest criterion's threshold (at most 1 at rest)",
    );
    rows
}

/// The design quantities per wall and the side walls pooled.
fn design_rows(s: &Value) -> Vec<Vec<Cell>> {
    let mut rows = Vec::new();
    let walls = s["walls"].as_array().map_or(0, Vec::len);
    let k = |p: &str| -> [Cell; 5] {
        [
            Cell::number(s, &format!("{p}.height.mean"), 1.0, 3),
            Cell::number(s, &format!("{p}.height.median"), 1.0, 3),
            Cell::number(s, &format!("{p}.depth.mean"), 1.0, 3),
            Cell::number(s, &format!("{p}.depth.median"), 1.0, 3),
            Cell::number(s, &format!("{p}.aggregate"), 1.0, 3),
        ]
    };
    for w in 0..walls {
        let p = format!("walls.{w}");
        let mut r = vec![
            Cell::text(str_at(s, &format!("{p}.name"))),
            Cell::text(str_at(s, &format!("{p}.role"))),
            Cell::text(str_at(s, &format!("{p}.status")).replace('_', " ")),
            Cell::number(s, &format!("{p}.contacts"), 1.0, 6),
            Cell::number(s, &format!("{p}.design.thrust_n_per_m"), 1e-3, 4),
            Cell::number(s, &format!("{p}.design.height_of_application_m"), 1.0, 3),
            Cell::number(s, &format!("{p}.design.moment_about_foot_n_m_per_m"), 1e-3, 4),
            Cell::number(s, &format!("{p}.design.shear_n_per_m"), 1e-3, 3),
        ];
        if super::at(s, &format!("{p}.earth_pressure_coefficient")).is_some() {
            r.extend(k(&format!("{p}.earth_pressure_coefficient")));
        } else {
            r.extend((0..5).map(|_| Cell::text("")));
        }
        rows.push(r);
    }
    if super::at(s, "earth_pressure_coefficient_sides").is_some() {
        let mut r = vec![
            Cell::text(format!(
                "*side walls pooled ({})",
                s["earth_pressure_coefficient_sides"]["walls"].as_u64().unwrap_or(0)
            )),
            Cell::text("side"),
            Cell::text(""),
            Cell::number(s, "earth_pressure_coefficient_sides.height.count", 1.0, 6),
            Cell::text(""),
            Cell::text(""),
            Cell::text(""),
            Cell::text(""),
        ];
        r.extend(k("earth_pressure_coefficient_sides"));
        rows.push(r);
    }
    rows
}

/// The header of [`design_rows`].
pub(crate) const DESIGN_HEADER: [&str; 13] = [
    "wall",
    "role",
    "status",
    "contacts",
    "thrust P (kN/m)",
    "height of P (m)",
    "moment about foot (kN m/m)",
    "shear (kN/m)",
    "K height, mean",
    "K height, median",
    "K depth, mean",
    "K depth, median",
    "K aggregate",
];

/// The fill's numbers.
fn fill_rows(s: &Value) -> Vec<Vec<Cell>> {
    vec![vec![
        Cell::number(s, "fill.height_m", 1.0, 4),
        Cell::number(s, "fill.bottom_width_m", 1.0, 4),
        Cell::number(s, "weight_n", 1e-3, 4),
        Cell::number(s, "fill.sigma_vmax_pa", 1e-3, 4),
        Cell::number(s, "fill.geostatic_sigma_v_bottom_pa", 1e-3, 4),
        Cell::number(s, "fill.unit_weight_n_per_m3", 1e-3, 4),
        Cell::number(s, "solid_fraction.whole_fill", 1.0, 3),
        Cell::number(s, "solid_fraction.window", 1.0, 3),
        Cell::number(s, "grading.d50_m", 100.0, 3),
    ]]
}

/// The front walls' pressure under each back pressure.
fn front_rows(s: &Value) -> Vec<Vec<Cell>> {
    let n = s["front_pressure"].as_array().map_or(0, Vec::len);
    (0..n)
        .map(|k| {
            let p = format!("front_pressure.{k}");
            vec![
                Cell::text(str_at(s, &format!("{p}.load"))),
                Cell::text(str_at(s, &format!("{p}.wall"))),
                Cell::number(s, &format!("{p}.back_pressure_pa"), 1e-3, 4),
                Cell::number(s, &format!("{p}.mean_over_back_pressure"), 1.0, 3),
                Cell::number(s, &format!("{p}.lower_over_upper"), 1.0, 3),
                Cell::number(s, &format!("{p}.thrust_per_back_pressure_m"), 1.0, 3),
                Cell::number(s, &format!("{p}.height_of_application_m"), 1.0, 3),
                Cell::number(s, &format!("{p}.thrust_over_applied"), 1.0, 3),
            ]
        })
        .collect()
}

/// Every warning: the analysis's, then the run's own.
pub fn warnings(s: &Value) -> Vec<String> {
    let list = |v: &Value| -> Vec<String> {
        v.as_array()
            .map(|a| a.iter().filter_map(|w| w.as_str().map(String::from)).collect())
            .unwrap_or_default()
    };
    let mut all = list(&s["warnings"]);
    all.extend(list(&s["diagnostics"]["warnings"]));
    all
}

/// The playback's section: the final state as SVG (shown without
/// scripts), the canvas and its controls (shown by the script), the
/// frames and the script.
fn playback_html(p: &Playback) -> String {
    let last = p.frames.last().map_or(0.0, |f| f.time_s);
    let source = if p.snapshots == 0 {
        "No ParaView snapshots in this folder (the scenario's output.vtk_interval is off, or this is a stage's \
         folder: the run's own page plays the whole run), so the playback is the final state alone"
            .to_string()
    } else {
        format!(
            "The settling, from {} of the run's {} ParaView snapshots{}{}",
            p.from_snapshots,
            p.snapshots,
            if p.from_snapshots < p.snapshots {
                ", evenly spaced"
            } else {
                ""
            },
            if p.from_snapshots < p.frames.len() {
                ", and the final state"
            } else {
                ""
            }
        )
    };
    format!(
        "<p>{}: particles to scale, the force chains in red \
         (width proportional to the contact force). Play, or drag the slider.</p>\n\
         <div id=\"final\"><p class=\"small\">The final state, t = {} s (scripts are off: the playback needs them).</p>{}</div>\n\
         <div id=\"player\" hidden=\"hidden\"><div id=\"controls\"><button id=\"playback-play\" type=\"button\">Play</button>\
         <input id=\"playback-slider\" type=\"range\" min=\"0\" max=\"{}\" value=\"{}\" step=\"1\" aria-label=\"time\"/>\
         <label><input id=\"playback-chains\" type=\"checkbox\" checked=\"checked\"/> force chains</label>\
         <span id=\"playback-time\"></span></div><canvas id=\"playback-canvas\" width=\"900\" height=\"600\"></canvas></div>\n\
         <script type=\"application/json\" id=\"playback-data\">{}</script>\n\
         <script>//<![CDATA[\n{SCRIPT}//]]></script>\n",
        escape(&source),
        sig(last, 4),
        p.final_svg(),
        p.frames.len().saturating_sub(1),
        p.frames.len().saturating_sub(1),
        p.json()
    )
}

/// The page of a run: `summary` is its `summary.json` (as written),
/// `figures` the `(stem, svg)` of the figures drawn, `playback` the
/// settling.
pub fn run_page(summary: &Value, figures: &[(&str, String)], playback: &Playback) -> String {
    let mut page = Page::new(&format!("{}: results", str_at(summary, "scenario")));
    page.raw(&format!("<p class=\"lead\">{}</p>\n", escape(&sentence(summary))));
    page.raw(
        "<nav><a href=\"#playback\">playback</a><a href=\"#balance\">balance</a><a href=\"#design\">design</a>\
         <a href=\"#warnings\">warnings</a><a href=\"#figures\">figures</a><a href=\"#files\">files</a></nav>\n",
    );
    let all_warnings = warnings(summary);
    if !all_warnings.is_empty() {
        page.raw(&format!(
            "<p class=\"bad\">{} warning{}: see <a href=\"#warnings\">below</a>.</p>\n",
            all_warnings.len(),
            if all_warnings.len() == 1 { "" } else { "s" }
        ));
    }
    page.section("playback", "Playback of the settling");
    page.raw(&playback_html(playback));
    page.section("balance", "Balance checks (relative errors)");
    page.table(
        "balance-table",
        &["check", "value", "definition"],
        &balance_rows(summary),
    );
    page.section("design", "Design quantities per wall");
    page.para(
        "Thrust P = sum of the wall contacts' normal forces, per metre of slab; its height of application above the \
         wall's foot; the moment about the foot; K by eq. 23 in the height reading (the paper's) and the depth reading \
         (a ratio of stresses, comparable with K0), and the aggregate K (the wall's thrust over that of sigma_vmax z / H).",
    );
    page.table("design-table", &DESIGN_HEADER, &design_rows(summary));
    page.para("Reference theories, from the friction angles φ of the fill and δ of the wall:");
    reference_table(&mut page, summary, |s, key| Cell::number(s, key, 1.0, 3));
    page.para("The fill:");
    page.table(
        "fill-table",
        &[
            "H (m)",
            "B (m)",
            "weight W (kN/m)",
            "sigma_vmax (kPa)",
            "W / (B t) (kPa)",
            "unit weight (kN/m³)",
            "solid fraction",
            "solid fraction, window",
            "d50 (cm)",
        ],
        &fill_rows(summary),
    );
    let fronts = front_rows(summary);
    if !fronts.is_empty() {
        page.para("Front wall under the back pressure (Fig. 8 (c)):");
        page.table(
            "front-table",
            &[
                "load",
                "wall",
                "p (kPa)",
                "mean / p",
                "lower / upper third",
                "P / (p t) (m)",
                "height of P (m)",
                "P / applied",
            ],
            &fronts,
        );
    }
    if let Some(stages) = summary["stages"].as_array().filter(|s| !s.is_empty()) {
        page.para("Stages (each stage's own page):");
        let rows: Vec<Vec<Cell>> = stages
            .iter()
            .enumerate()
            .map(|(k, st)| {
                let folder = str_at(st, "folder");
                let link = if folder.is_empty() {
                    Cell::text(str_at(st, "name"))
                } else {
                    Cell::Html(format!(
                        "<a href=\"{}/{}\">{}</a>",
                        escape(folder),
                        super::RESULTS_HTML,
                        escape(str_at(st, "name"))
                    ))
                };
                vec![
                    link,
                    Cell::number(summary, &format!("stages.{k}.start_time_s"), 1.0, 4),
                    Cell::number(summary, &format!("stages.{k}.end_time_s"), 1.0, 4),
                    Cell::text(str_at(st, "end_reason")),
                    Cell::number(summary, &format!("stages.{k}.steps"), 1.0, 9),
                ]
            })
            .collect();
        page.table(
            "stages-table",
            &["stage", "start (s)", "end (s)", "end reason", "steps"],
            &rows,
        );
    }
    page.section("warnings", "Warnings");
    if all_warnings.is_empty() {
        page.raw("<p class=\"ok\">None.</p>\n");
    } else {
        page.warnings(&all_warnings);
    }
    page.section("figures", "Figures");
    let mut shown = 0;
    for (stem, caption) in FIGURES {
        if let Some((_, svg)) = figures.iter().find(|(s, _)| *s == stem) {
            page.figure(stem, svg, caption);
            shown += 1;
        }
    }
    if shown == 0 {
        page.para("The scenario's output.figures is off: no figures.");
    }
    page.section("files", "Files of this folder");
    let mut files = String::from("<ul class=\"small\">");
    for f in summary["files"]
        .as_array()
        .into_iter()
        .flatten()
        .filter_map(Value::as_str)
    {
        let _ = write!(files, "<li><a href=\"{}\">{}</a></li>", escape(f), escape(f));
    }
    files.push_str("</ul>\n");
    page.raw(&files);
    page.finish()
}

/// The table of the reference theories of `summary` (a run's summary.json:
/// its `reference` block), the numbers as `number` makes their cells (a
/// run's page links each to its key; an ensemble's shows its first
/// member's).
pub fn reference_table(page: &mut Page, summary: &Value, number: impl Fn(&Value, &str) -> Cell) {
    page.table(
        "reference-table",
        &[
            "φ (deg)",
            "φ from",
            "δ wall (deg)",
            "K0 Jaky",
            "Ka Rankine",
            "Ka Coulomb",
            "Kp Rankine",
        ],
        &[vec![
            number(summary, "reference.friction_angle_deg"),
            Cell::text(str_at(summary, "reference.friction_angle_source")),
            number(summary, "reference.wall_friction_angle_deg"),
            number(summary, "reference.k0_jaky"),
            number(summary, "reference.ka_rankine"),
            number(summary, "reference.ka_coulomb"),
            number(summary, "reference.kp_rankine"),
        ]],
    );
}
