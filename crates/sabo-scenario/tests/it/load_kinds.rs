//! The load kinds of a scenario (the one load model of `sabo_scenario::loads`):
//! a core kind named through `Custom` is the same kind as its variant, a
//! program's kind that replaces a core one must read the variant's
//! parameters, and an unknown kind lists the registered ones.

use sabo_core::{SaboPlugin, Simulation};
use sabo_scenario::loads::{LoadContext, LoadPlugin, LoadRegistry};
use sabo_scenario::{LoadOptions, load_str_with};

const EXAMPLE3: &str = include_str!("../../../../scenarios/example3-pattern-b.ron");

/// Example 3 B's stage load as written.
const VARIANT: &str = r#"BackPressure(
                    side: Left,
                    pressure: "10 kPa",
                    band_height: "2 cm",
                    ramp: (time: "1 s", from: WallAtRest("left")),
                ),"#;

/// The same load named by its kind.
const CUSTOM: &str = r#"Custom(name: "back_pressure", params: (
                    side: Left,
                    pressure: "10 kPa",
                    band_height: "2 cm",
                    ramp: (time: "1 s", from: WallAtRest("left")),
                )),"#;

fn with_load(load: &str) -> String {
    let text = EXAMPLE3.replace(VARIANT, load);
    assert_ne!(text, EXAMPLE3, "Example 3 B's load changed: update the test");
    text
}

fn options(registry: LoadRegistry) -> LoadOptions {
    LoadOptions {
        custom_loads: registry,
        ..LoadOptions::default()
    }
}

#[test]
fn a_core_kind_named_through_custom_is_the_variant() {
    let registry = LoadRegistry::new();
    let variant = load_str_with(EXAMPLE3, "variant.ron", &options(registry.clone())).unwrap_or_else(|e| panic!("{e}"));
    let custom =
        load_str_with(&with_load(CUSTOM), "custom.ron", &options(registry.clone())).unwrap_or_else(|e| panic!("{e}"));
    assert_eq!(variant.scenario.stages[1].loads[0].kind(), "back_pressure");
    assert_eq!(custom.scenario.stages[1].loads[0].kind(), "back_pressure");
    // The same check, at the parameter's own place in each form.
    let bad = |text: &str| {
        load_str_with(
            &text.replace("band_height: \"2 cm\"", "band_height: \"0 cm\""),
            "bad.ron",
            &options(registry.clone()),
        )
        .unwrap_err()
        .diagnostics
    };
    let (v, c) = (bad(EXAMPLE3), bad(&with_load(CUSTOM)));
    assert_eq!(v[0].path, "stages[1].loads[0].band_height");
    assert_eq!(c[0].path, "stages[1].loads[0].params.band_height");
    assert_eq!(v[0].message, c[0].message);
    assert!(v[0].position.is_some() && c[0].position.is_some());
}

/// A program's own kind registered under the back pressure's name, with
/// parameters of its own.
struct Other;

impl SaboPlugin for Other {
    fn build(&self, _: &mut Simulation) {}
}

impl LoadPlugin for Other {
    type Params = ();

    fn kind(&self) -> &'static str {
        "back_pressure"
    }

    fn switch_on(&self, _: &(), _: &LoadContext, _: &mut Simulation) -> Result<(), String> {
        Ok(())
    }
}

#[test]
fn a_replaced_core_kind_must_read_its_variants_parameters() {
    let mut registry = LoadRegistry::new();
    registry.register(Other);
    let e = load_str_with(EXAMPLE3, "replaced.ron", &options(registry)).unwrap_err();
    let d = &e.diagnostics[0];
    assert_eq!(d.path, "stages[1].loads[0]");
    assert!(
        d.message.contains("reads other parameters") && d.message.contains("Custom(name: \"back_pressure\""),
        "{e}"
    );
}

#[test]
fn an_unknown_kind_lists_the_registered_ones() {
    let text = with_load(r#"Custom(name: "hydrostatik", params: ()),"#);
    let e = load_str_with(&text, "unknown.ron", &options(LoadRegistry::new())).unwrap_err();
    let d = &e.diagnostics[0];
    assert_eq!(d.path, "stages[1].loads[0].name");
    assert!(
        d.message.contains("no load `hydrostatik`")
            && ["`back_pressure`", "`servo_wall`", "`surcharge`"]
                .iter()
                .all(|k| d.message.contains(k)),
        "{e}"
    );
    assert!(d.position.is_some(), "{e}");
}
