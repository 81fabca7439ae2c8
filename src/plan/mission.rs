//! A mission's loads: one CSV line per load (`id`, `weight`, `unit`, `drop_zone`),
//! the drop zones' conditions on the same lines or in a second CSV (`drop_zone` and
//! the condition columns), read and checked whole before anything is planned. A bad
//! line is named by its file and line; an empty cell keeps the data's distribution.

use std::collections::BTreeMap;

use crate::lookup::{parse_weight, Weight};
use crate::plan::conditions::{parse_condition, ConditionError, DropConditions, Quantity};

/// One load of a mission.
#[derive(Debug, Clone, PartialEq)]
pub struct MissionLoad {
    /// Line of the loads file (the header is line 1).
    pub line: usize,
    pub id: String,
    /// The weight as written, with its unit: "6600 lb".
    pub weight_text: String,
    pub weight: Weight,
    pub drop_zone: String,
    /// The drop zone's conditions.
    pub conditions: DropConditions,
}

/// A mission file that cannot be read: its file, line and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct MissionError {
    pub file: String,
    pub line: usize,
    pub message: String,
}

/// A CSV read into its header and lines (with their line numbers).
struct Sheet {
    header: Vec<String>,
    /// The header's line in the file.
    header_line: usize,
    lines: Vec<(usize, Vec<String>)>,
}

/// Reads `text` as CSV: lines starting with `#` and blank lines are left out, every
/// line numbered as it is in the file.
fn read_csv(text: &str, file: &str) -> Result<Sheet, MissionError> {
    let err = |line: usize, message: String| MissionError {
        file: file.to_string(),
        line,
        message,
    };
    // The lines kept, and each one's number in the file.
    let (kept, numbers): (Vec<&str>, Vec<usize>) = text
        .lines()
        .enumerate()
        .filter(|(_, l)| !(l.trim().is_empty() || l.trim_start().starts_with('#')))
        .map(|(i, l)| (l, i + 1))
        .unzip();
    let line_of = |pos: Option<&csv::Position>| {
        pos.and_then(|p| numbers.get((p.line() as usize).saturating_sub(1)))
            .copied()
            .unwrap_or(0)
    };
    let body = kept.join("\n");
    let header_line = numbers.first().copied().unwrap_or(1);
    let mut r = csv::ReaderBuilder::new()
        .has_headers(true)
        .trim(csv::Trim::All)
        .from_reader(body.as_bytes());
    let header: Vec<String> = r
        .headers()
        .map_err(|e| err(header_line, format!("not a CSV header: {e}")))?
        .iter()
        .map(str::to_string)
        .collect();
    if header.iter().all(String::is_empty) {
        return Err(err(header_line, "no header line".into()));
    }
    let mut lines = Vec::new();
    for rec in r.records() {
        let rec = rec.map_err(|e| err(line_of(e.position()), format!("not a CSV line: {e}")))?;
        lines.push((
            line_of(rec.position()),
            rec.iter().map(str::to_string).collect(),
        ));
    }
    Ok(Sheet {
        header,
        header_line,
        lines,
    })
}

/// Where each column is, the unknown ones refused.
fn columns(
    sheet: &Sheet,
    file: &str,
    required: &[&str],
) -> Result<BTreeMap<String, usize>, MissionError> {
    let mut at = BTreeMap::new();
    let known: Vec<&str> = required
        .iter()
        .copied()
        .chain(Quantity::ALL.iter().map(|q| q.key()))
        .collect();
    for (i, h) in sheet.header.iter().enumerate() {
        if !known.contains(&h.as_str()) {
            return Err(MissionError {
                file: file.into(),
                line: sheet.header_line,
                message: format!(
                    "unknown column `{h}` (the columns are {})",
                    known.join(", ")
                ),
            });
        }
        if at.insert(h.clone(), i).is_some() {
            return Err(MissionError {
                file: file.into(),
                line: sheet.header_line,
                message: format!("column `{h}` given twice"),
            });
        }
    }
    for r in required {
        if !at.contains_key(*r) {
            return Err(MissionError {
                file: file.into(),
                line: sheet.header_line,
                message: format!("no column `{r}` (the header needs {})", required.join(", ")),
            });
        }
    }
    Ok(at)
}

