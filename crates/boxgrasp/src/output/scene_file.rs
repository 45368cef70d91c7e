//! The JSON file `boxgrasp scene` writes: the support plane, the clusters, and per chosen object
//! its plan in the cloud's frame and its grasps in the camera's (and the world's, when known).

use serde::{Deserialize, Serialize};

use super::{MoveitFrames, MoveitGrasp, OutputFile, PlanFile};
use crate::math::{Pose, Real};
use crate::perception::{ClusterKind, SceneCounts};

/// A rigid transform as position and (x, y, z, w) quaternion, with its 4x4 row-major matrix.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PoseRecord {
    /// Metres.
    pub position: [Real; 3],
    /// Unit quaternion (x, y, z, w).
    pub quat_xyzw: [Real; 4],
    /// The same transform, 4x4 row-major.
    pub transform: [[Real; 4]; 4],
}

impl PoseRecord {
    /// The record of `pose`.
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
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PlaneRecord {
    /// Unit normal, pointing up.
    pub normal: [Real; 3],
    /// Metres.
    pub offset_m: Real,
    /// Downsampled points within the threshold of it.
    pub inliers: usize,
}

/// One cluster of points on the support.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ClusterRecord {
    /// Its index, nearest to the camera first.
    pub id: usize,
    /// What it is.
    pub kind: ClusterKind,
    /// Its points after cleaning.
    pub points: usize,
    /// Cloud frame, metres.
    pub centroid: [Real; 3],
    /// Axis-aligned extent in the cloud frame, metres.
    pub size_m: [Real; 3],
    /// Its highest point above the support, metres.
    pub height_m: Real,
    /// From the camera to its centroid, metres.
    pub distance_m: Real,
}

/// A grasp in the camera frame (and the world frame when known).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SceneGraspRecord {
    /// The grasp's id in the object's plan.
    pub id: usize,
    /// The hand pose in the camera frame.
    pub camera_from_hand: PoseRecord,
    /// The hand pose in the world, when it is known.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub world_from_hand: Option<PoseRecord>,
    /// The grasp as a ROS `moveit_msgs/Grasp` in the camera frame (`header.frame_id` is the
    /// cloud's frame name, `--frame-id`), the object it may touch named `cluster_N`.
    pub moveit_grasp: MoveitGrasp,
}

/// One chosen object: its cluster, its plan (cloud frame) and its grasps (camera frame).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SceneObjectRecord {
    /// Its cluster's id.
    pub cluster: usize,
    /// Its plan, in the cloud's frame.
    pub plan: PlanFile,
    /// Its grasps, in the camera's frame.
    pub grasps: Vec<SceneGraspRecord>,
}

/// The whole output of `boxgrasp scene --out`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct SceneFile {
    /// The layout's version, [`SceneFile::SCHEMA_VERSION`].
    #[cfg_attr(feature = "schema", schemars(extend("const" = 2)))]
    pub schema_version: u32,
    /// The boxgrasp that wrote it.
    pub boxgrasp_version: String,
    /// The cloud read.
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
    /// How many points each step kept.
    pub counts: SceneCounts,
    /// The table.
    pub support_plane: PlaneRecord,
    /// Every cluster on it.
    pub clusters: Vec<ClusterRecord>,
    /// The chosen objects and their grasps.
    pub objects: Vec<SceneObjectRecord>,
}

impl OutputFile for SceneFile {
    const KIND: &'static str = "scene file";
    const WRITTEN_BY: &'static str = "boxgrasp scene --out";
    // 2: the plans' and grasps' complete MoveIt messages (as the grasps file's version 2).
    const SCHEMA_VERSION: u32 = 2;
    const SCHEMA_NAME: &'static str = "scene";
    fn schema_version(&self) -> u32 {
        self.schema_version
    }
}

/// One planned object of a scene, as [`SceneFile::of`] takes it.
pub struct PlannedObject<'a> {
    /// Its cluster's id.
    pub cluster: usize,
    /// The cluster as an object, cloud frame.
    pub object: &'a crate::input::Object,
    /// Its plan.
    pub plan: &'a crate::planning::Plan,
}

impl SceneFile {
    /// The file of `scene` and its planned objects, MoveIt grasps in `frames` (stamped with
    /// its `frame_id`, the camera's).
    pub fn of(
        scene: &crate::perception::Scene,
        planned: &[PlannedObject<'_>],
        hand: &crate::hand::HandModel,
        params: &crate::planning::PlanParams,
        frames: &MoveitFrames,
        (allow_unseen, one_sided): (bool, crate::perception::OneSided),
    ) -> SceneFile {
        let camera_from_cloud = scene.cloud_from_camera.inverse();
        let world_from_cloud = scene.cloud_from_world.map(|p| p.inverse());
        let up_in_camera = camera_from_cloud.transform_vector(scene.support.plane.normal);
        let objects = planned
            .iter()
            .map(|p| {
                let count = p.plan.grasps.len();
                let frames = MoveitFrames {
                    allowed_touch_objects: vec![format!("cluster_{}", p.cluster)],
                    ..frames.clone()
                };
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
                            moveit_grasp: MoveitGrasp::of(
                                &frames,
                                &camera_from_hand,
                                up_in_camera,
                                g,
                                count,
                            ),
                        }
                    })
                    .collect();
                SceneObjectRecord {
                    cluster: p.cluster,
                    // The plan's poses are in the cloud's frame, not the camera's.
                    plan: PlanFile::with_moveit(
                        p.object,
                        hand,
                        params,
                        p.plan,
                        &MoveitFrames { frame_id: super::OBJECT_FRAME_ID.into(), ..frames.clone() },
                    ),
                    grasps,
                }
            })
            .collect();
        let plane = scene.support.plane;
        SceneFile {
            schema_version: Self::SCHEMA_VERSION,
            boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
            source: scene.source.clone(),
            frame_id: frames.frame_id.clone(),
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
