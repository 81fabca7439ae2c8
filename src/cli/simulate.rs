//! `retrorig simulate`: the report's aggregate Monte Carlo — one scenario (a preset's σ
//! of the thrust ratios, or the σ of the rocket tables above `--min-mass`), or a row
//! of a written chart with its own rig (`--chart FILE --row N`, the scenario the chart
//! validated the row on) — its impact-velocity statistics at each temperature, as a
//! table or JSON.

use std::fmt::Write as _;

use clap::Args;
use serde::Serialize;

use std::path::PathBuf;

use super::held_chart;
use super::Exit;
use super::{
    find_preset, parse_row, parse_temperature, preset_scenario, solve_tables, to_json, ChartSource,
    Failure, McArgs, ScenarioArgs,
};
use retrorig::model::descent::{Conditions, SlopeForm};
use retrorig::montecarlo::engine::{simulate, RunPlan, RunSummary};
use retrorig::montecarlo::sampling::{SamplingDesign, Scenario, Var};
use retrorig::output::wording;
use retrorig::verdict::validate::row_scenario;

#[derive(Args, Debug)]
pub(crate) struct SimulateArgs {
    /// One of the data's aggregate presets: the report's systems I–VI (their σ of Rp/M and
    /// Rs/M). With --min-mass instead, σ comes from the rocket tables above that mass.
    #[arg(long, value_name = "NAME", conflicts_with = "min_mass")]
    system: Option<String>,
    /// A written chart (its validation.json, vouched for by its chart-set.json and made
    /// from --data): with --row, simulate that row with the rig, probe length and delay
    /// the chart records, over the chart's envelope (then --set).
    #[arg(long, value_name = "FILE", requires = "row", conflicts_with_all = ["system", "min_mass"])]
    chart: Option<PathBuf>,
    /// The row of --chart, as the chart numbers it.
    #[arg(long, value_name = "N", value_parser = parse_row, requires = "chart")]
    row: Option<usize>,
    /// Ambient temperatures, K (comma-separated, each 150–400).
    #[arg(long, value_name = "K", value_delimiter = ',', default_value = "233,260,288,311", value_parser = parse_temperature, allow_hyphen_values = true)]
    temperature: Vec<f64>,
    /// Exceedance limits for impact velocity, m/s (comma-separated).
    #[arg(long, value_name = "M/S", value_delimiter = ',', default_value = "3.0,3.5", value_parser = parse_limit, allow_hyphen_values = true)]
    limits: Vec<f64>,
    /// Also print the report's frequency table (every 0.2 %) of impact velocity.
    #[arg(long)]
    frequency_table: bool,
    /// Print JSON instead of the table.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    source: ChartSource,
    #[command(flatten)]
    pub(crate) mc: McArgs,
    #[command(flatten)]
    scenario: ScenarioArgs,
}

fn parse_limit(s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() && v >= 0.0 => Ok(v),
        _ => Err(format!(
            "`{s}` is not a velocity limit: a number of m/s ≥ 0"
        )),
    }
}

/// What the command runs: the scenario and what it is (a preset, the tables or a
/// chart row), its lightest mass, the run plan and the slope form.
struct SimulationSetup {
    system: Option<String>,
    min_mass_kg: f64,
    scenario: Scenario,
    run: RunPlan,
    slope_form: SlopeForm,
    /// "aggregate" (a preset or the tables' σ) or "row" (a chart row's own rig).
    mode: &'static str,
}

impl SimulationSetup {
    fn new(a: &SimulateArgs) -> Result<SimulationSetup, Failure> {
        let data = a.source.data.load()?;
        if let (Some(path), Some(n)) = (&a.chart, a.row) {
            // Refused as bad input whatever the reason: an engineer's run, no rigger's gate.
            let held = held_chart(&a.source.data, &data, path).map_err(|f| match f.code {
                Exit::Gate => Failure::usage(f.message),
                _ => f,
            })?;
            let Some(row) = held.rows.iter().find(|r| r.row == n) else {
                return Err(Failure::usage(format!(
                    "--row {n}: --chart {} has rows 1 to {}",
                    path.display(),
                    held.rows.len()
                )));
            };
            let Some(rig) = &row.rigging else {
                return Err(Failure::usage(format!(
                    "--chart {}: a chart CSV gives each rig in words only; give the chart's validation.json",
                    path.display()
                )));
            };
            let env = &data.catalogue.system().environment;
            let mut s = row_scenario(&data.scenario, rig, env);
            a.scenario.apply(&mut s)?;
            return Ok(SimulationSetup {
                system: Some(format!(
                    "row {n} of the {} chart {}",
                    held.kind.label(),
                    held.id
                )),
                min_mass_kg: row.from_kg,
                scenario: s,
                run: a.mc.plan(100_000),
                slope_form: a.scenario.eq14.into(),
                mode: "row",
            });
        }
        let (system, min_mass_kg, scenario) = match (&a.system, a.source.min_mass) {
            (_, Some(m)) => {
                let t = solve_tables(&data, Some(m))?;
                let r = t.thrust_ratio_summary;
                let mut s = data.scenario.clone();
                s.set_thrust_ratio_sigmas(r.primary.sigma_g, r.sustainer.sigma_g);
                a.scenario.apply(&mut s)?;
                (None, m, s)
            }
            (name, None) => {
                let p = find_preset(&data, name.as_deref().unwrap_or("I"))?;
                let s = preset_scenario(&data, p, &a.scenario)?;
                (Some(p.name.clone()), p.min_mass_kg, s)
            }
        };
        Ok(SimulationSetup {
            system,
            min_mass_kg,
            scenario,
            run: a.mc.plan(100_000),
            slope_form: a.scenario.eq14.into(),
            mode: "aggregate",
        })
    }
}

