//! Shared support for the integration tests of sabo-geom: an independent
//! brute-force reference for ellipse-ellipse contact, pair construction with
//! a controlled separation, the paper's eq. 9 written out again, tolerance
//! rules and the property-test runner.
//!
//! Nothing here reuses the crate's arithmetic. An ellipse is a [`Shape`]
//! (centre, semi-axes, orientation *angle*), its boundary is evaluated with
//! plain `sin`/`cos` of the parametric angle straight from docs/physics.md
//! section 1, and j's implicit function is evaluated pointwise along i's
//! boundary (the crate instead expands it into a trigonometric polynomial
//! and samples it at eight angles held as unit vectors). Only the input type
//! [`sabo_geom::Ellipse`] is shared, through [`Shape::ellipse`].

use proptest::prelude::*;
use proptest::test_runner::{Config, TestRng, TestRunner};
use sabo_geom::{Contact, ContactKind, DVec2, Ellipse};
use std::f64::consts::{PI, TAU};

/// Number of samples of the dense boundary scan. At 4096 a sample step is
/// 1.5e-3 rad of parametric angle; narrower features (grazing lenses) are
/// caught by the extremum search of [`scan`], which looks at the slope too.
pub const SCAN: usize = 4096;

/// An ellipse for the reference: centre, semi-axes along and across its
/// orientation angle `phi` (rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// Centre.
    pub c: DVec2,
    /// Semi-axis along the orientation.
    pub a: f64,
    /// Semi-axis across the orientation.
    pub b: f64,
    /// Orientation angle of the `a` axis.
    pub phi: f64,
}

impl Shape {
    pub fn new(c: DVec2, a: f64, b: f64, phi: f64) -> Self {
        Self { c, a, b, phi }
    }

    /// The crate's ellipse for the same shape.
    pub fn ellipse(&self) -> Ellipse {
        Ellipse::new(self.c, self.a, self.b, self.phi)
    }

    /// Largest semi-axis.
    pub fn size(&self) -> f64 {
        self.a.max(self.b)
    }

    /// Smallest semi-axis.
    pub fn thin(&self) -> f64 {
        self.a.min(self.b)
    }

    /// Local (unrotated) vector to global: rotation by `+phi`.
    pub fn global_of(&self, v: DVec2) -> DVec2 {
        let (s, c) = self.phi.sin_cos();
        DVec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }

    /// Global vector to local: rotation by `-phi`.
    pub fn local_of(&self, v: DVec2) -> DVec2 {
        let (s, c) = self.phi.sin_cos();
        DVec2::new(c * v.x + s * v.y, -s * v.x + c * v.y)
    }

    /// Boundary point at parametric angle `t`, relative to the centre.
    pub fn offset(&self, t: f64) -> DVec2 {
        self.global_of(DVec2::new(self.a * t.cos(), self.b * t.sin()))
    }

    /// Boundary point at parametric angle `t`.
    pub fn point(&self, t: f64) -> DVec2 {
        self.c + self.offset(t)
    }

    /// `x^2/a^2 + y^2/b^2 - 1` of a local vector.
    #[expect(
        dead_code,
        reason = "no test calls it at present; kept as the reference's statement of the boundary's equation"
    )]
    pub fn implicit_local(&self, q: DVec2) -> f64 {
        (q.x / self.a).powi(2) + (q.y / self.b).powi(2) - 1.0
    }

    /// The local direction of the outward normal `n` (global unit vector)
    /// turned into the parametric angle of the boundary point with that
    /// normal: `(cos l, sin l)` is proportional to `(a n'x, b n'y)`.
    pub fn param_of_normal(&self, n: DVec2) -> f64 {
        let l = self.local_of(n);
        (self.b * l.y).atan2(self.a * l.x)
    }

    /// Support function `max (p - c) . n = sqrt(a^2 n'x^2 + b^2 n'y^2)`.
    pub fn support_distance(&self, n: DVec2) -> f64 {
        let l = self.local_of(n);
        ((self.a * l.x).powi(2) + (self.b * l.y).powi(2)).sqrt()
    }

    /// Support point offset: the boundary point (relative to the centre)
    /// with outward normal `n`, from the parametric angle of that normal.
    pub fn support_offset(&self, n: DVec2) -> DVec2 {
        self.offset(self.param_of_normal(n))
    }

    /// Radius of curvature at the boundary point with outward normal `n`:
    /// `rho = (a^2 sin^2 l + b^2 cos^2 l)^(3/2) / (a b)` (docs/physics.md
    /// section 1) at that point's parametric angle `l`.
    pub fn curvature_radius_normal(&self, n: DVec2) -> f64 {
        let l = self.param_of_normal(n);
        ((self.a * l.sin()).powi(2) + (self.b * l.cos()).powi(2)).powf(1.5) / (self.a * self.b)
    }

    /// Distance from the centre to the boundary along the unit direction `d`.
    pub fn radius_along(&self, d: DVec2) -> f64 {
        let l = self.local_of(d);
        1.0 / ((l.x / self.a).powi(2) + (l.y / self.b).powi(2)).sqrt()
    }

    /// The shape after the rigid motion `x -> R(rot) x + shift`.
    pub fn moved(&self, rot: f64, shift: DVec2) -> Self {
        Self {
            c: rotate(self.c, rot) + shift,
            phi: self.phi + rot,
            ..*self
        }
    }
}

