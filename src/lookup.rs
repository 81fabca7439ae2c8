//! The rigger's question: "my load weighs 6,600 lb: what do I rig?"
//!
//! Pure functions: [`parse_weight`] reads a weight as a rigger writes it
//! (`6600 lb`, `6,600 lbs`, `2994 kg`, `6600lb`; units case-insensitive, a unit is
//! required), [`find_row`] finds the rigging row (a weight on a boundary belongs to
//! the heavier row — the field manuals' rule: take the larger equipment) and
//! [`describe`] says the rig in words. [`lookup`] does all three and attaches the
//! chart's range, in kg and lb, to every error. Masses and ranges are stated as the
//! chart states them ([`crate::output::wording`]): the row's pounds are the whole-pound
//! weights it holds.

use std::fmt;

use serde::Serialize;

use crate::chart::held::{HeldChart, HeldRig};
use crate::model::units::{kg_to_lb, lb_to_kg};
use crate::output::table::{Column, Table};
use crate::output::wording::{self, MassRange};
use crate::solver::{row_number, RiggingRow, Tables};

/// The unit a weight was given in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum WeightUnit {
    /// Kilograms.
    Kg,
    /// Pounds (avoirdupois).
    Lb,
}

/// A parsed weight.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Weight {
    /// The number as given.
    pub value: f64,
    /// The unit as given.
    pub unit: WeightUnit,
    /// The weight in kilograms.
    pub kg: f64,
}

/// The mass range a chart covers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChartRange {
    /// Lightest load, kg.
    pub min_kg: f64,
    /// Heaviest load, kg.
    pub max_kg: f64,
}

/// How near, in pounds, a weight typed in pounds is taken as the chart's own boundary:
/// half the 0.1 lb the chart and `lookup` print a boundary's pounds to.
pub const BOUNDARY_LB: f64 = 0.05;

impl ChartRange {
    /// `w`, with a weight typed in pounds that is the chart's lightest or heaviest load
    /// as printed in pounds ("55,115.6 lb" for 25,000 kg) taken as that load, so the
    /// chart's own boundaries survive the round trip through pounds.
    pub fn snap(&self, w: Weight) -> Weight {
        if w.unit != WeightUnit::Lb {
            return w;
        }
        for bound in [self.min_kg, self.max_kg] {
            if (kg_to_lb(bound) - w.value).abs() <= BOUNDARY_LB {
                return Weight { kg: bound, ..w };
            }
        }
        w
    }
}

impl fmt::Display for ChartRange {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", MassRange::chart(self.min_kg, self.max_kg))
    }
}

/// The chart's range.
pub(crate) fn chart_range(t: &Tables) -> ChartRange {
    ChartRange {
        min_kg: t.min_mass_kg,
        max_kg: t.max_mass_kg,
    }
}

/// Why a weight could not be looked up.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum LookupError {
    /// Nothing was given.
    #[error("no weight given (write e.g. `6600 lb` or `2994 kg`)")]
    Empty,
    /// The number part is not a number.
    #[error("{0:?} is not a weight (write e.g. `6600 lb`, `6,600 lb` or `2994 kg`)")]
    NotANumber(String),
    /// The weight is negative.
    #[error("{0:?} is negative: a load weighs more than nothing")]
    Negative(String),
    /// The weight is zero.
    #[error("{0:?} is zero: a load weighs more than nothing")]
    Zero(String),
    /// No unit after the number.
    #[error("{0:?} has no unit: write `kg` or `lb` after the number")]
    MissingUnit(String),
    /// A unit other than kg or lb.
    #[error("unknown unit {0:?}: use `kg` or `lb`")]
    UnknownUnit(String),
    /// The weight is outside the chart.
    #[error("{} ({}) is outside the chart, which covers {range}", wording::kg(*mass_kg), wording::lb(kg_to_lb(*mass_kg)))]
    OutOfChart {
        /// The weight, kg.
        mass_kg: f64,
        /// The chart's range.
        range: ChartRange,
    },
}

