//! Validation of a parsed scenario: values in range (before anything is
//! generated), then the generated particles against each other and the
//! walls (no initial contacts, nothing outside the frame). Every problem is
//! a [`Diagnostic`] naming the field and what is allowed; all are collected,
//! not just the first.
//!
//! The range tests are written `!(v > lo)` on purpose: they also reject NaN
//! (which the unit parser never makes, but a future field might).
#![expect(
    clippy::neg_cmp_op_on_partial_ord,
    reason = "`!(v > lo)` rejects NaN too, which `v <= lo` would let through"
)]

use std::collections::BTreeSet;

use sabo_core::ParticleSpec;
use sabo_geom::{ContactMethod, Ellipse, ellipse_ellipse, ellipse_wall};

use crate::build::NamedWall;
use crate::checks::{Checks, Interval};
use crate::error::Diagnostic;
use crate::packing::Origin;
use crate::packing::half_extents;
use crate::schema::*;
use crate::units::short;

/// Largest aspect ratio `a / b` accepted: the contact kernel is tested up
/// to 10 (docs/physics.md section 2).
pub const MAX_ASPECT_RATIO: f64 = 10.0;

/// Most problems of one kind listed (overlaps), so that a badly wrong file
/// does not print thousands of lines.
pub const MAX_LISTED: usize = 20;

/// Most problems the particle check counts beyond the listed ones before it
/// stops looking (`... and at least N more`): a fill that is wrong
/// everywhere (a million particles on top of each other) is refused at
/// once instead of after every pair has been tested.
pub(crate) const MAX_COUNTED: usize = 10_000;

/// The problems of the particle check: the first [`MAX_LISTED`] listed,
/// the next ones counted up to [`MAX_COUNTED`].
#[derive(Default)]
struct Problems {
    out: Vec<Diagnostic>,
    more: usize,
}

impl Problems {
    fn report(&mut self, d: Diagnostic) {
        if self.out.len() < MAX_LISTED {
            self.out.push(d);
        } else {
            self.more += 1;
        }
    }

    /// Enough found: the check stops.
    fn full(&self) -> bool {
        self.more >= MAX_COUNTED
    }

    fn finish(mut self) -> Vec<Diagnostic> {
        if self.full() {
            self.out.push(Diagnostic::new(
                "fill",
                format!(
                    "and at least {} more problems like the above (the check stopped there)",
                    self.more
                ),
            ));
        } else if self.more > 0 {
            self.out.push(Diagnostic::new(
                "fill",
                format!("and {} more problems like the above", self.more),
            ));
        }
        self.out
    }
}

