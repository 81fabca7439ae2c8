//! What the tool's files on disk are called and how a failed write is reported: the
//! temporaries and staging directories every writer and recovery recognise, the
//! [`WriteError`] they raise, and a directory synced.

use std::fs::File;
use std::path::{Path, PathBuf};

/// What a temporary's name carries between the target's name and the random part.
pub(super) const TEMP_TAG: &str = ".retrorig-";
pub(super) const TEMP_SUFFIX: &str = ".tmp";
/// Length of the random part of a temporary's or staging directory's name.
pub(super) const RAND_LEN: usize = 6;

/// A file that could not be written.
#[derive(Debug, thiserror::Error)]
#[error("could not write {}: {source}", path.display())]
pub struct WriteError {
    /// The file (or, when it could not be created, the temporary beside it).
    pub path: PathBuf,
    /// What the operating system said.
    pub source: std::io::Error,
}

pub(super) fn fail(path: &Path) -> impl FnOnce(std::io::Error) -> WriteError {
    let path = path.to_path_buf();
    move |source| WriteError { path, source }
}

pub(super) fn dir_of(path: &Path) -> &Path {
    match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    }
}

pub(super) fn is_random(s: &str) -> bool {
    s.len() == RAND_LEN && s.bytes().all(|b| b.is_ascii_alphanumeric())
}

/// Whether `name` is one of this tool's temporaries (`.NAME.retrorig-XXXXXX.tmp`).
pub(super) fn is_our_temporary(name: &str) -> bool {
    name.strip_prefix('.')
        .and_then(|n| n.strip_suffix(TEMP_SUFFIX))
        .and_then(|n| n.rsplit_once(TEMP_TAG))
        .is_some_and(|(target, random)| !target.is_empty() && is_random(random))
}

/// Prefix of a staging directory's name.
pub(super) const STAGING_PREFIX: &str = ".retrorig-staging-";
/// Inside a staging directory: the saved copies of the files a publish replaces.
pub(super) const PREVIOUS: &str = "previous";

/// Whether `name` is one of this tool's staging directories.
pub(super) fn is_our_staging(name: &str) -> bool {
    name.strip_prefix(STAGING_PREFIX).is_some_and(is_random)
}

/// A name directly inside the directory (the old manifest's names are not trusted
/// to be).
pub(super) fn is_plain_name(n: &str) -> bool {
    !n.is_empty() && n != "." && n != ".." && !n.contains(['/', '\\'])
}

/// Sync `dir` itself (its entries' names) where the system allows.
pub(super) fn sync_dir(dir: &Path) -> std::io::Result<()> {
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
