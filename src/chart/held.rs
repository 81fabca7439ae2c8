//! The chart a rigger holds: a written `validation.json` or `rigging-chart.csv` read
//! back — each row's mass range, rig in words, verdict and the upper bound of its
//! exceedance at the worst temperature — with the SHA-256 of the data it was made from,
//! so `lookup --chart` answers from the chart itself and refuses one made from other
//! data. Pure: the caller reads the file and passes its text.

use serde::Serialize;

use crate::chart::model::{ChartKind, Deciding, FileHash, DO_NOT_RIG, NOT_FOR_RIGGING, RIG};
use crate::chart::record::{self, Record, RecordFault};
use crate::data::{Catalogue, JudgedOn};
use crate::output::cells::read_cell;
use crate::output::wording;
use crate::solver::RiggingRow;
use crate::verdict::validate::Verdict;

/// The rig of a held row as the chart prints it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeldRig {
    /// "4 × 9.8 m".
    pub parachutes: String,
    /// Canopy name and drag area where the file has them (validation.json).
    pub parachute_detail: Option<String>,
    /// "2 × 100 kN" and the pack's total thrust, kN.
    pub primary: (String, f64),
    /// "6 × 3.6 kN" and the pack's total thrust, kN.
    pub sustainer: (String, f64),
    pub probe_length_m: f64,
    pub delay_s: f64,
}

/// One row of a held chart.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct HeldRow {
    /// The row's number as the chart prints it ([`crate::solver::row_number`]).
    pub row: usize,
    pub from_kg: f64,
    pub to_kg: f64,
    pub rig: HeldRig,
    pub verdict: Verdict,
    /// [`RIG`] or [`DO_NOT_RIG`], as the chart prints it ([`NOT_FOR_RIGGING`] on every
    /// row of a chart marked so).
    pub instruction: String,
    /// What the chart tells the row's riggers to do instead (rows not to be rigged).
    pub instead: Option<String>,
    /// The figure that decided the verdict, and the same in the chart's words.
    pub deciding: Option<Deciding>,
    pub deciding_words: String,
    /// The whole rig the row was validated with (canopy, drag coefficient, packs with
    /// burn times and tolerances, probe, delay), where the file records it
    /// (validation.json; a chart CSV holds the rig in words only).
    #[serde(skip)]
    pub rigging: Option<RiggingRow>,
}

/// A chart read back from its file.
#[derive(Debug, Clone, PartialEq)]
pub struct HeldChart {
    /// The file as the caller names it.
    pub file: String,
    /// The chart's id ([`crate::chart::model::Chart::id`]).
    pub id: String,
    /// Designed or the solver's.
    pub kind: ChartKind,
    /// Rows, lightest first, contiguous.
    pub rows: Vec<HeldRow>,
    /// The data files the chart was made from.
    pub data_files: Vec<FileHash>,
    /// Why the chart itself says it is not for rigging (its validation.json's
    /// `not_for_rigging`, its CSV's `# NOT FOR RIGGING:` line).
    pub not_for_rigging: Option<String>,
    /// The chart's own mass range, where its file records it (validation.json).
    pub mass_range_kg: Option<(f64, f64)>,
    /// The line of each row in the file (validation.json: 1).
    pub lines: Vec<usize>,
}

/// A chart file that cannot be read back.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct HeldError {
    pub file: String,
    pub line: usize,
    pub message: String,
}

/// Says that a file lacks what this version writes: it was made by an older retrorig.
fn older(what: &str) -> String {
    format!("not a chart of this retrorig: no {what} (a chart written by an older version; make it again)")
}

