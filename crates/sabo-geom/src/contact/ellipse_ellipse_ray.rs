//! The paper's contact method, kept as the reference: the ray distance
//! `L(theta)` (eq. 9), its minimum (eqs. 10-11) and the contact built on it
//! (section 2 (1)-(3); docs/physics.md section 2).
//!
//! From i's boundary point `A(theta)` at polar angle `theta` (eqs. 2-3) a
//! ray runs outward along `d = (cos theta, sin theta)`. Written in j's
//! local frame as `q + s e` (`q` is A and `e` is d, both in j's frame), it
//! meets j's boundary (eq. 1-b) where
//!
//! ```text
//! a2 s^2 + 2 b s + c = 0,   a2 = e.W e,  b = q.W e,  c = q.W q - 1,  W = diag(1/a_j^2, 1/b_j^2)
//! ```
//!
//! which is eq. 8 with `Y' = 0`; `L` is its smaller root (eq. 9: the same
//! quantity as the paper's `R`, `gamma` form, without the trigonometry).
//! `c = F_j(A)` is j's implicit function at A, so `L < 0` exactly where A is
//! inside j: the sign of `L` is the sign of `c`, with `+inf` counted as
//! positive. `L` is continuous where the ray points into j at A (`b < 0`)
//! but jumps between a negative value and `+inf` where it points out
//! (`b > 0`); `c` is smooth everywhere. The roots of `L = 0` of the paper
//! are therefore bracketed on the sign of `L` and polished with Newton steps
//! on `c`, kept inside the bracket.
//!
//! The contact test is `min L < 0` (eq. 10; exact touching, `min L = 0`,
//! is no contact, as for the other methods). The minimum is found by
//! safeguarded Newton on `dL/dtheta = 0` (eq. 11) from the centre line,
//! checked against a scan of `theta`, because bare Newton diverges or stops
//! on another stationary point for about half of all pairs at aspect 10:
//!
//! - Reach window: the ray from A lies on the polar line from `c_i`, so
//!   when `c_i` is outside j only the polar angles of the cone from `c_i`
//!   tangent to j can give a finite `L`. The scan covers that window
//!   (`WINDOW_SAMPLES` points, both ends on the cone), or the whole circle
//!   (`FULL_SAMPLES` points) when `c_i` is inside j, plus the polar angles
//!   of `PARAM_SAMPLES` points equally spaced in i's parametric angle.
//! - Hidden sign changes: between two scan points on the same side of j,
//!   an extremum of `c` (where the slope of `c` turns) or a Newton probe on
//!   `c` (where `c` heads for zero) finds an arc of i too narrow for the
//!   scan, grazing overlaps included, and adds it to the scan.
//! - Newton on `dL/dtheta = 0` runs from the start angle and from every
//!   basin of the scan (discrete local minima and slope sign changes of
//!   `L`) that does not already hold the result; the ends of the arcs of i
//!   inside j are candidates too, since where `L` jumps its lowest value can
//!   sit on the jump. The lowest `L` wins. Each run keeps a bracket on the
//!   minimum, limits its steps, takes only steps that lower `L`, and
//!   bisects towards the descent side when Newton fails (negative
//!   curvature, a step out of the bracket or too long, `L` infinite or
//!   higher at the trial point).
//!
//! [`contact()`] first rejects pairs separated along the centre line, and
//! pairs where the first Newton run ends on `L > 0` and a separating axis
//! along the normals there proves them disjoint (both exact tests on the
//! support functions); only the rest are scanned.
//!
//! The intersection points are the sign changes of `L` around the circle,
//! on either side of the minimum; two give a [`ContactKind::Lens`] built by
//! `contact::lens_from_params`, four a [`ContactKind::Crossing`], none a
//! [`ContactKind::Contained`] (i inside j when `min L < 0`; j inside i when
//! no ray of i meets j but `c_j` is inside i, which `L`, `+inf` on every
//! ray, cannot see), more a [`ContactKind::Degenerate`]: the same answers as
//! [`crate::contact::ellipse_ellipse_implicit`].

use std::f64::consts::{PI, TAU};

use super::{self as contact, Contact, ContactKind};
use crate::{DVec2, Ellipse, cross, perp};

/// Scan points across the reach window (an angle below pi), its ends
/// included. At aspect 10 the narrowest feature of `L`, the tip of j seen
/// from `c_i`, spans about a tenth of the window, so 32 points put three
/// or more samples across it.
pub(crate) const WINDOW_SAMPLES: usize = 32;

/// Scan points around the whole circle when `c_i` is inside j (every ray
/// meets j): the spacing of [`WINDOW_SAMPLES`] at its widest window.
pub(crate) const FULL_SAMPLES: usize = 64;

/// Scan points equally spaced in i's parametric angle (eq. 2's `alpha`),
/// added where they fall in the reach window. `c` along i's boundary is a
/// trigonometric polynomial of degree 2 in `alpha`, with at most four
/// extrema, while the polar spacing is coarse in `alpha` near i's tips
/// (`d alpha / d theta = a/b` there). With these, a sign change escapes
/// the extremum test only if two extrema of `c` fall within 22.5 degrees of
/// `alpha`, half the spacing of [`crate::contact::ellipse_ellipse_implicit`]'s samples (and then the
/// Newton probes usually catch it).
pub(crate) const PARAM_SAMPLES: usize = 16;

/// Samples of a scan before hidden sign changes are added.
const MAX_SAMPLES: usize = FULL_SAMPLES + PARAM_SAMPLES;

/// Hidden sign changes added to a scan. Each one adds two intersection
/// points and there are at most four, so more come only from coincident
/// boundaries, which are [`ContactKind::Degenerate`] whatever the count.
const MAX_HIDDEN: usize = 8;

/// Capacity of a scan.
const MAX_POINTS: usize = MAX_SAMPLES + MAX_HIDDEN;

/// Intersection points kept; two convex boundaries cross at most four
/// times, so more than four means they coincide to round-off.
const MAX_CROSSINGS: usize = 8;

/// Largest Newton step (rad) on `dL/dtheta = 0`. The quadratic model of `L`
/// is trusted only over the angular scale of its narrowest feature, about
/// `b/a = 0.1` rad for aspect 10 (the tip of an ellipse seen from its
/// centre).
const MAX_NEWTON_STEP: f64 = 0.1;

/// Step cap of one minimisation run: Newton converges in a handful of
/// steps, the bisection fallback halves the bracket (at most `2 pi` wide)
/// each step, so this reaches [`MIN_ANGLE_TOL`] from any start.
const MAX_DESCENT_STEPS: usize = 100;

/// Angular tolerance (rad) at which a minimisation's bracket counts as
/// closed (on a jump of `L`, or an end of its interval), where `L`,
/// approached with a finite slope, is within `1e-12` of the size of its
/// limit. A smooth minimum is converged on the value of `L` instead.
const MIN_ANGLE_TOL: f64 = 1e-12;

/// A minimisation whose bracket closes this close (rad) to an end of its
/// interval, still descending, stopped on that end: far below any feature
/// of `L`, far above where brackets close ([`MIN_ANGLE_TOL`]).
const END_MARGIN: f64 = 1e-9;

/// Newton probes on `c` in one scan interval (see [`hidden_sign_change`]):
/// from an end, they reach a hidden root or pass the extremum of `c` within
/// a few steps; the cap bounds the work where `c` creeps towards zero
/// without reaching it.
const MAX_PROBES: usize = 8;

/// Probes go this many Newton steps from their end: Newton on a convex `c`
/// approaches a root from outside and would never cross it; twice its step
/// lands past the root (or past the extremum) unless `c` is far from
/// linear, when the next probe does.
const PROBE_OVERSHOOT: f64 = 2.0;

/// Step cap of a bracketed root search: bisection alone needs about 60
/// halvings to bring a bracket below pi down to a few ulps.
const MAX_ROOT_STEPS: usize = 100;

/// Root tolerance in ulps of the angle: roots of `c` are found to
/// round-off.
const ROOT_ULPS: f64 = 4.0;

/// Everything one ray gives: `L` (eq. 9) with its first two derivatives,
/// and the quadratic's `b` and `c`, with the derivatives of `c`.
#[derive(Clone, Copy, Debug)]
struct RayEval {
    /// Polar angle (rad), not reduced.
    theta: f64,
    /// `L(theta)`, `+inf` when the ray misses j or meets it only behind A.
    l: f64,
    /// `dL/dtheta`; 0 where `L` is infinite, `+-inf` at an exact tangency.
    dl: f64,
    /// `d2L/dtheta2`; 0 where `L` is infinite or at an exact tangency.
    d2l: f64,
    /// `c = F_j(A)`, j's implicit function at A (eq. 1-b).
    c: f64,
    /// `dc/dtheta`.
    dc: f64,
    /// `d2c/dtheta2`.
    d2c: f64,
}

