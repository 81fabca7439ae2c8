//! The design space: the `design` section of `system.json` — which settings of a rig
//! the design may change from row to row, over which values, how narrow a row may get,
//! and what it minimises, in order.
//!
//! ```json
//! "design": {
//!   "probe_length_m": { "from": 2.6, "to": 4.4, "step": 0.1, "distinct": 2 },
//!   "delay_s": { "values": [0.05, 0.1, 0.15, 0.2], "distinct": 1 },
//!   "primary": { "ratio_within_g": 1.5 },
//!   "sustainer": { "ratio_within_g": 0.15 },
//!   "parachutes": { "any_in_band": true },
//!   "min_row_kg": 10,
//!   "objective": ["rows", "motors", "settings", "exceedance"]
//! }
//! ```
//!
//! The section is read as a JSON value and checked here, key by key, so every refusal
//! names its key path (`design.delay_s.step`) and what is accepted; the catalogue
//! loader turns the path into the line of `system.json`. Without a `design` section the
//! embedded data's section applies. The system's own probe length and delay always
//! belong to the space (the solver's rig is always a candidate), whatever the grid.

use serde::Serialize;
use serde_json::{Map, Value};

/// The embedded `system.json`, whose `design` section is the default.
const EMBEDDED_SYSTEM: &str = include_str!("../../data/system.json");

/// Most values one setting may take (a grid finer than this is refused as too fine).
pub(crate) const MAX_SETTING_VALUES: usize = 1_000;

/// A refused value of the `design` section: its key path and what is accepted.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct SpaceError {
    /// Key path, e.g. `design.probe_length_m.step`.
    pub path: String,
    /// What is wrong and what is accepted.
    pub message: String,
}

/// The values the design may give one continuous setting (probe length or delay):
/// the field set a rigger can set (the probe's marks, the fuze's delays), and how many
/// distinct values of it the whole chart may use.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettingSpace {
    /// The values a rigger can set, ascending.
    pub values: Vec<f64>,
    /// At most this many distinct values in the chart (`None`: each row its own).
    pub distinct: Option<usize>,
}

impl SettingSpace {
    /// The values with `system` (the system's own setting: the one it is issued with,
    /// so a rigger can set it) added, ascending, no two within 1e-9 of each other.
    pub fn with(&self, system: f64) -> Vec<f64> {
        let mut v = self.values.clone();
        v.push(system);
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9);
        v
    }
}

/// Which levels of a pack the design may choose for a row.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LevelSpace {
    /// A level is allowed for a row when its thrust/mass ratio at both ends of the row
    /// lies within this many G of the pack's target; the solver's level is always
    /// allowed, so 0 keeps it.
    pub ratio_within_g: f64,
    /// Where no rig of the level table passes a row, the design may also try every
    /// pack the motors make (any sum the pack rules allow) within the same window,
    /// before it splits the row.
    pub any_pack: bool,
}

/// What the design minimises, in the order of [`DesignSpace::objective`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Objective {
    /// The number of rows of the chart.
    Rows,
    /// The motors in the packs, summed over the rows.
    Motors,
    /// The number of distinct probe lengths and delays in the chart.
    Settings,
    /// The worst exceedance of a criterion over rows and temperatures.
    Exceedance,
}

impl Objective {
    const ALL: [(&'static str, Objective); 4] = [
        ("rows", Objective::Rows),
        ("motors", Objective::Motors),
        ("settings", Objective::Settings),
        ("exceedance", Objective::Exceedance),
    ];

    /// Its name in `system.json`.
    pub fn name(self) -> &'static str {
        Objective::ALL
            .iter()
            .find(|(_, o)| *o == self)
            .map_or("rows", |(n, _)| n)
    }
}

