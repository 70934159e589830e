//! The core's boundary loads in a checkpoint ([`crate::loads`]): every
//! load entity with a core load component (back pressure, servo wall),
//! with its label, its record of the last step and the servo's state, in
//! query order. Restoring despawns the world's core load entities and
//! spawns the saved ones in the saved order, so the load systems visit
//! them, and add their forces, in the same order as before.
//!
//! A user's own load (a `CustomLoad`) keeps its state in components of its
//! own: it registers a checkpoint part
//! ([`crate::Simulation::add_checkpoint_part`]) and is left alone here.

use bevy_ecs::prelude::*;

use super::{CheckpointError, Decoder, Encoder};
use crate::loads::{BackPressure, LoadLabel, LoadRecord, Ramp, ServoWall, ServoWallState, Side};

fn put_ramp(e: &mut Encoder, r: &Ramp) {
    for v in [r.start_s, r.duration_s, r.from, r.to] {
        e.f64(v);
    }
}

fn get_ramp(d: &mut Decoder) -> Result<Ramp, CheckpointError> {
    Ok(Ramp {
        start_s: d.f64()?,
        duration_s: d.f64()?,
        from: d.f64()?,
        to: d.f64()?,
    })
}

/// One saved load entity.
struct SavedLoad {
    label: LoadLabel,
    back_pressure: Option<BackPressure>,
    servo: Option<(ServoWall, Option<ServoWallState>)>,
    record: Option<LoadRecord>,
}

type CoreLoads<'a> = (
    Entity,
    &'a LoadLabel,
    Option<&'a BackPressure>,
    Option<&'a ServoWall>,
    Option<&'a ServoWallState>,
    Option<&'a LoadRecord>,
);

/// Appends the core's load entities to `e`.
pub fn capture(world: &mut World, e: &mut Encoder) {
    let mut q = world.query::<CoreLoads>();
    let loads: Vec<_> = q
        .iter(world)
        .filter(|(_, _, b, s, ..)| b.is_some() || s.is_some())
        .collect();
    e.len(loads.len());
    for (_, label, back, servo, state, record) in loads {
        e.str(&label.0);
        e.bool(back.is_some());
        if let Some(b) = back {
            e.u8(match b.side {
                Side::Left => 0,
                Side::Right => 1,
            });
            put_ramp(e, &b.pressure_pa);
            e.f64(b.band_height_m);
            e.f64(b.bottom_m);
            e.f64(b.top_m);
        }
        e.bool(servo.is_some());
        if let Some(s) = servo {
            e.u32(s.wall);
            put_ramp(e, &s.target_n);
            for v in [s.max_speed_m_per_s, s.full_speed_error, s.tolerance] {
                e.f64(v);
            }
            e.bool(state.is_some());
            if let Some(st) = state {
                for v in [st.target_n, st.measured_n, st.speed_m_per_s] {
                    e.f64(v);
                }
            }
        }
        e.bool(record.is_some());
        if let Some(r) = record {
            e.f64(r.pressure_pa);
            e.vec2(r.force_n);
            e.f64(r.exposed_height_m);
            e.u32(r.bands);
            e.u32(r.particles);
        }
    }
}

/// A function that replaces the world's core load entities with the
/// decoded ones; decoding comes first so a bad section changes nothing.
pub type Apply = Box<dyn FnOnce(&mut World)>;

/// Decodes the loads from `d`; the returned function applies them.
pub fn decode(d: &mut Decoder) -> Result<Apply, CheckpointError> {
    // A load is at least its label length and three presence bytes.
    let n = d.len(11)?;
    let mut saved = Vec::with_capacity(n);
    for _ in 0..n {
        let label = LoadLabel(d.str()?);
        let back_pressure = if d.bool()? {
            let side = match d.u8()? {
                0 => Side::Left,
                1 => Side::Right,
                k => return Err(d.error(format!("unknown side {k}"))),
            };
            Some(BackPressure {
                side,
                pressure_pa: get_ramp(d)?,
                band_height_m: d.f64()?,
                bottom_m: d.f64()?,
                top_m: d.f64()?,
            })
        } else {
            None
        };
        let servo = if d.bool()? {
            let s = ServoWall {
                wall: d.u32()?,
                target_n: get_ramp(d)?,
                max_speed_m_per_s: d.f64()?,
                full_speed_error: d.f64()?,
                tolerance: d.f64()?,
            };
            let state = if d.bool()? {
                Some(ServoWallState {
                    target_n: d.f64()?,
                    measured_n: d.f64()?,
                    speed_m_per_s: d.f64()?,
                })
            } else {
                None
            };
            Some((s, state))
        } else {
            None
        };
        let record = if d.bool()? {
            Some(LoadRecord {
                pressure_pa: d.f64()?,
                force_n: d.vec2()?,
                exposed_height_m: d.f64()?,
                bands: d.u32()?,
                particles: d.u32()?,
            })
        } else {
            None
        };
        saved.push(SavedLoad {
            label,
            back_pressure,
            servo,
            record,
        });
    }
    Ok(Box::new(move |world: &mut World| {
        let mut q = world.query::<CoreLoads>();
        let old: Vec<Entity> = q
            .iter(world)
            .filter(|(_, _, b, s, ..)| b.is_some() || s.is_some())
            .map(|(e, ..)| e)
            .collect();
        for e in old {
            world.despawn(e);
        }
        for s in saved {
            let mut e = world.spawn(s.label);
            if let Some(b) = s.back_pressure {
                e.insert(b);
            }
            if let Some((servo, state)) = s.servo {
                e.insert(servo);
                if let Some(st) = state {
                    e.insert(st);
                }
            }
            if let Some(r) = s.record {
                e.insert(r);
            }
        }
    }))
}
