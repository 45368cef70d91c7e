//! `boxgrasp merge DIR`: every finished object of a dataset folder gathered, in the manifest's
//! order, into Table I (`table.md`, `table.json`) and one dataset file per format: JSON Lines of
//! every grasp with its labels (`grasps.jsonl`) and NumPy arrays (`grasps.npz`). The same
//! objects give the same bytes however many shards or reruns made them.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::batch_file::BatchFile;
use super::npz::{NpyArray, NpyData, npz_bytes};
use super::object_outputs::{ObjectError, ObjectFolder};
use crate::error::{Error, Result};
use crate::evaluation::{Protocol, Row, averages, rows_of, table_markdown};
use crate::output::{self, PlanFile, ResultsFile, TableFile};
use crate::planning::Method;
use crate::simulation::{Outcome, SuccessCriterion};

/// One line of `grasps.jsonl`: a grasp of the dataset and its labels. Metres, the object's
/// frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DatasetGrasp {
    /// The object's ID.
    pub object: String,
    /// The object's index in `grasps.npz`'s `objects` (the manifest's order, finished
    /// objects only).
    pub object_index: usize,
    /// The grasp's `id` in the object's `grasps.json`.
    pub grasp_id: usize,
    /// Its box (`None` for the surface baseline).
    pub box_id: Option<usize>,
    /// `object_from_hand`, 4x4 row-major.
    pub transform: [[f64; 4]; 4],
    /// The hand's origin, metres.
    pub position: [f64; 3],
    /// The hand's orientation, (x, y, z, w).
    pub quat_xyzw: [f64; 4],
    /// Per criterion run: whether the hand held the object.
    pub success: BTreeMap<SuccessCriterion, bool>,
    /// Per criterion run: success, failure or invalid (a diverged simulation).
    pub outcome: BTreeMap<SuccessCriterion, Outcome>,
}

/// What a merge gathered and wrote.
#[derive(Clone, Debug)]
pub struct Merged {
    /// Table I of the finished objects.
    pub table: TableFile,
    /// The same, in markdown.
    pub markdown: String,
    /// Finished objects merged.
    pub objects: usize,
    /// Grasps in the dataset files.
    pub grasps: usize,
    /// Objects that failed (their `error.json`).
    pub failed: Vec<ObjectError>,
    /// IDs of the manifest's objects not run yet (or killed before they finished).
    pub pending: Vec<String>,
    /// The files written.
    pub written: Vec<PathBuf>,
}

