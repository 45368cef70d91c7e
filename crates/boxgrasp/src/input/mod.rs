//! Reading objects: file formats (each into plain [`Records`]), built-in objects made in code, and
//! the one place ([`load`]) that turns records into a clean, metric [`Object`].

mod builtin;
mod convert;
mod in_memory;
mod lzf;
mod mesh;
pub mod obj;
mod object;
pub mod pcd;
pub mod ply;
mod read_from;
mod records;
pub mod resting_pose;
mod sampling;
mod shapes;
pub mod shl;
pub mod stl;
mod units;
pub mod xyz;

use builtin::builtin_names;
pub use builtin::{BUILTINS, builtin};
pub use in_memory::{MESH_SOURCE, POINTS_SOURCE};
pub use object::{Object, TriMesh, Units};
pub use read_from::ReadFrom;
pub use records::{DEFAULT_MAX_LINE_BYTES, DEFAULT_MAX_POINTS, FormatError, Limits, Records};
pub use records::{MAX_QUOTED_CHARS, clip_message, max_stdin_bytes, quote, read_file};
pub use sampling::sample_surface;

use crate::error::Result;
use crate::math::Vec3;

/// The object's up direction, given or found.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum UpAxis {
    /// A given unit direction in the file's frame.
    Given(Vec3),
    /// Find the resting pose: the most stable convex-hull facet (method.md section 1). For a
    /// built-in object: its base (+z).
    Auto,
}

impl std::str::FromStr for UpAxis {
    type Err = String;

    /// `x`, `y`, `z`, `-x`, `-y`, `-z`, `auto`, or any vector `X,Y,Z` (normalised).
    fn from_str(s: &str) -> std::result::Result<Self, String> {
        if s.contains(',') {
            let parts: Vec<f64> = s
                .split(',')
                .map(|p| p.trim().parse::<f64>())
                .collect::<std::result::Result<_, _>>()
                .map_err(|_| format!("`{s}` is not a vector X,Y,Z of three numbers"))?;
            let v = match parts[..] {
                [x, y, z] => Vec3::new(x, y, z),
                _ => return Err(format!("`{s}` is not a vector X,Y,Z of three numbers")),
            };
            if !(v.is_finite() && v.length() > 1e-9) {
                return Err(format!("`{s}` is not a direction: give a finite, non-zero vector"));
            }
            return Ok(UpAxis::Given(v.normalize()));
        }
        Ok(match s.trim().to_ascii_lowercase().as_str() {
            "auto" => UpAxis::Auto,
            "x" | "+x" => UpAxis::Given(Vec3::X),
            "y" | "+y" => UpAxis::Given(Vec3::Y),
            "z" | "+z" => UpAxis::Given(Vec3::Z),
            "-x" => UpAxis::Given(Vec3::NEG_X),
            "-y" => UpAxis::Given(Vec3::NEG_Y),
            "-z" => UpAxis::Given(Vec3::NEG_Z),
            other => {
                return Err(format!(
                    "`{other}` is not an up axis: use x, y, z, -x, -y, -z, auto or a vector X,Y,Z"
                ));
            }
        })
    }
}

/// How to turn a file (or `builtin:NAME`) into an [`Object`].
#[derive(Clone, Debug, PartialEq)]
pub struct LoadOptions {
    /// `None`: guess from the object's size (and say so in a warning).
    pub units: Option<Units>,
    /// Which way is up in the file's frame, or `Auto` to find the resting pose; the object
    /// frame's +z is then this direction.
    pub up: UpAxis,
    /// For a mesh: replace the vertices by this many area-weighted surface samples.
    pub sample_points: Option<usize>,
    /// Seed of every random choice while loading.
    pub seed: u64,
    /// The most points a file may hold (PLY vertices, PCD points, STL triangles, point lines
    /// of a text format); more is an error before decoding. Default [`DEFAULT_MAX_POINTS`].
    pub max_points: u64,
    /// The file's format; `None`: by its extension, or for stdin by its content.
    pub format: Option<Format>,
}

impl LoadOptions {
    /// The bounds the readers work within.
    pub fn limits(&self) -> Limits {
        Limits { max_points: self.max_points, ..Limits::default() }
    }
}

impl Default for LoadOptions {
    fn default() -> Self {
        Self {
            units: None,
            up: UpAxis::Given(Vec3::Z),
            sample_points: None,
            seed: 0,
            max_points: DEFAULT_MAX_POINTS,
            format: None,
        }
    }
}

