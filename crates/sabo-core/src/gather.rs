//! Gather: wall forces (the earth pressure), energies, rest detection and
//! the clock (DESIGN.md "The step", 5; PHYSICS.md sections 5-6).

use bevy_ecs::prelude::*;

use crate::{
    Diagnostics, Force, Gravity, LoadsUnsettled, MassProperties, ParticleIndex, Pose, RunControl, RunEnd, Shape,
    SimTime, TimeStep, Velocity, WallContacts, WallIndex, WallLoad,
};

/// Sums, per wall, the forces the particles apply to it (`-F_i` of each
/// wall contact), in particle order.
pub fn gather_wall_loads(
    particles: Query<(&ParticleIndex, &WallContacts)>,
    mut walls: Query<(&WallIndex, &mut WallLoad)>,
    mut scratch: Local<Vec<WallLoad>>,
) {
    scratch.clear();
    scratch.resize(walls.iter().len(), WallLoad::default());
    for (_, wc) in &particles {
        for c in &wc.0 {
            let l = &mut scratch[c.partner as usize];
            l.force -= c.force_on_owner;
            l.contacts += 1;
        }
    }
    for (w, mut load) in &mut walls {
        *load.bypass_change_detection() = scratch[w.0 as usize].clone();
    }
}

/// Kinetic and potential energy, then the rest criterion (not while a load
/// says it is unsettled, [`LoadsUnsettled`]) and the time limit; advances
/// the clock by one step.
#[allow(clippy::too_many_arguments)]
pub fn gather_energy_and_clock(
    gravity: Res<Gravity>,
    dt: Res<TimeStep>,
    control: Res<RunControl>,
    mut time: ResMut<SimTime>,
    mut diagnostics: ResMut<Diagnostics>,
    mut unsettled: ResMut<LoadsUnsettled>,
    particles: Query<(&MassProperties, &Velocity, &Pose, &Shape, &Force)>,
) {
    let loads_unsettled = std::mem::take(&mut unsettled.bypass_change_detection().0);
    let g = gravity.0;
    let (mut ke, mut pe, mut reference, mut unbalanced, mut weight) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for (m, v, pose, shape, f) in &particles {
        ke += 0.5 * (m.mass * v.linear.length_squared() + m.inertia * v.angular * v.angular);
        pe -= m.mass * g.dot(pose.position);
        reference += m.mass * g.length() * 2.0 * shape.b.min(shape.a);
        unbalanced += f.force.length();
        weight += m.mass * g.length();
    }
    let time = time.bypass_change_detection();
    time.step += 1;
    time.time = time.step as f64 * dt.0;
    let d = diagnostics.bypass_change_detection();
    d.kinetic_energy = ke;
    d.potential_energy = pe;
    d.rest_reference_energy = reference;
    d.unbalanced_force = unbalanced;
    d.weight = weight;
    if d.end.is_some() {
        return;
    }
    if !(ke.is_finite() && pe.is_finite()) {
        d.end = Some(RunEnd::Diverged { time: time.time });
        return;
    }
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
