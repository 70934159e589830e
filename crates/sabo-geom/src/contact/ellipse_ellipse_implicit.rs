//! The default ellipse-ellipse method: j's implicit function along i's
//! parametric boundary.
//!
//! With i's boundary `p(t) = c_i + a_i cos t u_i + b_i sin t v_i` and j's
//! implicit function `F_j(x) = x'^2/a_j^2 + y'^2/b_j^2 - 1` (eq. 1-b, `x'`,
//! `y'` in j's frame), `g(t) = F_j(p(t))` is a trigonometric polynomial of
//! degree 2 (`TrigPoly2`). Its sign changes are exactly the intersection
//! points `P1`, `P2` that the paper finds as the roots of `L(theta) = 0`
//! (section 2(3)), and `g < 0` on the arc of i inside j. Unlike `L`, `g` is
//! smooth everywhere, so its roots can be bracketed and polished safely.
//!
//! Cold start: `g`, `g'` and `g''` at eight angles 45 degrees apart. A sign
//! change of `g` between neighbours brackets a root. Where `g` keeps its sign
//! but `g'` turns (an extremum in between), the extremum is found (root of
//! `g'`) and, if `g` changes sign there, both roots either side are
//! bracketed: this is what finds grazing contacts whose arc is far narrower
//! than the sampling. These two tests find every root of an arc on which `g'`
//! has at most one zero; an arc where that cannot be certified (from the
//! signs of `g'` or `g''` at its ends and bounds on the higher derivatives,
//! see `scan_arc`) is halved until it can. Without the halving, two
//! extrema of `g` within one 45-degree arc that straddle zero hide two roots:
//! that happens for elongated ellipses, e.g. a grazing contact of two aspect
//! 10 ellipses (a false "no contact") or one's tip poking through the other
//! (a crossing reported as a lens).
//!
//! Each root is polished on its bracket by Halley's method on `g` written as
//! a quartic in the half-angle tangent of the angle from an end of the arc
//! (`TrigPoly2::half_tangent_quartic`, `crate::trig::RootSearch`): no
//! square root per step, cubic convergence from starts that cost nothing
//! (a Halley step from the nearer end, or the quadratic model about the
//! point that splits an extremum's arc), and the searches of all the roots
//! interleaved, so that their latencies overlap. The extremum search stops
//! at the first iterate where `g` has crossed zero: that splits the arc
//! into the same two brackets.
//!
//! Warm start: the previous step's two roots are polished together by
//! Halley's method on the half-angle quartic about each (usually one free
//! step and one evaluation), and accepted if `g` has no other root and is
//! negative on the arc between them, which dividing `g` by the two known
//! roots decides exactly (see `only_roots`); otherwise the cold path runs.

use super::{self as contact, Contact, ContactKind, WarmStart};
use crate::trig::{Quartic, RootSearch, TrigPoly2, half_tangent, halley_step, turn_by_half_tangent};
use crate::{DVec2, Ellipse, perp};
use std::f64::consts::FRAC_PI_4;

const H: f64 = std::f64::consts::FRAC_1_SQRT_2;
/// The eight sample angles, `k * 45` degrees, as unit vectors.
const SAMPLES: [DVec2; 8] = [
    DVec2::new(1.0, 0.0),
    DVec2::new(H, H),
    DVec2::new(0.0, 1.0),
    DVec2::new(-H, H),
    DVec2::new(-1.0, 0.0),
    DVec2::new(-H, -H),
    DVec2::new(0.0, -1.0),
    DVec2::new(H, -H),
];

/// `tan(pi / 8)`, the half-angle tangent of a 45-degree sample arc.
const TAN_PI_8: f64 = 0.414_213_562_373_095_05;

/// Most Halley steps the warm path spends on one root before giving up.
const WARM_MAX_STEPS: usize = 8;

/// `g(t) = F_j(p_i(t))` as a [`TrigPoly2`] (see the module docs).
pub(crate) fn implicit_along(i: &Ellipse, j: &Ellipse) -> TrigPoly2 {
    let d = j.vec_to_local(i.center - j.center);
    let axis = j.vec_to_local(i.axis);
    let u = axis * i.a;
    // i's minor axis in j's frame: the rotation keeps the right angle.
    let v = perp(axis) * i.b;
    let w = DVec2::new(1.0 / (j.a * j.a), 1.0 / (j.b * j.b));
    let wdot = |x: DVec2, y: DVec2| x.x * y.x * w.x + x.y * y.y * w.y;
    let (uu, vv) = (wdot(u, u), wdot(v, v));
    TrigPoly2 {
        k: [
            wdot(d, d) - 1.0 + 0.5 * (uu + vv),
            2.0 * wdot(d, u),
            2.0 * wdot(d, v),
            0.5 * (uu - vv),
            wdot(u, v),
        ],
    }
}

