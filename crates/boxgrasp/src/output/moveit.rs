//! ROS messages as the files write them: a complete `moveit_msgs/Grasp` per pose and a
//! `shape_msgs/SolidPrimitive` per box, with the messages' field names and the JSON layout of
//! ROS 2 (`builtin_interfaces` times as `{sec, nanosec}`, no `header.seq`), so that a ROS 2 node
//! fills a message from a file's object with `rosidl_runtime_py.set_message_fields` and no
//! adapter. (ROS 1 names the time fields `secs`/`nsecs` and has `header.seq`.)

use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};
use crate::hand::{HandModel, MoveitHand, check_frame_name};
use crate::math::{Pose, Real, Vec3};
use crate::planning::Grasp;

/// A ROS 2 `builtin_interfaces/Time` or `Duration`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct RosTime {
    /// Whole seconds.
    pub sec: i32,
    /// Nanoseconds past `sec`, below 1e9.
    pub nanosec: u32,
}

impl RosTime {
    /// `seconds` (finite, at least 0, at most an hour as the hand file allows) as a duration.
    ///
    /// ```
    /// let t = boxgrasp::output::RosTime::from_seconds(2.5);
    /// assert_eq!((t.sec, t.nanosec), (2, 500_000_000));
    /// ```
    pub fn from_seconds(seconds: f64) -> Self {
        let nanos = (seconds.clamp(0.0, i32::MAX as f64) * 1e9).round() as u64;
        Self { sec: (nanos / 1_000_000_000) as i32, nanosec: (nanos % 1_000_000_000) as u32 }
    }
}

/// A ROS 2 `std_msgs/Header`: the stamp is zero (tf2 then takes the latest transform).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitHeader {
    /// Zero.
    pub stamp: RosTime,
    /// The frame the pose or vector is expressed in (`--frame-id`; `object` by default, a
    /// scene's camera frame).
    pub frame_id: String,
}

impl MoveitHeader {
    fn of(frame_id: &str) -> Self {
        Self { stamp: RosTime::default(), frame_id: frame_id.to_string() }
    }
}

/// A ROS `geometry_msgs/Point` or `Vector3`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitXyz {
    /// x, metres (or a unit vector's component).
    pub x: Real,
    /// y.
    pub y: Real,
    /// z.
    pub z: Real,
}

impl MoveitXyz {
    fn of(v: Vec3) -> Self {
        Self { x: v.x, y: v.y, z: v.z }
    }
}

/// A ROS `geometry_msgs/Quaternion`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitQuaternion {
    /// x.
    pub x: Real,
    /// y.
    pub y: Real,
    /// z.
    pub z: Real,
    /// w.
    pub w: Real,
}

/// A ROS `geometry_msgs/Pose`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitPose {
    /// Metres.
    pub position: MoveitXyz,
    /// Unit quaternion.
    pub orientation: MoveitQuaternion,
}

impl MoveitPose {
    /// The message of `pose`.
    pub fn of(pose: &Pose) -> Self {
        let [x, y, z, w] = pose.quat_xyzw();
        Self {
            position: MoveitXyz::of(pose.translation),
            orientation: MoveitQuaternion { x, y, z, w },
        }
    }
}

/// A ROS `geometry_msgs/PoseStamped`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitPoseStamped {
    /// Its frame.
    pub header: MoveitHeader,
    /// The pose in that frame.
    pub pose: MoveitPose,
}

/// A ROS `geometry_msgs/Vector3Stamped`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitVectorStamped {
    /// Its frame.
    pub header: MoveitHeader,
    /// A unit direction in that frame.
    pub vector: MoveitXyz,
}

/// A ROS `moveit_msgs/GripperTranslation`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitGripperTranslation {
    /// The direction of travel.
    pub direction: MoveitVectorStamped,
    /// Metres (a `float32` in the message).
    pub desired_distance: Real,
    /// Metres (a `float32` in the message).
    pub min_distance: Real,
}

impl MoveitGripperTranslation {
    fn of(frame_id: &str, direction: Vec3, desired_m: f64, min_m: f64) -> Self {
        Self {
            direction: MoveitVectorStamped {
                header: MoveitHeader::of(frame_id),
                vector: MoveitXyz::of(direction),
            },
            desired_distance: desired_m,
            min_distance: min_m,
        }
    }
}

