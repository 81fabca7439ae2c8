//! `retrorig study` as a user drives it: the numbers agree with `simulate`, are
//! reproducible by seed, precision is reached, figures are written, and bad input is
//! one line with exit code 2.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use retrorig::output::wording::MassRange;
use serde_json::Value;

mod common;
use common::{json_of, refused, retrorig, small_data, stdout_of};

/// The small catalogue (2650–3300 kg) and its designed chart (`design --cases 2000`):
/// the data directory and the chart's validation.json, made once per test binary.
fn designed_chart() -> &'static (PathBuf, PathBuf) {
    static CHART: OnceLock<(tempfile::TempDir, (PathBuf, PathBuf))> = OnceLock::new();
    let (_, paths) = CHART.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        let data = small_data(tmp.path(), |_| {});
        let out = tmp.path().join("designed");
        made(&["design"], &data, &out);
        (tmp, (data, out.join("validation.json")))
    });
    paths
}

/// `command` of `data` into `out` with few cases, which succeeds.
fn made(command: &[&str], data: &Path, out: &Path) {
    let o = retrorig()
        .args(command)
        .args(["--quiet", "--cases", "2000", "--data"])
        .arg(data)
        .arg("--out")
        .arg(out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// Equal JSON, numbers to 1e-12 of their size: a number read back from a file and
/// written again may move by a unit in its last place.
fn alike(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (
                x.as_f64().unwrap_or(f64::NAN),
                y.as_f64().unwrap_or(f64::NAN),
            );
            (x - y).abs() <= 1e-12 * x.abs().max(y.abs())
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(x, y)| alike(x, y))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| alike(v, w)))
        }
        _ => a == b,
    }
}

fn read_json(path: &Path) -> Value {
    serde_json::from_slice(&std::fs::read(path).unwrap()).unwrap()
}

#[test]
fn temperature_percentiles_equal_those_of_simulate_for_the_same_seed() {
    let common = ["--cases", "20000", "--seed", "7", "--temperature", "233"];
    let sim = json_of(&[&["simulate", "--json", "--system", "II"][..], &common].concat());
    let study = json_of(
        &[
            &["study", "temperature", "--json", "--system", "II"][..],
            &common,
        ]
        .concat(),
    );
    let d = &sim["runs"][0]["impact_velocity_mps"];
    let p = &study["curves"][0]["points"][0];
    for (sk, dk) in [
        ("p0", "min"),
        ("p2_5", "p2_5"),
        ("p25", "p25"),
        ("p50", "p50"),
        ("p75", "p75"),
        ("p97_5", "p97_5"),
        ("p100", "max"),
        ("mean", "mean"),
    ] {
        assert_eq!(p[sk], d[dk], "{sk}");
    }
    assert_eq!(p["exceedance"], sim["runs"][0]["exceedance"]);
}

#[test]
fn every_study_is_reproducible_by_seed() {
    for args in [
        &[
            "study",
            "sensitivity",
            "--cases",
            "2000",
            "--bootstrap",
            "20",
        ][..],
        &["study", "histogram", "--cases", "5000"],
        &[
            "study",
            "vary",
            "--set-range",
            "L.sd_scale=1:2:3",
            "--cases",
            "5000",
        ],
        &[
            "study",
            "min-mass",
            "--cases",
            "3000",
            "--temperature",
            "311",
        ],
    ] {
        let a = stdout_of(&[args, &["--json", "--seed", "3"]].concat());
        let b = stdout_of(&[args, &["--json", "--seed", "3", "--threads", "1"]].concat());
        assert_eq!(a, b, "{args:?}");
    }
}

#[test]
fn precision_doubles_cases_until_the_tail_interval_is_narrow_enough() {
    let v = json_of(&[
        "study",
        "temperature",
        "--json",
        "--temperature",
        "311",
        "--cases",
        "1000",
        "--precision",
        "1.0",
    ]);
    let p = &v["curves"][0]["points"][0];
    let ci = &p["exceedance"][1]["ci95"];
    let width = 100.0 * (ci[1].as_f64().unwrap() - ci[0].as_f64().unwrap());
    assert!(p["cases"].as_u64().unwrap() > 1000, "{p}");
    assert!(width < 1.0, "{width}");
}

