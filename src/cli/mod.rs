//! The command line: clap's flags, checked and turned into the library's plans, run, and
//! the results printed. The library never sees clap; this module (part of the binary)
//! is the only code that touches stdout, stderr and the clock, and, with the chart and
//! design writers, the file system.
//!
//! One file per subcommand, each turning its arguments into a plan (the data set loaded
//! once, the run plan, the outputs) and then running it. The flag groups every command
//! shares ([`DataArgs`], [`McArgs`], [`ScenarioArgs`]) are declared here once and
//! flattened. Exit codes: 0 ok, 1 a validation gate failed (`--strict`), 2 bad input or
//! usage, 3 a file the system would not read or write ([`Failure::io`]).

#[macro_use]
pub(crate) mod stream;

mod bench;
mod case;
mod chart;
mod design;
mod lookup;
mod plan;
mod simulate;
mod study;
mod tables;
mod tune;

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use serde::Serialize;

use retrorig::data::Preset;
use retrorig::data::{DataError, DataFiles, Dataset};
use retrorig::io::WriteError;
use retrorig::model::descent::SlopeForm;
use retrorig::montecarlo::engine::{thread_pool, RunPlan};
use retrorig::montecarlo::overrides::{Override, OverrideError};
use retrorig::montecarlo::sampling::{SamplingDesign, Scenario};
use retrorig::plan::mission::MissionError;
use retrorig::render::layout::LayoutError;
use retrorig::solver::{solve, SolveError, Tables};
use retrorig::study::calibrate::DesignCondition;

/// The process's exit codes, as the README and `--help` state them (0 is success).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Exit {
    /// A validation gate failed: `--strict` with a row not passing, a lookup or plan
    /// of a load not to be rigged or not GO, a comparison that lost a passing weight.
    Gate = 1,
    /// Bad input or usage.
    Usage = 2,
    /// A file could not be read or written.
    Io = 3,
}

impl From<Exit> for i32 {
    fn from(e: Exit) -> i32 {
        e as i32
    }
}

/// A failure to report: one line on stderr and an exit code.
#[derive(Debug)]
pub struct Failure {
    pub code: Exit,
    pub message: String,
}

impl Failure {
    /// A gate that did not pass (exit code 1), after the answer was given.
    pub fn gate(message: impl Into<String>) -> Failure {
        Failure {
            code: Exit::Gate,
            message: message.into(),
        }
    }

    /// Bad input or usage (exit code 2).
    pub fn usage(message: impl Into<String>) -> Failure {
        Failure {
            code: Exit::Usage,
            message: message.into(),
        }
    }

    /// The file system refused a read or a write: the disk full, permissions, a
    /// directory in the way (exit code 3).
    pub fn io(message: impl Into<String>) -> Failure {
        Failure {
            code: Exit::Io,
            message: message.into(),
        }
    }

    /// A file the command line names could not be read because of `e`: usage (2) when
    /// it does not exist, since then the flag names nothing, or when it reads but is
    /// not text (not UTF-8: a file that reads but is wrong); otherwise I/O (3).
    pub fn unreadable(e: &std::io::Error, message: impl Into<String>) -> Failure {
        if matches!(
            e.kind(),
            std::io::ErrorKind::NotFound | std::io::ErrorKind::InvalidData
        ) {
            Failure::usage(message)
        } else {
            Failure::io(message)
        }
    }

    /// A data set refused: its content is usage (2), a file that cannot be read as
    /// [`Failure::unreadable`].
    pub fn data(e: &DataError) -> Failure {
        match e {
            DataError::Io { source, .. } => Failure::unreadable(source, e.to_string()),
            DataError::Invalid { .. } => Failure::usage(e.to_string()),
        }
    }
}

/// A data set refused, as [`Failure::data`] reports it wherever a command loads one.
impl From<DataError> for Failure {
    fn from(e: DataError) -> Failure {
        Failure::data(&e)
    }
}

/// Templates refused (`--templates`, or the embedded ones): bad input (exit code 2).
impl From<LayoutError> for Failure {
    fn from(e: LayoutError) -> Failure {
        Failure::usage(e.to_string())
    }
}

/// Files the file system would not write (`retrorig::io`'s writers): I/O (exit code 3).
impl From<WriteError> for Failure {
    fn from(e: WriteError) -> Failure {
        Failure::io(e.to_string())
    }
}

/// A mission's loads or zones refused (`plan --loads`, `--zones`): bad input (exit code
/// 2), the message naming the file and line.
impl From<MissionError> for Failure {
    fn from(e: MissionError) -> Failure {
        Failure::usage(e.to_string())
    }
}

