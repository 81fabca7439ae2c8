//! Atomic writes of every output file.
//!
//! * One file ([`write_atomic`], the study figures): the bytes go to a fresh temporary
//!   beside the target, are synced, and the temporary is renamed over the target. An
//!   interrupted run leaves the previous file whole, never a partial one.
//! * A set of files ([`publish_set`], the chart): every file is written and synced in a
//!   fresh staging directory inside the output directory, then renamed into place, and
//!   the set's manifest ([`MANIFEST`], each file's name and SHA-256) is renamed in
//!   last. The manifest is the commit point: until it is replaced it names the old set,
//!   whose files stay either in place or (once replaced) as saved copies in the staging
//!   directory; after it, the new set is in place. A reader that follows the manifest
//!   ([`read_set`], [`vouch`]) finds the complete old set or the complete new one,
//!   never a mix. A failure before the commit puts every replaced or removed file back.
//!
//! Temporaries and staging directories carry this tool's name (`.NAME.retrorig-XXXXXX.tmp`,
//! `.retrorig-staging-XXXXXX`, random suffixes created fresh, never shared with an
//! existing file): a user's `fig.part` or `.rigging-chart.pdf.tmp` is never touched.
//! A writer holds an exclusive lock on the directory (`flock` on Unix) while it writes,
//! so the next writer knows that any such temporary it finds was left by a killed run
//! and removes it.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

/// The manifest of a file set, written last into its directory.
pub const MANIFEST: &str = "chart-set.json";

/// Prefix of a staging directory's name.
const STAGING_PREFIX: &str = ".retrorig-staging-";
/// What a temporary's name carries between the target's name and the random part.
const TEMP_TAG: &str = ".retrorig-";
const TEMP_SUFFIX: &str = ".tmp";
/// Length of the random part of a temporary's or staging directory's name.
const RAND_LEN: usize = 6;
/// Inside a staging directory: the saved copies of the files a publish replaces.
const PREVIOUS: &str = "previous";

/// A file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("could not write {}: {source}", path.display())]
pub struct WriteError {
    /// The file (or, when it could not be created, the temporary beside it).
    pub path: PathBuf,
    /// What the operating system said.
    pub source: std::io::Error,
}

fn fail(path: &Path) -> impl FnOnce(std::io::Error) -> WriteError {
    let path = path.to_path_buf();
    move |source| WriteError { path, source }
}

fn dir_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

/// An exclusive lock on a directory, held by the writer until dropped (and released
/// by the kernel when the process dies).
struct DirLock {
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
fn lock_dir(dir: &Path) -> Result<Option<DirLock>, WriteError> {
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

fn is_random(s: &str) -> bool {
    s.len() == RAND_LEN && s.bytes().all(|b| b.is_ascii_alphanumeric())
}

/// Whether `name` is one of this tool's temporaries (`.NAME.retrorig-XXXXXX.tmp`).
fn is_our_temporary(name: &str) -> bool {
    name.strip_prefix('.')
        .and_then(|n| n.strip_suffix(TEMP_SUFFIX))
        .and_then(|n| n.rsplit_once(TEMP_TAG))
        .is_some_and(|(target, random)| !target.is_empty() && is_random(random))
}

/// Whether `name` is one of this tool's staging directories.
fn is_our_staging(name: &str) -> bool {
    name.strip_prefix(STAGING_PREFIX).is_some_and(is_random)
}

/// What every writer into `dir` does first, with the directory's lock held: put back
/// the files of the published set that a killed publish had moved aside
/// ([`recover`]), and only then remove what killed runs left ([`clean_stale`]) — the
/// other order would delete the saved copies the manifest's set lives in.
fn settle(dir: &Path) {
    recover(dir);
    clean_stale(dir);
}

/// Remove the temporaries and staging directories killed runs left in `dir`. Call
/// with the directory's lock held: no live writer then owns any of them. Best effort:
/// what cannot be removed now is tried again by the next run.
fn clean_stale(dir: &Path) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name();
        let Some(name) = name.to_str() else { continue };
        let Ok(kind) = e.file_type() else { continue };
        if kind.is_file() && is_our_temporary(name) {
            let _ = std::fs::remove_file(e.path());
        } else if kind.is_dir() && is_our_staging(name) {
            let _ = std::fs::remove_dir_all(e.path());
        }
    }
}

