//! `retrorig design`: load, solve, design every row, then write the chart exactly as
//! `chart` does (PDF, CSV, validation.json, from the confirmations) plus `design.json`.
//! The only part of the design that touches the file system, the clock and the
//! terminal; it takes plain options (no command-line parser here).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::time::Instant;

use crate::chart::export::{export_all, CsvChart, ExportError, Exporter, JsonValidation, PdfChart};
use crate::chart::layout::Layout;
use crate::chart::model::ChartDoc;
use crate::chart::report::{provenance, Report};
use crate::dataset::Dataset;
use crate::descent::SlopeForm;
use crate::design::eval::search_seed;
use crate::design::result::{BudgetRecord, DesignReport, Held, Totals};
use crate::design::run::{design, Budget, Designed};
use crate::sampling::Design;
use crate::solver::solve;
use crate::validate::{Plan, Verdict};

/// Checked options of `retrorig design`.
#[derive(Debug, Clone)]
pub struct DesignOptions {
    /// Data directory; the embedded data when `None`.
    pub data: Option<PathBuf>,
    /// Templates directory; the embedded ones when `None`.
    pub templates: Option<PathBuf>,
    /// System minimum mass, kg; the data's when `None`.
    pub min_mass: Option<f64>,
    /// Output directory.
    pub out: PathBuf,
    /// Cases per row and temperature of the confirmation (the chart's validation).
    pub cases: u64,
    /// Most cases of a confirmation where an interval straddles a limit.
    pub max_cases: u64,
    /// Master seed.
    pub seed: u64,
    /// Sampling design.
    pub design: Design,
    /// Worker threads; all cores when `None`. Does not change the results.
    pub threads: Option<usize>,
    /// Fail (after writing) if any row does not pass.
    pub strict: bool,
    /// No progress bar.
    pub quiet: bool,
}

/// Why the design job stopped.
#[derive(Debug, thiserror::Error)]
pub enum DesignError {
    /// Bad input: data, templates, minimum mass, thread count.
    #[error("{0}")]
    Input(String),
    /// A chart file could not be rendered or written.
    #[error(transparent)]
    Export(#[from] ExportError),
    /// `strict` and some rows do not pass (everything was written).
    #[error("--strict: {failed} rows failed, {undecided} undecided")]
    Strict {
        /// Rows that fail.
        failed: usize,
        /// Rows undecided.
        undecided: usize,
    },
}

impl DesignError {
    /// The exit code: 1 for a failed gate, 2 for bad input or a write failure.
    pub fn exit_code(&self) -> i32 {
        match self {
            DesignError::Strict { .. } => 1,
            DesignError::Input(_) | DesignError::Export(_) => 2,
        }
    }
}

/// `design.json`.
pub struct DesignJson<'a> {
    /// The record written.
    pub design: &'a DesignReport,
}

impl Exporter for DesignJson<'_> {
    fn file_name(&self) -> &'static str {
        "design.json"
    }

    fn render(&self, _report: &Report, _doc: &ChartDoc) -> Result<Vec<u8>, ExportError> {
        let mut v = serde_json::to_vec_pretty(self.design).map_err(|e| ExportError::Render {
            file: self.file_name().to_string(),
            message: e.to_string(),
        })?;
        v.push(b'\n');
        Ok(v)
    }
}

/// What a design run produced.
#[derive(Debug, Clone)]
pub struct DesignRun {
    /// The chart as written.
    pub report: Report,
    /// `design.json` as written.
    pub design: DesignReport,
    /// Files written.
    pub written: Vec<PathBuf>,
}

fn progress_bar(total: u64, quiet: bool) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    if let Ok(style) = indicatif::ProgressStyle::with_template(
        "designing {bar:40} {pos}/{len} solver rows  {elapsed_precise}",
    ) {
        bar.set_style(style);
    }
    bar
}

/// The chart and `design.json` of a design, without writing anything.
pub fn assemble(
    data: &Dataset,
    tables: &crate::solver::Tables,
    plan: &Plan,
    budget: &Budget,
    designed: Designed,
    templates: &[crate::chart::model::FileHash],
) -> (Report, DesignReport) {
    let sys = data.catalogue.system();
    let prov = provenance(plan.seed, plan.cases, &data.sources, templates);
    let rows: Vec<_> = designed.rows.iter().map(|r| r.design.clone()).collect();
    let results = designed.rows.into_iter().map(|r| r.result).collect();
    let report = Report::new(
        tables,
        results,
        sys.acceptance.clone(),
        sys.environment.clone(),
        prov.clone(),
    );
    let s = budget.search;
    let design = DesignReport {
        provenance: prov,
        search_seed: search_seed(plan.seed),
        space: sys.design.clone(),
        held: Held {
            probe_length_m: designed.held_probe_m,
            delay_s: designed.held_delay_s,
        },
        budget: BudgetRecord {
            screen_cases: s.screen_cases,
            refine_cases: s.refine_cases,
            test_cases: [s.test_cases, s.test_max_cases],
            refine_combos: s.refine_combos,
            confirmations: budget.confirmations,
            max_depth: budget.max_depth,
        },
        totals: Totals::of(&rows, &tables.rigging_rows, designed.held_cases),
        rows,
    };
    (report, design)
}

