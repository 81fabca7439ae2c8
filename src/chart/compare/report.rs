//! The change report for people: its sections, its one-sentence summary and its text
//! for the terminal, as stdout and the PDF print them.

use crate::chart::model::{ChangeKind, ChangeLine, Changes};
use crate::output::wording;
use crate::verdict::validate::Verdict;

/// One heading of the change report and its entries.
#[derive(Debug, Clone, PartialEq)]
pub struct Section {
    /// "Verdicts changed (2 rows)".
    pub heading: String,
    /// (title, detail) pairs: "Row 5 · 6,363–6,749 lb (2,886–3,061 kg)", "PASS → FAIL".
    pub entries: Vec<(String, String)>,
}

/// "Row 5 · 6,363–6,749 lb (2,886–3,061 kg)": pounds first, as the chart's columns.
fn row_title(c: &ChangeLine) -> String {
    let range = c.range;
    let which = if c.kind == ChangeKind::Removed {
        "Previous row"
    } else {
        "Row"
    };
    format!("{which} {} · {} ({})", c.row, range.lb(), range.kg())
}

fn rows_noun(n: usize) -> &'static str {
    if n == 1 {
        "row"
    } else {
        "rows"
    }
}

/// The lines of `changes` of one kind, in their order.
fn of_kind(changes: &Changes, kind: ChangeKind) -> Vec<&ChangeLine> {
    changes.lines.iter().filter(|l| l.kind == kind).collect()
}

/// One entry a line: its row's title and its detail.
fn row_entries(lines: &[&ChangeLine]) -> Vec<(String, String)> {
    lines
        .iter()
        .map(|l| (row_title(l), l.detail.clone()))
        .collect()
}

/// The report of `changes` for people, most important first, as stdout and the PDF
/// print it: the weights whose instruction or rig changed, the causes (data, runs),
/// then verdicts, rigs (rows with the same change together), rows added or removed,
/// and estimates.
pub fn sections(changes: &Changes) -> Vec<Section> {
    let mut out = weight_sections(changes);
    out.extend(cause_section("The data differ", &changes.data));
    out.extend(cause_section("The runs differ", &changes.runs));
    let verdicts = of_kind(changes, ChangeKind::ResultChanged);
    if !verdicts.is_empty() {
        out.push(Section {
            heading: format!(
                "Verdicts changed ({} {})",
                verdicts.len(),
                rows_noun(verdicts.len())
            ),
            entries: row_entries(&verdicts),
        });
    }
    out.extend(rig_section(&of_kind(changes, ChangeKind::RigChanged)));
    let mut added = of_kind(changes, ChangeKind::Added);
    added.extend(of_kind(changes, ChangeKind::Removed));
    if !added.is_empty() {
        out.push(Section {
            heading: "Rows added or removed".into(),
            entries: row_entries(&added),
        });
    }
    let moved = of_kind(changes, ChangeKind::ExceedanceMoved);
    if !moved.is_empty() {
        out.push(Section {
            heading: format!(
                "Estimates beyond both 95 % intervals ({} {})",
                moved.len(),
                rows_noun(moved.len())
            ),
            entries: row_entries(&moved),
        });
    }
    out
}

/// The weights that no longer pass, that now pass and that pass on another rig, a
/// section each (with the kilograms it covers) where there are any: each entry a
/// weight range in kg and lb.
fn weight_sections(changes: &Changes) -> Vec<Section> {
    let mut out = Vec::new();
    for (kind, heading) in [
        (
            ChangeKind::WeightLost,
            "Weights that passed and no longer pass",
        ),
        (
            ChangeKind::WeightGained,
            "Weights that did not pass and now pass",
        ),
        (
            ChangeKind::WeightRigChanged,
            "Weights passing in both, on another rig",
        ),
    ] {
        let lines = of_kind(changes, kind);
        if lines.is_empty() {
            continue;
        }
        out.push(Section {
            heading: format!("{heading} ({} kg)", wording::mass(kg_of(&lines))),
            entries: lines
                .iter()
                .map(|l| {
                    let detail = match &l.reason {
                        Some(why) => format!("{}; why: {why}", l.detail),
                        None => l.detail.clone(),
                    };
                    (format!("{} ({})", l.range.kg(), l.range.lb()), detail)
                })
                .collect(),
        });
    }
    out
}

