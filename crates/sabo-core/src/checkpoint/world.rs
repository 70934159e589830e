//! The core's section of a checkpoint: capture of a world's state and its
//! restore into a world built from the same scenario.
//!
//! What is saved is everything a step reads that it does not rebuild
//! itself (the per-step snapshot, grid and force sums are rebuilt from it
//! at the start of every step):
//!
//! - every particle by index: shape, pose (angle and its unit vector, so
//!   no `sin_cos` is redone), velocity, last displacement, mass, material,
//!   force, and its particle and wall contact lists in their order, each
//!   contact whole (geometry with its warm start, springs, forces, age);
//! - every wall by index: segment, material, effective length, velocity,
//!   last displacement, whether it is still there (stages remove walls),
//!   load;
//! - the clock, gravity, the time step, the run control, the diagnostics
//!   (energies, counters, rest timer, warnings, end) and the guards'
//!   state.
//!
//! The settings that only a scenario sets (contact law, materials,
//! thickness, integrator, contact method) are not restored but compared:
//! their `Debug` text, which prints every `f64` exactly, is saved, and a
//! checkpoint taken under other settings is refused with the difference.
//!
//! Restoring writes the components of the existing particles and walls in
//! place (matched by index), so the world keeps its archetypes and query
//! order, and with them the order of every floating-point sum.

use bevy_ecs::prelude::*;
use sabo_geom::{ContactKind, WarmStart};

use super::{CheckpointError, Decoder, Encoder};
use crate::contact_lists::GeometryMethod;
use crate::contact_store::{ContactStore, Stored, StoredRef};
use crate::guards::{GuardKind, GuardLimits, GuardTrip, Guards, OverlapContact};
use crate::law::{ClampCount, SpringState};
use crate::{
    ContactDetail, ContactLawParams, ContactState, Diagnostics, Displacement, Force, Gravity, IntegratorKind,
    LocalDamping, MassProperties, MaterialId, Materials, ParticleId, ParticleIndex, Pose, PrescribedMotions,
    Reordering, RestCriterion, RollingResistanceParams, RunControl, RunEnd, Shape, SimTime, Thickness, TimeStep,
    Velocity, WallBody, WallIndex, WallLoad,
};

/// The settings compared, not restored: `(name, Debug text)`.
fn settings(world: &World) -> Vec<(&'static str, String)> {
    let mut s = vec![
        ("contact law", format!("{:?}", world.resource::<ContactLawParams>().0)),
        ("materials", format!("{:?}", world.resource::<Materials>().0)),
        ("thickness", format!("{:?}", world.resource::<Thickness>().0)),
        ("integrator", format!("{:?}", world.resource::<IntegratorKind>().0)),
        ("contact method", format!("{:?}", world.resource::<GeometryMethod>().0)),
        ("reordering", format!("{:?}", world.resource::<Reordering>())),
    ];
    // The options the paper has not, named only when on, so that a
    // checkpoint without them is byte for byte what it was before them.
    if let Some(r) = world.get_resource::<RollingResistanceParams>().and_then(|r| r.0) {
        s.push(("rolling resistance", format!("{r:?}")));
    }
    if let Some(d) = world.get_resource::<LocalDamping>().filter(|d| d.0 != 0.0) {
        s.push(("local damping", format!("{:?}", d.0)));
    }
    if let Some(p) = world.get_resource::<PrescribedMotions>().filter(|p| !p.0.is_empty()) {
        // Only the prescribed particles, by id: a rough base is a row,
        // not the whole fill.
        let listed: Vec<(usize, crate::Velocity)> =
            p.0.iter().enumerate().filter_map(|(i, v)| v.map(|v| (i, v))).collect();
        s.push(("prescribed motions", format!("{listed:?}")));
    }
    s
}

/// True when the world has rolling resistance: its rolling springs are
/// carried after the walls.
fn rolling_on(world: &World) -> bool {
    world
        .get_resource::<RollingResistanceParams>()
        .is_some_and(|r| r.0.is_some())
}

