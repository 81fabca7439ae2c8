//! A drop's plan: the risk of one landing in its own conditions, for the rig the chart
//! gives the load.
//!
//! The chart answers for its whole envelope at once. A plan answers for one drop: the
//! load's measured weight (its true mass measured ÷ (1 + ε), the scale's error as the
//! chart has it), the rig of the chart's row for that weight with the row's probe
//! length and delay, and the drop's conditions ([`DropConditions`]) in place of the
//! envelope's distributions — each given condition one or two of the overrides
//! `simulate --set` makes, every other variable as the chart's own scenario for the row
//! has it. The landing is simulated and decided exactly as the chart decides a row
//! ([`validate_scenario`]: the same sampler, looks, sequential test and tail
//! continuation, on the row's own streams), at the data's error rate shared among the
//! plan's judgements when the data claim for a whole output (`acceptance.family`
//! `chart`): **GO** when every criterion is shown to hold at every temperature judged,
//! **NO GO** when one is shown not to, **UNDECIDED** otherwise.
//!
//! [`conditions`] reads and checks the conditions and compares them with the envelope;
//! [`mission`] reads a mission's loads and drop zones; [`card`] lays out the load
//! cards and the mission's summary for the PDF; [`sets`] publishes a card's files and a
//! mission's, each group as one set in a directory of its own. Pure but for [`sets`]:
//! the caller reads the files and renders the outputs.

pub mod card;
pub mod conditions;
pub mod mission;
pub mod sets;

use serde::Serialize;

use crate::chart::held::HeldRow;
use crate::data::{Acceptance, Environment};
use crate::montecarlo::overrides::{Override, OverrideError};
use crate::montecarlo::sampling::{SamplingDesign, Scenario, Var};
use crate::solver::RiggingRow;
use crate::verdict::validate::{
    judgements, per_judgement_rate, row_loads, row_scenario, validate_loads, validate_scenario,
    Deciding, Estimator, RowResult, ValidationPlan, Verdict,
};

pub use conditions::{
    dist_words, parse_condition, Condition, ConditionError, DropConditions, Outside, Quantity,
};

/// A plan's verdict for its drop.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum DropVerdict {
    /// Within every criterion for this drop.
    #[serde(rename = "GO")]
    Go,
    /// A criterion is shown not to hold for this drop.
    #[serde(rename = "NO GO")]
    NoGo,
    /// Shown neither way at the case cap.
    #[serde(rename = "UNDECIDED")]
    Undecided,
}

impl DropVerdict {
    /// "GO", "NO GO" or "UNDECIDED".
    pub fn label(self) -> &'static str {
        match self {
            DropVerdict::Go => "GO",
            DropVerdict::NoGo => "NO GO",
            DropVerdict::Undecided => "UNDECIDED",
        }
    }

    fn of(v: Verdict) -> DropVerdict {
        match v {
            Verdict::Pass => DropVerdict::Go,
            Verdict::Fail => DropVerdict::NoGo,
            Verdict::Undecided => DropVerdict::Undecided,
        }
    }

    /// The row verdict that says the same of a row's judgements (for
    /// [`Deciding::words`]).
    pub fn as_verdict(self) -> Verdict {
        match self {
            DropVerdict::Go => Verdict::Pass,
            DropVerdict::NoGo => Verdict::Fail,
            DropVerdict::Undecided => Verdict::Undecided,
        }
    }
}

/// Whose loads the plan simulates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Loads {
    /// The load weighed at this measured weight, kg (what `plan` does).
    Weighed(f64),
    /// Every load the row holds, as the chart validates it (each load judged, or with
    /// `acceptance.loads: uniform` the measured weight uniform over the row): what
    /// reproduces the chart's own verdict.
    Row,
}

/// How a plan's judgements are made: the chart's estimator, first look and cap, the
/// seed and the sampling.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    pub estimator: Estimator,
    /// Cases at the first look, a whole number of batches.
    pub cases: u64,
    /// Most cases of a judgement.
    pub max_cases: u64,
    pub seed: u64,
    pub design: SamplingDesign,
}

/// Why a plan could not be made.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlanError {
    /// The chart's file records the row's rig in words only (a chart CSV).
    #[error("the chart records row {0}'s rig in words only; plan from its validation.json")]
    NoRig(usize),
    /// A condition the row's scenario cannot take.
    #[error("{quantity}: {error}")]
    Condition {
        quantity: &'static str,
        error: OverrideError,
    },
}

/// One load's plan.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DropPlan {
    /// The plan's verdict for the drop.
    pub verdict: DropVerdict,
    /// The judgement that decided it (as a chart row's [`Deciding`]).
    pub deciding: Option<Deciding>,
    /// The same in words: "P(Vi > 3.5 m/s) at most 0.12 % at 260 K (upper bound, …)".
    pub deciding_words: String,
    /// What stayed undecided or failed, where and by how much.
    pub reasons: Vec<String>,
    /// The temperatures judged, K.
    pub temperatures_k: Vec<f64>,
    /// The conditions as `simulate --set` writes them, in the order applied.
    pub overrides: Vec<String>,
    /// The conditions the chart's envelope does not cover.
    pub outside: Vec<Outside>,
    /// Judgements made (temperatures × criteria decided by the test).
    pub judgements: u64,
    /// The error rate of each.
    pub error_rate: f64,
    /// Cases spent: at each temperature those of its longest judgement, summed.
    pub cases: u64,
    pub seed: u64,
    /// The row's validation as the plan ran it.
    #[serde(skip)]
    pub result: RowResult,
}