/// `v` rotated by `angle`.
pub fn rotate(v: DVec2, angle: f64) -> DVec2 {
    let (s, c) = angle.sin_cos();
    DVec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
}

/// Unit vector at `angle`.
pub fn unit(angle: f64) -> DVec2 {
    DVec2::new(angle.cos(), angle.sin())
}

/// `a.x b.y - a.y b.x`.
pub fn cross2(a: DVec2, b: DVec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// j's implicit function along i's boundary, `g(t) = F_j(p_i(t))`, and its
/// derivatives, each evaluated pointwise from the boundary point (no
/// expansion into coefficients).
#[derive(Clone, Copy, Debug)]
pub struct Along {
    pub i: Shape,
    pub j: Shape,
    /// `c_i - c_j` in j's frame.
    d: DVec2,
    /// `(cos, sin)` of `phi_i - phi_j`: i's frame to j's.
    rot: (f64, f64),
    /// `(1/a_j^2, 1/b_j^2)`.
    w: DVec2,
}

impl Along {
    pub fn new(i: &Shape, j: &Shape) -> Self {
        let (s, c) = (i.phi - j.phi).sin_cos();
        Self {
            i: *i,
            j: *j,
            d: j.local_of(i.c - j.c),
            rot: (c, s),
            w: DVec2::new(1.0 / (j.a * j.a), 1.0 / (j.b * j.b)),
        }
    }

    /// A vector of i's frame in j's frame.
    fn i_to_j(&self, v: DVec2) -> DVec2 {
        let (c, s) = self.rot;
        DVec2::new(c * v.x - s * v.y, s * v.x + c * v.y)
    }

    /// `g(t)`.
    pub fn g(&self, t: f64) -> f64 {
        let (s, c) = t.sin_cos();
        let q = self.d + self.i_to_j(DVec2::new(self.i.a * c, self.i.b * s));
        q.x * q.x * self.w.x + q.y * q.y * self.w.y - 1.0
    }

    /// `(g, g', g'')` at `t`: `g' = grad F . p'`, `g'' = p'^T H p' + grad F
    /// . p''` with `H = diag(2/a_j^2, 2/b_j^2)` and `p'' = -(p - c_i)`, all
    /// in j's frame.
    pub fn derivatives(&self, t: f64) -> (f64, f64, f64) {
        let (s, c) = t.sin_cos();
        let off = self.i_to_j(DVec2::new(self.i.a * c, self.i.b * s));
        let dp = self.i_to_j(DVec2::new(-self.i.a * s, self.i.b * c));
        let q = self.d + off;
        let grad = 2.0 * q * self.w;
        (
            q.x * q.x * self.w.x + q.y * q.y * self.w.y - 1.0,
            grad.dot(dp),
            2.0 * (dp * dp).dot(self.w) - grad.dot(off),
        )
    }

    /// `g'(t)`.
    pub fn slope(&self, t: f64) -> f64 {
        self.derivatives(t).1
    }

    /// A bound on the round-off error of `g` near a root, for the crate's
    /// evaluation as well as this one: both sum terms as large as `S =
    /// ((|c_i - c_j| + size_i) / thin_j)^2` (the crate's coefficients of
    /// the expanded polynomial are of that size, even where `g` is 0), each
    /// with a few roundings, so `|error| <= 16 eps (S + 1)`.
    pub fn eps_g(&self) -> f64 {
        let s = ((self.d.length() + self.i.size()) / self.j.thin()).powi(2);
        16.0 * f64::EPSILON * (s + 1.0)
    }
}

/// A boundary intersection found on i's boundary.
#[derive(Clone, Copy, Debug)]
pub struct Root {
    /// Parametric angle on i, in `[0, 2 pi)`.
    pub t: f64,
    /// True where i's boundary, going counter-clockwise, passes into j.
    pub entering: bool,
    /// The point.
    pub p: DVec2,
    /// `g'(t)`: the conditioning of the root.
    #[expect(
        dead_code,
        reason = "no test reads it; it is in a root's `Debug` output, next to the `error` it gives"
    )]
    pub slope: f64,
    /// Bound on the position error of this root (of the reference's and,
    /// equally, of any method that finds it as a root of `g` to round-off):
    /// see [`root_error`].
    pub error: f64,
}

