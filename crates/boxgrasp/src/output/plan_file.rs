//! The grasps file of `boxgrasp plan` (read again by `simulate` and `render`) and the records
//! it shares with the other files: the object, a box (with its ROS `shape_msgs/SolidPrimitive`),
//! a grasp with its ROS `moveit_msgs/Grasp` (see [`super::moveit`]). Metres, radians, the
//! object's frame.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use super::OutputFile;
use super::moveit::{MoveitFrames, MoveitGrasp, MoveitOptions, MoveitPose, MoveitSolidPrimitive};
use crate::decomposition::BoxNode;
use crate::error::{Error, Result};
use crate::geometry::OrientedBox;
use crate::hand::HandModel;
use crate::input::Object;
use crate::math::{Mat3, Pose, Quat, Real, Vec3, mat3_rows};
use crate::planning::{Grasp, Plan, PlanParams};
use crate::simulation::{CriterionResult, Outcome, SuccessCriterion, TrialResult};

/// What identifies the object a file was made from, so that a file is never applied to
/// another object ([`ObjectRecord::check_same_object`]).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ObjectRecord {
    /// Where the object was read from: a path, `builtin:NAME`, `<points>` or `<mesh>`.
    pub source: String,
    /// [`Object::fingerprint`]: files are refused for any other object.
    pub fingerprint: String,
    /// How many points the object has.
    pub points: usize,
    /// Axis-aligned bounds of the points, metres.
    pub bounds_min: [Real; 3],
    /// See `bounds_min`.
    pub bounds_max: [Real; 3],
    /// Unit vector pointing up, in the object frame.
    pub up: [Real; 3],
}

impl ObjectRecord {
    /// The record of `object`.
    pub fn of(object: &Object) -> Self {
        let (lo, hi) = object.bounds();
        Self {
            source: object.source.clone(),
            fingerprint: object.fingerprint(),
            points: object.points.len(),
            bounds_min: lo.to_array(),
            bounds_max: hi.to_array(),
            up: object.up.to_array(),
        }
    }

    /// The one check that a file (`what`: "the grasps file", "the results") was made from
    /// `object`: the same fingerprint (the same points, bit for bit) and the same bounds.
    ///
    /// ```
    /// use boxgrasp::input::{LoadOptions, load};
    /// use boxgrasp::output::ObjectRecord;
    /// let mug = load("builtin:mug", &LoadOptions::default())?.object;
    /// let pot = load("builtin:pot", &LoadOptions::default())?.object;
    /// let record = ObjectRecord::of(&mug);
    /// assert!(record.check_same_object(&mug, "the grasps file").is_ok());
    /// let e = record.check_same_object(&pot, "the grasps file").unwrap_err().to_string();
    /// assert!(e.contains("fingerprint"), "{e}");
    /// # Ok::<(), boxgrasp::Error>(())
    /// ```
    ///
    /// # Errors
    /// The fingerprint or the bounds differ; the message says to give the object the file was
    /// made from, or to make the file again on this object.
    pub fn check_same_object(&self, object: &Object, what: &str) -> Result<()> {
        let here = ObjectRecord::of(object);
        let differ =
            |message: String| Err(Error::Object { object: object.source.clone(), message });
        if self.fingerprint != here.fingerprint {
            return differ(format!(
                "{what} was made from another object ({}, fingerprint {}; this object's \
                 fingerprint is {}): give the object it was made from, or make it again on \
                 this object",
                self.source, self.fingerprint, here.fingerprint
            ));
        }
        let scale = (0..3).map(|i| here.bounds_max[i] - here.bounds_min[i]).fold(1e-9, Real::max);
        let close = |a: [Real; 3], b: [Real; 3]| {
            a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-6 * scale)
        };
        if !close(self.bounds_min, here.bounds_min) || !close(self.bounds_max, here.bounds_max) {
            return differ(format!(
                "{what} names other object bounds than this object's (read with other --units \
                 or --up?): read the object as it was read then, or make the file again"
            ));
        }
        Ok(())
    }
}