/// The causes `causes` under `heading`, entries without a title; `None` when there
/// are none.
fn cause_section(heading: &str, causes: &[String]) -> Option<Section> {
    (!causes.is_empty()).then(|| Section {
        heading: heading.into(),
        entries: causes.iter().map(|d| (String::new(), d.clone())).collect(),
    })
}

/// The rows whose rig changed, rows with the same change one entry ("Rows 1–12, 15",
/// "probe 3.42 → 3.60 m"); `None` when no rig changed.
fn rig_section(rigs: &[&ChangeLine]) -> Option<Section> {
    if rigs.is_empty() {
        return None;
    }
    let mut groups: Vec<(String, Vec<&ChangeLine>)> = Vec::new();
    for &l in rigs {
        match groups.iter_mut().find(|(d, _)| *d == l.detail) {
            Some((_, ls)) => ls.push(l),
            None => groups.push((l.detail.clone(), vec![l])),
        }
    }
    let entries = groups
        .into_iter()
        .map(|(detail, ls)| {
            let title = match ls.as_slice() {
                [one] => row_title(one),
                many => {
                    let numbers: Vec<usize> = many.iter().map(|l| l.row).collect();
                    format!("Rows {}", wording::number_list(&numbers))
                }
            };
            (title, detail)
        })
        .collect();
    Some(Section {
        heading: format!("Rigs changed ({} {})", rigs.len(), rows_noun(rigs.len())),
        entries,
    })
}

/// The change report in one sentence, directions stated: "Verdicts: 2 rows PASS →
/// FAIL, 1 FAIL → PASS. Rigs: 12 rows changed. Estimates: 3 rows moved beyond both
/// 95 % intervals."
pub fn summary(changes: &Changes) -> String {
    let weights = weights_summary(changes);
    if changes.lines.is_empty() {
        return format!("{weights} No row changed: same rigs, same verdicts, and no estimate moved beyond both 95 % intervals.");
    }
    let count = |kind: ChangeKind| changes.lines.iter().filter(|l| l.kind == kind).count();
    let mut parts = Vec::new();
    let mut directions: Vec<((Verdict, Verdict), usize)> = Vec::new();
    for l in &changes.lines {
        if let Some(pair) = l.verdicts {
            match directions.iter_mut().find(|(p, _)| *p == pair) {
                Some((_, n)) => *n += 1,
                None => directions.push((pair, 1)),
            }
        }
    }
    // Towards not passing first: those are the rows a rigger must stop using.
    directions.sort_by_key(|((was, now), _)| (*now == Verdict::Pass, *was != Verdict::Pass));
    if !directions.is_empty() {
        let words: Vec<String> = directions
            .iter()
            .enumerate()
            .map(|(k, ((was, now), n))| {
                let noun = if k == 0 {
                    format!(" {}", rows_noun(*n))
                } else {
                    String::new()
                };
                format!("{n}{noun} {} → {}", was.label(), now.label())
            })
            .collect();
        parts.push(format!("Verdicts: {}.", words.join(", ")));
    }
    let rigs = count(ChangeKind::RigChanged);
    if rigs > 0 {
        parts.push(format!("Rigs: {rigs} {} changed.", rows_noun(rigs)));
    }
    let (added, removed) = (count(ChangeKind::Added), count(ChangeKind::Removed));
    if added + removed > 0 {
        parts.push(format!("Rows: {added} added, {removed} removed."));
    }
    let moved = count(ChangeKind::ExceedanceMoved);
    if moved > 0 {
        parts.push(format!(
            "Estimates: {moved} {} moved beyond both 95 % intervals.",
            rows_noun(moved)
        ));
    }
    format!("{weights} {}", parts.join(" "))
}

/// The kilograms the lines cover.
fn kg_of(lines: &[&ChangeLine]) -> f64 {
    lines.iter().map(|l| l.range.to_kg - l.range.from_kg).sum()
}

