//! Table I on the rapier trial: plan an object with one method, simulate every pose, and tally
//! one row per success criterion ([`boxgrasp::evaluation`] averages and prints them).

use std::collections::HashMap;
use std::sync::Arc;

use boxgrasp::error::{Error, Result};
use boxgrasp::evaluation::{Row, rows_of};
use boxgrasp::hand::HandModel;
use boxgrasp::input::Object;
use boxgrasp::math::Pose;
use boxgrasp::planning::{Plan, PlanParams, Proposal, plan};
use boxgrasp::simulation::{PhysicsEngine, SuccessCriterion, TrialResult, TrialSettings};

use crate::trials::{TrialBatch, run_trials};
use crate::{RapierEngine, Scene};

/// A prepared scene and the trials run on it.
pub struct Simulation {
    /// The rapier scene the trials ran on (reusable for more poses).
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

/// Rounds of refined sampling on one object, and one uniform round of the same trial budget.
pub struct Refinement {
    /// Each round's plan and trials: the first drawn uniformly, each later one around the
    /// successes of all the rounds before it.
    pub rounds: Vec<(Plan, Vec<TrialResult>)>,
    /// One uniform round with `rounds x per_box` poses per box.
    pub one_round: (Plan, Vec<TrialResult>),
}

/// Plan and simulate `rounds` rounds of `params.per_box` poses per box (mvbb), fitting each
/// round's proposal to the successes under `fit_to` of the rounds before it, then one uniform
/// round of `rounds x per_box` poses per box on the same seed. Its poses that round one also drew
/// (the same random stream) reuse round one's trials: the physics is deterministic.
///
/// # Errors
/// `rounds` of 0, and as [`plan`] and [`run_trials`].
pub fn refine_method(
    object: &Object,
    scene: &Scene,
    hand: &HandModel,
    params: &PlanParams,
    (fit_to, rounds): (SuccessCriterion, usize),
    batch: &TrialBatch<'_>,
) -> Result<Refinement> {
    if rounds == 0 {
        return Err(Error::Parameter { name: "rounds", message: "give at least 1 round".into() });
    }
    let held = |results: &[TrialResult]| -> Vec<bool> {
        results.iter().map(|r| r.get(fit_to).is_some_and(|c| c.success())).collect()
    };
    let mut proposal = Proposal::default();
    let mut done = Vec::new();
    for round in 0..rounds {
        let params = PlanParams {
            proposal: (round > 0).then(|| Arc::new(proposal.clone())),
            ..params.clone()
        };
        let plan = plan(object, hand, &params)?;
        let results = run_trials(&RapierEngine, scene, &poses_of(&plan), batch)?;
        proposal.add_round(&plan, &held(&results));
        done.push((plan, results));
    }
    let one_round = PlanParams {
        per_box: params.per_box.saturating_mul(rounds),
        proposal: None,
        ..params.clone()
    };
    let one_round = plan(object, hand, &one_round)?;
    // Round one's trials by pose, to skip simulating them again.
    let key = |p: &Pose| {
        let (q, t) = (p.rotation.to_array(), p.translation.to_array());
        [q[0], q[1], q[2], q[3], t[0], t[1], t[2]].map(f64::to_bits)
    };
    let known: HashMap<[u64; 7], &TrialResult> = done[0]
        .0
        .grasps
        .iter()
        .zip(&done[0].1)
        .map(|(g, r)| (key(&g.object_from_hand), r))
        .collect();
    let new: Vec<Pose> =
        poses_of(&one_round).into_iter().filter(|p| !known.contains_key(&key(p))).collect();
    let mut simulated = run_trials(&RapierEngine, scene, &new, batch)?.into_iter();
    let results = one_round
        .grasps
        .iter()
        .map(|g| match known.get(&key(&g.object_from_hand)) {
            Some(r) => (*r).clone(),
            None => simulated.next().expect("one trial per new pose"),
        })
        .collect();
    Ok(Refinement { rounds: done, one_round: (one_round, results) })
}

fn poses_of(plan: &Plan) -> Vec<Pose> {
    plan.grasps.iter().map(|g| g.object_from_hand).collect()
}
