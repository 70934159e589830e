//! The earth-pressure analysis of a run (docs/physics.md section 6, paper eq.
//! 23): fill height, bottom pressure, wall pressure profiles, the
//! coefficient of earth pressure per wall particle, the contact angle
//! omega, and the conservation checks.
//!
//! Definitions (docs/outputs.md says the same for users):
//!
//! - **Wall roles.** A wall whose inward normal points up by more than 45
//!   degrees (`n_y >= cos 45`) is a *floor*, down by more than 45 degrees a
//!   *roof*, otherwise a *side* wall. Pressure profiles of side walls run
//!   against height, those of floors and roofs against x. K is computed on
//!   side walls.
//! - **Base** `y0`: the lowest end of the floor walls (the bottom plate);
//!   without a floor, the lowest particle bottom. Heights are `y - y0`.
//! - **Fill height `H`**: the highest particle top above the base,
//!   `max_p (y_p + sqrt(a^2 sin^2 phi + b^2 cos^2 phi)) - y0`.
//! - **Depth** of a point: `z = H - height`.
//! - **`sigma_vmax`** = the downward force on the floor walls over their
//!   length times the thickness, `-sum F_y / (B t)`: the vertical pressure
//!   at the bottom from the whole fill, as measured.
//! - **`P_h`** of a wall contact: the force the particle applies to the
//!   wall along the wall's outward normal (into the wall), the contact's
//!   normal force; on a vertical wall it is the horizontal force.
//! - **`d`**: the mean spacing of a wall's contacts along the wall,
//!   `(s_max - s_min) / (n - 1)` for `n >= 2` contacts; `H` for one contact.
//! - **K by eq. 23**, `K = (P_h / (d t)) / (sigma_vmax h / H)`, in two
//!   readings side by side. The paper defines `h` as "the height from the
//!   bottom plate to the element":
//!   - *height reading* (`k_height`): `h` the contact's height above the
//!     base, as the paper writes it; the reading to set beside the paper's
//!     numbers. Its `sigma_vmax h / H` vanishes at the bottom, so K grows
//!     without bound towards the bottom and its mean is carried by the
//!     lowest contacts: the median is given too. Undefined at `h <= 0`.
//!   - *depth reading* (`k_depth`): the depth `z = H - h` in place of `h`,
//!     so that `sigma_vmax z / H` is the vertical stress of a fill whose
//!     weight reaches the bottom and K a ratio of horizontal to vertical
//!     stress, the engineer's K. Undefined at `z <= 0`.
//! - **Aggregate K** of a side wall: `K_agg = sum P_h / (sigma_vmax H t /
//!   2)`, the wall's resultant over the resultant of the triangular
//!   pressure `K sigma_vmax z / H`: one number per wall, without `d` and
//!   without the weight the per-contact readings give the ends. Over all
//!   side walls together, `sum P_h / (n_walls sigma_vmax H t / 2)`; a wall
//!   a stage removed holds nothing and counts in neither.
//! - **K against the measured vertical stress**: `K_m = (P_h / (d t)) /
//!   sigma_v(height)`, `sigma_v` from the Love-Weber stress profile
//!   ([`crate::stress`]) interpolated at the contact's height.
//! - **omega of a particle**: the normal-force-weighted mean orientation of
//!   the chords `P1 P2` of its particle-particle contacts, an axial mean
//!   (chords are lines: 10 and 170 degrees average to 0, not 90):
//!   `omega = 1/2 atan2(sum f_n sin 2w, sum f_n cos 2w)`, in degrees in
//!   `[0, 180)`, 0 a horizontal chord (the force vertical), 90 a vertical
//!   chord (the force horizontal). Undefined without a loaded contact.
//! - **Pressure bins**: `[k D, (k + 1) D)` of height (side walls) or of x
//!   from the wall's lower end (floors, roofs), `D` the bin size; the
//!   pressure of a bin is the sum of its contacts' `P_h` over the wall
//!   length the bin covers times `t`.
//! - **Geostatic reference**: Jaky's `K0 = 1 - sin phi` with `phi =
//!   atan(mu)`, times `gamma z` with the bulk unit weight `gamma = W / (B H
//!   t)` (the weight of the fill over its volume). `atan(mu)` is the
//!   contacts' friction angle, not the assembly's (lower for particles
//!   that roll: `cargo xtask verify`'s Jaky case measures it), so this is
//!   a reference line, not the fill's own K0.

use glam::DVec2;
use serde::Serialize;

