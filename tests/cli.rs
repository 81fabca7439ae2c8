//! The binary as a user drives it: outputs, reproducibility, and one-line errors with
//! exit code 2 for bad input and 3 for a file the system would not write.

use serde_json::Value;

mod common;
use common::{json_of, refused, retrorig};

#[test]
fn bad_input_is_one_line_and_exit_code_2() {
    refused(&["simulate", "--system", "VII"], &["--system"]);
    refused(&["simulate", "--cases", "0"], &["--cases"]);
    refused(&["simulate", "--cases", "-5"], &["--cases"]);
    refused(&["simulate", "--cases", "many"], &["--cases"]);
    refused(&["simulate", "--temperature", "500"], &["--temperature"]);
    refused(&["simulate", "--temperature", "100"], &["150–400 K"]);
    refused(
        &["simulate", "--set", "L.sd=-1"],
        &["sd must not be negative"],
    );
    refused(&["simulate", "--set", "Q.sd=1"], &["unknown variable"]);
    refused(&["simulate", "--bogus"], &["--bogus"]);
    // A mistyped subcommand or flag is told the one it is near.
    refused(
        &["desing"],
        &["'desing'", "similar subcommand exists: 'design'"],
    );
    refused(
        &["design", "--date"],
        &["'--date'", "similar argument exists: '--data'"],
    );
    refused(&["case", "--mass-kg", "-3"], &["--mass-kg"]);
    refused(&["lookup", "6600", "stone"], &["900–25,000 kg"]);
    refused(&["lookup", "-6600", "lb"], &["lookup"]);
    refused(&["lookup", "99999", "kg"], &["lb"]);
    refused(&["tables", "--min-mass", "30000"], &["--min-mass"]);
    refused(&["bench", "--verdicts", "--seeds", "0"], &["--seeds"]);
    refused(
        &["bench", "--verdicts", "--max-cases", "0"],
        &["--max-cases"],
    );
    // Bad data is refused before anything is written.
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("never");
    refused(
        &[
            "chart",
            "--data",
            "/nonexistent-dir",
            "--out",
            out.to_str().unwrap(),
        ],
        &["/nonexistent-dir"],
    );
    assert!(!out.exists(), "chart wrote {}", out.display());
}

/// The command fails with exit code 3 (I/O) and one stderr line holding `needle`.
fn io_failure(o: &std::process::Output, needle: &str) {
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(err.contains(needle), "{err}");
}

#[test]
fn a_file_the_system_will_not_write_is_one_line_and_exit_code_3() {
    // A directory where the figure goes.
    let tmp = tempfile::tempdir().unwrap();
    let fig = tmp.path().join("fig.png");
    std::fs::create_dir(&fig).unwrap();
    let o = retrorig()
        .args(["study", "histogram", "--cases", "2000", "--plot"])
        .arg(&fig)
        .output()
        .unwrap();
    io_failure(&o, &fig.display().to_string());
    // stdout on a full device.
    #[cfg(target_os = "linux")]
    {
        let full = std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .unwrap();
        let o = std::process::Command::new(env!("CARGO_BIN_EXE_retrorig"))
            .args(["tables", "--csv"])
            .stdout(full)
            .stderr(std::process::Stdio::piped())
            .output()
            .unwrap();
        io_failure(&o, "could not write CSV");
    }
}

