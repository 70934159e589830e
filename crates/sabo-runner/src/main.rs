//! The headless `sabo` binary.
//!
//! Until the simulation core and the scenario loader exist, running it with
//! no arguments prints a demonstration of the contact kernel: the contact of
//! two equal 2:1 ellipses in the paper's lattice placements.

use sabo_geom::{ContactMethod, DVec2, Ellipse, ellipse_ellipse};

fn main() {
    println!("sabo {}: contact kernel demonstration", env!("CARGO_PKG_VERSION"));
    println!(
        "{:<28} {:>10} {:>10} {:>10} {:>12}",
        "placement", "omega/deg", "B/mm", "overlap/um", "point"
    );
    let i = Ellipse::new(DVec2::ZERO, 0.14, 0.07, 0.0);
    let cases = [
        (
            "side by side (tip to tip)",
            Ellipse::new(DVec2::new(0.2799, 0.0), 0.14, 0.07, 0.0),
        ),
        ("stacked", Ellipse::new(DVec2::new(0.0, 0.1399), 0.14, 0.07, 0.0)),
        ("staggered", Ellipse::new(DVec2::new(0.14, 0.12), 0.14, 0.07, 0.0)),
        (
            "T-shaped",
            Ellipse::new(DVec2::new(0.0, 0.2099), 0.14, 0.07, std::f64::consts::FRAC_PI_2),
        ),
    ];
    for (name, j) in cases {
        match ellipse_ellipse(&i, &j, ContactMethod::Implicit, None) {
            Some(c) => println!(
                "{name:<28} {:>10.3} {:>10.4} {:>10.3} ({:.4}, {:.4})",
                c.omega().to_degrees(),
                c.width * 1e3,
                c.overlap * 1e6,
                c.point.x,
                c.point.y
            ),
            None => println!("{name:<28} no contact"),
        }
    }
}
