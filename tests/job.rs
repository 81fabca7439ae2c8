//! The library's jobs (`retrorig::job`) make what the commands make: the chart of the
//! solver's rigs, the designed chart and its record, a held chart read back and a load
//! planned from it, byte for byte or line for line, without the binary.

mod common;

use std::fs;
use std::path::PathBuf;

use retrorig::chart::model::Chart;
use retrorig::data::Dataset;
use retrorig::design::output::JsonFile;
use retrorig::job::cases::Cases;
use retrorig::job::design::DesignJob;
use retrorig::job::held::{read_held, HeldChartError};
use retrorig::job::plan::{Planner, PlannerError};
use retrorig::plan::DropConditions;
use retrorig::render::export::{CsvChart, Exporter, JsonValidation};
use retrorig::solver::solve;
use retrorig::verdict::validate::Verdict;

/// A copy of the default data for loads of 2770–3061 kg (two solver rows).
fn light_data() -> tempfile::TempDir {
    common::light_data_with(|_| {})
}

fn run(args: &[&str]) -> std::process::Output {
    let o = common::retrorig().args(args).output().expect("runs");
    assert!(
        o.status.success() || o.status.code() == Some(1),
        "{args:?}: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    o
}

fn rendered(chart: &Chart, e: &dyn Exporter) -> Vec<u8> {
    e.render(chart).expect("renders")
}

fn cases(first: u64, max: u64, seed: u64) -> Cases {
    Cases {
        first: Some(first),
        max: Some(max),
        seed,
        ..Cases::default()
    }
}

#[test]
fn the_chart_job_makes_the_files_the_chart_command_writes() {
    let data_dir = light_data();
    let out = data_dir.path().join("out");
    let d = data_dir.path().to_str().expect("utf-8");
    let o = out.to_str().expect("utf-8");
    run(&[
        "chart", "--quiet", "--cases", "1000", "--data", d, "--out", o,
    ]);

    let data = Dataset::load_dir(data_dir.path()).expect("loads");
    let tables = solve(&data.catalogue, 2770.0).expect("solves");
    let layout = retrorig::job::chart::templates(None).expect("embedded templates");
    let c = Cases {
        first: Some(1000),
        ..Cases::default()
    };
    let chart =
        retrorig::job::chart::make_chart(&data, &tables, &c, &layout.template_files, &|| {});
    assert_eq!(
        rendered(&chart, &JsonValidation),
        fs::read(out.join("validation.json")).expect("written")
    );
    assert_eq!(
        rendered(&chart, &CsvChart),
        fs::read(out.join("rigging-chart.csv")).expect("written")
    );
}

/// The designed chart of the light data (1,000 cases, seed 5) by the binary, and by the
/// library.
fn designed_both() -> (tempfile::TempDir, PathBuf, Chart, Vec<u8>) {
    let data_dir = light_data();
    let out = data_dir.path().join("out");
    let d = data_dir.path().to_str().expect("utf-8").to_string();
    let o = out.to_str().expect("utf-8").to_string();
    run(&[
        "design",
        "--quiet",
        "--cases",
        "1000",
        "--max-cases",
        "8000",
        "--seed",
        "5",
        "--data",
        &d,
        "--out",
        &o,
    ]);
    let data = Dataset::load_dir(data_dir.path()).expect("loads");
    let tables = solve(&data.catalogue, 2770.0).expect("solves");
    let layout = retrorig::job::chart::templates(None).expect("embedded templates");
    let job = DesignJob::new(
        &data,
        &tables,
        &cases(1000, 8000, 5),
        &layout.template_files,
    );
    let designed = job.design(None, &|| {});
    let (chart, record) = job.chart(designed);
    let json = JsonFile {
        name: "design.json",
        value: &record,
    };
    let design_json = rendered(&chart, &json);
    (data_dir, out, chart, design_json)
}

#[test]
fn the_design_job_makes_the_chart_and_record_design_writes_and_plans_from_it() {
    let (data_dir, out, chart, design_json) = designed_both();
    assert_eq!(
        rendered(&chart, &JsonValidation),
        fs::read(out.join("validation.json")).expect("written")
    );
    assert_eq!(
        design_json,
        fs::read(out.join("design.json")).expect("written")
    );

    // The chart read back as a rigger holds it, and a load planned from it over the
    // chart's envelope: the card the command prints.
    let data = Dataset::load_dir(data_dir.path()).expect("loads");
    let path = out.join("validation.json");
    let held = read_held(&path, &data, Some(data_dir.path())).expect("vouched, sane");
    let row = held
        .rows
        .iter()
        .find(|r| r.verdict == Verdict::Pass)
        .expect("the light data's design passes a row");
    let kg = format!("{:.1} kg", 0.5 * (row.from_kg + row.to_kg));
    let planner =
        Planner::new(data.clone(), held.clone(), &Cases::default()).expect("a JSON chart");
    let card = planner
        .plan_load(&kg, &DropConditions::default())
        .expect("plans");
    let (w, unit) = kg.split_once(' ').expect("weight and unit");
    let o = run(&[
        "plan",
        w,
        unit,
        "--data",
        data_dir.path().to_str().expect("utf-8"),
        "--chart",
        path.to_str().expect("utf-8"),
    ]);
    assert_eq!(String::from_utf8_lossy(&o.stdout), card.text());

    // The chart's CSV gives rigs in words: no plan from it.
    let csv = out.join("rigging-chart.csv");
    let from_csv = read_held(&csv, &data, Some(data_dir.path())).expect("vouched");
    assert_eq!(
        Planner::new(data.clone(), from_csv, &Cases::default()).err(),
        Some(PlannerError::RigsInWords)
    );
    // Other data: refused, naming the files that differ.
    let embedded = Dataset::embedded().expect("embedded data");
    match read_held(&path, &embedded, None) {
        Err(e @ HeldChartError::OtherData { .. }) => {
            let text = e.to_string();
            assert!(
                text.contains("the embedded data") && text.contains("system.json"),
                "{text}"
            );
        }
        other => panic!("expected other data, got {:?}", other.err()),
    }
    // An edited chart: not the file its manifest names.
    let mut edited = fs::read_to_string(&path).expect("reads");
    edited.push(' ');
    fs::write(&path, edited).expect("writes");
    assert!(matches!(
        read_held(&path, &data, Some(data_dir.path())),
        Err(HeldChartError::NotVouched(_))
    ));
}
