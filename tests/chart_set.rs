//! The chart is replaced as a whole or not at all (src/io/set.rs `publish_set`): a
//! write interrupted or failing at any step leaves a reader the complete old set or
//! the complete new one, never a mix; the next run leaves no temporary behind; files
//! of an earlier set that a run does not write go with it, and no other file does.

use std::collections::BTreeMap;
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::path::Path;

use retrorig::io::{
    publish_set, publish_set_with, read_set, vouch, withdraw_set, write_atomic, LOCK, MANIFEST,
};
use retrorig::render::export::KNOWN_FILES;

mod common;
use common::{retrorig, small_data};

type Set = BTreeMap<String, Vec<u8>>;

fn set(files: &[(&str, &str)]) -> Set {
    files
        .iter()
        .map(|(n, b)| ((*n).to_string(), b.as_bytes().to_vec()))
        .collect()
}

fn as_files(s: &Set) -> Vec<(&str, &[u8])> {
    s.iter().map(|(n, b)| (n.as_str(), b.as_slice())).collect()
}

fn old_set() -> Set {
    set(&[
        ("rigging-chart.pdf", "old pdf"),
        ("rigging-chart.csv", "old csv"),
        ("validation.json", "old json"),
        ("changes.csv", "old changes"),
    ])
}

fn new_set() -> Set {
    set(&[
        ("rigging-chart.pdf", "new pdf"),
        ("rigging-chart.csv", "new csv"),
        ("validation.json", "new json"),
    ])
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .expect("read dir")
        .map(|e| e.expect("entry").file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The names a complete set leaves in its directory: its files and the manifest.
fn names_of(s: &Set) -> Vec<String> {
    let mut v: Vec<String> = s.keys().cloned().chain([MANIFEST.to_string()]).collect();
    v.sort();
    v
}

fn strays(dir: &Path) -> Vec<String> {
    names(dir)
        .into_iter()
        .filter(|n| n.contains("retrorig-") || n.ends_with(".tmp"))
        .collect()
}

/// What a reader following the manifest finds.
fn read(dir: &Path) -> Option<Set> {
    read_set(dir)
        .expect("the manifest's set is found whole")
        .map(|v| v.into_iter().collect())
}

/// The stages of one publish of `new` over `old`.
fn stages(old: Option<&Set>, new: &Set) -> Vec<String> {
    let tmp = tempfile::tempdir().expect("temp dir");
    seed(tmp.path(), old);
    let mut seen = Vec::new();
    publish_set_with(tmp.path(), &as_files(new), &KNOWN_FILES, &mut |s| {
        seen.push(s.to_string());
        Ok(())
    })
    .expect("publish");
    seen
}

/// `old` in `dir`: published with its manifest, or `None` for an empty directory.
fn seed(dir: &Path, old: Option<&Set>) {
    if let Some(old) = old {
        publish_set(dir, &as_files(old), &KNOWN_FILES).expect("old set");
    }
}

/// Every file in place that the manifest vouches for belongs to `expected`.
fn vouched_files_belong_to(dir: &Path, expected: &Set) {
    for n in names(dir).iter().filter(|n| n.as_str() != MANIFEST) {
        let path = dir.join(n);
        let Ok(bytes) = std::fs::read(&path) else {
            continue;
        };
        if vouch(&path, &bytes).is_ok() {
            assert_eq!(
                expected.get(n),
                Some(&bytes),
                "{n} is vouched for but not of the set read"
            );
        }
    }
}

/// The writers into an output directory other than a chart's publish, each run after
/// a killed publish and before the next: a study's figure ([`write_atomic`]), the
/// removal of an earlier suggestion ([`withdraw_set`]) in a directory inside it, and
/// a set published into that directory.
fn other_writers(dir: &Path) {
    write_atomic(&dir.join("hist.svg"), b"<svg/>").expect("a figure");
    let inner = dir.join("suggested");
    publish_set(&inner, &as_files(&new_set()), &KNOWN_FILES).expect("a suggestion");
    withdraw_set(&inner, &KNOWN_FILES).expect("the suggestion withdrawn");
    std::fs::remove_dir(&inner).expect("left empty");
    std::fs::remove_file(dir.join("hist.svg")).expect("the figure");
}

#[test]
fn a_run_killed_at_any_step_leaves_the_old_set_or_the_new_one_through_every_other_writer() {
    let (old, new) = (old_set(), new_set());
    let all = stages(Some(&old), &new);
    assert!(all.len() > 8, "{all:?}");
    for at in &all {
        let tmp = tempfile::tempdir().expect("temp dir");
        let dir = tmp.path();
        seed(dir, Some(&old));
        // A panic skips every clean-up the writer would do, as SIGKILL does.
        let r = catch_unwind(AssertUnwindSafe(|| {
            publish_set_with(dir, &as_files(&new), &KNOWN_FILES, &mut |s| {
                if s.to_string() == *at {
                    panic!("killed before {s}");
                }
                Ok(())
            })
        }));
        assert!(r.is_err(), "{at}: not interrupted");
        let found = read(dir).unwrap_or_else(|| panic!("{at}: no set found"));
        assert!(found == old || found == new, "{at}: a mix: {found:?}");
        vouched_files_belong_to(dir, &found);
        // Every other writer leaves the set the manifest names whole, in place.
        other_writers(dir);
        assert_eq!(
            read(dir).as_ref(),
            Some(&found),
            "{at}: after the other writers"
        );
        for (n, b) in &found {
            assert_eq!(
                &std::fs::read(dir.join(n)).expect("in place"),
                b,
                "{at}: {n}"
            );
        }
        assert!(strays(dir).is_empty(), "{at}: {:?}", strays(dir));
        // The next run replaces it and leaves nothing else.
        publish_set(dir, &as_files(&new), &KNOWN_FILES).expect("next run");
        assert_eq!(read(dir), Some(new.clone()), "{at}");
        assert_eq!(names(dir), names_of(&new), "{at}: strays");
    }
}

#[test]
fn a_withdrawn_set_is_never_vouched_for_whenever_the_withdrawal_stops() {
    // The manifest goes first: from then on nothing is vouched for, and the files go
    // after it; a user's file beside them stays.
    let tmp = tempfile::tempdir().expect("temp dir");
    let dir = tmp.path();
    seed(dir, Some(&old_set()));
    std::fs::write(dir.join("notes.txt"), "mine").expect("user's file");
    withdraw_set(dir, &KNOWN_FILES).expect("withdrawn");
    assert_eq!(names(dir), vec!["notes.txt".to_string()]);
    assert!(read(dir).is_none());
    // Nothing to withdraw is no error.
    withdraw_set(dir, &KNOWN_FILES).expect("again");
    withdraw_set(&dir.join("absent"), &KNOWN_FILES).expect("no directory");
}

#[test]
fn a_run_killed_over_an_unvouched_chart_leaves_it_untouched_or_vouches_for_nothing() {
    // A chart written before manifests existed: files, no chart-set.json.
    let (old, new) = (old_set(), new_set());
    let plant = |dir: &Path| {
        for (n, b) in &old {
            std::fs::write(dir.join(n), b).expect("old file");
        }
    };
    let tmp = tempfile::tempdir().expect("temp dir");
    plant(tmp.path());
    let mut all = Vec::new();
    publish_set_with(tmp.path(), &as_files(&new), &KNOWN_FILES, &mut |s| {
        all.push(s.to_string());
        Ok(())
    })
    .expect("publish");
    assert!(all.contains(&"withdraw".to_string()), "{all:?}");
    for at in &all {
        let tmp = tempfile::tempdir().expect("temp dir");
        let dir = tmp.path();
        plant(dir);
        let r = catch_unwind(AssertUnwindSafe(|| {
            publish_set_with(dir, &as_files(&new), &KNOWN_FILES, &mut |s| {
                if s.to_string() == *at {
                    panic!("killed before {s}");
                }
                Ok(())
            })
        }));
        assert!(r.is_err(), "{at}");
        if dir.join(MANIFEST).exists() {
            match read(dir) {
                Some(found) => assert_eq!(found, new, "{at}"),
                None => {
                    for n in old.keys() {
                        let path = dir.join(n);
                        // Removed already (changes.csv), or any file in place:
                        // nothing is vouched for.
                        let Ok(b) = std::fs::read(&path) else {
                            continue;
                        };
                        assert!(vouch(&path, &b).is_err(), "{at}: {n} vouched for");
                    }
                }
            }
        } else {
            for (n, b) in &old {
                assert_eq!(&std::fs::read(dir.join(n)).expect("old"), b, "{at}: {n}");
            }
        }
        publish_set(dir, &as_files(&new), &KNOWN_FILES).expect("next run");
        assert_eq!(names(dir), names_of(&new), "{at}: strays");
    }
}

#[test]
fn a_step_failing_with_a_full_disk_leaves_the_old_set_whole_and_no_temporary() {
    let (old, new) = (old_set(), new_set());
    for at in stages(Some(&old), &new) {
        let tmp = tempfile::tempdir().expect("temp dir");
        let dir = tmp.path();
        seed(dir, Some(&old));
        let r = publish_set_with(dir, &as_files(&new), &KNOWN_FILES, &mut |s| {
            if s.to_string() == at {
                return Err(std::io::Error::from_raw_os_error(28)); // ENOSPC
            }
            Ok(())
        });
        if at == "clean" {
            // After the commit: the new set is in place; its staging directory is left
            // for the next run to remove.
            r.expect("committed");
            assert_eq!(read(dir), Some(new.clone()));
            publish_set(dir, &as_files(&new), &KNOWN_FILES).expect("next run");
            assert_eq!(names(dir), names_of(&new));
            continue;
        }
        let e = r.expect_err(&at);
        assert!(e.path.starts_with(dir), "{at}: {e}");
        assert!(e.to_string().contains("No space left"), "{at}: {e}");
        assert_eq!(names(dir), names_of(&old), "{at}");
        for (n, b) in &old {
            assert_eq!(&std::fs::read(dir.join(n)).expect("old"), b, "{at}: {n}");
        }
        assert_eq!(read(dir), Some(old.clone()), "{at}");
    }
}

#[test]
fn a_directory_in_the_way_leaves_the_old_set_and_names_the_path() {
    let (old, new) = (old_set(), new_set());
    let tmp = tempfile::tempdir().expect("temp dir");
    let dir = tmp.path();
    seed(dir, Some(&old));
    std::fs::remove_file(dir.join("validation.json")).expect("rm");
    std::fs::create_dir(dir.join("validation.json")).expect("mkdir");
    let e = publish_set(dir, &as_files(&new), &KNOWN_FILES).expect_err("in the way");
    assert_eq!(e.path, dir.join("validation.json"));
    for n in ["rigging-chart.pdf", "rigging-chart.csv", "changes.csv"] {
        assert_eq!(std::fs::read(dir.join(n)).expect("old"), old[n], "{n}");
    }
    assert!(strays(dir).is_empty(), "{:?}", strays(dir));
}

#[test]
fn files_of_the_earlier_set_go_with_it_and_no_other_file_does() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let dir = tmp.path();
    // The earlier set: a `design` run's, with design.json and a change list. Beside
    // it, files of the user's own, some named like temporaries of other tools or of
    // older versions of this one.
    let mut old = old_set();
    old.insert("design.json".into(), b"old design".to_vec());
    seed(dir, Some(&old));
    let theirs = [
        "notes.txt",
        "fig.part",
        ".rigging-chart.pdf.tmp-123",
        ".retrorig-staging-mine",
    ];
    for n in theirs {
        std::fs::write(dir.join(n), "user data").expect("user file");
    }
    let new = new_set();
    publish_set(dir, &as_files(&new), &KNOWN_FILES).expect("publish");
    let mut expected = names_of(&new);
    expected.extend(theirs.iter().map(|s| (*s).to_string()));
    expected.sort();
    assert_eq!(names(dir), expected);
    for n in theirs {
        assert_eq!(
            std::fs::read(dir.join(n)).expect("kept"),
            b"user data",
            "{n}"
        );
    }
}

#[test]
fn a_temporary_a_killed_figure_write_left_is_removed_and_a_users_part_file_kept() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let dir = tmp.path();
    std::fs::write(dir.join(".fig.png.retrorig-Ab12Cd.tmp"), "half a png").expect("stray");
    std::fs::write(dir.join("fig.part"), "user data").expect("user file");
    retrorig::io::write_atomic(&dir.join("fig.png"), b"png").expect("write");
    assert_eq!(names(dir), ["fig.part", "fig.png"]);
}

