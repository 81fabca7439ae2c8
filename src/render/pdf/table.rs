//! The chart table: cell text for each column, fitting cells to their widths
//! (squeezing slightly, then wrapping at " + " or spaces), pagination by height,
//! and drawing one page of rows with a repeated column header.

use crate::chart::model::{Chart, ChartRow, Deciding, Verdict, RIG};
use crate::data::JudgedOn;
use crate::output::wording;
use crate::render::layout::{Align, Column, ColumnKey, Layout, RowsPerPage, MM_PER_PT};

use super::canvas::{Canvas, Face, Metrics, Rgb, TextRun};
use super::RenderError;

/// Narrowest horizontal squeeze used before a cell wraps, percent.
const SQUEEZE_BEFORE_WRAP: f64 = 88.0;
/// Narrowest horizontal squeeze allowed at all, percent.
const MIN_SQUEEZE: f64 = 72.0;
/// Most lines a cell may wrap to.
const MAX_CELL_LINES: usize = 3;
/// Padding left and right inside a cell, mm.
pub(crate) const CELL_PAD_MM: f64 = 1.0;
/// Width of the black bar marking a row that does not pass, mm.
const MARK_WIDTH_MM: f64 = 1.6;
/// Space between that bar and the table's left edge, mm.
const MARK_GAP_MM: f64 = 0.8;

/// One line of a cell: text and horizontal squeeze (percent).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct CellLine {
    pub text: String,
    pub scale: f64,
}

/// A row with its cells fitted to the columns.
#[derive(Debug, Clone)]
pub(crate) struct FittedRow {
    /// Index into `doc.rows`.
    pub index: usize,
    /// One entry per layout column.
    pub cells: Vec<Vec<CellLine>>,
    /// For a row not to be rigged, the rig columns' one cell: the index of its first
    /// column and its width, mm (the instruction in place of the rig).
    pub span: Option<(usize, f64)>,
}

impl FittedRow {
    /// Lines of the tallest cell.
    pub(crate) fn lines(&self) -> usize {
        self.cells.iter().map(Vec::len).max().unwrap_or(1).max(1)
    }
}

/// Table geometry derived from the layout.
pub(crate) struct TableGeometry {
    pub font_pt: f64,
    pub row_h: f64,
    pub line_pitch: f64,
    pub header_h: f64,
    /// Height the rows of one page may take, mm.
    pub budget: f64,
}

impl TableGeometry {
    /// Geometry for `layout` with `room_mm` of page height for the rows.
    pub(crate) fn new(layout: &Layout, room_mm: f64) -> Self {
        let font_pt = layout.fonts.table;
        let line_pitch = font_pt * 1.2 * MM_PER_PT;
        Self {
            font_pt,
            row_h: layout.row_height_mm,
            line_pitch,
            header_h: 2.0 * line_pitch + 2.2,
            budget: room_mm + 1e-6,
        }
    }

    /// Height of a row of `lines` lines, mm.
    pub(crate) fn row_height(&self, lines: usize) -> f64 {
        self.row_h + (lines.saturating_sub(1)) as f64 * self.line_pitch
    }
}

/// The text of `row` in column `key`.
pub(crate) fn cell_text(key: ColumnKey, row: &ChartRow) -> String {
    match key {
        ColumnKey::Row => row.row.to_string(),
        ColumnKey::MassLb => wording::span(row.range.from_lb, row.range.to_lb),
        ColumnKey::MassKg => wording::span(row.range.from_kg, row.range.to_kg),
        ColumnKey::Parachutes => row.parachutes.clone(),
        ColumnKey::Primary => pack_in_kn(&row.primary),
        ColumnKey::Sustainer => pack_in_kn(&row.sustainer),
        ColumnKey::ProbeM => wording::setting(row.probe_length_m),
        ColumnKey::DelayS => wording::setting(row.delay_s),
        ColumnKey::WorstT => row
            .deciding
            .map_or_else(|| "—".to_string(), |d| format!("{:.0}", d.temperature_k)),
        ColumnKey::MeanVi => row.deciding.map_or_else(
            || "—".to_string(),
            |d| format!("{:.2} ({:.0} K)", d.mean_vi_mps, d.temperature_k),
        ),
        ColumnKey::PExceed => row
            .deciding
            .map_or_else(|| "—".to_string(), |d| deciding_cell(&d, row.verdict)),
        // The verdict word; a row not to be rigged has its instruction above it
        // ([`cell_parts`]).
        ColumnKey::Verdict => row.verdict.label().to_string(),
    }
}