/// A kind of change `design --suggest` may try where rows cannot pass: a relaxation
/// of the design space, an addition to the catalogue, or a property of its motors.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeKind {
    /// The primary window widened by the size given (G).
    PrimaryWindow,
    /// The sustainer window widened by the size given (G).
    SustainerWindow,
    /// The probe-length range extended by the number of marks given, each way.
    ProbeRange,
    /// The delay range extended by the number of marks given, each way.
    DelayRange,
    /// `design.min_row_kg` lowered by the share given (never below the scale's floor).
    NarrowestRow,
    /// One more primary motor size, of the thrust given (kN).
    AddPrimaryMotor,
    /// One more sustainer motor size, of the thrust given (kN).
    AddSustainerMotor,
    /// One more canopy size, of the diameter given (m).
    AddCanopy,
    /// Every motor's thrust tolerance (σ) cut by the share given.
    ThrustTolerance,
    /// The thrust-temperature coefficient times the factor given (above 1: a thrust
    /// that rises faster with temperature; 0: none).
    ThrustTemperature,
    /// The burn-time-temperature coefficient times the factor given.
    BurnTimeTemperature,
    /// Every primary motor's burn time times the factor given.
    PrimaryBurnTime,
    /// Every sustainer motor's burn time times the factor given.
    SustainerBurnTime,
}

/// What a change asks of its maker, in the order `design --suggest` ranks them:
/// hardware (a motor or canopy size added to the catalogue: something a maker builds
/// and the chart can use at once), the design space (the chart's own limits, no new
/// hardware), then a specification (a property of the motors or their propellant that
/// would have to be specified and met).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ChangeClass {
    /// A motor or canopy size added to the catalogue.
    Hardware,
    /// A bound of the design space (`system.json`'s `design`).
    DesignSpace,
    /// A property of the catalogue's motors or propellant: a tolerance, a temperature
    /// coefficient, a burn time.
    Specification,
}

impl ChangeClass {
    /// In words: "hardware", "design space", "specification".
    pub fn words(self) -> &'static str {
        match self {
            ChangeClass::Hardware => "hardware",
            ChangeClass::DesignSpace => "design space",
            ChangeClass::Specification => "specification",
        }
    }
}

impl ChangeKind {
    const ALL: [(&'static str, ChangeKind, &'static str); 13] = [
        ("primary_window", ChangeKind::PrimaryWindow, "up_to_g"),
        ("sustainer_window", ChangeKind::SustainerWindow, "up_to_g"),
        ("probe_range", ChangeKind::ProbeRange, "up_to_marks"),
        ("delay_range", ChangeKind::DelayRange, "up_to_marks"),
        ("narrowest_row", ChangeKind::NarrowestRow, "up_to_cut"),
        (
            "add_primary_motor",
            ChangeKind::AddPrimaryMotor,
            "thrust_kn",
        ),
        (
            "add_sustainer_motor",
            ChangeKind::AddSustainerMotor,
            "thrust_kn",
        ),
        ("add_canopy", ChangeKind::AddCanopy, "diameter_m"),
        ("thrust_tolerance", ChangeKind::ThrustTolerance, "up_to_cut"),
        (
            "thrust_temperature",
            ChangeKind::ThrustTemperature,
            "factor",
        ),
        (
            "burn_time_temperature",
            ChangeKind::BurnTimeTemperature,
            "factor",
        ),
        ("primary_burn_time", ChangeKind::PrimaryBurnTime, "factor"),
        (
            "sustainer_burn_time",
            ChangeKind::SustainerBurnTime,
            "factor",
        ),
    ];

