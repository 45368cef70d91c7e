use super::*;
use crate::test_scratch::scratch_dir;

fn corner_z_range(b: &HandBox) -> (f64, f64) {
    let r = b.hand_from_box.rotation_matrix();
    let reach = (r.row(2).abs()).dot(b.half_extents);
    let z = b.hand_from_box.translation.z;
    (z - reach, z + reach)
}

#[test]
fn every_preset_loads_and_is_named_after_itself() {
    for name in PRESET_NAMES {
        let hand = load_hand(name).unwrap();
        assert_eq!(hand.name, name);
        assert!(hand.standoff_m > 0.0);
        assert!(hand.finger_width_m > 0.0);
        assert!(!hand.frame.is_empty());
        for b in &hand.boxes {
            assert!(b.half_extents.min_element() > 0.0, "{name}/{}", b.name);
        }
    }
}

#[test]
fn softhand_paper_has_the_authors_six_boxes() {
    let hand = load_hand("softhand-paper").unwrap();
    let names: Vec<&str> = hand.boxes.iter().map(|b| b.name.as_str()).collect();
    assert_eq!(names, ["palm", "little", "ring", "middle", "index", "thumb"]);
    let palm = &hand.boxes[0];
    assert_eq!(palm.hand_from_box.translation, Vec3::new(-0.010, -0.041, -0.014));
    assert!((palm.half_extents - Vec3::new(0.055, 0.056, 0.014)).length() < 1e-12);
    // The little finger's box is turned +20 degrees about the palm normal: its length axis leans
    // towards -x, away from the middle finger.
    let little_y = hand.boxes[1].hand_from_box.rotation_matrix().y_axis;
    let expected = Vec3::new(-(20f64.to_radians().sin()), 20f64.to_radians().cos(), 0.0);
    assert!((little_y - expected).length() < 1e-12);
    // The thumb keeps the given matrix (columns are its axes).
    let thumb = hand.boxes[5].hand_from_box.rotation_matrix();
    assert!((thumb.row(0) - Vec3::new(-0.174881, 0.906308, 0.384737)).length() < 1e-5);
    assert!((thumb.row(2) - Vec3::new(-0.910366, 0.0, -0.413803)).length() < 1e-5);
    // Palm and fingers sit behind the palm surface.
    for b in &hand.boxes[..5] {
        let (lo, hi) = corner_z_range(b);
        assert!((lo + 0.028).abs() < 1e-9 && hi.abs() < 1e-9, "{}: {lo} {hi}", b.name);
    }
}

#[test]
fn softhand_urdf_is_converted_into_the_planner_frame() {
    let urdf = load_hand("softhand-urdf").unwrap();
    let paper = load_hand("softhand-paper").unwrap();
    let by_name = |h: &HandModel, n: &str| h.boxes.iter().find(|b| b.name == n).unwrap().clone();
    // The palm's front face lies on the palm surface (URDF x = 11.55 mm, origin at 11.6 mm).
    let (_, palm_front) = corner_z_range(&by_name(&urdf, "palm"));
    assert!(palm_front.abs() < 1e-4, "{palm_front}");
    // Thumb on +x and fingers along +y, as in the paper's frame; the thumbs nearly coincide.
    let thumb = by_name(&urdf, "thumb").hand_from_box.translation;
    let paper_thumb = by_name(&paper, "thumb").hand_from_box.translation;
    assert!(thumb.x > 0.05 && (thumb.y - paper_thumb.y).abs() < 1e-3);
    for finger in ["index", "middle", "ring", "little"] {
        let b = by_name(&urdf, finger);
        assert!(b.hand_from_box.translation.y > 0.0);
        // The finger's length axis runs along +y and its thickness along the palm normal.
        let r = b.hand_from_box.rotation_matrix();
        assert!(r.y_axis.y > 0.99 && (r.z_axis - Vec3::Z).length() < 1e-12);
    }
    // The index leans towards the thumb, the little finger away from it.
    assert!(by_name(&urdf, "index").hand_from_box.rotation_matrix().y_axis.x > 0.08);
    assert!(by_name(&urdf, "little").hand_from_box.rotation_matrix().y_axis.x < -0.08);
}

