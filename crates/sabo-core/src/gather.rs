//! Gather: wall forces (the earth pressure), energies, rest detection and
//! the clock (ARCHITECTURE.md "The step", 5; docs/physics.md sections 5-6).

use bevy_ecs::prelude::*;

use glam::DVec2;

use crate::contact_store::ContactStore;
use crate::guards::{GuardParticles, Guards, StepFacts, StepTotals};
use crate::snapshot::WallSnapshot;
use crate::{Diagnostics, LoadsUnsettled, RunControl, RunEnd, SimTime, TimeStep, WallBody, WallIndex, WallLoad};

/// Sums, per wall, the forces the particles apply to it (`-F_i` of each
/// wall contact), in particle order.
///
/// Also adds the work of the moving walls on the particles this step,
/// `sum F_i . dx_wall` over the wall contacts, to the energy guard's
/// [`Guards::external_work`].
pub fn gather_wall_loads(
    store: Res<ContactStore>,
    mut walls: Query<(&WallIndex, &mut WallLoad)>,
    wall_snapshot: Res<WallSnapshot>,
    mut guards: ResMut<Guards>,
    mut scratch: Local<Vec<WallLoad>>,
) {
    scratch.clear();
    scratch.resize(walls.iter().len(), WallLoad::default());
    let mut work = 0.0;
    for seg in store.segments() {
        for c in seg.walls.records() {
            let l = &mut scratch[c.partner as usize];
            l.force -= c.force_on_owner;
            l.contacts += 1;
            // The displacement a moving wall makes this step is its
            // velocity times dt, as at the start of the step.
            work += c.force_on_owner.dot(wall_snapshot.0[c.partner as usize].displacement);
        }
    }
    for (w, mut load) in &mut walls {
        *load.bypass_change_detection() = scratch[w.0 as usize].clone();
    }
    guards.bypass_change_detection().external_work += work;
}

/// Kinetic and potential energy (summed by the integration,
/// [`StepTotals`]), then the numerical guards
/// ([`crate::guards`]), the rest criterion (not while a load says it is
/// unsettled, [`LoadsUnsettled`]) and the time limit; advances the clock by
/// one step.
#[expect(
    clippy::too_many_arguments,
    reason = "a Bevy system: each argument is a resource or query it reads, which Bevy passes by type"
)]
pub(crate) fn gather_energy_and_clock(
    dt: Res<TimeStep>,
    control: Res<RunControl>,
    mut time: ResMut<SimTime>,
    mut diagnostics: ResMut<Diagnostics>,
    mut unsettled: ResMut<LoadsUnsettled>,
    mut guards: ResMut<Guards>,
    particles: GuardParticles,
    walls: Query<&WallBody>,
    totals: Res<StepTotals>,
) {
    let loads_unsettled = std::mem::take(&mut unsettled.bypass_change_detection().0);
    let StepTotals {
        sums,
        weight,
        load_work,
    } = *totals;
    let time = time.bypass_change_detection();
    time.step += 1;
    time.time = time.step as f64 * dt.0;
    guards.bypass_change_detection().external_work += load_work;
    let d = diagnostics.bypass_change_detection();
    d.kinetic_energy = sums.kinetic;
    d.potential_energy = sums.potential;
    d.rest_reference_energy = sums.reference;
    d.unbalanced_force = sums.unbalanced;
    d.weight = weight;
    if d.end.is_some() {
        return;
    }
    let frame = walls.iter().fold(None, |b: Option<(DVec2, DVec2)>, w| {
        let (s, e) = (w.segment.start, w.segment.end);
        let (lo, hi) = b.unwrap_or((s, s));
        Some((lo.min(s).min(e), hi.max(s).max(e)))
    });
    let facts = StepFacts {
        step: time.step,
        time: time.time,
        dt: dt.0,
        frame,
        deepest: d.max_overlap_contact.map(|c| (c, d.max_overlap_ratio)),
    };
    if let Some(trip) = guards.bypass_change_detection().check(&sums, &facts, &particles) {
        tracing::error!("{}", trip.message);
        d.guard = Some(trip);
        d.end = Some(RunEnd::Diverged { time: time.time });
        return;
    }
    let (ke, reference, unbalanced) = (sums.kinetic, sums.reference, sums.unbalanced);
    if let Some(rest) = control.rest {
        let still = ke <= rest.energy_ratio * reference && unbalanced <= rest.force_ratio * weight && !loads_unsettled;
        if still && time.time >= rest.min_time {
            let since = *d.rest_since.get_or_insert(time.time);
            if time.time - since >= rest.hold_time {
                d.end = Some(RunEnd::Rest { time: time.time });
            }
        } else {
            d.rest_since = None;
        }
    }
    if d.end.is_none() && time.time >= control.time_limit {
        d.end = Some(RunEnd::TimeLimit { time: time.time });
    }
}
