//! `retrorig bench`: throughput of the whole Monte Carlo path (sampling the 14
//! variables, the model, histograms, moments and exceedance counts) on one thread and
//! on every core, the best of a few repetitions; with `--design`, the main job too —
//! the whole default design, timed once on every core, so that its time can be read
//! against the kernel's rate measured in the same run.

use std::time::Instant;

use clap::Args;

use rayon::prelude::*;

use super::chart::{row_plan, DEFAULT_ROW_CASES};
use super::{case_count, solve_tables, DataArgs, Failure, Sampling};
use retrorig::data::Dataset;
use retrorig::decide::{Decision, Segment, Sequential};
use retrorig::descent::{Conditions, SlopeForm};
use retrorig::design::run::{design, Budget};
use retrorig::engine::{default_threads, for_each_case, simulate, thread_pool, RunPlan, CHUNK};
use retrorig::sampling::{Design, LhsBuffer, Scenario};
use retrorig::tail::{decide_tail, TailDecision};
use retrorig::validate::{row_scenario, row_seed, Verdict};

/// Error rate of each decision in `--verdicts` (the default of `acceptance.error_rate`).
const VERDICT_ALPHA: f64 = 0.025;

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
    /// Also decide every row × temperature of the default (solver) chart twice, with
    /// the plain sequential test and with the tail estimator after a plain first look,
    /// and report the cases each needed (rows within a factor 2 of the limit apart) and
    /// the wall times.
    #[arg(long)]
    verdicts: bool,
    /// Plain cases of the first look before the tail estimator takes over (with
    /// `--verdicts`).
    #[arg(long, value_name = "N", default_value_t = CHUNK as u64, value_parser = case_count(), allow_negative_numbers = true)]
    first_cases: u64,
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
    if a.design {
        bench_design(&data)?;
    }
    if a.verdicts {
        bench_verdicts(&data, a.first_cases)?;
    }
    Ok(())
}

/// One judgement decided both ways.
struct Both {
    row: usize,
    temperature_k: f64,
    plain_cases: u64,
    plain: Decision,
    plain_estimate: f64,
    tail: TailDecision,
}

/// Plain cases of chunks `from..` of the row stream `seed` into `t` until it decides,
/// `to` chunks are spent, or `cap` cases.
fn plain_looks(
    scenario: &Scenario,
    cond: &Conditions,
    seed: u64,
    limit_mps: f64,
    t: &mut Sequential,
    cap: u64,
) -> Decision {
    let plan = RunPlan::new(cap, seed, Design::Random);
    let mut buf = LhsBuffer::default();
    let mut k = t.cases() / CHUNK as u64;
    let mut d = t.decision();
    while d == Decision::Continue && t.cases() < cap {
        let len = (cap - t.cases()).min(CHUNK as u64) as usize;
        let mut above = 0;
        for_each_case(scenario, cond, &plan, k, len, &mut buf, |_, l| {
            above += u64::from(l.vi > limit_mps);
        });
        d = t.push(Segment {
            cases: len as u64,
            exceeded: above,
        });
        k += 1;
    }
    d
}

