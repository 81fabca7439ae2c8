//! `retrorig study <kind>`: flags parsed and checked here, the data set loaded once and
//! turned into scenarios and a [`Budget`], the study run, and its [`Report`] printed as
//! text, JSON or CSV, with the figure written to `--plot FILE` (PNG or SVG by extension).

use std::path::{Path, PathBuf};

use clap::{Args, Subcommand};

use super::held_chart;
use super::Exit;
use super::{
    case_count, find_preset, parse_mass, parse_row, parse_temperature, preset_scenario,
    solve_tables, to_json, DataArgs, Failure, McArgs, ScenarioArgs,
};
use retrorig::chart::held::HeldChart;
use retrorig::chart::identity::{ChartKind, ChartName};
use retrorig::data::Criterion;
use retrorig::data::Dataset;
use retrorig::montecarlo::overrides::{OverrideError, SweepSpec};
use retrorig::montecarlo::sampling::Scenario;
use retrorig::output::plot::{render_panels_png, render_panels_svg};
use retrorig::output::wording::{self, MassRange};
use retrorig::solver::Tables;
use retrorig::study::histogram::histogram_study;
use retrorig::study::min_mass::{
    honest_min_mass_study, min_mass_study, row_label, ChartRows, MinMassSystem,
};
use retrorig::study::sensitivity::sensitivity_study;
use retrorig::study::temperature::{default_grid, temperature_study};
use retrorig::study::vary::vary_study;
use retrorig::study::{Budget, Limits, OfRows, Report, StudiedRow};

/// Engineering studies: what drives impact velocity, and what to change.
#[derive(Args, Debug)]
pub(crate) struct StudyArgs {
    #[command(subcommand)]
    kind: Kind,
}

/// `--temperature` of a study that runs one temperature.
const ONE_TEMPERATURE: &str = "Ambient temperature, K (one, 150–400)";
/// `--system` of a study that runs one scenario.
const ONE_SYSTEM: &str = "Aggregate system by name, I–VI in the report's data (one; default I)";

#[derive(Subcommand, Debug)]
enum Kind {
    /// Vi percentiles and exceedance against ambient temperature (report Figures 9–12).
    #[command(mut_arg("temperature", |a| a
        .help("Ambient temperatures, K: the points of each curve (comma-separated, each 150–400)")
        .default_value("233,246,259,272,285,298,311")))]
    Temperature(TemperatureArgs),
    /// Vi percentiles and exceedance of the data's limits against system minimum mass (Figure 7).
    #[command(mut_arg("temperature", |a| a
        .help("Ambient temperatures, K: one curve each (comma-separated, each 150–400)")
        .default_value("233,260,288,311")))]
    #[command(mut_arg("system", |a| a.help(
        "Aggregate systems by name, I–VI in the report's data: the points of each curve (comma-separated or repeated; default every preset)"
    )))]
    MinMass(MinMassArgs),
    /// Rank correlations and Sobol indices of the 15 variables; what drives the tail
    /// (exceedance of the data's criterion limit, 3.5 m/s in the report).
    /// `--cases` is the number of rows of each of the samples A and B (17 model runs a row).
    #[command(mut_arg("temperature", |a| a.help(ONE_TEMPERATURE).default_value("233")))]
    #[command(mut_arg("system", |a| a.help(ONE_SYSTEM)))]
    #[command(mut_arg("row", |a| a.help(ONE_ROW)))]
    Sensitivity(SensitivityArgs),
    /// Sweep one distribution parameter, e.g. --set-range M.sd_scale=1:1.5:6.
    #[command(mut_arg("temperature", |a| a
        .help("Ambient temperatures, K: one curve each (comma-separated, each 150–400)")
        .default_value("233,311")))]
    #[command(mut_arg("system", |a| a.help(ONE_SYSTEM)))]
    #[command(mut_arg("row", |a| a.help(ONE_ROW)))]
    Vary(VaryArgs),
    /// Histograms and moments of M, Rp/M, V2, H2, Vi and ti (report Figure 8).
    #[command(mut_arg("temperature", |a| a.help(ONE_TEMPERATURE).default_value("288")))]
    #[command(mut_arg("system", |a| a.help(ONE_SYSTEM)))]
    #[command(mut_arg("row", |a| a.help(ONE_ROW)))]
    Histogram(HistogramArgs),
}

