//! Forces: the contact law at every contact (PHYSICS.md section 4), the sum
//! per particle in a fixed order, and gravity (DESIGN.md "The step", 3).

use std::sync::atomic::{AtomicU64, Ordering};

use bevy_ecs::prelude::*;
use glam::DVec2;
use sabo_geom::{ContactKind, cross, perp};

use crate::guards::OverlapContact;
use crate::law::{ClampCount, Side, advance_springs};
use crate::parallel::{OwnerQuery, ParallelThreshold, for_each_owner};
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{
    ContactLawParams, ContactState, Diagnostics, Force, Gravity, MassProperties, Materials, ParticleContacts,
    ParticleIndex, Thickness, TimeStep, WallContacts,
};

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
struct LawContext<'a> {
    law: crate::ContactLaw,
    materials: &'a [crate::Material],
    dt: f64,
    thickness: f64,
    long_chord: &'a AtomicU64,
    short_chord: &'a AtomicU64,
}

impl LawContext<'_> {
    /// Applies the contact law to one contact: `du` from the displacements,
    /// stiffness by eq. 19, springs by eqs. 14-18, then the force on the
    /// owner `F_i = -f_n n - f_s t` and the moments `cross(r_i, F_i)`,
    /// `cross(r_j, -F_i)` (PHYSICS.md section 4).
    #[allow(clippy::too_many_arguments)]
    fn apply(
        &self,
        c: &mut ContactState,
        du: DVec2,
        mat_i: &crate::Material,
        mat_j: &crate::Material,
        radius_j: f64,
        m_i: f64,
        m_j: Option<f64>,
    ) -> ClampCount {
        let g = &c.geometry;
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
        c.force = f;
        let force = -(g.normal * f.normal) - g.tangent * f.shear;
        c.force_on_owner = force;
        c.moment_on_owner = cross(g.lever_i, force);
        c.moment_on_partner = cross(g.lever_j, -force);
        clamps
    }

    fn count(&self, clamps: ClampCount) {
        if clamps.long_chord > 0 {
            self.long_chord.fetch_add(clamps.long_chord, Ordering::Relaxed);
        }
        if clamps.short_chord > 0 {
            self.short_chord.fetch_add(clamps.short_chord, Ordering::Relaxed);
        }
    }
}

/// The contact-law system: forces at every particle-particle and
/// particle-wall contact, in parallel over owners above the threshold.
/// Clamp counts are integers, so their sum does not depend on the order.
#[allow(clippy::too_many_arguments)]
pub fn contact_forces(
    bodies: Res<BodySnapshot>,
    walls: Res<WallSnapshot>,
    law: Res<ContactLawParams>,
    materials: Res<Materials>,
    dt: Res<TimeStep>,
    thickness: Res<Thickness>,
    threshold: Res<ParallelThreshold>,
    mut diagnostics: ResMut<Diagnostics>,
    mut owners: OwnerQuery,
) {
    let (long_chord, short_chord) = (AtomicU64::new(0), AtomicU64::new(0));
    let ctx = LawContext {
        law: law.0,
        materials: &materials.0,
        dt: dt.0,
        thickness: thickness.0,
        long_chord: &long_chord,
        short_chord: &short_chord,
    };
    for_each_owner(
        &mut owners,
        threshold.0,
        &mut (),
        || (),
        |_, i, pc, wc| {
            let di = bodies.displacement[i];
            let mat_i = &ctx.materials[bodies.material[i].0 as usize];
            let m_i = bodies.mass[i];
            for c in pc.0.iter_mut() {
                let j = c.partner as usize;
                let dj = bodies.displacement[j];
                let du = contact_displacement(
                    di.linear,
                    di.angular,
                    c.geometry.lever_i,
                    dj.linear,
                    dj.angular,
                    c.geometry.lever_j,
                );
                let mat_j = &ctx.materials[bodies.material[j].0 as usize];
                let clamps = ctx.apply(
                    c,
                    du,
                    mat_i,
                    mat_j,
                    c.geometry.curvature_radius_j,
                    m_i,
                    Some(bodies.mass[j]),
                );
                ctx.count(clamps);
            }
            for c in wc.0.iter_mut() {
                let w = &walls.0[c.partner as usize];
                let du = contact_displacement(
                    di.linear,
                    di.angular,
                    c.geometry.lever_i,
                    w.displacement,
                    0.0,
                    DVec2::ZERO,
                );
                let mat_w = &ctx.materials[w.material.0 as usize];
                let radius_w = w.effective_length.unwrap_or(c.geometry.curvature_radius_i);
                let clamps = ctx.apply(c, du, mat_i, mat_w, radius_w, m_i, None);
                ctx.count(clamps);
            }
        },
    );
    let d = diagnostics.bypass_change_detection();
    d.clamps.long_chord += long_chord.into_inner();
    d.clamps.short_chord += short_chord.into_inner();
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
            slipping += usize::from(c.force.slipping);
            abnormal += u64::from(c.geometry.kind != ContactKind::Lens);
            let overlap = c.geometry.overlap;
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
