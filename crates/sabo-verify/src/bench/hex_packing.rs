//! A static hexagonal packing of equal discs whose contact forces are
//! known exactly: the packing one cell wide, a column of frictionless discs
//! of radius `r` in a box `3 r` wide, each disc touching the one below at
//! 60 degrees and one side wall, alternately left and right. It is
//! statically determinate: with the discs numbered from the bottom (`k =
//! 0..N`) and `w` the weight of one, the contact between discs `k - 1` and
//! `k` carries `F_k = (N - k) w / sin 60`, the side wall touching disc `k`
//! carries `(F_k + F_{k+1}) cos 60` (`F_N = 0`; the bottom disc: `F_1 cos
//! 60`), and the floor carries `N w`.

use std::f64::consts::FRAC_PI_3;

use sabo_core::{
    ContactLaw, DVec2, Integrator, MaterialId, ParticleSpec, Shape, Simulation, Stiffness, WallSpec, units,
};

use crate::case::{Case, Claim, Section, Table, num};
use crate::physics::{config, mass, material};

/// Disc radius (m).
pub(crate) const RADIUS: f64 = 0.05;
/// Discs in the column.
pub(crate) const DISCS: usize = 10;
/// Contact stiffness (N/m): the largest overlap `N w / (k sin 60)` is then
/// 2.4e-6 m, 5e-5 of the radius, so the contact angles stay at 60 degrees
/// to that order.
pub(crate) const STIFFNESS: f64 = 1e9;
/// Step (s): 0.035 of the critical step `2 sqrt(m / k)`.
pub const DT: f64 = 1e-5;
/// Settling time (s): the paper's damping (critical at a wall, over-critical
/// between discs) brings the column to rest within a few tens of the
/// contact periods (1 ms).
pub(crate) const SETTLE_S: f64 = 0.2;
/// Relative tolerance on each force: the contact angles differ from 60
/// degrees by `O(overlap / r) = 5e-5`, and the residual motion after 200
/// contact periods of critical damping is far below that; 1e-3 leaves a
/// margin while a wrong lever, normal or force sum misses by far more.
pub(crate) const TOLERANCE: f64 = 1e-3;

/// The column of `n` discs touching (no overlap), at rest, in its box.
pub fn column(n: usize) -> Simulation {
    let law = ContactLaw {
        stiffness: Stiffness::Constant { normal: STIFFNESS },
        ..ContactLaw::default()
    };
    let cfg = config(
        DT,
        DVec2::new(0.0, -units::STANDARD_GRAVITY),
        law,
        Integrator::SymplecticEuler,
    );
    let mut sim = Simulation::new(cfg, vec![material(0.0)]);
    let (w, h) = (3.0 * RADIUS, 2.0 * RADIUS * n as f64 + 1.0);
    for (start, end) in [
        (DVec2::new(0.0, 0.0), DVec2::new(w, 0.0)),
        (DVec2::new(0.0, h), DVec2::new(0.0, 0.0)),
        (DVec2::new(w, 0.0), DVec2::new(w, h)),
    ] {
        sim.add_wall(WallSpec::fixed(start, end, MaterialId(0))).unwrap();
    }
    let pitch = 2.0 * RADIUS * FRAC_PI_3.sin();
    for k in 0..n {
        let x = RADIUS * (1.0 + (k % 2) as f64);
        let spec = ParticleSpec::new(
            Shape::circle(RADIUS),
            DVec2::new(x, RADIUS + k as f64 * pitch),
            0.0,
            MaterialId(0),
        );
        sim.add_particle(spec).unwrap();
    }
    sim
}

/// Normal forces of every contact: `(owner, partner, is_wall, f_n)`.
fn normal_forces(sim: &mut Simulation) -> Vec<(u32, u32, bool, f64)> {
    let mut out: Vec<_> = sim
        .pair_contacts()
        .iter()
        .map(|c| (c.i, c.j, false, c.detail.normal_force))
        .collect();
    out.extend(
        sim.wall_contacts()
            .iter()
            .map(|(i, c, d)| (*i, c.partner, true, d.normal_force)),
    );
    out.sort_by(|a, b| a.partial_cmp(b).unwrap_or(std::cmp::Ordering::Equal));
    out
}

/// The section.
pub fn run() -> Section {
    let mut sec = Section::new(
        "Static hexagonal packing: exact contact forces",
        "Ten frictionless discs (r = 5 cm, 2690 kg/m^3) in a box 3 r wide: the hexagonal packing one cell wide, \
         each disc on the one below at 60 degrees and against a side wall, alternately left and right, placed \
         touching and at rest, constant k_n = 1e9 N/m with the paper's damping, dt = 1e-5 s, settled for 0.2 s. \
         Statically determinate: disc-disc forces F_k = (N - k) w / sin 60, side-wall forces (F_k + F_k+1) cos 60, \
         floor N w (w the weight of one disc, discs numbered k = 0..N from the bottom).",
    );
    let n = DISCS;
    let mut sim = column(n);
    for _ in 0..(SETTLE_S / DT).round() as usize {
        sim.step();
    }
    let w = mass(RADIUS, RADIUS) * units::STANDARD_GRAVITY;
    let (s60, c60) = FRAC_PI_3.sin_cos();
    let f = |k: usize| if k >= 1 && k < n { (n - k) as f64 * w / s60 } else { 0.0 };
    let forces = normal_forces(&mut sim);
    let mut table = Table {
        caption: "Contact forces (N)".into(),
        header: ["contact", "exact", "sabo"].map(String::from).to_vec(),
        rows: vec![],
    };
    let mut worst = 0.0f64;
    let mut count = 0;
    let mut check = |label: String, expected: f64, got: Option<f64>| {
        let got = got.unwrap_or(f64::NAN);
        let err = ((got - expected) / expected).abs();
        worst = if err.is_nan() { f64::NAN } else { worst.max(err) };
        count += 1;
        table.rows.push(vec![label, num(expected), num(got)]);
    };
    for k in 1..n {
        let got = forces
            .iter()
            .find(|c| !c.2 && c.0 == (k - 1) as u32 && c.1 == k as u32)
            .map(|c| c.3);
        check(format!("disc {} - disc {k}", k - 1), f(k), got);
    }
    for k in 0..n {
        // Walls: 0 floor, 1 left, 2 right; even discs touch the left.
        let side = if k % 2 == 0 { 1 } else { 2 };
        let got = forces
            .iter()
            .find(|c| c.2 && c.0 == k as u32 && c.1 == side)
            .map(|c| c.3);
        let expected = if k == 0 { f(1) * c60 } else { (f(k) + f(k + 1)) * c60 };
        check(
            format!("disc {k} - {} wall", if side == 1 { "left" } else { "right" }),
            expected,
            got,
        );
    }
    let floor = forces.iter().find(|c| c.2 && c.0 == 0 && c.1 == 0).map(|c| c.3);
    check("disc 0 - floor".into(), n as f64 * w, floor);
    let contacts = forces.len();
    sec.tables.push(table);
    sec.cases.push(Case::within(
        Claim {
            name: &format!("all {count} contact forces"),
            checked: "largest relative error of a contact force",
            source: "statics of the determinate column",
            why: "contact angles off 60 degrees by O(overlap / r) = 5e-5; margin for the residual motion",
        },
        0.0,
        TOLERANCE,
        worst,
    ));
    sec.cases.push(Case::holds(
        Claim {
            name: "no other contacts",
            checked: "number of contacts",
            source: "the packing's geometry",
            why: "-",
        },
        format!("{}", 2 * n),
        format!("{contacts}"),
        contacts == 2 * n,
    ));
    sec
}
