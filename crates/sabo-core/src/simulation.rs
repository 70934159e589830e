//! The public API: build a world (materials, particles, walls), add
//! systems, step it, read results.

use bevy_ecs::prelude::*;
use bevy_ecs::system::ScheduleSystem;
use glam::DVec2;
use sabo_geom::ContactMethod;

use crate::broad_phase::BroadPhaseGrid;
use crate::checkpoint::{CORE_SECTION, Checkpoint, CheckpointError};
use crate::contact_lists::GeometryMethod;
use crate::contact_store::{ContactStore, owned_by_smaller};
use crate::force_sums::ForceAccumulator;
use crate::guards::{GuardLimits, Guards};
use crate::parallel::ParallelThreshold;
use crate::snapshot::{BodySnapshot, WallSnapshot};
use crate::timing::SetTiming;
use crate::{
    ContactDetail, ContactLaw, ContactLawParams, ContactState, Diagnostics, Displacement, Force, Gravity, Integrator,
    IntegratorKind, MassProperties, Material, MaterialId, Materials, ParticleId, ParticleIndex, Pose, RunControl,
    RunEnd, Shape, SimTime, Stiffness, Thickness, TimeStep, Velocity, WallBody, WallIndex, WallLoad,
};

use crate::guards::DT_WARN_FRACTION;

/// Settings of a simulation that are not bodies.
#[derive(Clone, Debug, PartialEq)]
pub struct SimulationConfig {
    /// Time step `dt` (s).
    pub dt: f64,
    /// Gravitational acceleration (m/s^2).
    pub gravity: DVec2,
    /// Slab thickness `t` (m).
    pub thickness: f64,
    /// The contact law.
    pub law: ContactLaw,
    /// The time-stepping scheme.
    pub integrator: Integrator,
    /// The ellipse contact method.
    pub method: ContactMethod,
    /// Rest criterion and time limit.
    pub control: RunControl,
    /// Worker threads for the parallel loops; `None`: all cores.
    pub threads: Option<usize>,
    /// Problem size above which loops go parallel.
    pub parallel_threshold: usize,
    /// The numerical guards' thresholds.
    pub guards: GuardLimits,
    /// Rolling resistance at the contacts; `None` (default): none, the
    /// paper's law.
    pub rolling: Option<crate::RollingResistance>,
    /// Cundall's local damping coefficient `alpha` in `[0, 1)`
    /// ([`crate::LocalDamping`]); 0 (default): off.
    pub local_damping: f64,
    /// When the particles are reordered for memory locality
    /// ([`crate::Reordering`]; moves results by round-off only).
    pub reorder: crate::Reordering,
}

impl Default for SimulationConfig {
    fn default() -> Self {
        Self {
            dt: 1e-4,
            gravity: Gravity::default().0,
            thickness: 1.0,
            law: ContactLaw::default(),
            integrator: Integrator::default(),
            method: ContactMethod::default(),
            control: RunControl::default(),
            threads: None,
            parallel_threshold: crate::DEFAULT_PARALLEL_THRESHOLD,
            guards: GuardLimits::default(),
            rolling: None,
            local_damping: 0.0,
            reorder: crate::Reordering::default(),
        }
    }
}

/// A particle to add.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleSpec {
    /// Shape (semi-axes).
    pub shape: Shape,
    /// Centre (m).
    pub position: DVec2,
    /// Orientation of the major axis (rad).
    pub angle: f64,
    /// Initial velocity.
    pub velocity: Velocity,
    /// Material.
    pub material: MaterialId,
}

impl ParticleSpec {
    /// A particle at rest.
    pub fn new(shape: Shape, position: DVec2, angle: f64, material: MaterialId) -> Self {
        Self {
            shape,
            position,
            angle,
            velocity: Velocity::default(),
            material,
        }
    }
}