/// A ROS `trajectory_msgs/JointTrajectoryPoint`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitJointTrajectoryPoint {
    /// One per joint of the trajectory, in its order.
    pub positions: Vec<Real>,
    /// Empty: postures give positions only.
    pub velocities: Vec<Real>,
    /// Empty.
    pub accelerations: Vec<Real>,
    /// Empty.
    pub effort: Vec<Real>,
    /// When the posture is reached.
    pub time_from_start: RosTime,
}

/// A ROS `trajectory_msgs/JointTrajectory`: a hand posture, one point.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitJointTrajectory {
    /// An empty frame, as MoveIt leaves it for postures.
    pub header: MoveitHeader,
    /// The hand's actuated joints (the hand file's `moveit.joint_names`).
    pub joint_names: Vec<String>,
    /// One point; none when the hand names no joints.
    pub points: Vec<MoveitJointTrajectoryPoint>,
}

impl MoveitJointTrajectory {
    fn posture(hand: &MoveitHand, positions: &[f64], time_s: f64) -> Self {
        let points = if hand.joint_names.is_empty() {
            Vec::new()
        } else {
            vec![MoveitJointTrajectoryPoint {
                positions: positions.to_vec(),
                velocities: Vec::new(),
                accelerations: Vec::new(),
                effort: Vec::new(),
                time_from_start: RosTime::from_seconds(time_s),
            }]
        };
        Self { header: MoveitHeader::of(""), joint_names: hand.joint_names.clone(), points }
    }
}

/// A grasp as a complete ROS `moveit_msgs/Grasp` (every field of the message, nothing else),
/// so that a ROS user loads it with no adapter.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitGrasp {
    /// `grasp_N`.
    pub id: String,
    /// The open hand (the hand file's `moveit.open_positions`).
    pub pre_grasp_posture: MoveitJointTrajectory,
    /// The closed hand (`moveit.closed_positions`).
    pub grasp_posture: MoveitJointTrajectory,
    /// The pose of the hand's parent link (the hand record's `moveit_link`), in `frame_id`.
    pub grasp_pose: MoveitPoseStamped,
    /// In (0, 1], higher first: the planner's order (`1 - id / count`), or the physics trial's
    /// quality after `simulate --update-grasps`.
    pub grasp_quality: Real,
    /// Along the palm normal (the hand's z), towards the object.
    pub pre_grasp_approach: MoveitGripperTranslation,
    /// Along the object's up: the lift.
    pub post_grasp_retreat: MoveitGripperTranslation,
    /// Back along the approach (the hand's -z), the approach's distances.
    pub post_place_retreat: MoveitGripperTranslation,
    /// Newtons (a `float32`); 0 or less: none (the hand file's `moveit.max_contact_force_n`).
    pub max_contact_force: Real,
    /// The object's collision-object id (`--object-id`).
    pub allowed_touch_objects: Vec<String>,
}

/// How a file's grasps become MoveIt messages: the frame they are stamped with, the hand frame
/// whose pose they give, and the object they may touch.
#[derive(Clone, Debug, PartialEq)]
pub struct MoveitOptions {
    /// `header.frame_id` of every pose and direction (default [`OBJECT_FRAME_ID`]).
    pub frame_id: String,
    /// The hand frame `grasp_pose` gives: `None` (the default) the hand file's
    /// `moveit.parent_link`, or `palm` for the planner's palm frame.
    pub hand_frame: Option<String>,
    /// `allowed_touch_objects` (default `["object"]`).
    pub allowed_touch_objects: Vec<String>,
}

impl Default for MoveitOptions {
    fn default() -> Self {
        Self {
            frame_id: OBJECT_FRAME_ID.to_string(),
            hand_frame: None,
            allowed_touch_objects: vec![OBJECT_FRAME_ID.to_string()],
        }
    }
}

/// The frame every pose of a grasps file is expressed in by default (`header.frame_id`).
pub const OBJECT_FRAME_ID: &str = "object";

/// [`MoveitOptions`] checked against a hand: what [`MoveitGrasp::of`] needs.
#[derive(Clone, Debug, PartialEq)]
pub struct MoveitFrames {
    /// The hand's `[moveit]` table.
    pub hand: MoveitHand,
    /// The link whose pose `grasp_pose` gives.
    pub link: String,
    /// The planner's palm frame in that link.
    pub link_from_palm: Pose,
    /// `header.frame_id`.
    pub frame_id: String,
    /// `allowed_touch_objects`.
    pub allowed_touch_objects: Vec<String>,
}

