//! PCD (PCL's point cloud format), versions 0.6 and 0.7: `ascii`, `binary` and
//! `binary_compressed` (LZF, fields stored column by column); x, y, z found by name, organized
//! clouds (HEIGHT > 1) with NaN holes kept for the loader to drop. No units.
//!
//! Written here rather than with `pcd-rs`, which trusts the header's sizes (a crafted 218-byte
//! file made it allocate 3.9 GB): every size below is checked against the bytes present
//! before anything is allocated.

use std::path::Path;

use crate::input::lzf;
use crate::input::records::{self, FormatError, Limits, ReadResult, Records};

/// Read a PCD file.
///
/// # Errors
/// A missing or empty file; see [`read_bytes`].
pub fn read_path(path: &Path) -> crate::Result<Records> {
    records::read_path_with(path, &Limits::default(), read_bytes_with)
}

/// One field of a PCD header.
#[derive(Clone, Debug, PartialEq)]
struct Field {
    name: String,
    size: usize,
    kind: u8,
    count: usize,
}

impl Field {
    fn bytes(&self) -> usize {
        self.size * self.count
    }
}

/// Encoding of the data section.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Encoding {
    Ascii,
    Binary,
    BinaryCompressed,
}

/// The parsed header and where the data starts.
#[derive(Debug)]
struct Header {
    fields: Vec<Field>,
    points: usize,
    encoding: Encoding,
    data_start: usize,
    /// Lines before the data, so data lines can be named by their line in the file.
    header_lines: usize,
    sensor: SensorInfo,
}

/// What a PCD header says about the sensor: the image layout of an organised cloud and the
/// sensor's pose in the cloud's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorInfo {
    /// `(WIDTH, HEIGHT)` when HEIGHT > 1: point `v * WIDTH + u` is pixel `(u, v)`.
    pub organised: Option<(usize, usize)>,
    /// `VIEWPOINT tx ty tz qw qx qy qz`: the sensor's pose in the cloud's frame (PCL's
    /// `sensor_origin_` and `sensor_orientation_`), identity when absent.
    pub cloud_from_sensor: crate::math::Pose,
}

/// The sensor facts of a PCD file's header, within `limits`.
///
/// # Errors
/// As [`read_bytes_with`] for the header; a VIEWPOINT that is not seven finite numbers with a
/// unit quaternion.
pub fn sensor_info(bytes: &[u8], limits: &Limits) -> Result<SensorInfo, FormatError> {
    Ok(parse_header(bytes, limits)?.sensor)
}

/// `tx ty tz qw qx qy qz` as a pose; the quaternion must be of unit length (within 1e-3, then
/// normalised: files print it with few digits).
fn parse_viewpoint(values: &[&str], line: usize) -> Result<crate::math::Pose, FormatError> {
    let numbers: Vec<f64> = values.iter().filter_map(|v| v.parse::<f64>().ok()).collect();
    let [tx, ty, tz, qw, qx, qy, qz] = numbers[..] else {
        return Err(FormatError::at_line(
            line,
            "VIEWPOINT needs seven numbers: tx ty tz qw qx qy qz",
        ));
    };
    let q = crate::math::Quat::from_xyzw(qx, qy, qz, qw);
    if !(numbers.iter().all(|n| n.is_finite()) && (q.length() - 1.0).abs() < 1e-3) {
        return Err(FormatError::at_line(
            line,
            format!(
                "VIEWPOINT: the quaternion (w x y z) {qw} {qx} {qy} {qz} is not a rotation (its length is {:.4}, not 1)",
                q.length()
            ),
        ));
    }
    Ok(crate::math::Pose::new(q.normalize(), crate::math::Vec3::new(tx, ty, tz)))
}

/// Parse PCD bytes.
///
/// # Errors
/// A malformed header (missing or inconsistent FIELDS/SIZE/TYPE/COUNT, no x y z), a point count
/// larger than the data present, text where numbers should be, a compressed block whose sizes
/// do not match.
pub fn read_bytes(bytes: &[u8]) -> ReadResult {
    read_bytes_with(bytes, &Limits::default())
}

