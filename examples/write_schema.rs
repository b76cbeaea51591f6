//! Writes the JSON Schema of the plan record (`kinoplan::evidence::EvidenceRecord`, DESIGN §6)
//! to `schema/evidence-v1.schema.json`.
//!
//! ```text
//! cargo run --example write_schema            # regenerate the committed file
//! cargo run --example write_schema -- --check # exit 1 when the committed file is stale
//! cargo run --example write_schema -- --stdout
//! ```
//!
//! The schema is derived by `schemars` (draft 2020-12, serialisation contract: it describes what
//! `serde_json` writes, so `skip_serializing_if` fields are optional and `flatten`, `rename` and
//! `tag` are honoured) from the `JsonSchema` derives next to the `Serialize` derives. Fields that
//! are `&'static str` in Rust derive as plain strings; where the crate fixes their values through
//! a public constant or a closed set, [`evidence_schema`] pins them (`const` / `enum`), so that a
//! record of another schema version, or an unknown robot model, does not validate.
//!
//! `tests/it/schema.rs` regenerates the schema in memory and fails when the committed file differs.

use std::path::PathBuf;
use std::process::ExitCode;

use kinoplan::check::REPORT_SCHEMA;
use kinoplan::evidence::{EvidenceRecord, SCHEMA};
use schemars::generate::SchemaSettings;
use serde_json::{Value, json};

/// Where the schema is committed, relative to the repository root.
pub const SCHEMA_PATH: &str = "schema/evidence-v1.schema.json";

/// The robot model names (`Platform::model_name`, the `model` tag of robot files).
pub const MODEL_NAMES: [&str; 2] = ["diff-drive", "car"];

/// Replaces the schema of property `name` of the definition `def` (or of the root when `def` is
/// `None`), keeping its description. Panics when the property does not exist: the generator
/// must follow the types.
fn pin(schema: &mut Value, def: Option<&str>, name: &str, constraint: Value) {
    let object = match def {
        None => &mut *schema,
        Some(d) => &mut schema["$defs"][d],
    };
    let property = object
        .get_mut("properties")
        .and_then(|p| p.get_mut(name))
        .and_then(Value::as_object_mut)
        .unwrap_or_else(|| panic!("schema: no property {name} in {def:?}"));
    assert_eq!(
        property.get("type"),
        Some(&json!("string")),
        "schema: {def:?}.{name} is expected to be a string"
    );
    property.remove("type");
    if let Value::Object(c) = constraint {
        property.extend(c);
    }
}

/// The JSON Schema (draft 2020-12) of [`EvidenceRecord`] as `serde_json` writes it.
pub fn evidence_schema() -> Value {
    let generator = SchemaSettings::draft2020_12()
        .for_serialize()
        .into_generator();
    let schema = generator.into_root_schema_for::<EvidenceRecord>();
    let mut schema = schema.to_value();
    pin(&mut schema, None, "schema", json!({ "const": SCHEMA }));
    pin(
        &mut schema,
        Some("FeasibilityReport"),
        "schema",
        json!({ "const": REPORT_SCHEMA }),
    );
    for def in ["FeasibilityReport", "Trajectory"] {
        pin(
            &mut schema,
            Some(def),
            "model",
            json!({ "enum": MODEL_NAMES }),
        );
    }
    schema
}

/// The committed text: pretty JSON with a final newline.
pub fn evidence_schema_text() -> String {
    let mut text = serde_json::to_string_pretty(&evidence_schema()).expect("a JSON value");
    text.push('\n');
    text
}

fn main() -> ExitCode {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join(SCHEMA_PATH);
    let text = evidence_schema_text();
    match std::env::args().nth(1).as_deref() {
        None => match std::fs::write(&path, &text) {
            Ok(()) => {
                eprintln!("wrote {}", path.display());
                ExitCode::SUCCESS
            }
            Err(e) => {
                eprintln!("cannot write {}: {e}", path.display());
                ExitCode::from(2)
            }
        },
        Some("--check") => match std::fs::read_to_string(&path) {
            Ok(committed) if committed == text => ExitCode::SUCCESS,
            Ok(_) => {
                eprintln!(
                    "{} is stale: run `cargo run --example write_schema`",
                    path.display()
                );
                ExitCode::from(1)
            }
            Err(e) => {
                eprintln!("cannot read {}: {e}", path.display());
                ExitCode::from(2)
            }
        },
        Some("--stdout") => {
            print!("{text}");
            ExitCode::SUCCESS
        }
        Some(other) => {
            eprintln!("unknown argument {other}: expected --check or --stdout");
            ExitCode::from(2)
        }
    }
}
