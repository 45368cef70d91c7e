//! The `.shl` text format of the paper's own object files: a first line with the point count,
//! then one `x y z` per line, in metres.

use std::path::Path;

use crate::input::records::{self, FormatError, Limits, ReadResult, Records};
use crate::input::{Units, xyz};

/// Read a `.shl` file.
///
/// # Errors
/// A missing or empty file, a bad count line, a count that does not match the points.
pub fn read_path(path: &Path) -> crate::Result<Records> {
    records::read_path_with(path, &Limits::default(), read_bytes_with)
}

/// Parse `.shl` bytes.
///
/// # Errors
/// See [`read_str`].
pub fn read_bytes(bytes: &[u8]) -> ReadResult {
    read_bytes_with(bytes, &Limits::default())
}

/// Parse `.shl` bytes within `limits`.
///
/// # Errors
/// See [`read_str_with`].
pub fn read_bytes_with(bytes: &[u8], limits: &Limits) -> ReadResult {
    read_str_with(records::as_text(bytes)?, limits)
}

/// Parse `.shl` text.
///
/// # Errors
/// A first line that is not a count, a line without three numbers, or a count that does not
/// match the number of point lines.
///
/// ```
/// let r = boxgrasp::input::shl::read_str("2\n0.1 0.2 0.3\n0.4 0.5 0.6\n").unwrap();
/// assert_eq!(r.positions.len(), 2);
/// assert_eq!(r.units, Some(boxgrasp::input::Units::Metres));
/// ```
pub fn read_str(text: &str) -> ReadResult {
    read_str_with(text, &Limits::default())
}

/// Parse `.shl` text within `limits`.
///
/// # Errors
/// As [`read_str`], and a count or a number of point lines over the limit, a line longer
/// than the limit.
pub fn read_str_with(text: &str, limits: &Limits) -> ReadResult {
    for (index, line) in text.lines().enumerate() {
        limits.check_line(line.len(), index + 1)?;
    }
    let mut lines = text.lines().enumerate().filter(|(_, l)| !l.trim().is_empty());
    let (count_index, count_line) =
        lines.next().ok_or_else(|| FormatError::new("no content: expected a point count"))?;
    let count: u64 = count_line.trim().parse().map_err(|_| {
        FormatError::at_line(
            count_index + 1,
            format!("expected the point count, found `{}`", records::quote(count_line.trim())),
        )
    })?;
    limits.check_points(count, "points")?;
    let mut positions = Vec::new();
    for (index, line) in lines {
        if let Some(p) = xyz::parse_point_line(line, index + 1)? {
            limits.check_points_read(positions.len(), index + 1)?;
            positions.push(p);
        }
    }
    if positions.len() as u64 != count {
        return Err(FormatError::new(format!(
            "the first line says {count} points but {} point lines follow (truncated or wrong count)",
            positions.len()
        )));
    }
    Ok(Records { positions, triangles: Vec::new(), units: Some(Units::Metres) })
}
