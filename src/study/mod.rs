//! Engineering studies: what drives impact velocity, and what to change in the catalogue.
//! Each study is a pure function of a [`Scenario`] (the report's aggregate
//! mode or a chart row's own rig) and a [`Budget`], built on the engine's chunked,
//! seeded Monte Carlo ([`crate::montecarlo::engine`]); none has its own sampling loop or its own
//! statistics.
//!
//! - [`temperature`]: Vi percentiles against ambient temperature (report Figures 9–12);
//! - [`min_mass`]: Vi percentiles and exceedance against system minimum mass (Figure 7);
//! - [`sensitivity`]: rank correlations, Sobol indices, and what drives the tail;
//! - [`vary`]: one distribution parameter swept over a range;
//! - [`histogram`]: histograms and moments of M, Rp/M, V2, H2, Vi, ti (Figure 8);
//! - [`calibrate`]: the report's four calibrations of the design constants (`tune`) and
//!   its design conditions (`case --design-condition`).
//!
//! Every result states the cases it used and the Monte Carlo error of what it prints;
//! the curve studies can run until the 95 % interval of P(Vi > 3.5) (the data's tail
//! limit, [`Limits`]) is narrow enough
//! ([`Budget::precision_pp`]). Results implement [`Report`]: a heading, one table
//! ([`crate::output::table::Table`], printed as text or CSV), notes, and plot panels; the
//! command line only formats and writes. A study of chart rows says which chart and rows
//! it ran, with their rigs ([`OfRows`]).

pub mod calibrate;
pub mod curves;
pub mod histogram;
pub mod min_mass;
pub mod sensitivity;
pub mod temperature;
pub mod vary;

use serde::Serialize;

use crate::data::{Acceptance, Criterion, JudgedOn};
use crate::model::descent::{Conditions, SlopeForm};
use crate::montecarlo::engine::{simulate, Exceedance, RunPlan, RunSummary};
use crate::montecarlo::sampling::Scenario;
use crate::output::plot::PlotSpec;
pub use crate::output::table::Table;
use crate::output::wording;
use crate::solver::RiggingRow;

/// The impact-velocity limits a study counts exceedance of, and the criterion its tail
/// analyses and precision target are about: the data's acceptance, so a study follows
/// an engineer's change of the criteria.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Limits {
    /// Exceedance limits, m/s, ascending (`acceptance.exceedance_limits_mps`).
    pub all: Vec<f64>,
    /// The first judged criterion (the report's: at most 1 % above 3.5 m/s, decided by
    /// the sequential test).
    pub criterion: Criterion,
    /// Error rate of the sequential decisions (`acceptance.error_rate`).
    pub error_rate: f64,
}

impl Limits {
    /// The limits of `acceptance` (the catalogue checks it has at least one criterion
    /// and that each criterion's limit is an exceedance limit; without one, the highest
    /// limit is taken with no allowance).
    pub fn from_acceptance(acceptance: &Acceptance) -> Limits {
        let all = acceptance.exceedance_limits_mps.clone();
        let criterion = acceptance.criteria.first().cloned().unwrap_or(Criterion {
            limit_mps: all.last().copied().unwrap_or(f64::NAN),
            max_fraction: 0.0,
            judged_on: JudgedOn::UpperBound,
        });
        Limits {
            all,
            criterion,
            error_rate: acceptance.error_rate,
        }
    }

    /// The limits of the embedded data (3.0 and 3.5 m/s, the criterion at 3.5 m/s).
    pub fn embedded() -> Limits {
        // The embedded data set is tested to load; failing here is a build defect.
        let data = crate::data::Dataset::embedded().expect("embedded data set loads");
        Limits::from_acceptance(&data.catalogue.system().acceptance)
    }

    /// The criterion's limit, m/s: the tail the studies analyse.
    pub fn tail(&self) -> f64 {
        self.criterion.limit_mps
    }
}

/// How much Monte Carlo a study may spend.
#[derive(Debug, Clone, PartialEq)]
pub struct Budget {
    /// Cases, seed, design and threads of each run (the starting cases when a
    /// precision is asked for).
    pub plan: RunPlan,
    /// Target width of the 95 % interval of P(Vi > tail limit), percentage points; cases
    /// are doubled until it is reached or [`Budget::max_cases`] is.
    pub precision_pp: Option<f64>,
    /// Cap on the cases of one run when doubling.
    pub max_cases: u64,
    /// Slope term of the sustainer equation.
    pub slope_form: SlopeForm,
    /// Exceedance limits counted, and the tail limit.
    pub limits: Limits,
}

