//! The command line: flags are parsed and checked here, turned into library objects,
//! and the results printed. Only this module touches stdout, stderr and the clock.
//!
//! Exit codes: 0 ok, 1 a validation gate failed (`chart --strict`), 2 bad input or usage.

use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

use clap::{Args, Parser, Subcommand};
use serde::Serialize;

use crate::calibrate::{self, DesignCondition, Envelope};
use crate::catalogue::Preset;
use crate::dataset::Dataset;
use crate::descent::{land, Conditions, Landing, SlopeForm};
use crate::engine::{default_threads, simulate, RunPlan, RunSummary};
use crate::lookup::{describe, lookup, Answer};
use crate::sampling::{Design, Dist, Scenario, Var};
use crate::solver::{solve, tables_text, write_tables_csv, Tables};

/// A failure to report: one line on stderr and an exit code.
#[derive(Debug)]
pub struct Failure {
    pub code: i32,
    pub message: String,
}

impl Failure {
    /// Bad input or usage (exit code 2).
    pub fn usage(message: impl Into<String>) -> Failure {
        Failure {
            code: 2,
            message: message.into(),
        }
    }
}

#[derive(Parser, Debug)]
#[command(
    name = "retrorig",
    version,
    about = "Validated rigging charts for the retrorocket soft landing of airdropped cargo",
    after_help = "Exit codes: 0 ok, 1 a validation gate failed (--strict), 2 bad input or usage."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Monte Carlo of the report's aggregate mode: impact-velocity statistics per temperature.
    Simulate(SimulateArgs),
    /// One deterministic landing: the nine dependent variables and the regime.
    Case(CaseArgs),
    /// Calibrate probe length, primary burn time, delay and sustainer burn time (SPEC §4).
    Tune(TuneArgs),
    /// Measure the Monte Carlo throughput (sampling, model and statistics).
    Bench(BenchArgs),
    /// Solve the mass-class tables (parachutes, primary and sustainer packs) and the rigging rows.
    Tables(TablesArgs),
    /// The rig for one load: `lookup 6600 lb`, `lookup 2994 kg`.
    Lookup(LookupArgs),
    /// Validate every rigging row by Monte Carlo and write the chart (PDF, CSV, JSON).
    Chart(ChartArgs),
    /// Engineering studies: what drives impact velocity, and what to change.
    Study(crate::study::cli::StudyArgs),
    /// Find a rig for every row that passes at every temperature, and write the chart (PDF, CSV, JSON) and design.json.
    Design(DesignArgs),
}

