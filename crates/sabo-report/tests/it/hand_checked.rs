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
//! - sigma_vmax z / H = 500, 300, 100 Pa, so K (depth reading) = 0.6,
//!   2/3, 2.5; sigma_vmax h / H = 100, 300, 500 Pa, so K (height reading) =
//!   3, 2/3, 0.5; aggregate sum P / (sigma_vmax H t / 2) = 75 / 90 = 5/6;
//! - wall bins of 1.25 d = 0.25 m (larger than one diameter, 0.2 m): one
//!   contact each, pressure P / (0.25 x 0.5) = 240, 160, 200 Pa; geostatic
//!   K0 gamma z with K0 = 0.5, gamma = W / (B H t) = 1000 N/m^3 at the
//!   bins' centres 0.125, 0.375, 0.625 m: 237.5, 112.5, 0 Pa (above H);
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

use crate::common;

use common::{G, M, P, ROWS, packing, packing_squeezed};
use sabo_report::analyse;
use sabo_report::analysis::{Axis, Stats, WallRole, axial_mean_deg};

/// Equal to 1e-12 relative (absolute below 1): every expected value here
/// is a few exactly representable or simple decimal inputs put through a
/// handful of operations, so the code's round-off is some 1e-16 relative
/// and 1e-12 leaves room for the order of its sums, while any slip in a
/// formula (a wrong reading, a lost factor 2) is off by far more.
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
            assert_close!(c.k_depth, expected_k[k]);
            assert_close!(c.k_height, [3.0, 200.0 / 300.0, 0.5][k]);
            assert_close!(c.sigma_v_measured_pa, 500.0 - 200.0 * k as f64);
            assert_close!(c.k_measured, expected_k[k]);
            if wall == 1 {
                assert_close!(c.omega_deg, expected_omega[k]);
            }
        }
        // The profile: one contact per bin, P over (0.25 m x 0.5 m).
        assert_eq!(w.role.axis(), Axis::Height);
        assert_eq!(w.profile.len(), 3);
        for (k, b) in w.profile.iter().enumerate() {
            assert_close!(b.from_m, 0.25 * k as f64);
            assert_eq!(b.contacts, 1);
            assert_close!(b.pressure_pa, P[k] / 0.125);
            assert_close!(b.geostatic_pa, [237.5, 112.5, 0.0][k]);
        }
        let mean = expected_k.iter().sum::<f64>() / 3.0;
        assert_close!(w.k_depth.mean, mean);
        let var = expected_k.iter().map(|k| (k - mean).powi(2)).sum::<f64>() / 2.0;
        assert_close!(w.k_depth.std_dev, var.sqrt());
        assert_close!(w.k_depth.max, 2.5);
        assert_close!(w.k_depth.median, 200.0 / 300.0);
        assert_close!(w.k_aggregate, 75.0 / 90.0);
    }
    // The bottom: a floor, profiled along x, no K.
    let b = &a.walls[0];
    assert_eq!(b.role.axis(), Axis::X);
    assert_eq!(b.profile.iter().map(|p| p.contacts).sum::<usize>(), 2);
    assert_eq!(b.k_depth.count, 0);
    assert_eq!(b.k_height.count, 0);
    assert!(b.k_aggregate.is_nan());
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

