//! The contact from the geometry a method found: a lens of two boundary
//! intersection points, four crossings, one body inside the other
//! (docs/physics.md section 2, "Contact point, width and angle"); shared by
//! the implicit and the ray method.

use super::{Contact, ContactKind, WarmStart};
use crate::{DVec2, Ellipse, cross, perp};

/// Overlap along `n` (from i to j): `h_i(n) + h_j(-n) - n . (c_j - c_i)`.
pub(crate) fn overlap_along(i: &Ellipse, j: &Ellipse, n: DVec2) -> f64 {
    i.support_distance(n) + j.support_distance(-n) - n.dot(j.center - i.center)
}

/// Builds a [`ContactKind::Lens`] contact from the parametric angles `u1`
/// (`P1`) and `u2` (`P2`) on i, where i's boundary runs counter-clockwise
/// from `u1` to `u2` inside j.
///
/// The chord of an ellipse between parametric angles `t1`, `t2` is exactly
/// `2 sin(D/2) p'(tm)` with `tm` the mean angle and `D = t2 - t1`, and its
/// midpoint is `c + cos(D/2) (p(tm) - c)`; using these keeps the normal
/// accurate even when `P1` and `P2` nearly coincide (grazing contact).
///
/// All of it is computed from the bisector `m = l (cos tm, sin tm)` of
/// [`arc_bisector_scaled`] without normalising it (`cos(D/2) = u1 . m / l`,
/// `sin(D/2) = cross(u1, m) / l`, `p'(tm) = p'(m) / l`), and the normal
/// being i's outward normal at `tm`, i's support distance and radius of
/// curvature along it are `a b / |p'(tm)|` and `|p'(tm)|^3 / (a b)`
/// ([`finish`] computes the same from the normal); j's need the normal
/// only up to its length `|p'(m)|`. That leaves three independent square
/// roots (`l`, `|p'(m)|` and j's support distance) and then divisions.
pub(crate) fn lens_from_params(i: &Ellipse, j: &Ellipse, u1: DVec2, u2: DVec2) -> Contact {
    let m = arc_bisector_scaled(u1, u2);
    let l2 = m.length_squared();
    let tan_vec = i.tangent_at_param(m);
    // The normal scaled by |p'(m)|, and that in j's frame.
    let n_vec = DVec2::new(tan_vec.y, -tan_vec.x);
    let nj = j.vec_to_local(n_vec);
    let (l, t, hj) = (
        l2.sqrt(),
        tan_vec.length(),
        ((j.a * nj.x).powi(2) + (j.b * nj.y).powi(2)).sqrt(),
    );
    let inv_t = 1.0 / t;
    let normal = n_vec * inv_t;
    let ab = i.a * i.b;
    let t3 = t * t * t;
    let point = i.center + (i.point_at_param(m) - i.center) * (u1.dot(m) / l2);
    Contact {
        kind: ContactKind::Lens,
        p1: i.point_at_param(u1),
        p2: i.point_at_param(u2),
        point,
        width: 2.0 * cross(u1, m).max(0.0) * t / l2,
        normal,
        tangent: perp(normal),
        lever_i: point - i.center,
        lever_j: point - j.center,
        curvature_radius_i: t3 / (l2 * l * ab),
        curvature_radius_j: (j.a * j.b).powi(2) * t3 / (hj * hj * hj),
        // h_i(n) + h_j(-n) - n . (c_j - c_i), all scaled by |p'(m)|.
        overlap: (ab * l + hj - n_vec.dot(j.center - i.center)) * inv_t,
        warm: WarmStart { p1: u1, p2: u2 },
    }
}