/// Parse PCD bytes within `limits`.
///
/// # Errors
/// As [`read_bytes`], and more points than the point limit (refused before decoding), a header
/// line (or an ascii data line) longer than the limit.
pub fn read_bytes_with(bytes: &[u8], limits: &Limits) -> ReadResult {
    let header = parse_header(bytes, limits)?;
    let data = &bytes[header.data_start..];
    let axes = ["x", "y", "z"].map(|name| header.fields.iter().position(|f| f.name == name));
    let [Some(ix), Some(iy), Some(iz)] = axes else {
        let names: Vec<&str> = header.fields.iter().map(|f| f.name.as_str()).collect();
        return Err(FormatError::new(format!(
            "no x y z fields (FIELDS {}): not a point cloud boxgrasp can use",
            names.join(" ")
        )));
    };
    let positions = match header.encoding {
        Encoding::Ascii => read_ascii(data, &header, [ix, iy, iz], limits)?,
        Encoding::Binary => read_binary(data, &header, [ix, iy, iz])?,
        Encoding::BinaryCompressed => read_compressed(data, &header, [ix, iy, iz])?,
    };
    Ok(Records { positions, triangles: Vec::new(), units: None })
}

fn parse_header(bytes: &[u8], limits: &Limits) -> Result<Header, FormatError> {
    let mut fields: Vec<String> = Vec::new();
    let mut sizes: Vec<usize> = Vec::new();
    let mut kinds: Vec<u8> = Vec::new();
    let mut counts: Option<Vec<usize>> = None;
    let (mut width, mut height, mut points) = (None::<u64>, None::<u64>, None::<u64>);
    let mut viewpoint = crate::math::Pose::IDENTITY;
    let mut offset = 0usize;
    let mut line_number = 0usize;
    loop {
        if offset >= bytes.len() {
            return Err(FormatError::new("the header ends without a DATA line"));
        }
        let end =
            bytes[offset..].iter().position(|&b| b == b'\n').map_or(bytes.len(), |i| offset + i);
        limits.check_line(end - offset, line_number + 1)?;
        let line = std::str::from_utf8(&bytes[offset..end])
            .map_err(|_| FormatError::new("not a PCD file: the header is not text"))?
            .trim();
        line_number += 1;
        offset = (end + 1).min(bytes.len());
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let mut tokens = line.split_whitespace();
        let key = tokens.next().unwrap_or("").to_ascii_uppercase();
        let values: Vec<&str> = tokens.collect();
        let number = |v: &str| -> Result<u64, FormatError> {
            v.parse::<u64>().map_err(|_| {
                FormatError::at_line(line_number, format!("{key}: `{v}` is not a whole number"))
            })
        };
        let single = |values: &[&str]| -> Result<u64, FormatError> {
            match values {
                [v] => number(v),
                _ => Err(FormatError::at_line(line_number, format!("{key} needs one number"))),
            }
        };
        match key.as_str() {
            "VERSION" => {}
            "VIEWPOINT" => viewpoint = parse_viewpoint(&values, line_number)?,
            "FIELDS" | "COLUMNS" => fields = values.iter().map(|s| s.to_string()).collect(),
            "SIZE" => {
                sizes = values
                    .iter()
                    .map(|v| number(v).map(|n| n as usize))
                    .collect::<Result<_, _>>()?
            }
            "TYPE" => {
                kinds = values
                    .iter()
                    .map(|v| match v.to_ascii_uppercase().as_str() {
                        "F" => Ok(b'F'),
                        "I" => Ok(b'I'),
                        "U" => Ok(b'U'),
                        _ => Err(FormatError::at_line(
                            line_number,
                            format!("TYPE `{v}` is not F, I or U"),
                        )),
                    })
                    .collect::<Result<_, _>>()?;
            }
            "COUNT" => {
                counts = Some(
                    values
                        .iter()
                        .map(|v| number(v).map(|n| n as usize))
                        .collect::<Result<_, _>>()?,
                );
            }
            "WIDTH" => width = Some(single(&values)?),
            "HEIGHT" => height = Some(single(&values)?),
            "POINTS" => points = Some(single(&values)?),
            "DATA" => {
                let encoding = match values.first().map(|s| s.to_ascii_lowercase()).as_deref() {
                    Some("ascii") => Encoding::Ascii,
                    Some("binary") => Encoding::Binary,
                    Some("binary_compressed") => Encoding::BinaryCompressed,
                    other => {
                        return Err(FormatError::at_line(
                            line_number,
                            format!(
                                "DATA `{}` is not ascii, binary or binary_compressed",
                                records::quote(other.unwrap_or(""))
                            ),
                        ));
                    }
                };
                let mut header = finish_header(
                    fields,
                    sizes,
                    kinds,
                    counts,
                    (width, height, points),
                    encoding,
                    (offset, line_number),
                )?;
                limits.check_points(header.points as u64, "points")?;
                header.sensor.cloud_from_sensor = viewpoint;
                return Ok(header);
            }
            _ => {
                return Err(FormatError::at_line(
                    line_number,
                    format!(
                        "unknown PCD header line `{}` (is this a PCD file?)",
                        records::quote(line)
                    ),
                ));
            }
        }
    }
}

