//! `boxgrasp render` end to end: bad output paths fail before any work and leave nothing.

use crate::scratch::scratch_dir;
use std::process::Command;

fn boxgrasp(args: &[&str]) -> (Option<i32>, String) {
    let output =
        Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("boxgrasp runs");
    (output.status.code(), String::from_utf8_lossy(&output.stderr).into_owned())
}

#[test]
fn an_unknown_extension_is_refused_before_reading_the_object() {
    let dir = scratch_dir("render-cli");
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
    scratch_dir(&format!("render-cli-{name}"))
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

/// The pHYs chunk's data (x and y pixels per unit, unit byte), if the PNG has one.
fn phys(png: &[u8]) -> Option<(u32, u32, u8)> {
    let at = png.windows(4).position(|w| w == b"pHYs")? + 4;
    let word = |i: usize| u32::from_be_bytes(png[at + i..at + i + 4].try_into().unwrap());
    Some((word(0), word(4), png[at + 8]))
}

/// The width in a PNG's IHDR (the first chunk, after the 8-byte signature).
fn png_width(png: &[u8]) -> u32 {
    assert_eq!(&png[12..16], b"IHDR");
    u32::from_be_bytes(png[16..20].try_into().unwrap())
}

#[test]
fn width_dpi_and_font_scale_size_the_figure_and_bad_values_are_usage_errors() {
    let dir = temp_dir("size");
    let out = dir.join("mug.png");
    let o = out.to_str().unwrap();
    let (code, stderr) = boxgrasp(&[
        "render",
        "builtin:mug",
        "--view",
        "top",
        "--width",
        "700",
        "--dpi",
        "300",
        "--font-scale",
        "0.8",
        "--out",
        o,
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    let png = std::fs::read(&out).unwrap();
    assert_eq!(png_width(&png), 700);
    assert_eq!(phys(&png), Some((11811, 11811, 1)));
    for (flag, value) in [
        ("--width", "0"),
        ("--width", "20001"),
        ("--width", "-5.5"),
        ("--dpi", "NaN"),
        ("--dpi", "0"),
        ("--font-scale", "nan"),
        ("--font-scale", "0"),
    ] {
        let bad = dir.join("bad.png");
        let flag_value = format!("{flag}={value}");
        let (code, stderr) =
            boxgrasp(&["render", "builtin:mug", &flag_value, "--out", bad.to_str().unwrap()]);
        assert_eq!(code, Some(2), "{flag} {value}: {stderr}");
        assert!(stderr.contains(flag), "{flag} {value}: {stderr}");
        assert!(!bad.exists());
    }
    // Too narrow for three views: a clear error naming the width needed, nothing written.
    let (code, stderr) = boxgrasp(&["render", "builtin:mug", "--width", "300", "--out", o]);
    assert!(code == Some(1) && stderr.contains("at least"), "{stderr}");
    let glb = dir.join("mug.glb");
    let (code, stderr) =
        boxgrasp(&["render", "builtin:mug", "--dpi", "300", "--out", glb.to_str().unwrap()]);
    assert!(code == Some(1) && stderr.contains(".png or .svg"), "{stderr}");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `links` is the default: the palm and 19 phalanges; `collision` the planner's few boxes.
#[test]
fn the_hand_is_drawn_as_its_links_by_default_and_as_its_collision_boxes_on_request() {
    let dir = temp_dir("links");
    let grasps = dir.join("grasps.json");
    let g = grasps.to_str().unwrap();
    let (code, stderr) = boxgrasp(&["plan", "builtin:mug", "--per-box", "1", "--out", g]);
    assert_eq!(code, Some(0), "{stderr}");
    let mut sizes = Vec::new();
    let mut svgs = Vec::new();
    for shape in ["collision", "links", "default"] {
        let out = dir.join(format!("{shape}.svg"));
        let o = out.to_str().unwrap();
        let mut args =
            vec!["render", "builtin:mug", "--grasps", g, "--max-poses", "1", "--view", "front"];
        if shape != "default" {
            args.extend(["--hand-shape", shape]);
        }
        args.extend(["--out", o]);
        let (code, stderr) = boxgrasp(&args);
        assert_eq!(code, Some(0), "{stderr}");
        let svg = std::fs::read_to_string(&out).unwrap();
        // Each box is 12 edges, drawn as one polyline each where inside the plot.
        sizes.push(svg.matches("<polyline").count());
        svgs.push(svg);
    }
    // The collision boxes of softhand are a few; the links are the palm and 19 phalanges.
    assert!(sizes[1] >= sizes[0] + 12 * 10, "polylines {sizes:?}");
    assert!(svgs[2] == svgs[1], "the default draws the links");
    std::fs::remove_dir_all(&dir).unwrap();
}

/// With a results file of `simulate`, each simulated pose is drawn as the trial left the hand
/// (closed, its own wireframe in the glTF); the same results without the closed hands (an older
/// file) draw it open; closed hands that do not fit the hand are refused.
#[test]
fn simulated_poses_are_drawn_closed_from_the_results_file() {
    let dir = temp_dir("closed");
    let grasps = dir.join("grasps.json");
    let g = grasps.to_str().unwrap();
    let (code, stderr) =
        boxgrasp(&["plan", "builtin:mug", "--boxes", "1", "--per-box", "2", "--out", g]);
    assert_eq!(code, Some(0), "{stderr}");
    let results = dir.join("results.json");
    let r = results.to_str().unwrap();
    let (code, stderr) = boxgrasp(&[
        "simulate",
        "builtin:mug",
        "--grasps",
        g,
        "--success-criterion",
        "authors",
        "--out",
        r,
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    let mut file: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&results).unwrap()).unwrap();
    let trials = file["trials"].as_array().unwrap().clone();
    assert!(trials.iter().all(|t| t["closed_hand"]["joint_angles_rad"].is_array()), "{trials:?}");
    let render = |results: &str, name: &str, extra: &[&str]| {
        let out = dir.join(name);
        let mut args = vec!["render", "builtin:mug", "--grasps", g, "--results", results];
        args.extend(extra);
        args.extend(["--out", out.to_str().unwrap()]);
        let (code, stderr) = boxgrasp(&args);
        (code, stderr, std::fs::read(&out).unwrap_or_default())
    };
    let front = ["--view", "front"];
    let (code, stderr, closed) = render(r, "closed.svg", &front);
    assert_eq!(code, Some(0), "{stderr}");
    let (_, _, glb) = render(r, "closed.glb", &[]);
    let glb = String::from_utf8_lossy(&glb);
    assert!(glb.contains("hand_closed_0") && glb.contains("hand_closed_1"), "closed meshes");

    // The same file without closed hands: the same outcomes drawn open.
    for trial in file["trials"].as_array_mut().unwrap() {
        trial.as_object_mut().unwrap().remove("closed_hand");
    }
    let older = dir.join("older.json");
    std::fs::write(&older, serde_json::to_string(&file).unwrap()).unwrap();
    let (code, stderr, open) = render(older.to_str().unwrap(), "open.svg", &front);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(open != closed, "the closed hands are drawn");
    let (_, _, collision_closed) =
        render(r, "c1.svg", &["--view", "front", "--hand-shape", "collision"]);
    let (_, _, collision_open) = render(
        older.to_str().unwrap(),
        "c2.svg",
        &["--view", "front", "--hand-shape", "collision"],
    );
    assert!(collision_closed == collision_open, "collision boxes are the open hand's");

    // Joint angles of another hand: refused, naming the pose.
    let mut foreign = file.clone();
    foreign["trials"][0]["closed_hand"] = serde_json::json!({ "joint_angles_rad": [[0.1, 0.2]] });
    let foreign_path = dir.join("foreign.json");
    std::fs::write(&foreign_path, serde_json::to_string(&foreign).unwrap()).unwrap();
    let (code, stderr, _) = render(foreign_path.to_str().unwrap(), "foreign.svg", &front);
    let id = trials[0]["grasp_id"].as_u64().unwrap();
    assert!(
        code == Some(1)
            && stderr.contains(&format!("pose {id}"))
            && stderr.contains("another hand"),
        "{stderr}"
    );
    assert!(!dir.join("foreign.svg").exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--success-map` takes the figures' size flags: the width in the IHDR, the resolution in
/// pHYs, and too narrow a clear error.
#[test]
fn the_success_map_takes_width_and_dpi() {
    let dir = temp_dir("map-size");
    let grasps = dir.join("grasps.json");
    let g = grasps.to_str().unwrap();
    let (code, stderr) = boxgrasp(&["plan", "builtin:mug", "--per-box", "2", "--out", g]);
    assert_eq!(code, Some(0), "{stderr}");
    let plan: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&grasps).unwrap()).unwrap();
    let plain: Vec<serde_json::Value> = plan["grasps"]
        .as_array()
        .unwrap()
        .iter()
        .map(|g| serde_json::json!({ "grasp_id": g["id"], "success": g["id"].as_u64().unwrap() % 2 == 0 }))
        .collect();
    let results = dir.join("plain.json");
    std::fs::write(&results, serde_json::to_string(&plain).unwrap()).unwrap();
    let out = dir.join("map.png");
    let o = out.to_str().unwrap();
    let r = results.to_str().unwrap();
    let map = ["render", "builtin:mug", "--grasps", g, "--results", r, "--success-map"];
    let mut args = map.to_vec();
    args.extend(["--width", "1300", "--dpi", "150", "--font-scale", "1.2", "--out", o]);
    let (code, stderr) = boxgrasp(&args);
    assert_eq!(code, Some(0), "{stderr}");
    let png = std::fs::read(&out).unwrap();
    assert_eq!(png_width(&png), 1300);
    assert_eq!(phys(&png), Some((5906, 5906, 1)));
    let mut args = map.to_vec();
    let narrow = dir.join("narrow.png");
    args.extend(["--width", "200", "--out", narrow.to_str().unwrap()]);
    let (code, stderr) = boxgrasp(&args);
    assert!(code == Some(1) && stderr.contains("at least"), "{stderr}");
    assert!(!narrow.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}
