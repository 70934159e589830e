//! Packings: the fill generators. Each turns a resolved [`Packing`] (region
//! and seed set) into particles, reproducibly from its seed, with no two
//! particles touching: every run starts without contacts, as the paper's do.
//!
//! - [`Packing::Lattice`]: rows centred in the region, square or staggered,
//!   the pitch from the grain's bounding box and the gaps (or given).
//! - [`Packing::Random`]: random sequential placement with rejection.
//! - [`Packing::NaturalPile`]: random orientations in a loose grid of cells
//!   big enough for any orientation, with random offsets; gravity does the
//!   depositing during the run.
//! - [`Packing::Explicit`]: as listed.

use std::collections::HashMap;

use sabo_core::{DVec2, MaterialId, ParticleSpec, Shape, Velocity};
use sabo_geom::{ContactMethod, Ellipse, Wall, ellipse_ellipse, ellipse_wall};

use crate::error::Diagnostic;
use crate::rng::Rng;
use crate::schema::*;
use crate::units::short;

/// The material index of the particle material in the core's table.
pub const PARTICLE_MATERIAL: MaterialId = MaterialId(0);

/// Half-extents `(hx, hy)` of the axis-aligned bounding box of an ellipse
/// `(a, b)` at orientation `phi`.
pub fn half_extents(a: f64, b: f64, phi: f64) -> (f64, f64) {
    let (s, c) = phi.sin_cos();
    (
        (a * a * c * c + b * b * s * s).sqrt(),
        (a * a * s * s + b * b * c * c).sqrt(),
    )
}

/// The largest semi-axes `(a, b)` a grain can have (each maximised on its
/// own, so a bound, not necessarily one grain).
pub(crate) fn max_semi_axes(grain: &Grain) -> (f64, f64) {
    match *grain {
        Grain::Circle { radius } => (radius.si(), radius.si()),
        Grain::Ellipse { a, b } => (a.si(), b.si()),
        Grain::EqualArea { radius, aspect_ratio } => {
            let k = aspect_ratio.sqrt();
            (radius.si() * k, radius.si() / k)
        }
        Grain::Distribution { radius, aspect_ratio } => {
            let r = dist_max(&radius.map(|q| q.si()));
            let (kmin, kmax) = (dist_min(&aspect_ratio), dist_max(&aspect_ratio));
            (r * kmax.sqrt(), r / kmin.sqrt())
        }
    }
}

/// The smallest semi-minor axis a grain can have: every particle of the
/// grain holds a disc of this radius about its centre.
pub(crate) fn min_semi_minor(grain: &Grain) -> f64 {
    match *grain {
        Grain::Circle { radius } => radius.si(),
        Grain::Ellipse { b, .. } => b.si(),
        Grain::EqualArea { radius, aspect_ratio } => radius.si() / aspect_ratio.sqrt(),
        Grain::Distribution { radius, aspect_ratio } => {
            dist_min(&radius.map(|q| q.si())) / dist_max(&aspect_ratio).sqrt()
        }
    }
}

/// The smallest area (m²) a particle of the grain can have.
pub(crate) fn min_area(grain: &Grain) -> f64 {
    use std::f64::consts::PI;
    match *grain {
        Grain::Circle { radius } | Grain::EqualArea { radius, .. } => PI * radius.si() * radius.si(),
        Grain::Ellipse { a, b } => PI * a.si() * b.si(),
        Grain::Distribution { radius, .. } => {
            let r = dist_min(&radius.map(|q| q.si()));
            PI * r * r
        }
    }
}

impl<T: Copy> Distribution<T> {
    /// The distribution with `f` applied to its parameters.
    pub fn map<U>(&self, f: impl Fn(T) -> U) -> Distribution<U> {
        match *self {
            Distribution::Fixed(v) => Distribution::Fixed(f(v)),
            Distribution::Uniform { min, max } => Distribution::Uniform {
                min: f(min),
                max: f(max),
            },
            Distribution::Normal {
                mean,
                std_dev,
                min,
                max,
            } => Distribution::Normal {
                mean: f(mean),
                std_dev: f(std_dev),
                min: f(min),
                max: f(max),
            },
        }
    }
}

fn dist_max(d: &Distribution<f64>) -> f64 {
    match *d {
        Distribution::Fixed(v) => v,
        Distribution::Uniform { max, .. } | Distribution::Normal { max, .. } => max,
    }
}

