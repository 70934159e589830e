//! The contact forces summed per particle in a fixed order, with the
//! diagnostics' contact tally folded on the way, and gravity
//! (ARCHITECTURE.md "The step", 3): the `Forces` set before the boundary
//! loads.

use bevy_ecs::prelude::*;
use glam::DVec2;
use rayon::prelude::*;
use sabo_geom::ContactKind;

use crate::contact_store::ContactStore;
use crate::guards::OverlapContact;
use crate::parallel::{CHUNK as SUM_CHUNK, ParallelThreshold};
use crate::snapshot::BodySnapshot;
use crate::{ContactState, Diagnostics, Force, Gravity, MassProperties, ParticleIndex};

/// Per-particle sums of contact forces and moments, indexed by particle.
#[derive(Resource, Clone, Debug, Default)]
pub struct ForceAccumulator(pub Vec<(DVec2, f64)>);

/// A sum of a contact force and moment onto one particle.
type Sum = (DVec2, f64);

/// The partner's share of a contact whose partner lies beyond its owner's
/// chunk: `-F_i` and `cross(r_j, -F_i)` onto particle `target`.
#[derive(Clone, Copy, Debug)]
struct Spill {
    target: u32,
    force_on_owner: DVec2,
    moment_on_partner: f64,
}

/// The parallel sums' buffers, kept between steps: per chunk of owners its
/// spills (with their largest target) and its tally.
#[derive(Default)]
pub struct SumScratch {
    spills: Vec<(Vec<Spill>, usize)>,
    tallies: Vec<ContactTally>,
}

/// The diagnostics' contact counts and the deepest contact, folded over a
/// run of owners in owner order; chunks of [`crate::parallel::CHUNK`] owners are folded
/// on their own and merged in order, on the serial and the parallel path
/// alike.
#[derive(Clone, Copy, Debug)]
struct ContactTally {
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

    /// Adds owner `owner`'s contacts.
    fn owner(&mut self, owner: u32, pc: &[ContactState], wc: &[ContactState], bodies: &BodySnapshot) {
        let e_i = &bodies.ellipse[owner as usize];
        let b_i = e_i.b.min(e_i.a);
        for (k, c) in pc.iter().chain(wc).enumerate() {
            self.slipping += usize::from(c.slipping);
            self.abnormal += u64::from(c.kind != ContactKind::Lens);
            self.max_overlap = self.max_overlap.max(c.overlap);
            let wall = k >= pc.len();
            let size = if wall {
                b_i
            } else {
                let e = &bodies.ellipse[c.partner as usize];
                b_i.min(e.b.min(e.a))
            };
            let contact = OverlapContact {
                owner,
                partner: c.partner,
                wall,
            };
            self.deeper(c.overlap, size, contact);
        }
        self.pp += pc.len();
        self.pw += wc.len();
    }

    /// Adds the tally of the owners that follow.
    fn merge(&mut self, o: &ContactTally) {
        self.pp += o.pp;
        self.pw += o.pw;
        self.slipping += o.slipping;
        self.abnormal += o.abnormal;
        self.max_overlap = self.max_overlap.max(o.max_overlap);
        if let Some(c) = o.deepest {
            self.deeper(o.deepest_overlap, o.deepest_size, c);
        }
    }

    /// Writes the step's contact diagnostics.
    fn write(&self, d: &mut Diagnostics) {
        d.particle_contacts = self.pp;
        d.wall_contacts = self.pw;
        d.slipping_contacts = self.slipping;
        d.abnormal_contacts += self.abnormal;
        d.max_overlap = self.max_overlap;
        d.max_overlap_ratio = self.deepest_overlap / self.deepest_size;
        d.max_overlap_contact = self.deepest;
    }
}

/// Adds owner `i`'s contacts to the sums of the particles `base..base +
/// out.len()`: its own share of each contact and of each wall contact, and
/// the partner's share where the partner is in range (the others are
/// spilled, [`Spill`]). Each particle's sum takes its terms in owner order,
/// each owner's contacts by partner, walls last.
fn add_owner(out: &mut [Sum], base: usize, i: usize, pc: &[ContactState], wc: &[ContactState]) {
    let end = base + out.len();
    for c in pc {
        let j = c.partner as usize;
        out[i - base].0 += c.force_on_owner;
        out[i - base].1 += c.moment_on_owner;
        if j < end {
            out[j - base].0 -= c.force_on_owner;
            out[j - base].1 += c.moment_on_partner;
        }
    }
    for c in wc {
        out[i - base].0 += c.force_on_owner;
        out[i - base].1 += c.moment_on_owner;
    }
}