/// An object and what the user should know about how it was read.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// The object read.
    pub object: Object,
    /// The units the file was read in (for points in memory: the units given or guessed).
    pub units_assumed: Units,
    /// Whether the units were guessed from the object's size rather than given.
    pub units_guessed: bool,
    /// Non-finite points dropped while reading.
    pub dropped_non_finite: usize,
    /// Human-readable notes: units guessed, points dropped...
    pub warnings: Vec<String>,
    /// What the object was read from: a file format, a built-in, or points or a mesh in memory.
    pub read_from: ReadFrom,
}

/// The file extensions [`load`] reads.
pub const EXTENSIONS: &[&str] = &["ply", "pcd", "stl", "obj", "xyz", "shl"];

/// A file format [`load`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// PLY, ascii or binary: vertices, and faces when present.
    Ply,
    /// PCL's point clouds: `ascii`, `binary` or `binary_compressed`.
    Pcd,
    /// STL triangles, ascii or binary (duplicate vertices merged).
    Stl,
    /// Wavefront OBJ: `v` and `f` lines.
    Obj,
    /// One `x y z` per line. Also `.txt`.
    Xyz,
    /// The paper's object files: a point count, then `x y z` per line, metres.
    Shl,
}

impl Format {
    /// The format's usual file extension, lowercase (`ply`, `pcd`, `stl`, `obj`, `xyz`, `shl`).
    pub fn name(self) -> &'static str {
        match self {
            Format::Ply => "ply",
            Format::Pcd => "pcd",
            Format::Stl => "stl",
            Format::Obj => "obj",
            Format::Xyz => "xyz",
            Format::Shl => "shl",
        }
    }

    /// The format of a file extension (case-insensitive), `None` for any other.
    pub fn from_extension(extension: &str) -> Option<Self> {
        Some(match extension.to_ascii_lowercase().as_str() {
            "ply" => Format::Ply,
            "pcd" => Format::Pcd,
            "stl" => Format::Stl,
            "obj" => Format::Obj,
            "xyz" | "txt" => Format::Xyz,
            "shl" => Format::Shl,
            _ => return None,
        })
    }

    /// The format told by the content, for stdin: PLY (`ply` magic), PCD (`# .PCD` or a
    /// `VERSION`/`FIELDS` first line), STL (binary: its length matches its triangle count;
    /// ascii: `solid` ... `facet`) and OBJ (a first keyword `v`, `vn`, `vt`, `f`, `o`, `g`,
    /// `mtllib`...). XYZ and SHL are bare numbers with no mark of their own: `None`, so they
    /// need the format named (`--format`).
    ///
    /// ```
    /// use boxgrasp::input::Format;
    /// assert_eq!(Format::sniff(b"ply\nformat ascii 1.0\n"), Some(Format::Ply));
    /// assert_eq!(Format::sniff(b"# made by hand\nv 0 0 0\n"), Some(Format::Obj));
    /// assert_eq!(Format::sniff(b"0 0 0\n1 0 0\n"), None);
    /// ```
    pub fn sniff(bytes: &[u8]) -> Option<Self> {
        if bytes.starts_with(b"ply\n") || bytes.starts_with(b"ply\r\n") {
            return Some(Format::Ply);
        }
        if bytes.len() >= 84 {
            let count = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]);
            if 84 + 50 * u64::from(count) == bytes.len() as u64 {
                return Some(Format::Stl);
            }
        }
        let head = &bytes[..bytes.len().min(4096)];
        let text = String::from_utf8_lossy(head);
        if text.trim_start().starts_with("solid") && text.contains("facet") {
            return Some(Format::Stl);
        }
        if text.starts_with("# .PCD") {
            return Some(Format::Pcd);
        }
        let first = text
            .lines()
            .map(str::trim)
            .find(|l| !l.is_empty() && !l.starts_with('#'))?
            .split_whitespace()
            .next()?;
        match first {
            "VERSION" | "FIELDS" => Some(Format::Pcd),
            "v" | "vn" | "vt" | "f" | "o" | "g" | "s" | "mtllib" | "usemtl" => Some(Format::Obj),
            _ => None,
        }
    }

    fn reader(self) -> fn(&[u8], &Limits) -> records::ReadResult {
        match self {
            Format::Ply => ply::read_bytes_with,
            Format::Pcd => pcd::read_bytes_with,
            Format::Stl => stl::read_bytes_with,
            Format::Obj => obj::read_bytes_with,
            Format::Xyz => xyz::read_bytes_with,
            Format::Shl => shl::read_bytes_with,
        }
    }
}

/// Read a file into records, choosing the reader by extension, within `limits`.
///
/// # Errors
/// A missing or empty file, a path that is not a regular file (a folder, device, FIFO or
/// socket), a file that grows while read, an unknown extension, a malformed file, more points
/// than `limits` allow, a text line longer than they allow.
pub fn read_records(path: &std::path::Path, limits: &Limits) -> Result<Records> {
    read_records_as(path, None, limits)
}