/// Checks that every value of `s` is in range. Run before resolving and
/// generating, which assume sane values.
pub fn check_values(s: &Scenario) -> Vec<Diagnostic> {
    let mut c = Checks::default();
    if s.name.is_empty()
        || s.name.starts_with('.')
        || !s
            .name
            .chars()
            .all(|ch| ch.is_ascii_alphanumeric() || "-_.".contains(ch))
    {
        c.push(
            "name",
            format!(
                "`{}` cannot name a results folder; allowed: letters, digits, `-`, `_` and `.` (not first)",
                s.name
            ),
        );
    }
    c.positive("thickness", s.thickness);
    match s.gravity {
        Gravity::Down(g) => c.non_negative("gravity", g),
        Gravity::Vector(x, y) => {
            if !(x.si().is_finite() && y.si().is_finite()) {
                c.push(
                    "gravity",
                    "is not finite; allowed: a vector (gx, gy) of finite accelerations",
                );
            }
        }
    }
    if s.gravity.si() == 0.0 && s.end.rest.is_some() {
        c.push(
            "gravity",
            "is zero, but the rest criterion is measured against the weight; allowed: gravity > 0, or `end: (rest: \
             None)`",
        );
    }
    let m = &s.material;
    c.positive("material.density", m.density);
    c.positive("material.youngs_modulus", m.youngs_modulus);
    c.poisson("material.poisson_ratio", m.poisson_ratio);
    c.ratio(
        "material.shear_ratio",
        m.shear_ratio,
        Interval {
            lo: 0.0,
            hi: 1.0,
            lo_open: true,
            hi_open: false,
        },
        "s = k_s / k_n",
    );
    c.friction("material.friction", m.friction);
    for (name, w) in &s.wall_materials {
        let p = format!("wall_materials.{name}");
        if name == FILL_MATERIAL {
            c.push(
                &p,
                format!("`{FILL_MATERIAL}` is the particle material's name; allowed: another name"),
            );
        }
        c.positive(&format!("{p}.youngs_modulus"), w.youngs_modulus);
        c.poisson(&format!("{p}.poisson_ratio"), w.poisson_ratio);
        c.friction(&format!("{p}.friction"), w.friction);
    }
    check_frame(&mut c, s);
    if s.fill.is_empty() {
        c.push("fill", "is empty; allowed: at least one packing");
    }
    for (k, p) in s.fill.iter().enumerate() {
        check_packing(&mut c, &format!("fill[{k}]"), p);
    }
    for (k, p) in s.fill.iter().enumerate() {
        if let Some(h) = p.fixed_below()
            && !h.si().is_finite()
        {
            c.push(format!("fill[{k}].fixed_below"), "is not finite; allowed: a height");
        }
    }
    check_time(&mut c, s);
    check_output(&mut c, s);
    check_checkpoint_and_guards(&mut c, s);
    if let Some(e) = &s.ensemble
        && !(1..=crate::schema::MAX_ENSEMBLE_SEEDS).contains(&e.seeds)
    {
        c.push(
            "ensemble.seeds",
            format!(
                "is {}; allowed: a whole number of seeds from 1 to {}",
                e.seeds,
                crate::schema::MAX_ENSEMBLE_SEEDS
            ),
        );
    }
    if let Some(r) = &s.reference {
        for (path, a) in [
            ("reference.friction_angle", r.friction_angle),
            ("reference.wall_friction_angle", r.wall_friction_angle),
        ] {
            if let Some(a) = a
                && !(a.si() >= 0.0 && a.si() < std::f64::consts::FRAC_PI_2)
            {
                c.push(
                    path,
                    format!(
                        "is {} deg; allowed: an angle from 0 up to (not including) 90 deg",
                        // Rounded to 1e-9 deg: the unit conversion's round-off.
                        (a.si().to_degrees() * 1e9).round() / 1e9
                    ),
                );
            }
        }
    }
    c.into_diagnostics()
}

fn check_checkpoint_and_guards(c: &mut Checks, s: &Scenario) {
    let k = &s.checkpoint;
    if let Some(dt) = k.interval {
        c.positive("checkpoint.interval", dt);
    }
    if let Some(dt) = k.wall_interval {
        c.positive("checkpoint.wall_interval", dt);
    }
    if k.keep == 0 {
        c.push(
            "checkpoint.keep",
            "is 0; allowed: a whole number >= 1 of checkpoints to keep",
        );
    }
    let g = &s.guards;
    for (path, v, zero_ok) in [
        ("guards.max_overlap_ratio", g.max_overlap_ratio, false),
        ("guards.frame_margin", g.frame_margin, true),
        ("guards.energy_growth", g.energy_growth, false),
    ] {
        if let Some(v) = v
            && !(v.is_finite() && (v > 0.0 || (zero_ok && v == 0.0)))
        {
            let allowed = if zero_ok { ">= 0" } else { "> 0" };
            c.push(
                path,
                format!("{v} is out of range; allowed: a finite number {allowed}, or None to turn the guard off"),
            );
        }
    }
}

fn check_output(c: &mut Checks, s: &Scenario) {
    if let Some(bin) = s.output.pressure_bin {
        c.positive("output.pressure_bin", bin);
    }
    c.positive("output.history_interval", s.output.history_interval);
    if let Some(dt) = s.output.vtk_interval {
        c.positive("output.vtk_interval", dt);
    }
}

