//! The back pressure applies `p` times the exposed height times the
//! thickness, to the outermost particles only, and the momentum the
//! particles gain in one step is exactly that force; its loaded range is
//! fixed (the storage sand's height `H_s`), whatever the fill does, and a
//! checkpoint keeps it.

use sabo_core::*;

/// Two columns of `n` touching discs of radius `r` from y = 0, at x = 0.3
/// and x = 0.6, no gravity, no walls; a back pressure `p` on the left side
/// in bands of `band` (not a divisor of the column height).
fn columns(n: usize, r: f64, p: f64, band: f64, thickness: f64) -> Simulation {
    let config = SimulationConfig {
        gravity: DVec2::ZERO,
        thickness,
        control: RunControl {
            rest: None,
            time_limit: 1.0,
        },
        ..SimulationConfig::default()
    };
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    for x in [0.3, 0.6] {
        for k in 0..n {
            let y = r + 2.0 * r * k as f64;
            sim.add_particle(ParticleSpec::new(
                Shape::circle(r),
                DVec2::new(x, y),
                0.0,
                MaterialId(0),
            ))
            .unwrap();
        }
    }
    sim.add_plugin(BackPressurePlugin);
    sim.spawn_load(
        BackPressure::KIND,
        "test",
        BackPressure {
            side: Side::Left,
            pressure_pa: Ramp::constant(p),
            band_height_m: band,
            bottom_m: 0.0,
            top_m: 2.0 * r * n as f64,
        },
    );
    sim
}

#[test]
fn applied_force_is_p_times_the_exposed_height() {
    let (n, r, p, band, t) = (5, 0.05, 12_000.0, 0.03, 0.8);
    let mut sim = columns(n, r, p, band, t);
    sim.step();
    let records = sim.load_records();
    let rec = records[0].1;
    // The discs cover [0, 2 r n] without a gap: the exposed height is the
    // column's height, whatever the bands (the last is clipped at the top).
    let height = 2.0 * r * n as f64;
    // Round-off of summing ~17 band heights: a few ulps of the height.
    assert!(
        (rec.exposed_height_m - height).abs() <= 1e-12,
        "{}",
        rec.exposed_height_m
    );
    assert!((rec.force_n.x - p * height * t).abs() <= 1e-9 * p * height * t);
    assert_eq!(rec.force_n.y, 0.0);
    assert_eq!(rec.bands, (height / band).ceil() as u32);
    assert_eq!(rec.particles, n as u32, "only the left column is exposed");
    // The force reached the particles: after one symplectic Euler step
    // the momentum is F dt (the discs only touch, internal forces cancel).
    let dt = SimulationConfig::default().dt;
    let states = sim.particle_states();
    let momentum: DVec2 = states.iter().map(|s| s.mass.mass * s.velocity.linear).sum();
    assert!(
        (momentum.x - rec.force_n.x * dt).abs() <= 1e-9 * rec.force_n.x * dt,
        "momentum {momentum}, F dt {}",
        rec.force_n.x * dt
    );
    assert!(momentum.y.abs() <= 1e-9 * rec.force_n.x * dt);
    // The right column is shielded: it did not move.
    for s in &states[n..] {
        assert_eq!(s.velocity.linear, DVec2::ZERO, "particle {}", s.index);
    }
}

#[test]
fn ramp_scales_the_force_with_time() {
    let (n, r, band, t) = (3, 0.05, 0.02, 1.0);
    let mut sim = columns(n, r, 0.0, band, t);
    let mut q = sim.world_mut().query::<&mut BackPressure>();
    for mut b in q.iter_mut(sim.world_mut()) {
        // From 1 kPa at t = 0 to 3 kPa at t = 1 ms (10 steps).
        b.pressure_pa = Ramp {
            start_s: 0.0,
            duration_s: 1e-3,
            from: 1000.0,
            to: 3000.0,
        };
    }
    let height = 2.0 * r * n as f64;
    for step in 0..12 {
        let time = sim.time().time;
        sim.step();
        let rec = sim.load_records()[0].1;
        let p = (1000.0 + 2000.0 * (time / 1e-3)).min(3000.0);
        assert!(
            (rec.pressure_pa - p).abs() <= 1e-9 * p && (rec.force_n.x - p * height * t).abs() <= 1e-9 * p * height,
            "step {step}: p {} vs {p}",
            rec.pressure_pa
        );
    }
}

/// The fill's top: the highest particle top.
fn top_of(sim: &mut Simulation) -> f64 {
    sabo_core::loads::back_pressure::fill_top(&sim.particle_ellipses())
}

/// Two columns of `n` discs as [`columns`], the front (right) one moving
/// up at `climb` m/s: a heap rising at the front above the back column.
fn climbing_front(n: usize, r: f64, p: f64, band: f64, t: f64, climb: f64) -> Simulation {
    let mut sim = columns(n, r, p, band, t);
    let mut q = sim.world_mut().query::<(&ParticleIndex, &mut Velocity)>();
    for (i, mut v) in q.iter_mut(sim.world_mut()) {
        if i.0 as usize >= n {
            v.linear = DVec2::new(0.0, climb);
        }
    }
    sim
}

