//! `boxgrasp decompose` end to end: table, JSON to stdout and to a file, orders, bad parameters.

use crate::scratch::scratch_dir;
use std::process::Command;

fn boxgrasp(args: &[&str]) -> (Option<i32>, String, String) {
    let output =
        Command::new(env!("CARGO_BIN_EXE_boxgrasp")).args(args).output().expect("boxgrasp runs");
    (
        output.status.code(),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn json(args: &[&str]) -> serde_json::Value {
    let (code, stdout, stderr) = boxgrasp(args);
    assert_eq!(code, Some(0), "{stderr}");
    serde_json::from_str(&stdout).expect("JSON on stdout")
}

#[test]
fn the_pot_gives_handle_and_body_with_the_papers_settings() {
    let args = ["decompose", "builtin:pot", "--fit", "pca", "--criterion", "area", "-t", "0.9"];
    let v = json(&[&args[..], &["--min-volume", "1e-5", "--json", "-", "--indices"]].concat());
    let points = v["points"].as_u64().unwrap() as usize;
    let boxes = v["boxes"].as_array().unwrap();
    assert_eq!(boxes.len(), 2);
    let mut seen = vec![false; points];
    for (id, b) in boxes.iter().enumerate() {
        assert_eq!(b["id"].as_u64(), Some(id as u64));
        assert_eq!(b["depth"].as_u64(), Some(1));
        let h: Vec<f64> =
            b["half_extents"].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(h[0] >= h[1] && h[1] >= h[2] && h[2] > 0.0);
        let volume = b["volume"].as_f64().unwrap();
        assert!((volume - 8.0 * h[0] * h[1] * h[2]).abs() < 1e-12);
        let rows = b["rotation"].as_array().unwrap();
        assert_eq!(rows.len(), 3);
        let indices = b["point_indices"].as_array().unwrap();
        assert_eq!(indices.len() as u64, b["point_count"].as_u64().unwrap());
        for i in indices {
            let i = i.as_u64().unwrap() as usize;
            assert!(!seen[i]);
            seen[i] = true;
        }
    }
    assert!(seen.iter().all(|s| *s), "the boxes partition the points");
    // Outermost first: the handle.
    assert!(boxes[0]["volume"].as_f64().unwrap() < boxes[1]["volume"].as_f64().unwrap());
    let largest = json(&[&args[..], &["--order", "largest", "--json", "-"]].concat());
    assert!(largest["boxes"][0]["volume"].as_f64() > largest["boxes"][1]["volume"].as_f64());
    assert!(largest["boxes"][0].get("point_indices").is_none());
}

#[test]
fn table_and_json_file() {
    let dir = scratch_dir("decompose-cli");
    let out = dir.join("boxes.json");
    let (code, stdout, stderr) =
        boxgrasp(&["decompose", "builtin:mug", "--json", out.to_str().unwrap()]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stdout.contains("boxes for") && stdout.contains("volume cm^3"), "{stdout}");
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&out).unwrap()).unwrap();
    assert_eq!(v["fit"], "min-volume");
    assert!(!v["boxes"].as_array().unwrap().is_empty());
    let node = v["boxes"][0]["node_id"].as_u64().unwrap().to_string();
    let chosen = json(&["decompose", "builtin:mug", "--order", &node, "--json", "-"]);
    assert_eq!(chosen["boxes"][0]["node_id"].as_u64().unwrap().to_string(), node);
    std::fs::remove_dir_all(&dir).unwrap();
}

#[test]
fn bad_parameters_are_usage_errors() {
    // A value the flag's parser refuses is clap's usage error (2); one the library refuses, 1.
    for (args, expected, exit) in [
        (vec!["-t", "0"], "(0, 1]", 1),
        (vec!["-t", "1.5"], "(0, 1]", 1),
        (vec!["--min-volume", "-1"], "m^3", 1),
        (vec!["--min-points", "-3"], "--min-points", 2),
        (vec!["--order", "closest:1,2"], "X,Y,Z", 2),
        (vec!["--order", "999"], "not a leaf", 1),
    ] {
        let (code, _, stderr) = boxgrasp(&[&["decompose", "builtin:pot"][..], &args].concat());
        assert_eq!(code, Some(exit), "{args:?}");
        assert!(stderr.contains(expected), "{args:?}: {stderr}");
    }
    let dir = std::env::temp_dir().join("boxgrasp-no-such-dir-for-decompose").join("x.json");
    let (code, _, stderr) =
        boxgrasp(&["decompose", "builtin:pot", "--json", dir.to_str().unwrap()]);
    // Refused before the work, when its temporary file is made.
    assert!(code == Some(1) && stderr.contains("does not exist"), "{stderr}");
}
