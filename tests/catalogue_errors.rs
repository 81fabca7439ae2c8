//! Every bad catalogue is refused with `FILE:LINE: FIELD:`; a changed but valid
//! catalogue regenerates consistently.
//!
//! The line is the line of the key (or array element) the field names; a fault of the
//! text itself names `json` and serde_json's line.

use std::fs;
use std::path::{Path, PathBuf};

use retrorig::data::{Catalogue, DataError};
use retrorig::solver::solve;

const FILES: [&str; 4] = [
    "parachutes.csv",
    "primary-motors.csv",
    "sustainer-motors.csv",
    "system.json",
];

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

fn default_text(file: &str) -> String {
    fs::read_to_string(data_dir().join(file)).expect("default data file")
}

/// A temporary copy of the default catalogue with `file` replaced by `content`.
fn catalogue_with(file: &str, content: &[u8]) -> (tempfile::TempDir, Result<Catalogue, DataError>) {
    let dir = tempfile::tempdir().expect("temp dir");
    for name in FILES {
        fs::copy(data_dir().join(name), dir.path().join(name)).expect("copy data file");
    }
    fs::write(dir.path().join(file), content).expect("write changed file");
    let result = Catalogue::load_dir(dir.path());
    (dir, result)
}

/// 1-based line of the first occurrence of `needle` in `text`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} in text"));
    text[..at].matches('\n').count() + 1
}

fn replace_json(from: &str, to: &str) -> (String, String) {
    let text = default_text("system.json");
    assert!(text.contains(from), "{from}");
    (text.replacen(from, to, 1), to.to_string())
}

#[test]
fn the_default_data_directory_loads_like_the_embedded_catalogue() {
    let loaded = Catalogue::load_dir(&data_dir()).expect("data/ loads");
    let embedded = Catalogue::embedded().expect("embedded loads");
    assert_eq!(loaded, embedded);
}

