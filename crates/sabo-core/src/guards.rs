//! Numerical guards: a run that goes numerically wrong stops with a
//! diagnostic instead of producing garbage that looks valid (issue 9).
//!
//! Four guards, checked at the end of every step in the Gather set from
//! sums the step computes anyway (no extra pass over the particles unless
//! one trips, when a second pass names the particles):
//!
//! - non-finite state: a NaN or infinity in any particle's position,
//!   velocity or force (the step's kinetic energy, potential energy and
//!   unbalanced-force sums are non-finite exactly then);
//! - overlap: a contact deeper than [`GuardLimits::max_overlap_ratio`] of
//!   the semi-minor axis `b` of the smaller body (the narrow phase measures
//!   every overlap; see [`crate::Diagnostics::max_overlap_ratio`]);
//! - leaving the frame: a particle centre outside the bounding box of the
//!   walls widened by [`GuardLimits::frame_margin`] times the box's larger
//!   side;
//! - energy growing without bound: energy balance bounds the kinetic
//!   energy by what has been released or put in since the start, `KE <=
//!   (KE_0 + PE_0) - PE + W` (springs store energy, damping and friction
//!   only take it away), `W` the work of the boundary loads (the part of
//!   each particle's force that is neither contacts nor gravity, times its
//!   displacement) and of the moving walls (each wall contact's force times
//!   the wall's displacement), summed step by step; the guard trips when
//!   `KE > f (max(KE_0 + PE_0 - PE + W, 0) + E_ref)` with `f` =
//!   [`GuardLimits::energy_growth`] and `E_ref = sum m |g| d` the rest
//!   criterion's reference energy (room for the elastic energy of initial
//!   overlaps and the scheme's own energy error).
//!
//! A tripped guard ends the run with [`crate::RunEnd::Diverged`] and puts a
//! [`GuardTrip`] in [`crate::Diagnostics::guard`]: the step, the time, the
//! particles and the likely cause.

use bevy_ecs::prelude::*;
use glam::DVec2;

use crate::{Displacement, Force, MassProperties, ParticleId, Pose, Shape, Velocity};

/// Fraction of the critical time step `2 sqrt(m_min / k_max)` above which a
/// warning is raised. With the paper's over-critical damping (`zeta =
/// sqrt 2` between equal particles) the explicit scheme's stability limit
/// drops to about 0.32 of the undamped one; 0.2 leaves a margin below it.
pub const DT_WARN_FRACTION: f64 = 0.2;

/// Default [`GuardLimits::max_overlap_ratio`]: half the semi-minor axis. A
/// resolved run stays at a few percent of it (Example 1: 4%); at half
/// of it the overlap is no longer the small-deformation contact of eq. 19
/// and ellipses start to reach the containment and crossing cases.
pub(crate) const DEFAULT_MAX_OVERLAP_RATIO: f64 = 0.5;

/// Default [`GuardLimits::frame_margin`]: half the frame's larger side
/// beyond the walls' bounding box (an open top lets particles bounce up).
pub(crate) const DEFAULT_FRAME_MARGIN: f64 = 0.5;

/// Default [`GuardLimits::energy_growth`]: ten times the energy balance.
pub(crate) const DEFAULT_ENERGY_GROWTH: f64 = 10.0;

/// Particles listed by name in a diagnostic (the count is given in full).
pub(crate) const LISTED_PARTICLES: usize = 10;

/// The guards' thresholds; `None` turns a guard off (the non-finite guard
/// is always on).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GuardLimits {
    /// Largest overlap depth as a fraction of the semi-minor axis `b` of
    /// the smaller body in the contact.
    pub max_overlap_ratio: Option<f64>,
    /// Margin beyond the walls' bounding box, as a fraction of its larger
    /// side; without walls the guard is off.
    pub frame_margin: Option<f64>,
    /// The factor `f` of the energy bound (module docs).
    pub energy_growth: Option<f64>,
}

impl Default for GuardLimits {
    fn default() -> Self {
        Self {
            max_overlap_ratio: Some(DEFAULT_MAX_OVERLAP_RATIO),
            frame_margin: Some(DEFAULT_FRAME_MARGIN),
            energy_growth: Some(DEFAULT_ENERGY_GROWTH),
        }
    }
}

/// The guards: their limits and what they remember.
#[derive(Resource, Clone, Debug, PartialEq, Default)]
pub struct Guards {
    /// The thresholds.
    pub limits: GuardLimits,
    /// The critical time step `2 sqrt(m_min / k_max)` (s), set before the
    /// first step, for the diagnostics.
    pub critical_time_step: f64,
    /// `KE_0 + PE_0` (J) and the particle count it was taken with; taken
    /// anew (and the work `W` zeroed) when the count changes (particles
    /// added or removed).
    pub energy_baseline: Option<(f64, usize)>,
    /// `W`: the work of boundary loads and moving walls since the baseline
    /// (J).
    pub external_work: f64,
}

