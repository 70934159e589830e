//! Forces: the contact law at a contact (docs/physics.md section 4), applied by
//! the fused contacts pass ([`crate::contacts`]) as each pair's geometry is
//! found; the sum per particle in a fixed order, and gravity (ARCHITECTURE.md
//! "The step", 3).

use std::sync::atomic::{AtomicU64, Ordering};

use bevy_ecs::prelude::*;
use glam::DVec2;
use rayon::prelude::*;
use sabo_geom::{Contact, ContactKind, cross, perp};

use crate::guards::OverlapContact;
use crate::law::{ClampCount, Side, advance_springs};
use crate::parallel::{CHUNK as SUM_CHUNK, ParallelThreshold};
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{ContactState, Diagnostics, Force, Gravity, MassProperties, ParticleContacts, ParticleIndex, WallContacts};

/// The displacement increment at the contact point of the owner relative to
/// the partner's, `du = (dx_i + dphi_i perp(r_i)) - (dx_j + dphi_j perp(r_j))`
/// (docs/physics.md section 3, eqs. 12-13 in vector form).
#[inline]
pub fn contact_displacement(dx_i: DVec2, dphi_i: f64, r_i: DVec2, dx_j: DVec2, dphi_j: f64, r_j: DVec2) -> DVec2 {
    (dx_i + perp(r_i) * dphi_i) - (dx_j + perp(r_j) * dphi_j)
}

/// The part of the last step's approach that loaded the springs of a
/// contact: 1, except on a contact's first step (`age == 0`), when the
/// bodies touched part-way through the step and only the approach since
/// touching, the overlap, compresses the spring: `overlap / du_n`.
///
/// The paper's eq. 14 adds `k_n du_n` with `du_n` the whole step's
/// approach, which pre-loads a new contact by `k_n (du_n - overlap)`, up to
/// `k_n v dt`: a spurious impulse that, with 1000 steps per contact, makes
/// the restitution of a damped impact 4% too high and lets over-damped
/// particles rebound. The dashpots still see the whole step's rate
/// `du/dt`, the relative velocity.
#[inline]
pub fn first_step_fraction(age: u32, du_n: f64, overlap: f64) -> f64 {
    if age == 0 && du_n > overlap && overlap >= 0.0 {
        overlap / du_n
    } else {
        1.0
    }
}

/// Everything the contact law needs besides the contact, read once per
/// system run.
pub(crate) struct LawContext<'a> {
    /// The law's parameters.
    pub law: crate::ContactLaw,
    /// Rolling resistance, if on.
    pub rolling: Option<crate::RollingResistance>,
    /// The materials by [`crate::MaterialId`].
    pub materials: &'a [crate::Material],
    /// The time step (s).
    pub dt: f64,
    /// The slab thickness (m).
    pub thickness: f64,
    /// The bodies at the start of the step.
    pub bodies: &'a BodySnapshot,
    /// The walls at the start of the step.
    pub walls: &'a WallSnapshot,
    /// Count of eq. 19's long-chord clamps.
    pub long_chord: &'a AtomicU64,
    /// Count of eq. 19's short-chord clamps.
    pub short_chord: &'a AtomicU64,
}

