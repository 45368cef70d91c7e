//! `plan --refine`: draw a round's poses around the successes of earlier rounds (issue 17), from
//! grasps files that `simulate --update-grasps` gave their outcomes.

use std::path::{Path, PathBuf};
use std::sync::Arc;

use anyhow::{Context, bail};
use boxgrasp::input::Object;
use boxgrasp::output::{self, PlanFile};
use boxgrasp::planning::{BoxTrial, Proposal};
use boxgrasp::simulation::{Outcome, SuccessCriterion};

/// The refinement options of `boxgrasp plan`.
#[derive(clap::Args)]
pub struct RefineArgs {
    /// Draw the poses around the successes of earlier rounds: each GRASPS is one round, a grasps
    /// file of this object that `simulate --update-grasps` gave its outcomes, oldest first
    /// (repeat the flag). Boxes get poses by their chance of being the best, then are drawn near
    /// their successes (see README, "Sampling that learns").
    #[arg(long, value_name = "GRASPS")]
    pub refine: Vec<PathBuf>,
    /// The success `--refine` learns from (default: the first criterion of each file's trials).
    #[arg(long = "success-criterion", value_name = "CRITERION", requires = "refine")]
    pub success_criterion: Option<String>,
}

/// A refine round read back: the proposal's input, and the boxes it names.
pub struct Round {
    path: PathBuf,
    file: PlanFile,
}

impl RefineArgs {
    /// Every round's grasps file, read and checked against `object`, in the order given.
    pub fn read(&self, object: &Object) -> anyhow::Result<Vec<Round>> {
        self.refine
            .iter()
            .map(|path| {
                let file: PlanFile = output::read_output_file(path)?;
                file.object.check_same_object(object, "the --refine grasps file")?;
                Ok(Round { path: path.clone(), file })
            })
            .collect()
    }

    /// The proposal fitted to `rounds` (`None` without `--refine`).
    pub fn proposal(&self, rounds: &[Round]) -> anyhow::Result<Option<Arc<Proposal>>> {
        if rounds.is_empty() {
            return Ok(None);
        }
        let wanted = match &self.success_criterion {
            Some(name) => {
                let criteria = super::trials::parse_criteria(
                    "--success-criterion",
                    std::slice::from_ref(name),
                )?;
                if criteria.len() != 1 {
                    bail!("--success-criterion: give one criterion for --refine, not `{name}`");
                }
                Some(criteria[0])
            }
            None => None,
        };
        let mut proposal = Proposal::default();
        for round in rounds {
            proposal.add_trials(trials_of(&round.path, &round.file, wanted)?);
        }
        Ok(Some(Arc::new(proposal)))
    }
}

/// The trials of one grasps file, judged by `wanted` (or each trial's first criterion).
fn trials_of(
    path: &Path,
    file: &PlanFile,
    wanted: Option<SuccessCriterion>,
) -> anyhow::Result<Vec<BoxTrial>> {
    let mut trials = Vec::new();
    for grasp in &file.grasps {
        let (Some(box_id), Some(trial)) = (grasp.box_id, &grasp.trial) else { continue };
        let node_id = file.boxes.get(box_id).map(|b| b.node_id).with_context(|| {
            format!(
                "{}: grasp {} names box {box_id}, which the file does not have",
                path.display(),
                grasp.id
            )
        })?;
        let outcome = match wanted {
            Some(c) => trial.outcomes.iter().find(|o| o.criterion == c),
            None => trial.outcomes.first(),
        };
        let Some(outcome) = outcome else {
            bail!(
                "{}: grasp {} was not simulated under `{}`: give a --success-criterion its trials ran, or simulate it again",
                path.display(),
                grasp.id,
                wanted.map_or("any criterion", |c| c.name())
            );
        };
        let held = outcome.outcome == Outcome::Success;
        trials.push(BoxTrial { node_id, x_t_m: grasp.x_t_m, alpha_t_rad: grasp.alpha_t_rad, held });
    }
    if trials.is_empty() {
        bail!(
            "{}: no pose of this grasps file has a trial outcome: run `boxgrasp simulate OBJECT --grasps {} --update-grasps` first",
            path.display(),
            path.display()
        );
    }
    Ok(trials)
}

/// Refuses a refined plan whose boxes are not the boxes the rounds were planned on (other
/// decomposition or order flags): the proposal is keyed by box node, which would then mean
/// another part of the object.
pub fn check_same_boxes(rounds: &[Round], planned: &PlanFile) -> anyhow::Result<()> {
    for round in rounds {
        for old in &round.file.boxes {
            let Some(new) = planned.boxes.iter().find(|b| b.node_id == old.node_id) else {
                continue;
            };
            let moved = (0..3).any(|k| (old.center[k] - new.center[k]).abs() > 1e-9)
                || (0..3).any(|k| (old.half_extents[k] - new.half_extents[k]).abs() > 1e-9);
            if moved {
                bail!(
                    "{}: box node {} is not the box this plan has (other decomposition flags?): \
                     plan with the flags the --refine files were planned with",
                    round.path.display(),
                    old.node_id
                );
            }
        }
    }
    Ok(())
}
