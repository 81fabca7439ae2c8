//! `retrorig chart`: solve the tables, validate every row with its own rig, write the
//! chart files (PDF, CSV, validation.json, and with `--compare` the change list), and
//! summarise what does not pass.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

use clap::Args;

use super::{case_count, ChartSource, Failure, McArgs};
use retrorig::chart::compare::{
    compare, give_reasons, report_text, weights_lost, ChartKind, Previous,
};
use retrorig::chart::identity::holds_designed_set;
use retrorig::chart::model::{Chart, Summary};
use retrorig::data::LoadCriterion;
use retrorig::io::{lock_run, LockError, RunLock, SetError, Stage};
use retrorig::job;
use retrorig::output::wording::{self, MassRange};
use retrorig::render::export::{
    export_all_with, ChangesCsv, CsvChart, ExportError, Exporter, JsonValidation, PdfChart,
};
use retrorig::render::layout::Layout;
use retrorig::verdict::validate::{Estimator, Verdict};

/// The flags of every command that validates rows and writes a chart (`chart`,
/// `design`), declared once.
#[derive(Args, Debug)]
pub(crate) struct ChartJobArgs {
    #[command(flatten)]
    pub(crate) source: ChartSource,
    /// Templates directory (chart-layout.json, notes.md) instead of the embedded ones.
    #[arg(long, value_name = "DIR")]
    pub(crate) templates: Option<PathBuf>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out")]
    pub(crate) out: PathBuf,
    #[command(flatten)]
    pub(crate) mc: McArgs,
    /// Cap on the cases per row and temperature while the sequential test of a criterion
    /// is still open (default 16 × --cases, or 262144 without --cases; rounded up to
    /// whole batches of 64).
    #[arg(long, value_name = "N", value_parser = case_count(), allow_negative_numbers = true)]
    pub(crate) max_cases: Option<u64>,
    /// How a judgement still open after the first look goes on: `plain` (more plain
    /// cases) or `tail` (defensive importance sampling of the tail, the same sequential
    /// test on weighted cases; its first look without --cases is 2048 cases).
    #[arg(long, value_enum, value_name = "CHOICE", default_value = "tail")]
    pub(crate) estimator: EstimatorArg,
    /// Exit with code 1 (after writing everything) if any row fails or is undecided.
    #[arg(long)]
    pub(crate) strict: bool,
    /// No progress bar, no list of the files written, no statement of the chart's claim
    /// (it stays on the title page and in validation.json), no closing count and time
    /// (nor design's "suggest:" progress). Still printed: warnings, errors, the rows that do
    /// not pass, and what --compare and --suggest ask for.
    #[arg(long)]
    pub(crate) quiet: bool,
    /// Compare with a previous chart of the same kind (`chart` with a chart of the
    /// solver's rigs, `design` with a designed one): its directory, or its
    /// validation.json. The changes are printed, written to changes.csv and put on the
    /// PDF's change page.
    #[arg(long, value_name = "DIR")]
    pub(crate) compare: Option<PathBuf>,
    /// Print the engineering detail: the claim's method and, for every row not
    /// passing, its deciding figure (and with `design`, the bounds that held it back,
    /// how its landings fail and its braking); all of it is in the chart's files
    /// either way.
    #[arg(long)]
    pub(crate) explain: bool,
}

#[derive(Args, Debug)]
pub(crate) struct ChartArgs {
    #[command(flatten)]
    pub(crate) job: ChartJobArgs,
    /// Replace a designed chart (one `retrorig design` wrote) in --out with the solver's
    /// chart; without it such a directory is refused.
    #[arg(long)]
    replace_designed: bool,
}

/// The estimators of `--estimator` (mirrors [`Estimator`]).
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum EstimatorArg {
    /// More plain cases, a quarter more each look.
    Plain,
    /// Defensive importance sampling of the tail.
    Tail,
}

impl From<EstimatorArg> for Estimator {
    fn from(e: EstimatorArg) -> Estimator {
        match e {
            EstimatorArg::Plain => Estimator::Plain,
            EstimatorArg::Tail => Estimator::Tail,
        }
    }
}

/// The templates of `--templates`, or the embedded ones, checked before anything runs
/// ([`job::chart::templates`]).
pub(crate) fn load_layout(dir: Option<&std::path::Path>) -> Result<Layout, Failure> {
    Ok(job::chart::templates(dir)?)
}

