//! XYZ text: one point per line, `x y z` (more columns, such as normals, are ignored);
//! `#` starts a comment line. No units.

use std::path::Path;

use crate::input::records::{self, FormatError, Limits, ReadResult, Records};

/// Read an XYZ file.
///
/// # Errors
/// A missing or empty file, or a line without three numbers.
pub fn read_path(path: &Path) -> crate::Result<Records> {
    records::read_path_with(path, &Limits::default(), read_bytes_with)
}

/// Parse XYZ text from bytes.
///
/// # Errors
/// Bytes that are not text, or a line without three numbers.
pub fn read_bytes(bytes: &[u8]) -> ReadResult {
    read_bytes_with(bytes, &Limits::default())
}

/// Parse XYZ text from bytes within `limits`.
///
/// # Errors
/// See [`read_str_with`].
pub fn read_bytes_with(bytes: &[u8], limits: &Limits) -> ReadResult {
    read_str_with(records::as_text(bytes)?, limits)
}

/// Parse XYZ text.
///
/// # Errors
/// A line without three numbers.
///
/// ```
/// let r = boxgrasp::input::xyz::read_str("1 2 3\n# comment\n4 5 6 0 0 1\n").unwrap();
/// assert_eq!(r.positions, vec![[1.0, 2.0, 3.0], [4.0, 5.0, 6.0]]);
/// ```
pub fn read_str(text: &str) -> ReadResult {
    read_str_with(text, &Limits::default())
}

/// Parse XYZ text within `limits`.
///
/// # Errors
/// A line without three numbers, a line longer than the limit, more points than the limit.
pub fn read_str_with(text: &str, limits: &Limits) -> ReadResult {
    let mut positions = Vec::new();
    for (index, line) in text.lines().enumerate() {
        limits.check_line(line.len(), index + 1)?;
        if let Some(p) = parse_point_line(line, index + 1)? {
            limits.check_points_read(positions.len(), index + 1)?;
            positions.push(p);
        }
    }
    if positions.is_empty() {
        return Err(FormatError::new("no points: expected lines of `x y z`"));
    }
    Ok(Records { positions, ..Records::default() })
}

/// One `x y z ...` line; `None` for blank and comment lines.
pub(crate) fn parse_point_line(
    line: &str,
    line_number: usize,
) -> Result<Option<[f64; 3]>, FormatError> {
    let line = line.trim();
    if line.is_empty() || line.starts_with('#') || line.starts_with("//") {
        return Ok(None);
    }
    let mut tokens = line.split(|c: char| c.is_whitespace() || c == ',').filter(|t| !t.is_empty());
    let mut p = [0.0; 3];
    for (axis, value) in p.iter_mut().enumerate() {
        let token = tokens.next().ok_or_else(|| {
            FormatError::at_line(
                line_number,
                format!("expected `x y z`, found {axis} number(s) in `{}`", records::quote(line)),
            )
        })?;
        *value = records::parse_number(token, line_number)?;
    }
    Ok(Some(p))
}