/// Sums the contact forces onto the particles in a fixed order, never by
/// racing threads, and writes [`Force`] (overwriting last step's) and the
/// contact diagnostics.
///
/// Particle `p` takes its terms in owner order: the partner's share of the
/// contacts of the owners before it, then its own contacts by partner,
/// then its walls. Below the [`ParallelThreshold`] (of owners, or of the
/// broad phase's candidate pairs) one pass over the owners adds each
/// contact to both particles. Above it, the owners are
/// split in chunks of [`crate::parallel::CHUNK`] (by particle index, whatever the
/// number of threads): each chunk first lists the partner shares that
/// fall beyond it (spills), then each chunk sums its own particles from
/// the earlier chunks' spills and its own owners, on its own thread. Both
/// paths add the same terms in the same order: the sums are bitwise the
/// same for any thread count.
#[expect(
    clippy::too_many_arguments,
    reason = "a Bevy system: each argument is a resource or query it reads, which Bevy passes by type"
)]
pub fn accumulate_contact_forces(
    bodies: Res<BodySnapshot>,
    threshold: Res<ParallelThreshold>,
    grid: Res<crate::broad_phase::BroadPhaseGrid>,
    store: Res<ContactStore>,
    mut acc: ResMut<ForceAccumulator>,
    mut diagnostics: ResMut<Diagnostics>,
    mut scratch: Local<SumScratch>,
    mut forces: Query<(&ParticleIndex, &mut Force)>,
) {
    let acc = &mut acc.bypass_change_detection().0;
    // Parallel with enough owners and enough candidate pairs (the contacts
    // pass's rule): the same bits either way.
    let tally = if store.len() >= grid.pair_threshold(threshold.0) {
        parallel_sums(acc, &mut scratch, &store, &bodies)
    } else {
        serial_sums(acc, &store, &bodies)
    };
    tally.write(diagnostics.bypass_change_detection());
    for (i, mut f) in &mut forces {
        let (force, moment) = acc[i.0 as usize];
        let f = f.bypass_change_detection();
        f.force = force;
        f.moment = moment;
    }
}

/// The sums on the calling thread: one pass over the owners in index
/// order, tallied segment by segment as the parallel path does.
fn serial_sums(acc: &mut Vec<Sum>, store: &ContactStore, bodies: &BodySnapshot) -> ContactTally {
    acc.clear();
    acc.resize(store.len(), (DVec2::ZERO, 0.0));
    let mut total = ContactTally::default();
    for (s, seg) in store.segments().iter().enumerate() {
        let mut chunk = ContactTally::default();
        for k in 0..seg.owners() {
            let i = s * SUM_CHUNK + k;
            let (pc, wc) = (seg.particles.owner(k), seg.walls.owner(k));
            add_owner(acc, 0, i, pc, wc);
            chunk.owner(i as u32, pc, wc, bodies);
        }
        total.merge(&chunk);
    }
    total
}

/// The sums split over threads by segments of owners (see
/// [`accumulate_contact_forces`]).
fn parallel_sums(
    acc: &mut Vec<Sum>,
    scratch: &mut SumScratch,
    store: &ContactStore,
    bodies: &BodySnapshot,
) -> ContactTally {
    let n = store.len();
    let segments = store.segments();
    let chunks = segments.len();
    scratch.spills.resize_with(chunks, Default::default);
    scratch.tallies.resize(chunks, ContactTally::default());
    // The partner shares beyond each segment, in owner order; an owner's
    // partners are sorted, so its last one says whether it has any.
    scratch
        .spills
        .par_iter_mut()
        .zip(segments.par_iter())
        .enumerate()
        .for_each(|(c, ((spill, reach), seg))| {
            spill.clear();
            *reach = 0;
            let end = (c + 1) * SUM_CHUNK;
            for k in 0..seg.owners() {
                let pc = seg.particles.owner(k);
                if pc.last().is_none_or(|l| (l.partner as usize) < end) {
                    continue;
                }
                for s in pc.iter().filter(|s| s.partner as usize >= end) {
                    *reach = (*reach).max(s.partner as usize);
                    spill.push(Spill {
                        target: s.partner,
                        force_on_owner: s.force_on_owner,
                        moment_on_partner: s.moment_on_partner,
                    });
                }
            }
        });
    acc.clear();
    acc.resize(n, (DVec2::ZERO, 0.0));
    let spills = &scratch.spills;
    acc.par_chunks_mut(SUM_CHUNK)
        .zip(scratch.tallies.par_iter_mut())
        .zip(segments.par_iter())
        .enumerate()
        .for_each(|(c, ((out, tally), seg))| {
            let r = c * SUM_CHUNK..c * SUM_CHUNK + out.len();
            for (spill, reach) in &spills[..c] {
                if *reach < r.start {
                    continue;
                }
                for s in spill.iter().filter(|s| r.contains(&(s.target as usize))) {
                    let t = s.target as usize - r.start;
                    out[t].0 -= s.force_on_owner;
                    out[t].1 += s.moment_on_partner;
                }
            }
            *tally = ContactTally::default();
            for k in 0..seg.owners() {
                let (pc, wc) = (seg.particles.owner(k), seg.walls.owner(k));
                add_owner(out, r.start, r.start + k, pc, wc);
                tally.owner((r.start + k) as u32, pc, wc, bodies);
            }
        });
    let mut total = ContactTally::default();
    for t in &scratch.tallies {
        total.merge(t);
    }
    total
}

/// Adds the weight `m g` to every particle, once (docs/physics.md section 5).
pub fn apply_gravity(gravity: Res<Gravity>, mut q: Query<(&MassProperties, &mut Force)>) {
    let g = gravity.0;
    for (m, mut f) in &mut q {
        f.bypass_change_detection().force += g * m.mass;
    }
}
