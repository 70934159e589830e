//! The paper's ray distance `L(theta)` (eq. 9) and its minimum (eqs.
//! 10-11) in `sabo_geom::contact::ellipse_ellipse_ray`, against eq. 9 written out again in
//! `common::ray_reference` (with the `+inf` rules of docs/physics.md section 2)
//! and a dense scan of it (`common::min_ray_reference`):
//!
//! - `ray_distance` and `ray_distance_slope` pointwise (the slope against a
//!   central difference of the reference);
//! - `min_ray_distance`: its value equals the scanned minimum, is evaluated
//!   where it says (`ray_distance(theta_min) == L_min`), is negative
//!   exactly when i's boundary enters j, `+inf` when j lies inside i, and
//!   for a gap at least the gap (a ray from i to j is no shorter than the
//!   distance between the bodies).

use crate::common;

use common::{
    Pair, Reference, Situation, cases, controlled_pair, min_ray_reference, random_pair, ray_l, ray_reference, roundoff,
    runner,
};
use proptest::prelude::*;
use sabo_geom::contact::ellipse_ellipse_ray::{min_ray_distance, ray_distance, ray_distance_slope};
use std::cell::Cell;
use std::f64::consts::TAU;

#[test]
fn ray_distance_equals_eq_9() {
    let n = cases(3000);
    let (compared, slopes) = (Cell::new(0usize), Cell::new(0usize));
    runner(n)
        .run(
            &(
                prop_oneof![controlled_pair(), random_pair()],
                prop::array::uniform8(0.0..TAU),
            ),
            |(p, thetas)| {
                let (ei, ej) = (p.i.ellipse(), p.j.ellipse());
                let scale = p.i.size() + p.j.size();
                for theta in thetas {
                    let (want, rel_disc, s2) = ray_reference(&p.i, &p.j, theta);
                    // Skip rays within round-off of a tangent to j (the
                    // roots' square root amplifies round-off without bound)
                    // or with the far root at A (where the ray's leaving j
                    // through A decides between +inf and a finite value).
                    if rel_disc.abs() < 1e-8 || s2.abs() < 1e-9 * scale {
                        continue;
                    }
                    let got = ray_distance(&ei, &ej, theta);
                    // Relative round-off of the quadratic's coefficients
                    // (1e-14 of the scale), amplified by 1/sqrt(disc/B^2)
                    // in the root.
                    let tol = 1e-13 * (scale + want.abs()) / rel_disc.abs().sqrt().min(1.0);
                    prop_assert!(
                        got == want || (got - want).abs() <= tol,
                        "L({}) = {} , eq. 9 gives {} (tol {:e}): {:?}",
                        theta,
                        got,
                        want,
                        tol,
                        p
                    );
                    compared.set(compared.get() + 1);
                    let (l, dl) = ray_distance_slope(&ei, &ej, theta);
                    prop_assert!(l == got || (l - got).abs() <= 1e-15 * (scale + got.abs()));
                    if !want.is_finite() {
                        prop_assert_eq!(dl, 0.0, "slope where L is infinite");
                        continue;
                    }
                    // Central differences with h = 1e-4 and h/2, Richardson
                    // extrapolated (error O(h^4)); their disagreement bounds
                    // the truncation error, plus round-off 1e-14 scale / h.
                    // Only well inside a smooth stretch: the four
                    // neighbours finite and their rays away from tangency.
                    let h = 1e-4;
                    let around = [-h, h, -0.5 * h, 0.5 * h].map(|dt| ray_reference(&p.i, &p.j, theta + dt));
                    if rel_disc > 1e-2 && around.iter().all(|x| x.0.is_finite() && x.1 > 1e-2) {
                        let fd1 = (around[1].0 - around[0].0) / (2.0 * h);
                        let fd2 = (around[3].0 - around[2].0) / h;
                        let fd = (4.0 * fd2 - fd1) / 3.0;
                        let tol = 1e-7 * (scale + dl.abs()) + (fd2 - fd1).abs() + 1e-14 * scale / h;
                        prop_assert!(
                            (dl - fd).abs() <= tol,
                            "dL/dtheta({}) = {}, difference quotient {} (tol {:e}): {:?}",
                            theta,
                            dl,
                            fd,
                            tol,
                            p
                        );
                        slopes.set(slopes.get() + 1);
                    }
                }
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "ray distance: {n} cases, {} rays compared, {} slopes",
        compared.get(),
        slopes.get()
    );
    assert!(compared.get() >= n as usize);
}

/// Checks `min_ray_distance` on one pair (see the module docs).
fn check_minimum(p: &Pair, r: &Reference) -> Result<(), TestCaseError> {
    let (ei, ej) = (p.i.ellipse(), p.j.ellipse());
    let (theta, l) = min_ray_distance(&ei, &ej, None);
    let (t_ref, l_ref) = min_ray_reference(&p.i, &p.j);
    prop_assert!(!l.is_nan() && !theta.is_nan(), "NaN: {} {}", theta, l);
    prop_assert_eq!(ray_distance(&ei, &ej, theta), l, "not evaluated at theta_min");
    // Its own value is eq. 9 at the angle it reports, or, where the
    // minimum sits on a jump of L (from +inf down to a negative value, where
    // the polar ray leaves j), within a 1e-12 rad step to the finite side.
    let scale = p.i.size() + p.j.size();
    let own = [0.0, -1e-12, 1e-12].map(|dt| ray_l(&p.i, &p.j, theta + dt));
    prop_assert!(
        own.iter().any(|&o| o == l || (o - l).abs() <= 1e-9 * scale),
        "eq. 9 at theta_min gives {:?}, not {}: {:?}",
        own,
        l,
        p
    );
    // i's boundary enters j: a lens, a crossing, or i inside j.
    let enters = matches!(r.situation, Situation::Lens | Situation::Crossing | Situation::IInsideJ);
    prop_assert_eq!(l < 0.0, enters, "L_min = {} for {:?}: {:?}", l, r.situation, p);
    if r.situation == Situation::JInsideI {
        prop_assert_eq!(l, f64::INFINITY);
    }
    if p.depth < 0.0 {
        // A gap of |depth| along a separating line: every ray from i to j
        // crosses it (less the round-off of the coordinates).
        let gap = -p.depth - roundoff(&p.i, &p.j);
        prop_assert!(l >= gap, "L_min = {} below the gap {}", l, -p.depth);
    }
    // The same minimum as the dense scan: to 1e-9 of the size, far above
    // either side's resolution (round-off at a smooth minimum, 1e-12 of the
    // size at a jump) and far below any feature of L.
    prop_assert!(
        l == l_ref || (l - l_ref).abs() <= 1e-9 * scale,
        "L_min = {} at {}, the scan finds {} at {}: {:?}",
        l,
        theta,
        l_ref,
        t_ref,
        p
    );
    Ok(())
}

#[test]
fn min_ray_distance_equals_the_scanned_minimum() {
    let n = cases(2000);
    let counts = Cell::new((0usize, 0usize));
    runner(n)
        .run(&prop_oneof![controlled_pair(), random_pair()], |p| {
            let r = Reference::new(&p.i, &p.j);
            check_minimum(&p, &r)?;
            let (a, b) = counts.get();
            counts.set((a + 1, b + usize::from(r.situation != Situation::Apart)));
            Ok(())
        })
        .unwrap();
    let (all, overlapping) = counts.get();
    eprintln!("min ray distance: {all} cases, {overlapping} overlapping");
    assert_eq!(all, n as usize);
}
