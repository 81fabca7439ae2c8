//! Bad input of every kind, through the binary: never a panic, never a NaN or an
//! infinity printed as a result; one line naming the flag or `FILE:LINE: FIELD`, what
//! is accepted, exit code 2, nothing written to stdout.

use std::path::{Path, PathBuf};

mod common;
use common::{refused, retrorig, stdout_of};

/// The command succeeds; its stdout.
fn succeeds(args: &[&str]) -> String {
    String::from_utf8_lossy(&stdout_of(args)).to_string()
}

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

/// A copy of the default data directory with `file` replaced by `content`.
fn data_with(file: &str, content: &[u8]) -> tempfile::TempDir {
    let dir = tempfile::tempdir().unwrap();
    for entry in std::fs::read_dir(data_dir()).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "csv" || e == "json") {
            std::fs::copy(&p, dir.path().join(p.file_name().unwrap())).unwrap();
        }
    }
    std::fs::write(dir.path().join(file), content).unwrap();
    dir
}

fn default_text(file: &str) -> String {
    std::fs::read_to_string(data_dir().join(file)).unwrap()
}

/// `text` with `from` replaced once (which must be there).
fn replaced(text: &str, from: &str, to: &str) -> String {
    assert!(text.contains(from), "{from:?} not in the file");
    text.replacen(from, to, 1)
}

fn line_of(text: &str, needle: &str) -> usize {
    let at = text.find(needle).expect("needle in text");
    text[..at].matches('\n').count() + 1
}

fn path_str(d: &tempfile::TempDir) -> &str {
    d.path().to_str().unwrap()
}

// Part 2: no panic, no NaN.

#[test]
fn a_negative_mass_mean_is_refused_by_every_monte_carlo_command() {
    let set = ["--set", "M.mean=-3000", "--cases", "1000"];
    for cmd in [
        &["simulate"][..],
        &["tune"][..],
        &["study", "temperature"][..],
        &["study", "min-mass"][..],
        &["study", "vary", "--set-range", "M.sd_scale=1:2:3"][..],
    ] {
        let args: Vec<&str> = cmd.iter().chain(set.iter()).copied().collect();
        refused(&args, &["--set M.mean=-3000", "mass_kg", "[1, 1000000] kg"]);
    }
}

#[test]
fn an_override_that_leaves_the_physical_range_is_refused() {
    refused(
        &["simulate", "--set", "Af.min=-1", "--cases", "1000"],
        &["--set Af.min=-1", "altitude_factor", "[0.2, 1.2]"],
    );
    refused(
        &["simulate", "--set", "P0.sd=100", "--cases", "1000"],
        &["--set P0.sd=100", "mean ± 3 sd", "[50, 150] kPa"],
    );
    // Inside the range the run goes ahead.
    succeeds(&[
        "simulate",
        "--set",
        "Af.min=0.5",
        "--cases",
        "2000",
        "--json",
    ]);
}

#[test]
fn case_flags_outside_the_physical_range_are_refused() {
    refused(
        &["case", "--altitude-factor", "1e300"],
        &["--altitude-factor", "1e300 is outside [0.2, 1.2]"],
    );
    refused(
        &["case", "--primary-tmr-g", "1e300"],
        &["--primary-tmr-g", "is outside [0, 100] G"],
    );
    refused(
        &["case", "--slope-deg", "-50"],
        &["--slope-deg", "[-45, 45]"],
    );
    let out = succeeds(&["case", "--altitude-factor", "0.2", "--primary-tmr-g", "100"]);
    assert!(!out.contains("NaN") && !out.contains("inf"), "{out}");
}

