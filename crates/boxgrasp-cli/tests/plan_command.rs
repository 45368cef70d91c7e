//! `boxgrasp plan` end to end: the JSON it writes, its summary, and its errors.

use std::process::Command;

fn boxgrasp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("the binary runs")
}

fn temp_path(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("boxgrasp-plan-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join("plan.json")
}

#[test]
fn plan_writes_grasps_with_moveit_fields_and_a_summary() {
    let out = temp_path("mug");
    let output = boxgrasp(&["plan", "builtin:mug", "--seed", "3", "--out", out.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(output.status.success(), "{stdout}{}", String::from_utf8_lossy(&output.stderr));
    assert!(stdout.contains("poses kept"), "{stdout}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(json["method"], "mvbb");
    assert_eq!(json["hand"]["name"], "softhand-paper");
    assert!(json["hand"]["frame"].as_str().unwrap().contains("palm"));
    for key in ["object_contact", "support_plane", "no_collision_free_range", "tries_exhausted"] {
        assert!(json["rejections"][key].is_u64(), "{key}");
    }
    let grasps = json["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty(), "{stdout}");
    let g = &grasps[0];
    for key in ["id", "box_id", "position", "quat_xyzw", "transform", "x_t_m", "alpha_t_rad"] {
        assert!(!g[key].is_null(), "{key}");
    }
    let m = &g["moveit_grasp"];
    assert_eq!(m["grasp_pose"]["header"]["frame_id"], "object");
    assert!(m["grasp_pose"]["pose"]["orientation"]["w"].is_f64());
    assert!(m["pre_grasp_approach"]["direction"]["vector"]["z"].is_f64());
    // Same seed, same file.
    let again = temp_path("mug-again");
    boxgrasp(&["plan", "builtin:mug", "--seed", "3", "--out", again.to_str().unwrap()]);
    assert_eq!(std::fs::read(&out).unwrap(), std::fs::read(&again).unwrap());
}

#[test]
fn plan_without_out_prints_json_on_stdout() {
    let output = boxgrasp(&["plan", "builtin:mug", "--method", "surface"]);
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
    assert_eq!(json["method"], "surface");
    assert_eq!(json["grasps"].as_array().unwrap().len(), 800);
    assert!(String::from_utf8_lossy(&output.stderr).contains("surface baseline"));
}

fn error_of(args: &[&str]) -> String {
    let output = boxgrasp(args);
    assert!(!output.status.success(), "{args:?} should fail");
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn bad_input_is_a_clear_error() {
    let unknown = error_of(&["plan", "builtin:mug", "--hand", "robotiq"]);
    assert!(
        unknown.contains("softhand-paper") && unknown.contains("parallel-gripper"),
        "{unknown}"
    );
    let missing = error_of(&["plan", "builtin:mug", "--order", "999"]);
    assert!(missing.contains("box 999 is not a leaf"), "{missing}");
    let order = error_of(&["plan", "builtin:mug", "--order", "biggest"]);
    assert!(order.contains("outermost"), "{order}");
    let zero = error_of(&["plan", "builtin:mug", "--per-box", "0"]);
    assert!(zero.contains("per_box"), "{zero}");
    let out = error_of(&["plan", "builtin:mug", "--out", "/no/such/dir/plan.json"]);
    assert!(out.contains("/no/such/dir/plan.json"), "{out}");
}
