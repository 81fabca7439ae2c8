//! The pages of the chart document: title, chart table, reasons, plots, design and
//! changes.
//! Each builder appends its pages to the [`Book`].

use crate::chart::compare;
use crate::chart::model::{
    Chart, DesignChange, DiagnosedRow, Verdict, DO_NOT_RIG, NOT_FOR_RIGGING,
};
use crate::data::JudgedOn;
use crate::output::plot::{self, PlotSpec};
use crate::output::wording::{self, MassRange};
use crate::render::figures;
use crate::render::layout::{
    Align, ColumnKey, FontSizes, Layout, RowsPerPage, Sections, MM_PER_PT,
};

use super::canvas::{Canvas, Face, Metrics, Rgb, TextRun};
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
    // A chart not for rigging says so in the banner over every page (its title there
    // is the banner's); the title page adds the reason, in the room the title's
    // prefix would take.
    let mark = format!("{NOT_FOR_RIGGING} — ");
    let title = match &doc.not_for_rigging {
        Some(_) => doc.title.strip_prefix(&mark).unwrap_or(&doc.title),
        None => &doc.title,
    };
    flow.paragraph(title, Face::Bold, f.title, 0.0, None);
    if let Some(why) = &doc.not_for_rigging {
        flow.gap(1.0);
        flow.paragraph(
            &format!("{NOT_FOR_RIGGING}: {why}"),
            Face::Bold,
            f.body,
            0.0,
            None,
        );
    }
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
    flow.key_values(&provenance_pairs(doc, ctx.layout.sections), f.body, label_w);
    provenance_files(&mut flow, doc, label_w);
    flow.gap(4.0);
    flow.heading("Standard notes", f.heading);
    for note in &ctx.layout.notes.title_page {
        flow.paragraph(&ctx.fill(note), Face::Regular, f.body, 4.5, Some("•"));
    }
    book.extend(flow.finish());
}

fn summary_pairs(doc: &Chart) -> Vec<(String, String)> {
    let s = doc.summary();
    let mut pairs = vec![(
        "Rigging rows".to_string(),
        format!(
            "{}: {} PASS, {} FAIL, {} UNDECIDED",
            s.rows, s.passed, s.failed, s.undecided
        ),
    )];
    if s.failed + s.undecided > 0 {
        pairs.push((
            "Attention".to_string(),
            format!(
                "{} row(s) must not be rigged as printed; they are marked DO NOT RIG in the chart, and what to do instead follows it.",
                s.failed + s.undecided
            ),
        ));
    }
    pairs
}

