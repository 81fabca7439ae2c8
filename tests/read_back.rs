//! A chart read back is checked like input: a bounded campaign of edits to a real
//! chart's CSV and validation.json — every numeric field of every row set to NaN, an
//! infinity, a negative, a huge or an empty value; verdicts and instructions swapped —
//! each either refused in one `file:line: …` message or read back with every figure
//! finite and saying what its verdict says. Then, through the binary, a tampered chart
//! whose manifest was rewritten to match is refused (exit 2) naming the field, and never
//! answered as PASS.

use std::path::Path;

use retrorig::chart::held::HeldChart;
use retrorig::io::sha256_hex;
use retrorig::verdict::validate::Verdict;

mod common;
use common::{retrorig, small_data};

/// The small chart's CSV and validation.json, made once per test.
fn small_chart(dir: &Path) -> (std::path::PathBuf, std::path::PathBuf) {
    let data = small_data(dir, |_| {});
    let out = dir.join("out");
    let o = retrorig()
        .args(["chart", "--quiet", "--cases", "2000", "--data"])
        .arg(&data)
        .arg("--out")
        .arg(&out)
        .output()
        .expect("chart");
    assert!(o.status.code().is_some_and(|c| c <= 1), "{o:?}");
    (data, out)
}

/// What every chart that reads back must hold.
fn holds(chart: &HeldChart) {
    for r in &chart.rows {
        assert!(r.from_kg.is_finite() && r.to_kg.is_finite() && r.from_kg < r.to_kg);
        assert!(r.rig.probe_length_m.is_finite() && r.rig.probe_length_m > 0.0);
        assert!(r.rig.delay_s.is_finite() && r.rig.delay_s >= 0.0);
        assert_eq!(r.instruction == "RIG", r.verdict == Verdict::Pass);
        match r.deciding {
            Some(d) => assert!(d.agrees_with(r.verdict), "{r:?}"),
            None => assert_ne!(r.verdict, Verdict::Pass),
        }
    }
}

const BAD: [&str; 6] = ["NaN", "inf", "-1", "1e308", "", "2"];

#[test]
fn every_edited_field_of_the_csv_is_refused_or_still_true() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (_, out) = small_chart(tmp.path());
    let text = std::fs::read_to_string(out.join("rigging-chart.csv")).expect("csv");
    holds(&HeldChart::parse(&text, "rigging-chart.csv").expect("the chart as written"));
    let lines: Vec<&str> = text.lines().collect();
    let header = lines
        .iter()
        .position(|l| !l.starts_with('#'))
        .expect("a header");
    let columns = csv::Reader::from_reader(lines[header].as_bytes())
        .headers()
        .expect("header")
        .len();
    let (mut refused, mut tried) = (0, 0);
    for row in header + 1..lines.len() {
        let record: Vec<String> = csv::ReaderBuilder::new()
            .has_headers(false)
            .from_reader(lines[row].as_bytes())
            .records()
            .next()
            .expect("a record")
            .expect("parses")
            .iter()
            .map(String::from)
            .collect();
        for field in 0..columns {
            for bad in BAD
                .iter()
                .chain(["pass", "fail", "RIG", "DO NOT RIG"].iter())
            {
                let mut edited = record.clone();
                edited[field] = bad.to_string();
                let mut w = csv::Writer::from_writer(Vec::new());
                w.write_record(&edited).expect("write");
                let line = String::from_utf8(w.into_inner().expect("bytes")).expect("utf-8");
                let mut all = lines.clone();
                all[row] = line.trim_end();
                let tampered = all.join("\n");
                tried += 1;
                match HeldChart::parse(&tampered, "rigging-chart.csv") {
                    Ok(chart) => holds(&chart),
                    Err(e) => {
                        refused += 1;
                        let msg = e.to_string();
                        assert!(msg.starts_with("rigging-chart.csv:"), "{msg}");
                        assert_eq!(msg.lines().count(), 1, "{msg}");
                    }
                }
            }
        }
    }
    // Most edits break a number or the verdict's agreement with its figure; a text
    // field (a reason, a note) edited is still a chart.
    assert!(refused > tried / 2, "{refused} of {tried} refused");
}

