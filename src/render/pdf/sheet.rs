//! Documents other than the chart set on the handbook's pages: sheets of headings,
//! label–value lines, paragraphs, banners, tables and signature boxes, in the chart's
//! page size, margins, gutter, fonts and running header and footer. A plan's load
//! cards and its mission summary are such documents ([`crate::plan::card`]).
//!
//! [`render_sheets`] is pure, like the chart's [`super::render`]: the same sheets and
//! layout give the same bytes (fixed resource names, a document ID from a SHA-256 of
//! the content, no dates).

use printpdf::{Mm, PdfPage};
use serde::Serialize;
use sha2::{Digest, Sha256};

use super::canvas::{Face, Rgb, TextRun};
use super::flow::Flow;
use super::{pair, write_document, Frame, Info, RenderError, RENDERER};
use crate::render::layout::{Align, Layout, MM_PER_PT};

/// A document of sheets.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sheets {
    /// The document's title (its Info dictionary, and the running header's left).
    pub title: String,
    /// What it is about (Info's subject).
    pub subject: String,
    /// Who made it (Info's creator): the tool and its version.
    pub creator: String,
    /// The running header's right text.
    pub header_right: String,
    /// The running footer's left text (the provenance short form); the right one is
    /// "Page N of M".
    pub footer_left: String,
    /// The sheets, each starting on a page of its own.
    pub sheets: Vec<Sheet>,
}

/// One sheet: blocks top to bottom, onto further pages where they do not fit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Sheet {
    pub blocks: Vec<Block>,
}

/// What a sheet holds.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub enum Block {
    /// The sheet's title, large and bold.
    Title(String),
    /// A band across the text block; `alarm` fills it red (a NO GO, a DO NOT RIG),
    /// otherwise grey-blue.
    Banner { text: String, alarm: bool },
    /// A section heading.
    Heading(String),
    /// Label–value lines.
    Fields(Vec<(String, String)>),
    /// A wrapped paragraph.
    Text(String),
    /// A table: column titles and their shares of the width, then the rows (header
    /// repeated on a page the table runs onto).
    Table {
        columns: Vec<(String, f64)>,
        rows: Vec<Vec<String>>,
        /// The rows to mark (a load not to be rigged): shaded, in bold, with a black
        /// bar in the margin that grey-scale printing keeps. Missing entries: unmarked.
        marked: Vec<bool>,
    },
    /// Boxes to fill in by hand, each with its label, side by side.
    Boxes(Vec<String>),
    /// Vertical space, mm.
    Gap(f64),
}

/// Renders `doc` as PDF bytes on `layout`'s pages.
///
/// # Errors
/// [`RenderError`]: a character no embedded face has, or a PDF writer's warning.
pub fn render_sheets(doc: &Sheets, layout: &Layout) -> Result<Vec<u8>, RenderError> {
    let metrics = super::Metrics::load().map_err(|e| RenderError::Font(e.to_string()))?;
    let frame = Frame::new(layout, &metrics);
    let mut canvases = Vec::new();
    for sheet in &doc.sheets {
        let mut flow = Flow::on(&frame);
        for b in &sheet.blocks {
            block(&mut flow, b);
        }
        canvases.extend(flow.finish());
    }
    let total = canvases.len();
    let page = layout.page;
    let mut pages = Vec::with_capacity(total);
    for (i, mut c) in canvases.into_iter().enumerate() {
        let number = i + 1;
        let size = layout.fonts.header_footer;
        let lh = size * MM_PER_PT * 1.3;
        let (left, right) = (frame.left(), frame.left() + frame.width());
        pair(
            &frame,
            &mut c,
            layout.margins.top + size * MM_PER_PT * 0.95,
            (&doc.title, Face::Bold),
            (&doc.header_right, Face::Regular),
        );
        c.rule(
            (left, layout.margins.top + lh + 1.0),
            (right, layout.margins.top + lh + 1.0),
            0.5,
            Rgb::GREY,
        );
        let footer_base = page.height_mm - layout.margins.bottom;
        c.rule(
            (left, footer_base - lh - 0.6),
            (right, footer_base - lh - 0.6),
            0.5,
            Rgb::GREY,
        );
        pair(
            &frame,
            &mut c,
            footer_base,
            (&doc.footer_left, Face::Condensed),
            (&format!("Page {number} of {total}"), Face::Condensed),
        );
        let shift = layout.margins.left_of_page(number) - frame.left();
        let ops = c
            .finish_shifted(shift)
            .map_err(|(ch, text)| RenderError::MissingGlyph { ch, text })?;
        pages.push(PdfPage::new(
            Mm(page.width_mm as f32),
            Mm(page.height_mm as f32),
            ops,
        ));
    }
    let mut h = Sha256::new();
    h.update(RENDERER.as_bytes());
    h.update(serde_json::to_vec(doc).unwrap_or_default());
    h.update(format!("{layout:?}").as_bytes());
    let id = h.finalize()[..16].to_vec();
    let info = Info {
        title: &doc.title,
        subject: &doc.subject,
        creator: &doc.creator,
    };
    write_document(&info, &id, pages, Vec::new())
}

