//! An object's ID in a dataset: its path relative to the manifest (or the glob's folder),
//! sanitised into one folder name, so that `a/google_16k/textured.obj` and
//! `b/google_16k/textured.obj` stay two objects (a file stem alone would make them one).

use super::hash::fnv1a64;

/// Longest ID kept as is; longer ones are cut and get the hash suffix (a folder name may hold
/// 255 bytes on common file systems).
const MAX_READABLE_BYTES: usize = 120;

/// The ID of the object at `relative` (a path relative to the manifest's folder, with `/` or
/// `\` between its parts, or `builtin:NAME`).
///
/// Parts are joined by `__`; characters other than ASCII letters, digits, `.`, `_` and `-`
/// become `_`; `.` parts are dropped and `..` becomes `up`. When that lost anything (a
/// character replaced, a part holding `__` or starting with `.`, more than 120 bytes), the ID
/// ends in `-` and 8 hex digits of the FNV-1a hash of `relative`, so that two paths that
/// sanitise alike still get two IDs (a readable path that looks like a built-in's ID,
/// `builtin_*`, or a hashed one gets the suffix too). The ID depends on `relative` alone: the same on every
/// machine and whatever else the manifest lists.
///
/// ```
/// use boxgrasp::dataset::object_id;
/// assert_eq!(object_id("002_can/google_16k/textured.obj"), "002_can__google_16k__textured.obj");
/// assert_eq!(object_id("builtin:mug"), "builtin_mug");
/// assert_ne!(object_id("a b/x.obj"), object_id("a_b/x.obj"));
/// assert!(object_id("a b/x.obj").starts_with("a_b__x.obj-"));
/// ```
pub fn object_id(relative: &str) -> String {
    if let Some(name) = relative.strip_prefix("builtin:")
        && !name.is_empty()
        && name.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
    {
        return format!("builtin_{name}");
    }
    let mut lossy = false;
    let mut parts = Vec::new();
    for part in relative.split(['/', '\\']) {
        match part {
            "" | "." => continue,
            ".." => {
                parts.push("up".to_string());
                lossy = true;
                continue;
            }
            _ => {}
        }
        let clean: String = part
            .chars()
            .map(|c| {
                if c.is_ascii_alphanumeric() || matches!(c, '.' | '_' | '-') {
                    c
                } else {
                    lossy = true;
                    '_'
                }
            })
            .collect();
        if clean.contains("__") || clean.starts_with('.') || clean.ends_with('_') {
            lossy = true;
        }
        parts.push(clean.trim_start_matches('.').to_string());
    }
    let mut id = parts.join("__");
    if id.is_empty() {
        id = "object".into();
        lossy = true;
    }
    // Forms only builtins and hashed IDs take are never left to a readable path.
    if id.starts_with("builtin_") || looks_hashed(&id) {
        lossy = true;
    }
    if id.len() > MAX_READABLE_BYTES {
        id.truncate(MAX_READABLE_BYTES);
        lossy = true;
    }
    if lossy {
        id = format!("{id}-{:08x}", fnv1a64(relative.as_bytes()) >> 32);
    }
    id
}

/// Ends in `-` and 8 hex digits, the suffix of an ID that lost something.
fn looks_hashed(id: &str) -> bool {
    let b = id.as_bytes();
    b.len() > 9 && b[b.len() - 9] == b'-' && b[b.len() - 8..].iter().all(u8::is_ascii_hexdigit)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_one_safe_folder_name_and_differ_for_paths_that_differ() {
        let safe = |id: &str| {
            !id.is_empty()
                && !id.starts_with('.')
                && id.bytes().all(|b| b.is_ascii_alphanumeric() || b"._-".contains(&b))
        };
        let paths = [
            "mug.stl",
            "mug.ply",
            "a/textured.obj",
            "b/textured.obj",
            "a b/textured.obj",
            "a_b/textured.obj",
            "a__b/textured.obj",
            "a/_b/textured.obj",
            "../x.obj",
            "up/x.obj",
            ".hidden/x.obj",
            "hidden/x.obj",
            "ünïcode/x.obj",
            "C:\\data\\x.obj",
            "C_/data/x.obj",
            "",
            "/",
            &"long/".repeat(60),
            &"long/".repeat(61),
            "builtin:mug",
            "builtin_mug",
            "x-0123abcd",
        ];
        let ids: Vec<String> = paths.iter().map(|p| object_id(p)).collect();
        for (p, id) in paths.iter().zip(&ids) {
            assert!(safe(id), "{p:?} -> {id:?}");
            assert!(id.len() <= MAX_READABLE_BYTES + 9, "{id}");
        }
        let mut unique = ids.clone();
        unique.sort();
        unique.dedup();
        assert_eq!(unique.len(), ids.len(), "{ids:?}");
        // Readable when nothing was lost.
        assert_eq!(object_id("./a/textured.obj"), "a__textured.obj");
        assert_eq!(object_id("mug.stl"), "mug.stl");
    }
}