/// One box, as written by `decompose` and `plan`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BoxRecord {
    /// Position in the chosen order (0 = first to grasp).
    pub id: usize,
    /// Breadth-first index of the node in the decomposition tree.
    pub node_id: usize,
    /// The parent node's `node_id` (`None` for the root).
    pub parent: Option<usize>,
    /// Depth in the tree (root = 0).
    pub depth: u32,
    /// Centre, metres.
    pub center: [Real; 3],
    /// Rows of the matrix whose columns are the box axes, longest first.
    pub rotation: [[Real; 3]; 3],
    /// Half the side along each axis, metres.
    pub half_extents: [Real; 3],
    /// m^3.
    pub volume: Real,
    /// Points in the box's node.
    pub point_count: usize,
    /// The node's point indices (`decompose --indices` only).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_indices: Option<Vec<u32>>,
    /// The box as a ROS `shape_msgs/SolidPrimitive` (`BOX`, full side lengths), for planners
    /// that take cuboids (a `moveit_msgs/CollisionObject`'s `primitives`).
    pub solid_primitive: MoveitSolidPrimitive,
    /// Its `geometry_msgs/Pose` in the file's frame (the object's), the centre and axes of the
    /// box (a `CollisionObject`'s `primitive_poses`).
    pub primitive_pose: MoveitPose,
}

impl BoxRecord {
    /// The record of `node`, `id`-th in the order; its point indices when `with_indices`.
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
            solid_primitive: MoveitSolidPrimitive::boxed(b.half_extents),
            primitive_pose: MoveitPose::of(&b.world_from_box),
        }
    }

    /// The box this record describes: the one decoding of a file's box.
    ///
    /// # Errors
    /// A rotation that is not a rotation (to 1e-6) or non-finite half extents or centre.
    pub fn oriented_box(&self) -> Result<OrientedBox> {
        let r = self.rotation;
        let rotation = Mat3::from_cols(
            Vec3::new(r[0][0], r[1][0], r[2][0]),
            Vec3::new(r[0][1], r[1][1], r[2][1]),
            Vec3::new(r[0][2], r[1][2], r[2][2]),
        );
        let orthonormal = (rotation.transpose() * rotation - Mat3::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|v| v.abs() < 1e-6);
        let half_extents = Vec3::from_array(self.half_extents);
        let center = Vec3::from_array(self.center);
        if !orthonormal
            || rotation.determinant() < 0.0
            || !half_extents.is_finite()
            || !center.is_finite()
        {
            return Err(Error::File {
                message: format!(
                    "box {} has a rotation that is not a rotation, or a non-finite centre or \
                     half extents: the file is corrupt; write it again",
                    self.id
                ),
            });
        }
        Ok(OrientedBox { world_from_box: Pose::from_axes(rotation, center), half_extents })
    }
}

/// One grasp, as written by `plan`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GraspRecord {
    /// Index in the file's grasps as planned (kept when `--update-grasps` reorders them).
    pub id: usize,
    /// The box it was aligned to (`None` for the surface baseline).
    pub box_id: Option<usize>,
    /// Hand frame origin in the object frame, metres.
    pub position: [Real; 3],
    /// Hand orientation in the object frame, (x, y, z, w) as ROS writes it.
    pub quat_xyzw: [Real; 4],
    /// `object_from_hand`, 4x4 row-major.
    pub transform: [[Real; 4]; 4],
    /// Translation along the hand's x from the aligned pose, metres.
    pub x_t_m: Real,
    /// Rotation about the hand's x from the aligned pose, radians.
    pub alpha_t_rad: Real,
    /// The same pose as a complete ROS `moveit_msgs/Grasp`: the pose of the hand's parent link
    /// (the file's `hand.moveit_link`), stamped with the file's `--frame-id`.
    pub moveit_grasp: MoveitGrasp,
    /// What the physics trial made of this pose (written by `simulate --update-grasps`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trial: Option<GraspTrial>,
}

/// A pose's trial outcomes and the quality measured from them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct GraspTrial {
    /// In [0, 1]: see [`GraspTrial::of`].
    pub quality: Real,
    /// One per criterion run.
    pub outcomes: Vec<CriterionOutcome>,
}

/// One criterion's outcome of a trial.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct CriterionOutcome {
    /// The criterion.
    pub criterion: SuccessCriterion,
    /// How it ended.
    pub outcome: Outcome,
}

