//! The scenario file's schema: what a `.ron` scenario may say, with the
//! defaults of every optional field (docs/scenario.md is the reference).
//!
//! Every struct denies unknown fields. Dimensional values are [`Quantity`](crate::units::Quantity)
//! strings with units ([`crate::units`]); dimensionless ones (Poisson's
//! ratio, friction, aspect ratios, counts) are plain numbers. Fields whose
//! default does not depend on anything else get it from serde, so a
//! deserialized [`Scenario`] already holds them; fields whose default depends
//! on other fields (a packing's region, its first row, its seed) are
//! `Option`s that [`crate::resolve`] fills in. A resolved scenario has every
//! such option set and is written back in SI units.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::units::{Acceleration, Angle, AngularVelocity, Density, Length, Pressure, Stiffness, Time, Velocity};

/// The name by which walls refer to the particle material.
pub(crate) const FILL_MATERIAL: &str = "fill";

/// A complete scenario: material, frame, fill, loads, time stepping,
/// contact law, end condition and outputs.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name of the scenario; the default results folder is
    /// `results/<name>/`. Letters, digits, `-`, `_` and `.`.
    pub name: String,
    /// Free text: what the scenario is and the interpretation chosen.
    #[serde(default)]
    pub description: String,
    /// Master seed of every random choice (packings derive theirs from it).
    #[serde(default)]
    pub seed: u64,
    /// Slab thickness `t`; masses and stiffnesses are per this thickness.
    /// Default 1 m.
    #[serde(default = "defaults::thickness")]
    pub thickness: Length,
    /// Gravity: a magnitude acting along -y (`"9.80665 m/s^2"`), or a
    /// vector `(gx, gy)` (`("1.7 m/s^2", "-9.66 m/s^2")`: a tilted world,
    /// e.g. an incline). Default 9.80665 m/s^2 along -y.
    #[serde(default = "defaults::gravity")]
    pub gravity: Gravity,
    /// The particle material.
    pub material: ParticleMaterial,
    /// Wall materials by name; walls name one of these or `"fill"` (the
    /// particle material). Default: none.
    #[serde(default)]
    pub wall_materials: BTreeMap<String, WallMaterial>,
    /// The walls.
    pub frame: Frame,
    /// How particles are generated: a list of packings, all in one world.
    pub fill: Vec<Packing>,
    /// Boundary loads acting from the start (e.g. a servo wall); loads
    /// that switch on later go in a stage. Default: none.
    #[serde(default)]
    pub loads: Vec<Load>,
    /// The run in stages, each with its own end condition, walls removed
    /// and loads switched on at its start, and its own results. Default:
    /// none, one run to `end`.
    #[serde(default)]
    pub stages: Vec<Stage>,
    /// Time step and integrator.
    #[serde(default)]
    pub time: TimeSettings,
    /// Contact-law options.
    #[serde(default)]
    pub contact: ContactSettings,
    /// When the run ends.
    #[serde(default)]
    pub end: EndCondition,
    /// What the run writes.
    #[serde(default)]
    pub output: OutputSettings,
    /// When the run saves checkpoints (`sabo resume` continues from them).
    #[serde(default)]
    pub checkpoint: CheckpointSettings,
    /// The numerical guards that stop a run going wrong.
    #[serde(default)]
    pub guards: GuardSettings,
    /// Run the scenario as an ensemble over seeds by default (`sabo run`
    /// without `--seeds`). Default: none, one run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ensemble: Option<EnsembleSettings>,
    /// What the user knows of the fill's strength, for the reference
    /// coefficients of the report (Jaky, Rankine, Coulomb;
    /// docs/outputs.md): e.g. `reference: (friction_angle: "32 deg",
    /// wall_friction_angle: "20 deg")`. Default: none, the report falls
    /// back to `atan(mu)` of the contacts and says so.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reference: Option<ReferenceAngles>,
}

/// Gravity as the scenario gives it: a magnitude along -y, or a vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Gravity {
    /// A magnitude (>= 0) acting along -y: the paper's, and every scenario's
    /// before gravity could be a vector; written back as it was read.
    Down(Acceleration),
    /// The vector `(gx, gy)`.
    Vector(Acceleration, Acceleration),
}

impl Gravity {
    /// The acceleration vector (m/s^2).
    pub fn vector(&self) -> sabo_core::DVec2 {
        match self {
            Self::Down(g) => sabo_core::DVec2::new(0.0, -g.si()),
            Self::Vector(x, y) => sabo_core::DVec2::new(x.si(), y.si()),
        }
    }

    /// Its magnitude `|g|` (m/s^2).
    pub fn si(&self) -> f64 {
        match self {
            Self::Down(g) => g.si(),
            Self::Vector(..) => self.vector().length(),
        }
    }
}

impl Serialize for Gravity {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Self::Down(g) => g.serialize(s),
            Self::Vector(x, y) => (x, y).serialize(s),
        }
    }
}

