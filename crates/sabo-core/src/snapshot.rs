//! The per-step snapshot of every body, indexed by [`crate::ParticleIndex`]
//! and [`crate::WallIndex`]: what the broad phase, narrow phase and force
//! law read about a contact's partner, without random access into the ECS.

use bevy_ecs::change_detection::ContiguousRef;
use bevy_ecs::prelude::*;
use glam::DVec2;
use sabo_geom::Ellipse;

use crate::{Displacement, MassProperties, MaterialId, ParticleId, ParticleIndex, Pose, Shape, WallBody, WallIndex};

/// What the contact law reads of a particle besides its shape: its last
/// displacement, its mass and its material, side by side, so that a
/// contact finds the three of each body in one place (one bounds check
/// and one cache line, where three arrays took three of each).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SnapshotBody {
    /// The displacement over the last step.
    pub displacement: Displacement,
    /// The mass (kg).
    pub mass: f64,
    /// The material.
    pub material: MaterialId,
}

/// Particles by index: shape at the current pose, last displacement, mass
/// and material, as at the start of the step (the integration writes the
/// next step's pose and displacement as it moves each particle; the first
/// system of a step copies whatever else changed).
#[derive(Resource, Clone, Debug, Default)]
pub struct BodySnapshot {
    /// Each particle's ellipse at its current pose.
    pub ellipse: Vec<Ellipse>,
    /// Each particle's displacement over the last step, mass and material.
    pub body: Vec<SnapshotBody>,
    /// Each particle's stable id ([`crate::ParticleId`]), by index.
    pub id: Vec<u32>,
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
            self.body.resize(n, SnapshotBody::default());
            self.id.resize(n, 0);
        }
    }
}

/// Walls by index.
#[derive(Resource, Clone, Debug, Default)]
pub struct WallSnapshot(pub Vec<WallBody>);

/// What the snapshot copies of a particle, with the change ticks of
/// every component it keeps (the id never changes after the spawn, which
/// adds the index as well).
type Copied = (
    &'static ParticleId,
    Ref<'static, ParticleIndex>,
    Ref<'static, Shape>,
    Ref<'static, Pose>,
    Ref<'static, Displacement>,
    Ref<'static, MassProperties>,
    Ref<'static, MaterialId>,
);

/// Brings [`BodySnapshot`] up to date and copies every wall into
/// [`WallSnapshot`] (first system of [`crate::SimSet::BroadPhase`]).
///
/// The integration writes each particle's new pose and displacement into
/// the snapshot as it moves it ([`crate::integrate::integrate`]), and the
/// core writes its components without change detection, so only what
/// changed otherwise is copied here: new particles (a component added
/// counts as changed), a restored checkpoint, a reordering (every
/// particle's index changed), a particle a program moved or resized
/// between steps.
///
/// The kept components carry bevy's summary tick (`#[component(summary_tick)]`:
/// the latest change to any row of a table's column), so a table in which
/// none of them changed is skipped without looking at its rows: a step in
/// a settled world reads no particle. In a table where one did, each row's
/// change ticks say which particles to copy, as bevy's `Changed` filter
/// would.
pub fn take_snapshot(
    mut bodies: ResMut<BodySnapshot>,
    mut walls: ResMut<WallSnapshot>,
    all: Query<(), With<ParticleIndex>>,
    particles: Query<Copied>,
    wall_query: Query<(&WallIndex, &WallBody)>,
) {
    let bodies = bodies.bypass_change_detection();
    bodies.resize(all.iter().len());
    let tables = particles
        .contiguous_iter()
        .expect("the particle components are table components, so the query is dense");
    for (id, index, shape, pose, disp, mass, material) in tables {
        let (index, index_ticks) = ContiguousRef::split(index);
        let (shape, shape_ticks) = ContiguousRef::split(shape);
        let (pose, pose_ticks) = ContiguousRef::split(pose);
        let (disp, disp_ticks) = ContiguousRef::split(disp);
        let (mass, mass_ticks) = ContiguousRef::split(mass);
        let (material, material_ticks) = ContiguousRef::split(material);
        let ticks = [
            &index_ticks,
            &shape_ticks,
            &pose_ticks,
            &disp_ticks,
            &mass_ticks,
            &material_ticks,
        ];
        // `None` (no summary tick) counts as changed: look at the rows.
        if ticks.iter().all(|t| t.summary_tick_is_changed() == Some(false)) {
            continue;
        }
        let (last_run, this_run) = (index_ticks.last_run(), index_ticks.this_run());
        for r in 0..index.len() {
            if !ticks.iter().any(|t| t.changed()[r].is_newer_than(last_run, this_run)) {
                continue;
            }
            let k = index[r].0 as usize;
            bodies.id[k] = id[r].0;
            bodies.ellipse[k] = pose[r].ellipse(&shape[r]);
            bodies.body[k] = SnapshotBody {
                displacement: disp[r],
                mass: mass[r].mass,
                material: material[r],
            };
        }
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
