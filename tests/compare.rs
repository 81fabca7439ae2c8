//! `chart --compare` and `design --compare`: like compared with like (a designed chart
//! with a designed one, the solver's with the solver's; the other kind refused in one
//! line before anything runs), the causes in words from the catalogues the charts
//! record, the old wording for a chart that records none, and no directory of the
//! machine in anything the runs write.

use std::path::{Path, PathBuf};

use retrorig::chart::model::{FileHash, Provenance};
use serde_json::Value;

mod common;
use common::{pdftotext, refused, small_data};

/// `chart` or `design` of `data` into `out` with few cases (2,048 per row and
/// temperature at the first look) and `extra`; the run's output.
fn run(command: &str, data: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    common::on_data(
        command,
        data,
        out,
        &[&["--quiet", "--cases", "2000"], extra].concat(),
    )
}

/// As [`run`], and it succeeds; its stdout.
fn ok(command: &str, data: &Path, out: &Path, extra: &[&str]) -> String {
    let o = run(command, data, out, extra);
    assert!(
        o.status.success(),
        "{command} {extra:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

/// As [`run`] with `--compare`: it succeeds, or exits 1 after writing only because a
/// weight that passed in the previous chart no longer does (the comparison's gate; a
/// changed catalogue may well lose one); its stdout.
fn compared(command: &str, data: &Path, out: &Path, extra: &[&str]) -> String {
    let o = run(command, data, out, extra);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        o.status.success()
            || (o.status.code() == Some(1) && err.contains("weights that passed no longer pass")),
        "{command} {extra:?}: {err}"
    );
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

/// The short data hash a chart's pages print, from its validation.json's provenance.
fn data_hash(validation: &Path) -> String {
    let v = json(validation);
    let files: Vec<FileHash> =
        serde_json::from_value(v["provenance"]["data_files"].clone()).unwrap();
    Provenance {
        tool_version: String::new(),
        seed: 0,
        cases_per_row_temperature: 0,
        data_files: files,
        template_files: Vec::new(),
    }
    .short_data_hash()
}

/// The leading `#` lines of a changes.csv and its other lines.
fn changes(out: &Path) -> (Vec<String>, Vec<String>) {
    let text = std::fs::read_to_string(out.join("changes.csv")).unwrap();
    text.lines()
        .map(String::from)
        .partition(|l| l.starts_with('#'))
}

/// A copy of the small data with a 5 kN primary motor added, the 10 kN motor made
/// 12 kN and every sustainer burning 1.5 s instead of 1.1 s.
fn changed_data(dir: &Path) -> PathBuf {
    let data = small_data(dir, |_| {});
    let primary = std::fs::read_to_string(data.join("primary-motors.csv")).unwrap();
    assert!(primary.contains("\nP-10,10,"), "{primary}");
    let primary = primary.replace("\nP-10,10,", "\nP-5,5,0.26,0.018\nP-10,12,");
    std::fs::write(data.join("primary-motors.csv"), primary).unwrap();
    let sustainer = std::fs::read_to_string(data.join("sustainer-motors.csv")).unwrap();
    let burning = sustainer.replace(",1.1,", ",1.5,");
    assert_ne!(burning, sustainer, "the sustainers burn 1.1 s: {sustainer}");
    std::fs::write(data.join("sustainer-motors.csv"), burning).unwrap();
    data
}

/// The design is a function of its data and seed, so a designed chart compared with
/// the design of the same data has no change — where comparing it with the solver's
/// chart listed every designed rig as a change. A catalogue change is then named motor
/// by motor, in the summary, changes.csv and the PDF's change page alike.
#[test]
fn design_compare_compares_designed_charts_and_names_the_catalogue_changes() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let old = tmp.path().join("old");
    ok("design", &data, &old, &[]);
    let same = tmp.path().join("same");
    let stdout = ok(
        "design",
        &data,
        &same,
        &["--compare", old.to_str().unwrap()],
    );
    assert!(stdout.contains("No row changed"), "{stdout}");
    let (notes, lines) = changes(&same);
    assert_eq!(
        lines,
        ["kind,row,from_kg,to_kg,from_lb,to_lb,detail,reason"]
    );
    assert!(!notes.iter().any(|l| l.starts_with("# data:")), "{notes:?}");

    let data2 = changed_data(&tmp.path().join("v2"));
    let new = tmp.path().join("new");
    let stdout = compared(
        "design",
        &data2,
        &new,
        &["--compare", old.to_str().unwrap()],
    );
    let causes = [
        "P-5 (5 kN) added to primary-motors.csv",
        "primary-motors.csv: primary thrust 10 → 12 kN (P-10)",
        "sustainer-motors.csv: sustainer burn time 1.1 → 1.5 s (S-3.6, S-20)",
    ];
    let (notes, _) = changes(&new);
    let data_notes: Vec<&str> = notes
        .iter()
        .filter_map(|l| l.strip_prefix("# data: "))
        .collect();
    assert_eq!(data_notes, causes, "one cause a line, in the files' order");
    let pdf = pdftotext(&new.join("rigging-chart.pdf"));
    for c in causes {
        assert!(stdout.contains(&format!("    {c}\n")), "{c}: {stdout}");
        assert!(pdf.contains(c), "{c} on the change page");
    }
    // The previous chart is named by its kind, its id and its file name only.
    let id = json(&old.join("validation.json"))["chart_id"].clone();
    let name = format!(
        "the designed chart {} (validation.json)",
        id.as_str().expect("validation.json records the chart's id")
    );
    assert!(
        notes.contains(&format!("# compared with {name}")),
        "{notes:?}"
    );
    assert!(
        stdout.contains(&format!("Changes against the previous chart, {name}:")),
        "{stdout}"
    );
    assert!(pdf.contains(&format!("Compared with {name}.")), "{pdf}");
}

/// A solver's chart and a designed one are different kinds: `chart --compare` of a
/// designed set and `design --compare` of a solver's set are refused in one line that
/// names the command that compares it, before anything is run or written.
#[test]
fn a_chart_of_the_other_kind_is_refused_before_the_run() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let (solver, designed) = (tmp.path().join("solver"), tmp.path().join("designed"));
    ok("chart", &data, &solver, &[]);
    ok("design", &data, &designed, &[]);
    let d = data.to_str().unwrap();
    let out = tmp.path().join("out");
    let o = out.to_str().unwrap();
    let (s, ds) = (solver.to_str().unwrap(), designed.to_str().unwrap());
    refused(
        &["chart", "--data", d, "--out", o, "--compare", ds],
        &[
            &format!("--compare {ds}"),
            "holds a designed chart",
            &format!("`retrorig design --compare {ds}`"),
        ],
    );
    let file = designed.join("validation.json");
    let f = file.to_str().unwrap();
    refused(
        &["chart", "--data", d, "--out", o, "--compare", f],
        &["holds a designed chart", "retrorig design --compare"],
    );
    refused(
        &["design", "--data", d, "--out", o, "--compare", s],
        &[
            &format!("--compare {s}"),
            "holds a chart of the solver's rigs",
            &format!("`retrorig chart --compare {s}`"),
        ],
    );
    assert!(!out.exists(), "nothing was written");
}

