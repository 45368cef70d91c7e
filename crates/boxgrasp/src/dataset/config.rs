//! What a dataset run is asked to do, the same for every object: the plan, the trial and how
//! objects are read; and each object's share of it (its seed, its manifest columns).

use std::collections::BTreeMap;

use serde_json::{Value, json};

use super::hash::{hex_digest, object_seed};
use super::manifest::ManifestEntry;
use crate::error::{Error, Result};
use crate::input::{LoadOptions, UpAxis};
use crate::planning::PlanParams;
use crate::simulation::{BodyKind, SuccessCriterion, TrialSettings};

/// A dataset run's parameters; `plan.seed` is the run's seed, from which each object's is
/// derived ([`object_seed`]).
#[derive(Clone, Debug, PartialEq)]
pub struct BatchConfig {
    /// The hand as given: a built-in name or a hand file's path.
    pub hand: String,
    /// The planner's parameters for every object; `seed` is the run's seed.
    pub plan: PlanParams,
    /// Success criteria run, in order.
    pub criteria: Vec<SuccessCriterion>,
    /// The objects' body (`None`: the mesh of a mesh, the leaf hulls of a point cloud).
    pub body: Option<BodyKind>,
    /// Every object's mass, kg, unless its manifest line gives one (`None`: from its volume).
    pub mass_kg: Option<f64>,
    /// How objects are read, unless their manifest line says otherwise (`--units`, `--up`).
    pub load: LoadOptions,
}

/// The digests of what made an object's outputs, checked on a rerun.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct Inputs {
    /// FNV-1a of the object file's bytes (of `builtin:NAME` and the boxgrasp version for a
    /// built-in).
    pub object_digest: String,
    /// FNV-1a of the hand file (or the built-in hand's TOML).
    pub hand_digest: String,
    /// FNV-1a of the run's parameters as `batch.json` writes them.
    pub params_digest: String,
}

impl BatchConfig {
    /// The options that read `entry`: the run's, with the entry's `--units` and `--up`.
    pub fn load_options(&self, entry: &ManifestEntry) -> LoadOptions {
        LoadOptions {
            units: entry.units.or(self.load.units),
            up: entry.up.unwrap_or(self.load.up),
            ..self.load.clone()
        }
    }

    /// The plan parameters of `entry`: the run's, seeded by [`object_seed`] of its ID.
    pub fn plan_params(&self, entry: &ManifestEntry) -> PlanParams {
        PlanParams { seed: object_seed(self.plan.seed, &entry.id), ..self.plan.clone() }
    }

    /// The trial settings of `entry`: its mass when its line gives one.
    pub fn trial_settings(&self, entry: &ManifestEntry) -> TrialSettings {
        TrialSettings {
            criteria: self.criteria.clone(),
            object_mass_kg: entry.mass_kg.or(self.mass_kg),
            body: self.body,
            decompose: self.plan.decompose.clone(),
            // The wrist and approach are the hand file's, which the hand digest covers.
            ..TrialSettings::default()
        }
    }

    /// Every parameter that decides the labels, by name, with the hand file's digest and the
    /// boxgrasp version (a new version may simulate differently): what `batch.json` records
    /// and a rerun compares. Threads, shards and progress are not among them: they change no
    /// label.
    pub fn params(&self, hand_digest: &str) -> BTreeMap<String, Value> {
        let p = &self.plan;
        let d = &p.decompose;
        let up = |up: UpAxis| match up {
            UpAxis::Auto => json!("auto"),
            UpAxis::Given(v) => json!(v.to_array()),
        };
        let values = [
            ("boxgrasp_version", json!(env!("CARGO_PKG_VERSION"))),
            ("hand", json!(self.hand)),
            ("hand_digest", json!(hand_digest)),
            ("method", json!(p.method)),
            ("fit", json!(d.fit)),
            ("split_criterion", json!(d.criterion)),
            ("threshold", json!(d.threshold)),
            ("min_points", json!(d.min_points)),
            ("min_volume_m3", json!(d.min_volume_m3)),
            ("max_depth", json!(d.max_depth)),
            ("cut_cost", json!(d.cut_cost)),
            ("order", json!(p.order)),
            ("box_selection", json!(p.box_selection)),
            ("boxes", json!(p.boxes)),
            ("per_box", json!(p.per_box)),
            ("standoff_m", json!(p.standoff_m)),
            ("max_alpha_rad", json!(p.max_alpha_rad)),
            ("tries_per_pose", json!(p.tries_per_pose)),
            ("surface_points", json!(p.surface_points)),
            ("surface_rotations", json!(p.surface_rotations)),
            ("seed", json!(p.seed)),
            ("success_criteria", json!(self.criteria)),
            ("body", json!(self.body)),
            ("mass_kg", json!(self.mass_kg)),
            ("units", json!(self.load.units)),
            ("up", up(self.load.up)),
            ("sample_points", json!(self.load.sample_points)),
            ("sample_seed", json!(self.load.seed)),
            ("max_points", json!(self.load.max_points)),
            ("format", json!(self.load.format.map(|f| format!("{f:?}").to_lowercase()))),
        ];
        values.into_iter().map(|(k, v)| (k.to_string(), v)).collect()
    }
}

/// The digest of `params` ([`BatchConfig::params`]).
pub fn params_digest(params: &BTreeMap<String, Value>) -> String {
    hex_digest(serde_json::to_string(params).unwrap_or_default().as_bytes())
}

/// The digest of a hand: its built-in TOML, or its file's bytes.
///
/// # Errors
/// The hand file cannot be read.
pub fn hand_digest(name_or_path: &str) -> Result<String> {
    if let Some(text) = crate::hand::preset_toml(name_or_path) {
        return Ok(hex_digest(text.as_bytes()));
    }
    let bytes = crate::input::read_file(std::path::Path::new(name_or_path)).map_err(|e| {
        Error::Hand { hand: name_or_path.to_string(), message: format!("cannot read it: {e}") }
    })?;
    Ok(hex_digest(&bytes))
}

/// The digest of an object's file (for a built-in, of its name and this boxgrasp's version:
/// built-ins are made by the code).
///
/// # Errors
/// The file cannot be read (missing, not a regular file...).
pub fn object_digest(entry: &ManifestEntry) -> Result<String> {
    if entry.source.starts_with("builtin:") {
        let text = format!("{}@{}", entry.source, env!("CARGO_PKG_VERSION"));
        return Ok(hex_digest(text.as_bytes()));
    }
    Ok(hex_digest(&crate::input::read_file(std::path::Path::new(&entry.source))?))
}