#[derive(Parser, Debug)]
#[command(
    name = "retrorig",
    version,
    about = "Validated rigging charts for the retrorocket soft landing of airdropped cargo",
    after_help = "Exit codes: 0 ok, 1 a validation gate failed (--strict; lookup or plan of a load not to be rigged or not GO), 2 bad input or usage, 3 a file could not be read or written (disk, permissions, a directory in the way)."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Monte Carlo of the report's aggregate mode: impact-velocity statistics per temperature.
    Simulate(simulate::SimulateArgs),
    /// One deterministic landing: the nine dependent variables and the regime.
    Case(case::CaseArgs),
    /// Calibrate probe length, primary burn time, delay and sustainer burn time (the report's four criteria).
    Tune(tune::TuneArgs),
    /// Measure the Monte Carlo throughput (sampling, model and statistics).
    Bench(bench::BenchArgs),
    /// Solve the mass-class tables (parachutes, primary and sustainer packs) and the rigging rows.
    Tables(tables::TablesArgs),
    /// The rig for one load: `lookup 6600 lb`, `lookup 2994 kg`.
    Lookup(lookup::LookupArgs),
    /// Validate every rigging row by Monte Carlo and write the chart (PDF, CSV, JSON).
    #[command(mut_arg("cases", |a| a.help(ROW_CASES_HELP)))]
    Chart(chart::ChartArgs),
    /// One drop's risk in its own conditions, from the chart's rig: GO / NO GO /
    /// UNDECIDED and the load card (`plan 6600 lb --elevation 300 --wind 0..6`), or a
    /// whole mission (`plan --loads FILE.csv`).
    #[command(mut_arg("cases", |a| a.help(PLAN_CASES_HELP)))]
    Plan(plan::PlanArgs),
    /// Engineering studies: what drives impact velocity, and what to change.
    Study(study::StudyArgs),
    /// The main job: find a rig for every row that passes at every temperature, confirm
    /// it on fresh random numbers, and write the chart (PDF, CSV, JSON) and design.json.
    #[command(mut_arg("cases", |a| a.help(ROW_CASES_HELP)))]
    Design(design::DesignArgs),
}

/// `--cases` of `plan`.
const PLAN_CASES_HELP: &str =
    "Landing cases per temperature at the first look (default 2048 with --estimator tail, 16384 with --estimator plain; more while a criterion is open, to --max-cases)";

/// `--cases` of the commands that validate chart rows.
const ROW_CASES_HELP: &str =
    "Landing cases per row and temperature at the first look (default 2048 with --estimator tail, 16384 with --estimator plain; rounded up to whole batches of 64; more while a criterion is open, to --max-cases)";

/// Parse the arguments and run; `Err` carries the message and exit code.
pub fn run(args: impl IntoIterator<Item = std::ffi::OsString>) -> Result<(), Failure> {
    use clap::{CommandFactory, FromArgMatches};
    let parsed = values_may_start_with_a_hyphen(Cli::command())
        .try_get_matches_from(args)
        .and_then(|m| Cli::from_arg_matches(&m));
    let cli = match parsed {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                out!("{e}");
                return Ok(());
            }
            return Err(Failure::usage(clap_error_line(&escaped_inputs(&e))));
        }
    };
    lock_waiting()?;
    // One pool for the whole command, sized by its --threads: the engine and the
    // validation run on it and start no threads of their own.
    let pool = thread_pool(cli.command.threads())
        .map_err(|e| Failure::usage(format!("--threads: could not start the workers: {e}")))?;
    pool.install(|| cli.command.run())
}

/// The environment variable that bounds a writer's wait for another run's lock on an
/// output directory, in seconds (default 60).
pub(crate) const LOCK_WAIT_VAR: &str = "RETRORIG_LOCK_WAIT";

/// How this process's writers wait for another run's lock on an output directory:
/// at most [`LOCK_WAIT_VAR`] seconds, saying so once on stderr.
fn lock_waiting() -> Result<(), Failure> {
    use retrorig::io::{set_waiting, Waiting, DEFAULT_LOCK_WAIT};
    let timeout = match std::env::var(LOCK_WAIT_VAR) {
        Err(_) => DEFAULT_LOCK_WAIT,
        Ok(text) => match text.trim().parse::<f64>() {
            Ok(s) if s.is_finite() && (0.0..=86_400.0).contains(&s) => {
                std::time::Duration::from_secs_f64(s)
            }
            _ => {
                return Err(Failure::usage(format!(
                    "{LOCK_WAIT_VAR}={:?}: not a wait in seconds; give 0 to 86400",
                    text.chars().take(20).collect::<String>()
                )))
            }
        },
    };
    set_waiting(Waiting {
        timeout,
        notice: |m| errln!("{m}"),
    });
    Ok(())
}