/// `--row` of a study that runs one scenario.
const ONE_ROW: &str =
    "Chart row (1-based: the solver's, as `tables` numbers them, or that of --chart), run with its own rig, instead of an aggregate system (one)";

impl StudyArgs {
    /// `--threads`: the size of the command's pool.
    pub(crate) fn threads(&self) -> Option<usize> {
        let c = match &self.kind {
            Kind::Temperature(a) => &a.common,
            Kind::MinMass(a) => &a.common,
            Kind::Sensitivity(a) => &a.common,
            Kind::Vary(a) => &a.common,
            Kind::Histogram(a) => &a.common,
        };
        c.mc.threads
    }
}

/// Options every study takes.
#[derive(Args, Debug)]
struct Common {
    /// Print JSON instead of the table.
    #[arg(long, conflicts_with = "csv")]
    json: bool,
    /// Print the table as CSV: one number a column, headers ending in their unit.
    #[arg(long)]
    csv: bool,
    /// Write the figure to FILE: PNG or SVG by extension.
    #[arg(long, value_name = "FILE")]
    plot: Option<PathBuf>,
    /// Aggregate systems by name, I–VI in the report's data (comma-separated or
    /// repeated; default I).
    #[arg(long, value_name = "NAME", value_delimiter = ',')]
    system: Vec<String>,
    /// Ambient temperatures, K (comma-separated, each 150–400).
    #[arg(long, value_name = "K", value_delimiter = ',', value_parser = parse_temperature, allow_hyphen_values = true)]
    temperature: Vec<f64>,
    #[command(flatten)]
    data: DataArgs,
    #[command(flatten)]
    mc: McArgs,
    #[command(flatten)]
    scenario: ScenarioArgs,
}

/// The chart rows a study runs instead of aggregate systems (every study but min-mass,
/// which runs the rows of many charts with `--honest`).
#[derive(Args, Debug, Default)]
struct RowArgs {
    /// Chart rows (1-based: the solver's, as `tables` numbers them, or those of
    /// --chart), each run with its own rig, instead of aggregate systems
    /// (comma-separated or repeated).
    #[arg(
        long,
        value_name = "N",
        value_delimiter = ',',
        conflicts_with = "system",
        value_parser = parse_row,
        allow_hyphen_values = true
    )]
    row: Vec<usize>,
    /// System minimum mass Msm, kg, of the solver's chart --row numbers (default: the
    /// data's minimum).
    #[arg(long, value_name = "KG", value_parser = parse_mass, allow_hyphen_values = true)]
    min_mass: Option<f64>,
    /// The chart whose rows --row numbers instead of the solver's: a chart's
    /// validation.json (vouched for by the chart-set.json beside it, made from the data
    /// given); each row runs with the rig, probe length and delay the chart records for
    /// it (a designed row's own rig).
    #[arg(
        long,
        value_name = "FILE",
        requires = "row",
        conflicts_with = "min_mass"
    )]
    chart: Option<PathBuf>,
}

/// A precision target: the studies whose points are single runs of the engine
/// (temperature, min-mass, vary).
#[derive(Args, Debug)]
struct PrecisionArgs {
    /// Double the cases until the 95 % interval of P(Vi > the criterion's limit) is
    /// narrower than this many percentage points.
    #[arg(long, value_name = "PP", value_parser = parse_precision, allow_hyphen_values = true)]
    precision: Option<f64>,
    /// Cap on the cases of one run when --precision doubles them.
    #[arg(long, value_name = "N", default_value_t = 1 << 24, value_parser = case_count(), allow_negative_numbers = true)]
    max_cases: u64,
}

#[derive(Args, Debug)]
struct TemperatureArgs {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    rows: RowArgs,
    #[command(flatten)]
    precise: PrecisionArgs,
}

#[derive(Args, Debug)]
struct MinMassArgs {
    /// The honest way: the chart rows above each Msm, each with its own rig.
    #[arg(long)]
    honest: bool,
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    precise: PrecisionArgs,
}