/// The kilograms that no longer pass, that now pass, and the kilograms not passing
/// before and after: "Weights: 58 kg no longer pass, 312 kg now pass; not passing
/// 546 → 292 kg."
pub fn weights_summary(changes: &Changes) -> String {
    let (lost, gained) = (
        kg_of(&of_kind(changes, ChangeKind::WeightLost)),
        kg_of(&of_kind(changes, ChangeKind::WeightGained)),
    );
    let [before, after] = changes.kg_not_passing;
    let moved = match (lost > 0.0, gained > 0.0) {
        (false, false) => "no weight changed its instruction".to_string(),
        (true, false) => format!("{} kg no longer pass", wording::mass(lost)),
        (false, true) => format!("{} kg now pass", wording::mass(gained)),
        (true, true) => format!(
            "{} kg no longer pass, {} kg now pass",
            wording::mass(lost),
            wording::mass(gained)
        ),
    };
    format!(
        "Weights: {moved}; not passing {} → {} kg.",
        wording::mass(before),
        wording::mass(after)
    )
}

/// The weights that passed in the previous chart and do not in this one, in words
/// for a failing gate ("2,575–2,633 kg, 23,848–24,352 kg"); `None` when none.
pub fn weights_lost(changes: &Changes) -> Option<String> {
    let lost: Vec<String> = changes
        .lines
        .iter()
        .filter(|l| l.kind == ChangeKind::WeightLost)
        .map(|l| l.range.kg())
        .collect();
    (!lost.is_empty()).then(|| lost.join(", "))
}

/// The most weight ranges the short report names under "now pass"; the rest are
/// counted (every range: changes.csv, the change page, `--explain`).
pub const BRIEF_GAINED: usize = 8;

