//! `boxgrasp.Object` and `boxgrasp.load`: an object read from a file, or made from numpy arrays
//! with the file readers' cleaning and checks (the library's `Object::from_points`).

use std::sync::Arc;

use boxgrasp::input::{LoadOptions, Loaded, Units, UpAxis};
use numpy::{IntoPyArray, PyArray1, PyArray2};
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;

use crate::arrays;
use crate::errors::OrPy;

/// An object in metres: its points, its mesh when it has one, its up direction and support.
#[pyclass(frozen, module = "boxgrasp")]
pub struct Object {
    pub inner: Arc<boxgrasp::Object>,
    warnings: Vec<String>,
}

impl Object {
    fn of(loaded: Loaded) -> Self {
        Self { inner: Arc::new(loaded.object), warnings: loaded.warnings }
    }
}

/// `up`: `None` finds the resting pose (as `--up auto`), a name (`"z"`, `"-y"`, `"auto"`), or a
/// direction `(x, y, z)`.
fn up_axis(up: Option<&Bound<'_, PyAny>>) -> PyResult<UpAxis> {
    let Some(up) = up.filter(|u| !u.is_none()) else { return Ok(UpAxis::Auto) };
    if let Ok(name) = up.extract::<String>() {
        return name.parse().map_err(PyValueError::new_err);
    }
    let [x, y, z] = up.extract::<[f64; 3]>().map_err(|_| {
        PyTypeError::new_err(format!(
            "up must be None, an axis name like \"-y\" or (x, y, z), not {up}"
        ))
    })?;
    let direction = boxgrasp::Vec3::new(x, y, z);
    if !(direction.is_finite() && direction.length() > 1e-9) {
        return Err(PyValueError::new_err(format!("up={up}: give a finite, non-zero direction")));
    }
    Ok(UpAxis::Given(direction.normalize()))
}

/// `units`: `"m"`, `"mm"`, or `None` (guessed from the size, as files without units are).
fn units(units: Option<&str>) -> PyResult<Option<Units>> {
    match units {
        None => Ok(None),
        Some("m") => Ok(Some(Units::Metres)),
        Some("mm") => Ok(Some(Units::Millimetres)),
        Some(other) => Err(PyValueError::new_err(format!(
            "units={other:?}: give \"m\", \"mm\" or None (guess from the size)"
        ))),
    }
}

fn options(up: Option<&Bound<'_, PyAny>>, unit: Option<&str>) -> PyResult<LoadOptions> {
    Ok(LoadOptions { up: up_axis(up)?, units: units(unit)?, ..LoadOptions::default() })
}

#[pymethods]
impl Object {
    /// An object from an (N, 3) float32 or float64 array of points (metres unless `units`).
    ///
    /// `up=None` finds the pose the object rests in (as `--up auto`); NaN or infinite rows raise
    /// ValueError unless `drop_non_finite=True`, which drops them as the file readers do (and says
    /// so in `warnings`).
    #[staticmethod]
    #[pyo3(signature = (points, up=None, units="m", drop_non_finite=false))]
    fn from_points(
        py: Python<'_>,
        points: &Bound<'_, PyAny>,
        up: Option<&Bound<'_, PyAny>>,
        units: Option<&str>,
        drop_non_finite: bool,
    ) -> PyResult<Self> {
        let options = options(up, units)?;
        let points = arrays::points(points, "points", drop_non_finite)?;
        let loaded = py.detach(|| boxgrasp::Object::from_points(points, &options)).or_py()?;
        Ok(Self::of(loaded))
    }

    /// An object from a triangle mesh: (N, 3) float vertices and (M, 3) integer triangles (for
    /// example trimesh's `mesh.vertices, mesh.faces`). A mesh lets `simulate` weigh the object
    /// and build its body from the mesh.
    #[staticmethod]
    #[pyo3(signature = (vertices, triangles, up=None, units="m", drop_non_finite=false))]
    fn from_mesh(
        py: Python<'_>,
        vertices: &Bound<'_, PyAny>,
        triangles: &Bound<'_, PyAny>,
        up: Option<&Bound<'_, PyAny>>,
        units: Option<&str>,
        drop_non_finite: bool,
    ) -> PyResult<Self> {
        let options = options(up, units)?;
        let vertices = arrays::points(vertices, "vertices", drop_non_finite)?;
        let triangles = arrays::triangles(triangles)?;
        let loaded =
            py.detach(|| boxgrasp::Object::from_mesh(vertices, triangles, &options)).or_py()?;
        Ok(Self::of(loaded))
    }

    /// The points, metres, object frame: a new (N, 3) float64 array.
    #[getter]
    fn points<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let flat: Vec<f64> = self.inner.points.iter().flat_map(|p| p.to_array()).collect();
        let n = self.inner.points.len();
        numpy::ndarray::Array2::from_shape_vec((n, 3), flat)
            .expect("3 values per point")
            .into_pyarray(py)
    }

    /// The mesh's triangles, (M, 3) uint32 indices into `points`, or None for a point cloud.
    #[getter]
    fn triangles<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray2<u32>>> {
        let mesh = self.inner.mesh.as_ref()?;
        let flat: Vec<u32> = mesh.triangles.iter().flatten().copied().collect();
        let array = numpy::ndarray::Array2::from_shape_vec((mesh.triangles.len(), 3), flat);
        Some(array.expect("3 corners per triangle").into_pyarray(py))
    }

    /// The unit up direction (away from the support), object frame.
    #[getter]
    fn up<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.up.to_array().to_vec().into_pyarray(py)
    }

    /// Height of the support plane along `up`, metres.
    #[getter]
    fn support_height_m(&self) -> f64 {
        self.inner.support_height_m
    }

    /// Where the object came from: a path, `builtin:NAME`, `<points>` or `<mesh>`.
    #[getter]
    fn source(&self) -> &str {
        &self.inner.source
    }

    /// What the reader noticed: units guessed, points dropped, how the up direction was found.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    /// The fingerprint written in output files, so that grasps are never applied to another
    /// object.
    #[getter]
    fn fingerprint(&self) -> String {
        self.inner.fingerprint()
    }

    fn __len__(&self) -> usize {
        self.inner.points.len()
    }

    fn __repr__(&self) -> String {
        let mesh = match &self.inner.mesh {
            Some(m) => format!(", {} triangles", m.triangles.len()),
            None => String::new(),
        };
        format!("Object({:?}, {} points{mesh})", self.inner.source, self.inner.points.len())
    }
}

/// Read an object file (.ply .pcd .stl .obj .xyz .shl) or a built-in (`"builtin:mug"`), as the
/// command line does: `up=None` finds the resting pose, `units=None` guesses from the size.
#[pyfunction]
#[pyo3(signature = (path, up=None, units=None, sample=None, seed=0))]
pub fn load(
    py: Python<'_>,
    path: std::path::PathBuf,
    up: Option<&Bound<'_, PyAny>>,
    units: Option<&str>,
    sample: Option<usize>,
    seed: u64,
) -> PyResult<Object> {
    let options = LoadOptions { sample_points: sample, seed, ..options(up, units)? };
    let source = path.to_string_lossy().into_owned();
    let loaded = py.detach(|| boxgrasp::input::load(&source, &options)).or_py()?;
    Ok(Object::of(loaded))
}
