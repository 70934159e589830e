//! Spawning: turns a resolved, validated scenario into a
//! [`sabo_core::Simulation`]: the material table, the walls by name, the
//! particles, and the settings (time step, law, integrator, end).

use std::collections::BTreeMap;

use sabo_core::{
    BuildError, ContactLaw, DVec2, DampingMass, GuardLimits, Integrator, Material, MaterialId, RestCriterion,
    RunControl, Simulation, SimulationConfig, Stiffness, StiffnessClamp, TensionRule, WallSpec,
};
use sabo_geom::ContactMethod;

use crate::schema::*;

/// A wall as it enters the world, with its name.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedWall {
    /// The wall's name: `bottom`, `left`, `right`, `top` for the rectangle,
    /// else its `frame.walls` name.
    pub name: String,
    /// Its field path, for messages.
    pub path: String,
    /// The wall for the core.
    pub spec: WallSpec,
    /// Its segment (the fill on its left).
    pub segment: sabo_geom::Wall,
}

/// The core's material table: the particle material first (index 0, named
/// `"fill"`), then the wall materials in name order; and the index of each
/// name.
pub fn materials(s: &Scenario) -> (Vec<Material>, BTreeMap<String, MaterialId>) {
    let m = &s.material;
    let mut table = vec![Material {
        density: m.density.si(),
        youngs_modulus: m.youngs_modulus.si(),
        poisson_ratio: m.poisson_ratio,
        friction: m.friction,
    }];
    let mut ids = BTreeMap::from([(FILL_MATERIAL.to_string(), MaterialId(0))]);
    for (name, w) in &s.wall_materials {
        ids.insert(name.clone(), MaterialId(table.len() as u16));
        table.push(Material {
            // Walls have no mass; the density is not used.
            density: 0.0,
            youngs_modulus: w.youngs_modulus.si(),
            poisson_ratio: w.poisson_ratio,
            friction: w.friction,
        });
    }
    (table, ids)
}

fn point(p: (crate::units::Length, crate::units::Length)) -> DVec2 {
    DVec2::new(p.0.si(), p.1.si())
}

/// The walls in world order: the rectangle's (bottom, left, right, top,
/// those present), then `frame.walls`. Walls of zero length or an unknown
/// material are left out (validation reports them).
pub fn walls(s: &Scenario) -> Vec<NamedWall> {
    let (_, ids) = materials(s);
    let mut out = Vec::new();
    let mut push = |name: &str, path: String, start: DVec2, end: DVec2, material: &str, eff: Option<f64>| {
        let (Some(&material), Some(segment)) = (ids.get(material), sabo_geom::Wall::new(start, end)) else {
            return;
        };
        let mut spec = WallSpec::fixed(start, end, material);
        spec.effective_length = eff;
        out.push(NamedWall {
            name: name.to_string(),
            path,
            spec,
            segment,
        });
    };
    if let Some(r) = &s.frame.rectangle {
        let (x0, y0) = (r.origin.0.si(), r.origin.1.si());
        let (x1, y1) = (x0 + r.width.si(), y0 + r.height.si());
        let (a, b, c, d) = (
            DVec2::new(x0, y0),
            DVec2::new(x1, y0),
            DVec2::new(x1, y1),
            DVec2::new(x0, y1),
        );
        let eff = r.effective_length.map(|l| l.si());
        // Each from start to end with the inside on its left.
        for (name, on, start, end) in [
            ("bottom", r.bottom, a, b),
            ("left", r.left, d, a),
            ("right", r.right, b, c),
            ("top", r.top, c, d),
        ] {
            if on {
                push(name, "frame.rectangle".to_string(), start, end, &r.material, eff);
            }
        }
    }
    for (k, w) in s.frame.walls.iter().enumerate() {
        push(
            &w.name,
            format!("frame.walls[{k}]"),
            point(w.start),
            point(w.end),
            &w.material,
            w.effective_length.map(|l| l.si()),
        );
    }
    out
}