/// A wall to add: the segment from `start` to `end`, the fill on its left.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallSpec {
    /// Start of the segment (m).
    pub start: DVec2,
    /// End of the segment (m).
    pub end: DVec2,
    /// Material.
    pub material: MaterialId,
    /// Effective length for eq. 19 (see [`WallBody::effective_length`]).
    pub effective_length: Option<f64>,
    /// Prescribed velocity (m/s).
    pub velocity: DVec2,
}

impl WallSpec {
    /// A fixed wall from `start` to `end` (fill on the left).
    pub fn fixed(start: DVec2, end: DVec2, material: MaterialId) -> Self {
        Self {
            start,
            end,
            material,
            effective_length: None,
            velocity: DVec2::ZERO,
        }
    }
}

/// Something a user cannot build.
#[derive(Debug, Clone, PartialEq)]
pub enum BuildError {
    /// A wall whose ends coincide.
    ZeroLengthWall,
    /// A material index not in the table.
    UnknownMaterial(u16),
    /// A non-finite or non-positive size, mass or step.
    Invalid(String),
}

impl std::fmt::Display for BuildError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::ZeroLengthWall => write!(f, "a wall's two ends coincide"),
            Self::UnknownMaterial(m) => write!(f, "material {m} is not defined"),
            Self::Invalid(s) => write!(f, "{s}"),
        }
    }
}

impl std::error::Error for BuildError {}

/// A plugin: adds systems, resources and checkpoint sections to a
/// [`Simulation`] (bevy's plugin pattern). The core's loads are plugins
/// ([`crate::loads`]); a load of a user's own is one too, with the
/// scenario's side of it in `sabo_scenario::loads::LoadPlugin`
/// (docs/writing-a-system.md).
pub trait SaboPlugin {
    /// Adds the plugin's systems, resources and checkpoint sections.
    fn build(&self, sim: &mut Simulation);

    /// The plugin's name: a world adds a plugin of one name once
    /// ([`Simulation::add_plugin`]). Default: the type's name.
    fn name(&self) -> &str {
        std::any::type_name::<Self>()
    }
}

impl<P: SaboPlugin + ?Sized> SaboPlugin for &P {
    fn build(&self, sim: &mut Simulation) {
        (**self).build(sim);
    }

    fn name(&self) -> &str {
        (**self).name()
    }
}

/// The state of one particle, for reading results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParticleState {
    /// The particle's stable id ([`ParticleId`]): its number in spawn order.
    pub id: u32,
    /// Its current slot in the step's arrays ([`ParticleIndex`]), which a
    /// reordering changes.
    pub index: u32,
    /// Shape.
    pub shape: Shape,
    /// Pose.
    pub pose: Pose,
    /// Velocity.
    pub velocity: Velocity,
    /// Mass properties.
    pub mass: MassProperties,
    /// Resultant force and moment of the last step.
    pub force: Force,
}

/// A particle-particle contact named by the particles' ids
/// ([`Simulation::pair_contacts`]): `i < j`, and the record and detail seen
/// from `i` (normal from `i` towards `j`, `state.force_on_owner` the force
/// on `i`, `state.partner == j`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairContact {
    /// The particle with the smaller id.
    pub i: u32,
    /// The other particle's id.
    pub j: u32,
    /// The contact's record, seen from `i`.
    pub state: ContactState,
    /// The contact's report detail, seen from `i`.
    pub detail: ContactDetail,
}

/// Saves a plugin's state into its checkpoint section.
pub type SavePart = fn(&mut World) -> Vec<u8>;
/// Restores a plugin's state from its checkpoint section.
pub type LoadPart = fn(&mut World, &[u8]) -> Result<(), String>;

/// A plugin's checkpoint section: its name and how to save and load it.
#[derive(Clone, Copy, Debug)]
struct CheckpointPart {
    name: &'static str,
    save: SavePart,
    load: LoadPart,
}