/// The provenance lines of the title page; the chart's line says when only the
/// rigger's pages are printed (in its own line: the title page has no line to spare).
fn provenance_pairs(doc: &Chart, sections: Sections) -> Vec<(String, String)> {
    let p = &doc.provenance;
    let (by, printed) = match sections {
        Sections::All => (", made by", ""),
        Sections::Rigger => (" by", "; rigger's pages only"),
    };
    vec![
        (
            "Chart".to_string(),
            format!(
                "{} chart {}{by} {}{printed}",
                doc.kind().label(),
                doc.id(),
                p.tool_version
            ),
        ),
        (
            "Seed and cases".to_string(),
            format!(
                "seed {}; {} cases per row and temperature at the first look",
                p.seed,
                wording::count(p.cases_per_row_temperature)
            ),
        ),
        (
            "Data and template hashes".to_string(),
            format!(
                "data {} · templates {} (as in every page's footer)",
                p.short_data_hash(),
                p.short_template_hash()
            ),
        ),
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

/// The chart pages, each saying on which page what to do instead for its rows not to
/// rig is: [`instruction_pages`] of them (`instructions`) follow the chart pages. The
/// chart pages do not depend on whether the engineering annex is printed, so the
/// rigger-only print is the full chart's first part exactly.
pub(super) fn chart_pages<'a>(
    ctx: &Ctx<'a>,
    book: &mut Book<'a>,
    instructions: usize,
) -> Result<(), RenderError> {
    let layout = ctx.layout;
    let heading_h = layout.fonts.heading * MM_PER_PT * 1.6;
    let room = chart_room(layout, ctx.metrics, &|t| ctx.fill(t))?;
    let g = TableGeometry::new(layout, room);
    let fitted = table::fit_rows(ctx.doc, layout, ctx.metrics)?;
    let mut pages = table::paginate(&fitted, layout, &g);
    if pages.is_empty() {
        // Still print the (empty) chart page, so a chart without rows says so.
        pages.push(Vec::new());
    }
    let titles: Vec<String> = layout.columns.iter().map(|c| ctx.fill(&c.title)).collect();
    // 1-based: the pages so far, then the chart's.
    let first = book.len() + pages.len() + 1;
    let instead = match instructions {
        0 | 1 => format!("page\u{a0}{first}"),
        n => format!("pages\u{a0}{first}–{}", first + n - 1),
    };
    for page_rows in &pages {
        let mut c = ctx.canvas();
        let range = page_range(ctx.doc, page_rows);
        let heading = if ctx.doc.rows.is_empty() {
            "Rigging chart — no rows: the catalogue gave no rigging rows".to_string()
        } else {
            format!("Rigging chart — {range}")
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
        let line = instead_line(ctx, page_rows, &instead);
        draw_chart_notes(ctx, &mut c, page_rows, &line, y + 3.0);
        book.push_chart(c, range);
    }
    Ok(())
}

/// The weights and rows a chart page holds, as its rows print them: "1,985–5,591 lb
/// (900–2,536 kg) · rows 1–27 of 97", from the first row's lightest weight to the last
/// row's bound. A page without rows (a chart without any) says the chart's loads.
pub(super) fn page_range(doc: &Chart, page_rows: &[usize]) -> String {
    let total = doc.rows.len();
    let (Some(first), Some(last)) = (
        page_rows.first().and_then(|&i| doc.rows.get(i)),
        page_rows.last().and_then(|&i| doc.rows.get(i)),
    ) else {
        return doc.system_description.clone();
    };
    let range = MassRange {
        from_kg: first.range.from_kg,
        to_kg: last.range.to_kg,
        from_lb: first.range.from_lb,
        to_lb: last.range.to_lb,
    };
    let rows = if first.row == last.row {
        format!("row {} of {total}", first.row)
    } else {
        format!("rows {}–{} of {total}", first.row, last.row)
    };
    format!("{} ({}) · {rows}", range.lb(), range.kg())
}

/// The height the chart notes take under the table, mm, with `fill` for their
/// placeholders.
fn chart_notes_height(layout: &Layout, metrics: &Metrics, fill: &dyn Fn(&str) -> String) -> f64 {
    let size = layout.fonts.body;
    let lh = size * MM_PER_PT * 1.3;
    let lines: usize = layout
        .notes
        .chart_pages
        .iter()
        .map(|n| {
            metrics
                .wrap(&fill(n), Face::Regular, size, layout.text_width_mm() - 4.5)
                .len()
        })
        .sum();
    // Lines of notes, the line of what to do instead (up to two lines), gaps.
    (lines + INSTEAD_LINE_MAX) as f64 * lh + 6.0
}

/// The page height left for chart rows under the heading and column header and above
/// the chart notes, mm; or why the layout leaves too little, in millimetres a reader
/// can act on. Pure arithmetic on the layout and the notes (placeholders replaced by
/// `fill`), so [`check_layout`](super::check_layout) runs it before any Monte Carlo.
pub(super) fn chart_room(
    layout: &Layout,
    metrics: &Metrics,
    fill: &dyn Fn(&str) -> String,
) -> Result<f64, RenderError> {
    let heading_h = layout.fonts.heading * MM_PER_PT * 1.6;
    let probe = TableGeometry::new(layout, 0.0);
    let (top, bottom) = super::content_band(layout);
    let notes_h = chart_notes_height(layout, metrics, fill);
    let room = bottom - top - heading_h - probe.header_h - notes_h;
    // No row fits at all: the notes are what to shorten (a rows_per_page to reduce
    // would be 0 or less).
    if room < layout.row_height_mm {
        return Err(RenderError::DoesNotFit(format!(
            "a chart page has {:.0} mm under the column header and above the chart notes, less than one row ({} mm): the chart notes take {notes_h:.0} mm of the {:.0} mm between header and footer; shorten notes.md's chart-page notes by {:.0} mm, or use smaller fonts or margins",
            room.max(0.0),
            layout.row_height_mm,
            bottom - top,
            layout.row_height_mm - room
        )));
    }
    if let RowsPerPage::AtMost(n) = layout.rows_per_page {
        let wanted = n as f64 * layout.row_height_mm;
        if room < wanted {
            return Err(RenderError::DoesNotFit(format!(
                "rows_per_page {n} × row_height_mm {} mm needs {wanted:.0} mm but the page has {room:.0} mm under the column header and above the chart notes ({notes_h:.0} mm); reduce rows_per_page to {} or less, or make it \"fill\"",
                layout.row_height_mm,
                (room / layout.row_height_mm).floor().max(0.0)
            )));
        }
    }
    Ok(room)
}

/// Lines the line under a chart table that says where to find what to do instead may
/// take (its room is reserved by [`chart_notes_height`]).
const INSTEAD_LINE_MAX: usize = 2;

/// Under a chart table: on which page (`instead`, "page 6") what to do with a load on
/// the page's rows marked DO NOT RIG is, and that their reasons are in the engineering
/// annex; or that every row on the page passes. The verdicts themselves are in the
/// Result column.
fn instead_line(ctx: &Ctx<'_>, page_rows: &[usize], instead: &str) -> String {
    if page_rows.is_empty() {
        return String::new();
    }
    if page_rows.iter().any(|&i| {
        ctx.doc
            .rows
            .get(i)
            .is_some_and(|r| r.verdict != Verdict::Pass)
    }) {
        format!(
            "Rows marked DO NOT RIG: what to do instead, {instead}; why they fail: the full chart's engineering annex."
        )
    } else {
        "Every row on this page passes.".to_string()
    }
}

/// Under the table: the line of [`instead_line`], then the standard chart
/// notes.
fn draw_chart_notes(
    ctx: &Ctx<'_>,
    c: &mut Canvas<'_>,
    page_rows: &[usize],
    line: &str,
    mut y: f64,
) {
    let size = ctx.layout.fonts.body;
    let lh = size * MM_PER_PT * 1.3;
    let x = ctx.left();
    let all_pass = page_rows
        .iter()
        .filter_map(|&i| ctx.doc.rows.get(i))
        .all(|r| r.verdict == Verdict::Pass);
    let (face, color) = if all_pass {
        (Face::Regular, Rgb::BLACK)
    } else {
        (Face::Bold, Rgb::FAIL_TEXT)
    };
    for l in ctx.metrics.wrap(line, face, size, ctx.width()) {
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

/// The reasons of every row that does not pass, one entry a row, each kept whole on a
/// page where it fits one; an entry longer than a page continues under a label naming
/// it ("Row 5 · … (continued)").
pub(super) fn reason_pages<'a>(ctx: &Ctx<'a>) -> Vec<Canvas<'a>> {
    let doc = ctx.doc;
    let f = &ctx.layout.fonts;
    let failing: Vec<_> = doc
        .rows
        .iter()
        .filter(|r| r.verdict != Verdict::Pass)
        .collect();
    if failing.is_empty() {
        return Vec::new();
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
    for row in failing {
        // The rig follows: DO NOT RIG stands beside it.
        let title = format!(
            "Row {} · {} lb ({} kg) · {} — {}",
            row.row,
            table::cell_text(ColumnKey::MassLb, row),
            table::cell_text(ColumnKey::MassKg, row),
            row.instruction,
            row.verdict.label()
        );
        let rig = format!(
            "Parachutes {} · primary {} · sustainer {} · probe {:.2} m · delay {:.2} s",
            row.parachutes, row.primary, row.sustainer, row.probe_length_m, row.delay_s
        );
        let mut items: Vec<String> = row.reasons.clone();
        items.extend(row.notes.iter().map(|n| format!("note: {n}")));
        let none = items.is_empty();
        if none {
            items.push("(no reason given by the validation)".to_string());
        }
        let item_indent = if none { 4.5 } else { 8.0 };
        let gap = 2.0;
        let h = flow.paragraph_height(&title, Face::Bold, f.body, 0.0)
            + flow.paragraph_height(&rig, Face::Regular, f.body, 4.5)
            + items
                .iter()
                .map(|t| flow.paragraph_height(t, Face::Regular, f.body, item_indent))
                .sum::<f64>();
        flow.entry(h, format!("{title} (continued)"), f.body);
        flow.paragraph(&title, Face::Bold, f.body, 0.0, None);
        flow.paragraph(&rig, Face::Regular, f.body, 4.5, None);
        for item in &items {
            flow.paragraph(item, Face::Regular, f.body, item_indent, Some("–"));
        }
        flow.end_entry();
        flow.gap(gap);
    }
    flow.finish()
}

// ---------------------------------------------------------------------------------
// What to do instead, and the annex's divider
// ---------------------------------------------------------------------------------

/// The rigger's last pages: what to do with a load on a row not to rig, one entry for
/// each run of such rows sharing one instruction ([`Chart::not_to_rig_runs`]), its
/// weights in pounds first as the chart leads with them. None when every row passes.
pub(super) fn instruction_pages<'a>(ctx: &Ctx<'a>) -> Vec<Canvas<'a>> {
    let runs = ctx.doc.not_to_rig_runs();
    if runs.is_empty() {
        return Vec::new();
    }
    let f = &ctx.layout.fonts;
    let mut flow = Flow::new(ctx);
    flow.heading("A load on a row marked DO NOT RIG: what to do", f.heading);
    flow.paragraph(
        "Weigh the load and find its row in the chart. If the row is marked DO NOT RIG, do not fit the rig of any row to it: ballast it as its line says and rig it from the row named (weigh it again first), or refer it to the engineering authority.",
        Face::Regular,
        f.body,
        0.0,
        None,
    );
    flow.gap(2.0);
    for run in &runs {
        let title = format!(
            "{} · {} ({}) · {}",
            wording::capital(&run.rows()),
            run.range.lb(),
            run.range.kg(),
            run.instruction
        );
        let lh = f.body * MM_PER_PT * 1.3;
        let lines = ctx
            .metrics
            .wrap(&run.instead, Face::Regular, f.body, ctx.width() - 4.5)
            .len();
        flow.room(lh * (1 + lines) as f64 + 1.0);
        flow.paragraph(&title, Face::Bold, f.body, 0.0, None);
        flow.paragraph(
            &wording::capital(&run.instead),
            Face::Regular,
            f.body,
            4.5,
            None,
        );
        flow.gap(1.0);
    }
    flow.finish()
}

/// The page between the rigger's part (its `rigger_pages` pages) and the engineering
/// annex, listing the annex's sections with their first pages (`contents`).
pub(super) fn annex_divider<'a>(
    ctx: &Ctx<'a>,
    rigger_pages: usize,
    contents: &[(String, usize)],
) -> Canvas<'a> {
    let f = &ctx.layout.fonts;
    let mut flow = Flow::new(ctx);
    flow.gap(30.0);
    flow.paragraph("Engineering annex", Face::Bold, f.title, 0.0, None);
    flow.gap(3.0);
    flow.paragraph(
        &format!(
            "For the engineers who review the chart, not for rigging. A rigger rigs from pages 1–{rigger_pages} alone; nothing in this annex changes what they say."
        ),
        Face::Bold,
        f.body,
        0.0,
        None,
    );
    flow.gap(6.0);
    if !contents.is_empty() {
        flow.heading("In this annex", f.heading);
        let pairs: Vec<(String, String)> = contents
            .iter()
            .map(|(name, page)| (name.clone(), format!("page {page}")))
            .collect();
        flow.key_values(&pairs, f.body, ctx.width() - 30.0);
    }
    let mut pages = flow.finish();
    // The divider is one page; contents that ran over would be a bug of the layout's
    // fonts, and the first page still says what it must.
    pages.truncate(1);
    pages.pop().unwrap_or_else(|| ctx.canvas())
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
            "Impact velocity against ambient temperature".to_string()
        } else {
            "Impact velocity against ambient temperature (continued)".to_string()
        };
        flow.heading(&heading, f.heading);
        flow.paragraph(&caption, Face::Regular, f.body, 0.0, None);
        flow.gap(2.0);
        let top = flow.y;
        let mut pages = flow.finish();
        let Some(mut page) = pages.pop() else {
            continue;
        };
        book.extend(pages);
        let rows = chunk.len().div_ceil(cols).max(1);
        let h = ((ctx.bottom - top) / rows as f64 - gap).min(w * 0.95);
        for (k, spec) in chunk.iter().enumerate() {
            let x = ctx.left() + (k % cols) as f64 * (w + gap);
            let y = top + (k / cols) as f64 * (h + gap);
            place_plot(ctx, book, &mut page, spec, (x, y), (w, h))?;
        }
        book.push(page);
    }
    Ok(())
}

