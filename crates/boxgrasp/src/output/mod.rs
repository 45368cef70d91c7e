//! Output files: written whole or not at all.

use std::path::Path;

use crate::error::{Error, Result};

/// Write `bytes` to `path` atomically: into a temporary file beside it, then renamed over it, so
/// that a reader never sees half a file and a failed write leaves nothing behind.
///
/// # Errors
/// The folder does not exist or is not writable.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    let io = |e: std::io::Error| Error::Io {
        path: path.to_path_buf(),
        message: format!("cannot write: {e}"),
    };
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let name = path.file_name().ok_or_else(|| Error::Io {
        path: path.to_path_buf(),
        message: "is not a file path".into(),
    })?;
    let tmp = dir.join(format!(".{}.tmp{}", name.to_string_lossy(), std::process::id()));
    std::fs::write(&tmp, bytes).map_err(io)?;
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        io(e)
    })
}

mod plan_file;

pub use plan_file::{BoxRecord, GraspRecord, HandRecord, ObjectRecord, PlanFile};
