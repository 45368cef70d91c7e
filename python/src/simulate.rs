//! `boxgrasp.simulate`: the physics trial at every pose of a plan (boxgrasp-sim, rapier3d), in
//! parallel with the GIL released; Ctrl-C (or an exception from `progress`) stops it.

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::Duration;

use boxgrasp::simulation::{
    BodyKind, Outcome, SuccessCriterion, Tally, TrialResult, TrialSettings,
};
use boxgrasp_sim::TrialBatch;
use numpy::ndarray::Array1;
use numpy::{IntoPyArray, PyArray1};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

use crate::errors::OrPy;
use crate::object::Object;
use crate::plan::Plan;

/// The trials of a plan, one per pose in the plan's order.
#[pyclass(frozen, module = "boxgrasp")]
pub struct Simulation {
    results: Vec<TrialResult>,
    criteria: Vec<SuccessCriterion>,
    body: BodyKind,
    mass_kg: f64,
    warnings: Vec<String>,
}

fn criterion(name: &str) -> PyResult<SuccessCriterion> {
    SuccessCriterion::parse(name).map(|(c, _)| c).or_py()
}

/// `criteria`: `"all"`, a comma-separated string, or a list of names.
#[derive(FromPyObject)]
pub enum Names {
    One(String),
    Many(Vec<String>),
}

/// The criteria of `names` (authors, release, lift, all), each once, in the order given.
fn criteria(names: &Names) -> PyResult<Vec<SuccessCriterion>> {
    let names: Vec<&str> = match names {
        Names::One(text) => text.split(',').collect(),
        Names::Many(list) => list.iter().map(String::as_str).collect(),
    };
    let mut out = Vec::new();
    for name in names {
        let found = match name.trim() {
            "all" => SuccessCriterion::ALL.to_vec(),
            other => vec![criterion(other)?],
        };
        for c in found {
            if !out.contains(&c) {
                out.push(c);
            }
        }
    }
    if out.is_empty() {
        return Err(PyValueError::new_err("criteria: give authors, release, lift or all"));
    }
    Ok(out)
}

#[pymethods]
impl Simulation {
    /// The criteria judged, in the order asked.
    #[getter]
    fn criteria(&self) -> Vec<&'static str> {
        self.criteria.iter().map(|c| c.name()).collect()
    }

    /// Per trial, whether `criterion` held the object, (M,) bool.
    fn success<'py>(
        &self,
        py: Python<'py>,
        criterion: &str,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let c = self.judged(criterion)?;
        let held =
            self.results.iter().map(|r| r.get(c).is_some_and(|x| x.outcome == Outcome::Success));
        Ok(Array1::from_iter(held).into_pyarray(py))
    }

    /// Per trial, the outcome of `criterion`: "success", "failure" or "invalid" (the simulation
    /// itself went wrong).
    fn outcomes(&self, criterion: &str) -> PyResult<Vec<&'static str>> {
        let c = self.judged(criterion)?;
        let name = |o: Outcome| match o {
            Outcome::Success => "success",
            Outcome::Failure => "failure",
            Outcome::Invalid => "invalid",
        };
        Ok(self.results.iter().map(|r| r.get(c).map_or("invalid", |x| name(x.outcome))).collect())
    }

    /// Successes over all trials (invalid ones included in the count) for `criterion`.
    fn success_rate(&self, criterion: &str) -> PyResult<f64> {
        Ok(Tally::of(&self.results, self.judged(criterion)?).success_rate())
    }

    /// Every trial in full, as the `trials` of `boxgrasp simulate --out` (a list of dicts).
    fn trials<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let json = serde_json::to_string(&self.results)
            .map_err(|e| PyRuntimeError::new_err(e.to_string()))?;
        py.import("json")?.call_method1("loads", (json,))
    }

    /// The object's body in the trial: "mesh" or "hulls".
    #[getter]
    fn body(&self) -> &'static str {
        self.body.name()
    }

    /// The object's mass in the trial, kg.
    #[getter]
    fn object_mass_kg(&self) -> f64 {
        self.mass_kg
    }

    /// What the scene's preparation noticed (for example a mesh that is not closed).
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    fn __len__(&self) -> usize {
        self.results.len()
    }

    fn __repr__(&self) -> String {
        let rates: Vec<String> = self
            .criteria
            .iter()
            .map(|&c| {
                format!("{} {:.1}%", c.name(), 100.0 * Tally::of(&self.results, c).success_rate())
            })
            .collect();
        format!("Simulation({} trials: {})", self.results.len(), rates.join(", "))
    }
}

