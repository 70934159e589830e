//! ECS components: particles, walls and their contacts (docs/physics.md
//! sections 1-5).
//!
//! A particle is an entity with [`ParticleId`], [`ParticleIndex`], [`Shape`], [`Pose`],
//! [`Velocity`], [`Displacement`], [`MassProperties`],
//! [`crate::MaterialId`] and [`Force`]. A wall is an entity with
//! [`WallIndex`], [`WallBody`] and [`WallLoad`].
//!
//! A contact ([`ContactState`]) belongs to the pair's particle with the
//! smaller index (a wall contact to its particle) and lives, with its
//! spring history, while the pair overlaps. The contacts of all owners are
//! kept together in one arena, the [`crate::contact_store::ContactStore`]
//! resource, compressed by owner and sorted by partner, not in a list
//! component per particle: the contacts pass and the force sums then walk
//! them as contiguous runs in index order, no archetype moves when a
//! contact starts or ends, and no per-particle heap list is allocated.

use bevy_ecs::component::Component;
use glam::DVec2;
use sabo_geom::{ContactGeometry, ContactKind, Ellipse, perp};

use crate::law::{ContactForce, SpringState};

/// Dense index of a particle, `0..N`: its slot in the per-step arrays
/// (the [`crate::snapshot::BodySnapshot`], the force sums, the
/// [`crate::contact_store::ContactStore`]). It starts as the spawn order
/// and changes when the world is reordered into band order for memory
/// locality ([`crate::reorder`]), so that particles near in space are near in
/// memory; valid within a step, never a particle's name across steps
/// (that is [`ParticleId`]).
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[component(summary_tick)]
pub struct ParticleIndex(pub u32);

/// A particle's stable number, `0..N` in spawn order (the order of the
/// scenario's particles): the name every output, checkpoint, prescribed
/// motion and diagnostic uses. Reordering ([`crate::reorder`]) changes a
/// particle's [`ParticleIndex`], never its id; a system that keeps state
/// per particle across steps keys it by id.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct ParticleId(pub u32);

/// A particle's shape: an ellipse of semi-axes `a >= b`, or a circle
/// (`a == b`).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
#[component(summary_tick)]
pub struct Shape {
    /// Semi-major axis `a` (m).
    pub a: f64,
    /// Semi-minor axis `b` (m).
    pub b: f64,
}

impl Shape {
    /// A circle of radius `r`.
    pub fn circle(r: f64) -> Self {
        Self { a: r, b: r }
    }

    /// True for a circle.
    pub fn is_circle(&self) -> bool {
        self.a == self.b
    }

    /// Radius of the bounding circle.
    pub fn bounding_radius(&self) -> f64 {
        self.a.max(self.b)
    }
}

/// Position of the centre and orientation of the major axis.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
#[component(summary_tick)]
pub struct Pose {
    /// Centre (m).
    pub position: DVec2,
    /// Orientation `phi` of the major axis against global X (rad),
    /// accumulated (not wrapped).
    pub angle: f64,
    /// `(cos phi, sin phi)`, kept in step with `angle`.
    pub axis: DVec2,
}

impl Pose {
    /// A pose at `position` with orientation `angle` (rad).
    pub fn new(position: DVec2, angle: f64) -> Self {
        let (s, c) = angle.sin_cos();
        Self {
            position,
            angle,
            axis: DVec2::new(c, s),
        }
    }

    /// The ellipse of `shape` at this pose.
    pub fn ellipse(&self, shape: &Shape) -> Ellipse {
        Ellipse {
            center: self.position,
            a: shape.a,
            b: shape.b,
            axis: self.axis,
        }
    }
}

/// Linear (m/s) and angular (rad/s, counter-clockwise) velocity.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Velocity {
    /// Velocity of the centre (m/s).
    pub linear: DVec2,
    /// Angular velocity (rad/s).
    pub angular: f64,
}

/// The change of position and angle over the last step, `dx_i`, `dphi_i` of
/// eqs. 12-13.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
#[component(summary_tick)]
pub struct Displacement {
    /// Displacement of the centre (m).
    pub linear: DVec2,
    /// Rotation (rad).
    pub angular: f64,
}

/// Mass `m = rho pi a b t` and moment of inertia `I = m (a^2 + b^2) / 4`
/// (docs/physics.md, Conventions).
#[derive(Component, Clone, Copy, Debug, PartialEq)]
#[component(summary_tick)]
pub struct MassProperties {
    /// Mass (kg).
    pub mass: f64,
    /// Moment of inertia about the centre (kg m^2).
    pub inertia: f64,
}

