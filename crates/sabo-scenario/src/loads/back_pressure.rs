//! The core's back pressure as a scenario load, `BackPressure(..)`: a
//! uniform pressure on an open side ([`sabo_core::loads::back_pressure`]).

use sabo_core::Simulation;
use sabo_core::loads::back_pressure::{ExposureScratch, expose};
use sabo_core::loads::{BackPressure, BackPressurePlugin, Ramp, Side};
use sabo_geom::Ellipse;

use super::{CheckContext, LoadContext, LoadPlugin, as_pressure};
use crate::checks::Checks;
use crate::schema::{BackPressureDef, Scenario, SideChoice};

impl LoadPlugin for BackPressurePlugin {
    type Params = BackPressureDef;

    fn kind(&self) -> &'static str {
        BackPressure::KIND
    }

    fn check(&self, b: &BackPressureDef, ctx: &CheckContext, c: &mut Checks) {
        c.non_negative("pressure", b.pressure);
        c.positive("band_height", b.band_height);
        if b.bottom.is_none() && ctx.scenario.frame.rectangle.is_none() {
            c.push(
                "bottom",
                "is missing and the frame has no rectangle to take it from; allowed: a height, e.g. `bottom: \"0 m\"`",
            );
        }
        if let Some(h) = b.height {
            c.positive("height", h);
        }
        ctx.check_ramp(c, &b.ramp);
    }

    fn switch_on(&self, b: &BackPressureDef, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String> {
        let ellipses = sim.particle_ellipses();
        let mut core = back_pressure(ctx.scenario, b, &ellipses);
        let mut scratch = ExposureScratch::default();
        expose(&core, &ellipses, &mut scratch);
        let height: f64 = scratch.exposed.iter().map(|e| e.height_m).sum();
        // The wall's at-rest force as a pressure on the exposed height.
        let start = |k: usize| as_pressure(ctx.rest_force(k), height, ctx.thickness());
        core.pressure_pa = ctx.ramp(&b.ramp, b.pressure.si(), start)?;
        sim.spawn_load(BackPressure::KIND, ctx.label, core);
        Ok(())
    }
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
