//! What a design produces, without writing anything: the chart built from the
//! confirmations (the same [`Chart`] `chart` writes) and the `design.json` record, and
//! the exporter of `design.json` and `suggestions.json`. The command line writes them.

use serde::Serialize;

use crate::chart::model::{Chart, DesignChange, DesignPage, DiagnosedRow};
use crate::data::design_space::{DesignSpace, LevelSpace, SettingSpace};
use crate::data::Dataset;
use crate::design::eval::search_seed;
use crate::design::result::{CaseBudgetRecord, Continuation, DesignReport, DesignedRow, Totals};
use crate::design::run::{DesignCaseBudget, Designed};
use crate::output::wording;
use crate::render::export::{ExportError, Exporter};
use crate::verdict::validate::ValidationPlan;

/// A record a design writes beside the chart as pretty JSON: `design.json` (the
/// [`DesignReport`]), `suggestions.json` (the [`crate::suggest::Suggestions`]).
pub struct JsonFile<'a, T: Serialize> {
    /// Its file name.
    pub name: &'static str,
    /// The record written.
    pub value: &'a T,
}

impl<T: Serialize> Exporter for JsonFile<'_, T> {
    fn file_name(&self) -> &'static str {
        self.name
    }

    fn render(&self, _chart: &Chart) -> Result<Vec<u8>, ExportError> {
        let mut v = serde_json::to_vec_pretty(self.value).map_err(|e| ExportError::Render {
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
    plan: &ValidationPlan,
    budget: &DesignCaseBudget,
    designed: Designed,
    templates: &[crate::chart::model::FileHash],
) -> (Chart, DesignReport) {
    let sys = data.catalogue.system();
    let rows: Vec<_> = designed.rows.iter().map(|r| r.design.clone()).collect();
    let claim = designed.claim(data, plan);
    let results = designed.rows.into_iter().map(|r| r.result).collect();
    let mut chart = Chart::of_data(
        data,
        tables,
        results,
        claim,
        (plan.seed, plan.cases),
        templates,
    );
    let prov = chart.provenance.clone();
    let s = budget.search;
    let design = DesignReport {
        provenance: prov,
        search_seed: search_seed(plan.seed),
        space: sys.design.clone(),
        settings: designed.settings.clone(),
        tradeoff: designed.tradeoff.clone(),
        budget: CaseBudgetRecord {
            screen_cases: s.screen_cases,
            refine_cases: s.refine_cases,
            test_cases: [s.test_cases, s.test_max_cases],
            refine_combos: s.refine_combos,
            confirmations: budget.confirmations,
            max_depth: budget.max_depth,
        },
        totals: Totals::of(&rows, &tables.rigging_rows, designed.exploration_cases),
        rows,
    };
    chart.design = Some(design_page(&chart, &design));
    (chart, design)
}

/// Field settings in words, to the hundredth as the chart prints them: "3.30 and
/// 3.50 m", "0.10, 0.15 and 0.20 s".
fn list(values: &[f64], unit: &str) -> String {
    let words: Vec<String> = values.iter().map(|v| wording::setting(*v)).collect();
    let text = match words.as_slice() {
        [] => String::new(),
        [one] => one.clone(),
        [init @ .., last] => format!("{} and {last}", init.join(", ")),
    };
    format!("{text} {unit}")
}

/// The design page of `chart`, designed as `d` records.
pub fn design_page(chart: &Chart, d: &DesignReport) -> DesignPage {
    DesignPage {
        summary: summary(d),
        budget: budget(chart, d),
        tradeoff: tradeoff(d),
        changed: changed(chart, d),
        held_back: held_back(chart, d),
    }
}

/// The page's opening sentences: what was designed, on which random numbers, the rows
/// that do not pass, and the field settings.
fn summary(d: &DesignReport) -> Vec<String> {
    let t = &d.totals;
    let p = &d.provenance;
    let mut summary = vec![format!(
        "This chart was designed by retrorig design. The solver gave {} rows; each was searched for a rig that meets the acceptance criteria at every temperature of the envelope, and {} were split where no rig passed the whole row, giving {} rows, {} of them changed from the solver's rig.",
        t.solver_rows, t.solver_rows_split, t.rows, t.rows_changed
    ),
    format!(
        "The search ran on random numbers of its own (seed {}). Every verdict and figure in this chart comes from a confirmation of the chosen rig ({} cases per row and temperature at the first look, more where a judgement was still open) on the chart's random numbers (seed {}), which the search never used, so picking the best of many noisy estimates does not flatter the chart.",
        d.search_seed,
        wording::count(p.cases_per_row_temperature),
        p.seed
    )];
    let continued: Vec<&Continuation> = d.rows.iter().filter_map(DesignedRow::continued).collect();
    if let Some(first) = continued.first() {
        let of = |v| continued.iter().filter(|c| c.to == v).count();
        use crate::verdict::validate::Verdict;
        summary.push(format!(
            "{} row(s) were UNDECIDED at the run's cap; their tests were continued on their own random numbers up to {} cases a judgement, as the data allow (acceptance.undecided_max_cases), taking at most {} cases: {} now pass, {} fail, {} are still UNDECIDED.",
            continued.len(),
            wording::count(first.cap),
            wording::count(continued.iter().map(|c| c.cases).max().unwrap_or(0)),
            of(Verdict::Pass),
            of(Verdict::Fail),
            of(Verdict::Undecided)
        ));
    }
    let not_passing = t.failed + t.undecided;
    if not_passing > 0 {
        summary.push(format!(
            "{not_passing} row(s) do not pass with any rig the design space allows: each keeps the best rig found and is marked DO NOT RIG in the chart, which says what to do instead (the ballast that takes its loads to a passing row, or the engineering authority); why it fails opens this annex; what held each back (the bounds of the design space its rig sits on) and how its landings fail are listed at the end of this section. retrorig design --suggest tries catalogue changes for them."
        ));
    }
    summary.push(format!(
        "Field settings: the rows use probe marks {} and delays {}; {}. The table of budgets below gives, for each number of distinct settings, the rows that pass and the kilograms that do not, as the search's own test judged them on its random numbers and as their confirmations on the chart's judged them (the search's test stops at its own cap where a confirmation goes on; the chart's own verdicts are judged again for the chart-wide claim): what the chart's budget cost against more settings, and what fewer would cost.",
        list(&d.settings.probe_lengths_m, "m"),
        list(&d.settings.delays_s, "s"),
        d.tradeoff
            .iter()
            .find(|t| t.chosen)
            .map_or_else(|| "every row its own".to_string(), |t| format!("the chart's budget is {}", t.words()))
    ));
    summary
}

/// The page's budget table, (label, value) in print order: what the design spent,
/// then the search it ran and the space it searched.
fn budget(chart: &Chart, d: &DesignReport) -> Vec<(String, String)> {
    let mut budget = spent(&d.totals);
    budget.extend(searched(chart, d));
    budget
}

/// The rows designed and the rigs and cases they cost.
fn spent(t: &Totals) -> Vec<(String, String)> {
    let mut budget = vec![
        (
            "Rows".to_string(),
            format!(
                "{} designed from {} solver rows: {} pass, {} fail, {} undecided",
                t.rows, t.solver_rows, t.passed, t.failed, t.undecided
            ),
        ),
        (
            "Candidates tried".to_string(),
            wording::count(t.candidates_tried as u64),
        ),
        ("Search cases".to_string(), wording::count(t.search_cases)),
        (
            "Confirmation cases".to_string(),
            wording::count(t.confirmation_cases),
        ),
    ];
    if t.exploration_cases > 0 {
        budget.push((
            "Other budgets' cases".to_string(),
            wording::count(t.exploration_cases),
        ));
    }
    budget
}

/// The search's stages and limits, the design space it searched, what it minimised,
/// and what the chart holds.
fn searched(chart: &Chart, d: &DesignReport) -> Vec<(String, String)> {
    let (t, b, space) = (&d.totals, &d.budget, &d.space);
    vec![
        (
            "Search stages".to_string(),
            format!(
                "screening {}, refining {}, test {} to {} cases per temperature; up to {} level combinations refined per row",
                wording::count(b.screen_cases),
                wording::count(b.refine_cases),
                wording::count(b.test_cases[0]),
                wording::count(b.test_cases[1]),
                b.refine_combos
            ),
        ),
        (
            "Confirmations".to_string(),
            format!(
                "up to {} per row before it is split; up to {} cuts from a solver row",
                b.confirmations, b.max_depth
            ),
        ),
        ("Probe length".to_string(), setting(&space.probe_length_m, "m")),
        ("Delay".to_string(), setting(&space.delay_s, "s")),
        ("Levels".to_string(), levels(space)),
        (
            "Parachutes".to_string(),
            if space.any_cluster_in_band {
                "any cluster in the descent-velocity band".to_string()
            } else {
                "the solver's cluster".to_string()
            },
        ),
        (
            "Narrowest row".to_string(),
            format!(
                "{} kg, or what the scale tells apart where that is wider: 2 × 1.96 σ × the row's mass ({})",
                wording::mass(space.min_row_kg),
                crate::chart::build::weighing(chart.validation.environment.weighing_sd_rel)
            ),
        ),
        (
            "Minimised".to_string(),
            space
                .objective
                .iter()
                .map(|o| o.name())
                .collect::<Vec<_>>()
                .join(", then "),
        ),
        (
            "Chart".to_string(),
            format!(
                "{} motors in the packs; {} probe lengths and {} delays",
                wording::count(u64::from(t.motors)),
                t.distinct_probe_lengths,
                t.distinct_delays
            ),
        ),
    ]
}

/// A field setting's space in words: its first and last value, how many there are,
/// and how many the chart may use.
fn setting(s: &SettingSpace, unit: &str) -> String {
    match (s.values.first(), s.values.last()) {
        (Some(a), Some(b)) => format!(
            "{a} to {b} {unit}, {} values{}",
            s.values.len(),
            match s.distinct {
                None => ", per row".to_string(),
                Some(n) => format!(", at most {n} in the chart"),
            }
        ),
        _ => "the system's value".to_string(),
    }
}

/// The level windows in words.
fn levels(space: &DesignSpace) -> String {
    let every = |l: &LevelSpace| {
        if l.any_pack {
            " (any pack the motors make, where the table's levels fail)"
        } else {
            ""
        }
    };
    format!(
        "primary within {} G{} and sustainer within {} G{} of the target ratio",
        space.primary.ratio_within_g,
        every(&space.primary),
        space.sustainer.ratio_within_g,
        every(&space.sustainer)
    )
}

/// The rows whose rig or range differs from the solver's, with what changed.
fn changed(chart: &Chart, d: &DesignReport) -> Vec<DesignChange> {
    d.rows
        .iter()
        .zip(&chart.rows)
        .enumerate()
        .filter(|(_, (r, _))| r.changed())
        .map(|(i, (r, c))| DesignChange {
            row: i + 1,
            range: c.range,
            verdict: r.verdict,
            changes: r.changes.iter().map(ToString::to_string).collect(),
        })
        .collect()
}

/// The rows that do not pass: what held each back and how it fails, in words.
fn held_back(chart: &Chart, d: &DesignReport) -> Vec<DiagnosedRow> {
    d.rows
        .iter()
        .zip(&chart.rows)
        .enumerate()
        .filter_map(|(i, (r, c))| {
            r.held_back.as_ref().map(|h| DiagnosedRow {
                row: i + 1,
                range: c.range,
                verdict: r.verdict,
                bounds: h.bounds_words(),
                failure: h.failure.words(),
                braking: h.balance_words(),
                families: h.families_words(),
            })
        })
        .collect()
}

/// The trade-off table: each budget of distinct settings (the chart's marked) and what
/// it passes.
fn tradeoff(d: &DesignReport) -> Vec<(String, String)> {
    d.tradeoff
        .iter()
        .map(|t| {
            (
                format!(
                    "{}{}",
                    t.words(),
                    if t.chosen { " (this chart)" } else { "" }
                ),
                format!(
                    "{} of {} rows pass the search's test, {} kg not; {} confirmed, {} kg not; uses {} probe length(s), {} delay(s)",
                    t.rows_passing,
                    t.rows,
                    wording::mass(t.kg_not_passing),
                    t.rows_confirmed,
                    wording::mass(t.kg_not_confirmed),
                    t.probe_lengths_used,
                    t.delays_used
                ),
            )
        })
        .collect()
}