fn finish_header(
    names: Vec<String>,
    sizes: Vec<usize>,
    kinds: Vec<u8>,
    counts: Option<Vec<usize>>,
    (width, height, points): (Option<u64>, Option<u64>, Option<u64>),
    encoding: Encoding,
    (data_start, header_lines): (usize, usize),
) -> Result<Header, FormatError> {
    if names.is_empty() {
        return Err(FormatError::new("the header has no FIELDS line"));
    }
    let counts = counts.unwrap_or_else(|| vec![1; names.len()]);
    if sizes.len() != names.len() || kinds.len() != names.len() || counts.len() != names.len() {
        return Err(FormatError::new(format!(
            "the header lists {} FIELDS but {} SIZE, {} TYPE and {} COUNT entries",
            names.len(),
            sizes.len(),
            kinds.len(),
            counts.len()
        )));
    }
    let mut fields = Vec::with_capacity(names.len());
    for (((name, size), kind), count) in names.into_iter().zip(sizes).zip(kinds).zip(counts) {
        let valid = match kind {
            b'F' => matches!(size, 4 | 8),
            _ => matches!(size, 1 | 2 | 4 | 8),
        };
        if !valid {
            return Err(FormatError::new(format!(
                "field {name}: SIZE {size} is not valid for TYPE {}",
                kind as char
            )));
        }
        if count == 0 || count > 1 << 20 {
            return Err(FormatError::new(format!("field {name}: COUNT {count} is not valid")));
        }
        fields.push(Field { name, size, kind, count });
    }
    let from_dimensions = match (width, height) {
        (Some(w), h) => w.checked_mul(h.unwrap_or(1)),
        (None, _) => None,
    };
    let points = match (points, from_dimensions) {
        (Some(p), Some(d)) if p != d => {
            return Err(FormatError::new(format!(
                "POINTS {p} does not match WIDTH x HEIGHT = {d}"
            )));
        }
        (Some(p), _) => p,
        (None, Some(d)) => d,
        (None, None) => return Err(FormatError::new("the header has neither POINTS nor WIDTH")),
    };
    let points = usize::try_from(points)
        .map_err(|_| FormatError::new(format!("POINTS {points} is too large")))?;
    let organised = match (width, height) {
        (Some(w), Some(h)) if h > 1 => Some((w as usize, h as usize)),
        _ => None,
    };
    let sensor = SensorInfo { organised, cloud_from_sensor: crate::math::Pose::IDENTITY };
    Ok(Header { fields, points, encoding, data_start, header_lines, sensor })
}

/// Bytes of one point, or an error when `points` of them cannot fit in `available` bytes.
fn check_binary_size(header: &Header, available: usize) -> Result<usize, FormatError> {
    let row: usize = header.fields.iter().map(Field::bytes).sum();
    let needed = header.points.checked_mul(row);
    match needed {
        Some(n) if n <= available => Ok(row),
        _ => Err(FormatError::new(format!(
            "the header claims {} points of {row} bytes but only {available} data bytes follow \
             (truncated file or wrong POINTS)",
            header.points
        ))),
    }
}

/// The value of one scalar of `field` from its little-endian bytes.
fn scalar(field: &Field, bytes: &[u8]) -> f64 {
    let mut buf = [0u8; 8];
    buf[..field.size].copy_from_slice(&bytes[..field.size]);
    match (field.kind, field.size) {
        (b'F', 4) => f64::from(f32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]])),
        (b'F', _) => f64::from_le_bytes(buf),
        (b'I', 1) => f64::from(buf[0] as i8),
        (b'I', 2) => f64::from(i16::from_le_bytes([buf[0], buf[1]])),
        (b'I', 4) => f64::from(i32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]])),
        (b'I', _) => i64::from_le_bytes(buf) as f64,
        (_, 1) => f64::from(buf[0]),
        (_, 2) => f64::from(u16::from_le_bytes([buf[0], buf[1]])),
        (_, 4) => f64::from(u32::from_le_bytes([buf[0], buf[1], buf[2], buf[3]])),
        (_, _) => u64::from_le_bytes(buf) as f64,
    }
}

/// Byte offset of each field inside a row.
fn field_offsets(header: &Header) -> Vec<usize> {
    let mut offsets = Vec::with_capacity(header.fields.len());
    let mut at = 0;
    for f in &header.fields {
        offsets.push(at);
        at += f.bytes();
    }
    offsets
}