/// A root of `g` with the direction in which it is crossed going
/// counter-clockwise: `entering` when i's boundary passes into j.
#[derive(Clone, Copy, Debug)]
struct Root {
    u: DVec2,
    entering: bool,
}

/// `g` with every coefficient below this vanishes to round-off: i's
/// boundary lies on j's, the boundaries coincide
/// ([`ContactKind::Degenerate`]). `g` is dimensionless and its coefficients
/// are differences of terms near 1 there (`k0 = |d|^2 - 1 + (uu + vv)/2`
/// in the notation of [`implicit_along`]), rounded to a few eps; an ellipse
/// that differs from the other by more than that is no longer coincident.
/// Without this test such a pair would be sampled as noise: any kind, and
/// every arc halved to the limit.
const COINCIDENT: f64 = 64.0 * f64::EPSILON;

/// Up to this many roots are kept (and polished only when there are two or
/// four); more than four means the boundaries coincide to round-off.
const MAX_ROOTS: usize = 4;

/// Contact of ellipses i and j by the implicit method (see the module
/// docs), warm-started from `warm` when given. Callers normally use
/// [`crate::ellipse_ellipse()`], which rejects far pairs first.
pub fn contact(i: &Ellipse, j: &Ellipse, warm: Option<WarmStart>) -> Option<Contact> {
    let g = implicit_along(i, j);
    if g.k.iter().all(|k| k.abs() <= COINCIDENT) {
        return Some(contact::contained(i, j, true, ContactKind::Degenerate));
    }
    if let Some(w) = warm
        && let Some(c) = warm_contact(i, j, &g, w)
    {
        return Some(c);
    }
    cold_contact(i, j, &g)
}

/// Halvings of a 45-degree sample arc [`scan_arc`] may make: an arc of 45 /
/// 2^12 degrees (2e-4 rad) on which neither `g'` nor `g''` can be certified
/// free of zeros is a contact of order three or more (`g`, `g'`, `g''` all
/// near zero at once), whose roots are not defined to better than that.
const MAX_HALVINGS: u32 = 12;

/// `g`, `g'`, `g''` at the angle `u`.
#[derive(Clone, Copy, Debug)]
struct Sample {
    u: DVec2,
    f: f64,
    df: f64,
    ddf: f64,
}

impl Sample {
    fn new(g: &TrigPoly2, u: DVec2) -> Self {
        let (f, df, ddf) = g.value_slope_curvature(u);
        Self { u, f, df, ddf }
    }
}

/// [`Sample`]s at the eight [`SAMPLES`], using the symmetries of the
/// angles: with `B = k1 cos t + k2 sin t` and `C = k3 cos 2t + k4 sin 2t`,
/// `g = k0 + B + C`, `g' = B' + C'` and `g'' = -B - 4 C`; a turn by 180
/// degrees reverses `B` and `B'` and keeps `C` and `C'`.
#[inline]
fn eight_samples(g: &TrigPoly2) -> [Sample; 8] {
    let [k0, k1, k2, k3, k4] = g.k;
    let (p, m) = (H * (k1 + k2), H * (k2 - k1));
    // (B, B', C, C') at 0, 45, 90 and 135 degrees.
    let parts = [
        (k1, k2, k3, 2.0 * k4),
        (p, m, k4, -2.0 * k3),
        (k2, -k1, -k3, -2.0 * k4),
        (m, -p, -k4, 2.0 * k3),
    ];
    let mut out = [Sample {
        u: DVec2::X,
        f: 0.0,
        df: 0.0,
        ddf: 0.0,
    }; 8];
    for (n, (b, db, c, dc)) in parts.into_iter().enumerate() {
        out[n] = Sample {
            u: SAMPLES[n],
            f: k0 + b + c,
            df: db + dc,
            ddf: -b - 4.0 * c,
        };
        out[n + 4] = Sample {
            u: SAMPLES[n + 4],
            f: k0 - b + c,
            df: -db + dc,
            ddf: b - 4.0 * c,
        };
    }
    out
}

/// A bracketed root of `g` found by [`scan_arc`], to be polished: the
/// search runs on the quartic `p`, `g` in the half-angle tangent of the
/// turn from `origin`.
#[derive(Clone, Copy, Debug)]
struct Pending {
    origin: DVec2,
    p: Quartic,
    search: RootSearch,
    entering: bool,
}

