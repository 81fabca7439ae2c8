//! Suggestions (`design --suggest`): where the design space holds no rig that passes a
//! row, try the changes the data list (`design.suggest`): relaxations of the design
//! space (a level window widened, a range extended, the narrowest row lowered),
//! catalogue additions (a primary or sustainer motor size, a canopy size), catalogue
//! properties (every motor's thrust tolerance, the thrust- and burn-time-temperature
//! coefficients, burn times) — and name, per failing row and kind, the smallest change
//! tried that frees it, kind by kind how far it got, and the smallest single change (or
//! the fewest changes together) that certifies them all, with the chart it gives.
//!
//! **Order.** Kinds are tried in the data's order. A grid kind's values go smallest
//! change first (see [`SuggestStep`](crate::data::design_space::SuggestStep)) up to the
//! first that certifies every failing row, then refined between its grid points
//! ([`refine_grid`]); a bisected kind's size is found by [`bisect`]. The suggestion is the first kind that certifies, at its smallest
//! certifying change. Where no single change does, the closest change of each kind
//! (among the kinds that freed some load alone) is paired with the closest of each
//! other kind, closest pairs first, and tried the same way; where no pair does, the
//! pair that came nearest takes the closest change of each other kind as a third, and
//! so on up to [`MAX_CHANGES`]. A change is tried on the failing rows' loads only: the files are edited
//! ([`Change::apply`], the same text a user would write), read again by the data layer
//! (so they are checked like any data set), solved, and those loads designed as
//! [`crate::design::run::design_ranges`] does.
//!
//! **Honest selection.** Every trial confirms on a chart stream of its own
//! ([`trial_seed`]), so no trial's verdict rests on numbers another trial, or the
//! chart, chose on. Picking the first of many changes whose confirmations pass would
//! still let noise pick the winner; so the suggestion's chart is a whole new design of
//! the changed data, confirmed on a chart stream of its own ([`suggestion_seed`]),
//! which no trial saw. Its verdicts are the ones reported: a change that certifies the
//! failing rows but fails others (a burn time moves every row) says so.

use serde::Serialize;

