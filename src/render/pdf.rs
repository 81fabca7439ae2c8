//! The rigging chart as a PDF for the field handbook. [`render`] is pure: the same
//! [`Chart`] and [`Layout`] give the same bytes, with no clock, no randomness and no
//! I/O. What the pages are, in which order, and how the bytes stay the same: see
//! docs/outputs.md, "The chart's PDF".
//!
//! This file holds the document: its pages in order, the running header and footer,
//! and the PDF written with fixed names and ID. `pdf/pages.rs` builds the prose and
//! plot pages, `pdf/table.rs` the chart table, `pdf/flow.rs` flowing text,
//! `pdf/canvas.rs` draws, and `pdf/sheet.rs` sets other documents on these pages.

mod canvas;
mod flow;
mod pages;
pub mod sheet;
mod table;

use std::collections::BTreeMap;

use printpdf::{
    Mm, ParsedFont, PdfDocument, PdfFont, PdfPage, PdfSaveOptions, RawImage, RawImageData,
    RawImageFormat, XObject, XObjectId,
};
use sha2::{Digest, Sha256};

use super::layout::{fill, Align, Layout, LayoutError, Sections, MM_PER_PT};
use crate::chart::model::{hex, Chart};
use crate::output::plot::{self, PlotError};
use crate::output::wording;
use canvas::{Canvas, Face, Metrics, Rgb, TextRun};

/// Version of this renderer, part of the document-ID hash.
const RENDERER: &str = concat!("retrorig-pdf/", env!("CARGO_PKG_VERSION"));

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
pub fn render(doc: &Chart, layout: &Layout) -> Result<Vec<u8>, RenderError> {
    let metrics = Metrics::load().map_err(|e| RenderError::Font(e.to_string()))?;
    let ctx = Ctx::new(doc, layout, &metrics);
    let mut book = Book::default();
    // The rigger's part: the title page, the chart pages and what to do with a load on
    // a row not to rig; then, behind a divider, the engineering annex. The rigger-only
    // print is the first part exactly.
    pages::title_pages(&ctx, &mut book);
    let annex = layout.sections == Sections::All;
    // The instructions are laid out first so each chart page can name the page they
    // are on; they are placed after the chart pages.
    let instructions = pages::instruction_pages(&ctx);
    pages::chart_pages(&ctx, &mut book, instructions.len())?;
    book.extend(instructions);
    if annex {
        let divider_at = book.len();
        let mut contents: Vec<(String, usize)> = Vec::new();
        // 1-based, counting the divider that goes before them.
        let mut section = |book: &mut Book<'_>, name: &str, start: usize| {
            if book.len() > start {
                contents.push((name.to_string(), start + 2));
            }
        };
        let start = book.len();
        book.extend(pages::reason_pages(&ctx));
        section(&mut book, "Why each row not to rig fails", start);
        let start = book.len();
        pages::band_pages(&ctx, &mut book)?;
        section(&mut book, "Impact velocity against temperature", start);
        let start = book.len();
        pages::exceedance_page(&ctx, &mut book)?;
        section(
            &mut book,
            "Exceedance against mass; how the verdicts were decided",
            start,
        );
        let start = book.len();
        pages::design_pages(&ctx, &mut book);
        section(
            &mut book,
            "The design: field settings, changes, rows held back",
            start,
        );
        let start = book.len();
        pages::change_pages(&ctx, &mut book);
        section(&mut book, "Changes against the previous chart", start);
        let divider = pages::annex_divider(&ctx, divider_at, &contents);
        book.insert(divider_at, divider);
    }
    let pages = finish_pages(&ctx, book.pages)?;
    write_pdf(doc, layout, pages, book.images)
}

/// The page a document is laid out on: the layout, the fonts' metrics and the
/// content area between running header and footer. What flowing text needs, for the
/// chart and for any other document set on the handbook's pages ([`sheet`]).
struct Frame<'a> {
    layout: &'a Layout,
    metrics: &'a Metrics,
    /// Content area between running header and footer, mm from the top.
    top: f64,
    bottom: f64,
}

