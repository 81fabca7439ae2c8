//! Fewer cases for the tail: defensive importance sampling of the exceedance
//! P(Vi > limit) of one row at one temperature, decided by the bounded betting test of
//! [`crate::verdict::decide::BoundedSequential`]. The method, why the test stays valid,
//! why it needs fewer cases and how it is reproducible: docs/model.md §8 ("The tail
//! estimator in full").

use crate::model::descent::{land_batch, Conditions, LandingBatch, BATCH};
use crate::montecarlo::sampling::{SampleBatch, SamplingDesign, Scenario, Var};
use crate::verdict::decide::{BoundedError, BoundedSequential, Decision, Segment};

mod proposal;
mod run;
mod scores;
#[cfg(test)]
mod tests;

use run::Run;

/// Most components of the proposal.
pub const MAX_COMPONENTS: usize = 4;

/// Defensive share β of the proposal while the estimate is at or below the limit.
pub const BETA_PASS: f64 = 0.5;
/// Defensive share β while the estimate is above the limit (only the FAIL bet, whose
/// stake does not depend on the bound, can then win).
pub const BETA_FAIL: f64 = 0.7;

/// Aim points (exceedances, and the first look's nearest cases) wanted before the
/// proposal is built; fewer, and a plain pilot looks for more exceedances.
const PILOT_POINTS: usize = 24;

/// Aim points wanted from the first look: its exceedances, made up to this number by
/// its nearest cases.
const ELITE_POINTS: usize = 128;

/// Fewest pilot exceedances the proposal is built on (fewer: the row stays plain).
const MIN_POINTS: usize = 8;

/// Fewest points (of the fitting half) per component of the mixture.
const POINTS_PER_COMPONENT: usize = 8;

/// Most exceedance points a chunk returns, and most kept for the fit (past it they are
/// resampled to half as many).
const POINTS_PER_CHUNK: usize = 256;
const MAX_FIT_POINTS: usize = 1024;

/// Lloyd iterations of the clustering, at most.
const KMEANS_ITERATIONS: usize = 20;

/// The weighted cases' variance, as a share of a plain case's, above which the
/// estimator goes on with plain cases (a weighted case costs about as much as one and
/// a half plain ones on two cores).
const GIVE_UP_VARIANCE: f64 = 0.7;

/// Most pilot cases (in units) spent looking for exceedances.
const MAX_PILOT_UNITS: u64 = 16;

/// Cases of one unit of work: each from a stream of its own (`chunk_rng` of the unit's
/// index), smaller than the engine's chunks so that a decision stops soon after it is
/// reached.
pub const UNIT: usize = 1024;

/// Cases of the pilot's waves and of the first weighted waves.
const FIRST_WAVE: u64 = 2 * UNIT as u64;

/// A bad parameter of the tail estimator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TailError {
    #[error(transparent)]
    Test(#[from] BoundedError),
    #[error("the velocity limit must be a finite number (got {0})")]
    Limit(f64),
    #[error("the scenario: {0}")]
    Scenario(crate::montecarlo::sampling::DistError),
}

/// The criterion [`decide_tail`] decides: P(Vi > `limit_mps`) ≤ `max_fraction`, at
/// error rate `alpha` each way.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TailCriterion {
    /// Impact-velocity limit, m/s.
    pub limit_mps: f64,
    /// Largest fraction of landings allowed above it.
    pub max_fraction: f64,
    /// Error rate of the decision, each way.
    pub alpha: f64,
}

/// The plain first look a tail decision carries on from: its cases and exceedances
/// (`plain`), drawn from the row's stream `seed` (`validate::row_seed`) by `design`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FirstLook {
    /// The seed of the plain cases; the tail's own cases draw from streams derived
    /// from it.
    pub seed: u64,
    /// The plain cases and how many exceeded the limit.
    pub plain: Segment,
    /// How the plain cases were sampled.
    pub design: SamplingDesign,
}

/// What [`decide_tail`] concludes for one criterion at one temperature.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TailDecision {
    /// PASS, FAIL, or Continue (undecided at the case cap).
    pub decision: Decision,
    /// Cases run, the caller's plain ones included.
    pub cases: u64,
    /// The estimate of p: the mean of the weighted cases when any ran, else of the
    /// plain ones (at a stopping time, like any sequential estimate, not exactly
    /// unbiased: the bounds are the valid statement).
    pub estimate: f64,
    /// Anytime-valid [lower, upper] bounds, each at level 1 − α.
    pub bounds: [f64; 2],
    /// "plain" or "defensive importance sampling".
    pub method: &'static str,
    /// The driving variables of the proposal (empty when plain).
    pub drivers: Vec<Var>,
    /// Weighted (importance-sampled) cases among `cases`.
    pub weighted_cases: u64,
}

/// A fixed-budget estimate ([`estimate_tail`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TailEstimate {
    /// The mean of the weighted cases (of the plain ones when no proposal could be
    /// built): unbiased for p.
    pub estimate: f64,
    /// Its standard error, from the sample variance of each wave.
    pub std_error: f64,
    /// Cases run (pilot and weighted).
    pub cases: u64,
    /// Weighted cases among them.
    pub weighted_cases: u64,
    /// The driving variables of the proposal.
    pub drivers: Vec<Var>,
}

