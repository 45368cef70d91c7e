//! `boxgrasp render` end to end: bad output paths fail before any work and leave nothing.

use std::process::Command;

fn boxgrasp(args: &[&str]) -> (bool, String) {
    let output =
        Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("boxgrasp runs");
    (output.status.success(), String::from_utf8_lossy(&output.stderr).into_owned())
}

#[test]
fn an_unknown_extension_is_refused_before_reading_the_object() {
    let dir = std::env::temp_dir().join(format!("boxgrasp-render-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("figure.jpg");
    let (ok, stderr) = boxgrasp(&["render", "no-such-object.ply", "--out", out.to_str().unwrap()]);
    assert!(!ok);
    assert!(
        stderr.contains("unknown output format") && stderr.contains(".png or .svg"),
        "{stderr}"
    );
    assert!(!out.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn results_need_a_grasps_file() {
    let (ok, stderr) = boxgrasp(&["render", "x.ply", "--results", "r.json", "--out", "f.png"]);
    assert!(!ok);
    assert!(stderr.contains("--grasps"), "{stderr}");
}
