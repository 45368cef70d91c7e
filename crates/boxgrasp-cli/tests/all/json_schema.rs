//! A JSON Schema validator for the keywords our schemas use (schemars' draft 2020-12 output and
//! the moveit_msgs schemas built in `cli_conventions.rs`). The `jsonschema` crate did this at a
//! third of the tests' build time. A keyword it does not know fails the check, so a schema that
//! starts to use one is never half checked.

use serde_json::Value;

/// Annotations: they describe, they do not constrain (`format` too, as in draft 2020-12).
const ANNOTATIONS: [&str; 6] = ["$schema", "title", "description", "default", "format", "examples"];

/// The errors of `value` against `schema`, at most five, each with its JSON pointer.
pub fn errors(schema: &Value, value: &Value) -> Vec<String> {
    let mut out = Vec::new();
    check(schema, schema, value, "", &mut out);
    out.truncate(5);
    out
}

fn check(root: &Value, schema: &Value, value: &Value, at: &str, out: &mut Vec<String>) {
    let rules = match schema {
        Value::Bool(true) => return,
        Value::Bool(false) => return out.push(format!("{at}: nothing is allowed here")),
        Value::Object(rules) => rules,
        _ => return out.push(format!("{at}: the schema is not an object: {schema}")),
    };
    let fail =
        |out: &mut Vec<String>, message: String| out.push(format!("{value} at {at}: {message}"));
    for (keyword, rule) in rules {
        match keyword.as_str() {
            k if ANNOTATIONS.contains(&k) => {}
            "$defs" => {}
            "$ref" => {
                let target = rule
                    .as_str()
                    .and_then(|r| r.strip_prefix('#'))
                    .and_then(|pointer| root.pointer(pointer))
                    .unwrap_or_else(|| panic!("unresolvable $ref {rule}"));
                check(root, target, value, at, out);
                return check_rest(root, rules, value, at, out);
            }
            "type" => {
                let names: Vec<&str> = match rule {
                    Value::Array(names) => names.iter().filter_map(Value::as_str).collect(),
                    other => vec![other.as_str().expect("type names")],
                };
                if !names.iter().any(|&name| has_type(value, name)) {
                    fail(out, format!("is not of type {rule}"));
                }
            }
            "const" if value != rule => fail(out, format!("is not {rule}")),
            "enum" if !rule.as_array().expect("enum list").contains(value) => {
                fail(out, format!("is not one of {rule}"))
            }
            "minimum" | "maximum" => {
                if let (Some(v), Some(bound)) = (value.as_f64(), rule.as_f64()) {
                    let below = if keyword == "minimum" { v < bound } else { v > bound };
                    if below {
                        fail(out, format!("is past the {keyword} {bound}"));
                    }
                }
            }
            "minItems" | "maxItems" => {
                if let (Some(items), Some(bound)) = (value.as_array(), rule.as_u64()) {
                    let n = items.len() as u64;
                    if (keyword == "minItems" && n < bound) || (keyword == "maxItems" && n > bound)
                    {
                        fail(out, format!("has {n} items, {keyword} {bound}"));
                    }
                }
            }
            "required" => {
                if let Some(object) = value.as_object() {
                    for name in rule.as_array().expect("required names") {
                        let name = name.as_str().expect("a property name");
                        if !object.contains_key(name) {
                            fail(out, format!("lacks the required property {name:?}"));
                        }
                    }
                }
            }
            "anyOf" | "oneOf" | "allOf" => {
                let passing = rule
                    .as_array()
                    .expect("a list of schemas")
                    .iter()
                    .filter(|s| {
                        let mut inner = Vec::new();
                        check(root, s, value, at, &mut inner);
                        inner.is_empty()
                    })
                    .count();
                let n = rule.as_array().map_or(0, Vec::len);
                let ok = match keyword.as_str() {
                    "anyOf" => passing > 0,
                    "oneOf" => passing == 1,
                    _ => passing == n,
                };
                if !ok {
                    fail(out, format!("passes {passing} of the {n} schemas of {keyword}"));
                }
            }
            "items" => {
                for (i, item) in value.as_array().into_iter().flatten().enumerate() {
                    check(root, rule, item, &format!("{at}/{i}"), out);
                }
            }
            "properties" => {
                let Some(object) = value.as_object() else { continue };
                for (name, schema) in rule.as_object().expect("properties") {
                    if let Some(v) = object.get(name) {
                        check(root, schema, v, &format!("{at}/{name}"), out);
                    }
                }
            }
            "additionalProperties" => {
                let Some(object) = value.as_object() else { continue };
                let known = rules.get("properties").and_then(Value::as_object);
                for (name, v) in object {
                    if !known.is_some_and(|k| k.contains_key(name)) {
                        check(root, rule, v, &format!("{at}/{name}"), out);
                    }
                }
            }
            "const" | "enum" => {}
            other => panic!("the schema uses {other:?}, which this validator does not check"),
        }
    }
}

/// The keywords beside a `$ref` (draft 2020-12 applies both).
fn check_rest(
    root: &Value,
    rules: &serde_json::Map<String, Value>,
    value: &Value,
    at: &str,
    out: &mut Vec<String>,
) {
    let rest: serde_json::Map<String, Value> =
        rules.iter().filter(|(k, _)| *k != "$ref").map(|(k, v)| (k.clone(), v.clone())).collect();
    check(root, &Value::Object(rest), value, at, out);
}

fn has_type(value: &Value, name: &str) -> bool {
    match name {
        "null" => value.is_null(),
        "boolean" => value.is_boolean(),
        "object" => value.is_object(),
        "array" => value.is_array(),
        "string" => value.is_string(),
        "number" => value.is_number(),
        "integer" => {
            value.is_i64() || value.is_u64() || value.as_f64().is_some_and(|v| v.fract() == 0.0)
        }
        other => panic!("unknown JSON type {other:?}"),
    }
}

#[test]
fn the_validator_finds_what_is_wrong() {
    let schema = serde_json::json!({
        "$defs": { "Point": {
            "type": "object",
            "properties": { "x": { "type": "number", "minimum": 0 } },
            "required": ["x"],
            "additionalProperties": false,
        } },
        "type": "object",
        "properties": {
            "version": { "const": 2 },
            "points": { "type": "array", "items": { "$ref": "#/$defs/Point" }, "maxItems": 2 },
            "kind": { "oneOf": [{ "const": "a" }, { "const": "b" }] },
            "note": { "type": ["string", "null"] },
        },
        "required": ["version", "points"],
    });
    let good =
        serde_json::json!({ "version": 2, "points": [{ "x": 1.5 }], "kind": "a", "note": null });
    assert_eq!(errors(&schema, &good), Vec::<String>::new());
    for (bad, says) in [
        (serde_json::json!({ "version": 3, "points": [] }), "is not 2"),
        (serde_json::json!({ "version": 2 }), "required property \"points\""),
        (serde_json::json!({ "version": 2, "points": [{ "x": -1 }] }), "minimum"),
        (serde_json::json!({ "version": 2, "points": [{ "x": 1, "y": 2 }] }), "nothing is allowed"),
        (serde_json::json!({ "version": 2, "points": [{}, {}, {}] }), "maxItems"),
        (serde_json::json!({ "version": 2, "points": [], "kind": "c" }), "0 of the 2"),
        (serde_json::json!({ "version": 2, "points": [], "note": 1 }), "not of type"),
    ] {
        let found = errors(&schema, &bad);
        assert!(found.iter().any(|e| e.contains(says)), "{bad}: {found:?} lacks {says:?}");
    }
}