fn check_material_name(c: &mut Checks, s: &Scenario, path: &str, name: &str) {
    if name != FILL_MATERIAL && !s.wall_materials.contains_key(name) {
        let mut known: Vec<&str> = vec![FILL_MATERIAL];
        known.extend(s.wall_materials.keys().map(String::as_str));
        c.push(
            path,
            format!(
                "material `{name}` is not defined; allowed: {} (define others in `wall_materials`)",
                known.join(", ")
            ),
        );
    }
}

fn check_frame(c: &mut Checks, s: &Scenario) {
    let mut names = BTreeSet::new();
    let mut count = 0;
    if let Some(r) = &s.frame.rectangle {
        c.positive("frame.rectangle.width", r.width);
        c.positive("frame.rectangle.height", r.height);
        check_material_name(c, s, "frame.rectangle.material", &r.material);
        if let Some(l) = r.effective_length {
            c.positive("frame.rectangle.effective_length", l);
        }
        for (name, on) in [
            ("bottom", r.bottom),
            ("left", r.left),
            ("right", r.right),
            ("top", r.top),
        ] {
            if on {
                names.insert(name.to_string());
                count += 1;
            }
        }
    }
    for (k, w) in s.frame.walls.iter().enumerate() {
        let p = format!("frame.walls[{k}]");
        if w.name.is_empty() || !names.insert(w.name.clone()) {
            c.push(
                format!("{p}.name"),
                format!(
                    "wall name `{}` is empty or already used; allowed: a unique name (the rectangle's walls are \
                     bottom, left, right, top)",
                    w.name
                ),
            );
        }
        if w.start.0.si() == w.end.0.si() && w.start.1.si() == w.end.1.si() {
            c.push(format!("{p}.end"), "equals `start`; allowed: a wall of non-zero length");
        }
        check_material_name(c, s, &format!("{p}.material"), &w.material);
        if let Some(l) = w.effective_length {
            c.positive(&format!("{p}.effective_length"), l);
        }
        count += 1;
    }
    if count == 0 {
        c.push(
            "frame",
            "has no walls; allowed: a `rectangle` with at least one side, or `walls: [..]`",
        );
    }
}

fn check_distribution<T: Copy>(
    c: &mut Checks,
    path: &str,
    d: &Distribution<T>,
    si: impl Fn(T) -> f64,
    lo: f64,
    hi: f64,
    what: &str,
) {
    let inside = |v: f64| v.is_finite() && v >= lo && v <= hi;
    let bad = |c: &mut Checks, p: String, v: f64| {
        c.push(p, format!("{v} (SI) is out of range; allowed: {what} in [{lo}, {hi}]"));
    };
    match *d {
        Distribution::Fixed(v) => {
            if !inside(si(v)) || si(v) == 0.0 && lo == 0.0 {
                bad(c, path.to_string(), si(v));
            }
        }
        Distribution::Uniform { min, max } => {
            for (n, v) in [("min", min), ("max", max)] {
                if !inside(si(v)) || si(v) == 0.0 && lo == 0.0 {
                    bad(c, format!("{path}.{n}"), si(v));
                }
            }
            if si(min) > si(max) {
                c.push(format!("{path}.max"), "is below `min`; allowed: max >= min");
            }
        }
        Distribution::Normal {
            mean,
            std_dev,
            min,
            max,
        } => {
            for (n, v) in [("min", min), ("max", max), ("mean", mean)] {
                if !inside(si(v)) || si(v) == 0.0 && lo == 0.0 {
                    bad(c, format!("{path}.{n}"), si(v));
                }
            }
            if !(si(std_dev) >= 0.0) {
                c.push(format!("{path}.std_dev"), "is negative; allowed: std_dev >= 0");
            }
            if !(si(min) <= si(mean) && si(mean) <= si(max)) {
                c.push(
                    format!("{path}.mean"),
                    "is outside [min, max]; allowed: min <= mean <= max",
                );
            }
        }
    }
}

