//! Output files: written whole or not at all, each JSON file with one typed home here
//! ([`PlanFile`], [`DecomposeFile`], [`ResultsFile`], [`TableFile`], [`SceneFile`]) that carries
//! its `schema_version` ([`OutputFile`]); with the `schema` feature, [`schemas`] gives their JSON
//! Schemas (committed in `docs/schema/`).

use std::path::Path;

use crate::error::{Error, Result};

/// Write `bytes` to `path` atomically: into a new temporary file beside it, then renamed over
/// it, so that a reader never sees half a file and a failed write leaves nothing behind (the old
/// file, if any, stays as it was).
///
/// The temporary file is created exclusively (`O_EXCL`: never through a link planted at its
/// name, never over another file) under a name of this process, the time and a counter, or was
/// made by [`reserve`] before the work; a signal removes it (see
/// [`remove_temporary_files_on_signal`]). `path`
/// itself must be a regular file or not exist: a device, FIFO or folder is refused, so that
/// `--out /dev/null` as root cannot replace the device with a file.
///
/// # Errors
/// The folder does not exist or is not writable, or `path` is not a regular file.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    let fail = |message: String| Error::Io { path: path.to_path_buf(), message };
    let (tmp, mut file, slot) = match cleanup::take_reserved(path) {
        Some(reserved) => reserved,
        None => {
            refuse_non_regular(path)?;
            let (tmp, file) = create_temporary(path)?;
            let slot = cleanup::Slot::register(&tmp);
            (tmp, file, slot)
        }
    };
    let written = file.write_all(bytes).and_then(|()| file.sync_all());
    drop(file);
    let result = written.and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    slot.clear();
    result.map_err(|e| fail(format!("cannot write: {e}")))
}

/// Write `bytes` to stdout when `path` is `-`, else [`write_atomic`]. A reader of stdout that
/// went away (`| head`) is not an error.
///
/// # Errors
/// As [`write_atomic`], or stdout cannot be written.
pub fn write_file_or_stdout(path: &Path, bytes: &[u8]) -> Result<()> {
    use std::io::Write;
    if !is_stdout(path) {
        return write_atomic(path, bytes);
    }
    let mut out = std::io::stdout().lock();
    match out.write_all(bytes).and_then(|()| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => Err(Error::Io {
            path: path.to_path_buf(),
            message: format!("cannot write stdout: {e}"),
        }),
        _ => Ok(()),
    }
}

/// `-`: the output flag's value that means stdout.
pub fn is_stdout(path: &Path) -> bool {
    path.as_os_str() == "-"
}

/// A new temporary file beside `path`, created exclusively (`O_EXCL`: never through a link
/// planted at its name, never over another file) under a name of this process, the time and a
/// counter.
fn create_temporary(path: &Path) -> Result<(std::path::PathBuf, std::fs::File)> {
    use std::sync::atomic::{AtomicU64, Ordering};
    static COUNTER: AtomicU64 = AtomicU64::new(0);

    let fail = |message: String| Error::Io { path: path.to_path_buf(), message };
    let name = path.file_name().ok_or_else(|| fail("is not a file path".into()))?;
    let dir = folder_of(path);
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.subsec_nanos());
    loop {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(
            ".{}.{}-{nanos:09}-{n}.tmp",
            name.to_string_lossy(),
            std::process::id()
        ));
        match std::fs::OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(file) => return Ok((tmp, file)),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists && n < 1000 => continue,
            Err(e) => return Err(fail(format!("cannot write: {e}"))),
        }
    }
}

/// Check, before long work, that [`write_atomic`] can write `path`: its folder exists and it is
/// a regular file or does not exist yet. `-` (stdout) always can.
///
/// # Errors
/// As [`write_atomic`] would, after the work.
pub fn check_writable(path: &Path) -> Result<()> {
    if is_stdout(path) {
        return Ok(());
    }
    let fail = |message: String| Error::Io { path: path.to_path_buf(), message };
    refuse_non_regular(path)?;
    let dir = folder_of(path);
    if !dir.is_dir() {
        return Err(fail(format!(
            "cannot be written: its folder {} does not exist (create it first)",
            dir.display()
        )));
    }
    Ok(())
}

