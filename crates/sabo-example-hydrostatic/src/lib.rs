//! A user's own boundary load, outside the core (docs/writing-a-system.md
//! walks through this file): a back pressure that varies linearly with
//! height, `p(y) = p_bottom (surface - y) / (surface - bottom)` above the
//! frame's bottom and zero above `surface`, like the pressure of water
//! (or, with a coefficient, of a sand deposit) standing behind the frame.
//!
//! It reuses the core's definition of which particles are exposed on an
//! open side ([`sabo_core::loads::back_pressure::expose`]): in each band
//! of `band_height` the outermost particle gets the horizontal force `p(y)
//! h t`, `y` the middle of the band's exposed part, at its extreme point in
//! the band. A scenario names it as
//!
//! ```ron
//! Custom(name: "hydrostatic", params: (side: Left, pressure_at_bottom: "8 kPa", surface: "1 m", band_height: "2 cm"))
//! ```
//!
//! It is the one load model's example ([`sabo_scenario::loads::LoadPlugin`]):
//! a [`SaboPlugin`] (the system and the checkpoint section) and a
//! [`LoadPlugin`] (typed parameters, their check, switching one on), like
//! the core's back pressure, surcharge and servo wall.

use bevy_ecs::prelude::*;
use sabo_core::loads::back_pressure::{ExposureScratch, expose};
use sabo_runner::prelude::*;
use serde::{Deserialize, Serialize};

/// The name the load is registered under and scenarios use.
pub const NAME: &str = "hydrostatic";

/// The parameters in the scenario file (`params: (..)`), read by the
/// scenario loader into this type like any other part of the scenario:
/// units, enum variants (`Left`), an unknown field or a wrong value
/// refused at its line and column.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The open side loaded: `Left` or `Right`.
    pub side: Side,
    /// The pressure at the frame's bottom (>= 0).
    pub pressure_at_bottom: Pressure,
    /// Height of the free surface, where the pressure is zero (above the
    /// frame's bottom).
    pub surface: Length,
    /// Height of the bands (> 0).
    pub band_height: Length,
    /// Lower end of the loaded range. Default: the frame rectangle's
    /// bottom (written as a plain value: `bottom: "0.1 m"`).
    #[serde(default)]
    pub bottom: Option<Length>,
}

/// The load's settings in the world: a component of its own entity
/// (serde, so a checkpoint can store it).
#[derive(Component, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct HydrostaticPressure {
    /// The exposure search (side, bands, bottom); its pressure is unused.
    pub exposure: BackPressure,
    /// Pressure at the bottom (Pa).
    pub pressure_at_bottom_pa: f64,
    /// Height of the surface (m).
    pub surface_m: f64,
}

impl HydrostaticPressure {
    /// The pressure at height `y` (Pa): linear from the bottom to zero at
    /// the surface, zero above it.
    pub fn pressure_at(&self, y: f64) -> f64 {
        let depth = (self.surface_m - y).max(0.0);
        self.pressure_at_bottom_pa * depth / (self.surface_m - self.exposure.bottom_m)
    }
}

