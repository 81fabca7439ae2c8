//! `retrorig bench`: throughput of the whole Monte Carlo path (sampling the 14
//! variables, the model, histograms, moments and exceedance counts) on one thread and
//! on every core, the best of a few repetitions; with `--design`, the main job too —
//! the whole default design, timed once on every core, so that its time can be read
//! against the kernel's rate measured in the same run.

use std::time::Instant;

use clap::Args;

use super::chart::{row_plan, validation_plan, DEFAULT_ROW_CASES, DEFAULT_TAIL_FIRST_CASES};
use super::design::search_budget;
use super::{case_count, solve_tables, DataArgs, Failure, McArgs, Sampling};
use retrorig::data::Dataset;
use retrorig::descent::{Conditions, SlopeForm};
use retrorig::design::run::design;
use retrorig::engine::{default_threads, simulate, thread_pool, RunPlan};
use retrorig::sampling::Design;
use retrorig::solver::RiggingRow;
use retrorig::validate::{validate_rows, whole_batches, Estimator, Judgement, Verdict};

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
    /// Also validate every row × temperature of the default (solver) chart twice, as
    /// `chart` does with `--estimator plain` and with `--estimator tail`, and report the
    /// cases each judgement needed (rows within a factor 2 of the limit apart) and the
    /// wall times; with `--design`, the designed chart's rows too.
    #[arg(long)]
    verdicts: bool,
    /// Plain cases of the first look with `--estimator plain` (with `--verdicts`; the
    /// chart's `--cases`); the cap of both estimators is 16 times this.
    #[arg(long, value_name = "N", default_value_t = DEFAULT_ROW_CASES, value_parser = case_count(), allow_negative_numbers = true)]
    first_cases: u64,
    /// Plain cases of the first look with `--estimator tail` (with `--verdicts`).
    #[arg(long, value_name = "N", default_value_t = DEFAULT_TAIL_FIRST_CASES, value_parser = case_count(), allow_negative_numbers = true)]
    tail_first_cases: u64,
    /// Seed of the validations (with `--verdicts`; the chart's `--seed`): other seeds,
    /// other random numbers, to see how much the counts move.
    #[arg(long, value_name = "N", default_value_t = 1)]
    seed: u64,
    #[command(flatten)]
    data: DataArgs,
}

pub(crate) fn run(a: BenchArgs) -> Result<(), Failure> {
    let data = a.data.load()?;
    let scenario = data.scenario.clone();
    let cond = Conditions::new(288.0, &scenario.temperature_model, SlopeForm::Corrected);
    println!("Whole path: sample 14 variables, land, histogram + moments + exceedance counts.");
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
        println!(
            "  {:>2} thread(s): {:>12} cases in {:>7.3} s = {:>6.2} million cases/s",
            threads,
            a.cases,
            best,
            a.cases as f64 / best / 1e6
        );
    }
    let designed = if a.design {
        Some(bench_design(&data)?)
    } else {
        None
    };
    if a.verdicts {
        let tables = solve_tables(&data, None)?;
        let first = (a.first_cases, a.tail_first_cases, a.seed);
        bench_verdicts(&data, "default (solver) chart", &tables.rigging_rows, first)?;
        if let Some(rigs) = &designed {
            bench_verdicts(&data, "designed chart", rigs, first)?;
        }
    }
    Ok(())
}

/// One judgement as the chart makes it with each estimator.
struct Both<'a> {
    row: usize,
    temperature_k: f64,
    plain: &'a Judgement,
    tail: &'a Judgement,
}

