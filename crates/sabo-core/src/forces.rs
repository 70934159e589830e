//! Forces: the contact law at a contact (PHYSICS.md section 4), applied by
//! the fused contacts pass ([`crate::contacts`]) as each pair's geometry is
//! found; the sum per particle in a fixed order, and gravity (DESIGN.md
//! "The step", 3).

use std::sync::atomic::{AtomicU64, Ordering};

use bevy_ecs::prelude::*;
use glam::DVec2;
use sabo_geom::{Contact, ContactKind, cross, perp};

use crate::guards::OverlapContact;
use crate::law::{ClampCount, Side, advance_springs};
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{ContactState, Diagnostics, Force, Gravity, MassProperties, ParticleContacts, ParticleIndex, WallContacts};

/// The displacement increment at the contact point of the owner relative to
/// the partner's, `du = (dx_i + dphi_i perp(r_i)) - (dx_j + dphi_j perp(r_j))`
/// (PHYSICS.md section 3, eqs. 12-13 in vector form).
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
    /// `cross(r_i, F_i)`, `cross(r_j, -F_i)` (PHYSICS.md section 4).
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
        c.set_force(f, force, cross(g.lever_i, force), cross(g.lever_j, -force));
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
        self.apply(c, g, du, mat_i, mat_j, g.curvature_radius_j, b.mass[i], Some(b.mass[j]));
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
        self.apply(c, g, du, mat_i, mat_w, radius_w, b.mass[i], None);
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

/// Per-particle sums of contact forces and moments, indexed by particle.
#[derive(Resource, Clone, Debug, Default)]
pub struct ForceAccumulator(pub Vec<(DVec2, f64)>);

/// Sums the contact forces onto the particles in a fixed order (owners in
/// query order, each owner's contacts by partner), never by racing threads:
/// the totals are bitwise the same for any thread count. Writes
/// [`Force`] (overwriting last step's) and counts contacts for the
/// diagnostics.
pub fn accumulate_contact_forces(
    bodies: Res<BodySnapshot>,
    mut acc: ResMut<ForceAccumulator>,
    mut diagnostics: ResMut<Diagnostics>,
    owners: Query<(&ParticleIndex, &ParticleContacts, &WallContacts)>,
    mut forces: Query<(&ParticleIndex, &mut Force)>,
) {
    let acc = &mut acc.bypass_change_detection().0;
    acc.clear();
    acc.resize(forces.iter().len(), (DVec2::ZERO, 0.0));
    let d = diagnostics.bypass_change_detection();
    let (mut pp, mut pw, mut slipping, mut abnormal) = (0usize, 0usize, 0usize, 0u64);
    let mut max_overlap: f64 = 0.0;
    // The deepest contact relative to the smaller semi-minor axis, for the
    // overlap guard: compared by multiplication, divided once at the end.
    let (mut deepest, mut deepest_overlap, mut deepest_size) = (None, 0.0, 1.0);
    for (i, pc, wc) in &owners {
        let owner = i.0;
        let i = i.0 as usize;
        let b_i = bodies.ellipse[i].b.min(bodies.ellipse[i].a);
        for c in &pc.0 {
            let j = c.partner as usize;
            acc[i].0 += c.force_on_owner;
            acc[i].1 += c.moment_on_owner;
            acc[j].0 -= c.force_on_owner;
            acc[j].1 += c.moment_on_partner;
        }
        for c in &wc.0 {
            acc[i].0 += c.force_on_owner;
            acc[i].1 += c.moment_on_owner;
        }
        for (k, c) in pc.0.iter().chain(&wc.0).enumerate() {
            slipping += usize::from(c.slipping);
            abnormal += u64::from(c.kind != ContactKind::Lens);
            let overlap = c.overlap;
            max_overlap = max_overlap.max(overlap);
            let wall = k >= pc.0.len();
            let size = if wall {
                b_i
            } else {
                let e = &bodies.ellipse[c.partner as usize];
                b_i.min(e.b.min(e.a))
            };
            if overlap * deepest_size > deepest_overlap * size {
                (deepest_overlap, deepest_size) = (overlap, size);
                deepest = Some(OverlapContact {
                    owner,
                    partner: c.partner,
                    wall,
                });
            }
        }
        pp += pc.0.len();
        pw += wc.0.len();
    }
    d.particle_contacts = pp;
    d.wall_contacts = pw;
    d.slipping_contacts = slipping;
    d.abnormal_contacts += abnormal;
    d.max_overlap = max_overlap;
    d.max_overlap_ratio = deepest_overlap / deepest_size;
    d.max_overlap_contact = deepest;
    for (i, mut f) in &mut forces {
        let (force, moment) = acc[i.0 as usize];
        let f = f.bypass_change_detection();
        f.force = force;
        f.moment = moment;
    }
}

/// Adds the weight `m g` to every particle, once (PHYSICS.md section 5).
pub fn apply_gravity(gravity: Res<Gravity>, mut q: Query<(&MassProperties, &mut Force)>) {
    let g = gravity.0;
    for (m, mut f) in &mut q {
        f.bypass_change_detection().force += g * m.mass;
    }
}
