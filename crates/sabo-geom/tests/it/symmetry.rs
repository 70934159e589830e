//! Symmetries of ellipse-ellipse contact, for both methods through
//! `sabo_geom::ellipse_ellipse`:
//!
//! - swapping i and j gives the same contact seen from the other side
//!   (`Contact::swapped`): the same point, width and intersection points
//!   (exchanged), the opposite normal, the lever arms and radii exchanged;
//! - a rigid motion of the pair (rotation by any angle, then a translation)
//!   moves the result with it: points rotated and translated, normal and
//!   tangent rotated, width, overlap and radii unchanged.
//!
//! Tolerances: for a lens each result is within the reference's error
//! bound of the true intersection points (`common::root_error`), so two
//! results differ by at most twice that (plus round-off of the
//! coordinates), and their normals by twice `Reference::direction_error`.
//! Containment and crossings are built from centres and corner points,
//! exact up to the same point errors.

use crate::common;

use common::{Reference, Shape, Situation, cases, controlled_pair, random_pair, rotate, roundoff, runner};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sabo_geom::{Contact, ContactMethod, DVec2, ellipse_ellipse};
use std::cell::Cell;
use std::f64::consts::TAU;

const METHODS: [ContactMethod; 2] = [ContactMethod::Implicit, ContactMethod::PaperRay];

/// The contact `got` agrees with `want`: the kind exactly, positions within
/// `tol`, the width within `2 tol` (two points), unit vectors within
/// `tol_n`, and the radii and overlap (functions of the normal) within what
/// a normal off by `tol_n` changes them.
fn close(got: &Contact, want: &Contact, tol: f64, tol_n: f64, r: &Reference, what: &str) -> Result<(), TestCaseError> {
    prop_assert_eq!(got.kind, want.kind, "{}: {:?} vs {:?}", what, got, want);
    let pos = [
        (got.p1, want.p1, "P1"),
        (got.p2, want.p2, "P2"),
        (got.point, want.point, "point"),
        (got.lever_i, want.lever_i, "lever_i"),
        (got.lever_j, want.lever_j, "lever_j"),
    ];
    for (a, b, name) in pos {
        let d = (a - b).length();
        prop_assert!(
            d <= tol,
            "{}: {} differs by {:e} > {:e}: {:?} vs {:?}",
            what,
            name,
            d,
            tol,
            got,
            want
        );
    }
    let dw = (got.width - want.width).abs();
    prop_assert!(
        dw <= 2.0 * tol,
        "{}: width differs by {:e}: {:?} vs {:?}",
        what,
        dw,
        got,
        want
    );
    for (a, b, name) in [
        (got.normal, want.normal, "normal"),
        (got.tangent, want.tangent, "tangent"),
    ] {
        let d = (a - b).length();
        prop_assert!(
            d <= tol_n,
            "{}: {} differs by {:e} > {:e}: {:?} vs {:?}",
            what,
            name,
            d,
            tol_n,
            got,
            want
        );
    }
    // The radii and the overlap are smooth functions of the normal: a
    // support-function derivative is bounded by the size, a radius of
    // curvature changes by at most 3 (size/thin)^3 relative per radian.
    let k = |s: &Shape| 3.0 * (s.size() / s.thin()).powi(3);
    let (ki, kj) = (k(&r.i), k(&r.j));
    let rel = |a: f64, b: f64| (a - b).abs() / b;
    prop_assert!(
        rel(got.curvature_radius_i, want.curvature_radius_i) <= 1e-12 + ki.max(kj) * tol_n
            && rel(got.curvature_radius_j, want.curvature_radius_j) <= 1e-12 + ki.max(kj) * tol_n,
        "{}: radii differ: {:?} vs {:?}",
        what,
        got,
        want
    );
    let scale = r.i.size() + r.j.size() + (r.j.c - r.i.c).length();
    let d_overlap = (got.overlap - want.overlap).abs();
    prop_assert!(
        d_overlap <= tol + scale * tol_n,
        "{}: overlap differs by {:e}: {:?} vs {:?}",
        what,
        d_overlap,
        got,
        want
    );
    Ok(())
}

/// Tolerances `(positions, unit vectors)` for comparing two results of the
/// pair of `r`, whose coordinates are rounded to within `ro` (both
/// configurations together).
///
/// - Lens: each result's points are within `point_error` of the truth, its
///   normal within `direction_error`.
/// - Crossing: the same for the corners; the normal is the direction of a
///   diagonal, off by the corners' error over its length.
/// - Contained: the normal is the centre line `c_j - c_i`, off by the
///   round-off of the centres over its length; `P1`, `P2` lie a radius
///   along the tangent from the inner centre.
fn tolerances(r: &Reference, ro: f64) -> (f64, f64) {
    let pe = 2.0 * r.point_error() + ro;
    match r.situation {
        Situation::Lens | Situation::Apart => (pe, 2.0 * r.direction_error() + 1e-14),
        Situation::Crossing => {
            let q: Vec<DVec2> = r.on_i.iter().map(|x| x.p).collect();
            let diagonal = (q[2] - q[0]).length().min((q[3] - q[1]).length());
            (pe, 2.0 * pe / diagonal + 1e-14)
        }
        Situation::IInsideJ | Situation::JInsideI => {
            let e = (r.j.c - r.i.c).length();
            let tol_n = if e > 0.0 { 2.0 * ro / e } else { 0.0 } + 1e-14;
            (ro + tol_n * (r.i.size() + r.j.size()), tol_n)
        }
    }
}