/// The applied force and exposed height of the only load.
fn record(sim: &mut Simulation) -> LoadRecord {
    sim.load_records()[0].1
}

#[test]
fn loaded_height_stays_at_the_storage_sand_height_while_the_front_climbs() {
    let (n, r, p, band, t) = (6, 0.05, 30_000.0, 0.02, 0.8);
    let h_s = 2.0 * r * n as f64;
    let mut sim = climbing_front(n, r, p, band, t, 5.0);
    let mut q = sim.world_mut().query::<&BackPressure>();
    let load = *q.single(sim.world()).unwrap();
    assert_eq!(load.loaded_height_m(), h_s);
    assert!((top_of(&mut sim) - h_s).abs() <= 1e-15, "the columns start level");
    for step in 0..400 {
        sim.step();
        let rec = record(&mut sim);
        // Every band of [0, H_s] has an exposed particle (the back column
        // covers it) and some particle reaches H_s: the exposed height is
        // H_s and the force p H_s t, however high the front has climbed.
        assert!(
            (rec.exposed_height_m - h_s).abs() <= 1e-9 * h_s,
            "step {step}: exposed {} vs H_s {h_s}",
            rec.exposed_height_m
        );
        assert!(
            (rec.force_n.x - p * h_s * t).abs() <= 1e-9 * p * h_s * t,
            "step {step}: force {} vs p H_s t {}",
            rec.force_n.x,
            p * h_s * t
        );
        assert_eq!(rec.bands, (h_s / band).ceil() as u32, "step {step}");
    }
    // The front did climb, well above H_s ...
    let top = top_of(&mut sim);
    assert!(top > h_s + 0.15, "fill top {top}");
    // ... and the loaded particles are still the back column's: none of the
    // front particles, now beside and above the back column, is loaded.
    let states = sim.particle_states();
    let ellipses = sim.particle_ellipses();
    let mut scratch = sabo_core::loads::back_pressure::ExposureScratch::default();
    sabo_core::loads::back_pressure::expose(&load, &ellipses, &mut scratch);
    assert!(scratch.exposed.iter().all(|b| (b.particle as usize) < n));
    // The back column moved as one under p H_s t (it did not reach the
    // front column): it loaded only those particles.
    let back_momentum: f64 = states[..n].iter().map(|s| s.mass.mass * s.velocity.linear.x).sum();
    let dt = SimulationConfig::default().dt;
    assert!(
        (back_momentum - 400.0 * dt * p * h_s * t).abs() <= 1e-6 * back_momentum,
        "back momentum {back_momentum}"
    );
    // What the earlier definition (the range up to the fill's current top)
    // would load: the front particles above H_s, the force up to `top`.
    let following = BackPressure { top_m: top, ..load };
    sabo_core::loads::back_pressure::expose(&following, &ellipses, &mut scratch);
    let height: f64 = scratch.exposed.iter().map(|b| b.height_m).sum();
    assert!(height > h_s + 0.15, "{height}");
    assert!(scratch.exposed.iter().any(|b| b.particle as usize >= n));
}

#[test]
fn a_checkpoint_keeps_the_storage_sand_height() {
    let (n, r, p, band, t) = (6, 0.05, 30_000.0, 0.02, 0.8);
    let h_s = 2.0 * r * n as f64;
    let mut straight = climbing_front(n, r, p, band, t, 5.0);
    let mut first = climbing_front(n, r, p, band, t, 5.0);
    for _ in 0..200 {
        straight.step();
        first.step();
    }
    assert!(
        top_of(&mut first) > h_s + 0.05,
        "the front climbed before the checkpoint"
    );
    let bytes = first.checkpoint().unwrap().to_bytes();
    // A resumed run's world is built afresh: a stage's load does not exist
    // in it yet (it was switched on before the checkpoint), so the load
    // with its fixed range comes from the checkpoint alone. Built with a
    // range of a different height to show it is replaced.
    let mut resumed = climbing_front(n, r, p, band, t, 5.0);
    let mut q = resumed.world_mut().query::<&mut BackPressure>();
    for mut b in q.iter_mut(resumed.world_mut()) {
        b.top_m = 9.0;
    }
    resumed.restore(&Checkpoint::from_bytes(&bytes).unwrap()).unwrap();
    let mut q = resumed.world_mut().query::<&BackPressure>();
    let loads: Vec<BackPressure> = q.iter(resumed.world()).copied().collect();
    assert_eq!(loads.len(), 1);
    assert_eq!(
        loads[0].top_m, h_s,
        "the range's top is the saved one, not the fill's top"
    );
    assert_eq!(loads[0].loaded_height_m(), h_s);
    for step in 0..200 {
        straight.step();
        resumed.step();
        let rec = record(&mut resumed);
        assert_eq!(rec, record(&mut straight), "step {step}");
        assert!((rec.force_n.x - p * h_s * t).abs() <= 1e-9 * p * h_s * t);
    }
    assert_eq!(resumed.particle_states(), straight.particle_states());
}
