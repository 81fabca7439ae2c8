//! `chart --compare OLD` and `design --compare OLD`: what changed against a previous
//! chart's `validation.json`, most important first — rows whose verdict changed, rows
//! whose rig changed, rows added or removed, then rows whose estimate against an
//! acceptance criterion moved beyond both 95 % intervals (the old estimate outside the
//! new interval and the new outside the old). Statistics that are not criteria
//! (P(Vi > 3) where only 3.5 m/s is judged) are never reported as changes.
//!
//! Like is compared with like: a chart of the solver's rigs with another such chart, a
//! designed chart with a designed one ([`ChartKind`], read from the old chart by
//! [`crate::chart::identity`], which also names it without the machine's paths); the
//! rows of one kind set against the other's would report the design itself as changes.
//!
//! With the changes come their causes: what differs in the data the two charts were
//! made from (the files whose SHA-256 differ; the canopies and motors added, removed or
//! changed, from the catalogues the charts record, e.g. "primary thrust 10 → 12 kN
//! (P-10)"; the quantities the rows show where a chart records none), and how the runs
//! differ (case counts, seeds), since estimates from different case counts or seeds
//! differ by sampling noise alone.
//!
//! Rows are matched by mass range. Because each row's random numbers are seeded from
//! its mass range, an unchanged rig run with the same seed and cases reproduces its
//! statistics exactly, so a change reported between such runs is a change of the inputs.
//!
//! `compare/weights.rs` compares weight by weight; `compare/report.rs` puts the changes
//! in words for people: the sections, the summary and the terminal's text.

mod report;
mod weights;

pub use crate::chart::identity::{ChartKind, ChartName};
use crate::chart::model::{ChangeKind, ChangeLine, Changes, Chart};
pub use crate::chart::record::NotAChart;
use crate::chart::record::{Record, RecordCriterion, RecordRow};
use crate::data::{PARACHUTES_FILE, PRIMARY_MOTORS_FILE, SUSTAINER_MOTORS_FILE, SYSTEM_FILE};
use crate::output::wording::{self, percent_interval, MassRange};
use crate::solver::{row_number, PackRig, RiggingRow};
use crate::verdict::validate::{RowResult, Verdict};
pub use report::{report_text, sections, summary, weights_lost, weights_summary, Section};
use weights::{span, weight_changes, Span};

/// Two charts of different kinds ([`ChartKind`]), which are not compared row by row.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
#[error("the previous chart is a {} chart and this one a {} chart: their rows are not compared", .previous.label(), .new.label())]
pub struct UnlikeCharts {
    /// The previous chart's kind.
    pub previous: ChartKind,
    /// This chart's kind.
    pub new: ChartKind,
}

/// A previous chart read for comparison: its `validation.json` and its name.
#[derive(Debug)]
pub struct Previous {
    report: Record,
    name: ChartName,
}

impl Previous {
    /// The previous chart whose `validation.json` has the text `text` (`file` names it
    /// in messages), its kind and name as [`ChartName::of_record`] finds them
    /// (`design_record_beside`: its set holds `design.json`).
    ///
    /// # Errors
    /// `text` is not a retrorig validation.json.
    pub fn parse(
        text: &str,
        file: &str,
        design_record_beside: bool,
    ) -> Result<Previous, NotAChart> {
        let report = Record::parse(text, file)?;
        let name = ChartName::of_record(&report, file, design_record_beside);
        Ok(Previous { report, name })
    }

    /// The kind of chart it is.
    pub fn kind(&self) -> ChartKind {
        self.name.kind
    }

    /// Its name, without the machine's directories.
    pub fn name(&self) -> &ChartName {
        &self.name
    }

    /// Its rows: each rig as it recorded it and its verdict (what a design that
    /// replaces it starts from).
    pub fn rows(&self) -> Vec<(RiggingRow, Verdict)> {
        self.report
            .rows
            .iter()
            .map(|r| (r.row.clone(), r.verdict))
            .collect()
    }
}

