//! `import boxgrasp`: the planner from Python, numpy in and numpy out.
//!
//! Every call copies its input arrays once into Rust (under the GIL), then releases the GIL for
//! the work; results are numpy arrays that take over Rust's buffers without a copy. A Rust
//! error becomes a Python exception with the same message (see [`errors`]).

mod arrays;
mod decompose;
mod errors;
mod object;
mod params;
mod plan;
mod simulate;

use pyo3::prelude::*;

/// The built-in hand presets, by name (`plan(obj, hand=NAME)`).
#[pyfunction]
fn hands() -> Vec<&'static str> {
    boxgrasp::hand::PRESET_NAMES.to_vec()
}

/// The names of the built-in objects (`load("builtin:NAME")`).
#[pyfunction]
fn builtins() -> Vec<&'static str> {
    boxgrasp::input::BUILTINS.iter().map(|b| b.0).collect()
}

/// The module `boxgrasp`.
#[pymodule(name = "boxgrasp")]
fn boxgrasp_module(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add_function(wrap_pyfunction!(hands, m)?)?;
    m.add_function(wrap_pyfunction!(builtins, m)?)?;
    m.add_function(wrap_pyfunction!(object::load, m)?)?;
    m.add_function(wrap_pyfunction!(decompose::decompose, m)?)?;
    m.add_function(wrap_pyfunction!(plan::plan, m)?)?;
    m.add_function(wrap_pyfunction!(simulate::simulate, m)?)?;
    m.add_class::<object::Object>()?;
    m.add_class::<decompose::Decomposition>()?;
    m.add_class::<plan::Plan>()?;
    m.add_class::<simulate::Simulation>()?;
    Ok(())
}