/// The roots found so far, counter-clockwise; `n` counts past
/// [`MAX_ROOTS`] too.
struct Roots {
    list: [Pending; MAX_ROOTS],
    n: usize,
}

impl Roots {
    fn new() -> Self {
        let none = Pending {
            origin: DVec2::X,
            p: Quartic { c: [0.0; 5] },
            search: RootSearch::new(0.0, 0.0, false, 0.0),
            entering: false,
        };
        Self {
            list: [none; MAX_ROOTS],
            n: 0,
        }
    }

    fn push(&mut self, r: Pending) {
        if self.n < MAX_ROOTS {
            self.list[self.n] = r;
        }
        self.n += 1;
    }

    /// Polishes the first `M` roots, their searches interleaved so that
    /// their latencies overlap (each search runs exactly as on its own).
    fn solve<const M: usize>(&self) -> [Root; M] {
        // A local copy, which the compiler can keep in registers.
        let mut list: [Pending; M] = std::array::from_fn(|k| self.list[k]);
        loop {
            let mut done = true;
            for r in list.iter_mut() {
                if !r.search.done {
                    done &= r.search.step(&r.p);
                }
            }
            if done {
                break;
            }
        }
        list.map(|r| Root {
            u: turn_by_half_tangent(r.origin, r.search.s),
            entering: r.entering,
        })
    }
}

fn cold_contact(i: &Ellipse, j: &Ellipse, g: &TrigPoly2) -> Option<Contact> {
    let (r1, r2) = g.amplitudes();
    // Bounds of |g''|, |g'''| and |g''''| (see `TrigPoly2::amplitudes`).
    let bounds = [r1 + 4.0 * r2, r1 + 8.0 * r2, r1 + 16.0 * r2];
    let samples = eight_samples(g);
    let mut found = Roots::new();
    // The first test of `scan_arc` (no root on the arc), here to skip the
    // call for most arcs.
    let no_root = bounds[0] * 0.125 * FRAC_PI_4 * FRAC_PI_4;
    // As a mask first, without branches.
    let mut scan = 0u32;
    for k in 0..8 {
        let (lo, hi) = (&samples[k], &samples[(k + 1) % 8]);
        let skip = lo.f * hi.f > 0.0 && lo.f.abs().min(hi.f.abs()) > no_root;
        scan |= u32::from(!skip) << k;
    }
    while scan != 0 {
        let k = scan.trailing_zeros() as usize;
        scan &= scan - 1;
        scan_arc(g, bounds, samples[k], samples[(k + 1) % 8], FRAC_PI_4, 0, &mut found);
    }
    match found.n {
        0 => {
            if samples[0].f < 0.0 {
                Some(contact::contained(i, j, true, ContactKind::Contained))
            } else if i.contains(j.center) {
                Some(contact::contained(i, j, false, ContactKind::Contained))
            } else {
                None
            }
        }
        2 => {
            let roots: [Root; 2] = found.solve();
            let (r1, r2) = if roots[0].entering {
                (roots[0], roots[1])
            } else {
                (roots[1], roots[0])
            };
            if r1.entering == r2.entering {
                return Some(contact::contained(i, j, true, ContactKind::Degenerate));
            }
            Some(contact::lens_from_params(i, j, r1.u, r2.u))
        }
        4 => {
            let roots: [Root; 4] = found.solve();
            let q = roots.map(|r| i.point_at_param(r.u));
            Some(contact::crossing(i, j, q))
        }
        _ => Some(contact::contained(i, j, true, ContactKind::Degenerate)),
    }
}

