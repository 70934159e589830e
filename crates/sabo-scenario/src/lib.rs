//! The sabo scenario file: schema (RON with serde), units, validation,
//! packings and spawning.
//!
//! A scenario names the particle material, wall materials, the frame, the
//! fill (how particles are generated), loads, the time step and integrator,
//! contact-law options, the end condition and the outputs
//! ([`schema::Scenario`]; the reference is `docs/scenario.md`). Loading one
//! ([`load_file`], [`load_str`]) goes:
//!
//! 1. parse the RON ([`ron`] with `implicit_some` and
//!    `unwrap_variant_newtypes`), unknown fields denied, units converted
//!    ([`units`]);
//! 2. check every value's range ([`validate::check_values`]);
//! 3. fill in the defaults that depend on other fields ([`resolve`]);
//! 4. generate the particles ([`packing`]), seeded;
//! 5. check them: no initial contacts, nothing outside the frame;
//! 6. check the time step against the core's critical step.
//!
//! Every problem is a [`Diagnostic`] with the file, line and column, the
//! field path and what is allowed; loading never panics. The result, a
//! [`LoadedScenario`], holds the resolved scenario (write it with
//! [`to_ron_string`]: all defaults filled in, SI units) and builds the
//! [`sabo_core::Simulation`].

pub mod build;
pub mod checks;
pub mod error;
pub mod help;
pub mod loads;
pub mod packing;
pub mod parse;
pub mod resolve;
pub mod rng;
pub mod schema;
pub mod spans;
pub mod units;
pub mod validate;

use std::path::Path;

use sabo_core::{BuildError, ParticleSpec, Simulation};
use units::short;

pub use build::NamedWall;
pub use error::{Diagnostic, ErrorKind, ScenarioError};
pub use schema::Scenario;
pub use spans::{Position, SpanIndex};

/// What a program that loads scenarios or writes a load kind needs, in one
/// import: `use sabo_scenario::prelude::*;`. Loading and its errors, the
/// load model's scenario side ([`loads::LoadPlugin`] and its contexts),
/// the problems collector, and the quantities with units (but
/// `units::Velocity` and `units::Stiffness`, whose names the core's
/// component and law take: write them with their module).
pub mod prelude {
    pub use crate::checks::Checks;
    pub use crate::loads::{CheckContext, LoadContext, LoadPlugin, LoadRegistry};
    pub use crate::units::{Acceleration, Angle, AngularVelocity, Density, Length, Pressure, Time};
    pub use crate::{
        Diagnostic, LoadOptions, LoadedScenario, NamedWall, Scenario, ScenarioError, load_file, load_file_with,
        load_str, load_str_with, to_ron_string,
    };
}

/// The RON extensions every scenario is read with: `implicit_some` (write
/// `x` for `Some(x)`) and `unwrap_variant_newtypes` (write `Lattice(grain:
/// ..)` for `Lattice((grain: ..))`).
pub fn ron_extensions() -> ron::extensions::Extensions {
    ron::extensions::Extensions::IMPLICIT_SOME | ron::extensions::Extensions::UNWRAP_VARIANT_NEWTYPES
}

/// Limits of a load, and the program's own boundary loads.
#[derive(Clone, Debug)]
pub struct LoadOptions {
    /// Most particles a scenario may generate.
    pub max_particles: usize,
    /// The load kinds the scenario may name: the core's and the
    /// program's own (`Custom(name: ..)`).
    pub custom_loads: loads::LoadRegistry,
}

/// Default limit on the particle count: a million, beyond what a run on
/// one machine finishes in hours.
pub const DEFAULT_MAX_PARTICLES: usize = 1_000_000;

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            max_particles: DEFAULT_MAX_PARTICLES,
            custom_loads: loads::LoadRegistry::new(),
        }
    }
}