fn put_contact(e: &mut Encoder, (c, d, warm): StoredRef) {
    e.u32(c.partner);
    e.u32(c.age);
    e.f64(c.springs.normal);
    e.f64(c.springs.shear);
    e.vec2(warm.p1);
    e.vec2(warm.p2);
    e.vec2(c.force_on_owner);
    e.f64(c.moment_on_owner);
    e.f64(c.moment_on_partner);
    e.f64(c.overlap);
    e.u8(match c.kind {
        ContactKind::Lens => 0,
        ContactKind::Crossing => 1,
        ContactKind::Contained => 2,
        ContactKind::Degenerate => 3,
    });
    e.bool(c.slipping);
    e.vec2(d.point);
    e.vec2(d.normal);
    e.f64(d.width);
    e.f64(d.normal_force);
    e.f64(d.shear_force);
}

/// Bytes of one encoded contact, for the length check of a list.
const CONTACT_BYTES: usize = 2 * 4 + 2 * 8 + 2 * 16 + 16 + 3 * 8 + 1 + 1 + 2 * 16 + 3 * 8;

fn get_contact(d: &mut Decoder) -> Result<Stored, CheckpointError> {
    let (partner, age) = (d.u32()?, d.u32()?);
    let springs = SpringState {
        normal: d.f64()?,
        shear: d.f64()?,
        // Carried after the walls, only with rolling resistance on.
        rolling: 0.0,
    };
    let warm = WarmStart {
        p1: d.vec2()?,
        p2: d.vec2()?,
    };
    let force_on_owner = d.vec2()?;
    let (moment_on_owner, moment_on_partner, overlap) = (d.f64()?, d.f64()?, d.f64()?);
    let kind = match d.u8()? {
        0 => ContactKind::Lens,
        1 => ContactKind::Crossing,
        2 => ContactKind::Contained,
        3 => ContactKind::Degenerate,
        k => return Err(d.error(format!("unknown contact kind {k}"))),
    };
    let slipping = d.bool()?;
    let detail = ContactDetail {
        point: d.vec2()?,
        normal: d.vec2()?,
        width: d.f64()?,
        normal_force: d.f64()?,
        shear_force: d.f64()?,
    };
    let contact = ContactState {
        partner,
        age,
        springs,
        force_on_owner,
        moment_on_owner,
        moment_on_partner,
        overlap,
        kind,
        slipping,
        damping: crate::DampingCache::NONE,
    };
    Ok((contact, detail, warm))
}

fn put_contacts<'a>(e: &mut Encoder, list: impl ExactSizeIterator<Item = StoredRef<'a>>) {
    e.len(list.len());
    for c in list {
        put_contact(e, c);
    }
}

fn get_contacts(d: &mut Decoder) -> Result<Vec<Stored>, CheckpointError> {
    let n = d.len(CONTACT_BYTES)?;
    (0..n).map(|_| get_contact(d)).collect()
}

fn put_end(e: &mut Encoder, end: Option<RunEnd>) {
    match end {
        None => e.u8(0),
        Some(RunEnd::Rest { time }) => {
            e.u8(1);
            e.f64(time);
        }
        Some(RunEnd::TimeLimit { time }) => {
            e.u8(2);
            e.f64(time);
        }
        Some(RunEnd::Diverged { time }) => {
            e.u8(3);
            e.f64(time);
        }
    }
}

fn get_end(d: &mut Decoder) -> Result<Option<RunEnd>, CheckpointError> {
    Ok(match d.u8()? {
        0 => None,
        1 => Some(RunEnd::Rest { time: d.f64()? }),
        2 => Some(RunEnd::TimeLimit { time: d.f64()? }),
        3 => Some(RunEnd::Diverged { time: d.f64()? }),
        k => return Err(d.error(format!("unknown run end {k}"))),
    })
}

const GUARD_KINDS: [GuardKind; 4] = [
    GuardKind::NonFinite,
    GuardKind::Overlap,
    GuardKind::LeftFrame,
    GuardKind::EnergyGrowth,
];