impl<'de> Deserialize<'de> for Gravity {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        use serde::de::value::{F64Deserializer, I64Deserializer, StrDeserializer, U64Deserializer};
        use serde::de::{Error, SeqAccess, Visitor};
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Gravity;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(
                    "an acceleration with its unit (along -y, e.g. \"9.80665 m/s^2\") or a vector of two, \
                     e.g. (\"1.7 m/s^2\", \"-9.66 m/s^2\")",
                )
            }
            fn visit_str<E: Error>(self, v: &str) -> Result<Gravity, E> {
                Acceleration::deserialize(StrDeserializer::<E>::new(v)).map(Gravity::Down)
            }
            // A bare number: the quantity's own message (a unit is needed).
            fn visit_f64<E: Error>(self, v: f64) -> Result<Gravity, E> {
                Acceleration::deserialize(F64Deserializer::<E>::new(v)).map(Gravity::Down)
            }
            fn visit_i64<E: Error>(self, v: i64) -> Result<Gravity, E> {
                Acceleration::deserialize(I64Deserializer::<E>::new(v)).map(Gravity::Down)
            }
            fn visit_u64<E: Error>(self, v: u64) -> Result<Gravity, E> {
                Acceleration::deserialize(U64Deserializer::<E>::new(v)).map(Gravity::Down)
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Gravity, A::Error> {
                let two = "a vector of two accelerations (gx, gy)";
                let x = seq
                    .next_element::<Acceleration>()?
                    .ok_or_else(|| A::Error::invalid_length(0, &two))?;
                let y = seq
                    .next_element::<Acceleration>()?
                    .ok_or_else(|| A::Error::invalid_length(1, &two))?;
                if seq.next_element::<serde::de::IgnoredAny>()?.is_some() {
                    return Err(A::Error::invalid_length(3, &two));
                }
                Ok(Gravity::Vector(x, y))
            }
        }
        d.deserialize_any(V)
    }
}

/// The fill's friction angle and the wall friction angle, when the user
/// knows them (from `sabo repose`, which measures the angle of repose of
/// the scenario's grains, or from laboratory tests).
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReferenceAngles {
    /// The fill's friction angle `phi`, in `[0, 90 deg)`. Default: none,
    /// `atan(mu)` of the particle material.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub friction_angle: Option<Angle>,
    /// The wall friction angle `delta` (Coulomb's `Ka`), in `[0, 90 deg)`.
    /// Default: none, `atan(mu_w)` of the side walls' contacts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wall_friction_angle: Option<Angle>,
}

/// An ensemble over seeds: the scenario run once per seed, every random
/// choice (initial velocities, random packings and orientations) drawn
/// anew, and its results gathered as statistics over the seeds
/// (docs/ensembles.md).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EnsembleSettings {
    /// How many seeds (members), `1..=``MAX_ENSEMBLE_SEEDS`: member `k`
    /// (from 0) runs with the scenario's `seed` plus `k`, and every
    /// packing's own `seed`, where one is set, plus `k`.
    pub seeds: u32,
}

/// The most members an ensemble may have.
pub(crate) const MAX_ENSEMBLE_SEEDS: u32 = 10_000;

/// The particle material (docs/physics.md section 4, section 7). All fields are
/// required: a scenario states its material.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Material")]
pub struct ParticleMaterial {
    /// Density `rho` (> 0).
    pub density: Density,
    /// Young's modulus `E` (> 0), eq. 19.
    pub youngs_modulus: Pressure,
    /// Poisson's ratio `nu`, in `[0, 0.5)`, eq. 19.
    pub poisson_ratio: f64,
    /// Shear-to-normal stiffness ratio `s = k_s / k_n`, in `(0, 1]`, eq. 19.
    /// One value for every contact.
    pub shear_ratio: f64,
    /// Coefficient of friction `mu` (>= 0), eq. 18. At a wall the smaller
    /// of the two materials' coefficients applies.
    pub friction: f64,
}

/// A wall material: elastic constants for eq. 19 and friction.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallMaterial {
    /// Young's modulus `E` (> 0).
    pub youngs_modulus: Pressure,
    /// Poisson's ratio `nu`, in `[0, 0.5)`.
    pub poisson_ratio: f64,
    /// Coefficient of friction `mu` (>= 0).
    pub friction: f64,
}

/// The frame: a rectangle of bottom, side and top walls, and any number of
/// further straight walls. At least one wall in all.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frame {
    /// A rectangular frame. Default: none.
    #[serde(default)]
    pub rectangle: Option<Rectangle>,
    /// Further straight walls. Default: none.
    #[serde(default)]
    pub walls: Vec<WallDef>,
}

/// A rectangular frame with its lower-left inner corner at `origin`; its
/// walls are named `bottom`, `left`, `right` and `top`, each present or
/// open.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rectangle {
    /// Inner width (> 0).
    pub width: Length,
    /// Height of the side walls (> 0); with an open top, particles must
    /// still start below it.
    pub height: Length,
    /// Lower-left inner corner `(x, y)`. Default `("0 m", "0 m")`.
    #[serde(default = "defaults::origin")]
    pub origin: (Length, Length),
    /// Bottom wall present. Default true.
    #[serde(default = "defaults::yes")]
    pub bottom: bool,
    /// Left side wall present. Default true.
    #[serde(default = "defaults::yes")]
    pub left: bool,
    /// Right side wall present. Default true.
    #[serde(default = "defaults::yes")]
    pub right: bool,
    /// Top wall present. Default false (open top).
    #[serde(default)]
    pub top: bool,
    /// Material of the four walls. Default `"fill"`.
    #[serde(default = "defaults::fill_material")]
    pub material: String,
    /// Effective length standing for the wall's radius of curvature in eq.
    /// 19. Default none: the particle's own radius of curvature at the
    /// contact (the wall acts as the particle's mirror image).
    #[serde(default)]
    pub effective_length: Option<Length>,
}

/// A straight wall from `start` to `end`; the fill is on its left (going
/// from `start` to `end`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Wall")]
pub struct WallDef {
    /// Name, unique among the walls (the rectangle's are `bottom`, `left`,
    /// `right`, `top`).
    pub name: String,
    /// Start point `(x, y)`.
    pub start: (Length, Length),
    /// End point `(x, y)`.
    pub end: (Length, Length),
    /// Material. Default `"fill"`.
    #[serde(default = "defaults::fill_material")]
    pub material: String,
    /// Effective length for eq. 19; see [`Rectangle::effective_length`].
    #[serde(default)]
    pub effective_length: Option<Length>,
}

