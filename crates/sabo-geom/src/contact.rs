//! The result of a contact query and the conventions every method shares
//! (paper section 2(3); docs/physics.md section 2).

use crate::{DVec2, Ellipse, circle, cross, implicit, perp, ray};

/// How two bodies overlap. Each hard case has one defined answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ContactKind {
    /// The ordinary case: the boundaries cross at two points `P1`, `P2`; the
    /// overlap is a lens bounded by an arc of each body. `P1` and `P2` are
    /// the ends of i's arc inside j, in counter-clockwise order on i (the
    /// paper's `theta1 < theta2`).
    Lens,
    /// Four intersection points (two long ellipses crossing in an X, only
    /// reachable through deep overlap). The overlap is a convex region with
    /// the four points as corners; `P1 P2` is the diagonal of that
    /// quadrilateral that is closer to perpendicular to the centre line, so
    /// the answer does not depend on which body is called i.
    Crossing,
    /// One body lies wholly inside the other (no boundary intersection).
    /// The normal is the centre line (from i to j); when the centres
    /// coincide (within `1e-12` of the size) it is the inner body's minor
    /// axis, signed to point up (+Y, then +X); for two circles, which take
    /// [`crate::circle_circle`] and have no orientation, it is +Y (reversed
    /// when j is the inner one, like every normal here). The contact point
    /// is the inner body's centre and `P1 P2` its diameter along the
    /// tangent, so `B` is the inner body's width across the normal.
    Contained,
    /// The boundaries coincide to round-off (e.g. two identical ellipses on
    /// top of each other): treated like [`ContactKind::Contained`] with i as
    /// the inner body.
    Degenerate,
}

/// The contact method for a pair of ellipses (circles always take the exact
/// closed form, [`crate::circle_circle`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum ContactMethod {
    /// j's implicit function along i's parametric boundary
    /// ([`crate::implicit`]). Default: about 40x faster than the ray method
    /// cold (`cargo bench -p sabo-geom`; the ray method needs a guarded scan
    /// of `L` to be safe, about 60 ray evaluations a pair) and robust by
    /// construction (a smooth function, bracketed roots). Both give the same contact in 1.2 million random
    /// pairs.
    #[default]
    Implicit,
    /// The paper's method, the reference: minimum of the ray distance
    /// `L(theta)` (eqs. 9-11) by safeguarded Newton, contact points from the
    /// sign changes of `L` ([`crate::ray`]). Cold only: it takes no warm
    /// start.
    PaperRay,
}

/// State carried from one step to the next for a contact that persists, to
/// warm-start the next query (docs/physics.md section 2).
///
/// It holds the parametric angles on body i (the first argument of the
/// query) of the two intersection points, as unit vectors
/// `(cos alpha, sin alpha)`. Pass it back with the same body order.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WarmStart {
    /// Parametric angle of `P1` on body i.
    pub p1: DVec2,
    /// Parametric angle of `P2` on body i.
    pub p2: DVec2,
}

/// The contact between body i and body j, in global coordinates.
///
/// Conventions (docs/physics.md section 2): `tangent = (cos omega, sin omega)` is
/// the direction of the chord from `p1` to `p2`, `normal = (sin omega, -cos
/// omega)` is `tangent` turned by -90 degrees and points from i towards j.
/// `omega` itself is available from [`Contact::omega`] (an `atan2`), since
/// the force law needs only the vectors.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// What kind of overlap this is.
    pub kind: ContactKind,
    /// First boundary intersection point `P1` (m).
    pub p1: DVec2,
    /// Second boundary intersection point `P2` (m).
    pub p2: DVec2,
    /// Contact point: midpoint of `P1 P2` (m).
    pub point: DVec2,
    /// Contact width `B = |P1 P2|` (m), used by eq. 19.
    pub width: f64,
    /// Unit normal `n`, from i towards j.
    pub normal: DVec2,
    /// Unit tangent `t = (cos omega, sin omega)`, the chord direction.
    pub tangent: DVec2,
    /// Lever arm `r_i`: from i's centre to the contact point (m).
    pub lever_i: DVec2,
    /// Lever arm `r_j`: from j's centre (a wall: its start point) to the
    /// contact point (m).
    pub lever_j: DVec2,
    /// Radius of curvature of i at the contact (m), below eq. 19: taken at
    /// i's boundary point whose outward normal is `n`, which for a lens is
    /// the point the paper's rule (polar angle of the contact point) gives.
    pub curvature_radius_i: f64,
    /// Radius of curvature of j at the contact (m), at j's boundary point
    /// whose outward normal is `-n`; `f64::INFINITY` for a wall.
    pub curvature_radius_j: f64,
    /// Overlap depth along the normal (m): `h_i(n) + h_j(-n) - n . (c_j -
    /// c_i)` with `h` the support functions, exactly `r_i + r_j - d` for two
    /// circles. A diagnostic: the force law of eq. 14 is incremental and
    /// does not use it.
    pub overlap: f64,
    /// State for warm-starting the next query of the same pair.
    pub warm: WarmStart,
}

impl Contact {
    /// The contact angle `omega` (rad, in `(-pi, pi]`): the angle of the
    /// chord `P1 P2` with the global X axis (paper Fig. 2).
    pub fn omega(&self) -> f64 {
        self.tangent.y.atan2(self.tangent.x)
    }

    /// The same contact seen from j: i and j swapped, normal and tangent
    /// reversed, `P1` and `P2` exchanged. The warm-start state is i's and is
    /// cleared.
    pub fn swapped(&self) -> Self {
        Self {
            kind: self.kind,
            p1: self.p2,
            p2: self.p1,
            point: self.point,
            width: self.width,
            normal: -self.normal,
            tangent: -self.tangent,
            lever_i: self.lever_j,
            lever_j: self.lever_i,
            curvature_radius_i: self.curvature_radius_j,
            curvature_radius_j: self.curvature_radius_i,
            overlap: self.overlap,
            warm: WarmStart::default(),
        }
    }
}

/// Contact between ellipses `i` and `j` by the chosen method, or `None` when
/// they do not overlap. Exactly touching boundaries (zero-area overlap)
/// count as no contact. Two circles take the exact closed form whatever the
/// method. `warm` is the previous step's [`Contact::warm`] of this pair (same
/// order), if any.
pub fn ellipse_ellipse(i: &Ellipse, j: &Ellipse, method: ContactMethod, warm: Option<WarmStart>) -> Option<Contact> {
    let reach = i.bounding_radius() + j.bounding_radius();
    if (j.center - i.center).length_squared() >= reach * reach {
        return None;
    }
    if i.is_circle() && j.is_circle() {
        return circle::circle_circle(i.center, i.a, j.center, j.a);
    }
    match method {
        ContactMethod::Implicit => implicit::contact(i, j, warm),
        ContactMethod::PaperRay => ray::contact(i, j),
    }
}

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

#[allow(clippy::too_many_arguments)]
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