fn put_guard_trip(e: &mut Encoder, t: &GuardTrip) {
    e.u8(GUARD_KINDS.iter().position(|k| *k == t.kind).unwrap_or(0) as u8);
    e.u64(t.step);
    e.f64(t.time);
    e.len(t.particles.len());
    for p in &t.particles {
        e.u32(*p);
    }
    e.len(t.particle_count);
    e.f64(t.value);
    e.f64(t.limit);
    e.str(&t.message);
}

fn get_guard_trip(d: &mut Decoder) -> Result<GuardTrip, CheckpointError> {
    let k = d.u8()? as usize;
    let kind = *GUARD_KINDS
        .get(k)
        .ok_or_else(|| d.error(format!("unknown guard kind {k}")))?;
    let (step, time) = (d.u64()?, d.f64()?);
    let n = d.len(4)?;
    let particles = (0..n).map(|_| d.u32()).collect::<Result<_, _>>()?;
    Ok(GuardTrip {
        kind,
        step,
        time,
        particles,
        particle_count: d.u64()? as usize,
        value: d.f64()?,
        limit: d.f64()?,
        message: d.str()?,
    })
}

fn put_diagnostics(e: &mut Encoder, x: &Diagnostics) {
    for v in [
        x.kinetic_energy,
        x.potential_energy,
        x.rest_reference_energy,
        x.unbalanced_force,
        x.weight,
        x.max_overlap,
        x.max_overlap_ratio,
    ] {
        e.f64(v);
    }
    e.bool(x.max_overlap_contact.is_some());
    if let Some(c) = x.max_overlap_contact {
        e.u32(c.owner);
        e.u32(c.partner);
        e.bool(c.wall);
    }
    for n in [x.particle_contacts, x.wall_contacts, x.slipping_contacts] {
        e.len(n);
    }
    e.u64(x.clamps.long_chord);
    e.u64(x.clamps.short_chord);
    e.u64(x.abnormal_contacts);
    e.opt_f64(x.rest_since);
    put_end(e, x.end);
    e.bool(x.guard.is_some());
    if let Some(t) = &x.guard {
        put_guard_trip(e, t);
    }
    e.len(x.warnings.len());
    for w in &x.warnings {
        e.str(w);
    }
}

fn get_diagnostics(d: &mut Decoder) -> Result<Diagnostics, CheckpointError> {
    let mut x = Diagnostics {
        kinetic_energy: d.f64()?,
        potential_energy: d.f64()?,
        rest_reference_energy: d.f64()?,
        unbalanced_force: d.f64()?,
        weight: d.f64()?,
        max_overlap: d.f64()?,
        max_overlap_ratio: d.f64()?,
        ..Diagnostics::default()
    };
    if d.bool()? {
        x.max_overlap_contact = Some(OverlapContact {
            owner: d.u32()?,
            partner: d.u32()?,
            wall: d.bool()?,
        });
    }
    x.particle_contacts = d.u64()? as usize;
    x.wall_contacts = d.u64()? as usize;
    x.slipping_contacts = d.u64()? as usize;
    x.clamps = ClampCount {
        long_chord: d.u64()?,
        short_chord: d.u64()?,
    };
    x.abnormal_contacts = d.u64()?;
    x.rest_since = d.opt_f64()?;
    x.end = get_end(d)?;
    if d.bool()? {
        x.guard = Some(get_guard_trip(d)?);
    }
    let n = d.len(8)?;
    x.warnings = (0..n).map(|_| d.str()).collect::<Result<_, _>>()?;
    Ok(x)
}

fn put_guards(e: &mut Encoder, g: &Guards) {
    e.opt_f64(g.limits.max_overlap_ratio);
    e.opt_f64(g.limits.frame_margin);
    e.opt_f64(g.limits.energy_growth);
    e.f64(g.critical_time_step);
    e.f64(g.external_work);
    e.bool(g.energy_baseline.is_some());
    if let Some((energy, n)) = g.energy_baseline {
        e.f64(energy);
        e.len(n);
    }
}

