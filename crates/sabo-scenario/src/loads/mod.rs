//! Boundary loads of a scenario: the one load model (docs/writing-a-system.md).
//!
//! A kind of load is a [`LoadPlugin`]: a [`SaboPlugin`] (its systems and
//! its checkpoint section in the world) with the scenario's side of it:
//! its parameters as a type of its own ([`LoadPlugin::Params`]), read
//! from the scenario file by the loader (errors with file, line and
//! column), their check ([`LoadPlugin::check`]) and switching one load on
//! ([`LoadPlugin::switch_on`]). The core's back pressure, surcharge and
//! servo wall are its implementations ([`back_pressure`], [`surcharge`],
//! [`servo_wall`], on the core's plugins), and so is a user's own (the
//! example crate `sabo-example-hydrostatic`).
//!
//! A [`LoadRegistry`] holds a program's load kinds by name: the core's
//! three always, a program's own registered with
//! `sabo_runner::Runner::with_load`. A scenario names the core's with
//! their variants (`BackPressure(..)`, `Surcharge(..)`, `ServoWall(..)`)
//! and any kind as `Custom(name: "..", params: (..))`.
//!
//! For a run, [`add_load_plugins`] adds the plugin of every kind the
//! scenario uses, once, before the first step; [`switch_on`] switches a
//! load on at the start of the run or of a stage. A ramp starts at the
//! switch-on time; a ramp `from: WallAtRest(wall)` starts from the wall's
//! load at that moment, measured before the stage removes any wall (the
//! runner's stage driver passes it in).

pub mod back_pressure;
pub mod servo_wall;
pub mod surcharge;

use std::any::Any;
use std::borrow::Cow;
use std::collections::{BTreeMap, BTreeSet};
use std::sync::Arc;

use sabo_core::loads::Ramp;
use sabo_core::{SaboPlugin, Simulation, WallLoad};
use sabo_geom::Ellipse;
use serde::de::DeserializeOwned;

use crate::LoadedScenario;
use crate::build::NamedWall;
use crate::checks::Checks;
use crate::error::Diagnostic;
use crate::schema::{Load, RampDef, RampFrom, Scenario};
use crate::spans::{Position, SpanIndex};

/// A kind of boundary load: the one extension trait for loads, the core's
/// and a user's (docs/writing-a-system.md).
///
/// The [`SaboPlugin`] half adds the kind's systems (in
/// [`sabo_core::BoundaryLoads`]) and its checkpoint section
/// ([`Simulation::add_load_checkpoint`]); the runner adds it once per run,
/// before the first step, when the scenario uses the kind. This half reads
/// the scenario: the parameters, their check, and switching one load on.
pub trait LoadPlugin: SaboPlugin + Send + Sync + 'static {
    /// The parameters in the scenario file, deserialized by the loader
    /// like any other part of the scenario: units as everywhere
    /// ([`crate::units`]), an `Option` field written as its value, unknown
    /// fields refused where the type says `deny_unknown_fields`, each
    /// error at its file, line and column.
    type Params: DeserializeOwned + Clone + Send + Sync + 'static;

    /// The kind's name: `Custom(name: ..)` in a scenario, the load's
    /// `kind` in `summary.json` ([`sabo_core::LoadKind`]), and the name
    /// of its checkpoint section.
    fn kind(&self) -> &'static str;

    /// Checks the parameters against the scenario, before any run (`sabo
    /// check` too): each problem at a field of the parameters
    /// (`checks.push("pressure", "..; allowed: ..")`). Default: nothing
    /// beyond what deserializing checked.
    fn check(&self, params: &Self::Params, ctx: &CheckContext, checks: &mut Checks) {
        let _ = (params, ctx, checks);
    }

    /// Switches one load on: spawns its entity with
    /// [`Simulation::spawn_load`] (its component, `self.kind()`,
    /// `ctx.label`), whose system then fills its [`sabo_core::LoadRecord`]
    /// every step.
    fn switch_on(&self, params: &Self::Params, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String>;
}

/// What a load's check sees of the scenario.
pub struct CheckContext<'a> {
    /// The scenario, as written (defaults that depend on other fields are
    /// not filled in yet).
    pub scenario: &'a Scenario,
    /// The walls' names, in world order.
    pub walls: &'a [String],
    /// The walls not in place when the load switches on: removed by this
    /// or an earlier stage, or added by a later one.
    pub not_in_place: &'a BTreeSet<String>,
}