use crate::record::{RunRecord, WallGeometry};
use crate::stress::{self, StressSlice};

/// Cosine of the 45 degrees that separate floors, sides and roofs.
pub(crate) const ROLE_COS: f64 = std::f64::consts::FRAC_1_SQRT_2;

/// What a wall is to the fill, from its inward normal.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WallRole {
    /// Inward normal up by more than 45 degrees: carries the fill.
    Floor,
    /// Inward normal within 45 degrees of horizontal: holds the fill in.
    Side,
    /// Inward normal down by more than 45 degrees.
    Roof,
}

impl WallRole {
    /// The role of a wall with the inward unit normal `n`.
    pub fn of(n: DVec2) -> Self {
        if n.y >= ROLE_COS {
            Self::Floor
        } else if n.y <= -ROLE_COS {
            Self::Roof
        } else {
            Self::Side
        }
    }

    /// The coordinate a profile runs along: height for sides, x otherwise.
    pub fn axis(self) -> Axis {
        match self {
            Self::Side => Axis::Height,
            Self::Floor | Self::Roof => Axis::X,
        }
    }
}

/// The coordinate of a pressure profile.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// Height above the base (m).
    Height,
    /// x from the wall's lower end (m).
    X,
}

impl Axis {
    /// The name used in tables.
    pub fn name(self) -> &'static str {
        match self {
            Self::Height => "height",
            Self::X => "x",
        }
    }
}

/// Mean, spread, median and range of a set of values (non-finite ones
/// left out).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Stats {
    /// How many finite values.
    pub count: usize,
    /// Their mean (NaN, `null` in JSON, without values).
    pub mean: f64,
    /// Their sample standard deviation (`n - 1`; NaN below two values).
    pub std_dev: f64,
    /// Their median: the middle value, or the mean of the two middle
    /// values of an even count (NaN without values).
    pub median: f64,
    /// The smallest.
    pub min: f64,
    /// The largest.
    pub max: f64,
}

impl Stats {
    /// The statistics of the finite values of `values`.
    pub fn of(values: impl IntoIterator<Item = f64>) -> Self {
        let mut v: Vec<f64> = values.into_iter().filter(|x| x.is_finite()).collect();
        let n = v.len();
        if n == 0 {
            return Self {
                count: 0,
                mean: f64::NAN,
                std_dev: f64::NAN,
                median: f64::NAN,
                min: f64::NAN,
                max: f64::NAN,
            };
        }
        let mean = v.iter().sum::<f64>() / n as f64;
        let std_dev = if n >= 2 {
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1) as f64).sqrt()
        } else {
            f64::NAN
        };
        v.sort_by(f64::total_cmp);
        let median = if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        };
        Self {
            count: n,
            mean,
            std_dev,
            median,
            min: v[0],
            max: v[n - 1],
        }
    }
}

/// The fill as a whole.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Fill {
    /// Base elevation `y0` (m): the bottom plate.
    pub base_elevation_m: f64,
    /// Fill height `H` (m): the highest particle top above the base.
    pub height_m: f64,
    /// Width `B` of the bottom (m): the floor walls' length.
    pub bottom_width_m: f64,
    /// Slab thickness `t` (m).
    pub thickness_m: f64,
    /// Total weight `W` (N).
    pub weight_n: f64,
    /// `sigma_vmax` (Pa): the floor walls' vertical load over `B t`.
    pub sigma_vmax_pa: f64,
    /// `W / (B t)` (Pa): the bottom pressure with no wall friction.
    pub geostatic_sigma_v_bottom_pa: f64,
    /// The measured (Love-Weber) vertical stress of the lowest slice that
    /// particles overlap (Pa; NaN if none does).
    pub sigma_v_lowest_slice_pa: f64,
    /// Bulk unit weight `gamma = W / (B H t)` (N/m^3).
    pub unit_weight_n_per_m3: f64,
    /// Friction angle `phi = atan(mu)` (degrees).
    pub friction_angle_deg: f64,
    /// Jaky's `K0 = 1 - sin phi`.
    pub k0_jaky: f64,
    /// Bin size of the profiles (m).
    pub pressure_bin_m: f64,
    /// Mean equal-area particle diameter `2 sqrt(a b)` (m).
    pub mean_particle_diameter_m: f64,
    /// The surcharge `q` on the fill top (Pa) the K readings and the
    /// geostatic line account for ([`analyse_loaded`]); zero (left out of
    /// the summary) without a load pushing down.
    #[serde(skip_serializing_if = "is_zero")]
    pub surcharge_pa: f64,
}

