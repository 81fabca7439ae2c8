//! The chart job end to end: snapshots of the small catalogue's validation.json and CSV
//! (normalised views, tests/snapshots/), its verdicts held in tests/golden/, the PDF read
//! back, one test per validation outcome, atomic writes, reproducibility, --strict and
//! --compare.
//!
//! A snapshot that differs fails with a diff of the view. After a change that is meant
//! to change the chart, read that diff and accept it with
//! `INSTA_UPDATE=always cargo test --release --test chart` (or `cargo insta review` with
//! cargo-insta installed); under CI (`CI` set) nothing is written and the test fails.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use retrorig::data::Dataset;
use retrorig::data::{Criterion, JudgedOn};
use retrorig::model::descent::SlopeForm;
use retrorig::montecarlo::sampling::SamplingDesign;
use retrorig::solver::solve;
use retrorig::verdict::validate::{validate_rows, ValidationPlan, Verdict};
use serde_json::Value;

mod common;
use common::{retrorig, small_data};

fn chart(data: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "chart",
        "--quiet",
        "--cases",
        "4000",
        "--data",
        data.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    retrorig().args(&args).output().unwrap()
}

/// The small catalogue's chart (embedded data restricted to 2650–3300 kg, seed 1, 4000
/// cases asked for), run once per test binary and shared by the tests that only read it.
fn small_chart() -> &'static Path {
    static CHART: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, out) = CHART.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        let data = small_data(tmp.path(), |_| {});
        let out = tmp.path().join("out");
        let o = chart(&data, &out, &[]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (tmp, out)
    });
    out
}

/// The small chart under the report's criterion (`acceptance.loads: uniform`: loads
/// uniform over each row, judged together), as charts were judged before rows were
/// judged load by load. Run once per test binary.
fn small_chart_uniform() -> &'static Path {
    static CHART: OnceLock<(tempfile::TempDir, PathBuf)> = OnceLock::new();
    let (_, out) = CHART.get_or_init(|| {
        let tmp = tempfile::tempdir().unwrap();
        let data = small_data(tmp.path(), |s| s["acceptance"]["loads"] = "uniform".into());
        let out = tmp.path().join("out");
        let o = chart(&data, &out, &[]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        (tmp, out)
    });
    out
}

/// A fraction in percent, rounded to 0.01 points: what the chart prints (1.76 % [1.15 %,
/// 2.53 %]), so the view changes where a reader of the chart would see a change. One
/// exceedance in 4,032 cases moves an estimate by 0.025 points, a bound by about as
/// much: finer than that shows nothing more, and it is far coarser than the last bits
/// of a float.
fn pct(x: &Value) -> String {
    format!("{:.2}", x.as_f64().expect("a number") * 100.0)
}

/// A number as the data state it (`180`, `0.26`).
fn num(x: &Value) -> String {
    format!("{}", x.as_f64().expect("a number"))
}

/// validation.json as a reviewer reads it: the criteria and claim, then per row its
/// mass range, rig (parachutes, packs, probe, delay) and verdict, and per temperature
/// each judgement's verdict, estimate and bounds (percent, 0.01 points), the cases it
/// spent and how. The tool version and every hash are redacted (a new version or an
/// edit of an unrelated data file is not a change of the chart; the test below checks
/// them against the files); summary statistics the verdicts do not rest on are left out.
fn validation_view(v: &Value) -> String {
    use std::fmt::Write;
    let mut o = String::new();
    let p = &v["provenance"];
    let redacted = |key: &str| {
        p[key]
            .as_array()
            .expect("files")
            .iter()
            .map(|f| format!("{} [sha256]", f["name"].as_str().expect("name")))
            .collect::<Vec<_>>()
            .join(", ")
    };
    writeln!(o, "tool: [version]; seed {}", p["seed"]).unwrap();
    writeln!(o, "data: {}", redacted("data_files")).unwrap();
    writeln!(o, "templates: {}", redacted("template_files")).unwrap();
    writeln!(
        o,
        "{} cases per row and temperature; {}–{} kg",
        p["cases_per_row_temperature"],
        num(&v["min_mass_kg"]),
        num(&v["max_mass_kg"])
    )
    .unwrap();
    let c = &v["criteria"];
    for k in c["criteria"].as_array().expect("criteria") {
        writeln!(
            o,
            "criterion: P(Vi > {} m/s) at most {} %, judged on the {}",
            num(&k["limit_mps"]),
            pct(&k["max_fraction"]),
            k["judged_on"].as_str().expect("judged_on")
        )
        .unwrap();
    }
    let claim = &v["claim"];
    writeln!(
        o,
        "claim: estimator {}; error rate {} ({}: {} per judgement); {} judgements ({} made); family-wise bound {}",
        claim["estimator"].as_str().expect("estimator"),
        num(&c["error_rate"]),
        c["family"].as_str().expect("family"),
        num(&claim["per_judgement_error_rate"]),
        claim["judgements"],
        claim["judgements_made"],
        num(&claim["family_wise_bound"]),
    )
    .unwrap();
    for r in v["rows"].as_array().expect("rows") {
        writeln!(
            o,
            "\nrow {}: {}–{} kg: {}",
            r["row"],
            num(&r["from_kg"]),
            num(&r["to_kg"]),
            r["verdict"].as_str().expect("verdict")
        )
        .unwrap();
        let chutes = &r["parachutes"];
        writeln!(
            o,
            "  parachutes: {} × {} ({} m)",
            chutes["count"],
            chutes["canopy"].as_str().expect("canopy"),
            num(&chutes["diameter_m"])
        )
        .unwrap();
        for stage in ["primary", "sustainer"] {
            let pack = &r[stage];
            let motors: Vec<String> = pack["motors"]
                .as_array()
                .expect("motors")
                .iter()
                .map(|m| format!("{} × {}", m["count"], m["name"].as_str().expect("name")))
                .collect();
            writeln!(
                o,
                "  {stage}: {} kN = {}; burn {} s",
                num(&pack["thrust_kn"]),
                motors.join(" + "),
                num(&pack["burn_time_s"])
            )
            .unwrap();
        }
        writeln!(
            o,
            "  probe {} m; delay {} s",
            num(&r["probe_length_m"]),
            num(&r["delay_s"])
        )
        .unwrap();
        for t in r["temperatures"].as_array().expect("temperatures") {
            for j in t["judgements"].as_array().expect("judgements") {
                writeln!(
                    o,
                    "  {} K: {:<9} P(Vi > {} m/s) {} % [{}, {}]; {} cases, {}",
                    num(&t["temperature_k"]),
                    j["verdict"].as_str().expect("verdict"),
                    num(&j["limit_mps"]),
                    pct(&j["fraction"]),
                    pct(&j["bounds"][0]),
                    pct(&j["bounds"][1]),
                    j["cases"],
                    j["method"].as_str().expect("method")
                )
                .unwrap();
            }
        }
    }
    o
}

