//! A drop planned from the chart a rigger holds (`retrorig plan`): one load, or the
//! loads of a mission, each in its own conditions, each with its load card.

use super::cases::Cases;
use crate::chart::held::HeldChart;
use crate::data::Dataset;
use crate::lookup::{lookup_held, LookupFailure, Weight};
use crate::plan::card::{load_card, CardInputs, LoadCard};
use crate::plan::{error_rate, plan_drop, plan_judgements, DropConditions, DropInputs, Loads};
use crate::plan::{PlanError, Settings};
use crate::verdict::validate::row_scenario;

/// Why a chart cannot be planned from.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PlannerError {
    /// A chart CSV: its rigs are in words only.
    #[error("a chart CSV gives each rig in words only; give the chart's validation.json, which records every row's whole rig")]
    RigsInWords,
}

/// Why one load could not be planned.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The weight is not one of the chart's, or not a weight.
    #[error("{0}")]
    Lookup(LookupFailure),
    /// The model could not take the plan.
    #[error("{0}")]
    Plan(PlanError),
}

/// The error rate of each judgement of a plan and its bound on a wrong GO: the
/// acceptance's error rate shared by the `made` judgements of the output (one load's, or
/// a whole mission's).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Shares {
    /// The judgements made.
    pub made: u64,
    /// Each judgement's error rate.
    pub rate: f64,
    /// The bound on a wrong GO of the output: `rate` × `made`, at most 1.
    pub wrong_go_bound: f64,
}

/// Plans drops from one held chart, made from `data`, with one set of cases.
pub struct Planner {
    /// The data the chart was made from.
    pub data: Dataset,
    /// The chart the rigger holds, read with [`super::held::read_held`].
    pub held: HeldChart,
    /// Cases, seed and estimator of every plan.
    pub settings: Settings,
}

impl Planner {
    /// The planner of `held` (made from `data`), planning with `cases`.
    ///
    /// # Errors
    /// [`PlannerError::RigsInWords`] for a chart CSV.
    pub fn new(data: Dataset, held: HeldChart, cases: &Cases) -> Result<Planner, PlannerError> {
        if held.rows.iter().any(|r| r.rigging.is_none()) {
            return Err(PlannerError::RigsInWords);
        }
        let v = cases.validation_plan(data.catalogue.system());
        let settings = Settings {
            estimator: v.estimator,
            cases: v.cases,
            max_cases: v.max_cases,
            seed: v.seed,
            design: v.design,
        };
        Ok(Planner {
            data,
            held,
            settings,
        })
    }

    /// The shares of an output planning loads in `conditions` (one entry a load).
    pub fn shares<'a>(&self, conditions: impl IntoIterator<Item = &'a DropConditions>) -> Shares {
        let sys = self.data.catalogue.system();
        let made: u64 = conditions
            .into_iter()
            .map(|c| plan_judgements(&sys.acceptance, c.temperatures(&sys.environment).len()))
            .sum();
        let rate = error_rate(&sys.acceptance, made);
        Shares {
            made,
            rate,
            wrong_go_bound: (rate * made as f64).min(1.0),
        }
    }

    /// The row of the load weighed as `text` (`6600 lb`, `2994 kg`) and its weight.
    ///
    /// # Errors
    /// Why `text` is no weight on the chart.
    pub fn find(&self, text: &str) -> Result<(Weight, usize), LookupFailure> {
        lookup_held(&self.held, text)
    }

    /// The plan of `weight` on row `index` in `conds`, as its load card (`ids`: the
    /// mission's load id and drop zone), its judgements at `shares`.
    ///
    /// # Errors
    /// Why the model cannot take the plan.
    pub fn card(
        &self,
        weight: &Weight,
        index: usize,
        conds: &DropConditions,
        ids: (Option<&str>, Option<&str>),
        shares: &Shares,
    ) -> Result<LoadCard, PlanError> {
        let row = &self.held.rows[index];
        let sys = self.data.catalogue.system();
        let env = &sys.environment;
        let drop = DropInputs {
            env,
            acc: &sys.acceptance,
            conds,
            loads: Loads::Weighed(weight.kg),
            settings: &self.settings,
            error_rate: shares.rate,
        };
        let plan = plan_drop(&self.data.scenario, row, &drop)?;
        let rig = row.rigging.as_ref().ok_or(PlanError::NoRig(row.row))?;
        let own = row_scenario(&self.data.scenario, rig, env);
        Ok(load_card(
            &CardInputs {
                id: ids.0,
                drop_zone: ids.1,
                weight,
                chart: &self.held,
                index,
                conditions: conds,
                env,
                own: &own,
                wrong_go_bound: shares.wrong_go_bound,
            },
            &plan,
        ))
    }

    /// One load weighed as `text`, planned alone in `conds`: its load card.
    ///
    /// # Errors
    /// Why the weight is not on the chart, or the model cannot take the plan.
    pub fn plan_load(&self, text: &str, conds: &DropConditions) -> Result<LoadCard, LoadError> {
        let (w, i) = self.find(text).map_err(LoadError::Lookup)?;
        let shares = self.shares([conds]);
        self.card(&w, i, conds, (None, None), &shares)
            .map_err(LoadError::Plan)
    }
}
