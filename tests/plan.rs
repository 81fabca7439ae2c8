//! `retrorig plan`: a drop planned in its own conditions from the chart's rig.
//!
//! - With the chart's whole envelope (no condition given, or the envelope's own ranges
//!   given) and the row's loads, a plan is the chart's validation of the row: the same
//!   verdict and the same deciding figure, to the bit.
//! - In fixed conditions a plan agrees with `simulate --chart --row --set` of the
//!   overrides the plan prints.
//! - Conditions outside the envelope are named; a load on a row not to be rigged gets
//!   its plan headed by the row's verdict; the exit code is a gate.
//! - The load card is one page holding every field, the same bytes whatever the
//!   thread count; a mission writes its cards after a summary page, its CSV and JSON,
//!   and nothing at all when one line is bad.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use serde_json::Value;

mod common;
use common::{json_of, pdftotext, refused, retrorig, small_data};

use retrorig::chart::held::HeldChart;
use retrorig::data::Dataset;
use retrorig::montecarlo::sampling::SamplingDesign;
use retrorig::plan::{parse_condition, plan_drop, DropConditions, DropInputs, Loads, Settings};
use retrorig::verdict::validate::{Estimator, Verdict};

/// The small catalogue (2650–3300 kg) designed with the defaults: rows that pass and
/// one that does not. Run once per test binary.
fn designed() -> &'static (tempfile::TempDir, PathBuf, PathBuf) {
    static CHART: OnceLock<(tempfile::TempDir, PathBuf, PathBuf)> = OnceLock::new();
    CHART.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        let data = small_data(tmp.path(), |_| {});
        let out = tmp.path().join("out");
        let o = retrorig()
            .args(["design", "--quiet", "--data"])
            .arg(&data)
            .arg("--out")
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (tmp, data, out.join("validation.json"))
    })
}

fn data_dir() -> &'static Path {
    &designed().1
}

fn chart_file() -> &'static Path {
    &designed().2
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

/// `plan` on the designed small chart with `extra` arguments.
fn plan(extra: &[&str]) -> std::process::Output {
    retrorig()
        .args(["plan", "--data", s(data_dir()), "--chart", s(chart_file())])
        .args(extra)
        .output()
        .unwrap()
}

/// The card's set in `dir` read through its manifest: its PDF's bytes and its JSON's.
fn card_set(dir: &Path) -> (Vec<u8>, Vec<u8>) {
    let set = retrorig::io::read_set(dir)
        .unwrap()
        .unwrap_or_else(|| panic!("no card set in {}", dir.display()));
    let names: Vec<&str> = set.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, retrorig::plan::sets::CARD_FILES, "{}", dir.display());
    (set[0].1.clone(), set[1].1.clone())
}

/// The card's JSON in its set in `dir`, the set whole in place (its PDF there for
/// `pdftotext` to read).
fn card_json(dir: &Path) -> Value {
    let (pdf, json) = card_set(dir);
    for (n, b) in retrorig::plan::sets::CARD_FILES.iter().zip([&pdf, &json]) {
        assert!(
            &std::fs::read(dir.join(n)).unwrap() == b,
            "{n} not in place"
        );
    }
    serde_json::from_slice(&json).unwrap()
}

fn validation() -> Value {
    serde_json::from_str(&std::fs::read_to_string(chart_file()).unwrap()).unwrap()
}

/// The first row of the designed small chart whose verdict is (or is not) PASS: its
/// number, its mass range and a load at its middle, a whole kilogram ("3,150 kg").
fn a_row(pass: bool) -> (u64, f64, f64, String) {
    let v = validation();
    let row = v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .find(|r| (r["verdict"] == "pass") == pass)
        .unwrap_or_else(|| panic!("the small chart has a row whose PASS is {pass}"))
        .clone();
    let (from, to) = (
        row["from_kg"].as_f64().unwrap(),
        row["to_kg"].as_f64().unwrap(),
    );
    (
        row["row"].as_u64().unwrap(),
        from,
        to,
        format!("{} kg", (0.5 * (from + to)).round()),
    )
}

#[test]
fn a_plan_over_the_whole_envelope_reproduces_the_charts_verdict_for_every_row() {
    let text = std::fs::read_to_string(chart_file()).unwrap();
    let held = HeldChart::parse(&text, "validation.json").unwrap();
    let data = Dataset::load(Some(data_dir())).unwrap();
    let sys = data.catalogue.system();
    let env = &sys.environment;
    let v = validation();
    // The chart's own settings: its estimator, first look and cap, seed, and the rate
    // each of its judgements was made at.
    let settings = Settings {
        estimator: Estimator::Tail,
        cases: 2048,
        max_cases: 262_144,
        seed: v["provenance"]["seed"].as_u64().unwrap(),
        design: SamplingDesign::Random,
    };
    let rate = v["claim"]["per_judgement_error_rate"].as_f64().unwrap();
    let r = |[lo, hi]: [f64; 2]| parse_condition(&format!("{lo}..{hi}")).ok();
    let t = &env.temperatures_k;
    let envelope = DropConditions {
        elevation_m: r(env.altitude_m),
        temperature_k: r([t[0], t[t.len() - 1]]),
        wind_mps: r(env.wind_mps),
        slope_deg: r(env.slope_deg),
        swing_deg: r(env.swing_deg),
        pressure_kpa: None,
    };
    assert!(held.rows.iter().any(|r| r.verdict == Verdict::Pass));
    assert!(held.rows.iter().any(|r| r.verdict != Verdict::Pass));
    for row in &held.rows {
        for conds in [DropConditions::default(), envelope] {
            let drop = DropInputs {
                env,
                acc: &sys.acceptance,
                conds: &conds,
                loads: Loads::Row,
                settings: &settings,
                error_rate: rate,
            };
            let p = plan_drop(&data.scenario, row, &drop).unwrap();
            assert_eq!(p.verdict.as_verdict(), row.verdict, "row {}", row.row);
            // The same judgement: the same temperature, criterion and cases; its
            // shares as the chart's JSON holds them (serde_json reads a float back to
            // within its last bit, not always to it).
            let (a, b) = (p.deciding.unwrap(), row.deciding.unwrap());
            assert_eq!(
                (
                    a.temperature_k,
                    a.limit_mps,
                    a.max_fraction,
                    a.cases,
                    a.judged_on
                ),
                (
                    b.temperature_k,
                    b.limit_mps,
                    b.max_fraction,
                    b.cases,
                    b.judged_on
                ),
                "row {}",
                row.row
            );
            for (x, y) in [
                (a.fraction, b.fraction),
                (a.lower, b.lower),
                (a.upper, b.upper),
                (a.mean_vi_mps, b.mean_vi_mps),
            ] {
                assert!(
                    (x - y).abs() <= 1e-12 * y.abs().max(1e-300),
                    "row {}: {a:?} {b:?}",
                    row.row
                );
            }
            assert!(p.outside.is_empty(), "{:?}", p.outside);
        }
    }
}

