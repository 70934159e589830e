//! A uniform pressure on an open side of the frame (the back storage sand
//! pressure of the paper's Example 3, section 3 (3), Fig. 8 (b)): applied
//! directly to the particles exposed on that side.
//!
//! **Definition.** The loaded range, from `bottom_m` up to `top_m`, is
//! fixed for the life of the load: the storage sand has a height `H_s =
//! top_m - bottom_m` that does not follow the fill (the scenario's default
//! is the fill's top when the load switches on, [`fill_top`]; a fill that
//! later heaps up at the front does not raise it). The range is cut into
//! bands of `band_height_m` from `bottom_m` up; the last band ends at
//! `top_m` (or at the fill's top, if that is lower: the bands above carry
//! nothing). In each band, of the particles whose vertical extent overlaps the
//! band, the *exposed* one is the outermost on the side (for the left side
//! the one whose boundary within the band reaches furthest to -x; of two
//! as far out, the one whose centre is lower, then further left). It gets
//! a horizontal force, towards the inside of the frame, of `p h t`: `p`
//! the pressure at this time, `h` the band's *exposed height* (the band's height, clipped at the top of the loaded
//! range and at the highest top of the particles overlapping it) and `t`
//! the thickness. The force acts at the particle's extreme point in the
//! band: the outermost point of its boundary between the band's lower and
//! upper edge (the support point towards the side if it lies in the band,
//! else the boundary point at the band edge nearer to it), so it also
//! gives a moment `(x - c) x F` about the particle's centre. A band that
//! no particle overlaps carries nothing.
//!
//! The total is `p` times the exposed height (the sum of the bands') times
//! `t`, recorded each step in the load's [`LoadRecord`]: the horizontal
//! component of a uniform pressure on the exposed boundary, which does not
//! depend on the boundary's shape. While every band has a particle and
//! some particle reaches `top_m`, the exposed height is `H_s` and the
//! total `p H_s t`, whatever the fill does elsewhere.

use bevy_ecs::prelude::*;
use glam::DVec2;
use sabo_geom::Ellipse;
use serde::{Deserialize, Serialize};

use super::{LoadRecord, Ramp};
use crate::snapshot::BodySnapshot;
use crate::{Force, LoadsUnsettled, ParticleIndex, SimTime, Thickness};

/// An open side of the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Side {
    /// The side towards -x; a load there pushes towards +x.
    Left,
    /// The side towards +x; a load there pushes towards -x.
    Right,
}

impl Side {
    /// `-1` for the left side, `+1` for the right: the outward x direction.
    pub fn outward(self) -> f64 {
        match self {
            Side::Left => -1.0,
            Side::Right => 1.0,
        }
    }
}

/// A uniform pressure on an open side: a component of a load entity (see
/// the module documentation for which particles it loads and where).
#[derive(Component, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct BackPressure {
    /// The side loaded.
    pub side: Side,
    /// The pressure `p` (Pa) against time.
    pub pressure_pa: Ramp,
    /// Height of the bands (m, > 0).
    pub band_height_m: f64,
    /// Lower end of the loaded range (m): the frame's bottom.
    pub bottom_m: f64,
    /// Upper end of the loaded range (m), fixed: `bottom_m` plus the
    /// storage sand's height `H_s` (by default the fill's top when the
    /// load switches on, [`fill_top`]).
    pub top_m: f64,
}

impl BackPressure {
    /// The kind's name ([`super::LoadKind`], the checkpoint section).
    pub const KIND: &'static str = "back_pressure";

    /// The storage sand's height `H_s = top_m - bottom_m` (m): the loaded
    /// range's height.
    pub fn loaded_height_m(&self) -> f64 {
        self.top_m - self.bottom_m
    }
}

/// The fill's top: the highest particle top among `ellipses` (m; `-inf`
/// without particles), the top of the loaded range that a scenario's back
/// pressure takes by default when it switches on.
pub fn fill_top(ellipses: &[Ellipse]) -> f64 {
    ellipses
        .iter()
        .map(|e| e.center.y + half_extents(e).1)
        .fold(f64::NEG_INFINITY, f64::max)
}

/// One band's exposed particle and its load.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BandExposure {
    /// The band, counted from `bottom_m` up.
    pub band: u32,
    /// The exposed particle's index.
    pub particle: u32,
    /// Where the force acts (m).
    pub point: DVec2,
    /// The band's exposed height (m).
    pub height_m: f64,
}

