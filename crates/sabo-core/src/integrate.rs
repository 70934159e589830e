//! Motion: Newton's equations integrated over one step (paper eqs. 20-22,
//! docs/physics.md section 5; ARCHITECTURE.md "The step", 4).

use bevy_ecs::prelude::*;
use glam::DVec2;

use crate::{
    Displacement, Force, Integrator, IntegratorKind, MassProperties, Pose, Shape, SimTime, TimeStep, Velocity, WallBody,
};

/// Advances one particle by one step of `dt` under `force`, with the scheme
/// `scheme`; `first` marks the first step of a run (Verlet has no previous
/// half step to complete then).
///
/// Symplectic Euler (Cundall): `v += F/m dt; x += v dt` and the same for
/// the rotation. Velocity Verlet: `v_n = v_(n-1/2) + a_n dt/2` (completing
/// the last step with the new forces; `v_(n-1/2)` is the last displacement
/// over `dt`), then `v_(n+1/2) = v_n + a_n dt/2`, `x += v_(n+1/2) dt`; the
/// velocity kept is `v_n`. Returns the displacement over the step.
#[allow(clippy::too_many_arguments)]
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

/// The integration system: moves every particle and every moving wall.
#[allow(clippy::type_complexity)]
pub fn integrate(
    dt: Res<TimeStep>,
    scheme: Res<IntegratorKind>,
    time: Res<SimTime>,
    mut particles: Query<(
        &Shape,
        &MassProperties,
        &Force,
        &mut Velocity,
        &mut Pose,
        &mut Displacement,
    )>,
    mut walls: Query<&mut WallBody>,
) {
    let (dt, scheme, first) = (dt.0, scheme.0, time.step == 0);
    for (shape, mass, force, mut velocity, mut pose, mut disp) in &mut particles {
        let d = advance(
            scheme,
            first,
            dt,
            force,
            mass,
            velocity.bypass_change_detection(),
            &disp,
        );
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
    }
    for mut w in &mut walls {
        let w = w.bypass_change_detection();
        w.displacement = w.velocity * dt;
        w.segment.start += w.displacement;
        w.segment.end += w.displacement;
    }
}
