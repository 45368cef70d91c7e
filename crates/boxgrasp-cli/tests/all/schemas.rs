//! The JSON Schemas of the output files (issue 13): the committed `docs/schema/*.schema.json` are
//! the ones generated from the types (`BOXGRASP_BLESS=1` rewrites them), and every JSON file the
//! CLI writes validates against its schema. A file of an unknown `schema_version` is refused.

use crate::scratch::scratch_dir;
use std::path::{Path, PathBuf};
use std::process::Command;

fn boxgrasp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("runs")
}

fn run(args: &[&str]) {
    let o = boxgrasp(args);
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
}

fn temp(name: &str) -> PathBuf {
    let dir = scratch_dir("schema-test");
    dir.join(name)
}

fn schema_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../docs/schema")
}

fn schema_path(name: &str) -> PathBuf {
    schema_dir().join(format!("{name}.schema.json"))
}

fn pretty(value: &serde_json::Value) -> String {
    serde_json::to_string_pretty(value).unwrap() + "\n"
}

#[test]
fn the_committed_schemas_are_the_ones_generated_from_the_types() {
    let schemas = boxgrasp::output::schemas();
    let bless = std::env::var_os("BOXGRASP_BLESS").is_some_and(|v| v == "1");
    if bless {
        std::fs::create_dir_all(schema_dir()).unwrap();
    }
    let mut stale = Vec::new();
    for (name, schema) in &schemas {
        let path = schema_path(name);
        let generated = pretty(schema);
        if bless {
            std::fs::write(&path, &generated).unwrap();
        } else if std::fs::read_to_string(&path).ok().as_deref() != Some(&generated) {
            stale.push(path.display().to_string());
        }
    }
    assert!(
        stale.is_empty(),
        "{stale:?} differ from the schemas of the types: run `BOXGRASP_BLESS=1 cargo test \
         --release -p boxgrasp-cli --test all schemas::` and commit docs/schema/"
    );
    // No schema of a file that is gone.
    let mut committed: Vec<String> = std::fs::read_dir(schema_dir())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    committed.sort();
    let mut expected: Vec<String> =
        schemas.iter().map(|(name, _)| format!("{name}.schema.json")).collect();
    expected.sort();
    assert_eq!(committed, expected);
}

/// Validate the file at `path` against the committed schema `name`.
fn assert_valid(name: &str, path: &Path) {
    let schema: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(schema_path(name)).unwrap()).unwrap();
    let file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let errors = crate::json_schema::errors(&schema, &file);
    assert!(errors.is_empty(), "{} against {name}: {errors:#?}", path.display());
    let version = &schema["properties"]["schema_version"]["const"];
    assert_eq!(&file["schema_version"], version, "{}", path.display());
}

#[test]
fn every_json_file_the_cli_writes_validates_against_its_schema() {
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let grasps = temp("box-grasps.json");
    run(&["plan", "builtin:box", "--boxes", "1", "--per-box", "3", "--out", &s(&grasps)]);
    assert_valid("plan", &grasps);

    let boxes = temp("mug-boxes.json");
    run(&["decompose", "builtin:mug", "--json", &s(&boxes), "--indices"]);
    assert_valid("decompose", &boxes);

    let results = temp("box-results.json");
    run(&[
        "simulate",
        "builtin:box",
        "--grasps",
        &s(&grasps),
        "--criterion",
        "all",
        "--update-grasps",
        "--out",
        &s(&results),
    ]);
    assert_valid("results", &results);
    // The grasps file rewritten with the trials' outcomes is still a grasps file.
    assert_valid("plan", &grasps);
    let updated: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&grasps).unwrap()).unwrap();
    assert!(updated["grasps"][0]["trial"]["outcomes"].is_array());

    let table = temp("table");
    run(&[
        "evaluate",
        "builtin:box",
        "--method",
        "mvbb",
        "--boxes",
        "1",
        "--per-box",
        "1",
        "--success-criterion",
        "authors",
        "--out",
        &s(&table),
    ]);
    assert_valid("table", &table.join("table.json"));

    let cloud = temp("pot-scene.pcd");
    run(&["make-scene", "builtin:pot", "--view", "3", "--size", "320x240", "--out", &s(&cloud)]);
    let scene = temp("pot-scene.json");
    run(&["scene", &s(&cloud), "--out", &s(&scene)]);
    assert_valid("scene", &scene);
}

#[test]
fn a_grasps_or_results_file_of_another_schema_version_is_refused_with_what_to_do() {
    let s = |p: &Path| p.to_str().unwrap().to_string();
    let grasps = temp("versioned-grasps.json");
    run(&["plan", "builtin:box", "--boxes", "1", "--per-box", "1", "--out", &s(&grasps)]);
    let text = std::fs::read_to_string(&grasps).unwrap();
    assert!(text.contains("\"schema_version\": 2,"), "{text}");
    let newer = temp("newer-grasps.json");
    std::fs::write(&newer, text.replacen("\"schema_version\": 2,", "\"schema_version\": 3,", 1))
        .unwrap();
    for command in ["simulate", "render"] {
        let mut args = vec![command, "builtin:box", "--grasps"];
        let newer = s(&newer);
        args.push(&newer);
        let out = s(&temp("never-written.png"));
        if command == "render" {
            args.extend(["--out", &out]);
        }
        let o = boxgrasp(&args);
        assert_eq!(o.status.code(), Some(1), "{command}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(e.contains("schema_version 3") && e.contains("update boxgrasp"), "{command}: {e}");
    }
    let older = temp("older-grasps.json");
    std::fs::write(&older, text.replacen("\"schema_version\": 2,", "", 1)).unwrap();
    let o = boxgrasp(&["simulate", "builtin:box", "--grasps", &s(&older)]);
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("no `schema_version`") && e.contains("boxgrasp plan"), "{e}");
}
