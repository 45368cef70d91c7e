//! Grasp candidates: hand alignment to boxes, pose variations, collision filtering, and the
//! surface-normal baseline the paper compares with.

use crate::math::Pose;

/// One hand pose proposed for an object.
#[derive(Clone, Debug, PartialEq)]
pub struct Grasp {
    /// Index in the plan's list of grasps.
    pub id: usize,
    /// Index into the plan's list of boxes (`None` for the surface baseline).
    pub box_id: Option<usize>,
    /// The hand pose: `p_in_object = object_from_hand * p_in_hand`.
    pub object_from_hand: Pose,
    /// Translation along the hand's x from the aligned pose, metres.
    pub x_t_m: f64,
    /// Rotation about the hand's x from the aligned pose, radians.
    pub alpha_t_rad: f64,
}
