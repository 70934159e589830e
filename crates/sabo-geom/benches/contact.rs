//! Contact-kernel benchmarks: nanoseconds per query of every contact path.
//!
//! Run with `cargo bench -p sabo-geom` (or `cargo xtask bench`); a single
//! group with e.g. `cargo bench -p sabo-geom -- ellipse_warm`. Each
//! criterion iteration is ONE query, so the reported time is the time per
//! query; the iterations cycle through a fixed set of [`PAIRS`] pairs
//! generated deterministically (xorshift64*, fixed seeds), so runs compare.
//!
//! The pairs look like a dense DEM packing: random sizes (+-20 %) and
//! orientations, each pair overlapping by 0.1 %-5 % of the smaller `b`
//! along a random direction (found by bisection on the touching distance,
//! with a dense-sampling oracle independent of the kernel under test).
//!
//! Groups (the goals are for a 2-core x86-64 machine):
//! - `circle`: two circles by [`circle_circle`] and by [`ellipse_ellipse`]
//!   (goal < 20 ns).
//! - `ellipse_cold/{1.5,2,5}`: overlapping ellipses of that aspect ratio
//!   `a/b`, default method, no warm start (goal < 150 ns).
//! - `ellipse_warm/{1.5,2,5}`: the same pairs one DEM step later (a small
//!   rigid motion of both bodies), warm-started with the previous step's
//!   [`Contact::warm`] (goal < 100 ns).
//! - `ellipse_miss/2`: pairs inside each other's bounding circle that do
//!   not touch (a neighbour-list candidate that is no contact): the full
//!   cold path ending in `None`.
//! - `paper_ray_cold/{1.5,2,5}`: the same cold pairs by
//!   [`ContactMethod::PaperRay`], the paper's reference method.
//! - `wall`: an ellipse of aspect 2 against a wall segment.
//! - `reject`: far pairs, rejected by the bounding circles (goal < 2 ns).
//! - `ellipse_hard_cold/mix`: [`PAIRS`] pairs that are hard for the
//!   ellipse-ellipse contact ([`hard_mix`]: X-crossings, near-aligned equal
//!   ellipses, grazing pairs, aspect ratios up to 10), default method, no
//!   warm start (issue 18's goal: <= 150 ns per pair). `cargo xtask bench`
//!   reports its median as the row "kernel, hard mix (cold)";
//!   `ellipse_hard_cold/{crossing,aligned,grazing,aspect}`: each kind of the
//!   mix alone.
//! - `ellipse_hard_warm/{mix,crossing,...}`: the same pairs warm-started
//!   with the [`Contact::warm`] of the pair one small DEM step earlier.
//! - `harness`: the benchmark loop alone (a query that reads one field),
//!   the overhead included in every time above.

use std::f64::consts::TAU;
use std::hint::black_box;
use std::sync::OnceLock;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use sabo_geom::{
    Contact, ContactKind, ContactMethod, DVec2, Ellipse, Wall, WarmStart, circle_circle, ellipse_ellipse, ellipse_wall,
};

/// Number of pairs each benchmark cycles through.
const PAIRS: usize = 256;
/// The aspect ratios `a/b` benchmarked.
const ASPECTS: [f64; 3] = [1.5, 2.0, 5.0];

/// xorshift64* (Vigna): tiny, deterministic, good enough for test data.
struct Rng(u64);

impl Rng {
    fn new(seed: u64) -> Self {
        Self(seed.wrapping_mul(0x9E37_79B9_7F4A_7C15) | 1)
    }

