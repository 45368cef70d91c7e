//! The plain records every format reader produces, before any cleaning or unit conversion.

use crate::input::Units;

/// What a file holds, as written: coordinates in the file's own units (non-finite values kept,
/// so the loader can count them) and the triangles when the file has faces.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Records {
    /// One entry per point or vertex, in file order.
    pub positions: Vec<[f64; 3]>,
    /// Triangles indexing `positions` (polygons already fan-triangulated); empty for a cloud.
    pub triangles: Vec<[u32; 3]>,
    /// The unit the format itself fixes (`.shl` is metres); `None` when the format says nothing.
    pub units: Option<Units>,
}

/// A format error found by a pure reader; the loader adds the file name.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct FormatError {
    pub message: String,
}

impl FormatError {
    pub fn new(message: impl Into<String>) -> Self {
        Self { message: message.into() }
    }

    /// An error about a given 1-based line.
    pub fn at_line(line: usize, message: impl std::fmt::Display) -> Self {
        Self { message: format!("line {line}: {message}") }
    }
}

impl std::fmt::Display for FormatError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.message)
    }
}

impl std::error::Error for FormatError {}

/// Result of a pure reader.
pub type ReadResult = std::result::Result<Records, FormatError>;

/// Read a whole file for a reader's `read_path`, mapping failures to the library error.
pub(crate) fn read_file(path: &std::path::Path) -> crate::Result<Vec<u8>> {
    std::fs::read(path).map_err(|e| crate::Error::Io {
        path: path.to_path_buf(),
        message: match e.kind() {
            std::io::ErrorKind::NotFound => "no such file (check the path)".to_string(),
            _ => format!("cannot read the file: {e}"),
        },
    })
}

/// Run a pure reader on a file, naming the file in its error.
pub(crate) fn read_path_with(
    path: &std::path::Path,
    read_bytes: fn(&[u8]) -> ReadResult,
) -> crate::Result<Records> {
    let bytes = read_file(path)?;
    if bytes.is_empty() {
        return Err(crate::Error::Format {
            path: path.to_path_buf(),
            message: "the file is empty".into(),
        });
    }
    read_bytes(&bytes).map_err(|e| crate::Error::Format {
        path: path.to_path_buf(),
        message: one_line(&e.message),
    })
}

/// Parse one decimal number of a text format, with the line for the error.
pub(crate) fn parse_number(token: &str, line: usize) -> Result<f64, FormatError> {
    token
        .parse::<f64>()
        .map_err(|_| FormatError::at_line(line, format!("`{token}` is not a number")))
}

/// Text of a text format, or an error for bytes that are not UTF-8.
pub(crate) fn as_text(bytes: &[u8]) -> Result<&str, FormatError> {
    std::str::from_utf8(bytes).map_err(|e| {
        FormatError::new(format!(
            "not a text file (invalid UTF-8 at byte {}); is it the right extension?",
            e.valid_up_to()
        ))
    })
}

/// A message on one line (crates' messages may hold newlines and tabs).
pub(crate) fn one_line(message: &str) -> String {
    message.split_whitespace().collect::<Vec<_>>().join(" ")
}