/// A rectangular region `[x_min, x_max] x [y_min, y_max]` that a packing
/// fills; particles lie wholly inside it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Left edge.
    pub x_min: Length,
    /// Right edge (> `x_min`).
    pub x_max: Length,
    /// Bottom edge.
    pub y_min: Length,
    /// Top edge (> `y_min`).
    pub y_max: Length,
}

/// A way of generating particles. Every packing is seeded and reproducible
/// and starts without contacts.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Packing {
    /// Regular rows of particles, square or staggered.
    Lattice(LatticePacking),
    /// Random loose placement without overlaps.
    Random(RandomPacking),
    /// A loose heap of randomly oriented particles that the run deposits
    /// under gravity.
    NaturalPile(PilePacking),
    /// Particles listed one by one.
    Explicit(ExplicitPacking),
}

/// The shape of the particles a packing generates.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Grain {
    /// Circles of radius `radius`.
    Circle {
        /// Radius (> 0).
        radius: Length,
    },
    /// Ellipses of semi-major axis `a` and semi-minor axis `b`.
    Ellipse {
        /// Semi-major axis (>= `b`).
        a: Length,
        /// Semi-minor axis (> 0).
        b: Length,
    },
    /// Ellipses of the area of a circle of radius `radius` and axis ratio
    /// `aspect_ratio = a / b`: `a = r sqrt(k)`, `b = r / sqrt(k)`.
    EqualArea {
        /// Radius of the circle of equal area (> 0).
        radius: Length,
        /// `a / b`, in `[1, 10]`.
        aspect_ratio: f64,
    },
    /// Sizes and aspect ratios drawn from distributions; `radius` is the
    /// equal-area radius `sqrt(a b)` as in [`Grain::EqualArea`].
    Distribution {
        /// Distribution of the equal-area radius (values > 0).
        radius: Distribution<Length>,
        /// Distribution of `a / b` (values in `[1, 10]`).
        aspect_ratio: Distribution<f64>,
    },
}

/// A distribution of a value.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Distribution<T> {
    /// Always this value.
    Fixed(T),
    /// Uniform between `min` and `max`.
    Uniform {
        /// Smallest value.
        min: T,
        /// Largest value (>= `min`).
        max: T,
    },
    /// Normal with `mean` and `std_dev`, truncated to `[min, max]` (drawn
    /// again until inside).
    Normal {
        /// Mean.
        mean: T,
        /// Standard deviation (>= 0).
        std_dev: T,
        /// Smallest value (<= `mean`).
        min: T,
        /// Largest value (>= `mean`).
        max: T,
    },
}

/// The orientation `phi` of the particles' major axes against +x.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Orientation {
    /// Every particle at this angle.
    Fixed(Angle),
    /// Uniform between `min` and `max`.
    Uniform {
        /// Smallest angle.
        min: Angle,
        /// Largest angle (>= `min`).
        max: Angle,
    },
    /// Uniform over all directions, `[0, 180 deg)`.
    Random,
    /// The listed angles in turn: by row in a lattice, by particle
    /// otherwise (e.g. `Cycle(["30 deg", "-30 deg"])` for a herringbone).
    Cycle(Vec<Angle>),
}

impl Default for Orientation {
    fn default() -> Self {
        Orientation::Fixed(Angle::from_si(0.0))
    }
}

/// The particles' initial velocity.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum InitialVelocity {
    /// At rest.
    #[default]
    Zero,
    /// Each component uniform in `[-max, max]` (seeded), no spin: breaks
    /// the symmetry of a lattice as it falls.
    Random {
        /// Largest speed component (>= 0).
        max: Velocity,
    },
}

/// Square or staggered rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
pub enum Arrangement {
    /// Columns above one another.
    #[default]
    Square,
    /// Every other row shifted by half a pitch (each row at the half-pitch
    /// positions of the row below that fit in the region).
    Staggered,
}

/// The spacing of a lattice.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Spacing {
    /// Clear gaps between the axis-aligned bounding boxes of neighbours
    /// (for a range of orientations, the box of any orientation in it); the
    /// pitch is the box size plus the gap.
    Gap {
        /// Horizontal gap (>= 0).
        x: Length,
        /// Vertical gap (>= 0).
        y: Length,
    },
    /// Centre-to-centre distances.
    Pitch {
        /// Horizontal pitch (> 0).
        x: Length,
        /// Vertical pitch (> 0).
        y: Length,
    },
}

/// Regular rows of particles. Rows are filled from the bottom, each row
/// from the left, each row centred in the region, until `count` particles
/// are placed or the next row would reach above `height`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Lattice")]
pub struct LatticePacking {
    /// The particles' shape.
    pub grain: Grain,
    /// Orientation. Default `Fixed("0 deg")`.
    #[serde(default)]
    pub angle: Orientation,
    /// Square or staggered. Default `Square`.
    #[serde(default)]
    pub arrangement: Arrangement,
    /// Pitch or gaps.
    pub spacing: Spacing,
    /// The region the rows are placed in. Default: the frame's rectangle.
    #[serde(default)]
    pub region: Option<Region>,
    /// Height of the first row's centres above the region's bottom.
    /// Default: half a bounding box plus the vertical gap.
    #[serde(default)]
    pub first_row: Option<Length>,
    /// How many particles. At least one of `count` and `height` is given.
    #[serde(default)]
    pub count: Option<u32>,
    /// Fill height above the region's bottom: rows whose top reaches above
    /// it are not placed.
    #[serde(default)]
    pub height: Option<Length>,
    /// Initial velocity. Default `Zero`.
    #[serde(default)]
    pub velocity: InitialVelocity,
    /// Seed of this packing. Default: the scenario's seed plus the
    /// packing's index in `fill`.
    #[serde(default)]
    pub seed: Option<u64>,
    /// Fix the particles of this packing whose centre lies below this
    /// height (a rough base, or supports of a statics setup): they do not
    /// move, whatever the forces (docs/scenario.md, "Fixed and prescribed
    /// particles"). Default: none, every particle free.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed_below: Option<Length>,
}

