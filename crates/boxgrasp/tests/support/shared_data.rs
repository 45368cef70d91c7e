// The one place tests and benchmarks find `../shared/data`: under `$BOXGRASP_DATA`, else beside
// the workspace, else beside the folder of worktrees that holds it. Included with `#[path]`, or
// with `include!` by the library's unit tests (so plain comments, no inner attributes).

use std::path::PathBuf;

/// `shared/data/SUB`, if it is there. When it is not: under `CI=true` the calling test fails,
/// saying where it looked (CI has `shared/` beside its clone, so a miss there is a broken setup,
/// not a pass); elsewhere it returns `None`, and the test binary ends with one line counting the
/// tests that skipped (printed at exit, past the harness's capture of passing tests' output).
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
    count_skip(&looked.join(" nor "));
    None
}

/// The tests (by thread name: the harness names each test's thread) that skipped, and where
/// the data was looked for.
#[allow(dead_code)]
static SKIPPED: std::sync::Mutex<(Vec<String>, String)> =
    std::sync::Mutex::new((Vec::new(), String::new()));

/// Count the calling test as skipped; the first skip registers the line printed at exit.
#[allow(dead_code)]
fn count_skip(looked: &str) {
    let name = std::thread::current().name().unwrap_or("?").to_string();
    let mut skipped = SKIPPED.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
    if skipped.0.is_empty() {
        skipped.1 = looked.to_string();
        #[cfg(unix)]
        // SAFETY: registers a plain function without arguments, run once at exit.
        unsafe {
            libc::atexit(print_skipped);
        }
    }
    if !skipped.0.contains(&name) {
        skipped.0.push(name);
    }
    #[cfg(not(unix))]
    eprintln!("skipped: {looked} not found");
}

#[cfg(unix)]
#[allow(dead_code)]
extern "C" fn print_skipped() {
    use std::io::Write;
    if let Ok(skipped) = SKIPPED.lock() {
        let _ = writeln!(
            std::io::stderr(),
            "skipped: {} test(s) without the shared data ({} not found; set BOXGRASP_DATA): {}",
            skipped.0.len(),
            skipped.1,
            skipped.0.join(", ")
        );
    }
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
