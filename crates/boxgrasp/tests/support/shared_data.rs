// The one place tests and benchmarks find `../shared/data`: under `$BOXGRASP_DATA`, else beside
// the workspace, else beside the folder of worktrees that holds it. Included with `#[path]`, or
// with `include!` by the library's unit tests (so plain comments, no inner attributes).

use std::path::PathBuf;

/// `shared/data/SUB`, if it is there. When it is not: under `CI=true` the calling test fails,
/// saying where it looked (CI has `shared/` beside its clone, so a miss there is a broken setup,
/// not a pass); elsewhere it prints a `skipped:` line and returns `None`.
#[allow(dead_code)]
pub fn shared_data(sub: &str) -> Option<PathBuf> {
    let manifest = env!("CARGO_MANIFEST_DIR");
    let candidates: Vec<PathBuf> = match std::env::var_os("BOXGRASP_DATA") {
        Some(root) => vec![PathBuf::from(root).join(sub)],
        None => ["../../../shared/data", "../../../../shared/data"]
            .iter()
            .map(|up| PathBuf::from(manifest).join(up).join(sub))
            .collect(),
    };
    if let Some(found) = candidates.iter().find(|p| p.exists()) {
        return Some(found.clone());
    }
    let looked: Vec<String> = candidates.iter().map(|p| p.display().to_string()).collect();
    if std::env::var("CI").is_ok_and(|v| v == "true") {
        panic!(
            "the shared test data is missing under CI=true: looked in {} (set BOXGRASP_DATA to \
             the shared/data folder)",
            looked.join(" and ")
        );
    }
    eprintln!("skipped: {} not found", looked.join(" nor "));
    None
}

/// Every `.ply` file under `dir` at any depth, sorted by path.
#[allow(dead_code)]
pub fn ply_files_under(dir: &std::path::Path) -> Vec<PathBuf> {
    let mut found = Vec::new();
    let mut folders = vec![dir.to_path_buf()];
    while let Some(folder) = folders.pop() {
        for entry in std::fs::read_dir(&folder).into_iter().flatten().flatten() {
            let path = entry.path();
            if path.is_dir() {
                folders.push(path);
            } else if path.extension().is_some_and(|e| e == "ply") {
                found.push(path);
            }
        }
    }
    found.sort();
    found
}
