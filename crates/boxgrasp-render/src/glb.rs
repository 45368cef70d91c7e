//! The 3D scene as glTF 2.0 binary (`.glb`), which any glTF viewer opens: the points
//! (POINTS), the boxes (LINES) and the hand poses (the hand's boxes as LINES, one shared mesh
//! per outcome placed by each pose node) as separate named nodes.
//!
//! glTF is y-up and metres; the object frame is z-up, so a root node turns z up into y up.
//! Positions are stored relative to the object's centre (f32 keeps its precision for far-off
//! clouds) and the root node moves them back.

use std::path::Path;

use boxgrasp::math::{Quat, Vec3};
use plotters::style::RGBColor;
use serde_json::{Value, json};

use crate::error::{Error, Result};
use crate::format::OutputFormat;
use crate::outcomes::Outcome;
use crate::scene::Scene;
use crate::style;
use crate::wireframe::{BOX_EDGES, box_corners, oriented_box_corners};

const MODE_POINTS: u32 = 0;
const MODE_LINES: u32 = 1;
const FLOAT: u32 = 5126;
const UNSIGNED_INT: u32 = 5125;
const ARRAY_BUFFER: u32 = 34962;
const ELEMENT_ARRAY_BUFFER: u32 = 34963;
const GLB_MAGIC: u32 = 0x4654_6C67; // "glTF"
const CHUNK_JSON: u32 = 0x4E4F_534A; // "JSON"
const CHUNK_BIN: u32 = 0x004E_4942; // "BIN\0"

/// Write `scene` as a glTF binary file at `path` (`-`: stdout), whole or not at all.
///
/// # Errors
/// The path does not end in `.glb`, or is not writable, or the scene holds a NaN or infinite
/// number (nothing is written then; see [`scene_glb_bytes`]).
pub fn write_scene_glb(path: &Path, scene: &Scene) -> Result<()> {
    check_scene_path(path)?;
    let bytes = scene_glb_bytes(scene).map_err(|e| match e {
        Error::Input { message } => {
            Error::Input { message: format!("{}: {message}", path.display()) }
        }
        other => other,
    })?;
    boxgrasp::output::write_file_or_stdout(path, &bytes)?;
    Ok(())
}

/// Refuse a scene path that does not end in `.glb` (or is `-`, stdout), so that a command can
/// check its `--scene` before any work.
///
/// # Errors
/// Any other extension.
pub fn check_scene_path(path: &Path) -> Result<()> {
    if boxgrasp::output::is_stdout(path) {
        return Ok(());
    }
    match OutputFormat::from_path(path) {
        Ok(OutputFormat::Glb) => Ok(()),
        _ => Err(Error::UnknownFormat {
            path: path.to_path_buf(),
            expected: "a 3D scene is written as .glb (glTF binary)",
        }),
    }
}

/// The bytes of `scene` as a glTF binary file.
///
/// # Errors
/// [`Error::Input`] naming the first point, box or pose with a NaN or infinite number, or one
/// too far from the scene's centre for the file's 32-bit floats: a GLB never holds a
/// non-finite float (viewers drop or mis-draw them), and serde_json would write such a number
/// in the JSON chunk as `null`.
pub fn scene_glb_bytes(scene: &Scene) -> Result<Vec<u8>> {
    check_finite_scene(scene)?;
    Ok(build_glb(scene))
}

