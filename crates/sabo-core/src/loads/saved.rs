//! A load kind's entities in a checkpoint, through serde: every entity
//! with the load's component `C`, with its [`LoadKind`], [`LoadLabel`]
//! and [`LoadRecord`], in query order, as RON text (RON writes every
//! `f64` in Rust's shortest form, which reads back to the same bits,
//! infinities and NaN included).
//!
//! Restoring despawns the world's entities with `C` and spawns the saved
//! ones in the saved order, so the load's system visits them, and adds
//! their forces, in the same order as before. A resumed run rebuilds the
//! world from its scenario, where a load switched on in a stage before
//! the checkpoint does not exist yet: the entities travel here instead.
//! Register a kind with [`crate::Simulation::add_load_checkpoint`].

use bevy_ecs::prelude::*;
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::{LoadKind, LoadLabel, LoadRecord};

/// One saved load entity: its component and, where it has them, its kind,
/// label and record.
type Saved<C> = (C, Option<LoadKind>, Option<LoadLabel>, Option<LoadRecord>);

/// The checkpoint writer of the load component `C`
/// ([`crate::SavePart`]). Plain data cannot fail to serialise; were it to,
/// the empty section is refused on restore with a message.
pub fn save<C: Component + Clone + Serialize>(world: &mut World) -> Vec<u8> {
    let mut query = world.query::<(&C, Option<&LoadKind>, Option<&LoadLabel>, Option<&LoadRecord>)>();
    let saved: Vec<Saved<C>> = query
        .iter(world)
        .map(|(c, k, l, r)| (c.clone(), k.cloned(), l.cloned(), r.copied()))
        .collect();
    ron::to_string(&saved).map(String::into_bytes).unwrap_or_default()
}

/// The checkpoint reader of the load component `C`
/// ([`crate::LoadPart`]): decodes first, so a bad section changes nothing,
/// then replaces the world's entities with `C` by the saved ones.
pub fn restore<C: Component + DeserializeOwned>(world: &mut World, bytes: &[u8]) -> Result<(), String> {
    let text = std::str::from_utf8(bytes).map_err(|e| e.to_string())?;
    let saved: Vec<Saved<C>> = ron::from_str(text).map_err(|e| e.to_string())?;
    let old: Vec<Entity> = world.query_filtered::<Entity, With<C>>().iter(world).collect();
    for e in old {
        world.despawn(e);
    }
    for (load, kind, label, record) in saved {
        let mut e = world.spawn(load);
        if let Some(k) = kind {
            e.insert(k);
        }
        if let Some(l) = label {
            e.insert(l);
        }
        if let Some(r) = record {
            e.insert(r);
        }
    }
    Ok(())
}
