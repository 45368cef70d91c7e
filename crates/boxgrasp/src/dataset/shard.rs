//! Which objects a job of a job array runs: `--shard-index I --shard-count N`, or the index a
//! Slurm job array (`SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`) or a Kubernetes Indexed
//! Job (`JOB_COMPLETION_INDEX`) gives each job.

use super::hash::{fnv1a64, splitmix64};
use crate::error::{Error, Result};

/// One job's share of a run: shard `index` of `count`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This job's shard, from 0, below `count`.
    pub index: u64,
    /// How many jobs the run is split into.
    pub count: u64,
}

impl Default for Shard {
    /// The whole run in one job.
    fn default() -> Self {
        Shard { index: 0, count: 1 }
    }
}

impl Shard {
    /// A checked shard.
    ///
    /// # Errors
    /// `count` 0, or `index` not below `count`.
    pub fn new(index: u64, count: u64) -> Result<Shard> {
        if count == 0 {
            return Err(Error::Parameter {
                name: "shard-count",
                message: "0: give the number of jobs, 1 or more".into(),
            });
        }
        if index >= count {
            return Err(Error::Parameter {
                name: "shard-index",
                message: format!(
                    "{index} is out of range for {count} shards: give 0 to {} (shards count \
                     from 0)",
                    count - 1
                ),
            });
        }
        Ok(Shard { index, count })
    }

