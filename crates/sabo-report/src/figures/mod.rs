//! The figures, as SVG written here and rasterised to PNG by resvg:
//!
//! - [`force_chains`] (the paper's Figs. 5b, 8b): particles as ellipses to
//!   scale, each particle-particle contact a segment between the two
//!   centres whose width is proportional to the contact force, each wall
//!   contact an arrow of the force on the wall, with a length scale bar and
//!   the force scales;
//! - [`wall_pressure`] (Figs. 6b, 8c): the side walls' pressure against
//!   height, with the reference coefficients' lines `K sigma_vmax z / H`
//!   (Jaky, Rankine, Coulomb) and `K0` times the measured vertical stress;
//! - [`k_vs_omega`] (Fig. 7): K of every side-wall particle against its
//!   contact angle omega, eq. 23's height reading in one panel, its depth
//!   reading and K against the measured vertical stress in the other;
//! - [`compare`]: several runs' side-wall profiles on one chart;
//! - [`design_chart::design_chart`]: a result of a parameter sweep against
//!   one parameter, one line per value of another.
//!
//! Text is drawn as outlines of a bundled font ([`font`]), so the SVG and
//! the PNG look the same on a machine without fonts.

pub mod chart;
pub mod convergence;
pub mod design_chart;
pub mod ensemble;
pub mod font;
mod reference_lines;
pub mod repose;
pub mod svg;

use chart::{Chart, Key, LABEL_SIZE, PALETTE, TICK_SIZE, legend, nice_range};
use font::Anchor;
use svg::Svg;

use crate::analysis::{Analysis, WallRole};
use crate::record::RunRecord;

/// The contact angle `omega` in `[0, 180)` folded to the chord's
/// inclination from the horizontal, `min(omega, 180 - omega)` in `[0,
/// 90]`: a chord and its mirror image about the vertical (a wall's
/// normal) are neighbours (15° and 165° both 15°, 178° 2°), as the
/// earth pressure on a vertical wall cannot tell them apart. 0: a
/// horizontal chord (the force vertical); 90: a vertical chord.
pub(crate) fn fold_omega(omega_deg: f64) -> f64 {
    let w = omega_deg.rem_euclid(180.0);
    w.min(180.0 - w)
}

/// Pixels of the PNG per SVG pixel.
pub const PNG_SCALE: f32 = 2.0;

/// Most compressed bytes per IDAT chunk of a PNG [`to_png`] writes (the
/// PNG format's limit is 2^31 - 1): large enough that the chunks' own 12
/// bytes each do not count, small enough that the encoder's buffer stays
/// small.
const PNG_CHUNK_BYTES: usize = 256 * 1024;

/// Renders an SVG document to PNG bytes at `scale` pixels per SVG pixel
/// (size: the SVG's, times `scale`, rounded up), on a white background.
///
/// The picture is opaque (white first, then everything drawn over it), so
/// it is stored as 8-bit RGB without the alpha channel, compressed with
/// the `png` crate's fast setting (fdeflate and its filter choice) rather
/// than zlib's default level: on the Example 1 figures the files are
/// 1.6-2x larger (0.87 MB for the force chains) and `sabo report` takes
/// 0.16 s of CPU instead of 0.28 s. The pixels are the same; the bytes
/// depend only on the SVG and `scale`.
pub fn to_png(svg: &str, scale: f32) -> Result<Vec<u8>, String> {
    use resvg::{tiny_skia, usvg};
    let tree = usvg::Tree::from_str(svg, &usvg::Options::default()).map_err(|e| e.to_string())?;
    let size = tree
        .size()
        .to_int_size()
        .scale_by(scale)
        .ok_or("the figure has no size")?;
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height()).ok_or("the figure has no size")?;
    pixmap.fill(tiny_skia::Color::WHITE);
    resvg::render(
        &tree,
        tiny_skia::Transform::from_scale(scale, scale),
        &mut pixmap.as_mut(),
    );
    let mut out = Vec::new();
    let mut encoder = png::Encoder::new(&mut out, size.width(), size.height());
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.set_compression(png::Compression::Fast);
    let mut writer = encoder.write_header().map_err(|e| e.to_string())?;
    // Premultiplied RGBA with alpha 255 everywhere is plain RGB, handed to
    // the encoder a row at a time: a whole RGB copy of the picture (8 MB
    // for the force chains) would be memory the process maps and faults in
    // just to read it once.
    let mut stream = writer
        .stream_writer_with_size(PNG_CHUNK_BYTES)
        .map_err(|e| e.to_string())?;
    let mut row = Vec::with_capacity(3 * size.width() as usize);
    for pixels in pixmap.data().chunks_exact(4 * size.width() as usize) {
        row.clear();
        row.extend(pixels.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]));
        std::io::Write::write_all(&mut stream, &row).map_err(|e| e.to_string())?;
    }
    stream.finish().map_err(|e| e.to_string())?;
    writer.finish().map_err(|e| e.to_string())?;
    Ok(out)
}

/// A force with a unit chosen for its size (N, kN, MN).
fn force_label(f: f64) -> String {
    let a = f.abs();
    if a >= 1e6 {
        format!("{} MN", trim(f / 1e6))
    } else if a >= 1e3 {
        format!("{} kN", trim(f / 1e3))
    } else {
        format!("{} N", trim(f))
    }
}

