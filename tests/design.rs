//! The design: what it keeps, what it cannot hide, what it promises, and the chart it
//! writes. Each test designs a narrow mass range of the default catalogue (a test data
//! directory whose `system.json` is edited), with few cases, so that it runs in
//! seconds.

use std::fs;
use std::path::{Path, PathBuf};

use retrorig::data::design_space::Objective;
use retrorig::data::{Catalogue, Dataset};
use retrorig::design::floor::RowFloor;
use retrorig::design::run::{design, DesignCaseBudget, Designed};
use retrorig::model::descent::SlopeForm;
use retrorig::montecarlo::sampling::SamplingDesign;
use retrorig::solver::{pack_rig, parachute_clusters, solve, standard_v0, v0_in_band, Tables};
use retrorig::verdict::validate::{row_loads, validate_rows, ValidationPlan, Verdict};
use serde_json::Value;

mod common;
use common::DATA_FILES as FILES;

fn data_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("data")
}

/// The light data (2770–3061 kg) with `edit` applied to `system.json`.
fn data_with(edit: impl FnOnce(&mut Value)) -> tempfile::TempDir {
    common::light_data_with(edit)
}

fn plan(cases: u64, seed: u64, data: &Dataset) -> ValidationPlan {
    ValidationPlan {
        estimator: retrorig::verdict::validate::Estimator::Plain,
        cases,
        max_cases: 16 * cases,
        error_rate: data.catalogue.system().acceptance.error_rate,
        seed,
        design: SamplingDesign::Random,
        temperatures_k: data.catalogue.system().environment.temperatures_k.clone(),
        slope_form: SlopeForm::Corrected,
    }
}

fn designed(dir: &Path, cases: u64, seed: u64) -> (Dataset, Tables, Designed) {
    let data = Dataset::load_dir(dir).expect("test data loads");
    let tables = solve(&data.catalogue, data.catalogue.system().min_mass_kg).expect("solves");
    let plan = plan(cases, seed, &data);
    let d = design(
        &data,
        &tables,
        &plan,
        DesignCaseBudget::for_cases(cases),
        None,
        &|| {},
    );
    (data, tables, d)
}

/// A criterion relaxed until the solver's own rigs pass.
fn relaxed(sys: &mut Value) {
    sys["acceptance"]["criteria"][0]["max_fraction"] = 0.25.into();
}

#[test]
fn a_rig_that_already_passes_is_kept() {
    // No change for nothing: where the solver's rig passes, the design keeps it, the
    // rows are the solver's and nothing is listed as changed.
    let dir = data_with(relaxed);
    let (_, tables, d) = designed(dir.path(), 2000, 1);
    assert_eq!(d.rows.len(), tables.rigging_rows.len());
    for (row, solver) in d.rows.iter().zip(&tables.rigging_rows) {
        assert_eq!(row.result.verdict, Verdict::Pass);
        assert_eq!(&row.result.row, solver);
        assert!(row.design.changes.is_empty(), "{:?}", row.design.changes);
        // Only the solver's rig was tried.
        assert_eq!(row.design.candidates_tried, 1);
    }
}

#[test]
fn rows_that_cannot_pass_are_failed_with_their_best_rig_and_nothing_hidden() {
    // At most 0.01 % above 3.5 m/s on the upper bound of the 95 % interval: no rig of
    // the space gets there with a few thousand cases, so every row fails — kept in the
    // chart with its best rig, where and by how much.
    let dir = data_with(|s| s["acceptance"]["criteria"][0]["max_fraction"] = 0.0001.into());
    let (data, tables, d) = designed(dir.path(), 2000, 1);
    assert!(!d.rows.is_empty());
    assert_eq!(
        d.rows.first().map(|r| r.result.row.from_kg),
        Some(tables.min_mass_kg)
    );
    assert_eq!(
        d.rows.last().map(|r| r.result.row.to_kg),
        Some(tables.max_mass_kg)
    );
    for r in &d.rows {
        assert_ne!(
            r.result.verdict,
            Verdict::Pass,
            "{}–{}",
            r.result.row.from_kg,
            r.result.row.to_kg
        );
        assert!(!r.result.reasons.is_empty());
        let m = &r.design.margins[0];
        assert!(m.margin < 0.0, "{m:?}");
        assert!(data
            .catalogue
            .system()
            .environment
            .temperatures_k
            .contains(&m.worst_temperature_k));
        assert!(r.design.candidates_tried > 1, "the space was searched");
    }
}

