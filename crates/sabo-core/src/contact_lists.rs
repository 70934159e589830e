//! The contact lists of the narrow phase: for the broad phase's candidates,
//! the exact contact geometry (sabo-geom) creates, updates and ends the
//! contacts in each owner's sorted list of the [`crate::contact_store::ContactStore`] (ARCHITECTURE.md "The step", 2). A contact keeps its spring history while the pair overlaps
//! and is dropped when it separates. The geometry of a pair is handed to a
//! visitor (the contact law, in [`crate::contacts`]) while it is at hand,
//! not stored.

use bevy_ecs::prelude::*;
use sabo_geom::{CircleOverlap, ContactGeometry, ContactMethod, circle_overlap, ellipse_ellipse, ellipse_wall};

use crate::contact_store::{ContactLists, WarmRun, warm_start};
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{ContactDetail, ContactState, WallBody};

/// The ellipse-ellipse contact method in force (circles always take the
/// exact closed form).
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct GeometryMethod(pub ContactMethod);

/// What sees each contact that goes on or starts, with its geometry, once
/// for each kind of geometry (so the lean circle path and the general path
/// are compiled each on its own).
pub(crate) trait Visit {
    /// Sees contact `c` (its age and geometry already set), its report
    /// `detail`, its geometry `g` and the pair's size `size`: the smaller
    /// of the two bodies' smallest semi-axes (the particle's at a wall),
    /// which the query has at hand ([`Place::put`]).
    fn visit(&mut self, c: &mut ContactState, detail: &mut ContactDetail, g: &impl ContactGeometry, size: f64);
}

/// The place in the new list of the partner being queried: given the
/// pair's geometry ([`Place::put`]), it writes the contact there and hands
/// it to the visitor. The geometry stays where the query built it (a
/// whole [`sabo_geom::Contact`] is 184 bytes, which an enum of the kinds
/// of geometry would copy on its way out of the query and into the merge).
pub(crate) struct Place<'a, V> {
    /// The partner.
    j: u32,
    /// The old contact with `j`, if the pair touched the step before.
    old: Option<&'a ContactState>,
    out: &'a mut ContactLists,
    visit: &'a mut V,
}

impl<V: Visit> Place<'_, V> {
    /// The pair touches with geometry `g`: a contact that goes on keeps
    /// its history (age + 1), a new one starts without; `visit` sees it
    /// with its age and geometry already set, before it takes its place.
    /// Each kind of geometry has its own copy of this (the circles'
    /// without the general `Contact`, and without a warm start, which two
    /// circles never have). Always inline, as the merge's arms were: the
    /// visitor's state then stays in registers across the owner's run.
    ///
    /// `size` is the pair's size for the contact tally, the smaller of the
    /// two bodies' smallest semi-axes (the particle's own at a wall), from
    /// the shapes the query has read anyway.
    #[inline(always)]
    pub(crate) fn put(self, g: &impl ContactGeometry, size: f64) {
        // Written in its place at once (one copy of the record).
        let (c, d) = match self.old {
            Some(old) => {
                let (c, d) = self.out.push_default(*old);
                c.age = c.age.saturating_add(1);
                (c, d)
            }
            None => self.out.push_default(ContactState::new(self.j)),
        };
        c.set_geometry(g, d);
        self.visit.visit(c, d, g, size);
        self.out.set_warm(g.warm());
    }
}

/// Writes a contact list sorted by partner from the old one: `partners`
/// are the possible partners in increasing order, `query(j, old, place)`
/// puts the geometry of the pair with `j` in its `place` when they touch
/// (given the old contact's index in `old`, if any, for its warm start)
/// and does nothing when they do not. A contact that goes on keeps its
/// history (age + 1), a new one starts without, the others are dropped;
/// the new list, appended to `out` and closed there, is sorted as the old
/// one. `visit` sees every contact that goes on or starts, with its age
/// and geometry already set, before it takes its place.
///
/// A merge of two sorted runs into a fresh one ([`crate::contact_store`]):
/// nothing shifts in place, and `out`'s buffers are reused from step to
/// step, so no step allocates once warm.
fn merge_sorted<V: Visit>(
    old: &[ContactState],
    out: &mut ContactLists,
    partners: impl Iterator<Item = u32>,
    mut query: impl FnMut(u32, Option<usize>, Place<'_, V>),
    visit: &mut V,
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
        let place = Place {
            j,
            old: prev.map(|k| &old[k]),
            out: &mut *out,
            visit: &mut *visit,
        };
        query(j, prev, place);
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
    let (disc, b_i) = (ei.is_circle(), ei.smallest_semi_axis());
    // The Verlet list's candidates include pairs within the skin;
    // `ellipse_ellipse` and `circle_overlap` reject those whose bounding
    // circles do not overlap before anything else.
    merge_sorted(
        old,
        out,
        candidates.iter().copied(),
        |j, prev, place| {
            let ej = &bodies.ellipse[j as usize];
            let size = || {
                let b_j = ej.smallest_semi_axis();
                if b_i <= b_j { b_i } else { b_j }
            };
            if disc && ej.is_circle() {
                match circle_overlap(ei.center, ei.a, ej.center, ej.a) {
                    Some(CircleOverlap::Lens(lens)) => place.put(&lens, size()),
                    Some(CircleOverlap::Inside(c)) => place.put(&c, size()),
                    None => {}
                }
            } else {
                let warm = prev.map(|k| old_warm.get(k));
                if let Some(c) = ellipse_ellipse(ei, ej, method, warm.and_then(warm_start)) {
                    place.put(&c, size());
                }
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
        |w, _, place| {
            let wall = &walls.0[w as usize];
            if near(wall)
                && let Some(c) = ellipse_wall(e, &wall.segment)
            {
                place.put(&c, e.smallest_semi_axis());
            }
        },
        visit,
    );
}
