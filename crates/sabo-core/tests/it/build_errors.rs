//! Bad bodies are refused with an error, never a panic.

use sabo_core::*;

#[test]
fn bad_bodies_are_refused() {
    let mut sim = Simulation::new(SimulationConfig::default(), vec![Material::paper_fill()]);
    let ok = ParticleSpec::new(Shape::circle(0.07), DVec2::ZERO, 0.0, MaterialId(0));
    assert!(sim.add_particle(ok).is_ok());
    for shape in [
        Shape { a: -0.1, b: 0.05 },
        Shape { a: 0.1, b: 0.0 },
        Shape { a: f64::NAN, b: 0.05 },
    ] {
        let e = sim.add_particle(ParticleSpec { shape, ..ok }).unwrap_err();
        assert!(matches!(e, BuildError::Invalid(_)), "{e}");
        assert!(e.to_string().contains("semi-axes"), "{e}");
    }
    let e = sim
        .add_particle(ParticleSpec {
            position: DVec2::new(f64::INFINITY, 0.0),
            ..ok
        })
        .unwrap_err();
    assert!(matches!(e, BuildError::Invalid(_)), "{e}");
    assert_eq!(
        sim.add_particle(ParticleSpec {
            material: MaterialId(3),
            ..ok
        })
        .unwrap_err(),
        BuildError::UnknownMaterial(3)
    );
    assert_eq!(
        sim.add_wall(WallSpec::fixed(DVec2::X, DVec2::X, MaterialId(0)))
            .unwrap_err(),
        BuildError::ZeroLengthWall
    );
    assert_eq!(sim.particle_count(), 1, "refused bodies are not added");
}

#[test]
fn a_too_large_time_step_is_warned_about() {
    let config = SimulationConfig {
        dt: 1e-2,
        ..SimulationConfig::default()
    };
    let mut sim = Simulation::new(config, vec![Material::paper_fill()]);
    sim.add_particle(ParticleSpec::new(Shape::circle(0.07), DVec2::ZERO, 0.0, MaterialId(0)))
        .unwrap();
    // Example 1's disc: m = 41.4 kg, k_max = 6.2e7 N/m: dt_crit = 1.6e-3 s.
    let crit = sim.critical_time_step();
    assert!((crit - 1.64e-3).abs() < 0.02e-3, "{crit}");
    sim.step();
    assert_eq!(sim.diagnostics().warnings.len(), 1, "{:?}", sim.diagnostics().warnings);
    let mut fine = Simulation::new(SimulationConfig::default(), vec![Material::paper_fill()]);
    fine.add_particle(ParticleSpec::new(Shape::circle(0.07), DVec2::ZERO, 0.0, MaterialId(0)))
        .unwrap();
    fine.step();
    assert!(fine.diagnostics().warnings.is_empty());
}

#[test]
fn a_stiff_wall_only_stiffens_particle_wall_contacts() {
    let fill = Material::paper_fill();
    let steel = Material {
        youngs_modulus: 2.0e11,
        poisson_ratio: 0.3,
        ..fill
    };
    let mut sim = Simulation::new(SimulationConfig::default(), vec![fill, steel]);
    sim.add_particle(ParticleSpec::new(
        Shape::circle(0.07),
        DVec2::new(0.0, 1.0),
        0.0,
        MaterialId(0),
    ))
    .unwrap();
    let k_fill = sim.max_stiffness();
    sim.add_wall(WallSpec::fixed(
        DVec2::new(-1.0, 0.0),
        DVec2::new(1.0, 0.0),
        MaterialId(1),
    ))
    .unwrap();
    let k_wall = sim.max_stiffness();
    // Against a rigid wall only the particle's compliance is left: the
    // stiffness doubles (not the steel-steel value, which no pair reaches).
    let ratio = k_wall / k_fill;
    let expected = 2.0 / (1.0 + steel.compliance() / fill.compliance());
    assert!((ratio - expected).abs() < 1e-12, "{ratio} vs {expected}");
}
