//! The rigging chart as a PDF for the field handbook.
//!
//! [`render`] is pure: the same [`ChartDoc`] and [`Layout`] give the same bytes, with
//! no clock, no randomness and no I/O. Pages, in order:
//!
//! 1. title page: system, environment envelope, acceptance criteria, summary,
//!    provenance (every data and template file with its SHA-256), standard notes;
//! 2. the chart: one line per rigging row, column headers repeated on every page,
//!    rows that fail or are undecided shaded and marked, with the standard chart notes
//!    under the table;
//! 3. the reasons of every row that does not pass (omitted when all pass);
//! 4. plots: impact-velocity percentile bands against temperature, and exceedance of
//!    every row against mass (full range and close to the criterion);
//! 5. the changes against a previous chart, when the model has them.
//!
//! Every page has a running header (title, system) and footer (provenance short form,
//! "Page N of M"). Text is set in embedded, subset DejaVu Sans faces.
//!
//! Determinism: printpdf names fonts and images with a process-wide counter and
//! writes a random document ID. Here fonts and images get fixed resource names, the
//! document ID is derived from a SHA-256 of the model and layout, and the Info
//! dictionary carries no dates.

mod canvas;
mod table;

use std::collections::BTreeMap;

use printpdf::{
    Mm, ParsedFont, PdfDocument, PdfFont, PdfPage, PdfSaveOptions, RawImage, RawImageData,
    RawImageFormat, XObject, XObjectId,
};
use sha2::{Digest, Sha256};

use super::layout::{fill, Align, Layout, MM_PER_PT};
use super::model::{hex, ChangeLine, ChartDoc, Verdict};
use super::plots::{self, group_thousands, PlotError, PlotSpec};
use canvas::{Canvas, Face, Metrics, Rgb, TextRun};
use table::TableGeometry;

/// Version of this renderer, part of the document-ID hash.
const RENDERER: &str = concat!("retrorig-pdf/", env!("CARGO_PKG_VERSION"));

/// Plot canvases use this many SVG units per point (finer than 1 pt for thin lines).
const PLOT_UNITS_PER_PT: f64 = 2.0;

/// Why a chart could not be rendered.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RenderError {
    /// An embedded font could not be used.
    #[error("font: {0}")]
    Font(String),
    /// Some text uses a character the embedded fonts do not have.
    #[error("character {ch:?} (U+{code:04X}) in \"{text}\" is not in DejaVu Sans; replace it", code = *ch as u32)]
    MissingGlyph {
        /// The character.
        ch: char,
        /// The text it appeared in.
        text: String,
    },
    /// A chart cell does not fit its column even squeezed and wrapped.
    #[error("row {row}: \"{text}\" does not fit column \"{column}\" ({width_mm} mm); widen it in chart-layout.json")]
    CellTooWide {
        /// Column title.
        column: String,
        /// 1-based row number.
        row: usize,
        /// The cell text.
        text: String,
        /// Column width, mm.
        width_mm: f64,
    },
    /// The layout leaves too little room for something.
    #[error("layout: {0}")]
    DoesNotFit(String),
    /// A plot could not be drawn.
    #[error(transparent)]
    Plot(#[from] PlotError),
    /// printpdf or lopdf reported a problem while writing the file.
    #[error("PDF writer: {0}")]
    Pdf(String),
}

/// Renders `doc` as PDF bytes using `layout`.
///
/// # Errors
/// See [`RenderError`]; printpdf warnings are errors too, so a chart with a dropped
/// glyph or broken resource is never written.
pub fn render(doc: &ChartDoc, layout: &Layout) -> Result<Vec<u8>, RenderError> {
    let metrics = Metrics::load().map_err(RenderError::Font)?;
    let ctx = Ctx::new(doc, layout, &metrics);
    let mut book = Book::default();
    title_pages(&ctx, &mut book);
    chart_pages(&ctx, &mut book)?;
    reason_pages(&ctx, &mut book);
    band_pages(&ctx, &mut book)?;
    exceedance_page(&ctx, &mut book)?;
    change_pages(&ctx, &mut book);
    let pages = finish_pages(&ctx, book.pages)?;
    write_pdf(doc, layout, pages, book.images)
}

/// Everything page builders share.
struct Ctx<'a> {
    doc: &'a ChartDoc,
    layout: &'a Layout,
    metrics: &'a Metrics,
    values: BTreeMap<&'static str, String>,
    /// Content area between running header and footer, mm from the top.
    top: f64,
    bottom: f64,
}

