//! Reordering the particles for memory locality (ARCHITECTURE.md
//! "Particle order"): every so many steps the particles' order is
//! checked, and where it is far from local ([`disorder`]) their indices
//! ([`ParticleIndex`]) are reassigned in a space-filling scan of their
//! centres, vertical bands from left to right and each band row by row
//! ([`band_order`]), so that particles near in space are near in the
//! step's arrays ([`crate::snapshot::BodySnapshot`], the
//! [`ContactStore`], the force sums) and a contact's two bodies are read
//! from nearby memory.
//!
//! The spawn order gives that locality only when the particles were
//! spawned row by row in a narrow box; a fill listed in random order (a
//! random packing), one that has mixed, or one whose rows are thousands
//! of particles long reads the snapshot far and wide, and a step of
//! 200,000 discs takes up to three times as long (docs/performance.md,
//! "Particle order"). A Hilbert curve, the classic space-filling curve,
//! was measured as well: as local by a cache simulation, but the
//! contacts pass took about 1.5 times as long as with the bands, whose
//! reads run forward like the pass does.
//!
//! A particle's stable name is its [`crate::ParticleId`], which a
//! reordering never changes: every output, checkpoint, prescribed motion
//! and diagnostic uses it. A reordering changes the order in which each
//! particle's contact forces are summed, so results move by round-off
//! (not more: every contact keeps its history, re-owned by its other body
//! where the order of the pair flipped, see
//! [`crate::ContactState::seen_from_partner`]). It depends only on the
//! positions, sizes and the step count, never on the thread count, so
//! results stay bitwise the same for any number of threads, and a resumed
//! run reorders at the same steps as the run it continues.

use bevy_ecs::prelude::*;
use bevy_ecs::storage::TableId;
use glam::DVec2;

use crate::broad_phase::BroadPhaseGrid;
use crate::contact_store::ContactStore;
use crate::{ParticleIndex, Pose, Shape, SimTime};

/// When the particles are reordered: at the start of every step whose
/// number (steps taken before it) is a multiple of `every_steps`, the
/// first step included, in worlds of at least `min_particles` particles,
/// if the current order is disordered enough ([`disorder`] at least
/// `min_disorder`). `every_steps == 0`: never.
#[derive(Resource, Clone, Copy, Debug, PartialEq)]
pub struct Reordering {
    /// Steps between checks; 0: never.
    pub every_steps: u64,
    /// Fewest particles for which reordering pays.
    pub min_particles: usize,
    /// Least [`disorder`] of the current order for which it is replaced;
    /// 0: whenever due.
    pub min_disorder: f64,
}

impl Reordering {
    /// Never reorder.
    pub const OFF: Self = Self {
        every_steps: 0,
        min_particles: 0,
        min_disorder: 0.0,
    };

    /// True when the step that follows `steps_taken` steps checks the
    /// order of a world of `particles` particles.
    pub fn due(&self, steps_taken: u64, particles: usize) -> bool {
        self.every_steps > 0 && particles >= self.min_particles && steps_taken.is_multiple_of(self.every_steps)
    }
}

impl Default for Reordering {
    /// Checked every 1,000 steps from 4,096 particles (four segments of
    /// the contact store), replaced when a tenth of the neighbours are far
    /// apart in memory. Below 4,096 particles the step's arrays fit in the
    /// cache whatever the order. A spawn order that is already local (row
    /// by row, in rows of up to a few thousand) is kept: the band order
    /// gains nothing on it that the measurements could tell from the noise
    /// (docs/performance.md, "Particle order"), and a reordering moves the
    /// results by round-off.
    fn default() -> Self {
        Self {
            every_steps: 1000,
            min_particles: 4 * crate::parallel::CHUNK,
            min_disorder: 0.1,
        }
    }
}

/// How far the current order is from a local one: of the pairs of
/// particles next to each other in the band order (`keys`, sorted, as
/// [`band_order`] leaves them: each with its current index), the fraction
/// whose current indices lie more than [`crate::parallel::CHUNK`] apart.
/// Near 0 for a fill spawned row by row in rows of fewer than `CHUNK`
/// (and for the band order itself, but across a band's edge in a fill
/// more than `CHUNK / 32` rows high), near 1 for a random order. It
/// depends only on the positions and the current indices, so a resumed
/// run decides as the run it continues.
pub fn disorder(keys: &[(u64, u32)]) -> f64 {
    if keys.len() < 2 {
        return 0.0;
    }
    let far = keys
        .windows(2)
        .filter(|w| w[0].1.abs_diff(w[1].1) as usize > crate::parallel::CHUNK)
        .count();
    far as f64 / (keys.len() - 1) as f64
}

