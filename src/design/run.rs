//! The design of a whole chart: every solver row searched ([`RowSearch`]), its chosen
//! rig confirmed by the chart's own validation on the chart's random numbers, split
//! where nothing passes it whole; the probe lengths and delays held to the field sets
//! under the data's budget (see [`design`]), and adjacent rows of one rig merged. Why no
//! figure of the search reaches the chart, and how rows are split: see docs/design.md,
//! *How the design reaches its chart* (honest selection, splits).
//!
//! `run/budgets.rs`: the chart designed under each budget of distinct field settings;
//! `run/keep.rs`: the rigs kept from the chart a design replaces; `run/settings.rs`: rows
//! gathered onto the settings most rows use.

use rayon::prelude::*;

use crate::data::design_space::{DesignSpace, Objective};
use crate::data::Dataset;
use crate::design::eval::{search_seed, Judge, TallyCache};
use crate::design::floor::{join_narrow, Joined, RowFloor};
use crate::design::held_back::RowDiagnosis;
use crate::design::options::{ChartOptions, Options};
use crate::design::result::{
    confirmation_cases, margins, Continuation, DesignedRow, FieldSettings, Row, RowChange,
    SearchFigures, SettingsBudgetStep, Spending,
};
use crate::design::search::{Found, Part, RowSearch, RowSearchOutcome};
use crate::design::why;
use crate::solver::{RiggingRow, Tables};
use crate::verdict::validate::{
    continue_undecided, judgements, per_judgement_rate, row_loads, validate_rows, whole_batches,
    Claim, RowResult, ValidationPlan, Verdict,
};
use std::sync::atomic::{AtomicU64, Ordering};

pub use crate::design::search::SearchCaseBudget;
pub use keep::{Kept, KeptOutcome};

mod budgets;
mod keep;
mod settings;

use budgets::SettingsBudgets;

/// The search's spending of Monte Carlo cases and its splitting rule (a budget of
/// cases; the budgets of field settings are `run/budgets.rs`'s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DesignCaseBudget {
    /// Cases of each stage of a row's search.
    pub search: SearchCaseBudget,
    /// Most confirmations of one row before it is split or failed.
    pub confirmations: usize,
    /// Most cuts from a solver row to one of its parts.
    pub max_depth: usize,
}

impl DesignCaseBudget {
    /// The budget for a chart of `cases` per row and temperature.
    pub fn for_cases(cases: u64) -> DesignCaseBudget {
        DesignCaseBudget {
            search: SearchCaseBudget::for_cases(cases),
            confirmations: 2,
            max_depth: 12,
        }
    }
}

/// A row's search whose rigs did not confirm: the options it searched, the search (its
/// counts tell where a part of the row passes), what it found, and the rigs confirmed.
struct Searched<'s, 'a> {
    options: &'s Options,
    search: &'s RowSearch<'a>,
    outcome: &'s RowSearchOutcome,
    tried: Vec<(Found, RowResult)>,
}

/// The designed chart, rows in mass order; the field settings it may use and what each
/// budget of them would have cost.
#[derive(Debug, Clone)]
pub struct Designed {
    /// The rows.
    pub rows: Vec<Row>,
    /// The chart's field settings: the probe lengths and delays its rows may use (the
    /// whole field set where the budget is per row).
    pub settings: FieldSettings,
    /// The trade-off: the chart designed under each budget of distinct settings, as
    /// the search's stream judges it, and per row.
    pub tradeoff: Vec<SettingsBudgetStep>,
    /// Cases spent on the designs of the other budgets (search and confirmation).
    pub exploration_cases: u64,
    /// Loads validated on the chart's random numbers: every load of every
    /// confirmation, of the rigs kept and of those set aside (each a judgement at
    /// every temperature and criterion, counted in the chart's claim).
    pub loads_confirmed: u64,
    /// The error rate each printed judgement was made at.
    pub per_judgement_error_rate: f64,
    /// With a previous chart: each of its passing rows whose weights this design did
    /// not pass, and what became of its rig here.
    pub kept: Vec<Kept>,
}