/// Half-widths `(h_x, h_y)` of an ellipse's axis-aligned bounding box:
/// `h_x = sqrt(a^2 c^2 + b^2 s^2)`, `h_y = sqrt(a^2 s^2 + b^2 c^2)` with
/// `(c, s)` its major axis.
fn half_extents(e: &Ellipse) -> (f64, f64) {
    let (a2, b2) = (e.a * e.a, e.b * e.b);
    let (c, s) = (e.axis.x, e.axis.y);
    ((a2 * c * c + b2 * s * s).sqrt(), (a2 * s * s + b2 * c * c).sqrt())
}

/// The outermost point, towards `outward` (`-1` left, `+1` right), of the
/// part of `e`'s boundary with `y` in `[lo, hi]` (which must overlap the
/// ellipse's vertical extent).
pub(crate) fn extreme_point_in_band(e: &Ellipse, outward: f64, lo: f64, hi: f64) -> DVec2 {
    let (hx, hy) = half_extents(e);
    let (a2, b2) = (e.a * e.a, e.b * e.b);
    let (c, s) = (e.axis.x, e.axis.y);
    // The support point towards (outward, 0): offset (o h_x, o (a^2 - b^2) c s / h_x).
    let support = e.center + outward * DVec2::new(hx, (a2 - b2) * c * s / hx);
    let y = support.y.clamp(lo.max(e.center.y - hy), hi.min(e.center.y + hy));
    if y == support.y {
        return support;
    }
    // The boundary at height y: in local coordinates xi = X c + Y s,
    // eta = -X s + Y c, xi^2/a^2 + eta^2/b^2 = 1 is A X^2 + B X + C = 0.
    let dy = y - e.center.y;
    let qa = c * c / a2 + s * s / b2;
    let qb = 2.0 * dy * c * s * (1.0 / a2 - 1.0 / b2);
    let qc = dy * dy * (s * s / a2 + c * c / b2) - 1.0;
    let disc = (qb * qb - 4.0 * qa * qc).max(0.0);
    DVec2::new(e.center.x + (-qb + outward * disc.sqrt()) / (2.0 * qa), y)
}

/// The best candidate of one band so far.
#[derive(Clone, Copy, Debug, Default)]
struct Band {
    /// `outward * x` of the best point, `-inf` when empty.
    reach: f64,
    particle: u32,
    /// The best particle's centre (which breaks ties).
    centre: DVec2,
    point: DVec2,
    /// Highest top of the particles overlapping the band.
    top: f64,
}

/// Scratch buffers of the exposure search, kept between steps so that no
/// step allocates once warm.
#[derive(Clone, Debug, Default)]
pub struct ExposureScratch {
    bands: Vec<Band>,
    /// Bands that carry a load, in band order.
    pub exposed: Vec<BandExposure>,
}

/// Finds the exposed particle of every band of `load` among `ellipses`
/// (by particle index) into `scratch.exposed`, in band order.
pub fn expose(load: &BackPressure, ellipses: &[Ellipse], scratch: &mut ExposureScratch) {
    scratch.exposed.clear();
    let h = load.band_height_m;
    if h.is_nan() || h <= 0.0 || ellipses.is_empty() {
        return;
    }
    // Bands above the fill's top would carry nothing: leave them out.
    let top = load.top_m.min(fill_top(ellipses));
    if top.is_nan() || top <= load.bottom_m {
        return;
    }
    let count = ((top - load.bottom_m) / h).ceil() as usize;
    scratch.bands.clear();
    scratch.bands.resize(
        count,
        Band {
            reach: f64::NEG_INFINITY,
            top: f64::NEG_INFINITY,
            ..Band::default()
        },
    );
    let o = load.side.outward();
    for (i, e) in ellipses.iter().enumerate() {
        let (_, hy) = half_extents(e);
        let (lo, hi) = (e.center.y - hy, e.center.y + hy);
        if hi <= load.bottom_m || lo >= top {
            continue;
        }
        let first = (((lo - load.bottom_m) / h).floor().max(0.0)) as usize;
        let last = ((((hi - load.bottom_m) / h).floor()) as usize).min(count - 1);
        for k in first..=last {
            let band_lo = load.bottom_m + k as f64 * h;
            let band_hi = (band_lo + h).min(top);
            if hi <= band_lo || lo >= band_hi {
                continue;
            }
            let p = extreme_point_in_band(e, o, band_lo, band_hi);
            let b = &mut scratch.bands[k];
            b.top = b.top.max(hi);
            // Further out wins; of two as far out, the one whose centre
            // is lower, then further left (an order of the bodies, not of
            // their indices, which a reordering changes).
            let r = o * p.x;
            let c = e.center;
            if r > b.reach || (r == b.reach && (c.y, c.x) < (b.centre.y, b.centre.x)) {
                b.reach = r;
                b.particle = i as u32;
                b.centre = c;
                b.point = p;
            }
        }
    }
    for (k, b) in scratch.bands.iter().enumerate() {
        if b.reach == f64::NEG_INFINITY {
            continue;
        }
        let band_lo = load.bottom_m + k as f64 * h;
        let band_hi = (band_lo + h).min(top).min(b.top);
        scratch.exposed.push(BandExposure {
            band: k as u32,
            particle: b.particle,
            point: b.point,
            height_m: band_hi - band_lo,
        });
    }
}