fn trim(v: f64) -> String {
    let s = format!("{v:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// A round value (1, 2, 5 x 10^k) at or below `v`.
fn round_down(v: f64) -> f64 {
    if v.is_nan() || v <= 0.0 {
        return 0.0;
    }
    let p = 10f64.powf(v.log10().floor());
    let m = v / p;
    let k = if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    k * p
}

/// Draws an arrow from `(x, y)` by `(dx, dy)` px with a head of `head` px.
fn arrow(svg: &mut Svg, (x, y): (f64, f64), (dx, dy): (f64, f64), color: &str, width: f64, head: f64) {
    let len = (dx * dx + dy * dy).sqrt();
    if len < 1e-9 {
        return;
    }
    let (ux, uy) = (dx / len, dy / len);
    let head = head.min(0.6 * len);
    let (bx, by) = (x + dx - ux * head, y + dy - uy * head);
    svg.line(x, y, bx, by, color, width, r#"stroke-linecap="butt""#);
    let (nx, ny) = (-uy * 0.45 * head, ux * 0.45 * head);
    svg.polygon(&[(x + dx, y + dy), (bx + nx, by + ny), (bx - nx, by - ny)], color);
}

/// The force-chain figure of a run (Figs. 5b, 8b).
pub fn force_chains(record: &RunRecord, analysis: &Analysis) -> String {
    let st = &record.state;
    let d_mean = analysis.fill.mean_particle_diameter_m.max(1e-9);
    // The largest forces set the scales: a contact of the largest force is
    // drawn 0.45 mean diameters wide; the largest wall force an arrow of
    // 1.6 mean diameters.
    let f_max = st.contacts.iter().map(|c| c.force_on_i.length()).fold(0.0, f64::max);
    let w_max = st
        .wall_contacts
        .iter()
        .map(|c| c.force_on_wall.length())
        .fold(0.0, f64::max);
    let arrow_m = 1.6 * d_mean;
    // World window: the particles, the walls up to the fill top, room for
    // the arrows.
    let top = analysis.fill.base_elevation_m + analysis.fill.height_m;
    let mut lo = glam::DVec2::splat(f64::INFINITY);
    let mut hi = glam::DVec2::splat(f64::NEG_INFINITY);
    for p in &st.particles {
        let r = p.a_m.max(p.b_m);
        lo = lo.min(p.position - r);
        hi = hi.max(p.position + r);
    }
    for w in &record.walls {
        for q in [w.segment.start, w.segment.end] {
            let q = glam::DVec2::new(q.x, q.y.min(top));
            lo = lo.min(q);
            hi = hi.max(q);
        }
    }
    if !lo.is_finite() {
        lo = glam::DVec2::ZERO;
        hi = glam::DVec2::ONE;
    }
    lo -= arrow_m + 0.2 * d_mean;
    hi += glam::DVec2::new(arrow_m + 0.2 * d_mean, 0.5 * d_mean);
    let span = (hi - lo).max(glam::DVec2::splat(1e-6));
    let scale = (760.0 / span.x).min(860.0 / span.y);
    let (pw, ph) = (span.x * scale, span.y * scale);
    let (left, top_px) = (40.0, 66.0);
    let legend_h = 96.0;
    let (w, h) = ((pw + 80.0).max(560.0), ph + top_px + legend_h);
    let left = left + 0.5 * (w - 80.0 - pw);
    let px = |p: glam::DVec2| (left + (p.x - lo.x) * scale, top_px + (hi.y - p.y) * scale);

    let mut svg = Svg::new(w, h);
    svg.text(
        &format!("Force chains: {}", record.facts.scenario),
        0.5 * w,
        26.0,
        chart::TITLE_SIZE,
        Anchor::Middle,
        "#000000",
    );
    svg.text(
        &format!(
            "{} particles, {} contacts, t = {} s; H = {:.3} m",
            st.particles.len(),
            st.contacts.len(),
            trim(st.time_s),
            analysis.fill.height_m
        ),
        0.5 * w,
        46.0,
        TICK_SIZE,
        Anchor::Middle,
        "#444444",
    );
    svg.begin_clip("plot", left, top_px, pw, ph);
    // Walls.
    for wall in &record.walls {
        let (a, b) = (px(wall.segment.start), px(wall.segment.end));
        if wall.removed {
            svg.line(a.0, a.1, b.0, b.1, REMOVED_WALL, 2.0, r#"stroke-dasharray="8 6""#);
        } else {
            svg.line(a.0, a.1, b.0, b.1, "#222222", 3.0, r#"stroke-linecap="square""#);
        }
    }
    // Particles, to scale.
    svg.begin_group("particles");
    for p in &st.particles {
        svg.ellipse(
            "particle",
            px(p.position),
            (p.a_m * scale, p.b_m * scale),
            -p.angle_rad.to_degrees(),
            "#eeeae0",
            "#9a9384",
            0.8,
        );
    }
    svg.end_group();
    // Contact forces: centre to centre, width proportional to the force.
    let width_max = 0.45 * d_mean * scale;
    svg.begin_group("contact-forces");
    for c in &st.contacts {
        let f = c.force_on_i.length();
        let (Some(pi), Some(pj)) = (st.particles.get(c.i as usize), st.particles.get(c.j as usize)) else {
            continue;
        };
        if !(f > 0.0 && f_max > 0.0) {
            continue;
        }
        let (a, b) = (px(pi.position), px(pj.position));
        svg.line(
            a.0,
            a.1,
            b.0,
            b.1,
            "#b2182b",
            width_max * f / f_max,
            r#"stroke-linecap="round" class="contact""#,
        );
    }
    svg.end_group();
    // Wall forces: arrows from the contact point along the force on the wall.
    svg.begin_group("wall-forces");
    let arrow_px = arrow_m * scale;
    for c in &st.wall_contacts {
        let f = c.force_on_wall;
        if !(f.length() > 0.0 && w_max > 0.0) {
            continue;
        }
        let d = f / w_max * arrow_px;
        arrow(&mut svg, px(c.point), (d.x, -d.y), "#2166ac", 2.0, 8.0);
    }
    svg.end_group();
    svg.end_group();
    svg.rect(left, top_px, pw, ph, "none", "#bbbbbb", 0.8);

    // Legend: length scale, contact-force width, wall-force arrow.
    let y0 = top_px + ph + 28.0;
    let bar_m = round_down(0.25 * span.x);
    let x0 = left + 10.0;
    svg.line(x0, y0, x0 + bar_m * scale, y0, "#000000", 3.0, "");
    for x in [x0, x0 + bar_m * scale] {
        svg.line(x, y0 - 6.0, x, y0 + 6.0, "#000000", 1.5, "");
    }
    svg.text(
        &format!("{} m", trim(bar_m)),
        x0 + 0.5 * bar_m * scale,
        y0 + 22.0,
        LABEL_SIZE,
        Anchor::Middle,
        "#000000",
    );
    let mut x = x0 + bar_m * scale + 40.0;
    if f_max > 0.0 {
        let f_ref = round_down(0.5 * f_max);
        let wpx = width_max * f_ref / f_max;
        svg.line(x, y0, x + 50.0, y0, "#b2182b", wpx, r#"stroke-linecap="round""#);
        svg.text(
            &format!("contact force {}", force_label(f_ref)),
            x + 62.0,
            y0 + 5.0,
            LABEL_SIZE,
            Anchor::Start,
            "#000000",
        );
        x += 72.0 + font::width(&format!("contact force {}", force_label(f_ref)), LABEL_SIZE) + 20.0;
    }
    if w_max > 0.0 {
        let f_ref = round_down(w_max);
        let len = arrow_px * f_ref / w_max;
        arrow(&mut svg, (x, y0), (len, 0.0), "#2166ac", 2.0, 8.0);
        svg.text(
            &format!("force on wall {}", force_label(f_ref)),
            x + len + 10.0,
            y0 + 5.0,
            LABEL_SIZE,
            Anchor::Start,
            "#000000",
        );
    }
    let note = if record.walls.iter().any(|w| w.removed) {
        "segment width proportional to the contact force (centre to centre); arrows: forces on the walls; \
         dashed: a wall a stage removed"
    } else {
        "segment width proportional to the contact force (centre to centre); arrows: forces on the walls"
    };
    svg.text(note, 0.5 * w, y0 + 52.0, TICK_SIZE, Anchor::Middle, "#444444");
    svg.finish(&format!("Force chains: {}", record.facts.scenario))
}

fn side_walls(analysis: &Analysis) -> impl Iterator<Item = &crate::analysis::WallResult> {
    analysis.walls.iter().filter(|w| w.role == WallRole::Side)
}

/// The bin the profiles are drawn in (the first wall's, which may be wider
/// than the scenario's `pressure_bin` where the wall contacts are spaced
/// wider), or `fallback` where no wall has a profile.
fn drawn_bin<'a>(walls: impl Iterator<Item = &'a crate::analysis::WallResult>, fallback: f64) -> f64 {
    walls
        .filter_map(|w| w.profile.first().map(|b| b.to_m - b.from_m))
        .next()
        .unwrap_or(fallback)
}

/// The plot rectangle of the charts (px).
/// Colour of a wall a stage removed (drawn dashed where it was).
const REMOVED_WALL: &str = "#9a9a9a";
const PLOT: (f64, f64, f64, f64) = (78.0, 62.0, 560.0, 520.0);
/// The charts' size (px).
const CHART_SIZE: (f64, f64) = (680.0, 650.0);

/// Room left right of a profile's largest value (a fraction of it).
const PROFILE_HEADROOM: f64 = 1.05;

/// The chart of a profile against height: x from 0 to `x_max`, height
/// from 0 to `y_max`, in the standard plot rectangle.
fn profile_chart(x_max: f64, y_max: f64) -> Chart {
    plot_chart(nice_range(0.0, x_max), nice_range(0.0, y_max))
}

/// A chart of the data ranges `x` and `y` in the standard plot rectangle,
/// ticks every 1-2-5 step.
fn plot_chart(x: (f64, f64), y: (f64, f64)) -> Chart {
    Chart {
        x,
        x_step: None,
        y,
        left: PLOT.0,
        top: PLOT.1,
        width: PLOT.2,
        height: PLOT.3,
    }
}

/// The wall-pressure figure while it is drawn: the chart, the SVG so far
/// and the legend's entries. [`wall_pressure`] draws the axes and the
/// profiles, then calls the overlays (each a function taking this), then
/// closes the plot and draws the legend: a further overlay (a resultant's
/// point of application, a reference theory's line) is one more call in
/// [`wall_pressure`]'s list.
pub(crate) struct PressureFigure<'a> {
    /// The chart: pressure (kPa) against height (m).
    pub chart: Chart,
    /// The SVG, inside the plot's clip group while overlays draw.
    pub svg: Svg,
    /// The legend's entries so far.
    pub keys: Vec<(String, Key<'a>)>,
}

/// How the secondary pressure definition is drawn: lighter than the
/// primary (an opacity group).
const SECONDARY_OPACITY: f64 = 0.4;

/// Pressure against wall height for the side walls (Figs. 6b, 8c). The
/// primary reading (solid steps) is each bin's `sum P_h / (bin length t)`,
/// the pressure whose integral is the wall's thrust; the secondary, drawn
/// lighter, is each contact's `P_h / (d t)` (eq. 23's `sigma_h`). Then the
/// overlays: the reference coefficients' lines and `K0` times the
/// measured stress.
pub fn wall_pressure(record: &RunRecord, analysis: &Analysis) -> String {
    let mut fig = pressure_axes(record, analysis);
    pressure_profiles(&mut fig, analysis);
    // Overlays, in drawing order.
    reference_overlay(&mut fig, analysis);
    measured_stress_overlay(&mut fig, analysis);
    let PressureFigure { chart, mut svg, keys } = fig;
    svg.end_group();
    // Each side wall's resultant thrust at its height of application,
    // outside the clip so its label may pass the plot's edge.
    mark_resultants(&mut svg, &chart, analysis);
    legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    svg.finish(&format!("Wall pressure: {}", record.facts.scenario))
}

/// Marks each side wall's resultant on the wall-pressure figure: a
/// diamond at the thrust's height of application, on the pressure axis at
/// the wall's mean pressure `P / (H t)`, an arrow towards the wall (the
/// height axis), and the label `P = .. kN/m at h = .. m`.
pub(crate) fn mark_resultants(svg: &mut Svg, chart: &Chart, analysis: &Analysis) {
    let h = analysis.fill.height_m;
    let t = analysis.fill.thickness_m;
    // Coloured as the pressure figure colours its walls: the k-th side
    // wall still in place.
    let sides = analysis.walls.iter().filter(|w| w.role == WallRole::Side && !w.removed);
    // Labels: (text, x, baseline y, colour), placed after the markers so
    // that two resultants at nearly the same height do not overwrite
    // each other's label.
    let mut labels: Vec<(String, f64, f64, &str)> = Vec::new();
    for (k, w) in sides.enumerate() {
        let Some(d) = analysis.design.get(w.index) else {
            continue;
        };
        // Heights on the figure are above the base; the foot of a side
        // wall on the floor is at the base.
        let y = d.height_of_application_m + d.foot_m[1] - analysis.fill.base_elevation_m;
        if !y.is_finite() || h.is_nan() || h <= 0.0 {
            continue;
        }
        let color = PALETTE[k % PALETTE.len()];
        let mean_kpa = d.thrust_n / (h * t) / 1e3;
        let (x, py) = (chart.px(mean_kpa), chart.py(y));
        let r = 6.0;
        svg.polygon(&[(x, py - r), (x + r, py), (x, py + r), (x - r, py)], color);
        svg.line(chart.px(0.0), py, x - r, py, color, 1.2, "");
        svg.polygon(
            &[
                (chart.px(0.0), py),
                (chart.px(0.0) + 8.0, py - 4.0),
                (chart.px(0.0) + 8.0, py + 4.0),
            ],
            color,
        );
        labels.push((
            format!(
                "P = {:.3} kN/m at h = {:.3} m",
                d.thrust_n_per_m / 1e3,
                d.height_of_application_m
            ),
            x + r + 4.0,
            py - 6.0,
            color,
        ));
    }
    const SIZE: f64 = 11.0;
    let gap = SIZE * 1.35;
    labels.sort_by(|a, b| a.2.total_cmp(&b.2));
    for i in 1..labels.len() {
        let floor = labels[i - 1].2 + gap;
        if labels[i].2 < floor {
            labels[i].2 = floor;
        }
    }
    for (text, x, y, color) in &labels {
        let w = font::width(text, SIZE);
        // A translucent backing: the label stays readable over the
        // profiles without hiding them.
        svg.raw(&format!(
            r##"<rect x="{:.2}" y="{:.2}" width="{:.2}" height="{:.2}" fill="#ffffff" fill-opacity="0.7"/>"##,
            x - 2.0,
            y - SIZE,
            w + 4.0,
            SIZE * 1.3
        ));
        svg.text(text, *x, *y, SIZE, Anchor::Start, color);
    }
}

/// The chart of the wall-pressure figure, its axes drawn and the plot's
/// clip group open.
fn pressure_axes<'a>(record: &RunRecord, analysis: &Analysis) -> PressureFigure<'a> {
    let fill = &analysis.fill;
    let h = fill.height_m;
    let (k0, phi) = (analysis.reference.k0_jaky, analysis.reference.friction_angle_deg);
    // Room for the reference lines `K sigma_vmax z / H` of K0 and the Ka
    // (Kp is drawn only where it fits).
    let mut p_max: f64 = k0.max(analysis.reference.ka_rankine) * fill.sigma_vmax_pa;
    for w in side_walls(analysis) {
        for b in &w.profile {
            p_max = p_max.max(b.pressure_pa);
        }
    }
    for c in &analysis.wall_contacts {
        if analysis.walls[c.wall].role == WallRole::Side {
            p_max = p_max.max(c.sigma_h_pa);
        }
    }
    for s in &analysis.stress {
        p_max = p_max.max(k0 * s.sigma_v_pa);
    }
    let p_max = if p_max.is_finite() && p_max > 0.0 { p_max } else { 1e3 };
    let y_hi = side_walls(analysis)
        .flat_map(|w| w.profile.last().map(|b| b.to_m))
        .fold(h, f64::max);
    let chart = profile_chart(p_max / 1e3, y_hi);
    let bin = drawn_bin(side_walls(analysis), fill.pressure_bin_m);
    let mut svg = Svg::new(CHART_SIZE.0, CHART_SIZE.1);
    chart.axes(
        &mut svg,
        "horizontal pressure σ_h (kPa)",
        "height above the bottom (m)",
        &format!("Wall pressure: {}", record.facts.scenario),
        &format!(
            "H = {:.3} m, σ_{{vmax}} = {:.2} kPa, bins of {:.3} m, K_0 = 1 - sin φ = {:.3} (φ = {:.1}°)",
            h,
            fill.sigma_vmax_pa / 1e3,
            bin,
            k0,
            phi
        ),
    );
    svg.begin_clip("plot", chart.left, chart.top, chart.width, chart.height);
    PressureFigure {
        chart,
        svg,
        keys: Vec::new(),
    }
}

/// Each side wall's bins (primary) and its contacts' `P_h / (d t)`
/// (secondary, lighter).
fn pressure_profiles(fig: &mut PressureFigure<'_>, analysis: &Analysis) {
    let chart = fig.chart;
    // A wall a stage removed holds nothing: not drawn as a zero profile.
    for (k, w) in side_walls(analysis).filter(|w| !w.removed).enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let mut pts = Vec::new();
        for b in &w.profile {
            let x = chart.px(b.pressure_pa / 1e3);
            pts.push((x, chart.py(b.from_m)));
            pts.push((x, chart.py(b.to_m)));
        }
        fig.svg.polyline(&pts, color, 2.4, "");
        fig.keys.push((
            format!("{} wall: Σ P_h / (bin t), primary", w.name),
            Key::Line(color, None),
        ));
        fig.svg.raw(&format!(r#"<g opacity="{SECONDARY_OPACITY}">"#));
        for c in analysis.wall_contacts.iter().filter(|c| c.wall == w.index) {
            if c.sigma_h_pa.is_finite() {
                fig.svg.circle(
                    chart.px(c.sigma_h_pa / 1e3),
                    chart.py(c.height_m),
                    3.0,
                    "none",
                    color,
                    1.2,
                );
            }
        }
        fig.svg.end_group();
        fig.keys.push((
            format!("{} wall: P_h / (d t) per contact (eq. 23)", w.name),
            Key::Ring(color),
        ));
    }
}

/// The reference coefficients' lines `K sigma_vmax z / H` (Jaky's K0,
/// Rankine's and Coulomb's Ka, Rankine's Kp where it fits:
/// [`reference_lines`]), from the scenario's `reference` angles or, without
/// them, the contacts' friction.
fn reference_overlay(fig: &mut PressureFigure<'_>, analysis: &Analysis) {
    reference_lines::draw(&mut fig.svg, &fig.chart, analysis, &mut fig.keys);
}

/// Jaky's `K0` of the summary's `reference` times the measured
/// (Love-Weber) vertical stress.
fn measured_stress_overlay(fig: &mut PressureFigure<'_>, analysis: &Analysis) {
    let chart = fig.chart;
    let k0 = analysis.reference.k0_jaky;
    let measured: Vec<(f64, f64)> = analysis
        .stress
        .iter()
        .filter(|s| s.sigma_v_pa.is_finite())
        .map(|s| (chart.px(k0 * s.sigma_v_pa / 1e3), chart.py(s.centre_m())))
        .collect();
    if measured.len() >= 2 {
        fig.svg.polyline(&measured, "#777777", 1.5, r#"stroke-dasharray="2 3""#);
        fig.keys.push((
            "K_0 σ_v, σ_v measured (Love-Weber)".into(),
            Key::Line("#777777", Some("2 3")),
        ));
    }
}

/// The front wall's pressure per back pressure against height (Fig. 8
/// (c)): each front wall's bins over the load's pressure.
pub fn front_pressure(
    record: &RunRecord,
    analysis: &Analysis,
    fronts: &[crate::front_pressure::FrontPressure],
) -> String {
    let h = analysis.fill.height_m;
    let walls: Vec<_> = fronts
        .iter()
        .filter_map(|f| analysis.walls.iter().find(|w| w.name == f.wall).map(|w| (f, w)))
        .collect();
    let x_max = walls
        .iter()
        .flat_map(|(f, w)| w.profile.iter().map(move |b| b.pressure_pa / f.back_pressure_pa))
        .filter(|v| v.is_finite())
        .fold(1.0, f64::max);
    let y_hi = walls
        .iter()
        .flat_map(|(_, w)| w.profile.last().map(|b| b.to_m))
        .fold(h, f64::max);
    let chart = profile_chart(x_max, y_hi);
    let mut svg = Svg::new(CHART_SIZE.0, CHART_SIZE.1);
    let subtitle = fronts
        .iter()
        .map(|f| {
            format!(
                "{} wall: p = {:.2} kPa, lower/upper third = {:.2}",
                f.wall,
                f.back_pressure_pa / 1e3,
                f.lower_over_upper
            )
        })
        .collect::<Vec<_>>()
        .join("; ");
    chart.axes(
        &mut svg,
        "front wall pressure / back pressure",
        "height above the bottom (m)",
        &format!("Front wall pressure per back pressure: {}", record.facts.scenario),
        &format!(
            "H = {h:.3} m, bins of {:.3} m; {subtitle}",
            drawn_bin(walls.iter().map(|(_, w)| *w), analysis.fill.pressure_bin_m)
        ),
    );
    let mut keys: Vec<(String, Key<'_>)> = Vec::new();
    svg.begin_clip("plot", chart.left, chart.top, chart.width, chart.height);
    // The uniform back pressure itself, for reference.
    svg.polyline(
        &[(chart.px(1.0), chart.py(0.0)), (chart.px(1.0), chart.py(h))],
        "#000000",
        1.5,
        r#"stroke-dasharray="7 4""#,
    );
    keys.push(("back pressure p".into(), Key::Line("#000000", Some("7 4"))));
    for (k, (f, w)) in walls.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let mut pts = Vec::new();
        for b in &w.profile {
            let x = chart.px(b.pressure_pa / f.back_pressure_pa);
            pts.push((x, chart.py(b.from_m)));
            pts.push((x, chart.py(b.to_m)));
        }
        svg.polyline(&pts, color, 2.2, "");
        keys.push((format!("{} wall under {}", w.name, f.load), Key::Line(color, None)));
    }
    svg.end_group();
    legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    svg.finish(&format!(
        "Front wall pressure per back pressure: {}",
        record.facts.scenario
    ))
}

/// Several runs' front wall pressure per back pressure in thirds of the
/// fill height, against the relative height (Fig. 8 (c) for all patterns).
pub fn front_comparison(runs: &[(String, Vec<crate::front_pressure::FrontPressure>)]) -> String {
    use crate::front_pressure::thirds;
    let x_max = runs
        .iter()
        .flat_map(|(_, fs)| fs.iter().flat_map(|f| thirds(f).map(|t| t.2)))
        .filter(|v| v.is_finite())
        .fold(1.0, f64::max);
    // A little room right of the largest value, so no line sits on the frame.
    let chart = profile_chart(x_max * PROFILE_HEADROOM, 1.0);
    let mut svg = Svg::new(CHART_SIZE.0, CHART_SIZE.1);
    let title = "Front wall pressure per back pressure";
    chart.axes(
        &mut svg,
        "front wall pressure / back pressure (mean over a third of H)",
        "height / fill height H",
        title,
        "each run's front wall: sum P_h of the contacts in each third of H over (H/3) t p",
    );
    let mut keys: Vec<(String, Key<'_>)> = Vec::new();
    svg.begin_clip("plot", chart.left, chart.top, chart.width, chart.height);
    svg.polyline(
        &[(chart.px(1.0), chart.py(0.0)), (chart.px(1.0), chart.py(1.0))],
        "#000000",
        1.5,
        r#"stroke-dasharray="7 4""#,
    );
    keys.push(("back pressure p".into(), Key::Line("#000000", Some("7 4"))));
    let mut k = 0;
    for (label, fronts) in runs {
        for f in fronts {
            let color = PALETTE[k % PALETTE.len()];
            k += 1;
            let mut pts = Vec::new();
            for (from, to, ratio) in thirds(f) {
                pts.push((chart.px(ratio), chart.py(from)));
                pts.push((chart.px(ratio), chart.py(to)));
            }
            svg.polyline(&pts, color, 2.2, "");
            keys.push((
                format!("{label} ({} wall), lower/upper {:.2}", f.wall, f.lower_over_upper),
                Key::Line(color, None),
            ));
        }
    }
    svg.end_group();
    legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    svg.finish(title)
}

/// The size of the K-against-omega figure, two panels side by side (px).
const K_OMEGA_SIZE: (f64, f64) = (1300.0, 672.0);
/// The panels' left edges, top, width and height (px).
const K_OMEGA_PANELS: ([f64; 2], f64, f64, f64) = ([78.0, 728.0], 90.0, 520.0, 520.0);
/// A panel's K axis ends at this many times the 90th percentile of its
/// values (or the largest, if lower, or K0, if higher); larger values,
/// the few contacts near an end where a reading's sigma_v vanishes, are
/// drawn as triangles on the top edge.
const K_AXIS_OVER_P90: f64 = 1.5;

/// The top of a K axis for `values` (finite ones) with the reference
/// `k0`: the largest value with a little room, unless the largest is far
/// above the bulk ([`K_AXIS_OVER_P90`]).
fn k_axis_top(values: &[f64], k0: f64) -> f64 {
    let mut v: Vec<f64> = values.iter().copied().filter(|k| k.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let Some(&max) = v.last() else {
        return nice_range(0.0, k0.max(1e-3) * 1.05).1;
    };
    let p90 = v[((v.len() - 1) as f64 * 0.9).round() as usize];
    let top = max.min(K_AXIS_OVER_P90 * p90).max(k0);
    let top = if top > 0.0 { top * 1.05 } else { 1.0 };
    nice_range(0.0, top).1
}

/// K of every side-wall particle against its omega (Fig. 7), in two
/// panels: eq. 23's height reading (the paper's), and its depth reading
/// with K against the measured vertical stress; K axes from 0.
pub fn k_vs_omega(record: &RunRecord, analysis: &Analysis) -> String {
    use crate::analysis::WallContactResult;
    let pts: Vec<&WallContactResult> = analysis
        .wall_contacts
        .iter()
        .filter(|c| analysis.walls[c.wall].role == WallRole::Side && c.omega_deg.is_finite())
        .collect();
    let k0 = analysis.reference.k0_jaky;
    let (w, h) = K_OMEGA_SIZE;
    let (lefts, top, pw, ph) = K_OMEGA_PANELS;
    let mut svg = Svg::new(w, h);
    svg.text(
        &format!("K against ω: {}", record.facts.scenario),
        0.5 * w,
        26.0,
        chart::TITLE_SIZE,
        Anchor::Middle,
        "#000000",
    );
    // A wall a stage removed has no contacts to show.
    let walls: Vec<_> = side_walls(analysis)
        .filter(|w| !record.walls.get(w.index).is_some_and(|g| g.removed))
        .collect();
    let sides_line = match &analysis.sides {
        Some(s) => format!(
            "all side walls: height reading mean {:.2}, median {:.2}; depth reading mean {:.2}, median {:.2}; \
             aggregate sum P_h/(σ_{{vmax}} H t/2) = {:.2}",
            s.k_height.mean, s.k_height.median, s.k_depth.mean, s.k_depth.median, s.k_aggregate
        ),
        None => "no side wall".to_string(),
    };
    svg.text(&sides_line, 0.5 * w, 46.0, TICK_SIZE, Anchor::Middle, "#444444");
    type Pick = fn(&WallContactResult) -> f64;
    let panels: [(&str, &str, String, Pick, Option<Pick>); 2] = [
        (
            "plot-height",
            "height reading (the paper's): σ_v = σ_{vmax} h/H",
            walls
                .iter()
                .map(|w| {
                    format!(
                        "{}: mean {:.2}, median {:.2}",
                        w.name, w.k_height.mean, w.k_height.median
                    )
                })
                .collect::<Vec<_>>()
                .join("; "),
            |c| c.k_height,
            None,
        ),
        (
            "plot-depth",
            "depth reading: σ_v = σ_{vmax} z/H, z = H - h",
            walls
                .iter()
                .map(|w| {
                    format!(
                        "{}: mean {:.2}, median {:.2}, aggregate {:.2}",
                        w.name, w.k_depth.mean, w.k_depth.median, w.k_aggregate
                    )
                })
                .collect::<Vec<_>>()
                .join("; "),
            |c| c.k_depth,
            Some(|c| c.k_measured),
        ),
    ];
    for (k, (id, heading, stats, pick, rings)) in panels.iter().enumerate() {
        let mut values: Vec<f64> = pts.iter().map(|c| pick(c)).collect();
        if let Some(r) = rings {
            values.extend(pts.iter().map(|c| r(c)));
        }
        let with_k0 = rings.is_some();
        let y_top = k_axis_top(&values, if with_k0 { k0 } else { 0.0 });
        let chart = Chart {
            x: (0.0, 90.0),
            x_step: Some(15.0),
            y: (0.0, y_top),
            left: lefts[k],
            top,
            width: pw,
            height: ph,
        };
        chart.axes(
            &mut svg,
            "chord inclination min(ω, 180° - ω) of the wall particle (degrees)",
            "coefficient of earth pressure K",
            "",
            "",
        );
        let cx = chart.left + 0.5 * chart.width;
        svg.text(heading, cx, 68.0, LABEL_SIZE, Anchor::Middle, "#000000");
        svg.text(stats, cx, 84.0, TICK_SIZE, Anchor::Middle, "#444444");
        let mut keys: Vec<(String, Key<'_>)> = Vec::new();
        let mut above = 0usize;
        svg.begin_clip(id, chart.left, chart.top, chart.width, chart.height);
        if with_k0 {
            let y = chart.py(k0);
            svg.line(
                chart.left,
                y,
                chart.left + chart.width,
                y,
                "#000000",
                1.2,
                r#"stroke-dasharray="7 4""#,
            );
        }
        // A value above the axis: a triangle pointing up on the top edge.
        let mut off_scale = |svg: &mut Svg, x: f64, color: &str| {
            above += 1;
            let y = chart.top + 1.0;
            svg.polygon(&[(x, y), (x - 5.0, y + 9.0), (x + 5.0, y + 9.0)], color);
        };
        for (n, w) in walls.iter().enumerate() {
            let color = PALETTE[n % PALETTE.len()];
            for c in pts.iter().filter(|c| c.wall == w.index) {
                let x = chart.px(fold_omega(c.omega_deg));
                let v = pick(c);
                if v.is_finite() {
                    if v > y_top {
                        off_scale(&mut svg, x, color);
                    } else {
                        svg.circle(x, chart.py(v), 4.5, color, "none", 0.0);
                    }
                }
                if let Some(r) = rings {
                    let v = r(c);
                    if v.is_finite() {
                        if v > y_top {
                            off_scale(&mut svg, x, color);
                        } else {
                            svg.circle(x, chart.py(v), 5.0, "none", color, 1.4);
                        }
                    }
                }
            }
            let reading = if with_k0 { "depth reading" } else { "height reading" };
            keys.push((format!("{}: K, {reading}", w.name), Key::Dot(color)));
            if rings.is_some() {
                keys.push((format!("{}: K against measured σ_v", w.name), Key::Ring(color)));
            }
        }
        svg.end_group();
        if with_k0 {
            keys.push((format!("K_0 = 1 - sin φ = {k0:.3}"), Key::Line("#000000", Some("7 4"))));
        }
        if above > 0 {
            keys.push((
                format!("{above} values above the axis, on its top edge"),
                Key::Triangle("#555555"),
            ));
        }
        legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    }
    svg.finish(&format!("K against omega: {}", record.facts.scenario))
}

/// One bin of a comparison profile: from, to (m), side walls in it,
/// mean pressure (Pa).
pub type Step = (f64, f64, usize, f64);

/// How many of a run's profile bins one bin of the comparison merges:
/// one, now that a profile bin is at least 1.25 contact spacings long
/// (bins of one particle diameter were merged three at a time, every
/// other one being empty).
pub const COMPARE_MERGE: usize = 1;

/// Each run's side-wall profile for the comparison: its bins merged
/// [`COMPARE_MERGE`] at a time (the mean pressure of the merged bins), then
/// the mean over its side walls.
pub fn side_wall_means(runs: &[(String, Analysis)]) -> Vec<(String, Vec<Step>)> {
    runs.iter()
        .map(|(label, a)| {
            // A wall a stage removed holds nothing: not a zero pressure.
            let walls: Vec<_> = side_walls(a).filter(|w| !w.removed).collect();
            let n = walls.iter().map(|w| w.profile.len()).max().unwrap_or(0);
            let bins = (0..n.div_ceil(COMPARE_MERGE))
                .filter_map(|k| {
                    let range = k * COMPARE_MERGE..((k + 1) * COMPARE_MERGE).min(n);
                    let mut from = f64::INFINITY;
                    let mut to = f64::NEG_INFINITY;
                    let mut sum = 0.0;
                    let mut count = 0;
                    for w in &walls {
                        let merged: Vec<_> = w.profile.get(range.clone()).unwrap_or(&[]).iter().collect();
                        if merged.is_empty() {
                            continue;
                        }
                        from = from.min(merged[0].from_m);
                        to = to.max(merged[merged.len() - 1].to_m);
                        sum += merged.iter().map(|b| b.pressure_pa).sum::<f64>() / merged.len() as f64;
                        count += 1;
                    }
                    (count > 0).then(|| (from, to, count, sum / count as f64))
                })
                .collect();
            (label.clone(), bins)
        })
        .collect()
}

/// The side walls' pressure profile of several runs on one chart: each
/// run's bins, the mean over its side walls, against height.
pub fn compare(runs: &[(String, Analysis)]) -> String {
    let profiles = side_wall_means(runs);
    let names: Vec<&str> = runs.iter().map(|(l, _)| l.as_str()).collect();
    // The runs' names in the title where they fit in the figure's width
    // (the title is centred on the plot); else their count (the legend
    // names them).
    let full = format!("Side-wall pressure: {}", names.join(", "));
    let title = if font::width(&full, chart::TITLE_SIZE) <= 600.0 {
        full
    } else {
        format!("Side-wall pressure: {} runs", names.len())
    };
    let p_max = profiles
        .iter()
        .flat_map(|(_, b)| b.iter().map(|s| s.3))
        .fold(0.0, f64::max);
    let y_max = runs
        .iter()
        .flat_map(|(_, a)| side_walls(a).flat_map(|w| w.profile.last().map(|b| b.to_m)))
        .fold(0.0, f64::max);
    let chart = profile_chart(
        if p_max > 0.0 { p_max / 1e3 } else { 1.0 },
        if y_max > 0.0 { y_max } else { 1.0 },
    );
    let mut svg = Svg::new(CHART_SIZE.0, CHART_SIZE.1);
    chart.axes(
        &mut svg,
        "horizontal pressure σ_h (kPa), mean of the side walls",
        "height above the bottom (m)",
        &title,
        &format!(
            "{} runs; mean of each run's side walls in place, bin by bin, at the bins' centres",
            runs.len()
        ),
    );
    let mut keys: Vec<(String, Key<'_>)> = Vec::new();
    svg.begin_clip("plot", chart.left, chart.top, chart.width, chart.height);
    for (k, (label, bins)) in profiles.iter().enumerate() {
        let color = PALETTE[k % PALETTE.len()];
        let pts: Vec<(f64, f64)> = bins
            .iter()
            .map(|(from, to, _, p)| (chart.px(p / 1e3), chart.py(0.5 * (from + to))))
            .collect();
        svg.polyline(&pts, color, 2.2, r#"class="run""#);
        for &(x, y) in &pts {
            svg.circle(x, y, 3.5, color, "none", 0.0);
        }
        keys.push((label.clone(), Key::Line(color, None)));
    }
    svg.end_group();
    legend(&mut svg, chart.left + chart.width, chart.top, &keys);
    svg.finish(&title)
}