fn sync_dir(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        File::open(dir)?.sync_all()
    }
    #[cfg(not(unix))]
    {
        let _ = dir;
        Ok(())
    }
}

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
/// retrorig::output::atomic::write_atomic(&path, b"<svg/>")?;
/// assert_eq!(std::fs::read(&path)?, b"<svg/>");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let dir = dir_of(path);
    let lock = lock_dir(dir)?;
    if lock.is_some() {
        settle(dir);
    }
    write_atomic_locked(path, bytes)
}

/// [`write_atomic`] with the directory's lock already held (or unavailable).
fn write_atomic_locked(path: &Path, bytes: &[u8]) -> Result<(), WriteError> {
    let name = path.file_name().ok_or_else(|| {
        fail(path)(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a file name",
        ))
    })?;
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

/// The manifest of a published set: each file's name and SHA-256, in the order
/// written. A manifest with no files vouches for nothing (a set is being replaced
/// where none was vouched for before).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Always `"retrorig file set"`.
    pub format: String,
    /// The files of the set.
    pub files: Vec<ManifestEntry>,
}

/// One file of a [`Manifest`].
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// File name inside the set's directory.
    pub name: String,
    /// SHA-256 of its bytes, lower-case hex.
    pub sha256: String,
}

const MANIFEST_FORMAT: &str = "retrorig file set";

/// SHA-256 of `bytes` as lower-case hex: the hash of every file a manifest lists and
/// the provenance hash of a data file (`crate::data` re-exports it).
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl Manifest {
    fn of(files: &[(&str, &[u8])]) -> Manifest {
        Manifest {
            format: MANIFEST_FORMAT.to_string(),
            files: files
                .iter()
                .map(|(name, bytes)| ManifestEntry {
                    name: (*name).to_string(),
                    sha256: sha256_hex(bytes),
                })
                .collect(),
        }
    }

    fn bytes(&self) -> Vec<u8> {
        let mut b = serde_json::to_vec_pretty(self).unwrap_or_default();
        b.push(b'\n');
        b
    }

    /// The entry naming `name`.
    pub fn entry(&self, name: &str) -> Option<&ManifestEntry> {
        self.files.iter().find(|e| e.name == name)
    }
}

/// A set's manifest or file that a reader cannot trust.
#[derive(Debug, thiserror::Error)]
pub enum SetError {
    /// The manifest or a file could not be read.
    #[error("could not read {}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    /// The manifest is not one this tool wrote.
    #[error("{} is not a file-set manifest: {message}", path.display())]
    BadManifest { path: PathBuf, message: String },
    /// The file is not the one the manifest names.
    #[error("{} is not the file {} names (edited since, or a run replacing the chart was interrupted or is under way): make the chart again, or use the chart the manifest names", path.display(), manifest.display())]
    NotVouched { path: PathBuf, manifest: PathBuf },
    /// No manifest beside the file vouches for it.
    #[error("{}: no {MANIFEST} beside it vouches for it (copy the chart's whole set, its {MANIFEST} with it, or make the chart again with `retrorig design`)", path.display())]
    NoManifest { path: PathBuf },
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
fn flock(file: &File, operation: libc::c_int) -> std::io::Result<()> {
    use std::os::fd::AsRawFd;
    // SAFETY: flock on a descriptor `file` owns for the call; no memory is involved.
    if unsafe { libc::flock(file.as_raw_fd(), operation) } == 0 {
        Ok(())
    } else {
        Err(std::io::Error::last_os_error())
    }
}

/// The bytes of the regular file at `path` (a symbolic link followed). A FIFO, socket or
/// device is refused, not opened: reading one would block for ever or never end.
///
/// # Errors
/// The operating system's error, or `InvalidInput` "not a regular file".
pub fn read_regular(path: &Path) -> std::io::Result<Vec<u8>> {
    let m = std::fs::metadata(path)?;
    if m.is_dir() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "a directory, not a file",
        ));
    }
    if !m.is_file() {
        return Err(std::io::Error::new(
            std::io::ErrorKind::InvalidInput,
            "not a regular file (a FIFO, socket or device)",
        ));
    }
    std::fs::read(path)
}