impl GraspTrial {
    /// The outcomes of `result`, and its quality: the mean over the criteria run of a score
    /// per criterion: 0 for a failure or an invalid run; 1 for a success, except that an
    /// `authors` success whose object was ejected scores 0, and a `lift` success scores
    /// `1 - 0.5 max(d / d_max, r / r_max)` by how far (`d`) and how much (`r`) the object moved
    /// in the palm, against the criterion's limits (a still object 1, one at a limit 0.5).
    pub fn of(result: &TrialResult, lift_limits: (Real, Real)) -> Self {
        let (max_displacement_m, max_rotation_rad) = lift_limits;
        let score = |c: &CriterionResult| match (c.criterion, c.outcome) {
            (_, Outcome::Failure | Outcome::Invalid) => 0.0,
            (SuccessCriterion::Authors, Outcome::Success) if result.ejected() => 0.0,
            (SuccessCriterion::Lift, Outcome::Success) => {
                let moved = (c.displacement_m / max_displacement_m)
                    .max(c.rotation_rad / max_rotation_rad)
                    .clamp(0.0, 1.0);
                1.0 - 0.5 * moved
            }
            (_, Outcome::Success) => 1.0,
        };
        let quality = if result.criteria.is_empty() {
            0.0
        } else {
            result.criteria.iter().map(score).sum::<Real>() / result.criteria.len() as Real
        };
        let outcomes = result
            .criteria
            .iter()
            .map(|c| CriterionOutcome { criterion: c.criterion, outcome: c.outcome })
            .collect();
        Self { quality, outcomes }
    }
}

impl GraspRecord {
    /// The record of `grasp`, one of `count` in the object frame, whose up is `up`; its MoveIt
    /// message in `frames`.
    pub fn of(grasp: &Grasp, count: usize, frames: &MoveitFrames, up: Vec3) -> Self {
        let pose = &grasp.object_from_hand;
        Self {
            id: grasp.id,
            box_id: grasp.box_id,
            position: pose.translation.to_array(),
            quat_xyzw: pose.quat_xyzw(),
            transform: pose.to_rows4(),
            x_t_m: grasp.x_t_m,
            alpha_t_rad: grasp.alpha_t_rad,
            moveit_grasp: MoveitGrasp::of(frames, pose, up, grasp, count),
            trial: None,
        }
    }

    /// The hand pose `object_from_hand`: the one decoding of a file's pose. The quaternion is
    /// normalised when its length is within 1e-3 of 1 (rounded by hand or by another tool).
    ///
    /// # Errors
    /// A non-finite position, or a quaternion that is not of unit length.
    pub fn object_from_hand(&self) -> Result<Pose> {
        let [x, y, z, w] = self.quat_xyzw;
        let q = Quat::from_xyzw(x, y, z, w);
        let position = Vec3::from_array(self.position);
        if !q.is_finite() || (q.length() - 1.0).abs() >= 1e-3 || !position.is_finite() {
            return Err(Error::File {
                message: format!(
                    "grasp {} has a quaternion that is not of unit length or a non-finite \
                     position: the file is corrupt; write it again with `boxgrasp plan`",
                    self.id
                ),
            });
        }
        Ok(Pose::new(q.normalize(), position))
    }
}

/// The hand a plan was made for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct HandRecord {
    /// A preset name or a hand file's name.
    pub name: String,
    /// The hand frame convention in words.
    pub frame: String,
    /// The link whose pose the grasps' `moveit_grasp.grasp_pose` gives: the hand file's
    /// `moveit.parent_link`, or `palm` (the planner's palm frame, `--hand-frame palm`).
    pub moveit_link: String,
    /// The planner's palm frame (the grasps' `position` and `quat_xyzw`) in that link:
    /// `p_in_link = link_from_palm * p_in_palm`.
    pub link_from_palm: super::PoseRecord,
}

impl HandRecord {
    /// The record of `hand`, its MoveIt link that of `frames`.
    pub fn of(hand: &HandModel, frames: &MoveitFrames) -> Self {
        Self {
            name: hand.name.clone(),
            frame: hand.frame.clone(),
            moveit_link: frames.link.clone(),
            link_from_palm: super::PoseRecord::of(&frames.link_from_palm),
        }
    }
}

/// The whole output of `boxgrasp plan` (and the input of `simulate` and `render`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct PlanFile {
    /// The layout's version, [`PlanFile::SCHEMA_VERSION`].
    #[cfg_attr(feature = "schema", schemars(extend("const" = 2)))]
    pub schema_version: u32,
    /// The boxgrasp that wrote it.
    pub boxgrasp_version: String,
    /// The object planned on.
    pub object: ObjectRecord,
    /// The hand planned for.
    pub hand: HandRecord,
    /// `mvbb` or `surface`.
    pub method: String,
    /// The seed of the planner's random choices.
    pub seed: u64,
    /// The boxes, in order.
    pub boxes: Vec<BoxRecord>,
    /// The kept poses.
    pub grasps: Vec<GraspRecord>,
    /// Rejected poses, counted by reason.
    pub rejections: BTreeMap<String, u64>,
}

