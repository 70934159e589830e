//! Wall-clock time per system set, for benchmarks and profiling (issue 8):
//! opt-in with [`crate::Simulation::enable_set_timing`], off by default.
//!
//! Timing adds one tiny system before the first set and one after each set
//! (`SimSet::BroadPhase` .. `SimSet::Gather`); each reads the clock and
//! charges the time since the previous stamp to the set that just ended.
//! The stamps cost a few tens of nanoseconds each per step, nothing to the
//! physics.

use std::time::{Duration, Instant};

use bevy_ecs::prelude::*;

use crate::SimSet;

/// The sets in step order, as [`SetTiming::totals`] indexes them.
pub const TIMED_SETS: [SimSet; 5] = [
    SimSet::BroadPhase,
    SimSet::NarrowPhase,
    SimSet::Forces,
    SimSet::Integrate,
    SimSet::Gather,
];

/// Accumulated wall-clock time per set since timing was enabled (or last
/// reset).
#[derive(Resource, Clone, Debug, Default)]
pub struct SetTiming {
    /// Time spent in each set of [`TIMED_SETS`], in that order.
    pub totals: [Duration; 5],
    /// The last stamp of the current step.
    last: Option<Instant>,
}

/// Starts a step's timing (runs before `SimSet::BroadPhase`).
pub(crate) fn stamp_start(mut t: ResMut<SetTiming>) {
    t.bypass_change_detection().last = Some(Instant::now());
}

/// Charges the time since the last stamp to set `K` of [`TIMED_SETS`].
pub(crate) fn stamp_end<const K: usize>(mut t: ResMut<SetTiming>) {
    let t = t.bypass_change_detection();
    let now = Instant::now();
    if let Some(last) = t.last {
        t.totals[K] += now - last;
    }
    t.last = Some(now);
}

/// Adds the stamps to `schedule` (see the module docs).
pub(crate) fn add_stamps(schedule: &mut Schedule) {
    schedule.add_systems(stamp_start.before(SimSet::BroadPhase));
    schedule.add_systems(stamp_end::<0>.after(SimSet::BroadPhase).before(SimSet::NarrowPhase));
    schedule.add_systems(stamp_end::<1>.after(SimSet::NarrowPhase).before(SimSet::Forces));
    schedule.add_systems(stamp_end::<2>.after(SimSet::Forces).before(SimSet::Integrate));
    schedule.add_systems(stamp_end::<3>.after(SimSet::Integrate).before(SimSet::Gather));
    schedule.add_systems(stamp_end::<4>.after(SimSet::Gather));
}

#[cfg(test)]
mod tests {
    use crate::*;

    /// Timing is off until enabled; once on, every set is charged some
    /// time and the sets together take no longer than the steps did.
    #[test]
    fn sets_are_timed_once_enabled() {
        let mut sim = Simulation::new(SimulationConfig::default(), vec![Material::paper_fill()]);
        for k in 0..50 {
            let spec = ParticleSpec::new(Shape::circle(0.07), DVec2::new(0.2 * k as f64, 1.0), 0.0, MaterialId(0));
            sim.add_particle(spec).unwrap();
        }
        sim.step();
        assert!(sim.set_timing().is_none());
        sim.enable_set_timing();
        let start = std::time::Instant::now();
        for _ in 0..20 {
            sim.step();
        }
        let elapsed = start.elapsed();
        let t = sim.set_timing().unwrap();
        assert!(t.totals.iter().all(|d| !d.is_zero()), "{t:?}");
        assert!(t.totals.iter().sum::<std::time::Duration>() <= elapsed);
    }
}
