//! `retrorig bench`: throughput of the whole Monte Carlo path (sampling the 15
//! variables, the model, histograms, moments and exceedance counts) on one thread and
//! on every core, the best of a few repetitions; with `--design`, the main job too —
//! the whole default design, timed once on every core, so that its time can be read
//! against the kernel's rate measured in the same run.

use std::time::Instant;

use clap::Args;

use super::{case_count, solve_tables, DataArgs, Failure, Sampling};
use retrorig::data::Dataset;
use retrorig::design::run::design;
use retrorig::job::cases::{row_plan, Cases, DEFAULT_ROW_CASES, DEFAULT_TAIL_FIRST_CASES};
use retrorig::model::descent::{Conditions, SlopeForm};
use retrorig::montecarlo::engine::{default_threads, simulate, thread_pool, RunPlan};
use retrorig::montecarlo::sampling::SamplingDesign;
use retrorig::solver::RiggingRow;
use retrorig::verdict::validate::{validate_rows, whole_batches, Estimator, Judgement, Verdict};

#[derive(Args, Debug)]
pub(crate) struct BenchArgs {
    /// Cases per measurement.
    #[arg(long, value_name = "N", default_value_t = 20_000_000, value_parser = case_count(), allow_negative_numbers = true)]
    cases: u64,
    /// Repetitions; the best is reported.
    #[arg(long, value_name = "N", default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100), allow_negative_numbers = true)]
    repeat: u32,
    /// Sampling design.
    #[arg(long, value_enum, value_name = "CHOICE", default_value_t = Sampling::Random)]
    sampling: Sampling,
    /// Also time the whole design of the data (as `retrorig design` with its defaults
    /// runs it, on every core) and report its candidates and cases.
    #[arg(long)]
    design: bool,
    /// Also time `plan` (its defaults, every core): one load at the middle of each row
    /// of the solver's chart (with `--design`, of the designed chart too, whose rows
    /// lie near the limit), planned over the whole envelope, after the kernel's figures
    /// from the same run.
    #[arg(long)]
    plan: bool,
    /// Also validate every row × temperature of the default (solver) chart twice, as
    /// `chart` does with `--estimator plain` and with `--estimator tail`, and report the
    /// cases each judgement needed (rows within a factor 2 of the limit apart) and the
    /// wall times; with `--design`, the designed chart's rows too.
    #[arg(long)]
    verdicts: bool,
    /// Plain cases of the first look with `--estimator plain` (with `--verdicts`; the
    /// chart's `--cases`).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_ROW_CASES, value_parser = case_count(), allow_negative_numbers = true)]
    first_cases: u64,
    /// Cap on the cases of each judgement, both estimators (with `--verdicts`; the
    /// chart's `--max-cases`; default 16 × `--first-cases`). A cap far above the
    /// chart's lets the plain estimator decide the judgements it leaves undecided at the
    /// chart's cap, so that what each estimator needed can be compared.
    #[arg(long, value_name = "N", value_parser = case_count(), allow_negative_numbers = true)]
    max_cases: Option<u64>,
    /// Plain cases of the first look with `--estimator tail` (with `--verdicts`).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_TAIL_FIRST_CASES, value_parser = case_count(), allow_negative_numbers = true)]
    tail_first_cases: u64,
    /// Seed of the validations (with `--verdicts`; the chart's `--seed`): other seeds,
    /// other random numbers, to see how much the counts move.
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    /// Validate on this many seeds, `--seed` and the ones after it (with
    /// `--verdicts`): each seed's summary, then their sums (the judgements are listed
    /// for a single seed only).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u64).range(1..=1000))]
    seeds: u64,
    #[command(flatten)]
    data: DataArgs,
}

