//! The analysis of a small regular packing, every number worked out by
//! hand (see `common/mod.rs` for the packing).
//!
//! By hand, with m g = 20 N, r = 0.1 m, B = 0.4 m, t = 0.5 m, P = (30, 20,
//! 25) N:
//!
//! - weight W = 6 m g = 120 N; fill height H = 6 r = 0.6 m (the top row's
//!   tops), base 0;
//! - sigma_vmax = bottom load / (B t) = 120 / 0.2 = 600 Pa;
//! - wall contacts at heights 0.1, 0.3, 0.5 m, depths z = 0.5, 0.3, 0.1 m,
//!   spacing d = (0.5 - 0.1) / 2 = 0.2 m;
//! - sigma_h = P / (d t) = P / 0.1 = 300, 200, 250 Pa;
//! - sigma_vmax z / H = 500, 300, 100 Pa, so K = 0.6, 2/3, 2.5;
//! - bins of one diameter (0.2 m): one contact each, pressure P / (0.2 x
//!   0.5) = 300, 200, 250 Pa; geostatic K0 gamma z with K0 = 0.5, gamma =
//!   W / (B H t) = 1000 N/m^3 at the bins' centres: 250, 150, 50 Pa;
//! - Love-Weber, row k: each disc has sum l_y f_y = -(2 N - 2 k - 1) m g r
//!   (N = 3 rows), two discs, over B D t = 0.04 m^3: sigma_v = (5 - 2 k) x
//!   100 = 500, 300, 100 Pa (no wall friction: the linear profile), and
//!   sum l_x f_x = -2 P_k r per disc: sigma_h = 4 P_k r / 0.04 = 10 P_k; so
//!   K against the measured sigma_v is K again;
//! - omega of a left-column disc: its chords are horizontal (up and down
//!   the column, weights the column loads) and vertical (across the row,
//!   weight P_k); the axial mean is 0 degrees where the column load is
//!   larger and 90 degrees where P_k is: row 0: 40 + 0 vs 30 -> 0; row 1:
//!   20 + 40 vs 20 -> 0; row 2: 20 vs 25 -> 90.

mod common;

use common::{G, M, P, ROWS, packing};
use sabo_report::analyse;
use sabo_report::analysis::{Axis, WallRole, axial_mean_deg};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * b.abs().max(1.0)
}

macro_rules! assert_close {
    ($a:expr, $b:expr) => {{
        let (a, b) = ($a, $b);
        assert!(close(a, b), "{} = {a}, expected {b}", stringify!($a));
    }};
}

#[test]
fn fill_height_bottom_pressure_and_conservation() {
    let a = analyse(&packing());
    let f = a.fill;
    assert_close!(f.weight_n, 6.0 * M * G);
    assert_close!(f.base_elevation_m, 0.0);
    assert_close!(f.height_m, 0.6);
    assert_close!(f.bottom_width_m, 0.4);
    assert_close!(f.sigma_vmax_pa, 600.0);
    assert_close!(f.geostatic_sigma_v_bottom_pa, 600.0);
    assert_close!(f.unit_weight_n_per_m3, 1000.0);
    assert_close!(f.k0_jaky, 0.5);
    assert_close!(f.pressure_bin_m, 0.2);
    let c = a.conservation;
    assert_close!(c.sum_wall_fx_n, 0.0);
    assert_close!(c.sum_wall_fy_n, -120.0);
    assert_close!(c.vertical_wall_load_minus_weight_over_weight, 0.0);
    let roles: Vec<WallRole> = a.walls.iter().map(|w| w.role).collect();
    assert_eq!(roles, [WallRole::Floor, WallRole::Side, WallRole::Side]);
}