impl<'a> Frame<'a> {
    fn new(layout: &'a Layout, metrics: &'a Metrics) -> Self {
        let (top, bottom) = content_band(layout);
        Self {
            layout,
            metrics,
            top,
            bottom,
        }
    }

    /// The left edge of the text block as pages are drawn; odd pages are shifted by
    /// the gutter when they are finished.
    fn left(&self) -> f64 {
        self.layout.margins.left
    }

    fn width(&self) -> f64 {
        self.layout.text_width_mm()
    }

    fn canvas(&self) -> Canvas<'a> {
        Canvas::new(self.metrics, self.layout.page.height_mm)
    }
}

/// Everything page builders share.
struct Ctx<'a> {
    doc: &'a Chart,
    layout: &'a Layout,
    metrics: &'a Metrics,
    values: BTreeMap<&'static str, String>,
    /// The page (the same layout and metrics).
    frame: Frame<'a>,
    /// Content area between running header and footer, mm from the top.
    top: f64,
    bottom: f64,
}

/// The content area between running header and footer: mm from the top of the page
/// to its top and to its bottom.
fn content_band(layout: &Layout) -> (f64, f64) {
    let hf = layout.fonts.header_footer * MM_PER_PT;
    let top = layout.margins.top + hf * 1.3 + 5.0;
    let bottom = layout.page.height_mm - layout.margins.bottom - hf * 1.3 - 4.0;
    (top, bottom)
}

/// The first of `texts` (by index) holding a character the embedded font has no glyph
/// for, with that character: what a document set on these pages would refuse late, to
/// be refused at its input's line first (a mission's ids and drop zones).
///
/// # Errors
/// [`RenderError::Font`] when the embedded font does not parse.
pub fn missing_glyph<'a>(
    texts: impl IntoIterator<Item = &'a str>,
) -> Result<Option<(usize, char)>, RenderError> {
    let metrics = Metrics::load().map_err(|e| RenderError::Font(e.to_string()))?;
    Ok(texts.into_iter().enumerate().find_map(|(i, t)| {
        [Face::Regular, Face::Bold]
            .into_iter()
            .find_map(|face| metrics.missing_glyph(t, face))
            .map(|ch| (i, ch))
    }))
}

/// What of a layout can be checked before any chart exists, so that a run fails at
/// its start, not after its Monte Carlo: every character of every template file
/// against the embedded faces (regular and bold: notes, titles and headers are set in
/// both), named by file, line and column; and the room the chart notes leave for rows
/// on a chart page (placeholders counted at their own length). The raster budget of
/// its figures is checked when the layout is read.
///
/// # Errors
/// [`LayoutError`] naming the file and line of a missing character, or the layout's
/// room, in millimetres.
pub fn check_layout(layout: &Layout) -> Result<(), LayoutError> {
    let metrics = Metrics::load().map_err(|e| LayoutError {
        file: "the embedded font".into(),
        line: None,
        field: None,
        message: e.to_string(),
    })?;
    for t in &layout.template_texts {
        for (i, line) in t.text.lines().enumerate() {
            let missing = [Face::Regular, Face::Bold]
                .into_iter()
                .find_map(|face| metrics.missing_glyph(line, face));
            if let Some(ch) = missing {
                let column = line.chars().take_while(|&c| c != ch).count() + 1;
                return Err(LayoutError {
                    file: t.file.clone(),
                    line: Some(i + 1),
                    field: None,
                    message: format!(
                        "column {column}: character {ch:?} (U+{:04X}) is not in the embedded font (DejaVu Sans); replace it",
                        ch as u32
                    ),
                });
            }
        }
    }
    let notes = layout
        .template_texts
        .iter()
        .find(|t| t.file.ends_with(super::layout::NOTES_FILE))
        .map_or_else(|| super::layout::NOTES_FILE.to_string(), |t| t.file.clone());
    pages::chart_room(layout, &metrics, &|t| t.to_string()).map_err(|e| LayoutError {
        file: notes,
        line: None,
        field: None,
        message: e.to_string(),
    })?;
    Ok(())
}

