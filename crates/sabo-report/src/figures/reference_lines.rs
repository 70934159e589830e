//! The reference coefficients ([`crate::reference`]) drawn on the
//! wall-pressure figure: each `K` as the line `K sigma_vmax z / H`, eq.
//! 23's triangular pressure with that `K`, from `K sigma_vmax` at the
//! bottom to zero at the fill surface; under a surcharge `q` on the fill
//! top, `K (q + (sigma_vmax - q) z / H)`, from `K q` at the surface (the
//! vertical stress of K's depth reading, [`crate::analysis::analyse_loaded`]).

use super::chart::{Chart, Key};
use super::svg::Svg;
use crate::analysis::Analysis;

/// Colour and dash of each line: K0, Rankine Ka, Coulomb Ka, Rankine Kp.
const STYLES: [(&str, &str); 4] = [
    ("#2a7f62", "10 3 2 3"),
    ("#b35806", "4 2"),
    ("#6a3d9a", "1 2"),
    ("#8c510a", "12 4"),
];

/// Draws the reference lines of `analysis` on `chart` (pressure in kPa
/// against height), with their legend entries in `keys`: `K0`, Rankine's
/// and Coulomb's `Ka`, and Rankine's `Kp` only where its bottom end fits
/// the pressure axis. Nothing without a measured `sigma_vmax` (no floor).
pub fn draw<'a>(svg: &mut Svg, chart: &Chart, analysis: &Analysis, keys: &mut Vec<(String, Key<'a>)>) {
    let fill = &analysis.fill;
    let (h, sigma) = (fill.height_m, fill.sigma_vmax_pa);
    if !(sigma.is_finite() && sigma > 0.0 && h > 0.0) {
        return;
    }
    let r = &analysis.reference;
    let mut lines: Vec<(String, f64)> = r.lines().to_vec();
    let kp = r.kp_rankine * sigma / 1e3;
    if kp <= chart.x.1 {
        lines.push((format!("Rankine Kp = {:.3}", r.kp_rankine), r.kp_rankine));
    }
    let q = fill.surcharge_pa;
    let formula = if q != 0.0 {
        "K (q + (σ_vmax - q) z / H)"
    } else {
        "K σ_vmax z / H"
    };
    for ((label, k), (color, dash)) in lines.into_iter().zip(STYLES) {
        if !k.is_finite() {
            continue;
        }
        // The line from (K sigma_vmax, 0) to (K q, H), cut where it leaves
        // the pressure axis (a dashed path far off the canvas is not
        // drawn, and costs the renderer).
        let (bottom, top) = (k * sigma / 1e3, k * q / 1e3);
        if top > chart.x.1 {
            continue;
        }
        let start = if bottom > chart.x.1 {
            (chart.x.1, h * (1.0 - (chart.x.1 - top) / (bottom - top)))
        } else {
            (bottom, 0.0)
        };
        let pts = [(chart.px(start.0), chart.py(start.1)), (chart.px(top), chart.py(h))];
        svg.polyline(&pts, color, 1.4, &format!(r#"stroke-dasharray="{dash}""#));
        keys.push((
            format!("{label} (φ = {:.1}°), {formula}", r.friction_angle_deg),
            Key::Line(color, Some(dash)),
        ));
    }
}
