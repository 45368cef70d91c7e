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

use std::collections::BTreeMap;

use crate::decomposition::{BoxOrder, DecomposeParams, Decomposition};
use crate::hand::HandModel;
use crate::input::Object;

/// How poses are proposed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Method {
    /// Hand aligned to the decomposition's boxes, collision filtered (the paper's method).
    #[default]
    Mvbb,
    /// The paper's baseline: palm along the normal at random surface points, unfiltered.
    Surface,
}

/// Parameters of [`plan`].
#[derive(Clone, Debug, PartialEq)]
pub struct PlanParams {
    pub method: Method,
    pub decompose: DecomposeParams,
    pub order: BoxOrder,
    /// How many boxes (in order) get poses.
    pub boxes: usize,
    /// Poses wanted per box.
    pub per_box: usize,
    /// Overrides the hand's standoff, metres.
    pub standoff_m: Option<f64>,
    pub seed: u64,
}

impl Default for PlanParams {
    fn default() -> Self {
        Self {
            method: Method::Mvbb,
            decompose: DecomposeParams::default(),
            order: BoxOrder::Outermost,
            boxes: 5,
            per_box: 40,
            standoff_m: None,
            seed: 0,
        }
    }
}

/// The result of planning: the boxes (in order), the kept poses and why others were rejected.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    pub decomposition: Decomposition,
    pub grasps: Vec<Grasp>,
    /// Rejected poses counted by reason (`object_contact`, `support_plane`,
    /// `no_collision_free_range`, `tries_exhausted`).
    pub rejections: BTreeMap<String, u64>,
}

/// Plan grasps of `object` with `hand`.
///
/// PLACEHOLDER (issue 4 replaces the body).
///
/// # Errors
/// Invalid parameters, or an object the hand cannot grasp (with the reason).
pub fn plan(_object: &Object, _hand: &HandModel, _params: &PlanParams) -> crate::Result<Plan> {
    Err(crate::Error::Planning { message: "planning is not built yet".into() })
}