/// The condition columns of one line, or the column that is wrong and why (as
/// [`DropConditions::check`] says it).
fn conditions_of(
    cells: &[String],
    at: &BTreeMap<String, usize>,
) -> Result<DropConditions, (Quantity, ConditionError)> {
    let mut c = DropConditions::default();
    for q in Quantity::ALL {
        let Some(&i) = at.get(q.key()) else { continue };
        let cell = cells.get(i).map_or("", String::as_str);
        if cell.is_empty() {
            continue;
        }
        let v = parse_condition(cell).map_err(|e| (q, e))?;
        c.set(q, Some(v));
    }
    c.check()?;
    Ok(c)
}

/// A condition column's fault as a mission line's message: "`wind_mps`: …".
fn column_fault((q, e): (Quantity, ConditionError)) -> String {
    format!("`{}`: {e}", q.key())
}

/// Reads a mission: the loads file (`loads_text`, named `loads_file` in messages) and,
/// where given, the drop zones' file.
///
/// # Errors
/// [`MissionError`] naming the file and line of the first bad line: a missing or
/// unknown column, an empty or repeated id, a weight that is not one, a drop zone
/// without conditions in the zones file (or with two sets of them), a condition that
/// is not a value or range the model takes.
pub fn parse_mission(
    loads_text: &str,
    loads_file: &str,
    zones: Option<(&str, &str)>,
) -> Result<Vec<MissionLoad>, MissionError> {
    let loads = read_csv(loads_text, loads_file)?;
    let at = columns(&loads, loads_file, &["id", "weight", "unit", "drop_zone"])?;
    let err = |line: usize, message: String| MissionError {
        file: loads_file.to_string(),
        line,
        message,
    };
    let zone_conditions = match zones {
        None => None,
        Some((text, file)) => {
            if let Some(q) = Quantity::ALL.iter().find(|q| at.contains_key(q.key())) {
                return Err(err(
                    loads.header_line,
                    format!(
                        "column `{}`: the drop zones' conditions are in {file}; give them in one file only",
                        q.key()
                    ),
                ));
            }
            Some(parse_zones(text, file)?)
        }
    };
    let mut seen_ids: BTreeMap<String, usize> = BTreeMap::new();
    let mut seen_zones: BTreeMap<String, (usize, DropConditions)> = BTreeMap::new();
    let mut out = Vec::new();
    for (line, cells) in &loads.lines {
        let line = *line;
        let cell = |k: &str| cells.get(at[k]).map_or("", String::as_str).to_string();
        let id = cell("id");
        if id.is_empty() {
            return Err(err(line, "`id`: empty (every load has an id)".into()));
        }
        if let Some(first) = seen_ids.insert(id.clone(), line) {
            return Err(err(
                line,
                format!("`id`: `{id}` is the id of line {first} too"),
            ));
        }
        let weight_text = format!("{} {}", cell("weight"), cell("unit"));
        let weight = parse_weight(&weight_text).map_err(|e| err(line, format!("`weight`: {e}")))?;
        let drop_zone = cell("drop_zone");
        if drop_zone.is_empty() {
            return Err(err(line, "`drop_zone`: empty".into()));
        }
        let conditions = match &zone_conditions {
            Some((file, z)) => z.get(&drop_zone).copied().ok_or_else(|| {
                err(
                    line,
                    format!("`drop_zone`: `{drop_zone}` is not a drop zone of {file}"),
                )
            })?,
            None => {
                let c = conditions_of(cells, &at).map_err(|f| err(line, column_fault(f)))?;
                if let Some((first, before)) = seen_zones.get(&drop_zone) {
                    if *before != c {
                        return Err(err(
                            line,
                            format!(
                                "drop zone `{drop_zone}`: its conditions differ from those of line {first}"
                            ),
                        ));
                    }
                }
                seen_zones.entry(drop_zone.clone()).or_insert((line, c));
                c
            }
        };
        out.push(MissionLoad {
            line,
            id,
            weight_text,
            weight,
            drop_zone,
            conditions,
        });
    }
    if out.is_empty() {
        return Err(err(
            1,
            "no load (one line per load after the header)".into(),
        ));
    }
    Ok(out)
}

