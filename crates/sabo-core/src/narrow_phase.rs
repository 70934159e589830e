//! Narrow phase: exact contact geometry for the broad phase's candidates
//! (sabo-geom), creating, updating and ending contacts (DESIGN.md "The
//! step", 2). A contact keeps its spring history while the pair overlaps
//! and is dropped when it separates.

use bevy_ecs::prelude::*;
use sabo_geom::{ContactMethod, ellipse_ellipse, ellipse_wall};

use crate::broad_phase::BroadPhaseGrid;
use crate::parallel::{ParallelThreshold, for_each_mut_init};
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{ContactState, ParticleContacts, ParticleIndex, WallContacts};

/// The ellipse-ellipse contact method in force (circles always take the
/// exact closed form).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GeometryMethod(pub ContactMethod);

/// Carries `prev` (the same pair's contact of the last step, if any) over
/// to the new geometry, or starts a new contact.
#[inline]
fn carry(prev: Option<&ContactState>, partner: u32, geometry: sabo_geom::Contact) -> ContactState {
    match prev {
        Some(p) => ContactState {
            geometry,
            age: p.age.saturating_add(1),
            ..*p
        },
        None => ContactState::new(partner, geometry),
    }
}

/// Rebuilds one owner's particle contacts from its candidates, merging with
/// the old list (both sorted by partner).
fn update_particle_contacts(
    i: usize,
    list: &mut Vec<ContactState>,
    scratch: &mut Vec<ContactState>,
    candidates: &[u32],
    bodies: &BodySnapshot,
    method: ContactMethod,
) {
    scratch.clear();
    let ei = &bodies.ellipse[i];
    let mut old = 0;
    for &j in candidates {
        while old < list.len() && list[old].partner < j {
            old += 1;
        }
        let prev = list.get(old).filter(|c| c.partner == j);
        if let Some(g) = ellipse_ellipse(ei, &bodies.ellipse[j as usize], method, prev.map(ContactState::warm)) {
            scratch.push(carry(prev, j, g));
        }
    }
    std::mem::swap(list, scratch);
}

/// Rebuilds one particle's wall contacts.
fn update_wall_contacts(
    i: usize,
    list: &mut Vec<ContactState>,
    scratch: &mut Vec<ContactState>,
    bodies: &BodySnapshot,
    walls: &WallSnapshot,
) {
    scratch.clear();
    let e = &bodies.ellipse[i];
    let reach = e.bounding_radius();
    let mut old = 0;
    for (w, wall) in walls.0.iter().enumerate() {
        let w = w as u32;
        while old < list.len() && list[old].partner < w {
            old += 1;
        }
        // Removed walls, then bounding-circle rejection before the exact test.
        if !wall.active || wall.segment.signed_distance(e.center) >= reach {
            continue;
        }
        if let Some(g) = ellipse_wall(e, &wall.segment) {
            scratch.push(carry(list.get(old).filter(|c| c.partner == w), w, g));
        }
    }
    std::mem::swap(list, scratch);
}

/// The narrow-phase system: every particle's contact lists, in parallel
/// above the [`ParallelThreshold`].
pub fn narrow_phase(
    bodies: Res<BodySnapshot>,
    walls: Res<WallSnapshot>,
    grid: Res<BroadPhaseGrid>,
    method: Res<GeometryMethod>,
    threshold: Res<ParallelThreshold>,
    mut owners: Query<(&ParticleIndex, &mut ParticleContacts, &mut WallContacts)>,
) {
    let mut items: Vec<_> = owners
        .iter_mut()
        .map(|(i, p, w)| (i.0 as usize, p.into_inner(), w.into_inner()))
        .collect();
    let method = method.0;
    // The scratch list swaps buffers with each particle's list in turn, so
    // once warm no step allocates.
    for_each_mut_init(&mut items, threshold.0, Vec::new, |scratch, (i, pc, wc)| {
        update_particle_contacts(*i, &mut pc.0, scratch, grid.candidates(*i), &bodies, method);
        update_wall_contacts(*i, &mut wc.0, scratch, &bodies, &walls);
    });
}
