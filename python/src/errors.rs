//! Rust errors as Python exceptions, with the library's message unchanged: a file that cannot
//! be read is an `OSError` (`FileNotFoundError` when missing), a cancelled run a
//! `KeyboardInterrupt`, a failed simulation a `RuntimeError`, every other error (bad object,
//! parameter, hand) a `ValueError`.

use pyo3::PyErr;
use pyo3::exceptions::{
    PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyRuntimeError, PyValueError,
};

/// The Python exception for a library error.
pub fn to_py(error: boxgrasp::Error) -> PyErr {
    let message = error.to_string();
    match error {
        boxgrasp::Error::Io { path, .. } if !path.exists() => PyFileNotFoundError::new_err(message),
        boxgrasp::Error::Io { .. } => PyOSError::new_err(message),
        boxgrasp::Error::Cancelled { .. } => PyKeyboardInterrupt::new_err(message),
        boxgrasp::Error::Simulation { .. } => PyRuntimeError::new_err(message),
        _ => PyValueError::new_err(message),
    }
}

/// `?` on a library result inside a binding.
pub trait OrPy<T> {
    fn or_py(self) -> pyo3::PyResult<T>;
}

impl<T> OrPy<T> for boxgrasp::Result<T> {
    fn or_py(self) -> pyo3::PyResult<T> {
        self.map_err(to_py)
    }
}