impl Designed {
    /// Why weights that passed in the chart this design replaces do not pass here,
    /// each a range of loads (kg) and its reason, for
    /// [`give_reasons`](crate::chart::compare::give_reasons): first the rows that
    /// passed their confirmation and not when judged again at the chart-wide claim's
    /// rate (with what their continuation found), then the previous rows whose rigs
    /// could not be put back, and why.
    pub fn loss_reasons(&self) -> Vec<(f64, f64, String)> {
        let mut out = Vec::new();
        for r in &self.rows {
            let changes = &r.design.changes;
            let rejudged = changes.iter().find(|c| {
                matches!(
                    c,
                    RowChange::Rejudged {
                        from: Verdict::Pass,
                        ..
                    }
                )
            });
            if let Some(c) = rejudged {
                let mut why = c.to_string();
                if let Some(more) = r.design.continued() {
                    why = format!("{why}; {more}");
                }
                out.push((r.design.from_kg, r.design.to_kg, why));
            }
        }
        out.extend(
            self.kept
                .iter()
                .filter_map(|k| Some((k.from_kg, k.to_kg, k.outcome.reason()?))),
        );
        out
    }

    /// The claim of the designed chart: its judgements, and all those made on its
    /// random numbers.
    pub fn claim(&self, data: &Dataset, plan: &ValidationPlan) -> Claim {
        let acc = &data.catalogue.system().acceptance;
        Claim::new(
            acc,
            judgements(acc, self.loads_printed(data), plan.temperatures_k.len()),
            self.judgements_made(acc, plan),
            self.per_judgement_error_rate,
            plan.design,
            plan.estimator,
        )
    }

    /// Judgements made on the chart's random numbers: every confirmed load's, at
    /// every temperature of `plan` and criterion of `acc` the test decides.
    fn judgements_made(&self, acc: &crate::data::Acceptance, plan: &ValidationPlan) -> u64 {
        judgements(acc, 1, plan.temperatures_k.len()) * self.loads_confirmed
    }

    /// The loads the chart's rows are judged for, in all.
    fn loads_printed(&self, data: &Dataset) -> usize {
        let sys = data.catalogue.system();
        self.rows
            .iter()
            .map(|r| row_loads(&r.result.row, &sys.environment, sys.acceptance.loads).len())
            .sum()
    }
}

/// Everything a design reads.
pub struct Designer<'a> {
    data: &'a Dataset,
    plan: &'a ValidationPlan,
    /// Loads confirmed so far (any thread): every load of every confirmation.
    loads_confirmed: AtomicU64,
    budget: DesignCaseBudget,
    space: &'a DesignSpace,
    judge: Judge<'a>,
    chart_options: ChartOptions,
    floor: RowFloor,
    cache: &'a TallyCache,
    progress: &'a (dyn Fn() + Sync),
}