fn dist_min(d: &Distribution<f64>) -> f64 {
    match *d {
        Distribution::Fixed(v) => v,
        Distribution::Uniform { min, .. } | Distribution::Normal { min, .. } => min,
    }
}

/// Draws from `d`. A truncated normal is drawn again until inside `[min,
/// max]` (at most 1000 times, then clamped).
pub fn sample(d: &Distribution<f64>, rng: &mut Rng) -> f64 {
    match *d {
        Distribution::Fixed(v) => v,
        Distribution::Uniform { min, max } => rng.range(min, max),
        Distribution::Normal {
            mean,
            std_dev,
            min,
            max,
        } => {
            for _ in 0..1000 {
                let v = mean + std_dev * rng.normal();
                if (min..=max).contains(&v) {
                    return v;
                }
            }
            mean.clamp(min, max)
        }
    }
}

/// Draws one grain's semi-axes `(a, b)`.
pub(crate) fn sample_grain(grain: &Grain, rng: &mut Rng) -> (f64, f64) {
    match *grain {
        Grain::Circle { radius } => (radius.si(), radius.si()),
        Grain::Ellipse { a, b } => (a.si(), b.si()),
        Grain::EqualArea { radius, aspect_ratio } => {
            let k = aspect_ratio.sqrt();
            (radius.si() * k, radius.si() / k)
        }
        Grain::Distribution { radius, aspect_ratio } => {
            let r = sample(&radius.map(|q| q.si()), rng);
            let k = sample(&aspect_ratio, rng).sqrt();
            (r * k, r / k)
        }
    }
}

/// Half-extents of the box that holds a grain of semi-axes up to `(a, b)`
/// at every orientation `o` can give.
pub(crate) fn orientation_extents(a: f64, b: f64, o: &Orientation) -> (f64, f64) {
    use std::f64::consts::{FRAC_PI_2, PI};
    match o {
        Orientation::Fixed(phi) => half_extents(a, b, phi.si()),
        Orientation::Random => (a, a),
        Orientation::Cycle(list) => list.iter().fold((0.0f64, 0.0f64), |(x, y), phi| {
            let (hx, hy) = half_extents(a, b, phi.si());
            (x.max(hx), y.max(hy))
        }),
        Orientation::Uniform { min, max } => {
            let (lo, hi) = (min.si(), max.si());
            if hi - lo >= PI {
                return (a, a);
            }
            // Extremes at the ends and at the multiples of 90 degrees inside.
            let mut ext = [half_extents(a, b, lo), half_extents(a, b, hi)];
            let mut k = (lo / FRAC_PI_2).ceil();
            let mut best = (ext[0].0.max(ext[1].0), ext[0].1.max(ext[1].1));
            while k * FRAC_PI_2 <= hi {
                ext[0] = half_extents(a, b, k * FRAC_PI_2);
                best = (best.0.max(ext[0].0), best.1.max(ext[0].1));
                k += 1.0;
            }
            best
        }
    }
}

fn sample_angle(o: &Orientation, row_or_index: usize, rng: &mut Rng) -> f64 {
    match o {
        Orientation::Fixed(phi) => phi.si(),
        Orientation::Uniform { min, max } => rng.range(min.si(), max.si()),
        Orientation::Random => rng.range(0.0, std::f64::consts::PI),
        Orientation::Cycle(list) => list.get(row_or_index % list.len().max(1)).map_or(0.0, |q| q.si()),
    }
}

fn sample_velocity(v: &InitialVelocity, rng: &mut Rng) -> Velocity {
    match *v {
        InitialVelocity::Zero => Velocity::default(),
        InitialVelocity::Random { max } => {
            let m = max.si();
            Velocity {
                linear: DVec2::new(rng.range(-m, m), rng.range(-m, m)),
                angular: 0.0,
            }
        }
    }
}

fn spec(a: f64, b: f64, position: DVec2, angle: f64, velocity: Velocity) -> ParticleSpec {
    let mut s = ParticleSpec::new(Shape { a, b }, position, angle, PARTICLE_MATERIAL);
    s.velocity = velocity;
    s
}

/// The region's bounds `(x_min, x_max, y_min, y_max)` in SI.
fn bounds(r: &Region) -> (f64, f64, f64, f64) {
    (r.x_min.si(), r.x_max.si(), r.y_min.si(), r.y_max.si())
}

/// Tolerance on the width check of a region (relative to its size), so that
/// a grain exactly as wide as the region is not refused for round-off. The
/// placement itself has no tolerance: a particle never reaches beyond the
/// region, so rounding can only cost a column or row, never an overlap.
const FIT_EPS: f64 = 1e-9;

