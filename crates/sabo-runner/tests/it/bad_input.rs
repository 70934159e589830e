//! Bad input: malformed scenarios, each rejected with a message that names
//! the file, the line and column, the field and what is allowed; `sabo
//! check` exits with code 2 on each. Every case is a small edit of one good
//! scenario, so the line an error must point at is the edited one.

use std::path::PathBuf;
use std::process::Command;

use sabo_scenario::{ErrorKind, load_str};

/// A small valid scenario; every case edits it once.
const BASE: &str = r#"// A valid scenario for the bad-input tests.
(
    name: "bad-input-base",
    material: (
        density: "2.69 gf/cm^3",
        youngs_modulus: "750 kgf/cm^2",
        poisson_ratio: 0.3,
        shear_ratio: 0.25,
        friction: 0.577,
    ),
    wall_materials: {
        "board": (youngs_modulus: "100 MPa", poisson_ratio: 0.3, friction: 0.4),
    },
    frame: (
        rectangle: (width: "1 m", height: "1 m", material: "board"),
    ),
    fill: [
        Lattice(
            grain: Ellipse(a: "6 cm", b: "3 cm"),
            angle: Fixed("0 deg"),
            arrangement: Square,
            spacing: Gap(x: "1 cm", y: "1 cm"),
            count: 12,
        ),
        Explicit(particles: [
            (position: ("0.5 m", "0.8 m"), a: "5 cm", b: "5 cm"),
        ]),
    ],
    time: (dt: "1e-4 s"),
    end: (time_limit: "1 s"),
)
"#;

