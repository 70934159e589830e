//! A small regular packing built by hand, whose earth pressure is worked
//! out by hand in the tests.
//!
//! Two columns of three discs (radius r = 0.1 m, mass m = 2 kg, g = 10
//! m/s^2, so m g = 20 N) stand in a frame of inner width B = 4 r = 0.4 m,
//! thickness t = 0.5 m, frictionless: every vertical contact carries the
//! weight above it, the bottom plate 3 m g under each column, and row k is
//! squeezed sideways by the force P_k: each side wall pushes row k in by
//! P_k and the two discs of the row push each other apart by P_k. Every
//! disc is in equilibrium. Particle index `2 k + c` for column c, row k.

#![expect(
    clippy::needless_range_loop,
    reason = "rows `k` and columns `c` are indexed as the worked numbers above name them (particle `2 k + c`)"
)]

use glam::DVec2;
use sabo_core::sabo_geom::Wall;
use sabo_report::record::{ContactRow, ParticleRow, WallContactRow};
use sabo_report::{RunFacts, RunRecord, RunState, WallGeometry};

/// Disc radius (m).
pub const R: f64 = 0.1;
/// Disc mass (kg).
pub const M: f64 = 2.0;
/// Gravity (m/s^2).
pub const G: f64 = 10.0;
/// Thickness (m).
pub const T: f64 = 0.5;
/// Rows.
pub const ROWS: usize = 3;
/// The sideways squeeze of each row (N), bottom up.
pub const P: [f64; ROWS] = [30.0, 20.0, 25.0];

/// The hand-built record.
pub fn packing() -> RunRecord {
    packing_squeezed(&P)
}

/// The same packing with `squeeze.len()` rows, row k squeezed sideways by
/// `squeeze[k]` (N), bottom up.
pub fn packing_squeezed(squeeze: &[f64]) -> RunRecord {
    let mg = M * G;
    let rows = squeeze.len();
    let mut particles = Vec::new();
    for k in 0..rows {
        for c in 0..2 {
            particles.push(ParticleRow {
                index: (2 * k + c) as u32,
                position: DVec2::new(R + 2.0 * R * c as f64, R + 2.0 * R * k as f64),
                angle_rad: 0.0,
                a_m: R,
                b_m: R,
                velocity: DVec2::ZERO,
                angular_velocity: 0.0,
                force: DVec2::ZERO,
                moment: 0.0,
                mass_kg: M,
            });
        }
    }
    let mut contacts = Vec::new();
    for k in 0..rows {
        let y = R + 2.0 * R * k as f64;
        // Within the row: normal +x from the left disc (i) to the right one,
        // chord vertical (omega = 90 degrees).
        contacts.push(ContactRow {
            i: (2 * k) as u32,
            j: (2 * k + 1) as u32,
            point: DVec2::new(2.0 * R, y),
            width_m: 0.01,
            omega_rad: std::f64::consts::FRAC_PI_2,
            normal: DVec2::X,
            normal_force_n: squeeze[k],
            shear_force_n: 0.0,
            force_on_i: DVec2::new(-squeeze[k], 0.0),
            overlap_m: 1e-4,
        });
        if k + 1 < rows {
            // Up the column: normal +y from the lower disc (i), chord
            // horizontal (omega = 180 degrees, the tangent being -x).
            let load = (rows - 1 - k) as f64 * mg;
            for c in 0..2 {
                contacts.push(ContactRow {
                    i: (2 * k + c) as u32,
                    j: (2 * (k + 1) + c) as u32,
                    point: DVec2::new(R + 2.0 * R * c as f64, 2.0 * R * (k + 1) as f64),
                    width_m: 0.01,
                    omega_rad: std::f64::consts::PI,
                    normal: DVec2::Y,
                    normal_force_n: load,
                    shear_force_n: 0.0,
                    force_on_i: DVec2::new(0.0, -load),
                    overlap_m: 1e-4,
                });
            }
        }
    }
    contacts.sort_by_key(|c| (c.i, c.j));
    let (bottom, left, right) = (0, 1, 2);
    let mut wall_contacts = Vec::new();
    for k in 0..rows {
        let y = R + 2.0 * R * k as f64;
        for c in 0..2 {
            let p = (2 * k + c) as u32;
            if k == 0 {
                wall_contacts.push(WallContactRow {
                    wall: bottom,
                    particle: p,
                    point: DVec2::new(R + 2.0 * R * c as f64, 0.0),
                    width_m: 0.01,
                    normal: -DVec2::Y,
                    normal_force_n: rows as f64 * mg,
                    shear_force_n: 0.0,
                    force_on_wall: DVec2::new(0.0, -(rows as f64) * mg),
                    overlap_m: 1e-4,
                });
            }
            let (wall, x, n) = if c == 0 {
                (left, 0.0, -1.0)
            } else {
                (right, 4.0 * R, 1.0)
            };
            wall_contacts.push(WallContactRow {
                wall,
                particle: p,
                point: DVec2::new(x, y),
                width_m: 0.01,
                normal: DVec2::new(n, 0.0),
                normal_force_n: squeeze[k],
                shear_force_n: 0.0,
                force_on_wall: DVec2::new(n * squeeze[k], 0.0),
                overlap_m: 1e-4,
            });
        }
    }
    wall_contacts.sort_by_key(|c| (c.particle, c.wall));
    let wall = |name: &str, a: (f64, f64), b: (f64, f64)| WallGeometry {
        removed: false,
        name: name.into(),
        segment: Wall::new(DVec2::new(a.0, a.1), DVec2::new(b.0, b.1)).unwrap(),
    };
    RunRecord {
        facts: RunFacts {
            scenario: "hand-packing".into(),
            thickness_m: T,
            gravity_m_per_s2: G,
            // 30 degrees: Jaky's K0 = 1 - sin 30 = 0.5.
            friction: 30f64.to_radians().tan(),
            wall_friction: 30f64.to_radians().tan(),
            reference_friction_angle_rad: None,
            reference_wall_friction_angle_rad: None,
            pressure_bin_m: None,
        },
        walls: vec![
            wall("bottom", (0.0, 0.0), (4.0 * R, 0.0)),
            wall("left", (0.0, 1.0), (0.0, 0.0)),
            wall("right", (4.0 * R, 0.0), (4.0 * R, 1.0)),
        ],
        state: RunState {
            time_s: 1.5,
            particles,
            contacts,
            wall_contacts,
        },
    }
}

