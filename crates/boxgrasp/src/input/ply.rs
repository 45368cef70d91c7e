//! PLY: ascii, binary little endian and binary big endian, parsed with `ply-rs-bw`. Vertices
//! with any extra properties (normals, colours), optional faces (`vertex_indices` or
//! `vertex_index` lists, polygons fan-triangulated); other elements (PCL's `camera`) skipped.
//! No units.
//!
//! Before the crate sees the data, the header's element counts are checked against the bytes
//! (binary) or lines (ascii) present, so a header claiming 10^12 vertices is an error at once,
//! not an allocation or a long loop.

use std::io::BufReader;
use std::path::Path;

use ply_rs_bw::parser::{Parser, Reader};
use ply_rs_bw::ply::{PropertyAccess, PropertyAccessResult};

use crate::input::records::{self, FormatError, Limits, ReadResult, Records};

/// Read a PLY file.
///
/// # Errors
/// A missing or empty file; see [`read_bytes`].
pub fn read_path(path: &Path) -> crate::Result<Records> {
    records::read_path_with(path, &Limits::default(), read_bytes_with)
}

/// Parse PLY bytes.
///
/// # Errors
/// A malformed header, counts larger than the data present, truncated binary data, text where
/// numbers should be, no `vertex` element with x y z, face indices out of range.
pub fn read_bytes(bytes: &[u8]) -> ReadResult {
    read_bytes_with(bytes, &Limits::default())
}

/// Parse PLY bytes within `limits`.
///
/// # Errors
/// As [`read_bytes`], and more vertices than the point limit, a header line (or an ascii data
/// line) longer than the limit.
pub fn read_bytes_with(bytes: &[u8], limits: &Limits) -> ReadResult {
    check_header_against_data(bytes, limits)?;
    let mut reader = Reader::new(BufReader::new(bytes));
    let vertex_parser = Parser::<VertexRecord>::new();
    let face_parser = Parser::<FaceRecord>::new();
    let skip_parser = Parser::<Skipped>::new();
    let header = vertex_parser
        .read_header(&mut reader)
        .map_err(|e| FormatError::new(format!("bad PLY header: {}", first_line(&e))))?;
    let vertex_def = header.elements.get("vertex").ok_or_else(|| {
        FormatError::new("no `element vertex` in the header: the file holds no points")
    })?;
    for axis in ["x", "y", "z"] {
        if !vertex_def.properties.contains_key(axis) {
            return Err(FormatError::new(format!("the vertex element has no `{axis}` property")));
        }
    }
    let mut positions = Vec::new();
    let mut faces: Vec<FaceRecord> = Vec::new();
    for (name, element) in &header.elements {
        let context = |e: ply_rs_bw::parser::ParseError| {
            FormatError::new(format!(
                "reading element `{}`: {} (truncated or malformed file?)",
                records::quote(name),
                first_line(&e)
            ))
        };
        match name.as_str() {
            "vertex" => {
                positions = vertex_parser
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(context)?
                    .into_iter()
                    .map(|v| v.0)
                    .collect();
            }
            "face" => {
                faces = face_parser
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(context)?;
            }
            _ => {
                skip_parser
                    .read_payload_for_element(&mut reader, element, &header)
                    .map_err(context)?;
            }
        }
    }
    let count = positions.len() as i64;
    let mut triangles = Vec::new();
    for (index, face) in faces.iter().enumerate() {
        if let Some(&bad) = face.0.iter().find(|&&i| i < 0 || i >= count) {
            return Err(FormatError::new(format!(
                "face {index} refers to vertex {bad}, outside the {count} vertices"
            )));
        }
        for k in 1..face.0.len().saturating_sub(1) {
            triangles.push([face.0[0], face.0[k], face.0[k + 1]].map(|i| i as u32));
        }
    }
    Ok(Records { positions, triangles, units: None })
}

/// A vertex's x y z (other properties ignored).
struct VertexRecord([f64; 3]);

impl VertexRecord {
    fn set(&mut self, name: &str, value: f64) -> PropertyAccessResult {
        let axis = match name {
            "x" => 0,
            "y" => 1,
            "z" => 2,
            _ => return PropertyAccessResult::Ignored,
        };
        self.0[axis] = value;
        PropertyAccessResult::Set
    }
}

impl PropertyAccess for VertexRecord {
    fn new() -> Self {
        Self([f64::NAN; 3])
    }
    fn set_char(&mut self, name: &str, value: i8) -> PropertyAccessResult {
        self.set(name, f64::from(value))
    }
    fn set_uchar(&mut self, name: &str, value: u8) -> PropertyAccessResult {
        self.set(name, f64::from(value))
    }
    fn set_short(&mut self, name: &str, value: i16) -> PropertyAccessResult {
        self.set(name, f64::from(value))
    }
    fn set_ushort(&mut self, name: &str, value: u16) -> PropertyAccessResult {
        self.set(name, f64::from(value))
    }
    fn set_int(&mut self, name: &str, value: i32) -> PropertyAccessResult {
        self.set(name, f64::from(value))
    }
    fn set_uint(&mut self, name: &str, value: u32) -> PropertyAccessResult {
        self.set(name, f64::from(value))
    }
    fn set_float(&mut self, name: &str, value: f32) -> PropertyAccessResult {
        self.set(name, f64::from(value))
    }
    fn set_double(&mut self, name: &str, value: f64) -> PropertyAccessResult {
        self.set(name, value)
    }
}

/// A face's vertex indices (as signed, so negative ones can be reported).
struct FaceRecord(Vec<i64>);

fn is_index_list(name: &str) -> bool {
    matches!(name, "vertex_indices" | "vertex_index")
}

