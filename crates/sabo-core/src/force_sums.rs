//! The contact forces summed per particle in a fixed order, with the
//! diagnostics' contact tally folded on the way, and gravity
//! (ARCHITECTURE.md "The step", 3).
//!
//! The sums are taken in two parts. The contacts pass adds each contact,
//! as soon as its force is known and its record is still in cache, to the
//! sums of its segment of [`crate::parallel::CHUNK`] owners
//! ([`crate::segment_sums`]): both shares where the partner lies in the same
//! segment, the owner's alone (and a spill for the partner) where it lies
//! beyond; a segment's own sums are written straight into its chunk of
//! [`ForceAccumulator`]. Then [`accumulate_contact_forces`], first system
//! of the `Forces` set, adds the spills in segment order and writes
//! [`crate::Force`]. The contact records are walked once
//! per step, not twice.

use bevy_ecs::prelude::*;
use glam::DVec2;

use crate::contact_store::ContactStore;
use crate::parallel::{CHUNK, ParallelThreshold, for_each_piece};
use crate::segment_sums::ContactTally;
use crate::snapshot::BodySnapshot;
use crate::{Diagnostics, Force, Gravity, MassProperties, ParticleIndex};

/// Per-particle sums of contact forces and moments, indexed by particle.
#[derive(Resource, Clone, Debug, Default)]
pub struct ForceAccumulator(pub Vec<(DVec2, f64)>);

/// Gathers the contact sums onto the particles, adds the weight `m g`
/// and writes [`Force`] (overwriting last step's) and the contact
/// diagnostics: the first system of the `Forces` set, before the
/// boundary loads.
///
/// Particle `p` of segment `s` takes its terms in this order: the terms
/// of its own segment's owners, in owner order (the partner's share of
/// each contact of the owners before it, then its own contacts by partner,
/// then its walls), summed by the contacts pass; then the partner shares
/// that spilled onto it from the segments before `s`, in segment and
/// owner order. Segments are cut by particle index, whatever the number
/// of threads, and the spills are added on one thread: the sums are
/// bitwise the same for any thread count. (Before issue 18 the spills
/// came first; a world of one segment, [`crate::parallel::CHUNK`]
/// particles or fewer, sums exactly as before.)
pub fn accumulate_contact_forces(
    store: Res<ContactStore>,
    bodies: Res<BodySnapshot>,
    gravity: Res<Gravity>,
    mut acc: ResMut<ForceAccumulator>,
    threshold: Res<ParallelThreshold>,
    mut diagnostics: ResMut<Diagnostics>,
    mut forces: Query<(&ParticleIndex, &MassProperties, &mut Force)>,
) {
    // The segments' own sums are in the accumulator already (the contacts
    // pass wrote them); the spills follow, in segment order.
    let acc = &mut acc.bypass_change_detection().0;
    let mut tally = ContactTally::default();
    for seg in store.segments() {
        tally.merge(&seg.sums.tally);
        for spill in &seg.sums.spills {
            let t = &mut acc[spill.target as usize];
            t.0 -= spill.force_on_owner;
            t.1 += spill.moment_on_partner;
        }
    }
    tally.write(diagnostics.bypass_change_detection(), &bodies.id);
    // The weight `m g`, once per particle (docs/physics.md section 5),
    // added to the contact sum as the force is written.
    // Each particle's force is its own: split over threads by table rows
    // above the threshold, with the same result.
    let (g, acc) = (gravity.0, &*acc);
    let parallel = bodies.len() >= threshold.0;
    let tables = forces
        .contiguous_iter_mut()
        .expect("the particle components are table components, so the query is dense");
    for (index, mass, mut force) in tables {
        let force = force.bypass_change_detection();
        let pieces = index.chunks(CHUNK).zip(mass.chunks(CHUNK)).zip(force.chunks_mut(CHUNK));
        for_each_piece(pieces, parallel, |((index, mass), force)| {
            for ((i, m), f) in index.iter().zip(mass).zip(force) {
                let (sum, moment) = acc.get(i.0 as usize).copied().unwrap_or((DVec2::ZERO, 0.0));
                f.force = sum + g * m.mass;
                f.moment = moment;
            }
        });
    }
}