#[test]
fn variables_json_values_outside_their_range_are_refused_at_their_line() {
    let good = default_text("variables.json");
    let bad = replaced(&good, "\"mean\": 101.33", "\"mean\": -101.33");
    let d = data_with("variables.json", bad.as_bytes());
    let line = line_of(&bad, "-101.33");
    refused(
        &["simulate", "--data", path_str(&d), "--cases", "1000"],
        &[
            &format!("variables.json:{line}: variables.sea_level_pressure_kpa.mean: "),
            "[50, 150] kPa",
        ],
    );
    let bad = replaced(
        &good,
        "\"thrust_per_k\": 0.00198",
        "\"thrust_per_k\": 1e300",
    );
    let d = data_with("variables.json", bad.as_bytes());
    let line = line_of(&bad, "1e300");
    refused(
        &["simulate", "--data", path_str(&d), "--cases", "1000"],
        &[
            &format!("variables.json:{line}: temperature_model.thrust_per_k: "),
            "[-0.005, 0.005] per K",
        ],
    );
    // A design setting's spread is checked about its value in system.json.
    let bad = replaced(&good, "\"sd\": 0.029", "\"sd\": 5");
    let d = data_with("variables.json", bad.as_bytes());
    let line = line_of(&bad, "\"sd\": 5");
    refused(
        &["case", "--data", path_str(&d)],
        &[&format!(
            "variables.json:{line}: variables.probe_length_m.sd: "
        )],
    );
    // A key twice is refused, at the line of the second one, by its whole path.
    let bad = replaced(&good, "\"sd\": 0.029", "\"sd\": 0.029, \"sd\": 0.03");
    let d = data_with("variables.json", bad.as_bytes());
    let line = line_of(&bad, "\"sd\": 0.03");
    refused(
        &["case", "--data", path_str(&d)],
        &[&format!(
            "variables.json:{line}: variables.probe_length_m.sd: given twice"
        )],
    );
    // A variable twice, on a line of its own: that line is named, not the object's.
    let first = good
        .lines()
        .find(|l| l.trim_start().starts_with("\"mass_kg\""))
        .expect("mass_kg line");
    let bad = good.replacen(first, &format!("{first}\n{first}"), 1);
    let d = data_with("variables.json", bad.as_bytes());
    let line = bad.lines().position(|l| l == first).map(|i| i + 2).unwrap();
    refused(
        &["case", "--data", path_str(&d)],
        &[&format!(
            "variables.json:{line}: variables.mass_kg: given twice"
        )],
    );
}

// Part 3: each error names the flag or place and says what it accepts.

#[test]
fn negative_looking_values_reach_the_value_checks() {
    refused(&["lookup", "-5 kg"], &["lookup -5 kg"]);
    // Every flag's value may start with `-`: each reaches its own check.
    refused(&["case", "--mass-kg", "-inf"], &["--mass-kg", "-inf"]);
    refused(&["chart", "--cases", "-5"], &["--cases", "-5"]);
    refused(&["tune", "--cases", "-inf"], &["--cases", "-inf"]);
    refused(
        &["simulate", "--set", "M.sd_scale=-1"],
        &["--set M.sd_scale=-1", "sd_scale -1 is negative"],
    );
    refused(
        &["simulate", "--temperature", "-inf"],
        &["--temperature", "150–400"],
    );
    refused(
        &["simulate", "--seed", "-1"],
        &["--seed", "a whole number from 0 to 18446744073709551615"],
    );
    refused(
        &["simulate", "--threads", "-3"],
        &["--threads", "a whole number from 1 to 1024"],
    );
    refused(
        &["simulate", "--min-mass", "-5"],
        &["--min-mass", "a positive number of kilograms"],
    );
    refused(
        &[
            "study",
            "vary",
            "--set-range",
            "M.sd_scale=1:2:3",
            "--row",
            "-1",
        ],
        &["--row", "a whole number from 1"],
    );
    refused(
        &["simulate", "--cases", "-5"],
        &["--cases", "a whole number from 1 to 4294967295"],
    );
}

#[test]
fn a_missing_required_flag_is_named_on_the_line() {
    refused(
        &["study", "vary"],
        &["required", "--set-range <VAR.FIELD=FROM:TO:STEPS>"],
    );
}

#[test]
fn a_newline_in_an_input_is_escaped_not_echoed() {
    let err = refused(&["simulate", "--set", "M.mean=1\n2"], &["--set", "\\n"]);
    assert!(!err.trim_end().contains('\n'), "{err}");
    refused(&["lookup", "66\n00 lb"], &["lookup", "\\n"]);
}

#[test]
fn a_motor_no_row_can_use_is_blamed_on_its_csv_line() {
    let text = replaced(
        &default_text("primary-motors.csv"),
        "P-200,200,",
        "P-200,999999,",
    );
    let d = data_with("primary-motors.csv", text.as_bytes());
    let line = line_of(&text, "P-200");
    refused(
        &["tables", "--data", path_str(&d)],
        &[
            &format!("primary-motors.csv:{line}: thrust_kn: 999,999 kN"),
            "25,000 kg",
        ],
    );
}

#[test]
fn a_minimum_mass_below_the_physical_floor_is_refused_on_loading() {
    let text = replaced(
        &default_text("system.json"),
        "\"min_mass_kg\": 900,",
        "\"min_mass_kg\": 0.001,",
    );
    let d = data_with("system.json", text.as_bytes());
    refused(
        &["tables", "--data", path_str(&d)],
        &[
            "system.json:2: min_mass_kg: 0.001 must be within [10, 1e6] kg",
            "lightest load",
        ],
    );
}

