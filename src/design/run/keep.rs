//! Keep what passed: the passing rigs of the chart a design replaces, tried again
//! where the new design lost their weights.

use super::{Designer, Row};
use crate::data::Criterion;
use crate::design::result::FieldSettings;
use crate::design::result::{margins, DesignedRow, RowChange, SearchFigures, Spending};
use crate::solver::RiggingRow;
use crate::verdict::validate::{RowResult, Verdict};

/// A passing row of the chart a design replaces, whose weights the new design did
/// not pass, tried again with its own rig.
#[derive(Debug, Clone, PartialEq)]
pub struct Kept {
    /// The previous row's lightest load, kg.
    pub from_kg: f64,
    /// Its heaviest load, kg.
    pub to_kg: f64,
    /// What became of its rig.
    pub outcome: KeptOutcome,
}

/// What became of a previous chart's passing rig in the new design.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum KeptOutcome {
    /// Confirmed on the new chart's stream: the row is in the chart again.
    Kept,
    /// Confirmed on the new chart's stream, not as PASS (with the chart-wide claim its
    /// error rate is shared among more judgements, or it passed by its old stream's
    /// luck).
    NotConfirmed(Verdict),
    /// Widened over a neighbour's piece narrower than the scale tells apart, to these
    /// loads (kg), and confirmed over them on the new chart's stream, not as PASS.
    WidenedNotConfirmed(Verdict, f64, f64),
    /// A canopy or motor of its rig is no longer in the catalogue as it was.
    CatalogueChanged,
    /// Its probe length or delay is not one of this chart's field settings (the
    /// settings budget chose others).
    SettingsBudget,
    /// Put back, it would leave a neighbouring row narrower than the scale tells apart.
    TooNarrow,
}

impl KeptOutcome {
    /// Why the previous rig's weights were lost, in words; `None` where it was kept.
    pub fn reason(&self) -> Option<String> {
        Some(match self {
            KeptOutcome::Kept => return None,
            KeptOutcome::NotConfirmed(v) => format!(
                "its previous rig, tried again, is {} on this chart's stream (the claim's error rate is shared among this chart's judgements, or it passed by its old stream's luck)",
                v.label()
            ),
            KeptOutcome::WidenedNotConfirmed(v, a, b) => format!(
                "its previous rig, put back, would leave a neighbouring row narrower than the scale tells apart, and that rig, widened over that piece to {}–{} kg, is {} on this chart's stream",
                crate::output::wording::mass(*a),
                crate::output::wording::mass(*b),
                v.label()
            ),
            KeptOutcome::CatalogueChanged => {
                "a canopy or motor of its previous rig is no longer in the catalogue as it was"
                    .to_string()
            }
            KeptOutcome::SettingsBudget => "the probe length or delay of its previous rig is not one of this chart's field settings (the settings budget chose others)".to_string(),
            KeptOutcome::TooNarrow => "its previous rig, put back, would leave a neighbouring row narrower than the scale tells apart".to_string(),
        })
    }
}

impl std::fmt::Display for KeptOutcome {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self.reason() {
            None => write!(f, "kept: its rig passes again on this chart's stream"),
            Some(why) => write!(f, "lost: {why}"),
        }
    }
}

