//! `validation.json`, the chart's full record: the one owner of its schema. It is
//! written from a [`Chart`] ([`render`]) and read back ([`Record::parse`]) with the
//! types of this module — every reader of the file (`--compare`'s previous chart,
//! the chart a rigger holds, a chart's name) reads it through [`Record`], so a field
//! the writer renames is renamed for every reader at once, and a file read back is
//! checked once, here, as a data file is.
//!
//! What is written and read by the same type: each row's head ([`RowHead`]: its
//! number, the chart's instruction, what to do instead and the deciding figure), the
//! rig ([`RiggingRow`]), the verdict, the chart's kind and id and the data files'
//! hashes ([`FileHash`]). The statistics are written in full ([`RowResult`]) and read
//! back as far as a reader uses them ([`RecordTemperature`]); what a chart of an older
//! version lacks is optional here, and each reader says what it needs.

use serde::{Deserialize, Serialize};

use crate::chart::catalogue::CatalogueRecord;
use crate::chart::model::{Chart, ChartKind, Deciding, FileHash, Provenance};
use crate::data::{Acceptance, Environment, MAX_MOTORS_PER_PACK};
use crate::output::wording;
use crate::solver::{RiggingRow, SkippedLevels};
use crate::verdict::validate::{Claim, RowResult, Verdict};

/// The file's name in a chart set.
pub const FILE_NAME: &str = "validation.json";

/// What the chart says of one row beside its validation: written and read as it is.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RowHead {
    /// The row's number on the chart, 1-based, lightest first.
    pub row: usize,
    /// RIG or DO NOT RIG, as the chart prints it.
    pub instruction: String,
    /// What the row's riggers do instead (rows not to be rigged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instead: Option<String>,
    /// The deciding figure in the chart's words.
    pub deciding_figure: String,
    /// The deciding figure.
    pub deciding: Option<Deciding>,
}

/// The file as written, in file order: the validation with the provenance after the
/// envelope.
#[derive(Serialize)]
struct Written<'a> {
    /// [`Chart::id`].
    chart_id: String,
    /// Designed or the solver's.
    kind: ChartKind,
    criteria: &'a Acceptance,
    claim: &'a Claim,
    environment: &'a Environment,
    provenance: &'a Provenance,
    /// The canopies and motors the rows were made from (a chart's `--compare` names
    /// what changed in them); absent where the chart did not record them.
    #[serde(skip_serializing_if = "Option::is_none")]
    catalogue: Option<&'a CatalogueRecord>,
    min_mass_kg: f64,
    max_mass_kg: f64,
    skipped_levels: &'a SkippedLevels,
    /// Why the chart is not for rigging; absent for a chart of the catalogue as it is.
    #[serde(skip_serializing_if = "Option::is_none")]
    not_for_rigging: Option<&'a str>,
    /// Each row with its chart number first (`"row": 1`, …).
    rows: Vec<WrittenRow<'a>>,
}

/// One row as written: its head, then its validation.
#[derive(Serialize)]
struct WrittenRow<'a> {
    #[serde(flatten)]
    head: RowHead,
    #[serde(flatten)]
    result: &'a RowResult,
}

/// The bytes of `chart`'s `validation.json` (pretty JSON, a final newline).
///
/// # Errors
/// serde_json's, which a chart of finite numbers does not raise.
pub fn render(chart: &Chart) -> Result<Vec<u8>, serde_json::Error> {
    let v = &chart.validation;
    let file = Written {
        chart_id: chart.id(),
        kind: chart.kind(),
        criteria: &v.criteria,
        claim: &v.claim,
        environment: &v.environment,
        provenance: &chart.provenance,
        catalogue: v.catalogue.as_ref(),
        min_mass_kg: v.min_mass_kg,
        max_mass_kg: v.max_mass_kg,
        skipped_levels: &v.skipped_levels,
        not_for_rigging: chart.not_for_rigging.as_deref(),
        rows: chart
            .rows
            .iter()
            .zip(&v.rows)
            .map(|(c, result)| WrittenRow {
                head: RowHead {
                    row: c.row,
                    instruction: c.instruction.clone(),
                    instead: c.instead.clone(),
                    deciding_figure: c.deciding_words.clone(),
                    deciding: c.deciding,
                },
                result,
            })
            .collect(),
    };
    let mut bytes = serde_json::to_vec_pretty(&file)?;
    bytes.push(b'\n');
    Ok(bytes)
}

