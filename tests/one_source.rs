//! Each design setting has one source: the probe length and the delay in system.json,
//! the burn times in the motor catalogues. Every command follows that source, and a
//! variables.json that states one of them as well is refused.

use std::path::{Path, PathBuf};

mod common;
use common::{json_of, retrorig, stdout_of, DATA_FILES as FILES};

/// A copy of `data/` in `dir` with `file`'s text replaced from `from` to `to` (once).
fn data_with(dir: &Path, file: &str, from: &str, to: &str) -> PathBuf {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    let data = dir.join("data");
    std::fs::create_dir_all(&data).expect("data dir");
    for f in FILES {
        std::fs::copy(root.join(f), data.join(f)).expect("copy data file");
    }
    let text = std::fs::read_to_string(data.join(file)).expect("read");
    assert!(text.contains(from), "{file} holds {from}");
    std::fs::write(data.join(file), text.replacen(from, to, 1)).expect("write");
    data
}

#[test]
fn the_probe_length_of_system_json_is_the_one_every_command_uses() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = data_with(
        tmp.path(),
        "system.json",
        "\"probe_length_m\": 3.42",
        "\"probe_length_m\": 3.60",
    );
    let dir = data.to_str().expect("utf-8 path");
    // No swing and no slope: the probe touches at H0 = L exactly.
    let case = json_of(&[
        "case",
        "--data",
        dir,
        "--slope-deg",
        "0",
        "--swing-deg",
        "0",
        "--json",
    ]);
    assert_eq!(case["h0_m"], 3.6);
    assert_eq!(case["inputs"]["probe_length_m"], 3.6);
    let tables = json_of(&["tables", "--data", dir, "--json"]);
    let rows = tables["rigging_rows"].as_array().expect("rows");
    assert!(!rows.is_empty());
    assert!(rows.iter().all(|r| r["probe_length_m"] == 3.6));
    // The aggregate Monte Carlo samples L about 3.60 m: the same bytes as the embedded
    // data with the mean moved to 3.60 on the command line, and not the default's.
    let run = |extra: &[&str]| {
        let mut args = vec![
            "simulate",
            "--cases",
            "20000",
            "--temperature",
            "311",
            "--json",
        ];
        args.extend_from_slice(extra);
        stdout_of(&args)
    };
    let from_data = run(&["--data", dir]);
    assert_eq!(from_data, run(&["--set", "L.mean=3.6"]));
    assert_ne!(from_data, run(&[]));
}

#[test]
fn the_sustainer_burn_time_of_the_motor_catalogue_is_the_one_case_and_tune_use() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let motors =
        "name,thrust_kn,burn_time_s,thrust_sigma_frac\nS-3.6,3.6,1.1,0.018\nS-20,20,1.1,0.018\n";
    let data = data_with(
        tmp.path(),
        "sustainer-motors.csv",
        motors,
        "name,thrust_kn,burn_time_s,thrust_sigma_frac\nS-3.6,3.6,1.3,0.018\nS-20,20,1.3,0.018\n",
    );
    let dir = data.to_str().expect("utf-8 path");
    let case = json_of(&["case", "--data", dir, "--json"]);
    assert_eq!(case["inputs"]["sustainer_burn_time_s"], 1.3);
    let tables = json_of(&["tables", "--data", dir, "--json"]);
    let rows = tables["rigging_rows"].as_array().expect("rows");
    assert!(rows
        .iter()
        .all(|r| (r["sustainer"]["burn_time_s"].as_f64().expect("burn") - 1.3).abs() < 1e-12));
    let tune =
        String::from_utf8(stdout_of(&["tune", "--data", dir, "--cases", "4000"])).expect("utf-8");
    let line = tune
        .lines()
        .find(|l| l.trim_start().starts_with("sustainer_burn_time_s"))
        .unwrap_or_else(|| panic!("no sustainer line in {tune}"));
    // Tuning starts from the catalogue's value (the steps before it leave tsn alone).
    assert!(line.contains("(data  1.3000)"), "{line}");
}

#[test]
fn motors_of_one_kind_that_disagree_give_the_aggregate_case_their_thrust_weighted_mean() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let data = data_with(
        tmp.path(),
        "primary-motors.csv",
        "P-10,10,0.26,0.018",
        "P-10,10,0.44,0.018",
    );
    let dir = data.to_str().expect("utf-8 path");
    let case = json_of(&["case", "--data", dir, "--json"]);
    // (10·0.44 + 50·0.26 + 100·0.26 + 200·0.26) / 360 = 0.265 s.
    let tpn = case["inputs"]["primary_burn_time_s"].as_f64().expect("tpn");
    assert!((tpn - 0.265).abs() < 1e-12, "{tpn}");
}

#[test]
fn a_variables_file_stating_a_design_setting_is_refused_naming_its_source() {
    for (key, from, source) in [
        (
            "probe_length_m",
            "\"probe_length_m\":          { \"dist\": \"normal\", \"sd\": 0.029",
            "the probe length is `probe_length_m` in system.json",
        ),
        (
            "delay_s",
            "\"delay_s\":                 { \"dist\": \"normal\", \"sd\": 0.008",
            "the delay is `delay_s` in system.json",
        ),
        (
            "sustainer_burn_time_s",
            "\"sustainer_burn_time_s\":   { \"dist\": \"normal\", \"sd_rel\": 0.018",
            "the sustainer burn time is `burn_time_s` in sustainer-motors.csv",
        ),
    ] {
        let tmp = tempfile::tempdir().expect("temp dir");
        let to = from.replacen("\"normal\",", "\"normal\", \"mean\": 1.5,", 1);
        let data = data_with(tmp.path(), "variables.json", from, &to);
        let text = std::fs::read_to_string(data.join("variables.json")).expect("read");
        let line = text[..text.find(&to).expect("edited")]
            .matches('\n')
            .count()
            + 1;
        for command in ["case", "simulate", "tables"] {
            let out = retrorig()
                .args([command, "--data", data.to_str().expect("utf-8 path")])
                .output()
                .expect("run");
            assert_eq!(out.status.code(), Some(2), "{command} {key}");
            let err = String::from_utf8_lossy(&out.stderr);
            assert_eq!(err.trim_end().lines().count(), 1, "one line: {err}");
            assert!(
                err.contains(&format!(
                    "variables.json:{line}: variables.{key}.mean: {source}"
                )),
                "{command}: {err}"
            );
            assert!(out.stdout.is_empty(), "{command} wrote to stdout");
        }
    }
}
