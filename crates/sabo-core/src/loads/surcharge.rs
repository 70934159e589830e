//! A uniform vertical pressure `q` on the fill's top (a surcharge: a
//! layer of soil, a stockpile or a traffic load standing on the fill),
//! applied directly to the particles exposed at the top.
//!
//! **Definition.** The back pressure's exposure rule
//! ([`super::back_pressure`]) turned by a quarter: the loaded range, from
//! `left_m` to `right_m` (by default the frame's inner width, the bottom
//! width `B`), is cut into columns of `band_width_m` from `left_m` on; the
//! last column ends at `right_m` (or at the fill's right end, if that is
//! nearer: columns beyond carry nothing). In each column, of the particles
//! whose horizontal extent overlaps it, the *exposed* one is the highest
//! (the one whose boundary within the column reaches furthest up; of two
//! as high, the one whose centre is further left, then lower). It gets
//! the downward force `q w t`: `w` the column's
//! *exposed width* (its width, clipped at `right_m` and at the furthest
//! right end of the particles overlapping it) and `t` the thickness. The
//! force acts at the particle's highest boundary point within the column,
//! so it also gives a moment about the particle's centre. A column that
//! no particle overlaps carries nothing.
//!
//! The total, recorded each step in the load's [`LoadRecord`], is `q`
//! times the exposed width (the sum of the columns') times `t`: `q B t`
//! while the fill spans the loaded range, the vertical component of a
//! uniform pressure on the exposed top whatever its shape. Reports take a
//! load that pushes the fill down as a surcharge on the fill top
//! (`q = -F_y / (B t)`) in the balance and in K's depth reading.
//!
//! The exposure search is the back pressure's, run on the particles
//! mirrored in the line `y = x` (a reflection keeps every ellipse an
//! ellipse): the top of the fill becomes its right side, columns become
//! bands, and the results are mirrored back.

use bevy_ecs::prelude::*;
use glam::DVec2;
use sabo_geom::Ellipse;
use serde::{Deserialize, Serialize};

use super::back_pressure::{BackPressure, BackPressureScratch, Side, expose};
use super::{LoadRecord, Ramp};
use crate::snapshot::BodySnapshot;
use crate::{Force, LoadsUnsettled, ParticleIndex, SimTime, Thickness};

/// A uniform pressure on the fill's top: a component of a load entity (see
/// the module documentation for which particles it loads and where).
#[derive(Component, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Surcharge {
    /// The pressure `q` (Pa) against time.
    pub pressure_pa: Ramp,
    /// Width of the columns (m, > 0).
    pub band_width_m: f64,
    /// Left end of the loaded range (m).
    pub left_m: f64,
    /// Right end of the loaded range (m).
    pub right_m: f64,
}

impl Surcharge {
    /// The kind's name ([`super::LoadKind`], the checkpoint section).
    pub const KIND: &'static str = "surcharge";

    /// The loaded range's width (m).
    pub fn loaded_width_m(&self) -> f64 {
        self.right_m - self.left_m
    }

    /// The same exposure as a back pressure on the right side of the
    /// mirrored world (columns from `left_m` are bands from `bottom_m`).
    fn mirrored(&self) -> BackPressure {
        BackPressure {
            side: Side::Right,
            pressure_pa: self.pressure_pa,
            band_height_m: self.band_width_m,
            bottom_m: self.left_m,
            top_m: self.right_m,
        }
    }
}

/// `p` mirrored in the line `y = x`.
fn mirror(p: DVec2) -> DVec2 {
    DVec2::new(p.y, p.x)
}

/// The scratch of [`apply_surcharge`]: the mirrored particles and the
/// back pressure's scratch, kept between steps (no allocation once warm).
#[derive(Default)]
pub struct SurchargeScratch {
    mirrored: Vec<Ellipse>,
    load: BackPressureScratch,
}

/// The surcharge system ([`crate::BoundaryLoads`], after the back
/// pressure): applies every [`Surcharge`] to its exposed particles and
/// records the totals in its [`LoadRecord`]; while a pressure still ramps
/// the run is not at rest ([`LoadsUnsettled`]). Columns are applied in
/// order from the left, so the sums do not depend on the thread count.
pub fn apply_surcharge(
    time: Res<SimTime>,
    thickness: Res<Thickness>,
    mut unsettled: ResMut<LoadsUnsettled>,
    bodies: Res<BodySnapshot>,
    mut loads: Query<(&Surcharge, &mut LoadRecord)>,
    mut particles: Query<(&ParticleIndex, &mut Force)>,
    mut scratch: Local<SurchargeScratch>,
) {
    if loads.is_empty() {
        return;
    }
    let scratch = &mut *scratch;
    scratch.mirrored.clear();
    scratch.mirrored.extend(
        bodies
            .ellipse
            .iter()
            .map(|e| Ellipse::with_axis(mirror(e.center), e.a, e.b, mirror(e.axis))),
    );
    for (load, mut record) in &mut loads {
        let q = load.pressure_pa.value(time.time);
        if !load.pressure_pa.done(time.time) {
            unsettled.bypass_change_detection().0 = true;
        }
        expose(&load.mirrored(), &scratch.mirrored, &mut scratch.load.exposure);
        let total = scratch.load.apply(&bodies.ellipse, &mut particles, q, |b| {
            (mirror(b.point), DVec2::new(0.0, -(q * b.height_m * thickness.0)))
        });
        *record.bypass_change_detection() = total;
    }
}

/// The surcharge's plugin: [`apply_surcharge`] in its slot
/// ([`crate::CoreLoad::Surcharge`]) and its entities in checkpoints.
#[derive(Clone, Copy, Debug, Default)]
pub struct SurchargePlugin;

impl crate::SaboPlugin for SurchargePlugin {
    fn build(&self, sim: &mut crate::Simulation) {
        sim.add_systems(apply_surcharge.in_set(crate::CoreLoad::Surcharge));
        sim.add_load_checkpoint::<Surcharge>(Surcharge::KIND);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::loads::back_pressure::ExposureScratch;

    /// The mirrored search finds, in each column, the particle whose top
    /// is highest, and its top point: a row of discs of two heights under
    /// columns of one diameter.
    #[test]
    fn the_highest_particle_of_each_column_is_exposed() {
        let r = 0.05;
        let ellipses: Vec<Ellipse> = (0..4)
            .map(|i| Ellipse::circle(DVec2::new(r + 2.0 * r * i as f64, r + 0.01 * (i % 2) as f64), r))
            .chain([Ellipse::circle(DVec2::new(r, 3.0 * r), r)])
            .collect();
        let load = Surcharge {
            pressure_pa: Ramp::constant(1.0),
            band_width_m: 2.0 * r,
            left_m: 0.0,
            right_m: 8.0 * r,
        };
        let mirrored: Vec<Ellipse> = ellipses
            .iter()
            .map(|e| Ellipse::with_axis(mirror(e.center), e.a, e.b, mirror(e.axis)))
            .collect();
        let mut s = ExposureScratch::default();
        expose(&load.mirrored(), &mirrored, &mut s);
        let exposed: Vec<u32> = s.exposed.iter().map(|b| b.particle).collect();
        // Column 0: the disc stacked on disc 0; then discs 1, 2, 3.
        assert_eq!(exposed, [4, 1, 2, 3]);
        for b in &s.exposed {
            let e = &ellipses[b.particle as usize];
            let top = mirror(b.point);
            // The disc's top point, to rounding.
            assert!((top - (e.center + DVec2::new(0.0, r))).length() < 1e-12, "{top}");
            assert!((b.height_m - 2.0 * r).abs() < 1e-12);
        }
    }
}
