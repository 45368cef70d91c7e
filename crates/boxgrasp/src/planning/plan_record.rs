//! A [`Plan`] as the JSON file `boxgrasp plan` writes (and `simulate`, `evaluate` and `render`
//! read): [`crate::output::PlanFile`], each grasp with a ROS `moveit_msgs/Grasp` object.

use serde_json::json;

use super::{Grasp, Plan, PlanParams};
use crate::hand::HandModel;
use crate::input::Object;
use crate::math::Pose;
use crate::output::{BoxRecord, GraspRecord, HandRecord, ObjectRecord, PlanFile};

/// The frame every pose is expressed in (`header.frame_id`).
pub const OBJECT_FRAME_ID: &str = "object";
/// How far the hand should travel along its approach before the grasp, metres.
pub const APPROACH_DESIRED_DISTANCE_M: f64 = 0.10;
/// The least approach travel that still counts, metres.
pub const APPROACH_MIN_DISTANCE_M: f64 = 0.02;

/// The output file of a plan.
pub fn plan_file(object: &Object, hand: &HandModel, params: &PlanParams, plan: &Plan) -> PlanFile {
    let count = plan.grasps.len();
    PlanFile {
        boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
        object: ObjectRecord::of(object),
        hand: HandRecord { name: hand.name.clone(), frame: hand.frame.clone() },
        method: plan.method.as_str().to_string(),
        seed: params.seed,
        boxes: plan
            .decomposition
            .leaves
            .iter()
            .enumerate()
            .map(|(id, node)| BoxRecord::of(id, node, false))
            .collect(),
        grasps: plan.grasps.iter().map(|g| GraspRecord::of(g, moveit_grasp(g, count))).collect(),
        rejections: plan.rejections.clone(),
    }
}

/// The grasp as a ROS `moveit_msgs/Grasp`, with that message's field names only, so that a ROS
/// user loads it with no adapter. The pose is in the object frame; the approach is along the
/// hand's z (the palm normal, towards the object). `grasp_quality` carries the planner's order
/// (the first pose of the first box is best): `1 - id / count`, in (0, 1].
pub fn moveit_grasp(grasp: &Grasp, count: usize) -> serde_json::Value {
    moveit_grasp_in(OBJECT_FRAME_ID, &grasp.object_from_hand, grasp, count)
}

/// [`moveit_grasp`] with the pose `frame_from_hand` in the frame named `frame_id` (a scene's
/// grasps are in the camera frame).
pub fn moveit_grasp_in(
    frame_id: &str,
    frame_from_hand: &Pose,
    grasp: &Grasp,
    count: usize,
) -> serde_json::Value {
    let pose = frame_from_hand;
    let [qx, qy, qz, qw] = pose.quat_xyzw();
    let p = pose.translation;
    let approach = pose.rotation_matrix().z_axis;
    let header = json!({ "frame_id": frame_id });
    json!({
        "id": format!("grasp_{}", grasp.id),
        "grasp_pose": {
            "header": header,
            "pose": {
                "position": { "x": p.x, "y": p.y, "z": p.z },
                "orientation": { "x": qx, "y": qy, "z": qz, "w": qw },
            },
        },
        "grasp_quality": 1.0 - grasp.id as f64 / count.max(1) as f64,
        "pre_grasp_approach": {
            "direction": {
                "header": header,
                "vector": { "x": approach.x, "y": approach.y, "z": approach.z },
            },
            "desired_distance": APPROACH_DESIRED_DISTANCE_M,
            "min_distance": APPROACH_MIN_DISTANCE_M,
        },
    })
}
