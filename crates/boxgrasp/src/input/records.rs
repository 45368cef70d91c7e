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
    /// What is wrong, with the line or element when known; no file name.
    pub message: String,
}

impl FormatError {
    /// An error with no position (a header field, a count).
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

/// The bounds every reader works within, so a hostile file cannot make it allocate or loop
/// without end.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The most points (PLY vertices, PCD points, STL triangles, XYZ/OBJ/SHL point lines) a
    /// file may hold; a header claiming more is refused before decoding (`--max-points`).
    pub max_points: u64,
    /// The longest line of a text format (or of a binary format's text header), bytes.
    pub max_line_bytes: usize,
}

/// Default of [`Limits::max_points`] and of `--max-points`: 50 million.
pub const DEFAULT_MAX_POINTS: u64 = 50_000_000;

/// Default of [`Limits::max_line_bytes`]: 64 KiB, far more than any line of numbers needs.
pub const DEFAULT_MAX_LINE_BYTES: usize = 64 * 1024;

impl Default for Limits {
    fn default() -> Self {
        Self { max_points: DEFAULT_MAX_POINTS, max_line_bytes: DEFAULT_MAX_LINE_BYTES }
    }
}

impl Limits {
    /// An error unless the `count` points (or vertices, triangles: `noun`) a header claims fit
    /// under [`Limits::max_points`].
    pub(crate) fn check_points(&self, count: u64, noun: &str) -> Result<(), FormatError> {
        if count > self.max_points {
            return Err(FormatError::new(format!(
                "the file claims {count} {noun}, more than the limit of {} (raise it with \
                 --max-points N)",
                self.max_points
            )));
        }
        Ok(())
    }

    /// An error when a point is pushed past [`Limits::max_points`] (text formats without a
    /// count): `count` is the number read so far, `line` the 1-based line number.
    pub(crate) fn check_points_read(&self, count: usize, line: usize) -> Result<(), FormatError> {
        if count as u64 >= self.max_points {
            return Err(FormatError::at_line(
                line,
                format!(
                    "more than {} points, the limit (raise it with --max-points N)",
                    self.max_points
                ),
            ));
        }
        Ok(())
    }

    /// An error for a line longer than [`Limits::max_line_bytes`] (`line` is 1-based).
    pub(crate) fn check_line(&self, length: usize, line: usize) -> Result<(), FormatError> {
        if length > self.max_line_bytes {
            return Err(FormatError::at_line(
                line,
                format!(
                    "longer than {} bytes, the limit for a line (a corrupt or binary file?)",
                    self.max_line_bytes
                ),
            ));
        }
        Ok(())
    }

    /// Check every line of `bytes` against [`Limits::max_line_bytes`], lines numbered from
    /// `first_line`.
    pub(crate) fn check_lines(&self, bytes: &[u8], first_line: usize) -> Result<(), FormatError> {
        for (index, line) in bytes.split(|&b| b == b'\n').enumerate() {
            self.check_line(line.len(), first_line + index)?;
        }
        Ok(())
    }
}

/// What a path that is not a regular file is, for the error refusing it.
fn kind_of(file_type: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if file_type.is_fifo() {
            return "a FIFO (named pipe)";
        }
        if file_type.is_socket() {
            return "a socket";
        }
        if file_type.is_char_device() {
            return "a character device";
        }
        if file_type.is_block_device() {
            return "a block device";
        }
    }
    if file_type.is_dir() { "a folder" } else { "not a regular file" }
}

fn io_error(path: &std::path::Path, e: &std::io::Error) -> crate::Error {
    crate::Error::Io {
        path: path.to_path_buf(),
        message: match e.kind() {
            std::io::ErrorKind::NotFound => "no such file (check the path)".to_string(),
            _ => format!("cannot read the file: {e}"),
        },
    }
}

fn refuse(path: &std::path::Path, file_type: std::fs::FileType) -> crate::Error {
    crate::Error::Io {
        path: path.to_path_buf(),
        message: format!("{}, not a regular file", kind_of(file_type)),
    }
}

/// The metadata of `path` (symlinks followed), or an error unless it is a regular file: a
/// folder, device, FIFO or socket is refused without being opened.
pub(crate) fn regular_file(path: &std::path::Path) -> crate::Result<std::fs::Metadata> {
    let metadata = std::fs::metadata(path).map_err(|e| io_error(path, &e))?;
    if !metadata.file_type().is_file() {
        return Err(refuse(path, metadata.file_type()));
    }
    Ok(metadata)
}

