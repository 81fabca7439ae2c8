//! A suggestion judged on its whole chart: the changed catalogue designed anew over
//! the whole range, keeping what passed in the current chart where it still passes,
//! and compared with the current chart weight by weight — the weights lost first, then
//! those gained, and the kilograms not passing before and after.

use serde::Serialize;

use crate::chart::compare::{give_reasons, weight_comparison};
use crate::chart::model::ChangeKind as LineKind;
use crate::output::wording::MassRange;
use crate::solver::RiggingRow;
use crate::verdict::validate::Verdict;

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

/// A sum of kilograms, 0 (never −0) when there are none.
pub(super) fn kg_sum(kg: impl Iterator<Item = f64>) -> f64 {
    kg.fold(0.0, |a, b| a + b)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::{DataFiles, Dataset};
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
}
