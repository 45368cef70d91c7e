//! The objects of a dataset run: a manifest file (one object a line, with optional per-object
//! `--units`, `--up` and `--mass` columns) or a glob, each object with its stable ID.

use std::collections::HashMap;
use std::path::{Path, PathBuf};

use super::glob;
use super::object_id::object_id;
use crate::error::{Error, Result};
use crate::input::{Units, UpAxis};

/// One object of a dataset.
#[derive(Clone, Debug, PartialEq)]
pub struct ManifestEntry {
    /// Its stable ID ([`object_id`] of `relative`): the folder `DIR/objects/ID/`.
    pub id: String,
    /// Its path relative to the manifest's folder as written (or to the glob's folder), or
    /// `builtin:NAME`.
    pub relative: String,
    /// What to read: the path joined to the manifest's folder, or `builtin:NAME`.
    pub source: String,
    /// Its line in the manifest (1-based; 0 for an object of a glob).
    pub line: usize,
    /// `--units` of this object (overrides the run's).
    pub units: Option<Units>,
    /// `--up` of this object (overrides the run's).
    pub up: Option<UpAxis>,
    /// `--mass` of this object, kg (overrides the run's).
    pub mass_kg: Option<f64>,
}

/// The objects of a run, in the manifest's order, IDs unique.
#[derive(Clone, Debug, PartialEq)]
pub struct Manifest {
    /// Where the list came from (the manifest's path or the glob), for messages.
    pub origin: String,
    /// One entry per object, in the manifest's order.
    pub entries: Vec<ManifestEntry>,
}

impl Manifest {
    /// The manifest file `text` names, or the files of the glob `text` when no such file exists
    /// and it holds a wildcard.
    ///
    /// # Errors
    /// As [`Manifest::parse`]; no such file; a glob that matches nothing.
    pub fn open(text: &str) -> Result<Manifest> {
        let path = Path::new(text);
        if !path.exists() && glob::is_glob(text) {
            return Self::from_glob(text);
        }
        let bytes = crate::input::read_file(path).map_err(|e| match e {
            Error::Io { path, message } => Error::Io {
                path,
                message: format!(
                    "{message} (give a manifest file, one object a line, or a glob such as \
                     'scans/**/*.ply' in quotes)"
                ),
            },
            other => other,
        })?;
        let text = String::from_utf8(bytes).map_err(|_| Error::Format {
            path: path.to_path_buf(),
            message: "is not UTF-8 text: a manifest lists one object path a line".into(),
        })?;
        let folder = match path.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        Self::parse(&text, &folder, path)
    }

    /// The files matching `pattern`, sorted by their path under the glob's folder.
    ///
    /// # Errors
    /// The glob's folder cannot be read, or nothing matches.
    pub fn from_glob(pattern: &str) -> Result<Manifest> {
        let (base, files) = glob::expand(pattern)?;
        if files.is_empty() {
            return Err(Error::Io {
                path: base,
                message: format!("the glob `{pattern}` matches no file: nothing to do"),
            });
        }
        let entries = files
            .into_iter()
            .map(|(relative, path)| ManifestEntry {
                id: object_id(&relative),
                source: path.to_string_lossy().into_owned(),
                relative,
                line: 0,
                units: None,
                up: None,
                mass_kg: None,
            })
            .collect();
        let manifest = Manifest { origin: pattern.to_string(), entries };
        manifest.check_unique(Path::new(pattern))?;
        Ok(manifest)
    }

    /// Parse a manifest: one object a line, a path relative to `folder` (or absolute) or
    /// `builtin:NAME`, then optionally `--units mm|m`, `--up AXIS` and `--mass KG`; blank
    /// lines and lines starting with `#` are skipped. The path is everything before the first
    /// ` --`, so it may hold spaces. `path` names the manifest in messages.
    ///
    /// ```
    /// use boxgrasp::dataset::Manifest;
    /// let text = "# kitchen\nbuiltin:mug\nycb/002_can/google_16k/textured.obj --units m --mass 0.41\n";
    /// let m = Manifest::parse(text, "data".as_ref(), "list.txt".as_ref())?;
    /// assert_eq!(m.entries[1].id, "ycb__002_can__google_16k__textured.obj");
    /// assert_eq!(m.entries[1].source, "data/ycb/002_can/google_16k/textured.obj");
    /// assert_eq!((m.entries[1].line, m.entries[1].mass_kg), (3, Some(0.41)));
    /// # Ok::<(), boxgrasp::Error>(())
    /// ```
    ///
    /// # Errors
    /// No object at all, an unknown or malformed column, or two lines of the same object (the
    /// message names both lines).
    pub fn parse(text: &str, folder: &Path, path: &Path) -> Result<Manifest> {
        let fail = |line: usize, message: String| Error::Format {
            path: path.to_path_buf(),
            message: format!("line {line}: {message}"),
        };
        let mut entries = Vec::new();
        for (i, raw) in text.lines().enumerate() {
            let line = i + 1;
            let trimmed = raw.trim();
            if trimmed.is_empty() || trimmed.starts_with('#') {
                continue;
            }
            let (object, columns) = match trimmed.find(" --") {
                Some(at) => (trimmed[..at].trim_end(), &trimmed[at + 1..]),
                None => (trimmed, ""),
            };
            let mut entry = entry_of(object, folder, line);
            let mut words = columns.split_whitespace();
            while let Some(flag) = words.next() {
                let mut value =
                    || words.next().ok_or_else(|| fail(line, format!("{flag} needs a value")));
                match flag {
                    "--units" => {
                        entry.units = Some(match value()? {
                            "mm" => Units::Millimetres,
                            "m" => Units::Metres,
                            other => {
                                return Err(fail(line, format!("--units `{other}`: use mm or m")));
                            }
                        });
                    }
                    "--up" => {
                        let v = value()?;
                        entry.up =
                            Some(v.parse().map_err(|e: String| fail(line, format!("--up {e}")))?);
                    }
                    "--mass" => {
                        let v = value()?;
                        let kg: f64 = v.parse().map_err(|_| {
                            fail(line, format!("--mass `{v}`: give the object's mass in kg"))
                        })?;
                        if !(kg.is_finite() && kg > 0.0) {
                            return Err(fail(
                                line,
                                format!("--mass {v}: give a positive mass, kg"),
                            ));
                        }
                        entry.mass_kg = Some(kg);
                    }
                    other => {
                        return Err(fail(
                            line,
                            format!(
                                "unknown column `{other}`: a line is a path, then optionally \
                                 --units mm|m, --up AXIS, --mass KG"
                            ),
                        ));
                    }
                }
            }
            entries.push(entry);
        }
        if entries.is_empty() {
            return Err(Error::Format {
                path: path.to_path_buf(),
                message: "lists no object: give one path (or builtin:NAME) a line".into(),
            });
        }
        let manifest = Manifest { origin: path.display().to_string(), entries };
        manifest.check_unique(path)?;
        Ok(manifest)
    }