#[test]
fn wall_pressure_k_and_omega_match_the_hand_values() {
    let a = analyse(&packing());
    let expected_k = [0.6, 200.0 / 300.0, 2.5];
    let expected_sigma_h = [300.0, 200.0, 250.0];
    let expected_omega = [0.0, 0.0, 90.0];
    for wall in [1, 2] {
        let w = &a.walls[wall];
        assert_close!(w.contact_spacing_m, 0.2);
        assert_eq!(w.contacts, ROWS);
        assert_close!(w.normal_force_n, P.iter().sum::<f64>());
        let mut cs: Vec<_> = a.wall_contacts.iter().filter(|c| c.wall == wall).collect();
        cs.sort_by(|x, y| x.height_m.total_cmp(&y.height_m));
        for (k, c) in cs.iter().enumerate() {
            assert_close!(c.height_m, 0.1 + 0.2 * k as f64);
            assert_close!(c.depth_m, 0.5 - 0.2 * k as f64);
            assert_close!(c.normal_force_n, P[k]);
            assert_close!(c.sigma_h_pa, expected_sigma_h[k]);
            assert_close!(c.k, expected_k[k]);
            assert_close!(c.sigma_v_measured_pa, 500.0 - 200.0 * k as f64);
            assert_close!(c.k_measured, expected_k[k]);
            if wall == 1 {
                assert_close!(c.omega_deg, expected_omega[k]);
            }
        }
        // The profile: one contact per bin, P over (0.2 m x 0.5 m).
        assert_eq!(w.role.axis(), Axis::Height);
        assert_eq!(w.profile.len(), 3);
        for (k, b) in w.profile.iter().enumerate() {
            assert_close!(b.from_m, 0.2 * k as f64);
            assert_eq!(b.contacts, 1);
            assert_close!(b.pressure_pa, P[k] / 0.1);
            assert_close!(b.geostatic_pa, 0.5 * 1000.0 * (0.5 - 0.2 * k as f64));
        }
        let mean = expected_k.iter().sum::<f64>() / 3.0;
        assert_close!(w.k.mean, mean);
        let var = expected_k.iter().map(|k| (k - mean).powi(2)).sum::<f64>() / 2.0;
        assert_close!(w.k.std_dev, var.sqrt());
        assert_close!(w.k.max, 2.5);
    }
    // The bottom: a floor, profiled along x, no K.
    let b = &a.walls[0];
    assert_eq!(b.role.axis(), Axis::X);
    assert_eq!(b.profile.iter().map(|p| p.contacts).sum::<usize>(), 2);
    assert_eq!(b.k.count, 0);
    assert_close!(b.profile[0].pressure_pa, 60.0 / (0.2 * 0.5));
}

#[test]
fn the_love_weber_profile_matches_the_hand_values() {
    let a = analyse(&packing());
    assert_eq!(a.stress.len(), 3);
    for (k, s) in a.stress.iter().enumerate() {
        assert_eq!(s.particles, 2);
        assert_close!(s.sigma_v_pa, 100.0 * (5.0 - 2.0 * k as f64));
        assert_close!(s.sigma_h_pa, 10.0 * P[k]);
        assert_close!(s.sigma_xy_pa, 0.0);
    }
    assert_close!(a.fill.sigma_v_lowest_slice_pa, 500.0);
}

#[test]
fn the_axial_mean_of_chords_by_hand() {
    // 30 and 60 degrees, weights 1 and 3: doubled angles 60 and 120,
    // sum (sin, cos) = (2 sqrt 3, -1), half the angle of that.
    let expected = 0.5 * (std::f64::consts::PI - (2.0 * 3f64.sqrt()).atan()).to_degrees();
    assert_close!(
        axial_mean_deg([(30f64.to_radians(), 1.0), (60f64.to_radians(), 3.0)]),
        expected
    );
    // Chords are lines: 10 and 170 degrees average to 0, not 90; an angle
    // and its reverse are the same chord.
    assert!(axial_mean_deg([(10f64.to_radians(), 1.0), (170f64.to_radians(), 1.0)]).abs() < 1e-9);
    assert_close!(axial_mean_deg([(-135f64.to_radians(), 2.0)]), 45.0);
    assert!(axial_mean_deg([(0.3, 0.0)]).is_nan());
    assert!(axial_mean_deg([]).is_nan());
}
