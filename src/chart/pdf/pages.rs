//! The pages of the chart document: title, chart table, reasons, plots, design and
//! changes.
//! Each builder appends its pages to the [`Book`].

use crate::chart::figures;
use crate::chart::layout::{Align, ColumnKey, MM_PER_PT};
use crate::chart::model::{ChangeLine, Chart, Verdict};
use crate::plot::{self, PlotSpec};
use crate::wording::{self, MassRange};

use super::canvas::{Canvas, Face, Rgb, TextRun};
use super::flow::Flow;
use super::table::{self, TableGeometry};
use super::{Book, Ctx, RenderError};

/// Plot canvases use this many SVG units per point (finer than 1 pt for thin lines).
const PLOT_UNITS_PER_PT: f64 = 2.0;

// ---------------------------------------------------------------------------------
// Title page
// ---------------------------------------------------------------------------------

pub(super) fn title_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) {
    let doc = ctx.doc;
    let f = &ctx.layout.fonts;
    let mut flow = Flow::new(ctx);
    flow.gap(4.0);
    flow.paragraph(&doc.title, Face::Bold, f.title, 0.0, None);
    flow.gap(1.5);
    flow.paragraph(&doc.system_description, Face::Regular, f.heading, 0.0, None);
    flow.gap(5.0);
    let label_w = 52.0;
    flow.heading("Environment envelope", f.heading);
    flow.key_values(&doc.envelope, f.body, label_w);
    flow.gap(4.0);
    flow.heading("Acceptance criteria", f.heading);
    for c in &doc.criteria {
        flow.paragraph(c, Face::Regular, f.body, 4.5, Some("•"));
    }
    flow.gap(4.0);
    flow.heading("Result", f.heading);
    flow.key_values(&summary_pairs(doc), f.body, label_w);
    flow.gap(4.0);
    flow.heading("Provenance", f.heading);
    flow.key_values(&provenance_pairs(doc), f.body, label_w);
    provenance_files(&mut flow, doc, label_w);
    flow.gap(4.0);
    flow.heading("Standard notes", f.heading);
    for note in &ctx.layout.notes.title_page {
        flow.paragraph(&ctx.fill(note), Face::Regular, f.body, 4.5, Some("•"));
    }
    book.pages.extend(flow.finish());
}

fn summary_pairs(doc: &Chart) -> Vec<(String, String)> {
    let s = doc.summary();
    let mut pairs = vec![
        ("Rigging rows".to_string(), s.rows.to_string()),
        ("Pass".to_string(), s.passed.to_string()),
        ("Fail".to_string(), s.failed.to_string()),
        ("Undecided".to_string(), s.undecided.to_string()),
    ];
    if s.failed + s.undecided > 0 {
        pairs.push((
            "Attention".to_string(),
            format!(
                "{} row(s) must not be rigged as printed; they are shaded in the chart and their reasons follow it.",
                s.failed + s.undecided
            ),
        ));
    }
    pairs
}

fn provenance_pairs(doc: &Chart) -> Vec<(String, String)> {
    let p = &doc.provenance;
    vec![
        ("Tool".to_string(), p.tool_version.clone()),
        ("Seed".to_string(), p.seed.to_string()),
        (
            "Cases".to_string(),
            format!(
                "{} per row and temperature",
                wording::count(p.cases_per_row_temperature)
            ),
        ),
        ("Data set hash".to_string(), p.short_data_hash()),
    ]
}

/// File hashes, one per line, in a smaller size so a SHA-256 fits beside its name.
fn provenance_files(flow: &mut Flow<'_, '_>, doc: &Chart, label_w: f64) {
    let size = flow.ctx.layout.fonts.header_footer;
    for (title, files) in [
        ("Data files (SHA-256)", &doc.provenance.data_files),
        ("Template files (SHA-256)", &doc.provenance.template_files),
    ] {
        let body = flow.ctx.layout.fonts.body;
        flow.key_values(&[(title.to_string(), String::new())], body, label_w);
        let pairs: Vec<(String, String)> = files
            .iter()
            .map(|f| (format!("   {}", f.name), f.sha256.clone()))
            .collect();
        flow.key_values(&pairs, size, label_w);
    }
}

