//! Catalogue suggestions (`design --suggest`): where the design space holds no rig that
//! passes a row, try the catalogue changes the data list (`design.suggest`: an added
//! primary or sustainer motor size, a longer or shorter burn time) and name the
//! smallest one that certifies those rows, with the chart it gives.
//!
//! **Order.** Changes are tried in the data's order, each kind's values smallest change
//! first (see [`SuggestStep`]); the first change under which every row the design could
//! not pass is confirmed PASS is the suggestion, and the trial stops there. Where no
//! single change does, the closest change of each kind is paired with the closest of
//! each other kind, closest pairs first, and tried the same way. A change is
//! tried on the failing rows' loads only: the catalogue is edited
//! ([`Change::apply`], the same text a user would write), read again by the data layer
//! (so it is checked like any data set), solved, and those loads designed as
//! [`crate::design::run::design_ranges`] does.
//!
//! **Honest selection.** Picking the first of many changes whose confirmations pass
//! would let noise pick the winner; so the suggestion's chart is a whole new design of
//! the changed catalogue, confirmed on a chart stream of its own
//! ([`suggestion_seed`]), which no trial saw. Its verdicts are the ones reported: a
//! change that certifies the failing rows but fails others (a burn time moves every
//! row) says so.

use serde::Serialize;

use crate::data::design_space::{ChangeKind, SuggestStep};
use crate::data::{DataFiles, Dataset, Pack, PRIMARY_MOTORS_FILE, SUSTAINER_MOTORS_FILE};
use crate::design::result::Held;
use crate::design::run::{design_ranges, Budget, Designed};
use crate::montecarlo::rng::mix64;
use crate::output::wording;
use crate::solver::{solve, Tables};
use crate::verdict::validate::{Plan, Verdict};

/// Domain of the suggested chart's confirmation stream.
const SUGGEST_DOMAIN: u64 = 0x7375_6767_6573_742D;

/// The chart seed of a suggestion for a chart seeded with `seed`.
pub fn suggestion_seed(seed: u64) -> u64 {
    mix64(seed ^ SUGGEST_DOMAIN)
}

/// One catalogue change.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Change {
    /// Its kind.
    pub kind: ChangeKind,
    /// The added motor's thrust (kN) or the burn-time factor.
    pub value: f64,
}

impl Change {
    /// The change in words, e.g. "add a 25 kN primary motor", "primary burn time × 1.05".
    pub fn words(&self) -> String {
        match self.kind {
            ChangeKind::AddPrimaryMotor => {
                format!("add a {} primary motor", wording::kn(self.value))
            }
            ChangeKind::AddSustainerMotor => {
                format!("add a {} sustainer motor", wording::kn(self.value))
            }
            ChangeKind::PrimaryBurnTime => format!("primary burn time × {}", self.value),
            ChangeKind::SustainerBurnTime => format!("sustainer burn time × {}", self.value),
        }
    }

