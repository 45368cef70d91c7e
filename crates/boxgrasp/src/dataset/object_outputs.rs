//! One object's folder of a dataset, `DIR/objects/ID/`: `grasps.json` (a [`PlanFile`]),
//! `results.json` (a [`ResultsFile`]), then `summary.json` (one line) written last, so that
//! its presence says the object is complete; or `error.json` when it failed. Each file is
//! written atomically: a run killed at any moment leaves either a complete object or one that
//! a rerun redoes.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::config::Inputs;
use crate::error::{Error, Result};
use crate::output::{self, OutputFile, PlanFile, ResultsFile, Summary};
use crate::simulation::BodyKind;

/// `DIR/objects/ID/summary.json`: what one object gave, on one line.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ObjectSummary {
    /// The layout's version, [`ObjectSummary::SCHEMA_VERSION`].
    #[cfg_attr(feature = "schema", schemars(extend("const" = 1)))]
    pub schema_version: u32,
    /// The boxgrasp that wrote it.
    pub boxgrasp_version: String,
    /// The object's ID (its folder's name).
    pub id: String,
    /// Where it was read from.
    pub source: String,
    /// The planner's seed of this object (derived from the run's seed and the ID):
    /// `boxgrasp plan SOURCE --seed SEED` with the run's flags plans the same poses.
    pub seed: u64,
    /// What made these outputs.
    pub inputs: Inputs,
    /// `mvbb` or `surface`.
    pub method: String,
    /// The hand simulated.
    pub hand: String,
    /// The object's body in the trial.
    pub body: BodyKind,
    /// The object's mass, kg.
    pub object_mass_kg: f64,
    /// Poses planned and simulated.
    pub poses: usize,
    /// One per criterion.
    pub summary: Vec<Summary>,
    /// What the reader and the trial's setup said (units guessed, an open mesh...).
    pub warnings: Vec<String>,
    /// Wall time of reading, planning and preparing, s.
    pub plan_seconds: f64,
    /// Wall time of the trials, s.
    pub trial_seconds: f64,
}

impl OutputFile for ObjectSummary {
    const KIND: &'static str = "object summary";
    const WRITTEN_BY: &'static str = "boxgrasp batch";
    const SCHEMA_VERSION: u32 = 1;
    const SCHEMA_NAME: &'static str = "object-summary";
    fn schema_version(&self) -> u32 {
        self.schema_version
    }
}

/// `DIR/objects/ID/error.json`: why an object failed (the run went on).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct ObjectError {
    /// The layout's version, [`ObjectError::SCHEMA_VERSION`].
    #[cfg_attr(feature = "schema", schemars(extend("const" = 1)))]
    pub schema_version: u32,
    /// The boxgrasp that wrote it.
    pub boxgrasp_version: String,
    /// The object's ID.
    pub id: String,
    /// Where it was to be read from.
    pub source: String,
    /// Its manifest line (0: from a glob).
    pub line: usize,
    /// The error, as the command line would print it.
    pub message: String,
}

impl OutputFile for ObjectError {
    const KIND: &'static str = "object error";
    const WRITTEN_BY: &'static str = "boxgrasp batch";
    const SCHEMA_VERSION: u32 = 1;
    const SCHEMA_NAME: &'static str = "object-error";
    fn schema_version(&self) -> u32 {
        self.schema_version
    }
}

impl ObjectError {
    /// The error of object `id` read from `source` (manifest line `line`).
    pub fn new(id: &str, source: &str, line: usize, message: String) -> Self {
        Self {
            schema_version: Self::SCHEMA_VERSION,
            boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
            id: id.to_string(),
            source: source.to_string(),
            line,
            message,
        }
    }
}

/// The files of one object's folder.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ObjectFolder {
    /// The folder itself, `DIR/objects/ID`.
    pub path: PathBuf,
}

/// Where an object of a rerun stands.
#[derive(Clone, Debug, PartialEq)]
pub enum ObjectStatus {
    /// Complete, made from the same inputs: skipped.
    Done(Box<ObjectSummary>),
    /// Complete, but its file changed since (or its summary is unreadable): redone.
    Changed(String),
    /// Failed last time: tried again.
    Failed(Box<ObjectError>),
    /// Not run yet (or killed before it finished).
    Pending,
}

impl ObjectFolder {
    /// The folder of object `id` in the dataset folder `dir`.
    pub fn new(dir: &Path, id: &str) -> Self {
        Self { path: dir.join("objects").join(id) }
    }