/// A scenario that loaded and validated: resolved, with its particles.
#[derive(Clone, Debug, PartialEq)]
pub struct LoadedScenario {
    /// The file it came from, as named to the loader.
    pub file: String,
    /// The resolved scenario (every default filled in).
    pub scenario: Scenario,
    /// The generated particles, packing by packing.
    pub particles: Vec<ParticleSpec>,
    /// The walls, in world order, named.
    pub walls: Vec<NamedWall>,
    /// The prescribed motion of each particle, by index (`Some(v)`: it
    /// moves at `v`, zero for a fixed one); empty when every particle is
    /// free.
    pub motions: Vec<Option<sabo_core::Velocity>>,
    /// The critical time step `2 sqrt(m_min / k_max)` (s) of the core.
    pub critical_time_step: f64,
    /// Warnings (e.g. a forced time step above the stability margin).
    pub warnings: Vec<String>,
}

impl LoadedScenario {
    /// Builds the world; `threads` as in [`sabo_core::SimulationConfig::threads`].
    pub fn simulation(&self, threads: Option<usize>) -> Result<Simulation, BuildError> {
        let mut sim = build::simulation(&self.scenario, &self.particles, &self.walls, threads)?;
        for (k, m) in self.motions.iter().enumerate() {
            if let Some(v) = m {
                sim.prescribe_motion(k as u32, *v)?;
            }
        }
        Ok(sim)
    }

    /// Total weight of the particles `sum m |g|` (N), from their shapes.
    pub fn total_weight(&self) -> f64 {
        let s = &self.scenario;
        self.particles
            .iter()
            .map(|p| {
                std::f64::consts::PI
                    * p.shape.a
                    * p.shape.b
                    * s.thickness.si()
                    * s.material.density.si()
                    * s.gravity.si()
            })
            .sum()
    }
}

/// Parses `src` into a [`Scenario`] (serde defaults applied, nothing else
/// checked), with the index of its field positions.
pub fn parse_str(src: &str, file: &str) -> Result<(Scenario, SpanIndex), ScenarioError> {
    let spans = SpanIndex::new(src);
    match parse::deserialize_at::<Scenario>(src, "", Some(Position { line: 1, col: 1 }), &spans) {
        Ok(s) => Ok((s, spans)),
        Err(d) => Err(ScenarioError::invalid(file, vec![d])),
    }
}

/// Loads and validates a scenario from its text; `file` names it in
/// messages.
pub fn load_str(src: &str, file: &str) -> Result<LoadedScenario, ScenarioError> {
    load_str_with(src, file, &LoadOptions::default())
}

/// [`load_str`] with limits.
pub fn load_str_with(src: &str, file: &str, options: &LoadOptions) -> Result<LoadedScenario, ScenarioError> {
    let (raw, spans) = parse_str(src, file)?;
    let fail = |mut ds: Vec<Diagnostic>| {
        for d in &mut ds {
            if d.position.is_none() {
                d.position = spans.locate(&d.path);
            }
        }
        ScenarioError::invalid(file, ds)
    };
    let mut problems = validate::check_values(&raw);
    problems.extend(validate::check_loads_and_stages(
        &raw,
        &options.custom_loads,
        src,
        &spans,
    ));
    if !problems.is_empty() {
        return Err(fail(problems));
    }
    let scenario = resolve::resolve(&raw);
    let walls = build::walls(&scenario);
    let segments: Vec<sabo_geom::Wall> = walls.iter().map(|w| w.segment).collect();
    let mut particles = Vec::new();
    let mut origins = Vec::new();
    let mut problems = Vec::new();
    for (k, p) in scenario.fill.iter().enumerate() {
        let budget = options.max_particles.saturating_sub(particles.len());
        match packing::generate(k, p, &segments, budget) {
            Ok(ps) => {
                origins.extend((0..ps.len()).map(|index| packing::Origin { packing: k, index }));
                particles.extend(ps);
            }
            Err(d) => problems.push(d),
        }
    }
    if !problems.is_empty() {
        return Err(fail(problems));
    }
    let problems = validate::check_particles(&scenario, &particles, &origins, &walls);
    if !problems.is_empty() {
        return Err(fail(problems));
    }
    let mut warnings = Vec::new();
    let critical =
        critical_time_step(&scenario, &particles).map_err(|e| fail(vec![Diagnostic::new("", e.to_string())]))?;
    let dt = scenario.time.dt.si();
    let limit = sabo_core::DT_WARN_FRACTION * critical;
    if dt > limit {
        let what = format!(
            "dt = {} s is above {} of the critical step 2 sqrt(m_min / k_max) = {} s",
            short(dt),
            sabo_core::DT_WARN_FRACTION,
            short(critical)
        );
        if scenario.time.force_time_step {
            let w = format!("{what}; running anyway (`time.force_time_step: true`), the run may be unstable");
            tracing::warn!("{w}");
            warnings.push(w);
        } else {
            return Err(fail(vec![Diagnostic::new(
                "time.dt",
                format!(
                    "{what}; allowed: dt <= {} s, or `force_time_step: true` in `time` to run anyway",
                    short(limit)
                ),
            )]));
        }
    }
    let motions = build::motions(&scenario, &particles, &origins);
    Ok(LoadedScenario {
        file: file.to_string(),
        scenario,
        particles,
        walls,
        motions,
        critical_time_step: critical,
        warnings,
    })
}