/// Width of a band of [`band_order`], in mean particle diameters (of the
/// bounding circles): 16 to 64 measured alike for 200,000 discs, and 32
/// makes a segment of the contact store ([`crate::parallel::CHUNK`] =
/// 1024 owners) a block about as high as it is wide.
pub const BAND_DIAMETERS: f64 = 32.0;

/// The new index of each particle, by old index: the box of all centres
/// cut into vertical bands `band_width` wide, the bands from left to
/// right, each band's particles row by row from the bottom (rows `row`
/// high), each row from left to right; ties by old index. `keys` is
/// scratch, left sorted: each particle's key and old index in the new
/// order.
///
/// The contacts pass walks the owners in index order and reads each
/// owner's partners of larger index: in this order those are the next
/// particles of its row and the particles of the row above, a window of
/// one row (a few kilobytes) that moves forward with the owner, and the
/// reads run as forward streams that the hardware prefetches.
pub fn band_order(centres: &[DVec2], band_width: f64, row: f64, keys: &mut Vec<(u64, u32)>) -> Vec<u32> {
    let lo = centres.iter().fold(DVec2::INFINITY, |lo, c| lo.min(*c));
    keys.clear();
    keys.extend(
        centres
            .iter()
            .enumerate()
            .map(|(i, c)| (band_key(*c, lo, band_width, row), i as u32)),
    );
    keys.sort_unstable();
    new_of_old(keys)
}

/// The sort key of [`band_order`] of a centre `c` in the box whose lower
/// left corner is `lo`: band, then row, then position along the row.
fn band_key(c: DVec2, lo: DVec2, band_width: f64, row: f64) -> u64 {
    let r = c - lo;
    let band = (r.x / band_width) as u64;
    let row = (r.y / row) as u64;
    // The position inside the band's row, in 2^20 steps of its width.
    let along = ((r.x / band_width - band as f64) * f64::from(1u32 << 20)) as u64;
    // 22 bits of band, 22 of row, 20 of position: 4 million bands and
    // rows, far more than any world has.
    band.min(MASK_22) << 42 | row.min(MASK_22) << 20 | along.min((1 << 20) - 1)
}

/// The new index of each particle, by old index, from the sorted `keys`
/// (each with its old index).
fn new_of_old(keys: &[(u64, u32)]) -> Vec<u32> {
    let mut new_of_old = vec![0u32; keys.len()];
    for (new, &(_, old)) in keys.iter().enumerate() {
        new_of_old[old as usize] = new as u32;
    }
    new_of_old
}

/// The largest number in 22 bits.
const MASK_22: u64 = (1 << 22) - 1;

/// Scratch of [`reorder_particles`], kept between reorderings: the sorted
/// keys of [`band_order`], 16 bytes per particle (and each particle's
/// radius by index, 8 more, only while the particle table is out of
/// index order). Shared with [`current_disorder`], which would otherwise
/// allocate as much again on top of a full contact store. (Until
/// 2026-12-25 it also held a copy of every centre and radius, 40 bytes
/// per particle in all.)
#[derive(Resource, Default)]
pub struct ReorderScratch {
    radii: Vec<f64>,
    keys: Vec<(u64, u32)>,
}