/// Finds the roots of `g` on the arc from `lo` to `hi` (`width` rad,
/// counter-clockwise) and pushes them in counter-clockwise order.
///
/// A function `f` with `|f''| <= M` stays within `M width^2 / 8` of its
/// chord, so it has no zero on the arc when its values at both ends have one
/// sign and exceed that. Applied to `g` (with `M` the bound of `g''` in
/// `bounds`), that shows the arc has no root. Otherwise the sign tests at
/// the ends find every root when `g'` has at most one zero on the arc (`g`
/// is then monotone, or has one extremum and at most two roots), which
/// holds where `g'` or `g''` keeps one sign (the same test with the bounds
/// of `g'''` and `g''''`). An arc where none of this holds is halved, at
/// most [`MAX_HALVINGS`] times.
fn scan_arc(g: &TrigPoly2, bounds: [f64; 3], lo: Sample, hi: Sample, width: f64, depth: u32, roots: &mut Roots) {
    let slack = 0.125 * width * width;
    let keeps_sign = |a: f64, b: f64, m: f64| a * b > 0.0 && a.abs().min(b.abs()) > m * slack;
    if keeps_sign(lo.f, hi.f, bounds[0]) {
        return;
    }
    if depth < MAX_HALVINGS && !keeps_sign(lo.df, hi.df, bounds[1]) && !keeps_sign(lo.ddf, hi.ddf, bounds[2]) {
        let mid = Sample::new(g, (lo.u + hi.u).normalize());
        scan_arc(g, bounds, lo, mid, 0.5 * width, depth + 1, roots);
        scan_arc(g, bounds, mid, hi, 0.5 * width, depth + 1, roots);
        return;
    }
    let (in_lo, in_hi) = (lo.f < 0.0, hi.f < 0.0);
    // Same side at both ends: an extremum in between may cross zero.
    let turns_up = lo.df < 0.0 && hi.df >= 0.0; // a minimum inside
    let turns_down = lo.df >= 0.0 && hi.df < 0.0; // a maximum inside
    let extremum = (!in_lo && turns_up) || (in_lo && turns_down);
    if in_lo == in_hi && !extremum {
        return;
    }
    // The arc in the half-angle tangent s of the turn from lo, [0, sh]: g
    // has the sign of the quartic P(s) = (1 + s^2)^2 g there.
    let (sh, scale_hi) = if depth == 0 {
        // A sample arc: tan(pi / 8) and (1 + tan^2(pi / 8))^2.
        (TAN_PI_8, (1.0 + TAN_PI_8 * TAN_PI_8) * (1.0 + TAN_PI_8 * TAN_PI_8))
    } else {
        let sh = half_tangent(lo.u, hi.u);
        (sh, (1.0 + sh * sh) * (1.0 + sh * sh))
    };
    let gr = g.rotated(lo.u);
    let p = gr.half_tangent_quartic();
    if in_lo != in_hi {
        // Expanded about the end that Newton's estimate puts nearer the
        // root (from hi, s runs over [-sh, 0]), the search starts with a
        // step of Halley's method from that end, which needs no evaluation.
        let (origin, p, a, b, fa, fb) = if (lo.f * hi.df).abs() <= (hi.f * lo.df).abs() {
            (lo.u, p, 0.0, sh, lo.f, hi.f * scale_hi)
        } else {
            (
                hi.u,
                g.rotated(hi.u).half_tangent_quartic(),
                -sh,
                0.0,
                lo.f * scale_hi,
                hi.f,
            )
        };
        let first = p.halley_from_zero();
        let start = if first > a && first < b {
            first
        } else {
            regula_falsi(a, b, fa, fb)
        };
        roots.push(Pending {
            origin,
            p,
            search: RootSearch::new(a, b, in_lo, start),
            entering: !in_lo,
        });
        return;
    }
    // The extremum (root of g', that is of Q = (1 + s^2)^2 g'), or the
    // first iterate on the way to it where g has crossed zero: either
    // splits the arc into two brackets, one root each (g has at most one
    // extremum here).
    let q = gr.derivative().half_tangent_quartic();
    let start = regula_falsi(0.0, sh, lo.df, hi.df * scale_hi);
    let se = q.root_until(0.0, sh, lo.df < 0.0, start, |s| (p.value(s) < 0.0) != in_lo);
    let (fe, dfe, ddfe, _) = p.eval4(se);
    if (fe < 0.0) != in_lo {
        // Both searches start from the quadratic model of P about se.
        let (s1, s2) = quadratic_roots(fe, dfe, 0.5 * ddfe);
        roots.push(Pending {
            origin: lo.u,
            p,
            search: RootSearch::new(0.0, se, in_lo, se + s1),
            entering: !in_lo,
        });
        roots.push(Pending {
            origin: lo.u,
            p,
            search: RootSearch::new(se, sh, !in_lo, se + s2),
            entering: in_lo,
        });
    }
}

/// Where the chord from `(a, fa)` to `(b, fb)` crosses zero.
#[inline]
fn regula_falsi(a: f64, b: f64, fa: f64, fb: f64) -> f64 {
    a + (b - a) * (fa / (fa - fb))
}

/// The two roots `x1 <= x2` of `c0 + c1 x + c2 x^2` (NaN when there are
/// none, which the searches then replace by bisection).
#[inline]
fn quadratic_roots(c0: f64, c1: f64, c2: f64) -> (f64, f64) {
    let disc = (c1 * c1 - 4.0 * c0 * c2).sqrt();
    let q = -0.5 * (c1 + disc.copysign(c1));
    let (x1, x2) = (q / c2, c0 / q);
    (x1.min(x2), x1.max(x2))
}

