//! The worked example changes the result as expected: with the
//! hydrostatic load registered and named in stage 2, the fill gets the
//! force of a linear pressure over its exposed height, and the front wall
//! takes it up. Fails if the system is not scheduled (the record stays
//! zero, the front wall keeps its at-rest force).

use sabo_example_hydrostatic::{Hydrostatic, NAME};
use sabo_runner::cli::RunArgs;

/// The runner's staged test frame (twenty discs in a 0.6 m frame, settled
/// with all walls); stage 2 takes the left wall away and puts the
/// hydrostatic load on the left side, surface above the fill.
fn scenario() -> String {
    include_str!("../../sabo-runner/tests/it/data/staged-box.ron").replace(
        "STAGE2",
        r#"(name: "water", remove_walls: ["left"], loads: [
            Custom(name: "hydrostatic", params: (side: Left, pressure_at_bottom: "8 kPa", surface: "1 m", band_height: "2 cm")),
        ])"#,
    )
}

/// `sabo run SCENARIO --out OUT` by `runner` (with its loads), on one
/// thread, without the progress bar: the run's summary.
fn run(
    runner: &sabo_runner::Runner,
    scenario: std::path::PathBuf,
    out: std::path::PathBuf,
) -> sabo_runner::output::Summary {
    let args = RunArgs {
        scenario: Some(scenario),
        out: Some(out),
        threads: Some(1),
        no_progress: true,
        ..RunArgs::default()
    };
    sabo_runner::run_command::run_with(&args, runner.loads())
        .unwrap_or_else(|e| panic!("{e}"))
        .summary
}

/// An empty folder `name` in the test's temporary folder, with the
/// scenario `text` in it as `hydrostatic.ron`: the folder and the file.
fn fresh_dir_with(name: &str, text: &str) -> (std::path::PathBuf, std::path::PathBuf) {
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("hydrostatic.ron");
    std::fs::write(&path, text).unwrap();
    (dir, path)
}

#[test]
fn hydrostatic_load_pushes_the_fill_against_the_front_wall() {
    let (dir, path) = fresh_dir_with("hydrostatic", &scenario());
    let runner = sabo_runner::Runner::new().with_load(Hydrostatic);
    let s = run(&runner, path, dir.join("out"));
    let load = &s.loads[0];
    assert_eq!(load.kind, NAME);
    // The fill is below the surface, so every band is loaded: the force is
    // the integral of p_b (1 - y / S) over [0, h], h the exposed height;
    // the band midpoints integrate a linear pressure exactly, so only
    // round-off remains.
    let (pb, surface, h) = (8000.0, 1.0, load.exposed_height_m);
    assert!(h > 0.5 && h < surface, "exposed height {h}");
    let expected = pb * (h - h * h / (2.0 * surface));
    assert!(
        (load.force_x_n - expected).abs() <= 1e-9 * expected,
        "applied {} vs {expected}",
        load.force_x_n
    );
    // At rest the front wall and the bottom's friction hold it (horizontal
    // equilibrium to the rest criterion's 1e-4 of the weight).
    let eq = s.horizontal_equilibrium.as_ref().expect("a load that pushes");
    assert!(eq.residual_over_applied.abs() <= 0.01, "{eq:?}");
    // The load replaces the left wall's at-rest push: the front wall's push
    // grows by most of the difference (the rest goes into the bottom's
    // friction).
    let stage1: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/stage-1-fill/summary.json")).unwrap()).unwrap();
    let wall_fx = |name: &str| {
        stage1["walls"]
            .as_array()
            .unwrap()
            .iter()
            .find(|w| w["name"] == name)
            .unwrap()["force_x_n"]
            .as_f64()
            .unwrap()
    };
    let (before, left_before) = (wall_fx("right"), -wall_fx("left"));
    let after = s.walls.iter().find(|w| w.name == "right").unwrap().force_x_n;
    assert!(expected > left_before, "the test needs a load above the at-rest push");
    assert!(
        after - before > 0.5 * (expected - left_before),
        "front wall {before} N -> {after} N; load {expected} N replaces {left_before} N"
    );
}

