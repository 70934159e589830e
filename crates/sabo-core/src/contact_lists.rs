//! The contact lists of the narrow phase: for the broad phase's candidates,
//! the exact contact geometry (sabo-geom) creates, updates and ends the
//! contacts in each owner's sorted list of the [`crate::contact_store::ContactStore`] (ARCHITECTURE.md "The step", 2). A contact keeps its spring history while the pair overlaps
//! and is dropped when it separates. The geometry of a pair is handed to a
//! visitor (the contact law, in [`crate::contacts`]) while it is at hand,
//! not stored.

use bevy_ecs::prelude::*;
use sabo_geom::{
    CircleLens, CircleOverlap, Contact, ContactGeometry, ContactMethod, circle_overlap, ellipse_ellipse, ellipse_wall,
};

use crate::contact_store::{ContactLists, WarmRun, warm_start};
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{ContactDetail, ContactState, WallBody};

/// The ellipse-ellipse contact method in force (circles always take the
/// exact closed form).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GeometryMethod(pub ContactMethod);

/// The geometry the narrow phase found for one pair: two circles that
/// cross, in the lean form that computes each quantity as the law reads it
/// ([`CircleLens`]), or any other pair as a whole [`Contact`].
pub(crate) enum Found {
    /// Two circles whose boundaries cross at two points.
    Circles(CircleLens),
    /// Every other pair (an ellipse, a wall, one circle inside another).
    General(Contact),
}

impl From<Contact> for Found {
    fn from(c: Contact) -> Self {
        Self::General(c)
    }
}

/// What sees each contact that goes on or starts, with its geometry, once
/// for each kind of geometry (so the lean circle path and the general path
/// are compiled each on its own).
pub(crate) trait Visit {
    /// Sees contact `c` (its age and geometry already set), its report
    /// `detail` and its geometry `g`.
    fn visit(&mut self, c: &mut ContactState, detail: &mut ContactDetail, g: &impl ContactGeometry);
}

/// Writes a contact list sorted by partner from the old one: `partners`
/// are the possible partners in increasing order, `query(j, old)` the
/// geometry of the pair with `j` (given the old contact's place in `old`,
/// if any, for its warm start), `None` when they do not touch. A contact that goes on keeps its history
/// (age + 1), a new one starts without, the others are dropped; the new
/// list, appended to `out` and closed there, is sorted as the old one.
/// `visit` sees every contact that goes on or starts, with its age
/// and geometry already set, before it takes its place.
///
/// A merge of two sorted runs into a fresh one ([`crate::contact_store`]):
/// nothing shifts in place, and `out`'s buffers are reused from step to
/// step, so no step allocates once warm.
fn merge_sorted(
    old: &[ContactState],
    out: &mut ContactLists,
    partners: impl Iterator<Item = u32>,
    mut query: impl FnMut(u32, Option<usize>) -> Option<Found>,
    visit: &mut impl Visit,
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
        if let Some(found) = query(j, prev) {
            // Written in its place at once (one copy of the record).
            let (c, d) = match prev {
                Some(k) => {
                    let (c, d) = out.push_default(old[k]);
                    c.age = c.age.saturating_add(1);
                    (c, d)
                }
                None => out.push_default(ContactState::new(j)),
            };
            // One arm per kind of geometry: each is compiled on its own,
            // the circles' without the general `Contact` (and without a
            // warm start, which two circles never have).
            match found {
                Found::Circles(g) => {
                    c.set_geometry(&g, d);
                    visit.visit(c, d, &g);
                    out.set_warm(g.warm());
                }
                Found::General(g) => {
                    c.set_geometry(&g, d);
                    visit.visit(c, d, &g);
                    out.set_warm(g.warm());
                }
            }
        }
    }
    out.close_owner();
}

/// Updates one owner's particle contacts from its candidates; `visit` as
/// in [`merge_sorted`]. Two circles take the lean path
/// ([`circle_overlap`]) without the general dispatch: the same geometry,
/// bit for bit, as [`ellipse_ellipse`] gives them.
pub(crate) fn update_particle_contacts(
    i: usize,
    (old, old_warm): (&[ContactState], WarmRun),
    out: &mut ContactLists,
    candidates: &[u32],
    bodies: &BodySnapshot,
    method: ContactMethod,
    visit: &mut impl Visit,
) {
    // No candidates (most of a falling bed): every old contact has ended.
    if candidates.is_empty() {
        out.close_owner();
        return;
    }
    let ei = &bodies.ellipse[i];
    let disc = ei.is_circle();
    // The Verlet list's candidates include pairs within the skin;
    // `ellipse_ellipse` and `circle_overlap` reject those whose bounding
    // circles do not overlap before anything else.
    merge_sorted(
        old,
        out,
        candidates.iter().copied(),
        |j, prev| {
            let ej = &bodies.ellipse[j as usize];
            if disc && ej.is_circle() {
                circle_overlap(ei.center, ei.a, ej.center, ej.a).map(|o| match o {
                    CircleOverlap::Lens(lens) => Found::Circles(lens),
                    CircleOverlap::Inside(c) => Found::General(c),
                })
            } else {
                let warm = prev.map(|k| old_warm.get(k));
                ellipse_ellipse(ei, ej, method, warm.and_then(warm_start)).map(Found::from)
            }
        },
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
    visit: &mut impl Visit,
) {
    let e = &bodies.ellipse[i];
    let reach = e.bounding_radius();
    // Removed walls, then bounding-circle rejection before the exact test
    // (written so that a NaN distance goes on to the exact test).
    #[expect(
        clippy::neg_cmp_op_on_partial_ord,
        reason = "a NaN distance is not rejected here: the exact test has the last word, as it always had"
    )]
    let near = |wall: &WallBody| wall.active && !(wall.segment.signed_distance(e.center) >= reach);
    // A particle away from every wall and without wall contacts (most of
    // a bed) only closes its empty run: a tight loop over the walls
    // instead of the merge's.
    if old.is_empty() && !walls.0.iter().any(near) {
        out.close_owner();
        return;
    }
    merge_sorted(
        old,
        out,
        0..walls.0.len() as u32,
        |w, _| {
            let wall = &walls.0[w as usize];
            near(wall).then(|| ellipse_wall(e, &wall.segment).map(Found::from))?
        },
        visit,
    );
}