    /// The object's plan, `grasps.json` (a [`PlanFile`]).
    pub fn grasps(&self) -> PathBuf {
        self.path.join("grasps.json")
    }

    /// The object's trials, `results.json` (a [`ResultsFile`]).
    pub fn results(&self) -> PathBuf {
        self.path.join("results.json")
    }

    /// `summary.json` ([`ObjectSummary`]), written last: it marks the object complete.
    pub fn summary(&self) -> PathBuf {
        self.path.join("summary.json")
    }

    /// `error.json` ([`ObjectError`]), written instead when the object failed.
    pub fn error(&self) -> PathBuf {
        self.path.join("error.json")
    }

    /// The object's summary when it is complete, `None` when it is not.
    ///
    /// # Errors
    /// A summary that cannot be read (a damaged file).
    pub fn read_summary(&self) -> Result<Option<ObjectSummary>> {
        let path = self.summary();
        if !path.exists() {
            return Ok(None);
        }
        output::read_output_file(&path).map(Some)
    }

    /// The object's error when it failed last, `None` when it did not.
    ///
    /// # Errors
    /// An error file that cannot be read.
    pub fn read_error(&self) -> Result<Option<ObjectError>> {
        let path = self.error();
        if !path.exists() {
            return Ok(None);
        }
        output::read_output_file(&path).map(Some)
    }

    /// Where the object stands against `inputs` (`None`: its file could not be read, so it
    /// cannot be done).
    pub fn status(&self, inputs: Option<&Inputs>) -> ObjectStatus {
        match (self.read_summary(), inputs) {
            (Ok(Some(summary)), Some(inputs)) if summary.inputs == *inputs => {
                return ObjectStatus::Done(Box::new(summary));
            }
            (Ok(Some(summary)), Some(inputs)) => {
                let what = if summary.inputs.object_digest != inputs.object_digest {
                    "its file changed since it was done"
                } else {
                    "it was done with other parameters"
                };
                return ObjectStatus::Changed(what.into());
            }
            (Err(e), _) => return ObjectStatus::Changed(format!("its summary is damaged ({e})")),
            _ => {}
        }
        match self.read_error() {
            Ok(Some(error)) => ObjectStatus::Failed(Box::new(error)),
            _ => ObjectStatus::Pending,
        }
    }

    /// Write a finished object: grasps, results, then the summary (its completion mark), each
    /// atomically; then its old error, if any, removed.
    ///
    /// # Errors
    /// A file cannot be written, or holds a NaN.
    pub fn write_done(
        &self,
        plan: &PlanFile,
        results: &ResultsFile,
        summary: &ObjectSummary,
    ) -> Result<()> {
        self.create()?;
        // A stale summary never vouches for the new files while they are written.
        remove_if_present(&self.summary())?;
        write_json(&self.grasps(), plan)?;
        write_json(&self.results(), results)?;
        output::check_finite(summary).map_err(|field| Error::Io {
            path: self.summary(),
            message: format!("holds a NaN or infinite number at {field}"),
        })?;
        let line = serde_json::to_string(summary).map_err(|e| Error::Io {
            path: self.summary(),
            message: format!("cannot make the JSON: {e}"),
        })? + "\n";
        output::write_atomic(&self.summary(), line.as_bytes())?;
        remove_if_present(&self.error())
    }

    /// Write a failed object's error, and remove its summary (the outputs it vouched for were
    /// made from other inputs, or are being redone).
    ///
    /// # Errors
    /// The file cannot be written.
    pub fn write_failed(&self, error: &ObjectError) -> Result<()> {
        self.create()?;
        remove_if_present(&self.summary())?;
        write_json(&self.error(), error)
    }

    fn create(&self) -> Result<()> {
        std::fs::create_dir_all(&self.path).map_err(|e| Error::Io {
            path: self.path.clone(),
            message: format!("cannot create the object's folder: {e}"),
        })
    }
}

fn write_json<T: Serialize>(path: &Path, value: &T) -> Result<()> {
    output::write_atomic(path, output::to_json_pretty(path, value)?.as_bytes())
}

fn remove_if_present(path: &Path) -> Result<()> {
    match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => {
            Err(Error::Io { path: path.to_path_buf(), message: format!("cannot remove: {e}") })
        }
        _ => Ok(()),
    }
}
