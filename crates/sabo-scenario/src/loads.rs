//! Loads of a scenario in a world: the registry of a program's own loads
//! ([`CustomLoad`], [`LoadRegistry`]) and switching a scenario's loads on
//! ([`switch_on`]) at the start of the run or of a stage.
//!
//! Switching on spawns the load's entity in the core (settings, a
//! [`LoadLabel`] and, for loads that push on particles, a [`LoadRecord`]).
//! A ramp starts at the switch-on time; a ramp `from: WallAtRest(wall)`
//! starts from the wall's load at that moment, measured before the stage
//! removes any wall (the runner's stage driver passes it in).

use std::collections::BTreeMap;
use std::sync::Arc;

use sabo_core::loads::{BackPressure, Ramp, ServoWall, ServoWallState, Side, Surcharge};
use sabo_core::{LoadLabel, LoadRecord, Simulation, WallLoad};
use sabo_geom::Ellipse;

use crate::LoadedScenario;
use crate::build::NamedWall;
use crate::schema::*;

/// What a load of a user's own gets when it is switched on.
pub struct LoadContext<'a> {
    /// The load's label in reports (`loads[0]`, `stages[1].loads[0]`).
    pub label: &'a str,
    /// The resolved scenario.
    pub scenario: &'a Scenario,
    /// The walls, in world order (a wall's index is its position here).
    pub walls: &'a [NamedWall],
    /// Each wall's load in the last step, before this stage removed any.
    pub at_rest: &'a [WallLoad],
    /// Simulated time of the switch-on (s): the start of its ramps.
    pub time_s: f64,
}

/// A load of a user's own, registered by name with the runner and named in
/// a scenario as `Custom(name: "...", params: ...)` (docs/writing-a-system.md).
pub trait CustomLoad: Send + Sync {
    /// Checks the parameters; the error says what is wrong and what is
    /// allowed. Called by `sabo check` and before a run.
    fn check(&self, params: &ron::Value) -> Result<(), String>;
    /// Adds the load's systems (in [`sabo_core::BoundaryLoads`]) to a new
    /// world, once per run, before the first step, whether or not a load of
    /// this kind is switched on yet.
    fn add_systems(&self, sim: &mut Simulation);
    /// Switches one load on: spawns its entity (with the settings from
    /// `params`, `LoadLabel(ctx.label)` and a `LoadRecord` to fill each step).
    fn switch_on(&self, params: &ron::Value, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String>;
}

/// The loads a program registered, by name.
#[derive(Clone, Default)]
pub struct LoadRegistry {
    loads: BTreeMap<String, Arc<dyn CustomLoad>>,
}

impl std::fmt::Debug for LoadRegistry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_set().entries(self.loads.keys()).finish()
    }
}

impl LoadRegistry {
    /// No loads.
    pub const fn new() -> Self {
        Self { loads: BTreeMap::new() }
    }

    /// Registers `load` under `name` (a later one replaces an earlier).
    pub fn register(&mut self, name: impl Into<String>, load: Arc<dyn CustomLoad>) {
        self.loads.insert(name.into(), load);
    }

    /// The load registered as `name`.
    pub fn get(&self, name: &str) -> Option<&dyn CustomLoad> {
        self.loads.get(name).map(|l| l.as_ref())
    }

    /// Every registered load, by name.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &dyn CustomLoad)> {
        self.loads.iter().map(|(n, l)| (n.as_str(), l.as_ref()))
    }

    /// The registered names for messages: `` `a`, `b` `` or "none".
    pub fn describe_names(&self) -> String {
        if self.loads.is_empty() {
            "none (this program registers no loads of its own)".to_string()
        } else {
            self.loads
                .keys()
                .map(|k| format!("`{k}`"))
                .collect::<Vec<_>>()
                .join(", ")
        }
    }
}

/// Every load of the scenario with its label: the scenario's own
/// (`loads[k]`), then each stage's (`stages[i].loads[k]`).
pub fn labelled(s: &Scenario) -> Vec<(String, &Load)> {
    let mut out: Vec<(String, &Load)> = s
        .loads
        .iter()
        .enumerate()
        .map(|(k, l)| (format!("loads[{k}]"), l))
        .collect();
    for (i, st) in s.stages.iter().enumerate() {
        out.extend(
            st.loads
                .iter()
                .enumerate()
                .map(|(k, l)| (format!("stages[{i}].loads[{k}]"), l)),
        );
    }
    out
}

/// Name of the surcharges' checkpoint section.
pub const SURCHARGE_PART: &str = "surcharge";

