//! The packings: counts and placement of lattices, reproducibility and
//! no-overlap of the random ones, distributions within their bounds.

use sabo_scenario::packing::half_extents;
use sabo_scenario::{LoadedScenario, load_str};

fn scenario(fill: &str, frame: &str) -> String {
    format!(
        r#"(
    name: "t",
    material: (density: "2690 kg/m^3", youngs_modulus: "73.5 MPa", poisson_ratio: 0.3, shear_ratio: 0.25, friction: 0.5),
    frame: ({frame}),
    fill: [{fill}],
)"#
    )
}

fn load(fill: &str) -> LoadedScenario {
    let src = scenario(fill, r#"rectangle: (width: "2 m", height: "4 m")"#);
    load_str(&src, "t.ron").unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn square_lattice_is_centred_and_counts_rows() {
    let l = load(r#"Lattice(grain: Circle(radius: "5 cm"), spacing: Gap(x: "2 cm", y: "2 cm"), height: "1 m")"#);
    // Pitch 12 cm; (2 - 0.1) / 0.12 = 15.8 -> 16 columns, spanning 15 * 0.12
    // + 0.1 = 1.9 m, so 5 cm margins. First row at 5 + 2 = 7 cm; rows while
    // the top (y + 5 cm) <= 1 m: y = 0.07 + 0.12 k <= 0.95 -> k <= 7, 8 rows.
    assert_eq!(l.particles.len(), 16 * 8);
    let p0 = &l.particles[0];
    assert!((p0.position.x - 0.1).abs() < 1e-12 && (p0.position.y - 0.07).abs() < 1e-12);
    let last = l.particles.last().unwrap();
    assert!((last.position.x - 1.9).abs() < 1e-12 && (last.position.y - (0.07 + 7.0 * 0.12)).abs() < 1e-12);
}

#[test]
fn staggered_rows_take_the_half_pitch_places_that_fit() {
    let l = load(
        r#"Lattice(grain: Circle(radius: "5 cm"), arrangement: Staggered, spacing: Pitch(x: "20 cm", y: "20 cm"), count: 19)"#,
    );
    // 10 columns at x = 0.1 .. 1.9; the shifted row at 0.2 .. 1.8 (9).
    let rows: Vec<_> = l.particles.iter().map(|p| p.position.y).collect();
    assert_eq!(rows.iter().filter(|&&y| (y - rows[0]).abs() < 1e-12).count(), 10);
    let odd: Vec<f64> = l.particles[10..].iter().map(|p| p.position.x).collect();
    assert_eq!(odd.len(), 9);
    for (k, x) in odd.iter().enumerate() {
        assert!((x - (0.2 + 0.2 * k as f64)).abs() < 1e-12);
    }
}

#[test]
fn rotated_lattice_uses_the_rotated_bounding_box() {
    let l = load(
        r#"Lattice(grain: Ellipse(a: "10 cm", b: "5 cm"), angle: Fixed("90 deg"), spacing: Gap(x: "1 cm", y: "1 cm"), count: 3)"#,
    );
    // Upright: 10 cm wide boxes, so pitch 11 cm; first row 10 + 1 cm up.
    let xs: Vec<f64> = l.particles.iter().map(|p| p.position.x).collect();
    assert!((xs[1] - xs[0] - 0.11).abs() < 1e-12, "{xs:?}");
    assert!((l.particles[0].position.y - 0.11).abs() < 1e-12);
}

#[test]
fn random_placement_is_reproducible_and_clear_of_everything() {
    let fill = |seed: u64| {
        format!(
            r#"Random(grain: EqualArea(radius: "5 cm", aspect_ratio: 3.0), count: 60, min_gap: "1 cm", seed: {seed})"#
        )
    };
    let a = load(&fill(1));
    let b = load(&fill(1));
    let c = load(&fill(2));
    assert_eq!(a.particles, b.particles);
    assert_ne!(a.particles, c.particles);
    // The loader already rejects overlaps; check the gap itself: each pair's
    // inflated ellipses (by 0.5 cm) do not touch.
    let e: Vec<_> = a
        .particles
        .iter()
        .map(|p| sabo_geom::Ellipse::new(p.position, p.shape.a, p.shape.b, p.angle))
        .collect();
    for i in 0..e.len() {
        for j in i + 1..e.len() {
            assert!(!sabo_scenario::packing::touches(&e[i], &e[j], 0.01), "{i} {j}");
        }
    }
    // Orientations are spread over [0, pi).
    let angles: Vec<f64> = a.particles.iter().map(|p| p.angle).collect();
    assert!(angles.iter().all(|t| (0.0..std::f64::consts::PI).contains(t)));
    assert!(angles.iter().cloned().fold(0.0, f64::max) > 2.5 && angles.iter().cloned().fold(9.0, f64::min) < 0.6);
}

#[test]
fn natural_pile_has_random_orientations_inside_its_cells() {
    let l = load(r#"NaturalPile(grain: EqualArea(radius: "7 cm", aspect_ratio: 2.0), count: 30, gap: "1 cm")"#);
    assert_eq!(l.particles.len(), 30);
    // Cells 2a + 1 cm = 20.8 cm: 9 per row.
    let cell = 2.0 * 0.07 * 2f64.sqrt() + 0.01;
    for (k, p) in l.particles.iter().enumerate() {
        let (row, col) = (k / 9, k % 9);
        let yc = (row as f64 + 0.5) * cell;
        let xc = 0.5 * (2.0 - 9.0 * cell) + (col as f64 + 0.5) * cell;
        let (hx, hy) = half_extents(p.shape.a, p.shape.b, p.angle);
        assert!((p.position.x - xc).abs() + hx <= 0.5 * cell - 0.005 + 1e-12, "{k}");
        assert!((p.position.y - yc).abs() + hy <= 0.5 * cell - 0.005 + 1e-12, "{k}");
        assert_eq!(p.velocity.linear, sabo_core::DVec2::ZERO);
    }
}

#[test]
fn distributions_stay_within_their_bounds() {
    let l = load(
        r#"Random(grain: Distribution(radius: Normal(mean: "4 cm", std_dev: "1 cm", min: "3 cm", max: "5 cm"), aspect_ratio: Uniform(min: 1.0, max: 4.0)), count: 100)"#,
    );
    for p in &l.particles {
        let r = (p.shape.a * p.shape.b).sqrt();
        let k = p.shape.a / p.shape.b;
        assert!((0.03 - 1e-12..=0.05 + 1e-12).contains(&r), "{r}");
        assert!((1.0 - 1e-12..=4.0 + 1e-12).contains(&k), "{k}");
    }
    let mean_r = l.particles.iter().map(|p| (p.shape.a * p.shape.b).sqrt()).sum::<f64>() / 100.0;
    // Truncated symmetric normal: mean 4 cm; sd of the mean about 0.8 mm.
    assert!((mean_r - 0.04).abs() < 0.003, "{mean_r}");
}

#[test]
fn random_placement_avoids_general_walls() {
    let src = scenario(
        r#"Random(grain: Circle(radius: "4 cm"), count: 20, region: (x_min: "0 m", x_max: "1 m", y_min: "0 m", y_max: "1 m"))"#,
        r#"walls: [
            Wall(name: "floor", start: ("0 m", "0 m"), end: ("1 m", "0 m")),
            Wall(name: "ramp", start: ("1 m", "0.5 m"), end: ("0 m", "0.2 m")),
        ]"#,
    );
    let l = load_str(&src, "t.ron").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(l.particles.len(), 20);
    assert_eq!(l.walls.len(), 2);
    // No particle touches a wall (a particle on the ramp's back side past
    // its end does not touch it, as a finite segment defines).
    for p in &l.particles {
        let e = sabo_geom::Ellipse::new(p.position, p.shape.a, p.shape.b, p.angle);
        for w in &l.walls {
            assert!(
                sabo_geom::ellipse_wall(&e, &w.segment).is_none(),
                "{:?} {}",
                p.position,
                w.name
            );
        }
    }
}

#[test]
fn the_world_gets_the_scenario_s_bodies() {
    let l = load(r#"Lattice(grain: Circle(radius: "5 cm"), spacing: Gap(x: "2 cm", y: "2 cm"), count: 7)"#);
    let mut sim = l.simulation(Some(1)).unwrap();
    assert_eq!(sim.particle_count(), 7);
    assert_eq!(sim.wall_loads().len(), 3);
    let w = l.total_weight();
    assert!((sim.total_weight() - w).abs() < 1e-9 * w);
}