impl Command {
    /// `--threads` of the commands that run the Monte Carlo.
    fn threads(&self) -> Option<usize> {
        match self {
            Command::Simulate(a) => a.mc.threads,
            Command::Tune(a) => a.mc.threads,
            Command::Chart(a) => a.job.mc.threads,
            Command::Design(a) => a.job.mc.threads,
            Command::Plan(a) => a.mc.threads,
            Command::Study(a) => a.threads(),
            Command::Case(_) | Command::Bench(_) | Command::Tables(_) | Command::Lookup(_) => None,
        }
    }

    fn run(self) -> Result<(), Failure> {
        match self {
            Command::Simulate(a) => simulate::run(a),
            Command::Case(a) => case::run(a),
            Command::Tune(a) => tune::run(a),
            Command::Bench(a) => bench::run(a),
            Command::Tables(a) => tables::run(a),
            Command::Lookup(a) => lookup::run(a),
            Command::Chart(a) => chart::run(a),
            Command::Study(a) => study::run(a),
            Command::Design(a) => design::run(a),
            Command::Plan(a) => plan::run(a),
        }
    }
}

/// `cmd` with every flag's value allowed to start with `-`, so `--mass-kg -inf` and
/// `--set M.sd_scale=-1` reach the value's own check, which says what is accepted,
/// instead of clap's "unexpected argument '-i'". A flag given where a value belongs
/// (`--cases --seed 3`) is then that value, refused by the same check.
fn values_may_start_with_a_hyphen(cmd: clap::Command) -> clap::Command {
    cmd.mut_args(|a| {
        if a.get_action().takes_values() && !a.is_positional() {
            a.allow_hyphen_values(true)
        } else {
            a
        }
    })
    .mut_subcommands(values_may_start_with_a_hyphen)
}

