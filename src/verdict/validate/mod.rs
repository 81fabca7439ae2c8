//! Per-row validation: every rigging row simulated with its own rig at every
//! temperature of the envelope, judged against the acceptance criteria of the data by
//! the sequential test of [`crate::verdict::decide`]. The row's scenario, the looks and
//! what the error rate holds for: see docs/model.md §5 ("How a row is run").
//!
//! This file holds the driver (the looks, the results, the deciding figure);
//! `scenario.rs` a row's scenario, `loads.rs` the loads it is judged at,
//! `judgement.rs` one criterion's judgement (the sequential test, or the tail
//! estimator's continuation), `claim.rs` what the chart's verdicts claim as a whole.

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::data::{Acceptance, Criterion, Environment, Family, JudgedOn};
use crate::model::atmosphere::altitude_factor;
use crate::model::descent::{Conditions, SlopeForm, BATCH};
use crate::montecarlo::engine::{GrowingRun, RunSummary, CHUNK};
use crate::montecarlo::sampling::{Dist, SamplingDesign, Scenario, Thrust, Var};
use crate::output::wording::{self, percent, percent_interval, points};
use crate::solver::RiggingRow;
use crate::verdict::decide::{Decision, Segment, Sequential};
use crate::verdict::tail::{FirstLook, TailCriterion};

mod claim;
mod judgement;
mod loads;
mod scenario;

pub use claim::{
    judgements, per_judgement_rate, rate_words, Claim, METHOD, METHOD_SHORT, REFERENCE, TAIL_METHOD,
};
use judgement::judgement_by_tail;
pub use judgement::{decide, judgement};
pub use loads::{
    load_scenario, load_seed, load_spacing_rel, loads_judged, row_loads, LoadResult, RowLoad,
};
pub use scenario::{apply_environment, row_scenario, row_seed};

/// The outcome of validating one rigging row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Every criterion is shown to hold (by the sequential test, or on the estimate).
    Pass,
    /// At least one criterion is shown not to hold.
    Fail,
    /// A criterion is shown neither way at the case cap.
    Undecided,
}

impl Verdict {
    /// The word printed in the chart: "PASS", "FAIL" or "UNDECIDED".
    pub fn label(self) -> &'static str {
        match self {
            Verdict::Pass => "PASS",
            Verdict::Fail => "FAIL",
            Verdict::Undecided => "UNDECIDED",
        }
    }
}

/// How an open judgement is carried on after the first look.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Estimator {
    /// More plain cases, a quarter more each look (`next_look`).
    #[default]
    Plain,
    /// Defensive importance sampling of the tail ([`crate::verdict::tail::decide_tail`]): the
    /// same betting test, continued on weighted cases from streams of their own.
    Tail,
}

/// How a chart is validated.
#[derive(Debug, Clone, PartialEq)]
pub struct ValidationPlan {
    /// How a judgement still open after the first look is carried on.
    pub estimator: Estimator,
    /// Cases per row and temperature at the first look (a whole number of batches).
    pub cases: u64,
    /// Most cases per row and temperature while a criterion is open.
    pub max_cases: u64,
    /// Error rate α of each sequential judgement (the data's, or the data's divided
    /// among the chart's judgements: [`per_judgement_rate`]).
    pub error_rate: f64,
    /// Master seed.
    pub seed: u64,
    /// Sampling design.
    pub design: SamplingDesign,
    /// Temperatures, K.
    pub temperatures_k: Vec<f64>,
    /// Slope term of eq. 14.
    pub slope_form: SlopeForm,
}

/// The judgement of one criterion at one temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Judgement {
    pub limit_mps: f64,
    pub max_fraction: f64,
    /// Share of the cases above the limit.
    pub fraction: f64,
    /// The sequential test's anytime-valid lower and upper bounds on the share, each
    /// at level 1 − α (together a 1 − 2α confidence sequence).
    pub bounds: [f64; 2],
    /// Cases the judgement rests on.
    pub cases: u64,
    /// How they were drawn: "plain", or "defensive importance sampling" after the
    /// plain first look (`--estimator tail`).
    pub method: &'static str,
    /// What the verdict was decided on: the test's bounds, or the estimate.
    pub judged_on: JudgedOn,
    pub verdict: Verdict,
}

