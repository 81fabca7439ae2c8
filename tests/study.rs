//! `retrorig study` as a user drives it: the numbers agree with `simulate`, are
//! reproducible by seed, precision is reached, figures are written, and bad input is
//! one line with exit code 2.

use serde_json::Value;

mod common;
use common::{json_of, refused, stdout_of};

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