impl RayEval {
    /// A placeholder for arrays, overwritten before use.
    const UNSET: Self = Self {
        theta: 0.0,
        l: f64::INFINITY,
        dl: 0.0,
        d2l: 0.0,
        c: 0.0,
        dc: 0.0,
        d2c: 0.0,
    };

    /// A is inside j: `L < 0` (then `c <= 0`).
    #[inline]
    fn inside(&self) -> bool {
        self.l < 0.0
    }

    /// The same ray with its angle moved by whole turns (`L`, `c` and their
    /// derivatives are periodic).
    #[inline]
    fn shifted(mut self, turns: f64) -> Self {
        self.theta += turns * TAU;
        self
    }
}

/// Ellipses i and j with the constants that every ray between them shares.
struct Pair<'a> {
    i: &'a Ellipse,
    j: &'a Ellipse,
    /// `(1/a_i^2, 1/b_i^2)`, for i's polar radius.
    wi: DVec2,
    /// `(1/a_j^2, 1/b_j^2)`: the diagonal of `W`.
    wj: DVec2,
}

impl<'a> Pair<'a> {
    fn new(i: &'a Ellipse, j: &'a Ellipse) -> Self {
        let w = |e: &Ellipse| DVec2::new((e.a * e.a).recip(), (e.b * e.b).recip());
        Self {
            i,
            j,
            wi: w(i),
            wj: w(j),
        }
    }

    /// Size scale of the pair, for tolerances on `L`.
    fn scale(&self) -> f64 {
        self.i.bounding_radius() + self.j.bounding_radius()
    }

    /// Angle of the centre line `c_j - c_i` (0 when the centres coincide).
    fn centre_angle(&self) -> f64 {
        let e = self.j.center - self.i.center;
        e.y.atan2(e.x)
    }

    /// The ray of eq. 9 at polar angle `theta`, with derivatives.
    ///
    /// `A(theta) = c_i + r(theta) d` with i's polar radius `r = k^(-1/2)`,
    /// `k = (d.u_i)^2/a_i^2 + (d.v_i)^2/b_i^2` (eqs. 2-3 without the
    /// parametric detour), so `dA/dtheta = r' d + r perp(d)`, and
    /// `d(d)/dtheta = perp(d)`. The derivatives of the root follow from
    /// differentiating `f(s, theta) = a2 s^2 + 2 b s + c = 0` implicitly:
    /// `s' = -f_t / f_s`, `s'' = -(f_tt + 2 f_st s' + f_ss s'^2) / f_s`, with
    /// `f_s = 2 (a2 s + b) = -2 sqrt(b^2 - a2 c)` at the smaller root.
    fn eval(&self, theta: f64) -> RayEval {
        let (i, j, wi, wj) = (self.i, self.j, self.wi, self.wj);
        let (sin, cos) = theta.sin_cos();
        let d = DVec2::new(cos, sin);
        let p = perp(d);

        // i's polar radius and its derivatives.
        let li = i.vec_to_local(d);
        let k = li.x * li.x * wi.x + li.y * li.y * wi.y;
        let dk = 2.0 * li.x * li.y * (wi.y - wi.x);
        let d2k = 2.0 * (li.x * li.x - li.y * li.y) * (wi.y - wi.x);
        let r = k.sqrt().recip();
        let r3 = r * r * r;
        let dr = -0.5 * r3 * dk;
        let d2r = 0.75 * r3 * r * r * dk * dk - 0.5 * r3 * d2k;
        let a_pt = i.center + d * r;
        let da = d * dr + p * r;
        let d2a = d * (d2r - r) + p * (2.0 * dr);

        // The ray in j's frame; `e' = perp(e)`, `e'' = -e`.
        let q = j.to_local(a_pt);
        let q1 = j.vec_to_local(da);
        let q2 = j.vec_to_local(d2a);
        let e = j.vec_to_local(d);
        let e1 = perp(e);
        let wd = |x: DVec2, y: DVec2| x.x * y.x * wj.x + x.y * y.y * wj.y;

        let a2 = wd(e, e);
        let da2 = 2.0 * wd(e, e1);
        let d2a2 = 2.0 * (wd(e1, e1) - a2);
        let b = wd(q, e);
        let db = wd(q1, e) + wd(q, e1);
        let d2b = wd(q2, e) + 2.0 * wd(q1, e1) - b;
        let c = wd(q, q) - 1.0;
        let dc = 2.0 * wd(q, q1);
        let d2c = 2.0 * (wd(q1, q1) + wd(q, q2));

        let (l, dl, d2l) = smaller_root(a2, b, c)
            .map(|(l, sq)| {
                let f_t = da2 * l * l + 2.0 * db * l + dc;
                if sq > 0.0 {
                    let dl = f_t / (2.0 * sq);
                    let f_st = 2.0 * (da2 * l + db);
                    let f_tt = d2a2 * l * l + 2.0 * d2b * l + d2c;
                    let d2l = (f_tt + 2.0 * f_st * dl + 2.0 * a2 * dl * dl) / (2.0 * sq);
                    (l, dl, if d2l.is_finite() { d2l } else { 0.0 })
                } else {
                    let dl = if f_t == 0.0 { 0.0 } else { f64::INFINITY.copysign(f_t) };
                    (l, dl, 0.0)
                }
            })
            .unwrap_or((f64::INFINITY, 0.0, 0.0));

        RayEval {
            theta,
            l,
            dl,
            d2l,
            c,
            dc,
            d2c,
        }
    }
}

/// The smaller root of `a2 s^2 + 2 b s + c = 0` (`a2 > 0`) and
/// `sqrt(b^2 - a2 c)`, or `None` when there is no real root or both roots
/// are negative (eq. 9 and docs/physics.md section 2).
///
/// The roots are `Q / a2` and `c / Q` with `Q = -(b + sign(b) sqrt(b^2 - a2
/// c))`, which never subtracts nearly equal numbers.
#[inline]
fn smaller_root(a2: f64, b: f64, c: f64) -> Option<(f64, f64)> {
    let disc = b * b - a2 * c;
    let sq = if disc >= 0.0 { disc.sqrt() } else { return None };
    let big = -(b + sq.copysign(b));
    let (s1, s2) = if big != 0.0 { (big / a2, c / big) } else { (0.0, 0.0) };
    let (lo, hi) = (s1.min(s2), s1.max(s2));
    if hi < 0.0 { None } else { Some((lo, sq)) }
}

/// The ray distance `L(theta)` of eq. 9: from i's boundary point `A(theta)`
/// at polar angle `theta` (eqs. 2-3, [`Ellipse::point_at_polar`]) along
/// `(cos theta, sin theta)` to j's boundary, the smaller root of the ray's
/// quadratic in j's frame (eq. 8 with `Y' = 0`; see the module docs).
///
/// `f64::INFINITY` when the ray misses j or both roots are negative (j lies
/// behind A); negative, minus the distance back to j's boundary, when A is
/// inside j; 0 when A is on j's boundary and the ray points into j.
pub fn ray_distance(i: &Ellipse, j: &Ellipse, theta: f64) -> f64 {
    Pair::new(i, j).eval(theta).l
}

/// `(L(theta), dL/dtheta)` of eq. 9, the slope by implicit differentiation
/// of the ray's quadratic (the derivative that eq. 11 sets to zero).
///
/// The slope is 0 where `L` is infinite, and `+-inf` at an exact tangency
/// of the ray to j, where `L` ends with a square-root profile.
pub fn ray_distance_slope(i: &Ellipse, j: &Ellipse, theta: f64) -> (f64, f64) {
    let e = Pair::new(i, j).eval(theta);
    (e.l, e.dl)
}

/// The minimum of `L` over `theta` (eqs. 10-11): `(theta_min, L_min)`.
///
/// Safeguarded Newton on `dL/dtheta = 0` from `start` (a previous
/// contact's angle; ignored where `L` is infinite there) or from the centre
/// line `c_j - c_i`, checked against a scan of the reach window (module
/// docs). `L_min < 0` exactly when i's boundary enters j; `L_min = +inf`
/// when no ray of i meets j, j lying inside i included.
///
/// `theta_min` is the angle `L_min` was evaluated at, not reduced to a
/// range (it lies within a turn of the centre-line angle), so that
/// `ray_distance(i, j, theta_min) == L_min` exactly, also where the minimum
/// sits on a jump of `L`.
pub fn min_ray_distance(i: &Ellipse, j: &Ellipse, start: Option<f64>) -> (f64, f64) {
    let pair = Pair::new(i, j);
    let window = reach_window(&pair);
    let first = first_run(&pair, window, start);
    let m = Scan::new(&pair, window).minimum(&pair, first);
    (m.theta, m.l)
}