impl Judgement {
    /// The figure a `verdict` rests on, as a share of the limit (so that criteria of
    /// different limits compare): a FAIL's lower bound, otherwise the upper bound, or
    /// the estimate where the criterion is judged on it.
    pub fn share_of_limit(&self, verdict: Verdict) -> f64 {
        let on = match (self.judged_on, verdict) {
            (JudgedOn::Estimate, _) => self.fraction,
            (JudgedOn::UpperBound, Verdict::Fail) => self.bounds[0],
            (JudgedOn::UpperBound, _) => self.bounds[1],
        };
        if self.max_fraction > 0.0 {
            on / self.max_fraction
        } else {
            on
        }
    }
}

/// One row at one temperature: where the row is judged load by load, the figures of
/// the load that decides this temperature (the worst: a FAIL before an UNDECIDED
/// before a PASS, then the figure nearest or furthest over the limit), with every
/// load's judgements in `loads`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TemperatureResult {
    #[serde(flatten)]
    pub summary: RunSummary,
    /// Sustainer burn time at this temperature (nominal), s: compare with ti p99.
    pub sustainer_burn_time_s: f64,
    /// The measured weight of the load these figures are for, kg; absent where the
    /// row is judged for loads uniform over it.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub load_kg: Option<f64>,
    pub judgements: Vec<Judgement>,
    /// Every load judged at this temperature, lightest first (empty where the row is
    /// judged for loads uniform over it).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub loads: Vec<LoadResult>,
}

impl TemperatureResult {
    /// The plain cases run at this temperature, over every load judged.
    pub fn cases_run(&self) -> u64 {
        if self.loads.is_empty() {
            self.summary.cases
        } else {
            self.loads.iter().map(|l| l.cases).sum()
        }
    }

    /// The judgements made at this temperature: every load's criteria decided by
    /// the sequential test.
    pub fn judgements_made(&self) -> u64 {
        let tested = |js: &[Judgement]| {
            js.iter()
                .filter(|j| j.judged_on == JudgedOn::UpperBound)
                .count() as u64
        };
        if self.loads.is_empty() {
            tested(&self.judgements)
        } else {
            self.loads.iter().map(|l| tested(&l.judgements)).sum()
        }
    }
}

/// One validated row.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowResult {
    #[serde(flatten)]
    pub row: RiggingRow,
    pub pass: bool,
    pub verdict: Verdict,
    /// What failed or stayed undecided, where and by how much.
    pub reasons: Vec<String>,
    /// Observations that are not criteria (e.g. ti p99 beyond the sustainer burn).
    pub notes: Vec<String>,
    pub temperatures: Vec<TemperatureResult>,
}

impl RowResult {
    /// The temperature result with the largest exceedance of the first criterion limit
    /// (ties: the highest mean impact velocity).
    pub fn worst(&self, limit_mps: f64) -> Option<&TemperatureResult> {
        let key = |t: &TemperatureResult| {
            let f = t
                .summary
                .exceedance
                .iter()
                .find(|e| e.limit_mps == limit_mps)
                .map_or(0.0, |e| e.fraction);
            (f, t.summary.impact_velocity_mps.mean)
        };
        self.temperatures.iter().max_by(|a, b| {
            key(a)
                .partial_cmp(&key(b))
                .unwrap_or(std::cmp::Ordering::Equal)
        })
    }
}

