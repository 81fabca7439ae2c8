//! Suggestions (`design --suggest`): where the design space holds no rig that passes a
//! row, screen the changes the data list (`design.suggest`) on the failing loads, pick
//! two answers — the best single hardware change, and the best combination — and judge
//! each on its whole chart, designed anew over the whole range and compared with the
//! current chart weight by weight. The order of the trials and why their verdicts can
//! be trusted: see docs/design.md, *How the suggestions are tried*.
//!
//! `change.rs`: a change, its words and size, and the edit of the data files that makes
//! it; `trial.rs`: one trial, designed and confirmed on the failing loads; `probe.rs`:
//! bisection and refinement between grid points; `combine.rs`: changes made together;
//! `answer.rs`: the two answers and how they are picked from the trials; `whole.rs`: an
//! answer's whole chart ([`suggested_chart`], where it is written and its seed:
//! [`Role`]) against the current one; this file: the order of the trials ([`suggest`])
//! and what they found, kind by kind and row by row.

use serde::Serialize;

use crate::data::design_space::{ChangeKind, DesignSpace, SuggestStep};
use crate::data::DataFiles;
use crate::data::Dataset;
use crate::design::result::FieldSettings;
use crate::design::run::{DesignCaseBudget, Designed};
use crate::solver::Tables;
use crate::verdict::validate::{ValidationPlan, Verdict};

mod answer;
mod change;
mod combine;
mod probe;
mod trial;
mod whole;

pub use answer::{Answer, Screening};
pub use change::{lowered_floor, widened, words, Change, ChangeError};
pub use combine::MAX_CHANGES;
pub use probe::{bisect, bisect_on, refine_grid, to_grid, Bisection, Refinement, TrialOutcome};
pub use trial::{trial_seed, NotPassingRow, Trial};
pub use whole::{
    chart_rows, not_for_rigging, suggested_chart, suggestion_seed, Current, Role, Suggested,
    WeightChange, WholeChart,
};

use answer::{best_hardware, nearest};
use combine::{extended, same_changes};
use trial::{try_changes, Loads};

/// How far one kind's changes got, alone, on the failing rows.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KindReach {
    /// The kind.
    pub kind: ChangeKind,
    /// Sizes tried (grid values, bisection and refinement probes), refused ones too.
    pub tried: usize,
    /// Of them, refused by the catalogue.
    pub refused: usize,
    /// The largest size tried that could be made (`None`: none could).
    pub largest: Option<Change>,
    /// Failing loads left not passing by it, kg.
    pub largest_kg_left: f64,
    /// The size that left the fewest kg not passing (the smaller on a tie; `None`: no
    /// size freed any).
    pub closest: Option<Change>,
    /// Failing loads it left not passing, kg.
    pub closest_kg_left: f64,
    /// Failing rows freed by some size of the kind.
    pub rows_freed: usize,
    /// Its smallest change that certifies every failing row, if any.
    pub certifies: Option<Change>,
}

/// The kinds of `space` in the order they are tried and ranked: hardware first, then
/// the design space, then specifications
/// ([`ChangeClass`](crate::data::design_space::ChangeClass)), the data's order within
/// a class.
pub fn ranked(space: &DesignSpace) -> Vec<&SuggestStep> {
    let mut steps: Vec<&SuggestStep> = space.suggest.iter().collect();
    // Stable: the data's order within a class.
    steps.sort_by_key(|s| s.change.class());
    steps
}