/// A surcharge entity in a checkpoint: settings, last record, label.
type SavedSurcharge = (Surcharge, LoadRecord, LoadLabel);

/// The surcharges' checkpoint writer: every surcharge entity, in query
/// order, as RON (serde; every `f64` written so it reads back to the same
/// bits).
fn save_surcharges(world: &mut sabo_core::bevy_ecs::world::World) -> Vec<u8> {
    let mut query = world.query::<(&Surcharge, &LoadRecord, &LoadLabel)>();
    let saved: Vec<SavedSurcharge> = query.iter(world).map(|(q, r, l)| (*q, *r, l.clone())).collect();
    ron::to_string(&saved).map(String::into_bytes).unwrap_or_default()
}

/// The surcharges' checkpoint reader: replaces the world's surcharge
/// entities by the saved ones, spawned in the saved order, so the system
/// visits them, and adds their forces, in the same order as before.
fn load_surcharges(world: &mut sabo_core::bevy_ecs::world::World, bytes: &[u8]) -> Result<(), String> {
    use sabo_core::bevy_ecs::prelude::{Entity, With};
    let text = std::str::from_utf8(bytes).map_err(|e| format!("surcharge loads: {e}"))?;
    let saved: Vec<SavedSurcharge> = ron::from_str(text).map_err(|e| format!("surcharge loads: {e}"))?;
    let old: Vec<Entity> = world.query_filtered::<Entity, With<Surcharge>>().iter(world).collect();
    for e in old {
        world.despawn(e);
    }
    for entity in saved {
        world.spawn(entity);
    }
    Ok(())
}

/// Adds what the scenario's loads need beyond the core's schedule, once:
/// the systems of every registered load the scenario uses, and the
/// surcharges' checkpoint section where the scenario has a surcharge (the
/// core's schedule holds its system).
pub fn add_custom_systems(s: &Scenario, registry: &LoadRegistry, sim: &mut Simulation) {
    if labelled(s).iter().any(|(_, l)| matches!(l, Load::Surcharge(_))) {
        sim.add_checkpoint_part(SURCHARGE_PART, save_surcharges, load_surcharges);
    }
    for (name, load) in registry.iter() {
        let used = labelled(s)
            .iter()
            .any(|(_, l)| matches!(l, Load::Custom(c) if c.name == name));
        if used {
            load.add_systems(sim);
        }
    }
}