    fn file(&self) -> &'static str {
        match self.kind {
            ChangeKind::AddPrimaryMotor | ChangeKind::PrimaryBurnTime => PRIMARY_MOTORS_FILE,
            ChangeKind::AddSustainerMotor | ChangeKind::SustainerBurnTime => SUSTAINER_MOTORS_FILE,
        }
    }

    /// `files` with the change made to its motor file, as a user would edit it: an
    /// added motor is a new line (burn time and tolerance of the nearest size, named
    /// `P-25-added`); a burn-time factor scales every motor's `burn_time_s`.
    ///
    /// # Errors
    /// Why the change cannot be made to these files (a motor of that thrust exists, the
    /// file does not read as CSV).
    pub fn apply(&self, files: &DataFiles, data: &Dataset) -> Result<DataFiles, ChangeError> {
        let file = self.file();
        let bytes = files.get(file).ok_or(ChangeError::Missing { file })?;
        let mut reader = csv::Reader::from_reader(bytes);
        let csv = |e: csv::Error| ChangeError::Csv {
            file,
            message: e.to_string(),
        };
        let headers = reader.headers().map_err(csv)?.clone();
        let column = |name: &'static str| {
            headers
                .iter()
                .position(|h| h.trim() == name)
                .ok_or(ChangeError::NoColumn { file, column: name })
        };
        let burn = column("burn_time_s")?;
        let mut records: Vec<csv::StringRecord> = Vec::new();
        for r in reader.records() {
            records.push(r.map_err(csv)?);
        }
        match self.kind {
            ChangeKind::AddPrimaryMotor | ChangeKind::AddSustainerMotor => {
                let pack = if self.kind == ChangeKind::AddPrimaryMotor {
                    data.catalogue.primary()
                } else {
                    data.catalogue.sustainer()
                };
                records.push(added_motor(&headers, pack, self.value, file)?);
            }
            ChangeKind::PrimaryBurnTime | ChangeKind::SustainerBurnTime => {
                for r in &mut records {
                    let t: f64 = r
                        .get(burn)
                        .and_then(|c| c.trim().parse().ok())
                        .ok_or(ChangeError::NotANumber { file })?;
                    let scaled = round9(t * self.value).to_string();
                    *r = r
                        .iter()
                        .enumerate()
                        .map(|(i, c)| if i == burn { scaled.as_str() } else { c })
                        .collect();
                }
            }
        }
        let mut w = csv::Writer::from_writer(Vec::new());
        w.write_record(&headers).map_err(csv)?;
        for r in &records {
            w.write_record(r).map_err(csv)?;
        }
        let out = w.into_inner().map_err(|e| ChangeError::Csv {
            file,
            message: e.to_string(),
        })?;
        let mut changed = files.clone();
        changed.set(file, out);
        Ok(changed)
    }
}

/// Why a catalogue change could not be made or read back.
#[derive(Debug, thiserror::Error)]
pub enum ChangeError {
    /// The data set has no such file.
    #[error("{file} missing")]
    Missing {
        /// The file's name.
        file: &'static str,
    },
    /// The file does not read (or write) as CSV.
    #[error("{file}: {message}")]
    Csv {
        /// The file's name.
        file: &'static str,
        /// What the CSV reader said.
        message: String,
    },
    /// A column the change edits is missing.
    #[error("{file}: no {column} column")]
    NoColumn {
        /// The file's name.
        file: &'static str,
        /// The column.
        column: &'static str,
    },
    /// A burn time does not read as a number.
    #[error("{file}: a burn_time_s that is not a number")]
    NotANumber {
        /// The file's name.
        file: &'static str,
    },
    /// The file has a motor of that thrust already.
    #[error("{file} has a {thrust} motor already")]
    Exists {
        /// The file's name.
        file: &'static str,
        /// The thrust in words.
        thrust: String,
    },
    /// The file has no motor to copy a burn time and tolerance from.
    #[error("{file} has no motor to take a burn time from")]
    NoMotor {
        /// The file's name.
        file: &'static str,
    },
    /// A column the added line cannot fill.
    #[error("{file}: unknown column {column}")]
    UnknownColumn {
        /// The file's name.
        file: &'static str,
        /// The column.
        column: String,
    },
    /// The changed files are refused by the data layer's checks.
    #[error(transparent)]
    Data(#[from] crate::data::DataError),
    /// The changed catalogue does not solve.
    #[error(transparent)]
    Solve(#[from] crate::solver::SolveError),
}

/// `x` rounded to 1e-9, so that 0.26 × 1.05 is written 0.273.
fn round9(x: f64) -> f64 {
    (x * 1e9).round() / 1e9
}

/// The record of a motor of `kn` added to `pack`'s file (columns as `headers`).
fn added_motor(
    headers: &csv::StringRecord,
    pack: &Pack,
    kn: f64,
    file: &'static str,
) -> Result<csv::StringRecord, ChangeError> {
    let n = (kn * 1e3).round() as i64;
    if pack.motors.iter().any(|m| m.thrust_n == n) {
        return Err(ChangeError::Exists {
            file,
            thrust: wording::kn(kn),
        });
    }
    let nearest = pack
        .motors
        .iter()
        .min_by_key(|m| (m.thrust_n - n).abs())
        .ok_or(ChangeError::NoMotor { file })?;
    let prefix = nearest.name.split('-').next().unwrap_or("M");
    let name = format!("{prefix}-{}-added", wording::quantity(kn, 3));
    let cell = |h: &str| match h.trim() {
        "name" => Ok(name.clone()),
        "thrust_kn" => Ok(kn.to_string()),
        "burn_time_s" => Ok(nearest.burn_time_s.to_string()),
        "thrust_sigma_frac" => Ok(nearest.thrust_sigma_frac.to_string()),
        other => Err(ChangeError::UnknownColumn {
            file,
            column: other.to_string(),
        }),
    };
    headers.iter().map(cell).collect()
}

/// A row the design could not pass.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Unpassed {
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
    /// Rows designed over the failing loads (a load range may be split).
    pub rows: usize,
    /// Of them, confirmed PASS.
    pub passed: usize,
    /// Failing loads still not passing, kg.
    pub kg_not_passing: f64,
    /// Cases spent (search and confirmation).
    pub cases: u64,
}

impl Trial {
    /// Every failing load is confirmed PASS under the change.
    pub fn certifies(&self) -> bool {
        self.refused.is_none() && self.rows > 0 && self.passed == self.rows
    }
}

/// The outcome of `design --suggest`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Suggestions {
    /// The rows the design could not pass with the catalogue as it is.
    pub not_passing: Vec<Unpassed>,
    /// Every change tried, in order.
    pub trials: Vec<Trial>,
    /// The first change (or pair) that certifies every row of `not_passing`, if any.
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
    pub plan: Plan,
    /// Its design.
    pub designed: Designed,
}

