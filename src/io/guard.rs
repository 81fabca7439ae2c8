//! Where an output must not land ([`output_clash`]): on a file a set's manifest vouches
//! for (a chart's validation.json or PDF), on the manifest or lock itself, on an input
//! of the same run, or on a special file (a FIFO, socket or device is refused on the
//! write side as on the read side, never replaced); and where a set must not be
//! published ([`set_clash`]): into an input, or into a directory holding another kind of
//! set.

use std::path::{Path, PathBuf};

use super::lock::LOCK;
use super::manifest::{read_manifest, SetError, MANIFEST};
use super::names::dir_of;
use super::set::{another_set, foreign};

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
    input_clash(target, inputs)
}

/// Why `target` must not be written because it is one of `inputs` or lies in one of
/// them, or `None`.
fn input_clash(target: &Path, inputs: &[Input<'_>]) -> Option<Clash> {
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

/// Why the set of the files named `own` must not be published into `dir` (as
/// [`publish_own_set_with`](super::publish_own_set_with) publishes it) by a run that
/// reads `inputs`, or `None` when it may be: checked before the run does its work, so
/// that a refusal costs nothing. The publish checks the manifest again under the
/// directory's lock.
///
/// Refused: `dir` one of `inputs` or inside an input directory; a file or special file
/// where the directory goes (a file a set vouches for, or an input, as
/// [`output_clash`] refuses it, else in the way); a manifest in `dir` that vouches for
/// a file not one of `own` (another kind of set: a chart's, a mission's) or that cannot
/// be read; any of `own` that [`output_clash`] refuses there, the why then naming it.
pub fn set_clash(dir: &Path, inputs: &[Input<'_>], own: &[&str]) -> Option<Clash> {
    if dir.as_os_str().is_empty() {
        return Clash::protected("not a directory name".into());
    }
    if std::fs::metadata(dir).is_ok_and(|m| !m.is_dir()) || is_dangling(dir) {
        return output_clash(dir, inputs, &[]).or_else(|| {
            Some(Clash {
                why: "not a directory: a file is in the way (the set's files go in a directory of their own)".into(),
                in_the_way: true,
            })
        });
    }
    if let Some(c) = input_clash(dir, inputs) {
        return Some(c);
    }
    match read_manifest(dir) {
        Ok(Some(m)) => {
            if let Some(name) = foreign(&m, &[], own) {
                return Clash::protected(another_set(name));
            }
        }
        Ok(None) => {}
        Err(e) => {
            return Some(Clash {
                in_the_way: matches!(e, SetError::Read { .. }),
                why: format!("{e}: it is not replaced; write to a directory of its own"),
            })
        }
    }
    own.iter().find_map(|name| {
        output_clash(&dir.join(name), inputs, own).map(|c| Clash {
            why: format!("{name}: {}", c.why),
            ..c
        })
    })
}

/// Whether `path` is a symbolic link to nothing: a directory cannot be made there.
fn is_dangling(path: &Path) -> bool {
    path.symlink_metadata()
        .is_ok_and(|m| m.file_type().is_symlink())
        && std::fs::metadata(path).is_err()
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

    #[test]
    fn a_set_goes_into_no_input_no_other_set_and_no_file() {
        let tmp = tempfile::tempdir().expect("tmp");
        let own = ["card.pdf", "card.json"];
        let fresh = tmp.path().join("card");
        assert_eq!(set_clash(&fresh, &[], &own), None);
        // Its own set, published before: replaced.
        super::super::publish_set(&fresh, &[("card.pdf", b"%PDF")], &[]).expect("card");
        assert_eq!(set_clash(&fresh, &[], &own), None);
        // Another kind of set.
        let chart = tmp.path().join("chart");
        super::super::publish_set(&chart, &[("validation.json", b"{}")], &[]).expect("set");
        let c = set_clash(&chart, &[], &own).expect("another set");
        assert!(c.why.contains("validation.json among them") && !c.in_the_way);
        // An input directory, and a directory inside it.
        let data = tmp.path().join("data");
        std::fs::create_dir(&data).expect("dir");
        let input = [Input {
            flag: "--data",
            path: &data,
        }];
        for d in [data.clone(), data.join("cards")] {
            let c = set_clash(&d, &input, &own).expect("an input");
            assert!(c.why.contains("--data") && !c.in_the_way, "{}", c.why);
        }
        // A file where the directory goes: in the way, unless it is an input.
        let file = tmp.path().join("notes");
        std::fs::write(&file, "mine").expect("file");
        assert!(set_clash(&file, &[], &own).is_some_and(|c| c.in_the_way));
        let input = [Input {
            flag: "--loads",
            path: &file,
        }];
        assert!(set_clash(&file, &input, &own).is_some_and(|c| !c.in_the_way));
        // A directory where one of its files goes: in the way, named.
        std::fs::create_dir(fresh.join("card.json")).expect("dir");
        let c = set_clash(&fresh, &[], &own).expect("in the way");
        assert!(
            c.why.starts_with("card.json: ") && c.in_the_way,
            "{}",
            c.why
        );
        assert!(set_clash(Path::new(""), &[], &own).is_some());
    }
}
