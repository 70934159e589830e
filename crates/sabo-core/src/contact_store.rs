//! Every contact of the world in one arena (ARCHITECTURE.md "Contacts"):
//! the particle-particle contacts of each owner (the pair's particle with
//! the smaller index) sorted by partner, and each particle's wall contacts
//! sorted by wall, compressed by owner.
//!
//! The owners are cut into segments of [`CHUNK`] particles by index (never
//! by the number of threads). A segment holds its owners' records back to
//! back with the end of each owner's run, and the report-only detail of
//! each record ([`ContactDetail`]) in an array of its own, so the step's
//! passes walk 96-byte records and never the report's 56 bytes. The
//! contacts pass rewrites a segment into a spare one and swaps the two:
//! the segments of a step are independent, so they are rewritten in
//! parallel, each in the same way whatever thread takes it, and no list
//! grows or moves in place. The spares come from a pool of a few segments
//! (one per worker), so no step allocates once warm and the memory is the
//! contacts' own plus a few segments.

use std::ops::Range;
use std::sync::Mutex;

use bevy_ecs::prelude::*;
use rayon::prelude::*;
use sabo_geom::WarmStart;

use crate::parallel::CHUNK;
use crate::segment_sums::SegmentSums;
use crate::{ContactDetail, ContactState};

/// The warm start of a contact whose owner changed at a reordering: the
/// next query starts cold ([`ContactState::seen_from_partner`]).
pub(crate) const COLD: WarmStart = WarmStart {
    p1: glam::DVec2::NAN,
    p2: glam::DVec2::NAN,
};

/// A stored contact: its record, its report detail and its warm start.
pub(crate) type Stored = (ContactState, ContactDetail, WarmStart);

/// A stored contact as the store lends it: its record and detail in place,
/// its warm start by value.
pub(crate) type StoredRef<'a> = (&'a ContactState, &'a ContactDetail, WarmStart);

/// The warm start to give a pair's next query from the stored one: none
/// for [`COLD`].
#[inline]
pub(crate) fn warm_start(w: WarmStart) -> Option<WarmStart> {
    (!w.p1.x.is_nan()).then_some(w)
}

/// One kind of contact list (particle or wall contacts) of a segment's
/// owners: the records owner by owner, their details, their warm starts,
/// and where each owner's run ends.
///
/// The warm starts lie beside the records, index by index, only as far as
/// the last record whose warm start is not the default one: two circles
/// and a particle at a wall never have one, so the lists of a disc world
/// keep none, and its records are 96 bytes, not 128. A record beyond the
/// end of `warm` has the default warm start.
#[derive(Clone, Debug, Default)]
pub struct ContactLists {
    records: Vec<ContactState>,
    details: Vec<ContactDetail>,
    warm: Vec<WarmStart>,
    end: Vec<u32>,
}

impl ContactLists {
    /// Empties the lists for a rewrite expected to hold about `expected`
    /// records. Capacity is kept while it holds `expected` plus a
    /// thirty-second; below that it is grown to `expected` plus a
    /// sixteenth, not doubled, so the arena stays near the contacts' own
    /// size. The gap between the two is what keeps a growing bed from
    /// allocating every step: until 2026-12-25 the lists were grown to
    /// exactly the sixteenth each rewrite, so a segment whose contacts grew
    /// by one from one step to the next reallocated both of its lists.
    /// (Growing in place, `reserve_exact`, rather than replacing the
    /// emptied list by a fresh one: the allocator can then keep the
    /// buffer's pages, where a fresh buffer's first touch costs page
    /// faults: 1,280-1,470 against 970-1,080 for the 5,000 steps of the
    /// falling 2,000 discs, with medians of 10 runs 3-6 % slower.)
    /// The warm starts are sized the same way when the lists to be
    /// rewritten had any (`warm`).
    fn clear_for(&mut self, expected: usize, warm: bool) {
        self.records.clear();
        self.details.clear();
        self.warm.clear();
        self.end.clear();
        let (low, want) = (expected + expected / 32 + 8, expected + expected / 16 + 8);
        if self.records.capacity() < low {
            self.records.reserve_exact(want);
        }
        if self.details.capacity() < low {
            self.details.reserve_exact(want);
        }
        if warm && self.warm.capacity() < low {
            self.warm.reserve_exact(want);
        }
    }

