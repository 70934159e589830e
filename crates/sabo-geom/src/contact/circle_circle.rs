//! The exact closed form for two circles (the paper's Example 1 and the
//! general DEM case): no iteration, no trigonometric call.

use super::{Contact, ContactKind, WarmStart};
use crate::{DVec2, Ellipse, perp};

/// Contact between the circle of radius `ri` at `ci` (body i) and the circle
/// of radius `rj` at `cj` (body j), or `None` when they do not overlap
/// (touching counts as no contact).
///
/// With centre distance `d` and unit normal `n = (cj - ci)/d`, the chord lies
/// at `x = (d^2 + ri^2 - rj^2) / (2 d)` from `ci` along `n` and has half
/// width `h = sqrt(ri^2 - x^2)`; `P1 = ci + x n - h t`, `P2 = ci + x n + h t`
/// with `t = perp(n)`. The overlap is `ri + rj - d`, the radii of curvature
/// are the radii. One circle inside the other gives
/// [`ContactKind::Contained`], with the same conventions as for ellipses;
/// two identical circles on top of each other [`ContactKind::Degenerate`].
#[inline]
pub fn circle_circle(ci: DVec2, ri: f64, cj: DVec2, rj: f64) -> Option<Contact> {
    let e = cj - ci;
    let d2 = e.length_squared();
    let reach = ri + rj;
    if d2 >= reach * reach {
        return None;
    }
    let d = d2.sqrt();
    if d <= (ri - rj).abs() {
        let (a, b) = (Ellipse::circle(ci, ri), Ellipse::circle(cj, rj));
        let kind = if d2 == 0.0 && ri == rj {
            ContactKind::Degenerate
        } else {
            ContactKind::Contained
        };
        return Some(crate::contact::contained(&a, &b, ri <= rj, kind));
    }
    let n = e / d;
    let t = perp(n);
    let x = (d2 + ri * ri - rj * rj) / (2.0 * d);
    let h = (ri * ri - x * x).max(0.0).sqrt();
    let point = ci + n * x;
    Some(Contact {
        kind: ContactKind::Lens,
        p1: point - t * h,
        p2: point + t * h,
        point,
        width: 2.0 * h,
        normal: n,
        tangent: t,
        lever_i: point - ci,
        lever_j: point - cj,
        curvature_radius_i: ri,
        curvature_radius_j: rj,
        overlap: reach - d,
        warm: WarmStart::default(),
    })
}