/// `Err` naming the first value of `scene` the GLB could not hold as a finite number.
fn check_finite_scene(scene: &Scene) -> Result<()> {
    let origin = scene.center();
    let fail = |what: String| {
        Err(Error::Input {
            message: format!(
                "not written: {what} is not a finite number (NaN or infinite, or beyond 32-bit \
                 floats from the scene's centre), which a GLB cannot hold (please report it, \
                 with the command)"
            ),
        })
    };
    let f32_finite = |v: Vec3| to_f32_array(v).iter().all(|c| c.is_finite());
    if let Some(i) = scene.points.iter().position(|p| !f32_finite(*p - origin)) {
        return fail(format!("object point {i}"));
    }
    if !f32_finite(origin) {
        return fail("the scene's centre".into());
    }
    for (name, points) in &scene.context {
        if let Some(i) = points.iter().position(|p| !f32_finite(*p - origin)) {
            return fail(format!("point {i} of `{name}`"));
        }
    }
    for b in &scene.boxes {
        let corners = oriented_box_corners(&b.oriented_box);
        if !(corners.iter().all(|c| f32_finite(*c - origin)) && b.oriented_box.volume().is_finite())
        {
            return fail(format!("box {}", b.id));
        }
    }
    for (k, hand_box) in scene.hand_boxes.iter().enumerate() {
        if !box_corners(&hand_box.hand_from_box, hand_box.half_extents)
            .iter()
            .all(|c| f32_finite(*c))
        {
            return fail(format!("hand box {k} (`{}`)", hand_box.name));
        }
    }
    for pose in &scene.poses {
        for hand_box in pose.hand_boxes.iter().flatten() {
            if !box_corners(&hand_box.hand_from_box, hand_box.half_extents)
                .iter()
                .all(|c| f32_finite(*c))
            {
                return fail(format!("hand box `{}` of pose {}", hand_box.name, pose.id));
            }
        }
        let pose_in_file = pose.object_from_hand.translation - origin;
        if !(f32_finite(pose_in_file)
            && quat_xyzw(pose.object_from_hand.rotation).iter().all(|c| c.is_finite()))
        {
            return fail(format!("hand pose {}", pose.id));
        }
    }
    Ok(())
}

/// The GLB of a scene [`check_finite_scene`] passed.
fn build_glb(scene: &Scene) -> Vec<u8> {
    let origin = scene.center();
    let mut gltf = GltfBuilder::default();
    let mut children = Vec::new();

    let mut points_node = json!({ "name": "object_points" });
    if !scene.points.is_empty() {
        let positions: Vec<Vec3> = scene.points.iter().map(|p| *p - origin).collect();
        let material = gltf.material("points", style::POINT_NEAR);
        let mesh = gltf.mesh("object_points", &positions, None, MODE_POINTS, material);
        points_node["mesh"] = json!(mesh);
    }
    children.push(gltf.node(points_node));
    for (name, points) in &scene.context {
        let positions: Vec<Vec3> = points.iter().map(|p| *p - origin).collect();
        let material = gltf.material(name, style::POINT_FAR);
        let mesh = gltf.mesh(name, &positions, None, MODE_POINTS, material);
        children.push(gltf.node(json!({ "name": name, "mesh": mesh })));
    }

    let mut box_nodes = Vec::new();
    for b in &scene.boxes {
        let corners = oriented_box_corners(&b.oriented_box).map(|c| c - origin);
        let name = format!("box_{}", b.id);
        let material = gltf.material(&name, style::box_color(b.id));
        let mesh = gltf.mesh(&name, &corners, Some(&edge_indices(1)), MODE_LINES, material);
        box_nodes.push(gltf.node(json!({
            "name": name,
            "mesh": mesh,
            "extras": { "selected": b.selected, "volume_m3": b.oriented_box.volume() },
        })));
    }
    children.push(gltf.node(group("boxes", box_nodes)));

    let mut pose_nodes = Vec::new();
    if !scene.poses.is_empty() {
        let corners: Vec<Vec3> = scene
            .hand_boxes
            .iter()
            .flat_map(|hand_box| box_corners(&hand_box.hand_from_box, hand_box.half_extents))
            .collect();
        let indices = edge_indices(scene.hand_boxes.len());
        let mut hand_meshes: Vec<(Option<Outcome>, usize)> = Vec::new();
        for pose in &scene.poses {
            let mut node = json!({
                "name": format!("pose_{}", pose.id),
                "translation": to_f32_array(pose.object_from_hand.translation - origin),
                "rotation": quat_xyzw(pose.object_from_hand.rotation),
                "extras": {
                    "grasp_id": pose.id,
                    "box_id": pose.box_id,
                    "outcome": pose.outcome.map(outcome_name),
                },
            });
            if let Some(own) = &pose.hand_boxes {
                // A closed hand: a mesh of its own.
                let corners: Vec<Vec3> = own
                    .iter()
                    .flat_map(|b| box_corners(&b.hand_from_box, b.half_extents))
                    .collect();
                if !corners.is_empty() {
                    let name = format!("hand_closed_{}", pose.id);
                    let material = gltf.material(&name, style::outcome_color(pose.outcome));
                    let indices = edge_indices(own.len());
                    let mesh = gltf.mesh(&name, &corners, Some(&indices), MODE_LINES, material);
                    node["mesh"] = json!(mesh);
                }
            } else if !corners.is_empty() {
                let mesh = match hand_meshes.iter().find(|(o, _)| *o == pose.outcome) {
                    Some((_, mesh)) => *mesh,
                    None => {
                        let name = format!("hand_{}", pose.outcome.map_or("untried", outcome_name));
                        let material = gltf.material(&name, style::outcome_color(pose.outcome));
                        let mesh = gltf.mesh(&name, &corners, Some(&indices), MODE_LINES, material);
                        hand_meshes.push((pose.outcome, mesh));
                        mesh
                    }
                };
                node["mesh"] = json!(mesh);
            }
            pose_nodes.push(gltf.node(node));
        }
    }
    children.push(gltf.node(group("hand_poses", pose_nodes)));

    // z up (object frame) to y up (glTF): -90 degrees about x.
    let z_up_to_y_up = Quat::from_rotation_x(-std::f64::consts::FRAC_PI_2);
    let root = gltf.node(json!({
        "name": "boxgrasp",
        "rotation": quat_xyzw(z_up_to_y_up),
        "translation": to_f32_array(z_up_to_y_up * origin),
        "children": children,
    }));
    gltf.finish(&scene.title, root)
}

