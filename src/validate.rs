//! Per-row validation (docs/model.md §5): every rigging row simulated with its own rig at every
//! temperature of the envelope, judged against the acceptance criteria of the data.
//!
//! A row's scenario: mass uniform over the row; drag area normal about the cluster's
//! N·F·CD·S with the relative σ of the data's drag area; each pack's thrust = catalogue
//! thrust × temperature factor × a factor drawn from normal(1, σ_pack), one draw per pack
//! and case, so thrust/mass = thrust / drawn mass; burn times about the pack's own; the
//! probe length and delay of the row; the environment variables as the envelope of the
//! data defines them (altitude and wind uniform over their ranges, slope and swing normal
//! with the range ends at 3.5 σ).
//!
//! A criterion is judged on the upper bound of the 95 % interval (or the estimate, as
//! the data says). When the interval straddles the limit the run is repeated with twice
//! the cases — the first cases are the same, since each chunk has its own stream — up to
//! a cap; a row still straddling then is "undecided".

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::atmosphere::altitude_factor;
use crate::data::{Acceptance, Criterion, Environment, JudgedOn};
use crate::descent::{Conditions, SlopeForm};
use crate::engine::{simulate, RunPlan, RunSummary};
use crate::sampling::{Design, Dist, Scenario, Thrust, Var};
use crate::solver::RiggingRow;
use crate::wording::{percent, percent_interval, percent_number};

/// The outcome of validating one rigging row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Verdict {
    /// Every criterion holds on the upper bound of its interval.
    Pass,
    /// At least one criterion fails.
    Fail,
    /// An interval still straddles a limit at the case cap.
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

/// How a chart is validated.
#[derive(Debug, Clone, PartialEq)]
pub struct Plan {
    /// Cases per row and temperature at first.
    pub cases: u64,
    /// Most cases per row and temperature when an interval straddles a limit.
    pub max_cases: u64,
    /// Master seed.
    pub seed: u64,
    /// Sampling design.
    pub design: Design,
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
    pub fraction: f64,
    pub ci95: [f64; 2],
    pub verdict: Verdict,
}

/// One row at one temperature.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TemperatureResult {
    #[serde(flatten)]
    pub summary: RunSummary,
    /// Sustainer burn time at this temperature (nominal), s: compare with ti p99.
    pub sustainer_burn_time_s: f64,
    pub judgements: Vec<Judgement>,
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

/// The scenario of one row: its own rig over the envelope (see the module docs).
pub fn row_scenario(base: &Scenario, row: &RiggingRow, env: &Environment) -> Scenario {
    let mut s = base.clone();
    let rel = |v: Var| {
        let d = base.dist(v);
        if d.mean() == 0.0 {
            0.0
        } else {
            d.sd() / d.mean().abs()
        }
    };
    let normal = |mean: f64, sd: f64| Dist::Normal { mean, sd };
    s.set_dist(
        Var::Mass,
        Dist::Uniform {
            min: row.from_kg,
            max: row.to_kg,
        },
    );
    let area = row.parachutes.drag_area_m2;
    s.set_dist(Var::DragArea, normal(area, rel(Var::DragArea) * area));
    let tp = row.primary.burn_time_s;
    s.set_dist(
        Var::PrimaryBurnTime,
        normal(tp, rel(Var::PrimaryBurnTime) * tp),
    );
    let ts = row.sustainer.burn_time_s;
    s.set_dist(
        Var::SustainerBurnTime,
        normal(ts, rel(Var::SustainerBurnTime) * ts),
    );
    s.set_dist(
        Var::ProbeLength,
        normal(row.probe_length_m, base.dist(Var::ProbeLength).sd()),
    );
    s.set_dist(Var::Delay, normal(row.delay_s, base.dist(Var::Delay).sd()));
    s.primary = Thrust::Pack {
        thrust_n: row.primary.thrust_kn * 1e3,
        factor: normal(1.0, row.primary.thrust_sigma_frac),
    };
    s.sustainer = Thrust::Pack {
        thrust_n: row.sustainer.thrust_kn * 1e3,
        factor: normal(1.0, row.sustainer.thrust_sigma_frac),
    };
    s.set_dist(
        Var::PrimaryThrust,
        normal(1.0, row.primary.thrust_sigma_frac),
    );
    s.set_dist(
        Var::SustainerThrust,
        normal(1.0, row.sustainer.thrust_sigma_frac),
    );
    apply_environment(&mut s, env);
    s
}

/// The envelope's variables: altitude factor and wind uniform over their ranges, slope
/// and swing normal about the range centre with the ends at 3.5 σ (the report's rule).
pub fn apply_environment(s: &mut Scenario, env: &Environment) {
    let [a0, a1] = env.altitude_m;
    s.set_dist(
        Var::AltitudeFactor,
        Dist::Uniform {
            min: altitude_factor(a1.max(a0)),
            max: altitude_factor(a0.min(a1)),
        },
    );
    let [w0, w1] = env.wind_mps;
    s.set_dist(Var::HorizontalVelocity, Dist::Uniform { min: w0, max: w1 });
    let ends_at_3_5_sigma = |[lo, hi]: [f64; 2]| Dist::Normal {
        mean: 0.5 * (lo + hi),
        sd: (hi - lo) / 7.0,
    };
    s.set_dist(Var::Slope, ends_at_3_5_sigma(env.slope_deg));
    s.set_dist(Var::Swing, ends_at_3_5_sigma(env.swing_deg));
}