/// The fill's top: the highest particle top (m).
pub fn fill_top(ellipses: &[Ellipse]) -> f64 {
    ellipses
        .iter()
        .map(|e| e.center.y + e.support_distance(sabo_core::DVec2::Y))
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The normal force of the fill on a wall: its load along the wall's
/// outward normal (N).
pub fn normal_force(wall: &NamedWall, load: &WallLoad) -> f64 {
    -load.force.dot(wall.segment.normal)
}

fn wall_index(walls: &[NamedWall], name: &str) -> Result<usize, String> {
    walls
        .iter()
        .position(|w| w.name == name)
        .ok_or_else(|| format!("wall `{name}` does not exist"))
}

/// The core's back pressure for `b` (its ramp still to set), switched on
/// over a fill of `ellipses`: the loaded range's top is `bottom + height`,
/// or without a `height` the fill's top now (fixed from then on).
pub fn back_pressure(s: &Scenario, b: &BackPressureDef, ellipses: &[Ellipse]) -> BackPressure {
    let bottom_m = b
        .bottom
        .map(|l| l.si())
        .or_else(|| s.frame.rectangle.as_ref().map(|r| r.origin.1.si()))
        .unwrap_or(0.0);
    let top_m = match b.height {
        Some(h) => bottom_m + h.si(),
        None => sabo_core::loads::back_pressure::fill_top(ellipses),
    };
    BackPressure {
        side: match b.side {
            SideChoice::Left => Side::Left,
            SideChoice::Right => Side::Right,
        },
        pressure_pa: Ramp::constant(b.pressure.si()),
        band_height_m: b.band_height.si(),
        bottom_m,
        top_m,
    }
}

/// The core's surcharge for `q` (its ramp still to set): the loaded range
/// `[left, left + width]`, by default the frame rectangle's.
pub fn surcharge(s: &Scenario, q: &SurchargeDef) -> Surcharge {
    let rect = s.frame.rectangle.as_ref();
    let left_m = q
        .left
        .map(|l| l.si())
        .or_else(|| rect.map(|r| r.origin.0.si()))
        .unwrap_or(0.0);
    let width_m = q
        .width
        .map(|w| w.si())
        .or_else(|| rect.map(|r| r.width.si()))
        .unwrap_or(0.0);
    Surcharge {
        pressure_pa: Ramp::constant(q.pressure.si()),
        band_width_m: q.band_width.si(),
        left_m,
        right_m: left_m + width_m,
    }
}

/// The ramp from `ramp` to `target` starting at `time_s`, its start value
/// `at_rest(wall)` for `from: WallAtRest(wall)`.
fn ramp(
    ramp: &Option<RampDef>,
    target: f64,
    time_s: f64,
    walls: &[NamedWall],
    at_rest: impl Fn(usize) -> f64,
) -> Result<Ramp, String> {
    let Some(r) = ramp else {
        return Ok(Ramp::constant(target));
    };
    let from = match &r.from {
        RampFrom::Zero => 0.0,
        RampFrom::WallAtRest(name) => at_rest(wall_index(walls, name)?),
    };
    Ok(Ramp {
        start_s: time_s,
        duration_s: r.time.si(),
        from,
        to: target,
    })
}

/// A force `f` (N) as a pressure on a length `l` of slab thickness `t`
/// (Pa): `f / (l t)`, zero on no length.
fn as_pressure(f: f64, l: f64, t: f64) -> f64 {
    if l > 0.0 { f / (l * t) } else { 0.0 }
}

/// Switches `load` on in `sim` now, labelled `label`; `at_rest` is every
/// wall's load in the last step before this stage removed any.
pub fn switch_on(
    load: &Load,
    label: &str,
    sim: &mut Simulation,
    loaded: &LoadedScenario,
    registry: &LoadRegistry,
    at_rest: &[WallLoad],
) -> Result<(), String> {
    let s = &loaded.scenario;
    let walls = &loaded.walls;
    let time_s = sim.time().time;
    let thickness = s.thickness.si();
    let rest_force = |k: usize| at_rest.get(k).map_or(0.0, |l| normal_force(&walls[k], l));
    match load {
        Load::BackPressure(b) => {
            let ellipses = sim.particle_ellipses();
            let mut core = back_pressure(s, b, &ellipses);
            let mut scratch = sabo_core::loads::back_pressure::ExposureScratch::default();
            sabo_core::loads::back_pressure::expose(&core, &ellipses, &mut scratch);
            let height: f64 = scratch.exposed.iter().map(|e| e.height_m).sum();
            // The wall's at-rest force as a pressure on the exposed height.
            let start = |k: usize| as_pressure(rest_force(k), height, thickness);
            core.pressure_pa = ramp(&b.ramp, b.pressure.si(), time_s, walls, start)?;
            sim.world_mut()
                .spawn((core, LoadRecord::default(), LoadLabel(label.to_string())));
        }
        Load::Surcharge(q) => {
            let mut core = surcharge(s, q);
            // A ramp from a wall's load at rest: that force as a pressure
            // on the loaded width.
            let width = core.loaded_width_m();
            let start = |k: usize| as_pressure(rest_force(k), width, thickness);
            core.pressure_pa = ramp(&q.ramp, q.pressure.si(), time_s, walls, start)?;
            sim.world_mut()
                .spawn((core, LoadRecord::default(), LoadLabel(label.to_string())));
        }
        Load::ServoWall(w) => {
            let k = wall_index(walls, &w.wall)?;
            let seg = walls[k].segment;
            let top = fill_top(&sim.particle_ellipses());
            let (lo, hi) = (seg.start.y.min(seg.end.y), seg.start.y.max(seg.end.y));
            let height = (top.min(hi) - lo).max(0.0);
            let target = w.pressure.si() * height * thickness;
            let servo = ServoWall {
                wall: k as u32,
                target_n: ramp(&w.ramp, target, time_s, walls, rest_force)?,
                max_speed_m_per_s: w.max_speed.si(),
                full_speed_error: w.full_speed_error,
                tolerance: w.tolerance,
            };
            sim.world_mut()
                .spawn((servo, ServoWallState::default(), LoadLabel(label.to_string())));
        }
        Load::Custom(c) => {
            let custom = registry
                .get(&c.name)
                .ok_or_else(|| format!("no load `{}` is registered", c.name))?;
            let ctx = LoadContext {
                label,
                scenario: s,
                walls,
                at_rest,
                time_s,
            };
            custom.switch_on(&c.params, &ctx, sim)?;
        }
    }
    Ok(())
}