/// Every row × temperature of the default chart decided with plain sequential looks and
/// with the tail estimator; cases and wall times.
fn bench_verdicts(data: &Dataset, first_cases: u64) -> Result<(), Failure> {
    let tables = solve_tables(data, None)?;
    let sys = data.catalogue.system();
    let Some(crit) = sys.acceptance.criteria.first() else {
        return Err(Failure::usage(
            "the data has no acceptance criterion".to_string(),
        ));
    };
    let (limit, m, alpha) = (crit.limit_mps, crit.max_fraction, VERDICT_ALPHA);
    let cap = DEFAULT_ROW_CASES * 16;
    let first = first_cases.clamp(1, cap);
    let env = &sys.environment;
    let rows = &tables.rigging_rows;
    let scenarios: Vec<Scenario> = rows
        .iter()
        .map(|r| row_scenario(&data.scenario, r, env))
        .collect();
    let jobs: Vec<(usize, f64)> = (0..rows.len())
        .flat_map(|i| env.temperatures_k.iter().map(move |&t| (i, t)))
        .collect();
    let threads = default_threads();
    let pool = thread_pool(Some(threads))
        .map_err(|e| Failure::usage(format!("could not start {threads} workers: {e}")))?;
    let setup = |i: usize, t: f64| {
        let s = &scenarios[i];
        let cond = Conditions::new(t, &s.temperature_model, SlopeForm::Corrected);
        (s, cond, row_seed(1, &rows[i], t))
    };
    let fresh = || Sequential::new(m, alpha).map_err(|e| Failure::usage(e.to_string()));
    fresh()?;
    let t0 = Instant::now();
    let plain: Vec<(u64, Decision, f64)> = pool.install(|| {
        jobs.par_iter()
            .map(|&(i, t)| {
                let (s, cond, seed) = setup(i, t);
                let mut test = Sequential::new(m, alpha).ok()?;
                let d = plain_looks(s, &cond, seed, limit, &mut test, cap);
                Some((test.cases(), d, test.estimate()))
            })
            .collect::<Option<Vec<_>>>()
            .unwrap_or_default()
    });
    let plain_s = t0.elapsed().as_secs_f64();
    let t1 = Instant::now();
    let tail: Vec<Result<TailDecision, String>> = pool.install(|| {
        jobs.par_iter()
            .map(|&(i, t)| {
                let (s, cond, seed) = setup(i, t);
                let mut test = Sequential::new(m, alpha).map_err(|e| e.to_string())?;
                let d = plain_looks(s, &cond, seed, limit, &mut test, first);
                let seg = Segment {
                    cases: test.cases(),
                    exceeded: test.exceeded(),
                };
                if d != Decision::Continue || test.cases() >= cap {
                    return Ok(TailDecision {
                        decision: d,
                        cases: test.cases(),
                        estimate: test.estimate(),
                        bounds: [test.lower_bound(), test.upper_bound()],
                        method: "plain",
                        drivers: Vec::new(),
                        weighted_cases: 0,
                    });
                }
                decide_tail(s, &cond, seed, limit, m, alpha, seg, cap).map_err(|e| e.to_string())
            })
            .collect()
    });
    let tail_s = t1.elapsed().as_secs_f64();
    let mut both = Vec::with_capacity(jobs.len());
    for ((&(row, temperature_k), p), t) in jobs.iter().zip(plain).zip(tail) {
        both.push(Both {
            row,
            temperature_k,
            plain_cases: p.0,
            plain: p.1,
            plain_estimate: p.2,
            tail: t.map_err(Failure::usage)?,
        });
    }
    // How near the limit: the tail's estimate where it weighted cases (far more
    // precise), else the plain run's (which ran at least as many plain cases).
    let reference = |b: &Both| {
        if b.tail.weighted_cases > 0 {
            b.tail.estimate
        } else {
            b.plain_estimate
        }
    };
    let near = |b: &Both| {
        let p = reference(b);
        p >= 0.5 * m && p <= 2.0 * m
    };
    println!(
        "Verdicts of the default chart ({} rows × {} temperatures = {} judgements of P(Vi > {limit} m/s) ≤ {}, α = {alpha} each way, cap {cap} cases, {threads} thread(s)):",
        rows.len(),
        env.temperatures_k.len(),
        jobs.len(),
        m
    );
    println!("  plain: sequential betting test, a look every {CHUNK} cases");
    println!(
        "  tail:  the same test for {first} plain cases, then decide_tail (defensive importance sampling)"
    );
    let word = |d: Decision| match d {
        Decision::Pass => "PASS",
        Decision::Fail => "FAIL",
        Decision::Continue => "UNDECIDED",
    };
    println!(
        "  {:>5} {:>13} {:>5} {:>10} {:>9} {:>10} {:>9} {:>10}  drivers",
        "row", "kg", "K", "p (ref)", "plain", "cases", "tail", "cases"
    );
    for b in both.iter().filter(|b| near(b)) {
        let r = &rows[b.row];
        println!(
            "  {:>5} {:>6.0}–{:<6.0} {:>5} {:>9.4}% {:>9} {:>10} {:>9} {:>10}  {}",
            b.row,
            r.from_kg,
            r.to_kg,
            b.temperature_k,
            100.0 * reference(b),
            word(b.plain),
            b.plain_cases,
            word(b.tail.decision),
            b.tail.cases,
            b.tail
                .drivers
                .iter()
                .map(|v| v.symbol())
                .collect::<Vec<_>>()
                .join(" ")
        );
    }
    let summary = |what: &str, sel: &dyn Fn(&Both) -> bool| {
        let g: Vec<&Both> = both.iter().filter(|b| sel(b)).collect();
        let pc: u64 = g.iter().map(|b| b.plain_cases).sum();
        let tc: u64 = g.iter().map(|b| b.tail.cases).sum();
        let count = |f: &dyn Fn(&Both) -> bool| g.iter().filter(|b| f(b)).count();
        println!(
            "  {what}: {} judgements; plain {:.2} M cases ({} undecided), tail {:.2} M cases ({} undecided): {:.1}× fewer; {} decided differently",
            g.len(),
            pc as f64 / 1e6,
            count(&|b| b.plain == Decision::Continue),
            tc as f64 / 1e6,
            count(&|b| b.tail.decision == Decision::Continue),
            pc as f64 / (tc as f64).max(1.0),
            count(&|b| b.plain != b.tail.decision),
        );
    };
    summary("within a factor 2 of the limit", &near);
    summary("the rest", &|b| !near(b));
    summary("all", &|_| true);
    println!("  wall time on {threads} thread(s): plain {plain_s:.2} s, tail {tail_s:.2} s");
    Ok(())
}

/// The default design of `data` on every core: seconds, rows, candidates and cases.
fn bench_design(data: &Dataset) -> Result<(), Failure> {
    let tables = solve_tables(data, None)?;
    let sys = data.catalogue.system();
    // `design`'s defaults: its cases per row and temperature, seed 1, random sampling.
    let plan = row_plan(
        &RunPlan::new(DEFAULT_ROW_CASES, 1, Design::Random),
        None,
        sys,
    );
    let threads = default_threads();
    let pool = thread_pool(Some(threads))
        .map_err(|e| Failure::usage(format!("could not start {threads} workers: {e}")))?;
    let t0 = Instant::now();
    let designed =
        pool.install(|| design(data, &tables, &plan, Budget::for_cases(plan.cases), &|| {}));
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
    Ok(())
}
