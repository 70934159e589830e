//! Trigonometric polynomials of degree 2 in an angle held as a unit vector,
//! and bracketed root finders on arcs, without trigonometric calls.
//!
//! j's implicit function along i's parametric boundary `p(t)` is
//! `g(t) = k0 + k1 cos t + k2 sin t + k3 cos 2t + k4 sin 2t`
//! ([`crate::contact::ellipse_ellipse_implicit`]); the wall and the circle need degree 1.
//!
//! The root finder the implicit method uses: Halley's method on
//! `TrigPoly2::half_tangent_quartic`, `g` as a quartic in the half-angle
//! tangent of the angle from one end of the arc (`RootSearch`), which
//! needs no square root at all.

use crate::{DVec2, cross};

/// `g(t) = k[0] + k[1] cos t + k[2] sin t + k[3] cos 2t + k[4] sin 2t`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct TrigPoly2 {
    /// The coefficients `k0 .. k4`.
    pub k: [f64; 5],
}

impl TrigPoly2 {
    /// `(g, g')` at `u`.
    #[inline]
    pub(crate) fn value_slope(&self, u: DVec2) -> (f64, f64) {
        let [k0, k1, k2, k3, k4] = self.k;
        let (c2, s2) = (u.x * u.x - u.y * u.y, 2.0 * u.x * u.y);
        (
            k0 + k1 * u.x + k2 * u.y + k3 * c2 + k4 * s2,
            -k1 * u.y + k2 * u.x - 2.0 * k3 * s2 + 2.0 * k4 * c2,
        )
    }

    /// `(g, g', g'')` at `u`.
    #[inline]
    pub(crate) fn value_slope_curvature(&self, u: DVec2) -> (f64, f64, f64) {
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
    pub(crate) fn amplitudes(&self) -> (f64, f64) {
        let [_, k1, k2, k3, k4] = self.k;
        // `hypot` (a libm call) only where the squares could overflow or
        // lose digits to underflow.
        let norm = |x: f64, y: f64| {
            let r = (x * x + y * y).sqrt();
            if r > 1e-150 && r < 1e150 { r } else { x.hypot(y) }
        };
        (norm(k1, k2), norm(k3, k4))
    }
}

/// Iteration cap of [`RootSearch`]: bisection alone halves the bracket
/// each step, so 80 steps reach round-off from any start.
pub(crate) const MAX_ROOT_ITERATIONS: usize = 80;

impl TrigPoly2 {
    /// The same function with angles measured from `u`: `g(t_u + t)` as a
    /// [`TrigPoly2`] in `t`, where `u = (cos t_u, sin t_u)`.
    #[inline]
    pub fn rotated(&self, u: DVec2) -> TrigPoly2 {
        let [k0, k1, k2, k3, k4] = self.k;
        let (c2, s2) = (u.x * u.x - u.y * u.y, 2.0 * u.x * u.y);
        TrigPoly2 {
            k: [
                k0,
                k1 * u.x + k2 * u.y,
                k2 * u.x - k1 * u.y,
                k3 * c2 + k4 * s2,
                k4 * c2 - k3 * s2,
            ],
        }
    }

    /// The derivative `g'` as a [`TrigPoly2`].
    #[inline]
    pub fn derivative(&self) -> TrigPoly2 {
        let [_, k1, k2, k3, k4] = self.k;
        TrigPoly2 {
            k: [0.0, k2, -k1, 2.0 * k4, -2.0 * k3],
        }
    }

    /// `P(s) = (1 + s^2)^2 g(2 atan s)`: with `cos t = (1 - s^2) / (1 +
    /// s^2)` and `sin t = 2 s / (1 + s^2)` in the half-angle tangent `s =
    /// tan(t/2)`, a quartic in `s` with the sign of `g`, whose roots are
    /// `g`'s (for `t` in `(-pi, pi)`) and need no square root to polish.
    #[inline]
    pub(crate) fn half_tangent_quartic(&self) -> Quartic {
        let [k0, k1, k2, k3, k4] = self.k;
        Quartic {
            c: [
                k0 + k1 + k3,
                2.0 * k2 + 4.0 * k4,
                2.0 * k0 - 6.0 * k3,
                2.0 * k2 - 4.0 * k4,
                k0 - k1 + k3,
            ],
        }
    }
}

/// Half-angle tangent `tan(D/2)` of the counter-clockwise angle `D` (less
/// than pi) from the unit vector `lo` to the unit vector `hi`.
#[inline]
pub(crate) fn half_tangent(lo: DVec2, hi: DVec2) -> f64 {
    cross(lo, hi) / (1.0 + lo.dot(hi))
}

/// The unit vector `u` turned counter-clockwise by `2 atan(s)`.
#[inline]
pub(crate) fn turn_by_half_tangent(u: DVec2, s: f64) -> DVec2 {
    let r = 1.0 / (1.0 + s * s);
    let (c, sn) = ((1.0 - s * s) * r, 2.0 * s * r);
    DVec2::new(u.x * c - u.y * sn, u.y * c + u.x * sn)
}

/// `P(s) = c[0] + c[1] s + c[2] s^2 + c[3] s^3 + c[4] s^4`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Quartic {
    /// The coefficients `c0 .. c4`.
    pub c: [f64; 5],
}

