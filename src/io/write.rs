//! One file written atomically ([`write_atomic`], the study figures, a load card): the
//! bytes go to a fresh temporary beside the target, are synced, and the temporary is
//! renamed over the target. An interrupted run leaves the previous file whole, never a
//! partial one.

use std::io::Write;
use std::path::Path;

use super::lock::lock_dir;
pub use super::names::WriteError;
use super::names::{dir_of, fail, RAND_LEN, TEMP_SUFFIX, TEMP_TAG};
use super::recover::recover_then_clean;

/// Write `bytes` to `path` atomically; the directory must exist.
///
/// The file gets the permissions of a newly created file (read-write for everyone
/// the umask allows), not the owner-only ones of a temporary. Temporaries that killed
/// runs left beside it are removed.
///
/// # Errors
/// [`WriteError`] naming `path` (or the temporary) when the temporary cannot be
/// created, written or synced, or cannot be renamed over `path`.
///
/// # Examples
/// ```
/// let dir = tempfile::tempdir()?;
/// let path = dir.path().join("fig.svg");
/// retrorig::io::write_atomic(&path, b"<svg/>")?;
/// assert_eq!(std::fs::read(&path)?, b"<svg/>");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let dir = dir_of(path);
    let lock = lock_dir(dir)?;
    if lock.is_some() {
        recover_then_clean(dir);
    }
    write_atomic_locked(path, bytes)
}

/// [`write_atomic`] with the directory's lock already held (or unavailable).
pub(super) fn write_atomic_locked(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let name = path.file_name().ok_or_else(|| {
        fail(path)(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
    // A FIFO, socket or device where the file goes is refused, never replaced: as on
    // the read side ([`super::read_regular`]).
    if std::fs::metadata(path).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        return Err(fail(path)(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a FIFO, socket or device): it is not replaced",
        )));
    }
    let dir = dir_of(path);
    let mut prefix = std::ffi::OsString::from(".");
    prefix.push(name);
    prefix.push(TEMP_TAG);
    let mut tmp = temp_builder(&prefix)
        .tempfile_in(dir)
        .map_err(fail(&dir.join(&prefix)))?;
    let written = tmp.write_all(bytes).and_then(|()| tmp.as_file().sync_all());
    written.map_err(fail(tmp.path()))?;
    // On failure the temporary comes back inside the error and is removed when the
    // error is dropped.
    tmp.persist(path).map_err(|e| fail(path)(e.error))?;
    Ok(())
}

fn temp_builder(prefix: &std::ffi::OsStr) -> tempfile::Builder<'_, 'static> {
    let mut b = tempfile::Builder::new();
    b.prefix(prefix).suffix(TEMP_SUFFIX).rand_bytes(RAND_LEN);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        b.permissions(std::fs::Permissions::from_mode(0o666));
    }
    b
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::io::names_in as names;

    #[test]
    fn replaces_the_target_and_leaves_no_temporary() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("chart.csv");
        std::fs::write(&path, "old").expect("seed file");
        write_atomic(&path, b"new").expect("write");
        assert_eq!(std::fs::read(&path).expect("read"), b"new");
        assert_eq!(names(dir.path()), ["chart.csv"]);
    }

    /// The old study plot writer used `fig.part`, the old chart writer
    /// `.NAME.tmp-PID`: files with those names belong to the user and survive.
    #[test]
    fn never_clobbers_a_file_named_like_a_temporary() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("fig.png");
        let theirs = [
            "fig.part".to_string(),
            format!(".fig.png.tmp-{}", std::process::id()),
            ".fig.png.tmp".to_string(),
        ];
        for n in &theirs {
            std::fs::write(dir.path().join(n), "user data").expect("seed file");
        }
        write_atomic(&path, b"png").expect("write");
        for n in &theirs {
            assert_eq!(
                std::fs::read(dir.path().join(n)).expect("still there"),
                b"user data",
                "{n}"
            );
        }
        assert_eq!(names(dir.path()).len(), theirs.len() + 1);
    }

    #[test]
    fn a_failed_rename_names_the_target_and_removes_the_temporary() {
        let dir = tempfile::tempdir().expect("temp dir");
        // A non-empty directory where the file should go: the rename must fail.
        let path = dir.path().join("validation.json");
        std::fs::create_dir(&path).expect("dir");
        std::fs::write(path.join("keep"), "x").expect("seed file");
        let e = write_atomic(&path, b"{}").expect_err("cannot replace a directory");
        assert_eq!(e.path, path);
        assert!(e.to_string().contains("validation.json"), "{e}");
        assert_eq!(names(dir.path()), ["validation.json"]);
    }

    #[test]
    fn a_missing_directory_is_an_error_naming_it() {
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("no-such-dir").join("fig.svg");
        let e = write_atomic(&path, b"x").expect_err("no directory");
        assert!(e.path.starts_with(dir.path().join("no-such-dir")), "{e}");
        assert!(names(dir.path()).is_empty());
    }

    #[cfg(unix)]
    #[test]
    fn a_fifo_in_the_way_is_refused_and_left_in_place() {
        use std::os::unix::fs::FileTypeExt;
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("card.pdf");
        let made = std::process::Command::new("mkfifo")
            .arg(&path)
            .status()
            .expect("mkfifo");
        assert!(made.success());
        let e = write_atomic(&path, b"%PDF").expect_err("a FIFO is not replaced");
        assert!(e.to_string().contains("not a regular file"), "{e}");
        let kind = std::fs::symlink_metadata(&path)
            .expect("still there")
            .file_type();
        assert!(kind.is_fifo());
        assert_eq!(names(dir.path()), ["card.pdf"]);
    }

    #[cfg(unix)]
    #[test]
    fn the_file_is_not_owner_only_like_a_temporary() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().expect("temp dir");
        let path = dir.path().join("chart.pdf");
        write_atomic(&path, b"%PDF").expect("write");
        // What a plain create gives under this process's umask.
        let plain = dir.path().join("plain");
        std::fs::write(&plain, b"").expect("plain file");
        let mode = |p: &Path| std::fs::metadata(p).expect("meta").permissions().mode() & 0o777;
        assert_eq!(mode(&path), mode(&plain));
    }
}