/// Run the design job and write its files into `o.out`.
///
/// # Errors
/// [`DesignError::Input`] for bad data, templates, minimum mass or thread count;
/// [`DesignError::Export`] if a file cannot be written (nothing is half-written);
/// with `strict`, [`DesignError::Strict`] after writing when a row does not pass.
pub fn run(o: &DesignOptions) -> Result<DesignRun, DesignError> {
    let started = Instant::now();
    let data = Dataset::load(o.data.as_deref()).map_err(|e| DesignError::Input(e.to_string()))?;
    let sys = data.catalogue.system();
    let m = o.min_mass.unwrap_or(sys.min_mass_kg);
    let tables = solve(&data.catalogue, m)
        .map_err(|e| DesignError::Input(format!("--min-mass {m}: {e}")))?;
    let layout = match &o.templates {
        None => Layout::embedded(),
        Some(dir) => Layout::load_dir(dir),
    }
    .map_err(|e| DesignError::Input(e.to_string()))?;
    let plan = Plan {
        cases: o.cases,
        max_cases: o.max_cases.max(o.cases),
        seed: o.seed,
        design: o.design,
        temperatures_k: sys.environment.temperatures_k.clone(),
        slope_form: SlopeForm::Corrected,
    };
    let budget = Budget::for_cases(o.cases);
    let threads = o.threads.unwrap_or_else(crate::engine::default_threads);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .map_err(|e| DesignError::Input(format!("--threads {threads}: {e}")))?;
    // A setting held for the chart designs every row twice (free, then held).
    let space = &sys.design;
    let passes = if space.probe_length_m.per_row && space.delay_s.per_row {
        1
    } else {
        2
    };
    let bar = progress_bar(passes * tables.rigging_rows.len() as u64, o.quiet);
    let tick = || bar.inc(1);
    let designed = pool.install(|| design(&data, &tables, &plan, budget, &tick));
    bar.finish_and_clear();
    let (report, record) = assemble(
        &data,
        &tables,
        &plan,
        &budget,
        designed,
        &layout.template_files,
    );
    let doc = report.to_doc(None);
    let pdf = PdfChart { layout: &layout };
    let json = DesignJson { design: &record };
    let exporters: [&dyn Exporter; 4] = [&pdf, &CsvChart, &JsonValidation, &json];
    let written = export_all(&o.out, &report, &doc, &exporters)?;
    print_summary(&record, &written, started.elapsed().as_secs_f64());
    let t = &record.totals;
    if o.strict && (t.failed > 0 || t.undecided > 0) {
        return Err(DesignError::Strict {
            failed: t.failed,
            undecided: t.undecided,
        });
    }
    Ok(DesignRun {
        report,
        design: record,
        written,
    })
}

fn print_summary(d: &DesignReport, written: &[PathBuf], seconds: f64) {
    for p in written {
        println!("wrote {}", p.display());
    }
    let not_passing: Vec<_> = d
        .rows
        .iter()
        .filter(|r| r.verdict != Verdict::Pass)
        .collect();
    if !not_passing.is_empty() {
        println!(
            "\nRows that do not pass with any rig of the design space ({}):",
            not_passing.len()
        );
        for r in not_passing {
            let worst = r
                .margins
                .iter()
                .min_by(|a, b| a.margin.total_cmp(&b.margin));
            let at = worst.map_or_else(String::new, |m| {
                format!(
                    ": best P(Vi > {} m/s) = {:.2} % [{:.2} %, {:.2} %] at {} K",
                    m.limit_mps,
                    100.0 * m.fraction,
                    100.0 * m.ci95[0],
                    100.0 * m.ci95[1],
                    m.worst_temperature_k
                )
            });
            println!(
                "  {:>6}–{:<6} kg  {}{at}",
                r.from_kg,
                r.to_kg,
                r.verdict.label()
            );
        }
    }
    let t = &d.totals;
    eprintln!(
        "rows {} (solver {}, {} split), passed {}, failed {}, undecided {}; {} changed; {} candidates, {:.1} M search, {:.1} M confirmation and {:.1} M held-setting cases — {seconds:.1} s",
        t.rows,
        t.solver_rows,
        t.solver_rows_split,
        t.passed,
        t.failed,
        t.undecided,
        t.rows_changed,
        t.candidates_tried,
        t.search_cases as f64 / 1e6,
        t.confirmation_cases as f64 / 1e6,
        t.held_setting_cases as f64 / 1e6,
    );
}
