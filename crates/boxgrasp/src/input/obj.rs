//! Wavefront OBJ: `v` vertices and `f` faces (polygons fan-triangulated); everything else
//! (normals, texture coordinates, groups, materials) is skipped. No units.
//!
//! Written here rather than with `tobj` because the object's points are the file's vertices in
//! file order, including vertices no face uses (a points-only OBJ is a cloud); `tobj` re-indexes
//! vertices per model in order of first use and drops unused ones.

use std::path::Path;

use crate::input::records::{self, FormatError, Limits, ReadResult, Records};

/// Read an OBJ file.
///
/// # Errors
/// A missing or empty file, a malformed `v` or `f` line, a face index out of range.
pub fn read_path(path: &Path) -> crate::Result<Records> {
    records::read_path_with(path, &Limits::default(), read_bytes_with)
}

/// Parse OBJ bytes.
///
/// # Errors
/// See [`read_str`].
pub fn read_bytes(bytes: &[u8]) -> ReadResult {
    read_bytes_with(bytes, &Limits::default())
}

/// Parse OBJ bytes within `limits`.
///
/// # Errors
/// See [`read_str_with`].
pub fn read_bytes_with(bytes: &[u8], limits: &Limits) -> ReadResult {
    read_str_with(records::as_text(bytes)?, limits)
}

/// Parse OBJ text.
///
/// # Errors
/// A `v` line without three numbers, a face with fewer than three corners, an index that is
/// zero, not a number or past the vertices.
///
/// ```
/// let r = boxgrasp::input::obj::read_str("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 -1\n").unwrap();
/// assert_eq!(r.positions.len(), 4);
/// assert_eq!(r.triangles, vec![[0, 1, 2], [0, 2, 3]]);
/// ```
pub fn read_str(text: &str) -> ReadResult {
    read_str_with(text, &Limits::default())
}

/// Parse OBJ text within `limits`.
///
/// # Errors
/// As [`read_str`], and more `v` lines than the point limit, a line longer than the limit.
pub fn read_str_with(text: &str, limits: &Limits) -> ReadResult {
    let mut positions: Vec<[f64; 3]> = Vec::new();
    // Faces as (line, 0-based indices), checked against the vertex count at the end.
    let mut faces: Vec<(usize, [i64; 3])> = Vec::new();
    for (index, raw_line) in text.lines().enumerate() {
        let line_number = index + 1;
        limits.check_line(raw_line.len(), line_number)?;
        let line = raw_line.trim();
        let mut tokens = line.split_whitespace();
        match tokens.next() {
            Some("v") => {
                let mut p = [0.0; 3];
                for value in &mut p {
                    let token = tokens.next().ok_or_else(|| {
                        FormatError::at_line(line_number, "a `v` line needs three numbers")
                    })?;
                    *value = records::parse_number(token, line_number)?;
                }
                limits.check_points_read(positions.len(), line_number)?;
                positions.push(p);
            }
            Some("f") => {
                let mut corners = Vec::new();
                for token in tokens {
                    corners.push(parse_corner(token, positions.len(), line_number)?);
                }
                if corners.len() < 3 {
                    return Err(FormatError::at_line(
                        line_number,
                        "a face needs at least three vertices",
                    ));
                }
                for k in 1..corners.len() - 1 {
                    faces.push((line_number, [corners[0], corners[k], corners[k + 1]]));
                }
            }
            _ => {}
        }
    }
    if positions.is_empty() {
        return Err(FormatError::new("no `v` lines: the file holds no vertices"));
    }
    let count = positions.len() as i64;
    let mut triangles = Vec::with_capacity(faces.len());
    for (line_number, face) in faces {
        if let Some(bad) = face.iter().find(|&&i| i < 0 || i >= count) {
            return Err(FormatError::at_line(
                line_number,
                format!("face index {} is outside the {count} vertices", bad + 1),
            ));
        }
        triangles.push(face.map(|i| i as u32));
    }
    if count > i64::from(u32::MAX) {
        return Err(FormatError::new("more than 4294967295 vertices are not supported"));
    }
    Ok(Records { positions, triangles, units: None })
}

/// A face corner `v`, `v/t`, `v//n` or `v/t/n` to a 0-based vertex index (negative: relative).
fn parse_corner(
    token: &str,
    vertices_so_far: usize,
    line_number: usize,
) -> Result<i64, FormatError> {
    let first = token.split('/').next().unwrap_or("");
    let index: i64 = first.parse().map_err(|_| {
        FormatError::at_line(
            line_number,
            format!("`{}` is not a face vertex index", records::quote(token)),
        )
    })?;
    match index {
        0 => Err(FormatError::at_line(line_number, "face index 0 is invalid (OBJ counts from 1)")),
        i if i > 0 => Ok(i - 1),
        i => Ok(vertices_so_far as i64 + i),
    }
}
