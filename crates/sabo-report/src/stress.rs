//! The measured stress profile: the average stress tensor over horizontal
//! slices of the fill from the contact forces (Love-Weber formula).
//!
//! For a particle `p` in equilibrium, the integral of the stress over its
//! area is `S_p = sum_c (x_c - x_p) (x) f_c`, over its contacts `c` (points
//! `x_c`, forces `f_c` on `p`); gravity adds nothing about the centroid.
//! Taking the stress within a particle as uniform, `S_p / A_p`, the part of
//! `S_p` that lies in a slice is `S_p` times the share of the particle's
//! area `A_p = pi a b` inside the slice. The mean stress of a slice
//! `[y0 + k D, y0 + (k + 1) D)` across the frame's bottom width `B` is the
//! sum of these parts over the particles that overlap it, divided by the
//! slice's volume `B D t`:
//!
//! ```text
//! sigma_ij = -1 / (B D t) sum_p (A_{p in slice} / A_p) sum_c (x_c - x_p)_j f_c,i
//! ```
//!
//! with compression positive (hence the minus sign). `sigma_v = sigma_yy`
//! and `sigma_h = sigma_xx`; the tensor is symmetrised. Particle-particle
//! contacts act on both particles (`+F` on i, `-F` on j); wall contacts act
//! on their particle with the opposite of the force on the wall.
//!
//! **The area of an ellipse between two heights.** An ellipse of semi-axes
//! `a`, `b` whose `a` axis makes the angle `phi` with `+x` reaches
//! `h = sqrt(a^2 sin^2 phi + b^2 cos^2 phi)` above and below its centre.
//! At the height `y` above the centre its horizontal chord is
//!
//! ```text
//! w(y) = (2 a b / h^2) sqrt(h^2 - y^2),    |y| <= h
//! ```
//!
//! (solve the ellipse's quadratic form `A x^2 + 2 B x y + C y^2 = 1` for
//! `x`: the two roots are `2 sqrt(A - (A C - B^2) y^2) / A` apart, with
//! `A C - B^2 = 1 / (a b)^2` and `A = h^2 / (a b)^2`): the chord of an
//! upright ellipse of semi-axes `h` (vertical) and `a b / h`, whatever
//! `phi`. Its integral from the bottom `-h` to `y = u h` is the area below
//! `y`, so the share of the area below is
//!
//! ```text
//! F(u) = (u sqrt(1 - u^2) + asin u + pi / 2) / pi,    u = y / h in [-1, 1]
//! ```
//!
//! (0 at the bottom, 1/2 at the centre, 1 at the top), and the share in a
//! slice is `F(u_top) - F(u_bottom)`. The lowest slice reaches down and the
//! highest up without end, so that the parts of a particle below the base
//! (a small overlap with the floor) or above the last slice still count and
//! the shares of every particle sum to one. A slice that no particle
//! overlaps has no stress to average: its stress is NaN (an empty cell,
//! `null`), not zero, and [`sigma_v_at`] passes over it.
//!
//! The stress of a slice is that of its solid and void together: where a
//! slice holds little of the particles (the tips of upright ellipses, the
//! gap between rows) its mean stress is low. The solid fraction is given
//! with each slice to read it by.

use glam::DVec2;

use crate::record::RunRecord;

/// One horizontal slice of the fill.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StressSlice {
    /// Lower end, height above the base (m).
    pub from_m: f64,
    /// Upper end (m).
    pub to_m: f64,
    /// Particles whose centres lie in the slice.
    pub particles: usize,
    /// The particles' area within the slice over the slice's area `B D`
    /// (0: no particle overlaps it, and its stresses are NaN).
    pub solid_fraction: f64,
    /// Vertical stress `sigma_yy`, compression positive (Pa).
    pub sigma_v_pa: f64,
    /// Horizontal stress `sigma_xx`, compression positive (Pa).
    pub sigma_h_pa: f64,
    /// Shear stress `sigma_xy` (Pa), with the same sign convention.
    pub sigma_xy_pa: f64,
}

impl StressSlice {
    /// The slice's centre height (m).
    pub fn centre_m(&self) -> f64 {
        0.5 * (self.from_m + self.to_m)
    }

    /// `sigma_h / sigma_v` of the slice (NaN when `sigma_v` is not
    /// positive).
    pub fn k_bulk(&self) -> f64 {
        if self.sigma_v_pa > 0.0 {
            self.sigma_h_pa / self.sigma_v_pa
        } else {
            f64::NAN
        }
    }
}

/// Shares of a particle's area below which its part in a slice is left
/// out: the round-off of a particle that ends on a slice boundary (a
/// part of at most 1e-12 of its stress, lost).
pub(crate) const MIN_SHARE: f64 = 1e-12;

