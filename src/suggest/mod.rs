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
//! `whole.rs`: an answer's whole chart against the current one; this file: the order
//! of the trials ([`suggest`]), the answers they give, and their charts
//! ([`suggested_chart`]).

use serde::Serialize;

use crate::data::design_space::{ChangeClass, ChangeKind, DesignSpace, SuggestStep};
use crate::data::edit::set_json;
use crate::data::{DataFiles, Dataset, SYSTEM_FILE};
use crate::design::result::FieldSettings;
use crate::design::run::{DesignCaseBudget, Designed};
use crate::montecarlo::rng::mix64;
use crate::montecarlo::streams::Stream;
use crate::solver::{RiggingRow, Tables};
use crate::verdict::validate::{ValidationPlan, Verdict};

mod change;
mod combine;
mod probe;
mod trial;
mod whole;

pub use change::{lowered_floor, widened, words, Change, ChangeError};
pub use combine::MAX_CHANGES;
pub use probe::{bisect, bisect_on, refine_grid, to_grid, Bisection, Refinement, TrialOutcome};
pub use trial::{trial_seed, NotPassingRow, Trial};
pub use whole::{WeightChange, WholeChart};

use change::changed_files;
use combine::{extended, same_changes};
use trial::{read_solved, try_changes, Loads};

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

    /// The seed of its chart, for a chart seeded with `seed`: a stream of its own,
    /// which neither the chart, nor any trial ([`trial_seed`]), nor the other answer
    /// used.
    pub fn seed(self, seed: u64) -> u64 {
        match self {
            Role::Hardware => suggestion_seed(seed),
            Role::Combination => mix64(suggestion_seed(seed) ^ 1),
        }
    }
}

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
/// the design space, then specifications ([`ChangeClass`]), the data's order within a
/// class.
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
                .filter(|t| t.kg_not_passing < base_kg - 1e-9)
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
    /// [`Suggestions::trials`]).
    pub trial: usize,
    /// What that trial found on the failing loads.
    pub screening: Screening,
    /// Its whole chart against the current one (`None` until designed:
    /// [`Suggestions::judge`]).
    pub chart: Option<WholeChart>,
}

impl Answer {
    /// The answer of `trials[i]`.
    fn of(trials: &[Trial], i: usize) -> Option<Answer> {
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
        whole::kg_sum(self.not_passing.iter().map(|u| u.to_kg - u.from_kg))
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

/// Of the hardware kinds' single-change `trials`, the one that left the fewest failing
/// kg, if it freed some (`base_kg` as the data are): on a tie the kind ranked first
/// (`steps`), then the smaller size.
fn best_hardware(trials: &[Trial], steps: &[&SuggestStep], base_kg: f64) -> Option<usize> {
    let rank = |k: ChangeKind| {
        steps
            .iter()
            .position(|s| s.change == k)
            .unwrap_or(usize::MAX)
    };
    trials
        .iter()
        .enumerate()
        .filter(|(_, t)| t.refused.is_none() && t.kg_not_passing < base_kg - 1e-9)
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
fn nearest(trials: &[Trial], base_kg: f64) -> Option<usize> {
    trials
        .iter()
        .enumerate()
        .filter(|(_, t)| t.refused.is_none() && t.kg_not_passing < base_kg - 1e-9)
        .min_by(|(i, a), (j, b)| a.kg_not_passing.total_cmp(&b.kg_not_passing).then(i.cmp(j)))
        .map(|(i, _)| i)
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

/// The rows of `designed` as a comparison reads them: each rig and its verdict, in
/// mass order.
pub fn chart_rows(designed: &Designed) -> Vec<(RiggingRow, Verdict)> {
    designed
        .rows
        .iter()
        .map(|r| (r.result.row.clone(), r.result.verdict))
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
            .filter(|t| t.refused.is_none() && t.kg_not_passing < base_kg - 1e-9)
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
/// Why the catalogue refuses the change (not for a change [`suggest`] returned).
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

#[cfg(test)]
mod tests {
    use super::*;

    fn embedded() -> (DataFiles, Dataset) {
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
    fn trial(kind: ChangeKind, value: f64, kg: f64, refused: bool) -> Trial {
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