#[derive(Args, Debug)]
struct SensitivityArgs {
    /// Bootstrap resamples for the 95 % intervals of the indices.
    #[arg(long, value_name = "N", default_value_t = 200, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(10..=10_000), allow_negative_numbers = true)]
    bootstrap: usize,
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    rows: RowArgs,
}

#[derive(Args, Debug)]
struct VaryArgs {
    /// The sweep: VAR.FIELD=FROM:TO:STEPS, FIELD one of mean, sd, sd_scale, min, max
    /// (as --set), e.g. M.sd_scale=1:1.5:6 or L.sd_scale=1:2:5.
    #[arg(long, value_name = "VAR.FIELD=FROM:TO:STEPS", value_parser = parse_sweep, allow_hyphen_values = true)]
    set_range: SweepSpec,
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    rows: RowArgs,
    #[command(flatten)]
    precise: PrecisionArgs,
}

#[derive(Args, Debug)]
struct HistogramArgs {
    /// Bins per histogram.
    #[arg(long, value_name = "N", default_value_t = 40, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(2..=500), allow_negative_numbers = true)]
    bins: usize,
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    rows: RowArgs,
}

fn parse_sweep(s: &str) -> Result<SweepSpec, String> {
    s.parse().map_err(|e: OverrideError| e.to_string())
}

fn parse_precision(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(p) if p > 0.0 && p <= 100.0 => Ok(p),
        _ => Err(format!(
            "`{s}` is not a precision: percentage points, above 0 and at most 100"
        )),
    }
}

/// What every study starts from: the data set, loaded once, and with `--row` the
/// rows asked for and the chart they come from.
struct Context {
    data: Dataset,
    rows: Vec<usize>,
    chart: Option<RowChart>,
}

/// The chart `--row` numbers.
enum RowChart {
    /// The solver's chart of the data, solved from `--min-mass`.
    Solver(Tables),
    /// A written chart, `--chart FILE`: its rows with the rigs it records, and its name.
    Held { held: HeldChart, name: ChartName },
}

impl Context {
    fn new(c: &Common, rows: &RowArgs) -> Result<Context, Failure> {
        if rows.min_mass.is_some() && rows.row.is_empty() {
            return Err(Failure::usage(
                "--min-mass: picks the chart that --row numbers; give --row N, or --system for presets",
            ));
        }
        let data = c.data.load()?;
        let chart = match (&rows.chart, rows.row.is_empty()) {
            (_, true) => None,
            (Some(path), false) => Some(held_rows(path, &c.data, &data)?),
            (None, false) => Some(RowChart::Solver(solve_tables(&data, rows.min_mass)?)),
        };
        Ok(Context {
            data,
            rows: rows.row.clone(),
            chart,
        })
    }

    /// The acceptance criteria of the data.
    fn criteria(&self) -> &[Criterion] {
        &self.data.catalogue.system().acceptance.criteria
    }
}

/// The chart `--chart FILE` names, checked as `lookup --chart` checks it, whose rows
/// record their whole rigs (a validation.json; a chart CSV has them in words only).
/// Every refusal is bad input here, exit 2 (lookup's 1 for a chart its manifest does
/// not vouch for is its gate: it will not answer a rigger from it).
fn held_rows(path: &Path, data_args: &DataArgs, data: &Dataset) -> Result<RowChart, Failure> {
    let shown = path.display().to_string();
    let held = held_chart(data_args, data, path).map_err(|f| match f.code {
        Exit::Gate => Failure::usage(f.message),
        _ => f,
    })?;
    if held.rows.iter().any(|r| r.rigging.is_none()) {
        return Err(Failure::usage(format!(
            "--chart {shown}: a chart CSV gives each rig in words only; give the chart's validation.json, which records every row's whole rig"
        )));
    }
    let name = ChartName::of_held(&held);
    Ok(RowChart::Held { held, name })
}

