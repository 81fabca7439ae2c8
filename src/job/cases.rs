//! How many cases a job runs, and on which numbers: the defaults every command shares,
//! and the validation plan they give.

use crate::data::System;
use crate::design::run::DesignCaseBudget;
use crate::model::descent::SlopeForm;
use crate::montecarlo::engine::RunPlan;
use crate::montecarlo::sampling::SamplingDesign;
use crate::verdict::validate::{whole_batches, Estimator, ValidationPlan};

/// Cases per row and temperature at the first look when no count is given: two whole
/// chunks.
pub const DEFAULT_ROW_CASES: u64 = 16_384;

/// The first look of the tail estimator when no count is given: an eighth of the plain
/// one (its cases give the row's figures and aim the proposal; the weighted cases decide
/// what they leave open).
pub const DEFAULT_TAIL_FIRST_CASES: u64 = 2_048;

/// What a job is asked to spend, as a user gives it: `None` for the defaults.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Cases {
    /// Cases per row and temperature at the first look (`None`: the estimator's
    /// default, [`DEFAULT_ROW_CASES`] or [`DEFAULT_TAIL_FIRST_CASES`]).
    pub first: Option<u64>,
    /// Cap on the cases of a judgement still open (`None`: 16 × the first look, or
    /// 16 × [`DEFAULT_ROW_CASES`] when the first look is the default).
    pub max: Option<u64>,
    /// The chart's master seed.
    pub seed: u64,
    /// Random or Latin-hypercube sampling.
    pub sampling: SamplingDesign,
    /// How a judgement still open after the first look goes on.
    pub estimator: Estimator,
}

impl Default for Cases {
    /// The commands' defaults: seed 1, random sampling, the tail estimator.
    fn default() -> Cases {
        Cases {
            first: None,
            max: None,
            seed: 1,
            sampling: SamplingDesign::Random,
            estimator: Estimator::Tail,
        }
    }
}

impl Cases {
    /// The run plan of the first look, `default_first` where no count is given.
    pub fn run_plan(&self, default_first: u64) -> RunPlan {
        RunPlan::new(
            self.first.unwrap_or(default_first),
            self.seed,
            self.sampling,
        )
    }

    /// The validation plan over the envelope temperatures of `system`, each judgement
    /// at the data's error rate (a chart whose claim covers the whole chart sets
    /// [`ValidationPlan::error_rate`] once it knows its judgements).
    pub fn validation_plan(&self, system: &System) -> ValidationPlan {
        let first = match self.estimator {
            Estimator::Plain => DEFAULT_ROW_CASES,
            Estimator::Tail => DEFAULT_TAIL_FIRST_CASES,
        };
        let cap = self
            .max
            .or(self.first.is_none().then_some(16 * DEFAULT_ROW_CASES));
        let mut plan = row_plan(&self.run_plan(first), cap, system);
        plan.estimator = self.estimator;
        plan
    }

    /// The design search's budget: it follows the first look given, or the plain
    /// default when none is, whichever estimator confirms.
    pub fn search_budget(&self) -> DesignCaseBudget {
        DesignCaseBudget::for_cases(whole_batches(self.first.unwrap_or(DEFAULT_ROW_CASES)))
    }
}

/// The validation plan of `run` (cases, seed, sampling) with the case cap `max_cases`
/// (default 16 × the cases), both rounded up to whole batches where looks fall, over
/// the envelope temperatures of `system`, with the plain estimator.
pub fn row_plan(run: &RunPlan, max_cases: Option<u64>, system: &System) -> ValidationPlan {
    let cases = whole_batches(run.cases);
    ValidationPlan {
        estimator: Estimator::Plain,
        cases,
        max_cases: whole_batches(max_cases.unwrap_or(cases.saturating_mul(16)).max(cases)),
        error_rate: system.acceptance.error_rate,
        seed: run.seed,
        design: run.design,
        temperatures_k: system.environment.temperatures_k.clone(),
        slope_form: SlopeForm::Corrected,
    }
}