fn get_guards(d: &mut Decoder) -> Result<Guards, CheckpointError> {
    let limits = GuardLimits {
        max_overlap_ratio: d.opt_f64()?,
        frame_margin: d.opt_f64()?,
        energy_growth: d.opt_f64()?,
    };
    let critical_time_step = d.f64()?;
    let external_work = d.f64()?;
    let energy_baseline = if d.bool()? {
        Some((d.f64()?, d.u64()? as usize))
    } else {
        None
    };
    Ok(Guards {
        limits,
        critical_time_step,
        energy_baseline,
        external_work,
    })
}

fn put_control(e: &mut Encoder, c: &RunControl) {
    e.f64(c.time_limit);
    e.bool(c.rest.is_some());
    if let Some(r) = c.rest {
        for v in [r.energy_ratio, r.force_ratio, r.hold_time, r.min_time] {
            e.f64(v);
        }
    }
}

fn get_control(d: &mut Decoder) -> Result<RunControl, CheckpointError> {
    let time_limit = d.f64()?;
    let rest = if d.bool()? {
        Some(RestCriterion {
            energy_ratio: d.f64()?,
            force_ratio: d.f64()?,
            hold_time: d.f64()?,
            min_time: d.f64()?,
        })
    } else {
        None
    };
    Ok(RunControl { rest, time_limit })
}

/// One particle's components, as saved.
struct SavedParticle {
    id: u32,
    shape: Shape,
    pose: Pose,
    velocity: Velocity,
    displacement: Displacement,
    mass: MassProperties,
    material: MaterialId,
    force: Force,
    contacts: Vec<Stored>,
    wall_contacts: Vec<Stored>,
}

/// Bytes of a particle without its contact lists.
const PARTICLE_BYTES: usize = 4 + 2 * 8 + 2 * 16 + 8 + 16 + 8 + 16 + 8 + 2 * 8 + 2 + 16 + 8 + 2 * 8;

/// The particle and wall entities by index; an error if the indices are
/// not `0..n`.
fn by_index<I: Component + Copy>(world: &mut World, index: impl Fn(&I) -> u32) -> Result<Vec<Entity>, CheckpointError> {
    let mut q = world.query::<(Entity, &I)>();
    let mut v: Vec<(u32, Entity)> = q.iter(world).map(|(e, i)| (index(i), e)).collect();
    v.sort_unstable_by_key(|(i, _)| *i);
    if v.iter().enumerate().any(|(k, (i, _))| *i as usize != k) {
        return Err(CheckpointError::Mismatch(
            "the world's body indices are not 0..n".into(),
        ));
    }
    Ok(v.into_iter().map(|(_, e)| e).collect())
}