/// A pack as the chart's narrow cell prints it, under a column title that says
/// "motors × kN": the model's words without the unit after each motor,
/// "2 × 50 kN + 3 × 10 kN" → "2 × 50 + 3 × 10", so that a pack of three sizes fits
/// one line. Text that is not such a pack (every part "N × T kN") is kept as it is.
pub(crate) fn pack_in_kn(pack: &str) -> String {
    let parts: Option<Vec<&str>> = pack
        .split(" + ")
        .map(|part| {
            let thrust = part.strip_suffix(" kN")?;
            let (count, each) = thrust.split_once(" × ")?;
            let number = |t: &str| {
                !t.is_empty()
                    && t.chars()
                        .all(|c| c.is_ascii_digit() || c == '.' || c == ',')
            };
            (number(count) && number(each)).then_some(thrust)
        })
        .collect();
    match parts {
        Some(parts) => parts.join(" + "),
        None => pack.to_string(),
    }
}

/// The figure that decided a row's verdict, in % without the sign, with its
/// temperature: the upper bound of a PASS ("≤0.99 (311 K)"), the lower bound of a FAIL
/// ("≥5.37 (233 K)"), both bounds of an UNDECIDED ("0.70–1.30 (311 K)"). A bound
/// has as many decimals as tell it from the limit ([`wording::percent_against`]):
/// 0.9996 % under a 1 % limit is "≤0.9996", never "≤1.00". A criterion judged on the
/// estimate shows the estimate, without a sign ("0.85 (311 K)").
fn deciding_cell(d: &Deciding, verdict: Verdict) -> String {
    let share = |x: f64| {
        wording::percent_against(x, d.max_fraction)
            .trim_end_matches(" %")
            .to_string()
    };
    let figure = match (d.judged_on, verdict) {
        // A criterion judged on the estimate is decided by the estimate itself.
        (JudgedOn::Estimate, _) => share(d.fraction),
        (JudgedOn::UpperBound, Verdict::Pass) => format!("≤{}", share(d.upper)),
        (JudgedOn::UpperBound, Verdict::Fail) => format!("≥{}", share(d.lower)),
        (JudgedOn::UpperBound, Verdict::Undecided) => {
            format!("{}–{}", share(d.lower), share(d.upper))
        }
    };
    let t = wording::quantity(d.temperature_k, 1);
    match d.load_kg {
        Some(kg) => format!("{figure} ({t} K, {} kg)", wording::mass(kg)),
        None => format!("{figure} ({t} K)"),
    }
}

/// The lines a cell is made of before fitting: one text, except the Result cell of a
/// row that does not pass (or of any row of a chart not for rigging), which reads its
/// instruction (DO NOT RIG, NOT FOR RIGGING) above its verdict,
/// so that the row reads as one not to rig without the shading (which grey-scale
/// printing nearly loses).
fn cell_parts(key: ColumnKey, row: &ChartRow) -> Vec<String> {
    if key == ColumnKey::Verdict && (row.verdict != Verdict::Pass || row.instruction != RIG) {
        vec![row.instruction.clone(), row.verdict.label().to_string()]
    } else {
        vec![cell_text(key, row)]
    }
}

/// Whether column `key` holds part of a row's rig.
fn is_rig(key: ColumnKey) -> bool {
    matches!(
        key,
        ColumnKey::Parachutes
            | ColumnKey::Primary
            | ColumnKey::Sustainer
            | ColumnKey::ProbeM
            | ColumnKey::DelayS
    )
}

/// The rig columns of `layout` where they stand side by side: the first one's index
/// and their width together, mm.
fn rig_span(layout: &Layout) -> Option<(usize, f64)> {
    let idx: Vec<usize> = (0..layout.columns.len())
        .filter(|&i| is_rig(layout.columns[i].key))
        .collect();
    let (&first, &last) = (idx.first()?, idx.last()?);
    (last - first + 1 == idx.len())
        .then(|| (first, idx.iter().map(|&i| layout.columns[i].width_mm).sum()))
}

/// The face a cell is set in: the row number and the Result of a row that does not
/// pass are bold.
fn cell_face(key: ColumnKey, row: &ChartRow) -> Face {
    if matches!(key, ColumnKey::Verdict | ColumnKey::Row)
        && (row.verdict != Verdict::Pass || row.instruction != RIG)
    {
        Face::CondensedBold
    } else {
        Face::Condensed
    }
}

