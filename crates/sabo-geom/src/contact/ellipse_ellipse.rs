//! Contact between two ellipses by the chosen method: the dispatcher
//! (docs/physics.md section 2, "sabo's methods").

use super::{Contact, ContactMethod, WarmStart, circle_circle, ellipse_ellipse_implicit, ellipse_ellipse_ray};
use crate::Ellipse;

/// Contact between ellipses `i` and `j` by the chosen method, or `None` when
/// they do not overlap. Exactly touching boundaries (zero-area overlap)
/// count as no contact. Two circles take the exact closed form whatever the
/// method. `warm` is the previous step's [`Contact::warm`] of this pair (same
/// order), if any.
///
/// Pairs that cannot touch are turned away before the method runs: those
/// whose bounding circles do not overlap, and, for a query without a warm
/// start (a pair that did not touch the step before), those whose support
/// lines across the centre line leave a gap (`separated_along_centre_line`).
/// Neither test changes an answer; a pair that touched the step before
/// goes straight to the method.
#[inline]
pub fn ellipse_ellipse(i: &Ellipse, j: &Ellipse, method: ContactMethod, warm: Option<WarmStart>) -> Option<Contact> {
    let reach = i.bounding_radius() + j.bounding_radius();
    if (j.center - i.center).length_squared() >= reach * reach {
        return None;
    }
    if i.is_circle() && j.is_circle() {
        return circle_circle(i.center, i.a, j.center, j.a);
    }
    if warm.is_none() && separated_along_centre_line(i, j) {
        return None;
    }
    match method {
        ContactMethod::Implicit => ellipse_ellipse_implicit::contact(i, j, warm),
        ContactMethod::PaperRay => ellipse_ellipse_ray::contact(i, j),
    }
}

/// Relative margin of [`separated_along_centre_line`]: a gap narrower than
/// this (relative to the centre distance) is left to the full method, far
/// above the round-off of either side (a few `f64::EPSILON`).
const SEPARATION_MARGIN: f64 = 1e-9;

/// True when the two lines perpendicular to the centre line that touch i
/// and j (at their support points) leave a gap between the bodies: then a
/// line separates them and there is no contact. With `d = c_j - c_i`, i's
/// support distance along `d` is `|d| h_i(d / |d|)`, so the test `h_i + h_j
/// < |d|` reads `|d| h_i + |d| h_j < |d|^2`, with no normalisation. A cheap
/// test for the candidates a broad phase passes that do not touch (about a
/// third of an ellipse bed's): two square roots, where the method's
/// sampling costs about twenty times that.
#[inline]
fn separated_along_centre_line(i: &Ellipse, j: &Ellipse) -> bool {
    let d = j.center - i.center;
    (i.support_distance(d) + j.support_distance(d)) * (1.0 + SEPARATION_MARGIN) < d.length_squared()
}