// The command line.

fn chart(data: &Path, out: &Path, seed: &str, fault: Option<&str>) -> std::process::Output {
    let mut cmd = retrorig();
    cmd.args(["chart", "--quiet", "--cases", "2000", "--seed", seed])
        .arg("--data")
        .arg(data)
        .arg("--out")
        .arg(out);
    if let Some(f) = fault {
        cmd.env("RETRORIG_FAULT", f);
    }
    cmd.output().expect("run")
}

fn files(dir: &Path) -> Set {
    names(dir)
        .into_iter()
        .filter(|n| !n.starts_with('.') && dir.join(n).is_file())
        .map(|n| {
            let b = std::fs::read(dir.join(&n)).expect("read");
            (n, b)
        })
        .collect()
}

/// The run failed with exit code `code` and one stderr line naming `path`; that line.
fn one_line_naming(o: &std::process::Output, code: i32, path: &Path) -> String {
    assert_eq!(o.status.code(), Some(code), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(&path.display().to_string()), "{err}");
    err
}

#[test]
fn cli_a_directory_in_the_way_exits_3_naming_it_and_keeps_the_old_chart() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("D");
    assert!(chart(&data, &out, "1", None).status.success());
    std::fs::remove_file(out.join("validation.json")).expect("rm");
    std::fs::create_dir(out.join("validation.json")).expect("mkdir");
    let before = files(&out);
    let o = chart(&data, &out, "2", None);
    // The file system's refusal (I/O, 3), not the input's (2).
    one_line_naming(&o, 3, &out.join("validation.json"));
    assert_eq!(files(&out), before);
    assert!(strays(&out).is_empty(), "{:?}", strays(&out));
}