impl FaceRecord {
    fn set<T: Into<i64>>(&mut self, name: &str, values: Vec<T>) -> PropertyAccessResult {
        if !is_index_list(name) {
            return PropertyAccessResult::Ignored;
        }
        self.0 = values.into_iter().map(Into::into).collect();
        PropertyAccessResult::Set
    }
}

impl PropertyAccess for FaceRecord {
    fn new() -> Self {
        Self(Vec::new())
    }
    fn set_list_char(&mut self, name: &str, values: Vec<i8>) -> PropertyAccessResult {
        self.set(name, values)
    }
    fn set_list_uchar(&mut self, name: &str, values: Vec<u8>) -> PropertyAccessResult {
        self.set(name, values)
    }
    fn set_list_short(&mut self, name: &str, values: Vec<i16>) -> PropertyAccessResult {
        self.set(name, values)
    }
    fn set_list_ushort(&mut self, name: &str, values: Vec<u16>) -> PropertyAccessResult {
        self.set(name, values)
    }
    fn set_list_int(&mut self, name: &str, values: Vec<i32>) -> PropertyAccessResult {
        self.set(name, values)
    }
    fn set_list_uint(&mut self, name: &str, values: Vec<u32>) -> PropertyAccessResult {
        self.set(name, values)
    }
}

/// An element boxgrasp does not use (read and dropped).
struct Skipped;

impl PropertyAccess for Skipped {
    fn new() -> Self {
        Skipped
    }
}

/// Bytes of a PLY scalar type name, `None` for an unknown name.
fn scalar_bytes(name: &str) -> Option<u64> {
    Some(match name {
        "char" | "uchar" | "int8" | "uint8" => 1,
        "short" | "ushort" | "int16" | "uint16" => 2,
        "int" | "uint" | "float" | "int32" | "uint32" | "float32" => 4,
        "double" | "float64" => 8,
        _ => return None,
    })
}

/// Check the header's element counts against the data present: each binary row needs at least
/// its fixed-size properties plus one count per list, each ascii row at least one line; and
/// against `limits`: the vertex count, the length of every header line and ascii data line.
fn check_header_against_data(bytes: &[u8], limits: &Limits) -> Result<(), FormatError> {
    if !bytes.starts_with(b"ply") {
        return Err(FormatError::new("not a PLY file: it does not start with `ply`"));
    }
    let end_marker = b"end_header";
    let header_end = bytes
        .windows(end_marker.len())
        .position(|w| w == end_marker)
        .ok_or_else(|| FormatError::new("the header has no `end_header` line"))?;
    let data_start = bytes[header_end..]
        .iter()
        .position(|&b| b == b'\n')
        .map_or(bytes.len(), |i| header_end + i + 1);
    limits.check_lines(&bytes[..header_end], 1)?;
    let header = std::str::from_utf8(&bytes[..header_end])
        .map_err(|_| FormatError::new("the PLY header is not text"))?;
    let header_lines = header.lines().count();
    let mut ascii = true;
    // (name, count, minimum bytes per row, number of properties)
    let mut elements: Vec<(String, u64, u64, usize)> = Vec::new();
    for (index, line) in header.lines().enumerate() {
        let line_number = index + 1;
        let tokens: Vec<&str> = line.split_whitespace().collect();
        match tokens.as_slice() {
            ["format", encoding, ..] => ascii = *encoding == "ascii",
            ["element", name, count] => {
                let count = count.parse::<u64>().map_err(|_| {
                    FormatError::at_line(
                        line_number,
                        format!("element {name}: count `{count}` is not a whole number"),
                    )
                })?;
                if *name == "vertex" {
                    limits.check_points(count, "vertices")?;
                }
                elements.push((name.to_string(), count, 0, 0));
            }
            ["property", "list", count_type, item_type, _name] => {
                let (Some(count_bytes), Some(_)) =
                    (scalar_bytes(count_type), scalar_bytes(item_type))
                else {
                    return Err(FormatError::at_line(
                        line_number,
                        format!("unknown type in `{}`", records::quote(line)),
                    ));
                };
                let element = elements.last_mut().ok_or_else(|| {
                    FormatError::at_line(line_number, "a property before any element")
                })?;
                element.2 += count_bytes;
                element.3 += 1;
            }
            ["property", kind, _name] => {
                let bytes = scalar_bytes(kind).ok_or_else(|| {
                    FormatError::at_line(line_number, format!("unknown property type `{kind}`"))
                })?;
                let element = elements.last_mut().ok_or_else(|| {
                    FormatError::at_line(line_number, "a property before any element")
                })?;
                element.2 += bytes;
                element.3 += 1;
            }
            _ => {}
        }
    }
    let data = &bytes[data_start.min(bytes.len())..];
    let available = if ascii {
        // Every ascii row is a line; a last line may lack its newline.
        limits.check_lines(data, header_lines + 2)?;
        data.iter().filter(|&&b| b == b'\n').count() as u64 + 1
    } else {
        data.len() as u64
    };
    let mut needed: u64 = 0;
    for (name, count, row_bytes, properties) in &elements {
        if *count > 0 && *properties == 0 {
            return Err(FormatError::new(format!(
                "element {name} claims {count} rows but has no properties"
            )));
        }
        let per_row = if ascii { 1 } else { *row_bytes };
        needed = needed.saturating_add(count.saturating_mul(per_row));
        if needed > available {
            let unit = if ascii { "lines" } else { "bytes" };
            return Err(FormatError::new(format!(
                "the header claims {count} `{name}` rows, more than the {available} data {unit} \
                 present can hold (truncated file or wrong count)"
            )));
        }
    }
    Ok(())
}

/// The first line of a ply-rs error: the rest repeats the file's line whole (`String: '...'`).
fn first_line(e: &impl std::fmt::Display) -> String {
    e.to_string().lines().next().unwrap_or("").to_string()
}