/// The figure that decided a row's verdict: one judgement at one temperature — for a
/// FAIL the failing judgement whose lower bound is furthest over its limit, for an
/// UNDECIDED the open one whose upper bound is highest, for a PASS the one whose upper
/// bound comes closest to its limit (each measured as a share of the limit, so that
/// criteria of different limits compare). Estimate and bounds are the same
/// judgement's, so they never come from two looks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Deciding {
    /// The temperature of the judgement, K.
    pub temperature_k: f64,
    /// The criterion's impact-velocity limit, m/s.
    pub limit_mps: f64,
    /// The criterion's largest allowed share above the limit, 0–1.
    pub max_fraction: f64,
    /// The estimated share above the limit, 0–1.
    pub fraction: f64,
    /// The test's lower bound (a FAIL is decided on it), 0–1.
    pub lower: f64,
    /// The test's upper bound (a PASS is decided on it), 0–1.
    pub upper: f64,
    /// Cases the judgement rests on.
    pub cases: u64,
    /// Mean impact velocity at that temperature, m/s.
    pub mean_vi_mps: f64,
    /// What the verdict was decided on: the bounds (the default) or the estimate.
    pub judged_on: JudgedOn,
    /// The measured weight of the load it is for, kg; absent where the row is judged
    /// for loads uniform over it (and in charts written before loads were judged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub load_kg: Option<f64>,
}

impl Deciding {
    /// The figure in words, for `verdict` (the row's): "P(Vi > 3.5 m/s) at least
    /// 5.37 % at 311 K (lower bound, over the 1 % limit)" for a FAIL, "at most …
    /// (upper bound, within …)" for a PASS, "between … and … (bounds either side of …)"
    /// for an UNDECIDED.
    pub fn words(&self, verdict: Verdict) -> String {
        let share = |x: f64| wording::percent_against(x, self.max_fraction);
        let p = format!("P(Vi > {} m/s)", wording::quantity(self.limit_mps, 3));
        let limit = wording::percent_setting(self.max_fraction);
        let t = match self.load_kg {
            Some(kg) => format!(
                "{} kg at {}",
                wording::mass(kg),
                wording::quantity(self.temperature_k, 1)
            ),
            None => wording::quantity(self.temperature_k, 1),
        };
        let t = if self.load_kg.is_some() {
            format!("for a load of {t}")
        } else {
            format!("at {t}")
        };
        match (self.judged_on, verdict) {
            (JudgedOn::Estimate, Verdict::Pass) => format!(
                "{p} estimated at {} {t} K (the estimate, within the {limit} limit)",
                share(self.fraction)
            ),
            (JudgedOn::Estimate, _) => format!(
                "{p} estimated at {} {t} K (the estimate, over the {limit} limit)",
                share(self.fraction)
            ),
            (JudgedOn::UpperBound, Verdict::Pass) => format!(
                "{p} at most {} {t} K (upper bound, within the {limit} limit)",
                share(self.upper)
            ),
            (JudgedOn::UpperBound, Verdict::Fail) => format!(
                "{p} at least {} {t} K (lower bound, over the {limit} limit)",
                share(self.lower)
            ),
            (JudgedOn::UpperBound, Verdict::Undecided) => format!(
                "{p} between {} and {} {t} K (bounds either side of the {limit} limit)",
                share(self.lower),
                share(self.upper)
            ),
        }
    }

