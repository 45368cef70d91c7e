//! Temporary output files that must not outlive the process: reserved before the long work,
//! removed on SIGINT, SIGTERM and SIGHUP (once [`remove_temporary_files_on_signal`] is called)
//! and by [`discard_reserved`] on the way out.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

use crate::error::Result;

/// A temporary file made before the long work, waiting for [`super::write_atomic`].
struct Reserved {
    target: PathBuf,
    tmp: PathBuf,
    file: std::fs::File,
    slot: Slot,
}

static RESERVED: Mutex<Vec<Reserved>> = Mutex::new(Vec::new());

/// Check that `path` can be written and create its temporary file now (which proves the folder
/// writable), so that [`super::write_atomic`] at the end of the work writes into it. A signal
/// or [`discard_reserved`] removes it if the work never gets there. `-` (stdout) reserves
/// nothing.
///
/// # Errors
/// As [`super::check_writable`], or the folder is not writable.
pub fn reserve(path: &Path) -> Result<()> {
    super::check_writable(path)?;
    if super::is_stdout(path) {
        return Ok(());
    }
    let (tmp, file) = super::create_temporary(path)?;
    let slot = Slot::register(&tmp);
    lock().push(Reserved { target: path.to_path_buf(), tmp, file, slot });
    Ok(())
}

/// The temporary file reserved for `path`, taken out of the reservations.
pub(super) fn take_reserved(path: &Path) -> Option<(PathBuf, std::fs::File, Slot)> {
    let mut reserved = lock();
    let index = reserved.iter().position(|r| r.target == path)?;
    let r = reserved.swap_remove(index);
    Some((r.tmp, r.file, r.slot))
}

/// Remove every temporary file still reserved (a run that fails before writing its outputs).
pub fn discard_reserved() {
    for r in lock().drain(..) {
        drop(r.file);
        let _ = std::fs::remove_file(&r.tmp);
        r.slot.clear();
    }
}

fn lock() -> std::sync::MutexGuard<'static, Vec<Reserved>> {
    RESERVED.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Where a signal handler finds a temporary file's name: a leaked C string behind an atomic
/// pointer, read without locking or allocating. The string is never freed, as a handler on
/// another thread could be reading it (a few dozen bytes per output file).
pub(super) struct Slot(Option<usize>);

#[cfg(unix)]
mod slots {
    use std::sync::atomic::{AtomicPtr, Ordering};

    pub const COUNT: usize = 64;
    #[allow(clippy::declare_interior_mutable_const)]
    const EMPTY: AtomicPtr<libc::c_char> = AtomicPtr::new(std::ptr::null_mut());
    pub static SLOTS: [AtomicPtr<libc::c_char>; COUNT] = [EMPTY; COUNT];

    /// Remove every registered file, then die of `signal` as if unhandled.
    pub extern "C" fn on_signal(signal: libc::c_int) {
        for slot in &SLOTS {
            let name = slot.load(Ordering::SeqCst);
            if !name.is_null() {
                // SAFETY: `name` is a leaked, never freed, NUL-terminated string; `unlink`,
                // `signal` and `raise` are async-signal-safe.
                unsafe { libc::unlink(name) };
            }
        }
        unsafe {
            libc::signal(signal, libc::SIG_DFL);
            libc::raise(signal);
        }
    }
}

impl Slot {
    /// Register `tmp` for removal on a signal (a no-op when all slots are taken).
    pub(super) fn register(tmp: &Path) -> Slot {
        #[cfg(unix)]
        {
            use std::os::unix::ffi::OsStrExt;
            use std::sync::atomic::Ordering;
            let Ok(name) = std::ffi::CString::new(tmp.as_os_str().as_bytes()) else {
                return Slot(None);
            };
            let name = name.into_raw();
            for (i, slot) in slots::SLOTS.iter().enumerate() {
                let free = std::ptr::null_mut();
                if slot.compare_exchange(free, name, Ordering::SeqCst, Ordering::SeqCst).is_ok() {
                    return Slot(Some(i));
                }
            }
        }
        let _ = tmp;
        Slot(None)
    }

    /// The file is gone (renamed or removed): a signal must not remove it now.
    pub(super) fn clear(self) {
        #[cfg(unix)]
        if let Some(i) = self.0 {
            slots::SLOTS[i].store(std::ptr::null_mut(), std::sync::atomic::Ordering::SeqCst);
        }
    }
}

/// Install handlers for SIGINT, SIGTERM and SIGHUP that remove this process's temporary output
/// files (those being written and those reserved) and then let the signal end the process as it
/// would have (exit status: killed by that signal). A signal that was ignored (`nohup`) stays
/// ignored. Meant for a binary's `main`; does nothing off Unix.
pub fn remove_temporary_files_on_signal() {
    #[cfg(unix)]
    for signal in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP] {
        // SAFETY: a plain sigaction call with a zeroed, filled-in struct; the handler only makes
        // async-signal-safe calls.
        unsafe {
            let mut old: libc::sigaction = std::mem::zeroed();
            if libc::sigaction(signal, std::ptr::null(), &mut old) != 0
                || old.sa_sigaction == libc::SIG_IGN
            {
                continue;
            }
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = slots::on_signal as extern "C" fn(libc::c_int) as usize;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(signal, &action, std::ptr::null_mut());
        }
    }
}
