//! Validating summaries against the JSON Schemas of docs/schemas/ with a
//! real validator (the `jsonschema` crate, draft 2020-12).

use std::path::PathBuf;

use jsonschema::{Registry, Resource};
use serde_json::Value;

const BASE: &str = "https://marmot.invalid/schemas/";

fn schema_file(name: &str) -> Value {
    let path: PathBuf = super::root().join("docs/schemas").join(name);
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Panics with every violation unless `summary` matches the header schema
/// and the schema of its own `kind`.
pub fn assert_matches_schema(summary: &Value) {
    let kind = summary["kind"]
        .as_str()
        .expect("the summary names its kind");
    let mut registry = Registry::new();
    for shared in ["header.schema.json", "word.schema.json"] {
        registry = registry
            .add(
                format!("{BASE}{shared}"),
                Resource::from_contents(schema_file(shared)),
            )
            .expect("a valid URI");
    }
    let registry = registry.prepare().expect("the shared schemas are schemas");
    let schema = schema_file(&format!("{kind}.schema.json"));
    let validator = jsonschema::options()
        .with_draft(jsonschema::Draft::Draft202012)
        .with_registry(&registry)
        .build(&schema)
        .unwrap_or_else(|e| panic!("docs/schemas/{kind}.schema.json: {e}"));
    let errors: Vec<String> = validator
        .iter_errors(summary)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect();
    assert!(
        errors.is_empty(),
        "the {kind} summary does not match docs/schemas/{kind}.schema.json:\n{}",
        errors.join("\n")
    );
}