#[test]
fn bad_catalogues_are_refused_with_file_line_and_field() {
    let motors = "name,thrust_kn,burn_time_s,thrust_sigma_frac\nP-10,10,0.26,0.018\n";
    let chutes = "name,diameter_m,drag_coefficient,factor_3,factor_4\nA,6.5,0.75,0.86,0.825\n";
    let system = default_text("system.json");
    // (file, content, expected message prefix)
    let mut cases: Vec<(&str, Vec<u8>, String)> = vec![
        ("primary-motors.csv", format!("{motors}P-50,-50,0.26,0.018\n").into(), "primary-motors.csv:3: thrust_kn:".into()),
        ("primary-motors.csv", format!("{motors}P-50,fifty,0.26,0.018\n").into(), "primary-motors.csv:3: thrust_kn:".into()),
        ("primary-motors.csv", format!("{motors}P-50,50.00001,0.26,0.018\n").into(), "primary-motors.csv:3: thrust_kn:".into()),
        ("primary-motors.csv", format!("{motors}P-50,10,0.26,0.018\n").into(), "primary-motors.csv:3: thrust_kn: duplicate".into()),
        ("primary-motors.csv", format!("{motors}P-10,50,0.26,0.018\n").into(), "primary-motors.csv:3: name: duplicate".into()),
        ("primary-motors.csv", format!("{motors}P-50,50,0,0.018\n").into(), "primary-motors.csv:3: burn_time_s:".into()),
        ("primary-motors.csv", format!("{motors}P-50,50,0.26,0.5\n").into(), "primary-motors.csv:3: thrust_sigma_frac:".into()),
        ("primary-motors.csv", format!("{motors}P-50,50,0.26\n").into(), "primary-motors.csv:3: row:".into()),
        ("primary-motors.csv", format!("{motors}P-50,50,0.26,\n").into(), "primary-motors.csv:3: thrust_sigma_frac: empty".into()),
        ("primary-motors.csv", b"name,thrust_kn,burn_time_s,thrust_sigma_frac,colour\nP-10,10,0.26,0.018,red\n".to_vec(), "primary-motors.csv:1: colour: unknown column".into()),
        ("primary-motors.csv", b"name,thrust_kn,burn_time_s\nP-10,10,0.26\n".to_vec(), "primary-motors.csv:1: thrust_sigma_frac: required column missing".into()),
        ("primary-motors.csv", Vec::new(), "primary-motors.csv:1: header: file is empty".into()),
        ("primary-motors.csv", b"name,thrust_kn,burn_time_s,thrust_sigma_frac\n".to_vec(), "primary-motors.csv:1: rows:".into()),
        ("sustainer-motors.csv", b"name,thrust_kn,burn_time_s,thrust_sigma_frac\nS-3.6,3.6,1.1,0.018\nS-\xff,20,1.1,0.018\n".to_vec(), "sustainer-motors.csv:3: row: not valid UTF-8".into()),
        ("parachutes.csv", format!("{chutes}B,9.8,3.5,0.86,0.825\n").into(), "parachutes.csv:3: drag_coefficient:".into()),
        ("parachutes.csv", format!("{chutes}B,9.8,0.75,0.86,1.2\n").into(), "parachutes.csv:3: factor_4:".into()),
        ("parachutes.csv", format!("{chutes}B,9.8,0.75,,\n").into(), "parachutes.csv:3: factor_N: no cluster count allowed".into()),
        ("parachutes.csv", format!("{chutes}B,6.5,0.75,0.86,0.825\n").into(), "parachutes.csv:3: diameter_m: duplicate".into()),
        ("parachutes.csv", format!("{chutes}B,0,0.75,0.86,0.825\n").into(), "parachutes.csv:3: diameter_m:".into()),
        ("parachutes.csv", b"name,diameter_m,drag_coefficient,factor_13\nA,6.5,0.75,0.8\n".to_vec(), "parachutes.csv:1: factor_13: unknown column".into()),
        // One cluster count by two spellings: refused, not the last one winning.
        ("parachutes.csv", b"name,diameter_m,drag_coefficient,factor_3,factor_03\nA,6.5,0.75,0.86,0.9\n".to_vec(), "parachutes.csv:1: factor_03: the factor of 3 canopies is given twice".into()),
        ("primary-motors.csv", nine_motors().into(), "primary-motors.csv:10: name: more than 8 motor sizes".into()),
    ];
    let json_cases = [
        // (replace, with, expected field, needle whose line the error names)
        (
            "{ \"limit_mps\": 3.5, \"max_fraction\": 0.01, \"judged_on\": \"upper_bound\" }",
            "{ \"limit_mps\": 3.5, \"max_fraction\": 0.01, \"judged_on\": \"upper_bound\" },\n      { \"limit_mps\": 3.5, \"max_fraction\": 0.02, \"judged_on\": \"upper_bound\" }",
            "acceptance.criteria[1].limit_mps",
            "\"max_fraction\": 0.02",
        ),
        (
            "\"max_mass_kg\": 25000",
            "\"max_mass_kg\": 800",
            "max_mass_kg",
            "\"max_mass_kg\"",
        ),
        (
            "\"delay_s\": 0.15,",
            "\"delay_s\": 0.15, \"colour\": 1,",
            "colour",
            "\"colour\"",
        ),
        (
            "\"target_thrust_ratio_g\": 0.7",
            "\"target_thrust_ratio_g\": -0.7",
            "sustainer.target_thrust_ratio_g",
            "\"target_thrust_ratio_g\": -0.7",
        ),
        (
            "\"band_mps\": [15.0, 17.0]",
            "\"band_mps\": [16.5, 17.0]",
            "descent_velocity.band_mps",
            "\"band_mps\"",
        ),
        (
            "\"explicit_kn\": [\n        7.2,",
            "\"explicit_kn\": [\n        7.2, 7.2,",
            "sustainer.levels.explicit_kn[1]",
            "7.2, 7.2",
        ),
        (
            "{ \"step_kn\": 20, \"up_to_kn\": 300 }",
            "{ \"step_kn\": 20 }",
            "primary.levels.schedule[0]",
            "{ \"step_kn\": 20 }",
        ),
        (
            "{ \"limit_mps\": 3.5,",
            "{ \"limit_mps\": 4.0,",
            "acceptance.criteria[0].limit_mps",
            "\"limit_mps\"",
        ),
        (
            "{ \"name\": \"II\", \"min_mass_kg\": 1364",
            "{ \"name\": \"II\", \"min_mass_kg\": 136400",
            "aggregate_presets[1].min_mass_kg",
            "\"II\"",
        ),
        (
            "\"temperatures_k\": [233, 250,",
            "\"temperatures_k\": [250, 233,",
            "environment.temperatures_k",
            "\"temperatures_k\"",
        ),
        (
            "\"max_motors\": 12,",
            "\"max_motors\": 0,",
            "primary.pack.max_motors",
            "\"max_motors\": 0",
        ),
        (
            "\"allowed_counts\": [2, 3,",
            "\"allowed_counts\": [0, 3,",
            "primary.pack.allowed_counts",
            "\"allowed_counts\": [0",
        ),
        (
            "\"probe_length_m\": 3.42,",
            "\"probe_length_m\": 3.42",
            "json",
            "\"delay_s\"",
        ),
    ];
    for (from, to, field, needle) in json_cases {
        let (text, _) = replace_json(from, to);
        let line = line_of(&text, needle);
        cases.push((
            "system.json",
            text.into_bytes(),
            format!("system.json:{line}: {field}:"),
        ));
    }
    // A missing key: serde names it at the end of the object that lacks it.
    let without_delay = system.replacen("  \"delay_s\": 0.15,\n", "", 1);
    let last_line = without_delay.trim_end().lines().count();
    cases.push((
        "system.json",
        without_delay.into_bytes(),
        format!("system.json:{last_line}: (top level): missing field `delay_s`"),
    ));
    // Values checked while they are read, each at the line of its key.
    for (from, to, field) in [
        ("\"delay_s\": 0.15,", "\"delay_s\": 12,", "delay_s"),
        (
            "\"probe_length_m\": 3.42,",
            "\"probe_length_m\": \"long\",",
            "probe_length_m",
        ),
        (
            "\"confidence_level\": 0.95,",
            "\"confidence_level\": 1.5,",
            "acceptance.confidence_level",
        ),
        (
            "\"judged_on\": \"upper_bound\"",
            "\"judged_on\": \"upper\"",
            "acceptance.criteria[0].judged_on",
        ),
        (
            "\"error_rate\": 0.025,",
            "\"error_rate\": 0.6,",
            "acceptance.error_rate",
        ),
        (
            "\"family\": \"chart\",",
            "\"family\": \"everything\",",
            "acceptance.family",
        ),
        (
            "\"max_fraction\": 0.01,",
            "\"max_fraction\": 0,",
            "acceptance.criteria[0].max_fraction",
        ),
        (
            "\"swing_deg\": [-10, 10]",
            "\"swing_deg\": [10, -10]",
            "environment.swing_deg",
        ),
        (
            "\"weighing_sd_rel\": 0.005",
            "\"weighing_sd_rel\": 0.08",
            "environment.weighing_sd_rel",
        ),
        (
            "\"weighing_sd_rel\": 0.005",
            "\"weighing_sd_rel\": -0.001",
            "environment.weighing_sd_rel",
        ),
        (
            "\"band_resolution_mps\": 0.1",
            "\"band_resolution_mps\": 2",
            "descent_velocity.band_resolution_mps",
        ),
        (
            "{ \"step_kn\": 50, \"up_to_kn\": 700 }",
            "{ \"step_kn\": 50, \"up_to_kn\": 200 }",
            "primary.levels.schedule[1].up_to_kn",
        ),
        (
            "{ \"name\": \"II\", \"min_mass_kg\": 1364",
            "{ \"name\": \"I\", \"min_mass_kg\": 1364",
            "aggregate_presets[1].name",
        ),
    ] {
        let (text, needle) = replace_json(from, to);
        let line = line_of(&text, &needle);
        cases.push((
            "system.json",
            text.into_bytes(),
            format!("system.json:{line}: {field}:"),
        ));
    }

    for (file, content, prefix) in &cases {
        let (_dir, result) = catalogue_with(file, content);
        match result {
            Err(e) => {
                let e = e.to_string();
                assert!(
                    e.starts_with(prefix.as_str()),
                    "expected `{prefix}`, got `{e}`"
                );
                assert!(!e.contains('\n'), "one line: {e}");
            }
            Ok(_) => panic!("expected `{prefix}`, the catalogue loaded"),
        }
    }
    assert!(cases.len() >= 40, "{} cases", cases.len());
}

