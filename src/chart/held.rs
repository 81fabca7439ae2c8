//! The chart a rigger holds: a written `validation.json` or `rigging-chart.csv` read
//! back — each row's mass range, rig in words, verdict and the upper bound of its
//! exceedance at the worst temperature — with the SHA-256 of the data it was made from,
//! so `lookup --chart` answers from the chart itself and refuses one made from other
//! data. Pure: the caller reads the file and passes its text.

use serde::{Deserialize, Serialize};

use crate::chart::model::FileHash;
use crate::solver::{row_number, RiggingRow};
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

/// The worst exceedance of a held row: the temperature with the highest upper bound.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct HeldBound {
    /// The criterion's velocity limit, m/s.
    pub limit_mps: f64,
    pub temperature_k: f64,
    /// The estimate and the upper bound of P(Vi > limit).
    pub fraction: f64,
    pub upper: f64,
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
    pub worst: Option<HeldBound>,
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
    /// Rows, lightest first, contiguous.
    pub rows: Vec<HeldRow>,
    /// The data files the chart was made from.
    pub data_files: Vec<FileHash>,
}

/// A chart file that cannot be read back.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: {message}")]
pub struct HeldError {
    pub file: String,
    pub line: usize,
    pub message: String,
}

#[derive(Deserialize)]
struct JsonChart {
    provenance: JsonProvenance,
    rows: Vec<JsonRow>,
}

#[derive(Deserialize)]
struct JsonProvenance {
    data_files: Vec<FileHash>,
}

#[derive(Deserialize)]
struct JsonRow {
    /// The chart's number (absent in charts written before rows were numbered).
    #[serde(rename = "row", default)]
    number: Option<usize>,
    #[serde(flatten)]
    row: RiggingRow,
    verdict: Verdict,
    temperatures: Vec<JsonTemperature>,
}

#[derive(Deserialize)]
struct JsonTemperature {
    temperature_k: f64,
    judgements: Vec<JsonJudgement>,
}

