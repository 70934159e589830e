//! The contact lists of the narrow phase: for the broad phase's candidates,
//! the exact contact geometry (sabo-geom) creates, updates and ends the
//! contacts in each owner's sorted list (ARCHITECTURE.md "The step", 2). A contact keeps its spring history while the pair overlaps
//! and is dropped when it separates. The geometry of a pair is handed to a
//! visitor (the contact law, in [`crate::contacts`]) while it is at hand,
//! not stored.

use bevy_ecs::prelude::*;
use sabo_geom::{Contact, ContactMethod, WarmStart, ellipse_ellipse, ellipse_wall};

use crate::ContactState;
use crate::snapshot::{BodySnapshot, WallSnapshot};

/// The ellipse-ellipse contact method in force (circles always take the
/// exact closed form).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GeometryMethod(pub ContactMethod);

/// Updates a contact list sorted by partner in place: `partners` are the
/// possible partners in increasing order, `query(j, warm)` the geometry of
/// the pair with `j` (given the old contact's warm start), `None` when they
/// do not touch. A contact that goes on keeps its history (age + 1), a new
/// one starts without, the others are dropped; the list stays sorted.
/// `visit(contact, geometry)` sees every contact that goes on or starts,
/// with its age already set, before it takes its place.
///
/// Contacts that go on are updated where they are and only shifted over
/// the dropped ones, and new ones are merged in from `added`: in the steady
/// state nothing is copied, and a list's capacity is only ever its own
/// largest count (grown exactly, not doubled), so no step allocates once
/// warm and memory stays near the contacts' own size.
fn update_sorted(
    list: &mut Vec<ContactState>,
    added: &mut Vec<ContactState>,
    partners: impl Iterator<Item = u32>,
    mut query: impl FnMut(u32, Option<WarmStart>) -> Option<Contact>,
    mut visit: impl FnMut(&mut ContactState, &Contact),
) {
    added.clear();
    let (mut read, mut write) = (0, 0);
    for j in partners {
        while read < list.len() && list[read].partner < j {
            read += 1;
        }
        let prev = (read < list.len() && list[read].partner == j).then_some(read);
        match (query(j, prev.map(|k| list[k].warm)), prev) {
            (Some(g), Some(k)) => {
                let c = &mut list[k];
                c.age = c.age.saturating_add(1);
                c.set_geometry(&g);
                visit(c, &g);
                if write != k {
                    list[write] = list[k];
                }
                write += 1;
                read += 1;
            }
            (Some(g), None) => {
                let mut c = ContactState::new(j);
                c.set_geometry(&g);
                visit(&mut c, &g);
                added.push(c);
            }
            (None, Some(_)) => read += 1,
            (None, None) => {}
        }
    }
    list.truncate(write);
    if added.is_empty() {
        return;
    }
    // Merge the new contacts in from the back (both runs sorted, partners
    // distinct).
    let kept = list.len();
    list.reserve_exact(added.len());
    list.extend_from_slice(added);
    let (mut a, mut b, mut out) = (kept, added.len(), list.len());
    while b > 0 {
        out -= 1;
        if a > 0 && list[a - 1].partner > added[b - 1].partner {
            list[out] = list[a - 1];
            a -= 1;
        } else {
            list[out] = added[b - 1];
            b -= 1;
        }
    }
}

/// Updates one owner's particle contacts from its candidates; `visit` as
/// in [`update_sorted`].
pub(crate) fn update_particle_contacts(
    i: usize,
    list: &mut Vec<ContactState>,
    added: &mut Vec<ContactState>,
    candidates: &[u32],
    bodies: &BodySnapshot,
    method: ContactMethod,
    visit: impl FnMut(&mut ContactState, &Contact),
) {
    let ei = &bodies.ellipse[i];
    // The Verlet list's candidates include pairs within the skin;
    // `ellipse_ellipse` rejects those whose bounding circles do not overlap
    // before anything else.
    update_sorted(
        list,
        added,
        candidates.iter().copied(),
        |j, warm| ellipse_ellipse(ei, &bodies.ellipse[j as usize], method, warm),
        visit,
    );
}

/// Updates one particle's wall contacts; `visit` as in [`update_sorted`].
pub(crate) fn update_wall_contacts(
    i: usize,
    list: &mut Vec<ContactState>,
    added: &mut Vec<ContactState>,
    bodies: &BodySnapshot,
    walls: &WallSnapshot,
    visit: impl FnMut(&mut ContactState, &Contact),
) {
    let e = &bodies.ellipse[i];
    let reach = e.bounding_radius();
    update_sorted(
        list,
        added,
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