/// Kind by kind (`steps`, in rank order), over the single-change `trials`: what
/// [`KindReach`] says, with `base_kg` not passing as the data are.
fn reach(
    trials: &[Trial],
    steps: &[&SuggestStep],
    base_kg: f64,
    certifying: &[Change],
) -> Vec<KindReach> {
    steps
        .iter()
        .map(|step| {
            let kind = step.change;
            let of_kind: Vec<&Trial> = trials.iter().filter(|t| t.alone_of(kind)).collect();
            let made: Vec<&&Trial> = of_kind.iter().filter(|t| t.refused.is_none()).collect();
            let largest = made
                .iter()
                .max_by(|a, b| a.changes[0].size().total_cmp(&b.changes[0].size()));
            // Only a size that freed something is the closest.
            let closest = made
                .iter()
                .filter(|t| t.frees_some(base_kg))
                .min_by(|a, b| {
                    a.kg_not_passing
                        .total_cmp(&b.kg_not_passing)
                        .then(a.changes[0].size().total_cmp(&b.changes[0].size()))
                });
            let rows = made.first().map_or(0, |t| t.freed.len());
            KindReach {
                kind,
                tried: of_kind.len(),
                refused: of_kind.len() - made.len(),
                largest: largest.map(|t| t.changes[0]),
                largest_kg_left: largest.map_or(base_kg, |t| t.kg_not_passing),
                closest: closest.map(|t| t.changes[0]),
                closest_kg_left: closest.map_or(base_kg, |t| t.kg_not_passing),
                rows_freed: (0..rows)
                    .filter(|&i| {
                        made.iter()
                            .any(|t| t.freed.get(i).copied().unwrap_or(false))
                    })
                    .count(),
                certifies: certifying.iter().find(|c| c.kind == kind).copied(),
            }
        })
        .collect()
}

/// The bisection of one kind: towards every failing row where its largest size
/// certifies them all (`certifies`), else towards the rows the largest size freed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct KindBisection {
    /// The kind.
    pub kind: ChangeKind,
    /// Its largest size certifies every failing row.
    pub certifies: bool,
    /// Its probes.
    pub bisection: Bisection,
}

/// What it would take to free one row, by one kind of change: a cell of the "what it
/// would take" table ([`WouldTakeRow`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WouldTakeCell {
    /// The kind.
    pub kind: ChangeKind,
    /// The smallest change of the kind tried that freed the row (`None`: none did).
    pub change: Option<Change>,
    /// In words, or the largest tried when none freed it.
    pub words: String,
}

/// The "what it would take" table's row: one failing row, every kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct WouldTakeRow {
    /// Lightest load, kg.
    pub from_kg: f64,
    /// Heaviest load, kg.
    pub to_kg: f64,
    /// Per kind, in rank order.
    pub kinds: Vec<WouldTakeCell>,
}

/// The outcome of `design --suggest`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Suggestions {
    /// The rows the design could not pass with the catalogue as it is.
    pub not_passing: Vec<NotPassingRow>,
    /// Every change tried, in order.
    pub trials: Vec<Trial>,
    /// Per bisected kind, its probes.
    pub bisections: Vec<KindBisection>,
    /// Per failing row, the smallest change of each kind tried that freed it.
    pub table: Vec<WouldTakeRow>,
    /// Kind by kind, how far its changes got: the largest tried, the closest, the
    /// rows freed.
    pub kinds: Vec<KindReach>,
    /// The best single hardware change: of the hardware kinds' trials alone, the one
    /// that left the fewest failing kg (on a tie the earlier kind, then the smaller
    /// size); `None` where none freed any.
    pub hardware: Option<Answer>,
    /// The best combination: the first single change in rank order that certifies
    /// every failing row; else the first combination of up to [`MAX_CHANGES`] that
    /// does, searched from the best hardware change, then from the nearest single
    /// change; else the change or combination tried that left the fewest failing kg
    /// (its screening does not certify); `None` where nothing freed any.
    pub combination: Option<Answer>,
}

impl Suggestions {
    /// Failing loads as the data are, kg.
    pub fn kg_not_passing(&self) -> f64 {
        trial::kg_sum(self.not_passing.iter().map(|u| u.to_kg - u.from_kg))
    }

    /// The combination is the hardware change alone (one chart serves both).
    pub fn combination_is_hardware(&self) -> bool {
        match (&self.hardware, &self.combination) {
            (Some(h), Some(c)) => same_changes(&h.changes, &c.changes),
            _ => false,
        }
    }