pub(crate) fn run(a: BenchArgs) -> Result<(), Failure> {
    let data = a.data.load()?;
    let scenario = data.scenario.clone();
    let cond = Conditions::new(288.0, &scenario.temperature_model, SlopeForm::Corrected);
    outln!("Whole path: sample 15 variables, land, histogram + moments + exceedance counts.");
    let plan = RunPlan::new(a.cases, 1, a.sampling.into());
    for threads in [1, default_threads()] {
        let pool = thread_pool(Some(threads))
            .map_err(|e| Failure::usage(format!("could not start {threads} workers: {e}")))?;
        let mut best = f64::INFINITY;
        for _ in 0..a.repeat {
            let t0 = Instant::now();
            let r = pool.install(|| simulate(&scenario, &cond, &plan, &[3.0, 3.5]));
            let dt = t0.elapsed().as_secs_f64();
            std::hint::black_box(r.vi_moments.mean());
            best = best.min(dt);
        }
        outln!(
            "  {:>2} thread(s): {:>12} cases in {:>7.3} s = {:>6.2} million cases/s",
            threads,
            retrorig::output::wording::count(a.cases),
            best,
            a.cases as f64 / best / 1e6
        );
    }
    let designed = if a.design {
        Some(bench_design(&data)?)
    } else {
        None
    };
    if a.plan {
        let tables = solve_tables(&data, None)?;
        bench_plan(&data, "solver's chart", &tables.rigging_rows)?;
        if let Some(rigs) = &designed {
            bench_plan(&data, "designed chart", rigs)?;
        }
    }
    if a.verdicts {
        let tables = solve_tables(&data, None)?;
        let cmp = Compare {
            first_cases: a.first_cases,
            tail_first: a.tail_first_cases,
            max_cases: a.max_cases,
            seed: a.seed,
            seeds: a.seeds,
        };
        bench_verdicts(&data, "default (solver) chart", &tables.rigging_rows, cmp)?;
        if let Some(rigs) = &designed {
            bench_verdicts(&data, "designed chart", rigs, cmp)?;
        }
    }
    Ok(())
}

/// One judgement as the chart makes it with each estimator.
struct Both {
    row: usize,
    temperature_k: f64,
    plain: Judgement,
    tail: Judgement,
}

impl Both {
    /// How near the limit: the tail's estimate where it weighted cases (far more
    /// precise), else the plain run's (which ran at least as many plain cases).
    fn reference(&self) -> f64 {
        if self.tail.method != "plain" {
            self.tail.fraction
        } else {
            self.plain.fraction
        }
    }

    fn decided_by_both(&self) -> bool {
        self.plain.verdict != Verdict::Undecided && self.tail.verdict != Verdict::Undecided
    }
}

/// The cases a group of judgements took with each estimator.
#[derive(Debug, Default)]
struct Cost {
    judgements: usize,
    plain_cases: u64,
    tail_cases: u64,
    plain_undecided: usize,
    tail_undecided: usize,
    differently: usize,
    /// The judgements both decide, and what each needed for them (a judgement left
    /// undecided only shows that the cap was reached).
    decided: usize,
    decided_plain: u64,
    decided_tail: u64,
    /// The judgements the tail decides, what each estimator ran for them, and how
    /// many of them plain left undecided at the cap (so that it needed more than it
    /// ran: the ratio is then a lower bound).
    by_tail: usize,
    by_tail_plain: u64,
    by_tail_tail: u64,
    by_tail_censored: usize,
}

