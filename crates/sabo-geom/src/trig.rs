//! Trigonometric polynomials of degree 2 in an angle held as a unit vector,
//! and a bracketed root finder on arcs, without trigonometric calls.
//!
//! j's implicit function along i's parametric boundary `p(t)` is
//! `g(t) = k0 + k1 cos t + k2 sin t + k3 cos 2t + k4 sin 2t`
//! ([`crate::implicit`]); the wall and the circle need degree 1.

use crate::{DVec2, cross};

/// `g(t) = k[0] + k[1] cos t + k[2] sin t + k[3] cos 2t + k[4] sin 2t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TrigPoly2 {
    /// The coefficients `k0 .. k4`.
    pub k: [f64; 5],
}

/// Which function of a [`TrigPoly2`] a root is sought of.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Order {
    /// `g` itself (intersection points).
    Value,
    /// `g'` (extrema of `g`).
    Slope,
}

impl TrigPoly2 {
    /// `g` at the angle `u = (cos t, sin t)`.
    #[inline]
    pub fn value(&self, u: DVec2) -> f64 {
        let [k0, k1, k2, k3, k4] = self.k;
        let (c2, s2) = (u.x * u.x - u.y * u.y, 2.0 * u.x * u.y);
        k0 + k1 * u.x + k2 * u.y + k3 * c2 + k4 * s2
    }

    /// `(g, g')` at `u`.
    #[inline]
    pub fn value_slope(&self, u: DVec2) -> (f64, f64) {
        let [k0, k1, k2, k3, k4] = self.k;
        let (c2, s2) = (u.x * u.x - u.y * u.y, 2.0 * u.x * u.y);
        (
            k0 + k1 * u.x + k2 * u.y + k3 * c2 + k4 * s2,
            -k1 * u.y + k2 * u.x - 2.0 * k3 * s2 + 2.0 * k4 * c2,
        )
    }

    /// `(g', g'')` at `u`.
    #[inline]
    pub fn slope_curvature(&self, u: DVec2) -> (f64, f64) {
        let [_, k1, k2, k3, k4] = self.k;
        let (c2, s2) = (u.x * u.x - u.y * u.y, 2.0 * u.x * u.y);
        (
            -k1 * u.y + k2 * u.x - 2.0 * k3 * s2 + 2.0 * k4 * c2,
            -k1 * u.x - k2 * u.y - 4.0 * k3 * c2 - 4.0 * k4 * s2,
        )
    }

    /// `(g, g', g'')` at `u`.
    #[inline]
    pub fn value_slope_curvature(&self, u: DVec2) -> (f64, f64, f64) {
        let [k0, k1, k2, k3, k4] = self.k;
        let (c2, s2) = (u.x * u.x - u.y * u.y, 2.0 * u.x * u.y);
        (
            k0 + k1 * u.x + k2 * u.y + k3 * c2 + k4 * s2,
            -k1 * u.y + k2 * u.x - 2.0 * k3 * s2 + 2.0 * k4 * c2,
            -k1 * u.x - k2 * u.y - 4.0 * k3 * c2 - 4.0 * k4 * s2,
        )
    }

    /// Amplitudes `(R1, R2)` of the degree-1 and degree-2 parts:
    /// `R1 = |(k1, k2)|`, `R2 = |(k3, k4)|`. The `m`-th derivative of `g`
    /// (`m >= 1`) is bounded by `R1 + 2^m R2` everywhere.
    #[inline]
    pub fn amplitudes(&self) -> (f64, f64) {
        let [_, k1, k2, k3, k4] = self.k;
        (k1.hypot(k2), k3.hypot(k4))
    }

    /// The function of `order` and its derivative at `u`.
    #[inline]
    pub fn eval(&self, u: DVec2, order: Order) -> (f64, f64) {
        match order {
            Order::Value => self.value_slope(u),
            Order::Slope => self.slope_curvature(u),
        }
    }

    /// A root of the function of `order` on the arc from `lo` to `hi`
    /// (unit vectors, counter-clockwise, less than pi apart), where it has
    /// the value `f_lo` at `lo` and the opposite sign (or zero) at `hi`.
    ///
    /// The arc is parametrised by `tau` in `[0, 1]` as `normalize(lo + tau
    /// (hi - lo))`, monotone in angle; Newton on `tau` (with `dt/dtau =
    /// cross(v, hi - lo)/|v|^2`) is kept inside the shrinking bracket and
    /// replaced by bisection when it leaves it (Numerical Recipes' `rtsafe`).
    /// Returns the root as a unit vector.
    pub fn root_on_arc(&self, lo: DVec2, hi: DVec2, f_lo: f64, f_hi: f64, order: Order) -> DVec2 {
        let w = hi - lo;
        let neg_lo = f_lo < 0.0;
        let (mut a, mut b) = (0.0f64, 1.0f64);
        // Regula falsi start: good when the function is near linear.
        let mut tau = if f_lo != f_hi {
            (f_lo / (f_lo - f_hi)).clamp(0.0, 1.0)
        } else {
            0.5
        };
        let mut u = lo;
        for _ in 0..MAX_ROOT_ITERATIONS {
            let v = lo + w * tau;
            let r2 = v.length_squared();
            u = v / r2.sqrt();
            let (f, df) = self.eval(u, order);
            if f == 0.0 {
                return u;
            }
            if (f < 0.0) == neg_lo {
                a = tau;
            } else {
                b = tau;
            }
            let dfdtau = df * cross(v, w) / r2;
            let newton = tau - f / dfdtau;
            let next = if newton > a && newton < b {
                newton
            } else {
                0.5 * (a + b)
            };
            let step = (next - tau).abs();
            tau = next;
            if step <= TAU_TOLERANCE || b - a <= TAU_TOLERANCE {
                break;
            }
        }
        let v = lo + w * tau;
        if v.length_squared() > 0.0 { v.normalize() } else { u }
    }
}

/// Iteration cap of [`TrigPoly2::root_on_arc`]: bisection alone halves the
/// bracket each step, so 80 steps reach round-off from any start.
pub const MAX_ROOT_ITERATIONS: usize = 80;

/// Convergence tolerance in the arc parameter `tau` of
/// [`TrigPoly2::root_on_arc`]: a few ulps of 1, so roots are found to
/// round-off.
pub const TAU_TOLERANCE: f64 = 4.0 * f64::EPSILON;