/// Contact of ellipses i and j by the paper's method (section 2 (2)-(3)):
/// contact iff `min L < 0` (eq. 10), `P1`, `P2` the sign changes of `L` on
/// either side of the minimum, with the conventions and hard-case answers
/// of [`crate::contact::ellipse_ellipse_implicit::contact`] (see [`ContactKind`] and the module
/// docs). Callers normally use [`crate::ellipse_ellipse()`] with
/// [`crate::ContactMethod::PaperRay`], which rejects far pairs first.
pub fn contact(i: &Ellipse, j: &Ellipse) -> Option<Contact> {
    // Exact rejection: separated along the centre line (support functions),
    // hence disjoint. Touching (zero overlap) goes on to the full test.
    if let Some(n) = (j.center - i.center).try_normalize()
        && contact::overlap_along(i, j, n) < 0.0
    {
        return None;
    }
    let pair = Pair::new(i, j);
    let window = reach_window(&pair);
    let first = first_run(&pair, window, None);
    if first.0.l > 0.0 && first.0.l.is_finite() && separated_near(&pair, &first.0) {
        return None;
    }
    let scan = Scan::new(&pair, window);
    let min = scan.minimum(&pair, first);
    if !min.inside() {
        // i's boundary never enters j: disjoint, touching, or j inside i.
        return i
            .contains(j.center)
            .then(|| contact::contained(i, j, false, ContactKind::Contained));
    }
    let x = scan.crossings_with(&pair, &min);
    let at = x.kept();
    match x.count {
        0 => Some(contact::contained(i, j, true, ContactKind::Contained)),
        2 => {
            let (p1, p2) = if at[0].entering {
                (at[0].theta, at[1].theta)
            } else {
                (at[1].theta, at[0].theta)
            };
            Some(contact::lens_from_params(
                i,
                j,
                i.param_of_polar(p1),
                i.param_of_polar(p2),
            ))
        }
        4 => {
            let q = [0, 1, 2, 3].map(|k| i.point_at_polar(at[k].theta));
            Some(contact::crossing(i, j, q))
        }
        _ => Some(contact::contained(i, j, true, ContactKind::Degenerate)),
    }
}

/// The paper's Newton run (eq. 11) from `start` (where `L` is finite there)
/// or the centre line, over the reach window `window` (or a turn around
/// the start): the [`descend`] result, or the start with `L = +inf` and
/// `false` when `L` is infinite there.
fn first_run(pair: &Pair, window: Option<(f64, f64)>, start: Option<f64>) -> (RayEval, bool) {
    let mut x = pair.eval(pair.centre_angle());
    if let Some(t) = start.filter(|t| t.is_finite()) {
        let y = pair.eval(t);
        if y.l.is_finite() {
            x = y;
        }
    }
    if !x.l.is_finite() {
        return (x, false);
    }
    let (lo, hi) = match window {
        Some((lo, hi)) => {
            x.theta = lo + (x.theta - lo).rem_euclid(TAU);
            (lo.min(x.theta), hi.max(x.theta))
        }
        None => (x.theta - PI, x.theta + PI),
    };
    descend(pair, x, lo, hi)
}

/// An exact certificate that i and j are disjoint, tried where the first
/// Newton run ends on a ray `x` with `L > 0`: a separating axis (support
/// functions, as [`contact::overlap_along`]) along i's normal at A, along
/// j's normal where the ray meets j, or their mean. Near the minimum of `L`
/// these are close to the common normal, so this settles all but the most
/// nearly touching of the disjoint pairs without the scan.
fn separated_near(pair: &Pair, x: &RayEval) -> bool {
    let (i, j) = (pair.i, pair.j);
    let d = DVec2::new(x.theta.cos(), x.theta.sin());
    let a = i.center + d * i.radius_along(d);
    let hit = a + d * x.l;
    // Outward normals from the gradients of the implicit functions.
    let normal = |e: &Ellipse, w: DVec2, p: DVec2| {
        let q = e.to_local(p);
        e.vec_to_global(DVec2::new(q.x * w.x, q.y * w.y)).normalize_or_zero()
    };
    let n_i = normal(i, pair.wi, a);
    let n_j = -normal(j, pair.wj, hit);
    [n_i, n_j, (n_i + n_j).normalize_or_zero()]
        .iter()
        .any(|&n| n != DVec2::ZERO && contact::overlap_along(i, j, n) < 0.0)
}

/// The polar angles `(lo, hi)` from `c_i` whose lines meet j: the cone from
/// `c_i` tangent to j, `lo <= centre angle <= hi`, `hi - lo < pi`. `None`
/// when `c_i` is inside or on j, where every line does.
///
/// In j's frame scaled to the unit circle, `c_i` is `P` with `|P| > 1` and
/// the tangent points are `T = (P + sigma s perp(P)) / |P|^2`, `s =
/// sqrt(|P|^2 - 1)`, so the tangent directions are `sigma perp(P) - s P`
/// (scaled back), which stay accurate as `c_i` approaches j's boundary.
fn reach_window(pair: &Pair) -> Option<(f64, f64)> {
    let (i, j) = (pair.i, pair.j);
    let p = j.to_local(i.center);
    let ps = DVec2::new(p.x / j.a, p.y / j.b);
    let n2 = ps.length_squared();
    if n2 <= 1.0 || n2.is_nan() {
        return None;
    }
    let s = (n2 - 1.0).sqrt();
    let centre = j.center - i.center;
    let edge = |sigma: f64| {
        let t = perp(ps) * sigma - ps * s;
        let v = j.vec_to_global(DVec2::new(t.x * j.a, t.y * j.b));
        cross(centre, v).atan2(centre.dot(v))
    };
    let (e1, e2) = (edge(1.0), edge(-1.0));
    let c = pair.centre_angle();
    Some((c + e1.min(e2), c + e1.max(e2)))
}

/// Angular tolerance of a root near angle `t`: a few ulps.
#[inline]
fn root_tol(t: f64) -> f64 {
    ROOT_ULPS * f64::EPSILON * (1.0 + t.abs())
}

/// Which smooth function a bracketed root search polishes.
#[derive(Clone, Copy)]
enum Target {
    /// `c = F_j(A)`: the roots are the intersection points; the bracket is
    /// kept on the sign of `L`.
    Crossing,
    /// `dc/dtheta`: the extrema of `c`.
    Extremum,
}

impl Target {
    #[inline]
    fn negative(self, x: &RayEval) -> bool {
        match self {
            Target::Crossing => x.inside(),
            Target::Extremum => x.dc < 0.0,
        }
    }

    #[inline]
    fn value_slope(self, x: &RayEval) -> (f64, f64) {
        match self {
            Target::Crossing => (x.c, x.dc),
            Target::Extremum => (x.dc, x.d2c),
        }
    }
}

/// The root of `target` between `lo` and `hi` (`lo.theta < hi.theta`),
/// where [`Target::negative`] differs: bisection with Newton steps taken
/// only when they land inside the shrinking bracket (Numerical Recipes'
/// `rtsafe`), started by regula falsi.
///
/// Returns the root estimate and the last points evaluated on `lo`'s and
/// on `hi`'s side (`lo` or `hi` themselves if none).
fn bracket_root(pair: &Pair, lo: &RayEval, hi: &RayEval, target: Target) -> [RayEval; 3] {
    let neg_lo = target.negative(lo);
    let (mut a, mut b) = (*lo, *hi);
    let (f_lo, f_hi) = (target.value_slope(lo).0, target.value_slope(hi).0);
    let frac = if f_lo != f_hi {
        (f_lo / (f_lo - f_hi)).clamp(0.0, 1.0)
    } else {
        0.5
    };
    let mut x = pair.eval(a.theta + (b.theta - a.theta) * frac);
    for _ in 0..MAX_ROOT_STEPS {
        if target.negative(&x) == neg_lo {
            a = x;
        } else {
            b = x;
        }
        let (f, df) = target.value_slope(&x);
        let newton = x.theta - f / df;
        let next = if newton > a.theta && newton < b.theta {
            newton
        } else {
            0.5 * (a.theta + b.theta)
        };
        let tol = root_tol(x.theta);
        if b.theta - a.theta <= tol || (next - x.theta).abs() <= tol {
            break;
        }
        x = pair.eval(next);
    }
    [x, a, b]
}