/// A progress bar on stderr, hidden with `--quiet` or when stderr is not a terminal.
pub(crate) fn progress_bar(total: u64, quiet: bool, what: &str) -> indicatif::ProgressBar {
    if quiet || !std::io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::new(total);
    let template = format!("{what} {{bar:40}} {{pos}}/{{len}}  {{elapsed_precise}}");
    if let Ok(style) = indicatif::ProgressStyle::with_template(&template) {
        bar.set_style(style);
    }
    bar
}

pub(crate) fn run(a: ChartArgs) -> Result<(), Failure> {
    let started = Instant::now();
    let (data, tables) = a.job.source.load()?;
    let layout = load_layout(a.job.templates.as_deref())?;
    // Read before anything runs or --out is taken, so that a wrong OLD is refused at
    // once and leaves nothing behind.
    let previous = a
        .job
        .compare
        .as_deref()
        .map(|old| previous_chart(old, ChartKind::Solver))
        .transpose()?;
    let _held = hold_out(&a.job.out)?;
    if !a.replace_designed && holds_designed_set(&a.job.out) {
        return Err(Failure::usage(format!(
            "--out {}: holds a designed chart (written by `retrorig design`), which `chart` would replace with the solver's: write the solver's chart elsewhere with --out DIR, or pass --replace-designed",
            a.job.out.display()
        )));
    }
    for c in tables.out_of_band() {
        errln!(
            "warning: parachute class {} ({}) leaves the descent-velocity band: {:.2}–{:.2} m/s",
            MassRange::row(c.from_kg, c.to_kg).kg(),
            c.rig.words(),
            c.v0_from_mps,
            c.v0_to_mps
        );
    }
    let cases = a.job.mc.cases(a.job.max_cases, a.job.estimator.into());
    let (plan, _) = job::chart::chart_plan(&data, &tables, &cases);
    let bar = progress_bar(
        (tables.rigging_rows.len() * plan.temperatures_k.len()) as u64,
        a.job.quiet,
        "validating row-temperatures",
    );
    let tick = || bar.inc(1);
    // Rows and temperatures run in parallel on the command's pool.
    let mut chart = job::chart::make_chart(&data, &tables, &cases, &layout.template_files, &tick);
    bar.finish_and_clear();
    if let Some(previous) = &previous {
        attach_changes(&mut chart, previous, &[])?;
    }
    let (written, s) = write_chart(&a.job.out, &chart, &layout, &[])?;
    print_summary(&chart, &written, a.job.quiet, a.job.explain);
    if !a.job.quiet {
        errln!(
            "rows {}, passed {}, failed {}, undecided {} — {:.1} s",
            s.rows,
            s.passed,
            s.failed,
            s.undecided,
            started.elapsed().as_secs_f64()
        );
    }
    strict_gate(a.job.strict, s.failed, s.undecided)?;
    compare_gate(&chart)
}

/// The previous chart `--compare OLD` names (OLD a chart's directory or its
/// validation.json): the manifest beside it, where there is one, must vouch for it, as
/// `lookup --chart` checks a chart. It must be of the kind `expected` (the kind this command makes): a
/// designed chart is compared with a designed one, the solver's with the solver's.
///
/// # Errors
/// Exit 2 naming `--compare OLD` when OLD has no validation.json, its manifest does not
/// vouch for it, it is not a chart, or it is a chart of the other kind; 3 when it cannot
/// be read.
pub(crate) fn previous_chart(old: &Path, expected: ChartKind) -> Result<Previous, Failure> {
    let shown = old.display().to_string();
    let path = if old.is_dir() {
        old.join("validation.json")
    } else {
        old.to_path_buf()
    };
    // What the set's manifest vouches for — the file in place, or while a replacement
    // is under way or was killed before its commit, the old set's saved copy — never
    // half of a replacement. A set from before manifests is compared as it is (no
    // rigger rigs from it here).
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    let name = path
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or_default();
    let vouched = retrorig::io::read_set(dir).map_err(|e| match e {
        e @ SetError::Read { .. } => Failure::io(format!("--compare {shown}: {e}")),
        e => Failure::usage(format!("--compare {shown}: {e}")),
    })?;
    let (text, beside) = match vouched {
        Some(files) => {
            let bytes = files.iter().find(|(n, _)| n == name).ok_or_else(|| {
                Failure::usage(format!(
                    "--compare {shown}: {} names no {name}: compare a chart's validation.json or its directory",
                    dir.join(retrorig::io::MANIFEST).display()
                ))
            })?;
            let text = String::from_utf8(bytes.1.clone()).map_err(|_| {
                Failure::usage(format!("--compare {shown}: {name} is not UTF-8 text"))
            })?;
            (text, files.iter().any(|(n, _)| n == "design.json"))
        }
        None => {
            let text = retrorig::io::read_regular_text(&path).map_err(|e| {
                Failure::unreadable(
                    &e,
                    format!("--compare {shown}: could not read {}: {e}", path.display()),
                )
            })?;
            // No manifest, or one that vouches for nothing (a withdrawn set).
            match retrorig::io::vouch(&path, text.as_bytes()) {
                Ok(()) | Err(SetError::NoManifest { .. }) => {}
                Err(e @ SetError::Read { .. }) => {
                    return Err(Failure::io(format!("--compare {shown}: {e}")))
                }
                Err(e) => return Err(Failure::usage(format!("--compare {shown}: {e}"))),
            }
            (text, path.with_file_name("design.json").is_file())
        }
    };
    let previous = Previous::parse(&text, &path.display().to_string(), beside)
        .map_err(|e| Failure::usage(format!("--compare {shown}: {e}")))?;
    if previous.kind() != expected {
        return Err(unlike(&shown, previous.kind()));
    }
    Ok(previous)
}