/// What one row read back must hold, as the data files' rows must: masses, thrusts,
/// probe length and delay finite and in range, the instruction the chart gives its
/// verdict (or [`NOT_FOR_RIGGING`] on a row of a `marked` chart), and a deciding figure that says what the verdict says (finite shares in
/// [0, 1], bounds in order, on the right side of the limit). The message names the
/// field.
fn check_row(r: &HeldRow, marked: bool) -> Result<(), RecordFault> {
    let positive = [
        ("from_kg", r.from_kg),
        ("to_kg", r.to_kg),
        ("primary_thrust_kn", r.rig.primary.1),
        ("sustainer_thrust_kn", r.rig.sustainer.1),
        ("probe_length_m", r.rig.probe_length_m),
    ];
    for (field, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return Err(RecordFault::new(format!(
                "`{field}`: {} is not a positive number",
                wording::echo(v)
            )));
        }
    }
    if !(r.rig.delay_s.is_finite() && r.rig.delay_s >= 0.0) {
        return Err(RecordFault::new(format!(
            "`delay_s`: {} is not a delay",
            wording::echo(r.rig.delay_s)
        )));
    }
    if r.from_kg >= r.to_kg {
        return Err(RecordFault::new(format!(
            "`to_kg`: {} is not above from_kg {}",
            wording::echo(r.to_kg),
            wording::echo(r.from_kg)
        )));
    }
    let expected = if r.verdict == Verdict::Pass {
        RIG
    } else {
        DO_NOT_RIG
    };
    // A marked chart's rows read NOT FOR RIGGING; one written before they did (or
    // marked by hand) keeps its verdict's instruction, and is refused by its mark.
    if r.instruction != expected && !(marked && r.instruction == NOT_FOR_RIGGING) {
        return Err(RecordFault::new(format!(
            "`instruction`: `{}` for a {} (the chart says {expected} for it): the file was edited",
            r.instruction,
            r.verdict.label()
        )));
    }
    match r.deciding {
        Some(d) if !d.agrees_with(r.verdict) => Err(RecordFault::new(format!(
            "`deciding`: the figure (estimate {}, bounds {}–{} against {}) does not say {}: the file was edited",
            wording::echo(d.fraction),
            wording::echo(d.lower),
            wording::echo(d.upper),
            wording::echo(d.max_fraction),
            r.verdict.label()
        ))),
        None if r.verdict == Verdict::Pass => Err(RecordFault::new(
            "`deciding`: a PASS without the figure that decided it: the file was edited",
        )),
        _ => Ok(()),
    }
}

