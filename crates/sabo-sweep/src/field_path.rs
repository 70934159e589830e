//! A scenario field by its path (`material.friction`,
//! `fill[0].grain.aspect_ratio`, `loads[0].pressure`), set in the field
//! tree of a parsed scenario.
//!
//! The tree is the scenario's serde data model as a
//! [`serde_json::Value`], not a `ron::Value`: RON's value type drops
//! struct and enum variant names (`Lattice(..)`, `EqualArea(..)`), which
//! the scenario needs back. An enum variant is an object of one key, the
//! variant's name; a path steps through it without naming it
//! (`fill[0].grain.aspect_ratio` reaches into `Lattice` and `EqualArea`),
//! and may name it to replace the variant's value (`fill[0].angle.Fixed`).

use serde_json::Value;

/// One step of a path.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Segment {
    /// A field of a struct.
    Field(String),
    /// An element of a list.
    Index(usize),
}

/// Parses `a.b[0].c` into its segments.
pub fn parse(path: &str) -> Result<Vec<Segment>, String> {
    let bad = |why: &str| {
        format!(
            "the field path `{path}` {why}; allowed: field names joined by `.`, list elements as `[i]`, e.g. \
             `fill[0].grain.aspect_ratio`"
        )
    };
    let mut out = Vec::new();
    for part in path.split('.') {
        let (name, indices) = match part.split_once('[') {
            Some((n, r)) => (n, Some(r)),
            None => (part, None),
        };
        if name.is_empty() && (out.is_empty() || indices.is_none()) {
            return Err(bad("has an empty field name"));
        }
        if !name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_') {
            return Err(bad(&format!("has the field name `{name}`")));
        }
        if !name.is_empty() {
            out.push(Segment::Field(name.to_string()));
        }
        let Some(mut rest) = indices else {
            continue;
        };
        loop {
            let (index, after) = rest.split_once(']').ok_or_else(|| bad("has a `[` without `]`"))?;
            let i = index
                .parse::<usize>()
                .map_err(|_| bad(&format!("has the index `[{index}]`")))?;
            out.push(Segment::Index(i));
            if after.is_empty() {
                break;
            }
            rest = after.strip_prefix('[').ok_or_else(|| bad("has text after `]`"))?;
        }
    }
    Ok(out)
}

/// Whether `key` names an enum variant (serde's variant names here start
/// with a capital letter; field names are snake case).
fn is_variant(key: &str) -> bool {
    key.starts_with(|c: char| c.is_ascii_uppercase())
}

/// Whether `v` is an enum variant wrapper `{"Variant": inner}` to step
/// through: one key, a variant name, and (for a field step) not `field`.
fn steps_through(v: &Value, field: Option<&str>) -> bool {
    match v {
        Value::Object(m) => m.len() == 1 && m.keys().all(|k| is_variant(k) && Some(k.as_str()) != field),
        _ => false,
    }
}

/// The inner value of the variant wrapper `v` (see [`steps_through`]).
fn inner(v: &mut Value) -> Option<&mut Value> {
    match v {
        Value::Object(m) => m.values_mut().next(),
        _ => None,
    }
}

/// Sets the field at `path` of `tree` to `value`. A missing last field of
/// a struct is added (the scenario's own checks then say whether it
/// exists); anything else missing is an error naming where the path
/// stops and what is there.
pub fn set(tree: &mut Value, path: &str, value: Value) -> Result<(), String> {
    let segments = parse(path)?;
    let mut here = tree;
    let mut walked = String::new();
    for (k, seg) in segments.iter().enumerate() {
        let last = k + 1 == segments.len();
        here = step(here, seg, last, path, &walked)?;
        match seg {
            Segment::Field(f) if walked.is_empty() => walked.push_str(f),
            Segment::Field(f) => {
                walked.push('.');
                walked.push_str(f);
            }
            Segment::Index(i) => walked.push_str(&format!("[{i}]")),
        }
    }
    *here = value;
    Ok(())
}