impl MoveitFrames {
    /// The frames of `options` for `hand`.
    ///
    /// ```
    /// use boxgrasp::output::{MoveitFrames, MoveitOptions};
    /// let hand = boxgrasp::hand::load_hand("softhand-urdf")?;
    /// let frames = MoveitFrames::new(&hand, &MoveitOptions::default())?;
    /// assert_eq!(frames.link, "soft_hand_palm_link");
    /// let bad = MoveitOptions { frame_id: "my camera".into(), ..MoveitOptions::default() };
    /// assert!(MoveitFrames::new(&hand, &bad).unwrap_err().to_string().contains("space"));
    /// # Ok::<(), boxgrasp::Error>(())
    /// ```
    ///
    /// # Errors
    /// A frame id or touch object that is no ROS name (a space, an empty name), or a hand frame
    /// the hand does not have.
    pub fn new(hand: &HandModel, options: &MoveitOptions) -> Result<Self> {
        let parameter = |name, message| Error::Parameter { name, message };
        check_frame_name(&options.frame_id).map_err(|m| parameter("frame_id", m))?;
        for id in &options.allowed_touch_objects {
            check_frame_name(id).map_err(|m| parameter("object_id", m))?;
        }
        let link_from_palm = hand
            .moveit
            .link_from_palm_of(options.hand_frame.as_deref())
            .map_err(|message| Error::Hand { hand: hand.name.clone(), message })?;
        let link = options.hand_frame.clone().unwrap_or_else(|| hand.moveit.parent_link.clone());
        Ok(Self {
            hand: hand.moveit.clone(),
            link,
            link_from_palm,
            frame_id: options.frame_id.clone(),
            allowed_touch_objects: options.allowed_touch_objects.clone(),
        })
    }
}

impl MoveitGrasp {
    /// `grasp` (one of `count`) with the palm pose `frame_from_hand` in the frame of `frames`,
    /// where the object's up is `up_in_frame`. `grasp_pose` is the link's pose
    /// (`frame_from_hand * link_from_palm^-1`); `grasp_quality` is `1 - id / count`.
    pub fn of(
        frames: &MoveitFrames,
        frame_from_hand: &Pose,
        up_in_frame: Vec3,
        grasp: &Grasp,
        count: usize,
    ) -> Self {
        let h = &frames.hand;
        let frame_id = frames.frame_id.as_str();
        let frame_from_link = *frame_from_hand * frames.link_from_palm.inverse();
        let approach = frame_from_hand.rotation_matrix().z_axis;
        Self {
            id: format!("grasp_{}", grasp.id),
            pre_grasp_posture: MoveitJointTrajectory::posture(h, &h.open_positions, h.open_time_s),
            grasp_posture: MoveitJointTrajectory::posture(h, &h.closed_positions, h.close_time_s),
            grasp_pose: MoveitPoseStamped {
                header: MoveitHeader::of(frame_id),
                pose: MoveitPose::of(&frame_from_link),
            },
            grasp_quality: 1.0 - grasp.id as f64 / count.max(1) as f64,
            pre_grasp_approach: MoveitGripperTranslation::of(
                frame_id,
                approach,
                h.approach_desired_distance_m,
                h.approach_min_distance_m,
            ),
            post_grasp_retreat: MoveitGripperTranslation::of(
                frame_id,
                up_in_frame.normalize_or_zero(),
                h.retreat_desired_distance_m,
                h.retreat_min_distance_m,
            ),
            post_place_retreat: MoveitGripperTranslation::of(
                frame_id,
                -approach,
                h.approach_desired_distance_m,
                h.approach_min_distance_m,
            ),
            max_contact_force: h.max_contact_force_n,
            allowed_touch_objects: frames.allowed_touch_objects.clone(),
        }
    }
}

/// A ROS `shape_msgs/SolidPrimitive`, here always a `BOX` (`type` 1) with its full side
/// lengths (`dimensions` = `[BOX_X, BOX_Y, BOX_Z]`, metres), centred on its pose. The fields a
/// box uses only: newer distributions' `polygon` (for prisms) is left to its default.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct MoveitSolidPrimitive {
    /// 1: `BOX`.
    #[serde(rename = "type")]
    pub kind: u8,
    /// Full side lengths along the box's x, y, z, metres.
    pub dimensions: Vec<Real>,
}

