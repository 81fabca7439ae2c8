//! A suggestion judged on its whole chart: the changed catalogue designed anew over
//! the whole range, keeping what passed in the current chart where it still passes,
//! and compared with the current chart weight by weight — the weights lost first, then
//! those gained, and the kilograms not passing before and after.

use serde::Serialize;

use super::change::{changed_files, words, Change, ChangeError};
use super::trial::{kg_sum, read_solved};
use crate::chart::compare::{give_reasons, weight_comparison};
use crate::chart::model::ChangeKind as LineKind;
use crate::data::edit::set_json;
use crate::data::{DataFiles, Dataset, SYSTEM_FILE};
use crate::design::run::{DesignCaseBudget, Designed};
use crate::montecarlo::rng::mix64;
use crate::montecarlo::streams::Stream;
use crate::output::wording::MassRange;
use crate::solver::{RiggingRow, Tables};
use crate::verdict::validate::{ValidationPlan, Verdict};

/// The chart seed of a suggestion for a chart seeded with `seed` (the hardware
/// answer's: [`Role::seed`]).
pub fn suggestion_seed(seed: u64) -> u64 {
    Stream::Suggest.seed(seed)
}

/// The two answers of `--suggest`, each with a whole chart of its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Role {
    /// The best single hardware change.
    Hardware,
    /// The best combination.
    Combination,
}

impl Role {
    /// Where its chart, and its changed data under `data/`, are written, under the
    /// output directory.
    pub fn dir(self) -> &'static str {
        match self {
            Role::Hardware => "suggested/hardware",
            Role::Combination => "suggested/combination",
        }
    }

    /// Whose chart it is, in words: "the hardware change's", "the combination's".
    pub fn whose(self) -> &'static str {
        match self {
            Role::Hardware => "the hardware change's",
            Role::Combination => "the combination's",
        }
    }

    /// The seed of its chart, for a chart seeded with `seed`: a stream of its own,
    /// which neither the chart, nor any trial ([`trial_seed`](super::trial_seed)), nor
    /// the other answer used.
    pub fn seed(self, seed: u64) -> u64 {
        match self {
            Role::Hardware => suggestion_seed(seed),
            Role::Combination => mix64(suggestion_seed(seed) ^ 1),
        }
    }
}

/// A stretch of weights whose instruction the suggestion's chart changes.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WeightChange {
    /// Its weights, kg and whole pounds.
    #[serde(flatten)]
    pub range: MassRange,
    /// The verdicts there, in the current chart and in the suggestion's.
    pub verdicts: (Verdict, Verdict),
    /// For a weight lost, why: the design's own reason where it gives one
    /// ([`Designed::loss_reasons`](crate::design::run::Designed::loss_reasons)), else
    /// what the two charts themselves tell.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reason: Option<String>,
}

impl WeightChange {
    /// Its width, kg.
    pub fn kg(&self) -> f64 {
        self.range.to_kg - self.range.from_kg
    }
}

/// A suggestion's whole chart, as a rigger would get it, against the current chart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WholeChart {
    /// Where it is written, under the output directory (`suggested/hardware`).
    pub dir: String,
    /// The chart seed it was confirmed on (a stream no trial used).
    pub seed: u64,
    /// Its rows.
    pub rows: usize,
    /// Of them, PASS.
    pub passed: usize,
    /// FAIL.
    pub failed: usize,
    /// UNDECIDED.
    pub undecided: usize,
    /// Kilograms not passing in the current chart.
    pub kg_not_passing_before: f64,
    /// Kilograms not passing in this one (the sum of its rows not passing).
    pub kg_not_passing_after: f64,
    /// Kilograms passing in the current chart and not in this one.
    pub kg_lost: f64,
    /// Kilograms passing in this chart and not in the current one.
    pub kg_gained: f64,
    /// The weights lost (PASS → not PASS), lightest first.
    pub lost: Vec<WeightChange>,
    /// The weights gained (not PASS → PASS), lightest first.
    pub gained: Vec<WeightChange>,
    /// Stretches passing in both charts, rigged otherwise in this one.
    pub rigs_changed: usize,
}