#[test]
fn studies_count_the_limits_of_the_data_acceptance_criteria() {
    // An engineer tightens the criterion to 3.2 m/s and reports 2.8 m/s beside it: the
    // curve tables, the precision target and the sensitivity tail follow the data.
    let dir = tempfile::tempdir().unwrap();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    for f in std::fs::read_dir(&root).unwrap() {
        let f = f.unwrap().path();
        std::fs::copy(&f, dir.path().join(f.file_name().unwrap())).unwrap();
    }
    let sys_path = dir.path().join("system.json");
    let mut sys: Value =
        serde_json::from_str(&std::fs::read_to_string(&sys_path).unwrap()).unwrap();
    sys["acceptance"]["exceedance_limits_mps"] = serde_json::json!([2.8, 3.2]);
    sys["acceptance"]["criteria"][0]["limit_mps"] = serde_json::json!(3.2);
    std::fs::write(&sys_path, serde_json::to_string_pretty(&sys).unwrap()).unwrap();
    let data = dir.path().to_str().unwrap();
    let common = ["--data", data, "--cases", "4000", "--temperature", "233"];

    let t = json_of(&[&["study", "temperature", "--json"][..], &common].concat());
    let limits: Vec<f64> = t["curves"][0]["points"][0]["exceedance"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["limit_mps"].as_f64().unwrap())
        .collect();
    assert_eq!(limits, [2.8, 3.2]);
    assert_eq!(t["limits"]["criterion"]["limit_mps"], 3.2);
    let text = String::from_utf8(stdout_of(
        &[&["study", "temperature"][..], &common].concat(),
    ))
    .unwrap();
    assert!(
        text.contains("P(Vi>2.8) %") && text.contains("P(Vi>3.2) %"),
        "{text}"
    );
    assert!(!text.contains("P(Vi>3.5)"), "{text}");

    let s = json_of(&[&["study", "sensitivity", "--json"][..], &common].concat());
    assert_eq!(s["tail_limit_mps"], 3.2);
    // The tail fraction is that of the new limit: more cases exceed 3.2 than 3.5 m/s.
    let at_35 = json_of(&["study", "sensitivity", "--json", "--cases", "4000"]);
    assert!(s["tail_fraction"].as_f64().unwrap() > at_35["tail_fraction"].as_f64().unwrap());
}

#[test]
fn figures_are_written_as_png_or_svg() {
    let dir = tempfile::tempdir().unwrap();
    let png = dir.path().join("h.png");
    let svg = dir.path().join("t.svg");
    stdout_of(&[
        "study",
        "histogram",
        "--cases",
        "3000",
        "--plot",
        png.to_str().unwrap(),
    ]);
    stdout_of(&[
        "study",
        "temperature",
        "--cases",
        "2000",
        "--temperature",
        "233,311",
        "--plot",
        svg.to_str().unwrap(),
    ]);
    assert!(std::fs::read(&png).unwrap().starts_with(b"\x89PNG"));
    let text = std::fs::read_to_string(&svg).unwrap();
    assert!(text.contains("<svg") && text.contains("DejaVu Sans"));
}

#[test]
fn csv_has_the_table_header() {
    let out = stdout_of(&[
        "study",
        "vary",
        "--set-range",
        "M.sd_scale=1:1.5:2",
        "--cases",
        "2000",
        "--csv",
    ]);
    let text = String::from_utf8(out).unwrap();
    let header = text.lines().next().unwrap();
    assert!(
        header.starts_with("curve,M.sd_scale,temperature_k,cases,mean_mps,mean_se_mps,"),
        "{header}"
    );
    assert_eq!(text.lines().count(), 1 + 2 * 2);
}

/// The CSV of `args` as header and rows (the csv crate reads the quoting).
fn csv_of(args: &[&str]) -> (Vec<String>, Vec<Vec<String>>) {
    let out = stdout_of(&[args, &["--csv"]].concat());
    let mut r = csv::Reader::from_reader(out.as_slice());
    let header = r.headers().unwrap().iter().map(String::from).collect();
    let rows = r
        .records()
        .map(|rec| rec.unwrap().iter().map(String::from).collect())
        .collect();
    (header, rows)
}

