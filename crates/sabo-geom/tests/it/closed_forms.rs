//! Exact closed forms, written out here independently of the crate:
//!
//! - two circles: `sabo_geom::circle_circle`, `ellipse_ellipse` on two
//!   `a == b` ellipses of any orientation (both methods), and the implicit
//!   method itself on circles (`implicit::contact`, which `ellipse_ellipse`
//!   bypasses for circles) against the lens chord `x = (d^2 + r1^2 -
//!   r2^2) / (2d)`, half chord `h = sqrt(r1^2 - x^2)`, and containment;
//!   `circle_overlap`, the lean form, equal to `circle_circle` bit for bit;
//! - an ellipse against a wall segment (`sabo_geom::ellipse_wall`): support
//!   distance `sqrt(a^2 nx^2 + b^2 ny^2)` in the ellipse's frame, the
//!   intersection with the wall line from the quadratic solved here,
//!   the segment's ends, and an ellipse wholly beyond the wall line.

use crate::common;

use common::{Reference, Shape, cases, check_conventions, runner, unit};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sabo_geom::contact::ellipse_ellipse_implicit as implicit;
use sabo_geom::{
    CircleOverlap, Contact, ContactGeometry, ContactKind, ContactMethod, DVec2, Ellipse, Wall, WarmStart,
    circle_circle, circle_overlap, ellipse_ellipse, ellipse_wall,
};
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::f64::consts::TAU;

fn perp(v: DVec2) -> DVec2 {
    DVec2::new(-v.y, v.x)
}

/// A contact from its defining parts, the rest by the shared conventions.
#[expect(
    clippy::too_many_arguments,
    reason = "a test's contact from its defining parts, one argument each"
)]
fn contact(
    kind: ContactKind,
    p1: DVec2,
    p2: DVec2,
    point: DVec2,
    width: f64,
    normal: DVec2,
    ci: DVec2,
    cj: DVec2,
    radii: (f64, f64),
    overlap: f64,
) -> Contact {
    Contact {
        kind,
        p1,
        p2,
        point,
        width,
        normal,
        tangent: perp(normal),
        lever_i: point - ci,
        lever_j: point - cj,
        curvature_radius_i: radii.0,
        curvature_radius_j: radii.1,
        overlap,
        warm: WarmStart::default(),
    }
}

/// The exact contact of the circles `(ci, ri)` (body i) and `(cj, rj)`.
///
/// Apart when `d >= ri + rj` (touching is no contact). One inside the
/// other when `d <= |ri - rj|` (degenerate when they are the same circle):
/// the inner one (i on a tie) gives the point
/// (its centre) and the width (its diameter), the normal is the centre
/// line from i to j, or +Y when the centres coincide (reversed when j is
/// inner). Otherwise the lens: the chord at `x = (d^2 + ri^2 - rj^2) / (2d)`
/// from `ci` along the centre line `n`, half chord `h = sqrt(ri^2 - x^2)`,
/// `P1 = ci + x n - h perp(n)`, `P2 = ci + x n + h perp(n)`, overlap `ri +
/// rj - d`, radii of curvature the radii.
fn circles(ci: DVec2, ri: f64, cj: DVec2, rj: f64) -> Option<Contact> {
    let e = cj - ci;
    let d = e.length();
    if d >= ri + rj {
        return None;
    }
    let overlap = ri + rj - d;
    if d <= (ri - rj).abs() {
        let inner_is_i = ri <= rj;
        // Identical circles: coincident boundaries, i taken as inner.
        let kind = if d == 0.0 && ri == rj {
            ContactKind::Degenerate
        } else {
            ContactKind::Contained
        };
        let (c, r) = if inner_is_i { (ci, ri) } else { (cj, rj) };
        let n = if d > 1e-12 * (ri + rj) {
            e / d
        } else if inner_is_i {
            DVec2::Y
        } else {
            -DVec2::Y
        };
        let t = perp(n);
        return Some(contact(
            kind,
            c - t * r,
            c + t * r,
            c,
            2.0 * r,
            n,
            ci,
            cj,
            (ri, rj),
            overlap,
        ));
    }
    let n = e / d;
    let t = perp(n);
    let x = (d * d + ri * ri - rj * rj) / (2.0 * d);
    let h = (ri * ri - x * x).max(0.0).sqrt();
    let m = ci + n * x;
    Some(contact(
        ContactKind::Lens,
        m - t * h,
        m + t * h,
        m,
        2.0 * h,
        n,
        ci,
        cj,
        (ri, rj),
        overlap,
    ))
}

