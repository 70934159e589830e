//! The stage driver: a run as a sequence of stages, each with its own end
//! condition, walls removed and loads switched on at its start, and its
//! own results (docs/scenario.md, "stages").
//!
//! A scenario without `stages` is one unnamed stage: the scenario's own
//! loads switched on at t = 0 and its `end`, which is exactly the run
//! without stages. With stages, the scenario's own loads switch on at the
//! first stage's start, before the stage's own.
//!
//! Where the run stands is [`StageState`] (serializable, for checkpoints):
//! the stage index and its start time and step. `begin` starts a stage
//! on a world: it measures every wall's load (the at-rest loads ramps may
//! start from), removes the stage's walls, puts its added walls in place
//! (refusing one that would cut the fill), switches its loads on, and sets
//! the core's [`RunControl`] to the stage's end condition, its times
//! counted from the stage start.

use sabo_core::{Diagnostics, RestCriterion, RunControl, Simulation};
use sabo_scenario::LoadedScenario;
use sabo_scenario::loads::{self, LoadRegistry};
use sabo_scenario::schema::{EndCondition, Load, Scenario};
use serde::{Deserialize, Serialize};

/// One stage as the driver runs it.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedStage<'a> {
    /// The stage's name; `None` for the single stage of a scenario without
    /// stages.
    pub name: Option<&'a str>,
    /// Its end condition, times from its start.
    pub end: EndCondition,
    /// Walls removed at its start.
    pub remove_walls: &'a [String],
    /// Walls put in place at its start (absent until then).
    pub add_walls: &'a [String],
    /// Loads switched on at its start, with their labels.
    pub loads: Vec<(String, &'a Load)>,
}

/// The stages of `s` in order (one unnamed stage without `stages`).
pub fn plan(s: &Scenario) -> Vec<PlannedStage<'_>> {
    let own: Vec<(String, &Load)> = s
        .loads
        .iter()
        .enumerate()
        .map(|(k, l)| (format!("loads[{k}]"), l))
        .collect();
    if s.stages.is_empty() {
        return vec![PlannedStage {
            name: None,
            end: s.end,
            remove_walls: &[],
            add_walls: &[],
            loads: own,
        }];
    }
    let mut own = Some(own);
    s.stages
        .iter()
        .enumerate()
        .map(|(i, st)| {
            let mut loads = own.take().unwrap_or_default();
            loads.extend(
                st.loads
                    .iter()
                    .enumerate()
                    .map(|(k, l)| (format!("stages[{i}].loads[{k}]"), l)),
            );
            PlannedStage {
                name: Some(st.name.as_str()),
                end: st.end.unwrap_or(s.end),
                remove_walls: &st.remove_walls,
                add_walls: &st.add_walls,
                loads,
            }
        })
        .collect()
}

/// Where a run stands: the stage it is in and when that stage started.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct StageState {
    /// Index of the current stage, from 0.
    pub index: usize,
    /// Simulated time at the stage's start (s).
    pub start_time_s: f64,
    /// Steps taken before the stage's start.
    pub start_step: u64,
}

/// The core's run control for a stage's end condition, its times counted
/// from `start_s`.
pub(crate) fn run_control(end: &EndCondition, start_s: f64) -> RunControl {
    RunControl {
        rest: end.rest.map(|r| RestCriterion {
            energy_ratio: r.energy_ratio,
            force_ratio: r.force_ratio,
            hold_time: r.hold_time.si(),
            min_time: start_s + r.min_time.si(),
        }),
        time_limit: start_s + end.time_limit.si(),
    }
}

/// Starts stage `index` of `stages` on `sim` now: measures the walls'
/// loads, removes the stage's walls, switches its loads on, clears the
/// last stage's end and sets the stage's end condition.
pub(crate) fn begin(
    sim: &mut Simulation,
    loaded: &LoadedScenario,
    registry: &LoadRegistry,
    stages: &[PlannedStage<'_>],
    index: usize,
) -> Result<StageState, String> {
    let stage = &stages[index];
    let t = sim.time();
    let at_rest = sim.wall_loads();
    let index_of = |name: &str| {
        loaded
            .walls
            .iter()
            .position(|w| w.name == name)
            .ok_or_else(|| format!("wall `{name}` does not exist"))
    };
    for name in stage.remove_walls {
        sim.remove_wall(index_of(name)? as u32);
    }
    for name in stage.add_walls {
        let k = index_of(name)?;
        let segment = sim.wall_bodies()[k].segment;
        check_clear(name, &segment, &sim.particle_ellipses())?;
        sim.place_wall(k as u32);
    }
    for (label, load) in &stage.loads {
        loads::switch_on(load, label, sim, loaded, registry, &at_rest)
            .map_err(|e| format!("cannot switch on {label}: {e}"))?;
    }
    let world = sim.world_mut();
    world.insert_resource(run_control(&stage.end, t.time));
    let mut d = world.resource_mut::<Diagnostics>();
    d.end = None;
    d.rest_since = None;
    Ok(StageState {
        index,
        start_time_s: t.time,
        start_step: t.step,
    })
}

/// Refuses to put `wall` in place where it would touch or cut a particle
/// (or have one behind it within its extent, which it would push through):
/// it must go in clear of the fill.
fn check_clear(
    name: &str,
    seg: &sabo_core::sabo_geom::Wall,
    ellipses: &[sabo_core::sabo_geom::Ellipse],
) -> Result<(), String> {
    let along = seg.end - seg.start;
    for (i, e) in ellipses.iter().enumerate() {
        let u = (e.center - seg.start).dot(along) / along.length_squared();
        let behind = seg.signed_distance(e.center) < 0.0 && (0.0..=1.0).contains(&u);
        if behind || sabo_core::sabo_geom::ellipse_wall(e, seg).is_some() {
            return Err(format!(
                "wall `{}` cannot be added: particle {i} at ({:.4} m, {:.4} m) touches it or lies behind it; \
                 allowed: a wall clear of the fill when its stage starts (place it further out)",
                name, e.center.x, e.center.y
            ));
        }
    }
    Ok(())
}

/// The results folder of stage `index` named `name`: `stage-<k>-<name>`,
/// `k` from 1.
pub fn folder(index: usize, name: &str) -> String {
    format!("stage-{}-{name}", index + 1)
}
