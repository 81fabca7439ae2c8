//! Fewer cases for the tail: defensive importance sampling of the exceedance
//! P(Vi > limit) of one row at one temperature, decided by the bounded betting test of
//! [`crate::decide::BoundedSequential`].
//!
//! **Method.** Every variable is read through its normal score z (its draw for a
//! normal variable, Φ⁻¹ of its distribution function for a uniform one), so a case is
//! a standard normal vector z under the row's scenario f. A plain pilot (cases of the
//! same test) finds the exceedances. The cases are cut into [`CELLS`] cells of equal
//! probability P_c = 1/64 in one of two ways, whichever holds the pilot's exceedances
//! most tightly (smallest leave-one-out second moment of the weights): a grid of the
//! one, two or three variables that drive the tail (64 bins, 8 × 8 or 4 × 4 × 4, a
//! two-sided variable gets cells at both ends), or the score s = â·z along the tail
//! direction â (the exceedances' mean normal score, made a unit vector; s is standard
//! normal under f and given s the rest of z is N(0, I − ââᵀ)). The cell is drawn from
//! the defensive mixture
//!
//! q_c = (1 − β)·P_c + β·g_c,
//!
//! then the grid's variables uniformly inside it through [`Dist::quantile`] and the
//! rest from f — or s inside it through the normal quantile and the rest of z from f (a
//! normal vector with its component along â replaced). g_c is proportional to the estimated exceedance mass of the cell (pilot
//! counts plus weighted exceedances of the earlier waves, plus a small pseudo-count in
//! every cell). Each case gives Y = w_c·1{Vi > limit} with the likelihood ratio
//! w_c = P_c/q_c ≤ 1/(1 − β), the same for every case of a cell.
//! A second region of the tail (the other end of the row's mass range, the other
//! motor extreme) keeps its cases through the defensive share; where the plain pilot
//! finds it in cells of its own, g aims there too.
//!
//! **Why the test stays valid.** E_q[Y] = Σ_c q_c·(P_c/q_c)·P(exceed | c) = p exactly,
//! whatever g is; the proposal of a wave is computed from earlier waves only, so each
//! case's conditional mean given the past is p, and Y lies in [0, B] with B = max w_c,
//! known before the wave is drawn. That is all [`BoundedSequential`] needs: its
//! capital is a non-negative supermartingale under H0 and Ville's inequality bounds
//! the error rate of PASS (and of FAIL) by α at any number of looks. The pilot's plain
//! cases and the caller's plain first look are observations of the same test.
//!
//! **Why it needs fewer cases.** Near the limit a plain case carries little
//! information: the Bernoulli variance p(1 − p) against a margin |p − m|. A weighted
//! case has second moment Σ_c P_c·P(A∩c)/q_c, about p times the weight in the cells
//! that exceed — a small fraction of p when the exceedances sit in few cells. β
//! trades that against the bound B, which caps the PASS stake at 1/(B − m): β = 0.5
//! (B ≤ 2) while the estimate is below the limit, 0.7 (B ≤ 3.3) above it, where only the
//! FAIL bet matters and its stake does not depend on B.
//!
//! **Reproducibility.** The pilot and the weighted cases draw from streams of their
//! own (domains mixed into the row's seed, so never the numbers of the caller's plain
//! cases), chunk by chunk as the engine does ([`run_chunks`]); a chunk returns integer
//! counts and the pilot's exceedance points, folded in chunk order. The result depends
//! on the inputs only, never on the thread count. Nothing is allocated per case.

use statrs::function::erf::erfc;

use crate::decide::{Bounded, BoundedError, BoundedSequential, Decision, Segment};
use crate::descent::{land_batch, Conditions, LandingBatch, BATCH};
use crate::engine::{run_chunks, RunPlan, CHUNK};
use crate::rng::{mix64, Streams};
use crate::sampling::{chunk_rng, Design, Dist, SampleBatch, Scenario, Var, N_VARS};

/// Cells of the tail direction's score.
pub const CELLS: usize = 64;

/// Defensive share β of the proposal while the estimate is at or below the limit.
pub const BETA_PASS: f64 = 0.5;
/// Defensive share β while the estimate is above the limit (only the FAIL bet, whose
/// stake does not depend on the bound, can then win).
pub const BETA_FAIL: f64 = 0.7;