#[test]
fn cli_a_full_disk_exits_3_naming_the_file_and_keeps_the_old_chart() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("D");
    assert!(chart(&data, &out, "1", None).status.success());
    let before = files(&out);
    assert!(before.contains_key(MANIFEST));
    // While staging, and half-way through the renames (after the PDF and the CSV).
    for at in ["stage:validation.json", "replace:validation.json"] {
        let o = chart(&data, &out, "2", Some(&format!("enospc@{at}")));
        let err = one_line_naming(&o, 3, &out.join("validation.json"));
        assert!(err.contains("No space left"), "{err}");
        assert_eq!(files(&out), before, "{at}");
        assert!(strays(&out).is_empty(), "{at}: {:?}", strays(&out));
    }
}

#[test]
fn cli_a_run_killed_mid_swap_leaves_lookup_the_old_chart_and_the_next_run_cleans_up() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("D");
    assert!(chart(&data, &out, "1", None).status.success());
    let old = files(&out);
    // Killed after the new PDF and CSV replaced the old ones, before validation.json.
    let o = chart(&data, &out, "2", Some("kill@replace:validation.json"));
    assert!(!o.status.success() && o.status.code().is_none(), "{o:?}");
    assert_ne!(files(&out)["rigging-chart.csv"], old["rigging-chart.csv"]);
    let found = read(&out).expect("a set");
    let old_set: Set = old
        .clone()
        .into_iter()
        .filter(|(n, _)| n != MANIFEST)
        .collect();
    assert_eq!(
        found, old_set,
        "the manifest still names the old set, found whole"
    );
    let lookup = |file: &str| {
        retrorig()
            .args(["lookup", "3000", "kg", "--data"])
            .arg(&data)
            .arg("--chart")
            .arg(out.join(file))
            .output()
            .expect("lookup")
    };
    // The new CSV is refused; the old validation.json is still the chart's.
    let o = lookup("rigging-chart.csv");
    // A file the manifest does not name is not vouched for: no answer (1).
    let err = one_line_naming(&o, 1, &out.join("rigging-chart.csv"));
    assert!(err.contains(MANIFEST), "{err}");
    let o = lookup("validation.json");
    assert!(
        String::from_utf8_lossy(&o.stdout).starts_with("Load 3,000 kg"),
        "the old validation.json answers: {o:?}"
    );
    // The next run publishes the whole new set and leaves no temporary.
    assert!(chart(&data, &out, "2", None).status.success());
    assert!(strays(&out).is_empty(), "{:?}", strays(&out));
    let clean = tmp.path().join("clean");
    assert!(chart(&data, &clean, "2", None).status.success());
    assert_eq!(files(&out), files(&clean));
}