// ---------------------------------------------------------------------------------
// Chart pages
// ---------------------------------------------------------------------------------

pub(super) fn chart_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) -> Result<(), RenderError> {
    let layout = ctx.layout;
    let heading_h = layout.fonts.heading * MM_PER_PT * 1.6;
    let probe = TableGeometry::new(layout, 0.0);
    let room = ctx.bottom - ctx.top - heading_h - probe.header_h - chart_notes_height(ctx);
    let wanted = layout.rows_per_page as f64 * layout.row_height_mm;
    if room < wanted {
        return Err(RenderError::DoesNotFit(format!(
            "rows_per_page {} × row_height_mm {} mm needs {wanted:.0} mm but the page has {room:.0} mm under the column header and above the chart notes; reduce rows_per_page to {} or less",
            layout.rows_per_page,
            layout.row_height_mm,
            (room / layout.row_height_mm).floor()
        )));
    }
    let g = TableGeometry::new(layout, room);
    let fitted = table::fit_rows(ctx.doc, layout, ctx.metrics)?;
    let mut pages = table::paginate(&fitted, layout, &g);
    if pages.is_empty() {
        // Still print the (empty) chart page, so a chart without rows says so.
        pages.push(Vec::new());
    }
    let titles: Vec<String> = layout.columns.iter().map(|c| ctx.fill(&c.title)).collect();
    let reasons_page = book.pages.len() + pages.len() + 1;
    let total = ctx.doc.rows.len();
    for page_rows in &pages {
        let mut c = ctx.canvas();
        let first = page_rows.first().map_or(0, |i| i + 1);
        let last = page_rows.last().map_or(0, |i| i + 1);
        let heading = if total == 0 {
            "Rigging chart — no rows: the catalogue gave no rigging rows".to_string()
        } else {
            format!("Rigging chart — rows {first}–{last} of {total}")
        };
        let baseline = ctx.top + layout.fonts.heading * MM_PER_PT * 0.95;
        c.text(
            ctx.left(),
            baseline,
            Align::Left,
            &TextRun::new(&heading, Face::Bold, layout.fonts.heading),
        );
        let y = table::draw_header(&mut c, layout, &titles, &g, ctx.top + heading_h);
        let y = table::draw_rows(&mut c, ctx.doc, layout, &fitted, page_rows, &g, y);
        draw_chart_notes(ctx, &mut c, page_rows, reasons_page, y + 3.0);
        book.pages.push(c);
    }
    Ok(())
}

fn chart_notes_height(ctx: &Ctx<'_>) -> f64 {
    let size = ctx.layout.fonts.body;
    let lh = size * MM_PER_PT * 1.3;
    let lines: usize = ctx
        .layout
        .notes
        .chart_pages
        .iter()
        .map(|n| {
            ctx.metrics
                .wrap(&ctx.fill(n), Face::Regular, size, ctx.width() - 4.5)
                .len()
        })
        .sum();
    // Lines of notes, the "not passing" line (up to two lines), gaps.
    (lines + 2) as f64 * lh + 6.0
}

