//! `boxgrasp evaluate` end to end on built-in objects: Table I files under both protocols, and
//! the inputs it must refuse.

use std::process::Command;

fn boxgrasp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("runs")
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("boxgrasp-evaluate-test-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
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