/// Random loose placement: `count` particles at uniformly random positions
/// in the region, each drawn again while it would touch one already placed
/// (inflated by `min_gap`) or leave the region.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Random")]
pub struct RandomPacking {
    /// The particles' shape.
    pub grain: Grain,
    /// Orientation. Default `Random`.
    #[serde(default = "defaults::random_orientation")]
    pub angle: Orientation,
    /// How many particles (>= 1).
    pub count: u32,
    /// The region. Default: the frame's rectangle.
    #[serde(default)]
    pub region: Option<Region>,
    /// Smallest clearance between particles: each ellipse is inflated by
    /// half of it on both axes for the overlap test. Default 0 m.
    #[serde(default = "defaults::zero_length")]
    pub min_gap: Length,
    /// Positions tried per particle before giving up (>= 1). Default 1000.
    #[serde(default = "defaults::max_attempts")]
    pub max_attempts: u32,
    /// Initial velocity. Default `Zero`.
    #[serde(default)]
    pub velocity: InitialVelocity,
    /// Seed; default as for [`LatticePacking::seed`].
    #[serde(default)]
    pub seed: Option<u64>,
    /// Fix the particles of this packing whose centre lies below this
    /// height (a rough base, or supports of a statics setup): they do not
    /// move, whatever the forces (docs/scenario.md, "Fixed and prescribed
    /// particles"). Default: none, every particle free.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed_below: Option<Length>,
}

/// A "natural pile": `count` particles with uniformly random orientations
/// and random offsets in a loose grid of cells big enough for any
/// orientation (cell = longest axis + `gap`), rows from the bottom of the
/// region; the run's gravity then deposits them into a pile.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "NaturalPile")]
pub struct PilePacking {
    /// The particles' shape.
    pub grain: Grain,
    /// How many particles (>= 1).
    pub count: u32,
    /// The region. Default: the frame's rectangle.
    #[serde(default)]
    pub region: Option<Region>,
    /// Clearance added to each cell (>= 0). Default 1 cm.
    #[serde(default = "defaults::pile_gap")]
    pub gap: Length,
    /// Initial velocity. Default `Zero`.
    #[serde(default)]
    pub velocity: InitialVelocity,
    /// Seed; default as for [`LatticePacking::seed`].
    #[serde(default)]
    pub seed: Option<u64>,
    /// Fix the particles of this packing whose centre lies below this
    /// height (a rough base, or supports of a statics setup): they do not
    /// move, whatever the forces (docs/scenario.md, "Fixed and prescribed
    /// particles"). Default: none, every particle free.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub fixed_below: Option<Length>,
}

/// Particles listed one by one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Explicit")]
pub struct ExplicitPacking {
    /// The particles.
    pub particles: Vec<ParticleDef>,
    /// Initial overlaps up to this depth are accepted between this
    /// packing's particles and any particle or wall (a statics setup whose
    /// touching particles are placed to within rounding). The springs start
    /// at the geometric overlap: a contact present at the start holds no
    /// force until the bodies approach further (the incremental law of
    /// eqs. 14 and 16). Default: none, no initial contacts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub overlap_tolerance: Option<Length>,
}

/// One particle of an [`ExplicitPacking`].
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Particle")]
pub struct ParticleDef {
    /// Centre `(x, y)`.
    pub position: (Length, Length),
    /// Semi-major axis (>= `b`).
    pub a: Length,
    /// Semi-minor axis (> 0).
    pub b: Length,
    /// Orientation of the major axis. Default 0 rad.
    #[serde(default)]
    pub angle: Angle,
    /// Initial velocity `(vx, vy)`. Default zero.
    #[serde(default)]
    pub velocity: (Velocity, Velocity),
    /// Initial angular velocity (counter-clockwise). Default zero.
    #[serde(default)]
    pub angular_velocity: AngularVelocity,
    /// `Fixed`, or `Prescribed(velocity: (vx, vy), angular_velocity: w)`:
    /// the particle does not move, or moves at that constant velocity,
    /// whatever the forces (its `velocity` and `angular_velocity` are then
    /// not used). Default: none, a free particle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub motion: Option<Motion>,
}

/// A particle whose motion is set, not computed.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub enum Motion {
    /// Never moves (a support).
    Fixed,
    /// Moves at a constant velocity.
    Prescribed {
        /// Velocity of the centre `(vx, vy)`. Default zero.
        #[serde(default)]
        velocity: (Velocity, Velocity),
        /// Angular velocity (counter-clockwise). Default zero.
        #[serde(default)]
        angular_velocity: AngularVelocity,
    },
}

/// A boundary load (docs/scenario.md, "loads"). Once switched on (at the
/// start, or at the start of the stage that lists it), a load acts to the
/// end of the run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Load {
    /// A uniform pressure on an open side, applied to the exposed
    /// particles (sabo-core's `BackPressure`).
    BackPressure(BackPressureDef),
    /// A uniform pressure on the fill's top, applied to the exposed
    /// particles (sabo-core's `Surcharge`).
    Surcharge(SurchargeDef),
    /// A wall moved to keep the fill's normal force on it at a target
    /// (sabo-core's `ServoWall`).
    ServoWall(ServoWallDef),
    /// A load of the user's own, registered by name with the runner
    /// (docs/writing-a-system.md).
    Custom(CustomLoadDef),
}