    /// Its name in `system.json`.
    pub fn name(self) -> &'static str {
        ChangeKind::ALL
            .iter()
            .find(|(_, k, _)| *k == self)
            .map_or("", |(n, _, _)| n)
    }

    /// The key of its values: `thrust_kn`, `diameter_m` or `factor` (a grid), `up_to_g`,
    /// `up_to_marks` or `up_to_cut` (the largest size of a bisection).
    pub(crate) fn value_key(self) -> &'static str {
        ChangeKind::ALL
            .iter()
            .find(|(_, k, _)| *k == self)
            .map_or("", |(_, _, v)| v)
    }

    /// A short heading for a table column.
    pub fn heading(self) -> &'static str {
        match self {
            ChangeKind::PrimaryWindow => "primary window",
            ChangeKind::SustainerWindow => "sustainer window",
            ChangeKind::ProbeRange => "probe range",
            ChangeKind::DelayRange => "delay range",
            ChangeKind::NarrowestRow => "narrowest row",
            ChangeKind::AddPrimaryMotor => "add primary",
            ChangeKind::AddSustainerMotor => "add sustainer",
            ChangeKind::AddCanopy => "add canopy",
            ChangeKind::ThrustTolerance => "thrust tol.",
            ChangeKind::ThrustTemperature => "thrust/K",
            ChangeKind::BurnTimeTemperature => "burn/K",
            ChangeKind::PrimaryBurnTime => "primary burn",
            ChangeKind::SustainerBurnTime => "sustainer burn",
        }
    }

    /// Whether its values are factors (1 is no change).
    pub fn is_factor(self) -> bool {
        self.value_key() == "factor"
    }

    /// Whether its size is found by bisection (`up_to_…`) rather than tried on a grid.
    pub fn bisected(self) -> bool {
        self.value_key().starts_with("up_to")
    }

    /// The grid every size the search makes up lies on (a bisection's probes below
    /// the data's largest size, a grid kind's probes between the data's values): the
    /// precision a maker could specify it to — 0.5 kN for an added motor's thrust,
    /// 0.1 m for a canopy's diameter, 0.02 (2 %) for a factor or a cut, whole marks for
    /// a range, 1e-4 G for a window (sizes print with at most 4 decimals). The data's
    /// own values are tried as written.
    pub fn resolution(self) -> f64 {
        match self.value_key() {
            "up_to_marks" => 1.0,
            "thrust_kn" => 0.5,
            "diameter_m" => 0.1,
            "factor" | "up_to_cut" => 0.02,
            _ => 1e-4,
        }
    }

    /// The value that is no change: 1 for a factor, 0 for every other size (an added
    /// size's "no change" is no size). A size the search makes up is rounded away from
    /// it, to the larger change ([`ChangeKind::resolution`]).
    pub fn no_change(self) -> f64 {
        if self.is_factor() {
            1.0
        } else {
            0.0
        }
    }

    /// What it edits.
    pub fn class(self) -> ChangeClass {
        match self {
            ChangeKind::PrimaryWindow
            | ChangeKind::SustainerWindow
            | ChangeKind::ProbeRange
            | ChangeKind::DelayRange
            | ChangeKind::NarrowestRow => ChangeClass::DesignSpace,
            ChangeKind::AddPrimaryMotor | ChangeKind::AddSustainerMotor | ChangeKind::AddCanopy => {
                ChangeClass::Hardware
            }
            _ => ChangeClass::Specification,
        }
    }
}

/// Probes of a bisection after its largest size, when the data do not say.
pub const DEFAULT_PROBES: usize = 4;

/// Probes between a grid kind's grid points, when the data do not say.
pub const DEFAULT_REFINE: usize = 3;

/// One entry of `design.suggest`: a kind of change and the values it may take, in the
/// order they are tried — the smallest change first (an added motor's thrust or a
/// canopy's diameter ascending; a factor nearest 1 first, the smaller of two as near),
/// with how many probes refine between the grid points — or, for a bisected kind, the
/// largest size it may take and how many probes halve the interval below it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SuggestStep {
    /// The kind of change.
    pub change: ChangeKind,
    /// Thrusts (kN) or factors, in trial order (empty for a bisected kind).
    pub values: Vec<f64>,
    /// A bisected kind's largest size (G of window, marks of a range, or the share
    /// cut: 0.5 halves).
    pub up_to: Option<f64>,
    /// A bisected kind's probes after its largest size.
    pub probes: usize,
    /// A grid kind's probes between its grid points (0 for a bisected kind).
    pub refine: usize,
}

/// The checked design space.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignSpace {
    /// Probe lengths, m.
    pub probe_length_m: SettingSpace,
    /// Delays from primary burnout to sustainer ignition, s.
    pub delay_s: SettingSpace,
    /// Primary levels.
    pub primary: LevelSpace,
    /// Sustainer levels.
    pub sustainer: LevelSpace,
    /// Any cluster whose descent velocity is in the band over the row (`true`), or
    /// only the solver's cluster.
    pub any_cluster_in_band: bool,
    /// The narrowest row a split may make, kg.
    pub min_row_kg: f64,
    /// What to minimise, in order; `rows` first.
    pub objective: Vec<Objective>,
    /// The catalogue changes `design --suggest` tries, in the data's order.
    pub suggest: Vec<SuggestStep>,
}