/// The colour of line `line` of a cell: a FAIL's verdict word in dark red (it stays
/// dark in grey scale), everything else black.
fn cell_color(key: ColumnKey, row: &ChartRow, line: usize) -> Rgb {
    if key == ColumnKey::Verdict && row.verdict == Verdict::Fail && line > 0 {
        Rgb::FAIL_TEXT
    } else {
        Rgb::BLACK
    }
}

/// Fits every row's cells to the columns.
pub(crate) fn fit_rows(
    doc: &Chart,
    layout: &Layout,
    m: &Metrics,
) -> Result<Vec<FittedRow>, RenderError> {
    let font = layout.fonts.table;
    doc.rows
        .iter()
        .enumerate()
        .map(|(index, row)| {
            // A row not to be rigged shows its instruction in place of its rig: across
            // the rig columns where they stand together, else a dash in each.
            let instead = row.in_place_of_rig.as_deref();
            let span = instead.and(rig_span(layout));
            let cells = layout
                .columns
                .iter()
                .enumerate()
                .map(|(k, col)| {
                    let mut lines = Vec::new();
                    if let (Some(text), true) = (instead, is_rig(col.key)) {
                        match span {
                            Some((first, width_mm)) if first == k => {
                                let wide = Column {
                                    width_mm,
                                    align: Align::Left,
                                    ..col.clone()
                                };
                                let fitted = fit_cell(text, Face::CondensedBold, font, &wide, m)
                                    .ok_or_else(|| RenderError::CellTooWide {
                                        column: "rig".into(),
                                        row: row.row,
                                        text: text.to_string(),
                                        width_mm,
                                    })?;
                                lines.extend(fitted);
                            }
                            Some(_) => {}
                            None => lines.push(CellLine {
                                text: "—".into(),
                                scale: 100.0,
                            }),
                        }
                        return Ok(lines);
                    }
                    for text in cell_parts(col.key, row) {
                        let fitted = fit_cell(&text, cell_face(col.key, row), font, col, m)
                            .ok_or_else(|| RenderError::CellTooWide {
                                column: col.title.replace('\n', " "),
                                row: row.row,
                                text: text.clone(),
                                width_mm: col.width_mm,
                            })?;
                        lines.extend(fitted);
                    }
                    Ok(lines)
                })
                .collect::<Result<Vec<_>, RenderError>>()?;
            Ok(FittedRow { index, cells, span })
        })
        .collect()
}

/// Fits `text` into `col`: one line squeezed at most to [`SQUEEZE_BEFORE_WRAP`], else
/// wrapped at " + " (then spaces) with each line squeezed at most to [`MIN_SQUEEZE`].
/// `None` if even that does not fit.
pub(crate) fn fit_cell(
    text: &str,
    face: Face,
    font: f64,
    col: &Column,
    m: &Metrics,
) -> Option<Vec<CellLine>> {
    let avail = col.width_mm - 2.0 * CELL_PAD_MM;
    let scale_for = |t: &str| {
        let w = m.width_mm(t, face, font);
        if w <= avail {
            100.0
        } else {
            avail / w * 100.0
        }
    };
    let single = scale_for(text);
    if single >= SQUEEZE_BEFORE_WRAP {
        return Some(vec![CellLine {
            text: text.to_string(),
            scale: single,
        }]);
    }
    for lines in [
        wrap_at(text, " + ", face, font, avail, m),
        wrap_at(text, " ", face, font, avail, m),
    ] {
        let fitted: Vec<CellLine> = lines
            .iter()
            .map(|t| CellLine {
                text: t.clone(),
                scale: scale_for(t),
            })
            .collect();
        if fitted.len() <= MAX_CELL_LINES && fitted.iter().all(|l| l.scale >= MIN_SQUEEZE) {
            return Some(fitted);
        }
    }
    None
}