/// A `validation.json` read back. Fields an older version did not write are `None`.
#[derive(Debug, Clone, Deserialize)]
pub struct Record {
    /// Absent from charts written before charts had an id.
    #[serde(default)]
    pub chart_id: Option<String>,
    /// Absent from charts written before the kind was recorded.
    #[serde(default)]
    pub kind: Option<ChartKind>,
    #[serde(default)]
    pub criteria: Option<RecordAcceptance>,
    #[serde(default)]
    pub environment: Option<RecordEnvironment>,
    #[serde(default)]
    pub provenance: Option<RecordProvenance>,
    /// Absent from charts written before the catalogue was recorded.
    #[serde(default)]
    pub catalogue: Option<CatalogueRecord>,
    #[serde(default)]
    pub min_mass_kg: Option<f64>,
    #[serde(default)]
    pub max_mass_kg: Option<f64>,
    /// Why the chart is not for rigging (a suggestion's chart); absent for a chart of
    /// the catalogue as it is.
    #[serde(default)]
    pub not_for_rigging: Option<String>,
    pub rows: Vec<RecordRow>,
}

/// The acceptance criteria as read back: each limit and its largest share.
#[derive(Debug, Clone, Deserialize)]
pub struct RecordAcceptance {
    #[serde(default)]
    pub criteria: Vec<RecordCriterion>,
}

/// One criterion as read back.
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
pub struct RecordCriterion {
    pub limit_mps: f64,
    pub max_fraction: f64,
}

/// The envelope as read back.
#[derive(Debug, Clone, Deserialize)]
pub struct RecordEnvironment {
    pub temperatures_k: Vec<f64>,
    pub altitude_m: [f64; 2],
    pub wind_mps: [f64; 2],
    pub slope_deg: [f64; 2],
    pub swing_deg: [f64; 2],
    /// Absent from a chart written before the weighing error was modelled: an exact
    /// scale.
    #[serde(default)]
    pub weighing_sd_rel: f64,
}

/// The provenance as read back.
#[derive(Debug, Clone, Deserialize)]
pub struct RecordProvenance {
    #[serde(default)]
    pub tool_version: String,
    pub seed: u64,
    pub cases_per_row_temperature: u64,
    #[serde(default)]
    pub data_files: Vec<FileHash>,
}

/// One row as read back: its head (absent from charts written before the chart's
/// instruction was recorded), its rig and verdict, and its statistics per temperature.
#[derive(Debug, Clone, Deserialize)]
pub struct RecordRow {
    /// Read by [`Record::parse`] where the row has an `instruction`: then a head that
    /// does not read is an error, not an older chart.
    #[serde(skip)]
    pub head: Option<RowHead>,
    #[serde(flatten)]
    pub row: RiggingRow,
    pub verdict: Verdict,
    pub temperatures: Vec<RecordTemperature>,
}

/// One temperature of a row as read back.
#[derive(Debug, Clone, Deserialize)]
pub struct RecordTemperature {
    pub temperature_k: f64,
    pub exceedance: Vec<RecordExceedance>,
}

/// One exceedance as read back: the share above a limit and its 95 % interval.
#[derive(Debug, Clone, Copy, Deserialize)]
pub struct RecordExceedance {
    pub limit_mps: f64,
    pub fraction: f64,
    pub ci95: [f64; 2],
}

/// A `validation.json` that cannot be read back as a chart.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: not a retrorig validation.json: {message}")]
pub struct NotAChart {
    /// The file as the caller names it.
    pub file: String,
    /// 1-based line of the problem.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

impl Record {
    /// The record in `text` (`file` names it in messages), checked as a data file is:
    /// rows lightest first, numbered 1, 2, … and contiguous, finite masses, every
    /// exceedance a share in [0, 1] with its interval in order.
    ///
    /// # Errors
    /// [`NotAChart`]: not JSON of this shape, or a value no run writes.
    pub fn parse(text: &str, file: &str) -> Result<Record, NotAChart> {
        let fail = |line: usize, message: String| NotAChart {
            file: file.to_string(),
            line,
            message,
        };
        // A byte-order mark (an editor's) is accepted, as in the data files.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let mut record: Record =
            serde_json::from_str(text).map_err(|e| fail(e.line(), e.to_string()))?;
        let value: serde_json::Value =
            serde_json::from_str(text).map_err(|e| fail(e.line(), e.to_string()))?;
        let rows = value.get("rows").and_then(|r| r.as_array());
        for (i, (r, v)) in record
            .rows
            .iter_mut()
            .zip(rows.into_iter().flatten())
            .enumerate()
        {
            if v.get("instruction").is_some() {
                let head =
                    RowHead::deserialize(v).map_err(|e| fail(1, format!("rows[{i}]: {e}")))?;
                r.head = Some(head);
            }
        }
        record.check().map_err(|fault| NotAChart {
            file: file.to_string(),
            line: 1,
            message: fault.to_string(),
        })?;
        Ok(record)
    }

