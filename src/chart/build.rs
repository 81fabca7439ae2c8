//! From the solved tables and their validation to the chart model: [`Chart::new`]
//! puts the rows in the chart's words, the criteria and envelope as printed, the data
//! of the figures and the provenance into one [`Chart`].

use crate::chart::ballast::{self, BallastRow, Rule};
use crate::chart::catalogue::CatalogueRecord;
use crate::chart::model::{
    BandPoint, Chart, ChartRow, ExceedanceCriterion, ExceedancePoint, FileHash, Provenance,
    TemperatureBand, Validation, DO_NOT_RIG, NOT_FOR_RIGGING, RIG,
};
use crate::data::{Acceptance, Dataset, Environment, JudgedOn, LoadCriterion, Source};
use crate::output::wording::{self, MassRange};
use crate::solver::{row_number, Tables};
use crate::verdict::validate::{Claim, RowResult, TemperatureResult, Verdict};

impl Chart {
    /// The chart of `tables` validated as `results` over the envelope of `data`, with
    /// the claim, the provenance (`templates`: the template files it is laid out with),
    /// the data's not-for-rigging mark and the catalogue record: what `chart` and
    /// `design` both assemble.
    pub fn of_data(
        data: &Dataset,
        tables: &Tables,
        results: Vec<RowResult>,
        claim: Claim,
        seed_cases: (u64, u64),
        templates: &[FileHash],
    ) -> Chart {
        let sys = data.catalogue.system();
        let prov = provenance(seed_cases.0, seed_cases.1, &data.sources, templates);
        let mut chart = Chart::new(
            tables,
            results,
            sys.acceptance.clone(),
            sys.environment.clone(),
            prov,
            claim,
        )
        .marked(sys.not_for_rigging.as_deref());
        chart.validation.catalogue = Some(CatalogueRecord::of(&data.catalogue));
        chart
    }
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

impl Chart {
    /// The chart of the solved `tables` whose rigging rows validated as `rows`, on
    /// `criteria` over `environment`; no comparison yet ([`Chart::changes`] is `None`).
    pub fn new(
        tables: &Tables,
        rows: Vec<RowResult>,
        criteria: Acceptance,
        environment: Environment,
        provenance: Provenance,
        claim: Claim,
    ) -> Chart {
        let (limit, max_fraction) = criteria
            .criteria
            .first()
            .map_or((3.5, 0.01), |c| (c.limit_mps, c.max_fraction));
        let (rows, instead) = with_ballast(rows, environment.weighing_sd_rel);
        let envelope = envelope_lines(&environment);
        let criteria_text = criteria_lines(&criteria, &claim);
        Chart {
            title: "Retrorocket soft-landing rigging chart".to_string(),
            system_description: format!(
                "Loads {}; {} rigging rows",
                MassRange::chart(tables.min_mass_kg, tables.max_mass_kg),
                rows.len()
            ),
            envelope,
            criteria: criteria_text,
            exceedance_criterion: ExceedanceCriterion {
                limit_mps: limit,
                max_fraction,
            },
            provenance,
            rows: rows
                .iter()
                .zip(instead)
                .enumerate()
                .map(|(i, (r, instead))| chart_row(i, i + 1 == rows.len(), r, instead))
                .collect(),
            temperature_bands: bands(&rows, limit),
            exceedance: exceedance_points(&rows, limit),
            changes: None,
            design: None,
            validation: Validation {
                criteria,
                environment,
                min_mass_kg: tables.min_mass_kg,
                max_mass_kg: tables.max_mass_kg,
                skipped_levels: tables.skipped_levels.clone(),
                claim,
                catalogue: None,
                rows,
            },
            not_for_rigging: None,
        }
    }