/// A local minimum of `L` on `[lo, hi]` from `x` (finite `L`, inside the
/// interval): safeguarded Newton on `dL/dtheta = 0` (eq. 11).
///
/// The interval is kept as a bracket: a point with `L' > 0` bounds the
/// minimum ahead from above, `L' < 0` from below, and a trial point that
/// does not lower `L` bounds it too. The Newton step is used when the
/// curvature is positive, the step is at most [`MAX_NEWTON_STEP`], stays in
/// the bracket and is not below [`MIN_ANGLE_TOL`] without being converged
/// (a near-infinite curvature at a ray almost tangent to j), and the last
/// trial was taken; otherwise the step goes halfway to the bracket's end
/// on the descent side. Only steps that lower `L` are taken, so the result
/// is never worse than the start. It stops when Newton predicts a decrease
/// below the round-off of `L`, or when the bracket closes (on a jump of
/// `L`, or an end of the interval).
///
/// The flag is true when the result is a minimum or a jump of `L`, false
/// when it stopped on an end of the interval, beyond which the minimum may
/// lie.
fn descend(pair: &Pair, mut x: RayEval, lo: f64, hi: f64) -> (RayEval, bool) {
    let (lo0, hi0) = (lo, hi);
    let (mut lo, mut hi) = (lo, hi);
    let scale = pair.scale();
    // After a rejected trial the Newton step would land on it again.
    let mut rejected = false;
    for _ in 0..MAX_DESCENT_STEPS {
        if x.dl > 0.0 {
            hi = hi.min(x.theta);
        } else if x.dl < 0.0 {
            lo = lo.max(x.theta);
        } else if x.d2l >= 0.0 {
            return (x, true); // stationary and not a maximum
        }
        // Descent side; at an exact maximum, either side (right).
        let dir = if x.dl > 0.0 { -1.0 } else { 1.0 };
        let room = if dir > 0.0 { hi - x.theta } else { x.theta - lo };
        if room <= MIN_ANGLE_TOL {
            break;
        }
        let newton = -x.dl / x.d2l;
        let newton_ok = !rejected && x.d2l > 0.0 && newton.abs() < room.min(MAX_NEWTON_STEP);
        if newton_ok && (x.dl * newton).abs() <= f64::EPSILON * (x.l.abs() + scale) {
            // Converged: the predicted decrease is below the round-off of
            // L. One more step puts the angle at round-off too.
            let y = pair.eval(x.theta + newton);
            return (if y.l <= x.l { y } else { x }, true);
        }
        let step = if newton_ok && newton.abs() > MIN_ANGLE_TOL {
            newton
        } else {
            dir * (0.5 * room).min(MAX_NEWTON_STEP)
        };
        let y = pair.eval(x.theta + step);
        rejected = y.l >= x.l; // L is never NaN
        if !rejected {
            x = y;
        } else if dir > 0.0 {
            hi = y.theta;
        } else {
            lo = y.theta;
        }
    }
    // The bracket closed: on an end of the interval if it closed there on
    // the descent side, else on a jump of L.
    let at_end = if x.dl > 0.0 {
        x.theta - lo0 <= END_MARGIN
    } else {
        x.dl < 0.0 && hi0 - x.theta <= END_MARGIN
    };
    (x, !at_end)
}

/// An intersection point of the boundaries: a sign change of `L`.
#[derive(Clone, Copy, Debug)]
struct Crossing {
    /// Polar angle of the root (rad).
    theta: f64,
    /// i's boundary enters j here going counter-clockwise.
    entering: bool,
    /// A point within round-off of the root on the inside: where `L` jumps
    /// (the ray points out of j there), its `L` is the limit from inside,
    /// `-2 b / a2`, which can be the lowest `L` of all.
    inner: RayEval,
}

/// The intersection points found around i, in counter-clockwise order from
/// the first scan point.
#[derive(Clone, Copy)]
struct Crossings {
    at: [Crossing; MAX_CROSSINGS],
    /// How many were found; it may exceed [`MAX_CROSSINGS`], and only that
    /// many are kept.
    count: usize,
}

impl Crossings {
    const EMPTY: Self = Self {
        at: [Crossing {
            theta: 0.0,
            entering: false,
            inner: RayEval::UNSET,
        }; MAX_CROSSINGS],
        count: 0,
    };

    fn push(&mut self, c: Crossing) {
        if self.count < MAX_CROSSINGS {
            self.at[self.count] = c;
        }
        self.count += 1;
    }

    /// The kept crossings.
    fn kept(&self) -> &[Crossing] {
        &self.at[..self.count.min(MAX_CROSSINGS)]
    }
}

/// The crossing between consecutive points `lo` and `hi`, if `L` changes
/// sign between them.
fn crossing_between(pair: &Pair, lo: &RayEval, hi: &RayEval) -> Option<Crossing> {
    if lo.inside() == hi.inside() {
        return None;
    }
    let [root, a, b] = bracket_root(pair, lo, hi, Target::Crossing);
    let mut inner = if lo.inside() { a } else { b };
    // Newton may have converged from outside, leaving the inside end of the
    // bracket far away: step from the root into j, doubling the offset.
    let towards = if lo.inside() { -1.0 } else { 1.0 };
    let mut offset = root_tol(root.theta);
    while (inner.theta - root.theta).abs() > 2.0 * offset && offset < hi.theta - lo.theta {
        let x = pair.eval(root.theta + towards * offset);
        if x.inside() {
            inner = x;
            break;
        }
        offset *= 2.0;
    }
    Some(Crossing {
        theta: root.theta,
        entering: !lo.inside(),
        inner,
    })
}

/// The scan of `L` across the reach window (or the whole circle), with the
/// hidden sign changes added (points in increasing `theta`), and the sign
/// changes between its points.
struct Scan {
    pts: [RayEval; MAX_POINTS],
    n: usize,
    /// True when the points cover the reach window only: its ends are
    /// outside j and beyond them `L` is `+inf`. False: the points cover the
    /// circle and wrap around.
    window: bool,
    /// The sign changes between consecutive points.
    crossings: Crossings,
}

impl Scan {
    /// The scan of `pair` over its reach window `window` (see
    /// [`reach_window`]).
    fn new(pair: &Pair, window: Option<(f64, f64)>) -> Self {
        let i = pair.i;
        // Polar angles: the window's, ends included, or the circle's.
        let mut angles = [0.0; MAX_SAMPLES];
        let (first, width, mut count) = match window {
            Some((lo, hi)) => {
                let step = (hi - lo) / (WINDOW_SAMPLES - 1) as f64;
                for (k, a) in angles.iter_mut().take(WINDOW_SAMPLES).enumerate() {
                    *a = lo + step * k as f64;
                }
                angles[WINDOW_SAMPLES - 1] = hi;
                (lo, hi - lo, WINDOW_SAMPLES)
            }
            None => {
                let c = pair.centre_angle();
                let step = TAU / FULL_SAMPLES as f64;
                for (k, a) in angles.iter_mut().take(FULL_SAMPLES).enumerate() {
                    *a = c + step * k as f64;
                }
                (c, TAU, FULL_SAMPLES)
            }
        };
        // Parametric angles, as polar angles in the same range.
        let polar_count = count;
        for k in 0..PARAM_SAMPLES {
            let (s, c) = (TAU * k as f64 / PARAM_SAMPLES as f64).sin_cos();
            let v = i.point_at_param(DVec2::new(c, s)) - i.center;
            let t = first + (v.y.atan2(v.x) - first).rem_euclid(TAU);
            if t > first && t < first + width {
                angles[count] = t;
                count += 1;
            }
        }
        if count > polar_count {
            angles[..count].sort_by(f64::total_cmp);
        }
        let mut pts = [RayEval::UNSET; MAX_POINTS];
        for (p, &t) in pts.iter_mut().zip(&angles[..count]) {
            *p = pair.eval(t);
        }

        // Hidden sign changes, each after its interval's first point; beyond
        // the window every point is outside j, so nothing hides there.
        let mut hidden = [(0, RayEval::UNSET); MAX_HIDDEN];
        let mut n_hidden = 0;
        let intervals = if window.is_some() { count - 1 } else { count };
        for k in 0..intervals {
            let hi = if k + 1 < count { pts[k + 1] } else { pts[0].shifted(1.0) };
            if n_hidden < MAX_HIDDEN
                && let Some(e) = hidden_sign_change(pair, &pts[k], &hi)
            {
                hidden[n_hidden] = (k, e);
                n_hidden += 1;
            }
        }
        // Merge them in, from the back.
        let n = count + n_hidden;
        let mut w = n;
        let mut h = n_hidden;
        for k in (0..count).rev() {
            while h > 0 && hidden[h - 1].0 == k {
                w -= 1;
                pts[w] = hidden[h - 1].1;
                h -= 1;
            }
            w -= 1;
            pts[w] = pts[k];
        }

        let mut scan = Self {
            pts,
            n,
            window: window.is_some(),
            crossings: Crossings::EMPTY,
        };
        // The wrap interval too: a window end can fall inside j by round-off.
        for k in 0..n {
            let (_, lo, hi) = scan.around_wrapped(k);
            if let Some(c) = crossing_between(pair, &lo, &hi) {
                scan.crossings.push(c);
            }
        }
        scan
    }

