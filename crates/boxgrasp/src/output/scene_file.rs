//! The JSON file `boxgrasp scene` writes: the support plane, the clusters, and per chosen object
//! its plan in the cloud's frame and its grasps in the camera's (and the world's, when known).

use serde::{Deserialize, Serialize};

use crate::math::{Pose, Real};
use crate::output::PlanFile;
use crate::perception::{ClusterKind, SceneCounts};

/// A rigid transform as position and (x, y, z, w) quaternion, with its 4x4 row-major matrix.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PoseRecord {
    pub position: [Real; 3],
    pub quat_xyzw: [Real; 4],
    pub transform: [[Real; 4]; 4],
}

impl PoseRecord {
    pub fn of(pose: &Pose) -> Self {
        Self {
            position: pose.translation.to_array(),
            quat_xyzw: pose.quat_xyzw(),
            transform: pose.to_rows4(),
        }
    }
}

/// The support plane: `p . normal = offset_m` in the cloud's frame, normal up.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlaneRecord {
    pub normal: [Real; 3],
    pub offset_m: Real,
    /// Downsampled points within the threshold of it.
    pub inliers: usize,
}

/// One cluster of points on the support.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClusterRecord {
    pub id: usize,
    pub kind: ClusterKind,
    pub points: usize,
    /// Cloud frame, metres.
    pub centroid: [Real; 3],
    /// Axis-aligned extent in the cloud frame, metres.
    pub size_m: [Real; 3],
    pub height_m: Real,
    pub distance_m: Real,
}

/// A grasp in the camera frame (and the world frame when known).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneGraspRecord {
    /// The grasp's id in the object's plan.
    pub id: usize,
    pub camera_from_hand: PoseRecord,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub world_from_hand: Option<PoseRecord>,
    /// The grasp as a ROS `moveit_msgs/Grasp` in the camera frame (`header.frame_id` is the
    /// cloud's frame name, `--frame-id`).
    pub moveit_grasp: serde_json::Value,
}

/// One chosen object: its cluster, its plan (cloud frame) and its grasps (camera frame).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneObjectRecord {
    pub cluster: usize,
    pub plan: PlanFile,
    pub grasps: Vec<SceneGraspRecord>,
}

/// The whole file.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SceneFile {
    pub boxgrasp_version: String,
    pub source: String,
    /// The frame name the MoveIt grasps are stamped with.
    pub frame_id: String,
    /// The camera (optical frame: z forward, x right, y down) in the cloud's frame.
    pub cloud_from_camera: PoseRecord,
    /// The world in the cloud's frame, when known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cloud_from_world: Option<PoseRecord>,
    /// `organised`: the cloud's own depth image; `projected`: the points projected into one.
    pub seen_space: String,
    /// Whether poses in unseen space were allowed (`--allow-unseen`).
    pub allow_unseen: bool,
    /// `extend` or `as_seen` (`--one-sided`).
    pub one_sided: String,
    pub counts: SceneCounts,
    pub support_plane: PlaneRecord,
    pub clusters: Vec<ClusterRecord>,
    pub objects: Vec<SceneObjectRecord>,
}

/// One planned object of a scene, as [`SceneFile::of`] takes it.
pub struct PlannedObject<'a> {
    pub cluster: usize,
    pub object: &'a crate::input::Object,
    pub plan: &'a crate::planning::Plan,
}

impl SceneFile {
    /// The file of `scene` and its planned objects, MoveIt grasps stamped `frame_id`.
    pub fn of(
        scene: &crate::perception::Scene,
        planned: &[PlannedObject<'_>],
        hand: &crate::hand::HandModel,
        params: &crate::planning::PlanParams,
        frame_id: &str,
        (allow_unseen, one_sided): (bool, crate::perception::OneSided),
    ) -> SceneFile {
        let camera_from_cloud = scene.cloud_from_camera.inverse();
        let world_from_cloud = scene.cloud_from_world.map(|p| p.inverse());
        let objects = planned
            .iter()
            .map(|p| {
                let count = p.plan.grasps.len();
                let grasps = p
                    .plan
                    .grasps
                    .iter()
                    .map(|g| {
                        let camera_from_hand = camera_from_cloud * g.object_from_hand;
                        SceneGraspRecord {
                            id: g.id,
                            camera_from_hand: PoseRecord::of(&camera_from_hand),
                            world_from_hand: world_from_cloud
                                .map(|w| PoseRecord::of(&(w * g.object_from_hand))),
                            moveit_grasp: crate::planning::moveit_grasp_in(
                                frame_id,
                                &camera_from_hand,
                                g,
                                count,
                            ),
                        }
                    })
                    .collect();
                SceneObjectRecord {
                    cluster: p.cluster,
                    plan: crate::planning::plan_file(p.object, hand, params, p.plan),
                    grasps,
                }
            })
            .collect();
        let plane = scene.support.plane;
        SceneFile {
            boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
            source: scene.source.clone(),
            frame_id: frame_id.to_string(),
            cloud_from_camera: PoseRecord::of(&scene.cloud_from_camera),
            cloud_from_world: scene.cloud_from_world.as_ref().map(PoseRecord::of),
            seen_space: if scene.seen_space_organised { "organised" } else { "projected" }
                .to_string(),
            allow_unseen,
            one_sided: match one_sided {
                crate::perception::OneSided::Extend => "extend",
                crate::perception::OneSided::AsSeen => "as_seen",
            }
            .to_string(),
            counts: scene.counts,
            support_plane: PlaneRecord {
                normal: plane.normal.to_array(),
                offset_m: plane.offset_m,
                inliers: scene.support.inliers,
            },
            clusters: scene
                .clusters
                .iter()
                .map(|c| ClusterRecord {
                    id: c.id,
                    kind: c.kind,
                    points: c.points.len(),
                    centroid: c.centroid.to_array(),
                    size_m: c.size_m.to_array(),
                    height_m: c.height_m,
                    distance_m: c.distance_m,
                })
                .collect(),
            objects,
        }
    }
}
