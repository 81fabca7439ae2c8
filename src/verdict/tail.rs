//! Fewer cases for the tail: defensive importance sampling of the exceedance
//! P(Vi > limit) of one row at one temperature, decided by the bounded betting test of
//! [`crate::verdict::decide::BoundedSequential`].
//!
//! **Method.** Every variable is read through its normal score z (its draw for a
//! normal variable, Φ⁻¹ of its distribution function for a uniform one), so a case is
//! a standard normal vector z under the row's scenario f. The caller's plain first
//! look is drawn and landed again from the row's stream ([`Run::replay`]): its
//! exceedances, made up to [`ELITE_POINTS`] by the cases that came nearest to the
//! limit (the cross-entropy method's elite), show where the tail lies; a plain pilot
//! runs only when there is no first look to replay. The points are clustered
//! (weighted k-means, one to [`MAX_COMPONENTS`] clusters), each centre shrunk
//! coordinate by coordinate toward 0 by its own noise, and each cluster gives a
//! component g_k: the normal with the cluster's mean μ_k and, along the direction of
//! μ_k, the cluster's spread σ_k ≤ 1 (1 across it) — the cross-entropy fit of that
//! family to the tail (R. Y. Rubinstein and D. P. Kroese, *The Cross-Entropy Method*,
//! 2004). The number of clusters, and whether the components are narrowed, is the
//! choice that holds the tail best on held-out points. Cases are drawn from the
//! defensive mixture
//!
//! q(z) = (1 − β)·f(z) + β·Σ_k π_k·g_k(z)
//!
//! (T. Hesterberg, "Weighted average importance sampling and defensive mixture
//! distributions", *Technometrics* 37 (1995) 185–194), π_k the clusters' shares, and
//! mapped back to the variables. Each case gives Y = w(z)·1{Vi > limit} with the
//! likelihood ratio
//!
//! w(z) = f(z)/q(z) = 1 / ((1 − β) + β·Σ_k π_k·g_k(z)/f(z)) ≤ 1/(1 − β),
//!
//! g_k/f in closed form ([`Component`]). A tail in two regions (both ends of the row's
//! mass range, a motor too strong and too weak) gets a component each. After each of
//! the first four weighted waves, then after the eighth, sixteenth, …, the proposal is
//! fitted again to the exceedances seen so far (hundreds per wave), each weighted by
//! its w so that the points stand for f's tail, not q's; past [`MAX_FIT_POINTS`] they
//! are resampled in proportion to their weights ([`resample`]).
//!
//! **Why the test stays valid.** E_q[Y] = ∫ q·(f/q)·1{exceeds} = p exactly, whatever
//! the components are; the proposal of a wave is computed from earlier cases only, so
//! each case's conditional mean given the past is p, and Y lies in [0, B] with
//! B = 1/(1 − β), known before the wave is drawn. That is all [`BoundedSequential`]
//! needs: its capital is a non-negative supermartingale under H0 and Ville's
//! inequality bounds the error rate of PASS (and of FAIL) by α at any number of looks.
//! The test looks after every unit of [`UNIT`] cases, in unit order; the units a wave
//! ran on other cores after the one that decided are not counted. The pilot's plain
//! cases and the caller's plain first look are observations of the same test; the
//! replayed first look is not counted again.
//!
//! **Why it needs fewer cases.** Near the limit a plain case carries little
//! information: the Bernoulli variance p(1 − p) against a margin |p − m|. A weighted
//! case has second moment E_f[w·1{exceeds}], small when the components put the tail's
//! cases where q is large: on rows of the default chart near the limit a weighted
//! case's variance is 5–15 times below a plain one's once the proposal is fitted to a
//! few hundred exceedances. β trades that against the bound B, which caps the PASS
//! stake at 1/(B − m): β = 0.5 (B = 2) while the estimate is below the limit, 0.7
//! (B = 3.3) above it, where only the FAIL bet matters and its stake does not depend
//! on B.
//!
//! **Reproducibility.** The pilot and the weighted cases draw from streams of their
//! own (domains mixed into the row's seed, so never the numbers of the caller's plain
//! cases), unit by unit (in parallel, each unit from its own stream); a unit returns
//! its counts, its exceedances' weights and up to [`POINTS_PER_CHUNK`] exceedance
//! points, folded in unit order, and the clustering and resampling use no random
//! numbers. The result depends on the inputs only, never on the thread count. Nothing
//! is allocated per case.

use libm::erfc;

use crate::model::descent::{land_batch, Conditions, LandingBatch, BATCH};
use crate::verdict::decide::{
    round_to_grid, Bounded, BoundedError, BoundedSequential, Decision, Segment,
};
use rayon::prelude::*;

use crate::montecarlo::engine::CHUNK;
use crate::montecarlo::rng::{mix64, Streams};
use crate::montecarlo::sampling::{
    chunk_rng, fill_column, for_each_batch, Design, Dist, LhsBuffer, SampleBatch, Scenario, Var,
    N_VARS,
};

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

/// Domains of the pilot's and the weighted cases' streams ("tailpilo", "tail-is!").
const PILOT_DOMAIN: u64 = 0x7461_696C_7069_6C6F;
const IS_DOMAIN: u64 = 0x7461_696C_2D69_7321;

