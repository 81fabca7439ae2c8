//! One catalogue change: its kinds' words and sizes, and the edit of the data files
//! that makes it ([`Change::apply`], the same text a user would write, through the
//! data layer's [`crate::data::edit`]).

use serde::Serialize;

use crate::data::design_space::ChangeKind;
use crate::data::edit::{
    column_of, denoise_to_9_decimals, edit_csv, json_of, scale_column, set_json,
    with_design_section, EditError,
};
use crate::data::{
    json, DataFiles, Dataset, Pack, PARACHUTES_FILE, PRIMARY_MOTORS_FILE, SUSTAINER_MOTORS_FILE,
    SYSTEM_FILE, VARIABLES_FILE,
};
use crate::design::result::FieldSettings;
use crate::output::wording;

/// One catalogue change.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Change {
    /// Its kind.
    pub kind: ChangeKind,
    /// The added motor's thrust (kN) or the burn-time factor.
    pub value: f64,
}

impl Change {
    /// The change in words, e.g. "add a 25 kN primary motor", "primary burn time × 1.05",
    /// "widen the sustainer window by 0.2 G".
    pub fn words(&self) -> String {
        let share = || wording::percent_setting(denoise_to_9_decimals(self.value));
        match self.kind {
            ChangeKind::PrimaryWindow => format!(
                "widen the primary window by {} G",
                wording::quantity(self.value, 4)
            ),
            ChangeKind::SustainerWindow => format!(
                "widen the sustainer window by {} G",
                wording::quantity(self.value, 4)
            ),
            ChangeKind::ProbeRange => format!(
                "extend the probe-length range by {} each way",
                marks(self.value)
            ),
            ChangeKind::DelayRange => {
                format!("extend the delay range by {} each way", marks(self.value))
            }
            ChangeKind::NarrowestRow => {
                format!("lower the narrowest row (min_row_kg) by {}", share())
            }
            ChangeKind::AddPrimaryMotor => {
                format!("add a {} primary motor", wording::kn(self.value))
            }
            ChangeKind::AddSustainerMotor => {
                format!("add a {} sustainer motor", wording::kn(self.value))
            }
            ChangeKind::AddCanopy => format!("add a {} m canopy", wording::quantity(self.value, 3)),
            ChangeKind::ThrustTolerance => {
                format!("cut every motor's thrust tolerance by {}", share())
            }
            ChangeKind::ThrustTemperature => {
                format!("thrust-temperature coefficient × {}", self.value)
            }
            ChangeKind::BurnTimeTemperature => {
                format!("burn-time-temperature coefficient × {}", self.value)
            }
            ChangeKind::PrimaryBurnTime => format!("primary burn time × {}", self.value),
            ChangeKind::SustainerBurnTime => format!("sustainer burn time × {}", self.value),
        }
    }

    /// How big the change is, to order changes of one kind: a factor's distance from 1,
    /// else its value (G, marks, share, kN, m).
    pub fn size(&self) -> f64 {
        if self.kind.is_factor() {
            (self.value - 1.0).abs()
        } else {
            self.value
        }
    }

    /// The change's size alone, for a table cell: "+0.1125 G", "5 kN", "−40 %", "× 0.95".
    pub fn short(&self) -> String {
        match self.kind {
            ChangeKind::PrimaryWindow | ChangeKind::SustainerWindow => {
                format!("+{} G", wording::quantity(self.value, 4))
            }
            ChangeKind::ProbeRange | ChangeKind::DelayRange => format!("+{}", marks(self.value)),
            ChangeKind::AddPrimaryMotor | ChangeKind::AddSustainerMotor => wording::kn(self.value),
            ChangeKind::AddCanopy => format!("{} m", wording::quantity(self.value, 3)),
            ChangeKind::NarrowestRow | ChangeKind::ThrustTolerance => {
                format!(
                    "−{}",
                    wording::percent_setting(denoise_to_9_decimals(self.value))
                )
            }
            ChangeKind::ThrustTemperature
            | ChangeKind::BurnTimeTemperature
            | ChangeKind::PrimaryBurnTime
            | ChangeKind::SustainerBurnTime => {
                format!("× {}", self.value)
            }
        }
    }

