//! Broad phase: candidate particle pairs from a uniform cell grid (ARCHITECTURE.md
//! "The step", 1; the paper's "contact judgement is limited on the
//! neighbouring elements").
//!
//! A Verlet list: the candidates are the pairs whose bounding circles,
//! grown by a skin, overlap, and they stay valid while no particle has
//! moved more than half the skin since they were found (two particles
//! each moving less than `skin / 2` cannot close a gap of `skin`). So the
//! list is rebuilt only when a particle has moved that far (or a particle
//! was added or grew); in between, the broad phase only compares positions.
//! The narrow phase (sabo-geom's `ellipse_ellipse`) rejects each candidate
//! whose bounding circles do not overlap now before anything else, so the
//! contacts are the same as with a list rebuilt every step.
//!
//! A rebuild sorts the particles into a uniform cell grid by a counting
//! sort (O(N), no allocation once warm); the cell size is at least the
//! largest particle diameter plus the skin, so every candidate pair lies in
//! the same or adjacent cells. Candidates are stored as a compressed list
//! per particle `i` of partners `j > i`, sorted by `j`, the order the
//! narrow phase merges with the contact history.

use bevy_ecs::prelude::*;
use glam::DVec2;

use rayon::prelude::*;

use crate::parallel::{CHUNK, ParallelThreshold, for_each_chunk};
use crate::snapshot::BodySnapshot;

/// Upper bound on the number of grid cells, as a multiple of the particle
/// count (plus a constant for small worlds). A world that has spread far
/// (a particle flung away) gets coarser cells rather than a huge grid.
const MAX_CELLS_PER_PARTICLE: usize = 4;
const MAX_CELLS_EXTRA: usize = 1024;

/// The skin of the Verlet list as a fraction of the largest particle
/// diameter (LAMMPS's granular examples use 0.1-0.3 diameters; 0.15
/// rebuilds about every 25 steps of a fall at 4 m/s with dt = 1e-4 s and
/// almost never at rest, for a third more candidates than no skin).
pub const SKIN_FRACTION: f64 = 0.15;

/// A particle may move this fraction of the skin before the list is
/// rebuilt: a little under the 1/2 that the argument of the module docs
/// allows, so that rounding in the distance tests can never let a pair
/// slip through.
const MOVE_FRACTION: f64 = 0.49;

/// The uniform cell grid and the candidate pairs it produced.
#[derive(Resource, Clone, Debug, Default)]
pub struct BroadPhaseGrid {
    /// Cell edge (m).
    pub cell_size: f64,
    /// Lower-left corner of the grid (m).
    pub origin: DVec2,
    /// Cells along x and y.
    pub dims: (usize, usize),
    /// `cell_start[c]..cell_start[c+1]` indexes `sorted` for cell `c`.
    cell_start: Vec<u32>,
    /// Particle indices sorted by cell (and by index within a cell).
    sorted: Vec<u32>,
    /// Cell of each particle.
    cell_of: Vec<u32>,
    /// Where particle `i`'s partners start in its chunk's list
    /// (`chunks[i / CHUNK]`), just after their count.
    offsets: Vec<u32>,
    /// Next free slot of each cell while sorting (scratch, kept between
    /// steps so the rebuild does not allocate).
    fill: Vec<u32>,
    /// The candidate lists, one per chunk of [`CHUNK`] particles, as the
    /// (parallel) search writes them: for each particle in order, the
    /// count of its partners `j > i`, then the partners sorted by `j`.
    /// (Until 2026-12-25 they were copied into one list after the search,
    /// which kept every candidate twice, 4 B each.)
    chunks: Vec<Vec<u32>>,
    /// Skin of the current list (m).
    skin: f64,
    /// Each particle's centre when the list was built.
    built_at: Vec<DVec2>,
    /// Each particle's bounding radius when the list was built.
    built_radius: Vec<f64>,
    /// Rebuilds so far.
    rebuilds: u64,
}

impl BroadPhaseGrid {
    /// Candidate partners `j > i` of particle `i`, sorted.
    #[inline]
    pub fn candidates(&self, i: usize) -> &[u32] {
        let list = &self.chunks[i / CHUNK];
        let start = self.offsets[i] as usize;
        &list[start..start + list[start - 1] as usize]
    }