/// Position error bound of a root of `g`, found to round-off: the root
/// moves by `eps_g / |g'|` in `t` (linearising `g` at the root), and the
/// point by `|p'| <= size_i` times that. Near tangency `|g'| ~ sqrt(2 g''
/// |g_min|)` (with `g ~ g_min + g'' (t - t_min)^2 / 2`), so the error grows
/// like `overlap^(-1/2)`: this is the ill-conditioning of a grazing contact.
/// The factor 2 covers the terms dropped by linearising (the second-order
/// term is below `eps_g` while `eps_g / |g'|` is smaller than `|g'| / g''`,
/// i.e. `eps_g` below `|g_min|`, far from true in the cases tested).
pub fn root_error(along: &Along, slope: f64) -> f64 {
    2.0 * along.i.size() * along.eps_g() / slope.abs()
}

/// Bisection of `f` on `[lo, hi]` where `f(lo) < 0` is `neg_lo` and `f(hi)`
/// is on the other side, to round-off in `t` (until the midpoint equals an
/// end).
fn bisect(f: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64, neg_lo: bool) -> f64 {
    loop {
        let m = 0.5 * (lo + hi);
        if m <= lo || m >= hi {
            return m;
        }
        if (f(m) < 0.0) == neg_lo {
            lo = m;
        } else {
            hi = m;
        }
    }
}

/// All intersections of i's boundary with j's, counter-clockwise on i from
/// `t = 0`: the sign changes of `g` on a scan of [`SCAN`] samples, each
/// refined by bisection, plus the pairs of roots hidden between two
/// samples, found by locating an extremum of `g` (a sign change of `g'`,
/// bisected) and testing its sign.
pub fn scan(i: &Shape, j: &Shape) -> Vec<Root> {
    let along = Along::new(i, j);
    let step = TAU / SCAN as f64;
    let eval = |t: f64| {
        let (g, d, _) = along.derivatives(t);
        (g, d)
    };
    let first = eval(0.0);
    let mut prev = first;
    let mut roots = Vec::new();
    let mut push = |t: f64, entering: bool| {
        let (_, slope, _) = along.derivatives(t);
        roots.push(Root {
            t,
            entering,
            p: i.point(t),
            slope,
            error: root_error(&along, slope),
        });
    };
    for k in 0..SCAN {
        let lo = k as f64 * step;
        let (hi, next) = if k + 1 == SCAN {
            (TAU, first)
        } else {
            let hi = (k + 1) as f64 * step;
            (hi, eval(hi))
        };
        let ((g_lo, d_lo), (g_hi, d_hi)) = (prev, next);
        prev = next;
        let (in_lo, in_hi) = (g_lo < 0.0, g_hi < 0.0);
        if in_lo != in_hi {
            push(bisect(|t| along.g(t), lo, hi, in_lo), !in_lo);
            continue;
        }
        let min_inside = !in_lo && d_lo < 0.0 && d_hi >= 0.0;
        let max_inside = in_lo && d_lo >= 0.0 && d_hi < 0.0;
        if min_inside || max_inside {
            let te = bisect(|t| along.slope(t), lo, hi, d_lo < 0.0);
            if (along.g(te) < 0.0) != in_lo {
                push(bisect(|t| along.g(t), lo, te, in_lo), !in_lo);
                push(bisect(|t| along.g(t), te, hi, !in_lo), in_lo);
            }
        }
    }
    roots
}

/// The reference situation of a pair.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Situation {
    /// No overlap (touching at a point counts as none).
    Apart,
    /// Two intersection points.
    Lens,
    /// Four intersection points.
    Crossing,
    /// i wholly inside j.
    IInsideJ,
    /// j wholly inside i.
    JInsideI,
}

impl Situation {
    /// The [`ContactKind`] the crate must report, `None` for no contact.
    pub fn kind(self) -> Option<ContactKind> {
        match self {
            Self::Apart => None,
            Self::Lens => Some(ContactKind::Lens),
            Self::Crossing => Some(ContactKind::Crossing),
            Self::IInsideJ | Self::JInsideI => Some(ContactKind::Contained),
        }
    }
}

/// The brute-force reference for a pair: intersections found on both
/// boundaries independently (i's boundary against j's implicit function and
/// the other way round), which must agree.
#[derive(Clone, Debug)]
pub struct Reference {
    pub i: Shape,
    pub j: Shape,
    /// Intersections on i's boundary, counter-clockwise on i.
    pub on_i: Vec<Root>,
    /// The same intersections found on j's boundary, counter-clockwise on j.
    pub on_j: Vec<Root>,
    pub situation: Situation,
}

