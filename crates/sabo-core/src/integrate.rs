//! Motion: Newton's equations integrated over one step (paper eqs. 20-22,
//! docs/physics.md section 5; ARCHITECTURE.md "The step", 4).

use bevy_ecs::prelude::*;
use glam::DVec2;

use crate::force_sums::ForceAccumulator;
use crate::guards::StepTotals;
use crate::snapshot::BodySnapshot;
use crate::{
    Displacement, Force, Gravity, Integrator, IntegratorKind, LocalDamping, MassProperties, ParticleId, ParticleIndex,
    Pose, PrescribedMotions, Shape, SimTime, TimeStep, Velocity, WallBody,
};

/// Cundall's local non-viscous damping (Cundall 1987; Itasca PFC's "local
/// damping"): each degree of freedom's force reduced by `alpha |F|` against
/// its velocity, `F_k - alpha |F_k| sign(v_k)` for `F_x`, `F_y` and the
/// moment, with `sign(0) = 0` (no damping of a degree at rest). The
/// velocity is the one the integrator holds at the start of the step (the
/// mid-step `v_(n-1/2)` of symplectic Euler, PFC's choice; `v_(n-1)` of
/// velocity Verlet). Numerical, not physics (docs/physics.md section 5).
#[inline]
pub fn local_damping(alpha: f64, force: &Force, velocity: &Velocity) -> Force {
    let damp = |f: f64, v: f64| {
        if v == 0.0 { f } else { f - alpha * f.abs() * v.signum() }
    };
    Force {
        force: DVec2::new(
            damp(force.force.x, velocity.linear.x),
            damp(force.force.y, velocity.linear.y),
        ),
        moment: damp(force.moment, velocity.angular),
    }
}

/// Advances one particle by one step of `dt` under `force`, with the scheme
/// `scheme`; `first` marks the first step of a run (Verlet has no previous
/// half step to complete then).
///
/// Symplectic Euler (Cundall): `v += F/m dt; x += v dt` and the same for
/// the rotation. Velocity Verlet: `v_n = v_(n-1/2) + a_n dt/2` (completing
/// the last step with the new forces; `v_(n-1/2)` is the last displacement
/// over `dt`), then `v_(n+1/2) = v_n + a_n dt/2`, `x += v_(n+1/2) dt`; the
/// velocity kept is `v_n`. Returns the displacement over the step.
#[inline]
pub fn advance(
    scheme: Integrator,
    first: bool,
    dt: f64,
    force: &Force,
    mass: &MassProperties,
    velocity: &mut Velocity,
    last: &Displacement,
) -> Displacement {
    let a = force.force / mass.mass;
    let alpha = force.moment / mass.inertia;
    match scheme {
        Integrator::SymplecticEuler => {
            velocity.linear += a * dt;
            velocity.angular += alpha * dt;
            Displacement {
                linear: velocity.linear * dt,
                angular: velocity.angular * dt,
            }
        }
        Integrator::VelocityVerlet => {
            let half = 0.5 * dt;
            if !first {
                velocity.linear = last.linear / dt + a * half;
                velocity.angular = last.angular / dt + alpha * half;
            }
            let v_half = velocity.linear + a * half;
            let w_half = velocity.angular + alpha * half;
            Displacement {
                linear: v_half * dt,
                angular: w_half * dt,
            }
        }
    }
}

/// What the integration reads and writes of a particle.
type MovedParticle = (
    &'static ParticleIndex,
    &'static ParticleId,
    &'static Shape,
    &'static MassProperties,
    &'static Force,
    &'static mut Velocity,
    &'static mut Pose,
    &'static mut Displacement,
);

/// The integration system: moves every particle and every moving wall. A
/// particle with a prescribed motion ([`PrescribedMotions`]) moves at its
/// velocity whatever the forces; the others under their force, reduced by
/// [`local_damping`] when [`LocalDamping`] is on.
///
/// The same pass writes each particle's new ellipse and displacement into
/// the [`BodySnapshot`] the next step reads, and adds the particle to the
/// step's sums ([`StepTotals`]: energies, unbalanced force, load work),
/// so that no other pass over the particles is needed before the next
/// step.
#[expect(
    clippy::too_many_arguments,
    reason = "a Bevy system: each argument is a resource or query it reads, which Bevy passes by type"
)]
pub fn integrate(
    dt: Res<TimeStep>,
    scheme: Res<IntegratorKind>,
    time: Res<SimTime>,
    damping: Res<LocalDamping>,
    prescribed: Res<PrescribedMotions>,
    gravity: Res<Gravity>,
    contact_sums: Res<ForceAccumulator>,
    mut bodies: ResMut<BodySnapshot>,
    mut totals: ResMut<StepTotals>,
    mut particles: Query<MovedParticle>,
    mut walls: Query<&mut WallBody>,
) {
    let (dt, scheme, first, alpha, g) = (dt.0, scheme.0, time.step == 0, damping.0, gravity.0);
    let any_prescribed = !prescribed.0.is_empty();
    let bodies = bodies.bypass_change_detection();
    // Summed in a local (in registers, not through the resource on every
    // particle), written once.
    let mut sums = StepTotals::default();
    for (index, id, shape, mass, force, mut velocity, mut pose, mut disp) in &mut particles {
        let velocity = velocity.bypass_change_detection();
        let held = any_prescribed.then(|| prescribed.get(id.0)).flatten();
        let d = match held {
            Some(v) => {
                *velocity = v;
                Displacement {
                    linear: v.linear * dt,
                    angular: v.angular * dt,
                }
            }
            None if alpha > 0.0 => {
                let damped = local_damping(alpha, force, velocity);
                advance(scheme, first, dt, &damped, mass, velocity, &disp)
            }
            None => advance(scheme, first, dt, force, mass, velocity, &disp),
        };
        let pose = pose.bypass_change_detection();
        pose.position += d.linear;
        if d.angular != 0.0 {
            pose.angle += d.angular;
            if !shape.is_circle() {
                let (s, c) = pose.angle.sin_cos();
                pose.axis = DVec2::new(c, s);
            }
        }
        *disp.bypass_change_detection() = d;
        let k = index.0 as usize;
        if let (Some(e), Some(s)) = (bodies.ellipse.get_mut(k), bodies.displacement.get_mut(k)) {
            *e = pose.ellipse(shape);
            *s = d;
        }
        let contact = contact_sums.0.get(k).copied().unwrap_or((DVec2::ZERO, 0.0));
        sums.add(g, held.is_some(), contact, mass, velocity, pose, shape, force, &d);
    }
    *totals.bypass_change_detection() = sums;
    for mut w in &mut walls {
        let w = w.bypass_change_detection();
        w.displacement = w.velocity * dt;
        w.segment.start += w.displacement;
        w.segment.end += w.displacement;
    }
}