/// A chart from before validation.json recorded its kind is told apart by the design
/// record beside it; a recorded kind is believed over what lies beside the file.
#[test]
fn the_kind_of_an_old_chart_is_the_recorded_one_else_the_design_record_beside_it() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let solver = tmp.path().join("solver");
    ok("chart", &data, &solver, &[]);
    let mut v = json(&solver.join("validation.json"));
    // An unrecorded kind, with a design record beside: a designed chart. (No manifest
    // here: a set from before manifests, read as it is.)
    v.as_object_mut().unwrap().remove("kind");
    let unrecorded = tmp.path().join("unrecorded");
    std::fs::create_dir_all(&unrecorded).unwrap();
    std::fs::write(unrecorded.join("validation.json"), v.to_string()).unwrap();
    let out = tmp.path().join("out");
    let o = run(
        "chart",
        &data,
        &out,
        &["--compare", unrecorded.to_str().unwrap()],
    );
    assert!(o.status.success(), "no design.json: the solver's chart");
    std::fs::write(unrecorded.join("design.json"), "{}\n").unwrap();
    let o = run(
        "chart",
        &data,
        &out,
        &["--compare", unrecorded.to_str().unwrap()],
    );
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("holds a designed chart"));
    v["kind"] = "solver".into();
    std::fs::write(unrecorded.join("validation.json"), v.to_string()).unwrap();
    ok(
        "chart",
        &data,
        &out,
        &["--compare", unrecorded.to_str().unwrap()],
    );
}

