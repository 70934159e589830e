//! The hard cases of the contact kernel, one defined answer each
//! (issue: grazing touch, deep overlap, containment, X crossing, coincident
//! centres, equal parallel ellipses in lattice placements, aspect up to 10).

use sabo_geom::{Contact, ContactKind, ContactMethod, DVec2, Ellipse, ellipse_ellipse};
use std::f64::consts::{FRAC_PI_2, FRAC_PI_4, PI};

/// Both intersection points of a lens must lie on both boundaries: the
/// implicit functions there are round-off small (their scale is 1).
const ON_BOUNDARY: f64 = 1e-9;

fn check_finite(c: &Contact) {
    for v in [c.p1, c.p2, c.point, c.normal, c.tangent, c.lever_i, c.lever_j] {
        assert!(v.is_finite(), "non-finite vector in {c:?}");
    }
    assert!(c.width.is_finite() && c.width >= 0.0, "{c:?}");
    assert!(c.overlap.is_finite(), "{c:?}");
    assert!((c.normal.length() - 1.0).abs() < 1e-12, "{c:?}");
}

fn both(i: &Ellipse, j: &Ellipse) -> [Option<Contact>; 2] {
    [ContactMethod::Implicit, ContactMethod::PaperRay].map(|m| ellipse_ellipse(i, j, m, None))
}

fn check_lens(i: &Ellipse, j: &Ellipse) -> Contact {
    let mut out = None;
    for c in both(i, j) {
        let c = c.expect("contact expected");
        check_finite(&c);
        assert_eq!(c.kind, ContactKind::Lens, "{c:?}");
        for p in [c.p1, c.p2] {
            assert!(
                i.implicit(p).abs() < ON_BOUNDARY && j.implicit(p).abs() < ON_BOUNDARY,
                "{p} off a boundary: {c:?}"
            );
        }
        assert!(
            c.normal.dot(j.center - i.center) > 0.0,
            "normal must point from i to j: {c:?}"
        );
        out = Some(c);
    }
    out.unwrap()
}

#[test]
fn side_by_side_flat_ellipses() {
    // Two 2:1 ellipses lying flat, side by side, overlapping 1% of b.
    let i = Ellipse::new(DVec2::ZERO, 0.2, 0.1, 0.0);
    let j = Ellipse::new(DVec2::new(0.398, 0.0), 0.2, 0.1, 0.0);
    let c = check_lens(&i, &j);
    assert!((c.normal - DVec2::X).length() < 1e-12, "{c:?}");
    assert!((c.point - DVec2::new(0.199, 0.0)).length() < 1e-12);
}

#[test]
fn stacked_and_staggered_equal_ellipses() {
    // Exactly equal orientation: stacked (tip over tip), and staggered by half a pitch.
    for phi in [0.0, FRAC_PI_2, FRAC_PI_4, 0.3] {
        let i = Ellipse::new(DVec2::ZERO, 0.3, 0.1, phi);
        let up = DVec2::new(-phi.sin(), phi.cos());
        let j = Ellipse::new(up * 0.199, 0.3, 0.1, phi);
        let c = check_lens(&i, &j);
        assert!((c.normal - up).length() < 1e-9, "stacked phi={phi}: {c:?}");
        let along = DVec2::new(phi.cos(), phi.sin());
        let k = Ellipse::new(up * 0.17 + along * 0.3, 0.3, 0.1, phi);
        check_lens(&i, &k);
    }
}

#[test]
fn t_shaped_placement() {
    let i = Ellipse::new(DVec2::ZERO, 0.3, 0.1, 0.0);
    let j = Ellipse::new(DVec2::new(0.0, 0.399), 0.3, 0.1, FRAC_PI_2);
    let c = check_lens(&i, &j);
    assert!((c.normal - DVec2::Y).length() < 1e-9, "{c:?}");
}

#[test]
fn grazing_overlap_is_found_and_touching_is_not() {
    let b = 0.1;
    for aspect in [1.5, 2.0, 5.0, 10.0] {
        let a = aspect * b;
        let i = Ellipse::new(DVec2::ZERO, a, b, 0.0);
        for (gap, expect) in [(-1e-9 * b, true), (1e-9 * b, false)] {
            let j = Ellipse::new(DVec2::new(0.0, 2.0 * b + gap), a, b, 0.0);
            for c in both(&i, &j) {
                assert_eq!(c.is_some(), expect, "aspect {aspect} gap {gap}: {c:?}");
                if let Some(c) = c {
                    check_finite(&c);
                    assert!((c.normal - DVec2::Y).length() < 1e-6, "{c:?}");
                }
            }
        }
    }
}

#[test]
fn x_crossing_has_a_defined_symmetric_answer() {
    let i = Ellipse::new(DVec2::ZERO, 1.0, 0.1, 0.0);
    let j = Ellipse::new(DVec2::new(0.05, 0.3), 1.0, 0.1, FRAC_PI_2);
    for m in [ContactMethod::Implicit, ContactMethod::PaperRay] {
        let c = ellipse_ellipse(&i, &j, m, None).expect("crossing");
        let s = ellipse_ellipse(&j, &i, m, None).expect("crossing");
        check_finite(&c);
        assert_eq!(c.kind, ContactKind::Crossing);
        assert!(
            (c.point - s.point).length() < 1e-9 && (c.normal + s.normal).length() < 1e-9,
            "{c:?} {s:?}"
        );
    }
}

#[test]
fn containment_and_coincidence() {
    let outer = Ellipse::new(DVec2::ZERO, 1.0, 0.5, 0.2);
    let inner = Ellipse::new(DVec2::new(0.1, 0.05), 0.2, 0.1, 1.0);
    for (i, j) in [(outer, inner), (inner, outer)] {
        for c in both(&i, &j) {
            let c = c.expect("contained");
            check_finite(&c);
            assert_eq!(c.kind, ContactKind::Contained);
            assert!(c.normal.dot(j.center - i.center) > 0.0);
            assert!((c.point - inner.center).length() < 1e-15);
        }
    }
    // Coincident centres, and identical ellipses on top of each other.
    let same = Ellipse::new(DVec2::ZERO, 0.2, 0.1, 1.0);
    for (i, j) in [(outer, Ellipse::new(DVec2::ZERO, 0.2, 0.1, 0.0)), (same, same)] {
        for c in both(&i, &j) {
            check_finite(&c.expect("overlap"));
        }
    }
}

#[test]
fn deep_overlap_and_aspect_ten() {
    for phi in [0.0, 0.1, 1.0, PI / 3.0] {
        let i = Ellipse::new(DVec2::ZERO, 1.0, 0.1, 0.0);
        let j = Ellipse::new(DVec2::new(0.3, 0.14), 1.0, 0.1, phi);
        for c in both(&i, &j) {
            check_finite(&c.expect("overlap"));
        }
    }
}