#[derive(Serialize)]
struct SimulateOutput {
    mode: &'static str,
    system: Option<String>,
    min_mass_kg: f64,
    cases: u64,
    seed: u64,
    sampling: SamplingDesign,
    eq14: &'static str,
    primary_tmr_sigma_g: f64,
    sustainer_tmr_sigma_g: f64,
    runs: Vec<RunSummary>,
    #[serde(skip_serializing_if = "Option::is_none")]
    frequency_tables: Option<Vec<Vec<(f64, f64)>>>,
}

pub(crate) fn run(a: SimulateArgs) -> Result<(), Failure> {
    let setup = SimulationSetup::new(&a)?;
    let scenario = &setup.scenario;
    let mut runs = Vec::new();
    let mut tables = Vec::new();
    for &t in &a.temperature {
        let cond = Conditions::new(t, &scenario.temperature_model, setup.slope_form);
        let r = simulate(scenario, &cond, &setup.run, &a.limits);
        r.check_finite()
            .map_err(|m| Failure::usage(format!("simulate at {t} K: {m}")))?;
        if a.frequency_table {
            tables.push(retrorig::montecarlo::stats::frequency_table(&r.vi));
        }
        runs.push(r.summary(t));
    }
    let out = SimulateOutput {
        mode: setup.mode,
        system: setup.system,
        min_mass_kg: setup.min_mass_kg,
        cases: setup.run.cases,
        seed: setup.run.seed,
        sampling: setup.run.design,
        eq14: if setup.slope_form == SlopeForm::Printed {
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
        outln!("{}", to_json(&out)?);
    } else {
        out!("{}", simulate_text(&out));
    }
    Ok(())
}

fn simulate_text(o: &SimulateOutput) -> String {
    let mut s = String::new();
    let sys = o
        .system
        .as_ref()
        .map_or_else(|| "tables-derived σ".to_string(), |n| format!("system {n}"));
    let head = if o.mode == "row" {
        format!(
            "Monte Carlo of {} with its own rig (from {} kg)",
            o.system.as_deref().unwrap_or(""),
            wording::mass(o.min_mass_kg)
        )
    } else {
        format!(
            "Aggregate Monte Carlo, {sys} (min mass {} kg)",
            wording::mass(o.min_mass_kg)
        )
    };
    let _ = writeln!(
        s,
        "{head}: {} cases per temperature, seed {}, {} sampling, eq. 14 {}",
        wording::count(o.cases),
        o.seed,
        if o.sampling == SamplingDesign::Lhs {
            "Latin hypercube"
        } else {
            "random"
        },
        o.eq14
    );
    let sigmas = if o.mode == "row" {
        format!(
            "σ of the packs' thrust (relative) {:.3} primary, {:.3} sustainer",
            o.primary_tmr_sigma_g, o.sustainer_tmr_sigma_g
        )
    } else {
        format!(
            "σ Rp/M {:.3} G, σ Rs/M {:.3} G",
            o.primary_tmr_sigma_g, o.sustainer_tmr_sigma_g
        )
    };
    let _ = writeln!(
        s,
        "{sigmas}. Impact velocity Vi in m/s; P(Vi > limit) with 95 % Wilson interval.\n"
    );
    let _ = write!(
        s,
        "{:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6} {:>6}",
        "T K", "mean", "std", "min", "p2.5", "p50", "p97.5", "p99", "max", "skew", "exkurt"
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
            r.temperature_k, d.mean, d.std, d.min, d.p2_5, d.p50, d.p97_5, d.p99, d.max, d.skewness, d.excess_kurtosis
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
