//! The field chart: settings a rigger can set, under the data's budget; rows the scale
//! tells apart; one claim for the whole chart; ballast for a row that does not pass;
//! and a designed row held against a simulation written here, outside the validation
//! code, with the weighing error drawn as a rigger meets it.
//!
//! One design of 2,200–3,300 kg (several solver rows, some that no rig passes load by load) is run
//! once through the command line and read by every test.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use rand::{RngExt, SeedableRng};
use rand_distr::{Distribution, Normal};
use rand_xoshiro::Xoshiro256PlusPlus;
use retrorig::model::atmosphere::altitude_factor;
use retrorig::model::descent::{land, Case, Conditions, SlopeForm, TemperatureModel};
use serde_json::Value;

mod common;
use common::DATA_FILES;

struct Run {
    _tmp: tempfile::TempDir,
    data: PathBuf,
    out: PathBuf,
    system: Value,
    design: Value,
    validation: Value,
}

/// The data (2,200–3,300 kg) and its design, made once.
fn run() -> &'static Run {
    static RUN: OnceLock<Run> = OnceLock::new();
    RUN.get_or_init(|| {
        let tmp = tempfile::tempdir().expect("temp dir");
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
        let data = tmp.path().join("data");
        std::fs::create_dir_all(&data).expect("data dir");
        for f in DATA_FILES {
            std::fs::copy(root.join(f), data.join(f)).expect("copy");
        }
        let mut sys: Value =
            serde_json::from_str(&std::fs::read_to_string(data.join("system.json")).unwrap())
                .unwrap();
        sys["min_mass_kg"] = 2200.into();
        sys["max_mass_kg"] = 3300.into();
        sys["aggregate_presets"] = Value::Array(Vec::new());
        std::fs::write(
            data.join("system.json"),
            serde_json::to_string_pretty(&sys).unwrap(),
        )
        .unwrap();
        let out = tmp.path().join("out");
        let o = common::on_data(
            "design",
            &data,
            &out,
            &["--cases", "1024", "--seed", "3", "--quiet"],
        );
        assert!(
            o.status.success(),
            "design: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        let read = |f: &str| -> Value {
            serde_json::from_str(&std::fs::read_to_string(out.join(f)).expect(f)).expect(f)
        };
        Run {
            design: read("design.json"),
            validation: read("validation.json"),
            system: sys,
            _tmp: tmp,
            data,
            out,
        }
    })
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("a number: {v}"))
}

fn sd_rel(r: &Run) -> f64 {
    f(&r.system["environment"]["weighing_sd_rel"])
}

#[test]
fn settings_come_from_the_marks_within_the_budget() {
    let r = run();
    let space = &r.design["space"];
    // The marks and the system's own setting (the one it is issued with).
    let marks = |k: &str| -> Vec<f64> {
        let mut v: Vec<f64> = space[k]["values"]
            .as_array()
            .unwrap()
            .iter()
            .map(f)
            .collect();
        v.push(f(&r.system[k]));
        v
    };
    let budget = |k: &str| space[k]["distinct"].as_u64().unwrap() as usize;
    let settings = &r.design["settings"];
    for (key, set) in [
        ("probe_length_m", "probe_lengths_m"),
        ("delay_s", "delays_s"),
    ] {
        let values: Vec<f64> = settings[set].as_array().unwrap().iter().map(f).collect();
        assert!(
            !values.is_empty() && values.len() <= budget(key),
            "{set}: {values:?}"
        );
        assert!(
            values.iter().all(|v| marks(key).contains(v)),
            "{set}: {values:?}"
        );
        // Every row is rigged with values of the chart's sets.
        for row in r.design["rows"].as_array().unwrap() {
            let v = f(&row["rig"][key]);
            assert!(values.contains(&v), "{key} {v} not in {values:?}");
        }
    }
    let totals = &r.design["totals"];
    assert!(
        totals["distinct_probe_lengths"].as_u64().unwrap() as usize <= budget("probe_length_m")
    );
    assert!(totals["distinct_delays"].as_u64().unwrap() as usize <= budget("delay_s"));
}

