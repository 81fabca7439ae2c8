//! What the design did, row by row — `design.json`: the solver's rig, the chosen rig,
//! what changed, the margin to each criterion (from the confirmation, the chart's own
//! figures), the candidates tried and the cases spent; and the totals.
//!
//! Nothing here depends on the clock or the thread count: the same inputs and seed
//! give the same bytes.

use std::fmt;

use serde::{Serialize, Serializer};

use crate::chart::model::Provenance;
use crate::data::design_space::DesignSpace;
use crate::data::{Criterion, JudgedOn};
use crate::design::floor::Joined;
use crate::design::held_back::RowDiagnosis;
use crate::design::search::{Found, RowSearchOutcome};
use crate::output::wording;
use crate::solver::{PackRig, ParachuteRig, RiggingRow};
use crate::verdict::validate::{RowResult, Verdict};

/// What the search last found for the chosen rig, on its own stream (for the record:
/// the chart's figures are the confirmation's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SearchFigures {
    /// The verdict of the search's test.
    pub verdict: Verdict,
    /// Largest estimate minus allowance over criteria and temperatures, fraction points.
    pub excess: f64,
    /// Where that excess was, K.
    pub worst_temperature_k: f64,
    /// Cases per temperature behind it (the most at any temperature).
    pub cases: u64,
}

impl SearchFigures {
    /// The figures of a search result.
    pub fn of(f: &Found) -> SearchFigures {
        SearchFigures {
            verdict: f.verdict,
            excess: f.excess,
            worst_temperature_k: f.worst_temperature_k,
            cases: f.cases,
        }
    }
}

/// How far one criterion is from its limit in the confirmation, at its worst
/// temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Margin {
    /// Impact-velocity limit, m/s.
    pub limit_mps: f64,
    /// Largest fraction allowed above it.
    pub max_fraction: f64,
    /// What is judged.
    pub judged_on: JudgedOn,
    /// The temperature where the judged value is highest, K.
    pub worst_temperature_k: f64,
    /// Fraction above the limit there.
    pub fraction: f64,
    /// The sequential test's bounds on it (each at 1 − α).
    pub bounds: [f64; 2],
    /// `max_fraction` minus the judged value (upper bound or estimate), fraction
    /// points: positive is room left, negative is by how much the row fails.
    pub margin: f64,
}

/// One row of the designed chart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignedRow {
    /// Lightest load, kg.
    pub from_kg: f64,
    /// Heaviest load, kg.
    pub to_kg: f64,
    /// The confirmation's verdict: the chart's.
    pub verdict: Verdict,
    /// The solver's rig of the row this one is (or was cut from), with its range.
    pub solver_rig: RiggingRow,
    /// The chosen rig.
    pub rig: RiggingRow,
    /// What differs from the solver's rig, and what the design did to the row (written
    /// in words); empty when nothing does.
    #[serde(serialize_with = "in_words")]
    pub changes: Vec<RowChange>,
    /// The margin to each criterion, from the confirmation.
    pub margins: Vec<Margin>,
    /// What the search found for the chosen rig.
    pub search: SearchFigures,
    /// Distinct rigs the search evaluated for this row (and for parts of it that were
    /// tried and given up).
    pub candidates_tried: usize,
    /// Cases the search simulated, over all temperatures.
    pub search_cases: u64,
    /// Cases the confirmations simulated, over all temperatures.
    pub confirmation_cases: u64,
    /// Rigs confirmed on the chart's stream (the last is the chosen one).
    pub confirmations: usize,
    /// The row was cut into parts and none passed, so it was kept whole.
    pub split_tried: bool,
    /// Its probe length or delay was moved onto a value more rows use.
    pub gathered: bool,
    /// For a row that does not pass: the bounds of the design space its rig sits on
    /// and how its landings fail at the deciding temperature (absent for a row that
    /// passes).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub held_back: Option<RowDiagnosis>,
}

