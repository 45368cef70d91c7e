//! The library's one error type. Every message says what is wrong and what to do about it.

use std::path::PathBuf;

/// Result with the library's [`Error`].
pub type Result<T, E = Error> = std::result::Result<T, E>;

/// Everything that can go wrong in boxgrasp, with the context a user needs to fix it.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    // --- input: files and objects -------------------------------------------------------
    /// A file could not be opened or read.
    #[error("{path}: {message}")]
    Io { path: PathBuf, message: String },
    /// A file was read but its content is not valid for its format.
    #[error("{path}: {message}")]
    Format { path: PathBuf, message: String },
    /// A file boxgrasp wrote and reads back (grasps, results) is not usable: another version, a
    /// corrupt value. The message names the file when it is known.
    #[error("{message}")]
    File { message: String },
    /// The object is unusable (too few points, degenerate, wrong units...).
    #[error("{object}: {message}")]
    Object { object: String, message: String },

    /// A sensor scene is unusable (no support plane, nothing on it, a bad camera pose...).
    #[error("{scene}: {message}")]
    Scene { scene: String, message: String },

    // --- decomposition --------------------------------------------------------------------
    /// A parameter is outside its valid range.
    #[error("invalid parameter {name}: {message}")]
    Parameter { name: &'static str, message: String },

    // --- hand and planning ------------------------------------------------------------------
    /// A hand model is missing, unknown or malformed.
    #[error("hand {hand}: {message}")]
    Hand { hand: String, message: String },
    /// Planning could not proceed.
    #[error("planning: {message}")]
    Planning { message: String },

    // --- simulation -----------------------------------------------------------------------
    /// A simulation could not be set up or run.
    #[error("simulation: {message}")]
    Simulation { message: String },
    /// A batch of trials was cancelled by its caller before it finished.
    #[error("cancelled after {done} of {total} trials")]
    Cancelled { done: usize, total: usize },
}