#[test]
fn a_row_that_does_not_pass_names_the_bound_it_sits_on_and_how_it_fails() {
    // A sustainer window of 0 G keeps the solver's sustainer only: every row's
    // sustainer then sits on both edges of its window while the motors make packs on
    // either side, and a row that fails must say so. Its failure is described at the
    // temperature of its least margin, from landings of its own above the limit.
    use retrorig::design::held_back::BoundKind;
    use retrorig::design::why::DIAGNOSIS_CASES;
    let dir = data_with(|s| {
        s["acceptance"]["criteria"][0]["max_fraction"] = 0.0001.into();
        s["design"]["sustainer"]["ratio_within_g"] = 0.0.into();
    });
    let (_, _, d) = designed(dir.path(), 2000, 1);
    assert!(d.rows.iter().any(|r| r.result.verdict != Verdict::Pass));
    for r in &d.rows {
        let Some(h) = &r.design.held_back else {
            assert_eq!(
                r.result.verdict,
                Verdict::Pass,
                "a row not passing is explained"
            );
            continue;
        };
        assert_ne!(r.result.verdict, Verdict::Pass, "only rows not passing");
        assert!(
            h.bounds
                .iter()
                .any(|b| b.kind() == BoundKind::SustainerWindowOnly),
            "{:?}",
            h.bounds
        );
        let f = &h.failure;
        let least = r
            .design
            .margins
            .iter()
            .min_by(|a, b| a.margin.total_cmp(&b.margin))
            .expect("a margin");
        assert_eq!(f.temperature_k, least.worst_temperature_k);
        assert_eq!(f.cases, DIAGNOSIS_CASES);
        // The row fails against 0.01 %: its landings above the limit are many, and
        // every one of them is in exactly one mode.
        assert!(f.exceeding > 0, "{f:?}");
        assert_eq!(f.modes.iter().map(|m| m.cases).sum::<u64>(), f.exceeding);
        assert_eq!(f.mode, f.modes.first().map(|m| m.mode));
        for s in &f.shifts {
            assert!(s.shift_sd.abs() >= 4.0 * s.standard_error_sd, "{s:?}");
        }
    }
}

#[test]
fn a_row_no_bound_held_names_its_primary_families() {
    // The solver's cluster only, per-row settings over the whole ranges and a
    // sustainer window of 0.3 G: on these data and seed the two rows' best rigs sit
    // inside every window and range (the test says so rather than passing quietly
    // when a bound holds them), and against 0.01 % neither passes. Each then names
    // the primary families its search screened — the row's rig with each pack nearest
    // the target, its own among them — at the temperature where most of their
    // landings are above the limit.
    use retrorig::design::why::{BALANCE_CASES, MAX_FAMILIES};
    let dir = data_with(|s| {
        s["acceptance"]["criteria"][0]["max_fraction"] = 0.0001.into();
        s["design"]["sustainer"]["ratio_within_g"] = 0.3.into();
        s["design"]["parachutes"] = serde_json::json!({ "any_in_band": false });
        for k in ["probe_length_m", "delay_s"] {
            if let Some(m) = s["design"][k].as_object_mut() {
                m.remove("distinct");
            }
        }
    });
    let (data, _, d) = designed(dir.path(), 1000, 1);
    let temps = &data.catalogue.system().environment.temperatures_k;
    let unbound: Vec<_> = d
        .rows
        .iter()
        .filter_map(|r| r.design.held_back.as_ref().map(|h| (r, h)))
        .filter(|(_, h)| h.bounds.is_empty())
        .collect();
    assert!(!unbound.is_empty(), "a row no bound held");
    for (r, h) in unbound {
        let f = &h.families;
        assert!(!f.is_empty() && f.len() <= MAX_FAMILIES, "{f:?}");
        assert_eq!(f.iter().filter(|x| x.own).count(), 1, "its own primary");
        assert!(f.windows(2).all(|w| w[0].thrust_kn < w[1].thrust_kn));
        for x in f {
            let w = &x.worst;
            assert!(temps.contains(&w.temperature_k), "{w:?}");
            assert_eq!(w.cases, BALANCE_CASES);
            assert!((0.0..=1.0).contains(&w.share), "{w:?}");
            assert_eq!(w.modes.iter().map(|m| m.cases).sum::<u64>(), w.exceeding);
            assert_eq!(w.limit_mps, h.failure.limit_mps);
        }
        let own = f.iter().find(|x| x.own).map(|x| x.thrust_kn);
        assert_eq!(own, Some(r.result.row.primary.thrust_kn));
        assert_eq!(h.families_words().len(), f.len() + 1);
    }
}