use crate::data::design_space::ChangeKind;
use crate::data::{
    json, DataFiles, Dataset, Pack, PARACHUTES_FILE, PRIMARY_MOTORS_FILE, SUSTAINER_MOTORS_FILE,
    SYSTEM_FILE, VARIABLES_FILE,
};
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
    /// The change in words, e.g. "add a 25 kN primary motor", "primary burn time × 1.05",
    /// "widen the sustainer window by 0.2 G".
    pub fn words(&self) -> String {
        let share = || wording::percent_setting(round9(self.value));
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
                format!("−{}", wording::percent_setting(round9(self.value)))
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
        let cut = round9(1.0 - self.value);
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
                let wider = round9(now + self.value);
                set_json(
                    files,
                    SYSTEM_FILE,
                    &[(&format!("design.{key}.ratio_within_g"), wider.into())],
                )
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
                    set_json(
                        files,
                        SYSTEM_FILE,
                        &[
                            (&format!("design.{key}.from"), values[0].into()),
                            (&format!("design.{key}.to"), values[values.len() - 1].into()),
                        ],
                    )
                } else {
                    set_json(
                        files,
                        SYSTEM_FILE,
                        &[(&format!("design.{key}.values"), values.into())],
                    )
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
                set_json(files, SYSTEM_FILE, &[("design.min_row_kg", lower.into())])
            }
            ChangeKind::ThrustTolerance => {
                let once = scale_column(files, PRIMARY_MOTORS_FILE, "thrust_sigma_frac", cut)?;
                scale_column(&once, SUSTAINER_MOTORS_FILE, "thrust_sigma_frac", cut)
            }
            ChangeKind::ThrustTemperature | ChangeKind::BurnTimeTemperature => {
                let tm = &data.scenario.temperature_model;
                let (key, now) = if self.kind == ChangeKind::ThrustTemperature {
                    ("thrust_per_k", tm.thrust_per_k)
                } else {
                    ("burn_time_per_k", tm.burn_time_per_k)
                };
                let scaled = round9(now * self.value);
                set_json(
                    files,
                    VARIABLES_FILE,
                    &[(&format!("temperature_model.{key}"), scaled.into())],
                )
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
    /// ([`scale_column`]).
    ///
    /// # Errors
    /// Why the change cannot be made to these files (a motor of that thrust exists, the
    /// file does not read as CSV).
    fn apply_motors(&self, files: &DataFiles, data: &Dataset) -> Result<DataFiles, ChangeError> {
        let file = self.file();
        let pack = match self.kind {
            ChangeKind::AddPrimaryMotor => data.catalogue.primary(),
            ChangeKind::AddSustainerMotor => data.catalogue.sustainer(),
            _ => return scale_column(files, file, "burn_time_s", self.value),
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
        .map(|k| round9(first - k as f64 * g_lo))
        .take_while(|&x| ok_lo(x))
        .collect();
    let above: Vec<f64> = (1..=n)
        .map(|k| round9(last + k as f64 * g_hi))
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
    (now > scale + 1e-9).then(|| round9((now * (1.0 - cut)).max(scale)))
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
    /// A cell the change scales does not read as a number.
    #[error("{file}: a value to scale that is not a number")]
    NotANumber {
        /// The file's name.
        file: &'static str,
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

/// The object at `key` of `v`, made (an empty object) where it is missing or not an
/// object.
fn entry<'v>(v: &'v mut serde_json::Value, key: &str) -> &'v mut serde_json::Value {
    if !v.is_object() {
        *v = serde_json::Value::Object(serde_json::Map::new());
    }
    let slot = &mut v[key];
    if !slot.is_object() {
        *slot = serde_json::Value::Object(serde_json::Map::new());
    }
    slot
}

/// `files` whose `system.json` has a `design` section: as they are, or with the
/// embedded data's section added (the one the data layer applies where it is missing).
fn with_design_section(files: &DataFiles) -> Result<DataFiles, ChangeError> {
    let file = SYSTEM_FILE;
    if json::value_span(json_of(files, file)?, "design").is_some() {
        return Ok(files.clone());
    }
    let embedded: serde_json::Value = serde_json::from_slice(
        DataFiles::embedded().get(file).unwrap_or_default(),
    )
    .map_err(|e| ChangeError::Csv {
        file,
        message: e.to_string(),
    })?;
    set_json(files, file, &[("design", embedded["design"].clone())])
}

/// `text` with the member `path` (missing from it) added as the last member of its
/// parent object, which the text has: on a line of its own, indented two spaces a
/// level; `false` (nothing changed) where the parent is not an object of the text.
fn added_member(text: &mut String, path: &str, value: &serde_json::Value) -> bool {
    let (parent, key) = match path.rfind('.') {
        Some(cut) => (Some(&path[..cut]), &path[cut + 1..]),
        None => (None, path),
    };
    let span = match parent {
        Some(p) => json::value_span(text, p),
        None => {
            let start = text.len() - text.trim_start().len();
            let end = text.trim_end().len();
            (end > start).then_some(start..end)
        }
    };
    let Some(span) = span.filter(|s| text[s.clone()].starts_with('{')) else {
        return false;
    };
    let body = text[span.start + 1..span.end - 1].trim_end();
    let at = span.start + 1 + body.len();
    let depth = path.matches('.').count() + 1;
    let member = format!(
        "{}\n{}{}: {value}",
        if body.trim().is_empty() { "" } else { "," },
        "  ".repeat(depth),
        serde_json::Value::from(key)
    );
    text.insert_str(at, &member);
    true
}

/// The text of the JSON file `file` of `files`, as the data layer reads it (UTF-8, a
/// byte-order mark dropped).
fn json_of<'f>(files: &'f DataFiles, file: &'static str) -> Result<&'f str, ChangeError> {
    let bytes = files.get(file).ok_or(ChangeError::Missing { file })?;
    Ok(crate::data::json_text(file, bytes)?)
}

/// `files` with the values at `edits` (key paths, `design.min_row_kg`) of the JSON file
/// `file` set. A value the file has is written over where it stands
/// ([`json::value_span`]), every other byte left as its author wrote it, so the changed
/// file differs from the original in that value alone; a path the file does not have
/// is made (objects on the way) and the file written back pretty.
fn set_json(
    files: &DataFiles,
    file: &'static str,
    edits: &[(&str, serde_json::Value)],
) -> Result<DataFiles, ChangeError> {
    let json = |e: serde_json::Error| ChangeError::Csv {
        file,
        message: e.to_string(),
    };
    let mut text = json_of(files, file)?.to_string();
    for (path, value) in edits {
        match json::value_span(&text, path) {
            Some(span) => text.replace_range(span, &value.to_string()),
            None if added_member(&mut text, path, value) => {}
            None => {
                let mut root: serde_json::Value = serde_json::from_str(&text).map_err(json)?;
                let mut keys: Vec<&str> = path.split('.').collect();
                let last = keys.pop().unwrap_or_default();
                let mut at = &mut root;
                for k in keys {
                    at = entry(at, k);
                }
                if !at.is_object() {
                    *at = serde_json::Value::Object(serde_json::Map::new());
                }
                at[last] = value.clone();
                text = serde_json::to_string_pretty(&root).map_err(json)?;
                text.push('\n');
            }
        }
    }
    let mut changed = files.clone();
    changed.set(file, text.into_bytes());
    Ok(changed)
}

/// `files` with the CSV file `file` read as its header and records, the records
/// edited by `edit` (given the header), and the file written back.
///
/// # Errors
/// The file is missing or does not read as CSV, or what `edit` returns.
fn edit_csv(
    files: &DataFiles,
    file: &'static str,
    edit: impl FnOnce(&csv::StringRecord, &mut Vec<csv::StringRecord>) -> Result<(), ChangeError>,
) -> Result<DataFiles, ChangeError> {
    let bytes = files.get(file).ok_or(ChangeError::Missing { file })?;
    let csv = |message: String| ChangeError::Csv { file, message };
    let mut reader = csv::Reader::from_reader(bytes);
    let headers = reader.headers().map_err(|e| csv(e.to_string()))?.clone();
    let mut records = reader
        .records()
        .collect::<Result<Vec<_>, _>>()
        .map_err(|e| csv(e.to_string()))?;
    edit(&headers, &mut records)?;
    let mut w = csv::Writer::from_writer(Vec::new());
    for r in std::iter::once(&headers).chain(&records) {
        w.write_record(r).map_err(|e| csv(e.to_string()))?;
    }
    let out = w.into_inner().map_err(|e| csv(e.to_string()))?;
    let mut changed = files.clone();
    changed.set(file, out);
    Ok(changed)
}

/// The position of `column` in `headers`.
fn column_of(
    headers: &csv::StringRecord,
    file: &'static str,
    column: &'static str,
) -> Result<usize, ChangeError> {
    headers
        .iter()
        .position(|h| h.trim() == column)
        .ok_or(ChangeError::NoColumn { file, column })
}

/// `files` with every cell of `column` of the CSV file `file` times `factor`.
fn scale_column(
    files: &DataFiles,
    file: &'static str,
    column: &'static str,
    factor: f64,
) -> Result<DataFiles, ChangeError> {
    edit_csv(files, file, |headers, records| {
        let at = column_of(headers, file, column)?;
        for r in records.iter_mut() {
            let x: f64 = r
                .get(at)
                .and_then(|c| c.trim().parse().ok())
                .ok_or(ChangeError::NotANumber { file })?;
            let scaled = round9(x * factor).to_string();
            *r = r
                .iter()
                .enumerate()
                .map(|(i, c)| if i == at { scaled.as_str() } else { c })
                .collect();
        }
        Ok(())
    })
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
    let d = round9(diameter_m);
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
    /// The chart seed its confirmations ran on (a stream of its own: [`trial_seed`]).
    pub seed: u64,
    /// Rows designed over the failing loads (a load range may be split).
    pub rows: usize,
    /// Of them, confirmed PASS.
    pub passed: usize,
    /// Failing loads still not passing, kg.
    pub kg_not_passing: f64,
    /// For each row of [`Suggestions::not_passing`], whether every row designed over
    /// its loads was confirmed PASS.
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
    fn alone_of(&self, kind: ChangeKind) -> bool {
        self.single().is_some_and(|c| c.kind == kind)
    }

    /// Every failing load is confirmed PASS under the change.
    pub fn certifies(&self) -> bool {
        self.refused.is_none() && self.rows > 0 && self.passed == self.rows
    }
}

/// Domain of the trials' confirmation streams.
const TRIAL_DOMAIN: u64 = 0x7472_6961_6C2D_7365;

/// The chart seed of the `n`-th trial of a chart seeded with `seed`: every trial
/// confirms on numbers no other trial, the chart, nor the suggestion's chart used.
pub fn trial_seed(seed: u64, n: usize) -> u64 {
    mix64(mix64(seed ^ TRIAL_DOMAIN) ^ n as u64)
}

/// The probes of one bisection: its sizes in the order tried, and whether each
/// certified.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Bisection {
    /// (size, certified) in the order probed: the largest first.
    pub probes: Vec<(f64, bool)>,
    /// The smallest size probed that certified (`None`: not even the largest).
    pub smallest: Option<f64>,
    /// The largest size probed that did not, or 0 (the data as they are).
    pub below: f64,
}

/// Bisect the size of a change in (0, `up_to`]: probe `up_to` first; when it
/// certifies, halve the interval between the largest size known not to (0, the data
/// as they are) and the smallest known to, `probes` times, each midpoint on a grid of
/// 1e-4. Assumes a larger change helps at least as much as a smaller one; every probe
/// is a fresh design and confirmation, so noise may break that, and the result is the
/// smallest size *probed* that certified.
pub fn bisect(up_to: f64, probes: usize, certifies: impl FnMut(f64) -> bool) -> Bisection {
    bisect_on(up_to, probes, 1e-4, certifies)
}

/// [`bisect`] with every size on a grid of `resolution` (1: whole marks).
pub fn bisect_on(
    up_to: f64,
    probes: usize,
    resolution: f64,
    mut certifies: impl FnMut(f64) -> bool,
) -> Bisection {
    let on_grid = |x: f64| round9((x / resolution).round() * resolution);
    let mut out = Bisection {
        probes: Vec::new(),
        smallest: None,
        below: 0.0,
    };
    let top = on_grid(up_to);
    let ok = certifies(top);
    out.probes.push((top, ok));
    if !ok {
        out.below = top;
        return out;
    }
    let (mut lo, mut hi) = (0.0, top);
    for _ in 0..probes {
        let mid = on_grid(0.5 * (lo + hi));
        if mid <= lo || mid >= hi {
            break;
        }
        let ok = certifies(mid);
        out.probes.push((mid, ok));
        if ok {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    out.smallest = Some(hi);
    out.below = lo;
    out
}

/// What one trial did, as a search between grid points reads it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Every failing load confirmed PASS.
    pub certifies: bool,
    /// Failing loads still not passing, kg (a refused change counts as no change).
    pub kg_left: f64,
}

impl Outcome {
    /// The outcome of `trial` (`None`, or refused: nothing freed).
    fn of(trial: Option<&Trial>) -> Outcome {
        match trial {
            Some(t) if t.refused.is_none() => Outcome {
                certifies: t.certifies(),
                kg_left: t.kg_not_passing,
            },
            _ => Outcome {
                certifies: false,
                kg_left: f64::INFINITY,
            },
        }
    }
}

/// The probes of a grid kind between its grid points.
#[derive(Debug, Clone, PartialEq)]
pub struct Refinement {
    /// (value, outcome) in the order probed.
    pub probes: Vec<(f64, Outcome)>,
    /// The smallest change known to certify every failing row: a grid value or a
    /// probe (`None`: none did).
    pub certifying: Option<f64>,
}

/// Refine a grid kind between its grid points, `probes` trials at most, each value on
/// a grid of `resolution`. `tried` holds the grid values tried, in order, with their
/// outcomes; `origin` is the value that is no change (1 for a factor; `None` for an
/// added size, whose grid has no "no change" end) and counts as leaving `base_kg`.
///
/// - Where the last grid value tried certifies, the interval between it and its
///   neighbour towards no change (the next smaller size; for a factor, towards 1), which
///   did not certify, is halved: a probe that certifies becomes the upper end. The
///   smallest change probed that certified is returned.
/// - Where none certifies, the closest value (fewest kg left; the first tried on a tie)
///   is bracketed by its neighbours on the grid and the larger side halved, moving to a
///   probe that leaves fewer kg (a local search between grid points, never beyond the
///   grid's ends); the first probe that certifies ends it. Where no value freed anything,
///   nothing is probed.
///
/// Like [`bisect`], this assumes the outcome changes smoothly between neighbouring grid
/// points; each probe is a fresh design and confirmation, so noise may break that, and
/// what it finds is the smallest (or closest) value *probed*.
pub fn refine_grid(
    tried: &[(f64, Outcome)],
    origin: Option<f64>,
    base_kg: f64,
    probes: usize,
    resolution: f64,
    mut probe: impl FnMut(f64) -> Outcome,
) -> Refinement {
    let on_grid = |x: f64| round9((x / resolution).round() * resolution);
    let mut out = Refinement {
        probes: Vec::new(),
        certifying: tried.iter().find(|(_, o)| o.certifies).map(|(v, _)| *v),
    };
    if probes == 0 || tried.is_empty() {
        return out;
    }
    // Every point known: the grid values tried and the origin.
    let mut points: Vec<(f64, Outcome)> = tried.to_vec();
    if let Some(o) = origin {
        points.push((
            o,
            Outcome {
                certifies: false,
                kg_left: base_kg,
            },
        ));
    }
    points.sort_by(|a, b| a.0.total_cmp(&b.0));
    if let Some(v) = out.certifying {
        // Towards no change: for a factor the side of the origin, else smaller values.
        let toward_smaller = origin.is_none_or(|o| v > o);
        let neighbour = if toward_smaller {
            points.iter().rev().find(|(x, _)| *x < v)
        } else {
            points.iter().find(|(x, _)| *x > v)
        };
        let Some(&(n, _)) = neighbour else {
            return out;
        };
        let (mut fails, mut holds) = (n, v);
        for _ in 0..probes {
            let mid = on_grid(0.5 * (fails + holds));
            if mid == fails || mid == holds {
                break;
            }
            let o = probe(mid);
            out.probes.push((mid, o));
            if o.certifies {
                holds = mid;
            } else {
                fails = mid;
            }
        }
        out.certifying = Some(holds);
        return out;
    }
    // None certifies: a local search about the closest value.
    let Some(at) = points
        .iter()
        .enumerate()
        .filter(|(_, (x, _))| Some(*x) != origin)
        .min_by(|(i, a), (j, b)| a.1.kg_left.total_cmp(&b.1.kg_left).then(i.cmp(j)))
        .map(|(i, _)| i)
    else {
        return out;
    };
    let (mut x, mut best) = points[at];
    if best.kg_left >= base_kg - 1e-9 {
        return out;
    }
    let (mut lo, mut hi) = (
        (at > 0).then(|| points[at - 1].0),
        points.get(at + 1).map(|p| p.0),
    );
    for _ in 0..probes {
        let below = lo.map_or(0.0, |l| x - l);
        let above = hi.map_or(0.0, |h| h - x);
        let (mid, left) = if below >= above {
            match lo {
                Some(l) => (on_grid(0.5 * (l + x)), true),
                None => break,
            }
        } else {
            match hi {
                Some(h) => (on_grid(0.5 * (x + h)), false),
                None => break,
            }
        };
        if mid == x || Some(mid) == lo || Some(mid) == hi {
            break;
        }
        let o = probe(mid);
        out.probes.push((mid, o));
        if o.certifies {
            out.certifying = Some(mid);
            break;
        }
        if o.kg_left < best.kg_left {
            // The bracket closes on the new point from the side it left.
            if left {
                hi = Some(x);
            } else {
                lo = Some(x);
            }
            x = mid;
            best = o;
        } else if left {
            lo = Some(mid);
        } else {
            hi = Some(mid);
        }
    }
    out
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

/// What it would take to free one row, by one kind of change.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Take {
    /// The kind.
    pub kind: ChangeKind,
    /// The smallest change of the kind tried that freed the row (`None`: none did).
    pub change: Option<Change>,
    /// In words, or the largest tried when none freed it.
    pub words: String,
}

/// The "what it would take" table's row: one failing row, every kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RowTake {
    /// Lightest load, kg.
    pub from_kg: f64,
    /// Heaviest load, kg.
    pub to_kg: f64,
    /// Per kind, in the data's order.
    pub kinds: Vec<Take>,
}

/// The outcome of `design --suggest`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Suggestions {
    /// The rows the design could not pass with the catalogue as it is.
    pub not_passing: Vec<Unpassed>,
    /// Every change tried, in order.
    pub trials: Vec<Trial>,
    /// Per bisected kind, its probes.
    pub bisections: Vec<KindBisection>,
    /// Per failing row, the smallest change of each kind tried that freed it.
    pub table: Vec<RowTake>,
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
    pub plan: Plan,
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
/// where none does, the closest change of each kind that freed some load is paired with
/// the closest of each other, closest pairs first, up to the first pair that certifies;
/// where no pair does, the nearest pair takes a third change the same way, and so on up
/// to [`MAX_CHANGES`]. `progress` is
/// called once per change tried. A change the catalogue refuses is a
/// [`Trial::refused`], not an error.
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
    let held = designed.settings.clone();
    let space = &data.catalogue.system().design;
    let base_kg: f64 = ranges.iter().map(|(a, b)| b - a).sum();
    let run = |changes: Vec<Change>, trials: &mut Vec<Trial>| -> bool {
        let trial_plan = Plan {
            seed: trial_seed(plan.seed, trials.len()),
            ..plan.clone()
        };
        let loads = Loads {
            ranges: &ranges,
            plan: &trial_plan,
            budget,
            held: &held,
        };
        let trial = try_changes(&changes, files, data, tables.min_mass_kg, &loads);
        progress(&trial);
        let certifies = trial.certifies();
        trials.push(trial);
        certifies
    };
    // Per kind: its smallest certifying change, if any.
    let mut certifying: Vec<Change> = Vec::new();
    for step in &space.suggest {
        let kind = step.change;
        match step.up_to {
            Some(up_to) => {
                // The goal is every row; where the largest size frees only some, the
                // bisection goes on for those (the table's smallest change per row).
                let mut goal: Option<Vec<bool>> = None;
                let trials = &mut out.trials;
                let b = bisect_on(up_to, step.probes, kind.resolution(), |value| {
                    let all = run(vec![Change { kind, value }], trials);
                    let freed = trials.last().map(|t| t.freed.clone()).unwrap_or_default();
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
                if let (true, Some(value)) = (all, b.smallest) {
                    certifying.push(Change { kind, value });
                }
                out.bisections.push(KindBisection {
                    kind,
                    certifies: all,
                    bisection: b,
                });
            }
            None => {
                let mut tried: Vec<(f64, Outcome)> = Vec::new();
                for &value in &step.values {
                    let certifies = run(vec![Change { kind, value }], &mut out.trials);
                    tried.push((value, Outcome::of(out.trials.last())));
                    if certifies {
                        break;
                    }
                }
                let trials = &mut out.trials;
                let r = refine_grid(
                    &tried,
                    kind.is_factor().then_some(1.0),
                    base_kg,
                    step.refine,
                    kind.resolution(),
                    |value| {
                        run(vec![Change { kind, value }], trials);
                        Outcome::of(trials.last())
                    },
                );
                if let Some(value) = r.certifying {
                    certifying.push(Change { kind, value });
                }
            }
        }
    }
    out.kinds = reach(&out.trials, space, base_kg, &certifying);
    out.table = table(&out.not_passing, &out.trials, &out.kinds);
    if let Some(first) = certifying.first() {
        out.suggestion = Some(vec![*first]);
        return out;
    }
    // No single change: the closest change of each kind, two kinds at a time.
    for pair in closest_pairs(&out.trials, base_kg) {
        if run(pair.clone(), &mut out.trials) {
            out.suggestion = Some(pair);
            return out;
        }
    }
    // No pair: the nearest combination takes the closest change of each other kind,
    // closest first, one more change at a time.
    for n in 3..=MAX_CHANGES {
        for more in extended(&out.trials, base_kg, n - 1) {
            if run(more.clone(), &mut out.trials) {
                out.suggestion = Some(more);
                return out;
            }
        }
    }
    out
}

/// The most changes made together in one trial.
pub const MAX_CHANGES: usize = 4;

/// The combination of `n` changes among `trials` that left the fewest kg not passing
/// (the earlier on a tie), with the closest change of each kind not in it
/// ([`closest_of_each_kind`]), closest first: where no combination of `n` certifies,
/// one more change on the one that came nearest.
fn extended(trials: &[Trial], base_kg: f64, n: usize) -> Vec<Vec<Change>> {
    let Some(pair) = trials
        .iter()
        .filter(|t| t.refused.is_none() && t.changes.len() == n)
        .min_by(|a, b| a.kg_not_passing.total_cmp(&b.kg_not_passing))
    else {
        return Vec::new();
    };
    let mut third = closest_of_each_kind(trials, base_kg);
    third.retain(|t| pair.changes.iter().all(|c| c.kind != t.changes[0].kind));
    // Stable: equal kg keep the data's order.
    third.sort_by(|a, b| a.kg_not_passing.total_cmp(&b.kg_not_passing));
    third
        .into_iter()
        .map(|t| {
            let mut v = pair.changes.clone();
            v.push(t.changes[0]);
            v
        })
        .collect()
}

/// The "what it would take" table: for each row of `not_passing` and each kind of
/// `kinds` (the data's order), the smallest change of the kind among the single-change
/// `trials` that freed the row (a grid kind's values and a bisection's probes are the
/// sizes tried: the smallest that would free it lies at or below the one named), or the
/// kind's largest tried ([`KindReach::largest`]) when none did.
fn table(not_passing: &[Unpassed], trials: &[Trial], kinds: &[KindReach]) -> Vec<RowTake> {
    not_passing
        .iter()
        .enumerate()
        .map(|(i, u)| RowTake {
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
                    Take {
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

/// For the trials of single changes: the closest trial of each kind (fewest kg left
/// not passing; the earlier tried on a tie) among the kinds that freed some load alone
/// (`base_kg` is what the data as they are leave), in the data's order.
fn closest_of_each_kind(trials: &[Trial], base_kg: f64) -> Vec<&Trial> {
    let mut best: Vec<&Trial> = Vec::new();
    for (t, kind) in trials
        .iter()
        .filter(|t| t.refused.is_none())
        .filter_map(|t| Some((t, t.single()?.kind)))
    {
        match best.iter_mut().find(|b| b.alone_of(kind)) {
            Some(b) if t.kg_not_passing < b.kg_not_passing => *b = t,
            Some(_) => {}
            None => best.push(t),
        }
    }
    best.retain(|t| t.kg_not_passing < base_kg - 1e-9);
    best
}

/// For the trials of single changes: the closest change of each kind that freed some
/// load alone ([`closest_of_each_kind`]), paired two kinds at a time, the closest pairs
/// first (fewest kg left by the two alone, summed). A kind that freed nothing alone is
/// not paired: on the embedded data every such pair left what its other change left.
fn closest_pairs(trials: &[Trial], base_kg: f64) -> Vec<Vec<Change>> {
    let best = closest_of_each_kind(trials, base_kg);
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
fn changed_files(
    changes: &[Change],
    files: &DataFiles,
    data: &Dataset,
) -> Result<DataFiles, ChangeError> {
    changes
        .iter()
        .try_fold(files.clone(), |f, change| change.apply(&f, data))
}

/// The data set of `files` and its tables solved from `min_mass_kg`, or why the data
/// layer or the solver refuses them.
fn read_solved(files: &DataFiles, min_mass_kg: f64) -> Result<(Dataset, Tables), ChangeError> {
    let data = Dataset::from_files(files)?;
    let tables = solve(&data.catalogue, min_mass_kg)?;
    Ok((data, tables))
}

/// The chart's field settings `held` with the marks a change added to the ranges of
/// the design space (`before` → `after`): a trial holds the rows to the chart's
/// settings, so a range extended for them must offer its new marks too, or the trial
/// would try nothing new. The trial's rows may then use a new mark besides the chart's
/// settings; whether the whole chart keeps its budget of distinct values with it is
/// for the suggestion's chart, designed anew, to say.
fn with_added_marks(held: &Held, before: &Dataset, after: &Dataset) -> Held {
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
    Held {
        probe_lengths_m: add(
            &held.probe_lengths_m,
            &b.probe_length_m.values,
            &a.probe_length_m.values,
        ),
        delays_s: add(&held.delays_s, &b.delay_s.values, &a.delay_s.values),
    }
}

/// What every trial designs: the loads not passing, under a trial's plan, the chart's
/// budget and field settings.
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
        seed: plan.seed,
        rows: 0,
        passed: 0,
        kg_not_passing: ranges.iter().map(|(a, b)| b - a).sum(),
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
    trial.kg_not_passing = rows
        .iter()
        .filter(|r| r.result.verdict != Verdict::Pass)
        .map(|r| r.result.row.to_kg - r.result.row.from_kg)
        .sum();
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
    plan: &Plan,
    budget: Budget,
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
        assert_eq!(change.kind.class().words(), "catalogue addition");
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

    /// An outcome of a toy trial: certifies at `kg_left` 0.
    fn toy(kg_left: f64) -> Outcome {
        Outcome {
            certifies: kg_left <= 0.0,
            kg_left,
        }
    }

    #[test]
    fn a_grid_kind_refines_towards_no_change_below_its_first_certifying_value() {
        // A toy added size that certifies from 9.3 kN up: the grid 4, 8, 12 stops at
        // 12; three halvings of (8, 12) probe 10 (certifies), 9 (does not), 9.5
        // (certifies), and name 9.5, the smallest probed that certified: within half a
        // step (0.5 kN) above the true 9.3, never below it.
        let f = |x: f64| toy(if x >= 9.3 { 0.0 } else { 100.0 });
        let tried: Vec<(f64, Outcome)> = [4.0, 8.0, 12.0].iter().map(|&x| (x, f(x))).collect();
        let mut seen = Vec::new();
        let r = refine_grid(&tried, None, 100.0, 3, 0.1, |x| {
            seen.push(x);
            f(x)
        });
        assert_eq!(seen, [10.0, 9.0, 9.5]);
        assert_eq!(r.certifying, Some(9.5));
        // A factor refines towards 1 (no change): 1.3 certifies, 1.2 did not; a toy
        // certifying from 1.26 is found at 1.275 after two halvings.
        let g = |x: f64| toy(if x >= 1.26 { 0.0 } else { 50.0 });
        let tried: Vec<(f64, Outcome)> = [1.1, 0.9, 1.2, 0.8, 1.3]
            .iter()
            .map(|&x| (x, g(x)))
            .collect();
        let r = refine_grid(&tried, Some(1.0), 50.0, 2, 0.005, g);
        let probed: Vec<f64> = r.probes.iter().map(|p| p.0).collect();
        assert_eq!(probed, [1.25, 1.275]);
        assert_eq!(r.certifying, Some(1.275));
        // The first grid value certifies and no smaller size was tried: nothing to refine.
        let r = refine_grid(&[(5.0, toy(0.0))], None, 100.0, 3, 0.1, |_| unreachable!());
        assert_eq!(r.certifying, Some(5.0));
        assert!(r.probes.is_empty());
    }

    #[test]
    fn where_no_grid_value_certifies_the_refinement_searches_about_the_closest() {
        // kg left falls to 0 at 0.62 (certifies within ±0.02), grid 0.25 apart.
        let f = |x: f64| {
            toy(if (x - 0.62f64).abs() <= 0.02 {
                0.0
            } else {
                300.0 * (x - 0.62f64).abs()
            })
        };
        let grid = [0.75, 1.25, 0.5, 1.5, 0.25, 1.75, 0.0, 2.0];
        let tried: Vec<(f64, Outcome)> = grid.iter().map(|&x| (x, f(x))).collect();
        assert!(tried.iter().all(|(_, o)| !o.certifies));
        let r = refine_grid(&tried, Some(1.0), 300.0, 4, 0.005, f);
        // Closest 0.5 (36 kg) and 0.75 (39 kg): probes 0.625 (certifies) first? The
        // closest is 0.5 with brackets 0.25 and 0.75, equal sides: the lower half first
        // (0.375, worse), then the upper (0.625, certifies) — and it stops there.
        let probed: Vec<f64> = r.probes.iter().map(|p| p.0).collect();
        assert_eq!(probed, [0.375, 0.625]);
        assert_eq!(r.certifying, Some(0.625));
        // Where no value of the grid freed anything, nothing is probed.
        let flat: Vec<(f64, Outcome)> = grid.iter().map(|&x| (x, toy(300.0))).collect();
        let r = refine_grid(&flat, Some(1.0), 300.0, 4, 0.005, |_| unreachable!());
        assert!(r.probes.is_empty() && r.certifying.is_none());
        // Never beyond the grid's ends: the closest at the top end halves downward only.
        let up = |x: f64| toy(400.0 - 10.0 * x);
        let tried: Vec<(f64, Outcome)> = [5.0, 10.0, 15.0].iter().map(|&x| (x, up(x))).collect();
        let r = refine_grid(&tried, None, 400.0, 3, 0.1, up);
        assert!(r.probes.iter().all(|p| p.0 > 10.0 && p.0 < 15.0), "{r:?}");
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
            seed: 0,
            rows: 2,
            passed: 1,
            kg_not_passing: kg,
            freed: vec![true, false],
            cases: 0,
        }
    }

    #[test]
    fn pairs_and_triples_join_the_closest_change_of_each_kind_closest_first() {
        use ChangeKind::*;
        let trials = [
            trial(AddPrimaryMotor, 5.0, 40.0, false),
            trial(AddPrimaryMotor, 10.0, 0.0, true),
            trial(AddPrimaryMotor, 15.0, 30.0, false),
            trial(PrimaryBurnTime, 0.95, 50.0, false),
            trial(PrimaryBurnTime, 1.05, 50.0, false),
            trial(SustainerBurnTime, 1.1, 10.0, false),
            // Frees nothing alone (60 kg not passing as the data are): never paired.
            trial(ThrustTolerance, 0.5, 60.0, false),
        ];
        let pairs = closest_pairs(&trials, 60.0);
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
        // No pair tried yet: no triple.
        assert!(extended(&trials, 60.0, 2).is_empty());
        // The pair that came nearest (0.95 with 1.1: 5 kg) takes the closest of each
        // other kind that freed something: 15 kN.
        let mut with_pairs = trials.to_vec();
        for (p, kg) in pairs.iter().zip([8.0, 5.0, 20.0]) {
            with_pairs.push(Trial {
                changes: p.clone(),
                words: words(p),
                kg_not_passing: kg,
                ..trial(AddPrimaryMotor, 0.0, kg, false)
            });
        }
        let triples = extended(&with_pairs, 60.0, 2);
        let values: Vec<Vec<f64>> = triples
            .iter()
            .map(|p| p.iter().map(|c| c.value).collect())
            .collect();
        assert_eq!(values, [vec![0.95, 1.1, 15.0]]);
        assert_eq!(
            words(&triples[0]),
            "primary burn time × 0.95, sustainer burn time × 1.1 and add a 15 kN primary motor"
        );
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
    fn bisection_finds_the_certifying_size_of_a_toy_row_to_its_resolution() {
        // A toy row certified by any change of at least 0.3: from 1 the bisection
        // probes 0.5, 0.25, 0.375, 0.3125, 0.2813, 0.2969 — six halvings leave the
        // size within 1/64 above 0.3, never below it.
        let mut seen = Vec::new();
        let b = bisect(1.0, 6, |x| {
            seen.push(x);
            x >= 0.3
        });
        let smallest = b.smallest.expect("certifies at 1");
        assert!((0.3..=0.3 + 1.0 / 64.0 + 1e-4).contains(&smallest), "{b:?}");
        assert!(
            b.below < 0.3 && smallest - b.below <= 1.0 / 64.0 + 1e-4,
            "{b:?}"
        );
        assert_eq!(seen.first(), Some(&1.0), "the largest size first");
        assert_eq!(seen.len(), 7);
        assert_eq!(b.probes.len(), 7);
        for &(x, ok) in &b.probes {
            assert_eq!(ok, x >= 0.3, "{x}");
        }
        // Where the largest size does not certify, nothing smaller is tried.
        let none = bisect(0.2, 6, |x| x >= 0.3);
        assert_eq!(none.smallest, None);
        assert_eq!(none.probes, [(0.2, false)]);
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
        let held = Held {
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
    fn a_json_edit_writes_over_the_value_alone_or_makes_a_missing_key() {
        let mut files = DataFiles::embedded();
        let text = "\u{feff}{\n  \"temperature_model\": { \"thrust_per_k\": 0.00198, \"burn_time_per_k\": -0.0013 },\n  \"variables\": {}\n}\n";
        files.set(VARIABLES_FILE, text.as_bytes().to_vec());
        let once = set_json(
            &files,
            VARIABLES_FILE,
            &[("temperature_model.thrust_per_k", 0.003.into())],
        )
        .expect("edits");
        // The byte-order mark dropped (as the data layer reads it), one number replaced.
        assert_eq!(
            once.get(VARIABLES_FILE)
                .map(|b| String::from_utf8_lossy(b).into_owned()),
            Some(
                text.trim_start_matches('\u{feff}')
                    .replace("0.00198", "0.003")
            )
        );
        // A key the file does not have is made, and the file written back whole.
        let made = set_json(
            &files,
            VARIABLES_FILE,
            &[("design.min_row_kg", 20.0.into())],
        )
        .expect("edits");
        let v: serde_json::Value =
            serde_json::from_slice(made.get(VARIABLES_FILE).unwrap_or_default()).expect("json");
        assert_eq!(v["design"]["min_row_kg"], 20.0);
        assert_eq!(v["temperature_model"]["burn_time_per_k"], -0.0013);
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

    #[test]
    fn a_range_bisection_is_on_whole_marks() {
        // A toy row certified by 3 marks or more: from 8, probes 4, 2, 3 find it.
        let b = bisect_on(8.0, 3, 1.0, |x| x >= 3.0);
        assert_eq!(
            b.probes,
            [(8.0, true), (4.0, true), (2.0, false), (3.0, true)]
        );
        assert_eq!(b.smallest, Some(3.0));
        assert_eq!(b.below, 2.0);
        // No halving is tried once the interval is one mark wide.
        let one = bisect_on(1.0, 5, 1.0, |x| x >= 1.0);
        assert_eq!(one.probes, [(1.0, true)]);
        assert_eq!(one.smallest, Some(1.0));
    }
}