/// The core's section for `world`.
pub fn capture(world: &mut World) -> Result<Vec<u8>, CheckpointError> {
    let mut e = Encoder::new();
    let t = *world.resource::<SimTime>();
    e.u64(t.step);
    e.f64(t.time);
    e.vec2(world.resource::<Gravity>().0);
    e.f64(world.resource::<TimeStep>().0);
    put_control(&mut e, world.resource::<RunControl>());
    put_diagnostics(&mut e, world.resource::<Diagnostics>());
    put_guards(&mut e, world.resource::<Guards>());
    let s = settings(world);
    e.len(s.len());
    for (name, text) in &s {
        e.str(name);
        e.str(text);
    }
    let particles = by_index::<ParticleIndex>(world, |i| i.0)?;
    let walls = by_index::<WallIndex>(world, |i| i.0)?;
    let store = world.resource::<ContactStore>();
    if store.len() > particles.len() {
        return Err(CheckpointError::Mismatch(format!(
            "the contact store has {} owners, the world {} particles",
            store.len(),
            particles.len()
        )));
    }
    e.len(particles.len());
    for (k, id) in particles.iter().copied().enumerate() {
        let r = world.entity(id);
        let missing = || CheckpointError::Mismatch(format!("particle entity {id} lacks a core component"));
        let (shape, pose, velocity) = (
            r.get::<Shape>().ok_or_else(missing)?,
            r.get::<Pose>().ok_or_else(missing)?,
            r.get::<Velocity>().ok_or_else(missing)?,
        );
        let (particle_id, displacement, mass, material, force) = (
            r.get::<ParticleId>().ok_or_else(missing)?,
            r.get::<Displacement>().ok_or_else(missing)?,
            r.get::<MassProperties>().ok_or_else(missing)?,
            r.get::<MaterialId>().ok_or_else(missing)?,
            r.get::<Force>().ok_or_else(missing)?,
        );
        e.u32(particle_id.0);
        e.f64(shape.a);
        e.f64(shape.b);
        e.vec2(pose.position);
        e.f64(pose.angle);
        e.vec2(pose.axis);
        e.vec2(velocity.linear);
        e.f64(velocity.angular);
        e.vec2(displacement.linear);
        e.f64(displacement.angular);
        e.f64(mass.mass);
        e.f64(mass.inertia);
        e.u8((material.0 & 0xff) as u8);
        e.u8((material.0 >> 8) as u8);
        e.vec2(force.force);
        e.f64(force.moment);
        // Its particle contacts, then its wall contacts; a particle added
        // since the last step has none yet.
        for walls in [false, true] {
            if k < store.len() {
                put_contacts(&mut e, store.stored(k, walls));
            } else {
                e.len(0);
            }
        }
    }
    e.len(walls.len());
    for id in walls {
        let r = world.entity(id);
        let missing = || CheckpointError::Mismatch(format!("wall entity {id} lacks a core component"));
        let body = r.get::<WallBody>().ok_or_else(missing)?;
        let load = r.get::<WallLoad>().ok_or_else(missing)?;
        e.vec2(body.segment.start);
        e.vec2(body.segment.end);
        e.vec2(body.segment.normal);
        e.u32(u32::from(body.material.0));
        e.opt_f64(body.effective_length);
        e.vec2(body.velocity);
        e.vec2(body.displacement);
        e.bool(body.active);
        e.vec2(load.force);
        e.u32(load.contacts);
    }
    if rolling_on(world) {
        // The rolling springs of every contact, particle by particle, in
        // list order (particle contacts, then wall contacts).
        for k in 0..particles.len().min(store.len()) {
            for walls in [false, true] {
                for (c, ..) in store.stored(k, walls) {
                    e.f64(c.springs.rolling);
                }
            }
        }
    }
    Ok(e.into_bytes())
}

