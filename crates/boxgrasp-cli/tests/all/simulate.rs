//! `boxgrasp simulate` end to end on a built-in mug: plan a few poses, simulate them, read the
//! results back; and the inputs it must refuse.

use crate::scratch::scratch_dir;
use std::path::{Path, PathBuf};
use std::process::Command;

fn boxgrasp(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("runs")
}

fn temp(name: &str) -> PathBuf {
    let dir = scratch_dir("simulate-test");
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

/// Issue 17: a results file says how the palm was held (a compliant wrist's model and impedance
/// too) and whether the object weighed on the table while the hand closed, so that such runs are
/// not mistaken for the ADAMS model's.
#[test]
fn a_results_file_records_how_the_hand_closed() {
    let grasps = temp("mug-closing-grasps.json");
    plan("builtin:mug", &grasps);
    let g = grasps.to_str().unwrap();
    let closing = |extra: &[&str]| {
        let results = temp(&format!("mug-closing-{}.json", extra.len()));
        let r = results.to_str().unwrap();
        let mut args = vec!["simulate", "builtin:mug", "--grasps", g, "--criterion", "authors"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", r]);
        let o = boxgrasp(&args);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let json: serde_json::Value =
            serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
        json["closing"].clone()
    };
    let adams =
        serde_json::json!({"wrist": "fixed", "approach_m": 0.0, "closing_gravity_m_s2": 0.0});
    assert_eq!(closing(&[]), adams);
    let weighted = closing(&["--closing-gravity", "9.81", "--approach-m", "0.01"]);
    assert_eq!(weighted["closing_gravity_m_s2"], 9.81);
    assert_eq!(weighted["approach_m"], 0.01);
    assert_eq!(weighted["wrist"], "fixed");
    let compliant = closing(&["--wrist", "compliant"]);
    assert_eq!(compliant["wrist"], "compliant");
    let wrist = serde_json::json!({"model": "admittance", "stiffness_n_m": 500.0,
        "rotational_stiffness_n_m_rad": 20.0, "damping_ratio": 1.0});
    assert_eq!(compliant["compliant_wrist"], wrist);
}

#[test]
fn grasps_of_another_object_are_refused() {
    let grasps = temp("box-grasps.json");
    plan("builtin:box", &grasps);
    let o = boxgrasp(&["simulate", "builtin:mug", "--grasps", grasps.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("another object"), "{err}");
}

/// A closed cylinder of points (radius 3 cm, 12 cm tall, metres), as XYZ text.
fn cylinder_cloud(path: &Path) {
    let mut text = String::new();
    for k in 0..=12 {
        for i in 0..36 {
            let a = i as f64 * std::f64::consts::TAU / 36.0;
            let z = 0.01 * k as f64;
            text += &format!("{} {} {z}\n", 0.03 * a.cos(), 0.03 * a.sin());
        }
    }
    for r in [0.01, 0.02] {
        for i in 0..24 {
            let a = i as f64 * std::f64::consts::TAU / 24.0;
            for z in [0.0, 0.12] {
                text += &format!("{} {} {z}\n", r * a.cos(), r * a.sin());
            }
        }
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn a_point_cloud_is_simulated_as_the_hulls_of_its_boxes() {
    let cloud = temp("cylinder.xyz");
    cylinder_cloud(&cloud);
    let cloud = cloud.to_str().unwrap();
    let grasps = temp("cylinder-grasps.json");
    let o = boxgrasp(&[
        "plan",
        cloud,
        "--up",
        "z",
        "--per-box",
        "2",
        "--out",
        grasps.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let results = temp("cylinder-results.json");
    let o = boxgrasp(&[
        "simulate",
        cloud,
        "--up",
        "z",
        "--grasps",
        grasps.to_str().unwrap(),
        "--criterion",
        "authors,lift",
        "--out",
        results.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    assert_eq!(json["body"], "hulls");
    assert_eq!(json["criteria"], serde_json::json!(["authors", "lift"]));
    // 548 kg/m^3 times the hull of a 36-gon prism of radius 3 cm, 12 cm tall.
    let mass = json["object_mass_kg"].as_f64().unwrap();
    assert!((mass - 0.1846).abs() < 0.01, "{mass}");
    for t in json["trials"].as_array().unwrap() {
        assert!(t["after_closing"]["origin_speed_m_s"].is_number() || t["early_contact"] == true);
    }

    let o = boxgrasp(&[
        "simulate",
        cloud,
        "--grasps",
        grasps.to_str().unwrap(),
        "--up",
        "z",
        "--body",
        "mesh",
    ]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("mesh") && err.contains("STL") && err.contains("--body hulls"), "{err}");
}

#[test]
fn bad_criteria_and_masses_are_clear_errors() {
    let grasps = temp("mug-bad-grasps.json");
    plan("builtin:mug", &grasps);
    let g = grasps.to_str().unwrap();
    let o = boxgrasp(&["simulate", "builtin:mug", "--grasps", g, "--criterion", "authors,grip"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("--success-criterion") && err.contains("grip") && err.contains("release"),
        "{err}"
    );
    let o = boxgrasp(&["simulate", "builtin:mug", "--grasps", g, "--mass", "0"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("mass must be positive"), "{err}");
    let o = boxgrasp(&["simulate", "builtin:mug", "--grasps", g, "--closing-gravity", "-9.81"]);
    assert_eq!(o.status.code(), Some(1));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--closing-gravity -9.81") && err.contains("9.81"), "{err}");
    // The old name of `release` still runs, with a warning.
    let o = boxgrasp(&["simulate", "builtin:mug", "--grasps", g, "--criterion", "paper"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("old name of `release`"), "{err}");
    assert!(String::from_utf8_lossy(&o.stdout).contains("release"));
}

#[test]
fn a_grasps_file_naming_a_path_as_its_hand_is_refused_without_reading_it() {
    let grasps = temp("mug-hand-path-grasps.json");
    plan("builtin:mug", &grasps);
    let secret = temp("secret.toml");
    std::fs::write(&secret, "top secret line\n").unwrap();
    let mut json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&grasps).unwrap()).unwrap();
    json["hand"]["name"] = serde_json::Value::String(secret.to_str().unwrap().to_string());
    std::fs::write(&grasps, json.to_string()).unwrap();
    for command in ["simulate", "render"] {
        let mut args = vec![command, "builtin:mug", "--grasps", grasps.to_str().unwrap()];
        let png = temp("hand-path.png");
        if command == "render" {
            args.extend(["--out", png.to_str().unwrap()]);
        }
        let o = boxgrasp(&args);
        assert_eq!(o.status.code(), Some(1), "{command}");
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(err.contains("not built in") && err.contains("--hand FILE"), "{command}: {err}");
        assert!(!err.contains("top secret"), "{command}: {err}");
    }
}

#[test]
fn update_grasps_ranks_the_poses_by_their_measured_quality() {
    let grasps = temp("mug-ranked-grasps.json");
    plan("builtin:mug", &grasps);
    let before: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&grasps).unwrap()).unwrap();
    let g = grasps.to_str().unwrap();
    let o = boxgrasp(&["simulate", "builtin:mug", "--grasps", g, "--update-grasps"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
    let after: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&grasps).unwrap()).unwrap();
    let ranked = after["grasps"].as_array().unwrap();
    assert_eq!(ranked.len(), before["grasps"].as_array().unwrap().len());
    let qualities: Vec<f64> =
        ranked.iter().map(|g| g["trial"]["quality"].as_f64().unwrap()).collect();
    assert!(qualities.windows(2).all(|w| w[0] >= w[1]), "best first: {qualities:?}");
    assert!(qualities.iter().all(|q| (0.0..=1.0).contains(q)));
    for g in ranked {
        assert_eq!(g["moveit_grasp"]["grasp_quality"], g["trial"]["quality"]);
        assert_eq!(g["trial"]["outcomes"].as_array().unwrap().len(), 3, "all three criteria");
    }
    // Still a grasps file of this object: it simulates again.
    let o = boxgrasp(&["simulate", "builtin:mug", "--grasps", g, "--criterion", "authors"]);
    assert_eq!(o.status.code(), Some(0), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Issue 15 part 2: a grasps or results file that is a FIFO or a device is refused as one line
/// naming it, exit code 1, without blocking or growing.
#[cfg(unix)]
#[test]
fn grasps_and_results_that_are_not_regular_files_are_refused() {
    let fifo = temp("pipe.json");
    let _ = std::fs::remove_file(&fifo);
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let fifo = fifo.to_str().unwrap();
    let grasps = temp("bounds_grasps.json");
    plan("builtin:mug", &grasps);
    let svg = temp("bounds.svg");
    let svg = svg.to_str().unwrap();
    for (args, path, expected) in [
        (vec!["simulate", "builtin:mug", "--grasps", fifo], fifo, "a FIFO (named pipe)"),
        (
            vec!["render", "builtin:mug", "--grasps", "/dev/zero", "--out", svg],
            "/dev/zero",
            "a character device",
        ),
        (
            vec![
                "render",
                "builtin:mug",
                "--grasps",
                grasps.to_str().unwrap(),
                "--results",
                fifo,
                "--out",
                svg,
            ],
            fifo,
            "a FIFO (named pipe)",
        ),
    ] {
        let o = boxgrasp(&args);
        assert_eq!(o.status.code(), Some(1), "{args:?}");
        let message = String::from_utf8_lossy(&o.stderr).into_owned();
        assert_eq!(message.lines().count(), 1, "{args:?}: {message}");
        let start = format!("error: {path}: {expected}, not a regular file");
        assert!(message.starts_with(&start), "{args:?}: {message}");
    }
}