/// Every row against its mass at the temperature that decided it (see
/// [`figures::exceedance_plot`]), with a caption that names the rows not passing, so a
/// reader can name them from the page even where a label found no room in the plot.
pub(super) fn exceedance_page<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) -> Result<(), RenderError> {
    let doc = ctx.doc;
    if doc.rows.iter().all(|r| r.deciding.is_none()) {
        return Ok(());
    }
    let f = &ctx.layout.fonts;
    let alpha = doc.validation.claim.per_judgement_error_rate;
    let rows_of = |v: Verdict| -> String {
        let rows: Vec<usize> = doc
            .rows
            .iter()
            .filter(|r| r.verdict == v && r.deciding.is_some())
            .map(|r| r.row)
            .collect();
        match rows.len() {
            0 => "none".to_string(),
            1 => format!("row\u{a0}{}", rows[0]),
            _ => format!("rows\u{a0}{}", wording::number_list(&rows)),
        }
    };
    let caption = format!(
        "One marker for every row, placed at the middle of its mass range, for the temperature and load whose judgement decided its verdict: the estimated share of landings faster than {limit} m/s, with a whisker from the sequential test's lower to its upper bound ({both} confidence together, each end at {each}). A row passes when its upper bound is at or below the dashed criterion line ({max} %){estimate}. Both axes are logarithmic.",
        limit = ctx.values.get("limit").cloned().unwrap_or_default(),
        both = wording::confidence(1.0 - 2.0 * alpha),
        each = wording::confidence(1.0 - alpha),
        max = ctx.values.get("max_percent").cloned().unwrap_or_default(),
        estimate = if doc
            .rows
            .iter()
            .any(|r| r.deciding.is_some_and(|d| d.judged_on == JudgedOn::Estimate))
        {
            "; a row judged on the estimate, when its marker is"
        } else {
            ""
        },
    );
    let named = format!(
        "Not to be rigged, labelled with their row numbers: FAIL (triangles) {}; UNDECIDED (squares) {}.",
        rows_of(Verdict::Fail),
        rows_of(Verdict::Undecided)
    );
    let mut flow = Flow::new(ctx);
    flow.heading("Exceedance against mass", f.heading);
    flow.paragraph(&caption, Face::Regular, f.body, 0.0, None);
    flow.gap(1.0);
    let claim = &doc.validation.claim;
    if claim.judgements > 0 {
        // The statistical method, named once, here in the engineering part; the title
        // page gives only its promise.
        flow.paragraph(
            &format!(
                "How the verdicts were decided: {} (The method and its assumptions: the tool's docs/reliability.md.)",
                claim.statement()
            ),
            Face::Regular,
            f.body,
            0.0,
            None,
        );
        flow.gap(1.0);
    }
    flow.paragraph(&named, Face::Bold, f.body, 0.0, None);
    flow.gap(2.0);
    let top = flow.y;
    let mut pages = flow.finish();
    let Some(mut page) = pages.pop() else {
        return Ok(());
    };
    book.extend(pages);
    let h = (ctx.bottom - top).min(ctx.width() * 1.1);
    let spec = figures::exceedance_plot(doc, plot_font(ctx));
    place_plot(
        ctx,
        book,
        &mut page,
        &spec,
        (ctx.left(), top),
        (ctx.width(), h),
    )?;
    book.push(page);
    Ok(())
}