/// The close agreement of a value read back with the catalogue's.
fn same(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// A row's whole rig (validation.json) against the catalogue: the canopy by name with
/// its diameter and drag coefficient, a count the catalogue gives a cluster factor for;
/// each pack's motors by name with their thrusts, counts the pack rules allow, at most
/// the pack's motors in all, the total thrust their sum. The message names the field.
fn check_rig(rig: &RiggingRow, cat: &Catalogue) -> Result<(), RecordFault> {
    let p = &rig.parachutes;
    let Some(canopy) = cat.parachutes().iter().find(|c| c.name == p.canopy) else {
        return Err(RecordFault::new(format!(
            "`parachutes.canopy`: `{}` is not a canopy of the catalogue",
            p.canopy
        )));
    };
    if !same(p.diameter_m, canopy.diameter_m) || !same(p.drag_coefficient, canopy.drag_coefficient)
    {
        return Err(RecordFault::new(format!(
            "`parachutes.diameter_m`: {} m (CD {}) is not the catalogue's {} ({} m, CD {})",
            wording::echo(p.diameter_m),
            wording::echo(p.drag_coefficient),
            canopy.name,
            wording::echo(canopy.diameter_m),
            wording::echo(canopy.drag_coefficient)
        )));
    }
    match canopy.cluster_factors.get(&p.count) {
        Some(f) if same(*f, p.cluster_factor) => {}
        _ => {
            return Err(RecordFault::new(format!(
                "`parachutes.count`: {} × {} is not a cluster the catalogue allows (with its cluster factor)",
                p.count, canopy.name
            )))
        }
    }
    if !(p.drag_area_m2.is_finite() && p.drag_area_m2 > 0.0) {
        return Err(RecordFault::new(format!(
            "`parachutes.drag_area_m2`: {} is not a positive number",
            wording::echo(p.drag_area_m2)
        )));
    }
    for (key, pack, rules) in [
        ("primary", &rig.primary, cat.primary()),
        ("sustainer", &rig.sustainer, cat.sustainer()),
    ] {
        let mut count = 0u64;
        let mut thrust = 0.0;
        for m in &pack.motors {
            let Some(known) = rules.motors.iter().find(|k| k.name == m.name) else {
                return Err(RecordFault::new(format!(
                    "`{key}.motors`: `{}` is not a motor of the catalogue",
                    m.name
                )));
            };
            if !same(m.thrust_kn, known.thrust_kn()) {
                return Err(RecordFault::new(format!(
                    "`{key}.motors`: {} at {} kN is not the catalogue's {} kN",
                    m.name,
                    wording::echo(m.thrust_kn),
                    wording::echo(known.thrust_kn())
                )));
            }
            if m.count == 0 || !rules.rules.allowed_counts.contains(&m.count) {
                return Err(RecordFault::new(format!(
                    "`{key}.motors`: {} × {} is not a count the pack rules allow ({:?})",
                    m.count, m.name, rules.rules.allowed_counts
                )));
            }
            count += u64::from(m.count);
            thrust += f64::from(m.count) * known.thrust_kn();
        }
        let most = u64::from(rules.rules.max_motors);
        if count == 0 || count > most || count != u64::from(pack.motor_count) {
            return Err(RecordFault::new(format!(
                "`{key}.motor_count`: {} motors ({count} listed) is not 1 to the pack's {most}",
                pack.motor_count
            )));
        }
        if !same(pack.thrust_kn, thrust) {
            return Err(RecordFault::new(format!(
                "`{key}.thrust_kn`: {} kN is not its motors' {} kN",
                wording::echo(pack.thrust_kn),
                wording::echo(thrust)
            )));
        }
        let fine = |x: f64| x.is_finite() && x >= 0.0;
        if !(fine(pack.burn_time_s) && pack.burn_time_s > 0.0 && fine(pack.thrust_sigma_frac)) {
            return Err(RecordFault::new(format!(
                "`{key}.burn_time_s`: {} s (tolerance {}) is not a burn time",
                wording::echo(pack.burn_time_s),
                wording::echo(pack.thrust_sigma_frac)
            )));
        }
    }
    Ok(())
}

/// The kind and id from a chart CSV's first line ("retrorig 0.1.0; designed chart
/// 1a2b3c4d5e6f; seed 1; …").
fn chart_identity(line: &str) -> Option<(ChartKind, String)> {
    let part = line.split(';').nth(1)?.trim();
    let (kind, id) = part.rsplit_once(" chart ")?;
    let kind = match kind {
        k if k == ChartKind::Designed.label() => ChartKind::Designed,
        k if k == ChartKind::Solver.label() => ChartKind::Solver,
        _ => return None,
    };
    let id_ok = id.len() == 12 && id.bytes().all(|b| b.is_ascii_hexdigit());
    id_ok.then(|| (kind, id.to_string()))
}

/// Where each field of a chart CSV row is.
struct Columns {
    number: usize,
    from_kg: usize,
    to_kg: usize,
    instruction: usize,
    verdict: usize,
    parachutes: usize,
    primary: usize,
    primary_kn: usize,
    sustainer: usize,
    sustainer_kn: usize,
    probe: usize,
    delay: usize,
    figure: usize,
    temperature: usize,
    /// Absent from charts written before loads were judged one by one.
    load: Option<usize>,
    mean_vi: usize,
    fraction: usize,
    lower: usize,
    upper: usize,
    max_fraction: usize,
    judged_on: usize,
    cases: usize,
    instead: usize,
}

impl Columns {
    /// One record as a held row (`limit`: the criterion's, from the header); the
    /// error names the column.
    fn row(
        &self,
        rec: &csv::StringRecord,
        header: &csv::StringRecord,
        limit: f64,
    ) -> Result<HeldRow, RecordFault> {
        let get = |k: usize| read_cell(rec.get(k).unwrap_or(""));
        let num = |k: usize| {
            get(k).trim().parse::<f64>().map_err(|_| {
                RecordFault::new(format!("`{}`: `{}` is not a number", &header[k], get(k)))
            })
        };
        let verdict = match get(self.verdict) {
            "pass" => Verdict::Pass,
            "fail" => Verdict::Fail,
            "undecided" => Verdict::Undecided,
            v => {
                return Err(RecordFault::new(format!(
                    "verdict: `{v}` is not pass, fail or undecided"
                )))
            }
        };
        let number = get(self.number).trim().parse::<usize>().map_err(|_| {
            RecordFault::new(format!("`row`: `{}` is not a row number", get(self.number)))
        })?;
        // A row with no criterion judged has its figure's cells empty.
        let deciding = if get(self.temperature).is_empty() {
            None
        } else {
            Some(Deciding {
                temperature_k: num(self.temperature)?,
                limit_mps: limit,
                max_fraction: num(self.max_fraction)?,
                fraction: num(self.fraction)?,
                lower: num(self.lower)?,
                upper: num(self.upper)?,
                cases: get(self.cases).trim().parse::<u64>().map_err(|_| {
                    RecordFault::new(format!(
                        "`deciding_cases`: `{}` is not a count",
                        get(self.cases)
                    ))
                })?,
                mean_vi_mps: num(self.mean_vi)?,
                load_kg: match self.load.map(get).map(str::trim) {
                    None | Some("") => None,
                    Some(_) => Some(num(self.load.unwrap_or(0))?),
                },
                judged_on: match get(self.judged_on) {
                    k if k == JudgedOn::UpperBound.key() => JudgedOn::UpperBound,
                    k if k == JudgedOn::Estimate.key() => JudgedOn::Estimate,
                    k => {
                        return Err(RecordFault::new(format!(
                            "`deciding_judged_on`: `{k}` is not upper_bound or estimate"
                        )))
                    }
                },
            })
        };
        let instead = Some(get(self.instead).to_string()).filter(|s| !s.is_empty());
        Ok(HeldRow {
            row: number,
            from_kg: num(self.from_kg)?,
            to_kg: num(self.to_kg)?,
            rig: HeldRig {
                parachutes: get(self.parachutes).to_string(),
                parachute_detail: None,
                primary: (get(self.primary).to_string(), num(self.primary_kn)?),
                sustainer: (get(self.sustainer).to_string(), num(self.sustainer_kn)?),
                probe_length_m: num(self.probe)?,
                delay_s: num(self.delay)?,
            },
            verdict,
            instruction: get(self.instruction).to_string(),
            instead,
            deciding,
            deciding_words: get(self.figure).to_string(),
            rigging: None,
        })
    }
}

impl HeldRig {
    /// The words of a solved or designed rig.
    pub fn of(row: &RiggingRow) -> HeldRig {
        HeldRig {
            parachutes: row.parachutes.words(),
            parachute_detail: Some(format!(
                "{}, drag area {:.1} m²",
                row.parachutes.canopy, row.parachutes.drag_area_m2
            )),
            primary: (row.primary.words(), row.primary.thrust_kn),
            sustainer: (row.sustainer.words(), row.sustainer.thrust_kn),
            probe_length_m: row.probe_length_m,
            delay_s: row.delay_s,
        }
    }
}

impl HeldChart {
    /// Read a chart from the text of its `validation.json` or `rigging-chart.csv`
    /// (told apart by the first character: `{` is JSON).
    ///
    /// # Errors
    /// [`HeldError`] naming the file and line.
    pub fn parse(text: &str, file: &str) -> Result<HeldChart, HeldError> {
        // A byte-order mark (an editor's) is accepted, as in the data files.
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let chart = if text.trim_start().starts_with('{') {
            HeldChart::from_json(text, file)?
        } else {
            HeldChart::from_csv(text, file)?
        };
        chart.check()
    }

    fn from_json(text: &str, file: &str) -> Result<HeldChart, HeldError> {
        let err = |line: usize, message: String| HeldError {
            file: file.to_string(),
            line,
            message,
        };
        let value: serde_json::Value = serde_json::from_str(text)
            .map_err(|e| err(e.line(), format!("not a retrorig validation.json: {e}")))?;
        for key in ["chart_id", "kind"] {
            if value.get(key).is_none() {
                return Err(err(1, older(&format!("`{key}`"))));
            }
        }
        let record = Record::parse(text, file).map_err(|e| err(e.line, e.message))?;
        let (Some(id), Some(kind)) = (record.chart_id.clone(), record.kind) else {
            return Err(err(1, older("`chart_id` and `kind`")));
        };
        let data_files = record.data_files().to_vec();
        let not_for_rigging = record.not_for_rigging.clone();
        let mass_range_kg = record.min_mass_kg.zip(record.max_mass_kg);
        let lines = vec![1; record.rows.len()];
        let mut rows = Vec::with_capacity(record.rows.len());
        for (i, r) in record.rows.into_iter().enumerate() {
            let Some(head) = r.head else {
                return Err(err(1, older(&format!("`instruction` in rows[{i}]"))));
            };
            let held = HeldRow {
                row: head.row,
                from_kg: r.row.from_kg,
                to_kg: r.row.to_kg,
                rig: HeldRig::of(&r.row),
                verdict: r.verdict,
                instruction: head.instruction,
                instead: head.instead,
                deciding: head.deciding,
                deciding_words: head.deciding_figure,
                rigging: Some(r.row),
            };
            check_row(&held, not_for_rigging.is_some()).map_err(|m| {
                err(
                    1,
                    m.at(format_args!("rows[{i}] (row {})", held.row))
                        .to_string(),
                )
            })?;
            rows.push(held);
        }
        Ok(HeldChart {
            file: file.to_string(),
            id,
            kind,
            rows,
            data_files,
            not_for_rigging,
            mass_range_kg,
            lines,
        })
    }

    fn from_csv(text: &str, file: &str) -> Result<HeldChart, HeldError> {
        let err = |line: usize, message: String| HeldError {
            file: file.to_string(),
            line,
            message,
        };
        let mut data_files = Vec::new();
        let mut header_line = 0;
        let mut identity = None;
        let mut not_for_rigging = None;
        let mark = format!(" {}: ", crate::chart::model::NOT_FOR_RIGGING);
        for (i, line) in text.lines().enumerate() {
            let Some(comment) = line.strip_prefix('#') else {
                header_line = i + 1;
                break;
            };
            let words: Vec<&str> = comment.split_whitespace().collect();
            if let Some(why) = comment.strip_prefix(mark.as_str()) {
                not_for_rigging = Some(why.to_string());
            } else if let ["sha256", hash, name] = words.as_slice() {
                data_files.push(FileHash {
                    name: (*name).to_string(),
                    sha256: (*hash).to_string(),
                });
            } else if i == 0 {
                identity = chart_identity(comment);
            }
        }
        let (kind, id) = identity.ok_or_else(|| err(1, older("chart id in its first line")))?;
        let body: String = text
            .lines()
            .skip(header_line.saturating_sub(1))
            .map(|l| format!("{l}\n"))
            .collect();
        let mut reader = csv::Reader::from_reader(body.as_bytes());
        let header = reader
            .headers()
            .map_err(|e| err(header_line, format!("not a retrorig chart CSV: {e}")))?
            .clone();
        let col = |name: &str| {
            header
                .iter()
                .position(|h| h == name)
                .ok_or_else(|| err(header_line, older(&format!("column `{name}`"))))
        };
        let p_col = |suffix: &str| {
            header
                .iter()
                .position(|h| h.starts_with("deciding_p_vi_gt_") && h.ends_with(suffix))
                .ok_or_else(|| {
                    err(
                        header_line,
                        older(&format!("column `deciding_p_vi_gt_…{suffix}`")),
                    )
                })
        };
        let c = Columns {
            number: col("row")?,
            from_kg: col("from_kg")?,
            to_kg: col("to_kg")?,
            instruction: col("instruction")?,
            verdict: col("verdict")?,
            parachutes: col("parachutes")?,
            primary: col("primary_pack")?,
            primary_kn: col("primary_thrust_kn")?,
            sustainer: col("sustainer_pack")?,
            sustainer_kn: col("sustainer_thrust_kn")?,
            probe: col("probe_length_m")?,
            delay: col("delay_s")?,
            figure: col("deciding_figure")?,
            temperature: col("deciding_temperature_k")?,
            load: header.iter().position(|h| h == "deciding_load_kg"),
            mean_vi: col("deciding_mean_vi_mps")?,
            fraction: p_col("_mps")?,
            lower: p_col("_mps_lower")?,
            upper: p_col("_mps_upper")?,
            max_fraction: col("deciding_max_fraction")?,
            judged_on: col("deciding_judged_on")?,
            cases: col("deciding_cases")?,
            instead: col("instead")?,
        };
        let limit = header
            .get(c.fraction)
            .and_then(|h| h.strip_prefix("deciding_p_vi_gt_"))
            .and_then(|h| h.strip_suffix("_mps"))
            .and_then(|v| v.parse::<f64>().ok())
            .ok_or_else(|| err(header_line, older("criterion limit in the column names")))?;
        let mut rows = Vec::new();
        let mut lines = Vec::new();
        for (i, rec) in reader.records().enumerate() {
            let line = header_line + 1 + i;
            let rec = rec.map_err(|e| err(line, e.to_string()))?;
            let row = c
                .row(&rec, &header, limit)
                .map_err(|m| err(line, m.to_string()))?;
            check_row(&row, not_for_rigging.is_some())
                .map_err(|m| err(line, m.at(format_args!("row {}", row.row)).to_string()))?;
            rows.push(row);
            lines.push(line);
        }
        Ok(HeldChart {
            file: file.to_string(),
            id,
            kind,
            rows,
            data_files,
            not_for_rigging,
            mass_range_kg: None,
            lines,
        })
    }

    /// Rows present, ascending and contiguous; a data hash for every file.
    fn check(self) -> Result<HeldChart, HeldError> {
        let err = |m: String| HeldError {
            file: self.file.clone(),
            line: 1,
            message: m,
        };
        if self.rows.is_empty() {
            return Err(err("the chart has no rows".into()));
        }
        if self.data_files.is_empty() {
            return Err(err("the chart names no data files (sha256 lines)".into()));
        }
        for (i, r) in self.rows.iter().enumerate() {
            if r.row != i + 1 {
                return Err(err(format!(
                    "row {} is the chart's row {}: rows are numbered 1, 2, … lightest first",
                    r.row,
                    i + 1
                )));
            }
        }
        let ranges: Vec<(f64, f64)> = self.rows.iter().map(|r| (r.from_kg, r.to_kg)).collect();
        record::contiguous(&ranges)
            .map_err(|(i, m)| err(format!("row {}: {m}", self.rows[i].row)))?;
        Ok(self)
    }

    /// Check what a rigger or the planner acts on against the catalogue the chart was
    /// made from (call once its data hashes are known to match): every row within the
    /// chart's own mass range and the catalogue's, its canopies and motors ones the
    /// catalogue has, with their sizes and thrusts, in counts the pack rules allow, the
    /// pack thrusts their motors' sum, and the probe length and delay within the
    /// design space's settings. A manifest proves a file is the one written, not that
    /// it is sane: a forged chart re-hashed is refused here.
    ///
    /// # Errors
    /// [`HeldError`] naming the file, the row's line, the row and the field.
    pub fn check_against(&self, cat: &Catalogue) -> Result<(), HeldError> {
        let sys = cat.system();
        let (lo, hi) = match self.mass_range_kg {
            Some((min, max)) => {
                let inside = min.is_finite()
                    && max.is_finite()
                    && min >= sys.min_mass_kg - 1e-6
                    && max <= sys.max_mass_kg + 1e-6
                    && min < max;
                if !inside {
                    return Err(HeldError {
                        file: self.file.clone(),
                        line: 1,
                        message: format!(
                            "`min_mass_kg`–`max_mass_kg` {}–{} kg is not within the data's {}–{} kg",
                            wording::echo(min),
                            wording::echo(max),
                            wording::echo(sys.min_mass_kg),
                            wording::echo(sys.max_mass_kg)
                        ),
                    });
                }
                (min, max)
            }
            None => (sys.min_mass_kg, sys.max_mass_kg),
        };
        let range = |v: &[f64]| {
            let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (lo, hi)
        };
        let probes = range(&sys.design.probe_length_m.with(sys.probe_length_m));
        let delays = range(&sys.design.delay_s.with(sys.delay_s));
        for (i, r) in self.rows.iter().enumerate() {
            let line = self.lines.get(i).copied().unwrap_or(1);
            let fail = |m: String| HeldError {
                file: self.file.clone(),
                line,
                message: format!("row {}: {m}", r.row),
            };
            if r.from_kg < lo - 1e-6 || r.to_kg > hi + 1e-6 {
                return Err(fail(format!(
                    "`from_kg`–`to_kg` {}–{} kg is outside the chart's {}–{} kg",
                    wording::echo(r.from_kg),
                    wording::echo(r.to_kg),
                    wording::echo(lo),
                    wording::echo(hi)
                )));
            }
            let within = |field: &str, v: f64, (a, b): (f64, f64), unit: &str| {
                if v >= a - 1e-9 && v <= b + 1e-9 {
                    Ok(())
                } else {
                    Err(fail(format!(
                        "`{field}`: {} {unit} is outside the design space's {}–{} {unit}",
                        wording::echo(v),
                        wording::echo(a),
                        wording::echo(b)
                    )))
                }
            };
            within("probe_length_m", r.rig.probe_length_m, probes, "m")?;
            within("delay_s", r.rig.delay_s, delays, "s")?;
            for (field, pack, thrust) in [
                ("primary_thrust_kn", cat.primary(), r.rig.primary.1),
                ("sustainer_thrust_kn", cat.sustainer(), r.rig.sustainer.1),
            ] {
                let largest = pack
                    .motors
                    .iter()
                    .map(|m| m.thrust_kn())
                    .fold(0.0, f64::max);
                let most = largest * f64::from(pack.rules.max_motors);
                if thrust > most + 1e-6 {
                    return Err(fail(format!(
                        "`{field}`: {} kN is more than {} motors of the largest ({} kN) make",
                        wording::echo(thrust),
                        pack.rules.max_motors,
                        wording::echo(largest)
                    )));
                }
            }
            if let Some(rig) = &r.rigging {
                check_rig(rig, cat).map_err(|f| fail(f.to_string()))?;
            }
        }
        Ok(())
    }

    /// The data files of `sources` whose hash the chart does not record (a different
    /// hash, or the file absent), by name; empty when the chart was made from exactly
    /// these data. Files the chart names beyond them (its templates) are not data.
    pub fn data_mismatch(&self, sources: &[FileHash]) -> Vec<String> {
        sources
            .iter()
            .filter(|s| !self.data_files.iter().any(|f| f == *s))
            .map(|s| s.name.clone())
            .collect()
    }
}