#[test]
fn levels_no_motor_combination_can_make_are_refused_where_the_levels_are_stated() {
    // A sustainer level list no combination of 3.6 and 20 kN motors can make: the
    // catalogue reads (each value is fine), and the solver refuses the pack, naming
    // the line of its levels in system.json.
    let system = default_text("system.json");
    let unrealisable = system.replace(
        &system[system.find("\"explicit_kn\"").expect("list")
            ..system.find("      ]\n    }\n  },\n  \"probe").expect("end")],
        "\"explicit_kn\": [1.0, 2.0\n",
    );
    let line = line_of(&unrealisable, "\"levels\": {\n      \"explicit_kn\"");
    let (_dir, result) = catalogue_with("system.json", unrealisable.as_bytes());
    let cat = result.expect("every value is in range");
    let e = solve(&cat, 900.0).expect_err("no sustainer level can be made");
    let prefix = format!("system.json:{line}: sustainer.levels: no level");
    assert!(
        e.to_string().starts_with(&prefix),
        "expected `{prefix}`, got `{e}`"
    );

    // A schedule so fine that it has more levels than the solver enumerates.
    let (fine, _) = replace_json(
        "{ \"step_kn\": 20, \"up_to_kn\": 300 }",
        "{ \"step_kn\": 0.001, \"up_to_kn\": 300 }",
    );
    let line = line_of(&fine, "\"levels\": {\n      \"schedule\"");
    let (_dir, result) = catalogue_with("system.json", fine.as_bytes());
    let e = solve(&result.expect("every value is in range"), 900.0).expect_err("too fine");
    let prefix = format!("system.json:{line}: primary.levels: more than 5000 levels");
    assert!(
        e.to_string().starts_with(&prefix),
        "expected `{prefix}`, got `{e}`"
    );
}

