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
//! Custom(name: "hydrostatic", params: (side: "left", pressure_at_bottom: "8 kPa", surface: "1 m", band_height: "2 cm"))
//! ```

use bevy_ecs::prelude::*;
use sabo_core::loads::back_pressure::{ExposureScratch, expose};
use sabo_core::loads::{BackPressure, Ramp, Side};
use sabo_core::snapshot::BodySnapshot;
use sabo_core::{BoundaryLoads, CoreLoads, DVec2, Force, LoadLabel, LoadRecord, ParticleIndex, Simulation, Thickness};
use sabo_scenario::loads::{CustomLoad, LoadContext};
use sabo_scenario::units::{Length, Pressure};
use serde::{Deserialize, Serialize};

/// The name the load is registered under and scenarios use.
pub const NAME: &str = "hydrostatic";

/// The parameters in the scenario file (`params: (..)`), with units.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Params {
    /// The open side loaded: `"left"` or `"right"` (a string: parameters
    /// reach the load as a `ron::Value`, which keeps numbers, strings,
    /// lists and maps but not enum variant names).
    pub side: String,
    /// The pressure at the frame's bottom (>= 0).
    pub pressure_at_bottom: Pressure,
    /// Height of the free surface, where the pressure is zero (above the
    /// frame's bottom).
    pub surface: Length,
    /// Height of the bands (> 0).
    pub band_height: Length,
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

/// What the checkpoint part holds: every hydrostatic load entity
/// (settings, last record, label), in query order.
type SavedLoads = Vec<(HydrostaticPressure, LoadRecord, LoadLabel)>;

/// The checkpoint part's writer ([`Simulation::add_checkpoint_part`]): the
/// load entities as RON (its floats round-trip exactly: Rust's shortest
/// representation). Plain data cannot fail to serialise; were it to, the
/// empty section is refused on restore with a message.
fn save_loads(world: &mut World) -> Vec<u8> {
    let mut query = world.query::<(&HydrostaticPressure, &LoadRecord, &LoadLabel)>();
    let saved: SavedLoads = query.iter(world).map(|(h, r, l)| (*h, *r, l.clone())).collect();
    ron::to_string(&saved).map(String::into_bytes).unwrap_or_default()
}

/// The checkpoint part's reader: replaces the world's hydrostatic load
/// entities by the saved ones, spawned in the saved order so the system
/// visits them, and adds their forces, in the same order as before.
fn load_loads(world: &mut World, bytes: &[u8]) -> Result<(), String> {
    let text = std::str::from_utf8(bytes).map_err(|e| format!("{NAME} loads: {e}"))?;
    let saved: SavedLoads = ron::from_str(text).map_err(|e| format!("{NAME} loads: {e}"))?;
    let old: Vec<Entity> = world
        .query_filtered::<Entity, With<HydrostaticPressure>>()
        .iter(world)
        .collect();
    for e in old {
        world.despawn(e);
    }
    for entity in saved {
        world.spawn(entity);
    }
    Ok(())
}

/// The registration: reads the parameters, adds the system and its
/// checkpoint part, spawns the load.
pub struct Hydrostatic;

fn params(value: &ron::Value) -> Result<Params, String> {
    let p: Params = value.clone().into_rust().map_err(|e| {
        format!(
            "{e}; allowed: (side: \"left\"|\"right\", pressure_at_bottom: \"..\", surface: \"..\", band_height: \"..\")"
        )
    })?;
    if p.pressure_at_bottom.si().is_nan() || p.pressure_at_bottom.si() < 0.0 {
        return Err(format!(
            "pressure_at_bottom {} is negative; allowed: >= 0",
            p.pressure_at_bottom
        ));
    }
    if p.side != "left" && p.side != "right" {
        return Err(format!(
            "side `{}` is not a side; allowed: \"left\" or \"right\"",
            p.side
        ));
    }
    if p.band_height.si().is_nan() || p.band_height.si() <= 0.0 {
        return Err(format!("band_height {} is not positive; allowed: > 0", p.band_height));
    }
    Ok(p)
}

impl CustomLoad for Hydrostatic {
    fn check(&self, params_value: &ron::Value) -> Result<(), String> {
        params(params_value).map(|_| ())
    }

    fn add_systems(&self, sim: &mut Simulation) {
        sim.add_systems(apply_hydrostatic.in_set(BoundaryLoads).after(CoreLoads));
        // A resumed run rebuilds the world from the scenario, where a load
        // switched on in a stage before the checkpoint does not exist yet:
        // the load entities travel in the checkpoint instead.
        sim.add_checkpoint_part(NAME, save_loads, load_loads);
    }

    fn switch_on(&self, params_value: &ron::Value, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String> {
        let p = params(params_value)?;
        let bottom = ctx.scenario.frame.rectangle.as_ref().map_or(0.0, |r| r.origin.1.si());
        if p.surface.si().is_nan() || p.surface.si() <= bottom {
            return Err(format!("surface {} is not above the bottom {bottom} m", p.surface));
        }
        let load = HydrostaticPressure {
            exposure: BackPressure {
                side: if p.side == "left" { Side::Left } else { Side::Right },
                pressure_pa: Ramp::constant(0.0),
                band_height_m: p.band_height.si(),
                bottom_m: bottom,
                top_m: p.surface.si(),
            },
            pressure_at_bottom_pa: p.pressure_at_bottom.si(),
            surface_m: p.surface.si(),
        };
        sim.world_mut()
            .spawn((load, LoadRecord::default(), LoadLabel(ctx.label.to_string())));
        Ok(())
    }
}