/// Halley's method on `g` from `u1` and from `u2`, each in the half-angle
/// tangent `s` of the turn from its start (on the quartic `P(s) = (1 +
/// s^2)^2 g` about it, see [`TrigPoly2::half_tangent_quartic`], so that no
/// step needs a square root), the two iterations interleaved so that their
/// latencies overlap. The first step needs no evaluation: at `s = 0` the
/// derivatives of `P` are its coefficients. `None` when a step is not
/// finite or turns by more than about 28 degrees (`|step| > 0.25`), or when
/// a root does not converge within [`WARM_MAX_STEPS`].
fn polish_roots(g: &TrigPoly2, u1: DVec2, u2: DVec2) -> Option<(DVec2, DVec2)> {
    let p = [
        g.rotated(u1).half_tangent_quartic(),
        g.rotated(u2).half_tangent_quartic(),
    ];
    let mut s = [0.0f64; 2];
    let mut done = [false; 2];
    for step in 0..WARM_MAX_STEPS {
        for k in 0..2 {
            if done[k] {
                continue;
            }
            let (f, df, ddf, dddf) = if step == 0 {
                let c = p[k].c;
                (c[0], c[1], 2.0 * c[2], 6.0 * c[3])
            } else {
                p[k].eval4(s[k])
            };
            let (ds, converged) = halley_step(f, df, ddf, dddf);
            if ds.is_nan() || ds.abs() > 0.25 {
                return None;
            }
            s[k] += ds;
            done[k] = converged;
        }
        if done[0] && done[1] {
            return Some((turn_by_half_tangent(u1, s[0]), turn_by_half_tangent(u2, s[1])));
        }
    }
    None
}

/// Relative margin by which [`only_roots`] must find the quotient `h`
/// positive: closer to zero, a second pair of roots is about to appear (a
/// second grazing region) and the cold path decides.
const WARM_MARGIN: f64 = 1e-9;

/// True when the roots `u1` (where `g` falls through zero going
/// counter-clockwise) and `u2` (where it rises) are the only roots of `g`,
/// so that `g < 0` exactly on the counter-clockwise arc from `u1` to `u2`,
/// whose bisector is along `sm` (of any positive length `l`).
///
/// `m(t) = cos d - cos(t - mu)`, with `mu` the bisector's angle and `d` the
/// arc's half width, vanishes exactly at `u1` and `u2` and is negative on
/// the arc. `g = m h` with `h = h0 + h1 cos t + h2 sin t` of degree 1:
/// matching the terms of degree 2 gives `h1 + i h2 = -2 (k3 + i k4)
/// e^(-i mu)`, those of degree 1 `h0 = -Re[((k1 - cos d h1) + i (k2 - cos d
/// h2)) e^(-i mu)]`. `g` has no other real root and the right sign iff
/// `h > 0` everywhere, i.e. `h0 > |h1 + i h2| = 2 |(k3, k4)|`. The test is
/// made on `l^3 h0` and `l^3 |h1 + i h2|`, which need no normalisation of
/// `sm`.
fn only_roots(g: &TrigPoly2, u1: DVec2, sm: DVec2) -> bool {
    let [_, k1, k2, k3, k4] = g.k;
    let l2 = sm.length_squared();
    // l cos d, l h1 and l h2.
    let cos_d = u1.dot(sm);
    let h1 = -2.0 * (k3 * sm.x + k4 * sm.y);
    let h2 = -2.0 * (k4 * sm.x - k3 * sm.y);
    let h0 = cos_d * (h1 * sm.x + h2 * sm.y) - l2 * (k1 * sm.x + k2 * sm.y);
    let amplitude = l2 * (h1 * h1 + h2 * h2).sqrt();
    h0 - amplitude > WARM_MARGIN * (h0 + amplitude)
}

fn warm_contact(i: &Ellipse, j: &Ellipse, g: &TrigPoly2, w: WarmStart) -> Option<Contact> {
    let (u1, u2) = polish_roots(g, w.p1, w.p2)?;
    let (_, d1) = g.value_slope(u1);
    let (_, d2) = g.value_slope(u2);
    // Falling through u1 and rising through u2 (also: two distinct roots).
    if !(d1 < 0.0 && d2 > 0.0) {
        return None;
    }
    if !only_roots(g, u1, contact::arc_bisector_scaled(u1, u2)) {
        return None;
    }
    Some(contact::lens_from_params(i, j, u1, u2))
}