/// `retrorig design`: the options of `chart` that apply, read into the library's
/// [`crate::design::driver::DesignOptions`].
#[derive(Args, Debug)]
struct DesignArgs {
    /// Data directory instead of the embedded report system.
    #[arg(long, value_name = "DIR")]
    data: Option<PathBuf>,
    /// Templates directory (chart-layout.json, notes.md) instead of the embedded ones.
    #[arg(long, value_name = "DIR")]
    templates: Option<PathBuf>,
    /// System minimum mass Msm, kg (default: the data's minimum).
    #[arg(long, value_name = "KG", value_parser = parse_mass)]
    min_mass: Option<f64>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
    /// Cases per row and temperature of the confirmation; the search's budget follows it.
    #[arg(long, default_value_t = 20_000, value_parser = parse_cases, allow_negative_numbers = true)]
    cases: u64,
    /// Cap on the confirmation's cases per row and temperature (default 16 × --cases).
    #[arg(long, value_parser = parse_cases)]
    max_cases: Option<u64>,
    /// Master seed (the search draws from an independent stream derived from it).
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Sampling design.
    #[arg(long, value_enum, default_value_t = Design::Random)]
    sampling: Design,
    /// Worker threads (default: all cores). Does not change the results.
    #[arg(long, value_parser = parse_threads)]
    threads: Option<usize>,
    /// Exit with code 1 (after writing everything) if any row fails or is undecided.
    #[arg(long)]
    strict: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

#[derive(Args, Debug)]
struct TablesArgs {
    /// Data directory instead of the embedded report system.
    #[arg(long, value_name = "DIR")]
    data: Option<PathBuf>,
    /// System minimum mass Msm, kg (default: the data's minimum).
    #[arg(long, value_name = "KG", value_parser = parse_mass)]
    min_mass: Option<f64>,
    /// Print CSV.
    #[arg(long, conflicts_with = "json")]
    csv: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
struct LookupArgs {
    /// The load's weight and unit: `6600 lb`, `6600lb`, `2994 kg`.
    #[arg(required = true, num_args = 1..=2, value_name = "WEIGHT [UNIT]", allow_negative_numbers = true)]
    weight: Vec<String>,
    /// Data directory instead of the embedded report system.
    #[arg(long, value_name = "DIR")]
    data: Option<PathBuf>,
    /// System minimum mass Msm, kg (default: the data's minimum).
    #[arg(long, value_name = "KG", value_parser = parse_mass)]
    min_mass: Option<f64>,
    /// Print JSON `{"mass_kg", "row"}`.
    #[arg(long)]
    json: bool,
}

#[derive(Args, Debug)]
struct ChartArgs {
    /// Data directory instead of the embedded report system.
    #[arg(long, value_name = "DIR")]
    data: Option<PathBuf>,
    /// Templates directory (chart-layout.json, notes.md) instead of the embedded ones.
    #[arg(long, value_name = "DIR")]
    templates: Option<PathBuf>,
    /// System minimum mass Msm, kg (default: the data's minimum).
    #[arg(long, value_name = "KG", value_parser = parse_mass)]
    min_mass: Option<f64>,
    /// Output directory.
    #[arg(long, value_name = "DIR", default_value = "out")]
    out: PathBuf,
    /// Cases per row and temperature (more, up to --max-cases, where an interval straddles a limit).
    #[arg(long, default_value_t = 20_000, value_parser = parse_cases, allow_negative_numbers = true)]
    cases: u64,
    /// Cap on the cases per row and temperature (default 16 × --cases).
    #[arg(long, value_parser = parse_cases)]
    max_cases: Option<u64>,
    /// Master seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Sampling design.
    #[arg(long, value_enum, default_value_t = Design::Random)]
    sampling: Design,
    /// Worker threads (default: all cores). Does not change the results.
    #[arg(long, value_parser = parse_threads)]
    threads: Option<usize>,
    /// Compare with the chart previously written in OLD_DIR (its validation.json).
    #[arg(long, value_name = "OLD_DIR")]
    compare: Option<PathBuf>,
    /// Exit with code 1 (after writing everything) if any row fails or is undecided.
    #[arg(long)]
    strict: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

/// Options shared by every Monte Carlo command.
#[derive(Args, Debug, Clone)]
pub(crate) struct McArgs {
    /// Number of landing cases per temperature (a whole number ≥ 1).
    #[arg(long, default_value_t = 100_000, value_parser = parse_cases, allow_negative_numbers = true)]
    cases: u64,
    /// Master seed: the same seed gives the same output whatever the thread count.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Sampling design.
    #[arg(long, value_enum, default_value_t = Design::Random)]
    sampling: Design,
    /// Worker threads (default: all cores). Does not change the results.
    #[arg(long, value_parser = parse_threads)]
    threads: Option<usize>,
}

impl McArgs {
    pub(crate) fn plan(&self) -> RunPlan {
        RunPlan {
            cases: self.cases,
            seed: self.seed,
            design: self.sampling,
            threads: self.threads.unwrap_or_else(default_threads),
        }
    }
}

/// Options that pick and modify the variables.
#[derive(Args, Debug, Clone)]
pub(crate) struct ScenarioArgs {
    /// Data directory (parachutes.csv, primary-motors.csv, sustainer-motors.csv,
    /// system.json, optional variables.json) instead of the embedded report system.
    #[arg(long, value_name = "DIR")]
    pub(crate) data: Option<PathBuf>,
    /// Override one distribution: VAR.FIELD=VALUE, FIELD one of mean, sd, sd_scale
    /// (normal) or min, max, mean, sd_scale (uniform); VAR a key or symbol (M, L, tr, Rp/M…).
    #[arg(long = "set", value_name = "VAR.FIELD=VALUE")]
    pub(crate) set: Vec<String>,
    /// Slope term of the sustainer equation: the corrected closing speed or the printed eq. 14.
    #[arg(long, value_enum, default_value_t = Eq14::Corrected)]
    pub(crate) eq14: Eq14,
}

#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Eq14 {
    Corrected,
    Printed,
}

impl From<Eq14> for SlopeForm {
    fn from(e: Eq14) -> SlopeForm {
        match e {
            Eq14::Corrected => SlopeForm::Corrected,
            Eq14::Printed => SlopeForm::Printed,
        }
    }
}

#[derive(Args, Debug)]
struct SimulateArgs {
    /// One of the data's aggregate presets: the report's systems I–VI (SPEC §3 σ of Rp/M and Rs/M).
    #[arg(long, conflicts_with = "min_mass")]
    system: Option<String>,
    /// System minimum mass, kg: σ of the thrust ratios from the rocket tables above it.
    #[arg(long, value_name = "KG", value_parser = parse_mass)]
    min_mass: Option<f64>,
    /// Ambient temperatures, K (comma-separated, each 150–400).
    #[arg(long, value_delimiter = ',', default_values_t = [233.0, 260.0, 288.0, 311.0], value_parser = parse_temperature)]
    temperature: Vec<f64>,
    /// Exceedance limits for impact velocity, m/s (comma-separated).
    #[arg(long, value_delimiter = ',', default_values_t = [3.0, 3.5], value_parser = parse_limit)]
    limits: Vec<f64>,
    /// Also print the report's frequency table (every 0.2 %) of impact velocity.
    #[arg(long)]
    frequency_table: bool,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    mc: McArgs,
    #[command(flatten)]
    scenario: ScenarioArgs,
}

#[derive(Args, Debug)]
struct CaseArgs {
    /// Ambient temperature, K (150–400).
    #[arg(long, default_value_t = 288.0, value_parser = parse_temperature)]
    temperature: f64,
    /// Start from one of the report's design conditions instead of the means.
    #[arg(long, value_enum)]
    design_condition: Option<DesignCondition>,
    /// System mass M, kg.
    #[arg(long, allow_negative_numbers = true)]
    mass_kg: Option<f64>,
    /// Sea-level pressure P0, kPa.
    #[arg(long, allow_negative_numbers = true)]
    sea_level_pressure_kpa: Option<f64>,
    /// Drag area NFCDS, m².
    #[arg(long, allow_negative_numbers = true)]
    drag_area_m2: Option<f64>,
    /// Altitude factor Af (1 at sea level, 0.832 at 1525 m).
    #[arg(long, allow_negative_numbers = true)]
    altitude_factor: Option<f64>,
    /// Horizontal velocity Vh, m/s.
    #[arg(long, allow_negative_numbers = true)]
    horizontal_velocity_mps: Option<f64>,
    /// Terrain slope α, degrees (+ uphill).
    #[arg(long, allow_hyphen_values = true)]
    slope_deg: Option<f64>,
    /// Oscillation angle θ, degrees.
    #[arg(long, allow_hyphen_values = true)]
    swing_deg: Option<f64>,
    /// Probe length L, m.
    #[arg(long, allow_negative_numbers = true)]
    probe_length_m: Option<f64>,
    /// Sensor delay and thrust build-up tr, s.
    #[arg(long, allow_negative_numbers = true)]
    sensor_delay_s: Option<f64>,
    /// Primary burn time at 288 K, s.
    #[arg(long, allow_negative_numbers = true)]
    primary_burn_time_s: Option<f64>,
    /// Primary thrust/mass at 288 K, G.
    #[arg(long, allow_negative_numbers = true)]
    primary_tmr_g: Option<f64>,
    /// Sustainer thrust/mass at 288 K, G.
    #[arg(long, allow_negative_numbers = true)]
    sustainer_tmr_g: Option<f64>,
    /// Sustainer burn time at 288 K, s.
    #[arg(long, allow_negative_numbers = true)]
    sustainer_burn_time_s: Option<f64>,
    /// Delay between primary burnout and sustainer ignition, s.
    #[arg(long, allow_negative_numbers = true)]
    delay_s: Option<f64>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    scenario: ScenarioArgs,
}

#[derive(Args, Debug)]
struct TuneArgs {
    /// One of the data's aggregate presets (the report's systems I–VI).
    #[arg(long, default_value = "I")]
    system: String,
    /// Cold end of the envelope, K.
    #[arg(long, default_value_t = 233.0, value_parser = parse_temperature)]
    cold: f64,
    /// Hot end of the envelope, K.
    #[arg(long, default_value_t = 311.0, value_parser = parse_temperature)]
    hot: f64,
    /// Print JSON.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    mc: McArgs,
    #[command(flatten)]
    scenario: ScenarioArgs,
}

#[derive(Args, Debug)]
struct BenchArgs {
    /// Cases per measurement.
    #[arg(long, default_value_t = 20_000_000, value_parser = parse_cases)]
    cases: u64,
    /// Repetitions; the best is reported.
    #[arg(long, default_value_t = 3)]
    repeat: u32,
    /// Sampling design.
    #[arg(long, value_enum, default_value_t = Design::Random)]
    sampling: Design,
}

fn parse_cases(s: &str) -> Result<u64, String> {
    match s.trim().parse::<u64>() {
        Ok(n) if (1..=u64::from(u32::MAX)).contains(&n) => Ok(n),
        _ => Err(format!(
            "`{s}` is not a case count: a whole number from 1 to {}",
            u32::MAX
        )),
    }
}

fn parse_threads(s: &str) -> Result<usize, String> {
    match s.trim().parse::<usize>() {
        Ok(n) if (1..=1024).contains(&n) => Ok(n),
        _ => Err(format!(
            "`{s}` is not a thread count: a whole number from 1 to 1024"
        )),
    }
}

pub(crate) fn parse_temperature(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(t) if (150.0..=400.0).contains(&t) => Ok(t),
        Ok(t) => Err(format!("{t} K is outside 150–400 K")),
        Err(_) => Err(format!("`{s}` is not a temperature in kelvin (150–400)")),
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

fn parse_limit(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!(
            "`{s}` is not a velocity limit: a number of m/s ≥ 0"
        )),
    }
}

/// Parse the arguments and run; `Err` carries the message and exit code.
pub fn run(args: impl IntoIterator<Item = std::ffi::OsString>) -> Result<(), Failure> {
    let cli = match Cli::try_parse_from(args) {
        Ok(c) => c,
        Err(e) => {
            use clap::error::ErrorKind;
            if matches!(
                e.kind(),
                ErrorKind::DisplayHelp
                    | ErrorKind::DisplayVersion
                    | ErrorKind::DisplayHelpOnMissingArgumentOrSubcommand
            ) {
                print!("{e}");
                return Ok(());
            }
            // clap's first line names the flag and the reason; the rest is usage hints.
            let text = e.to_string();
            let first = text.lines().next().unwrap_or("error: bad arguments");
            return Err(Failure::usage(first.trim_start_matches("error: ")));
        }
    };
    match cli.command {
        Command::Simulate(a) => cmd_simulate(a),
        Command::Case(a) => cmd_case(a),
        Command::Tune(a) => cmd_tune(a),
        Command::Bench(a) => cmd_bench(a),
        Command::Tables(a) => cmd_tables(a),
        Command::Lookup(a) => cmd_lookup(a),
        Command::Chart(a) => crate::cli_chart::run(a.into()),
        Command::Study(a) => crate::study::cli::run(a),
        Command::Design(a) => crate::design::driver::run(&crate::design::driver::DesignOptions {
            data: a.data,
            templates: a.templates,
            min_mass: a.min_mass,
            out: a.out,
            cases: a.cases,
            max_cases: a.max_cases.unwrap_or(a.cases.saturating_mul(16)),
            seed: a.seed,
            design: a.sampling,
            threads: a.threads,
            strict: a.strict,
            quiet: a.quiet,
        })
        .map(|_| ())
        .map_err(|e| Failure {
            code: e.exit_code(),
            message: e.to_string(),
        }),
    }
}

pub(crate) fn load_data(dir: Option<&std::path::Path>) -> Result<Dataset, Failure> {
    Dataset::load(dir).map_err(|e| Failure::usage(e.to_string()))
}

/// The data set with the `--set` overrides applied to its variables.
fn load_scenario(a: &ScenarioArgs) -> Result<(Dataset, Scenario), Failure> {
    let data = load_data(a.data.as_deref())?;
    let mut s = data.scenario.clone();
    for o in &a.set {
        s.apply_override(o).map_err(|e| Failure::usage(e.0))?;
    }
    Ok((data, s))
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

/// Set σ of the aggregate thrust ratios (in G), keeping their means.
pub(crate) fn apply_sigmas(s: &mut Scenario, primary_sigma_g: f64, sustainer_sigma_g: f64) {
    for (v, sd) in [
        (Var::PrimaryThrust, primary_sigma_g),
        (Var::SustainerThrust, sustainer_sigma_g),
    ] {
        let mean = s.dist(v).mean();
        s.set_dist(v, Dist::Normal { mean, sd });
    }
}

#[derive(Serialize)]
struct SimulateOutput {
    mode: &'static str,
    system: Option<String>,
    min_mass_kg: f64,
    cases: u64,
    seed: u64,
    sampling: Design,
    eq14: &'static str,
    primary_tmr_sigma_g: f64,
    sustainer_tmr_sigma_g: f64,
    runs: Vec<RunSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    frequency_tables: Option<Vec<Vec<(f64, f64)>>>,
}

fn cmd_simulate(a: SimulateArgs) -> Result<(), Failure> {
    let (data, mut scenario) = load_scenario(&a.scenario)?;
    // σ of the thrust ratios: a preset of the data, or the rocket tables above --min-mass.
    let (system, min_mass_kg, sp, ss) = match (&a.system, a.min_mass) {
        (_, Some(m)) => {
            let t = solve(&data.catalogue, m)
                .map_err(|e| Failure::usage(format!("--min-mass {m}: {e}")))?;
            let r = t.thrust_ratio_summary;
            (None, m, r.primary.sigma_g, r.sustainer.sigma_g)
        }
        (name, None) => {
            let p = find_preset(&data, name.as_deref().unwrap_or("I"))?;
            (
                Some(p.name.clone()),
                p.min_mass_kg,
                p.primary_sigma_g,
                p.sustainer_sigma_g,
            )
        }
    };
    let overridden = |v: Var| {
        a.scenario
            .set
            .iter()
            .any(|o| o.split_once('.').and_then(|(n, _)| Var::parse(n)) == Some(v))
    };
    // Overrides of the thrust ratios given with --set win over the preset's σ.
    let before = scenario.clone();
    apply_sigmas(&mut scenario, sp, ss);
    for v in [Var::PrimaryThrust, Var::SustainerThrust] {
        if overridden(v) {
            scenario.set_dist(v, before.dist(v));
        }
    }
    let plan = a.mc.plan();
    let form: SlopeForm = a.scenario.eq14.into();
    let mut runs = Vec::new();
    let mut tables = Vec::new();
    for &t in &a.temperature {
        let cond = Conditions::new(t, &scenario.temperature_model, form);
        let r = simulate(&scenario, &cond, &plan, &a.limits);
        if a.frequency_table {
            tables.push(crate::stats::frequency_table(&r.vi));
        }
        runs.push(r.summary(t));
    }
    let out = SimulateOutput {
        mode: "aggregate",
        system,
        min_mass_kg,
        cases: plan.cases,
        seed: plan.seed,
        sampling: plan.design,
        eq14: if form == SlopeForm::Printed {
            "printed"
        } else {
            "corrected"
        },
        primary_tmr_sigma_g: scenario.dist(Var::PrimaryThrust).sd(),
        sustainer_tmr_sigma_g: scenario.dist(Var::SustainerThrust).sd(),
        runs,
        frequency_tables: a.frequency_table.then_some(tables),
    };
    if a.json {
        println!("{}", to_json(&out)?);
    } else {
        print!("{}", simulate_text(&out));
    }
    Ok(())
}

pub(crate) fn to_json<T: Serialize>(v: &T) -> Result<String, Failure> {
    serde_json::to_string_pretty(v).map_err(|e| Failure {
        code: 2,
        message: format!("could not write JSON: {e}"),
    })
}

fn simulate_text(o: &SimulateOutput) -> String {
    let mut s = String::new();
    let sys = o
        .system
        .as_ref()
        .map_or_else(|| "tables-derived σ".to_string(), |n| format!("system {n}"));
    let _ = writeln!(
        s,
        "Aggregate Monte Carlo, {sys} (min mass {} kg): {} cases per temperature, seed {}, {} sampling, eq. 14 {}",
        o.min_mass_kg,
        o.cases,
        o.seed,
        if o.sampling == Design::Lhs { "Latin hypercube" } else { "random" },
        o.eq14
    );
    let _ = writeln!(
        s,
        "σ Rp/M {:.3} G, σ Rs/M {:.3} G. Impact velocity Vi in m/s; P(Vi > limit) with 95 % Wilson interval.\n",
        o.primary_tmr_sigma_g, o.sustainer_tmr_sigma_g
    );
    let _ = write!(
        s,
        "{:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
        "T K", "mean", "std", "min", "p2.5", "p50", "p97.5", "p99", "max", "skew", "kurt"
    );
    for e in o
        .runs
        .first()
        .map(|r| r.exceedance.as_slice())
        .unwrap_or(&[])
    {
        let _ = write!(s, "  {:>22}", format!("P(Vi>{})", e.limit_mps));
    }
    let _ = writeln!(s, "  {:>9} {:>8}", "below gnd", "ti p99 s");
    for r in &o.runs {
        let d = &r.impact_velocity_mps;
        let _ = write!(
            s,
            "{:>6.0} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>6.3} {:>6.2} {:>6.2}",
            r.temperature_k, d.mean, d.std, d.min, d.p2_5, d.p50, d.p97_5, d.p99, d.max, d.skewness, d.kurtosis
        );
        for e in &r.exceedance {
            let _ = write!(
                s,
                "  {:>6.2}% [{:>5.2},{:>5.2}]%",
                100.0 * e.fraction,
                100.0 * e.ci95[0],
                100.0 * e.ci95[1]
            );
        }
        let _ = writeln!(
            s,
            "  {:>8.3}% {:>8.3}",
            100.0 * r.burnout_below_ground_fraction,
            r.time_to_impact_s.p99
        );
    }
    let _ = writeln!(s, "\nRegimes (cases ending in each):");
    for r in &o.runs {
        let g = &r.regimes;
        let _ = writeln!(
            s,
            "{:>6.0} K  sustainer {}  delay {}  primary burn {}  after sustainer burnout {}  before ignition {}  (climbing at burnout {:.2}%)",
            r.temperature_k, g.sustainer, g.delay, g.primary_burn, g.after_sustainer_burnout, g.before_ignition, 100.0 * r.climbing_fraction
        );
    }
    if let Some(tables) = &o.frequency_tables {
        for (r, t) in o.runs.iter().zip(tables) {
            let _ = writeln!(
                s,
                "\nFrequency table of Vi at {} K (percent: m/s)",
                r.temperature_k
            );
            for row in t.chunks(5) {
                let line: Vec<String> = row
                    .iter()
                    .map(|(p, v)| format!("{p:5.1}%: {v:7.4}"))
                    .collect();
                let _ = writeln!(s, "{}", line.join("   "));
            }
        }
    }
    s
}

#[derive(Serialize)]
struct CaseOutput {
    temperature_k: f64,
    inputs: serde_json::Map<String, serde_json::Value>,
    h0_m: f64,
    h1_m: f64,
    h2_m: f64,
    h3_m: f64,
    v0_mps: f64,
    v2_mps: f64,
    v3_mps: f64,
    ti_s: f64,
    vi_mps: f64,
    regime: &'static str,
    climbing: bool,
}

fn cmd_case(a: CaseArgs) -> Result<(), Failure> {
    let (_, scenario) = load_scenario(&a.scenario)?;
    let mut sample = match a.design_condition {
        Some(dc) => calibrate::design_condition(&scenario, dc),
        None => scenario.mean_sample(),
    };
    let given = [
        (Var::Mass, a.mass_kg),
        (Var::SeaLevelPressure, a.sea_level_pressure_kpa),
        (Var::DragArea, a.drag_area_m2),
        (Var::AltitudeFactor, a.altitude_factor),
        (Var::HorizontalVelocity, a.horizontal_velocity_mps),
        (Var::Slope, a.slope_deg),
        (Var::Swing, a.swing_deg),
        (Var::ProbeLength, a.probe_length_m),
        (Var::SensorDelay, a.sensor_delay_s),
        (Var::PrimaryBurnTime, a.primary_burn_time_s),
        (Var::PrimaryThrust, a.primary_tmr_g),
        (Var::SustainerThrust, a.sustainer_tmr_g),
        (Var::SustainerBurnTime, a.sustainer_burn_time_s),
        (Var::Delay, a.delay_s),
    ];
    for (v, x) in given {
        if let Some(x) = x {
            check_case_value(v, x)?;
            sample.0[v.index()] = x;
        }
    }
    let cond = Conditions::new(
        a.temperature,
        &scenario.temperature_model,
        a.scenario.eq14.into(),
    );
    let l = land(&scenario.case(&sample), &cond);
    let mut inputs = serde_json::Map::new();
    for v in Var::ALL {
        inputs.insert(v.key().to_string(), serde_json::json!(sample.0[v.index()]));
    }
    let out = case_output(a.temperature, inputs, &l);
    if a.json {
        println!("{}", to_json(&out)?);
    } else {
        print!("{}", case_text(&out));
    }
    Ok(())
}

fn check_case_value(v: Var, x: f64) -> Result<(), Failure> {
    let flag = format!("--{}", v.key().replace('_', "-"));
    if !x.is_finite() {
        return Err(Failure::usage(format!("{flag}: must be a finite number")));
    }
    let positive = matches!(
        v,
        Var::Mass | Var::SeaLevelPressure | Var::DragArea | Var::AltitudeFactor | Var::ProbeLength
    );
    if positive && x <= 0.0 {
        return Err(Failure::usage(format!(
            "{flag}: must be positive (got {x})"
        )));
    }
    let nonneg = matches!(
        v,
        Var::SensorDelay
            | Var::PrimaryBurnTime
            | Var::SustainerBurnTime
            | Var::Delay
            | Var::PrimaryThrust
            | Var::SustainerThrust
    );
    if nonneg && x < 0.0 {
        return Err(Failure::usage(format!(
            "{flag}: must not be negative (got {x})"
        )));
    }
    if matches!(v, Var::Slope | Var::Swing) && x.abs() >= 60.0 {
        return Err(Failure::usage(format!("{flag}: {x}° is outside ±60°")));
    }
    Ok(())
}

fn case_output(
    t: f64,
    inputs: serde_json::Map<String, serde_json::Value>,
    l: &Landing,
) -> CaseOutput {
    CaseOutput {
        temperature_k: t,
        inputs,
        h0_m: l.h0,
        h1_m: l.h1,
        h2_m: l.h2,
        h3_m: l.h3,
        v0_mps: l.v0,
        v2_mps: l.v2,
        v3_mps: l.v3,
        ti_s: l.ti,
        vi_mps: l.vi,
        regime: l.regime.name(),
        climbing: l.climbing,
    }
}

fn case_text(o: &CaseOutput) -> String {
    let mut s = format!("One landing at {} K\n\ninputs:\n", o.temperature_k);
    for (k, v) in &o.inputs {
        // Round away binary noise (0.916 rather than 0.9159999999999999).
        let shown = v
            .as_f64()
            .map_or(v.to_string(), |x| format!("{}", (x * 1e9).round() / 1e9));
        let _ = writeln!(s, "  {k:<24} {shown}");
    }
    let _ = writeln!(s, "\n  H0 {:>8.4} m    height at probe contact", o.h0_m);
    let _ = writeln!(s, "  H1 {:>8.4} m    height at primary ignition", o.h1_m);
    let _ = writeln!(s, "  H2 {:>8.4} m    height at primary burnout", o.h2_m);
    let _ = writeln!(s, "  H3 {:>8.4} m    height at sustainer ignition", o.h3_m);
    let _ = writeln!(s, "  V0 {:>8.4} m/s  descent velocity", o.v0_mps);
    let _ = writeln!(
        s,
        "  V2 {:>8.4} m/s  velocity at primary burnout{}",
        o.v2_mps,
        if o.climbing { " (climbing)" } else { "" }
    );
    let _ = writeln!(
        s,
        "  V3 {:>8.4} m/s  velocity at sustainer ignition",
        o.v3_mps
    );
    let _ = writeln!(s, "  ti {:>8.4} s    time to impact", o.ti_s);
    let _ = writeln!(s, "  Vi {:>8.4} m/s  impact velocity", o.vi_mps);
    let _ = writeln!(s, "\n  regime: {}", o.regime);
    s
}

fn cmd_tune(a: TuneArgs) -> Result<(), Failure> {
    if a.cold >= a.hot {
        return Err(Failure::usage(format!(
            "--cold {} must be below --hot {}",
            a.cold, a.hot
        )));
    }
    let (data, mut scenario) = load_scenario(&a.scenario)?;
    let p = find_preset(&data, &a.system)?;
    apply_sigmas(&mut scenario, p.primary_sigma_g, p.sustainer_sigma_g);
    let plan = a.mc.plan();
    let (t, _) = calibrate::tune(
        &scenario,
        Envelope {
            cold_k: a.cold,
            hot_k: a.hot,
        },
        &plan,
        a.scenario.eq14.into(),
    );
    if a.json {
        println!("{}", to_json(&t)?);
        return Ok(());
    }
    println!(
        "Calibration of system {} ({} cases per evaluation, seed {}), in the report's order:\n",
        p.name, t.cases, t.seed
    );
    for c in &t.calibrations {
        println!(
            "  {:<22} {:>8.4} (data {:>7.4})  {}",
            c.variable, c.value, c.before, c.criterion
        );
        println!("  {:<22} {:>8}  reached: {}", "", "", c.reached);
    }
    Ok(())
}

fn cmd_bench(a: BenchArgs) -> Result<(), Failure> {
    let (_, scenario) = load_scenario(&ScenarioArgs {
        data: None,
        set: vec![],
        eq14: Eq14::Corrected,
    })?;
    let cond = Conditions::new(288.0, &scenario.temperature_model, SlopeForm::Corrected);
    println!("Whole path: sample 14 variables, land, histogram + moments + exceedance counts.");
    for threads in [1, default_threads()] {
        let plan = RunPlan {
            cases: a.cases,
            seed: 1,
            design: a.sampling,
            threads,
        };
        let mut best = f64::INFINITY;
        for _ in 0..a.repeat.max(1) {
            let t0 = Instant::now();
            let r = simulate(&scenario, &cond, &plan, &[3.0, 3.5]);
            let dt = t0.elapsed().as_secs_f64();
            std::hint::black_box(r.vi_moments.mean());
            best = best.min(dt);
        }
        println!(
            "  {:>2} thread(s): {:>12} cases in {:>7.3} s = {:>6.2} million cases/s",
            threads,
            a.cases,
            best,
            a.cases as f64 / best / 1e6
        );
    }
    Ok(())
}

/// Solve the data's tables from `min_mass` (default: the data's minimum).
pub(crate) fn solve_tables(data: &Dataset, min_mass: Option<f64>) -> Result<Tables, Failure> {
    let m = min_mass.unwrap_or(data.catalogue.system().min_mass_kg);
    solve(&data.catalogue, m).map_err(|e| Failure::usage(format!("--min-mass {m}: {e}")))
}

fn cmd_tables(a: TablesArgs) -> Result<(), Failure> {
    let data = load_data(a.data.as_deref())?;
    let t = solve_tables(&data, a.min_mass)?;
    if a.json {
        println!("{}", to_json(&t)?);
    } else if a.csv {
        let stdout = std::io::stdout();
        write_tables_csv(&t, stdout.lock()).map_err(|e| Failure {
            code: 2,
            message: format!("could not write CSV: {e}"),
        })?;
    } else {
        print!("{}", tables_text(&t));
    }
    Ok(())
}

fn cmd_lookup(a: LookupArgs) -> Result<(), Failure> {
    let data = load_data(a.data.as_deref())?;
    let t = solve_tables(&data, a.min_mass)?;
    let text = a.weight.join(" ");
    let (w, row) = lookup(&t, &text).map_err(|e| Failure::usage(format!("lookup {text}: {e}")))?;
    if a.json {
        println!("{}", to_json(&Answer { mass_kg: w.kg, row })?);
    } else {
        print!("{}", describe(row, w.kg));
    }
    Ok(())
}

impl From<ChartArgs> for crate::cli_chart::ChartOptions {
    fn from(a: ChartArgs) -> Self {
        crate::cli_chart::ChartOptions {
            data: a.data,
            templates: a.templates,
            min_mass: a.min_mass,
            out: a.out,
            cases: a.cases,
            max_cases: a
                .max_cases
                .unwrap_or(a.cases.saturating_mul(16))
                .max(a.cases),
            seed: a.seed,
            design: a.sampling,
            threads: a.threads,
            compare: a.compare,
            strict: a.strict,
            quiet: a.quiet,
        }
    }
}