impl Quartic {
    /// `(P, P', P'', P''')` at `s`, by Estrin's scheme (short dependency
    /// chains).
    #[inline]
    pub(crate) fn eval4(&self, s: f64) -> (f64, f64, f64, f64) {
        let [c0, c1, c2, c3, c4] = self.c;
        let s2 = s * s;
        let p = (c0 + c1 * s) + s2 * ((c2 + c3 * s) + c4 * s2);
        let dp = (c1 + 2.0 * c2 * s) + s2 * (3.0 * c3 + 4.0 * c4 * s);
        let ddp = (2.0 * c2 + 6.0 * c3 * s) + 12.0 * c4 * s2;
        let dddp = 6.0 * c3 + 24.0 * c4 * s;
        (p, dp, ddp, dddp)
    }

    /// `P` at `s`.
    #[inline]
    pub fn value(&self, s: f64) -> f64 {
        let [c0, c1, c2, c3, c4] = self.c;
        let s2 = s * s;
        (c0 + c1 * s) + s2 * ((c2 + c3 * s) + c4 * s2)
    }

    /// The first step of Halley's method from `s = 0`, where the
    /// derivatives are the coefficients: no evaluation needed.
    #[inline]
    pub(crate) fn halley_from_zero(&self) -> f64 {
        let [c0, c1, c2, c3, _] = self.c;
        halley_step(c0, c1, 2.0 * c2, 6.0 * c3).0
    }

    /// A root of `P` in `[a, b]`, where `P(a)` is negative iff `neg_a` and
    /// `P(b)` has the other sign (or is zero), searched from `start` (see
    /// [`RootSearch`]), stopping early at the first iterate `s` where
    /// `stop(s)` holds.
    #[inline]
    pub(crate) fn root_until(&self, a: f64, b: f64, neg_a: bool, start: f64, stop: impl Fn(f64) -> bool) -> f64 {
        let mut search = RootSearch::new(a, b, neg_a, start);
        while !stop(search.s) && !search.step(self) {}
        search.s
    }
}

/// One step of Halley's method from a point where a function and its first
/// three derivatives are `p, dp, ddp, dddp`: `-2 p P' / (2 P'^2 - p P'')`,
/// or Newton's `-p / P'` where the Halley correction would more than double
/// the Newton step. Also says whether the step converges: the error it
/// leaves is at most `K |step|^3`, with `K = (P''/P')^2 / 4 + |P'''/(6
/// P')|` bounding Halley's error constant (valid while the step is small on
/// the scale of `P'/P''`, which is required too), and that must be below
/// `1e-17`: another step would not move the root. A non-finite step (`P' =
/// 0`) is returned as it is, for the caller to reject.
#[inline]
pub(crate) fn halley_step(p: f64, dp: f64, ddp: f64, dddp: f64) -> (f64, bool) {
    let dp2 = dp * dp;
    let den = 2.0 * dp2 - p * ddp;
    let step = if den >= dp2 { -2.0 * p * dp / den } else { -p / dp };
    // The tests above, multiplied through by |P'| and by P'^2.
    let e = step.abs();
    let converged =
        e * ddp.abs() <= 1e-3 * dp.abs() && (0.25 * ddp * ddp + (dddp * dp).abs() / 6.0) * (e * e * e) <= 1e-17 * dp2;
    (step, converged)
}

/// A bracketed root search on a [`Quartic`], one step at a time, so that
/// independent searches can be interleaved and their latencies overlap.
///
/// Halley's method ([`halley_step`], cubic convergence) kept inside the
/// shrinking bracket `[a, b]`, bisection where it leaves it (Numerical
/// Recipes' `rtsafe` with Halley for Newton); done when a step converges,
/// the bracket has shrunk to round-off, `P` is exactly zero, or after
/// [`MAX_ROOT_ITERATIONS`] steps.
#[derive(Clone, Copy, Debug)]
pub(crate) struct RootSearch {
    /// Lower end of the bracket: `P(a)` is negative iff
    /// [`RootSearch::neg_a`].
    pub a: f64,
    /// Upper end of the bracket: `P(b)` has the other sign, or is zero.
    pub b: f64,
    /// The current iterate; the root once [`RootSearch::done`].
    pub s: f64,
    /// Whether `P(a) < 0`.
    pub neg_a: bool,
    /// Whether the search has ended.
    pub done: bool,
    steps: u32,
}