    /// The answers whose whole charts are to be designed, each with its role: the
    /// hardware change, and the combination unless it is the hardware change alone.
    pub fn to_design(&self) -> Vec<(Role, &[Change])> {
        let mut v = Vec::new();
        if let Some(h) = &self.hardware {
            v.push((Role::Hardware, &h.changes[..]));
        }
        if let Some(c) = self
            .combination
            .as_ref()
            .filter(|_| !self.combination_is_hardware())
        {
            v.push((Role::Combination, &c.changes[..]));
        }
        v
    }

    /// Record `chart`, the whole chart of the answer of `role`; the combination's is
    /// the hardware's where it is the hardware change alone.
    pub fn judge(&mut self, role: Role, chart: WholeChart) {
        let same = self.combination_is_hardware();
        match role {
            Role::Hardware => {
                if same {
                    if let Some(c) = &mut self.combination {
                        c.chart = Some(chart.clone());
                    }
                }
                if let Some(h) = &mut self.hardware {
                    h.chart = Some(chart);
                }
            }
            Role::Combination => {
                if let Some(c) = &mut self.combination {
                    c.chart = Some(chart);
                }
            }
        }
    }
}

/// Screen the data's changes on the rows of `designed` that do not pass (the design
/// of `data`, read from `files` and solved as `tables`, with `plan` and `budget`),
/// every kind in rank order ([`ranked`]) — a grid kind's values smallest first up to
/// the first that certifies, then refined between them, a bisected kind by [`bisect`]
/// (towards the rows its largest size frees, where that is not all of them: see
/// [`KindBisection`]) — each trial designed over the failing loads only and confirmed
/// on a stream of its own ([`trial_seed`]); then, where no single change certifies,
/// the combinations ([`Suggestions::combination`]): a chain from the best hardware
/// change, then one from the nearest single change, each taking the closest change of
/// each other kind that freed some load, closest first, the nearest of those taking a
/// third the same way, up to [`MAX_CHANGES`]. The answers' whole charts are for
/// [`suggested_chart`]. `progress` is called once per change tried. A change the
/// catalogue refuses is a [`Trial::refused`], not an error.
pub fn suggest(
    files: &DataFiles,
    data: &Dataset,
    tables: &Tables,
    designed: &Designed,
    plan: &ValidationPlan,
    budget: DesignCaseBudget,
    progress: &(dyn Fn(&Trial) + Sync),
) -> Suggestions {
    let mut out = Suggestions {
        not_passing: not_passing_rows(designed),
        trials: Vec::new(),
        bisections: Vec::new(),
        table: Vec::new(),
        kinds: Vec::new(),
        hardware: None,
        combination: None,
    };
    if out.not_passing.is_empty() {
        return out;
    }
    let ranges: Vec<(f64, f64)> = out
        .not_passing
        .iter()
        .map(|u| (u.from_kg, u.to_kg))
        .collect();
    let steps = ranked(&data.catalogue.system().design);
    let base_kg = out.kg_not_passing();
    let mut trials = Trials {
        files,
        data,
        min_mass_kg: tables.min_mass_kg,
        ranges: &ranges,
        plan,
        budget,
        held: &designed.settings,
        progress,
        made: Vec::new(),
    };
    // Per kind, in rank order: its smallest certifying change, if any.
    let mut certifying: Vec<Change> = Vec::new();
    for step in &steps {
        match step.up_to {
            Some(up_to) => {
                let (bisection, certifies) = trials.bisected(step, up_to);
                certifying.extend(certifies);
                out.bisections.push(bisection);
            }
            None => certifying.extend(trials.grid(step, base_kg)),
        }
    }
    out.kinds = reach(&trials.made, &steps, base_kg, &certifying);
    out.table = table(&out.not_passing, &trials.made, &out.kinds);
    let hardware = best_hardware(&trials.made, &steps, base_kg);
    let combination = match certifying.first() {
        Some(first) => Some(vec![*first]),
        None => trials.combined(hardware.map(|i| trials.made[i].changes[0]), base_kg),
    };
    let combination = match combination {
        Some(c) => trials
            .made
            .iter()
            .position(|t| t.refused.is_none() && same_changes(&t.changes, &c)),
        None => nearest(&trials.made, base_kg),
    };
    out.hardware = hardware.and_then(|i| Answer::of(&trials.made, i));
    out.combination = combination.and_then(|i| Answer::of(&trials.made, i));
    out.trials = trials.made;
    out
}

