//! The core's surcharge as a scenario load, `Surcharge(..)`: a uniform
//! pressure on the fill's top ([`sabo_core::loads::surcharge`]).

use sabo_core::Simulation;
use sabo_core::loads::{Ramp, Surcharge, SurchargePlugin};

use super::{CheckContext, LoadContext, LoadPlugin, as_pressure};
use crate::checks::Checks;
use crate::schema::{Scenario, SurchargeDef};

impl LoadPlugin for SurchargePlugin {
    type Params = SurchargeDef;

    fn kind(&self) -> &'static str {
        Surcharge::KIND
    }

    fn check(&self, q: &SurchargeDef, ctx: &CheckContext, c: &mut Checks) {
        c.non_negative("pressure", q.pressure);
        c.positive("band_width", q.band_width);
        for (field, given) in [("left", q.left.is_some()), ("width", q.width.is_some())] {
            if !given && ctx.scenario.frame.rectangle.is_none() {
                c.push(
                    field,
                    format!(
                        "is missing and the frame has no rectangle to take it from; allowed: a length, e.g. `{field}: \
                         \"2 m\"`"
                    ),
                );
            }
        }
        if let Some(w) = q.width {
            c.positive("width", w);
        }
        ctx.check_ramp(c, &q.ramp);
    }

    fn switch_on(&self, q: &SurchargeDef, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String> {
        let mut core = surcharge(ctx.scenario, q);
        // A ramp from a wall's load at rest: that force as a pressure on the
        // loaded width.
        let width = core.loaded_width_m();
        let start = |k: usize| as_pressure(ctx.rest_force(k), width, ctx.thickness());
        core.pressure_pa = ctx.ramp(&q.ramp, q.pressure.si(), start)?;
        sim.spawn_load(Surcharge::KIND, ctx.label, core);
        Ok(())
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
