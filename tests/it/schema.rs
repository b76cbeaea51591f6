//! The JSON Schema of the plan record (`schema/evidence-v1.schema.json`): the committed file is
//! what the generator writes, it is a valid draft 2020-12 schema, every record the real
//! `kinoplan plan` writes validates against it (every scenario in maps/scenarios, planned and
//! failing, a problem from flags alone, a polygon-only world), so do library-built records of
//! the outcomes no scenario reaches (control_error, evaluation_error, invalid_input), it rejects
//! records that break the format, and records are byte-identical across runs once the
//! wall-clock fields (`*_ms`) are masked.

#[allow(dead_code)]
#[path = "../../examples/write_schema.rs"]
mod write_schema;

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use crate::common::cli::{code, root, stderr};
use serde_json::{Value, json};

fn committed_schema() -> Value {
    let path = root().join(write_schema::SCHEMA_PATH);
    let text = std::fs::read_to_string(&path)
        .unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
    serde_json::from_str(&text).expect("the committed schema is JSON")
}

fn validator() -> jsonschema::Validator {
    jsonschema::draft202012::new(&committed_schema()).expect("the schema compiles")
}

/// Every validation error of `record`, one line each (empty when it validates).
fn errors(v: &jsonschema::Validator, record: &Value) -> Vec<String> {
    v.iter_errors(record)
        .map(|e| format!("{} at {}", e, e.instance_path()))
        .collect()
}

/// Runs `kinoplan plan ARGS --out FILE` in the repository root; returns the exit code, the
/// record's bytes and stderr.
fn plan_to_file(args: &[&str], out: &Path) -> (i32, Vec<u8>, String) {
    plan_to_file_threads(args, out, None)
}

/// [`plan_to_file`] with `RAYON_NUM_THREADS` set when `threads` is given.
fn plan_to_file_threads(
    args: &[&str],
    out: &Path,
    threads: Option<&str>,
) -> (i32, Vec<u8>, String) {
    let mut cmd = std::process::Command::new(env!("CARGO_BIN_EXE_kinoplan"));
    if let Some(t) = threads {
        cmd.env("RAYON_NUM_THREADS", t);
    }
    let o = cmd
        .arg("plan")
        .args(args)
        .arg("--out")
        .arg(out)
        .current_dir(root())
        .output()
        .expect("the kinoplan binary runs");
    let c = code(&o);
    let bytes = std::fs::read(out)
        .unwrap_or_else(|e| panic!("plan {args:?} wrote no record ({e}): {}", stderr(&o)));
    (c, bytes, stderr(&o))
}

fn scenarios() -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(root().join("maps/scenarios"))
        .expect("maps/scenarios exists")
        .map(|e| e.expect("a directory entry").path())
        .filter(|p| p.extension().is_some_and(|e| e == "toml"))
        .collect();
    files.sort();
    files
}

#[test]
fn committed_schema_is_what_the_generator_writes() {
    let path = root().join(write_schema::SCHEMA_PATH);
    let committed = std::fs::read_to_string(&path).expect("the schema is committed");
    assert!(
        committed == write_schema::evidence_schema_text(),
        "{} is stale: run `cargo run --example write_schema`",
        path.display()
    );
}

#[test]
fn schema_is_a_valid_draft_2020_12_schema_of_the_record() {
    let schema = committed_schema();
    jsonschema::meta::validate(&schema).expect("valid against its meta-schema");
    assert_eq!(
        schema["$schema"],
        "https://json-schema.org/draft/2020-12/schema"
    );
    assert_eq!(schema["title"], "EvidenceRecord");
    assert_eq!(
        schema["properties"]["schema"]["const"],
        kinoplan::evidence::SCHEMA
    );
    // DESIGN §6: the top-level keys, all required (null where absent, never missing).
    let required: BTreeSet<&str> = schema["required"]
        .as_array()
        .expect("required keys")
        .iter()
        .filter_map(Value::as_str)
        .collect();
    let expected: BTreeSet<&str> = [
        "schema",
        "version",
        "status",
        "failure",
        "inputs",
        "config",
        "units",
        "path",
        "trajectory",
        "metrics",
        "stats",
        "check",
    ]
    .into_iter()
    .collect();
    assert_eq!(required, expected);
    // The platform tag and the trajectory's model name agree.
    let tags: BTreeSet<&str> = schema["$defs"]["Platform"]["oneOf"]
        .as_array()
        .expect("Platform is a tagged union")
        .iter()
        .filter_map(|v| v["properties"]["model"]["const"].as_str())
        .collect();
    let models: BTreeSet<&str> = write_schema::MODEL_NAMES.into_iter().collect();
    assert_eq!(tags, models);
}