/// A crossing whose diagonal choice is a near tie: either diagonal is a
/// right answer, so the symmetry is not defined there.
fn near_tie(r: &Reference) -> bool {
    if r.situation != Situation::Crossing {
        return false;
    }
    let e = r.j.c - r.i.c;
    let q: Vec<DVec2> = r.on_i.iter().map(|x| x.p).collect();
    let off = |d: DVec2| d.dot(e).abs() / (d.length() * e.length());
    e.length() < 1e-9 * (r.i.size() + r.j.size()) || (off(q[2] - q[0]) - off(q[3] - q[1])).abs() < 1e-6
}

#[test]
fn swapping_i_and_j_gives_the_same_contact_from_the_other_side() {
    let n = cases(3000);
    let contacts = Cell::new(0usize);
    runner(n)
        .run(&prop_oneof![controlled_pair(), random_pair()], |p| {
            let r = Reference::new(&p.i, &p.j);
            if near_tie(&r) {
                return Ok(());
            }
            let (ei, ej) = (p.i.ellipse(), p.j.ellipse());
            for method in METHODS {
                let c = ellipse_ellipse(&ei, &ej, method, None);
                let s = ellipse_ellipse(&ej, &ei, method, None);
                let (c, s) = match (c, s) {
                    (None, None) => continue,
                    (Some(c), Some(s)) => (c, s),
                    _ => return Err(TestCaseError::fail(format!("{method:?}: i-j {c:?}, j-i {s:?}"))),
                };
                let (tol, tol_n) = tolerances(&r, roundoff(&p.i, &p.j));
                close(&s, &c.swapped(), tol, tol_n, &r, &format!("{method:?} swapped"))?;
                contacts.set(contacts.get() + 1);
            }
            Ok(())
        })
        .unwrap();
    eprintln!("swap symmetry: {n} cases, {} contacts compared", contacts.get());
    assert!(contacts.get() >= n as usize / 2);
}

#[test]
fn a_rigid_motion_of_the_pair_moves_the_contact() {
    let n = cases(3000);
    let contacts = Cell::new(0usize);
    let motion = (0.0..TAU, (-50.0f64..50.0, -50.0f64..50.0));
    runner(n)
        .run(
            &(prop_oneof![controlled_pair(), random_pair()], motion),
            |(p, (angle, (x, y)))| {
                let r = Reference::new(&p.i, &p.j);
                // Coincident centres of a contained pair give a normal
                // signed to point up, by definition not turned with the
                // pair.
                let coincident = (p.j.c - p.i.c).length() <= 1e-12 * (p.i.size() + p.j.size());
                if near_tie(&r) || (coincident && matches!(r.situation, Situation::IInsideJ | Situation::JInsideI)) {
                    return Ok(());
                }
                let shift = DVec2::new(x, y) * p.i.size();
                let (mi, mj) = (p.i.moved(angle, shift), p.j.moved(angle, shift));
                // The moved pair has its own coordinates to round.
                let ro = roundoff(&p.i, &p.j) + roundoff(&mi, &mj);
                for method in METHODS {
                    let c = ellipse_ellipse(&p.i.ellipse(), &p.j.ellipse(), method, None);
                    let m = ellipse_ellipse(&mi.ellipse(), &mj.ellipse(), method, None);
                    let (c, m) = match (c, m) {
                        (None, None) => continue,
                        (Some(c), Some(m)) => (c, m),
                        _ => return Err(TestCaseError::fail(format!("{method:?}: before {c:?}, moved {m:?}"))),
                    };
                    let place = |v: DVec2| rotate(v, angle) + shift;
                    let want = Contact {
                        p1: place(c.p1),
                        p2: place(c.p2),
                        point: place(c.point),
                        normal: rotate(c.normal, angle),
                        tangent: rotate(c.tangent, angle),
                        lever_i: rotate(c.lever_i, angle),
                        lever_j: rotate(c.lever_j, angle),
                        ..c
                    };
                    let (tol, tol_n) = tolerances(&r, ro);
                    close(&m, &want, tol, tol_n, &r, &format!("{method:?} moved"))?;
                    contacts.set(contacts.get() + 1);
                }
                Ok(())
            },
        )
        .unwrap();
    eprintln!("rigid motion: {n} cases, {} contacts compared", contacts.get());
    assert!(contacts.get() >= n as usize / 2);
}
