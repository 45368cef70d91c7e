//! Reading a results file of `boxgrasp simulate` into the plain pose-id -> outcome map the
//! figures colour poses with.
//!
//! The reader takes the simulator's list of per-pose results: the list itself or an object
//! holding it (under `results`, `trials` or `poses`); each entry names its pose by `grasp_id`,
//! `pose_id` or `id` and its outcome by a `success` flag or an `outcome` string (`success`,
//! `failure`, `invalid`). A top-level `object.fingerprint` is checked against the object.

use std::path::Path;

use anyhow::{Context, bail};
use boxgrasp::input::Object;
use boxgrasp_render::{Outcome, PoseOutcomes};
use serde_json::Value;

/// Read `path` and check it belongs to `object`.
pub fn read_pose_outcomes(path: &Path, object: &Object) -> anyhow::Result<PoseOutcomes> {
    let shown = path.display();
    let text = std::fs::read_to_string(path)
        .with_context(|| format!("{shown}: cannot read the results file"))?;
    let json: Value = serde_json::from_str(&text).with_context(|| format!("{shown}: not JSON"))?;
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
        Value::Object(fields) => ["results", "trials", "poses"]
            .iter()
            .find_map(|key| fields.get(*key).and_then(Value::as_array))
            .with_context(|| format!("{shown}: no list of per-pose results (`results`) found"))?,
        _ => bail!("{shown}: not a results file of `boxgrasp simulate`"),
    };
    let mut outcomes = PoseOutcomes::new();
    for (i, entry) in entries.iter().enumerate() {
        let id = ["grasp_id", "pose_id", "id"]
            .iter()
            .find_map(|key| entry.get(*key).and_then(Value::as_u64))
            .with_context(|| format!("{shown}: result {i} has no pose id (`grasp_id`)"))?;
        let outcome = outcome_of(entry).with_context(|| {
            format!("{shown}: result {i} (pose {id}) has no `success` flag or `outcome`")
        })?;
        if outcomes.insert(id as usize, outcome).is_some() {
            bail!("{shown}: pose {id} has two results; give one result per pose");
        }
    }
    Ok(outcomes)
}

fn outcome_of(entry: &Value) -> Option<Outcome> {
    let by_name = |name: &str| match name.to_ascii_lowercase().as_str() {
        "success" | "succeeded" | "held" => Some(Outcome::Success),
        "failure" | "failed" | "fail" | "dropped" => Some(Outcome::Failure),
        "invalid" => Some(Outcome::Invalid),
        _ => None,
    };
    if let Some(name) = entry.get("outcome").and_then(Value::as_str) {
        return by_name(name);
    }
    if entry.get("valid").and_then(Value::as_bool) == Some(false) {
        return Some(Outcome::Invalid);
    }
    match entry.get("success")? {
        Value::Bool(true) => Some(Outcome::Success),
        Value::Bool(false) => Some(Outcome::Failure),
        Value::String(name) => by_name(name),
        _ => None,
    }
}
