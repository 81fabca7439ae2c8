//! The output directory's locks: the directory lock every writer holds while it writes
//! into a directory (waited for as [`set_waiting`] says), and the run lock a chart run
//! holds for its whole run ([`lock_run`], refused at once while another run holds it).
//! Both are `flock(2)` on Unix, released by the kernel however the process ends; where
//! the platform has no such locks there are none.

use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::names::{fail, WriteError};
use super::read::read_regular_text;

/// An exclusive lock on a directory, held by the writer until dropped (and released
/// by the kernel when the process dies).
pub(super) struct DirLock {
    #[cfg(unix)]
    _file: File,
}

/// How a writer waits for the directory lock another writer holds: at most `timeout`,
/// told once through `notice` when it starts to wait (the binary prints it; the library
/// does not print).
#[derive(Clone, Copy, Debug)]
pub struct Waiting {
    /// The longest wait before the write is given up.
    pub timeout: std::time::Duration,
    /// Told once, with the whole message, when a write has to wait.
    pub notice: fn(&str),
}

/// [`Waiting::timeout`] unless [`set_waiting`] says otherwise: a publish renames a
/// few files, so a lock held longer than this belongs to a stopped or stuck run.
pub const DEFAULT_LOCK_WAIT: std::time::Duration = std::time::Duration::from_secs(60);

static WAITING: std::sync::OnceLock<Waiting> = std::sync::OnceLock::new();

/// Set how every writer of this process waits for a directory's lock (once; later
/// calls are ignored). Without it: [`DEFAULT_LOCK_WAIT`], and no notice.
pub fn set_waiting(w: Waiting) {
    let _ = WAITING.set(w);
}

fn waiting() -> Waiting {
    WAITING.get().copied().unwrap_or(Waiting {
        timeout: DEFAULT_LOCK_WAIT,
        notice: |_| {},
    })
}

/// " (process N)" when a chart run noted itself in `dir`'s run lock, else "".
fn holder_of(dir: &Path) -> String {
    read_regular_text(&dir.join(LOCK))
        .ok()
        .and_then(|t| t.trim().parse::<u32>().ok())
        .map_or_else(String::new, |pid| format!(" (process {pid})"))
}

/// The directory's lock, or `None` where the file system or platform has no locks;
/// without it no leftover can be told from a live writer's, and none is removed. A
/// lock another writer holds is waited for as [`set_waiting`] says, then given up.
///
/// # Errors
/// [`WriteError`] naming `dir` when another writer held it for the whole wait.
pub(super) fn lock_dir(dir: &Path) -> Result<Option<DirLock>, WriteError> {
    #[cfg(unix)]
    {
        let Ok(file) = File::open(dir) else {
            return Ok(None);
        };
        let w = waiting();
        let started = std::time::Instant::now();
        let mut told = false;
        loop {
            match flock(&file, libc::LOCK_EX | libc::LOCK_NB) {
                Ok(()) => return Ok(Some(DirLock { _file: file })),
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => {}
                Err(_) => return Ok(None),
            }
            let holder = holder_of(dir);
            if started.elapsed() >= w.timeout {
                return Err(fail(dir)(std::io::Error::new(
                    std::io::ErrorKind::TimedOut,
                    format!(
                        "another retrorig run{holder} has held the directory for {} s; gave up (a stopped run keeps it: resume or end it)",
                        w.timeout.as_secs_f64()
                    ),
                )));
            }
            if !told {
                (w.notice)(&format!(
                    "{}: waiting for another retrorig run{holder} writing there (at most {} s)",
                    dir.display(),
                    w.timeout.as_secs_f64()
                ));
                told = true;
            }
            std::thread::sleep(std::time::Duration::from_millis(50));
        }
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(None)
    }
}

/// The lock file a run writing a chart holds in its output directory for the whole run
/// (from before its Monte Carlo to after its set is published), so that two runs into
/// one directory do not race and the last silently win. It is never removed: removing
/// a lock file while another process waits on it would let two runs hold "the" lock.
pub const LOCK: &str = ".chart-set.lock";

/// An output directory held by this run; released when dropped (or when the process
/// ends, however it ends). Distinct from the directory lock a publish takes for its
/// renames, which it holds only while it renames.
#[derive(Debug)]
pub struct RunLock {
    _file: File,
}

/// Why an output directory could not be held.
#[derive(Debug, thiserror::Error)]
pub enum LockError {
    /// Another run holds it.
    #[error("{}: another retrorig run{holder} is writing a chart there; wait for it to finish, or write elsewhere with --out DIR", dir.display())]
    Busy {
        dir: PathBuf,
        /// " (process 1234)" where the holder noted itself, else empty.
        holder: String,
    },
    /// The directory or its lock file could not be made or locked.
    #[error("could not lock {}: {source}", path.display())]
    Io {
        path: PathBuf,
        source: std::io::Error,
    },
}

/// Hold `dir` (made if missing) for this run, without waiting: [`LockError::Busy`] at
/// once when another run holds it.
///
/// # Errors
/// [`LockError`].
pub fn lock_run(dir: &Path) -> Result<RunLock, LockError> {
    let io = |path: &Path| {
        let path = path.to_path_buf();
        move |source| LockError::Io { path, source }
    };
    std::fs::create_dir_all(dir).map_err(io(dir))?;
    let path = dir.join(LOCK);
    // A special file (a FIFO would block the open for ever) is refused, not opened.
    if let Ok(m) = path.symlink_metadata() {
        if !m.is_file() {
            return Err(LockError::Io {
                path,
                source: std::io::Error::other("not a regular file"),
            });
        }
    }
    let mut file = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .read(true)
        .write(true)
        .open(&path)
        .map_err(io(&path))?;
    if let Err(source) = try_lock_file(&file) {
        if source.kind() != std::io::ErrorKind::WouldBlock {
            return Err(LockError::Io { path, source });
        }
        return Err(LockError::Busy {
            dir: dir.to_path_buf(),
            holder: holder_of(dir),
        });
    }
    // Who holds it, for the run refused behind it.
    let pid = std::process::id().to_string();
    let noted = file
        .set_len(0)
        .and_then(|()| file.write_all(pid.as_bytes()))
        .and_then(|()| file.flush());
    noted.map_err(io(&path))?;
    Ok(RunLock { _file: file })
}

/// An exclusive lock on `file`, without waiting: `WouldBlock` when another open file
/// holds it. Where the platform has no such locks, every run holds it.
fn try_lock_file(file: &File) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        flock(file, libc::LOCK_EX | libc::LOCK_NB)
    }
    #[cfg(not(unix))]
    {
        let _ = file;
        Ok(())
    }
}

/// `flock(2)` on `file` with `operation` (`LOCK_EX | LOCK_NB` for both locks: neither
/// blocks without a bound).
#[cfg(unix)]
// Both locks are this one `libc::flock` call: the only unsafe code of the module.
#[allow(unsafe_code)]
fn flock(file: &File, operation: libc::c_int) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    // SAFETY: flock on a descriptor `file` owns for the call; no memory is involved.
    if unsafe { libc::flock(file.as_raw_fd(), operation) } == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}