/// What the design of a row spent: its record's counts.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Spending {
    /// Distinct rigs the search evaluated.
    pub candidates_tried: usize,
    /// Cases the search simulated, over all temperatures.
    pub search_cases: u64,
    /// Cases the confirmations simulated, over all temperatures.
    pub confirmation_cases: u64,
    /// Rigs confirmed on the chart's stream.
    pub confirmations: usize,
}

/// What earlier searches of a row spent, carried into the row they end in.
impl Spending {
    /// Add what a search (`outcome`) and its confirmations (`tried`) spent.
    pub(super) fn add_search(&mut self, outcome: &RowSearchOutcome, tried: &[(Found, RowResult)]) {
        self.candidates_tried += outcome.candidates;
        self.search_cases += outcome.cases;
        self.confirmation_cases += confirmation_cases(tried);
        self.confirmations += tried.len();
    }

    /// Add what the design of `row` spent.
    pub(super) fn add_row(&mut self, row: &Row) {
        let d = &row.design;
        self.candidates_tried += d.candidates_tried;
        self.search_cases += d.search_cases;
        self.confirmation_cases += d.confirmation_cases;
        self.confirmations += d.confirmations;
    }

    pub(super) fn add_to(self, row: &mut Row) {
        let d = &mut row.design;
        d.candidates_tried += self.candidates_tried;
        d.search_cases += self.search_cases;
        d.confirmation_cases += self.confirmation_cases;
        d.confirmations += self.confirmations;
    }
}

/// Cases the confirmations of `tried` simulated, over all temperatures.
pub(super) fn confirmation_cases(tried: &[(Found, RowResult)]) -> u64 {
    tried
        .iter()
        .map(|(_, r)| r.temperatures.iter().map(|t| t.cases_run()).sum::<u64>())
        .sum()
}

impl DesignedRow {
    /// Its test's continuation past the run's cap, where it was continued.
    pub fn continued(&self) -> Option<&Continuation> {
        self.changes.iter().find_map(|c| match c {
            RowChange::Continued(c) => Some(c),
            _ => None,
        })
    }

    /// The record of a row whose chosen rig was confirmed as `result`, after
    /// `spending`.
    pub fn new(
        solver_rig: &RiggingRow,
        result: &RowResult,
        criteria: &[Criterion],
        search: SearchFigures,
        spending: Spending,
    ) -> DesignedRow {
        let Spending {
            candidates_tried,
            search_cases,
            confirmation_cases,
            confirmations,
        } = spending;
        let rig = result.row.clone();
        DesignedRow {
            from_kg: rig.from_kg,
            to_kg: rig.to_kg,
            verdict: result.verdict,
            changes: changes(solver_rig, &rig),
            margins: margins(result, criteria),
            solver_rig: solver_rig.clone(),
            rig,
            search,
            candidates_tried,
            search_cases,
            confirmation_cases,
            confirmations,
            split_tried: false,
            gathered: false,
            held_back: None,
        }
    }

    /// Whether the rig or the range differs from the solver's.
    pub fn changed(&self) -> bool {
        !self.changes.is_empty()
    }
}

/// One row of the designed chart: its design record and its confirmation.
#[derive(Debug, Clone)]
pub struct Row {
    /// What the design did and spent.
    pub design: DesignedRow,
    /// The chart's validation of the chosen rig: the row's verdict and figures.
    pub result: RowResult,
}

