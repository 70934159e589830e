//! The default ellipse-ellipse method: j's implicit function along i's
//! parametric boundary.
//!
//! With i's boundary `p(t) = c_i + a_i cos t u_i + b_i sin t v_i` and j's
//! implicit function `F_j(x) = x'^2/a_j^2 + y'^2/b_j^2 - 1` (eq. 1-b, `x'`,
//! `y'` in j's frame), `g(t) = F_j(p(t))` is a trigonometric polynomial of
//! degree 2 ([`TrigPoly2`]). Its sign changes are exactly the intersection
//! points `P1`, `P2` that the paper finds as the roots of `L(theta) = 0`
//! (section 2(3)), and `g < 0` on the arc of i inside j. Unlike `L`, `g` is
//! smooth everywhere, so its roots can be bracketed and polished safely.
//!
//! Cold start: `g` and `g'` at eight angles 45 degrees apart. A sign change
//! of `g` between neighbours brackets a root. Where `g` keeps its sign but
//! `g'` turns (an extremum in between), the extremum is found (root of `g'`)
//! and, if `g` changes sign there, both roots either side are bracketed:
//! this is what finds grazing contacts whose arc is far narrower than the
//! sampling. `g` has at most four roots and four extrema, so every root is
//! found unless two extrema of `g` fall within 45 degrees of each other and
//! straddle zero, which the property tests look for.
//!
//! Warm start: the previous step's two roots are polished by Newton and
//! accepted if they still bracket an arc inside j and the eight samples show
//! no other crossing; otherwise the cold path runs.

use crate::contact::{self, Contact, ContactKind, WarmStart};
use crate::trig::{Order, TrigPoly2};
use crate::{DVec2, Ellipse, perp};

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

/// Most Newton steps the warm path spends on one root before giving up.
const WARM_MAX_STEPS: usize = 8;
/// A Newton step (rad) below which a warm root counts as converged: the
/// next step would be of its square, below round-off.
const WARM_CONVERGED_STEP: f64 = 1e-9;

/// `g(t) = F_j(p_i(t))` as a [`TrigPoly2`] (see the module docs).
pub fn implicit_along(i: &Ellipse, j: &Ellipse) -> TrigPoly2 {
    let d = j.vec_to_local(i.center - j.center);
    let u = j.vec_to_local(i.axis) * i.a;
    let v = j.vec_to_local(i.minor_axis()) * i.b;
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

/// Up to this many roots are collected; more than four means the
/// boundaries coincide to round-off.
const MAX_ROOTS: usize = 8;

/// Contact of ellipses i and j by the implicit method (see the module
/// docs), warm-started from `warm` when given. Callers normally use
/// [`crate::ellipse_ellipse`], which rejects far pairs first.
pub fn contact(i: &Ellipse, j: &Ellipse, warm: Option<WarmStart>) -> Option<Contact> {
    let g = implicit_along(i, j);
    if let Some(w) = warm
        && let Some(c) = warm_contact(i, j, &g, w)
    {
        return Some(c);
    }
    cold_contact(i, j, &g)
}

fn cold_contact(i: &Ellipse, j: &Ellipse, g: &TrigPoly2) -> Option<Contact> {
    let mut f = [0.0; 8];
    let mut df = [0.0; 8];
    for k in 0..8 {
        (f[k], df[k]) = g.value_slope(SAMPLES[k]);
    }
    let mut roots = [Root {
        u: DVec2::X,
        entering: false,
    }; MAX_ROOTS];
    let mut n = 0usize;
    let mut push = |r: Root| {
        if n < MAX_ROOTS {
            roots[n] = r;
        }
        n += 1;
    };
    for k in 0..8 {
        let k1 = (k + 1) % 8;
        let (lo, hi) = (SAMPLES[k], SAMPLES[k1]);
        let (in_lo, in_hi) = (f[k] < 0.0, f[k1] < 0.0);
        if in_lo != in_hi {
            let u = g.root_on_arc(lo, hi, f[k], f[k1], Order::Value);
            push(Root { u, entering: !in_lo });
            continue;
        }
        // Same side at both ends: an extremum in between may cross zero.
        let turns_up = df[k] < 0.0 && df[k1] >= 0.0; // a minimum inside
        let turns_down = df[k] >= 0.0 && df[k1] < 0.0; // a maximum inside
        if (!in_lo && turns_up) || (in_lo && turns_down) {
            let ue = g.root_on_arc(lo, hi, df[k], df[k1], Order::Slope);
            let fe = g.value(ue);
            if (fe < 0.0) != in_lo {
                let u1 = g.root_on_arc(lo, ue, f[k], fe, Order::Value);
                let u2 = g.root_on_arc(ue, hi, fe, f[k1], Order::Value);
                push(Root {
                    u: u1,
                    entering: !in_lo,
                });
                push(Root { u: u2, entering: in_lo });
            }
        }
    }
    match n {
        0 => {
            if f[0] < 0.0 {
                Some(contact::contained(i, j, true, ContactKind::Contained))
            } else if i.contains(j.center) {
                Some(contact::contained(i, j, false, ContactKind::Contained))
            } else {
                None
            }
        }
        2 => {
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
            let q = [0, 1, 2, 3].map(|k| i.point_at_param(roots[k].u));
            Some(contact::crossing(i, j, q))
        }
        _ => Some(contact::contained(i, j, true, ContactKind::Degenerate)),
    }
}

/// Newton on `g` from `u`, stepping along the circle of angles without
/// trigonometric calls (`u <- normalize(u + delta perp(u))`, a turn by
/// `atan(delta)`, which keeps quadratic convergence). `None` when it does
/// not converge within [`WARM_MAX_STEPS`].
fn polish_root(g: &TrigPoly2, mut u: DVec2) -> Option<DVec2> {
    for _ in 0..WARM_MAX_STEPS {
        let (f, df) = g.value_slope(u);
        let delta = -f / df;
        if !delta.is_finite() || delta.abs() > 0.5 {
            return None;
        }
        u = (u + perp(u) * delta).normalize();
        if delta.abs() < WARM_CONVERGED_STEP {
            return Some(u);
        }
    }
    None
}

fn warm_contact(i: &Ellipse, j: &Ellipse, g: &TrigPoly2, w: WarmStart) -> Option<Contact> {
    let u1 = polish_root(g, w.p1)?;
    let u2 = polish_root(g, w.p2)?;
    let (_, d1) = g.value_slope(u1);
    let (_, d2) = g.value_slope(u2);
    if !(d1 < 0.0 && d2 > 0.0) {
        return None;
    }
    // The arc from u1 counter-clockwise to u2 must lie inside j at its
    // middle, and the samples must show at most this one arc.
    let sum = u1 + u2;
    let um = if crate::cross(u1, u2) >= 0.0 { sum } else { -sum };
    if um.length_squared() < 1e-24 || g.value(um.normalize()) >= 0.0 {
        return None;
    }
    let mut changes = 0;
    let mut prev = g.value(SAMPLES[7]) < 0.0;
    for s in SAMPLES {
        let inside = g.value(s) < 0.0;
        changes += usize::from(inside != prev);
        prev = inside;
    }
    if changes > 2 {
        return None;
    }
    Some(contact::lens_from_params(i, j, u1, u2))
}