/// Try the data's catalogue changes on the rows of `designed` that do not pass (the
/// design of `data`, read from `files` and solved as `tables`, with `plan` and
/// `budget`). `progress` is called once per change tried. A change the catalogue
/// refuses is a [`Trial::refused`], not an error.
pub fn suggest(
    files: &DataFiles,
    data: &Dataset,
    tables: &Tables,
    designed: &Designed,
    plan: &Plan,
    budget: Budget,
    progress: &(dyn Fn(&Trial) + Sync),
) -> Suggestions {
    let not_passing: Vec<Unpassed> = designed
        .rows
        .iter()
        .filter(|r| r.result.verdict != Verdict::Pass)
        .map(|r| Unpassed {
            from_kg: r.result.row.from_kg,
            to_kg: r.result.row.to_kg,
            verdict: r.result.verdict,
        })
        .collect();
    let mut out = Suggestions {
        not_passing,
        trials: Vec::new(),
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
    let held = designed.settings.clone();
    let space = &data.catalogue.system().design;
    let singles: Vec<Vec<Change>> = space
        .suggest
        .iter()
        .flat_map(|s: &SuggestStep| {
            s.values.iter().map(move |&value| {
                vec![Change {
                    kind: s.change,
                    value,
                }]
            })
        })
        .collect();
    let run = |changes: Vec<Change>, out: &mut Suggestions| {
        let loads = Loads {
            ranges: &ranges,
            plan,
            budget,
            held: &held,
        };
        let trial = try_changes(&changes, files, data, tables.min_mass_kg, &loads);
        progress(&trial);
        let certifies = trial.certifies();
        out.trials.push(trial);
        if certifies {
            out.suggestion = Some(changes);
        }
        certifies
    };
    for changes in singles {
        if run(changes, &mut out) {
            return out;
        }
    }
    // No single change: the closest change of each kind, two kinds at a time.
    for pair in closest_pairs(&out.trials) {
        if run(pair, &mut out) {
            return out;
        }
    }
    out
}

/// For the trials of single changes: the closest change of each kind (fewest kg left
/// not passing; the earlier tried on a tie), paired two kinds at a time, the closest
/// pairs first (fewest kg left by the two alone, summed).
fn closest_pairs(trials: &[Trial]) -> Vec<Vec<Change>> {
    let mut best: Vec<&Trial> = Vec::new();
    for t in trials
        .iter()
        .filter(|t| t.refused.is_none() && t.changes.len() == 1)
    {
        let kind = t.changes[0].kind;
        match best.iter_mut().find(|b| b.changes[0].kind == kind) {
            Some(b) if t.kg_not_passing < b.kg_not_passing => *b = t,
            Some(_) => {}
            None => best.push(t),
        }
    }
    let mut pairs: Vec<(f64, Vec<Change>)> = Vec::new();
    for (i, a) in best.iter().enumerate() {
        for b in &best[i + 1..] {
            pairs.push((
                a.kg_not_passing + b.kg_not_passing,
                vec![a.changes[0], b.changes[0]],
            ));
        }
    }
    // Stable: equal sums keep the data's order.
    pairs.sort_by(|x, y| x.0.total_cmp(&y.0));
    pairs.into_iter().map(|(_, p)| p).collect()
}

/// The words of `changes`: "add a 5 kN primary motor and primary burn time × 0.9".
pub fn words(changes: &[Change]) -> String {
    changes
        .iter()
        .map(Change::words)
        .collect::<Vec<_>>()
        .join(" and ")
}

/// The data set and tables of `changes` made in turn, or why the catalogue refuses them.
fn changed(
    changes: &[Change],
    files: &DataFiles,
    data: &Dataset,
    min_mass_kg: f64,
) -> Result<(DataFiles, Dataset, Tables), ChangeError> {
    let mut files = files.clone();
    for change in changes {
        files = change.apply(&files, data)?;
    }
    let data = Dataset::from_files(&files)?;
    let tables = solve(&data.catalogue, min_mass_kg)?;
    Ok((files, data, tables))
}

/// What every trial designs: the loads not passing, under the chart's plan, budget and
/// field settings.
struct Loads<'a> {
    ranges: &'a [(f64, f64)],
    plan: &'a Plan,
    budget: Budget,
    held: &'a Held,
}

