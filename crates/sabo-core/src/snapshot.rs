//! The per-step snapshot of every body, indexed by [`crate::ParticleIndex`]
//! and [`crate::WallIndex`]: what the broad phase, narrow phase and force
//! law read about a contact's partner, without random access into the ECS.

use bevy_ecs::prelude::*;
use glam::DVec2;
use sabo_geom::Ellipse;

use crate::{Displacement, MassProperties, MaterialId, ParticleIndex, Pose, Shape, WallBody, WallIndex};

/// Particles by index: shape at the current pose, last displacement, mass
/// and material. Rebuilt at the start of every step.
#[derive(Resource, Clone, Debug, Default)]
pub struct BodySnapshot {
    /// Each particle's ellipse at its current pose.
    pub ellipse: Vec<Ellipse>,
    /// Each particle's displacement over the last step.
    pub displacement: Vec<Displacement>,
    /// Each particle's mass (kg).
    pub mass: Vec<f64>,
    /// Each particle's material.
    pub material: Vec<MaterialId>,
}

impl BodySnapshot {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.ellipse.len()
    }

    /// True when there are no particles.
    pub fn is_empty(&self) -> bool {
        self.ellipse.is_empty()
    }

    pub(crate) fn resize(&mut self, n: usize) {
        if self.ellipse.len() != n {
            self.ellipse.resize(n, Ellipse::circle(DVec2::ZERO, 1.0));
            self.displacement.resize(n, Displacement::default());
            self.mass.resize(n, 0.0);
            self.material.resize(n, MaterialId::default());
        }
    }
}

/// Walls by index.
#[derive(Resource, Clone, Debug, Default)]
pub struct WallSnapshot(pub Vec<WallBody>);

/// Copies every particle into [`BodySnapshot`] and every wall into
/// [`WallSnapshot`] (first system of [`crate::SimSet::BroadPhase`]).
pub fn take_snapshot(
    mut bodies: ResMut<BodySnapshot>,
    mut walls: ResMut<WallSnapshot>,
    particles: Query<(
        &ParticleIndex,
        &Shape,
        &Pose,
        &Displacement,
        &MassProperties,
        &MaterialId,
    )>,
    wall_query: Query<(&WallIndex, &WallBody)>,
) {
    let bodies = bodies.bypass_change_detection();
    bodies.resize(particles.iter().len());
    for (idx, shape, pose, disp, mass, material) in &particles {
        let k = idx.0 as usize;
        bodies.ellipse[k] = pose.ellipse(shape);
        bodies.displacement[k] = *disp;
        bodies.mass[k] = mass.mass;
        bodies.material[k] = *material;
    }
    let walls = walls.bypass_change_detection();
    walls.0.clear();
    walls.0.resize(wall_query.iter().len(), placeholder_wall());
    for (idx, w) in &wall_query {
        walls.0[idx.0 as usize] = *w;
    }
}

fn placeholder_wall() -> WallBody {
    WallBody {
        segment: sabo_geom::Wall {
            start: DVec2::ZERO,
            end: DVec2::X,
            normal: DVec2::Y,
        },
        material: MaterialId(0),
        effective_length: None,
        velocity: DVec2::ZERO,
        displacement: DVec2::ZERO,
        active: false,
    }
}