#[test]
fn every_record_the_cli_writes_validates() {
    let v = validator();
    let dir = tempfile::tempdir().expect("a temporary directory");
    let mut statuses = BTreeSet::new();
    let mut labels = BTreeSet::new();
    let mut kinds = BTreeSet::new();
    let mut models = BTreeSet::new();
    let mut problems: Vec<(String, Vec<&str>)> = scenarios()
        .iter()
        .map(|p| {
            let rel = p.strip_prefix(root()).expect("under the root");
            (rel.display().to_string(), vec![])
        })
        .collect();
    assert!(problems.len() >= 10, "scenarios found: {}", problems.len());
    // A problem given by flags alone (no scenario file, no TPCAP case).
    problems.push((
        String::new(),
        vec![
            "--map",
            "maps/office-warehouse.yaml",
            "--robot",
            "maps/robots/turtlebot3-burger.toml",
            "--start",
            "1,10,0",
            "--goal",
            "3,10,1.5",
        ],
    ));
    // A polygon-only world (no grid: the map's cell fields are null, obstacles_m is not empty).
    let polygon_world = dir.path().join("polygon-world.toml");
    let robot = root().join("maps/robots/small-ackermann.toml");
    std::fs::write(
        &polygon_world,
        format!(
            "robot = {robot:?}\nbounds_m = [0, 0, 12, 8]\nstart = [2, 2, 0]\n\
             goal = [10, 6, 0]\n[[obstacles]]\npolygon_m = [[5, 0], [7, 0], [7, 4], [5, 4]]\n",
            robot = robot.display().to_string()
        ),
    )
    .expect("the scenario is written");
    problems.push((polygon_world.display().to_string(), vec![]));
    let mut grid_free = false;
    for (i, (scenario, flags)) in problems.iter().enumerate() {
        let mut args: Vec<&str> = Vec::new();
        if !scenario.is_empty() {
            args.push(scenario);
        }
        args.extend(flags.iter().copied());
        let out = dir.path().join(format!("record-{i}.json"));
        let (c, bytes, err) = plan_to_file(&args, &out);
        let record: Value = serde_json::from_slice(&bytes)
            .unwrap_or_else(|e| panic!("plan {args:?}: the record is not JSON: {e}"));
        let problems = errors(&v, &record);
        assert!(
            problems.is_empty(),
            "plan {args:?}: the record does not follow the schema:\n{}",
            problems.join("\n")
        );
        let status = record["status"].as_str().expect("a status").to_string();
        assert_eq!(
            c,
            if status == "planned" { 0 } else { 1 },
            "plan {args:?} ({status}): {err}"
        );
        if let Some(label) = record["failure"]["label"].as_str() {
            labels.insert(label.to_string());
            kinds.insert(
                record["failure"]["kind"]
                    .as_str()
                    .expect("a kind")
                    .to_string(),
            );
        }
        if let Some(m) = record["trajectory"]["model"].as_str() {
            models.insert(m.to_string());
        }
        if record["inputs"]["map"]["width_cells"].is_null() {
            assert!(
                !record["inputs"]["map"]["obstacles_m"][0].is_null(),
                "{args:?}"
            );
            grid_free = true;
        }
        statuses.insert(status);
    }
    assert!(grid_free, "no polygon-only record was validated");
    // The records covered both outcomes, both platforms, and the failures the task names.
    assert!(statuses.contains("planned"), "{statuses:?}");
    assert!(statuses.contains("no_path"), "{statuses:?}");
    assert!(statuses.contains("rejected"), "{statuses:?}");
    assert!(labels.contains("state_error"), "{labels:?}");
    assert!(labels.contains("planning_error"), "{labels:?}");
    assert!(kinds.contains("no_path"), "{kinds:?}");
    assert_eq!(models.len(), 2, "{models:?}");
}