/// Which guard tripped.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GuardKind {
    /// A NaN or infinity in a particle's position, velocity or force.
    NonFinite,
    /// A contact deeper than the overlap limit.
    Overlap,
    /// A particle outside the frame.
    LeftFrame,
    /// Kinetic energy beyond the energy bound.
    EnergyGrowth,
}

impl GuardKind {
    /// A short name (`non_finite`, `overlap`, `left_frame`,
    /// `energy_growth`).
    pub fn name(&self) -> &'static str {
        match self {
            Self::NonFinite => "non_finite",
            Self::Overlap => "overlap",
            Self::LeftFrame => "left_frame",
            Self::EnergyGrowth => "energy_growth",
        }
    }
}

/// What a tripped guard found.
#[derive(Clone, Debug, PartialEq)]
pub struct GuardTrip {
    /// Which guard.
    pub kind: GuardKind,
    /// The step in which it tripped (steps counted from 1).
    pub step: u64,
    /// Simulated time at the end of that step (s).
    pub time: f64,
    /// The particles concerned, by id (at most `LISTED_PARTICLES`).
    pub particles: Vec<u32>,
    /// How many particles are concerned in all.
    pub particle_count: usize,
    /// The measured value (overlap ratio, distance outside the box (m),
    /// kinetic energy (J); NaN for a non-finite state).
    pub value: f64,
    /// The limit it passed.
    pub limit: f64,
    /// The diagnostic in words: what, where, the likely cause.
    pub message: String,
}

/// The deepest contact of a step, for the overlap guard.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct OverlapContact {
    /// The owner particle: its index while the contacts pass folds the
    /// tally, its id ([`crate::ParticleId`]) once written to
    /// [`crate::Diagnostics`].
    pub owner: u32,
    /// The partner: a particle (index, then id, as the owner), or a wall
    /// when `wall` is set.
    pub partner: u32,
    /// True for a particle-wall contact.
    pub wall: bool,
}

/// The sums of one step's pass over the particles that the guards read.
#[derive(Clone, Copy, Debug)]
pub struct StepSums {
    /// Kinetic energy (J).
    pub kinetic: f64,
    /// Potential energy (J).
    pub potential: f64,
    /// Rest reference energy `sum m |g| d` (J).
    pub reference: f64,
    /// Unbalanced force `sum |F_i|` (N).
    pub unbalanced: f64,
    /// Lower-left and upper-right corners of the particle centres.
    pub lo: DVec2,
    /// See `lo`.
    pub hi: DVec2,
    /// Particles summed.
    pub count: usize,
}

impl StepSums {
    /// Zero sums, an empty box.
    pub fn new() -> Self {
        Self {
            kinetic: 0.0,
            potential: 0.0,
            reference: 0.0,
            unbalanced: 0.0,
            lo: DVec2::splat(f64::INFINITY),
            hi: DVec2::splat(f64::NEG_INFINITY),
            count: 0,
        }
    }
}

impl Default for StepSums {
    fn default() -> Self {
        Self::new()
    }
}

/// The step's sums over the particles, taken by the integration as it
/// moves each particle (its state after the move, in query order) and
/// read by the `Gather` set: no second pass over the particles.
#[derive(Resource, Clone, Copy, Debug, Default)]
pub struct StepTotals {
    /// Energies, unbalanced force and the particles' box.
    pub sums: StepSums,
    /// Total weight `sum m |g|` of the free particles (N).
    pub weight: f64,
    /// Work of the boundary loads on the particles this step (J): the
    /// force less the contacts' and the weight, times the displacement.
    pub load_work: f64,
}