#[test]
fn every_edited_figure_of_validation_json_is_refused_or_still_true() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (_, out) = small_chart(tmp.path());
    let text = std::fs::read_to_string(out.join("validation.json")).expect("json");
    let v: serde_json::Value = serde_json::from_str(&text).expect("json");
    let rows = v["rows"].as_array().expect("rows").len();
    let fields = [
        "fraction",
        "lower",
        "upper",
        "max_fraction",
        "temperature_k",
    ];
    let values = [
        serde_json::json!(null),
        serde_json::json!(-1.0),
        serde_json::json!(1e308),
        serde_json::json!(5.0),
        serde_json::json!(0.0),
    ];
    for i in 0..rows {
        for f in fields {
            for x in &values {
                let mut t = v.clone();
                t["rows"][i]["deciding"][f] = x.clone();
                let s = serde_json::to_string(&t).expect("json");
                if let Ok(chart) = HeldChart::parse(&s, "validation.json") {
                    holds(&chart);
                }
            }
        }
        for verdict in ["pass", "fail", "undecided"] {
            let mut t = v.clone();
            t["rows"][i]["verdict"] = verdict.into();
            let s = serde_json::to_string(&t).expect("json");
            if let Ok(chart) = HeldChart::parse(&s, "validation.json") {
                holds(&chart);
            }
        }
    }
}

#[test]
fn a_tampered_chart_with_a_matching_manifest_is_refused_naming_the_field() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (data, out) = small_chart(tmp.path());
    let csv_path = out.join("rigging-chart.csv");
    let text = std::fs::read_to_string(&csv_path).expect("csv");
    // The first row made PASS (and RIG), its probe NaN: what a hand edit does.
    let mut lines: Vec<String> = text.lines().map(String::from).collect();
    let header = lines
        .iter()
        .position(|l| !l.starts_with('#'))
        .expect("header");
    let names: Vec<String> = lines[header].split(',').map(String::from).collect();
    let col = |n: &str| names.iter().position(|h| h == n).expect(n);
    let mut rec: Vec<String> = csv::ReaderBuilder::new()
        .has_headers(false)
        .from_reader(lines[header + 1].as_bytes())
        .records()
        .next()
        .expect("a row")
        .expect("parses")
        .iter()
        .map(String::from)
        .collect();
    rec[col("verdict")] = "pass".into();
    rec[col("instruction")] = "RIG".into();
    rec[col("probe_length_m")] = "NaN".into();
    let mut w = csv::Writer::from_writer(Vec::new());
    w.write_record(&rec).expect("write");
    lines[header + 1] = String::from_utf8(w.into_inner().expect("bytes"))
        .expect("utf-8")
        .trim_end()
        .to_string();
    let tampered = lines.join("\n") + "\n";
    std::fs::write(&csv_path, &tampered).expect("write");
    // The manifest rewritten to vouch for the edit.
    let manifest = out.join("chart-set.json");
    let m = std::fs::read_to_string(&manifest).expect("manifest");
    let old = sha256_hex(text.as_bytes());
    let m = m.replace(&old, &sha256_hex(tampered.as_bytes()));
    std::fs::write(&manifest, m).expect("write");
    let weight = format!("{} kg", rec[col("from_kg")]);
    let o = retrorig()
        .args(["lookup", &weight, "--data"])
        .arg(&data)
        .arg("--chart")
        .arg(&csv_path)
        .output()
        .expect("lookup");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(o.stdout.is_empty(), "no answer from a tampered chart");
    assert!(
        err.contains(&format!("rigging-chart.csv:{}:", header + 2))
            && err.contains("probe_length_m"),
        "{err}"
    );
}

#[test]
fn an_old_chart_with_figures_no_run_makes_is_refused_by_compare() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (data, out) = small_chart(tmp.path());
    let path = out.join("validation.json");
    let mut v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("json")).expect("json");
    v["rows"][0]["temperatures"][0]["exceedance"][0]["fraction"] = 1e308.into();
    let text = serde_json::to_string(&v).expect("json");
    let old = sha256_hex(&std::fs::read(&path).expect("bytes"));
    std::fs::write(&path, &text).expect("write");
    let manifest = out.join("chart-set.json");
    let m = std::fs::read_to_string(&manifest).expect("manifest");
    std::fs::write(&manifest, m.replace(&old, &sha256_hex(text.as_bytes()))).expect("write");
    let o = retrorig()
        .args(["chart", "--quiet", "--cases", "2000", "--data"])
        .arg(&data)
        .arg("--out")
        .arg(tmp.path().join("new"))
        .arg("--compare")
        .arg(&out)
        .output()
        .expect("chart");
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    // Named, and echoed short: 1e308 is not written out in 309 digits.
    assert!(
        err.contains("validation.json:1:") && err.contains("1.000e308"),
        "{err}"
    );
    assert!(err.len() < 400, "{err}");
    assert!(!tmp.path().join("new").join("changes.csv").exists());
}

