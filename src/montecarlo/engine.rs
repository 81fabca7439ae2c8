//! The Monte Carlo engine: cases in fixed-size chunks spread over the threads of a rayon
//! pool, each chunk with its own random stream, results merged so that the output is
//! identical whatever the number of threads.
//!
//! The engine starts no thread of its own: it runs on the pool it is called in. A
//! command builds one pool from `--threads` ([`thread_pool`]) and runs everything
//! inside it, so validation's parallel rows and each row's chunks share the same
//! workers.
//!
//! Two kinds of result leave a chunk: integer tallies (histogram bins, counts), kept
//! per worker state and summed at the end — exact in any order — and small
//! floating-point summaries (moments), folded strictly in chunk order. Memory is a few
//! sets of histograms plus one wave of pending chunk summaries: flat in the number of
//! cases.

use std::sync::{Mutex, PoisonError};

use rayon::prelude::*;
use serde::Serialize;

use crate::model::descent::{
    land_batch, land_batch_above, Conditions, Landing, LandingBatch, Regime, BATCH,
};
use crate::montecarlo::draws::DrawCache;
use crate::montecarlo::sampling::{
    for_each_batch, LhsBuffer, Sample, SampleBatch, SamplingDesign, Scenario,
};
use crate::montecarlo::stats::{wilson95, Distribution, Histogram, Moments, PowerSums};

/// Cases per chunk: the unit of seeding, of Latin hypercube stratification and of
/// work distribution.
pub(crate) const CHUNK: usize = 8192;

/// How many cases, from which seed, sampled how. The threads are those of the pool
/// the run is called in; the result does not depend on them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunPlan {
    /// Number of cases (≥ 1).
    pub cases: u64,
    /// Master seed.
    pub seed: u64,
    /// Sampling design.
    pub design: SamplingDesign,
}

impl RunPlan {
    /// A plan of `cases` cases from `seed`.
    pub fn new(cases: u64, seed: u64, design: SamplingDesign) -> RunPlan {
        RunPlan {
            cases,
            seed,
            design,
        }
    }

    fn chunks(&self) -> u64 {
        self.cases.div_ceil(CHUNK as u64)
    }

    fn chunk_len(&self, k: u64) -> usize {
        let start = k * CHUNK as u64;
        (self.cases - start).min(CHUNK as u64) as usize
    }
}

/// Number of cores available to this process.
pub fn default_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get())
}

/// The pool a command runs in: `threads` workers, or one per core.
///
/// # Errors
/// When the operating system refuses to start the threads.
pub fn thread_pool(
    threads: Option<usize>,
) -> Result<rayon::ThreadPool, rayon::ThreadPoolBuildError> {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads.unwrap_or_else(default_threads))
        .thread_name(|i| format!("retrorig-{i}"))
        .build()
}

/// Chunks handed to the pool at a time: the floating-point summaries of one wave are
/// folded (in chunk order) before the next wave starts, so only a wave's worth of them
/// is ever pending. Large enough that the wait for a wave's last chunk costs nothing
/// measurable (a wave is 8.4 million cases).
const WAVE: u64 = 1024;

/// Run every chunk of `plan` on the current rayon pool (the one the caller is
/// [installed](rayon::ThreadPool::install) in, else rayon's global pool). `init` makes
/// a worker state; `chunk` does one chunk (index, length) with one of them and returns
/// its ordered summary, which `fold` receives in chunk order. Returns the worker states
/// for an order-independent merge: how many there are, and which chunks each one saw,
/// depends on the scheduling, so only exact (integer) tallies belong in them.
pub fn run_chunks<W, T>(
    plan: &RunPlan,
    init: impl Fn() -> W + Sync,
    chunk: impl Fn(&mut W, u64, usize) -> T + Sync,
    fold: impl FnMut(T),
) -> Vec<W>
where
    W: Send,
    T: Send,
{
    run_chunk_range(plan, 0..plan.chunks(), init, chunk, fold)
}

