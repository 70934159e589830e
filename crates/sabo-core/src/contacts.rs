//! The fused contacts pass (ARCHITECTURE.md "The step", 2-3): for each owner, the
//! narrow phase finds the exact geometry of every candidate pair
//! ([`crate::contact_lists`]) and the contact law computes the pair's force
//! from it at once ([`crate::contact_force`]), and the force goes into the
//! sums of the owner's segment ([`crate::segment_sums`]), in one walk over
//! the contacts of the [`ContactStore`].
//!
//! The geometry of a pair (about 170 bytes) is used while it is in
//! registers and cache and only what the next step needs is kept in the
//! [`crate::ContactState`], what the report needs in its
//! [`crate::ContactDetail`]; run as separate passes, the geometry had to
//! be stored in every contact and every record read again for the sums.
//! Each contact's force depends only on its own geometry, history and the
//! step's snapshot, so fusing the passes leaves every force as it was.

use std::sync::atomic::AtomicU64;

use bevy_ecs::prelude::*;

use crate::broad_phase::BroadPhaseGrid;
use crate::contact_force::LawContext;
use crate::contact_lists::{GeometryMethod, Visit, update_particle_contacts, update_wall_contacts};
use crate::contact_store::ContactStore;
use crate::force_sums::ForceAccumulator;
use crate::parallel::ParallelThreshold;
use crate::segment_sums::{SegmentSums, Sum};
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{
    ContactDetail, ContactLawParams, ContactState, Diagnostics, Materials, RollingResistanceParams, Thickness, TimeStep,
};

/// The contacts system (in [`crate::SimSet::NarrowPhase`]): every
/// owner's contacts rewritten from its candidates, the force of every
/// contact, and each segment's force sums and contact tally, in parallel
/// over the store's segments above the [`ParallelThreshold`].
/// Clamp counts of eq. 19 are integers, so their sum does not depend on
/// the order.
#[expect(
    clippy::too_many_arguments,
    reason = "a Bevy system: each argument is a resource or query it reads, which Bevy passes by type"
)]
pub fn contacts(
    bodies: Res<BodySnapshot>,
    walls: Res<WallSnapshot>,
    grid: Res<BroadPhaseGrid>,
    method: Res<GeometryMethod>,
    law: Res<ContactLawParams>,
    rolling: Res<RollingResistanceParams>,
    materials: Res<Materials>,
    dt: Res<TimeStep>,
    thickness: Res<Thickness>,
    threshold: Res<ParallelThreshold>,
    mut diagnostics: ResMut<Diagnostics>,
    mut store: ResMut<ContactStore>,
    mut acc: ResMut<ForceAccumulator>,
    mut per_material: Local<(Vec<f64>, Vec<f64>)>,
) {
    let method = method.0;
    // The constants of each material and each pair of materials, once per
    // step, not per contact.
    let (compliance, pair_friction) = &mut *per_material;
    compliance.clear();
    compliance.extend(materials.0.iter().map(crate::Material::compliance));
    pair_friction.clear();
    pair_friction.extend(
        materials
            .0
            .iter()
            .flat_map(|a| materials.0.iter().map(|b| a.friction.min(b.friction))),
    );
    let (long_chord, short_chord) = (AtomicU64::new(0), AtomicU64::new(0));
    let ctx = LawContext {
        law: law.0,
        rolling: rolling.0,
        materials: &materials.0,
        compliance,
        pair_friction,
        shear_damping: law.0.shear_damping_factor(),
        dt: dt.0,
        thickness: thickness.0,
        bodies: &bodies,
        walls: &walls,
        long_chord: &long_chord,
        short_chord: &short_chord,
    };
    // Parallel over segments of owners with enough owners. (Until the
    // contact arena, the parallel path gathered the owners into a list
    // every step and went parallel only with enough candidate pairs too;
    // without that gathering a falling bed with few pairs gains from the
    // split as well.)
    let threshold = threshold.0;
    let store = store.bypass_change_detection();
    store.resize(bodies.len());
    // Each segment's own sums go straight into its chunk of the
    // accumulator (the store zeroes the chunk as the segment starts).
    let acc = &mut acc.bypass_change_detection().0;
    acc.resize(bodies.len(), (glam::DVec2::ZERO, 0.0));
    store.update(threshold, acc, |i, old, new, sums| {
        // Each contact's force goes into the segment's sums and tally as
        // the law computes it ([`crate::segment_sums`]), while the record
        // is at hand.
        update_particle_contacts(
            i,
            (old.particles, old.particle_warm),
            &mut new.particles,
            grid.candidates(i),
            &bodies,
            method,
            &mut OwnerLaw::<false>::new(&ctx, i, sums, &mut new.sums),
        );
        update_wall_contacts(
            i,
            old.walls,
            &mut new.walls,
            &bodies,
            &walls,
            &mut OwnerLaw::<true>::new(&ctx, i, sums, &mut new.sums),
        );
    });
    let d = diagnostics.bypass_change_detection();
    d.clamps.long_chord += long_chord.into_inner();
    d.clamps.short_chord += short_chord.into_inner();
}

/// The contact law at each contact of `owner`: its particle contacts
/// ([`LawContext::particle_pair`]) or, with `WALLS`, its wall contacts
/// ([`LawContext::wall`]), the choice made at compile time; each contact's
/// force and moments then go into the sums of the owner's segment (`out`,
/// from particle `base`) and its tally ([`SegmentSums::add_contact`]).
struct OwnerLaw<'a, 'c, 's, const WALLS: bool> {
    ctx: &'a LawContext<'c>,
    owner: usize,
    base: usize,
    out: &'s mut [Sum],
    segment: &'s mut SegmentSums,
}

impl<'a, 'c, 's, const WALLS: bool> OwnerLaw<'a, 'c, 's, WALLS> {
    /// The law at owner `i`'s contacts, summed into its segment's chunk
    /// `out` of the force sums and into `segment`'s spills and tally.
    #[inline]
    fn new(ctx: &'a LawContext<'c>, i: usize, out: &'s mut [Sum], segment: &'s mut SegmentSums) -> Self {
        Self {
            ctx,
            owner: i,
            base: i - i % crate::parallel::CHUNK,
            out,
            segment,
        }
    }
}

impl<const WALLS: bool> Visit for OwnerLaw<'_, '_, '_, WALLS> {
    #[inline(always)]
    fn visit(&mut self, c: &mut ContactState, d: &mut ContactDetail, g: &impl sabo_geom::ContactGeometry, size: f64) {
        if WALLS {
            self.ctx.wall(self.owner, c, d, g);
        } else {
            self.ctx.particle_pair(self.owner, c, d, g);
        }
        self.segment
            .add_contact::<WALLS>(self.out, self.base, self.owner, c, size);
    }
}
