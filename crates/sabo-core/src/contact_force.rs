//! The contact law applied at one contact (docs/physics.md sections 3-4):
//! the relative displacement at the contact point, the first step's spring
//! load, the law's context (materials, stiffness, damping mass) and the
//! rolling moment, called by the fused contacts pass ([`crate::contacts`])
//! as each pair's geometry is found. The sums per particle are
//! [`crate::force_sums`].

use std::sync::atomic::{AtomicU64, Ordering};

use glam::DVec2;
use sabo_geom::{ContactGeometry, cross, perp};

use crate::law::{ClampCount, Side, advance_springs};
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::{ContactDetail, ContactState};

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
    /// Each material's compliance factor, [`crate::Material::compliance`],
    /// computed once per step (eq. 19 reads two per contact).
    pub compliance: &'a [f64],
    /// The friction coefficient of each pair of materials, `min(mu_i,
    /// mu_j)` (eq. 18), at `i * materials.len() + j`, computed once per
    /// step.
    pub pair_friction: &'a [f64],
    /// The law's [`crate::ContactLaw::shear_damping_factor`], `sqrt(s)`,
    /// taken once per system run (eq. 19's dashpots need it at every
    /// contact and step).
    pub shear_damping: f64,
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
    #[expect(
        clippy::too_many_arguments,
        reason = "the contact, both bodies' materials, masses and inertias, and the step's displacements: each a separate number of the hot loop, not worth a struct"
    )]
    fn apply(
        &self,
        (c, detail): (&mut ContactState, &mut ContactDetail),
        g: &impl ContactGeometry,
        du: DVec2,
        (mat_i, mat_j): (usize, usize),
        radius_j: f64,
        m_i: f64,
        m_j: Option<f64>,
        dtheta: f64,
        i_i: f64,
        i_j: f64,
    ) {
        // A constant stiffness reads neither the width nor the materials'
        // compliances; eq. 19's clamps are counted as they are found.
        let k_n = match self.law.stiffness {
            crate::Stiffness::Constant { normal } => normal,
            crate::Stiffness::Paper => {
                let (k_n, clamps) = self.law.normal_stiffness(
                    g.width(),
                    Side {
                        compliance: self.compliance[mat_i],
                        curvature_radius: g.curvature_radius_i(),
                    },
                    Side {
                        compliance: self.compliance[mat_j],
                        curvature_radius: radius_j,
                    },
                    self.thickness,
                );
                self.count(clamps);
                k_n
            }
        };
        let k_s = self.law.shear_ratio * k_n;
        // Under a constant stiffness the dashpots depend only on the pair:
        // computed once per contact (the sqrt and the reduced mass's
        // division were a third of this function's time). Under eq. 19's
        // stiffness the damping mass is the pair's, computed once too.
        let (eta_n, eta_s) = match (self.law.stiffness, c.damping.get()) {
            (crate::Stiffness::Constant { .. }, Some(eta)) => eta,
            (crate::Stiffness::Constant { .. }, None) => {
                let eta = self.law.damping(k_n, m_i, m_j);
                c.damping.0 = [eta.0, eta.1];
                eta
            }
            (crate::Stiffness::Paper, Some((m, _))) => self.law.damping_of_mass_with(k_n, m, self.shear_damping),
            (crate::Stiffness::Paper, None) => {
                let m = self.law.damping_mass_of(m_i, m_j);
                c.damping.0 = [m, 0.0];
                self.law.damping_of_mass_with(k_n, m, self.shear_damping)
            }
        };
        let mu = self.pair_friction[mat_i * self.materials.len() + mat_j];
        let (normal, tangent) = (g.normal(), g.tangent());
        let (du_n, du_s) = (du.dot(normal), du.dot(tangent));
        let f = advance_springs(
            &mut c.springs,
            self.law.tension,
            du_n,
            du_s,
            first_step_fraction(c.age, du_n, g.overlap()),
            self.dt,
            k_n,
            k_s,
            eta_n,
            eta_s,
            mu,
        );
        let force = -(normal * f.normal) - tangent * f.shear;
        let (mut moment_i, mut moment_j) = (cross(g.lever_i(), force), cross(g.lever_j(), -force));
        if let Some(rr) = self.rolling {
            let m_r = rolling_moment(&rr, c, g, dtheta, self.dt, k_n, (m_i, i_i), m_j.map(|m| (m, i_j)));
            moment_i += m_r;
            moment_j -= m_r;
        }
        c.set_force(f, force, moment_i, moment_j, detail);
    }

    /// The law at the contact `c` of owner `i` with particle `c.partner`,
    /// of geometry `g`; the report's forces go to `detail`.
    pub(crate) fn particle_pair(
        &self,
        i: usize,
        c: &mut ContactState,
        detail: &mut ContactDetail,
        g: &impl ContactGeometry,
    ) {
        let b = self.bodies;
        let j = c.partner as usize;
        let (bi, bj) = (&b.body[i], &b.body[j]);
        let (di, dj) = (bi.displacement, bj.displacement);
        let du = contact_displacement(di.linear, di.angular, g.lever_i(), dj.linear, dj.angular, g.lever_j());
        let mats = (bi.material.0 as usize, bj.material.0 as usize);
        let (i_i, i_j) = if self.rolling.is_some() {
            (inertia(b, i), inertia(b, j))
        } else {
            (0.0, 0.0)
        };
        self.apply(
            (c, detail),
            g,
            du,
            mats,
            g.curvature_radius_j(),
            bi.mass,
            Some(bj.mass),
            di.angular - dj.angular,
            i_i,
            i_j,
        );
    }

    /// The law at the contact `c` of particle `i` with wall `c.partner`, of
    /// geometry `g`; the report's forces go to `detail`.
    pub(crate) fn wall(&self, i: usize, c: &mut ContactState, detail: &mut ContactDetail, g: &impl ContactGeometry) {
        let b = self.bodies;
        let w = &self.walls.0[c.partner as usize];
        let bi = &b.body[i];
        let di = bi.displacement;
        let du = contact_displacement(di.linear, di.angular, g.lever_i(), w.displacement, 0.0, DVec2::ZERO);
        let mats = (bi.material.0 as usize, w.material.0 as usize);
        let radius_w = w.effective_length.unwrap_or(g.curvature_radius_i());
        let i_i = if self.rolling.is_some() { inertia(b, i) } else { 0.0 };
        self.apply((c, detail), g, du, mats, radius_w, bi.mass, None, di.angular, i_i, 0.0);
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
    b.body[i].mass * (e.a * e.a + e.b * e.b) / 4.0
}