/// The pitch `(px, py)` and vertical gap of a lattice with cell
/// half-extents `(hx, hy)`.
pub(crate) fn lattice_pitch(spacing: &Spacing, hx: f64, hy: f64) -> (f64, f64, f64) {
    match *spacing {
        Spacing::Gap { x, y } => (2.0 * hx + x.si(), 2.0 * hy + y.si(), y.si()),
        Spacing::Pitch { x, y } => (x.si(), y.si(), (y.si() - 2.0 * hy).max(0.0)),
    }
}

/// The cell half-extents of a lattice's grains at its orientations.
pub(crate) fn lattice_cell(p: &LatticePacking) -> (f64, f64) {
    let (a, b) = max_semi_axes(&p.grain);
    orientation_extents(a, b, &p.angle)
}

/// Generates the particles of packing `k` (its path is `fill[k]`), at most
/// `budget` of them. `walls` lets random placements avoid the walls.
pub fn generate(k: usize, packing: &Packing, walls: &[Wall], budget: usize) -> Result<Vec<ParticleSpec>, Diagnostic> {
    let path = format!("fill[{k}]");
    match packing {
        Packing::Lattice(p) => lattice(&path, p, budget),
        Packing::Random(p) => random(&path, p, walls, budget),
        Packing::NaturalPile(p) => pile(&path, p, walls, budget),
        Packing::Explicit(p) => {
            if p.particles.len() > budget {
                return Err(too_many(&format!("{path}.particles"), p.particles.len(), budget));
            }
            Ok(p.particles
                .iter()
                .map(|d| {
                    let v = Velocity {
                        linear: DVec2::new(d.velocity.0.si(), d.velocity.1.si()),
                        angular: d.angular_velocity.si(),
                    };
                    spec(
                        d.a.si(),
                        d.b.si(),
                        DVec2::new(d.position.0.si(), d.position.1.si()),
                        d.angle.si(),
                        v,
                    )
                })
                .collect())
        }
    }
}

fn too_many(path: &str, n: impl std::fmt::Display, budget: usize) -> Diagnostic {
    Diagnostic::new(
        path,
        format!("this would make {n} particles; allowed: at most {budget} particles in one scenario"),
    )
}

fn missing_region(path: &str) -> Diagnostic {
    Diagnostic::new(
        format!("{path}.region"),
        "no region to fill; allowed: a `region: (x_min: .., x_max: .., y_min: .., y_max: ..)`, or a frame \
         rectangle whose inside is the default region",
    )
}

