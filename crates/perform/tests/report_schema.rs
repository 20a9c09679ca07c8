//! The report's JSON Schema (issue 11): generated from the types, committed, and met by
//! every fixture's report.
//!
//! The validator below implements the keywords schemars emits and fails on any other, so
//! a schema it cannot check is an error rather than a pass.

use crate::fixture;
use perform::{RunOptions, Scenario, run};
use serde_json::{Map, Value};

const SCHEMA_FILE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/report.schema.json");

/// The committed schema is the generated one. Regenerate with
/// `PERFORM_UPDATE_SCHEMA=1 cargo test -p perform report_schema`.
#[test]
fn committed_schema_is_current() {
    let generated = serde_json::to_string_pretty(&perform::report::schema()).unwrap() + "\n";
    if std::env::var_os("PERFORM_UPDATE_SCHEMA").is_some() {
        std::fs::write(SCHEMA_FILE, &generated).unwrap();
    }
    let committed = std::fs::read_to_string(SCHEMA_FILE).unwrap_or_default();
    assert!(
        committed == generated,
        "crates/perform/report.schema.json is stale; regenerate it with \
         PERFORM_UPDATE_SCHEMA=1 cargo test -p perform report_schema"
    );
}

fn schema() -> Value {
    serde_json::from_str(&std::fs::read_to_string(SCHEMA_FILE).unwrap()).unwrap()
}

/// Every case study's report, full and fast, validates against the committed schema.
#[test]
fn every_fixture_report_validates() {
    let schema = schema();
    for n in 1..=6 {
        let path = fixture(&format!("case-study-{n}.toml"));
        let scenario = Scenario::load(&path).unwrap();
        for fast in [true, false] {
            let set = run(&scenario, &RunOptions { seed: None, fast }).unwrap();
            let report = serde_json::to_value(&set).unwrap();
            let errors = validate(&schema, &schema, &report, "$");
            assert!(
                errors.is_empty(),
                "{} (fast {fast}): {errors:#?}",
                path.display()
            );
        }
    }
}

/// The validator rejects what the schema forbids: a sanity check that it is not vacuous.
#[test]
fn validator_rejects_a_broken_report() {
    let schema = schema();
    let scenario = Scenario::load(fixture("case-study-1.toml")).unwrap();
    let set = run(
        &scenario,
        &RunOptions {
            seed: None,
            fast: true,
        },
    )
    .unwrap();
    let good = serde_json::to_value(&set).unwrap();
    assert!(validate(&schema, &schema, &good, "$").is_empty());
    let broken = |edit: &dyn Fn(&mut Value)| {
        let mut v = good.clone();
        edit(&mut v);
        validate(&schema, &schema, &v, "$")
    };
    // A missing required field, a wrong type, an unknown status, an unknown key.
    assert!(!broken(&|v| drop(v.as_object_mut().unwrap().remove("runs"))).is_empty());
    assert!(!broken(&|v| v["seed"] = Value::from("one")).is_empty());
    assert!(!broken(&|v| v["runs"][0]["status"] = Value::from("maybe")).is_empty());
    assert!(!broken(&|v| v["runs"][0]["tasks"][0]["extra"] = Value::from(1)).is_empty());
    assert!(!broken(&|v| v["seed"] = Value::from(-1)).is_empty());
}

fn resolve<'a>(root: &'a Value, reference: &str) -> &'a Value {
    let name = reference
        .strip_prefix("#/$defs/")
        .unwrap_or_else(|| panic!("unsupported $ref {reference}"));
    &root["$defs"][name]
}

fn type_matches(t: &str, v: &Value) -> bool {
    match t {
        "object" => v.is_object(),
        "array" => v.is_array(),
        "string" => v.is_string(),
        "boolean" => v.is_boolean(),
        "null" => v.is_null(),
        "number" => v.is_number(),
        "integer" => v.is_i64() || v.is_u64(),
        other => panic!("unsupported type {other}"),
    }
}