/// A bad parameter of the tail estimator.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TailError {
    #[error(transparent)]
    Test(#[from] BoundedError),
    #[error("the velocity limit must be a finite number (got {0})")]
    Limit(f64),
    #[error("the scenario: {0}")]
    Scenario(String),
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

/// Continue the decision of one criterion (P(Vi > `limit_mps`) ≤ `max_fraction`, error
/// rate `alpha` each way) after the plain first look `plain`, on the row's scenario at
/// one temperature. `seed` is the seed of the plain cases (`validate::row_seed`); the
/// cases here draw from streams derived from it. Stops at the first look that decides
/// or when `max_cases` (the plain ones included) are spent.
///
/// # Errors
/// A limit or error rate out of range, a velocity limit that is not finite, or a
/// scenario whose distributions do not check.
#[allow(clippy::too_many_arguments)]
pub fn decide_tail(
    scenario: &Scenario,
    cond: &Conditions,
    seed: u64,
    limit_mps: f64,
    max_fraction: f64,
    alpha: f64,
    plain: Segment,
    plain_design: Design,
    max_cases: u64,
) -> Result<TailDecision, TailError> {
    if !limit_mps.is_finite() {
        return Err(TailError::Limit(limit_mps));
    }
    check_dists(scenario)?;
    let model = Model { cond, limit_mps };
    let test = BoundedSequential::new(max_fraction, alpha)?;
    let mut run = Run::new(scenario, &model, seed, test);
    run.last = run.test.push_plain(plain);
    if plain_design == Design::Random {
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

/// The cumulative distribution of `d` at `x`, in [0, 1] (0.5 for a constant).
fn cdf(d: &Dist, x: f64) -> f64 {
    match *d {
        Dist::Normal { mean, sd } => {
            if sd > 0.0 {
                0.5 * erfc(-(x - mean) / (sd * std::f64::consts::SQRT_2))
            } else {
                0.5
            }
        }
        Dist::Uniform { min, max } => {
            if max > min {
                ((x - min) / (max - min)).clamp(0.0, 1.0)
            } else {
                0.5
            }
        }
    }
}

/// The largest number below 1.
const BELOW_ONE: f64 = 1.0 - f64::EPSILON / 2.0;

/// The standard normal distribution function.
#[inline]
fn phi(z: f64) -> f64 {
    0.5 * erfc(-z / std::f64::consts::SQRT_2)
}

/// The standard normal quantile function, for u in (0, 1).
fn phi_inv(u: f64) -> f64 {
    STANDARD.quantile(u.clamp(f64::MIN_POSITIVE, BELOW_ONE))
}

const STANDARD: Dist = Dist::Normal { mean: 0.0, sd: 1.0 };

/// The normal score of a draw `x` of `d` (0 for a constant).
fn z_score(d: &Dist, x: f64) -> f64 {
    match *d {
        Dist::Normal { mean, sd } if sd > 0.0 => (x - mean) / sd,
        Dist::Normal { .. } => 0.0,
        Dist::Uniform { .. } => phi_inv(cdf(d, x)),
    }
}

/// The value of `d` at normal score `z`.
#[inline]
fn from_z(d: &Dist, z: f64) -> f64 {
    match *d {
        Dist::Normal { mean, sd } => mean + sd * z,
        Dist::Uniform { min, max } => min + (max - min) * phi(z),
    }
}

/// An exceedance seen, in normal scores, with its sampling weight ω: 1 for a plain
/// case, the likelihood ratio w for a weighted one (times the share of its chunk's
/// exceedances it stands for), so sums of ω over the points estimate integrals over
/// the tail under f.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Point {
    z: [f64; N_VARS],
    w: f64,
}

impl Point {
    /// Case `i` of a plain batch (ω = 1).
    fn plain(dists: &[Dist; N_VARS], b: &SampleBatch, i: usize) -> Point {
        Point {
            z: std::array::from_fn(|j| z_score(&dists[j], b.columns[j][i])),
            w: 1.0,
        }
    }
}

/// A cluster of the tail's points: its ω-weighted centre, its ω-mass, and the spread
/// (ω-weighted standard deviation) of its points along the direction of its centre.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Cluster {
    centre: [f64; N_VARS],
    mass: f64,
    spread: f64,
}

/// Narrowest spread a component is given along its shift (a fit on few points
/// must not squeeze the component onto them).
const MIN_SPREAD: f64 = 0.35;

/// One shifted component of the proposal: the normal with mean μ and, along the unit
/// direction u = μ/|μ|, standard deviation σ ≤ 1 (1 across it):
/// N(μ, I − (1 − σ²)·u·uᵀ). With t = u·z its density against f's is
///
/// ln g(z)/f(z) = |μ|·t − |μ|²/2 − (1/σ² − 1)·(t − |μ|)²/2 − ln σ,
///
/// a function of t alone (σ = 1: the plain shift, μ·z − |μ|²/2). The cross-entropy
/// fit of this family to a tail that lies beyond a plane is its points' mean and
/// their spread across the plane, below 1: it puts fewer cases deep in the tail,
/// where f is smallest.
#[derive(Debug, Clone, PartialEq)]
struct Component {
    /// The shift μ.
    mu: [f64; N_VARS],
    /// u = μ/|μ| (0 when μ = 0).
    u: [f64; N_VARS],
    norm: f64,
    sigma: f64,
    /// ln π − ln σ − |μ|²/2.
    offset: f64,
    /// (1/σ² − 1)/2.
    squeeze: f64,
}

impl Component {
    fn new(mu: [f64; N_VARS], share: f64, sigma: f64) -> Component {
        let norm = dot(&mu, &mu).sqrt();
        let (u, sigma) = if norm > 0.0 {
            (mu.map(|x| x / norm), sigma)
        } else {
            ([0.0; N_VARS], 1.0)
        };
        Component {
            mu,
            u,
            norm,
            sigma,
            offset: share.ln() - sigma.ln() - 0.5 * norm * norm,
            squeeze: 0.5 * (1.0 / (sigma * sigma) - 1.0),
        }
    }

    /// ln π·g(z)/f(z).
    #[inline]
    fn log_ratio(&self, z: &[f64; N_VARS]) -> f64 {
        let t = dot(&self.u, z);
        let d = t - self.norm;
        self.offset + self.norm * t - self.squeeze * d * d
    }

    /// A draw of the component from a draw `z` of f: narrowed along u, then shifted.
    #[inline]
    fn draw(&self, z: &mut [f64; N_VARS]) {
        let t = (self.sigma - 1.0) * dot(&self.u, z);
        for ((x, m), u) in z.iter_mut().zip(&self.mu).zip(&self.u) {
            *x += m + t * u;
        }
    }
}

/// The defensive mixture q = (1 − β)·f + β·Σ_k π_k·g_k of the standard normal f of
/// the normal scores and its components g_k ([`Component`]) toward the clusters of the
/// tail.
#[derive(Debug, Clone, PartialEq)]
struct Mixture {
    beta: f64,
    components: Vec<Component>,
    /// Cumulative π_k, the last exactly 1.
    cum: Vec<f64>,
}

impl Mixture {
    /// From the clusters (positive masses, any scale); `narrow`: each component as
    /// narrow along its shift as its cluster's spread (at least [`MIN_SPREAD`]), else
    /// of unit spread.
    fn new(beta: f64, clusters: &[Cluster], narrow: bool) -> Mixture {
        let total: f64 = clusters.iter().map(|c| c.mass).sum();
        let mut acc = 0.0;
        let mut cum: Vec<f64> = clusters
            .iter()
            .map(|c| {
                acc += c.mass / total;
                acc
            })
            .collect();
        if let Some(last) = cum.last_mut() {
            *last = 1.0;
        }
        Mixture {
            beta,
            components: clusters
                .iter()
                .map(|c| {
                    let sigma = if narrow {
                        c.spread.clamp(MIN_SPREAD, 1.0)
                    } else {
                        1.0
                    };
                    Component::new(c.centre, c.mass / total, sigma)
                })
                .collect(),
            cum,
        }
    }

    /// The same shifts with defensive share `beta`.
    fn with_beta(&self, beta: f64) -> Mixture {
        Mixture {
            beta,
            ..self.clone()
        }
    }

    /// The likelihood ratio w(z) = f(z)/q(z), in (0, [`Mixture::bound`]].
    #[inline]
    fn ratio(&self, z: &[f64; N_VARS]) -> f64 {
        let mut s = 0.0;
        for c in &self.components {
            s += c.log_ratio(z).exp();
        }
        // (1 − β) + β·s ≥ 1 − β in floating point too, so w ≤ the bound.
        1.0 / ((1.0 - self.beta) + self.beta * s)
    }

    /// The bound 1/(1 − β) of every weight.
    fn bound(&self) -> f64 {
        1.0 / (1.0 - self.beta)
    }

    /// The component a uniform `u` picks: None for f itself, else the shift's index.
    #[inline]
    fn component(&self, u: f64) -> Option<usize> {
        if u < 1.0 - self.beta {
            return None;
        }
        let v = (u - (1.0 - self.beta)) / self.beta;
        Some(
            self.cum
                .partition_point(|&c| c <= v)
                .min(self.cum.len() - 1),
        )
    }

    /// The variables that move most in the shifts, largest first (up to three, each
    /// at least a third of its shift's length).
    fn drivers(&self) -> Vec<Var> {
        let mut part = [0.0f64; N_VARS];
        for c in &self.components {
            for (p, x) in part.iter_mut().zip(&c.u) {
                *p = p.max(x.abs());
            }
        }
        let mut idx: Vec<usize> = (0..N_VARS).filter(|&j| part[j] >= 1.0 / 3.0).collect();
        idx.sort_by(|&i, &j| part[j].total_cmp(&part[i]));
        idx.into_iter().take(3).map(|j| Var::ALL[j]).collect()
    }
}

#[inline]
fn dot(a: &[f64; N_VARS], b: &[f64; N_VARS]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn distance2(a: &[f64; N_VARS], b: &[f64; N_VARS]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum()
}

/// Weighted k-means (Lloyd's iterations) of `points` into `k` clusters: the centres
/// and ω-masses of the non-empty ones. Started from the weighted mean, each further
/// centre at the point farthest (in ω·distance²) from those chosen: no random numbers,
/// so the fit depends on the points only.
fn cluster(points: &[&Point], k: usize) -> Vec<Cluster> {
    let mean = |members: &mut dyn Iterator<Item = &&Point>| {
        let mut c = [0.0; N_VARS];
        let mut m = 0.0;
        for p in members {
            for (s, x) in c.iter_mut().zip(&p.z) {
                *s += p.w * x;
            }
            m += p.w;
        }
        (c.map(|x| if m > 0.0 { x / m } else { 0.0 }), m)
    };
    let mut centres = vec![mean(&mut points.iter()).0];
    while centres.len() < k {
        let far = points.iter().max_by(|a, b| {
            let d = |p: &Point| {
                p.w * centres
                    .iter()
                    .map(|c| distance2(c, &p.z))
                    .fold(f64::INFINITY, f64::min)
            };
            d(a).total_cmp(&d(b))
        });
        match far {
            Some(p) => centres.push(p.z),
            None => break,
        }
    }
    let nearest = |z: &[f64; N_VARS], centres: &[[f64; N_VARS]]| {
        (0..centres.len())
            .min_by(|&i, &j| distance2(&centres[i], z).total_cmp(&distance2(&centres[j], z)))
            .unwrap_or(0)
    };
    let mut owner = vec![0usize; points.len()];
    for _ in 0..KMEANS_ITERATIONS {
        let mut moved = false;
        for (o, p) in owner.iter_mut().zip(points) {
            let n = nearest(&p.z, &centres);
            moved |= n != *o;
            *o = n;
        }
        for (j, c) in centres.iter_mut().enumerate() {
            let (m, w) = mean(
                &mut points
                    .iter()
                    .zip(&owner)
                    .filter(|(_, &o)| o == j)
                    .map(|(p, _)| p),
            );
            if w > 0.0 {
                *c = m;
            }
        }
        if !moved {
            break;
        }
    }
    (0..centres.len())
        .filter_map(|j| {
            let members: Vec<&Point> = points
                .iter()
                .zip(&owner)
                .filter(|(_, &o)| o == j)
                .map(|(p, _)| *p)
                .collect();
            let centre = shrunk(&centres[j], &members);
            let norm = dot(&centre, &centre).sqrt();
            let (mut mass, mut moment) = (0.0, 0.0);
            for p in &members {
                mass += p.w;
                if norm > 0.0 {
                    let d = dot(&centre, &p.z) / norm - norm;
                    moment += p.w * d * d;
                }
            }
            (mass > 0.0).then(|| Cluster {
                centre,
                mass,
                spread: if norm > 0.0 {
                    (moment / mass).sqrt()
                } else {
                    1.0
                },
            })
        })
        .collect()
}

/// A cluster's centre with each coordinate shrunk toward 0 by its own noise (the
/// positive-part James–Stein rule, coordinate by coordinate): c_j·max(0, 1 − s_j²/c_j²),
/// s_j² the squared standard error of the ω-weighted mean of the members' z_j (ω-spread
/// over the effective number (Σω)²/Σω² of members). A variable that does not drive
/// the tail gets a shift of about its noise from a few points, and each such shift
/// multiplies the weighted cases' second moment by about exp(s_j²); shrunk, most are 0.
fn shrunk(centre: &[f64; N_VARS], members: &[&Point]) -> [f64; N_VARS] {
    let (mut sw, mut sw2) = (0.0, 0.0);
    let mut var = [0.0; N_VARS];
    for p in members {
        sw += p.w;
        sw2 += p.w * p.w;
        for ((v, x), c) in var.iter_mut().zip(&p.z).zip(centre) {
            *v += p.w * (x - c) * (x - c);
        }
    }
    if !(sw > 0.0 && sw2 > 0.0) {
        return *centre;
    }
    let n_eff = sw * sw / sw2;
    std::array::from_fn(|j| {
        let c = centre[j];
        let se2 = var[j] / sw / n_eff;
        if c * c > se2 {
            c * (1.0 - se2 / (c * c))
        } else {
            0.0
        }
    })
}

/// The mixture of one to [`MAX_COMPONENTS`] components that best holds the tail's
/// points: each number of clusters, with components of unit spread and narrowed to
/// the clusters' spreads, is fitted on the even points and scored on the odd ones by
/// Σ ω·w(z), the estimated second moment E_f[w·1{exceeds}] of the weighted cases
/// (lower is better); the best is then fitted on all the points. None when there are
/// too few points to aim with.
fn fit(points: &[Point], beta: f64) -> Option<Mixture> {
    if points.len() < MIN_POINTS {
        return None;
    }
    let train: Vec<&Point> = points.iter().step_by(2).collect();
    let test: Vec<&Point> = points.iter().skip(1).step_by(2).collect();
    let most = MAX_COMPONENTS
        .min(train.len() / POINTS_PER_COMPONENT)
        .max(1);
    // Each number of clusters on a core of its own; the choice made in order of k.
    let scores: Vec<[(f64, bool); 2]> = (1..=most)
        .into_par_iter()
        .map(|k| {
            let clusters = cluster(&train, k);
            [false, true].map(|narrow| {
                let m = Mixture::new(beta, &clusters, narrow);
                (
                    test.iter().map(|p| p.w * m.ratio(&p.z)).sum::<f64>(),
                    narrow,
                )
            })
        })
        .collect();
    let mut best: Option<(f64, usize, bool)> = None;
    for (k, pair) in (1..).zip(&scores) {
        for &(score, narrow) in pair {
            if best.is_none_or(|(b, _, _)| score < b) {
                best = Some((score, k, narrow));
            }
        }
    }
    let (_, k, narrow) = best?;
    let all: Vec<&Point> = points.iter().collect();
    let clusters = cluster(&all, k);
    (!clusters.is_empty()).then(|| Mixture::new(beta, &clusters, narrow))
}

/// `m` points drawn from `points` in proportion to their ω by systematic resampling
/// (at the fixed offsets (i + ½)·Σω/m of the running sum of ω: no random numbers),
/// each with ω = Σω/m. Σω is kept exactly, and each point is drawn about ω/(Σω/m)
/// times, so ω-weighted sums over the points keep their means; a heavy point may be
/// drawn more than once. (Keeping every other point and doubling its ω instead would
/// keep the first point at every thinning and double it each time.)
fn resample(points: &[Point], m: usize) -> Vec<Point> {
    let total: f64 = points.iter().map(|p| p.w).sum();
    if m == 0 || total.is_nan() || total <= 0.0 {
        return Vec::new();
    }
    let step = total / m as f64;
    let mut out = Vec::with_capacity(m);
    let mut acc = 0.0;
    let mut it = points.iter();
    let mut current = it.next();
    for i in 0..m {
        let at = (i as f64 + 0.5) * step;
        while let Some(p) = current {
            if acc + p.w > at {
                break;
            }
            acc += p.w;
            current = it.next();
        }
        // Rounding can run past the last point: it takes the remaining draws.
        let p = current.or(points.last()).copied();
        if let Some(p) = p {
            out.push(Point { z: p.z, w: step });
        }
    }
    out
}

/// What one chunk returns: cases, exceedances, the weights of the weighted ones, and
/// (up to [`POINTS_PER_CHUNK`]) the exceedance points.
struct ChunkOut {
    cases: u64,
    exceeded: u64,
    weights: Vec<f64>,
    points: Vec<Point>,
}

impl ChunkOut {
    fn new(cases: usize) -> ChunkOut {
        ChunkOut {
            cases: cases as u64,
            exceeded: 0,
            weights: Vec::new(),
            points: Vec::new(),
        }
    }

    /// Scale the kept points' ω so that they stand for all the chunk's exceedances.
    fn finish(mut self) -> ChunkOut {
        let kept = self.points.len() as f64;
        let total: f64 = if self.weights.is_empty() {
            self.exceeded as f64
        } else {
            self.weights.iter().sum()
        };
        let held: f64 = self.points.iter().map(|p| p.w).sum();
        if kept > 0.0 && held > 0.0 {
            let k = total / held;
            for p in &mut self.points {
                p.w *= k;
            }
        }
        self
    }
}

/// A worker's buffers.
struct Work {
    batch: Box<SampleBatch>,
    /// The engine's sampling buffer (empty: plain waves sample at random).
    lhs: LhsBuffer,
    /// The normal scores of the batch's cases (weighted waves).
    z: Box<[[f64; BATCH]; N_VARS]>,
    weight: [f64; BATCH],
}

impl Work {
    fn new() -> Work {
        Work {
            batch: Box::default(),
            lhs: LhsBuffer::default(),
            z: Box::new([[0.0; BATCH]; N_VARS]),
            weight: [0.0; BATCH],
        }
    }
}

/// One decision or estimate in progress.
struct Run<'a, E> {
    scenario: &'a Scenario,
    exceeds: &'a E,
    dists: [Dist; N_VARS],
    pilot_seed: u64,
    is_seed: u64,
    pilot_units: u64,
    is_units: u64,
    test: BoundedSequential,
    /// Exceedance points of the pilot and the weighted waves (thinned to at most
    /// [`MAX_FIT_POINTS`]).
    points: Vec<Point>,
    /// The first look's nearest non-exceeding cases ([`Run::replay`]): aim points
    /// while the exceedances are fewer than [`ELITE_POINTS`].
    near: Vec<Point>,
    /// Pilot cases of this run (plain, the caller's excluded) and their exceedances.
    pilot: Segment,
    mixture: Option<Mixture>,
    /// Weighted waves run.
    waves: u64,
    /// The decision at the last look.
    last: Decision,
    /// Σ over waves of n·(sample variance): for the standard error.
    var_sum: f64,
}

impl<'a, E: Exceeds> Run<'a, E> {
    fn new(scenario: &'a Scenario, exceeds: &'a E, seed: u64, test: BoundedSequential) -> Self {
        let dists: [Dist; N_VARS] = std::array::from_fn(|j| scenario.dist(Var::ALL[j]));
        Run {
            scenario,
            exceeds,
            dists,
            pilot_seed: mix64(seed ^ PILOT_DOMAIN),
            is_seed: mix64(seed ^ IS_DOMAIN),
            pilot_units: 0,
            is_units: 0,
            test,
            points: Vec::new(),
            near: Vec::new(),
            pilot: Segment {
                cases: 0,
                exceeded: 0,
            },
            mixture: None,
            waves: 0,
            last: Decision::Continue,
            var_sum: 0.0,
        }
    }

    /// Run until `max_cases` (all cases of the test) or, if `stop`, a decision.
    fn go(&mut self, max_cases: u64, stop: bool) {
        // The decision of the last look (each push returns it).
        let done = |d: Decision| stop && d != Decision::Continue;
        // The pilot: plain cases until enough exceedances are seen.
        while !done(self.last)
            && self.test.cases() < max_cases
            && self.points.len() + self.near.len() < PILOT_POINTS
            && self.pilot_units < MAX_PILOT_UNITS
        {
            let n = (max_cases - self.test.cases()).min(FIRST_WAVE);
            self.plain_wave(n, stop);
        }
        self.mixture = self.fit();
        while self.mixture.is_some() && !done(self.last) && self.test.cases() < max_cases {
            // Waves of two units (both cores busy), then a quarter of the weighted
            // cases so far.
            let units = (self.is_units / 4).max(2);
            let n = (max_cases - self.test.cases()).min(units * UNIT as u64);
            let beta = if self.current_estimate() > self.test.limit {
                BETA_FAIL
            } else {
                BETA_PASS
            };
            let Some(prop) = self.mixture.as_ref().map(|m| m.with_beta(beta)) else {
                break;
            };
            self.weighted_wave(&prop, n, stop);
            // The proposal refitted to everything seen so far after each of the first
            // four waves (each brings hundreds of exceedances, and the fit gains most
            // from its first few hundred points), then after the eighth, sixteenth, …
            // (a fit costs like a few thousand cases).
            self.waves += 1;
            if self.waves <= 4 || self.waves.is_power_of_two() {
                if let Some(m) = self.fit() {
                    self.mixture = Some(m);
                }
            }
            if self.weighting_does_not_pay() {
                self.mixture = None;
            }
        }
        // No tail seen to aim at, or aiming did not pay: plain cases to the end.
        while !done(self.last) && self.test.cases() < max_cases {
            let n = (max_cases - self.test.cases()).min(16 * UNIT as u64);
            self.plain_wave(n, stop);
        }
    }

    /// The proposal fitted to the exceedances seen, and while they are fewer than
    /// [`ELITE_POINTS`] to the first look's nearest cases too.
    fn fit(&self) -> Option<Mixture> {
        if self.points.len() >= ELITE_POINTS || self.near.is_empty() {
            return fit(&self.points, BETA_PASS);
        }
        let mut aim = self.points.clone();
        aim.extend_from_slice(&self.near);
        fit(&aim, BETA_PASS)
    }

    /// After four weighted waves (the first proposals refitted after each): whether
    /// the weighted cases' variance is above [`GIVE_UP_VARIANCE`] of a plain case's at
    /// the estimate (the components missed the tail, and the defensive share alone
    /// samples it, at a weight up to 1/(1 − β)).
    /// It reads only cases already run, so the choice it makes stays predictable.
    fn weighting_does_not_pay(&self) -> bool {
        let n = self.test.bounded_cases();
        if self.waves < 4 || n == 0 {
            return false;
        }
        let p = self.test.bounded_estimate().clamp(0.0, 1.0);
        let var = self.var_sum / n as f64;
        var > GIVE_UP_VARIANCE * p * (1.0 - p)
    }

    fn current_estimate(&self) -> f64 {
        if self.test.bounded_cases() > 0 {
            self.test.bounded_estimate()
        } else {
            self.test.estimate()
        }
    }

    /// The exceedance points of the caller's plain cases: the first `cases` of the
    /// random-sampling run seeded with `seed` (the engine's chunks), drawn again and
    /// landed again; and, while they are fewer than [`ELITE_POINTS`], the cases that
    /// came nearest to exceeding, as many as make up the number (the cross-entropy
    /// method's elite: aimed at, they put the first weighted wave's cases at the edge of
    /// the tail, whose exceedances then aim the next). They are observations the test
    /// has already counted, so they are not pushed; they only aim the proposal (which
    /// stays a function of the past).
    fn replay(&mut self, seed: u64, cases: u64) {
        let mut buf = LhsBuffer::default();
        let chunk = CHUNK as u64;
        let (scenario, exceeds, dists) = (self.scenario, self.exceeds, &self.dists);
        let (points, near) = (&mut self.points, &mut self.near);
        // The nearest non-exceeding cases: at most 2·ELITE_POINTS held, cut back to the
        // ELITE_POINTS nearest whenever full.
        let mut candidates: Vec<(f64, Point)> = Vec::with_capacity(2 * ELITE_POINTS);
        // The margin a candidate must beat: the last kept one's after a cut.
        let mut floor = f64::NEG_INFINITY;
        let by_margin = |c: &mut Vec<(f64, Point)>, floor: &mut f64| {
            c.sort_by(|a, b| b.0.total_cmp(&a.0));
            c.truncate(ELITE_POINTS);
            if c.len() == ELITE_POINTS {
                *floor = c[ELITE_POINTS - 1].0;
            }
        };
        for k in 0..cases.div_ceil(chunk) {
            let len = (cases - k * chunk).min(chunk) as usize;
            plain_margins(scenario, exceeds, seed, k, len, &mut buf, |b, i, m| {
                if m > 0.0 {
                    if points.len() < MAX_FIT_POINTS {
                        points.push(Point::plain(dists, b, i));
                    }
                } else if m > floor {
                    candidates.push((m, Point::plain(dists, b, i)));
                    if candidates.len() == 2 * ELITE_POINTS {
                        by_margin(&mut candidates, &mut floor);
                    }
                }
            });
        }
        by_margin(&mut candidates, &mut floor);
        let wanted = ELITE_POINTS.saturating_sub(points.len());
        near.extend(candidates.into_iter().take(wanted).map(|(_, p)| p));
    }

    /// Keep at most [`MAX_FIT_POINTS`] points: when over, [`resample`] them to half
    /// that many.
    fn thin_points(&mut self) {
        if self.points.len() > MAX_FIT_POINTS {
            self.points = resample(&self.points, MAX_FIT_POINTS / 2);
        }
    }

    /// `n` plain cases on the pilot stream, each unit pushed as a segment of its own
    /// in unit order (a look after each); with `stop`, the units after the one that
    /// decided are not counted (their cases were drawn on the other cores only).
    fn plain_wave(&mut self, n: u64, stop: bool) {
        let first = self.pilot_units;
        let (scenario, exceeds, dists) = (self.scenario, self.exceeds, &self.dists);
        let seed = self.pilot_seed;
        let (units, outs) = run_units(n, |w, k, len| {
            plain_chunk(scenario, exceeds, dists, seed, first + k, len, w)
        });
        self.pilot_units += units;
        for out in outs {
            let seg = Segment {
                cases: out.cases,
                exceeded: out.exceeded,
            };
            self.points.extend(out.points);
            self.pilot.cases += seg.cases;
            self.pilot.exceeded += seg.exceeded;
            self.last = self.test.push_plain(seg);
            if stop && self.last != Decision::Continue {
                break;
            }
        }
        self.thin_points();
    }

    /// `n` cases drawn from `prop`, each unit pushed as a bounded group of its own in
    /// unit order (a look after each); with `stop`, the units after the one that
    /// decided are not counted.
    fn weighted_wave(&mut self, prop: &Mixture, n: u64, stop: bool) {
        let first = self.is_units;
        let (scenario, exceeds, dists) = (self.scenario, self.exceeds, &self.dists);
        let seed = self.is_seed;
        let (units, outs) = run_units(n, |w, k, len| {
            weighted_chunk(scenario, exceeds, dists, prop, seed, first + k, len, w)
        });
        self.is_units += units;
        for out in outs {
            let group = Bounded {
                bound: prop.bound(),
                zeros: out.cases - out.exceeded,
                values: out.weights.iter().map(|&w| (w, 1)).collect(),
            };
            self.points.extend(out.points);
            let cases = group.cases();
            if cases > 1 {
                let mean = group.sum() / cases as f64;
                let var =
                    (group.sum_sq() - cases as f64 * mean * mean).max(0.0) / (cases - 1) as f64;
                self.var_sum += cases as f64 * var;
            }
            // The proposal's weights are finite, positive and at most its bound, and the
            // bound is above 1 > m: the push cannot be refused.
            if let Ok(d) = self.test.push_bounded(group) {
                self.last = d;
            }
            if stop && self.last != Decision::Continue {
                break;
            }
        }
        self.thin_points();
    }

    fn drivers(&self) -> Vec<Var> {
        self.mixture
            .as_ref()
            .map(Mixture::drivers)
            .unwrap_or_default()
    }

    fn decision(&self) -> TailDecision {
        let weighted = self.test.bounded_cases();
        TailDecision {
            decision: self.test.decision(),
            cases: self.test.cases(),
            estimate: self.current_estimate(),
            bounds: [self.test.lower_bound(), self.test.upper_bound()],
            method: if weighted > 0 {
                "defensive importance sampling"
            } else {
                "plain"
            },
            drivers: self.drivers(),
            weighted_cases: weighted,
        }
    }

    fn estimate(&self) -> TailEstimate {
        let weighted = self.test.bounded_cases();
        let (estimate, std_error) = if weighted > 0 {
            let n = weighted as f64;
            (
                self.test.bounded_estimate(),
                (self.var_sum / (n * n)).sqrt(),
            )
        } else {
            let p = self.test.estimate();
            let n = self.test.cases().max(1) as f64;
            (p, (p * (1.0 - p) / n).sqrt())
        };
        TailEstimate {
            estimate,
            std_error,
            cases: self.test.cases(),
            weighted_cases: weighted,
            drivers: self.drivers(),
        }
    }
}

/// `n` cases in units of [`UNIT`], unit `k` (from 0) run by `f(work, k, len)` on
/// any thread of the pool; the outputs in unit order, whatever the thread count.
fn run_units(n: u64, f: impl Fn(&mut Work, u64, usize) -> ChunkOut + Sync) -> (u64, Vec<ChunkOut>) {
    let units = n.div_ceil(UNIT as u64);
    let outs = (0..units as usize)
        .into_par_iter()
        .with_max_len(1)
        .map_init(Work::new, |w, k| {
            let k = k as u64;
            let len = (n - k * UNIT as u64).min(UNIT as u64) as usize;
            f(w, k, len)
        })
        .collect();
    (units, outs)
}

/// The `len` cases of chunk `chunk` of the plain run seeded `seed`, drawn as the
/// engine draws them ([`for_each_batch`], random sampling): `on(batch, i, margin)` for
/// each.
fn plain_margins<E: Exceeds>(
    scenario: &Scenario,
    exceeds: &E,
    seed: u64,
    chunk: u64,
    len: usize,
    buf: &mut LhsBuffer,
    mut on: impl FnMut(&SampleBatch, usize, f64),
) {
    let mut margins = [0.0; BATCH];
    for_each_batch(scenario, Design::Random, seed, chunk, len, buf, |b| {
        exceeds.margins(scenario, b, &mut margins);
        for (i, &m) in margins.iter().enumerate().take(b.len()) {
            on(b, i, m);
        }
    });
}

/// One chunk of plain cases: counts, and the exceedances as points (ω = 1).
#[allow(clippy::too_many_arguments)]
fn plain_chunk<E: Exceeds>(
    scenario: &Scenario,
    exceeds: &E,
    dists: &[Dist; N_VARS],
    seed: u64,
    chunk: u64,
    len: usize,
    w: &mut Work,
) -> ChunkOut {
    let mut out = ChunkOut::new(len);
    plain_margins(
        scenario,
        exceeds,
        seed,
        chunk,
        len,
        &mut w.lhs,
        |b, i, m| {
            if m > 0.0 {
                out.exceeded += 1;
                if out.points.len() < POINTS_PER_CHUNK {
                    out.points.push(Point::plain(dists, b, i));
                }
            }
        },
    );
    out.finish()
}

/// One chunk of cases from `prop`: cases, the weights of the exceedances, and points.
#[allow(clippy::too_many_arguments)]
fn weighted_chunk<E: Exceeds>(
    scenario: &Scenario,
    exceeds: &E,
    dists: &[Dist; N_VARS],
    prop: &Mixture,
    seed: u64,
    chunk: u64,
    len: usize,
    w: &mut Work,
) -> ChunkOut {
    let mut rng: Streams = chunk_rng(seed, chunk);
    let mut out = ChunkOut::new(len);
    let live: [bool; N_VARS] = std::array::from_fn(|j| dists[j].sd() > 0.0);
    let mut margins = [0.0; BATCH];
    let mut start = 0;
    while start < len {
        let n = (len - start).min(BATCH);
        // Normal scores from f, column by column (constants at 0).
        for (j, col) in w.z.iter_mut().enumerate() {
            if live[j] {
                rng.fill_normal(&mut col[..n], 0.0, 1.0);
            } else {
                col[..n].fill(0.0);
            }
        }
        // Each case's component, its shift, and its likelihood ratio.
        for i in 0..n {
            let mut z: [f64; N_VARS] = std::array::from_fn(|j| w.z[j][i]);
            if let Some(k) = prop.component(rng.uniform()) {
                prop.components[k].draw(&mut z);
                for (col, x) in w.z.iter_mut().zip(&z) {
                    col[i] = *x;
                }
            }
            w.weight[i] = prop.ratio(&z);
        }
        let b = &mut *w.batch;
        for (j, col) in b.columns.iter_mut().enumerate() {
            if live[j] {
                for (x, &z) in col[..n].iter_mut().zip(&w.z[j][..n]) {
                    *x = from_z(&dists[j], z);
                }
            } else {
                fill_column(Var::ALL[j], &dists[j], &mut rng, &mut col[..n]);
            }
        }
        b.len = n;
        exceeds.margins(scenario, b, &mut margins);
        for (i, &m) in margins.iter().enumerate().take(n) {
            if m > 0.0 {
                out.exceeded += 1;
                // Rounded at random onto the test's grid (mean kept exactly).
                out.weights
                    .push(round_to_grid(prop.bound(), w.weight[i], rng.uniform()));
                if out.points.len() < POINTS_PER_CHUNK {
                    out.points.push(Point {
                        z: std::array::from_fn(|j| w.z[j][i]),
                        w: w.weight[i],
                    });
                }
            }
        }
        start += n;
    }
    out.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Dataset;
    use crate::model::descent::SlopeForm;
    use crate::montecarlo::engine::{simulate, thread_pool, RunPlan};
    use crate::verdict::validate::{row_scenario, row_seed};

    /// A toy tail with a closed form and two separate regions: the sum of two
    /// standardised normals (slope and swing) above `t`, or the load in the lightest
    /// `u0` of its range. P = Φ̄(t/√2) + u0 − Φ̄(t/√2)·u0.
    struct Toy {
        a: (usize, f64, f64),
        b: (usize, f64, f64),
        mass: (usize, Dist),
        t: f64,
        u0: f64,
    }

    impl Toy {
        fn new(s: &Scenario) -> Toy {
            let z = |v: Var| (v.index(), s.dist(v).mean(), s.dist(v).sd());
            Toy {
                a: z(Var::Slope),
                b: z(Var::Swing),
                mass: (Var::Mass.index(), s.dist(Var::Mass)),
                t: 3.4,
                u0: 0.002,
            }
        }

        fn p(&self) -> f64 {
            let pa = 0.5 * erfc(self.t / 2.0);
            pa + self.u0 - pa * self.u0
        }
    }

    impl Exceeds for Toy {
        fn margins(&self, _: &Scenario, batch: &SampleBatch, out: &mut [f64; BATCH]) {
            for (i, o) in out.iter_mut().enumerate().take(batch.len()) {
                let za = (batch.columns[self.a.0][i] - self.a.1) / self.a.2;
                let zb = (batch.columns[self.b.0][i] - self.b.1) / self.b.2;
                let u = cdf(&self.mass.1, batch.columns[self.mass.0][i]);
                // Above 0 exactly when za + zb > t or u < u0.
                *o = (za + zb - self.t).max(self.u0 - u);
            }
        }
    }

    fn base() -> Scenario {
        Dataset::embedded().expect("embedded data").scenario
    }

    fn mean_sd(x: &[f64]) -> (f64, f64) {
        let n = x.len() as f64;
        let m = x.iter().sum::<f64>() / n;
        let v = x.iter().map(|a| (a - m) * (a - m)).sum::<f64>() / (n - 1.0);
        (m, v.sqrt())
    }

    #[test]
    fn the_estimate_is_unbiased_on_a_toy_with_a_closed_form() {
        let s = base();
        let toy = Toy::new(&s);
        let p = toy.p();
        let n = 30_000;
        let runs: Vec<TailEstimate> = (0..100)
            .map(|seed| estimate_with(&s, &toy, seed, 0.01, n).unwrap())
            .collect();
        let est: Vec<f64> = runs.iter().map(|r| r.estimate).collect();
        let (m, sd) = mean_sd(&est);
        let se = sd / (est.len() as f64).sqrt();
        let plain_sd = (p * (1.0 - p) / n as f64).sqrt();
        let reported = runs.iter().map(|r| r.std_error).sum::<f64>() / runs.len() as f64;
        eprintln!(
            "toy p = {p:.6}: mean estimate {m:.6} ± {se:.6}; sd {sd:.2e} (reported {reported:.2e}) vs plain {plain_sd:.2e}; drivers {:?}",
            runs[0].drivers
        );
        assert!((m - p).abs() <= 4.0 * se, "{m} vs {p} ± {se}");
        // The variance estimate is honest, and the variance is well below plain's.
        assert!(
            reported > 0.7 * sd && reported < 1.4 * sd,
            "{reported} vs {sd}"
        );
        // At equal cases (the pilot's included) the estimate is more precise than plain.
        assert!(sd < plain_sd, "{sd} vs plain {plain_sd}");
    }

    #[test]
    fn the_bounds_cover_the_toys_value_at_the_stated_rate() {
        // With the limit at the true value the test runs to its cap: each
        // anytime-valid bound misses p in at most α of the runs (plus error), and
        // PASS (a wrong decision here) is as rare.
        let s = base();
        let toy = Toy::new(&s);
        let p = toy.p();
        let runs = 300;
        let (mut lo, mut hi, mut pass) = (0, 0, 0);
        for seed in 0..runs {
            let plain = Segment {
                cases: 0,
                exceeded: 0,
            };
            let d = decide_with(&s, &toy, 1000 + seed, p, 0.025, plain, 40_000).unwrap();
            lo += u64::from(d.bounds[0] > p);
            hi += u64::from(d.bounds[1] < p);
            pass += u64::from(d.decision == Decision::Pass);
        }
        let tol = 0.025 + 3.0 * (0.025f64 * 0.975 / runs as f64).sqrt();
        let r = |k: u64| k as f64 / runs as f64;
        eprintln!(
            "toy at its limit: lower bound above p {:.3}, upper below {:.3}, PASS {:.3}",
            r(lo),
            r(hi),
            r(pass)
        );
        assert!(r(lo) <= tol && r(hi) <= tol && r(pass) <= tol);
    }

    /// A row of the embedded chart whose exceedance at 233 K is near the 1 % limit.
    fn near_row() -> (Scenario, Conditions, u64) {
        let data = Dataset::embedded().expect("embedded data");
        let tables = crate::solver::solve(&data.catalogue, 900.0).expect("solves");
        let env = &data.catalogue.system().environment;
        let row = &tables.rigging_rows[NEAR_ROW];
        let s = row_scenario(&data.scenario, row, env);
        let cond = Conditions::new(NEAR_K, &s.temperature_model, SlopeForm::Corrected);
        (s, cond, row_seed(1, row, NEAR_K))
    }

    /// [`decide_tail`] of the default criterion (P(Vi > 3.5 m/s) ≤ 1 %, α = 2.5 %) after
    /// the plain first look `plain` of random sampling.
    fn decide_near(
        s: &Scenario,
        cond: &Conditions,
        seed: u64,
        plain: Segment,
        max_cases: u64,
    ) -> Result<TailDecision, TailError> {
        decide_tail(
            s,
            cond,
            seed,
            3.5,
            0.01,
            0.025,
            plain,
            Design::Random,
            max_cases,
        )
    }

    const NEAR_ROW: usize = 53;
    const NEAR_K: f64 = 233.0;

    #[test]
    fn the_estimate_equals_plain_monte_carlo_on_a_row_near_the_limit() {
        let (s, cond, seed) = near_row();
        let n_plain = 1_000_000;
        let plain = simulate(
            &s,
            &cond,
            &RunPlan::new(n_plain, seed, Design::Random),
            &[3.5],
        );
        let p = plain.above[0] as f64 / n_plain as f64;
        let plain_se = (p * (1.0 - p) / n_plain as f64).sqrt();
        assert!(
            (0.005..=0.02).contains(&p),
            "the row is near the limit: {p}"
        );
        let n = 30_000;
        let est: Vec<TailEstimate> = (0..24)
            .map(|k| estimate_tail(&s, &cond, seed ^ (k + 1), 3.5, 0.01, n).unwrap())
            .collect();
        let e: Vec<f64> = est.iter().map(|r| r.estimate).collect();
        let (m, sd) = mean_sd(&e);
        let se = sd / (e.len() as f64).sqrt();
        let one_plain = (p * (1.0 - p) / n as f64).sqrt();
        eprintln!(
            "row {NEAR_ROW} at {NEAR_K} K: plain {p:.5} ± {plain_se:.5}; tail mean {m:.5} ± {se:.5}, sd of one {sd:.2e} vs plain {one_plain:.2e}; drivers {:?}",
            est[0].drivers
        );
        assert!(
            (m - p).abs() <= 4.0 * (se * se + plain_se * plain_se).sqrt(),
            "{m} vs {p}"
        );
    }

    #[test]
    fn the_decision_does_not_depend_on_the_thread_count() {
        let (s, cond, seed) = near_row();
        let plain = Segment {
            cases: 8192,
            exceeded: 80,
        };
        let run = || decide_near(&s, &cond, seed, plain, 200_000).unwrap();
        let one = thread_pool(Some(1)).unwrap().install(run);
        let three = thread_pool(Some(3)).unwrap().install(run);
        eprintln!("{one:?}");
        assert_eq!(one, three);
        assert!(one.cases > plain.cases);
        let est = || estimate_tail(&s, &cond, seed, 3.5, 0.01, 50_000).unwrap();
        let one = thread_pool(Some(1)).unwrap().install(est);
        let three = thread_pool(Some(3)).unwrap().install(est);
        assert_eq!(one, three);
    }

    #[test]
    fn a_rig_outside_the_data_ranges_is_taken() {
        // A design may hold a rig the data files would not admit (a delay of 0 s):
        // the estimator takes whatever the sampler can draw, as the engine does, and
        // refuses only distributions it cannot (a negative sd).
        let (mut s, cond, seed) = near_row();
        s.set_dist(
            Var::Delay,
            Dist::Normal {
                mean: 0.0,
                sd: 0.008,
            },
        );
        assert!(s.check().is_err(), "outside the data's range");
        let plain = Segment {
            cases: 0,
            exceeded: 0,
        };
        let decide = |s: &Scenario| decide_near(s, &cond, seed, plain, 8192);
        let d = decide(&s);
        assert!(d.is_ok(), "{d:?}");
        s.set_dist(
            Var::Delay,
            Dist::Normal {
                mean: 0.1,
                sd: -1.0,
            },
        );
        let d = decide(&s);
        assert!(matches!(d, Err(TailError::Scenario(_))), "{d:?}");
    }

    #[test]
    fn bad_parameters_are_refused() {
        let (s, cond, seed) = near_row();
        let plain = Segment {
            cases: 0,
            exceeded: 0,
        };
        let d = |lim: f64, m: f64, a: f64| {
            decide_tail(&s, &cond, seed, lim, m, a, plain, Design::Random, 1000)
        };
        assert!(d(f64::NAN, 0.01, 0.025).is_err());
        assert!(d(3.5, 0.0, 0.025).is_err());
        assert!(d(3.5, 1.5, 0.025).is_err());
        assert!(d(3.5, 0.01, 0.0).is_err());
        assert!(d(3.5, 0.01, f64::NAN).is_err());
        assert!(estimate_tail(&s, &cond, seed, f64::INFINITY, 0.01, 100).is_err());
    }

    #[test]
    fn the_proposal_is_a_distribution_with_bounded_weights() {
        // Two shifts; cases drawn from q as the weighted waves draw them: the weights
        // average 1 (E_q[w] = 1), never exceed 1/(1 − β), and reweight an event of f
        // to its probability (here z_0 > 2, P = Φ̄(2)).
        let mut a = [0.0; N_VARS];
        a[0] = 2.5;
        let mut b = [0.0; N_VARS];
        b[1] = -2.0;
        b[2] = 1.0;
        for beta in [BETA_PASS, BETA_FAIL] {
            let clusters = [
                Cluster {
                    centre: a,
                    mass: 3.0,
                    spread: 0.5,
                },
                Cluster {
                    centre: b,
                    mass: 1.0,
                    spread: 0.8,
                },
            ];
            let m = Mixture::new(beta, &clusters, true);
            let mut rng = chunk_rng(5, 0);
            let n = 400_000;
            let (mut sum, mut sum_sq, mut event) = (0.0, 0.0, 0.0);
            for _ in 0..n {
                let mut z: [f64; N_VARS] = std::array::from_fn(|_| rng.normal());
                if let Some(k) = m.component(rng.uniform()) {
                    m.components[k].draw(&mut z);
                }
                let w = m.ratio(&z);
                assert!(w > 0.0 && w <= m.bound(), "{w}");
                sum += w;
                sum_sq += w * w;
                if z[0] > 2.0 {
                    event += w;
                }
            }
            let nf = n as f64;
            let se = ((sum_sq / nf - (sum / nf).powi(2)) / nf).sqrt();
            assert!((sum / nf - 1.0).abs() < 4.0 * se, "{} ± {se}", sum / nf);
            let p = 0.5 * erfc(2.0 / std::f64::consts::SQRT_2);
            assert!(
                (event / nf - p).abs() < 4.0 * se.max(1e-4),
                "{} vs {p}",
                event / nf
            );
            assert_eq!(m.bound(), 1.0 / (1.0 - beta));
        }
    }

    #[test]
    fn the_replayed_first_look_finds_the_callers_exceedances() {
        // The replay draws exactly the engine's cases of the row's stream: as many
        // exceedances as the engine counted (all kept, below the fit's cap).
        let (s, cond, seed) = near_row();
        let n = 4096;
        let plain = simulate(&s, &cond, &RunPlan::new(n, seed, Design::Random), &[3.5]);
        let model = Model {
            cond: &cond,
            limit_mps: 3.5,
        };
        let test = BoundedSequential::new(0.01, 0.025).unwrap();
        let mut run = Run::new(&s, &model, seed, test);
        run.replay(seed, n);
        assert!(plain.above[0] > 0);
        assert_eq!(run.points.len() as u64, plain.above[0]);
        // Fewer than ELITE_POINTS exceedances: the nearest cases make up the number.
        assert!(run.points.len() < ELITE_POINTS);
        assert_eq!(run.points.len() + run.near.len(), ELITE_POINTS);
    }

    #[test]
    fn resampling_keeps_the_weights_total_and_each_points_share() {
        // 300 points, weights spanning three decades: 100 drawn keep Σω exactly, and
        // a point of weight ω is drawn ω/(Σω/100) times, rounded one way or the other.
        let points: Vec<Point> = (0..300)
            .map(|i| {
                let mut z = [0.0; N_VARS];
                z[0] = i as f64;
                Point {
                    z,
                    w: 10f64.powf((i % 7) as f64 / 2.0),
                }
            })
            .collect();
        let total: f64 = points.iter().map(|p| p.w).sum();
        let out = resample(&points, 100);
        assert_eq!(out.len(), 100);
        let kept: f64 = out.iter().map(|p| p.w).sum();
        assert!((kept - total).abs() <= 1e-9 * total, "{kept} vs {total}");
        let step = total / 100.0;
        for p in &points {
            let drawn = out.iter().filter(|o| o.z[0] == p.z[0]).count() as f64;
            assert!(
                (drawn - p.w / step).abs() < 1.0 + 1e-9,
                "{drawn} vs {}",
                p.w / step
            );
        }
        // Repeated thinning keeps the total: no point's weight grows without bound.
        let mut again = out.clone();
        for _ in 0..20 {
            again.extend_from_slice(&out);
            again = resample(&again, 100);
        }
        let max = again.iter().map(|p| p.w).fold(0.0, f64::max);
        assert!(max <= 21.0 * step * 1.000_001, "{max} vs {}", 21.0 * step);
    }

    #[test]
    fn shrinking_zeroes_the_coordinates_within_their_noise() {
        // 40 points at 3 along variable 0 with noise ±1 in variable 1 (mean about
        // 0.1, its standard error 0.16): variable 1's shift goes to 0, variable 0's
        // stays (its noise is 0).
        let points: Vec<Point> = (0..40)
            .map(|i| {
                let mut z = [0.0; N_VARS];
                z[0] = 3.0;
                z[1] = if i % 2 == 0 { 1.0 } else { -0.8 };
                Point { z, w: 1.0 }
            })
            .collect();
        let all: Vec<&Point> = points.iter().collect();
        let c = cluster(&all, 1);
        assert_eq!(c.len(), 1);
        assert_eq!(c[0].centre[1], 0.0, "{c:?}");
        assert!((c[0].centre[0] - 3.0).abs() < 1e-12, "{c:?}");
    }

    #[test]
    fn clustering_finds_two_separate_tails() {
        // Points in two clumps, at +3 and −3 along variable 4: two components, one at
        // each, their masses as the clumps'.
        let pt = |x: f64, y: f64| {
            let mut z = [0.0; N_VARS];
            z[4] = x;
            z[5] = y;
            Point { z, w: 1.0 }
        };
        let mut points = Vec::new();
        for i in 0..60 {
            let d = (i % 5) as f64 * 0.1;
            points.push(pt(3.0 + d, d));
            if i % 2 == 0 {
                points.push(pt(-3.0 - d, -d));
            }
        }
        let all: Vec<&Point> = points.iter().collect();
        let mut c = cluster(&all, 2);
        c.sort_by(|a, b| a.centre[4].total_cmp(&b.centre[4]));
        assert_eq!(c.len(), 2);
        assert!(
            (c[0].centre[4] + 3.2).abs() < 0.05 && (c[1].centre[4] - 3.2).abs() < 0.05,
            "{c:?}"
        );
        assert_eq!((c[0].mass, c[1].mass), (30.0, 60.0));
        // Along its centre's direction u ≈ (0.998, 0.062) in variables 4 and 5 a clump
        // spreads by d·(u_4 + u_5): sd √0.02·1.06 = 0.15. The other variables'
        // coordinates are all 0, so shrinking leaves them 0.
        assert!((c[1].spread - 0.15).abs() < 0.01, "{c:?}");
        assert!(c.iter().all(|k| k.centre[0] == 0.0));
        let m = fit(&points, BETA_PASS).expect("enough points");
        assert_eq!(m.components.len(), 2, "two tails want two components");
    }
}