impl RootSearch {
    /// A search in `[a, b]` from `start` (from the middle when `start` is
    /// not inside).
    #[inline]
    pub fn new(a: f64, b: f64, neg_a: bool, start: f64) -> Self {
        let s = if start > a && start < b { start } else { 0.5 * (a + b) };
        Self {
            a,
            b,
            s,
            neg_a,
            done: false,
            steps: 0,
        }
    }

    /// One step on `p`; returns [`RootSearch::done`].
    #[inline]
    pub fn step(&mut self, p: &Quartic) -> bool {
        let s = self.s;
        let (f, df, ddf, dddf) = p.eval4(s);
        self.steps += 1;
        if f == 0.0 {
            self.done = true;
            return true;
        }
        if (f < 0.0) == self.neg_a {
            self.a = s;
        } else {
            self.b = s;
        }
        let (a, b) = (self.a, self.b);
        let (step, converged) = halley_step(f, df, ddf, dddf);
        let next = s + step;
        if next >= a && next <= b && (converged || (next != a && next != b)) {
            self.s = next;
            self.done = converged;
        } else {
            self.s = 0.5 * (a + b);
            self.done = b - a <= (4.0 * f64::EPSILON * b.abs().max(a.abs())).max(1e-17);
        }
        self.done |= self.steps >= MAX_ROOT_ITERATIONS as u32;
        self.done
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit(t: f64) -> DVec2 {
        let (s, c) = t.sin_cos();
        DVec2::new(c, s)
    }

    const G: TrigPoly2 = TrigPoly2 {
        k: [0.3, -1.1, 0.7, 0.9, -0.4],
    };

    #[test]
    fn quartic_is_g_in_the_half_angle_tangent() {
        for n in 0..40 {
            let (t0, t) = (0.37 * n as f64, -1.5 + 0.075 * n as f64);
            let u0 = unit(t0);
            let (s, w) = ((0.5 * t).tan(), 1.0 + (0.5 * t).tan().powi(2));
            let p = G.rotated(u0).half_tangent_quartic();
            let q = G.rotated(u0).derivative().half_tangent_quartic();
            let (g, dg) = G.value_slope(unit(t0 + t));
            assert!((p.value(s) - w * w * g).abs() < 1e-13, "P at {t}");
            assert!((q.value(s) - w * w * dg).abs() < 1e-13, "Q at {t}");
            let u = turn_by_half_tangent(u0, s);
            assert!((u - unit(t0 + t)).length() < 1e-15);
            assert!((half_tangent(u0, u) - s).abs() < 1e-14 * (1.0 + s.abs()));
        }
    }

    #[test]
    fn eval4_matches_differences() {
        let p = G.rotated(unit(0.8)).half_tangent_quartic();
        let (s, h) = (0.3, 1e-6);
        let (f, df, ddf, dddf) = p.eval4(s);
        let (fp, dfp, ddfp, _) = p.eval4(s + h);
        let (fm, dfm, ddfm, _) = p.eval4(s - h);
        assert!((f - p.value(s)).abs() < 1e-15);
        assert!((df - (fp - fm) / (2.0 * h)).abs() < 1e-8);
        assert!((ddf - (dfp - dfm) / (2.0 * h)).abs() < 1e-8);
        assert!((dddf - (ddfp - ddfm) / (2.0 * h)).abs() < 1e-7);
    }

    #[test]
    fn root_search_brackets_and_converges() {
        // (s - 0.2) (s + 0.5) (s^2 + 1): one root in [0, 1], from any start.
        let p = Quartic {
            c: [-0.1, 0.3, 0.9, 0.3, 1.0],
        };
        for start in [0.0, 0.01, 0.2, 0.5, 0.99, 1.0, 7.0, f64::NAN] {
            let s = p.root_until(0.0, 1.0, true, start, |_| false);
            assert!((s - 0.2).abs() < 1e-15, "from {start}: {s}");
        }
        // Stopping early: at the first iterate where P > 0.
        let s = p.root_until(0.0, 1.0, true, 0.9, |s| p.value(s) > 0.0);
        assert_eq!(s, 0.9);
    }
}
