//! The paper's method: the ray distance `L(theta)` (eq. 9), its minimum
//! (eqs. 10-11) and the contact built on it.
//!
//! NOT YET IMPLEMENTED: [`contact`] delegates to the implicit method until
//! the reference implementation lands (tracked in issue 2).

use crate::{Contact, Ellipse};

/// The ray distance `L(theta)` of eq. 9 from i's boundary point at polar
/// angle `theta` along `(cos theta, sin theta)` to j's boundary;
/// `f64::INFINITY` when the ray misses j or meets it only behind the point.
pub fn ray_distance(_i: &Ellipse, _j: &Ellipse, _theta: f64) -> f64 {
    unimplemented!("paper ray method")
}

/// `(L(theta), dL/dtheta)`; the slope is 0 where `L` is infinite.
pub fn ray_distance_slope(_i: &Ellipse, _j: &Ellipse, _theta: f64) -> (f64, f64) {
    unimplemented!("paper ray method")
}

/// The minimum of `L` over `theta` (eqs. 10-11): `(theta_min, L_min)`, by
/// safeguarded Newton on `dL/dtheta = 0` started from `start` (a previous
/// contact's angle) or from the centre line `c_j - c_i`.
pub fn min_ray_distance(_i: &Ellipse, _j: &Ellipse, _start: Option<f64>) -> (f64, f64) {
    unimplemented!("paper ray method")
}

/// Contact of ellipses i and j by the paper's ray method.
pub fn contact(i: &Ellipse, j: &Ellipse) -> Option<Contact> {
    crate::implicit::contact(i, j, None)
}