/// Both readings of eq. 23, their medians and the aggregate, on the packing
/// with four rows squeezed by P = (35, 20, 12, 4) N, by hand:
///
/// - W = 8 m g = 160 N, H = 8 r = 0.8 m, sigma_vmax = 160 / (0.4 x 0.5) =
///   800 Pa, so sigma_vmax / H = 1000 Pa/m;
/// - each side wall: contacts at h = 0.1, 0.3, 0.5, 0.7 m, d = 0.6 / 3 =
///   0.2 m, sigma_h = P / (d t) = 10 P = 350, 200, 120, 40 Pa;
/// - height reading: sigma_v = 1000 h = 100, 300, 500, 700 Pa, K = 3.5,
///   2/3, 0.24, 2/35; mean (3.5 + 2/3 + 0.24 + 2/35) / 4, median of the
///   sorted (2/35, 0.24, 2/3, 3.5) = (0.24 + 2/3) / 2 = 34/75;
/// - depth reading: sigma_v = 1000 z = 700, 500, 300, 100 Pa, K = 0.5, 0.4,
///   0.4, 0.4; mean 0.425, median 0.4;
/// - aggregate: sum P = 71 N over sigma_vmax H t / 2 = 800 x 0.8 x 0.5 / 2
///   = 160 N: 71/160 = 0.44375;
/// - measured: the Love-Weber slices give sigma_v = (2 N - 2 k - 1) x 100 =
///   700, 500, 300, 100 Pa (the linear profile, as in the three-row case),
///   so K against it is the depth reading's K;
/// - both walls alike, so the side walls pooled have the same medians,
///   means and aggregate (two walls: 142 / (2 x 160)).
#[test]
fn both_readings_of_eq_23_medians_and_the_aggregate_by_hand() {
    let a = analyse(&packing_squeezed(&[35.0, 20.0, 12.0, 4.0]));
    assert_close!(a.fill.height_m, 0.8);
    assert_close!(a.fill.sigma_vmax_pa, 800.0);
    let k_height = [3.5, 2.0 / 3.0, 0.24, 2.0 / 35.0];
    let k_depth = [0.5, 0.4, 0.4, 0.4];
    let height_mean = k_height.iter().sum::<f64>() / 4.0;
    for wall in [1, 2] {
        let w = &a.walls[wall];
        let mut cs: Vec<_> = a.wall_contacts.iter().filter(|c| c.wall == wall).collect();
        cs.sort_by(|x, y| x.height_m.total_cmp(&y.height_m));
        assert_eq!(cs.len(), 4);
        for (k, c) in cs.iter().enumerate() {
            let h = 0.1 + 0.2 * k as f64;
            assert_close!(c.sigma_v_height_pa, 1000.0 * h);
            assert_close!(c.sigma_v_depth_pa, 1000.0 * (0.8 - h));
            assert_close!(c.k_height, k_height[k]);
            assert_close!(c.k_depth, k_depth[k]);
            assert_close!(c.k_measured, k_depth[k]);
        }
        assert_eq!(w.k_height.count, 4);
        assert_close!(w.k_height.mean, height_mean);
        assert_close!(w.k_height.median, 34.0 / 75.0);
        assert_close!(w.k_height.min, 2.0 / 35.0);
        assert_close!(w.k_height.max, 3.5);
        assert_close!(w.k_depth.mean, 0.425);
        assert_close!(w.k_depth.median, 0.4);
        assert_close!(w.k_measured.median, 0.4);
        assert_close!(w.k_aggregate, 71.0 / 160.0);
    }
    let s = a.sides.expect("two side walls");
    assert_eq!(s.walls, 2);
    assert_eq!(s.k_height.count, 8);
    assert_close!(s.k_height.mean, height_mean);
    assert_close!(s.k_height.median, 34.0 / 75.0);
    assert_close!(s.k_depth.mean, 0.425);
    assert_close!(s.k_depth.median, 0.4);
    assert_close!(s.k_measured.mean, 0.425);
    assert_close!(s.k_aggregate, 142.0 / 320.0);
}

/// The side walls pooled, when they differ: the same four-row packing
/// with the right wall's top contact taken away (eq. 23 needs only the
/// wall contacts, the floor load and H, so the broken balance of the top
/// right disc does not matter). By hand:
///
/// - right wall: contacts at h = 0.1, 0.3, 0.5 m, still d = 0.2 m, so K
///   height 3.5, 2/3, 0.24 and depth 0.5, 0.4, 0.4 as before; sum P = 67 N,
///   aggregate 67/160; height median 2/3, depth median 0.4;
/// - pooled, 7 contacts: height sorted (2/35, 0.24, 0.24, 2/3, 2/3, 3.5,
///   3.5), median the 4th, 2/3; mean (2 x 3.5 + 2 x 2/3 + 2 x 0.24 + 2/35)
///   / 7; depth (0.5, 0.5, 0.4 x 5), median 0.4, mean 3.0 / 7; aggregate
///   (71 + 67) / (2 x 160) = 138/320.
#[test]
fn the_side_walls_pooled_by_hand() {
    let mut r = packing_squeezed(&[35.0, 20.0, 12.0, 4.0]);
    // The right wall's contact of the top row: particle 7.
    r.state.wall_contacts.retain(|c| !(c.wall == 2 && c.particle == 7));
    let a = analyse(&r);
    let w = &a.walls[2];
    assert_eq!(w.k_height.count, 3);
    assert_close!(w.contact_spacing_m, 0.2);
    assert_close!(w.k_height.median, 2.0 / 3.0);
    assert_close!(w.k_depth.median, 0.4);
    assert_close!(w.k_aggregate, 67.0 / 160.0);
    let s = a.sides.unwrap();
    assert_eq!((s.walls, s.k_height.count, s.k_depth.count), (2, 7, 7));
    assert_close!(s.k_height.median, 2.0 / 3.0);
    assert_close!(
        s.k_height.mean,
        (2.0 * 3.5 + 2.0 * 2.0 / 3.0 + 2.0 * 0.24 + 2.0 / 35.0) / 7.0
    );
    assert_close!(s.k_depth.median, 0.4);
    assert_close!(s.k_depth.mean, 3.0 / 7.0);
    assert_close!(s.k_aggregate, 138.0 / 320.0);
}

