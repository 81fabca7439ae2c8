//! The two answers of `--suggest` ([`Role`](super::Role)): the best single hardware
//! change ([`best_hardware`]) and the best combination, each an [`Answer`] that carries
//! what the screening on the failing loads found and, once designed, its whole chart.

use serde::Serialize;

use super::change::Change;
use super::trial::Trial;
use super::whole::WholeChart;
use crate::data::design_space::{ChangeClass, ChangeKind, SuggestStep};

/// What the screening on the failing loads said of an answer's changes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Screening {
    /// Failing loads left not passing, kg.
    pub kg_not_passing: f64,
    /// Every failing row was confirmed PASS.
    pub certifies: bool,
}

/// One answer of `--suggest`: its changes as the screening found them, and its whole
/// chart, whose figure is the answer's.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Answer {
    /// The changes, in the order made.
    pub changes: Vec<Change>,
    /// In words.
    pub words: String,
    /// Each change's class, in order: hardware, design space or specification.
    pub classes: Vec<ChangeClass>,
    /// The screening's trial of these changes (its index in
    /// [`Suggestions::trials`](super::Suggestions::trials)).
    pub trial: usize,
    /// What that trial found on the failing loads.
    pub screening: Screening,
    /// Its whole chart against the current one (`None` until designed:
    /// [`Suggestions::judge`](super::Suggestions::judge)).
    pub chart: Option<WholeChart>,
}

impl Answer {
    /// The answer of `trials[i]`.
    pub(super) fn of(trials: &[Trial], i: usize) -> Option<Answer> {
        let t = trials.get(i)?;
        Some(Answer {
            changes: t.changes.clone(),
            words: t.words.clone(),
            classes: t.changes.iter().map(|c| c.kind.class()).collect(),
            trial: i,
            screening: Screening {
                kg_not_passing: t.kg_not_passing,
                certifies: t.certifies(),
            },
            chart: None,
        })
    }

    /// Where the screening and the whole chart disagree: the screening certified every
    /// failing row and the whole chart does not pass every row, or the screening left
    /// some and the whole chart passes all (`false` before the chart is designed).
    pub fn disagrees(&self) -> bool {
        self.chart
            .as_ref()
            .is_some_and(|c| self.screening.certifies != (c.kg_not_passing_after <= 1e-9))
    }
}

/// Of the hardware kinds' single-change `trials`, the one that left the fewest failing
/// kg, if it freed some (`base_kg` as the data are): on a tie the kind ranked first
/// (`steps`), then the smaller size.
pub(super) fn best_hardware(
    trials: &[Trial],
    steps: &[&SuggestStep],
    base_kg: f64,
) -> Option<usize> {
    let rank = |k: ChangeKind| {
        steps
            .iter()
            .position(|s| s.change == k)
            .unwrap_or(usize::MAX)
    };
    trials
        .iter()
        .enumerate()
        .filter(|(_, t)| t.frees_some(base_kg))
        .filter_map(|(i, t)| Some((i, t, t.single()?)))
        .filter(|(_, _, c)| c.kind.class() == ChangeClass::Hardware)
        .min_by(|(_, a, ca), (_, b, cb)| {
            let kg = if (a.kg_not_passing - b.kg_not_passing).abs() <= 1e-9 {
                std::cmp::Ordering::Equal
            } else {
                a.kg_not_passing.total_cmp(&b.kg_not_passing)
            };
            kg.then(rank(ca.kind).cmp(&rank(cb.kind)))
                .then(ca.size().total_cmp(&cb.size()))
        })
        .map(|(i, _, _)| i)
}

/// The trial that left the fewest failing kg (the first on a tie), if it freed some.
pub(super) fn nearest(trials: &[Trial], base_kg: f64) -> Option<usize> {
    trials
        .iter()
        .enumerate()
        .filter(|(_, t)| t.frees_some(base_kg))
        .min_by(|(i, a), (j, b)| a.kg_not_passing.total_cmp(&b.kg_not_passing).then(i.cmp(j)))
        .map(|(i, _)| i)
}

#[cfg(test)]
mod tests {
    use super::super::tests::{embedded, trial};
    use super::super::{ranked, trial_seed, NotPassingRow, Role, Suggestions};
    use super::*;
    use crate::verdict::validate::Verdict;