impl Cost {
    fn of<'a>(group: impl Iterator<Item = &'a Both>) -> Cost {
        let mut c = Cost::default();
        for b in group {
            c.judgements += 1;
            c.plain_cases += b.plain.cases;
            c.tail_cases += b.tail.cases;
            c.plain_undecided += usize::from(b.plain.verdict == Verdict::Undecided);
            c.tail_undecided += usize::from(b.tail.verdict == Verdict::Undecided);
            c.differently += usize::from(b.plain.verdict != b.tail.verdict);
            if b.decided_by_both() {
                c.decided += 1;
                c.decided_plain += b.plain.cases;
                c.decided_tail += b.tail.cases;
            }
            if b.tail.verdict != Verdict::Undecided {
                c.by_tail += 1;
                c.by_tail_plain += b.plain.cases;
                c.by_tail_tail += b.tail.cases;
                c.by_tail_censored += usize::from(b.plain.verdict == Verdict::Undecided);
            }
        }
        c
    }

    fn print(&self, what: &str) {
        let ratio = |a: u64, b: u64| a as f64 / (b as f64).max(1.0);
        let mega = |n: u64| n as f64 / 1e6;
        outln!(
            "  {what}: {} judgements; plain {:.2} M cases ({} undecided), tail {:.2} M cases ({} undecided): {:.2}× fewer; {} decided differently",
            self.judgements,
            mega(self.plain_cases),
            self.plain_undecided,
            mega(self.tail_cases),
            self.tail_undecided,
            ratio(self.plain_cases, self.tail_cases),
            self.differently,
        );
        // Where plain stopped at the cap it needed more than it ran: at least.
        let at_least = if self.by_tail_censored > 0 {
            format!(
                "at least {:.2}× fewer (plain at least {:.2} M: {} of them undecided at the cap",
                ratio(self.by_tail_plain, self.by_tail_tail),
                mega(self.by_tail_plain),
                self.by_tail_censored
            )
        } else {
            format!(
                "{:.2}× fewer (plain {:.2} M",
                ratio(self.by_tail_plain, self.by_tail_tail),
                mega(self.by_tail_plain)
            )
        };
        outln!(
            "    the {} both decide: {:.2}× fewer ({:.2} M against {:.2} M); the {} the tail decides: {at_least}; tail {:.2} M)",
            self.decided,
            ratio(self.decided_plain, self.decided_tail),
            mega(self.decided_plain),
            mega(self.decided_tail),
            self.by_tail,
            mega(self.by_tail_tail),
        );
    }
}

/// What `--verdicts` compares: the first looks, the cap, the seeds.
#[derive(Debug, Clone, Copy)]
struct Compare {
    first_cases: u64,
    tail_first: u64,
    max_cases: Option<u64>,
    seed: u64,
    seeds: u64,
}

/// Every row × temperature of `rows` (`what`: the default chart, or the designed one)
/// validated as `chart` validates it, with `--estimator plain` (first look
/// `first_cases`) and with `--estimator tail` (first look `tail_first`), both capped
/// at `max_cases` (default 16 × `first_cases`), on each seed: the cases each judgement
/// took (listed for a single seed), and the wall times; over several seeds, the sums.
fn bench_verdicts(
    data: &Dataset,
    what: &str,
    rows: &[RiggingRow],
    cmp: Compare,
) -> Result<(), Failure> {
    let sys = data.catalogue.system();
    let Some(crit) = sys.acceptance.criteria.first() else {
        return Err(Failure::usage(
            "the data has no acceptance criterion".to_string(),
        ));
    };
    let (limit, m) = (crit.limit_mps, crit.max_fraction);
    let near = |b: &Both| {
        let p = b.reference();
        p >= 0.5 * m && p <= 2.0 * m
    };
    let threads = default_threads();
    let pool = thread_pool(Some(threads))
        .map_err(|e| Failure::usage(format!("could not start {threads} workers: {e}")))?;
    // Each group of [`GROUPS`]: near the limit, the rest, all.
    let costs = |all: &[Both]| {
        [
            Cost::of(all.iter().filter(|b| near(b))),
            Cost::of(all.iter().filter(|b| !near(b))),
            Cost::of(all.iter()),
        ]
    };
    let mut pooled: Vec<Both> = Vec::new();
    let last = cmp.seed.saturating_add(cmp.seeds.max(1) - 1);
    for seed in cmp.seed..=last {
        let mut plan = row_plan(
            &RunPlan::new(cmp.first_cases, seed, SamplingDesign::Random),
            cmp.max_cases,
            sys,
        );
        let plain_first = plan.cases;
        let tail_first = whole_batches(cmp.tail_first).min(plan.max_cases);
        let mut validate = |estimator: Estimator| {
            plan.estimator = estimator;
            plan.cases = if estimator == Estimator::Tail {
                tail_first
            } else {
                plain_first
            };
            let t0 = Instant::now();
            let r = pool.install(|| {
                validate_rows(
                    &data.scenario,
                    rows,
                    &sys.environment,
                    &sys.acceptance,
                    &plan,
                    &|| {},
                )
            });
            (r, t0.elapsed().as_secs_f64())
        };
        let (plain, plain_s) = validate(Estimator::Plain);
        let (tail, tail_s) = validate(Estimator::Tail);
        let both = paired(&plain, &tail);
        outln!(
            "Verdicts of the {what} ({} rows × {} temperatures = {} judgements of P(Vi > {limit} m/s) ≤ {m}, α = {} each, cap {} cases, seed {seed}, {threads} thread(s)), validated as `retrorig chart` validates:",
            rows.len(),
            sys.environment.temperatures_k.len(),
            both.len(),
            plan.error_rate,
            plan.max_cases
        );
        outln!("  plain: --estimator plain, first look {plain_first} cases, a quarter more plain cases each look");
        outln!("  tail:  --estimator tail, first look {tail_first} plain cases, then defensive importance sampling");
        if cmp.seeds <= 1 {
            print_near(rows, both.iter().filter(|b| near(b)));
        }
        for (what, c) in GROUPS.iter().zip(&costs(&both)) {
            c.print(what);
        }
        outln!("  wall time on {threads} thread(s): plain {plain_s:.2} s, tail {tail_s:.2} s");
        pooled.extend(both);
    }
    if cmp.seeds > 1 {
        outln!(
            "Verdicts of the {what}, summed over seeds {}–{last}:",
            cmp.seed
        );
        for (what, c) in GROUPS.iter().zip(&costs(&pooled)) {
            c.print(what);
        }
    }
    Ok(())
}

