//! The contact lists of the narrow phase: for the broad phase's candidates,
//! the exact contact geometry (sabo-geom) creates, updates and ends the
//! contacts in each owner's sorted list of the [`crate::contact_store::ContactStore`] (ARCHITECTURE.md "The step", 2). A contact keeps its spring history while the pair overlaps
//! and is dropped when it separates. The geometry of a pair is handed to a
//! visitor (the contact law, in [`crate::contacts`]) while it is at hand,
//! not stored.

use bevy_ecs::prelude::*;
use sabo_geom::{Contact, ContactMethod, WarmStart, ellipse_ellipse, ellipse_wall};

use crate::contact_store::ContactLists;
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{ContactDetail, ContactState};

/// The ellipse-ellipse contact method in force (circles always take the
/// exact closed form).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GeometryMethod(pub ContactMethod);

/// Writes a contact list sorted by partner from the old one: `partners`
/// are the possible partners in increasing order, `query(j, warm)` the
/// geometry of the pair with `j` (given the old contact's warm start),
/// `None` when they do not touch. A contact that goes on keeps its history
/// (age + 1), a new one starts without, the others are dropped; the new
/// list, appended to `out` and closed there, is sorted as the old one.
/// `visit(contact, detail, geometry)` sees every contact that goes on or
/// starts, with its age already set, before it takes its place.
///
/// A merge of two sorted runs into a fresh one ([`crate::contact_store`]):
/// nothing shifts in place, and `out`'s buffers are reused from step to
/// step, so no step allocates once warm.
fn merge_sorted(
    old: &[ContactState],
    out: &mut ContactLists,
    partners: impl Iterator<Item = u32>,
    mut query: impl FnMut(u32, Option<WarmStart>) -> Option<Contact>,
    mut visit: impl FnMut(&mut ContactState, &mut ContactDetail, &Contact),
) {
    let mut read = 0;
    for j in partners {
        while read < old.len() && old[read].partner < j {
            read += 1;
        }
        let prev = (read < old.len() && old[read].partner == j).then_some(read);
        if prev.is_some() {
            read += 1;
        }
        if let Some(g) = query(j, prev.and_then(|k| old[k].warm_start())) {
            // Written in its place at once (one copy of the record).
            let (c, d) = match prev {
                Some(k) => {
                    let (c, d) = out.push_default(old[k]);
                    c.age = c.age.saturating_add(1);
                    (c, d)
                }
                None => out.push_default(ContactState::new(j)),
            };
            c.set_geometry(&g, d);
            visit(c, d, &g);
        }
    }
    out.close_owner();
}

/// Updates one owner's particle contacts from its candidates; `visit` as
/// in [`merge_sorted`].
pub(crate) fn update_particle_contacts(
    i: usize,
    old: &[ContactState],
    out: &mut ContactLists,
    candidates: &[u32],
    bodies: &BodySnapshot,
    method: ContactMethod,
    visit: impl FnMut(&mut ContactState, &mut ContactDetail, &Contact),
) {
    let ei = &bodies.ellipse[i];
    // The Verlet list's candidates include pairs within the skin;
    // `ellipse_ellipse` rejects those whose bounding circles do not overlap
    // before anything else.
    merge_sorted(
        old,
        out,
        candidates.iter().copied(),
        |j, warm| ellipse_ellipse(ei, &bodies.ellipse[j as usize], method, warm),
        visit,
    );
}

/// Updates one particle's wall contacts; `visit` as in [`merge_sorted`].
pub(crate) fn update_wall_contacts(
    i: usize,
    old: &[ContactState],
    out: &mut ContactLists,
    bodies: &BodySnapshot,
    walls: &WallSnapshot,
    visit: impl FnMut(&mut ContactState, &mut ContactDetail, &Contact),
) {
    let e = &bodies.ellipse[i];
    let reach = e.bounding_radius();
    merge_sorted(
        old,
        out,
        0..walls.0.len() as u32,
        |w, _| {
            let wall = &walls.0[w as usize];
            // Removed walls, then bounding-circle rejection before the exact test.
            if !wall.active || wall.segment.signed_distance(e.center) >= reach {
                return None;
            }
            ellipse_wall(e, &wall.segment)
        },
        visit,
    );
}
