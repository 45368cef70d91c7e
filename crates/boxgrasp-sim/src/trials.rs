//! Many physics trials at once: in parallel on a rayon pool, results in pose order whatever the
//! thread count (each trial is deterministic and independent), with progress reported and a
//! flag to cancel, so that a command-line bar, a GUI or Python's Ctrl-C can follow and stop it.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use boxgrasp::error::{Error, Result};
use boxgrasp::math::Pose;
use boxgrasp::simulation::{PhysicsEngine, TrialResult};
use rayon::prelude::*;

/// How a batch of trials runs; the default is rayon's global pool, silent, not cancellable.
#[derive(Clone, Copy, Default)]
pub struct TrialBatch<'a> {
    /// The pool to run on (`None`: rayon's global pool, one thread per core).
    pub pool: Option<&'a rayon::ThreadPool>,
    /// Called after each trial with the number done so far and the total, from the worker
    /// threads (so in no particular order of poses).
    pub progress: Option<&'a (dyn Fn(usize, usize) + Sync)>,
    /// Set it (from any thread) to stop: trials not yet started are skipped.
    pub cancel: Option<&'a AtomicBool>,
}

/// Run one trial per pose, results in pose order.
///
/// # Errors
/// [`Error::Cancelled`] when `batch.cancel` was set before every trial had started.
pub fn run_trials<E: PhysicsEngine>(
    engine: &E,
    scene: &E::Scene,
    poses: &[Pose],
    batch: &TrialBatch<'_>,
) -> Result<Vec<TrialResult>> {
    let total = poses.len();
    let done = AtomicUsize::new(0);
    let cancelled = || batch.cancel.is_some_and(|c| c.load(Ordering::Relaxed));
    let run = || {
        poses
            .par_iter()
            .map(|pose| {
                if cancelled() {
                    return None;
                }
                let result = engine.run(scene, pose);
                let n = done.fetch_add(1, Ordering::Relaxed) + 1;
                if let Some(progress) = batch.progress {
                    progress(n, total);
                }
                Some(result)
            })
            .collect::<Option<Vec<_>>>()
    };
    let results = match batch.pool {
        Some(pool) => pool.install(run),
        None => run(),
    };
    results.ok_or_else(|| Error::Cancelled { done: done.load(Ordering::Relaxed), total })
}

#[cfg(test)]
mod tests {
    use super::*;
    use boxgrasp::input::Object;
    use boxgrasp::simulation::{Prepared, TrialSettings};

    /// An engine whose trial records the pose's x in its simulated time.
    struct Echo;

    impl PhysicsEngine for Echo {
        type Scene = ();

        fn prepare(
            &self,
            _: &Object,
            _: &boxgrasp::HandModel,
            _: &TrialSettings,
        ) -> Result<Prepared<()>> {
            Ok(Prepared { scene: (), warnings: Vec::new() })
        }

        fn run(&self, _: &(), object_from_hand: &Pose) -> TrialResult {
            TrialResult {
                early_contact: false,
                after_closing: None,
                invalid_reason: None,
                criteria: Vec::new(),
                simulated_s: object_from_hand.translation.x,
                time_step_s: 0.005,
                solver_iterations: 0,
                palm_motion: None,
                closed_hand: None,
            }
        }
    }

    fn poses(n: usize) -> Vec<Pose> {
        (0..n).map(|i| Pose::from_translation(boxgrasp::Vec3::X * i as f64)).collect()
    }

    #[test]
    fn results_come_in_pose_order_with_progress_to_the_total() {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
        let calls = AtomicUsize::new(0);
        let last = AtomicUsize::new(0);
        let progress = |done: usize, total: usize| {
            assert_eq!(total, 50);
            calls.fetch_add(1, Ordering::Relaxed);
            last.fetch_max(done, Ordering::Relaxed);
        };
        let batch = TrialBatch { pool: Some(&pool), progress: Some(&progress), cancel: None };
        let results = run_trials(&Echo, &(), &poses(50), &batch).unwrap();
        let times: Vec<f64> = results.iter().map(|r| r.simulated_s).collect();
        assert_eq!(times, (0..50).map(|i| i as f64).collect::<Vec<_>>());
        assert_eq!((calls.into_inner(), last.into_inner()), (50, 50));
    }

    #[test]
    fn a_cancelled_batch_is_an_error_naming_how_far_it_got() {
        let cancel = AtomicBool::new(false);
        let stop_at_10 = |done: usize, _: usize| {
            if done >= 10 {
                cancel.store(true, Ordering::Relaxed);
            }
        };
        let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
        let batch =
            TrialBatch { pool: Some(&pool), progress: Some(&stop_at_10), cancel: Some(&cancel) };
        let e = run_trials(&Echo, &(), &poses(100), &batch).unwrap_err();
        assert!(matches!(e, Error::Cancelled { done: 10, total: 100 }), "{e}");
        assert_eq!(e.to_string(), "cancelled after 10 of 100 trials");
    }
}