fn nine_motors() -> String {
    let mut s = String::from("name,thrust_kn,burn_time_s,thrust_sigma_frac\n");
    for i in 1..=9 {
        s += &format!("P-{i}0,{i}0,0.26,0.018\n");
    }
    s
}

#[test]
fn a_spreadsheet_byte_order_mark_is_accepted() {
    let with_bom = format!("\u{feff}{}", default_text("parachutes.csv"));
    let (_dir, result) = catalogue_with("parachutes.csv", with_bom.as_bytes());
    let cat = result.expect("a BOM before the header is not part of the first column name");
    assert_eq!(cat.parachutes().len(), 4);
}

#[test]
fn a_missing_file_is_named() {
    let dir = tempfile::tempdir().expect("temp dir");
    for name in &FILES[..3] {
        fs::copy(data_dir().join(name), dir.path().join(name)).expect("copy");
    }
    let err = Catalogue::load_dir(dir.path()).expect_err("system.json is missing");
    assert!(matches!(err, DataError::Io { .. }));
    assert!(err.to_string().contains("system.json"), "{err}");
}

#[test]
fn sources_hash_the_file_bytes() {
    let (_dir, result) = catalogue_with(
        "sustainer-motors.csv",
        default_text("sustainer-motors.csv")
            .replace("1.1,", "1.2,")
            .as_bytes(),
    );
    let changed = result.expect("still valid");
    let embedded = Catalogue::embedded().expect("embedded");
    let hash = |c: &Catalogue, f: &str| {
        c.sources()
            .iter()
            .find(|s| s.file == f)
            .map(|s| s.sha256.clone())
    };
    assert_ne!(
        hash(&changed, "sustainer-motors.csv"),
        hash(&embedded, "sustainer-motors.csv")
    );
    assert_eq!(
        hash(&changed, "system.json"),
        hash(&embedded, "system.json")
    );
}

#[test]
fn a_30_kn_primary_motor_regenerates_consistently() {
    let motors = format!("{}P-30,30,0.26,0.018\n", default_text("primary-motors.csv"));
    let (_dir, result) = catalogue_with("primary-motors.csv", motors.as_bytes());
    let cat = result.expect("valid catalogue");
    let changed = solve(&cat, 900.0).expect("solves");
    let original = solve(&Catalogue::embedded().expect("embedded"), 900.0).expect("solves");
    // Levels and boundaries depend on the schedule only, not on the motors.
    let spans = |t: &retrorig::solver::Tables| -> Vec<(f64, f64, f64)> {
        t.primary_classes
            .iter()
            .map(|c| (c.pack.thrust_kn, c.from_kg, c.to_kg))
            .collect()
    };
    assert_eq!(spans(&changed), spans(&original));
    assert_eq!(changed.parachute_classes, original.parachute_classes);
    assert_eq!(changed.sustainer_classes, original.sustainer_classes);
    for (new, old) in changed
        .primary_classes
        .iter()
        .zip(&original.primary_classes)
    {
        // A larger catalogue can only keep or reduce the motor count.
        assert!(
            new.pack.motor_count <= old.pack.motor_count,
            "{} kN",
            new.pack.thrust_kn
        );
        let sum: f64 = new
            .pack
            .motors
            .iter()
            .map(|m| m.thrust_kn * f64::from(m.count))
            .sum();
        assert!((sum - new.pack.thrust_kn).abs() < 1e-9);
    }
    // 60 kN: 6 × 10 before, 2 × 30 now.
    assert_eq!(changed.primary_classes[0].pack.motor_count, 2);
    // The rigging rows follow the new packs.
    for row in &changed.rigging_rows {
        let class = changed
            .primary_classes
            .iter()
            .find(|c| c.from_kg <= row.from_kg && row.to_kg <= c.to_kg)
            .expect("class");
        assert_eq!(row.primary, class.pack);
    }
}