impl ReorderScratch {
    /// Leaves in `self.keys` the sorted keys of [`band_order`] (bands of
    /// [`BAND_DIAMETERS`] mean diameters, rows of one) of the `n`
    /// particles that `particles()` yields as `(index, pose, shape)`, read
    /// straight from the components (it is called three times); false
    /// (and nothing usable) when an index is out of range, which would be
    /// a bug elsewhere: the core keeps the indices `0..n`. The keys are
    /// those `band_order` gives for the centres by index, bit for bit.
    fn sort_keys<'a, I>(&mut self, n: usize, particles: impl Fn() -> I) -> bool
    where
        I: Iterator<Item = (&'a ParticleIndex, &'a Pose, &'a Shape)>,
    {
        // The box's lower left corner (a minimum: the same in any order),
        // and whether the rows come in index order.
        let (mut lo, mut in_order) = (DVec2::INFINITY, true);
        for (row, (i, pose, _)) in particles().enumerate() {
            if i.0 as usize >= n {
                return false;
            }
            lo = lo.min(pose.position);
            in_order &= i.0 as usize == row;
        }
        // The mean diameter: the radii summed in index order, not in the
        // table's, so that the order does not depend on the table's layout.
        let sum: f64 = if in_order {
            particles().map(|(_, _, shape)| shape.bounding_radius()).sum()
        } else {
            self.radii.clear();
            self.radii.resize(n, 0.0);
            for (i, _, shape) in particles() {
                self.radii[i.0 as usize] = shape.bounding_radius();
            }
            self.radii.iter().sum()
        };
        let d = 2.0 * sum / n.max(1) as f64;
        self.keys.clear();
        self.keys
            .extend(particles().map(|(i, pose, _)| (band_key(pose.position, lo, BAND_DIAMETERS * d, d), i.0)));
        self.keys.sort_unstable();
        true
    }
}

/// The [`disorder`] of a world's current particle order, the number the
/// reordering compares with [`Reordering::min_disorder`] (0 for an empty
/// world). For benchmarks and diagnostics; it changes nothing.
pub fn current_disorder(world: &mut World) -> f64 {
    let mut scratch = world.remove_resource::<ReorderScratch>().unwrap_or_default();
    let mut q = world.query::<(&ParticleIndex, &Pose, &Shape)>();
    let particles = q.query(world);
    let n = particles.iter().len();
    let figure = if n > 0 && scratch.sort_keys(n, || particles.iter()) {
        disorder(&scratch.keys)
    } else {
        0.0
    };
    world.insert_resource(scratch);
    figure
}

/// Set by [`reorder_particles`] when the indices changed: bevy's table of
/// particles is to be put in the new index order ([`sort_particle_table`]).
#[derive(Resource, Clone, Copy, Debug, Default)]
pub struct TableUnsorted(pub bool);

/// A marker put on and taken off every particle in index order, to sort
/// bevy's table (see [`sort_particle_table`]).
#[derive(Component)]
struct Sorting;

/// Puts the rows of bevy's particle table (of each table, where user
/// components split the particles over several) in index order, so that
/// the passes that iterate the particles' components (the force write,
/// the integration, the loads) read and write the index-ordered arrays
/// in order. Entity ids and every component, a user's own included, stay
/// with their particle. Nothing happens to a table in order already.
///
/// bevy has no call that moves a row, but an entity that changes
/// archetype leaves its table by a swap-remove (the table's last row
/// takes its place) and is appended to its new one. A marker inserted on
/// a particle and removed again therefore swaps it with the last row of
/// its table; the table is sorted by such swaps with the last row, each
/// putting the particle found there in its place (at most one swap per
/// particle and one per cycle of the permutation). The marker's own
/// table never holds more than one row. (Until 2026-12-25 the marker was
/// put on every particle before it was taken off any: its table then
/// kept room for every particle, which bevy never gives back, 280 bytes
/// per particle of a reordered 200,000-disc world.)
///
/// The order of the table is also the order in which the integration
/// sums the step's energies ([`crate::guards::StepTotals`]), so it is part
/// of the state: a restored checkpoint sorts the table too
/// ([`crate::checkpoint::world::restore`]).
pub fn sort_particle_table(world: &mut World) {
    let mut q = world.query::<(Entity, &ParticleIndex)>();
    let mut by_table: Vec<(TableId, Vec<u32>)> = Vec::new();
    let particles: Vec<(Entity, u32)> = q.iter(world).map(|(e, i)| (e, i.0)).collect();
    for (e, index) in particles {
        let table = world.entity(e).location().table_id;
        match by_table.iter_mut().find(|(t, _)| *t == table) {
            Some((_, members)) => members.push(index),
            None => by_table.push((table, vec![index])),
        }
    }
    for (table, mut members) in by_table {
        members.sort_unstable();
        sort_table_rows(world, table, &members);
    }
}

/// Sorts the rows of `table`, whose particles have the indices `sorted`
/// (ascending), by swaps with its last row ([`sort_particle_table`]).
fn sort_table_rows(world: &mut World, table: TableId, sorted: &[u32]) {
    let n = sorted.len();
    let row = |world: &World, r: usize| {
        world
            .storages()
            .tables
            .get(table)
            .map(|t| t.entities()[r])
            .expect("a table of particles outlives their sort")
    };
    // The place of a row's particle in the sorted table.
    let place = |world: &World, e: Entity| {
        let index = world.get::<ParticleIndex>(e).expect("a particle has an index").0;
        sorted
            .binary_search(&index)
            .expect("every particle of the table is listed")
    };
    let table_len = world.storages().tables.get(table).map_or(0, |t| t.entities().len());
    if n < 2 || table_len != n {
        // A table that also holds entities other than these particles
        // cannot be one: the particles' components put them in tables of
        // their own.
        return;
    }
    let mut first_unplaced = 0;
    loop {
        let last = row(world, n - 1);
        let target = place(world, last);
        let moved = if target != n - 1 {
            // The last row's particle goes to its place, whose particle
            // becomes the last row.
            row(world, target)
        } else {
            // The last row is in its place: bring the first particle out
            // of place to the end (a new cycle), or stop.
            while first_unplaced < n - 1 && place(world, row(world, first_unplaced)) == first_unplaced {
                first_unplaced += 1;
            }
            if first_unplaced == n - 1 {
                return;
            }
            row(world, first_unplaced)
        };
        world.entity_mut(moved).insert(Sorting);
        world.entity_mut(moved).remove::<Sorting>();
    }
}

/// The system that sorts the table after a reordering
/// ([`sort_particle_table`]), second of [`crate::SimSet::BroadPhase`].
pub fn sort_table_after_reorder(world: &mut World) {
    if std::mem::take(&mut world.resource_mut::<TableUnsorted>().bypass_change_detection().0) {
        sort_particle_table(world);
    }
}

/// The reordering system, first of [`crate::SimSet::BroadPhase`] (before
/// the snapshot): when [`Reordering::due`] and the current order's
/// [`disorder`] is at least [`Reordering::min_disorder`], gives every
/// particle the index of its place in the [`band_order`] (bands [`BAND_DIAMETERS`] mean
/// diameters wide, rows one mean diameter high), re-keys the contacts
/// (`ContactStore::permute`), has the candidate list rebuilt and the
/// particle table sorted ([`sort_table_after_reorder`]). The snapshot then
/// copies the particles whose index changed.
pub fn reorder_particles(
    time: Res<SimTime>,
    settings: Res<Reordering>,
    mut store: ResMut<ContactStore>,
    mut grid: ResMut<BroadPhaseGrid>,
    mut unsorted: ResMut<TableUnsorted>,
    mut particles: Query<(&mut ParticleIndex, &Pose, &Shape)>,
    mut scratch: ResMut<ReorderScratch>,
) {
    let n = particles.iter().len();
    if !settings.due(time.step, n) {
        return;
    }
    let scratch = scratch.bypass_change_detection();
    // An index out of range leaves the world as it is.
    if !scratch.sort_keys(n, || particles.iter()) || disorder(&scratch.keys) < settings.min_disorder {
        return;
    }
    let new_of_old = new_of_old(&scratch.keys);
    if new_of_old.iter().enumerate().all(|(i, &k)| i == k as usize) {
        return;
    }
    for (mut i, ..) in &mut particles {
        let k = new_of_old[i.0 as usize];
        if k != i.0 {
            i.0 = k;
        }
    }
    // Particles added since the last step have no contacts yet: the store
    // grows to every particle first.
    let store = store.bypass_change_detection();
    store.resize(n);
    store.permute(&new_of_old);
    grid.bypass_change_detection().invalidate();
    unsorted.bypass_change_detection().0 = true;
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The scratch's keys, read from the components, are those of
    /// `band_order` on the centres by index, bit for bit, whether the
    /// table is in index order (the radii summed as they come) or not
    /// (summed by index).
    #[test]
    fn the_scratchs_keys_are_band_orders() {
        let n = 700;
        // Sizes and positions with no pattern. A sum of the radii in the
        // table's order moves the mean diameter by an ulp or so, which
        // rarely moves a key: the path taken is checked by the radii
        // buffer instead (filled only when the table is out of order).
        let spec = |k: usize| {
            let f = k as f64;
            let shape = Shape {
                a: 0.05 + 0.03 * (f * 0.37).sin().abs(),
                b: 0.04,
            };
            (DVec2::new((f * 1.619).fract() * 9.0, (f * 0.7133).fract() * 4.0), shape)
        };
        let reference = {
            let centres: Vec<DVec2> = (0..n).map(|k| spec(k).0).collect();
            let d = 2.0 * (0..n).map(|k| spec(k).1.bounding_radius()).sum::<f64>() / n as f64;
            let mut keys = Vec::new();
            band_order(&centres, BAND_DIAMETERS * d, d, &mut keys);
            keys
        };
        for scrambled in [false, true] {
            let mut world = World::new();
            for k in 0..n {
                // 311 is prime and does not divide 700.
                let k = if scrambled { (k * 311) % n } else { k };
                let (c, shape) = spec(k);
                world.spawn((ParticleIndex(k as u32), Pose::new(c, 0.0), shape));
            }
            let mut q = world.query::<(&ParticleIndex, &Pose, &Shape)>();
            let particles = q.query(&world);
            let mut scratch = ReorderScratch::default();
            assert!(scratch.sort_keys(n, || particles.iter()));
            assert!(scratch.keys == reference, "scrambled table: {scrambled}");
            assert_eq!(
                scratch.radii.is_empty(),
                !scrambled,
                "radii by index only when out of order"
            );
        }
    }

    /// A `side` x `side` unit lattice listed in a scrambled order.
    fn scrambled_lattice(side: usize) -> (Vec<usize>, Vec<DVec2>) {
        let n = side * side;
        // 2311 is prime and does not divide n: a permutation.
        let cell_of: Vec<usize> = (0..n).map(|k| (k * 2311) % n).collect();
        let centres = cell_of
            .iter()
            .map(|&k| DVec2::new((k % side) as f64, (k / side) as f64))
            .collect();
        (cell_of, centres)
    }

    #[test]
    fn band_order_is_bands_then_rows_then_position() {
        // 64 x 64 lattice, bands 8 wide, rows 1 high: band b holds columns
        // 8b..8b+8, and inside it the cells come row by row, left to right.
        let side = 64;
        let (cell_of, centres) = scrambled_lattice(side);
        let order = band_order(&centres, 8.0, 1.0, &mut Vec::new());
        let mut seen = vec![false; order.len()];
        for (old, &new) in order.iter().enumerate() {
            assert!(!std::mem::replace(&mut seen[new as usize], true), "index {new} twice");
            let (x, y) = (cell_of[old] % side, cell_of[old] / side);
            let expected = (x / 8) * 8 * side + y * 8 + x % 8;
            assert_eq!(new as usize, expected, "cell ({x}, {y})");
        }
    }

    #[test]
    fn band_order_keeps_neighbours_close() {
        // The scrambled order puts lattice neighbours about n / 3 = 1365
        // apart in index. In the band order a neighbour in the row is 1
        // place away, one in the next row a band width (8) away, and one
        // across a band's edge (one horizontal pair in 8) a band (512)
        // away: a mean of (7/8 + 512/8 + 8) / 2 = 36.4 over both kinds of
        // pair (less along the top row and right column, which count
        // fewer pairs).
        let side = 64;
        let (cell_of, centres) = scrambled_lattice(side);
        let order = band_order(&centres, 8.0, 1.0, &mut Vec::new());
        let mut old_at = vec![0; side * side];
        for (old, &cell) in cell_of.iter().enumerate() {
            old_at[cell] = old;
        }
        let gap = |index: &dyn Fn(usize) -> usize| {
            let mut sum = 0;
            for y in 0..side - 1 {
                for x in 0..side - 1 {
                    let c = y * side + x;
                    sum += index(c).abs_diff(index(c + 1)) + index(c).abs_diff(index(c + side));
                }
            }
            sum as f64 / (2 * (side - 1) * (side - 1)) as f64
        };
        let before = gap(&|c| old_at[c]);
        let after = gap(&|c| order[old_at[c]] as usize);
        assert!(before > 1000.0 && after < 37.0, "mean index gap {before} -> {after}");
    }

    #[test]
    fn disorder_is_near_one_for_a_scrambled_order_and_near_zero_for_rows() {
        // 64 x 64: a scrambled order puts a neighbour more than 1024
        // places away with probability (3/4)^2 = 0.56; in row-major order
        // only the 7 steps from one band to the next (of 4095) are that
        // far.
        let side = 64;
        let (_, scrambled) = scrambled_lattice(side);
        let rows: Vec<DVec2> = (0..side * side)
            .map(|k| DVec2::new((k % side) as f64, (k / side) as f64))
            .collect();
        let mut keys = Vec::new();
        band_order(&scrambled, 8.0, 1.0, &mut keys);
        let mixed = disorder(&keys);
        band_order(&rows, 8.0, 1.0, &mut keys);
        let local = disorder(&keys);
        assert!(mixed > 0.5 && (local - 7.0 / 4095.0).abs() < 1e-12, "{mixed} {local}");
    }

    #[test]
    fn due_only_at_multiples_and_above_the_size() {
        let r = Reordering {
            every_steps: 10,
            min_particles: 100,
            min_disorder: 0.1,
        };
        assert!(r.due(0, 100) && r.due(20, 1000));
        assert!(!r.due(5, 1000) && !r.due(0, 99));
        assert!(!Reordering::OFF.due(0, 1_000_000));
    }
}
