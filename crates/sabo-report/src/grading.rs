//! The fill's solid fraction (porosity) and grading at the end of a run:
//! `summary.json`'s `solid_fraction` and `grading` blocks
//! (docs/outputs.md).
//!
//! Solid fraction, two readings:
//! - whole fill: the particles' total area `sum pi a b` over the area `B H`
//!   of the region the fill occupies, `B` the bottom width between the side
//!   walls (the floor walls' length), `H` the fill height (the highest
//!   particle top above the base). The rough top and the looser layer at
//!   the walls count in it, so it is lower than the bulk's.
//! - window: away from the walls and the top, the rectangle from
//!   `WINDOW_MARGIN_D` mean diameters inside the bottom's ends, above
//!   the base and below the fill surface; the areas of the particles whose
//!   centres lie in it over its area (the centre-count estimate, unbiased
//!   for a homogeneous packing: the parts of boundary particles outside
//!   balance the parts of outside particles inside, on average). NaN where
//!   the fill is too small for a window of `MIN_WINDOW_D` diameters a
//!   side.
//!
//! Porosity is `1 - ` solid fraction (2D: area voids over total area).
//!
//! Grading: the equal-area diameter `d = 2 sqrt(a b)` of each particle,
//! its percentiles `d10, d50, d60, d90` by area (percent finer by area,
//! which is by mass for one density: the sieve curve's measure), the
//! uniformity coefficient `Cu = d60 / d10`; and the aspect ratios `a / b`
//! (min, mean, max, and the count of each value when there are at most
//! `MAX_DISTINCT_ASPECTS` distinct ones).

use serde::Serialize;

use crate::record::ParticleRow;

/// The window's margin from the bottom's ends, the base and the fill
/// surface, in mean particle diameters: the wall's ordered layer reaches
/// about one diameter into the fill, the rough surface about one.
pub(crate) const WINDOW_MARGIN_D: f64 = 2.0;

/// Smallest window side, in mean diameters, for which the centre-count
/// estimate is given: its error comes from the particles cut by the
/// window's edges, of the order of `d / L` per side, so a window a few
/// diameters across no longer measures anything (a 0.04 m window in a
/// 0.6 m box of 0.14 m discs read 1.99). Below it the window reading is
/// NaN (`null`).
pub(crate) const MIN_WINDOW_D: f64 = 3.0;

/// Most distinct aspect ratios counted one by one.
pub(crate) const MAX_DISTINCT_ASPECTS: usize = 8;

/// The solid fraction of the fill at rest.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct SolidFraction {
    /// Whole fill: `sum pi a b / (B H)`.
    pub whole_fill: f64,
    /// `1 - whole_fill`.
    pub porosity_whole_fill: f64,
    /// The window away from the walls and the top: particle area of the
    /// centres inside over the window's area (NaN without a window).
    pub window: f64,
    /// `1 - window`.
    pub porosity_window: f64,
    /// The window: `[x_min, x_max, y_min, y_max]` (m; NaN without one).
    pub window_m: [f64; 4],
    /// Particles whose centres lie in the window.
    pub window_particles: usize,
}

/// One distinct aspect ratio and how many particles have it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct AspectCount {
    /// `a / b`.
    pub aspect_ratio: f64,
    /// Particles with it.
    pub count: usize,
}

/// The grading of the fill.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Grading {
    /// Equal-area diameter `2 sqrt(a b)` below which 10% of the particles'
    /// area lies (m).
    pub d10_m: f64,
    /// ... 50% (m).
    pub d50_m: f64,
    /// ... 60% (m).
    pub d60_m: f64,
    /// ... 90% (m).
    pub d90_m: f64,
    /// Uniformity coefficient `Cu = d60 / d10`.
    pub uniformity_coefficient: f64,
    /// Smallest `a / b`.
    pub aspect_ratio_min: f64,
    /// Mean `a / b` over the particles.
    pub aspect_ratio_mean: f64,
    /// Largest `a / b`.
    pub aspect_ratio_max: f64,
    /// Each distinct `a / b` with its count, ascending, when there are at
    /// most `MAX_DISTINCT_ASPECTS`; empty otherwise.
    pub aspect_ratio_counts: Vec<AspectCount>,
}

/// The diameter below which the fraction `p` of the total weight lies, of
/// `(d, w)` sorted by `d`: linear between the midpoints of each
/// particle's share of the cumulative weight, so equal diameters give that
/// diameter and the result is continuous in `p`.
fn percentile(sorted: &[(f64, f64)], p: f64) -> f64 {
    let total: f64 = sorted.iter().map(|s| s.1).sum();
    if sorted.is_empty() || total.is_nan() || total <= 0.0 {
        return f64::NAN;
    }
    let mut below = 0.0;
    let mut prev: Option<(f64, f64)> = None;
    for &(d, w) in sorted {
        let mid = (below + w / 2.0) / total;
        if mid >= p {
            return match prev {
                Some((pd, pm)) if mid > pm => pd + (d - pd) * (p - pm) / (mid - pm),
                _ => d,
            };
        }
        prev = Some((d, mid));
        below += w;
    }
    sorted[sorted.len() - 1].0
}