fn read_binary(
    data: &[u8],
    header: &Header,
    axes: [usize; 3],
) -> Result<Vec<[f64; 3]>, FormatError> {
    let row = check_binary_size(header, data.len())?;
    let offsets = field_offsets(header);
    Ok((0..header.points)
        .map(|i| axes.map(|a| scalar(&header.fields[a], &data[i * row + offsets[a]..])))
        .collect())
}

fn read_compressed(
    data: &[u8],
    header: &Header,
    axes: [usize; 3],
) -> Result<Vec<[f64; 3]>, FormatError> {
    if data.len() < 8 {
        return Err(FormatError::new(
            "binary_compressed data is cut off: expected two 4-byte sizes after DATA",
        ));
    }
    let compressed_len = u32::from_le_bytes([data[0], data[1], data[2], data[3]]) as usize;
    let uncompressed_len = u32::from_le_bytes([data[4], data[5], data[6], data[7]]) as usize;
    let row: usize = header.fields.iter().map(Field::bytes).sum();
    let expected = header.points.checked_mul(row);
    if expected != Some(uncompressed_len) {
        return Err(FormatError::new(format!(
            "binary_compressed block declares {uncompressed_len} bytes uncompressed but {} points \
             of {row} bytes need {}",
            header.points,
            expected.map_or("more than fits in memory".to_string(), |e| e.to_string())
        )));
    }
    if compressed_len > data.len() - 8 {
        return Err(FormatError::new(format!(
            "binary_compressed block declares {compressed_len} compressed bytes but only {} follow \
             (truncated file)",
            data.len() - 8
        )));
    }
    // LZF expands at most 264 bytes per 3 input bytes; a larger claim is a lie, refuse it
    // before allocating.
    if uncompressed_len > compressed_len.saturating_mul(90).saturating_add(64) {
        return Err(FormatError::new(format!(
            "binary_compressed block claims {uncompressed_len} bytes from {compressed_len} \
             compressed bytes, more than LZF can expand to"
        )));
    }
    let raw = lzf::decompress(&data[8..8 + compressed_len], uncompressed_len)
        .map_err(|e| FormatError::new(format!("binary_compressed block is corrupt: {e}")))?;
    // Column by column: field k's values for all points, one after the other.
    let mut column_start = Vec::with_capacity(header.fields.len());
    let mut at = 0;
    for f in &header.fields {
        column_start.push(at);
        at += f.bytes() * header.points;
    }
    Ok((0..header.points)
        .map(|i| {
            axes.map(|a| {
                let f = &header.fields[a];
                scalar(f, &raw[column_start[a] + i * f.bytes()..])
            })
        })
        .collect())
}

fn read_ascii(
    data: &[u8],
    header: &Header,
    axes: [usize; 3],
    limits: &Limits,
) -> Result<Vec<[f64; 3]>, FormatError> {
    let text = records::as_text(data)?;
    let lines = text.lines().count();
    if header.points > lines {
        return Err(FormatError::new(format!(
            "the header claims {} points but only {lines} data lines follow (truncated file or \
             wrong POINTS)",
            header.points
        )));
    }
    // Token index of each field's first value in a line.
    let mut first_token = Vec::with_capacity(header.fields.len());
    let mut at = 0;
    for f in &header.fields {
        first_token.push(at);
        at += f.count;
    }
    let tokens_per_line = at;
    let columns = axes.map(|a| first_token[a]);
    let header_lines = 0; // line numbers below count data lines
    let mut positions = Vec::new();
    for (index, line) in text.lines().enumerate() {
        if positions.len() == header.points {
            break;
        }
        limits.check_line(line.len(), header.header_lines + index + 1)?;
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let tokens: Vec<&str> = line.split_whitespace().collect();
        let line_number = header_lines + index + 1;
        if tokens.len() < tokens_per_line {
            return Err(FormatError::new(format!(
                "data line {line_number}: {} values, the header's fields need {tokens_per_line}",
                tokens.len()
            )));
        }
        let mut p = [0.0; 3];
        for (value, &column) in p.iter_mut().zip(&columns) {
            *value = tokens[column].parse::<f64>().map_err(|_| {
                FormatError::new(format!(
                    "data line {line_number}: `{}` is not a number",
                    records::quote(tokens[column])
                ))
            })?;
        }
        positions.push(p);
    }
    if positions.len() < header.points {
        return Err(FormatError::new(format!(
            "the header claims {} points but only {} data lines follow (truncated file or wrong \
             POINTS)",
            header.points,
            positions.len()
        )));
    }
    Ok(positions)
}