/// An open side of the frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename = "Side")]
pub enum SideChoice {
    /// The side towards -x; the load pushes towards +x.
    Left,
    /// The side towards +x; the load pushes towards -x.
    Right,
}

/// A uniform pressure `p` on an open side: in each band of `band_height`
/// the outermost particle on that side gets the horizontal force `p h t`
/// at its extreme point in the band (sabo-core's `loads::back_pressure`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "BackPressure")]
pub struct BackPressureDef {
    /// The side loaded.
    pub side: SideChoice,
    /// The pressure `p` (>= 0).
    pub pressure: Pressure,
    /// Height of the bands (> 0), e.g. a quarter of the particle size.
    pub band_height: Length,
    /// Lower end of the loaded range. Default: the frame rectangle's
    /// bottom (required without a rectangle).
    #[serde(default)]
    pub bottom: Option<Length>,
    /// The storage sand's height `H_s` (> 0): the loaded range is
    /// `[bottom, bottom + height]`, fixed while the load acts. Default:
    /// the fill's height above `bottom` when the load switches on (its
    /// highest particle top then), fixed from then on: a fill that heaps
    /// up later does not raise it.
    #[serde(default)]
    pub height: Option<Length>,
    /// How the pressure switches on. Default none: at once.
    #[serde(default)]
    pub ramp: Option<RampDef>,
}

/// A uniform pressure `q` on the fill's top (a surcharge): in each
/// column of `band_width` the highest particle gets the downward force
/// `q w t` at its top point in the column (sabo-core's
/// `loads::surcharge`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Surcharge")]
pub struct SurchargeDef {
    /// The pressure `q` (>= 0).
    pub pressure: Pressure,
    /// Width of the columns (> 0), e.g. a quarter of the particle size.
    pub band_width: Length,
    /// Left end of the loaded range. Default: the frame rectangle's left
    /// side (required without a rectangle).
    #[serde(default)]
    pub left: Option<Length>,
    /// Width of the loaded range (> 0): `[left, left + width]`. Default:
    /// the frame rectangle's width (required without a rectangle).
    #[serde(default)]
    pub width: Option<Length>,
    /// How the pressure switches on. Default none: at once.
    #[serde(default)]
    pub ramp: Option<RampDef>,
}

/// A servo wall: wall `wall` moves along its normal, at most `max_speed`,
/// to hold the fill's normal force on it at `pressure` times its loaded
/// height times the thickness; the loaded height is the wall's vertical
/// extent below the fill's top when the load switches on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "ServoWall")]
pub struct ServoWallDef {
    /// The wall's name.
    pub wall: String,
    /// The target pressure (>= 0).
    pub pressure: Pressure,
    /// Speed limit of the wall (> 0).
    pub max_speed: Velocity,
    /// Relative force error at which the wall moves at full speed (> 0).
    /// Default 0.1.
    #[serde(default = "defaults::full_speed_error")]
    pub full_speed_error: f64,
    /// The run is not at rest while the wall's force is off the target by
    /// more than this fraction (> 0). Default 0.01.
    #[serde(default = "defaults::servo_tolerance")]
    pub tolerance: f64,
    /// How the target switches on. Default none: at once.
    #[serde(default)]
    pub ramp: Option<RampDef>,
}

/// A load of any registered kind by name (a user's own, registered with
/// `sabo_runner::Runner::with_load`, or one of the core's): `params` are
/// its parameters, read into the kind's own type
/// ([`crate::loads::LoadPlugin::Params`]) when the scenario is checked.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Custom")]
pub struct CustomLoadDef {
    /// The registered name.
    pub name: String,
    /// The load's parameters, as the load defines them, kept as their RON
    /// text (so a resolved scenario writes them back as written). Default
    /// `()`.
    #[serde(default = "defaults::unit_params")]
    pub params: Box<ron::value::RawValue>,
}

/// A linear ramp from a start value to the load's value over `time`
/// after the load switches on.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Ramp")]
pub struct RampDef {
    /// Duration of the ramp (>= 0).
    pub time: Time,
    /// Where it starts. Default `Zero`.
    #[serde(default)]
    pub from: RampFrom,
}

/// The start of a ramp.
#[derive(Clone, Debug, PartialEq, Default, Serialize, Deserialize)]
pub enum RampFrom {
    /// From nothing.
    #[default]
    Zero,
    /// From the at-rest load of the named wall when the load switches on
    /// (measured before the stage removes any wall): its normal force for
    /// a servo wall, that force over the exposed height and the thickness
    /// for a back pressure.
    WallAtRest(String),
}

/// One stage of a run: at its start the walls of `remove_walls` are taken
/// away, those of `add_walls` put in place and the `loads` switched on; it
/// ends by its own end condition and writes its own results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Stage {
    /// Name, unique among the stages; its results folder is
    /// `stage-<k>-<name>/` (k from 1). Letters, digits, `-`, `_`.
    pub name: String,
    /// When the stage ends, times counted from the stage's start. Default:
    /// the scenario's `end`.
    #[serde(default)]
    pub end: Option<EndCondition>,
    /// Walls removed at the stage start. Default none.
    #[serde(default)]
    pub remove_walls: Vec<String>,
    /// Walls put in place at the stage start (after `remove_walls`): walls
    /// of the frame that are absent from the run's start until then, e.g.
    /// a lid just above a settled fill. Default none.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub add_walls: Vec<String>,
    /// Loads switched on at the stage start. Default none.
    #[serde(default)]
    pub loads: Vec<Load>,
}