/// What differs between a designed row and the solver's rig, or what the design did to
/// the row: its values, one phrase each in words (`Display`), as `design.json` and the
/// design page give them.
#[derive(Debug, Clone, PartialEq)]
pub enum RowChange {
    /// The row's loads are not the solver row's: cut from it or reaching past it.
    Range {
        /// The row's lightest and heaviest load, kg.
        row: (f64, f64),
        /// The solver row's, kg.
        solver: (f64, f64),
        /// The solver row is solver rows joined ([`Joined`]).
        joined: bool,
    },
    /// Another parachute cluster: the solver's, then the row's.
    Parachutes(ParachuteRig, ParachuteRig),
    /// Another primary pack: the solver's, then the row's.
    Primary(PackRig, PackRig),
    /// Another sustainer pack: the solver's, then the row's.
    Sustainer(PackRig, PackRig),
    /// Another probe length, m: the solver's, then the row's.
    Probe(f64, f64),
    /// Another delay, s: the solver's, then the row's.
    Delay(f64, f64),
    /// The row's solver rig is solver rows joined before the design.
    Joined(Joined),
    /// The row is these adjacent rows of the same rig, each its lightest and heaviest
    /// load, kg, merged and validated as one.
    Merged(Vec<(f64, f64)>),
    /// The row and the next `others` rows of the same rig were not merged: as one row,
    /// over `range` (kg), their validation gave `verdict`.
    NotMerged {
        /// Rows after this one.
        others: usize,
        /// The merged range, kg.
        range: (f64, f64),
        /// Its validation's verdict.
        verdict: Verdict,
    },
    /// The rig of the chart the design replaces, for these loads (kg), kept.
    Kept(f64, f64),
    /// The row trimmed to these loads (kg) around a kept rig.
    Trimmed(f64, f64),
    /// A kept rig's range widened to these loads (kg) over a neighbour's piece
    /// narrower than the scale tells apart, and confirmed over them.
    Widened(f64, f64),
    /// Judged again at the chart-wide claim's error rate per judgement (`rate`): its
    /// verdict was `from` at the data's rate, and is `to`.
    Rejudged {
        /// The verdict at the data's error rate.
        from: Verdict,
        /// The verdict at the claim's.
        to: Verdict,
        /// The claim's error rate per judgement.
        rate: f64,
    },
    /// UNDECIDED at the run's cap, its test continued on its own stream.
    Continued(Continuation),
}

/// A row's test continued past the run's cap, on its own stream, up to `cap` cases a
/// judgement: `to` after `cases` (the most any judgement of the row took).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Continuation {
    /// The most cases a judgement may take when continued.
    pub cap: u64,
    /// The most cases any judgement of the row took.
    pub cases: u64,
    /// Its verdict after.
    pub to: Verdict,
}

impl fmt::Display for Continuation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "UNDECIDED at the run's cap, its test continued on its own stream up to {} cases a judgement: {} after {} cases",
            wording::count(self.cap),
            self.to.label(),
            wording::count(self.cases)
        )
    }
}

/// A row's loads in words: "900–933".
fn kg(from: f64, to: f64) -> String {
    format!("{}–{}", wording::mass(from), wording::mass(to))
}

fn pack_words(p: &PackRig) -> String {
    format!("{} ({})", wording::kn(p.thrust_kn), p.words())
}

impl fmt::Display for RowChange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RowChange::Range {
                row,
                solver,
                joined,
            } => {
                let within = row.0 >= solver.0 && row.1 <= solver.1;
                write!(
                    f,
                    "loads {} kg {} {} {} kg",
                    kg(row.0, row.1),
                    if within { "cut from" } else { "reaching past" },
                    if *joined {
                        "the joined solver rows"
                    } else {
                        "the solver's row"
                    },
                    kg(solver.0, solver.1)
                )
            }
            RowChange::Parachutes(a, b) => write!(f, "parachutes {} → {}", a.words(), b.words()),
            RowChange::Primary(a, b) => {
                write!(f, "primary {} → {}", pack_words(a), pack_words(b))
            }
            RowChange::Sustainer(a, b) => {
                write!(f, "sustainer {} → {}", pack_words(a), pack_words(b))
            }
            RowChange::Probe(a, b) => write!(
                f,
                "probe {} → {} m",
                wording::setting(*a),
                wording::setting(*b)
            ),
            RowChange::Delay(a, b) => write!(
                f,
                "delay {} → {} s",
                wording::setting(*a),
                wording::setting(*b)
            ),
            RowChange::Joined(j) => write!(f, "{j}"),
            RowChange::Merged(rows) => write!(
                f,
                "rows {} merged: the same rig, validated as one row",
                rows.iter()
                    .map(|&(a, b)| format!("{} kg", kg(a, b)))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            RowChange::NotMerged {
                others,
                range,
                verdict,
            } => write!(
                f,
                "not merged with the next {others} row(s) of the same rig: as one row, {} kg, it was {} in its validation",
                kg(range.0, range.1),
                verdict.label()
            ),
            RowChange::Kept(a, b) => write!(
                f,
                "kept from the chart it replaces: its rig for {} kg, confirmed on this chart's stream",
                kg(*a, *b)
            ),
            RowChange::Trimmed(a, b) => write!(
                f,
                "trimmed to {} kg around the kept rig of the chart it replaces",
                kg(*a, *b)
            ),
            RowChange::Widened(a, b) => write!(
                f,
                "widened to {} kg over a piece of its neighbour narrower than the scale tells apart, and confirmed over them",
                kg(*a, *b)
            ),
            RowChange::Rejudged { from, to, rate } => write!(
                f,
                "{} in its confirmation, {} when judged again at the chart-wide claim's error rate of {} a judgement (the claim spreads its error rate over every judgement made on the chart's numbers)",
                from.label(),
                to.label(),
                crate::verdict::validate::rate_words(*rate)
            ),
            RowChange::Continued(c) => c.fmt(f),
        }
    }
}

