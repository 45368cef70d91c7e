//! `boxgrasp plan` end to end: the JSON it writes, its summary, and its errors.

use crate::scratch::scratch_dir;
use std::process::Command;

fn boxgrasp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("the binary runs")
}

fn temp_path(name: &str) -> std::path::PathBuf {
    let dir = scratch_dir(&format!("plan-{name}"));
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

use crate::shared_data;

#[test]
fn a_plan_that_keeps_no_pose_exits_3_and_still_writes_its_file() {
    // The PaCMan cup with the paper's PCA settings: its first two boxes (its base and its
    // handle) take no collision-free hand pose.
    let Some(laser) = shared_data::shared_data("pacman/laser") else { return };
    let cup = laser.join("9_Mug/9_a_Ceramic_mugs/cyl_w_closed_handle.ply");
    let out = scratch_dir("no-grasps").join("grasps.json");
    let args =
        ["plan", cup.to_str().unwrap(), "--units", "mm", "--fit", "pca", "--criterion", "area"];
    let output = boxgrasp(&[&args[..], &["--boxes", "2", "--out", out.to_str().unwrap()]].concat());
    assert_eq!(output.status.code(), Some(3), "{}", String::from_utf8_lossy(&output.stderr));
    assert!(String::from_utf8_lossy(&output.stderr).contains("no pose was kept"));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert!(json["grasps"].as_array().unwrap().is_empty());
    std::fs::remove_file(&out).unwrap();
}

/// Issue 18: a write that fails midway keeps the old file and leaves no temporary file. The
/// failure is made by construction: the child runs under a 4 KiB file-size limit
/// (`RLIMIT_FSIZE`, with SIGXFSZ ignored so the write returns `EFBIG`), and the plan file is
/// larger than that.
#[cfg(unix)]
#[test]
fn a_write_that_fails_midway_keeps_the_old_file_and_leaves_no_temporary_file() {
    use std::os::unix::process::CommandExt;
    let out = temp_path("efbig");
    let dir = out.parent().unwrap().to_path_buf();
    std::fs::write(&out, b"the old plan\n").unwrap();
    let mut command = Command::new(env!("CARGO_BIN_EXE_boxgrasp"));
    command.args(["plan", "builtin:mug", "--out", out.to_str().unwrap()]);
    // SAFETY: only async-signal-safe calls (setrlimit, signal) between fork and exec.
    unsafe {
        command.pre_exec(|| {
            let limit = libc::rlimit { rlim_cur: 4096, rlim_max: 4096 };
            if libc::setrlimit(libc::RLIMIT_FSIZE, &limit) != 0 {
                return Err(std::io::Error::last_os_error());
            }
            libc::signal(libc::SIGXFSZ, libc::SIG_IGN);
            Ok(())
        });
    }
    let output = command.output().expect("the binary runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("plan.json"), "the error names the file: {stderr}");
    assert_eq!(std::fs::read(&out).unwrap(), b"the old plan\n", "the old file is kept");
    let left: Vec<_> = std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name()).collect();
    assert_eq!(left, vec![std::ffi::OsString::from("plan.json")], "no temporary file");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `plan --refine`: a round of trials read back from a grasps file with outcomes draws the next
/// round's poses (issue 17); the same files give the same plan, and bad rounds are refused.
#[test]
fn refine_draws_the_next_round_from_a_simulated_grasps_file() {
    let first = temp_path("refine-1");
    let (first_s, dir) = (first.to_str().unwrap(), first.parent().unwrap().to_path_buf());
    let small = ["--boxes", "2", "--per-box", "4"];
    let output = boxgrasp(&[&["plan", "builtin:mug", "--out", first_s][..], &small].concat());
    assert!(output.status.success(), "{}", String::from_utf8_lossy(&output.stderr));
    let message = error_of(&[&["plan", "builtin:mug", "--refine", first_s][..], &small].concat());
    assert!(message.contains("--update-grasps"), "{message}");

    let o = boxgrasp(&[
        "simulate",
        "builtin:mug",
        "--grasps",
        first_s,
        "--success-criterion",
        "authors",
        "--update-grasps",
        "--quiet",
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let refined = |name: &str| {
        let out = dir.join(name);
        let o = boxgrasp(
            &[
                &["plan", "builtin:mug", "--refine", first_s, "--out", out.to_str().unwrap()][..],
                &small,
            ]
            .concat(),
        );
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        std::fs::read(out).unwrap()
    };
    let second = refined("refine-2.json");
    assert_eq!(second, refined("refine-2-again.json"), "the same rounds, the same plan");
    let json: serde_json::Value = serde_json::from_slice(&second).unwrap();
    let poses = |json: &serde_json::Value| -> Vec<(f64, f64)> {
        json["grasps"]
            .as_array()
            .unwrap()
            .iter()
            .map(|g| (g["x_t_m"].as_f64().unwrap(), g["alpha_t_rad"].as_f64().unwrap()))
            .collect()
    };
    let round_one: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&first).unwrap()).unwrap();
    assert!(!poses(&json).is_empty());
    assert!(
        poses(&json).iter().all(|p| !poses(&round_one).contains(p)),
        "the refined round draws new poses"
    );

    let message = error_of(
        &[&["plan", "builtin:mug", "--refine", first_s, "--success-criterion", "lift"][..], &small]
            .concat(),
    );
    assert!(message.contains("was not simulated under `lift`"), "{message}");
    let message = error_of(&["plan", "builtin:pot", "--refine", first_s]);
    assert!(message.contains("another object"), "{message}");
    let o = boxgrasp(&["plan", "builtin:mug", "--success-criterion", "authors"]);
    assert_eq!(o.status.code(), Some(2), "--success-criterion needs --refine");
}