/// A chart written before validation.json recorded its catalogue keeps the causes the
/// rows show (the sustainers' burn time, without names), and one written before it
/// recorded an id is named by its data's hash.
#[test]
fn an_old_chart_without_a_catalogue_keeps_the_causes_its_rows_show() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let solver = tmp.path().join("solver");
    ok("chart", &data, &solver, &[]);
    let mut v = json(&solver.join("validation.json"));
    assert!(v["catalogue"].is_object(), "a chart records its catalogue");
    // As a chart written before the catalogue, the kind and the id were recorded.
    for key in ["catalogue", "kind", "chart_id"] {
        v.as_object_mut().unwrap().remove(key);
    }
    let old = tmp.path().join("old");
    std::fs::create_dir_all(&old).unwrap();
    std::fs::write(old.join("validation.json"), v.to_string()).unwrap();
    let data2 = small_data(&tmp.path().join("v2"), |_| {});
    let sustainer = std::fs::read_to_string(data2.join("sustainer-motors.csv")).unwrap();
    std::fs::write(
        data2.join("sustainer-motors.csv"),
        sustainer.replace(",1.1,", ",0.8,"),
    )
    .unwrap();
    let new = tmp.path().join("new");
    ok("chart", &data2, &new, &["--compare", old.to_str().unwrap()]);
    let (notes, _) = changes(&new);
    assert!(
        notes.contains(&"# data: sustainer-motors.csv: sustainer burn time 1.1 → 0.8 s".into()),
        "{notes:?}"
    );
    // A chart from before ids is named by its data's hash, as its pages print it.
    let name = format!(
        "# compared with the solver's chart of data {} (validation.json)",
        data_hash(&old.join("validation.json"))
    );
    assert!(notes.contains(&name), "{notes:?}");
}

/// OLD may name the validation.json itself; one the manifest beside it does not vouch
/// for (changed after the set was written) is refused, as `lookup --chart` refuses it.
#[test]
fn compare_takes_the_validation_json_and_refuses_one_its_manifest_does_not_vouch_for() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let old = tmp.path().join("old");
    ok("chart", &data, &old, &[]);
    let file = old.join("validation.json");
    let new = tmp.path().join("new");
    let stdout = ok("chart", &data, &new, &["--compare", file.to_str().unwrap()]);
    assert!(stdout.contains("No row changed"), "{stdout}");
    let mut text = std::fs::read_to_string(&file).unwrap();
    text.push(' ');
    std::fs::write(&file, text).unwrap();
    let f = file.to_str().unwrap();
    refused(
        &[
            "chart",
            "--data",
            data.to_str().unwrap(),
            "--out",
            new.to_str().unwrap(),
            "--compare",
            f,
        ],
        &[&format!("--compare {f}"), "chart-set.json"],
    );
}

/// Every file a file name of this machine's directories could land in: the chart's
/// set, changes.csv, design.json, suggestions.json and the suggested chart.
fn files_under(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            out.extend(files_under(&p));
        } else {
            out.push(p);
        }
    }
    out.sort();
    out
}