fn check_grain(c: &mut Checks, path: &str, g: &Grain) {
    match *g {
        Grain::Circle { radius } => c.positive(&format!("{path}.radius"), radius),
        Grain::Ellipse { a, b } => {
            c.positive(&format!("{path}.b"), b);
            c.positive(&format!("{path}.a"), a);
            if a.si() < b.si() {
                c.push(
                    format!("{path}.a"),
                    format!("{a} is smaller than b = {b}; allowed: a >= b (a is the semi-major axis; turn the particle with `angle` instead)"),
                );
            } else if b.si() > 0.0 && a.si() / b.si() > MAX_ASPECT_RATIO {
                c.push(
                    format!("{path}.a"),
                    format!("a / b = {} is above {MAX_ASPECT_RATIO}; allowed: a / b in [1, {MAX_ASPECT_RATIO}] (the range the contact kernel is tested for)", short(a.si() / b.si())),
                );
            }
        }
        Grain::EqualArea { radius, aspect_ratio } => {
            c.positive(&format!("{path}.radius"), radius);
            c.ratio(
                &format!("{path}.aspect_ratio"),
                aspect_ratio,
                Interval {
                    lo: 1.0,
                    hi: MAX_ASPECT_RATIO,
                    lo_open: false,
                    hi_open: false,
                },
                "a / b",
            );
        }
        Grain::Distribution { radius, aspect_ratio } => {
            check_distribution(
                c,
                &format!("{path}.radius"),
                &radius,
                |q| q.si(),
                0.0,
                f64::MAX,
                "a radius > 0",
            );
            check_distribution(
                c,
                &format!("{path}.aspect_ratio"),
                &aspect_ratio,
                |v| v,
                1.0,
                MAX_ASPECT_RATIO,
                "a / b",
            );
        }
    }
}

fn check_orientation(c: &mut Checks, path: &str, o: &Orientation) {
    match o {
        Orientation::Uniform { min, max } if min.si() > max.si() => {
            c.push(format!("{path}.max"), "is below `min`; allowed: max >= min");
        }
        Orientation::Cycle(list) if list.is_empty() => {
            c.push(
                path,
                "`Cycle([])` lists no angle; allowed: at least one angle, e.g. Cycle([\"30 deg\", \"-30 deg\"])",
            );
        }
        _ => {}
    }
}

fn check_velocity(c: &mut Checks, path: &str, v: &InitialVelocity) {
    if let InitialVelocity::Random { max } = *v {
        c.non_negative(&format!("{path}.max"), max);
    }
}

fn check_region(c: &mut Checks, path: &str, r: &Option<Region>) {
    if let Some(r) = r {
        if !(r.x_max.si() > r.x_min.si()) {
            c.push(format!("{path}.x_max"), "is not above `x_min`; allowed: x_max > x_min");
        }
        if !(r.y_max.si() > r.y_min.si()) {
            c.push(format!("{path}.y_max"), "is not above `y_min`; allowed: y_max > y_min");
        }
    }
}

