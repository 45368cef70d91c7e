//! Grasp candidates: hand alignment to boxes, pose variations, collision filtering, and the
//! surface-normal baseline the paper compares with (method.md sections 4-7 and 9).

mod alignment;
mod collision;
mod planner;
mod proposal;
mod rejection;
mod surface;
mod variations;

#[cfg(test)]
mod tests;

/// The query of [`SeenSpace::contains_box`], from the geometry where it lives.
pub use crate::geometry::BoxQuery;
pub use alignment::{Alignment, align_hand, align_over_edges, varied_pose};
pub use collision::{CollisionChecker, SeenSpace, brute_force_check};
pub use planner::{
    BoxReport, Grasp, MAX_BOXES, MAX_OBJECT_SIZE_M, MAX_PER_BOX, Method, Plan, PlanParams, plan,
    plan_in_seen_space, plan_on_decomposition,
};
pub use proposal::{BoxHistory, BoxTrial, Proposal, UNIFORM_SHARE};
pub use rejection::Rejection;
pub use surface::{mesh_vertex_normals, surface_poses};
pub use variations::{BoxDraws, SWEEP_STEP_M, XRange, collision_free_x_range, draw_poses};