    /// Whether the figure says what `verdict` says: a PASS's upper bound (or estimate)
    /// within the limit, a FAIL's lower bound (or estimate) over it, an UNDECIDED's
    /// bounds either side; every share a finite fraction, the bounds in order. What a
    /// chart read back must hold, or it was not written so.
    pub fn agrees_with(&self, verdict: Verdict) -> bool {
        let shares = [self.fraction, self.lower, self.upper, self.max_fraction];
        let sane = shares
            .iter()
            .all(|x| x.is_finite() && (0.0..=1.0).contains(x))
            && self.lower <= self.upper
            && self.limit_mps.is_finite()
            && self.limit_mps > 0.0
            && self.temperature_k.is_finite()
            && self.mean_vi_mps.is_finite()
            && self.load_kg.is_none_or(|kg| kg.is_finite() && kg > 0.0);
        let m = self.max_fraction;
        let decided = match (self.judged_on, verdict) {
            (JudgedOn::Estimate, Verdict::Pass) => self.fraction <= m,
            (JudgedOn::Estimate, Verdict::Fail) => self.fraction > m,
            (JudgedOn::Estimate, Verdict::Undecided) => false,
            (JudgedOn::UpperBound, Verdict::Pass) => self.upper <= m,
            (JudgedOn::UpperBound, Verdict::Fail) => self.lower > m,
            (JudgedOn::UpperBound, Verdict::Undecided) => self.lower <= m && m < self.upper,
        };
        sane && decided
    }
}

impl RowResult {
    /// The judgement that decided the row's verdict ([`Deciding`]); `None` for a row
    /// with no judgement (no criterion, or no temperature).
    pub fn deciding(&self) -> Option<Deciding> {
        let candidates = self
            .temperatures
            .iter()
            .flat_map(|t| t.judgements.iter().map(move |j| (t, j)));
        let key = |j: &Judgement| j.share_of_limit(self.verdict);
        let wanted = |j: &Judgement| match self.verdict {
            Verdict::Pass => true,
            v => j.verdict == v,
        };
        let mut best: Option<(&TemperatureResult, &Judgement)> = None;
        for (t, j) in candidates.filter(|(_, j)| wanted(j)) {
            // Strictly greater: the first (coldest) of equal figures decides.
            if best.is_none_or(|(_, b)| key(j) > key(b)) {
                best = Some((t, j));
            }
        }
        best.map(|(t, j)| Deciding {
            temperature_k: t.summary.temperature_k,
            limit_mps: j.limit_mps,
            max_fraction: j.max_fraction,
            fraction: j.fraction,
            lower: j.bounds[0],
            upper: j.bounds[1],
            cases: j.cases,
            mean_vi_mps: t.summary.impact_velocity_mps.mean,
            judged_on: j.judged_on,
            load_kg: t.load_kg,
        })
    }
}

/// The next look after `cases`: a quarter more, in whole chunks, at most `max`.
fn next_look(cases: u64, max: u64) -> u64 {
    let chunk = CHUNK as u64;
    (cases + cases / 4)
        .div_ceil(chunk)
        .max(cases / chunk + 1)
        .saturating_mul(chunk)
        .min(max)
}

/// `cases` rounded up to a whole number of batches, where looks may fall.
pub fn whole_batches(cases: u64) -> u64 {
    cases
        .max(1)
        .div_ceil(BATCH as u64)
        .saturating_mul(BATCH as u64)
}