/// Every row × temperature of `rows` (`what`: the default chart, or the designed one)
/// validated as `chart` validates it, with
/// `--estimator plain` (first look `first_cases`) and with `--estimator tail` (first
/// look `tail_first`), both capped at 16 × `first_cases`: the cases each judgement
/// took, and the wall times.
fn bench_verdicts(
    data: &Dataset,
    what: &str,
    rows: &[RiggingRow],
    (first_cases, tail_first, seed): (u64, u64, u64),
) -> Result<(), Failure> {
    let sys = data.catalogue.system();
    let Some(crit) = sys.acceptance.criteria.first() else {
        return Err(Failure::usage(
            "the data has no acceptance criterion".to_string(),
        ));
    };
    let (limit, m) = (crit.limit_mps, crit.max_fraction);
    let mut plan = row_plan(&RunPlan::new(first_cases, seed, Design::Random), None, sys);
    let threads = default_threads();
    let pool = thread_pool(Some(threads))
        .map_err(|e| Failure::usage(format!("could not start {threads} workers: {e}")))?;
    let plain_first = plan.cases;
    let tail_first = whole_batches(tail_first).min(plan.max_cases);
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
    let mut both = Vec::new();
    for (i, (p, t)) in plain.iter().zip(&tail).enumerate() {
        for (pt, tt) in p.temperatures.iter().zip(&t.temperatures) {
            if let (Some(pj), Some(tj)) = (pt.judgements.first(), tt.judgements.first()) {
                both.push(Both {
                    row: i + 1,
                    temperature_k: pt.summary.temperature_k,
                    plain: pj,
                    tail: tj,
                });
            }
        }
    }
    // How near the limit: the tail's estimate where it weighted cases (far more
    // precise), else the plain run's (which ran at least as many plain cases).
    let reference = |b: &Both| {
        if b.tail.method != "plain" {
            b.tail.fraction
        } else {
            b.plain.fraction
        }
    };
    let near = |b: &Both| {
        let p = reference(b);
        p >= 0.5 * m && p <= 2.0 * m
    };
    println!(
        "Verdicts of the {what} ({} rows × {} temperatures = {} judgements of P(Vi > {limit} m/s) ≤ {m}, α = {} each, cap {} cases, {threads} thread(s)), validated as `retrorig chart` validates:",
        rows.len(),
        sys.environment.temperatures_k.len(),
        both.len(),
        plan.error_rate,
        plan.max_cases
    );
    println!("  plain: --estimator plain, first look {plain_first} cases, a quarter more plain cases each look");
    println!("  tail:  --estimator tail, first look {tail_first} plain cases, then defensive importance sampling");
    println!(
        "  {:>5} {:>13} {:>5} {:>10} {:>9} {:>10} {:>9} {:>10}",
        "row", "kg", "K", "p (ref)", "plain", "cases", "tail", "cases"
    );
    for b in both.iter().filter(|b| near(b)) {
        let r = &rows[b.row - 1];
        println!(
            "  {:>5} {:>6.0}–{:<6.0} {:>5} {:>9.4}% {:>9} {:>10} {:>9} {:>10}",
            b.row,
            r.from_kg,
            r.to_kg,
            b.temperature_k,
            100.0 * reference(b),
            b.plain.verdict.label(),
            b.plain.cases,
            b.tail.verdict.label(),
            b.tail.cases,
        );
    }
    let summary = |what: &str, sel: &dyn Fn(&Both) -> bool| {
        let g: Vec<&Both> = both.iter().filter(|b| sel(b)).collect();
        let pc: u64 = g.iter().map(|b| b.plain.cases).sum();
        let tc: u64 = g.iter().map(|b| b.tail.cases).sum();
        let count = |f: &dyn Fn(&Both) -> bool| g.iter().filter(|b| f(b)).count();
        // The judgements both decide: what each needed to decide (a judgement left
        // undecided only shows that the cap was reached).
        let decided: Vec<&&Both> = g
            .iter()
            .filter(|b| {
                b.plain.verdict != Verdict::Undecided && b.tail.verdict != Verdict::Undecided
            })
            .collect();
        let dp: u64 = decided.iter().map(|b| b.plain.cases).sum();
        let dt: u64 = decided.iter().map(|b| b.tail.cases).sum();
        println!(
            "  {what}: {} judgements; plain {:.2} M cases ({} undecided), tail {:.2} M cases ({} undecided): {:.2}× fewer; {} decided differently; the {} both decide: {:.2}× fewer ({:.2} M against {:.2} M)",
            g.len(),
            pc as f64 / 1e6,
            count(&|b| b.plain.verdict == Verdict::Undecided),
            tc as f64 / 1e6,
            count(&|b| b.tail.verdict == Verdict::Undecided),
            pc as f64 / (tc as f64).max(1.0),
            count(&|b| b.plain.verdict != b.tail.verdict),
            decided.len(),
            dp as f64 / (dt as f64).max(1.0),
            dp as f64 / 1e6,
            dt as f64 / 1e6,
        );
    };
    summary("within a factor 2 of the limit", &near);
    summary("the rest", &|b| !near(b));
    summary("all", &|_| true);
    println!("  wall time on {threads} thread(s): plain {plain_s:.2} s, tail {tail_s:.2} s");
    Ok(())
}

/// The default design of `data` on every core: seconds, rows, candidates and cases.
fn bench_design(data: &Dataset) -> Result<Vec<RiggingRow>, Failure> {
    let tables = solve_tables(data, None)?;
    let sys = data.catalogue.system();
    // `design`'s defaults: no --cases, seed 1, random sampling, the tail estimator.
    let mc = McArgs {
        cases: None,
        seed: 1,
        sampling: Sampling::Random,
        threads: None,
    };
    let plan = validation_plan(&mc, None, Estimator::Tail, sys);
    let threads = default_threads();
    let pool = thread_pool(Some(threads))
        .map_err(|e| Failure::usage(format!("could not start {threads} workers: {e}")))?;
    let t0 = Instant::now();
    let designed = pool.install(|| design(data, &tables, &plan, search_budget(&mc), &|| {}));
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
    println!(
        "Design (retrorig design's defaults, {threads} thread(s)): {} rows, {passed} pass; {candidates} candidates, {:.1} M search + {:.1} M confirmation cases in {dt:.1} s = {:.2} million cases/s",
        rows.len(),
        search as f64 / 1e6,
        confirmation as f64 / 1e6,
        (search + confirmation) as f64 / dt / 1e6
    );
    Ok(rows.iter().map(|r| r.design.rig.clone()).collect())
}