/// Greedy wrap of `text` at `sep`, joining parts while the line fits squeezed to
/// [`SQUEEZE_BEFORE_WRAP`]; the separator's non-space part (e.g. "+") ends a broken
/// line so a reader sees the cell continues.
fn wrap_at(text: &str, sep: &str, face: Face, font: f64, avail: f64, m: &Metrics) -> Vec<String> {
    let mark = sep.trim();
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for part in text.split(sep) {
        let candidate = if line.is_empty() {
            part.to_string()
        } else {
            format!("{line}{sep}{part}")
        };
        // A joined line may be squeezed as much as a single-line cell.
        let fits = m.width_mm(&candidate, face, font) <= avail * 100.0 / SQUEEZE_BEFORE_WRAP;
        if line.is_empty() || fits {
            line = candidate;
        } else {
            let done = if mark.is_empty() {
                line.clone()
            } else {
                format!("{line} {mark}")
            };
            lines.push(done);
            line = part.to_string();
        }
    }
    lines.push(line);
    lines
}

/// Splits fitted rows into pages: as many rows as the room on the page holds, and no
/// more than `rows_per_page` where the layout caps it.
pub(crate) fn paginate(rows: &[FittedRow], layout: &Layout, g: &TableGeometry) -> Vec<Vec<usize>> {
    let cap = match layout.rows_per_page {
        RowsPerPage::Fill => usize::MAX,
        RowsPerPage::AtMost(n) => n,
    };
    let mut pages: Vec<Vec<usize>> = Vec::new();
    let mut used = 0.0;
    for (i, row) in rows.iter().enumerate() {
        let h = g.row_height(row.lines());
        let full = pages
            .last()
            .is_none_or(|p| p.len() >= cap || used + h > g.budget);
        if full {
            pages.push(Vec::new());
            used = 0.0;
        }
        if let Some(page) = pages.last_mut() {
            page.push(i);
        }
        used += h;
    }
    pages
}

/// The x position of each column's left edge, mm.
fn column_lefts(layout: &Layout) -> Vec<f64> {
    let mut x = layout.margins.left;
    layout
        .columns
        .iter()
        .map(|c| {
            let left = x;
            x += c.width_mm;
            left
        })
        .collect()
}

/// The anchor x of text aligned `align` in a column at `left`, `width` wide.
fn anchor(align: Align, left: f64, width: f64) -> f64 {
    match align {
        Align::Left => left + CELL_PAD_MM,
        Align::Center => left + width / 2.0,
        Align::Right => left + width - CELL_PAD_MM,
    }
}

/// Draws the column header with its top at `y`; returns the y below it.
pub(crate) fn draw_header(
    c: &mut Canvas<'_>,
    layout: &Layout,
    titles: &[String],
    g: &TableGeometry,
    y: f64,
) -> f64 {
    let width = layout.text_width_mm();
    c.fill_rect(layout.margins.left, y, width, g.header_h, Rgb::HEADER_FILL);
    let lefts = column_lefts(layout);
    for ((col, left), title) in layout.columns.iter().zip(&lefts).zip(titles) {
        let lines: Vec<&str> = title.split('\n').collect();
        // Single-line titles sit on the lower line, next to the units of the others.
        let first_line = 2 - lines.len().min(2);
        for (k, line) in lines.iter().enumerate() {
            let baseline = y + 1.1 + g.line_pitch * ((first_line + k) as f64 + 0.8);
            let mut run = TextRun::new(line, Face::CondensedBold, g.font_pt);
            run.scale_percent = squeeze(
                c.metrics(),
                line,
                Face::CondensedBold,
                g.font_pt,
                col.width_mm,
            );
            c.text(
                anchor(col.align, *left, col.width_mm),
                baseline,
                col.align,
                &run,
            );
        }
    }
    let bottom = y + g.header_h;
    c.rule(
        (layout.margins.left, bottom),
        (layout.margins.left + width, bottom),
        0.8,
        Rgb::BLACK,
    );
    bottom
}

/// The squeeze that fits `text` into a column `width_mm` wide (100 if it fits).
fn squeeze(m: &Metrics, text: &str, face: Face, font: f64, width_mm: f64) -> f64 {
    let w = m.width_mm(text, face, font);
    let avail = width_mm - 2.0 * CELL_PAD_MM;
    if w <= avail {
        100.0
    } else {
        (avail / w * 100.0).max(MIN_SQUEEZE)
    }
}