/// Design the chart of `tables` (solved from `data`), confirming with `plan`.
/// `progress` is called once per solver row designed, twice over (the free design,
/// then the first budget).
///
/// **Field settings under a budget.** Probe lengths and delays come from the field
/// sets of the design space, and the chart uses at most `distinct` values of each. The
/// chart is first designed with every value of the sets free per row; the budget's
/// values are then grown one probe length and one delay at a time — each time the pair
/// that the rows not yet passing chose when free, weighted by their kilograms — and
/// the rows not passing are designed again within the grown sets (rig and settings
/// together), the rows that pass kept. Every budget's result is recorded as the
/// search's stream judges it (the trade-off); the chart is the design at the data's
/// budget. Adjacent rows that end with the same rig are merged and validated as one.
pub fn design(
    data: &Dataset,
    tables: &Tables,
    plan: &ValidationPlan,
    budget: DesignCaseBudget,
    previous: Option<&[(RiggingRow, Verdict)]>,
    progress: &(dyn Fn() + Sync),
) -> Designed {
    let sys = data.catalogue.system();
    let space = &sys.design;
    let (segments, joins) = join_narrow(&tables.rigging_rows, &RowFloor::of(sys));
    let cache = TallyCache::default();
    // The field sets, with the system's own settings (the solver's rig stays a
    // candidate: no change for nothing).
    let whole = FieldSettings {
        probe_lengths_m: space.probe_length_m.with(sys.probe_length_m),
        delays_s: space.delay_s.with(sys.delay_s),
    };
    let free = Designer::new(data, plan, budget, &whole, &cache, progress);
    let free_rows = free.chart(&segments);
    let mut confirmations = free.loads_confirmed.load(Ordering::Relaxed);
    let mut spent = cases_of(free_rows.iter().flatten());
    let (np, nd) = (space.probe_length_m.distinct, space.delay_s.distinct);
    let per_row = SettingsBudgetStep::of(None, None, &whole, &free_rows);
    let (chosen, settings, tradeoff) = if np.is_none() && nd.is_none() {
        let mut step = per_row;
        step.chosen = true;
        (free_rows, whole.clone(), vec![step])
    } else {
        let mut budgets = SettingsBudgets {
            data,
            plan,
            budget,
            cache: &cache,
            segments: &segments,
            whole: &whole,
            free: &free_rows,
            np,
            nd,
            spent: 0,
            confirmations: 0,
        };
        let (chosen, settings, mut tradeoff) = budgets.run(progress);
        spent += budgets.spent;
        confirmations += budgets.confirmations;
        tradeoff.push(per_row);
        (chosen, settings, tradeoff)
    };
    // `free` confirms the merges; its confirmations so far are counted above.
    let before = free.loads_confirmed.load(Ordering::Relaxed);
    let mut rows = free.merged(chosen.into_iter().flatten().collect());
    confirmations += free.loads_confirmed.load(Ordering::Relaxed) - before;
    let before = free.loads_confirmed.load(Ordering::Relaxed);
    name_joins(&mut rows, &joins);
    let (rows, kept) = match previous {
        Some(old) => free.keep_what_passed(rows, old, &settings),
        None => (rows, Vec::new()),
    };
    confirmations += free.loads_confirmed.load(Ordering::Relaxed) - before;
    let exploration_cases = spent.saturating_sub(cases_of(rows.iter()));
    let mut designed = rejudge_at_claim_rate(
        data,
        plan,
        Designed {
            rows,
            settings,
            tradeoff,
            exploration_cases,
            loads_confirmed: confirmations,
            per_judgement_error_rate: plan.error_rate,
            kept,
        },
    );
    continue_undecided_rows(data, plan, &mut designed);
    explain(data, plan, &whole, &mut designed);
    designed
}

/// Every row of `rows` whose solver rig is one of `joins` (solver rows joined because
/// one was narrower than the scale tells apart) says so, first, and the change of its
/// range names the joined rows instead of the solver's row.
fn name_joins(rows: &mut [Row], joins: &[Joined]) {
    for r in rows {
        let s = &r.design.solver_rig;
        if let Some(j) = joins
            .iter()
            .find(|j| j.from_kg == s.from_kg && j.to_kg == s.to_kg)
        {
            // The row's "solver rig" is the joined rows'.
            for c in &mut r.design.changes {
                if let RowChange::Range { joined, .. } = c {
                    *joined = true;
                }
            }
            r.design.changes.insert(0, RowChange::Joined(j.clone()));
        }
    }
}

