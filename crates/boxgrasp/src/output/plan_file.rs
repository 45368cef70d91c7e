//! The JSON files boxgrasp writes and reads back: the boxes of `decompose` and the grasps of
//! `plan` (read again by `simulate` and `render`). Metres, radians, the object's frame.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};

use crate::decomposition::BoxNode;
use crate::input::{Object, Units};
use crate::math::{Real, mat3_rows};
use crate::planning::Grasp;
use crate::simulation::{CriterionResult, Outcome, SuccessCriterion, TrialResult};

/// What identifies the object a file was made from.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ObjectRecord {
    pub source: String,
    /// [`Object::fingerprint`]: files are refused for any other object.
    pub fingerprint: String,
    pub points: usize,
    pub bounds_min: [Real; 3],
    pub bounds_max: [Real; 3],
    pub units_assumed: Units,
    pub up: [Real; 3],
}

impl ObjectRecord {
    pub fn of(object: &Object) -> Self {
        let (lo, hi) = object.bounds();
        Self {
            source: object.source.clone(),
            fingerprint: object.fingerprint(),
            points: object.points.len(),
            bounds_min: lo.to_array(),
            bounds_max: hi.to_array(),
            units_assumed: object.units_assumed,
            up: object.up.to_array(),
        }
    }
}

/// One box, as written by `decompose` and `plan`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BoxRecord {
    /// Position in the chosen order (0 = first to grasp).
    pub id: usize,
    /// Breadth-first index of the node in the decomposition tree, and its parent's.
    pub node_id: usize,
    pub parent: Option<usize>,
    pub depth: u32,
    pub center: [Real; 3],
    /// Rows of the matrix whose columns are the box axes, longest first.
    pub rotation: [[Real; 3]; 3],
    pub half_extents: [Real; 3],
    pub volume: Real,
    pub point_count: usize,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub point_indices: Option<Vec<u32>>,
}

impl BoxRecord {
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
        }
    }
}

/// One grasp, as written by `plan`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspRecord {
    pub id: usize,
    pub box_id: Option<usize>,
    /// Hand frame origin in the object frame, metres.
    pub position: [Real; 3],
    /// Hand orientation in the object frame, (x, y, z, w) as ROS writes it.
    pub quat_xyzw: [Real; 4],
    /// `object_from_hand`, 4x4 row-major.
    pub transform: [[Real; 4]; 4],
    pub x_t_m: Real,
    pub alpha_t_rad: Real,
    /// The same pose as a ROS `moveit_msgs/Grasp` (its field names only).
    pub moveit_grasp: serde_json::Value,
    /// What the physics trial made of this pose (written by `simulate --update-grasps`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trial: Option<GraspTrial>,
}

/// A pose's trial outcomes and the quality measured from them.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GraspTrial {
    /// In [0, 1]: see [`GraspTrial::of`].
    pub quality: Real,
    pub outcomes: Vec<CriterionOutcome>,
}

/// One criterion's outcome of a trial.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct CriterionOutcome {
    pub criterion: SuccessCriterion,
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
    /// `moveit` is the `moveit_msgs/Grasp` object for this grasp (built by the planner).
    pub fn of(grasp: &Grasp, moveit: serde_json::Value) -> Self {
        let pose = &grasp.object_from_hand;
        Self {
            id: grasp.id,
            box_id: grasp.box_id,
            position: pose.translation.to_array(),
            quat_xyzw: pose.quat_xyzw(),
            transform: pose.to_rows4(),
            x_t_m: grasp.x_t_m,
            alpha_t_rad: grasp.alpha_t_rad,
            moveit_grasp: moveit,
            trial: None,
        }
    }
}

/// The hand a plan was made for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct HandRecord {
    pub name: String,
    /// The hand frame convention in words.
    pub frame: String,
}

/// The whole output of `boxgrasp plan` (and the input of `simulate` and `render`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct PlanFile {
    pub boxgrasp_version: String,
    pub object: ObjectRecord,
    pub hand: HandRecord,
    /// `mvbb` or `surface`.
    pub method: String,
    pub seed: u64,
    pub boxes: Vec<BoxRecord>,
    pub grasps: Vec<GraspRecord>,
    /// Rejected poses, counted by reason.
    pub rejections: BTreeMap<String, u64>,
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