/// The system, in [`BoundaryLoads`]: for each hydrostatic load, the
/// exposed particle of every band gets `p(y) h t` at its extreme point.
/// It reads the step's snapshot of the bodies (positions do not change
/// before the integration), adds to [`Force`] (never overwrites: the
/// contact forces and gravity are already in it), and sums in band order,
/// so the result does not depend on the thread count. The scratch lives in
/// a `Local`, so no step allocates once warm.
pub fn apply_hydrostatic(
    thickness: Res<Thickness>,
    bodies: Res<BodySnapshot>,
    mut loads: Query<(&HydrostaticPressure, &mut LoadRecord)>,
    mut particles: Query<(&ParticleIndex, &mut Force)>,
    mut scratch: Local<(ExposureScratch, Vec<(DVec2, f64)>)>,
) {
    let (exposure, per_particle) = &mut *scratch;
    for (load, mut record) in &mut loads {
        expose(&load.exposure, &bodies.ellipse, exposure);
        per_particle.clear();
        per_particle.resize(bodies.len(), (DVec2::ZERO, 0.0));
        let push = -load.exposure.side.outward();
        let mut total = LoadRecord::default();
        for band in &exposure.exposed {
            let lo = load.exposure.bottom_m + band.band as f64 * load.exposure.band_height_m;
            let p = load.pressure_at(lo + 0.5 * band.height_m);
            let f = DVec2::new(push * p * band.height_m * thickness.0, 0.0);
            let r = band.point - bodies.ellipse[band.particle as usize].center;
            let slot = &mut per_particle[band.particle as usize];
            slot.0 += f;
            slot.1 += r.perp_dot(f);
            total.force_n += f;
            total.exposed_height_m += band.height_m;
            total.bands += 1;
        }
        total.pressure_pa = if total.exposed_height_m > 0.0 {
            total.force_n.x.abs() / (total.exposed_height_m * thickness.0)
        } else {
            0.0
        };
        for (i, mut force) in &mut particles {
            let (f, m) = per_particle[i.0 as usize];
            if f != DVec2::ZERO {
                let force = force.bypass_change_detection();
                force.force += f;
                force.moment += m;
                total.particles += 1;
            }
        }
        *record.bypass_change_detection() = total;
    }
}

/// The load kind: registered with the runner
/// (`Runner::new().with_load(Hydrostatic)`).
#[derive(Clone, Copy, Debug, Default)]
pub struct Hydrostatic;

impl SaboPlugin for Hydrostatic {
    /// The system, after the core's loads, and the load's entities in
    /// checkpoints (a resumed run rebuilds the world from the scenario,
    /// where a load switched on in a stage before the checkpoint does not
    /// exist yet: the entities travel in the checkpoint instead).
    fn build(&self, sim: &mut Simulation) {
        sim.add_systems(apply_hydrostatic.in_set(BoundaryLoads).after(CoreLoads));
        sim.add_load_checkpoint::<HydrostaticPressure>(NAME);
    }
}

impl Hydrostatic {
    /// The bottom of the loaded range (m): `bottom`, or the frame
    /// rectangle's bottom.
    fn bottom(p: &Params, scenario: &sabo_scenario::Scenario) -> Option<f64> {
        p.bottom
            .map(|b| b.si())
            .or_else(|| scenario.frame.rectangle.as_ref().map(|r| r.origin.1.si()))
    }
}

impl LoadPlugin for Hydrostatic {
    type Params = Params;

    fn kind(&self) -> &'static str {
        NAME
    }

    fn check(&self, p: &Params, ctx: &CheckContext, c: &mut Checks) {
        c.non_negative("pressure_at_bottom", p.pressure_at_bottom);
        c.positive("band_height", p.band_height);
        match Self::bottom(p, ctx.scenario) {
            None => c.push(
                "bottom",
                "is missing and the frame has no rectangle to take it from; allowed: a height, e.g. `bottom: \"0 m\"`",
            ),
            Some(bottom) if p.surface.si().is_nan() || p.surface.si() <= bottom => c.push(
                "surface",
                format!(
                    "{} is not above the bottom {bottom} m; allowed: a height above it",
                    p.surface
                ),
            ),
            Some(_) => {}
        }
    }

    fn switch_on(&self, p: &Params, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String> {
        let bottom = Self::bottom(p, ctx.scenario).ok_or("no bottom (the check refuses this)")?;
        let load = HydrostaticPressure {
            exposure: BackPressure {
                side: p.side,
                pressure_pa: Ramp::constant(0.0),
                band_height_m: p.band_height.si(),
                bottom_m: bottom,
                top_m: p.surface.si(),
            },
            pressure_at_bottom_pa: p.pressure_at_bottom.si(),
            surface_m: p.surface.si(),
        };
        sim.spawn_load(NAME, ctx.label, load);
        Ok(())
    }
}