/// The rows of `designed` that do not pass.
fn not_passing_rows(designed: &Designed) -> Vec<NotPassingRow> {
    designed
        .rows
        .iter()
        .filter(|r| r.result.verdict != Verdict::Pass)
        .map(|r| NotPassingRow {
            from_kg: r.result.row.from_kg,
            to_kg: r.result.row.to_kg,
            verdict: r.result.verdict,
        })
        .collect()
}

/// The trials of one [`suggest`]: what each reads, and those made so far.
struct Trials<'a> {
    /// The data files as they are.
    files: &'a DataFiles,
    /// The data set they give.
    data: &'a Dataset,
    /// The lightest load of the chart, kg (its tables' `min_mass_kg`).
    min_mass_kg: f64,
    /// The loads of the rows that do not pass.
    ranges: &'a [(f64, f64)],
    /// The chart's plan (each trial confirms on a seed of its own).
    plan: &'a ValidationPlan,
    budget: DesignCaseBudget,
    /// The chart's field settings.
    held: &'a FieldSettings,
    /// Called once per change tried.
    progress: &'a (dyn Fn(&Trial) + Sync),
    /// The trials made, in order.
    made: Vec<Trial>,
}

impl Trials<'_> {
    /// Try `changes` together on the failing loads, confirmed on a stream of the
    /// trial's own ([`trial_seed`]): whether they certify every failing row.
    fn run(&mut self, changes: Vec<Change>) -> bool {
        let trial_plan = ValidationPlan {
            seed: trial_seed(self.plan.seed, self.made.len()),
            ..self.plan.clone()
        };
        let loads = Loads {
            ranges: self.ranges,
            plan: &trial_plan,
            budget: self.budget,
            held: self.held,
        };
        let trial = try_changes(&changes, self.files, self.data, self.min_mass_kg, &loads);
        (self.progress)(&trial);
        let certifies = trial.certifies();
        self.made.push(trial);
        certifies
    }

    /// What `changes` did: an earlier trial of the same changes (in any order), else a
    /// new one.
    fn outcome(&mut self, changes: Vec<Change>) -> TrialOutcome {
        if let Some(t) = self
            .made
            .iter()
            .find(|t| same_changes(&t.changes, &changes))
        {
            return TrialOutcome::of(Some(t));
        }
        self.run(changes);
        TrialOutcome::of(self.made.last())
    }

    /// A bisected kind (`step`, up to its largest size `up_to`) tried by [`bisect_on`]:
    /// towards every row where the largest size certifies them all, else towards the
    /// rows it frees (the table's smallest change per row). Its bisection, and its
    /// smallest certifying change, if any.
    fn bisected(&mut self, step: &SuggestStep, up_to: f64) -> (KindBisection, Option<Change>) {
        let kind = step.change;
        // The goal is every row; where the largest size frees only some, the
        // bisection goes on for those (the table's smallest change per row).
        let mut goal: Option<Vec<bool>> = None;
        let b = bisect_on(up_to, step.probes, kind.resolution(), |value| {
            let all = self.run(vec![Change { kind, value }]);
            let freed = self
                .made
                .last()
                .map(|t| t.freed.clone())
                .unwrap_or_default();
            match &goal {
                None => {
                    let some = freed.iter().any(|&f| f);
                    goal = Some(if all { vec![true; freed.len()] } else { freed });
                    all || some
                }
                Some(g) => g.iter().zip(&freed).all(|(&need, &got)| !need || got),
            }
        });
        let all = goal.is_some_and(|g| g.iter().all(|&x| x));
        let certifying = match (all, b.smallest) {
            (true, Some(value)) => Some(Change { kind, value }),
            _ => None,
        };
        let bisection = KindBisection {
            kind,
            certifies: all,
            bisection: b,
        };
        (bisection, certifying)
    }

    /// A grid kind (`step`) tried value by value, smallest change first, up to the
    /// first that certifies, then refined between its grid points by [`refine_grid`]
    /// (`base_kg` not passing as the data are): its smallest certifying change, if any.
    fn grid(&mut self, step: &SuggestStep, base_kg: f64) -> Option<Change> {
        let kind = step.change;
        let mut tried: Vec<(f64, TrialOutcome)> = Vec::new();
        for &value in &step.values {
            let certifies = self.run(vec![Change { kind, value }]);
            tried.push((value, TrialOutcome::of(self.made.last())));
            if certifies {
                break;
            }
        }
        let r = refine_grid(
            &tried,
            kind.is_factor().then_some(kind.no_change()),
            base_kg,
            step.refine,
            kind.resolution(),
            |value| {
                self.run(vec![Change { kind, value }]);
                TrialOutcome::of(self.made.last())
            },
        );
        r.certifying.map(|value| Change { kind, value })
    }

    /// Where no single change certifies: a chain from the best hardware change
    /// (`hardware`), then, if it certifies nothing, one from the single change that
    /// left the fewest failing kg (the first tried on a tie), where that is another
    /// change ([`Trials::chain`]), `base_kg` not passing as the data are. The first
    /// combination that certifies, if any.
    fn combined(&mut self, hardware: Option<Change>, base_kg: f64) -> Option<Vec<Change>> {
        let nearest = self
            .made
            .iter()
            .filter(|t| t.frees_some(base_kg))
            .filter_map(|t| Some((t.single()?, t.kg_not_passing)))
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(c, _)| c);
        let mut starts: Vec<Change> = hardware.into_iter().collect();
        starts.extend(nearest.filter(|n| Some(*n) != hardware));
        starts
            .into_iter()
            .find_map(|start| self.chain(start, base_kg))
    }

    /// From `start`, try it with the closest change of each other kind, closest first
    /// ([`extended`]); where none of those certifies, the one that left the fewest kg
    /// takes a third the same way, and so on up to [`MAX_CHANGES`]: each step tries at
    /// most one change of each kind left (a combination tried before is not tried
    /// again). The first combination that certifies, if any.
    fn chain(&mut self, start: Change, base_kg: f64) -> Option<Vec<Change>> {
        let mut start = vec![start];
        while start.len() < MAX_CHANGES {
            let mut nearest: Option<(Vec<Change>, f64)> = None;
            for more in extended(&start, &self.made, base_kg) {
                let o = self.outcome(more.clone());
                if o.certifies {
                    return Some(more);
                }
                if o.kg_left.is_finite() && nearest.as_ref().is_none_or(|n| o.kg_left < n.1) {
                    nearest = Some((more, o.kg_left));
                }
            }
            start = nearest?.0;
        }
        None
    }
}

