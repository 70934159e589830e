//! Motion: Newton's equations integrated over one step (paper eqs. 20-22,
//! docs/physics.md section 5; ARCHITECTURE.md "The step", 4).

use bevy_ecs::prelude::*;
use glam::DVec2;
use sabo_geom::Ellipse;

use crate::force_sums::ForceAccumulator;
use crate::guards::StepTotals;
use crate::parallel::{CHUNK, ParallelThreshold};
use crate::snapshot::{BodySnapshot, SnapshotBody};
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

/// What the integration reads and writes of a particle (all table
/// components, so the query iterates contiguously by table).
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

/// The step's settings the integration reads, once per run.
struct MoveSettings<'a> {
    dt: f64,
    scheme: Integrator,
    first: bool,
    alpha: f64,
    g: DVec2,
    /// The prescribed motions, when any particle has one.
    prescribed: Option<&'a PrescribedMotions>,
    /// Each particle's contact force and moment of the step, by index.
    contact_sums: &'a [(DVec2, f64)],
}

/// Consecutive table rows of particles, at most [`CHUNK`] of them: their
/// components, and the snapshot entries they write (`snapshot_first`: the
/// particle index of `ellipse[0]`).
struct Rows<'a> {
    index: &'a [ParticleIndex],
    id: &'a [ParticleId],
    shape: &'a [Shape],
    mass: &'a [MassProperties],
    force: &'a [Force],
    velocity: &'a mut [Velocity],
    pose: &'a mut [Pose],
    disp: &'a mut [Displacement],
    ellipse: &'a mut [Ellipse],
    snapshot_body: &'a mut [SnapshotBody],
    snapshot_first: usize,
}