#[test]
fn cli_a_later_run_without_compare_removes_the_stale_change_list() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let (a, b) = (tmp.path().join("A"), tmp.path().join("B"));
    assert!(chart(&data, &a, "1", None).status.success());
    let mut cmd = retrorig();
    let o = cmd
        .args([
            "chart", "--quiet", "--cases", "2000", "--seed", "1", "--data",
        ])
        .arg(&data)
        .arg("--out")
        .arg(&b)
        .arg("--compare")
        .arg(&a)
        .output()
        .expect("run");
    assert!(o.status.success(), "{o:?}");
    assert!(b.join("changes.csv").is_file());
    assert!(chart(&data, &b, "1", None).status.success());
    assert!(!b.join("changes.csv").exists(), "{:?}", names(&b));
    // The set, and the lock file runs into the directory take turns on.
    assert_eq!(
        names(&b),
        [
            LOCK,
            MANIFEST,
            "rigging-chart.csv",
            "rigging-chart.pdf",
            "validation.json"
        ]
    );
    // The manifest names each file with its SHA-256, and the reader finds them all.
    let found = read(&b).expect("set");
    assert_eq!(found.len(), 3);
}

#[test]
fn cli_chart_does_not_replace_a_designed_set_unless_asked() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("D");
    let design = retrorig()
        .args(["design", "--quiet", "--cases", "1000", "--data"])
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("design");
    assert!(design.status.success(), "{design:?}");
    let designed = files(&out);
    assert!(designed.contains_key("design.json"));
    // `chart` would put the solver's chart where the certified one is: refused, in
    // one line naming the way to do it anyway, and nothing touched.
    let o = chart(&data, &out, "1", None);
    let err = one_line_naming(&o, 2, &out);
    assert!(err.contains("--replace-designed"), "{err}");
    assert_eq!(files(&out), designed);
    // Asked for, it replaces the set (design.json with it: it would describe a chart
    // that is no longer there).
    let o = retrorig()
        .args([
            "chart",
            "--quiet",
            "--cases",
            "2000",
            "--replace-designed",
            "--data",
        ])
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("chart");
    assert!(o.status.success(), "{o:?}");
    assert!(!out.join("design.json").exists());
}