/// The refusal of an OLD of the other kind, pointing to the command that compares it.
fn unlike(shown: &str, previous: ChartKind) -> Failure {
    Failure::usage(match previous {
        ChartKind::Designed => format!(
            "--compare {shown}: it holds a designed chart; compare it with `retrorig design --compare {shown}` (`retrorig chart` judges the solver's rigs, and what a design changed from them is on its design page and in its design.json)"
        ),
        ChartKind::Solver => format!(
            "--compare {shown}: it holds a chart of the solver's rigs; compare it with `retrorig chart --compare {shown}` (what this design changes from the solver's rigs is on its design page and in design.json)"
        ),
    })
}

/// Put the changes of `chart` against `previous` on it (the PDF's change page and
/// changes.csv come from them), each weight lost with the first of `reasons` (a
/// design's own: [`give_reasons`]) that overlaps it; none for a chart of the solver's
/// rigs.
///
/// # Errors
/// Exit 2 when the two are of different kinds ([`previous_chart`] refuses that first).
pub(crate) fn attach_changes(
    chart: &mut Chart,
    previous: &Previous,
    reasons: &[(f64, f64, String)],
) -> Result<(), Failure> {
    let mut changes =
        compare(chart, previous).map_err(|e| Failure::usage(format!("--compare: {e}")))?;
    give_reasons(&mut changes.lines, reasons);
    chart.changes = Some(changes);
    Ok(())
}

/// The change report of `chart`, when it has one, as stdout prints it: in full with
/// `explain`, else its short form (every weight lost, the first gained, the causes).
pub(crate) fn print_changes(chart: &Chart, explain: bool) {
    if let Some(c) = &chart.changes {
        out!("\n{}", report_text(c, explain));
    }
}

/// `--compare`: exit 1 (after everything is written) when a weight that passed in the
/// previous chart does not pass in this one, so that a handbook's build stops on it.
pub(crate) fn compare_gate(chart: &Chart) -> Result<(), Failure> {
    match chart.changes.as_ref().and_then(weights_lost) {
        Some(lost) => Err(Failure::gate(format!(
            "--compare: weights that passed no longer pass: {lost}"
        ))),
        None => Ok(()),
    }
}

/// `--strict`: exit 1 (after everything is written) when a row fails or is undecided.
pub(crate) fn strict_gate(strict: bool, failed: usize, undecided: usize) -> Result<(), Failure> {
    if strict && (failed > 0 || undecided > 0) {
        return Err(Failure::gate(format!(
            "--strict: {failed} rows failed, {undecided} undecided"
        )));
    }
    Ok(())
}