impl WholeChart {
    /// The whole chart whose rows are `new` (each rig and its verdict, in mass order),
    /// written to `dir` and confirmed on `seed`, against the current chart's `current`;
    /// each weight lost takes the first of `reasons` (the design's own, each a range of
    /// loads, kg, and why) that overlaps it ([`give_reasons`]).
    pub fn of(
        current: &[(RiggingRow, Verdict)],
        new: &[(RiggingRow, Verdict)],
        reasons: &[(f64, f64, String)],
        dir: &str,
        seed: u64,
    ) -> WholeChart {
        let (mut lines, _) = weight_comparison(current, new);
        give_reasons(&mut lines, reasons);
        let changes = |kind: LineKind| -> Vec<WeightChange> {
            lines
                .iter()
                .filter(|l| l.kind == kind)
                .filter_map(|l| {
                    Some(WeightChange {
                        range: l.range,
                        verdicts: l.verdicts?,
                        reason: l.reason.clone(),
                    })
                })
                .collect()
        };
        let (lost, gained) = (
            joined(changes(LineKind::WeightLost)),
            joined(changes(LineKind::WeightGained)),
        );
        let not_passing = |rows: &[(RiggingRow, Verdict)]| -> f64 {
            kg_sum(
                rows.iter()
                    .filter(|(_, v)| *v != Verdict::Pass)
                    .map(|(r, _)| r.to_kg - r.from_kg),
            )
        };
        let count = |v: Verdict| new.iter().filter(|(_, x)| *x == v).count();
        WholeChart {
            dir: dir.to_string(),
            seed,
            rows: new.len(),
            passed: count(Verdict::Pass),
            failed: count(Verdict::Fail),
            undecided: count(Verdict::Undecided),
            kg_not_passing_before: not_passing(current),
            kg_not_passing_after: not_passing(new),
            kg_lost: kg_sum(lost.iter().map(WeightChange::kg)),
            kg_gained: kg_sum(gained.iter().map(WeightChange::kg)),
            lost,
            gained,
            rigs_changed: lines
                .iter()
                .filter(|l| l.kind == LineKind::WeightRigChanged)
                .count(),
        }
    }

    /// Every row passes.
    pub fn all_pass(&self) -> bool {
        self.rows > 0 && self.passed == self.rows
    }
}

/// A suggestion's whole chart: the changed data and its design.
pub struct Suggested {
    /// The changes.
    pub changes: Vec<Change>,
    /// The changed data files (write them to adopt the change).
    pub files: DataFiles,
    /// The changed data set.
    pub data: Dataset,
    /// Its tables.
    pub tables: Tables,
    /// The plan of its chart (a chart seed of its own, [`Role::seed`]).
    pub plan: ValidationPlan,
    /// Its design.
    pub designed: Designed,
    /// Its figure against the current chart.
    pub whole: WholeChart,
    /// Why weights the current chart passed do not pass in it, as the design tells
    /// ([`Designed::loss_reasons`]): for its comparison with the current chart.
    pub reasons: Vec<(f64, f64, String)>,
}

/// The rows of `designed` as a comparison reads them: each rig and its verdict, in
/// mass order.
pub fn chart_rows(designed: &Designed) -> Vec<(RiggingRow, Verdict)> {
    designed
        .rows
        .iter()
        .map(|r| (r.result.row.clone(), r.result.verdict))
        .collect()
}

/// The `not_for_rigging` reason of a suggestion's data: what was changed, and that it
/// is not the hardware until it is.
pub fn not_for_rigging(changes: &[Change]) -> String {
    format!(
        "a catalogue changed by retrorig design --suggest ({}); not for rigging until the changes are real hardware and data",
        words(changes)
    )
}