    /// Point `k` and its neighbours around the circle, angles unwrapped.
    fn around_wrapped(&self, k: usize) -> (RayEval, RayEval, RayEval) {
        let n = self.n;
        let prev = if k > 0 {
            self.pts[k - 1]
        } else {
            self.pts[n - 1].shifted(-1.0)
        };
        let next = if k + 1 < n {
            self.pts[k + 1]
        } else {
            self.pts[0].shifted(1.0)
        };
        (prev, self.pts[k], next)
    }

    /// Point `k` and its neighbours, angles unwrapped; `None` for a
    /// neighbour beyond the end of a window (where `L = +inf`).
    fn around(&self, k: usize) -> (Option<RayEval>, RayEval, Option<RayEval>) {
        let (prev, x, next) = self.around_wrapped(k);
        let first = self.window && k == 0;
        let last = self.window && k + 1 == self.n;
        ((!first).then_some(prev), x, (!last).then_some(next))
    }

    /// True when point `k` has a finite `L` no larger than its neighbours'.
    fn is_discrete_min(&self, k: usize) -> bool {
        let (prev, x, next) = self.around(k);
        let l_of = |p: Option<RayEval>| p.map_or(f64::INFINITY, |p| p.l);
        x.l.is_finite() && x.l <= l_of(prev) && x.l <= l_of(next)
    }

    /// The minimum of `L` (eqs. 10-11): the first Newton run's result
    /// `first` (see [`first_run`]), improved by Newton from every basin of
    /// the scan that does not hold the result yet, and by the inside ends
    /// of the crossings. `L = +inf` when no ray meets j.
    fn minimum(&self, pair: &Pair, first: (RayEval, bool)) -> RayEval {
        let (mut best, mut settled) = first;
        for k in 0..self.n {
            let (prev, x, next) = self.around(k);
            let (from, lo, hi) = if self.is_discrete_min(k) {
                // Newton between the neighbours of a discrete local minimum.
                (x, prev.map_or(x.theta, |p| p.theta), next.map_or(x.theta, |p| p.theta))
            } else if let Some(nx) = next
                && x.l.is_finite()
                && nx.l.is_finite()
                && x.dl < 0.0
                && nx.dl > 0.0
                && !self.is_discrete_min((k + 1) % self.n)
            {
                // A hidden dip: the slope turns up between two points
                // neither of which is a discrete minimum.
                (if x.l <= nx.l { x } else { nx }, x.theta, nx.theta)
            } else {
                continue;
            };
            // Skip a basin where the result already settled.
            if settled && (best.theta - lo).rem_euclid(TAU) <= hi - lo {
                continue;
            }
            let (y, y_settled) = descend(pair, from, lo, hi);
            if y.l < best.l {
                (best, settled) = (y, y_settled);
            }
        }
        for c in self.crossings.kept() {
            if c.inner.l < best.l {
                best = c.inner;
            }
        }
        best
    }

    /// All sign changes of `L` around the circle: the scan's, and two more
    /// when the minimum `min` is inside j between two scan points outside
    /// it (a narrow arc that only the minimisation saw).
    fn crossings_with(&self, pair: &Pair, min: &RayEval) -> Crossings {
        let mut out = self.crossings;
        if !min.inside() {
            return out;
        }
        let theta0 = self.pts[0].theta;
        let mut m = *min;
        m.theta = theta0 + (m.theta - theta0).rem_euclid(TAU);
        for k in 0..self.n {
            let (_, lo, hi) = self.around_wrapped(k);
            if lo.inside() || hi.inside() || !(m.theta > lo.theta && m.theta < hi.theta) {
                continue;
            }
            if let (Some(c1), Some(c2)) = (crossing_between(pair, &lo, &m), crossing_between(pair, &m, &hi)) {
                out.push(c1);
                out.push(c2);
                let kept = out.count.min(MAX_CROSSINGS);
                out.at[..kept].sort_by(|a, b| a.theta.total_cmp(&b.theta));
            }
            break;
        }
        out
    }
}

