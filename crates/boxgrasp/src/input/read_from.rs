//! What an object was read from, kept on the [`Loaded`](crate::input::Loaded) record so a user
//! (or the CLI's `info`) can say which reader made it.

use crate::input::Format;

/// What [`load`](crate::input::load) or an in-memory constructor read an object from.
///
/// ```
/// use boxgrasp::input::{Format, LoadOptions, ReadFrom, load};
/// let mug = load("builtin:mug", &LoadOptions::default())?;
/// assert_eq!(mug.read_from, ReadFrom::Builtin);
/// assert_eq!(ReadFrom::File(Format::Ply).name(), "ply");
/// # Ok::<(), boxgrasp::Error>(())
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ReadFrom {
    /// A file, or stdin, in this format (given, by extension, or told by content).
    File(Format),
    /// A built-in object made in code (`builtin:NAME`).
    Builtin,
    /// Points in memory ([`Object::from_points`](crate::input::Object::from_points)).
    Points,
    /// A mesh in memory ([`Object::from_mesh`](crate::input::Object::from_mesh)).
    Mesh,
}

impl ReadFrom {
    /// A short lowercase name: the format's extension (`ply`, `pcd`, `stl`, `obj`, `xyz`,
    /// `shl`), or `builtin`, `points`, `mesh`.
    pub fn name(self) -> &'static str {
        match self {
            ReadFrom::File(format) => format.name(),
            ReadFrom::Builtin => "builtin",
            ReadFrom::Points => "points",
            ReadFrom::Mesh => "mesh",
        }
    }
}

impl std::fmt::Display for ReadFrom {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}