/// Continue the decision of one `criterion` after the plain first look `first`, on the
/// row's scenario at one temperature. The cases here draw from streams derived from
/// the first look's seed. Stops at the first look that decides or when `max_cases`
/// (the plain ones included) are spent.
///
/// # Errors
/// A limit or error rate out of range, a velocity limit that is not finite, or a
/// scenario whose distributions do not check.
pub fn decide_tail(
    scenario: &Scenario,
    cond: &Conditions,
    criterion: TailCriterion,
    first: FirstLook,
    max_cases: u64,
) -> Result<TailDecision, TailError> {
    let TailCriterion {
        limit_mps,
        max_fraction,
        alpha,
    } = criterion;
    let FirstLook {
        seed,
        plain,
        design: plain_design,
    } = first;
    if !limit_mps.is_finite() {
        return Err(TailError::Limit(limit_mps));
    }
    check_dists(scenario)?;
    let model = Model { cond, limit_mps };
    let test = BoundedSequential::new(max_fraction, alpha)?;
    let mut run = Run::new(scenario, &model, seed, test);
    run.last = run.test.push_plain(plain);
    if plain_design == SamplingDesign::Random {
        run.replay(seed, plain.cases);
    }
    run.go(max_cases, true);
    Ok(run.decision())
}

/// A fixed-budget estimate of P(Vi > `limit_mps`) with `cases` cases (pilot and
/// weighted, no stopping): what the tests compare with plain Monte Carlo. The
/// criterion's `max_fraction` only chooses β (see the module docs).
///
/// # Errors
/// As [`decide_tail`].
pub fn estimate_tail(
    scenario: &Scenario,
    cond: &Conditions,
    seed: u64,
    limit_mps: f64,
    max_fraction: f64,
    cases: u64,
) -> Result<TailEstimate, TailError> {
    if !limit_mps.is_finite() {
        return Err(TailError::Limit(limit_mps));
    }
    check_dists(scenario)?;
    estimate_with(
        scenario,
        &Model { cond, limit_mps },
        seed,
        max_fraction,
        cases,
    )
}

/// [`estimate_tail`] for any exceedance rule (the tests' toy models).
pub(crate) fn estimate_with<E: Exceeds>(
    scenario: &Scenario,
    exceeds: &E,
    seed: u64,
    max_fraction: f64,
    cases: u64,
) -> Result<TailEstimate, TailError> {
    let test = BoundedSequential::new(max_fraction, 0.025)?;
    let mut run = Run::new(scenario, exceeds, seed, test);
    run.go(cases, false);
    Ok(run.estimate())
}

/// [`decide_tail`] for any exceedance rule (the tests' toy models).
#[cfg(test)]
pub(crate) fn decide_with<E: Exceeds>(
    scenario: &Scenario,
    exceeds: &E,
    seed: u64,
    max_fraction: f64,
    alpha: f64,
    plain: Segment,
    max_cases: u64,
) -> Result<TailDecision, TailError> {
    let test = BoundedSequential::new(max_fraction, alpha)?;
    let mut run = Run::new(scenario, exceeds, seed, test);
    run.last = run.test.push_plain(plain);
    run.go(max_cases, true);
    Ok(run.decision())
}

/// The scenario's distributions as the sampler needs them (finite, sd ≥ 0, min ≤ max):
/// whatever the engine simulates the estimator takes too (a design's rig may sit
/// outside the ranges the data files admit, a delay of 0 s for one).
pub(crate) fn check_dists(scenario: &Scenario) -> Result<(), TailError> {
    for v in Var::ALL {
        scenario
            .dist(v)
            .check(v.key())
            .map_err(TailError::Scenario)?;
    }
    Ok(())
}

/// How far each sample of a batch lands above the limit: the model's landings, or a
/// toy rule. A sample exceeds when its margin is above 0; the margins below 0 say
/// which cases came nearest (they aim the proposal when exceedances are few).
pub(crate) trait Exceeds: Sync {
    /// Set `out[i]` for every sample `i` of `batch`.
    fn margins(&self, scenario: &Scenario, batch: &SampleBatch, out: &mut [f64; BATCH]);
}

/// The model: Vi − limit (a landing with no finite Vi counts as exceeding, so it can
/// never help a PASS).
struct Model<'a> {
    cond: &'a Conditions,
    limit_mps: f64,
}

impl Exceeds for Model<'_> {
    fn margins(&self, scenario: &Scenario, batch: &SampleBatch, out: &mut [f64; BATCH]) {
        let mut landed = LandingBatch::default();
        land_batch(&batch.cases(scenario), self.cond, &mut landed);
        for (i, o) in out.iter_mut().enumerate().take(batch.len) {
            // A landing without a finite velocity counts as exceeding (conservative).
            let vi = landed.get(i).vi;
            *o = if vi.is_nan() {
                f64::INFINITY
            } else {
                vi - self.limit_mps
            };
        }
    }
}