    /// Total number of candidate pairs.
    pub fn pair_count(&self) -> usize {
        let listed: usize = self.chunks.iter().map(Vec::len).sum();
        listed - self.offsets.len()
    }

    /// Times the candidate list has been rebuilt.
    pub fn rebuilds(&self) -> u64 {
        self.rebuilds
    }

    /// True when the list no longer covers every pair whose bounding
    /// circles overlap: the particle count changed, a particle grew, or one
    /// has moved more than `MOVE_FRACTION` of the skin (a little under
    /// half) since the list was built.
    pub fn is_stale(&self, snapshot: &BodySnapshot) -> bool {
        self.is_stale_split(snapshot, usize::MAX)
    }

    /// [`BroadPhaseGrid::is_stale`], split over threads in chunks of
    /// [`crate::parallel::CHUNK`] particles from `threshold` particles on
    /// (a yes or no: the same answer either way).
    fn is_stale_split(&self, snapshot: &BodySnapshot, threshold: usize) -> bool {
        if snapshot.len() != self.built_at.len() {
            return true;
        }
        let limit = (MOVE_FRACTION * self.skin).powi(2);
        let moved = |(e, (&p, &r)): (&sabo_geom::Ellipse, (&DVec2, &f64))| {
            (e.center - p).length_squared() > limit || e.bounding_radius() > r
        };
        if snapshot.len() < threshold {
            return snapshot
                .ellipse
                .iter()
                .zip(self.built_at.iter().zip(&self.built_radius))
                .any(moved);
        }
        snapshot
            .ellipse
            .par_chunks(CHUNK)
            .zip(self.built_at.par_chunks(CHUNK).zip(self.built_radius.par_chunks(CHUNK)))
            .any(|(e, (p, r))| e.iter().zip(p.iter().zip(r)).any(moved))
    }

    /// Makes the list stale, so that the next update rebuilds it (after a
    /// reordering, [`crate::reorder`]: its candidates are by index).
    pub(crate) fn invalidate(&mut self) {
        self.built_at.clear();
        self.built_radius.clear();
    }

    /// Rebuilds the list only if it is stale.
    pub fn update(&mut self, snapshot: &BodySnapshot, threshold: usize) {
        if self.is_stale_split(snapshot, threshold) {
            self.rebuild(snapshot, threshold);
        }
    }

    /// Rebuilds the grid and the candidate lists for the bodies of
    /// `snapshot`: pairs whose bounding circles grown by [`SKIN_FRACTION`]
    /// of the largest diameter (together) overlap.
    pub fn rebuild(&mut self, snapshot: &BodySnapshot, threshold: usize) {
        let r_max = snapshot.ellipse.iter().map(|e| e.bounding_radius()).fold(0.0, f64::max);
        self.rebuild_with_skin(snapshot, threshold, SKIN_FRACTION * 2.0 * r_max);
    }

