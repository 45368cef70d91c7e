// The tests' scratch folders: all under one folder per test process, `boxgrasp-tests-PID` in the
// system's temp folder, removed when the process exits (pass or fail), so that test runs leave
// nothing behind. Included with `#[path]`, or with `include!` by the library's unit tests (so
// plain comments, no inner attributes).

use std::path::PathBuf;
use std::sync::OnceLock;
use std::sync::atomic::{AtomicUsize, Ordering};

static SCRATCH_ROOT: OnceLock<PathBuf> = OnceLock::new();
static SCRATCH_COUNT: AtomicUsize = AtomicUsize::new(0);

/// A new, empty folder `name-N` under this process's scratch folder: every call gets its own,
/// so tests running in parallel never share (or remove) each other's files.
#[allow(dead_code)]
pub fn scratch_dir(name: &str) -> PathBuf {
    let root = SCRATCH_ROOT.get_or_init(|| {
        let root = std::env::temp_dir().join(format!("boxgrasp-tests-{}", std::process::id()));
        #[cfg(unix)]
        // SAFETY: registers a plain function without arguments, run once at exit.
        unsafe {
            libc::atexit(remove_scratch_root);
        }
        root
    });
    let count = SCRATCH_COUNT.fetch_add(1, Ordering::Relaxed);
    let dir = root.join(format!("{name}-{count}"));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[cfg(unix)]
extern "C" fn remove_scratch_root() {
    if let Some(root) = SCRATCH_ROOT.get() {
        let _ = std::fs::remove_dir_all(root);
    }
}