/// `got` equals `want` within `tol` for positions (twice for the width, two
/// points' worth), `1e-14` for unit vectors (their round-off) unless the
/// caller passes more, relative `1e-12` for radii (finite ones).
fn equal(got: Option<&Contact>, want: Option<&Contact>, tol: f64, tol_n: f64, what: &str) -> Result<(), TestCaseError> {
    let (g, w) = match (got, want) {
        (None, None) => return Ok(()),
        (Some(g), Some(w)) => (g, w),
        _ => return Err(TestCaseError::fail(format!("{what}: got {got:?}, want {want:?}"))),
    };
    prop_assert_eq!(g.kind, w.kind, "{}: got {:?}, want {:?}", what, g, w);
    for (a, b, name) in [
        (g.p1, w.p1, "P1"),
        (g.p2, w.p2, "P2"),
        (g.point, w.point, "point"),
        (g.lever_i, w.lever_i, "lever_i"),
        (g.lever_j, w.lever_j, "lever_j"),
    ] {
        let d = (a - b).length();
        prop_assert!(
            d <= tol,
            "{}: {} off by {:e} > {:e}: got {:?}, want {:?}",
            what,
            name,
            d,
            tol,
            g,
            w
        );
    }
    prop_assert!(
        (g.width - w.width).abs() <= 2.0 * tol,
        "{}: width: got {:?}, want {:?}",
        what,
        g,
        w
    );
    prop_assert!(
        (g.overlap - w.overlap).abs() <= 2.0 * tol,
        "{}: overlap: got {:?}, want {:?}",
        what,
        g,
        w
    );
    for (a, b, name) in [(g.normal, w.normal, "normal"), (g.tangent, w.tangent, "tangent")] {
        let d = (a - b).length();
        prop_assert!(
            d <= tol_n,
            "{}: {} off by {:e}: got {:?}, want {:?}",
            what,
            name,
            d,
            g,
            w
        );
    }
    for (a, b) in [
        (g.curvature_radius_i, w.curvature_radius_i),
        (g.curvature_radius_j, w.curvature_radius_j),
    ] {
        prop_assert!(
            a == b || (a - b).abs() <= 1e-12 * b,
            "{}: radius {} vs {}: got {:?}, want {:?}",
            what,
            a,
            b,
            g,
            w
        );
    }
    Ok(())
}

/// Pairs of circles: radii 0.1 to 2 times a scale of 0.01 to 10, centres
/// anywhere within ten radii, separated by `ri + rj - depth` with `depth`
/// from a gap of a whole radius through grazing (1e-12 .. 1e-6 of the
/// smaller radius, either side) to one circle inside the other, or with
/// coincident centres (one in eight), or equal radii (one in eight).
/// The lens of two crossing circles by the formulas of `circle_circle`'s
/// documentation, in the order of operations `circle_circle` used before
/// its lean form (`circle_overlap`) existed: `n = e / d`, `x = (d^2 + ri^2
/// - rj^2) / (2 d)`, `h = sqrt(max(ri^2 - x^2, 0))`, `point = ci + n x`,
/// `P1,2 = point -/+ t h`, `r_i = point - ci`, `r_j = point - cj`,
/// `overlap = (ri + rj) - d`.
fn stored_lens(ci: DVec2, ri: f64, cj: DVec2, rj: f64) -> Contact {
    let e = cj - ci;
    let d2 = e.length_squared();
    let d = d2.sqrt();
    let n = e / d;
    let t = perp(n);
    let x = (d2 + ri * ri - rj * rj) / (2.0 * d);
    let h = (ri * ri - x * x).max(0.0).sqrt();
    let point = ci + n * x;
    Contact {
        kind: ContactKind::Lens,
        p1: point - t * h,
        p2: point + t * h,
        point,
        width: 2.0 * h,
        normal: n,
        tangent: t,
        lever_i: point - ci,
        lever_j: point - cj,
        curvature_radius_i: ri,
        curvature_radius_j: rj,
        overlap: (ri + rj) - d,
        warm: WarmStart::default(),
    }
}