/// Every row of `designed` that does not pass given its [`RowDiagnosis`]: the bounds of
/// the space (the field sets `whole`, the chart's settings) its rig sits on, how it
/// fails at the criterion and temperature of its least margin, its braking at the two
/// ends of the temperature range, and, where no bound held it, its primary families.
fn explain(data: &Dataset, plan: &ValidationPlan, whole: &FieldSettings, designed: &mut Designed) {
    let sys = data.catalogue.system();
    let chart_options = ChartOptions::new(
        &data.catalogue,
        &sys.design,
        designed.settings.probe_lengths_m.clone(),
        designed.settings.delays_s.clone(),
    );
    let space = why::Space {
        sys,
        space: &sys.design,
        chart_options: &chart_options,
        whole,
        held: &designed.settings,
    };
    let explained: Vec<Option<RowDiagnosis>> = designed
        .rows
        .par_iter()
        .map(|r| {
            if r.result.verdict == Verdict::Pass {
                return None;
            }
            let least = r
                .design
                .margins
                .iter()
                .min_by(|a, b| a.margin.total_cmp(&b.margin))?;
            let rig = &r.result.row;
            let bounds = why::bounds(&space, rig, &r.design.solver_rig);
            // Judged load by load, the load that decided that temperature.
            let load_kg = r
                .result
                .temperatures
                .iter()
                .find(|t| t.summary.temperature_k == least.worst_temperature_k)
                .and_then(|t| t.load_kg);
            let at = (least.worst_temperature_k, load_kg);
            let failure = why::failure(data, plan, rig, at, least.limit_mps);
            let balance = why::balance(data, plan, rig, &failure);
            // No bound held the row: the primaries its search could choose, as the
            // chart's options list them (every pack the motors make where the space allows).
            let families = if bounds.is_empty() {
                let (from, to, solver) = (rig.from_kg, rig.to_kg, &r.design.solver_rig);
                let options = if chart_options.has_every_pack() {
                    chart_options.options_every_pack(from, to, solver)
                } else {
                    chart_options.options(from, to, solver)
                };
                why::families(
                    data,
                    plan,
                    rig,
                    &options.primary,
                    data.catalogue.primary().target_ratio_g,
                    least.limit_mps,
                )
            } else {
                Vec::new()
            };
            Some(RowDiagnosis {
                bounds,
                failure,
                balance,
                families,
            })
        })
        .collect();
    for (r, h) in designed.rows.iter_mut().zip(explained) {
        r.design.held_back = h;
    }
}

/// Cases `rows` spent, search and confirmation.
fn cases_of<'r>(rows: impl Iterator<Item = &'r Row>) -> u64 {
    rows.map(|r| r.design.search_cases + r.design.confirmation_cases)
        .sum()
}

/// Every row of a segment passes.
fn all_pass(rows: &[Row]) -> bool {
    rows.iter().all(|r| r.result.verdict == Verdict::Pass)
}

/// `designed` with its verdicts at the error rate its claim needs: as confirmed when
/// α is per judgement; with `acceptance.family: chart`, every row judged again at α
/// shared among all the judgements made on the chart's random numbers — the same
/// tests, continued on the same cases (the looks are free), so a row whose test has
/// not yet reached the stricter threshold runs more cases or becomes UNDECIDED.
fn rejudge_at_claim_rate(
    data: &Dataset,
    plan: &ValidationPlan,
    mut designed: Designed,
) -> Designed {
    let sys = data.catalogue.system();
    let acc = &sys.acceptance;
    let rate = per_judgement_rate(acc, designed.judgements_made(acc, plan));
    if rate == plan.error_rate {
        return designed;
    }
    let strict = ValidationPlan {
        error_rate: rate,
        ..plan.clone()
    };
    let rows: Vec<RiggingRow> = designed.rows.iter().map(|r| r.result.row.clone()).collect();
    let results = validate_rows(
        &data.scenario,
        &rows,
        &sys.environment,
        acc,
        &strict,
        &|| {},
    );
    for (row, result) in designed.rows.iter_mut().zip(results) {
        if result.verdict != row.result.verdict {
            row.design.changes.push(RowChange::Rejudged {
                from: row.result.verdict,
                to: result.verdict,
                rate,
            });
        }
        replace_result(row, result, &acc.criteria);
    }
    designed.per_judgement_error_rate = rate;
    designed
}

/// `row` with the result of a validation run again from its first case (all of
/// them spent): the record says the verdict and margins the chart prints.
fn replace_result(row: &mut Row, result: RowResult, criteria: &[crate::data::Criterion]) {
    row.design.confirmation_cases += result
        .temperatures
        .iter()
        .map(|t| t.cases_run())
        .sum::<u64>();
    row.design.verdict = result.verdict;
    row.design.margins = margins(&result, criteria);
    row.result = result;
}