/// The row's scenario with `conds` and the load in place of the envelope's
/// distributions, and the overrides that made it.
///
/// # Errors
/// [`PlanError::Condition`] where a condition leaves what a variable can take.
pub fn drop_scenario(
    base: &Scenario,
    row: &RiggingRow,
    env: &Environment,
    conds: &DropConditions,
    loads: Loads,
) -> Result<(Scenario, Vec<Override>), PlanError> {
    let own = row_scenario(base, row, env);
    let mass = match loads {
        Loads::Weighed(kg) => Some(kg),
        Loads::Row => None,
    };
    let overrides = conds.overrides(&own, mass);
    let mut s = own;
    s.apply_all(&overrides)
        .map_err(|(o, error)| PlanError::Condition {
            quantity: match o.var {
                Var::Mass => "load weight",
                Var::AltitudeFactor if conds.pressure_kpa.is_some() => Quantity::Pressure.name(),
                Var::AltitudeFactor => Quantity::Elevation.name(),
                Var::SeaLevelPressure => Quantity::Pressure.name(),
                Var::HorizontalVelocity => Quantity::Wind.name(),
                Var::Slope => Quantity::Slope.name(),
                Var::Swing => Quantity::Swing.name(),
                _ => "condition",
            },
            error,
        })?;
    Ok((s, overrides))
}

/// The judgements a plan at `temperatures` temperatures makes.
pub fn plan_judgements(acc: &Acceptance, temperatures: usize) -> u64 {
    judgements(acc, 1, temperatures)
}

/// The error rate of each judgement when an output makes `made` judgements: the
/// data's, shared among them when the data claim for a whole output.
pub fn error_rate(acc: &Acceptance, made: u64) -> f64 {
    per_judgement_rate(acc, made)
}

/// One drop as the planner takes it: the chart's envelope and criteria, the drop's
/// conditions and load, the Monte Carlo settings, and the error rate of each judgement.
#[derive(Debug, Clone, Copy)]
pub struct DropInputs<'a> {
    /// The envelope the chart was validated for.
    pub env: &'a Environment,
    /// The acceptance criteria.
    pub acc: &'a Acceptance,
    /// The drop's conditions.
    pub conds: &'a DropConditions,
    /// The load.
    pub loads: Loads,
    /// Cases, estimator, seed and sampling design.
    pub settings: &'a Settings,
    /// The error rate of each judgement.
    pub error_rate: f64,
}

/// Plans `drop` on `row` (its whole rig recorded) of a held chart.
///
/// # Errors
/// [`PlanError`] for a row without its rig or a condition the model cannot take.
pub fn plan_drop(
    base: &Scenario,
    row: &HeldRow,
    drop: &DropInputs<'_>,
) -> Result<DropPlan, PlanError> {
    let rig = row.rigging.as_ref().ok_or(PlanError::NoRig(row.row))?;
    plan_rig(base, rig, row.verdict, drop)
}

/// Plans `drop` rigged with `rig`, a chart row whose verdict is `row_verdict` (what
/// the envelope check says the chart's verdict was).
///
/// # Errors
/// [`PlanError::Condition`] for a condition the model cannot take.
pub fn plan_rig(
    base: &Scenario,
    rig: &RiggingRow,
    row_verdict: Verdict,
    drop: &DropInputs<'_>,
) -> Result<DropPlan, PlanError> {
    let &DropInputs {
        env,
        acc,
        conds,
        loads,
        settings,
        error_rate,
    } = drop;
    let (scenario, overrides) = drop_scenario(base, rig, env, conds, loads)?;
    let temperatures_k = conds.temperatures(env);
    let plan = ValidationPlan {
        estimator: settings.estimator,
        cases: settings.cases,
        max_cases: settings.max_cases,
        error_rate,
        seed: settings.seed,
        design: settings.design,
        temperatures_k: temperatures_k.clone(),
        slope_form: crate::model::descent::SlopeForm::Corrected,
    };
    let result = match loads {
        Loads::Weighed(_) => validate_scenario(&scenario, rig, acc, &plan),
        Loads::Row => validate_loads(&scenario, rig, env, acc, &plan),
    };
    let loads_judged = match loads {
        Loads::Weighed(_) => 1,
        Loads::Row => row_loads(rig, env, acc.loads).len(),
    };
    let verdict = DropVerdict::of(result.verdict);
    let deciding = result.deciding();
    let deciding_words = deciding.map_or_else(
        || "no criterion is judged by the data".to_string(),
        |d| d.words(result.verdict),
    );
    let p0 = base.dist(Var::SeaLevelPressure).mean();
    let cases = result
        .temperatures
        .iter()
        .map(|t| t.judgements.iter().map(|j| j.cases).max().unwrap_or(0))
        .sum();
    Ok(DropPlan {
        verdict,
        deciding,
        deciding_words,
        reasons: result.reasons.clone(),
        judgements: judgements(acc, loads_judged, temperatures_k.len()),
        temperatures_k,
        overrides: overrides.iter().map(ToString::to_string).collect(),
        outside: conds.outside(env, p0, row_verdict.label()),
        error_rate,
        cases,
        seed: settings.seed,
        result,
    })
}