impl Reference {
    /// Scans both boundaries. Panics when the two scans disagree (a
    /// different number of points, or points further apart than their error
    /// bounds): that would be a configuration too ill-conditioned for the
    /// reference, which the tests then must not use.
    pub fn new(i: &Shape, j: &Shape) -> Self {
        let on_i = scan(i, j);
        let on_j = scan(j, i);
        assert_eq!(
            on_i.len(),
            on_j.len(),
            "reference scans disagree on {i:?} {j:?}: {} and {} intersection points",
            on_i.len(),
            on_j.len()
        );
        for r in &on_i {
            let near = on_j
                .iter()
                .map(|s| ((s.p - r.p).length(), s.error))
                .min_by(|x, y| x.0.total_cmp(&y.0))
                .unwrap();
            assert!(
                near.0 <= r.error + near.1 + 1e-14 * (i.size() + j.size() + i.c.length()),
                "reference scans disagree on {i:?} {j:?}: {r:?} nearest {near:?}"
            );
        }
        let situation = match on_i.len() {
            0 => {
                if Along::new(i, j).g(0.0) < 0.0 {
                    Situation::IInsideJ
                } else if Along::new(j, i).g(0.0) < 0.0 {
                    Situation::JInsideI
                } else {
                    Situation::Apart
                }
            }
            2 => Situation::Lens,
            4 => Situation::Crossing,
            n => panic!("{n} intersection points of two ellipses: {i:?} {j:?}"),
        };
        Self {
            i: *i,
            j: *j,
            on_i,
            on_j,
            situation,
        }
    }

    /// For a lens, `(P1, P2)`: the end of i's arc inside j where i's
    /// boundary enters j, and the end where it leaves, as roots.
    pub fn lens_roots(&self) -> (Root, Root) {
        assert_eq!(self.situation, Situation::Lens);
        let (a, b) = (self.on_i[0], self.on_i[1]);
        assert_ne!(a.entering, b.entering, "{self:?}");
        if a.entering { (a, b) } else { (b, a) }
    }

    /// The largest error bound of the intersection points, over both scans.
    pub fn point_error(&self) -> f64 {
        self.on_i.iter().chain(&self.on_j).map(|r| r.error).fold(0.0, f64::max)
    }

    /// The angular error bound (rad) of a chord's direction built from
    /// roots within their error bounds: the chord of an ellipse between
    /// parametric angles `t1`, `t2` is parallel to the tangent at `(t1 +
    /// t2) / 2`, which turns by `ab / |p'|^2 <= size / thin` per unit of
    /// `t`, and a root with position error `e` is off by `e / |p'| <= e /
    /// thin` in `t`. So a chord direction from either body's roots is off by
    /// at most `e size / thin^2`, whatever the chord's length.
    pub fn direction_error(&self) -> f64 {
        let e = |s: &Shape, roots: &[Root]| {
            roots.iter().map(|r| r.error).fold(0.0, f64::max) * s.size() / (s.thin() * s.thin())
        };
        e(&self.i, &self.on_i).max(e(&self.j, &self.on_j))
    }
}

/// A scale for round-off of absolute positions in a pair: coordinates and
/// sizes, so `256 eps * scale` bounds the error of a few dozen operations on
/// them.
pub fn scale(i: &Shape, j: &Shape) -> f64 {
    i.c.length() + j.c.length() + i.size() + j.size()
}

/// Round-off bound for positions in a pair (see [`scale`]).
pub fn roundoff(i: &Shape, j: &Shape) -> f64 {
    256.0 * f64::EPSILON * scale(i, j)
}

/// Places j so that it touches i with common normal `n` (unit, pointing
/// from i to j), then moves it by `depth` towards i along `n`:
/// `c_j = c_i + s_i(n) + s_j(n) - depth n`, with `s` the support offsets
/// (i's boundary point with outward normal `n` is `c_i + s_i(n)`, j's with
/// outward normal `-n` is `c_j - s_j(n)`; at `depth = 0` they coincide).
///
/// The separation is then exact: for `depth < 0` the line with normal `n`
/// separates the bodies by `|depth|`. For `0 < depth < 2 r_min` they
/// overlap, `r_min` being the least radius of curvature of the Minkowski
/// sum `E_i + E_j` (by Blaschke's rolling theorem a disc of that radius
/// lies inside it at every boundary point), `r_min >= thin_i^2/size_i +
/// thin_j^2/size_j`.
pub fn place_touching(i: &Shape, j: &Shape, n: DVec2, depth: f64) -> Shape {
    Shape {
        c: i.c + i.support_offset(n) + j.support_offset(n) - depth * n,
        ..*j
    }
}

/// The least `2 r_min` of [`place_touching`]: depths below it overlap.
pub fn overlap_guaranteed_below(i: &Shape, j: &Shape) -> f64 {
    2.0 * (i.thin().powi(2) / i.size() + j.thin().powi(2) / j.size())
}