fn lattice(path: &str, p: &LatticePacking, budget: usize) -> Result<Vec<ParticleSpec>, Diagnostic> {
    let Some(region) = p.region else {
        return Err(missing_region(path));
    };
    let (x0, x1, y0, y1) = bounds(&region);
    let (hx, hy) = lattice_cell(p);
    let (px, py, gap_y) = lattice_pitch(&p.spacing, hx, hy);
    let width = x1 - x0;
    let eps = FIT_EPS * (width.abs() + (y1 - y0).abs());
    if width + eps < 2.0 * hx {
        return Err(Diagnostic::new(
            format!("{path}.region"),
            format!(
                "the region is {} m wide, narrower than one particle ({} m); allowed: a region at least as wide \
                 as the grain",
                short(width),
                short(2.0 * hx)
            ),
        ));
    }
    let cols_f = ((width - 2.0 * hx) / px).floor() + 1.0;
    let first = p.first_row.map_or(hy + gap_y, |q| q.si());
    let top = match p.height {
        Some(h) => (y0 + h.si()).min(y1),
        None => y1,
    };
    let rows_f = ((top - (y0 + first) - hy) / py).floor() + 1.0;
    let estimate = cols_f.max(0.0) * rows_f.max(0.0);
    let wanted = p.count.map_or(estimate, |c| f64::from(c).min(estimate));
    if wanted > budget as f64 {
        return Err(too_many(path, format!("about {wanted:.0}"), budget));
    }
    // Neighbours closer than the smallest grain is wide overlap whatever
    // their shapes and angles (each holds a disc of radius `b_min`): refuse
    // from the numbers, before generating (a pitch of 1e-30 m would
    // otherwise make every particle and then test every overlap).
    let b_min = min_semi_minor(&p.grain);
    let in_row = cols_f >= 2.0 && wanted >= 2.0;
    // A second row is made; staggered, its shifted particles sit between
    // two of the first row's only where that row has two.
    let (rows_needed, between_rows) = match p.arrangement {
        Arrangement::Square => (rows_f >= 2.0 && wanted > cols_f, py),
        Arrangement::Staggered => (rows_f >= 2.0 && wanted > cols_f && cols_f >= 2.0, (0.5 * px).hypot(py)),
    };
    let nearest = [(in_row, px), (rows_needed, between_rows)]
        .into_iter()
        .filter(|(on, _)| *on)
        .map(|(_, d)| d)
        .fold(f64::INFINITY, f64::min);
    if nearest < 2.0 * b_min * (1.0 - FIT_EPS) {
        return Err(Diagnostic::new(
            format!("{path}.spacing"),
            format!(
                "the pitch {} x {} m puts neighbouring particles {} m apart, less than the smallest grain is wide \
                 ({} m): every particle would overlap its neighbours; allowed: a pitch of at least the grain's \
                 bounding box, {} x {} m (or `Gap(x: .., y: ..)`, which adds the gaps to the grain's size)",
                short(px),
                short(py),
                short(nearest),
                short(2.0 * b_min),
                short(2.0 * hx),
                short(2.0 * hy)
            ),
        ));
    }
    let cols = cols_f as usize;
    let x_first = x0 + 0.5 * (width - (cols as f64 - 1.0) * px);
    let mut rng = Rng::new(p.seed.unwrap_or(0));
    let mut out = Vec::new();
    let limit = p.count.map_or(usize::MAX, |c| c as usize);
    let mut row = 0usize;
    'rows: while out.len() < limit {
        let y = y0 + first + row as f64 * py;
        if y + hy > top || !y.is_finite() {
            break;
        }
        let shifted = p.arrangement == Arrangement::Staggered && row % 2 == 1;
        let (start, n) = if shifted {
            (x_first - 0.5 * px, cols + 1)
        } else {
            (x_first, cols)
        };
        for c in 0..n {
            let x = start + c as f64 * px;
            if x - hx < x0 || x + hx > x1 {
                continue;
            }
            if out.len() >= limit {
                break 'rows;
            }
            let (a, b) = sample_grain(&p.grain, &mut rng);
            let angle = sample_angle(&p.angle, row, &mut rng);
            let v = sample_velocity(&p.velocity, &mut rng);
            out.push(spec(a, b, DVec2::new(x, y), angle, v));
        }
        row += 1;
        if row > budget {
            break;
        }
    }
    // A pitch smaller than the grain's box: say so, the likely mistake.
    let hint = if px < 2.0 * hx || py < 2.0 * hy {
        format!(
            " (the pitch {} x {} m is smaller than the grain's bounding box {} x {} m: neighbours would overlap)",
            short(px),
            short(py),
            short(2.0 * hx),
            short(2.0 * hy)
        )
    } else {
        String::new()
    };
    if let Some(c) = p.count
        && out.len() < c as usize
    {
        return Err(Diagnostic::new(
            format!("{path}.count"),
            format!(
                "only {} of {c} particles fit in the region (x {} to {} m, rows up to y = {} m, pitch {} x {} m){hint}; \
                 allowed: count <= {}, or a taller region, a smaller spacing or smaller grains",
                out.len(),
                short(x0),
                short(x1),
                short(top),
                short(px),
                short(py),
                out.len()
            ),
        ));
    }
    if out.is_empty() {
        return Err(Diagnostic::new(
            path,
            "no particle fits in the region below the fill height; allowed: a region and height that hold at least \
             one row",
        ));
    }
    Ok(out)
}

/// A uniform grid of cells over placed particles, for the overlap test of
/// random placement. Cells are keyed by their integer coordinates, so the
/// grid costs nothing where there are no particles.
struct Grid {
    cell: f64,
    cells: HashMap<(i64, i64), Vec<usize>>,
}

impl Grid {
    fn new(cell: f64) -> Self {
        Self {
            cell: if cell > 0.0 && cell.is_finite() { cell } else { 1.0 },
            cells: HashMap::new(),
        }
    }

    fn key(&self, p: DVec2) -> (i64, i64) {
        // `as` saturates for huge values: far-away particles share edge
        // cells, which costs time, never correctness.
        ((p.x / self.cell).floor() as i64, (p.y / self.cell).floor() as i64)
    }

    fn insert(&mut self, p: DVec2, id: usize) {
        let k = self.key(p);
        self.cells.entry(k).or_default().push(id);
    }