impl DesignSpace {
    /// The design space of the embedded data.
    ///
    /// # Errors
    /// Only if the embedded data were broken (a test guards against it).
    pub fn embedded(mass_range_kg: f64) -> Result<DesignSpace, SpaceError> {
        let root: Value = serde_json::from_str(EMBEDDED_SYSTEM).map_err(|e| SpaceError {
            path: "design".into(),
            message: format!("the embedded system.json does not parse: {e}"),
        })?;
        let section = root.get("design").ok_or_else(|| SpaceError {
            path: "design".into(),
            message: "the embedded system.json has no design section".into(),
        })?;
        DesignSpace::check(section, mass_range_kg)
    }

    /// The space of a `design` section, or the embedded one when there is none.
    /// `mass_range_kg` is the width of the system's mass range.
    ///
    /// # Errors
    /// [`SpaceError`] naming the first refused key and what it accepts.
    pub(crate) fn from_section(
        section: Option<&Value>,
        mass_range_kg: f64,
    ) -> Result<DesignSpace, SpaceError> {
        match section {
            Some(v) => DesignSpace::check(v, mass_range_kg),
            None => DesignSpace::embedded(mass_range_kg),
        }
    }

    fn check(v: &Value, mass_range_kg: f64) -> Result<DesignSpace, SpaceError> {
        const KEYS: [&str; 8] = [
            "probe_length_m",
            "delay_s",
            "primary",
            "sustainer",
            "parachutes",
            "min_row_kg",
            "objective",
            "suggest",
        ];
        let d = object(v, "design", &KEYS)?;
        let probe_length_m = setting(
            required(d, "design", "probe_length_m")?,
            "design.probe_length_m",
            (0.0, 20.0),
            "m",
        )?;
        let delay_s = setting(
            required(d, "design", "delay_s")?,
            "design.delay_s",
            (0.0, 10.0),
            "s",
        )?;
        let primary = level(required(d, "design", "primary")?, "design.primary")?;
        let sustainer = level(required(d, "design", "sustainer")?, "design.sustainer")?;
        let chutes = object(
            required(d, "design", "parachutes")?,
            "design.parachutes",
            &["any_in_band"],
        )?;
        let any_cluster_in_band = boolean(
            required(chutes, "design.parachutes", "any_in_band")?,
            "design.parachutes.any_in_band",
        )?;
        let path = "design.min_row_kg";
        let min_row_kg = number(required(d, "design", "min_row_kg")?, path)?;
        if !(min_row_kg > 0.0 && min_row_kg < mass_range_kg) {
            return Err(err(
                path,
                format!("{min_row_kg} must be a positive mass below the chart's range of {mass_range_kg} kg"),
            ));
        }
        let objective = objective(required(d, "design", "objective")?)?;
        let suggest = match d.get("suggest") {
            Some(v) => suggest(v)?,
            None => DesignSpace::embedded(mass_range_kg)?.suggest,
        };
        Ok(DesignSpace {
            probe_length_m,
            delay_s,
            primary,
            sustainer,
            any_cluster_in_band,
            min_row_kg,
            objective,
            suggest,
        })
    }
}

fn err(path: &str, message: impl Into<String>) -> SpaceError {
    SpaceError {
        path: path.to_string(),
        message: message.into(),
    }
}

fn kind(v: &Value) -> &'static str {
    match v {
        Value::Null => "null",
        Value::Bool(_) => "a boolean",
        Value::Number(_) => "a number",
        Value::String(_) => "a string",
        Value::Array(_) => "a list",
        Value::Object(_) => "an object",
    }
}

/// `v` as an object whose keys are all among `keys`.
fn object<'a>(
    v: &'a Value,
    path: &str,
    keys: &[&str],
) -> Result<&'a Map<String, Value>, SpaceError> {
    let m = v.as_object().ok_or_else(|| {
        err(
            path,
            format!(
                "{} given; an object with {} is accepted",
                kind(v),
                keys.join(", ")
            ),
        )
    })?;
    if let Some(k) = m.keys().find(|k| !keys.contains(&k.as_str())) {
        return Err(err(
            &format!("{path}.{k}"),
            format!("unknown key; one of {} is accepted", keys.join(", ")),
        ));
    }
    Ok(m)
}