/// The time-stepping scheme (docs/physics.md section 5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename = "Integrator")]
pub enum IntegratorChoice {
    /// Cundall's explicit scheme, the paper's "Euler's method" (default).
    #[default]
    SymplecticEuler,
    /// Velocity Verlet.
    VelocityVerlet,
}

/// Time step and integrator.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Time")]
pub struct TimeSettings {
    /// The time step `dt` (> 0). Default 1e-4 s (the paper's). Must not
    /// exceed `DT_WARN_FRACTION` (0.2) of the critical step `2 sqrt(m_min /
    /// k_max)` unless `force_time_step`.
    #[serde(default = "defaults::dt")]
    pub dt: Time,
    /// Run with a `dt` above the stability margin anyway. Default false.
    #[serde(default)]
    pub force_time_step: bool,
    /// Default `SymplecticEuler`.
    #[serde(default)]
    pub integrator: IntegratorChoice,
    /// Cundall's local non-viscous damping `alpha`, in `[0, 1)`: each
    /// particle's force and moment reduced by `alpha |F|` against its
    /// velocity in the integration (docs/physics.md section 5). Numerical,
    /// a way to reach equilibrium sooner, not physics; 0.7 is PFC's usual
    /// value for quasi-static problems. Default: none (off), the paper.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub local_damping: Option<f64>,
}

impl Default for TimeSettings {
    fn default() -> Self {
        Self {
            dt: defaults::dt(),
            force_time_step: false,
            integrator: IntegratorChoice::default(),
            local_damping: None,
        }
    }
}

/// How the normal stiffness is found.
#[derive(Clone, Copy, Debug, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Stiffness")]
pub enum StiffnessChoice {
    /// Eq. 19 from the contact width and radii of curvature (default).
    #[default]
    Paper,
    /// A constant `k_n`; `k_s = s k_n`.
    Constant {
        /// Normal stiffness (> 0), per slab thickness.
        normal: Stiffness,
    },
}

/// Which mass enters the dashpot `eta_n = 2 zeta sqrt(m k_n)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename = "DampingMass")]
pub enum DampingMassChoice {
    /// The element's mass (the paper; the lighter of a pair). Default.
    #[default]
    Element,
    /// The pair's reduced mass.
    Reduced,
}

/// The no-tension rule (eq. 15).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename = "Tension")]
pub enum TensionChoice {
    /// The paper: everything zero when the normal spring force turns
    /// negative. Default.
    #[default]
    Spring,
    /// Clip the total normal force at zero.
    TotalForce,
}

/// The ellipse contact method.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename = "Method")]
pub enum MethodChoice {
    /// j's implicit function along i's boundary (default).
    #[default]
    Implicit,
    /// The paper's ray distance with Newton's method.
    PaperRay,
}

/// Bounds on `x = 4 r / B` in eq. 19.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Clamp")]
pub struct ClampSettings {
    /// Lower bound (>= 1). Default 2.
    #[serde(default = "defaults::clamp_min")]
    pub min_x: f64,
    /// Upper bound (> `min_x`). Default 4e4.
    #[serde(default = "defaults::clamp_max")]
    pub max_x: f64,
}

impl Default for ClampSettings {
    fn default() -> Self {
        Self {
            min_x: defaults::clamp_min(),
            max_x: defaults::clamp_max(),
        }
    }
}

/// Contact-law options (docs/physics.md section 4).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Contact")]
pub struct ContactSettings {
    /// Default `Paper` (eq. 19).
    #[serde(default)]
    pub stiffness: StiffnessChoice,
    /// Multiplier `zeta` of the paper's dashpot (>= 0). Default 1.
    #[serde(default = "defaults::one")]
    pub damping_ratio: f64,
    /// Default `Element`.
    #[serde(default)]
    pub damping_mass: DampingMassChoice,
    /// Default `Spring`.
    #[serde(default)]
    pub tension: TensionChoice,
    /// Default `(min_x: 2, max_x: 4e4)`.
    #[serde(default)]
    pub clamp: ClampSettings,
    /// Default `Implicit`.
    #[serde(default)]
    pub method: MethodChoice,
    /// Rolling resistance at every contact (Ai et al. 2011's model C,
    /// docs/physics.md section 4), e.g. `rolling: (coefficient: 0.1)`.
    /// Default: none, the paper's law.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rolling: Option<RollingSettings>,
}

/// Rolling resistance (the elastic-plastic spring-dashpot model, "model C"
/// of Ai, Chen, Rotter and Ooi 2011).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Rolling")]
pub struct RollingSettings {
    /// Coefficient of rolling resistance `mu_r`, in `(0, 1]`: the limit
    /// moment `mu_r R_r e_n`; a disc is held on an incline up to
    /// `atan(mu_r)`.
    pub coefficient: f64,
    /// Rolling damping ratio `eta_r` of the critical `2 sqrt(I_r k_r)`, in
    /// `[0, 10]`. Default 0.3.
    #[serde(default = "defaults::rolling_damping")]
    pub damping_ratio: f64,
}

/// The defaults of every field, as when the `contact` section is left out
/// (a derived `Default` would give `damping_ratio: 0`, an undamped law).
impl Default for ContactSettings {
    fn default() -> Self {
        Self {
            stiffness: StiffnessChoice::default(),
            damping_ratio: defaults::one(),
            damping_mass: DampingMassChoice::default(),
            tension: TensionChoice::default(),
            clamp: ClampSettings::default(),
            method: MethodChoice::default(),
            rolling: None,
        }
    }
}