/// Every violation of `schema` by `v` (at `at`), as messages.
fn validate(root: &Value, schema: &Value, v: &Value, at: &str) -> Vec<String> {
    let mut errors = Vec::new();
    let Some(obj) = schema.as_object() else {
        if schema == &Value::Bool(false) {
            errors.push(format!("{at}: no value is allowed here"));
        }
        return errors;
    };
    for (key, spec) in obj {
        match key.as_str() {
            "$schema" | "title" | "description" | "$defs" => {}
            "$ref" => errors.extend(validate(root, resolve(root, spec.as_str().unwrap()), v, at)),
            "type" => {
                let ok = match spec {
                    Value::String(t) => type_matches(t, v),
                    Value::Array(ts) => ts.iter().any(|t| type_matches(t.as_str().unwrap(), v)),
                    _ => panic!("bad type {spec}"),
                };
                if !ok {
                    errors.push(format!("{at}: {v} is not of type {spec}"));
                }
            }
            "properties" => {
                if let Some(o) = v.as_object() {
                    for (name, sub) in spec.as_object().unwrap() {
                        if let Some(x) = o.get(name) {
                            errors.extend(validate(root, sub, x, &format!("{at}.{name}")));
                        }
                    }
                }
            }
            "required" => {
                if let Some(o) = v.as_object() {
                    for name in spec.as_array().unwrap() {
                        if !o.contains_key(name.as_str().unwrap()) {
                            errors.push(format!("{at}: missing {name}"));
                        }
                    }
                }
            }
            "additionalProperties" => {
                if let Some(o) = v.as_object() {
                    let known: Map<String, Value> = obj
                        .get("properties")
                        .and_then(Value::as_object)
                        .cloned()
                        .unwrap_or_default();
                    for (name, x) in o {
                        if !known.contains_key(name) {
                            errors.extend(validate(root, spec, x, &format!("{at}.{name}")));
                        }
                    }
                }
            }
            "items" => {
                if let Some(a) = v.as_array() {
                    for (i, x) in a.iter().enumerate() {
                        errors.extend(validate(root, spec, x, &format!("{at}[{i}]")));
                    }
                }
            }
            "minItems" | "maxItems" => {
                if let Some(a) = v.as_array() {
                    let n = spec.as_u64().unwrap() as usize;
                    let ok = if key == "minItems" {
                        a.len() >= n
                    } else {
                        a.len() <= n
                    };
                    if !ok {
                        errors.push(format!("{at}: {} items breaks {key} {n}", a.len()));
                    }
                }
            }
            "minimum" => {
                if let Some(x) = v.as_f64()
                    && x < spec.as_f64().unwrap()
                {
                    errors.push(format!("{at}: {x} is below the minimum {spec}"));
                }
            }
            "format" => errors.extend(check_format(spec.as_str().unwrap(), v, at)),
            "const" => {
                if v != spec {
                    errors.push(format!("{at}: {v} is not {spec}"));
                }
            }
            "anyOf" | "oneOf" => {
                let passing = spec
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|s| validate(root, s, v, at).is_empty())
                    .count();
                let ok = if key == "anyOf" {
                    passing >= 1
                } else {
                    passing == 1
                };
                if !ok {
                    errors.push(format!("{at}: {v} matches {passing} of the {key} schemas"));
                }
            }
            other => panic!("the test validator does not implement {other:?}: extend it"),
        }
    }
    errors
}

fn check_format(format: &str, v: &Value, at: &str) -> Vec<String> {
    let ok = match format {
        "double" | "float" => v.as_f64().is_some_and(f64::is_finite) || !v.is_number(),
        "uint" | "uint8" | "uint16" | "uint32" | "uint64" => v.is_u64() || !v.is_number(),
        "int" | "int32" | "int64" => v.is_i64() || v.is_u64() || !v.is_number(),
        other => panic!("unsupported format {other}"),
    };
    if ok {
        Vec::new()
    } else {
        vec![format!("{at}: {v} is not a {format}")]
    }
}

/// Output files appear complete or not at all: a failed write leaves neither the file nor
/// its temporary behind; a good one leaves only the file.
#[test]
fn report_files_are_written_atomically() {
    let dir = std::env::temp_dir().join(format!("perform-atomic-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("report.json");
    let failed = perform::report::write_atomically(&path, |tmp| {
        std::fs::write(tmp, "{ half")?;
        Err(std::io::Error::other("disk full"))
    });
    assert!(failed.is_err());
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    perform::report::write_atomically(&path, |tmp| std::fs::write(tmp, "{}")).unwrap();
    let names: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(names, ["report.json"]);
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "{}");
    // A second write replaces the first whole.
    perform::report::write_atomically(&path, |tmp| std::fs::write(tmp, "[]")).unwrap();
    assert_eq!(std::fs::read_to_string(&path).unwrap(), "[]");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).unwrap();
}