#[test]
fn no_side_wall_no_pooled_k() {
    let mut r = packing();
    r.walls.truncate(1);
    r.state.wall_contacts.retain(|c| c.wall == 0);
    let a = analyse(&r);
    assert!(a.sides.is_none());
    assert!(a.walls.iter().all(|w| w.k_aggregate.is_nan()));
}

#[test]
fn the_median_of_odd_and_even_counts_leaves_out_non_finite_values() {
    let odd = Stats::of([3.0, f64::NAN, 1.0, 2.0]);
    assert_eq!((odd.count, odd.median), (3, 2.0));
    let even = Stats::of([4.0, 1.0, f64::INFINITY, 3.0, 2.0]);
    assert_eq!((even.count, even.median, even.min, even.max), (4, 2.5, 1.0, 4.0));
    assert!(Stats::of([f64::NAN]).median.is_nan());
    assert_eq!(Stats::of([7.0]).median, 7.0);
}

/// The share of an ellipse's area below `u` times its half height above
/// its centre, written out again here: `(u sqrt(1 - u^2) + asin u + pi /
/// 2) / pi`.
fn share_below(u: f64) -> f64 {
    let u = u.clamp(-1.0, 1.0);
    (u * (1.0 - u * u).sqrt() + u.asin() + std::f64::consts::FRAC_PI_2) / std::f64::consts::PI
}

/// The Love-Weber slices of upright ellipses in rows whose pitch (0.2 m)
/// exceeds the slice height (0.14 m): slices 1 and 4 hold no particle
/// centre, and a profile that gives each particle's stress to the slice of
/// its centre had zero there. By hand (`common::upright_rows`: 3 x 3
/// ellipses, vertical semi-axis a = 0.1 m, horizontal 0.05 m, tip on tip,
/// m g = 20 N, B = 0.3 m, t = 0.5 m):
///
/// - an ellipse of row k (N = 3 rows) is pushed down at its top tip (lever
///   +a) by the (N - 1 - k) m g above and up at its bottom tip (lever -a)
///   by (N - k) m g: `-sum l_y f_y = a (2 N - 2 k - 1) m g` = 10, 6, 2 N m,
///   30, 18, 6 N m per row of three;
/// - its share of area below the height `y` is `F((y - y_c) / a)`, `F(u) =
///   (u sqrt(1 - u^2) + asin u + pi/2) / pi` (an upright ellipse's chord is
///   `2 b sqrt(1 - u^2)`); slice boundaries 0.14 k m, centres y_c = 0.1,
///   0.3, 0.5 m, so F(0.4) = 0.747684212, F(-0.2) = 0.373530039,
///   F(-0.8) = 0.052044019, F(0.6) = 0.857621510;
/// - row 0 lies in slices 0 (F(0.4)) and 1 (1 - F(0.4)); row 1 in slices
///   1 (F(-0.2)) and 2 (1 - F(-0.2)); row 2 in slices 2 (F(-0.8)), 3
///   (F(0.6) - F(-0.8)) and 4 (1 - F(0.6));
/// - over B D t = 0.3 x 0.14 x 0.5 = 0.021 m^3: sigma_v = 1068.1203,
///   680.6197, 551.8440, 230.1650, 40.6796 Pa, slices 0 to 4; every slice
///   overlapped, so none is empty; the solid fractions (3 pi a b shares /
///   (B D)) 0.83890, 0.70220, 0.76129, 0.90386, 0.15975;
/// - the shares of each ellipse sum to one, so sum sigma_v B D t = 54 N m,
///   the whole `sum l_y f_y`.
///
/// The same tolerance as above (the shares are asin and sqrt of simple
/// decimals, a few operations each), and the tabulated values to their
/// printed digits.
#[test]
fn stress_slices_share_each_particle_by_its_area_in_them() {
    use common::{UPRIGHT_SLICE, upright_rows};
    let a = analyse(&upright_rows());
    assert_close!(a.fill.height_m, 0.6);
    assert_close!(a.fill.pressure_bin_m, UPRIGHT_SLICE);
    assert_eq!(a.stress.len(), 5);
    let f = share_below;
    let per_row = [30.0, 18.0, 6.0];
    let shares = [
        [f(0.4), 1.0 - f(0.4), 0.0, 0.0, 0.0],
        [0.0, f(-0.2), 1.0 - f(-0.2), 0.0, 0.0],
        [0.0, 0.0, f(-0.8), f(0.6) - f(-0.8), 1.0 - f(0.6)],
    ];
    let volume = 0.3 * 0.14 * 0.5;
    let tabulated = [1068.1203, 680.6197, 551.8440, 230.1650, 40.6796];
    let solid = [0.83890, 0.70220, 0.76129, 0.90386, 0.15975];
    let mut total = 0.0;
    for (k, s) in a.stress.iter().enumerate() {
        let expected: f64 = (0..3).map(|r| per_row[r] * shares[r][k]).sum::<f64>() / volume;
        assert_close!(s.sigma_v_pa, expected);
        assert!(
            (s.sigma_v_pa - tabulated[k]).abs() < 1e-4,
            "slice {k}: {}",
            s.sigma_v_pa
        );
        let area: f64 = (0..3)
            .map(|r| 3.0 * std::f64::consts::PI * 0.1 * 0.05 * shares[r][k])
            .sum();
        assert_close!(s.solid_fraction, area / (0.3 * 0.14));
        assert!(
            (s.solid_fraction - solid[k]).abs() < 1e-5,
            "slice {k}: {}",
            s.solid_fraction
        );
        // No sideways forces: no horizontal or shear stress.
        assert_close!(s.sigma_h_pa, 0.0);
        assert_close!(s.sigma_xy_pa, 0.0);
        total += s.sigma_v_pa * volume;
    }
    assert_close!(total, 54.0);
    // Centres only in slices 0, 2 and 3, yet slices 1 and 4 carry stress.
    let centres: Vec<usize> = a.stress.iter().map(|s| s.particles).collect();
    assert_eq!(centres, [3, 0, 3, 3, 0]);
    assert!(a.stress[1].sigma_v_pa > 600.0 && a.stress[4].sigma_v_pa > 40.0);
    // Between slice centres the measured stress is linear in height: at
    // 0.14 m, halfway between the centres of slices 0 (0.07 m) and 1 (0.21
    // m), it is their mean.
    let at = sabo_report::stress::sigma_v_at(&a.stress, 0.14);
    assert_close!(at, 0.5 * (a.stress[0].sigma_v_pa + a.stress[1].sigma_v_pa));
    assert_close!(a.fill.sigma_v_lowest_slice_pa, a.stress[0].sigma_v_pa);
}