    /// `files` with the change made, as a user would edit them: a design-space window,
    /// range or narrowest row in `system.json` ([`widened`], [`lowered_floor`]), a
    /// tolerance in both motor files, a temperature coefficient scaled in
    /// `variables.json`, a new line of `parachutes.csv` for an added canopy (drag
    /// coefficient and cluster factors of the nearest diameter, named `C-8-added`), or a
    /// motor file: a new line for an added motor (burn time and tolerance of the nearest
    /// size, named `P-25-added`), or every burn time scaled.
    ///
    /// # Errors
    /// Why the change cannot be made to these files.
    pub fn apply(&self, files: &DataFiles, data: &Dataset) -> Result<DataFiles, ChangeError> {
        let cut = denoise_to_9_decimals(1.0 - self.value);
        // A system without a design section designs with the embedded one: a change of
        // the space starts from that section, written into the file.
        let with_section;
        let files = if self.kind.class() == crate::data::design_space::ChangeClass::DesignSpace {
            with_section = with_design_section(files)?;
            &with_section
        } else {
            files
        };
        match self.kind {
            ChangeKind::PrimaryWindow | ChangeKind::SustainerWindow => {
                let (key, now) = if self.kind == ChangeKind::PrimaryWindow {
                    (
                        "primary",
                        data.catalogue.system().design.primary.ratio_within_g,
                    )
                } else {
                    (
                        "sustainer",
                        data.catalogue.system().design.sustainer.ratio_within_g,
                    )
                };
                let wider = denoise_to_9_decimals(now + self.value);
                Ok(set_json(
                    files,
                    SYSTEM_FILE,
                    &[(&format!("design.{key}.ratio_within_g"), wider.into())],
                )?)
            }
            ChangeKind::ProbeRange | ChangeKind::DelayRange => {
                let (key, set, allowed) = if self.kind == ChangeKind::ProbeRange {
                    (
                        "probe_length_m",
                        &data.catalogue.system().design.probe_length_m,
                        PROBE_ALLOWED,
                    )
                } else {
                    (
                        "delay_s",
                        &data.catalogue.system().design.delay_s,
                        DELAY_ALLOWED,
                    )
                };
                let n = self.value.round().max(0.0) as usize;
                let values =
                    widened(&set.values, n, allowed).ok_or(ChangeError::CannotWiden { key })?;
                let has_step =
                    json::value_span(json_of(files, SYSTEM_FILE)?, &format!("design.{key}.step"))
                        .is_some();
                if has_step {
                    // The same marks: the grid from/step/to reaches the new ends.
                    Ok(set_json(
                        files,
                        SYSTEM_FILE,
                        &[
                            (&format!("design.{key}.from"), values[0].into()),
                            (&format!("design.{key}.to"), values[values.len() - 1].into()),
                        ],
                    )?)
                } else {
                    Ok(set_json(
                        files,
                        SYSTEM_FILE,
                        &[(&format!("design.{key}.values"), values.into())],
                    )?)
                }
            }
            ChangeKind::NarrowestRow => {
                let sys = data.catalogue.system();
                let lower = lowered_floor(sys, self.value).ok_or_else(|| ChangeError::NoEffect {
                    words: format!(
                        "design.min_row_kg ({} kg) is at or below the {} kg the scale tells apart at the chart's lightest load: the scale's floor holds every row, and lowering it frees none",
                        wording::quantity(sys.design.min_row_kg, 3),
                        wording::quantity(sys.environment.narrowest_row_kg(sys.min_mass_kg), 1),
                    ),
                })?;
                Ok(set_json(
                    files,
                    SYSTEM_FILE,
                    &[("design.min_row_kg", lower.into())],
                )?)
            }
            ChangeKind::ThrustTolerance => {
                let once = scale_column(files, PRIMARY_MOTORS_FILE, "thrust_sigma_frac", cut)?;
                Ok(scale_column(
                    &once,
                    SUSTAINER_MOTORS_FILE,
                    "thrust_sigma_frac",
                    cut,
                )?)
            }
            ChangeKind::ThrustTemperature | ChangeKind::BurnTimeTemperature => {
                let tm = &data.scenario.temperature_model;
                let (key, now) = if self.kind == ChangeKind::ThrustTemperature {
                    ("thrust_per_k", tm.thrust_per_k)
                } else {
                    ("burn_time_per_k", tm.burn_time_per_k)
                };
                let scaled = denoise_to_9_decimals(now * self.value);
                Ok(set_json(
                    files,
                    VARIABLES_FILE,
                    &[(&format!("temperature_model.{key}"), scaled.into())],
                )?)
            }
            ChangeKind::AddCanopy => added_canopy(files, data, self.value),
            _ => self.apply_motors(files, data),
        }
    }