/// The core's settings for `s`; `threads` as in
/// [`SimulationConfig::threads`].
pub fn simulation_config(s: &Scenario, threads: Option<usize>) -> SimulationConfig {
    let c = &s.contact;
    let law = ContactLaw {
        stiffness: match c.stiffness {
            StiffnessChoice::Paper => Stiffness::Paper,
            StiffnessChoice::Constant { normal } => Stiffness::Constant { normal: normal.si() },
        },
        shear_ratio: s.material.shear_ratio,
        damping_ratio: c.damping_ratio,
        damping_mass: match c.damping_mass {
            DampingMassChoice::Element => DampingMass::Element,
            DampingMassChoice::Reduced => DampingMass::Reduced,
        },
        tension: match c.tension {
            TensionChoice::Spring => TensionRule::Spring,
            TensionChoice::TotalForce => TensionRule::TotalForce,
        },
        clamp: StiffnessClamp {
            min_x: c.clamp.min_x,
            max_x: c.clamp.max_x,
        },
    };
    SimulationConfig {
        dt: s.time.dt.si(),
        gravity: s.gravity.vector(),
        rolling: c.rolling.map(|r| sabo_core::RollingResistance {
            coefficient: r.coefficient,
            damping_ratio: r.damping_ratio,
        }),
        local_damping: s.time.local_damping.unwrap_or(0.0),
        thickness: s.thickness.si(),
        law,
        integrator: match s.time.integrator {
            IntegratorChoice::SymplecticEuler => Integrator::SymplecticEuler,
            IntegratorChoice::VelocityVerlet => Integrator::VelocityVerlet,
        },
        method: match c.method {
            MethodChoice::Implicit => ContactMethod::Implicit,
            MethodChoice::PaperRay => ContactMethod::PaperRay,
        },
        control: RunControl {
            rest: s.end.rest.map(|r| RestCriterion {
                energy_ratio: r.energy_ratio,
                force_ratio: r.force_ratio,
                hold_time: r.hold_time.si(),
                min_time: r.min_time.si(),
            }),
            time_limit: s.end.time_limit.si(),
        },
        threads,
        guards: GuardLimits {
            max_overlap_ratio: s.guards.max_overlap_ratio,
            frame_margin: s.guards.frame_margin,
            energy_growth: s.guards.energy_growth,
        },
        ..SimulationConfig::default()
    }
}

/// The prescribed motion of each of `particles` (from the packings of
/// `origins`): an explicit particle's `motion`, or fixed below a packing's
/// `fixed_below`; empty when there is none at all, so that a scenario
/// without them builds the world it always did.
pub fn motions(
    s: &Scenario,
    particles: &[sabo_core::ParticleSpec],
    origins: &[crate::packing::Origin],
) -> Vec<Option<sabo_core::Velocity>> {
    let out: Vec<Option<sabo_core::Velocity>> = particles
        .iter()
        .zip(origins)
        .map(|(p, o)| match s.fill.get(o.packing) {
            Some(Packing::Explicit(e)) => e.particles.get(o.index).and_then(|d| d.motion).map(|m| match m {
                Motion::Fixed => sabo_core::Velocity::default(),
                Motion::Prescribed {
                    velocity,
                    angular_velocity,
                } => sabo_core::Velocity {
                    linear: DVec2::new(velocity.0.si(), velocity.1.si()),
                    angular: angular_velocity.si(),
                },
            }),
            Some(packing) => packing
                .fixed_below()
                .filter(|h| p.position.y < h.si())
                .map(|_| sabo_core::Velocity::default()),
            None => None,
        })
        .collect();
    if out.iter().all(Option::is_none) {
        Vec::new()
    } else {
        out
    }
}

/// A world for `s` with the given particles and walls.
pub fn simulation(
    s: &Scenario,
    particles: &[sabo_core::ParticleSpec],
    walls: &[NamedWall],
    threads: Option<usize>,
) -> Result<Simulation, BuildError> {
    let (table, _) = materials(s);
    let mut sim = Simulation::new(simulation_config(s, threads), table);
    for w in walls {
        sim.add_wall(w.spec)?;
    }
    // A wall a stage adds is absent until then.
    let added: Vec<&str> = s.added_walls().collect();
    for (k, w) in walls.iter().enumerate() {
        if added.contains(&w.name.as_str()) {
            sim.remove_wall(k as u32);
        }
    }
    for p in particles {
        sim.add_particle(*p)?;
    }
    Ok(sim)
}