/// Draws the rows `page` of `fitted` with the first at `y`; returns the y below.
pub(crate) fn draw_rows(
    c: &mut Canvas<'_>,
    doc: &Chart,
    layout: &Layout,
    fitted: &[FittedRow],
    page: &[usize],
    g: &TableGeometry,
    mut y: f64,
) -> f64 {
    let lefts = column_lefts(layout);
    let width = layout.text_width_mm();
    for &i in page {
        let Some(fr) = fitted.get(i) else { continue };
        let Some(row) = doc.rows.get(fr.index) else {
            continue;
        };
        let h = g.row_height(fr.lines());
        let fill = match row.verdict {
            Verdict::Fail => Some(Rgb::FAIL_FILL),
            Verdict::Undecided => Some(Rgb::UNDECIDED_FILL),
            Verdict::Pass => None,
        };
        if let Some(fill) = fill {
            c.fill_rect(layout.margins.left, y, width, h, fill);
            // The mark that survives black-and-white printing: a solid black bar in
            // the margin beside the row, clear of its neighbours' bars.
            c.fill_rect(
                layout.margins.left - MARK_GAP_MM - MARK_WIDTH_MM,
                y + 0.35,
                MARK_WIDTH_MM,
                h - 0.7,
                Rgb::BLACK,
            );
        }
        let first_baseline = y + (g.row_h + g.font_pt * 0.72 * MM_PER_PT) / 2.0;
        for (k, ((col, left), lines)) in
            layout.columns.iter().zip(&lefts).zip(&fr.cells).enumerate()
        {
            let (face, align, width) = match fr.span {
                Some((first, width)) if first == k => (Face::CondensedBold, Align::Left, width),
                _ => (cell_face(col.key, row), col.align, col.width_mm),
            };
            for (k, line) in lines.iter().enumerate() {
                let color = cell_color(col.key, row, k);
                let mut run = TextRun::new(&line.text, face, g.font_pt).colored(color);
                run.scale_percent = line.scale;
                let baseline = first_baseline + k as f64 * g.line_pitch;
                c.text(anchor(align, *left, width), baseline, align, &run);
            }
        }
        y += h;
        c.rule(
            (layout.margins.left, y),
            (layout.margins.left + width, y),
            0.3,
            Rgb::RULE,
        );
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::layout::Layout;

    fn column(width_mm: f64) -> Column {
        Column {
            key: ColumnKey::Primary,
            title: "Primary".into(),
            width_mm,
            align: Align::Left,
        }
    }

    #[test]
    fn the_figure_cell_shows_the_bound_that_decided_the_verdict() {
        let d = Deciding {
            temperature_k: 311.0,
            limit_mps: 3.5,
            max_fraction: 0.01,
            fraction: 0.0085,
            lower: 0.0070,
            upper: 0.0130,
            cases: 2048,
            mean_vi_mps: 2.5,
            judged_on: JudgedOn::UpperBound,
            load_kg: None,
        };
        // A PASS is decided on its upper bound, a FAIL on its lower, an UNDECIDED
        // has one either side of the limit.
        assert_eq!(deciding_cell(&d, Verdict::Pass), "≤1.30 (311 K)");
        assert_eq!(deciding_cell(&d, Verdict::Fail), "≥0.70 (311 K)");
        assert_eq!(deciding_cell(&d, Verdict::Undecided), "0.70–1.30 (311 K)");
        // A bound just under the limit is not printed as the limit itself.
        let close = Deciding {
            upper: 0.009996,
            ..d
        };
        assert_eq!(deciding_cell(&close, Verdict::Pass), "≤0.9996 (311 K)");
        // A criterion judged on the estimate is decided by it, whatever the bounds.
        let estimate = Deciding {
            judged_on: JudgedOn::Estimate,
            ..d
        };
        assert_eq!(deciding_cell(&estimate, Verdict::Pass), "0.85 (311 K)");
        assert_eq!(deciding_cell(&estimate, Verdict::Fail), "0.85 (311 K)");
        // A figure of one load names it.
        let load = Deciding {
            load_kg: Some(15_336.0),
            ..d
        };
        assert_eq!(
            deciding_cell(&load, Verdict::Pass),
            "≤1.30 (311 K, 15,336 kg)"
        );
    }

    #[test]
    fn packs_drop_the_unit_the_column_title_gives() {
        assert_eq!(pack_in_kn("2 × 50 kN + 3 × 10 kN"), "2 × 50 + 3 × 10");
        assert_eq!(pack_in_kn("6 × 20 kN + 6 × 3.6 kN"), "6 × 20 + 6 × 3.6");
        assert_eq!(pack_in_kn("1 × 1,100 kN"), "1 × 1,100");
        // Anything else is printed as the model gives it, not half rewritten.
        for other in ["none", "2 × 50 kN + special", "2 × 50 N", ""] {
            assert_eq!(pack_in_kn(other), other);
        }
    }

    #[test]
    fn the_longest_packs_of_the_default_design_fit_one_line() {
        // The default design's widest packs (three motor sizes; two for the
        // sustainer) must not wrap in the default layout's columns.
        let m = Metrics::load().expect("fonts");
        let layout = Layout::embedded().expect("layout");
        let col = |key| {
            layout
                .columns
                .iter()
                .find(|c| c.key == key)
                .cloned()
                .expect("column in the default layout")
        };
        for (key, pack) in [
            (ColumnKey::Primary, "3 × 200 kN + 3 × 50 kN + 3 × 10 kN"),
            (ColumnKey::Primary, "3 × 100 kN + 3 × 50 kN + 6 × 10 kN"),
            (ColumnKey::Sustainer, "6 × 20 kN + 6 × 3.6 kN"),
        ] {
            let lines = fit_cell(&pack_in_kn(pack), Face::Condensed, 8.5, &col(key), &m)
                .unwrap_or_default();
            assert_eq!(lines.len(), 1, "{pack}: {lines:?}");
        }
    }

    #[test]
    fn short_text_fits_on_one_unsqueezed_line() {
        let m = Metrics::load().expect("fonts");
        let lines =
            fit_cell("2 × 100 kN", Face::Condensed, 8.5, &column(30.0), &m).unwrap_or_default();
        assert_eq!(lines.len(), 1);
        assert_eq!(lines[0].scale, 100.0);
    }

    #[test]
    fn long_pack_wraps_at_plus() {
        let m = Metrics::load().expect("fonts");
        let text = "6 × 100 kN + 3 × 50 kN + 3 × 10 kN";
        let lines = fit_cell(text, Face::Condensed, 8.5, &column(28.0), &m).unwrap_or_default();
        assert!(lines.len() >= 2, "{lines:?}");
        assert!(lines[0].text.ends_with(" +"), "{lines:?}");
    }

    #[test]
    fn impossible_cell_is_none() {
        let m = Metrics::load().expect("fonts");
        assert!(fit_cell(
            "WWWWWWWWWWWWWWWWWWWW",
            Face::Condensed,
            8.5,
            &column(10.0),
            &m
        )
        .is_none());
    }

    fn rows(lines: &[usize]) -> Vec<FittedRow> {
        lines
            .iter()
            .enumerate()
            .map(|(index, &n)| FittedRow {
                index,
                span: None,
                cells: vec![vec![
                    CellLine {
                        text: "x".into(),
                        scale: 100.0,
                    };
                    n
                ]],
            })
            .collect()
    }

    #[test]
    fn pagination_respects_rows_per_page() {
        // A cap of 20 on a page with room for far more: 20 rows a page, the rest last.
        let mut layout = Layout::embedded().expect("layout");
        layout.rows_per_page = RowsPerPage::AtMost(20);
        let g = TableGeometry::new(&layout, 1000.0);
        let pages = paginate(&rows(&[1; 70]), &layout, &g);
        assert_eq!(
            pages.iter().map(Vec::len).collect::<Vec<_>>(),
            [20, 20, 20, 10]
        );
    }

    #[test]
    fn fill_takes_rows_until_the_next_does_not_fit() {
        // "fill": a page ends only where its next row would overrun the room, so no
        // page but the last is short by a whole row; rows of two lines take more room.
        let mut layout = Layout::embedded().expect("layout");
        layout.rows_per_page = RowsPerPage::Fill;
        let g = TableGeometry::new(&layout, 100.0);
        let lines: Vec<usize> = (0..90).map(|i| if i % 4 == 0 { 2 } else { 1 }).collect();
        let fitted = rows(&lines);
        let pages = paginate(&fitted, &layout, &g);
        assert_eq!(pages.iter().map(Vec::len).sum::<usize>(), 90);
        for (k, page) in pages.iter().enumerate() {
            let used: f64 = page.iter().map(|&i| g.row_height(fitted[i].lines())).sum();
            assert!(used <= g.budget, "page {k} overruns: {used} mm");
            if let Some(&next) = pages.get(k + 1).and_then(|p| p.first()) {
                let h = g.row_height(fitted[next].lines());
                assert!(used + h > g.budget, "page {k} had room for row {next}");
            }
        }
    }
}