/// `changes` as `design.json` holds them: one phrase each.
fn in_words<S: Serializer>(changes: &[RowChange], s: S) -> Result<S::Ok, S::Error> {
    s.collect_seq(changes.iter().map(RowChange::to_string))
}

/// What differs between the solver's rig and `rig`, one change a setting.
pub fn changes(solver: &RiggingRow, rig: &RiggingRow) -> Vec<RowChange> {
    let mut out = Vec::new();
    if (solver.from_kg, solver.to_kg) != (rig.from_kg, rig.to_kg) {
        out.push(RowChange::Range {
            row: (rig.from_kg, rig.to_kg),
            solver: (solver.from_kg, solver.to_kg),
            joined: false,
        });
    }
    if solver.parachutes != rig.parachutes {
        out.push(RowChange::Parachutes(
            solver.parachutes.clone(),
            rig.parachutes.clone(),
        ));
    }
    if solver.primary != rig.primary {
        out.push(RowChange::Primary(
            solver.primary.clone(),
            rig.primary.clone(),
        ));
    }
    if solver.sustainer != rig.sustainer {
        out.push(RowChange::Sustainer(
            solver.sustainer.clone(),
            rig.sustainer.clone(),
        ));
    }
    if solver.probe_length_m != rig.probe_length_m {
        out.push(RowChange::Probe(solver.probe_length_m, rig.probe_length_m));
    }
    if solver.delay_s != rig.delay_s {
        out.push(RowChange::Delay(solver.delay_s, rig.delay_s));
    }
    out
}

/// The margin of each criterion at its worst temperature in `result`.
pub fn margins(result: &RowResult, criteria: &[Criterion]) -> Vec<Margin> {
    criteria
        .iter()
        .enumerate()
        .filter_map(|(i, c)| {
            let judged = |j: &crate::verdict::validate::Judgement| match c.judged_on {
                JudgedOn::UpperBound => j.bounds[1],
                JudgedOn::Estimate => j.fraction,
            };
            result
                .temperatures
                .iter()
                .filter_map(|t| t.judgements.get(i).map(|j| (t.summary.temperature_k, j)))
                .max_by(|a, b| judged(a.1).total_cmp(&judged(b.1)))
                .map(|(k, j)| Margin {
                    limit_mps: c.limit_mps,
                    max_fraction: c.max_fraction,
                    judged_on: c.judged_on,
                    worst_temperature_k: k,
                    fraction: j.fraction,
                    bounds: j.bounds,
                    margin: c.max_fraction - judged(j),
                })
        })
        .collect()
}

/// The search's spending of Monte Carlo cases, as the design ran it
/// (`design::run::DesignCaseBudget`).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseBudgetRecord {
    /// Cases of a screening evaluation, per temperature.
    pub screen_cases: u64,
    /// Cases of a refining evaluation, per temperature.
    pub refine_cases: u64,
    /// First and most cases of the search's sequential test, per temperature.
    pub test_cases: [u64; 2],
    /// Most level combinations refined per row.
    pub refine_combos: usize,
    /// Most confirmations per row before a split.
    pub confirmations: usize,
    /// Most cuts from a solver row to one of its parts.
    pub max_depth: usize,
}