/// A slice that no particle overlaps has no stress (NaN, an empty cell),
/// not zero, and the measured stress at a height passes over it. The
/// upright rows with their ellipses shrunk to a vertical semi-axis of
/// 0.06 m about the same centres (the contacts left as they were: only the
/// slicing is tested): rows span 0.04-0.16, 0.24-0.36, 0.44-0.56 m, H =
/// 0.56 m; slices of 0.037 m: [0, 0.037), [0.185, 0.222) and [0.37,
/// 0.407) lie in the gaps.
#[test]
fn a_slice_no_particle_overlaps_has_no_stress_and_is_passed_over() {
    let mut r = common::upright_rows();
    for p in &mut r.state.particles {
        p.a_m = 0.06;
    }
    r.facts.pressure_bin_m = Some(0.037);
    let a = analyse(&r);
    assert_close!(a.fill.height_m, 0.56);
    assert_eq!(a.stress.len(), 16);
    let empty: Vec<usize> = (0..16).filter(|&k| a.stress[k].sigma_v_pa.is_nan()).collect();
    assert_eq!(empty, [0, 5, 10]);
    for &k in &empty {
        let s = &a.stress[k];
        assert!(s.sigma_h_pa.is_nan() && s.sigma_xy_pa.is_nan() && s.k_bulk().is_nan());
        assert_eq!(s.solid_fraction, 0.0);
    }
    assert!(
        a.stress
            .iter()
            .filter(|s| s.sigma_v_pa.is_finite())
            .all(|s| s.sigma_v_pa > 0.0)
    );
    // The lowest overlapped slice is slice 1; below its centre, its value.
    assert_close!(a.fill.sigma_v_lowest_slice_pa, a.stress[1].sigma_v_pa);
    let at = |h: f64| sabo_report::stress::sigma_v_at(&a.stress, h);
    assert_close!(at(0.0), a.stress[1].sigma_v_pa);
    // At the centre of the empty slice 5, halfway between the centres of
    // slices 4 and 6.
    assert_close!(
        at(a.stress[5].centre_m()),
        0.5 * (a.stress[4].sigma_v_pa + a.stress[6].sigma_v_pa)
    );
    // The table writes the empty slices' stresses as empty cells.
    let csv = sabo_report::tables::stress_profile_csv(&a);
    let row: Vec<&str> = csv.lines().nth(6).unwrap().split(',').collect();
    assert_eq!(&row[5..], ["0", "", "", "", ""], "{row:?}");
    // No slice at all: NaN.
    assert!(sabo_report::stress::sigma_v_at(&[], 0.1).is_nan());
    assert!(sabo_report::stress::sigma_v_at(&a.stress[5..6], 0.1).is_nan());
}