fn block(flow: &mut Flow<'_, '_>, b: &Block) {
    let f = flow.ctx.layout.fonts;
    let (left, width) = (flow.ctx.left(), flow.ctx.width());
    match b {
        Block::Title(t) => {
            flow.paragraph(t, Face::Bold, f.title, 0.0, None);
            flow.gap(1.5);
        }
        Block::Heading(t) => {
            flow.gap(2.0);
            flow.heading(t, f.heading);
        }
        Block::Fields(pairs) => flow.key_values(pairs, f.body, 46.0),
        Block::Text(t) => flow.paragraph(t, Face::Regular, f.body, 0.0, None),
        Block::Gap(mm) => flow.gap(*mm),
        Block::Banner { text, alarm } => {
            let size = f.heading;
            let lh = size * MM_PER_PT * 1.3;
            let lines = flow.ctx.metrics.wrap(text, Face::Bold, size, width - 6.0);
            let h = lh * lines.len() as f64 + 3.0;
            let fill = if *alarm {
                Rgb::FAIL_FILL
            } else {
                Rgb::HEADER_FILL
            };
            let color = if *alarm { Rgb::FAIL_TEXT } else { Rgb::BLACK };
            flow.room(h);
            let top = flow.y;
            let c = flow.pages_last();
            c.fill_rect(left, top, width, h, fill);
            for (i, l) in lines.iter().enumerate() {
                let baseline = top + 1.5 + size * MM_PER_PT * 0.95 + i as f64 * lh;
                c.text(
                    left + 3.0,
                    baseline,
                    Align::Left,
                    &TextRun::new(l, Face::Bold, size).colored(color),
                );
            }
            flow.y = top + h + 2.0;
        }
        Block::Table {
            columns,
            rows,
            marked,
        } => table(flow, columns, rows, marked),
        Block::Boxes(labels) => {
            let size = f.body;
            let n = labels.len().max(1) as f64;
            let gap = 4.0;
            let w = (width - gap * (n - 1.0)) / n;
            let h = 22.0;
            flow.gap(2.0);
            flow.room(h);
            let top = flow.y;
            let c = flow.pages_last();
            for (i, l) in labels.iter().enumerate() {
                let x = left + i as f64 * (w + gap);
                for (a, b) in [
                    ((x, top), (x + w, top)),
                    ((x, top + h), (x + w, top + h)),
                    ((x, top), (x, top + h)),
                    ((x + w, top), (x + w, top + h)),
                ] {
                    c.rule(a, b, 0.8, Rgb::BLACK);
                }
                c.text(
                    x + 2.0,
                    top + size * MM_PER_PT * 1.1 + 1.0,
                    Align::Left,
                    &TextRun::new(l, Face::Bold, size).colored(Rgb::GREY),
                );
            }
            flow.y = top + h + 2.0;
        }
    }
}

/// A table: a header row shaded, rows under it wrapped within their columns, the
/// header repeated on a page the table runs onto.
fn table(
    flow: &mut Flow<'_, '_>,
    columns: &[(String, f64)],
    rows: &[Vec<String>],
    marked: &[bool],
) {
    let f = flow.ctx.layout.fonts;
    let size = f.table;
    let lh = size * MM_PER_PT * 1.3;
    let (left, width) = (flow.ctx.left(), flow.ctx.width());
    let total: f64 = columns
        .iter()
        .map(|c| c.1)
        .sum::<f64>()
        .max(f64::MIN_POSITIVE);
    let widths: Vec<f64> = columns.iter().map(|c| c.1 / total * width).collect();
    let wrap = |flow: &Flow<'_, '_>, cells: &[String], face: Face| -> Vec<Vec<String>> {
        cells
            .iter()
            .zip(&widths)
            .map(|(t, w)| flow.ctx.metrics.wrap(t, face, size, w - 2.0))
            .collect()
    };
    let titles: Vec<String> = columns.iter().map(|c| c.0.clone()).collect();
    let header = wrap(flow, &titles, Face::CondensedBold);
    let header_h = lh * header.iter().map(Vec::len).max().unwrap_or(1) as f64 + 1.5;
    let draw = |flow: &mut Flow<'_, '_>, lines: &[Vec<String>], face: Face, shade: Option<Rgb>| {
        let h = lh * lines.iter().map(Vec::len).max().unwrap_or(1) as f64 + 1.5;
        flow.room(h);
        let top = flow.y;
        let c = flow.pages_last();
        if let Some(fill) = shade {
            c.fill_rect(left, top, width, h, fill);
            if fill == Rgb::FAIL_FILL {
                c.fill_rect(left - 2.4, top + 0.35, 1.6, h - 0.7, Rgb::BLACK);
            }
        }
        let mut x = left;
        for (cell, w) in lines.iter().zip(&widths) {
            for (i, l) in cell.iter().enumerate() {
                let baseline = top + 0.75 + size * MM_PER_PT * 0.95 + i as f64 * lh;
                c.text(x + 1.0, baseline, Align::Left, &TextRun::new(l, face, size));
            }
            x += w;
        }
        c.rule((left, top + h), (left + width, top + h), 0.3, Rgb::RULE);
        flow.y = top + h;
    };
    let mut first = true;
    for (k, r) in rows.iter().enumerate() {
        let mark = marked.get(k).copied().unwrap_or(false);
        let face = if mark {
            Face::CondensedBold
        } else {
            Face::Condensed
        };
        let lines = wrap(flow, r, face);
        let h = lh * lines.iter().map(Vec::len).max().unwrap_or(1) as f64 + 1.5;
        // A header at the top of the table and of every page it runs onto.
        if first || flow.y + h > flow.ctx.bottom {
            flow.room(header_h + h);
            draw(flow, &header, Face::CondensedBold, Some(Rgb::HEADER_FILL));
            first = false;
        }
        draw(flow, &lines, face, mark.then_some(Rgb::FAIL_FILL));
    }
    if rows.is_empty() {
        draw(flow, &header, Face::CondensedBold, Some(Rgb::HEADER_FILL));
    }
    flow.gap(2.0);
}