/// The rest criterion (sabo-core's `RestCriterion`): the kinetic energy
/// below `energy_ratio` times `sum m |g| d` and the unbalanced force `sum
/// |F_i|` below `force_ratio` times the weight `sum m |g|`, both for
/// `hold_time`, after `min_time`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Rest")]
pub struct RestSettings {
    /// Threshold on `KE / sum m |g| d` (> 0). Default 1e-6.
    #[serde(default = "defaults::energy_ratio")]
    pub energy_ratio: f64,
    /// Threshold on `sum |F_i| / sum m |g|` (> 0). Default 1e-4.
    #[serde(default = "defaults::force_ratio")]
    pub force_ratio: f64,
    /// How long both thresholds must hold (>= 0). Default 0.1 s.
    #[serde(default = "defaults::hold_time")]
    pub hold_time: Time,
    /// Earliest time of rest (>= 0). Default 0.1 s.
    #[serde(default = "defaults::min_time")]
    pub min_time: Time,
}

impl Default for RestSettings {
    fn default() -> Self {
        Self {
            energy_ratio: defaults::energy_ratio(),
            force_ratio: defaults::force_ratio(),
            hold_time: defaults::hold_time(),
            min_time: defaults::min_time(),
        }
    }
}

/// When the run ends: at rest, or at the time limit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "End")]
pub struct EndCondition {
    /// Simulated-time limit (> 0). Default 60 s.
    #[serde(default = "defaults::time_limit")]
    pub time_limit: Time,
    /// The rest criterion; `None` runs to the time limit. Default: the
    /// default [`RestSettings`].
    #[serde(default = "defaults::rest")]
    pub rest: Option<RestSettings>,
}

impl Default for EndCondition {
    fn default() -> Self {
        Self {
            time_limit: defaults::time_limit(),
            rest: defaults::rest(),
        }
    }
}

/// What a run writes besides `scenario.resolved.ron`, `summary.json` and
/// the analysis tables (always written; docs/outputs.md).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Output")]
pub struct OutputSettings {
    /// `particles.csv`: every particle's final state. Default true.
    #[serde(default = "defaults::yes")]
    pub particles: bool,
    /// `wall_contacts.csv`: every particle-wall contact (the earth
    /// pressure). Default true.
    #[serde(default = "defaults::yes")]
    pub wall_contacts: bool,
    /// `contacts.csv`: every particle-particle contact (force chains).
    /// Default true.
    #[serde(default = "defaults::yes")]
    pub contacts: bool,
    /// Height of the slices of the measured stress profile
    /// (`stress_profile.csv`) and the smallest bin of the wall-pressure
    /// profile (`wall_pressure.csv`; a wall's bin is the larger of this and
    /// 1.25 times its contact spacing), > 0. Default none: the mean
    /// equal-area particle diameter `2 sqrt(a b)`, about one particle per
    /// bin.
    #[serde(default)]
    pub pressure_bin: Option<Length>,
    /// The figures (SVG and PNG): force chains, wall pressure against
    /// height, K against omega. Default true.
    #[serde(default = "defaults::yes")]
    pub figures: bool,
    /// Simulated time between ParaView snapshots (`vtk/*.vtp` with a
    /// `.pvd` time index), > 0; the first at t = 0, the last at the end.
    /// Default none: no snapshots.
    #[serde(default)]
    pub vtk_interval: Option<Time>,
    /// Simulated time between the rows of `wall_history.csv` (the walls'
    /// loads, the kinetic energy and the rest measures against time), > 0;
    /// a row is also written at the end of each stage. Default 0.01 s.
    #[serde(default = "defaults::history_interval")]
    pub history_interval: Time,
}

impl Default for OutputSettings {
    fn default() -> Self {
        Self {
            particles: true,
            wall_contacts: true,
            contacts: true,
            pressure_bin: None,
            figures: true,
            vtk_interval: None,
            history_interval: defaults::history_interval(),
        }
    }
}

/// When the run writes a checkpoint into `checkpoints/` of the results
/// folder (`sabo resume DIR` continues from the newest valid one): every
/// `interval` of simulated time, every `wall_interval` of wall-clock time,
/// whichever comes first; one more when the run is interrupted or a guard
/// stops it. Checkpoints do not change the run: a resumed run gives the
/// same results, bit for bit.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Checkpoint")]
pub struct CheckpointSettings {
    /// Simulated time between checkpoints (> 0). Default none.
    #[serde(default)]
    pub interval: Option<Time>,
    /// Wall-clock time between checkpoints (> 0). Default 60 s: a crash
    /// loses at most a minute of a run.
    #[serde(default = "defaults::checkpoint_wall_interval")]
    pub wall_interval: Option<Time>,
    /// How many checkpoints are kept, the newest (>= 1). Default 3.
    #[serde(default = "defaults::checkpoint_keep")]
    pub keep: u32,
}

impl Default for CheckpointSettings {
    fn default() -> Self {
        Self {
            interval: None,
            wall_interval: defaults::checkpoint_wall_interval(),
            keep: defaults::checkpoint_keep(),
        }
    }
}

