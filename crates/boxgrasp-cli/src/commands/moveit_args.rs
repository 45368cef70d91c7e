//! The MoveIt options of `plan`: the frame its grasps are stamped with, the hand frame whose
//! pose they give, and the object they may touch.

use boxgrasp::hand::HandModel;
use boxgrasp::output::{MoveitFrames, MoveitOptions};

/// `--frame-id`, `--hand-frame`, `--object-id`.
#[derive(clap::Args, Clone, Debug)]
pub struct MoveitArgs {
    /// The ROS frame the grasps are stamped with (`header.frame_id`): the object's frame in the
    /// robot's tf tree.
    #[arg(long, default_value = "object", value_parser = parse_frame_name)]
    pub frame_id: String,
    /// The hand frame whose pose `grasp_pose` gives: the hand file's parent link (the default;
    /// `soft_hand_palm_link` for the SoftHand presets) or `palm` (the planner's palm frame).
    #[arg(long, value_name = "LINK", value_parser = parse_frame_name)]
    pub hand_frame: Option<String>,
    /// The object's collision-object id in the MoveIt planning scene (`allowed_touch_objects`).
    #[arg(long, default_value = "object", value_parser = parse_frame_name)]
    pub object_id: String,
}

/// A ROS frame or object name: no spaces, not empty.
pub fn parse_frame_name(text: &str) -> Result<String, String> {
    boxgrasp::hand::check_frame_name(text).map(|()| text.to_string())
}

impl MoveitArgs {
    /// The MoveIt frames of `hand`.
    ///
    /// # Errors
    /// A `--hand-frame` the hand does not have (the message lists those it has).
    pub fn frames(&self, hand: &HandModel) -> anyhow::Result<MoveitFrames> {
        let options = MoveitOptions {
            frame_id: self.frame_id.clone(),
            hand_frame: self.hand_frame.clone(),
            allowed_touch_objects: vec![self.object_id.clone()],
        };
        Ok(MoveitFrames::new(hand, &options)?)
    }
}