/// Zero: the field is left out of the summary.
fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

/// One particle-wall contact, analysed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WallContactResult {
    /// Index of the wall.
    pub wall: usize,
    /// The particle.
    pub particle: u32,
    /// The contact point (m).
    pub point: DVec2,
    /// Height of the contact point above the base (m).
    pub height_m: f64,
    /// Depth below the fill surface `z = H - height` (m).
    pub depth_m: f64,
    /// `P_h`: the force into the wall along its outward normal (N).
    pub normal_force_n: f64,
    /// The force along the wall, in the wall's direction start -> end (N).
    pub tangential_force_n: f64,
    /// The particle's contact angle omega (degrees, `[0, 180)`; NaN if
    /// undefined).
    pub omega_deg: f64,
    /// `sigma_h = P_h / (d t)` (Pa).
    pub sigma_h_pa: f64,
    /// `sigma_vmax h / H` (Pa): eq. 23's vertical stress, height reading.
    pub sigma_v_height_pa: f64,
    /// K by eq. 23, height reading (NaN off side walls or at `h <= 0`).
    pub k_height: f64,
    /// `sigma_vmax z / H` (Pa): eq. 23's vertical stress, depth reading.
    pub sigma_v_depth_pa: f64,
    /// K by eq. 23, depth reading (NaN off side walls or at `z <= 0`).
    pub k_depth: f64,
    /// The measured vertical stress at the contact's height (Pa).
    pub sigma_v_measured_pa: f64,
    /// K against the measured vertical stress.
    pub k_measured: f64,
}

/// One bin of a wall's pressure profile.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureBin {
    /// Lower end of the bin along the profile's axis (m).
    pub from_m: f64,
    /// Upper end (m).
    pub to_m: f64,
    /// Contacts in the bin.
    pub contacts: usize,
    /// Sum of their `P_h` (N).
    pub normal_force_n: f64,
    /// Sum of their tangential forces (N).
    pub tangential_force_n: f64,
    /// Normal pressure: `sum P_h / (wall length of the bin x t)` (Pa).
    pub pressure_pa: f64,
    /// Geostatic reference at the bin's centre (Pa): side walls `K0 gamma
    /// z`, floors `gamma H`, roofs 0.
    pub geostatic_pa: f64,
}

impl PressureBin {
    /// The bin's centre (m).
    pub fn centre_m(&self) -> f64 {
        0.5 * (self.from_m + self.to_m)
    }
}

/// One wall, analysed.
#[derive(Clone, Debug, PartialEq)]
pub struct WallResult {
    /// Its index.
    pub index: usize,
    /// Its name.
    pub name: String,
    /// Floor, side or roof.
    pub role: WallRole,
    /// Sum of the forces the particles apply to it (N).
    pub force: DVec2,
    /// Sum of `P_h` (N).
    pub normal_force_n: f64,
    /// Sum of the tangential forces (N).
    pub tangential_force_n: f64,
    /// Its contacts.
    pub contacts: usize,
    /// `d`, the mean spacing of its contacts along it (m).
    pub contact_spacing_m: f64,
    /// Its pressure profile.
    pub profile: Vec<PressureBin>,
    /// K by eq. 23, height reading, over its contacts.
    pub k_height: Stats,
    /// K by eq. 23, depth reading, over its contacts.
    pub k_depth: Stats,
    /// K against the measured vertical stress over its contacts.
    pub k_measured: Stats,
    /// The aggregate K, `sum P_h / (sigma_vmax H t / 2)` (NaN off side
    /// walls and on a wall a stage removed).
    pub k_aggregate: f64,
    /// Taken away by a stage (`remove_walls`): it holds nothing, is listed
    /// as removed with no K, and averages over the side walls leave it out.
    pub removed: bool,
}

/// K pooled over the contacts of all side walls (but those a stage
/// removed: they hold nothing).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SideK {
    /// Eq. 23, height reading, over every side-wall contact.
    pub k_height: Stats,
    /// Eq. 23, depth reading, over every side-wall contact.
    pub k_depth: Stats,
    /// Against the measured vertical stress, over every side-wall contact.
    pub k_measured: Stats,
    /// `sum P_h` of all side walls over `walls sigma_vmax H t / 2`.
    pub k_aggregate: f64,
    /// How many side walls (in place).
    pub walls: usize,
}

