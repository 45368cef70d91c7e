//! The keyword arguments of `decompose` and `plan`: the command line's flags, with `_` for `-`
//! (`per_box=40` is `--per-box 40`), SI units (`standoff` in metres, `min_volume` in m^3).

use boxgrasp::decomposition::{BoxOrder, DecomposeParams};
use boxgrasp::planning::PlanParams;
use pyo3::exceptions::{PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;

/// The keywords of the decomposition (`decompose` and `plan` take them).
/// `criterion` is the old name of `split_criterion` (kept, with a `DeprecationWarning`).
pub const DECOMPOSE_KEYWORDS: [&str; 8] = [
    "fit",
    "split_criterion",
    "criterion",
    "threshold",
    "min_points",
    "min_volume",
    "max_depth",
    "cut_cost",
];
/// The keywords of `plan` beyond the decomposition's.
pub const PLAN_KEYWORDS: [&str; 5] = ["method", "boxes", "per_box", "standoff", "order"];

/// A value given as a name (`fit="min-volume"`, or `"min_volume"`), read as the library's
/// serde name of the enum.
fn named<T: serde::de::DeserializeOwned>(key: &str, value: &Bound<'_, PyAny>) -> PyResult<T> {
    let name: String = value.extract().map_err(|_| {
        PyTypeError::new_err(format!("{key} must be a string, not {}", value.get_type()))
    })?;
    serde_json::from_value(serde_json::Value::String(name.replace('_', "-")))
        .map_err(|e| PyValueError::new_err(format!("{key}={name:?}: {e}")))
}

/// A number keyword; the message names the kind of number wanted.
fn number<'a, 'py, T: FromPyObject<'a, 'py>>(
    key: &str,
    value: &'a Bound<'py, PyAny>,
) -> PyResult<T> {
    value.extract().map_err(|_| {
        PyTypeError::new_err(format!(
            "{key} must be {}, not {value}",
            match std::any::type_name::<T>() {
                "f64" => "a number",
                _ => "a non-negative integer",
            }
        ))
    })
}

/// Refuse a keyword not in `known` (the message lists them).
fn check_keywords(
    function: &str,
    kwargs: Option<&Bound<'_, PyDict>>,
    known: &[&str],
) -> PyResult<()> {
    let Some(kwargs) = kwargs else { return Ok(()) };
    for key in kwargs.keys() {
        let key: String = key.extract()?;
        if !known.contains(&key.as_str()) {
            return Err(PyTypeError::new_err(format!(
                "{function}() got an unexpected keyword argument '{key}'; it takes {}",
                known.join(", ")
            )));
        }
    }
    Ok(())
}

fn get<'py>(kwargs: Option<&Bound<'py, PyDict>>, key: &str) -> PyResult<Option<Bound<'py, PyAny>>> {
    match kwargs {
        Some(kwargs) => Ok(kwargs.get_item(key)?.filter(|v| !v.is_none())),
        None => Ok(None),
    }
}

/// The decomposition parameters of `kwargs` over the library's defaults (validated by the
/// library when used).
fn decompose_params(kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<DecomposeParams> {
    let mut p = DecomposeParams::default();
    if let Some(v) = get(kwargs, "fit")? {
        p.fit = named("fit", &v)?;
    }
    match (get(kwargs, "split_criterion")?, get(kwargs, "criterion")?) {
        (Some(_), Some(_)) => {
            return Err(PyTypeError::new_err(
                "split_criterion and criterion are one keyword (criterion is its old name): give \
                 split_criterion only",
            ));
        }
        (Some(v), None) => p.criterion = named("split_criterion", &v)?,
        (None, Some(v)) => {
            let py = v.py();
            let warning = py.get_type::<pyo3::exceptions::PyDeprecationWarning>();
            PyErr::warn(
                py,
                &warning,
                c"criterion= is now split_criterion= (as the command line's --split-criterion)",
                2,
            )?;
            p.criterion = named("criterion", &v)?;
        }
        (None, None) => {}
    }
    if let Some(v) = get(kwargs, "threshold")? {
        p.threshold = number("threshold", &v)?;
    }
    if let Some(v) = get(kwargs, "min_points")? {
        p.min_points = number("min_points", &v)?;
    }
    if let Some(v) = get(kwargs, "min_volume")? {
        p.min_volume_m3 = number("min_volume", &v)?;
    }
    if let Some(v) = get(kwargs, "max_depth")? {
        p.max_depth = Some(number("max_depth", &v)?);
    }
    if let Some(v) = get(kwargs, "cut_cost")? {
        p.cut_cost = named("cut_cost", &v)?;
    }
    Ok(p)
}

/// `order`: `"outermost"`, `"largest"`, `"topmost"`, a point `(x, y, z)` (closest box first),
/// or a list of box node ids (those boxes, in that order).
pub fn order(value: &Bound<'_, PyAny>) -> PyResult<(BoxOrder, Option<Vec<usize>>)> {
    if let Ok(name) = value.extract::<String>() {
        return match name.as_str() {
            "outermost" | "largest" | "topmost" => Ok((named("order", value)?, None)),
            _ => Err(PyValueError::new_err(format!(
                "order={name:?}: give \"outermost\", \"largest\", \"topmost\", a point (x, y, z) \
                 or a list of box node ids"
            ))),
        };
    }
    if let Ok(ids) = value.extract::<Vec<usize>>() {
        return Ok((BoxOrder::Outermost, Some(ids)));
    }
    if let Ok([x, y, z]) = value.extract::<[f64; 3]>()
        && [x, y, z].iter().all(|v| v.is_finite())
    {
        return Ok((BoxOrder::ClosestTo(boxgrasp::Vec3::new(x, y, z)), None));
    }
    Err(PyValueError::new_err(format!(
        "order={value}: give \"outermost\", \"largest\", \"topmost\", a finite point (x, y, z) or \
         a list of box node ids"
    )))
}

/// `decompose`'s keywords: the decomposition and the box order.
pub fn decompose_kwargs<'py>(
    kwargs: Option<&Bound<'py, PyDict>>,
) -> PyResult<(DecomposeParams, Option<Bound<'py, PyAny>>)> {
    let known: Vec<&str> = DECOMPOSE_KEYWORDS.iter().copied().chain(["order"]).collect();
    check_keywords("decompose", kwargs, &known)?;
    Ok((decompose_params(kwargs)?, get(kwargs, "order")?))
}

/// `plan`'s keywords over [`PlanParams::default`], with `seed`.
pub fn plan_params(seed: u64, kwargs: Option<&Bound<'_, PyDict>>) -> PyResult<PlanParams> {
    let known: Vec<&str> = DECOMPOSE_KEYWORDS.iter().chain(&PLAN_KEYWORDS).copied().collect();
    check_keywords("plan", kwargs, &known)?;
    let mut p = PlanParams { seed, decompose: decompose_params(kwargs)?, ..PlanParams::default() };
    if let Some(v) = get(kwargs, "method")? {
        p.method = named("method", &v)?;
    }
    if let Some(v) = get(kwargs, "boxes")? {
        p.boxes = number("boxes", &v)?;
    }
    if let Some(v) = get(kwargs, "per_box")? {
        p.per_box = number("per_box", &v)?;
    }
    if let Some(v) = get(kwargs, "standoff")? {
        p.standoff_m = Some(number("standoff", &v)?);
    }
    if let Some(v) = get(kwargs, "order")? {
        (p.order, p.box_selection) = order(&v)?;
    }
    Ok(p)
}