/// Validate one row at one temperature: looks at growing case counts until every
/// criterion is decided or the cap is reached.
fn validate_at(
    scenario: &Scenario,
    row: &RiggingRow,
    acc: &Acceptance,
    plan: &ValidationPlan,
    temperature_k: f64,
    seed: u64,
) -> TemperatureResult {
    let cond = Conditions::new(temperature_k, &scenario.temperature_model, plan.slope_form);
    let mut run = GrowingRun::new(
        scenario,
        &cond,
        seed,
        plan.design,
        &acc.exceedance_limits_mps,
    );
    let above = |stats: &crate::montecarlo::engine::RunStats, c: &Criterion| {
        stats
            .limits
            .iter()
            .position(|&l| l == c.limit_mps)
            .map_or(0, |i| stats.above[i])
    };
    let is_open = |stats: &crate::montecarlo::engine::RunStats, c: &Criterion| {
        decide(c, plan.error_rate, stats.cases, above(stats, c)) == Verdict::Undecided
    };
    // Plain looks until every criterion is decided or the cap is reached; with the
    // tail estimator only the first, the open judgements going on weighted.
    // The tail estimator refuses only distributions its sampler cannot draw; such a
    // judgement goes on with plain looks.
    let tail =
        plan.estimator == Estimator::Tail && crate::verdict::tail::check_dists(scenario).is_ok();
    let mut cases = plan.cases;
    let stats = loop {
        let stats = run.run_to(cases);
        let open = acc.criteria.iter().any(|c| is_open(&stats, c));
        if !open || tail || cases >= plan.max_cases {
            break stats;
        }
        cases = next_look(cases, plan.max_cases);
    };
    // The figures are always the plain looks'.
    let judgements = acc
        .criteria
        .iter()
        .map(|c| {
            let k = above(&stats, c);
            if tail && c.judged_on == JudgedOn::UpperBound && is_open(&stats, c) {
                let plain = Segment {
                    cases: stats.cases,
                    exceeded: k,
                };
                let first = FirstLook {
                    seed,
                    plain,
                    design: plan.design,
                };
                judgement_by_tail(c, plan.error_rate, scenario, &cond, first, plan.max_cases)
            } else {
                judgement(c, plan.error_rate, stats.cases, k)
            }
        })
        .collect();
    TemperatureResult {
        summary: stats.summary(temperature_k),
        sustainer_burn_time_s: row.sustainer.burn_time_s * cond.burn_factor,
        load_kg: None,
        judgements,
        loads: Vec::new(),
    }
}

/// One temperature of a row from its loads' results (in `loads`' order): the figures
/// of the deciding load ([`loads::severity`]; of equals the lightest), every load's
/// judgements kept. Loads uniform over the row give their one result as it is.
fn by_load(loads: &[RowLoad], results: Vec<TemperatureResult>) -> TemperatureResult {
    if loads == [RowLoad::Uniform] {
        if let Some(r) = results.into_iter().next() {
            return r;
        }
        unreachable!("one result per load");
    }
    let all: Vec<LoadResult> = loads
        .iter()
        .zip(&results)
        .map(|(l, r)| LoadResult {
            load_kg: l.kg().unwrap_or(f64::NAN),
            cases: r.summary.cases,
            judgements: r.judgements.clone(),
        })
        .collect();
    let mut worst = 0;
    for i in 1..results.len() {
        let (a, b) = (
            loads::severity(&results[i].judgements),
            loads::severity(&results[worst].judgements),
        );
        // Strictly worse: the lightest of equals decides.
        if a.0 > b.0 || (a.0 == b.0 && a.1 > b.1) {
            worst = i;
        }
    }
    let mut r = results.into_iter().nth(worst).unwrap_or_else(|| {
        unreachable!("a row is judged for at least one load");
    });
    r.load_kg = loads[worst].kg();
    r.loads = all;
    r
}