impl<'a> Ctx<'a> {
    fn new(doc: &'a Chart, layout: &'a Layout, metrics: &'a Metrics) -> Self {
        let frame = Frame::new(layout, metrics);
        Self {
            doc,
            layout,
            metrics,
            values: placeholder_values(doc),
            top: frame.top,
            bottom: frame.bottom,
            frame,
        }
    }

    /// The left edge of the text block as pages are drawn; odd pages are shifted by
    /// the gutter when they are finished ([`finish_pages`]).
    fn left(&self) -> f64 {
        self.frame.left()
    }

    fn width(&self) -> f64 {
        self.frame.width()
    }

    fn canvas(&self) -> Canvas<'a> {
        self.frame.canvas()
    }

    fn fill(&self, text: &str) -> String {
        fill(text, &self.values)
    }
}

fn placeholder_values(doc: &Chart) -> BTreeMap<&'static str, String> {
    let p = &doc.provenance;
    let c = doc.exceedance_criterion;
    BTreeMap::from([
        ("title", doc.title.clone()),
        ("system", doc.system_description.clone()),
        ("tool_version", p.tool_version.clone()),
        ("seed", p.seed.to_string()),
        ("cases", wording::count(p.cases_per_row_temperature)),
        ("data_hash", p.short_data_hash()),
        ("template_hash", p.short_template_hash()),
        ("chart_id", doc.id()),
        ("kind", doc.kind().label().to_string()),
        ("limit", wording::quantity(c.limit_mps, 3)),
        ("max_percent", wording::quantity(c.max_fraction * 100.0, 3)),
    ])
}

/// One page built: what is drawn on it, and for a chart page the weights and rows it
/// holds (its heading's words, for the running header's `{page_range}`).
struct Page<'m> {
    canvas: Canvas<'m>,
    range: Option<String>,
}

/// Pages and images built so far.
#[derive(Default)]
struct Book<'m> {
    pages: Vec<Page<'m>>,
    images: Vec<(XObjectId, RawImage)>,
}

impl<'m> Book<'m> {
    /// Appends pages that state no range of their own.
    fn extend(&mut self, canvases: impl IntoIterator<Item = Canvas<'m>>) {
        self.pages.extend(canvases.into_iter().map(|canvas| Page {
            canvas,
            range: None,
        }));
    }

    /// Appends one page that states no range of its own.
    fn push(&mut self, canvas: Canvas<'m>) {
        self.extend([canvas]);
    }

    /// Puts one page that states no range of its own before page `index` (0-based).
    fn insert(&mut self, index: usize, canvas: Canvas<'m>) {
        self.pages.insert(
            index.min(self.pages.len()),
            Page {
                canvas,
                range: None,
            },
        );
    }

    /// Appends a chart page holding the weights and rows `range` says.
    fn push_chart(&mut self, canvas: Canvas<'m>, range: String) {
        self.pages.push(Page {
            canvas,
            range: Some(range),
        });
    }

    /// Pages so far.
    fn len(&self) -> usize {
        self.pages.len()
    }