#[test]
fn simulate_json_has_the_documented_shape() {
    let v = json_of(&[
        "simulate",
        "--system",
        "II",
        "--cases",
        "20000",
        "--temperature",
        "233,311",
        "--json",
    ]);
    assert_eq!(v["mode"], "aggregate");
    assert_eq!(v["system"], "II");
    assert_eq!(v["min_mass_kg"], 1364.0);
    let runs = v["runs"].as_array().unwrap();
    assert_eq!(runs.len(), 2);
    for r in runs {
        for k in [
            "mean",
            "std",
            "min",
            "max",
            "p2_5",
            "p50",
            "p97_5",
            "p99",
            "skewness",
            "excess_kurtosis",
        ] {
            assert!(r["impact_velocity_mps"][k].is_number(), "{k}");
        }
        assert_eq!(r["exceedance"][1]["limit_mps"], 3.5);
        let reg = &r["regimes"];
        let total: u64 = [
            "sustainer",
            "delay",
            "primary_burn",
            "after_sustainer_burnout",
            "before_ignition",
        ]
        .iter()
        .map(|k| reg[k].as_u64().unwrap())
        .sum();
        assert_eq!(total, 20000);
        assert!(r["time_to_impact_s"]["p99"].is_number());
    }
}

#[test]
fn same_seed_same_bytes_whatever_the_thread_count() {
    let run = |threads: &str, sampling: &str| {
        retrorig()
            .args([
                "simulate",
                "--cases",
                "40000",
                "--seed",
                "5",
                "--threads",
                threads,
                "--sampling",
                sampling,
                "--json",
            ])
            .output()
            .unwrap()
            .stdout
    };
    for sampling in ["random", "lhs"] {
        assert_eq!(run("1", sampling), run("2", sampling), "{sampling}");
        assert_eq!(run("2", sampling), run("5", sampling), "{sampling}");
    }
}

#[test]
fn two_seeds_agree_within_their_confidence_intervals() {
    // System II, 100000 cases: the two runs are independent estimates of the same
    // fractions, so each estimate must lie inside the other's 95 % interval widened to
    // the interval of a difference (√2 × the half-width, about 99.5 % two-sided per
    // comparison for 8 comparisons).
    let a = json_of(&["simulate", "--system", "II", "--seed", "1", "--json"]);
    let b = json_of(&["simulate", "--system", "II", "--seed", "2", "--json"]);
    for (ra, rb) in a["runs"]
        .as_array()
        .unwrap()
        .iter()
        .zip(b["runs"].as_array().unwrap())
    {
        for (ea, eb) in ra["exceedance"]
            .as_array()
            .unwrap()
            .iter()
            .zip(rb["exceedance"].as_array().unwrap())
        {
            let (fa, fb) = (
                ea["fraction"].as_f64().unwrap(),
                eb["fraction"].as_f64().unwrap(),
            );
            let half =
                |e: &Value| (e["ci95"][1].as_f64().unwrap() - e["ci95"][0].as_f64().unwrap()) / 2.0;
            let tol = 2f64.sqrt() * half(ea).max(half(eb)) * 1.5;
            assert!(
                (fa - fb).abs() <= tol,
                "{} K, limit {}: {fa} vs {fb} (tol {tol})",
                ra["temperature_k"],
                ea["limit_mps"]
            );
        }
        // Means: standard error σ/√n each; 4.5 standard errors of the difference.
        let (ma, mb) = (
            ra["impact_velocity_mps"]["mean"].as_f64().unwrap(),
            rb["impact_velocity_mps"]["mean"].as_f64().unwrap(),
        );
        let sd = ra["impact_velocity_mps"]["std"].as_f64().unwrap();
        assert!(
            (ma - mb).abs() <= 4.5 * sd * (2.0f64 / 100_000.0).sqrt(),
            "{ma} vs {mb}"
        );
    }
}

#[test]
fn case_prints_the_nine_dependent_variables_and_the_regime() {
    let v = json_of(&["case", "--json"]);
    for k in [
        "h0_m", "h1_m", "h2_m", "h3_m", "v0_mps", "v2_mps", "v3_mps", "ti_s", "vi_mps",
    ] {
        assert!(v[k].is_number(), "{k}");
    }
    assert_eq!(v["regime"], "sustainer");
    // The mean case: H0 = L exactly with no swing and no slope.
    assert_eq!(v["h0_m"], 3.42);
    let climbing = json_of(&[
        "case",
        "--primary-tmr-g",
        "9",
        "--temperature",
        "233",
        "--json",
    ]);
    assert_eq!(climbing["climbing"], true);
}