fn check_packing(c: &mut Checks, path: &str, p: &Packing) {
    match p {
        Packing::Lattice(l) => {
            check_grain(c, &format!("{path}.grain"), &l.grain);
            check_orientation(c, &format!("{path}.angle"), &l.angle);
            check_region(c, path, &l.region);
            check_velocity(c, &format!("{path}.velocity"), &l.velocity);
            match l.spacing {
                Spacing::Gap { x, y } => {
                    c.non_negative(&format!("{path}.spacing.x"), x);
                    c.non_negative(&format!("{path}.spacing.y"), y);
                }
                Spacing::Pitch { x, y } => {
                    c.positive(&format!("{path}.spacing.x"), x);
                    c.positive(&format!("{path}.spacing.y"), y);
                }
            }
            if let Some(f) = l.first_row {
                c.non_negative(&format!("{path}.first_row"), f);
            }
            if let Some(h) = l.height {
                c.positive(&format!("{path}.height"), h);
            }
            match (l.count, l.height) {
                (None, None) => c.push(
                    path,
                    "says neither `count` nor `height`; allowed: `count: N` (particles), `height: \"..\"` (fill \
                     height), or both",
                ),
                (Some(0), _) => c.push(format!("{path}.count"), "is 0; allowed: count >= 1"),
                _ => {}
            }
        }
        Packing::Random(r) => {
            check_grain(c, &format!("{path}.grain"), &r.grain);
            check_orientation(c, &format!("{path}.angle"), &r.angle);
            check_region(c, path, &r.region);
            check_velocity(c, &format!("{path}.velocity"), &r.velocity);
            c.non_negative(&format!("{path}.min_gap"), r.min_gap);
            if r.count == 0 {
                c.push(format!("{path}.count"), "is 0; allowed: count >= 1");
            }
            if r.max_attempts == 0 {
                c.push(format!("{path}.max_attempts"), "is 0; allowed: max_attempts >= 1");
            }
        }
        Packing::NaturalPile(n) => {
            check_grain(c, &format!("{path}.grain"), &n.grain);
            check_region(c, path, &n.region);
            check_velocity(c, &format!("{path}.velocity"), &n.velocity);
            c.non_negative(&format!("{path}.gap"), n.gap);
            if n.count == 0 {
                c.push(format!("{path}.count"), "is 0; allowed: count >= 1");
            }
        }
        Packing::Explicit(e) => {
            if e.particles.is_empty() {
                c.push(format!("{path}.particles"), "is empty; allowed: at least one particle");
            }
            if let Some(t) = e.overlap_tolerance {
                c.non_negative(&format!("{path}.overlap_tolerance"), t);
            }
            for (k, d) in e.particles.iter().enumerate() {
                let g = Grain::Ellipse { a: d.a, b: d.b };
                check_grain(c, &format!("{path}.particles[{k}]"), &g);
            }
        }
    }
}

fn check_end(c: &mut Checks, path: &str, end: &EndCondition, dt: f64) {
    c.positive(&format!("{path}.time_limit"), end.time_limit);
    if end.time_limit.si() < dt {
        c.push(
            format!("{path}.time_limit"),
            "is shorter than one time step; allowed: time_limit >= dt",
        );
    }
    if let Some(r) = &end.rest {
        c.positive_ratio(&format!("{path}.rest.energy_ratio"), r.energy_ratio);
        c.positive_ratio(&format!("{path}.rest.force_ratio"), r.force_ratio);
        c.non_negative(&format!("{path}.rest.hold_time"), r.hold_time);
        c.non_negative(&format!("{path}.rest.min_time"), r.min_time);
    }
}

/// The names of the scenario's walls, in world order.
fn wall_names(s: &Scenario) -> Vec<String> {
    crate::build::walls(s).into_iter().map(|w| w.name).collect()
}