#[test]
fn bad_parameters_are_a_scenario_error_naming_the_place() {
    let bad = scenario().replace("band_height: \"2 cm\"))", "band_height: \"0 cm\"))");
    let options = sabo_scenario::LoadOptions {
        custom_loads: sabo_runner::Runner::new().with_load(Hydrostatic).loads().clone(),
        ..Default::default()
    };
    let e = sabo_scenario::load_str_with(&bad, "bad.ron", &options).unwrap_err();
    let text = e.to_string();
    assert!(
        text.contains("stages[1].loads[0].params") && text.contains("band_height"),
        "{text}"
    );
    // Without the registration the name is unknown, and the message lists
    // what is registered.
    let e = sabo_scenario::load_str(&scenario(), "plain.ron")
        .unwrap_err()
        .to_string();
    assert!(e.contains("no load `hydrostatic` is registered"), "{e}");
}

/// The loader reads the parameters into the load's own type: a value of
/// the wrong kind is refused at its line and column in the file, with
/// the field's path, like any error of the scenario's own fields.
#[test]
fn a_parameter_error_points_at_its_line_and_column() {
    let options = sabo_scenario::LoadOptions {
        custom_loads: sabo_runner::Runner::new().with_load(Hydrostatic).loads().clone(),
        ..Default::default()
    };
    for (bad, field) in [("side: Left", "side: Up"), ("surface: \"1 m\"", "surface: \"1 kPa\"")] {
        let text = scenario().replace(bad, field);
        assert_ne!(text, scenario(), "the test scenario changed");
        let e = sabo_scenario::load_str_with(&text, "bad.ron", &options).unwrap_err();
        let d = &e.diagnostics[0];
        let name = field.split(':').next().unwrap();
        assert_eq!(d.path, format!("stages[1].loads[0].params.{name}"), "{e}");
        // The position is the field's in the file: its line holds the
        // field, at or before the column.
        let at = d.position.unwrap_or_else(|| panic!("no position: {e}"));
        let line = text.lines().nth(at.line - 1).unwrap();
        let col = line.find(field).unwrap() + 1;
        assert!(
            (col..=col + field.len()).contains(&at.col),
            "{e}: line {} `{line}`, column {} for `{field}` at {col}",
            at.line,
            at.col
        );
    }
}

/// An `Option` parameter is written like any other field (no `Some(..)`),
/// and the resolved scenario, as the results folder keeps it, writes the
/// parameters back so that they read again to the same scenario.
#[test]
fn option_parameters_are_plain_and_the_resolved_scenario_round_trips() {
    let options = sabo_scenario::LoadOptions {
        custom_loads: sabo_runner::Runner::new().with_load(Hydrostatic).loads().clone(),
        ..Default::default()
    };
    let text = scenario().replace("band_height: \"2 cm\"))", "band_height: \"2 cm\", bottom: \"0 m\"))");
    assert_ne!(text, scenario(), "the test scenario changed");
    let loaded = sabo_scenario::load_str_with(&text, "plain-option.ron", &options).unwrap_or_else(|e| panic!("{e}"));
    let written = sabo_scenario::to_ron_string(&loaded.scenario);
    assert!(written.contains("bottom: \"0 m\""), "{written}");
    let again = sabo_scenario::load_str_with(&written, "resolved.ron", &options).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(again.scenario, loaded.scenario);
}

/// Copies the results folder `from` to `to` (files and subfolders).
fn copy_dir(from: &std::path::Path, to: &std::path::Path) {
    std::fs::create_dir_all(to).unwrap();
    for entry in std::fs::read_dir(from).unwrap() {
        let entry = entry.unwrap();
        let target = to.join(entry.file_name());
        if entry.file_type().unwrap().is_dir() {
            copy_dir(&entry.path(), &target);
        } else {
            std::fs::copy(entry.path(), target).unwrap();
        }
    }
}

/// The step count in a summary.json.
fn steps(path: &std::path::Path) -> u64 {
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    v["steps"].as_u64().unwrap()
}

