//! The measured stress profile: the average stress tensor over horizontal
//! slices of the fill from the contact forces (Love-Weber formula).
//!
//! For a particle `p` in equilibrium, the integral of the stress over its
//! area is `sum_c (x_c - x_p) (x) f_c`, over its contacts `c` (points
//! `x_c`, forces `f_c` on `p`); gravity adds nothing about the centroid.
//! The mean stress of a slice `[y0 + k D, y0 + (k + 1) D)` across the
//! frame's bottom width `B` is the sum over the particles whose centres lie
//! in it, divided by the slice's volume `B D t`:
//!
//! ```text
//! sigma_ij = -1 / (B D t) sum_{p in slice} sum_c (x_c - x_p)_j f_c,i
//! ```
//!
//! with compression positive (hence the minus sign). `sigma_v = sigma_yy`
//! and `sigma_h = sigma_xx`; the tensor is symmetrised. Particle-particle
//! contacts act on both particles (`+F` on i, `-F` on j); wall contacts act
//! on their particle with the opposite of the force on the wall.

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

/// The stress profile over slices of height `bin` from the base `base` up
/// to the fill height `height`, across `width`.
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
    let mut sums = vec![([0.0f64; 4], 0usize); n];
    for (p, m) in particles.iter().zip(&moment) {
        let k = (((p.position.y - base) / bin).floor().max(0.0) as usize).min(n - 1);
        let s = &mut sums[k];
        for (a, b) in s.0.iter_mut().zip(m) {
            *a += b;
        }
        s.1 += 1;
    }
    let volume = width * bin * t;
    sums.iter()
        .enumerate()
        .map(|(k, (m, count))| StressSlice {
            from_m: k as f64 * bin,
            to_m: (k + 1) as f64 * bin,
            particles: *count,
            sigma_h_pa: -m[0] / volume,
            sigma_xy_pa: -0.5 * (m[1] + m[2]) / volume,
            sigma_v_pa: -m[3] / volume,
        })
        .collect()
}

/// The vertical stress at `height` (m above the base): linear between the
/// slices' centres, the end slices' values beyond them (NaN with no
/// slices).
pub fn sigma_v_at(slices: &[StressSlice], height: f64) -> f64 {
    let (Some(first), Some(last)) = (slices.first(), slices.last()) else {
        return f64::NAN;
    };
    if height <= first.centre_m() {
        return first.sigma_v_pa;
    }
    if height >= last.centre_m() {
        return last.sigma_v_pa;
    }
    for w in slices.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if height <= b.centre_m() {
            let u = (height - a.centre_m()) / (b.centre_m() - a.centre_m());
            return a.sigma_v_pa + u * (b.sigma_v_pa - a.sigma_v_pa);
        }
    }
    last.sigma_v_pa
}