/// [`run_chunks`] over the chunks `chunks` of `plan` only.
fn run_chunk_range<W, T>(
    plan: &RunPlan,
    chunks: std::ops::Range<u64>,
    init: impl Fn() -> W + Sync,
    chunk: impl Fn(&mut W, u64, usize) -> T + Sync,
    mut fold: impl FnMut(T),
) -> Vec<W>
where
    W: Send,
    T: Send,
{
    // One worker state per thread of the pool, made when the thread runs its first
    // chunk. Each chunk is a task of its own (any idle thread can take it, however
    // loaded the machine); it moves its thread's state onto its own stack while it
    // runs (the per-case counters of two threads never share a cache line) and puts it
    // back after.
    let slots: Vec<Slot<W>> = (0..rayon::current_num_threads())
        .map(|_| Slot(Mutex::new(None)))
        .collect();
    // States that found their slot taken: only if `chunk` itself waits on rayon work,
    // and so runs another chunk of this run on the same thread meanwhile.
    let extra = Mutex::new(Vec::new());
    let run = |k: u64| {
        let slot = rayon::current_thread_index().and_then(|i| slots.get(i));
        let mut w = slot.and_then(|s| lock(&s.0).take()).unwrap_or_else(&init);
        let t = one_chunk(&chunk, &mut w, k, plan.chunk_len(k));
        match slot.map(|s| lock(&s.0)) {
            Some(mut own) if own.is_none() => *own = Some(w),
            _ => lock(&extra).push(w),
        }
        t
    };
    let n_chunks = chunks.end;
    let mut done = Vec::new();
    let mut start = chunks.start;
    while start < n_chunks {
        let end = (start + WAVE).min(n_chunks);
        // Collected in index order, whichever thread ran each chunk.
        (0..(end - start) as usize)
            .into_par_iter()
            .with_max_len(1)
            .map(|i| run(start + i as u64))
            .collect_into_vec(&mut done);
        done.drain(..).for_each(&mut fold);
        start = end;
    }
    slots
        .into_iter()
        .filter_map(|s| s.0.into_inner().unwrap_or_else(PoisonError::into_inner))
        .chain(extra.into_inner().unwrap_or_else(PoisonError::into_inner))
        .collect()
}

/// One chunk, compiled on its own: inlined into the task closure instead, the
/// per-case loop of `simulate` came out about 7 % longer (10 instructions a case,
/// counted by cachegrind); as a function of its own it is the same code as when
/// each thread looped over chunks itself.
#[inline(never)]
fn one_chunk<W, T>(chunk: &impl Fn(&mut W, u64, usize) -> T, w: &mut W, k: u64, len: usize) -> T {
    chunk(w, k, len)
}

/// A worker state's place between chunks, alone on its cache lines (128 bytes: two
/// lines, as adjacent-line prefetching pairs them).
#[repr(align(128))]
struct Slot<W>(Mutex<Option<W>>);

fn lock<V>(m: &Mutex<V>) -> std::sync::MutexGuard<'_, V> {
    m.lock().unwrap_or_else(PoisonError::into_inner)
}

/// Visit every case of one chunk: sample, land, and hand both to `f`, in case order.
/// Cases are sampled and landed [`BATCH`] at a time ([`land_batch`]); nothing is
/// allocated per case.
#[inline]
pub fn for_each_case(
    scenario: &Scenario,
    cond: &Conditions,
    plan: &RunPlan,
    chunk: u64,
    len: usize,
    buf: &mut LhsBuffer,
    mut f: impl FnMut(&Sample, &Landing),
) {
    let mut landed = LandingBatch::default();
    for_each_batch(
        scenario,
        plan.design,
        plan.seed,
        chunk,
        len,
        buf,
        |samples| {
            land_batch(&samples.cases(scenario), cond, &mut landed);
            for i in 0..samples.len() {
                f(&samples.get(i), &landed.get(i));
            }
        },
    );
}

/// How a search counts its cases above limits ([`count_each_case`]).
#[derive(Debug, Clone, Copy)]
pub struct Counting<'a> {
    /// The chunks' standard draws kept for the next rig, if any.
    pub draws: Option<&'a DrawCache>,
    /// The highest limit counted against.
    pub top_limit: f64,
}

/// [`for_each_case`] for counting impact velocities above limits of at most
/// `counting.top_limit`: the cases are landed by [`land_batch_above`], so `f` must read
/// of a landing only whether `vi` is above a limit. The random design in whole batches
/// is sampled from the standard draws `counting.draws` keeps (the same cases, bit for
/// bit; see [`crate::montecarlo::draws`]); without a cache, or for a Latin hypercube or
/// a chunk that ends inside a batch, from the chunk's streams as [`for_each_case`]
/// samples.
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn count_each_case(
    scenario: &Scenario,
    cond: &Conditions,
    plan: &RunPlan,
    chunk: u64,
    len: usize,
    counting: Counting<'_>,
    buf: &mut LhsBuffer,
    mut f: impl FnMut(&Sample, &Landing),
) {
    let mut landed = LandingBatch::default();
    let mut land = |samples: &SampleBatch| {
        land_batch_above(
            &samples.cases(scenario),
            cond,
            counting.top_limit,
            &mut landed,
        );
        for i in 0..samples.len() {
            f(&samples.get(i), &landed.get(i));
        }
    };
    let random = plan.design == SamplingDesign::Random && len % BATCH == 0;
    match counting.draws.filter(|_| random) {
        Some(cache) => {
            let kept = cache.get(scenario, plan.seed, chunk, len / BATCH);
            let mut samples = SampleBatch::default();
            for b in 0..len / BATCH {
                kept.fill(b, scenario, &mut samples);
                land(&samples);
            }
        }
        None => for_each_batch(scenario, plan.design, plan.seed, chunk, len, buf, land),
    }
}