/// The scratch of [`apply_back_pressure`]: the exposure and a per-particle
/// sum of the load (force, moment, touched), kept between steps.
#[derive(Default)]
pub struct BackPressureScratch {
    pub(crate) exposure: ExposureScratch,
    per_particle: Vec<Option<(DVec2, f64)>>,
    touched: Vec<u32>,
}

/// The back-pressure system ([`crate::BoundaryLoads`]): applies every
/// [`BackPressure`] to its exposed particles and records the totals in its
/// [`LoadRecord`]; while a pressure still ramps the run is not at rest
/// ([`LoadsUnsettled`]). The bodies' poses are those of this step's
/// snapshot (nothing moves before the integration). Loads are applied in
/// band order, so the sums do not depend on the thread count.
pub fn apply_back_pressure(
    time: Res<SimTime>,
    thickness: Res<Thickness>,
    mut unsettled: ResMut<LoadsUnsettled>,
    bodies: Res<BodySnapshot>,
    mut loads: Query<(&BackPressure, &mut LoadRecord)>,
    mut particles: Query<(&ParticleIndex, &mut Force)>,
    mut scratch: Local<BackPressureScratch>,
) {
    if loads.is_empty() {
        return;
    }
    let scratch = &mut *scratch;
    for (load, mut record) in &mut loads {
        let p = load.pressure_pa.value(time.time);
        if !load.pressure_pa.done(time.time) {
            unsettled.bypass_change_detection().0 = true;
        }
        expose(load, &bodies.ellipse, &mut scratch.exposure);
        let push = -load.side.outward();
        let total = scratch.apply(&bodies.ellipse, &mut particles, p, |b| {
            (b.point, DVec2::new(push * p * b.height_m * thickness.0, 0.0))
        });
        *record.bypass_change_detection() = total;
    }
}

/// The back pressure's plugin: [`apply_back_pressure`] in its slot
/// ([`crate::CoreLoad::BackPressure`]) and its entities in checkpoints.
#[derive(Clone, Copy, Debug, Default)]
pub struct BackPressurePlugin;

impl crate::SaboPlugin for BackPressurePlugin {
    fn build(&self, sim: &mut crate::Simulation) {
        sim.add_systems(apply_back_pressure.in_set(crate::CoreLoad::BackPressure));
        sim.add_load_checkpoint::<BackPressure>(BackPressure::KIND);
    }
}