impl<'a> Ctx<'a> {
    fn new(doc: &'a ChartDoc, layout: &'a Layout, metrics: &'a Metrics) -> Self {
        let hf = layout.fonts.header_footer * MM_PER_PT;
        let top = layout.margins.top + hf * 1.3 + 5.0;
        let bottom = layout.page.height_mm - layout.margins.bottom - hf * 1.3 - 4.0;
        Self {
            doc,
            layout,
            metrics,
            values: placeholder_values(doc),
            top,
            bottom,
        }
    }

    fn left(&self) -> f64 {
        self.layout.margins.left
    }

    fn width(&self) -> f64 {
        self.layout.text_width_mm()
    }

    fn canvas(&self) -> Canvas<'a> {
        Canvas::new(self.metrics, self.layout.page.height_mm)
    }

    fn fill(&self, text: &str) -> String {
        fill(text, &self.values)
    }
}

/// Trims a number to at most `decimals` digits, without trailing zeros.
fn trim_number(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

fn placeholder_values(doc: &ChartDoc) -> BTreeMap<&'static str, String> {
    let p = &doc.provenance;
    let c = doc.exceedance_criterion;
    BTreeMap::from([
        ("title", doc.title.clone()),
        ("system", doc.system_description.clone()),
        ("tool_version", p.tool_version.clone()),
        ("seed", p.seed.to_string()),
        (
            "cases",
            group_thousands(p.cases_per_row_temperature as f64, 0),
        ),
        ("data_hash", p.short_data_hash()),
        ("limit", trim_number(c.limit_mps, 3)),
        ("max_percent", trim_number(c.max_fraction * 100.0, 3)),
    ])
}

/// Pages and images built so far.
#[derive(Default)]
struct Book<'m> {
    pages: Vec<Canvas<'m>>,
    images: Vec<(XObjectId, RawImage)>,
}

impl<'m> Book<'m> {
    fn add_image(&mut self, img: plots::RgbImage) -> XObjectId {
        let id = XObjectId(format!("RRPLOT{:03}", self.images.len() + 1));
        let raw = RawImage {
            pixels: RawImageData::U8(img.pixels),
            width: img.width as usize,
            height: img.height as usize,
            data_format: RawImageFormat::RGB8,
            tag: Vec::new(),
        };
        self.images.push((id.clone(), raw));
        id
    }
}

/// Flowing text placed top to bottom, starting new pages as needed.
struct Flow<'c, 'a> {
    ctx: &'c Ctx<'a>,
    pages: Vec<Canvas<'a>>,
    y: f64,
}

impl<'c, 'a> Flow<'c, 'a> {
    fn new(ctx: &'c Ctx<'a>) -> Self {
        Self {
            ctx,
            pages: vec![ctx.canvas()],
            y: ctx.top,
        }
    }

