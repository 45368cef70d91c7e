//! `boxgrasp make-scene` and `boxgrasp scene` end to end (issue 12): a rendered depth frame in,
//! grasps of the object on the table out, in the camera and world frames; and every bad scene
//! refused with a clear message and a non-zero exit.

use crate::scratch::scratch_dir;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn boxgrasp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("the binary runs")
}

fn dir(name: &str) -> PathBuf {
    scratch_dir(&format!("scene-{name}"))
}

fn text(output: &Output) -> String {
    format!(
        "{}{}",
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    )
}

fn make_scene(dir: &Path, extra: &[&str]) -> PathBuf {
    let pcd = dir.join("scene.pcd");
    let mut args = vec!["make-scene", "builtin:pot", "--view", "3", "--size", "320x240", "--out"];
    args.push(pcd.to_str().unwrap());
    args.extend_from_slice(extra);
    let output = boxgrasp(&args);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output));
    pcd
}

/// The finite points of an organised PCD written by make-scene (binary float32 x y z).
fn pcd_points(path: &Path) -> Vec<[f32; 3]> {
    let bytes = std::fs::read(path).unwrap();
    let start = bytes.windows(12).position(|w| w == b"DATA binary\n").unwrap() + 12;
    bytes[start..]
        .chunks_exact(12)
        .map(|c| [0, 4, 8].map(|o| f32::from_le_bytes(c[o..o + 4].try_into().unwrap())))
        .filter(|p| p.iter().all(|v| v.is_finite()))
        .collect()
}

fn write_xyz(path: &Path, points: &[[f32; 3]]) {
    let lines: Vec<String> = points.iter().map(|p| format!("{} {} {}", p[0], p[1], p[2])).collect();
    std::fs::write(path, lines.join("\n") + "\n").unwrap();
}

