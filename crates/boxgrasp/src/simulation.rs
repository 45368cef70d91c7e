//! The physics-trial interface: a pose and an object in, a trial result out. `boxgrasp-sim`
//! implements it on rapier3d; another engine can implement it too.
//!
//! A trial follows method.md section 8: the hand opens at the candidate pose, a pose that touches
//! the object within the first 10 ms fails, the hand closes for 3 s with the object on its
//! support, then the support is removed and each requested criterion runs on for 2 s:
//! [`Criterion::Paper`] (no gravity, the object must come to rest) and [`Criterion::Lift`]
//! (gravity along `-up`, the object must stay in place in the palm frame).

use serde::{Deserialize, Serialize};

use crate::error::Result;
use crate::hand::HandModel;
use crate::input::Object;
use crate::math::Pose;

/// A success criterion of the physics trial.
#[derive(
    Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize, Default,
)]
#[serde(rename_all = "lowercase")]
pub enum Criterion {
    /// The authors' ADAMS protocol: no gravity, object speed below a threshold 2 s after the
    /// support is removed (and, so that a pose that never touched does not count, at least one
    /// hand link touching the object).
    #[default]
    Paper,
    /// Gravity on for 2 s: the object stays within 2 cm and 15 degrees of its place in the palm
    /// frame, touched by at least two hand links.
    Lift,
}

impl Criterion {
    pub const ALL: [Criterion; 2] = [Criterion::Paper, Criterion::Lift];

    pub fn name(self) -> &'static str {
        match self {
            Criterion::Paper => "paper",
            Criterion::Lift => "lift",
        }
    }
}

impl std::fmt::Display for Criterion {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// What a trial is asked to do, beyond the engine's own model settings.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialSettings {
    /// Criteria to run after closing (each costs its own 2 s of simulated time).
    pub criteria: Vec<Criterion>,
    /// The object's mass, kg; `None`: from its closed volume and the engine's density.
    pub object_mass_kg: Option<f64>,
}

impl Default for TrialSettings {
    fn default() -> Self {
        Self { criteria: Criterion::ALL.to_vec(), object_mass_kg: None }
    }
}

/// How one criterion ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Outcome {
    Success,
    Failure,
    /// The simulation itself went wrong (NaN, a body too fast, deep penetration): neither a
    /// success nor a failure, and counted apart.
    Invalid,
}

/// The result of one criterion of one trial.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CriterionResult {
    pub criterion: Criterion,
    pub outcome: Outcome,
    /// Object displacement in the palm frame from the end of closing to the end, metres.
    pub displacement_m: f64,
    /// Object rotation in the palm frame over the same interval, radians.
    pub rotation_rad: f64,
    /// Object speed at the end, m/s.
    pub speed_m_s: f64,
    /// Hand links touching the object at the end.
    pub links_in_contact: usize,
    /// Why the outcome is a failure or invalid (`None` for a success).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

impl CriterionResult {
    pub fn success(&self) -> bool {
        self.outcome == Outcome::Success
    }
}

/// The result of one trial: one entry per requested criterion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TrialResult {
    /// The hand touched the object within the first 10 ms (the trial fails).
    pub early_contact: bool,
    /// Hand links touching the object at the end of closing.
    pub links_in_contact_after_closing: usize,
    /// Set when the closing phase itself was invalid (every criterion is then invalid).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub invalid_reason: Option<String>,
    pub criteria: Vec<CriterionResult>,
    /// Simulated time, s (all phases and criteria).
    pub simulated_s: f64,
    /// The time step of the run reported, s (an engine may rerun an invalid trial finer).
    pub time_step_s: f64,
}

impl TrialResult {
    /// The result for `criterion`, when it was run.
    pub fn get(&self, criterion: Criterion) -> Option<&CriterionResult> {
        self.criteria.iter().find(|c| c.criterion == criterion)
    }
}

/// A physics engine that can run the grasp trial.
///
/// Preparing (convex decomposition of the object, hand model from the hand file) is done once per
/// object and hand; trials then run on the prepared scene, in parallel if the caller wishes.
/// Trials must be deterministic: the same scene and pose give the same result on any thread.
pub trait PhysicsEngine: Send + Sync {
    /// Everything a trial needs that does not depend on the pose.
    type Scene: Send + Sync;

    /// Build the scene for `object` held by `hand`.
    ///
    /// # Errors
    /// An object without a mesh, a hand without a simulation model, invalid settings.
    fn prepare(
        &self,
        object: &Object,
        hand: &HandModel,
        settings: &TrialSettings,
    ) -> Result<Prepared<Self::Scene>>;

    /// Run one trial with the hand at `object_from_hand`.
    fn run(&self, scene: &Self::Scene, object_from_hand: &Pose) -> TrialResult;
}

/// A prepared scene and what the user should know about how it was built.
pub struct Prepared<S> {
    pub scene: S,
    /// For example: the mesh is not closed and the mass comes from its convex hull.
    pub warnings: Vec<String>,
}

/// Counts of one criterion over many trials.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Tally {
    pub poses: usize,
    pub successes: usize,
    pub invalid: usize,
}

impl Tally {
    /// Count `criterion` over `results` (trials without that criterion are skipped).
    pub fn of<'a>(
        results: impl IntoIterator<Item = &'a TrialResult>,
        criterion: Criterion,
    ) -> Self {
        let mut tally = Tally::default();
        for result in results {
            if let Some(c) = result.get(criterion) {
                tally.poses += 1;
                match c.outcome {
                    Outcome::Success => tally.successes += 1,
                    Outcome::Invalid => tally.invalid += 1,
                    Outcome::Failure => {}
                }
            }
        }
        tally
    }

    /// Successes over all poses (invalid trials included in the denominator, so that they are
    /// never hidden), 0 when there are no poses.
    pub fn success_rate(&self) -> f64 {
        if self.poses == 0 { 0.0 } else { self.successes as f64 / self.poses as f64 }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn trial(outcome: Outcome) -> TrialResult {
        TrialResult {
            early_contact: false,
            links_in_contact_after_closing: 0,
            time_step_s: 0.005,
            invalid_reason: None,
            criteria: vec![CriterionResult {
                criterion: Criterion::Lift,
                outcome,
                displacement_m: 0.0,
                rotation_rad: 0.0,
                speed_m_s: 0.0,
                links_in_contact: 0,
                reason: None,
            }],
            simulated_s: 5.0,
        }
    }

    #[test]
    fn tally_counts_each_outcome() {
        let results = [
            trial(Outcome::Success),
            trial(Outcome::Failure),
            trial(Outcome::Invalid),
            trial(Outcome::Success),
        ];
        let t = Tally::of(&results, Criterion::Lift);
        assert_eq!(t, Tally { poses: 4, successes: 2, invalid: 1 });
        assert!((t.success_rate() - 0.5).abs() < 1e-12);
        assert_eq!(Tally::of(&results, Criterion::Paper).poses, 0);
        assert_eq!(Tally::default().success_rate(), 0.0);
    }

    #[test]
    fn result_json_names_the_criterion() {
        let json = serde_json::to_string(&trial(Outcome::Invalid)).unwrap();
        assert!(json.contains("\"criterion\":\"lift\""), "{json}");
        assert!(json.contains("\"outcome\":\"invalid\""), "{json}");
    }
}
