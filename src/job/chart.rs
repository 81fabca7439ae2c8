//! The chart of the solver's own rigs (`retrorig chart`): every row validated with its
//! own rig, the chart-wide claim, the provenance and the catalogue record, as one
//! [`Chart`] the renderers write.

use std::path::Path;

use super::cases::Cases;
use crate::chart::model::{Chart, FileHash};
use crate::data::Dataset;
use crate::render::layout::{Layout, LayoutError};
use crate::render::pdf::check_layout;
use crate::solver::Tables;
use crate::verdict::validate::{self, validate_rows, Claim, ValidationPlan};

/// The templates of `dir`, or the embedded ones, checked as far as they can be before a
/// chart exists (every glyph, the notes' room: [`check_layout`]), so that a bad template
/// fails a job at its start, not after its Monte Carlo.
///
/// # Errors
/// The file, key or glyph the templates get wrong.
pub fn templates(dir: Option<&Path>) -> Result<Layout, LayoutError> {
    let layout = match dir {
        None => Layout::embedded(),
        Some(dir) => Layout::load_dir(dir),
    }?;
    check_layout(&layout)?;
    Ok(layout)
}

/// The validation plan of a chart of the solver's rigs: `cases` over the data's
/// temperatures, each judgement at the share of the chart's error rate that the
/// judgements the chart makes leave it, and how many judgements that is.
pub fn chart_plan(data: &Dataset, tables: &Tables, cases: &Cases) -> (ValidationPlan, u64) {
    let system = data.catalogue.system();
    let mut plan = cases.validation_plan(system);
    let loads = validate::loads_judged(
        &tables.rigging_rows,
        &system.environment,
        system.acceptance.loads,
    );
    let judgements = validate::judgements(&system.acceptance, loads, plan.temperatures_k.len());
    plan.error_rate = validate::per_judgement_rate(&system.acceptance, judgements);
    (plan, judgements)
}

/// The chart of the solver's rigs in `tables`: every row validated with its own rig over
/// the envelope of `data` (rows and temperatures in parallel on the current pool;
/// `progress` is called once per row and temperature), with its claim, provenance
/// (`templates`: the template files it was laid out with) and catalogue record.
pub fn make_chart(
    data: &Dataset,
    tables: &Tables,
    cases: &Cases,
    templates: &[FileHash],
    progress: &(dyn Fn() + Sync),
) -> Chart {
    let system = data.catalogue.system();
    let (plan, judgements) = chart_plan(data, tables, cases);
    let mut results = validate_rows(
        &data.scenario,
        &tables.rigging_rows,
        &system.environment,
        &system.acceptance,
        &plan,
        progress,
    );
    // A row UNDECIDED at the cap goes on, on its own stream, as far as the data allow.
    let open: Vec<&validate::RowResult> = results.iter().collect();
    let again = validate::continue_undecided(
        &data.scenario,
        &tables.rigging_rows,
        &open,
        &system.environment,
        &system.acceptance,
        &plan,
    );
    for (i, r) in again {
        results[i] = r;
    }
    let claim = Claim::new(
        &system.acceptance,
        judgements,
        judgements,
        plan.error_rate,
        plan.design,
        plan.estimator,
    );
    Chart::of_data(
        data,
        tables,
        results,
        claim,
        (plan.seed, plan.cases),
        templates,
    )
}