#[test]
fn a_rendered_frame_gives_grasps_of_the_pot_in_camera_and_world_frames() {
    let dir = dir("frame");
    let pcd = make_scene(&dir, &[]);
    let out = dir.join("grasps.json");
    let glb_path = dir.join("scene.glb");
    let svg_path = dir.join("scene.svg");
    let output = boxgrasp(&[
        "scene",
        pcd.to_str().unwrap(),
        "--frame-id",
        "head_camera",
        "--one-sided",
        "extend",
        "--scene",
        glb_path.to_str().unwrap(),
        "--figure",
        svg_path.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    let summary = text(&output);
    assert_eq!(output.status.code(), Some(0), "{summary}");
    assert!(summary.contains("support plane") && summary.contains("TooLarge"), "{summary}");
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(json["seen_space"], "organised");
    assert_eq!(json["one_sided"], "extend");
    let normal = &json["support_plane"]["normal"];
    assert!(normal[2].as_f64().unwrap() > 0.999, "{normal}");
    let object = &json["objects"][0];
    let grasps = object["grasps"].as_array().unwrap();
    assert!(grasps.len() >= 40, "{summary}");
    for g in grasps {
        assert_eq!(g["moveit_grasp"]["grasp_pose"]["header"]["frame_id"], "head_camera");
        // The world is the PCD's frame (its VIEWPOINT places the camera): the table top is
        // z = 0, the pot stands on the origin, and no hand origin is under the table.
        let world = g["world_from_hand"]["position"].as_array().unwrap();
        let [x, y, z] = [0, 1, 2].map(|i| world[i].as_f64().unwrap());
        assert!(z > 0.0 && (x * x + y * y).sqrt() < 0.3, "{g}");
    }
    // The 3D scene holds the table and the other clusters beside the object and its poses.
    let glb = std::fs::read(&glb_path).unwrap();
    let glb_json = String::from_utf8_lossy(
        &glb[20..20 + u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize],
    )
    .to_string();
    for name in ["object_points", "support_plane", "TooLarge"] {
        assert!(glb_json.contains(name), "{name} missing from the GLB");
    }
    // The figure draws the table (tan) and the other clusters (blue) under the object.
    let svg = std::fs::read_to_string(&svg_path).unwrap().to_uppercase();
    for (what, colour) in [("the table", "#E2D4B4"), ("the other clusters", "#B8CEE4")] {
        assert!(svg.matches(colour).count() > 100, "{what} missing from the figure");
    }
    assert!(svg.contains("SUPPORT PLANE") && svg.contains("OTHER CLUSTERS"));
    let rejections = &object["plan"]["rejections"];
    assert!(
        rejections["unseen_space"].as_u64().unwrap()
            + rejections["no_seen_range"].as_u64().unwrap()
            > 0,
        "{rejections}"
    );

    // Allowing unseen space: nothing is rejected for it, and no fewer poses are kept.
    let allowed = dir.join("allowed.json");
    let output = boxgrasp(&[
        "scene",
        pcd.to_str().unwrap(),
        "--allow-unseen",
        "--out",
        allowed.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&allowed).unwrap()).unwrap();
    assert!(json["objects"][0]["grasps"].as_array().unwrap().len() >= grasps.len());
    assert_eq!(json["objects"][0]["plan"]["rejections"]["unseen_space"], 0);
    assert_eq!(json["allow_unseen"], true);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn an_unorganised_cloud_in_the_camera_frame_with_the_camera_pose_given() {
    let dir = dir("unorganised");
    let pcd = make_scene(&dir, &["--clean"]);
    // The VIEWPOINT line: the camera in the world, tx ty tz qw qx qy qz.
    let header = String::from_utf8_lossy(&std::fs::read(&pcd).unwrap()[..400]).to_string();
    let v: Vec<f64> = header
        .lines()
        .find_map(|l| l.strip_prefix("VIEWPOINT "))
        .unwrap()
        .split(' ')
        .map(|s| s.parse().unwrap())
        .collect();
    let world_from_camera = boxgrasp::math::Pose::new(
        boxgrasp::math::Quat::from_xyzw(v[4], v[5], v[6], v[3]),
        boxgrasp::math::Vec3::new(v[0], v[1], v[2]),
    );
    let camera_from_world = world_from_camera.inverse();
    let in_camera: Vec<[f32; 3]> = pcd_points(&pcd)
        .iter()
        .map(|p| {
            let q = camera_from_world.transform_point(boxgrasp::math::Vec3::new(
                p[0].into(),
                p[1].into(),
                p[2].into(),
            ));
            [q.x as f32, q.y as f32, q.z as f32]
        })
        .collect();
    let xyz = dir.join("scene.xyz");
    write_xyz(&xyz, &in_camera);
    let [qx, qy, qz, qw] = camera_from_world.quat_xyzw();
    let t = camera_from_world.translation;
    let pose = format!("{},{},{},{qx},{qy},{qz},{qw}", t.x, t.y, t.z);
    let out = dir.join("grasps.json");
    let output = boxgrasp(&[
        "scene",
        xyz.to_str().unwrap(),
        "--camera-from-world",
        &pose,
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(output.status.code(), Some(0), "{}", text(&output));
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(json["seen_space"], "projected");
    let grasps = json["objects"][0]["grasps"].as_array().unwrap();
    assert!(!grasps.is_empty());
    for g in grasps {
        let z = g["world_from_hand"]["position"][2].as_f64().unwrap();
        assert!(z > 0.0, "{g}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Exit code 1 and a message containing `expected`.
#[test]
fn a_pcd_on_stdin_keeps_its_viewpoint_and_gives_the_same_grasps() {
    use std::io::Write;
    let dir = dir("stdin");
    let pcd = make_scene(&dir, &[]);
    let from_file = boxgrasp(&["scene", pcd.to_str().unwrap()]);
    assert_eq!(from_file.status.code(), Some(0), "{}", text(&from_file));
    let mut child = Command::new(env!("CARGO_BIN_EXE_boxgrasp"))
        .args(["scene", "-"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    child.stdin.take().unwrap().write_all(&std::fs::read(&pcd).unwrap()).unwrap();
    let from_stdin = child.wait_with_output().unwrap();
    assert_eq!(from_stdin.status.code(), Some(0), "{}", text(&from_stdin));
    let grasps = |output: &Output| {
        let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        // The VIEWPOINT places the world: the grasps have world poses.
        assert!(json["objects"][0]["grasps"][0]["world_from_hand"].is_object());
        json["objects"][0]["grasps"].clone()
    };
    assert_eq!(grasps(&from_file), grasps(&from_stdin));
    std::fs::remove_dir_all(&dir).unwrap();
}

fn refused(args: &[&str], expected: &str) {
    let output = boxgrasp(args);
    let all = text(&output);
    assert_eq!(output.status.code(), Some(1), "{args:?}: {all}");
    assert!(all.contains(expected), "{args:?}: expected `{expected}` in {all}");
    assert!(!all.contains("panicked"), "{all}");
}

#[test]
fn bad_scenes_are_refused_with_what_to_do() {
    let dir = dir("bad");
    let path = |name: &str| dir.join(name).to_str().unwrap().to_string();
    // Every point NaN.
    std::fs::write(path("nan.xyz"), "nan nan nan\nnan 1 2\n").unwrap();
    refused(&["scene", &path("nan.xyz")], "no finite points");
    // A table alone: nothing stands on it.
    let table: Vec<[f32; 3]> = (0..2500)
        .map(|i| [(i % 50) as f32 * 0.01 - 0.25, 0.3, 0.8 + (i / 50) as f32 * 0.01])
        .collect();
    write_xyz(Path::new(&path("table.xyz")), &table);
    refused(&["scene", &path("table.xyz")], "nothing stands on the support plane");
    // The table and three points above it: no cluster big enough.
    let mut three = table.clone();
    three.extend([[0.0, 0.2, 1.0], [0.01, 0.2, 1.0], [0.0, 0.21, 1.0]]);
    write_xyz(Path::new(&path("three.xyz")), &three);
    refused(&["scene", &path("three.xyz")], "no object on the support");
    // A wall facing the camera and nothing else: no plane near up (the camera's -y).
    let wall: Vec<[f32; 3]> =
        (0..2500).map(|i| [(i % 50) as f32 * 0.01, (i / 50) as f32 * 0.01, 1.0]).collect();
    write_xyz(Path::new(&path("wall.xyz")), &wall);
    refused(&["scene", &path("wall.xyz")], "no support plane");
    // Millimetres read as metres.
    let mm: Vec<[f32; 3]> = table.iter().map(|p| p.map(|v| v * 1000.0)).collect();
    write_xyz(Path::new(&path("mm.xyz")), &mm);
    refused(&["scene", &path("mm.xyz")], "pass --units mm");
    // A crop that leaves nothing.
    refused(&["scene", &path("table.xyz"), "--crop", "5,5,5,6,6,6"], "the crop leaves no point");
    // A cluster id that does not exist; too many points.
    refused(&["scene", &path("table.xyz"), "--max-points", "100"], "--max-points");
    // A camera pose that is not a rotation is a usage error (exit 2).
    let output = boxgrasp(&["scene", &path("table.xyz"), "--camera-from-world", "0,0,0,0,0,0,2"]);
    assert_eq!(output.status.code(), Some(2), "{}", text(&output));
    assert!(text(&output).contains("not a rotation"), "{}", text(&output));
    std::fs::remove_dir_all(&dir).unwrap();
}