#[test]
fn every_designed_verdict_reproduces_on_another_seed() {
    // The chart's rows are re-validated by the chart's validation with a seed neither
    // the search nor the confirmation used. Each exceedance agrees with the design's
    // within 4 standard errors of the difference of two independent estimates (a
    // false alarm about once in 16,000 comparisons), and no passing row turns into a
    // clear failure (its new lower bound above the limit).
    let dir = data_with(|_| {});
    let (data, _, d) = designed(dir.path(), 4000, 1);
    let rows: Vec<_> = d.rows.iter().map(|r| r.result.row.clone()).collect();
    let sys = data.catalogue.system();
    let again = validate_rows(
        &data.scenario,
        &rows,
        &sys.environment,
        &sys.acceptance,
        &plan(4000, 77, &data),
        &|| {},
    );
    assert!(
        d.rows.iter().any(|r| r.result.verdict == Verdict::Pass),
        "something passes"
    );
    for (first, second) in d.rows.iter().map(|r| &r.result).zip(&again) {
        for (a, b) in first.temperatures.iter().zip(&second.temperatures) {
            let (ja, jb) = (&a.judgements[0], &b.judgements[0]);
            let (na, nb) = (a.summary.cases as f64, b.summary.cases as f64);
            let p = (ja.fraction * na + jb.fraction * nb) / (na + nb);
            let se = (p * (1.0 - p) * (1.0 / na + 1.0 / nb)).sqrt().max(1e-12);
            assert!(
                (ja.fraction - jb.fraction).abs() <= 4.0 * se,
                "{}–{} kg at {} K: {} vs {}",
                first.row.from_kg,
                first.row.to_kg,
                a.summary.temperature_k,
                ja.fraction,
                jb.fraction
            );
        }
        if first.verdict == Verdict::Pass {
            assert_ne!(
                second.verdict,
                Verdict::Fail,
                "{}–{} kg",
                first.row.from_kg,
                first.row.to_kg
            );
        }
    }
}