impl StepTotals {
    /// Adds one particle after its move: `contact` is its contact force
    /// and moment of the step, `prescribed` true when its motion is
    /// prescribed (then only its position counts: its reaction is no
    /// unbalanced force, its weight is not the fill's, its energy not the
    /// free particles'; docs/physics.md section 5, "Prescribed motion").
    #[expect(
        clippy::too_many_arguments,
        reason = "one particle's state after the move, each a separate component of the integration's query"
    )]
    #[inline]
    pub(crate) fn add(
        &mut self,
        g: DVec2,
        prescribed: bool,
        (contact_force, contact_moment): (DVec2, f64),
        m: &MassProperties,
        v: &Velocity,
        pose: &Pose,
        shape: &Shape,
        f: &Force,
        disp: &Displacement,
    ) {
        let sums = &mut self.sums;
        if prescribed {
            sums.lo = sums.lo.min(pose.position);
            sums.hi = sums.hi.max(pose.position);
            sums.count += 1;
            return;
        }
        self.load_work +=
            (f.force - contact_force - g * m.mass).dot(disp.linear) + (f.moment - contact_moment) * disp.angular;
        sums.kinetic += 0.5 * (m.mass * v.linear.length_squared() + m.inertia * v.angular * v.angular);
        sums.potential -= m.mass * g.dot(pose.position);
        sums.reference += m.mass * g.length() * 2.0 * shape.b.min(shape.a);
        sums.unbalanced += f.force.length();
        sums.lo = sums.lo.min(pose.position);
        sums.hi = sums.hi.max(pose.position);
        sums.count += 1;
        self.weight += m.mass * g.length();
    }

    /// The totals of the parts `parts` (each the sums of one chunk of
    /// particles), added in the order given: the first part as it is,
    /// then each next one term by term; the box's bounds by min and max.
    pub(crate) fn sum_in_order(parts: impl IntoIterator<Item = Self>) -> Self {
        parts
            .into_iter()
            .reduce(|mut t, p| {
                let (s, q) = (&mut t.sums, &p.sums);
                s.kinetic += q.kinetic;
                s.potential += q.potential;
                s.reference += q.reference;
                s.unbalanced += q.unbalanced;
                s.lo = s.lo.min(q.lo);
                s.hi = s.hi.max(q.hi);
                s.count += q.count;
                t.weight += p.weight;
                t.load_work += p.load_work;
                t
            })
            .unwrap_or_default()
    }
}

/// The particle data the guards read (the Gather pass's query).
pub(crate) type GuardParticles<'w, 's> = Query<
    'w,
    's,
    (
        &'static ParticleId,
        &'static MassProperties,
        &'static Velocity,
        &'static Pose,
        &'static Shape,
        &'static Force,
        &'static Displacement,
    ),
>;

/// The facts of the step a check needs besides the sums.
#[derive(Clone, Copy, Debug)]
pub struct StepFacts {
    /// Steps taken, this one included.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// The time step (s).
    pub dt: f64,
    /// The walls' bounding box, if there are walls.
    pub frame: Option<(DVec2, DVec2)>,
    /// The step's deepest contact and its overlap ratio.
    pub deepest: Option<(OverlapContact, f64)>,
}

/// The likely cause as far as the time step goes.
fn dt_cause(dt: f64, critical: f64) -> String {
    let ratio = dt / critical;
    // Three decimals where they show the ratio, else two digits of it.
    let r = if ratio >= 0.01 {
        format!("{ratio:.3}")
    } else {
        format!("{ratio:.1e}")
    };
    if ratio > DT_WARN_FRACTION {
        format!(
            "dt = {dt:.3e} s is {r} of the critical step {critical:.3e} s (stable up to about {}): \
             dt is too large for the stiffness, reduce `time.dt`",
            DT_WARN_FRACTION
        )
    } else {
        format!(
            "dt = {dt:.3e} s is {r} of the critical step {critical:.3e} s, inside the stable range: not \
             the time step"
        )
    }
}

fn listed(particles: &[u32], count: usize) -> String {
    let list: Vec<String> = particles.iter().map(u32::to_string).collect();
    if count > particles.len() {
        format!("particles {} and {} more", list.join(", "), count - particles.len())
    } else if count == 1 {
        format!("particle {}", list.join(", "))
    } else {
        format!("particles {}", list.join(", "))
    }
}

/// The particles (by id, sorted) for which `bad` holds, the first
/// [`LISTED_PARTICLES`] and the count.
fn find(
    particles: &GuardParticles,
    bad: impl Fn(&MassProperties, &Velocity, &Pose, &Force) -> bool,
) -> (Vec<u32>, usize) {
    let mut all: Vec<u32> = particles
        .iter()
        .filter(|(_, m, v, p, _, f, _)| bad(m, v, p, f))
        .map(|(i, ..)| i.0)
        .collect();
    all.sort_unstable();
    let count = all.len();
    all.truncate(LISTED_PARTICLES);
    (all, count)
}