/// `message` with every control character (a newline or tab from an echoed input)
/// written as its escape, so the error stays one line.
pub(crate) fn one_line(message: &str) -> String {
    message
        .chars()
        .map(|c| {
            if c.is_control() {
                c.escape_default().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// clap's error text with every input it echoes (a value, an argument) written with
/// its control characters escaped, so that a newline typed into a value does not cut
/// the error in two.
fn escaped_inputs(e: &clap::Error) -> String {
    use clap::error::ContextValue;
    let mut text = e.to_string();
    let escape = one_line;
    // A value parser's own message echoes the value too.
    if let Some(source) = std::error::Error::source(e).map(ToString::to_string) {
        if source.chars().any(char::is_control) {
            text = text.replace(&source, &escape(&source));
        }
    }
    for (_, value) in e.context() {
        let inputs: Vec<&String> = match value {
            ContextValue::String(s) => vec![s],
            ContextValue::Strings(list) => list.iter().collect(),
            _ => Vec::new(),
        };
        for raw in inputs {
            if raw.chars().any(char::is_control) {
                text = text.replace(raw.as_str(), &escape(raw));
            }
        }
    }
    text
}

/// clap's error as one line: its first line names the flag and the reason; where that
/// line ends in a colon (a list of missing arguments follows), the list is joined on.
fn clap_error_line(text: &str) -> String {
    let mut lines = text.lines().map(str::trim).filter(|l| !l.is_empty());
    let first = lines.next().unwrap_or("error: bad arguments");
    let first = first.trim_start_matches("error: ");
    let rest: Vec<&str> = lines.take_while(|l| !l.starts_with("Usage:")).collect();
    // clap's "did you mean" ("tip: a similar subcommand exists: 'design'") goes on
    // the line; its other tips (how to pass a value starting with `-`) too.
    let (tips, items): (Vec<&str>, Vec<&str>) =
        rest.into_iter().partition(|l| l.starts_with("tip:"));
    let mut line = match first.strip_suffix(':') {
        Some(head) if !items.is_empty() => format!("{head}: {}", items.join(", ")),
        _ => first.to_string(),
    };
    for tip in tips {
        line += &format!(" ({tip})");
    }
    line
}

/// Where the data come from: one flag, every command.
#[derive(Args, Debug, Clone)]
pub(crate) struct DataArgs {
    /// Data directory (parachutes.csv, primary-motors.csv, sustainer-motors.csv,
    /// system.json, optional variables.json) instead of the embedded report system.
    #[arg(long, value_name = "DIR")]
    pub(crate) data: Option<PathBuf>,
}

impl DataArgs {
    /// The data set, loaded once per command.
    pub(crate) fn load(&self) -> Result<Dataset, Failure> {
        Ok(Dataset::load(self.data.as_deref())?)
    }
}

/// The chart a command works on: the data and the system minimum mass it is solved from.
#[derive(Args, Debug, Clone)]
pub(crate) struct ChartSource {
    #[command(flatten)]
    pub(crate) data: DataArgs,
    /// System minimum mass Msm, kg: the tables are solved from it (default: the data's minimum).
    #[arg(long, value_name = "KG", value_parser = parse_mass, allow_hyphen_values = true)]
    pub(crate) min_mass: Option<f64>,
}

impl ChartSource {
    /// The data set and its tables solved from `--min-mass`.
    pub(crate) fn load(&self) -> Result<(Dataset, Tables), Failure> {
        let (_, data, tables) = self.load_with_files()?;
        Ok((data, tables))
    }

    /// As [`ChartSource::load`], with the bytes the data set was read from (what a
    /// catalogue suggestion edits).
    pub(crate) fn load_with_files(&self) -> Result<(DataFiles, Dataset, Tables), Failure> {
        let files = DataFiles::load(self.data.data.as_deref())?;
        let data = Dataset::from_files(&files)?;
        let tables = solve_tables(&data, self.min_mass)?;
        Ok((files, data, tables))
    }
}

/// Solve the data's tables from `min_mass` (default: the data's minimum).
pub(crate) fn solve_tables(data: &Dataset, min_mass: Option<f64>) -> Result<Tables, Failure> {
    let m = min_mass.unwrap_or(data.catalogue.system().min_mass_kg);
    let tables = solve(&data.catalogue, m).map_err(|e| match e {
        // Only the minimum mass is the flag's; the rest is the data's, named by place.
        SolveError::MinMass { .. } => Failure::usage(format!(
            "--min-mass {}: {e}",
            retrorig::output::wording::echo(m)
        )),
        _ => Failure::usage(e.to_string()),
    })?;
    // Allowed (an engineer may study such a catalogue), but said once, at the start.
    for w in tables.far_from_target(&data.catalogue) {
        errln!("warning: {w}");
    }
    Ok(tables)
}

/// Options shared by every Monte Carlo command.
#[derive(Args, Debug, Clone)]
pub(crate) struct McArgs {
    /// Landing cases per temperature (default 100000).
    #[arg(long, value_name = "N", value_parser = case_count(), allow_hyphen_values = true)]
    pub(crate) cases: Option<u64>,
    /// Master seed: the same seed gives the same output whatever the thread count.
    #[arg(long, default_value_t = 1, value_name = "N", value_parser = parse_seed, allow_hyphen_values = true)]
    pub(crate) seed: u64,
    /// Sampling design.
    #[arg(long, value_enum, value_name = "CHOICE", default_value_t = Sampling::Random)]
    pub(crate) sampling: Sampling,
    /// Worker threads (default: all cores). Does not change the results.
    #[arg(long, value_name = "N", value_parser = thread_count(), allow_hyphen_values = true)]
    pub(crate) threads: Option<usize>,
}

impl McArgs {
    /// The cases a job spends: these flags with `--max-cases` and `--estimator`.
    pub(crate) fn cases(
        &self,
        max: Option<u64>,
        estimator: retrorig::verdict::validate::Estimator,
    ) -> retrorig::job::cases::Cases {
        retrorig::job::cases::Cases {
            first: self.cases,
            max,
            seed: self.seed,
            sampling: self.sampling.into(),
            estimator,
        }
    }

    /// The run plan, with `default_cases` where `--cases` is not given. (`--threads`
    /// sizes the command's pool, which every run uses.)
    pub(crate) fn plan(&self, default_cases: u64) -> RunPlan {
        RunPlan::new(
            self.cases.unwrap_or(default_cases),
            self.seed,
            self.sampling.into(),
        )
    }
}

/// Options that modify the data's variables and the model.
#[derive(Args, Debug, Clone)]
pub(crate) struct ScenarioArgs {
    /// Override one distribution: VAR.FIELD=VALUE, FIELD one of mean, sd, sd_scale
    /// (normal) or min, max, mean, sd_scale (uniform); VAR a key or symbol (M, L, tr, Rp/M…).
    #[arg(long = "set", value_name = "VAR.FIELD=VALUE", value_parser = parse_override)]
    pub(crate) set: Vec<Override>,
    /// Slope term of the sustainer equation: the corrected closing speed or the printed eq. 14.
    #[arg(long, value_enum, value_name = "CHOICE", default_value_t = SlopeFormChoice::Corrected)]
    pub(crate) eq14: SlopeFormChoice,
}

impl ScenarioArgs {
    /// Apply the `--set` overrides to `s`, in order.
    pub(crate) fn apply(&self, s: &mut Scenario) -> Result<(), Failure> {
        s.apply_all(&self.set)
            .map_err(|(o, e)| set_failure(&o, &e))?;
        // Each override is checked as it applies; this catches what came before them
        // (a preset's or the tables' σ of the thrust ratios).
        s.check()
            .map_err(|m| Failure::usage(format!("the scenario to run: {m}")))
    }
}

/// The one-line report of an override that does not apply.
pub(crate) fn set_failure(o: &Override, e: &OverrideError) -> Failure {
    Failure::usage(format!("--set {o}: {e}"))
}

fn parse_override(s: &str) -> Result<Override, String> {
    s.parse().map_err(|e: OverrideError| e.to_string())
}

/// The sampling designs (mirrors [`SamplingDesign`]).
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Sampling {
    /// Independent random draws.
    Random,
    /// Latin hypercube, stratified within each chunk of cases.
    Lhs,
}

impl From<Sampling> for SamplingDesign {
    fn from(s: Sampling) -> SamplingDesign {
        match s {
            Sampling::Random => SamplingDesign::Random,
            Sampling::Lhs => SamplingDesign::Lhs,
        }
    }
}

/// The slope term of eq. 14 (mirrors [`SlopeForm`]).
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum SlopeFormChoice {
    Corrected,
    Printed,
}

impl From<SlopeFormChoice> for SlopeForm {
    fn from(e: SlopeFormChoice) -> SlopeForm {
        match e {
            SlopeFormChoice::Corrected => SlopeForm::Corrected,
            SlopeFormChoice::Printed => SlopeForm::Printed,
        }
    }
}

/// The report's design conditions (mirrors [`DesignCondition`]).
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Condition {
    /// Fastest descent, least thrust, probe tipped, fastest upslope travel.
    #[value(name = "1")]
    One,
    /// Slowest descent, most thrust, probe square to the ground, travelling downslope.
    #[value(name = "2")]
    Two,
}

impl From<Condition> for DesignCondition {
    fn from(c: Condition) -> DesignCondition {
        match c {
            Condition::One => DesignCondition::One,
            Condition::Two => DesignCondition::Two,
        }
    }
}

/// A whole number in `lo..=hi`, else what `what` accepts.
fn whole_in(s: &str, lo: u64, hi: u64, what: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => Err(format!(
            "`{s}` is not {what}: a whole number from {lo} to {hi}"
        )),
    }
}

/// A case count: a whole number from 1 to 2³² − 1.
pub(crate) fn case_count() -> impl Fn(&str) -> Result<u64, String> + Clone + Send + Sync + 'static {
    |s| whole_in(s, 1, u64::from(u32::MAX), "a case count")
}

/// A thread count: a whole number from 1 to 1024.
pub(crate) fn thread_count(
) -> impl Fn(&str) -> Result<usize, String> + Clone + Send + Sync + 'static {
    |s| whole_in(s, 1, 1024, "a thread count").map(|n| n as usize)
}

pub(crate) fn parse_temperature(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if (150.0..=400.0).contains(&t) => Ok(t),
        Ok(t) => Err(format!("{t} K is outside 150–400 K")),
        Err(_) => Err(format!("`{s}` is not a temperature in kelvin (150–400)")),
    }
}