/// A planned record from the CLI, parsed.
fn planned_record() -> Value {
    let dir = tempfile::tempdir().expect("a temporary directory");
    let out = dir.path().join("record.json");
    let (c, bytes, err) = plan_to_file(&["maps/scenarios/office-turtlebot-room.toml"], &out);
    assert_eq!(c, 0, "{err}");
    serde_json::from_slice(&bytes).expect("the record is JSON")
}

#[test]
fn schema_rejects_records_that_break_the_format() {
    let v = validator();
    let good = planned_record();
    assert!(errors(&v, &good).is_empty(), "{:?}", errors(&v, &good));
    type Edit = fn(&mut Value);
    let edits: [(&str, Edit); 9] = [
        ("another schema version", |r| {
            r["schema"] = json!("kinoplan/evidence/v2")
        }),
        ("an unknown status", |r| r["status"] = json!("maybe")),
        ("a missing path", |r| {
            r.as_object_mut().expect("an object").remove("path");
        }),
        ("an unknown motion", |r| {
            r["path"][0]["motion"] = json!("sideways")
        }),
        ("a path sample without kappa_per_m", |r| {
            r["path"][0]
                .as_object_mut()
                .expect("an object")
                .remove("kappa_per_m");
        }),
        ("a text where metres are due", |r| {
            r["metrics"]["length_m"] = json!("12 m")
        }),
        ("a negative expansion count", |r| {
            r["stats"]["expansions"] = json!(-1)
        }),
        ("an unknown robot model", |r| {
            r["inputs"]["robot"]["platform"]["model"] = json!("tank")
        }),
        ("an unknown violation kind", |r| {
            r["check"]["path"]["violations"] = json!([{
                "kind": "too_pretty", "label": "planning_error", "index": 0, "s_m": 0.0,
                "value": 0.0, "limit": 0.0, "unit": "m", "count": 1, "end_index": 0,
                "worst_index": 0, "pose": null, "message": "x"
            }])
        }),
    ];
    for (what, edit) in edits {
        let mut bad = good.clone();
        edit(&mut bad);
        assert!(
            !errors(&v, &bad).is_empty(),
            "the schema accepts a record with {what}"
        );
    }
}

/// `text` with the number after every `"..._ms":` key replaced by `0`.
fn mask_ms(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("_ms\":") {
        let (head, tail) = rest.split_at(at + "_ms\":".len());
        out.push_str(head);
        let value = tail.trim_start();
        out.push_str(&tail[..tail.len() - value.len()]);
        let end = value
            .find(|c: char| !(c.is_ascii_digit() || "+-.eE".contains(c)))
            .unwrap_or(value.len());
        if end > 0 {
            out.push('0');
        }
        rest = &value[end..];
    }
    out.push_str(rest);
    out
}

#[test]
fn masking_touches_only_the_numbers_of_ms_fields() {
    let text = "{\"search_ms\": 12.5e-3,\n \"units\": {\"_ms\": \"millisecond\"}, \"a_m\": 1.25}";
    assert_eq!(
        mask_ms(text),
        "{\"search_ms\": 0,\n \"units\": {\"_ms\": \"millisecond\"}, \"a_m\": 1.25}"
    );
}

#[test]
fn records_are_byte_identical_across_runs_and_threads_apart_from_ms_fields() {
    let dir = tempfile::tempdir().expect("a temporary directory");
    for scenario in [
        "maps/scenarios/narrow-street-three-point-turn.toml",
        "maps/scenarios/office-closet-rotation.toml",
        "maps/scenarios/parking-lot-goal-in-car.toml",
    ] {
        let (a_out, b_out) = (dir.path().join("a.json"), dir.path().join("b.json"));
        // Two runs, on one and on two worker threads.
        let (ca, a, _) = plan_to_file_threads(&[scenario], &a_out, Some("1"));
        let (cb, b, _) = plan_to_file_threads(&[scenario], &b_out, Some("2"));
        assert_eq!(ca, cb, "{scenario}");
        let (a, b) = (
            String::from_utf8(a).expect("UTF-8"),
            String::from_utf8(b).expect("UTF-8"),
        );
        // The timings are there, and they are what the masking removes.
        assert!(a.contains("\"total_ms\": "), "{scenario}");
        let (ma, mb) = (mask_ms(&a), mask_ms(&b));
        assert!(ma.contains("\"total_ms\": 0"), "{scenario}");
        assert!(ma == mb, "{scenario}: the masked records differ");
    }
}