impl Guards {
    /// Checks the step; returns the first guard that trips, in the order
    /// non-finite, overlap, frame, energy.
    pub fn check(&mut self, sums: &StepSums, facts: &StepFacts, particles: &GuardParticles) -> Option<GuardTrip> {
        // The message is made only when a guard trips: nothing is
        // formatted (or allocated) on a step that passes.
        let critical = self.critical_time_step;
        let trip = |kind, (particles, particle_count): (Vec<u32>, usize), value, limit, what: String| GuardTrip {
            kind,
            step: facts.step,
            time: facts.time,
            message: format!(
                "step {} (t = {:.6} s): {what}; concerned: {}. Likely cause: {}",
                facts.step,
                facts.time,
                listed(&particles, particle_count),
                dt_cause(facts.dt, critical)
            ),
            particles,
            particle_count,
            value,
            limit,
        };
        if !(sums.kinetic.is_finite() && sums.potential.is_finite() && sums.unbalanced.is_finite()) {
            let found = find(particles, |_, v, p, f| {
                !(p.position.is_finite()
                    && p.angle.is_finite()
                    && v.linear.is_finite()
                    && v.angular.is_finite()
                    && f.force.is_finite()
                    && f.moment.is_finite())
            });
            return Some(trip(
                GuardKind::NonFinite,
                found,
                f64::NAN,
                f64::NAN,
                "the state stopped being finite (NaN or infinity in the position, velocity or force; \
                 or a load or user system wrote one)"
                    .into(),
            ));
        }
        if let (Some(limit), Some((c, ratio))) = (self.limits.max_overlap_ratio, facts.deepest)
            && ratio > limit
        {
            let (who, what) = if c.wall {
                (vec![c.owner], format!("particle {} and wall {}", c.owner, c.partner))
            } else {
                (
                    vec![c.owner, c.partner],
                    format!("particles {} and {}", c.owner, c.partner),
                )
            };
            let n = who.len();
            return Some(trip(
                GuardKind::Overlap,
                (who, n),
                ratio,
                limit,
                format!(
                    "the overlap of {what} is {ratio:.3} of the smaller semi-minor axis, above the limit {limit} \
                     (`guards.max_overlap_ratio`); too deep for the contact law (a dt too large for the \
                     stiffness, or an impact or load too fast for it)"
                ),
            ));
        }
        if let (Some(margin), Some((lo, hi))) = (self.limits.frame_margin, facts.frame) {
            let m = margin * (hi - lo).max_element();
            let (lo, hi) = (lo - DVec2::splat(m), hi + DVec2::splat(m));
            if sums.count > 0 && (sums.lo.cmplt(lo).any() || sums.hi.cmpgt(hi).any()) {
                let outside = |p: DVec2| (lo - p).max(p - hi).max_element();
                let found = find(particles, |_, _, p, _| outside(p.position) > 0.0);
                let distance = (lo - sums.lo).max(sums.hi - hi).max_element();
                return Some(trip(
                    GuardKind::LeftFrame,
                    found,
                    distance,
                    m,
                    format!(
                        "a particle left the frame: {distance:.3e} m outside the walls' bounding box \
                         ({:?} to {:?} with the margin {m:.3e} m, `guards.frame_margin`); it went through a wall \
                         (too fast to be stopped within one step) or through a gap in the frame",
                        lo.to_array(),
                        hi.to_array()
                    ),
                ));
            }
        }
        if let Some(f) = self.limits.energy_growth {
            let energy = sums.kinetic + sums.potential;
            let base = match self.energy_baseline {
                Some((e, n)) if n == sums.count => e,
                _ => {
                    self.energy_baseline = Some((energy, sums.count));
                    self.external_work = 0.0;
                    energy
                }
            };
            let bound = f * ((base - sums.potential + self.external_work).max(0.0) + sums.reference);
            if sums.kinetic > bound {
                let found = fastest(particles);
                return Some(trip(
                    GuardKind::EnergyGrowth,
                    found,
                    sums.kinetic,
                    bound,
                    format!(
                        "the kinetic energy {:.3e} J grew past {f} x (energy released and work done since the \
                         start + the reference energy) = {bound:.3e} J (`guards.energy_growth`): the integration is unstable; \
                         the particles with the most kinetic energy are listed",
                        sums.kinetic
                    ),
                ));
            }
        }
        None
    }
}

/// The [`LISTED_PARTICLES`] particles of largest kinetic energy, largest
/// first, and the particle count.
fn fastest(particles: &GuardParticles) -> (Vec<u32>, usize) {
    let mut all: Vec<(f64, u32)> = particles
        .iter()
        .map(|(i, m, v, ..)| {
            (
                0.5 * (m.mass * v.linear.length_squared() + m.inertia * v.angular * v.angular),
                i.0,
            )
        })
        .collect();
    let count = all.len();
    all.sort_unstable_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(&b.1)));
    (
        all.iter().take(LISTED_PARTICLES).map(|p| p.1).collect(),
        count.min(LISTED_PARTICLES),
    )
}