#[test]
fn study_csvs_hold_one_number_a_column_under_unit_headers() {
    // Words only in the naming columns; every other cell is one number (or empty for
    // an undefined value), so a spreadsheet can plot any column.
    let labels = ["curve", "variable", "symbol", "quantity", "unit"];
    for args in [
        &[
            "study",
            "temperature",
            "--cases",
            "2000",
            "--temperature",
            "233,311",
        ][..],
        &[
            "study",
            "min-mass",
            "--cases",
            "2000",
            "--temperature",
            "311",
        ],
        &[
            "study",
            "min-mass",
            "--honest",
            "--cases",
            "500",
            "--temperature",
            "311",
            "--system",
            "VI",
        ],
        &[
            "study",
            "vary",
            "--set-range",
            "L.sd_scale=1:2:3",
            "--cases",
            "2000",
        ],
        &[
            "study",
            "sensitivity",
            "--cases",
            "1000",
            "--bootstrap",
            "10",
        ],
        &["study", "histogram", "--cases", "2000"],
    ] {
        let (header, rows) = csv_of(args);
        assert!(!rows.is_empty(), "{args:?}");
        for h in &header {
            assert!(
                h.chars()
                    .all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || "_.".contains(c))
                    || h.contains(".sd_scale"),
                "{args:?}: header {h:?}"
            );
        }
        for row in &rows {
            assert_eq!(row.len(), header.len(), "{args:?}");
            for (h, cell) in header.iter().zip(row) {
                if labels.contains(&h.as_str()) {
                    continue;
                }
                assert!(
                    cell.is_empty() || cell.parse::<f64>().is_ok_and(f64::is_finite),
                    "{args:?}: {h} = {cell:?} is not one number"
                );
            }
        }
    }
    let (header, _) = csv_of(&[
        "study",
        "temperature",
        "--cases",
        "2000",
        "--temperature",
        "233",
    ]);
    for h in [
        "temperature_k",
        "mean_mps",
        "mean_se_mps",
        "p97_5_mps",
        "p_vi_gt_3.5_pct",
        "p_vi_gt_3.5_lo_pct",
        "p_vi_gt_3.5_hi_pct",
    ] {
        assert!(header.iter().any(|x| x == h), "{h} in {header:?}");
    }
    let (header, _) = csv_of(&[
        "study",
        "sensitivity",
        "--cases",
        "1000",
        "--bootstrap",
        "10",
    ]);
    for h in [
        "rho",
        "rho_lo",
        "rho_hi",
        "st",
        "tail_st_hi",
        "p_vi_gt_3.5_q5_pct",
    ] {
        assert!(header.iter().any(|x| x == h), "{h} in {header:?}");
    }
}

#[test]
fn the_sensitivity_figure_names_its_scenario_and_temperature() {
    let dir = tempfile::tempdir().unwrap();
    for (who, args) in [
        ("row 5 (", &["--row", "5"][..]),
        ("system II", &["--system", "II"]),
    ] {
        let svg = dir.path().join("s.svg");
        let text = String::from_utf8(stdout_of(
            &[
                &[
                    "study",
                    "sensitivity",
                    "--cases",
                    "1000",
                    "--bootstrap",
                    "10",
                ][..],
                args,
                &["--temperature", "260", "--plot", svg.to_str().unwrap()],
            ]
            .concat(),
        ))
        .unwrap();
        assert!(
            text.starts_with(&format!("study sensitivity of {who}")),
            "{text}"
        );
        let svg = std::fs::read_to_string(&svg).unwrap();
        for title in [
            "Sobol indices of Vi — ",
            "Tail: indices of",
            "Spearman rank correlation",
        ] {
            let line = svg
                .lines()
                .find(|l| l.starts_with(title))
                .unwrap_or_else(|| panic!("no title {title}"));
            assert!(line.contains(who) && line.contains("at 260 K"), "{line}");
        }
    }
}

#[test]
fn several_chart_rows_give_one_curve_each() {
    let v = json_of(&[
        "study",
        "temperature",
        "--row",
        "5,32",
        "--temperature",
        "233",
        "--cases",
        "2000",
        "--json",
    ]);
    let labels: Vec<&str> = v["curves"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["label"].as_str().unwrap())
        .collect();
    assert_eq!(labels.len(), 2);
    assert!(
        labels[0].starts_with("row 5 (") && labels[1].starts_with("row 32 ("),
        "{labels:?}"
    );
}