impl Simulation {
    fn judged(&self, name: &str) -> PyResult<SuccessCriterion> {
        let c = criterion(name)?;
        if !self.criteria.contains(&c) {
            return Err(PyValueError::new_err(format!(
                "{name}: not judged in this simulation (it judged {})",
                self.criteria.iter().map(|c| c.name()).collect::<Vec<_>>().join(", ")
            )));
        }
        Ok(c)
    }
}

/// Simulate the hand closing at every pose of `plan` on `obj` (method.md section 8).
///
/// `criteria`: "all" or some of "authors", "release", "lift"; `body`: "mesh" or "hulls" (default:
/// the mesh when the object has one); `mass` in kg (default: from its volume); `threads`
/// (default: one per core); `progress(done, total)` is called about every 50 ms. Ctrl-C stops
/// the trials and raises KeyboardInterrupt.
#[pyfunction]
#[pyo3(signature = (obj, plan, criteria=Names::One("all".to_string()), body=None, mass=None, threads=None, progress=None))]
#[allow(clippy::too_many_arguments)]
pub fn simulate(
    py: Python<'_>,
    obj: &Object,
    plan: &Plan,
    criteria: Names,
    body: Option<&str>,
    mass: Option<f64>,
    threads: Option<usize>,
    progress: Option<Py<PyAny>>,
) -> PyResult<Simulation> {
    boxgrasp::output::ObjectRecord::of(&plan.object)
        .check_same_object(&obj.inner, "the plan")
        .or_py()?;
    let criteria = self::criteria(&criteria)?;
    let body = match body {
        None => None,
        Some("mesh") => Some(BodyKind::Mesh),
        Some("hulls") => Some(BodyKind::Hulls),
        Some(other) => {
            return Err(PyValueError::new_err(format!(
                "body={other:?}: give \"mesh\" or \"hulls\""
            )));
        }
    };
    let pool = match threads {
        Some(0) => return Err(PyValueError::new_err("threads=0: give at least 1")),
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| PyRuntimeError::new_err(e.to_string()))?,
        ),
        None => None,
    };
    let settings = TrialSettings {
        criteria: criteria.clone(),
        object_mass_kg: mass,
        body,
        decompose: plan.params.decompose.clone(),
        ..TrialSettings::default()
    };
    let poses: Vec<_> = plan.inner.grasps.iter().map(|g| g.object_from_hand).collect();
    let (object, hand) = (obj.inner.clone(), plan.hand.clone());
    let cancel = AtomicBool::new(false);
    let done = AtomicUsize::new(0);
    let record = |n: usize, _total: usize| {
        done.fetch_max(n, Ordering::Relaxed);
    };
    let batch = TrialBatch { pool: pool.as_ref(), progress: Some(&record), cancel: Some(&cancel) };
    let (outcome, interrupted) = py.detach(|| {
        std::thread::scope(|scope| {
            let run = || boxgrasp_sim::simulate(&object, &hand, &poses, &settings, &batch);
            let worker = scope.spawn(run);
            // Signals reach only the main thread: it waits here, checking them.
            let mut interrupted = None;
            while !worker.is_finished() {
                std::thread::sleep(Duration::from_millis(50));
                if interrupted.is_some() {
                    continue;
                }
                let checked = Python::attach(|py| {
                    py.check_signals()?;
                    if let Some(callback) = &progress {
                        callback.call1(py, (done.load(Ordering::Relaxed), poses.len()))?;
                    }
                    Ok::<_, PyErr>(())
                });
                if let Err(e) = checked {
                    cancel.store(true, Ordering::Relaxed);
                    interrupted = Some(e);
                }
            }
            (worker.join(), interrupted)
        })
    });
    if let Some(e) = interrupted {
        return Err(e);
    }
    let simulation = outcome
        .map_err(|_| PyRuntimeError::new_err("the simulation panicked (a bug: please report it)"))?
        .or_py()?;
    Ok(Simulation {
        results: simulation.results,
        criteria,
        body: simulation.scene.object.kind,
        mass_kg: simulation.scene.object.mass_kg,
        warnings: simulation.warnings,
    })
}