const GOOD: &str = r#"
name = "test-hand"
frame = "test frame"
standoff_m = 0.004

[[boxes]]
name = "palm"
center_m = [0.0, 0.0, -0.01]
size_m = [0.1, 0.1, 0.02]
rpy_deg = [0.0, 0.0, 90.0]

[simulation]
anything = { goes = "here" }
"#;

#[test]
fn a_file_with_rpy_and_a_simulation_table_parses() {
    let hand = parse_hand_toml(GOOD, "test").unwrap();
    assert_eq!(hand.standoff_m, 0.004);
    // Without finger_width_m, the smallest box side stands in.
    assert!((hand.finger_width_m - 0.02).abs() < 1e-12);
    let x = hand.boxes[0].hand_from_box.rotation_matrix().x_axis;
    assert!((x - Vec3::Y).length() < 1e-12);
    assert!(hand.simulation.unwrap().as_toml().contains("anything"));
}

#[test]
fn a_hand_file_on_disk_loads() {
    let dir = scratch_dir("hand");
    let path = dir.join("hand.toml");
    std::fs::write(&path, GOOD).unwrap();
    let hand = load_hand(path.to_str().unwrap()).unwrap();
    assert_eq!(hand.name, "test-hand");
    std::fs::remove_dir_all(&dir).unwrap();
}

fn hand_error(result: crate::Result<HandModel>) -> String {
    match result {
        Err(e @ Error::Hand { .. }) => e.to_string(),
        other => panic!("expected a hand error, got {other:?}"),
    }
}

#[test]
fn an_unknown_name_lists_the_presets() {
    let message = hand_error(load_hand("softhand"));
    for name in PRESET_NAMES {
        assert!(message.contains(name), "{message}");
    }
    assert!(hand_error(load_hand("/no/such/hand.toml")).contains("no such file"));
}