/// Render the chart files (PDF, CSV, validation.json, the change list when there is
/// one, and `extra`) and replace the set in `out` with them as a whole (manifest
/// `chart-set.json` last; files of an earlier set this one lacks removed); the files
/// written and the rows by verdict.
/// Hold `out` for this run, until the returned lock is dropped: refused at once (exit
/// 2, one line) while another run writes a chart there.
pub(crate) fn hold_out(out: &std::path::Path) -> Result<RunLock, Failure> {
    let lock = lock_run(out).map_err(|e| match e {
        LockError::Busy { .. } => Failure::usage(format!("--out {e}")),
        LockError::Io { .. } => Failure::io(e.to_string()),
    })?;
    // Refused at the start, not after the Monte Carlo: a directory holding a load
    // card's or a mission's set (the publish checks again).
    if let Some(why) = retrorig::io::foreign_set(out, &retrorig::render::export::KNOWN_FILES) {
        return Err(Failure::usage(format!("--out {}: {why}", out.display())));
    }
    Ok(lock)
}

pub(crate) fn write_chart(
    out: &std::path::Path,
    chart: &Chart,
    layout: &Layout,
    extra: &[&dyn Exporter],
) -> Result<(Vec<PathBuf>, Summary), Failure> {
    let pdf = PdfChart { layout };
    let mut exporters: Vec<&dyn Exporter> = vec![&pdf, &CsvChart, &JsonValidation];
    if chart.changes.is_some() {
        exporters.push(&ChangesCsv);
    }
    exporters.extend_from_slice(extra);
    let written =
        export_all_with(out, chart, &exporters, &mut fault_hook()).map_err(|e| match e {
            ExportError::Io { .. } => Failure::io(e.to_string()),
            ExportError::Render { .. } => Failure::usage(e.to_string()),
            ExportError::Refused(why) => Failure::usage(format!("--out {why}")),
        })?;
    Ok((written, chart.summary()))
}

/// Fault injection for the tests of an interrupted write: `kill@STAGE` aborts the
/// process just before that step (as SIGKILL would: no clean-up), `stop@STAGE` stops it
/// there (as SIGSTOP would, holding the directory's lock) until SIGCONT, `enospc@STAGE` fails
/// the step with "no space left on device". STAGE as [`Stage`] prints it
/// (`stage:validation.json`, `sync`, `replace:rigging-chart.csv`, `publish`, …).
/// Only in a build with the `fault-injection` feature (the tests' build: Cargo.toml's
/// dev-dependency on the crate itself); a released binary ignores the variable.
#[cfg(feature = "fault-injection")]
const FAULT_VAR: &str = "RETRORIG_FAULT";

/// The hook of a set's write (a chart's, a load card's, a mission's): the fault
/// `RETRORIG_FAULT` names, if any.
#[cfg(feature = "fault-injection")]
pub(crate) fn fault_hook() -> impl FnMut(Stage<'_>) -> std::io::Result<()> {
    let fault = std::env::var(FAULT_VAR).ok();
    move |stage| fault_at(fault.as_deref(), stage)
}

/// Without the `fault-injection` feature every step of the write goes ahead.
#[cfg(not(feature = "fault-injection"))]
pub(crate) fn fault_hook() -> impl FnMut(Stage<'_>) -> std::io::Result<()> {
    |_| Ok(())
}

#[cfg(feature = "fault-injection")]
fn fault_at(fault: Option<&str>, stage: Stage<'_>) -> std::io::Result<()> {
    let Some((action, at)) = fault.and_then(|f| f.split_once('@')) else {
        return Ok(());
    };
    if at != stage.to_string() {
        return Ok(());
    }
    match action {
        "kill" => std::process::abort(),
        // Stopped as by SIGSTOP or ^Z, holding the directory's lock, until SIGCONT.
        #[allow(unsafe_code)]
        // SAFETY: raise(3) with a valid signal number; no memory is involved.
        "stop" => unsafe {
            libc::raise(libc::SIGSTOP);
            Ok(())
        },
        "enospc" => Err(std::io::Error::new(
            std::io::ErrorKind::StorageFull,
            "No space left on device (injected)",
        )),
        _ => Ok(()),
    }
}

/// What `chart` prints, in the shape `design` prints it: the files written, the chart's
/// promise, the rows and kilograms passing (none of them with `quiet`), the changes
/// against `--compare`'s chart, then one line per run of rows not to rig; with
/// `explain` the claim's method and each such row's deciding figure.
fn print_summary(chart: &Chart, written: &[PathBuf], quiet: bool, explain: bool) {
    if !quiet {
        print_head(chart, written, explain);
    }
    // The change report first: its verdict changes are what a re-run is for.
    print_changes(chart, explain);
    print_not_passing(chart, "Rows that do not pass", &|_| Vec::new(), !explain);
}

