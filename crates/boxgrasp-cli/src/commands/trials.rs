//! Running many physics trials: a local thread pool, a progress bar, and results in pose order
//! whatever the thread count (each trial is deterministic and independent).

use std::io::IsTerminal;

use boxgrasp::math::{Pose, Quat, Vec3};
use boxgrasp::output::GraspRecord;
use boxgrasp::simulation::{Criterion, PhysicsEngine, TrialResult};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use rayon::prelude::*;

/// `--criterion paper|lift|both`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, Default)]
pub enum CriterionArg {
    Paper,
    Lift,
    #[default]
    Both,
}

impl CriterionArg {
    pub fn criteria(self) -> Vec<Criterion> {
        match self {
            CriterionArg::Paper => vec![Criterion::Paper],
            CriterionArg::Lift => vec![Criterion::Lift],
            CriterionArg::Both => Criterion::ALL.to_vec(),
        }
    }
}

/// The pose of a grasp record (`object_from_hand`).
///
/// # Errors
/// A non-finite or zero quaternion, or a non-finite position.
pub fn grasp_pose(record: &GraspRecord) -> anyhow::Result<Pose> {
    let [x, y, z, w] = record.quat_xyzw;
    let q = Quat::from_xyzw(x, y, z, w);
    let position = Vec3::from_array(record.position);
    if !q.is_finite() || q.length() < 1e-6 || !position.is_finite() {
        anyhow::bail!("grasp {}: its pose is not a finite rigid transform", record.id);
    }
    Ok(Pose::new(q.normalize(), position))
}

/// A pool of `threads` workers (`None`: one per core).
pub fn pool(threads: Option<usize>) -> anyhow::Result<rayon::ThreadPool> {
    if threads == Some(0) {
        anyhow::bail!("--threads must be at least 1");
    }
    Ok(rayon::ThreadPoolBuilder::new().num_threads(threads.unwrap_or(0)).build()?)
}

/// A progress bar on stderr with trials per second and time left; hidden when stderr is not a
/// terminal.
pub fn progress(total: usize, label: &str) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(total as u64), ProgressDrawTarget::stderr());
    if !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    let style =
        ProgressStyle::with_template("{msg} [{bar:30}] {pos}/{len} trials, {per_sec}, {eta} left")
            .unwrap_or_else(|_| ProgressStyle::default_bar())
            .progress_chars("=> ");
    bar.set_style(style);
    bar.set_message(label.to_string());
    bar
}

/// Run one trial per pose on `pool`, in pose order.
pub fn run_all<E: PhysicsEngine>(
    engine: &E,
    scene: &E::Scene,
    poses: &[Pose],
    pool: &rayon::ThreadPool,
    bar: &ProgressBar,
) -> Vec<TrialResult> {
    let results = pool.install(|| {
        poses
            .par_iter()
            .map(|pose| {
                let r = engine.run(scene, pose);
                bar.inc(1);
                r
            })
            .collect()
    });
    bar.finish_and_clear();
    results
}