// ---------------------------------------------------------------------------------
// Design page
// ---------------------------------------------------------------------------------

/// The first column of the table of rows changed from the solver's rig, mm.
const CHANGED_LABEL_MM: f64 = 40.0;

/// How far a held-back row's parts are indented under its title, mm.
const HELD_BACK_INDENT_MM: f64 = 4.5;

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
    if !design.tradeoff.is_empty() {
        flow.heading("Field settings: what each budget passes", f.heading);
        flow.key_values(&design.tradeoff, f.body, 55.0);
        flow.gap(4.0);
    }
    flow.heading("Design space and search budget", f.heading);
    flow.key_values(&design.budget, f.body, 40.0);
    flow.gap(4.0);
    changed_rows(&mut flow, &design.changed, f);
    if !design.held_back.is_empty() {
        flow.gap(3.2);
        flow.heading(
            "Rows that do not pass: what held them back, how they fail",
            f.heading,
        );
        flow.paragraph(
            "Held back by: the bounds of the design space the row's best rig sits on (a window's edge, a range's end, the chart's few field settings, the narrowest row); a wider space may help there, and design --suggest tries it. Fails: the landings above the limit at the deciding temperature, from cases of their own (a description, not a verdict), by how they came about, and the variables whose mean over them is furthest from their mean over all, in standard deviations. Braking: the share of landings above the limit at the coldest and the hottest temperature, from fewer cases of their own, and whether most were stopped too high and fell or slowed too little by the primary. Families, where no bound held the row: the row's rig with each primary pack nearest the target, at its worst temperature.",
            Face::Regular,
            f.body,
            0.0,
            None,
        );
        flow.gap(1.5);
    }
    for h in &design.held_back {
        held_back_row(ctx, &mut flow, h);
    }
    book.extend(flow.finish());
}