/// Given absolute paths for every flag, no output a run writes names a directory of
/// the machine: the old chart is named by kind, data hash and file name.
#[test]
fn no_written_output_names_a_directory_of_the_machine() {
    let tmp = tempfile::tempdir().unwrap();
    let root = tmp.path().canonicalize().unwrap();
    let data = small_data(&root, |_| {});
    let templates = Path::new(env!("CARGO_MANIFEST_DIR")).join("templates");
    let t = templates.to_str().unwrap();
    let (c1, c2, d1, d2) = (
        root.join("c1"),
        root.join("c2"),
        root.join("d1"),
        root.join("d2"),
    );
    ok("chart", &data, &c1, &["--templates", t]);
    ok(
        "chart",
        &data,
        &c2,
        &["--templates", t, "--compare", c1.to_str().unwrap()],
    );
    ok("design", &data, &d1, &["--templates", t]);
    let data2 = changed_data(&root.join("v2"));
    compared(
        "design",
        &data2,
        &d2,
        &[
            "--templates",
            t,
            "--suggest",
            "--compare",
            d1.to_str().unwrap(),
        ],
    );
    let dirs = [
        root.to_string_lossy().into_owned(),
        env!("CARGO_MANIFEST_DIR").to_string(),
    ];
    let mut read = 0;
    for out in [&c1, &c2, &d1, &d2] {
        for f in files_under(out) {
            // A PDF's text as a reader sees it, and its bytes (its metadata).
            let bytes = String::from_utf8_lossy(&std::fs::read(&f).unwrap()).into_owned();
            let text = if f.extension().is_some_and(|e| e == "pdf") {
                pdftotext(&f)
            } else {
                String::new()
            };
            for d in &dirs {
                assert!(
                    !text.contains(d.as_str()) && !bytes.contains(d.as_str()),
                    "{} names {d}",
                    f.display()
                );
            }
            read += 1;
        }
    }
    // Each set's PDF, CSV, validation.json and manifest, changes.csv twice, design.json
    // twice and suggestions.json (and what a suggestion wrote, if one certified).
    let written = 4 * 4 + 2 + 2 + 1;
    assert!(read >= written, "{read} files read");
    assert!(d2.join("changes.csv").is_file() && c2.join("changes.csv").is_file());
}

/// A comparison leads with the weights whose instruction changed — those no longer
/// passing first — and the kilograms not passing before and after, the same in
/// changes.csv (one line per weight range); one that loses a passing weight exits 1
/// after writing, so a handbook's build stops on it, and one that only gains exits 0.
#[test]
fn a_comparison_leads_with_the_weights_lost_and_exits_1_on_them() {
    let tmp = tempfile::tempdir().unwrap();
    let with = |dir: &str, max_fraction: f64| {
        small_data(&tmp.path().join(dir), |s| {
            s["acceptance"]["criteria"][0]["max_fraction"] = max_fraction.into();
        })
    };
    let (loose, strict) = (with("loose", 0.25), with("strict", 0.01));
    let (a, b, c) = (
        tmp.path().join("a"),
        tmp.path().join("b"),
        tmp.path().join("c"),
    );
    ok("chart", &loose, &a, &[]);
    let old = a.join("validation.json");
    let o = run("chart", &strict, &b, &["--compare", old.to_str().unwrap()]);
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("weights that passed no longer pass: "),
        "{err}"
    );
    let out = String::from_utf8_lossy(&o.stdout);
    let lines: Vec<&str> = out.lines().filter(|l| !l.trim().is_empty()).collect();
    let at = lines
        .iter()
        .position(|l| l.starts_with("Changes against the previous chart"))
        .expect("the change report");
    assert!(
        lines[at + 1].trim_start().starts_with("Weights: ")
            && lines[at + 1].contains("kg no longer pass")
            && lines[at + 1].contains("; not passing "),
        "{out}"
    );
    // The written set is whole and its changes.csv leads with the weights lost.
    let csv = std::fs::read_to_string(b.join("changes.csv")).unwrap();
    let body: Vec<&str> = csv.lines().filter(|l| !l.starts_with('#')).collect();
    assert!(body[1].starts_with("weight no longer passes,"), "{csv}");
    let v = json(&b.join("validation.json"));
    assert!(v["rows"].as_array().is_some_and(|r| !r.is_empty()));
    // The other way, weights only gained: exit 0.
    let newer = b.join("validation.json");
    let o = run("chart", &loose, &c, &["--compare", newer.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(
        out.contains("kg now pass") && !out.contains("no longer pass"),
        "{out}"
    );
}

/// The loads (kg) that pass in the chart of `old` and not in that of `new` (each a
/// `validation.json`), compared weight by weight over what both cover.
fn kg_lost(old: &Path, new: &Path) -> f64 {
    let rows = |p: &Path| -> Vec<(f64, f64, bool)> {
        json(p)["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| {
                (
                    r["from_kg"].as_f64().unwrap(),
                    r["to_kg"].as_f64().unwrap(),
                    r["verdict"] == "pass",
                )
            })
            .collect()
    };
    let (a, b) = (rows(old), rows(new));
    let mut cuts: Vec<f64> = a.iter().chain(&b).flat_map(|r| [r.0, r.1]).collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup();
    let at =
        |rs: &[(f64, f64, bool)], kg: f64| rs.iter().find(|r| r.0 <= kg && kg <= r.1).map(|r| r.2);
    cuts.windows(2)
        .filter(|w| {
            let mid = 0.5 * (w[0] + w[1]);
            at(&a, mid) == Some(true) && at(&b, mid) == Some(false)
        })
        .map(|w| w[1] - w[0])
        .sum()
}

