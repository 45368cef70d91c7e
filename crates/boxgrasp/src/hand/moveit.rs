//! What a ROS/MoveIt program needs of a hand beyond its collision boxes, so that a planned
//! grasp is a complete `moveit_msgs/Grasp`: the link whose pose the grasp gives, the hand's
//! actuated joints open and closed, and the approach and retreat travel. The `[moveit]` table
//! of a hand file (docs/hand-format.md); every field has a default, so older files stay valid.

use crate::math::{Pose, Quat, Vec3};

/// The name of the planner's own palm frame when it stands for a link (`--hand-frame palm`, and
/// the parent link of a hand file without one).
pub const PALM_FRAME: &str = "palm";

/// A hand's MoveIt side (`[moveit]` of the hand file).
#[derive(Clone, Debug, PartialEq)]
pub struct MoveitHand {
    /// The end effector's parent link in the robot's URDF: `grasp_pose` is this link's pose
    /// (default [`PALM_FRAME`], the planner's palm frame itself).
    pub parent_link: String,
    /// The planner's palm frame in that link: `p_in_link = link_from_palm * p_in_palm`
    /// (default identity).
    pub link_from_palm: Pose,
    /// `pre_grasp_approach.desired_distance`, metres (default 0.10).
    pub approach_desired_distance_m: f64,
    /// `pre_grasp_approach.min_distance`, metres (default 0.02).
    pub approach_min_distance_m: f64,
    /// `post_grasp_retreat.desired_distance`, metres (default 0.10).
    pub retreat_desired_distance_m: f64,
    /// `post_grasp_retreat.min_distance`, metres (default 0.05).
    pub retreat_min_distance_m: f64,
    /// The actuated joints of the hand, in URDF names (default none; the SoftHand has one,
    /// its synergy joint).
    pub joint_names: Vec<String>,
    /// Their positions in `pre_grasp_posture` (the open hand), one per joint.
    pub open_positions: Vec<f64>,
    /// Their positions in `grasp_posture` (the closed hand), one per joint.
    pub closed_positions: Vec<f64>,
    /// `time_from_start` of the open posture, seconds (default 0.5).
    pub open_time_s: f64,
    /// `time_from_start` of the closed posture, seconds (default 1.0).
    pub close_time_s: f64,
    /// `max_contact_force`, newtons; 0 or less disables it, as in the message (default 0).
    pub max_contact_force_n: f64,
}

impl Default for MoveitHand {
    fn default() -> Self {
        Self {
            parent_link: PALM_FRAME.to_string(),
            link_from_palm: Pose::default(),
            approach_desired_distance_m: 0.10,
            approach_min_distance_m: 0.02,
            retreat_desired_distance_m: 0.10,
            retreat_min_distance_m: 0.05,
            joint_names: Vec::new(),
            open_positions: Vec::new(),
            closed_positions: Vec::new(),
            open_time_s: 0.5,
            close_time_s: 1.0,
            max_contact_force_n: 0.0,
        }
    }
}

impl MoveitHand {
    /// The hand frames a grasp pose may be given in: the parent link, then the palm frame
    /// (once when they are the same name).
    pub fn frames(&self) -> Vec<&str> {
        let mut frames = vec![self.parent_link.as_str()];
        if self.parent_link != PALM_FRAME {
            frames.push(PALM_FRAME);
        }
        frames
    }

    /// `link_from_palm` of the hand frame `name` (`None`: the parent link): identity for
    /// [`PALM_FRAME`].
    ///
    /// ```
    /// let hand = boxgrasp::hand::load_hand("softhand-urdf")?;
    /// let m = &hand.moveit;
    /// assert_eq!(m.link_from_palm_of(Some("palm"))?, boxgrasp::math::Pose::default());
    /// assert_eq!(m.link_from_palm_of(None)?, m.link_from_palm);
    /// let e = m.link_from_palm_of(Some("wrist")).unwrap_err();
    /// assert!(e.contains("soft_hand_palm_link"), "{e}");
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// A name that is neither the parent link nor [`PALM_FRAME`]; the message lists both.
    pub fn link_from_palm_of(&self, name: Option<&str>) -> Result<Pose, String> {
        match name {
            None => Ok(self.link_from_palm),
            Some(n) if n == self.parent_link => Ok(self.link_from_palm),
            Some(PALM_FRAME) => Ok(Pose::default()),
            Some(n) => Err(format!(
                "unknown hand frame `{}`: this hand has `{}` (its parent link, the default){}",
                crate::input::quote(n),
                self.parent_link,
                if self.parent_link == PALM_FRAME {
                    String::new()
                } else {
                    format!(" and `{PALM_FRAME}` (the planner's palm frame)")
                }
            )),
        }
    }
}

/// Whether `name` can be a ROS frame or link name: letters, digits, `_`, `/`, `-`, `.` and `:`,
/// not empty (no spaces, which tf2 and MoveIt do not take apart from names).
///
/// ```
/// use boxgrasp::hand::check_frame_name;
/// assert!(check_frame_name("camera_color_optical_frame").is_ok());
/// assert!(check_frame_name("robot/base_link").is_ok());
/// assert!(check_frame_name("my frame").unwrap_err().contains("space"));
/// assert!(check_frame_name("").is_err());
/// ```
///
/// # Errors
/// An empty name, or one with a space, a control character or another character; the message
/// names it.
pub fn check_frame_name(name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err("an empty name is no ROS frame: give one like `base_link`".into());
    }
    let allowed = |c: char| c.is_ascii_alphanumeric() || "_/-.:".contains(c);
    if let Some(c) = name.chars().find(|c| !allowed(*c)) {
        let what = if c.is_whitespace() {
            "a space".to_string()
        } else if c.is_control() {
            "a control character".to_string()
        } else {
            format!("`{c}`")
        };
        return Err(format!(
            "`{}` is not a ROS frame name: it holds {what}; use letters, digits, `_` and `/` \
             (like `camera_color_optical_frame`)",
            crate::input::quote(name)
        ));
    }
    Ok(())
}