/// Combine a row's temperature results into its verdict, reasons and notes. Reasons
/// name each failing criterion, where and by how much; notes (not criteria) are
/// gathered into one line per kind with the temperatures they hold at.
fn conclude(row: &RiggingRow, temps: Vec<TemperatureResult>) -> RowResult {
    let mut reasons = Vec::new();
    let mut verdict = Verdict::Pass;
    let (mut late_sustainer, mut low_burnout) = (Vec::new(), Vec::new());
    for t in &temps {
        let k = t.summary.temperature_k;
        for j in &t.judgements {
            let load = t.load_kg.map_or_else(String::new, |kg| {
                format!(" for a load of {} kg", wording::mass(kg))
            });
            let what = format!(
                "P(Vi > {} m/s) = {}{load} at {k} K ({} cases)",
                j.limit_mps,
                percent_interval(j.fraction, j.bounds),
                j.cases
            );
            match j.verdict {
                Verdict::Fail => {
                    verdict = Verdict::Fail;
                    reasons.push(
                        if j.fraction > j.max_fraction && j.bounds[0] > j.max_fraction {
                            format!(
                                "{what}: above the {} limit (lower bound over it by {} points)",
                                percent(j.max_fraction),
                                points(j.bounds[0] - j.max_fraction)
                            )
                        } else {
                            format!(
                                "{what}: above the {} limit (estimate over it by {} points)",
                                percent(j.max_fraction),
                                points(j.fraction - j.max_fraction)
                            )
                        },
                    );
                }
                Verdict::Undecided => {
                    if verdict == Verdict::Pass {
                        verdict = Verdict::Undecided;
                    }
                    reasons.push(format!(
                        "{what}: not decided at the case cap (the bounds straddle the {} limit)",
                        percent(j.max_fraction)
                    ));
                }
                Verdict::Pass => {}
            }
        }
        if t.summary.time_to_impact_s.p99 > t.sustainer_burn_time_s {
            late_sustainer.push(format!(
                "{k} K ({:.2} > {:.2} s)",
                t.summary.time_to_impact_s.p99, t.sustainer_burn_time_s
            ));
        }
        if t.summary.burnout_below_ground_fraction > 0.025 {
            low_burnout.push(format!(
                "{k} K ({})",
                percent(t.summary.burnout_below_ground_fraction)
            ));
        }
    }
    let mut notes = Vec::new();
    if !late_sustainer.is_empty() {
        notes.push(format!(
            "ti p99 beyond the sustainer burn at {}",
            late_sustainer.join(", ")
        ));
    }
    if !low_burnout.is_empty() {
        notes.push(format!(
            "primary burnout below ground in over 2.5 % at {}",
            low_burnout.join(", ")
        ));
    }
    RowResult {
        row: row.clone(),
        pass: verdict == Verdict::Pass,
        verdict,
        reasons,
        notes,
        temperatures: temps,
    }
}

/// Validate one row's rig on `scenario` — the row's own scenario with some of its
/// distributions changed, as a drop's plan changes them — at every temperature of
/// `plan`, temperatures in parallel, each on the row's own stream ([`row_seed`]):
/// the same looks, test and verdict as [`validate_rows`], so the row's own scenario
/// and plan give exactly the chart's result for it.
pub fn validate_scenario(
    scenario: &Scenario,
    row: &RiggingRow,
    acc: &Acceptance,
    plan: &ValidationPlan,
) -> RowResult {
    let temps: Vec<TemperatureResult> = plan
        .temperatures_k
        .par_iter()
        .map(|&t| validate_at(scenario, row, acc, plan, t, row_seed(plan.seed, row, t)))
        .collect();
    conclude(row, temps)
}

/// Validate one row's rig on `scenario` (the row's own scenario with some of its
/// distributions changed, as a drop's plan changes them) for every load of
/// `acc.loads` ([`row_loads`]) at every temperature of `plan`, loads and temperatures
/// in parallel, each on its own stream ([`load_seed`]): the same judgements as
/// [`validate_rows`], so the row's own scenario and plan give exactly the chart's
/// result for it.
pub fn validate_loads(
    scenario: &Scenario,
    row: &RiggingRow,
    env: &Environment,
    acc: &Acceptance,
    plan: &ValidationPlan,
) -> RowResult {
    let loads = row_loads(row, env, acc.loads);
    let jobs: Vec<(f64, RowLoad)> = plan
        .temperatures_k
        .iter()
        .flat_map(|&t| loads.iter().map(move |&l| (t, l)))
        .collect();
    let results: Vec<TemperatureResult> = jobs
        .par_iter()
        .map(|&(t, load)| {
            let s = load_scenario(scenario, load);
            validate_at(&s, row, acc, plan, t, load_seed(plan.seed, row, load, t))
        })
        .collect();
    let mut it = results.into_iter();
    let temps = plan
        .temperatures_k
        .iter()
        .map(|_| by_load(&loads, it.by_ref().take(loads.len()).collect()))
        .collect();
    conclude(row, temps)
}