/// The head of `chart`'s and `design`'s summary: the files written, the chart's mark
/// when it is not for rigging, its promise (and with `explain` how it was reached),
/// the rows and kilograms passing.
pub(crate) fn print_head(chart: &Chart, written: &[PathBuf], explain: bool) {
    outln!("{}", wrote_line(written));
    if let Some(why) = &chart.not_for_rigging {
        outln!("{}: {why}", retrorig::chart::model::NOT_FOR_RIGGING);
    }
    let claim = &chart.validation.claim;
    outln!("\n{}", claim.promise());
    if explain {
        outln!("{}", claim.statement());
    }
    outln!("{}", passing_line(chart));
}

/// The rows and weight that pass, and under which criterion: "69 of 108 rows pass;
/// 8,516 of 24,100 kg do not (every load of a row judged)".
fn passing_line(chart: &Chart) -> String {
    let rows = &chart.validation.rows;
    let pass = rows.iter().filter(|r| r.verdict == Verdict::Pass).count();
    let not: f64 = rows
        .iter()
        .filter(|r| r.verdict != Verdict::Pass)
        .map(|r| r.row.to_kg - r.row.from_kg)
        .sum();
    let span = chart.validation.max_mass_kg - chart.validation.min_mass_kg;
    let criterion = match chart.validation.criteria.loads {
        LoadCriterion::Each => "every load of a row judged",
        LoadCriterion::Uniform => "loads uniform over each row, the report's criterion",
    };
    format!(
        "{pass} of {} rows pass; {} of {} kg do not ({criterion}).",
        rows.len(),
        wording::mass(not),
        wording::mass(span)
    )
}

/// `wrote out/: rigging-chart.pdf, …, chart-set.json`: the set's files in one line.
pub(crate) fn wrote_line(written: &[PathBuf]) -> String {
    let dir = written
        .first()
        .and_then(|p| p.parent())
        .map_or_else(String::new, |d| format!("{}/", d.display()));
    let mut names: Vec<String> = written
        .iter()
        .filter_map(|p| p.file_name())
        .map(|n| n.to_string_lossy().into_owned())
        .collect();
    if !names.iter().any(|n| n == retrorig::io::MANIFEST) {
        names.push(retrorig::io::MANIFEST.to_string());
    }
    format!("wrote {dir}: {}", names.join(", "))
}

/// The most runs of rows not to rig a default summary prints: with its other lines,
/// the summary stays within a terminal's page; the rest are counted.
const COMPACT_RUNS: usize = 8;

/// The rows of `chart` that do not pass under `heading`, one line each as every output
/// words them — the row, DO NOT RIG, the verdict and its deciding figure — then what
/// to do instead, then the lines `more` gives for the row (0-based in `chart.rows`).
/// `compact`: one line for each run of rows with one instruction ([`Chart::not_to_rig_runs`]),
/// the first [`COMPACT_RUNS`] of them; the deciding figures stay in the chart's files.
pub(crate) fn print_not_passing(
    chart: &Chart,
    heading: &str,
    more: &dyn Fn(usize) -> Vec<String>,
    compact: bool,
) {
    let not_passing: Vec<_> = chart
        .rows
        .iter()
        .filter(|r| r.verdict != Verdict::Pass)
        .collect();
    if not_passing.is_empty() {
        return;
    }
    outln!("\n{heading} ({}):", not_passing.len());
    if compact {
        let lines: Vec<String> = chart
            .not_to_rig_runs()
            .iter()
            .map(ToString::to_string)
            .collect();
        for line in lines.iter().take(COMPACT_RUNS) {
            outln!("  {line}");
        }
        if lines.len() > COMPACT_RUNS {
            outln!(
                "  … and {} more (every row: rigging-chart.csv, the chart's pages, or --explain)",
                lines.len() - COMPACT_RUNS
            );
        }
        return;
    }
    for r in not_passing {
        outln!(
            "  row {}, {}: {} — {}: {}",
            r.row,
            r.range,
            r.instruction,
            r.verdict.label(),
            r.deciding_words
        );
        if let Some(instead) = &r.instead {
            outln!("      Instead: {instead}");
        }
        for line in more(r.row - 1) {
            outln!("      {line}");
        }
    }
}