/// Restores the core's section into `world`, which must have been built
/// from the same scenario (same settings, bodies and indices).
pub fn restore(world: &mut World, bytes: &[u8]) -> Result<(), CheckpointError> {
    let mut d = Decoder::new(bytes, "core section");
    let time = SimTime {
        step: d.u64()?,
        time: d.f64()?,
    };
    let gravity = Gravity(d.vec2()?);
    let dt = TimeStep(d.f64()?);
    let control = get_control(&mut d)?;
    let diagnostics = get_diagnostics(&mut d)?;
    let guards = get_guards(&mut d)?;
    let n = d.len(16)?;
    let mut saved = Vec::with_capacity(n);
    for _ in 0..n {
        saved.push((d.str()?, d.str()?));
    }
    let ours = settings(world);
    for (name, text) in &saved {
        match ours.iter().find(|(n, _)| n == name) {
            Some((_, t)) if t == text => {}
            Some((_, t)) => {
                return Err(CheckpointError::Mismatch(format!(
                    "the {name} differs: the checkpoint has {text}, this world {t}"
                )));
            }
            None => return Err(CheckpointError::Mismatch(format!("unknown setting `{name}`"))),
        }
    }
    if let Some((name, _)) = ours.iter().find(|(n, _)| !saved.iter().any(|(s, _)| s == n)) {
        return Err(CheckpointError::Mismatch(format!(
            "the {name} is set in this world but not in the checkpoint"
        )));
    }
    let n = d.len(PARTICLE_BYTES)?;
    let mut particles = Vec::with_capacity(n);
    for _ in 0..n {
        let id = d.u32()?;
        let shape = Shape {
            a: d.f64()?,
            b: d.f64()?,
        };
        let pose = Pose {
            position: d.vec2()?,
            angle: d.f64()?,
            axis: d.vec2()?,
        };
        let velocity = Velocity {
            linear: d.vec2()?,
            angular: d.f64()?,
        };
        let displacement = Displacement {
            linear: d.vec2()?,
            angular: d.f64()?,
        };
        let mass = MassProperties {
            mass: d.f64()?,
            inertia: d.f64()?,
        };
        let material = MaterialId(u16::from(d.u8()?) | (u16::from(d.u8()?) << 8));
        let force = Force {
            force: d.vec2()?,
            moment: d.f64()?,
        };
        particles.push(SavedParticle {
            id,
            shape,
            pose,
            velocity,
            displacement,
            mass,
            material,
            force,
            contacts: get_contacts(&mut d)?,
            wall_contacts: get_contacts(&mut d)?,
        });
    }
    let n = d.len(8)?;
    let mut walls = Vec::with_capacity(n);
    for _ in 0..n {
        let (start, end, normal) = (d.vec2()?, d.vec2()?, d.vec2()?);
        let material = d.u32()?;
        let material = MaterialId(u16::try_from(material).map_err(|_| d.error("wall material out of range"))?);
        let body = WallBody {
            segment: sabo_geom::Wall { start, end, normal },
            material,
            effective_length: d.opt_f64()?,
            velocity: d.vec2()?,
            displacement: d.vec2()?,
            active: d.bool()?,
        };
        let load = WallLoad {
            force: d.vec2()?,
            contacts: d.u32()?,
        };
        walls.push((body, load));
    }
    if rolling_on(world) {
        for p in &mut particles {
            for (c, ..) in p.contacts.iter_mut().chain(p.wall_contacts.iter_mut()) {
                c.springs.rolling = d.f64()?;
            }
        }
    }
    if !d.is_done() {
        return Err(d.error("bytes after the last wall"));
    }
    // Everything decoded: only now touch the world. The particles are
    // found by their stable ids, since the world was built in spawn order
    // and the checkpoint is in the index order at the time it was taken;
    // each gets back the index it had then.
    let particle_ids = by_index::<ParticleId>(world, |i| i.0)?;
    let wall_ids = by_index::<WallIndex>(world, |i| i.0)?;
    if particle_ids.len() != particles.len() || wall_ids.len() != walls.len() {
        return Err(CheckpointError::Mismatch(format!(
            "the checkpoint has {} particles and {} walls, this world {} and {}",
            particles.len(),
            walls.len(),
            particle_ids.len(),
            wall_ids.len()
        )));
    }
    let mut seen = vec![false; particles.len()];
    for p in &particles {
        match seen.get_mut(p.id as usize) {
            Some(s) if !*s => *s = true,
            _ => {
                return Err(CheckpointError::Malformed(format!(
                    "particle id {} twice or out of range (0..{})",
                    p.id,
                    particles.len()
                )));
            }
        }
    }
    let mut lists = Vec::with_capacity(particles.len());
    for (k, p) in particles.into_iter().enumerate() {
        let mut r = world.entity_mut(particle_ids[p.id as usize]);
        r.insert((
            ParticleIndex(k as u32),
            p.shape,
            p.pose,
            p.velocity,
            p.displacement,
            p.mass,
            p.material,
            p.force,
        ));
        lists.push((p.contacts, p.wall_contacts));
    }
    world.resource_mut::<ContactStore>().replace(lists);
    // The candidate list is by index, and the indices may have changed;
    // the particle table goes into index order, as it was.
    world.resource_mut::<crate::broad_phase::BroadPhaseGrid>().invalidate();
    crate::reorder::sort_particle_table(world);
    for (id, (body, load)) in wall_ids.into_iter().zip(walls) {
        world.entity_mut(id).insert((body, load));
    }
    world.insert_resource(time);
    world.insert_resource(gravity);
    world.insert_resource(dt);
    world.insert_resource(control);
    world.insert_resource(diagnostics);
    world.insert_resource(guards);
    Ok(())
}