/// A [`LookupError`] with the chart's range, as the CLI prints it.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub struct LookupFailure {
    /// What went wrong.
    pub error: LookupError,
    /// The chart's range.
    pub range: ChartRange,
}

impl fmt::Display for LookupFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.error {
            LookupError::OutOfChart { .. } => write!(f, "{}", self.error),
            _ => write!(f, "{}; the chart covers {}", self.error, self.range),
        }
    }
}

/// Parses a weight such as `6600 lb`, `6,600 lbs`, `6600lb` or `2994 kg`.
///
/// Units: `kg`, `kgs`, `kilogram(s)`, `lb`, `lbs`, `pound(s)`, any case. Commas are
/// accepted only as thousands separators (`6,600`); a unit is required.
///
/// # Errors
/// [`LookupError`] naming what is wrong with the text.
///
/// # Examples
/// ```
/// let w = retrorig::lookup::parse_weight("6,600 LBS").unwrap();
/// assert!((w.kg - 2993.709).abs() < 1e-3);
/// ```
pub fn parse_weight(input: &str) -> Result<Weight, LookupError> {
    let text = input.trim();
    if text.is_empty() {
        return Err(LookupError::Empty);
    }
    if text.starts_with('-') || text.starts_with('−') {
        return Err(LookupError::Negative(text.to_string()));
    }
    let split = text
        .find(|c: char| !(c.is_ascii_digit() || c == ',' || c == '.'))
        .unwrap_or(text.len());
    let (number, unit) = text.split_at(split);
    let value = parse_number(number).ok_or_else(|| LookupError::NotANumber(text.to_string()))?;
    // "1e3 kg" is a number in a notation riggers do not write, not a unit "e3 kg".
    if unit.trim_start().starts_with(['e', 'E'])
        && unit.trim_start()[1..].starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+')
    {
        return Err(LookupError::NotANumber(text.to_string()));
    }
    let unit = match unit.trim().to_lowercase().as_str() {
        "kg" | "kgs" | "kilogram" | "kilograms" => WeightUnit::Kg,
        "lb" | "lbs" | "pound" | "pounds" => WeightUnit::Lb,
        "" => return Err(LookupError::MissingUnit(text.to_string())),
        other => return Err(LookupError::UnknownUnit(other.to_string())),
    };
    if value == 0.0 {
        return Err(LookupError::Zero(text.to_string()));
    }
    let kg = match unit {
        WeightUnit::Kg => value,
        WeightUnit::Lb => lb_to_kg(value),
    };
    Ok(Weight { value, unit, kg })
}

/// Digits with at most one decimal point; commas only between groups of three digits.
fn parse_number(s: &str) -> Option<f64> {
    let (whole, fraction) = match s.split_once('.') {
        Some((w, f)) => (w, Some(f)),
        None => (s, None),
    };
    if fraction.is_some_and(|f| f.is_empty() || !f.bytes().all(|b| b.is_ascii_digit())) {
        return None;
    }
    let groups: Vec<&str> = whole.split(',').collect();
    let grouped_ok = groups.len() == 1
        || (matches!(groups[0].len(), 1..=3) && groups[1..].iter().all(|g| g.len() == 3));
    if whole.is_empty()
        || !grouped_ok
        || !groups.iter().all(|g| g.bytes().all(|b| b.is_ascii_digit()))
    {
        return None;
    }
    let plain = format!("{}.{}", groups.concat(), fraction.unwrap_or("0"));
    plain.parse::<f64>().ok().filter(|v| v.is_finite())
}