/// Pseudo-count of exceedance mass added to every cell of g (in cases).
const KAPPA: f64 = 0.25;

/// Pilot exceedances wanted before the proposal is built.
const PILOT_POINTS: usize = 100;

/// Fewest pilot exceedances the proposal is built on (fewer: the row stays plain).
const MIN_POINTS: usize = 8;

/// Most pilot cases (in chunks) spent looking for exceedances.
const MAX_PILOT_CHUNKS: u64 = 16;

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
    max_cases: u64,
) -> Result<TailDecision, TailError> {
    if !limit_mps.is_finite() {
        return Err(TailError::Limit(limit_mps));
    }
    scenario.check().map_err(TailError::Scenario)?;
    let model = Model { cond, limit_mps };
    let test = BoundedSequential::new(max_fraction, alpha)?;
    let mut run = Run::new(scenario, &model, seed, test);
    run.test.push_plain(plain);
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
    scenario.check().map_err(TailError::Scenario)?;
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
    run.test.push_plain(plain);
    run.go(max_cases, true);
    Ok(run.decision())
}

/// Which samples of a batch exceed: the model's landings, or a toy rule.
pub(crate) trait Exceeds: Sync {
    /// Set `out[i]` for every sample `i` of `batch`.
    fn exceeds(&self, scenario: &Scenario, batch: &SampleBatch, out: &mut [bool; BATCH]);
}

/// The model: Vi above the limit (a landing with no finite Vi counts as exceeding, so
/// it can never help a PASS).
struct Model<'a> {
    cond: &'a Conditions,
    limit_mps: f64,
}