/// The paper's ray distance `L(theta)` (eq. 9, docs/physics.md section 2),
/// written out again: from i's boundary point `A` at polar angle `theta`
/// along `(cos theta, sin theta)`, the smaller root `s` of `(q + s d)` on
/// j's boundary in j's frame; `+inf` when the ray misses j (no real root) or
/// both roots are negative (j behind `A`). Also returns the discriminant
/// relative to `B^2` and the larger root, by which the tests skip rays too
/// near a tangent or an end.
pub fn ray_reference(i: &Shape, j: &Shape, theta: f64) -> (f64, f64, f64) {
    let beta = theta - i.phi;
    let alpha = (i.a * beta.sin()).atan2(i.b * beta.cos());
    let q = j.local_of(i.c - j.c) + j.local_of(i.offset(alpha));
    let d = j.local_of(unit(theta));
    let w = DVec2::new(1.0 / (j.a * j.a), 1.0 / (j.b * j.b));
    let qa = (d * d).dot(w);
    let qb = 2.0 * (q * d).dot(w);
    let qc = (q * q).dot(w) - 1.0;
    let disc = qb * qb - 4.0 * qa * qc;
    let rel = disc / (qb * qb).max(f64::MIN_POSITIVE);
    if disc < 0.0 {
        return (f64::INFINITY, rel, f64::NAN);
    }
    // The stable form of the two roots.
    let h = -0.5 * (qb + qb.signum() * disc.sqrt());
    let (mut s1, mut s2) = (h / qa, if h != 0.0 { qc / h } else { 0.0 });
    if s1 > s2 {
        std::mem::swap(&mut s1, &mut s2);
    }
    if s2 < 0.0 {
        return (f64::INFINITY, rel, s2);
    }
    (s1, rel, s2)
}

/// `L(theta)` alone (see [`ray_reference`]).
pub fn ray_l(i: &Shape, j: &Shape, theta: f64) -> f64 {
    ray_reference(i, j, theta).0
}

/// The minimum of `L` over `theta` by brute force: a scan of [`SCAN`]
/// polar angles, then golden-section refinement on the two sample steps
/// either side of every sample that is a discrete local minimum (with `+inf`
/// neighbours counting as higher, so minima on a jump of `L` are refined
/// too): there `L` is unimodal unless a feature narrower than a step hides.
/// Returns `(theta, L)`, the least of the refined minima.
pub fn min_ray_reference(i: &Shape, j: &Shape) -> (f64, f64) {
    let step = TAU / SCAN as f64;
    let l: Vec<f64> = (0..SCAN).map(|k| ray_l(i, j, k as f64 * step)).collect();
    let mut best = (0.0, f64::INFINITY);
    for k in 0..SCAN {
        let (prev, next) = (l[(k + SCAN - 1) % SCAN], l[(k + 1) % SCAN]);
        if !(l[k].is_finite() && l[k] <= prev && l[k] <= next) {
            continue;
        }
        let t = k as f64 * step;
        let (lo, hi) = (t - step, t + step);
        let r = 0.5 * (5f64.sqrt() - 1.0);
        let (mut lo, mut hi) = (lo, hi);
        let (mut x1, mut x2) = (hi - r * (hi - lo), lo + r * (hi - lo));
        let (mut f1, mut f2) = (ray_l(i, j, x1), ray_l(i, j, x2));
        for _ in 0..100 {
            if f1 <= f2 {
                (hi, x2, f2) = (x2, x1, f1);
                x1 = hi - r * (hi - lo);
                f1 = ray_l(i, j, x1);
            } else {
                (lo, x1, f1) = (x1, x2, f2);
                x2 = lo + r * (hi - lo);
                f2 = ray_l(i, j, x2);
            }
        }
        for candidate in [(t, l[k]), (x1, f1), (x2, f2)] {
            if candidate.1 < best.1 {
                best = candidate;
            }
        }
    }
    best
}

/// Checks the conventions every [`Contact`] shares, whatever its kind, and
/// that its numbers are finite: the tangent is the unit chord direction
/// `P1 -> P2`, `B = |P2 - P1|`, the point is the midpoint, the normal is
/// the tangent turned by -90 degrees and equals `(sin omega, -cos omega)`,
/// lever arms are `point - centre`, the radii of curvature are i's and j's
/// at the boundary points with outward normal `n` and `-n`, and the overlap
/// is `h_i(n) + h_j(-n) - n . (c_j - c_i)`, not negative. `tol` bounds the
/// round-off of positions (lens contacts are built from parametric angles,
/// not from `P1`, `P2`, so they agree with them to round-off only).
pub fn check_conventions(c: &Contact, i: &Shape, j: &Shape, tol: f64) -> Result<(), String> {
    let fail = |what: &str| Err(format!("{what}: {c:?}"));
    for v in [c.p1, c.p2, c.point, c.normal, c.tangent, c.lever_i, c.lever_j] {
        if !v.is_finite() {
            return fail("non-finite vector");
        }
    }
    if !(c.width.is_finite() && c.overlap.is_finite()) {
        return fail("non-finite width or overlap");
    }
    // Unit vectors: a normalisation leaves a few ulps.
    if (c.normal.length() - 1.0).abs() > 1e-14 || (c.tangent.length() - 1.0).abs() > 1e-14 {
        return fail("normal or tangent not unit");
    }
    if (c.normal - DVec2::new(c.tangent.y, -c.tangent.x)).length() > 1e-15 {
        return fail("normal is not the tangent turned by -90 degrees");
    }
    let w = c.omega();
    if (c.normal - DVec2::new(w.sin(), -w.cos())).length() > 1e-14 {
        return fail("normal is not (sin omega, -cos omega)");
    }
    let chord = c.p2 - c.p1;
    if cross2(c.tangent, chord).abs() > tol || c.tangent.dot(chord) < -tol {
        return fail("tangent not along P1 -> P2");
    }
    if (c.width - chord.length()).abs() > tol {
        return fail("width is not |P2 - P1|");
    }
    if (c.point - 0.5 * (c.p1 + c.p2)).length() > tol {
        return fail("point is not the midpoint of P1 P2");
    }
    if (c.lever_i - (c.point - i.c)).length() > tol || (c.lever_j - (c.point - j.c)).length() > tol {
        return fail("lever arms are not point - centre");
    }
    let (ri, rj) = (
        i.curvature_radius_normal(c.normal),
        j.curvature_radius_normal(-c.normal),
    );
    // Relative: two formulas for the same power of a sum of squares.
    if !(c.curvature_radius_i > 0.0 && c.curvature_radius_j > 0.0)
        || (c.curvature_radius_i - ri).abs() > 1e-12 * ri
        || (c.curvature_radius_j - rj).abs() > 1e-12 * rj
    {
        return fail(&format!("radii of curvature, expected {ri} {rj}"));
    }
    let overlap = i.support_distance(c.normal) + j.support_distance(-c.normal) - c.normal.dot(j.c - i.c);
    if c.overlap < 0.0 || (c.overlap - overlap).abs() > tol {
        return fail(&format!("overlap, expected {overlap} >= 0"));
    }
    Ok(())
}