/// Which line the error must point at.
#[derive(Clone, Copy, Debug)]
enum Line {
    /// The line where the replacement text starts.
    Edited,
    /// The line of the first occurrence of this text in the edited file.
    Of(&'static str),
}

struct Case {
    /// What is wrong.
    name: &'static str,
    /// The text replaced (its first occurrence)...
    from: &'static str,
    /// ... by this.
    to: &'static str,
    /// The field the message must name.
    path: &'static str,
    /// A phrase the message must contain (what is wrong or allowed).
    says: &'static str,
    line: Line,
}

const CASES: &[Case] = &[
    Case {
        name: "bare number for a density",
        from: r#""2.69 gf/cm^3""#,
        to: "2.69",
        path: "material.density",
        says: "has no unit",
        line: Line::Edited,
    },
    Case {
        name: "unit of the wrong dimension",
        from: r#""2.69 gf/cm^3""#,
        to: r#""2.69 cm""#,
        path: "material.density",
        says: "unit of length, not of density",
        line: Line::Edited,
    },
    Case {
        name: "unknown unit",
        from: "kgf/cm^2",
        to: "kgf/cn^2",
        path: "material.youngs_modulus",
        says: "not a known unit",
        line: Line::Edited,
    },
    Case {
        name: "unknown field",
        from: "friction: 0.577,",
        to: "friction: 0.577,\n        colour: \"red\",",
        path: "material.colour",
        says: "unknown field `colour`",
        line: Line::Of("colour"),
    },
    Case {
        name: "misspelt field",
        from: "poisson_ratio: 0.3,\n        shear",
        to: "poisson_rato: 0.3,\n        shear",
        path: "material.poisson_rato",
        says: "did you mean `poisson_ratio`",
        line: Line::Edited,
    },
    Case {
        name: "missing material field",
        from: "shear_ratio: 0.25,\n",
        to: "",
        path: "material.shear_ratio",
        says: "missing",
        line: Line::Of("material: ("),
    },
    Case {
        name: "missing scenario name",
        from: "name: \"bad-input-base\",\n",
        to: "",
        path: "name",
        says: "missing",
        line: Line::Of(")\n"),
    },
    Case {
        name: "given twice",
        from: "friction: 0.577,",
        to: "friction: 0.577,\n        friction: 0.5,",
        path: "material.friction",
        says: "given twice",
        line: Line::Of("friction: 0.5,"),
    },
    Case {
        name: "negative friction",
        from: "friction: 0.577",
        to: "friction: -0.577",
        path: "material.friction",
        says: ">= 0",
        line: Line::Edited,
    },
    Case {
        name: "Poisson's ratio 0.5",
        from: "poisson_ratio: 0.3,\n        shear",
        to: "poisson_ratio: 0.5,\n        shear",
        path: "material.poisson_ratio",
        says: "[0, 0.5)",
        line: Line::Edited,
    },
    Case {
        name: "zero shear ratio",
        from: "shear_ratio: 0.25",
        to: "shear_ratio: 0",
        path: "material.shear_ratio",
        says: "(0, 1]",
        line: Line::Edited,
    },
    Case {
        name: "negative density",
        from: r#""2.69 gf/cm^3""#,
        to: r#""-2.69 gf/cm^3""#,
        path: "material.density",
        says: "not positive",
        line: Line::Edited,
    },
    Case {
        name: "a smaller than b",
        from: r#"Ellipse(a: "6 cm", b: "3 cm")"#,
        to: r#"Ellipse(a: "3 cm", b: "6 cm")"#,
        path: "fill[0].grain.a",
        says: "a >= b",
        line: Line::Edited,
    },
    Case {
        name: "aspect ratio above 10",
        from: r#"Ellipse(a: "6 cm", b: "3 cm")"#,
        to: r#"Ellipse(a: "6 cm", b: "3 mm")"#,
        path: "fill[0].grain.a",
        says: "[1, 10]",
        line: Line::Edited,
    },
    Case {
        name: "negative size",
        from: r#"b: "3 cm""#,
        to: r#"b: "-3 cm""#,
        path: "fill[0].grain.b",
        says: "not positive",
        line: Line::Edited,
    },
    Case {
        name: "unknown arrangement",
        from: "Square",
        to: "Squared",
        path: "fill[0].arrangement",
        says: "did you mean `Square`",
        line: Line::Edited,
    },
    Case {
        name: "unknown packing",
        from: "Lattice(",
        to: "Latice(",
        path: "fill[0]",
        says: "unknown variant `Latice`",
        line: Line::Edited,
    },
    Case {
        name: "more particles than fit",
        from: "count: 12",
        to: "count: 5000",
        path: "fill[0].count",
        says: "fit in the region",
        line: Line::Edited,
    },
    Case {
        name: "neither count nor height",
        from: "count: 12,\n",
        to: "",
        path: "fill[0]",
        says: "neither `count` nor `height`",
        line: Line::Of("Lattice("),
    },
    Case {
        name: "negative gap",
        from: r#"Gap(x: "1 cm""#,
        to: r#"Gap(x: "-1 cm""#,
        path: "fill[0].spacing.x",
        says: "negative",
        line: Line::Edited,
    },
    Case {
        name: "count of the wrong type",
        from: "count: 12",
        to: "count: \"12\"",
        path: "fill[0].count",
        says: "allowed",
        line: Line::Edited,
    },
    Case {
        name: "dt above the critical step",
        from: r#""1e-4 s""#,
        to: r#""1e-2 s""#,
        path: "time.dt",
        says: "force_time_step",
        line: Line::Edited,
    },
    Case {
        name: "zero time limit",
        from: r#"time_limit: "1 s""#,
        to: r#"time_limit: "0 s""#,
        path: "end.time_limit",
        says: "not positive",
        line: Line::Edited,
    },
    Case {
        name: "particles overlapping",
        from: r#"("0.5 m", "0.8 m")"#,
        to: r#"("0.5 m", "0.11 m")"#,
        path: "fill[1].particles[0]",
        says: "overlaps",
        line: Line::Edited,
    },
    Case {
        name: "particle outside the frame",
        from: r#"("0.5 m", "0.8 m")"#,
        to: r#"("1.5 m", "0.8 m")"#,
        path: "fill[1].particles[0]",
        says: "outside the frame",
        line: Line::Edited,
    },
    Case {
        name: "particle through a wall",
        from: r#"("0.5 m", "0.8 m")"#,
        to: r#"("0.97 m", "0.8 m")"#,
        path: "fill[1].particles[0]",
        says: "wall `right`",
        line: Line::Edited,
    },
    Case {
        name: "undefined wall material",
        from: r#"material: "board""#,
        to: r#"material: "steel""#,
        path: "frame.rectangle.material",
        says: "`steel` is not defined",
        line: Line::Edited,
    },
    Case {
        name: "a load of the user's own that this program does not have",
        from: "    time:",
        to: "    loads: [Custom(name: \"hydrostatic\")],\n    time:",
        path: "loads[0].name",
        says: "no load `hydrostatic` is registered",
        line: Line::Of("loads:"),
    },
    Case {
        name: "a stage removes a wall that does not exist",
        from: "    time:",
        to: "    stages: [(name: \"one\", remove_walls: [\"back\"])],\n    time:",
        path: "stages[0].remove_walls[0]",
        says: "wall `back` does not exist; allowed: bottom, left, right",
        line: Line::Of("stages:"),
    },
    Case {
        name: "two stages of one name",
        from: "    time:",
        to: "    stages: [(name: \"one\"), (name: \"one\")],\n    time:",
        path: "stages[1].name",
        says: "already used",
        line: Line::Of("stages:"),
    },
    Case {
        name: "a servo on a wall removed earlier",
        from: "    time:",
        to: "    stages: [(name: \"a\", remove_walls: [\"right\"]), (name: \"b\", loads: [ServoWall(wall: \"right\", \
             pressure: \"1 kPa\", max_speed: \"1 mm/s\")])],\n    time:",
        path: "stages[1].loads[0].wall",
        says: "is not in place (removed",
        line: Line::Of("stages:"),
    },
    Case {
        name: "a servo on a wall a later stage adds",
        from: "    time:",
        to: "    stages: [(name: \"a\", loads: [ServoWall(wall: \"right\", pressure: \"1 kPa\", max_speed: \"1 \
             mm/s\")]), (name: \"b\", add_walls: [\"right\"])],\n    time:",
        path: "stages[0].loads[0].wall",
        says: "or added by a later one",
        line: Line::Of("stages:"),
    },
    Case {
        name: "a stage adds a wall that does not exist",
        from: "    time:",
        to: "    stages: [(name: \"one\", add_walls: [\"lid\"])],\n    time:",
        path: "stages[0].add_walls[0]",
        says: "wall `lid` does not exist; allowed: bottom, left, right",
        line: Line::Of("stages:"),
    },
    Case {
        name: "a wall added twice",
        from: "    time:",
        to: "    stages: [(name: \"a\", add_walls: [\"right\"]), (name: \"b\", add_walls: [\"right\"])],\n    time:",
        path: "stages[1].add_walls[0]",
        says: "is added twice",
        line: Line::Of("stages:"),
    },
    Case {
        name: "a stage removes a wall before it is added",
        from: "    time:",
        to: "    stages: [(name: \"a\", remove_walls: [\"right\"]), (name: \"b\", add_walls: [\"right\"])],\n    time:",
        path: "stages[0].remove_walls[0]",
        says: "not in place yet",
        line: Line::Of("stages:"),
    },
    Case {
        name: "a back pressure of no height",
        from: "    time:",
        to: "    loads: [BackPressure(side: Left, pressure: \"1 kPa\", band_height: \"1 cm\", height: \"0 m\")],\n    time:",
        path: "loads[0].height",
        says: "not positive",
        line: Line::Of("loads:"),
    },
    Case {
        name: "a back pressure with no bands",
        from: "    time:",
        to: "    loads: [BackPressure(side: Left, pressure: \"1 kPa\", band_height: \"0 m\")],\n    time:",
        path: "loads[0].band_height",
        says: "not positive",
        line: Line::Of("loads:"),
    },
    Case {
        name: "a surcharge with no columns",
        from: "    time:",
        to: "    loads: [Surcharge(pressure: \"1 kPa\", band_width: \"-1 cm\")],\n    time:",
        path: "loads[0].band_width",
        says: "not positive",
        line: Line::Of("loads:"),
    },
    Case {
        name: "a surcharge of negative pressure",
        from: "    time:",
        to: "    loads: [Surcharge(pressure: \"-1 kPa\", band_width: \"1 cm\")],\n    time:",
        path: "loads[0].pressure",
        says: "negative",
        line: Line::Of("loads:"),
    },
    Case {
        name: "name unfit for a folder",
        from: "\"bad-input-base\"",
        to: "\"bad/input\"",
        path: "name",
        says: "results folder",
        line: Line::Edited,
    },
    Case {
        name: "syntax: missing comma",
        from: "arrangement: Square,",
        to: "arrangement: Square",
        path: "fill[0]",
        says: "comma",
        line: Line::Of("spacing:"),
    },
];

fn edited(c: &Case) -> (String, usize) {
    let at = BASE
        .find(c.from)
        .unwrap_or_else(|| panic!("{}: `{}` not in the base", c.name, c.from));
    let src = format!("{}{}{}", &BASE[..at], c.to, &BASE[at + c.from.len()..]);
    let offset = match c.line {
        Line::Edited => at,
        Line::Of(text) => src
            .find(text)
            .unwrap_or_else(|| panic!("{}: `{text}` not in the edited file", c.name)),
    };
    let line = 1 + src[..offset].matches('\n').count();
    (src, line)
}

#[test]
fn the_base_scenario_is_valid() {
    load_str(BASE, "base.ron").unwrap_or_else(|e| panic!("{e}"));
}

#[test]
fn each_bad_scenario_is_rejected_with_field_location_and_what_is_allowed() {
    assert!(CASES.len() >= 20);
    let mut names = std::collections::BTreeSet::new();
    for c in CASES {
        assert!(names.insert(c.name), "duplicate case {}", c.name);
        let (src, line) = edited(c);
        let e = match load_str(&src, "bad.ron") {
            Ok(_) => panic!("{}: accepted", c.name),
            Err(e) => e,
        };
        assert_eq!(e.kind, ErrorKind::Invalid, "{}", c.name);
        let text = e.to_string();
        let d = e
            .diagnostics
            .iter()
            .find(|d| d.path == c.path && d.message.contains(c.says))
            .unwrap_or_else(|| {
                panic!(
                    "{}: no diagnostic for `{}` saying `{}` in\n{text}",
                    c.name, c.path, c.says
                )
            });
        let rendered = d.render("bad.ron");
        let pos = d
            .position
            .unwrap_or_else(|| panic!("{}: no position in {rendered}", c.name));
        assert_eq!(pos.line, line, "{}: {rendered}", c.name);
        assert!(
            rendered.starts_with(&format!("bad.ron:{}:{}: field `{}`: ", pos.line, pos.col, c.path)),
            "{rendered}"
        );
        assert!(rendered.contains(c.says), "{}: `{}` not in {rendered}", c.name, c.says);
        // Every message says what is allowed, except syntax errors, which
        // say what the parser expected.
        assert!(
            rendered.contains("allowed") || rendered.contains("syntax"),
            "{}: {rendered}",
            c.name
        );
    }
}

fn sabo() -> Command {
    Command::new(env!("CARGO_BIN_EXE_sabo"))
}

#[test]
fn sabo_check_exits_with_2_on_each_bad_scenario() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("bad-input");
    std::fs::create_dir_all(&dir).unwrap();
    for (k, c) in CASES.iter().enumerate() {
        let (src, line) = edited(c);
        let file = dir.join(format!("case{k:02}.ron"));
        std::fs::write(&file, &src).unwrap();
        let out = sabo().arg("check").arg(&file).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{}: {stderr}", c.name);
        let prefix = format!("{}:{line}:", file.display());
        assert!(
            stderr
                .lines()
                .any(|l| l.starts_with(&prefix) && l.contains(&format!("field `{}`", c.path))),
            "{}: no `{prefix}.. field `{}`` line in\n{stderr}",
            c.name,
            c.path
        );
    }
    // All at once: still 2, every file reported.
    let files: Vec<PathBuf> = (0..CASES.len()).map(|k| dir.join(format!("case{k:02}.ron"))).collect();
    let out = sabo().arg("check").args(&files).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    for f in &files {
        assert!(
            stderr.contains(&f.display().to_string()),
            "{} not reported",
            f.display()
        );
    }
}