#[test]
fn tables_and_lookup_answer_from_the_embedded_data() {
    let t = json_of(&["tables", "--json"]);
    assert_eq!(t["primary_classes"][0]["thrust_kn"], 60.0);
    assert!(t["rigging_rows"].as_array().unwrap().len() > 60);
    // lookup answers from a chart of the same data: the solver's, made here.
    let tmp = tempfile::tempdir().unwrap();
    let made = retrorig()
        .args(["chart", "--quiet", "--out"])
        .arg(tmp.path())
        .output()
        .unwrap();
    assert!(
        made.status.success(),
        "{}",
        String::from_utf8_lossy(&made.stderr)
    );
    let chart = tmp.path().join("validation.json");
    let o = retrorig()
        .args(["lookup", "6600", "lb", "--json", "--chart"])
        .arg(&chart)
        .output()
        .unwrap();
    let l: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let kg = l["load"]["kg"].as_f64().unwrap();
    // 6,600 lb is 2,993.7 kg to the 0.1 kg the answer is given to.
    assert_eq!(kg, 2993.7);
    let row = &l["row"];
    assert!(row["from_kg"].as_f64().unwrap() <= kg && kg < row["to_kg"].as_f64().unwrap());
    assert_eq!(l["chart"]["kind"], "solver");
    // The solver's row for 6,600 lb rigs four 9.8 m canopies (the report's example):
    // a rig to fit where the chart passes it, else only the engineering fields'.
    let pass = l["verdict"] == "pass";
    let rig = if pass {
        &l["rig"]
    } else {
        assert!(l.get("rig").is_none(), "{l}");
        &l["engineering"]["rig_tried"]
    };
    assert_eq!(rig["parachutes"], "4 × 9.8 m");
    assert_eq!(l["instruction"], if pass { "RIG" } else { "DO NOT RIG" });
    assert_eq!(o.status.code(), Some(if pass { 0 } else { 1 }));
    let text = retrorig()
        .args(["lookup", "6600lb", "--chart"])
        .arg(&chart)
        .output()
        .unwrap();
    let s = String::from_utf8_lossy(&text.stdout);
    assert!(s.starts_with("Load 2,993.7 kg (6,600 lb): "), "{s}");
    assert!(
        s.contains(if pass {
            "Verdict:     PASS"
        } else {
            "DO NOT RIG:"
        }),
        "{s}"
    );
}

#[test]
fn tune_reports_each_calibration_and_its_criterion() {
    let v = json_of(&["tune", "--cases", "20000", "--json"]);
    let c = v["calibrations"].as_array().unwrap();
    let names: Vec<&str> = c.iter().map(|x| x["variable"].as_str().unwrap()).collect();
    assert_eq!(
        names,
        [
            "probe_length_m",
            "primary_burn_time_s",
            "probe_length_m",
            "delay_s",
            "sustainer_burn_time_s"
        ]
    );
    for x in c {
        let v = x["value"].as_f64().unwrap();
        assert!(v.is_finite() && v > 0.0, "{x}");
        assert!(!x["criterion"].as_str().unwrap().is_empty());
    }
}