impl CheckContext<'_> {
    /// Checks a wall named in field `field`: it exists and is in place.
    pub fn check_wall(&self, checks: &mut Checks, field: &str, wall: &str) {
        if !self.walls.iter().any(|w| w == wall) {
            checks.push(
                field,
                format!("wall `{wall}` does not exist; allowed: {}", self.walls.join(", ")),
            );
        } else if self.not_in_place.contains(wall) {
            checks.push(
                field,
                format!(
                    "wall `{wall}` is not in place (removed by this or an earlier stage, or added by a later one); \
                     allowed: a wall in place"
                ),
            );
        }
    }

    /// Checks a ramp (`ramp` at field `ramp`): its time `>= 0` and the wall
    /// of a `WallAtRest` start.
    pub fn check_ramp(&self, checks: &mut Checks, ramp: &Option<RampDef>) {
        let Some(r) = ramp else { return };
        checks.non_negative("ramp.time", r.time);
        if let RampFrom::WallAtRest(w) = &r.from
            && !self.walls.contains(w)
        {
            checks.push(
                "ramp.from",
                format!("wall `{w}` does not exist; allowed: {}", self.walls.join(", ")),
            );
        }
    }
}

/// What a load gets when it is switched on.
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

impl LoadContext<'_> {
    /// The index of the wall named `name`.
    pub(crate) fn wall_index(&self, name: &str) -> Result<usize, String> {
        self.walls
            .iter()
            .position(|w| w.name == name)
            .ok_or_else(|| format!("wall `{name}` does not exist"))
    }

    /// The normal force of the fill on wall `k` at rest before the switch-on
    /// (N, along the wall's outward normal; zero for an unknown wall).
    pub fn rest_force(&self, k: usize) -> f64 {
        match (self.at_rest.get(k), self.walls.get(k)) {
            (Some(l), Some(w)) => normal_force(w, l),
            _ => 0.0,
        }
    }

    /// The slab thickness `t` (m).
    pub fn thickness(&self) -> f64 {
        self.scenario.thickness.si()
    }

    /// The ramp `ramp` to `target` starting now; a `from: WallAtRest(wall)`
    /// start is `start(wall's index)` (e.g. [`Self::rest_force`], or that
    /// force as a pressure). No ramp: `target` at once.
    pub fn ramp(&self, ramp: &Option<RampDef>, target: f64, start: impl Fn(usize) -> f64) -> Result<Ramp, String> {
        let Some(r) = ramp else {
            return Ok(Ramp::constant(target));
        };
        let from = match &r.from {
            RampFrom::Zero => 0.0,
            RampFrom::WallAtRest(name) => start(self.wall_index(name)?),
        };
        Ok(Ramp {
            start_s: self.time_s,
            duration_s: r.time.si(),
            from,
            to: target,
        })
    }
}

/// A load's parameters as the scenario gives them: the core's loads'
/// variants already typed, a `Custom` load's as RON text.
enum ParamsRef<'a> {
    /// A variant's definition (`BackPressure(..)`).
    Given(&'a dyn Any),
    /// `Custom(params: ..)`'s text; where it starts in the file.
    Text(&'a str, Option<Position>),
}

/// A [`LoadPlugin`] with its parameters' type erased, as the registry
/// holds it.
trait DynLoad: Send + Sync {
    fn add_to(&self, sim: &mut Simulation);
    fn check(&self, params: ParamsRef, prefix: &str, spans: &SpanIndex, ctx: &CheckContext) -> Vec<Diagnostic>;
    fn switch_on(&self, params: ParamsRef, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String>;
}

/// `L`'s parameters from `params`; `prefix` their field path.
fn typed<'a, L: LoadPlugin>(
    load: &L,
    params: ParamsRef<'a>,
    prefix: &str,
    spans: &SpanIndex,
) -> Result<Cow<'a, L::Params>, Diagnostic> {
    match params {
        ParamsRef::Given(p) => p.downcast_ref::<L::Params>().map(Cow::Borrowed).ok_or_else(|| {
            Diagnostic::new(
                prefix,
                format!(
                    "the load kind `{}` of this program reads other parameters than the scenario's variant; allowed: \
                     `Custom(name: \"{}\", params: (..))` with its own",
                    load.kind(),
                    load.kind()
                ),
            )
        }),
        ParamsRef::Text(text, origin) => crate::parse::deserialize_at(text, prefix, origin, spans).map(Cow::Owned),
    }
}

impl<L: LoadPlugin> DynLoad for L {
    fn add_to(&self, sim: &mut Simulation) {
        sim.add_plugin(self);
    }

    fn check(&self, params: ParamsRef, prefix: &str, spans: &SpanIndex, ctx: &CheckContext) -> Vec<Diagnostic> {
        match typed(self, params, prefix, spans) {
            Ok(p) => {
                let mut checks = Checks::at(prefix);
                LoadPlugin::check(self, &p, ctx, &mut checks);
                checks.into_diagnostics()
            }
            Err(d) => vec![d],
        }
    }

    fn switch_on(&self, params: ParamsRef, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String> {
        let p = typed(self, params, "params", &SpanIndex::default())
            .map_err(|d| format!("load `{}`, {}: {}", LoadPlugin::kind(self), d.path, d.message))?;
        LoadPlugin::switch_on(self, &p, ctx, sim)
    }
}

/// The load kinds a program knows, by name: the core's three and the
/// program's own.
#[derive(Clone)]
pub struct LoadRegistry {
    loads: BTreeMap<&'static str, Arc<dyn DynLoad>>,
}

impl std::fmt::Debug for LoadRegistry {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_set().entries(self.loads.keys()).finish()
    }
}