/// Run one study.
///
/// # Errors
/// Exit code 2 with a one-line message naming the flag for bad input; the message of a
/// file that cannot be written.
pub(crate) fn run(args: StudyArgs) -> Result<(), Failure> {
    match args.kind {
        Kind::Temperature(a) => {
            let c = &a.common;
            let ctx = Context::new(c, &a.rows)?;
            let budget = budget(c, &ctx, Some(&a.precise))?;
            let subjects = scenarios(c, &ctx, false)?;
            let rows = studied(&subjects);
            let study: Vec<(String, Scenario)> = subjects
                .into_iter()
                .map(|s| (s.label, s.scenario))
                .collect();
            let temps = temperatures(c, &default_grid());
            emit_of(
                temperature_study(&study, &temps, &budget).with_criteria(ctx.criteria()),
                rows,
                c,
            )
        }
        Kind::MinMass(a) => run_min_mass(a),
        Kind::Sensitivity(a) => {
            let c = &a.common;
            let ctx = Context::new(c, &a.rows)?;
            let budget = budget(c, &ctx, None)?;
            let subject = one_system(c, &ctx, "sensitivity")?;
            let t = one_temperature(c, 233.0, "sensitivity")?;
            let study =
                sensitivity_study(&subject.label, &subject.scenario, t, &budget, a.bootstrap);
            emit_of(study, subject.row.into_iter().collect(), c)
        }
        Kind::Vary(a) => {
            let c = &a.common;
            let ctx = Context::new(c, &a.rows)?;
            let budget = budget(c, &ctx, Some(&a.precise))?;
            let subject = one_system(c, &ctx, "vary")?;
            let scenario = &subject.scenario;
            let sweep = &a.set_range;
            let sweep_failure =
                |e: OverrideError| Failure::usage(format!("--set-range {}: {e}", sweep.name()));
            sweep.check(scenario).map_err(sweep_failure)?;
            let temps = temperatures(c, &[233.0, 311.0]);
            let study = vary_study(scenario, sweep, &temps, &budget).map_err(sweep_failure)?;
            emit_of(
                study.with_criteria(ctx.criteria()),
                subject.row.into_iter().collect(),
                c,
            )
        }
        Kind::Histogram(a) => {
            let c = &a.common;
            let ctx = Context::new(c, &a.rows)?;
            let budget = budget(c, &ctx, None)?;
            let subject = one_system(c, &ctx, "histogram")?;
            let t = one_temperature(c, 288.0, "histogram")?;
            let study = histogram_study(&subject.scenario, t, &budget, a.bins);
            emit_of(study, subject.row.into_iter().collect(), c)
        }
    }
}

/// The chart rows among `subjects`, as the heading says them.
fn studied(subjects: &[Subject]) -> Vec<StudiedRow> {
    subjects.iter().filter_map(|s| s.row.clone()).collect()
}

/// [`emit`] `report`, with the chart rows it ran (`rows`) said in its heading and
/// recorded in its JSON when there are any.
fn emit_of(report: impl Report, rows: Vec<StudiedRow>, c: &Common) -> Result<(), Failure> {
    if rows.is_empty() {
        emit(&report, c)
    } else {
        emit(
            &OfRows {
                rows_studied: rows,
                report,
            },
            c,
        )
    }
}

fn run_min_mass(a: MinMassArgs) -> Result<(), Failure> {
    let c = &a.common;
    let ctx = Context::new(c, &RowArgs::default())?;
    let budget = budget(c, &ctx, Some(&a.precise))?;
    let temps = temperatures(c, &[233.0, 260.0, 288.0, 311.0]);
    let systems = scenarios(c, &ctx, true)?;
    if a.honest {
        let rows = ChartRows {
            catalogue: &ctx.data.catalogue,
            base: &ctx.data.scenario,
            overrides: &c.scenario.set,
        };
        let msm: Vec<f64> = systems.iter().map(|s| s.min_mass_kg).collect();
        let study = honest_min_mass_study(&rows, &msm, &temps, &budget)
            .map_err(|m| Failure::usage(format!("--honest: {m}")))?;
        return emit(&study.with_criteria(ctx.criteria()), c);
    }
    let systems: Vec<MinMassSystem> = systems
        .into_iter()
        .map(|s| MinMassSystem {
            name: s.label,
            min_mass_kg: s.min_mass_kg,
            scenario: s.scenario,
        })
        .collect();
    let study = min_mass_study(&systems, &temps, &budget);
    emit(&study.with_criteria(ctx.criteria()), c)
}

