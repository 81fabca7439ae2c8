//! The certified chart (`retrorig design`): every row's rig searched, split where no
//! rig passes it whole, confirmed on the chart's own numbers, assembled into the
//! [`Chart`] and its `design.json` record; and, where rows do not pass, the catalogue
//! changes that would free them (`--suggest`).

use super::cases::Cases;
use crate::chart::model::{Chart, FileHash};
use crate::data::{DataFiles, Dataset};
use crate::design::output::assemble;
use crate::design::result::DesignReport;
use crate::design::run::{design, DesignCaseBudget, Designed};
use crate::solver::{RiggingRow, Tables};
use crate::suggest::{
    suggest, suggested_chart, Change, ChangeError, Current, Role, Suggested, Suggestions, Trial,
    WholeChart,
};
use crate::verdict::validate::{ValidationPlan, Verdict};

/// One design of `data`'s catalogue, solved as `tables`, with `cases`.
pub struct DesignJob<'a> {
    /// The data set.
    pub data: &'a Dataset,
    /// Its solved tables.
    pub tables: &'a Tables,
    /// Its validation plan (the confirmations' cases, the chart's seed).
    pub plan: ValidationPlan,
    /// The search's budget, following the first look's cases.
    pub budget: DesignCaseBudget,
    /// The template files the chart will be laid out with (its provenance).
    pub templates: &'a [FileHash],
}

impl<'a> DesignJob<'a> {
    /// The job of `data` and `tables` with `cases`, laid out with `templates`.
    pub fn new(
        data: &'a Dataset,
        tables: &'a Tables,
        cases: &Cases,
        templates: &'a [FileHash],
    ) -> DesignJob<'a> {
        DesignJob {
            data,
            tables,
            plan: cases.validation_plan(data.catalogue.system()),
            budget: cases.search_budget(),
            templates,
        }
    }

    /// Design every row (`previous`: the rows and verdicts of the chart this one
    /// replaces, whose passing rigs are kept where they still pass); `progress` is
    /// called once per segment designed.
    pub fn design(
        &self,
        previous: Option<&[(RiggingRow, Verdict)]>,
        progress: &(dyn Fn() + Sync),
    ) -> Designed {
        design(
            self.data,
            self.tables,
            &self.plan,
            self.budget,
            previous,
            progress,
        )
    }

    /// The chart of `designed` and its `design.json` record, nothing written.
    pub fn chart(&self, designed: Designed) -> (Chart, DesignReport) {
        assemble(
            self.data,
            self.tables,
            &self.plan,
            &self.budget,
            designed,
            self.templates,
        )
    }

    /// The catalogue changes that would free the rows of `designed` that do not pass
    /// (`files`: the bytes `data` was read from, which the changes edit); `progress` is
    /// called once per change tried.
    pub fn suggest(
        &self,
        files: &DataFiles,
        designed: &Designed,
        progress: &(dyn Fn(&Trial) + Sync),
    ) -> Suggestions {
        suggest(
            files,
            self.data,
            self.tables,
            designed,
            &self.plan,
            self.budget,
            progress,
        )
    }

    /// The whole chart of `changes` made to `files`, the answer of `role`: the changed
    /// catalogue designed anew over the whole range on a stream of its own, keeping
    /// the passing rigs of `current` (the current chart's rows: each rig and its
    /// verdict, as its validation.json records them) where they still pass; its chart,
    /// record and figure against `current`.
    ///
    /// # Errors
    /// Why the catalogue refuses the changes.
    pub fn suggested(
        &self,
        changes: &[Change],
        role: Role,
        files: &DataFiles,
        current: &[(RiggingRow, Verdict)],
        progress: &(dyn Fn() + Sync),
    ) -> Result<SuggestedChart, ChangeError> {
        let now = Current {
            files,
            data: self.data,
            tables: self.tables,
            plan: &self.plan,
            budget: self.budget,
            rows: current,
        };
        let Suggested {
            changes,
            files,
            data,
            tables,
            plan,
            designed,
            whole,
            reasons,
        } = suggested_chart(changes, role, &now, progress)?;
        let (chart, record) = assemble(
            &data,
            &tables,
            &plan,
            &self.budget,
            designed,
            self.templates,
        );
        Ok(SuggestedChart {
            role,
            changes,
            files,
            seed: plan.seed,
            chart,
            record,
            whole,
            reasons,
        })
    }
}

/// A suggestion's whole chart, ready to write.
pub struct SuggestedChart {
    /// Which answer it is the chart of.
    pub role: Role,
    /// The changes made.
    pub changes: Vec<Change>,
    /// The changed data files, marked not for rigging (write them beside the chart).
    pub files: DataFiles,
    /// The chart seed it was confirmed on (a stream of its own).
    pub seed: u64,
    /// Its chart.
    pub chart: Chart,
    /// Its `design.json` record.
    pub record: DesignReport,
    /// Its figure against the current chart.
    pub whole: WholeChart,
    /// Why weights the current chart passed do not pass in it, as the design tells
    /// (for [`give_reasons`](crate::chart::compare::give_reasons) on its comparison).
    pub reasons: Vec<(f64, f64, String)>,
}