#[test]
fn non_utf8_bytes_in_variables_json_name_their_line() {
    let mut bytes = default_text("variables.json").into_bytes();
    let at = bytes
        .windows(7)
        .position(|w| w == b"mass_kg")
        .expect("mass_kg");
    bytes[at] = 0xFF;
    let line = bytes[..at].iter().filter(|&&b| b == b'\n').count() + 1;
    let d = data_with("variables.json", &bytes);
    refused(
        &["case", "--data", path_str(&d)],
        &[&format!("variables.json:{line}: json: not valid UTF-8")],
    );
}

#[test]
fn a_minimum_mass_leaving_no_whole_kilogram_is_refused() {
    refused(
        &["tables", "--min-mass", "24999.9999"],
        &[
            "--min-mass 24999.9999",
            // The value as given, not rounded to the 25,000 kg it is refused against.
            "minimum mass 24,999.9999 kg is outside",
            "at most 24,999 kg",
        ],
    );
    // One kilogram of chart is still a chart, its range the right way round.
    let out = retrorig()
        .args(["tables", "--min-mass", "24999"])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(text.contains("  1   24,999  25,000"), "{text}");
}

#[test]
fn a_column_key_that_is_not_a_name_is_refused_under_its_field() {
    let tmp = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("templates");
    for f in ["chart-layout.json", "notes.md"] {
        std::fs::copy(root.join(f), tmp.path().join(f)).unwrap();
    }
    let layout = std::fs::read_to_string(root.join("chart-layout.json")).unwrap();
    let bad = replaced(&layout, "\"key\": \"row\",", "\"key\": 5,");
    std::fs::write(tmp.path().join("chart-layout.json"), &bad).unwrap();
    let out = tmp.path().join("never");
    refused(
        &[
            "chart",
            "--templates",
            path_str(&tmp),
            "--out",
            out.to_str().unwrap(),
            "--cases",
            "100",
        ],
        &[
            &format!(
                "chart-layout.json:{}: columns[0].key: ",
                line_of(&bad, "\"key\": 5")
            ),
            "expected a string",
        ],
    );
    assert!(!out.exists(), "chart wrote {}", out.display());
}

#[test]
fn an_explicit_level_no_motor_makes_is_refused_unless_allowed() {
    let good = default_text("system.json");
    let bad = replaced(&good, "7.2, 10.8,", "7.2, 8.0, 10.8,");
    let d = data_with("system.json", bad.as_bytes());
    let line = line_of(&bad, "\"levels\": {\n      \"explicit_kn\"");
    refused(
        &["tables", "--data", path_str(&d)],
        &[
            &format!("system.json:{line}: sustainer.levels: "),
            "8 kN",
            "sustainer.allow_dropped_rows",
        ],
    );
    let allowed = replaced(
        &bad,
        "\"target_thrust_ratio_g\": 0.7,",
        "\"target_thrust_ratio_g\": 0.7,\n    \"allow_dropped_rows\": true,",
    );
    let d = data_with("system.json", allowed.as_bytes());
    let out = succeeds(&["tables", "--data", path_str(&d)]);
    assert!(out.contains("skipped levels"), "{out}");
}

#[test]
fn a_parachute_class_out_of_the_band_is_refused_unless_allowed() {
    let good = default_text("system.json");
    let bad = replaced(
        &good,
        "\"band_mps\": [15.0, 17.0]",
        "\"band_mps\": [15.5, 17.0]",
    );
    let d = data_with("system.json", bad.as_bytes());
    let line = line_of(&bad, "\"band_mps\"");
    refused(
        &["tables", "--data", path_str(&d)],
        &[
            &format!("system.json:{line}: descent_velocity.band_mps: "),
            "3 × 6.5 m",
            "descent_velocity.allow_out_of_band",
        ],
    );
    refused(
        &["simulate", "--data", path_str(&d), "--min-mass", "900"],
        &["descent_velocity.band_mps"],
    );
    let allowed = replaced(
        &bad,
        "\"band_resolution_mps\": 0.1",
        "\"band_resolution_mps\": 0.1,\n    \"allow_out_of_band\": true",
    );
    let d = data_with("system.json", allowed.as_bytes());
    let out = succeeds(&["tables", "--data", path_str(&d)]);
    assert!(out.contains("OUT"), "{out}");
}

#[test]
fn the_default_data_loads_and_solves_without_refusal() {
    let d = data_with("system.json", default_text("system.json").as_bytes());
    let from_dir = succeeds(&["tables", "--data", path_str(&d), "--json"]);
    assert_eq!(from_dir, succeeds(&["tables", "--json"]));
}