/// The conservation checks of docs/physics.md section 6, reported, never forced.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Conservation {
    /// Sum of the horizontal wall forces (N).
    pub sum_wall_fx_n: f64,
    /// Sum of the vertical wall forces (N); minus the weight at rest.
    pub sum_wall_fy_n: f64,
    /// `sum F_x / W`: zero at rest (left against right).
    pub horizontal_wall_force_sum_over_weight: f64,
    /// `(-sum F_y - W) / W`: the relative error of the vertical wall load
    /// against the weight, zero at rest.
    pub vertical_wall_load_minus_weight_over_weight: f64,
}

/// The whole analysis of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Analysis {
    /// The fill.
    pub fill: Fill,
    /// Every wall, in world order.
    pub walls: Vec<WallResult>,
    /// K pooled over the side walls in place (`None` without one).
    pub sides: Option<SideK>,
    /// Every wall contact, in the record's order.
    pub wall_contacts: Vec<WallContactResult>,
    /// omega of every particle (degrees; NaN where undefined), by index.
    pub particle_omega_deg: Vec<f64>,
    /// The measured stress profile, slices from the bottom up.
    pub stress: Vec<StressSlice>,
    /// The conservation checks.
    pub conservation: Conservation,
    /// The reference coefficients (Jaky, Rankine, Coulomb) and the angles
    /// they come from.
    pub reference: crate::reference::Reference,
    /// The fill's solid fraction (porosity).
    pub solid_fraction: crate::grading::SolidFraction,
    /// The fill's grading and aspect ratios.
    pub grading: crate::grading::Grading,
    /// Each wall's design quantities (thrust, its height, the moment about
    /// the foot, the shear; [`crate::design`]), in world order.
    pub design: Vec<WallDesign>,
}

/// Angles within this much of 180 degrees are 0 (round-off of a
/// horizontal chord).
pub(crate) const AXIAL_WRAP_DEG: f64 = 1e-9;

/// The force-weighted axial mean of chord angles (degrees, `[0, 180)`):
/// `1/2 atan2(sum w sin 2a, sum w cos 2a)`; NaN when the weights sum to
/// zero. Input pairs are `(angle in rad, weight >= 0)`.
pub fn axial_mean_deg(chords: impl IntoIterator<Item = (f64, f64)>) -> f64 {
    let (mut s, mut c, mut w) = (0.0, 0.0, 0.0);
    for (angle, weight) in chords {
        let (s2, c2) = (2.0 * angle).sin_cos();
        s += weight * s2;
        c += weight * c2;
        w += weight;
    }
    if w.is_nan() || w <= 0.0 {
        return f64::NAN;
    }
    let mut deg = 0.5 * s.atan2(c).to_degrees();
    if deg < 0.0 {
        deg += 180.0;
    }
    // Round-off of a horizontal chord (sin 2 pi = -2e-16) lands just below
    // 180: that is 0.
    if deg >= 180.0 - AXIAL_WRAP_DEG {
        deg = 0.0;
    }
    deg
}

/// omega of every particle (by index): [`axial_mean_deg`] of its particle
/// contacts' chords, weighted by their normal force (negative forces count
/// zero).
pub fn particle_omegas(record: &RunRecord) -> Vec<f64> {
    let n = record.state.particles.len();
    let mut chords: Vec<Vec<(f64, f64)>> = vec![Vec::new(); n];
    for c in &record.state.contacts {
        let w = c.normal_force_n.max(0.0);
        for p in [c.i, c.j] {
            if let Some(list) = chords.get_mut(p as usize) {
                list.push((c.omega_rad, w));
            }
        }
    }
    chords.into_iter().map(axial_mean_deg).collect()
}

/// The bin size: the scenario's, or the mean equal-area diameter (1 m with
/// no particles).
fn bin_size(record: &RunRecord, mean_diameter: f64) -> f64 {
    match record.facts.pressure_bin_m {
        Some(b) if b > 0.0 => b,
        _ if mean_diameter > 0.0 => mean_diameter,
        _ => 1.0,
    }
}

/// A default profile bin is at least this many times the wall's contact
/// spacing `d`: a half-open bin at least as long as the pitch of a regular
/// row of contacts holds at least one of them, and the margin covers the
/// rounding of `d` (a bin of exactly the pitch puts a contact on a bin's
/// edge by chance of rounding) and a mildly irregular row.
pub(crate) const PROFILE_BIN_OVER_SPACING: f64 = 1.25;

