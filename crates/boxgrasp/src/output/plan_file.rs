//! The JSON files boxgrasp writes and reads back: the boxes of `decompose` and the grasps of
//! `plan` (read again by `simulate` and `render`). Metres, radians, the object's frame.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::decomposition::BoxNode;
use crate::input::{Object, Units};
use crate::math::{Real, mat3_rows};
use crate::planning::Grasp;

/// What identifies the object a file was made from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectRecord {
    pub source: String,
    /// [`Object::fingerprint`]: files are refused for any other object.
    pub fingerprint: String,
    pub points: usize,
    pub bounds_min: [Real; 3],
    pub bounds_max: [Real; 3],
    pub units_assumed: Units,
    pub up: [Real; 3],
}

impl ObjectRecord {
    pub fn of(object: &Object) -> Self {
        let (lo, hi) = object.bounds();
        Self {
            source: object.source.clone(),
            fingerprint: object.fingerprint(),
            points: object.points.len(),
            bounds_min: lo.to_array(),
            bounds_max: hi.to_array(),
            units_assumed: object.units_assumed,
            up: object.up.to_array(),
        }
    }
}

/// One box, as written by `decompose` and `plan`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoxRecord {
    /// Position in the chosen order (0 = first to grasp).
    pub id: usize,
    /// Breadth-first index of the node in the decomposition tree, and its parent's.
    pub node_id: usize,
    pub parent: Option<usize>,
    pub depth: u32,
    pub center: [Real; 3],
    /// Rows of the matrix whose columns are the box axes, longest first.
    pub rotation: [[Real; 3]; 3],
    pub half_extents: [Real; 3],
    pub volume: Real,
    pub point_count: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_indices: Option<Vec<u32>>,
}

impl BoxRecord {
    pub fn of(id: usize, node: &BoxNode, with_indices: bool) -> Self {
        let b = &node.oriented_box;
        Self {
            id,
            node_id: node.node_id,
            parent: node.parent,
            depth: node.depth,
            center: b.center().to_array(),
            rotation: mat3_rows(&b.world_from_box.rotation_matrix()),
            half_extents: b.half_extents.to_array(),
            volume: b.volume(),
            point_count: node.point_indices.len(),
            point_indices: with_indices.then(|| node.point_indices.clone()),
        }
    }
}

/// One grasp, as written by `plan`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspRecord {
    pub id: usize,
    pub box_id: Option<usize>,
    /// Hand frame origin in the object frame, metres.
    pub position: [Real; 3],
    /// Hand orientation in the object frame, (x, y, z, w) as ROS writes it.
    pub quat_xyzw: [Real; 4],
    /// `object_from_hand`, 4x4 row-major.
    pub transform: [[Real; 4]; 4],
    pub x_t_m: Real,
    pub alpha_t_rad: Real,
    /// The same pose as a ROS `moveit_msgs/Grasp` (its field names only).
    pub moveit_grasp: serde_json::Value,
}

impl GraspRecord {
    /// `moveit` is the `moveit_msgs/Grasp` object for this grasp (built by the planner).
    pub fn of(grasp: &Grasp, moveit: serde_json::Value) -> Self {
        let pose = &grasp.object_from_hand;
        Self {
            id: grasp.id,
            box_id: grasp.box_id,
            position: pose.translation.to_array(),
            quat_xyzw: pose.quat_xyzw(),
            transform: pose.to_rows4(),
            x_t_m: grasp.x_t_m,
            alpha_t_rad: grasp.alpha_t_rad,
            moveit_grasp: moveit,
        }
    }
}

/// The hand a plan was made for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HandRecord {
    pub name: String,
    /// The hand frame convention in words.
    pub frame: String,
}

/// The whole output of `boxgrasp plan` (and the input of `simulate` and `render`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanFile {
    pub boxgrasp_version: String,
    pub object: ObjectRecord,
    pub hand: HandRecord,
    /// `mvbb` or `surface`.
    pub method: String,
    pub seed: u64,
    pub boxes: Vec<BoxRecord>,
    pub grasps: Vec<GraspRecord>,
    /// Rejected poses, counted by reason.
    pub rejections: BTreeMap<String, u64>,
}