/// The "what it would take" table: for each row of `not_passing` and each kind of
/// `kinds` (rank order), the smallest change of the kind among the single-change
/// `trials` that freed the row (a grid kind's values and a bisection's probes are the
/// sizes tried: the smallest that would free it lies at or below the one named), or the
/// kind's largest tried ([`KindReach::largest`]) when none did.
fn table(
    not_passing: &[NotPassingRow],
    trials: &[Trial],
    kinds: &[KindReach],
) -> Vec<WouldTakeRow> {
    not_passing
        .iter()
        .enumerate()
        .map(|(i, u)| WouldTakeRow {
            from_kg: u.from_kg,
            to_kg: u.to_kg,
            kinds: kinds
                .iter()
                .map(|k| {
                    let freed = trials
                        .iter()
                        .filter(|t| t.refused.is_none() && t.alone_of(k.kind))
                        .filter(|t| t.freed.get(i).copied().unwrap_or(false))
                        .filter_map(Trial::single)
                        .min_by(|a, b| a.size().total_cmp(&b.size()));
                    WouldTakeCell {
                        kind: k.kind,
                        change: freed,
                        words: match (freed, k.largest) {
                            (Some(c), _) => c.words(),
                            (None, Some(c)) => format!("not by {}", c.words()),
                            (None, None) => "not tried".to_string(),
                        },
                    }
                })
                .collect(),
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    pub(super) fn embedded() -> (DataFiles, Dataset) {
        let files = DataFiles::embedded();
        let data = Dataset::from_files(&files).expect("embedded data");
        (files, data)
    }

    #[test]
    fn the_default_changes_are_tried_smallest_first() {
        let (_, data) = embedded();
        let s = &data.catalogue.system().design.suggest;
        let kinds: Vec<ChangeKind> = s.iter().map(|s| s.change).collect();
        use ChangeKind::*;
        assert_eq!(
            kinds,
            [
                SustainerWindow,
                PrimaryWindow,
                ProbeRange,
                DelayRange,
                NarrowestRow,
                AddPrimaryMotor,
                AddSustainerMotor,
                AddCanopy,
                ThrustTolerance,
                ThrustTemperature,
                BurnTimeTemperature,
                PrimaryBurnTime,
                SustainerBurnTime
            ]
        );
        // The design-space relaxations come first: they need no new hardware.
        assert!(s[..5]
            .iter()
            .all(|k| k.change.class() == crate::data::design_space::ChangeClass::DesignSpace));
        assert_eq!(s[5].values, [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]);
        // Every grid kind refines between its grid points.
        assert!(s
            .iter()
            .filter(|k| !k.change.bisected())
            .all(|k| k.refine > 0));
        // A temperature coefficient is tried both flatter and steeper, nearest 1 first.
        assert_eq!(s[9].values, [0.75, 1.25, 0.5, 1.5, 0.25, 1.75, 0.0, 2.0]);
        let f = &s[11].values;
        assert_eq!(f.len(), 8, "{f:?}");
        assert!(f
            .windows(2)
            .all(|w| (w[0] - 1.0).abs() <= (w[1] - 1.0).abs() + 1e-12));
        assert!(f
            .iter()
            .all(|&x| (0.8 - 1e-9..=1.2 + 1e-9).contains(&x) && x != 1.0));
        for k in s.iter().filter(|k| k.change.bisected()) {
            assert!(
                k.values.is_empty() && k.up_to.is_some() && k.probes > 0,
                "{k:?}"
            );
        }
    }

    /// A single-change trial of `kind` at `value` leaving `kg` of two failing rows.
    pub(super) fn trial(kind: ChangeKind, value: f64, kg: f64, refused: bool) -> Trial {
        let changes = vec![Change { kind, value }];
        Trial {
            words: words(&changes),
            changes,
            refused: refused.then(|| "no".to_string()),
            seed: 0,
            rows: 2,
            passed: if kg <= 0.0 { 2 } else { 1 },
            kg_not_passing: kg,
            freed: vec![kg <= 0.0, false],
            cases: 0,
        }
    }

    #[test]
    fn the_kinds_are_ranked_hardware_then_design_space_then_specification() {
        use crate::data::design_space::ChangeClass;
        let (_, data) = embedded();
        let space = &data.catalogue.system().design;
        let steps = ranked(space);
        assert_eq!(steps.len(), space.suggest.len());
        let classes: Vec<ChangeClass> = steps.iter().map(|s| s.change.class()).collect();
        // The data list the design space first; the rank puts hardware first.
        assert_eq!(space.suggest[0].change.class(), ChangeClass::DesignSpace);
        assert_eq!(classes[0], ChangeClass::Hardware);
        assert!(classes.windows(2).all(|w| w[0] <= w[1]), "{classes:?}");
        assert_eq!(
            [
                ChangeClass::Hardware,
                ChangeClass::DesignSpace,
                ChangeClass::Specification
            ]
            .map(ChangeClass::words),
            ["hardware", "design space", "specification"]
        );
        // Within a class, the data's order.
        for class in [
            ChangeClass::Hardware,
            ChangeClass::DesignSpace,
            ChangeClass::Specification,
        ] {
            let of = |v: Vec<ChangeKind>| -> Vec<ChangeKind> {
                v.into_iter().filter(|k| k.class() == class).collect()
            };
            assert_eq!(
                of(steps.iter().map(|s| s.change).collect()),
                of(space.suggest.iter().map(|s| s.change).collect())
            );
        }
    }
}