/// The share of the area of an ellipse below the height `u h` above its
/// centre, `h` its half height: `F(u)` of the module's documentation
/// (`u` clamped to `[-1, 1]`).
pub(crate) fn area_share_below(u: f64) -> f64 {
    let u = u.clamp(-1.0, 1.0);
    ((u * (1.0 - u * u).sqrt() + u.asin()) / std::f64::consts::PI + 0.5).clamp(0.0, 1.0)
}

/// The stress profile over slices of height `bin` from the base `base` up
/// to the fill height `height`, across `width`: each particle's `sum l (x)
/// f` shared among the slices by its area in each.
pub fn profile(record: &RunRecord, base: f64, height: f64, bin: f64, width: f64) -> Vec<StressSlice> {
    let t = record.facts.thickness_m;
    let n = ((height / bin).ceil() as usize).max(1);
    let particles = &record.state.particles;
    // Per particle: sum of l (x) f, as [xx, xy, yx, yy] with l the lever, f
    // the force on the particle.
    let mut moment = vec![[0.0f64; 4]; particles.len()];
    let mut add = |p: u32, point: DVec2, f: DVec2| {
        if let Some(part) = particles.get(p as usize) {
            let l = point - part.position;
            let m = &mut moment[p as usize];
            m[0] += f.x * l.x;
            m[1] += f.x * l.y;
            m[2] += f.y * l.x;
            m[3] += f.y * l.y;
        }
    };
    for c in &record.state.contacts {
        add(c.i, c.point, c.force_on_i);
        add(c.j, c.point, -c.force_on_i);
    }
    for c in &record.state.wall_contacts {
        add(c.particle, c.point, -c.force_on_wall);
    }
    // Per slice: the shared moments, the centres, the solid area.
    let mut sums = vec![([0.0f64; 4], 0usize, 0.0f64); n];
    let slice_of = |y: f64| (((y - base) / bin).floor().max(0.0) as usize).min(n - 1);
    for (p, m) in particles.iter().zip(&moment) {
        sums[slice_of(p.position.y)].1 += 1;
        let h = p.half_height();
        let area = std::f64::consts::PI * p.a_m * p.b_m;
        if !(h > 0.0 && area > 0.0) {
            continue;
        }
        let y = p.position.y;
        let (lo, hi) = (slice_of(y - h), slice_of(y + h));
        for (k, s) in sums.iter_mut().enumerate().take(hi + 1).skip(lo) {
            let below = if k == 0 {
                0.0
            } else {
                area_share_below((base + k as f64 * bin - y) / h)
            };
            let above = if k + 1 == n {
                1.0
            } else {
                area_share_below((base + (k + 1) as f64 * bin - y) / h)
            };
            let share = above - below;
            if share < MIN_SHARE {
                continue;
            }
            for (a, b) in s.0.iter_mut().zip(m) {
                *a += share * b;
            }
            s.2 += share * area;
        }
    }
    let volume = width * bin * t;
    sums.iter()
        .enumerate()
        .map(|(k, (m, count, solid))| {
            let (sigma_h, sigma_xy, sigma_v) = if *solid > 0.0 {
                (-m[0] / volume, -0.5 * (m[1] + m[2]) / volume, -m[3] / volume)
            } else {
                (f64::NAN, f64::NAN, f64::NAN)
            };
            StressSlice {
                from_m: k as f64 * bin,
                to_m: (k + 1) as f64 * bin,
                particles: *count,
                solid_fraction: solid / (width * bin),
                sigma_h_pa: sigma_h,
                sigma_xy_pa: sigma_xy,
                sigma_v_pa: sigma_v,
            }
        })
        .collect()
}

/// The vertical stress of the lowest slice that particles overlap (NaN
/// if none does).
pub(crate) fn lowest_sigma_v(slices: &[StressSlice]) -> f64 {
    slices
        .iter()
        .map(|s| s.sigma_v_pa)
        .find(|v| v.is_finite())
        .unwrap_or(f64::NAN)
}

/// The vertical stress at `height` (m above the base): linear between the
/// centres of the slices with a finite stress, the end ones' values beyond
/// them; slices without particles (NaN) are passed over. NaN with no
/// finite slice.
pub fn sigma_v_at(slices: &[StressSlice], height: f64) -> f64 {
    let finite: Vec<(f64, f64)> = slices
        .iter()
        .filter(|s| s.sigma_v_pa.is_finite())
        .map(|s| (s.centre_m(), s.sigma_v_pa))
        .collect();
    let (Some(&first), Some(&last)) = (finite.first(), finite.last()) else {
        return f64::NAN;
    };
    if height <= first.0 {
        return first.1;
    }
    if height >= last.0 {
        return last.1;
    }
    for w in finite.windows(2) {
        let (a, b) = (w[0], w[1]);
        if height <= b.0 {
            let u = (height - a.0) / (b.0 - a.0);
            return a.1 + u * (b.1 - a.1);
        }
    }
    last.1
}