#[test]
fn a_run_resumed_in_stage_two_keeps_the_load() {
    // Checkpoints every 0.05 s, all kept, so one falls inside stage 2.
    let text = scenario().replace(
        "output: (figures: false),",
        "output: (figures: false),\n    checkpoint: (interval: \"0.05 s\", keep: 100000),",
    );
    assert!(text.contains("checkpoint:"), "the test scenario changed");
    let (dir, path) = fresh_dir_with("hydrostatic-resume", &text);
    let runner = sabo_runner::Runner::new().with_load(Hydrostatic);
    let (straight, resumed) = (dir.join("straight"), dir.join("resumed"));
    run(&runner, path, straight.clone());
    // The newest checkpoint at or before the middle of stage 2 (and after
    // its start, when the load is switched on): as if the run had been
    // killed there.
    let stage1_end = steps(&straight.join("stage-1-fill/summary.json"));
    let end = steps(&straight.join("summary.json"));
    let middle = (stage1_end + end) / 2;
    copy_dir(&straight, &resumed);
    let mut kept = None;
    for (step, p) in sabo_runner::checkpoint_files::list(&resumed).unwrap() {
        if step > middle {
            std::fs::remove_file(&p).unwrap();
        } else if step > stage1_end {
            kept = kept.max(Some(step));
        }
    }
    assert!(
        kept.is_some(),
        "no checkpoint inside stage 2 (steps {stage1_end}..{middle})"
    );
    std::fs::remove_file(resumed.join("summary.json")).unwrap();
    let resume = sabo_runner::cli::ResumeArgs {
        dir: resumed.clone(),
        threads: Some(1),
        no_progress: true,
    };
    sabo_runner::resume::resume_with(&resume, runner.loads()).unwrap_or_else(|e| panic!("{e}"));
    // Without the load's checkpoint part the resumed world has no
    // hydrostatic load (it was switched on before the checkpoint), the
    // fill moves differently and the final particles differ.
    for file in ["particles.csv", "wall_contacts.csv"] {
        assert!(
            std::fs::read(straight.join(file)).unwrap() == std::fs::read(resumed.join(file)).unwrap(),
            "{file} differs after resuming from step {kept:?}"
        );
    }
}

/// A user's surcharge as docs/writing-a-system.md writes it (kind
/// `top_layer`): a uniform pressure `q` on the fill top, its total `q B t`
/// shared equally by the particles of the top layer at the switch-on
/// (their centres within one radius of the highest centre), each pushed
/// down at its centre. Its entity is spawned with `spawn_load`, and its
/// `LoadRecord.force_n` is written each step: that is how the analysis
/// learns of it. (The core's own `Surcharge(..)` loads the exposed
/// particles column by column instead.)
mod surcharge {
    use bevy_ecs::prelude::*;
    use sabo_core::{
        BoundaryLoads, CoreLoads, DVec2, Force, LoadRecord, ParticleIndex, Pose, SaboPlugin, Shape, Simulation,
    };
    use sabo_scenario::checks::Checks;
    use sabo_scenario::loads::{CheckContext, LoadContext, LoadPlugin};
    use sabo_scenario::units::Pressure;

    /// The surcharge's settings: the loaded particles (sorted) and each
    /// one's force.
    #[derive(Component, Clone, Debug, serde::Serialize, serde::Deserialize)]
    pub struct TopLayer {
        pub particles: Vec<u32>,
        pub force_each: DVec2,
        pub pressure_pa: f64,
    }

    /// Adds each loaded particle's force and records the total.
    pub fn apply_surcharge(
        mut loads: Query<(&TopLayer, &mut LoadRecord)>,
        mut particles: Query<(&ParticleIndex, &mut Force)>,
    ) {
        for (load, mut record) in &mut loads {
            let mut total = LoadRecord {
                pressure_pa: load.pressure_pa,
                ..LoadRecord::default()
            };
            for (i, mut force) in &mut particles {
                if load.particles.binary_search(&i.0).is_ok() {
                    force.bypass_change_detection().force += load.force_each;
                    total.force_n += load.force_each;
                    total.particles += 1;
                }
            }
            *record.bypass_change_detection() = total;
        }
    }

    /// The parameters: `params: (pressure: "3.5 kPa")`.
    #[derive(Clone, serde::Deserialize)]
    #[serde(deny_unknown_fields)]
    pub struct Params {
        pressure: Pressure,
    }

    /// The load kind.
    pub struct TopLayerLoad;

    impl SaboPlugin for TopLayerLoad {
        fn build(&self, sim: &mut Simulation) {
            sim.add_systems(apply_surcharge.in_set(BoundaryLoads).after(CoreLoads));
            sim.add_load_checkpoint::<TopLayer>("top_layer");
        }
    }

    impl LoadPlugin for TopLayerLoad {
        type Params = Params;

        fn kind(&self) -> &'static str {
            "top_layer"
        }

