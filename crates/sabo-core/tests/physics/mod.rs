//! Helpers shared by the analytic physics tests (`impact.rs`,
//! `rest_on_wall.rs`, `sliding.rs`, `conservation.rs`): a material, a
//! configuration, and read-outs of contacts, momenta and energy.
#![allow(dead_code)]

use sabo_core::*;

/// The paper's fill density (kg/m^3, PHYSICS.md section 7).
pub const DENSITY: f64 = 2690.0;

/// The paper's fill (E = 750 kgf/cm^2, nu = 0.3) with friction `mu`.
pub fn material(friction: f64) -> Material {
    Material {
        friction,
        ..Material::paper_fill()
    }
}

/// Both integrators, for tests that must hold for each.
pub const INTEGRATORS: [Integrator; 2] = [Integrator::SymplecticEuler, Integrator::VelocityVerlet];

/// A serial world that runs until told to stop (no rest criterion, no time
/// limit), with step `dt`, gravity `gravity`, contact law `law`.
pub fn config(dt: f64, gravity: DVec2, law: ContactLaw, integrator: Integrator) -> SimulationConfig {
    SimulationConfig {
        dt,
        gravity,
        law,
        integrator,
        control: RunControl {
            rest: None,
            time_limit: f64::INFINITY,
        },
        threads: Some(1),
        ..SimulationConfig::default()
    }
}

/// A contact law with constant normal stiffness `k` and damping ratio
/// `zeta` on the pair's reduced mass.
pub fn constant_law(k: f64, zeta: f64, tension: TensionRule) -> ContactLaw {
    ContactLaw {
        stiffness: Stiffness::Constant { normal: k },
        damping_ratio: zeta,
        damping_mass: DampingMass::Reduced,
        tension,
        ..ContactLaw::default()
    }
}

/// Mass of a particle of semi-axes `a`, `b` at [`DENSITY`], unit thickness.
pub fn mass(a: f64, b: f64) -> f64 {
    DENSITY * std::f64::consts::PI * a * b
}

/// Every contact of the world (particle-particle, then particle-wall, by
/// owner index).
pub fn contacts(sim: &mut Simulation) -> Vec<ContactState> {
    let mut q = sim
        .world_mut()
        .query::<(&ParticleIndex, &ParticleContacts, &WallContacts)>();
    let mut owners: Vec<_> = q
        .iter(sim.world())
        .map(|(i, p, w)| (i.0, p.0.clone(), w.0.clone()))
        .collect();
    owners.sort_by_key(|o| o.0);
    let mut out: Vec<ContactState> = owners.iter().flat_map(|o| o.1.iter().copied()).collect();
    out.extend(owners.iter().flat_map(|o| o.2.iter().copied()));
    out
}

/// Overwrites the velocity of particle `index` (for the symplectic Euler
/// scheme, whose next step starts from the stored velocity).
pub fn set_velocity(sim: &mut Simulation, index: u32, velocity: Velocity) {
    let mut q = sim.world_mut().query::<(&ParticleIndex, &mut Velocity)>();
    for (i, mut v) in q.iter_mut(sim.world_mut()) {
        if i.0 == index {
            *v = velocity;
        }
    }
}

/// Linear momentum `sum m v` (N s) and its scale `sum m |v|`.
pub fn linear_momentum(states: &[ParticleState]) -> (DVec2, f64) {
    let p = states.iter().map(|s| s.velocity.linear * s.mass.mass).sum();
    let scale = states.iter().map(|s| s.velocity.linear.length() * s.mass.mass).sum();
    (p, scale)
}

/// Angular momentum about the origin `sum m x cross v + I omega` and its
/// scale `sum m |x| |v| + I |omega|`.
pub fn angular_momentum(states: &[ParticleState]) -> (f64, f64) {
    let mut l = 0.0;
    let mut scale = 0.0;
    for s in states {
        let (x, v) = (s.pose.position, s.velocity.linear);
        l += s.mass.mass * x.perp_dot(v) + s.mass.inertia * s.velocity.angular;
        scale += s.mass.mass * x.length() * v.length() + s.mass.inertia * s.velocity.angular.abs();
    }
    (l, scale)
}

/// Kinetic energy, translation and rotation (J).
pub fn kinetic_energy(states: &[ParticleState]) -> f64 {
    states
        .iter()
        .map(|s| 0.5 * (s.mass.mass * s.velocity.linear.length_squared() + s.mass.inertia * s.velocity.angular.powi(2)))
        .sum()
}
