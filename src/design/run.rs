//! The design of a whole chart: every solver row searched ([`RowSearch`]), its chosen
//! rig confirmed by the chart's own validation on the chart's random numbers, split
//! where nothing passes it whole, and the settings gathered onto the values most rows
//! use.
//!
//! **Honest selection.** The search picks among many rigs on its own stream, and the
//! best of many noisy estimates is biased low; so no figure of the search reaches the
//! chart. Every row's verdict and figures are those of [`validate_rows`] with the
//! chart's [`Plan`], whose stream the search never saw. A chosen rig whose confirmation
//! fails sends the row back: the next rig that passed the search, then a split. A row
//! that nothing passes keeps its best rig and its confirmation's FAIL, with where and
//! by how much.
//!
//! **Splits.** Where nothing passes a row whole, it is cut around the widest part that
//! one of its tested rigs passes with room ([`RowSearch::best_part`]: the mass is
//! uniform over the row, so the cases of a run of mass slices are a sample of that
//! rig on the narrower row). Cuts are whole kilograms and no part is narrower than the
//! space allows; every part is designed afresh with its own levels and settings,
//! starting from the settings that passed it. Where a row's levels are too coarse for
//! its loads, no part passes and the row stays whole and fails: splitting never
//! scatters a failure into many narrow rows.

use rayon::prelude::*;

use crate::data::design_space::{DesignSpace, Objective};
use crate::data::Dataset;
use crate::design::eval::{search_seed, Judge};
use crate::design::options::{Catalog, Choice, Options};
use crate::design::result::{DesignedRow, SearchFigures};
use crate::design::search::{Found, Outcome, Part, RowSearch};
use crate::solver::{RiggingRow, Tables};
use crate::verdict::validate::{
    judgements, per_judgement_rate, validate_rows, Claim, Plan, RowResult, Verdict,
};
use std::sync::atomic::{AtomicU64, Ordering};

pub use crate::design::search::Budget as SearchBudget;

/// The search's spending and its splitting rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Budget {
    /// Cases of each stage of a row's search.
    pub search: SearchBudget,
    /// Most confirmations of one row before it is split or failed.
    pub confirmations: usize,
    /// Most cuts from a solver row to one of its parts.
    pub max_depth: usize,
}

impl Budget {
    /// The budget for a chart of `cases` per row and temperature.
    pub fn for_cases(cases: u64) -> Budget {
        Budget {
            search: SearchBudget::for_cases(cases),
            confirmations: 2,
            max_depth: 12,
        }
    }
}

/// Cases the confirmations of `tried` simulated, over all temperatures.
fn confirmation_cases(tried: &[(Found, RowResult)]) -> u64 {
    tried
        .iter()
        .map(|(_, r)| r.temperatures.iter().map(|t| t.summary.cases).sum::<u64>())
        .sum()
}

/// What earlier searches of a row spent, carried into the row they end in.
#[derive(Debug, Clone, Copy, Default)]
struct Spent {
    candidates: usize,
    search_cases: u64,
    confirmation_cases: u64,
    confirmations: usize,
}

impl Spent {
    /// Add what a search (`outcome`) and its confirmations (`tried`) spent.
    fn add_search(&mut self, outcome: &Outcome, tried: &[(Found, RowResult)]) {
        self.candidates += outcome.candidates;
        self.search_cases += outcome.cases;
        self.confirmation_cases += confirmation_cases(tried);
        self.confirmations += tried.len();
    }

    /// Add what the design of `row` spent.
    fn add_row(&mut self, row: &Row) {
        let d = &row.design;
        self.candidates += d.candidates_tried;
        self.search_cases += d.search_cases;
        self.confirmation_cases += d.confirmation_cases;
        self.confirmations += d.confirmations;
    }