/// A side wall a stage removed holds nothing: no aggregate, and the side
/// walls pooled are those in place (the four-row packing with the right
/// wall taken away: the left wall's numbers alone, 71/160).
#[test]
fn a_removed_side_wall_counts_in_no_aggregate() {
    let mut r = packing_squeezed(&[35.0, 20.0, 12.0, 4.0]);
    r.walls[2].removed = true;
    r.state.wall_contacts.retain(|c| c.wall != 2);
    let a = analyse(&r);
    assert!(a.walls[2].k_aggregate.is_nan());
    assert_eq!(a.walls[2].k_depth.count, 0);
    let s = a.sides.unwrap();
    assert_eq!((s.walls, s.k_depth.count), (1, 4));
    assert_close!(s.k_aggregate, 71.0 / 160.0);
    assert_close!(s.k_height.median, 34.0 / 75.0);
}

/// Rows of contacts of a pitch larger than the bin of one diameter (the
/// upright rows: pitch 0.2 m, `D = 2 sqrt(a b) = 0.141 m`) once filled
/// every other bin and left the next empty (contacts at 0.1, 0.3 and 0.5
/// m in bins of 0.141 m: bins 0, 2 and 3, bin 1 empty). The default bin
/// follows the contact spacing `d = 0.2 m` instead: `1.25 d = 0.25 m`, one
/// contact in each bin, none empty between two loaded ones; the bins still
/// hold the whole load.
#[test]
fn default_pressure_bins_follow_the_contact_spacing_and_leave_no_gap() {
    use common::{UPRIGHT_A, UPRIGHT_PITCH, UPRIGHT_ROWS};
    use sabo_report::record::WallContactRow;
    let mut r = common::upright_rows();
    r.facts.pressure_bin_m = None;
    let loads = [30.0, 20.0, 25.0];
    for k in 0..UPRIGHT_ROWS {
        let f = loads[k % loads.len()];
        r.state.wall_contacts.push(WallContactRow {
            wall: 1,
            particle: (common::UPRIGHT_COLUMNS * k) as u32,
            point: glam::DVec2::new(0.0, UPRIGHT_A + UPRIGHT_PITCH * k as f64),
            width_m: 0.005,
            normal: -glam::DVec2::X,
            normal_force_n: f,
            shear_force_n: 0.0,
            force_on_wall: glam::DVec2::new(-f, 0.0),
            overlap_m: 1e-5,
        });
    }
    r.state.wall_contacts.sort_by_key(|c| (c.particle, c.wall));
    let a = analyse(&r);
    let left = &a.walls[1];
    assert_eq!(left.role, WallRole::Side);
    assert_close!(left.contact_spacing_m, UPRIGHT_PITCH);
    let bin = left.profile[0].to_m - left.profile[0].from_m;
    assert_close!(bin, 1.25 * UPRIGHT_PITCH);
    let loaded: Vec<usize> = (0..left.profile.len())
        .filter(|&k| left.profile[k].contacts > 0)
        .collect();
    let (first, last) = (loaded[0], *loaded.last().unwrap());
    for b in &left.profile[first..=last] {
        assert!(b.contacts > 0, "an empty bin between loaded ones: {:?}", left.profile);
    }
    let total: f64 = left.profile.iter().map(|b| b.pressure_pa * bin * common::T).sum();
    assert_close!(total, loads.iter().take(UPRIGHT_ROWS).sum::<f64>());
    // The stress slices keep the diameter: only the wall bins follow d.
    assert_close!(a.fill.pressure_bin_m, 2.0 * (UPRIGHT_A * common::UPRIGHT_B).sqrt());
}