/// The bin of each wall's pressure profile: the larger of `bin`
/// (`output.pressure_bin`, by default the mean particle diameter) and
/// [`PROFILE_BIN_OVER_SPACING`] times the contact spacing `d` (bins of one diameter against rows of contacts of a
/// similar or larger pitch alternate between empty and doubly loaded). The side walls share
/// one bin, from the largest `d` of those with three contacts or more, so
/// their profiles line up; a floor or roof has its own.
fn profile_bins(record: &RunRecord, roles: &[WallRole], spacing: &[f64], counts: &[usize], bin: f64) -> Vec<f64> {
    let usable = |k: usize| counts[k] >= 3 && spacing[k].is_finite() && !record.walls[k].removed;
    let side_d = (0..roles.len())
        .filter(|&k| roles[k] == WallRole::Side && usable(k))
        .map(|k| spacing[k])
        .fold(0.0, f64::max);
    (0..roles.len())
        .map(|k| {
            let d = match roles[k] {
                WallRole::Side => side_d,
                _ if usable(k) => spacing[k],
                _ => 0.0,
            };
            bin.max(PROFILE_BIN_OVER_SPACING * d)
        })
        .collect()
}

fn unit_dir(w: &WallGeometry) -> DVec2 {
    (w.segment.end - w.segment.start).normalize_or_zero()
}

/// Analyses a run (no surcharge on the fill top).
pub fn analyse(record: &RunRecord) -> Analysis {
    analyse_loaded(record, 0.0)
}

