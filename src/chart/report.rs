//! The validated chart as one value: rows with their validation, the criteria and the
//! provenance — what every exporter (CSV, JSON, PDF) reads — and its translation into
//! the PDF's render model.

use serde::Serialize;

use crate::chart::model::{
    BandPoint, ChangeLine, ChartDoc, ChartRow, ExceedanceCriterion, ExceedancePoint, FileHash,
    Proportion, Provenance, TemperatureBand,
};
use crate::data::{Acceptance, Environment, Source};
use crate::solver::{fmt_kg, fmt_motors, fmt_parachutes, RiggingRow, Tables};
use crate::units::kg_to_lb;
use crate::validate::{RowResult, TemperatureResult};

/// Everything a chart file says.
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The acceptance criteria the rows were judged on.
    pub criteria: Acceptance,
    /// The envelope they were validated over.
    pub environment: Environment,
    /// Tool, seed, cases and the hash of every input.
    pub provenance: Provenance,
    /// Chart mass range, kg.
    pub min_mass_kg: f64,
    pub max_mass_kg: f64,
    /// Levels of the schedule no motor combination realises, kN.
    pub skipped_levels: crate::solver::SkippedLevels,
    /// The validated rows.
    pub rows: Vec<RowResult>,
}

/// Provenance from the data sources and the layout's templates.
pub fn provenance(seed: u64, cases: u64, data: &[Source], templates: &[FileHash]) -> Provenance {
    Provenance {
        tool_version: format!("retrorig {}", env!("CARGO_PKG_VERSION")),
        seed,
        cases_per_row_temperature: cases,
        data_files: data
            .iter()
            .map(|s| FileHash {
                name: s.file.clone(),
                sha256: s.sha256.clone(),
            })
            .collect(),
        template_files: templates.to_vec(),
    }
}

impl Report {
    /// Assemble a report from the solved tables and their validation.
    pub fn new(
        tables: &Tables,
        rows: Vec<RowResult>,
        criteria: Acceptance,
        environment: Environment,
        provenance: Provenance,
    ) -> Report {
        Report {
            criteria,
            environment,
            provenance,
            min_mass_kg: tables.min_mass_kg,
            max_mass_kg: tables.max_mass_kg,
            skipped_levels: tables.skipped_levels.clone(),
            rows,
        }
    }

    /// The judged limit the chart shows per row (the first criterion), m/s.
    pub fn headline_limit(&self) -> (f64, f64) {
        self.criteria
            .criteria
            .first()
            .map_or((3.5, 0.01), |c| (c.limit_mps, c.max_fraction))
    }

    /// The render model of the PDF.
    pub fn to_doc(&self, changes: Option<Vec<ChangeLine>>) -> ChartDoc {
        let (limit, max_fraction) = self.headline_limit();
        let env = &self.environment;
        let temps: Vec<String> = env.temperatures_k.iter().map(|t| format!("{t}")).collect();
        let (t_lo, t_hi) = (
            env.temperatures_k.first().copied().unwrap_or(f64::NAN),
            env.temperatures_k.last().copied().unwrap_or(f64::NAN),
        );
        let f = |k: f64| (k - 273.15) * 9.0 / 5.0 + 32.0;
        let envelope = vec![
            (
                "Ambient temperature".to_string(),
                format!(
                    "{t_lo}–{t_hi} K ({:.0} to {:.0} °F); validated at {} K",
                    f(t_lo),
                    f(t_hi),
                    temps.join(", ")
                ),
            ),
            (
                "Drop-zone altitude".to_string(),
                format!(
                    "{}–{} m ({:.0}–{:.0} ft)",
                    env.altitude_m[0],
                    env.altitude_m[1],
                    env.altitude_m[0] / 0.3048,
                    env.altitude_m[1] / 0.3048
                ),
            ),
            (
                "Horizontal velocity (wind, swing)".to_string(),
                format!("{}–{} m/s, uniform", env.wind_mps[0], env.wind_mps[1]),
            ),
            (
                "Terrain slope".to_string(),
                format!(
                    "{}° to {}° (ends at 3.5 σ)",
                    env.slope_deg[0], env.slope_deg[1]
                ),
            ),
            (
                "Oscillation angle".to_string(),
                format!(
                    "{}° to {}° (ends at 3.5 σ)",
                    env.swing_deg[0], env.swing_deg[1]
                ),
            ),
        ];
        let criteria = self
            .criteria
            .criteria
            .iter()
            .map(|c| {
                let on = c.judged_on.describe(self.criteria.confidence_level);
                format!(
                    "At every temperature, at most {} % of landings above {} m/s, judged on {on}.",
                    100.0 * c.max_fraction,
                    c.limit_mps
                )
            })
            .collect();
        let rows: Vec<ChartRow> = self.rows.iter().map(|r| chart_row(r, limit)).collect();
        ChartDoc {
            title: "Retrorocket soft-landing rigging chart".to_string(),
            system_description: format!(
                // Whole pounds inside the chart, as the rows and `lookup` count them.
                "Loads {}–{} kg ({:.0}–{:.0} lb); {} rigging rows",
                fmt_kg(self.min_mass_kg),
                fmt_kg(self.max_mass_kg),
                kg_to_lb(self.min_mass_kg).ceil(),
                kg_to_lb(self.max_mass_kg).floor(),
                self.rows.len()
            ),
            envelope,
            criteria,
            exceedance_criterion: ExceedanceCriterion {
                limit_mps: limit,
                max_fraction,
            },
            provenance: self.provenance.clone(),
            temperature_bands: self.bands(),
            exceedance: self.exceedance_points(limit),
            rows,
            changes,
        }
    }

