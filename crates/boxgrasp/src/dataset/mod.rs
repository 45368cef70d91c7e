//! Datasets: grasps labelled in simulation over thousands of objects, in shards of a job array
//! (Slurm, Kubernetes Indexed Jobs, Ray), resumable, and merged into one table and dataset.
//!
//! A run reads a [`Manifest`] (a file, one object a line, or a glob), gives every object a
//! stable [`object_id`], keeps the objects of its [`Shard`], and for each writes
//! `DIR/objects/ID/` ([`ObjectFolder`]): the grasps and results files of `plan` and
//! `simulate`, then a one-line [`ObjectSummary`] that marks it complete, or an
//! [`ObjectError`]. A rerun skips the complete objects whose [`Inputs`] (digests of the object
//! file, the hand file and the parameters) are unchanged; `DIR/batch.json` ([`BatchFile`])
//! refuses a rerun with other parameters. Each object's planner seed comes from its ID
//! ([`object_seed`]), so a run in any number of shards gives the labels of a single run.
//! [`merge`] gathers a folder. The trials themselves run in `boxgrasp-sim`
//! (`boxgrasp_sim::dataset`).

mod batch_file;
mod config;
mod glob;
mod hash;
mod manifest;
mod merge;
mod npz;
mod object_id;
mod object_outputs;
mod shard;

pub use batch_file::BatchFile;
pub use config::{BatchConfig, Inputs, hand_digest, object_digest, params_digest};
pub use hash::object_seed;
pub use manifest::{Manifest, ManifestEntry};
pub use merge::{DatasetGrasp, Merged, merge};
pub use object_id::object_id;
pub use object_outputs::{ObjectError, ObjectFolder, ObjectStatus, ObjectSummary};
pub use shard::Shard;