/// [`read_regular`] as UTF-8 text.
///
/// # Errors
/// As [`read_regular`], or `InvalidData` when the bytes are not UTF-8.
pub fn read_regular_text(path: &Path) -> std::io::Result<String> {
    String::from_utf8(read_regular(path)?).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// Whether the set published in `dir` is a designed chart's (its manifest names
/// `design.json`); `false` where there is no set or its manifest cannot be read.
pub fn holds_designed_set(dir: &Path) -> bool {
    matches!(read_manifest(dir), Ok(Some(m)) if m.entry("design.json").is_some())
}

/// The manifest in `dir`, or `None` when there is none.
///
/// # Errors
/// [`SetError`] when it exists but cannot be read or is not a manifest.
pub fn read_manifest(dir: &Path) -> Result<Option<Manifest>, SetError> {
    let path = dir.join(MANIFEST);
    let text = match read_regular(&path) {
        Ok(t) => t,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(source) => return Err(SetError::Read { path, source }),
    };
    let m: Manifest = serde_json::from_slice(&text).map_err(|e| SetError::BadManifest {
        path: path.clone(),
        message: e.to_string(),
    })?;
    if m.format != MANIFEST_FORMAT {
        return Err(SetError::BadManifest {
            path,
            message: format!("format is {:?}", m.format),
        });
    }
    Ok(Some(m))
}

/// Check that `bytes`, read from `path`, are the file the manifest beside it names.
///
/// # Errors
/// [`SetError::NoManifest`] when no manifest is beside the file (nothing vouches for
/// it), [`SetError::NotVouched`] when the manifest does not name these bytes,
/// [`SetError`] when the manifest cannot be read.
pub fn vouch(path: &Path, bytes: &[u8]) -> Result<(), SetError> {
    let dir = dir_of(path);
    let Some(m) = read_manifest(dir)? else {
        return Err(SetError::NoManifest {
            path: path.to_path_buf(),
        });
    };
    let name = path.file_name().and_then(|n| n.to_str()).unwrap_or("");
    let sha = sha256_hex(bytes);
    match m.entry(name) {
        Some(e) if e.sha256 == sha => Ok(()),
        _ => Err(SetError::NotVouched {
            path: path.to_path_buf(),
            manifest: dir.join(MANIFEST),
        }),
    }
}

/// The files of a set read back: each name with its bytes, in the manifest's order.
pub type SetFiles = Vec<(String, Vec<u8>)>;

/// Read the set the manifest in `dir` names, every file checked against it: the
/// file in place, or, while a run replacing the set is under way or was killed
/// before its commit, the saved copy in its staging directory. `None` when the
/// directory has no manifest or one that vouches for no file.
///
/// # Errors
/// [`SetError`] when the manifest cannot be read or a named file is found nowhere
/// with the bytes it names.
pub fn read_set(dir: &Path) -> Result<Option<SetFiles>, SetError> {
    let Some(m) = read_manifest(dir)? else {
        return Ok(None);
    };
    if m.files.is_empty() {
        return Ok(None);
    }
    let saved = saved_copies(dir);
    m.files
        .iter()
        .map(|e| {
            let candidates = std::iter::once(dir.join(&e.name))
                .chain(saved.iter().map(|s| s.join(&e.name)))
                .filter(|_| is_plain_name(&e.name));
            for p in candidates {
                if let Ok(b) = read_regular(&p) {
                    if sha256_hex(&b) == e.sha256 {
                        return Ok((e.name.clone(), b));
                    }
                }
            }
            Err(SetError::NotVouched {
                path: dir.join(&e.name),
                manifest: dir.join(MANIFEST),
            })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

/// The directories of saved copies in `dir`'s staging directories.
fn saved_copies(dir: &Path) -> Vec<PathBuf> {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return Vec::new();
    };
    let mut v: Vec<PathBuf> = entries
        .flatten()
        .filter(|e| e.file_name().to_str().is_some_and(is_our_staging))
        .map(|e| e.path().join(PREVIOUS))
        .collect();
    v.sort();
    v
}

/// Undo what a run killed before its commit did: put back, from its saved copies,
/// every file of the set the manifest names that is no longer in place. Call with the
/// directory's lock held, before [`clean_stale`] removes the copies.
fn recover(dir: &Path) {
    let Ok(Some(m)) = read_manifest(dir) else {
        return;
    };
    let saved = saved_copies(dir);
    for e in m.files.iter().filter(|e| is_plain_name(&e.name)) {
        let target = dir.join(&e.name);
        let holds = |p: &Path| read_regular(p).is_ok_and(|b| sha256_hex(&b) == e.sha256);
        if holds(&target) {
            continue;
        }
        if let Some(copy) = saved.iter().map(|s| s.join(&e.name)).find(|p| holds(p)) {
            let _ = std::fs::rename(copy, &target);
        }
    }
    let _ = sync_dir(dir);
}

/// A step of [`publish_set_with`], passed to its hook just before the step is taken.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage<'a> {
    /// Write and sync this file in the staging directory.
    Stage(&'a str),
    /// Sync the staging directory. Nothing in the target directory has changed yet.
    Sync,
    /// Save a copy of this file of the old set in the staging directory.
    Save(&'a str),
    /// No manifest vouched for the old files: write one that vouches for nothing.
    Withdraw,
    /// Rename this new file into place.
    Replace(&'a str),
    /// Remove this file of the old set that the new set does not have.
    Remove(&'a str),
    /// Rename the new manifest into place: the commit.
    Publish,
    /// Remove the staging directory (a failure here leaves it for the next run).
    Clean,
}

impl std::fmt::Display for Stage<'_> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stage::Stage(n) => write!(f, "stage:{n}"),
            Stage::Sync => f.write_str("sync"),
            Stage::Save(n) => write!(f, "save:{n}"),
            Stage::Withdraw => f.write_str("withdraw"),
            Stage::Replace(n) => write!(f, "replace:{n}"),
            Stage::Remove(n) => write!(f, "remove:{n}"),
            Stage::Publish => f.write_str("publish"),
            Stage::Clean => f.write_str("clean"),
        }
    }
}

/// [`publish_set_with`] with no hook.
///
/// # Errors
/// As [`publish_set_with`].
pub fn publish_set(
    dir: &Path,
    files: &[(&str, &[u8])],
    known: &[&str],
) -> Result<Vec<PathBuf>, WriteError> {
    publish_set_with(dir, files, known, &mut |_| Ok(()))
}

/// Replace the set of files in `dir` (created if missing) with `files` as a whole,
/// and write its [`MANIFEST`] last; the paths written, in order.
///
/// Files of the old set that the new one lacks are removed with it: the names the
/// old manifest lists and the names in `known` (every file the tool can write
/// there), never any other file. `hook` is called before each [`Stage`]; an error it
/// returns fails that step as the operating system's would (tests inject faults
/// through it).
///
/// # Errors
/// [`WriteError`] naming the file or directory that could not be written, or the
/// name that a directory or other non-file holds. Every file is then as before the
/// call, and no temporary is left.
pub fn publish_set_with(
    dir: &Path,
    files: &[(&str, &[u8])],
    known: &[&str],
    hook: &mut dyn FnMut(Stage<'_>) -> std::io::Result<()>,
) -> Result<Vec<PathBuf>, WriteError> {
    std::fs::create_dir_all(dir).map_err(fail(dir))?;
    let lock = lock_dir(dir)?;
    if lock.is_some() {
        settle(dir);
    }
    // A manifest that cannot be read is replaced; its names are then unknown.
    let old = read_manifest(dir).ok().flatten();
    let new_names: BTreeSet<&str> = files.iter().map(|(n, _)| *n).collect();
    let mut stale: Vec<&str> = known
        .iter()
        .copied()
        .chain(
            old.iter()
                .flat_map(|m| m.files.iter().map(|e| e.name.as_str())),
        )
        .filter(|n| !new_names.contains(n) && *n != MANIFEST && is_plain_name(n))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    stale.retain(|n| dir.join(n).symlink_metadata().is_ok());
    for n in new_names.iter().chain(&stale).chain(&[MANIFEST]) {
        in_the_way(&dir.join(n))?;
    }
    let staging = tempfile::Builder::new()
        .prefix(STAGING_PREFIX)
        .rand_bytes(RAND_LEN)
        .tempdir_in(dir)
        .map_err(fail(&dir.join(STAGING_PREFIX)))?
        .keep();
    let staged = stage(&staging, files, hook);
    let result = staged.and_then(|()| swap(dir, &staging, files, &stale, old.is_none(), hook));
    match result {
        Ok(()) => {
            if hook(Stage::Clean).is_ok() {
                let _ = std::fs::remove_dir_all(&staging);
            }
            Ok(files.iter().map(|(n, _)| dir.join(n)).collect())
        }
        Err(e) => {
            let _ = std::fs::remove_dir_all(&staging);
            Err(e)
        }
    }
}

/// A name directly inside the directory (the old manifest's names are not trusted
/// to be).
fn is_plain_name(n: &str) -> bool {
    !n.is_empty() && n != "." && n != ".." && !n.contains(['/', '\\'])
}

/// Withdraw the set published in `dir`, if any: under the directory's lock, after
/// recovering what a killed run left, the manifest goes first — from then on nothing
/// there is vouched for, whenever the process dies — and then the files it named and
/// the names in `known`, never any other file. The directory is left in place.
///
/// # Errors
/// [`WriteError`] naming the first file that could not be removed (the manifest is
/// then already gone: what is left is not vouched for).
pub fn withdraw_set(dir: &Path, known: &[&str]) -> Result<(), WriteError> {
    if !dir.is_dir() {
        return Ok(());
    }
    let lock = lock_dir(dir)?;
    if lock.is_some() {
        settle(dir);
    }
    let old = read_manifest(dir).ok().flatten();
    let names: BTreeSet<&str> = known
        .iter()
        .copied()
        .chain(
            old.iter()
                .flat_map(|m| m.files.iter().map(|e| e.name.as_str())),
        )
        .filter(|n| is_plain_name(n) && *n != MANIFEST)
        .collect();
    let remove = |path: &Path| match std::fs::remove_file(path) {
        Err(e) if e.kind() != std::io::ErrorKind::NotFound => Err(fail(path)(e)),
        _ => Ok(()),
    };
    remove(&dir.join(MANIFEST))?;
    sync_dir(dir).map_err(fail(dir))?;
    for n in names {
        let path = dir.join(n);
        if path.symlink_metadata().is_ok_and(|m| !m.is_dir()) {
            remove(&path)?;
        }
    }
    sync_dir(dir).map_err(fail(dir))
}

/// An error when `path` holds something a file cannot be renamed over.
fn in_the_way(path: &Path) -> Result<(), WriteError> {
    match path.symlink_metadata() {
        Ok(m) if m.is_dir() => Err(fail(path)(std::io::Error::new(
            std::io::ErrorKind::IsADirectory,
            "a directory is in the way",
        ))),
        Ok(m) if !m.is_file() && !m.file_type().is_symlink() => {
            Err(fail(path)(std::io::Error::other("not a regular file")))
        }
        _ => Ok(()),
    }
}

fn stage(
    staging: &Path,
    files: &[(&str, &[u8])],
    hook: &mut dyn FnMut(Stage<'_>) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    for (name, bytes) in files {
        let path = staging.join(name);
        hook(Stage::Stage(name))
            .and_then(|()| {
                let mut f = File::create_new(&path)?;
                f.write_all(bytes)?;
                f.sync_all()
            })
            .map_err(fail(&dir_of(staging).join(name)))?;
    }
    let manifest = Manifest::of(files).bytes();
    hook(Stage::Sync)
        .and_then(|()| {
            let mut f = File::create_new(staging.join(MANIFEST))?;
            f.write_all(&manifest)?;
            f.sync_all()?;
            sync_dir(staging)
        })
        .map_err(fail(staging))
}

/// What the swap changed so far, to be undone on failure.
#[derive(Default)]
struct Undo {
    /// Names now holding a new file or removed, and whether a saved copy exists.
    touched: Vec<(String, bool)>,
    withdrawn: bool,
}

fn swap(
    dir: &Path,
    staging: &Path,
    files: &[(&str, &[u8])],
    stale: &[&str],
    unvouched: bool,
    hook: &mut dyn FnMut(Stage<'_>) -> std::io::Result<()>,
) -> Result<(), WriteError> {
    let saved = staging.join(PREVIOUS);
    let mut undo = Undo::default();
    let result = (|| {
        std::fs::create_dir(&saved).map_err(fail(&saved))?;
        let mut had = BTreeSet::new();
        for n in files.iter().map(|(n, _)| *n).chain(stale.iter().copied()) {
            let target = dir.join(n);
            if target.symlink_metadata().is_err() {
                continue;
            }
            hook(Stage::Save(n))
                .and_then(|()| save_copy(&target, &saved.join(n)))
                .map_err(fail(&target))?;
            had.insert(n);
        }
        sync_dir(&saved).map_err(fail(&saved))?;
        if unvouched {
            let path = dir.join(MANIFEST);
            hook(Stage::Withdraw).map_err(fail(&path))?;
            let none = Manifest::of(&[]).bytes();
            write_atomic_locked(&path, &none)?;
            undo.withdrawn = true;
        }
        for (n, _) in files {
            let target = dir.join(n);
            hook(Stage::Replace(n))
                .and_then(|()| std::fs::rename(staging.join(n), &target))
                .map_err(fail(&target))?;
            undo.touched.push(((*n).to_string(), had.contains(n)));
        }
        for n in stale {
            let target = dir.join(n);
            hook(Stage::Remove(n))
                .and_then(|()| std::fs::remove_file(&target))
                .map_err(fail(&target))?;
            undo.touched.push(((*n).to_string(), true));
        }
        sync_dir(dir).map_err(fail(dir))?;
        let manifest = dir.join(MANIFEST);
        hook(Stage::Publish)
            .and_then(|()| std::fs::rename(staging.join(MANIFEST), &manifest))
            .map_err(fail(&manifest))?;
        // Committed: the new set is in place whether or not this sync succeeds.
        let _ = sync_dir(dir);
        Ok(())
    })();
    if result.is_err() {
        // Put the old set back: its saved copies over the new files, and no file
        // where there was none.
        for (n, had) in undo.touched.iter().rev() {
            let target = dir.join(n);
            let _ = if *had {
                std::fs::rename(saved.join(n), &target)
            } else {
                std::fs::remove_file(&target)
            };
        }
        if undo.withdrawn {
            let _ = std::fs::remove_file(dir.join(MANIFEST));
        }
        let _ = sync_dir(dir);
    }
    result
}

/// A copy of `from` at `to`: a hard link where the file system allows, else the bytes.
fn save_copy(from: &Path, to: &Path) -> std::io::Result<()> {
    if std::fs::hard_link(from, to).is_ok() {
        return Ok(());
    }
    std::fs::copy(from, to)?;
    File::open(to)?.sync_all()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .expect("read dir")
            .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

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