/// What a suggestion's whole chart is designed with: the data as they are, the
/// chart's plan and budget, and the current chart's rows (each rig and its verdict),
/// whose passing rigs it keeps where they still pass.
pub struct Current<'a> {
    /// The data files as they are (the changes edit them).
    pub files: &'a DataFiles,
    /// The data set they give.
    pub data: &'a Dataset,
    /// Its tables.
    pub tables: &'a Tables,
    /// The chart's plan (the suggestion's chart takes a seed of its own).
    pub plan: &'a ValidationPlan,
    /// The search's budget.
    pub budget: DesignCaseBudget,
    /// The current chart's rows.
    pub rows: &'a [(RiggingRow, Verdict)],
}

/// The whole chart of `changes`, the answer of `role`: the changed catalogue designed
/// anew over the whole range, keeping the current chart's passing rigs where they
/// still pass ([`crate::design::run::design`] given the current rows), confirmed on the
/// answer's own chart stream ([`Role::seed`]), its data marked not for rigging
/// ([`not_for_rigging`]), and its figure against the current chart ([`WholeChart`]).
///
/// # Errors
/// Why the catalogue refuses the change (not for a change [`suggest`](super::suggest()) returned).
pub fn suggested_chart(
    changes: &[Change],
    role: Role,
    current: &Current<'_>,
    progress: &(dyn Fn() + Sync),
) -> Result<Suggested, ChangeError> {
    // The changed catalogue is not the hardware: its data, and every chart made from
    // them, say so.
    let files = set_json(
        &changed_files(changes, current.files, current.data)?,
        SYSTEM_FILE,
        &[("not_for_rigging", not_for_rigging(changes).into())],
    )?;
    let (data, tables) = read_solved(&files, current.tables.min_mass_kg)?;
    let plan = ValidationPlan {
        seed: role.seed(current.plan.seed),
        ..current.plan.clone()
    };
    let designed = crate::design::run::design(
        &data,
        &tables,
        &plan,
        current.budget,
        Some(current.rows),
        progress,
    );
    let reasons = designed.loss_reasons();
    let whole = WholeChart::of(
        current.rows,
        &chart_rows(&designed),
        &reasons,
        role.dir(),
        plan.seed,
    );
    Ok(Suggested {
        changes: changes.to_vec(),
        files,
        data,
        tables,
        plan,
        designed,
        whole,
        reasons,
    })
}

