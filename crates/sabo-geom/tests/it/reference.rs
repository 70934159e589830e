//! Self-tests of the brute-force reference in `common` that the other test
//! files judge the crate by: it finds known intersection points (two
//! circles, the four corners of a cross of two equal ellipses), tells
//! containment both ways, agrees with the exactly known separation of
//! `place_touching` far below the depths the property tests use, and its
//! eq. 9 gives the known ray distances of two circles.

use crate::common;

use common::{
    Reference, Shape, Situation, cases, min_ray_reference, place_touching, ray_l, rotate, runner, shape_params, unit,
};
use proptest::prelude::*;
use sabo_geom::DVec2;
use std::cell::Cell;
use std::f64::consts::{FRAC_PI_2, TAU};

#[test]
fn circle_intersections_are_found_exactly() {
    runner(cases(500))
        .run(
            &(0.1f64..2.0, 0.1f64..2.0, 0.05f64..0.95, 0.0..TAU, 0.0..TAU, 0.0..TAU),
            |(r1, r2, u, angle, phi1, phi2)| {
                // Centre distance strictly between |r1 - r2| and r1 + r2.
                let d = (r1 - r2).abs() + u * (r1 + r2 - (r1 - r2).abs());
                let n = unit(angle);
                let (i, j) = (Shape::new(DVec2::ZERO, r1, r1, phi1), Shape::new(n * d, r2, r2, phi2));
                let r = Reference::new(&i, &j);
                prop_assert_eq!(r.situation, Situation::Lens);
                let x = (d * d + r1 * r1 - r2 * r2) / (2.0 * d);
                let h = (r1 * r1 - x * x).sqrt();
                let m = n * x;
                let t = DVec2::new(-n.y, n.x);
                let (p1, p2) = r.lens_roots();
                // P1 is where i enters j going counter-clockwise: at -h t.
                for (got, want) in [(p1, m - t * h), (p2, m + t * h)] {
                    let err = (got.p - want).length();
                    prop_assert!(err <= got.error + 1e-14, "{:?} vs {} ({:e})", got, want, err);
                }
                Ok(())
            },
        )
        .unwrap();
}

#[test]
fn the_four_corners_of_a_cross_are_found() {
    // Equal concentric ellipses at right angles meet at (+-k, +-k) in the
    // first one's frame, k = ab / sqrt(a^2 + b^2).
    for (a, b, phi) in [(1.0, 0.1, 0.0), (2.0, 1.5, 0.3), (0.3, 0.1, 2.0), (5.0, 0.5, -1.0)] {
        let c = DVec2::new(0.5, -0.25);
        let i = Shape::new(c, a, b, phi);
        let j = Shape::new(c, a, b, phi + FRAC_PI_2);
        let r = Reference::new(&i, &j);
        assert_eq!(r.situation, Situation::Crossing, "{r:?}");
        let k = a * b / (a * a + b * b).sqrt();
        for s in [
            DVec2::new(k, k),
            DVec2::new(-k, k),
            DVec2::new(-k, -k),
            DVec2::new(k, -k),
        ] {
            let want = c + rotate(s, phi);
            let near = r
                .on_i
                .iter()
                .map(|x| ((x.p - want).length(), x.error))
                .min_by(|x, y| x.0.total_cmp(&y.0))
                .unwrap();
            assert!(near.0 <= near.1 + 1e-14 * a, "{want} missing ({near:?}): {r:?}");
        }
    }
}

#[test]
fn containment_is_told_both_ways() {
    let outer = Shape::new(DVec2::new(1.0, 2.0), 1.0, 0.5, 0.2);
    let inner = Shape::new(DVec2::new(1.1, 2.05), 0.2, 0.1, 1.0);
    assert_eq!(Reference::new(&inner, &outer).situation, Situation::IInsideJ);
    assert_eq!(Reference::new(&outer, &inner).situation, Situation::JInsideI);
    let far = Shape::new(DVec2::new(5.0, 2.0), 0.2, 0.1, 1.0);
    assert_eq!(Reference::new(&outer, &far).situation, Situation::Apart);
}

#[test]
fn the_reference_resolves_separations_far_below_those_tested() {
    // The property tests go down to 1e-9 of b; the reference tells
    // overlap from gap at 1e-11 of b, for every aspect ratio and placement.
    let n = cases(1000);
    let seen = Cell::new(0usize);
    runner(n)
        .run(
            &(
                shape_params(),
                shape_params(),
                0.0..TAU,
                any::<bool>(),
                (-4.0f64..4.0, -4.0f64..4.0),
            ),
            |(si, sj, angle, overlap, (x, y))| {
                let i0 = Shape::new(DVec2::ZERO, si.0, si.1, si.2);
                let j0 = Shape::new(DVec2::ZERO, sj.0, sj.1, sj.2);
                let i = Shape {
                    c: DVec2::new(x, y) * i0.size().max(j0.size()),
                    ..i0
                };
                let b = i.thin().min(j0.thin());
                let depth = if overlap { 1e-11 * b } else { -1e-11 * b };
                let j = place_touching(&i, &j0, unit(angle), depth);
                let r = Reference::new(&i, &j);
                prop_assert_eq!(r.situation != Situation::Apart, overlap, "{:?}", r);
                seen.set(seen.get() + 1);
                Ok(())
            },
        )
        .unwrap();
    assert_eq!(seen.get(), n as usize);
}

#[test]
fn eq_9_gives_the_ray_distances_of_two_circles() {
    // Circle i of radius 1 at the origin, circle j of radius 0.5 at (3, 0).
    let i = Shape::new(DVec2::ZERO, 1.0, 1.0, 0.3);
    let j = Shape::new(DVec2::new(3.0, 0.0), 0.5, 0.5, -1.0);
    // Along the centre line: from (1, 0) to (2.5, 0).
    assert!((ray_l(&i, &j, 0.0) - 1.5).abs() < 1e-15);
    // Away from j: the ray misses it.
    assert_eq!(ray_l(&i, &j, 2.0), f64::INFINITY);
    // A ray from (cos t, sin t) that meets j: the chord formula.
    let t: f64 = 0.1;
    let (a, d) = (DVec2::new(t.cos(), t.sin()), DVec2::new(t.cos(), t.sin()));
    let q = a - j.c;
    let s = -q.dot(d) - (q.dot(d).powi(2) - q.length_squared() + 0.25).sqrt();
    assert!((ray_l(&i, &j, t) - s).abs() < 1e-14);
    // The minimum is on the centre line.
    let (theta, l) = min_ray_reference(&i, &j);
    assert!((l - 1.5).abs() < 1e-14 && theta.sin().abs() < 1e-7, "{theta} {l}");
    // j moved behind i's boundary point: both roots negative, +inf.
    let behind = Shape::new(DVec2::new(-3.0, 0.0), 0.5, 0.5, 0.0);
    assert_eq!(ray_l(&i, &behind, 0.0), f64::INFINITY);
    // i's boundary point inside j: negative, the distance back to j's
    // boundary.
    let over = Shape::new(DVec2::new(1.2, 0.0), 0.5, 0.5, 0.0);
    assert!((ray_l(&i, &over, 0.0) - (-0.3)).abs() < 1e-15);
}