/// Read a whole file (an object, hand, grasps or results file), mapping failures to the library
/// error.
///
/// # Errors
/// A missing or unreadable file, a path that is not a regular file, a file that grew while read.
///
/// Bounded: the path must be a regular file (checked before opening, so a FIFO is never opened
/// and a device never read), and at most its size as reported then, plus one byte, is read: a
/// file that grew while being read is refused rather than followed.
pub fn read_file(path: &std::path::Path) -> crate::Result<Vec<u8>> {
    use std::io::Read;
    let io_error = |e: std::io::Error| io_error(path, &e);
    let before = regular_file(path)?;
    let mut options = std::fs::OpenOptions::new();
    options.read(true);
    #[cfg(unix)]
    {
        // Should the path be swapped for a FIFO after the check, opening it does not block.
        use std::os::unix::fs::OpenOptionsExt;
        options.custom_flags(libc::O_NONBLOCK);
    }
    let file = options.open(path).map_err(io_error)?;
    let opened = file.metadata().map_err(io_error)?;
    if !opened.file_type().is_file() {
        return Err(refuse(path, opened.file_type()));
    }
    let size = before.len().min(opened.len());
    let mut bytes = Vec::with_capacity(usize::try_from(size).unwrap_or(0).min(1 << 30));
    file.take(size.saturating_add(1)).read_to_end(&mut bytes).map_err(io_error)?;
    if bytes.len() as u64 > size {
        return Err(crate::Error::Io {
            path: path.to_path_buf(),
            message: format!(
                "the file grew past its size of {size} bytes while being read (is something \
                 still writing it?)"
            ),
        });
    }
    Ok(bytes)
}

/// The most bytes read from stdin: 100 per point of [`Limits::max_points`] (5 GB for the
/// default 50 million), at least 64 MiB.
pub fn max_stdin_bytes(limits: &Limits) -> u64 {
    limits.max_points.saturating_mul(100).max(64 << 20)
}

/// Read stdin to its end, at most [`max_stdin_bytes`].
///
/// # Errors
/// Stdin cannot be read, or holds more.
pub fn read_stdin(limits: &Limits) -> crate::Result<Vec<u8>> {
    use std::io::Read;
    let path = std::path::Path::new("-");
    let max = max_stdin_bytes(limits);
    let mut bytes = Vec::new();
    std::io::stdin()
        .lock()
        .take(max + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| io_error(path, &e))?;
    if bytes.len() as u64 > max {
        return Err(crate::Error::Io {
            path: path.to_path_buf(),
            message: format!(
                "stdin holds more than {max} bytes, the limit for {} points (raise it with \
                 --max-points N)",
                limits.max_points
            ),
        });
    }
    Ok(bytes)
}

/// Run a pure reader on a file, naming the file in its error.
pub(crate) fn read_path_with(
    path: &std::path::Path,
    limits: &Limits,
    read_bytes: fn(&[u8], &Limits) -> ReadResult,
) -> crate::Result<Records> {
    read_bytes_named(path, &read_file(path)?, limits, read_bytes)
}

/// Run a pure reader on the bytes of `path`, naming it in its error.
pub(crate) fn read_bytes_named(
    path: &std::path::Path,
    bytes: &[u8],
    limits: &Limits,
    read_bytes: fn(&[u8], &Limits) -> ReadResult,
) -> crate::Result<Records> {
    if bytes.is_empty() {
        return Err(crate::Error::Format {
            path: path.to_path_buf(),
            message: "the file is empty".into(),
        });
    }
    read_bytes(bytes, limits).map_err(|e| crate::Error::Format {
        path: path.to_path_buf(),
        message: clip_message(&e.message),
    })
}

/// Parse one decimal number of a text format, with the line for the error.
pub(crate) fn parse_number(token: &str, line: usize) -> Result<f64, FormatError> {
    token
        .parse::<f64>()
        .map_err(|_| FormatError::at_line(line, format!("`{}` is not a number", quote(token))))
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

/// The most characters of file content an error message quotes.
pub const MAX_QUOTED_CHARS: usize = 80;

/// `text` (file content) as an error message quotes it: at most [`MAX_QUOTED_CHARS`]
/// characters, control characters escaped, `...` when cut.
///
/// ```
/// use boxgrasp::input::quote;
/// assert_eq!(quote("1.0\t2"), "1.0\\t2");
/// assert_eq!(quote(&"a".repeat(1000)).len(), 83);
/// ```
pub fn quote(text: &str) -> String {
    let mut quoted = String::new();
    for (i, c) in text.chars().enumerate() {
        if i == MAX_QUOTED_CHARS {
            quoted += "...";
            break;
        }
        if c.is_control() {
            quoted.extend(c.escape_default());
        } else {
            quoted.push(c);
        }
    }
    quoted
}

/// A message that may quote file content (a reader's, a parsing crate's), on one line, with
/// each word [`quote`]d (so no run of content over [`MAX_QUOTED_CHARS`]) and at most
/// `3 * MAX_QUOTED_CHARS` characters in all.
///
/// ```
/// use boxgrasp::input::clip_message;
/// let garbage = "x".repeat(100_000);
/// let clipped = clip_message(&format!("line 1: `{garbage}`\n\tis not a number"));
/// assert!(clipped.starts_with("line 1: `xxx") && clipped.len() < 120, "{clipped}");
/// ```
pub fn clip_message(message: &str) -> String {
    let mut clipped = String::new();
    for word in message.split_whitespace() {
        if !clipped.is_empty() {
            clipped.push(' ');
        }
        clipped += &quote(word);
        if clipped.chars().count() > 3 * MAX_QUOTED_CHARS {
            clipped = clipped.chars().take(3 * MAX_QUOTED_CHARS).collect::<String>() + "...";
            break;
        }
    }
    clipped
}