impl Designer<'_> {
    /// Whether every canopy and motor of `rig` is in the catalogue as `rig` records it.
    fn in_catalogue(&self, rig: &RiggingRow) -> bool {
        let c = &self.data.catalogue;
        let p = &rig.parachutes;
        let canopy = c
            .parachutes()
            .iter()
            .any(|k| k.name == p.canopy && k.diameter_m == p.diameter_m);
        let pack = |pack: &crate::data::Pack, r: &crate::solver::PackRig| {
            r.motors.iter().all(|m| {
                pack.motors.iter().any(|x| {
                    x.name == m.name && (x.thrust_n as f64 - m.thrust_kn * 1e3).abs() < 0.5
                })
            })
        };
        canopy && pack(c.primary(), &rig.primary) && pack(c.sustainer(), &rig.sustainer)
    }

    /// Keep what passed: every passing row of the previous chart `old` whose weights
    /// `rows` do not all pass is tried with its own rig, over its own range, confirmed
    /// on this chart's stream like any rig ([`Designer::back`]); where it passes it goes
    /// back into the chart, the rows it overlaps trimmed around it and confirmed again
    /// ([`Designer::put_back`]). The rows and what became of each previous row tried.
    pub(super) fn keep_what_passed(
        &self,
        rows: Vec<Row>,
        old: &[(RiggingRow, Verdict)],
        settings: &FieldSettings,
    ) -> (Vec<Row>, Vec<Kept>) {
        let mut rows = rows;
        let mut kept: Vec<Kept> = Vec::new();
        // A second pass for the rigs a neighbour's piece stood in the way of: the
        // neighbour may have been put back since, on the boundary the two shared.
        for pass in 0..2 {
            for (rig, verdict) in old {
                if *verdict != Verdict::Pass {
                    continue;
                }
                let range = (rig.from_kg, rig.to_kg);
                let earlier = kept.iter().position(|k| (k.from_kg, k.to_kg) == range);
                if pass == 1
                    && !earlier.is_some_and(|i| {
                        matches!(
                            kept[i].outcome,
                            KeptOutcome::TooNarrow | KeptOutcome::WidenedNotConfirmed(..)
                        )
                    })
                {
                    continue;
                }
                if rows
                    .iter()
                    .filter(|r| overlaps(r, range))
                    .all(|r| r.result.verdict == Verdict::Pass)
                {
                    // Passed by the design's own rows (or by a neighbour put back).
                    if let Some(i) = earlier {
                        kept.remove(i);
                    }
                    continue;
                }
                let outcome = match self.back(&rows, rig, settings) {
                    Ok(back) => {
                        // Over its range, or that range widened over a neighbour's sliver.
                        let over = (back.row.result.row.from_kg, back.row.result.row.to_kg);
                        rows = self.put_back(rows, back, over);
                        KeptOutcome::Kept
                    }
                    Err(lost) => lost,
                };
                let k = Kept {
                    from_kg: range.0,
                    to_kg: range.1,
                    outcome,
                };
                match earlier {
                    Some(i) => kept[i] = k,
                    None => kept.push(k),
                }
            }
        }
        (rows, kept)
    }

    /// The previous chart's `rig`, confirmed on this chart's stream to go back into
    /// `rows`, or why it does not: its canopy or motors changed, its settings are not
    /// the chart's (`settings`), it would leave a piece of a row it overlaps narrower
    /// than the floor, or its confirmation does not pass.
    fn back(
        &self,
        rows: &[Row],
        rig: &RiggingRow,
        settings: &FieldSettings,
    ) -> Result<Back, KeptOutcome> {
        if !self.in_catalogue(rig) {
            return Err(KeptOutcome::CatalogueChanged);
        }
        if !settings.probe_lengths_m.contains(&rig.probe_length_m)
            || !settings.delays_s.contains(&rig.delay_s)
        {
            return Err(KeptOutcome::SettingsBudget);
        }
        // The pieces of the overlapping rows left either side of the old range; a
        // piece narrower than the scale tells apart is taken into the kept rig's range
        // (which its confirmation then covers), once a side.
        let (mut a, mut b) = (rig.from_kg, rig.to_kg);
        let mut pieces = pieces_around(rows, a, b);
        if let Some(&(_, f, _)) = pieces
            .iter()
            .find(|&&(_, f, t)| t <= a && !self.floor.allows(f, t))
        {
            a = f;
        }
        if let Some(&(_, _, t)) = pieces
            .iter()
            .find(|&&(_, f, t)| f >= b && !self.floor.allows(f, t))
        {
            b = t;
        }
        if (a, b) != (rig.from_kg, rig.to_kg) {
            pieces = pieces_around(rows, a, b);
        }
        if a < b && !self.floor.allows(a, b)
            || pieces.iter().any(|&(_, f, t)| !self.floor.allows(f, t))
        {
            return Err(KeptOutcome::TooNarrow);
        }
        let widened = RiggingRow {
            from_kg: a,
            to_kg: b,
            ..rig.clone()
        };
        let result = self.confirm_continued(&widened);
        if result.verdict != Verdict::Pass {
            return Err(if (a, b) == (rig.from_kg, rig.to_kg) {
                KeptOutcome::NotConfirmed(result.verdict)
            } else {
                KeptOutcome::WidenedNotConfirmed(result.verdict, a, b)
            });
        }
        let design = kept_record(rig, &widened, &result, &self.judge.acceptance.criteria);
        Ok(Back {
            row: Row { design, result },
            pieces,
        })
    }

    /// `rows` with `back` (over `range`) in its place: the rows it overlaps replaced by
    /// their pieces either side of it, each confirmed again; in mass order.
    fn put_back(&self, rows: Vec<Row>, back: Back, range: (f64, f64)) -> Vec<Row> {
        let b = range.1;
        let Back { row, pieces } = back;
        let mut back = Some(row);
        let mut next: Vec<Row> = Vec::new();
        for (i, r) in rows.into_iter().enumerate() {
            if !overlaps(&r, range) {
                if r.result.row.from_kg >= b {
                    next.extend(back.take());
                }
                next.push(r);
                continue;
            }
            for &(_, f, t) in pieces.iter().filter(|p| p.0 == i) {
                if f >= b {
                    next.extend(back.take());
                }
                next.push(self.trimmed(&r, f, t));
            }
        }
        next.extend(back);
        next.sort_by(|x, y| x.result.row.from_kg.total_cmp(&y.result.row.from_kg));
        next
    }

    /// `r` trimmed to `from`–`to` kg around a kept rig, confirmed again.
    fn trimmed(&self, r: &Row, from: f64, to: f64) -> Row {
        let trimmed = RiggingRow {
            from_kg: from,
            to_kg: to,
            ..r.result.row.clone()
        };
        let again = self.confirm(&trimmed);
        let mut design = r.design.clone();
        design.changes.push(RowChange::Trimmed(from, to));
        design.verdict = again.verdict;
        design.margins = margins(&again, &self.judge.acceptance.criteria);
        Row {
            design,
            result: again,
        }
    }
}

