//! A dataset run on rapier: every object of a manifest's shard read, planned with its own seed,
//! simulated and written to its folder, or its error recorded, the run going on
//! ([`boxgrasp::dataset`] holds everything that needs no simulator: manifest, IDs, shards,
//! digests, files, merge).
//!
//! Objects run in parallel on the pool, and each object's trials too (rayon's work stealing
//! keeps every core on a trial while another object is read, planned or prepared), so the
//! bookkeeping costs no core time that `simulate` would not spend.

use std::path::Path;
use std::time::Instant;

use boxgrasp::dataset::{
    BatchConfig, BatchFile, Inputs, Manifest, ManifestEntry, ObjectError, ObjectFolder,
    ObjectStatus, ObjectSummary, Shard, hand_digest, object_digest, params_digest,
};
use boxgrasp::error::Result;
use boxgrasp::hand::HandModel;
use boxgrasp::input;
use boxgrasp::math::Pose;
use boxgrasp::output::{PlanFile, ResultsFile, Summary, TrialSetup};
use boxgrasp::planning;
use boxgrasp::simulation::PhysicsEngine;
use rayon::prelude::*;

use crate::RapierEngine;
use crate::trials::{TrialBatch, run_trials};

/// One object's outputs, before they are written.
pub struct Labelled {
    /// Its `grasps.json`: the planned poses.
    pub plan: PlanFile,
    /// Its `results.json`: one trial per pose.
    pub results: ResultsFile,
    /// Its `summary.json`, written last.
    pub summary: ObjectSummary,
}

/// Read, plan (seeded by the object's ID) and simulate the object of `entry` under `config`:
/// the per-object work of a dataset run, the same whichever shard, job or Ray task does it.
///
/// # Errors
/// As [`input::load`], [`planning::plan`], [`PhysicsEngine::prepare`] and [`run_trials`].
pub fn label_object(
    entry: &ManifestEntry,
    config: &BatchConfig,
    (hand, inputs): (&HandModel, &Inputs),
    batch: &TrialBatch<'_>,
) -> Result<Labelled> {
    let start = Instant::now();
    let loaded = input::load(&entry.source, &config.load_options(entry))?;
    let object = &loaded.object;
    let params = config.plan_params(entry);
    let plan = planning::plan(object, hand, &params)?;
    let plan_file = PlanFile::of(object, hand, &params, &plan);
    let settings = config.trial_settings(entry);
    let prepared = RapierEngine.prepare(object, hand, &settings)?;
    let poses: Vec<Pose> = plan.grasps.iter().map(|g| g.object_from_hand).collect();
    let plan_seconds = start.elapsed().as_secs_f64();
    let start = Instant::now();
    let results = run_trials(&RapierEngine, &prepared.scene, &poses, batch)?;
    let trial_seconds = start.elapsed().as_secs_f64();
    let body = &prepared.scene.object;
    let setup = TrialSetup {
        hand: &hand.name,
        body: body.kind,
        object_mass_kg: body.mass_kg,
        criteria: &config.criteria,
        closing: prepared.scene.closing_setup(),
    };
    let results_file = ResultsFile::of(object, &plan_file, &setup, &results);
    let summary = ObjectSummary {
        schema_version: 1,
        boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
        id: entry.id.clone(),
        source: entry.source.clone(),
        seed: params.seed,
        inputs: inputs.clone(),
        method: plan_file.method.clone(),
        hand: hand.name.clone(),
        body: body.kind,
        object_mass_kg: body.mass_kg,
        poses: poses.len(),
        summary: Summary::of(&results, &config.criteria),
        warnings: loaded.warnings.iter().chain(&prepared.warnings).cloned().collect(),
        plan_seconds,
        trial_seconds,
    };
    Ok(Labelled { plan: plan_file, results: results_file, summary })
}

/// A dataset run: which folder, objects, parameters and shard.
pub struct BatchRun<'a> {
    /// The dataset folder (`--out`).
    pub dir: &'a Path,
    /// Every object of the run (the shard picks its own).
    pub manifest: &'a Manifest,
    /// Hand, planner, criteria and body, the same for every object.
    pub config: &'a BatchConfig,
    /// This job's share of the manifest.
    pub shard: Shard,
    /// Only these IDs (of this shard), e.g. one Ray task's object (`None`: all).
    pub only: Option<&'a [String]>,
    /// Redo complete objects too, and accept a folder of other parameters.
    pub force: bool,
}

/// What happened to one object of a run.
#[derive(Clone, Debug, PartialEq)]
pub enum ObjectOutcome {
    /// Planned, simulated and written.
    Done(Box<ObjectSummary>),
    /// Complete from an earlier run with the same inputs.
    Skipped,
    /// Recorded in its `error.json`: the message.
    Failed(String),
}

/// One finished object, as progress reports it.
#[derive(Clone, Debug, PartialEq)]
pub struct ObjectEvent {
    /// The object's ID in the manifest (its folder's name).
    pub id: String,
    /// Done, skipped or failed.
    pub outcome: ObjectOutcome,
    /// Why a complete object was redone (its file changed...), if it was.
    pub redone_because: Option<String>,
    /// Wall time spent on it, s.
    pub seconds: f64,
}

/// Counts of a finished run (this shard's).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BatchReport {
    /// This shard's objects.
    pub objects: usize,
    /// Objects planned, simulated and written by this run.
    pub done: usize,
    /// Objects already complete from an earlier run with the same inputs.
    pub skipped: usize,
    /// Objects that failed (each has its `error.json`).
    pub failed: usize,
    /// Trials run (skipped objects' not counted).
    pub trials: usize,
}