    /// What a chart read back must hold, as a data file must: rows lightest first,
    /// numbered 1, 2, … where numbered, and contiguous ([`contiguous`]), finite masses,
    /// and every exceedance a share in [0, 1] with its interval in order — else a
    /// reader would report figures no run made ("inf %"). The message names the row
    /// and field.
    fn check(&self) -> Result<(), RecordFault> {
        if self.rows.is_empty() {
            return Err(RecordFault::new("the chart has no rows"));
        }
        let ranges: Vec<(f64, f64)> = self
            .rows
            .iter()
            .map(|r| (r.row.from_kg, r.row.to_kg))
            .collect();
        contiguous(&ranges).map_err(|(i, m)| RecordFault::new(m).at(format_args!("rows[{i}]")))?;
        let share = |x: f64| x.is_finite() && (0.0..=1.0).contains(&x);
        for (i, r) in self.rows.iter().enumerate() {
            check_rig(&r.row, self.catalogue.as_ref())
                .map_err(|m| m.at(format_args!("rows[{i}]")))?;
            if let Some(h) = &r.head {
                if h.row != i + 1 {
                    return Err(RecordFault::new(format!(
                        "rows[{i}]: `row` {} is the chart's row {}: rows are numbered 1, 2, … lightest first",
                        h.row,
                        i + 1
                    )));
                }
            }
            for t in &r.temperatures {
                if !t.temperature_k.is_finite() {
                    return Err(RecordFault::new(format!(
                        "rows[{i}]: `temperature_k` {} is not a temperature",
                        wording::echo(t.temperature_k)
                    )));
                }
                for e in &t.exceedance {
                    let [lo, hi] = e.ci95;
                    if !(share(e.fraction) && share(lo) && share(hi) && lo <= hi) {
                        return Err(RecordFault::new(format!(
                            "rows[{i}] at {} K: exceedance {} [{}, {}] is not a share in [0, 1] with its interval in order",
                            wording::echo(t.temperature_k),
                            wording::echo(e.fraction),
                            wording::echo(lo),
                            wording::echo(hi)
                        )));
                    }
                }
            }
        }
        Ok(())
    }

    /// The data files the chart was made from, as its provenance names them.
    pub fn data_files(&self) -> &[FileHash] {
        self.provenance.as_ref().map_or(&[], |p| &p.data_files)
    }
}

/// What a record read back gets wrong, in words that name the field ("`delay_s`: -1 is
/// not a delay"); the reader puts the file and line before it.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{0}")]
pub struct RecordFault(String);

impl RecordFault {
    /// The fault `message` says.
    pub fn new(message: impl Into<String>) -> RecordFault {
        RecordFault(message.into())
    }

    /// The same fault found at `place` (`rows[3]`): `rows[3]: …`.
    pub fn at(self, place: impl std::fmt::Display) -> RecordFault {
        RecordFault(format!("{place}: {}", self.0))
    }
}

/// The close agreement of two figures a chart records (a pack's thrust and its motors'
/// sum).
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * a.abs().max(b.abs()).max(1.0)
}

