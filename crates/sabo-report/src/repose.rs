//! The angle of repose of a heap at rest, the usual measure of the
//! friction angle of a loose cohesionless material (Nedderman, *Statics
//! and Kinematics of Granular Materials*, 1992, ch. 1): the friction angle
//! of the assembly, which Jaky's `K0 = 1 - sin(phi)` and the other
//! reference coefficients ([`crate::reference`]) need (the friction of one
//! contact, `atan(mu)`, is not the friction of the assembly: discs and
//! ellipses without rolling resistance roll).
//!
//! The heap's free surface (the highest point of the particles in each
//! column of a width, [`surface`]) is fitted by a straight line from the
//! heap's top down to the toe, between [`BAND`] of its height
//! ([`fit_slope`]). Used by `sabo repose` (the runner) and by the
//! verification's angle-of-repose case, one implementation for both.

use crate::record::ParticleRow;

/// The part of the heap's height fitted, as fractions of it: the rounded
/// crest and the toe (where the runout's single layer starts) are left out.
pub const BAND: (f64, f64) = (0.2, 0.8);

/// The fitted slope of the heap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slope {
    /// The angle of repose (rad).
    pub angle_rad: f64,
    /// Its standard error from the line fit (rad).
    pub se_rad: f64,
    /// Surface columns in the fit.
    pub points: usize,
    /// The heap's height (m).
    pub height_m: f64,
    /// The mean of the fitted surface points `(x, y)` (m): the line
    /// passes through it.
    pub centre_m: (f64, f64),
    /// The x range of the fitted points (m).
    pub x_range_m: (f64, f64),
}

/// The free surface: for each column `[k bin, (k + 1) bin)` that holds a
/// particle centre, its centre and the highest particle top in it, by `x`.
pub fn surface(particles: &[ParticleRow], bin: f64) -> Vec<(f64, f64)> {
    let mut cols: std::collections::BTreeMap<i64, f64> = std::collections::BTreeMap::new();
    for p in particles {
        let k = (p.position.x / bin).floor() as i64;
        let h = p.position.y + p.half_height();
        cols.entry(k).and_modify(|m| *m = m.max(h)).or_insert(h);
    }
    cols.into_iter().map(|(k, h)| ((k as f64 + 0.5) * bin, h)).collect()
}

/// The slope that descends to the right of the surface's highest column:
/// the contiguous columns from there on, until the surface first falls
/// below `band.0` of the peak height, those between `band.0` and `band.1`
/// fitted by least squares. `None` with fewer than three columns.
pub fn fit_slope(surface: &[(f64, f64)], band: (f64, f64)) -> Option<Slope> {
    let peak = (0..surface.len()).max_by(|&a, &b| surface[a].1.total_cmp(&surface[b].1))?;
    let height = surface[peak].1;
    let pts: Vec<(f64, f64)> = surface[peak..]
        .iter()
        .take_while(|p| p.1 >= band.0 * height)
        .filter(|p| p.1 <= band.1 * height)
        .copied()
        .collect();
    let n = pts.len();
    if n < 3 {
        return None;
    }
    let (mx, my) = pts
        .iter()
        .fold((0.0, 0.0), |s, p| (s.0 + p.0 / n as f64, s.1 + p.1 / n as f64));
    let sxx: f64 = pts.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let sxy: f64 = pts.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let b = sxy / sxx;
    let sse: f64 = pts.iter().map(|p| (p.1 - my - b * (p.0 - mx)).powi(2)).sum();
    let se_b = (sse / (n as f64 - 2.0).max(1.0) / sxx).sqrt();
    Some(Slope {
        angle_rad: (-b).atan(),
        se_rad: se_b / (1.0 + b * b),
        points: n,
        height_m: height,
        centre_m: (mx, my),
        x_range_m: (pts[0].0, pts[n - 1].0),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fit recovers the angle of an exact ramp of points, ignoring the
    /// plateau before it and the runout after it.
    #[test]
    fn fit_recovers_a_ramp() {
        let angle = 0.3_f64;
        let mut s: Vec<(f64, f64)> = (0..5).map(|k| (0.04 * k as f64, 1.0)).collect();
        s.extend((1..60).map(|k| (0.2 + 0.04 * k as f64, 1.0 - 0.04 * k as f64 * angle.tan())));
        s.retain(|p| p.1 > 0.05);
        s.extend((0..20).map(|k| (3.0 + 0.04 * k as f64, 0.04)));
        let f = fit_slope(&s, BAND).unwrap();
        assert!((f.angle_rad - angle).abs() < 1e-9 && f.se_rad < 1e-9, "{f:?}");
        assert_eq!(f.height_m, 1.0);
    }

    /// The surface takes the highest top in each column, rotated ellipses
    /// included.
    #[test]
    fn surface_takes_the_highest_top() {
        let row = |x: f64, y: f64, angle: f64| ParticleRow {
            index: 0,
            position: sabo_core::DVec2::new(x, y),
            angle_rad: angle,
            a_m: 0.2,
            b_m: 0.1,
            velocity: sabo_core::DVec2::ZERO,
            angular_velocity: 0.0,
            force: sabo_core::DVec2::ZERO,
            moment: 0.0,
            mass_kg: 1.0,
        };
        let s = surface(
            &[row(0.01, 0.0, 0.0), row(0.02, 0.05, std::f64::consts::FRAC_PI_2)],
            0.04,
        );
        assert_eq!(s.len(), 1);
        assert!((s[0].1 - 0.25).abs() < 1e-12, "{s:?}");
    }
}