fn required<'a>(m: &'a Map<String, Value>, path: &str, key: &str) -> Result<&'a Value, SpaceError> {
    m.get(key)
        .ok_or_else(|| err(&format!("{path}.{key}"), "missing"))
}

fn number(v: &Value, path: &str) -> Result<f64, SpaceError> {
    v.as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| err(path, format!("{} given; a number is accepted", kind(v))))
}

fn boolean(v: &Value, path: &str) -> Result<bool, SpaceError> {
    v.as_bool().ok_or_else(|| {
        err(
            path,
            format!("{} given; true or false is accepted", kind(v)),
        )
    })
}

/// A setting: `{from, to, step}` or `{values}`, and an optional budget — `distinct`
/// (at most that many values in the chart) or the older `per_row` (`false` is
/// `distinct: 1`) — every value within `[lo, hi]` (`unit` for messages); a probe
/// length must be positive.
fn setting(
    v: &Value,
    path: &str,
    (lo, hi): (f64, f64),
    unit: &str,
) -> Result<SettingSpace, SpaceError> {
    let m = object(
        v,
        path,
        &["from", "to", "step", "values", "distinct", "per_row"],
    )?;
    let values = grid(m, path, (lo, hi), lo == 0.0 && unit == "m", unit)?;
    let per_row = match m.get("per_row") {
        Some(p) => Some(boolean(p, &format!("{path}.per_row"))?),
        None => None,
    };
    let distinct = match m.get("distinct") {
        Some(d) => {
            let here = format!("{path}.distinct");
            let n = d
                .as_u64()
                .filter(|&n| n >= 1 && n as usize <= values.len())
                .ok_or_else(|| {
                    err(
                        &here,
                        format!(
                            "{d} given; a whole number from 1 to the {} values of the set is accepted",
                            values.len()
                        ),
                    )
                })?;
            if per_row == Some(false) && n != 1 {
                return Err(err(
                    &here,
                    format!("{n} distinct values contradict per_row false (one value for the chart); give one of the two"),
                ));
            }
            Some(n as usize)
        }
        None => (per_row == Some(false)).then_some(1),
    };
    Ok(SettingSpace { values, distinct })
}

/// The values of `{from, to, step}` or `{values}` in `m`, each within `[lo, hi]` (or
/// `(lo, hi]` when `positive`), ascending.
fn grid(
    m: &Map<String, Value>,
    path: &str,
    (lo, hi): (f64, f64),
    positive: bool,
    unit: &str,
) -> Result<Vec<f64>, SpaceError> {
    let accepted = |x: f64| x.is_finite() && (if positive { x > lo } else { x >= lo }) && x <= hi;
    let interval = if positive {
        format!("({lo}, {hi}] {unit}")
    } else {
        format!("[{lo}, {hi}] {unit}")
    };
    let grid = ["from", "to", "step"].map(|k| m.get(k));
    let values = match (m.get("values"), grid) {
        (Some(list), [None, None, None]) => {
            let here = format!("{path}.values");
            let items = list.as_array().ok_or_else(|| {
                err(
                    &here,
                    format!("{} given; a list of numbers is accepted", kind(list)),
                )
            })?;
            if items.is_empty() || items.len() > MAX_SETTING_VALUES {
                return Err(err(
                    &here,
                    format!(
                        "{} values; 1 to {MAX_SETTING_VALUES} are accepted",
                        items.len()
                    ),
                ));
            }
            let mut values: Vec<f64> = Vec::with_capacity(items.len());
            for (i, item) in items.iter().enumerate() {
                let p = format!("{here}[{i}]");
                let x = number(item, &p)?;
                if !accepted(x) {
                    return Err(err(&p, format!("{x} is outside {interval}")));
                }
                if values.last().is_some_and(|&prev| prev >= x) {
                    return Err(err(
                        &p,
                        format!("{x} must exceed the value before it (ascending)"),
                    ));
                }
                values.push(x);
            }
            values
        }
        (None, [Some(from), Some(to), Some(step)]) => {
            let from_v = number(from, &format!("{path}.from"))?;
            let to_v = number(to, &format!("{path}.to"))?;
            let step_v = number(step, &format!("{path}.step"))?;
            if !accepted(from_v) {
                return Err(err(
                    &format!("{path}.from"),
                    format!("{from_v} is outside {interval}"),
                ));
            }
            if !(accepted(to_v) && to_v >= from_v) {
                return Err(err(
                    &format!("{path}.to"),
                    format!("{to_v} must be within {interval} and at least from ({from_v})"),
                ));
            }
            let count = ((to_v - from_v) / step_v + 1e-9).floor() + 1.0;
            if !(step_v > 0.0 && count <= MAX_SETTING_VALUES as f64) {
                return Err(err(
                    &format!("{path}.step"),
                    format!(
                        "{step_v} must be positive and make at most {MAX_SETTING_VALUES} values from {from_v} to {to_v}"
                    ),
                ));
            }
            // Values on the grid, rounded to 1e-9 so that 2.6 + 41 × 0.02 is 3.42.
            (0..count as usize)
                .map(|i| ((from_v + i as f64 * step_v) * 1e9).round() / 1e9)
                .collect()
        }
        _ => {
            return Err(err(
                path,
                "give either from, to and step, or values (a list), not both or a part",
            ))
        }
    };
    Ok(values)
}