    /// The range in `records` of the segment's `k`-th owner.
    #[inline]
    fn range(&self, k: usize) -> Range<usize> {
        let start = if k == 0 { 0 } else { self.end[k - 1] as usize };
        start..self.end[k] as usize
    }

    /// The records of the segment's `k`-th owner.
    #[inline]
    pub fn owner(&self, k: usize) -> &[ContactState] {
        &self.records[self.range(k)]
    }

    /// The details of the segment's `k`-th owner's records.
    #[inline]
    pub fn owner_details(&self, k: usize) -> &[ContactDetail] {
        &self.details[self.range(k)]
    }

    /// The segment's `k`-th owner's contacts as `(record, detail, warm
    /// start)`, a record beyond those `warm` holds with the default one.
    fn owner_stored(&self, k: usize) -> impl ExactSizeIterator<Item = StoredRef<'_>> + '_ {
        let range = self.range(k);
        let warm = range.clone().map(|r| self.warm.get(r).copied().unwrap_or_default());
        self.records[range.clone()]
            .iter()
            .zip(&self.details[range])
            .zip(warm)
            .map(|((c, d), w)| (c, d, w))
    }

    /// Appends a contact of the owner being written.
    #[inline]
    pub(crate) fn push(&mut self, (record, detail, warm): Stored) {
        self.records.push(record);
        self.details.push(detail);
        self.set_warm(warm);
    }

    /// Sets the warm start of the record last appended. Only one that is
    /// not the default is stored (with defaults for the records before it
    /// that have none), so for two circles, whose warm start is the
    /// default by construction, the call compiles to nothing: see
    /// [`ContactLists`].
    #[inline]
    pub(crate) fn set_warm(&mut self, warm: WarmStart) {
        if warm != WarmStart::default() {
            self.warm.resize(self.records.len() - 1, WarmStart::default());
            self.warm.push(warm);
        }
    }

    /// Appends `record` with a default detail for the owner being written
    /// and returns both, to be filled in place.
    #[inline]
    pub(crate) fn push_default(&mut self, record: ContactState) -> (&mut ContactState, &mut ContactDetail) {
        // `push_mut` lends the element it pushed: no index to check.
        (
            self.records.push_mut(record),
            self.details.push_mut(ContactDetail::default()),
        )
    }

    /// Ends the run of the owner being written.
    #[inline]
    pub(crate) fn close_owner(&mut self) {
        self.end.push(self.records.len() as u32);
    }

    /// Number of owners written.
    fn owners(&self) -> usize {
        self.end.len()
    }

    /// Every record of the segment, owner by owner.
    pub fn records(&self) -> &[ContactState] {
        &self.records
    }
}

/// The warm starts of one owner's old records: the segment's held warm
/// starts and where the owner's run starts in the segment (read only for
/// the ellipse pairs that use them, so a disc owner pays nothing for it).
#[derive(Clone, Copy, Debug)]
pub(crate) struct WarmRun<'a> {
    held: &'a [WarmStart],
    start: usize,
}

impl WarmRun<'_> {
    /// The warm start of the owner's `k`-th old record (the default one
    /// beyond those held).
    #[inline]
    pub(crate) fn get(&self, k: usize) -> WarmStart {
        self.held.get(self.start + k).copied().unwrap_or_default()
    }
}

/// One owner's contacts as they were before an update.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Owner<'a> {
    /// Its particle-particle contacts, sorted by partner.
    pub particles: &'a [ContactState],
    /// Their warm starts.
    pub particle_warm: WarmRun<'a>,
    /// Its wall contacts, sorted by wall.
    pub walls: &'a [ContactState],
}

/// The contacts of [`CHUNK`] consecutive owners (fewer in the last
/// segment).
#[derive(Clone, Debug, Default)]
pub struct Segment {
    /// Particle-particle contacts, each owner's sorted by partner.
    pub particles: ContactLists,
    /// Particle-wall contacts, each particle's sorted by wall.
    pub walls: ContactLists,
    /// The segment's part of this step's force sums
    /// ([`crate::segment_sums`]), written by the contacts pass.
    pub(crate) sums: SegmentSums,
}

impl Segment {
    /// Empties `self` to receive the rewrite of `old`.
    fn clear_for(&mut self, old: &Segment) {
        self.particles
            .clear_for(old.particles.records.len(), !old.particles.warm.is_empty());
        self.walls
            .clear_for(old.walls.records.len(), !old.walls.warm.is_empty());
        self.sums.clear();
    }