#[test]
fn cli_a_second_run_into_a_directory_in_use_is_refused_at_once() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("D");
    assert!(chart(&data, &out, "1", None).status.success());
    let before = files(&out);
    // Another run holds the directory: this process takes the run lock itself.
    let held = retrorig::io::lock_run(&out).expect("the lock is free");
    let o = chart(&data, &out, "2", None);
    let err = one_line_naming(&o, 2, &out);
    assert!(err.contains("another retrorig run"), "{err}");
    // It names the holder: this test's process.
    assert!(
        err.contains(&format!("(process {})", std::process::id())),
        "{err}"
    );
    assert_eq!(files(&out), before, "nothing written");
    drop(held);
    assert!(chart(&data, &out, "2", None).status.success(), "free again");
}

#[test]
fn cli_a_plot_written_after_a_killed_publish_keeps_the_old_set() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("D");
    assert!(chart(&data, &out, "1", None).status.success());
    let old: Set = files(&out)
        .into_iter()
        .filter(|(n, _)| n != MANIFEST)
        .collect();
    // Killed mid-swap: the old set's replaced files are only in the staging directory.
    let o = chart(&data, &out, "2", Some("kill@replace:validation.json"));
    assert!(o.status.code().is_none(), "{o:?}");
    // Another writer into the same directory: a study's figure.
    let plot = retrorig()
        .args(["study", "histogram", "--cases", "2000", "--plot"])
        .arg(out.join("hist.svg"))
        .output()
        .expect("study");
    assert!(plot.status.success(), "{plot:?}");
    // The set the manifest names is whole, in place, and nothing of ours is left.
    assert_eq!(read(&out).expect("a set"), old);
    for (name, bytes) in &old {
        assert_eq!(&std::fs::read(out.join(name)).expect(name), bytes, "{name}");
    }
    assert!(strays(&out).is_empty(), "{:?}", strays(&out));
}

/// A copy of the repository's templates in `dir`, with `edit` applied to (layout, notes).
fn templates(dir: &Path, edit: impl Fn(&mut String, &mut String)) -> std::path::PathBuf {
    let t = dir.join("templates");
    std::fs::create_dir_all(&t).expect("templates dir");
    let mut layout = include_str!("../templates/chart-layout.json").to_string();
    let mut notes = include_str!("../templates/notes.md").to_string();
    let before = (layout.clone(), notes.clone());
    edit(&mut layout, &mut notes);
    assert_ne!(
        (&layout, &notes),
        (&before.0, &before.1),
        "the edit changed nothing"
    );
    std::fs::write(t.join("chart-layout.json"), layout).expect("layout");
    std::fs::write(t.join("notes.md"), notes).expect("notes");
    t
}