impl Default for LoadRegistry {
    fn default() -> Self {
        Self::new()
    }
}

impl LoadRegistry {
    /// The core's loads: `back_pressure`, `surcharge`, `servo_wall`.
    pub fn new() -> Self {
        let mut r = Self { loads: BTreeMap::new() };
        r.register(sabo_core::BackPressurePlugin);
        r.register(sabo_core::SurchargePlugin);
        r.register(sabo_core::ServoWallPlugin);
        r
    }

    /// Registers `load` under [`LoadPlugin::kind`]; a later one of the same
    /// name replaces an earlier, a core one too (its scenario variant then
    /// reaches the program's load, which must read the same parameters).
    pub fn register(&mut self, load: impl LoadPlugin) {
        self.loads.insert(LoadPlugin::kind(&load), Arc::new(load));
    }

    /// Whether a kind named `kind` is registered.
    pub fn contains(&self, kind: &str) -> bool {
        self.loads.contains_key(kind)
    }

    /// The registered kinds' names, in order.
    pub fn kinds(&self) -> impl Iterator<Item = &'static str> + '_ {
        self.loads.keys().copied()
    }

    /// The registered names for messages: `` `a`, `b` ``.
    pub(crate) fn describe_names(&self) -> String {
        self.loads
            .keys()
            .map(|k| format!("`{k}`"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Load {
    /// The load's kind: the registered name it reaches.
    pub fn kind(&self) -> &str {
        match self {
            Load::BackPressure(_) => sabo_core::BackPressure::KIND,
            Load::Surcharge(_) => sabo_core::Surcharge::KIND,
            Load::ServoWall(_) => sabo_core::ServoWall::KIND,
            Load::Custom(c) => &c.name,
        }
    }

    /// The field path of the parameters under the load's own path: the
    /// variant's fields are the parameters of the core's loads.
    fn params_path(&self, path: &str) -> String {
        match self {
            Load::Custom(_) => format!("{path}.params"),
            _ => path.to_string(),
        }
    }

    fn params(&self, origin: Option<Position>) -> ParamsRef<'_> {
        match self {
            Load::BackPressure(b) => ParamsRef::Given(b),
            Load::Surcharge(q) => ParamsRef::Given(q),
            Load::ServoWall(w) => ParamsRef::Given(w),
            Load::Custom(c) => ParamsRef::Text(c.params.get_ron(), origin),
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

/// Where the text `value` of the field at `key` starts in `src`: the first
/// occurrence of it after the field's key.
fn value_start(src: &str, key: Position, value: &str) -> Option<Position> {
    let line_start: usize = src.split_inclusive('\n').take(key.line - 1).map(str::len).sum();
    let key_at = line_start
        + src[line_start..]
            .chars()
            .take(key.col - 1)
            .map(char::len_utf8)
            .sum::<usize>();
    let at = key_at + src.get(key_at..)?.find(value)?;
    let before = &src[..at];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    Some(Position { line, col })
}

/// Checks the load at field path `path`: its kind is registered and its
/// parameters read and pass the kind's check. `src` and `spans` are the
/// scenario's text and index (for the position of a parameter's error).
pub fn check(
    load: &Load,
    path: &str,
    ctx: &CheckContext,
    registry: &LoadRegistry,
    src: &str,
    spans: &SpanIndex,
) -> Vec<Diagnostic> {
    let Some(kind) = registry.loads.get(load.kind()) else {
        return vec![Diagnostic::new(
            format!("{path}.name"),
            format!(
                "no load `{}` is registered with this program; allowed: {} (a program registers its own loads with \
                 `sabo_runner::Runner::with_load`, docs/writing-a-system.md)",
                load.kind(),
                registry.describe_names()
            ),
        )];
    };
    let prefix = load.params_path(path);
    let origin = match load {
        Load::Custom(c) => spans
            .exact(&prefix)
            .and_then(|key| value_start(src, key, c.params.get_ron())),
        _ => None,
    };
    kind.check(load.params(origin), &prefix, spans, ctx)
}

/// Adds the plugin of every load kind the scenario uses (its systems and
/// checkpoint section), once, to a new world.
pub fn add_load_plugins(s: &Scenario, registry: &LoadRegistry, sim: &mut Simulation) {
    for (_, load) in labelled(s) {
        if let Some(kind) = registry.loads.get(load.kind()) {
            kind.add_to(sim);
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

/// A force `f` (N) as a pressure on a length `l` of slab thickness `t`
/// (Pa): `f / (l t)`, zero on no length.
pub(crate) fn as_pressure(f: f64, l: f64, t: f64) -> f64 {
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
    let kind = registry
        .loads
        .get(load.kind())
        .ok_or_else(|| format!("no load `{}` is registered", load.kind()))?;
    let ctx = LoadContext {
        label,
        scenario: &loaded.scenario,
        walls: &loaded.walls,
        at_rest,
        time_s: sim.time().time,
    };
    kind.switch_on(load.params(None), &ctx, sim)
}
