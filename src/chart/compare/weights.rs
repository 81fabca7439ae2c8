//! The weight-by-weight comparison: every stretch between two boundaries of either
//! chart, judged by the rows of each that hold it.

use super::rig_words;
use crate::chart::model::{ChangeKind, ChangeLine};
use crate::output::wording::MassRange;
use crate::solver::RiggingRow;
use crate::verdict::validate::Verdict;

/// One row of either chart as the weight comparison reads it: its range, number,
/// verdict and rig (parachutes, packs, probe, delay in words).
pub(super) struct Span {
    from_kg: f64,
    to_kg: f64,
    row: usize,
    pass: bool,
    verdict: Verdict,
    rig: String,
}

pub(super) fn span(row: &RiggingRow, number: usize, verdict: Verdict) -> Span {
    let [p, pr, s] = rig_words(row);
    Span {
        from_kg: row.from_kg,
        to_kg: row.to_kg,
        row: number,
        pass: verdict == Verdict::Pass,
        verdict,
        rig: format!(
            "{p}; {pr}; {s}; probe {:.2} m, delay {:.2} s",
            row.probe_length_m, row.delay_s
        ),
    }
}

/// The weights whose instruction or rig changed, compared weight by weight over what
/// both charts cover: every stretch between two boundaries of either chart, joined
/// where neighbours changed alike; and the kilograms not passing before and after.
pub(super) fn weight_changes(old: &[Span], new: &[Span]) -> (Vec<ChangeLine>, [f64; 2]) {
    let mut cuts: Vec<f64> = old
        .iter()
        .chain(new)
        .flat_map(|s| [s.from_kg, s.to_kg])
        .collect();
    cuts.sort_by(f64::total_cmp);
    cuts.dedup_by(|a, b| (*a - *b).abs() < 1e-9);
    let at = |spans: &[Span], kg: f64| spans.iter().position(|s| s.from_kg <= kg && kg <= s.to_kg);
    // (from, to, kind, old row, new row) per stretch, joined.
    let mut runs: Vec<(f64, f64, ChangeKind, usize, usize)> = Vec::new();
    let mut not = [0.0, 0.0];
    for w in cuts.windows(2) {
        let mid = 0.5 * (w[0] + w[1]);
        let (Some(i), Some(j)) = (at(old, mid), at(new, mid)) else {
            continue;
        };
        let (o, n) = (&old[i], &new[j]);
        let width = w[1] - w[0];
        if !o.pass {
            not[0] += width;
        }
        if !n.pass {
            not[1] += width;
        }
        let kind = match (o.pass, n.pass) {
            (true, false) => ChangeKind::WeightLost,
            (false, true) => ChangeKind::WeightGained,
            (true, true) if o.rig != n.rig => ChangeKind::WeightRigChanged,
            _ => continue,
        };
        match runs.last_mut() {
            Some(r) if r.2 == kind && (r.1 - w[0]).abs() < 1e-9 && r.3 == i && r.4 == j => {
                r.1 = w[1];
            }
            _ => runs.push((w[0], w[1], kind, i, j)),
        }
    }
    let lines = runs
        .into_iter()
        .map(|(from, to, kind, i, j)| {
            let (o, n) = (&old[i], &new[j]);
            let detail = match kind {
                ChangeKind::WeightRigChanged => format!(
                    "PASS in both; rig {} (previous row {}) → {} (row {})",
                    o.rig, o.row, n.rig, n.row
                ),
                _ => format!(
                    "{} → {} (previous row {}, row {})",
                    o.verdict.label(),
                    n.verdict.label(),
                    o.row,
                    n.row
                ),
            };
            // Where nothing better is known (a design's own reasons replace it), what
            // the two charts themselves tell.
            let reason = (kind == ChangeKind::WeightLost).then(|| {
                if o.rig == n.rig {
                    format!(
                        "the same rig, {} when judged again (the data or the runs differ)",
                        n.verdict.label()
                    )
                } else {
                    format!("the rig changed: {} → {}", o.rig, n.rig)
                }
            });
            ChangeLine {
                kind,
                row: n.row,
                range: MassRange::row(from, to),
                detail,
                verdicts: (kind != ChangeKind::WeightRigChanged).then_some((o.verdict, n.verdict)),
                reason,
            }
        })
        .collect();
    (lines, not)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn span_of(from: f64, to: f64, row: usize, pass: bool, rig: &str) -> Span {
        Span {
            from_kg: from,
            to_kg: to,
            row,
            pass,
            verdict: if pass { Verdict::Pass } else { Verdict::Fail },
            rig: rig.into(),
        }
    }

    #[test]
    fn weights_are_compared_weight_by_weight_across_unlike_rows() {
        // Before: 1000–1100 PASS (rig a), 1100–1200 FAIL. After: 1000–1050 PASS (rig
        // a), 1050–1150 FAIL, 1150–1200 PASS (rig b).
        let old = [
            span_of(1000.0, 1100.0, 1, true, "a"),
            span_of(1100.0, 1200.0, 2, false, "a"),
        ];
        let new = [
            span_of(1000.0, 1050.0, 1, true, "a"),
            span_of(1050.0, 1150.0, 2, false, "a"),
            span_of(1150.0, 1200.0, 3, true, "b"),
        ];
        let (lines, not) = weight_changes(&old, &new);
        let got: Vec<(ChangeKind, f64, f64)> = lines
            .iter()
            .map(|l| (l.kind, l.range.from_kg, l.range.to_kg))
            .collect();
        assert_eq!(
            got,
            [
                (ChangeKind::WeightLost, 1050.0, 1100.0),
                (ChangeKind::WeightGained, 1150.0, 1200.0),
            ]
        );
        assert_eq!(not, [100.0, 100.0]);
        // The same rows on another rig: rigged otherwise, nothing lost or gained.
        let (lines, not) = weight_changes(&old[..1], &[span_of(1000.0, 1100.0, 1, true, "b")]);
        assert_eq!(lines.len(), 1);
        assert_eq!(lines[0].kind, ChangeKind::WeightRigChanged);
        assert_eq!(not, [0.0, 0.0]);
    }
}