    fn file(&self) -> &'static str {
        match self.kind {
            ChangeKind::AddPrimaryMotor | ChangeKind::PrimaryBurnTime => PRIMARY_MOTORS_FILE,
            _ => SUSTAINER_MOTORS_FILE,
        }
    }

    /// `files` with the change made to its motor file, as a user would edit it: an
    /// added motor is a new line (burn time and tolerance of the nearest size, named
    /// `P-25-added`); a burn-time factor scales every motor's `burn_time_s`
    /// ([`scale_column`](crate::data::edit::scale_column)).
    ///
    /// # Errors
    /// Why the change cannot be made to these files (a motor of that thrust exists, the
    /// file does not read as CSV).
    fn apply_motors(&self, files: &DataFiles, data: &Dataset) -> Result<DataFiles, ChangeError> {
        let file = self.file();
        let pack = match self.kind {
            ChangeKind::AddPrimaryMotor => data.catalogue.primary(),
            ChangeKind::AddSustainerMotor => data.catalogue.sustainer(),
            _ => return Ok(scale_column(files, file, "burn_time_s", self.value)?),
        };
        edit_csv(files, file, |headers, records| {
            records.push(added_motor(headers, pack, self.value, file)?);
            Ok(())
        })
    }
}

/// Values a probe length may take: positive, at most 20 m (as `design.probe_length_m`).
const PROBE_ALLOWED: (f64, f64, bool) = (0.0, 20.0, false);
/// Values a delay may take: 0 to 10 s (as `design.delay_s`).
const DELAY_ALLOWED: (f64, f64, bool) = (0.0, 10.0, true);

/// `n` marks in words.
fn marks(n: f64) -> String {
    if (n - 1.0).abs() < 1e-9 {
        "1 mark".to_string()
    } else {
        format!("{} marks", wording::quantity(n, 0))
    }
}

/// `values` (ascending, at least two) extended by up to `n` marks beyond each end, each
/// spaced as the end's own gap (a grid's step), as far as `(lo, hi, lo_included)`
/// allows — a delay range starting at 0 s grows upward only; `None` when no mark can
/// be added.
pub fn widened(values: &[f64], n: usize, (lo, hi, lo_in): (f64, f64, bool)) -> Option<Vec<f64>> {
    let (first, last) = (*values.first()?, *values.last()?);
    let n_values = values.len();
    if n_values < 2 {
        return None;
    }
    let (g_lo, g_hi) = (
        values[1] - values[0],
        values[n_values - 1] - values[n_values - 2],
    );
    let ok_lo = |x: f64| if lo_in { x >= lo - 1e-9 } else { x > lo + 1e-9 };
    let below: Vec<f64> = (1..=n)
        .map(|k| denoise_to_9_decimals(first - k as f64 * g_lo))
        .take_while(|&x| ok_lo(x))
        .collect();
    let above: Vec<f64> = (1..=n)
        .map(|k| denoise_to_9_decimals(last + k as f64 * g_hi))
        .take_while(|&x| x <= hi + 1e-9)
        .collect();
    if below.is_empty() && above.is_empty() {
        return None;
    }
    let mut out: Vec<f64> = below.into_iter().rev().collect();
    out.extend_from_slice(values);
    out.extend(above);
    Some(out)
}