/// Checks the scenario's loads and stages: stage names fit for folders,
/// walls removed and added once, and every load: its kind registered in
/// `registry`, its parameters read and checked by the kind itself
/// ([`crate::loads::check`]; `src` and `spans` are the scenario's text and
/// index, for the positions of a parameter's errors).
pub fn check_loads_and_stages(
    s: &Scenario,
    registry: &crate::loads::LoadRegistry,
    src: &str,
    spans: &crate::spans::SpanIndex,
) -> Vec<Diagnostic> {
    let mut c = Checks::default();
    let walls = wall_names(s);
    // Walls not in place: removed by a stage so far, or added by a stage
    // still to come.
    let mut removed: BTreeSet<String> = BTreeSet::new();
    let mut absent: BTreeSet<String> = s.added_walls().map(str::to_string).collect();
    let not_in_place = |removed: &BTreeSet<String>, absent: &BTreeSet<String>| -> BTreeSet<String> {
        removed.union(absent).cloned().collect()
    };
    let check_load = |c: &mut Checks, path: String, load: &Load, not_in_place: &BTreeSet<String>| {
        let ctx = crate::loads::CheckContext {
            scenario: s,
            walls: &walls,
            not_in_place,
        };
        c.extend(crate::loads::check(load, &path, &ctx, registry, src, spans));
    };
    for (k, l) in s.loads.iter().enumerate() {
        let out = not_in_place(&removed, &absent);
        check_load(&mut c, format!("loads[{k}]"), l, &out);
    }
    let mut names = BTreeSet::new();
    for (k, st) in s.stages.iter().enumerate() {
        let p = format!("stages[{k}]");
        if st.name.is_empty()
            || !st
                .name
                .chars()
                .all(|ch| ch.is_ascii_alphanumeric() || "-_".contains(ch))
            || !names.insert(st.name.clone())
        {
            c.push(
                format!("{p}.name"),
                format!(
                    "`{}` is empty, already used or unfit for a folder name; allowed: a unique name of letters, \
                     digits, `-` and `_`",
                    st.name
                ),
            );
        }
        if let Some(end) = &st.end {
            check_end(&mut c, &format!("{p}.end"), end, s.time.dt.si());
        }
        for (j, w) in st.remove_walls.iter().enumerate() {
            let wp = format!("{p}.remove_walls[{j}]");
            if !walls.contains(w) {
                c.push(wp, format!("wall `{w}` does not exist; allowed: {}", walls.join(", ")));
            } else if absent.contains(w) {
                c.push(
                    wp,
                    format!("wall `{w}` is not in place yet (a stage's `add_walls` adds it); allowed: a wall in place"),
                );
            } else if !removed.insert(w.clone()) {
                c.push(wp, format!("wall `{w}` is already removed"));
            }
        }
        for (j, w) in st.add_walls.iter().enumerate() {
            let wp = format!("{p}.add_walls[{j}]");
            if !walls.contains(w) {
                c.push(wp, format!("wall `{w}` does not exist; allowed: {}", walls.join(", ")));
            } else if !absent.remove(w) {
                c.push(
                    wp,
                    format!(
                        "wall `{w}` is added twice; allowed: each wall in one `add_walls` once (it is absent until \
                         that stage)"
                    ),
                );
            }
        }
        for (j, l) in st.loads.iter().enumerate() {
            let out = not_in_place(&removed, &absent);
            check_load(&mut c, format!("{p}.loads[{j}]"), l, &out);
        }
    }
    c.into_diagnostics()
}

fn check_time(c: &mut Checks, s: &Scenario) {
    c.positive("time.dt", s.time.dt);
    check_end(c, "end", &s.end, s.time.dt.si());
    let k = &s.contact;
    if let StiffnessChoice::Constant { normal } = k.stiffness {
        c.positive("contact.stiffness.normal", normal);
    }
    if !(k.damping_ratio >= 0.0 && k.damping_ratio.is_finite()) {
        c.push(
            "contact.damping_ratio",
            format!("{} is out of range; allowed: zeta >= 0", k.damping_ratio),
        );
    }
    if !(k.clamp.min_x >= 1.0 && k.clamp.min_x.is_finite()) {
        c.push(
            "contact.clamp.min_x",
            format!("{} is out of range; allowed: min_x >= 1", k.clamp.min_x),
        );
    }
    if !(k.clamp.max_x > k.clamp.min_x && k.clamp.max_x.is_finite()) {
        c.push(
            "contact.clamp.max_x",
            format!("{} is out of range; allowed: max_x > min_x", k.clamp.max_x),
        );
    }
    if let Some(r) = &k.rolling {
        c.ratio(
            "contact.rolling.coefficient",
            r.coefficient,
            Interval {
                lo: 0.0,
                hi: 1.0,
                lo_open: true,
                hi_open: false,
            },
            "a coefficient of rolling resistance mu_r",
        );
        c.ratio(
            "contact.rolling.damping_ratio",
            r.damping_ratio,
            Interval {
                lo: 0.0,
                hi: 10.0,
                lo_open: false,
                hi_open: false,
            },
            "a damping ratio eta_r",
        );
    }
    if let Some(a) = s.time.local_damping {
        c.ratio(
            "time.local_damping",
            a,
            Interval {
                lo: 0.0,
                hi: 1.0,
                lo_open: false,
                hi_open: true,
            },
            "a local damping coefficient alpha",
        );
    }
}