/// A DEM world and its step schedule.
pub struct Simulation {
    world: World,
    schedule: bevy_ecs::schedule::Schedule,
    pool: Option<rayon::ThreadPool>,
    particles: u32,
    walls: u32,
    checked: bool,
    parts: Vec<CheckpointPart>,
    plugins: std::collections::BTreeSet<String>,
}

impl Simulation {
    /// A world with no bodies, the given settings and material table.
    pub fn new(config: SimulationConfig, materials: Vec<Material>) -> Self {
        let mut world = World::new();
        world.insert_resource(SimTime::default());
        world.insert_resource(Gravity(config.gravity));
        world.insert_resource(TimeStep(config.dt));
        world.insert_resource(Thickness(config.thickness));
        world.insert_resource(ContactLawParams(config.law));
        world.insert_resource(crate::RollingResistanceParams(config.rolling));
        world.insert_resource(crate::LocalDamping(config.local_damping));
        world.insert_resource(config.reorder);
        world.insert_resource(crate::reorder::TableUnsorted::default());
        world.init_resource::<crate::reorder::ReorderScratch>();
        world.insert_resource(crate::PrescribedMotions::default());
        world.insert_resource(Materials(materials));
        world.insert_resource(IntegratorKind(config.integrator));
        world.insert_resource(GeometryMethod(config.method));
        world.insert_resource(config.control);
        world.insert_resource(Diagnostics::default());
        world.insert_resource(crate::LoadsUnsettled::default());
        world.insert_resource(BodySnapshot::default());
        world.insert_resource(WallSnapshot::default());
        world.insert_resource(BroadPhaseGrid::default());
        world.insert_resource(ForceAccumulator::default());
        world.insert_resource(crate::contact_store::ContactStore::default());
        world.insert_resource(crate::guards::StepTotals::default());
        world.insert_resource(Guards {
            limits: config.guards,
            ..Guards::default()
        });
        let mut threshold = config.parallel_threshold;
        let mut builder = rayon::ThreadPoolBuilder::new();
        if let Some(n) = config.threads {
            builder = builder.num_threads(n.max(1));
        }
        let pool = match builder.build() {
            Ok(p) => Some(p),
            Err(e) => {
                tracing::warn!("no thread pool ({e}); running serially");
                threshold = usize::MAX;
                None
            }
        };
        if config.threads == Some(1) {
            threshold = usize::MAX;
        }
        world.insert_resource(ParallelThreshold(threshold));
        Self {
            world,
            schedule: crate::schedule::step_schedule(),
            pool,
            particles: 0,
            walls: 0,
            checked: false,
            parts: Vec::new(),
            plugins: std::collections::BTreeSet::new(),
        }
    }

    fn material(&self, id: MaterialId) -> Result<Material, BuildError> {
        self.world
            .resource::<Materials>()
            .0
            .get(id.0 as usize)
            .copied()
            .ok_or(BuildError::UnknownMaterial(id.0))
    }

    /// Adds a particle; its mass is `rho pi a b t` and its inertia `m (a^2 +
    /// b^2) / 4` from its material's density.
    pub fn add_particle(&mut self, spec: ParticleSpec) -> Result<Entity, BuildError> {
        let material = self.material(spec.material)?;
        let Shape { a, b } = spec.shape;
        if !(a.is_finite() && b.is_finite() && a > 0.0 && b > 0.0) {
            return Err(BuildError::Invalid(format!(
                "particle semi-axes must be finite and positive, got a = {a}, b = {b}"
            )));
        }
        if !(spec.position.is_finite() && spec.angle.is_finite()) {
            return Err(BuildError::Invalid("particle position and angle must be finite".into()));
        }
        let thickness = self.world.resource::<Thickness>().0;
        let pose = Pose::new(spec.position, spec.angle);
        let e = pose.ellipse(&spec.shape);
        let mass = e.mass(material.density, thickness);
        if !(mass.is_finite() && mass > 0.0) {
            return Err(BuildError::Invalid(format!(
                "particle mass must be positive, got {mass} kg"
            )));
        }
        let (index, id) = (ParticleIndex(self.particles), ParticleId(self.particles));
        self.particles += 1;
        Ok(self
            .world
            .spawn((
                (index, id, spec.shape, pose, spec.velocity, Displacement::default()),
                (
                    MassProperties {
                        mass,
                        inertia: e.moment_of_inertia(mass),
                    },
                    spec.material,
                    Force::default(),
                ),
            ))
            .id())
    }