/// Each row's plain and tail judgement of its first criterion, temperature by
/// temperature, side by side.
fn paired(
    plain: &[retrorig::verdict::validate::RowResult],
    tail: &[retrorig::verdict::validate::RowResult],
) -> Vec<Both> {
    let mut both = Vec::new();
    for (i, (p, t)) in plain.iter().zip(tail).enumerate() {
        for (pt, tt) in p.temperatures.iter().zip(&t.temperatures) {
            if let (Some(pj), Some(tj)) = (pt.judgements.first(), tt.judgements.first()) {
                both.push(Both {
                    row: i + 1,
                    temperature_k: pt.summary.temperature_k,
                    plain: pj.clone(),
                    tail: tj.clone(),
                });
            }
        }
    }
    both
}

/// The table of the judgements `near` the limit: row, masses, temperature, the
/// reference share and each estimator's verdict, estimate and cases.
fn print_near<'a>(rows: &[RiggingRow], near: impl Iterator<Item = &'a Both>) {
    outln!(
        "  {:>5} {:>13} {:>5} {:>10} {:>9} {:>10} {:>10} {:>9} {:>10} {:>10}",
        "row",
        "kg",
        "K",
        "p (ref)",
        "plain",
        "p",
        "cases",
        "tail",
        "p",
        "cases"
    );
    for b in near {
        let r = &rows[b.row - 1];
        outln!(
            "  {:>5} {:>6.0}–{:<6.0} {:>5} {:>9.4}% {:>9} {:>9.4}% {:>10} {:>9} {:>9.4}% {:>10}",
            b.row,
            r.from_kg,
            r.to_kg,
            b.temperature_k,
            100.0 * b.reference(),
            b.plain.verdict.label(),
            100.0 * b.plain.fraction,
            b.plain.cases,
            b.tail.verdict.label(),
            100.0 * b.tail.fraction,
            b.tail.cases,
        );
    }
}

/// The groups of judgements each summary line counts.
const GROUPS: [&str; 3] = ["within a factor 2 of the limit", "the rest", "all"];