/// A scenario to study: an aggregate preset or a chart row (with the row as it is
/// said in the study's heading).
struct Subject {
    label: String,
    min_mass_kg: f64,
    scenario: Scenario,
    row: Option<StudiedRow>,
}

/// The scenarios asked for: the chart rows of `--row`, or each `--system` (default the
/// first preset, or every preset when `all`), each with the preset's σ of the thrust
/// ratios and then every `--set` (so an override wins over the preset).
fn scenarios(c: &Common, ctx: &Context, all: bool) -> Result<Vec<Subject>, Failure> {
    if let Some(chart) = &ctx.chart {
        return ctx
            .rows
            .iter()
            .map(|&n| row_subject(c, &ctx.data, chart, n))
            .collect();
    }
    let presets = &ctx.data.catalogue.system().aggregate_presets;
    let names: Vec<String> = match (c.system.is_empty(), all) {
        (false, _) => c.system.clone(),
        (true, true) => presets.iter().map(|p| p.name.clone()).collect(),
        (true, false) => presets.iter().take(1).map(|p| p.name.clone()).collect(),
    };
    if names.is_empty() {
        return Err(Failure::usage(
            "--system: the data define no aggregate preset; use --row N",
        ));
    }
    names
        .iter()
        .map(|name| {
            let p = find_preset(&ctx.data, name)?;
            Ok(Subject {
                label: format!("system {}", p.name),
                min_mass_kg: p.min_mass_kg,
                scenario: preset_scenario(&ctx.data, p, &c.scenario)?,
                row: None,
            })
        })
        .collect()
}

/// Row `n` of `chart`, run with its own rig (then `--set`).
fn row_subject(c: &Common, data: &Dataset, chart: &RowChart, n: usize) -> Result<Subject, Failure> {
    let (label, row, words, min_mass_kg) = match chart {
        RowChart::Solver(tables) => {
            let rows = &tables.rigging_rows;
            let row = n.checked_sub(1).and_then(|i| rows.get(i)).ok_or_else(|| {
                Failure::usage(format!(
                    "--row {n}: the chart from {} kg has rows 1 to {}",
                    tables.min_mass_kg,
                    rows.len()
                ))
            })?;
            let words = format!(
                "the solver's chart from {} (`retrorig tables`)",
                wording::kg(tables.min_mass_kg)
            );
            (
                row_label(n - 1, row),
                row.clone(),
                words,
                tables.min_mass_kg,
            )
        }
        RowChart::Held { held, name } => {
            let Some((h, row)) = held
                .rows
                .iter()
                .find(|r| r.row == n)
                .and_then(|h| h.rigging.as_ref().map(|r| (h, r)))
            else {
                return Err(Failure::usage(format!(
                    "--row {n}: --chart {} has rows 1 to {}",
                    held.file,
                    held.rows.len()
                )));
            };
            let range = MassRange::row(h.from_kg, h.to_kg).kg();
            let label = match name.kind {
                ChartKind::Designed => format!("designed row {n} ({range})"),
                ChartKind::Solver => format!("row {n} ({range})"),
            };
            let lightest = held.rows.first().map_or(h.from_kg, |r| r.from_kg);
            (label, row.clone(), name.to_string(), lightest)
        }
    };
    let rows = ChartRows {
        catalogue: &data.catalogue,
        base: &data.scenario,
        overrides: &c.scenario.set,
    };
    let scenario = rows
        .scenario(&row)
        .map_err(|m| Failure::usage(format!("--set {m}")))?;
    Ok(Subject {
        label,
        min_mass_kg,
        scenario,
        row: Some(StudiedRow {
            chart: words,
            row: n,
            from_kg: row.from_kg,
            to_kg: row.to_kg,
            rig: row,
        }),
    })
}

/// The one system or row of a study that runs one scenario.
fn one_system(c: &Common, ctx: &Context, study: &str) -> Result<Subject, Failure> {
    for (flag, count) in [("--system", c.system.len()), ("--row", ctx.rows.len())] {
        if count > 1 {
            return Err(Failure::usage(format!(
                "{flag}: `study {study}` takes one system or row (got {count})"
            )));
        }
    }
    scenarios(c, ctx, false)?
        .into_iter()
        .next()
        .ok_or_else(|| Failure::usage("--system: the data define no aggregate preset; use --row N"))
}