/// Two charts' rows (each rig and its verdict, in mass order) compared weight by
/// weight: the weights whose instruction or rig changed, worst first (no longer
/// passing, now passing, rigged otherwise; lightest first within each), and the
/// kilograms not passing before and after over what both cover. What `compare` leads
/// with, for charts that are not written (a suggestion's chart against the chart it
/// would change).
pub fn weight_comparison(
    old: &[(RiggingRow, Verdict)],
    new: &[(RiggingRow, Verdict)],
) -> (Vec<ChangeLine>, [f64; 2]) {
    let spans = |rows: &[(RiggingRow, Verdict)]| -> Vec<Span> {
        rows.iter()
            .enumerate()
            .map(|(i, (r, v))| span(r, row_number(i), *v))
            .collect()
    };
    let (mut lines, kg) = weight_changes(&spans(old), &spans(new));
    lines.sort_by(|a, b| {
        rank(a.kind)
            .cmp(&rank(b.kind))
            .then(a.range.from_kg.total_cmp(&b.range.from_kg))
    });
    (lines, kg)
}

/// Give each weight of `lines` (a comparison's, [`Changes::lines`] or
/// [`weight_comparison`]'s) that no longer passes the first of `reasons` (each a range
/// of loads, kg, and why its weights were lost there) that overlaps it; a weight no
/// reason overlaps keeps the comparison's own.
pub fn give_reasons(lines: &mut [ChangeLine], reasons: &[(f64, f64, String)]) {
    for l in lines
        .iter_mut()
        .filter(|l| l.kind == ChangeKind::WeightLost)
    {
        let (a, b) = (l.range.from_kg, l.range.to_kg);
        if let Some((_, _, why)) = reasons.iter().find(|(f, t, _)| *f < b && *t > a) {
            l.reason = Some(why.clone());
        }
    }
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

fn line(kind: ChangeKind, row: usize, range: MassRange, detail: String) -> ChangeLine {
    ChangeLine {
        kind,
        row,
        range,
        detail,
        verdicts: None,
        reason: None,
    }
}

/// Where a change kind is listed: verdicts first, then rigs, rows added or removed,
/// then estimates.
fn rank(kind: ChangeKind) -> u8 {
    match kind {
        ChangeKind::WeightLost => 0,
        ChangeKind::WeightGained => 1,
        ChangeKind::WeightRigChanged => 2,
        ChangeKind::ResultChanged => 3,
        ChangeKind::RigChanged => 4,
        ChangeKind::Added => 5,
        ChangeKind::Removed => 6,
        ChangeKind::ExceedanceMoved => 7,
    }
}

/// Changes of `new` against the previous chart `previous`: most important first,
/// lightest row first within each kind, with the data and run differences that
/// explain them.
///
/// # Errors
/// [`UnlikeCharts`] when the two are not of the same [`ChartKind`].
pub fn compare(new: &Chart, previous: &Previous) -> Result<Changes, UnlikeCharts> {
    let kind = new.kind();
    if previous.kind() != kind {
        return Err(UnlikeCharts {
            previous: previous.kind(),
            new: kind,
        });
    }
    let old = &previous.report;
    let new_rows = &new.validation.rows;
    let mut out = row_changes(new, old);
    out.extend(removed_rows(old, new_rows));
    let before: Vec<Span> = old
        .rows
        .iter()
        .enumerate()
        .map(|(i, o)| span(&o.row, row_number(i), o.verdict))
        .collect();
    let after: Vec<Span> = new_rows
        .iter()
        .enumerate()
        .map(|(i, r)| span(&r.row, row_number(i), r.verdict))
        .collect();
    let (weights, kg_not_passing) = weight_changes(&before, &after);
    out.extend(weights);
    out.sort_by(|a, b| {
        rank(a.kind)
            .cmp(&rank(b.kind))
            .then(a.range.from_kg.total_cmp(&b.range.from_kg))
    });
    Ok(Changes {
        against: previous.name().to_string(),
        data: data_differences(new, old, kind),
        runs: run_differences(new, old),
        lines: out,
        kg_not_passing,
    })
}

/// The changes of each row of `new`, in row order: a row added where `old` has no row
/// of its range; else, against that row, its verdict, its rig and its estimates against
/// the acceptance criteria.
fn row_changes(new: &Chart, old: &Record) -> Vec<ChangeLine> {
    let limits: Vec<f64> = new
        .validation
        .criteria
        .criteria
        .iter()
        .map(|c| c.limit_mps)
        .collect();
    let mut out = Vec::new();
    for (i, r) in new.validation.rows.iter().enumerate() {
        let range = new
            .rows
            .get(i)
            .map_or_else(|| r.row.mass_range(), chart_range);
        let number = row_number(i);
        let Some(o) = old.rows.iter().find(|o| same_range(&o.row, &r.row)) else {
            let [p, pr, s] = rig_words(&r.row);
            out.push(line(
                ChangeKind::Added,
                number,
                range,
                format!("new row: {p}; {pr}; {s}; {}", r.verdict.label()),
            ));
            continue;
        };
        if o.verdict != r.verdict {
            let mut l = line(
                ChangeKind::ResultChanged,
                number,
                range,
                format!("{} → {}", o.verdict.label(), r.verdict.label()),
            );
            l.verdicts = Some((o.verdict, r.verdict));
            out.push(l);
        }
        let rig = rig_changes(&o.row, &r.row);
        if !rig.is_empty() {
            out.push(line(ChangeKind::RigChanged, number, range, rig.join("; ")));
        }
        let moved = estimate_moves(o, r, &limits);
        if !moved.is_empty() {
            out.push(line(
                ChangeKind::ExceedanceMoved,
                number,
                range,
                moved.join("; "),
            ));
        }
    }
    out
}

/// What differs between the rig of a row `was` and of the row `is` of the same range,
/// one phrase a setting ("probe 3.42 → 3.60 m").
fn rig_changes(was: &RiggingRow, is: &RiggingRow) -> Vec<String> {
    let (a, b) = (rig_words(was), rig_words(is));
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
    if differs(was.probe_length_m, is.probe_length_m) {
        rig.push(format!(
            "probe {:.2} → {:.2} m",
            was.probe_length_m, is.probe_length_m
        ));
    }
    if differs(was.delay_s, is.delay_s) {
        rig.push(format!("delay {:.2} → {:.2} s", was.delay_s, is.delay_s));
    }
    rig
}

/// The rows of `old` whose range no row of `new_rows` has, in row order.
fn removed_rows(old: &Record, new_rows: &[RowResult]) -> Vec<ChangeLine> {
    let n_old = old.rows.len();
    old.rows
        .iter()
        .enumerate()
        .filter(|(_, o)| !new_rows.iter().any(|r| same_range(&o.row, &r.row)))
        .map(|(i, o)| {
            line(
                ChangeKind::Removed,
                row_number(i),
                MassRange::of_row(o.row.from_kg, o.row.to_kg, i + 1 == n_old),
                format!(
                    "row removed (was row {}, {})",
                    row_number(i),
                    o.verdict.label()
                ),
            )
        })
        .collect()
}

/// The range a chart row prints.
fn chart_range(c: &crate::chart::model::ChartRow) -> MassRange {
    c.range
}

fn differs(a: f64, b: f64) -> bool {
    (a - b).abs() > 1e-9
}

/// An estimate that moved: temperature, old fraction and interval, new fraction and
/// interval.
#[derive(Debug, Clone, Copy)]
struct Move(f64, f64, [f64; 2], f64, [f64; 2]);

/// Estimates against the acceptance criteria (the limits `limits`) that moved beyond
/// both intervals: the new estimate outside the old interval and the old estimate
/// outside the new one (within either interval, two runs may differ by noise alone).
/// One phrase a criterion: where it went up or down, and the largest move in full:
/// "P(Vi > 3.5 m/s) up at 233, 288 K; most at 288 K: 1.77 % [1.41 %, 2.23 %] → …".
fn estimate_moves(o: &RecordRow, r: &RowResult, limits: &[f64]) -> Vec<String> {
    let mut out = Vec::new();
    for &limit in limits {
        let mut moves: Vec<Move> = Vec::new();
        for t in &r.temperatures {
            let k = t.summary.temperature_k;
            let Some(ot) = o.temperatures.iter().find(|x| x.temperature_k == k) else {
                continue;
            };
            let Some(e) = t.summary.exceedance.iter().find(|x| x.limit_mps == limit) else {
                continue;
            };
            let Some(oe) = ot.exceedance.iter().find(|x| x.limit_mps == limit) else {
                continue;
            };
            let new_outside_old = e.fraction < oe.ci95[0] || e.fraction > oe.ci95[1];
            let old_outside_new = oe.fraction < e.ci95[0] || oe.fraction > e.ci95[1];
            if new_outside_old && old_outside_new {
                moves.push(Move(k, oe.fraction, oe.ci95, e.fraction, e.ci95));
            }
        }
        let Some(most) = moves
            .iter()
            .max_by(|a, b| (a.3 - a.1).abs().total_cmp(&(b.3 - b.1).abs()))
            .copied()
        else {
            continue;
        };
        let what = format!("P(Vi > {} m/s)", wording::quantity(limit, 3));
        let full = format!(
            "{} → {}",
            percent_interval(most.1, most.2),
            percent_interval(most.3, most.4)
        );
        if moves.len() == 1 {
            out.push(format!("{what} at {} K: {full}", most.0));
            continue;
        }
        let temps = |up: bool| -> Vec<String> {
            moves
                .iter()
                .filter(|m| (m.3 > m.1) == up)
                .map(|m| m.0.to_string())
                .collect()
        };
        let mut ways = Vec::new();
        for (up, word) in [(true, "up"), (false, "down")] {
            let t = temps(up);
            if !t.is_empty() {
                ways.push(format!("{word} at {} K", t.join(", ")));
            }
        }
        out.push(format!(
            "{what} {}; most at {} K: {full}",
            ways.join(", "),
            most.0
        ));
    }
    out
}

/// Distinct `old → new` pairs of one quantity over the matched rows, in row order.
#[derive(Default)]
struct Pairs(Vec<(String, String)>);

impl Pairs {
    fn add(&mut self, old: String, new: String) {
        if old != new && !self.0.iter().any(|(a, b)| *a == old && *b == new) {
            self.0.push((old, new));
        }
    }

    /// "probe length 3.42 → 3.60 m", or `None` when nothing changed.
    fn words(&self, what: &str, unit: &str) -> Option<String> {
        if self.0.is_empty() {
            return None;
        }
        let pairs: Vec<String> = self
            .0
            .iter()
            .map(|(a, b)| format!("{a} → {b}{unit}"))
            .collect();
        Some(format!("{what} {}", pairs.join(", ")))
    }
}

/// What differs in the data of the two charts (both of `kind`), one entry per data
/// file whose hash differs, or, where both charts record their catalogues, one per
/// canopy or motor change in it ([`CatalogueRecord::changes_since`]): the quantities of
/// that file the rows show otherwise ("system.json: probe length 3.42 → 3.60 m"; the
/// probe lengths and delays of a designed chart are the design's, not the data's, and
/// are not read as the data's); empty when the data are the same.
fn data_differences(new: &Chart, old: &Record, kind: ChartKind) -> Vec<String> {
    let Some(op) = &old.provenance else {
        return vec!["the previous chart records no data files: causes cannot be named".into()];
    };
    let quantities = RowQuantities::of(new, old);
    let system = system_changes(new, old, kind, &quantities);
    let known = quantities.by_file(system);
    let now = &new.provenance.data_files;
    let mut names: Vec<&str> = now.iter().map(|f| f.name.as_str()).collect();
    for f in &op.data_files {
        if !names.contains(&f.name.as_str()) {
            names.push(f.name.as_str());
        }
    }
    let catalogues = old
        .catalogue
        .as_ref()
        .zip(new.validation.catalogue.as_ref());
    let mut out = Vec::new();
    for name in names {
        let was = op.data_files.iter().find(|f| f.name == name);
        let is = now.iter().find(|f| f.name == name);
        let what = match (was, is) {
            (Some(a), Some(b)) if a.sha256 == b.sha256 => continue,
            (None, _) => format!("{name}: new in this chart's data"),
            (_, None) => format!("{name}: not in this chart's data"),
            _ => match catalogues.filter(|_| CATALOGUE_FILES.contains(&name)) {
                Some((was, is)) => {
                    let lines = is.changes_since(was, name);
                    if lines.is_empty() {
                        format!("{name} changed, with the same names and quantities (its order or layout)")
                    } else {
                        out.extend(lines);
                        continue;
                    }
                }
                None => quantities_changed(name, &known),
            },
        };
        out.push(what);
    }
    out
}

/// A changed file `name` in the quantities of it the rows show (`known`, by file):
/// "system.json: probe length 3.42 → 3.60 m", or that none of them is recorded.
fn quantities_changed(name: &str, known: &[(&str, Vec<Option<String>>)]) -> String {
    let seen: Vec<String> = known
        .iter()
        .filter(|(n, _)| *n == name)
        .flat_map(|(_, q)| q.iter().flatten().cloned())
        .collect();
    if seen.is_empty() {
        format!("{name} changed (no quantity of it is recorded in validation.json)")
    } else {
        format!("{name}: {}", seen.join("; "))
    }
}

/// The quantities of the data that the matched rows of two charts show, each as its
/// distinct `old → new` pairs: probe length, delay, each pack's burn time and thrust
/// tolerance (primary, sustainer) where a row's pack has the same motors, the
/// parachutes' drag coefficient where a row has the same cluster.
#[derive(Default)]
struct RowQuantities {
    probe: Pairs,
    delay: Pairs,
    burn: [Pairs; 2],
    sigma: [Pairs; 2],
    drag: Pairs,
}

impl RowQuantities {
    /// The pairs over the rows of `new` that `old` has a row of the same range for.
    fn of(new: &Chart, old: &Record) -> RowQuantities {
        let mut q = RowQuantities::default();
        for r in &new.validation.rows {
            let Some(o) = old.rows.iter().find(|o| same_range(&o.row, &r.row)) else {
                continue;
            };
            q.probe.add(
                format!("{:.2}", o.row.probe_length_m),
                format!("{:.2}", r.row.probe_length_m),
            );
            q.delay.add(
                format!("{:.2}", o.row.delay_s),
                format!("{:.2}", r.row.delay_s),
            );
            for (k, (a, b)) in [
                (&o.row.primary, &r.row.primary),
                (&o.row.sustainer, &r.row.sustainer),
            ]
            .into_iter()
            .enumerate()
            {
                // A pack of the same motors whose burn time or tolerance differs: the
                // motors' data changed (another mix of motors has another mean).
                if same_motors(a, b) {
                    q.burn[k].add(
                        wording::quantity(a.burn_time_s, 3),
                        wording::quantity(b.burn_time_s, 3),
                    );
                    q.sigma[k].add(
                        wording::quantity(100.0 * a.thrust_sigma_frac, 2),
                        wording::quantity(100.0 * b.thrust_sigma_frac, 2),
                    );
                }
            }
            let (a, b) = (&o.row.parachutes, &r.row.parachutes);
            if a.canopy == b.canopy && a.count == b.count {
                q.drag.add(
                    format!("{} {}", a.canopy, wording::quantity(a.drag_coefficient, 3)),
                    wording::quantity(b.drag_coefficient, 3),
                );
            }
        }
        q
    }

    /// The changes of each data file in words, by file: `system`'s for system.json
    /// ([`system_changes`]), the drag coefficients for the parachutes, the burn times
    /// and thrust tolerances for each motor file.
    fn by_file(self, system: Vec<Option<String>>) -> Vec<(&'static str, Vec<Option<String>>)> {
        let [pb, sb] = self.burn;
        let [ps, ss] = self.sigma;
        vec![
            (SYSTEM_FILE, system),
            (
                PARACHUTES_FILE,
                vec![self.drag.words("drag coefficient", "")],
            ),
            (
                PRIMARY_MOTORS_FILE,
                vec![
                    pb.words("primary burn time", " s"),
                    ps.words("primary thrust tolerance (1 σ)", " %"),
                ],
            ),
            (
                SUSTAINER_MOTORS_FILE,
                vec![
                    sb.words("sustainer burn time", " s"),
                    ss.words("sustainer thrust tolerance (1 σ)", " %"),
                ],
            ),
        ]
    }
}

/// What differs in system.json between the two charts (both of `kind`): the probe
/// lengths and delays the rows show (`rows`; a chart of the solver's only), the
/// acceptance criteria, the envelope and the chart's mass range.
fn system_changes(
    new: &Chart,
    old: &Record,
    kind: ChartKind,
    rows: &RowQuantities,
) -> Vec<Option<String>> {
    let mut system = match kind {
        ChartKind::Solver => vec![
            rows.probe.words("probe length", " m"),
            rows.delay.words("delay", " s"),
        ],
        ChartKind::Designed => Vec::new(),
    };
    system.extend(criteria_change(new, old));
    system.extend(environment_change(new, old));
    if let (Some(lo), Some(hi)) = (old.min_mass_kg, old.max_mass_kg) {
        let v = &new.validation;
        if differs(lo, v.min_mass_kg) || differs(hi, v.max_mass_kg) {
            system.push(Some(format!(
                "chart range {} → {}",
                wording::span(lo, hi),
                MassRange::chart(v.min_mass_kg, v.max_mass_kg).kg()
            )));
        }
    }
    system
}

/// The data files whose canopies and motors a chart's catalogue records.
const CATALOGUE_FILES: [&str; 3] = [PARACHUTES_FILE, PRIMARY_MOTORS_FILE, SUSTAINER_MOTORS_FILE];

fn same_motors(a: &PackRig, b: &PackRig) -> bool {
    a.motors.len() == b.motors.len()
        && a.motors
            .iter()
            .zip(&b.motors)
            .all(|(x, y)| x.name == y.name && x.count == y.count)
}

fn criteria_change(new: &Chart, old: &Record) -> Option<Option<String>> {
    let oc = old.criteria.as_ref()?;
    let now: Vec<RecordCriterion> = new
        .validation
        .criteria
        .criteria
        .iter()
        .map(|c| RecordCriterion {
            limit_mps: c.limit_mps,
            max_fraction: c.max_fraction,
        })
        .collect();
    if now == oc.criteria {
        return None;
    }
    let words = |cs: &[RecordCriterion]| {
        cs.iter()
            .map(|c| wording::criterion(c.limit_mps, c.max_fraction))
            .collect::<Vec<_>>()
            .join(" and ")
    };
    Some(Some(format!(
        "acceptance criteria {} → {}",
        words(&oc.criteria),
        words(&now)
    )))
}

fn environment_change(new: &Chart, old: &Record) -> Vec<Option<String>> {
    let Some(oe) = &old.environment else {
        return Vec::new();
    };
    let e = &new.validation.environment;
    let list = |v: &[f64]| {
        v.iter()
            .map(|x| wording::quantity(*x, 2))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let span = |v: [f64; 2]| {
        format!(
            "{}–{}",
            wording::quantity(v[0], 2),
            wording::quantity(v[1], 2)
        )
    };
    let mut out = Vec::new();
    if oe.temperatures_k != e.temperatures_k {
        out.push(Some(format!(
            "validation temperatures {} → {} K",
            list(&oe.temperatures_k),
            list(&e.temperatures_k)
        )));
    }
    for (what, unit, a, b) in [
        ("altitude", " m", oe.altitude_m, e.altitude_m),
        ("wind", " m/s", oe.wind_mps, e.wind_mps),
        ("slope", "°", oe.slope_deg, e.slope_deg),
        ("swing", "°", oe.swing_deg, e.swing_deg),
    ] {
        if a != b {
            out.push(Some(format!("{what} {} → {}{unit}", span(a), span(b))));
        }
    }
    if oe.weighing_sd_rel != e.weighing_sd_rel {
        out.push(Some(format!(
            "weighing error {} → {}",
            crate::chart::build::weighing(oe.weighing_sd_rel),
            crate::chart::build::weighing(e.weighing_sd_rel)
        )));
    }
    out
}

/// How the two runs differ beyond their data: case counts, seeds, tool. Empty when
/// they ran alike.
fn run_differences(new: &Chart, old: &Record) -> Vec<String> {
    let Some(op) = &old.provenance else {
        return Vec::new();
    };
    let np = &new.provenance;
    let mut out = Vec::new();
    let cases = op.cases_per_row_temperature != np.cases_per_row_temperature;
    let seeds = op.seed != np.seed;
    if cases {
        out.push(format!(
            "different case counts: the previous chart ran {} cases per row and temperature, this one {}",
            wording::count(op.cases_per_row_temperature),
            wording::count(np.cases_per_row_temperature)
        ));
    }
    if seeds {
        out.push(format!(
            "different seeds: {} before, {} now",
            op.seed, np.seed
        ));
    }
    if cases || seeds {
        out.push(
            "so the estimates differ by sampling noise even where nothing else changed: an estimate is listed only where it moved beyond both 95 % intervals, and a verdict that changed on an unchanged rig and data may be noise".into(),
        );
    }
    if !op.tool_version.is_empty() && op.tool_version != np.tool_version {
        out.push(format!(
            "made by {} before, {} now",
            op.tool_version, np.tool_version
        ));
    }
    out
}
