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
    Io {
        /// The file as the user named it (`-` for stdin).
        path: PathBuf,
        /// What failed, from the operating system's error.
        message: String,
    },
    /// A file was read but its content is not valid for its format.
    #[error("{path}: {message}")]
    Format {
        /// The file as the user named it (`-` for stdin).
        path: PathBuf,
        /// What is wrong and where (line, element, byte), quoting at most a little content.
        message: String,
    },
    /// A file boxgrasp wrote and reads back (grasps, results) is not usable: another version, a
    /// corrupt value. The message names the file when it is known.
    #[error("{message}")]
    File {
        /// What is wrong, naming the file and the field.
        message: String,
    },
    /// The object is unusable (too few points, degenerate, wrong units...).
    #[error("{object}: {message}")]
    Object {
        /// The object's source: a path, `builtin:NAME`, `<points>` or `<mesh>`.
        object: String,
        /// What is wrong with it and what to pass instead (`--units`, `--up`...).
        message: String,
    },

    /// A sensor scene is unusable (no support plane, nothing on it, a bad camera pose...).
    #[error("{scene}: {message}")]
    Scene {
        /// The scene's cloud file as the user named it.
        scene: String,
        /// What is wrong with it and what to change.
        message: String,
    },

    // --- decomposition --------------------------------------------------------------------
    /// A parameter is outside its valid range.
    #[error("invalid parameter {name}: {message}")]
    Parameter {
        /// The parameter's name as the CLI flag or struct field spells it.
        name: &'static str,
        /// The value given and the range allowed.
        message: String,
    },

    // --- hand and planning ------------------------------------------------------------------
    /// A hand model is missing, unknown or malformed.
    #[error("hand {hand}: {message}")]
    Hand {
        /// The preset name or hand file path given.
        hand: String,
        /// What is missing or malformed (a TOML key, a frame name...).
        message: String,
    },
    /// Planning could not proceed.
    #[error("planning: {message}")]
    Planning {
        /// Why, and what to change.
        message: String,
    },

    // --- simulation -----------------------------------------------------------------------
    /// A simulation could not be set up or run.
    #[error("simulation: {message}")]
    Simulation {
        /// Why, and what to change.
        message: String,
    },
    /// A batch of trials was cancelled by its caller before it finished.
    #[error("cancelled after {done} of {total} trials")]
    Cancelled {
        /// Trials finished before the cancel was seen.
        done: usize,
        /// Trials the batch had.
        total: usize,
    },
}
