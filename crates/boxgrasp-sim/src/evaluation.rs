//! Table I on the rapier trial: plan an object with one method, simulate every pose, and tally
//! one row per success criterion ([`boxgrasp::evaluation`] averages and prints them).

use boxgrasp::error::Result;
use boxgrasp::evaluation::{Row, rows_of};
use boxgrasp::hand::HandModel;
use boxgrasp::input::Object;
use boxgrasp::math::Pose;
use boxgrasp::planning::{PlanParams, plan};
use boxgrasp::simulation::{PhysicsEngine, SuccessCriterion, TrialResult, TrialSettings};

use crate::trials::{TrialBatch, run_trials};
use crate::{RapierEngine, Scene};

/// A prepared scene and the trials run on it.
pub struct Simulation {
    pub scene: Scene,
    /// What the user should know about how the scene was built (see
    /// [`boxgrasp::simulation::Prepared`]).
    pub warnings: Vec<String>,
    /// One result per pose, in pose order.
    pub results: Vec<TrialResult>,
}

/// Prepare the rapier scene of `object` held by `hand` and run one trial per pose
/// (`object_from_hand`).
///
/// # Errors
/// As [`PhysicsEngine::prepare`] and [`run_trials`].
pub fn simulate(
    object: &Object,
    hand: &HandModel,
    poses: &[Pose],
    settings: &TrialSettings,
    batch: &TrialBatch<'_>,
) -> Result<Simulation> {
    let prepared = RapierEngine.prepare(object, hand, settings)?;
    let results = run_trials(&RapierEngine, &prepared.scene, poses, batch)?;
    Ok(Simulation { scene: prepared.scene, warnings: prepared.warnings, results })
}

/// Table I's rows of one object (`name` names the row, `source` says where it was read from)
/// and one method: plan with `params`, run the trials on the prepared `scene`, one row per
/// criterion.
///
/// # Errors
/// As [`plan`] and [`run_trials`].
pub fn evaluate_method(
    (name, source): (&str, &str),
    object: &Object,
    scene: &Scene,
    hand: &HandModel,
    params: &PlanParams,
    criteria: &[SuccessCriterion],
    batch: &TrialBatch<'_>,
) -> Result<Vec<Row>> {
    let plan = plan(object, hand, params)?;
    let poses: Vec<Pose> = plan.grasps.iter().map(|g| g.object_from_hand).collect();
    let results = run_trials(&RapierEngine, scene, &poses, batch)?;
    let body = (scene.object.kind, scene.object.mass_kg);
    let mut rows = rows_of(name, source, body, params.method, &results, criteria);
    for row in &mut rows {
        row.wrist = scene.config.wrist.mode;
    }
    Ok(rows)
}
