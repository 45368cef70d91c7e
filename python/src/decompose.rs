//! `boxgrasp.decompose`: the object's boxes as numpy arrays, in grasp order, and each point's
//! box.

use boxgrasp::decomposition::{self, BoxOrder};
use numpy::ndarray::{Array1, Array2, Array3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyArray3};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::errors::OrPy;
use crate::object::Object;
use crate::params;

/// The boxes of a decomposition, in grasp order: box `k` is `object_from_box` with rotation
/// `rotations[k]` (columns: the box axes in the object frame) and translation `centers[k]`,
/// half sides `half_extents[k]`, metres.
#[pyclass(frozen, module = "boxgrasp")]
pub struct Decomposition {
    pub inner: boxgrasp::Decomposition,
    points: usize,
}

impl Decomposition {
    pub fn new(inner: boxgrasp::Decomposition, points: usize) -> Self {
        Self { inner, points }
    }
}

#[pymethods]
impl Decomposition {
    /// Box centres, (K, 3), metres.
    #[getter]
    fn centers<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat = self.inner.leaves.iter().flat_map(|b| b.oriented_box.center().to_array());
        Array2::from_shape_vec((self.inner.leaves.len(), 3), flat.collect())
            .expect("3 per box")
            .into_pyarray(py)
    }

    /// Box rotations, (K, 3, 3): column j of `rotations[k]` is box k's axis j.
    #[getter]
    fn rotations<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray3<f64>> {
        let flat = self.inner.leaves.iter().flat_map(|b| {
            let rows = b.oriented_box.world_from_box.to_rows4();
            [0, 1, 2].into_iter().flat_map(move |r| [rows[r][0], rows[r][1], rows[r][2]])
        });
        Array3::from_shape_vec((self.inner.leaves.len(), 3, 3), flat.collect())
            .expect("9 per box")
            .into_pyarray(py)
    }

    /// Half side lengths along the box axes, (K, 3), metres.
    #[getter]
    fn half_extents<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat = self.inner.leaves.iter().flat_map(|b| b.oriented_box.half_extents.to_array());
        Array2::from_shape_vec((self.inner.leaves.len(), 3), flat.collect())
            .expect("3 per box")
            .into_pyarray(py)
    }

    /// The box of each point, (N,) int64 indices into the boxes (-1 for a point in none).
    #[getter]
    fn labels<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<i64>> {
        let mut labels = vec![-1i64; self.points];
        for (k, leaf) in self.inner.leaves.iter().enumerate() {
            for &i in &leaf.point_indices {
                if let Some(label) = labels.get_mut(i as usize) {
                    *label = k as i64;
                }
            }
        }
        Array1::from_vec(labels).into_pyarray(py)
    }

    /// The boxes' node ids in the decomposition tree, (K,) (as `boxgrasp decompose` prints them
    /// and `plan(order=[...])` takes them).
    #[getter]
    fn node_ids<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        let ids: Vec<u64> = self.inner.leaves.iter().map(|b| b.node_id as u64).collect();
        Array1::from_vec(ids).into_pyarray(py)
    }

    fn __len__(&self) -> usize {
        self.inner.leaves.len()
    }

    fn __repr__(&self) -> String {
        format!("Decomposition({} boxes)", self.inner.leaves.len())
    }
}

/// Split the object into boxes (method.md section 3), ordered for grasping.
///
/// Keywords as the command line's flags: `fit` ("min-volume" or "pca"), `split_criterion`
/// ("volume" or "area"; `criterion` is its deprecated old name), `threshold`, `min_points`, `min_volume` (m^3), `max_depth`, `cut_cost`
/// ("relative" or "absolute"), and `order` ("outermost", "largest", "topmost", a point
/// (x, y, z) or a list of node ids).
#[pyfunction]
#[pyo3(signature = (obj, **params))]
pub fn decompose(
    py: Python<'_>,
    obj: &Object,
    params: Option<&Bound<'_, PyDict>>,
) -> PyResult<Decomposition> {
    let (decompose, order) = params::decompose_kwargs(params)?;
    let (order, ids) = match order {
        Some(v) => params::order(&v)?,
        None => (BoxOrder::Outermost, None),
    };
    let object = obj.inner.clone();
    let inner = py
        .detach(|| {
            let mut d = boxgrasp::decompose(&object.points, &decompose)?;
            let frame = (object.center(), object.up);
            decomposition::select_boxes(&mut d, order, ids.as_deref(), 1, frame)?;
            Ok::<_, boxgrasp::Error>(d)
        })
        .or_py()?;
    Ok(Decomposition::new(inner, obj.inner.points.len()))
}