    #[test]
    fn the_best_hardware_change_is_the_closest_then_the_earlier_kind_then_the_smaller() {
        use ChangeKind::*;
        let (_, data) = embedded();
        let steps = ranked(&data.catalogue.system().design);
        let trials = [
            trial(AddPrimaryMotor, 7.5, 40.0, false),
            trial(AddPrimaryMotor, 5.0, 40.0, false),
            // Refused: never the answer, whatever it would have freed.
            trial(AddPrimaryMotor, 10.0, 0.0, true),
            trial(AddCanopy, 8.5, 40.0, false),
            // A specification change that certifies is not hardware.
            trial(PrimaryBurnTime, 0.96, 0.0, false),
        ];
        // Three at 40 kg: the primary motor (ranked before the canopy), the smaller.
        assert_eq!(best_hardware(&trials, &steps, 60.0), Some(1));
        // Fewer kg left wins over rank and size.
        let mut closer = trials.to_vec();
        closer.push(trial(AddCanopy, 11.5, 20.0, false));
        assert_eq!(best_hardware(&closer, &steps, 60.0), Some(5));
        // Where no hardware change frees any failing load there is none to name.
        assert_eq!(best_hardware(&trials, &steps, 40.0), None);
        // The nearest of all trials: the certifying burn time (the refused motor not).
        assert_eq!(nearest(&trials, 60.0), Some(4));
        let a = Answer::of(&trials, 4).expect("a trial");
        assert!(a.screening.certifies && a.chart.is_none() && !a.disagrees());
        assert_eq!(
            a.classes,
            [crate::data::design_space::ChangeClass::Specification]
        );
    }

    #[test]
    fn an_answer_whose_chart_the_screening_misjudged_says_so() {
        use ChangeKind::*;
        let trials = [trial(PrimaryBurnTime, 0.96, 0.0, false)];
        let mut s = Suggestions {
            not_passing: vec![NotPassingRow {
                from_kg: 1020.0,
                to_kg: 1100.0,
                verdict: Verdict::Fail,
            }],
            trials: trials.to_vec(),
            bisections: Vec::new(),
            table: Vec::new(),
            kinds: Vec::new(),
            hardware: None,
            combination: Answer::of(&trials, 0),
        };
        assert_eq!(s.to_design().len(), 1);
        let chart = |after: f64| WholeChart {
            dir: Role::Combination.dir().to_string(),
            seed: 1,
            rows: 6,
            passed: if after > 0.0 { 3 } else { 6 },
            failed: if after > 0.0 { 3 } else { 0 },
            undecided: 0,
            kg_not_passing_before: 80.0,
            kg_not_passing_after: after,
            kg_lost: 0.0,
            kg_gained: 0.0,
            lost: Vec::new(),
            gained: Vec::new(),
            rigs_changed: 0,
        };
        // The screening certified the failing loads; the whole chart fails 120 kg.
        s.judge(Role::Combination, chart(120.0));
        let c = s.combination.as_ref().expect("an answer");
        assert!(c.disagrees());
        s.judge(Role::Combination, chart(0.0));
        assert!(!s.combination.as_ref().is_some_and(Answer::disagrees));
        // A hardware change that is also the combination: one chart serves both.
        let hw = [trial(AddPrimaryMotor, 6.5, 0.0, false)];
        s.trials = hw.to_vec();
        s.hardware = Answer::of(&hw, 0);
        s.combination = Answer::of(&hw, 0);
        assert!(s.combination_is_hardware());
        assert_eq!(s.to_design().len(), 1);
        s.judge(Role::Hardware, chart(0.0));
        assert_eq!(
            s.combination.as_ref().and_then(|c| c.chart.clone()),
            s.hardware.as_ref().and_then(|c| c.chart.clone())
        );
        // Each answer's chart on a stream of its own.
        assert_ne!(Role::Hardware.seed(11), Role::Combination.seed(11));
        assert_ne!(Role::Hardware.seed(11), 11);
        assert!((0..200).all(|n| trial_seed(11, n) != Role::Combination.seed(11)));
    }
}
