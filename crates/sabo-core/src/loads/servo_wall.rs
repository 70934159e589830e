//! A stress-controlled (servo) wall: a rigid wall that moves along its
//! normal to keep the normal force of the fill on it at a target.
//!
//! Proportional control with a bounded speed, as DEM codes do it (LIGGGHTS
//! `fix wall/gran ... servo` controls a wall's velocity on the force error
//! with a gain and a maximum velocity `vel_max`; Yade's
//! `TriaxialStressController` moves walls at a speed proportional to the
//! stress error, capped by `max_vel`): each step the wall's velocity is
//!
//! `v = n v_max clamp((F_target - F_n) / (e_full F_target), -1, 1)`,
//!
//! `n` the wall's inward normal, `F_n` the normal force of the fill on the
//! wall in the last step (the Gather set's [`WallLoad`], along the outward
//! normal), `v_max` the speed limit and `e_full` the relative error at
//! which the wall moves at full speed (the gain is `v_max / (e_full
//! F_target)`). Too little force moves the wall into the fill, too much
//! out of it. While the force is off the target by more than a
//! tolerance, or the target still ramps, the run is not at rest
//! ([`LoadsUnsettled`]). The velocity is written to [`WallBody::velocity`]; the
//! integration moves the segment by `v dt`, and the next step's contact
//! detection sees the wall where it moved.

use bevy_ecs::prelude::*;
use serde::{Deserialize, Serialize};

use super::Ramp;
use crate::{LoadsUnsettled, SimTime, WallBody, WallIndex, WallLoad};

/// A servo-controlled wall: a component of a load entity naming the wall,
/// with the controller's settings and its state of the last step.
#[derive(Component, Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct ServoWall {
    /// The wall's [`WallIndex`].
    pub wall: u32,
    /// The target normal force `F_target` (N) against time.
    pub target_n: Ramp,
    /// The speed limit `v_max` (m/s, > 0).
    pub max_speed_m_per_s: f64,
    /// `e_full`: the relative force error at which the wall moves at full
    /// speed (> 0).
    pub full_speed_error: f64,
    /// The run is not at rest while `|F_n - F_target| > tolerance
    /// F_target` (or the target still ramps).
    pub tolerance: f64,
    /// What the controller did in the last step (zero before the first).
    #[serde(default)]
    pub state: ServoWallState,
}

impl ServoWall {
    /// The kind's name ([`super::LoadKind`], the checkpoint section).
    pub const KIND: &'static str = "servo_wall";
}

/// What a [`ServoWall`] did in the last step.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ServoWallState {
    /// The target force (N).
    pub target_n: f64,
    /// The measured normal force `F_n` (N).
    pub measured_n: f64,
    /// The wall's speed along its inward normal (m/s).
    pub speed_m_per_s: f64,
}

/// The speed along the inward normal for a target and a measured force
/// (the module documentation's law).
pub(crate) fn servo_speed(servo: &ServoWall, target: f64, measured: f64) -> f64 {
    let band = (servo.full_speed_error * target.abs()).max(f64::MIN_POSITIVE);
    servo.max_speed_m_per_s * ((target - measured) / band).clamp(-1.0, 1.0)
}

/// The servo system ([`crate::BoundaryLoads`]): sets each servo wall's
/// velocity from its force error.
pub fn control_servo_walls(
    time: Res<SimTime>,
    mut unsettled: ResMut<LoadsUnsettled>,
    mut servos: Query<&mut ServoWall>,
    mut walls: Query<(&WallIndex, &WallLoad, &mut WallBody)>,
) {
    for mut servo in &mut servos {
        let servo = servo.bypass_change_detection();
        for (index, load, mut body) in &mut walls {
            if index.0 != servo.wall {
                continue;
            }
            let n = body.segment.normal;
            let target = servo.target_n.value(time.time);
            let measured = -load.force.dot(n);
            let speed = servo_speed(servo, target, measured);
            body.bypass_change_detection().velocity = n * speed;
            if !servo.target_n.done(time.time) || (measured - target).abs() > servo.tolerance * target.abs() {
                unsettled.bypass_change_detection().0 = true;
            }
            servo.state = ServoWallState {
                target_n: target,
                measured_n: measured,
                speed_m_per_s: speed,
            };
        }
    }
}

/// The servo wall's plugin: [`control_servo_walls`] in its slot
/// ([`crate::CoreLoad::ServoWall`]) and its entities in checkpoints.
#[derive(Clone, Copy, Debug, Default)]
pub struct ServoWallPlugin;

impl crate::SaboPlugin for ServoWallPlugin {
    fn build(&self, sim: &mut crate::Simulation) {
        sim.add_systems(control_servo_walls.in_set(crate::CoreLoad::ServoWall));
        sim.add_load_checkpoint::<ServoWall>(ServoWall::KIND);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn speed_is_proportional_then_bounded() {
        let s = ServoWall {
            wall: 0,
            target_n: Ramp::constant(100.0),
            max_speed_m_per_s: 0.01,
            full_speed_error: 0.1,
            tolerance: 0.01,
            state: ServoWallState::default(),
        };
        assert_eq!(servo_speed(&s, 100.0, 100.0), 0.0);
        assert!((servo_speed(&s, 100.0, 95.0) - 0.005).abs() < 1e-15);
        assert!((servo_speed(&s, 100.0, 105.0) + 0.005).abs() < 1e-15);
        assert_eq!(servo_speed(&s, 100.0, 0.0), 0.01);
        assert_eq!(servo_speed(&s, 100.0, 1e6), -0.01);
    }
}
