//! A set of files published as a whole ([`publish_set`], the chart): every file is
//! written and synced in a fresh staging directory inside the output directory, then
//! renamed into place, and the set's manifest ([`MANIFEST`], each file's name and
//! SHA-256) is renamed in last. The manifest is the commit point: until it is replaced
//! it names the old set, whose files stay either in place or (once replaced) as saved
//! copies in the staging directory; after it, the new set is in place. A reader that
//! follows the manifest ([`read_set`], [`vouch`](super::vouch)) finds the complete old
//! set or the complete new one, never a mix. A failure before the commit puts every
//! replaced or removed file back, and the next writer recovers what a killed one left.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::Write;
use std::path::{Path, PathBuf};

use super::lock::lock_dir;
use super::manifest::{read_manifest, sha256_hex, Manifest, SetError, MANIFEST};
use super::names::{
    dir_of, fail, is_plain_name, sync_dir, WriteError, PREVIOUS, RAND_LEN, STAGING_PREFIX,
};
use super::read::read_regular;
use super::recover::{recover_then_clean, saved_copies};
use super::write::write_atomic_locked;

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
    let _lock = settled(dir)?;
    // A manifest that cannot be read is replaced; its names are then unknown.
    let old = read_manifest(dir).ok().flatten();
    publish_locked(dir, files, known, old.as_ref(), hook)
}

/// Why [`publish_own_set_with`] did not publish.
#[derive(Debug, thiserror::Error)]
pub enum PublishError {
    /// The directory's manifest vouches for a file that is not of this kind of set
    /// (a chart's, where a load card was to go): its set is not replaced.
    #[error("{}", another_set(name))]
    Another {
        /// The directory.
        dir: PathBuf,
        /// The first file its manifest names that the set to publish could not have.
        name: String,
    },
    /// The directory's manifest cannot be read: whose set it is, is unknown, so it is
    /// not replaced.
    #[error("{0}: it is not replaced; write to a directory of its own")]
    Manifest(#[source] SetError),
    /// A file could not be written (every file is then as before).
    #[error(transparent)]
    Write(#[from] WriteError),
}

/// [`publish_set_with`] into a directory of the set's own: refused, with nothing
/// written, when the manifest there vouches for a file that is neither one of
/// `files` nor one of `known` (the directory holds another kind of set: a chart's, a
/// mission's), or cannot be read. The check is made under the directory's lock, after
/// what a killed run left is recovered, so no other writer publishes between it and
/// the swap.
///
/// # Errors
/// [`PublishError::Another`] or [`PublishError::Manifest`] as above, every file then
/// untouched; [`PublishError::Write`] as [`publish_set_with`]'s errors.
pub fn publish_own_set_with(
    dir: &Path,
    files: &[(&str, &[u8])],
    known: &[&str],
    hook: &mut dyn FnMut(Stage<'_>) -> std::io::Result<()>,
) -> Result<Vec<PathBuf>, PublishError> {
    let _lock = settled(dir)?;
    let old = read_manifest(dir).map_err(PublishError::Manifest)?;
    if let Some(name) = old.as_ref().and_then(|m| foreign(m, files, known)) {
        return Err(PublishError::Another {
            dir: dir.to_path_buf(),
            name: name.to_string(),
        });
    }
    Ok(publish_locked(dir, files, known, old.as_ref(), hook)?)
}

/// The first file `m` names that a set of `files`, or of the names in `known`, does
/// not have: the mark of another kind of set.
pub(super) fn foreign<'m>(
    m: &'m Manifest,
    files: &[(&str, &[u8])],
    known: &[&str],
) -> Option<&'m str> {
    m.files
        .iter()
        .map(|e| e.name.as_str())
        .find(|n| !known.contains(n) && !files.iter().any(|(f, _)| f == n))
}

/// Why `dir` is not for a set of the files `names`: its manifest, read as it stands,
/// vouches for another kind of set (a card's, a mission's) — the message names the
/// first file of it. `None` when there is no manifest, when it cannot be read (a
/// writer that replaces an unreadable manifest decides that itself), or when every
/// file it names is one of `names`.
pub fn foreign_set(dir: &Path, names: &[&str]) -> Option<String> {
    let m = read_manifest(dir).ok().flatten()?;
    foreign(&m, &[], names).map(another_set)
}

/// Why a directory whose manifest names `name` is not another kind of set's to replace.
pub(super) fn another_set(name: &str) -> String {
    format!("it holds another set of files ({name} among them, named by its {MANIFEST}): it is not replaced; write to a directory of its own")
}

/// `dir`, created if missing, with its lock held and what killed runs left there
/// recovered and removed: where every publish starts.
fn settled(dir: &Path) -> Result<Option<super::lock::DirLock>, WriteError> {
    std::fs::create_dir_all(dir).map_err(fail(dir))?;
    let lock = lock_dir(dir)?;
    if lock.is_some() {
        recover_then_clean(dir);
    }
    Ok(lock)
}

/// The publish itself, with `dir`'s lock held and `old` its manifest as read then.
fn publish_locked(
    dir: &Path,
    files: &[(&str, &[u8])],
    known: &[&str],
    old: Option<&Manifest>,
    hook: &mut dyn FnMut(Stage<'_>) -> std::io::Result<()>,
) -> Result<Vec<PathBuf>, WriteError> {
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
        recover_then_clean(dir);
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

    use crate::io::names_in as names;

    #[test]
    fn a_set_of_its_own_replaces_its_kind_and_refuses_another() {
        let tmp = tempfile::tempdir().expect("tmp");
        let dir = tmp.path();
        let card = ["card.pdf", "card.json"];
        let mut none = |_: Stage<'_>| Ok(());
        // Into a fresh directory, then over itself, with one file fewer.
        publish_own_set_with(
            dir,
            &[("card.pdf", b"1"), ("card.json", b"1")],
            &card,
            &mut none,
        )
        .expect("fresh");
        publish_own_set_with(dir, &[("card.pdf", b"2")], &card, &mut none).expect("again");
        assert_eq!(names(dir), ["card.pdf", MANIFEST]);
        // Over another kind of set: refused before any step, nothing touched.
        let chart = tmp.path().join("chart");
        publish_set(&chart, &[("validation.json", b"{}")], &[]).expect("chart");
        let before = read_set(&chart).expect("read");
        let mut steps = 0;
        let e = publish_own_set_with(&chart, &[("card.pdf", b"3")], &card, &mut |_| {
            steps += 1;
            Ok(())
        })
        .expect_err("another set");
        assert!(
            matches!(&e, PublishError::Another { name, .. } if name == "validation.json"),
            "{e}"
        );
        assert!(e.to_string().contains("holds another set of files"), "{e}");
        assert_eq!(steps, 0);
        assert_eq!(read_set(&chart).expect("read"), before);
        assert_eq!(names(&chart), [MANIFEST, "validation.json"]);
        // A manifest that is not one: whose set it is is unknown, and it stays.
        std::fs::write(chart.join(MANIFEST), "{").expect("bad manifest");
        let e = publish_own_set_with(&chart, &[("card.pdf", b"3")], &card, &mut none)
            .expect_err("unreadable");
        assert!(
            matches!(e, PublishError::Manifest(SetError::BadManifest { .. })),
            "{e}"
        );
        assert_eq!(names(&chart), [MANIFEST, "validation.json"]);
    }
}