/// The default design of `data` on every core: seconds, rows, candidates and cases.
fn bench_design(data: &Dataset) -> Result<Vec<RiggingRow>, Failure> {
    let tables = solve_tables(data, None)?;
    let sys = data.catalogue.system();
    // `design`'s defaults: no --cases, seed 1, random sampling, the tail estimator.
    let cases = Cases::default();
    let plan = cases.validation_plan(sys);
    let threads = default_threads();
    let pool = thread_pool(Some(threads))
        .map_err(|e| Failure::usage(format!("could not start {threads} workers: {e}")))?;
    let t0 = Instant::now();
    let designed =
        pool.install(|| design(data, &tables, &plan, cases.search_budget(), None, &|| {}));
    let dt = t0.elapsed().as_secs_f64();
    let rows = &designed.rows;
    let passed = rows
        .iter()
        .filter(|r| r.result.verdict == Verdict::Pass)
        .count();
    let sum = |f: &dyn Fn(&retrorig::design::result::DesignedRow) -> u64| {
        rows.iter().map(|r| f(&r.design)).sum::<u64>()
    };
    let candidates = sum(&|d| d.candidates_tried as u64);
    let search = sum(&|d| d.search_cases);
    let confirmation = sum(&|d| d.confirmation_cases);
    outln!(
        "Design (retrorig design's defaults, {threads} thread(s)): {} rows, {passed} pass; {} candidates, {:.1} M search + {:.1} M confirmation + {:.1} M other budgets' cases in {dt:.1} s = {:.2} million cases/s",
        rows.len(),
        retrorig::output::wording::count(candidates),
        search as f64 / 1e6,
        confirmation as f64 / 1e6,
        designed.exploration_cases as f64 / 1e6,
        (search + confirmation + designed.exploration_cases) as f64 / dt / 1e6
    );
    Ok(rows.iter().map(|r| r.design.rig.clone()).collect())
}

/// `plan` timed: a load at the middle of every row of the solver's chart, planned with
/// `plan`'s defaults over the whole envelope (the most temperatures a plan judges
/// without a forecast range wider than the chart's), one plan at a time on every core.
fn bench_plan(data: &Dataset, label: &str, rows: &[RiggingRow]) -> Result<(), Failure> {
    use retrorig::plan::{
        error_rate, plan_judgements, plan_rig, DropConditions, DropInputs, Loads, Settings,
    };
    let sys = data.catalogue.system();
    let settings = Settings {
        estimator: Estimator::Tail,
        cases: DEFAULT_TAIL_FIRST_CASES,
        max_cases: 16 * DEFAULT_ROW_CASES,
        seed: 1,
        design: SamplingDesign::Random,
    };
    let conds = DropConditions::default();
    let made = plan_judgements(&sys.acceptance, sys.environment.temperatures_k.len());
    let rate = error_rate(&sys.acceptance, made);
    let t0 = Instant::now();
    let (mut slowest, mut slowest_row, mut cases) = (0.0f64, 0, 0u64);
    for (i, row) in rows.iter().enumerate() {
        let t = Instant::now();
        let drop = DropInputs {
            env: &sys.environment,
            acc: &sys.acceptance,
            conds: &conds,
            loads: Loads::Weighed(0.5 * (row.from_kg + row.to_kg)),
            settings: &settings,
            error_rate: rate,
        };
        let p = plan_rig(&data.scenario, row, Verdict::Pass, &drop)
            .map_err(|e| Failure::usage(format!("bench --plan: {e}")))?;
        let dt = t.elapsed().as_secs_f64();
        if dt > slowest {
            (slowest, slowest_row) = (dt, i + 1);
        }
        // Each judgement's cases include its plain first look.
        cases += p.cases;
    }
    let total = t0.elapsed().as_secs_f64();
    outln!(
        "Plan (retrorig plan's defaults, {} thread(s)): a load at the middle of each of the {label}'s {} rows over the whole envelope: {:.3} s a plan on average, the slowest {:.3} s (row {}); {:.1} M cases in {:.2} s = {:.2} million cases/s",
        default_threads(),
        rows.len(),
        total / rows.len().max(1) as f64,
        slowest,
        slowest_row,
        cases as f64 / 1e6,
        total,
        cases as f64 / total / 1e6
    );
    Ok(())
}
