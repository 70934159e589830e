//! What each required field expects, in a line, for "missing field"
//! messages (the full reference is docs/scenario.md).

/// A one-line description of what the field named `name` expects.
pub fn field_help(name: &str) -> Option<&'static str> {
    Some(match name {
        "name" => "a name of letters, digits, `-`, `_`, `.`, e.g. `name: \"my-frame\"`",
        "material" => {
            "the particle material, `material: (density: .., youngs_modulus: .., poisson_ratio: .., shear_ratio: .., friction: ..)`"
        }
        "frame" => "the walls, e.g. `frame: (rectangle: (width: \"2 m\", height: \"4 m\"))`",
        "fill" => {
            "a list of packings, e.g. `fill: [Lattice(grain: Circle(radius: \"7 cm\"), spacing: Gap(x: \"1 cm\", y: \"1 cm\"), count: 100)]`"
        }
        "density" => "a density with its unit, > 0, e.g. \"2.69 gf/cm^3\" or \"2690 kg/m^3\"",
        "youngs_modulus" => "Young's modulus with its unit, > 0, e.g. \"750 kgf/cm^2\" or \"73.5 MPa\"",
        "poisson_ratio" => "Poisson's ratio, a number in [0, 0.5), e.g. 0.3",
        "shear_ratio" => "s = k_s / k_n, a number in (0, 1], e.g. 0.25",
        "friction" => "the coefficient of friction, a number >= 0, e.g. 0.577",
        "width" => "a length with its unit, > 0, e.g. \"2 m\"",
        "height" => {
            "a length with its unit, > 0, e.g. \"4 m\" (a BackPressure's: the storage sand's height above its \
             bottom, default the fill's height when it switches on)"
        }
        "start" | "end" => "a point of two lengths, e.g. (\"0 m\", \"1.5 m\")",
        "position" => "a point of two lengths, e.g. (\"0.5 m\", \"0.2 m\")",
        "x_min" | "x_max" | "y_min" | "y_max" | "left" => "a coordinate with its unit, e.g. \"0 m\"",
        "grain" => {
            "a shape: Circle(radius: ..), Ellipse(a: .., b: ..), EqualArea(radius: .., aspect_ratio: ..) or Distribution(radius: .., aspect_ratio: ..)"
        }
        "radius" => "a length with its unit, > 0, e.g. \"7 cm\"",
        "a" => "the semi-major axis, a length >= b, e.g. \"10 cm\"",
        "b" => "the semi-minor axis, a length > 0, e.g. \"5 cm\"",
        "aspect_ratio" => "a / b, a number in [1, 10], e.g. 2.0",
        "spacing" => "Gap(x: .., y: ..) (clearance between bounding boxes) or Pitch(x: .., y: ..) (centre distances)",
        "x" | "y" => "a length with its unit, e.g. \"1 cm\"",
        "count" => "a whole number of particles >= 1, e.g. 179",
        "particles" => "a list of particles, e.g. [(position: (\"0.5 m\", \"0.2 m\"), a: \"7 cm\", b: \"7 cm\")]",
        "min" | "max" | "mean" | "std_dev" => "a value of the distributed quantity (with its unit where it has one)",
        "normal" => "a stiffness with its unit, > 0, e.g. \"1e7 N/m\"",
        "side" => "the open side loaded, `Left` or `Right`",
        "pressure" => "a pressure with its unit, >= 0, e.g. \"10 kPa\"",
        "band_height" | "band_width" => "a length with its unit, > 0, e.g. \"2 cm\" (about a quarter of a particle)",
        "wall" => "the name of a wall, e.g. \"right\"",
        "max_speed" => "a speed with its unit, > 0, e.g. \"2 mm/s\"",
        "time" => "a duration with its unit, >= 0, e.g. \"1 s\"",
        "ensemble" => "an ensemble over seeds, e.g. `ensemble: (seeds: 5)`",
        "seeds" => "a whole number of seeds from 1 to 10000, e.g. 5",
        "coefficient" => "the coefficient of rolling resistance mu_r, a number in (0, 1], e.g. 0.1",
        _ => return None,
    })
}