#[test]
fn unrealisable_levels_are_skipped_and_reported() {
    // Without the 10 kN motor, 60, 80, 120 … kN cannot be made from 50/100/200 kN motors.
    let motors = default_text("primary-motors.csv").replace("P-10,10,0.26,0.018\n", "");
    let (_dir, result) = catalogue_with("primary-motors.csv", motors.as_bytes());
    let cat = result.expect("valid catalogue");
    let t = solve(&cat, 900.0).expect("solves");
    for level in [60.0, 80.0, 120.0, 140.0] {
        assert!(
            t.skipped_levels.primary_kn.contains(&level),
            "{level} kN reported"
        );
    }
    assert!(t
        .primary_classes
        .iter()
        .all(|c| !t.skipped_levels.primary_kn.contains(&c.pack.thrust_kn)));
    // 100 kN (2 × 50) now holds the lightest loads; the next level made is 200 kN
    // (120 … 180 kN are skipped), and the two meet at their midpoint: no gap.
    let (first, second) = (&t.primary_classes[0], &t.primary_classes[1]);
    assert_eq!((first.pack.thrust_kn, first.from_kg), (100.0, 900.0));
    assert_eq!(second.pack.thrust_kn, 200.0);
    assert_eq!(
        first.to_kg,
        ((100.0e3 + 200.0e3) / (2.0 * 7.0 * retrorig::model::units::G)).round()
    );
    assert_eq!(first.to_kg, second.from_kg);
    let text = retrorig::solver::tables_text(&t);
    assert!(text.contains("skipped levels"), "{text}");
}

/// `text` with a byte-order mark and Windows line ends.
fn as_a_windows_editor_saves(text: &str) -> String {
    format!("\u{feff}{}", text.replace('\n', "\r\n"))
}

#[test]
fn every_data_file_follows_the_same_encoding_rules() {
    // A byte-order mark and CRLF line ends, as a Windows editor or spreadsheet saves
    // them, are accepted in every data file, CSV and JSON alike, and read as the
    // same values.
    let plain = retrorig::data::Dataset::load_dir(&data_dir()).expect("data/");
    for name in FILES.iter().chain(&["variables.json"]) {
        let dir = tempfile::tempdir().expect("temp dir");
        for f in FILES.iter().chain(&["variables.json"]) {
            fs::copy(data_dir().join(f), dir.path().join(f)).expect("copy");
        }
        fs::write(
            dir.path().join(name),
            as_a_windows_editor_saves(&default_text(name)),
        )
        .expect("write");
        let d =
            retrorig::data::Dataset::load_dir(dir.path()).unwrap_or_else(|e| panic!("{name}: {e}"));
        // Everything but the files' hashes is as read from the plain files.
        assert_eq!(d.catalogue.system(), plain.catalogue.system(), "{name}");
        assert_eq!(
            d.catalogue.parachutes(),
            plain.catalogue.parachutes(),
            "{name}"
        );
        assert_eq!(d.catalogue.primary(), plain.catalogue.primary(), "{name}");
        assert_eq!(
            d.catalogue.sustainer(),
            plain.catalogue.sustainer(),
            "{name}"
        );
        assert_eq!(
            format!("{:?}", d.scenario),
            format!("{:?}", plain.scenario),
            "{name}"
        );
    }
}

#[test]
fn a_bad_value_after_a_byte_order_mark_is_named_at_its_own_line() {
    let (text, _) = replace_json("\"max_mass_kg\": 25000", "\"max_mass_kg\": -5");
    let want = line_of(&text, "\"max_mass_kg\"");
    for content in [text.clone(), as_a_windows_editor_saves(&text)] {
        let (_dir, result) = catalogue_with("system.json", content.as_bytes());
        let err = result.expect_err("refused").to_string();
        assert!(
            err.starts_with(&format!("system.json:{want}: max_mass_kg")),
            "{err}"
        );
    }
}
