//! `DIR/batch.json`: the parameters a dataset folder was written with and the objects of its
//! manifest, so that a rerun with other parameters is refused rather than mixed in, and
//! `merge` knows which objects are still to do.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::error::{Error, Result};
use crate::output::{self, OutputFile};

/// The whole `DIR/batch.json`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "schema", derive(schemars::JsonSchema))]
pub struct BatchFile {
    /// The layout's version, [`BatchFile::SCHEMA_VERSION`].
    #[cfg_attr(feature = "schema", schemars(extend("const" = 1)))]
    pub schema_version: u32,
    /// The boxgrasp that wrote it.
    pub boxgrasp_version: String,
    /// The manifest (or glob) of the last run.
    pub manifest: String,
    /// Every parameter that decides the labels, by name
    /// ([`BatchConfig::params`](super::BatchConfig::params)).
    pub params: BTreeMap<String, Value>,
    /// Their digest, which each object's `summary.json` repeats.
    pub params_digest: String,
    /// The IDs of the manifest's objects, in its order (all shards').
    pub objects: Vec<String>,
}

impl OutputFile for BatchFile {
    const KIND: &'static str = "dataset run file";
    const WRITTEN_BY: &'static str = "boxgrasp batch";
    const SCHEMA_VERSION: u32 = 1;
    const SCHEMA_NAME: &'static str = "batch";
    fn schema_version(&self) -> u32 {
        self.schema_version
    }
}

impl BatchFile {
    /// The file of a run of `manifest` with `params`.
    pub fn new(manifest: &str, params: BTreeMap<String, Value>, objects: Vec<String>) -> Self {
        Self {
            schema_version: Self::SCHEMA_VERSION,
            boxgrasp_version: env!("CARGO_PKG_VERSION").to_string(),
            manifest: manifest.to_string(),
            params_digest: super::params_digest(&params),
            params,
            objects,
        }
    }

    /// The path of the file in the dataset folder `dir`.
    pub fn path(dir: &Path) -> std::path::PathBuf {
        dir.join("batch.json")
    }

    /// Read `dir`'s file, if there is one.
    ///
    /// # Errors
    /// It exists but cannot be read or parsed.
    pub fn read(dir: &Path) -> Result<Option<BatchFile>> {
        let path = Self::path(dir);
        if !path.exists() {
            return Ok(None);
        }
        output::read_output_file(&path).map(Some)
    }

    /// Start (or resume) a run in `dir`: refused when `dir` was written with other parameters
    /// (unless `force`, which redoes its objects with these), then this file written.
    ///
    /// # Errors
    /// Other parameters (the message lists them, there and here, and says what to do); the
    /// folder cannot be made or written.
    pub fn begin(&self, dir: &Path, force: bool) -> Result<()> {
        std::fs::create_dir_all(dir.join("objects")).map_err(|e| Error::Io {
            path: dir.to_path_buf(),
            message: format!("cannot create the output folder: {e}"),
        })?;
        if let Some(old) = Self::read(dir)?
            && old.params_digest != self.params_digest
            && !force
        {
            return Err(Error::File { message: self.mismatch(dir, &old) });
        }
        let json = output::to_json_pretty(&Self::path(dir), self)?;
        output::write_atomic(&Self::path(dir), json.as_bytes())
    }

    /// What differs from `old`, and what to do.
    fn mismatch(&self, dir: &Path, old: &BatchFile) -> String {
        let keys: std::collections::BTreeSet<&String> =
            old.params.keys().chain(self.params.keys()).collect();
        let shown = |v: Option<&Value>| {
            let text = v.map_or("(none)".to_string(), Value::to_string);
            crate::input::clip_message(&text)
        };
        let differ: Vec<String> = keys
            .into_iter()
            .filter(|k| old.params.get(*k) != self.params.get(*k))
            .map(|k| {
                format!(
                    "{k} {} there, {} here",
                    shown(old.params.get(k)),
                    shown(self.params.get(k))
                )
            })
            .collect();
        format!(
            "{} was written with other parameters ({}): its finished objects are kept; give \
             another --out folder, or the same parameters, or --force to redo its objects with \
             these",
            dir.display(),
            differ.join("; ")
        )
    }
}