/// Between two scan points on the same side of j's boundary, a point on
/// the other side: a grazing overlap or a narrow arc of i inside j between
/// two outside points, or a narrow arc of i poking out of j between two
/// inside points.
///
/// Two safeguards find it. Where the slope of `c` turns between two points
/// (an extremum in between), the extremum is found and its side tested, as
/// in [`crate::contact::ellipse_ellipse_implicit`]. Where a Newton step on `c` from an end lands
/// inside the interval (`c` heads for zero and would reach it there), the
/// interval is probed at [`PROBE_OVERSHOOT`] times that step and the test
/// repeated on both parts: the probe lands past the hidden root, or past
/// the extremum of `c`, whose slope then turns.
fn hidden_sign_change(pair: &Pair, lo: &RayEval, hi: &RayEval) -> Option<RayEval> {
    let inside = lo.inside();
    if inside != hi.inside() {
        return None;
    }
    // `c` runs away from zero from a, then back before b: an extremum on
    // the far side of zero, if any, lies in between.
    let turns = |a: &RayEval, b: &RayEval| {
        if inside {
            a.dc >= 0.0 && b.dc < 0.0
        } else {
            a.dc < 0.0 && b.dc >= 0.0
        }
    };
    let extremum = |a: &RayEval, b: &RayEval| {
        let [e, _, _] = bracket_root(pair, a, b, Target::Extremum);
        (e.inside() != inside && e.theta > a.theta && e.theta < b.theta).then_some(e)
    };
    let (mut a, mut b) = (*lo, *hi);
    if turns(&a, &b) {
        return extremum(&a, &b);
    }
    for _ in 0..MAX_PROBES {
        let forward = -a.c / a.dc;
        let backward = -b.c / b.dc;
        let width = b.theta - a.theta;
        let (from_a, newton) = if forward > 0.0 && forward < width {
            (true, forward)
        } else if backward < 0.0 && -backward < width {
            (false, backward)
        } else {
            return None;
        };
        let origin = if from_a { a.theta } else { b.theta };
        let mut t = origin + PROBE_OVERSHOOT * newton;
        if !(t > a.theta && t < b.theta) {
            t = origin + newton;
        }
        let x = pair.eval(t);
        if x.inside() != inside {
            return Some(x);
        }
        if turns(&a, &x) {
            return extremum(&a, &x);
        }
        if turns(&x, &b) {
            return extremum(&x, &b);
        }
        // Go on from the probe: c still heads for zero there.
        if from_a {
            a = x;
        } else {
            b = x;
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ellipse_ellipse_implicit as implicit;
    use proptest::prelude::*;
    use std::f64::consts::FRAC_PI_2;

    /// A tiny xorshift64* generator: deterministic pairs without a
    /// dependency.
    struct Rng(u64);

    impl Rng {
        fn next(&mut self) -> f64 {
            self.0 ^= self.0 >> 12;
            self.0 ^= self.0 << 25;
            self.0 ^= self.0 >> 27;
            (self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11) as f64 / (1u64 << 53) as f64
        }

        fn range(&mut self, lo: f64, hi: f64) -> f64 {
            lo + (hi - lo) * self.next()
        }

        /// An ellipse with `b` in `[0.1, 1]`, aspect in `[1, max_aspect]`
        /// (exactly 1 or `max_aspect` now and then), any orientation.
        fn ellipse(&mut self, center: DVec2, max_aspect: f64) -> Ellipse {
            let b = self.range(0.1, 1.0);
            let aspect = match self.range(0.0, 10.0) as u32 {
                0 => 1.0,
                1 => max_aspect,
                _ => self.range(1.0, max_aspect),
            };
            Ellipse::new(center, aspect * b, b, self.range(-PI, PI))
        }

        /// A pair whose centres are a random fraction of the reach apart:
        /// disjoint, grazing, lens, deep, crossing and contained pairs.
        fn pair(&mut self, max_aspect: f64) -> (Ellipse, Ellipse) {
            let c = DVec2::new(self.range(-1.0, 1.0), self.range(-1.0, 1.0));
            let i = self.ellipse(c, max_aspect);
            let mut j = self.ellipse(DVec2::ZERO, max_aspect);
            let dir = self.range(-PI, PI);
            let dist = self.range(0.0, 1.1) * (i.bounding_radius() + j.bounding_radius());
            j.center = i.center + DVec2::new(dir.cos(), dir.sin()) * dist;
            (i, j)
        }

        /// A pair as a packing has them: touching along a random normal,
        /// then pushed together or apart by up to 5% of the smaller `b`.
        fn shallow_pair(&mut self, max_aspect: f64) -> (Ellipse, Ellipse) {
            let i = self.ellipse(DVec2::ZERO, max_aspect);
            let j = self.ellipse(DVec2::ZERO, max_aspect);
            let t = self.range(-PI, PI);
            let n = DVec2::new(t.cos(), t.sin());
            let depth = self.range(-0.05, 0.05) * i.b.min(j.b);
            let center = i.support_point(n) - j.support_point(-n) - n * depth;
            (i, Ellipse { center, ..j })
        }
    }

    /// Dense scan of `L` over the circle: `(theta, L)` at the lowest sample.
    fn dense_min(i: &Ellipse, j: &Ellipse, n: usize) -> (f64, f64) {
        let pair = Pair::new(i, j);
        (0..n)
            .map(|k| {
                let t = TAU * k as f64 / n as f64;
                (t, pair.eval(t).l)
            })
            .fold((0.0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a })
    }

    fn assert_finite(c: &Contact) {
        for v in [c.p1, c.p2, c.point, c.normal, c.tangent, c.lever_i, c.lever_j] {
            assert!(v.is_finite(), "{c:?}");
        }
        assert!(c.width.is_finite() && c.overlap.is_finite(), "{c:?}");
        assert!(
            c.curvature_radius_i.is_finite() && c.curvature_radius_j.is_finite(),
            "{c:?}"
        );
        assert!((c.normal.length() - 1.0).abs() < 1e-12, "{c:?}");
    }

    /// The ray method against the implicit one on the same pair: `None`
    /// when they agree (same kind, `P1`, `P2` within `1e-9` of the size,
    /// normals within `1e-6`) or the overlap is below `1e-6 b`, where a
    /// round-off decides; otherwise what differs.
    fn disagreement(i: &Ellipse, j: &Ellipse) -> Option<String> {
        let r = contact(i, j);
        let m = implicit::contact(i, j, None);
        let b_min = i.b.min(j.b);
        let shallow = |c: &Option<Contact>| c.is_some_and(|c| c.overlap < 1e-6 * b_min);
        if shallow(&r) || shallow(&m) {
            return None;
        }
        let tol = 1e-9 * i.bounding_radius().max(j.bounding_radius());
        let same = match (&r, &m) {
            (None, None) => true,
            (Some(r), Some(m)) => {
                assert_finite(r);
                r.kind == m.kind
                    && (r.p1 - m.p1).length() < tol
                    && (r.p2 - m.p2).length() < tol
                    && (r.normal - m.normal).length() < 1e-6
            }
            _ => false,
        };
        (!same).then(|| format!("{i:?} {j:?}\nray      {r:?}\nimplicit {m:?}"))
    }

    #[test]
    fn circles_match_the_closed_form() {
        // Circles r1 = 1 at the origin and r2 = 0.5 at (D, 0): from A = (cos t, sin t),
        // L = D cos t - r1 - sqrt(r2^2 - D^2 sin^2 t) while |D sin t| <= r2.
        let (r1, r2, dist) = (1.0, 0.5, 2.0);
        let i = Ellipse::circle(DVec2::ZERO, r1);
        let j = Ellipse::circle(DVec2::new(dist, 0.0), r2);
        for k in -20..=20 {
            let t = 0.0125 * k as f64;
            let s = t.sin();
            let exact = dist * t.cos() - r1 - (r2 * r2 - dist * dist * s * s).sqrt();
            assert!((ray_distance(&i, &j, t) - exact).abs() < 1e-14, "t = {t}");
        }
        assert!((ray_distance(&i, &j, 0.0) - 0.5).abs() < 1e-15);
        // The ray misses j, and j lies behind A (both roots negative).
        assert_eq!(ray_distance(&i, &j, 0.3), f64::INFINITY);
        assert_eq!(ray_distance(&i, &j, PI), f64::INFINITY);
        assert_eq!(ray_distance_slope(&i, &j, PI), (f64::INFINITY, 0.0));
        // A = (1, 0) at j's centre: roots +-0.5, L is the one behind A.
        let k = Ellipse::circle(DVec2::new(1.0, 0.0), 0.5);
        assert!((ray_distance(&i, &k, 0.0) + 0.5).abs() < 1e-15);
        let (t, l) = min_ray_distance(&i, &j, None);
        assert!(t.abs() < 1e-9 && (l - 0.5).abs() < 1e-15, "{t} {l}");
    }

    #[test]
    fn the_hit_point_is_on_j_and_the_sign_is_the_side_of_a() {
        let mut rng = Rng(7);
        let mut hits = 0;
        for _ in 0..300 {
            let (i, j) = rng.pair(10.0);
            let t = rng.range(-PI, PI);
            let l = ray_distance(&i, &j, t);
            let a = i.point_at_polar(t);
            let d = DVec2::new(t.cos(), t.sin());
            assert!((a - i.center).perp_dot(d).abs() < 1e-12, "A on the polar ray");
            if l.is_finite() {
                hits += 1;
                assert!(j.implicit(a + d * l).abs() < 1e-9, "{i:?} {j:?} {t}");
                assert_eq!(l < 0.0, j.contains(a), "sign of L is the side of A");
            } else {
                assert!(!j.contains(a));
            }
        }
        assert!(hits > 50, "{hits}");
    }

    #[test]
    fn slopes_match_finite_differences() {
        let mut rng = Rng(11);
        let h = 1e-6;
        let mut checked = 0;
        while checked < 500 {
            let (i, j) = rng.pair(10.0);
            let pair = Pair::new(&i, &j);
            let t = rng.range(-PI, PI);
            let [m, x, p] = [t - h, t, t + h].map(|t| pair.eval(t));
            // Smooth stretch only: finite, one side of j, away from a tangency.
            let near_tangent = |e: &RayEval| e.dl.abs() > 1e3;
            if !(m.l.is_finite() && p.l.is_finite() && x.l.is_finite())
                || m.inside() != p.inside()
                || [m, x, p].iter().any(near_tangent)
            {
                continue;
            }
            checked += 1;
            let fd = |f: fn(&RayEval) -> f64| (f(&p) - f(&m)) / (2.0 * h);
            let close = |a: f64, b: f64, tol: f64| (a - b).abs() < tol * (1.0 + b.abs());
            let (_, slope) = ray_distance_slope(&i, &j, t);
            assert!(close(slope, fd(|e| e.l), 1e-6), "{slope} vs {}", fd(|e| e.l));
            assert!(close(x.d2l, fd(|e| e.dl), 1e-5), "{} vs {}", x.d2l, fd(|e| e.dl));
            assert!(close(x.dc, fd(|e| e.c), 1e-6), "{} vs {}", x.dc, fd(|e| e.c));
            assert!(close(x.d2c, fd(|e| e.dc), 1e-5), "{} vs {}", x.d2c, fd(|e| e.dc));
        }
    }

    #[test]
    fn the_minimum_matches_a_dense_scan() {
        let mut rng = Rng(3);
        for n in 0..500 {
            let (i, j) = if n % 5 == 0 {
                rng.shallow_pair(10.0)
            } else {
                rng.pair(10.0)
            };
            let (t, l) = min_ray_distance(&i, &j, None);
            let (td, ld) = dense_min(&i, &j, 20_000);
            assert!(t.is_finite() && !l.is_nan(), "{n}");
            let size = i.bounding_radius().max(j.bounding_radius());
            assert!(
                l <= ld + 1e-10 * size,
                "pair {n}: {l} at {t} vs scan {ld} at {td}: {i:?} {j:?}"
            );
            // The result is an actual value of L.
            assert_eq!(ray_distance(&i, &j, t), l);
        }
    }

    #[test]
    fn a_warm_start_gives_the_same_minimum() {
        let mut rng = Rng(5);
        for _ in 0..200 {
            let (i, j) = rng.pair(10.0);
            let (t, l) = min_ray_distance(&i, &j, None);
            let (_, near) = min_ray_distance(&i, &j, Some(t + 0.01));
            let (_, anywhere) = min_ray_distance(&i, &j, Some(rng.range(-PI, PI)));
            let size = i.bounding_radius() + j.bounding_radius();
            if l.is_finite() {
                assert!(
                    (near - l).abs() < 1e-10 * size && (anywhere - l).abs() < 1e-10 * size,
                    "{l} {near} {anywhere}"
                );
            } else {
                assert!(near == l && anywhere == l);
            }
        }
    }

    #[test]
    fn an_overlap_is_never_missed() {
        // Where any of 20000 boundary points of i lies inside j, min L < 0.
        let mut rng = Rng(13);
        let mut overlaps = 0;
        for n in 0..400 {
            let (i, j) = if n % 2 == 0 {
                rng.shallow_pair(10.0)
            } else {
                rng.pair(10.0)
            };
            let inside = (0..20_000).any(|k| j.implicit(i.point_at_polar(TAU * k as f64 / 20_000.0)) < 0.0);
            let (_, l) = min_ray_distance(&i, &j, None);
            if inside {
                overlaps += 1;
                assert!(l < 0.0, "pair {n}: min L = {l}: {i:?} {j:?}");
                assert!(contact(&i, &j).is_some());
            }
        }
        assert!(overlaps > 150, "{overlaps}");
    }

    #[test]
    fn grazing_overlaps_far_below_the_scan_spacing() {
        // Depths down to 1e-12 b: the arc inside j is far narrower than the
        // scan; found through the extremum of c or the Newton minimum.
        for aspect in [1.0, 2.0, 5.0, 10.0] {
            for phi in [0.0, 0.4, 1.2] {
                let b = 0.1;
                let i = Ellipse::new(DVec2::ZERO, aspect * b, b, 0.0);
                let j0 = Ellipse::new(DVec2::ZERO, aspect * b, b, phi);
                // Touching at i's support point along n, both normals n there.
                let n = DVec2::new(0.3, 1.0).normalize();
                let touch = i.support_point(n) - j0.support_point(-n);
                for depth in [1e-12, 1e-9, 1e-6, 1e-3] {
                    let j = Ellipse {
                        center: touch - n * (depth * b),
                        ..j0
                    };
                    let c = contact(&i, &j).unwrap_or_else(|| panic!("aspect {aspect} phi {phi} depth {depth}"));
                    assert_eq!(c.kind, ContactKind::Lens);
                    assert!((c.normal - n).length() < 1e-3, "{c:?}");
                    assert!(min_ray_distance(&i, &j, None).1 < 0.0);
                    let far = Ellipse {
                        center: touch + n * (depth * b),
                        ..j0
                    };
                    assert!(contact(&i, &far).is_none());
                    assert!(min_ray_distance(&i, &far, None).1 > 0.0);
                }
            }
        }
    }

    #[test]
    fn agrees_with_the_implicit_method() {
        let mut rng = Rng(17);
        let mut kinds = [0usize; 5];
        for n in 0..900 {
            let (i, j) = if n % 3 == 0 {
                rng.shallow_pair(10.0)
            } else {
                rng.pair(10.0)
            };
            if let Some(d) = disagreement(&i, &j) {
                panic!("pair {n}: {d}");
            }
            let slot = contact(&i, &j).map_or(4, |c| c.kind as usize);
            kinds[slot] += 1;
        }
        // Lens, Crossing, Contained, Degenerate, none.
        assert!(
            kinds[0] > 200 && kinds[1] > 50 && kinds[2] > 10 && kinds[4] > 200,
            "{kinds:?}"
        );
    }

    fn e(c: [f64; 2], a: f64, b: f64, axis: [f64; 2]) -> Ellipse {
        Ellipse::with_axis(DVec2::from(c), a, b, DVec2::from(axis))
    }

    #[test]
    fn narrow_arcs_that_once_escaped_the_scan() {
        // Pairs from the stress runs, each an X crossing with one arc of i
        // inside j narrower than the scan spacing: two extrema of c in one
        // interval next to the reach window's end, and a convex c that
        // Newton approaches from outside.
        let cases = [
            (
                e(
                    [-0.08288153776752938, -0.590724343504988],
                    3.3978499205334547,
                    0.38838544917440554,
                    [0.7742753933776811, -0.632848809124136],
                ),
                e(
                    [1.2504060599305828, 0.9790547982724982],
                    3.931899489131257,
                    0.54689959365671,
                    [-0.28684507275440857, 0.9579769852332143],
                ),
            ),
            (
                e(
                    [0.6154458240812226, -0.645313938330182],
                    8.964043625352922,
                    0.9166612951894675,
                    [-0.40436448095815913, -0.9145979261617854],
                ),
                e(
                    [-1.2317034484963427, 8.17341894757249],
                    5.70110687523672,
                    0.7069777655935653,
                    [0.9854187819558856, -0.1701464785664953],
                ),
            ),
            (
                e(
                    [-0.6503273791970223, -0.8792139318255783],
                    8.232824213151984,
                    0.8232824213151984,
                    [0.9645532090011841, -0.2638884366650385],
                ),
                e(
                    [5.842133168454124, -10.33689476529709],
                    7.749027468994669,
                    0.8732065418050422,
                    [0.16190107436931134, 0.9868069933467553],
                ),
            ),
        ];
        for (i, j) in cases {
            assert_eq!(contact(&i, &j).map(|c| c.kind), Some(ContactKind::Crossing));
            assert_eq!(disagreement(&i, &j), None);
        }
    }

    #[test]
    fn minima_that_once_escaped_the_search() {
        // Pairs from the stress runs: a discrete minimum on the end of the
        // centre-line run's interval, the lowest L on a jump between two
        // scan points, a run starting on a tangent ray (near-infinite
        // curvature), a jump whose bracket closed from outside, and a
        // minimum just beyond the end of the centre-line run's interval.
        let cases = [
            (
                e(
                    [-0.8376983685201986, 0.9438992753671904],
                    2.0597630272988643,
                    0.3386209878215781,
                    [-0.9568065666969965, 0.29072528944951803],
                ),
                e(
                    [-3.1046224441537023, -1.0195821045941715],
                    7.693806037742824,
                    0.8109265543164074,
                    [0.7930623880489798, 0.6091404178529359],
                ),
            ),
            (
                e(
                    [0.1714787759423757, -0.5510240503427455],
                    1.253138572816687,
                    0.4380096788456397,
                    [0.3622069306388232, 0.9320977091470631],
                ),
                e(
                    [0.7500126932876559, -1.0817922701164888],
                    6.634542963053578,
                    0.6634542963053578,
                    [0.1684376786804047, 0.9857123050874209],
                ),
            ),
            (
                e(
                    [0.0, 0.0],
                    1.9877079191428764,
                    0.19877079191428765,
                    [0.3935743686082275, 0.9192927805517865],
                ),
                e(
                    [6.10783445179813, 2.951514958701994],
                    8.12286251936585,
                    0.9185866946059361,
                    [-0.8169878906353564, -0.5766548244445641],
                ),
            ),
            (
                e(
                    [0.4753851482575828, -0.24689672895098957],
                    3.7531764745937157,
                    0.8016827079020333,
                    [0.953596405472723, -0.3010878534074435],
                ),
                e(
                    [0.4514053501285435, -0.2282954865572365],
                    0.7941812410325454,
                    0.7865958650707593,
                    [0.1499529304050075, -0.988693136753235],
                ),
            ),
            (
                e(
                    [-0.0511374619575371, -0.3283017437157949],
                    0.3438010204401044,
                    0.3438010204401044,
                    [-0.36180835270588363, 0.9322524957929881],
                ),
                e(
                    [-0.2974959735274234, -0.1973481637269269],
                    0.7108396454116008,
                    0.7107127742612361,
                    [0.11950093959372929, 0.9928340875676136],
                ),
            ),
        ];
        for (n, (i, j)) in cases.iter().enumerate() {
            let (_, l) = min_ray_distance(i, j, None);
            let (_, ld) = dense_min(i, j, 200_000);
            assert!(l <= ld + 1e-12 * i.a.max(j.a), "case {n}: {l} vs scan {ld}");
        }
    }

    #[test]
    fn hard_cases_have_the_defined_answers() {
        let outer = Ellipse::new(DVec2::ZERO, 1.0, 0.5, 0.2);
        let inner = Ellipse::new(DVec2::new(0.1, 0.05), 0.2, 0.1, 1.0);
        for (i, j) in [(outer, inner), (inner, outer)] {
            let c = contact(&i, &j).expect("contained");
            assert_eq!(c.kind, ContactKind::Contained);
            assert_eq!(Some(c), implicit::contact(&i, &j, None));
        }
        // j inside i: no ray of i meets j.
        assert_eq!(min_ray_distance(&outer, &inner, None).1, f64::INFINITY);
        // Coincident centres, elongated and crossed.
        let long = Ellipse::new(DVec2::ZERO, 1.0, 0.1, 0.0);
        let across = Ellipse::new(DVec2::ZERO, 1.0, 0.1, FRAC_PI_2);
        let c = contact(&long, &across).expect("crossing");
        assert_eq!(c.kind, ContactKind::Crossing);
        assert_finite(&c);
        // X crossing off centre: the same symmetric answer as implicit.
        let j = Ellipse::new(DVec2::new(0.05, 0.3), 1.0, 0.1, FRAC_PI_2);
        let (r, m) = (contact(&long, &j).unwrap(), implicit::contact(&long, &j, None).unwrap());
        assert_eq!(r.kind, ContactKind::Crossing);
        assert!(
            (r.p1 - m.p1).length() < 1e-12 && (r.p2 - m.p2).length() < 1e-12,
            "{r:?} {m:?}"
        );
        // Identical ellipses: some defined, finite answer.
        for e in [long, inner, Ellipse::circle(DVec2::new(0.3, 0.1), 0.2)] {
            assert_finite(&contact(&e, &e).expect("coincident"));
        }
        // Exact touching is no contact.
        let unit = Ellipse::circle(DVec2::ZERO, 1.0);
        let next = Ellipse::circle(DVec2::new(2.0, 0.0), 1.0);
        assert!(contact(&unit, &next).is_none());
        assert_eq!(min_ray_distance(&unit, &next, None).1, 0.0);
        let flat = Ellipse::new(DVec2::ZERO, 0.5, 0.1, 0.0);
        assert!(contact(&flat, &Ellipse::new(DVec2::new(1.0, 0.0), 0.5, 0.1, 0.0)).is_none());
    }

    proptest! {
        #[test]
        fn never_nan_never_panics(
            ax in 0.01f64..1.0, asp_i in 1.0f64..10.0, phi_i in -4.0f64..4.0,
            bx in 0.01f64..1.0, asp_j in 1.0f64..10.0, phi_j in -4.0f64..4.0,
            cx in -2.0f64..2.0, cy in -2.0f64..2.0, zero in 0u8..4, t in -10.0f64..10.0,
        ) {
            let i = Ellipse::new(DVec2::ZERO, ax * asp_i, ax, phi_i);
            // Coincident centres now and then; j has a < b.
            let c = if zero == 0 { DVec2::ZERO } else { DVec2::new(cx, cy) };
            let j = Ellipse::new(c, bx, bx * asp_j, phi_j);
            let (l, s) = ray_distance_slope(&i, &j, t);
            prop_assert!(!l.is_nan() && !s.is_nan());
            let (tm, lm) = min_ray_distance(&i, &j, Some(t));
            prop_assert!(tm.is_finite() && !lm.is_nan());
            if let Some(c) = contact(&i, &j) {
                assert_finite(&c);
            }
        }
    }

    /// Numbers from the environment for the long runs below.
    fn env_or<T: std::str::FromStr>(name: &str, default: T) -> T {
        std::env::var(name).ok().and_then(|s| s.parse().ok()).unwrap_or(default)
    }

    /// Long run against the implicit method, with statistics of the jumps
    /// of `L` at the intersection points:
    /// `N=300000 SEED=1 SHALLOW=1 MAX_ASPECT=10 cargo test --release -p
    /// sabo-geom --lib contact::ellipse_ellipse_ray::tests::stress_agreement -- --ignored --nocapture`.
    #[test]
    #[ignore = "long run; statistics for the reference method"]
    fn stress_agreement() {
        let (n, seed, shallow, max_aspect) = (
            env_or("N", 100_000usize),
            env_or("SEED", 1u64),
            env_or("SHALLOW", 0u8) != 0,
            env_or("MAX_ASPECT", 10.0),
        );
        let mut rng = Rng(seed);
        let (mut bad, mut kinds) = (0, [0usize; 5]);
        let (mut crossings, mut jumps, mut lenses, mut lenses_with_jump) = (0, 0, 0, 0);
        for k in 0..n {
            let (i, j) = if shallow {
                rng.shallow_pair(max_aspect)
            } else {
                rng.pair(max_aspect)
            };
            if let Some(d) = disagreement(&i, &j) {
                bad += 1;
                println!("pair {k}: {d}");
            }
            let c = contact(&i, &j);
            kinds[c.map_or(4, |c| c.kind as usize)] += 1;
            if let Some(c) = c
                && c.kind == ContactKind::Lens
            {
                lenses += 1;
                // L jumps where the polar ray of i points out of j: b > 0.
                let points_out = |p: DVec2| {
                    let (q, e) = (j.to_local(p), j.vec_to_local(p - i.center));
                    q.x * e.x / (j.a * j.a) + q.y * e.y / (j.b * j.b) > 0.0
                };
                let jumped = usize::from(points_out(c.p1)) + usize::from(points_out(c.p2));
                crossings += 2;
                jumps += jumped;
                lenses_with_jump += usize::from(jumped > 0);
            }
        }
        println!("{n} pairs, disagreements {bad}; lens, crossing, contained, degenerate, none: {kinds:?}");
        println!(
            "lens intersection points where L jumps: {jumps} of {crossings} ({:.2}%), lenses with a jump {lenses_with_jump} of {lenses} ({:.2}%)",
            100.0 * jumps as f64 / crossings.max(1) as f64,
            100.0 * lenses_with_jump as f64 / lenses.max(1) as f64
        );
        assert_eq!(bad, 0);
    }

    /// Long run of the minimum against a dense scan, and of bare Newton on
    /// `dL/dtheta = 0` and of one safeguarded run from the centre line
    /// against the full search (same environment variables as
    /// [`stress_agreement`]).
    #[test]
    #[ignore = "long run; statistics for the reference method"]
    fn stress_minimum() {
        let (n, seed, shallow, max_aspect) = (
            env_or("N", 5_000usize),
            env_or("SEED", 1u64),
            env_or("SHALLOW", 0u8) != 0,
            env_or("MAX_ASPECT", 10.0),
        );
        let mut rng = Rng(seed);
        let (mut bad, mut finite, mut centre_inf) = (0, 0, 0);
        let (mut bare_ok, mut bare_diverged, mut bare_elsewhere) = (0, 0, 0);
        let (mut safe_ok, mut safe_short, mut safe_missed) = (0, 0, 0);
        for k in 0..n {
            let (i, j) = if shallow {
                rng.shallow_pair(max_aspect)
            } else {
                rng.pair(max_aspect)
            };
            let (t, l) = min_ray_distance(&i, &j, None);
            let (_, dense) = dense_min(&i, &j, 20_000);
            let size = i.bounding_radius().max(j.bounding_radius());
            if l > dense + 1e-10 * size {
                bad += 1;
                println!("pair {k}: {l} at {t} vs dense {dense}: {i:?} {j:?}");
            }
            if !l.is_finite() {
                continue;
            }
            finite += 1;
            let pair = Pair::new(&i, &j);
            let c = pair.eval(pair.centre_angle());
            if !c.l.is_finite() {
                centre_inf += 1;
                continue;
            }
            // Bare Newton: 50 steps, no safeguard.
            let mut x = c;
            let mut diverged = false;
            for _ in 0..50 {
                let step = -x.dl / x.d2l;
                if !step.is_finite() {
                    diverged = true;
                    break;
                }
                x = pair.eval(x.theta + step);
                if !x.l.is_finite() {
                    diverged = true;
                    break;
                }
            }
            if diverged || x.dl.abs() > 1e-6 {
                bare_diverged += 1;
            } else if (x.l - l).abs() < 1e-9 * size {
                bare_ok += 1;
            } else {
                bare_elsewhere += 1;
            }
            // One safeguarded run from the centre line, without the scan.
            let (lo, hi) = reach_window(&pair).unwrap_or((c.theta - PI, c.theta + PI));
            let (y, _) = descend(&pair, c, lo.min(c.theta), hi.max(c.theta));
            if (y.l - l).abs() < 1e-9 * size {
                safe_ok += 1;
            } else {
                safe_short += 1;
                safe_missed += usize::from(y.l >= 0.0 && l < 0.0);
            }
        }
        println!(
            "{n} pairs, min above the dense scan {bad}, finite min {finite}, L = inf on the centre line {centre_inf}"
        );
        println!(
            "bare Newton from the centre line: global min {bare_ok}, diverged or unconverged {bare_diverged}, another stationary point {bare_elsewhere}"
        );
        println!(
            "safeguarded Newton from the centre line alone: global min {safe_ok}, short of it {safe_short} (contact missed {safe_missed})"
        );
        assert_eq!(bad, 0);
    }

    /// Rough timing against the implicit method (release build; the real
    /// benchmarks are in `benches/`).
    #[test]
    #[ignore = "timing"]
    fn timing() {
        let (shallow, max_aspect) = (env_or("SHALLOW", 0u8) != 0, env_or("MAX_ASPECT", 10.0));
        let mut rng = Rng(4242);
        let pairs: Vec<_> = (0..100_000)
            .map(|_| {
                if shallow {
                    rng.shallow_pair(max_aspect)
                } else {
                    rng.pair(max_aspect)
                }
            })
            .collect();
        let per_call = |f: &dyn Fn(&Ellipse, &Ellipse) -> bool| {
            let t0 = std::time::Instant::now();
            let hits = pairs.iter().filter(|(i, j)| f(i, j)).count();
            (t0.elapsed().as_secs_f64() / pairs.len() as f64 * 1e9, hits)
        };
        for _ in 0..3 {
            let (ray, n_ray) = per_call(&|i, j| std::hint::black_box(contact(i, j)).is_some());
            let (imp, n_imp) = per_call(&|i, j| std::hint::black_box(implicit::contact(i, j, None)).is_some());
            let (min, _) = per_call(&|i, j| std::hint::black_box(min_ray_distance(i, j, None)).1 < 0.0);
            println!(
                "ray::contact {ray:.0} ns, implicit::contact {imp:.0} ns ({:.1}x), min_ray_distance {min:.0} ns; contacts {n_ray} {n_imp}",
                ray / imp
            );
        }
    }
}