#[test]
fn the_chart_covers_the_range_inside_the_design_space() {
    let dir = data_with(|_| {});
    let (data, tables, d) = designed(dir.path(), 2000, 3);
    let cat: &Catalogue = &data.catalogue;
    let sys = cat.system();
    let space = &sys.design;
    // Contiguous rows from the lightest to the heaviest load.
    let mut reached = tables.min_mass_kg;
    for r in &d.rows {
        let row = &r.result.row;
        assert_eq!(row.from_kg, reached, "contiguous");
        assert!(row.to_kg > row.from_kg);
        reached = row.to_kg;
        // No row is narrower than the floor: min_row_kg and the scale's resolution
        // (a solver row narrower than it is joined to a neighbour).
        assert!(
            RowFloor::of(sys).allows(row.from_kg, row.to_kg),
            "{}–{}",
            row.from_kg,
            row.to_kg
        );
        if row.from_kg != r.design.solver_rig.from_kg || row.to_kg != r.design.solver_rig.to_kg {
            assert!(
                row.from_kg.fract() == 0.0 && row.to_kg.fract() == 0.0,
                "whole kg"
            );
        }
        // Settings from the field sets (the probe's marks, the fuze's delays) or the
        // system's own.
        let probes = space.probe_length_m.with(sys.probe_length_m);
        let delays = space.delay_s.with(sys.delay_s);
        assert!(
            probes.contains(&row.probe_length_m),
            "{}",
            row.probe_length_m
        );
        assert!(delays.contains(&row.delay_s), "{}", row.delay_s);
        // The cluster is in the band at both ends, or the solver's.
        let band = &sys.descent_velocity;
        assert!(parachute_clusters(cat).contains(&row.parachutes));
        assert!(
            row.parachutes == r.design.solver_rig.parachutes
                || (v0_in_band(band, standard_v0(row.from_kg, row.parachutes.drag_area_m2))
                    && v0_in_band(band, standard_v0(row.to_kg, row.parachutes.drag_area_m2)))
        );
        // Every pack is a combination the pack rules allow, within the ratio window
        // or the solver's.
        for (pack, rig, solver, window) in [
            (
                cat.primary(),
                &row.primary,
                &r.design.solver_rig.primary,
                space.primary.ratio_within_g,
            ),
            (
                cat.sustainer(),
                &row.sustainer,
                &r.design.solver_rig.sustainer,
                space.sustainer.ratio_within_g,
            ),
        ] {
            let n = (rig.thrust_kn * 1e3).round() as i64;
            let combo = pack
                .combination(n)
                .expect("realisable under the pack rules");
            assert_eq!(&pack_rig(pack, &combo), rig);
            let g = retrorig::model::units::G;
            let within = (n as f64 / (row.to_kg * g) - pack.target_ratio_g) >= -window - 1e-9
                && (n as f64 / (row.from_kg * g) - pack.target_ratio_g) <= window + 1e-9;
            assert!(
                rig == solver || within,
                "{} kN for {}–{}",
                rig.thrust_kn,
                row.from_kg,
                row.to_kg
            );
        }
    }
    assert_eq!(reached, tables.max_mass_kg);
    assert_eq!(space.objective.first(), Some(&Objective::Rows));
}

/// `retrorig design` on `data` into `out` with `threads` workers (small budget).
fn run_design(data: &Path, out: &Path, threads: usize) -> std::process::Output {
    let (data, out) = (data.to_str().expect("utf-8"), out.to_str().expect("utf-8"));
    let threads = threads.to_string();
    let args = [
        "design",
        "--data",
        data,
        "--out",
        out,
        "--cases",
        "1000",
        "--max-cases",
        "8000",
        "--seed",
        "5",
        "--threads",
        &threads,
        "--quiet",
    ];
    common::retrorig().args(args).output().expect("runs")
}

#[test]
fn same_seed_same_bytes_whatever_the_thread_count() {
    let dir = data_with(|_| {});
    let (one, two) = (
        tempfile::tempdir().expect("out"),
        tempfile::tempdir().expect("out"),
    );
    for (out, threads) in [(&one, 1), (&two, 2)] {
        let o = run_design(dir.path(), out.path(), threads);
        assert!(
            o.status.success(),
            "design with {threads} threads: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert_eq!(
            String::from_utf8_lossy(&o.stdout).matches("wrote ").count(),
            0,
            "--quiet lists no files"
        );
    }
    for name in [
        "design.json",
        "validation.json",
        "rigging-chart.csv",
        "rigging-chart.pdf",
    ] {
        let x = fs::read(one.path().join(name)).expect("written");
        let y = fs::read(two.path().join(name)).expect("written");
        assert!(x == y, "{name} differs between 1 and 2 threads");
    }
    // design.json holds, per row, both rigs, the changes, the margins and the spending.
    let v: Value = serde_json::from_slice(&fs::read(one.path().join("design.json")).expect("read"))
        .expect("json");
    for key in [
        "provenance",
        "search_seed",
        "space",
        "budget",
        "totals",
        "rows",
    ] {
        assert!(v.get(key).is_some(), "{key}");
    }
    let row = &v["rows"][0];
    for key in [
        "solver_rig",
        "rig",
        "changes",
        "margins",
        "candidates_tried",
        "search_cases",
        "confirmation_cases",
    ] {
        assert!(row.get(key).is_some(), "{key}");
    }
    design_page_tells_what_changed_and_spent(&one.path().join("rigging-chart.pdf"), &v);
    // The chart's rows are the design's rows.
    let chart: Value =
        serde_json::from_slice(&fs::read(one.path().join("validation.json")).expect("read"))
            .expect("json");
    assert_eq!(
        chart["rows"].as_array().map(Vec::len),
        v["rows"].as_array().map(Vec::len)
    );
}