/// The reference theories against their closed forms: at phi = 30 deg,
/// Jaky's K0 = 1 - 1/2, Rankine's Ka = tan^2 30 = 1/3 and Kp = tan^2 60 =
/// 3 (exact values, so the 1e-12 of [`close`]); Coulomb's Ka with delta =
/// 0 is Rankine's (the formula reduces to (1 - sin phi) / (1 + sin phi)
/// exactly); and Coulomb's Ka at phi = 30, delta = 20 deg is 0.297 (Das,
/// *Principles of Geotechnical Engineering*, table of Coulomb's Ka for
/// alpha = 90, beta = 0: 0.2973, and 0.3085 at delta = 10 deg; half the
/// last of the table's four decimals, 5e-5, is the tolerance).
#[test]
fn reference_theories_match_their_closed_forms() {
    use sabo_report::reference::{coulomb_ka, jaky_k0, rankine_ka, rankine_kp};
    let phi = 30f64.to_radians();
    assert_close!(jaky_k0(phi), 0.5);
    assert_close!(rankine_ka(phi), 1.0 / 3.0);
    assert_close!(rankine_kp(phi), 3.0);
    for deg in [10.0, 20.0, 30.0, 40.0f64] {
        let p = deg.to_radians();
        assert_close!(coulomb_ka(p, 0.0), rankine_ka(p));
        assert_close!(rankine_ka(p), (1.0 - p.sin()) / (1.0 + p.sin()));
    }
    for (delta, das) in [(10.0, 0.3085), (20.0, 0.2973)] {
        let ka = coulomb_ka(phi, f64::to_radians(delta));
        assert!((ka - das).abs() <= 5e-5, "Coulomb Ka(30, {delta}) = {ka}, Das: {das}");
    }
}

/// The summary's reference block: without the scenario's angles, phi =
/// atan(mu) of the contacts (30 deg in the hand packing) and delta = atan
/// of the wall contacts' friction, each marked as the contacts'; with
/// them, the given angles, marked as the scenario's.
#[test]
fn reference_block_takes_the_scenario_angles_else_the_contacts() {
    use sabo_report::reference::{SOURCE_CONTACT, SOURCE_SCENARIO, SOURCE_WALL_CONTACT, coulomb_ka};
    let mut record = packing();
    let r = analyse(&record).reference;
    assert_close!(r.friction_angle_deg, 30.0);
    assert_close!(r.k0_jaky, 0.5);
    assert_close!(r.ka_rankine, 1.0 / 3.0);
    assert_close!(r.kp_rankine, 3.0);
    assert_close!(r.wall_friction_angle_deg, 30.0);
    assert_eq!(r.friction_angle_source, SOURCE_CONTACT);
    assert_eq!(r.wall_friction_source, SOURCE_WALL_CONTACT);
    record.facts.reference_friction_angle_rad = Some(40f64.to_radians());
    record.facts.reference_wall_friction_angle_rad = Some(20f64.to_radians());
    let r = analyse(&record).reference;
    assert_close!(r.friction_angle_deg, 40.0);
    assert_close!(r.wall_friction_angle_deg, 20.0);
    assert_close!(r.k0_jaky, 1.0 - 40f64.to_radians().sin());
    assert_close!(r.ka_coulomb, coulomb_ka(40f64.to_radians(), 20f64.to_radians()));
    assert_eq!(r.friction_angle_source, SOURCE_SCENARIO);
    assert_eq!(r.wall_friction_source, SOURCE_SCENARIO);
}