/// Analyses a run whose fill top carries the downward load force `F` (N,
/// [`crate::design::surcharge_force_n`]), the surcharge `q = F / (B t)`
/// (Pa): the depth
/// reading's vertical stress becomes `q + (sigma_vmax - q) z / H` (linear
/// from `q` at the top to the measured `sigma_vmax` at the bottom), the
/// aggregate K's reference resultant `(q + sigma_vmax) H t / 2`, the
/// geostatic line `K0 (q + gamma z)` (floors `gamma H + q`). With `q = 0`
/// it is [`analyse`], bit for bit.
pub fn analyse_loaded(record: &RunRecord, surcharge_force_n: f64) -> Analysis {
    let t = record.facts.thickness_m;
    let particles = &record.state.particles;
    let roles: Vec<WallRole> = record.walls.iter().map(|w| WallRole::of(w.segment.normal)).collect();
    let floors: Vec<usize> = (0..record.walls.len())
        .filter(|&k| roles[k] == WallRole::Floor)
        .collect();

    let lowest_particle = particles
        .iter()
        .map(|p| p.position.y - p.half_height())
        .fold(f64::INFINITY, f64::min);
    let base = if floors.is_empty() {
        if lowest_particle.is_finite() {
            lowest_particle
        } else {
            0.0
        }
    } else {
        floors
            .iter()
            .map(|&k| record.walls[k].segment.start.y.min(record.walls[k].segment.end.y))
            .fold(f64::INFINITY, f64::min)
    };
    let top = particles
        .iter()
        .map(|p| p.position.y + p.half_height())
        .fold(f64::NEG_INFINITY, f64::max);
    let height = if top.is_finite() { (top - base).max(0.0) } else { 0.0 };
    // The bottom's left end (the floors' lowest x, else the particles').
    let x_lo = if floors.is_empty() {
        particles
            .iter()
            .map(|p| p.position.x - p.a_m)
            .fold(f64::INFINITY, f64::min)
    } else {
        floors
            .iter()
            .map(|&k| record.walls[k].segment.start.x.min(record.walls[k].segment.end.x))
            .fold(f64::INFINITY, f64::min)
    };
    let bottom_width = if floors.is_empty() {
        let (lo, hi) = crate::record::x_extent(particles);
        if hi > lo { hi - lo } else { 0.0 }
    } else {
        floors.iter().map(|&k| record.walls[k].segment.length()).sum()
    };
    let mean_diameter = if particles.is_empty() {
        0.0
    } else {
        particles.iter().map(|p| p.diameter()).sum::<f64>() / particles.len() as f64
    };
    let bin = bin_size(record, mean_diameter);
    let weight = record.weight_n();

    // Wall totals, from the contact table in its order.
    let mut totals = vec![DVec2::ZERO; record.walls.len()];
    let mut counts = vec![0usize; record.walls.len()];
    for c in &record.state.wall_contacts {
        if let Some(f) = totals.get_mut(c.wall) {
            *f += c.force_on_wall;
            counts[c.wall] += 1;
        }
    }
    let floor_load: f64 = floors.iter().map(|&k| -totals[k].y).sum();
    // Without a floor there is no bottom pressure to measure.
    let sigma_vmax = if floors.is_empty() {
        f64::NAN
    } else {
        floor_load / (bottom_width * t)
    };
    let gamma = weight / (bottom_width * height * t);
    let q = if surcharge_force_n > 0.0 && bottom_width > 0.0 {
        surcharge_force_n / (bottom_width * t)
    } else {
        0.0
    };
    let phi = record.facts.friction.atan();
    let k0 = 1.0 - phi.sin();

    let stress = stress::profile(record, base, height, bin, bottom_width);
    let omegas = particle_omegas(record);

    // Spacing d per wall, along the wall.
    let spacing: Vec<f64> = (0..record.walls.len())
        .map(|k| {
            let w = &record.walls[k];
            let dir = unit_dir(w);
            let s: Vec<f64> = record
                .state
                .wall_contacts
                .iter()
                .filter(|c| c.wall == k)
                .map(|c| (c.point - w.segment.start).dot(dir))
                .collect();
            match s.len() {
                0 => f64::NAN,
                1 => height,
                n => {
                    let lo = s.iter().copied().fold(f64::INFINITY, f64::min);
                    let hi = s.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                    (hi - lo) / (n - 1) as f64
                }
            }
        })
        .collect();

    let wall_contacts: Vec<WallContactResult> = record
        .state
        .wall_contacts
        .iter()
        .filter(|c| c.wall < record.walls.len())
        .map(|c| {
            let w = &record.walls[c.wall];
            let outward = -w.segment.normal;
            let h = c.point.y - base;
            let z = height - h;
            let p_h = c.force_on_wall.dot(outward);
            let side = roles[c.wall] == WallRole::Side;
            let sigma_h = p_h / (spacing[c.wall] * t);
            let sigma_v_height = sigma_vmax * h / height;
            let sigma_v_depth = if q == 0.0 {
                sigma_vmax * z / height
            } else {
                q + (sigma_vmax - q) * z / height
            };
            let sigma_v_measured = stress::sigma_v_at(&stress, h);
            let k_height = if side && h > 0.0 {
                sigma_h / sigma_v_height
            } else {
                f64::NAN
            };
            let k_depth = if side && z > 0.0 {
                sigma_h / sigma_v_depth
            } else {
                f64::NAN
            };
            let k_measured = if side && sigma_v_measured > 0.0 {
                sigma_h / sigma_v_measured
            } else {
                f64::NAN
            };
            WallContactResult {
                wall: c.wall,
                particle: c.particle,
                point: c.point,
                height_m: h,
                depth_m: z,
                normal_force_n: p_h,
                tangential_force_n: c.force_on_wall.dot(unit_dir(w)),
                omega_deg: omegas.get(c.particle as usize).copied().unwrap_or(f64::NAN),
                sigma_h_pa: sigma_h,
                sigma_v_height_pa: sigma_v_height,
                k_height,
                sigma_v_depth_pa: sigma_v_depth,
                k_depth,
                sigma_v_measured_pa: sigma_v_measured,
                k_measured,
            }
        })
        .collect();

    // The resultant of the triangular pressure K sigma_vmax z / H with K =
    // 1, the aggregate K's denominator.
    // With a surcharge, of the trapezoid from q at the top to sigma_vmax.
    let profile_bins = profile_bins(record, &roles, &spacing, &counts, bin);
    let triangle = if q == 0.0 {
        sigma_vmax * height * t / 2.0
    } else {
        (q + sigma_vmax) * height * t / 2.0
    };
    let walls: Vec<WallResult> = record
        .walls
        .iter()
        .enumerate()
        .map(|(k, w)| {
            let role = roles[k];
            let mine: Vec<&WallContactResult> = wall_contacts.iter().filter(|c| c.wall == k).collect();
            let profile = pressure_profile(w, role, &mine, height, profile_bins[k], t, k0, gamma, q);
            let normal_force: f64 = mine.iter().map(|c| c.normal_force_n).sum();
            WallResult {
                index: k,
                name: w.name.clone(),
                role,
                force: totals[k],
                normal_force_n: normal_force,
                tangential_force_n: mine.iter().map(|c| c.tangential_force_n).sum(),
                contacts: counts[k],
                contact_spacing_m: spacing[k],
                profile,
                k_height: Stats::of(mine.iter().map(|c| c.k_height)),
                k_depth: Stats::of(mine.iter().map(|c| c.k_depth)),
                k_measured: Stats::of(mine.iter().map(|c| c.k_measured)),
                // A wall a stage took away holds nothing: no aggregate.
                k_aggregate: if role == WallRole::Side && !w.removed {
                    normal_force / triangle
                } else {
                    f64::NAN
                },
                removed: w.removed,
            }
        })
        .collect();
    let side_walls: Vec<&WallResult> = walls
        .iter()
        .filter(|w| w.role == WallRole::Side && !record.walls[w.index].removed)
        .collect();
    let sides = (!side_walls.is_empty()).then(|| {
        let on_sides = || {
            wall_contacts
                .iter()
                .filter(|c| side_walls.iter().any(|w| w.index == c.wall))
        };
        SideK {
            k_height: Stats::of(on_sides().map(|c| c.k_height)),
            k_depth: Stats::of(on_sides().map(|c| c.k_depth)),
            k_measured: Stats::of(on_sides().map(|c| c.k_measured)),
            k_aggregate: side_walls.iter().map(|w| w.normal_force_n).sum::<f64>()
                / (side_walls.len() as f64 * triangle),
            walls: side_walls.len(),
        }
    });

    let sum: DVec2 = totals.iter().copied().sum();
    let mut analysis = Analysis {
        fill: Fill {
            base_elevation_m: base,
            height_m: height,
            bottom_width_m: bottom_width,
            thickness_m: t,
            weight_n: weight,
            sigma_vmax_pa: sigma_vmax,
            geostatic_sigma_v_bottom_pa: weight / (bottom_width * t),
            sigma_v_lowest_slice_pa: stress::lowest_sigma_v(&stress),
            unit_weight_n_per_m3: gamma,
            friction_angle_deg: phi.to_degrees(),
            k0_jaky: k0,
            pressure_bin_m: bin,
            mean_particle_diameter_m: mean_diameter,
            surcharge_pa: q,
        },
        walls,
        sides,
        wall_contacts,
        particle_omega_deg: omegas,
        stress,
        conservation: Conservation {
            sum_wall_fx_n: sum.x,
            sum_wall_fy_n: sum.y,
            horizontal_wall_force_sum_over_weight: sum.x / weight,
            vertical_wall_load_minus_weight_over_weight: (-sum.y - weight) / weight,
        },
        reference: crate::reference::Reference::of(&record.facts),
        solid_fraction: crate::grading::SolidFraction::of(
            particles,
            x_lo,
            x_lo + bottom_width,
            base,
            height,
            mean_diameter,
        ),
        grading: crate::grading::Grading::of(particles),
        design: Vec::new(),
    };
    analysis.design = design(record, &analysis);
    analysis
}