/// How a run reports progress: after every trial, and after every object (from the worker
/// threads, in no particular order).
#[derive(Clone, Copy)]
pub struct BatchProgress<'a> {
    /// Called with this shard's object count before the first object.
    pub start: &'a (dyn Fn(usize) + Sync),
    /// Called after every trial, of any object.
    pub trial: &'a (dyn Fn() + Sync),
    /// Called when an object is finished, done, skipped or failed.
    pub object: &'a (dyn Fn(&ObjectEvent) + Sync),
}

/// Begin (or resume) `run`: its `--object` IDs checked, `batch.json` checked against the
/// folder's parameters and written; returns this shard's objects and the digests of the hand
/// and the parameters.
///
/// # Errors
/// The hand file cannot be read; an `--object` ID not in the manifest; the folder was written
/// with other parameters (see [`BatchFile::begin`]).
pub fn begin<'a>(run: &BatchRun<'a>) -> Result<(Vec<&'a ManifestEntry>, String, String)> {
    let hand_digest = hand_digest(&run.config.hand)?;
    let params = run.config.params(&hand_digest);
    let params_digest = params_digest(&params);
    if let Some(only) = run.only
        && let Some(unknown) = only.iter().find(|id| run.manifest.get(id).is_none())
    {
        return Err(boxgrasp::Error::Parameter {
            name: "object",
            message: format!(
                "`{unknown}` is not the ID of an object of {}: IDs are the folder names under \
                 DIR/objects/",
                run.manifest.origin
            ),
        });
    }
    let ids = run.manifest.entries.iter().map(|e| e.id.clone()).collect();
    BatchFile::new(&run.manifest.origin, params, ids).begin(run.dir, run.force)?;
    let mine = run
        .manifest
        .entries
        .iter()
        .filter(|e| run.shard.owns(&e.id))
        .filter(|e| run.only.is_none_or(|only| only.contains(&e.id)))
        .collect();
    Ok((mine, hand_digest, params_digest))
}

/// Run this shard's objects of `run` on `pool`: begun ([`begin`]), then every object not
/// complete (all with `force`) labelled and written, a failing object's error recorded and
/// the run going on.
///
/// # Errors
/// As [`begin`]. An object's own failure is no error here: it is in its `error.json` and
/// counted in the report.
pub fn run_batch(
    run: &BatchRun<'_>,
    hand: &HandModel,
    pool: &rayon::ThreadPool,
    progress: BatchProgress<'_>,
) -> Result<BatchReport> {
    let (mine, hand_digest, params_digest) = begin(run)?;
    (progress.start)(mine.len());
    let trial = |_: usize, _: usize| (progress.trial)();
    let batch = TrialBatch { pool: None, progress: Some(&trial), cancel: None };
    let events: Vec<ObjectEvent> = pool.install(|| {
        mine.par_iter()
            .map(|entry| {
                let start = Instant::now();
                let (outcome, redone_because) =
                    one_object(run, entry, (hand, &hand_digest, &params_digest), &batch);
                let event = ObjectEvent {
                    id: entry.id.clone(),
                    outcome,
                    redone_because,
                    seconds: start.elapsed().as_secs_f64(),
                };
                (progress.object)(&event);
                event
            })
            .collect()
    });
    let mut report = BatchReport { objects: mine.len(), ..BatchReport::default() };
    for e in &events {
        match &e.outcome {
            ObjectOutcome::Done(summary) => {
                report.done += 1;
                report.trials += summary.poses;
            }
            ObjectOutcome::Skipped => report.skipped += 1,
            ObjectOutcome::Failed(_) => report.failed += 1,
        }
    }
    Ok(report)
}

/// One object: skipped when complete with the same inputs, else labelled and written, or its
/// error recorded.
fn one_object(
    run: &BatchRun<'_>,
    entry: &ManifestEntry,
    (hand, hand_digest, params_digest): (&HandModel, &str, &str),
    batch: &TrialBatch<'_>,
) -> (ObjectOutcome, Option<String>) {
    let folder = ObjectFolder::new(run.dir, &entry.id);
    let inputs = object_digest(entry).map(|object_digest| Inputs {
        object_digest,
        hand_digest: hand_digest.to_string(),
        params_digest: params_digest.to_string(),
    });
    let mut redone_because = None;
    if !run.force {
        match folder.status(inputs.as_ref().ok()) {
            ObjectStatus::Done(_) => return (ObjectOutcome::Skipped, None),
            ObjectStatus::Changed(why) => redone_because = Some(why),
            ObjectStatus::Failed(_) | ObjectStatus::Pending => {}
        }
    }
    let labelled =
        inputs.and_then(|inputs| label_object(entry, run.config, (hand, &inputs), batch));
    let written = labelled.and_then(|l| {
        folder.write_done(&l.plan, &l.results, &l.summary)?;
        Ok(l.summary)
    });
    match written {
        Ok(summary) => (ObjectOutcome::Done(Box::new(summary)), redone_because),
        Err(e) => {
            let message = e.to_string();
            let error = ObjectError::new(&entry.id, &entry.source, entry.line, message.clone());
            let message = match folder.write_failed(&error) {
                Ok(()) => message,
                Err(write) => format!("{message} (and its error.json: {write})"),
            };
            (ObjectOutcome::Failed(message), redone_because)
        }
    }
}