#[test]
fn a_chart_row_can_be_studied() {
    let v = json_of(&[
        "study",
        "histogram",
        "--row",
        "5",
        "--cases",
        "2000",
        "--json",
    ]);
    // M is the true mass the cases land: the row (1,444–1,603 kg) is by measured weight,
    // so the true masses reach past its ends by the scale's error (σ 0.5 % of reading;
    // beyond 5 σ has a chance of 6e-7 a case).
    let m = &v["quantities"][0];
    let sigma = 0.005;
    assert!(
        m["min"].as_f64().unwrap() >= 1444.0 / (1.0 + 5.0 * sigma)
            && m["max"].as_f64().unwrap() <= 1603.0 / (1.0 - 5.0 * sigma),
        "{m}"
    );
}

#[test]
fn bad_study_input_is_one_line_and_exit_code_2() {
    refused(
        &["study", "vary", "--set-range", "M.sd_scale=1:2"],
        &["--set-range"],
    );
    refused(
        &["study", "vary", "--set-range", "Q.sd=1:2:3"],
        &["--set-range"],
    );
    refused(
        &["study", "vary", "--set-range", "L.sd=-1:1:3"],
        &["--set-range"],
    );
    refused(
        &["study", "sensitivity", "--precision", "0.1"],
        &["--precision"],
    );
    refused(
        &["study", "temperature", "--precision", "0"],
        &["--precision"],
    );
    refused(&["study", "temperature", "--plot", "out.txt"], &["--plot"]);
    refused(&["study", "temperature", "--system", "VII"], &["--system"]);
    refused(&["study", "sensitivity", "--system", "I,II"], &["--system"]);
    refused(
        &["study", "histogram", "--temperature", "233,311"],
        &["--temperature"],
    );
    refused(
        &["study", "temperature", "--temperature", "500"],
        &["--temperature"],
    );
    refused(&["study", "temperature", "--row", "999"], &["--row"]);
    refused(&["study", "temperature", "--row", "0"], &["--row"]);
    refused(&["study", "sensitivity", "--row", "3,4"], &["--row"]);
    refused(&["study", "min-mass", "--row", "3"], &["--row"]);
    refused(
        &["study", "min-mass", "--honest", "--min-mass", "1000"],
        &["--min-mass"],
    );
    refused(&["study", "temperature", "--set", "L.sd=-1"], &["--set"]);
    refused(
        &["study", "sensitivity", "--bootstrap", "1"],
        &["--bootstrap"],
    );
}