#[test]
fn the_trade_off_runs_from_one_setting_to_per_row_and_marks_the_charts_budget() {
    let r = run();
    let steps = r.design["tradeoff"].as_array().expect("tradeoff");
    assert!(steps.len() >= 2, "{steps:?}");
    for (k, s) in steps[..steps.len() - 1].iter().enumerate() {
        let n = (k + 1) as u64;
        assert_eq!(s["probe_lengths"].as_u64(), Some(n), "{s}");
        assert_eq!(s["delays"].as_u64(), Some(n), "{s}");
        assert!(s["probe_lengths_used"].as_u64().unwrap() <= n, "{s}");
        assert!(
            s["settings"]["delays_s"].as_array().unwrap().len() as u64 <= n,
            "{s}"
        );
    }
    let last = steps.last().unwrap();
    assert!(
        last["probe_lengths"].is_null() && last["delays"].is_null(),
        "{last}"
    );
    let chosen: Vec<&Value> = steps.iter().filter(|s| s["chosen"] == true).collect();
    assert_eq!(chosen.len(), 1, "{steps:?}");
    assert_eq!(
        chosen[0]["probe_lengths"],
        r.design["space"]["probe_length_m"]["distinct"]
    );
    // The chart's budget is the chart's sets.
    assert_eq!(chosen[0]["settings"], r.design["settings"]);
    let span = 3300.0 - 2200.0;
    for s in steps {
        let kg = f(&s["kg_not_passing"]);
        assert!((0.0..=span + 1e-6).contains(&kg), "{s}");
        assert!(s["rows_passing"].as_u64() <= s["rows"].as_u64(), "{s}");
    }
    // The PDF's design page prints the table.
    let text = common::pdftotext(&r.out.join("rigging-chart.pdf"));
    let text = text.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        text.contains("Field settings: what each budget passes"),
        "{text}"
    );
    assert!(text.contains("2 probe lengths, 2 delays"), "{text}");
    assert_eq!(text.matches("(this chart)").count(), 1, "{text}");
    for s in steps {
        let line = format!(
            "{} of {} rows pass",
            s["rows_passing"].as_u64().unwrap(),
            s["rows"].as_u64().unwrap()
        );
        assert!(text.contains(&line), "{line} in {text}");
    }
}

#[test]
fn no_row_is_narrower_than_the_scale_tells_apart() {
    let r = run();
    let sigma = sd_rel(r);
    assert!(sigma > 0.0, "the default data weigh with an error");
    let min = f(&r.system["design"]["min_row_kg"]);
    for row in r.design["rows"].as_array().unwrap() {
        let (a, b) = (f(&row["from_kg"]), f(&row["to_kg"]));
        let floor = min.max(2.0 * 1.959964 * sigma * 0.5 * (a + b));
        assert!(
            b - a >= floor - 1e-6,
            "{a}–{b} kg is narrower than {floor} kg"
        );
    }
}

#[test]
fn adjacent_rows_with_the_same_rig_are_merged_unless_merged_they_fail() {
    let r = run();
    let rows = r.design["rows"].as_array().unwrap();
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        let same = a["verdict"] == "pass"
            && b["verdict"] == "pass"
            && [
                "parachutes",
                "primary",
                "sustainer",
                "probe_length_m",
                "delay_s",
            ]
            .iter()
            .all(|k| a["rig"][k] == b["rig"][k]);
        if same {
            let said = a["changes"]
                .as_array()
                .unwrap()
                .iter()
                .any(|c| c.as_str().unwrap_or("").contains("not merged"));
            assert!(
                said,
                "{} and {} share a rig and are apart without a reason",
                a["from_kg"], b["from_kg"]
            );
        }
    }
}

#[test]
fn the_claim_is_one_for_the_whole_chart() {
    let r = run();
    let claim = &r.validation["claim"];
    assert_eq!(claim["family"], "chart", "{claim}");
    let bound = f(&claim["family_wise_bound"]);
    assert!((bound - 0.025).abs() < 1e-9, "{claim}");
    let text = common::pdftotext(&r.out.join("rigging-chart.pdf"));
    let text = text.split_whitespace().collect::<Vec<_>>().join(" ");
    assert!(
        text.contains("The probability that any PASS on this chart is wrong is at most 2.5 %"),
        "{text}"
    );
}