/// `design.min_row_kg` of `sys` cut by the share `cut`, but never below the scale's
/// floor at the chart's lightest load (2 × 1.96 σ × that mass, the narrowest row a
/// scale tells apart there; heavier loads' floors are wider still, and
/// [`crate::design::floor::RowFloor`] takes the wider of the two at every mass);
/// `None` when the data's floor is at or below the scale's already, so that no cut
/// changes any row's floor.
pub fn lowered_floor(sys: &crate::data::System, cut: f64) -> Option<f64> {
    let now = sys.design.min_row_kg;
    let scale = sys.environment.narrowest_row_kg(sys.min_mass_kg);
    (now > scale + 1e-9).then(|| denoise_to_9_decimals((now * (1.0 - cut)).max(scale)))
}

/// Why a catalogue change could not be made or read back.
#[derive(Debug, thiserror::Error)]
pub enum ChangeError {
    /// A range of the design space cannot take another mark (its ends are at the
    /// values allowed).
    #[error("design.{key} cannot be extended: its ends are at the values allowed")]
    CannotWiden {
        /// The range's key.
        key: &'static str,
    },
    /// The change would change nothing the design uses.
    #[error("{words}")]
    NoEffect {
        /// Why, in words.
        words: String,
    },
    /// The file has a motor of that thrust (a canopy of that diameter) already.
    #[error("{file} has a {size} already")]
    Exists {
        /// The file's name.
        file: &'static str,
        /// The size in words: "10 kN motor", "9.8 m canopy".
        size: String,
    },
    /// The file has no line to copy the added size's other properties from.
    #[error("{file} has no line to copy the added size's properties from")]
    NothingToCopy {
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
    /// The files cannot be edited (a file missing, not CSV, no such column).
    #[error(transparent)]
    Edit(#[from] EditError),
    /// The changed files are refused by the data layer's checks.
    #[error(transparent)]
    Data(#[from] crate::data::DataError),
    /// The changed catalogue does not solve.
    #[error(transparent)]
    Solve(#[from] crate::solver::SolveError),
}

/// `files` with a canopy of `diameter_m` added to `parachutes.csv`: a new line copying
/// every other column (drag coefficient, cluster factors) from the canopy of the nearest
/// diameter, named `C-8-added`.
///
/// # Errors
/// A canopy of that diameter exists, or the file does not read as CSV.
fn added_canopy(
    files: &DataFiles,
    data: &Dataset,
    diameter_m: f64,
) -> Result<DataFiles, ChangeError> {
    let file = PARACHUTES_FILE;
    let canopies = data.catalogue.parachutes();
    let d = denoise_to_9_decimals(diameter_m);
    if canopies.iter().any(|c| (c.diameter_m - d).abs() < 1e-9) {
        return Err(ChangeError::Exists {
            file,
            size: format!("{} m canopy", wording::quantity(d, 3)),
        });
    }
    let nearest = canopies
        .iter()
        .min_by(|a, b| {
            (a.diameter_m - d)
                .abs()
                .total_cmp(&(b.diameter_m - d).abs())
        })
        .ok_or(ChangeError::NothingToCopy { file })?;
    edit_csv(files, file, |headers, records| {
        let (name_at, diameter_at) = (
            column_of(headers, file, "name")?,
            column_of(headers, file, "diameter_m")?,
        );
        let model = records
            .iter()
            .find(|r| r.get(name_at).map(str::trim) == Some(nearest.name.as_str()))
            .ok_or(ChangeError::NothingToCopy { file })?;
        let name = format!("C-{}-added", wording::quantity(d, 3));
        let diameter = d.to_string();
        let added: csv::StringRecord = model
            .iter()
            .enumerate()
            .map(|(i, c)| match i {
                i if i == name_at => name.as_str(),
                i if i == diameter_at => diameter.as_str(),
                _ => c,
            })
            .collect();
        records.push(added);
        Ok(())
    })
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
            size: format!("{} motor", wording::kn(kn)),
        });
    }
    let nearest = pack
        .motors
        .iter()
        .min_by_key(|m| (m.thrust_n - n).abs())
        .ok_or(ChangeError::NothingToCopy { file })?;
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

/// The words of `changes`: "add a 5 kN primary motor and primary burn time × 0.9";
/// three or more as a list, "A, B and C".
pub fn words(changes: &[Change]) -> String {
    let all: Vec<String> = changes.iter().map(Change::words).collect();
    match all.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => all.join(""),
    }
}

/// `files` with `changes` made in turn (each read against `data`).
pub(super) fn changed_files(
    changes: &[Change],
    files: &DataFiles,
    data: &Dataset,
) -> Result<DataFiles, ChangeError> {
    changes
        .iter()
        .try_fold(files.clone(), |f, change| change.apply(&f, data))
}

/// The chart's field settings `held` with the marks a change added to the ranges of
/// the design space (`before` → `after`): a trial holds the rows to the chart's
/// settings, so a range extended for them must offer its new marks too, or the trial
/// would try nothing new. The trial's rows may then use a new mark besides the chart's
/// settings; whether the whole chart keeps its budget of distinct values with it is
/// for the suggestion's chart, designed anew, to say.
pub(super) fn with_added_marks(
    held: &FieldSettings,
    before: &Dataset,
    after: &Dataset,
) -> FieldSettings {
    let add = |held: &[f64], old: &[f64], new: &[f64]| {
        let mut v: Vec<f64> = held.to_vec();
        v.extend(
            new.iter()
                .filter(|x| !old.iter().any(|o| (*o - **x).abs() <= 1e-9)),
        );
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
        v
    };
    let (b, a) = (
        &before.catalogue.system().design,
        &after.catalogue.system().design,
    );
    FieldSettings {
        probe_lengths_m: add(
            &held.probe_lengths_m,
            &b.probe_length_m.values,
            &a.probe_length_m.values,
        ),
        delays_s: add(&held.delays_s, &b.delay_s.values, &a.delay_s.values),
    }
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
    fn an_added_canopy_copies_the_nearest_diameters_coefficients() {
        let (files, data) = embedded();
        let change = Change {
            kind: ChangeKind::AddCanopy,
            value: 8.5,
        };
        let changed = change.apply(&files, &data).expect("applies");
        let again = Dataset::from_files(&changed).expect("reads");
        let canopies = again.catalogue.parachutes();
        assert_eq!(canopies.len(), data.catalogue.parachutes().len() + 1);
        let added = canopies
            .iter()
            .find(|c| c.name == "C-8.5-added")
            .expect("the 8.5 m canopy");
        assert_eq!(added.diameter_m, 8.5);
        // 9.8 m is nearer 8.5 m than 6.5 m is: its drag coefficient and cluster factors.
        let nearest = &data.catalogue.parachutes()[1];
        assert_eq!(nearest.diameter_m, 9.8);
        assert_eq!(added.drag_coefficient, nearest.drag_coefficient);
        assert_eq!(added.cluster_factors, nearest.cluster_factors);
        assert_eq!(change.words(), "add a 8.5 m canopy");
        assert_eq!(change.kind.class().words(), "hardware");
        for name in crate::data::DATA_FILE_NAMES {
            if name != PARACHUTES_FILE {
                assert_eq!(changed.get(name), files.get(name), "{name}");
            }
        }
        let e = Change {
            kind: ChangeKind::AddCanopy,
            value: 9.8,
        }
        .apply(&files, &data)
        .expect_err("9.8 m exists");
        assert_eq!(e.to_string(), "parachutes.csv has a 9.8 m canopy already");
    }

    #[test]
    fn a_temperature_factor_scales_its_coefficient_either_way() {
        let (files, data) = embedded();
        let tm = data.scenario.temperature_model;
        for f in [0.0, 0.5, 1.5] {
            let c = Change {
                kind: ChangeKind::ThrustTemperature,
                value: f,
            };
            let again =
                Dataset::from_files(&c.apply(&files, &data).expect("applies")).expect("reads");
            let now = again.scenario.temperature_model;
            assert!(
                (now.thrust_per_k - f * tm.thrust_per_k).abs() < 1e-12,
                "{f}"
            );
            assert_eq!(now.burn_time_per_k, tm.burn_time_per_k);
        }
        let c = Change {
            kind: ChangeKind::BurnTimeTemperature,
            value: 2.0,
        };
        let again = Dataset::from_files(&c.apply(&files, &data).expect("applies")).expect("reads");
        assert!(
            (again.scenario.temperature_model.burn_time_per_k - 2.0 * tm.burn_time_per_k).abs()
                < 1e-12
        );
        assert_eq!(c.words(), "burn-time-temperature coefficient × 2");
        assert_eq!(c.short(), "× 2");
        assert_eq!(c.size(), 1.0);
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
            assert_eq!(a.burn_time_s, denoise_to_9_decimals(b.burn_time_s * 1.3));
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

    #[test]
    fn a_relaxation_edits_the_design_space_and_a_property_the_file_that_holds_it() {
        let (files, data) = embedded();
        let w = Change {
            kind: ChangeKind::SustainerWindow,
            value: 0.2,
        };
        let changed = w.apply(&files, &data).expect("applies");
        let again = Dataset::from_files(&changed).expect("reads");
        // The file differs from the data's in that one value: one line, the rest as
        // its author wrote it.
        let lines = |f: &DataFiles, name: &str| -> Vec<String> {
            String::from_utf8_lossy(f.get(name).unwrap_or_default())
                .lines()
                .map(str::to_string)
                .collect()
        };
        let (old, new) = (lines(&files, SYSTEM_FILE), lines(&changed, SYSTEM_FILE));
        assert_eq!(old.len(), new.len());
        let differ: Vec<(&String, &String)> =
            old.iter().zip(&new).filter(|(a, b)| a != b).collect();
        assert_eq!(differ.len(), 1, "{differ:?}");
        assert_eq!(
            differ[0].0.replace("0.15", "0.35"),
            *differ[0].1,
            "{differ:?}"
        );
        let before = data.catalogue.system().design.sustainer.ratio_within_g;
        let after = again.catalogue.system().design.sustainer.ratio_within_g;
        assert!((after - before - 0.2).abs() < 1e-9, "{before} → {after}");
        // The motors are untouched.
        assert_eq!(
            again.catalogue.primary().motors,
            data.catalogue.primary().motors
        );
        let t = Change {
            kind: ChangeKind::ThrustTolerance,
            value: 0.5,
        };
        let again = Dataset::from_files(&t.apply(&files, &data).expect("applies")).expect("reads");
        for (a, b) in again
            .catalogue
            .sustainer()
            .motors
            .iter()
            .chain(&again.catalogue.primary().motors)
            .zip(
                data.catalogue
                    .sustainer()
                    .motors
                    .iter()
                    .chain(&data.catalogue.primary().motors),
            )
        {
            assert!((a.thrust_sigma_frac - 0.5 * b.thrust_sigma_frac).abs() < 1e-12);
        }
        // A factor of 0 removes the thrust's temperature response.
        let k = Change {
            kind: ChangeKind::ThrustTemperature,
            value: 0.0,
        };
        let again = Dataset::from_files(&k.apply(&files, &data).expect("applies")).expect("reads");
        assert_eq!(again.scenario.temperature_model.thrust_per_k, 0.0);
        let changed = k.apply(&files, &data).expect("applies");
        let (old, new) = (
            lines(&files, VARIABLES_FILE),
            lines(&changed, VARIABLES_FILE),
        );
        let differ: Vec<(&String, &String)> =
            old.iter().zip(&new).filter(|(a, b)| a != b).collect();
        assert_eq!(differ.len(), 1, "{differ:?}");
        assert_eq!(differ[0].1.trim(), "\"thrust_per_k\": 0.0,");
        assert_eq!(
            again.scenario.temperature_model.burn_time_per_k,
            data.scenario.temperature_model.burn_time_per_k
        );
        assert_eq!(w.kind.class().words(), "design space");
        assert_eq!(w.words(), "widen the sustainer window by 0.2 G");
    }

    #[test]
    fn a_range_relaxation_adds_marks_beyond_each_end_as_far_as_allowed() {
        let (files, data) = embedded();
        let space = &data.catalogue.system().design;
        let p = Change {
            kind: ChangeKind::ProbeRange,
            value: 2.0,
        };
        let again = Dataset::from_files(&p.apply(&files, &data).expect("applies")).expect("reads");
        let wider = &again.catalogue.system().design;
        // Two marks of the grid's step beyond each end, the marks between unchanged.
        let old = &space.probe_length_m.values;
        let new = &wider.probe_length_m.values;
        let step = old[1] - old[0];
        assert_eq!(new.len(), old.len() + 4);
        assert_eq!(&new[2..new.len() - 2], &old[..]);
        assert!((old[0] - new[0] - 2.0 * step).abs() < 1e-9, "{new:?}");
        assert!((new[new.len() - 1] - old[old.len() - 1] - 2.0 * step).abs() < 1e-9);
        assert_eq!(wider.probe_length_m.distinct, space.probe_length_m.distinct);
        // Nothing else of the space moved.
        assert_eq!(wider.delay_s, space.delay_s);
        assert_eq!(wider.primary, space.primary);
        assert_eq!(wider.min_row_kg, space.min_row_kg);
        // The delay range starts at 0 s, where no delay is shorter: it grows upward.
        let d = Change {
            kind: ChangeKind::DelayRange,
            value: 3.0,
        };
        let again = Dataset::from_files(&d.apply(&files, &data).expect("applies")).expect("reads");
        let (old, new) = (
            &space.delay_s.values,
            &again.catalogue.system().design.delay_s.values,
        );
        assert_eq!(old[0], 0.0);
        assert_eq!(&new[..old.len()], &old[..]);
        assert_eq!(new.len(), old.len() + 3);
        assert_eq!(
            again.catalogue.system().design.probe_length_m,
            space.probe_length_m
        );
        assert_eq!(d.words(), "extend the delay range by 3 marks each way");
        assert_eq!(d.kind.class().words(), "design space");
        // A trial holds the chart's settings plus the marks the range gained (else it
        // would try nothing new), and nothing else.
        let held = FieldSettings {
            probe_lengths_m: vec![3.0, 3.42],
            delays_s: vec![0.15],
        };
        let p_data = Dataset::from_files(&p.apply(&files, &data).expect("applies")).expect("reads");
        let h = with_added_marks(&held, &data, &p_data);
        let old = &space.probe_length_m.values;
        let (lo, hi) = (old[0], old[old.len() - 1]);
        assert_eq!(h.delays_s, held.delays_s);
        assert_eq!(h.probe_lengths_m.len(), 6, "{h:?}");
        assert!(h
            .probe_lengths_m
            .iter()
            .all(|x| *x < lo || *x > hi || held.probe_lengths_m.contains(x)));
        // A list of values grows by its end gaps; a list at both limits cannot grow.
        assert_eq!(
            widened(&[0.1, 0.2, 0.4], 2, DELAY_ALLOWED),
            Some(vec![0.0, 0.1, 0.2, 0.4, 0.6, 0.8])
        );
        assert_eq!(widened(&[0.05, 20.0], 3, PROBE_ALLOWED), None);
    }

    #[test]
    fn the_narrowest_row_is_lowered_never_below_the_weighing_error_floor() {
        let (files, data) = embedded();
        let sys = data.catalogue.system();
        let scale = sys.environment.narrowest_row_kg(sys.min_mass_kg);
        // Embedded: 10 kg is below what the scale tells apart at the lightest load, so
        // no cut changes a row's floor; the change says so instead of a trial.
        assert!(sys.design.min_row_kg < scale);
        let c = Change {
            kind: ChangeKind::NarrowestRow,
            value: 0.5,
        };
        let e = c.apply(&files, &data).expect_err("no effect");
        assert!(matches!(e, ChangeError::NoEffect { .. }), "{e}");
        // With a floor of the data's own above the scale's, a cut lowers it — as far
        // as the scale's floor at the lightest load and no further.
        let high =
            set_json(&files, SYSTEM_FILE, &[("design.min_row_kg", 60.0.into())]).expect("edits");
        let data60 = Dataset::from_files(&high).expect("reads");
        for cut in [0.1, 0.5, 0.7, 0.9, 0.99] {
            let c = Change {
                kind: ChangeKind::NarrowestRow,
                value: cut,
            };
            let again =
                Dataset::from_files(&c.apply(&high, &data60).expect("applies")).expect("reads");
            let lowered = again.catalogue.system();
            let min = lowered.design.min_row_kg;
            assert!(min < 60.0 && min >= scale - 1e-9, "{cut}: {min}");
            assert!(
                (min - (60.0 * (1.0 - cut)).max(scale)).abs() < 1e-6,
                "{cut}"
            );
            // At every mass the row floor is still at least the scale's 2 × 1.96 σ ×
            // mass, the narrowest row a scale tells apart.
            let floor = crate::design::floor::RowFloor::of(lowered);
            let per_kg = 2.0 * 1.959964 * lowered.environment.weighing_sd_rel;
            let mut m = lowered.min_mass_kg;
            while m < lowered.max_mass_kg {
                assert!(floor.narrowest_kg(m, m + 100.0) >= per_kg * (m + 50.0) - 1e-6);
                m += 250.0;
            }
        }
        // A cut near 1 stops at the scale's floor at the lightest load.
        assert_eq!(
            lowered_floor(data60.catalogue.system(), 0.999).map(|x| x >= scale),
            Some(true)
        );
    }

    #[test]
    fn a_relaxation_of_a_system_without_a_design_section_starts_from_the_embedded_one() {
        let (mut files, _) = embedded();
        let mut sys: serde_json::Value =
            serde_json::from_slice(files.get(SYSTEM_FILE).unwrap_or_default()).expect("json");
        sys.as_object_mut().map(|o| o.remove("design"));
        files.set(
            SYSTEM_FILE,
            serde_json::to_vec_pretty(&sys).expect("serialises"),
        );
        let data = Dataset::from_files(&files).expect("the embedded design section applies");
        for kind in [ChangeKind::SustainerWindow, ChangeKind::ProbeRange] {
            let c = Change { kind, value: 2.0 };
            let again = Dataset::from_files(&c.apply(&files, &data).expect("applies"))
                .expect("the changed data read");
            let (a, b) = (
                &again.catalogue.system().design,
                &data.catalogue.system().design,
            );
            assert!(a != b, "{kind:?} changed the space");
            assert_eq!(
                a.objective, b.objective,
                "the rest of the section is the embedded one"
            );
        }
    }
}