/// The numerical guards (sabo-core's `GuardLimits`): a run that trips one
/// stops with a diagnostic (step, time, particles, likely cause), a final
/// checkpoint and a summary marked failed. `None` turns a guard off; NaN
/// and infinity always stop a run.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
#[serde(rename = "Guards")]
pub struct GuardSettings {
    /// Largest overlap of a contact as a fraction of the semi-minor axis of
    /// the smaller body (> 0). Default 0.5.
    #[serde(default = "defaults::max_overlap_ratio")]
    pub max_overlap_ratio: Option<f64>,
    /// How far beyond the walls' bounding box a particle centre may go, as
    /// a fraction of the box's larger side (>= 0). Default 0.5.
    #[serde(default = "defaults::frame_margin")]
    pub frame_margin: Option<f64>,
    /// The factor on the energy balance the kinetic energy may not pass
    /// (> 0; docs/scenario.md). Default 10.
    #[serde(default = "defaults::energy_growth")]
    pub energy_growth: Option<f64>,
}

impl Default for GuardSettings {
    fn default() -> Self {
        Self {
            max_overlap_ratio: defaults::max_overlap_ratio(),
            frame_margin: defaults::frame_margin(),
            energy_growth: defaults::energy_growth(),
        }
    }
}

/// The defaults of the schema, one function each (serde's `default = ..`).
pub mod defaults {
    use super::*;

    /// 1 m.
    pub fn thickness() -> Length {
        Length::from_si(1.0)
    }
    /// The rolling damping ratio, 0.3.
    pub(crate) fn rolling_damping() -> f64 {
        0.3
    }

    /// Standard gravity, 9.80665 m/s^2.
    pub fn gravity() -> Gravity {
        Gravity::Down(Acceleration::from_si(sabo_core::units::STANDARD_GRAVITY))
    }
    /// The origin.
    pub fn origin() -> (Length, Length) {
        (Length::from_si(0.0), Length::from_si(0.0))
    }
    /// 0.01 s: `output.history_interval`.
    pub fn history_interval() -> Time {
        Time::from_si(0.01)
    }
    /// true.
    pub fn yes() -> bool {
        true
    }
    /// 1.
    pub fn one() -> f64 {
        1.0
    }
    /// `"fill"`.
    pub(crate) fn fill_material() -> String {
        FILL_MATERIAL.to_string()
    }
    /// `Random`.
    pub(crate) fn random_orientation() -> Orientation {
        Orientation::Random
    }
    /// 0 m.
    pub(crate) fn zero_length() -> Length {
        Length::from_si(0.0)
    }
    /// 1 cm.
    pub(crate) fn pile_gap() -> Length {
        Length::from_si(0.01)
    }
    /// 1000.
    pub fn max_attempts() -> u32 {
        1000
    }
    /// 1e-4 s, the paper's step.
    pub fn dt() -> Time {
        Time::from_si(1e-4)
    }
    /// 60 s.
    pub fn time_limit() -> Time {
        Time::from_si(60.0)
    }
    /// 0.1 s (sabo-core's default).
    pub fn hold_time() -> Time {
        Time::from_si(sabo_core::RestCriterion::default().hold_time)
    }
    /// 0.1 s (sabo-core's default).
    pub fn min_time() -> Time {
        Time::from_si(sabo_core::RestCriterion::default().min_time)
    }
    /// 0.1: full speed at a tenth of the target off.
    pub fn full_speed_error() -> f64 {
        0.1
    }
    /// 0.01: at rest within 1% of the target.
    pub(crate) fn servo_tolerance() -> f64 {
        0.01
    }
    /// `()`.
    pub(crate) fn unit_params() -> Box<ron::value::RawValue> {
        ron::value::RawValue::from_boxed_ron("()".into()).expect("`()` is RON")
    }
    /// 1e-6 (sabo-core's default).
    pub fn energy_ratio() -> f64 {
        sabo_core::RestCriterion::default().energy_ratio
    }
    /// 1e-4 (sabo-core's default).
    pub fn force_ratio() -> f64 {
        sabo_core::RestCriterion::default().force_ratio
    }
    /// The default rest criterion.
    pub fn rest() -> Option<RestSettings> {
        Some(RestSettings::default())
    }
    /// 60 s.
    pub(crate) fn checkpoint_wall_interval() -> Option<Time> {
        Some(Time::from_si(60.0))
    }
    /// 3.
    pub(crate) fn checkpoint_keep() -> u32 {
        3
    }
    /// 0.5 (sabo-core's default).
    pub fn max_overlap_ratio() -> Option<f64> {
        sabo_core::GuardLimits::default().max_overlap_ratio
    }
    /// 0.5 (sabo-core's default).
    pub fn frame_margin() -> Option<f64> {
        sabo_core::GuardLimits::default().frame_margin
    }
    /// 10 (sabo-core's default).
    pub fn energy_growth() -> Option<f64> {
        sabo_core::GuardLimits::default().energy_growth
    }
    /// 2 (sabo-core's default).
    pub(crate) fn clamp_min() -> f64 {
        sabo_core::StiffnessClamp::default().min_x
    }
    /// 4e4 (sabo-core's default).
    pub(crate) fn clamp_max() -> f64 {
        sabo_core::StiffnessClamp::default().max_x
    }
}

impl Packing {
    /// The height below which a packing's particles are fixed, if it has one
    /// (`fixed_below` of a lattice, random or pile packing).
    pub fn fixed_below(&self) -> Option<Length> {
        match self {
            Packing::Lattice(l) => l.fixed_below,
            Packing::Random(r) => r.fixed_below,
            Packing::NaturalPile(n) => n.fixed_below,
            Packing::Explicit(_) => None,
        }
    }
}

impl Scenario {
    /// The walls some stage adds (`add_walls`): absent from the run's start
    /// until that stage.
    pub(crate) fn added_walls(&self) -> impl Iterator<Item = &str> {
        self.stages
            .iter()
            .flat_map(|st| st.add_walls.iter().map(String::as_str))
    }
}