/// rigging-chart.csv with its `#` provenance lines normalised: the tool version and
/// each hash redacted, the rest (seed, cases, file names) kept.
fn csv_view(text: &str) -> String {
    let version = format!("retrorig {}", env!("CARGO_PKG_VERSION"));
    text.lines()
        .map(|l| {
            if let Some(rest) = l.strip_prefix("# sha256 ") {
                let name = rest.split_once(' ').expect("# sha256 HASH NAME").1;
                format!("# sha256 [sha256] {name}\n")
            } else if l.starts_with('#') {
                // The chart id hashes the version and the files' hashes, so it is
                // redacted with them (tests/chart_set.rs checks what it tells apart).
                let l = l.replace(&version, "retrorig [version]");
                let l = match l.split_once(" chart ") {
                    Some((head, tail)) => {
                        let rest = tail.split_once(';').map_or("", |t| t.1);
                        format!("{head} chart [id];{rest}")
                    }
                    None => l,
                };
                format!("{l}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect()
}

#[test]
fn small_catalogue_validation_json_matches_its_snapshot() {
    let text = std::fs::read_to_string(small_chart().join("validation.json")).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    insta::assert_snapshot!("small-validation", validation_view(&v));
}

#[test]
fn small_catalogue_csv_matches_its_snapshot() {
    let text = std::fs::read_to_string(small_chart().join("rigging-chart.csv")).unwrap();
    insta::assert_snapshot!("small-rigging-chart", csv_view(&text));
}

/// What the snapshots redact is checked here instead: the version is this build's, and
/// every file's hash is that of the file the chart was made from (the small data's
/// system.json is the test's own, the others are the repository's; the templates are
/// embedded copies of `templates/`), in validation.json and in the CSV alike.
#[test]
fn small_catalogue_provenance_names_this_build_and_its_files() {
    use sha2::{Digest, Sha256};
    let out = small_chart();
    let data = out.parent().unwrap().join("data");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let v: Value =
        serde_json::from_slice(&std::fs::read(out.join("validation.json")).unwrap()).unwrap();
    let csv = std::fs::read_to_string(out.join("rigging-chart.csv")).unwrap();
    let p = &v["provenance"];
    let version = format!("retrorig {}", env!("CARGO_PKG_VERSION"));
    assert_eq!(p["tool_version"], version.as_str());
    assert!(csv.starts_with(&format!("# {version};")), "{csv}");
    for (key, dir) in [
        ("data_files", data),
        ("template_files", root.join("templates")),
    ] {
        let files = p[key].as_array().unwrap();
        assert!(!files.is_empty(), "{key}");
        for f in files {
            let name = f["name"].as_str().unwrap();
            let hash = format!(
                "{:x}",
                Sha256::digest(std::fs::read(dir.join(name)).unwrap())
            );
            assert_eq!(f["sha256"], hash.as_str(), "{key}: {name}");
            assert!(
                csv.contains(&format!("# sha256 {hash} {name}\n")),
                "{name} in the CSV: {csv}"
            );
        }
    }
}

/// The small chart's verdicts under the report's criterion (loads uniform over each
/// row), held in tests/golden/small-verdicts.csv: per row its mass
/// range, verdict and worst temperature (the CSV's), and the verdict at each temperature.
///
/// What it claims: a change meant to leave the chart's results alone (a refactor, a
/// faster kernel, a new output) keeps every verdict of this chart — without a reviewer
/// reading a diff of numbers and without commit messages saying "verdicts unchanged".
/// Estimates, bounds, cases and wording may move (the snapshots above show those); this
/// test does not look at them. What it does not claim: that the verdicts are right, or
/// that a change which alters them is wrong. A change to the model, the data, the
/// criteria, the estimator or the way random numbers are drawn *should* be free to
/// change them (a judgement near its limit can flip on another stream of cases); such a
/// change updates the table in the same commit and says why there. Rewrite the table
/// from the chart with
/// `RETRORIG_BLESS=1 cargo test --release --test chart small_catalogue_verdicts`.
#[test]
fn small_catalogue_verdicts_are_those_of_the_table() {
    // The report's criterion, one data option away, keeps the verdicts it always gave.
    let out = small_chart_uniform();
    let v: Value =
        serde_json::from_slice(&std::fs::read(out.join("validation.json")).unwrap()).unwrap();
    let body = csv_body(&out.join("rigging-chart.csv"));
    let mut reader = csv::Reader::from_reader(body.as_bytes());
    let worst_at = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "deciding_temperature_k")
        .expect("a deciding_temperature_k column");
    let worst: Vec<String> = reader
        .records()
        .map(|r| r.unwrap()[worst_at].to_string())
        .collect();
    let rows = v["rows"].as_array().unwrap();
    assert_eq!(rows.len(), worst.len(), "the CSV and validation.json rows");
    let temps: Vec<String> = rows[0]["temperatures"]
        .as_array()
        .unwrap()
        .iter()
        .map(|t| num(&t["temperature_k"]))
        .collect();
    let mut now = String::from("row,from_kg,to_kg,verdict,deciding_temperature_k");
    for t in &temps {
        now += &format!(",at_{t}_k");
    }
    now.push('\n');
    for (r, worst) in rows.iter().zip(&worst) {
        now += &format!(
            "{},{},{},{},{worst}",
            r["row"],
            num(&r["from_kg"]),
            num(&r["to_kg"]),
            r["verdict"].as_str().unwrap()
        );
        for t in r["temperatures"].as_array().unwrap() {
            let verdicts: Vec<&str> = t["judgements"]
                .as_array()
                .unwrap()
                .iter()
                .map(|j| j["verdict"].as_str().unwrap())
                .collect();
            now += &format!(",{}", verdicts.join("+"));
        }
        now.push('\n');
    }
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/golden/small-verdicts.csv");
    const HEAD: &str = "# The small chart's verdicts (tests/chart.rs, small_catalogue_verdicts_are_those_of_the_table).\n\
        # A change to the model, data, criteria, estimator or random stream may change them:\n\
        # update this table in that commit and say why. A refactor must keep it.\n";
    if std::env::var_os("RETRORIG_BLESS").is_some() {
        std::fs::write(&path, format!("{HEAD}{now}")).unwrap();
    }
    let table =
        std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let want: Vec<&str> = table.lines().filter(|l| !l.starts_with('#')).collect();
    let got: Vec<&str> = now.lines().collect();
    let mut changed = Vec::new();
    if want.first() != got.first() {
        changed.push(format!(
            "columns: {} → {}",
            want.first().unwrap_or(&""),
            got[0]
        ));
    }
    let header: Vec<&str> = got[0].split(',').collect();
    for i in 1..want.len().max(got.len()) {
        match (want.get(i), got.get(i)) {
            (Some(w), Some(g)) if w != g => {
                let diffs: Vec<String> = w
                    .split(',')
                    .zip(g.split(','))
                    .zip(&header)
                    .filter(|((a, b), _)| a != b)
                    .map(|((a, b), h)| format!("{h} {a} → {b}"))
                    .collect();
                changed.push(format!("row {i}: {}", diffs.join(", ")));
            }
            (Some(w), None) => changed.push(format!("row {i} gone (was {w})")),
            (None, Some(g)) => changed.push(format!("row {i} new: {g}")),
            _ => {}
        }
    }
    assert!(
        changed.is_empty(),
        "the small chart's verdicts changed against tests/golden/small-verdicts.csv:\n  {}\n\
         A refactor must not change them. If this change is meant to (the model, data, \
         criteria, estimator or random stream), rewrite the table with RETRORIG_BLESS=1 \
         cargo test --release --test chart small_catalogue_verdicts and say why in the commit.",
        changed.join("\n  ")
    );
}

#[test]
fn same_seed_same_bytes_whatever_the_thread_count() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    assert!(chart(&data, &a, &["--threads", "1"]).status.success());
    assert!(chart(&data, &b, &["--threads", "2"]).status.success());
    for f in ["rigging-chart.pdf", "rigging-chart.csv", "validation.json"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
}

/// A chart or change CSV without its `#` provenance lines, ready for `csv::Reader`.
fn csv_body(path: &Path) -> String {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect()
}

/// Digits with their thousands grouped as the chart prints them: `55115` → `55,115`
/// (written here, not taken from the library, so the test checks its formatting).
fn grouped(digits: &str) -> String {
    let mut o = String::new();
    for (i, c) in digits.chars().enumerate() {
        if i > 0 && (digits.len() - i) % 3 == 0 {
            o.push(',');
        }
        o.push(c);
    }
    o
}

#[test]
fn the_default_chart_pdf_reads_back_with_every_row_in_both_units() {
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = retrorig()
        .args([
            "chart",
            "--quiet",
            "--cases",
            "2000",
            "--max-cases",
            "2000",
            "--out",
            out.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = common::pdftotext(&out.join("rigging-chart.pdf"));
    let data = Dataset::embedded().unwrap();
    let tables = solve(&data.catalogue, 900.0).unwrap();
    let thousands = |x: f64| grouped(&format!("{}", x.round() as i64));
    for (i, r) in tables.rigging_rows.iter().enumerate() {
        // The pounds as the chart states them: the last row ends at the heaviest
        // whole-pound weight the chart holds.
        let range = tables.row_range(i).unwrap();
        let (lb0, lb1) = (range.from_lb, range.to_lb);
        let lb = format!("{}–{}", thousands(lb0), thousands(lb1));
        let kg = format!("{}–{}", thousands(r.from_kg), thousands(r.to_kg));
        assert!(
            text.contains(&lb),
            "row {kg} kg: pounds {lb} not in the PDF"
        );
        assert!(text.contains(&kg), "row {kg} kg not in the PDF");
    }
    assert!(text.contains("FAIL") && text.contains("× 9.8 m"));
    let pages = text.matches('\u{c}').count();
    assert!(
        text.contains(&format!("Page {pages} of {pages}")),
        "page numbers"
    );
    // Provenance on every page: tool version in each footer.
    assert!(text.matches("retrorig 0.").count() >= pages);
}

fn small_plan(cases: u64, max_cases: u64) -> ValidationPlan {
    ValidationPlan {
        estimator: retrorig::verdict::validate::Estimator::Plain,
        cases,
        max_cases,
        error_rate: 0.025,
        seed: 7,
        design: SamplingDesign::Random,
        temperatures_k: vec![233.0, 311.0],
        slope_form: SlopeForm::Corrected,
    }
}

#[test]
fn each_validation_outcome_pass_fail_and_undecided() {
    let data = Dataset::embedded().unwrap();
    let sys = data.catalogue.system();
    let tables = solve(&data.catalogue, 900.0).unwrap();
    let rows = &tables.rigging_rows[..3];
    let mut acc = sys.acceptance.clone();
    let crit = |max_fraction: f64| Criterion {
        limit_mps: 3.5,
        max_fraction,
        judged_on: JudgedOn::UpperBound,
    };
    let run = |acc: &retrorig::data::Acceptance, plan: &ValidationPlan| {
        validate_rows(&data.scenario, rows, &sys.environment, acc, plan, &|| {})
    };
    // Pass: the rows exceed in tens of percent at most, far below 99 %.
    acc.criteria = vec![crit(0.99)];
    let r = run(&acc, &small_plan(3000, 3000));
    assert!(r
        .iter()
        .all(|x| x.verdict == Verdict::Pass && x.pass && x.reasons.is_empty()));
    // Fail: at most 0.1 % may exceed 3.5 m/s, and the first rows do so in tens of
    // percent.
    acc.criteria = vec![crit(0.001)];
    let r = run(&acc, &small_plan(3000, 3000));
    let first = &r[0];
    assert_eq!(first.verdict, Verdict::Fail);
    assert!(
        first.reasons.iter().any(|s| s.contains("P(Vi > 3.5 m/s)")
            && s.contains("K")
            && s.contains("above the 0.10 % limit")),
        "{:?}",
        first.reasons
    );
    // Undecided: the limit set at the row's own estimate lies inside its interval, and
    // the cap allows no more cases.
    let f = first.temperatures[0].summary.exceedance[1].fraction;
    assert!(f > 0.0 && f < 1.0);
    acc.criteria = vec![crit(f)];
    let r = run(&acc, &small_plan(3000, 3000));
    assert_eq!(
        r[0].temperatures[0].judgements[0].verdict,
        Verdict::Undecided
    );
    assert_ne!(r[0].verdict, Verdict::Pass);
    assert!(r[0].reasons.iter().any(|s| s.contains("straddle")));
    // With a higher cap the straddling temperature gets more cases.
    let r = run(&acc, &small_plan(3000, 12000));
    assert!(r[0].temperatures[0].summary.cases > 3000);
}

/// The report's own rig misses the report's own criterion (at most 1 % of landings
/// above 3.5 m/s) in this class: every row of 2650–3300 kg fails, several times over
/// the limit (the README's chart: 67 of 68 rows fail; tests/golden/small-verdicts.csv
/// pins these five). So `--strict` must exit 1 — and only after writing every file.
#[test]
fn strict_exits_1_after_writing_everything() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("out");
    let o = chart(&data, &out, &["--strict"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{stderr}");
    assert!(stderr.contains("--strict:"), "{stderr}");
    for f in ["rigging-chart.pdf", "rigging-chart.csv", "validation.json"] {
        assert!(out.join(f).exists(), "{f}");
    }
    let csv = std::fs::read_to_string(out.join("rigging-chart.csv")).unwrap();
    assert!(csv.contains(",fail,"), "{csv}");
}

/// The counterpart: with a criterion no row misses (up to 99 % of landings above the
/// limit) every row passes, and `--strict` exits 0.
#[test]
fn strict_exits_0_when_every_row_passes() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |sys| {
        sys["acceptance"]["criteria"][0]["max_fraction"] = 0.99.into();
    });
    let out = tmp.path().join("out");
    let o = chart(&data, &out, &["--strict"]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let csv = std::fs::read_to_string(out.join("rigging-chart.csv")).unwrap();
    assert!(
        !csv.contains(",fail,") && !csv.contains(",undecided,"),
        "{csv}"
    );
}

/// The default chart (embedded data and templates) keeps its fonts subset. It sets
/// four DejaVu faces (Sans, Bold, Condensed, Condensed Bold): 0.66–0.76 MB of TrueType
/// each, 328–380 KB deflated. printpdf embeds a face whole unless it subsets it, so a
/// single face embedded whole adds over 300 KB. Subset, the four take about 45 KB of a
/// file of about 0.78 MB, most of it the raster plots: 1 MB leaves the plots room to
/// grow and still fails if even one face goes in whole.
#[test]
fn the_default_chart_pdf_subsets_its_fonts() {
    const MAX_BYTES: u64 = 1_000_000;
    let tmp = tempfile::tempdir().unwrap();
    let out = tmp.path().join("out");
    let o = retrorig()
        .args([
            "chart",
            "--quiet",
            "--cases",
            "500",
            "--max-cases",
            "500",
            "--out",
        ])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let size = std::fs::metadata(out.join("rigging-chart.pdf"))
        .unwrap()
        .len();
    assert!(
        size < MAX_BYTES,
        "rigging-chart.pdf is {size} bytes (bound {MAX_BYTES}): are its fonts still subset?"
    );
}

#[test]
fn a_bad_catalogue_writes_nothing_and_keeps_the_old_chart() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let out = tmp.path().join("out");
    assert!(chart(&data, &out, &[]).status.success());
    let before = std::fs::read(out.join("rigging-chart.pdf")).unwrap();
    std::fs::write(
        data.join("primary-motors.csv"),
        "name,thrust_kn,burn_time_s,thrust_sigma_frac\nx,-1,0.26,0.018\n",
    )
    .unwrap();
    let o = chart(&data, &out, &[]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("primary-motors.csv:2"), "{err}");
    assert_eq!(
        std::fs::read(out.join("rigging-chart.pdf")).unwrap(),
        before
    );
    let stray: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().contains(".tmp"))
        .collect();
    assert!(stray.is_empty());
}

#[test]
fn a_failed_render_writes_nothing() {
    use retrorig::chart::model::Chart;
    use retrorig::render::export::{export_all, CsvChart, ExportError, Exporter};
    struct Broken;
    impl Exporter for Broken {
        fn file_name(&self) -> &'static str {
            "broken.bin"
        }
        fn render(&self, _: &Chart) -> Result<Vec<u8>, ExportError> {
            Err(ExportError::Render {
                file: "broken.bin".into(),
                message: "interrupted".into(),
            })
        }
    }
    let data = Dataset::embedded().unwrap();
    let sys = data.catalogue.system();
    let tables = solve(&data.catalogue, 20_000.0).unwrap();
    let results = validate_rows(
        &data.scenario,
        &tables.rigging_rows,
        &sys.environment,
        &sys.acceptance,
        &small_plan(500, 500),
        &|| {},
    );
    let prov = retrorig::chart::build::provenance(1, 500, &data.sources, &[]);
    let rows_judged = retrorig::verdict::validate::judgements(&sys.acceptance, results.len(), 2);
    let chart = Chart::new(
        &tables,
        results,
        sys.acceptance.clone(),
        sys.environment.clone(),
        prov,
        retrorig::verdict::validate::Claim::new(
            &sys.acceptance,
            rows_judged,
            rows_judged,
            0.025,
            SamplingDesign::Random,
            retrorig::verdict::validate::Estimator::Plain,
        ),
    );
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("rigging-chart.csv"), b"old chart").unwrap();
    let err = export_all(tmp.path(), &chart, &[&CsvChart, &Broken]).unwrap_err();
    assert!(err.to_string().contains("broken.bin"));
    assert_eq!(
        std::fs::read(tmp.path().join("rigging-chart.csv")).unwrap(),
        b"old chart"
    );
    assert_eq!(std::fs::read_dir(tmp.path()).unwrap().count(), 1);
}

#[test]
fn compare_lists_the_rows_a_catalogue_change_touched() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let old = tmp.path().join("old");
    assert!(chart(&data, &old, &[]).status.success());
    // Same data again: nothing changes (each row's random numbers follow its mass range).
    let same = tmp.path().join("same");
    let o = chart(&data, &same, &["--compare", old.to_str().unwrap()]);
    assert!(o.status.success());
    let changes = std::fs::read_to_string(same.join("changes.csv")).unwrap();
    assert_eq!(
        changes.lines().filter(|l| !l.starts_with('#')).count(),
        1,
        "{changes}"
    );
    // A longer probe changes every rig, and is named as the cause.
    let data2 = small_data(&tmp.path().join("v2"), |s| s["probe_length_m"] = 3.6.into());
    let new = tmp.path().join("new");
    let o = chart(&data2, &new, &["--compare", old.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let changes = std::fs::read_to_string(new.join("changes.csv")).unwrap();
    assert!(
        changes.contains("rig changed") && changes.contains("probe 3.42 → 3.60 m"),
        "{changes}"
    );
    assert!(
        changes.contains("# data: system.json: probe length 3.42 → 3.60 m"),
        "{changes}"
    );
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("Changes against the previous chart"));
    assert!(
        stdout.contains("system.json: probe length 3.42 → 3.60 m"),
        "{stdout}"
    );
    let text = common::pdftotext(&new.join("rigging-chart.pdf"));
    assert!(
        text.contains("probe 3.42 → 3.60 m") && text.contains("probe length 3.42 → 3.60 m"),
        "change page in the PDF"
    );
}

/// validation.json and the title page state what the verdicts claim: the method, the
/// error rate of each judgement, how many judgements the chart makes (every load of
/// every row × temperatures) and the family-wise bound; `acceptance.family: chart` shares the
/// error rate among the judgements so that the bound is the error rate itself.
#[test]
fn the_chart_states_its_claim_per_judgement_and_for_the_whole_chart() {
    let tmp = tempfile::tempdir().unwrap();
    for (family, dir) in [("per_judgement", "a"), ("chart", "b")] {
        let data = small_data(&tmp.path().join(dir), |sys| {
            sys["acceptance"]["family"] = family.into();
        });
        let out = tmp.path().join(dir).join("out");
        let o = chart(&data, &out, &[]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let v: serde_json::Value =
            serde_json::from_slice(&std::fs::read(out.join("validation.json")).unwrap()).unwrap();
        let claim = &v["claim"];
        // Every load judged at every temperature: the loads of each row are those
        // its first temperature lists.
        let loads: u64 = v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r["temperatures"][0]["loads"].as_array().unwrap().len() as u64)
            .sum();
        let temps = v["environment"]["temperatures_k"].as_array().unwrap().len() as u64;
        let j = claim["judgements"].as_u64().unwrap();
        assert!(loads >= 2 * v["rows"].as_array().unwrap().len() as u64);
        assert_eq!(j, loads * temps, "{claim}");
        let per = claim["per_judgement_error_rate"].as_f64().unwrap();
        let bound = claim["family_wise_bound"].as_f64().unwrap();
        match family {
            "per_judgement" => {
                assert_eq!(per, 0.025);
                assert!(
                    (bound - (j as f64 * 0.025).min(1.0)).abs() < 1e-12,
                    "{claim}"
                );
            }
            _ => {
                assert!((per - 0.025 / j as f64).abs() < 1e-15, "{claim}");
                assert!((bound - 0.025).abs() < 1e-12, "{claim}");
            }
        }
        // Every judgement printed was made at that rate: its bounds agree with it.
        for r in v["rows"].as_array().unwrap() {
            for t in r["temperatures"].as_array().unwrap() {
                let jd = &t["judgements"][0];
                let up = jd["bounds"][1].as_f64().unwrap();
                if jd["verdict"] == "pass" {
                    assert!(up <= jd["max_fraction"].as_f64().unwrap() + 1e-9, "{jd}");
                }
            }
        }
        let pdf = common::pdftotext(&out.join("rigging-chart.pdf"));
        let words = |t: &str| t.split_whitespace().collect::<Vec<_>>().join(" ");
        let text = words(&pdf);
        assert!(text.contains("sequential test by betting"), "{family}");
        assert!(text.contains(&format!("{j} judgements")), "{family}");
        // The title page gives the promise alone, one figure; the method is named in
        // the engineering part.
        let title = words(pdf.split('\u{c}').next().unwrap_or_default());
        let promise = format!(
            "The chance that any PASS on this chart is wrong is at most {}",
            if family == "chart" { "2.5 %" } else { "" }
        );
        match family {
            "chart" => assert!(title.contains(&promise), "{title}"),
            _ => assert!(
                title.contains("Each PASS on this chart is wrong with probability at most 2.5 %"),
                "{title}"
            ),
        }
        assert!(!title.contains("sequential test"), "{title}");
        assert!(!title.contains("judgements"), "{title}");
    }
}

/// An estimate change's "a % [lo %, hi %] → b % [lo %, hi %]" lies beyond both
/// intervals: b outside the first, a outside the second.
fn assert_beyond_both(detail: &str) {
    let nums: Vec<f64> = detail
        .split(": ")
        .last()
        .unwrap()
        .split(|c: char| !(c.is_ascii_digit() || c == '.'))
        .filter_map(|w| w.parse().ok())
        .collect();
    let [a, alo, ahi, b, blo, bhi] = nums[..] else {
        panic!("not an estimate change: {detail}");
    };
    assert!(
        !(alo..=ahi).contains(&b) && !(blo..=bhi).contains(&a),
        "{detail}"
    );
}

/// The change lines of a changes.csv: (kind, row, detail).
fn change_records(path: &Path) -> Vec<(String, usize, String)> {
    let body = csv_body(path);
    let mut r = csv::Reader::from_reader(body.as_bytes());
    assert_eq!(
        r.headers().unwrap().iter().collect::<Vec<_>>(),
        ["kind", "row", "from_kg", "to_kg", "from_lb", "to_lb", "detail", "reason"]
    );
    r.records()
        .map(|x| {
            let x = x.unwrap();
            (x[0].to_string(), x[1].parse().unwrap(), x[6].to_string())
        })
        .collect()
}

#[test]
fn changes_csv_has_one_header_and_verdicts_first_and_no_statistic_that_is_not_a_criterion() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let old = tmp.path().join("old");
    assert!(chart(&data, &old, &[]).status.success());
    // A shorter sustainer burn changes estimates and verdicts, not the rigs.
    let data2 = small_data(&tmp.path().join("v2"), |_| {});
    let motors = std::fs::read_to_string(data2.join("sustainer-motors.csv")).unwrap();
    let burn: Vec<String> = motors
        .lines()
        .map(|l| l.replace(",1.1,", ",0.8,"))
        .collect();
    assert_ne!(
        burn.join("\n"),
        motors.trim_end(),
        "the sustainer data name a 1.1 s burn"
    );
    std::fs::write(data2.join("sustainer-motors.csv"), burn.join("\n") + "\n").unwrap();
    let new = tmp.path().join("new");
    let o = chart(&data2, &new, &["--compare", old.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let path = new.join("changes.csv");
    let text = std::fs::read_to_string(&path).unwrap();
    assert_eq!(text.matches("kind,row,").count(), 1, "one header: {text}");
    assert!(
        text.contains("# data: sustainer-motors.csv: sustainer burn time 1.1 → 0.8 s"),
        "the cause is named: {text}"
    );
    let records = change_records(&path);
    assert!(!records.is_empty(), "{text}");
    // P(Vi > 3 m/s) is reported by the validation but judged by no criterion.
    assert!(
        records.iter().all(|(_, _, d)| !d.contains("P(Vi > 3 m/s)")),
        "{text}"
    );
    let rank = |k: &str| match k {
        "verdict changed" => 0,
        "rig changed" => 1,
        "added" => 2,
        "removed" => 3,
        _ => 4,
    };
    let ranks: Vec<u8> = records.iter().map(|(k, _, _)| rank(k)).collect();
    let mut sorted = ranks.clone();
    sorted.sort_unstable();
    assert_eq!(
        ranks, sorted,
        "verdicts first, then rigs, then estimates: {text}"
    );
    // Estimates are listed only where each lies outside the other's interval.
    for (kind, _, detail) in &records {
        if kind == "estimate moved" {
            assert!(detail.contains("] → ") && detail.contains(" K"), "{detail}");
            assert!(detail.starts_with("P(Vi > 3.5 m/s) "), "{detail}");
            assert_beyond_both(detail);
        }
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    let changes_at = stdout.find("Changes against the previous chart").unwrap();
    let rows_at = stdout.find("Rows that do not pass").unwrap_or(usize::MAX);
    assert!(
        changes_at < rows_at,
        "the change report comes first: {stdout}"
    );
}

#[test]
fn charts_run_with_different_case_counts_say_so() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let old = tmp.path().join("old");
    assert!(chart(&data, &old, &[]).status.success());
    let new = tmp.path().join("new");
    let o = retrorig()
        .args([
            "chart",
            "--quiet",
            "--cases",
            "2000",
            "--data",
            data.to_str().unwrap(),
            "--out",
            new.to_str().unwrap(),
            "--compare",
            old.to_str().unwrap(),
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(new.join("changes.csv")).unwrap();
    assert!(
        text.contains("different case counts: the previous chart ran 4,032 cases per row and temperature, this one 2,048"),
        "{text}"
    );
    assert!(text.contains("sampling noise"), "{text}");
    // Same data: no data difference is claimed, and no rig changed.
    assert!(!text.contains("# data:"), "{text}");
    let records = change_records(&new.join("changes.csv"));
    assert!(records.iter().all(|(k, _, _)| k != "rig changed"), "{text}");
    // Sampling noise inside either interval is not a change.
    for (kind, _, detail) in &records {
        if kind == "estimate moved" {
            assert_beyond_both(detail);
        }
    }
    let pdf = common::pdftotext(&new.join("rigging-chart.pdf"));
    assert!(pdf.contains("different case counts"), "the PDF says so too");
}

/// One row number for a row everywhere: the chart CSV, validation.json, `tables` (text
/// and JSON), `lookup` (from the chart's CSV and JSON, text and JSON).
#[test]
fn rows_have_one_number_in_every_output() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    // Not `out`: lookup without --chart would read out/validation.json there.
    let out = tmp.path().join("chart-out");
    assert!(chart(&data, &out, &[]).status.success());
    let d = data.to_str().unwrap();
    let csv_path = out.join("rigging-chart.csv");
    let json_path = out.join("validation.json");
    let body = csv_body(&csv_path);
    let mut reader = csv::Reader::from_reader(body.as_bytes());
    assert_eq!(&reader.headers().unwrap()[0], "row");
    let csv_rows: Vec<csv::StringRecord> = reader.records().map(|r| r.unwrap()).collect();
    let json: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&json_path).unwrap()).unwrap();
    let run = |args: &[&str]| {
        let o = retrorig()
            .current_dir(tmp.path())
            .args(args)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        String::from_utf8(o.stdout).unwrap()
    };
    let tables: serde_json::Value =
        serde_json::from_str(&run(&["tables", "--json", "--data", d])).unwrap();
    let tables_text = run(&["tables", "--data", d]);
    let rig_lines: Vec<&str> = tables_text
        .split("Rigging chart")
        .nth(1)
        .unwrap()
        .lines()
        .skip(2)
        .collect();
    assert_eq!(csv_rows.len(), rig_lines.len());
    for (i, r) in csv_rows.iter().enumerate() {
        let n = i + 1;
        assert_eq!(&r[0], n.to_string(), "rigging-chart.csv");
        assert_eq!(json["rows"][i]["row"], n, "validation.json");
        assert_eq!(tables["rigging_rows"][i]["row"], n, "tables --json");
        assert_eq!(
            rig_lines[i].split_whitespace().next(),
            Some(n.to_string().as_str()),
            "tables"
        );
        // The row's lightest load; the card says "rig for row n, …" for a row that
        // passes and "row n, … DO NOT RIG" for one that does not.
        let weight = format!("{} kg", &r[3]);
        let said = format!("row {n}, ");
        for chart in [&csv_path, &json_path] {
            let c = chart.to_str().unwrap();
            // A row that does not pass exits 1 after its answer: the answer is read.
            let o = retrorig()
                .current_dir(tmp.path())
                .args(["lookup", &weight, "--chart", c, "--data", d])
                .output()
                .unwrap();
            let s = String::from_utf8_lossy(&o.stdout);
            assert!(s.contains(&said), "lookup --chart {c}: {s}");
            let o = retrorig()
                .current_dir(tmp.path())
                .args(["lookup", &weight, "--chart", c, "--data", d, "--json"])
                .output()
                .unwrap();
            let l: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
            assert_eq!(l["row"]["number"], n, "lookup --chart {c} --json");
        }
    }
}

/// The chart and lookup state a row's pounds one way, every weight the chart prints is
/// accepted by lookup, and the weight is echoed as given.
#[test]
fn lookup_takes_every_weight_the_chart_prints_and_says_it_as_given() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    // Not `out`: lookup without --chart would read out/validation.json there.
    let out = tmp.path().join("chart-out");
    assert!(chart(&data, &out, &[]).status.success());
    let d = data.to_str().unwrap();
    let csv_path = out.join("rigging-chart.csv");
    let body = csv_body(&csv_path);
    let rows: Vec<csv::StringRecord> = csv::Reader::from_reader(body.as_bytes())
        .records()
        .map(|r| r.unwrap())
        .collect();
    let pdf = common::pdftotext(&out.join("rigging-chart.pdf"));
    let lookup = |args: &[&str]| {
        retrorig()
            .current_dir(tmp.path())
            .args(args)
            .output()
            .unwrap()
    };
    for (i, r) in rows.iter().enumerate() {
        let (from_lb, to_lb) = (&r[1], &r[2]);
        let lb = format!("{}–{} lb", grouped(from_lb), grouped(to_lb));
        assert!(
            pdf.contains(&format!("{}–{}", grouped(from_lb), grouped(to_lb))),
            "{lb} in the PDF"
        );
        // The row's first printed weight, and for the last row its last one too.
        let mut weights = vec![format!("{from_lb} lb")];
        if i + 1 == rows.len() {
            weights.push(format!("{to_lb} lb"));
        }
        for w in weights {
            let o = lookup(&[
                "lookup",
                &w,
                "--chart",
                csv_path.to_str().unwrap(),
                "--data",
                d,
            ]);
            let s = String::from_utf8_lossy(&o.stdout);
            assert!(
                s.lines().next().unwrap_or("").ends_with(&format!("({lb})")),
                "{w}: {s}"
            );
        }
    }
    let o = lookup(&[
        "lookup",
        "2769.99 kg",
        "--chart",
        csv_path.to_str().unwrap(),
        "--data",
        d,
    ]);
    let s = String::from_utf8_lossy(&o.stdout);
    assert!(s.starts_with("Load 2,769.99 kg ("), "{s}");
}