/// A named group node; `children` only when there are some (glTF forbids empty arrays).
fn group(name: &str, children: Vec<usize>) -> Value {
    let mut node = json!({ "name": name });
    if !children.is_empty() {
        node["children"] = json!(children);
    }
    node
}

fn outcome_name(outcome: Outcome) -> &'static str {
    match outcome {
        Outcome::Success => "success",
        Outcome::Failure => "failure",
        Outcome::Invalid => "invalid",
    }
}

/// LINES indices of the twelve edges of `boxes` boxes of eight consecutive corners each.
fn edge_indices(boxes: usize) -> Vec<u32> {
    (0..boxes as u32)
        .flat_map(|b| BOX_EDGES.iter().flat_map(move |[i, j]| [8 * b + i, 8 * b + j]))
        .collect()
}

fn to_f32_array(v: Vec3) -> [f32; 3] {
    [v.x as f32, v.y as f32, v.z as f32]
}

fn quat_xyzw(q: Quat) -> [f64; 4] {
    let q = q.normalize();
    [q.x, q.y, q.z, q.w]
}

/// sRGB 8-bit to the linear colour factors glTF materials take.
fn linear_rgba(color: RGBColor) -> [f64; 4] {
    let linear = |c: u8| {
        let c = f64::from(c) / 255.0;
        if c <= 0.04045 { c / 12.92 } else { ((c + 0.055) / 1.055).powf(2.4) }
    };
    [linear(color.0), linear(color.1), linear(color.2), 1.0]
}

/// Collects the JSON arrays and the binary buffer.
#[derive(Default)]
struct GltfBuilder {
    bin: Vec<u8>,
    buffer_views: Vec<Value>,
    accessors: Vec<Value>,
    materials: Vec<Value>,
    meshes: Vec<Value>,
    nodes: Vec<Value>,
}

impl GltfBuilder {
    fn node(&mut self, node: Value) -> usize {
        self.nodes.push(node);
        self.nodes.len() - 1
    }

    fn material(&mut self, name: &str, color: RGBColor) -> usize {
        self.materials.push(json!({
            "name": name,
            "pbrMetallicRoughness": {
                "baseColorFactor": linear_rgba(color),
                "metallicFactor": 0.0,
                "roughnessFactor": 1.0,
            },
        }));
        self.materials.len() - 1
    }

    /// A buffer view of `bytes` (4-byte aligned, as every accessor here is of 4-byte values).
    fn buffer_view(&mut self, bytes: &[u8], target: u32) -> usize {
        debug_assert!(self.bin.len().is_multiple_of(4));
        self.buffer_views.push(json!({
            "buffer": 0,
            "byteOffset": self.bin.len(),
            "byteLength": bytes.len(),
            "target": target,
        }));
        self.bin.extend_from_slice(bytes);
        self.buffer_views.len() - 1
    }