/// Validate every row at every temperature for every load of `acc.loads`
/// ([`row_loads`]) as [`validate_loads`] validates one, rows in parallel; the result
/// depends only on the inputs and the seed, never on the thread count. `progress` is
/// called once per temperature of each row done.
pub fn validate_rows(
    base: &Scenario,
    rows: &[RiggingRow],
    env: &Environment,
    acc: &Acceptance,
    plan: &ValidationPlan,
    progress: &(dyn Fn() + Sync),
) -> Vec<RowResult> {
    rows.par_iter()
        .map(|row| {
            let r = validate_loads(&row_scenario(base, row, env), row, env, acc, plan);
            for _ in &plan.temperatures_k {
                progress();
            }
            r
        })
        .collect()
}

/// The rows of `rows` whose `results` are UNDECIDED, validated again with their tests
/// continued on their own streams up to `acc.undecided_max_cases` cases a judgement
/// (in whole batches) instead of the plan's cap: the same seeds, the same looks a
/// quarter apart, so each test goes on from where it stopped (its bounds hold at every
/// look, so a test may go on as long as it is open) and no judgement is added to the
/// chart's claim. Each pair is a row's index in `rows` and its new result; none where
/// the data set no such cap, or one not above the plan's.
pub fn continue_undecided(
    base: &Scenario,
    rows: &[RiggingRow],
    results: &[&RowResult],
    env: &Environment,
    acc: &Acceptance,
    plan: &ValidationPlan,
) -> Vec<(usize, RowResult)> {
    let Some(cap) = acc.undecided_max_cases.map(whole_batches) else {
        return Vec::new();
    };
    if cap <= plan.max_cases {
        return Vec::new();
    }
    let longer = ValidationPlan {
        max_cases: cap,
        ..plan.clone()
    };
    let open: Vec<usize> = results
        .iter()
        .enumerate()
        .filter(|(_, r)| r.verdict == Verdict::Undecided)
        .map(|(i, _)| i)
        .collect();
    open.par_iter()
        .map(|&i| {
            let row = &rows[i];
            (
                i,
                validate_loads(&row_scenario(base, row, env), row, env, acc, &longer),
            )
        })
        .collect()
}

