//! Each segment's part of the step's force sums and contact tally
//! ([`crate::force_sums`]): written by the contacts pass into the segment
//! of the [`crate::contact_store::ContactStore`] it rewrites, while the
//! contact records are in cache.

use glam::DVec2;
use sabo_geom::ContactKind;

use crate::guards::OverlapContact;
use crate::{ContactState, Diagnostics};

/// A sum of a contact force and moment onto one particle.
pub(crate) type Sum = (DVec2, f64);

/// The partner's share of a contact whose partner lies beyond its owner's
/// chunk: `-F_i` and `cross(r_j, -F_i)` onto particle `target`.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Spill {
    pub(crate) target: u32,
    pub(crate) force_on_owner: DVec2,
    pub(crate) moment_on_partner: f64,
}

/// One segment's part of the sums besides the sums of its own particles
/// (which the contacts pass writes straight into the segment's chunk of
/// [`crate::force_sums::ForceAccumulator`]): the partner shares that fall
/// beyond it (spills), and its contact tally.
#[derive(Clone, Debug, Default)]
pub(crate) struct SegmentSums {
    pub(crate) spills: Vec<Spill>,
    pub(crate) tally: ContactTally,
}

impl SegmentSums {
    /// No spills, an empty tally.
    pub(crate) fn clear(&mut self) {
        self.spills.clear();
        self.tally = ContactTally::default();
    }

    /// Adds owner `i`'s contact `c`, a particle contact or (`WALL`) a wall
    /// contact, to `out`, the sums of the segment's particles (zero before
    /// its first owner; the segment starts at particle `base`), and to the
    /// tally: the owner's share of the force and moment, and for a
    /// particle contact the partner's share where the partner is in the
    /// segment (a spill where it is beyond); `size` is the pair's size for
    /// the tally ([`crate::contact_lists::Place::put`]). Called by the
    /// contacts pass for each contact as its force is computed, in the
    /// order the owner's new lists take them, so each particle's sum takes
    /// its terms in owner order, each owner's contacts by partner, walls
    /// last.
    #[inline(always)]
    pub(crate) fn add_contact<const WALL: bool>(
        &mut self,
        out: &mut [Sum],
        base: usize,
        i: usize,
        c: &ContactState,
        size: f64,
    ) {
        let own = &mut out[i - base];
        own.0 += c.force_on_owner;
        own.1 += c.moment_on_owner;
        if !WALL {
            match out.get_mut((c.partner as usize).wrapping_sub(base)) {
                Some(partner) => {
                    partner.0 -= c.force_on_owner;
                    partner.1 += c.moment_on_partner;
                }
                None => self.spills.push(Spill {
                    target: c.partner,
                    force_on_owner: c.force_on_owner,
                    moment_on_partner: c.moment_on_partner,
                }),
            }
        }
        self.tally.contact::<WALL>(i as u32, c, size);
    }
}

/// The diagnostics' contact counts and the deepest contact, folded over a
/// run of owners in owner order; chunks of [`crate::parallel::CHUNK`] owners are folded
/// on their own and merged in order, on the serial and the parallel path
/// alike.
#[derive(Clone, Copy, Debug)]
pub(crate) struct ContactTally {
    pp: usize,
    pw: usize,
    slipping: usize,
    abnormal: u64,
    max_overlap: f64,
    // The deepest contact relative to the smaller semi-minor axis, for the
    // overlap guard: compared by multiplication, divided once at the end.
    deepest: Option<OverlapContact>,
    deepest_overlap: f64,
    deepest_size: f64,
}

impl Default for ContactTally {
    fn default() -> Self {
        Self {
            pp: 0,
            pw: 0,
            slipping: 0,
            abnormal: 0,
            max_overlap: 0.0,
            deepest: None,
            deepest_overlap: 0.0,
            deepest_size: 1.0,
        }
    }
}

impl ContactTally {
    /// Keeps `contact` if its overlap ratio `overlap / size` is larger.
    fn deeper(&mut self, overlap: f64, size: f64, contact: OverlapContact) {
        if overlap * self.deepest_size > self.deepest_overlap * size {
            (self.deepest_overlap, self.deepest_size) = (overlap, size);
            self.deepest = Some(contact);
        }
    }

    /// Adds contact `c` of owner `owner`, a particle contact or (`WALL`) a
    /// wall contact, whose size is `size` (the smaller of the two bodies'
    /// smallest semi-axes; the particle's at a wall). Contacts are added in
    /// owner order, each owner's by partner, walls last: the deepest of
    /// equal ratios is the first.
    #[inline(always)]
    fn contact<const WALL: bool>(&mut self, owner: u32, c: &ContactState, size: f64) {
        self.slipping += usize::from(c.slipping);
        self.abnormal += u64::from(c.kind != ContactKind::Lens);
        // `f64::max` without its NaN handling: a NaN overlap is passed
        // over here as `max` would pass it over.
        if c.overlap > self.max_overlap {
            self.max_overlap = c.overlap;
        }
        if WALL {
            self.pw += 1;
        } else {
            self.pp += 1;
        }
        let contact = OverlapContact {
            owner,
            partner: c.partner,
            wall: WALL,
        };
        self.deeper(c.overlap, size, contact);
    }

    /// Adds the tally of the owners that follow.
    pub(crate) fn merge(&mut self, o: &ContactTally) {
        self.pp += o.pp;
        self.pw += o.pw;
        self.slipping += o.slipping;
        self.abnormal += o.abnormal;
        self.max_overlap = self.max_overlap.max(o.max_overlap);
        if let Some(c) = o.deepest {
            self.deeper(o.deepest_overlap, o.deepest_size, c);
        }
    }

    /// Writes the step's contact diagnostics; `ids` (by index) names the
    /// deepest contact's particles by their stable ids.
    pub(crate) fn write(&self, d: &mut Diagnostics, ids: &[u32]) {
        d.particle_contacts = self.pp;
        d.wall_contacts = self.pw;
        d.slipping_contacts = self.slipping;
        d.abnormal_contacts += self.abnormal;
        d.max_overlap = self.max_overlap;
        d.max_overlap_ratio = self.deepest_overlap / self.deepest_size;
        let id = |i: u32| ids.get(i as usize).copied().unwrap_or(i);
        d.max_overlap_contact = self.deepest.map(|c| OverlapContact {
            owner: id(c.owner),
            partner: if c.wall { c.partner } else { id(c.partner) },
            ..c
        });
    }
}