/// Per-worker integer tallies of a run.
struct Tally {
    vi: Histogram,
    ti: Histogram,
    above: Vec<u64>,
    regimes: [u64; Regime::ALL.len()],
    climbing: u64,
    non_finite: u64,
    lhs: LhsBuffer,
}

impl Tally {
    fn new(limits: usize) -> Tally {
        Tally {
            vi: Histogram::impact_velocity(),
            ti: Histogram::time_to_impact(),
            above: vec![0; limits],
            regimes: [0; Regime::ALL.len()],
            climbing: 0,
            non_finite: 0,
            lhs: LhsBuffer::default(),
        }
    }
}

/// Everything one run measured.
#[derive(Debug, Clone)]
pub struct RunStats {
    /// Impact velocity histogram.
    pub vi: Histogram,
    /// Time-to-impact histogram.
    pub ti: Histogram,
    /// Impact velocity moments.
    pub vi_moments: Moments,
    /// Time-to-impact moments.
    pub ti_moments: Moments,
    /// Exceedance limits, m/s.
    pub limits: Vec<f64>,
    /// Cases strictly above each limit.
    pub above: Vec<u64>,
    /// Cases per regime, index [`Regime::index`].
    pub regimes: [u64; Regime::ALL.len()],
    /// Cases climbing at primary burnout.
    pub climbing: u64,
    /// Cases whose impact velocity or time was not a finite number: left out of every
    /// statistic ([`RunStats::check_finite`] refuses a run with any).
    pub non_finite: u64,
    /// Cases run.
    pub cases: u64,
}

/// Simulate `plan.cases` landings of `scenario` under `cond`, counting exceedance of
/// each of `limits` (m/s).
pub fn simulate(
    scenario: &Scenario,
    cond: &Conditions,
    plan: &RunPlan,
    limits: &[f64],
) -> RunStats {
    let mut stats = RunStats::empty(limits);
    add_chunks(scenario, cond, plan, 0..plan.chunks(), &mut stats);
    stats.cases = plan.cases;
    stats
}

/// Simulate the chunks `chunks` of `plan` (lengths as `plan.cases` cuts them) into
/// `stats`: integer tallies added, moments folded after those already there, in chunk
/// order. `stats.cases` is the caller's to set.
fn add_chunks(
    scenario: &Scenario,
    cond: &Conditions,
    plan: &RunPlan,
    chunks: std::ops::Range<u64>,
    stats: &mut RunStats,
) {
    let limits = &stats.limits;
    let (vi_m, ti_m) = (&mut stats.vi_moments, &mut stats.ti_moments);
    let workers = run_chunk_range(
        plan,
        chunks,
        || Tally::new(limits.len()),
        |t, k, len| {
            let (mut mv, mut mt) = (PowerSums::default(), PowerSums::default());
            let Tally {
                vi,
                ti,
                above,
                regimes,
                climbing,
                non_finite,
                lhs,
            } = t;
            for_each_case(scenario, cond, plan, k, len, lhs, |_, l| {
                if !(l.vi.is_finite() && l.ti.is_finite()) {
                    *non_finite += 1;
                    return;
                }
                vi.add(l.vi);
                ti.add(l.ti);
                mv.add(l.vi);
                mt.add(l.ti);
                for (a, &lim) in above.iter_mut().zip(limits) {
                    *a += u64::from(l.vi > lim);
                }
                regimes[l.regime.index()] += 1;
                *climbing += u64::from(l.climbing);
            });
            (mv.moments(), mt.moments())
        },
        |(mv, mt)| {
            vi_m.merge(&mv);
            ti_m.merge(&mt);
        },
    );
    for w in workers {
        stats.vi.merge(&w.vi);
        stats.ti.merge(&w.ti);
        for (a, b) in stats.above.iter_mut().zip(&w.above) {
            *a += b;
        }
        for (a, b) in stats.regimes.iter_mut().zip(&w.regimes) {
            *a += b;
        }
        stats.climbing += w.climbing;
        stats.non_finite += w.non_finite;
    }
}