impl Budget {
    /// A fixed budget: `plan` as given, no precision target, corrected eq. 14, the
    /// embedded data's limits (the unit tests' budget).
    #[cfg(test)]
    pub(crate) fn fixed(plan: RunPlan) -> Budget {
        Budget {
            plan,
            precision_pp: None,
            max_cases: plan.cases,
            slope_form: SlopeForm::Corrected,
            limits: Limits::embedded(),
        }
    }

    /// The model conditions of `scenario` at `temperature_k`.
    pub fn conditions(&self, scenario: &Scenario, temperature_k: f64) -> Conditions {
        Conditions::new(temperature_k, &scenario.temperature_model, self.slope_form)
    }

    /// Run `run` with the budget's cases, doubling them (same seed, so the first
    /// cases are reused) while `width_pp` of the result exceeds the precision target
    /// and the cap allows.
    pub(crate) fn until_precise<T>(
        &self,
        mut run: impl FnMut(&RunPlan) -> T,
        width_pp: impl Fn(&T) -> f64,
    ) -> T {
        let mut plan = self.plan;
        loop {
            let r = run(&plan);
            match self.precision_pp {
                Some(p) if width_pp(&r) > p && plan.cases < self.max_cases => {
                    plan.cases = plan.cases.saturating_mul(2).min(self.max_cases);
                }
                _ => return r,
            }
        }
    }
}

/// Impact-velocity statistics of one run, with their Monte Carlo error.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ViPoint {
    /// Cases run.
    pub cases: u64,
    /// Mean impact velocity, m/s.
    pub mean: f64,
    /// Standard error of the mean, m/s (σ/√n).
    pub mean_se: f64,
    /// Standard deviation, m/s.
    pub std: f64,
    /// Impact-velocity percentiles (0 … 100 %), m/s.
    #[serde(flatten)]
    pub spread: crate::montecarlo::stats::Spread,
    /// Fraction above each of the budget's [`Limits`] with its 95 % Wilson interval.
    pub exceedance: Vec<Exceedance>,
}

impl ViPoint {
    /// From the summary `engine::simulate` gives (the same numbers `simulate --json`
    /// prints).
    pub(crate) fn from_summary(s: &RunSummary) -> ViPoint {
        let d = &s.impact_velocity_mps;
        ViPoint {
            cases: s.cases,
            mean: d.mean,
            mean_se: d.std / (s.cases as f64).sqrt(),
            std: d.std,
            spread: d.spread(),
            exceedance: s.exceedance.clone(),
        }
    }

    /// Exceedance of `limit` (one of the limits run).
    pub fn above(&self, limit: f64) -> Option<&Exceedance> {
        self.exceedance.iter().find(|e| e.limit_mps == limit)
    }

    /// Width of the 95 % interval of P(Vi > `tail`), percentage points.
    pub(crate) fn tail_width_pp(&self, tail: f64) -> f64 {
        self.above(tail)
            .map_or(f64::INFINITY, |e| 100.0 * (e.ci95[1] - e.ci95[0]))
    }
}

/// One run of `scenario` at `temperature_k` within `budget` (doubling cases to the
/// precision target if one is set).
pub(crate) fn vi_point(scenario: &Scenario, temperature_k: f64, budget: &Budget) -> ViPoint {
    let cond = budget.conditions(scenario, temperature_k);
    budget.until_precise(
        |plan| {
            let run = simulate(scenario, &cond, plan, &budget.limits.all);
            ViPoint::from_summary(&run.summary(temperature_k))
        },
        |p| p.tail_width_pp(budget.limits.tail()),
    )
}

/// What every study result offers the CLI.
pub trait Report: Serialize {
    /// What was run, on how many cases, and how the Monte Carlo error is stated.
    fn heading(&self) -> Vec<String>;
    /// The result as one table.
    fn table(&self) -> Table;
    /// The table as `--csv` writes it: one number a column (an estimate and each end of
    /// its interval in columns of their own), headers in `snake_case` ending in their
    /// unit (`mean_mps`, `p_vi_gt_3.5_pct`), so a spreadsheet can plot any column.
    fn csv_table(&self) -> Table;
    /// Lines printed after the table (method notes, warnings).
    fn notes(&self) -> Vec<String> {
        Vec::new()
    }
    /// Plot panels.
    fn plots(&self) -> Vec<PlotSpec>;
    /// Panels per row of the figure.
    fn plot_columns(&self) -> u32 {
        1
    }
    /// Size of one panel, pixels.
    fn panel_size(&self) -> (u32, u32) {
        (640, 420)
    }

