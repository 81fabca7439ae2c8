//! One trial: a change (or a few together) made to the data, and the failing rows'
//! loads designed and confirmed under it, on a chart stream of its own
//! ([`trial_seed`]).

use serde::Serialize;

use super::change::{changed_files, with_added_marks, words, Change, ChangeError};
use crate::data::design_space::ChangeKind;
use crate::data::{DataFiles, Dataset};
use crate::design::result::FieldSettings;
use crate::design::run::{design_ranges, DesignCaseBudget};
use crate::montecarlo::rng::mix64;
use crate::montecarlo::streams::Stream;
use crate::solver::{solve, Tables};
use crate::verdict::validate::{ValidationPlan, Verdict};

/// A row the design could not pass.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct NotPassingRow {
    /// Lightest load, kg.
    pub from_kg: f64,
    /// Heaviest load, kg.
    pub to_kg: f64,
    /// Its verdict.
    pub verdict: Verdict,
}

/// What one change (or a pair of changes) did to the rows the design could not pass.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Trial {
    /// The change, or the two changes made together.
    pub changes: Vec<Change>,
    /// In words.
    pub words: String,
    /// Why it could not be tried, when it could not (the catalogue refused it).
    pub refused: Option<String>,
    /// The chart seed its confirmations ran on (a stream of its own: [`trial_seed`]).
    pub seed: u64,
    /// Rows designed over the failing loads (a load range may be split).
    pub rows: usize,
    /// Of them, confirmed PASS.
    pub passed: usize,
    /// Failing loads still not passing, kg.
    pub kg_not_passing: f64,
    /// For each row of [`Suggestions::not_passing`](super::Suggestions::not_passing),
    /// whether every row designed over its loads was confirmed PASS.
    pub freed: Vec<bool>,
    /// Cases spent (search and confirmation).
    pub cases: u64,
}

impl Trial {
    /// Its change, where it made one alone (refused or not).
    pub fn single(&self) -> Option<Change> {
        match self.changes[..] {
            [c] => Some(c),
            _ => None,
        }
    }

    /// A change of `kind` made alone (refused or not).
    pub(super) fn alone_of(&self, kind: ChangeKind) -> bool {
        self.single().is_some_and(|c| c.kind == kind)
    }

    /// It could be made, and left fewer failing kg than `base_kg` (what the data as
    /// they are leave): it freed some failing load.
    pub fn frees_some(&self, base_kg: f64) -> bool {
        self.refused.is_none() && self.kg_not_passing < base_kg - 1e-9
    }

    /// Every failing load is confirmed PASS under the change.
    pub fn certifies(&self) -> bool {
        self.refused.is_none() && self.rows > 0 && self.passed == self.rows
    }
}

/// The chart seed of the `n`-th trial of a chart seeded with `seed`: every trial
/// confirms on numbers no other trial, the chart, nor the suggestion's chart used.
pub fn trial_seed(seed: u64, n: usize) -> u64 {
    mix64(Stream::Trial.seed(seed) ^ n as u64)
}

/// The data set of `files` and its tables solved from `min_mass_kg`, or why the data
/// layer or the solver refuses them.
pub(super) fn read_solved(
    files: &DataFiles,
    min_mass_kg: f64,
) -> Result<(Dataset, Tables), ChangeError> {
    let data = Dataset::from_files(files)?;
    let tables = solve(&data.catalogue, min_mass_kg)?;
    Ok((data, tables))
}

/// What every trial designs: the loads not passing, under a trial's plan, the chart's
/// budget and field settings.
pub(super) struct Loads<'a> {
    pub(super) ranges: &'a [(f64, f64)],
    pub(super) plan: &'a ValidationPlan,
    pub(super) budget: DesignCaseBudget,
    pub(super) held: &'a FieldSettings,
}

pub(super) fn try_changes(
    changes: &[Change],
    files: &DataFiles,
    data: &Dataset,
    min_mass_kg: f64,
    loads: &Loads<'_>,
) -> Trial {
    let Loads {
        ranges,
        plan,
        budget,
        held,
    } = *loads;
    let mut trial = Trial {
        changes: changes.to_vec(),
        words: words(changes),
        refused: None,
        seed: plan.seed,
        rows: 0,
        passed: 0,
        kg_not_passing: kg_sum(ranges.iter().map(|(a, b)| b - a)),
        freed: vec![false; ranges.len()],
        cases: 0,
    };
    let made = changed_files(changes, files, data).and_then(|f| read_solved(&f, min_mass_kg));
    let (changed_data, tables) = match made {
        Ok(c) => c,
        Err(why) => {
            trial.refused = Some(why.to_string());
            return trial;
        }
    };
    let held = with_added_marks(held, data, &changed_data);
    let data = changed_data;
    let rows = design_ranges(&data, &tables, ranges, plan, budget, &held, &|| {});
    trial.rows = rows.len();
    trial.passed = rows
        .iter()
        .filter(|r| r.result.verdict == Verdict::Pass)
        .count();
    trial.kg_not_passing = kg_sum(
        rows.iter()
            .filter(|r| r.result.verdict != Verdict::Pass)
            .map(|r| r.result.row.to_kg - r.result.row.from_kg),
    );
    trial.freed = ranges
        .iter()
        .map(|&(a, b)| {
            let within: Vec<_> = rows
                .iter()
                .filter(|r| r.result.row.from_kg >= a && r.result.row.to_kg <= b)
                .collect();
            !within.is_empty() && within.iter().all(|r| r.result.verdict == Verdict::Pass)
        })
        .collect();
    trial.cases = rows
        .iter()
        .map(|r| r.design.search_cases + r.design.confirmation_cases)
        .sum();
    trial
}

/// A sum of kilograms, 0 (never −0) when there are none.
pub(super) fn kg_sum(kg: impl Iterator<Item = f64>) -> f64 {
    kg.fold(0.0, |a, b| a + b)
}