    fn near(&self, p: DVec2) -> impl Iterator<Item = usize> + '_ {
        let (kx, ky) = self.key(p);
        (-1i64..=1).flat_map(move |dx| {
            (-1i64..=1).flat_map(move |dy| {
                self.cells
                    .get(&(kx.saturating_add(dx), ky.saturating_add(dy)))
                    .into_iter()
                    .flatten()
                    .copied()
            })
        })
    }
}

/// True when the ellipses `i` and `j`, each inflated by `gap / 2` on both
/// axes, touch.
pub fn touches(i: &Ellipse, j: &Ellipse, gap: f64) -> bool {
    let h = 0.5 * gap;
    let d = (i.center - j.center).length();
    if d >= i.a + j.a + gap {
        return false;
    }
    let ii = Ellipse::with_axis(i.center, i.a + h, i.b + h, i.axis);
    let jj = Ellipse::with_axis(j.center, j.a + h, j.b + h, j.axis);
    ellipse_ellipse(&ii, &jj, ContactMethod::Implicit, None).is_some()
}

fn touches_wall(e: &Ellipse, walls: &[Wall], gap: f64) -> bool {
    let h = 0.5 * gap;
    let inflated = Ellipse::with_axis(e.center, e.a + h, e.b + h, e.axis);
    walls.iter().any(|w| ellipse_wall(&inflated, w).is_some())
}

fn random(path: &str, p: &RandomPacking, walls: &[Wall], budget: usize) -> Result<Vec<ParticleSpec>, Diagnostic> {
    let Some(region) = p.region else {
        return Err(missing_region(path));
    };
    if p.count as usize > budget {
        return Err(too_many(&format!("{path}.count"), p.count, budget));
    }
    let (x0, x1, y0, y1) = bounds(&region);
    // More particles than the region holds even packed without gaps:
    // refused from the numbers, before any placement is tried.
    let area = (x1 - x0) * (y1 - y0);
    let least = f64::from(p.count) * min_area(&p.grain);
    if least > area {
        return Err(Diagnostic::new(
            format!("{path}.count"),
            format!(
                "{} particles of at least {} m² each cover {} m², more than the region's {} m²; allowed: a \
                 lower count, a larger region or smaller grains (random placement fills about half of a region)",
                p.count,
                short(min_area(&p.grain)),
                short(least),
                short(area)
            ),
        ));
    }
    let gap = p.min_gap.si();
    let (amax, _) = max_semi_axes(&p.grain);
    let mut grid = Grid::new(2.0 * amax + gap);
    let mut rng = Rng::new(p.seed.unwrap_or(0));
    let mut placed: Vec<Ellipse> = Vec::with_capacity(p.count as usize);
    let mut out = Vec::with_capacity(p.count as usize);
    for k in 0..p.count as usize {
        let mut done = false;
        for _ in 0..p.max_attempts.max(1) {
            let (a, b) = sample_grain(&p.grain, &mut rng);
            let angle = sample_angle(&p.angle, k, &mut rng);
            let (hx, hy) = half_extents(a, b, angle);
            if x1 - x0 < 2.0 * hx || y1 - y0 < 2.0 * hy {
                continue;
            }
            let c = DVec2::new(rng.range(x0 + hx, x1 - hx), rng.range(y0 + hy, y1 - hy));
            let e = Ellipse::new(c, a, b, angle);
            if grid.near(c).any(|j| touches(&e, &placed[j], gap)) || touches_wall(&e, walls, gap) {
                continue;
            }
            let v = sample_velocity(&p.velocity, &mut rng);
            grid.insert(c, placed.len());
            placed.push(e);
            out.push(spec(a, b, c, angle, v));
            done = true;
            break;
        }
        if !done {
            return Err(Diagnostic::new(
                format!("{path}.count"),
                format!(
                    "could place only {k} of {} particles: particle {} found no free place in {} tries; allowed: a \
                     lower count, a larger region, a smaller min_gap or more max_attempts",
                    p.count,
                    k + 1,
                    p.max_attempts
                ),
            ));
        }
    }
    Ok(out)
}