    /// Number of owners in the segment.
    pub fn owners(&self) -> usize {
        self.particles.owners()
    }
}

/// The world's contacts, by owner ([`crate::ParticleIndex`]), in segments
/// of [`CHUNK`] owners. Read a particle's with
/// [`ContactStore::particle_contacts`] and [`ContactStore::wall_contacts`]
/// (and their details); the contacts pass writes them.
#[derive(Resource, Debug, Default)]
pub struct ContactStore {
    segments: Vec<Segment>,
    owners: usize,
    /// Spare segments the update writes into, swapped with the segments
    /// they replace (one per worker in use).
    spares: Mutex<Vec<Segment>>,
}

/// A particle contact whose owner is now named `a` and its partner `b`
/// (new indices, or ids), given to the smaller of the two as `(owner,
/// (record, detail, warm start))`: as it was if that is `a`, else seen
/// from the partner ([`ContactState::seen_from_partner`]), cold.
pub(crate) fn owned_by_smaller(a: u32, b: u32, c: &ContactState, d: &ContactDetail, w: WarmStart) -> (u32, Stored) {
    if a < b {
        (a, (ContactState { partner: b, ..*c }, *d, w))
    } else {
        (b, (c.seen_from_partner(a), d.seen_from_partner(), COLD))
    }
}

/// Where owner `i` lies: its segment and its place in it.
#[inline]
fn place(i: usize) -> (usize, usize) {
    (i / CHUNK, i % CHUNK)
}

impl ContactStore {
    /// Number of owners (particles).
    pub fn len(&self) -> usize {
        self.owners
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.owners == 0
    }

    /// The segments in owner order: segment `s` holds owners `s * CHUNK..`.
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    /// Owner `i`'s lists of one kind: its wall contacts or its particle
    /// contacts, and its place in its segment.
    #[inline]
    fn lists(&self, i: usize, walls: bool) -> (&ContactLists, usize) {
        let (s, k) = place(i);
        let seg = &self.segments[s];
        (if walls { &seg.walls } else { &seg.particles }, k)
    }

    /// Particle `i`'s particle-particle contacts (partners `> i`, sorted).
    pub fn particle_contacts(&self, i: usize) -> &[ContactState] {
        let (l, k) = self.lists(i, false);
        l.owner(k)
    }

    /// The report detail of [`ContactStore::particle_contacts`], record by record.
    pub fn particle_details(&self, i: usize) -> &[ContactDetail] {
        let (l, k) = self.lists(i, false);
        l.owner_details(k)
    }

    /// Particle `i`'s wall contacts (sorted by wall).
    pub fn wall_contacts(&self, i: usize) -> &[ContactState] {
        let (l, k) = self.lists(i, true);
        l.owner(k)
    }

    /// The report detail of [`ContactStore::wall_contacts`], record by record.
    pub fn wall_details(&self, i: usize) -> &[ContactDetail] {
        let (l, k) = self.lists(i, true);
        l.owner_details(k)
    }

    /// Particle `i`'s contacts of one kind, its wall contacts (`walls`) or
    /// its particle contacts, each with its detail and warm start (the
    /// parametric angles the next query of the pair starts from; [`COLD`]
    /// after a reordering gave the contact to its partner; always the
    /// default one at a wall today), for the checkpoint and the
    /// reordering.
    pub(crate) fn stored(&self, i: usize, walls: bool) -> impl ExactSizeIterator<Item = StoredRef<'_>> + '_ {
        let (l, k) = self.lists(i, walls);
        l.owner_stored(k)
    }