/// Force (N) and moment (N m) on a particle, summed anew each step: contact
/// forces, gravity and boundary loads, in that fixed order.
#[derive(Component, Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Resultant force (N).
    pub force: DVec2,
    /// Resultant moment about the centre (N m), counter-clockwise positive.
    pub moment: f64,
}

/// One particle-particle or particle-wall contact with its history, kept
/// compact (96 bytes): the step reads only what it carries to the next
/// step (partner, age, springs) and writes its results (forces
/// and moments for the sums, overlap and kind for the guards). The report's
/// view ([`ContactDetail`]) lies beside it in the
/// [`crate::contact_store::ContactStore`], and the full geometry of the
/// pair ([`sabo_geom::Contact`]) lives only while the fused contacts pass
/// ([`crate::contacts`]) computes the force from it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ContactState {
    /// The partner: a particle index, or a wall index for wall contacts.
    pub partner: u32,
    /// Steps this contact has lasted.
    pub age: u32,
    /// Accumulated spring forces (eqs. 14, 16).
    pub springs: SpringState,
    /// Force on the owner (N): `-f_n n - f_s t` (docs/physics.md section 4).
    pub force_on_owner: DVec2,
    /// Moment of that force about the owner's centre, `cross(r_i, F_i)`.
    pub moment_on_owner: f64,
    /// Moment of the partner's force `-F_i` about the partner's centre,
    /// `cross(r_j, -F_i)` (zero for a wall).
    pub moment_on_partner: f64,
    /// Overlap depth along the normal (m), [`sabo_geom::Contact::overlap`].
    pub overlap: f64,
    /// What kind of overlap this is.
    pub kind: ContactKind,
    /// True when the Coulomb limit of eq. 18 was reached this step.
    pub slipping: bool,
    /// The pair's damping constants, computed on the contact's first
    /// evaluation and kept (they depend on nothing that changes while the
    /// contact lasts): [`DampingCache`].
    pub damping: DampingCache,
}

/// A contact's damping constants, or none yet: under a constant stiffness
/// the dashpot coefficients `(eta_n, eta_s)` (eq. 19's `eta = 2 zeta
/// sqrt(m k)` with `k` and the masses fixed for the contact's life); under
/// eq. 19's stiffness, which changes every step, the damping mass `m`
/// ([`crate::ContactLaw::damping_mass_of`]) and 0. A cache, not state: it
/// is not checkpointed (a restored contact computes it again, to the same
/// bits) and two caches always compare equal. Negative: not computed yet
/// (a dashpot coefficient and a mass are never negative).
#[derive(Clone, Copy, Debug)]
pub struct DampingCache(pub [f64; 2]);

impl DampingCache {
    /// Not computed yet.
    pub const NONE: Self = Self([-1.0; 2]);

    /// The cached pair of constants, if computed: `(eta_n, eta_s)` or `(m, 0)`.
    #[inline]
    pub fn get(self) -> Option<(f64, f64)> {
        (self.0[0] >= 0.0).then_some((self.0[0], self.0[1]))
    }
}

impl Default for DampingCache {
    fn default() -> Self {
        Self::NONE
    }
}

impl PartialEq for DampingCache {
    fn eq(&self, _: &Self) -> bool {
        true
    }
}

/// The report's view of a contact in the last step: geometry in the
/// owner-as-i convention (normal from the owner towards the partner) and
/// the total normal and shear forces.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ContactDetail {
    /// Contact point: midpoint of the chord `P1 P2` (m).
    pub point: DVec2,
    /// Unit normal `n`, from the owner towards the partner.
    pub normal: DVec2,
    /// Contact width `B = |P1 P2|` (m), used by eq. 19.
    pub width: f64,
    /// `f_n = e_n + d_n` (N), positive pushing the bodies apart.
    pub normal_force: f64,
    /// `f_s = e_s + d_s` (N).
    pub shear_force: f64,
}

impl ContactDetail {
    /// The same detail seen from the partner: the normal (and so the
    /// tangent) reversed; the point, the width and the forces `f_n`, `f_s`
    /// are the pair's, whichever body is called i.
    pub fn seen_from_partner(&self) -> Self {
        Self {
            normal: -self.normal,
            ..*self
        }
    }

    /// The unit tangent `t = (cos omega, sin omega)`: the normal turned by
    /// +90 degrees, exactly as sabo-geom builds the pair (docs/physics.md
    /// section 2).
    pub fn tangent(&self) -> DVec2 {
        perp(self.normal)
    }

    /// The contact angle `omega` (rad, in `(-pi, pi]`), [`sabo_geom::Contact::omega`].
    pub fn omega(&self) -> f64 {
        let t = self.tangent();
        t.y.atan2(t.x)
    }
}

