//! Where an output must not land ([`output_clash`]): on a file a set's manifest vouches
//! for (a chart's validation.json or PDF), on the manifest or lock itself, on an input
//! of the same run, or on a special file (a FIFO, socket or device is refused on the
//! write side as on the read side, never replaced).

use std::path::{Path, PathBuf};

use super::lock::LOCK;
use super::manifest::{read_manifest, MANIFEST};
use super::names::dir_of;

/// An input of the run: the flag that names it and its path (a file, or a directory
/// the run reads files from).
#[derive(Clone, Copy, Debug)]
pub struct Input<'a> {
    /// The flag as the user typed it (`--chart`, `--data`).
    pub flag: &'a str,
    pub path: &'a Path,
}

/// `path` made absolute with its symbolic links resolved, as far as it exists: a file
/// that does not exist yet is its directory's canonical path joined with its name.
fn canonical(path: &Path) -> Option<PathBuf> {
    if let Ok(p) = path.canonicalize() {
        return Some(p);
    }
    let name = path.file_name()?;
    dir_of(path).canonicalize().ok().map(|d| d.join(name))
}

/// Why an output must not be written where it was asked for.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Clash {
    /// In words.
    pub why: String,
    /// A directory or special file holds the name: the file system's refusal (as a
    /// write onto it would fail), not the user's bad choice of a name.
    pub in_the_way: bool,
}

impl Clash {
    fn protected(why: String) -> Option<Clash> {
        Some(Clash {
            why,
            in_the_way: false,
        })
    }
}

/// Why `target` must not be written by a run that reads `inputs`, or `None` when it
/// may be. `own` are the names of the writer's own set: a manifest that names
/// only those (an earlier run of the same writer) does not stop it.
///
/// Refused: a name that is a set's [`MANIFEST`] or lock; a directory or special file
/// in its place (a symbolic link to one too); a file the manifest in its directory
/// vouches for, where that set is another's; a file that is one of `inputs`, or lies
/// in an input directory.
pub fn output_clash(target: &Path, inputs: &[Input<'_>], own: &[&str]) -> Option<Clash> {
    let Some(name) = target.file_name().and_then(|n| n.to_str()) else {
        return Clash::protected("not a file name".into());
    };
    if name == MANIFEST || name == LOCK {
        return Clash::protected(format!(
            "{name} is the name of a chart set's own {}; write elsewhere",
            if name == MANIFEST { "manifest" } else { "lock" }
        ));
    }
    if let Ok(m) = target.symlink_metadata() {
        let followed = if m.file_type().is_symlink() {
            std::fs::metadata(target).ok()
        } else {
            Some(m)
        };
        if let Some(m) = followed {
            let why = if m.is_dir() {
                "a directory is in the way"
            } else if !m.is_file() {
                "not a regular file (a FIFO, socket or device): it is not replaced"
            } else {
                ""
            };
            if !why.is_empty() {
                return Some(Clash {
                    why: why.into(),
                    in_the_way: true,
                });
            }
        }
    }
    let dir = dir_of(target);
    if let Ok(Some(m)) = read_manifest(dir) {
        let another = !m.files.iter().all(|e| own.contains(&e.name.as_str()));
        if another && m.entry(name).is_some() {
            return Clash::protected(format!(
                "{name} is a file of the set {} vouches for; it is not replaced — write elsewhere",
                dir.join(MANIFEST).display()
            ));
        }
    }
    let at = canonical(target)?;
    for i in inputs {
        let Ok(input) = i.path.canonicalize() else {
            continue;
        };
        if input == at {
            return Clash::protected(format!(
                "it is {} {}, an input of this run; write elsewhere",
                i.flag,
                i.path.display()
            ));
        }
        if input.is_dir() && at.starts_with(&input) {
            return Clash::protected(format!(
                "it lies in {} {}, an input of this run; write elsewhere",
                i.flag,
                i.path.display()
            ));
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_vouched_file_an_input_a_manifest_and_a_directory_are_refused() {
        let tmp = tempfile::tempdir().expect("tmp");
        let set = tmp.path().join("set");
        super::super::publish_set(&set, &[("validation.json", b"{}")], &[]).expect("set");
        let vouched = output_clash(&set.join("validation.json"), &[], &[]);
        assert!(vouched.is_some_and(|c| c.why.contains("vouches for") && !c.in_the_way));
        // A set of the writer's own is replaced by it.
        assert_eq!(
            output_clash(&set.join("validation.json"), &[], &["validation.json"]),
            None
        );
        assert!(output_clash(&set.join(MANIFEST), &[], &[]).is_some());
        assert!(output_clash(&tmp.path().join(LOCK), &[], &[]).is_some());
        assert!(output_clash(&set, &[], &[])
            .is_some_and(|c| c.why.contains("directory") && c.in_the_way));
        let data = tmp.path().join("data");
        std::fs::create_dir(&data).expect("dir");
        let input = [Input {
            flag: "--data",
            path: &data,
        }];
        let inside = output_clash(&data.join("card.json"), &input, &[]);
        assert!(inside.is_some_and(|c| c.why.contains("--data")));
        let file = tmp.path().join("loads.csv");
        std::fs::write(&file, "x").expect("file");
        let input = [Input {
            flag: "--loads",
            path: &file,
        }];
        // Named another way, the same file.
        let other = tmp.path().join("set").join("..").join("loads.csv");
        assert!(output_clash(&other, &input, &[]).is_some_and(|c| c.why.contains("--loads")));
        assert_eq!(
            output_clash(&tmp.path().join("card.pdf"), &input, &[]),
            None
        );
    }
}