/// `designed` with every row UNDECIDED at the run's cap continued on its own stream
/// up to the data's `acceptance.undecided_max_cases` cases a judgement, at the error
/// rate its verdicts were printed at ([`continue_undecided`]); each such row's changes
/// say so, with the cases it took.
fn continue_undecided_rows(data: &Dataset, plan: &ValidationPlan, designed: &mut Designed) {
    let sys = data.catalogue.system();
    let acc = &sys.acceptance;
    // The cap the continuation ran to, for each row's record.
    let Some(cap) = acc.undecided_max_cases.map(whole_batches) else {
        return;
    };
    let at = ValidationPlan {
        error_rate: designed.per_judgement_error_rate,
        ..plan.clone()
    };
    let rows: Vec<RiggingRow> = designed.rows.iter().map(|r| r.result.row.clone()).collect();
    let results: Vec<&RowResult> = designed.rows.iter().map(|r| &r.result).collect();
    let again = continue_undecided(&data.scenario, &rows, &results, &sys.environment, acc, &at);
    for (i, result) in again {
        let row = &mut designed.rows[i];
        row.design.changes.push(RowChange::Continued(Continuation {
            cap,
            cases: result.most_cases(),
            to: result.verdict,
        }));
        replace_result(row, result, &acc.criteria);
    }
}

/// Design the loads of `ranges` only, each cut at the boundaries of the rows of
/// `tables` it overlaps and searched from that solver row, within the chart's field
/// settings `held`: the loads `design --suggest` tries a catalogue change on. No
/// settings are gathered (that is a whole chart's business).
pub fn design_ranges(
    data: &Dataset,
    tables: &Tables,
    ranges: &[(f64, f64)],
    plan: &ValidationPlan,
    budget: DesignCaseBudget,
    held: &FieldSettings,
    progress: &(dyn Fn() + Sync),
) -> Vec<Row> {
    let cache = TallyCache::default();
    let designer = Designer::new(data, plan, budget, held, &cache, progress);
    let pieces: Vec<(f64, f64, &RiggingRow)> = ranges
        .iter()
        .flat_map(|&(from, to)| {
            tables
                .rigging_rows
                .iter()
                .filter(move |s| s.from_kg < to && s.to_kg > from)
                .map(move |s| (from.max(s.from_kg), to.min(s.to_kg), s))
        })
        .filter(|(a, b, _)| b > a)
        .collect();
    pieces
        .par_iter()
        .map(|&(a, b, s)| designer.segment(a, b, s, None, 0))
        .collect::<Vec<_>>()
        .into_iter()
        .flatten()
        .collect()
}

