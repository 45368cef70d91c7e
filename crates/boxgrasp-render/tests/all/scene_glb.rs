//! The glTF binary scene, parsed back: header, chunks and padding, the JSON's named nodes,
//! accessor bounds that match the binary data; and scenes built from plan files.

use crate::common;
use crate::scratch::scratch_dir;

use std::collections::BTreeMap;

use boxgrasp::decomposition::BoxNode;
use boxgrasp::input::{LoadOptions, Object, Units};
use boxgrasp::math::Vec3;
use boxgrasp::output::{BoxRecord, GraspRecord, HandRecord, ObjectRecord, OutputFile, PlanFile};
use boxgrasp::planning::Grasp;
use boxgrasp_render::{Error, PoseOutcomes, Scene, scene_glb_bytes, write_scene_glb};
use common::{mug_scene, softhand_paper};
use serde_json::Value;

/// A parsed GLB: the JSON document and the BIN chunk.
fn parse_glb(bytes: &[u8]) -> (Value, Vec<u8>) {
    let u32_at = |i: usize| u32::from_le_bytes(bytes[i..i + 4].try_into().unwrap());
    assert_eq!(&bytes[0..4], b"glTF");
    assert_eq!(u32_at(4), 2, "version");
    assert_eq!(u32_at(8) as usize, bytes.len(), "total length");
    let json_len = u32_at(12) as usize;
    assert_eq!(&bytes[16..20], b"JSON");
    assert_eq!(json_len % 4, 0);
    let json_bytes = &bytes[20..20 + json_len];
    let json: Value = serde_json::from_slice(json_bytes).expect("the JSON chunk parses");
    let trailing = json_bytes.iter().rev().take_while(|b| !b"}]".contains(b)).all(|b| *b == b' ');
    assert!(trailing, "JSON chunk padded with spaces");
    let bin_at = 20 + json_len;
    if bin_at == bytes.len() {
        return (json, Vec::new());
    }
    let bin_len = u32_at(bin_at) as usize;
    assert_eq!(&bytes[bin_at + 4..bin_at + 8], b"BIN\0");
    assert_eq!(bin_len % 4, 0);
    assert_eq!(bin_at + 8 + bin_len, bytes.len());
    (json, bytes[bin_at + 8..].to_vec())
}