fn pile(path: &str, p: &PilePacking, walls: &[Wall], budget: usize) -> Result<Vec<ParticleSpec>, Diagnostic> {
    let Some(region) = p.region else {
        return Err(missing_region(path));
    };
    if p.count as usize > budget {
        return Err(too_many(&format!("{path}.count"), p.count, budget));
    }
    let (x0, x1, y0, y1) = bounds(&region);
    let gap = p.gap.si();
    let (amax, _) = max_semi_axes(&p.grain);
    let cell = 2.0 * amax + gap;
    let width = x1 - x0;
    let cols = (width / cell).floor();
    // Also true for NaN.
    if cols.is_nan() || cols < 1.0 {
        return Err(Diagnostic::new(
            format!("{path}.region"),
            format!(
                "the region is {} m wide, narrower than one cell ({} m = longest axis + gap); allowed: a wider \
                 region or a smaller gap",
                short(width),
                short(cell)
            ),
        ));
    }
    let cols = cols.min(budget as f64) as usize;
    let x_first = x0 + 0.5 * (width - cols as f64 * cell) + 0.5 * cell;
    let eps = FIT_EPS * (y1 - y0).abs();
    // The cells of the region: more particles than cells is refused from
    // the numbers, before any is made.
    // (An upper bound: the loop below skips cells next to walls, and the
    // margin keeps round-off from costing a row the loop would fill.)
    let rows = ((y1 - y0 + eps) / cell * (1.0 + FIT_EPS)).floor().max(0.0);
    if f64::from(p.count) > cols as f64 * rows {
        return Err(Diagnostic::new(
            format!("{path}.count"),
            format!(
                "{} particles need more cells than the region has ({cols} cells of {} m per row, {} rows up to y = \
                 {} m); allowed: a lower count, a taller region or a smaller gap",
                p.count,
                short(cell),
                rows,
                short(y1)
            ),
        ));
    }
    let mut rng = Rng::new(p.seed.unwrap_or(0));
    let mut out = Vec::with_capacity(p.count as usize);
    let mut row = 0usize;
    while out.len() < p.count as usize {
        let yc = y0 + (row as f64 + 0.5) * cell;
        if yc + 0.5 * cell > y1 + eps || !yc.is_finite() {
            return Err(Diagnostic::new(
                format!("{path}.count"),
                format!(
                    "only {} of {} particles fit in the region ({cols} cells of {} m per row, up to y = {} m); \
                     allowed: a lower count, a taller region or a smaller gap",
                    out.len(),
                    p.count,
                    short(cell),
                    short(y1)
                ),
            ));
        }
        for c in 0..cols {
            if out.len() >= p.count as usize {
                break;
            }
            let (a, b) = sample_grain(&p.grain, &mut rng);
            let angle = rng.range(0.0, std::f64::consts::PI);
            let (hx, hy) = half_extents(a, b, angle);
            let slack_x = (0.5 * cell - hx - 0.5 * gap).max(0.0);
            let slack_y = (0.5 * cell - hy - 0.5 * gap).max(0.0);
            let xc = x_first + c as f64 * cell;
            let centre = DVec2::new(xc + rng.range(-slack_x, slack_x), yc + rng.range(-slack_y, slack_y));
            let v = sample_velocity(&p.velocity, &mut rng);
            if touches_wall(&Ellipse::new(centre, a, b, angle), walls, gap) {
                continue;
            }
            out.push(spec(a, b, centre, angle, v));
        }
        row += 1;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn half_extents_of_rotated_ellipses() {
        let (hx, hy) = half_extents(2.0, 1.0, 0.0);
        assert!((hx - 2.0).abs() < 1e-15 && (hy - 1.0).abs() < 1e-15);
        let (hx, hy) = half_extents(2.0, 1.0, std::f64::consts::FRAC_PI_2);
        assert!((hx - 1.0).abs() < 1e-15 && (hy - 2.0).abs() < 1e-15);
        let o = Orientation::Uniform {
            min: crate::units::Angle::from_si(-0.1),
            max: crate::units::Angle::from_si(0.1),
        };
        let (hx, _) = orientation_extents(2.0, 1.0, &o);
        assert!((hx - 2.0).abs() < 1e-15, "the range contains 0, where hx is largest");
    }
}

/// Where a generated particle came from, for messages.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Origin {
    /// Index of the packing in `fill`.
    pub packing: usize,
    /// Index of the particle within its packing.
    pub index: usize,
}

impl Origin {
    /// The particle's place in the scenario for messages: the explicit
    /// particle, or its packing.
    pub fn path(&self, s: &crate::schema::Scenario) -> String {
        match s.fill.get(self.packing) {
            Some(crate::schema::Packing::Explicit(_)) => format!("fill[{}].particles[{}]", self.packing, self.index),
            _ => format!("fill[{}]", self.packing),
        }
    }
}
