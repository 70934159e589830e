//! The back pressure applies `p` times the exposed height times the
//! thickness, to the outermost particles only, and the momentum the
//! particles gain in one step is exactly that force.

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
    sim.world_mut().spawn((
        BackPressure {
            side: Side::Left,
            pressure_pa: Ramp::constant(p),
            band_height_m: band,
            bottom_m: 0.0,
            top_m: None,
        },
        LoadRecord::default(),
        LoadLabel("test".into()),
    ));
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
