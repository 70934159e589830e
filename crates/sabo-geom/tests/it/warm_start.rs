//! Warm start of the implicit method (`sabo_geom::contact::ellipse_ellipse_implicit::contact` with
//! `Some(prev.warm)`): after a small rigid motion (a DEM step) it gives the
//! cold answer, to the roots' round-off; a wrong or stale warm start (any
//! unit vectors, the two angles swapped, zeros, NaN, another pair's state,
//! two roots of a four-point crossing) still gives the cold answer.

use crate::common;

use common::{Reference, Shape, Situation, cases, controlled_pair, random_pair, roundoff, runner, unit};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sabo_geom::contact::ellipse_ellipse_implicit as implicit;
use sabo_geom::{Contact, DVec2, WarmStart};
use std::cell::Cell;

/// Compares a warm-started contact with the cold one. Both find the same
/// roots of the same function to round-off, so they agree within the sum
/// of the two root error bounds (`common::root_error`, twice the largest of
/// the reference's) plus round-off; the normal within twice the direction
/// bound; the kind, the presence of a contact exactly.
fn same(warm: Option<&Contact>, cold: Option<&Contact>, r: &Reference, what: &str) -> Result<f64, TestCaseError> {
    let (w, c) = match (warm, cold) {
        (None, None) => return Ok(0.0),
        (Some(w), Some(c)) => (w, c),
        _ => return Err(TestCaseError::fail(format!("{what}: warm {warm:?} cold {cold:?}"))),
    };
    prop_assert_eq!(w.kind, c.kind, "{}: warm {:?} cold {:?}", what, w, c);
    let tol = 2.0 * r.point_error() + roundoff(&r.i, &r.j);
    let d = [
        (w.p1 - c.p1).length(),
        (w.p2 - c.p2).length(),
        (w.point - c.point).length(),
    ]
    .into_iter()
    .fold((w.width - c.width).abs(), f64::max);
    prop_assert!(
        d <= tol,
        "{}: differ by {:e} > {:e}: warm {:?} cold {:?}",
        what,
        d,
        tol,
        w,
        c
    );
    let dn = (w.normal - c.normal).length();
    prop_assert!(
        dn <= 2.0 * r.direction_error() + 1e-14,
        "{}: normals differ by {:e}: warm {:?} cold {:?}",
        what,
        dn,
        w,
        c
    );
    Ok(d / r.i.size().max(r.j.size()))
}

/// A small rigid motion of each body: translation up to `step` times its
/// thin axis, rotation up to `step` rad, like one DEM step.
fn nudge(s: &Shape, dx: DVec2, dphi: f64, step: f64) -> Shape {
    Shape {
        c: s.c + dx * step * s.thin(),
        phi: s.phi + dphi * step,
        ..*s
    }
}

#[test]
fn warm_start_after_a_small_motion_equals_cold() {
    let n = cases(3000);
    let (lenses, kept, largest) = (Cell::new(0usize), Cell::new(0usize), Cell::new(0.0f64));
    let motion = (
        (-1.0f64..1.0, -1.0f64..1.0),
        -1.0f64..1.0,
        (-1.0f64..1.0, -1.0f64..1.0),
        -1.0f64..1.0,
        -6.0f64..-2.0,
    );
    runner(n)
        .run(
            &(prop_oneof![controlled_pair(), random_pair()], motion),
            |(p, (dxi, dpi, dxj, dpj, log_step))| {
                let Some(prev) = implicit::contact(&p.i.ellipse(), &p.j.ellipse(), None) else {
                    return Ok(());
                };
                // Only a lens carries a warm start; the others must ignore it.
                let step = 10f64.powf(log_step);
                let i = nudge(&p.i, DVec2::from(dxi), dpi, step);
                let j = nudge(&p.j, DVec2::from(dxj), dpj, step);
                let r = Reference::new(&i, &j);
                let (ei, ej) = (i.ellipse(), j.ellipse());
                let cold = implicit::contact(&ei, &ej, None);
                let warm = implicit::contact(&ei, &ej, Some(prev.warm));
                let d = same(warm.as_ref(), cold.as_ref(), &r, "after a step")?;
                if prev.kind == sabo_geom::ContactKind::Lens {
                    lenses.set(lenses.get() + 1);
                    kept.set(kept.get() + usize::from(r.situation == Situation::Lens));
                }
                largest.set(largest.get().max(d));
                Ok(())
            },
        )
        .unwrap();
    eprintln!(
        "warm start after a step: {n} cases, {} lenses warm-started, {} still lenses, largest warm-cold difference {:e} of a",
        lenses.get(),
        kept.get(),
        largest.get()
    );
    assert!(lenses.get() * 3 >= n as usize, "too few lenses: {}", lenses.get());
}

#[test]
fn wrong_warm_starts_give_the_cold_answer() {
    let n = cases(3000);
    let crossings = Cell::new(0usize);
    let bad = (
        0.0..std::f64::consts::TAU,
        0.0..std::f64::consts::TAU,
        controlled_pair(),
    );
    runner(n)
        .run(&(random_pair(), bad), |(p, (t1, t2, other))| {
            let r = Reference::new(&p.i, &p.j);
            let (ei, ej) = (p.i.ellipse(), p.j.ellipse());
            let cold = implicit::contact(&ei, &ej, None);
            let stale = implicit::contact(&other.i.ellipse(), &other.j.ellipse(), None)
                .map(|c| c.warm)
                .unwrap_or_default();
            let mut starts = vec![
                (
                    "random",
                    WarmStart {
                        p1: unit(t1),
                        p2: unit(t2),
                    },
                ),
                ("default zeros", WarmStart::default()),
                (
                    "NaN",
                    WarmStart {
                        p1: DVec2::NAN,
                        p2: DVec2::NAN,
                    },
                ),
                (
                    "huge",
                    WarmStart {
                        p1: DVec2::splat(1e300),
                        p2: DVec2::new(-1e300, 3.0),
                    },
                ),
                ("another pair's", stale),
            ];
            if let Some(c) = cold {
                starts.push((
                    "swapped",
                    WarmStart {
                        p1: c.warm.p2,
                        p2: c.warm.p1,
                    },
                ));
            }
            // Each arc of a crossing that lies inside j, as if the pair had
            // been a lens there: the two other roots must not be missed.
            if r.situation == Situation::Crossing {
                crossings.set(crossings.get() + 1);
                for k in 0..4 {
                    let (a, b) = (r.on_i[k], r.on_i[(k + 1) % 4]);
                    if a.entering && !b.entering {
                        starts.push((
                            "two roots of a crossing",
                            WarmStart {
                                p1: unit(a.t),
                                p2: unit(b.t),
                            },
                        ));
                    }
                }
            }
            for (what, w) in starts {
                let warm = implicit::contact(&ei, &ej, Some(w));
                same(warm.as_ref(), cold.as_ref(), &r, what)?;
            }
            Ok(())
        })
        .unwrap();
    eprintln!("wrong warm starts: {n} cases, {} crossings", crossings.get());
    assert!(
        crossings.get() * 20 >= n as usize,
        "too few crossings: {}",
        crossings.get()
    );
}
