//! Reading trial results into the plain pose-id -> outcome map the figures colour poses with.
//!
//! Two forms are read: the results file of `boxgrasp simulate` (`trials`, each with its
//! `grasp_id` and one `outcome` per success criterion in `criteria`), and a plain list of
//! `{"grasp_id": N, "success": true|false}` for results from another simulator or a real robot.
//! When the file names its object (`object.fingerprint`), it must be the object drawn.

use std::path::Path;

use anyhow::{Context, bail};
use boxgrasp::input::Object;
use boxgrasp_render::{Outcome, PoseOutcomes};
use serde_json::Value;

/// Read `path`, taking the outcome of `criterion` (default: the first one each trial lists),
/// and check it belongs to `object`.
pub fn read_pose_outcomes(
    path: &Path,
    object: &Object,
    criterion: Option<&str>,
) -> anyhow::Result<PoseOutcomes> {
    let shown = path.display();
    let bytes = boxgrasp::input::read_file(path)?;
    let text = String::from_utf8(bytes)
        .with_context(|| format!("{shown}: cannot read the results file"))?;
    let json: Value = serde_json::from_str(&text)
        .map_err(super::super::trials::clipped)
        .with_context(|| format!("{shown}: not JSON"))?;
    if let Some(fingerprint) = json.pointer("/object/fingerprint").and_then(Value::as_str)
        && fingerprint != object.fingerprint()
    {
        bail!(
            "{shown}: these results were simulated on another object (fingerprint {fingerprint}, \
             not {}): give the object and grasps file they were made from",
            object.fingerprint()
        );
    }
    let entries = match &json {
        Value::Array(entries) => entries,
        Value::Object(fields) => {
            fields.get("trials").and_then(Value::as_array).with_context(|| {
                format!("{shown}: no `trials` list: not a results file of `boxgrasp simulate`")
            })?
        }
        _ => bail!("{shown}: not a results file of `boxgrasp simulate`"),
    };
    let mut outcomes = PoseOutcomes::new();
    for (i, entry) in entries.iter().enumerate() {
        let id = entry
            .get("grasp_id")
            .and_then(Value::as_u64)
            .with_context(|| format!("{shown}: trial {i} has no `grasp_id`"))?;
        let outcome = outcome_of(entry, criterion)
            .map_err(|e| anyhow::anyhow!("{shown}: trial {i} (pose {id}): {e}"))?;
        if outcomes.insert(id as usize, outcome).is_some() {
            bail!("{shown}: pose {id} has two results; give one result per pose");
        }
    }
    Ok(outcomes)
}

fn outcome_of(entry: &Value, criterion: Option<&str>) -> Result<Outcome, String> {
    if let Some(criteria) = entry.get("criteria").and_then(Value::as_array) {
        // `paper` is the old name of `release`: either name finds either.
        let same =
            |a: &str, b: &str| a == b || [a, b].iter().all(|n| matches!(*n, "paper" | "release"));
        let chosen = match criterion {
            Some(name) => criteria
                .iter()
                .find(|c| c.get("criterion").and_then(Value::as_str).is_some_and(|c| same(c, name)))
                .ok_or_else(|| {
                    format!("no `{name}` criterion (simulate with `--criterion {name}` or `all`)")
                })?,
            None => criteria.first().ok_or("no criterion results")?,
        };
        return match chosen.get("outcome").and_then(Value::as_str) {
            Some("success") => Ok(Outcome::Success),
            Some("failure") => Ok(Outcome::Failure),
            Some("invalid") => Ok(Outcome::Invalid),
            _ => Err("an outcome that is not success, failure or invalid".into()),
        };
    }
    match entry.get("success").and_then(Value::as_bool) {
        Some(true) => Ok(Outcome::Success),
        Some(false) => Ok(Outcome::Failure),
        None => Err("neither `criteria` outcomes nor a `success` flag".into()),
    }
}