fn circle_pair() -> impl Strategy<Value = (DVec2, f64, DVec2, f64, &'static str)> {
    (
        0.1f64..2.0,
        0.1f64..2.0,
        0u8..8,
        0u8..6,
        0.0f64..1.0,
        0.0..TAU,
        -2.0f64..1.0,
        (-10.0f64..10.0, -10.0f64..10.0),
    )
        .prop_map(|(ri, rj, sel, class, u, angle, log_scale, (x, y))| {
            let s = 10f64.powf(log_scale);
            let (ri, rj) = (ri * s, if sel == 1 { ri * s } else { rj * s });
            let rmin = ri.min(rj);
            let (depth, name) = match class {
                0 => (-rmin * u, "apart"),
                1 => (-rmin * 10f64.powf(-12.0 + 6.0 * u), "grazing gap"),
                2 => (rmin * 10f64.powf(-12.0 + 6.0 * u), "grazing overlap"),
                3 => (2.0 * rmin * u, "lens"),
                4 => (ri + rj - (ri - rj).abs() * u, "contained"),
                _ => (2.0 * rmin * (1.0 + 1e-9 * (u - 0.5)), "near internal tangency"),
            };
            let ci = DVec2::new(x, y) * ri;
            let (d, name) = if sel == 0 {
                (0.0, "coincident")
            } else {
                (ri + rj - depth, name)
            };
            (ci, ri, ci + unit(angle) * d, rj, name)
        })
}

#[test]
fn circles_equal_the_closed_form() {
    let n = cases(5000);
    let counts = RefCell::new(BTreeMap::<&str, usize>::new());
    runner(n)
        .run(
            &(circle_pair(), 0.0..TAU, 0.0..TAU),
            |((ci, ri, cj, rj, name), phi_i, phi_j)| {
                *counts.borrow_mut().entry(name).or_default() += 1;
                let want = circles(ci, ri, cj, rj);
                // The crate evaluates the same formulas: they agree to the
                // round-off of the coordinates, except the half chord, whose
                // error is that of `ri^2 - x^2` (a few eps ri^2) over `2 h`.
                let scale = ci.length() + cj.length() + ri + rj;
                let ro = 256.0 * f64::EPSILON * scale;
                let tol = match want {
                    Some(w) if w.kind == ContactKind::Lens => {
                        // `x` is off by a few eps of `(d^2 + ri^2 + rj^2) / d`,
                        // `ri^2 - x^2` by that times `2 x` plus eps `ri^2`, and
                        // `h` by the latter over `2 h = width`.
                        let d = (cj - ci).length();
                        let x = w.lever_i.length();
                        let e = 4.0 * f64::EPSILON * (ri * ri + x * (d * d + ri * ri + rj * rj) / d);
                        ro + 2.0 * e / w.width.max(1e-300)
                    }
                    _ => ro,
                };
                let tol_n = 1e-14 + ro / (cj - ci).length().max(1e-300);
                let got = circle_circle(ci, ri, cj, rj);
                equal(got.as_ref(), want.as_ref(), tol, tol_n, "circle_circle")?;
                let (si, sj) = (Shape::new(ci, ri, ri, phi_i), Shape::new(cj, rj, rj, phi_j));
                if let Some(c) = &got {
                    check_conventions(c, &si, &sj, tol).map_err(TestCaseError::fail)?;
                }
                // Circles of any orientation take the closed form in both methods.
                for method in [ContactMethod::Implicit, ContactMethod::PaperRay] {
                    let e = ellipse_ellipse(&si.ellipse(), &sj.ellipse(), method, None);
                    prop_assert_eq!(e, got, "{:?}", method);
                }
                // The lean form the contact pass of a disc world reads, and
                // `circle_circle` built on it, give every quantity bit for
                // bit as the formulas in their order of operations
                // (`stored_lens`): no disc result moved with the lean form.
                match (circle_overlap(ci, ri, cj, rj), &got) {
                    (None, None) => {}
                    (Some(CircleOverlap::Inside(c)), Some(g)) => prop_assert_eq!(&c, g),
                    (Some(CircleOverlap::Lens(l)), Some(got)) => {
                        prop_assert_eq!(&l.contact(), got);
                        let g = &stored_lens(ci, ri, cj, rj);
                        prop_assert_eq!(g, got);
                        let bits = |v: DVec2| (v.x.to_bits(), v.y.to_bits());
                        prop_assert_eq!(l.kind(), g.kind);
                        prop_assert_eq!(bits(l.point()), bits(g.point));
                        prop_assert_eq!(bits(l.normal()), bits(g.normal));
                        prop_assert_eq!(bits(l.tangent()), bits(g.tangent));
                        prop_assert_eq!(bits(l.lever_i()), bits(g.lever_i));
                        prop_assert_eq!(bits(l.lever_j()), bits(g.lever_j));
                        prop_assert_eq!(l.width().to_bits(), g.width.to_bits());
                        prop_assert_eq!(l.overlap().to_bits(), g.overlap.to_bits());
                        prop_assert_eq!(l.curvature_radius_i().to_bits(), g.curvature_radius_i.to_bits());
                        prop_assert_eq!(l.curvature_radius_j().to_bits(), g.curvature_radius_j.to_bits());
                        prop_assert_eq!(l.warm(), g.warm);
                    }
                    (lean, full) => prop_assert!(false, "circle_overlap {lean:?} against circle_circle {full:?}"),
                }
                Ok(())
            },
        )
        .unwrap();
    let counts = counts.into_inner();
    eprintln!("circles, closed form: {n} cases {counts:?}");
    assert!(counts.values().all(|&c| c * 20 >= n as usize), "{counts:?}");
}