/// The design page says what the design spent and lists every changed row with what
/// changed, in the figures of `design.json` (`record`).
fn design_page_tells_what_changed_and_spent(pdf: &Path, record: &Value) {
    let text = common::pdftotext(pdf);
    let page = text
        .split('\u{c}')
        .skip_while(|p| !p.contains("Design space and search budget"))
        .collect::<Vec<_>>()
        .join("\n");
    assert!(!page.is_empty(), "the PDF has a design page");
    let t = &record["totals"];
    let count = |key: &str| retrorig::output::wording::count(t[key].as_u64().expect("count"));
    for (label, key) in [
        ("Candidates tried", "candidates_tried"),
        ("Search cases", "search_cases"),
        ("Confirmation cases", "confirmation_cases"),
    ] {
        let line = page
            .lines()
            .find(|l| l.trim_start().starts_with(label))
            .unwrap_or_else(|| panic!("{label} on the design page"));
        assert!(line.contains(&count(key)), "{line} ≠ {}", count(key));
    }
    let rows = record["rows"].as_array().expect("rows");
    let flat: String = page.split_whitespace().collect::<Vec<_>>().join(" ");
    let mut listed = 0;
    for (i, row) in rows.iter().enumerate() {
        let changes: Vec<&str> = row["changes"]
            .as_array()
            .expect("changes")
            .iter()
            .filter_map(Value::as_str)
            .collect();
        let title = format!("Row {} ·", i + 1);
        if changes.is_empty() {
            assert!(!flat.contains(&title), "unchanged row {} listed", i + 1);
            continue;
        }
        listed += 1;
        let at = flat
            .find(&title)
            .unwrap_or_else(|| panic!("changed row {} listed", i + 1));
        assert!(
            flat[at..].contains(&changes.join("; ")),
            "row {}: {:?}",
            i + 1,
            changes
        );
    }
    assert_eq!(Some(listed), t["rows_changed"].as_u64().map(|n| n as usize));
}

#[test]
fn a_setting_held_for_the_chart_is_one_value_in_every_row() {
    // The older `per_row: false` is a budget of one value.
    let dir = data_with(|s| {
        s["design"]["probe_length_m"] =
            serde_json::json!({"from": 2.6, "to": 4.4, "step": 0.1, "per_row": false});
    });
    let (_, _, d) = designed(dir.path(), 1000, 2);
    let held = d.settings.probe_lengths_m.clone();
    assert_eq!(held.len(), 1, "{held:?}");
    assert!(d
        .rows
        .iter()
        .all(|r| r.result.row.probe_length_m == held[0]));
    // The free design it was chosen from is spent all the same.
    assert!(d.exploration_cases > 0);
    // The trade-off runs from the chart's budget to per row.
    assert_eq!(d.tradeoff.first().and_then(|t| t.probe_lengths), Some(1));
    assert!(d.tradeoff.last().is_some_and(|t| t.probe_lengths.is_none()));
}