/// The index of the row holding `kg` among contiguous `ranges` (from, to), lightest
/// first: `from ≤ kg < to`, so a weight on a boundary belongs to the heavier row; the
/// chart's maximum belongs to the last row.
///
/// # Errors
/// [`LookupError::OutOfChart`] outside the rows, [`LookupError::Zero`] or
/// [`LookupError::Negative`] for such masses, [`LookupError::NotANumber`] for NaN.
pub fn find_index(ranges: &[(f64, f64)], kg: f64) -> Result<usize, LookupError> {
    if kg.is_nan() {
        return Err(LookupError::NotANumber(kg.to_string()));
    }
    if kg < 0.0 {
        return Err(LookupError::Negative(format!("{kg} kg")));
    }
    if kg == 0.0 {
        return Err(LookupError::Zero(format!("{kg} kg")));
    }
    let out = || LookupError::OutOfChart {
        mass_kg: kg,
        range: ChartRange {
            min_kg: ranges.first().map_or(f64::NAN, |r| r.0),
            max_kg: ranges.last().map_or(f64::NAN, |r| r.1),
        },
    };
    let last = ranges.len().checked_sub(1).ok_or_else(out)?;
    if kg == ranges[last].1 {
        return Ok(last);
    }
    ranges
        .iter()
        .position(|&(from, to)| from <= kg && kg < to)
        .ok_or_else(out)
}

/// The rigging row of `t` for a load of `kg` (see [`find_index`]).
///
/// # Errors
/// As [`find_index`].
pub fn find_row(t: &Tables, kg: f64) -> Result<&RiggingRow, LookupError> {
    find_row_index(t, kg).map(|i| &t.rigging_rows[i])
}

/// The index in `t.rigging_rows` of the row for a load of `kg` (see [`find_index`]).
///
/// # Errors
/// As [`find_index`], with the range of `t`.
pub(crate) fn find_row_index(t: &Tables, kg: f64) -> Result<usize, LookupError> {
    let ranges: Vec<(f64, f64)> = t
        .rigging_rows
        .iter()
        .map(|r| (r.from_kg, r.to_kg))
        .collect();
    find_index(&ranges, kg).map_err(|e| match e {
        LookupError::OutOfChart { mass_kg, .. } => LookupError::OutOfChart {
            mass_kg,
            range: chart_range(t),
        },
        e => e,
    })
}

/// Parses `input` and finds its row in a held chart: the weight and the row's index;
/// every error carries the chart's range.
///
/// # Errors
/// [`LookupFailure`] for a bad weight or one outside the chart.
pub fn lookup_held(c: &HeldChart, input: &str) -> Result<(Weight, usize), LookupFailure> {
    let ranges: Vec<(f64, f64)> = c.rows.iter().map(|r| (r.from_kg, r.to_kg)).collect();
    let range = ChartRange {
        min_kg: ranges.first().map_or(f64::NAN, |r| r.0),
        max_kg: ranges.last().map_or(f64::NAN, |r| r.1),
    };
    let fail = |error| LookupFailure { error, range };
    let weight = range.snap(parse_weight(input).map_err(fail)?);
    let i = find_index(&ranges, weight.kg).map_err(fail)?;
    Ok((weight, i))
}

/// Parses `input` and finds its row: the weight and the row's index in
/// `t.rigging_rows`; every error carries the chart's range.
///
/// # Errors
/// [`LookupFailure`] for a bad weight or one outside the chart.
pub fn lookup(t: &Tables, input: &str) -> Result<(Weight, usize), LookupFailure> {
    let fail = |error| LookupFailure {
        error,
        range: chart_range(t),
    };
    let weight = parse_weight(input).map_err(fail)?;
    let i = find_row_index(t, weight.kg).map_err(fail)?;
    Ok((weight, i))
}

/// The rig of row `index` of `t` for a load of `w`, in words a rigger reads at a
/// glance (empty past the rows).
pub fn describe(t: &Tables, index: usize, w: &Weight) -> String {
    match (t.rigging_rows.get(index), t.row_range(index)) {
        (Some(row), Some(range)) => describe_rig(row_number(index), &range, &HeldRig::of(row), w),
        _ => String::new(),
    }
}

/// The rig of row `index` of a held chart for a load of `w`, in words (empty past
/// the rows).
pub fn describe_held(c: &HeldChart, index: usize, w: &Weight) -> String {
    let Some(row) = c.rows.get(index) else {
        return String::new();
    };
    let range = MassRange::of_row(row.from_kg, row.to_kg, index + 1 == c.rows.len());
    describe_rig(row.row, &range, &row.rig, w)
}