/// Adding a motor to a catalogue must not lose a passing weight without saying which
/// and why. On 2,650–4,300 kg of the embedded data (seed 5, 2,000 cases), adding a
/// 5 kN primary and designing afresh loses weights the first chart passed: the
/// search, with more packs to choose from, ends elsewhere, and the settings budget
/// spends its three probe lengths and delays on other rows (this is the fixture's
/// purpose: the first assertion says so). Given the chart it replaces, the design
/// starts from it: every passing rig of the old chart is tried again on the new
/// chart's stream, so it loses less; and each weight still lost leads the comparison
/// with the design's own reason, and the run exits 1.
#[test]
fn an_added_motor_loses_no_passing_weight_without_its_reason() {
    let tmp = tempfile::tempdir().unwrap();
    let base = small_data(&tmp.path().join("base"), |s| {
        s["max_mass_kg"] = 4300.into();
    });
    let added = tmp.path().join("added");
    std::fs::create_dir_all(&added).unwrap();
    for f in std::fs::read_dir(&base).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, added.join(f.file_name().unwrap())).unwrap();
    }
    let motors = added.join("primary-motors.csv");
    let mut text = std::fs::read_to_string(&motors).unwrap();
    text.push_str("P-5,5,0.26,0.018\n");
    std::fs::write(&motors, text).unwrap();
    let (old, alone, kept) = (
        tmp.path().join("old"),
        tmp.path().join("alone"),
        tmp.path().join("kept"),
    );
    ok("design", &base, &old, &["--seed", "5"]);
    ok("design", &added, &alone, &["--seed", "5"]);
    let old_v = old.join("validation.json");
    let lost_alone = kg_lost(&old_v, &alone.join("validation.json"));
    assert!(
        lost_alone > 0.0,
        "the fixture: designed afresh, the added motor loses weight (it no longer does; pick another)"
    );
    let o = run(
        "design",
        &added,
        &kept,
        &["--seed", "5", "--compare", old_v.to_str().unwrap()],
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    let lost_kept = kg_lost(&old_v, &kept.join("validation.json"));
    assert!(
        lost_kept < lost_alone,
        "kept {lost_kept} kg, alone {lost_alone} kg: {stdout}"
    );
    let lines: Vec<&str> = stdout.lines().filter(|l| !l.trim().is_empty()).collect();
    let at = lines
        .iter()
        .position(|l| l.starts_with("Changes against the previous chart"))
        .expect("the change report");
    // The first line of the comparison gives the kilograms lost and gained.
    assert!(
        lines[at + 1].trim_start().starts_with("Weights: "),
        "{stdout}"
    );
    if lost_kept > 0.0 {
        assert_eq!(o.status.code(), Some(1), "{stdout}");
        assert!(lines[at + 1].contains("kg no longer pass"), "{stdout}");
        assert!(
            lines[at + 2].contains("Weights that passed and no longer pass"),
            "{stdout}"
        );
        // Every weight lost, at the top, with the design's reason: not the fallback
        // of two charts compared without a design.
        let lost: Vec<&&str> = lines[at + 3..]
            .iter()
            .take_while(|l| l.starts_with("    "))
            .collect();
        assert!(!lost.is_empty(), "{stdout}");
        for l in lost {
            assert!(l.contains("; why: "), "{l}");
            assert!(
                !l.contains("when judged again (the data or the runs differ)"),
                "{l}"
            );
        }
        let csv = std::fs::read_to_string(kept.join("changes.csv")).unwrap();
        let header = csv.lines().find(|l| !l.starts_with('#')).unwrap();
        assert!(header.ends_with(",detail,reason"), "{header}");
        assert!(
            csv.lines()
                .filter(|l| l.starts_with("weight no longer passes,"))
                .all(|l| !l.ends_with(',')),
            "every lost weight has its reason in changes.csv: {csv}"
        );
    } else {
        assert!(o.status.success(), "{stdout}");
    }
}