    /// Uniform in `[0, 1)`.
    fn f64(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[lo, hi)`.
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f64()
    }

    /// A uniformly random unit vector.
    fn unit(&mut self) -> DVec2 {
        let (s, c) = (TAU * self.f64()).sin_cos();
        DVec2::new(c, s)
    }

    /// A random ellipse of aspect `aspect` at `center`, `b` in `[0.8, 1.2)`.
    fn ellipse(&mut self, center: DVec2, aspect: f64) -> Ellipse {
        let b = self.range(0.8, 1.2);
        Ellipse::new(center, aspect * b, b, TAU * self.f64())
    }
}

/// True when the boundaries of `i` and `j` overlap, by dense sampling of
/// j's implicit function along i's boundary (or one centre inside the
/// other): the benchmark's oracle, independent of the kernel.
fn overlaps(i: &Ellipse, j: &Ellipse) -> bool {
    static SAMPLES: OnceLock<Vec<DVec2>> = OnceLock::new();
    let samples = SAMPLES.get_or_init(|| {
        const N: usize = 2048;
        (0..N)
            .map(|k| {
                let (s, c) = (TAU * k as f64 / N as f64).sin_cos();
                DVec2::new(c, s)
            })
            .collect()
    });
    j.contains(i.center) || i.contains(j.center) || samples.iter().any(|&u| j.implicit(i.point_at_param(u)) < 0.0)
}

/// The centre distance along the unit vector `n` at which `j` (translated
/// from `i.center` along `n`) just touches `i`, by bisection.
fn touching_distance(i: &Ellipse, j: &Ellipse, n: DVec2) -> f64 {
    let at = |d: f64| Ellipse {
        center: i.center + n * d,
        ..*j
    };
    let (mut lo, mut hi) = (0.0, i.bounding_radius() + j.bounding_radius());
    for _ in 0..40 {
        let mid = 0.5 * (lo + hi);
        if overlaps(i, &at(mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// A pair overlapping by `depth` times the smaller `b` along a random
/// direction (or, for a negative `depth`, separated by that gap).
fn pair(rng: &mut Rng, aspect: f64, depth: f64) -> (Ellipse, Ellipse) {
    let center = DVec2::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
    let i = rng.ellipse(center, aspect);
    let j = rng.ellipse(center, aspect);
    let n = rng.unit();
    let d = touching_distance(&i, &j, n) - depth * i.b.min(j.b);
    (
        i,
        Ellipse {
            center: center + n * d,
            ..j
        },
    )
}

/// The pair after one small rigid motion of each body, as in one DEM step:
/// a translation of up to `2e-4 b` and a rotation of up to `2e-4` rad.
fn step(rng: &mut Rng, e: &Ellipse) -> Ellipse {
    let (s, c) = rng.range(-2e-4, 2e-4).sin_cos();
    let axis = DVec2::new(e.axis.x * c - e.axis.y * s, e.axis.x * s + e.axis.y * c);
    Ellipse::with_axis(e.center + rng.unit() * (rng.range(0.0, 2e-4) * e.b), e.a, e.b, axis)
}

/// [`PAIRS`] overlapping pairs of aspect `aspect`, each moved by one step,
/// with the warm-start state of the step before the motion. Only pairs
/// whose contact is a lens both before and after are kept.
fn overlapping_pairs(seed: u64, aspect: f64) -> Vec<(Ellipse, Ellipse, WarmStart)> {
    let mut rng = Rng::new(seed);
    let mut out = Vec::with_capacity(PAIRS);
    while out.len() < PAIRS {
        let depth = rng.range(1e-3, 5e-2);
        let (i0, j0) = pair(&mut rng, aspect, depth);
        let Some(c0) = ellipse_ellipse(&i0, &j0, ContactMethod::Implicit, None) else {
            continue;
        };
        let (i1, j1) = (step(&mut rng, &i0), step(&mut rng, &j0));
        let is_lens = |c: Option<Contact>| c.is_some_and(|c| c.kind == ContactKind::Lens);
        if c0.kind == ContactKind::Lens && is_lens(ellipse_ellipse(&i1, &j1, ContactMethod::Implicit, None)) {
            out.push((i1, j1, c0.warm));
        }
    }
    out
}

/// The minimum of j's implicit function along i's boundary: negative
/// exactly when the boundaries overlap (or i lies inside j). Dense sampling,
/// then a golden-section refinement around the lowest sample, so that it
/// resolves overlaps far below the sampling's spacing (the grazing pairs
/// of [`hard_mix`], down to `1e-9 b`). Independent of the kernel.
fn min_implicit(i: &Ellipse, j: &Ellipse) -> f64 {
    const N: usize = 1024;
    let f = |t: f64| {
        let (s, c) = t.sin_cos();
        j.implicit(i.point_at_param(DVec2::new(c, s)))
    };
    let step = TAU / N as f64;
    let best = (0..N)
        .map(|k| k as f64 * step)
        .min_by(|&x, &y| f(x).total_cmp(&f(y)))
        .expect("N > 0");
    // The lowest sample's basin is bracketed by its neighbours.
    let (mut lo, mut hi) = (best - step, best + step);
    let g = 0.5 * (5f64.sqrt() - 1.0);
    let (mut x1, mut x2) = (hi - g * (hi - lo), lo + g * (hi - lo));
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..80 {
        if f1 < f2 {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - g * (hi - lo);
            f1 = f(x1);
        } else {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + g * (hi - lo);
            f2 = f(x2);
        }
    }
    f1.min(f2).min(f(best))
}

/// The centre distance along the unit vector `n` at which `j` (its centre
/// moved to `i.center + d n`) just touches `i`, by bisection on
/// [`min_implicit`] from `d = 0` (overlapping) outwards: exact to round-off.
fn touching_distance_exact(i: &Ellipse, j: &Ellipse, n: DVec2) -> f64 {
    let at = |d: f64| Ellipse {
        center: i.center + n * d,
        ..*j
    };
    let (mut lo, mut hi) = (0.0, i.bounding_radius() + j.bounding_radius());
    for _ in 0..64 {
        let mid = 0.5 * (lo + hi);
        if min_implicit(i, &at(mid)) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    lo
}

/// `j` moved along `n` from `i`'s centre to overlap `i` by `depth` times
/// the smaller `b` (measured along `n`, from the exact touching distance).
fn placed(i: &Ellipse, j: &Ellipse, n: DVec2, depth: f64) -> Ellipse {
    let d = touching_distance_exact(i, j, n) - depth * i.b.min(j.b);
    Ellipse {
        center: i.center + n * d,
        ..*j
    }
}

/// One pair of [`hard_mix`]: its kind (a name of [`HARD_KINDS`]), the two
/// bodies and the warm start of one step earlier.
type HardPair = (&'static str, Ellipse, Ellipse, WarmStart);

/// The kinds of [`hard_mix`], in the order they are generated.
const HARD_KINDS: [&str; 4] = ["crossing", "aligned", "grazing", "aspect"];

/// [`PAIRS`] pairs that are hard for the ellipse-ellipse contact, a
/// quarter of each kind, shuffled (fixed seed) so the kinds interleave:
///
/// - X-crossings: two equal ellipses of aspect 2-4 crossed at 60-90
///   degrees, centres within `0.3 b`: deep overlap, mostly four
///   intersection points ([`ContactKind::Crossing`]);
/// - near-aligned equal ellipses (aspect 1.5-5, angle difference 0-2
///   degrees), half side by side (along the minor axis, a long flat lens)
///   and half end to end (along the major axis), overlapping by 0.1 %-5 %
///   of `b`;
/// - grazing pairs: random sizes, orientations and aspects 1.5-5,
///   overlapping by `1e-9`-`1e-4` of `b` (log-uniform) along a random
///   direction;
/// - a spread of aspect ratios: each body's aspect log-uniform in 1-10,
///   random orientations, overlapping by 0.1 %-5 % of the smaller `b`.
///
/// Each entry also holds the warm-start state of the same pair one small
/// DEM step earlier ([`step`] applied to both bodies, retried until that
/// earlier pose overlaps too). Panics unless every pair overlaps by
/// [`ellipse_ellipse`] with the default method, cold and warm, so the
/// benchmark never measures a miss.
fn hard_mix(seed: u64) -> Vec<HardPair> {
    let mut rng = Rng::new(seed);
    let mut pairs = Vec::with_capacity(PAIRS);
    for k in 0..PAIRS {
        let center = DVec2::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
        let (i, j) = match k % 4 {
            0 => {
                let (b, phi) = (rng.range(0.8, 1.2), TAU * rng.f64());
                let a = rng.range(2.0, 4.0) * b;
                let cross = rng.range(60.0, 90.0).to_radians();
                let i = Ellipse::new(center, a, b, phi);
                let off = rng.unit() * (rng.range(0.0, 0.3) * b);
                (i, Ellipse::new(center + off, a, b, phi + cross))
            }
            1 => {
                let (b, phi) = (rng.range(0.8, 1.2), TAU * rng.f64());
                let a = rng.range(1.5, 5.0) * b;
                let twist = rng.range(-2.0, 2.0).to_radians();
                let i = Ellipse::new(center, a, b, phi);
                let j = Ellipse::new(center, a, b, phi + twist);
                // Side by side for even k / 4, end to end for odd.
                let n = if (k / 4) % 2 == 0 { i.minor_axis() } else { i.axis };
                let n = if rng.f64() < 0.5 { n } else { -n };
                let j = placed(&i, &j, n, rng.range(1e-3, 5e-2));
                (i, j)
            }
            2 => {
                let (ai, aj) = (rng.range(1.5, 5.0), rng.range(1.5, 5.0));
                let i = rng.ellipse(center, ai);
                let j = rng.ellipse(center, aj);
                let depth = 10f64.powf(rng.range(-9.0, -4.0));
                let n = rng.unit();
                let j = placed(&i, &j, n, depth);
                (i, j)
            }
            _ => {
                let (ai, aj) = (10f64.powf(rng.f64()), 10f64.powf(rng.f64()));
                let i = rng.ellipse(center, ai);
                let j = rng.ellipse(center, aj);
                let n = rng.unit();
                let j = placed(&i, &j, n, rng.range(1e-3, 5e-2));
                (i, j)
            }
        };
        assert!(
            min_implicit(&i, &j) < 0.0 || i.contains(j.center),
            "hard mix pair {k} does not overlap by the oracle: {i:?} {j:?}"
        );
        assert!(
            ellipse_ellipse(&i, &j, ContactMethod::default(), None).is_some(),
            "hard mix pair {k} overlaps but the kernel finds no contact: {i:?} {j:?}"
        );
        // The same pair one DEM step earlier, for the warm start.
        let warm = (0..1000)
            .find_map(|_| {
                let (i0, j0) = (step(&mut rng, &i), step(&mut rng, &j));
                ellipse_ellipse(&i0, &j0, ContactMethod::default(), None).map(|c| c.warm)
            })
            .unwrap_or_else(|| panic!("hard mix pair {k}: no overlapping pose one step earlier"));
        assert!(
            ellipse_ellipse(&i, &j, ContactMethod::default(), Some(warm)).is_some(),
            "hard mix pair {k}: no contact when warm-started"
        );
        pairs.push((HARD_KINDS[k % 4], i, j, warm));
    }
    // Fisher-Yates, fixed seed: the kinds interleave irregularly.
    for k in (1..pairs.len()).rev() {
        let m = ((k + 1) as f64 * rng.f64()) as usize;
        pairs.swap(k, m.min(k));
    }
    pairs
}

/// Runs `query` on the `k`-th element of `items`, cycling through them.
fn cycle<T, R>(b: &mut criterion::Bencher<'_>, items: &[T], mut query: impl FnMut(&T) -> R) {
    let mask = items.len() - 1;
    assert!(items.len().is_power_of_two());
    let mut k = 0usize;
    // `move`: `k` lives in the closure, whose address does not escape, so
    // it stays in a register across the `black_box`es.
    b.iter(move || {
        k = (k + 1) & mask;
        // Keep the result by reference: all of it must be computed and
        // stored, but it is not copied again (a `Contact` is 200 bytes,
        // whose copy into criterion's `black_box` would cost more than a
        // rejection).
        let r = query(black_box(&items[k]));
        black_box(&r);
    });
}

fn circles(c: &mut Criterion) {
    let mut rng = Rng::new(1);
    let pairs: Vec<_> = (0..PAIRS)
        .map(|_| {
            let (ri, rj) = (rng.range(0.8, 1.2), rng.range(0.8, 1.2));
            let ci = DVec2::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
            let cj = ci + rng.unit() * (ri + rj - rng.range(1e-3, 5e-2) * ri.min(rj));
            (Ellipse::circle(ci, ri), Ellipse::circle(cj, rj))
        })
        .collect();
    assert!(
        pairs
            .iter()
            .all(|(i, j)| circle_circle(i.center, i.a, j.center, j.a).is_some())
    );
    let mut g = c.benchmark_group("circle");
    g.bench_function("circle_circle", |b| {
        cycle(b, &pairs, |(i, j)| circle_circle(i.center, i.a, j.center, j.a))
    });
    g.bench_function("ellipse_ellipse", |b| {
        cycle(b, &pairs, |(i, j)| ellipse_ellipse(i, j, ContactMethod::Implicit, None))
    });
    g.finish();
}

fn ellipses(c: &mut Criterion) {
    let sets: Vec<_> = ASPECTS
        .iter()
        .enumerate()
        .map(|(k, &aspect)| (aspect, overlapping_pairs(10 + k as u64, aspect)))
        .collect();
    let mut g = c.benchmark_group("ellipse_cold");
    for (aspect, pairs) in &sets {
        g.bench_with_input(BenchmarkId::from_parameter(aspect), pairs, |b, pairs| {
            cycle(b, pairs, |(i, j, _)| {
                ellipse_ellipse(i, j, ContactMethod::Implicit, None)
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("ellipse_warm");
    for (aspect, pairs) in &sets {
        g.bench_with_input(BenchmarkId::from_parameter(aspect), pairs, |b, pairs| {
            cycle(b, pairs, |(i, j, w)| {
                ellipse_ellipse(i, j, ContactMethod::Implicit, Some(*w))
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("paper_ray_cold");
    for (aspect, pairs) in &sets {
        g.bench_with_input(BenchmarkId::from_parameter(aspect), pairs, |b, pairs| {
            cycle(b, pairs, |(i, j, _)| {
                ellipse_ellipse(i, j, ContactMethod::PaperRay, None)
            })
        });
    }
    g.finish();

    // Near misses: gaps of 0.1 %-5 % of b, inside the bounding circles.
    let mut rng = Rng::new(20);
    let mut misses = Vec::with_capacity(PAIRS);
    while misses.len() < PAIRS {
        let depth = -rng.range(1e-3, 5e-2);
        let (i, j) = pair(&mut rng, 2.0, depth);
        let reach = i.bounding_radius() + j.bounding_radius();
        if (j.center - i.center).length() < reach && ellipse_ellipse(&i, &j, ContactMethod::Implicit, None).is_none() {
            misses.push((i, j));
        }
    }
    let mut g = c.benchmark_group("ellipse_miss");
    g.bench_with_input(BenchmarkId::from_parameter(2.0), &misses, |b, pairs| {
        cycle(b, pairs, |(i, j)| ellipse_ellipse(i, j, ContactMethod::Implicit, None))
    });
    g.finish();
}

fn hard(c: &mut Criterion) {
    let pairs = hard_mix(50);
    // The mix, then each kind alone (a quarter of the pairs each).
    let mut sets = vec![("mix", pairs.clone())];
    for kind in HARD_KINDS {
        sets.push((kind, pairs.iter().filter(|p| p.0 == kind).copied().collect()));
    }
    let mut g = c.benchmark_group("ellipse_hard_cold");
    for (name, set) in &sets {
        g.bench_with_input(BenchmarkId::from_parameter(name), set, |b, set| {
            cycle(b, set, |(_, i, j, _)| {
                ellipse_ellipse(i, j, ContactMethod::default(), None)
            })
        });
    }
    g.finish();
    let mut g = c.benchmark_group("ellipse_hard_warm");
    for (name, set) in &sets {
        g.bench_with_input(BenchmarkId::from_parameter(name), set, |b, set| {
            cycle(b, set, |(_, i, j, w)| {
                ellipse_ellipse(i, j, ContactMethod::default(), Some(*w))
            })
        });
    }
    g.finish();
}

fn walls(c: &mut Criterion) {
    let mut rng = Rng::new(30);
    let pairs: Vec<_> = (0..PAIRS)
        .map(|_| {
            let start = DVec2::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
            let dir = rng.unit();
            let wall = Wall::new(start, start + dir * 100.0).expect("non-degenerate wall");
            let e = rng.ellipse(DVec2::ZERO, 2.0);
            let h = e.support_distance(-wall.normal) - rng.range(1e-3, 5e-2) * e.b;
            let center = start + dir * rng.range(20.0, 80.0) + wall.normal * h;
            (Ellipse { center, ..e }, wall)
        })
        .collect();
    assert!(pairs.iter().all(|(e, w)| ellipse_wall(e, w).is_some()));
    c.bench_function("wall", |b| cycle(b, &pairs, |(e, w)| ellipse_wall(e, w)));
}

fn rejection(c: &mut Criterion) {
    let mut rng = Rng::new(40);
    let pairs: Vec<_> = (0..PAIRS)
        .map(|_| {
            let aspect = ASPECTS[(rng.f64() * 3.0) as usize];
            let center = DVec2::new(rng.range(0.0, 100.0), rng.range(0.0, 100.0));
            let i = rng.ellipse(center, aspect);
            let j = rng.ellipse(DVec2::ZERO, aspect);
            let d = (i.bounding_radius() + j.bounding_radius()) * rng.range(1.05, 3.0);
            let center = i.center + rng.unit() * d;
            (i, Ellipse { center, ..j })
        })
        .collect();
    // Calibration: the cost of the benchmark loop itself (cycling through
    // the pairs, the `black_box`es), included in every time above.
    c.bench_function("harness", |b| cycle(b, &pairs, |(i, _)| i.center.x));
    c.bench_function("reject", |b| {
        cycle(b, &pairs, |(i, j)| ellipse_ellipse(i, j, ContactMethod::Implicit, None))
    });
}

fn config() -> Criterion {
    Criterion::default()
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_millis(2500))
        .sample_size(30)
}

criterion_group! {
    name = benches;
    config = config();
    targets = circles, ellipses, hard, walls, rejection
}
criterion_main!(benches);