#[test]
fn cli_a_template_the_pdf_cannot_print_is_refused_before_the_monte_carlo() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    type Edit = Box<dyn Fn(&mut String, &mut String)>;
    let cases: [(&str, Edit, &str); 3] = [
        (
            "a glyph the font lacks",
            Box::new(|_, n| {
                *n = n.replacen("## Chart pages\n- ", "## Chart pages\n- \u{6f22} ", 1)
            }),
            "notes.md:",
        ),
        (
            "notes that leave no room for a row",
            Box::new(|l, _| *l = l.replace("\"body\": 9.5", "\"body\": 40")),
            "chart notes take",
        ),
        (
            "a figure over the raster budget",
            Box::new(|l, _| {
                *l = l
                    .replace("\"page_size\": \"handbook\"", "\"page_size\": \"custom\", \"page_width_mm\": 1000, \"page_height_mm\": 1000")
                    .replace("\"plot_dpi\": 300", "\"plot_dpi\": 1200")
            }),
            "over the 1,024 MB budget",
        ),
    ];
    for (what, edit, needle) in cases {
        let dir = tmp.path().join(what.replace(' ', "-"));
        let t = templates(&dir, edit);
        let out = dir.join("out");
        let o = retrorig()
            .args(["chart", "--cases", "64", "--data"])
            .arg(&data)
            .arg("--templates")
            .arg(&t)
            .arg("--out")
            .arg(&out)
            .output()
            .expect("run");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{what}: {err}");
        assert_eq!(err.lines().count(), 1, "{what}: {err}");
        assert!(err.contains(needle), "{what}: {err}");
        // Refused at the start: no Monte Carlo ran (its summary is the first thing on
        // stdout) and nothing was written.
        assert!(
            o.stdout.is_empty(),
            "{what}: {}",
            String::from_utf8_lossy(&o.stdout)
        );
        assert!(!out.exists(), "{what}: the output directory was made");
    }
}

/// The state letter of process `pid` (`T` when stopped), from /proc.
fn process_state(pid: u32) -> Option<char> {
    let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // "pid (comm) S …": the state follows the command's closing parenthesis.
    stat.rsplit_once(") ")?.1.chars().next()
}

#[test]
fn cli_a_writer_behind_a_stopped_run_says_so_once_and_gives_up_after_the_stated_wait() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("D");
    assert!(chart(&data, &out, "1", None).status.success());
    // A chart stopped mid-publish (as by ^Z), holding the directory's lock.
    let mut stopped = std::process::Command::new(assert_cmd::cargo::cargo_bin("retrorig"))
        .args([
            "chart", "--quiet", "--cases", "2000", "--seed", "2", "--data",
        ])
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .env("RETRORIG_FAULT", "stop@replace:validation.json")
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::null())
        .spawn()
        .expect("spawn");
    let pid = stopped.id();
    let started = std::time::Instant::now();
    while process_state(pid) != Some('T') {
        assert!(
            started.elapsed() < std::time::Duration::from_secs(120),
            "the chart never reached its publish"
        );
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    // A figure written into the same directory waits, says so once, and gives up.
    let plot = retrorig()
        .args(["study", "histogram", "--cases", "2000", "--plot"])
        .arg(out.join("hist.svg"))
        .env("RETRORIG_LOCK_WAIT", "0.5")
        .output()
        .expect("study");
    let err = String::from_utf8_lossy(&plot.stderr);
    assert_eq!(plot.status.code(), Some(3), "{err}");
    let lines: Vec<&str> = err.lines().collect();
    assert_eq!(lines.len(), 2, "{err}");
    let holder = format!("(process {pid})");
    assert!(
        lines[0].contains("waiting for another retrorig run") && lines[0].contains(&holder),
        "{err}"
    );
    assert!(lines[0].contains("at most 0.5 s"), "{err}");
    assert!(
        lines[1].starts_with("error:")
            && lines[1].contains(&holder)
            && lines[1].contains("gave up"),
        "{err}"
    );
    assert!(!out.join("hist.svg").exists());
    // Resumed, the stopped chart finishes its publish: the new set, whole.
    // SAFETY: kill(2) with a valid signal, on our own child.
    #[allow(unsafe_code)]
    unsafe {
        libc::kill(pid as libc::pid_t, libc::SIGCONT);
    }
    assert!(stopped.wait().expect("wait").success());
    let set = read(&out).expect("a set");
    assert_eq!(
        set,
        files(&out)
            .into_iter()
            .filter(|(n, _)| n != MANIFEST)
            .collect::<Set>()
    );
    // An unreadable wait is refused before anything runs.
    let bad = retrorig()
        .args(["study", "histogram", "--cases", "2000", "--plot"])
        .arg(out.join("hist.svg"))
        .env("RETRORIG_LOCK_WAIT", "soon")
        .output()
        .expect("study");
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("RETRORIG_LOCK_WAIT"));
}