/// A master seed: a whole number from 0 to 2⁶⁴ − 1.
pub(crate) fn parse_seed(s: &str) -> Result<u64, String> {
    s.trim()
        .parse::<u64>()
        .map_err(|_| format!("`{s}` is not a seed: a whole number from 0 to {}", u64::MAX))
}

/// A chart row: a whole number from 1, as `tables` numbers the rows.
pub(crate) fn parse_row(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if n >= 1 => Ok(n),
        _ => Err(format!(
            "`{s}` is not a chart row: a whole number from 1 (as `tables` numbers them)"
        )),
    }
}

pub(crate) fn parse_mass(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(m) if m.is_finite() && m > 0.0 => Ok(m),
        _ => Err(format!(
            "`{s}` is not a mass: a positive number of kilograms"
        )),
    }
}

/// The aggregate preset called `name` in the data.
pub(crate) fn find_preset<'a>(data: &'a Dataset, name: &str) -> Result<&'a Preset, Failure> {
    let presets = &data.catalogue.system().aggregate_presets;
    presets
        .iter()
        .find(|p| p.name.eq_ignore_ascii_case(name.trim()))
        .ok_or_else(|| {
            let names: Vec<&str> = presets.iter().map(|p| p.name.as_str()).collect();
            Failure::usage(format!(
                "--system {name}: unknown system; one of {}",
                names.join(", ")
            ))
        })
}

