//! What a design produces, without writing anything: the chart built from the
//! confirmations (the same [`Chart`] `chart` writes) and the `design.json` record, and
//! the exporter of `design.json`. The command line writes them.

use crate::chart::build::provenance;
use crate::chart::export::{ExportError, Exporter};
use crate::chart::model::Chart;
use crate::data::Dataset;
use crate::design::eval::search_seed;
use crate::design::result::{BudgetRecord, DesignReport, Held, Totals};
use crate::design::run::{Budget, Designed};
use crate::validate::Plan;

/// `design.json`.
pub struct DesignJson<'a> {
    /// The record written.
    pub design: &'a DesignReport,
}

impl Exporter for DesignJson<'_> {
    fn file_name(&self) -> &'static str {
        "design.json"
    }

    fn render(&self, _chart: &Chart) -> Result<Vec<u8>, ExportError> {
        let mut v = serde_json::to_vec_pretty(self.design).map_err(|e| ExportError::Render {
            file: self.file_name().to_string(),
            message: e.to_string(),
        })?;
        v.push(b'\n');
        Ok(v)
    }
}

/// The chart and `design.json` of a design, without writing anything.
pub fn assemble(
    data: &Dataset,
    tables: &crate::solver::Tables,
    plan: &Plan,
    budget: &Budget,
    designed: Designed,
    templates: &[crate::chart::model::FileHash],
) -> (Chart, DesignReport) {
    let sys = data.catalogue.system();
    let prov = provenance(plan.seed, plan.cases, &data.sources, templates);
    let rows: Vec<_> = designed.rows.iter().map(|r| r.design.clone()).collect();
    let results = designed.rows.into_iter().map(|r| r.result).collect();
    let chart = Chart::new(
        tables,
        results,
        sys.acceptance.clone(),
        sys.environment.clone(),
        prov.clone(),
    );
    let s = budget.search;
    let design = DesignReport {
        provenance: prov,
        search_seed: search_seed(plan.seed),
        space: sys.design.clone(),
        held: Held {
            probe_length_m: designed.held_probe_m,
            delay_s: designed.held_delay_s,
        },
        budget: BudgetRecord {
            screen_cases: s.screen_cases,
            refine_cases: s.refine_cases,
            test_cases: [s.test_cases, s.test_max_cases],
            refine_combos: s.refine_combos,
            confirmations: budget.confirmations,
            max_depth: budget.max_depth,
        },
        totals: Totals::of(&rows, &tables.rigging_rows, designed.held_cases),
        rows,
    };
    (chart, design)
}