    fn add_to(self, row: &mut Row) {
        let d = &mut row.design;
        d.candidates_tried += self.candidates;
        d.search_cases += self.search_cases;
        d.confirmation_cases += self.confirmation_cases;
        d.confirmations += self.confirmations;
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

/// The designed chart, rows in mass order, and the cases spent on held settings.
#[derive(Debug, Clone)]
pub struct Designed {
    /// The rows.
    pub rows: Vec<Row>,
    /// Probe length held for every row, m, when the space holds it.
    pub held_probe_m: Option<f64>,
    /// Delay held for every row, s, when the space holds it.
    pub held_delay_s: Option<f64>,
    /// Cases spent choosing the held values (a first design with them free).
    pub held_cases: u64,
    /// Rigs validated on the chart's random numbers: every confirmation, of the rigs
    /// kept and of those set aside (each a judgement at every temperature and
    /// criterion, counted in the chart's claim).
    pub confirmations_made: u64,
    /// The error rate each printed judgement was made at.
    pub per_judgement_error_rate: f64,
}

impl Designed {
    /// The claim of the designed chart: its judgements, and all those made on its
    /// random numbers.
    pub fn claim(&self, data: &Dataset, plan: &Plan) -> Claim {
        let acc = &data.catalogue.system().acceptance;
        Claim::new(
            acc,
            judgements(acc, self.rows.len(), plan.temperatures_k.len()),
            self.judgements_made(acc, plan),
            self.per_judgement_error_rate,
            plan.design,
            plan.estimator,
        )
    }

    /// Judgements made on the chart's random numbers: every confirmation's, at every
    /// temperature of `plan` and criterion of `acc` the test decides.
    fn judgements_made(&self, acc: &crate::data::Acceptance, plan: &Plan) -> u64 {
        judgements(acc, 1, plan.temperatures_k.len()) * self.confirmations_made
    }
}

/// Everything a design reads.
pub struct Designer<'a> {
    data: &'a Dataset,
    plan: &'a Plan,
    /// Confirmations made so far (any thread).
    confirmations: AtomicU64,
    budget: Budget,
    space: &'a DesignSpace,
    judge: Judge<'a>,
    catalog: Catalog,
    progress: &'a (dyn Fn() + Sync),
}

/// Design the chart of `tables` (solved from `data`), confirming with `plan`.
/// `progress` is called once per solver row designed.
pub fn design(
    data: &Dataset,
    tables: &Tables,
    plan: &Plan,
    budget: Budget,
    progress: &(dyn Fn() + Sync),
) -> Designed {
    let sys = data.catalogue.system();
    let space = &sys.design;
    let probes = space.probe_length_m.with(sys.probe_length_m);
    let delays = space.delay_s.with(sys.delay_s);
    let free = Designer::new(data, plan, budget, probes.clone(), delays.clone(), progress);
    if space.probe_length_m.per_row && space.delay_s.per_row {
        let rows = free.chart(&tables.rigging_rows);
        return for_the_chart(
            data,
            plan,
            Designed {
                rows,
                held_probe_m: None,
                held_delay_s: None,
                held_cases: 0,
                confirmations_made: free.confirmations.into_inner(),
                per_judgement_error_rate: plan.error_rate,
            },
        );
    }
    // A setting held for the chart takes the value most rows chose when it was free
    // (ties: nearest the system's value, then the smaller).
    let first = free.chart(&tables.rigging_rows);
    let held_cases = first
        .iter()
        .map(|r| r.design.search_cases + r.design.confirmation_cases)
        .sum();
    let most = |values: &[f64], pick: &dyn Fn(&RiggingRow) -> f64, system: f64| {
        let count = |v: f64| first.iter().filter(|r| pick(&r.result.row) == v).count();
        values
            .iter()
            .copied()
            .max_by(|&a, &b| {
                count(a)
                    .cmp(&count(b))
                    .then((b - system).abs().total_cmp(&(a - system).abs()))
                    .then(b.total_cmp(&a))
            })
            .unwrap_or(system)
    };
    let held_probe_m = (!space.probe_length_m.per_row)
        .then(|| most(&probes, &|r| r.probe_length_m, sys.probe_length_m));
    let held_delay_s = (!space.delay_s.per_row).then(|| most(&delays, &|r| r.delay_s, sys.delay_s));
    let held = Designer::new(
        data,
        plan,
        budget,
        held_probe_m.map_or(probes, |v| vec![v]),
        held_delay_s.map_or(delays, |v| vec![v]),
        progress,
    );
    let rows = held.chart(&tables.rigging_rows);
    let confirmations_made = free.confirmations.into_inner() + held.confirmations.into_inner();
    for_the_chart(
        data,
        plan,
        Designed {
            rows,
            held_probe_m,
            held_delay_s,
            held_cases,
            confirmations_made,
            per_judgement_error_rate: plan.error_rate,
        },
    )
}

/// `designed` with its verdicts at the error rate its claim needs: as confirmed when
/// α is per judgement; with `acceptance.family: chart`, every row judged again at α
/// shared among all the judgements made on the chart's random numbers — the same
/// tests, continued on the same cases (the looks are free), so a row whose test has
/// not yet reached the stricter threshold runs more cases or becomes UNDECIDED.
fn for_the_chart(data: &Dataset, plan: &Plan, mut designed: Designed) -> Designed {
    let sys = data.catalogue.system();
    let acc = &sys.acceptance;
    let rate = per_judgement_rate(acc, designed.judgements_made(acc, plan));
    if rate == plan.error_rate {
        return designed;
    }
    let strict = Plan {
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
        // Run again from the first case: all of them are spent.
        row.design.confirmation_cases += result
            .temperatures
            .iter()
            .map(|t| t.summary.cases)
            .sum::<u64>();
        row.result = result;
    }
    designed.per_judgement_error_rate = rate;
    designed
}

/// Design the loads of `ranges` only, each cut at the boundaries of the rows of
/// `tables` it overlaps and searched from that solver row, with the settings `held`
/// holds for the chart (the others free): the loads `design --suggest` tries a
/// catalogue change on. No settings are gathered (that is a whole chart's business).
pub fn design_ranges(
    data: &Dataset,
    tables: &Tables,
    ranges: &[(f64, f64)],
    plan: &Plan,
    budget: Budget,
    held: &crate::design::result::Held,
    progress: &(dyn Fn() + Sync),
) -> Vec<Row> {
    let sys = data.catalogue.system();
    let space = &sys.design;
    let probes = held.probe_length_m.map_or_else(
        || space.probe_length_m.with(sys.probe_length_m),
        |v| vec![v],
    );
    let delays = held
        .delay_s
        .map_or_else(|| space.delay_s.with(sys.delay_s), |v| vec![v]);
    let designer = Designer::new(data, plan, budget, probes, delays, progress);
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
        plan: &'a Plan,
        budget: Budget,
        probes: Vec<f64>,
        delays: Vec<f64>,
        progress: &'a (dyn Fn() + Sync),
    ) -> Designer<'a> {
        let sys = data.catalogue.system();
        Designer {
            data,
            plan,
            confirmations: AtomicU64::new(0),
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
            },
            catalog: Catalog::new(&data.catalogue, &sys.design, probes, delays),
            progress,
        }
    }

    /// Every solver row designed (in parallel), then the settings gathered.
    fn chart(&self, solver_rows: &[RiggingRow]) -> Vec<Row> {
        let rows: Vec<Row> = solver_rows
            .par_iter()
            .map(|r| {
                let rows = self.segment(r.from_kg, r.to_kg, r, None, 0);
                (self.progress)();
                rows
            })
            .collect::<Vec<_>>()
            .into_iter()
            .flatten()
            .collect();
        if self.space.objective.contains(&Objective::Settings) {
            self.gather_settings(rows)
        } else {
            rows
        }
    }

    /// The chart's validation of one rig.
    fn confirm(&self, row: &RiggingRow) -> RowResult {
        self.confirmations.fetch_add(1, Ordering::Relaxed);
        let sys = self.data.catalogue.system();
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
        let table = self.catalog.options(from, to, solver);
        let every = self
            .catalog
            .has_every_pack()
            .then(|| self.catalog.options_every_pack(from, to, solver))
            .filter(|e| e.size() > table.size());
        let attempts: Vec<&Options> = std::iter::once(&table).chain(every.as_ref()).collect();
        let mut spent = Spent::default();
        for (k, &options) in attempts.iter().enumerate() {
            let mut search = RowSearch::new(
                &self.judge,
                options,
                self.budget.search,
                &self.space.objective,
            );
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
            return self.cut(
                from, to, solver, depth, options, &search, &outcome, tried, spent,
            );
        }
        unreachable!("the level table's options are always searched")
    }

    /// After no rig of `options` confirmed: cut around the widest part a rig of the
    /// search passes; failing that, at the geometric middle, once for a row cut from a
    /// solver row's pass and again only while the row comes close (its best excess
    /// within the allowance). A row none of whose parts passes stays whole and fails.
    #[allow(clippy::too_many_arguments)]
    fn cut(
        &self,
        from: f64,
        to: f64,
        solver: &RiggingRow,
        depth: usize,
        options: &Options,
        search: &RowSearch<'_>,
        outcome: &Outcome,
        tried: Vec<(Found, RowResult)>,
        mut spent: Spent,
    ) -> Vec<Row> {
        let min = self.space.min_row_kg;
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
                search.best_part(min).or_else(|| {
                    close
                        .then(|| middle(from, to, min))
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
        outcome: &Outcome,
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
    fn row(&self, options: &Options, outcome: &Outcome, tried: Vec<(Found, RowResult)>) -> Row {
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
            outcome.candidates,
            outcome.cases,
            confirmation_cases,
            confirmations,
        );
        Row { design, result }
    }

    /// Move rows onto the probe lengths and delays most rows use, where the rig still
    /// passes the search's test and then its confirmation; the objectives ranked before
    /// `settings` are never worsened (only the settings change, so motors stay; when
    /// `exceedance` ranks first, settings are left alone).
    fn gather_settings(&self, rows: Vec<Row>) -> Vec<Row> {
        let objective = &self.space.objective;
        let settings_at = objective.iter().position(|o| *o == Objective::Settings);
        let exceedance_at = objective.iter().position(|o| *o == Objective::Exceedance);
        if exceedance_at < settings_at {
            return rows;
        }
        let probes: Vec<f64> = rows.iter().map(|r| r.result.row.probe_length_m).collect();
        let delays: Vec<f64> = rows.iter().map(|r| r.result.row.delay_s).collect();
        let count = |values: &[f64], v: f64| values.iter().filter(|&&x| x == v).count();
        // Values by how many rows use them, most first (ties: the smaller value).
        let ranked = |values: &[f64]| {
            let mut distinct: Vec<f64> = values.to_vec();
            distinct.sort_by(f64::total_cmp);
            distinct.dedup();
            distinct.sort_by(|&a, &b| {
                count(values, b)
                    .cmp(&count(values, a))
                    .then(a.total_cmp(&b))
            });
            distinct
        };
        let (top_p, top_d) = (ranked(&probes), ranked(&delays));
        rows.into_par_iter()
            .map(|row| {
                if row.result.verdict != Verdict::Pass {
                    return row;
                }
                let (p, d) = (row.result.row.probe_length_m, row.result.row.delay_s);
                let better_p: Vec<f64> = top_p
                    .iter()
                    .copied()
                    .filter(|&v| count(&probes, v) > count(&probes, p))
                    .take(2)
                    .collect();
                let better_d: Vec<f64> = top_d
                    .iter()
                    .copied()
                    .filter(|&v| count(&delays, v) > count(&delays, d))
                    .take(2)
                    .collect();
                let mut pairs: Vec<(f64, f64)> = Vec::new();
                for &bp in &better_p {
                    for &bd in &better_d {
                        pairs.push((bp, bd));
                    }
                }
                pairs.extend(better_p.iter().map(|&bp| (bp, d)));
                pairs.extend(better_d.iter().map(|&bd| (p, bd)));
                pairs.truncate(3);
                self.regather(row, &pairs)
            })
            .collect()
    }

    /// `row` with the first of `pairs` (probe, delay) that passes the search's test and
    /// its confirmation, or `row` as it was.
    fn regather(&self, mut row: Row, pairs: &[(f64, f64)]) -> Row {
        if pairs.is_empty() {
            return row;
        }
        let r = &row.result.row;
        let solver = &row.design.solver_rig;
        let options = self.catalog.options(r.from_kg, r.to_kg, solver);
        let index = |values: &[f64], v: f64| values.iter().position(|&x| x == v);
        let Some(base) = (|| {
            Some(Choice {
                parachutes: options.parachutes.iter().position(|c| *c == r.parachutes)?,
                primary: options.primary.iter().position(|p| *p == r.primary)?,
                sustainer: options.sustainer.iter().position(|p| *p == r.sustainer)?,
                probe: index(&options.probes_m, r.probe_length_m)?,
                delay: index(&options.delays_s, r.delay_s)?,
            })
        })() else {
            return row;
        };
        let mut search = RowSearch::new(
            &self.judge,
            &options,
            self.budget.search,
            &self.space.objective,
        );
        for &(p, d) in pairs {
            let (Some(probe), Some(delay)) =
                (index(&options.probes_m, p), index(&options.delays_s, d))
            else {
                continue;
            };
            let c = Choice {
                probe,
                delay,
                ..base
            };
            let found = search.test(c);
            if found.verdict != Verdict::Pass {
                continue;
            }
            let result = self.confirm(&options.row(c));
            let cases: u64 = result.temperatures.iter().map(|t| t.summary.cases).sum();
            row.design.confirmation_cases += cases;
            row.design.confirmations += 1;
            if result.verdict == Verdict::Pass {
                let mut design = DesignedRow::new(
                    solver,
                    &result,
                    &self.judge.acceptance.criteria,
                    SearchFigures::of(&found),
                    row.design.candidates_tried,
                    row.design.search_cases,
                    row.design.confirmation_cases,
                    row.design.confirmations,
                );
                design.split_tried = row.design.split_tried;
                design.gathered = true;
                row = Row { design, result };
                break;
            }
        }
        row.design.search_cases += search.spent();
        row.design.candidates_tried += search.candidates();
        row
    }
}

/// The whole kilogram nearest the geometric middle of `from`–`to` (which halves the
/// spread of the thrust/mass ratio) such that both parts are at least `min` wide;
/// `None` if the row is narrower than `2 × min`.
pub fn middle(from: f64, to: f64, min: f64) -> Option<f64> {
    if to - from < 2.0 * min {
        return None;
    }
    let lo = (from + min).ceil();
    let hi = (to - min).floor();
    (lo <= hi).then(|| (from * to).sqrt().round().clamp(lo, hi))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn middles_are_whole_kilograms_and_never_narrower_than_allowed() {
        assert_eq!(middle(900.0, 1020.0, 10.0), Some(958.0));
        assert_eq!(middle(900.0, 919.0, 10.0), None);
        assert_eq!(middle(900.0, 920.0, 10.0), Some(910.0));
        for (a, b, m) in [
            (900.0, 1020.0, 50.0),
            (4738.0, 4752.0, 3.0),
            (1000.0, 1000.5, 0.1),
        ] {
            if let Some(c) = middle(a, b, m) {
                assert!(
                    c - a >= m && b - c >= m && c.fract() == 0.0,
                    "{a} {b} {m}: {c}"
                );
            }
        }
    }
}