#[test]
fn a_load_on_a_row_that_does_not_pass_is_told_its_ballast() {
    let r = run();
    let rows = r.validation["rows"].as_array().unwrap();
    let sigma = sd_rel(r);
    let Some(i) = (0..rows.len()).find(|&i| {
        rows[i]["verdict"] != "pass" && rows[i + 1..].iter().any(|x| x["verdict"] == "pass")
    }) else {
        panic!("the test range has a row that does not pass below one that does");
    };
    let above = rows[i + 1..]
        .iter()
        .find(|x| x["verdict"] == "pass")
        .unwrap();
    let (from, to) = (f(&rows[i]["from_kg"]), f(&rows[i]["to_kg"]));
    let load = (0.5 * (from + to)).round();
    let o = common::retrorig()
        .args(["lookup", &format!("{load} kg"), "--chart"])
        .arg(r.out.join("validation.json"))
        .arg("--data")
        .arg(&r.data)
        .output()
        .expect("runs");
    assert_eq!(o.status.code(), Some(1), "a row that does not pass exits 1");
    let stdout = String::from_utf8_lossy(&o.stdout);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(stderr.contains("DO NOT RIG"), "{stderr}");
    let (c, d) = (f(&above["from_kg"]), f(&above["to_kg"]));
    // Clear of the passing row's lower boundary by twice the scale's error.
    let target = (c * (1.0 + 2.0 * sigma)).ceil().min((0.5 * (c + d)).max(c));
    let least = (target - load).ceil() as u64;
    let number = above["row"].as_u64().unwrap();
    let expect = format!("add {least}");
    assert!(
        stdout.contains("DO NOT RIG:") && stdout.contains("Instead:"),
        "{stdout}"
    );
    assert!(stdout.contains(&expect), "{expect} in {stdout}");
    assert!(
        stdout.contains(&format!("rig from row {number},")),
        "{stdout}"
    );
    // The chart's reasons for that row say the same.
    let reasons = rows[i]["reasons"].as_array().unwrap();
    assert!(
        reasons.iter().any(|x| x
            .as_str()
            .unwrap()
            .contains(&format!("rig from row {number},"))),
        "{reasons:?}"
    );
}

/// The variables of the default data, read from variables.json here, not through the
/// library's sampling.
struct Spread {
    drag_rel: f64,
    p0: (f64, f64),
    sensor: (f64, f64),
    probe_sd: f64,
    delay_sd: f64,
    burn_rel: (f64, f64),
    tm: TemperatureModel,
}

fn spread(data: &Path) -> Spread {
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(data.join("variables.json")).unwrap())
            .unwrap();
    let x = &v["variables"];
    let ms = |k: &str| (f(&x[k]["mean"]), f(&x[k]["sd"]));
    let drag = ms("drag_area_m2");
    Spread {
        drag_rel: drag.1 / drag.0,
        p0: ms("sea_level_pressure_kpa"),
        sensor: ms("sensor_delay_s"),
        probe_sd: f(&x["probe_length_m"]["sd"]),
        delay_sd: f(&x["delay_s"]["sd"]),
        burn_rel: (
            f(&x["primary_burn_time_s"]["sd_rel"]),
            f(&x["sustainer_burn_time_s"]["sd_rel"]),
        ),
        tm: TemperatureModel {
            thrust_per_k: f(&v["temperature_model"]["thrust_per_k"]),
            burn_time_per_k: f(&v["temperature_model"]["burn_time_per_k"]),
        },
    }
}