/// A run that grows look by look: every case is simulated once, and the statistics
/// after `n` cases are exactly those of [`simulate`] with `n` cases (the chunks of
/// a longer plan begin with the same cases: each chunk has its own stream).
///
/// The whole chunks run so far are kept; a look that ends inside a chunk runs that
/// chunk's first cases on a copy, and the next look runs the chunk whole.
pub struct GrowingRun<'a> {
    scenario: &'a Scenario,
    cond: &'a Conditions,
    seed: u64,
    design: SamplingDesign,
    whole: RunStats,
    whole_chunks: u64,
}

impl<'a> GrowingRun<'a> {
    /// No cases yet of `scenario` under `cond` on the stream `seed`.
    pub fn new(
        scenario: &'a Scenario,
        cond: &'a Conditions,
        seed: u64,
        design: SamplingDesign,
        limits: &[f64],
    ) -> GrowingRun<'a> {
        GrowingRun {
            scenario,
            cond,
            seed,
            design,
            whole: RunStats::empty(limits),
            whole_chunks: 0,
        }
    }

    /// The statistics of the first `cases` cases. Looks only grow: `cases` below the
    /// whole chunks already run gives those chunks' statistics.
    pub(crate) fn run_to(&mut self, cases: u64) -> RunStats {
        let plan = RunPlan::new(cases, self.seed, self.design);
        let whole = cases / CHUNK as u64;
        if whole > self.whole_chunks {
            add_chunks(
                self.scenario,
                self.cond,
                &plan,
                self.whole_chunks..whole,
                &mut self.whole,
            );
            self.whole_chunks = whole;
            self.whole.cases = whole * CHUNK as u64;
        }
        let mut stats = self.whole.clone();
        if cases > stats.cases {
            add_chunks(
                self.scenario,
                self.cond,
                &plan,
                whole..whole + 1,
                &mut stats,
            );
        }
        stats.cases = cases.max(stats.cases);
        stats
    }
}

/// Fraction of cases above one limit, with its 95 % Wilson interval.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Exceedance {
    pub limit_mps: f64,
    pub count: u64,
    pub fraction: f64,
    pub ci95: [f64; 2],
}

/// Time-to-impact summary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TimeSummary {
    pub mean: f64,
    pub p99: f64,
    pub max: f64,
}

/// Cases per regime, by name.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RegimeCounts {
    pub sustainer: u64,
    pub delay: u64,
    pub primary_burn: u64,
    pub after_sustainer_burnout: u64,
    pub before_ignition: u64,
}

/// One run's summary in the JSON shape of `simulate --json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RunSummary {
    pub temperature_k: f64,
    pub cases: u64,
    pub impact_velocity_mps: Distribution,
    pub exceedance: Vec<Exceedance>,
    /// Fraction of cases whose primary burned out below ground (impact before burnout).
    pub burnout_below_ground_fraction: f64,
    pub burnout_below_ground_ci95: [f64; 2],
    pub time_to_impact_s: TimeSummary,
    pub regimes: RegimeCounts,
    /// Fraction of cases moving upward at primary burnout.
    pub climbing_fraction: f64,
}

/// A run refused by [`RunStats::check_finite`]: some cases had no finite answer.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{non_finite} of {cases} cases gave an impact velocity or time that is not a finite number (the model has no answer for their inputs)")]
pub struct NonFiniteError {
    /// Cases whose impact velocity or time was not finite.
    pub non_finite: u64,
    /// Cases run.
    pub cases: u64,
}

impl RunStats {
    /// No cases yet, counting exceedance of `limits`.
    pub fn empty(limits: &[f64]) -> RunStats {
        let t = Tally::new(0);
        RunStats {
            vi: t.vi,
            ti: t.ti,
            vi_moments: Moments::default(),
            ti_moments: Moments::default(),
            limits: limits.to_vec(),
            above: vec![0; limits.len()],
            regimes: t.regimes,
            climbing: 0,
            non_finite: 0,
            cases: 0,
        }
    }

    /// Cases in `r`.
    pub fn regime(&self, r: Regime) -> u64 {
        self.regimes[r.index()]
    }

    /// The run, if every case gave a finite impact velocity and time.
    ///
    /// # Errors
    /// How many cases did not, in words.
    pub fn check_finite(&self) -> Result<&RunStats, NonFiniteError> {
        if self.non_finite == 0 {
            Ok(self)
        } else {
            Err(NonFiniteError {
                non_finite: self.non_finite,
                cases: self.cases,
            })
        }
    }

    /// Cases whose primary burned out below ground.
    pub(crate) fn burnout_below_ground(&self) -> u64 {
        self.regime(Regime::PrimaryBurn) + self.regime(Regime::BeforeIgnition)
    }