/// The chart id a validation.json records.
fn chart_id_of(json: &[u8]) -> String {
    let v: serde_json::Value = serde_json::from_slice(json).expect("parses");
    v["chart_id"].as_str().expect("chart_id").to_string()
}

/// The chart id of the set in `dir` as its validation.json records it.
fn chart_id_in(dir: &Path) -> String {
    chart_id_of(&std::fs::read(dir.join("validation.json")).expect("json"))
}

#[test]
fn cli_a_run_sigkilled_at_each_kind_of_step_leaves_every_other_writer_and_reader_a_whole_set() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let bin = assert_cmd::cargo::cargo_bin("retrorig");
    let quick = ["--quiet", "--cases", "64", "--max-cases", "64"];
    let chart = |seed: &str, out: &Path, extra: &[&str], fault: Option<String>| {
        let mut c = std::process::Command::new(&bin);
        c.args(["chart", "--seed", seed])
            .args(quick)
            .args(extra)
            .arg("--data")
            .arg(&data)
            .arg("--out")
            .arg(out);
        if let Some(f) = fault {
            c.env("RETRORIG_FAULT", f);
        }
        c
    };
    let old_dir = tmp.path().join("old");
    assert!(chart("1", &old_dir, &[], None)
        .output()
        .expect("run")
        .status
        .success());
    let old = read(&old_dir).expect("old set");
    let old_id = chart_id_in(&old_dir);
    // Steps before the commit (a file staged, one renamed into place), the commit,
    // and after it; every step of every kind is killed in the library's own test.
    let steps = [
        "stage:validation.json",
        "replace:validation.json",
        "publish",
        "clean",
    ];
    std::thread::scope(|scope| {
        for (i, step) in steps.iter().enumerate() {
            let (tmp, chart, bin, data, old) = (tmp.path(), &chart, &bin, &data, &old);
            let old_id = old_id.as_str();
            scope.spawn(move || {
                let out = tmp.join(format!("D{i}"));
                std::fs::create_dir(&out).expect("dir");
                for (n, b) in old.iter().chain([(
                    &MANIFEST.to_string(),
                    &std::fs::read(old_dir_manifest(tmp)).expect("manifest"),
                )]) {
                    std::fs::write(out.join(n), b).expect("old file");
                }
                // Stopped exactly before the step, then killed by a real SIGKILL.
                let mut child = chart("2", &out, &[], Some(format!("stop@{step}")))
                    .stdout(std::process::Stdio::null())
                    .spawn()
                    .expect("spawn");
                while process_state(child.id()) != Some('T') {
                    assert!(child.try_wait().expect("wait").is_none(), "{step}: ended");
                    std::thread::sleep(std::time::Duration::from_millis(10));
                }
                child.kill().expect("SIGKILL");
                assert!(child.wait().expect("wait").code().is_none(), "{step}");
                // Killed before its commit the old chart stands; after it, the new.
                let found = read(&out).unwrap_or_else(|| panic!("{step}: no set"));
                let id = chart_id_of(&found["validation.json"]);
                assert_eq!(id == old_id, *step != "clean", "{step}");
                // Readers first, before any writer has recovered the directory: the
                // rigger's lookup answers from the vouched chart or from none.
                let lookup = std::process::Command::new(bin)
                    .args(["lookup", "2700", "kg", "--chart"])
                    .arg(out.join("validation.json"))
                    .arg("--data")
                    .arg(data)
                    .output()
                    .expect("lookup");
                let (said, err) = (
                    String::from_utf8_lossy(&lookup.stdout),
                    String::from_utf8_lossy(&lookup.stderr),
                );
                assert!(
                    said.contains(&id)
                        || (lookup.status.code() == Some(1) && err.contains("is not the file")),
                    "{step}: {said}{err}"
                );
                // --compare reads what the manifest vouches for, or refuses.
                let dir = out.display().to_string();
                let compared = chart("3", &tmp.join(format!("C{i}")), &["--compare", &dir], None)
                    .output()
                    .expect("compare");
                let text = String::from_utf8_lossy(&compared.stdout);
                assert!(compared.status.success(), "{step}: {compared:?}");
                assert!(
                    text.contains(&format!("the solver's chart {id} (validation.json)")),
                    "{step}: compared with another chart than the vouched {id}: {text}"
                );
                // Then the other writers: a figure, and the next chart.
                let plot = std::process::Command::new(bin)
                    .args(["study", "histogram", "--cases", "2000", "--plot"])
                    .arg(out.join("hist.svg"))
                    .output()
                    .expect("study");
                assert!(plot.status.success(), "{step}: {plot:?}");
                assert_eq!(read(&out).as_ref(), Some(&found), "{step}: changed");
                for (n, b) in &found {
                    assert_eq!(
                        &std::fs::read(out.join(n)).expect("in place"),
                        b,
                        "{step}: {n}"
                    );
                }
                assert!(chart("2", &out, &[], None)
                    .output()
                    .expect("run")
                    .status
                    .success());
                assert!(read(&out).is_some(), "{step}");
                assert!(strays(&out).is_empty(), "{step}: {:?}", strays(&out));
            });
        }
    });
}