    fn add_image(&mut self, img: plot::RgbImage) -> XObjectId {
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

// ---------------------------------------------------------------------------------
// Running header and footer, and writing the file
// ---------------------------------------------------------------------------------

fn finish_pages(ctx: &Ctx<'_>, pages: Vec<Page<'_>>) -> Result<Vec<PdfPage>, RenderError> {
    let total = pages.len();
    let page = ctx.layout.page;
    pages
        .into_iter()
        .enumerate()
        .map(|(i, Page { mut canvas, range })| {
            let number = i + 1;
            running_texts(ctx, &mut canvas, number, total, range);
            let shift = ctx.layout.margins.left_of_page(number) - ctx.left();
            let ops = canvas
                .finish_shifted(shift)
                .map_err(|(ch, text)| RenderError::MissingGlyph { ch, text })?;
            Ok(PdfPage::new(
                Mm(page.width_mm as f32),
                Mm(page.height_mm as f32),
                ops,
            ))
        })
        .collect()
}

fn running_texts(
    ctx: &Ctx<'_>,
    c: &mut Canvas<'_>,
    page: usize,
    pages: usize,
    range: Option<String>,
) {
    let layout = ctx.layout;
    let size = layout.fonts.header_footer;
    let mut values = ctx.values.clone();
    values.insert("page", page.to_string());
    values.insert("pages", pages.to_string());
    let range = range.unwrap_or_else(|| ctx.doc.system_description.clone());
    values.insert("page_range", range);
    let lh = size * MM_PER_PT * 1.3;
    let left = ctx.left();
    let right = left + ctx.width();
    let header_base = layout.margins.top + size * MM_PER_PT * 0.95;
    let header = &layout.header;
    if ctx.doc.not_for_rigging.is_some() {
        banner(ctx, c, &fill(&header.right, &values));
    } else {
        pair(
            &ctx.frame,
            c,
            header_base,
            (&fill(&header.left, &values), Face::Bold),
            (&fill(&header.right, &values), Face::Regular),
        );
        c.rule(
            (left, layout.margins.top + lh + 1.0),
            (right, layout.margins.top + lh + 1.0),
            0.5,
            Rgb::GREY,
        );
    }
    let footer_base = layout.page.height_mm - layout.margins.bottom;
    let rule_y = footer_base - lh - 0.6;
    c.rule((left, rule_y), (right, rule_y), 0.5, Rgb::GREY);
    // The footer is set condensed: the provenance (kind, chart id, seed, data and
    // template hashes) fits whole beside the page number, even with a long seed.
    let footer = &layout.footer;
    pair(
        &ctx.frame,
        c,
        footer_base,
        (&fill(&footer.left, &values), Face::Condensed),
        (&fill(&footer.right, &values), Face::Condensed),
    );
}

/// The words of the banner a chart made from data marked not for rigging carries on
/// every page, in place of its running header.
pub const BANNER: &str = "NOT FOR RIGGING — study only";

/// The banner of a chart marked not for rigging: a dark band over the whole header,
/// from above the header's baseline to just above the content, [`BANNER`] in white
/// bold at the heading size (smaller if the band is too low for it), and the page's
/// range (`right`) at the header's size. It takes no room from the content, so a
/// marked chart is laid out exactly as the chart it studies; it stays dark in grey.
fn banner(ctx: &Ctx<'_>, c: &mut Canvas<'_>, right: &str) {
    let layout = ctx.layout;
    let m = ctx.metrics;
    let top = (layout.margins.top - 1.5).max(0.0);
    let height = ctx.top - 1.5 - top;
    let size = layout.fonts.heading.min(height * 0.55 / MM_PER_PT);
    let small = layout.fonts.header_footer.min(size);
    c.fill_rect(ctx.left(), top, ctx.width(), height, Rgb::FAIL_TEXT);
    let baseline = top + height / 2.0 + 0.36 * size * MM_PER_PT;
    let pad = 2.0;
    let room = ctx.width() - 2.0 * pad;
    // The banner's words whole; the page's range in what is left (the title page and
    // the chart page's own heading give it in full).
    let left = shorten(m, BANNER, Face::Bold, size, room);
    let left_w = m.width_mm(&left, Face::Bold, size);
    let right = shorten(
        m,
        right,
        Face::Regular,
        small,
        (room - left_w - 4.0).max(0.0),
    );
    c.text(
        ctx.left() + pad,
        baseline,
        Align::Left,
        &TextRun::new(&left, Face::Bold, size).colored(Rgb::WHITE),
    );
    c.text(
        ctx.left() + ctx.width() - pad,
        baseline,
        Align::Right,
        &TextRun::new(&right, Face::Regular, small).colored(Rgb::WHITE),
    );
}

/// Draws `left` flush left and `right` flush right on one baseline. When both do
/// not fit, both are squeezed to at most [`MIN_RUNNING_SQUEEZE`], and past that the
/// longer one is shortened with "…" (the full texts are on the title
/// page; page numbers are short and so survive).
fn pair(
    ctx: &Frame<'_>,
    c: &mut Canvas<'_>,
    baseline: f64,
    (left, left_face): (&str, Face),
    (right, right_face): (&str, Face),
) {
    let size = ctx.layout.fonts.header_footer;
    let m = ctx.metrics;
    let room = ctx.width() - 6.0;
    let left_w = m.width_mm(left, left_face, size);
    let right_w = m.width_mm(right, right_face, size);
    // Squeezed a little before anything is cut: a footer's provenance is read whole
    // (a long seed, a long title).
    let scale = (100.0 * room / (left_w + right_w)).min(100.0);
    let (left_text, right_text, scale) = if scale >= MIN_RUNNING_SQUEEZE {
        (left.to_string(), right.to_string(), scale)
    } else if left_w >= right_w {
        let keep = right_w.min(room / 2.0);
        (
            shorten(m, left, left_face, size, room - keep),
            shorten(m, right, right_face, size, keep),
            100.0,
        )
    } else {
        let keep = left_w.min(room / 2.0);
        (
            shorten(m, left, left_face, size, keep),
            shorten(m, right, right_face, size, room - keep),
            100.0,
        )
    };
    let run = |text, face| TextRun {
        scale_percent: scale,
        ..TextRun::new(text, face, size)
    };
    c.text(
        ctx.left(),
        baseline,
        Align::Left,
        &run(&left_text, left_face),
    );
    c.text(
        ctx.left() + ctx.width(),
        baseline,
        Align::Right,
        &run(&right_text, right_face),
    );
}

/// The narrowest a running header or footer is squeezed to, percent, before its
/// longer text is cut with "…".
const MIN_RUNNING_SQUEEZE: f64 = 80.0;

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
    doc: &Chart,
    layout: &Layout,
    pages: Vec<PdfPage>,
    images: Vec<(XObjectId, RawImage)>,
) -> Result<Vec<u8>, RenderError> {
    let info = Info {
        title: &doc.title,
        subject: &doc.system_description,
        creator: &doc.provenance.tool_version,
    };
    write_document(&info, &document_id(doc, layout), pages, images)
}

/// What a PDF's Info dictionary says of it.
struct Info<'a> {
    title: &'a str,
    subject: &'a str,
    creator: &'a str,
}

/// The PDF of `pages` (and `images`) with the embedded faces, its trailer ID `id`
/// and no dates: the same pages give the same bytes.
fn write_document(
    info: &Info<'_>,
    id: &[u8],
    pages: Vec<PdfPage>,
    images: Vec<(XObjectId, RawImage)>,
) -> Result<Vec<u8>, RenderError> {
    let mut pdf = PdfDocument::new(info.title);
    pdf.metadata.info.subject = info.subject.to_string();
    pdf.metadata.info.creator = info.creator.to_string();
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
    fix_metadata(&mut lo, id)?;
    lo.compress();
    let mut bytes = Vec::new();
    lo.save_to(&mut bytes)
        .map_err(|e| RenderError::Pdf(format!("could not serialise: {e}")))?;
    Ok(bytes)
}

/// 16 bytes naming this exact content: SHA-256 of the model, the layout and the
/// renderer version.
fn document_id(doc: &Chart, layout: &Layout) -> Vec<u8> {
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