    /// Two entries of one object (the same path as written, after `./` and `\` are
    /// normalised) or of one ID are refused, naming both lines.
    fn check_unique(&self, path: &Path) -> Result<()> {
        let mut seen: HashMap<&str, &ManifestEntry> = HashMap::new();
        for e in &self.entries {
            if let Some(first) = seen.insert(&e.id, e) {
                let what = if normalised(&first.relative) == normalised(&e.relative) {
                    format!("`{}` is listed twice", e.relative)
                } else {
                    format!("`{}` and `{}` get the same ID {}", first.relative, e.relative, e.id)
                };
                let lines = if e.line > 0 {
                    format!("lines {} and {}: ", first.line, e.line)
                } else {
                    String::new()
                };
                return Err(Error::Format {
                    path: path.to_path_buf(),
                    message: format!("{lines}{what}: remove one (no object was run)"),
                });
            }
        }
        Ok(())
    }

    /// The entry of `id`.
    pub fn get(&self, id: &str) -> Option<&ManifestEntry> {
        self.entries.iter().find(|e| e.id == id)
    }
}

/// A path as written, without `./` parts and with `/` between parts.
fn normalised(relative: &str) -> String {
    relative.split(['/', '\\']).filter(|p| !p.is_empty() && *p != ".").collect::<Vec<_>>().join("/")
}

/// The entry of `object` (as written on `line`) in a manifest of `folder`.
fn entry_of(object: &str, folder: &Path, line: usize) -> ManifestEntry {
    let (relative, source) = if object.starts_with("builtin:") {
        (object.to_string(), object.to_string())
    } else {
        let path = Path::new(object);
        let relative = match path.strip_prefix(folder) {
            Ok(inside) if path.is_absolute() => inside.to_string_lossy().into_owned(),
            _ => object.to_string(),
        };
        let source = if path.is_absolute() { path.to_path_buf() } else { folder.join(path) };
        (relative, source.to_string_lossy().into_owned())
    };
    ManifestEntry {
        id: object_id(&relative),
        relative,
        source,
        line,
        units: None,
        up: None,
        mass_kg: None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Manifest> {
        Manifest::parse(text, Path::new("/data"), Path::new("list.txt"))
    }

    #[test]
    fn columns_comments_and_paths_with_spaces() {
        let m = parse(
            "# comment\n\n  builtin:mug\nmy scans/cup 1.ply --units mm --up -y\n\
             /data/a/b.stl --mass 0.2\n/elsewhere/c.stl\n",
        )
        .unwrap();
        let ids: Vec<&str> = m.entries.iter().map(|e| e.id.as_str()).collect();
        assert_eq!(ids[0], "builtin_mug");
        assert!(ids[1].starts_with("my_scans__cup_1.ply-"), "{}", ids[1]);
        assert_eq!(ids[2], "a__b.stl");
        assert_eq!(ids[3], "elsewhere__c.stl");
        assert_eq!(m.entries[1].source, "/data/my scans/cup 1.ply");
        assert_eq!(m.entries[1].units, Some(Units::Millimetres));
        assert_eq!(m.entries[1].up, Some(UpAxis::Given(crate::Vec3::NEG_Y)));
        assert_eq!(m.entries[2].mass_kg, Some(0.2));
        assert_eq!(m.entries.iter().map(|e| e.line).collect::<Vec<_>>(), [3, 4, 5, 6]);
    }

    #[test]
    fn bad_manifests_say_which_line_and_what_to_do() {
        let e = parse("# nothing\n\n").unwrap_err().to_string();
        assert!(e.contains("lists no object"), "{e}");
        let e = parse("a.stl\nb.stl\n./a.stl\n").unwrap_err().to_string();
        assert!(e.contains("lines 1 and 3") && e.contains("listed twice"), "{e}");
        let e = parse("a.stl --units cm\n").unwrap_err().to_string();
        assert!(e.contains("line 1") && e.contains("mm or m"), "{e}");
        let e = parse("a.stl --mass -1\n").unwrap_err().to_string();
        assert!(e.contains("positive mass"), "{e}");
        let e = parse("a.stl --mass\n").unwrap_err().to_string();
        assert!(e.contains("needs a value"), "{e}");
        let e = parse("a.stl --colour red\n").unwrap_err().to_string();
        assert!(e.contains("unknown column"), "{e}");
        let e = parse("a.stl --up sideways\n").unwrap_err().to_string();
        assert!(e.contains("--up"), "{e}");
    }
}