/// The bisector of the counter-clockwise arc from the unit vector `u1` to
/// `u2`, not normalised, accurate to round-off for every arc.
///
/// With `D` the arc's angle, `u1 + u2 = 2 cos(D/2) m` and `perp(u1 - u2) =
/// 2 sin(D/2) m` for the unit bisector `m`; the longer of the two is
/// returned (signed), of length `2 max(|cos(D/2)|, sin(D/2))`, between
/// `sqrt(2)` and 2. Taking `u1 + u2` alone loses the direction as `D` nears
/// half a turn (an arc of i inside j spanning half of i): its error is `eps
/// / |cos(D/2)|`, up to 2e-4 rad just before the old `|u1 + u2|^2 > 1e-24`
/// cut-off.
#[inline]
pub(crate) fn arc_bisector_scaled(u1: DVec2, u2: DVec2) -> DVec2 {
    let sum = u1 + u2;
    let diff = perp(u1 - u2);
    if diff.length_squared() > sum.length_squared() {
        diff
    } else if cross(u1, u2) >= 0.0 {
        // D below a quarter turn: cos(D/2) > 0.
        sum
    } else {
        // D above three quarters of a turn: cos(D/2) < 0.
        -sum
    }
}

/// Builds a [`ContactKind::Crossing`] contact from the four intersection
/// points, given in counter-clockwise order around i.
pub(crate) fn crossing(i: &Ellipse, j: &Ellipse, q: [DVec2; 4]) -> Contact {
    let e = j.center - i.center;
    let d02 = q[2] - q[0];
    let d13 = q[3] - q[1];
    let score = |d: DVec2| {
        if e.length_squared() > 0.0 {
            -(d.dot(e)).abs() / d.length().max(f64::MIN_POSITIVE)
        } else {
            d.length_squared()
        }
    };
    let (mut p1, mut p2) = if score(d02) >= score(d13) {
        (q[0], q[2])
    } else {
        (q[1], q[3])
    };
    let mut tangent = (p2 - p1).try_normalize().unwrap_or(perp(fallback_normal(i, j)));
    if DVec2::new(tangent.y, -tangent.x).dot(e) < 0.0 {
        std::mem::swap(&mut p1, &mut p2);
        tangent = -tangent;
    }
    let normal = DVec2::new(tangent.y, -tangent.x);
    finish(
        ContactKind::Crossing,
        i,
        j,
        p1,
        p2,
        (p1 + p2) * 0.5,
        (p2 - p1).length(),
        normal,
        WarmStart::default(),
    )
}

/// Normal for a pair with no usable chord: the centre line, or when the
/// centres coincide the inner body's (i's) minor axis pointing up.
fn fallback_normal(inner: &Ellipse, outer: &Ellipse) -> DVec2 {
    let e = outer.center - inner.center;
    let scale = inner.bounding_radius() + outer.bounding_radius();
    if e.length_squared() > (1e-12 * scale).powi(2) {
        return e.normalize();
    }
    let m = inner.minor_axis();
    if m.y > 0.0 || (m.y == 0.0 && m.x > 0.0) { m } else { -m }
}

/// Builds a [`ContactKind::Contained`] (or [`ContactKind::Degenerate`])
/// contact: `inner_is_i` says which body is inside.
pub(crate) fn contained(i: &Ellipse, j: &Ellipse, inner_is_i: bool, kind: ContactKind) -> Contact {
    let (inner, outer) = if inner_is_i { (i, j) } else { (j, i) };
    let mut normal = fallback_normal(inner, outer);
    if !inner_is_i {
        normal = -normal;
    }
    // `fallback_normal` points from inner to outer; make it point from i to j.
    let tangent = perp(normal);
    let r = inner.radius_along(tangent);
    let p1 = inner.center - tangent * r;
    let p2 = inner.center + tangent * r;
    finish(kind, i, j, p1, p2, inner.center, 2.0 * r, normal, WarmStart::default())
}

#[expect(
    clippy::too_many_arguments,
    reason = "the fields of the `Contact` it builds, one argument each"
)]
fn finish(
    kind: ContactKind,
    i: &Ellipse,
    j: &Ellipse,
    p1: DVec2,
    p2: DVec2,
    point: DVec2,
    width: f64,
    normal: DVec2,
    warm: WarmStart,
) -> Contact {
    Contact {
        kind,
        p1,
        p2,
        point,
        width,
        normal,
        tangent: perp(normal),
        lever_i: point - i.center,
        lever_j: point - j.center,
        curvature_radius_i: i.curvature_radius_along(normal),
        curvature_radius_j: j.curvature_radius_along(-normal),
        overlap: overlap_along(i, j, normal),
        warm,
    }
}