/// The change report as text for the terminal: the summary, then every section with
/// `full`; else the summary, every weight that no longer passes (with its reason), the
/// first `BRIEF_GAINED` (8) that now pass, the causes, and where the rest is.
pub fn report_text(changes: &Changes, full: bool) -> String {
    let mut s = format!(
        "Changes against the previous chart, {}:\n  {}\n",
        changes.against,
        summary(changes)
    );
    let write = |s: &mut String, sec: &Section, most: usize| {
        *s += &format!("\n  {}:\n", sec.heading);
        for (title, detail) in sec.entries.iter().take(most) {
            if title.is_empty() {
                *s += &format!("    {detail}\n");
            } else {
                *s += &format!("    {title}: {detail}\n");
            }
        }
        if sec.entries.len() > most {
            *s += &format!("    … and {} more\n", sec.entries.len() - most);
        }
    };
    if full {
        for sec in sections(changes) {
            write(&mut s, &sec, usize::MAX);
        }
        return s;
    }
    let weights = weight_sections(changes);
    let lost = of_kind(changes, ChangeKind::WeightLost);
    let gained = of_kind(changes, ChangeKind::WeightGained);
    let mut it = weights.iter();
    if !lost.is_empty() {
        if let Some(sec) = it.next() {
            write(&mut s, sec, usize::MAX);
        }
    }
    if !gained.is_empty() {
        if let Some(sec) = it.next() {
            write(&mut s, sec, BRIEF_GAINED);
        }
    }
    for sec in cause_section("The data differ", &changes.data)
        .iter()
        .chain(cause_section("The runs differ", &changes.runs).iter())
    {
        write(&mut s, sec, usize::MAX);
    }
    if !changes.lines.is_empty() {
        let same = kg_of(&of_kind(changes, ChangeKind::WeightRigChanged));
        let rigs = if same > 0.0 {
            format!("{} kg pass in both on another rig; ", wording::mass(same))
        } else {
            String::new()
        };
        s += &format!(
            "\n  {rigs}every change, weight by weight and row by row: changes.csv, the chart's change page, or --explain.\n"
        );
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::chart::compare::line;
    use crate::output::wording::MassRange;

    fn change(kind: ChangeKind, row: usize, detail: &str) -> ChangeLine {
        let r = MassRange::row(1000.0 + 100.0 * row as f64, 1100.0 + 100.0 * row as f64);
        let mut l = line(kind, row, r, detail.to_string());
        if kind == ChangeKind::ResultChanged {
            let (a, b) = detail.split_once(" → ").unwrap_or(("PASS", "FAIL"));
            let v = |s: &str| match s {
                "PASS" => Verdict::Pass,
                "FAIL" => Verdict::Fail,
                _ => Verdict::Undecided,
            };
            l.verdicts = Some((v(a), v(b)));
        }
        l
    }

    fn changes(lines: Vec<ChangeLine>) -> Changes {
        Changes {
            against: "the solver's chart of data 0123456789ab (validation.json)".into(),
            data: vec!["system.json: probe length 3.42 → 3.60 m".into()],
            runs: Vec::new(),
            lines,
            kg_not_passing: [0.0, 0.0],
        }
    }

    #[test]
    fn the_summary_states_the_direction_of_every_verdict_change() {
        let c = changes(vec![
            change(ChangeKind::ResultChanged, 2, "FAIL → PASS"),
            change(ChangeKind::ResultChanged, 5, "PASS → FAIL"),
            change(ChangeKind::ResultChanged, 7, "PASS → FAIL"),
            change(ChangeKind::RigChanged, 5, "probe 3.42 → 3.60 m"),
        ]);
        let s = summary(&c);
        assert!(
            s.starts_with("Weights: no weight changed its instruction; not passing 0 → 0 kg. Verdicts: 2 rows PASS → FAIL, 1 FAIL → PASS."),
            "{s}"
        );
        assert!(s.contains("Rigs: 1 row changed."), "{s}");
    }

    #[test]
    fn the_report_puts_causes_and_verdicts_before_rigs_and_groups_equal_rig_changes() {
        let mut lines: Vec<ChangeLine> = (1..=12)
            .map(|i| change(ChangeKind::RigChanged, i, "probe 3.42 → 3.60 m"))
            .collect();
        lines.push(change(ChangeKind::ResultChanged, 9, "PASS → FAIL"));
        let text = report_text(&changes(lines), true);
        let at = |what: &str| text.find(what).unwrap_or(usize::MAX);
        assert!(
            at("probe length 3.42 → 3.60 m") < at("Verdicts changed"),
            "{text}"
        );
        assert!(at("Verdicts changed") < at("Rigs changed"), "{text}");
        assert!(
            text.contains("Rows 1–12: probe 3.42 → 3.60 m"),
            "one entry for the twelve rows: {text}"
        );
        assert_eq!(text.matches("probe 3.42 → 3.60 m").count(), 1, "{text}");
    }

    #[test]
    fn the_short_report_keeps_every_lost_weight_and_points_to_the_rest() {
        let mut lines: Vec<ChangeLine> = (1..=3)
            .map(|i| change(ChangeKind::WeightLost, i, "PASS → FAIL"))
            .collect();
        lines.extend((10..=20).map(|i| change(ChangeKind::WeightGained, i, "FAIL → PASS")));
        lines.extend((30..=40).map(|i| change(ChangeKind::RigChanged, i, "probe 3.42 → 3.60 m")));
        lines.push(change(ChangeKind::WeightRigChanged, 50, "PASS in both"));
        let c = changes(lines);
        let short = report_text(&c, false);
        // Each of the three lost ranges by itself, all of them: they are what stops a
        // handbook's build.
        assert_eq!(short.matches(": PASS → FAIL").count(), 3, "{short}");
        // Eleven gained: the first BRIEF_GAINED named, the rest counted.
        assert_eq!(
            short.matches(": FAIL → PASS").count(),
            BRIEF_GAINED,
            "{short}"
        );
        assert!(
            short.contains(&format!("… and {} more", 11 - BRIEF_GAINED)),
            "{short}"
        );
        assert!(!short.contains("Rigs changed"), "{short}");
        assert!(
            short.contains("100 kg pass in both on another rig"),
            "{short}"
        );
        assert!(
            short.contains("changes.csv, the chart's change page, or --explain"),
            "{short}"
        );
        // The summary line still counts everything, and the full report names it all.
        assert!(short.contains("Rigs: 11 rows changed."), "{short}");
        let full = report_text(&c, true);
        assert_eq!(full.matches(": FAIL → PASS").count(), 11, "{full}");
        assert!(full.contains("Rows 30–40: probe 3.42 → 3.60 m"), "{full}");
    }
}
