//! `retrorig bench`: throughput of the whole Monte Carlo path (sampling the 14
//! variables, the model, histograms, moments and exceedance counts) on one thread and
//! on every core, the best of a few repetitions; with `--design`, the main job too —
//! the whole default design, timed once on every core, so that its time can be read
//! against the kernel's rate measured in the same run.

use std::time::Instant;

use clap::Args;

use super::chart::{row_plan, DEFAULT_ROW_CASES};
use super::{case_count, solve_tables, DataArgs, Failure, Sampling};
use retrorig::data::Dataset;
use retrorig::descent::{Conditions, SlopeForm};
use retrorig::design::run::{design, Budget};
use retrorig::engine::{default_threads, simulate, thread_pool, RunPlan};
use retrorig::sampling::Design;
use retrorig::validate::Verdict;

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
    Ok(())
}

/// The default design of `data` on every core: seconds, rows, candidates and cases.
fn bench_design(data: &Dataset) -> Result<(), Failure> {
    let tables = solve_tables(data, None)?;
    let sys = data.catalogue.system();
    // `design`'s defaults: 20,000 cases per row and temperature, seed 1, random sampling.
    let plan = row_plan(
        &RunPlan::new(DEFAULT_ROW_CASES, 1, Design::Random),
        None,
        &sys.environment.temperatures_k,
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