impl OutputFile for PlanFile {
    const KIND: &'static str = "grasps file";
    const WRITTEN_BY: &'static str = "boxgrasp plan";
    // 2: complete MoveIt grasps of the hand's parent link (1: the palm's pose, fewer fields).
    const SCHEMA_VERSION: u32 = 2;
    const SCHEMA_NAME: &'static str = "plan";
    fn schema_version(&self) -> u32 {
        self.schema_version
    }
}

impl PlanFile {
    /// The file of `plan`, made for `object` and `hand` with `params`, its MoveIt grasps with
    /// the default [`MoveitOptions`] (frame `object`, the hand's parent link).
    ///
    /// # Panics
    /// Never: the default options hold for every hand (see [`PlanFile::with_moveit`]).
    pub fn of(object: &Object, hand: &HandModel, params: &PlanParams, plan: &Plan) -> Self {
        let frames = MoveitFrames::new(hand, &MoveitOptions::default())
            .expect("the default MoveIt options hold for every hand");
        Self::with_moveit(object, hand, params, plan, &frames)
    }

    /// [`PlanFile::of`] with the MoveIt grasps in `frames` (see [`MoveitFrames::new`]).
    pub fn with_moveit(
        object: &Object,
        hand: &HandModel,
        params: &PlanParams,
        plan: &Plan,
        frames: &MoveitFrames,
    ) -> Self {
        let count = plan.grasps.len();
        PlanFile {
            schema_version: Self::SCHEMA_VERSION,
            boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
            object: ObjectRecord::of(object),
            hand: HandRecord::of(hand, frames),
            method: plan.method.as_str().to_string(),
            seed: params.seed,
            boxes: plan
                .decomposition
                .leaves
                .iter()
                .enumerate()
                .map(|(id, node)| BoxRecord::of(id, node, false))
                .collect(),
            grasps: plan
                .grasps
                .iter()
                .map(|g| GraspRecord::of(g, count, frames, object.up))
                .collect(),
            rejections: plan.rejections.clone(),
        }
    }

    /// Every grasp's pose, in the file's order.
    ///
    /// # Errors
    /// As [`GraspRecord::object_from_hand`].
    pub fn poses(&self) -> Result<Vec<Pose>> {
        self.grasps.iter().map(GraspRecord::object_from_hand).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn result(outcomes: &[(SuccessCriterion, Outcome, f64)], ejected: bool) -> TrialResult {
        TrialResult {
            early_contact: false,
            after_closing: Some(crate::simulation::ClosingState {
                origin_speed_m_s: 0.01,
                com_speed_m_s: 0.02,
                links_touching: Vec::new(),
                ejected,
            }),
            invalid_reason: None,
            criteria: outcomes
                .iter()
                .map(|&(criterion, outcome, displacement_m)| CriterionResult {
                    criterion,
                    outcome,
                    displacement_m,
                    rotation_rad: 0.0,
                    speed_m_s: 0.0,
                    links_in_contact: 2,
                    reason: None,
                })
                .collect(),
            simulated_s: 7.0,
            time_step_s: 0.005,
            solver_iterations: 4,
            palm_motion: None,
            closed_hand: None,
        }
    }

    #[test]
    fn quality_is_the_mean_score_of_the_criteria_run() {
        use Outcome::{Failure, Invalid, Success};
        use SuccessCriterion::{Authors, Lift, Release};
        let limits = (0.02, 15f64.to_radians());
        let q = |outcomes: &[(SuccessCriterion, Outcome, f64)], ejected| {
            GraspTrial::of(&result(outcomes, ejected), limits).quality
        };
        let all = [(Authors, Success, 0.0), (Release, Success, 0.0), (Lift, Success, 0.0)];
        assert_eq!(q(&all, false), 1.0);
        // A lift success at the displacement limit scores a half.
        let slid = [(Authors, Success, 0.0), (Release, Success, 0.0), (Lift, Success, 0.02)];
        assert!((q(&slid, false) - 2.5 / 3.0).abs() < 1e-12);
        // An ejected object is no authors success.
        assert_eq!(q(&[(Authors, Success, 0.0)], true), 0.0);
        assert_eq!(q(&[(Authors, Success, 0.0), (Lift, Invalid, 0.0)], false), 0.5);
        assert_eq!(q(&[(Release, Failure, 0.0)], false), 0.0);
        assert_eq!(q(&[], false), 0.0);
    }
}