/// Records of the outcomes no scenario produces through the CLI, built with the library: an
/// `evaluation_error` (a tampered plan, so the check carries violations with poses), a
/// `control_error` (no trajectory) and an `invalid_input`.
#[test]
fn library_records_of_every_outcome_validate() {
    use kinoplan::check::{CheckOptions, PathRequest, check_plan};
    use kinoplan::evidence::{PlanStatus, Sources, record_failure, record_plan};
    use kinoplan::planner::{PlanError, Planner, PlannerConfig};
    use kinoplan::problem::Budget;
    use kinoplan::profile::{ProfileError, ProfileOptions, profile_path};
    use kinoplan::scenario::load_scenario;

    let v = validator();
    let s = load_scenario(&root().join("maps/scenarios/parking-lot-perpendicular.toml"))
        .expect("the scenario loads");
    let planner = Planner::new(s.robot.clone(), s.world.clone(), PlannerConfig::default())
        .expect("a planner");
    let mut plan = planner
        .plan(s.start, s.goal, s.goal_tolerance, &Budget::default())
        .expect("a plan");
    let request = PathRequest {
        start: plan.start,
        goal: plan.goal,
        tolerance: s.goal_tolerance,
    };
    // The plan as found, but no velocity profile: a control_error without a trajectory.
    let no_profile = record_plan(
        &planner,
        &Sources::default(),
        &plan,
        s.goal_tolerance,
        Err(ProfileError::InvalidOption {
            field: "jerk_weight",
            value: "-1".to_string(),
            reason: "must be >= 0",
        }),
        check_plan(
            &s.robot,
            planner.checker(),
            &plan.path,
            None,
            Some(&request),
            &CheckOptions::default(),
        ),
    );
    assert!(no_profile.trajectory.is_none() && no_profile.check.is_some());
    // One sample 5 cm sideways: the independent check must reject the plan.
    let k = plan.path.samples.len() / 2;
    let p = &mut plan.path.samples[k].pose;
    p.x -= 0.05 * p.theta.sin();
    p.y += 0.05 * p.theta.cos();
    let trajectory = profile_path(&s.robot, &plan.path, &ProfileOptions::default());
    let tampered = record_plan(
        &planner,
        &Sources::default(),
        &plan,
        s.goal_tolerance,
        trajectory.clone(),
        check_plan(
            &s.robot,
            planner.checker(),
            &plan.path,
            trajectory.as_ref().ok(),
            Some(&request),
            &CheckOptions::default(),
        ),
    );
    let violations = tampered
        .check
        .as_ref()
        .map_or(0, |c| c.path.violations.len());
    assert!(violations > 0, "the tampered plan passes its check");
    let invalid = record_failure(
        &planner,
        &Sources::default(),
        s.start,
        s.goal,
        s.goal_tolerance,
        &PlanError::InvalidConfig {
            field: "heading_bins",
            value: "0".to_string(),
            reason: "must be at least 4",
        },
    );
    assert_eq!(invalid.status, PlanStatus::InvalidInput);
    let mut labels = BTreeSet::new();
    for record in [tampered, no_profile, invalid] {
        let value = serde_json::to_value(&record).expect("the record serialises");
        let problems = errors(&v, &value);
        assert!(
            problems.is_empty(),
            "{:?}: the record does not follow the schema:\n{}",
            record.failure,
            problems.join("\n")
        );
        labels.insert(record.failure.expect("a failure").label.name().to_string());
    }
    let expected: BTreeSet<String> = ["control_error", "evaluation_error", "invalid_input"]
        .map(String::from)
        .into_iter()
        .collect();
    assert_eq!(labels, expected);
}
