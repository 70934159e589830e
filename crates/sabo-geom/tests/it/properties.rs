//! Property tests of ellipse-ellipse contact against the brute-force
//! reference of `common` (a dense scan of both boundaries, bisected to
//! round-off), for both methods through `sabo_geom::ellipse_ellipse`.
//!
//! - `controlled_separation`: pairs placed touching with a chosen common
//!   normal, then moved apart or together by a chosen signed depth, from
//!   far apart through grazing (1e-9 of b either side) to deep (30% of b);
//!   aspect ratios 1 to 10, exact circles, `a < b` too, all orientations,
//!   sizes over three decades (`common::controlled_pair`). The true answer
//!   (overlap or not) is known exactly from the construction; the reference
//!   must agree with it, and each method with both.
//! - `random_placement`: centres anywhere within reach, including
//!   coincident ones, so that containment and four-point crossings occur
//!   (`common::random_pair`).
//!
//! Both check every field of the result (`common::check_against_reference`).
//! Case counts and the errors seen are printed (`cargo test -- --nocapture`).

use crate::common;

use common::{
    DEPTHS, Measured, Pair, Reference, Situation, cases, check_against_reference, controlled_pair,
    overlap_guaranteed_below, random_pair, runner,
};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use sabo_geom::{ContactMethod, ellipse_ellipse};
use std::cell::RefCell;
use std::collections::BTreeMap;

const METHODS: [ContactMethod; 2] = [ContactMethod::Implicit, ContactMethod::PaperRay];

/// Overlaps above this fraction of `b` must give intersection points within
/// [`POINT_TOLERANCE`] of the larger semi-major axis (the demand).
/// Below it the conditioning bound of `common::root_error` applies, which
/// every lens is checked against: `2 a eps_g / |g'(root)|`, growing like
/// `overlap^(-1/2)` (its largest value at each depth is printed).
const WELL_CONDITIONED_DEPTH: f64 = 1e-6;
/// See [`WELL_CONDITIONED_DEPTH`].
const POINT_TOLERANCE: f64 = 1e-9;

#[derive(Default, Debug)]
struct Stats {
    cases: usize,
    by_class: BTreeMap<&'static str, usize>,
    situations: BTreeMap<String, usize>,
    /// Largest point error over the larger semi-major axis, at depths above
    /// [`WELL_CONDITIONED_DEPTH`].
    well_conditioned_error: f64,
    /// Largest point error over its conditioning bound, all lenses.
    bound_ratio: f64,
    /// Largest point error over the larger semi-major axis at depths 1e-9
    /// .. 1e-8 of b.
    error_at_1e_9: f64,
    /// Largest conditioning bound over the larger semi-major axis at depths
    /// 1e-9 .. 1e-8 of b, and 1e-6 .. 1e-5 of b.
    bound_at_1e_9: f64,
    bound_at_1e_6: f64,
}

impl Stats {
    fn record(&mut self, p: &Pair, r: &Reference, m: &[Measured]) {
        self.cases += 1;
        *self.by_class.entry(p.class_name()).or_default() += 1;
        *self.situations.entry(format!("{:?}", r.situation)).or_default() += 1;
        for x in m {
            self.bound_ratio = self.bound_ratio.max(x.bound_ratio);
        }
        let a = p.i.size().max(p.j.size());
        if r.situation == Situation::Lens {
            let bound = r.point_error() / a;
            if p.depth < 1e-8 * p.b {
                self.bound_at_1e_9 = self.bound_at_1e_9.max(bound);
                for x in m {
                    self.error_at_1e_9 = self.error_at_1e_9.max(x.point_error / a);
                }
            } else if (WELL_CONDITIONED_DEPTH * p.b..1e-5 * p.b).contains(&p.depth) {
                self.bound_at_1e_6 = self.bound_at_1e_6.max(bound);
            }
        }
        if p.depth > WELL_CONDITIONED_DEPTH * p.b {
            for x in m {
                self.well_conditioned_error = self.well_conditioned_error.max(x.point_error / a);
            }
        }
    }
}

fn fail(s: String) -> TestCaseError {
    TestCaseError::fail(s)
}

