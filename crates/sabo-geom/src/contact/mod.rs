//! Contact queries, laid out by pair of shapes (as parry's `query::contact`):
//! this module holds the result type and the conventions every method
//! shares (paper section 2(3); docs/physics.md section 2); each pair has
//! its file.
//!
//! - [`ellipse_ellipse()`](ellipse_ellipse()): the dispatcher by method
//!   ([`ContactMethod`]);
//! - [`ellipse_ellipse_implicit`]: the default method, j's implicit
//!   function along i's parametric boundary;
//! - [`ellipse_ellipse_ray`]: the paper's ray distance (eqs. 4-11);
//! - [`circle_circle()`](circle_circle()): the closed form for two circles,
//!   and its lean form [`circle_overlap()`](circle_overlap()), whose
//!   ordinary crossing ([`CircleLens`]) computes each quantity on demand;
//! - [`ellipse_wall()`](ellipse_wall()): an ellipse against a wall segment;
//! - `builders`: the contact from the geometry the methods find (a lens of
//!   two intersection points, four crossings, one body inside the other).
//!
//! Dependencies run one way: the types here, then `builders`, then the
//! methods, then the dispatcher.

mod builders;
pub mod circle_circle;
pub mod ellipse_ellipse;
pub mod ellipse_ellipse_implicit;
pub mod ellipse_ellipse_ray;
pub mod ellipse_wall;

pub(crate) use builders::{arc_bisector_scaled, contained, crossing, lens_from_params, overlap_along};
pub use circle_circle::{CircleLens, CircleOverlap, circle_circle, circle_overlap};
pub use ellipse_ellipse::ellipse_ellipse;
pub use ellipse_wall::ellipse_wall;

use crate::DVec2;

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
    /// [`crate::circle_circle()`] and have no orientation, it is +Y (reversed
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
/// closed form, [`crate::circle_circle()`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub enum ContactMethod {
    /// j's implicit function along i's parametric boundary
    /// ([`crate::contact::ellipse_ellipse_implicit`]). Default: about 40x faster than the ray method
    /// cold (`cargo bench -p sabo-geom`; the ray method needs a guarded scan
    /// of `L` to be safe, about 60 ray evaluations a pair) and robust by
    /// construction (a smooth function, bracketed roots). Both give the same contact in 1.2 million random
    /// pairs.
    #[default]
    Implicit,
    /// The paper's method, the reference: minimum of the ray distance
    /// `L(theta)` (eqs. 9-11) by safeguarded Newton, contact points from the
    /// sign changes of `L` ([`crate::contact::ellipse_ellipse_ray`]). Cold only: it takes no warm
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

/// What a contact's user reads of its geometry, whatever holds it: a
/// whole [`Contact`], or a lean form that computes each quantity when it
/// is asked for ([`CircleLens`]). Each accessor is the [`Contact`] field of
/// the same name, with the same conventions.
pub trait ContactGeometry {
    /// [`Contact::kind`].
    fn kind(&self) -> ContactKind;
    /// [`Contact::point`].
    fn point(&self) -> DVec2;
    /// [`Contact::width`].
    fn width(&self) -> f64;
    /// [`Contact::normal`].
    fn normal(&self) -> DVec2;
    /// [`Contact::tangent`].
    fn tangent(&self) -> DVec2;
    /// [`Contact::lever_i`].
    fn lever_i(&self) -> DVec2;
    /// [`Contact::lever_j`].
    fn lever_j(&self) -> DVec2;
    /// [`Contact::curvature_radius_i`].
    fn curvature_radius_i(&self) -> f64;
    /// [`Contact::curvature_radius_j`].
    fn curvature_radius_j(&self) -> f64;
    /// [`Contact::overlap`].
    fn overlap(&self) -> f64;
    /// [`Contact::warm`].
    fn warm(&self) -> WarmStart;
}

impl ContactGeometry for Contact {
    #[inline]
    fn kind(&self) -> ContactKind {
        self.kind
    }
    #[inline]
    fn point(&self) -> DVec2 {
        self.point
    }
    #[inline]
    fn width(&self) -> f64 {
        self.width
    }
    #[inline]
    fn normal(&self) -> DVec2 {
        self.normal
    }
    #[inline]
    fn tangent(&self) -> DVec2 {
        self.tangent
    }
    #[inline]
    fn lever_i(&self) -> DVec2 {
        self.lever_i
    }
    #[inline]
    fn lever_j(&self) -> DVec2 {
        self.lever_j
    }
    #[inline]
    fn curvature_radius_i(&self) -> f64 {
        self.curvature_radius_i
    }
    #[inline]
    fn curvature_radius_j(&self) -> f64 {
        self.curvature_radius_j
    }
    #[inline]
    fn overlap(&self) -> f64 {
        self.overlap
    }
    #[inline]
    fn warm(&self) -> WarmStart {
        self.warm
    }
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