/// Sums over the chart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Totals {
    /// Rows of the designed chart.
    pub rows: usize,
    /// Rows of the solver's chart.
    pub solver_rows: usize,
    /// Rows that pass, fail, are undecided (the confirmations' verdicts).
    pub passed: usize,
    pub failed: usize,
    pub undecided: usize,
    /// Rows whose rig or range differs from the solver's.
    pub rows_changed: usize,
    /// Solver rows cut into parts.
    pub solver_rows_split: usize,
    /// Rigs the search evaluated.
    pub candidates_tried: usize,
    /// Cases the search simulated.
    pub search_cases: u64,
    /// Cases the confirmations simulated.
    pub confirmation_cases: u64,
    /// Cases spent on the designs of the trade-off's other budgets.
    pub exploration_cases: u64,
    /// Motors in the packs, summed over the rows.
    pub motors: u32,
    /// Distinct probe lengths in the chart.
    pub distinct_probe_lengths: usize,
    /// Distinct delays in the chart.
    pub distinct_delays: usize,
    /// The smallest margin of any row (the worst exceedance), fraction points.
    pub worst_margin: f64,
    /// The row and temperature of it.
    pub worst_margin_at: String,
}

/// The chart's field settings: the probe lengths and delays its rows may use.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FieldSettings {
    /// Probe lengths, m, ascending.
    pub probe_lengths_m: Vec<f64>,
    /// Delays, s, ascending.
    pub delays_s: Vec<f64>,
}

/// One budget of the trade-off: the chart designed with at most so many distinct probe
/// lengths and delays, as the search's stream judges it (the chart's own figures are
/// its confirmation's).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettingsBudgetStep {
    /// Most distinct probe lengths (`None`: each row its own).
    pub probe_lengths: Option<usize>,
    /// Most distinct delays (`None`: each row its own).
    pub delays: Option<usize>,
    /// The values the budget's sets held.
    pub settings: FieldSettings,
    /// Distinct probe lengths and delays the rows use.
    pub probe_lengths_used: usize,
    /// Distinct delays the rows use.
    pub delays_used: usize,
    /// Rows of that design.
    pub rows: usize,
    /// Rows whose rig passed the search's test.
    pub rows_passing: usize,
    /// Kilograms of the chart's range in rows that did not.
    pub kg_not_passing: f64,
    /// Rows whose confirmation on the chart's stream passed (each at the data's error
    /// rate, before a chart-wide claim judges the chart's rows again): the search's
    /// test stops at its own cap, where the confirmation goes on, so this is the
    /// better guide to what the budget's chart passes.
    pub rows_confirmed: usize,
    /// Kilograms in rows whose confirmation did not pass.
    pub kg_not_confirmed: f64,
    /// The chart is this budget's design.
    pub chosen: bool,
}

/// How many distinct values `values` holds.
fn distinct(values: impl Iterator<Item = f64>) -> usize {
    let mut v: Vec<f64> = values.collect();
    v.sort_by(f64::total_cmp);
    v.dedup();
    v.len()
}

impl SettingsBudgetStep {
    /// The step of a design of segments `rows` under the budget given, its sets `held`.
    pub fn of(
        probe_lengths: Option<usize>,
        delays: Option<usize>,
        held: &FieldSettings,
        rows: &[Vec<Row>],
    ) -> SettingsBudgetStep {
        let all: Vec<&RiggingRow> = rows.iter().flatten().map(|r| &r.result.row).collect();
        // Rows whose verdict `v` passes, and the kilograms of those it does not.
        let split = |v: &dyn Fn(&Row) -> Verdict| {
            rows.iter()
                .flatten()
                .fold((0, 0.0), |(n, kg), r| match v(r) {
                    Verdict::Pass => (n + 1, kg),
                    _ => (n, kg + r.result.row.to_kg - r.result.row.from_kg),
                })
        };
        let (rows_passing, kg_not_passing) = split(&|r| r.design.search.verdict);
        let (rows_confirmed, kg_not_confirmed) = split(&|r| r.result.verdict);
        SettingsBudgetStep {
            probe_lengths,
            delays,
            settings: held.clone(),
            probe_lengths_used: distinct(all.iter().map(|r| r.probe_length_m)),
            delays_used: distinct(all.iter().map(|r| r.delay_s)),
            rows: all.len(),
            rows_passing,
            kg_not_passing,
            rows_confirmed,
            kg_not_confirmed,
            chosen: false,
        }
    }

