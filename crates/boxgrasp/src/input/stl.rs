//! STL, ascii and binary, parsed with `stl_io`, which merges duplicate vertices (equal bit
//! patterns) into an indexed mesh. No units.
//!
//! A binary file's triangle count is checked against its length first, so a lying header is an
//! error naming both sizes.

use std::io::Cursor;
use std::path::Path;

use crate::input::records::{self, FormatError, Limits, ReadResult, Records};

/// Read an STL file.
///
/// # Errors
/// A missing or empty file; see [`read_bytes`].
pub fn read_path(path: &Path) -> crate::Result<Records> {
    records::read_path_with(path, &Limits::default(), read_bytes_with)
}

/// Whether the bytes look like ascii STL: `solid` then text with a `facet` or `endsolid`.
fn looks_ascii(bytes: &[u8]) -> bool {
    let start = bytes.iter().position(|b| !b.is_ascii_whitespace()).unwrap_or(bytes.len());
    let head = &bytes[start..bytes.len().min(start + 1024)];
    head.starts_with(b"solid")
        && head.iter().all(|&b| b.is_ascii_graphic() || b.is_ascii_whitespace())
        && (contains(head, b"facet") || contains(head, b"endsolid"))
}

fn contains(haystack: &[u8], needle: &[u8]) -> bool {
    haystack.windows(needle.len()).any(|w| w == needle)
}

/// Parse STL bytes (ascii or binary).
///
/// # Errors
/// A binary file whose triangle count does not match its length, malformed ascii, or triangle
/// indices beyond what boxgrasp stores.
pub fn read_bytes(bytes: &[u8]) -> ReadResult {
    read_bytes_with(bytes, &Limits::default())
}

/// Parse STL bytes (ascii or binary) within `limits`.
///
/// # Errors
/// As [`read_bytes`], and more triangles than the point limit (binary: refused from the header's
/// count; ascii: counted before parsing), an ascii line longer than the limit.
pub fn read_bytes_with(bytes: &[u8], limits: &Limits) -> ReadResult {
    let ascii = looks_ascii(bytes);
    if ascii {
        // Before `stl_io` holds anything: line lengths, and the facets counted.
        let mut facets = 0u64;
        for (index, line) in bytes.split(|&b| b == b'\n').enumerate() {
            limits.check_line(line.len(), index + 1)?;
            if line.trim_ascii_start().starts_with(b"facet") {
                facets += 1;
                if facets > limits.max_points {
                    return Err(FormatError::at_line(
                        index + 1,
                        format!(
                            "more than {} triangles, the limit (raise it with --max-points N)",
                            limits.max_points
                        ),
                    ));
                }
            }
        }
    } else {
        if bytes.len() < 84 {
            return Err(FormatError::new(format!(
                "{} bytes is too short for binary STL (84-byte header) and it is not ascii STL",
                bytes.len()
            )));
        }
        let count = u64::from(u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]));
        limits.check_points(count, "triangles")?;
        let needed = 84 + 50 * count;
        if needed > bytes.len() as u64 {
            return Err(FormatError::new(format!(
                "the binary header claims {count} triangles ({needed} bytes) but the file has {} \
                 bytes (truncated file or wrong count)",
                bytes.len()
            )));
        }
    }
    // `stl_io` picks ascii only for "solid " with a space; give it a name when there is none.
    let patched;
    let bytes = if ascii && !bytes.trim_ascii_start().starts_with(b"solid ") {
        let start = bytes.len() - bytes.trim_ascii_start().len();
        patched = [b"solid unnamed", &bytes[start + 5..]].concat();
        &patched[..]
    } else {
        bytes
    };
    let mesh = stl_io::read_stl(&mut Cursor::new(bytes))
        .map_err(|e| FormatError::new(format!("malformed STL: {e}")))?;
    if mesh.vertices.len() > u32::MAX as usize {
        return Err(FormatError::new("more than 4294967295 vertices are not supported"));
    }
    let positions =
        mesh.vertices.iter().map(|v| [v[0], v[1], v[2]].map(f64::from)).collect::<Vec<_>>();
    let triangles = mesh.faces.iter().map(|f| f.vertices.map(|i| i as u32)).collect();
    if positions.is_empty() {
        return Err(FormatError::new("no triangles: the STL holds no geometry"));
    }
    Ok(Records { positions, triangles, units: None })
}