/// One step of [`set`] from `here` (at `walked`).
fn step<'a>(here: &'a mut Value, seg: &Segment, last: bool, path: &str, walked: &str) -> Result<&'a mut Value, String> {
    let at = if walked.is_empty() {
        "the scenario".to_string()
    } else {
        format!("`{walked}`")
    };
    match seg {
        Segment::Field(f) => {
            // Through enum variants that do not have the field themselves.
            let mut here = here;
            while steps_through(here, Some(f)) {
                here = inner(here).ok_or_else(|| format!("`{path}`: {at} is an empty variant"))?;
            }
            match here {
                Value::Object(m) => {
                    if !m.contains_key(f.as_str()) && !last {
                        let fields: Vec<&str> = m.keys().map(String::as_str).collect();
                        return Err(format!(
                            "`{path}`: {at} has no field `{f}`; allowed: one of {}",
                            fields.join(", ")
                        ));
                    }
                    Ok(m.entry(f.clone()).or_insert(Value::Null))
                }
                other => Err(format!(
                    "`{path}`: {at} is {}, not a struct with the field `{f}`",
                    kind(other)
                )),
            }
        }
        Segment::Index(i) => {
            let mut here = here;
            while steps_through(here, None) {
                here = inner(here).ok_or_else(|| format!("`{path}`: {at} is an empty variant"))?;
            }
            match here {
                Value::Array(items) => {
                    let n = items.len();
                    items.get_mut(*i).ok_or_else(|| {
                        format!(
                            "`{path}`: {at} has {n} element(s); allowed: an index from 0 to {}",
                            n.max(1) - 1
                        )
                    })
                }
                other => Err(format!("`{path}`: {at} is {}, not a list", kind(other))),
            }
        }
    }
}

/// What a value is, in words.
fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "empty (none)",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "a struct",
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn paths_parse() {
        use Segment::*;
        assert_eq!(
            parse("fill[0].grain.aspect_ratio").unwrap(),
            vec![
                Field("fill".into()),
                Index(0),
                Field("grain".into()),
                Field("aspect_ratio".into())
            ]
        );
        assert_eq!(parse("a[1][2]").unwrap(), vec![Field("a".into()), Index(1), Index(2)]);
        for bad in ["", "a..b", "a[x]", "a[1", "a[1]b", "a-b", ".a"] {
            assert!(parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn set_steps_through_variants() {
        let mut t = json!({"fill": [{"Lattice": {"grain": {"EqualArea": {"radius": "7 cm", "aspect_ratio": 2.0}},
                           "angle": {"Fixed": "0 deg"}}}], "seed": 1});
        set(&mut t, "fill[0].grain.aspect_ratio", json!(3.0)).unwrap();
        set(&mut t, "fill[0].angle.Fixed", json!("90 deg")).unwrap();
        set(&mut t, "seed", json!(7)).unwrap();
        assert_eq!(
            t["fill"][0]["Lattice"]["grain"]["EqualArea"]["aspect_ratio"],
            json!(3.0)
        );
        assert_eq!(t["fill"][0]["Lattice"]["angle"]["Fixed"], json!("90 deg"));
        assert_eq!(t["seed"], json!(7));
        // Replacing the variant as a whole.
        set(&mut t, "fill[0].angle", json!("Random")).unwrap();
        assert_eq!(t["fill"][0]["Lattice"]["angle"], json!("Random"));
    }

    #[test]
    fn missing_places_are_named() {
        let mut t = json!({"material": {"friction": 0.5}, "fill": [{"Lattice": {}}]});
        let e = set(&mut t, "matrial.friction", json!(1)).unwrap_err();
        assert!(e.contains("no field `matrial`") && e.contains("material"), "{e}");
        let e = set(&mut t, "fill[3].seed", json!(1)).unwrap_err();
        assert!(e.contains("1 element(s)") && e.contains("0 to 0"), "{e}");
        let e = set(&mut t, "material.friction.x", json!(1)).unwrap_err();
        assert!(e.contains("`material.friction` is a number"), "{e}");
    }
}
