//! `boxgrasp render` end to end: bad output paths fail before any work and leave nothing.

use std::process::Command;

fn boxgrasp(args: &[&str]) -> (Option<i32>, String) {
    let output =
        Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("boxgrasp runs");
    (output.status.code(), String::from_utf8_lossy(&output.stderr).into_owned())
}

#[test]
fn an_unknown_extension_is_refused_before_reading_the_object() {
    let dir = std::env::temp_dir().join(format!("boxgrasp-render-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("figure.jpg");
    let (code, stderr) =
        boxgrasp(&["render", "no-such-object.ply", "--out", out.to_str().unwrap()]);
    assert_eq!(code, Some(1));
    assert!(
        stderr.contains("unknown output format") && stderr.contains(".png or .svg"),
        "{stderr}"
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn results_need_a_grasps_file() {
    let (code, stderr) = boxgrasp(&["render", "x.ply", "--results", "r.json", "--out", "f.png"]);
    assert_eq!(code, Some(2), "a usage error");
    assert!(stderr.contains("--grasps"), "{stderr}");
}

fn temp_dir(name: &str) -> std::path::PathBuf {
    let dir =
        std::env::temp_dir().join(format!("boxgrasp-render-cli-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn the_builtin_mug_is_drawn_as_png_svg_and_glb() {
    let dir = temp_dir("mug");
    for (name, view) in [("mug.png", "all"), ("mug.svg", "iso"), ("mug.glb", "all")] {
        let out = dir.join(name);
        let (code, stderr) =
            boxgrasp(&["render", "builtin:mug", "--view", view, "--out", out.to_str().unwrap()]);
        assert_eq!(code, Some(0), "{stderr}");
        let bytes = std::fs::read(&out).unwrap();
        match name {
            "mug.png" => assert_eq!(&bytes[1..4], b"PNG"),
            "mug.svg" => assert!(String::from_utf8(bytes).unwrap().contains("iso view")),
            _ => assert_eq!(&bytes[0..4], b"glTF"),
        }
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn grasps_and_results_are_drawn_and_foreign_results_refused() {
    let dir = temp_dir("plan");
    let grasps = dir.join("grasps.json");
    let (code, stderr) =
        boxgrasp(&["plan", "builtin:mug", "--per-box", "4", "--out", grasps.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stderr}");
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&grasps).unwrap()).unwrap();
    let ids: Vec<u64> =
        plan["grasps"].as_array().unwrap().iter().map(|g| g["id"].as_u64().unwrap()).collect();
    assert!(!ids.is_empty());

    // The results file of `boxgrasp simulate`: one outcome per criterion per trial.
    let results = dir.join("results.json");
    let trials: Vec<_> = ids
        .iter()
        .map(|id| {
            let outcome = if id % 2 == 0 { "success" } else { "failure" };
            serde_json::json!({
                "grasp_id": id,
                "box_id": null,
                "position": [0.0, 0.0, 0.0],
                "quat_xyzw": [0.0, 0.0, 0.0, 1.0],
                "early_contact": false,
                "criteria": [{ "criterion": "paper", "outcome": outcome, "links_in_contact": 2 }],
                "simulated_s": 7.0,
                "time_step_s": 0.005,
            })
        })
        .collect();
    let results_json = serde_json::json!({
        "schema_version": 1,
        "boxgrasp_version": "test",
        "object": plan["object"],
        "hand": "softhand-paper",
        "method": "mvbb",
        "body": "mesh",
        "object_mass_kg": 0.1,
        "criteria": ["release"],
        "summary": [],
        "trials": trials,
    });
    std::fs::write(&results, serde_json::to_string(&results_json).unwrap()).unwrap();
    let g = grasps.to_str().unwrap();
    let r = results.to_str().unwrap();
    let out = dir.join("figure.png");
    let (code, stderr) = boxgrasp(&[
        "render",
        "builtin:mug",
        "--grasps",
        g,
        "--results",
        r,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(out.exists());
    let map = dir.join("map.svg");
    let (code, stderr) = boxgrasp(&[
        "render",
        "builtin:mug",
        "--grasps",
        g,
        "--results",
        r,
        "--success-map",
        "--out",
        map.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    let svg = std::fs::read_to_string(&map).unwrap();
    assert!(svg.contains("x_t (mm)") && svg.contains("simulated poses held"), "not a success map");
    // A criterion the results do not have is refused, naming it.
    let refused = dir.join("refused.png");
    let (code, stderr) = boxgrasp(&[
        "render",
        "builtin:mug",
        "--grasps",
        g,
        "--results",
        r,
        "--success-criterion",
        "lift",
        "--out",
        refused.to_str().unwrap(),
    ]);
    assert!(code == Some(1) && stderr.contains("no `lift` criterion"), "{stderr}");

    let foreign = dir.join("foreign.json");
    std::fs::write(&foreign, r#"[{"grasp_id": 9999, "success": true}]"#).unwrap();
    let (code, stderr) = boxgrasp(&[
        "render",
        "builtin:mug",
        "--grasps",
        grasps.to_str().unwrap(),
        "--results",
        foreign.to_str().unwrap(),
        "--out",
        refused.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(1));
    assert!(stderr.contains("not in the grasps file") && stderr.contains("9999"), "{stderr}");
    assert!(!refused.exists());

    // A grasps file of another object is refused too.
    let (code, stderr) = boxgrasp(&[
        "render",
        "builtin:pot",
        "--grasps",
        grasps.to_str().unwrap(),
        "--out",
        refused.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(1));
    assert!(stderr.contains("fingerprint"), "{stderr}");
    assert!(!refused.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
