//! `retrorig chart`: solve, validate every row, write the chart files, summarise.
//! The only part of the chart pipeline that touches the file system, the clock and
//! the terminal.

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use crate::chart::compare::compare;
use crate::chart::export::{export_all, ChangesCsv, CsvChart, Exporter, JsonValidation, PdfChart};
use crate::chart::layout::Layout;
use crate::chart::report::{provenance, Report};
use crate::cli::{load_data, solve_tables, Failure};
use crate::descent::SlopeForm;
use crate::sampling::Design;
use crate::validate::{validate_rows, Plan, Verdict};

/// Checked options of `retrorig chart`.
#[derive(Debug, Clone)]
pub struct ChartOptions {
    pub data: Option<PathBuf>,
    pub templates: Option<PathBuf>,
    pub min_mass: Option<f64>,
    pub out: PathBuf,
    pub cases: u64,
    pub max_cases: u64,
    pub seed: u64,
    pub design: Design,
    pub compare: Option<PathBuf>,
    pub strict: bool,
    pub quiet: bool,
}

fn progress_bar(total: u64, quiet: bool) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "validating {bar:40} {pos}/{len} row-temperatures  {elapsed_precise}",
    ) {
        bar.set_style(style);
    }
    bar
}

/// Run the chart job.
///
/// # Errors
/// Bad input (exit 2), a write failure (exit 2), or with `strict` a failing or
/// undecided row (exit 1, after everything is written).
pub fn run(o: ChartOptions) -> Result<(), Failure> {
    let started = Instant::now();
    let data = load_data(o.data.as_deref())?;
    let tables = solve_tables(&data, o.min_mass)?;
    let layout = match &o.templates {
        None => Layout::embedded(),
        Some(dir) => Layout::load_dir(dir),
    }
    .map_err(|e| Failure::usage(e.to_string()))?;
    let system = data.catalogue.system();
    for c in tables.out_of_band() {
        eprintln!(
            "warning: parachute class {}–{} kg ({} × {} m) leaves the descent-velocity band: {:.2}–{:.2} m/s",
            c.from_kg, c.to_kg, c.rig.count, c.rig.diameter_m, c.v0_from_mps, c.v0_to_mps
        );
    }
    let plan = Plan {
        cases: o.cases,
        max_cases: o.max_cases,
        seed: o.seed,
        design: o.design,
        temperatures_k: system.environment.temperatures_k.clone(),
        slope_form: SlopeForm::Corrected,
    };
    let rows = &tables.rigging_rows;
    let bar = progress_bar((rows.len() * plan.temperatures_k.len()) as u64, o.quiet);
    let tick = || bar.inc(1);
    // Rows and temperatures run in parallel on the pool this is called in (the
    // command's --threads pool).
    let results = validate_rows(
        &data.scenario,
        rows,
        &system.environment,
        &system.acceptance,
        &plan,
        &tick,
    );
    bar.finish_and_clear();

    let prov = provenance(o.seed, o.cases, &data.sources, &layout.template_files);
    let report = Report::new(
        &tables,
        results,
        system.acceptance.clone(),
        system.environment.clone(),
        prov,
    );
    let changes = match &o.compare {
        Some(dir) => Some(compare(&report, dir).map_err(Failure::usage)?),
        None => None,
    };
    let doc = report.to_doc(changes.clone());
    let pdf = PdfChart { layout: &layout };
    let changes_csv = changes.as_deref().map(|c| ChangesCsv { changes: c });
    let mut exporters: Vec<&dyn Exporter> = vec![&pdf, &CsvChart, &JsonValidation];
    if let Some(c) = &changes_csv {
        exporters.push(c);
    }
    let written =
        export_all(&o.out, &report, &doc, &exporters).map_err(|e| Failure::usage(e.to_string()))?;

    print_summary(&report, changes.as_deref(), &written);
    let s = doc.summary();
    eprintln!(
        "rows {}, passed {}, failed {}, undecided {} — {:.1} s",
        s.rows,
        s.passed,
        s.failed,
        s.undecided,
        started.elapsed().as_secs_f64()
    );
    if o.strict && (s.failed > 0 || s.undecided > 0) {
        return Err(Failure {
            code: 1,
            message: format!(
                "--strict: {} rows failed, {} undecided",
                s.failed, s.undecided
            ),
        });
    }
    Ok(())
}

fn print_summary(
    report: &Report,
    changes: Option<&[crate::chart::model::ChangeLine]>,
    written: &[PathBuf],
) {
    for p in written {
        println!("wrote {}", p.display());
    }
    let not_passing: Vec<_> = report
        .rows
        .iter()
        .filter(|r| r.verdict != Verdict::Pass)
        .collect();
    if !not_passing.is_empty() {
        println!("\nRows that do not pass ({}):", not_passing.len());
        for r in not_passing {
            println!(
                "  {:>6}–{:<6} kg  {}",
                r.row.from_kg,
                r.row.to_kg,
                r.verdict.label()
            );
            for why in &r.reasons {
                println!("      {why}");
            }
        }
    }
    if let Some(c) = changes {
        println!("\nChanges against the previous chart ({}):", c.len());
        for l in c {
            println!(
                "  {:>6}–{:<6} kg  {}: {}",
                l.from_kg,
                l.to_kg,
                l.kind.label(),
                l.detail
            );
        }
    }
}