impl LawContext<'_> {
    /// Applies the contact law to one contact of geometry `g`: `du` from
    /// the displacements, stiffness by eq. 19, springs by eqs. 14-18, then
    /// the force on the owner `F_i = -f_n n - f_s t` and the moments
    /// `cross(r_i, F_i)`, `cross(r_j, -F_i)` (docs/physics.md section 4);
    /// with rolling resistance on, its moment for the relative rotation
    /// `dtheta` is added to both (`i_i`, `i_j`: the bodies' moments of
    /// inertia, unused without it).
    #[allow(clippy::too_many_arguments)]
    fn apply(
        &self,
        c: &mut ContactState,
        g: &Contact,
        du: DVec2,
        mat_i: &crate::Material,
        mat_j: &crate::Material,
        radius_j: f64,
        m_i: f64,
        m_j: Option<f64>,
        dtheta: f64,
        i_i: f64,
        i_j: f64,
    ) {
        let (k_n, clamps) = self.law.normal_stiffness(
            g.width,
            Side {
                material: mat_i,
                curvature_radius: g.curvature_radius_i,
            },
            Side {
                material: mat_j,
                curvature_radius: radius_j,
            },
            self.thickness,
        );
        let k_s = self.law.shear_ratio * k_n;
        let (eta_n, eta_s) = self.law.damping(k_n, m_i, m_j);
        let mu = mat_i.friction.min(mat_j.friction);
        let (du_n, du_s) = (du.dot(g.normal), du.dot(g.tangent));
        let f = advance_springs(
            &mut c.springs,
            self.law.tension,
            du_n,
            du_s,
            first_step_fraction(c.age, du_n, g.overlap),
            self.dt,
            k_n,
            k_s,
            eta_n,
            eta_s,
            mu,
        );
        let force = -(g.normal * f.normal) - g.tangent * f.shear;
        let (mut moment_i, mut moment_j) = (cross(g.lever_i, force), cross(g.lever_j, -force));
        if let Some(rr) = self.rolling {
            let m_r = rolling_moment(&rr, c, g, dtheta, self.dt, k_n, (m_i, i_i), m_j.map(|m| (m, i_j)));
            moment_i += m_r;
            moment_j -= m_r;
        }
        c.set_force(f, force, moment_i, moment_j);
        self.count(clamps);
    }

    /// The law at the contact `c` of owner `i` with particle `c.partner`,
    /// of geometry `g`.
    pub(crate) fn particle_pair(&self, i: usize, c: &mut ContactState, g: &Contact) {
        let b = self.bodies;
        let j = c.partner as usize;
        let (di, dj) = (b.displacement[i], b.displacement[j]);
        let du = contact_displacement(di.linear, di.angular, g.lever_i, dj.linear, dj.angular, g.lever_j);
        let mat_i = &self.materials[b.material[i].0 as usize];
        let mat_j = &self.materials[b.material[j].0 as usize];
        let (i_i, i_j) = if self.rolling.is_some() {
            (inertia(b, i), inertia(b, j))
        } else {
            (0.0, 0.0)
        };
        self.apply(
            c,
            g,
            du,
            mat_i,
            mat_j,
            g.curvature_radius_j,
            b.mass[i],
            Some(b.mass[j]),
            di.angular - dj.angular,
            i_i,
            i_j,
        );
    }

    /// The law at the contact `c` of particle `i` with wall `c.partner`, of
    /// geometry `g`.
    pub(crate) fn wall(&self, i: usize, c: &mut ContactState, g: &Contact) {
        let b = self.bodies;
        let w = &self.walls.0[c.partner as usize];
        let di = b.displacement[i];
        let du = contact_displacement(di.linear, di.angular, g.lever_i, w.displacement, 0.0, DVec2::ZERO);
        let mat_i = &self.materials[b.material[i].0 as usize];
        let mat_w = &self.materials[w.material.0 as usize];
        let radius_w = w.effective_length.unwrap_or(g.curvature_radius_i);
        let i_i = if self.rolling.is_some() { inertia(b, i) } else { 0.0 };
        self.apply(c, g, du, mat_i, mat_w, radius_w, b.mass[i], None, di.angular, i_i, 0.0);
    }

    /// Adds one evaluation's clamps to the counts (integers: the sum does
    /// not depend on the order).
    fn count(&self, clamps: ClampCount) {
        if clamps.long_chord > 0 {
            self.long_chord.fetch_add(clamps.long_chord, Ordering::Relaxed);
        }
        if clamps.short_chord > 0 {
            self.short_chord.fetch_add(clamps.short_chord, Ordering::Relaxed);
        }
    }
}

/// The moment of inertia `m (a^2 + b^2) / 4` of particle `i` from the
/// snapshot (docs/physics.md, Conventions).
#[inline]
fn inertia(b: &BodySnapshot, i: usize) -> f64 {
    let e = &b.ellipse[i];
    b.mass[i] * (e.a * e.a + e.b * e.b) / 4.0
}