impl ContactState {
    /// A new contact (no history) with partner `partner`; its geometry and
    /// force are set by `ContactState::set_geometry` and the law.
    pub fn new(partner: u32) -> Self {
        Self {
            partner,
            age: 0,
            springs: SpringState::default(),
            force_on_owner: DVec2::ZERO,
            moment_on_owner: 0.0,
            moment_on_partner: 0.0,
            overlap: 0.0,
            kind: ContactKind::Lens,
            slipping: false,
            damping: DampingCache::NONE,
        }
    }

    /// The same contact owned by its partner, whose new partner is
    /// `owner`: the force on the owner reversed, the two moments
    /// exchanged, the rolling spring's moment (on the owner) reversed.
    /// The spring forces `e_n`, `e_s` are unchanged: the normal, the
    /// tangent and the relative displacement all reverse, so their
    /// components along each other do not (docs/physics.md sections 2-4).
    /// Its warm start, which the store keeps beside the record, is the
    /// old owner's: the store marks it cold, and the next query starts
    /// cold. (The force and moments are the last step's results,
    /// which the next contacts pass computes again before anything sums
    /// them; they are turned only so that the record stays true.)
    pub fn seen_from_partner(&self, owner: u32) -> Self {
        Self {
            partner: owner,
            springs: SpringState {
                rolling: -self.springs.rolling,
                ..self.springs
            },
            force_on_owner: -self.force_on_owner,
            moment_on_owner: self.moment_on_partner,
            moment_on_partner: self.moment_on_owner,
            ..*self
        }
    }

    /// Keeps what the step needs of this step's geometry, and in `detail`
    /// what the report needs.
    /// (The warm start goes beside the record, into the store's lists.)
    pub(crate) fn set_geometry(&mut self, g: &impl ContactGeometry, detail: &mut ContactDetail) {
        self.overlap = g.overlap();
        self.kind = g.kind();
        detail.point = g.point();
        detail.normal = g.normal();
        detail.width = g.width();
    }

    /// Keeps the law's result: the Coulomb state, the force on the owner
    /// and the two moments for the sums, and in `detail` the forces for
    /// the report.
    pub(crate) fn set_force(
        &mut self,
        f: ContactForce,
        force_on_owner: DVec2,
        moment_on_owner: f64,
        moment_on_partner: f64,
        detail: &mut ContactDetail,
    ) {
        self.slipping = f.slipping;
        detail.normal_force = f.normal;
        detail.shear_force = f.shear;
        self.force_on_owner = force_on_owner;
        self.moment_on_owner = moment_on_owner;
        self.moment_on_partner = moment_on_partner;
    }
}

/// Dense index of a wall, `0..W` in spawn order.
#[derive(Component, Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct WallIndex(pub u32);

/// A rigid straight wall: the segment, its material and its motion.
#[derive(Component, Clone, Copy, Debug, PartialEq)]
pub struct WallBody {
    /// The segment with its inward normal.
    pub segment: sabo_geom::Wall,
    /// Index of the wall's material in [`crate::Materials`].
    pub material: crate::MaterialId,
    /// Effective length standing for the wall's radius of curvature in eq.
    /// 19 (m); `None`: the particle's own radius of curvature at the
    /// contact, i.e. the wall acts like a mirror image of the particle.
    pub effective_length: Option<f64>,
    /// Prescribed velocity (m/s); zero for a fixed wall.
    pub velocity: DVec2,
    /// Displacement over the last step (m).
    pub displacement: DVec2,
    /// False once the wall is removed (e.g. at a stage start): it touches
    /// no particle and carries no load, but keeps its index.
    pub active: bool,
}

/// The load the fill puts on a wall in the last step (the earth pressure,
/// docs/physics.md section 6).
#[derive(Component, Clone, Debug, Default, PartialEq)]
pub struct WallLoad {
    /// Sum of the contact forces the particles apply to the wall (N).
    pub force: DVec2,
    /// Number of particles touching the wall.
    pub contacts: u32,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contact_record_stays_compact() {
        // The step walks every contact record once: 96 bytes of step state
        // since the warm start (32 bytes, which two circles never use) went
        // beside the record (128 before; 104 before the rolling spring of
        // issue 19, 112 before the damping cache of issue 18); the 56 bytes
        // of report detail lie in their own array since issue 18 (issue 8;
        // the record with the whole geometry was 264).
        assert_eq!(std::mem::size_of::<ContactDetail>(), 56);
        assert_eq!(std::mem::size_of::<sabo_geom::WarmStart>(), 32);
        assert!(
            std::mem::size_of::<ContactState>() <= 96,
            "{}",
            std::mem::size_of::<ContactState>()
        );
    }
}