/// The pressure profile of one wall: bins of height (sides) or x (floors,
/// roofs), every bin from the wall's lower end to the fill height (sides)
/// or the wall's far end.
#[expect(
    clippy::too_many_arguments,
    reason = "the wall, its contacts and the fill's numbers the bins need, each named as in the definitions"
)]
fn pressure_profile(
    w: &WallGeometry,
    role: WallRole,
    mine: &[&WallContactResult],
    height: f64,
    bin: f64,
    t: f64,
    k0: f64,
    gamma: f64,
    q: f64,
) -> Vec<PressureBin> {
    let dir = unit_dir(w);
    let (s, e) = (w.segment.start, w.segment.end);
    // Position of each contact on the axis, and the axis's range.
    let (coords, lo, hi, per_axis_length): (Vec<f64>, f64, f64, f64) = match role.axis() {
        Axis::Height => {
            let coords: Vec<f64> = mine.iter().map(|c| c.height_m).collect();
            let hi = coords.iter().copied().fold(height, f64::max);
            (coords, 0.0, hi, 1.0 / dir.y.abs().max(1e-12))
        }
        Axis::X => {
            let lo = s.x.min(e.x);
            let hi = s.x.max(e.x);
            let coords: Vec<f64> = mine.iter().map(|c| c.point.x - lo).collect();
            (coords, 0.0, hi - lo, 1.0 / dir.x.abs().max(1e-12))
        }
    };
    let n = (((hi - lo) / bin).ceil() as usize).max(1);
    let mut bins: Vec<PressureBin> = (0..n)
        .map(|k| {
            let from = lo + k as f64 * bin;
            let to = from + bin;
            let centre = 0.5 * (from + to);
            let geostatic = match role {
                WallRole::Side if q != 0.0 => k0 * (q + gamma * (height - centre).max(0.0)),
                WallRole::Side => k0 * gamma * (height - centre).max(0.0),
                WallRole::Floor => gamma * height + q,
                WallRole::Roof => 0.0,
            };
            PressureBin {
                from_m: from,
                to_m: to,
                contacts: 0,
                normal_force_n: 0.0,
                tangential_force_n: 0.0,
                pressure_pa: 0.0,
                geostatic_pa: geostatic,
            }
        })
        .collect();
    for (c, x) in mine.iter().zip(&coords) {
        let k = ((x / bin).floor().max(0.0) as usize).min(n - 1);
        let b = &mut bins[k];
        b.contacts += 1;
        b.normal_force_n += c.normal_force_n;
        b.tangential_force_n += c.tangential_force_n;
    }
    for b in &mut bins {
        b.pressure_pa = b.normal_force_n / (bin * per_axis_length * t);
    }
    bins
}

