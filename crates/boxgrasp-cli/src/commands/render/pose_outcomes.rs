//! Reading trial results into the plain pose-id -> outcome map the figures colour poses with,
//! and the hand each trial left closed.
//!
//! Two forms are read: the results file of `boxgrasp simulate` ([`ResultsFile`], checked to
//! belong to the object drawn), and a plain list of `{"grasp_id": N, "success": true|false}` for
//! results from another simulator or a real robot (no closed hands).

use std::collections::HashMap;

use std::path::Path;

use anyhow::{Context, bail};
use boxgrasp::input::Object;
use boxgrasp::output::{ResultsFile, parse_output_file};
use boxgrasp::simulation::{ClosedHand, Outcome, SuccessCriterion};
use boxgrasp_render::PoseOutcomes;

/// One result of another simulator or a robot.
#[derive(serde::Deserialize)]
#[serde(deny_unknown_fields)]
struct PlainResult {
    grasp_id: usize,
    success: bool,
}

/// What a results file says of each pose.
pub struct PoseResults {
    pub outcomes: PoseOutcomes,
    /// The hand at the end of closing, by grasp id, for the trials that record it, and whether
    /// it touched the object then.
    pub closed_hands: HashMap<usize, (ClosedHand, bool)>,
    /// The hand the trials were run with (`None` for a plain list).
    pub hand: Option<String>,
}

/// Read `path`, taking the outcome of `criterion` (default: the first one the file lists),
/// and check it belongs to `object`.
pub fn read_pose_outcomes(
    path: &Path,
    object: &Object,
    criterion: Option<&str>,
) -> anyhow::Result<PoseResults> {
    let shown = path.display();
    let bytes = boxgrasp::input::read_file(path)?;
    let text = String::from_utf8(bytes)
        .with_context(|| format!("{shown}: cannot read the results file: not UTF-8 text"))?;
    let mut closed_hands = HashMap::new();
    let mut hand = None;
    let pairs: Vec<(usize, Outcome)> = if text.trim_start().starts_with('[') {
        let plain: Vec<PlainResult> = serde_json::from_str(&text).map_err(|e| {
            anyhow::anyhow!(
                "{shown}: not a list of {{\"grasp_id\": N, \"success\": true|false}}: {}",
                boxgrasp::input::clip_message(&e.to_string())
            )
        })?;
        plain
            .iter()
            .map(|r| (r.grasp_id, if r.success { Outcome::Success } else { Outcome::Failure }))
            .collect()
    } else {
        let file: ResultsFile = parse_output_file(&text, &shown.to_string())?;
        file.object.check_same_object(object, "the results file").with_context(|| {
            format!("{shown}: give the object and grasps file they were simulated from")
        })?;
        let criterion = match criterion {
            Some(name) => Some(SuccessCriterion::parse(name)?.0),
            None => None,
        };
        let pairs = file.outcomes(criterion).with_context(|| shown.to_string())?;
        hand = Some(file.hand);
        for trial in file.trials {
            let touching =
                trial.result.after_closing.as_ref().is_some_and(|c| !c.links_touching.is_empty());
            if let Some(closed) = trial.result.closed_hand {
                closed_hands.insert(trial.grasp_id, (closed, touching));
            }
        }
        pairs
    };
    let mut outcomes = PoseOutcomes::new();
    for (id, outcome) in pairs {
        if outcomes.insert(id, outcome).is_some() {
            bail!("{shown}: pose {id} has two results; give one result per pose");
        }
    }
    Ok(PoseResults { outcomes, closed_hands, hand })
}