/// `validation.json` edited with `edit` and its manifest re-hashed to vouch for it:
/// what `lookup` of the first row's lightest load says.
fn lookup_forged(
    data: &Path,
    out: &Path,
    edit: impl Fn(&mut serde_json::Value),
) -> std::process::Output {
    let path = out.join("validation.json");
    let text = std::fs::read_to_string(&path).expect("json");
    let mut v: serde_json::Value = serde_json::from_str(&text).expect("parses");
    edit(&mut v);
    let weight = format!("{} kg", v["rows"][0]["from_kg"]);
    let forged = serde_json::to_string_pretty(&v).expect("json") + "\n";
    let manifest = out.join("chart-set.json");
    let m = std::fs::read_to_string(&manifest).expect("manifest");
    let m = m.replace(&sha256_hex(text.as_bytes()), &sha256_hex(forged.as_bytes()));
    std::fs::write(&path, &forged).expect("write");
    std::fs::write(&manifest, m).expect("write");
    let o = retrorig()
        .args(["lookup", &weight, "--data"])
        .arg(data)
        .arg("--chart")
        .arg(&path)
        .output()
        .expect("lookup");
    // Put the chart as written back for the next forgery.
    let m = std::fs::read_to_string(&manifest).expect("manifest");
    let m = m.replace(&sha256_hex(forged.as_bytes()), &sha256_hex(text.as_bytes()));
    std::fs::write(&path, &text).expect("write");
    std::fs::write(&manifest, m).expect("write");
    o
}

/// Values no run writes, in a chart whose manifest vouches for them: every one refused
/// in one line naming the file, the row and the field (exit 2), never answered; and a
/// chart whose own file says NOT FOR RIGGING refused (exit 1) though `--data` has no
/// such mark.
#[test]
fn absurd_values_in_a_vouched_chart_are_refused_naming_the_field() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (data, out) = small_chart(tmp.path());
    type Edit = fn(&mut serde_json::Value);
    let cases: [(&str, Edit); 11] = [
        ("parachutes.count", |v| {
            v["rows"][0]["parachutes"]["count"] = 0.into()
        }),
        ("parachutes.canopy", |v| {
            v["rows"][0]["parachutes"]["canopy"] = "C-99".into()
        }),
        ("parachutes.diameter_m", |v| {
            v["rows"][0]["parachutes"]["diameter_m"] = 25.0.into()
        }),
        ("primary.motor", |v| {
            let p = &mut v["rows"][0]["primary"];
            p["motors"][0]["count"] = 1000.into();
            p["motor_count"] = 1000.into();
        }),
        ("primary.thrust_kn", |v| {
            v["rows"][0]["primary"]["thrust_kn"] = 1.0e5.into()
        }),
        ("probe_length_m", |v| {
            v["rows"][0]["probe_length_m"] = 25.0.into()
        }),
        ("probe_length_m", |v| {
            v["rows"][0]["probe_length_m"] = 1e300.into()
        }),
        ("delay_s", |v| v["rows"][0]["delay_s"] = 11.0.into()),
        ("max_mass_kg", |v| {
            let last = v["rows"].as_array().expect("rows").len() - 1;
            v["rows"][last]["to_kg"] = 1e308.into();
            v["max_mass_kg"] = 1e308.into();
        }),
        ("to_kg", |v| {
            let last = v["rows"].as_array().expect("rows").len() - 1;
            v["rows"][last]["to_kg"] = 1e308.into();
        }),
        ("sustainer.motors", |v| {
            v["rows"][0]["sustainer"]["motors"][0]["name"] = "S-999".into()
        }),
    ];
    for (field, edit) in cases {
        let o = lookup_forged(&data, &out, edit);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{field}: {err}");
        assert!(o.stdout.is_empty(), "{field}: answered: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(
            err.contains("validation.json:") && err.contains(field),
            "{field}: {err}"
        );
    }
    // The chart's own mark refuses it.
    let o = lookup_forged(&data, &out, |v| {
        v["not_for_rigging"] = "a catalogue that does not exist".into();
    });
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        o.stdout.is_empty() && err.contains("not for rigging"),
        "{err}"
    );
    // The chart as written still answers.
    let o = lookup_forged(&data, &out, |_| {});
    assert!(matches!(o.status.code(), Some(0 | 1)), "{o:?}");
    assert!(!o.stdout.is_empty(), "{o:?}");
}