/// Under the table: which rows on this page do not pass and where their reasons are,
/// then the standard chart notes.
fn draw_chart_notes(
    ctx: &Ctx<'_>,
    c: &mut Canvas<'_>,
    page_rows: &[usize],
    reasons_page: usize,
    mut y: f64,
) {
    let size = ctx.layout.fonts.body;
    let lh = size * MM_PER_PT * 1.3;
    let x = ctx.left();
    let not_passing: Vec<String> = page_rows
        .iter()
        .filter_map(|&i| ctx.doc.rows.get(i).map(|r| (i, r)))
        .filter(|(_, r)| r.verdict != Verdict::Pass)
        .map(|(i, r)| format!("{} ({})", i + 1, r.verdict.label()))
        .collect();
    let line = if page_rows.is_empty() {
        String::new()
    } else if not_passing.is_empty() {
        "Every row on this page passes.".to_string()
    } else {
        format!(
            "Not passing on this page: row {}. Reasons on page\u{a0}{reasons_page}.",
            not_passing.join(", ")
        )
    };
    let (face, color) = if not_passing.is_empty() {
        (Face::Regular, Rgb::BLACK)
    } else {
        (Face::Bold, Rgb::FAIL_TEXT)
    };
    for l in ctx.metrics.wrap(&line, face, size, ctx.width()) {
        y += lh;
        c.text(
            x,
            y,
            Align::Left,
            &TextRun::new(&l, face, size).colored(color),
        );
    }
    y += lh * 0.4;
    for note in &ctx.layout.notes.chart_pages {
        let lines = ctx
            .metrics
            .wrap(&ctx.fill(note), Face::Regular, size, ctx.width() - 4.5);
        for (i, l) in lines.iter().enumerate() {
            y += lh;
            if i == 0 {
                c.text(
                    x,
                    y,
                    Align::Left,
                    &TextRun::new("•", Face::Regular, size).colored(Rgb::GREY),
                );
            }
            c.text(
                x + 4.5,
                y,
                Align::Left,
                &TextRun::new(l, Face::Regular, size).colored(Rgb::GREY),
            );
        }
    }
}

// ---------------------------------------------------------------------------------
// Reasons
// ---------------------------------------------------------------------------------

pub(super) fn reason_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) {
    let doc = ctx.doc;
    let f = &ctx.layout.fonts;
    let failing: Vec<_> = doc
        .rows
        .iter()
        .enumerate()
        .filter(|(_, r)| r.verdict != Verdict::Pass)
        .collect();
    if failing.is_empty() {
        return;
    }
    let mut flow = Flow::new(ctx);
    flow.heading("Rows that do not pass, and why", f.heading);
    flow.paragraph(
        "Do not rig these rows as printed. Each entry names the row, its rig, and what failed, where and by how much.",
        Face::Regular,
        f.body,
        0.0,
        None,
    );
    flow.gap(2.0);
    for (i, row) in failing {
        let title = format!(
            "Row {} · {} lb ({} kg) · {}",
            i + 1,
            table::cell_text(ColumnKey::MassLb, i + 1, row),
            table::cell_text(ColumnKey::MassKg, i + 1, row),
            row.verdict.label()
        );
        flow.room(f.body * MM_PER_PT * 4.0);
        flow.paragraph(&title, Face::Bold, f.body, 0.0, None);
        let rig = format!(
            "Parachutes {} · primary {} · sustainer {} · probe {:.2} m · delay {:.2} s",
            row.parachutes, row.primary, row.sustainer, row.probe_length_m, row.delay_s
        );
        flow.paragraph(&rig, Face::Regular, f.body, 4.5, None);
        if row.reasons.is_empty() && row.notes.is_empty() {
            flow.paragraph(
                "(no reason given by the validation)",
                Face::Regular,
                f.body,
                4.5,
                Some("–"),
            );
        }
        for reason in &row.reasons {
            flow.paragraph(reason, Face::Regular, f.body, 8.0, Some("–"));
        }
        for note in &row.notes {
            let note = format!("note: {note}");
            flow.paragraph(&note, Face::Regular, f.body, 8.0, Some("–"));
        }
        flow.gap(2.0);
    }
    book.pages.extend(flow.finish());
}

// ---------------------------------------------------------------------------------
// Plot pages
// ---------------------------------------------------------------------------------

/// Draws `spec` into a `w_mm` × `h_mm` box with its top-left at (`x`, `y`).
fn place_plot(
    ctx: &Ctx<'_>,
    book: &mut Book<'_>,
    page: &mut Canvas<'_>,
    spec: &PlotSpec,
    (x, y): (f64, f64),
    (w_mm, h_mm): (f64, f64),
) -> Result<(), RenderError> {
    let to_units = |mm: f64| (mm / MM_PER_PT * PLOT_UNITS_PER_PT).round() as u32;
    let dpi = f64::from(ctx.layout.plot_dpi);
    let scale = (dpi / 72.0 / PLOT_UNITS_PER_PT) as f32;
    let img = plot::render_rgb(spec, to_units(w_mm), to_units(h_mm), scale)?;
    let id = book.add_image(img);
    page.image(&id, x, y, h_mm, dpi);
    Ok(())
}

