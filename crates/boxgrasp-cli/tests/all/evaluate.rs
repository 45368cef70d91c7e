//! `boxgrasp evaluate` end to end on built-in objects: Table I files under both protocols, and
//! the inputs it must refuse.

use crate::scratch::scratch_dir;
use std::process::Command;

fn boxgrasp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("runs")
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    scratch_dir(&format!("evaluate-test-{name}"))
}

#[test]
fn evaluate_writes_table_i_with_every_criterion_and_the_papers_rows() {
    let dir = temp_dir("paper");
    let o = boxgrasp(&[
        "evaluate",
        "pot=builtin:pot",
        "builtin:box",
        "--protocol",
        "paper",
        "--method",
        "mvbb",
        "--boxes",
        "1",
        "--per-box",
        "2",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(dir.join("table.md")).unwrap();
    assert!(
        md.contains("| object | mvbb (authors) | mvbb (authors): ejected | mvbb (release) |"),
        "{md}"
    );
    assert!(md.contains("| pot |") && md.contains("| box |"), "{md}");
    // The pot is one of the paper's objects: its row stands beside the paper's 97.50%.
    assert!(md.contains("| pot |") && md.contains("97.50%"), "{md}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("table.json")).unwrap()).unwrap();
    assert_eq!(json["protocol"], "paper");
    let rows = json["rows"].as_array().unwrap();
    assert_eq!(rows.len(), 6, "2 objects x 3 criteria");
    for row in rows {
        assert_eq!(row["poses"], 2, "{row}");
        assert_eq!(row["body"], "mesh");
        assert!(row["ejected_successes"].as_u64().unwrap() <= row["successes"].as_u64().unwrap());
    }
    assert_eq!(rows[0]["source"], "builtin:pot");
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unknown_criterion_or_object_is_refused_with_exit_code_1() {
    let o = boxgrasp(&["evaluate", "builtin:box", "--success-criterion", "grip"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--success-criterion") && err.contains("grip"), "{err}");
    let o = boxgrasp(&["evaluate", "builtin:nothing", "--method", "mvbb"]);
    assert_eq!(o.status.code(), Some(1));
    let o = boxgrasp(&["evaluate", "builtin:box", "--protocol", "theirs"]);
    assert_eq!(o.status.code(), Some(2), "a flag value clap refuses is a usage error");
}

#[test]
fn a_bad_object_or_output_fails_before_the_first_trial() {
    // The second object cannot be read: nothing is simulated for the first.
    let o = boxgrasp(&["evaluate", "builtin:pot", "builtin:nothing"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains("poses simulated"), "{err}");
    assert!(err.contains("nothing"), "{err}");
    let o = boxgrasp(&[
        "simulate",
        "builtin:mug",
        "--grasps",
        "/nonexistent/grasps.json",
        "--out",
        "/nonexistent-folder/results.json",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("does not exist"), "{err}");
}

/// Issue 18: `evaluate` gives the same table on 1, 2 and 4 threads, on 100k points (past the
/// parallel paths of the decomposition and the planner), simulated as the hulls of its boxes.
#[test]
fn evaluate_of_100k_points_does_not_depend_on_the_threads() {
    let dir = temp_dir("threads");
    let options = boxgrasp::input::LoadOptions {
        sample_points: Some(100_000),
        ..boxgrasp::input::LoadOptions::default()
    };
    let mug = boxgrasp::input::load("builtin:mug", &options).unwrap().object;
    let mut xyz = String::with_capacity(100_000 * 40);
    for p in &mug.points {
        xyz += &format!("{} {} {}\n", p.x, p.y, p.z);
    }
    let cloud = dir.join("mug-100k.xyz");
    std::fs::write(&cloud, xyz).unwrap();
    let table = |threads: &str| -> serde_json::Value {
        let out = dir.join(format!("t{threads}"));
        let o = boxgrasp(&[
            "evaluate",
            cloud.to_str().unwrap(),
            "--units",
            "m",
            "--method",
            "mvbb",
            "--body",
            "hulls",
            "--boxes",
            "1",
            "--per-box",
            "2",
            "--threads",
            threads,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
        let mut json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("table.json")).unwrap())
                .unwrap();
        // Wall times differ from run to run; everything else must not.
        strip_times(&mut json);
        json
    };
    let one = table("1");
    assert_eq!(one["rows"].as_array().unwrap().len(), 3, "one object, three criteria");
    assert_eq!(one["rows"][0]["poses"], 2, "{one}");
    assert_eq!(one, table("2"));
    assert_eq!(one, table("4"));
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `value` without its wall time (`seconds`).
fn strip_times(value: &mut serde_json::Value) {
    let fields = value.as_object_mut().expect("a table file");
    assert!(fields.remove("seconds").is_some(), "the table file's wall time");
}

#[test]
fn rounds_of_refined_sampling_get_their_own_table_and_success_map() {
    let dir = temp_dir("rounds");
    let o = boxgrasp(&[
        "evaluate",
        "builtin:box",
        "--method",
        "mvbb",
        "--rounds",
        "2",
        "--boxes",
        "1",
        "--per-box",
        "3",
        "--success-criterion",
        "release",
        "--out",
        dir.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let md = std::fs::read_to_string(dir.join("table.md")).unwrap();
    assert!(md.contains("Refined sampling: 2 rounds"), "{md}");
    assert!(md.contains("| round 1 | round 2 | all rounds | one round |"), "{md}");
    let text = std::fs::read_to_string(dir.join("table.json")).unwrap();
    let json: serde_json::Value = serde_json::from_str(&text).unwrap();
    let schema_path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/schema/table.schema.json");
    let schema = serde_json::from_str(&std::fs::read_to_string(schema_path).unwrap()).unwrap();
    assert_eq!(crate::json_schema::errors(&schema, &json), Vec::<String>::new());
    let refined = &json["refinement"][0];
    assert_eq!(refined["fitted_to"], "release");
    let rounds = refined["rounds"].as_array().unwrap();
    assert_eq!(rounds.len(), 2);
    assert!(rounds.iter().all(|r| r["poses"] == 3), "{refined}");
    assert_eq!(refined["all_rounds"]["poses"], 6);
    assert_eq!(refined["one_round"]["poses"], 6);
    // Table I's row is round one, the paper's uniform draw.
    assert_eq!(json["rows"][0]["successes"], rounds[0]["successes"]);
    let png = std::fs::read(dir.join("box-fixed-rounds.png")).unwrap();
    assert!(png.starts_with(b"\x89PNG"));
    std::fs::remove_dir_all(&dir).unwrap();

    let o = boxgrasp(&["evaluate", "builtin:box", "--rounds", "0"]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("--rounds"));
}