#[test]
fn implicit_method_on_circles_equals_the_closed_form() {
    let n = cases(3000);
    runner(n)
        .run(
            &(circle_pair(), 0.0..TAU, 0.0..TAU),
            |((ci, ri, cj, rj, name), phi_i, phi_j)| {
                // Lenses only away from tangency, where the reference's error
                // bound is meaningful; containment and misses everywhere.
                let (si, sj) = (Shape::new(ci, ri, ri, phi_i), Shape::new(cj, rj, rj, phi_j));
                let want = circles(ci, ri, cj, rj);
                let got = implicit::contact(&si.ellipse(), &sj.ellipse(), None);
                if ci == cj && ri == rj {
                    // Identical circles: coincident boundaries, by definition.
                    prop_assert_eq!(got.map(|c| c.kind), Some(ContactKind::Degenerate));
                    return Ok(());
                }
                if name == "coincident" {
                    // Coincident centres: the implicit method's normal is the
                    // inner circle's "minor axis" as oriented; only the kind and
                    // point are defined independently of it.
                    prop_assert_eq!(got.map(|c| (c.kind, c.point)), want.map(|c| (c.kind, c.point)));
                    return Ok(());
                }
                // Nearly the same circle (equal radii near "internal
                // tangency"): the two crossings are nearly antipodal at an
                // angle of about `d / r`, defined only to round-off over
                // that; not a case the reference can judge.
                prop_assume!((cj - ci).length() + (ri - rj).abs() > 1e-6 * ri);
                let r = Reference::new(&si, &sj);
                let scale = ci.length() + cj.length() + ri + rj;
                let ro = 256.0 * f64::EPSILON * scale;
                let tol = 2.0 * r.point_error() + ro;
                let tol_n = 2.0 * r.direction_error() + 1e-14 + 2.0 * ro / (cj - ci).length().max(1e-300);
                equal(got.as_ref(), want.as_ref(), tol, tol_n, name)
            },
        )
        .unwrap();
    eprintln!("implicit method on circles: {n} cases");
}