/// The rows changed from the solver's rig under their heading (in the fonts `f`): a
/// table of two columns, each entry kept whole on a page — the row (its
/// weights and verdict, a changed rig that does not pass named with DO NOT RIG), and
/// what changed; a sentence saying so where none changed.
fn changed_rows(flow: &mut Flow<'_, '_>, changed: &[DesignChange], f: &FontSizes) {
    flow.heading("Rows changed from the solver's rig", f.heading);
    if changed.is_empty() {
        flow.paragraph(
            "None: every row keeps the solver's rig.",
            Face::Regular,
            f.body,
            0.0,
            None,
        );
        return;
    }
    flow.key_values(
        &[(
            "Row · result".to_string(),
            "Weights: what changed from the solver's rig".to_string(),
        )],
        f.body,
        CHANGED_LABEL_MM,
    );
    flow.gap(0.8);
    for c in changed {
        // The label on one line (a wrapped label would interleave with the value
        // for a reader of the text); DO NOT RIG leads the value of a row not to rig.
        let instead = match c.verdict {
            Verdict::Pass => String::new(),
            _ => format!("{DO_NOT_RIG} · "),
        };
        flow.key_values(
            &[(
                format!("Row {} · {}", c.row, c.verdict.label()),
                format!(
                    "{instead}{} ({}): {}",
                    c.range.lb(),
                    c.range.kg(),
                    c.changes.join("; ")
                ),
            )],
            f.body,
            CHANGED_LABEL_MM,
        );
        flow.gap(0.8);
    }
}