/// Vertical semi-axis of the upright ellipses (m).
pub const UPRIGHT_A: f64 = 0.1;
/// Their horizontal semi-axis (m).
pub const UPRIGHT_B: f64 = 0.05;
/// Row pitch of the upright ellipses (m): tip to tip.
pub const UPRIGHT_PITCH: f64 = 0.2;
/// Columns of the upright ellipses.
pub const UPRIGHT_COLUMNS: usize = 3;
/// Rows of the upright ellipses.
pub const UPRIGHT_ROWS: usize = 3;
/// The slice height of the upright packing's stress profile (m): less
/// than the row pitch, so some slices hold no particle centre.
pub const UPRIGHT_SLICE: f64 = 0.14;

/// Three columns of three upright ellipses (semi-axes 0.1 m vertical,
/// 0.05 m horizontal, mass m = 2 kg, m g = 20 N) standing tip on tip in
/// rows 0.2 m apart, in a frame 0.3 m wide (t = 0.5 m), frictionless and
/// without sideways forces: each tip contact carries the weight of the
/// ellipses above it, the floor 3 m g under each column, and every
/// ellipse is in equilibrium. Particle index `3 k + c` for column c, row
/// k; stress slices of 0.14 m.
pub fn upright_rows() -> RunRecord {
    let mg = M * G;
    let (cols, rows) = (UPRIGHT_COLUMNS, UPRIGHT_ROWS);
    let x = |c: usize| UPRIGHT_B + 2.0 * UPRIGHT_B * c as f64;
    let mut particles = Vec::new();
    for k in 0..rows {
        for c in 0..cols {
            particles.push(ParticleRow {
                index: (cols * k + c) as u32,
                position: DVec2::new(x(c), UPRIGHT_A + UPRIGHT_PITCH * k as f64),
                angle_rad: std::f64::consts::FRAC_PI_2,
                a_m: UPRIGHT_A,
                b_m: UPRIGHT_B,
                velocity: DVec2::ZERO,
                angular_velocity: 0.0,
                force: DVec2::ZERO,
                moment: 0.0,
                mass_kg: M,
            });
        }
    }
    let mut contacts = Vec::new();
    for k in 0..rows - 1 {
        // Tip on tip: normal +y from the lower ellipse (i), which the upper
        // one pushes down by the weight of the rows above row k.
        let load = (rows - 1 - k) as f64 * mg;
        for c in 0..cols {
            contacts.push(ContactRow {
                i: (cols * k + c) as u32,
                j: (cols * (k + 1) + c) as u32,
                point: DVec2::new(x(c), UPRIGHT_PITCH * (k + 1) as f64),
                width_m: 0.005,
                omega_rad: std::f64::consts::PI,
                normal: DVec2::Y,
                normal_force_n: load,
                shear_force_n: 0.0,
                force_on_i: DVec2::new(0.0, -load),
                overlap_m: 1e-5,
            });
        }
    }
    contacts.sort_by_key(|c| (c.i, c.j));
    let wall_contacts = (0..cols)
        .map(|c| WallContactRow {
            wall: 0,
            particle: c as u32,
            point: DVec2::new(x(c), 0.0),
            width_m: 0.005,
            normal: -DVec2::Y,
            normal_force_n: rows as f64 * mg,
            shear_force_n: 0.0,
            force_on_wall: DVec2::new(0.0, -(rows as f64) * mg),
            overlap_m: 1e-5,
        })
        .collect();
    let width = 2.0 * UPRIGHT_B * cols as f64;
    let wall = |name: &str, a: (f64, f64), b: (f64, f64)| WallGeometry {
        removed: false,
        name: name.into(),
        segment: Wall::new(DVec2::new(a.0, a.1), DVec2::new(b.0, b.1)).unwrap(),
    };
    RunRecord {
        facts: RunFacts {
            scenario: "upright-rows".into(),
            thickness_m: T,
            gravity_m_per_s2: G,
            friction: 0.5,
            wall_friction: 0.5,
            reference_friction_angle_rad: None,
            reference_wall_friction_angle_rad: None,
            pressure_bin_m: Some(UPRIGHT_SLICE),
        },
        walls: vec![
            wall("bottom", (0.0, 0.0), (width, 0.0)),
            wall("left", (0.0, 1.0), (0.0, 0.0)),
            wall("right", (width, 0.0), (width, 1.0)),
        ],
        state: RunState {
            time_s: 1.0,
            particles,
            contacts,
            wall_contacts,
        },
    }
}