/// A wall's design quantities (`summary.json`'s `walls[].design`; the
/// definitions are [`crate::design`]'s).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct WallDesign {
    /// The foot `(x, y)` (m): a side wall's lower end, a floor's or roof's
    /// left end.
    pub foot_m: [f64; 2],
    /// Thrust `P = sum P_h` (N, per slab thickness `t`).
    pub thrust_n: f64,
    /// `P / t` (N per m of thickness).
    pub thrust_n_per_m: f64,
    /// Side walls: the resultant's height above the foot (m); NaN on floors
    /// and roofs and without thrust.
    pub height_of_application_m: f64,
    /// The resultant's position along the wall from the foot (m; NaN
    /// without thrust).
    pub position_m: f64,
    /// Overturning moment of the normal forces about the foot, `sum P_h
    /// s_c` (N m, per `t`).
    pub moment_about_foot_n_m: f64,
    /// `M / t` (N m per m of thickness).
    pub moment_about_foot_n_m_per_m: f64,
    /// Shear resultant along the wall, positive towards the foot (N, per
    /// `t`).
    pub shear_n: f64,
    /// `S / t` (N per m of thickness).
    pub shear_n_per_m: f64,
}

/// The foot of `w` with the role `role`, and the unit vector from it
/// along the wall.
pub fn foot(w: &WallGeometry, role: WallRole) -> (DVec2, DVec2) {
    let (s, e) = (w.segment.start, w.segment.end);
    let start_is_foot = match role {
        WallRole::Side => s.y <= e.y,
        WallRole::Floor | WallRole::Roof => s.x <= e.x,
    };
    let (a, b) = if start_is_foot { (s, e) } else { (e, s) };
    (a, (b - a).normalize_or_zero())
}

/// The design quantities of wall `k` of `analysis` (`record`'s geometry).
pub fn wall_design(record: &RunRecord, analysis: &Analysis, k: usize) -> WallDesign {
    let t = analysis.fill.thickness_m;
    let w = &analysis.walls[k];
    let geometry = &record.walls[k];
    let (foot, up) = foot(geometry, w.role);
    // The tangential force is along start -> end: towards the foot is
    // minus that when the foot is the start.
    let towards_foot = -(geometry.segment.end - geometry.segment.start)
        .normalize_or_zero()
        .dot(up);
    let (mut thrust, mut moment, mut lever_y, mut shear) = (0.0, 0.0, 0.0, 0.0);
    for c in analysis.wall_contacts.iter().filter(|c| c.wall == k) {
        let r = c.point - foot;
        thrust += c.normal_force_n;
        moment += c.normal_force_n * r.dot(up);
        lever_y += c.normal_force_n * r.y;
        shear += c.tangential_force_n * towards_foot;
    }
    let defined = thrust != 0.0;
    WallDesign {
        foot_m: foot.to_array(),
        thrust_n: thrust,
        thrust_n_per_m: thrust / t,
        height_of_application_m: if defined && w.role == WallRole::Side {
            lever_y / thrust
        } else {
            f64::NAN
        },
        position_m: if defined { moment / thrust } else { f64::NAN },
        moment_about_foot_n_m: moment,
        moment_about_foot_n_m_per_m: moment / t,
        shear_n: shear,
        shear_n_per_m: shear / t,
    }
}

/// Every wall's design quantities, in world order.
pub fn design(record: &RunRecord, analysis: &Analysis) -> Vec<WallDesign> {
    (0..analysis.walls.len())
        .map(|k| wall_design(record, analysis, k))
        .collect()
}