fn temperatures(c: &Common, default: &[f64]) -> Vec<f64> {
    if c.temperature.is_empty() {
        default.to_vec()
    } else {
        c.temperature.clone()
    }
}

fn one_temperature(c: &Common, default: f64, study: &str) -> Result<f64, Failure> {
    match c.temperature.as_slice() {
        [] => Ok(default),
        [t] => Ok(*t),
        many => Err(Failure::usage(format!(
            "--temperature: `study {study}` takes one temperature (got {})",
            many.len()
        ))),
    }
}

/// The budget from the flags; a precision target only for the studies that take
/// `precise` (the others have no such flag).
fn budget(c: &Common, ctx: &Context, precise: Option<&PrecisionArgs>) -> Result<Budget, Failure> {
    plot_format(c)?;
    let plan = c.mc.plan(100_000);
    Ok(Budget {
        plan,
        precision_pp: precise.and_then(|p| p.precision),
        max_cases: precise.map_or(plan.cases, |p| p.max_cases.max(plan.cases)),
        slope_form: c.scenario.eq14.into(),
        limits: Limits::from_acceptance(&ctx.data.catalogue.system().acceptance),
    })
}

#[derive(Clone, Copy, PartialEq)]
enum PlotFormat {
    Png,
    Svg,
}

fn plot_format(c: &Common) -> Result<Option<PlotFormat>, Failure> {
    let Some(p) = &c.plot else { return Ok(None) };
    let ext = p
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let format = match ext.as_deref() {
        Some("png") => PlotFormat::Png,
        Some("svg") => PlotFormat::Svg,
        _ => {
            return Err(Failure::usage(format!(
                "--plot {}: the file name must end in .png or .svg",
                p.display()
            )))
        }
    };
    // Refused before any Monte Carlo: a figure over a set's vouched file, a manifest,
    // a special file or inside --data.
    let inputs: Vec<retrorig::io::Input<'_>> = c
        .data
        .data
        .iter()
        .map(|d| retrorig::io::Input {
            flag: "--data",
            path: d,
        })
        .collect();
    if let Some(c) = retrorig::io::output_clash(p, &inputs, &[]) {
        let message = format!("--plot {}: {}", p.display(), c.why);
        return Err(super::plan::clash_failure(&c, message));
    }
    Ok(Some(format))
}

/// Print the report and write its figure.
fn emit(report: &impl Report, c: &Common) -> Result<(), Failure> {
    if let (Some(path), Some(format)) = (&c.plot, plot_format(c)?) {
        write_plot(report, path, format)?;
    }
    if c.json {
        outln!("{}", to_json(report)?);
    } else if c.csv {
        out!("{}", csv_text(report)?);
    } else {
        out!("{}", report.text());
    }
    Ok(())
}

fn csv_text(report: &impl Report) -> Result<String, Failure> {
    let fail = |e: &dyn std::fmt::Display| Failure::usage(format!("could not write CSV: {e}"));
    let mut bytes = Vec::new();
    report
        .csv_table()
        .write_csv(&mut bytes)
        .map_err(|e| fail(&e))?;
    String::from_utf8(bytes).map_err(|e| fail(&e))
}

/// Render the panels and write them atomically.
fn write_plot(report: &impl Report, path: &Path, format: PlotFormat) -> Result<(), Failure> {
    let specs = report.plots();
    let (w, h) = report.panel_size();
    let cols = report.plot_columns();
    let message = |m: String| format!("--plot {}: {m}", path.display());
    let bytes = match format {
        PlotFormat::Png => render_panels_png(&specs, cols, w, h),
        PlotFormat::Svg => render_panels_svg(&specs, cols, w, h).map(String::into_bytes),
    }
    .map_err(|e| Failure::usage(message(e.to_string())))?;
    retrorig::io::write_atomic(path, &bytes).map_err(|e| Failure::io(message(e.to_string())))
}