/// A chart's validation.json that is not UTF-8 is a bad chart file (exit 2), not a
/// file-system failure; one with a byte-order mark is read as it is; a lookup whose
/// stdout is full says the answer on stderr and exits 3.
#[test]
fn encoding_and_a_lost_answer_are_reported_as_the_readme_says() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (data, out) = small_chart(tmp.path());
    let path = out.join("validation.json");
    let text = std::fs::read(&path).expect("json");
    let lookup = |bytes: &[u8], stdout: std::process::Stdio| {
        let manifest = out.join("chart-set.json");
        let m = std::fs::read_to_string(&manifest).expect("manifest");
        let m2 = m.replace(&sha256_hex(&text), &sha256_hex(bytes));
        std::fs::write(&path, bytes).expect("write");
        std::fs::write(&manifest, &m2).expect("write");
        let o = std::process::Command::new(assert_cmd::cargo::cargo_bin("retrorig"))
            .args(["lookup", "2700 kg", "--data"])
            .arg(&data)
            .arg("--chart")
            .arg(&path)
            .stdout(stdout)
            .output()
            .expect("lookup");
        std::fs::write(&path, &text).expect("write");
        std::fs::write(&manifest, &m).expect("write");
        o
    };
    let mut latin1 = text.clone();
    let at = latin1
        .windows(8)
        .position(|w| w == b"\"kind\": ")
        .expect("a kind");
    latin1.insert(at, 0xe9);
    let o = lookup(&latin1, std::process::Stdio::piped());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("validation.json") && err.contains("UTF-8"),
        "{err}"
    );
    let mut bom = "\u{feff}".as_bytes().to_vec();
    bom.extend_from_slice(&text);
    let o = lookup(&bom, std::process::Stdio::piped());
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(matches!(o.status.code(), Some(0 | 1)), "{err}");
    assert!(
        !err.contains("older version") && !o.stdout.is_empty(),
        "{err}"
    );
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .expect("/dev/full");
    let o = lookup(&text, full.into());
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("could not write the answer to stdout") && err.contains("row "),
        "{err}"
    );
}

/// `--compare`'s old chart is checked like input too: a rig no run makes (a −1 s
/// delay, a million motors, no canopy, a motor its own catalogue lacks) is refused
/// naming the field, not reported as a cause.
#[test]
fn an_old_charts_absurd_rig_is_refused_by_compare_naming_the_field() {
    let tmp = tempfile::tempdir().expect("tmp");
    let (data, out) = small_chart(tmp.path());
    let path = out.join("validation.json");
    let original = std::fs::read_to_string(&path).expect("json");
    let manifest = out.join("chart-set.json");
    let m = std::fs::read_to_string(&manifest).expect("manifest");
    type Edit = fn(&mut serde_json::Value);
    let cases: [(&str, Edit); 4] = [
        ("delay_s", |v| v["rows"][0]["delay_s"] = (-1.0).into()),
        ("primary.motor_count", |v| {
            let p = &mut v["rows"][0]["primary"];
            p["motors"][0]["count"] = 1_000_000.into();
            p["motor_count"] = 1_000_000.into();
        }),
        ("parachutes.count", |v| {
            v["rows"][0]["parachutes"]["count"] = 0.into()
        }),
        ("sustainer.motors", |v| {
            v["rows"][0]["sustainer"]["motors"][0]["name"] = "S-999".into()
        }),
    ];
    for (field, edit) in cases {
        let mut v: serde_json::Value = serde_json::from_str(&original).expect("json");
        edit(&mut v);
        let text = serde_json::to_string(&v).expect("json");
        std::fs::write(&path, &text).expect("write");
        let forged = m.replace(
            &sha256_hex(original.as_bytes()),
            &sha256_hex(text.as_bytes()),
        );
        std::fs::write(&manifest, forged).expect("write");
        let o = retrorig()
            .args(["chart", "--quiet", "--cases", "2000", "--data"])
            .arg(&data)
            .arg("--out")
            .arg(tmp.path().join("new"))
            .arg("--compare")
            .arg(&out)
            .output()
            .expect("chart");
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{field}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(
            err.contains("validation.json:1:") && err.contains(field),
            "{field}: {err}"
        );
        assert!(!tmp.path().join("new").join("changes.csv").exists());
    }
}