/// P(Vi > `limit`) of `row` (a validation.json row) at `temperature_k`, simulated here
/// with `n` landings: the load weighed at `load_kg` (or, without one, uniform over the
/// row), its true mass the weight
/// divided by (1 + ε), ε normal(0, σ); the envelope as the chart states it.
fn independent_exceedance(
    r: &Run,
    row: &Value,
    (temperature_k, load_kg): (f64, Option<f64>),
    limit: f64,
    n: u64,
) -> f64 {
    let s = spread(&r.data);
    let env = &r.system["environment"];
    let pair = |k: &str| (f(&env[k][0]), f(&env[k][1]));
    let (alt, wind, slope, swing) = (
        pair("altitude_m"),
        pair("wind_mps"),
        pair("slope_deg"),
        pair("swing_deg"),
    );
    let sigma = sd_rel(r);
    let (from, to) = load_kg.map_or((f(&row["from_kg"]), f(&row["to_kg"])), |kg| (kg, kg));
    let area = f(&row["parachutes"]["drag_area_m2"]);
    let (tp, ts) = (
        f(&row["primary"]["burn_time_s"]),
        f(&row["sustainer"]["burn_time_s"]),
    );
    let (fp, fs) = (
        f(&row["primary"]["thrust_kn"]) * 1e3,
        f(&row["sustainer"]["thrust_kn"]) * 1e3,
    );
    let (sp, ss) = (
        f(&row["primary"]["thrust_sigma_frac"]),
        f(&row["sustainer"]["thrust_sigma_frac"]),
    );
    let (probe, delay) = (f(&row["probe_length_m"]), f(&row["delay_s"]));
    let normal = |m: f64, sd: f64| Normal::new(m, sd).expect("a normal");
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(20261217);
    let cond = Conditions::new(temperature_k, &s.tm, SlopeForm::Corrected);
    let (af_lo, af_hi) = (altitude_factor(alt.1), altitude_factor(alt.0));
    let deg = std::f64::consts::PI / 180.0;
    let mid_sd = |(lo, hi): (f64, f64)| normal(0.5 * (lo + hi), (hi - lo) / 7.0);
    let (slope_d, swing_d) = (mid_sd(slope), mid_sd(swing));
    let eps = normal(0.0, sigma.max(1e-300));
    let z = normal(0.0, 1.0);
    let mut above = 0u64;
    for _ in 0..n {
        let weighed = from + (to - from) * rng.random::<f64>();
        let e = if sigma > 0.0 {
            eps.sample(&mut rng)
        } else {
            0.0
        };
        let mass = weighed / (1.0 + e);
        let case = Case {
            mass_kg: mass,
            p0_kpa: s.p0.0 + s.p0.1 * z.sample(&mut rng),
            drag_area_m2: area * (1.0 + s.drag_rel * z.sample(&mut rng)),
            altitude_factor: af_lo + (af_hi - af_lo) * rng.random::<f64>(),
            horizontal_velocity_mps: wind.0 + (wind.1 - wind.0) * rng.random::<f64>(),
            slope_rad: slope_d.sample(&mut rng) * deg,
            swing_rad: swing_d.sample(&mut rng) * deg,
            probe_length_m: probe + s.probe_sd * z.sample(&mut rng),
            sensor_delay_s: s.sensor.0 + s.sensor.1 * z.sample(&mut rng),
            primary_burn_time_s: tp * (1.0 + s.burn_rel.0 * z.sample(&mut rng)),
            primary_accel_mps2: fp * (1.0 + sp * z.sample(&mut rng)) / mass,
            sustainer_accel_mps2: fs * (1.0 + ss * z.sample(&mut rng)) / mass,
            sustainer_burn_time_s: ts * (1.0 + s.burn_rel.1 * z.sample(&mut rng)),
            delay_s: (delay + s.delay_sd * z.sample(&mut rng)).max(0.0),
        };
        let vi = land(&case, &cond).vi;
        // A NaN counts as above the limit.
        above += u64::from(vi > limit || vi.is_nan());
    }
    above as f64 / n as f64
}

#[test]
fn a_designed_row_holds_against_a_simulation_of_its_weighed_loads_written_here() {
    let r = run();
    let rows = r.validation["rows"].as_array().unwrap();
    // The passing row whose worst upper bound comes nearest the limit: the one a
    // model that forgot the weighing error would most likely get wrong.
    // Each temperature's figures are those of the load that decides it.
    let worst = |row: &Value| -> (f64, Option<f64>, f64, f64) {
        row["temperatures"]
            .as_array()
            .unwrap()
            .iter()
            .map(|t| {
                let j = &t["judgements"][0];
                (
                    f(&t["temperature_k"]),
                    t["load_kg"].as_f64(),
                    f(&j["bounds"][0]),
                    f(&j["bounds"][1]),
                )
            })
            .max_by(|a, b| a.3.total_cmp(&b.3))
            .unwrap()
    };
    let row = rows
        .iter()
        .filter(|x| x["verdict"] == "pass")
        .max_by(|a, b| worst(a).3.total_cmp(&worst(b).3))
        .expect("a passing row");
    let (t, load, lo, hi) = worst(row);
    assert!(
        load.is_some(),
        "every load judged: the figure names its load"
    );
    let limit = f(&r.system["acceptance"]["criteria"][0]["limit_mps"]);
    let max_fraction = f(&r.system["acceptance"]["criteria"][0]["max_fraction"]);
    let n = 200_000;
    let p = independent_exceedance(r, row, (t, load), limit, n);
    // The independent estimate's own error (4 standard errors, and at least one case).
    let slack = 4.0 * (p.max(1.0 / n as f64) * (1.0 - p) / n as f64).sqrt();
    assert!(
        p >= lo - slack && p <= hi + slack,
        "{}–{} kg, load {load:?} at {t} K: independent {p} outside the chart's [{lo}, {hi}]",
        row["from_kg"],
        row["to_kg"]
    );
    assert!(p <= max_fraction + slack, "a PASS row above its limit: {p}");
}