    /// Percentile bands against temperature for the lightest, middle, heaviest and worst row.
    fn bands(&self) -> Vec<TemperatureBand> {
        let n = self.rows.len();
        if n == 0 {
            return Vec::new();
        }
        let (limit, _) = self.headline_limit();
        let worst = (0..n)
            .max_by(|&a, &b| {
                let w = |i: usize| {
                    self.rows[i]
                        .worst(limit)
                        .map_or(0.0, |t| exceed(t, limit).0)
                };
                w(a).partial_cmp(&w(b)).unwrap_or(std::cmp::Ordering::Equal)
            })
            .unwrap_or(0);
        let mut pick = vec![0, n / 2, n - 1, worst];
        pick.sort_unstable();
        pick.dedup();
        pick.into_iter()
            .map(|i| {
                let r = &self.rows[i];
                let label = format!(
                    "{}–{} kg{}",
                    fmt_kg(r.row.from_kg),
                    fmt_kg(r.row.to_kg),
                    if i == worst { " (worst)" } else { "" }
                );
                let points = r
                    .temperatures
                    .iter()
                    .map(|t| BandPoint {
                        temperature_k: t.summary.temperature_k,
                        spread: t.summary.impact_velocity_mps.spread(),
                    })
                    .collect();
                TemperatureBand { label, points }
            })
            .collect()
    }

    fn exceedance_points(&self, limit: f64) -> Vec<ExceedancePoint> {
        self.rows
            .iter()
            .flat_map(|r| {
                let mid = 0.5 * (r.row.from_kg + r.row.to_kg);
                r.temperatures.iter().map(move |t| {
                    let (fraction, ci) = exceed(t, limit);
                    ExceedancePoint {
                        mid_mass_kg: mid,
                        temperature_k: t.summary.temperature_k,
                        fraction,
                        ci_low: ci[0],
                        ci_high: ci[1],
                    }
                })
            })
            .collect()
    }
}

/// Fraction above `limit` at one temperature with its interval.
pub fn exceed(t: &TemperatureResult, limit: f64) -> (f64, [f64; 2]) {
    t.summary
        .exceedance
        .iter()
        .find(|e| e.limit_mps == limit)
        .map_or((0.0, [0.0, 0.0]), |e| (e.fraction, e.ci95))
}

/// The rig of a row in the chart's words: (parachutes, primary, sustainer).
pub fn rig_words(row: &RiggingRow) -> (String, String, String) {
    (
        fmt_parachutes(&row.parachutes),
        fmt_motors(&row.primary),
        fmt_motors(&row.sustainer),
    )
}

fn chart_row(r: &RowResult, limit: f64) -> ChartRow {
    let (from_lb, to_lb) = r.row.lb_range();
    let worst = r.worst(limit);
    let (fraction, ci) = worst.map_or((0.0, [0.0, 0.0]), |t| exceed(t, limit));
    let (parachutes, primary, sustainer) = rig_words(&r.row);
    let mut reasons = r.reasons.clone();
    reasons.extend(r.notes.iter().map(|n| format!("note: {n}")));
    ChartRow {
        from_lb,
        to_lb,
        from_kg: r.row.from_kg,
        to_kg: r.row.to_kg,
        parachutes,
        primary,
        sustainer,
        probe_length_m: r.row.probe_length_m,
        delay_s: r.row.delay_s,
        worst_temperature_k: worst.map_or(f64::NAN, |t| t.summary.temperature_k),
        worst_mean_vi_mps: worst.map_or(f64::NAN, |t| t.summary.impact_velocity_mps.mean),
        worst_p_exceed: Proportion {
            fraction,
            ci95_low: ci[0],
            ci95_high: ci[1],
        },
        verdict: r.verdict,
        reasons,
    }
}