    /// Heading, aligned table and notes as text.
    fn text(&self) -> String {
        let mut s = self.heading().join("\n");
        s.push_str("\n\n");
        s.push_str(&self.table().text());
        let notes = self.notes();
        if !notes.is_empty() {
            s.push('\n');
            s.push_str(&notes.join("\n"));
            s.push('\n');
        }
        s
    }
}

/// A number for a CSV cell: `decimals` digits, no "-0.000", and an empty cell for a
/// value that is not finite (an undefined index), never "NaN".
pub(crate) fn csv_number(x: f64, decimals: usize) -> String {
    if !x.is_finite() {
        return String::new();
    }
    let s = format!("{x:.decimals$}");
    match s.strip_prefix('-') {
        Some(rest) if rest.bytes().all(|b| b == b'0' || b == b'.') => rest.to_string(),
        _ => s,
    }
}

/// A set value (a temperature, a mass, a swept parameter) for a CSV cell, as short as
/// it is exact: `233`, `1.1` (binary noise of a computed step rounded away).
pub(crate) fn csv_exact(x: f64) -> String {
    if x.is_finite() {
        ((x * 1e9).round() / 1e9 + 0.0).to_string()
    } else {
        String::new()
    }
}

/// The three CSV cells of a fraction with its 95 % interval, in percent.
pub(crate) fn csv_percent_ci(e: &Exceedance) -> [String; 3] {
    [e.fraction, e.ci95[0], e.ci95[1]].map(|f| csv_number(100.0 * f, 4))
}

/// A percentage with its interval, for a cell whose header says %: "1.23 [1.10, 1.37]".
pub(crate) fn pct_ci(e: &Exceedance) -> String {
    crate::output::wording::percent_interval_number(e.fraction, e.ci95)
}

/// A chart row a study ran with its own rig: which chart it is of, its number and mass
/// range, and the rig.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudiedRow {
    /// The chart in words, without the machine's directories: "the designed chart
    /// 1a2b3c4d5e6f (validation.json)", "the solver's chart from 900 kg".
    pub chart: String,
    /// The row's number in that chart.
    pub row: usize,
    /// Lightest load of the row, kg.
    pub from_kg: f64,
    /// Heaviest load of the row, kg.
    pub to_kg: f64,
    /// The rig it ran with.
    pub rig: RiggingRow,
}

impl StudiedRow {
    /// "Row 5 of the designed chart 1a2b3c4d5e6f (validation.json), 2,886–2,995 kg, run
    /// with its own rig: 4 × 9.8 m (C-9.8), primary 3 × 50 kN + 6 × 10 kN, sustainer
    /// 6 × 3.6 kN, probe 3.3 m, delay 0.2 s."
    pub fn words(&self) -> String {
        let r = &self.rig;
        format!(
            "Row {} of {}, {}, run with its own rig: {} ({}), primary {}, sustainer {}, probe {} m, delay {} s.",
            self.row,
            self.chart,
            wording::MassRange::row(self.from_kg, self.to_kg).kg(),
            r.parachutes.words(),
            r.parachutes.canopy,
            r.primary.words(),
            r.sustainer.words(),
            wording::quantity(r.probe_length_m, 3),
            wording::quantity(r.delay_s, 3)
        )
    }
}

/// A study of chart rows: the study's report, with the rows it ran said after the
/// first line of its heading and recorded in its JSON (`rows_studied`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OfRows<R: Report> {
    /// The rows run, in the order asked for.
    pub rows_studied: Vec<StudiedRow>,
    /// The study's own report.
    #[serde(flatten)]
    pub report: R,
}

impl<R: Report> Report for OfRows<R> {
    fn heading(&self) -> Vec<String> {
        let mut lines = self.report.heading();
        let at = usize::from(!lines.is_empty());
        let rows = self.rows_studied.iter().map(StudiedRow::words);
        lines.splice(at..at, rows);
        lines
    }
    fn table(&self) -> Table {
        self.report.table()
    }
    fn csv_table(&self) -> Table {
        self.report.csv_table()
    }
    fn notes(&self) -> Vec<String> {
        self.report.notes()
    }
    fn plots(&self) -> Vec<PlotSpec> {
        self.report.plots()
    }
    fn plot_columns(&self) -> u32 {
        self.report.plot_columns()
    }
    fn panel_size(&self) -> (u32, u32) {
        self.report.panel_size()
    }
}