/// A previous chart's rig confirmed to go back into the chart: its row, and the pieces
/// of the rows it overlaps left either side of its range (each the index of its row
/// and its range, kg).
struct Back {
    row: Row,
    pieces: Vec<(usize, f64, f64)>,
}

/// The pieces of the rows of `rows` overlapping `a`–`b` kg left either side of it:
/// each the index of its row and its range, kg.
fn pieces_around(rows: &[Row], a: f64, b: f64) -> Vec<(usize, f64, f64)> {
    rows.iter()
        .enumerate()
        .filter(|(_, r)| overlaps(r, (a, b)))
        .flat_map(|(i, r)| {
            let (f, t) = (r.result.row.from_kg, r.result.row.to_kg);
            [(i, f, a.min(t)), (i, b.max(f), t)]
        })
        .filter(|&(_, f, t)| t > f)
        .collect()
}

/// Whether `r` overlaps the loads `range` (kg).
fn overlaps(r: &Row, (a, b): (f64, f64)) -> bool {
    r.result.row.from_kg < b && r.result.row.to_kg > a
}

/// The record of a previous chart's `rig`, over the loads of `row` (its range, or
/// that range widened over a neighbour's sliver), confirmed again as `result` on this
/// chart's stream, judged by `criteria`: not searched, its figures are the
/// confirmation's.
fn kept_record(
    rig: &RiggingRow,
    row: &RiggingRow,
    result: &RowResult,
    criteria: &[Criterion],
) -> DesignedRow {
    let cases: u64 = result.temperatures.iter().map(|t| t.cases_run()).sum();
    let mut back = DesignedRow::new(
        row,
        result,
        criteria,
        // Not searched: its figures are the confirmation's.
        result.deciding().map_or(
            SearchFigures {
                verdict: result.verdict,
                excess: 0.0,
                worst_temperature_k: 0.0,
                cases: 0,
            },
            |d| SearchFigures {
                verdict: result.verdict,
                excess: d.fraction - d.max_fraction,
                worst_temperature_k: d.temperature_k,
                cases: d.cases,
            },
        ),
        Spending {
            confirmation_cases: cases,
            confirmations: 1,
            ..Spending::default()
        },
    );
    back.changes.push(RowChange::Kept(rig.from_kg, rig.to_kg));
    if (row.from_kg, row.to_kg) != (rig.from_kg, rig.to_kg) {
        back.changes
            .push(RowChange::Widened(row.from_kg, row.to_kg));
    }
    back
}