/// Number of cases for a property: `default`, or `PROPTEST_CASES` when set
/// (to run longer searches by hand).
pub fn cases(default: u32) -> u32 {
    std::env::var("PROPTEST_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(default)
}

/// A property-test runner with `cases` cases. Deterministic (a fixed seed,
/// no regression files) so that CI is reproducible; set `SABO_RANDOM_SEED=1`
/// to explore with a fresh random seed.
pub fn runner(cases: u32) -> TestRunner {
    let config = Config {
        cases,
        // A few properties skip configurations they cannot judge.
        max_global_rejects: cases.max(1024),
        failure_persistence: None,
        ..Config::default()
    };
    if std::env::var_os("SABO_RANDOM_SEED").is_some() {
        TestRunner::new(config)
    } else {
        let rng = TestRng::deterministic_rng(config.rng_algorithm);
        TestRunner::new_with_rng(config, rng)
    }
}

/// What [`check_against_reference`] measured on one contact.
#[derive(Clone, Copy, Debug, Default)]
pub struct Measured {
    /// Largest distance of `P1`, `P2` from the reference points.
    pub point_error: f64,
    /// `point_error` over the bound it was checked against.
    pub bound_ratio: f64,
}

/// Checks a contact against the reference situation: no contact exactly
/// when the reference finds none, the same [`ContactKind`], the common
/// conventions ([`check_conventions`]), and per kind:
///
/// - Lens: `P1`, `P2` are the reference's entering and leaving points, each
///   within the sum of the two error bounds (the method's root and the
///   reference's root both obey [`root_error`]) plus round-off; the point
///   and the width follow from them; the normal is the reference chord's
///   (the tangent of i at the mean parametric angle of the two roots,
///   within twice [`Reference::direction_error`]) and points from i
///   towards j (`n . (c_j - c_i) > 0`).
/// - Crossing: `P1`, `P2` are two opposite corners of the reference's four
///   points, the diagonal closer to perpendicular to the centre line when
///   that choice is clear, with `n . (c_j - c_i) >= 0`.
/// - Contained: the point is the inner centre, the normal the centre line
///   (or, for coincident centres, the inner body's minor axis pointing up,
///   reversed when the inner body is j), `P1 P2` the inner body's diameter
///   along the tangent.
pub fn check_against_reference(c: Option<&Contact>, r: &Reference) -> Result<Measured, String> {
    let (i, j) = (&r.i, &r.j);
    let Some(c) = c else {
        return match r.situation {
            Situation::Apart => Ok(Measured::default()),
            s => Err(format!("no contact reported, reference {s:?}: {r:?}")),
        };
    };
    if Some(c.kind) != r.situation.kind() {
        return Err(format!("kind {:?}, reference {:?}: {c:?} {r:?}", c.kind, r.situation));
    }
    let ro = roundoff(i, j);
    check_conventions(c, i, j, ro)?;
    let e = j.c - i.c;
    let mut m = Measured::default();
    let mut near = |p: DVec2, q: DVec2, bound: f64, what: &str| {
        let d = (p - q).length();
        m.point_error = m.point_error.max(d);
        m.bound_ratio = m.bound_ratio.max(d / bound);
        if d <= bound {
            Ok(())
        } else {
            Err(format!("{what} off by {d:e} > {bound:e}: {c:?} {r:?}"))
        }
    };
    match r.situation {
        Situation::Apart => unreachable!(),
        Situation::Lens => {
            let (r1, r2) = r.lens_roots();
            near(c.p1, r1.p, 2.0 * r1.error + ro, "P1")?;
            near(c.p2, r2.p, 2.0 * r2.error + ro, "P2")?;
            let (e1, e2) = (2.0 * r1.error + ro, 2.0 * r2.error + ro);
            near(c.point, 0.5 * (r1.p + r2.p), 0.5 * (e1 + e2) + ro, "point")?;
            let dw = (c.width - (r2.p - r1.p).length()).abs();
            if dw > e1 + e2 + ro {
                return Err(format!("width off by {dw:e}: {c:?} {r:?}"));
            }
            let tm = r1.t + 0.5 * (r2.t - r1.t).rem_euclid(TAU);
            let tangent = i.global_of(DVec2::new(-i.a * tm.sin(), i.b * tm.cos())).normalize();
            let normal = DVec2::new(tangent.y, -tangent.x);
            let dn = (c.normal - normal).length();
            if dn > 2.0 * r.direction_error() + 1e-14 {
                return Err(format!("normal off by {dn:e}, expected {normal}: {c:?} {r:?}"));
            }
            if c.normal.dot(e) <= 0.0 {
                return Err(format!("lens normal points from j to i: {c:?} {r:?}"));
            }
        }
        Situation::Crossing => {
            let q: Vec<DVec2> = r.on_i.iter().map(|x| x.p).collect();
            let index = |p: DVec2| {
                (0..4)
                    .min_by(|&a, &b| (q[a] - p).length().total_cmp(&(q[b] - p).length()))
                    .unwrap()
            };
            let (k1, k2) = (index(c.p1), index(c.p2));
            near(c.p1, q[k1], 2.0 * r.point_error() + ro, "P1")?;
            near(c.p2, q[k2], 2.0 * r.point_error() + ro, "P2")?;
            if (k1 + 4 - k2) % 4 != 2 {
                return Err(format!("P1 P2 is not a diagonal: {c:?} {r:?}"));
            }
            if e.length() > 1e-9 * scale(i, j) {
                let off = |d: DVec2| d.dot(e).abs() / (d.length() * e.length());
                let (o02, o13) = (off(q[2] - q[0]), off(q[3] - q[1]));
                let chosen = if k1 % 2 == 0 { o02 } else { o13 };
                // A clear choice: the cosines differ by far more than their
                // error (point errors over diagonal lengths).
                if (o02 - o13).abs() > 1e-6 && chosen > o02.min(o13) {
                    return Err(format!("diagonal not the one closer to perpendicular: {c:?} {r:?}"));
                }
            }
            if c.normal.dot(e) < 0.0 {
                return Err(format!("crossing normal points from j to i: {c:?} {r:?}"));
            }
        }
        Situation::IInsideJ | Situation::JInsideI => {
            let inner_is_i = r.situation == Situation::IInsideJ;
            let inner = if inner_is_i { i } else { j };
            if c.point != inner.c {
                return Err(format!("contained: point is not the inner centre: {c:?} {r:?}"));
            }
            let expected = if e.length() > 1e-12 * (i.size() + j.size()) {
                e.normalize()
            } else {
                // Two circles take `circle_circle`, whose circles have no
                // orientation: their "minor axis" is +Y.
                let m = if i.a == i.b && j.a == j.b {
                    DVec2::Y
                } else {
                    inner.global_of(DVec2::Y)
                };
                let up = if m.y > 0.0 || (m.y == 0.0 && m.x > 0.0) { m } else { -m };
                if inner_is_i { up } else { -up }
            };
            if (c.normal - expected).length() > 1e-14 {
                return Err(format!("contained: normal, expected {expected}: {c:?} {r:?}"));
            }
            let half = inner.radius_along(c.tangent);
            if (c.width - 2.0 * half).abs() > 1e-12 * half {
                return Err(format!("contained: width, expected {}: {c:?} {r:?}", 2.0 * half));
            }
            near(c.p1, inner.c - c.tangent * half, ro, "P1")?;
            near(c.p2, inner.c + c.tangent * half, ro, "P2")?;
        }
    }
    Ok(m)
}

/// A pair of shapes for a property test, with how it was made.
#[derive(Clone, Copy, Debug)]
pub struct Pair {
    pub i: Shape,
    pub j: Shape,
    /// The signed overlap depth it was built with (positive: overlapping
    /// by that much along the common normal; negative: a gap), or NaN for a
    /// random placement.
    pub depth: f64,
    /// The smaller semi-axis of the two: the unit of `depth`.
    pub b: f64,
    /// Index into [`DEPTHS`], or [`COINCIDENT`] / [`OFFSET`] for random
    /// placements.
    pub class: usize,
}

/// Class of a random placement with coincident centres.
pub const COINCIDENT: usize = 100;
/// Class of a random placement with an offset.
pub const OFFSET: usize = 101;

impl Pair {
    /// Name of the class.
    pub fn class_name(&self) -> &'static str {
        match self.class {
            COINCIDENT => "coincident centres",
            OFFSET => "random offset",
            k => DEPTHS[k].0,
        }
    }
}