/// The exceedance of 3.5 m/s `simulate` reports in its JSON: fraction and 95 % interval.
fn simulated(json: &Value) -> (f64, [f64; 2]) {
    let e = json["runs"][0]["exceedance"]
        .as_array()
        .unwrap()
        .iter()
        .find(|e| e["limit_mps"] == 3.5)
        .unwrap();
    let ci = e["ci95"].as_array().unwrap();
    (
        e["fraction"].as_f64().unwrap(),
        [ci[0].as_f64().unwrap(), ci[1].as_f64().unwrap()],
    )
}

#[test]
fn a_plan_in_fixed_conditions_agrees_with_simulate_set_of_the_same_conditions() {
    // Row 6 fails at 311 K over the envelope; at a high, windy drop zone in the heat
    // its exceedance is a few percent: enough cases above the limit to compare.
    for weight in ["3100 kg", "3300 kg"] {
        let out = plan(&[
            weight,
            "--elevation",
            "1500",
            "--temperature",
            "311",
            "--wind",
            "10",
            "--slope",
            "0",
            "--swing",
            "0",
            "--estimator",
            "plain",
            "--json",
        ]);
        let card: Value = serde_json::from_slice(&out.stdout).unwrap();
        let row = card["row"]["number"].as_u64().unwrap().to_string();
        let d = &card["plan"]["deciding"];
        let (lo, hi) = (d["lower"].as_f64().unwrap(), d["upper"].as_f64().unwrap());
        let mut args = vec![
            "simulate".to_string(),
            "--data".into(),
            s(data_dir()).into(),
            "--chart".into(),
            s(chart_file()).into(),
            "--row".into(),
            row,
            "--temperature".into(),
            "311".into(),
            "--cases".into(),
            "400000".into(),
            "--seed".into(),
            "77".into(),
            "--json".into(),
        ];
        for o in card["plan"]["overrides"].as_array().unwrap() {
            args.push("--set".into());
            args.push(o.as_str().unwrap().into());
        }
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let (fraction, ci) = simulated(&json_of(&args));
        assert!(fraction > 0.002, "{weight}: too few exceedances to compare");
        // The plan's bounds are a 95 % confidence sequence, simulate's a 95 % Wilson
        // interval on independent random numbers: the same share lies in both, so they
        // overlap unless one of them missed it.
        assert!(
            lo <= ci[1] && ci[0] <= hi,
            "{weight}: plan [{lo}, {hi}], simulate {fraction} [{}, {}]",
            ci[0],
            ci[1]
        );
        // Where simulate's interval lies wholly on one side of the limit, the plan's
        // verdict is on that side or undecided, never the other.
        let verdict = card["plan"]["verdict"].as_str().unwrap();
        if ci[0] > 0.01 {
            assert_ne!(verdict, "GO", "{weight}");
        }
        if ci[1] < 0.01 {
            assert_ne!(verdict, "NO GO", "{weight}");
        }
    }
}