/// An existing output path must be a regular file: a folder, device or FIFO is refused.
fn refuse_non_regular(path: &Path) -> Result<()> {
    match std::fs::metadata(path) {
        Ok(meta) if !meta.is_file() => {
            let kind =
                if meta.is_dir() { "a folder" } else { "not a regular file (a device or FIFO?)" };
            Err(Error::Io {
                path: path.to_path_buf(),
                message: format!("is {kind}: give the path of a file to write"),
            })
        }
        _ => Ok(()),
    }
}

/// The folder a file path is written in (`.` for a bare name).
fn folder_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_scratch::scratch_dir;

    fn temp_dir(name: &str) -> std::path::PathBuf {
        scratch_dir(&format!("output-{name}"))
    }

    fn leftovers(dir: &Path) -> Vec<String> {
        std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".tmp"))
            .collect()
    }

    #[test]
    fn a_file_is_replaced_whole_and_no_temporary_file_is_left() {
        let dir = temp_dir("replace");
        let path = dir.join("out.json");
        write_atomic(&path, b"old").unwrap();
        write_atomic(&path, b"new").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"new");
        assert!(leftovers(&dir).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_folder_or_a_fifo_is_refused_and_the_old_file_kept_on_failure() {
        let dir = temp_dir("refuse");
        let e = write_atomic(&dir, b"x").unwrap_err().to_string();
        assert!(e.contains("folder"), "{e}");
        let fifo = dir.join("fifo");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        if made.is_ok_and(|s| s.success()) {
            let e = write_atomic(&fifo, b"x").unwrap_err().to_string();
            assert!(e.contains("not a regular file"), "{e}");
        }
        // A folder that does not exist: said before the work, and nothing written or left.
        let e = check_writable(&dir.join("missing/out.json")).unwrap_err().to_string();
        assert!(e.contains("does not exist"), "{e}");
        assert!(check_writable(&dir).is_err());
        check_writable(&dir.join("new.json")).unwrap();
        let e = write_atomic(&dir.join("missing/out.json"), b"x").unwrap_err().to_string();
        assert!(e.contains("cannot write"), "{e}");
        assert!(leftovers(&dir).is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[cfg(unix)]
    #[test]
    fn a_link_planted_where_a_temporary_file_could_go_is_not_followed() {
        let dir = temp_dir("link");
        let victim = dir.join("victim");
        std::fs::write(&victim, b"precious").unwrap();
        // Links at every name the old code would have used, and at this process's next names.
        for n in 0..50 {
            let _ = std::os::unix::fs::symlink(&victim, dir.join(format!(".out.json.tmp{n}")));
        }
        let _ = std::os::unix::fs::symlink(
            &victim,
            dir.join(format!(".out.json.tmp{}", std::process::id())),
        );
        write_atomic(&dir.join("out.json"), b"written").unwrap();
        assert_eq!(std::fs::read(&victim).unwrap(), b"precious");
        assert_eq!(std::fs::read(dir.join("out.json")).unwrap(), b"written");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

mod cleanup;
mod decompose_file;
mod finite;
mod moveit;
pub mod pcd;
mod plan_file;
mod results_file;
mod scene_file;
#[cfg(feature = "schema")]
mod schema;
mod table_file;
mod versioned;

pub use cleanup::{discard_reserved, remove_temporary_files_on_signal, reserve};
pub use finite::{check_finite, to_json_pretty};
pub use versioned::{OutputFile, parse_output_file, read_output_file};

pub use decompose_file::DecomposeFile;
pub use moveit::{
    MoveitFrames, MoveitGrasp, MoveitGripperTranslation, MoveitHeader, MoveitJointTrajectory,
    MoveitJointTrajectoryPoint, MoveitOptions, MoveitPose, MoveitPoseStamped, MoveitQuaternion,
    MoveitSolidPrimitive, MoveitVectorStamped, MoveitXyz, OBJECT_FRAME_ID, RosTime,
    SOLID_PRIMITIVE_BOX,
};
pub use plan_file::{
    BoxRecord, CriterionOutcome, GraspRecord, GraspTrial, HandRecord, ObjectRecord, PlanFile,
};
pub use results_file::{ResultsFile, Summary, TrialRecord, TrialSetup};
pub use scene_file::{
    ClusterRecord, PlaneRecord, PlannedObject, PoseRecord, SceneFile, SceneGraspRecord,
    SceneObjectRecord,
};
#[cfg(feature = "schema")]
pub use schema::schemas;
pub use table_file::TableFile;