/// The drop zones' file: each zone once, with its conditions.
#[allow(clippy::type_complexity)]
fn parse_zones(
    text: &str,
    file: &str,
) -> Result<(String, BTreeMap<String, DropConditions>), MissionError> {
    let sheet = read_csv(text, file)?;
    let at = columns(&sheet, file, &["drop_zone"])?;
    let err = |line: usize, message: String| MissionError {
        file: file.to_string(),
        line,
        message,
    };
    let mut zones = BTreeMap::new();
    let mut lines: BTreeMap<String, usize> = BTreeMap::new();
    for (line, cells) in &sheet.lines {
        let zone = cells.get(at["drop_zone"]).cloned().unwrap_or_default();
        if zone.is_empty() {
            return Err(err(*line, "`drop_zone`: empty".into()));
        }
        if let Some(first) = lines.insert(zone.clone(), *line) {
            return Err(err(
                *line,
                format!("`drop_zone`: `{zone}` is given on line {first} too"),
            ));
        }
        let c = conditions_of(cells, &at).map_err(|f| err(*line, column_fault(f)))?;
        zones.insert(zone, c);
    }
    Ok((file.to_string(), zones))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plan::Condition;

    #[test]
    fn a_mission_with_its_conditions_on_the_load_lines() {
        let text = "id,weight,unit,drop_zone,elevation_m,temperature_k,wind_mps\n\
                    A1,6600,lb,North,300,260..290,0..6\n\
                    A2,2994,kg,North,300,260..290,0..6\n\
                    B1,12000,kg,South,,,\n";
        let m = parse_mission(text, "loads.csv", None).expect("reads");
        assert_eq!(m.len(), 3);
        assert_eq!(m[0].line, 2);
        assert_eq!(
            m[0].conditions.temperature_k,
            Some(Condition::Range {
                lo: 260.0,
                hi: 290.0
            })
        );
        assert_eq!(m[2].conditions, DropConditions::default());
    }

    #[test]
    fn lines_are_numbered_as_in_the_file_comments_and_blank_lines_counted() {
        let text =
            "# a mission\n\nid,weight,unit,drop_zone\nA1,6600,lb,N\n# next\n\nA2,66x0,lb,N\n";
        let e = parse_mission(text, "l.csv", None).expect_err("a bad weight");
        assert!(e.to_string().starts_with("l.csv:7: `weight`:"), "{e}");
        let e = parse_mission("# c\nid,weight,unit\n", "l.csv", None).expect_err("no zone");
        assert!(e.to_string().starts_with("l.csv:2: no column"), "{e}");
    }

    #[test]
    fn a_mission_with_a_zones_file() {
        let loads = "id,weight,unit,drop_zone\nA1,6600,lb,North\n";
        let zones = "drop_zone,elevation_m,wind_mps\nNorth,2000,3\n";
        let m = parse_mission(loads, "l.csv", Some((zones, "z.csv"))).expect("reads");
        assert_eq!(
            m[0].conditions.elevation_m,
            Some(Condition::Value { value: 2000.0 })
        );
    }

    #[test]
    fn bad_lines_are_named_by_file_and_line() {
        let cases = [
            (
                "id,weight,unit\nA,1,kg\n",
                None,
                "l.csv:1: no column `drop_zone`",
            ),
            (
                "id,weight,unit,drop_zone,colour\n",
                None,
                "l.csv:1: unknown column `colour`",
            ),
            (
                "id,weight,unit,drop_zone\nA,6600,lb,N\nA,3000,kg,N\n",
                None,
                "l.csv:3: `id`: `A` is the id of line 2 too",
            ),
            (
                "id,weight,unit,drop_zone\nA,66x0,lb,N\n",
                None,
                "l.csv:2: `weight`:",
            ),
            (
                "id,weight,unit,drop_zone,wind_mps\nA,6600,lb,N,6..0\n",
                None,
                "l.csv:2: `wind_mps`:",
            ),
            (
                "id,weight,unit,drop_zone,wind_mps\nA,6600,lb,N,3\nB,6600,lb,N,4\n",
                None,
                "l.csv:3: drop zone `N`: its conditions differ from those of line 2",
            ),
            (
                "id,weight,unit,drop_zone\nA,6600,lb,S\n",
                Some("drop_zone,wind_mps\nN,3\n"),
                "l.csv:2: `drop_zone`: `S` is not a drop zone of z.csv",
            ),
            (
                "id,weight,unit,drop_zone\nA,6600,lb,N\n",
                Some("drop_zone,slope_deg\nN,60\n"),
                "z.csv:2: `slope_deg`: 60 ° is outside",
            ),
            ("id,weight,unit,drop_zone\n", None, "l.csv:1: no load"),
            ("id,weight,unit,drop_zone,elevation_m,pressure_kpa\nA,6600,lb,N,300,90\n", None, "l.csv:2: `pressure_kpa`: give the drop zone's elevation or its surface pressure, not both"),
        ];
        for (loads, zones, want) in cases {
            let e = parse_mission(loads, "l.csv", zones.map(|z| (z, "z.csv")))
                .expect_err(want)
                .to_string();
            assert!(e.starts_with(want), "{e}\nwanted {want}");
        }
    }
}