impl RowResult {
    /// The most cases any one judgement of the row rests on (any temperature, any
    /// load).
    pub fn most_cases(&self) -> u64 {
        self.temperatures
            .iter()
            .flat_map(|t| {
                t.judgements
                    .iter()
                    .chain(t.loads.iter().flat_map(|l| l.judgements.iter()))
            })
            .map(|j| j.cases)
            .max()
            .unwrap_or(0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_distr::{Binomial, Distribution};
    use rand_xoshiro::Xoshiro256PlusPlus;

    fn criterion(max_fraction: f64) -> Criterion {
        Criterion {
            limit_mps: 3.5,
            max_fraction,
            judged_on: JudgedOn::UpperBound,
        }
    }

    /// One row's judgement as validation runs it — the chart's first look, a quarter
    /// more each time, the default cap — on Bernoulli cases of true share `p`.
    fn as_validated(p: f64, c: &Criterion, alpha: f64, rng: &mut Xoshiro256PlusPlus) -> Verdict {
        let (first, cap) = (16_384, 16 * 16_384);
        let (mut n, mut k, mut look) = (0u64, 0u64, first);
        loop {
            k += Binomial::new(look - n, p).unwrap().sample(rng);
            n = look;
            let v = decide(c, alpha, n, k);
            if v != Verdict::Undecided || n >= cap {
                return v;
            }
            look = next_look(n, cap);
        }
    }

    #[test]
    fn validation_as_run_passes_a_row_at_or_over_the_limit_at_most_alpha_of_the_time() {
        // 20,000 rows whose true exceedance is exactly the limit (and 1.2 × it), each
        // judged with every look validation takes: a wrong PASS at most α = 2.5 % of
        // the time, plus this test's own error (3 standard errors). The same check on
        // the procedure validation used before (95 % Wilson, doubling) finds 8 %
        // (decide.rs: the_same_check_sees_the_excess_of_wilson_with_doubling).
        let streams = 20_000;
        for (p, seed) in [(0.01, 21), (0.012, 22)] {
            let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
            let c = criterion(0.01);
            let pass = (0..streams)
                .filter(|_| as_validated(p, &c, 0.025, &mut rng) == Verdict::Pass)
                .count() as f64
                / streams as f64;
            let se = (0.025f64 * 0.975 / streams as f64).sqrt();
            eprintln!("p = {p}: wrong PASS {pass:.4}");
            assert!(pass <= 0.025 + 3.0 * se, "p = {p}: wrong PASS {pass}");
        }
    }

    #[test]
    fn looks_fall_on_whole_batches_and_grow_to_the_cap() {
        let cap = 16 * 16_384;
        let mut n = whole_batches(16_384);
        let mut looks = vec![n];
        while n < cap {
            n = next_look(n, cap);
            looks.push(n);
        }
        assert!(looks.iter().all(|&n| n % BATCH as u64 == 0), "{looks:?}");
        assert!(looks.windows(2).all(|w| w[1] > w[0]), "{looks:?}");
        assert_eq!(*looks.last().unwrap(), cap);
        assert_eq!(whole_batches(20_000), 20_032);
        assert_eq!(whole_batches(1), 64);
    }

    #[test]
    fn the_bounds_agree_with_the_verdict() {
        let c = criterion(0.01);
        for (n, k) in [(16_384, 40), (16_384, 160), (16_384, 300), (262_144, 2_600)] {
            let j = judgement(&c, 0.025, n, k);
            assert!(
                j.bounds[0] <= j.fraction && j.fraction <= j.bounds[1],
                "{j:?}"
            );
            match j.verdict {
                Verdict::Pass => assert!(j.bounds[1] <= 0.01 + 1e-9, "{j:?}"),
                Verdict::Fail => assert!(j.bounds[0] >= 0.01 - 1e-9, "{j:?}"),
                Verdict::Undecided => assert!(j.bounds[0] <= 0.01 && j.bounds[1] >= 0.01),
            }
        }
        // A stricter α decides later: what passes at α/340 passes at α.
        for k in 0..200 {
            if decide(&c, 0.025 / 340.0, 16_384, k) == Verdict::Pass {
                assert_eq!(decide(&c, 0.025, 16_384, k), Verdict::Pass, "{k}");
            }
        }
    }

    #[test]
    fn the_claim_counts_judgements_and_bounds_a_wrong_pass_in_the_chart() {
        let mut acc = crate::data::Dataset::embedded()
            .unwrap()
            .catalogue
            .system()
            .acceptance
            .clone();
        // The embedded data claim for the whole chart.
        assert_eq!(acc.family, Family::Chart);
        let j = judgements(&acc, 68, 5);
        assert_eq!(j, 340);
        acc.family = Family::PerJudgement;
        let per = per_judgement_rate(&acc, j);
        assert_eq!(per, 0.025);
        let c = Claim::new(&acc, j, j, per, SamplingDesign::Random, Estimator::Plain);
        assert_eq!(c.family_wise_bound, 1.0);
        assert!(c.statement().contains("bound nothing"), "{}", c.statement());
        acc.family = Family::Chart;
        let per = per_judgement_rate(&acc, 400);
        assert!((per - 0.025 / 400.0).abs() < 1e-15);
        let c = Claim::new(&acc, j, 400, per, SamplingDesign::Random, Estimator::Plain);
        assert!((c.family_wise_bound - 0.025).abs() < 1e-12);
        let s = c.statement();
        // The conclusion first, in one sentence; then how it was reached.
        assert!(
            s.starts_with("The probability that any PASS on this chart is wrong is at most 2.5 %:"),
            "{s}"
        );
        assert!(s.contains("400 made"), "{s}");
        assert!(s.contains("decided at 0.00625 % by"), "{s}");
    }
}
