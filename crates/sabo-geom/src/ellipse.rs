//! The ellipse: a rigid 2D particle with centre, semi-axes and orientation
//! (paper eqs. 1-3 and Appendix I; docs/physics.md section 1).

use crate::{DVec2, perp};

/// An ellipse `x^2/a^2 + y^2/b^2 = 1` in its local frame, placed at `center`
/// with its `a` axis along the unit vector `axis = (cos phi, sin phi)`.
///
/// `a` is the paper's "line of apsides" (semi-major axis) and `b` the
/// semi-minor axis; the geometry itself only needs `a, b > 0` and works for
/// `a < b` too. A circle is `a == b`. The orientation is kept as a unit
/// vector, not an angle, so queries need no trigonometric calls.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ellipse {
    /// Centre in global coordinates (m).
    pub center: DVec2,
    /// Semi-axis along [`Ellipse::axis`] (m).
    pub a: f64,
    /// Semi-axis perpendicular to [`Ellipse::axis`] (m).
    pub b: f64,
    /// Unit vector of the `a` axis, `(cos phi, sin phi)`.
    pub axis: DVec2,
}

impl Ellipse {
    /// An ellipse with semi-axes `a`, `b` whose `a` axis makes the angle
    /// `phi` (rad) with the global X axis.
    pub fn new(center: DVec2, a: f64, b: f64, phi: f64) -> Self {
        let (s, c) = phi.sin_cos();
        Self::with_axis(center, a, b, DVec2::new(c, s))
    }

    /// An ellipse with its `a` axis along `axis` (normalised here; a zero
    /// vector gives the global X axis).
    pub fn with_axis(center: DVec2, a: f64, b: f64, axis: DVec2) -> Self {
        let axis = axis.try_normalize().unwrap_or(DVec2::X);
        Self { center, a, b, axis }
    }

    /// A circle of radius `r`.
    pub fn circle(center: DVec2, r: f64) -> Self {
        Self {
            center,
            a: r,
            b: r,
            axis: DVec2::X,
        }
    }

    /// True when `a == b` exactly: the exact circle fast paths apply.
    #[inline]
    pub fn is_circle(&self) -> bool {
        self.a == self.b
    }

    /// Orientation angle `phi` of the `a` axis (rad, in `(-pi, pi]`).
    pub fn phi(&self) -> f64 {
        self.axis.y.atan2(self.axis.x)
    }

    /// Unit vector of the `b` axis: `axis` turned by +90 degrees.
    #[inline]
    pub fn minor_axis(&self) -> DVec2 {
        perp(self.axis)
    }

    /// Area `pi a b` (m^2).
    pub fn area(&self) -> f64 {
        std::f64::consts::PI * self.a * self.b
    }

    /// Mass `rho pi a b t` of a slab of thickness `t` (docs/physics.md, Conventions).
    pub fn mass(&self, density: f64, thickness: f64) -> f64 {
        density * self.area() * thickness
    }

    /// Moment of inertia about the centre, `m (a^2 + b^2) / 4`, for mass `m`
    /// (docs/physics.md, Conventions).
    pub fn moment_of_inertia(&self, mass: f64) -> f64 {
        mass * (self.a * self.a + self.b * self.b) / 4.0
    }

    /// Radius of the smallest circle about the centre that holds the
    /// ellipse: `max(a, b)`.
    #[inline]
    pub fn bounding_radius(&self) -> f64 {
        // Not `f64::max`, whose NaN handling costs four extra instructions
        // on the far-pair rejection path of `ellipse_ellipse`.
        if self.a >= self.b { self.a } else { self.b }
    }

    /// The smaller semi-axis, `min(a, b)` (for semi-axes that are numbers,
    /// as a built world's are; not `f64::min`, for the same reason as
    /// [`Ellipse::bounding_radius`]: the contact tally takes it twice per
    /// contact).
    #[inline]
    pub fn smallest_semi_axis(&self) -> f64 {
        if self.a <= self.b { self.a } else { self.b }
    }

    /// Global vector to local coordinates (rotation by `-phi`).
    #[inline]
    pub(crate) fn vec_to_local(&self, v: DVec2) -> DVec2 {
        DVec2::new(v.dot(self.axis), v.dot(self.minor_axis()))
    }

    /// Local vector to global coordinates (rotation by `+phi`).
    #[inline]
    pub(crate) fn vec_to_global(&self, v: DVec2) -> DVec2 {
        self.axis * v.x + self.minor_axis() * v.y
    }

    /// Global point to local coordinates (centre at the origin).
    #[inline]
    pub(crate) fn to_local(self, p: DVec2) -> DVec2 {
        self.vec_to_local(p - self.center)
    }

    /// The implicit function `x^2/a^2 + y^2/b^2 - 1` at global point `p`
    /// (eq. 1): negative inside, zero on the boundary, positive outside.
    #[inline]
    pub fn implicit(&self, p: DVec2) -> f64 {
        let q = self.to_local(p);
        (q.x / self.a).powi(2) + (q.y / self.b).powi(2) - 1.0
    }

    /// True when `p` lies strictly inside the ellipse.
    pub fn contains(&self, p: DVec2) -> bool {
        self.implicit(p) < 0.0
    }