    /// [`BroadPhaseGrid::rebuild`] with a given skin (m).
    pub(crate) fn rebuild_with_skin(&mut self, snapshot: &BodySnapshot, threshold: usize, skin: f64) {
        self.rebuilds += 1;
        self.skin = skin;
        self.built_at.clear();
        self.built_at.extend(snapshot.ellipse.iter().map(|e| e.center));
        self.built_radius.clear();
        self.built_radius
            .extend(snapshot.ellipse.iter().map(|e| e.bounding_radius()));
        let n = snapshot.len();
        self.offsets.clear();
        if n == 0 {
            self.chunks.clear();
            return;
        }
        let mut lo = DVec2::splat(f64::INFINITY);
        let mut hi = DVec2::splat(f64::NEG_INFINITY);
        let mut r_max: f64 = 0.0;
        for e in &snapshot.ellipse {
            lo = lo.min(e.center);
            hi = hi.max(e.center);
            r_max = r_max.max(e.bounding_radius());
        }
        let extent = (hi - lo).max(DVec2::splat(0.0));
        let mut h = (2.0 * r_max + skin).max(f64::MIN_POSITIVE);
        let max_cells = MAX_CELLS_PER_PARTICLE * n + MAX_CELLS_EXTRA;
        let dims = loop {
            let nx = (extent.x / h).floor() as usize + 1;
            let ny = (extent.y / h).floor() as usize + 1;
            if nx.saturating_mul(ny) <= max_cells {
                break (nx, ny);
            }
            h *= 2.0;
        };
        self.cell_size = h;
        self.origin = lo;
        self.dims = dims;
        let cells = dims.0 * dims.1;
        self.cell_start.clear();
        self.cell_start.resize(cells + 1, 0);
        self.cell_of.resize(n, 0);
        for (k, e) in snapshot.ellipse.iter().enumerate() {
            let c = self.cell_index(e.center);
            self.cell_of[k] = c as u32;
            self.cell_start[c + 1] += 1;
        }
        for c in 0..cells {
            self.cell_start[c + 1] += self.cell_start[c];
        }
        self.sorted.resize(n, 0);
        self.fill.clear();
        self.fill.extend_from_slice(&self.cell_start);
        for k in 0..n {
            let c = self.cell_of[k] as usize;
            self.sorted[self.fill[c] as usize] = k as u32;
            self.fill[c] += 1;
        }
        // Candidate search, by chunks of particles; each chunk writes its
        // own list, concatenated in chunk order: the same result for any
        // thread count.
        let mut chunks = std::mem::take(&mut self.chunks);
        let this = &*self;
        for_each_chunk(n, threshold, &mut chunks, |range, out| {
            out.clear();
            for i in range {
                let start = out.len();
                out.push(0); // placeholder for the count
                this.search(snapshot, i, out);
                let count = out.len() - start - 1;
                out[start] = count as u32;
                out[start + 1..].sort_unstable();
            }
        });
        // Where each particle's partners start: each chunk is [count,
        // partners..] per particle.
        for chunk in &chunks {
            let mut k = 0;
            while k < chunk.len() {
                self.offsets.push(k as u32 + 1);
                k += 1 + chunk[k] as usize;
            }
        }
        debug_assert_eq!(self.offsets.len(), n);
        self.chunks = chunks;
    }

    #[inline]
    fn cell_coords(&self, p: DVec2) -> (usize, usize) {
        let q = (p - self.origin) / self.cell_size;
        let cx = (q.x.max(0.0) as usize).min(self.dims.0 - 1);
        let cy = (q.y.max(0.0) as usize).min(self.dims.1 - 1);
        (cx, cy)
    }

    #[inline]
    fn cell_index(&self, p: DVec2) -> usize {
        let (cx, cy) = self.cell_coords(p);
        cy * self.dims.0 + cx
    }

    /// Appends the partners `j > i` whose bounding circle overlaps `i`'s
    /// with the skin between them.
    fn search(&self, snapshot: &BodySnapshot, i: usize, out: &mut Vec<u32>) {
        let ei = &snapshot.ellipse[i];
        let ri = ei.bounding_radius();
        let (cx, cy) = self.cell_coords(ei.center);
        let y0 = cy.saturating_sub(1);
        let y1 = (cy + 1).min(self.dims.1 - 1);
        let x0 = cx.saturating_sub(1);
        let x1 = (cx + 1).min(self.dims.0 - 1);
        for y in y0..=y1 {
            let row = y * self.dims.0;
            let (s, e) = (
                self.cell_start[row + x0] as usize,
                self.cell_start[row + x1 + 1] as usize,
            );
            for &j in &self.sorted[s..e] {
                if (j as usize) <= i {
                    continue;
                }
                let ej = &snapshot.ellipse[j as usize];
                let reach = ri + ej.bounding_radius() + self.skin;
                if (ej.center - ei.center).length_squared() < reach * reach {
                    out.push(j);
                }
            }
        }
    }
}

/// Updates [`BroadPhaseGrid`] from the snapshot, rebuilding it when stale
/// (system of [`crate::SimSet::BroadPhase`]).
pub fn broad_phase(snapshot: Res<BodySnapshot>, mut grid: ResMut<BroadPhaseGrid>, threshold: Res<ParallelThreshold>) {
    grid.bypass_change_detection().update(&snapshot, threshold.0);
}

#[cfg(test)]
mod tests {
    use super::*;
    use sabo_geom::Ellipse;