        fn check(&self, p: &Params, ctx: &CheckContext, c: &mut Checks) {
            c.non_negative("pressure", p.pressure);
            if ctx.scenario.frame.rectangle.is_none() {
                c.push(
                    "",
                    "needs a rectangle frame; allowed: a scenario with `frame: (rectangle: ..)`",
                );
            }
        }

        fn switch_on(&self, p: &Params, ctx: &LoadContext, sim: &mut Simulation) -> Result<(), String> {
            let rect = ctx.scenario.frame.rectangle.as_ref().ok_or("a rectangle frame")?;
            let (width, t) = (rect.width.si(), ctx.thickness());
            let world = sim.world_mut();
            let bodies: Vec<(u32, f64, f64)> = world
                .query::<(&ParticleIndex, &Pose, &Shape)>()
                .iter(world)
                .map(|(i, pose, shape)| (i.0, pose.position.y, shape.b))
                .collect();
            let top = bodies.iter().map(|b| b.1).fold(f64::NEG_INFINITY, f64::max);
            let mut particles: Vec<u32> = bodies.iter().filter(|b| b.1 > top - b.2).map(|b| b.0).collect();
            particles.sort_unstable();
            let force_each = DVec2::new(0.0, -p.pressure.si() * width * t / particles.len() as f64);
            let load = TopLayer {
                particles,
                force_each,
                pressure_pa: p.pressure.si(),
            };
            sim.spawn_load("top_layer", ctx.label, load);
            Ok(())
        }
    }
}

/// The surcharge enters the balance: the walls carry the weight and the
/// surcharge, so the walls-only check reads the surcharge as an error of
/// `q B t / W` (some +26 % here), while the balance with the loads closes
/// to 1e-3 of the weight (the rest criterion bounds the particles'
/// unbalanced force by 1e-4 of it). The analysis takes the load as `q`
/// on the fill top.
#[test]
fn a_user_surcharge_closes_the_balance_with_the_loads() {
    let text = include_str!("../../sabo-runner/tests/it/data/staged-box.ron").replace(
        "STAGE2",
        r#"(name: "surcharge", loads: [Custom(name: "top_layer", params: (pressure: "3.5 kPa"))])"#,
    );
    let (dir, path) = fresh_dir_with("surcharge", &text);
    let runner = sabo_runner::Runner::new().with_load(surcharge::TopLayerLoad);
    let s = run(&runner, path, dir.join("out"));
    let load = &s.loads[0];
    assert_eq!(load.kind, "top_layer");
    // q B t with B = 0.6 m, t = 1 m, to the round-off of the shares' sum.
    let applied = 3500.0 * 0.6;
    assert!((load.force_y_n + applied).abs() <= 1e-9 * applied, "{load:?}");
    assert!(
        s.stages
            .iter()
            .all(|st| st.end_reason == sabo_runner::output::EndReason::Rest)
    );
    let w = s.weight_n;
    // Before: the walls alone.
    let walls_only = s.conservation.vertical_wall_load_minus_weight_over_weight;
    assert!(
        (walls_only - applied / w).abs() <= 1e-3,
        "walls-only check {walls_only}, surcharge / W {}",
        applied / w
    );
    assert!(walls_only > 0.2, "the walls-only check reads unbalanced: {walls_only}");
    // Now: with the loads.
    assert!(s.balance.y_over_weight.abs() <= 1e-3, "{:?}", s.balance);
    assert!(s.balance.x_over_weight.abs() <= 1e-3, "{:?}", s.balance);
    assert!(s.balance.over_applied <= 1e-3, "{:?}", s.balance);
    assert!(
        (s.fill.surcharge_pa - 3500.0).abs() <= 1e-9 * 3500.0,
        "{}",
        s.fill.surcharge_pa
    );
}

/// The example's system is ordered after the core's loads: bevy's
/// ambiguity detection finds no unordered pair in a world with it (the
/// order rule of `sabo_core::BoundaryLoads`).
#[test]
fn the_example_load_is_ordered_after_the_core_loads() {
    let mut sim = sabo_core::Simulation::new(
        sabo_core::SimulationConfig::default(),
        vec![sabo_core::Material::paper_fill()],
    );
    sim.add_plugin(Hydrostatic);
    sim.check_system_order().unwrap_or_else(|e| panic!("{e}"));
}
