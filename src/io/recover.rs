//! What every writer into a directory does first: the files of a published set that a
//! killed publish had moved aside put back, then what killed runs left removed.

use std::path::{Path, PathBuf};

use super::manifest::{read_manifest, sha256_hex};
use super::names::{is_our_staging, is_our_temporary, is_plain_name, sync_dir, PREVIOUS};
use super::read::read_regular;

/// What every writer into `dir` does first, with the directory's lock held: put back
/// the files of the published set that a killed publish had moved aside
/// ([`recover`]), and only then remove what killed runs left ([`clean_stale`]) — the
/// other order would delete the saved copies the manifest's set lives in.
pub(super) fn recover_then_clean(dir: &Path) {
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

/// The directories of saved copies in `dir`'s staging directories.
pub(super) fn saved_copies(dir: &Path) -> Vec<PathBuf> {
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