#[test]
fn conditions_outside_the_envelope_are_named_and_the_plan_still_decides() {
    let (_, _, _, load) = a_row(true);
    let out = plan(&[
        &load,
        "--elevation",
        "2000",
        "--temperature",
        "300..320",
        "--wind",
        "0..6",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("drop-zone elevation 2,000 m is above the chart's 1,525 m: the chart's PASS does not cover this drop; the plan's figure does"),
        "{text}"
    );
    assert!(
        text.contains("ground temperature 320 K is above the chart's 311 K"),
        "{text}"
    );
    assert!(text.contains("judged at 300, 311, 320 K"), "{text}");
    assert!(!text.contains("wind 6 m/s is"), "{text}");
    let out = plan(&[&load, "--pressure", "80", "--json"]);
    let card: Value = serde_json::from_slice(&out.stdout).unwrap();
    let outside = card["plan"]["outside"].as_array().unwrap();
    assert_eq!(outside.len(), 1, "{outside:?}");
    assert!(outside[0]
        .as_str()
        .unwrap()
        .starts_with("surface pressure 80 kPa is below the chart's"));
}

#[test]
fn a_go_outside_the_envelope_does_not_exit_0() {
    let (_, _, _, load) = a_row(true);
    // Just over the envelope's hottest temperature, on a calm day at sea level.
    let out = plan(&[
        &load,
        "--elevation",
        "0",
        "--temperature",
        "313",
        "--wind",
        "0..3",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(text.contains("\nPlan: GO: "), "{text}");
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.contains("GO outside the chart's envelope (ground temperature 313 K"),
        "{err}"
    );
}

#[test]
fn the_charts_own_boundaries_round_trip_through_pounds_and_a_non_chart_is_bad_input() {
    let v = validation();
    let rows = v["rows"].as_array().unwrap();
    let top = rows.last().unwrap()["to_kg"].as_f64().unwrap();
    let bottom = rows[0]["from_kg"].as_f64().unwrap();
    for (kg, row) in [(top, rows.len()), (bottom, 1)] {
        // The boundary as lookup prints it in pounds, to 0.1 lb.
        let lb = format!("{:.1} lb", kg / 0.453_592_37);
        let o = retrorig()
            .args(["lookup", &lb, "--json", "--data", s(data_dir()), "--chart"])
            .arg(chart_file())
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(o.status.code().is_some_and(|c| c <= 1), "{lb}: {err}");
        let j: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(j["row"]["number"], row as u64, "{lb}: {j}");
        assert_eq!(j["load"]["kg"], kg, "{lb}: {j}");
    }
    // A file that is not a chart: bad input (2), not an unvouched chart (1).
    let o = retrorig()
        .args(["lookup", "6600 lb", "--chart", "../README.md"])
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(2),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    // A chart its manifest does not vouch for: 1.
    let tmp = tempfile::tempdir().unwrap();
    let copy = tmp.path().join("validation.json");
    std::fs::copy(chart_file(), &copy).unwrap();
    let o = retrorig()
        .args(["lookup", "3000 kg", "--data", s(data_dir()), "--chart"])
        .arg(&copy)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
}

#[test]
fn a_load_on_a_row_not_to_be_rigged_gets_its_plan_headed_by_the_rows_verdict() {
    let (row, from, to, load) = a_row(false);
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("card");
    let out = plan(&[&load, "--card", s(&dir)]);
    let pdf = dir.join("load-card.pdf");
    let text = String::from_utf8_lossy(&out.stdout);
    let first_two: Vec<&str> = text.lines().take(2).collect();
    let range = format!(
        "row {row}, {}–{} kg",
        retrorig::output::wording::mass(from),
        retrorig::output::wording::mass(to)
    );
    assert!(first_two[0].contains(&range), "{text}");
    assert!(first_two[1].starts_with("  DO NOT RIG — "), "{text}");
    assert!(
        first_two[1].contains(&format!("The chart's row {row} is ")),
        "{text}"
    );
    // No rig to fit and no GO: the instruction, the drop's own figure for the
    // engineering authority, the rig tried only as the authority's information.
    assert!(!text.contains("\nPlan: "), "{text}");
    assert!(!text.contains("\n  Parachutes:"), "{text}");
    assert!(text.contains("\n  Instead:     "), "{text}");
    assert!(text.contains("\nFor the engineering authority: this drop's own figure is P(Vi"));
    assert!(text.contains("\n  Rig tried:   ") && text.contains("not to be fitted"));
    // Not to be rigged on the chart's word, whatever the plan says.
    assert_eq!(out.status.code(), Some(1));
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("DO NOT RIG"), "{err}");
    // The card read back: DO NOT RIG with the instruction, no GO box, no sign-off,
    // a box for the authority's decision.
    let page = pdftotext(&pdf);
    let flat = page.split_whitespace().collect::<Vec<_>>().join(" ");
    for absent in ["Rigged by", "Inspected by", "GO:", "Plan "] {
        assert!(!flat.contains(absent), "{absent:?} on the card:\n{page}");
    }
    for present in [
        "DO NOT RIG —",
        "Instead",
        "For the engineering authority",
        "drop's own figure is P(Vi > 3.5 m/s)",
        "Rig the row was tried with (not to be fitted): parachutes",
        "Authority (name)",
        "Decision reference",
        "Date",
    ] {
        assert!(
            flat.contains(present),
            "no {present:?} on the card:\n{page}"
        );
    }
    let card = card_json(&dir);
    assert!(card.get("rig").is_none(), "{card}");
    assert_eq!(card["decision"], "DO NOT RIG");
    assert!(card["engineering"]["rig_tried"]["parachutes"].is_string());
    // The same instruction, to the kilogram, as lookup gives the same load.
    let looked = retrorig()
        .args([
            "lookup",
            &load,
            "--json",
            "--data",
            s(data_dir()),
            "--chart",
        ])
        .arg(chart_file())
        .output()
        .unwrap();
    let looked: Value = serde_json::from_slice(&looked.stdout).unwrap();
    assert_eq!(
        card["instruction"]["action"], looked["action"],
        "{card} {looked}"
    );
    assert_eq!(card["instead"], looked["instead"]);
    if looked["action"] == "ballast" {
        for k in ["least_kg", "most_kg"] {
            assert_eq!(card["instruction"][k], looked["ballast"][k]);
        }
        assert_eq!(
            card["instruction"]["ballast"]["target_kg"],
            looked["ballast"]["target_kg"]
        );
    }
}

#[test]
fn a_go_on_a_passing_row_exits_0_and_the_card_is_one_page_with_every_field() {
    let tmp = tempfile::tempdir().unwrap();
    let mut bytes = Vec::new();
    let (row_no, _, _, load) = a_row(true);
    for threads in ["1", "2"] {
        let dir = tmp.path().join(format!("card-{threads}"));
        // A mild, calm day at a sea-level drop zone, on a row that passes the envelope.
        let out = plan(&[
            &load,
            "--elevation",
            "0",
            "--temperature",
            "288",
            "--wind",
            "0..3",
            "--threads",
            threads,
            "--card",
            s(&dir),
        ]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&out.stdout);
        assert!(
            text.contains("\nPlan: GO: P(Vi > 3.5 m/s) at most"),
            "{text}"
        );
        bytes.push(card_set(&dir));
    }
    assert!(bytes[0] == bytes[1], "the card depends on the thread count");
    let card = card_json(&tmp.path().join("card-1"));
    let pdf = tmp.path().join("card-1").join("load-card.pdf");
    let info = std::process::Command::new("pdfinfo")
        .arg(&pdf)
        .output()
        .expect("pdfinfo (poppler-utils)");
    assert!(String::from_utf8_lossy(&info.stdout).contains("Pages:           1"));
    let text = pdftotext(&pdf);
    let id = card["chart"]["id"].as_str().unwrap();
    let (at, row_at, pass_at) = (
        load.replace(" kg", "").parse::<f64>().unwrap(),
        format!("row {row_no}"),
        format!("Chart: row {row_no} is PASS"),
    );
    let kg = format!("{} kg (", retrorig::output::wording::mass(at));
    for needle in [
        kg.as_str(),
        id,
        row_at.as_str(),
        pass_at.as_str(),
        "Parachutes",
        "Primary",
        "Sustainer",
        "Probe mark",
        "Delay",
        "Drop-zone elevation",
        "0 m",
        "288 K",
        "0 to 3 m/s",
        "GO: P(Vi > 3.5 m/s) at most",
        "Rigged by",
        "Inspected by",
        "Date",
    ] {
        assert!(text.contains(needle), "no {needle:?} on the card:\n{text}");
    }
    // Motors by name and count, as the chart records them.
    let v = validation();
    let row = &v["rows"][row_no as usize - 1];
    for pack in ["primary", "sustainer"] {
        for m in row[pack]["motors"].as_array().unwrap() {
            let words = format!("{} × {}", m["count"], m["name"].as_str().unwrap());
            assert!(text.contains(&words), "no {words:?} on the card:\n{text}");
        }
    }
    assert!(text.contains(&format!("{:.2} m", row["probe_length_m"].as_f64().unwrap())));
    assert!(text.contains(&format!("{:.2} s", row["delay_s"].as_f64().unwrap())));
    assert_eq!(card["plan"]["verdict"], "GO");
}

#[test]
fn bad_conditions_are_refused_in_one_line_naming_the_flag() {
    let base = [
        "plan",
        "--data",
        s(data_dir()),
        "--chart",
        s(chart_file()),
        "6600 lb",
    ];
    let with = |extra: &[&'static str]| {
        let mut a: Vec<&str> = base.to_vec();
        a.extend_from_slice(extra);
        a
    };
    refused(
        &with(&["--wind", "6..0"]),
        &["--wind", "6..0", "low end is above"],
    );
    refused(&with(&["--slope", "steep"]), &["--slope", "steep"]);
    refused(&with(&["--slope", "50"]), &["--slope", "50", "outside"]);
    // Conditions no drop can have.
    refused(&with(&["--wind=-3"]), &["--wind", "-3", "outside"]);
    refused(&with(&["--wind=-3..2"]), &["--wind", "-3", "outside"]);
    refused(&with(&["--slope", "90"]), &["--slope", "90"]);
    refused(&with(&["--swing=-90"]), &["--swing", "-90"]);
    refused(&with(&["--temperature", "0"]), &["--temperature", "0 K"]);
    refused(&with(&["--temperature=-5"]), &["--temperature"]);
    refused(&with(&["--pressure", "0"]), &["--pressure", "0 kPa"]);
    refused(&with(&["--pressure=-10"]), &["--pressure"]);
    refused(&with(&["--temperature", "500"]), &["--temperature", "500"]);
    refused(
        &with(&["--elevation", "300", "--pressure", "90"]),
        &["--elevation", "--pressure"],
    );
    // The old form, a file FILE.pdf with FILE.json beside it: what the flag takes now.
    refused(
        &with(&["--card", "out/load-card.pdf"]),
        &[
            "--card out/load-card.pdf",
            "takes a directory",
            "--card out/load-card",
        ],
    );
    refused(&with(&["--card", ""]), &["--card"]);
    refused(
        &[
            "plan",
            "--data",
            s(data_dir()),
            "--chart",
            s(chart_file()),
            "9000 kg",
        ],
        &["9000 kg", "outside"],
    );
}

/// A file of the mission's set in `dir`, read through the set's manifest and found
/// whole in place (for `pdftotext` to read there).
fn mission_file(dir: &Path, name: &str) -> Vec<u8> {
    let set = retrorig::io::read_set(dir)
        .unwrap()
        .unwrap_or_else(|| panic!("no mission set in {}", dir.display()));
    let (_, bytes) = set
        .into_iter()
        .find(|(n, _)| n == name)
        .unwrap_or_else(|| panic!("{name} not in the set"));
    assert!(
        std::fs::read(dir.join(name)).unwrap() == bytes,
        "{name} not in place"
    );
    bytes
}

fn mission(dir: &Path, loads: &str, zones: Option<&str>) -> std::process::Output {
    mission_with(dir, loads, zones, &[])
}

fn mission_with(
    dir: &Path,
    loads: &str,
    zones: Option<&str>,
    extra: &[&str],
) -> std::process::Output {
    let l = dir.join("loads.csv");
    std::fs::write(&l, loads).unwrap();
    let mut c = retrorig();
    c.args(["plan", "--data", s(data_dir()), "--chart", s(chart_file())])
        .arg("--loads")
        .arg(&l)
        .arg("--out")
        .arg(dir.join("m"));
    if let Some(z) = zones {
        let zp = dir.join("zones.csv");
        std::fs::write(&zp, z).unwrap();
        c.arg("--zones").arg(zp);
    }
    c.args(extra).output().unwrap()
}

#[test]
fn a_mission_writes_a_summary_then_one_card_a_page_and_its_csv() {
    let tmp = tempfile::tempdir().unwrap();
    let out = mission(
        tmp.path(),
        "id,weight,unit,drop_zone\nA1,2700,kg,North\nA2,3100,kg,North\nB1,7100,lb,High\n",
        Some(
            "drop_zone,elevation_m,temperature_k,wind_mps\nNorth,100,270..290,0..4\nHigh,2000,,\n",
        ),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        stdout.contains("3 load(s): "),
        "{stdout}{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let dir = tmp.path().join("m");
    mission_file(&dir, "load-cards.pdf");
    let pdf = dir.join("load-cards.pdf");
    let info = std::process::Command::new("pdfinfo")
        .arg(&pdf)
        .output()
        .unwrap();
    assert!(String::from_utf8_lossy(&info.stdout).contains("Pages:           4"));
    let text = pdftotext(&pdf);
    let pages: Vec<&str> = text.split('\u{c}').collect();
    assert!(pages[0].contains("Mission plan"), "{}", pages[0]);
    for (i, id) in ["A1", "A2", "B1"].iter().enumerate() {
        assert!(pages[0].contains(id));
        assert!(
            pages[i + 1].contains(&format!("Load card {id}")),
            "{}",
            pages[i + 1]
        );
    }
    // A2 is on the row the chart does not pass: its card says so first.
    let flat = |p: &str| p.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(flat(pages[2]).contains("The chart's row 6 is FAIL"));
    assert!(flat(pages[2]).starts_with("Load card A2") || flat(pages[2]).contains("DO NOT RIG —"));
    assert!(!flat(pages[2]).contains("Rigged by"), "{}", pages[2]);
    // The summary counts it apart and says why, on its own line.
    let summary = flat(pages[0]);
    assert!(summary.contains("2 DO NOT RIG"), "{summary}");
    let a2 = pages[0]
        .lines()
        .find(|l| l.trim_start().starts_with("A2"))
        .unwrap_or_else(|| panic!("A2 in {}", pages[0]));
    assert!(a2.contains("DO NOT") && !a2.contains(" GO "), "{a2}");
    assert!(summary.contains("row 6 is FAIL in the chart"), "{summary}");
    // B1's drop zone is above the envelope: named on its card.
    assert!(pages[3].contains("2,000 m is above the chart's 1,525 m"));
    let csv = String::from_utf8(mission_file(&dir, "mission.csv")).unwrap();
    assert_eq!(csv.lines().count(), 4, "{csv}");
    assert!(csv.starts_with("id,drop_zone,weight_kg,"));
    let json: Value = serde_json::from_slice(&mission_file(&dir, "mission.json")).unwrap();
    assert_eq!(json["loads"].as_array().unwrap().len(), 3);
    let s = &json["summary"];
    let n = |k: &str| s[k].as_u64().unwrap();
    assert_eq!(n("go") + n("no_go") + n("undecided") + n("do_not_rig"), 3);
    assert_eq!(n("do_not_rig"), 2);
    // Not every load is GO on a passing row (A2's row does not pass): a gate.
    assert_eq!(out.status.code(), Some(1));
    // The same bytes on one thread.
    let one = tempfile::tempdir().unwrap();
    mission_with(
        one.path(),
        "id,weight,unit,drop_zone\nA1,2700,kg,North\nA2,3100,kg,North\nB1,7100,lb,High\n",
        Some(
            "drop_zone,elevation_m,temperature_k,wind_mps\nNorth,100,270..290,0..4\nHigh,2000,,\n",
        ),
        &["--threads", "1"],
    );
    for f in ["load-cards.pdf", "mission.csv", "mission.json"] {
        let a = mission_file(&dir, f);
        let b = mission_file(&one.path().join("m"), f);
        assert!(a == b, "{f} depends on the thread count");
    }
}

#[test]
fn a_bad_mission_line_is_named_and_nothing_is_written() {
    let tmp = tempfile::tempdir().unwrap();
    for (loads, zones, needle) in [
        (
            "id,weight,unit,drop_zone\nA1,2700,kg,North\nA2,27x0,kg,North\n",
            None,
            "loads.csv:3: `weight`:",
        ),
        (
            "id,weight,unit,drop_zone\nA1,2700,kg,North\nA2,9000,kg,North\n",
            None,
            "loads.csv:3: `weight`:",
        ),
        (
            "id,weight,unit,drop_zone\nA1,2700,kg,North\nA2,2800,kg,South\n",
            Some("drop_zone,wind_mps\nNorth,3\n"),
            "loads.csv:3: `drop_zone`: `South`",
        ),
        (
            "id,weight,unit,drop_zone\nA1,2700,kg,North\n",
            Some("drop_zone,wind_mps\nNorth,3..x\n"),
            "zones.csv:2: `wind_mps`:",
        ),
    ] {
        let out = mission(tmp.path(), loads, zones);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{err}\nwanted {needle}");
        assert!(!tmp.path().join("m").exists(), "written after {needle}");
    }
}

#[test]
fn a_mission_whose_drop_zones_have_no_conditions_is_refused_unless_asked() {
    let tmp = tempfile::tempdir().unwrap();
    let loads = "id,weight,unit,drop_zone\nA1,2700,kg,North\nA2,2750,kg,South\nA3,2700,kg,North\n";
    // No --zones, no condition columns: refused in one line naming the zones.
    let out = mission(tmp.path(), loads, None);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("North, South have no conditions"), "{err}");
    assert!(err.contains("--over-the-envelope"), "{err}");
    assert!(!tmp.path().join("m").exists());
    // A zone of --zones that gives none: the same, naming that zone only.
    let out = mission(
        tmp.path(),
        loads,
        Some("drop_zone,wind_mps\nNorth,3\nSouth,\n"),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(err.contains("zone(s) South have no conditions"), "{err}");
    // Asked for in so many words: planned, and every such card says so.
    let out = mission_with(tmp.path(), loads, None, &["--over-the-envelope"]);
    assert!(matches!(out.status.code(), Some(0 | 1)), "{out:?}");
    mission_file(&tmp.path().join("m"), "load-cards.pdf");
    let text = pdftotext(&tmp.path().join("m").join("load-cards.pdf"));
    let pages: Vec<String> = text
        .split('\u{c}')
        .map(|p| p.split_whitespace().collect::<Vec<_>>().join(" "))
        .collect();
    for (i, zone) in ["North", "South", "North"].iter().enumerate() {
        let needle = format!(
            "Drop zone {zone} has no conditions: planned over the chart's whole envelope, as asked (--over-the-envelope)"
        );
        assert!(pages[i + 1].contains(&needle), "{}", pages[i + 1]);
    }
}

#[test]
fn a_mission_is_published_as_one_set_and_never_over_a_chart() {
    let tmp = tempfile::tempdir().unwrap();
    let loads = "id,weight,unit,drop_zone\nA1,2700,kg,North\n";
    let zones = "drop_zone,elevation_m\nNorth,100\n";
    let out = mission(tmp.path(), loads, Some(zones));
    assert!(matches!(out.status.code(), Some(0 | 1)), "{out:?}");
    // Its three files, vouched for by the set's manifest.
    let set = retrorig::io::read_set(&tmp.path().join("m"))
        .unwrap()
        .expect("a manifest");
    let names: Vec<&str> = set.iter().map(|(n, _)| n.as_str()).collect();
    assert_eq!(names, ["load-cards.pdf", "mission.csv", "mission.json"]);
    // Into the chart's own directory it is refused, and the chart stands.
    let chart_dir = chart_file().parent().unwrap();
    let before = retrorig::io::read_set(chart_dir).unwrap();
    let l = tmp.path().join("loads.csv");
    let o = retrorig()
        .args(["plan", "--data", s(data_dir()), "--chart", s(chart_file())])
        .arg("--loads")
        .arg(&l)
        .arg("--zones")
        .arg(tmp.path().join("zones.csv"))
        .arg("--out")
        .arg(chart_dir)
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{o:?}");
    assert!(String::from_utf8_lossy(&o.stderr).contains("holds another set of files"));
    assert_eq!(retrorig::io::read_set(chart_dir).unwrap(), before);
    assert!(!chart_dir.join("mission.csv").exists());
}

/// The chart and the planner built on it agree for the load a rigger weighs: on the
/// default design (the embedded data, as `retrorig design` makes it), every PASS row's
/// lightest, middle and heaviest load planned over the chart's whole envelope — every
/// chart temperature judged on its own, at the error rate `plan` uses — is GO or
/// UNDECIDED, never NO GO. Why it must hold: the chart passed every load across the
/// row at an error rate far below the plan's, each within a scale σ of a judged one,
/// so a NO GO there would be a wrong PASS of the chart or a wrong NO GO of the plan.
#[test]
fn no_load_on_a_pass_row_of_the_default_design_is_planned_no_go() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = retrorig()
        .args(["design", "--quiet", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(out.join("validation.json")).unwrap();
    let held = HeldChart::parse(&text, "validation.json").unwrap();
    let data = Dataset::embedded().unwrap();
    let sys = data.catalogue.system();
    let env = &sys.environment;
    let settings = Settings {
        estimator: Estimator::Tail,
        cases: 2048,
        max_cases: 262_144,
        seed: 1,
        design: SamplingDesign::Random,
    };
    let made = retrorig::plan::plan_judgements(&sys.acceptance, env.temperatures_k.len());
    let rate = retrorig::plan::error_rate(&sys.acceptance, made);
    let conds = DropConditions::default();
    let pass: Vec<_> = held
        .rows
        .iter()
        .filter(|r| r.verdict == Verdict::Pass)
        .collect();
    assert!(pass.len() > 30, "{} rows pass", pass.len());
    let mut no_go = Vec::new();
    for row in pass {
        let mid = 0.5 * (row.from_kg + row.to_kg);
        for kg in [row.from_kg, mid, row.to_kg] {
            let drop = DropInputs {
                env,
                acc: &sys.acceptance,
                conds: &conds,
                loads: Loads::Weighed(kg),
                settings: &settings,
                error_rate: rate,
            };
            let p = plan_drop(&data.scenario, row, &drop).unwrap();
            if p.verdict.as_verdict() == Verdict::Fail {
                no_go.push(format!("row {}, {kg} kg: {}", row.row, p.deciding_words));
            }
        }
    }
    assert!(
        no_go.is_empty(),
        "NO GO on PASS rows:\n{}",
        no_go.join("\n")
    );
}

/// The names in `dir`, sorted.
fn names_in(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// A card's set and nothing else: its two files and the manifest.
fn card_names() -> Vec<String> {
    let mut v: Vec<String> = retrorig::plan::sets::CARD_FILES
        .iter()
        .chain(&[retrorig::io::MANIFEST])
        .map(|n| n.to_string())
        .collect();
    v.sort();
    v
}

/// `plan LOAD --card DIR` (and `extra`), which plans (exit 0 or 1).
fn card_into(dir: &Path, load: &str, extra: &[&str]) -> std::process::Output {
    let mut args = vec![load, "--card", s(dir)];
    args.extend_from_slice(extra);
    let o = plan(&args);
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

/// A card is one set in a directory of its own: its PDF and JSON, each named with its
/// hash by the manifest beside them, the "wrote" lines and `--json`'s `written` naming
/// the three files; a second card replaces it whole.
#[test]
fn a_card_is_published_as_one_set_vouched_for_by_its_manifest() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("card");
    let (_, _, _, load) = a_row(true);
    let o = card_into(&dir, &load, &[]);
    let m = retrorig::io::read_manifest(&dir)
        .unwrap()
        .expect("a manifest");
    let listed: Vec<&str> = m.files.iter().map(|e| e.name.as_str()).collect();
    assert_eq!(listed, retrorig::plan::sets::CARD_FILES);
    for e in &m.files {
        let bytes = std::fs::read(dir.join(&e.name)).unwrap();
        assert_eq!(retrorig::io::sha256_hex(&bytes), e.sha256, "{}", e.name);
        retrorig::io::vouch(&dir.join(&e.name), &bytes).unwrap();
    }
    assert_eq!(names_in(&dir), card_names());
    let text = String::from_utf8_lossy(&o.stdout);
    let wrote: Vec<&str> = text.lines().filter(|l| l.starts_with("wrote ")).collect();
    let expected: Vec<String> = ["load-card.pdf", "load-card.json", "chart-set.json"]
        .iter()
        .map(|n| format!("wrote {}", dir.join(n).display()))
        .collect();
    assert_eq!(wrote, expected, "{text}");
    assert!(text.trim_end().ends_with(&expected[2]), "{text}");
    // --json: the card's JSON, as the set's load-card.json holds it, and the files.
    let o = card_into(&dir, &load, &["--json"]);
    let mut printed: Value = serde_json::from_slice(&o.stdout).unwrap();
    let written = printed
        .as_object_mut()
        .unwrap()
        .remove("written")
        .expect("written");
    let expected: Vec<String> = ["load-card.pdf", "load-card.json", "chart-set.json"]
        .iter()
        .map(|n| dir.join(n).display().to_string())
        .collect();
    assert_eq!(written, serde_json::json!(expected));
    assert_eq!(printed, card_json(&dir));
    // Without --card, --json prints the card alone.
    let o = plan(&[&load, "--json"]);
    let alone: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert!(alone.get("written").is_none());
    // Another load's card replaces the set whole.
    let (_, _, _, other) = a_row(false);
    card_into(&dir, &other, &[]);
    assert_eq!(card_json(&dir)["decision"], "DO NOT RIG");
    assert_eq!(names_in(&dir), card_names());
}

/// A card's publish interrupted (a panic skips every clean-up, as SIGKILL does) or
/// failing (a full disk) before any of its steps leaves a reader the earlier card's
/// set whole or the new one, never the new PDF beside the old JSON; the next run
/// publishes the new card and leaves nothing else.
#[test]
fn a_card_killed_or_failing_at_any_step_leaves_the_earlier_card_set_whole() {
    use retrorig::plan::sets::publish_card_with;
    use std::panic::{catch_unwind, AssertUnwindSafe};
    let tmp = tempfile::tempdir().unwrap();
    let (_, _, _, go) = a_row(true);
    let (_, _, _, dnr) = a_row(false);
    card_into(&tmp.path().join("old"), &go, &[]);
    card_into(&tmp.path().join("new"), &dnr, &[]);
    let old = card_set(&tmp.path().join("old"));
    let new = card_set(&tmp.path().join("new"));
    assert!(old.0 != new.0 && old.1 != new.1);
    let seed = |dir: &Path| {
        publish_card_with(dir, &old.0, &old.1, &mut |_| Ok(())).unwrap();
    };
    let mut stages = Vec::new();
    let scratch = tmp.path().join("stages");
    seed(&scratch);
    publish_card_with(&scratch, &new.0, &new.1, &mut |s| {
        stages.push(s.to_string());
        Ok(())
    })
    .unwrap();
    for want in [
        "stage:load-card.pdf",
        "replace:load-card.pdf",
        "replace:load-card.json",
        "publish",
    ] {
        assert!(stages.iter().any(|s| s == want), "{want} in {stages:?}");
    }
    for (i, at) in stages.iter().enumerate() {
        let dir = tmp.path().join(format!("killed-{i}"));
        seed(&dir);
        let r = catch_unwind(AssertUnwindSafe(|| {
            publish_card_with(&dir, &new.0, &new.1, &mut |s| {
                if s.to_string() == *at {
                    panic!("killed before {s}");
                }
                Ok(())
            })
        }));
        assert!(r.is_err(), "{at}: not interrupted");
        let found = card_set(&dir);
        assert!(found == old || found == new, "{at}: a mix");
        // No file in place is vouched for unless it is of the set found.
        for (n, b) in retrorig::plan::sets::CARD_FILES
            .iter()
            .zip([&found.0, &found.1])
        {
            let path = dir.join(n);
            if let Ok(bytes) = std::fs::read(&path) {
                if retrorig::io::vouch(&path, &bytes).is_ok() {
                    assert_eq!(&bytes, b, "{at}: {n}");
                }
            }
        }
        // The next run publishes the new card whole and leaves no temporary; once, the
        // next run is the command itself.
        if at == "replace:load-card.json" {
            card_into(&dir, &dnr, &[]);
        } else {
            publish_card_with(&dir, &new.0, &new.1, &mut |_| Ok(())).unwrap();
        }
        assert!(card_set(&dir) == new, "{at}: after the next run");
        card_json(&dir);
        assert_eq!(names_in(&dir), card_names(), "{at}: strays");
    }
    // The command itself killed before each step (RETRORIG_FAULT, the tests' build):
    // the kill between the card's two writes among them.
    for (i, at) in stages.iter().enumerate() {
        let dir = tmp.path().join(format!("cli-killed-{i}"));
        card_into(&dir, &go, &[]);
        let o = retrorig()
            .args(["plan", "--data", s(data_dir()), "--chart", s(chart_file())])
            .args([dnr.as_str(), "--card", s(&dir)])
            .env("RETRORIG_FAULT", format!("kill@{at}"))
            .output()
            .unwrap();
        assert_eq!(o.status.code(), None, "{at}: not killed: {o:?}");
        let found = card_set(&dir);
        assert!(found == old || found == new, "{at}: a mix");
        card_into(&dir, &dnr, &[]);
        assert!(card_set(&dir) == new, "{at}: after the next run");
        card_json(&dir);
        assert_eq!(names_in(&dir), card_names(), "{at}: strays");
    }
    // A full disk: exit 3 in one line naming --card, the earlier card whole.
    let dir = tmp.path().join("cli-full");
    card_into(&dir, &go, &[]);
    let o = retrorig()
        .args(["plan", "--data", s(data_dir()), "--chart", s(chart_file())])
        .args([dnr.as_str(), "--card", s(&dir)])
        .env("RETRORIG_FAULT", "enospc@replace:load-card.json")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("--card") && err.contains("No space left"),
        "{err}"
    );
    assert!(card_set(&dir) == old);
    card_json(&dir);
    for at in &stages {
        let dir = tmp.path().join("full");
        let _ = std::fs::remove_dir_all(&dir);
        seed(&dir);
        let r = publish_card_with(&dir, &new.0, &new.1, &mut |s| {
            if s.to_string() == *at {
                return Err(std::io::Error::from_raw_os_error(28)); // ENOSPC
            }
            Ok(())
        });
        if at == "clean" {
            // After the commit: the new card stands.
            r.expect("committed");
            assert!(card_set(&dir) == new, "{at}");
            continue;
        }
        let e = r.expect_err(at);
        assert!(e.to_string().contains("No space left"), "{at}: {e}");
        assert!(card_set(&dir) == old, "{at}: the earlier card");
        assert_eq!(names_in(&dir), card_names(), "{at}: strays");
    }
}

/// A card never lands in another set's directory (a chart's, a mission's), on an
/// input of the run or on a special file, and a mission never lands in a card's
/// directory: refused in one line naming the flag, before anything is planned, every
/// file as before.
#[test]
fn a_card_into_a_charts_or_a_missions_set_an_input_or_a_fifo_is_refused() {
    let chart_dir = chart_file().parent().unwrap();
    let before = retrorig::io::read_set(chart_dir).unwrap();
    let listed = names_in(chart_dir);
    let base = [
        "plan",
        "--data",
        s(data_dir()),
        "--chart",
        s(chart_file()),
        "3250 kg",
        "--card",
    ];
    let with = |card: &Path| {
        let mut a: Vec<String> = base.iter().map(|x| x.to_string()).collect();
        a.push(s(card).to_string());
        a
    };
    let refuse = |card: &Path, needles: &[&str]| {
        let args = with(card);
        let args: Vec<&str> = args.iter().map(String::as_str).collect();
        let mut all = vec!["--card", s(card)];
        all.extend_from_slice(needles);
        refused(&args, &all);
    };
    let code_3 = |card: &Path, needles: &[&str]| {
        let args = with(card);
        let o = retrorig().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(3), "{err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        for n in needles.iter().chain(&["--card"]) {
            assert!(err.contains(n), "no {n:?} in {err}");
        }
        assert!(o.stdout.is_empty(), "{err}");
    };
    // The chart's own directory: its manifest vouches for a chart's set.
    refuse(chart_dir, &["holds another set of files", "chart-set.json"]);
    // The chart itself, and another file of its set.
    refuse(&chart_dir.join("validation.json"), &["vouches for"]);
    refuse(&chart_dir.join("rigging-chart.csv"), &["vouches for"]);
    assert_eq!(retrorig::io::read_set(chart_dir).unwrap(), before);
    assert_eq!(names_in(chart_dir), listed);
    // --data, or a directory inside it: inputs of the run.
    refuse(data_dir(), &["--data", "an input"]);
    refuse(&data_dir().join("cards"), &["--data", "an input"]);
    refuse(&data_dir().join("system.json"), &["--data", "an input"]);
    assert!(!data_dir().join("cards").exists());
    // A mission's directory, and a card's directory as a mission's --out.
    let tmp = tempfile::tempdir().unwrap();
    let loads = "id,weight,unit,drop_zone\nA1,2700,kg,North\n";
    let zones = "drop_zone,elevation_m\nNorth,100\n";
    let o = mission(tmp.path(), loads, Some(zones));
    assert!(matches!(o.status.code(), Some(0 | 1)), "{o:?}");
    let m = tmp.path().join("m");
    let mission_set = retrorig::io::read_set(&m).unwrap();
    refuse(&m, &["holds another set of files", "load-cards.pdf"]);
    assert_eq!(retrorig::io::read_set(&m).unwrap(), mission_set);
    assert!(!m.join("load-card.pdf").exists());
    let other = tempfile::tempdir().unwrap();
    card_into(&other.path().join("m"), "3250 kg", &[]);
    let card = card_set(&other.path().join("m"));
    let o = mission(other.path(), loads, Some(zones));
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--out") && err.contains("holds another set of files"),
        "{err}"
    );
    assert!(card_set(&other.path().join("m")) == card);
    assert_eq!(names_in(&other.path().join("m")), card_names());
    // A FIFO where the directory goes, or where its PDF goes: refused at once with the
    // file system's code (3), as a directory in the way, and left as it is.
    let fifo = |p: &Path| {
        let made = std::process::Command::new("mkfifo")
            .arg(p)
            .status()
            .unwrap();
        assert!(made.success());
    };
    let is_fifo = |p: &Path| {
        use std::os::unix::fs::FileTypeExt;
        std::fs::symlink_metadata(p).unwrap().file_type().is_fifo()
    };
    let at = tmp.path().join("fifo");
    fifo(&at);
    code_3(&at, &["not a regular file"]);
    assert!(is_fifo(&at));
    let dir = tmp.path().join("c");
    std::fs::create_dir(&dir).unwrap();
    fifo(&dir.join("load-card.pdf"));
    code_3(&dir, &["load-card.pdf", "not a regular file"]);
    assert!(is_fifo(&dir.join("load-card.pdf")));
    assert_eq!(names_in(&dir), ["load-card.pdf"]);
    // A plain file where the directory goes.
    let file = tmp.path().join("notes");
    std::fs::write(&file, "mine").unwrap();
    code_3(&file, &["not a directory"]);
    assert_eq!(std::fs::read_to_string(&file).unwrap(), "mine");
}

/// A mission id or drop zone that a spreadsheet would run as a formula goes into
/// mission.csv as text (a leading apostrophe); a number stays a number.
#[test]
fn a_mission_csv_opens_as_text_not_as_a_formula() {
    let tmp = tempfile::tempdir().unwrap();
    let loads = "id,weight,unit,drop_zone\n\"=HYPERLINK(\"\"http://x\"\")\",2700,kg,@North\n-12,2800,kg,+South\n";
    let zones = "drop_zone,elevation_m\n@North,100\n+South,-20\n";
    let out = mission(tmp.path(), loads, Some(zones));
    assert!(matches!(out.status.code(), Some(0 | 1)), "{out:?}");
    let csv = String::from_utf8(mission_file(&tmp.path().join("m"), "mission.csv")).unwrap();
    let mut r = csv::Reader::from_reader(csv.as_bytes());
    let rows: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    assert_eq!(&rows[0][0], "'=HYPERLINK(\"http://x\")", "{csv}");
    assert_eq!(&rows[0][1], "'@North", "{csv}");
    assert_eq!(&rows[1][0], "-12", "a number stays a number: {csv}");
    assert_eq!(&rows[1][1], "'+South", "{csv}");
    for row in &rows {
        for cell in row {
            let formula = cell.starts_with(['=', '+', '@', '\t', '\r'])
                || (cell.starts_with('-') && cell.parse::<f64>().is_err());
            assert!(!formula, "{cell:?} would run as a formula: {csv}");
            assert!(!["inf", "-inf", "NaN"].contains(&cell), "{csv}");
        }
    }
}

/// A mission's refusal is one short line however many loads are not GO: the count and
/// the first few by id, not every load.
#[test]
fn a_missions_refusal_is_summarised_not_a_line_per_load() {
    let tmp = tempfile::tempdir().unwrap();
    let mut loads = String::from("id,weight,unit,drop_zone\n");
    for i in 0..12 {
        loads += &format!("L{i:02},3100,kg,North\n");
    }
    let out = mission(
        tmp.path(),
        &loads,
        Some("drop_zone,elevation_m\nNorth,100\n"),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains("12 of 12 loads"), "{err}");
    assert!(err.contains("L00") && err.contains("and 9 more"), "{err}");
    assert!(!err.contains("L11"), "{err}");
    assert!(err.len() < 400, "{} bytes: {err}", err.len());
}

/// A mission larger than a screen prints its summary first, then only the loads that
/// need a decision (at most 12 lines, the rest counted), the GO loads counted by id,
/// and the files written in one line; every load is still in mission.csv.
#[test]
fn a_large_missions_summary_fits_a_screen() {
    let tmp = tempfile::tempdir().unwrap();
    let mut loads = String::from("id,weight,unit,drop_zone\n");
    for i in 0..20 {
        loads += &format!("L{i:02},3100,kg,North\n");
    }
    for i in 0..5 {
        loads += &format!("G{i:02},2700,kg,North\n");
    }
    let out = mission(
        tmp.path(),
        &loads,
        Some("drop_zone,elevation_m,temperature_k,wind_mps\nNorth,100,270..290,0..4\n"),
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert!(lines[0].starts_with("25 load(s): "), "{stdout}");
    // The 20 DO NOT RIG loads first, 12 of them; the 5 GO loads only by id.
    let load_lines = lines
        .iter()
        .filter(|l| l.starts_with('L') || l.starts_with("G0"));
    assert_eq!(load_lines.count(), 12, "{stdout}");
    assert!(
        lines.contains(&"GO (5): G00, G01, G02, G03, G04"),
        "{stdout}"
    );
    assert!(
        lines.iter().any(|l| l.starts_with("… and 8 more not GO")),
        "{stdout}"
    );
    assert!(
        lines
            .last()
            .is_some_and(|l| l.starts_with("wrote ") && l.ends_with("chart-set.json")),
        "{stdout}"
    );
    assert!(lines.len() <= 24, "{stdout}");
    let csv = String::from_utf8(mission_file(&tmp.path().join("m"), "mission.csv")).unwrap();
    assert_eq!(csv.lines().count(), 26, "{csv}");
}

/// A chart (`chart`, `design`) into a directory holding a load card's or a mission's
/// set is refused (exit 2, one line; the check is made when the run takes the
/// directory, before its Monte Carlo) and the set stays whole: its files would
/// otherwise go with the old manifest.
#[test]
fn a_chart_onto_a_cards_or_a_missions_set_is_refused_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let card = tmp.path().join("card");
    let o = retrorig()
        .args(["plan", "--data", s(data_dir()), "--chart", s(chart_file())])
        .args(["3250 kg", "--card", s(&card)])
        .output()
        .unwrap();
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let m = tmp.path().join("mission");
    std::fs::create_dir_all(&m).unwrap();
    let o = mission_with(
        &m,
        "id,weight,unit,drop_zone\nA1,2700,kg,North\n",
        Some("drop_zone,elevation_m\nNorth,100\n"),
        &[],
    );
    assert!(
        matches!(o.status.code(), Some(0 | 1)),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for (dir, command) in [(card, "chart"), (m.join("m"), "design")] {
        let before = retrorig::io::read_set(&dir).unwrap();
        let o = retrorig()
            .args([command, "--data", s(data_dir()), "--out", s(&dir)])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{command}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{err}");
        assert!(
            err.contains("--out") && err.contains("another set"),
            "{err}"
        );
        assert!(o.stdout.is_empty());
        assert_eq!(retrorig::io::read_set(&dir).unwrap(), before, "{command}");
    }
}

/// An answer stdout does not take is said on stderr, with the file system's code.
#[test]
fn a_plan_whose_stdout_is_full_says_the_answer_on_stderr() {
    let full = std::fs::OpenOptions::new()
        .write(true)
        .open("/dev/full")
        .unwrap();
    let (row, _, _, load) = a_row(true);
    let o = std::process::Command::new(assert_cmd::cargo::cargo_bin("retrorig"))
        .args(["plan", "--data", s(data_dir()), "--chart", s(chart_file())])
        .args([&load, "--elevation", "0", "--temperature", "288"])
        .stdout(full)
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("could not write the answer to stdout") && err.contains(&format!("row {row}")),
        "{err}"
    );
    assert!(err.contains("GO") || err.contains("UNDECIDED"), "{err}");
}

/// A mission id the cards' font cannot set is refused at its line, before anything is
/// planned or written.
#[test]
fn a_mission_id_the_font_lacks_is_refused_at_its_line() {
    let tmp = tempfile::tempdir().unwrap();
    let loads = "id,weight,unit,drop_zone\nA1,2700,kg,North\nA\u{1f4a5},2800,kg,North\n";
    let out = mission(
        tmp.path(),
        loads,
        Some("drop_zone,elevation_m\nNorth,100\n"),
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        err.contains("loads.csv:3: `id`") && err.contains("U+1F4A5"),
        "{err}"
    );
    assert!(!tmp.path().join("m").exists());
}

/// A mission's files land on no input of the run: its own loads file named like its
/// CSV, or a --data directory, are refused before anything is planned (exit 2).
#[test]
fn a_mission_onto_its_own_loads_file_or_the_data_is_refused() {
    let tmp = tempfile::tempdir().unwrap();
    let dir = tmp.path().join("m2");
    std::fs::create_dir(&dir).unwrap();
    let loads = dir.join("mission.csv");
    let text = "id,weight,unit,drop_zone\nA1,2700,kg,North\n";
    std::fs::write(&loads, text).unwrap();
    let zones = tmp.path().join("zones.csv");
    std::fs::write(&zones, "drop_zone,elevation_m\nNorth,100\n").unwrap();
    let base = ["plan", "--data", s(data_dir()), "--chart", s(chart_file())];
    let mut args: Vec<&str> = base.to_vec();
    args.extend(["--loads", s(&loads), "--zones", s(&zones), "--out", s(&dir)]);
    refused(&args, &["--out", "mission.csv", "--loads", "an input"]);
    assert_eq!(std::fs::read_to_string(&loads).unwrap(), text);
    let mut args: Vec<&str> = base.to_vec();
    args.extend([
        "--loads",
        s(&loads),
        "--zones",
        s(&zones),
        "--out",
        s(data_dir()),
    ]);
    refused(&args, &["--out", "--data", "an input"]);
    assert!(!data_dir().join("mission.csv").exists());
}
