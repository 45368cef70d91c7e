//! `boxgrasp simulate` end to end on a built-in mug: plan a few poses, simulate them, read the
//! results back; and the inputs it must refuse.

use std::path::{Path, PathBuf};
use std::process::Command;

fn boxgrasp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("runs")
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("boxgrasp-simulate-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn plan(object: &str, out: &Path) {
    let o = boxgrasp(&[
        "plan",
        object,
        "--boxes",
        "1",
        "--per-box",
        "2",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

#[test]
fn simulate_writes_one_result_per_pose_whatever_the_thread_count() {
    let grasps = temp("mug-grasps.json");
    plan("builtin:mug", &grasps);
    let mut outputs = Vec::new();
    for threads in ["1", "2"] {
        let results = temp(&format!("mug-results-{threads}.json"));
        let o = boxgrasp(&[
            "simulate",
            "builtin:mug",
            "--grasps",
            grasps.to_str().unwrap(),
            "--criterion",
            "lift",
            "--threads",
            threads,
            "--out",
            results.to_str().unwrap(),
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let text = std::fs::read_to_string(&results).unwrap();
        let json: serde_json::Value = serde_json::from_str(&text).unwrap();
        let trials = json["trials"].as_array().unwrap();
        let planned: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&grasps).unwrap()).unwrap();
        assert_eq!(trials.len(), planned["grasps"].as_array().unwrap().len());
        for t in trials {
            let criteria = t["criteria"].as_array().unwrap();
            assert_eq!(criteria.len(), 1);
            assert_eq!(criteria[0]["criterion"], "lift");
            assert!(
                ["success", "failure", "invalid"]
                    .contains(&criteria[0]["outcome"].as_str().unwrap())
            );
        }
        assert_eq!(json["summary"][0]["poses"].as_u64().unwrap() as usize, trials.len());
        outputs.push(json["trials"].clone());
    }
    assert_eq!(outputs[0], outputs[1], "results depend on the thread count");
}

#[test]
fn grasps_of_another_object_are_refused() {
    let grasps = temp("box-grasps.json");
    plan("builtin:box", &grasps);
    let o = boxgrasp(&["simulate", "builtin:mug", "--grasps", grasps.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("another object"), "{err}");
}

#[test]
fn a_point_cloud_is_refused_with_the_formats_that_carry_a_mesh() {
    let cloud = concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/formats/kettle.xyz");
    if !std::path::Path::new(cloud).exists() {
        eprintln!("skipped: {cloud} not found");
        return;
    }
    let grasps = temp("kettle-grasps.json");
    plan(cloud, &grasps);
    let o = boxgrasp(&["simulate", cloud, "--grasps", grasps.to_str().unwrap()]);
    assert!(!o.status.success());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("mesh") && err.contains("STL") && err.contains("OBJ"), "{err}");
}