#[derive(Deserialize)]
struct JsonJudgement {
    limit_mps: f64,
    fraction: f64,
    #[serde(alias = "bounds")]
    ci95: [f64; 2],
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
        let chart = if text.trim_start().starts_with('{') {
            HeldChart::from_json(text, file)?
        } else {
            HeldChart::from_csv(text, file)?
        };
        chart.check()
    }

    fn from_json(text: &str, file: &str) -> Result<HeldChart, HeldError> {
        let j: JsonChart = serde_json::from_str(text).map_err(|e| HeldError {
            file: file.to_string(),
            line: e.line(),
            message: format!("not a retrorig validation.json: {e}"),
        })?;
        let rows = j
            .rows
            .into_iter()
            .enumerate()
            .map(|(i, r)| {
                let worst = r
                    .temperatures
                    .iter()
                    .flat_map(|t| {
                        t.judgements.first().map(|j| HeldBound {
                            limit_mps: j.limit_mps,
                            temperature_k: t.temperature_k,
                            fraction: j.fraction,
                            upper: j.ci95[1],
                        })
                    })
                    .max_by(|a, b| a.upper.total_cmp(&b.upper));
                HeldRow {
                    row: r.number.unwrap_or_else(|| row_number(i)),
                    from_kg: r.row.from_kg,
                    to_kg: r.row.to_kg,
                    rig: HeldRig::of(&r.row),
                    verdict: r.verdict,
                    worst,
                    rigging: Some(r.row),
                }
            })
            .collect();
        Ok(HeldChart {
            file: file.to_string(),
            rows,
            data_files: j.provenance.data_files,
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
        for (i, line) in text.lines().enumerate() {
            let Some(comment) = line.strip_prefix('#') else {
                header_line = i + 1;
                break;
            };
            let words: Vec<&str> = comment.split_whitespace().collect();
            if let ["sha256", hash, name] = words.as_slice() {
                data_files.push(FileHash {
                    name: (*name).to_string(),
                    sha256: (*hash).to_string(),
                });
            }
        }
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
            header.iter().position(|h| h == name).ok_or_else(|| {
                err(
                    header_line,
                    format!("not a retrorig chart CSV: no column `{name}`"),
                )
            })
        };
        let suffix_col = |prefix: &str, suffix: &str| {
            header
                .iter()
                .position(|h| h.starts_with(prefix) && h.ends_with(suffix))
                .ok_or_else(|| {
                    err(
                        header_line,
                        format!("not a retrorig chart CSV: no column `{prefix}…{suffix}`"),
                    )
                })
        };
        let c = [
            col("from_kg")?,
            col("to_kg")?,
            col("parachutes")?,
            col("primary_pack")?,
            col("primary_thrust_kn")?,
            col("sustainer_pack")?,
            col("sustainer_thrust_kn")?,
            col("probe_length_m")?,
            col("delay_s")?,
            col("verdict")?,
            col("worst_temperature_k")?,
            suffix_col("worst_p_", "_upper").or_else(|_| suffix_col("worst_p_", "_ci95_high"))?,
        ];
        let number_col = header.iter().position(|h| h == "row");
        let fraction_col = header.iter().position(|h| {
            h.starts_with("worst_p_")
                && !h.contains("_ci95_")
                && !h.ends_with("_lower")
                && !h.ends_with("_upper")
        });
        let limit = header
            .get(c[11])
            .and_then(|h| h.strip_prefix("worst_p_vi_gt_"))
            .and_then(|h| {
                h.strip_suffix("_mps_upper")
                    .or_else(|| h.strip_suffix("_mps_ci95_high"))
            })
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(f64::NAN);
        let mut rows = Vec::new();
        for (i, rec) in reader.records().enumerate() {
            let line = header_line + 1 + i;
            let rec = rec.map_err(|e| err(line, e.to_string()))?;
            let get = |k: usize| rec.get(k).unwrap_or("");
            let num = |k: usize| {
                get(k).trim().parse::<f64>().map_err(|_| {
                    err(
                        line,
                        format!("`{}`: `{}` is not a number", &header[k], get(k)),
                    )
                })
            };
            let verdict = match get(c[9]) {
                "pass" => Verdict::Pass,
                "fail" => Verdict::Fail,
                "undecided" => Verdict::Undecided,
                v => {
                    return Err(err(
                        line,
                        format!("verdict: `{v}` is not pass, fail or undecided"),
                    ))
                }
            };
            let fraction = fraction_col.map(&num).transpose()?.unwrap_or(f64::NAN);
            let number = match number_col {
                Some(k) => get(k)
                    .trim()
                    .parse::<usize>()
                    .map_err(|_| err(line, format!("`row`: `{}` is not a row number", get(k))))?,
                None => row_number(i),
            };
            rows.push(HeldRow {
                row: number,
                from_kg: num(c[0])?,
                to_kg: num(c[1])?,
                rig: HeldRig {
                    parachutes: get(c[2]).to_string(),
                    parachute_detail: None,
                    primary: (get(c[3]).to_string(), num(c[4])?),
                    sustainer: (get(c[5]).to_string(), num(c[6])?),
                    probe_length_m: num(c[7])?,
                    delay_s: num(c[8])?,
                },
                verdict,
                worst: Some(HeldBound {
                    limit_mps: limit,
                    temperature_k: num(c[10])?,
                    fraction,
                    upper: num(c[11])?,
                }),
                rigging: None,
            });
        }
        Ok(HeldChart {
            file: file.to_string(),
            rows,
            data_files,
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
        for w in self.rows.windows(2) {
            if (w[0].to_kg - w[1].from_kg).abs() > 1e-6 || w[1].from_kg >= w[1].to_kg {
                return Err(err(format!(
                    "rows {}–{} kg and {}–{} kg are not contiguous",
                    w[0].from_kg, w[0].to_kg, w[1].from_kg, w[1].to_kg
                )));
            }
        }
        Ok(self)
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
