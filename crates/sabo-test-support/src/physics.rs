//! The small worlds of sabo-core's analytic physics tests (impact,
//! rest on a wall, sliding, conservation) and of the physics benchmarks of
//! `cargo xtask verify`: a material, a configuration, the worlds (a particle
//! on a floor, launched along it, or approaching it), and read-outs of
//! contacts, momenta and energy.

use std::f64::consts::PI;

use sabo_core::*;

/// The paper's fill density (kg/m^3, docs/physics.md section 7).
pub(crate) const DENSITY: f64 = 2690.0;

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

/// Mass of a particle of semi-axes `a`, `b` at `DENSITY`, unit thickness.
pub fn mass(a: f64, b: f64) -> f64 {
    DENSITY * std::f64::consts::PI * a * b
}

/// Every contact of the world (particle-particle, then particle-wall, by
/// owner index).
pub fn contacts(sim: &mut Simulation) -> Vec<ContactState> {
    let store = sim.world().resource::<ContactStore>();
    let mut out: Vec<ContactState> = store.iter_particle_contacts().map(|(_, c, _)| *c).collect();
    out.extend(store.iter_wall_contacts().map(|(_, c, _)| *c));
    out
}

/// Overwrites the velocity of particle `id` ([`ParticleId`]; for the
/// symplectic Euler scheme, whose next step starts from the stored
/// velocity).
pub fn set_velocity(sim: &mut Simulation, id: u32, velocity: Velocity) {
    let mut q = sim.world_mut().query::<(&ParticleId, &mut Velocity)>();
    for (i, mut v) in q.iter_mut(sim.world_mut()) {
        if i.0 == id {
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

/// The ground of the single-particle worlds: a floor wall at y = 0 from x
/// = -2 m to 5 m, its fill side up.
pub(crate) fn add_floor(sim: &mut Simulation) {
    sim.add_wall(WallSpec::fixed(
        DVec2::new(-2.0, 0.0),
        DVec2::new(5.0, 0.0),
        MaterialId(0),
    ))
    .unwrap();
}

/// Height of an ellipse's centre when its lowest point touches y = 0 at
/// orientation `angle`: the support distance along -y, `sqrt(a^2 sin^2 +
/// b^2 cos^2)`.
pub fn support_height(shape: Shape, angle: f64) -> f64 {
    let (s, c) = angle.sin_cos();
    (shape.a * shape.a * s * s + shape.b * shape.b * c * c).sqrt()
}

/// A world of `config` with the floor of `add_floor` (friction `mu`) and
/// one particle of `shape` at orientation `angle` whose lowest point lies
/// `gap` above the floor, at x = 0, moving with `velocity`.
pub fn above_floor(
    config: SimulationConfig,
    mu: f64,
    shape: Shape,
    angle: f64,
    gap: f64,
    velocity: Velocity,
) -> Simulation {
    let mut sim = Simulation::new(config, vec![material(mu)]);
    add_floor(&mut sim);
    let mut spec = ParticleSpec::new(
        shape,
        DVec2::new(0.0, support_height(shape, angle) + gap),
        angle,
        MaterialId(0),
    );
    spec.velocity = velocity;
    sim.add_particle(spec).unwrap();
    sim
}

/// The paper's step (docs/physics.md section 7), used by the settling worlds.
pub const PAPER_DT: f64 = 1e-4;

/// A serial world at the paper's step under gravity with one particle of
/// `shape` touching the floor at orientation `angle` (no overlap, no
/// force), at rest, under `law` and friction `mu`: it sinks in by `m g /
/// k_n` and settles.
pub fn on_floor(shape: Shape, angle: f64, law: ContactLaw, mu: f64) -> Simulation {
    let cfg = config(
        PAPER_DT,
        DVec2::new(0.0, -units::STANDARD_GRAVITY),
        law,
        Integrator::SymplecticEuler,
    );
    above_floor(cfg, mu, shape, angle, 0.0, Velocity::default())
}

/// Normal stiffness of the sliding worlds (N/m): about 70 steps of
/// [`PAPER_DT`] per normal period of their particles.
pub const SLIDING_STIFFNESS: f64 = 1e7;

/// A particle of `shape` settled flat on the floor (friction `mu`) for
/// 0.05 s, then launched along +x at `v0` without spin (the launch
/// overwrites the stored velocity, which the symplectic Euler scheme starts
/// its next step from). Law: the paper's (shear ratio 0.25, `eta_n = 2
/// sqrt(m k_n)`) with the constant `k_n` [`SLIDING_STIFFNESS`]. Returns the
/// simulation and the launch position x.
pub fn launched(shape: Shape, v0: f64, mu: f64) -> (Simulation, f64) {
    let law = ContactLaw {
        stiffness: Stiffness::Constant {
            normal: SLIDING_STIFFNESS,
        },
        ..ContactLaw::default()
    };
    let mut sim = on_floor(shape, 0.0, law, mu);
    for _ in 0..500 {
        sim.step();
    }
    let s = sim.particle_states()[0];
    assert!(s.velocity.linear.length() < 1e-9, "not settled: {:?}", s.velocity);
    set_velocity(
        &mut sim,
        0,
        Velocity {
            linear: DVec2::new(v0, 0.0),
            angular: 0.0,
        },
    );
    (sim, s.pose.position.x)
}

/// The impact world's disc radius (m).
pub const IMPACT_RADIUS: f64 = 0.05;
/// Its speed of approach (m/s).
pub const IMPACT_SPEED: f64 = 1.0;
/// Its constant contact stiffness (N/m) for the laws built on it.
pub const IMPACT_STIFFNESS: f64 = 1e6;

/// What the impact was against.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Target {
    /// A fixed wall: `m* = m`.
    Wall,
    /// An equal disc at rest: `m* = m / 2`.
    Disc,
}

impl Target {
    /// The reduced mass `m*` of the impact (kg).
    pub(crate) fn reduced_mass(self) -> f64 {
        match self {
            Target::Wall => mass(IMPACT_RADIUS, IMPACT_RADIUS),
            Target::Disc => mass(IMPACT_RADIUS, IMPACT_RADIUS) / 2.0,
        }
    }

    /// `omega = sqrt(k / m*)` (rad/s).
    pub fn omega(self) -> f64 {
        (IMPACT_STIFFNESS / self.reduced_mass()).sqrt()
    }
}

/// What one impact measured.
#[derive(Debug)]
pub struct Impact {
    /// Speed of separation over speed of approach at the end (negative
    /// while still approaching).
    pub cor: f64,
    /// Steps with a contact in the list, times `dt` (s).
    pub contact_time: f64,
    /// Largest `overlap` seen (m).
    pub peak_overlap: f64,
    /// The contact list emptied again within the time allowed.
    pub ended: bool,
    /// `omega dt`.
    pub omega_dt: f64,
}

/// One impact of a disc at speed [`IMPACT_SPEED`] against `target` under `law`, with
/// `steps` steps per undamped contact time `pi / omega`, for at most
/// `horizon` contact times.
pub fn impact(target: Target, law: ContactLaw, integrator: Integrator, steps: f64, horizon: f64) -> Impact {
    let omega = target.omega();
    let tc = PI / omega;
    let dt = tc / steps;
    let cfg = config(dt, DVec2::ZERO, law, integrator);
    // Half a step's travel of gap: the contact starts on the first step.
    let gap = 0.5 * IMPACT_SPEED * dt;
    let disc = Shape::circle(IMPACT_RADIUS);
    let mut sim = match target {
        Target::Wall => above_floor(
            cfg,
            0.5,
            disc,
            0.0,
            gap,
            Velocity {
                linear: DVec2::new(0.0, -IMPACT_SPEED),
                angular: 0.0,
            },
        ),
        Target::Disc => {
            let mut sim = Simulation::new(cfg, vec![material(0.5)]);
            let mut s = ParticleSpec::new(disc, DVec2::ZERO, 0.0, MaterialId(0));
            s.velocity.linear = DVec2::new(IMPACT_SPEED, 0.0);
            sim.add_particle(s).unwrap();
            sim.add_particle(ParticleSpec::new(
                disc,
                DVec2::new(2.0 * IMPACT_RADIUS + gap, 0.0),
                0.0,
                MaterialId(0),
            ))
            .unwrap();
            sim
        }
    };
    let (mut seen, mut ended, mut count, mut peak) = (false, false, 0u32, 0.0f64);
    let max_steps = (horizon * steps) as u32;
    for _ in 0..max_steps {
        sim.step();
        let d = sim.diagnostics();
        if d.particle_contacts + d.wall_contacts == 0 {
            if seen {
                // No contact force in this step: the velocity is the
                // free-flight one for both integrators.
                ended = true;
                break;
            }
        } else {
            if !seen {
                // The diagnostics are the contact lists' count and largest
                // `overlap`: check that once against the lists.
                let c = contacts(&mut sim);
                assert_eq!(c.len(), 1);
                assert_eq!(c[0].overlap, sim.diagnostics().max_overlap);
            }
            let d = sim.diagnostics();
            seen = true;
            count += 1;
            // The largest `overlap` of this step's contacts.
            peak = peak.max(d.max_overlap);
        }
    }
    assert!(seen, "no contact");
    let states = sim.particle_states();
    let cor = match target {
        Target::Wall => states[0].velocity.linear.y / IMPACT_SPEED,
        Target::Disc => (states[1].velocity.linear.x - states[0].velocity.linear.x) / IMPACT_SPEED,
    };
    Impact {
        cor,
        contact_time: count as f64 * dt,
        peak_overlap: peak,
        ended,
        omega_dt: omega * dt,
    }
}

/// The classic coefficient of restitution of the linear dashpot whose
/// contact ends when the overlap vanishes: `exp(-zeta pi / sqrt(1 -
/// zeta^2))` for `zeta < 1`, zero (the overlap never returns to zero) for
/// `zeta >= 1`.
pub fn cor_spring(zeta: f64) -> f64 {
    if zeta < 1.0 {
        (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp()
    } else {
        0.0
    }
}

/// Steps per contact time for the paper's rule at damping `zeta`. Under
/// this rule the contact ends at zero overlap, where the dashpot is pulling
/// (`eta v_e`); an error `delta` in where that end falls (a fraction of a
/// step's travel, `v dt / 2`) has decelerated the particle by `2 zeta omega
/// delta`, which relative to the exit speed `e v` is `zeta pi / (N e)`:
/// amplified by `1/e` at heavy damping. `N` is chosen to bring this term to
/// 0.5% (half the 1% tolerance), at least 1000 for the `O(omega dt)` terms
/// of `impact.rs`'s module comment.
pub fn spring_rule_steps(zeta: f64) -> f64 {
    (zeta * PI / (0.005 * cor_spring(zeta))).max(1000.0).ceil()
}