/// `--estimator tail` carries the judgements the first look leaves open on by
/// importance sampling: those judgements say so, rest on more cases than the first
/// look, keep bounds that agree with their verdict, and the chart is the same bytes
/// whatever the thread count.
#[test]
fn the_tail_estimator_goes_on_where_the_first_look_is_open() {
    let tmp = tempfile::tempdir().unwrap();
    let data = small_data(tmp.path(), |_| {});
    let (a, b) = (tmp.path().join("a"), tmp.path().join("b"));
    for (out, threads) in [(&a, "1"), (&b, "2")] {
        let o = chart(&data, out, &["--estimator", "tail", "--threads", threads]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    for f in ["rigging-chart.csv", "validation.json", "rigging-chart.pdf"] {
        assert_eq!(
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
            "{f}"
        );
    }
    let v: serde_json::Value =
        serde_json::from_slice(&std::fs::read(a.join("validation.json")).unwrap()).unwrap();
    let mut weighted = 0;
    for r in v["rows"].as_array().unwrap() {
        for t in r["temperatures"].as_array().unwrap() {
            let j = &t["judgements"][0];
            let [lo, hi] = [
                j["bounds"][0].as_f64().unwrap(),
                j["bounds"][1].as_f64().unwrap(),
            ];
            let m = j["max_fraction"].as_f64().unwrap();
            match j["verdict"].as_str().unwrap() {
                "pass" => assert!(hi <= m + 1e-9, "{j}"),
                "fail" => assert!(lo >= m - 1e-9, "{j}"),
                _ => assert!(lo <= m && hi >= m, "{j}"),
            }
            if j["method"] != "plain" {
                weighted += 1;
                assert!(
                    j["cases"].as_u64().unwrap() > t["cases"].as_u64().unwrap(),
                    "{j}"
                );
            }
        }
    }
    // The small chart's last row is open at its first look at 311 K (the snapshot of
    // validation.json: 14272 cases, weighted), so at least one judgement went on weighted.
    assert!(weighted >= 1);
}

/// A chart made from data marked not for rigging (what `design --suggest` publishes)
/// says so on every page in a banner, in every row's instruction in the PDF, CSV and
/// validation.json, and its title page still fits on one page; the footer gives the
/// provenance whole even with the longest seed.
#[test]
fn a_chart_not_for_rigging_says_so_on_every_page_and_row() {
    let tmp = tempfile::tempdir().unwrap();
    let why = "a catalogue changed by a test: a 5 kN primary motor added to primary-motors.csv, which no maker has been asked for; for study of what such a motor would change, and nothing else";
    let data = small_data(tmp.path(), |s| s["not_for_rigging"] = why.into());
    let out = tmp.path().join("out");
    let seed = u64::MAX.to_string();
    let o = chart(&data, &out, &["--seed", &seed]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let pdf = common::pdftotext(&out.join("rigging-chart.pdf"));
    let pages: Vec<&str> = pdf
        .split('\u{c}')
        .filter(|p| !p.trim().is_empty())
        .collect();
    assert!(pages.len() > 2, "{}", pages.len());
    let words = |t: &str| t.split_whitespace().collect::<Vec<_>>().join(" ");
    for (i, page) in pages.iter().enumerate() {
        let text = words(page);
        assert!(
            text.starts_with("NOT FOR RIGGING — study only"),
            "page {}: {text}",
            i + 1
        );
        // The footer whole: the seed and the template hash are not cut.
        let footer = page
            .lines()
            .rfind(|l| !l.trim().is_empty())
            .unwrap_or_default();
        assert!(
            footer.contains(&format!("seed {seed} · data ")),
            "page {}: {footer}",
            i + 1
        );
        assert!(!footer.contains('…'), "page {}: {footer}", i + 1);
    }
    // The title page gives the reason and fits: its standard notes are on it, and the
    // next page is the first chart page.
    let title = words(pages[0]);
    assert!(
        title.contains(&format!("NOT FOR RIGGING: {why}")),
        "{title}"
    );
    assert!(title.contains("Standard notes"), "{title}");
    assert!(words(pages[1]).contains("Rigging chart — "), "{}", pages[1]);
    // Every row's instruction, wherever a rigger could read one row alone.
    let v: Value =
        serde_json::from_slice(&std::fs::read(out.join("validation.json")).unwrap()).unwrap();
    let rows = v["rows"].as_array().unwrap();
    for r in rows {
        assert_eq!(r["instruction"], "NOT FOR RIGGING", "{}", r["row"]);
    }
    let csv = std::fs::read_to_string(out.join("rigging-chart.csv")).unwrap();
    let body: String = csv
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| format!("{l}\n"))
        .collect();
    let mut reader = csv::Reader::from_reader(body.as_bytes());
    let k = reader
        .headers()
        .unwrap()
        .iter()
        .position(|h| h == "instruction")
        .unwrap();
    let instructions: Vec<String> = reader
        .records()
        .map(|r| r.unwrap()[k].to_string())
        .collect();
    assert_eq!(instructions.len(), rows.len());
    assert!(
        instructions.iter().all(|i| i == "NOT FOR RIGGING"),
        "{instructions:?}"
    );
    // On the chart pages: the banner's, and one in each row's Result cell (set on
    // two lines, "NOT FOR" over "RIGGING", above the verdict).
    let chart_pages: Vec<String> = pages[1..]
        .iter()
        .map(|p| words(p))
        .filter(|p| p.contains("Rigging chart — "))
        .collect();
    assert_eq!(
        chart_pages
            .iter()
            .map(|p| p.matches("RIGGING").count())
            .sum::<usize>(),
        chart_pages.len() + rows.len(),
        "{chart_pages:?}"
    );
    // Read back, the mark holds: lookup gives no rig from it.
    let o = retrorig()
        .args(["lookup", "3000", "kg", "--chart"])
        .arg(out.join("validation.json"))
        .arg("--data")
        .arg(&data)
        .output()
        .unwrap();
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(o.stdout.is_empty());
    assert!(String::from_utf8_lossy(&o.stderr).contains("not for rigging"));
}
