//! The render crate's one error type. Every message says what is wrong and what to do.

use std::path::PathBuf;

/// Result with the render crate's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// What can go wrong while drawing or writing a figure or a scene.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// The output path's extension names no format this crate writes.
    #[error("{path}: unknown output format; {expected}")]
    UnknownFormat {
        /// The output path as given.
        path: PathBuf,
        /// The extensions that are written, for the message.
        expected: &'static str,
    },
    /// The inputs do not fit together (a grasps file for another object, results for poses
    /// that are not in the grasps file, no data to draw...).
    #[error("{message}")]
    Input {
        /// Which inputs disagree, and how.
        message: String,
    },
    /// The drawing library failed (a bug or an impossible size).
    #[error("drawing failed: {message}")]
    Draw {
        /// The drawing library's error.
        message: String,
    },
    /// Writing the output file failed (nothing was left behind).
    #[error(transparent)]
    Output(#[from] boxgrasp::Error),
}

/// Turn a drawing library error into [`Error::Draw`].
pub(crate) fn draw_error<E: std::fmt::Display>(error: E) -> Error {
    Error::Draw { message: error.to_string() }
}
