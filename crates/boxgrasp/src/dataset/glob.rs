//! Objects named by a glob (`scans/**/*.ply`), for a dataset without a manifest file: `*` and
//! `?` within one path part, `[abc]`/`[a-z]` classes, `**` for any number of folders. As a
//! shell does, a wildcard does not match a leading `.`. The matches come sorted by their path,
//! so the same files give the same list on every machine.

use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Deepest folder level searched under the glob's folder (a guard against link loops).
const MAX_DEPTH: usize = 32;

/// Whether `text` holds a glob wildcard.
pub fn is_glob(text: &str) -> bool {
    text.contains(['*', '?', '['])
}

/// The files matching `pattern`: each its path relative to the glob's folder (the parts
/// before the first wildcard), `/`-separated, and its path to open; sorted by the former.
///
/// # Errors
/// The glob's folder cannot be read.
pub fn expand(pattern: &str) -> Result<(PathBuf, Vec<(String, PathBuf)>)> {
    let parts: Vec<&str> = pattern.split('/').collect();
    let literal = parts.iter().take_while(|p| !is_glob(p)).count();
    let base_text = parts[..literal].join("/");
    let base = match (base_text.as_str(), pattern.starts_with('/')) {
        ("", true) => PathBuf::from("/"),
        ("", false) => PathBuf::from("."),
        (text, _) => PathBuf::from(text),
    };
    let rest: Vec<&str> = parts[literal..].iter().copied().filter(|p| !p.is_empty()).collect();
    let mut found = Vec::new();
    if !base.is_dir() {
        return Err(Error::Io {
            path: base,
            message: format!("is not a folder, so the glob `{pattern}` matches nothing"),
        });
    }
    walk(&base, "", &rest, 0, &mut found)?;
    found.sort();
    found.dedup();
    let files = found.into_iter().map(|rel| (rel.clone(), base.join(&rel))).collect();
    Ok((base, files))
}

/// Match `rest` (pattern parts) against the entries under `dir` (at `rel` from the base).
fn walk(dir: &Path, rel: &str, rest: &[&str], depth: usize, out: &mut Vec<String>) -> Result<()> {
    let Some((&first, tail)) = rest.split_first() else { return Ok(()) };
    if depth > MAX_DEPTH {
        return Ok(());
    }
    if first == "**" {
        // Zero folders, then one more folder and `**` again.
        walk(dir, rel, tail, depth, out)?;
    }
    let entries = std::fs::read_dir(dir)
        .map_err(|e| Error::Io { path: dir.to_path_buf(), message: format!("cannot list: {e}") })?;
    for entry in entries.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        let path = entry.path();
        let child = if rel.is_empty() { name.clone() } else { format!("{rel}/{name}") };
        if first == "**" {
            if path.is_dir() && !name.starts_with('.') {
                walk(&path, &child, rest, depth + 1, out)?;
            }
        } else if matches(first, &name) {
            if tail.is_empty() {
                if path.is_file() {
                    out.push(child);
                }
            } else if path.is_dir() {
                walk(&path, &child, tail, depth + 1, out)?;
            }
        }
    }
    Ok(())
}

/// Whether one path part `name` matches the pattern part `pattern`.
pub fn matches(pattern: &str, name: &str) -> bool {
    let p: Vec<char> = pattern.chars().collect();
    let n: Vec<char> = name.chars().collect();
    if n.first() == Some(&'.') && p.first() != Some(&'.') {
        return false;
    }
    match_from(&p, &n)
}

fn match_from(p: &[char], n: &[char]) -> bool {
    match p.split_first() {
        None => n.is_empty(),
        Some(('*', rest)) => (0..=n.len()).any(|skip| match_from(rest, &n[skip..])),
        Some(('?', rest)) => !n.is_empty() && match_from(rest, &n[1..]),
        Some(('[', rest)) => {
            let Some(close) = rest.iter().skip(1).position(|&c| c == ']').map(|i| i + 1) else {
                return n.first() == Some(&'[') && match_from(rest, &n[1..]);
            };
            let Some(&c) = n.first() else { return false };
            let (negate, class) = match rest[..close].split_first() {
                Some(('!' | '^', class)) => (true, class),
                _ => (false, &rest[..close]),
            };
            let mut hit = false;
            let mut i = 0;
            while i < class.len() {
                if i + 2 < class.len() && class[i + 1] == '-' {
                    hit |= class[i] <= c && c <= class[i + 2];
                    i += 3;
                } else {
                    hit |= class[i] == c;
                    i += 1;
                }
            }
            hit != negate && match_from(&rest[close + 1..], &n[1..])
        }
        Some((&c, rest)) => n.first() == Some(&c) && match_from(rest, &n[1..]),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_scratch::scratch_dir;

    #[test]
    fn wildcards_match_within_a_part() {
        assert!(matches("*.obj", "textured.obj"));
        assert!(!matches("*.obj", "textured.obj.bak"));
        assert!(!matches("*.obj", ".hidden.obj"));
        assert!(matches("mug?.stl", "mug2.stl"));
        assert!(matches("[a-c]*", "bowl"));
        assert!(!matches("[!a-c]*", "bowl"));
        assert!(matches("x[", "x["));
    }

    #[test]
    fn a_glob_finds_files_in_nested_folders_sorted() {
        let dir = scratch_dir("glob");
        for f in ["b/google_16k/textured.obj", "a/google_16k/textured.obj", "a/other.ply", "c.obj"]
        {
            let path = dir.join(f);
            std::fs::create_dir_all(path.parent().unwrap()).unwrap();
            std::fs::write(path, b"").unwrap();
        }
        let pattern = format!("{}/**/*.obj", dir.display());
        let (base, files) = expand(&pattern).unwrap();
        assert_eq!(base, dir);
        let rel: Vec<&str> = files.iter().map(|(r, _)| r.as_str()).collect();
        assert_eq!(rel, ["a/google_16k/textured.obj", "b/google_16k/textured.obj", "c.obj"]);
        let (_, files) = expand(&format!("{}/*/google_16k/*.obj", dir.display())).unwrap();
        assert_eq!(files.len(), 2);
        assert!(expand(&format!("{}/missing/*.obj", dir.display())).is_err());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
