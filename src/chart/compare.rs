//! `chart --compare OLD_DIR`: what changed against a previous chart's
//! `validation.json` — rows whose rig changed, rows whose result changed (pass ↔ fail,
//! or an exceedance that moved beyond its interval), rows added or removed.
//!
//! Rows are matched by mass range. Because each row's random numbers are seeded from
//! its mass range, an unchanged rig reproduces its statistics exactly, so every change
//! reported is a change of the inputs, not Monte Carlo noise.

use serde::Deserialize;

use crate::chart::model::{ChangeKind, ChangeLine, Chart};
use crate::solver::RiggingRow;
use crate::validate::Verdict;
use crate::wording::percent;

#[derive(Debug, Deserialize)]
struct OldReport {
    rows: Vec<OldRow>,
}

#[derive(Debug, Deserialize)]
struct OldRow {
    #[serde(flatten)]
    row: RiggingRow,
    verdict: Verdict,
    temperatures: Vec<OldTemperature>,
}

#[derive(Debug, Deserialize)]
struct OldTemperature {
    temperature_k: f64,
    exceedance: Vec<OldExceedance>,
}

#[derive(Debug, Deserialize)]
struct OldExceedance {
    limit_mps: f64,
    fraction: f64,
    ci95: [f64; 2],
}

/// A previous chart's `validation.json` that cannot be read as one.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{file}:{line}: not a retrorig validation.json: {message}")]
pub struct NotAChart {
    /// The file as the caller names it.
    pub file: String,
    /// 1-based line of the problem.
    pub line: usize,
    /// serde's description of it.
    pub message: String,
}

fn read_old(text: &str, file: &str) -> Result<OldReport, NotAChart> {
    serde_json::from_str(text).map_err(|e| NotAChart {
        file: file.to_string(),
        line: e.line(),
        message: e.to_string(),
    })
}

fn same_range(a: &RiggingRow, b: &RiggingRow) -> bool {
    (a.from_kg - b.from_kg).abs() < 0.5 && (a.to_kg - b.to_kg).abs() < 0.5
}

/// The rig of a row in the chart's words: parachutes, primary, sustainer.
fn rig_words(row: &RiggingRow) -> [String; 3] {
    [
        row.parachutes.words(),
        row.primary.words(),
        row.sustainer.words(),
    ]
}

fn line(kind: ChangeKind, row: &RiggingRow, detail: String) -> ChangeLine {
    let (from_lb, to_lb) = row.lb_range();
    ChangeLine {
        kind,
        from_lb,
        to_lb,
        from_kg: row.from_kg,
        to_kg: row.to_kg,
        detail,
    }
}

/// Changes of `new` against the chart in `old_dir`, lightest row first.
///
/// # Errors
/// `old_json`, the previous chart's validation.json (named `old_file` in messages), is
/// not one.
pub fn compare(new: &Chart, old_json: &str, old_file: &str) -> Result<Vec<ChangeLine>, NotAChart> {
    let old = read_old(old_json, old_file)?;
    let new_rows = &new.validation.rows;
    let mut out = Vec::new();
    for r in new_rows {
        let Some(o) = old.rows.iter().find(|o| same_range(&o.row, &r.row)) else {
            let [p, pr, s] = rig_words(&r.row);
            out.push(line(
                ChangeKind::Added,
                &r.row,
                format!("new row: {p}; {pr}; {s}; {}", r.verdict.label()),
            ));
            continue;
        };
        let (a, b) = (rig_words(&o.row), rig_words(&r.row));
        let mut rig = Vec::new();
        for ((what, x), y) in ["parachutes", "primary", "sustainer"]
            .iter()
            .zip(&a)
            .zip(&b)
        {
            if x != y {
                rig.push(format!("{what} {x} → {y}"));
            }
        }
        if (o.row.probe_length_m - r.row.probe_length_m).abs() > 1e-9 {
            rig.push(format!(
                "probe {} → {} m",
                o.row.probe_length_m, r.row.probe_length_m
            ));
        }
        if (o.row.delay_s - r.row.delay_s).abs() > 1e-9 {
            rig.push(format!("delay {} → {} s", o.row.delay_s, r.row.delay_s));
        }
        if !rig.is_empty() {
            out.push(line(ChangeKind::RigChanged, &r.row, rig.join("; ")));
        }
        if o.verdict != r.verdict {
            out.push(line(
                ChangeKind::ResultChanged,
                &r.row,
                format!("{} → {}", o.verdict.label(), r.verdict.label()),
            ));
        }
        let moved = exceedance_moves(o, r);
        if !moved.is_empty() {
            out.push(line(ChangeKind::ExceedanceMoved, &r.row, moved.join("; ")));
        }
    }
    for o in &old.rows {
        if !new_rows.iter().any(|r| same_range(&o.row, &r.row)) {
            out.push(line(
                ChangeKind::Removed,
                &o.row,
                format!("row removed (was {})", o.verdict.label()),
            ));
        }
    }
    out.sort_by(|a, b| a.from_kg.total_cmp(&b.from_kg));
    Ok(out)
}

/// Exceedances whose new estimate lies outside the old interval or the old estimate
/// outside the new interval.
fn exceedance_moves(o: &OldRow, r: &crate::validate::RowResult) -> Vec<String> {
    let mut out = Vec::new();
    for t in &r.temperatures {
        let Some(ot) = o
            .temperatures
            .iter()
            .find(|x| x.temperature_k == t.summary.temperature_k)
        else {
            continue;
        };
        for e in &t.summary.exceedance {
            let Some(oe) = ot.exceedance.iter().find(|x| x.limit_mps == e.limit_mps) else {
                continue;
            };
            let outside = e.fraction < oe.ci95[0]
                || e.fraction > oe.ci95[1]
                || oe.fraction < e.ci95[0]
                || oe.fraction > e.ci95[1];
            if outside {
                out.push(format!(
                    "P(Vi > {}) at {} K {} → {}",
                    e.limit_mps,
                    t.summary.temperature_k,
                    percent(oe.fraction),
                    percent(e.fraction)
                ));
            }
        }
    }
    out
}
