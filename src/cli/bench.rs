//! `retrorig bench`: throughput of the whole Monte Carlo path (sampling the 14
//! variables, the model, histograms, moments and exceedance counts) on one thread and
//! on every core, the best of a few repetitions.

use std::time::Instant;

use clap::Args;

use super::{case_count, DataArgs, Failure, Sampling};
use retrorig::descent::{Conditions, SlopeForm};
use retrorig::engine::{default_threads, simulate, thread_pool, RunPlan};

#[derive(Args, Debug)]
pub(crate) struct BenchArgs {
    /// Cases per measurement.
    #[arg(long, default_value_t = 20_000_000, value_parser = case_count(), allow_negative_numbers = true)]
    cases: u64,
    /// Repetitions; the best is reported.
    #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u32).range(1..=100), allow_negative_numbers = true)]
    repeat: u32,
    /// Sampling design.
    #[arg(long, value_enum, default_value_t = Sampling::Random)]
    sampling: Sampling,
    #[command(flatten)]
    data: DataArgs,
}

pub(crate) fn run(a: BenchArgs) -> Result<(), Failure> {
    let scenario = a.data.load()?.scenario;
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
    Ok(())
}