impl Grading {
    /// The grading of `particles`.
    pub fn of(particles: &[ParticleRow]) -> Self {
        let mut d: Vec<(f64, f64)> = particles
            .iter()
            .map(|p| (p.diameter(), std::f64::consts::PI * p.a_m * p.b_m))
            .collect();
        d.sort_by(|x, y| x.0.total_cmp(&y.0));
        let (d10, d60) = (percentile(&d, 0.1), percentile(&d, 0.6));
        let mut k: Vec<f64> = particles.iter().map(|p| p.a_m / p.b_m).collect();
        k.sort_by(f64::total_cmp);
        let mut counts: Vec<AspectCount> = vec![];
        for &v in &k {
            match counts.last_mut() {
                // One value within round-off of the axes' product.
                Some(c) if (v - c.aspect_ratio).abs() <= 1e-9 * v => c.count += 1,
                _ => counts.push(AspectCount {
                    aspect_ratio: v,
                    count: 1,
                }),
            }
        }
        if counts.len() > MAX_DISTINCT_ASPECTS {
            counts.clear();
        }
        Self {
            d10_m: d10,
            d50_m: percentile(&d, 0.5),
            d60_m: d60,
            d90_m: percentile(&d, 0.9),
            uniformity_coefficient: d60 / d10,
            aspect_ratio_min: k.first().copied().unwrap_or(f64::NAN),
            aspect_ratio_mean: k.iter().sum::<f64>() / k.len() as f64,
            aspect_ratio_max: k.last().copied().unwrap_or(f64::NAN),
            aspect_ratio_counts: counts,
        }
    }
}

impl SolidFraction {
    /// The solid fraction of `particles` filling the bottom `[x_lo, x_hi]`
    /// from the base `base` to the height `height` above it, with particles
    /// of mean diameter `mean_diameter` (the window's margin).
    pub fn of(particles: &[ParticleRow], x_lo: f64, x_hi: f64, base: f64, height: f64, mean_diameter: f64) -> Self {
        let area = |p: &ParticleRow| std::f64::consts::PI * p.a_m * p.b_m;
        let whole = particles.iter().map(area).sum::<f64>() / ((x_hi - x_lo) * height);
        let m = WINDOW_MARGIN_D * mean_diameter;
        let w = [x_lo + m, x_hi - m, base + m, base + height - m];
        let min_side = MIN_WINDOW_D * mean_diameter;
        let (window, window_m, n) = if w[1] - w[0] >= min_side && w[3] - w[2] >= min_side {
            let inside: Vec<&ParticleRow> = particles
                .iter()
                .filter(|p| (w[0]..w[1]).contains(&p.position.x) && (w[2]..w[3]).contains(&p.position.y))
                .collect();
            let a: f64 = inside.iter().map(|p| area(p)).sum();
            (a / ((w[1] - w[0]) * (w[3] - w[2])), w, inside.len())
        } else {
            (f64::NAN, [f64::NAN; 4], 0)
        };
        Self {
            whole_fill: whole,
            porosity_whole_fill: 1.0 - whole,
            window,
            porosity_window: 1.0 - window,
            window_m,
            window_particles: n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Percentiles of equal weights: linear between the midpoints of the
    /// shares, so of diameters 1, 2, 3, 4 the median is 2.5 and d10 the
    /// first (its midpoint is at 12.5%).
    #[test]
    fn percentiles_interpolate_between_midpoints() {
        let s: Vec<(f64, f64)> = (1..=4).map(|d| (d as f64, 1.0)).collect();
        assert_eq!(percentile(&s, 0.5), 2.5);
        assert_eq!(percentile(&s, 0.1), 1.0);
        assert_eq!(percentile(&s, 0.9), 4.0);
        // 60%: between the midpoints 37.5% (2) and 62.5% (3).
        assert!((percentile(&s, 0.6) - 2.9).abs() < 1e-12);
    }

    /// A square lattice of unit discs (diameter 2) touching in a box:
    /// the window reading is pi / 4 where the window spans many diameters,
    /// and NaN where it would be narrower than MIN_WINDOW_D diameters (the
    /// 0.6 m box of 0.14 m discs whose 0.04 m window read 1.99).
    #[test]
    fn a_window_narrower_than_a_few_diameters_is_not_read() {
        let lattice = |cols: usize, rows: usize| -> Vec<ParticleRow> {
            (0..cols * rows)
                .map(|k| ParticleRow {
                    index: k as u32,
                    position: glam::DVec2::new(1.0 + 2.0 * (k % cols) as f64, 1.0 + 2.0 * (k / cols) as f64),
                    a_m: 1.0,
                    b_m: 1.0,
                    ..ParticleRow::default()
                })
                .collect()
        };
        // 20 x 20 discs: the window is 12 diameters a side, its edges on
        // the lattice's cell boundaries, so exactly pi / 4.
        let big = SolidFraction::of(&lattice(20, 20), 0.0, 40.0, 0.0, 40.0, 2.0);
        assert!((big.window - std::f64::consts::FRAC_PI_4).abs() < 1e-12, "{big:?}");
        assert!((big.whole_fill - std::f64::consts::FRAC_PI_4).abs() < 1e-12, "{big:?}");
        // 6 x 20: 6 diameters wide less 2 x 2 of margin leaves 2 < 3.
        let narrow = SolidFraction::of(&lattice(6, 20), 0.0, 12.0, 0.0, 40.0, 2.0);
        assert!(narrow.window.is_nan() && narrow.window_particles == 0, "{narrow:?}");
        assert!((narrow.whole_fill - std::f64::consts::FRAC_PI_4).abs() < 1e-12);
    }
}