fn try_changes(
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
        rows: 0,
        passed: 0,
        kg_not_passing: ranges.iter().map(|(a, b)| b - a).sum(),
        cases: 0,
    };
    let (_, data, tables) = match changed(changes, files, data, min_mass_kg) {
        Ok(c) => c,
        Err(why) => {
            trial.refused = Some(why.to_string());
            return trial;
        }
    };
    let rows = design_ranges(&data, &tables, ranges, plan, budget, held, &|| {});
    trial.rows = rows.len();
    trial.passed = rows
        .iter()
        .filter(|r| r.result.verdict == Verdict::Pass)
        .count();
    trial.kg_not_passing = rows
        .iter()
        .filter(|r| r.result.verdict != Verdict::Pass)
        .map(|r| r.result.row.to_kg - r.result.row.from_kg)
        .sum();
    trial.cases = rows
        .iter()
        .map(|r| r.design.search_cases + r.design.confirmation_cases)
        .sum();
    trial
}

/// The whole chart of `change`: the changed catalogue designed anew, confirmed on the
/// suggestion's own chart stream.
///
/// # Errors
/// Why the catalogue refuses the change (not for a change [`suggest`] returned).
pub fn suggested_chart(
    changes: &[Change],
    files: &DataFiles,
    data: &Dataset,
    tables: &Tables,
    plan: &Plan,
    budget: Budget,
    progress: &(dyn Fn() + Sync),
) -> Result<Suggested, ChangeError> {
    let (files, data, tables) = changed(changes, files, data, tables.min_mass_kg)?;
    let plan = Plan {
        seed: suggestion_seed(plan.seed),
        ..plan.clone()
    };
    let designed = crate::design::run::design(&data, &tables, &plan, budget, progress);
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
    fn an_added_motor_is_one_more_line_read_back_by_the_data_layer() {
        let (files, data) = embedded();
        let change = Change {
            kind: ChangeKind::AddPrimaryMotor,
            value: 25.0,
        };
        let changed = change.apply(&files, &data).expect("applies");
        let again = Dataset::from_files(&changed).expect("reads");
        let motors = &again.catalogue.primary().motors;
        assert_eq!(motors.len(), data.catalogue.primary().motors.len() + 1);
        let added = motors
            .iter()
            .find(|m| m.thrust_n == 25_000)
            .expect("the 25 kN motor");
        // Burn time and tolerance of the nearest size (the 10 kN motor, 15 kN away).
        assert_eq!(added.name, "P-25-added");
        assert_eq!(added.burn_time_s, 0.26);
        assert_eq!(added.thrust_sigma_frac, 0.018);
        // Nothing else changed.
        for name in crate::data::DATA_FILE_NAMES {
            if name != PRIMARY_MOTORS_FILE {
                assert_eq!(changed.get(name), files.get(name), "{name}");
            }
        }
    }

    #[test]
    fn a_motor_of_a_thrust_the_catalogue_has_is_refused() {
        let (files, data) = embedded();
        let change = Change {
            kind: ChangeKind::AddPrimaryMotor,
            value: 50.0,
        };
        let e = change.apply(&files, &data).expect_err("50 kN exists");
        assert!(matches!(e, ChangeError::Exists { .. }), "{e}");
        assert_eq!(
            e.to_string(),
            "primary-motors.csv has a 50 kN motor already"
        );
    }

    #[test]
    fn a_burn_time_factor_scales_every_motor_of_its_kind() {
        let (files, data) = embedded();
        let change = Change {
            kind: ChangeKind::SustainerBurnTime,
            value: 1.3,
        };
        let again =
            Dataset::from_files(&change.apply(&files, &data).expect("applies")).expect("reads");
        for (a, b) in again
            .catalogue
            .sustainer()
            .motors
            .iter()
            .zip(&data.catalogue.sustainer().motors)
        {
            assert_eq!(a.burn_time_s, round9(b.burn_time_s * 1.3));
            assert_eq!(a.thrust_n, b.thrust_n);
        }
        assert_eq!(again.catalogue.primary(), data.catalogue.primary());
        // The scenario's burn time follows its one source, the motor file.
        let tsn = again
            .scenario
            .dist(crate::montecarlo::sampling::Var::SustainerBurnTime)
            .mean();
        assert!((tsn - 1.43).abs() < 1e-12, "{tsn}");
    }

    fn trial(kind: ChangeKind, value: f64, kg: f64, refused: bool) -> Trial {
        let changes = vec![Change { kind, value }];
        Trial {
            words: words(&changes),
            changes,
            refused: refused.then(|| "no".to_string()),
            rows: 2,
            passed: 1,
            kg_not_passing: kg,
            cases: 0,
        }
    }

    #[test]
    fn pairs_join_the_closest_change_of_each_kind_closest_first() {
        use ChangeKind::*;
        let trials = [
            trial(AddPrimaryMotor, 5.0, 40.0, false),
            trial(AddPrimaryMotor, 10.0, 0.0, true),
            trial(AddPrimaryMotor, 15.0, 30.0, false),
            trial(PrimaryBurnTime, 0.95, 50.0, false),
            trial(PrimaryBurnTime, 1.05, 50.0, false),
            trial(SustainerBurnTime, 1.1, 10.0, false),
        ];
        let pairs = closest_pairs(&trials);
        let values: Vec<Vec<f64>> = pairs
            .iter()
            .map(|p| p.iter().map(|c| c.value).collect())
            .collect();
        // Closest per kind: 15 kN (30 kg; the refused 10 kN never), 0.95 (the earlier
        // of two at 50 kg), 1.1 (10 kg). Pairs by the kg the two leave alone, summed.
        assert_eq!(values, [vec![15.0, 1.1], vec![0.95, 1.1], vec![15.0, 0.95]]);
        assert_eq!(
            words(&pairs[0]),
            "add a 15 kN primary motor and sustainer burn time × 1.1"
        );
    }

    #[test]
    fn the_default_changes_are_tried_smallest_first() {
        let (_, data) = embedded();
        let s = &data.catalogue.system().design.suggest;
        let kinds: Vec<ChangeKind> = s.iter().map(|s| s.change).collect();
        assert_eq!(
            kinds,
            [
                ChangeKind::AddPrimaryMotor,
                ChangeKind::AddSustainerMotor,
                ChangeKind::PrimaryBurnTime,
                ChangeKind::SustainerBurnTime
            ]
        );
        assert_eq!(s[0].values, [5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0]);
        let f = &s[2].values;
        assert_eq!(f.len(), 8, "{f:?}");
        assert!(f
            .windows(2)
            .all(|w| (w[0] - 1.0).abs() <= (w[1] - 1.0).abs() + 1e-12));
        assert!(f
            .iter()
            .all(|&x| (0.8 - 1e-9..=1.2 + 1e-9).contains(&x) && x != 1.0));
    }
}
