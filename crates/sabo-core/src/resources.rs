//! ECS resources: time, gravity, the step, the contact law, materials,
//! run control and diagnostics.

use bevy_ecs::resource::Resource;
use glam::DVec2;

use crate::{ContactLaw, Material};

/// Simulated time and the number of steps taken.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq)]
pub struct SimTime {
    /// Simulated time (s).
    pub time: f64,
    /// Steps taken.
    pub step: u64,
}

/// Gravitational acceleration (m/s^2), applied once per particle as `m g`
/// (eqs. 20-21 as corrected in docs/physics.md section 5).
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct Gravity(pub DVec2);

impl Default for Gravity {
    fn default() -> Self {
        Self(DVec2::new(0.0, -crate::units::STANDARD_GRAVITY))
    }
}

/// The time step `dt` (s).
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct TimeStep(pub f64);

/// Thickness `t` of the 2D slab (m): masses and stiffnesses are per this
/// thickness (docs/physics.md, Conventions).
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct Thickness(pub f64);

/// The contact law in force.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Default)]
pub struct ContactLawParams(pub ContactLaw);

/// Rolling resistance at the contacts ([`crate::RollingResistance`]);
/// `None` (the default, the paper's law): none.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Default)]
pub struct RollingResistanceParams(pub Option<crate::RollingResistance>);

/// Cundall's local non-viscous damping coefficient `alpha` in `[0, 1)`
/// (Cundall 1987, "Distinct element models of rock and soil structure", in
/// Analytical and Computational Methods in Engineering Rock Mechanics,
/// ch. 4; Itasca PFC's "local damping"): each degree of freedom's force
/// in the integration is `F - alpha |F| sign(v)` (docs/physics.md section
/// 5, "Local damping"). A numerical device to reach equilibrium sooner,
/// not physics; 0 (the default): off.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Default)]
pub struct LocalDamping(pub f64);

/// Particles whose motion is prescribed, by particle id
/// ([`crate::ParticleId`]): `Some(v)` moves
/// the particle at the constant velocity `v` whatever the forces on it
/// (zero: a fixed particle); `None` or an id past the end: a free
/// particle. Empty (the default): every particle is free. Set before the
/// run from the scenario ([`crate::Simulation::prescribe_motion`]); it is
/// a setting, not state, so a checkpoint does not carry it.
#[derive(Resource, Clone, Debug, PartialEq, Default)]
pub struct PrescribedMotions(pub Vec<Option<crate::Velocity>>);

impl PrescribedMotions {
    /// The prescribed velocity of particle `id`, if it has one.
    #[inline]
    pub fn get(&self, id: u32) -> Option<crate::Velocity> {
        self.0.get(id as usize).copied().flatten()
    }
}

/// The material table; particles and walls refer to it by
/// [`crate::MaterialId`].
#[derive(Resource, Clone, Debug, PartialEq, Default)]
pub struct Materials(pub Vec<Material>);

/// The time-stepping scheme (docs/physics.md section 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Integrator {
    /// Cundall's explicit scheme, the paper's "Euler's method": velocities
    /// from the new accelerations, then positions from the new velocities.
    #[default]
    SymplecticEuler,
    /// Velocity Verlet (kick-drift-kick). For forces from incremental
    /// springs it moves the particles along the same trajectory as
    /// symplectic Euler (both are the leapfrog), but its velocities are
    /// those at the step times, so kinetic energy and rest detection are
    /// measured without the half-step lag.
    VelocityVerlet,
}

/// The integrator in force.
#[derive(Resource, Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct IntegratorKind(pub Integrator);

/// When a run counts as at rest (docs/physics.md section 5): both
///
/// - the kinetic energy (translation and rotation) is below `energy_ratio`
///   times the reference energy `sum_i m_i |g| d_i` (the work to lift every
///   particle by its own diameter `d_i = 2 b_i`), and
/// - the unbalanced force `sum_i |F_i|` (the resultant on each particle:
///   contacts, weight and loads) is below `force_ratio` times the weight
///   `sum_i m_i |g|` (the "mechanical ratio" of DEM practice),
///
/// hold for `hold_time` seconds, after at least `min_time`. The force
/// condition bounds the conservation checks directly: at rest the wall
/// forces balance the weight to within `force_ratio`. A kinetic-energy
/// threshold alone is met by a fill that still rocks slowly, with the
/// wall forces off the weight by a few tenths of a percent.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RestCriterion {
    /// Threshold on `KE / sum m |g| d`.
    pub energy_ratio: f64,
    /// Threshold on `sum |F_i| / sum m |g|`.
    pub force_ratio: f64,
    /// How long both thresholds must hold (s).
    pub hold_time: f64,
    /// Earliest time at which rest may be declared (s).
    pub min_time: f64,
}