/// The load as given, then in the other unit: `1,019.99 kg (2,248.7 lb)`,
/// `2,993.7 kg (6,600 lb)` — the number the user typed is echoed with every digit.
pub fn load_words(w: &Weight) -> String {
    match w.unit {
        WeightUnit::Kg => format!(
            "{} kg ({})",
            wording::as_given(w.value),
            wording::lb(kg_to_lb(w.kg))
        ),
        WeightUnit::Lb => format!("{} ({} lb)", wording::kg(w.kg), wording::as_given(w.value)),
    }
}

/// The rig of chart row `number`, `range`, for a load of `w`, in words.
fn describe_rig(number: usize, range: &MassRange, r: &HeldRig, w: &Weight) -> String {
    let mut rig =
        Table::with_columns(vec![Column::left(""), Column::left(""), Column::left("")]).indented(2);
    let in_all = |kn: f64| format!("({} in all)", wording::kn(kn));
    rig.push(vec![
        "Parachutes:".into(),
        r.parachutes.clone(),
        r.parachute_detail
            .as_ref()
            .map_or_else(String::new, |d| format!("({d})")),
    ]);
    rig.push(vec![
        "Primary:".into(),
        r.primary.0.clone(),
        in_all(r.primary.1),
    ]);
    rig.push(vec![
        "Sustainer:".into(),
        r.sustainer.0.clone(),
        in_all(r.sustainer.1),
    ]);
    rig.push(vec![
        "Probe:".into(),
        format!("{} m", wording::setting(r.probe_length_m)),
        String::new(),
    ]);
    rig.push(vec![
        "Delay:".into(),
        format!("{} s", wording::setting(r.delay_s)),
        String::new(),
    ]);
    format!(
        "Load {}: rig for row {number}, {range}\n{}",
        load_words(w),
        rig.text()
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data::Catalogue;
    use crate::solver::solve;

    fn tables() -> Tables {
        let cat = Catalogue::embedded().expect("embedded catalogue");
        solve(&cat, 900.0).expect("solves")
    }

    #[test]
    fn weights_as_riggers_write_them() {
        for (text, kg) in [
            ("6600 lb", lb_to_kg(6600.0)),
            ("6600lb", lb_to_kg(6600.0)),
            ("6600 LBS", lb_to_kg(6600.0)),
            ("6,600 lb", lb_to_kg(6600.0)),
            ("2994 kg", 2994.0),
            (" 2994.5Kg ", 2994.5),
            ("12,345.5 pounds", lb_to_kg(12_345.5)),
        ] {
            let w = parse_weight(text).unwrap_or_else(|e| panic!("{text}: {e}"));
            assert!((w.kg - kg).abs() < 1e-9, "{text}");
        }
    }

    #[test]
    fn bad_weights_are_refused_with_the_reason() {
        assert_eq!(parse_weight(""), Err(LookupError::Empty));
        assert!(matches!(
            parse_weight("-5 kg"),
            Err(LookupError::Negative(_))
        ));
        assert!(matches!(parse_weight("0 lb"), Err(LookupError::Zero(_))));
        assert!(matches!(
            parse_weight("6600"),
            Err(LookupError::MissingUnit(_))
        ));
        assert!(matches!(
            parse_weight("6600 st"),
            Err(LookupError::UnknownUnit(_))
        ));
        for bad in [
            "abc kg", "6,6 kg", "66,00 lb", "1.2.3 kg", ". kg", "1e3 kg", "inf kg", "NaN lb",
            "6600. kg",
        ] {
            assert!(
                matches!(
                    parse_weight(bad),
                    Err(LookupError::NotANumber(_) | LookupError::UnknownUnit(_))
                ),
                "{bad}"
            );
        }
    }

    #[test]
    fn boundary_weight_takes_the_heavier_row() {
        let t = tables();
        for pair in t.rigging_rows.windows(2) {
            let row = find_row(&t, pair[0].to_kg).expect("inside the chart");
            assert_eq!(row, &pair[1]);
            let below = find_row(&t, pair[0].to_kg - 0.01).expect("inside the chart");
            assert_eq!(below, &pair[0]);
        }
        let last = t.rigging_rows.last().expect("rows");
        assert_eq!(find_row(&t, t.max_mass_kg), Ok(last));
    }

    #[test]
    fn out_of_chart_gives_the_range_in_both_units() {
        let t = tables();
        for input in ["899 kg", "25001 kg", "60000 lb"] {
            let msg = lookup(&t, input).expect_err(input).to_string();
            assert!(
                msg.contains("900–25,000 kg") && msg.contains("1,985–55,115 lb"),
                "{msg}"
            );
        }
        let msg = lookup(&t, "heavy").expect_err("not a number").to_string();
        assert!(
            msg.contains("900–25,000 kg") && msg.contains(" lb)"),
            "{msg}"
        );
    }

    #[test]
    fn rigger_reads_the_report_example() {
        // Report §(c): a 2975 kg load rigs four 9.8 m canopies.
        let t = tables();
        let (w, i) = lookup(&t, "6600 lb").expect("in the chart");
        let text = describe(&t, i, &w);
        assert!(text.contains("4 × 9.8 m"), "{text}");
        assert!(text.contains("3.42 m") && text.contains("0.15 s"), "{text}");
        assert!(text.contains(" lb)"), "{text}");
    }

    #[test]
    fn the_row_is_stated_in_the_chart_s_whole_pounds() {
        // The chart prints a row's pounds as the whole-pound weights it holds; lookup
        // says the same, so a rigger who reads both never sees two ranges.
        let t = tables();
        let (w, i) = lookup(&t, "6600 lb").expect("in the chart");
        let range = t.row_range(i).expect("a row");
        let (from_lb, to_lb) = (range.from_lb, range.to_lb);
        let text = describe(&t, i, &w);
        let first = text.lines().next().expect("a first line");
        assert!(
            first.starts_with(&format!(
                "Load 2,993.7 kg (6,600 lb): rig for row {}, ",
                row_number(i)
            )),
            "{first}"
        );
        assert!(
            first.ends_with(&format!("kg ({} lb)", wording::span(from_lb, to_lb))),
            "{first}"
        );
        assert!((from_lb..to_lb).contains(&6600.0));
    }

    #[test]
    fn every_weight_the_chart_prints_is_looked_up() {
        // The chart prints each row's ends in whole pounds; each printed weight is
        // found, in the row that prints it as its lightest or (the last row) heaviest.
        let t = tables();
        let n = t.rigging_rows.len();
        for i in 0..n {
            let range = t.row_range(i).expect("a row");
            let (w, found) = lookup(&t, &format!("{} lb", range.from_lb)).expect("from_lb");
            assert_eq!(found, i, "{w:?}");
        }
        let last = t.row_range(n - 1).expect("a last row");
        assert_eq!(last.lb().rsplit('–').next(), Some("55,115 lb"));
        let (_, found) = lookup(&t, &format!("{} lb", last.to_lb)).expect("the chart's end");
        assert_eq!(found, n - 1);
        assert!(lookup(&t, &format!("{} lb", last.to_lb + 1.0)).is_err());
    }

    #[test]
    fn the_load_is_printed_as_given() {
        let t = tables();
        let (w, i) = lookup(&t, "1019.99 kg").expect("in the chart");
        let first = describe(&t, i, &w);
        let first = first.lines().next().expect("a first line");
        assert!(
            first.starts_with("Load 1,019.99 kg (2,248.7 lb): rig for row 1, 900–1,020 kg"),
            "{first}"
        );
        let (w, i) = lookup(&t, "6,600.5 lbs").expect("in the chart");
        let text = describe(&t, i, &w);
        assert!(text.starts_with("Load 2,993.9 kg (6,600.5 lb): "), "{text}");
    }
}
