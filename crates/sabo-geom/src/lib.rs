//! Ellipse geometry and contact detection for the sabo 2D distinct element
//! method (DEM).
//!
//! Pure functions on plain types with [`glam::DVec2`] (f64), no ECS. The
//! model is the one of the paper "Earth pressure analysis of filled
//! materials by distinct element method using ellipse model" as corrected in
//! `docs/physics.md` (sections 1 and 2):
//!
//! - [`Ellipse`]: area, mass and inertia, boundary point at a polar angle
//!   (eqs. 2-3, Appendix I), radius of curvature, support point, bounding
//!   radius.
//! - [`Wall`]: a straight wall segment.
//! - [`contact`]: the contact queries, one file per pair of shapes (the
//!   layout of parry's `query::contact`):
//!   - [`contact::ellipse_ellipse_ray`]: the paper's ray distance
//!     `L(theta)` (eq. 9), its derivative, the minimum of eq. 10-11 by
//!     safeguarded Newton, and the paper's contact method built on it
//!     ([`ContactMethod::PaperRay`]);
//!   - [`contact::ellipse_ellipse_implicit`]: the default method
//!     ([`ContactMethod::Implicit`]): j's implicit function along i's
//!     parametric boundary, a trigonometric polynomial of degree 2, whose
//!     sign changes are the intersection points;
//!   - [`circle_circle()`]: the exact closed form for two circles, and
//!     [`circle_overlap()`], its lean form for the contact pass;
//!   - [`ellipse_wall()`]: an ellipse against a straight wall segment;
//!   - [`ellipse_ellipse()`]: the dispatcher by method.
//! - [`trig`]: the trigonometric polynomials and root searches the
//!   implicit method uses.
//!
//! Every query returns `Option<`[`Contact`]`>` with the same conventions
//! (see [`Contact`]): the contact point is the midpoint of the chord
//! `P1 P2` joining the two boundary intersection points, the contact width is
//! `B = |P1 P2|`, and the normal `n = (sin omega, -cos omega)` points from
//! body i towards body j, with `omega` the angle of the chord.
//!
//! Hard cases each have a defined answer, documented on [`ContactKind`]:
//! one body inside the other ([`ContactKind::Contained`]), four intersection
//! points ([`ContactKind::Crossing`]), coincident boundaries
//! ([`ContactKind::Degenerate`]). No query returns NaN or panics for finite
//! input with positive semi-axes.

pub mod contact;
pub mod ellipse;
pub mod trig;
pub mod wall;

pub use contact::{
    CircleLens, CircleOverlap, Contact, ContactGeometry, ContactKind, ContactMethod, WarmStart, circle_circle,
    circle_overlap, ellipse_ellipse, ellipse_wall,
};
pub use ellipse::Ellipse;
pub use glam::DVec2;
pub use wall::Wall;

/// The geometry in one import, `use sabo_geom::prelude::*;`: the shapes,
/// the contact type and the three contact functions.
pub mod prelude {
    pub use crate::{
        Contact, ContactKind, ContactMethod, DVec2, Ellipse, Wall, WarmStart, circle_circle, ellipse_ellipse,
        ellipse_wall,
    };
}

/// Rotates a vector by +90 degrees: `perp(r) = (-r.y, r.x)` (docs/physics.md
/// section 3).
#[inline]
pub fn perp(v: DVec2) -> DVec2 {
    DVec2::new(-v.y, v.x)
}

/// The 2D cross product `a.x b.y - a.y b.x` (the z component of `a x b`).
#[inline]
pub fn cross(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}