    /// Prescribes the motion of particle `id` ([`ParticleId`], its number
    /// in spawn order): from the next step on it
    /// moves at the constant `velocity` whatever the forces on it (zero: a
    /// fixed particle, e.g. a support of a statics setup or a rough base).
    /// Its contacts load the other bodies as any particle's do; it is left
    /// out of the rest criterion's and the energy guard's sums
    /// (docs/physics.md section 5, "Prescribed motion"). A setting, like
    /// the bodies: a checkpoint does not carry it.
    pub fn prescribe_motion(&mut self, id: u32, velocity: Velocity) -> Result<(), BuildError> {
        if id >= self.particles {
            return Err(BuildError::Invalid(format!(
                "no particle {id} to prescribe the motion of ({} particles)",
                self.particles
            )));
        }
        if !(velocity.linear.is_finite() && velocity.angular.is_finite()) {
            return Err(BuildError::Invalid("a prescribed velocity must be finite".into()));
        }
        let n = self.particles as usize;
        let mut p = self.world.resource_mut::<crate::PrescribedMotions>();
        p.0.resize(n, None);
        p.0[id as usize] = Some(velocity);
        // Its velocity from the start, so that the first step's contacts and
        // the energies see it.
        let mut q = self.world.query::<(&ParticleId, &mut Velocity)>();
        for (i, mut v) in q.iter_mut(&mut self.world) {
            if i.0 == id {
                *v = velocity;
            }
        }
        Ok(())
    }

    /// Adds a wall.
    pub fn add_wall(&mut self, spec: WallSpec) -> Result<Entity, BuildError> {
        self.material(spec.material)?;
        let segment = sabo_geom::Wall::new(spec.start, spec.end).ok_or(BuildError::ZeroLengthWall)?;
        let index = WallIndex(self.walls);
        self.walls += 1;
        let body = WallBody {
            segment,
            material: spec.material,
            effective_length: spec.effective_length,
            velocity: spec.velocity,
            displacement: DVec2::ZERO,
            active: true,
        };
        Ok(self.world.spawn((index, body, WallLoad::default())).id())
    }

    /// Removes the wall of index `index` from the contact detection (e.g.
    /// at a stage start): from the next step on it touches no particle and
    /// carries no load; it keeps its index, so other walls' indices and
    /// contacts are unchanged. Returns false if there is no such wall.
    pub fn remove_wall(&mut self, index: u32) -> bool {
        let mut q = self.world.query::<(&WallIndex, &mut WallBody)>();
        for (i, mut body) in q.iter_mut(&mut self.world) {
            if i.0 == index {
                body.active = false;
                body.velocity = DVec2::ZERO;
                return true;
            }
        }
        false
    }

    /// Puts the wall of index `index` (back) in place: from the next step
    /// on it touches the particles again (the opposite of
    /// [`Simulation::remove_wall`], e.g. a wall a stage adds). Returns false
    /// if there is no such wall.
    pub fn place_wall(&mut self, index: u32) -> bool {
        let mut q = self.world.query::<(&WallIndex, &mut WallBody)>();
        for (i, mut body) in q.iter_mut(&mut self.world) {
            if i.0 == index {
                body.active = true;
                return true;
            }
        }
        false
    }

    /// Every wall's body as it is now (moved, removed), by wall index.
    pub fn wall_bodies(&mut self) -> Vec<WallBody> {
        let mut q = self.world.query::<(&WallIndex, &WallBody)>();
        let mut out: Vec<_> = q.iter(&self.world).map(|(i, b)| (i.0, *b)).collect();
        out.sort_by_key(|(i, _)| *i);
        out.into_iter().map(|(_, b)| b).collect()
    }

