//! `boxgrasp info` end to end: output, JSON, and one-line errors with a failing exit code.

use crate::scratch::scratch_dir;
use std::process::{Command, Output};

fn boxgrasp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("run boxgrasp")
}

fn stdout(output: &Output) -> String {
    String::from_utf8_lossy(&output.stdout).into_owned()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn info_json_on_the_builtin_mug() {
    let output = boxgrasp(&["info", "builtin:mug", "--json"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let info: serde_json::Value = serde_json::from_str(&stdout(&output)).unwrap();
    assert!(info["points"].as_u64().unwrap() > 1000);
    assert!(info["triangles"].as_u64().unwrap() > 1000);
    assert_eq!(info["units_assumed"], "metres");
    assert_eq!(info["format"], "builtin");
    assert_eq!(info["dropped_non_finite"], 0);
    assert_eq!(info["up"], serde_json::json!([0.0, 0.0, 1.0]));
    let min = info["bounds_min"].as_array().unwrap();
    let max = info["bounds_max"].as_array().unwrap();
    let height = max[2].as_f64().unwrap() - min[2].as_f64().unwrap();
    assert!((height - 0.10).abs() < 1e-9, "height {height}");
}

#[test]
fn info_text_and_builtin_list() {
    let output = boxgrasp(&["info", "builtin:pot"]);
    assert!(output.status.success());
    let text = stdout(&output);
    let lines =
        ["format      builtin", "points", "mesh", "bounds min", "units       metres", "dropped"];
    for line in lines {
        assert!(text.contains(line), "`{line}` missing in:\n{text}");
    }
    let list = boxgrasp(&["info", "builtin:list"]);
    assert!(list.status.success());
    for name in ["builtin:mug", "builtin:pot", "builtin:plate", "builtin:bowl", "builtin:box"] {
        assert!(stdout(&list).contains(name), "{name} not listed");
    }
}

#[test]
fn bad_input_is_one_line_and_a_failing_exit_code() {
    let dir = scratch_dir("cli-test");
    let truncated = dir.join("truncated.ply");
    std::fs::write(
        &truncated,
        b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000000\nproperty float x\n\
          property float y\nproperty float z\nend_header\n\x00\x00",
    )
    .unwrap();
    let missing = dir.join("missing.stl");
    for (path, expected) in [
        (truncated.to_str().unwrap(), "1000000000000"),
        (missing.to_str().unwrap(), "no such file"),
        ("builtin:teapot", "builtin:mug"),
    ] {
        let output = boxgrasp(&["info", path]);
        assert_eq!(output.status.code(), Some(1), "{path}");
        let message = stderr(&output);
        assert_eq!(message.lines().count(), 1, "{message}");
        assert!(message.starts_with("error: ") && message.contains(path), "{message}");
        assert!(message.contains(expected), "{message}");
    }
    // A flag value clap refuses is a usage error: exit code 2.
    let output = boxgrasp(&["info", "builtin:mug", "--up", "sideways"]);
    assert_eq!(output.status.code(), Some(2));
    assert!(stderr(&output).contains("not an up axis"));
}

/// Issue 15 part 2: `--max-points` on every command that reads an object, and paths that are
/// not regular files, refused as one line naming the file, exit code 1, without blocking.
#[cfg(unix)]
#[test]
fn max_points_and_non_regular_files_are_one_line_errors() {
    let dir = scratch_dir("cli-bounds");
    let cloud = dir.join("tetra.xyz");
    std::fs::write(&cloud, "0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n").unwrap();
    let cloud = cloud.to_str().unwrap();
    let svg = dir.join("out.svg");
    for args in [
        vec!["info", cloud],
        vec!["decompose", cloud],
        vec!["plan", cloud],
        vec!["render", cloud, "--out", svg.to_str().unwrap()],
        vec!["evaluate", cloud],
    ] {
        let output = boxgrasp(&[&args[..], &["--max-points", "3"]].concat());
        assert_eq!(output.status.code(), Some(1), "{args:?}");
        let message = stderr(&output);
        assert_eq!(message.lines().count(), 1, "{args:?}: {message}");
        let expected = format!("error: {cloud}: line 4: more than 3 points");
        assert!(message.starts_with(&expected), "{args:?}: {message}");
        assert!(message.contains("--max-points N"), "{args:?}: {message}");
    }
    assert!(boxgrasp(&["info", cloud, "--max-points", "4"]).status.success());

    let folder = dir.join("folder.ply");
    std::fs::create_dir_all(&folder).unwrap();
    let fifo = dir.join("pipe.pcd");
    let _ = std::fs::remove_file(&fifo);
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for (path, expected) in [
        (folder.to_str().unwrap(), "a folder, not a regular file"),
        (fifo.to_str().unwrap(), "a FIFO (named pipe), not a regular file"),
        ("/dev/zero", "a character device, not a regular file"),
    ] {
        let output = boxgrasp(&["info", path]);
        assert_eq!(output.status.code(), Some(1), "{path}");
        let message = stderr(&output);
        assert_eq!(message.lines().count(), 1, "{message}");
        assert!(message.starts_with(&format!("error: {path}: {expected}")), "{message}");
    }
}

#[test]
fn help_and_version() {
    assert!(boxgrasp(&["--version"]).status.success());
    for command in ["info", "decompose", "plan", "simulate", "evaluate", "render"] {
        let output = boxgrasp(&[command, "--help"]);
        assert!(output.status.success(), "{command} --help");
    }
    let help = stdout(&boxgrasp(&["info", "--help"]));
    for flag in ["--units", "--up", "--sample", "--sample-seed", "--json"] {
        assert!(help.contains(flag), "{flag} missing in info --help");
    }
}

#[test]
fn up_takes_an_axis_with_its_sign_as_written_or_any_vector() {
    let up = |value: &str| {
        let o = boxgrasp(&["info", "builtin:box", "--json", "--up", value]);
        assert_eq!(o.status.code(), Some(0), "{value}: {}", String::from_utf8_lossy(&o.stderr));
        let json: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
        json["up"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect::<Vec<_>>()
    };
    assert_eq!(up("-y"), [0.0, -1.0, 0.0]);
    let v = up("0,-0.92,0.40");
    assert!((v[1] - -0.92 / 0.92f64.hypot(0.4)).abs() < 1e-9, "{v:?}");
    for bad in ["0,0,0", "1,2", "up"] {
        let o = boxgrasp(&["info", "builtin:box", "--up", bad]);
        assert_eq!(o.status.code(), Some(2), "{bad}");
    }
}