/// `study --chart FILE --row N` runs the chart's row N with the rig the chart records
/// (here a designed row that is not the solver's row N): the rig it reports is the
/// file's, and its mean impact velocity agrees with the chart's own validation of that
/// row within 5 standard errors of the two independent samples (a chance of 6e-7 of a
/// false alarm), which a different rig need not.
#[test]
fn a_designed_row_is_studied_with_the_rig_its_chart_records() {
    let (data, chart) = designed_chart();
    let d = data.to_str().unwrap();
    let v = read_json(chart);
    let solver = json_of(&["tables", "--json", "--data", d]);
    let rig_keys = [
        "from_kg",
        "to_kg",
        "parachutes",
        "primary",
        "sustainer",
        "probe_length_m",
        "delay_s",
    ];
    let rows = v["rows"].as_array().unwrap();
    // Every solver row of this catalogue fails with the solver's rig, so the design
    // changed some row's rig or range.
    let (i, row) = rows
        .iter()
        .enumerate()
        .find(|(i, r)| {
            let s = &solver["rigging_rows"][*i];
            rig_keys.iter().any(|k| s[*k] != r[*k])
        })
        .expect("a designed row differs from the solver's row of its number");
    let n = (i + 1).to_string();
    // The chart's figures at 233 K are those of the load that decides that
    // temperature: the study runs that load (the measured weight set to it).
    let t = row["temperatures"]
        .as_array()
        .unwrap()
        .iter()
        .find(|t| t["temperature_k"] == 233.0)
        .expect("the chart validates at 233 K");
    let load = t["load_kg"]
        .as_f64()
        .expect("every load judged: the figures name one");
    let (set_min, set_max) = (format!("M.min={load}"), format!("M.max={load}"));
    let args = [
        "study",
        "temperature",
        "--data",
        d,
        "--chart",
        chart.to_str().unwrap(),
        "--row",
        &n,
        "--temperature",
        "233",
        "--cases",
        "20000",
        "--set",
        &set_min,
        "--set",
        &set_max,
    ];
    let s = json_of(&[&args[..], &["--json"]].concat());
    let studied = &s["rows_studied"][0];
    assert_eq!(studied["row"], i + 1);
    for k in rig_keys {
        assert!(
            alike(&studied["rig"][k], &row[k]),
            "{k}: {studied} vs {row}"
        );
    }
    let vi = &t["impact_velocity_mps"];
    let (m_chart, sd, cases) = (
        vi["mean"].as_f64().unwrap(),
        vi["std"].as_f64().unwrap(),
        t["cases"].as_f64().unwrap(),
    );
    let p = &s["curves"][0]["points"][0];
    let (m_study, se_study) = (p["mean"].as_f64().unwrap(), p["mean_se"].as_f64().unwrap());
    let se = (sd * sd / cases + se_study * se_study).sqrt();
    assert!(
        (m_chart - m_study).abs() < 5.0 * se,
        "chart {m_chart} vs study {m_study} (se {se})"
    );
    // The text says which chart and row, number and range.
    let text = String::from_utf8(stdout_of(&args)).unwrap();
    let range = MassRange::row(
        row["from_kg"].as_f64().unwrap(),
        row["to_kg"].as_f64().unwrap(),
    )
    .kg();
    let second = text.lines().nth(1).unwrap_or_default();
    let id = v["chart_id"]
        .as_str()
        .expect("validation.json records the chart's id");
    assert!(
        second.starts_with(&format!(
            "Row {n} of the designed chart {id} (validation.json), {range}, run with its own rig: "
        )),
        "{text}"
    );
    assert!(
        text.contains(&format!("designed row {n} ({range})")),
        "{text}"
    );
}

/// A chart of the solver's rigs read from its file gives each row the rig the solver
/// gives it, so with the same seed a study of its row N is the study of `--row N`: the
/// rig read back from JSON is the solved one to the last digit, or to one unit in the
/// last place, which moves a mean by far less than 1e-9 m/s and an exceedance by at most
/// a case on the limit.
#[test]
fn a_solver_chart_row_studied_from_its_file_is_the_solvers_row() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("chart");
    made(&["chart"], &data, &out);
    let d = data.to_str().unwrap();
    let chart = out.join("validation.json");
    let run = |extra: &[&str]| {
        json_of(
            &[
                &[
                    "study",
                    "temperature",
                    "--data",
                    d,
                    "--row",
                    "2",
                    "--temperature",
                    "233,311",
                    "--cases",
                    "5000",
                    "--json",
                ][..],
                extra,
            ]
            .concat(),
        )
    };
    let (solved, held) = (run(&[]), run(&["--chart", chart.to_str().unwrap()]));
    let points = |v: &Value| v["curves"][0]["points"].as_array().unwrap().clone();
    for (a, b) in points(&solved).iter().zip(points(&held)) {
        let mean = |p: &Value| p["mean"].as_f64().unwrap();
        assert!((mean(a) - mean(&b)).abs() < 1e-9, "{a} vs {b}");
        for (x, y) in a["exceedance"]
            .as_array()
            .unwrap()
            .iter()
            .zip(b["exceedance"].as_array().unwrap())
        {
            let count = |e: &Value| e["count"].as_i64().unwrap();
            assert!((count(x) - count(y)).abs() <= 1, "{x} vs {y}");
        }
    }
    let chart_of = |v: &Value| v["rows_studied"][0]["chart"].as_str().unwrap().to_string();
    assert!(chart_of(&solved).starts_with("the solver's chart from 2,650 kg"));
    let id = read_json(&chart)["chart_id"].clone();
    assert_eq!(
        chart_of(&held),
        format!(
            "the solver's chart {} (validation.json)",
            id.as_str().unwrap()
        )
    );
}