/// The rolling resistance moment on the owner of contact `c` (geometry
/// `g`, relative rotation `dtheta`, stiffness `k_n`), advancing its rolling
/// spring: the rolling radius `R_r = r_i r_j / (r_i + r_j)` from the lever
/// arms `r_k = |lever_k|` (`r_i` at a wall) and the equivalent inertia
/// `I_r` of [`crate::RollingResistance`]; `i` and `j` are `(mass, inertia)`
/// of owner and partner (`None`: a wall).
#[expect(
    clippy::too_many_arguments,
    reason = "the rolling law's inputs at one contact, as the equations name them"
)]
fn rolling_moment(
    rr: &crate::RollingResistance,
    c: &mut ContactState,
    g: &impl ContactGeometry,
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
    let r_i = g.lever_i().length();
    let inv_i = 1.0 / (i.1 + i.0 * r_i * r_i);
    let (r_r, inv) = match j {
        None => (r_i, inv_i),
        Some((m_j, i_j)) => {
            let r_j = g.lever_j().length();
            (r_i * r_j / (r_i + r_j), inv_i + 1.0 / (i_j + m_j * r_j * r_j))
        }
    };
    let e_n = c.springs.normal;
    rr.advance(&mut c.springs.rolling, dtheta, dt, k_n, e_n, r_r, 1.0 / inv)
}