    /// Every particle's ellipse at its current pose, by id.
    pub fn particle_ellipses(&mut self) -> Vec<sabo_geom::Ellipse> {
        self.particle_states()
            .iter()
            .map(|p| p.pose.ellipse(&p.shape))
            .collect()
    }

    /// Every load's label and record of the last step, in label order.
    pub fn load_records(&mut self) -> Vec<(crate::LoadLabel, crate::LoadRecord)> {
        let mut q = self.world.query::<(&crate::LoadLabel, &crate::LoadRecord)>();
        let mut out: Vec<_> = q.iter(&self.world).map(|(l, r)| (l.clone(), *r)).collect();
        out.sort_by(|a, b| a.0.0.cmp(&b.0.0));
        out
    }

    /// Adds systems to the step schedule: the plugin point. Put a load in
    /// [`crate::BoundaryLoads`] after the core's loads, e.g.
    /// `sim.add_systems(push.in_set(BoundaryLoads).after(CoreLoads))`.
    pub fn add_systems<M>(&mut self, systems: impl IntoScheduleConfigs<ScheduleSystem, M>) -> &mut Self {
        self.schedule.add_systems(systems);
        self
    }

    /// Checks that no two systems of the step schedule with conflicting
    /// access (e.g. two loads adding to `Force`) are left unordered
    /// (bevy's ambiguity detection as an error; the rule is at
    /// [`crate::BoundaryLoads`]). Call it on a new world, after adding the
    /// plugins' systems and before the first step; the error lists each
    /// unordered pair and what they both touch.
    pub fn check_system_order(&mut self) -> Result<(), String> {
        use bevy_ecs::schedule::{LogLevel, ScheduleBuildSettings};
        self.schedule.set_build_settings(ScheduleBuildSettings {
            ambiguity_detection: LogLevel::Error,
            ..ScheduleBuildSettings::default()
        });
        let built = self.schedule.initialize(&mut self.world).map(|_| ());
        self.schedule.set_build_settings(ScheduleBuildSettings::default());
        built.map_err(|e| e.to_string(self.schedule.graph(), &self.world))
    }

    /// Configures system sets of the step schedule (ordering a user's own
    /// sets against the core's).
    pub fn configure_sets<M>(
        &mut self,
        sets: impl IntoScheduleConfigs<bevy_ecs::schedule::InternedSystemSet, M>,
    ) -> &mut Self {
        self.schedule.configure_sets(sets);
        self
    }

    /// Replaces the executor of the step schedule, bevy's single-threaded
    /// one by default (`schedule.rs` says why). For measurements only:
    /// `cargo xtask bench --executor` sets
    /// [`bevy_ecs::schedule::MultiThreadedExecutor`] this way to compare the
    /// two.
    pub fn set_executor(&mut self, executor: impl bevy_ecs::schedule::SystemExecutor + 'static) -> &mut Self {
        self.schedule.set_executor(executor);
        self
    }

    /// Measures the wall-clock time of each system set from now on, read
    /// with [`Simulation::set_timing`] (benchmarks; off by default). Calling
    /// it again only resets the totals.
    pub fn enable_set_timing(&mut self) {
        if self.world.get_resource::<SetTiming>().is_none() {
            crate::timing::add_stamps(&mut self.schedule);
        }
        self.world.insert_resource(SetTiming::default());
    }

    /// The time per system set since [`Simulation::enable_set_timing`] (or
    /// the last reset), `None` when timing is off.
    pub fn set_timing(&self) -> Option<&SetTiming> {
        self.world.get_resource::<SetTiming>()
    }

    /// Adds a plugin, once: a plugin whose [`SaboPlugin::name`] was added
    /// before is not built again (its systems would act twice).
    pub fn add_plugin(&mut self, plugin: impl SaboPlugin) -> &mut Self {
        if self.plugins.insert(plugin.name().to_string()) {
            plugin.build(self);
        }
        self
    }