    /// The shard of the flags when given, else of the job scheduler's environment (`env`
    /// looks a variable up): a Slurm array's `SLURM_ARRAY_TASK_ID` less `SLURM_ARRAY_TASK_MIN`
    /// of `SLURM_ARRAY_TASK_COUNT`, or a Kubernetes Indexed Job's `JOB_COMPLETION_INDEX` (whose
    /// count, the Job's `completions`, is not in its environment: pass `--shard-count`), else
    /// the whole run.
    ///
    /// ```
    /// use boxgrasp::dataset::Shard;
    /// let slurm = |name: &str| match name {
    ///     "SLURM_ARRAY_TASK_ID" => Some("4".to_string()),
    ///     "SLURM_ARRAY_TASK_MIN" => Some("1".to_string()),
    ///     "SLURM_ARRAY_TASK_COUNT" => Some("10".to_string()),
    ///     _ => None,
    /// };
    /// assert_eq!(Shard::resolve(None, None, slurm)?, Shard { index: 3, count: 10 });
    /// assert_eq!(Shard::resolve(Some(0), Some(2), slurm)?, Shard { index: 0, count: 2 });
    /// assert!(Shard::resolve(Some(2), Some(2), slurm).is_err());
    /// # Ok::<(), boxgrasp::Error>(())
    /// ```
    ///
    /// # Errors
    /// An index without a count (or the reverse), a variable that is not a number, an index out
    /// of range.
    pub fn resolve(
        index: Option<u64>,
        count: Option<u64>,
        env: impl Fn(&str) -> Option<String>,
    ) -> Result<Shard> {
        let number = |name: &'static str| -> Result<Option<u64>> {
            match env(name) {
                None => Ok(None),
                Some(text) => text.trim().parse().map(Some).map_err(|_| Error::Parameter {
                    name: "shard-index",
                    message: format!("${name} is `{text}`, not a whole number"),
                }),
            }
        };
        let (index, count) = match (index, count) {
            (Some(i), Some(n)) => (i, n),
            (None, None) | (None, Some(_)) | (Some(_), None) => {
                let slurm = number("SLURM_ARRAY_TASK_ID")?;
                let kubernetes = number("JOB_COMPLETION_INDEX")?;
                let from_env = match (slurm, kubernetes) {
                    (Some(id), _) => {
                        let min = number("SLURM_ARRAY_TASK_MIN")?.unwrap_or(0);
                        let n = count.or(number("SLURM_ARRAY_TASK_COUNT")?);
                        Some((id.checked_sub(min).unwrap_or(id), n, "SLURM_ARRAY_TASK_ID"))
                    }
                    (None, Some(i)) => Some((i, count, "JOB_COMPLETION_INDEX")),
                    (None, None) => None,
                };
                match (index, count, from_env) {
                    (None, None, None) => return Ok(Shard::default()),
                    (None, _, Some((i, Some(n), _))) => (i, n),
                    (None, None, Some((_, None, var))) => {
                        return Err(Error::Parameter {
                            name: "shard-count",
                            message: format!(
                                "${var} gives this job's index but not how many jobs there \
                                 are: pass --shard-count N"
                            ),
                        });
                    }
                    (Some(_), None, _) => {
                        return Err(Error::Parameter {
                            name: "shard-count",
                            message: "--shard-index needs --shard-count N".into(),
                        });
                    }
                    _ => {
                        return Err(Error::Parameter {
                            name: "shard-index",
                            message: "--shard-count needs --shard-index I (or a job array's \
                                      $SLURM_ARRAY_TASK_ID or $JOB_COMPLETION_INDEX)"
                                .into(),
                        });
                    }
                }
            }
        };
        Shard::new(index, count)
    }

    /// Whether the object `id` is this shard's.
    ///
    /// The assignment is a stable hash of the ID modulo the count (SplitMix64 of FNV-1a of the
    /// ID's bytes), rather than the object's index in the manifest modulo the count: it then
    /// depends on nothing but the ID and the count: not on the machine, the manifest's order,
    /// nor on which other objects it lists, so sorting a manifest, adding objects to it or
    /// matching a glob on a machine with more files moves no object to another shard. The cost
    /// is balance: shards get `K/N +- sqrt(K/N)` objects of `K` rather than exactly `K/N`, which
    /// the spread of objects' trial times (their pose counts differ) outweighs anyway.
    ///
    /// ```
    /// use boxgrasp::dataset::Shard;
    /// let shards: Vec<Shard> = (0..3).map(|i| Shard::new(i, 3).unwrap()).collect();
    /// let owners = shards.iter().filter(|s| s.owns("builtin_mug")).count();
    /// assert_eq!(owners, 1);
    /// ```
    pub fn owns(&self, id: &str) -> bool {
        splitmix64(fnv1a64(id.as_bytes())) % self.count == self.index
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_object_has_exactly_one_shard_and_shards_are_balanced() {
        let ids: Vec<String> = (0..7000).map(|i| format!("ycb__{i:03}__textured.obj")).collect();
        for count in [1, 3, 7] {
            let shards: Vec<Shard> = (0..count).map(|i| Shard::new(i, count).unwrap()).collect();
            let mut sizes = vec![0usize; count as usize];
            for id in &ids {
                let owners: Vec<usize> =
                    (0..shards.len()).filter(|&s| shards[s].owns(id)).collect();
                assert_eq!(owners.len(), 1);
                sizes[owners[0]] += 1;
            }
            let mean = ids.len() as f64 / count as f64;
            for s in sizes {
                assert!((s as f64 - mean).abs() < 5.0 * mean.sqrt() + 1.0, "{s} vs {mean}");
            }
        }
        // The values themselves, so that a change of the hash is caught (it would move
        // objects between the shards of a running job array).
        let three: Vec<u64> = ["a", "b", "c", "builtin_mug"]
            .iter()
            .map(|id| (0..3).find(|&i| Shard::new(i, 3).unwrap().owns(id)).unwrap())
            .collect();
        assert_eq!(three, [1, 0, 2, 1]);
    }

    #[test]
    fn flags_and_environments_resolve_or_say_what_is_missing() {
        let none = |_: &str| None;
        assert_eq!(Shard::resolve(None, None, none).unwrap(), Shard::default());
        let k8s = |n: &str| (n == "JOB_COMPLETION_INDEX").then(|| "2".to_string());
        assert_eq!(Shard::resolve(None, Some(5), k8s).unwrap(), Shard { index: 2, count: 5 });
        let e = Shard::resolve(None, None, k8s).unwrap_err().to_string();
        assert!(e.contains("--shard-count"), "{e}");
        let e = Shard::resolve(Some(1), None, none).unwrap_err().to_string();
        assert!(e.contains("needs --shard-count"), "{e}");
        let e = Shard::resolve(None, Some(4), none).unwrap_err().to_string();
        assert!(e.contains("needs --shard-index"), "{e}");
        let e = Shard::resolve(Some(7), Some(7), none).unwrap_err().to_string();
        assert!(e.contains("out of range") && e.contains("0 to 6"), "{e}");
        let bad = |n: &str| (n == "SLURM_ARRAY_TASK_ID").then(|| "x".to_string());
        assert!(Shard::resolve(None, None, bad).unwrap_err().to_string().contains("not a whole"));
        assert!(Shard::new(0, 0).is_err());
    }
}