impl Default for RestCriterion {
    fn default() -> Self {
        // energy_ratio 1e-6: a kinetic energy a millionth of the lifting
        // work (for the paper's 7 cm discs a mean speed of about 1.7 mm/s);
        // force_ratio 1e-4: wall forces equal to the weight to 0.01%, ten
        // times inside the 0.1% the checks of docs/physics.md section 6 ask for.
        Self {
            energy_ratio: 1e-6,
            force_ratio: 1e-4,
            hold_time: 0.1,
            min_time: 0.1,
        }
    }
}

/// How a run ends: at rest, or at the time limit.
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct RunControl {
    /// The rest criterion; `None` runs to the time limit.
    pub rest: Option<RestCriterion>,
    /// Simulated-time limit (s).
    pub time_limit: f64,
}

impl Default for RunControl {
    fn default() -> Self {
        Self {
            rest: Some(RestCriterion::default()),
            time_limit: 60.0,
        }
    }
}

/// Set by a load in [`crate::BoundaryLoads`] while it is not settled (a
/// ramp still rising, a servo wall off its target): the run is not at rest
/// in a step where it is set. The Gather set reads it and clears it for
/// the next step.
#[derive(Resource, Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct LoadsUnsettled(pub bool);

/// Why a run ended.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RunEnd {
    /// The rest criterion held at `time` (s).
    Rest {
        /// Simulated time at which rest was declared (s).
        time: f64,
    },
    /// The time limit was reached before rest.
    TimeLimit {
        /// Simulated time (s).
        time: f64,
    },
    /// A numerical guard tripped ([`crate::guards`]: a non-finite state,
    /// too deep an overlap, a particle leaving the frame, kinetic energy
    /// growing without bound; [`Diagnostics::guard`] says which): the run
    /// went numerically wrong and its state is not a result.
    Diverged {
        /// Simulated time at which it was detected (s).
        time: f64,
    },
}

/// Run diagnostics, updated in the Gather set every step.
#[derive(Resource, Clone, Debug, Default, PartialEq)]
pub struct Diagnostics {
    /// Translational plus rotational kinetic energy (J).
    pub kinetic_energy: f64,
    /// Gravitational potential energy `sum m (-g) . x` (J).
    pub potential_energy: f64,
    /// Reference energy of the rest criterion, `sum m |g| d` (J).
    pub rest_reference_energy: f64,
    /// Unbalanced force `sum |F_i|` over the particles (N).
    pub unbalanced_force: f64,
    /// Total weight `sum m |g|` (N).
    pub weight: f64,
    /// Largest overlap depth of any contact this step (m).
    pub max_overlap: f64,
    /// Largest overlap of any contact this step as a fraction of the
    /// semi-minor axis `b` of the smaller body (the wall's partner alone for
    /// a wall contact).
    pub max_overlap_ratio: f64,
    /// The contact of [`Diagnostics::max_overlap_ratio`], if any.
    pub max_overlap_contact: Option<crate::guards::OverlapContact>,
    /// Particle-particle contacts this step.
    pub particle_contacts: usize,
    /// Particle-wall contacts this step.
    pub wall_contacts: usize,
    /// Contacts slipping (eq. 18) this step.
    pub slipping_contacts: usize,
    /// Eq. 19 clamps since the start of the run.
    pub clamps: crate::law::ClampCount,
    /// Contacts of a kind other than a lens (containment, crossing,
    /// degenerate) since the start: signs of far too deep overlap.
    pub abnormal_contacts: u64,
    /// Time since which the rest threshold has held, if it holds now.
    pub rest_since: Option<f64>,
    /// Set once the run has ended.
    pub end: Option<RunEnd>,
    /// The guard that ended the run, if one did.
    pub guard: Option<crate::guards::GuardTrip>,
    /// Warnings raised while setting up or running (also logged).
    pub warnings: Vec<String>,
}