    /// Every contact of one kind as `(owner, record, detail)`, in owner
    /// order, each owner's by partner.
    fn iter_kind(&self, walls: bool) -> impl Iterator<Item = (u32, &ContactState, &ContactDetail)> + '_ {
        (0..self.owners).flat_map(move |i| {
            let (l, k) = self.lists(i, walls);
            l.owner(k)
                .iter()
                .zip(l.owner_details(k))
                .map(move |(c, d)| (i as u32, c, d))
        })
    }

    /// Every particle-particle contact as `(owner, record, detail)`, in
    /// owner order, each owner's by partner.
    pub fn iter_particle_contacts(&self) -> impl Iterator<Item = (u32, &ContactState, &ContactDetail)> + '_ {
        self.iter_kind(false)
    }

    /// Every particle-wall contact as `(particle, record, detail)`, in
    /// particle order, each particle's by wall.
    pub fn iter_wall_contacts(&self) -> impl Iterator<Item = (u32, &ContactState, &ContactDetail)> + '_ {
        self.iter_kind(true)
    }

    /// Number of particle-particle and of particle-wall contacts.
    pub fn counts(&self) -> (usize, usize) {
        self.segments.iter().fold((0, 0), |(p, w), s| {
            (p + s.particles.records.len(), w + s.walls.records.len())
        })
    }

    /// Sets the number of owners to `n`: new owners have no contacts,
    /// owners beyond `n` are dropped with theirs.
    pub(crate) fn resize(&mut self, n: usize) {
        if n == self.owners {
            return;
        }
        self.segments.resize_with(n.div_ceil(CHUNK), Segment::default);
        for (s, seg) in self.segments.iter_mut().enumerate() {
            let owners = (n - s * CHUNK).min(CHUNK);
            for lists in [&mut seg.particles, &mut seg.walls] {
                let end = lists.end.len();
                if owners < end {
                    let keep = lists.end[owners - 1] as usize;
                    lists.end.truncate(owners);
                    lists.records.truncate(keep);
                    lists.details.truncate(keep);
                    lists.warm.truncate(keep);
                } else {
                    let last = lists.end.last().copied().unwrap_or(0);
                    lists.end.resize(owners, last);
                }
            }
        }
        self.owners = n;
    }

    /// Replaces every contact: `lists(i)` gives owner `i`'s particle
    /// contacts and wall contacts, each with its detail and warm start (a
    /// restored checkpoint).
    pub(crate) fn replace<I>(&mut self, owners: I)
    where
        I: IntoIterator<Item = (Vec<Stored>, Vec<Stored>)>,
    {
        let (mut pp, mut pw) = (Vec::new(), Vec::new());
        let mut n = 0;
        for (i, (pc, wc)) in owners.into_iter().enumerate() {
            pp.extend(pc.into_iter().map(|c| (i as u32, c)));
            pw.extend(wc.into_iter().map(|c| (i as u32, c)));
            n += 1;
        }
        self.fill(n, &pp, &pw);
    }

    /// Re-keys every contact after a reordering that gave owner `i` the
    /// index `new_of_old[i]` ([`crate::reorder`]): each wall contact goes
    /// to its particle's new index; a particle contact stays with its
    /// owner where the owner's new index is still the smaller of the
    /// pair's, else it goes to its partner, seen from there
    /// ([`ContactState::seen_from_partner`]); each owner's contacts are
    /// sorted by partner again. Every contact keeps its history.
    pub(crate) fn permute(&mut self, new_of_old: &[u32]) {
        assert_eq!(new_of_old.len(), self.owners, "one new index per owner");
        let (n_pp, n_pw) = self.counts();
        let (mut pp, mut pw) = (Vec::with_capacity(n_pp), Vec::with_capacity(n_pw));
        for i in 0..self.owners {
            let owner = new_of_old[i];
            for (c, d, w) in self.stored(i, false) {
                pp.push(owned_by_smaller(owner, new_of_old[c.partner as usize], c, d, w));
            }
            for (c, d, w) in self.stored(i, true) {
                pw.push((owner, (*c, *d, w)));
            }
        }
        // A pair is owned once and a particle meets a wall once: the keys
        // are unique, so the unstable sort gives one order.
        pp.sort_unstable_by_key(|(owner, (c, ..))| (*owner, c.partner));
        pw.sort_unstable_by_key(|(owner, (c, ..))| (*owner, c.partner));
        self.fill(self.owners, &pp, &pw);
    }

    /// Rebuilds the segments for `n` owners from every contact as
    /// `(owner, stored contact)`, sorted by owner (and by partner within
    /// an owner), particle contacts `pp` and wall contacts `pw`.
    fn fill(&mut self, n: usize, pp: &[(u32, Stored)], pw: &[(u32, Stored)]) {
        self.segments.clear();
        self.segments.resize_with(n.div_ceil(CHUNK), Segment::default);
        let (mut p, mut w) = (0, 0);
        for i in 0..n {
            let seg = &mut self.segments[i / CHUNK];
            for (lists, all, at) in [(&mut seg.particles, pp, &mut p), (&mut seg.walls, pw, &mut w)] {
                while let Some((_, c)) = all.get(*at).filter(|(owner, _)| *owner as usize == i) {
                    lists.push(*c);
                    *at += 1;
                }
                lists.close_owner();
            }
        }
        self.owners = n;
    }

    /// Rewrites every segment: `write(i, old, new, sums)` appends owner
    /// `i`'s new contacts to `new` (both lists, each closed with
    /// `close_owner`), given its contacts before the update, `old`;
    /// `sums` is the segment's chunk of `per_particle` (one item per
    /// particle, cut in chunks of [`CHUNK`] like the segments), reset to
    /// `T::default()` as the segment starts (so it is in cache while the
    /// segment is written), for the writer's per-particle results. With at least `threshold` owners the
    /// segments are rewritten in parallel, else on the calling thread;
    /// each segment is written the same way either way.
    pub(crate) fn update<T, F>(&mut self, threshold: usize, per_particle: &mut [T], write: F)
    where
        T: Send + Copy + Default,
        F: Fn(usize, Owner, &mut Segment, &mut [T]) + Sync + Send,
    {
        assert_eq!(per_particle.len(), self.owners, "one item per particle");
        let spares = &self.spares;
        let take = || spares.lock().map(|mut p| p.pop()).ok().flatten().unwrap_or_default();
        let rewrite = |s: usize, seg: &mut Segment, spare: &mut Segment, sums: &mut [T]| {
            spare.clear_for(seg);
            sums.fill(T::default());
            let base = s * CHUNK;
            let (mut p, mut w) = (0, 0);
            for k in 0..seg.owners() {
                let (p_end, w_end) = (seg.particles.end[k] as usize, seg.walls.end[k] as usize);
                let old = Owner {
                    particles: &seg.particles.records[p..p_end],
                    particle_warm: WarmRun {
                        held: &seg.particles.warm,
                        start: p,
                    },
                    walls: &seg.walls.records[w..w_end],
                };
                write(base + k, old, spare, sums);
                (p, w) = (p_end, w_end);
            }
            std::mem::swap(seg, spare);
        };
        if self.owners < threshold {
            let mut spare = Spare {
                segment: take(),
                pool: spares,
            };
            for (s, (seg, sums)) in self.segments.iter_mut().zip(per_particle.chunks_mut(CHUNK)).enumerate() {
                rewrite(s, seg, &mut spare.segment, sums);
            }
        } else {
            self.segments
                .par_iter_mut()
                .zip(per_particle.par_chunks_mut(CHUNK))
                .enumerate()
                .for_each_init(
                    || Spare {
                        segment: take(),
                        pool: spares,
                    },
                    |spare, (s, (seg, sums))| rewrite(s, seg, &mut spare.segment, sums),
                );
        }
    }
}

