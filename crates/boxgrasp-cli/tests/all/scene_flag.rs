//! `--scene PATH.glb` of `decompose`, `plan` and `simulate`: a valid GLB with the named nodes,
//! and a wrong extension refused before any work.

use crate::scratch::scratch_dir;
use std::path::{Path, PathBuf};
use std::process::Command;

fn boxgrasp(args: &[&str]) -> (Option<i32>, String) {
    let output =
        Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("boxgrasp runs");
    let text = String::from_utf8_lossy(&output.stderr).into_owned()
        + &String::from_utf8_lossy(&output.stdout);
    (output.status.code(), text)
}

/// The node names of a GLB file, after checking its header and chunk lengths.
fn glb_node_names(path: &Path) -> Vec<String> {
    let bytes = std::fs::read(path).unwrap();
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap()) as usize;
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(8), bytes.len());
    let json_len = u32_at(12);
    assert_eq!(&bytes[16..20], b"JSON");
    let bin_at = 20 + json_len;
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_at + 8 + u32_at(bin_at), bytes.len());
    let json: serde_json::Value = serde_json::from_slice(&bytes[20..bin_at]).unwrap();
    json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["name"].as_str().unwrap().to_string())
        .collect()
}

fn temp_dir(name: &str) -> PathBuf {
    scratch_dir(&format!("scene-{name}"))
}

#[test]
fn decompose_plan_and_simulate_write_scenes() {
    let dir = temp_dir("all");
    let s = |name: &str| dir.join(name).to_str().unwrap().to_string();

    let (code, out) = boxgrasp(&["decompose", "builtin:mug", "--scene", &s("boxes.glb")]);
    assert_eq!(code, Some(0), "{out}");
    let names = glb_node_names(&dir.join("boxes.glb"));
    assert!(
        names.contains(&"object_points".into()) && names.contains(&"box_0".into()),
        "{names:?}"
    );

    let (code, out) = boxgrasp(&[
        "plan",
        "builtin:mug",
        "--boxes",
        "1",
        "--per-box",
        "2",
        "--out",
        &s("grasps.json"),
        "--scene",
        &s("plan.glb"),
    ]);
    assert_eq!(code, Some(0), "{out}");
    let names = glb_node_names(&dir.join("plan.glb"));
    assert!(names.contains(&"pose_0".into()) && names.contains(&"pose_1".into()), "{names:?}");

    let (code, out) = boxgrasp(&[
        "simulate",
        "builtin:mug",
        "--grasps",
        &s("grasps.json"),
        "--criterion",
        "authors",
        "--scene",
        &s("sim.glb"),
    ]);
    assert_eq!(code, Some(0), "{out}");
    let bytes = std::fs::read(dir.join("sim.glb")).unwrap();
    let text = String::from_utf8_lossy(&bytes);
    assert!(text.contains("\"outcome\":\""), "pose outcomes missing from the simulate scene");
    assert!(glb_node_names(&dir.join("sim.glb")).contains(&"pose_1".into()));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn a_scene_path_that_is_not_glb_is_refused_first() {
    let dir = temp_dir("bad");
    let bad = dir.join("scene.gltf");
    for command in ["decompose", "plan"] {
        let (code, out) = boxgrasp(&[command, "builtin:mug", "--scene", bad.to_str().unwrap()]);
        assert_eq!(code, Some(1));
        assert!(out.contains(".glb"), "{command}: {out}");
    }
    let (code, out) = boxgrasp(&[
        "simulate",
        "builtin:mug",
        "--grasps",
        "missing.json",
        "--scene",
        bad.to_str().unwrap(),
    ]);
    assert!(code == Some(1) && out.contains(".glb"), "{out}");
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0);
    std::fs::remove_dir_all(&dir).unwrap();
}
