//! Suggestions (`design --suggest`): where the design space holds no rig that passes a
//! row, try the changes the data list (`design.suggest`) on the failing loads, and name
//! the smallest change (or the fewest changes together) that certifies them all, with
//! the chart it gives. The order of the trials and why their verdicts can be trusted:
//! see docs/design.md, *How the suggestions are tried*.
//!
//! `change.rs`: a change, its words and size, and the edit of the data files that makes
//! it; `trial.rs`: one trial, designed and confirmed on the failing loads; `probe.rs`:
//! bisection and refinement between grid points; `combine.rs`: changes made together;
//! this file: the order of the trials ([`suggest`]), what they found, and the
//! suggestion's chart ([`suggested_chart`]).

use serde::Serialize;

use crate::data::design_space::{ChangeKind, SuggestStep};
use crate::data::edit::set_json;
use crate::data::{DataFiles, Dataset, SYSTEM_FILE};
use crate::design::result::FieldSettings;
use crate::design::run::{DesignCaseBudget, Designed};
use crate::montecarlo::streams::Stream;
use crate::solver::Tables;
use crate::verdict::validate::{ValidationPlan, Verdict};

mod change;
mod combine;
mod probe;
mod trial;

pub use change::{lowered_floor, widened, words, Change, ChangeError};
pub use combine::MAX_CHANGES;
pub use probe::{bisect, bisect_on, refine_grid, Bisection, Refinement, TrialOutcome};
pub use trial::{trial_seed, NotPassingRow, Trial};

use change::changed_files;
use combine::extended;
use trial::{read_solved, try_changes, Loads};

/// The chart seed of a suggestion for a chart seeded with `seed`.
pub fn suggestion_seed(seed: u64) -> u64 {
    Stream::Suggest.seed(seed)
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

/// Kind by kind, over the single-change `trials`: what [`KindReach`] says, with
/// `base_kg` not passing as the data are.
fn reach(
    trials: &[Trial],
    space: &crate::data::design_space::DesignSpace,
    base_kg: f64,
    certifying: &[Change],
) -> Vec<KindReach> {
    space
        .suggest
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
    /// Per kind, in the data's order.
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
    /// The first change (or combination of up to [`MAX_CHANGES`]) that certifies every
    /// row of `not_passing`, if any: a bisected kind at its smallest certifying size, a
    /// grid kind at its smallest certifying value or refinement probe.
    pub suggestion: Option<Vec<Change>>,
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
    /// The plan of its chart (a chart seed of its own, [`suggestion_seed`]).
    pub plan: ValidationPlan,
    /// Its design.
    pub designed: Designed,
}

/// Try the data's changes on the rows of `designed` that do not pass (the design of
/// `data`, read from `files` and solved as `tables`, with `plan` and `budget`):
/// every kind in the data's order — a grid kind's values smallest first up to the
/// first that certifies, a bisected kind by [`bisect`] (towards the rows its largest
/// size frees, where that is not all of them: see [`KindBisection`]) — each trial designed over the
/// failing loads only and confirmed on a stream of its own ([`trial_seed`]). The
/// suggestion is the first kind that certifies, at its smallest certifying change;
/// where none does, the nearest single change takes the closest change of each other
/// kind that freed some load, closest first, up to the first pair that certifies; where
/// no pair does, the nearest pair takes a third change the same way, and so on up to
/// [`MAX_CHANGES`]. `progress` is
/// called once per change tried. A change the catalogue refuses is a
/// [`Trial::refused`], not an error.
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
        suggestion: None,
    };
    if out.not_passing.is_empty() {
        return out;
    }
    let ranges: Vec<(f64, f64)> = out
        .not_passing
        .iter()
        .map(|u| (u.from_kg, u.to_kg))
        .collect();
    let space = &data.catalogue.system().design;
    let base_kg: f64 = ranges.iter().map(|(a, b)| b - a).sum();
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
    // Per kind: its smallest certifying change, if any.
    let mut certifying: Vec<Change> = Vec::new();
    for step in &space.suggest {
        match step.up_to {
            Some(up_to) => {
                let (bisection, certifies) = trials.bisected(step, up_to);
                certifying.extend(certifies);
                out.bisections.push(bisection);
            }
            None => certifying.extend(trials.grid(step, base_kg)),
        }
    }
    out.kinds = reach(&trials.made, space, base_kg, &certifying);
    out.table = table(&out.not_passing, &trials.made, &out.kinds);
    out.suggestion = match certifying.first() {
        Some(first) => Some(vec![*first]),
        None => trials.combined(base_kg),
    };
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
            kind.is_factor().then_some(1.0),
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

    /// Where no single change certifies: the one that came nearest takes the closest
    /// change of each other kind, closest first; the nearest of those pairs takes a
    /// third, and so on up to [`MAX_CHANGES`] (`base_kg` not passing as the data are):
    /// each step tries at most one change of each kind left. The first combination
    /// that certifies, if any.
    fn combined(&mut self, base_kg: f64) -> Option<Vec<Change>> {
        for n in 2..=MAX_CHANGES {
            for more in extended(&self.made, base_kg, n - 1) {
                if self.run(more.clone()) {
                    return Some(more);
                }
            }
        }
        None
    }
}

/// The "what it would take" table: for each row of `not_passing` and each kind of
/// `kinds` (the data's order), the smallest change of the kind among the single-change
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

/// The whole chart of `change`: the changed catalogue designed anew, confirmed on the
/// suggestion's own chart stream, its data marked not for rigging ([`not_for_rigging`]).
///
/// # Errors
/// Why the catalogue refuses the change (not for a change [`suggest`] returned).
pub fn suggested_chart(
    changes: &[Change],
    files: &DataFiles,
    data: &Dataset,
    tables: &Tables,
    plan: &ValidationPlan,
    budget: DesignCaseBudget,
    progress: &(dyn Fn() + Sync),
) -> Result<Suggested, ChangeError> {
    // The changed catalogue is not the hardware: its data, and every chart made from
    // them, say so.
    let files = set_json(
        &changed_files(changes, files, data)?,
        SYSTEM_FILE,
        &[("not_for_rigging", not_for_rigging(changes).into())],
    )?;
    let (data, tables) = read_solved(&files, tables.min_mass_kg)?;
    let plan = ValidationPlan {
        seed: suggestion_seed(plan.seed),
        ..plan.clone()
    };
    let designed = crate::design::run::design(&data, &tables, &plan, budget, None, progress);
    Ok(Suggested {
        changes: changes.to_vec(),
        files,
        data,
        tables,
        plan,
        designed,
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