/// Every study that takes `--row` takes it from `--chart`, and says so after its first
/// heading line.
#[test]
fn every_study_that_takes_a_row_takes_it_from_a_chart() {
    let (data, chart) = designed_chart();
    for kind in [
        &["temperature", "--temperature", "233"][..],
        &["sensitivity", "--bootstrap", "10"],
        &[
            "vary",
            "--set-range",
            "M.sd_scale=1:1.5:2",
            "--temperature",
            "233",
        ],
        &["histogram"],
    ] {
        let args = [
            &["study"][..],
            kind,
            &[
                "--data",
                data.to_str().unwrap(),
                "--chart",
                chart.to_str().unwrap(),
                "--row",
                "1",
                "--cases",
                "500",
            ],
        ]
        .concat();
        let text = String::from_utf8(stdout_of(&args)).unwrap();
        assert!(
            text.lines()
                .nth(1)
                .is_some_and(|l| l.starts_with("Row 1 of the designed chart ")),
            "{kind:?}: {text}"
        );
        let v = json_of(&[&args[..], &["--json"]].concat());
        assert_eq!(v["rows_studied"][0]["row"], 1, "{kind:?}");
    }
}

#[test]
fn a_chart_study_refuses_what_lookup_refuses_in_one_line() {
    let (data, chart) = designed_chart();
    let (d, c) = (data.to_str().unwrap(), chart.to_str().unwrap());
    fn with<'a>(extra: &[&'a str]) -> Vec<&'a str> {
        [&["study", "temperature", "--cases", "500"][..], extra].concat()
    }
    refused(&with(&["--data", d, "--chart", c]), &["--row"]);
    refused(
        &with(&[
            "--data",
            d,
            "--chart",
            c,
            "--row",
            "1",
            "--min-mass",
            "2700",
        ]),
        &["--chart", "--min-mass"],
    );
    // Made from the small catalogue, not the embedded data.
    refused(
        &with(&["--chart", c, "--row", "1"]),
        &[&format!("--chart {c}"), "made from other data"],
    );
    refused(
        &with(&["--data", d, "--chart", c, "--row", "99"]),
        &["--row 99", "rows 1 to"],
    );
    // A chart CSV holds each rig in words only.
    let csv = chart.with_file_name("rigging-chart.csv");
    refused(
        &with(&["--data", d, "--chart", csv.to_str().unwrap(), "--row", "1"]),
        &["--chart", "validation.json"],
    );
    let missing = chart.with_file_name("no-such.json");
    refused(
        &with(&[
            "--data",
            d,
            "--chart",
            missing.to_str().unwrap(),
            "--row",
            "1",
        ]),
        &["--chart"],
    );
}

/// A figure never lands on a chart set's vouched file, its manifest, a special file or
/// inside `--data`: refused at once (exit 2), before any Monte Carlo, naming `--plot`.
#[test]
fn a_plot_onto_a_fifo_a_manifest_or_the_data_is_refused_at_once() {
    let tmp = tempfile::tempdir().unwrap();
    let fifo = tmp.path().join("fig.png");
    let made = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .unwrap();
    assert!(made.success());
    let f = fifo.to_str().unwrap();
    // At once, with the file system's code (3), as a directory in the way.
    let o = retrorig()
        .args(["study", "temperature", "--plot", f])
        .timeout(std::time::Duration::from_secs(60))
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert!(
        err.contains("--plot") && err.contains("not a regular file"),
        "{err}"
    );
    assert!(o.stdout.is_empty(), "{err}");
    let data = small_data(tmp.path(), |_| {});
    let inside = data.join("fig.svg");
    let d = data.to_str().unwrap();
    refused(
        &[
            "study",
            "temperature",
            "--data",
            d,
            "--plot",
            inside.to_str().unwrap(),
        ],
        &["--plot", "--data", "an input"],
    );
    let set = tmp.path().join("set");
    retrorig::io::publish_set(&set, &[("fig.svg", b"<svg/>")], &[]).unwrap();
    let vouched = set.join("fig.svg");
    refused(
        &["study", "temperature", "--plot", vouched.to_str().unwrap()],
        &["--plot", "vouches for"],
    );
    assert_eq!(std::fs::read(&vouched).unwrap(), b"<svg/>");
}