fn node_names(json: &Value) -> Vec<String> {
    json["nodes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|n| n["name"].as_str().unwrap().to_string())
        .collect()
}

#[test]
fn glb_has_named_nodes_and_positions_with_bounds() {
    let mut scene = mug_scene(4000, 5);
    scene.apply_outcomes(&[(0, true), (1, false)].into_iter().collect()).unwrap();
    let (json, bin) = parse_glb(&scene_glb_bytes(&scene).unwrap());
    assert_eq!(json["asset"]["version"], "2.0");
    assert_eq!(json["buffers"][0]["byteLength"].as_u64().unwrap() as usize, bin.len());
    let names = node_names(&json);
    for expected in
        ["boxgrasp", "object_points", "boxes", "box_0", "box_1", "hand_poses", "pose_0", "pose_4"]
    {
        assert!(names.iter().any(|n| n == expected), "no node {expected} in {names:?}");
    }
    let root = json["scenes"][0]["nodes"][0].as_u64().unwrap() as usize;
    assert_eq!(names[root], "boxgrasp");

    // The points: a POINTS primitive whose accessor bounds are those of the data.
    let points_node = &json["nodes"][names.iter().position(|n| n == "object_points").unwrap()];
    let primitive =
        &json["meshes"][points_node["mesh"].as_u64().unwrap() as usize]["primitives"][0];
    assert_eq!(primitive["mode"], 0);
    let accessor =
        &json["accessors"][primitive["attributes"]["POSITION"].as_u64().unwrap() as usize];
    assert_eq!(accessor["count"], 4000);
    assert_eq!(accessor["type"], "VEC3");
    let view = &json["bufferViews"][accessor["bufferView"].as_u64().unwrap() as usize];
    let offset = view["byteOffset"].as_u64().unwrap() as usize;
    let floats: Vec<f32> = bin[offset..offset + 4000 * 12]
        .chunks_exact(4)
        .map(|b| f32::from_le_bytes(b.try_into().unwrap()))
        .collect();
    for k in 0..3 {
        let lo = floats.iter().skip(k).step_by(3).copied().fold(f32::INFINITY, f32::min);
        let hi = floats.iter().skip(k).step_by(3).copied().fold(f32::NEG_INFINITY, f32::max);
        assert_eq!(accessor["min"][k].as_f64().unwrap() as f32, lo);
        assert_eq!(accessor["max"][k].as_f64().unwrap() as f32, hi);
    }
    // Relative to the object centre, so centred on zero.
    let centre = scene.center();
    let (lo, hi) = (accessor["min"][0].as_f64().unwrap(), accessor["max"][0].as_f64().unwrap());
    assert!(
        ((lo + hi) / 2.0).abs() < 1e-6,
        "x bounds {lo}..{hi} not centred (object centre {centre})"
    );

    // Boxes and hands are LINES; every accessor of positions has bounds.
    for node in json["nodes"].as_array().unwrap() {
        let name = node["name"].as_str().unwrap();
        if name.starts_with("box_") || name.starts_with("pose_") {
            let mesh = &json["meshes"][node["mesh"].as_u64().unwrap() as usize];
            assert_eq!(mesh["primitives"][0]["mode"], 1, "{name} is not LINES");
        }
    }
    for accessor in json["accessors"].as_array().unwrap() {
        assert!(accessor["min"].is_array() && accessor["max"].is_array());
    }
    // One hand mesh per outcome (success, failure, untried), shared by the pose nodes.
    let hand_meshes: Vec<&str> = json["meshes"]
        .as_array()
        .unwrap()
        .iter()
        .filter_map(|m| m["name"].as_str())
        .filter(|n| n.starts_with("hand_"))
        .collect();
    assert_eq!(hand_meshes.len(), 3, "{hand_meshes:?}");
    let pose_0 = &json["nodes"][names.iter().position(|n| n == "pose_0").unwrap()];
    assert_eq!(pose_0["extras"]["outcome"], "success");
    let q: Vec<f64> =
        pose_0["rotation"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
    assert!((q.iter().map(|v| v * v).sum::<f64>() - 1.0).abs() < 1e-9);
}

#[test]
fn a_scene_of_points_alone_is_still_valid() {
    let scene = Scene { points: vec![Vec3::ZERO, Vec3::X], ..Scene::empty("two points") };
    let (json, bin) = parse_glb(&scene_glb_bytes(&scene).unwrap());
    assert_eq!(bin.len(), 24);
    let names = node_names(&json);
    assert!(names.contains(&"boxes".to_string()) && names.contains(&"hand_poses".to_string()));
    // No empty arrays anywhere (glTF forbids them).
    fn no_empty_arrays(v: &Value) -> bool {
        match v {
            Value::Array(a) => !a.is_empty() && a.iter().all(no_empty_arrays),
            Value::Object(o) => o.values().all(no_empty_arrays),
            _ => true,
        }
    }
    assert!(no_empty_arrays(&json));
    let empty = parse_glb(&scene_glb_bytes(&Scene::empty("nothing")).unwrap());
    assert!(empty.1.is_empty());
}

#[test]
fn glb_is_written_whole_or_not_at_all() {
    let dir = scratch_dir("glb-test");
    let scene = mug_scene(300, 2);
    let path = dir.join("scene.glb");
    write_scene_glb(&path, &scene).unwrap();
    parse_glb(&std::fs::read(&path).unwrap());
    let missing = dir.join("missing").join("scene.glb");
    assert!(matches!(write_scene_glb(&missing, &scene), Err(Error::Output(_))));
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 1);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A change that makes a scene hold a non-finite value.
type Spoil = fn(&mut Scene);

/// Issue 15: a GLB never holds a non-finite float. A NaN or infinite point, box, hand pose, or a
/// point beyond f32 from the centre, is an error naming it before anything is written, and the
/// file is not made.
#[test]
fn a_non_finite_value_is_refused_before_the_glb_is_written() {
    let dir = scratch_dir("glb-nan");
    let path = dir.join("scene.glb");
    let spoiled: Vec<(&str, Spoil)> = vec![
        ("object point 7", (|s: &mut Scene| s.points[7].y = f64::NAN)),
        ("object point", (|s: &mut Scene| s.points[3].x = 1e300)),
        ("box", (|s: &mut Scene| s.boxes[0].oriented_box.half_extents.z = f64::INFINITY)),
        ("hand pose", (|s: &mut Scene| s.poses[0].object_from_hand.translation.x = f64::NAN)),
        (
            "hand pose",
            (|s: &mut Scene| {
                s.poses[0].object_from_hand.rotation =
                    boxgrasp::math::Quat::from_xyzw(0.0, 0.0, 0.0, 0.0)
            }),
        ),
        ("hand box 0", (|s: &mut Scene| s.hand_boxes[0].half_extents.x = f64::NAN)),
        (
            "of `table`",
            (|s: &mut Scene| {
                s.context.push(("table".into(), vec![Vec3::splat(f64::NEG_INFINITY)]))
            }),
        ),
    ];
    for (what, spoil) in spoiled {
        let mut scene = mug_scene(300, 2);
        assert!(!scene.poses.is_empty() && !scene.boxes.is_empty() && !scene.hand_boxes.is_empty());
        spoil(&mut scene);
        let e = scene_glb_bytes(&scene).unwrap_err().to_string();
        assert!(e.contains(what) && e.contains("not a finite number"), "{what}: {e}");
        let e = write_scene_glb(&path, &scene).unwrap_err();
        assert!(matches!(e, Error::Input { .. }), "{what}: {e}");
        assert!(e.to_string().contains("scene.glb"), "the error names the file: {e}");
        assert!(!path.exists(), "{what}: no file");
        assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 0, "{what}: no temporary file");
    }
    // The same scene unspoiled is written.
    write_scene_glb(&path, &mug_scene(300, 2)).unwrap();
    assert!(path.exists());
    std::fs::remove_dir_all(&dir).unwrap();
}

fn mug_object() -> Object {
    let (mut points, handle) = common::mug_points(2000);
    points.extend(handle);
    let options = LoadOptions { units: Some(Units::Metres), ..LoadOptions::default() };
    let mut object = Object::from_points(points, &options).unwrap().object;
    object.source = "test mug".into();
    object
}

fn plan_file(object: &Object, scene: &Scene) -> PlanFile {
    let hand = common::softhand_paper();
    let frames = boxgrasp::output::MoveitFrames::new(&hand, &Default::default()).unwrap();
    let boxes = scene
        .boxes
        .iter()
        .map(|b| {
            let node = BoxNode {
                node_id: b.id + 1,
                parent: Some(0),
                depth: 1,
                oriented_box: b.oriented_box,
                point_indices: vec![],
            };
            BoxRecord::of(b.id, &node, false)
        })
        .collect();
    let grasps = scene
        .poses
        .iter()
        .map(|p| {
            let grasp = Grasp {
                id: p.id,
                box_id: p.box_id,
                object_from_hand: p.object_from_hand,
                x_t_m: 0.0,
                alpha_t_rad: 0.0,
            };
            GraspRecord::of(&grasp, scene.poses.len(), &frames, object.up)
        })
        .collect();
    PlanFile {
        schema_version: PlanFile::SCHEMA_VERSION,
        boxgrasp_version: "test".into(),
        object: ObjectRecord::of(object),
        hand: HandRecord::of(&hand, &frames),
        method: "mvbb".into(),
        seed: 0,
        boxes,
        grasps,
        rejections: BTreeMap::new(),
    }
}

#[test]
fn a_plan_file_becomes_the_same_scene() {
    let object = mug_object();
    let expected = mug_scene(2000, 4);
    let plan = plan_file(&object, &expected);
    let scene = Scene::from_plan_file(&object, &plan, &softhand_paper()).unwrap();
    assert_eq!(scene.boxes.len(), 2);
    assert!(
        scene.boxes[0].selected && !scene.boxes[1].selected,
        "only the box with grasps is selected"
    );
    for (a, b) in scene.boxes.iter().zip(&expected.boxes) {
        assert!((a.oriented_box.center() - b.oriented_box.center()).length() < 1e-12);
        assert!((a.oriented_box.half_extents - b.oriented_box.half_extents).length() < 1e-12);
    }
    assert_eq!(scene.poses.len(), 4);
    for (a, b) in scene.poses.iter().zip(&expected.poses) {
        let p = Vec3::new(0.01, 0.02, 0.03);
        assert!(
            (a.object_from_hand.transform_point(p) - b.object_from_hand.transform_point(p))
                .length()
                < 1e-9
        );
    }
    assert_eq!(scene.hand_boxes.len(), 6);
}

#[test]
fn a_plan_file_of_another_object_or_with_a_missing_box_is_refused() {
    let object = mug_object();
    let plan = plan_file(&object, &mug_scene(2000, 2));
    let mut other = object.clone();
    other.points[0].x += 1e-4;
    let error = Scene::from_plan_file(&other, &plan, &softhand_paper()).unwrap_err();
    assert!(error.to_string().contains("fingerprint"), "{error}");

    let mut broken = plan.clone();
    broken.grasps[1].box_id = Some(9);
    let error = Scene::from_plan_file(&object, &broken, &softhand_paper()).unwrap_err();
    assert!(error.to_string().contains("box 9"), "{error}");

    let mut broken = plan.clone();
    broken.boxes[0].rotation[0][0] = 3.0;
    assert!(Scene::from_plan_file(&object, &broken, &softhand_paper()).is_err());

    let mut broken = plan;
    broken.grasps[0].quat_xyzw = [0.0, 0.0, 0.0, 0.0];
    assert!(Scene::from_plan_file(&object, &broken, &softhand_paper()).is_err());

    let mut scene = mug_scene(100, 2);
    let outcomes: PoseOutcomes = [(5, true)].into_iter().collect();
    assert!(matches!(scene.apply_outcomes(&outcomes), Err(Error::Input { .. })));
}

#[test]
fn thinning_keeps_evenly_spread_poses_and_the_first() {
    let mut scene = mug_scene(100, 10);
    scene.thin_poses(20);
    assert_eq!(scene.poses.len(), 10);
    scene.thin_poses(4);
    let ids: Vec<usize> = scene.poses.iter().map(|p| p.id).collect();
    assert_eq!(ids, vec![0, 2, 5, 7]);
    scene.thin_poses(0);
    assert!(scene.poses.is_empty());
}

/// A pose with boxes of its own (a hand a trial left closed) is drawn with them: its own mesh
/// in the glTF, its own wireframe in a figure; a non-finite one is refused.
#[test]
fn a_pose_with_its_own_boxes_is_drawn_with_them() {
    let mut scene = mug_scene(300, 2);
    let own: Vec<boxgrasp::hand::HandBox> = (0..3)
        .map(|k| boxgrasp::hand::HandBox {
            name: format!("link_{k}"),
            hand_from_box: boxgrasp::math::Pose::from_translation(Vec3::X * 0.01 * f64::from(k)),
            half_extents: Vec3::splat(0.005),
        })
        .collect();
    let plain_svg = boxgrasp_render::render_figure(
        &scene,
        &[boxgrasp_render::View::Top],
        boxgrasp_render::ImageFormat::Svg,
    )
    .unwrap();
    scene.poses[1].hand_boxes = Some(own.clone());
    assert_eq!(scene.pose_boxes(&scene.poses[1]).len(), 3);
    assert_eq!(scene.pose_boxes(&scene.poses[0]).len(), scene.hand_boxes.len());
    let (json, _) = parse_glb(&scene_glb_bytes(&scene).unwrap());
    let meshes = json["meshes"].as_array().unwrap();
    let closed = meshes.iter().position(|m| m["name"] == "hand_closed_1").expect("own mesh");
    let names = node_names(&json);
    let pose_1 = &json["nodes"][names.iter().position(|n| n == "pose_1").unwrap()];
    assert_eq!(pose_1["mesh"].as_u64().unwrap() as usize, closed);
    let accessor = meshes[closed]["primitives"][0]["attributes"]["POSITION"].as_u64().unwrap();
    assert_eq!(json["accessors"][accessor as usize]["count"], 8 * 3);
    let svg = boxgrasp_render::render_figure(
        &scene,
        &[boxgrasp_render::View::Top],
        boxgrasp_render::ImageFormat::Svg,
    )
    .unwrap();
    assert!(svg != plain_svg, "the pose's own boxes are drawn");
    let mut spoiled = own;
    spoiled[2].half_extents.y = f64::NAN;
    scene.poses[1].hand_boxes = Some(spoiled);
    let e = scene_glb_bytes(&scene).unwrap_err().to_string();
    assert!(e.contains("`link_2` of pose 1"), "{e}");
}