/// The exact contact of the ellipse `s` with the wall `w`, computed here.
///
/// Overlap `R - h`: `R = sqrt(a^2 n'x^2 + b^2 n'y^2)` the support distance
/// along `-n_w` (components in the ellipse's frame), `h` the centre's
/// signed distance from the wall line. None when `h >= R`, or when the
/// deepest point `c + s(-n_w)` projects outside the segment. The normal is
/// `-n_w`, the tangent `t = perp(-n_w)`. The intersections with the line
/// `start + tau t`: in the ellipse's frame `q0 + tau dl`, `A tau^2 + B tau +
/// C = 0` with `A = dl.x^2/a^2 + dl.y^2/b^2`, `B = 2 (q0.x dl.x / a^2 +
/// q0.y dl.y / b^2)`, `C = q0.x^2/a^2 + q0.y^2/b^2 - 1`, `P1` at the smaller
/// root. Wholly beyond (`h <= -R`): contained, the point the centre's foot
/// on the line, `B` the ellipse's width along the line.
fn wall_closed_form(s: &Shape, w: &Wall) -> Option<Contact> {
    let nw = w.normal;
    let h = (s.c - w.start).dot(nw);
    let r = s.support_distance(-nw);
    if h >= r {
        return None;
    }
    let deepest = s.c + s.support_offset(-nw);
    let along = w.end - w.start;
    let proj = (deepest - w.start).dot(along) / along.length_squared();
    if !(0.0..=1.0).contains(&proj) {
        return None;
    }
    let normal = -nw;
    let t = perp(normal);
    let radii = (s.curvature_radius_normal(normal), f64::INFINITY);
    if h <= -r {
        let foot = s.c - nw * h;
        let half = s.radius_along(t);
        return Some(contact(
            ContactKind::Contained,
            foot - t * half,
            foot + t * half,
            foot,
            2.0 * half,
            normal,
            s.c,
            w.start,
            radii,
            r - h,
        ));
    }
    let q0 = s.local_of(w.start - s.c);
    let dl = s.local_of(t);
    let (a2, b2) = (s.a * s.a, s.b * s.b);
    let qa = dl.x * dl.x / a2 + dl.y * dl.y / b2;
    let qb = 2.0 * (q0.x * dl.x / a2 + q0.y * dl.y / b2);
    let qc = q0.x * q0.x / a2 + q0.y * q0.y / b2 - 1.0;
    let sq = (qb * qb - 4.0 * qa * qc).max(0.0).sqrt();
    let (tau1, tau2) = ((-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa));
    let (p1, p2) = (w.start + t * tau1, w.start + t * tau2);
    Some(contact(
        ContactKind::Lens,
        p1,
        p2,
        0.5 * (p1 + p2),
        tau2 - tau1,
        normal,
        s.c,
        w.start,
        radii,
        r - h,
    ))
}

#[test]
fn ellipse_against_a_wall_equals_the_closed_form() {
    let n = cases(5000);
    let counts = RefCell::new(BTreeMap::<&str, usize>::new());
    let strategy = (
        common_shape(),
        (0.0..TAU, 0.5f64..20.0, (-10.0f64..10.0, -10.0f64..10.0), any::<bool>()),
        (0u8..6, 0.0f64..1.0),
        (0u8..5, 0.0f64..1.0),
    );
    runner(n)
        .run(
            &strategy,
            |((a, b, phi), (psi, len, (x, y), flipped), (end_class, v), (depth_class, u))| {
                let size = a.max(b);
                let start = DVec2::new(x, y) * size;
                let dir = unit(psi);
                let end = start + dir * len * size;
                // Wall::new puts the fill on the left; a literal may put it on
                // the right, the wall's normal is all that counts.
                let w = if flipped {
                    Wall {
                        start,
                        end,
                        normal: -perp(dir),
                    }
                } else {
                    Wall::new(start, end).unwrap()
                };
                let l = (end - start).length();
                // Where the deepest point projects: on the segment, just inside
                // or just outside an end (1e-9 of the length, far above the
                // round-off of the projection), or well outside.
                let (s_along, where_) = match end_class {
                    0 | 1 => (l * v, "on the segment"),
                    2 => (l * 1e-9, "just inside the start"),
                    3 => (l * (1.0 - 1e-9), "just inside the end"),
                    4 => (-l * 1e-9 - l * 0.2 * v, "past the start"),
                    _ => (l * (1.0 + 1e-9) + l * 0.2 * v, "past the end"),
                };
                let shape0 = Shape::new(DVec2::ZERO, a, b, phi);
                let r = shape0.support_distance(-w.normal);
                let thin = a.min(b);
                let (depth, how) = match depth_class {
                    0 => (-thin * (1e-9 + u), "apart"),
                    1 => (thin * 10f64.powf(-9.0 + 3.0 * u), "grazing"),
                    2 => (thin * 10f64.powf(-6.0 + 6.0 * u), "overlap"),
                    3 => (2.0 * r * u, "deep"),
                    _ => (2.0 * r * (1.0 + u), "wholly beyond"),
                };
                // Deepest point at depth below the line, at s_along.
                let deepest = start + dir * s_along - w.normal * depth;
                let s = Shape {
                    c: deepest - shape0.support_offset(-w.normal),
                    ..shape0
                };
                let key = if where_.starts_with("past") { where_ } else { how };
                *counts.borrow_mut().entry(key).or_default() += 1;
                let want = wall_closed_form(&s, &w);
                if where_.starts_with("past") {
                    prop_assert!(want.is_none());
                }
                let got = ellipse_wall(&s.ellipse(), &w);
                // Round-off of the coordinates; near tangency the crossing
                // points are ill-conditioned both here (the square root of the
                // discriminant, `eps B^2` off, over `A sqrt(disc) = A (tau2 -
                // tau1)`) and in the crate (`cos D = h / R` off by `eps` turns
                // into `D` off by `eps / sin D`, the points by `|p'| eps / sin
                // D`, `sin D ~ width / size`): `size^2 / width` times a few eps.
                let scale = s.c.length() + start.length() + end.length() + size;
                let ro = 256.0 * f64::EPSILON * scale;
                let tol = match &want {
                    Some(c) if c.kind == ContactKind::Lens => ro * (1.0 + 4.0 * scale / c.width.max(1e-300)),
                    _ => ro,
                };
                equal(got.as_ref(), want.as_ref(), tol, 1e-14, &format!("{how}, {where_}"))?;
                if let Some(c) = &got {
                    // The wall is a body of infinite radius: j's radius is
                    // infinite, and its "centre" (lever arm origin) the start.
                    prop_assert_eq!(c.curvature_radius_j, f64::INFINITY);
                    prop_assert!((c.lever_j - (c.point - start)).length() <= ro);
                    prop_assert!(c.overlap >= 0.0 && c.width.is_finite() && c.point.is_finite());
                    prop_assert!((c.normal + w.normal).length() <= 1e-15, "normal is -n_w: {:?}", c);
                }
                Ok(())
            },
        )
        .unwrap();
    let counts = counts.into_inner();
    eprintln!("ellipse against wall: {n} cases {counts:?}");
    assert!(counts.values().all(|&c| c * 30 >= n as usize), "{counts:?}");
}