    /// Exceedance of each limit with its interval.
    pub fn exceedance(&self) -> Vec<Exceedance> {
        self.limits
            .iter()
            .zip(&self.above)
            .map(|(&limit_mps, &count)| {
                let (lo, hi) = wilson95(count, self.cases);
                Exceedance {
                    limit_mps,
                    count,
                    fraction: count as f64 / self.cases as f64,
                    ci95: [lo, hi],
                }
            })
            .collect()
    }

    /// The summary at `temperature_k`.
    pub fn summary(&self, temperature_k: f64) -> RunSummary {
        let below = self.burnout_below_ground();
        let (blo, bhi) = wilson95(below, self.cases);
        let n = self.cases as f64;
        RunSummary {
            temperature_k,
            cases: self.cases,
            impact_velocity_mps: Distribution::from_parts(&self.vi, &self.vi_moments),
            exceedance: self.exceedance(),
            burnout_below_ground_fraction: below as f64 / n,
            burnout_below_ground_ci95: [blo, bhi],
            time_to_impact_s: TimeSummary {
                mean: self.ti_moments.mean(),
                p99: self.ti.quantiles(&[0.99])[0],
                max: self.ti.max(),
            },
            regimes: RegimeCounts {
                sustainer: self.regime(Regime::Sustainer),
                delay: self.regime(Regime::Delay),
                primary_burn: self.regime(Regime::PrimaryBurn),
                after_sustainer_burnout: self.regime(Regime::AfterSustainerBurnout),
                before_ignition: self.regime(Regime::BeforeIgnition),
            },
            climbing_fraction: self.climbing as f64 / n,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::descent::{SlopeForm, TemperatureModel};

    fn cond(t: f64) -> Conditions {
        Conditions::new(t, &TemperatureModel::default(), SlopeForm::Corrected)
    }

    fn in_pool<T: Send>(threads: usize, f: impl FnOnce() -> T + Send) -> T {
        thread_pool(Some(threads)).expect("pool").install(f)
    }

    #[test]
    fn result_does_not_depend_on_thread_count() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        for design in [SamplingDesign::Random, SamplingDesign::Lhs] {
            let plan = RunPlan::new(50_000, 9, design);
            let run = || simulate(&s, &cond(233.0), &plan, &[3.0, 3.5]).summary(233.0);
            let one = in_pool(1, run);
            let three = in_pool(3, run);
            assert_eq!(one, three, "{design:?}");
        }
    }

    /// More chunks than one wave, on more threads than chunks in the last wave: the
    /// chunk summaries still reach `fold` in chunk order, and every chunk once.
    #[test]
    fn chunk_summaries_are_folded_in_chunk_order() {
        let plan = RunPlan::new(CHUNK as u64 * (WAVE + 3) - 5, 1, SamplingDesign::Random);
        for threads in [1, 2, 5] {
            let mut seen = Vec::new();
            let workers = in_pool(threads, || {
                run_chunks(
                    &plan,
                    || 0u64,
                    |cases, k, len| {
                        *cases += len as u64;
                        k
                    },
                    |k| seen.push(k),
                )
            });
            let want: Vec<u64> = (0..WAVE + 3).collect();
            assert_eq!(seen, want, "{threads} threads");
            assert_eq!(workers.iter().sum::<u64>(), plan.cases, "{threads} threads");
        }
    }

    #[test]
    fn a_growing_run_equals_a_run_of_its_length_at_every_look() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        let c = cond(250.0);
        for design in [SamplingDesign::Random, SamplingDesign::Lhs] {
            let mut g = GrowingRun::new(&s, &c, 5, design, &[3.0, 3.5]);
            for cases in [20_000, 3 * CHUNK as u64, 40_000, 40_000, 90_001] {
                let grown = in_pool(2, || g.run_to(cases)).summary(250.0);
                let plan = RunPlan::new(cases, 5, design);
                let once = in_pool(3, || simulate(&s, &c, &plan, &[3.0, 3.5])).summary(250.0);
                assert_eq!(grown, once, "{design:?}, {cases} cases");
            }
        }
    }

    #[test]
    fn every_case_is_counted_once() {
        let s = crate::data::Dataset::embedded()
            .expect("embedded data")
            .scenario;
        let plan = RunPlan::new(20_001, 1, SamplingDesign::Random);
        let r = in_pool(2, || simulate(&s, &cond(288.0), &plan, &[3.5]));
        assert_eq!(r.vi.count(), 20_001);
        assert_eq!(r.vi_moments.count(), 20_001);
        assert_eq!(r.regimes.iter().sum::<u64>(), 20_001);
    }
}