/// One row that does not pass, kept whole on a page: its title, then each part a
/// paragraph (indented) or a list of items under its label (deeper, dashed) — the
/// bounds and the families are lists, not run-on sentences.
fn held_back_row(ctx: &Ctx<'_>, flow: &mut Flow<'_, '_>, h: &DiagnosedRow) {
    let f = &ctx.layout.fonts;
    let lh = f.body * MM_PER_PT * 1.3;
    let indent = HELD_BACK_INDENT_MM;
    let range = h.range;
    let title = format!(
        "Row {} · {} ({}) · {DO_NOT_RIG} — {}",
        h.row,
        range.lb(),
        range.kg(),
        h.verdict.label()
    );
    let parts = held_back_parts(h);
    let item_indent = indent + 4.0;
    let lines: usize = parts
        .iter()
        .map(|(p, items)| {
            ctx.metrics
                .wrap(p, Face::Regular, f.body, ctx.width() - indent)
                .len()
                + items
                    .iter()
                    .map(|i| {
                        ctx.metrics
                            .wrap(i, Face::Regular, f.body, ctx.width() - item_indent)
                            .len()
                    })
                    .sum::<usize>()
        })
        .sum();
    flow.room(lh * (1 + lines) as f64 + 0.8);
    flow.paragraph(&title, Face::Bold, f.body, 0.0, None);
    for (p, items) in &parts {
        flow.paragraph(p, Face::Regular, f.body, indent, None);
        for item in items {
            flow.paragraph(item, Face::Regular, f.body, item_indent, Some("–"));
        }
    }
    flow.gap(0.8);
}