/// Solid fraction and grading of the hand packing: six discs of r = 0.1 m
/// fill B H = 0.4 x 0.6 m, so the whole fill's solid fraction is 6 pi r^2
/// / 0.24 = pi / 4; the packing is two diameters wide, narrower than the
/// window's margins of two diameters each side, so no window; every
/// diameter is 0.2 m (d10 = d90 = 0.2, Cu = 1) and every aspect ratio 1.
/// The upright ellipses (a = 0.1, b = 0.05): 9 of area pi a b in B = 0.3
/// (three columns of width 2 b) by H = 3 rows of pitch 0.2, all of aspect
/// ratio 2 and diameter 2 sqrt(a b).
#[test]
fn solid_fraction_and_grading_of_the_hand_packings() {
    let a = analyse(&packing());
    let s = a.solid_fraction;
    assert_close!(s.whole_fill, std::f64::consts::FRAC_PI_4);
    assert_close!(s.porosity_whole_fill, 1.0 - std::f64::consts::FRAC_PI_4);
    assert!(s.window.is_nan() && s.window_particles == 0, "{s:?}");
    let g = &a.grading;
    for d in [g.d10_m, g.d50_m, g.d60_m, g.d90_m] {
        assert_close!(d, 0.2);
    }
    assert_close!(g.uniformity_coefficient, 1.0);
    assert_close!(g.aspect_ratio_mean, 1.0);
    assert_eq!(g.aspect_ratio_counts.len(), 1);
    assert_eq!(g.aspect_ratio_counts[0].count, 2 * ROWS);

    let a = analyse(&common::upright_rows());
    let (ca, cb) = (common::UPRIGHT_A, common::UPRIGHT_B);
    let width = 2.0 * cb * common::UPRIGHT_COLUMNS as f64;
    let height = a.fill.height_m;
    let n = (common::UPRIGHT_COLUMNS * common::UPRIGHT_ROWS) as f64;
    assert_close!(
        a.solid_fraction.whole_fill,
        n * std::f64::consts::PI * ca * cb / (width * height)
    );
    assert_close!(a.grading.d50_m, 2.0 * (ca * cb).sqrt());
    assert_close!(a.grading.aspect_ratio_min, 2.0);
    assert_close!(a.grading.aspect_ratio_max, 2.0);
}

/// The design quantities by hand (the packing above, walls bottom, left,
/// right; t = 0.5 m). Side walls, foot at y = 0: thrust P = 30 + 20 + 25 =
/// 75 N (150 N/m), moment about the foot M = 30 x 0.1 + 20 x 0.3 + 25 x
/// 0.5 = 21.5 N m (43 N m/m), height of application M / P = 21.5 / 75 m;
/// no friction, no shear. The floor, foot its left end (0, 0): P = 120 N
/// (the weight), at 0.2 m (60 N at x = 0.1 and at 0.3), M = 24 N m.
#[test]
fn thrust_height_and_moment_of_the_hand_packing() {
    let a = analyse(&packing());
    for k in [1, 2] {
        let d = a.design[k];
        // Left wall x = 0, right wall x = 4 r = 0.4 m; both from y = 0.
        assert_eq!(d.foot_m, [if k == 1 { 0.0 } else { 0.4 }, 0.0]);
        assert_close!(d.thrust_n, 75.0);
        assert_close!(d.thrust_n_per_m, 150.0);
        assert_close!(d.moment_about_foot_n_m, 21.5);
        assert_close!(d.moment_about_foot_n_m_per_m, 43.0);
        assert_close!(d.height_of_application_m, 21.5 / 75.0);
        assert_close!(d.position_m, 21.5 / 75.0);
        assert_close!(d.shear_n, 0.0);
    }
    let floor = a.design[0];
    assert_eq!(floor.foot_m, [0.0, 0.0]);
    assert_close!(floor.thrust_n, 120.0);
    assert_close!(floor.position_m, 0.2);
    assert_close!(floor.moment_about_foot_n_m, 24.0);
    assert!(
        floor.height_of_application_m.is_nan(),
        "a floor has no height of application"
    );
    // The CSV carries the same numbers, one row per wall.
    let csv = sabo_report::design::wall_design_csv(&a);
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows.len(), 4, "{csv}");
    assert!(rows[2].starts_with("left,side,in_place,3,0,0,75,150,"), "{}", rows[2]);
}

/// A pressure linear in depth (hydrostatic-like, zero at the top): its
/// resultant acts at H / 3. The packing samples it at the row centres
/// `h_k = (2k + 1) r` with `P_k` proportional to `z_k = H - h_k`, which is
/// the midpoint rule of the integrals `int z dh = H^2 / 2` (exact for a
/// linear integrand) and `int h z dh = H^3 / 6` (a quadratic: the midpoint
/// rule's error is `-H D^2 f'' / 24 = + H D^2 / 12`, D = 2 r): so by hand
/// `h_P = H / 3 + D^2 / (6 H)`, and the resultant tends to H / 3 as the
/// rows get finer.
#[test]
fn a_linear_profile_acts_at_a_third_of_the_height() {
    for rows in [3usize, 10, 40] {
        let h = 2.0 * common::R * rows as f64;
        let squeeze: Vec<f64> = (0..rows).map(|k| 7.0 * (h - (2 * k + 1) as f64 * common::R)).collect();
        let a = analyse(&packing_squeezed(&squeeze));
        assert_close!(a.fill.height_m, h);
        let dd = 2.0 * common::R;
        let d = a.design[1];
        assert_close!(d.height_of_application_m, h / 3.0 + dd * dd / (6.0 * h));
        assert_close!(d.thrust_n, 7.0 * h * h / 2.0 / dd);
        assert_close!(d.moment_about_foot_n_m, d.thrust_n * d.height_of_application_m);
    }
}