/// Issue 15 part 2: a hand "file" that is a folder, a device or a FIFO is refused, never read.
#[cfg(unix)]
#[test]
fn a_hand_path_that_is_not_a_regular_file_is_refused() {
    let dir = scratch_dir("hand-bounds");
    let folder = dir.join("folder.toml");
    std::fs::create_dir_all(&folder).unwrap();
    let fifo = dir.join("pipe.toml");
    assert!(std::process::Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    for (path, expected) in [
        (folder.to_str().unwrap(), "a folder, not a regular file"),
        (fifo.to_str().unwrap(), "a FIFO (named pipe), not a regular file"),
        ("/dev/zero", "a character device, not a regular file"),
    ] {
        let message = hand_error(load_hand(path));
        assert_eq!(message, format!("hand {path}: {expected}"));
    }
}

#[test]
fn a_missing_field_is_named() {
    let text = GOOD.replace("standoff_m = 0.004\n", "");
    assert!(hand_error(parse_hand_toml(&text, "t")).contains("standoff_m"));
    let text = GOOD.replace("size_m = [0.1, 0.1, 0.02]\n", "");
    assert!(hand_error(parse_hand_toml(&text, "t")).contains("size_m"));
}

#[test]
fn bad_numbers_say_what_to_fix() {
    let negative = GOOD.replace("[0.1, 0.1, 0.02]", "[0.1, -0.1, 0.02]");
    assert!(hand_error(parse_hand_toml(&negative, "t")).contains("size_m"));
    let zero = GOOD.replace("[0.1, 0.1, 0.02]", "[0.1, 0.0, 0.02]");
    assert!(hand_error(parse_hand_toml(&zero, "t")).contains("> 0"));
    let standoff = GOOD.replace("0.004", "-0.004");
    assert!(hand_error(parse_hand_toml(&standoff, "t")).contains("standoff_m"));
    let typo = GOOD.replace("center_m", "centre_m");
    assert!(hand_error(parse_hand_toml(&typo, "t")).contains("centre_m"));
}

#[test]
fn a_rotation_that_is_not_one_is_refused() {
    let skewed = GOOD.replace(
        "rpy_deg = [0.0, 0.0, 90.0]",
        "rotation_rows = [[1.0, 0.2, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
    );
    assert!(hand_error(parse_hand_toml(&skewed, "t")).contains("not a rotation"));
    let mirror = GOOD.replace(
        "rpy_deg = [0.0, 0.0, 90.0]",
        "rotation_rows = [[-1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
    );
    assert!(hand_error(parse_hand_toml(&mirror, "t")).contains("determinant"));
    let two = GOOD.replace(
        "rpy_deg = [0.0, 0.0, 90.0]",
        "rpy_deg = [0.0, 0.0, 90.0]\naxis_angle = { axis = [0.0, 0.0, 1.0], angle_deg = 3.0 }",
    );
    assert!(hand_error(parse_hand_toml(&two, "t")).contains("at most one"));
}

#[test]
fn the_documented_example_parses() {
    let doc = include_str!("../../../../docs/hand-format.md");
    let start = doc.find("```toml\n").expect("a toml example") + "```toml\n".len();
    let end = start + doc[start..].find("```").unwrap();
    let hand = parse_hand_toml(&doc[start..end], "docs/hand-format.md").unwrap();
    assert_eq!(hand.boxes.len(), 2);
    assert!(hand.simulation.is_some());
}

#[test]
fn the_moveit_table_has_defaults_and_refuses_bad_values() {
    // A hand file without `[moveit]` (as every file before it) keeps working, with defaults.
    let gripper = load_hand("parallel-gripper").unwrap();
    assert_eq!(gripper.moveit, MoveitHand::default());
    assert_eq!(gripper.moveit.frames(), ["palm"]);
    let base = preset_toml("parallel-gripper").unwrap();
    let with = |table: &str| parse_hand_toml(&format!("{base}\n[moveit]\n{table}\n"), "t.toml");
    let hand =
        with("joint_names = [\"finger_joint\"]\nopen_positions = [0.0]\nclosed_positions = [0.8]")
            .unwrap();
    assert_eq!(hand.moveit.closed_positions, [0.8]);
    for (table, says) in [
        ("parent_link = \"my wrist\"", "space"),
        ("joint_names = [\"a\"]\nopen_positions = []\nclosed_positions = [1.0]", "one per joint"),
        ("approach_min_distance_m = 0.2", "cannot exceed"),
        ("retreat_desired_distance_m = -1.0", "distance >= 0"),
        ("close_time_s = nan", "seconds"),
        ("link_from_palm = { translation_m = [0, 0, 0], quat_xyzw = [0, 0, 0, 2] }", "unit"),
        ("wrist = 1", "unknown field"),
    ] {
        let e = with(table).unwrap_err().to_string();
        assert!(e.contains(says), "{table}: {e}");
    }
}

#[test]
fn the_softhand_urdf_link_from_palm_is_the_presets_frame_conversion() {
    // The preset's comment: a point converts as p_H = (y_U, z_U - 113.4, x_U - 11.6) mm.
    let hand = load_hand("softhand-urdf").unwrap();
    assert_eq!(hand.moveit.parent_link, "soft_hand_palm_link");
    assert_eq!(hand.moveit.joint_names, ["soft_hand_synergy_joint"]);
    for p_h in [Vec3::ZERO, Vec3::new(0.01, -0.02, 0.03), Vec3::new(-0.05, 0.07, -0.004)] {
        let p_u = hand.moveit.link_from_palm.transform_point(p_h);
        let back = Vec3::new(p_u.y, p_u.z - 0.1134, p_u.x - 0.0116);
        assert!((back - p_h).length() < 1e-12, "{p_h} -> {p_u}");
    }
    // softhand-paper shares it (its palm frame sits where softhand-urdf's does).
    assert_eq!(load_hand("softhand-paper").unwrap().moveit, hand.moveit);
}
