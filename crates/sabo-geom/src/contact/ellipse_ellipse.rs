//! Contact between two ellipses by the chosen method: the dispatcher
//! (docs/physics.md section 2, "sabo's methods").

use super::{Contact, ContactMethod, WarmStart, circle_circle, ellipse_ellipse_implicit, ellipse_ellipse_ray};
use crate::Ellipse;

/// Contact between ellipses `i` and `j` by the chosen method, or `None` when
/// they do not overlap. Exactly touching boundaries (zero-area overlap)
/// count as no contact. Two circles take the exact closed form whatever the
/// method. `warm` is the previous step's [`Contact::warm`] of this pair (same
/// order), if any.
#[inline]
pub fn ellipse_ellipse(i: &Ellipse, j: &Ellipse, method: ContactMethod, warm: Option<WarmStart>) -> Option<Contact> {
    let reach = i.bounding_radius() + j.bounding_radius();
    if (j.center - i.center).length_squared() >= reach * reach {
        return None;
    }
    if i.is_circle() && j.is_circle() {
        return circle_circle(i.center, i.a, j.center, j.a);
    }
    match method {
        ContactMethod::Implicit => ellipse_ellipse_implicit::contact(i, j, warm),
        ContactMethod::PaperRay => ellipse_ellipse_ray::contact(i, j),
    }
}
