//! Trial outcomes by pose id: the plain input that colours hand poses, with the core's one
//! [`Outcome`] type. The CLI fills it from the simulator's results file.

use std::collections::BTreeMap;

use boxgrasp::output::PlanFile;
pub use boxgrasp::simulation::Outcome;
use boxgrasp::simulation::{SuccessCriterion, TrialResult};

/// Outcomes keyed by grasp (pose) id, as in the grasps file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct PoseOutcomes {
    /// Each pose's outcome, by its grasp id; a pose absent has no result.
    pub by_pose_id: BTreeMap<usize, Outcome>,
}

impl PoseOutcomes {
    /// No outcomes: every pose drawn without a result.
    pub fn new() -> Self {
        Self::default()
    }

    /// Record the outcome of pose `pose_id`; returns the previous one if the id was repeated.
    pub fn insert(&mut self, pose_id: usize, outcome: Outcome) -> Option<Outcome> {
        self.by_pose_id.insert(pose_id, outcome)
    }

    /// The outcome of pose `pose_id`, `None` when it has none.
    pub fn get(&self, pose_id: usize) -> Option<Outcome> {
        self.by_pose_id.get(&pose_id).copied()
    }

    /// How many poses have an outcome.
    pub fn len(&self) -> usize {
        self.by_pose_id.len()
    }

    /// Whether no pose has an outcome.
    pub fn is_empty(&self) -> bool {
        self.by_pose_id.is_empty()
    }
}

impl PoseOutcomes {
    /// The outcomes of `criterion` of trials run on `plan.grasps` (in that order, as
    /// `boxgrasp simulate` runs them); trials without that criterion are left out.
    pub fn of_trials(
        plan: &PlanFile,
        results: &[TrialResult],
        criterion: SuccessCriterion,
    ) -> Self {
        let by_pose_id = plan
            .grasps
            .iter()
            .zip(results)
            .filter_map(|(grasp, result)| Some((grasp.id, result.get(criterion)?.outcome)))
            .collect();
        Self { by_pose_id }
    }
}

impl FromIterator<(usize, bool)> for PoseOutcomes {
    /// From `(pose id, success)` pairs.
    fn from_iter<I: IntoIterator<Item = (usize, bool)>>(pairs: I) -> Self {
        let by_pose_id = pairs
            .into_iter()
            .map(|(id, success)| (id, if success { Outcome::Success } else { Outcome::Failure }))
            .collect();
        Self { by_pose_id }
    }
}