    /// The current page, after starting a new one if `h` mm do not fit.
    fn room(&mut self, h: f64) -> &mut Canvas<'a> {
        if self.y + h > self.ctx.bottom && self.y > self.ctx.top {
            self.pages.push(self.ctx.canvas());
            self.y = self.ctx.top;
        }
        let last = self.pages.len() - 1;
        &mut self.pages[last]
    }

    fn gap(&mut self, mm: f64) {
        self.y += mm;
    }

    /// A bold heading, kept on the same page as the next lines.
    fn heading(&mut self, text: &str, size: f64) {
        let lh = size * MM_PER_PT * 1.25;
        let x = self.ctx.left();
        self.room(lh + 14.0);
        let baseline = self.y + size * MM_PER_PT * 0.95;
        self.pages_last().text(
            x,
            baseline,
            Align::Left,
            &TextRun::new(text, Face::Bold, size),
        );
        self.y += lh + 0.8;
    }

    fn pages_last(&mut self) -> &mut Canvas<'a> {
        let last = self.pages.len() - 1;
        &mut self.pages[last]
    }

    /// A wrapped paragraph; `bullet` hangs in the left indent.
    fn paragraph(&mut self, text: &str, face: Face, size: f64, indent: f64, bullet: Option<&str>) {
        let lh = size * MM_PER_PT * 1.3;
        let x = self.ctx.left() + indent;
        let lines = self
            .ctx
            .metrics
            .wrap(text, face, size, self.ctx.width() - indent);
        for (i, line) in lines.iter().enumerate() {
            self.room(lh);
            let baseline = self.y + size * MM_PER_PT * 0.95;
            let c = self.pages_last();
            if i == 0 {
                if let Some(b) = bullet {
                    c.text(x - 3.5, baseline, Align::Left, &TextRun::new(b, face, size));
                }
            }
            c.text(x, baseline, Align::Left, &TextRun::new(line, face, size));
            self.y += lh;
        }
    }

    /// Label–value lines: label bold in a column `label_w` wide, value wrapped beside it.
    fn key_values(&mut self, pairs: &[(String, String)], size: f64, label_w: f64) {
        let lh = size * MM_PER_PT * 1.3;
        let x = self.ctx.left();
        for (label, value) in pairs {
            let lines =
                self.ctx
                    .metrics
                    .wrap(value, Face::Regular, size, self.ctx.width() - label_w);
            let label_lines = self
                .ctx
                .metrics
                .wrap(label, Face::Bold, size, label_w - 2.0);
            let n = lines.len().max(label_lines.len()).max(1);
            self.room(lh * n as f64);
            let top = self.y;
            let c = self.pages_last();
            for (i, l) in label_lines.iter().enumerate() {
                let baseline = top + size * MM_PER_PT * 0.95 + i as f64 * lh;
                c.text(x, baseline, Align::Left, &TextRun::new(l, Face::Bold, size));
            }
            for (i, l) in lines.iter().enumerate() {
                let baseline = top + size * MM_PER_PT * 0.95 + i as f64 * lh;
                c.text(
                    x + label_w,
                    baseline,
                    Align::Left,
                    &TextRun::new(l, Face::Regular, size),
                );
            }
            self.y = top + lh * n as f64;
        }
    }

    fn finish(self) -> Vec<Canvas<'a>> {
        self.pages
    }
}

// ---------------------------------------------------------------------------------
// Title page
// ---------------------------------------------------------------------------------

