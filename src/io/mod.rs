//! What lands on disk and what is read back, apart from what it says: the output
//! directory's locks ([`lock_run`], and the lock every writer takes), one file written
//! atomically ([`write_atomic`]), the [`Manifest`] of a set of files, a set published as
//! a whole and recovered after an interrupted publish ([`publish_set`], [`read_set`]) —
//! or into a directory of its own, refusing one that holds another kind of set
//! ([`publish_own_set_with`], [`set_clash`]) — and inputs read without blocking on a special file ([`read_regular`]). It knows no
//! chart, design or data file: the layers above it use it.
//!
//! Temporaries and staging directories carry this tool's name (`.NAME.retrorig-XXXXXX.tmp`,
//! `.retrorig-staging-XXXXXX`, random suffixes created fresh, never shared with an
//! existing file): a user's `fig.part` or `.rigging-chart.pdf.tmp` is never touched.
//! A writer holds an exclusive lock on the directory (`flock` on Unix) while it writes,
//! so the next writer knows that any such temporary it finds was left by a killed run
//! and removes it.

mod guard;
mod lock;
mod manifest;
mod names;
mod read;
mod recover;
mod set;
mod write;

pub use guard::{output_clash, set_clash, Clash, Input};
pub use lock::{lock_run, set_waiting, LockError, RunLock, Waiting, DEFAULT_LOCK_WAIT, LOCK};
pub use manifest::{read_manifest, sha256_hex, vouch, Manifest, ManifestEntry, SetError, MANIFEST};
pub use read::{read_regular, read_regular_text};
pub use set::{
    foreign_set, publish_own_set_with, publish_set, publish_set_with, read_set, withdraw_set,
    PublishError, SetFiles, Stage,
};
pub use write::{write_atomic, WriteError};

/// The names in `dir`, sorted: what the writers' unit tests expect a directory to hold.
#[cfg(test)]
pub(crate) fn names_in(dir: &std::path::Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}