/// The data's variables as preset `p` runs them (its σ of the thrust ratios), then the
/// `--set` overrides, so an override wins over the preset.
pub(crate) fn preset_scenario(
    data: &Dataset,
    p: &Preset,
    args: &ScenarioArgs,
) -> Result<Scenario, Failure> {
    let mut s = data.scenario.clone();
    s.set_thrust_ratio_sigmas(p.primary_sigma_g, p.sustainer_sigma_g);
    args.apply(&mut s)?;
    Ok(s)
}

pub(crate) fn to_json<T: Serialize>(v: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(v)
        .map_err(|e| Failure::usage(format!("could not write JSON: {e}")))
}

/// The chart `--chart` names, or the certified chart's default path when it exists;
/// without either, exit 1 with `what` and how to get a chart (`accepts`: the files the
/// command takes).
pub(crate) fn chart_path(
    given: Option<&std::path::Path>,
    what: &str,
    accepts: &str,
) -> Result<std::path::PathBuf, Failure> {
    use retrorig::job::held::DEFAULT_CHART;
    retrorig::job::held::chart_path(given).ok_or_else(|| {
        Failure::gate(format!(
            "{what} ({DEFAULT_CHART} does not exist): make the certified chart with `retrorig design`, or pass the chart you hold with --chart FILE ({accepts})"
        ))
    })
}

/// The chart at `path`, read and checked as [`retrorig::job::held::read_held`] does,
/// made from the data of `data_args`: not vouched for by its manifest, exit 1; not a
/// chart, made from other data or not sane, 2; unreadable, 2 or 3 as
/// [`Failure::unreadable`] says. Also what `study --chart` and `simulate --chart` read.
pub(crate) fn held_chart(
    data_args: &DataArgs,
    data: &retrorig::data::Dataset,
    path: &std::path::Path,
) -> Result<retrorig::chart::held::HeldChart, Failure> {
    use retrorig::job::held::HeldChartError as E;
    retrorig::job::held::read_held(path, data, data_args.data.as_deref()).map_err(|e| {
        let message = format!("--chart {e}");
        match e {
            E::Unreadable { source, .. } => Failure::unreadable(&source, message),
            E::NotVouched(_) => Failure::gate(message),
            E::Manifest(_) | E::NotAChart(_) | E::OtherData { .. } | E::Insane(_) => {
                Failure::usage(message)
            }
        }
    })
}

/// Refuse a chart made from data marked not for rigging, or one whose own file carries
/// the mark ([`retrorig::job::held::riggable`]): exit 1; `lookup` and `plan` give no rig
/// from it.
pub(crate) fn riggable(
    data: &retrorig::data::Dataset,
    held: &retrorig::chart::held::HeldChart,
    path: &std::path::Path,
) -> Result<(), Failure> {
    retrorig::job::held::riggable(data, held, path)
        .map_err(|e| Failure::gate(format!("--chart {e}")))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_list_of_missing_arguments_stays_on_the_line() {
        let text = "error: the following required arguments were not provided:\n  --set-range <VAR.FIELD=FROM:TO:STEPS>\n\nUsage: retrorig study vary --set-range <VAR.FIELD=FROM:TO:STEPS>\n\nFor more information, try '--help'.\n";
        assert_eq!(
            clap_error_line(text),
            "the following required arguments were not provided: --set-range <VAR.FIELD=FROM:TO:STEPS>"
        );
        assert_eq!(
            clap_error_line("error: unexpected argument '--bogus' found\n\nUsage: x\n"),
            "unexpected argument '--bogus' found"
        );
    }

    #[test]
    fn every_subcommand_parses_its_help() {
        use clap::CommandFactory;
        Cli::command().debug_assert();
    }
}
