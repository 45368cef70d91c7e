//! The results file of `boxgrasp simulate --out`: one trial per pose of a grasps file, and the
//! success share of each criterion.

use serde::{Deserialize, Serialize};

use super::{ObjectRecord, OutputFile, PlanFile};
use crate::input::Object;
use crate::simulation::{BodyKind, ClosingSetup, Outcome, SuccessCriterion, Tally, TrialResult};

/// One trial beside its pose.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct TrialRecord {
    /// The grasp's `id` in the grasps file.
    pub grasp_id: usize,
    /// Its box.
    pub box_id: Option<usize>,
    /// Its position, object frame, metres.
    pub position: [f64; 3],
    /// Its orientation, (x, y, z, w).
    pub quat_xyzw: [f64; 4],
    /// What the trial measured.
    #[serde(flatten)]
    pub result: TrialResult,
}

/// The success share of one criterion.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Summary {
    /// The criterion.
    pub criterion: SuccessCriterion,
    /// Its counts.
    #[serde(flatten)]
    pub tally: Tally,
    /// [`Tally::success_rate`].
    pub success_rate: f64,
}

impl Summary {
    /// One summary per criterion of `results`, in the order of `criteria`.
    pub fn of(results: &[TrialResult], criteria: &[SuccessCriterion]) -> Vec<Summary> {
        criteria
            .iter()
            .map(|&criterion| {
                let tally = Tally::of(results, criterion);
                Summary { criterion, tally, success_rate: tally.success_rate() }
            })
            .collect()
    }
}

/// The whole output of `boxgrasp simulate --out` (and an input of `render --results`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ResultsFile {
    /// The layout's version, [`ResultsFile::SCHEMA_VERSION`].
    #[cfg_attr(feature = "schema", schemars(extend("const" = 1)))]
    pub schema_version: u32,
    /// The boxgrasp that wrote it.
    pub boxgrasp_version: String,
    /// The object simulated.
    pub object: ObjectRecord,
    /// The hand simulated.
    pub hand: String,
    /// The planner of the grasps file: `mvbb` or `surface`.
    pub method: String,
    /// What the object's rigid body was made of.
    pub body: BodyKind,
    /// The object's mass, kg.
    pub object_mass_kg: f64,
    /// The criteria run, in order.
    pub criteria: Vec<SuccessCriterion>,
    /// How the palm was held and the object weighed while the hand closed (absent: the ADAMS
    /// model's fixed palm and weightless object).
    #[serde(default)]
    pub closing: ClosingSetup,
    /// One per criterion.
    pub summary: Vec<Summary>,
    /// One per pose of the grasps file, in its order.
    pub trials: Vec<TrialRecord>,
}

impl OutputFile for ResultsFile {
    const KIND: &'static str = "results file";
    const WRITTEN_BY: &'static str = "boxgrasp simulate --out";
    const SCHEMA_VERSION: u32 = 1;
    const SCHEMA_NAME: &'static str = "results";
    fn schema_version(&self) -> u32 {
        self.schema_version
    }
}

/// How the trials of a [`ResultsFile`] were run.
#[derive(Clone, Debug, PartialEq)]
pub struct TrialSetup<'a> {
    /// The hand's name.
    pub hand: &'a str,
    /// The object's body.
    pub body: BodyKind,
    /// The object's mass, kg.
    pub object_mass_kg: f64,
    /// The criteria run.
    pub criteria: &'a [SuccessCriterion],
    /// How the palm was held and the object weighed while the hand closed.
    pub closing: ClosingSetup,
}

impl ResultsFile {
    /// The file of `results`, the trials of `plan`'s grasps (in order) on `object`.
    pub fn of(
        object: &Object,
        plan: &PlanFile,
        setup: &TrialSetup<'_>,
        results: &[TrialResult],
    ) -> Self {
        Self {
            schema_version: Self::SCHEMA_VERSION,
            boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
            object: ObjectRecord::of(object),
            hand: setup.hand.to_string(),
            method: plan.method.clone(),
            body: setup.body,
            object_mass_kg: setup.object_mass_kg,
            criteria: setup.criteria.to_vec(),
            closing: setup.closing,
            summary: Summary::of(results, setup.criteria),
            trials: plan
                .grasps
                .iter()
                .zip(results)
                .map(|(g, result)| TrialRecord {
                    grasp_id: g.id,
                    box_id: g.box_id,
                    position: g.position,
                    quat_xyzw: g.quat_xyzw,
                    result: result.clone(),
                })
                .collect(),
        }
    }

    /// The outcome of `criterion` (`None`: the first criterion run) of every trial, by grasp id.
    ///
    /// # Errors
    /// The criterion was not run (the message says how to run it).
    pub fn outcomes(
        &self,
        criterion: Option<SuccessCriterion>,
    ) -> crate::Result<Vec<(usize, Outcome)>> {
        let Some(criterion) = criterion.or_else(|| self.criteria.first().copied()) else {
            return Ok(Vec::new());
        };
        self.trials
            .iter()
            .map(|t| match t.result.get(criterion) {
                Some(c) => Ok((t.grasp_id, c.outcome)),
                None => Err(crate::Error::File {
                    message: format!(
                        "pose {} has no `{}` criterion: simulate with `--success-criterion {}` or `all`",
                        t.grasp_id,
                        criterion.name(),
                        criterion.name()
                    ),
                }),
            })
            .collect()
    }
}