fn level(v: &Value, path: &str) -> Result<LevelSpace, SpaceError> {
    let m = object(v, path, &["ratio_within_g", "any_pack"])?;
    let here = format!("{path}.ratio_within_g");
    let d = number(required(m, path, "ratio_within_g")?, &here)?;
    if !(0.0..=10.0).contains(&d) {
        return Err(err(
            &here,
            format!("{d} is outside [0, 10] G (0 keeps the solver's level)"),
        ));
    }
    let any_pack = match m.get("any_pack") {
        Some(b) => boolean(b, &format!("{path}.any_pack"))?,
        None => false,
    };
    Ok(LevelSpace {
        ratio_within_g: d,
        any_pack,
    })
}

/// The keys an entry of `design.suggest` may have: `change`, then the values' keys.
const SUGGEST_KEYS: [&str; 9] = [
    "change",
    "thrust_kn",
    "diameter_m",
    "factor",
    "up_to_g",
    "up_to_marks",
    "up_to_cut",
    "probes",
    "refine",
];

/// A count of probes at `key` of the entry `m` (at `here`): a whole number from 0 to
/// 12, `default` where absent.
fn probe_count(
    m: &Map<String, Value>,
    here: &str,
    key: &str,
    default: usize,
) -> Result<usize, SpaceError> {
    let Some(p) = m.get(key) else {
        return Ok(default);
    };
    let path = format!("{here}.{key}");
    let n = number(p, &path)?;
    if !(n.fract() == 0.0 && (0.0..=12.0).contains(&n)) {
        return Err(err(
            &path,
            format!("{n} is not accepted; a whole number from 0 to 12 is"),
        ));
    }
    Ok(n as usize)
}

