//! The core's servo wall as a scenario load, `ServoWall(..)`: a wall
//! moved to hold the fill's normal force on it at a target
//! ([`sabo_core::loads::servo_wall`]).

use sabo_core::loads::{ServoWall, ServoWallPlugin, ServoWallState};
use sabo_core::{LoadRecord, Simulation};

use super::{CheckContext, LoadContext, LoadPlugin, fill_top};
use crate::checks::Checks;
use crate::schema::ServoWallDef;

impl LoadPlugin for ServoWallPlugin {
    type Params = ServoWallDef;

    fn kind(&self) -> &'static str {
        ServoWall::KIND
    }

    fn check(&self, w: &ServoWallDef, ctx: &CheckContext, c: &mut Checks) {
        ctx.check_wall(c, "wall", &w.wall);
        c.non_negative("pressure", w.pressure);
        c.positive("max_speed", w.max_speed);
        c.positive_ratio("full_speed_error", w.full_speed_error);
        c.positive_ratio("tolerance", w.tolerance);
        ctx.check_ramp(c, &w.ramp);
    }

    /// The target is the pressure times the wall's height below the fill's
    /// top now, times the thickness; the load's record keeps the target
    /// pressure (the servo applies no force to the particles itself: the
    /// wall's contacts do, and the wall's totals count them).
    fn switch_on(&self, w: &ServoWallDef, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String> {
        let k = ctx.wall_index(&w.wall)?;
        let seg = ctx.walls[k].segment;
        let top = fill_top(&sim.particle_ellipses());
        let (lo, hi) = (seg.start.y.min(seg.end.y), seg.start.y.max(seg.end.y));
        let height = (top.min(hi) - lo).max(0.0);
        let target = w.pressure.si() * height * ctx.thickness();
        let servo = ServoWall {
            wall: k as u32,
            target_n: ctx.ramp(&w.ramp, target, |k| ctx.rest_force(k))?,
            max_speed_m_per_s: w.max_speed.si(),
            full_speed_error: w.full_speed_error,
            tolerance: w.tolerance,
            state: ServoWallState::default(),
        };
        let entity = sim.spawn_load(ServoWall::KIND, ctx.label, servo);
        sim.world_mut().entity_mut(entity).insert(LoadRecord {
            pressure_pa: w.pressure.si(),
            ..LoadRecord::default()
        });
        Ok(())
    }
}