#[test]
fn bad_design_values_are_refused_with_line_and_key() {
    let text = fs::read_to_string(data_dir().join("system.json")).expect("read");
    for (from, to, key) in [
        (
            "\"step\": 0.1",
            "\"step\": -0.1",
            "design.probe_length_m.step",
        ),
        (
            "\"distinct\": 3 }",
            "\"distinct\": 0 }",
            "design.probe_length_m.distinct",
        ),
        (
            "\"min_row_kg\": 10",
            "\"min_row_kg\": 0",
            "design.min_row_kg",
        ),
        (
            "\"ratio_within_g\": 1.5",
            "\"ratio_within_g\": \"wide\"",
            "design.primary.ratio_within_g",
        ),
        (
            "[\"rows\", \"motors\"",
            "[\"motors\", \"rows\"",
            "design.objective",
        ),
        (
            "\"up_to_cut\": 0.75",
            "\"up_to_cut\": 1.5",
            "design.suggest[8].up_to_cut",
        ),
        (
            "\"up_to_cut\": 0.75, \"probes\": 4",
            "\"up_to_cut\": 0.75, \"refine\": 4",
            "design.suggest[8].refine",
        ),
        (
            "\"step\": 5 }, \"refine\": 3",
            "\"step\": 5 }, \"refine\": 13",
            "design.suggest[5].refine",
        ),
        (
            "\"diameter_m\": { \"from\": 7,",
            "\"diameter_m\": { \"from\": -7,",
            "design.suggest[7].diameter_m.from",
        ),
        (
            "\"up_to_g\": 0.45, \"probes\": 4",
            "\"up_to_g\": 0.45, \"probes\": 2.5",
            "design.suggest[0].probes",
        ),
        (
            "\"up_to_g\": 1.5, \"probes\": 4",
            "\"factor\": 1.5, \"probes\": 4",
            "design.suggest[1].factor",
        ),
        (
            "\"up_to_marks\": 8, \"probes\": 3",
            "\"up_to_marks\": 2.5, \"probes\": 3",
            "design.suggest[2].up_to_marks",
        ),
        (
            "\"up_to_marks\": 6, \"probes\": 3",
            "\"up_to_marks\": 0, \"probes\": 3",
            "design.suggest[3].up_to_marks",
        ),
        (
            "\"up_to_marks\": 6, \"probes\": 3",
            "\"up_to_g\": 6, \"probes\": 3",
            "design.suggest[3].up_to_g",
        ),
        (
            "\"up_to_cut\": 0.5, \"probes\": 3",
            "\"up_to_cut\": 1, \"probes\": 3",
            "design.suggest[4].up_to_cut",
        ),
    ] {
        assert!(text.contains(from), "{from}");
        let changed = text.replacen(from, to, 1);
        let line = changed[..changed.find(to).expect("edited")]
            .matches('\n')
            .count()
            + 1;
        let dir = tempfile::tempdir().expect("temp dir");
        for name in FILES {
            fs::copy(data_dir().join(name), dir.path().join(name)).expect("copy");
        }
        fs::write(dir.path().join("system.json"), &changed).expect("write");
        let e = Catalogue::load_dir(dir.path())
            .expect_err("refused")
            .to_string();
        assert!(
            e.starts_with(&format!("system.json:{line}: {key}: ")),
            "{e}"
        );
        assert_eq!(e.lines().count(), 1, "{e}");
    }
    // Without a design section the embedded one applies.
    let mut sys: Value = serde_json::from_str(&text).expect("json");
    sys.as_object_mut().map(|o| o.remove("design"));
    let dir = tempfile::tempdir().expect("temp dir");
    for name in FILES {
        fs::copy(data_dir().join(name), dir.path().join(name)).expect("copy");
    }
    fs::write(dir.path().join("system.json"), sys.to_string()).expect("write");
    let loaded = Catalogue::load_dir(dir.path()).expect("loads without a design section");
    let embedded = Catalogue::embedded().expect("embedded");
    assert_eq!(loaded.system().design, embedded.system().design);
}