/// `changes` (lightest first) with neighbours that touch, changed alike (the same
/// verdicts and reason), joined: a stretch the comparison cut at a boundary of either
/// chart reads as one range of weights.
fn joined(changes: Vec<WeightChange>) -> Vec<WeightChange> {
    let mut out: Vec<WeightChange> = Vec::with_capacity(changes.len());
    for c in changes {
        match out.last_mut() {
            Some(l)
                if (l.range.to_kg - c.range.from_kg).abs() < 1e-9
                    && l.verdicts == c.verdicts
                    && l.reason == c.reason =>
            {
                l.range = MassRange::row(l.range.from_kg, c.range.to_kg);
            }
            _ => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::super::tests::embedded;
    use super::*;
    use crate::data::design_space::ChangeKind;
    use crate::solver::solve;

    /// The embedded solver's rows from 900 kg, with `verdicts` in turn (the last
    /// repeated).
    fn rows(verdicts: &[Verdict]) -> Vec<(RiggingRow, Verdict)> {
        let data = Dataset::from_files(&DataFiles::embedded()).expect("embedded data");
        let tables = solve(&data.catalogue, 900.0).expect("solves");
        tables
            .rigging_rows
            .iter()
            .take(4)
            .enumerate()
            .map(|(i, r)| (r.clone(), verdicts[i.min(verdicts.len() - 1)]))
            .collect()
    }

    #[test]
    fn the_whole_charts_figure_adds_up_from_the_weights_it_changes() {
        use Verdict::*;
        let current = rows(&[Pass, Fail, Fail, Pass]);
        let new = rows(&[Fail, Pass, Undecided, Pass]);
        let w = WholeChart::of(&current, &new, &[], "suggested/hardware", 7);
        let width = |i: usize| current[i].0.to_kg - current[i].0.from_kg;
        // The first row lost, the second gained; the third not passing in both.
        assert_eq!(w.lost.len(), 1);
        assert_eq!(w.gained.len(), 1);
        assert_eq!(w.lost[0].verdicts, (Pass, Fail));
        assert_eq!(w.gained[0].verdicts, (Fail, Pass));
        assert!((w.kg_lost - width(0)).abs() < 1e-9);
        assert!((w.kg_gained - width(1)).abs() < 1e-9);
        assert!((w.kg_not_passing_before - width(1) - width(2)).abs() < 1e-9);
        assert!((w.kg_not_passing_after - width(0) - width(2)).abs() < 1e-9);
        // Before, less what was gained, plus what was lost, is after.
        assert!(
            (w.kg_not_passing_before - w.kg_gained + w.kg_lost - w.kg_not_passing_after).abs()
                < 1e-9
        );
        assert_eq!((w.rows, w.passed, w.failed, w.undecided), (4, 2, 1, 1));
        assert!(!w.all_pass());
        // The same rows: nothing changes.
        let same = WholeChart::of(&current, &current, &[], "suggested/hardware", 7);
        assert!(same.lost.is_empty() && same.gained.is_empty() && same.rigs_changed == 0);
        assert_eq!(same.kg_not_passing_before, same.kg_not_passing_after);
        // A lost weight takes the design's reason where one overlaps it, else the
        // comparison's own; a gained weight has none.
        let (from, to) = (current[0].0.from_kg, current[0].0.to_kg);
        let why = vec![(
            from + 1.0,
            to - 1.0,
            "its rig did not pass again".to_string(),
        )];
        let w = WholeChart::of(&current, &new, &why, "suggested/hardware", 7);
        assert_eq!(
            w.lost[0].reason.as_deref(),
            Some("its rig did not pass again")
        );
        assert_eq!(w.gained[0].reason, None);
        let w = WholeChart::of(&current, &new, &[], "suggested/hardware", 7);
        assert!(w.lost[0]
            .reason
            .as_ref()
            .is_some_and(|r| r.contains("the same rig")));
    }

    #[test]
    fn a_suggestions_data_are_marked_not_for_rigging_in_one_added_line() {
        let (files, _) = embedded();
        let why = not_for_rigging(&[Change {
            kind: ChangeKind::AddCanopy,
            value: 8.5,
        }]);
        let marked = set_json(
            &files,
            SYSTEM_FILE,
            &[("not_for_rigging", why.clone().into())],
        )
        .expect("edits");
        let text = |f: &DataFiles| {
            String::from_utf8_lossy(f.get(SYSTEM_FILE).unwrap_or_default()).into_owned()
        };
        let (before, after) = (text(&files), text(&marked));
        // The last member gains a comma, and one line is added before the closing
        // brace: nothing else moves.
        let member = format!(
            ",\n  \"not_for_rigging\": {}",
            serde_json::Value::from(why.as_str())
        );
        assert!(after.contains(&member), "{after}");
        assert_eq!(after.replacen(&member, "", 1), before);
        let data = Dataset::from_files(&marked).expect("reads");
        assert_eq!(
            data.catalogue.system().not_for_rigging.as_deref(),
            Some(why.as_str())
        );
        assert!(why.contains("add a 8.5 m canopy") && why.contains("not for rigging"));
        // A reason over two lines, or blank, is refused naming the key.
        for bad in ["two\nlines", "  "] {
            let f =
                set_json(&files, SYSTEM_FILE, &[("not_for_rigging", bad.into())]).expect("edits");
            let e = Dataset::from_files(&f).expect_err("refused").to_string();
            assert!(e.contains("not_for_rigging"), "{e}");
        }
        assert_eq!(
            Dataset::from_files(&files)
                .expect("reads")
                .catalogue
                .system()
                .not_for_rigging,
            None
        );
    }
}
