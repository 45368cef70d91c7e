//! Reading objects: file formats (each into plain records), built-in objects made in code, and
//! the one place that turns records into a clean, metric [`Object`].

mod object;

pub use object::{Object, TriMesh, Units};

use crate::error::{Error, Result};
use crate::math::Vec3;

/// The object's up direction, given or found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum UpAxis {
    /// A given unit direction in the file's frame.
    Given(Vec3),
    /// Find the resting pose: the most stable convex-hull facet (method.md section 1).
    Auto,
}

/// How to turn a file (or `builtin:NAME`) into an [`Object`].
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// `None`: guess from the object's size (and say so in a warning).
    pub units: Option<Units>,
    pub up: UpAxis,
    /// For a mesh: replace the vertices by this many area-weighted surface samples.
    pub sample_points: Option<usize>,
    /// Seed of every random choice while loading.
    pub seed: u64,
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self { units: None, up: UpAxis::Given(Vec3::Z), sample_points: None, seed: 0 }
    }
}

/// An object and what the user should know about how it was read.
#[derive(Clone, Debug)]
pub struct Loaded {
    pub object: Object,
    /// Human-readable notes: units guessed, points dropped...
    pub warnings: Vec<String>,
}

/// Read `source` (a file path, or `builtin:NAME`) into a clean, metric object.
///
/// PLACEHOLDER (issue 2 replaces the body).
///
/// # Errors
/// A missing, empty, truncated or malformed file; an unusable object.
pub fn load(source: &str, _options: &LoadOptions) -> Result<Loaded> {
    Err(Error::Object { object: source.to_string(), message: "readers are not built yet".into() })
}