#[test]
fn controlled_separation() {
    let n = cases(5000);
    let stats = RefCell::new(Stats::default());
    runner(n)
        .run(&controlled_pair(), |p| {
            let (i, j, depth) = (p.i, p.j, p.depth);
            // The construction overlaps for 0 < depth < 2 r_min (see
            // `place_touching`); 0.3 b is below it for aspect ratios <= 10.
            prop_assert!(depth < overlap_guaranteed_below(&i, &j));
            let r = Reference::new(&i, &j);
            prop_assert_eq!(
                r.situation != Situation::Apart,
                depth > 0.0,
                "reference disagrees with the construction (depth {:e}): {:?}",
                depth,
                r
            );
            prop_assert!(
                matches!(r.situation, Situation::Apart | Situation::Lens),
                "shallower than the bodies are thin, only lenses: {:?}",
                r
            );
            let (ei, ej) = (i.ellipse(), j.ellipse());
            let mut measured = Vec::new();
            for method in METHODS {
                let c = ellipse_ellipse(&ei, &ej, method, None);
                prop_assert_eq!(
                    c.is_some(),
                    depth > 0.0,
                    "{:?} depth {:e}: {:?} {:?}",
                    method,
                    depth,
                    c,
                    r
                );
                let m = check_against_reference(c.as_ref(), &r).map_err(|e| fail(format!("{method:?}: {e}")))?;
                if depth > WELL_CONDITIONED_DEPTH * p.b {
                    let rel = m.point_error / i.size().max(j.size());
                    prop_assert!(
                        rel <= POINT_TOLERANCE,
                        "{:?}: points off by {:e} of a at depth {:e} b: {:?} {:?}",
                        method,
                        rel,
                        depth / p.b,
                        c,
                        r
                    );
                }
                measured.push(m);
            }
            stats.borrow_mut().record(&p, &r, &measured);
            Ok(())
        })
        .unwrap();
    let st = stats.into_inner();
    eprintln!("controlled_separation, both methods: {st:#?}");
    // Not vacuous: every class was drawn often.
    assert_eq!(st.cases, n as usize);
    for (name, _) in DEPTHS {
        assert!(
            st.by_class.get(name).copied().unwrap_or(0) * 12 >= st.cases,
            "{name}: {st:?}"
        );
    }
}

#[test]
fn random_placement() {
    let n = cases(5000);
    let stats = RefCell::new(Stats::default());
    runner(n)
        .run(&random_pair(), |p| {
            let r = Reference::new(&p.i, &p.j);
            let (ei, ej) = (p.i.ellipse(), p.j.ellipse());
            let mut measured = Vec::new();
            for method in METHODS {
                let c = ellipse_ellipse(&ei, &ej, method, None);
                measured.push(check_against_reference(c.as_ref(), &r).map_err(|e| fail(format!("{method:?}: {e}")))?);
            }
            stats.borrow_mut().record(&p, &r, &measured);
            Ok(())
        })
        .unwrap();
    let st = stats.into_inner();
    eprintln!("random_placement, both methods: {st:#?}");
    assert_eq!(st.cases, n as usize);
    // Every situation occurs often enough to be tested.
    for kind in ["Apart", "Lens", "Crossing", "IInsideJ", "JInsideI"] {
        assert!(
            st.situations.get(kind).copied().unwrap_or(0) * 100 >= st.cases,
            "{kind}: {st:?}"
        );
    }
}

/// The dispatcher's cheap separation test (the bodies' support lines across
/// the centre line) must never change an answer: on every pair of either
/// strategy, `ellipse_ellipse` without a warm start gives bitwise the
/// implicit method's own answer. The controlled pairs include gaps and
/// overlaps of 1e-9 of b, where a test with a wrong sign or margin would
/// reject a touching pair. Circle pairs take the closed form instead and
/// are left out.
#[test]
fn the_separation_test_changes_no_answer() {
    let n = cases(5000);
    let counts = RefCell::new([0usize; 2]);
    let check = |p: Pair| {
        let (ei, ej) = (p.i.ellipse(), p.j.ellipse());
        if ei.is_circle() && ej.is_circle() {
            return Ok(());
        }
        let got = ellipse_ellipse(&ei, &ej, ContactMethod::Implicit, None);
        let reach = ei.bounding_radius() + ej.bounding_radius();
        if (ej.center - ei.center).length_squared() < reach * reach {
            let want = sabo_geom::contact::ellipse_ellipse_implicit::contact(&ei, &ej, None);
            prop_assert_eq!(got, want, "{:?}", p);
            counts.borrow_mut()[usize::from(want.is_some())] += 1;
        }
        Ok(())
    };
    runner(n).run(&controlled_pair(), check).unwrap();
    runner(n).run(&random_pair(), check).unwrap();
    let [apart, touching] = counts.into_inner();
    eprintln!("the_separation_test_changes_no_answer: {apart} apart and {touching} touching within reach");
    // Not vacuous: both answers occur often within reach (where the test
    // acts), the near gaps among them.
    assert!(
        apart * 10 >= n as usize && touching * 10 >= n as usize,
        "{apart} {touching}"
    );
}