/// `shape_msgs/SolidPrimitive.BOX`.
pub const SOLID_PRIMITIVE_BOX: u8 = 1;

impl MoveitSolidPrimitive {
    /// A box of these half extents.
    pub fn boxed(half_extents: Vec3) -> Self {
        Self { kind: SOLID_PRIMITIVE_BOX, dimensions: (2.0 * half_extents).to_array().to_vec() }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Quat;

    #[test]
    fn the_grasp_pose_is_the_links_and_the_postures_the_hands() {
        let hand = crate::hand::load_hand("softhand-urdf").unwrap();
        let frames = MoveitFrames::new(&hand, &MoveitOptions::default()).unwrap();
        // Palm facing down (hand z = -object z) 10 cm above the origin.
        let object_from_hand =
            Pose::new(Quat::from_rotation_x(std::f64::consts::PI), Vec3::Z * 0.1);
        let grasp =
            Grasp { id: 1, box_id: Some(0), object_from_hand, x_t_m: 0.0, alpha_t_rad: 0.0 };
        let m = MoveitGrasp::of(&frames, &object_from_hand, Vec3::Z, &grasp, 4);
        // The link's pose, moved back into the palm frame, is the planned palm pose.
        let p = m.grasp_pose.pose;
        let o = p.orientation;
        let object_from_link = Pose::new(
            Quat::from_xyzw(o.x, o.y, o.z, o.w),
            Vec3::new(p.position.x, p.position.y, p.position.z),
        );
        let back = object_from_link * hand.moveit.link_from_palm;
        assert!((back.translation - object_from_hand.translation).length() < 1e-12);
        assert!(back.rotation.dot(object_from_hand.rotation).abs() > 1.0 - 1e-12);
        // The link's origin (the wrist end) is 113.4 mm behind the palm origin, away from the
        // fingers (hand -y), and 11.6 mm behind the palm surface (hand -z, here +object z).
        let expected = object_from_hand.transform_point(Vec3::new(0.0, -0.1134, -0.0116));
        assert!((object_from_link.translation - expected).length() < 1e-12);
        assert_eq!(m.grasp_posture.joint_names, ["soft_hand_synergy_joint"]);
        assert_eq!(m.grasp_posture.points[0].positions, [1.0]);
        assert_eq!(m.grasp_posture.points[0].time_from_start, RosTime { sec: 3, nanosec: 0 });
        assert_eq!(m.pre_grasp_posture.points[0].positions, [0.0]);
        assert_eq!(m.pre_grasp_approach.direction.vector.z, -1.0);
        assert_eq!(m.post_grasp_retreat.direction.vector.z, 1.0);
        assert_eq!(m.post_place_retreat.direction.vector.z, 1.0);
        assert_eq!(m.grasp_quality, 0.75);
        assert_eq!(m.allowed_touch_objects, ["object"]);
        // The palm frame asked for by name: the palm pose itself.
        let palm = MoveitOptions { hand_frame: Some("palm".into()), ..MoveitOptions::default() };
        let frames = MoveitFrames::new(&hand, &palm).unwrap();
        let m = MoveitGrasp::of(&frames, &object_from_hand, Vec3::Z, &grasp, 4);
        assert!((m.grasp_pose.pose.position.z - 0.1).abs() < 1e-15);
        let wrist = MoveitOptions { hand_frame: Some("wrist".into()), ..MoveitOptions::default() };
        let e = MoveitFrames::new(&hand, &wrist).unwrap_err().to_string();
        assert!(
            e.contains("unknown hand frame `wrist`") && e.contains("soft_hand_palm_link"),
            "{e}"
        );
    }

    #[test]
    fn a_hand_without_joints_has_empty_postures() {
        let hand = crate::hand::load_hand("parallel-gripper").unwrap();
        let frames = MoveitFrames::new(&hand, &MoveitOptions::default()).unwrap();
        assert_eq!(frames.link, "palm");
        let grasp = Grasp {
            id: 0,
            box_id: None,
            object_from_hand: Pose::default(),
            x_t_m: 0.0,
            alpha_t_rad: 0.0,
        };
        let m = MoveitGrasp::of(&frames, &Pose::default(), Vec3::Z, &grasp, 1);
        assert!(m.grasp_posture.joint_names.is_empty() && m.grasp_posture.points.is_empty());
    }
}