/// The core's critical time step for these particles: a world with the
/// scenario's materials and law and the lightest particle alone, asked for
/// [`Simulation::critical_time_step`].
fn critical_time_step(s: &Scenario, particles: &[ParticleSpec]) -> Result<f64, BuildError> {
    let Some(lightest) = particles
        .iter()
        .min_by(|p, q| (p.shape.a * p.shape.b).total_cmp(&(q.shape.a * q.shape.b)))
    else {
        return Ok(f64::INFINITY);
    };
    let mut sim = build::simulation(s, std::slice::from_ref(lightest), &[], Some(1))?;
    Ok(sim.critical_time_step())
}

/// Loads and validates the scenario file at `path`.
pub fn load_file(path: &Path) -> Result<LoadedScenario, ScenarioError> {
    load_file_with(path, &LoadOptions::default())
}

/// [`load_file`] with limits.
pub fn load_file_with(path: &Path, options: &LoadOptions) -> Result<LoadedScenario, ScenarioError> {
    let name = path.display().to_string();
    let src = read_text(path, "scenario file")?;
    load_str_with(&src, &name, options)
}

/// Reads the text file at `path` (`what` names it in messages: "scenario
/// file", "sweep file"). A file that cannot be read is an I/O error (exit
/// code 1); one that is not UTF-8 text is bad input (exit code 2), named
/// with the line and column of its first byte that is not.
pub fn read_text(path: &Path, what: &str) -> Result<String, ScenarioError> {
    let name = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|e| ScenarioError::io(&name, format!("cannot read the {what}: {e}")))?;
    String::from_utf8(bytes).map_err(|e| {
        let good = &e.as_bytes()[..e.utf8_error().valid_up_to()];
        // Valid UTF-8 up to there: count lines and characters.
        let text = std::str::from_utf8(good).unwrap_or_default();
        let line = text.matches('\n').count() + 1;
        let col = text.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        let byte = e.as_bytes().get(good.len()).copied().unwrap_or(0);
        ScenarioError::invalid(
            &name,
            vec![Diagnostic {
                path: String::new(),
                position: Some(Position { line, col }),
                message: format!(
                    "the {what} is not UTF-8 text (byte 0x{byte:02X} here); allowed: a text file in UTF-8 (save \
                     it as UTF-8; RON strings hold any character)"
                ),
            }],
        )
    })
}

/// The resolved scenario as RON text: every field written, SI units, with a
/// header saying so. Loading it gives the same resolved scenario.
pub fn to_ron_string(s: &Scenario) -> String {
    to_ron_text(
        s,
        &format!(
            "// The resolved scenario `{}`, written by sabo {}: every default filled in, all\n\
             // quantities in SI units. `sabo run` on this file reproduces the run.\n",
            s.name,
            env!("CARGO_PKG_VERSION")
        ),
    )
}

/// `s` as RON text (every field written) after the comment lines
/// `header`; loading it gives `s` back.
pub fn to_ron_text(s: &Scenario, header: &str) -> String {
    let config = ron::ser::PrettyConfig::new()
        .extensions(ron_extensions())
        .struct_names(false)
        .indentor("    ".to_string());
    let body = match ron::ser::to_string_pretty(s, config) {
        Ok(b) => b,
        // The schema has only strings, numbers, lists, maps, options and
        // enums: serialization cannot fail; say so if it ever does.
        Err(e) => format!("// serialization failed: {e}\n"),
    };
    format!("{header}{body}\n")
}