    /// True when the bounding circles of `a` and `b` overlap.
    fn bounding_circles_overlap(a: &Ellipse, b: &Ellipse) -> bool {
        let reach = a.bounding_radius() + b.bounding_radius();
        (b.center - a.center).length_squared() < reach * reach
    }

    /// The grid finds exactly the pairs whose bounding circles overlap, as
    /// a brute-force O(N^2) scan does, for mixed sizes, a spread-out world
    /// (coarsened grid) and both the serial and the chunked paths.
    #[test]
    fn candidates_equal_brute_force() {
        let mut seed = 12345u64;
        let mut rnd = move || {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed >> 11) as f64 / (1u64 << 53) as f64
        };
        for (n, extent, far) in [(300usize, 3.0, false), (2500, 12.0, false), (400, 3.0, true)] {
            let mut snap = BodySnapshot::default();
            snap.resize(n);
            for k in 0..n {
                let a = 0.02 + 0.08 * rnd();
                let b = a * (0.2 + 0.8 * rnd());
                let mut c = DVec2::new(rnd() * extent, rnd() * extent);
                if far && k == 0 {
                    c = DVec2::new(1e6, -1e6); // one particle flung far away
                }
                snap.ellipse[k] = Ellipse::new(c, a, b, rnd() * 6.0);
            }
            for threshold in [usize::MAX, 1] {
                let mut grid = BroadPhaseGrid::default();
                grid.rebuild_with_skin(&snap, threshold, 0.0);
                let mut count = 0;
                for i in 0..n {
                    let expect: Vec<u32> = (i + 1..n)
                        .filter(|&j| bounding_circles_overlap(&snap.ellipse[i], &snap.ellipse[j]))
                        .map(|j| j as u32)
                        .collect();
                    assert_eq!(grid.candidates(i), &expect[..], "n {n}, particle {i}");
                    count += expect.len();
                }
                assert_eq!(grid.pair_count(), count);
                assert!(count > 0);
            }
        }
    }

    /// With the skin, the list stays a superset of the overlapping pairs
    /// while every particle moves less than half the skin, and goes stale
    /// as soon as one moves further; a particle moved just inside the
    /// limit towards a neighbour still finds it.
    #[test]
    fn verlet_list_covers_moves_within_half_the_skin() {
        let mut snap = BodySnapshot::default();
        snap.resize(3);
        // Gap of 0.02 between the first two circles of radius 0.07; the
        // third far away.
        snap.ellipse[0] = Ellipse::circle(DVec2::new(0.0, 0.0), 0.07);
        snap.ellipse[1] = Ellipse::circle(DVec2::new(0.16, 0.0), 0.07);
        snap.ellipse[2] = Ellipse::circle(DVec2::new(5.0, 0.0), 0.07);
        let mut grid = BroadPhaseGrid::default();
        grid.update(&snap, usize::MAX);
        assert_eq!(grid.rebuilds(), 1);
        // Skin 0.15 * 0.14 = 0.021 > the gap: the pair is a candidate.
        assert_eq!(grid.candidates(0), &[1]);
        assert!(!grid.is_stale(&snap));
        assert!(!grid.is_stale_split(&snap, 1), "the split check agrees");
        // Each moves 0.0102 towards the other (< 0.49 skin = 0.01029): the
        // circles now overlap, the list is not stale and holds the pair.
        snap.ellipse[0].center.x += 0.0102;
        snap.ellipse[1].center.x -= 0.0102;
        assert!(bounding_circles_overlap(&snap.ellipse[0], &snap.ellipse[1]));
        grid.update(&snap, usize::MAX);
        assert_eq!(grid.rebuilds(), 1);
        assert_eq!(grid.candidates(0), &[1]);
        // A move past 0.49 skin: stale, rebuilt.
        snap.ellipse[2].center.x -= 0.011;
        assert!(grid.is_stale(&snap));
        assert!(grid.is_stale_split(&snap, 1), "the split check agrees");
        grid.update(&snap, usize::MAX);
        assert_eq!(grid.rebuilds(), 2);
        // A particle that grows makes the list stale too.
        snap.ellipse[2].a = 0.08;
        assert!(grid.is_stale(&snap));
    }
}