/// Semi-axes and angle `(a, b, phi)` of a shape of thin axis 0.5 to 1.5:
/// one in eight is an exact circle, one in eight has the largest aspect
/// ratio 10, one in eight has `a < b` (the crate allows it), the rest an
/// aspect ratio between 1 and 10.
pub fn shape_params() -> impl Strategy<Value = (f64, f64, f64)> {
    (0u8..8, 1.0f64..10.0, 0.5f64..1.5, 0.0..TAU).prop_map(|(sel, r, b, phi)| match sel {
        0 => (b, b, phi),
        1 => (10.0 * b, b, phi),
        2 => (b, r * b, phi),
        _ => (r * b, b, phi),
    })
}

/// A depth class: its name and the signed depth (in units of `b`) as a
/// function of a uniform `u` in `[0, 1)`.
pub type DepthClass = (&'static str, fn(f64) -> f64);

/// The signed depth classes of [`controlled_pair`], as multiples of the
/// pair's smaller semi-axis `b`.
pub const DEPTHS: [DepthClass; 6] = [
    ("far apart 0.5..20", |u| -(0.5 + 19.5 * u)),
    ("apart 1e-3..1", |u| -(10f64.powf(-3.0 + 3.0 * u))),
    ("near gap 1e-9..1e-3", |u| -(10f64.powf(-9.0 + 6.0 * u))),
    ("grazing 1e-9..1e-6", |u| 10f64.powf(-9.0 + 3.0 * u)),
    ("shallow 1e-6..1e-2", |u| 10f64.powf(-6.0 + 4.0 * u)),
    ("deep 1e-2..0.3", |u| 0.01 + 0.29 * u),
];

/// Pairs with a controlled separation (see [`place_touching`]): two shapes
/// of [`shape_params`] scaled by 0.01 to 10, i anywhere within four sizes
/// of the origin, j touching it with a random common normal, then moved by
/// a depth of one of the [`DEPTHS`] classes (drawn equally often).
pub fn controlled_pair() -> impl Strategy<Value = Pair> {
    (
        shape_params(),
        shape_params(),
        0.0..TAU,
        0..DEPTHS.len(),
        0.0f64..1.0,
        -2.0f64..1.0,
        (-4.0f64..4.0, -4.0f64..4.0),
    )
        .prop_map(|(si, sj, normal_angle, class, u, log_scale, (x, y))| {
            let s = 10f64.powf(log_scale);
            let i0 = Shape::new(DVec2::ZERO, si.0 * s, si.1 * s, si.2);
            let j0 = Shape::new(DVec2::ZERO, sj.0 * s, sj.1 * s, sj.2);
            let big = i0.size().max(j0.size());
            let i = Shape {
                c: DVec2::new(x, y) * big,
                ..i0
            };
            let b = i.thin().min(j0.thin());
            let depth = DEPTHS[class].1(u) * b;
            let j = place_touching(&i, &j0, unit(normal_angle), depth);
            Pair { i, j, depth, b, class }
        })
}

/// Pairs placed at random: j's centre at a random fraction (up to 1.05) of
/// the sum of the bounding radii from i's, or on it one time in ten, so
/// that containment and four-point crossings occur. Coincident boundaries
/// (and nearly coincident ones, which shrinking runs into) are left out:
/// they have no intersection points to compare.
pub fn random_pair() -> impl Strategy<Value = Pair> {
    (
        shape_params(),
        shape_params(),
        0u8..10,
        0.0f64..1.05,
        0.0..TAU,
        (-4.0f64..4.0, -4.0f64..4.0),
    )
        .prop_map(|(si, sj, sel, rho, angle, (x, y))| {
            let c = DVec2::new(x, y);
            let i = Shape::new(c, si.0, si.1, si.2);
            let reach = i.size() + sj.0.max(sj.1);
            let offset = if sel == 0 { 0.0 } else { rho * reach };
            let j = Shape::new(c + offset * unit(angle), sj.0, sj.1, sj.2);
            Pair {
                i,
                j,
                depth: f64::NAN,
                b: i.thin().min(j.thin()),
                class: if sel == 0 { COINCIDENT } else { OFFSET },
            }
        })
        .prop_filter("coincident boundaries", |p| {
            let (i, j) = (&p.i, &p.j);
            let same_axes = (i.a - j.a).abs() + (i.b - j.b).abs() < 1e-6;
            let turns = ((i.phi - j.phi) / PI).rem_euclid(1.0);
            let same_angle = i.a == i.b || !(1e-6..1.0 - 1e-6).contains(&turns);
            (j.c - i.c).length() > 0.0 || !(same_axes && same_angle)
        })
}