/// The manifest of the old set the test above copies.
fn old_dir_manifest(tmp: &Path) -> std::path::PathBuf {
    tmp.join("old").join(MANIFEST)
}

/// `cmd` run to its end, or killed and failed after a minute: a read that blocks on a
/// special file must never hang the test run.
fn within_a_minute(cmd: &mut std::process::Command) -> std::process::Output {
    let mut child = cmd
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn");
    let started = std::time::Instant::now();
    while child.try_wait().expect("wait").is_none() {
        if started.elapsed() > std::time::Duration::from_secs(60) {
            let _ = child.kill();
            panic!("{cmd:?} never ended");
        }
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    child.wait_with_output().expect("output")
}

fn mkfifo(path: &Path) {
    let _ = std::fs::remove_file(path);
    let made = std::process::Command::new("mkfifo")
        .arg(path)
        .status()
        .expect("mkfifo");
    assert!(made.success());
}

/// A run that refused a special file in its place: exit 2 or 3, saying what it is.
fn refused_unopened(o: &std::process::Output) {
    assert!(matches!(o.status.code(), Some(2 | 3)), "{o:?}");
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("not a regular file"),
        "{o:?}"
    );
}

#[test]
fn cli_a_special_file_where_a_file_is_read_is_refused_not_opened() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("D");
    assert!(chart(&data, &out, "1", None).status.success());
    let bin = assert_cmd::cargo::cargo_bin("retrorig");
    let run = |args: &[&str]| {
        let mut c = std::process::Command::new(&bin);
        c.args(args);
        within_a_minute(&mut c)
    };
    let s = |p: &Path| p.display().to_string();
    // A data file.
    let fifo_data = tmp.path().join("fifo-data");
    std::fs::create_dir(&fifo_data).expect("dir");
    for f in common::DATA_FILES {
        std::fs::copy(data.join(f), fifo_data.join(f)).expect("copy");
    }
    mkfifo(&fifo_data.join("parachutes.csv"));
    let o = run(&["tables", "--data", &s(&fifo_data)]);
    assert!(matches!(o.status.code(), Some(2 | 3)), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("parachutes.csv: not a regular file"));
    // A template.
    let t = templates(tmp.path(), |_, n| n.push('\n'));
    mkfifo(&t.join("notes.md"));
    let o = run(&[
        "chart",
        "--templates",
        &s(&t),
        "--out",
        &s(&tmp.path().join("T")),
    ]);
    assert!(matches!(o.status.code(), Some(2 | 3)), "{o:?}");
    assert!(
        String::from_utf8_lossy(&o.stderr).contains("notes.md: could not read: not a regular file")
    );
    // The chart a rigger holds, and its manifest.
    let held = tmp.path().join("held");
    std::fs::create_dir(&held).expect("dir");
    for (n, b) in files(&out) {
        std::fs::write(held.join(n), b).expect("copy");
    }
    mkfifo(&held.join("validation.json"));
    let chart_file = s(&held.join("validation.json"));
    let o = run(&[
        "lookup",
        "2700",
        "kg",
        "--data",
        &s(&data),
        "--chart",
        &chart_file,
    ]);
    refused_unopened(&o);
    std::fs::remove_file(held.join("validation.json")).expect("fifo");
    std::fs::write(
        held.join("validation.json"),
        &files(&out)["validation.json"],
    )
    .expect("copy");
    mkfifo(&held.join(MANIFEST));
    let o = run(&[
        "lookup",
        "2700",
        "kg",
        "--data",
        &s(&data),
        "--chart",
        &chart_file,
    ]);
    refused_unopened(&o);
    let o = run(&[
        "chart",
        "--data",
        &s(&data),
        "--compare",
        &s(&held),
        "--out",
        &s(&tmp.path().join("C")),
    ]);
    refused_unopened(&o);
}