/// `x` with thousands grouped, as the chart prints a whole number: 1,326.
fn grouped(x: u64) -> String {
    let digits = x.to_string();
    let mut out = String::new();
    for (k, c) in digits.chars().enumerate() {
        if k > 0 && (digits.len() - k) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

#[test]
fn a_row_not_to_rig_shows_its_instruction_in_place_of_a_rig_in_every_output() {
    let r = run();
    let rows = r.validation["rows"].as_array().unwrap();
    let pdf = common::pdftotext(&r.out.join("rigging-chart.pdf"));
    let flat = pdf.split_whitespace().collect::<Vec<_>>().join(" ");
    let mut not_rigged = 0;
    for (i, row) in rows.iter().enumerate() {
        let number = row["row"].as_u64().unwrap();
        // The table's line of the row: its number, its pounds and kilograms, then the
        // rig, or DO NOT RIG and the instruction.
        let line = pdf
            .lines()
            .find(|l| {
                let t: Vec<&str> = l.split_whitespace().collect();
                t.len() > 3
                    && t[0] == number.to_string()
                    && t[1].contains('–')
                    && t[2].contains('–')
            })
            .unwrap_or_else(|| panic!("row {number} in the table:\n{pdf}"));
        let after: Vec<&str> = line.split_whitespace().skip(3).collect();
        let chutes = format!(
            "{} × {} m",
            row["parachutes"]["count"], row["parachutes"]["diameter_m"]
        );
        if row["verdict"] == "pass" {
            assert!(line.contains(&chutes), "row {number}: {line}");
            continue;
        }
        not_rigged += 1;
        assert_eq!(after[..3], ["DO", "NOT", "RIG"], "row {number}: {line}");
        assert!(!line.contains(&chutes), "row {number} shows a rig: {line}");
        // lookup --json: no rig, the tried rig only under the engineering fields, and
        // the instruction the chart gives the load.
        let (from, to) = (f(&row["from_kg"]), f(&row["to_kg"]));
        for load in [from.ceil(), (0.5 * (from + to)).round(), to.floor() - 0.5] {
            if load < from {
                continue;
            }
            let o = common::retrorig()
                .args(["lookup", &format!("{load} kg"), "--json", "--chart"])
                .arg(r.out.join("validation.json"))
                .arg("--data")
                .arg(&r.data)
                .output()
                .expect("runs");
            assert_eq!(o.status.code(), Some(1));
            let j: Value = serde_json::from_slice(&o.stdout).expect("json");
            assert!(j.get("rig").is_none(), "row {number}: a rig in {j}");
            assert!(
                j["engineering"]["rig_tried"]["parachutes"].is_string(),
                "{j}"
            );
            let instead = row["instead"].as_str().unwrap();
            match j["action"].as_str().unwrap() {
                "ballast" => {
                    let b = &j["ballast"];
                    let (least, target) = (f(&b["least_kg"]), f(&b["target_kg"]));
                    // The rule the README states: at most a quarter of the load.
                    assert!(least <= 0.25 * load, "{least} kg for {load} kg: {j}");
                    // The same target in the chart's instead, its reason and the PDF.
                    let t = grouped(target as u64);
                    assert!(instead.contains(&format!("ballast to {t}")), "{instead}");
                    let target_row = format!("row {}", b["row"]);
                    assert!(line.contains(&t) && line.contains(&target_row), "{line}");
                    let said = j["instead"].as_str().unwrap();
                    assert!(
                        said.contains(&format!("add {}", grouped(least as u64))),
                        "{said}"
                    );
                    assert!(
                        flat.contains(&format!("ballast the load to {t}")),
                        "the reason: {t}"
                    );
                }
                "refer" => {
                    assert!(j["ballast"].is_null(), "{j}");
                    assert!(
                        instead.contains("refer to the engineering authority"),
                        "{instead}"
                    );
                    // A load the ballast is not proposed for: the row says so.
                    if instead.contains("ballast to") {
                        assert!(instead.contains("for loads of"), "{instead}");
                        assert!(line.contains("from"), "{line}");
                    }
                }
                other => panic!("row {number}: action {other}"),
            }
        }
        let _ = i;
    }
    assert!(not_rigged > 0, "the test range has rows that do not pass");
}