impl<'a> Designer<'a> {
    fn new(
        data: &'a Dataset,
        plan: &'a ValidationPlan,
        budget: DesignCaseBudget,
        settings: &FieldSettings,
        cache: &'a TallyCache,
        progress: &'a (dyn Fn() + Sync),
    ) -> Designer<'a> {
        let sys = data.catalogue.system();
        Designer {
            data,
            plan,
            loads_confirmed: AtomicU64::new(0),
            budget,
            space: &sys.design,
            judge: Judge {
                base: &data.scenario,
                environment: &sys.environment,
                acceptance: &sys.acceptance,
                design: plan.design,
                slope_form: plan.slope_form,
                seed: search_seed(plan.seed),
                error_rate: plan.error_rate,
                draws: Some(cache.draws()),
            },
            chart_options: ChartOptions::new(
                &data.catalogue,
                &sys.design,
                settings.probe_lengths_m.clone(),
                settings.delays_s.clone(),
            ),
            floor: RowFloor::of(sys),
            cache,
            progress,
        }
    }

    /// Every segment designed (in parallel), then the settings gathered; the rows of
    /// each segment apart.
    fn chart(&self, segments: &[RiggingRow]) -> Vec<Vec<Row>> {
        let rows: Vec<Vec<Row>> = segments
            .par_iter()
            .map(|r| {
                let rows = self.segment(r.from_kg, r.to_kg, r, None, 0);
                (self.progress)();
                rows
            })
            .collect();
        if self.space.objective.contains(&Objective::Settings) {
            self.gather_settings(rows)
        } else {
            rows
        }
    }

    /// Every segment designed within this designer's settings, keeping the rows of
    /// `base` (a design within smaller sets) where they all pass, else those of `free`
    /// where they all pass with settings of these sets; the rows, and the cases the
    /// segments designed anew spent.
    fn within(
        &self,
        segments: &[RiggingRow],
        base: Option<&Vec<Vec<Row>>>,
        free: &[Vec<Row>],
    ) -> (Vec<Vec<Row>>, u64) {
        let c = &self.chart_options;
        let settable = |r: &Row| {
            c.probes_m.contains(&r.result.row.probe_length_m)
                && c.delays_s.contains(&r.result.row.delay_s)
        };
        let out: Vec<(Vec<Row>, u64)> = segments
            .par_iter()
            .enumerate()
            .map(|(i, s)| {
                let kept = base
                    .map(|b| &b[i])
                    .filter(|rows| all_pass(rows) && rows.iter().all(settable))
                    .or_else(|| {
                        Some(&free[i]).filter(|rows| all_pass(rows) && rows.iter().all(settable))
                    });
                // A segment no part of which passed with every setting free does not
                // pass within fewer: it is searched again within these sets (its rig
                // must use them) but not cut again.
                let hopeless = !free[i].iter().any(|r| r.result.verdict == Verdict::Pass);
                let depth = if hopeless { self.budget.max_depth } else { 0 };
                let out = match kept {
                    Some(rows) => (rows.clone(), 0),
                    None => {
                        let rows = self.segment(s.from_kg, s.to_kg, s, None, depth);
                        let cases = cases_of(rows.iter());
                        (rows, cases)
                    }
                };
                (self.progress)();
                out
            })
            .collect();
        let cases = out.iter().map(|(_, c)| c).sum();
        (out.into_iter().map(|(r, _)| r).collect(), cases)
    }

    /// `rows` with every run of adjacent passing rows that ended with the same rig and
    /// settings merged into one row, validated as one (the chart's validation of the
    /// merged range); a merge whose validation does not pass leaves the rows apart.
    fn merged(&self, rows: Vec<Row>) -> Vec<Row> {
        let same = |a: &Row, b: &Row| {
            let (x, y) = (&a.result.row, &b.result.row);
            a.result.verdict == Verdict::Pass
                && b.result.verdict == Verdict::Pass
                && x.to_kg == y.from_kg
                && x.parachutes == y.parachutes
                && x.primary == y.primary
                && x.sustainer == y.sustainer
                && x.probe_length_m == y.probe_length_m
                && x.delay_s == y.delay_s
        };
        // Runs of rows to merge, found first so that the validations run in parallel.
        let mut runs: Vec<Vec<Row>> = Vec::new();
        for r in rows {
            match runs.last_mut() {
                Some(run) if run.last().is_some_and(|l| same(l, &r)) => run.push(r),
                _ => runs.push(vec![r]),
            }
        }
        runs.into_par_iter()
            .map(|run| {
                if run.len() < 2 {
                    return run;
                }
                let first = &run[0];
                let to = run
                    .last()
                    .map_or(first.result.row.to_kg, |l| l.result.row.to_kg);
                let rig = RiggingRow {
                    to_kg: to,
                    ..first.result.row.clone()
                };
                let result = self.confirm(&rig);
                let cases: u64 = result.temperatures.iter().map(|t| t.cases_run()).sum();
                if result.verdict != Verdict::Pass {
                    let mut run = run;
                    // Spent all the same: the first row carries it.
                    run[0].design.confirmation_cases += cases;
                    run[0].design.confirmations += 1;
                    let others = run.len() - 1;
                    run[0].design.changes.push(RowChange::NotMerged {
                        others,
                        range: (rig.from_kg, rig.to_kg),
                        verdict: result.verdict,
                    });
                    return run;
                }
                let mut spent = Spending::default();
                for r in &run {
                    spent.add_row(r);
                }
                let mut design = DesignedRow::new(
                    &first.design.solver_rig,
                    &result,
                    &self.judge.acceptance.criteria,
                    first.design.search.clone(),
                    Spending {
                        confirmation_cases: cases,
                        confirmations: 1,
                        ..Spending::default()
                    },
                );
                design.changes.push(RowChange::Merged(
                    run.iter()
                        .map(|r| (r.result.row.from_kg, r.result.row.to_kg))
                        .collect(),
                ));
                design.split_tried = run.iter().any(|r| r.design.split_tried);
                design.gathered = run.iter().any(|r| r.design.gathered);
                let mut row = Row { design, result };
                spent.add_to(&mut row);
                vec![row]
            })
            .flatten()
            .collect()
    }

    /// The chart's validation of one rig.
    fn confirm(&self, row: &RiggingRow) -> RowResult {
        let sys = self.data.catalogue.system();
        let loads = row_loads(row, &sys.environment, sys.acceptance.loads).len();
        self.loads_confirmed
            .fetch_add(loads as u64, Ordering::Relaxed);
        let mut r = validate_rows(
            &self.data.scenario,
            std::slice::from_ref(row),
            &sys.environment,
            &sys.acceptance,
            self.plan,
            &|| {},
        );
        // One row in, one row out.
        r.swap_remove(0)
    }

    /// [`Designer::confirm`], a test still open at the run's cap continued on the
    /// row's own stream up to the data's `acceptance.undecided_max_cases` (as the
    /// chart's rows are before they are printed): how a rig that passed in the chart
    /// a design replaces, perhaps only after such a continuation, is judged again.
    fn confirm_continued(&self, row: &RiggingRow) -> RowResult {
        let first = self.confirm(row);
        let sys = self.data.catalogue.system();
        let again = continue_undecided(
            &self.data.scenario,
            std::slice::from_ref(row),
            &[&first],
            &sys.environment,
            &sys.acceptance,
            self.plan,
        );
        again.into_iter().next().map_or(first, |(_, r)| r)
    }

    /// Design the loads `from`–`to` cut from the solver row `solver`, the searches
    /// starting near `start` (probe, delay) when given; `depth` cuts made so far.
    ///
    /// The row is searched over the level table's packs first; where nothing passes
    /// and the space allows every pack the motors make (`any_pack`), over those too,
    /// before it is cut. Every search's spending lands in the rows it produced.
    fn segment(
        &self,
        from: f64,
        to: f64,
        solver: &RiggingRow,
        start: Option<(f64, f64)>,
        depth: usize,
    ) -> Vec<Row> {
        let table = self.chart_options.options(from, to, solver);
        let every = self
            .chart_options
            .has_every_pack()
            .then(|| self.chart_options.options_every_pack(from, to, solver))
            .filter(|e| e.size() > table.size());
        let attempts: Vec<&Options> = std::iter::once(&table).chain(every.as_ref()).collect();
        let mut spent = Spending::default();
        for (k, &options) in attempts.iter().enumerate() {
            let mut search = RowSearch::new(
                &self.judge,
                options,
                self.budget.search,
                &self.space.objective,
            )
            .with_cache(self.cache);
            if let Some((p, d)) = start {
                search = search.start_near(p, d);
            }
            let outcome = search.run();
            let mut tried: Vec<(Found, RowResult)> = Vec::new();
            for f in outcome.passed.iter().take(self.budget.confirmations) {
                let result = self.confirm(&options.row(f.choice));
                let pass = result.verdict == Verdict::Pass;
                tried.push((f.clone(), result));
                if pass {
                    let mut row = self.row(options, &outcome, tried);
                    spent.add_to(&mut row);
                    return vec![row];
                }
            }
            if k + 1 < attempts.len() {
                spent.add_search(&outcome, &tried);
                continue;
            }
            search.count_slices();
            let searched = Searched {
                options,
                search: &search,
                outcome: &outcome,
                tried,
            };
            return self.cut(from, to, solver, depth, searched, spent);
        }
        unreachable!("the level table's options are always searched")
    }

    /// After no rig of `options` confirmed: cut around the widest part a rig of the
    /// search passes; failing that, at the geometric middle, once for a row cut from a
    /// solver row's pass and again only while the row comes close (its best excess
    /// within the allowance). A row none of whose parts passes stays whole and fails.
    fn cut(
        &self,
        from: f64,
        to: f64,
        solver: &RiggingRow,
        depth: usize,
        searched: Searched<'_, '_>,
        mut spent: Spending,
    ) -> Vec<Row> {
        let Searched {
            options,
            search,
            outcome,
            tried,
        } = searched;
        let allowance = self
            .judge
            .acceptance
            .criteria
            .iter()
            .map(|c| c.max_fraction)
            .fold(0.0, f64::max);
        let close = depth == 0 || outcome.best.excess <= allowance;
        let best_rig = options.row(outcome.best.choice);
        let cut = (depth < self.budget.max_depth)
            .then(|| {
                search.best_part(&self.floor).or_else(|| {
                    close
                        .then(|| self.floor.middle(from, to))
                        .flatten()
                        .map(|m| Part {
                            from_kg: from,
                            to_kg: m,
                            probe_m: best_rig.probe_length_m,
                            delay_s: best_rig.delay_s,
                        })
                })
            })
            .flatten();
        let Some(part) = cut else {
            let mut row = self.failed(options, outcome, tried);
            spent.add_to(&mut row);
            return vec![row];
        };
        let hint = Some((part.probe_m, part.delay_s));
        let pieces = [
            (from, part.from_kg),
            (part.from_kg, part.to_kg),
            (part.to_kg, to),
        ];
        let mut parts: Vec<Row> = pieces
            .iter()
            .filter(|(a, b)| b > a)
            .flat_map(|&(a, b)| self.segment(a, b, solver, hint, depth + 1))
            .collect();
        if parts.iter().any(|r| r.result.verdict == Verdict::Pass) {
            // The whole row's search and confirmations were spent on the way to its
            // parts: the first part carries them.
            spent.add_search(outcome, &tried);
            if let Some(first) = parts.first_mut() {
                spent.add_to(first);
            }
            return parts;
        }
        // No part passes: the row stays whole (fewer rows, same truth); the parts'
        // search is spent all the same.
        let mut whole = self.failed(options, outcome, tried);
        for p in &parts {
            spent.add_row(p);
        }
        whole.design.split_tried = true;
        spent.add_to(&mut whole);
        vec![whole]
    }

    /// The row kept with its best rig when nothing confirmed: the confirmed rig with
    /// the smallest excess, or the search's best, confirmed now.
    fn failed(
        &self,
        options: &Options,
        outcome: &RowSearchOutcome,
        mut tried: Vec<(Found, RowResult)>,
    ) -> Row {
        if !tried.iter().any(|(f, _)| f.choice == outcome.best.choice) {
            let result = self.confirm(&options.row(outcome.best.choice));
            tried.push((outcome.best.clone(), result));
        }
        let limit = self
            .judge
            .acceptance
            .criteria
            .first()
            .map_or(f64::NAN, |c| c.limit_mps);
        let worst = |r: &RowResult| {
            r.worst(limit)
                .and_then(|t| t.judgements.first())
                .map_or(f64::INFINITY, |j| j.bounds[1] - j.max_fraction)
        };
        let best = (0..tried.len())
            .min_by(|&a, &b| worst(&tried[a].1).total_cmp(&worst(&tried[b].1)))
            .unwrap_or(0);
        let last = tried.len() - 1;
        tried.swap(best, last);
        self.row(options, outcome, tried)
    }

    /// The row of the last rig of `tried` (its confirmation is the chart's).
    fn row(
        &self,
        options: &Options,
        outcome: &RowSearchOutcome,
        tried: Vec<(Found, RowResult)>,
    ) -> Row {
        let confirmation_cases = confirmation_cases(&tried);
        let confirmations = tried.len();
        let (found, result) = tried
            .into_iter()
            .last()
            .unwrap_or_else(|| unreachable!("a row is built from at least one confirmation"));
        let design = DesignedRow::new(
            options.solver_rig(),
            &result,
            &self.judge.acceptance.criteria,
            SearchFigures::of(&found),
            Spending {
                candidates_tried: outcome.candidates,
                search_cases: outcome.cases,
                confirmation_cases,
                confirmations,
            },
        );
        Row { design, result }
    }
}
