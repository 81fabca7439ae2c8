//! Helpers shared by the integration tests. Each test binary uses some of them.
#![allow(dead_code)]

use std::collections::HashMap;

use std::path::{Path, PathBuf};

use assert_cmd::Command;
use serde_json::Value;

use retrorig::data::Pack;
use retrorig::solver::PackRig;

/// The five files of a data directory, as the loader names them.
#[allow(unused_imports)]
pub use retrorig::data::DATA_FILE_NAMES as DATA_FILES;

/// The binary, run in `tests/`: no `out/validation.json` of an earlier run there
/// answers `lookup` in place of the solved tables, and nothing a command writes to a
/// default path lands in the crate root.
pub fn retrorig() -> Command {
    let mut c = Command::cargo_bin("retrorig").expect("binary built");
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/tests"));
    c
}

/// `retrorig COMMAND --data DATA --out OUT ARGS…`, run to its end.
pub fn on_data(command: &str, data: &Path, out: &Path, args: &[&str]) -> std::process::Output {
    retrorig()
        .arg(command)
        .arg("--data")
        .arg(data)
        .arg("--out")
        .arg(out)
        .args(args)
        .output()
        .expect("runs")
}

/// The PDF's text as a reader's tool extracts it (poppler's `pdftotext -layout`).
pub fn pdftotext(pdf: &Path) -> String {
    let out = std::process::Command::new("pdftotext")
        .arg("-layout")
        .arg(pdf)
        .arg("-")
        .output()
        .expect("pdftotext (poppler-utils) is needed by this test: apt-get install poppler-utils");
    assert!(
        out.status.success(),
        "pdftotext failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// The command succeeds; its stdout.
pub fn stdout_of(args: &[&str]) -> Vec<u8> {
    let out = retrorig().args(args).output().expect("runs");
    assert!(
        out.status.success(),
        "{args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    out.stdout
}

/// The command succeeds; its stdout read as JSON.
pub fn json_of(args: &[&str]) -> Value {
    let out = stdout_of(args);
    serde_json::from_slice(&out).unwrap_or_else(|e| {
        panic!(
            "{args:?}: not JSON ({e}): {}",
            String::from_utf8_lossy(&out)
        )
    })
}

/// The command fails with exit code 2, one stderr line holding every needle, and
/// nothing on stdout; that line.
pub fn refused(args: &[&str], needles: &[&str]) -> String {
    let out = retrorig().args(args).output().expect("runs");
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: not one line: {err}"
    );
    for n in needles {
        assert!(err.contains(n), "{args:?}: no {n:?} in {err}");
    }
    assert!(out.stdout.is_empty(), "{args:?}: wrote to stdout");
    err
}

/// A copy of the embedded data restricted to 2650–3300 kg (the report's standard
/// class), with `edit` applied to system.json.
pub fn small_data(dir: &Path, edit: impl Fn(&mut serde_json::Value)) -> PathBuf {
    let data = dir.join("data");
    std::fs::create_dir_all(&data).unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    for f in [
        "parachutes.csv",
        "primary-motors.csv",
        "sustainer-motors.csv",
        "variables.json",
    ] {
        std::fs::copy(root.join(f), data.join(f)).unwrap();
    }
    let mut sys: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("system.json")).unwrap()).unwrap();
    sys["min_mass_kg"] = 2650.into();
    sys["max_mass_kg"] = 3300.into();
    sys["aggregate_presets"] = serde_json::json!([
        {"name": "I", "min_mass_kg": 2650, "primary_sigma_g": 0.29, "sustainer_sigma_g": 0.040}
    ]);
    edit(&mut sys);
    std::fs::write(
        data.join("system.json"),
        serde_json::to_string_pretty(&sys).unwrap(),
    )
    .unwrap();
    data
}

/// Least number of motors reaching each total thrust (N), by enumerating every
/// count vector the pack rules allow (an odometer over {0} ∪ allowed counts per size).
pub fn fewest_motors(pack: &Pack) -> HashMap<i64, u32> {
    let mut best: HashMap<i64, u32> = HashMap::new();
    let choices: Vec<u32> = std::iter::once(0)
        .chain(pack.rules.allowed_counts.iter().copied())
        .collect();
    let mut digits = vec![0_usize; pack.motors.len()];
    loop {
        let total: u32 = digits.iter().map(|&i| choices[i]).sum();
        if total <= pack.rules.max_motors {
            let thrust: i64 = digits
                .iter()
                .zip(&pack.motors)
                .map(|(&i, m)| i64::from(choices[i]) * m.thrust_n)
                .sum();
            let entry = best.entry(thrust).or_insert(total);
            *entry = (*entry).min(total);
        }
        let mut k = 0;
        loop {
            if k == digits.len() {
                return best;
            }
            digits[k] += 1;
            if digits[k] < choices.len() {
                break;
            }
            digits[k] = 0;
            k += 1;
        }
    }
}

/// Total thrust of a pack's motors in whole newtons (count × motor thrust, summed).
pub fn motors_sum_n(pack: &PackRig) -> i64 {
    pack.motors
        .iter()
        .map(|m| (m.thrust_kn * 1e3).round() as i64 * i64::from(m.count))
        .sum()
}

/// A copy of the default data for loads of 2770–3061 kg (two solver rows: 4 × 9.8 m,
/// 180 and 200 kN), no aggregate presets, with `edit` applied to `system.json`.
pub fn light_data_with(edit: impl FnOnce(&mut Value)) -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("data");
    for name in DATA_FILES {
        std::fs::copy(root.join(name), dir.path().join(name)).expect("copy data file");
    }
    let path = dir.path().join("system.json");
    let mut sys: Value =
        serde_json::from_str(&std::fs::read_to_string(&path).expect("read")).expect("json");
    sys["min_mass_kg"] = 2770.into();
    sys["max_mass_kg"] = 3061.into();
    sys["aggregate_presets"] = Value::Array(Vec::new());
    edit(&mut sys);
    std::fs::write(&path, serde_json::to_string_pretty(&sys).expect("json")).expect("write");
    dir
}
