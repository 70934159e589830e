//! The exact closed form for two circles (the paper's Example 1 and the
//! general DEM case): no iteration, no trigonometric call.
//!
//! [`circle_overlap()`] is the lean form the contact pass of a disc world
//! uses: an ordinary crossing comes back as a [`CircleLens`], which holds
//! only what the pair's geometry is computed from and gives each quantity
//! of [`Contact`] on demand ([`ContactGeometry`]), so nothing a caller does
//! not read (the intersection points, the warm start) is built or stored.
//! [`circle_circle()`] is the same geometry as a whole [`Contact`].

use super::{Contact, ContactGeometry, ContactKind, WarmStart};
use crate::{DVec2, Ellipse, perp};

/// Two circles whose boundaries cross at two points (a
/// [`ContactKind::Lens`]): the centres and radii, the unit normal `n = (cj
/// - ci) / d` and the distance `x = (d^2 + ri^2 - rj^2) / (2 d)` of the
/// chord from `ci` along `n`. Every other quantity of the contact follows
/// from these by the formulas of [`circle_circle()`], computed as the
/// accessors of [`ContactGeometry`] are called, in the same operations
/// and order, so each is bitwise the value [`circle_circle()`] stores.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CircleLens {
    /// Centre of circle i (m).
    pub ci: DVec2,
    /// Centre of circle j (m).
    pub cj: DVec2,
    /// Radius of circle i (m).
    pub ri: f64,
    /// Radius of circle j (m).
    pub rj: f64,
    /// Centre distance `d` (m).
    pub d: f64,
    /// Unit normal `n`, from i towards j.
    pub normal: DVec2,
    /// Distance of the chord from `ci` along `n` (m).
    pub x: f64,
}

impl CircleLens {
    /// Half the chord, `h = sqrt(ri^2 - x^2)` (m).
    #[inline]
    pub fn half_width(&self) -> f64 {
        (self.ri * self.ri - self.x * self.x).max(0.0).sqrt()
    }

    /// The whole [`Contact`], as [`circle_circle()`] gives it:
    /// `P1 = point - h t`, `P2 = point + h t`.
    pub fn contact(&self) -> Contact {
        let (point, t, h) = (self.point(), self.tangent(), self.half_width());
        Contact {
            kind: ContactKind::Lens,
            p1: point - t * h,
            p2: point + t * h,
            point,
            width: 2.0 * h,
            normal: self.normal,
            tangent: t,
            lever_i: self.lever_i(),
            lever_j: self.lever_j(),
            curvature_radius_i: self.ri,
            curvature_radius_j: self.rj,
            overlap: self.overlap(),
            warm: WarmStart::default(),
        }
    }
}

impl ContactGeometry for CircleLens {
    #[inline]
    fn kind(&self) -> ContactKind {
        ContactKind::Lens
    }
    #[inline]
    fn point(&self) -> DVec2 {
        self.ci + self.normal * self.x
    }
    #[inline]
    fn width(&self) -> f64 {
        2.0 * self.half_width()
    }
    #[inline]
    fn normal(&self) -> DVec2 {
        self.normal
    }
    #[inline]
    fn tangent(&self) -> DVec2 {
        perp(self.normal)
    }
    #[inline]
    fn lever_i(&self) -> DVec2 {
        self.point() - self.ci
    }
    #[inline]
    fn lever_j(&self) -> DVec2 {
        self.point() - self.cj
    }
    #[inline]
    fn curvature_radius_i(&self) -> f64 {
        self.ri
    }
    #[inline]
    fn curvature_radius_j(&self) -> f64 {
        self.rj
    }
    #[inline]
    fn overlap(&self) -> f64 {
        (self.ri + self.rj) - self.d
    }
    #[inline]
    fn warm(&self) -> WarmStart {
        WarmStart::default()
    }
}

/// How two overlapping circles overlap: the ordinary crossing, or one
/// inside the other (or both the same circle), given whole.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum CircleOverlap {
    /// The boundaries cross at two points.
    Lens(CircleLens),
    /// One circle inside the other: [`ContactKind::Contained`] or
    /// [`ContactKind::Degenerate`], as [`circle_circle()`] gives it.
    Inside(Contact),
}

/// The overlap of the circle of radius `ri` at `ci` (body i) and the circle
/// of radius `rj` at `cj` (body j), or `None` when they do not overlap
/// (touching counts as no contact); [`circle_circle()`] without building
/// the [`Contact`] of an ordinary crossing.
#[inline]
pub fn circle_overlap(ci: DVec2, ri: f64, cj: DVec2, rj: f64) -> Option<CircleOverlap> {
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
        return Some(CircleOverlap::Inside(crate::contact::contained(&a, &b, ri <= rj, kind)));
    }
    Some(CircleOverlap::Lens(CircleLens {
        ci,
        cj,
        ri,
        rj,
        d,
        normal: e / d,
        x: (d2 + ri * ri - rj * rj) / (2.0 * d),
    }))
}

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
    circle_overlap(ci, ri, cj, rj).map(|o| match o {
        CircleOverlap::Lens(lens) => lens.contact(),
        CircleOverlap::Inside(c) => c,
    })
}