/// `design.suggest`: a list of `{"change": KIND, "thrust_kn" | "diameter_m" | "factor":
/// grid, "refine": n}` or
/// `{"change": KIND, "up_to_g" | "up_to_marks" | "up_to_cut": size, "probes": n}`.
fn suggest(v: &Value) -> Result<Vec<SuggestStep>, SpaceError> {
    let path = "design.suggest";
    let names: Vec<&str> = ChangeKind::ALL.iter().map(|(n, _, _)| *n).collect();
    let items = v.as_array().ok_or_else(|| {
        err(
            path,
            format!("{} given; a list of catalogue changes is accepted", kind(v)),
        )
    })?;
    let mut out: Vec<SuggestStep> = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let here = format!("{path}[{i}]");
        let m = object(item, &here, &SUGGEST_KEYS)?;
        let name = required(m, &here, "change")?;
        let change = ChangeKind::ALL
            .iter()
            .find(|(n, _, _)| Some(*n) == name.as_str())
            .map(|(_, k, _)| *k)
            .ok_or_else(|| {
                err(
                    &format!("{here}.change"),
                    format!("{name} is not accepted; one of {} is", names.join(", ")),
                )
            })?;
        if out.iter().any(|s| s.change == change) {
            return Err(err(
                &format!("{here}.change"),
                format!("{} is listed twice", change.name()),
            ));
        }
        let key = change.value_key();
        if let Some(other) = SUGGEST_KEYS[1..].iter().copied().find(|k| {
            *k != key
                && m.contains_key(*k)
                && !(*k == "probes" && change.bisected())
                && (*k != "refine" || change.bisected())
        }) {
            return Err(err(
                &format!("{here}.{other}"),
                format!("{} takes {key}, not {other}", change.name()),
            ));
        }
        let vpath = format!("{here}.{key}");
        if change.bisected() {
            let x = number(required(m, &here, key)?, &vpath)?;
            if change == ChangeKind::NarrowestRow {
                // A cut of 1 would leave no floor of the data's own (the scale's
                // floor holds whatever the cut).
                if !(x > 0.0 && x < 1.0) {
                    return Err(err(
                        &vpath,
                        format!("{x} is outside (0, 1): the narrowest row stays positive"),
                    ));
                }
            } else if key == "up_to_marks" {
                if !(x.fract() == 0.0 && (1.0..=100.0).contains(&x)) {
                    return Err(err(
                        &vpath,
                        format!("{x} is not accepted; a whole number of marks from 1 to 100 is"),
                    ));
                }
            } else {
                let (lo, hi) = if key == "up_to_cut" {
                    (0.0, 1.0)
                } else {
                    (0.0, 5.0)
                };
                if !(x > lo && x <= hi) {
                    return Err(err(&vpath, format!("{x} is outside ({lo}, {hi}]")));
                }
            }
            let probes = probe_count(m, &here, "probes", DEFAULT_PROBES)?;
            out.push(SuggestStep {
                change,
                values: Vec::new(),
                up_to: Some(x),
                probes,
                refine: 0,
            });
            continue;
        }
        let g = object(
            required(m, &here, key)?,
            &vpath,
            &["from", "to", "step", "values"],
        )?;
        let mut values = match (key, change) {
            // A temperature coefficient may be removed (× 0) or made steeper.
            ("factor", ChangeKind::ThrustTemperature | ChangeKind::BurnTimeTemperature) => {
                grid(g, &vpath, (0.0, 5.0), false, "")?
            }
            ("factor", _) => grid(g, &vpath, (0.0, 5.0), true, "")?,
            ("diameter_m", _) => grid(g, &vpath, (0.0, 100.0), true, "m")?,
            _ => grid(g, &vpath, (0.0, 100_000.0), true, "kN")?,
        };
        let refine = probe_count(m, &here, "refine", DEFAULT_REFINE)?;
        if key == "factor" {
            // Nearest 1 first; a factor of 1 is no change.
            values.retain(|f| (f - 1.0).abs() > 1e-9);
            let off = |f: &f64| ((f - 1.0).abs() * 1e9).round();
            values.sort_by(|a, b| off(a).total_cmp(&off(b)).then(a.total_cmp(b)));
        }
        out.push(SuggestStep {
            change,
            values,
            up_to: None,
            probes: 0,
            refine,
        });
    }
    Ok(out)
}

fn objective(v: &Value) -> Result<Vec<Objective>, SpaceError> {
    let path = "design.objective";
    let names: Vec<&str> = Objective::ALL.iter().map(|(n, _)| *n).collect();
    let accepted = format!(
        "a list of distinct names among {}, starting with rows (a row is split only when no rig passes it whole)",
        names.join(", ")
    );
    let items = v
        .as_array()
        .ok_or_else(|| err(path, format!("{} given; {accepted}", kind(v))))?;
    let mut out: Vec<Objective> = Vec::with_capacity(items.len());
    for (i, item) in items.iter().enumerate() {
        let p = format!("{path}[{i}]");
        let name = item.as_str().unwrap_or_default();
        let o = Objective::ALL
            .iter()
            .find(|(n, _)| *n == name)
            .map(|(_, o)| *o)
            .ok_or_else(|| err(&p, format!("{item} is not accepted; {accepted}")))?;
        if out.contains(&o) {
            return Err(err(&p, format!("{name} is listed twice; {accepted}")));
        }
        out.push(o);
    }
    if out.first() != Some(&Objective::Rows) {
        return Err(err(path, format!("must start with rows; {accepted}")));
    }
    Ok(out)
}

#[cfg(test)]
mod tests;