/// A worker's spare segment, back to the pool when the worker is done.
struct Spare<'a> {
    segment: Segment,
    pool: &'a Mutex<Vec<Segment>>,
}

impl Drop for Spare<'_> {
    fn drop(&mut self) {
        if let Ok(mut p) = self.pool.lock() {
            p.push(std::mem::take(&mut self.segment));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn contact(partner: u32) -> Stored {
        let d = ContactDetail {
            width: f64::from(partner),
            ..ContactDetail::default()
        };
        (ContactState::new(partner), d, WarmStart::default())
    }

    /// Owners across several segments keep their own runs through a
    /// replace, a grow and a shrink, with each record's detail beside it.
    #[test]
    fn owners_keep_their_runs_across_segments() {
        let n = 2 * CHUNK + 5;
        let lists = |i: usize| {
            let pc: Vec<_> = (0..(i % 3) as u32).map(|k| contact(i as u32 + 1 + k)).collect();
            let wc: Vec<_> = (0..(i % 2) as u32).map(contact).collect();
            (pc, wc)
        };
        let mut store = ContactStore::default();
        store.replace((0..n).map(lists));
        assert_eq!(store.len(), n);
        assert_eq!(store.segments().len(), 3);
        let check = |store: &ContactStore, upto: usize| {
            for i in 0..upto {
                let (pc, wc) = lists(i);
                let got: Vec<u32> = store.particle_contacts(i).iter().map(|c| c.partner).collect();
                let want: Vec<u32> = pc.iter().map(|c| c.0.partner).collect();
                assert_eq!(got, want, "owner {i}");
                let widths: Vec<f64> = store.particle_details(i).iter().map(|d| d.width).collect();
                assert_eq!(widths, want.iter().map(|&p| f64::from(p)).collect::<Vec<_>>());
                assert_eq!(store.wall_contacts(i).len(), wc.len());
                assert_eq!(store.wall_details(i).len(), wc.len());
            }
        };
        check(&store, n);
        store.resize(n + CHUNK);
        check(&store, n);
        assert!((n..n + CHUNK).all(|i| store.particle_contacts(i).is_empty() && store.wall_contacts(i).is_empty()));
        store.resize(CHUNK + 3);
        check(&store, CHUNK + 3);
        assert_eq!(store.segments().len(), 2);
        let (p, w) = store.counts();
        let want = (0..CHUNK + 3)
            .map(|i| (i % 3, i % 2))
            .fold((0, 0), |a, b| (a.0 + b.0, a.1 + b.1));
        assert_eq!((p, w), want);
    }

    /// Warm starts are kept only as far as the last record that has one
    /// other than the default: a run of default ones (two circles, walls)
    /// keeps none, every record reads back the warm start it was given,
    /// and the reordering's cold marker survives a replace.
    #[test]
    fn warm_starts_are_kept_only_as_far_as_the_last_one_that_is_not_the_default() {
        let w = |x: f64| WarmStart {
            p1: glam::DVec2::new(x, 0.0),
            p2: glam::DVec2::new(0.0, x),
        };
        let mut lists = ContactLists::default();
        for k in 0..3 {
            lists.push(contact(k));
        }
        lists.close_owner();
        assert!(lists.warm.is_empty(), "default warm starts are not stored");
        lists.push(contact(5));
        lists.push((ContactState::new(6), ContactDetail::default(), w(0.5)));
        lists.push(contact(7));
        lists.close_owner();
        assert_eq!(lists.warm.len(), 5, "stored up to the last one that is not the default");
        let warm_of = |k: usize| lists.owner_stored(k).map(|(.., w)| w).collect::<Vec<_>>();
        assert_eq!(warm_of(1), vec![WarmStart::default(), w(0.5), WarmStart::default()]);
        assert_eq!(warm_of(0).len(), 3);

        // Through the store: a replace with a cold and a warm contact.
        let mut store = ContactStore::default();
        let cold = (ContactState::new(1), ContactDetail::default(), COLD);
        let warm = (ContactState::new(2), ContactDetail::default(), w(0.25));
        store.replace([(vec![cold, warm], vec![]), (vec![], vec![contact(0)])]);
        let warm_of = |i: usize, walls: bool| store.stored(i, walls).map(|(.., w)| w).collect::<Vec<_>>();
        let got = warm_of(0, false);
        assert!(got[0].p1.x.is_nan() && warm_start(got[0]).is_none(), "cold stays cold");
        assert_eq!(warm_start(got[1]), Some(w(0.25)));
        assert_eq!(warm_of(1, true), vec![WarmStart::default()]);
        assert!(store.segments()[0].walls.warm.is_empty());
    }

    /// The serial and the parallel update write the same segments.
    #[test]
    fn update_is_the_same_serial_and_parallel() {
        let n = 3 * CHUNK + 17;
        let run = |threshold: usize| {
            let mut store = ContactStore::default();
            store.resize(n);
            for _ in 0..3 {
                let mut unused = vec![(); n];
                store.update(threshold, &mut unused, |i, old, new, _| {
                    // Each owner keeps its old contacts, ages them, and
                    // gains one more while it has fewer than its index mod 4.
                    for c in old.particles {
                        let mut c = *c;
                        c.age += 1;
                        new.particles.push((c, contact(c.partner).1, WarmStart::default()));
                    }
                    if old.particles.len() < i % 4 {
                        new.particles.push(contact(i as u32 + 1 + old.particles.len() as u32));
                    }
                    new.particles.close_owner();
                    new.walls.close_owner();
                });
            }
            (0..n)
                .map(|i| {
                    store
                        .particle_contacts(i)
                        .iter()
                        .map(|c| (c.partner, c.age))
                        .collect::<Vec<_>>()
                })
                .collect::<Vec<_>>()
        };
        let serial = run(usize::MAX);
        assert_eq!(serial, run(1));
        assert_eq!(serial[7], vec![(8, 2), (9, 1), (10, 0)]);
        assert!(serial[4].is_empty());
    }
}