/// Merge the dataset folder `dir` (written by `boxgrasp batch --out DIR`) and write
/// `table.md`, `table.json`, `grasps.jsonl` and `grasps.npz` into it, each atomically.
///
/// NPZ arrays (`M` grasps, `K` objects): `transforms` (M,4,4) float64 `object_from_hand`;
/// `object_index` (M,) int64 into `objects` (K,) unicode IDs; `grasp_id` and `box_id` (M,)
/// int64 (`box_id` -1 for none); per criterion `success_NAME` and `invalid_NAME` (M,) bool.
///
/// # Errors
/// `dir` holds no `batch.json`; an object's files are damaged, or were made with other
/// parameters than `batch.json`'s (a rerun with `--force` still going?); a file cannot be
/// written.
pub fn merge(dir: &Path) -> Result<Merged> {
    let batch = BatchFile::read(dir)?.ok_or_else(|| Error::File {
        message: format!(
            "{}: has no batch.json, so `boxgrasp batch --out {}` did not write it: give the \
             folder of a batch run",
            dir.display(),
            dir.display()
        ),
    })?;
    let param = |name: &str| batch.params.get(name).cloned().unwrap_or_default();
    let damaged = |what: String| Error::File {
        message: format!(
            "{}: {what}; run `boxgrasp batch` on it again",
            BatchFile::path(dir).display()
        ),
    };
    let criteria: Vec<SuccessCriterion> = serde_json::from_value(param("success_criteria"))
        .map_err(|e| damaged(format!("success_criteria: {e}")))?;
    let method: Method =
        serde_json::from_value(param("method")).map_err(|e| damaged(format!("method: {e}")))?;
    let seed = param("seed").as_u64().unwrap_or(0);
    let hand = param("hand").as_str().unwrap_or_default().to_string();

    let mut rows: Vec<Row> = Vec::new();
    let mut ids = Vec::new();
    let mut lines = String::new();
    let (mut transforms, mut object_index, mut grasp_ids, mut box_ids) =
        (Vec::new(), Vec::new(), Vec::new(), Vec::new());
    let mut success: Vec<Vec<bool>> = vec![Vec::new(); criteria.len()];
    let mut invalid: Vec<Vec<bool>> = vec![Vec::new(); criteria.len()];
    let (mut failed, mut pending) = (Vec::new(), Vec::new());
    let mut seconds = 0.0;
    for id in &batch.objects {
        let folder = ObjectFolder::new(dir, id);
        let Some(summary) = folder.read_summary()? else {
            match folder.read_error()? {
                Some(error) => failed.push(error),
                None => pending.push(id.clone()),
            }
            continue;
        };
        if summary.inputs.params_digest != batch.params_digest {
            return Err(Error::File {
                message: format!(
                    "{}: was made with other parameters than {} (a run with --force still \
                     going?): let it finish, or run `boxgrasp batch` on the folder again",
                    folder.summary().display(),
                    BatchFile::path(dir).display()
                ),
            });
        }
        let plan: PlanFile = output::read_output_file(&folder.grasps())?;
        let results: ResultsFile = output::read_output_file(&folder.results())?;
        if results.trials.len() != plan.grasps.len() {
            return Err(Error::File {
                message: format!(
                    "{}: {} trials for the {} grasps of {}: the folder is damaged; run \
                     `boxgrasp batch --force` on it",
                    folder.results().display(),
                    results.trials.len(),
                    plan.grasps.len(),
                    folder.grasps().display()
                ),
            });
        }
        let k = ids.len();
        ids.push(id.clone());
        seconds += summary.plan_seconds + summary.trial_seconds;
        let trial_results: Vec<_> = results.trials.iter().map(|t| t.result.clone()).collect();
        let body = (results.body, results.object_mass_kg);
        rows.extend(rows_of(id, &summary.source, body, method, &trial_results, &criteria));
        for (g, t) in plan.grasps.iter().zip(&results.trials) {
            let outcome: BTreeMap<SuccessCriterion, Outcome> =
                t.result.criteria.iter().map(|c| (c.criterion, c.outcome)).collect();
            let record = DatasetGrasp {
                object: id.clone(),
                object_index: k,
                grasp_id: g.id,
                box_id: g.box_id,
                transform: g.transform,
                position: g.position,
                quat_xyzw: g.quat_xyzw,
                success: outcome.iter().map(|(&c, &o)| (c, o == Outcome::Success)).collect(),
                outcome: outcome.clone(),
            };
            lines += &serde_json::to_string(&record).map_err(|e| Error::File {
                message: format!("{id}: grasp {}: cannot make its JSON: {e}", g.id),
            })?;
            lines.push('\n');
            transforms.extend(g.transform.iter().flatten());
            object_index.push(k as i64);
            grasp_ids.push(g.id as i64);
            box_ids.push(g.box_id.map_or(-1, |b| b as i64));
            for (i, c) in criteria.iter().enumerate() {
                let o = outcome.get(c);
                success[i].push(o == Some(&Outcome::Success));
                invalid[i].push(o == Some(&Outcome::Invalid));
            }
        }
    }
    let m = object_index.len();
    let mut arrays = vec![
        NpyArray {
            name: "transforms".into(),
            shape: vec![m, 4, 4],
            data: NpyData::F64(transforms),
        },
        NpyArray { name: "object_index".into(), shape: vec![m], data: NpyData::I64(object_index) },
        NpyArray { name: "grasp_id".into(), shape: vec![m], data: NpyData::I64(grasp_ids) },
        NpyArray { name: "box_id".into(), shape: vec![m], data: NpyData::I64(box_ids) },
        NpyArray {
            name: "objects".into(),
            shape: vec![ids.len()],
            data: NpyData::Unicode(ids.clone()),
        },
    ];
    for (i, c) in criteria.iter().enumerate() {
        let s = std::mem::take(&mut success[i]);
        let v = std::mem::take(&mut invalid[i]);
        arrays.push(NpyArray {
            name: format!("success_{c}"),
            shape: vec![m],
            data: NpyData::Bool(s),
        });
        arrays.push(NpyArray {
            name: format!("invalid_{c}"),
            shape: vec![m],
            data: NpyData::Bool(v),
        });
    }
    let average = averages(&rows, &[method], &criteria);
    let markdown = table_markdown(&rows, &average, &[method], &criteria);
    let table = TableFile::new(&hand, Protocol::Ours, seed, (rows, average), seconds);
    let files = [
        (dir.join("table.md"), markdown.clone().into_bytes()),
        (
            dir.join("table.json"),
            output::to_json_pretty(&dir.join("table.json"), &table)?.into_bytes(),
        ),
        (dir.join("grasps.jsonl"), lines.into_bytes()),
        (dir.join("grasps.npz"), npz_bytes(&arrays)?),
    ];
    let mut written = Vec::new();
    for (path, bytes) in files {
        output::write_atomic(&path, &bytes)?;
        written.push(path);
    }
    Ok(Merged { table, markdown, objects: ids.len(), grasps: m, failed, pending, written })
}