/// The TOML record of `[moveit]`: plain fields, validated by [`MoveitRecord::into_moveit`].
#[derive(serde::Deserialize, Default)]
#[serde(deny_unknown_fields)]
pub(super) struct MoveitRecord {
    parent_link: Option<String>,
    link_from_palm: Option<PoseTomlRecord>,
    approach_desired_distance_m: Option<f64>,
    approach_min_distance_m: Option<f64>,
    retreat_desired_distance_m: Option<f64>,
    retreat_min_distance_m: Option<f64>,
    joint_names: Option<Vec<String>>,
    open_positions: Option<Vec<f64>>,
    closed_positions: Option<Vec<f64>>,
    open_time_s: Option<f64>,
    close_time_s: Option<f64>,
    max_contact_force_n: Option<f64>,
}

#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PoseTomlRecord {
    translation_m: [f64; 3],
    quat_xyzw: [f64; 4],
}

impl MoveitRecord {
    /// The validated table; the error names the field and what to give.
    pub(super) fn into_moveit(self) -> Result<MoveitHand, String> {
        let d = MoveitHand::default();
        let parent_link = self.parent_link.unwrap_or(d.parent_link);
        check_frame_name(&parent_link).map_err(|e| format!("moveit.parent_link: {e}"))?;
        let link_from_palm = match self.link_from_palm {
            None => d.link_from_palm,
            Some(p) => {
                let t = Vec3::from_array(p.translation_m);
                let [x, y, z, w] = p.quat_xyzw;
                let q = Quat::from_xyzw(x, y, z, w);
                if !(t.is_finite() && q.is_finite() && (q.length() - 1.0).abs() < 1e-3) {
                    return Err(format!(
                        "moveit.link_from_palm needs a finite translation_m and a unit quat_xyzw \
                         (x, y, z, w), got {:?} and {:?}",
                        p.translation_m, p.quat_xyzw
                    ));
                }
                Pose::new(q.normalize(), t)
            }
        };
        let distance = |name: &str, value: Option<f64>, default: f64| match value {
            None => Ok(default),
            Some(v) if v.is_finite() && v >= 0.0 => Ok(v),
            Some(v) => Err(format!("moveit.{name} = {v} must be a distance >= 0 in metres")),
        };
        let approach_desired_distance_m = distance(
            "approach_desired_distance_m",
            self.approach_desired_distance_m,
            d.approach_desired_distance_m,
        )?;
        let approach_min_distance_m = distance(
            "approach_min_distance_m",
            self.approach_min_distance_m,
            d.approach_min_distance_m,
        )?;
        let retreat_desired_distance_m = distance(
            "retreat_desired_distance_m",
            self.retreat_desired_distance_m,
            d.retreat_desired_distance_m,
        )?;
        let retreat_min_distance_m = distance(
            "retreat_min_distance_m",
            self.retreat_min_distance_m,
            d.retreat_min_distance_m,
        )?;
        for (what, min, desired) in [
            ("approach", approach_min_distance_m, approach_desired_distance_m),
            ("retreat", retreat_min_distance_m, retreat_desired_distance_m),
        ] {
            if min > desired {
                return Err(format!(
                    "moveit.{what}_min_distance_m = {min} is more than \
                     {what}_desired_distance_m = {desired}: the least travel cannot exceed the \
                     wanted one"
                ));
            }
        }
        let joint_names = self.joint_names.unwrap_or_default();
        for name in &joint_names {
            check_frame_name(name).map_err(|e| format!("moveit.joint_names: {e}"))?;
        }
        let open_positions = self.open_positions.unwrap_or_default();
        let closed_positions = self.closed_positions.unwrap_or_default();
        for (field, values) in
            [("open_positions", &open_positions), ("closed_positions", &closed_positions)]
        {
            if values.len() != joint_names.len() {
                return Err(format!(
                    "moveit.{field} has {} values for {} joint_names: give one per joint",
                    values.len(),
                    joint_names.len()
                ));
            }
            if let Some(v) = values.iter().find(|v| !v.is_finite()) {
                return Err(format!("moveit.{field} holds {v}: give finite joint positions"));
            }
        }
        let time = |name: &str, value: Option<f64>, default: f64| match value {
            None => Ok(default),
            Some(v) if v.is_finite() && (0.0..=3600.0).contains(&v) => Ok(v),
            Some(v) => Err(format!("moveit.{name} = {v} must be seconds in [0, 3600]")),
        };
        let open_time_s = time("open_time_s", self.open_time_s, d.open_time_s)?;
        let close_time_s = time("close_time_s", self.close_time_s, d.close_time_s)?;
        let max_contact_force_n = match self.max_contact_force_n {
            None => d.max_contact_force_n,
            Some(v) if v.is_finite() && v.abs() <= f64::from(f32::MAX) => v,
            Some(v) => {
                return Err(format!(
                    "moveit.max_contact_force_n = {v} must be finite newtons (0 or less: none)"
                ));
            }
        };
        Ok(MoveitHand {
            parent_link,
            link_from_palm,
            approach_desired_distance_m,
            approach_min_distance_m,
            retreat_desired_distance_m,
            retreat_min_distance_m,
            joint_names,
            open_positions,
            closed_positions,
            open_time_s,
            close_time_s,
            max_contact_force_n,
        })
    }
}