    /// A VEC3 float accessor with the min and max glTF requires for positions.
    fn positions(&mut self, positions: &[Vec3]) -> usize {
        let values: Vec<[f32; 3]> = positions.iter().map(|p| to_f32_array(*p)).collect();
        let (mut min, mut max) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for v in &values {
            for k in 0..3 {
                min[k] = min[k].min(v[k]);
                max[k] = max[k].max(v[k]);
            }
        }
        let bytes: Vec<u8> = values.iter().flatten().flat_map(|f| f.to_le_bytes()).collect();
        let view = self.buffer_view(&bytes, ARRAY_BUFFER);
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": FLOAT,
            "count": values.len(),
            "type": "VEC3",
            "min": min,
            "max": max,
        }));
        self.accessors.len() - 1
    }

    fn indices(&mut self, indices: &[u32]) -> usize {
        let bytes: Vec<u8> = indices.iter().flat_map(|i| i.to_le_bytes()).collect();
        let view = self.buffer_view(&bytes, ELEMENT_ARRAY_BUFFER);
        self.accessors.push(json!({
            "bufferView": view,
            "componentType": UNSIGNED_INT,
            "count": indices.len(),
            "type": "SCALAR",
            "min": [indices.iter().min().copied().unwrap_or(0)],
            "max": [indices.iter().max().copied().unwrap_or(0)],
        }));
        self.accessors.len() - 1
    }

    fn mesh(
        &mut self,
        name: &str,
        positions: &[Vec3],
        indices: Option<&[u32]>,
        mode: u32,
        material: usize,
    ) -> usize {
        let position = self.positions(positions);
        let mut primitive =
            json!({ "attributes": { "POSITION": position }, "mode": mode, "material": material });
        if let Some(indices) = indices {
            primitive["indices"] = json!(self.indices(indices));
        }
        self.meshes.push(json!({ "name": name, "primitives": [primitive] }));
        self.meshes.len() - 1
    }

    /// The GLB file: 12-byte header, JSON chunk padded with spaces, BIN chunk padded with zeros.
    fn finish(self, scene_name: &str, root: usize) -> Vec<u8> {
        let mut bin = self.bin;
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let mut document = serde_json::Map::new();
        document.insert(
            "asset".into(),
            json!({ "version": "2.0", "generator": concat!("boxgrasp-render ", env!("CARGO_PKG_VERSION")) }),
        );
        document.insert("scene".into(), json!(0));
        document.insert("scenes".into(), json!([{ "name": scene_name, "nodes": [root] }]));
        // glTF forbids empty arrays: a scene without boxes or poses leaves some out.
        for (key, values) in [
            ("nodes", self.nodes),
            ("materials", self.materials),
            ("meshes", self.meshes),
            ("accessors", self.accessors),
            ("bufferViews", self.buffer_views),
        ] {
            if !values.is_empty() {
                document.insert(key.into(), Value::Array(values));
            }
        }
        if !bin.is_empty() {
            document.insert("buffers".into(), json!([{ "byteLength": bin.len() }]));
        }
        let document = Value::Object(document);
        let mut json_bytes = serde_json::to_vec(&document).unwrap_or_default();
        while !json_bytes.len().is_multiple_of(4) {
            json_bytes.push(b' ');
        }
        let chunk_count = if bin.is_empty() { 1 } else { 2 };
        let total = 12 + 8 + json_bytes.len() + if chunk_count == 2 { 8 + bin.len() } else { 0 };
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(&GLB_MAGIC.to_le_bytes());
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&(total as u32).to_le_bytes());
        out.extend_from_slice(&(json_bytes.len() as u32).to_le_bytes());
        out.extend_from_slice(&CHUNK_JSON.to_le_bytes());
        out.extend_from_slice(&json_bytes);
        if chunk_count == 2 {
            out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
            out.extend_from_slice(&CHUNK_BIN.to_le_bytes());
            out.extend_from_slice(&bin);
        }
        out
    }
}