/// Shapes for the wall test: [`common::shape_params`] scaled by 0.01 to 10.
fn common_shape() -> impl Strategy<Value = (f64, f64, f64)> {
    (common::shape_params(), -2.0f64..1.0).prop_map(|((a, b, phi), ls)| {
        let s = 10f64.powf(ls);
        (a * s, b * s, phi)
    })
}

#[test]
fn wall_hand_cases() {
    // A 2:1 ellipse lying on a floor, sunk by 1% of b: the chord is
    // `2 a sqrt(1 - (1 - d/b)^2)` wide, centred under the centre.
    let e = Ellipse::new(DVec2::new(3.0, 0.099), 0.2, 0.1, 0.0);
    let floor = Wall::new(DVec2::ZERO, DVec2::new(10.0, 0.0)).unwrap();
    let c = ellipse_wall(&e, &floor).expect("contact");
    let half = 0.2 * (1.0f64 - 0.99 * 0.99).sqrt();
    assert_eq!(c.kind, ContactKind::Lens);
    assert!((c.width - 2.0 * half).abs() < 1e-14, "{c:?}");
    assert!((c.point - DVec2::new(3.0, 0.0)).length() < 1e-15, "{c:?}");
    assert!((c.normal - DVec2::new(0.0, -1.0)).length() < 1e-15, "{c:?}");
    assert!((c.overlap - 0.001).abs() < 1e-15, "{c:?}");
    assert!((c.curvature_radius_i - 0.2 * 0.2 / 0.1).abs() < 1e-14, "{c:?}");
    // Touching exactly is no contact; past either end is none.
    assert!(ellipse_wall(&Ellipse::new(DVec2::new(3.0, 0.1), 0.2, 0.1, 0.0), &floor).is_none());
    assert!(ellipse_wall(&Ellipse::new(DVec2::new(-0.01, 0.09), 0.2, 0.1, 0.0), &floor).is_none());
    assert!(ellipse_wall(&Ellipse::new(DVec2::new(10.01, 0.09), 0.2, 0.1, 0.0), &floor).is_none());
    // At an end exactly it counts.
    assert!(ellipse_wall(&Ellipse::new(DVec2::new(10.0, 0.09), 0.2, 0.1, 0.0), &floor).is_some());
    // Wholly below the floor: contained, the point the centre's foot.
    let sunk = ellipse_wall(&Ellipse::new(DVec2::new(3.0, -0.5), 0.2, 0.1, 0.0), &floor).expect("contained");
    assert_eq!(sunk.kind, ContactKind::Contained);
    assert!((sunk.point - DVec2::new(3.0, 0.0)).length() < 1e-15 && (sunk.width - 0.4).abs() < 1e-15);
}