#[test]
fn a_reader_that_stops_early_ends_the_output_quietly() {
    // `retrorig tables --json | head -1`: the reader closes the pipe after one line;
    // the tool must stop without a panic message (it used to die with "failed
    // printing to stdout: Broken pipe", exit 101).
    use std::io::{BufRead, BufReader};
    use std::process::{Command as Std, Stdio};
    let mut child = Std::new(assert_cmd::cargo::cargo_bin("retrorig"))
        .args(["tables", "--json"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("starts");
    let mut first = String::new();
    {
        let stdout = child.stdout.take().expect("stdout");
        BufReader::new(stdout)
            .read_line(&mut first)
            .expect("one line");
    } // the read end is closed here
    let out = child.wait_with_output().expect("ends");
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!first.is_empty());
    assert!(!stderr.contains("panicked"), "{stderr}");
    assert_ne!(out.status.code(), Some(101), "{stderr}");
}

/// The `--help` text of `args` (a subcommand path).
fn help_of(args: &[&str]) -> String {
    let out = retrorig().args(args).arg("--help").output().expect("runs");
    assert!(out.status.success(), "{args:?}");
    String::from_utf8(out.stdout).expect("utf-8")
}

const EVERY_COMMAND: [&[&str]; 14] = [
    &["simulate"],
    &["case"],
    &["tune"],
    &["bench"],
    &["tables"],
    &["lookup"],
    &["chart"],
    &["design"],
    &["study", "temperature"],
    &["study", "min-mass"],
    &["study", "sensitivity"],
    &["study", "vary"],
    &["study", "histogram"],
    &["study"],
];

#[test]
fn help_shows_defaults_as_the_flags_take_them() {
    for args in EVERY_COMMAND {
        let help = help_of(args);
        for d in help.split("[default: ").skip(1) {
            let value = &d[..d.find(']').expect("closed")];
            assert!(
                !value.contains(' '),
                "{args:?}: default `{value}` is not how the flag is written"
            );
        }
    }
    let simulate = help_of(&["simulate"]);
    assert!(
        simulate.contains("[default: 233,260,288,311]"),
        "{simulate}"
    );
    assert!(simulate.contains("[default: 3.0,3.5]"), "{simulate}");
    assert!(help_of(&["tune"]).contains("[default: 233,311]"));
    assert!(help_of(&["study", "temperature"]).contains("[default: 233,246,259,272,285,298,311]"));
    assert!(help_of(&["study", "vary"]).contains("[default: 233,311]"));
    assert!(help_of(&["study", "histogram"]).contains("[default: 288]"));
    // Every shown default runs: the lists parse as given.
    let v = json_of(&["simulate", "--cases", "2000", "--json"]);
    assert_eq!(v["runs"].as_array().unwrap().len(), 4);
    assert_eq!(v["runs"][0]["exceedance"][1]["limit_mps"], 3.5);
}

#[test]
fn placeholders_name_a_unit_or_a_kind_of_value() {
    // One style: the unit of a number (KG, K, M/S, S, G, …), N for a whole number, or
    // the kind of thing (DIR, FILE, NAME, CHOICE, a pattern) — never the flag's name.
    const ALLOWED: [&str; 20] = [
        "N",
        "KG",
        "K",
        "M/S",
        "S",
        "G",
        "M",
        "M2",
        "KPA",
        "DEG",
        "FACTOR",
        "PP",
        "DIR",
        "FILE",
        "NAME",
        "CHOICE",
        "WEIGHT",
        "UNIT",
        "VAR.FIELD=VALUE",
        "VAR.FIELD=FROM:TO:STEPS",
    ];
    for args in EVERY_COMMAND {
        let help = help_of(args);
        for line in help.lines().filter(|l| l.trim_start().starts_with('-')) {
            for part in line.split('<').skip(1) {
                let name = &part[..part.find('>').expect("closed")];
                assert!(
                    ALLOWED.contains(&name),
                    "{args:?}: placeholder <{name}> in {line:?}"
                );
            }
        }
    }
}

#[test]
fn precision_is_listed_only_by_the_studies_that_take_it() {
    for study in ["temperature", "min-mass", "vary"] {
        let help = help_of(&["study", study]);
        assert!(help.contains("--precision <PP>"), "{study}");
        assert!(help.contains("--max-cases <N>"), "{study}");
    }
    for study in ["sensitivity", "histogram"] {
        let help = help_of(&["study", study]);
        assert!(!help.contains("--precision"), "{study}: {help}");
        assert!(!help.contains("--max-cases"), "{study}: {help}");
    }
    // min-mass runs systems (or every row of each chart with --honest), never --row.
    let mm = help_of(&["study", "min-mass"]);
    assert!(!mm.contains("--row") && !mm.contains("--min-mass"), "{mm}");
    refused(
        &["study", "histogram", "--precision", "1"],
        &["--precision"],
    );
}

#[test]
fn tune_takes_the_envelope_as_temperature_like_every_command() {
    let help = help_of(&["tune"]);
    assert!(help.contains("--temperature <K>"), "{help}");
    assert!(
        !help.contains("--cold") && !help.contains("--hot"),
        "{help}"
    );
    refused(&["tune", "--temperature", "311,233"], &["--temperature"]);
    refused(&["tune", "--temperature", "233"], &["--temperature"]);
    refused(
        &["tune", "--temperature", "233,260,311"],
        &["--temperature"],
    );
    refused(&["tune", "--temperature", "100,311"], &["--temperature"]);
    refused(&["tune", "--cold", "233"], &["--cold"]);
    let v = json_of(&[
        "tune",
        "--temperature",
        "240,300",
        "--cases",
        "4000",
        "--json",
    ]);
    let criteria: Vec<&str> = v["calibrations"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c["criterion"].as_str().unwrap())
        .collect();
    assert!(
        criteria.iter().any(|c| c.contains("300 K"))
            && criteria.iter().any(|c| c.contains("240 K")),
        "{criteria:?}"
    );
}

#[test]
fn quiet_hides_progress_and_the_files_written_but_not_the_result() {
    let tmp = tempfile::tempdir().unwrap();
    let run = |quiet: bool| {
        let out_dir = tmp.path().join(if quiet { "quiet" } else { "loud" });
        let mut args = vec![
            "chart".to_string(),
            "--cases".into(),
            "300".into(),
            "--max-cases".into(),
            "300".into(),
            "--out".into(),
            out_dir.display().to_string(),
        ];
        if quiet {
            args.push("--quiet".into());
        }
        let out = retrorig().args(&args).output().unwrap();
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert!(out_dir.join("rigging-chart.pdf").is_file());
        (
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    };
    let (stdout, stderr) = run(false);
    assert!(
        stdout.contains("wrote ") && stderr.contains("rows 68"),
        "{stdout}{stderr}"
    );
    let (stdout, stderr) = run(true);
    assert!(
        !stdout.contains("wrote "),
        "--quiet listed the files: {stdout}"
    );
    assert!(
        stdout.starts_with("\nRows that do not pass ("),
        "--quiet hides the result: {stdout}"
    );
    assert!(
        stderr.lines().all(|l| l.starts_with("warning: ")),
        "--quiet printed more than warnings: {stderr}"
    );
    // --strict still says why it exits 1.
    let out = retrorig()
        .args([
            "chart",
            "--cases",
            "300",
            "--max-cases",
            "300",
            "--quiet",
            "--strict",
            "--out",
        ])
        .arg(tmp.path().join("strict"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(!String::from_utf8_lossy(&out.stdout).contains("wrote "));
    assert!(
        stderr
            .lines()
            .filter(|l| !l.starts_with("warning: "))
            .count()
            == 1
            && stderr.contains("--strict"),
        "{stderr}"
    );
    // The help says what it hides.
    let help = help_of(&["design"]);
    assert!(
        help.contains("no list of the files written") && help.contains("Still printed"),
        "{help}"
    );
}

/// The judgement counts of the summary lines of `bench --verdicts` output: for each
/// line "  <group>: N judgements; …", (group, N), in order.
fn judgement_counts(out: &str) -> Vec<(String, u64)> {
    out.lines()
        .filter_map(|l| {
            let (group, rest) = l.strip_prefix("  ")?.split_once(": ")?;
            let n = rest.split(" judgements;").next()?;
            Some((group.to_string(), n.parse().ok()?))
        })
        .collect()
}

#[test]
fn bench_verdicts_judges_every_row_and_temperature_on_each_seed_and_sums_them() {
    let out = retrorig()
        .args([
            "bench",
            "--cases",
            "64",
            "--repeat",
            "1",
            "--verdicts",
            "--first-cases",
            "64",
            "--tail-first-cases",
            "64",
            "--max-cases",
            "256",
            "--seed",
            "3",
            "--seeds",
            "2",
        ])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("cap 256 cases, seed 3,"), "{text}");
    assert!(text.contains("cap 256 cases, seed 4,"), "{text}");
    assert!(text.contains("summed over seeds 3–4"), "{text}");
    let counts = judgement_counts(&text);
    // Two seeds of three groups, then the three sums.
    assert_eq!(counts.len(), 9, "{text}");
    // The default chart: 68 rows × 5 temperatures, each judged once per seed; the
    // groups near the limit and the rest split them.
    for seed in counts.chunks(3).take(2) {
        assert_eq!(seed[2], ("all".to_string(), 340), "{text}");
        assert_eq!(seed[0].1 + seed[1].1, 340, "{text}");
    }
    for g in 0..3 {
        assert_eq!(counts[6 + g].1, counts[g].1 + counts[3 + g].1, "{text}");
    }
    // A single seed lists the judgements near the limit; several do not.
    assert!(!text.contains("p (ref)"), "{text}");
}

/// stdout on a full device: a one-line error and exit 3, never a panic (101); a run
/// that fails on its own (`--strict` after writing its chart) keeps its own code.
#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    // std's Command: stdout redirected to a file the test opens.
    let bin = || std::process::Command::new(env!("CARGO_BIN_EXE_retrorig"));
    let full = || {
        std::fs::OpenOptions::new()
            .write(true)
            .open("/dev/full")
            .expect("/dev/full")
    };
    for args in [
        &["tables"][..],
        &["tables", "--json"],
        &["--help"],
        &["case", "--mass-kg", "3000"],
    ] {
        let o = bin().args(args).stdout(full()).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(3), "{args:?}: {err}");
        assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("could not write to stdout"), "{args:?}: {err}");
    }
    let tmp = tempfile::tempdir().unwrap();
    let o = bin()
        .args(["chart", "--strict", "--cases", "1000", "--out"])
        .arg(tmp.path())
        .stdout(full())
        .output()
        .unwrap();
    // The report's chart fails rows: --strict's 1 stands, and the set is written.
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(tmp.path().join("chart-set.json").is_file());
}

#[test]
fn a_level_schedule_far_from_its_target_is_warned_about_at_its_line() {
    let tmp = tempfile::tempdir().expect("temp dir");
    let coarse = common::small_data(tmp.path(), |s| {
        s["primary"]["levels"] = serde_json::json!({ "schedule": [{ "step_kn": 500 }] });
    });
    let o = retrorig()
        .arg("tables")
        .arg("--data")
        .arg(&coarse)
        .output()
        .expect("run");
    assert!(o.status.success(), "{o:?}");
    let err = String::from_utf8_lossy(&o.stderr);
    let text = std::fs::read_to_string(coarse.join("system.json")).expect("system.json");
    let line = text
        .lines()
        .position(|l| l.contains("\"levels\""))
        .expect("primary's levels")
        + 1;
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(
        err.starts_with(&format!(
            "warning: system.json:{line}: primary.levels: the classes rig "
        )),
        "{err}"
    );
    assert!(err.contains("against the 7 G target"), "{err}");
    // The report's own schedules are within the bound: no warning.
    let plain = retrorig().arg("tables").output().expect("run");
    assert!(plain.status.success());
    assert!(
        plain.stderr.is_empty(),
        "{}",
        String::from_utf8_lossy(&plain.stderr)
    );
}
