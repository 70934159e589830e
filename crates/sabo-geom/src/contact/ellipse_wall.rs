//! An ellipse against a straight wall segment (docs/physics.md section 2, last
//! paragraphs).

use super::{Contact, ContactKind, WarmStart};
use crate::{DVec2, Ellipse, Wall, perp};

/// Contact between ellipse `e` (body i) and wall `w` (body j), or `None`.
///
/// With `h` the signed distance of the centre from the wall line and `R =
/// h_e(-n_w)` the ellipse's support distance towards the wall, the overlap
/// is `R - h` (contact when positive). Along the boundary `p(t)`, the
/// signed distance is `h - R cos(t - t*)`, with `t*` the parametric angle of
/// the deepest point (the support point along `-n_w`), so the intersections
/// with the wall line are `t* -/+ D` with `cos D = h / R` (a quadratic in
/// the end: no iteration). `P1`, `P2`, the contact point and `B` follow the
/// conventions of [`Contact`]; the normal is `-n_w` (from the particle into
/// the wall), the wall's radius of curvature is `f64::INFINITY`.
///
/// The segment is finite: the contact counts only while the deepest point
/// projects onto the segment (ends included); a particle past an end does
/// not touch this wall. An ellipse wholly beyond the wall line (`h <= -R`)
/// gives [`ContactKind::Contained`] with the contact point at the centre's
/// projection and `B` the ellipse's width along the wall.
pub fn ellipse_wall(e: &Ellipse, w: &Wall) -> Option<Contact> {
    let h = w.signed_distance(e.center);
    let towards = -w.normal;
    let r = e.support_distance(towards);
    if h >= r {
        return None;
    }
    // Parametric angle of the deepest point: (a dx, b dy) / R in i's frame.
    let d = e.vec_to_local(towards);
    let um = DVec2::new(e.a * d.x, e.b * d.y) / r;
    let deepest = e.point_at_param(um);
    let along = w.end - w.start;
    let s = (deepest - w.start).dot(along);
    if s < 0.0 || s > along.length_squared() {
        return None;
    }
    let normal = towards;
    let tangent = perp(normal);
    let (kind, p1, p2, point, width) = if h > -r {
        let cos_half = h / r;
        let sin_half = (1.0 - cos_half * cos_half).max(0.0).sqrt();
        // p(t* -/+ D) by the rotation of (cos t*, sin t*) by -/+ D.
        let rot = |s: f64| {
            DVec2::new(
                um.x * cos_half - s * um.y * sin_half,
                um.y * cos_half + s * um.x * sin_half,
            )
        };
        let p1 = e.point_at_param(rot(-1.0));
        let p2 = e.point_at_param(rot(1.0));
        let point = e.center + (deepest - e.center) * cos_half;
        let width = 2.0 * sin_half * e.tangent_at_param(um).length();
        (ContactKind::Lens, p1, p2, point, width)
    } else {
        let half = e.radius_along(tangent);
        let foot = e.center - w.normal * h;
        (
            ContactKind::Contained,
            foot - tangent * half,
            foot + tangent * half,
            foot,
            2.0 * half,
        )
    };
    Some(Contact {
        kind,
        p1,
        p2,
        point,
        width,
        normal,
        tangent,
        lever_i: point - e.center,
        lever_j: point - w.start,
        curvature_radius_i: e.curvature_radius_along(normal),
        curvature_radius_j: f64::INFINITY,
        overlap: r - h,
        warm: WarmStart::default(),
    })
}