/// Seed of one row and temperature: from the master seed and the row's mass range, so a
/// row that a catalogue change leaves alone keeps its random numbers (common random
/// numbers make `--compare` show real changes, not noise).
pub fn row_seed(seed: u64, row: &RiggingRow, temperature_k: f64) -> u64 {
    let mut h = seed ^ 0x5851_F42D_4C95_7F2D;
    for x in [row.from_kg, row.to_kg, temperature_k] {
        h = (h ^ (x * 1000.0).round() as i64 as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15);
        h ^= h >> 29;
    }
    h
}

/// The verdict of criterion `c` on an exceedance `fraction` with its 95 % interval `ci`.
pub fn judge(c: &Criterion, fraction: f64, ci: [f64; 2]) -> Verdict {
    match c.judged_on {
        JudgedOn::Estimate => {
            if fraction <= c.max_fraction {
                Verdict::Pass
            } else {
                Verdict::Fail
            }
        }
        JudgedOn::UpperBound => {
            if ci[1] <= c.max_fraction {
                Verdict::Pass
            } else if ci[0] > c.max_fraction {
                Verdict::Fail
            } else {
                Verdict::Undecided
            }
        }
    }
}

/// Validate one row at one temperature, doubling the cases while a criterion is
/// undecided and the cap allows.
fn validate_at(
    scenario: &Scenario,
    row: &RiggingRow,
    acc: &Acceptance,
    plan: &Plan,
    temperature_k: f64,
) -> TemperatureResult {
    let cond = Conditions::new(temperature_k, &scenario.temperature_model, plan.slope_form);
    let seed = row_seed(plan.seed, row, temperature_k);
    let mut cases = plan.cases;
    loop {
        let run = RunPlan::new(cases, seed, plan.design);
        let summary =
            simulate(scenario, &cond, &run, &acc.exceedance_limits_mps).summary(temperature_k);
        let judgements: Vec<Judgement> = acc
            .criteria
            .iter()
            .map(|c| {
                let e = summary
                    .exceedance
                    .iter()
                    .find(|e| e.limit_mps == c.limit_mps);
                let (fraction, ci95) = e.map_or((0.0, [0.0, 1.0]), |e| (e.fraction, e.ci95));
                Judgement {
                    limit_mps: c.limit_mps,
                    max_fraction: c.max_fraction,
                    fraction,
                    ci95,
                    verdict: judge(c, fraction, ci95),
                }
            })
            .collect();
        let undecided = judgements.iter().any(|j| j.verdict == Verdict::Undecided);
        if !undecided || cases >= plan.max_cases {
            return TemperatureResult {
                summary,
                sustainer_burn_time_s: row.sustainer.burn_time_s * cond.burn_factor,
                judgements,
            };
        }
        cases = (cases * 2).min(plan.max_cases);
    }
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
            let what = format!(
                "P(Vi > {} m/s) = {} at {k} K ({} cases)",
                j.limit_mps,
                percent_interval(j.fraction, j.ci95),
                t.summary.cases
            );
            match j.verdict {
                Verdict::Fail => {
                    verdict = Verdict::Fail;
                    reasons.push(format!(
                        "{what}: over the {} limit by {} points (upper bound)",
                        percent(j.max_fraction),
                        percent_number(j.ci95[1] - j.max_fraction, 2)
                    ));
                }
                Verdict::Undecided => {
                    if verdict == Verdict::Pass {
                        verdict = Verdict::Undecided;
                    }
                    reasons.push(format!(
                        "{what}: interval straddles the {} limit at the case cap",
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

/// Validate every row at every temperature, rows and temperatures in parallel; the
/// result depends only on the inputs and the seed, never on the thread count.
/// `progress` is called once per finished row and temperature.
pub fn validate_rows(
    base: &Scenario,
    rows: &[RiggingRow],
    env: &Environment,
    acc: &Acceptance,
    plan: &Plan,
    progress: &(dyn Fn() + Sync),
) -> Vec<RowResult> {
    let scenarios: Vec<Scenario> = rows.iter().map(|r| row_scenario(base, r, env)).collect();
    let jobs: Vec<(usize, f64)> = (0..rows.len())
        .flat_map(|i| plan.temperatures_k.iter().map(move |&t| (i, t)))
        .collect();
    let results: Vec<TemperatureResult> = jobs
        .par_iter()
        .map(|&(i, t)| {
            let r = validate_at(&scenarios[i], &rows[i], acc, plan, t);
            progress();
            r
        })
        .collect();
    let mut it = results.into_iter();
    rows.iter()
        .map(|row| {
            let temps: Vec<_> = it.by_ref().take(plan.temperatures_k.len()).collect();
            conclude(row, temps)
        })
        .collect()
}