/// The parts of a held-back row, each a paragraph and the items listed under it: what
/// held it back (a list where more than one bound did), how it fails, its braking
/// where known, and its families where no bound held it.
fn held_back_parts(h: &DiagnosedRow) -> Vec<(String, Vec<String>)> {
    let mut parts: Vec<(String, Vec<String>)> = Vec::new();
    match h.bounds.as_slice() {
        [] => {}
        [one] => parts.push((format!("Held back by: {one}."), Vec::new())),
        many => parts.push(("Held back by:".to_string(), many.to_vec())),
    }
    parts.push((format!("Fails: {}.", h.failure), Vec::new()));
    if !h.braking.is_empty() {
        parts.push((format!("Braking: {}.", h.braking), Vec::new()));
    }
    if let Some((lead, families)) = h.families.split_first() {
        parts.push((format!("Families: {lead}"), families.to_vec()));
    }
    parts
}

// ---------------------------------------------------------------------------------
// Changes
// ---------------------------------------------------------------------------------

/// The changes against a previous chart: the summary with directions, then each
/// section of [`compare::sections`] (weights, causes, verdicts, rigs, rows,
/// estimates), every entry kept whole on a page.
pub(super) fn change_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) {
    let Some(changes) = &ctx.doc.changes else {
        return;
    };
    let f = &ctx.layout.fonts;
    let mut flow = Flow::new(ctx);
    flow.heading("Changes against the previous chart", f.heading);
    flow.paragraph(&compare::summary(changes), Face::Bold, f.body, 0.0, None);
    flow.paragraph(
        &format!("Compared with {}.", changes.against),
        Face::Regular,
        f.body,
        0.0,
        None,
    );
    flow.gap(2.0);
    let indent = 4.5;
    for section in compare::sections(changes) {
        flow.gap(1.5);
        flow.heading(&section.heading, f.body * 1.1);
        for (title, detail) in &section.entries {
            if title.is_empty() {
                let h = flow.paragraph_height(detail, Face::Regular, f.body, indent);
                flow.entry(h, String::new(), f.body);
                flow.end_entry();
                flow.paragraph(detail, Face::Regular, f.body, indent, Some("•"));
                continue;
            }
            let h = flow.paragraph_height(title, Face::Bold, f.body, 0.0)
                + flow.paragraph_height(detail, Face::Regular, f.body, indent);
            flow.entry(h, format!("{title} (continued)"), f.body);
            flow.paragraph(title, Face::Bold, f.body, 0.0, None);
            flow.paragraph(detail, Face::Regular, f.body, indent, None);
            flow.end_entry();
            flow.gap(1.0);
        }
    }
    book.extend(flow.finish());
}
