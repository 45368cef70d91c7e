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

#[test]
fn the_hand_is_drawn_as_its_links_with_hand_shape_links() {
    let dir = temp_dir("links");
    let grasps = dir.join("grasps.json");
    let g = grasps.to_str().unwrap();
    let (code, stderr) = boxgrasp(&["plan", "builtin:mug", "--per-box", "1", "--out", g]);
    assert_eq!(code, Some(0), "{stderr}");
    let mut sizes = Vec::new();
    for shape in ["collision", "links"] {
        let out = dir.join(format!("{shape}.svg"));
        let (code, stderr) = boxgrasp(&[
            "render",
            "builtin:mug",
            "--grasps",
            g,
            "--max-poses",
            "1",
            "--view",
            "front",
            "--hand-shape",
            shape,
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, Some(0), "{stderr}");
        let svg = std::fs::read_to_string(&out).unwrap();
        // Each box is 12 edges, drawn as one polyline each where inside the plot.
        sizes.push(svg.matches("<polyline").count());
    }
    // The collision boxes of softhand are a few; the links are the palm and 19 phalanges.
    assert!(sizes[1] >= sizes[0] + 12 * 10, "polylines {sizes:?}");
    std::fs::remove_dir_all(&dir).unwrap();
}