/// Plot text size in canvas units: the table size, so plots read like the chart.
fn plot_font(ctx: &Ctx<'_>) -> f64 {
    ctx.layout.fonts.table.max(8.5) * PLOT_UNITS_PER_PT
}

pub(super) fn band_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) -> Result<(), RenderError> {
    let specs = figures::temperature_band_plots(ctx.doc, plot_font(ctx));
    if specs.is_empty() {
        return Ok(());
    }
    let f = &ctx.layout.fonts;
    let caption = format!(
        "Impact velocity of representative rows at each temperature of the envelope. Light band: 2.5 to 97.5 percentile; dark band: 25 to 75 percentile; line: median; dashed: smallest and largest; red: the {} m/s limit.",
        ctx.values.get("limit").cloned().unwrap_or_default()
    );
    let cols = if specs.len() == 1 { 1 } else { 2 };
    let rows_per_page = 3usize;
    let gap = 4.0;
    let w = (ctx.width() - gap * (cols - 1) as f64) / cols as f64;
    for (page_i, chunk) in specs.chunks(cols * rows_per_page).enumerate() {
        let mut flow = Flow::new(ctx);
        let heading = if page_i == 0 {
            "Impact velocity against ground temperature".to_string()
        } else {
            "Impact velocity against ground temperature (continued)".to_string()
        };
        flow.heading(&heading, f.heading);
        flow.paragraph(&caption, Face::Regular, f.body, 0.0, None);
        flow.gap(2.0);
        let top = flow.y;
        let mut pages = flow.finish();
        let Some(mut page) = pages.pop() else {
            continue;
        };
        book.pages.extend(pages);
        let rows = chunk.len().div_ceil(cols).max(1);
        let h = ((ctx.bottom - top) / rows as f64 - gap).min(w * 0.95);
        for (k, spec) in chunk.iter().enumerate() {
            let x = ctx.left() + (k % cols) as f64 * (w + gap);
            let y = top + (k / cols) as f64 * (h + gap);
            place_plot(ctx, book, &mut page, spec, (x, y), (w, h))?;
        }
        book.pages.push(page);
    }
    Ok(())
}

pub(super) fn exceedance_page<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) -> Result<(), RenderError> {
    if ctx.doc.exceedance.is_empty() {
        return Ok(());
    }
    let f = &ctx.layout.fonts;
    let crit = ctx.doc.exceedance_criterion;
    let max_pct = crit.max_fraction * 100.0;
    let caption = format!(
        "Share of landings faster than {} m/s for every row (at its mid-row mass), one colour and marker per temperature, with 95 % confidence whiskers. A row passes when every upper whisker is at or below the dashed criterion line ({} %). The lower plot enlarges the region around the criterion; points above it are cut off at the top edge.",
        ctx.values.get("limit").cloned().unwrap_or_default(),
        ctx.values.get("max_percent").cloned().unwrap_or_default(),
    );
    let mut flow = Flow::new(ctx);
    flow.heading("Exceedance against mass", f.heading);
    flow.paragraph(&caption, Face::Regular, f.body, 0.0, None);
    flow.gap(2.0);
    let top = flow.y;
    let mut pages = flow.finish();
    let Some(mut page) = pages.pop() else {
        return Ok(());
    };
    book.pages.extend(pages);
    let gap = 4.0;
    let h = (ctx.bottom - top - gap) / 2.0;
    let font = plot_font(ctx);
    let full = figures::exceedance_plot(ctx.doc, "All rows, full range", None, font);
    let zoom_top = max_pct * 4.0;
    let zoom = figures::exceedance_plot(
        ctx.doc,
        &format!(
            "Close to the criterion (0 to {} %)",
            wording::quantity(zoom_top, 2)
        ),
        Some(zoom_top),
        font,
    );
    place_plot(
        ctx,
        book,
        &mut page,
        &full,
        (ctx.left(), top),
        (ctx.width(), h),
    )?;
    place_plot(
        ctx,
        book,
        &mut page,
        &zoom,
        (ctx.left(), top + h + gap),
        (ctx.width(), h),
    )?;
    book.pages.push(page);
    Ok(())
}