impl BackPressureScratch {
    /// Adds the load of every exposed band of `self.exposure` to its
    /// particle's [`Force`] (`band` gives the point of action and the force,
    /// in world coordinates) and returns the totals, with `pressure_pa`
    /// `p`. Sums run in band order, so they do not depend on the thread
    /// count; a particle exposed in several bands gets one sum.
    pub(crate) fn apply(
        &mut self,
        ellipses: &[Ellipse],
        particles: &mut Query<(&ParticleIndex, &mut Force)>,
        p: f64,
        band: impl Fn(&BandExposure) -> (DVec2, DVec2),
    ) -> LoadRecord {
        self.per_particle.resize(ellipses.len(), None);
        let mut total = LoadRecord {
            pressure_pa: p,
            ..LoadRecord::default()
        };
        for b in &self.exposure.exposed {
            let (point, f) = band(b);
            let r = point - ellipses[b.particle as usize].center;
            let slot = &mut self.per_particle[b.particle as usize];
            if slot.is_none() {
                self.touched.push(b.particle);
                total.particles += 1;
            }
            let (sf, sm) = slot.get_or_insert((DVec2::ZERO, 0.0));
            *sf += f;
            *sm += r.perp_dot(f);
            total.force_n += f;
            total.exposed_height_m += b.height_m;
            total.bands += 1;
        }
        // Apply this load's forces before the next load's search.
        if !self.touched.is_empty() {
            for (i, mut force) in particles.iter_mut() {
                if let Some((f, m)) = self.per_particle[i.0 as usize].take() {
                    let force = force.bypass_change_detection();
                    force.force += f;
                    force.moment += m;
                }
            }
            self.touched.clear();
        }
        total
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn load(side: Side) -> BackPressure {
        BackPressure {
            side,
            pressure_pa: Ramp::constant(1.0),
            band_height_m: 0.05,
            bottom_m: 0.0,
            top_m: 1.0,
        }
    }

    #[test]
    fn extreme_point_of_a_disc_is_on_its_boundary() {
        let e = Ellipse::circle(DVec2::new(1.0, 1.0), 0.1);
        // Band through the centre: the leftmost point itself.
        let p = extreme_point_in_band(&e, -1.0, 0.95, 1.05);
        assert!((p - DVec2::new(0.9, 1.0)).length() < 1e-15);
        // Band above the centre: the boundary at the band's lower edge.
        let p = extreme_point_in_band(&e, -1.0, 1.06, 1.2);
        let expect = DVec2::new(1.0 - (0.01f64 - 0.06 * 0.06).sqrt(), 1.06);
        assert!((p - expect).length() < 1e-14, "{p} vs {expect}");
        // Right side, band below the centre.
        let p = extreme_point_in_band(&e, 1.0, 0.8, 0.95);
        let expect = DVec2::new(1.0 + (0.01f64 - 0.05 * 0.05).sqrt(), 0.95);
        assert!((p - expect).length() < 1e-14, "{p} vs {expect}");
    }

    #[test]
    fn extreme_point_of_a_tilted_ellipse_is_its_support_point() {
        let e = Ellipse::new(DVec2::ZERO, 0.2, 0.1, 0.7);
        let p = extreme_point_in_band(&e, -1.0, -1.0, 1.0);
        let s = e.support_point(DVec2::new(-1.0, 0.0));
        assert!((p - s).length() < 1e-14, "{p} vs {s}");
        // On the boundary when clamped to a band edge.
        let q = extreme_point_in_band(&e, -1.0, 0.05, 1.0);
        assert!(e.implicit(q).abs() < 1e-12 && q.y == 0.05);
    }

    #[test]
    fn outermost_particle_of_each_band_is_exposed() {
        // Two discs side by side in the same band: the left one is exposed
        // from the left, the right one from the right.
        let ellipses = [
            Ellipse::circle(DVec2::new(0.5, 0.025), 0.025),
            Ellipse::circle(DVec2::new(0.2, 0.025), 0.025),
        ];
        let mut s = ExposureScratch::default();
        expose(&load(Side::Left), &ellipses, &mut s);
        assert_eq!(s.exposed.len(), 1);
        assert_eq!(s.exposed[0].particle, 1);
        assert!((s.exposed[0].height_m - 0.05).abs() < 1e-15);
        expose(&load(Side::Right), &ellipses, &mut s);
        assert_eq!(s.exposed[0].particle, 0);
    }

    #[test]
    fn a_tie_goes_to_the_lower_centre_whatever_the_order() {
        // Two discs stacked at the same x, touching at y = 0.5, in the band
        // 0.375-0.625: each reaches into it by 0.125 from its centre's
        // height (exact in binary), so both extreme points are equally far
        // out. The lower disc is exposed, listed first or second (the
        // indices a reordering gives must not pick the particle).
        let (low, high) = (
            Ellipse::circle(DVec2::new(0.5, 0.25), 0.25),
            Ellipse::circle(DVec2::new(0.5, 0.75), 0.25),
        );
        let (pl, ph) = (
            extreme_point_in_band(&low, -1.0, 0.375, 0.625),
            extreme_point_in_band(&high, -1.0, 0.375, 0.625),
        );
        assert_eq!(pl.x, ph.x, "not a tie: {pl} {ph}");
        let band = BackPressure {
            band_height_m: 0.25,
            bottom_m: 0.375,
            top_m: 0.625,
            ..load(Side::Left)
        };
        let mut s = ExposureScratch::default();
        for (ellipses, lower) in [([low, high], 0), ([high, low], 1)] {
            expose(&band, &ellipses, &mut s);
            assert_eq!(s.exposed.len(), 1);
            assert_eq!(s.exposed[0].particle, lower, "{ellipses:?}");
        }
    }
}