fn title_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) {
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

fn summary_pairs(doc: &ChartDoc) -> Vec<(String, String)> {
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

fn provenance_pairs(doc: &ChartDoc) -> Vec<(String, String)> {
    let p = &doc.provenance;
    vec![
        ("Tool".to_string(), p.tool_version.clone()),
        ("Seed".to_string(), p.seed.to_string()),
        (
            "Cases".to_string(),
            format!(
                "{} per row and temperature (more where a result was close)",
                group_thousands(p.cases_per_row_temperature as f64, 0)
            ),
        ),
        ("Data set hash".to_string(), p.short_data_hash()),
    ]
}

/// File hashes, one per line, in a smaller size so a SHA-256 fits beside its name.
fn provenance_files(flow: &mut Flow<'_, '_>, doc: &ChartDoc, label_w: f64) {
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

fn chart_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) -> Result<(), RenderError> {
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
    let pages = table::paginate(&fitted, layout, &g);
    let titles: Vec<String> = layout.columns.iter().map(|c| ctx.fill(&c.title)).collect();
    let reasons_page = book.pages.len() + pages.len() + 1;
    let total = ctx.doc.rows.len();
    for page_rows in &pages {
        let mut c = ctx.canvas();
        let first = page_rows.first().map_or(0, |i| i + 1);
        let last = page_rows.last().map_or(0, |i| i + 1);
        let heading = format!("Rigging chart — rows {first}–{last} of {total}");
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
    let line = if not_passing.is_empty() {
        "Every row on this page passes.".to_string()
    } else {
        format!(
            "Not passing on this page: row {}. Reasons on page {reasons_page}.",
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

fn reason_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) {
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
            table::cell_text(super::layout::ColumnKey::MassLb, i + 1, row),
            table::cell_text(super::layout::ColumnKey::MassKg, i + 1, row),
            row.verdict.label()
        );
        flow.room(f.body * MM_PER_PT * 4.0);
        flow.paragraph(&title, Face::Bold, f.body, 0.0, None);
        let rig = format!(
            "Parachutes {} · primary {} · sustainer {} · probe {:.2} m · delay {:.2} s",
            row.parachutes, row.primary, row.sustainer, row.probe_length_m, row.delay_s
        );
        flow.paragraph(&rig, Face::Regular, f.body, 4.5, None);
        if row.reasons.is_empty() {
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
    let img = plots::render_rgb(spec, to_units(w_mm), to_units(h_mm), scale)?;
    let id = book.add_image(img);
    page.image(&id, x, y, h_mm, dpi);
    Ok(())
}

/// Plot text size in canvas units: the table size, so plots read like the chart.
fn plot_font(ctx: &Ctx<'_>) -> f64 {
    ctx.layout.fonts.table.max(8.5) * PLOT_UNITS_PER_PT
}

fn band_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) -> Result<(), RenderError> {
    let specs = plots::temperature_band_plots(ctx.doc, plot_font(ctx));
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

fn exceedance_page<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) -> Result<(), RenderError> {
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
    let full = plots::exceedance_plot(ctx.doc, "All rows, full range", None, font);
    let zoom_top = max_pct * 4.0;
    let zoom = plots::exceedance_plot(
        ctx.doc,
        &format!(
            "Close to the criterion (0 to {} %)",
            trim_number(zoom_top, 2)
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

fn change_pages<'a>(ctx: &Ctx<'a>, book: &mut Book<'a>) {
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
    format!(
        "{}–{} lb ({}–{} kg) · {}",
        group_thousands(c.from_lb, 0),
        group_thousands(c.to_lb, 0),
        group_thousands(c.from_kg, 0),
        group_thousands(c.to_kg, 0),
        c.kind.label()
    )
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

// ---------------------------------------------------------------------------------
// Running header and footer, and writing the file
// ---------------------------------------------------------------------------------

fn finish_pages(ctx: &Ctx<'_>, pages: Vec<Canvas<'_>>) -> Result<Vec<PdfPage>, RenderError> {
    let total = pages.len();
    let page = ctx.layout.page;
    pages
        .into_iter()
        .enumerate()
        .map(|(i, mut c)| {
            running_texts(ctx, &mut c, i + 1, total);
            let ops = c
                .finish()
                .map_err(|(ch, text)| RenderError::MissingGlyph { ch, text })?;
            Ok(PdfPage::new(
                Mm(page.width_mm as f32),
                Mm(page.height_mm as f32),
                ops,
            ))
        })
        .collect()
}

fn running_texts(ctx: &Ctx<'_>, c: &mut Canvas<'_>, page: usize, pages: usize) {
    let layout = ctx.layout;
    let size = layout.fonts.header_footer;
    let mut values = ctx.values.clone();
    values.insert("page", page.to_string());
    values.insert("pages", pages.to_string());
    let lh = size * MM_PER_PT * 1.3;
    let left = ctx.left();
    let right = left + ctx.width();
    let header_base = layout.margins.top + size * MM_PER_PT * 0.95;
    let header = &layout.header;
    pair(
        ctx,
        c,
        header_base,
        (&fill(&header.left, &values), Face::Bold),
        &fill(&header.right, &values),
    );
    c.rule(
        (left, layout.margins.top + lh + 1.0),
        (right, layout.margins.top + lh + 1.0),
        0.5,
        Rgb::GREY,
    );
    let footer_base = layout.page.height_mm - layout.margins.bottom;
    let rule_y = footer_base - lh - 0.6;
    c.rule((left, rule_y), (right, rule_y), 0.5, Rgb::GREY);
    let footer = &layout.footer;
    pair(
        ctx,
        c,
        footer_base,
        (&fill(&footer.left, &values), Face::Regular),
        &fill(&footer.right, &values),
    );
}

/// Draws `left` flush left and `right` flush right on one baseline. When both do
/// not fit, the longer one is shortened with "…" (the full texts are on the title
/// page; page numbers are short and so survive).
fn pair(
    ctx: &Ctx<'_>,
    c: &mut Canvas<'_>,
    baseline: f64,
    (left, left_face): (&str, Face),
    right: &str,
) {
    let size = ctx.layout.fonts.header_footer;
    let m = ctx.metrics;
    let room = ctx.width() - 6.0;
    let left_w = m.width_mm(left, left_face, size);
    let right_w = m.width_mm(right, Face::Regular, size);
    let (left_text, right_text) = if left_w + right_w <= room {
        (left.to_string(), right.to_string())
    } else if left_w >= right_w {
        let keep = right_w.min(room / 2.0);
        (
            shorten(m, left, left_face, size, room - keep),
            shorten(m, right, Face::Regular, size, keep),
        )
    } else {
        let keep = left_w.min(room / 2.0);
        (
            shorten(m, left, left_face, size, keep),
            shorten(m, right, Face::Regular, size, room - keep),
        )
    };
    c.text(
        ctx.left(),
        baseline,
        Align::Left,
        &TextRun::new(&left_text, left_face, size),
    );
    c.text(
        ctx.left() + ctx.width(),
        baseline,
        Align::Right,
        &TextRun::new(&right_text, Face::Regular, size),
    );
}

/// `text`, cut with "…" to fit `width_mm`.
fn shorten(m: &Metrics, text: &str, face: Face, size: f64, width_mm: f64) -> String {
    if m.width_mm(text, face, size) <= width_mm {
        return text.to_string();
    }
    let mut chars: Vec<char> = text.chars().collect();
    while !chars.is_empty() {
        chars.pop();
        let candidate: String = chars.iter().collect::<String>().trim_end().to_string() + "…";
        if m.width_mm(&candidate, face, size) <= width_mm {
            return candidate;
        }
    }
    String::new()
}

fn write_pdf(
    doc: &ChartDoc,
    layout: &Layout,
    pages: Vec<PdfPage>,
    images: Vec<(XObjectId, RawImage)>,
) -> Result<Vec<u8>, RenderError> {
    let mut pdf = PdfDocument::new(&doc.title);
    pdf.metadata.info.subject = doc.system_description.clone();
    pdf.metadata.info.creator = doc.provenance.tool_version.clone();
    pdf.metadata.info.producer = RENDERER.to_string();
    for face in Face::ALL {
        let mut font_warnings = Vec::new();
        let parsed = ParsedFont::from_bytes(face.bytes(), 0, &mut font_warnings)
            .ok_or_else(|| RenderError::Font(format!("{face:?} does not parse")))?;
        pdf.resources
            .fonts
            .map
            .insert(face.resource_id(), PdfFont::new(parsed));
    }
    for (id, image) in images {
        pdf.resources.xobjects.map.insert(id, XObject::Image(image));
    }
    pdf.pages = pages;
    let options = PdfSaveOptions {
        optimize: true,
        subset_fonts: true,
        secure: true,
        image_optimization: None,
    };
    let mut warnings = Vec::new();
    let mut lo = pdf.to_lopdf_document(&options, &mut warnings);
    if let Some(w) = warnings.first() {
        return Err(RenderError::Pdf(format!(
            "{} warning(s), first on page {}: {}",
            warnings.len(),
            w.page,
            w.msg
        )));
    }
    fix_metadata(&mut lo, &document_id(doc, layout))?;
    lo.compress();
    let mut bytes = Vec::new();
    lo.save_to(&mut bytes)
        .map_err(|e| RenderError::Pdf(format!("could not serialise: {e}")))?;
    Ok(bytes)
}

/// 16 bytes naming this exact content: SHA-256 of the model, the layout and the
/// renderer version.
fn document_id(doc: &ChartDoc, layout: &Layout) -> Vec<u8> {
    let mut h = Sha256::new();
    h.update(RENDERER.as_bytes());
    h.update(serde_json::to_vec(doc).unwrap_or_default());
    h.update(format!("{layout:?}").as_bytes());
    h.finalize()[..16].to_vec()
}

/// Replaces printpdf's random trailer ID with `id` and drops the Info entries that
/// carry dates or nothing.
fn fix_metadata(lo: &mut lopdf::Document, id: &[u8]) -> Result<(), RenderError> {
    use lopdf::{Object, StringFormat};
    let id_string = || Object::String(id.to_vec(), StringFormat::Hexadecimal);
    lo.trailer
        .set("ID", Object::Array(vec![id_string(), id_string()]));
    let info_ref = lo
        .trailer
        .get(b"Info")
        .and_then(Object::as_reference)
        .map_err(|e| RenderError::Pdf(format!("no Info dictionary: {e}")))?;
    let info = lo
        .get_object_mut(info_ref)
        .and_then(Object::as_dict_mut)
        .map_err(|e| RenderError::Pdf(format!("bad Info dictionary: {e}")))?;
    for key in [
        "CreationDate",
        "ModDate",
        "GTS_PDFXVersion",
        "Trapped",
        "Identifier",
        "Keywords",
        "Author",
    ] {
        info.remove(key.as_bytes());
    }
    info.set(
        "Keywords",
        Object::string_literal(format!("retrorig; id {}", hex(id))),
    );
    Ok(())
}
