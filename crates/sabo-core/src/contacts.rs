//! The fused contacts pass (ARCHITECTURE.md "The step", 2-3): for each owner, the
//! narrow phase finds the exact geometry of every candidate pair
//! ([`crate::contact_lists`]) and the contact law computes the pair's force
//! from it at once ([`crate::contact_force`]), in one walk over the contact lists.
//!
//! The geometry of a pair (about 170 bytes) is used while it is in
//! registers and cache and only what the next step and the report need is
//! kept in the [`ContactState`]; run as two passes, the geometry had to be
//! stored in every contact and every list walked twice. Each contact's
//! force depends only on its own geometry, history and the step's snapshot,
//! so fusing the passes leaves every number as it was.

use std::sync::atomic::AtomicU64;

use bevy_ecs::prelude::*;

use crate::broad_phase::BroadPhaseGrid;
use crate::contact_force::LawContext;
use crate::contact_lists::{GeometryMethod, update_particle_contacts, update_wall_contacts};
use crate::parallel::{OwnerQuery, ParallelThreshold, for_each_owner};
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{ContactLawParams, ContactState, Diagnostics, Materials, RollingResistanceParams, Thickness, TimeStep};

/// The contacts system (in [`crate::SimSet::NarrowPhase`]): every
/// particle's contact lists updated from its candidates and the force of
/// every contact, in parallel over owners above the [`ParallelThreshold`].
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
    mut owners: OwnerQuery,
    mut serial_added: Local<Vec<ContactState>>,
    mut compliance: Local<Vec<f64>>,
) {
    let method = method.0;
    compliance.clear();
    compliance.extend(materials.0.iter().map(crate::Material::compliance));
    let (long_chord, short_chord) = (AtomicU64::new(0), AtomicU64::new(0));
    let ctx = LawContext {
        law: law.0,
        rolling: rolling.0,
        materials: &materials.0,
        compliance: &compliance,
        dt: dt.0,
        thickness: thickness.0,
        bodies: &bodies,
        walls: &walls,
        long_chord: &long_chord,
        short_chord: &short_chord,
    };
    // `added` (one per thread, kept between steps on the serial path)
    // holds each list's new contacts until they are merged in; parallel
    // only with enough candidate pairs too.
    let threshold = grid.pair_threshold(threshold.0);
    for_each_owner(
        &mut owners,
        threshold,
        &mut *serial_added,
        Vec::new,
        |added, i, pc, wc| {
            update_particle_contacts(i, &mut pc.0, added, grid.candidates(i), &bodies, method, |c, g| {
                ctx.particle_pair(i, c, g)
            });
            update_wall_contacts(i, &mut wc.0, added, &bodies, &walls, |c, g| ctx.wall(i, c, g));
        },
    );
    let d = diagnostics.bypass_change_detection();
    d.clamps.long_chord += long_chord.into_inner();
    d.clamps.short_chord += short_chord.into_inner();
}
