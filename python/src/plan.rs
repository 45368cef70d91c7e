//! `boxgrasp.plan`: hand poses as numpy arrays, and the plan file the command line writes.

use std::collections::BTreeMap;
use std::sync::Arc;

use boxgrasp::{HandModel, PlanParams};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::decompose::Decomposition;
use crate::errors::OrPy;
use crate::object::Object;
use crate::params;

/// Planned hand poses: pose `i` is `object_from_hand[i]` (`p_in_object = T @ p_in_hand`), on box
/// `box_ids[i]` of `decomposition`, moved `x_t[i]` metres along and turned `alpha_t[i]` radians
/// about the hand's x from the aligned pose.
#[pyclass(frozen, module = "boxgrasp")]
pub struct Plan {
    pub inner: boxgrasp::Plan,
    pub object: Arc<boxgrasp::Object>,
    pub hand: HandModel,
    pub params: PlanParams,
}

impl Plan {
    fn rows<'py, const N: usize>(
        &self,
        py: Python<'py>,
        row: impl Fn(&boxgrasp::Grasp) -> [f64; N],
    ) -> Bound<'py, PyArray2<f64>> {
        let flat: Vec<f64> = self.inner.grasps.iter().flat_map(row).collect();
        Array2::from_shape_vec((self.inner.grasps.len(), N), flat)
            .expect("N per pose")
            .into_pyarray(py)
    }

    fn column<'py>(
        &self,
        py: Python<'py>,
        value: impl Fn(&boxgrasp::Grasp) -> f64,
    ) -> Bound<'py, PyArray1<f64>> {
        Array1::from_iter(self.inner.grasps.iter().map(value)).into_pyarray(py)
    }
}

#[pymethods]
impl Plan {
    /// Hand poses as 4x4 homogeneous matrices, (M, 4, 4).
    #[getter]
    fn object_from_hand<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let flat = self
            .inner
            .grasps
            .iter()
            .flat_map(|g| g.object_from_hand.to_rows4().into_iter().flatten());
        Array3::from_shape_vec((self.inner.grasps.len(), 4, 4), flat.collect())
            .expect("16 per pose")
            .into_pyarray(py)
    }

    /// The poses' rotations as quaternions (x, y, z, w), (M, 4).
    #[getter]
    fn quat_xyzw<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.rows(py, |g| g.object_from_hand.quat_xyzw())
    }

    /// The poses' positions (the palm's origin in the object frame), (M, 3), metres.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        self.rows(py, |g| g.object_from_hand.translation.to_array())
    }

    /// The box each pose was planned on, (M,) int64 indices into `decomposition` (-1 for the
    /// surface baseline, which has no box).
    #[getter]
    fn box_ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let ids = self.inner.grasps.iter().map(|g| g.box_id.map_or(-1, |b| b as i64));
        Array1::from_iter(ids).into_pyarray(py)
    }

    /// Translation along the hand's x from the aligned pose, (M,), metres.
    #[getter]
    fn x_t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |g| g.x_t_m)
    }

    /// Rotation about the hand's x from the aligned pose, (M,), radians.
    #[getter]
    fn alpha_t<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.column(py, |g| g.alpha_t_rad)
    }

    /// Rejected or missing poses by reason (`object_contact`, `support_plane`,
    /// `no_collision_free_range`, `tries_exhausted`, `too_few_boxes`).
    #[getter]
    fn rejections(&self) -> BTreeMap<String, u64> {
        self.inner.rejections.clone()
    }

    /// How many poses were asked for.
    #[getter]
    fn poses_wanted(&self) -> usize {
        self.inner.poses_wanted
    }

    /// `"mvbb"` (the paper's method) or `"surface"` (its baseline).
    #[getter]
    fn method(&self) -> &'static str {
        self.inner.method.as_str()
    }

    /// The hand's name.
    #[getter]
    fn hand(&self) -> String {
        self.hand.name.clone()
    }

    /// The boxes, in the order they were offered to the hand.
    #[getter]
    fn decomposition(&self) -> Decomposition {
        Decomposition::new(self.inner.decomposition.clone(), self.object.points.len())
    }

    /// The plan as the JSON file `boxgrasp plan --out` writes (readable by `boxgrasp simulate
    /// --grasps`).
    fn to_json(&self) -> PyResult<String> {
        let file =
            boxgrasp::output::PlanFile::of(&self.object, &self.hand, &self.params, &self.inner);
        serde_json::to_string_pretty(&file)
            .map(|json| json + "\n")
            .map_err(|e| pyo3::exceptions::PyRuntimeError::new_err(e.to_string()))
    }

    fn __len__(&self) -> usize {
        self.inner.grasps.len()
    }

    fn __repr__(&self) -> String {
        format!(
            "Plan({} of {} poses, {}, hand {:?})",
            self.inner.grasps.len(),
            self.inner.poses_wanted,
            self.inner.method.as_str(),
            self.hand.name
        )
    }
}

/// Plan grasps of `obj` with a hand (a built-in name, see `hands()`, or a hand TOML file).
///
/// Keywords as the command line's flags: `method` ("mvbb" or "surface"), `boxes`, `per_box`,
/// `standoff` (metres), `order` (as `decompose`'s), and the decomposition's keywords. The same
/// object, hand, seed and keywords give the same poses as `boxgrasp plan`.
#[pyfunction]
#[pyo3(signature = (obj, hand="softhand-paper", seed=0, **params))]
pub fn plan(
    py: Python<'_>,
    obj: &Object,
    hand: &str,
    seed: u64,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<Plan> {
    let params = params::plan_params(seed, params)?;
    let object = obj.inner.clone();
    let hand = py.detach(|| boxgrasp::load_hand(hand)).or_py()?;
    let inner = py.detach(|| boxgrasp::plan(&object, &hand, &params)).or_py()?;
    Ok(Plan { inner, object, hand, params })
}