/// Moves the particles of `rows` ([`integrate`]) and returns their sums.
fn move_rows(s: &MoveSettings, rows: Rows) -> StepTotals {
    let mut sums = StepTotals::default();
    // Every column zipped, so no row is looked up (and bounds-checked) by
    // its number.
    let read = rows
        .index
        .iter()
        .zip(rows.id)
        .zip(rows.shape)
        .zip(rows.mass)
        .zip(rows.force);
    let moving = rows
        .velocity
        .iter_mut()
        .zip(rows.pose.iter_mut())
        .zip(rows.disp.iter_mut());
    for (((((index, id), shape), mass), force), ((velocity, pose), disp)) in read.zip(moving) {
        let held = s.prescribed.and_then(|p| p.get(id.0));
        let d = match held {
            Some(v) => {
                *velocity = v;
                Displacement {
                    linear: v.linear * s.dt,
                    angular: v.angular * s.dt,
                }
            }
            None if s.alpha > 0.0 => {
                let damped = local_damping(s.alpha, force, velocity);
                advance(s.scheme, s.first, s.dt, &damped, mass, velocity, disp)
            }
            None => advance(s.scheme, s.first, s.dt, force, mass, velocity, disp),
        };
        pose.position += d.linear;
        if d.angular != 0.0 {
            pose.angle += d.angular;
            if !shape.is_circle() {
                let (sin, cos) = pose.angle.sin_cos();
                pose.axis = DVec2::new(cos, sin);
            }
        }
        *disp = d;
        let k = index.0 as usize;
        let slot = k.checked_sub(rows.snapshot_first);
        if let Some((e, sb)) = slot.and_then(|k| rows.ellipse.get_mut(k).zip(rows.snapshot_body.get_mut(k))) {
            *e = pose.ellipse(shape);
            sb.displacement = d;
        }
        let contact = s.contact_sums.get(k).copied().unwrap_or((DVec2::ZERO, 0.0));
        sums.add(s.g, held.is_some(), contact, mass, velocity, pose, shape, force, &d);
    }
    sums
}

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
///
/// **Split and sums.** The particles are taken by bevy's table rows in
/// chunks of [`CHUNK`]; each chunk's sums are taken in row order, and the
/// chunks' sums added in chunk order, so the totals depend on the table's
/// layout and never on the number of threads. The core keeps one table in
/// index order ([`crate::reorder`]), and then, above the
/// [`ParallelThreshold`], the chunks run in parallel (each writes its own
/// stretch of the snapshot). A table out of index order (a program that
/// gave some particles a component of its own splits them into tables of
/// their own) is moved on one thread, with the same chunks. (Until
/// 2026-12-25 the sums ran over all particles at once; a world of at most
/// [`CHUNK`] particles sums exactly as before.)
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
    threshold: Res<ParallelThreshold>,
    mut bodies: ResMut<BodySnapshot>,
    mut totals: ResMut<StepTotals>,
    mut particles: Query<MovedParticle>,
    mut walls: Query<&mut WallBody>,
    mut sums: Local<Vec<StepTotals>>,
) {
    let settings = MoveSettings {
        dt: dt.0,
        scheme: scheme.0,
        first: time.step == 0,
        alpha: damping.0,
        g: gravity.0,
        prescribed: (!prescribed.0.is_empty()).then_some(&*prescribed),
        contact_sums: &contact_sums.0,
    };
    let bodies = bodies.bypass_change_detection();
    let parallel = bodies.len() >= threshold.0;
    sums.clear();
    let tables = particles
        .contiguous_iter_mut()
        .expect("the particle components are table components, so the query is dense");
    for (index, id, shape, mass, force, mut velocity, mut pose, mut disp) in tables {
        let (velocity, pose, disp) = (
            velocity.bypass_change_detection(),
            pose.bypass_change_detection(),
            disp.bypass_change_detection(),
        );
        let n = index.len();
        let first = index.first().map_or(0, |i| i.0 as usize);
        let in_order = first + n <= bodies.len() && index.iter().enumerate().all(|(r, i)| i.0 as usize == first + r);
        if in_order {
            let ellipse = &mut bodies.ellipse[first..first + n];
            let snapshot_body = &mut bodies.body[first..first + n];
            let pieces = (index.chunks(CHUNK).zip(id.chunks(CHUNK)))
                .zip(shape.chunks(CHUNK).zip(mass.chunks(CHUNK)).zip(force.chunks(CHUNK)))
                .zip(
                    velocity
                        .chunks_mut(CHUNK)
                        .zip(pose.chunks_mut(CHUNK))
                        .zip(disp.chunks_mut(CHUNK)),
                )
                .zip(ellipse.chunks_mut(CHUNK).zip(snapshot_body.chunks_mut(CHUNK)))
                .enumerate()
                .map(
                    |(
                        k,
                        ((((index, id), ((shape, mass), force)), ((velocity, pose), disp)), (ellipse, snapshot_body)),
                    )| {
                        Rows {
                            index,
                            id,
                            shape,
                            mass,
                            force,
                            velocity,
                            pose,
                            disp,
                            ellipse,
                            snapshot_body,
                            snapshot_first: first + k * CHUNK,
                        }
                    },
                );
            crate::parallel::map_pieces_into(pieces, parallel, &mut sums, |rows: Rows| move_rows(&settings, rows));
        } else {
            for start in (0..n).step_by(CHUNK) {
                let rows = start..(start + CHUNK).min(n);
                sums.push(move_rows(
                    &settings,
                    Rows {
                        index: &index[rows.clone()],
                        id: &id[rows.clone()],
                        shape: &shape[rows.clone()],
                        mass: &mass[rows.clone()],
                        force: &force[rows.clone()],
                        velocity: &mut velocity[rows.clone()],
                        pose: &mut pose[rows.clone()],
                        disp: &mut disp[rows],
                        ellipse: &mut bodies.ellipse,
                        snapshot_body: &mut bodies.body,
                        snapshot_first: 0,
                    },
                ));
            }
        }
    }
    *totals.bypass_change_detection() = StepTotals::sum_in_order(sums.drain(..));
    for mut w in &mut walls {
        let w = w.bypass_change_detection();
        w.displacement = w.velocity * dt.0;
        w.segment.start += w.displacement;
        w.segment.end += w.displacement;
    }
}
