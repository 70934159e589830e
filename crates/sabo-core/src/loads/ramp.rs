//! A ramp: a load's value as a pure function of time, rising linearly from
//! a start value to a target over a set duration after a start time.
//!
//! A ramp keeps its start time, not an accumulator, so the value at any
//! time follows from the stored fields alone (a checkpoint restores it
//! exactly).

use serde::{Deserialize, Serialize};

/// `v(t) = from + (to - from) clamp((t - start_s) / duration_s, 0, 1)`;
/// `to` at once when `duration_s <= 0`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Ramp {
    /// Simulated time at which the ramp starts (s), e.g. a stage start.
    pub start_s: f64,
    /// How long the ramp takes (s); zero or less: no ramp.
    pub duration_s: f64,
    /// Value before and at `start_s`.
    pub from: f64,
    /// Value from `start_s + duration_s` on.
    pub to: f64,
}

impl Ramp {
    /// A constant value `v` (no ramp).
    pub fn constant(v: f64) -> Self {
        Self {
            start_s: 0.0,
            duration_s: 0.0,
            from: v,
            to: v,
        }
    }

    /// The value at simulated time `t` (s).
    pub fn value(&self, t: f64) -> f64 {
        if self.done(t) {
            return self.to;
        }
        let s = ((t - self.start_s) / self.duration_s).clamp(0.0, 1.0);
        self.from + (self.to - self.from) * s
    }

    /// True once the target is reached (at and after `start_s + duration_s`).
    pub fn done(&self, t: f64) -> bool {
        self.duration_s.is_nan() || self.duration_s <= 0.0 || t >= self.start_s + self.duration_s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ramp_rises_linearly_and_holds() {
        let r = Ramp {
            start_s: 2.0,
            duration_s: 4.0,
            from: 10.0,
            to: 30.0,
        };
        assert_eq!(r.value(0.0), 10.0);
        assert_eq!(r.value(2.0), 10.0);
        assert_eq!(r.value(3.0), 15.0);
        assert_eq!(r.value(4.0), 20.0);
        assert_eq!(r.value(6.0), 30.0);
        assert_eq!(r.value(100.0), 30.0);
        assert!(!r.done(5.9) && r.done(6.0));
        assert_eq!(Ramp::constant(7.0).value(-1.0), 7.0);
    }
}