/// The rolling resistance moment on the owner of contact `c` (geometry
/// `g`, relative rotation `dtheta`, stiffness `k_n`), advancing its rolling
/// spring: the rolling radius `R_r = r_i r_j / (r_i + r_j)` from the lever
/// arms `r_k = |lever_k|` (`r_i` at a wall) and the equivalent inertia
/// `I_r` of [`crate::RollingResistance`]; `i` and `j` are `(mass, inertia)`
/// of owner and partner (`None`: a wall).
#[allow(clippy::too_many_arguments)]
fn rolling_moment(
    rr: &crate::RollingResistance,
    c: &mut ContactState,
    g: &Contact,
    dtheta: f64,
    dt: f64,
    k_n: f64,
    i: (f64, f64),
    j: Option<(f64, f64)>,
) -> f64 {
    if c.springs.normal <= 0.0 {
        // Separated this step (eqs. 15, 17): the springs were reset.
        c.springs.rolling = 0.0;
        return 0.0;
    }
    let r_i = g.lever_i.length();
    let inv_i = 1.0 / (i.1 + i.0 * r_i * r_i);
    let (r_r, inv) = match j {
        None => (r_i, inv_i),
        Some((m_j, i_j)) => {
            let r_j = g.lever_j.length();
            (r_i * r_j / (r_i + r_j), inv_i + 1.0 / (i_j + m_j * r_j * r_j))
        }
    };
    let e_n = c.springs.normal;
    rr.advance(&mut c.springs.rolling, dtheta, dt, k_n, e_n, r_r, 1.0 / inv)
}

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
/// then its walls. Below the [`ParallelThreshold`] one pass over the
/// owners adds each contact to both particles. Above it, the owners are
/// split in chunks of [`crate::parallel::CHUNK`] (by particle index, whatever the
/// number of threads): each chunk first lists the partner shares that
/// fall beyond it (spills), then each chunk sums its own particles from
/// the earlier chunks' spills and its own owners, on its own thread. Both
/// paths add the same terms in the same order: the sums are bitwise the
/// same for any thread count. (The parallel path needs the owners in index
/// order, as spawned; a world whose query order differs sums serially.)
#[allow(clippy::too_many_arguments)]
pub fn accumulate_contact_forces(
    bodies: Res<BodySnapshot>,
    threshold: Res<ParallelThreshold>,
    mut acc: ResMut<ForceAccumulator>,
    mut diagnostics: ResMut<Diagnostics>,
    mut scratch: Local<SumScratch>,
    owners: Query<(&ParticleIndex, &ParticleContacts, &WallContacts)>,
    mut forces: Query<(&ParticleIndex, &mut Force)>,
) {
    let acc = &mut acc.bypass_change_detection().0;
    let n = forces.iter().len();
    let parallel = owners.iter().len() >= threshold.0
        && owners.iter().len() == n
        && owners.iter().enumerate().all(|(k, (i, _, _))| i.0 as usize == k);
    let tally = if parallel {
        let items: Vec<(&ParticleContacts, &WallContacts)> = owners.iter().map(|(_, p, w)| (p, w)).collect();
        parallel_sums(acc, &mut scratch, &items, &bodies)
    } else {
        serial_sums(acc, n, &owners, &bodies)
    };
    tally.write(diagnostics.bypass_change_detection());
    for (i, mut f) in &mut forces {
        let (force, moment) = acc[i.0 as usize];
        let f = f.bypass_change_detection();
        f.force = force;
        f.moment = moment;
    }
}

/// The sums on the calling thread: one pass over the owners in query
/// order, tallied chunk by chunk as the parallel path does.
fn serial_sums(
    acc: &mut Vec<Sum>,
    n: usize,
    owners: &Query<(&ParticleIndex, &ParticleContacts, &WallContacts)>,
    bodies: &BodySnapshot,
) -> ContactTally {
    acc.clear();
    acc.resize(n, (DVec2::ZERO, 0.0));
    let (mut total, mut chunk) = (ContactTally::default(), ContactTally::default());
    for (k, (i, pc, wc)) in owners.iter().enumerate() {
        if k > 0 && k % SUM_CHUNK == 0 {
            total.merge(&chunk);
            chunk = ContactTally::default();
        }
        add_owner(acc, 0, i.0 as usize, &pc.0, &wc.0);
        chunk.owner(i.0, &pc.0, &wc.0, bodies);
    }
    total.merge(&chunk);
    total
}

/// The sums split over threads by chunks of owners (see
/// [`accumulate_contact_forces`]); `items[k]` are particle `k`'s contacts.
fn parallel_sums(
    acc: &mut Vec<Sum>,
    scratch: &mut SumScratch,
    items: &[(&ParticleContacts, &WallContacts)],
    bodies: &BodySnapshot,
) -> ContactTally {
    let n = items.len();
    let chunks = n.div_ceil(SUM_CHUNK);
    let range = |c: usize| c * SUM_CHUNK..((c + 1) * SUM_CHUNK).min(n);
    scratch.spills.resize_with(chunks, Default::default);
    scratch.tallies.resize(chunks, ContactTally::default());
    // The partner shares beyond each chunk, in owner order; an owner's
    // partners are sorted, so its last one says whether it has any.
    scratch
        .spills
        .par_iter_mut()
        .enumerate()
        .for_each(|(c, (spill, reach))| {
            spill.clear();
            *reach = 0;
            let end = range(c).end;
            for (pc, _) in &items[range(c)] {
                if pc.0.last().is_none_or(|l| (l.partner as usize) < end) {
                    continue;
                }
                for s in pc.0.iter().filter(|s| s.partner as usize >= end) {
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
        .enumerate()
        .for_each(|(c, (out, tally))| {
            let r = range(c);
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
            for (i, (pc, wc)) in r.clone().zip(&items[r.clone()]) {
                add_owner(out, r.start, i, &pc.0, &wc.0);
                tally.owner(i as u32, &pc.0, &wc.0, bodies);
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