// ---------------------------------------------------------------------------------
// Changes
// ---------------------------------------------------------------------------------

// ---------------------------------------------------------------------------------
// Design page
// ---------------------------------------------------------------------------------

/// What the design changed and spent (a designed chart only).
pub(super) fn design_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) {
    let Some(design) = &ctx.doc.design else {
        return;
    };
    let f = &ctx.layout.fonts;
    let mut flow = Flow::new(ctx);
    flow.heading("Design", f.heading);
    for s in &design.summary {
        flow.paragraph(s, Face::Regular, f.body, 0.0, None);
        flow.gap(1.5);
    }
    flow.gap(2.5);
    flow.heading("Design space and search budget", f.heading);
    flow.key_values(&design.budget, f.body, 40.0);
    flow.gap(4.0);
    flow.heading("Rows changed from the solver's rig", f.heading);
    if design.changed.is_empty() {
        flow.paragraph(
            "None: every row keeps the solver's rig.",
            Face::Regular,
            f.body,
            0.0,
            None,
        );
    }
    let lh = f.body * MM_PER_PT * 1.3;
    let indent = 4.5;
    for c in &design.changed {
        let range = MassRange {
            from_kg: c.from_kg,
            to_kg: c.to_kg,
            from_lb: c.from_lb,
            to_lb: c.to_lb,
        };
        let title = format!(
            "Row {} · {} ({}) · {}",
            c.row,
            range.lb(),
            range.kg(),
            c.verdict.label()
        );
        let detail = c.changes.join("; ");
        // Keep an entry on one page: its title never sits alone at a page's foot.
        let lines = ctx
            .metrics
            .wrap(&detail, Face::Regular, f.body, ctx.width() - indent)
            .len();
        flow.room(lh * (1 + lines) as f64 + 0.8);
        flow.paragraph(&title, Face::Bold, f.body, 0.0, None);
        flow.paragraph(&detail, Face::Regular, f.body, indent, None);
        flow.gap(0.8);
    }
    book.pages.extend(flow.finish());
}

pub(super) fn change_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) {
    let Some(changes) = &ctx.doc.changes else {
        return;
    };
    let f = &ctx.layout.fonts;
    let mut flow = Flow::new(ctx);
    flow.heading("Changes against the previous chart", f.heading);
    if changes.is_empty() {
        flow.paragraph(
            "No row changed: same rigs, same results.",
            Face::Regular,
            f.body,
            0.0,
            None,
        );
    } else {
        flow.paragraph(&change_summary(changes), Face::Regular, f.body, 0.0, None);
        flow.gap(2.0);
    }
    for change in changes {
        flow.paragraph(&change_title(change), Face::Bold, f.body, 0.0, None);
        flow.paragraph(&change.detail, Face::Regular, f.body, 4.5, None);
        flow.gap(1.0);
    }
    book.pages.extend(flow.finish());
}

fn change_title(c: &ChangeLine) -> String {
    let range = MassRange {
        from_kg: c.from_kg,
        to_kg: c.to_kg,
        from_lb: c.from_lb,
        to_lb: c.to_lb,
    };
    // Pounds first, as the chart's columns.
    format!("{} ({}) · {}", range.lb(), range.kg(), c.kind.label())
}

/// "3 changes: 2 rig changed, 1 result changed".
fn change_summary(changes: &[ChangeLine]) -> String {
    let mut counts: Vec<(&str, usize)> = Vec::new();
    for c in changes {
        match counts.iter_mut().find(|(k, _)| *k == c.kind.label()) {
            Some(entry) => entry.1 += 1,
            None => counts.push((c.kind.label(), 1)),
        }
    }
    let parts: Vec<String> = counts.iter().map(|(k, n)| format!("{n} {k}")).collect();
    let noun = if changes.len() == 1 {
        "change"
    } else {
        "changes"
    };
    format!("{} {noun}: {}.", changes.len(), parts.join(", "))
}