/// The initial overlap accepted for a particle from `origin`: its explicit
/// packing's `overlap_tolerance`, else none: any contact is refused
/// (`-1`, below every overlap depth a contact can have).
fn overlap_tolerance(s: &Scenario, origin: &Origin) -> f64 {
    match s.fill.get(origin.packing) {
        Some(Packing::Explicit(e)) => e.overlap_tolerance.map_or(-1.0, |t| t.si()),
        _ => -1.0,
    }
}

fn describe(p: &ParticleSpec) -> String {
    format!(
        "particle at ({:.4} m, {:.4} m) with a = {} m, b = {} m",
        p.position.x,
        p.position.y,
        short(p.shape.a),
        short(p.shape.b)
    )
}

/// Checks the generated particles: no two touch, none touches a wall in
/// place at the start, none lies outside the frame's rectangle. `origins[i]` says where particle `i`
/// came from.
pub fn check_particles(
    s: &Scenario,
    particles: &[ParticleSpec],
    origins: &[Origin],
    walls: &[NamedWall],
) -> Vec<Diagnostic> {
    let mut problems = Problems::default();
    // Outside the frame's rectangle.
    if let Some(r) = &s.frame.rectangle {
        let (x0, y0) = (r.origin.0.si(), r.origin.1.si());
        let (x1, y1) = (x0 + r.width.si(), y0 + r.height.si());
        for (i, p) in particles.iter().enumerate() {
            if problems.full() {
                return problems.finish();
            }
            let (hx, hy) = half_extents(p.shape.a, p.shape.b, p.angle);
            let (x, y) = (p.position.x, p.position.y);
            if x - hx < x0 || x + hx > x1 || y - hy < y0 || y + hy > y1 {
                problems.report(Diagnostic::new(
                    origins[i].path(s),
                    format!(
                        "{} lies (partly) outside the frame [{}, {}] x [{}, {}] m; allowed: particles wholly \
                         inside the frame's rectangle (its height too, even with an open top)",
                        describe(p),
                        short(x0),
                        short(x1),
                        short(y0),
                        short(y1)
                    ),
                ));
            }
        }
    }
    let ellipses: Vec<Ellipse> = particles
        .iter()
        .map(|p| Ellipse::new(p.position, p.shape.a, p.shape.b, p.angle))
        .collect();
    // Walls in place at the start (a wall a stage adds is absent until
    // then; the stage checks it when it puts it in place). A particle whose
    // centre lies behind a wall (on its right going from `start` to `end`,
    // the side that holds nothing) is not listed one by one: the wall gets
    // one problem, most likely a wall whose `start` and `end` are swapped.
    let added: BTreeSet<&str> = s.added_walls().collect();
    let in_place: Vec<&NamedWall> = walls.iter().filter(|w| !added.contains(w.name.as_str())).collect();
    let mut behind = vec![0usize; in_place.len()];
    for (i, e) in ellipses.iter().enumerate() {
        if problems.full() {
            return problems.finish();
        }
        let tolerance = overlap_tolerance(s, &origins[i]);
        for (k, w) in in_place.iter().enumerate() {
            if !ellipse_wall(e, &w.segment).is_some_and(|g| g.overlap > tolerance) {
                continue;
            }
            if w.segment.signed_distance(e.center) < 0.0 {
                behind[k] += 1;
                continue;
            }
            problems.report(Diagnostic::new(
                origins[i].path(s),
                format!(
                    "{} touches or crosses wall `{}`; allowed: no initial contacts (move it, or give more \
                     clearance; an explicit packing may accept overlaps up to its `overlap_tolerance`)",
                    describe(&particles[i]),
                    w.name
                ),
            ));
        }
    }
    for (w, &n) in in_place.iter().zip(&behind) {
        if n > 0 {
            problems.report(reversed_wall(s, w, n, particles.len()));
        }
    }
    // Pairs: a uniform grid of cells as wide as the largest particle, each
    // particle against those of its own and the 8 neighbouring cells
    // (bounding circles first, the exact test for the rest), so that a
    // tall column of particles costs no more than a wide row.
    let cell = ellipses.iter().map(|e| 2.0 * e.a).fold(0.0f64, f64::max);
    let cell = if cell > 0.0 && cell.is_finite() { cell } else { 1.0 };
    // `as` saturates for huge coordinates: far-away particles share edge
    // cells, which costs time, never a missed pair.
    let key = |e: &Ellipse| ((e.center.x / cell).floor() as i64, (e.center.y / cell).floor() as i64);
    let mut grid: std::collections::HashMap<(i64, i64), Vec<usize>> = std::collections::HashMap::new();
    for (i, e) in ellipses.iter().enumerate() {
        grid.entry(key(e)).or_default().push(i);
    }
    for (j, ej) in ellipses.iter().enumerate() {
        let (kx, ky) = key(ej);
        let mut earlier: Vec<usize> = (-1i64..=1)
            .flat_map(|dx| (-1i64..=1).map(move |dy| (kx.saturating_add(dx), ky.saturating_add(dy))))
            .filter_map(|k| grid.get(&k))
            .flatten()
            .copied()
            .filter(|&i| i < j)
            .collect();
        // In index order; saturated edge cells can repeat.
        earlier.sort_unstable();
        earlier.dedup();
        for i in earlier {
            let ei = &ellipses[i];
            if (ei.center - ej.center).length() >= ei.a + ej.a {
                continue;
            }
            let tolerance = overlap_tolerance(s, &origins[i]).max(overlap_tolerance(s, &origins[j]));
            if ellipse_ellipse(ei, ej, ContactMethod::Implicit, None).is_some_and(|g| g.overlap > tolerance) {
                // Reported at the later particle (the one placed onto the
                // other), naming the earlier.
                problems.report(Diagnostic::new(
                    origins[j].path(s),
                    format!(
                        "{} overlaps the {}{}; allowed: no initial contacts (a larger spacing or gap; an explicit packing \
                         may accept overlaps up to its `overlap_tolerance`)",
                        describe(&particles[j]),
                        describe(&particles[i]),
                        if origins[j].packing != origins[i].packing {
                            format!(" of fill[{}]", origins[i].packing)
                        } else {
                            String::new()
                        }
                    ),
                ));
                if problems.full() {
                    return problems.finish();
                }
            }
        }
    }
    problems.finish()
}

/// The problem of wall `w` with `behind` of the `total` particles behind
/// it: named at the wall's own entry (`frame.walls[k]`) where it has one.
fn reversed_wall(s: &Scenario, w: &NamedWall, behind: usize, total: usize) -> Diagnostic {
    let entry = s.frame.walls.iter().position(|d| d.name == w.name);
    let path = entry.map_or_else(|| "frame".to_string(), |k| format!("frame.walls[{k}]"));
    let (a, b) = (w.segment.start, w.segment.end);
    let swap = if entry.is_some() {
        "if the fill is meant to be on that side, the wall is reversed: swap its `start` and `end`"
    } else {
        "move them inside the frame"
    };
    Diagnostic::new(
        path,
        format!(
            "{behind} of the {total} particles lie behind wall `{}` (on its right going from start ({}, {}) m to \
             end ({}, {}) m, its back, which holds nothing); {swap}; allowed: the fill on a wall's left going \
             from `start` to `end`",
            w.name,
            short(a.x),
            short(a.y),
            short(b.x),
            short(b.y)
        ),
    )
}