    /// Boundary point at parametric angle `alpha`, given as the unit vector
    /// `(cos alpha, sin alpha)`: `c + a cos(alpha) axis + b sin(alpha) minor`.
    #[inline]
    pub fn point_at_param(&self, cs: DVec2) -> DVec2 {
        self.center + self.axis * (self.a * cs.x) + self.minor_axis() * (self.b * cs.y)
    }

    /// Derivative of [`Ellipse::point_at_param`] with respect to `alpha`:
    /// the counter-clockwise tangent `-a sin(alpha) axis + b cos(alpha) minor`.
    #[inline]
    pub(crate) fn tangent_at_param(&self, cs: DVec2) -> DVec2 {
        self.axis * (-self.a * cs.y) + self.minor_axis() * (self.b * cs.x)
    }

    /// Parametric angle of the boundary point seen at polar angle `theta`
    /// from the centre, as `(cos alpha, sin alpha)`: `alpha = atan2(a sin
    /// beta, b cos beta)` with `beta = theta - phi` (eq. 2 with the quadrant
    /// kept; docs/physics.md section 1).
    pub fn param_of_polar(&self, theta: f64) -> DVec2 {
        let (s, c) = theta.sin_cos();
        self.param_of_direction(DVec2::new(c, s))
    }

    /// Parametric angle, as `(cos alpha, sin alpha)`, of the boundary point
    /// on the ray from the centre along the global direction `dir` (any
    /// length; zero gives alpha = 0). Same formula as
    /// [`Ellipse::param_of_polar`], without trigonometric calls.
    pub fn param_of_direction(&self, dir: DVec2) -> DVec2 {
        let l = self.vec_to_local(dir);
        DVec2::new(self.b * l.x, self.a * l.y)
            .try_normalize()
            .unwrap_or(DVec2::X)
    }

    /// Boundary point at polar angle `theta` (rad) from the centre (eqs.
    /// 2-3, with the misprint of eq. 7 corrected as in docs/physics.md section 1).
    pub fn point_at_polar(&self, theta: f64) -> DVec2 {
        self.point_at_param(self.param_of_polar(theta))
    }

    /// Radius of curvature at parametric angle `(cos l, sin l)`:
    /// `rho = (a^2 sin^2 l + b^2 cos^2 l)^(3/2) / (a b)` (below eq. 19).
    pub fn curvature_radius_at_param(&self, cs: DVec2) -> f64 {
        let q = (self.a * cs.y).powi(2) + (self.b * cs.x).powi(2);
        q * q.sqrt() / (self.a * self.b)
    }

    /// The support point: the boundary point whose outward normal is the
    /// global unit vector `dir`, i.e. the point that maximises `p . dir`.
    /// In the local frame it is `(a^2 dx, b^2 dy) / sqrt(a^2 dx^2 + b^2 dy^2)`.
    pub fn support_point(&self, dir: DVec2) -> DVec2 {
        let d = self.vec_to_local(dir);
        let n = self.support_radius_local(d);
        self.center + self.vec_to_global(DVec2::new(self.a * self.a * d.x, self.b * self.b * d.y) / n)
    }

    /// Support function `h(dir) = max over the ellipse of (p - c) . dir` for
    /// a global unit vector `dir`: `sqrt(a^2 dx^2 + b^2 dy^2)`.
    #[inline]
    pub fn support_distance(&self, dir: DVec2) -> f64 {
        self.support_radius_local(self.vec_to_local(dir))
    }

    #[inline]
    fn support_radius_local(&self, d: DVec2) -> f64 {
        ((self.a * d.x).powi(2) + (self.b * d.y).powi(2)).sqrt()
    }

    /// Radius of curvature at the support point along the global unit
    /// vector `dir` (where the outward normal is `dir`):
    /// `rho = a^2 b^2 / (a^2 dx^2 + b^2 dy^2)^(3/2)`, the formula below
    /// eq. 19 at the parametric angle of that point.
    pub fn curvature_radius_along(&self, dir: DVec2) -> f64 {
        let h = self.support_distance(dir);
        (self.a * self.b).powi(2) / (h * h * h)
    }

    /// Distance from the centre to the boundary along the global unit
    /// direction `dir`: `1 / sqrt(dx^2/a^2 + dy^2/b^2)`.
    pub fn radius_along(&self, dir: DVec2) -> f64 {
        let d = self.vec_to_local(dir);
        1.0 / ((d.x / self.a).powi(2) + (d.y / self.b).powi(2)).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The compare-and-select forms give `f64::max` and `f64::min` for
    /// every order of the semi-axes, equal ones included.
    #[test]
    fn bounding_radius_and_smallest_semi_axis_are_max_and_min() {
        for (a, b) in [(0.099, 0.0495), (0.0495, 0.099), (0.07, 0.07), (1e-300, 2.0)] {
            let e = Ellipse::new(DVec2::ZERO, a, b, 0.3);
            assert_eq!(e.bounding_radius().to_bits(), a.max(b).to_bits(), "{a} {b}");
            assert_eq!(e.smallest_semi_axis().to_bits(), a.min(b).to_bits(), "{a} {b}");
        }
    }
}