/// Wall friction: a down-drag of 5 N at each left-wall contact and 2 N at
/// each right-wall contact reads as a shear towards the foot of 15 N and
/// 6 N (the walls run opposite ways: the sign follows the foot, not the
/// wall's start), and leaves thrust and moment as they were.
#[test]
fn the_shear_resultant_points_to_the_foot() {
    let mut r = packing();
    for c in &mut r.state.wall_contacts {
        match c.wall {
            1 => c.force_on_wall.y = -5.0,
            2 => c.force_on_wall.y = -2.0,
            _ => {}
        }
    }
    let a = analyse(&r);
    assert_close!(a.design[1].shear_n, 15.0);
    assert_close!(a.design[2].shear_n, 6.0);
    assert_close!(a.design[2].shear_n_per_m, 12.0);
    assert_close!(a.design[1].thrust_n, 75.0);
    assert_close!(a.design[1].moment_about_foot_n_m, 21.5);
}

/// A surcharge on the fill top: 40 N down over B t = 0.2 m^2, q = 200 Pa.
/// The depth reading's vertical stress runs from q at the top to the
/// measured sigma_vmax = 600 Pa at the bottom: at z = 0.5 m, 200 + 400 x
/// 0.5 / 0.6 = 1600/3 Pa, so K = 300 / (1600/3) = 0.5625; the aggregate's
/// reference resultant (q + sigma_vmax) H t / 2 = 120 N, K = 75 / 120 =
/// 0.625; the geostatic line K0 (q + gamma z) at the lowest bin's centre
/// (bins of 1.25 d = 0.25 m, d = 0.2 m the contact spacing: centre 0.125
/// m, z = 0.475 m, gamma = 1000 N/m^3) 0.5 x 675 = 337.5 Pa. Without a
/// surcharge the loaded analysis is the plain one, bit for bit.
#[test]
fn a_surcharge_enters_the_depth_reading_and_the_aggregate() {
    let r = packing();
    let a = sabo_report::analysis::analyse_loaded(&r, 40.0);
    assert_close!(a.fill.surcharge_pa, 200.0);
    let first = a
        .wall_contacts
        .iter()
        .find(|c| c.wall == 1 && c.height_m < 0.2)
        .unwrap();
    assert_close!(first.sigma_v_depth_pa, 1600.0 / 3.0);
    assert_close!(first.k_depth, 0.5625);
    assert_close!(a.walls[1].k_aggregate, 0.625);
    assert_close!(a.walls[1].profile[0].geostatic_pa, 337.5);
    let plain = format!("{:?}", analyse(&r));
    assert_eq!(format!("{:?}", sabo_report::analysis::analyse_loaded(&r, 0.0)), plain);
}

/// The analysis's warnings: the packing's side walls have three contacts
/// each (fewer than five: K from too few points), and a stage that ended
/// on its time limit before the next began never settled; the last
/// stage's time limit is the run's own warning, not repeated here.
#[test]
fn too_few_contacts_and_an_unsettled_stage_are_warned() {
    use sabo_report::summary::{EndReason, StageSummary};
    let a = analyse(&packing());
    let stage = |name: &str, end_reason| StageSummary {
        name: name.into(),
        folder: format!("stage-{name}"),
        start_time_s: 0.0,
        end_time_s: 1.0,
        end_reason,
        steps: 10,
    };
    let w = sabo_report::design::warnings(
        &a,
        &[stage("fill", EndReason::TimeLimit), stage("push", EndReason::TimeLimit)],
    );
    assert_eq!(w.len(), 3, "{w:?}");
    assert!(w[0].contains("`left`") && w[0].contains("3 contact"), "{w:?}");
    assert!(w[1].contains("`right`"), "{w:?}");
    assert!(
        w[2].contains("stage 1 `fill`") && w[2].contains("never settled"),
        "{w:?}"
    );
    let settled = sabo_report::design::warnings(&a, &[stage("fill", EndReason::Rest), stage("push", EndReason::Rest)]);
    assert_eq!(settled.len(), 2, "{settled:?}");
    // A side wall without a contact has no K at all, and says so.
    let mut r = packing();
    r.state.wall_contacts.retain(|c| c.wall != 2);
    let w = sabo_report::design::warnings(&analyse(&r), &[]);
    assert!(w[1].contains("`right`: no contact, no K"), "{w:?}");
}