#[test]
fn the_design_command_writes_the_chart_and_fails_strictly() {
    let dir = data_with(|s| s["acceptance"]["criteria"][0]["max_fraction"] = 0.0001.into());
    let out = tempfile::tempdir().expect("out");
    let o = common::on_data(
        "design",
        dir.path(),
        out.path(),
        &["--cases", "1000", "--seed", "3", "--quiet", "--strict"],
    );
    assert_eq!(
        o.status.code(),
        Some(1),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    for name in [
        "design.json",
        "validation.json",
        "rigging-chart.csv",
        "rigging-chart.pdf",
    ] {
        assert!(out.path().join(name).exists(), "{name}");
    }
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(stdout.contains("DO NOT RIG"), "{stdout}");
}

/// `retrorig lookup WEIGHT` with `args`, run where no `out/validation.json` lies about.
fn lookup(args: &[&str]) -> std::process::Output {
    common::retrorig()
        .args(["lookup"].iter().chain(args))
        .output()
        .expect("runs")
}

#[test]
fn lookup_answers_from_the_chart_the_rigger_holds_and_warns_on_a_row_that_does_not_pass() {
    // A relaxed criterion: every row of the small chart passes (the solver's rig is kept).
    let easy = data_with(|s| s["acceptance"]["criteria"][0]["max_fraction"] = 0.25.into());
    let out = tempfile::tempdir().expect("out");
    assert!(run_design(easy.path(), out.path(), 2).status.success());
    let data = easy.path().to_str().expect("utf-8");
    for file in ["validation.json", "rigging-chart.csv"] {
        let chart = out.path().join(file);
        let o = lookup(&[
            "3000",
            "kg",
            "--chart",
            chart.to_str().expect("utf-8"),
            "--data",
            data,
        ]);
        let s = String::from_utf8_lossy(&o.stdout);
        assert_eq!(o.status.code(), Some(0), "{file}: {s}");
        assert!(
            s.contains("Verdict:     PASS") && s.contains("upper bound"),
            "{file}: {s}"
        );
    }
    // An impossible criterion: the row is FAIL or UNDECIDED, and lookup says DO NOT
    // RIG on stdout with the figure that decided it and what to do instead, shows no
    // rig to rig, and exits 1 with one line on stderr.
    let hard = data_with(|s| s["acceptance"]["criteria"][0]["max_fraction"] = 0.0001.into());
    let out = tempfile::tempdir().expect("out");
    run_design(hard.path(), out.path(), 2);
    let chart = out.path().join("validation.json");
    let chart = chart.to_str().expect("utf-8");
    let hard_data = hard.path().to_str().expect("utf-8");
    let o = lookup(&["3000", "kg", "--chart", chart, "--data", hard_data]);
    let err = String::from_utf8_lossy(&o.stderr);
    let s = String::from_utf8_lossy(&o.stdout);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(err.contains("DO NOT RIG"), "{err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{err}");
    assert!(
        s.contains("DO NOT RIG:") && s.contains("Instead:") && s.contains("engineering authority"),
        "{s}"
    );
    // The deciding figure: the lower bound of a FAIL, both bounds of an UNDECIDED.
    assert!(
        s.contains("(lower bound, over the") || s.contains("(bounds either side of"),
        "{s}"
    );
    assert!(!s.contains("Parachutes:") && !s.contains("Primary:"), "{s}");
    // A chart made from other data is refused, naming the file that differs.
    let o = lookup(&["3000", "kg", "--chart", chart, "--data", data]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("--chart") && err.contains("system.json"),
        "{err}"
    );
    // Without a chart there is no answer: nothing on stdout, exit 1, and how to make
    // or pass one.
    let o = lookup(&["3000", "kg", "--data", data]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(o.stdout.is_empty());
    assert!(
        err.contains("retrorig design") && err.contains("--chart"),
        "{err}"
    );
}

/// The designed chart's claim counts every confirmation made on the chart's random
/// numbers — of the rigs kept and of those set aside — and with `acceptance.family:
/// chart` every printed verdict is made at the error rate shared among all of them, so
/// the family-wise bound is the data's error rate.
#[test]
fn the_design_counts_every_confirmation_in_its_claim() {
    for family in ["per_judgement", "chart"] {
        let dir = data_with(|s| {
            relaxed(s);
            s["acceptance"]["family"] = family.into();
        });
        let (data, _, d) = designed(dir.path(), 2000, 1);
        let p = plan(2000, 1, &data);
        let claim = d.claim(&data, &p);
        let temps = p.temperatures_k.len() as u64;
        let confirmations: u64 = d.rows.iter().map(|r| r.design.confirmations as u64).sum();
        // Every confirmation judges each of its row's loads (at least two: its ends).
        assert!(d.loads_confirmed >= 2 * confirmations, "{family}");
        let sys = data.catalogue.system();
        let loads: u64 = d
            .rows
            .iter()
            .map(|r| row_loads(&r.result.row, &sys.environment, sys.acceptance.loads).len() as u64)
            .sum();
        assert_eq!(claim.judgements, loads * temps, "{family}");
        assert_eq!(claim.judgements_made, d.loads_confirmed * temps, "{family}");
        match family {
            "chart" => {
                let per = 0.025 / claim.judgements_made as f64;
                assert!((claim.per_judgement_error_rate - per).abs() < 1e-15);
                assert!((claim.family_wise_bound - 0.025).abs() < 1e-12);
                // Every PASS printed passed at that rate: its upper bound is under the
                // limit at the stricter level.
                for r in &d.rows {
                    for t in &r.result.temperatures {
                        // Every load's judgement, not only the deciding one's.
                        assert!(!t.loads.is_empty());
                        for j in t.loads.iter().map(|l| &l.judgements[0]) {
                            let again = retrorig::verdict::validate::judgement(
                                &data.catalogue.system().acceptance.criteria[0],
                                per,
                                j.cases,
                                (j.fraction * j.cases as f64).round() as u64,
                            );
                            assert_eq!(again.verdict, j.verdict, "{t:?}");
                        }
                    }
                }
            }
            _ => assert_eq!(claim.per_judgement_error_rate, 0.025),
        }
    }
}

/// A design given the chart it replaces keeps what passed: the same catalogue with
/// every level window shut (the solver's packs only) passes fewer weights on its own;
/// designed with `--compare` the first chart, each of that chart's passing rigs whose
/// weights it lost is confirmed again on its stream and put back where it passes, the
/// rest named with why — and the comparison says which weights were lost.
#[test]
fn a_design_keeps_the_rigs_that_passed_in_the_chart_it_replaces() {
    let free = |s: &mut Value| {
        for k in ["probe_length_m", "delay_s"] {
            if let Some(m) = s["design"][k].as_object_mut() {
                m.remove("distinct");
            }
        }
    };
    let wide = data_with(free);
    let shut = data_with(|s| {
        free(s);
        s["design"]["primary"] = serde_json::json!({ "ratio_within_g": 0.0 });
        s["design"]["sustainer"] = serde_json::json!({ "ratio_within_g": 0.0 });
        s["design"]["parachutes"] = serde_json::json!({ "any_in_band": false });
    });
    let run = |data: &Path, out: &Path, extra: &[&str]| {
        common::on_data(
            "design",
            data,
            out,
            &[&["--cases", "2000", "--seed", "5"], extra].concat(),
        )
    };
    let kg_not = |out: &Path| -> f64 {
        let v: Value =
            serde_json::from_slice(&fs::read(out.join("validation.json")).unwrap()).unwrap();
        v["rows"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|r| r["verdict"] != "pass")
            .map(|r| r["to_kg"].as_f64().unwrap() - r["from_kg"].as_f64().unwrap())
            .sum()
    };
    let tmp = tempfile::tempdir().unwrap();
    let (a, alone, kept) = (
        tmp.path().join("a"),
        tmp.path().join("alone"),
        tmp.path().join("kept"),
    );
    let o = run(wide.path(), &a, &["--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let o = run(shut.path(), &alone, &["--quiet"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(
        kg_not(&alone) > kg_not(&a),
        "the shut space loses weight on its own: {} vs {}",
        kg_not(&alone),
        kg_not(&a)
    );
    let old = a.join("validation.json");
    let o = run(shut.path(), &kept, &["--compare", old.to_str().unwrap()]);
    let stdout = String::from_utf8_lossy(&o.stdout);
    assert!(
        stdout.contains("Passing rigs of the chart it replaces, tried again where this design's rows did not pass their weights:"),
        "{stdout}"
    );
    assert!(stdout.contains(": kept: its rig passes again"), "{stdout}");
    assert!(kg_not(&kept) < kg_not(&alone), "{stdout}");
    // Exit 1 only where a weight is still lost, and then the comparison names it.
    match o.status.code() {
        Some(0) => assert!(!stdout.contains("kg no longer pass"), "{stdout}"),
        Some(1) => assert!(
            stdout.contains("kg no longer pass") && stdout.contains(": lost: "),
            "{stdout}"
        ),
        c => panic!("exit {c:?}: {}", String::from_utf8_lossy(&o.stderr)),
    }
}