    /// The chart marked not for rigging where its data are (`why`, from `system.json`'s
    /// `not_for_rigging`): the title and every row's instruction say so, every PDF
    /// page carries a banner, and the title page, the CSV and `validation.json` give
    /// the reason.
    pub fn marked(mut self, why: Option<&str>) -> Chart {
        if let Some(why) = why {
            // First, so that a header too narrow for the whole title still shows it.
            self.title = format!("{NOT_FOR_RIGGING} — {}", self.title);
            self.not_for_rigging = Some(why.to_string());
            // Every row's instruction says so, a PASS's too: the rig on it is for
            // study, and no reading of one row alone can take it for one to rig.
            for row in &mut self.rows {
                row.instruction = NOT_FOR_RIGGING.to_string();
            }
        }
        self
    }
}

/// The envelope as the title page prints it: (label, value) pairs for the ambient
/// temperature, the drop-zone altitude, the wind, the slope, the oscillation angle and
/// the weighing error of `env`, in SI units with US units beside where a rigger reads
/// them.
fn envelope_lines(env: &Environment) -> Vec<(String, String)> {
    let temps: Vec<String> = env
        .temperatures_k
        .iter()
        .map(|&t| wording::quantity(t, 2))
        .collect();
    let n = |v: f64| wording::signed(v, 2);
    let (t_lo, t_hi) = (
        env.temperatures_k.first().copied().unwrap_or(f64::NAN),
        env.temperatures_k.last().copied().unwrap_or(f64::NAN),
    );
    let f = |k: f64| (k - 273.15) * 9.0 / 5.0 + 32.0;
    vec![
        (
            "Ambient temperature".to_string(),
            format!(
                "{}–{} K ({} to {} °F); validated at {} K",
                n(t_lo),
                n(t_hi),
                wording::signed(f(t_lo).round(), 0),
                wording::signed(f(t_hi).round(), 0),
                temps.join(", ")
            ),
        ),
        (
            "Drop-zone altitude".to_string(),
            format!(
                "{} to {} m ({} to {} ft)",
                n(env.altitude_m[0]),
                n(env.altitude_m[1]),
                wording::signed((env.altitude_m[0] / 0.3048).round(), 0),
                wording::signed((env.altitude_m[1] / 0.3048).round(), 0)
            ),
        ),
        (
            "Horizontal velocity (wind)".to_string(),
            format!("{}–{} m/s, uniform", n(env.wind_mps[0]), n(env.wind_mps[1])),
        ),
        (
            "Terrain slope".to_string(),
            format!(
                "{}° to {}° (ends at 3.5 σ)",
                n(env.slope_deg[0]),
                n(env.slope_deg[1])
            ),
        ),
        (
            "Oscillation angle".to_string(),
            format!(
                "{}° to {}° (ends at 3.5 σ)",
                n(env.swing_deg[0]),
                n(env.swing_deg[1])
            ),
        ),
        ("Weighing error".to_string(), weighing(env.weighing_sd_rel)),
    ]
}

/// The criteria as a handbook reader takes them, one sentence each, then the chart's
/// promise ([`Claim::promise`]) where it judged anything. How a judgement is made (the
/// sequential test and its error rate) is the engineering part's, and the chart's one
/// figure is its promise.
fn criteria_lines(criteria: &Acceptance, claim: &Claim) -> Vec<String> {
    let loads = match criteria.loads {
        LoadCriterion::Each => "for every load weighed into a row",
        LoadCriterion::Uniform => "for loads spread evenly over a row",
    };
    let mut lines: Vec<String> = criteria
        .criteria
        .iter()
        .map(|c| {
            let on = match c.judged_on {
                JudgedOn::UpperBound => String::new(),
                JudgedOn::Estimate => format!(", judged by {}", c.judged_on.describe(0.0)),
            };
            format!(
                "At every temperature and {loads}, {}{on}.",
                wording::criterion(c.limit_mps, c.max_fraction)
            )
        })
        .collect();
    if claim.judgements > 0 {
        lines.push(claim.promise());
    }
    lines
}

/// The rigger's scale as the envelope states it: "σ 0.5 % of reading" (the rows are by
/// measured weight), or "none (exact scale)" for σ = 0.
pub fn weighing(sd_rel: f64) -> String {
    if sd_rel > 0.0 {
        format!("σ {} of reading", wording::percent_setting(sd_rel))
    } else {
        "none (exact scale)".to_string()
    }
}

/// Percentile bands against temperature for the lightest, middle, heaviest and worst row.
fn bands(rows: &[RowResult], limit: f64) -> Vec<TemperatureBand> {
    let n = rows.len();
    if n == 0 {
        return Vec::new();
    }
    let worst = (0..n)
        .max_by(|&a, &b| {
            let w = |i: usize| rows[i].worst(limit).map_or(0.0, |t| exceed(t, limit).0);
            w(a).partial_cmp(&w(b)).unwrap_or(std::cmp::Ordering::Equal)
        })
        .unwrap_or(0);
    let mut pick = vec![0, n / 2, n - 1, worst];
    pick.sort_unstable();
    pick.dedup();
    pick.into_iter()
        .map(|i| {
            let r = &rows[i];
            let label = format!(
                "Row {} · {}{}",
                row_number(i),
                r.row.mass_range().kg(),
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

fn exceedance_points(rows: &[RowResult], limit: f64) -> Vec<ExceedancePoint> {
    rows.iter()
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

/// Fraction above `limit` at one temperature with its interval: the sequential test's
/// bounds where `limit` is a criterion's (what the verdict was judged on), else the
/// 95 % Wilson interval.
pub fn exceed(t: &TemperatureResult, limit: f64) -> (f64, [f64; 2]) {
    if let Some(j) = t.judgements.iter().find(|j| j.limit_mps == limit) {
        return (j.fraction, j.bounds);
    }
    t.summary
        .exceedance
        .iter()
        .find(|e| e.limit_mps == limit)
        .map_or((0.0, [0.0, 0.0]), |e| (e.fraction, e.ci95))
}

/// `rows` with the ballast for the loads of each row that does not pass among its
/// reasons (a scale of relative error `sd_rel`), and what each such row's riggers do
/// instead (`None` for a row that passes).
fn with_ballast(mut rows: Vec<RowResult>, sd_rel: f64) -> (Vec<RowResult>, Vec<Option<Rule>>) {
    let plain = BallastRow::of_results(&rows);
    let mut instead = Vec::with_capacity(rows.len());
    for (i, r) in rows.iter_mut().enumerate() {
        if r.verdict == Verdict::Pass {
            instead.push(None);
        } else {
            let rule = ballast::row_rule(&plain, i, sd_rel);
            r.reasons.push(rule.reason(r.row.from_kg));
            instead.push(Some(rule));
        }
    }
    (rows, instead)
}

/// Row `index` of the chart (`last` when no row follows it) in the chart's words, with
/// what its riggers do instead where it does not pass.
fn chart_row(index: usize, last: bool, r: &RowResult, rule: Option<Rule>) -> ChartRow {
    let rule = rule.unwrap_or(Rule::Rig);
    let range = MassRange::of_row(r.row.from_kg, r.row.to_kg, last);
    let deciding = r.deciding();
    ChartRow {
        row: row_number(index),
        range,
        parachute_count: r.row.parachutes.count,
        parachute_diameter_m: r.row.parachutes.diameter_m,
        parachutes: r.row.parachutes.words(),
        primary_thrust_kn: r.row.primary.thrust_kn,
        primary: r.row.primary.words(),
        sustainer_thrust_kn: r.row.sustainer.thrust_kn,
        sustainer: r.row.sustainer.words(),
        probe_length_m: r.row.probe_length_m,
        delay_s: r.row.delay_s,
        verdict: r.verdict,
        instruction: if r.verdict == Verdict::Pass {
            RIG
        } else {
            DO_NOT_RIG
        }
        .to_string(),
        instead: rule.instead(r.row.from_kg),
        in_place_of_rig: rule.cell(),
        deciding_words: deciding
            .map_or_else(|| "no criterion judged".to_string(), |d| d.words(r.verdict)),
        deciding,
        reasons: r.reasons.clone(),
        notes: r.notes.clone(),
    }
}