/// A row's rig as any chart's must hold it, whatever the data it was made from: one
/// canopy or more, of finite positive size and drag; each pack of 1 to
/// [`MAX_MOTORS_PER_PACK`] motors, each of finite positive thrust, the pack's thrust
/// their sum; a positive burn time, probe length and a delay of 0 or more, all
/// finite; and where the chart records its catalogue, canopies and motors of that
/// catalogue with their sizes and thrusts. Else a reader (`--compare`) would report
/// causes no run made ("a million motors", a −1 s delay). The message names the
/// field.
fn check_rig(row: &RiggingRow, catalogue: Option<&CatalogueRecord>) -> Result<(), RecordFault> {
    let positive = |field: &str, v: f64| {
        if v.is_finite() && v > 0.0 {
            Ok(())
        } else {
            Err(RecordFault::new(format!(
                "`{field}`: {} is not a positive number",
                wording::echo(v)
            )))
        }
    };
    let p = &row.parachutes;
    if p.count == 0 {
        return Err(RecordFault::new("`parachutes.count`: 0 canopies"));
    }
    positive("parachutes.diameter_m", p.diameter_m)?;
    positive("parachutes.drag_coefficient", p.drag_coefficient)?;
    positive("parachutes.cluster_factor", p.cluster_factor)?;
    positive("parachutes.drag_area_m2", p.drag_area_m2)?;
    positive("probe_length_m", row.probe_length_m)?;
    if !(row.delay_s.is_finite() && row.delay_s >= 0.0) {
        return Err(RecordFault::new(format!(
            "`delay_s`: {} is not a delay",
            wording::echo(row.delay_s)
        )));
    }
    if let Some(cat) = catalogue {
        let Some(known) = cat.parachutes.iter().find(|c| c.name == p.canopy) else {
            return Err(RecordFault::new(format!(
                "`parachutes.canopy`: `{}` is not a canopy of the catalogue the chart records",
                p.canopy
            )));
        };
        if !same(known.diameter_m, p.diameter_m) {
            return Err(RecordFault::new(format!(
                "`parachutes.diameter_m`: {} m is not the recorded {}'s {} m",
                wording::echo(p.diameter_m),
                known.name,
                wording::echo(known.diameter_m)
            )));
        }
        if !known.cluster_factors.contains_key(&p.count) {
            return Err(RecordFault::new(format!(
                "`parachutes.count`: {} × {} is not a cluster of the catalogue the chart records",
                p.count, known.name
            )));
        }
    }
    for (key, pack, motors) in [
        (
            "primary",
            &row.primary,
            catalogue.map(|c| &c.primary_motors),
        ),
        (
            "sustainer",
            &row.sustainer,
            catalogue.map(|c| &c.sustainer_motors),
        ),
    ] {
        positive(&format!("{key}.thrust_kn"), pack.thrust_kn)?;
        positive(&format!("{key}.burn_time_s"), pack.burn_time_s)?;
        let most = u64::from(MAX_MOTORS_PER_PACK);
        let listed: u64 = pack.motors.iter().map(|m| u64::from(m.count)).sum();
        if pack.motor_count == 0
            || u64::from(pack.motor_count) > most
            || listed != u64::from(pack.motor_count)
        {
            return Err(RecordFault::new(format!(
                "`{key}.motor_count`: {} motors ({listed} listed) is not 1 to {most}",
                pack.motor_count
            )));
        }
        let mut sum = 0.0;
        for m in &pack.motors {
            positive(&format!("{key}.motors"), m.thrust_kn)?;
            if m.count == 0 {
                return Err(RecordFault::new(format!("`{key}.motors`: 0 × {}", m.name)));
            }
            if let Some(list) = motors {
                if !list
                    .iter()
                    .any(|k| k.name == m.name && same(k.thrust_kn, m.thrust_kn))
                {
                    return Err(RecordFault::new(format!(
                        "`{key}.motors`: {} at {} kN is not a motor of the catalogue the chart records",
                        m.name,
                        wording::echo(m.thrust_kn)
                    )));
                }
            }
            sum += f64::from(m.count) * m.thrust_kn;
        }
        if !same(sum, pack.thrust_kn) {
            return Err(RecordFault::new(format!(
                "`{key}.thrust_kn`: {} kN is not its motors' {} kN",
                wording::echo(pack.thrust_kn),
                wording::echo(sum)
            )));
        }
    }
    Ok(())
}

/// Mass ranges as a chart's rows must hold them, in any file a chart is read back from
/// (validation.json, the chart CSV): each a range of finite positive masses, each
/// starting where the one before it ends. The error names the first row (0-based) that
/// does not, and why.
///
/// # Errors
/// The index of the first bad row and what is wrong with it.
pub fn contiguous(ranges: &[(f64, f64)]) -> Result<(), (usize, String)> {
    for (i, &(from, to)) in ranges.iter().enumerate() {
        if !(from.is_finite() && to.is_finite() && 0.0 < from && from < to) {
            return Err((
                i,
                format!(
                    "`from_kg`–`to_kg` {}–{} is not a mass range",
                    wording::echo(from),
                    wording::echo(to)
                ),
            ));
        }
        if let Some(&(next, _)) = ranges.get(i + 1) {
            if (next - to).abs() > 1e-6 {
                return Err((
                    i + 1,
                    format!(
                        "`from_kg` {} does not follow the row before it ({})",
                        wording::echo(next),
                        wording::echo(to)
                    ),
                ));
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn contiguous_ranges_pass_and_the_first_gap_or_bad_range_is_named() {
        assert_eq!(contiguous(&[(900.0, 1000.0), (1000.0, 1200.0)]), Ok(()));
        let gap = contiguous(&[(900.0, 1000.0), (1001.0, 1200.0)]).err();
        assert_eq!(gap.map(|(i, _)| i), Some(1));
        let reversed = contiguous(&[(900.0, 1000.0), (1000.0, 950.0)]).err();
        assert_eq!(reversed.map(|(i, _)| i), Some(1));
        let inf = contiguous(&[(900.0, f64::INFINITY)]).err();
        assert!(inf.is_some_and(|(i, m)| i == 0 && m.contains("inf")));
    }

    #[test]
    fn a_row_head_reads_back_as_it_was_written() {
        let head = RowHead {
            row: 3,
            instruction: "DO NOT RIG".into(),
            instead: Some("refer to the engineering authority".into()),
            deciding_figure: "P(Vi > 3.5 m/s) at least 1.20 % at 233 K".into(),
            deciding: None,
        };
        let text = serde_json::to_string(&head).expect("writes");
        let back: RowHead = serde_json::from_str(&text).expect("reads");
        assert_eq!(back, head);
    }
}