/// As [`read_records`], with the format given (`None`: by extension). `-` reads stdin, whose
/// format is given or told by its content ([`Format::sniff`]).
///
/// # Errors
/// As [`read_records`]; for stdin, more than [`max_stdin_bytes`] bytes, or a content
/// whose format cannot be told and was not given.
pub fn read_records_as(
    path: &std::path::Path,
    format: Option<Format>,
    limits: &Limits,
) -> Result<Records> {
    let (bytes, format) = read_source(path, format, limits)?;
    parse_records(path, &bytes, format, limits)
}

/// The records of the bytes of `path` in `format`, naming `path` in an error.
pub(crate) fn parse_records(
    path: &std::path::Path,
    bytes: &[u8],
    format: Format,
    limits: &Limits,
) -> Result<Records> {
    records::read_bytes_named(path, bytes, limits, format.reader())
}

/// The bytes of `path` (`-`: stdin) and their format: `format` when given, else by extension,
/// else (stdin) by content. As [`read_records_as`] before parsing, for readers that also want
/// what the records leave out (a PCD's sensor header).
///
/// # Errors
/// As [`read_records_as`], but for the parsing.
pub(crate) fn read_source(
    path: &std::path::Path,
    format: Option<Format>,
    limits: &Limits,
) -> Result<(Vec<u8>, Format)> {
    if path.as_os_str() == "-" {
        let bytes = records::read_stdin(limits)?;
        let format =
            format.or_else(|| Format::sniff(&bytes)).ok_or_else(|| crate::Error::Format {
                path: path.to_path_buf(),
                message: "cannot tell the format of stdin from its content (PLY, PCD, STL and \
                          OBJ can be told; XYZ and SHL cannot): give it with --format"
                    .into(),
            })?;
        return Ok((bytes, format));
    }
    // A device or FIFO is named as such, whatever its name.
    records::regular_file(path)?;
    let extension = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let Some(format) = format.or_else(|| extension.as_deref().and_then(Format::from_extension))
    else {
        return Err(crate::Error::Format {
            path: path.to_path_buf(),
            message: format!(
                "{}: boxgrasp reads .{} files, or builtin:NAME (or give the format with --format)",
                match extension {
                    Some(e) => format!("unknown extension `.{e}`"),
                    None => "no file extension".to_string(),
                },
                EXTENSIONS.join(" .")
            ),
        });
    };
    Ok((records::read_file(path)?, format))
}

/// Read `source` (a file path, `-` for stdin, or `builtin:NAME`) into a clean, metric object.
///
/// # Errors
/// A missing, empty, truncated or malformed file; a path that is not a regular file; more points
/// than [`LoadOptions::max_points`]; a text line over [`DEFAULT_MAX_LINE_BYTES`]; an unusable object (no finite points, fewer
/// than 4 distinct points, all on a line, units that cannot be right, an up direction that
/// cannot be found).
///
/// ```
/// use boxgrasp::input::{load, LoadOptions, UpAxis};
/// let loaded = load("builtin:mug", &LoadOptions { up: UpAxis::Auto, ..LoadOptions::default() }).unwrap();
/// let (lo, hi) = loaded.object.bounds();
/// assert!((hi.z - lo.z - 0.10).abs() < 1e-9);
/// assert_eq!(loaded.object.up, boxgrasp::Vec3::Z);
/// ```
pub fn load(source: &str, options: &LoadOptions) -> Result<Loaded> {
    if let Some(name) = source.strip_prefix("builtin:") {
        let mesh = builtin(name).ok_or_else(|| crate::Error::Object {
            object: source.to_string(),
            message: match name {
                "list" => format!("the built-in objects are {}", builtin_names()),
                _ => {
                    format!("no such built-in object; the built-in objects are {}", builtin_names())
                }
            },
        })?;
        let records = Records {
            positions: mesh.vertices.iter().map(|v| v.to_array()).collect(),
            triangles: mesh.triangles,
            units: Some(Units::Metres),
        };
        // Built-ins are made in metres, base down: `auto` is their +z.
        let options = LoadOptions {
            units: None,
            up: match options.up {
                UpAxis::Auto => UpAxis::Given(Vec3::Z),
                given => given,
            },
            ..options.clone()
        };
        return convert::to_object(source, records, ReadFrom::Builtin, &options);
    }
    let path = std::path::Path::new(source);
    let limits = options.limits();
    let (bytes, format) = read_source(path, options.format, &limits)?;
    let records = parse_records(path, &bytes, format, &limits)?;
    drop(bytes);
    convert::to_object(source, records, ReadFrom::File(format), options)
}
