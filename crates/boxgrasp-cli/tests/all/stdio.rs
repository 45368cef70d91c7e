//! `-` as stdin for the object and as stdout for every output flag; temporary output files
//! removed when a run is killed (issue 15).

use crate::scratch::scratch_dir;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn boxgrasp(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("the binary runs")
}

/// Run with `input` on stdin.
fn boxgrasp_with_stdin(args: &[&str], input: &[u8]) -> Output {
    let mut child = Command::new(env!("CARGO_BIN_EXE_boxgrasp"))
        .args(args)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("the binary runs");
    let mut stdin = child.stdin.take().unwrap();
    // The binary may refuse before reading it all: a broken pipe is no failure here.
    let _ = stdin.write_all(input);
    drop(stdin);
    child.wait_with_output().unwrap()
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

fn temp_dir(name: &str) -> PathBuf {
    scratch_dir(&format!("stdio-{name}"))
}

fn names_in(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    names
}

/// A tetrahedron and a far point in each text and binary format, made here.
fn tetra_ply() -> Vec<u8> {
    b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n\
      property float z\nend_header\n0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n"
        .to_vec()
}

fn tetra_stl_binary() -> Vec<u8> {
    let corners = [[0.0f32, 0.0, 0.0], [0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.1]];
    let faces = [[0, 2, 1], [0, 1, 3], [0, 3, 2], [1, 2, 3]];
    let mut bytes = vec![0u8; 80];
    bytes.extend(4u32.to_le_bytes());
    for f in faces {
        bytes.extend([0u8; 12]);
        for i in f {
            bytes.extend(corners[i].iter().flat_map(|c| c.to_le_bytes()));
        }
        bytes.extend([0u8; 2]);
    }
    bytes
}

#[test]
fn an_object_is_read_from_stdin_and_its_format_told_by_content_or_given() {
    let xyz = b"0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n".as_slice();
    let obj = b"# tetra\nv 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.1\nf 1 3 2\n".as_slice();
    let cases: [(&[u8], &[&str]); 5] = [
        (&tetra_ply(), &[]),
        (&tetra_stl_binary(), &[]),
        (obj, &[]),
        (xyz, &["--format", "xyz"]),
        (b"4\n0 0 0\n0.1 0 0\n0 0.1 0\n0 0 0.1\n", &["--format", "shl"]),
    ];
    for (input, extra) in cases {
        let args: Vec<&str> =
            ["info", "-", "--json", "--up", "z"].iter().chain(extra).copied().collect();
        let output = boxgrasp_with_stdin(&args, input);
        assert!(output.status.success(), "{extra:?}: {}", stderr(&output));
        let json: serde_json::Value = serde_json::from_slice(&output.stdout).unwrap();
        assert_eq!(json["points"], 4, "{extra:?}");
        assert_eq!(json["source"], "-");
    }
    // Bare numbers have no mark of their format: the error says to give it.
    let output = boxgrasp_with_stdin(&["info", "-"], xyz);
    assert_eq!(output.status.code(), Some(1));
    let e = stderr(&output);
    assert!(e.contains("cannot tell the format of stdin") && e.contains("--format"), "{e}");
    // `--format` also overrides an extension.
    let dir = temp_dir("format");
    let odd = dir.join("points.dat");
    std::fs::write(&odd, xyz).unwrap();
    let output = boxgrasp(&["info", odd.to_str().unwrap(), "--format", "xyz"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let output = boxgrasp(&["info", odd.to_str().unwrap()]);
    assert_eq!(output.status.code(), Some(1));
    assert!(stderr(&output).contains("--format"), "{}", stderr(&output));
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn every_output_flag_takes_dash_for_stdout_and_writes_no_file_named_dash() {
    let dir = temp_dir("stdout");
    let run = |args: &[&str]| {
        let output = Command::new(env!("CARGO_BIN_EXE_boxgrasp"))
            .args(args)
            .current_dir(&dir)
            .output()
            .unwrap();
        assert!(output.status.success(), "{args:?}: {}", stderr(&output));
        output
    };
    let json = |output: &Output| -> serde_json::Value {
        serde_json::from_slice(&output.stdout).expect("stdout is the JSON alone")
    };
    let plan = run(&["plan", "builtin:mug", "--boxes", "1", "--per-box", "4", "--out", "-"]);
    assert_eq!(json(&plan)["method"], "mvbb");
    assert!(stderr(&plan).contains("poses kept"), "{}", stderr(&plan));
    let scene = run(&[
        "plan",
        "builtin:mug",
        "--boxes",
        "2",
        "--per-box",
        "2",
        "--out",
        "p.json",
        "--scene",
        "-",
    ]);
    assert!(scene.stdout.starts_with(b"glTF"));
    assert!(stderr(&scene).contains("wrote p.json"), "{}", stderr(&scene));
    let decompose = run(&["decompose", "builtin:mug", "--json", "-"]);
    assert!(json(&decompose)["boxes"].is_array());
    let scene = run(&["decompose", "builtin:mug", "--scene", "-"]);
    assert!(scene.stdout.starts_with(b"glTF"));
    assert!(stderr(&scene).contains("boxes for"), "{}", stderr(&scene));
    let png = run(&["render", "builtin:mug", "-o", "-", "--out-format", "png"]);
    assert!(png.stdout.starts_with(b"\x89PNG"));
    let svg = run(&["render", "builtin:mug", "-o", "-", "--out-format", "svg"]);
    assert!(String::from_utf8_lossy(&svg.stdout).contains("<svg"));
    let results = run(&[
        "simulate",
        "builtin:mug",
        "--grasps",
        "p.json",
        "--criterion",
        "release",
        "--out",
        "-",
    ]);
    assert_eq!(json(&results)["trials"].as_array().unwrap().len(), 4);
    assert!(stderr(&results).contains("held"), "{}", stderr(&results));
    assert_eq!(names_in(&dir), ["p.json"]);

    // Refused before the work: a figure on stdout needs its format; two outputs on stdout.
    for (args, expected) in [
        (&["render", "builtin:mug", "-o", "-"][..], "--out-format"),
        (&["plan", "builtin:mug", "--scene", "-"][..], "both go to stdout"),
        (&["decompose", "builtin:mug", "--json", "-", "--scene", "-"][..], "both go to stdout"),
    ] {
        let output = boxgrasp(args);
        assert_eq!(output.status.code(), Some(1), "{args:?}");
        assert!(stderr(&output).contains(expected), "{args:?}: {}", stderr(&output));
        assert!(output.stdout.is_empty(), "{args:?}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// SIGTERM or SIGINT to a long `simulate`: its reserved output files are removed, and it ends as
/// killed by the signal.
#[cfg(unix)]
#[test]
fn a_killed_simulate_leaves_no_temporary_file() {
    use std::os::unix::process::ExitStatusExt;
    let dir = temp_dir("signal");
    let grasps = dir.join("grasps.json");
    let planned = boxgrasp(&["plan", "builtin:mug", "--out", grasps.to_str().unwrap()]);
    assert!(planned.status.success(), "{}", stderr(&planned));
    for (signal, number) in [("TERM", 15), ("INT", 2)] {
        // A signal this process ignores (a shell's background job ignores SIGINT) stays ignored
        // in the child, as boxgrasp leaves an ignored signal alone: nothing to check then.
        if ignored_here(number) {
            eprintln!("SIG{signal} is ignored by this test process: its case is skipped");
            continue;
        }
        let mut child = Command::new(env!("CARGO_BIN_EXE_boxgrasp"))
            .args(["simulate", "builtin:mug", "--grasps", "grasps.json", "--threads", "1"])
            .args(["--out", "results.json", "--scene", "scene.glb"])
            .current_dir(&dir)
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // 200 trials on one thread take a minute: the temporary files are there long before.
        let tmp = |dir: &Path| names_in(dir).into_iter().filter(|n| n.ends_with(".tmp")).count();
        let mut waited = 0;
        while tmp(&dir) < 2 {
            assert!(child.try_wait().unwrap().is_none(), "simulate ended before being killed");
            assert!(waited < 600, "no temporary file after 60 s");
            std::thread::sleep(std::time::Duration::from_millis(100));
            waited += 1;
        }
        let sent = Command::new("kill")
            .args([format!("-{signal}"), child.id().to_string()])
            .status()
            .unwrap();
        assert!(sent.success());
        let status = child.wait().unwrap();
        assert!(!status.success());
        assert_eq!(status.signal(), Some(number), "{status:?}");
        assert_eq!(names_in(&dir), ["grasps.json"], "SIG{signal}");
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// Whether this process ignores `signal` (inherited by every child it spawns).
#[cfg(unix)]
fn ignored_here(signal: i32) -> bool {
    // SAFETY: sigaction with a null new action only reads the current one.
    unsafe {
        let mut old: libc::sigaction = std::mem::zeroed();
        libc::sigaction(signal, std::ptr::null(), &mut old) == 0
            && old.sa_sigaction == libc::SIG_IGN
    }
}

#[test]
fn a_failed_run_removes_the_files_it_reserved() {
    let dir = temp_dir("failed");
    // The grasps file is not JSON: simulate fails after reserving its outputs.
    std::fs::write(dir.join("grasps.json"), b"not json").unwrap();
    let output = Command::new(env!("CARGO_BIN_EXE_boxgrasp"))
        .args(["simulate", "builtin:mug", "--grasps", "grasps.json", "--out", "r.json"])
        .current_dir(&dir)
        .output()
        .unwrap();
    assert_eq!(output.status.code(), Some(1), "{}", stderr(&output));
    assert_eq!(names_in(&dir), ["grasps.json"]);
    std::fs::remove_dir_all(&dir).unwrap();
}