    /// Whether a plugin named `name` was added ([`SaboPlugin::name`]).
    pub fn has_plugin(&self, name: &str) -> bool {
        self.plugins.contains(name)
    }

    /// Spawns a load entity: the load's component (or bundle) `load` with
    /// its [`crate::LoadKind`] `kind`, its [`crate::LoadLabel`] `label` and
    /// a zero [`crate::LoadRecord`] for its system to fill each step. The
    /// load's plugin must be added for it to act.
    pub fn spawn_load(&mut self, kind: &str, label: &str, load: impl Bundle) -> Entity {
        self.world
            .spawn((
                load,
                crate::LoadKind(kind.to_string()),
                crate::LoadLabel(label.to_string()),
                crate::LoadRecord::default(),
            ))
            .id()
    }

    /// Registers the load component `C`'s entities for checkpoints in the
    /// section `name`, through serde ([`crate::loads::saved`]): what a load
    /// plugin calls in its [`SaboPlugin::build`].
    pub fn add_load_checkpoint<C>(&mut self, name: &'static str) -> &mut Self
    where
        C: bevy_ecs::component::Component + Clone + serde::Serialize + serde::de::DeserializeOwned,
    {
        self.add_checkpoint_part(name, crate::loads::saved::save::<C>, crate::loads::saved::restore::<C>)
    }

    /// The ECS world (read).
    pub fn world(&self) -> &World {
        &self.world
    }

    /// The ECS world (write): resources, components, spawning.
    pub fn world_mut(&mut self) -> &mut World {
        &mut self.world
    }

    /// Time and step count.
    pub fn time(&self) -> SimTime {
        *self.world.resource::<SimTime>()
    }

    /// The run diagnostics.
    pub fn diagnostics(&self) -> &Diagnostics {
        self.world.resource::<Diagnostics>()
    }

    /// Number of particles.
    pub fn particle_count(&self) -> usize {
        self.particles as usize
    }

    /// The largest stiffness any contact can have: eq. 19 at its clamp
    /// `x = min_x` for the stiffest pair of materials that can touch
    /// (particle-particle and particle-wall; two walls never do), or the
    /// constant.
    pub fn max_stiffness(&mut self) -> f64 {
        let law = self.world.resource::<ContactLawParams>().0;
        match law.stiffness {
            Stiffness::Constant { normal } => normal,
            Stiffness::Paper => {
                let compliance = |world: &World, id: MaterialId| {
                    world
                        .resource::<Materials>()
                        .0
                        .get(id.0 as usize)
                        .map_or(f64::INFINITY, Material::compliance)
                };
                let mut q = self.world.query::<(&MaterialId, &ParticleIndex)>();
                let particle = q
                    .iter(&self.world)
                    .map(|(m, _)| compliance(&self.world, *m))
                    .fold(f64::INFINITY, f64::min);
                let mut w = self.world.query::<&WallBody>();
                let wall = w
                    .iter(&self.world)
                    .map(|b| compliance(&self.world, b.material))
                    .fold(f64::INFINITY, f64::min);
                // The stiffest contact: the two smallest compliances that can meet.
                let c_sum = (2.0 * particle).min(particle + wall);
                let term = 1.0 / 3.0 + law.clamp.min_x.ln();
                let thickness = self.world.resource::<Thickness>().0;
                thickness / (std::f64::consts::FRAC_2_PI * c_sum * term)
            }
        }
    }

    /// The critical time step `2 sqrt(m_min / k_max)` (docs/physics.md section
    /// 5) of the current bodies; infinite with no particles.
    pub fn critical_time_step(&mut self) -> f64 {
        let m_min = self
            .world
            .query::<&MassProperties>()
            .iter(&self.world)
            .map(|m| m.mass)
            .fold(f64::INFINITY, f64::min);
        2.0 * (m_min / self.max_stiffness()).sqrt()
    }

    fn check_time_step(&mut self) {
        self.checked = true;
        let crit = self.critical_time_step();
        self.world.resource_mut::<Guards>().critical_time_step = crit;
        let dt = self.world.resource::<TimeStep>().0;
        if dt > DT_WARN_FRACTION * crit {
            let msg = format!(
                "time step {dt:e} s is above {DT_WARN_FRACTION} of the critical step {crit:e} s = 2 sqrt(m_min/k_max); \
                 the run may be unstable"
            );
            tracing::warn!("{msg}");
            self.world.resource_mut::<Diagnostics>().warnings.push(msg);
        }
    }

    /// Runs one step of the schedule.
    pub fn step(&mut self) {
        if !self.checked {
            self.check_time_step();
        }
        // Small worlds run on the calling thread: handing the step to the
        // pool costs two context switches, more than the step itself.
        let parallel = self.particles as usize >= self.world.resource::<ParallelThreshold>().0;
        let (schedule, world) = (&mut self.schedule, &mut self.world);
        match &self.pool {
            Some(pool) if parallel => pool.install(|| schedule.run(world)),
            _ => schedule.run(world),
        }
    }

    /// Steps until the run ends (rest, time limit or divergence) and says
    /// which ended it.
    pub fn run(&mut self) -> RunEnd {
        loop {
            self.step();
            if let Some(end) = self.diagnostics().end {
                return end;
            }
        }
    }

    /// Registers a plugin's state for checkpoints: `save` writes it into
    /// the section `name`, `load` reads it back on restore (a plugin whose
    /// systems keep state of their own, e.g. a load controller or a random
    /// generator, must register it, or a resumed run departs from an
    /// uninterrupted one). The core's own section is
    /// [`crate::checkpoint::CORE_SECTION`].
    pub fn add_checkpoint_part(&mut self, name: &'static str, save: SavePart, load: LoadPart) -> &mut Self {
        self.parts.retain(|p| p.name != name);
        self.parts.push(CheckpointPart { name, save, load });
        self
    }

    /// Whether a checkpoint section `name` is registered
    /// ([`Simulation::add_checkpoint_part`]).
    pub fn has_checkpoint_part(&self, name: &str) -> bool {
        self.parts.iter().any(|p| p.name == name)
    }

    /// A checkpoint of everything that decides the world's future: the
    /// core's section ([`crate::checkpoint::world`]) and every registered
    /// plugin part. Take it between steps.
    pub fn checkpoint(&mut self) -> Result<Checkpoint, CheckpointError> {
        let mut c = Checkpoint::new();
        c.insert(CORE_SECTION, crate::checkpoint::world::capture(&mut self.world)?);
        for p in &self.parts {
            c.insert(p.name, (p.save)(&mut self.world));
        }
        Ok(c)
    }

    /// Restores `checkpoint` into this world, which must have been built
    /// from the same settings and bodies (the same scenario, with the same
    /// plugins). From then on it steps bit for bit as the world the
    /// checkpoint was taken from. Every registered part must have a
    /// section.
    pub fn restore(&mut self, checkpoint: &Checkpoint) -> Result<(), CheckpointError> {
        let core = checkpoint
            .get(CORE_SECTION)
            .ok_or_else(|| CheckpointError::Malformed(format!("no `{CORE_SECTION}` section")))?;
        for p in &self.parts {
            if checkpoint.get(p.name).is_none() {
                return Err(CheckpointError::Mismatch(format!(
                    "no section `{}` for the plugin that registered it",
                    p.name
                )));
            }
        }
        crate::checkpoint::world::restore(&mut self.world, core)?;
        for p in &self.parts {
            let bytes = checkpoint.get(p.name).unwrap_or_default();
            (p.load)(&mut self.world, bytes)
                .map_err(|e| CheckpointError::Malformed(format!("section `{}`: {e}", p.name)))?;
        }
        // The time-step check runs before the first step; a restored world
        // past it has its warning in the restored diagnostics already.
        self.checked = self.time().step > 0;
        Ok(())
    }

    /// Every particle's state, by id.
    pub fn particle_states(&mut self) -> Vec<ParticleState> {
        let mut q = self.world.query::<(
            &ParticleId,
            &ParticleIndex,
            &Shape,
            &Pose,
            &Velocity,
            &MassProperties,
            &Force,
        )>();
        let mut out: Vec<ParticleState> = q
            .iter(&self.world)
            .map(|(id, i, s, p, v, m, f)| ParticleState {
                id: id.0,
                index: i.0,
                shape: *s,
                pose: *p,
                velocity: *v,
                mass: *m,
                force: *f,
            })
            .collect();
        out.sort_by_key(|p| p.id);
        out
    }

    /// How far the particles' current order is from the band order of
    /// their positions ([`crate::reorder::current_disorder`]): near 0 for
    /// an order that follows the positions, near 1 for a random one.
    pub fn particle_disorder(&mut self) -> f64 {
        crate::reorder::current_disorder(&mut self.world)
    }

    /// Each particle's id ([`ParticleId`]) by its current index.
    pub fn particle_ids(&mut self) -> Vec<u32> {
        let mut q = self.world.query::<(&ParticleIndex, &ParticleId)>();
        let mut ids = vec![0; self.particles as usize];
        for (i, id) in q.iter(&self.world) {
            if let Some(slot) = ids.get_mut(i.0 as usize) {
                *slot = id.0;
            }
        }
        ids
    }

    /// Every particle-particle contact of the last step, named by the
    /// particles' ids and seen from the one with the smaller id
    /// ([`PairContact`]), sorted by `(i, j)`: the same whatever the
    /// particles' current order ([`crate::reorder`]).
    pub fn pair_contacts(&mut self) -> Vec<PairContact> {
        let ids = self.particle_ids();
        let store = self.world.resource::<ContactStore>();
        let mut out: Vec<PairContact> = store
            .iter_particle_contacts()
            .map(|(owner, c, d)| {
                let (i, (state, detail, _)) = owned_by_smaller(
                    ids[owner as usize],
                    ids[c.partner as usize],
                    c,
                    d,
                    sabo_geom::WarmStart::default(),
                );
                PairContact {
                    i,
                    j: state.partner,
                    state,
                    detail,
                }
            })
            .collect();
        out.sort_unstable_by_key(|c| (c.i, c.j));
        out
    }

    /// Every particle-wall contact of the last step as `(particle id,
    /// record, detail)` (the record's partner is the wall index), sorted by
    /// particle id, then wall.
    pub fn wall_contacts(&mut self) -> Vec<(u32, ContactState, ContactDetail)> {
        let ids = self.particle_ids();
        let store = self.world.resource::<ContactStore>();
        let mut out: Vec<_> = store
            .iter_wall_contacts()
            .map(|(owner, c, d)| (ids[owner as usize], *c, *d))
            .collect();
        out.sort_unstable_by_key(|(p, c, _)| (*p, c.partner));
        out
    }

    /// Every wall's load of the last step, by wall index.
    pub fn wall_loads(&mut self) -> Vec<WallLoad> {
        let mut q = self.world.query::<(&WallIndex, &WallLoad)>();
        let mut out: Vec<_> = q.iter(&self.world).map(|(i, l)| (i.0, l.clone())).collect();
        out.sort_by_key(|(i, _)| *i);
        out.into_iter().map(|(_, l)| l).collect()
    }

    /// Total weight `sum m |g|` of the particles (N).
    pub fn total_weight(&mut self) -> f64 {
        let g = self.world.resource::<Gravity>().0.length();
        self.world
            .query::<&MassProperties>()
            .iter(&self.world)
            .map(|m| m.mass * g)
            .sum()
    }
}