impl Exceeds for Model<'_> {
    fn exceeds(&self, scenario: &Scenario, batch: &SampleBatch, out: &mut [bool; BATCH]) {
        let mut landed = LandingBatch::default();
        land_batch(&batch.cases(scenario), self.cond, &mut landed);
        for (i, o) in out.iter_mut().enumerate().take(batch.len) {
            // A landing without a finite velocity counts as exceeding (conservative).
            let vi = landed.get(i).vi;
            *o = vi > self.limit_mps || vi.is_nan();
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

/// The direction of the tail in normal scores: a unit vector â, and the cells of the
/// score s = â·z (standard normal under f), [`CELLS`] of equal probability.
#[derive(Debug, Clone, PartialEq)]
struct Direction {
    a: [f64; N_VARS],
}

impl Direction {
    /// The mean normal score of the exceedances, made a unit vector (None when they
    /// have no common direction at all).
    fn of(points: &[[f64; N_VARS]]) -> Option<Direction> {
        let mut a = [0.0; N_VARS];
        for z in points {
            for (s, x) in a.iter_mut().zip(z) {
                *s += x;
            }
        }
        let norm = a.iter().map(|x| x * x).sum::<f64>().sqrt();
        if !(norm.is_finite() && norm > 0.0) {
            return None;
        }
        Some(Direction {
            a: a.map(|x| x / norm),
        })
    }

    /// The cell of a point given by its normal scores.
    fn cell(&self, z: &[f64; N_VARS]) -> usize {
        let s: f64 = self.a.iter().zip(z).map(|(a, z)| a * z).sum();
        ((phi(s) * CELLS as f64) as usize).min(CELLS - 1)
    }

    /// The variables with the largest components, largest first (up to three with at
    /// least a third of the length).
    fn drivers(&self) -> Vec<Var> {
        let mut idx: Vec<usize> = (0..N_VARS).collect();
        idx.sort_by(|&i, &j| self.a[j].abs().total_cmp(&self.a[i].abs()));
        idx.into_iter()
            .take(3)
            .filter(|&i| self.a[i].abs() >= 1.0 / 3.0)
            .map(|i| Var::ALL[i])
            .collect()
    }
}

/// How the cases are cut into [`CELLS`] cells of equal probability: a grid of one to
/// three variables (64 bins, 8 × 8 or 4 × 4 × 4, each variable by its distribution
/// function), or the score along the tail direction.
#[derive(Debug, Clone, PartialEq)]
enum Shape {
    Grid { vars: Vec<usize>, bins: usize },
    Direction(Direction),
}

impl Shape {
    fn grid(vars: Vec<usize>) -> Shape {
        let bins = match vars.len() {
            1 => 64,
            2 => 8,
            _ => 4,
        };
        Shape::Grid { vars, bins }
    }

    /// The cell of a point given by its normal scores.
    fn cell(&self, z: &[f64; N_VARS]) -> usize {
        match self {
            Shape::Grid { vars, bins } => {
                let mut c = 0;
                for &v in vars.iter().rev() {
                    let digit = ((phi(z[v]) * *bins as f64) as usize).min(bins - 1);
                    c = c * bins + digit;
                }
                c
            }
            Shape::Direction(d) => d.cell(z),
        }
    }

    fn drivers(&self) -> Vec<Var> {
        match self {
            Shape::Grid { vars, .. } => vars.iter().map(|&j| Var::ALL[j]).collect(),
            Shape::Direction(d) => d.drivers(),
        }
    }
}

/// The leave-one-out score of `shape` on the exceedance points: the predicted second
/// moment of the weights over the exceedances, E_f[w | exceeds] (lower is better).
fn score(shape: &Shape, points: &[[f64; N_VARS]], beta: f64, cells: &mut Vec<usize>) -> f64 {
    let mut mass = [0.0; CELLS];
    cells.clear();
    cells.extend(points.iter().map(|z| shape.cell(z)));
    for &c in cells.iter() {
        mass[c] += 1.0;
    }
    let n = points.len() as f64;
    let total = n - 1.0 + KAPPA * CELLS as f64;
    let p_cell = 1.0 / CELLS as f64;
    cells
        .iter()
        .map(|&c| {
            let g = (mass[c] - 1.0 + KAPPA) / total;
            p_cell / ((1.0 - beta) * p_cell + beta * g)
        })
        .sum::<f64>()
        / n
}

/// The shape with the lowest score: every grid of one, two or three live variables,
/// and the tail direction.
fn choose_shape(dists: &[Dist; N_VARS], points: &[[f64; N_VARS]], beta: f64) -> Option<Shape> {
    let live: Vec<usize> = (0..N_VARS).filter(|&j| dists[j].sd() > 0.0).collect();
    let mut cells = Vec::with_capacity(points.len());
    let mut best: Option<(f64, Shape)> = None;
    let mut consider = |shape: Shape| {
        let s = score(&shape, points, beta, &mut cells);
        if best.as_ref().is_none_or(|(b, _)| s < *b) {
            best = Some((s, shape));
        }
    };
    if let Some(d) = Direction::of(points) {
        consider(Shape::Direction(d));
    }
    for (i, &a) in live.iter().enumerate() {
        consider(Shape::grid(vec![a]));
        for (j, &b) in live.iter().enumerate().skip(i + 1) {
            consider(Shape::grid(vec![a, b]));
            for &c in live.iter().skip(j + 1) {
                consider(Shape::grid(vec![a, b, c]));
            }
        }
    }
    best.map(|(_, s)| s)
}

/// The defensive mixture over the cells of a shape.
struct Proposal {
    shape: Shape,
    /// Cumulative cell probabilities, the last exactly 1.
    cum: [f64; CELLS],
    /// Likelihood ratio P_c/q_c of each cell.
    weight: [f64; CELLS],
    /// The largest weight: the bound of the wave's observations.
    bound: f64,
}

impl Proposal {
    /// From the exceedance mass of each cell (in cases) and the defensive share `beta`.
    fn new(shape: Shape, mass: &[f64; CELLS], beta: f64) -> Proposal {
        let total: f64 = mass.iter().sum::<f64>() + KAPPA * CELLS as f64;
        let p_cell = 1.0 / CELLS as f64;
        let q: [f64; CELLS] =
            std::array::from_fn(|c| (1.0 - beta) * p_cell + beta * (mass[c] + KAPPA) / total);
        let sum: f64 = q.iter().sum();
        let mut cum = [0.0; CELLS];
        let mut acc = 0.0;
        for (slot, &qc) in cum.iter_mut().zip(&q) {
            acc += qc / sum;
            *slot = acc;
        }
        cum[CELLS - 1] = 1.0;
        // The weights of the probabilities actually sampled (the cumulative steps).
        let mut weight = [0.0; CELLS];
        let mut prev = 0.0;
        for (w, &c) in weight.iter_mut().zip(&cum) {
            *w = p_cell / (c - prev);
            prev = c;
        }
        let bound = weight.iter().copied().fold(0.0, f64::max);
        Proposal {
            shape,
            cum,
            weight,
            bound,
        }
    }
}

/// What one chunk returns: cases, exceedances per cell, and (pilot) the exceedance
/// points.
struct ChunkOut {
    cases: u64,
    above: [u64; CELLS],
    points: Vec<[f64; N_VARS]>,
}

/// A worker's buffers.
struct Work {
    batch: Box<SampleBatch>,
    cells: [usize; BATCH],
}

impl Work {
    fn new() -> Work {
        Work {
            batch: Box::default(),
            cells: [0; BATCH],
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
    pilot_chunks: u64,
    is_chunks: u64,
    test: BoundedSequential,
    points: Vec<[f64; N_VARS]>,
    /// Pilot cases of this run (plain, the caller's excluded) and their exceedances.
    pilot: Segment,
    shape: Option<Shape>,
    mass: [f64; CELLS],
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
            pilot_chunks: 0,
            is_chunks: 0,
            test,
            points: Vec::new(),
            pilot: Segment {
                cases: 0,
                exceeded: 0,
            },
            shape: None,
            mass: [0.0; CELLS],
            var_sum: 0.0,
        }
    }

    /// Run until `max_cases` (all cases of the test) or, if `stop`, a decision.
    fn go(&mut self, max_cases: u64, stop: bool) {
        let done = |t: &BoundedSequential| stop && t.decision() != Decision::Continue;
        // The pilot: plain cases until enough exceedances are seen.
        while !done(&self.test)
            && self.test.cases() < max_cases
            && self.points.len() < PILOT_POINTS
            && self.pilot_chunks < MAX_PILOT_CHUNKS
        {
            let n = (max_cases - self.test.cases()).min(CHUNK as u64);
            self.plain_wave(n);
        }
        if self.points.len() >= MIN_POINTS {
            self.shape = choose_shape(&self.dists, &self.points, BETA_PASS);
        }
        let Some(shape) = self.shape.clone() else {
            // No tail seen to aim at: plain cases to the end.
            while !done(&self.test) && self.test.cases() < max_cases {
                let n = (max_cases - self.test.cases()).min(4 * CHUNK as u64);
                self.plain_wave(n);
            }
            return;
        };
        for z in &self.points {
            self.mass[shape.cell(z)] += 1.0;
        }
        while !done(&self.test) && self.test.cases() < max_cases {
            let chunks = (self.is_chunks / 4).max(1);
            let n = (max_cases - self.test.cases()).min(chunks * CHUNK as u64);
            let m = self.test.limit;
            let beta = if self.current_estimate() > m {
                BETA_FAIL
            } else {
                BETA_PASS
            };
            let prop = Proposal::new(shape.clone(), &self.mass, beta);
            self.weighted_wave(&prop, n);
        }
    }

    fn current_estimate(&self) -> f64 {
        if self.test.bounded_cases() > 0 {
            self.test.bounded_estimate()
        } else {
            self.test.estimate()
        }
    }

    /// `n` plain cases on the pilot stream, pushed as one segment.
    fn plain_wave(&mut self, n: u64) {
        let plan = RunPlan::new(n, self.pilot_seed, Design::Random);
        let first = self.pilot_chunks;
        let (scenario, exceeds, dists) = (self.scenario, self.exceeds, &self.dists);
        let seed = self.pilot_seed;
        let mut seg = Segment {
            cases: 0,
            exceeded: 0,
        };
        let points = &mut self.points;
        let mut chunks = 0;
        run_chunks(
            &plan,
            Work::new,
            |w, k, len| plain_chunk(scenario, exceeds, dists, seed, first + k, len, w),
            |out| {
                seg.cases += out.cases;
                seg.exceeded += out.above.iter().sum::<u64>();
                points.extend(out.points);
                chunks += 1;
            },
        );
        self.pilot_chunks += chunks;
        self.pilot.cases += seg.cases;
        self.pilot.exceeded += seg.exceeded;
        self.test.push_plain(seg);
    }

    /// `n` cases drawn from `prop`, pushed as one bounded group.
    fn weighted_wave(&mut self, prop: &Proposal, n: u64) {
        let plan = RunPlan::new(n, self.is_seed, Design::Random);
        let first = self.is_chunks;
        let (scenario, exceeds, dists) = (self.scenario, self.exceeds, &self.dists);
        let seed = self.is_seed;
        let mut cases = 0;
        let mut above = [0u64; CELLS];
        let mut chunks = 0;
        run_chunks(
            &plan,
            Work::new,
            |w, k, len| weighted_chunk(scenario, exceeds, dists, prop, seed, first + k, len, w),
            |out| {
                cases += out.cases;
                for (a, b) in above.iter_mut().zip(&out.above) {
                    *a += b;
                }
                chunks += 1;
            },
        );
        self.is_chunks += chunks;
        let exceeded: u64 = above.iter().sum();
        let group = Bounded {
            bound: prop.bound,
            zeros: cases - exceeded,
            values: (0..CELLS)
                .filter(|&c| above[c] > 0)
                .map(|c| (prop.weight[c], above[c]))
                .collect(),
        };
        if cases > 1 {
            let mean = group.sum() / cases as f64;
            let var = (group.sum_sq() - cases as f64 * mean * mean).max(0.0) / (cases - 1) as f64;
            self.var_sum += cases as f64 * var;
        }
        for ((m, &a), &w) in self
            .mass
            .iter_mut()
            .zip(above.iter())
            .zip(prop.weight.iter())
        {
            *m += a as f64 * w;
        }
        // The proposal's weights are finite, positive and at most its bound, and the
        // bound is above 1 > m: the push cannot be refused.
        let _ = self.test.push_bounded(group);
    }

    fn drivers(&self) -> Vec<Var> {
        self.shape.as_ref().map(Shape::drivers).unwrap_or_default()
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

/// One chunk of plain cases: counts, and each exceedance as a point of the unit cube.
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
    let mut rng = chunk_rng(seed, chunk);
    let mut out = ChunkOut {
        cases: len as u64,
        above: [0; CELLS],
        points: Vec::new(),
    };
    let mut flags = [false; BATCH];
    let mut start = 0;
    while start < len {
        let n = (len - start).min(BATCH);
        let b = &mut *w.batch;
        for (col, d) in b.columns.iter_mut().zip(dists) {
            d.fill(&mut rng, &mut col[..n]);
        }
        b.len = n;
        exceeds.exceeds(scenario, b, &mut flags);
        for (i, &f) in flags.iter().enumerate().take(n) {
            if f {
                out.above[0] += 1;
                out.points
                    .push(std::array::from_fn(|j| z_score(&dists[j], b.columns[j][i])));
            }
        }
        start += n;
    }
    out
}

/// One chunk of cases from `prop`: cases and exceedances per cell.
#[allow(clippy::too_many_arguments)]
fn weighted_chunk<E: Exceeds>(
    scenario: &Scenario,
    exceeds: &E,
    dists: &[Dist; N_VARS],
    prop: &Proposal,
    seed: u64,
    chunk: u64,
    len: usize,
    w: &mut Work,
) -> ChunkOut {
    let mut rng: Streams = chunk_rng(seed, chunk);
    let mut out = ChunkOut {
        cases: len as u64,
        above: [0; CELLS],
        points: Vec::new(),
    };
    let live: [bool; N_VARS] = std::array::from_fn(|j| dists[j].sd() > 0.0);
    let mut flags = [false; BATCH];
    let mut start = 0;
    while start < len {
        let n = (len - start).min(BATCH);
        let b = &mut *w.batch;
        match &prop.shape {
            Shape::Direction(d) => {
                let a = &d.a;
                // Normal scores ζ from f, then the component along â replaced by the
                // cell's.
                for (j, col) in b.columns.iter_mut().enumerate() {
                    if live[j] {
                        rng.fill_normal(&mut col[..n], 0.0, 1.0);
                    } else {
                        dists[j].fill(&mut rng, &mut col[..n]);
                    }
                }
                for i in 0..n {
                    let u = rng.uniform();
                    let cell = prop.cum.partition_point(|&c| c <= u).min(CELLS - 1);
                    w.cells[i] = cell;
                    let s = phi_inv((cell as f64 + rng.uniform()) / CELLS as f64);
                    let proj: f64 = (0..N_VARS).map(|j| a[j] * b.columns[j][i]).sum();
                    let shift = s - proj;
                    for j in 0..N_VARS {
                        if live[j] {
                            b.columns[j][i] = from_z(&dists[j], b.columns[j][i] + shift * a[j]);
                        }
                    }
                }
            }
            Shape::Grid { vars, bins } => {
                let mut driver = [false; N_VARS];
                for &v in vars {
                    driver[v] = true;
                }
                // The other variables from f, the grid's inside the drawn cell.
                for (j, (col, d)) in b.columns.iter_mut().zip(dists).enumerate() {
                    if !driver[j] {
                        d.fill(&mut rng, &mut col[..n]);
                    }
                }
                for i in 0..n {
                    let u = rng.uniform();
                    let cell = prop.cum.partition_point(|&c| c <= u).min(CELLS - 1);
                    w.cells[i] = cell;
                    let mut rest = cell;
                    for &v in vars {
                        let digit = (rest % bins) as f64;
                        rest /= bins;
                        let x = ((digit + rng.uniform()) / *bins as f64)
                            .clamp(f64::MIN_POSITIVE, BELOW_ONE);
                        b.columns[v][i] = dists[v].quantile(x);
                    }
                }
            }
        }
        b.len = n;
        exceeds.exceeds(scenario, b, &mut flags);
        for (i, &f) in flags.iter().enumerate().take(n) {
            out.above[w.cells[i]] += u64::from(f);
        }
        start += n;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Dataset;
    use crate::descent::SlopeForm;
    use crate::engine::{simulate, thread_pool};
    use crate::validate::{row_scenario, row_seed};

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
        fn exceeds(&self, _: &Scenario, batch: &SampleBatch, out: &mut [bool; BATCH]) {
            for (i, o) in out.iter_mut().enumerate().take(batch.len()) {
                let za = (batch.columns[self.a.0][i] - self.a.1) / self.a.2;
                let zb = (batch.columns[self.b.0][i] - self.b.1) / self.b.2;
                let u = cdf(&self.mass.1, batch.columns[self.mass.0][i]);
                *o = za + zb > self.t || u < self.u0;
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
        let run = || decide_tail(&s, &cond, seed, 3.5, 0.01, 0.025, plain, 200_000).unwrap();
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
    fn bad_parameters_are_refused() {
        let (s, cond, seed) = near_row();
        let plain = Segment {
            cases: 0,
            exceeded: 0,
        };
        let d = |lim: f64, m: f64, a: f64| decide_tail(&s, &cond, seed, lim, m, a, plain, 1000);
        assert!(d(f64::NAN, 0.01, 0.025).is_err());
        assert!(d(3.5, 0.0, 0.025).is_err());
        assert!(d(3.5, 1.5, 0.025).is_err());
        assert!(d(3.5, 0.01, 0.0).is_err());
        assert!(d(3.5, 0.01, f64::NAN).is_err());
        assert!(estimate_tail(&s, &cond, seed, f64::INFINITY, 0.01, 100).is_err());
    }

    #[test]
    fn the_proposal_is_a_distribution_with_bounded_weights() {
        let mut mass = [0.0; CELLS];
        mass[3] = 40.0;
        mass[60] = 10.0;
        for beta in [BETA_PASS, BETA_FAIL] {
            let p = Proposal::new(Shape::grid(vec![0, 1]), &mass, beta);
            // Σ q_c w_c = Σ P_c = 1, every weight at most 1/(1 − β), the bound the largest.
            let mut prev = 0.0;
            let mut total = 0.0;
            for c in 0..CELLS {
                total += (p.cum[c] - prev) * p.weight[c];
                prev = p.cum[c];
                assert!(p.weight[c] > 0.0 && p.weight[c] <= 1.0 / (1.0 - beta) + 1e-12);
            }
            assert!((total - 1.0).abs() < 1e-12, "{total}");
            assert_eq!(p.bound, p.weight.iter().copied().fold(0.0, f64::max));
            assert!(p.weight[3] < 0.2 && p.weight[60] < p.weight[0]);
        }
    }
}
