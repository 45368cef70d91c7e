//! What every JSON file boxgrasp writes shares: a `schema_version`, checked before anything
//! else is read, so that a file of another layout is refused with what to do rather than
//! misread.

use std::path::Path;

use serde::Serialize;
use serde::de::DeserializeOwned;

use crate::error::{Error, Result};

/// A JSON file boxgrasp writes and may read back. Its layout is versioned: a change that an
/// older reader would misread raises [`OutputFile::SCHEMA_VERSION`], and its JSON Schema is
/// `docs/schema/{SCHEMA_NAME}.schema.json`.
pub trait OutputFile: Serialize + DeserializeOwned {
    /// What the file is, in messages: `grasps file`.
    const KIND: &'static str;
    /// The command that writes it, in messages: `boxgrasp plan`.
    const WRITTEN_BY: &'static str;
    /// The layout version this boxgrasp writes and reads.
    const SCHEMA_VERSION: u32;
    /// The schema's name in `docs/schema/`: `plan`.
    const SCHEMA_NAME: &'static str;
    /// The version this file carries.
    fn schema_version(&self) -> u32;
}

/// Only the version, read before the rest.
#[derive(serde::Deserialize)]
struct Version {
    schema_version: Option<serde_json::Number>,
}

/// Parse `text`, a file of kind `T` named `origin` in messages: its `schema_version` first.
///
/// ```
/// use boxgrasp::output::{PlanFile, parse_output_file};
/// let e = parse_output_file::<PlanFile>(r#"{"schema_version": 7}"#, "a.json").unwrap_err();
/// assert!(e.to_string().contains("schema_version 7"), "{e}");
/// ```
///
/// # Errors
/// Not JSON, no `schema_version`, a version this boxgrasp does not read (the message says to
/// write the file again, or to use the boxgrasp that wrote it), or a field that does not fit.
pub fn parse_output_file<T: OutputFile>(text: &str, origin: &str) -> Result<T> {
    let fail = |message: String| Error::File { message: format!("{origin}: {message}") };
    let write_again = format!("write it again with `{}`", T::WRITTEN_BY);
    let version: Version = serde_json::from_str(text).map_err(|e| {
        fail(format!(
            "not a {} written by `{}`: {}",
            T::KIND,
            T::WRITTEN_BY,
            crate::input::clip_message(&e.to_string())
        ))
    })?;
    match version.schema_version {
        None => {
            return Err(fail(format!(
                "has no `schema_version`: not a {} of this boxgrasp (older files had none); \
                 {write_again}",
                T::KIND
            )));
        }
        Some(v) if v.as_u64() != Some(u64::from(T::SCHEMA_VERSION)) => {
            let newer = v.as_u64().is_some_and(|v| v > u64::from(T::SCHEMA_VERSION));
            return Err(fail(format!(
                "schema_version {} is not the one this boxgrasp {} reads ({}): {}",
                crate::input::clip_message(&v.to_string()),
                env!("CARGO_PKG_VERSION"),
                T::SCHEMA_VERSION,
                if newer {
                    format!("the file is from a newer boxgrasp; update boxgrasp, or {write_again}")
                } else {
                    write_again.clone()
                }
            )));
        }
        Some(_) => {}
    }
    serde_json::from_str(text).map_err(|e| {
        fail(format!(
            "not a {} written by `{}`: {}",
            T::KIND,
            T::WRITTEN_BY,
            crate::input::clip_message(&e.to_string())
        ))
    })
}

/// Read the file `path` (bounded as every input is: a regular file only) as a `T`.
///
/// # Errors
/// As [`crate::input::read_file`], not UTF-8, and as [`parse_output_file`].
pub fn read_output_file<T: OutputFile>(path: &Path) -> Result<T> {
    let bytes = crate::input::read_file(path)?;
    let text = String::from_utf8(bytes).map_err(|_| Error::File {
        message: format!("{}: not a {}: not UTF-8 text", path.display(), T::KIND),
    })?;
    parse_output_file(&text, &path.display().to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::PlanFile;

    #[test]
    fn a_missing_or_unknown_schema_version_is_refused_with_what_to_do() {
        let parse = |text: &str| parse_output_file::<PlanFile>(text, "g.json").unwrap_err();
        let e = parse("{}").to_string();
        assert!(e.contains("no `schema_version`") && e.contains("boxgrasp plan"), "{e}");
        let e = parse(r#"{"schema_version": 3}"#).to_string();
        assert!(e.contains("schema_version 3") && e.contains("update boxgrasp"), "{e}");
        let e = parse(r#"{"schema_version": 1}"#).to_string();
        assert!(e.contains("schema_version 1") && e.contains("write it again"), "{e}");
        let e = parse(r#"{"schema_version": 1.5}"#).to_string();
        assert!(e.contains("schema_version 1.5"), "{e}");
        let e = parse(r#"{"schema_version": 2}"#).to_string();
        assert!(e.contains("not a grasps file") && e.contains("missing field"), "{e}");
        let e = parse("[1, 2").to_string();
        assert!(e.starts_with("g.json: not a grasps file"), "{e}");
    }
}