    /// The budget in words: "2 probe lengths, 2 delays", "per row".
    pub fn words(&self) -> String {
        match (self.probe_lengths, self.delays) {
            (None, None) => "per row".to_string(),
            (p, d) => {
                let one = |n: Option<usize>, what: &str| match n {
                    None => format!("{what}s per row"),
                    Some(1) => format!("1 {what}"),
                    Some(n) => format!("{n} {what}s"),
                };
                format!("{}, {}", one(p, "probe length"), one(d, "delay"))
            }
        }
    }
}

/// `design.json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignReport {
    /// Tool, seed, cases and the hash of every input (as the chart's).
    pub provenance: Provenance,
    /// The search's master seed (an independent domain of the chart's seed).
    pub search_seed: u64,
    /// The design space the search ran over.
    pub space: DesignSpace,
    /// The chart's field settings: the values its rows may use.
    pub settings: FieldSettings,
    /// Each budget of distinct settings and what it passes, on the search's stream.
    pub tradeoff: Vec<SettingsBudgetStep>,
    /// The search's spending.
    pub budget: CaseBudgetRecord,
    /// Sums over the chart.
    pub totals: Totals,
    /// Every row, in mass order.
    pub rows: Vec<DesignedRow>,
}

impl Totals {
    /// The totals of `rows` (of a chart solved into `solver_rows` rows).
    pub fn of(rows: &[DesignedRow], solver_rows: &[RiggingRow], exploration_cases: u64) -> Totals {
        let count = |v: Verdict| rows.iter().filter(|r| r.verdict == v).count();
        let worst = rows
            .iter()
            .flat_map(|r| r.margins.iter().map(move |m| (r, m)))
            .min_by(|a, b| a.1.margin.total_cmp(&b.1.margin));
        let split = solver_rows
            .iter()
            .filter(|s| {
                rows.iter()
                    .filter(|r| r.solver_rig.from_kg == s.from_kg && r.solver_rig.to_kg == s.to_kg)
                    .count()
                    > 1
            })
            .count();
        Totals {
            rows: rows.len(),
            solver_rows: solver_rows.len(),
            passed: count(Verdict::Pass),
            failed: count(Verdict::Fail),
            undecided: count(Verdict::Undecided),
            rows_changed: rows.iter().filter(|r| r.changed()).count(),
            solver_rows_split: split,
            candidates_tried: rows.iter().map(|r| r.candidates_tried).sum(),
            search_cases: rows.iter().map(|r| r.search_cases).sum(),
            confirmation_cases: rows.iter().map(|r| r.confirmation_cases).sum(),
            exploration_cases,
            motors: rows
                .iter()
                .map(|r| r.rig.primary.motor_count + r.rig.sustainer.motor_count)
                .sum(),
            distinct_probe_lengths: distinct(rows.iter().map(|r| r.rig.probe_length_m)),
            distinct_delays: distinct(rows.iter().map(|r| r.rig.delay_s)),
            worst_margin: worst.map_or(0.0, |(_, m)| m.margin),
            worst_margin_at: worst.map_or_else(String::new, |(r, m)| {
                format!(
                    "{}–{} kg at {} K (P(Vi > {} m/s))",
                    wording::mass(r.from_kg),
                    wording::mass(r.to_kg),
                    m.worst_temperature_k,
                    m.limit_mps
                )
            }),
        }
    }
}
